#!/bin/sh
# liggghts-walls.sh -- wall contacts from a second local stream (--walls,
# LIGGGHTS's compute wall/gran/local) in granum state and granum cg.
# References:
#  - by hand: one wall row added to granum-state(1)'s lattice example
#    (27 spheres, V = 27, szz = 1 from the pairs): szz gains f_z l_z / V with
#    l = the centre minus the contact point;
#  - LIGGGHTS 3.8.0 live (tests/data/liggghts/in.walls: 64 spheres
#    settled by gravity on a mesh floor; skipped when liggghts is not
#    installed): the momentum balance of the bed written with LIGGGHTS's
#    own per-atom forces F_p (pairs + wall + gravity),
#        V sigma_az = sum_p (F_p - m_p g)_a z_p + sum_p m_p v_a v_z ,
#    exact for a = x, y, z because z is not periodic (the pairs' f l_z and
#    the walls' f (z_p - z_c), z_c = 0 on the floor, telescope into the
#    forces on the particles); without the walls it fails by their share;
#  - the residual route (--external): its wall share differs from the
#    contact point's by the lever only, per contact at most
#    r f_z (delta/r + 1 - f_z/|f|), a bound computed here from the file;
#  - cg --walls: its box integral (bins) = state --walls.
. "$top_srcdir/tests/tools/lib.sh"
data="$top_srcdir/tests/data/liggghts"

# ---- by hand ------------------------------------------------------------------
# the example's first snapshot (step 0: szz = syy = 1, sxx = 2)
ex="$TMPD/ex.dump"
awk '/^ITEM: TIMESTEP/ { n++ } n <= 1' "$top_srcdir/tests/data/state-example.dump" >"$ex"
cat >"$TMPD/w1" <<'EOF'
ITEM: TIMESTEP
0
ITEM: NUMBER OF ENTRIES
1
ITEM: BOX BOUNDS pp pp pp
0 3
0 3
0 3
ITEM: ENTRIES c_w[1] c_w[2] c_w[3] c_w[4] c_w[5] c_w[6] c_w[7] c_w[8] c_w[9] c_w[10] c_w[11] c_w[12] c_w[13]
0.25 0 -0.375 0 0 0 0 0 1 0.5 0 1.5 0.125
EOF
run "$GRANUM" state --walls "$TMPD/w1" --walls-keys pos,id,force,delta --only step,walls,syy,szz,sxz "$ex"
ok $rc "state --walls on the lattice example"
# l = (0,0,0) - (0.25, 0, -0.375) = (-0.25, 0, 0.375); szz += 1.5*0.375/27,
# sxz += (f_x l_z + f_z l_x)/2 / 27 = (0.5*0.375 - 1.5*0.25)/2/27
row=$(awk -F'\t' '!/^#/ && $1 == 0' "$TMPD/out")
[ "$(echo "$row" | cut -f2)" = 1 ] \
  && near "$(echo "$row" | cut -f4)" "$(awk 'BEGIN { printf "%.17g", 1 + 1.5 * 0.375 / 27 }')" 1e-15 \
  && near_abs "$(echo "$row" | cut -f5)" "$(awk 'BEGIN { printf "%.17g", (0.5 * 0.375 - 1.5 * 0.25) / 2 / 27 }')" 1e-16 \
  && near "$(echo "$row" | cut -f3)" 1 1e-15
