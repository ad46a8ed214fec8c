#!/bin/sh
# cg-triclinic.sh -- granum cg on triclinic (tilted) periodic boxes: the
# grid in the box's lattice coordinates (granum-cg(1), TRICLINIC BOXES).
# References:
#  - LAMMPS's own virial (tests/data/lammps/tri.virial, compute pressure
#    NULL virial of in.triclinic, all three tilts non-zero, 2 MPI ranks):
#    the cell means of the stress over the whole box, for bins, Lucy and
#    the cut Gaussian, equal it (the cell integrals are exact);
#  - granum state on the same dumps: nu and C (its own closed sums);
#  - an affinely sheared lattice made here (awk: x = o + H s, v = G x with
#    a full G): the cell velocities are G at the Cartesian cell centres
#    and the kinetic stress is zero;
#  - one particle, point sampling: the documented kernel, the product
#    Gaussian of the lattice coordinates of x - x_p (its minimum image),
#    evaluated here in awk from the printed Cartesian centres;
#  - --region: a z slab (the same in lattice and Cartesian coordinates)
#    against granum state --region (the clipped branch vectors, exact),
#    and a region = the sum of the grid cells it covers.
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
tri="--preset lammps-hooke $d/tri-atoms.%.dump.gz --contacts $d/tri-pairs.%.dump.gz"

# ---- the whole box against LAMMPS's virial and granum state ---------------
# means of the cells per block (step): nu, C (= coord / n), s tensor
blockmeans() {
  awk -v OFMT=%.17g -F'\t' '
    /^# block: step/ { if (k) out(); step = $0; sub(/.* /, "", step); k = 0; next }
    /^#/ || NF == 0 { next }
    !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    { k++; nu += $c["nu"]; co += $c["coord"]; n += $c["n"]
      for (q = 0; q < 6; q++) s[q] += $c[nm[q]] }
    function out() {
      printf "%s %.17g %.17g", step, nu / k, co / n
      for (q = 0; q < 6; q++) printf " %.17g", s[q] / k
      printf "\n"; nu = co = n = 0; for (q = 0; q < 6; q++) s[q] = 0
    }
    BEGIN { split("sxx syy szz sxy sxz syz", t, " "); for (q = 0; q < 6; q++) nm[q] = t[q + 1] }
    END { if (k) out() }' "$1"
}
"$GRANUM" state --only step,nu,C,sxx,syy,szz,sxy,sxz,syz $tri >"$TMPD/st" 2>"$TMPD/err"
ok $? "granum state on the triclinic dumps"
for spec in "heaviside --grid 3,4,5" "lucy --width 1.1 --grid 4,4,4" \
  "gauss --width 0.4 --grid 5,4,6" "gauss --width 0.4 --cutoff 4 --profile y:7"; do
  # shellcheck disable=SC2086
  run "$GRANUM" cg $tri --kernel $spec
  ok $rc "cg --kernel $spec on the triclinic LAMMPS dumps"
  blockmeans "$TMPD/out" >"$TMPD/bm"
  # the diagonal: LAMMPS's virial pressure (compression positive, as
  # cg's; its off-diagonal pxy is sum (x1 - x2)_x f_y / V, not the
  # symmetric part cg prints: those against granum state below)
  awk -v OFMT=%.17g 'NR == FNR { v[$1] = $0; next }
       { split(v[$1], r, " "); if (!($1 in v)) exit 1
         for (q = 0; q < 3; q++) print $(4 + q), r[2 + q] }' "$d/tri.virial" "$TMPD/bm" >"$TMPD/pairs"
  [ "$(wc -l <"$TMPD/pairs")" -eq 15 ] && near_rows 1e-12 1e-13 <"$TMPD/pairs"
  ok $? "$spec: mean sxx syy szz of the cells = LAMMPS's virial pxx pyy pzz, 5 snapshots"
  awk -v OFMT=%.17g 'NR == FNR { if ($0 !~ /^#/ && $1 ~ /^[0-9]/) v[$1] = $0; next }
       { if (!($1 in v)) exit 1; split(v[$1], r, " ")
         for (q = 2; q <= 9; q++) print $q, r[q] }' "$TMPD/st" "$TMPD/bm" >"$TMPD/pairs"
  [ "$(wc -l <"$TMPD/pairs")" -eq 40 ] && near_rows 1e-12 1e-14 <"$TMPD/pairs"
  ok $? "$spec: mean nu, C and the 6 stress components of the cells = granum state's, 5 snapshots"
