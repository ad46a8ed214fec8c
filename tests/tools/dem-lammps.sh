#!/bin/sh
# dem-lammps.sh -- granum dem against LAMMPS (pair gran/hooke/history and
# gran/hertz/history, fix nve/sphere), same scenes, same steps.
#
# 1. A dense frictional scene of 27 spheres (tests/data/dem/scene.awk), run
#    with --lammps (LAMMPS's conventions: half-step velocity in the dashpots
#    and the tangential spring, lever arm = radius, no spring increment in
#    the setup force evaluation): the two codes then do the same arithmetic
#    up to the order of the force sums, so they differ by round-off
#    (1e-16) amplified by the chaotic contact dynamics -- measured 2e-15 in
#    positions and 1e-13 in velocities after 1000 steps (LAMMPS 29Sep2021).
#    Tolerances 1e-10 (positions) and 1e-9 (velocities, angular velocities,
#    the virial pressure relative): four orders above that, while any
#    difference in the model (e.g. advancing the spring in the setup
#    evaluation) shows up at 1e-3.
# 2. A head-on collision (gran/hooke): both codes' restitution and contact
#    duration against the closed forms e = exp(-pi eta/omega),
#    t_c = pi/omega; granum's default integrator is second order, LAMMPS's
#    first order in the dashpot (test-dem.c), both within 1e-3 at t_c/50.
. "$top_srcdir/tests/tools/lib.sh"
if [ -z "$LMP" ] || [ ! -x "$LMP" ]; then
  skip "LAMMPS (lmp) not installed"; done_testing; exit 0
fi
G=$GRANUM
D=$top_srcdir/tests/data/dem
cd "$TMPD" || exit 1
awk -v seed=5 -v d=1.05 -v rho=1 -f "$D/scene.awk"
cp "$D/in.scene" .
# LAMMPS's dashpot coefficients multiply m_eff: granum's g = m_eff gamma
meff=$(awk 'BEGIN { pi = atan2(0, -1); printf "%.17g", 0.5 * 4 / 3 * pi * 0.525 ^ 3 }')
gn=$(awk -v m="$meff" 'BEGIN { printf "%.17g", m * 10 }')
gt=$(awk -v m="$meff" 'BEGIN { printf "%.17g", m * 5 }')
ns=1000
for pair in gran/hooke/history gran/hertz/history; do
  case $pair in *hertz*) model=hertz kn=20000 kt=6000 ;; *) model=linear kn=1000 kt=400 ;; esac
  peer "$LMP" -in in.scene -var pair $pair -var kn $kn -var kt $kt -var gamman 10 \
    -var gammat 5 -var xmu 0.5 -var dt 0.001 -var nsteps $ns -log none \
    -screen lmp.out >/dev/null
  ok $? "$pair: LAMMPS runs"
  plmp=$(awk '/^ *Step/ { s = 1; next } s && $1 == n { print $2; exit }' n=$ns lmp.out)
  run "$G" dem -i scene.dump --lammps --protocol gas --steps $ns --every $ns \
    --dt 0.001 --model $model --kn $kn --kt $kt --gn "$gn" --gt "$gt" --mu 0.5 \
    --gb 0 --density 1 -o g.dump --log g.tsv
  run "$G" dem -i scene.dump --lammps --protocol gas --steps $ns --every 10 \
    --dt 0.001 --model $model --kn $kn --kt $kt --gn "$gn" --gt "$gt" --mu 0.5 \
    --gb 0 --density 1 --log g10.tsv
  ok $rc "$pair: granum dem runs the same scene"
  set -- $(awk -f "$D/compare.awk" g.dump lmp.dump)
  diag_line="dx $1 dv $2 dw $3"
  lt "$1" 1e-10 && lt "$2" 1e-9 && lt "$3" 1e-9
  ok $? "$pair: same trajectory after $ns steps ($diag_line)"
  run "$G" state --only p,pkin g.dump
  pg=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { v = $1 - $2 } END { printf "%.17g", v }' "$TMPD/out")
  near "$pg" "$plmp" 1e-9; ok $? "$pair: virial pressure $pg = LAMMPS $plmp"
  sl=$(column sliding g10.tsv | sort -g | tail -1)
  gt "$sl" 0; ok $? "$pair: friction is mobilised ($sl sliding)"
  # the log's builds column against LAMMPS's own count of the same run
  # ("Neighbor list builds", the builds after its setup one): the same
  # skin (LAMMPS's 0.2 = --skin 0.2/r_min) and criterion (a sphere moved
  # more than half the skin), so granum's count is LAMMPS's + 1 (its
  # first build); measured 2 = 1 + 1 (the scene moves little in 1000 steps)
  if [ $model = linear ]; then
    run "$G" dem -i scene.dump --lammps --protocol gas --steps $ns --every $ns \
      --dt 0.001 --model $model --kn $kn --kt $kt --gn "$gn" --gt "$gt" --mu 0.5 \
      --gb 0 --density 1 --skin "$(awk 'BEGIN { printf "%.17g", 0.2 / 0.525 }')" --log gs.tsv
    bg=$(column builds gs.tsv | tail -1) bl=$(awk '/^Neighbor list builds/ { print $NF }' lmp.out)
    [ "$rc" -eq 0 ] && [ "${bl:-0}" -ge 1 ] && [ "${bg:-x}" = $((bl + 1)) ]
    ok $? "$pair: the log's builds $bg = LAMMPS's neighbor list builds $bl + 1"
  fi
