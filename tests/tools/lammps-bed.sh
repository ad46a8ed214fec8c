#!/bin/sh
# lammps-bed.sh -- a static bed made by LAMMPS (29Sep2021, Debian's lmp):
# tests/data/lammps/in.bed pours 950 spheres (d uniform in [0.9, 1.1],
# density 1) under gravity g = 1 (-z) onto a fix wall/gran plane at z = 0,
# in a box periodic along x and y (6 x 6) and fixed along z (0:76, the
# boundary pp pp ff), and damps them to rest (fix viscous, kept weak at the
# end).  The bundled dumps (bed-atoms.dump.gz: id x y z radius mass vx vy
# vz fx fy fz and the 8 columns of `fix wall/gran ... contacts`;
# bed-pairs.dump.gz: compute property/local patom1 patom2 + pair/local
# dist force fx fy fz p1 p2 p3 p4, --preset lammps-hooke) are regenerated
# by tests/gen/lammps-bed.sh (about a minute).  Checks:
#  - the data: the bed is at rest, the wall carries the weight (sum of the
#    wall forces' z = sum m g within WALL_TOL);
#  - granum state over the box: nu ~ 0.16, with flag 256 and its note;
#  - --region (a box inside the bed, 3 diameters from the wall and the
#    surface): nu in [0.55, 0.60]; with --weight centre nu equals the sum
#    of the sphere volumes of the centres inside over V computed here by
#    awk (1e-12), and the exact volume weighting agrees with it to 1 %;
#  - granum cg (Gaussian of width w = 1 cut at 3w, point values every 0.25
#    along z) in 3.2 < z < H - 4.5: the momentum balance of a static bed
#    d(szz)/dz = -rho g (compression positive, rho = rho_p nu the cg mass
#    density), by central differences, within BAL_TOL of rho g (measured
#    7.8e-4: the bed's residual motion and the O(h^2) of the differences),
#    down to where the kernel (cut at 3w) reaches the wall's contact points
#    at z = 0; the wall contacts come from the f_3[1..8] columns (fix
#    wall/gran ... contacts).  Without them (--map wall=none) the kernel
#    misses the force that holds the bottom layers: off by more than 5 %
#    in 3.2 < z < 4.5 (measured 12 %);
#  - the wall contacts (granum-state(1), Walls): their count, their zz
#    term against awk's sum of f_z (z_i - p_z) over the flagged rows, the
#    static balance sigma_zz V = g sum m z with them, their vertical force
#    sum (granum convert's wall rows) against the weight; --external
#    without them, and its lever's 1.7 % deficit; the reader's refusals;
#  - granum cg --external (the same residual as boundary stress along the
#    lever): one Heaviside cell over the box gives state --external's
#    stress times V to round-off (1e-12), the body force the weight;
#    without fx fy fz an error naming the file.
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
atoms="$TMPD/bed-atoms.dump" pairs="$TMPD/bed-pairs.dump"
gzip -dc "$d/bed-atoms.dump.gz" > "$atoms" && gzip -dc "$d/bed-pairs.dump.gz" > "$pairs"
ok $? "the bundled bed dumps decompress"
WALL_TOL=1e-5
BAL_TOL=0.002

# the data: weight and wall force (columns: mass 6, f_3[1] flag 13, f_3[4] fz 16)
awk '/^ITEM: ATOMS/ { f = 1; next } f { W += $6; if ($13 == 1) F += $16; if ($4 > H) H = $4 }
  END { printf "%.17g %.17g %.17g\n", W, F, H }' "$atoms" > "$TMPD/wf"
read W F H < "$TMPD/wf"
near "$F" "$W" $WALL_TOL; ok $? "at rest: the wall carries the weight ($F vs $W, $WALL_TOL)"

g() { "$GRANUM" state --preset lammps-hooke --contacts "$pairs" "$@" "$atoms"; }
run g --only N,V,nu,C,flags
nu_box=$(value nu 1 "$TMPD/out")
[ "$rc" -eq 0 ] && [ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 256 ] &&
  lt "$nu_box" 0.2 && grep -q '^# warning: the box is not periodic along z' "$TMPD/out"
ok $? "box average: nu = $nu_box (the box is 76 high), flag 256 and the note"

