#!/bin/sh
# state.sh -- granum state on tests/data/state-example.dump (a periodic
# simple cubic lattice of 27 spheres, r = 1/2, box 3^3, normal forces 2, 1, 1
# along x, y, z; the second snapshot adds a tangential force 0.5 along y on
# the x contacts; tests/gen/state-example.py), then the bad-input cases, then
# tests/data/state-random.dump against numpy.  References by hand:
#   C = C* = 6, phi_r = 0, nu = pi/6, sigma = diag(2,1,1) (+ sigma_yx = 0.5
#   in snapshot 100: sxy = 0.25, axy = (0 - 0.5)/2, sskew = 0.25), p = 4/3;
#   snapshot 0: sigma_dev = sqrt(3 J2) = 1, sdev = 3/4, s1 = 2, sd1 = 2/3,
#     shape = -1/2, the x eigenvector at 90 degrees to z; F = I/3, Fdev = 0;
#   snapshot 100: J2 = (1/2)(4/9 + 1/9 + 1/9 + 2/16) = 19/48,
#     sigma_dev = sqrt(19)/4, sdev = 3 sqrt(19)/16;
#   <f_n> = 4/3: the 27 x contacts are strong (1/3); with mu = 1/4 they slide
#     in snapshot 100 (|ft| = 0.5 = mu fn), every other contact sticks.
. "$top_srcdir/tests/tools/lib.sh"
ex="$top_srcdir/tests/data/state-example.dump"

run "$GRANUM" state --mu 0.25 "$ex"
ok $rc "state runs (exit 0)"
cp "$TMPD/out" "$TMPD/all"
rows=$(grep -vc '^#' "$TMPD/all")
[ "$rows" -eq 3 ]; ok $? "a header line and one row per snapshot ($rows lines)"

# the column names the issue fixes
missing=$(columns_missing "$TMPD/all" step N M nu C Cstar phi_r sxx syy szz sxy sxz syz p sdev \
         Fxx Fyy Fzz Fxy Fxz Fyz Fdev)
[ -z "$missing" ]; ok $? "every required column is there${missing:+ (missing:$missing)}"

table_values "$TMPD/all" # read once for val and check (lib.sh tv)
val() { tv "$1" "$2"; printf '%s\n' "$tv"; } # val COLUMN ROW(1-based)
check() { # check NAME ROW REF RELTOL
  tv "$1" "$2"; v=$tv
  near "$v" "$3" "$4"; ok $? "$1 (snapshot $2) = $3 (got $v)"
}
pi=$(awk 'BEGIN { printf "%.17g", atan2(0, -1) }')
check C 1 6 0
check Cstar 1 6 0
check phi_r 1 0 0
check nu 1 "$(awk -v p="$pi" 'BEGIN { printf "%.17g", p / 6 }')" 1e-15
check sxx 1 2 1e-15
check syy 1 1 1e-15
check szz 2 1 1e-15
check sxy 1 0 0
check sxy 2 0.25 1e-15
check sskew 2 0.25 1e-15
check axy 2 -0.25 1e-15
check p 1 "$(awk 'BEGIN { printf "%.17g", 4 / 3 }')" 1e-15
check sigdev 1 1 1e-14
check sdev 1 0.75 1e-14
check sdev 2 "$(awk 'BEGIN { printf "%.17g", 3 * sqrt(19) / 16 }')" 1e-14
check s1 1 2 1e-14
check sd1 1 "$(awk 'BEGIN { printf "%.17g", 2 / 3 }')" 1e-14
check sshape 1 -0.5 1e-13
check stheta1 1 90 1e-12
check Fxx 1 "$(awk 'BEGIN { printf "%.17g", 1 / 3 }')" 1e-15
v=$(val Fdev 1); near_abs "$v" 0 1e-15
ok $? "Fdev = 0 for F = I/3 (got $v)"
check g3 1 1 1e-14
check strong 1 "$(awk 'BEGIN { printf "%.17g", 1 / 3 }')" 1e-15
check sst 1 "$(awk 'BEGIN { printf "%.17g", 1 / 3 }')" 1e-15
check wst 1 "$(awk 'BEGIN { printf "%.17g", 2 / 3 }')" 1e-15
check ssl 2 "$(awk 'BEGIN { printf "%.17g", 1 / 3 }')" 1e-15
check sst 2 0 0
check p_s 1 "$(awk 'BEGIN { printf "%.17g", 2 / 3 }')" 1e-15
check p_w 1 "$(awk 'BEGIN { printf "%.17g", 2 / 3 }')" 1e-15
check Fdev_s 1 1 1e-14
check Fdev_w 1 0.5 1e-14
[ "$(val pnd 1)" = nan ]; ok $? "pnd is nan without --k"
[ "$(val flags 1)" = 196 ]
ok $? "flags = 4 + 64 + 128 (no velocities; s2 = s3 = 1; F = I/3: equal eigenvalues)"
[ "$(val stheta2 1)" = nan ] && [ "$(val stheta3 1)" = nan ] && [ "$(val Ftheta1 1)" = nan ]
ok $? "the angles of eigenvectors of equal eigenvalues are nan, not a pick"
run "$GRANUM" state --axis x --only stheta1,stheta2,stheta3,flags --no-header "$ex"
[ "$(head -n 1 "$TMPD/out")" = "$(printf '0\t90\t90\t68')" ]
ok $? "--axis x, sigma = diag(2,1,1): the pair of equal eigenvalues lies at 90 (got $(head -n 1 "$TMPD/out"))"
check stheta2 2 0 0
[ "$(val flags 2)" = 132 ]; ok $? "snapshot 100: distinct stress eigenvalues: flags 4 + 128"

# --k: pnd = 2 <r> tr(sigma) / (3k) = 2 * 0.5 * 4 / (3 * 2)
run "$GRANUM" state --k 2 --only pnd --no-header "$ex"
near "$(head -n 1 "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 2 / 3 }')" 1e-15
ok $? "pnd = 2<r>tr(s)/(3k) = 2/3 with --k 2"

# --only: exactly these columns, in this order
run "$GRANUM" state --only p,step,C "$ex"
[ "$(grep -v '^#' "$TMPD/out" | head -n 1)" = "$(printf 'p\tstep\tC')" ]
ok $? "--only p,step,C prints those columns in that order"

# sign convention and axis
run "$GRANUM" state --tension-positive --only sxx --no-header "$ex"
[ "$(head -n 1 "$TMPD/out")" = -2 ]; ok $? "--tension-positive: sxx = -2"
run "$GRANUM" state --axis x --only sdevstar,stheta1 --no-header "$ex"
set -- $(head -n 1 "$TMPD/out")
near "$1" 1 1e-14 && ge "$2" 0 && lt "$2" 1e-6
ok $? "--axis x: sdevstar = 3/2 * 2/3 = 1, stheta1 = 0 (got $*)"