ok $? "one wall row: walls 1, szz = 1 + f_z l_z/V, sxz its symmetric part, syy untouched ($row)"
run "$GRANUM" cg --walls "$TMPD/w1" --walls-keys pos,id,force,delta --kernel heaviside --grid 1,1,1 --only pb,sbzz "$ex"
near "$(value sbzz 1 "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 1.5 * 0.375 / 27 }')" 1e-15
ok $? "cg --walls: the boundary stress of the wall row"
# two snapshots through the HDF5 and H5MD readers, the second's particles in
# reverse order: the wall row of particle 1 in each must find particle 1 of
# its own snapshot (before, the readers' second snapshot looked its ids up
# in the first's table: exit 1, 'particle 1 is at 0 0 0 here but at 2 2 2';
# the reference is the native dump, whose reader indexes every snapshot)
awk '/^ITEM: TIMESTEP/ { n++ } n == 2 && /^ITEM: PARTICLES/ { print; p = 1; k = 0; next }
     p && /^ITEM:/ { for (i = k; i > 0; i--) print b[i]; p = 0 }
     p { b[++k] = $0; next } { print }' "$top_srcdir/tests/data/state-example.dump" >"$TMPD/rev.dump"
{ cat "$TMPD/w1"; sed '2s/.*/100/' "$TMPD/w1"; } >"$TMPD/w100"
run "$GRANUM" state --walls "$TMPD/w100" --walls-keys pos,id,force,delta --no-header "$TMPD/rev.dump"
cp "$TMPD/out" "$TMPD/rev.ref"
[ $rc -eq 0 ] && [ "$(grep -c . "$TMPD/rev.ref")" = 2 ]
ok $? "the reversed second snapshot, native dump: two rows with their wall contact (exit $rc)"
for fmt in h5md h5; do
  "$GRANUM" convert -o "$TMPD/rev.$fmt" "$TMPD/rev.dump" 2>"$TMPD/err"
  run "$GRANUM" state --walls "$TMPD/w100" --walls-keys pos,id,force,delta --no-header "$TMPD/rev.$fmt"
  [ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/rev.ref"
  ok $? "the reversed second snapshot as .$fmt: the native dump's rows, each snapshot's own ids (exit $rc)"
  [ $rc -eq 0 ] || diag "$TMPD/err"
done
# convert and particles take --walls too: the converted dump carries the
# wall contact (granum state on it = state --walls on the input), and
# particle 1's C gains it and its S_zz the wall's -f_z (x_c - x_p)_z =
# 1.5 * 0.375 on the lattice's 1 (by hand)
run "$GRANUM" convert --walls "$TMPD/w1" --walls-keys pos,id,force,delta -o "$TMPD/wconv.dump" "$ex"
"$GRANUM" state --only step,walls,szz,sxz --no-header "$TMPD/wconv.dump" >"$TMPD/wconv.st" 2>/dev/null
"$GRANUM" state --walls "$TMPD/w1" --walls-keys pos,id,force,delta --only step,walls,szz,sxz --no-header "$ex" >"$TMPD/wconv.ref"
[ $rc -eq 0 ] && grep -q '^1 wall ' "$TMPD/wconv.dump" && [ -s "$TMPD/wconv.ref" ] && cmp -s "$TMPD/wconv.st" "$TMPD/wconv.ref"
ok $? "convert --walls: the wall contact in the native dump, its state that of state --walls (exit $rc)"
run "$GRANUM" particles --walls "$TMPD/w1" --walls-keys pos,id,force,delta "$ex"
p1=$(awk '/^ITEM: ATOMS/ { on = 1; next } on && $1 == 1 { print $6, $10 }' "$TMPD/out")
[ $rc -eq 0 ] && [ "${p1% *}" = 7 ] && near "${p1#* }" "$(awk 'BEGIN { printf "%.17g", 1 + 1.5 * 0.375 }')" 1e-15
ok $? "particles --walls: particle 1 has C 7 and S_zz 1 + 1.5*0.375 ($p1)"
run "$GRANUM" polar rose --walls "$TMPD/w1" --walls-keys pos,id,force,delta --no-header --only count "$ex"
[ $rc -eq 0 ] && [ "$(awk '{ n += $1 } END { print n }' "$TMPD/out")" = 82 ]
ok $? "polar rose --walls: the 81 pairs and the wall row in the bins (exit $rc)"
# a --walls series (LIGGGHTS's dump local ... walls.*.dump, one file per
# step) beside a particle series: each wall file read with the particle
# file of its step; the rows are those of the one-file run above on the
# same two snapshots, and step 0's szz is the by-hand 1 + f_z l_z/V
awk '/^ITEM: TIMESTEP/ { n++ } n == 1' "$top_srcdir/tests/data/state-example.dump" >"$TMPD/exs.0.dump"
awk '/^ITEM: TIMESTEP/ { n++ } n == 2' "$top_srcdir/tests/data/state-example.dump" >"$TMPD/exs.100.dump"
cp "$TMPD/w1" "$TMPD/ws.0.dump"; sed '2s/.*/100/' "$TMPD/w1" >"$TMPD/ws.100.dump"
"$GRANUM" state --walls "$TMPD/w100" --walls-keys pos,id,force,delta --no-header \
  --only step,walls,szz,sxz "$top_srcdir/tests/data/state-example.dump" >"$TMPD/ws.ref"
run "$GRANUM" state --walls "$TMPD/ws.*.dump" --walls-keys pos,id,force,delta --no-header \
  --only step,walls,szz,sxz "$TMPD/exs.*.dump"
[ $rc -eq 0 ] && [ "$(grep -c . "$TMPD/out")" -eq 2 ] && cmp -s "$TMPD/out" "$TMPD/ws.ref" &&
  near "$(awk -F'\t' '$1 == 0 { print $3 }' "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 1 + 1.5 * 0.375 / 27 }')" 1e-15