top=$(awk -v h="$H" 'BEGIN { printf "%.17g", h - 3 }')
run g --region ":,:,3:$top" --only N,V,nu,C,p,szz,flags
nu_r=$(value nu 1 "$TMPD/out") V=$(value V 1 "$TMPD/out")
[ "$rc" -eq 0 ] && le 0.55 "$nu_r" && le "$nu_r" 0.60 &&
  [ $(( $(value flags 1 "$TMPD/out") & 256 )) -eq 0 ]
ok $? "--region :,:,3:$top: nu = $nu_r in [0.55, 0.60], no flag 256"
run g --region ":,:,3:$top" --weight centre --only nu
nu_c=$(value nu 1 "$TMPD/out")
ref=$(awk -v lo=3 -v hi="$top" -v V="$V" '/^ITEM: ATOMS/ { f = 1; next }
  f && $4 >= lo && $4 < hi { s += 4 / 3 * 3.14159265358979324 * $5 ^ 3 }
  END { printf "%.17g", s / V }' "$atoms")
near "$nu_c" "$ref" 1e-12; ok $? "--weight centre: nu = $nu_c = the sphere volumes of the centres inside / V ($ref)"
near "$nu_r" "$ref" 0.01; ok $? "exact volume weighting within 1 % of counting centres"

# the momentum balance from granum cg
"$GRANUM" cg --preset lammps-hooke --contacts "$pairs" --kernel gauss --width 1 \
  --region :,:,0:"$(awk -v h="$H" 'BEGIN { printf "%.17g", h + 2 }')" \
  --profile z:"$(awk -v h="$H" 'BEGIN { printf "%d", 4 * (h + 2) }')" --sample point \
  --only z,rho,szz "$atoms" 2> "$TMPD/err" | grep -v '^#' | sed 1d > "$TMPD/cg"
[ -s "$TMPD/cg" ]; ok $? "granum cg: the profile along z"
top2=$(awk -v h="$H" 'BEGIN { printf "%.17g", h - 4.5 }')
bal() { # lo hi tol FILE: worst |d(szz)/dz + rho| / rho over lo < z < hi; fails above tol
awk -v lo="$1" -v hi="$2" -v tol="$3" '{ z[NR] = $1; r[NR] = $2; s[NR] = $3 }
  END { n = 0; for (i = 2; i < NR; i++) if (z[i] > lo && z[i] < hi) {
          d = (s[i + 1] - s[i - 1]) / (z[i + 1] - z[i - 1]); e = (d + r[i]) / r[i]
          if (e < 0) e = -e; if (e > m) m = e; n++ }
        printf "%d %.3g\n", n, m; exit !(n > 4 && m <= tol) }' "$4"
}
bal 3.2 "$top2" $BAL_TOL "$TMPD/cg" > "$TMPD/bal"
ok $? "d(szz)/dz = -rho g within $BAL_TOL of rho g in 3.2 < z < $top2 (points, worst: $(cat "$TMPD/bal"))"
"$GRANUM" cg --preset lammps-hooke --contacts "$pairs" --map wall=none --kernel gauss --width 1 \
  --region :,:,0:"$(awk -v h="$H" 'BEGIN { printf "%.17g", h + 2 }')" \
  --profile z:"$(awk -v h="$H" 'BEGIN { printf "%d", 4 * (h + 2) }')" --sample point \
  --only z,rho,szz "$atoms" 2> "$TMPD/err" | grep -v '^#' | sed 1d > "$TMPD/cg0"
bal 3.2 4.5 1e300 "$TMPD/cg0" > "$TMPD/bal0" && lt 0.05 "$(cut -d' ' -f2 "$TMPD/bal0")"
ok $? "--map wall=none: the balance fails near the wall (worst in 3.2 < z < 4.5: $(cat "$TMPD/bal0"))"

# the wall contacts of fix wall/gran ... contacts (f_3[1..8]: flag, the
# wall's force on the atom, the wall point nearest the centre, the radius).
# Over the whole box the zz sums of a static bed on a wall at z = 0 are,
# exactly, sum_pairs f_z l_z + sum_walls W_z (z_i - p_z) = g sum_i m_i z_i
# + sum_i z_i (F_i - f_contacts,i - W_i + m_i g)_z: each particle's balance
# times its height.  The last sum is the dump's own imbalance (pair/local's
# forces are not exactly those the run integrated: max 1.9e-5 per atom
# against wall forces of ~30): 1.3e-7 of g sum m z, within BAL_EXACT
gmz=$(awk '/^ITEM: ATOMS/ { f = 1; next } f { s += $6 * $4 } END { printf "%.17g", s }' "$atoms")
awk '/^ITEM: ATOMS/ { f = 1; next } f && $13 != 0 { n++; s += $16 * ($4 - $19) } END { printf "%d %.17g\n", n, s }' "$atoms" > "$TMPD/wz"
read NW WZ < "$TMPD/wz"
BAL_EXACT=1e-6
szzV() { awk -v s="$(value szz 1 "$TMPD/out")" -v V="$(value V 1 "$TMPD/out")" 'BEGIN { printf "%.17g", s * V }'; }
run g --only V,contacts,walls,szz,pext --precision 17
[ "$rc" -eq 0 ] && [ "$(value walls 1 "$TMPD/out")" -eq "$NW" ] && [ "$NW" -gt 10 ] &&
  [ "$(value pext 1 "$TMPD/out")" = nan ]
ok $? "the atom dump's f_3[1..8]: $NW wall contacts (awk counts the rows with f_3[1] != 0)"
s_w=$(szzV)
near "$s_w" "$gmz" $BAL_EXACT
ok $? "with the wall contacts: szz V = $s_w = g sum m z = $gmz within $BAL_EXACT"
run g --map wall=none --only V,walls,szz
[ "$rc" -eq 0 ] && [ "$(value walls 1 "$TMPD/out")" -eq 0 ]
s_0=$(szzV)
near "$(awk -v a="$s_w" -v b="$s_0" 'BEGIN { printf "%.17g", a - b }')" "$WZ" 1e-12
ok $? "their zz term = sum f_z (z_i - p_z) over the flagged rows (awk: $WZ), 1e-12"
lt "$(awk -v a="$s_0" -v r="$gmz" 'BEGIN { printf "%.17g", a / r }')" 0.97
ok $? "--map wall=none: the wall's share is missing (szz V < 0.97 g sum m z)"
run g --map wall=f_3 --only V,szz
[ "$rc" -eq 0 ] && near "$(szzV)" "$s_w" 1e-15; ok $? "--map wall=f_3 names the same columns"
"$GRANUM" convert --preset lammps-hooke --contacts "$pairs" "$atoms" > "$TMPD/native" 2> "$TMPD/err"
ok $? "granum convert keeps the wall contacts"
awk '$2 == "wall" { n++; F += $5 } END { printf "%d %.17g\n", n, F }' "$TMPD/native" > "$TMPD/wf2"
read NW2 F2 < "$TMPD/wf2"
[ "$NW2" -eq "$NW" ] && near "$F2" "$W" $WALL_TOL
ok $? "the wall rows of the snapshot: $NW2, their vertical force sum $F2 = the weight $W within $WALL_TOL"

# --external: the residual of fx fy fz as a boundary stress, its lever
# a_i r_i/|r_i| standing for x_i - p (granum-state(1), Walls).  With the
# wall contacts read the residual is the dump's imbalance alone (pext tiny);
# without them (--map wall=none) it is the wall's force, and the sum is
# within EXT_TOL of g sum m z (measured 6.9e-4 low), the wall term 1.7 %
# below the exact one (measured 244.27 against 248.50: the wall friction
# tilts r_i, so b_i is off the normal; the overlap shortens the true
# lever): between 1 % and 3 % low
EXT_TOL=0.002
run g --external --gravity 0,0,-1 --only V,szz,pext,flags
[ "$rc" -eq 0 ] && near "$(szzV)" "$s_w" 1e-7
ok $? "--external with the wall contacts: the residual adds nothing beyond 1e-7"
grep -q '^# external: the residual' "$TMPD/out"; ok $? "--external named in the table"
run g --map wall=none --external --gravity 0,0,-1 --only V,szz,pext,flags
s_e=$(szzV)
[ "$rc" -eq 0 ] && near "$s_e" "$gmz" $EXT_TOL
ok $? "--map wall=none --external --gravity 0,0,-1: szz V = $s_e = g sum m z within $EXT_TOL"
cp "$TMPD/out" "$TMPD/ext-text"
# the same through granum's HDF5 layout: the per-particle forces written and
# read back (before, the layout dropped them while keeping their bit, and
# --external read an array nobody had filled)
if "$GRANUM" convert --map wall=none --preset lammps-hooke --contacts "$pairs" "$atoms" -o "$TMPD/bed.h5" 2> "$TMPD/err"; then
  "$GRANUM" state --external --gravity 0,0,-1 --only V,szz,pext,flags "$TMPD/bed.h5" > "$TMPD/ext-h5" 2> "$TMPD/err"
  hrc=$?
  # near ... 0 (numcheck) as well as string equality: an empty or nan
  # value on both sides must not pass
  h_p=$(value pext 1 "$TMPD/ext-h5"); t_p=$(value pext 1 "$TMPD/ext-text")
  h_s=$(value szz 1 "$TMPD/ext-h5"); t_s=$(value szz 1 "$TMPD/ext-text")
  [ "$hrc" -eq 0 ] && [ "$h_p" = "$t_p" ] && near "$h_p" "$t_p" 0 &&
    [ "$h_s" = "$t_s" ] && near "$h_s" "$t_s" 0
  ok $? "--external on the HDF5 copy: pext and szz equal the text dump's, every digit"
else
  ok 1 "granum convert -o bed.h5: $(cat "$TMPD/err")"
fi
ratio=$(awk -v e="$s_e" -v z="$s_0" -v w="$WZ" 'BEGIN { printf "%.17g", (e - z) / w }')
le 0.97 "$ratio" && lt "$ratio" 0.99
ok $? "--external's wall term / the exact one = $ratio (in [0.97, 0.99): the assumed branch)"

# granum cg --external: the same residual as boundary stress, its line
# integral from the centre along b_i = a_i r_i/|r_i|; one Heaviside cell
# over the box (z from -2 to 78: the levers of the bottom layer end at the
# wall, near z = 0) holds every branch vector and lever whole, so (sc + sb)
# V_cell must equal state's contact + external stress times V to round-off
# (both sums of the same terms; the kinetic parts differ, ~1e-14 of p here,
# and are left out of cg's columns); and the body force b V_cell is the sum
# of the residuals, the wall's force: the weight (WALL_TOL)
run g --map wall=none --external --gravity 0,0,-1 --only V,sxx,syy,szz,sxy,sxz,syz --no-header
awk 'NF && !/^#/' "$TMPD/out" > "$TMPD/st.row"
"$GRANUM" cg --preset lammps-hooke --contacts "$pairs" --map wall=none --external --gravity 0,0,-1 \
  --kernel heaviside --grid 1,1,1 --region :,:,-2:78 --average : --no-header \
  --only scxx,scyy,sczz,scxy,scxz,scyz,sbxx,sbyy,sbzz,sbxy,sbxz,sbyz,bz "$atoms" > "$TMPD/cg.row" 2> "$TMPD/err"
rc=$?
paste "$TMPD/st.row" "$TMPD/cg.row" | awk '{ V = $1; Vc = 6 * 6 * 80
  for (k = 0; k < 6; k++) { s = $(2 + k) * V; c = ($(8 + k) + $(14 + k)) * Vc; d = c - s
    if (d < 0) d = -d; if (d > e) e = d; if (s < 0) s = -s; if (s > m) m = s; if ($(14 + k) != 0) nb++ }
  printf "%.17g %.17g %d %.17g\n", (m > 0 ? e / m : "nan"), m, nb, $20 * Vc }' > "$TMPD/ext"
