#!/bin/sh
# lammps-interop.sh -- granum state against a real peer: LAMMPS ($LMP, e.g.
# Debian's lmp) runs a small granular scene -- 343 polydisperse spheres
# (d in [0.85, 1]) in a periodic box, friction 0.5, compressed
# isotropically by fix deform to nu ~ 0.7 (jammed: C ~ 7) and relaxed --
# and dumps the atoms (dump custom, %.17g), the contacts (compute
# property/local patom1 patom2 + compute pair/local dist force fx fy fz
# p1..., both with `cutoff radius`, dump local), and its own `compute
# pressure NULL virial`, `compute pressure thermo_temp` (virial + kinetic)
# and `compute contact/atom` (summed by compute reduce).  granum's stress
# and C must agree with LAMMPS's to 1e-12 relative.  Off-diagonal
# components: LAMMPS's pxy is sum l_x f_y / V, which is granum's
# sigma_yx = sxy - axy (granum-state(1)); their tolerance is 1e-12 relative
# to the pressure (an off-diagonal component can be ~0, where a relative
# test of the component itself would be meaningless).
# The scene runs twice: with pair gran/hooke/history (preset lammps-hooke:
# granum takes the branch vector by minimum image between the centres) and
# with pair granular hooke + linear_history (preset lammps-granular: the
# branch vector p10..p12 comes from the dump).
# Each snapshot is also converted (granum convert) to the native text format
# and to HDF5, whose state must be the same digit for digit.
# Skipped (TAP SKIP) when $LMP is empty.  Runs in about two seconds.
. "$top_srcdir/tests/tools/lib.sh"
if [ -z "$LMP" ]; then
  skip "LAMMPS not available (\$LMP empty)"
  done_testing
  exit $?
fi
cd "$TMPD" || exit 1