# rattlers: with cmin 7 every particle is one
run "$GRANUM" state --cmin 7 --only Cstar,phi_r,flags --no-header "$ex"
[ "$(head -n 1 "$TMPD/out")" = "$(printf 'nan\t1\t32')" ]
ok $? "--cmin 7: Cstar nan, phi_r 1, flags 32 (no stress asked: no flag 4)"
run "$GRANUM" state --cmin 6 --single-pass --only Cstar,N4 --no-header "$ex"
[ "$(head -n 1 "$TMPD/out")" = "$(printf '6\t27')" ]; ok $? "--cmin 6 --single-pass: C* = 6"

# stdin, gzip'ed stdin, -o
run sh -c "gzip -c '$ex' | '$GRANUM' state --only C --no-header -"
[ "$rc" -eq 0 ] && [ "$(cat "$TMPD/out")" = "$(printf '6\n6')" ]
ok $? "gzip'ed dump on stdin"
run sh -c "'$GRANUM' state --only C --no-header < '$ex'"
[ "$rc" -eq 0 ] && [ "$(cat "$TMPD/out")" = "$(printf '6\n6')" ]
ok $? "no FILE: stdin"
run "$GRANUM" state --only C -o "$TMPD/t.tsv" "$ex"
[ "$rc" -eq 0 ] && [ "$(column C "$TMPD/t.tsv" | head -n 1)" = 6 ]
ok $? "-o FILE"

# bad input: a truncated dump -> FILE:LINE, exit 1, rows before it written
head -n 200 "$ex" > "$TMPD/trunc.dump"
run "$GRANUM" state --only step "$TMPD/trunc.dump"
[ "$rc" -eq 1 ]; ok $? "truncated dump: exit 1"
grep -q "^granum state: $TMPD/trunc.dump:200: truncated snapshot" "$TMPD/err"
ok $? "truncated dump: 'granum state: FILE:200: truncated snapshot ...'"
diag "$TMPD/err"
[ "$(grep -v '^#' "$TMPD/out" | tail -n 1)" = 0 ]
ok $? "the row of the complete first snapshot is written"
[ "$(tail -n 1 "$TMPD/out")" = "# incomplete: error after 1 snapshot: $(cat "$TMPD/err" | sed 's/^granum state: //')" ]
ok $? "stdout ends in '# incomplete: error after 1 snapshot: FILE:LINE: ...'"
run "$GRANUM" state --only step -o "$TMPD/none.tsv" "$TMPD/trunc.dump"
[ "$rc" -eq 1 ] && [ ! -e "$TMPD/none.tsv" ] && [ ! -s "$TMPD/out" ]
ok $? "bad input with -o: no file, nothing on stdout"
[ -z "$(ls "$TMPD" | grep 'none\.tsv')" ]; ok $? "bad input with -o: no temporary file left"

# one case each of the issue's bad input, in a native dump: a one-line
# message 'granum state: FILE:LINE: ...', exit 1, no row for the snapshot
H='ITEM: TIMESTEP\n1\nITEM: BOX pp pp pp\n0 2\n0 2\n0 2\nITEM: PARTICLES 2 id x y z radius\n1 1 1 1 0.5\n2 1 1 0 0.5\n'
bad_case() { # bad_case NAME LINE MESSAGE-SUBSTRING CONTACT-SECTION
  printf "$H$4" > "$TMPD/bad.dump"
  run "$GRANUM" state --only step,p "$TMPD/bad.dump"
  [ "$rc" -eq 1 ] && [ "$(wc -l < "$TMPD/err")" -eq 1 ] &&
    grep -q "^granum state: $TMPD/bad.dump:$2: .*$3" "$TMPD/err" &&
    [ "$(grep -vc '^#' "$TMPD/out")" -eq 1 ]
  ok $? "$1: exit 1, one line 'FILE:$2: ...$3', no row ($(cat "$TMPD/err"))"
}
bad_case "too few fields" 11 "expected 5 fields, found 4" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 0 0\n'
bad_case "too many fields" 11 "expected 5 fields, found 6" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 0 0 1 7\n'
bad_case "non-numeric" 11 "column fy: 'x' is not a number" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 0 x 1\n'
bad_case "decimal comma" 11 "column fz: '1,5' is not a number" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 0 0 1,5\n'
bad_case "NaN" 11 "column fy: non-finite value 'NaN'" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 0 NaN 1\n'
bad_case "Inf" 11 "column fz: non-finite value '-inf'" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 0 0 -inf\n'
bad_case "unknown id" 11 "column id2: particle id 3 is not among the particles" \
  'ITEM: CONTACTS 1 id1 id2 fx fy fz\n1 3 0 0 1\n'
bad_case "truncated last snapshot" 11 "truncated snapshot: 2 contact rows announced at line 10, 1 found" \
  'ITEM: CONTACTS 2 id1 id2 fx fy fz\n1 2 0 0 1\n'
awk 'NR == 40 { $2 = 999 } 1' "$ex" > "$TMPD/badid.dump"
run "$GRANUM" state "$TMPD/badid.dump"
[ "$rc" -eq 1 ] && grep -q ":40: column id2: particle id 999 is not among" "$TMPD/err"
ok $? "unknown id: exit 1 at line 40"
printf 'ITEM: TIMESTEP\n1\nITEM: BOX pp pp pp\n0 1\n0 1\n0 1\nITEM: PARTICLES 0 id x y z radius\nITEM: CONTACTS 0 id1 id2 fx fy fz\n' > "$TMPD/empty.dump"
run "$GRANUM" state "$TMPD/empty.dump"
[ "$rc" -eq 1 ] && grep -q "empty.dump:7: empty snapshot: no particles" "$TMPD/err"
ok $? "empty snapshot: exit 1 at line 7"
# a reader that passes an empty snapshot on (LAMMPS, NUMBER OF ATOMS 0):
# bad input too (exit 1), not a numerical failure
printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n' > "$TMPD/la.dump"
printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ENTRIES index c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9] c_pl[10] c_pl[11] c_pl[12] c_pl[13] c_pl[14] c_pl[15]\n' > "$TMPD/lp.dump"
run "$GRANUM" state -F lammps --preset lammps-hooke --contacts "$TMPD/lp.dump" "$TMPD/la.dump"
[ "$rc" -eq 1 ] && grep -q "^granum state: $TMPD/la.dump:5: empty snapshot: no particles" "$TMPD/err"
ok $? "LAMMPS snapshot of 0 atoms: exit 1, 'FILE:5: empty snapshot' ($(cat "$TMPD/err"))"
: > "$TMPD/nothing.dump"
run "$GRANUM" state "$TMPD/nothing.dump"
[ "$rc" -eq 1 ] && grep -q "^granum state: $TMPD/nothing.dump: no snapshot in the input" "$TMPD/err"
ok $? "empty file: exit 1, 'FILE: no snapshot in the input'"
run sh -c "printf '# a comment\n\n' | '$GRANUM' state"
[ "$rc" -eq 1 ] && grep -q "^granum state: <stdin>: no snapshot in the input" "$TMPD/err"
ok $? "comment-only stdin: exit 1, '<stdin>: no snapshot in the input'"
printf 'ITEM: TIMESTEP\n1\nITEM: BOX pp pp pp\n0 2\n0 2\n0 2\nITEM: PARTICLES 1 id x y z radius\n1 1 1 1 0.5\nITEM: CONTACTS 0 id1 id2 fx fy fz\n' > "$TMPD/zero.dump"
run "$GRANUM" state --only C,phi_r,p,Fxx,flags --no-header "$TMPD/zero.dump"
[ "$rc" -eq 0 ] && [ "$(cat "$TMPD/out")" = "$(printf '0\t1\t0\tnan\t37')" ]
ok $? "zero contacts: a row with C 0, phi_r 1, p 0, fabric nan, flags 1+4+32 (got $(cat "$TMPD/out"))"
run "$GRANUM" state "$TMPD/does-not-exist.dump"
[ "$rc" -eq 1 ]; ok $? "missing file: exit 1"