done

# 1b. the same on a polydisperse scene (diameters 1.05 (1 +- 0.15)) with
#     LAMMPS's mass-scaled dashpots, F = m* gamma v per pair: granum
#     --damping mass takes LAMMPS's gamma_n, gamma_t themselves
awk -v seed=7 -v d=1.05 -v dw=0.15 -v rho=1 -f "$D/scene.awk"
for pair in gran/hooke/history gran/hertz/history; do
  case $pair in *hertz*) model=hertz kn=20000 kt=6000 ;; *) model=linear kn=1000 kt=400 ;; esac
  peer "$LMP" -in in.scene -var pair $pair -var kn $kn -var kt $kt -var gamman 10 \
    -var gammat 5 -var xmu 0.5 -var dt 0.001 -var nsteps $ns -log none \
    -screen lmp.out >/dev/null
  ok $? "$pair polydisperse: LAMMPS runs"
  plmp=$(awk '/^ *Step/ { s = 1; next } s && $1 == n { print $2; exit }' n=$ns lmp.out)
  run "$G" dem -i scene.dump --lammps --damping mass --protocol gas --steps $ns --every $ns \
    --dt 0.001 --model $model --kn $kn --kt $kt --gn 10 --gt 5 --mu 0.5 \
    --gb 0 --density 1 -o g.dump --log g.tsv
  ok $rc "$pair polydisperse: granum dem --damping mass runs"
  set -- $(awk -f "$D/compare.awk" g.dump lmp.dump)
  diag_line="dx $1 dv $2 dw $3"
  awk -v a="$1" -v b="$2" -v c="$3" 'BEGIN { exit !(a < 1e-10 && b < 1e-9 && c < 1e-9) }'
  ok $? "$pair polydisperse: same trajectory after $ns steps ($diag_line)"
  run "$G" state --only p,pkin g.dump
  pg=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { v = $1 - $2 } END { printf "%.17g", v }' "$TMPD/out")
  near "$pg" "$plmp" 1e-9; ok $? "$pair polydisperse: virial pressure $pg = LAMMPS $plmp"
done