ok $? "--walls 'ws.*.dump' with a particle series: each step's wall file, the one-file rows (exit $rc)"; diag "$TMPD/err"
sed '2s/.*/200/' "$TMPD/exs.100.dump" >"$TMPD/exs.200.dump"
run "$GRANUM" state --walls "$TMPD/ws.*.dump" --walls-keys pos,id,force,delta "$TMPD/exs.*.dump"
[ $rc -eq 2 ] && grep -q "exs.200.dump: no --walls file of its step 200 (3 particle and 2 --walls files" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "  a particle file without a wall file of its step: usage error naming it, nothing read ($(head -n 1 "$TMPD/err"))"
rm "$TMPD/exs.200.dump" "$TMPD/ws.100.dump"
run "$GRANUM" state --walls "$TMPD/ws.*.dump" --walls-keys pos,id,force,delta "$TMPD/exs.*.dump"
[ $rc -eq 1 ] && grep -q "ws.0.dump:10: no wall snapshot for step 100 (the file ends)" "$TMPD/err"
ok $? "  a wildcard matching one file: that file for every snapshot, its end named ($(head -n 1 "$TMPD/err"))"
run "$GRANUM" state --walls "$TMPD/nows.*.dump" "$TMPD/exs.*.dump"
[ $rc -eq 1 ] && grep -q "nows.\*.dump: no file matches" "$TMPD/err"
ok $? "  a --walls wildcard matching no file: an error naming it ($(head -n 1 "$TMPD/err"))"
# errors: another step; an unknown id; a bad keyword
sed '2s/.*/5/' "$TMPD/w1" >"$TMPD/w2"
run "$GRANUM" state --walls "$TMPD/w2" "$ex"
[ $rc -eq 1 ] && oneline "$TMPD/err" "w2:2: wall snapshot of step 5 where the particles' snapshot is of step 0"
ok $? "another step: refused with file and line ($(cat "$TMPD/err"))"
sed '10s/ 1 0.5 / 99 0.5 /' "$TMPD/w1" >"$TMPD/w3"
run "$GRANUM" state --walls "$TMPD/w3" --walls-keys pos,id,force,delta "$ex"
[ $rc -eq 1 ] && oneline "$TMPD/err" "w3:10: particle 99 is not in the snapshot of step 0"
ok $? "an unknown particle id: refused ($(cat "$TMPD/err"))"
sed '10s/^0.25 0 -0.375 0 0 0 /0.25 0 -0.375 1 1 1 /' "$TMPD/w1" >"$TMPD/w4"
run "$GRANUM" state --walls "$TMPD/w4" --walls-keys pos,id,force,delta "$ex"
[ $rc -eq 1 ] && oneline "$TMPD/err" "w4:10: particle 1 is at 1 1 1 here but at 0 0 0"
ok $? "the row's particle elsewhere (not the same step): refused ($(cat "$TMPD/err"))"
run "$GRANUM" state --walls "$TMPD/w1" --walls-keys pos,id,torque "$ex"
[ $rc -ne 0 ] && oneline "$TMPD/err" "--walls-keys: pos, id and force are needed"
ok $? "--walls-keys without force: refused ($(cat "$TMPD/err"))"
# the whole example has two snapshots (steps 0, 100): the file ends after one
run "$GRANUM" state --walls "$TMPD/w1" --walls-keys pos,id,force,delta -o "$TMPD/t" "$top_srcdir/tests/data/state-example.dump"
[ $rc -eq 1 ] && [ ! -e "$TMPD/t" ] && oneline "$TMPD/err" "w1:10: no wall snapshot for step 100 (the file ends)"
ok $? "a wall file shorter than the dump: refused, no table ($(cat "$TMPD/err"))"

# ---- LIGGGHTS live ------------------------------------------------------------
lig=${LIGGGHTS:-$(command -v liggghts 2>/dev/null)}
if [ -z "$lig" ]; then
  for k in 1 2 3 4 5 6 7; do skip "liggghts not installed (Debian: apt install liggghts)"; done
  done_testing
  exit
