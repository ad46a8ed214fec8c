#!/bin/sh
# poly.sh -- granum poly: columns, lists and ranges of w, every --dist, C(r),
# error exits.  References: mpmath at 50 digits (tests/gen/poly-ref.py).
. "$top_srcdir/tests/tools/lib.sh"
data="$top_srcdir/tests/data"

# value of column NAME in data row N (1-based) of $TMPD/out
val() { value "$1" "$2" "$TMPD/out"; }

run "$GRANUM" poly --w 1,1.5,2
ok $rc "poly --w 1,1.5,2 exits 0"
hdr=$(grep -v '^#' "$TMPD/out" | head -1)
want=$(printf 'w\trmin\trmax\tr1\tr2\tr3\tr4\tr5\tg3_eq8\tg3_eq8x\tg3_exact\tg3_err\tC')
[ "$hdr" = "$want" ]; ok $? "column names: w rmin rmax r1..r5 g3_eq8 g3_eq8x g3_exact g3_err C"
[ "$(grep -vc '^#' "$TMPD/out")" -eq 4 ]; ok $? "one row per width"
grep -q '^# granum poly ' "$TMPD/out"; ok $? "provenance line"
# w = 2 (row 3), mpmath
near "$(val rmin 3)" 0.66666666666666667 1e-15; ok $? "w=2: rmin = 2/(w+1)"
near "$(val r5 3)" 1.3827160493827160494 1e-14; ok $? "w=2: <r^5> (mpmath)"
near "$(val g3_eq8 3)" 1.1098031390644428876 1e-14; ok $? "w=2: g3 Eq. 8, paper constants (mpmath)"
near "$(val g3_eq8x 3)" 1.109838608155395346 1e-14; ok $? "w=2: g3 Eq. 8, exact constants (mpmath)"
near "$(val g3_exact 3)" 1.1098693948072213431 1e-10; ok $? "w=2: exact g3 (mpmath quad)"
near "$(val C 3)" 15.073415289387790613 1e-10; ok $? "w=2: C/cs with cs = 1 (mpmath quad)"
# w = 1 (row 1): monodisperse
[ "$(val g3_eq8 1)" = 1 ] && [ "$(val g3_exact 1)" = 1 ]; ok $? "w=1: g3 = 1 exactly"
near "$(val C 1)" 14.928203230275509174 1e-15; ok $? "w=1: C = 4 (2 + sqrt 3)"

run "$GRANUM" poly --w 1:5:0.5 --tol 1e-12
ok $rc "poly --w 1:5:0.5 exits 0"
[ "$(grep -vc '^#' "$TMPD/out")" -eq 10 ]; ok $? "range 1:5:0.5 gives 9 rows"
near "$(val w 9)" 5 0; ok $? "the range ends at 5"
near "$(val g3_exact 9)" 1.3571402469403363323 1e-12; ok $? "w=5: exact g3 at --tol 1e-12 (mpmath)"

run "$GRANUM" poly --w inf
ok $rc "poly --w inf exits 0"
near "$(val g3_eq8 1)" 1.6263630512734070919 1e-14; ok $? "w=inf: Eq. 8 saturates at 1.62636 (mpmath)"
near "$(val g3_exact 1)" 1.6301492192495142773 1e-10; ok $? "w=inf: exact g3 saturates at 1.63015 (mpmath)"

run "$GRANUM" poly --dist volume --w 3
ok $rc "poly --dist volume exits 0"
near "$(val g3_exact 1)" 1.1200795720148447309 1e-10; ok $? "volume w=3: exact g3 (mpmath)"
run "$GRANUM" poly --dist surface --w 3 --mean 2.5
ok $rc "poly --dist surface --mean 2.5 exits 0"
near "$(val g3_exact 1)" 1.1652200773780193162 1e-10; ok $? "surface w=3: exact g3, independent of <r> (mpmath)"
near "$(val r3 1)" "$(awk 'BEGIN { printf "%.17g", 1.189622212107419208 * 2.5^3 }')" 1e-14; ok $? "surface: <r^3> scales as <r>^3"
run "$GRANUM" poly --dist power --power -3 --w 10
ok $rc "poly --dist power --power -3 exits 0"
near "$(val g3_exact 1)" 4.3496328958067309685 1e-10; ok $? "power k=-3 w=10: exact g3 (mpmath)"

run "$GRANUM" poly --dist lognormal --sigma 0.1,0.3
ok $rc "poly --dist lognormal exits 0"
c1=$(grep -v '^#' "$TMPD/out" | head -1 | cut -f1)
[ "$c1" = sigma ]; ok $? "lognormal: first column is sigma"
near "$(val g3_exact 2)" 1.3683109128232279306 1e-10; ok $? "lognormal sigma=0.3: exact g3 (mpmath)"
near "$(val r5 2)" 2.4596031111569495 1e-14; ok $? "lognormal sigma=0.3: <r^5> (mpmath)"