# usage errors: exit 2, every error reported
run "$GRANUM" state --only step,nosuch --cmin 0 --mu -1 --strong-tol 1 "$ex"
[ "$rc" -eq 2 ] && grep -q "no column 'nosuch'" "$TMPD/err" &&
  grep -q -- "--cmin" "$TMPD/err" && grep -q -- "--mu" "$TMPD/err" &&
  grep -q -- "--strong-tol" "$TMPD/err"
ok $? "usage errors: exit 2, all reported"

# an independent reference: a random polydisperse dump (three snapshots:
# contact points, walls and open contacts, kinetic stress; normal and
# tangential parts; given branch vectors) whose every column numpy computed
# from the dump text (tests/gen/state-random.py; tolerances in
# tests/tools/state-ref.awk)
rnd="$top_srcdir/tests/data/state-random.dump"
run "$GRANUM" state --mu 0.4 --k 1000 "$rnd"
[ "$rc" -eq 0 ] && awk -f "$top_srcdir/tests/tools/state-ref.awk" \
  "$top_srcdir/tests/data/state-random.ref" "$TMPD/out" > "$TMPD/cmp"
ok $? "random dump: every column = numpy's ($(tail -n 1 "$TMPD/cmp"))"
diag "$TMPD/cmp"
run "$GRANUM" state --single-pass --only step,N4,M4,Cstar,phi_r,nustar "$rnd"
[ "$rc" -eq 0 ] && awk -f "$top_srcdir/tests/tools/state-ref.awk" \
  "$top_srcdir/tests/data/state-random-single.ref" "$TMPD/out" > "$TMPD/cmp"
ok $? "random dump, --single-pass: rattler columns = numpy's ($(tail -n 1 "$TMPD/cmp"))"
# the rattler cascade matters there: iterative and single pass differ
[ "$(column N4 "$top_srcdir/tests/data/state-random.ref" | head -n 1)" != \
  "$(column N4 "$top_srcdir/tests/data/state-random-single.ref" | head -n 1)" ]
ok $? "random dump: the iterative removal removes more than one pass"
run "$GRANUM" state --progress --only step "$ex"
[ "$rc" -eq 0 ] && grep -q "granum state: 2 snapshots, done" "$TMPD/err"
ok $? "--progress: a progress line on stderr"
# every column is documented in the OUTPUT section of the man page
missing=""
sed -n '/^\.SH OUTPUT/,/^\.SH "EXIT/p' "$top_srcdir/man/granum-state.1" |
  sed 's/\\f[BIRP]//g; s/\\-/-/g' | grep -E '^\.(B|BR|TP) ' > "$TMPD/outsec"
# shellcheck disable=SC2046
missing=$(words_missing "$TMPD/outsec" $("$GRANUM" state --list-columns))
[ -z "$missing" ]; ok $? "granum-state.1 OUTPUT names every column${missing:+ (missing:$missing)}"
run "$GRANUM" state --list-columns
[ "$rc" -eq 0 ] && [ "$(head -n 1 "$TMPD/out")" = step ]; ok $? "--list-columns"
# the rattler rule on a loose packing: the example's lattice with its x
# contacts only (each particle in a periodic ring of three: 2 contacts, as a
# frictional packing below C = 4 might have).  The default, iterated
# four-contact rule removes every particle: C* nan, phi_r 1, flag 32, and a
# '# warning:' line and a stderr warning say so; --cmin 2 --single-pass
# (YADE's skipFree) keeps them all: C* = 2, phi_r = 0 by counting.
awk 'NR > 118 { exit } /^ITEM: CONTACTS/ { print "ITEM: CONTACTS 27 id1 id2 fx fy fz"; c = 1; next }
     c && $3 == 0 { next } { print }' "$ex" > "$TMPD/chains.dump"
[ "$(sed -n '/^ITEM: CONTACTS/,$p' "$TMPD/chains.dump" | grep -c ' 2 0\.0 0$')" -eq 27 ]; ok $? "chains dump: 27 x contacts"
run "$GRANUM" state --only N4,Cstar,phi_r,flags "$TMPD/chains.dump"
[ "$rc" -eq 0 ]; ok $? "frictional-like packing: exit 0 ($rc)"
[ "$(value Cstar 1 "$TMPD/out")" = nan ] && near "$(value phi_r 1 "$TMPD/out")" 1 0 &&
  [ $(( $(value flags 1 "$TMPD/out") & 32 )) -eq 32 ]
ok $? "default rule on 2 contacts a particle: C* nan, phi_r 1, flag 32"
grep -q '^# warning: the rattler rule (fewer than 4 contacts, iterated) removed every particle in 1 of 1 snapshots (the first at step 0)' "$TMPD/out"
ok $? "the table says so in a '# warning:' line (warned of on stderr too)"
grep -q -- '--cmin 2 --single-pass' "$TMPD/out"; ok $? "and names the frictional convention"
grep -q '^granum state: warning: the rattler rule .* removed every particle' "$TMPD/err"
ok $? "a warning on stderr"
run "$GRANUM" state --cmin 2 --single-pass --only N4,Cstar,phi_r "$TMPD/chains.dump"
[ "$(value N4 1 "$TMPD/out")" = 27 ] && near "$(value Cstar 1 "$TMPD/out")" 2 0 &&
  near_abs "$(value phi_r 1 "$TMPD/out")" 0 0 && ! grep -qE '^# (note|warning):' "$TMPD/out" && [ ! -s "$TMPD/err" ]
