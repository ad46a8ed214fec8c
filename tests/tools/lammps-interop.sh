#!/bin/sh
# lammps-interop.sh -- granum state against a real peer: LAMMPS ($LMP, e.g.
# Debian's lmp) runs a small granular scene -- 343 polydisperse spheres
# (d in [0.85, 1]) in a periodic box, pair gran/hooke/history with friction
# 0.5, compressed isotropically by fix deform to nu ~ 0.7 (jammed: C ~ 7)
# and relaxed -- and dumps the atoms (dump custom, %.17g), the contacts
# (compute property/local patom1 patom2 + compute pair/local dist force fx
# fy fz p1..p10, both with `cutoff radius`, dump local: the lammps-hooke
# preset), and its own `compute pressure NULL virial`, `compute pressure
# thermo_temp` (virial + kinetic) and `compute contact/atom` (summed by
# compute reduce).  granum's stress and C must agree with LAMMPS's to 1e-12
# relative.  Off-diagonal components: LAMMPS's pxy is sum l_x f_y / V, which
# is granum's sigma_yx = sxy - axy (granum-state(1)); their tolerance is
# 1e-12 relative to the pressure (an off-diagonal component can be ~0, where
# a relative test of the component itself would be meaningless).
# Skipped (TAP SKIP) when $LMP is empty.  Runs in about a second.
. "$top_srcdir/tests/tools/lib.sh"
if [ -z "$LMP" ]; then
  skip "LAMMPS not available (\$LMP empty)"
  done_testing
  exit $?
fi
cd "$TMPD" || exit 1
cat > in.jam <<'EOF'
units lj
atom_style sphere
boundary p p p
lattice sc 1.0
region box block 0 7 0 7 0 7
create_box 1 box
create_atoms 1 box
variable d atom 0.85+0.15*random(0,1,4711)
set group all diameter v_d
set group all density 1.0
velocity all create 0.1 4928 loop geom
pair_style gran/hooke/history 2000.0 NULL 20.0 NULL 0.5 1
pair_coeff * *
comm_modify vel yes
neighbor 0.2 bin
neigh_modify delay 0 every 1 check yes
timestep 0.002
fix 1 all nve/sphere
fix 2 all deform 1 x final 0 5.9 y final 0 5.9 z final 0 5.9 remap x
run 3000
unfix 2
run 1000
compute pp all property/local patom1 patom2 cutoff radius
compute pl all pair/local dist force fx fy fz p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 cutoff radius
compute ca all contact/atom
compute cs all reduce sum c_ca
compute pr all pressure NULL virial
compute pt all pressure thermo_temp
thermo_style custom step atoms c_cs c_pr[1] c_pr[2] c_pr[3] c_pr[4] c_pr[5] c_pr[6] c_pt[1] c_pt[2] c_pt[3] c_pt[4] c_pt[5] c_pt[6]
thermo_modify format float %.17g norm no
dump a all custom 1 atoms.dump id x y z radius
dump_modify a format float %.17g
dump v all custom 1 atoms-v.dump id x y z radius vx vy vz mass
dump_modify v format float %.17g
dump c all local 1 pairs.dump index c_pp[1] c_pp[2] c_pl[*]
dump_modify c format float %.17g
run 0
EOF
run "$LMP" -in in.jam -log log.lammps -screen none
ok $rc "LAMMPS runs the scene"
[ $rc -eq 0 ] || diag "$TMPD/err"
# the thermo row of the last run, as NAME VALUE lines
awk '/^ *Step / && /c_cs/ { for (i = 1; i <= NF; i++) h[i] = $i; getline;
       for (i = 1; i <= NF; i++) print h[i], $i }' log.lammps > thermo
lmp() { awk -v k="$1" '$1 == k { print $2 }' thermo | tail -n 1; }
atoms=$(lmp Atoms)
[ -n "$atoms" ] && [ "$atoms" -gt 100 ]; ok $? "LAMMPS thermo read ($atoms atoms)"

g() { # g DUMP: granum state on DUMP + pairs.dump, the columns we compare
  "$GRANUM" state --preset lammps-hooke --contacts pairs.dump --no-header \
    --only N,contacts,C,p,sxx,syy,szz,sxy,sxz,syz,axy,axz,ayz "$1"
}
run g atoms.dump
ok $rc "granum state reads the LAMMPS dumps"
[ $rc -eq 0 ] || diag "$TMPD/err"
set -- $(cat "$TMPD/out")
N=$1 contacts=$2 C=$3 p=$4 sxx=$5 syy=$6 szz=$7 sxy=$8 sxz=$9
shift 9
syz=$1 axy=$2 axz=$3 ayz=$4
[ "$N" = "$atoms" ]; ok $? "N = $N particles"
cs=$(lmp c_cs)
# contact/atom counts each contact for both particles: sum = 2 contacts
awk -v a="$cs" -v b="$contacts" 'BEGIN { exit !(a == 2 * b) }'
ok $? "sum of compute contact/atom ($cs) = 2 x granum's contacts ($contacts)"
near "$C" "$(awk -v s="$cs" -v n="$atoms" 'BEGIN { printf "%.17g", s / n }')" 1e-12
ok $? "C = $C agrees with LAMMPS's contact/atom mean to 1e-12"
[ "$contacts" -gt 500 ]; ok $? "the scene is jammed ($contacts contacts, C = $C)"

cmp_tensor() { # cmp_tensor LABEL PREFIX (c_pr or c_pt)
  for k in 1:sxx 2:syy 3:szz; do
    i=${k%%:*} name=${k#*:}
    eval "v=\$$name"
    ref=$(lmp "$2[$i]")
    near "$v" "$ref" 1e-12; ok $? "$1: $name = $v vs LAMMPS $ref (1e-12)"
  done
  for k in 4:sxy:axy 5:sxz:axz 6:syz:ayz; do
    i=${k%%:*} rest=${k#*:} s=${rest%%:*} a=${rest#*:}
    eval "sv=\$$s av=\$$a"
    ref=$(lmp "$2[$i]")
    awk -v s="$sv" -v a="$av" -v r="$ref" -v p="$p" 'BEGIN {
      d = (s - a) - r; if (d < 0) d = -d; if (p < 0) p = -p;
      exit !(d <= 1e-12 * p) }'
    ok $? "$1: $s - $a = sigma_ba vs LAMMPS $2[$i] = $ref (1e-12 p)"
  done
}
cmp_tensor "virial" c_pr

# with velocities and masses: the kinetic part too (compute temp's tensor
# sum m v v, no dof correction, against compute pressure thermo_temp)
run g atoms-v.dump
ok $rc "granum state reads the dump with velocities and masses"
set -- $(cat "$TMPD/out")
p=$4 sxx=$5 syy=$6 szz=$7 sxy=$8 sxz=$9
shift 9
syz=$1 axy=$2 axz=$3 ayz=$4
cmp_tensor "virial + kinetic" c_pt
done_testing
