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
#    along z) in 4.5 < z < H - 4.5: the momentum balance of a static bed
#    d(szz)/dz = -rho g (compression positive, rho = rho_p nu the cg mass
#    density), by central differences, within BAL_TOL of rho g (measured
#    3e-4: the bed's residual motion and the O(h^2) of the differences).
#    Nearer the wall than 3w + d the balance fails by design: the wall's
#    contacts are not in LAMMPS's pair/local dump (granum-state(1),
#    Walls), so the kernel misses the force that holds the bottom layers.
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
  lt "$nu_box" 0.2 && grep -q '^# note: the box is not periodic along z' "$TMPD/out"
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
awk -v lo=4.5 -v hi="$top2" -v tol=$BAL_TOL '{ z[NR] = $1; r[NR] = $2; s[NR] = $3 }
  END { n = 0; for (i = 2; i < NR; i++) if (z[i] > lo && z[i] < hi) {
          d = (s[i + 1] - s[i - 1]) / (z[i + 1] - z[i - 1]); e = (d + r[i]) / r[i]
          if (e < 0) e = -e; if (e > m) m = e; n++ }
        printf "%d %.3g\n", n, m; exit !(n > 20 && m <= tol) }' "$TMPD/cg" > "$TMPD/bal"
ok $? "d(szz)/dz = -rho g within $BAL_TOL of rho g in 4.5 < z < $top2 (points, worst: $(cat "$TMPD/bal"))"

# --external: the residual of fx fy fz (walls; gravity taken out) as a
# boundary stress.  Over the whole box the zz sums of a static bed on a
# wall at z = 0 are, exactly, sum_pairs f_z l_z + sum_walls W_z (z_i - c_z)
# = g sum_i m_i z_i (each particle's balance times its height); the
# residual's lever a_i r/|r| stands for z_i - c_z (off by the overlap and
# the wall friction): within EXT_TOL; without --external the wall's share
# (4 %) is missing
EXT_TOL=0.002
gmz=$(awk '/^ITEM: ATOMS/ { f = 1; next } f { s += $6 * $4 } END { printf "%.17g", s }' "$atoms")
run g --external --gravity 0,0,-1 --only V,szz,pext,flags
[ "$rc" -eq 0 ] && near "$(awk -v s="$(value szz 1 "$TMPD/out")" -v V="$(value V 1 "$TMPD/out")" 'BEGIN { printf "%.17g", s * V }')" "$gmz" $EXT_TOL
ok $? "--external --gravity 0,0,-1: szz V = g sum m z = $gmz within $EXT_TOL"
grep -q '^# external: the residual' "$TMPD/out"; ok $? "--external named in the table"
run g --only V,szz,pext
lt "$(awk -v s="$(value szz 1 "$TMPD/out")" -v V="$(value V 1 "$TMPD/out")" -v r="$gmz" 'BEGIN { printf "%.17g", s * V / r }')" 0.97 &&
  [ "$(value pext 1 "$TMPD/out")" = nan ]
ok $? "without --external: the wall's share is missing (szz V < 0.97 g sum m z), pext nan"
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