fi
cp "$data/in.walls" "$data/floor.stl" "$TMPD/"
(cd "$TMPD" && peer "$lig" -in in.walls -log log >/dev/null)
ok $? "LIGGGHTS runs the bed on a mesh floor"
nw=$(awk '/^ITEM: NUMBER OF ENTRIES/ { getline; print; exit }' "$TMPD/walls.dump")
gt "$nw" 5
ok $? "LIGGGHTS wrote $nw wall contacts"
lw="-F liggghts $TMPD/atoms.dump --contacts $TMPD/pairs.dump --preset liggghts:pos,id,force,delta,contactPoint"
cols=step,V,walls,p,sxx,syy,szz,sxz,syz,axz,ayz
run "$GRANUM" state $lw --walls "$TMPD/walls.dump" --walls-keys pos,id,force,delta --only $cols
cp "$TMPD/out" "$TMPD/sw"
[ $rc -eq 0 ] && [ "$(value walls 1 "$TMPD/sw")" = "$nw" ]
ok $? "state --walls: every wall row a wall contact ($nw)"
# the momentum balance: V sigma_az against LIGGGHTS's per-atom forces
balance() { # balance STATE-TABLE: pairs "granum reference" for a = x y z
  awk -F'\t' -v OFMT=%.17g 'NR == FNR { if (/^ITEM: ATOMS/) a = 1; else if (/^ITEM:/) a = 0;
      else if (a) { split($0, f, " "); m = f[9]
        bx += f[10] * f[4] + m * f[6] * f[8]; by += f[11] * f[4] + m * f[7] * f[8]
        bz += (f[12] + m * 9.81) * f[4] + m * f[8] * f[8] } next }
    /^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    { V = $c["V"]; print V * ($c["sxz"] + $c["axz"]), bx; print V * ($c["syz"] + $c["ayz"]), by
      print V * $c["szz"], bz; print bz, bz }' "$TMPD/atoms.dump" "$1"
}
balance "$TMPD/sw" >"$TMPD/pairs"
[ "$(wc -l <"$TMPD/pairs")" -eq 4 ] && near_rows 1e-12 "$(awk 'NR == 3 { printf "%.3g", 1e-12 * ($2 < 0 ? -$2 : $2) }' "$TMPD/pairs")" <"$TMPD/pairs"
ok $? "with the walls: V sigma_xz, sigma_yz, sigma_zz = LIGGGHTS's sum (F - m g)_a z + m v_a v_z (1e-12 of szz V)"
diag "$TMPD/pairs"
run "$GRANUM" state $lw --only $cols
cp "$TMPD/out" "$TMPD/s0"
balance "$TMPD/s0" >"$TMPD/pairs"
sed -n 3p "$TMPD/pairs" | awk '{ d = ($1 - $2) / $2; exit !(d < -0.1 || d > 0.1) }'
ok $? "without them the zz balance misses the walls' share (> 10 %: $(sed -n 3p "$TMPD/pairs"))"
# the residual route: the same wall force, another lever
run "$GRANUM" state $lw --external --gravity 0,0,-9.81 --only $cols
cp "$TMPD/out" "$TMPD/se"
bound=$(awk 'NR > 9 && NF >= 13 { f = sqrt($10 * $10 + $11 * $11 + $12 * $12);
    r = $6 - $3 + $13; b += r * $12 * ($13 / r + 1 - $12 / f) } END { printf "%.17g", b }' "$TMPD/walls.dump")
V=$(value V 1 "$TMPD/sw")
dw=$(awk -v a="$(value szz 1 "$TMPD/sw")" -v b="$(value szz 1 "$TMPD/se")" -v V="$V" 'BEGIN { d = (a - b) * V; printf "%.17g", d < 0 ? -d : d }')
gt "$dw" 0 && le "$dw" "$bound"
ok $? "--external's wall share of V szz within the lever bound of the contact point's ($dw <= $bound)"
# cg --walls: the box integral = state's, on the atoms without velocities
# (cg's kinetic stress is about the local mean velocity, state's the flux)
awk '/^ITEM: ATOMS/ { print "ITEM: ATOMS id x y z radius"; a = 1; next }
  /^ITEM:/ { a = 0 } a { print $1, $2, $3, $4, $5; next } { print }' "$TMPD/atoms.dump" >"$TMPD/atoms0.dump"
lw="-F liggghts $TMPD/atoms0.dump --contacts $TMPD/pairs.dump --preset liggghts:pos,id,force,delta,contactPoint"
run "$GRANUM" state $lw --walls "$TMPD/walls.dump" --walls-keys pos,id,force,delta --only $cols
cp "$TMPD/out" "$TMPD/sw"
run "$GRANUM" cg $lw --walls "$TMPD/walls.dump" --walls-keys pos,id,force,delta --kernel heaviside --grid 2,2,3 --only sxx,syy,szz,sxz,syz
awk -F'\t' -v OFMT=%.17g 'NR == FNR { if (!/^#/ && !h1) { for (i = 1; i <= NF; i++) c[$i] = i; h1 = 1 } else if (!/^#/) for (k in c) s[k] = $c[k]; next }
  /^#/ { next } !h { for (i = 1; i <= NF; i++) d[i] = $i; h = 1; next }
  { n++; for (i = 1; i <= NF; i++) t[d[i]] += $i }
  END { if (n != 12) exit 1; for (k in t) print t[k] / n, s[k] }' "$TMPD/sw" "$TMPD/out" >"$TMPD/pairs"
[ $rc -eq 0 ] && [ "$(wc -l <"$TMPD/pairs")" -eq 5 ] && near_rows 1e-12 1e-9 <"$TMPD/pairs"
ok $? "cg --walls: the mean of the 12 bins = state --walls (5 components)"

done_testing
