#!/bin/sh
# dem-lammps-restart.sh -- granum dem -i continuing a LAMMPS run
# (gran/hooke/history and gran/hertz/history, fix nve/sphere, LAMMPS
# 29Sep2021) from its atoms and its compute pair/local dump, against
# LAMMPS's own continuation of the same run (tests/data/dem/in.continue).
#
# The reference: LAMMPS runs n1 steps, dumps the state in a `run 0` (atoms
# with x, v, omega; every pair's tangential force p1 p2 p3), then runs n2
# more steps -- its next run's setup evaluates the forces with v(t) and the
# springs not advanced (shearupdate 0), as granum's first evaluation after
# -i does.  granum solves each contact law for the spring that gives the
# dumped tangential force (--springs forces, gn_dem_springs_from_forces),
# then runs the n2 steps with --lammps.  The two codes then do the same
# arithmetic up to round-off, amplified by the contact dynamics: measured
# 5e-14 in positions, 7e-13 in velocities and 2e-12 in angular velocities
# after 1000 steps (orthogonal box), 1e-12 / 8e-12 / 4e-11 in the tilted
# box, with 2-8 of ~80 contacts at the Coulomb limit in the dumped state.  Tolerances 1e-10 / 1e-9 /
# 1e-9, as dem-lammps.sh.  Without the springs (--springs zero) the same
# continuation differs by 0.06-0.1 in positions, and the virial pressure
# after 1000 steps by 23-69 %.
#   The stresses of the continuation's first state (granum's log row 0)
# against LAMMPS's pressure tensor at its setup (compute pressure
# thermo_temp: kinetic + virial): the diagonal components to 1e-12 (the
# tangential forces enter them, not the trace: without the springs the
# largest is 1-7 % of p off); the off-diagonal ones are not compared
# (LAMMPS's virial of a non-central force is not symmetrised, granum's sxy
# is).
#   The tilted box: the scene sheared with its box, xy 0.6, xz -0.4, yz 0.3
# (scene.awk), read from LAMMPS's triclinic dump (ITEM: BOX BOUNDS xy xz
# yz, the bounding box).
#   The pair/local of a mid-run dump (dump every n1 during the run, no run
# 0) evaluates a pair whose partner is a ghost (periodic image) with the
# ghost's half-step velocity, so the springs of those pairs come out off
# by g_t a dt/(2 k_t): measured 3.5e-4 in positions after 1000 steps
# (0.088 without springs); checked below 1e-3 and 100 times closer.
. "$top_srcdir/tests/tools/lib.sh"
if [ -z "$LMP" ] || [ ! -x "$LMP" ]; then
  skip "LAMMPS (lmp) not installed"; done_testing; exit 0