ok $? "--cmin 2 --single-pass: N4 27, C* = 2, phi_r 0, no note, no warning"
run "$GRANUM" state --only Cstar "$ex"
! grep -qE '^# (note|warning):' "$TMPD/out" && [ ! -s "$TMPD/err" ]; ok $? "no note where rattler-free particles are left"
# ---- box and strain: boxes of known deformation (closed forms) ----------
# Two spheres in a box deformed from 10 x 10 x 10: step 0 the reference,
# 100 uniaxial along z to Lz = 9 (e_zz = ln(10/9)), 200 Lz = 8, 300 back to
# Lz = 10 (0 again: the true strain returns), 400 isotropic to 9.5 (each
# e = ln(10/9.5), eps_v = 3 ln(10/9.5), eps_dev 0), 500 D2 Lx = 10.5,
# Lz = 10/1.05 (e = (-ln 1.05, 0, ln 1.05), eps_v 0, eps_dev sqrt(3) ln 1.05),
# 600 a tilt xz = 1 on Lz = 10: simple shear g = 0.1, e_xz =
# -asinh(g/2)/sqrt(1 + g^2/4) (gn_state.h).  The reference values are those
# closed forms evaluated with Python's decimal module at 40 digits (when the
# test was written), rounded to 17.
sbox() { # step lx ly lz [xz]
  printf 'ITEM: TIMESTEP\n%s\nITEM: BOX pp pp pp\n0 %s\n0 %s\n0 %s\n' "$1" "$2" "$3" "$4"
  [ -n "$5" ] && printf 'ITEM: TILT xy xz yz\n0 %s 0\n' "$5"
  printf 'ITEM: PARTICLES 2 id x y z radius\n1 1 1 1 0.6\n2 2 1 1 0.6\n'
  printf 'ITEM: CONTACTS 1 id1 id2 fx fy fz\n2 1 1 0 0\n'
}
{ sbox 0 10 10 10; sbox 100 10 10 9; sbox 200 10 10 8; sbox 300 10 10 10
  sbox 400 9.5 9.5 9.5; sbox 500 10.5 10 9.523809523809524; sbox 600 10 10 10 1; } > "$TMPD/box.dump"
cols=step,nu,Lx,Lz,xz,exx,eyy,ezz,exz,eps_v,eps_dev
run "$GRANUM" state --only $cols "$TMPD/box.dump"
[ "$rc" -eq 0 ] && [ "$(value step 7 "$TMPD/out")" = 600 ]; ok $? "strain columns: 7 rows"
near_abs "$(value ezz 1 "$TMPD/out")" 0 0 && near_abs "$(value eps_v 1 "$TMPD/out")" 0 0
ok $? "the first snapshot is the default reference: strain 0"
u=0.10536051565782630 # ln(10/9)
near "$(value ezz 2 "$TMPD/out")" "$u" 4e-16 && near "$(value eps_v 2 "$TMPD/out")" "$u" 4e-16 &&
  near "$(value eps_dev 2 "$TMPD/out")" "$u" 4e-16 && near_abs "$(value exx 2 "$TMPD/out")" 0 0
ok $? "uniaxial Lz 10 -> 9: ezz = eps_v = eps_dev = ln(10/9), exx = 0"
near "$(value eps_dev 3 "$TMPD/out")" 0.22314355131420976 4e-16 # ln(10/8)
ok $? "Lz = 8: eps_dev = ln(10/8)"
near_abs "$(value ezz 4 "$TMPD/out")" 0 0 && near_abs "$(value eps_dev 4 "$TMPD/out")" 0 0
ok $? "back to Lz = 10: the true strain returns to 0"
near "$(value exx 5 "$TMPD/out")" 0.051293294387550533 4e-16 && # ln(10/9.5)
  near "$(value eps_v 5 "$TMPD/out")" 0.15387988316265160 4e-16 &&
  near_abs "$(value eps_dev 5 "$TMPD/out")" 0 1e-17
ok $? "isotropic 9.5: e = ln(10/9.5) each, eps_v = 3 e, eps_dev 0"
# (Lz = 9.523809523809524 is 10/1.05 to 16 digits: 1e-15)
near "$(value exx 6 "$TMPD/out")" -0.048790164169432003 1e-15 && # ln(1.05)
  near "$(value ezz 6 "$TMPD/out")" 0.048790164169432003 1e-15 &&
  near_abs "$(value eps_v 6 "$TMPD/out")" 0 4e-16 &&
  near "$(value eps_dev 6 "$TMPD/out")" 0.084507043251082802 1e-15
ok $? "D2: e = (-ln 1.05, 0, ln 1.05), eps_v 0, eps_dev = sqrt(3) ln 1.05"
sh=-0.049916832976982327 # -asinh(0.05)/sqrt(1.0025)
[ "$(value xz 7 "$TMPD/out")" = 1 ] && near "$(value exz 7 "$TMPD/out")" "$sh" 1e-14 && near_abs "$(value eps_v 7 "$TMPD/out")" 0 0
ok $? "tilt xz = 1: simple shear 0.1, exz = -asinh(0.05)/sqrt(1.0025), eps_v 0"
# eps_v = ln(nu/nu0) (the model's definition) from the table's own nu
awk -F'\t' '/^#/ { next } !h { for (k = 1; k <= NF; k++) c[$k] = k; h = 1; next }
  !n0 { n0 = $c["nu"] } { printf "%.17g %s\n", log($c["nu"] / n0), $c["eps_v"] }' "$TMPD/out" | near_rows 1e-14 1e-16
ok $? "eps_v = ln(nu/nu0) on every row"
grep -q '^# strain: true (Hencky) strain .* the first snapshot of the input, compression positive' "$TMPD/out"
ok $? "the table names the strain's measure, reference and sign"
# --strain-ref STEP: the rows before it come out after it is read, in order
run "$GRANUM" state --strain-ref 100 --only $cols "$TMPD/box.dump"
[ "$rc" -eq 0 ] && [ "$(column step "$TMPD/out" | tr '\n' ' ')" = "0 100 200 300 400 500 600 " ] &&
  near "$(value ezz 1 "$TMPD/out")" "-$u" 4e-16 && near_abs "$(value ezz 2 "$TMPD/out")" 0 0 &&
  near "$(value ezz 3 "$TMPD/out")" 0.11778303565638345 4e-16 # ln(9/8)
ok $? "--strain-ref 100: rows in order, ezz = -ln(10/9), 0, ln(9/8)"
grep -q 'against the snapshot at step 100' "$TMPD/out"; ok $? "--strain-ref STEP named in the table"
run "$GRANUM" state --strain-ref 150 --only $cols "$TMPD/box.dump"
[ "$rc" -eq 1 ] && grep -q '^granum state: --strain-ref 150: no snapshot at that step' "$TMPD/err" &&
  ! grep -q '^[0-9]' "$TMPD/out" && tail -n 1 "$TMPD/out" | grep -q '^# incomplete:'