# 1b'. the polydisperse scene in a tilted box (LAMMPS's restricted
#      triclinic box, xy 0.6, xz -0.4, yz 0.3: the lattice sheared with it,
#      scene.awk), read by granum from its native dump's ITEM: TILT and by
#      LAMMPS from the data file's xy xz yz line: the minimum image, the
#      neighbour list and the image shifts take the tilt.  300 steps: the
#      round-off grows about tenfold every 100-150 steps in this fast scene (hertz
#      dw 6e-13 after 100, 1e-11 after 300, 2e-9 after 1000; the
#      orthogonal one 3e-10 after 1000); measured after 300: hooke dx
#      3e-14 dv 3e-13 dw 1e-12, hertz 1e-13, 5e-12, 1e-11
nt=300
awk -v seed=7 -v d=1.05 -v dw=0.15 -v rho=1 -v xy=0.6 -v xz=-0.4 -v yz=0.3 -f "$D/scene.awk"
for pair in gran/hooke/history gran/hertz/history; do
  case $pair in *hertz*) model=hertz kn=20000 kt=6000 ;; *) model=linear kn=1000 kt=400 ;; esac
  peer "$LMP" -in in.scene -var pair $pair -var kn $kn -var kt $kt -var gamman 10 \
    -var gammat 5 -var xmu 0.5 -var dt 0.001 -var nsteps $nt -log none \
    -screen lmp.out >/dev/null
  ok $? "$pair tilted: LAMMPS runs"
  grep -q '^ITEM: BOX BOUNDS xy xz yz pp pp pp' lmp.dump; ok $? "$pair tilted: LAMMPS's dump is triclinic"
  plmp=$(awk '/^ *Step/ { s = 1; next } s && $1 == n { print $2; exit }' n=$nt lmp.out)
  run "$G" dem -i scene.dump --lammps --damping mass --protocol gas --steps $nt --every $nt \
    --dt 0.001 --model $model --kn $kn --kt $kt --gn 10 --gt 5 --mu 0.5 \
    --gb 0 --density 1 -o g.dump --log g.tsv
  ok $rc "$pair tilted: granum dem -i a tilted native dump runs"
  set -- $(awk -f "$D/compare.awk" g.dump lmp.dump)
  diag_line="dx $1 dv $2 dw $3"
  lt "$1" 1e-10 && lt "$2" 1e-9 && lt "$3" 1e-9
  ok $? "$pair tilted: same trajectory after $nt steps ($diag_line)"
  run "$G" state --only p,pkin g.dump
  pg=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { v = $1 - $2 } END { printf "%.17g", v }' "$TMPD/out")
  near "$pg" "$plmp" 1e-9; ok $? "$pair tilted: virial pressure $pg = LAMMPS $plmp"
done

# 1c. the monodisperse scene compressed while it runs: LAMMPS fix deform
#     trate -0.05 along x, y, z with remap x for 1000 steps (nu 0.606 ->
#     0.606 e^0.15), granum --lammps --protocol iso --shape rate at the
#     same rate to the same nu (duration 1 = 1000 steps).  LAMMPS maps the
#     positions at the end of each step, after the forces, and its pair
#     styles see no affine velocity (remap x leaves v alone); granum
#     --lammps does the same (gn_dem.h).  Positions are compared from each
#     box's lo (LAMMPS keeps the box's centre).  Before that convention
#     (the map before the forces, E.l in the contacts) the two differed by
#     1e-4 in positions, 9e-4 in angular velocities.
awk -v seed=5 -v d=1.05 -v rho=1 -f "$D/scene.awk"
cp "$D/in.deform" .
nu=$(awk 'BEGIN { pi = atan2(0, -1); printf "%.17g", pi / 6 * 1.05 ^ 3 * exp(0.15) }')
for pair in gran/hooke/history gran/hertz/history; do
  case $pair in *hertz*) model=hertz kn=20000 kt=6000 ;; *) model=linear kn=1000 kt=400 ;; esac
  peer "$LMP" -in in.deform -var pair $pair -var kn $kn -var kt $kt -var gamman 10 \
    -var gammat 5 -var xmu 0.5 -var dt 0.001 -var nsteps $ns -var rate -0.05 \
    -log none -screen none >/dev/null
  ok $? "$pair fix deform: LAMMPS runs"
  run "$G" dem -i scene.dump --lammps --protocol iso --shape rate --rate 0.05 \
    --nu "$nu" --steps 0 --relax-time 0 --every $ns --dt 0.001 --model $model \
    --kn $kn --kt $kt --gn "$gn" --gt "$gt" --mu 0.5 --gb 0 --density 1 \
    -o g.dump --log g.tsv
  ok $rc "$pair fix deform: granum dem --lammps --shape rate runs"
  Lg=$(column Lx g.tsv | tail -1)
  Ll=$(awk '/^ITEM: BOX BOUNDS/ { getline; v = $2 - $1 } END { printf "%.17g", v }' lmp.dump)
  near "$Lg" "$Ll" 1e-14; ok $? "$pair fix deform: the same box $Lg = $Ll = 3 e^-0.05"
  set -- $(awk -f "$D/compare.awk" g.dump lmp.dump)
  diag_line="dx $1 dv $2 dw $3"
  lt "$1" 1e-10 && lt "$2" 1e-9 && lt "$3" 1e-9
  ok $? "$pair fix deform: same trajectory after $ns steps ($diag_line)"