done
grep -q '^# triclinic box: tilt xy 0.69999999999999996, xz -0.5, yz 0.59999999999999998' "$TMPD/out"
ok $? "the provenance names the tilt and the lattice coordinates"

# the parallelepiped cells: volume = box volume / cells, in the provenance
run "$GRANUM" cg $tri --kernel heaviside --grid 2,5,4 --only x
grep -q 'parallelepiped cells of volume 3.125)' "$TMPD/out"
ok $? "cell volume 125/40 = 3.125"

# --vti: refused before anything is written
run "$GRANUM" cg $tri --kernel heaviside --grid 2,2,2 --average : --vti "$TMPD/f.vti" -o "$TMPD/t"
[ $rc -eq 1 ] && [ ! -e "$TMPD/f.vti" ] && [ ! -e "$TMPD/t" ] \
  && grep -q 'triclinic.*VTK image data holds only an orthogonal grid' "$TMPD/err" \
  && [ "$(wc -l <"$TMPD/err")" -eq 1 ]
ok $? "--vti on a triclinic box: one-line error, exit 1, no file ($(cat "$TMPD/err"))"

# ---- an affinely sheared lattice ------------------------------------------
# sheared_lattice OFFSETS VELOCITY: box 0..4 x 0..3 x 0..5, tilts xy 1.1,
# xz -0.7, yz 0.9; one sphere at s = ((i+oa)/4, (j+ob)/3, (k+oc)/5) in
# each cell of a 4x3x5 lattice grid (OFFSETS "oa ob oc"); mass 2; VELOCITY
# G: v = G (x - o), G full; qy: v_x = 0.5 (y - yz z/Lz), which is 0.5 q_y
sheared_lattice() {
  awk -v OFMT=%.17g -v off="$1" -v vel="$2" 'BEGIN {
  Lx = 4; Ly = 3; Lz = 5; xy = 1.1; xz = -0.7; yz = 0.9; g = 0.5
  split("0.3 -0.2 0.5 0.1 0.4 -0.6 0.25 0.15 -0.35", G, " ")
  split(off, o, " ")
  print "ITEM: FORMAT granum 1"; print "ITEM: TIMESTEP"; print 0
  print "ITEM: BOX pp pp pp"; print 0, Lx; print 0, Ly; print 0, Lz
  print "ITEM: TILT xy xz yz"; print xy, xz, yz
  print "ITEM: PARTICLES 60 id x y z radius vx vy vz mass"
  id = 0
  for (k = 0; k < 5; k++) for (j = 0; j < 3; j++) for (i = 0; i < 4; i++) {
    a = (i + o[1]) / 4; b = (j + o[2]) / 3; c = (k + o[3]) / 5
    x = Lx * a + xy * b + xz * c; y = Ly * b + yz * c; z = Lz * c
    if (vel == "G") {
      vx = G[1] * x + G[2] * y + G[3] * z
      vy = G[4] * x + G[5] * y + G[6] * z
      vz = G[7] * x + G[8] * y + G[9] * z
      printf "%d %.17g %.17g %.17g 0.2 %.17g %.17g %.17g 2\n", ++id, x, y, z, vx, vy, vz
    } else
      printf "%d %.17g %.17g %.17g 0.2 %.17g 0 0 2\n", ++id, x, y, z, g * (y - yz * z / Lz)
  }
  print "ITEM: CONTACTS 0 id1 id2 fx fy fz"
}'
}
sheared_lattice "0.5 0.5 0.5" G >"$TMPD/shear.dump"
run "$GRANUM" cg --kernel heaviside --grid 4,3,5 --only x,y,z,vx,vy,vz,rho,skxx,skyy,skzz,skxy,skxz,skyz,pk "$TMPD/shear.dump"
ok $rc "cg on the sheared lattice"
awk -v OFMT=%.17g -F'\t' 'BEGIN { split("0.3 -0.2 0.5 0.1 0.4 -0.6 0.25 0.15 -0.35", G, " ") }
  /^#/ || NF == 0 { next } !h { h = 1; next }
  { k++
    for (a = 0; a < 3; a++) print $(4 + a), G[3 * a + 1] * $1 + G[3 * a + 2] * $2 + G[3 * a + 3] * $3
    print $7, 2 / (4 * 3 * 5 / 60) }
  END { if (k != 60) print "rows", k }' "$TMPD/out" >"$TMPD/pairs"
