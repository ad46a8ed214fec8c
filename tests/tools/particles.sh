#!/bin/sh
# particles.sh -- granum particles.  References by hand: the periodic lattice
# of granum-state(1)'s example (27 spheres r = 1/2, box 3^3, six contacts
# each, normal forces 2, 1, 1 along x, y, z): C = 6, no rattler, S_p =
# diag(2, 1, 1) (each contact gives half of f l, the contact point being
# midway), sum |f| = 8; the sum of S_p over the particles is V times
# granum state's contact pressure on tests/data/state-random.dump (numpy).
. "$top_srcdir/tests/tools/lib.sh"
ex="$top_srcdir/tests/data/state-example.dump"
rnd="$top_srcdir/tests/data/state-random.dump"

run "$GRANUM" particles "$ex"
ok $rc "the dump is written (exit 0)"
[ "$(grep -c '^ITEM: TIMESTEP' "$TMPD/out")" -eq 2 ] &&
  [ "$(grep -c '^ITEM: NUMBER OF ATOMS' "$TMPD/out")" -eq 2 ] &&
  grep -q '^ITEM: BOX BOUNDS pp pp pp$' "$TMPD/out" &&
  grep -q '^ITEM: ATOMS id x y z radius C rattler ' "$TMPD/out" &&
  ! grep -q '^#' "$TMPD/out"
ok $? "LAMMPS dump custom layout: TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS, ATOMS; no # lines"
awk '/^ITEM: ATOMS/ { blk++; n = 0; atoms = blk == 1; next } /^ITEM:/ { atoms = 0 }
  atoms { c1++; if ($6 != 6 || $7 != 0 || $8 != 2 || $9 != 1 || $10 != 1 || $21 != 8) bad++ }
  END { exit !(blk == 2 && c1 == 27 && bad == 0) }' "$TMPD/out"
ok $? "every sphere: C 6, not a rattler, S = diag(2,1,1), sum |f| = 8"

run "$GRANUM" particles --table "$rnd"
ok $rc "--table on the random dump"
"$GRANUM" state --only step,V,p,pkin "$rnd" | awk -F'\t' '!/^#/ && $1 == 10' >"$TMPD/st"
awk -F'\t' 'NR == FNR { ref = $2 * ($3 - $4); next }
  /^# block: step 10$/ { on = 1; next } /^# block/ { on = 0 } /^#/ || NF == 0 { next }
  !h { for (i = 1; i <= NF; i++) col[$i] = i; h = 1; next }
  on { s += ($col["Sxx"] + $col["Syy"] + $col["Szz"]) / 3; n++ }
  END { d = s - ref; if (d < 0) d = -d; m = ref < 0 ? -ref : ref
        printf "# sum %.17g ref %.17g\n", s, ref
        exit !(n == 64 && m > 0 && d <= 1e-13 * m) }' "$TMPD/st" "$TMPD/out" >"$TMPD/res"
ok $? "sum of tr(S_p)/3 = V (p - pkin) of granum state ($(cat "$TMPD/res"))"

# a triclinic cell (LAMMPS's run on 2 ranks, tilts 0.7 -0.5 0.6): the box
# written as LAMMPS wrote it (ITEM: BOX BOUNDS xy xz yz, the bounding box
# and the tilts), not the untilted bounds, which OVITO took for an
# orthogonal cell
lmp="$top_srcdir/tests/data/lammps"
run "$GRANUM" particles --preset lammps-hooke --contacts "$lmp/tri-pairs.%.dump.gz" "$lmp/tri-atoms.%.dump.gz"
gzip -dc "$lmp/tri-atoms.0.dump.gz" | sed -n 5,8p >"$TMPD/box.ref"
sed -n 5,8p "$TMPD/out" >"$TMPD/box.got"
first "$TMPD/box.got"
{ sed 1d "$TMPD/box.got" | tr ' ' '\n'; } >"$TMPD/b1"
{ sed 1d "$TMPD/box.ref" | tr ' ' '\n'; } >"$TMPD/b2"
[ $rc -eq 0 ] && [ "$first" = "ITEM: BOX BOUNDS xy xz yz pp pp pp" ] &&
  [ "$(wc -l <"$TMPD/b1")" -eq 9 ] && paste -d ' ' "$TMPD/b1" "$TMPD/b2" | near_rows 1e-15 1e-15