done

# 2. head-on collision, gran/hooke, dt = t_c/50
cat >pair.data <<'EOD'
two spheres

2 atoms
1 atom types

0 20 xlo xhi
0 20 ylo yhi
0 20 zlo zhi

Atoms # sphere

1 1 2 2000 8.98 10 10
2 1 2 2000 11.02 10 10

Velocities

1 0.05 0 0 0 0 0
2 -0.05 0 0 0 0 0
EOD
cat "$D/pair.dump" >pair.dump # head-on pair, 0.1 apart, closing at 0.1
ms=$(awk 'BEGIN { pi = atan2(0, -1); printf "%.17g", 0.5 * 2000 * 4 / 3 * pi }')
ref=$(awk -v m="$ms" 'BEGIN { pi = atan2(0, -1); eta = 1000 / (2 * m); w = sqrt(1e5 / m - eta * eta);
  printf "%.17g %.17g", exp(-pi * eta / w), pi / w }')
set -- $ref; eref=$1; tcref=$2
dt=$(awk -v t="$tcref" 'BEGIN { printf "%.17g", t / 50 }')
gl=$(awk -v m="$ms" 'BEGIN { printf "%.17g", 1000 / m }')
cat >in.pair <<'EOD'
units lj
atom_style sphere
atom_modify map array
boundary p p p
read_data pair.data
pair_style gran/hooke 1e5 0 ${gl} 0 0 0
pair_coeff * *
comm_modify vel yes
timestep ${dt}
fix 1 all nve/sphere
variable dx equal x[2]-x[1]
variable dv equal vx[2]-vx[1]
fix p all print 1 "${dx} ${dv}" file traj.txt screen no
run 200
EOD
peer "$LMP" -in in.pair -var gl "$gl" -var dt "$dt" -log none -screen none >/dev/null
ok $? "LAMMPS head-on collision runs"
# restitution and duration from the trajectory: crossings of dx = 2
lm=$(awk -v dt="$dt" '!/^#/ { n++; d = 2 - $1; if (p <= 0 && d > 0 && !tin) tin = (n - 1) * dt - dt * d / (d - p);
  if (p > 0 && d <= 0 && tin && !tout) tout = (n - 1) * dt - dt * d / (d - p); p = d; v = $2 }
  END { printf "%.17g %.17g", v / 0.1, tout - tin }' traj.txt)
set -- $lm; elmp=$1; tclmp=$2
near "$elmp" "$eref" 1e-3; ok $? "LAMMPS restitution $elmp = exp(-pi eta/omega) = $eref (1e-3)"
near "$tclmp" "$tcref" 2e-3; ok $? "LAMMPS duration $tclmp = pi/omega = $tcref (2e-3)"
run "$G" dem -i pair.dump --protocol gas --steps 200 --every 200 --dt "$dt" --gn 1000 --gb 0 -o pg.dump --log /dev/null
eg=$(awk '/^ITEM: PARTICLES/ { for (i = 4; i <= NF; i++) c[$i] = i - 3; b++; next } /^ITEM:/ { next }
  b == 2 && $1 == 1 { v1 = $c["vx"] } b == 2 && $1 == 2 { v2 = $c["vx"] } END { printf "%.17g", (v2 - v1) / 0.1 }' pg.dump)
near "$eg" "$eref" 1e-3; ok $? "granum restitution $eg = $eref (1e-3)"
run "$G" dem -i pair.dump --lammps --protocol gas --steps 200 --every 200 --dt "$dt" --gn 1000 --gb 0 -o pl.dump --log /dev/null
el=$(awk '/^ITEM: PARTICLES/ { for (i = 4; i <= NF; i++) c[$i] = i - 3; b++; next } /^ITEM:/ { next }
  b == 2 && $1 == 1 { v1 = $c["vx"] } b == 2 && $1 == 2 { v2 = $c["vx"] } END { printf "%.17g", (v2 - v1) / 0.1 }' pl.dump)
near "$el" "$elmp" 1e-12; ok $? "granum --lammps restitution $el = LAMMPS's $elmp (1e-12)"
done_testing