[ "$(wc -l <"$TMPD/pairs")" -eq 240 ] && near_rows 1e-13 1e-14 <"$TMPD/pairs"
ok $? "sheared lattice: the cell velocities are G at the Cartesian cell centres, rho = 2 (60 cells)"
awk -v OFMT=%.17g -F'\t' '/^#/ || NF == 0 { next } !h { h = 1; next } { for (q = 8; q <= 14; q++) print $q, 0 }' \
  "$TMPD/out" >"$TMPD/pairs"
[ "$(wc -l <"$TMPD/pairs")" -eq 420 ] && near_rows 0 1e-13 <"$TMPD/pairs"
ok $? "sheared lattice: zero kinetic stress in every cell (|sk| <= 1e-13, rho v^2 ~ 10)"
# the profile along the lattice direction y: v_x of a lattice plane of
# constant q_y varies with z by G_xz and G_xy yz, so a profile along y with
# a gradient only across it: G with v depending on q_y alone
sheared_lattice "0.25 0.5 0.75" qy >"$TMPD/shear2.dump"
run "$GRANUM" cg --kernel heaviside --profile y:3 --only x,y,z,vx,skxx,pk "$TMPD/shear2.dump"
awk -v OFMT=%.17g -F'\t' '/^#/ || NF == 0 { next } !h { h = 1; next }
  { k++; print $4, 0.5 * ($2 - 0.9 * $3 / 5); print $5, 0; print $6, 0 }
  END { if (k != 3) print "rows", k }' "$TMPD/out" >"$TMPD/pairs"
[ $rc -eq 0 ] && [ "$(wc -l <"$TMPD/pairs")" -eq 9 ] && near_rows 1e-13 1e-14 <"$TMPD/pairs"
ok $? "profile along the lattice direction y: v_x = 0.5 q_y of each lattice plane, no kinetic stress"

# ---- the kernel: one particle, point sampling ------------------------------
cat >"$TMPD/one.dump" <<'EOF'
ITEM: FORMAT granum 1
ITEM: TIMESTEP
0
ITEM: BOX pp pp pp
0 5
0 4
0 6
ITEM: TILT xy xz yz
1.5 -1 2
ITEM: PARTICLES 1 id x y z radius
1 4.9 0.3 5.5 0.1
ITEM: CONTACTS 0 id1 id2 fx fy fz
EOF
run "$GRANUM" cg --kernel gauss --width 0.6 --sample point --grid 10,8,12 --only x,y,z,n "$TMPD/one.dump"
ok $rc "point sampling of one particle"
awk -v OFMT=%.17g -F'\t' 'function erf(x,  t, y, s, k, term) { # series, |x| < 3: 1e-16
    s = 0; term = x; for (k = 0; k < 200; k++) { s += term / (2 * k + 1); term *= -x * x / (k + 1) }
    return 2 / sqrt(atan2(0, -1)) * s }
  BEGIN { L[1] = 5; L[2] = 4; L[3] = 6; xy = 1.5; xz = -1; yz = 2; w = 0.6
    p[1] = 4.9; p[2] = 0.3; p[3] = 5.5; pi = atan2(0, -1)
    norm = 1 / (sqrt(2 * pi) * w * erf(3 / sqrt(2))) }
  /^#/ || NF == 0 { next } !h { h = 1; next }
  { k++
    for (a = 1; a <= 3; a++) d[a] = $a - p[a]
    # lattice coordinates of d, then the nearest image along each
    q[3] = d[3]; q[2] = d[2] - yz * d[3] / L[3]; q[1] = d[1] - xy * q[2] / L[2] - xz * d[3] / L[3]
    v = 1
    for (a = 1; a <= 3; a++) { q[a] -= L[a] * int(q[a] / L[a] + (q[a] < 0 ? -0.5 : 0.5))
      v *= q[a] * q[a] <= 9 * w * w ? norm * exp(-q[a] * q[a] / (2 * w * w)) : 0 }
    print $4, v; if ($4 > 0) nz++ }
  END { if (k != 960 || nz < 100) print "rows", k, nz }' "$TMPD/out" >"$TMPD/pairs"