ok $? "--strain-ref STEP not in the input: exit 1, no row, '# incomplete:'"
# --strain-ref FILE: the first snapshot of another dump
sbox 7 10 10 8 > "$TMPD/ref.dump"
run "$GRANUM" state --strain-ref "$TMPD/ref.dump" --only $cols "$TMPD/box.dump"
[ "$rc" -eq 0 ] && near "$(value ezz 1 "$TMPD/out")" -0.22314355131420976 4e-16 && # ln(8/10)
  near_abs "$(value ezz 3 "$TMPD/out")" 0 0
ok $? "--strain-ref FILE: Lz0 = 8 from its first snapshot"
run "$GRANUM" state --strain-ref "$TMPD/nothere.dump" --only $cols "$TMPD/box.dump"
[ "$rc" -eq 1 ] && grep -q 'nothere.dump.*--strain-ref' "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "--strain-ref FILE missing: exit 1, the file named, no table"
run "$GRANUM" state --only step,Lz,p "$TMPD/box.dump"
! grep -q '^# strain:' "$TMPD/out"; ok $? "no strain column asked: no strain line"

# a box that is not periodic along z (LAMMPS pp pp ff): flag 256, a
# '# warning:' naming the axis and a warning; the periodic example has neither
# (the test above: no note, empty stderr)
fixed_dump="$TMPD/fixed.dump"
sed 's/^ITEM: BOX pp pp pp$/ITEM: BOX pp pp ff/' "$ex" > "$fixed_dump"
run "$GRANUM" state --only nu,flags "$TMPD/fixed.dump"
[ "$rc" -eq 0 ] && [ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 256 ] &&
  [ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 256 ]
ok $? "box not periodic along z: flag 256 in every row"
grep -q '^# warning: the box is not periodic along z .* in 2 of 2 snapshots: V is the box volume' "$TMPD/out"
ok $? "a '# warning:' line names the axis and the snapshots"
grep -q '^granum state: warning: the box is not periodic along z' "$TMPD/err"
ok $? "and a warning on stderr"
run "$GRANUM" state --only nu,flags "$ex"
[ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 0 ]; ok $? "periodic box: no flag 256"

# --region on the example lattice (spheres r = 1/2 at the integer points of
# the periodic box [0,3)^3; forces 2, 1, 1 along x, y, z), by hand:
#  - slab z 0:1: the layer z = 0 has half of each sphere inside (the other
#    half below 0, i.e. at the top of the box), the layer z = 1 the lower
#    half: N = 9 x (1/2 + 1/2) = 9, V = 9, nu = pi/6; by centre the 9 of
#    the layer z = 0.  Contacts: the 9 z-branches 0 -> 1 inside, the x and
#    y branches of the layer z = 0 inside (18), those of z = 1 not (hi is
#    open), the 9 branches 2 -> 3 across the face touch 0 only: 27
#    contacts, sxx = 9 x 2 x 1 / 9 = 2, syy = szz = 1: the global state;
#  - slab z 0.5:1.5: N = 9 halves of two layers, nu = pi/6; the 18 z
#    branches 0 -> 1 and 1 -> 2 half inside: szz = 18 x 1/2 / 9 = 1.
pi6=0.52359877559829882
for w in volume centre; do
  run "$GRANUM" state --region slab:z:0:1 --weight $w \
    --only N,V,nu,C,sxx,syy,szz,Fzz,contacts,flags "$ex"
  [ "$rc" -eq 0 ] && near "$(value N 1 "$TMPD/out")" 9 1e-12 &&
    near "$(value V 1 "$TMPD/out")" 9 0 && near "$(value nu 1 "$TMPD/out")" $pi6 1e-12 &&
    near "$(value C 1 "$TMPD/out")" 6 1e-12 && near "$(value sxx 1 "$TMPD/out")" 2 1e-12 &&
    near "$(value syy 1 "$TMPD/out")" 1 1e-12 && near "$(value szz 1 "$TMPD/out")" 1 1e-12 &&
    near "$(value Fzz 1 "$TMPD/out")" 0.33333333333333333 1e-12 &&
    [ "$(value contacts 1 "$TMPD/out")" = 27 ]
  ok $? "--region slab:z:0:1 --weight $w: N 9, V 9, nu pi/6, C 6, sigma diag(2,1,1), 27 contacts"
done
grep -q '^# region: slab:z:0:1; V its volume; particles weighted by their centre' "$TMPD/out"
ok $? "the region and the weighting in the provenance"
run "$GRANUM" state --region :,:,0.5:1.5 --only N,nu,szz,sxx "$ex"
near "$(value N 1 "$TMPD/out")" 9 1e-12 && near "$(value nu 1 "$TMPD/out")" $pi6 1e-12 &&
  near "$(value szz 1 "$TMPD/out")" 1 1e-12 && near "$(value sxx 1 "$TMPD/out")" 2 1e-12
ok $? "--region :,:,0.5:1.5: halves of two layers, branches half inside: the same state"
run "$GRANUM" state --region 0.5:1.5,0.5:1.5,0.5:1.5 --only N,nu "$ex"
# the cube around the lattice's cell centre: 8 spheres cut to an octant
# each, the exact corner volume: N = 8/8 = 1, nu = (pi/6) / 1
near "$(value N 1 "$TMPD/out")" 1 1e-12 && near "$(value nu 1 "$TMPD/out")" $pi6 1e-12
ok $? "a unit cube around a cell centre: 8 octants, N = 1, nu = pi/6 (exact corners)"
run "$GRANUM" state --region 0.2:0.8,0.2:0.8,0.2:0.8 --weight centre --only N,nu,C,flags "$ex"
[ "$rc" -eq 0 ] && near_abs "$(value N 1 "$TMPD/out")" 0 0 && [ "$(value C 1 "$TMPD/out")" = nan ] &&
  [ $(( $(value flags 1 "$TMPD/out") & 512 )) -eq 512 ] &&
  [ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 0 ]
ok $? "no centre in the region: N 0, C nan, flag 512 (and no flag 256)"
run "$GRANUM" state --volume 54 --only V,nu,p "$ex"
near "$(value V 1 "$TMPD/out")" 54 0 && near "$(value nu 1 "$TMPD/out")" 0.26179938779914941 1e-12 &&
  near "$(value p 1 "$TMPD/out")" 0.66666666666666667 1e-12