ok $? "a triclinic cell: BOX BOUNDS xy xz yz, the bounding box and tilts of LAMMPS's own dump"
# a box with walls (the LAMMPS bed, pp pp ff): s = S/(V_p/nu) takes the
# box's nu, so a warning names the axis and that nu (awk from the dump)
gzip -dc "$lmp/bed-atoms.dump.gz" >"$TMPD/bed-atoms.dump"
gzip -dc "$lmp/bed-pairs.dump.gz" >"$TMPD/bed-pairs.dump"
nuref=$(awk '/^ITEM: BOX/ { getline a; getline b; getline c; split(a, A); split(b, B); split(c, C)
  V = (A[2] - A[1]) * (B[2] - B[1]) * (C[2] - C[1]); next }
  /^ITEM: ATOMS/ { on = 1; next } on { s += 4 * atan2(0, -1) / 3 * $5 ^ 3 }
  END { printf "%.6g\n", s / V }' "$TMPD/bed-atoms.dump")
run "$GRANUM" particles --preset lammps-hooke --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
[ $rc -eq 0 ] && oneline "$TMPD/err" "granum particles: warning: the box is not periodic along z in 1 of 1 snapshots: s = S/(V_p/nu) takes nu of the whole box ($nuref at step 70000)"
ok $? "a box not periodic along z: one warning naming z and the box's nu $nuref ($(cat "$TMPD/err"))"
run "$GRANUM" particles --volume sphere --preset lammps-hooke --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ]; ok $? "  none with --volume sphere"

run "$GRANUM" particles --volume box "$ex"
[ $rc -eq 2 ]; ok $? "--volume box: exit 2"
printf '' >"$TMPD/empty.dump"
run "$GRANUM" particles --cmin 0 "$ex"
[ $rc -eq 2 ] && grep -q -- "^granum particles: --cmin: '0' is not a whole number in \[1, 1000000\]" "$TMPD/err"
ok $? "--cmin 0: exit 2 naming --cmin and its range ($(head -n 1 "$TMPD/err"))"
run "$GRANUM" particles "$TMPD/empty.dump"
[ $rc -eq 1 ] && [ ! -s "$TMPD/out" ]; ok $? "an empty input: exit 1, nothing written"
# issue 9: a good snapshot, then one whose stresses overflow (lib.sh's
# overflow_dumps, ovcheck)
overflow_dumps
run "$GRANUM" particles "$TMPD/ov.dump"
[ $rc -eq 3 ] && grep -q "step 1: sxx overflows the range of a double" "$TMPD/err" \
  && ! grep -qi inf "$TMPD/out" && [ "$(grep -c '^ITEM: TIMESTEP' "$TMPD/out")" -eq 1 ] \
  && [ "$(sed -n 2p "$TMPD/out")" = 0 ]
ok $? "particles (dump, no comment lines): exit 3 naming step 1 and sxx, step 0's snapshot only, no inf ($(cat "$TMPD/err"))"
run "$GRANUM" particles --table "$TMPD/ov.dump"
ovcheck "particles --table: a stress that overflows" '^# block: step 0$'
# --nu (trialA): the share V_p / nu with the packing's nu, not the box's
# (the bed's box is 76 high for a bed of 12): s = S nu / V_p on every
# particle (columns radius 5, Szz 10, szz 16), against awk's V_p = 4 pi r^3 / 3 from the dump's radii; no
# warning; a usage error with --volume sphere or outside (0, 1)
run "$GRANUM" particles --nu 0.58 --table --preset lammps-hooke --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ] && grep -q '^# nu of V_p / nu: 0.57999999999999996 (--nu)' "$TMPD/out"
ok $? "--nu 0.58: no warning, the table says the nu it took"
awk -F'\t' '/^#/ || NF == 0 || $1 == "id" { next } { n++; ref = $10 * 0.58 / (4 * atan2(0, -1) / 3 * $5 ^ 3)
  d = $16 - ref; if (d < 0) d = -d; a = ref < 0 ? -ref : ref; if (!(d <= 1e-12 * a + 1e-300)) bad++ }
  END { exit !(n == 950 && bad == 0) }' "$TMPD/out"