[ "$(wc -l <"$TMPD/pairs")" -eq 960 ] && near_rows 1e-11 1e-14 <"$TMPD/pairs"
ok $? "point values = the product Gaussian of the lattice coordinates of the minimum image (960 cells; cg's tabulated pdf: 1e-11)"

# ---- --region ----------------------------------------------------------------
# a z slab: the same set in lattice and in Cartesian coordinates; one bin
# holds the fraction of each branch vector inside, as state --region clips
"$GRANUM" state --region ,,1.2:3.7 --only step,sxx,syy,szz,sxy,sxz,syz $tri >"$TMPD/st" 2>"$TMPD/err"
ok $? "granum state --region ,,1.2:3.7 on the triclinic dumps"
run "$GRANUM" cg $tri --kernel heaviside --grid 1,1,1 --region ,,1.2:3.7
ok $rc "cg --region ,,1.2:3.7 on the triclinic dumps"
blockmeans "$TMPD/out" >"$TMPD/bm"
awk -v OFMT=%.17g 'NR == FNR { if ($0 !~ /^#/ && $1 ~ /^[0-9]/) v[$1] = $0; next }
  { if (!($1 in v)) exit 1; split(v[$1], r, " "); for (q = 0; q < 6; q++) print $(4 + q), r[2 + q] }' \
  "$TMPD/st" "$TMPD/bm" >"$TMPD/pairs"
[ "$(wc -l <"$TMPD/pairs")" -eq 30 ] && near_rows 1e-12 1e-13 <"$TMPD/pairs"
ok $? "z slab of a tilted box: cg's bin stress = granum state --region's (6 x 5)"
# a lattice x range: the one bin of 0:2.5 = the mean of the first two of 4 bins
run "$GRANUM" cg $tri --kernel heaviside --grid 1,1,1 --region 0:2.5,, --only sxx,syy,szz,sxy,sxz,syz,nu
cp "$TMPD/out" "$TMPD/r1"
run "$GRANUM" cg $tri --kernel heaviside --profile x:4 --only sxx,syy,szz,sxy,sxz,syz,nu
awk -v OFMT=%.17g -F'\t' 'FNR == 1 { b = 0 } /^# block/ { b++; r = 0; next } /^#/ || NF == 0 { next } !h[FILENAME] { h[FILENAME] = 1; next }
  NR == FNR { for (q = 1; q <= 7; q++) one[b, q] = $q; next }
  { r++; if (r <= 2) for (q = 1; q <= 7; q++) two[b, q] += $q / 2 }
  END { for (k = 1; k <= 5; k++) for (q = 1; q <= 7; q++) print two[k, q], one[k, q] }' "$TMPD/r1" "$TMPD/out" >"$TMPD/pairs"
[ "$(wc -l <"$TMPD/pairs")" -eq 35 ] && near_rows 1e-12 1e-13 <"$TMPD/pairs"
ok $? "--region 0:2.5,, (lattice x) = the mean of the profile's first two bins of four (7 x 5)"
# the region centre across, Cartesian: x = o + H D^-1 (q - o) at q = (1.25, 2.5, 2.5)
run "$GRANUM" cg $tri --kernel heaviside --grid 1,1,1 --region 0:2.5,, --only x,y,z
near "$(value x 1 "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 1.25 + 0.7 * 2.5 / 5 - 0.5 * 2.5 / 5 }')" 1e-15 \
  && near "$(value y 1 "$TMPD/out")" 2.8 1e-15 && near "$(value z 1 "$TMPD/out")" 2.5 1e-15
ok $? "the region's Cartesian centre (1.35, 2.8, 2.5)"

# a snapshot whose tilt differs from the first: refused, naming the step
{ cat "$TMPD/one.dump"; sed -e '3s/.*/7/' -e 's/^1.5 -1 2$/1.6 -1 2/' "$TMPD/one.dump" | tail -n +2; } >"$TMPD/two.dump"
run "$GRANUM" cg --kernel heaviside --grid 1,1,1 -o "$TMPD/t2" "$TMPD/two.dump"
[ $rc -eq 1 ] && [ ! -e "$TMPD/t2" ] && grep -q "snapshot 7: the box's tilt xy = 1.6 is not the grid's (1.5)" "$TMPD/err"
ok $? "a changed tilt is refused ($(cat "$TMPD/err"))"

done_testing