ok $? "--volume 54 (twice the box): V 54, nu pi/12, p 2/3"
run "$GRANUM" state --volume 27 --only flags "$fixed_dump"
[ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 0 ] && ! grep -qE '^# (note|warning):' "$TMPD/out" && [ ! -s "$TMPD/err" ]
ok $? "--volume on a box with walls: no flag 256, no note, no warning"
run "$GRANUM" state --region slab:z:0:2 --only flags "$fixed_dump"
[ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 0 ] && ! grep -qE '^# (note|warning):' "$TMPD/out"
ok $? "--region on a box with walls: no flag 256, no note"
run "$GRANUM" state --region :,:,1:5 "$fixed_dump"
[ "$rc" -eq 1 ] && grep -q 'not inside the box along z (1:5; the box 0:3)' "$TMPD/err"
ok $? "a region beyond the walls: exit 1, the axis and both extents named"
for bad in "--region 1:0,:,:" "--region slab:q:0:1" "--weight mass" "--volume -1" \
           "--volume 5 --region slab:z:0:1"; do
  run "$GRANUM" state $bad "$ex"
  [ "$rc" -eq 2 ]; ok $? "usage error: $bad (exit 2)"
done
# against granum cg: Heaviside bins are the centre weighting with branch
# fractions (gn_cg's line integral): slab k of granum state --weight centre
# must equal cell k of granum cg --kernel heaviside --profile z:4 in nu, C,
# the contact + boundary stress and the fabric of Eq. 15 (snapshot 20 of
# the random dump: no velocities, so no kinetic part on either side)
rd="$top_srcdir/tests/data/state-random.dump"
"$GRANUM" cg --kernel heaviside --profile z:4 --only nu,C,sxx,szz,sxz,Fvxx,Fvxz "$rd" \
  2> /dev/null | grep -v '^#' | grep -v '^$' | awk 'NR > 5 && NR <= 9' > "$TMPD/cg"
[ "$(wc -l < "$TMPD/cg")" -eq 4 ]; ok $? "granum cg: the 4 cells of snapshot 20"
: > "$TMPD/st"
for k in 0 1 2 3; do
  lo=$(awk -v k=$k 'BEGIN { printf "%.17g", k * 4.4000000000000004 / 4 }')
  hi=$(awk -v k=$k 'BEGIN { printf "%.17g", (k + 1) * 4.4000000000000004 / 4 }')
  "$GRANUM" state --region "slab:z:$lo:$hi" --weight centre \
    --only nu,C,sxx,szz,sxz,Fvxx,Fvxz "$rd" 2> /dev/null | grep -v '^#' | sed -n 3p >> "$TMPD/st"