fi
G=$GRANUM
D=$top_srcdir/tests/data/dem
cd "$TMPD" || exit 1
cp "$D/in.continue" .
n1=1000 n2=1000
# lammps_run PAIR KN KT MIDRUN: LAMMPS's run, its setup row and end
lammps_run() {
  peer "$LMP" -in in.continue -var pair "$1" -var kn "$2" -var kt "$3" -var gamman 10 \
    -var gammat 5 -var xmu 0.5 -var dt 0.001 -var n1 $n1 -var n2 $n2 -var midrun "$4" \
    -log none -screen lmp.out >/dev/null
  lrc=$?
  # the last thermo block: the continuation's setup (step n1), its end
  set -- $(awk '/^ *Step/ { b++; next } /^Loop/ { s = 0 } { if ($1 ~ /^[0-9]+$/) r[b, $1] = $0 }
    END { print r[b, n1]; print r[b, n1 + n2] }' n1=$n1 n2=$n2 lmp.out)
  setup_pxx=$3 setup_pyy=$4 setup_pzz=$5 end_pr=${10}
}
# granum_run MODEL KN KT SPRINGS: granum's continuation from mid.dump, pair.dump
granum_run() {
  run "$G" dem -i mid.dump --contacts pair.dump --preset lammps-hooke --springs "$4" \
    --lammps --damping mass --protocol gas --steps $n2 --every $n2 --dt 0.001 \
    --model "$1" --kn "$2" --kt "$3" --gn 10 --gt 5 --mu 0.5 --gb 0 --density 1 \
    -o g.dump --log g.tsv
}
for box in orthogonal tilted; do
  case $box in
    tilted) awk -v seed=7 -v d=1.05 -v dw=0.15 -v rho=1 -v xy=0.6 -v xz=-0.4 -v yz=0.3 -f "$D/scene.awk" ;;
    *) awk -v seed=7 -v d=1.05 -v dw=0.15 -v rho=1 -f "$D/scene.awk" ;;
  esac
  for pair in gran/hooke/history gran/hertz/history; do
    case $pair in *hertz*) model=hertz kn=20000 kt=6000 ;; *) model=linear kn=1000 kt=400 ;; esac
    t="$pair, $box box"
    lammps_run $pair $kn $kt 0
    ok $lrc "$t: LAMMPS runs $n1 + 0 + $n2 steps"
    if [ $box = tilted ]; then
      grep -q '^ITEM: BOX BOUNDS xy xz yz pp pp pp' mid.dump; ok $? "$t: LAMMPS's dump is triclinic"
    fi
    granum_run $model $kn $kt forces
    ok $rc "$t: granum dem -i with the springs from pair/local runs"
    [ ! -s err ]; ok $? "$t: no warning (every contact's spring given)"
    set -- $(awk -f "$D/compare.awk" g.dump lmp.dump)
    lt "$1" 1e-10 && lt "$2" 1e-9 && lt "$3" 1e-9
    ok $? "$t: LAMMPS's continuation after $n2 steps (dx $1 dv $2 dw $3)"
    # pair/local's contacts at the Coulomb limit |ft| = mu |f_n| (its
    # columns: index id1 id2 dist force fx fy fz p1 p2 p3)
    sl=$(awk '/^ITEM: ENTRIES/ { e = 1; next } /^ITEM:/ { e = 0 } e && $5 != 0 {
      f = sqrt($9 * $9 + $10 * $10 + $11 * $11); m = 0.5 * ($5 < 0 ? -$5 : $5)
      if (f >= m * (1 - 1e-9)) n++ } END { print n + 0 }' pair.dump)
    gt "$sl" 0; ok $? "$t: friction mobilised in the dumped state ($sl contacts at the Coulomb limit)"
    sxx=$(value sxx 1 g.tsv) syy=$(value syy 1 g.tsv) szz=$(value szz 1 g.tsv)
    near "$sxx" "$setup_pxx" 1e-12 && near "$syy" "$setup_pyy" 1e-12 && near "$szz" "$setup_pzz" 1e-12
    ok $? "$t: the first state's sxx syy szz = LAMMPS's setup pxx pyy pzz ($sxx $syy $szz; $setup_pxx $setup_pyy $setup_pzz)"
    run "$G" state --only p,pkin g.dump
    pv=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { v = $1 - $2 } END { printf "%.17g", v }' out)
    near "$pv" "$end_pr" 1e-9; ok $? "$t: virial pressure after $n2 steps $pv = LAMMPS $end_pr"
    # without the springs: the jump
    granum_run $model $kn $kt zero
    ok $rc "$t: --springs zero runs"
    set -- $(awk -f "$D/compare.awk" g.dump lmp.dump)
    gt "$1" 1e-3; ok $? "$t: without the springs another trajectory (dx $1)"
    # the largest change of a diagonal stress, relative to the pressure
    jump=$(awk -v a="$(value sxx 1 g.tsv)" -v b="$(value syy 1 g.tsv)" -v c="$(value szz 1 g.tsv)" \
      -v x="$setup_pxx" -v y="$setup_pyy" -v z="$setup_pzz" 'function ab(u) { return u < 0 ? -u : u }
      BEGIN { p = (x + y + z) / 3; m = ab(a - x); if (ab(b - y) > m) m = ab(b - y); if (ab(c - z) > m) m = ab(c - z)
        printf "%.17g", m / p }')
    gt "$jump" 1e-3; ok $? "$t: without the springs a diagonal stress jumps at once by $jump p"
    run "$G" state --only p,pkin g.dump
    pz=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { v = $1 - $2 } END { printf "%.17g", v }' out)
    near "$pz" "$end_pr" 0.1; [ $? -eq 1 ]
    ok $? "$t: without the springs the pressure after $n2 steps is off by > 10 % ($pz vs $end_pr)"
  done
done

# the dumps of the first run's last step (no run 0): the ghosts' half-step
# velocities in pair/local (above); orthogonal scene, hooke
awk -v seed=7 -v d=1.05 -v dw=0.15 -v rho=1 -f "$D/scene.awk"
lammps_run gran/hooke/history 1000 400 1
ok $lrc "mid-run dumps: LAMMPS runs"
granum_run linear 1000 400 forces
set -- $(awk -f "$D/compare.awk" g.dump lmp.dump); dxs=$1
granum_run linear 1000 400 zero
set -- $(awk -f "$D/compare.awk" g.dump lmp.dump); dx0=$1
lt "$dxs" 1e-3 && lt "$(awk -v a="$dxs" 'BEGIN { printf "%.17g", 100 * a }')" "$dx0"
ok $? "mid-run dumps: within 1e-3 of LAMMPS's continuation and 100 times closer than without springs (dx $dxs; without $dx0)"
# --total-velocities: a LAMMPS run sheared by fix deform ... remap v (its
# velocities total: the streaming part included; the tilted scene, all
# three tilts at engineering rates 0.5, -0.3, 0.2 of the box's 3, so
# d(xy, xz, yz)/dt = 1.5, -0.9, 0.6; the velocities given the streaming
# ramps first), dumped at the end of step 500.  The reference: LAMMPS's
# own compute temp/deform there (extra/dof 0: T = sum m (v - u)^2/(3N),
# u = h_rate lambda), against granum's first-state translational kinetic
# energy Ekin - Erot = (3N/2) T; without the option granum takes the total
# velocities as peculiar: LAMMPS's compute temp.
awk -v seed=7 -v d=1.05 -v dw=0.15 -v rho=1 -v xy=0.6 -v xz=-0.4 -v yz=0.3 -f "$D/scene.awk"
cat >in.remapv <<'EOI'
units lj
atom_style sphere
boundary p p p
read_data scene.data
pair_style gran/hooke/history 1000 400 10 5 0.5 1
pair_coeff * *
comm_modify vel yes
neighbor 0.2 bin
timestep 0.001
fix 1 all nve/sphere
velocity all ramp vx 0 1.5 y 0 3 sum yes
velocity all ramp vy 0 0.6 z 0 3 sum yes
fix 2 all deform 1 xy erate 0.5 xz erate -0.3 yz erate 0.2 remap v
compute tdef all temp/deform
compute_modify tdef extra/dof 0
compute tt all temp
compute_modify tt extra/dof 0
thermo_style custom step c_tdef c_tt
thermo_modify format float %.17g
thermo 500
compute pp all property/local patom1 patom2
compute pl all pair/local dist force fx fy fz p1 p2 p3
dump a all custom 500 mid.dump id radius x y z vx vy vz omegax omegay omegaz
dump_modify a format float %.17g sort id
dump l all local 500 pair.dump index c_pp[1] c_pp[2] c_pl[*]
dump_modify l format float %.17g
run 500
EOI
peer "$LMP" -in in.remapv -log none -screen lmp.out >/dev/null
ok $? "remap v: LAMMPS runs the shear"
set -- $(awk '/^ *Step/ { b = 1; next } b && $1 == 500 { print $2, $3 }' lmp.out)
tdef=$1 ttot=$2
# granum's first state (no step) from that dump
ke0() {
  run "$G" dem -i mid.dump --contacts pair.dump --preset lammps-hooke "$@" --lammps --damping mass \
    --kn 1000 --kt 400 --gn 10 --gt 5 --mu 0.5 --gb 0 --density 1 --protocol gas --steps 0 --log v.tsv
  awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    { printf "%.17g", ($c["Ekin"] - $c["Erot"]) / (1.5 * 27); exit }' v.tsv
}
k=$(ke0 --total-velocities 1.5,-0.9,0.6)
[ $rc -eq 0 ] && [ ! -s err ] && near "$k" "$tdef" 1e-12
ok $? "--total-velocities 1.5,-0.9,0.6: the peculiar kinetic energy = LAMMPS's temp/deform ($k, $tdef), the dumped ft given back (no warning: $(head -c 200 err))"
k=$(ke0)
near "$k" "$ttot" 1e-12 && gt "$(awk -v a="$ttot" -v b="$tdef" 'BEGIN { printf "%.17g", a / b }')" 1.2
ok $? "  without it: LAMMPS's total temp ($k, $ttot; temp/deform $tdef)"
done_testing