read ERR MS NB BZ < "$TMPD/ext"
[ "$rc" -eq 0 ] && [ "$NB" -ge 3 ] && lt "$ERR" 1e-12
ok $? "cg --external --map wall=none: (sc + sb) V_cell = state's stress V to $ERR of the largest component ($MS)"
near "$BZ" "$W" $WALL_TOL; ok $? "cg --external: bz V_cell = $BZ = the wall's force = the weight $W ($WALL_TOL)"
"$GRANUM" cg --preset lammps-hooke --contacts "$pairs" --map wall=none --external --gravity 0,0,-1 \
  --kernel heaviside --grid 1,1,1 --average : --only pb "$atoms" 2> "$TMPD/err" | grep -q '^# external: the residual'
ok $? "cg --external named in the table"
"$GRANUM" cg --external --kernel heaviside --profile z:3 "$top_srcdir/tests/data/state-example.dump" > "$TMPD/out" 2> "$TMPD/err"
rc=$?
[ "$rc" -eq 1 ] && ! grep -qv '^#' "$TMPD/out" && grep -q '^# incomplete' "$TMPD/out" &&
  [ "$(wc -l < "$TMPD/err")" -eq 1 ] && grep -q 'state-example.dump: snapshot 0: no per-particle forces (fx fy fz)' "$TMPD/err"