ok $? "--nu 0.58: szz = Szz 0.58 / V_p on the 950 particles (1e-12)"
run "$GRANUM" particles --nu 0.58 --volume sphere "$ex"
[ $rc -eq 2 ] && grep -q -- '--nu is the nu of the share' "$TMPD/err"; ok $? "--nu with --volume sphere: usage error"
run "$GRANUM" particles --nu 1.5 "$ex"
[ $rc -eq 2 ] && grep -q -- "nu: '1.5'" "$TMPD/err"; ok $? "--nu 1.5: usage error"
# an atom dump without --contacts: the positions and radii as read, every
# contact column unknown: nan in the table, C and rattler -1 (0 for the
# others) in the dump, said by a note (the binary before refused the file)
la="$top_srcdir/tests/data/lammps/hooke-atoms.dump.gz"
run "$GRANUM" particles --table "$la"
awk -F"\t" '/^#/ || /^id/ { next } NF == 23 { n++; for (k = 6; k <= 23; k++) if ($k != "nan") bad++ } END { exit !(n == 27 && !bad) }' "$TMPD/out" &&
  grep -q "^# warning: the contacts were not read (an atom dump without --contacts) in 1 of 1 snapshots: C, rattler and the contact columns are nan" "$TMPD/out"
ok $? "no --contacts, --table: 27 rows, C .. mobmean nan, a '# warning' ($rc $(head -c 300 "$TMPD/err"))"
x2=$(gzip -dc "$la" | awk '$1 == 2 && NF > 5 { print $2 }')
run "$GRANUM" particles "$la"
awk -v x="$x2" '$1 == 2 && NF == 23 { ok = ($2 == x && $6 == -1 && $7 == -1 && $8 == 0 && $23 == 0) } END { exit !ok }' "$TMPD/out" &&
  oneline "$TMPD/err" "granum particles: warning: $la: the contacts were not read (an atom dump without --contacts) in 1 of 1 snapshots: C, rattler and the contact columns are unknown (C and rattler -1, the others 0)"
ok $? "no --contacts, the dump: particle 2 at x = $x2, C and rattler -1, a note on stderr ($(head -c 300 "$TMPD/err"))"
# --table without --contacts: the note also on stderr, one line naming the
# file (the table's '# note' is unseen with --no-header; the binary before
# this change said nothing on stderr); --preset without --contacts is a usage
# error (it was ignored)
run "$GRANUM" particles --table --no-header "$la"
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 27 ] &&
  oneline "$TMPD/err" "granum particles: warning: $la: the contacts were not read (an atom dump without --contacts) in 1 of 1 snapshots: C, rattler and the contact columns are nan"
ok $? "no --contacts, --table --no-header: 27 rows, one warning naming the file ($rc: $(cat "$TMPD/err"))"
run "$GRANUM" particles --preset lammps-hooke "$la"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum particles: --preset lammps-hooke: a column map for reading the contacts, but no --contacts FILE" "$TMPD/err"
ok $? "--preset without --contacts: exit 2 ($rc: $(cat "$TMPD/err"))"
# --table on the bed (pp pp ff): the box warning of stderr is a
# '# warning:' line at the end of the table too (granum(1) TABLES: a table
# kept in a file carries its warnings)
run "$GRANUM" particles --table --preset lammps-hooke --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
[ $rc -eq 0 ] && tail -n 1 "$TMPD/out" | grep -q '^# warning: the box is not periodic along z in 1 of 1 snapshots: s = S/(V_p/nu) takes nu of the whole box' \
  && oneline "$TMPD/err" "granum particles: warning: the box is not periodic along z in 1 of 1 snapshots"
ok $? "--table, a box not periodic along z: the table's last line a '# warning:' saying so, as stderr"
done_testing