done
bad=0
for k in 1 2 3 4; do
  set -- $(sed -n "${k}p" "$TMPD/cg") $(sed -n "${k}p" "$TMPD/st")
  [ $# -eq 14 ] || bad=$((bad + 1))
  for c in 1 2 3 4 5 6 7; do
    eval "a=\${$c} b=\${$((c + 7))}"
    near_abs "$a" "$b" "$(awk -v x="$b" 'BEGIN { if (x < 0) x = -x; printf "%.17g", 1e-12 * (x + 1) }')" || bad=$((bad + 1))
  done
done
[ "$bad" -eq 0 ]; ok $? "4 slabs: granum state --region = granum cg heaviside cells (nu, C, sxx, szz, sxz, Fvxx, Fvxz to 1e-12; $bad differ)"
# issue 9: finite input whose stress overflows (lib.sh's ov_stress: forces
# 1e100 on a box of 1e-104, sigma ~ f l / V > 1e308) -- exit 3 naming the
# step and the column, no row with inf passed off as a number
{ echo 'ITEM: FORMAT granum 1'; ov_stress 0; } >"$TMPD/ov.dump"
run "$GRANUM" state "$TMPD/ov.dump"
[ $rc -eq 3 ] && grep -q "ov.dump: step 0: .* overflows" "$TMPD/err" && ! grep -v '^#' "$TMPD/out" | grep -qi inf &&
  [ "$(grep -vc '^#' "$TMPD/out")" -eq 1 ]
ok $? "a stress that overflows: exit 3, step and column named, no row (only the names line)"
# ... and one that overflows in both signs (lib.sh's ov_cancel: inf - inf):
# before, sxx and p printed nan with exit 0, as a missing value
{ snap3 0; ov_cancel 1; } >"$TMPD/ovc.dump"
run "$GRANUM" state --only step,sxx,p "$TMPD/ovc.dump"
ovcheck "state: a stress sum that overflows in both signs (inf - inf)" '^0	'
# issue 9 (make fuzz, an HDF5 file that hung): the duplicate-id check's
# hash probe took its mask from the buffer's size, which a compact-id
# snapshot before had set to 513 (mask 512: two reachable slots) -- three
# spread ids then probed for ever; each snapshot's ids checked, in bounded
# time (timeout 60 s)
printf 'ITEM: TIMESTEP\n0\nITEM: BOX pp pp pp\n0 10\n0 10\n0 10\nITEM: PARTICLES 2 id x y z radius\n1 1 1 1 0.5\n513 5 5 5 0.5\nITEM: CONTACTS 0 id1 id2 fx fy fz\nITEM: TIMESTEP\n1\nITEM: BOX pp pp pp\n0 10\n0 10\n0 10\nITEM: PARTICLES 3 id x y z radius\n1 1 1 1 0.5\n5000 5 5 5 0.5\n10000 8 8 8 0.5\nITEM: CONTACTS 0 id1 id2 fx fy fz\n' >"$TMPD/mask.dump"
if command -v timeout >/dev/null 2>&1; then
  run timeout 60 "$GRANUM" state --only step,N --no-header "$TMPD/mask.dump"
  [ $rc -eq 0 ] && [ "$(printf '0\t2\n1\t3')" = "$(cat "$TMPD/out")" ]
  ok $? "ids 1, 513 then 1, 5000, 10000: both snapshots, no endless probe (exit $rc)"
else
  skip "no timeout(1)"
fi
# --region in a triclinic periodic cell (tests/data/lammps/tri-*: LAMMPS
# 29Sep2021, xy 0.7, xz -0.5, yz 0.6, 5 snapshots): two slabs along x, y
# or z that wrap the period, and the 8 boxes of a 2 x 2 x 2 partition,
# each partition of the cell: their N, nu V, M and sigma V add up to the
# whole-cell state (computed without a region) to 1e-12, every snapshot
d="$top_srcdir/tests/data/lammps"
tri() { "$GRANUM" state --preset lammps-hooke --contacts "$d/tri-pairs.%.dump.gz" --no-header \
  --only N,nu,M,szz,sxy,sxz,syz,V "$@" "$d/tri-atoms.%.dump.gz" | grep -v '^#'; }
tri > "$TMPD/tri-all"
[ "$(wc -l < "$TMPD/tri-all")" -eq 5 ]; ok $? "the triclinic dump: 5 snapshots"
# the cell: 0..5 along each axis (the bounds less the tilts' bounding box)
parts() { # a list of regions: the sums of their states against tri-all
  : > "$TMPD/tri-parts"
  for r in "$@"; do tri --region "$r" >> "$TMPD/tri-parts" || return 1; done
  awk -v n=$# 'NR == FNR { for (k = 1; k <= NF; k++) a[FNR, k] = $k; rows = FNR; next }
    { r = (FNR - 1) % rows + 1; V = $8; s[r, 1] += $1; s[r, 2] += $2 * V; s[r, 3] += $3
      for (k = 4; k <= 7; k++) s[r, k] += $k * V }
    END { bad = 0; for (r = 1; r <= rows; r++) { V = a[r, 8]
      ref[1] = a[r, 1]; ref[2] = a[r, 2] * V; ref[3] = a[r, 3]
      for (k = 4; k <= 7; k++) ref[k] = a[r, k] * V
      for (k = 1; k <= 7; k++) { d = s[r, k] - ref[k]; if (d < 0) d = -d
        t = ref[k] < 0 ? -ref[k] : ref[k]; if (!(d <= 1e-12 * (t > 1 ? t : 1))) bad++ } }
      exit bad != 0 || FNR != n * rows }' "$TMPD/tri-all" - < "$TMPD/tri-parts"
}
parts slab:x:1:3.75 slab:x:3.75:6; ok $? "two x slabs across the periodic face: N, nu V, M, sigma V add up (1e-12)"
parts slab:y:-1:2.5 slab:y:2.5:4; ok $? "two y slabs: the same"
parts slab:z:1.5:4 slab:z:4:6.5; ok $? "two z slabs: the same"
set --
for x in 1:3.75 3.75:6; do for y in -1:2.5 2.5:4; do for z in 1.5:4 4:6.5; do set -- "$@" "$x,$y,$z"; done; done; done
parts "$@"; ok $? "the 8 boxes of a 2 x 2 x 2 partition: the same"
run "$GRANUM" state --preset lammps-hooke --contacts "$d/tri-pairs.%.dump.gz" --region slab:z:1:7 "$d/tri-atoms.%.dump.gz"
[ "$rc" -eq 1 ] && grep -q "longer than the periodic box" "$TMPD/err"; ok $? "a slab longer than the period: refused"
# --only's names (cli_only_columns, shared with cg and polar): an unknown name and a
# list with an empty name are usage errors naming them, nothing on stdout
run "$GRANUM" state --only p,nope "$ex"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum state: --only: no column 'nope' (--list-columns lists them)" "$TMPD/err"
ok $? "--only p,nope: exit 2 naming nope ($(head -1 "$TMPD/err"))"
run "$GRANUM" state --only "p,,nu" "$ex"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum state: --only: 'p,,nu' is not a comma list of column names" "$TMPD/err"
ok $? "--only p,,nu: exit 2 naming the list ($(head -1 "$TMPD/err"))"
# An atom dump without --contacts (dump custom ... id type x y z radius vx vy
# vz mass): read without contacts, flag 2048; nu and pkin from the particles
# against awk on the dump (sum 4/3 pi r^3 / V; sum m |v|^2 / (3V), V = 27);
# every contact column nan, not the 0 of a packing without contacts, and no
# rattler warning (the analysis is not done).  The binary before this change
# refused the file ("needs the atom dump and the contact dump").
la="$top_srcdir/tests/data/lammps/hooke-atoms.dump.gz"
ref=$(gzip -dc "$la" | awk 'NR > 9 { nu += 4 / 3 * 3.14159265358979324 * $5 ^ 3; pk += $9 * ($6 ^ 2 + $7 ^ 2 + $8 ^ 2) } END { printf "%.17g %.17g", nu / 27, pk / 81 }')
run "$GRANUM" state --only step,nu,pkin,M,contacts,C,Cstar,phi_r,p,sxx,Fxx,fnmean,flags --no-header "$la"
set -- $(cat "$TMPD/out")
[ $rc -eq 0 ] && [ "$1" = 200 ] && [ "${13}" = 2064 ] &&
  oneline "$TMPD/err" "granum state: warning: $la: the contacts were not read (an atom dump without --contacts): M, contacts, C, Cstar, phi_r, p, sxx, Fxx and fnmean are nan (flag 2048); give the contact dump with --contacts FILE"
ok $? "no --contacts: exit 0, step 200, flags 2048 + 16 (fnmean without --mu), one warning on stderr naming the file and the nan columns ($(cat "$TMPD/out" "$TMPD/err"))"
near "$2" "${ref% *}" 1e-14; ok $? "no --contacts: nu = sum V_p / V ($2, awk ${ref% *})"
near "$3" "${ref#* }" 1e-14; ok $? "no --contacts: pkin = sum m v^2 / 3V ($3, awk ${ref#* })"
[ "$4 $5 $6 $7 $8 $9 ${10} ${11} ${12}" = "nan nan nan nan nan nan nan nan nan" ]
ok $? "no --contacts: M contacts C Cstar phi_r p sxx Fxx fnmean nan ($4 $5 $6 $7 $8 $9 ${10} ${11} ${12})"
run "$GRANUM" state "$la"
grep -q "^# warning: the contacts were not read (an atom dump without --contacts) in 1 of 1 snapshots (the first at step 200): .*(flag 2048)" "$TMPD/out" &&
  ! grep -q "flag 32" "$TMPD/out" && oneline "$TMPD/err" "warning: $la: the contacts were not read"
ok $? "no --contacts: a '# warning' says why (columns that need the contacts asked), the unread warning alone on stderr, no flag-32 note or warning"
# a column map without --contacts is an option given in vain: a usage error
# (exit 2) before anything is read
run "$GRANUM" state --map wall=f_w "$la"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum state: --map wall=f_w: a column map for reading the contacts, but no --contacts FILE is given" "$TMPD/err"
ok $? "no --contacts with --map wall=: a usage error, exit 2 ($rc: $(cat "$TMPD/err"))"
# the flag-32 note says what applies: the rule already given is not
# suggested again.  Two snapshots of isolated pairs (every particle has 1
# contact: a rattler under --cmin 2), then one with no contact at all (a
# gas: all rattlers under any rule, expected, no warning)
{ printf 'ITEM: FORMAT granum 1\n'
  for t in 0 1; do
    printf 'ITEM: TIMESTEP\n%s\nITEM: BOX pp pp pp\n0 10\n0 10\n0 10\n' $t
    printf 'ITEM: PARTICLES 4 id x y z radius\n1 1 1 1 0.5\n2 2 1 1 0.5\n3 5 5 5 0.5\n4 6 5 5 0.5\n'
    printf 'ITEM: CONTACTS 2 id1 id2 fx fy fz\n1 2 -1 0 0\n3 4 -1 0 0\n'
  done
  printf 'ITEM: TIMESTEP\n2\nITEM: BOX pp pp pp\n0 10\n0 10\n0 10\n'
  printf 'ITEM: PARTICLES 4 id x y z radius\n1 1 1 1 0.4\n2 2 1 1 0.4\n3 5 5 5 0.4\n4 6 5 5 0.4\n'
  printf 'ITEM: CONTACTS 0 id1 id2 fx fy fz\n'; } > "$TMPD/pairs.dump"
run "$GRANUM" state --cmin 2 --single-pass --only step,C,Cstar,flags "$TMPD/pairs.dump"
grep -q "^# warning: the rattler rule (fewer than 2 contacts, single pass) removed every particle in 3 of 3 snapshots (the first at step 0): .*; 1 of them has no contact at all (flag 1: a gas)" "$TMPD/out" &&
  ! grep -q "try --" "$TMPD/out" "$TMPD/err" && grep -q "too few contacts even for this rule" "$TMPD/err"
ok $? "flag 32 under --cmin 2 --single-pass: no '--cmin 2 --single-pass' hint, the gas snapshot said ($(cat "$TMPD/err"))"
run "$GRANUM" state --cmin 2 --only step,C,Cstar,flags "$TMPD/pairs.dump"
grep -q "try --single-pass (with --cmin 2" "$TMPD/err" && ! grep -q "try --cmin" "$TMPD/err"
ok $? "flag 32 under --cmin 2: only --single-pass suggested ($(cat "$TMPD/err"))"
run "$GRANUM" state --cmin 7 "$ex"
grep -q "try --cmin 2 --single-pass" "$TMPD/err"; ok $? "flag 32 under --cmin 7 (iterated): both suggested"
# snapshots without any contact only (a gas): the note, no warning
sed -n '1p;/^2$/,$p' "$TMPD/pairs.dump" | sed '2i ITEM: TIMESTEP' > "$TMPD/gas.dump"
run "$GRANUM" state --only step,C,Cstar,flags --no-header "$TMPD/gas.dump"
[ $rc -eq 0 ] && [ "$(cat "$TMPD/out")" = "2	0	nan	33" ] && [ ! -s "$TMPD/err" ]
ok $? "a gas snapshot (no contact, flag 1 + 32): no warning on stderr ($(cat "$TMPD/out" "$TMPD/err"))"
run "$GRANUM" state "$TMPD/gas.dump"
grep -q "^# note: the rattler rule .* 1 of 1 snapshots .*; none of them has any contact (flag 1: a gas), where every particle is a rattler under any rule$" "$TMPD/out"
ok $? "a gas snapshot: the '# note' says why, no hint"
# a compression series (the demo's): snapshots without a backbone under the
# rule (the pairs above, steps 200..202) and snapshots with one (the lattice,
# C = 6, steps 0 and 100): expected states of an unjammed gas, the '# note'
# says so, no warning on stderr (the binary before warned of the demo's 51
# gas snapshots)
{ cat "$ex"; sed '1d; s/^\([012]\)$/20\1/' "$TMPD/pairs.dump"; } > "$TMPD/series.dump"
run "$GRANUM" state --only step,C,Cstar,flags "$TMPD/series.dump"
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ] &&
  grep -q "^# note: the rattler rule (fewer than 4 contacts, iterated) removed every particle in 3 of 5 snapshots (the first at step 200): .*; the rule leaves a backbone in the 2 other snapshots, so it suits the material: the 2 of these 3 with contacts are states without one (unjammed: a gas or a loose packing)$" "$TMPD/out"