lmp() { awk -v k="$1" '$1 == k { print $2 }' thermo | tail -n 1; }
g() { # g PRESET PAIRS ATOMS: granum state, the columns compared
  "$GRANUM" state --preset "$1" --contacts "$2" --no-header \
    --only N,contacts,C,p,sxx,syy,szz,sxy,sxz,syz,axy,axz,ayz "$3"
}
cmp_tensor() { # cmp_tensor LABEL PREFIX (c_pr or c_pt); values in $sxx...
  # LAMMPS's six components (each the last thermo row's, lmp's rule), the
  # differences s - a and the tolerance 1e-12 |p| from one awk, a line each
  awk -v k="$2" -v sxy="$sxy" -v axy="$axy" -v sxz="$sxz" -v axz="$axz" \
    -v syz="$syz" -v ayz="$ayz" -v p="$p" '
    { for (i = 1; i <= 6; i++) if ($1 == k "[" i "]") r[i] = $2 }
    END { for (i = 1; i <= 6; i++) print r[i]
          printf "%.17g\n%.17g\n%.17g\n", sxy - axy, sxz - axz, syz - ayz
          if (p < 0) p = -p; printf "%.17g\n", 1e-12 * p }' thermo >"$TMPD/lmp.ref"
  { read -r ref1; read -r ref2; read -r ref3; read -r ref4; read -r ref5
    read -r ref6; read -r d4; read -r d5; read -r d6; read -r tol; } <"$TMPD/lmp.ref"
  for k in 1:sxx 2:syy 3:szz; do
    i=${k%%:*} cname=${k#*:}
    eval "v=\$$cname ref=\$ref$i"
    near "$v" "$ref" 1e-12; ok $? "$1: $cname = $v vs LAMMPS $ref (1e-12)"
  done
  for k in 4:sxy:axy 5:sxz:axz 6:syz:ayz; do
    i=${k%%:*} rest=${k#*:}
    s=${rest%%:*} a=${rest#*:}
    eval "sv=\$$s av=\$$a ref=\$ref$i d=\$d$i"
    finite "$sv" "$av" "$p" && near_abs "$d" "$ref" "$tol"
    ok $? "$1: $s - $a = sigma_ba vs LAMMPS $2[$i] = $ref (1e-12 p)"
  done
}
read_row() { # the columns of g's output into variables
  set -- $(cat "$TMPD/out")
  N=$1 contacts=$2 C=$3 p=$4 sxx=$5 syy=$6 szz=$7 sxy=$8 sxz=$9
  shift 9
  syz=$1 axy=$2 axz=$3 ayz=$4
}

scene() { # scene NAME PRESET PAIR_STYLE PAIR_COEFF PAIR_LOCAL_P
  name=$1 preset=$2
  {
    echo "units lj"
    echo "atom_style sphere"
    echo "boundary p p p"
    echo "lattice sc 1.0"
    echo "region box block 0 7 0 7 0 7"
    echo "create_box 1 box"
    echo "create_atoms 1 box"
    echo "variable d atom 0.85+0.15*random(0,1,4711)"
    echo "set group all diameter v_d"
    echo "set group all density 1.0"
    echo "velocity all create 0.1 4928 loop geom"
    echo "pair_style $3"
    echo "pair_coeff * * $4"
    echo "comm_modify vel yes"
    echo "neighbor 0.2 bin"
    echo "neigh_modify delay 0 every 1 check yes"
    echo "timestep 0.002"
    echo "fix 1 all nve/sphere"
    echo "fix 2 all deform 1 x final 0 5.9 y final 0 5.9 z final 0 5.9 remap x"
    echo "run 2000"
    echo "unfix 2"
    echo "run 500"
    echo "compute pp all property/local patom1 patom2 cutoff radius"
    echo "compute pl all pair/local dist force fx fy fz $5 cutoff radius"
    echo "compute ca all contact/atom"
    echo "compute cs all reduce sum c_ca"
    echo "compute pr all pressure NULL virial"
    echo "compute pt all pressure thermo_temp"
    echo "thermo_style custom step atoms c_cs c_pr[1] c_pr[2] c_pr[3] c_pr[4] c_pr[5] c_pr[6] c_pt[1] c_pt[2] c_pt[3] c_pt[4] c_pt[5] c_pt[6]"
    echo "thermo_modify format float %.17g norm no"
    echo "dump a all custom 1 $name-atoms.dump id x y z radius"
    echo "dump_modify a format float %.17g"
    echo "dump v all custom 1 $name-atoms-v.dump id x y z radius vx vy vz mass"
    echo "dump_modify v format float %.17g"
    echo "dump c all local 1 $name-pairs.dump index c_pp[1] c_pp[2] c_pl[*]"
    echo "dump_modify c format float %.17g"
    echo "run 0"
  } > "in.$name"
  run "$LMP" -in "in.$name" -log "$name.log" -screen none
  ok $rc "$name: LAMMPS runs the scene"
  if [ $rc -ne 0 ]; then diag "$TMPD/err"; return; fi
  # the thermo row of the last run, as NAME VALUE lines
  awk '/^ *Step / && /c_cs/ { for (i = 1; i <= NF; i++) h[i] = $i; getline;
         for (i = 1; i <= NF; i++) print h[i], $i }' "$name.log" > thermo
  atoms=$(lmp Atoms)
  [ -n "$atoms" ] && [ "$atoms" -gt 100 ]
  ok $? "$name: LAMMPS thermo read ($atoms atoms)"

  run g "$preset" "$name-pairs.dump" "$name-atoms.dump"
  ok $rc "$name: granum state reads the LAMMPS dumps (--preset $preset)"
  if [ $rc -ne 0 ]; then diag "$TMPD/err"; return; fi
  read_row
  [ "$N" = "$atoms" ]; ok $? "$name: N = $N particles"
  cs=$(lmp c_cs)
  # contact/atom counts each contact for both particles: sum = 2 contacts
  near "$cs" "$((2 * contacts))" 0
  ok $? "$name: sum of compute contact/atom ($cs) = 2 x granum's contacts ($contacts)"
  near "$C" "$(awk -v s="$cs" -v n="$atoms" 'BEGIN { printf "%.17g", s / n }')" 1e-12
  ok $? "$name: C = $C agrees with LAMMPS's contact/atom mean to 1e-12"
  [ "$contacts" -gt 500 ]
  ok $? "$name: the scene is jammed ($contacts contacts, C = $C)"
  cmp_tensor "$name, virial" c_pr

  # with velocities and masses: the kinetic part too (compute temp's tensor
  # sum m v v, no dof correction, against compute pressure thermo_temp)
  run g "$preset" "$name-pairs.dump" "$name-atoms-v.dump"
  ok $rc "$name: granum state reads the dump with velocities and masses"
  read_row
  cmp_tensor "$name, virial + kinetic" c_pt

  # the same snapshot through granum's own formats: granum convert to the
  # native text (gzip'ed) and to HDF5, then granum state must print the
  # same row, digit for digit (both formats keep every bit)
  cp "$TMPD/out" "$TMPD/lammps.row"
  for fmt in dump.gz h5; do
    "$GRANUM" convert --preset "$preset" --contacts "$name-pairs.dump" \
      -o "$name.$fmt" "$name-atoms-v.dump" 2> "$TMPD/err"
    st=$?
    run "$GRANUM" state --no-header \
      --only N,contacts,C,p,sxx,syy,szz,sxy,sxz,syz,axy,axz,ayz "$name.$fmt"
    [ $st -eq 0 ] && [ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/lammps.row"
    ok $? "$name: converted to .$fmt, the same state digit for digit"
  done
}

scene hooke lammps-hooke "gran/hooke/history 2000.0 NULL 20.0 NULL 0.5 1" "" \
  "p1 p2 p3 p4 p5 p6 p7 p8 p9 p10"
scene granular lammps-granular granular \
  "hooke 2000.0 20.0 tangential linear_history 1600.0 1.0 0.5 damping mass_velocity" \
  "p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 p12"
done_testing