run "$GRANUM" poly --dist mixture --sizes 0.5,1,3 --fractions 0.2,0.5,0.3
ok $rc "poly --dist mixture (ternary) exits 0"
near "$(val g3_exact 1)" 2.0056068641550916467 1e-14; ok $? "ternary: exact g3 (mpmath)"
near "$(val w 1)" 6 1e-15; ok $? "ternary: w = rmax/rmin = 6"
run "$GRANUM" poly --dist mixture --sizes 1,2 --fractions 1,8 --by volume
ok $rc "poly --dist mixture --by volume exits 0"
near "$(val g3_exact 1)" 1.2715288113678027553 1e-14; ok $? "binary 1:8 by volume = 50/50 by number (mpmath)"

run "$GRANUM" poly --radii "$data/poly-radii.tsv"
ok $rc "poly --radii FILE exits 0 (empirical)"
near "$(val g3_exact 1)" 1.2715288113678027553 1e-14; ok $? "empirical {1,1,1,2,2,2}: exact g3 (mpmath)"
near "$(val C 1)" 15.363543026928590072 1e-14; ok $? "empirical: C/cs (mpmath)"
run "$GRANUM" poly --radii - --column diameter --cs 0.8 < "$data/poly-radii.tsv"
ok $rc "poly --radii - --column diameter (stdin) exits 0"
near "$(val g3_exact 1)" 1.2715288113678027553 1e-14; ok $? "g3 does not depend on the unit of the radii"
near "$(val C 1)" "$(awk 'BEGIN { printf "%.17g", 0.8 * 15.363543026928590072 }')" 1e-14; ok $? "C scales with --cs"

# the radii of a DEM dump (granum's native format): the binary mixture
# {1,1,1,2,2,2} again
{ printf 'ITEM: FORMAT granum 1\nITEM: TIMESTEP\n0\nITEM: BOX pp pp pp\n0 10\n0 10\n0 10\n'
  printf 'ITEM: PARTICLES 6 id x y z radius\n1 1 1 1 1\n2 4 1 1 2\n3 1 4 1 1\n4 4 4 1 2\n5 1 1 6 1\n6 6 6 6 2\n'
  printf 'ITEM: CONTACTS 0 id1 id2 fx fy fz\n'; } > "$TMPD/bin.dump"