ok $? "cg --external without fx fy fz: exit 1, no row, one line naming the file ($(cat "$TMPD/err"))"

# the reader's refusals: one-line errors naming the file and line
gf() { f=$1; shift; "$GRANUM" state --preset lammps-hooke --contacts "$pairs" "$@" "$f"; }
awk 'BEGIN { OFS = " " } /^ITEM: ATOMS/ { print; f = 1; next } f && $13 != 0 && !done { $20 = 0.7; done = 1 } { print }' "$atoms" > "$TMPD/bad8.dump"
run gf "$TMPD/bad8.dump" --only walls
[ "$rc" -eq 1 ] && grep -q "bad8.dump:10: atom 1: f_3\[8\] = 0.7 is not its radius" "$TMPD/err"
ok $? "f_3[8] not the radius: refused at its line ($(head -c 120 "$TMPD/err"))"
run gf "$TMPD/bad8.dump" --map wall=none --only walls
[ "$rc" -eq 0 ] && [ "$(value walls 1 "$TMPD/out")" -eq 0 ]; ok $? "--map wall=none reads it without wall contacts"
awk 'BEGIN { OFS = " " } /^ITEM: ATOMS/ { print; f = 1; next } f && $13 == 0 && !done { $15 = 2.5; done = 1 } { print }' "$atoms" > "$TMPD/bad0.dump"
run gf "$TMPD/bad0.dump" --only walls
[ "$rc" -eq 1 ] && grep -q "bad0.dump:[0-9]*: atom [0-9]*: f_3\[1\] = 0 (no wall contact) but f_3\[3\] = 2.5" "$TMPD/err"
ok $? "a flag 0 with a force: refused"
run g --map wall=f_4 --only walls
[ "$rc" -eq 1 ] && grep -q "wall=f_4: no columns f_4\[1\]" "$TMPD/err"; ok $? "--map wall=f_4: no such columns"
sed 's/ f_3\[8\]$/ f_3[9]/' "$atoms" > "$TMPD/nine.dump"
run gf "$TMPD/nine.dump" --only walls
[ "$rc" -eq 0 ] && [ "$(value walls 1 "$TMPD/out")" -eq 0 ]; ok $? "f_3[1..7] and f_3[9]: not taken for wall contacts"
run gf "$TMPD/nine.dump" --map wall=f_3 --only walls
[ "$rc" -eq 1 ] && grep -q "not exactly k = 1 .. 8" "$TMPD/err"; ok $? "... and refused when named"

ex="$top_srcdir/tests/data/state-example.dump"
run "$GRANUM" state --external --only p,pext,flags "$ex"
[ "$rc" -eq 0 ] && [ "$(value pext 1 "$TMPD/out")" = nan ] && [ $(( $(value flags 1 "$TMPD/out") & 1024 )) -eq 1024 ] &&
  near "$(value p 1 "$TMPD/out")" 1.3333333333333333 1e-15
ok $? "--external on a dump without fx fy fz: flag 1024, pext nan, p unchanged"
run "$GRANUM" state --external --gravity 0,0,-1 --only p "$ex"
[ "$rc" -eq 0 ]; ok $? "(no forces: --gravity needs nothing)"
run "$GRANUM" state --gravity 0,1 "$ex"
[ "$rc" -eq 2 ]; ok $? "--gravity 0,1: usage error"
done_testing