ok $? "a series that jams: the note says the all-rattler states are unjammed ones, no warning ($(cat "$TMPD/err"))"
# --external on an atom dump without --contacts: refused as by cg, exit 1 in
# one line naming the file and the snapshot (its residual would be the whole
# force); serial and --jobs 2.  The binary before this change printed pext nan
# with exit 0 where the dump has no fx fy fz (hooke-atoms, flag 3072) and
# exited 2, a usage error, where it has them (bed-atoms).
ba="$top_srcdir/tests/data/lammps/bed-atoms.dump.gz"
run "$GRANUM" state --external --only p,pext --no-header "$la"
[ $rc -eq 1 ] && [ ! -s "$TMPD/out" ] && oneline "$TMPD/err" "granum state: $la: snapshot 200: the contacts were not read (no --contacts), so the external residual is unknown"
ok $? "no --contacts with --external, no fx fy fz in the dump: exit 1 in one line ($rc: $(cat "$TMPD/out" "$TMPD/err"))"
for j in 1 2; do
  run "$GRANUM" state --external --jobs $j --only p,pext --no-header "$ba"
  [ $rc -eq 1 ] && [ ! -s "$TMPD/out" ] && oneline "$TMPD/err" "granum state: $ba: snapshot 70000: the contacts were not read (no --contacts), so the external residual is unknown"
  ok $? "no --contacts with --external (--jobs $j): exit 1, one line naming the file and snapshot ($rc: $(cat "$TMPD/err"))"
done
run "$GRANUM" state --external --only N,nu --no-header "$ba"
[ $rc -eq 0 ] && [ "$(cut -f1 "$TMPD/out")" = 950 ]; ok $? "no --contacts, --external without a stress column (N nu): read, N 950 ($rc: $(cat "$TMPD/out"))"
# --preset or --map without --contacts: a usage error naming the option (the
# binary before this change ignored them and printed nan with exit 0); the
# unread warning is said once per run, naming the first file, also with
# --jobs 2 and over two files; none when no column asked needs the contacts
run "$GRANUM" state --preset lammps-hooke --no-header "$la"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum state: --preset lammps-hooke: a column map for reading the contacts, but no --contacts FILE is given (an atom dump alone is read without them)$" "$TMPD/err"
ok $? "--preset without --contacts: exit 2 naming it ($rc: $(cat "$TMPD/err"))"
run "$GRANUM" state --map id1=c_pp[1],id2=c_pp[2],fx=c_pl[3],fy=c_pl[4],fz=c_pl[5] --only nu "$la"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum state: --map id1=c_pp\[1\],.*: a column map for reading the contacts, but no --contacts FILE" "$TMPD/err"
ok $? "--map without --contacts: exit 2 naming it ($rc: $(cat "$TMPD/err"))"
cp "$la" "$TMPD/la2.dump.gz"
run "$GRANUM" state --jobs 2 --only nu,p --no-header "$la" "$TMPD/la2.dump.gz"
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 2 ] && oneline "$TMPD/err" "granum state: warning: $la: the contacts were not read (an atom dump without --contacts): p is nan (flag 2048)"
ok $? "no --contacts, two files, --jobs 2: one warning naming the first ($(cat "$TMPD/err"))"
run "$GRANUM" state --only step,N,nu,pkin,V --no-header "$la"
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ] && [ "$(cut -f2 "$TMPD/out")" = 27 ]
ok $? "no --contacts, columns of the particles alone: no warning ($(cat "$TMPD/out" "$TMPD/err"))"
done_testing