run "$GRANUM" poly --dump "$TMPD/bin.dump"
ok $rc "poly --dump FILE (native) exits 0"
near "$(val g3_exact 1)" 1.2715288113678027553 1e-14; ok $? "dump {1,1,1,2,2,2}: exact g3 (mpmath)"
grep -q "the 6 radii of the first snapshot of" "$TMPD/out"; ok $? "provenance names the dump"
lmp="$top_srcdir/tests/data/lammps"
run "$GRANUM" poly --dump "$lmp/hooke-atoms.dump.gz" --contacts "$lmp/hooke-pairs.dump.gz" --preset lammps-hooke
ok $rc "poly --dump of a LAMMPS dump exits 0"
# the radius column of the dump read with zcat/awk, not gn_io
r=$(zcat "$lmp/hooke-atoms.dump.gz" | awk '/^ITEM: ATOMS/ { for (i = 3; i <= NF; i++) if ($i == "radius") c = i - 2; on = 1; next }
  /^ITEM:/ { if (on) exit } on { s += $c; n++ } END { printf "%.17g", s / n }')
near "$(val r1 1)" "$r" 1e-15; ok $? "LAMMPS dump: <r> = mean of its radius column ($r)"
[ "$(val g3_exact 1)" = 1 ]; ok $? "LAMMPS dump (equal spheres): g3 = 1"
run "$GRANUM" poly --dump "$TMPD/no-such.dump"
[ $rc -eq 1 ]; ok $? "a missing dump exits 1"
head -9 "$TMPD/bin.dump" > "$TMPD/cut.dump"
run "$GRANUM" poly --dump "$TMPD/cut.dump"
[ $rc -eq 1 ] && grep -q "cut.dump:[0-9]*:" "$TMPD/err"; ok $? "a truncated dump exits 1 with FILE:LINE"
for args in "--dump x --radii y" "-F lammps" "--dump x --column radius"; do
  run "$GRANUM" poly $args
  [ $rc -eq 2 ]; ok $? "usage error exits 2: poly $args"
done

run "$GRANUM" poly --cr 0,1,3 --cs 0.5
ok $rc "poly --cr 0,1,3 exits 0"
hdr=$(grep -v '^#' "$TMPD/out" | head -1)
[ "$hdr" = "$(printf 'r\tu\tOmega\tCr')" ]; ok $? "C(r) columns: r u Omega Cr"
near "$(val Omega 1)" 6.2831853071795864769 1e-15; ok $? "Omega(0) = 2 pi"
near "$(val Omega 3)" 0.1995172932191686315 1e-15; ok $? "Omega(3) (mpmath)"
near "$(val Cr 2)" 7.4641016151377545871 1e-15; ok $? "C(<r>) = 4 pi cs/Omega(<r>) = 2 cs (2 + sqrt 3)"
run "$GRANUM" poly --cr auto --w 2
ok $rc "poly --cr auto exits 0"
[ "$(grep -vc '^#' "$TMPD/out")" -eq 22 ]; ok $? "--cr auto: 21 radii"
near "$(val r 21)" 1.3333333333333333 1e-15; ok $? "--cr auto spans [rmin, rmax]"

# usage errors (exit 2)
for args in "--w 0.5" "--w 1,x" "--dist nosuch" "--tol 0" "--tol 1e-16" \
            "--dist lognormal" "--dist mixture" "--dist empirical" \
            "--dist mixture --sizes 1,-2" "--dist mixture --sizes 1,2 --fractions 1" \
            "--sigma 0.1" "--cs -1" "--cs 1.5" "--cs 1e300" "--mean 0" "--power 2" "--dist lognormal --sigma 0.1 --w 2" \
            "--cr auto --w 1,2" "--cr 1 --w 1,2" "--w nan" "--w 2,nan" "--cs nan" \
            "--dist mixture --sizes 1,2 --mean 1" "extra-argument"; do
  run "$GRANUM" poly $args
  [ $rc -eq 2 ]; ok $? "usage error exits 2: poly $args"
done
run "$GRANUM" poly --dist mixture --sizes 1,2 --fractions 0,0
[ $rc -eq 2 ]; ok $? "all fractions zero exits 2"
run "$GRANUM" poly --w 0.5 --tol 0
[ "$(grep -c '^granum poly: ' "$TMPD/err")" -eq 2 ]; ok $? "every usage error is reported before exiting"
run "$GRANUM" poly -x
[ $rc -eq 2 ] && grep -q "^granum poly: unknown option '-x'" "$TMPD/err"; ok $? "unknown short option: 'granum poly: ...', exit 2"
run "$GRANUM" poly --w
[ $rc -eq 2 ] && grep -q "^granum poly: option '--w' needs an argument" "$TMPD/err"; ok $? "missing argument: exit 2, named"

# bad input (exit 1, FILE:LINE)
printf 'radius\n1\n-2\n' > "$TMPD/neg.tsv"
run "$GRANUM" poly --radii "$TMPD/neg.tsv"
[ $rc -eq 1 ]; ok $? "a negative radius exits 1"
grep -q "neg.tsv:3: radius -2 is not positive" "$TMPD/err"; ok $? "and names FILE:LINE"
printf 'radius\n' > "$TMPD/empty.tsv"
run "$GRANUM" poly --radii "$TMPD/empty.tsv"
[ $rc -eq 1 ]; ok $? "an empty list of radii exits 1"
run "$GRANUM" poly --radii "$data/poly-radii.tsv" --column nosuch
[ $rc -eq 1 ]; ok $? "a missing column exits 1"
grep -q "poly-radii.tsv:[0-9][0-9]*: no column 'nosuch' (columns: .*radius" "$TMPD/err"; ok $? "and says which, and which there are"
: > "$TMPD/void.tsv"
run "$GRANUM" poly --radii "$TMPD/void.tsv"
[ $rc -eq 1 ] && grep -q "void.tsv: empty input" "$TMPD/err"; ok $? "an empty file exits 1: empty input"
run "$GRANUM" poly --radii "$TMPD/no-such-file.tsv"
[ $rc -eq 1 ]; ok $? "a missing file exits 1"
printf 'radius\n1\nabc\n' > "$TMPD/bad.tsv"
run "$GRANUM" poly --radii "$TMPD/bad.tsv"
[ $rc -eq 1 ]; ok $? "a malformed field exits 1"
grep -q "bad.tsv:3:" "$TMPD/err"; ok $? "with FILE:LINE"

# numerical failure (exit 3): <r^5> overflows at w = 1e300 for --power -3
run "$GRANUM" poly --dist power --power -3 --w 1e300 -o "$TMPD/t.tsv"
[ $rc -eq 3 ]; ok $? "overflowing moments exit 3"
[ ! -e "$TMPD/t.tsv" ]; ok $? "and leave no table behind"
done_testing
