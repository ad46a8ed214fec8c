#!/bin/sh
# bench-dem.sh -- granum's reference DEM kernel (`make bench`; run as
# sh bench/bench-dem.sh OUTDIR with $GRANUM set):
#  1. speed against LAMMPS (lmp -in, one process, pair gran/hooke/history,
#     fix nve/sphere) on the scene of issue 12 (see below), N = 1000,
#     9261, 111132 and 1000188, three rounds, min/median/max of the
#     whole-process and the step-only ratios (bench-dem-speed.tsv); the
#     scaling of granum's cost per particle-step with N, sorted and in the
#     given (random) order (bench-dem-scaling.tsv); the speed-up of 2
#     threads over 1 (bench-dem-threads.tsv);
#  2. accuracy against the time step: the largest relative energy error of
#     the undamped frictionless packing over 20 t_c (second order), and the
#     error of the restitution coefficient of a damped head-on collision
#     against exp(-pi eta/omega) for granum's predicted-velocity dashpot
#     (second order) and LAMMPS's half-step one (--lammps, first order);
#     a gnuplot chart when gnuplot is there.
set -e
out=${1:?usage: bench-dem.sh OUTDIR}
: "${GRANUM:=granum}"
LMP=${LMP:-$(command -v lmp || true)}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-dem.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
cpu() { bench_time cpu /dev/null "$@"; } # CPU seconds of one run
rho=2000
meff=$(awk -v rho=$rho 'BEGIN { pi = atan2(0, -1); printf "%.17g", 0.5 * rho * 4 / 3 * pi }')
dt=$(awk -v m="$meff" 'BEGIN { pi = atan2(0, -1); eta = 1000 / (2 * m); printf "%.17g", pi / sqrt(1e5 / m - eta * eta) / 50 }')

# The scene of issue 12: N = 9261 spheres, radii uniform in [0.8, 1.2],
# rho 2000, k_n 1e5, k_t 2 k_n/7, gamma_n 2, gamma_t 1 (LAMMPS's
# mass-scaled dashpots: granum --damping mass), mu 0.5, compressed and
# relaxed to nu 0.70 by granum dem, neighbour skin 0.2 (LAMMPS `neighbor
# 0.2 bin`, granum --skin 0.2/r_min), dt = t_c/50 of the lightest pair, no
# output; both programs start from the same positions, velocities and
# angular velocities (bench/dem-scene.awk writes the scene for both, the
# particles in a random order); larger N: the packing replicated RX x RY x
# RZ times.
SCENE="$(dirname "$0")/dem-scene.awk"
"$GRANUM" dem -n 9261 -w 1.5 --rmean 1 --nu 0.70 --rate 1e-2 --gas-time 5 --relax-time 20 \
  --mu 0.5 --max-overlap 0 --every 1000000 -o "$W/pack.dump" --log "$W/pack.tsv"
cat >"$W/in.bench" <<'EOD'
units lj
atom_style sphere
boundary p p p
read_data ${data}
pair_style gran/hooke/history 1e5 ${kt} 2 1 0.5 1
pair_coeff * *
comm_modify vel yes
neighbor 0.2 bin
neigh_modify delay 0 every 1 check yes
timestep ${dt}
fix 1 all nve/sphere
thermo ${nsteps}
run ${nsteps}
EOD
kt=$(awk 'BEGIN { printf "%.17g", 2e5 / 7 }')
awk -v R=1 -v seed=1 -v rho=$rho -v dump="$W/s1x1x1.dump" -v data="$W/s1x1x1.data" -f "$SCENE" "$W/pack.dump"
rmin=$(awk '/^ITEM: PARTICLES/ { p = 1; next } /^ITEM:/ { p = 0 } p { if (m == "" || $5 < m) m = $5 } END { printf "%.17g", m }' "$W/s1x1x1.dump")
dtb=$(awk -v r="$rmin" -v rho=$rho 'BEGIN { pi = atan2(0, -1); m = 0.5 * rho * 4 / 3 * pi * r ^ 3; printf "%.17g", pi / sqrt(1e5 / m - 1) / 50 }')
skin=$(awk -v r="$rmin" 'BEGIN { printf "%.17g", 0.2 / r }')
gcmd() { # gcmd S STEPS: the granum command on scene S (one string)
  e=$2; [ "$e" -gt 0 ] || e=1 # --every >= 1 (0 steps: the start-up alone)
  echo "'$GRANUM' dem -i '$W/$1.dump' --lammps --damping mass --protocol gas --steps $2 --every $e" \
    "--dt $dtb --kn 1e5 --kt $kt --gn 2 --gt 1 --mu 0.5 --gb 0 --density $rho --skin $skin" \
    "--max-overlap 0 --log /dev/null"
}
grun() { # grun S STEPS [extra]: CPU seconds of granum on scene S
  g1=$1 g2=$2; shift 2
  cpu sh -c "exec $(gcmd $g1 $g2) $* </dev/null"
}
lrun() { # lrun S STEPS: CPU seconds of LAMMPS on scene S
  cpu "$LMP" -in "$W/in.bench" -var data "$W/$1.data" -var kt "$kt" -var dt "$dtb" -var nsteps $2 \
    -log none -screen none
}

# Table 1: granum against LAMMPS.  Sizes RX x RY x RZ replicas of the
# 9261 scene (N 1000: its own packing, prepared as the scene), steps
# fewer at the large sizes (the whole table about 5 CPU minutes here);
# BENCH_DEM_SIZES="RX RY RZ:STEPS ..." (k for the N 1000 packing)
# overrides.  Per size three rounds, each granum 0 steps, LAMMPS 0 steps,
# granum STEPS, LAMMPS STEPS in turn: whole-process ratios (start-up and
# reading included, the issue's figure) and step-only ratios (each
# program's STEPS run less its 0-step run of the same round: the cost of
# the steps alone), min/median/max over the rounds.
"$GRANUM" dem -n 1000 -w 1.5 --rmean 1 --nu 0.70 --rate 1e-2 --gas-time 5 --relax-time 20 \
  --mu 0.5 --max-overlap 0 --every 1000000 -o "$W/pack1k.dump" --log /dev/null
[ -s "$W/sk.dump" ] || awk -v R=1 -v seed=7 -v rho=$rho -v dump="$W/sk.dump" -v data="$W/sk.data" -f "$SCENE" "$W/pack1k.dump"
scene3() { # scene3 RX RY RZ: $W/sRXxRYxRZ.dump and .data; sets S (its name)
  S=s$1x$2x$3
  [ -s "$W/$S.dump" ] || awk -v RX=$1 -v RY=$2 -v RZ=$3 -v seed=$1$2$3 -v rho=$rho \
    -v dump="$W/$S.dump" -v data="$W/$S.data" -f "$SCENE" "$W/pack.dump"
}
sizes=${BENCH_DEM_SIZES:-"k:20000 1x1x1:5000 2x2x3:400 6x6x3:40"}
speed="$out/bench-dem-speed.tsv"
scal="$out/bench-dem-scaling.tsv"
{
  echo "# bench-dem.sh: the scene of issue 12 (N 9261 jammed at nu 0.70, w 1.5, hooke/history mu 0.5, gamma_n 2, gamma_t 1, skin 0.2, dt = t_c/50 = $dtb); larger N: RX x RY x RZ replicas; N 1000: its own packing"
  echo "# granum: $("$GRANUM" --version 2>/dev/null | head -1) (--lammps --damping mass, 1 thread); LAMMPS: ${LMP:-none} (1 process); $(bench_clock cpu) of the whole process; 3 rounds (granum 0 steps, LAMMPS 0 steps, granum, LAMMPS in turn)"
  echo "# ratio = LAMMPS time / granum time round by round (granum's particle-steps/s over LAMMPS's): whole process, and steps only (each run less the 0-step run of its round); ns per particle-step of the steps only (medians)"
  printf 'N\treplicas\tsteps\tgranum_min_s\tgranum_median_s\tgranum_max_s\tlammps_min_s\tlammps_median_s\tlammps_max_s\tratio_min\tratio_median\tratio_max\tgranum_setup_s\tlammps_setup_s\tstep_ratio_min\tstep_ratio_median\tstep_ratio_max\tgranum_ns_per_particle_step\tlammps_ns_per_particle_step\n'
} >"$speed"
: >"$W/scal"
for rs in $sizes; do
  rep=${rs%:*} NS=${rs#*:}
  if [ "$rep" = k ]; then S=sk; else
    IFS=x read -r RX RY RZ <<EOR
$rep
EOR
    scene3 $RX $RY $RZ
  fi
  N=$(awk '/^ITEM: PARTICLES/ { print $3; exit }' "$W/$S.dump")
  tg="" tl="" t0g="" t0l="" rr="" sr="" pg="" pl=""
  for k in 1 2 3; do
    a0=$(grun $S 0); b0=nan
    [ -n "$LMP" ] && b0=$(lrun $S 0)
    a=$(grun $S $NS); b=nan
    [ -n "$LMP" ] && b=$(lrun $S $NS)
    tg="$tg $a" tl="$tl $b" t0g="$t0g $a0" t0l="$t0l $b0"
    rr="$rr $(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b / a }')"
    sr="$sr $(awk -v a="$a" -v b="$b" -v c="$a0" -v d="$b0" 'BEGIN { printf "%.3f", (b - d) / (a - c) }')"
    pg="$pg $(awk -v a="$a" -v c="$a0" -v n=$N -v s=$NS 'BEGIN { printf "%.1f", 1e9 * (a - c) / (n * s) }')"
    pl="$pl $(awk -v b="$b" -v d="$b0" -v n=$N -v s=$NS 'BEGIN { printf "%.1f", 1e9 * (b - d) / (n * s) }')"
  done
  g=$(echo $tg | bench_stats) l=$(echo $tl | bench_stats) r=$(echo $rr | bench_stats)
  g0=$(echo $t0g | bench_stats | cut -f2) l0=$(echo $t0l | bench_stats | cut -f2)
  q=$(echo $sr | bench_stats) ng=$(echo $pg | bench_stats | cut -f2) nl=$(echo $pl | bench_stats | cut -f2)
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep $NS "$g" "$l" "$r" $g0 $l0 "$q" $ng $nl >>"$speed"
  printf '%s\t%s\t%s\t%s\t%s\n' $N $rep $NS $ng $nl >>"$W/scal"
done
cat "$speed"

# Table 2: scaling, granum's ns per particle-step (steps only, the medians
# of table 1) against N, with the rows re-sorted along the Z curve at each
# list build (the default) and in the scene's random order (--no-sort, one
# round: a 0-step and a STEPS run); flat within 20 % is the issue's aim:
# the last columns are the sorted cost over its median across N and the
# largest over the smallest.
med=$(cut -f4 "$W/scal" | bench_stats | cut -f2)
{
  echo "# bench-dem.sh: ns per particle-step against N (steps only: a 0-step run subtracted; $(bench_clock cpu)); sorted: table 1's medians; given order: --no-sort, the scene's random order, one round"
  printf 'N\treplicas\tsteps\tsorted_ns_per_particle_step\tgiven_order_ns_per_particle_step\tlammps_ns_per_particle_step\tsorted_over_median\tlammps_over_granum\n'
  while IFS='	' read -r N rep NS ng nl; do
    if [ "$rep" = k ]; then S=sk; else S=s$rep; fi
    u0=$(grun $S 0 --no-sort) u1=$(grun $S $NS --no-sort)
    nu=$(awk -v a="$u0" -v b="$u1" -v n=$N -v s=$NS 'BEGIN { printf "%.1f", 1e9 * (b - a) / (n * s) }')
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep $NS $ng $nu $nl \
      "$(awk -v a=$ng -v m=$med 'BEGIN { printf "%.3f", a / m }')" "$(awk -v a=$ng -v b=$nl 'BEGIN { printf "%.3f", b / a }')"
  done <"$W/scal"
  echo "# sorted: largest over smallest ns per particle-step $(cut -f4 "$W/scal" | sort -g | awk 'NR == 1 { a = $1 } { b = $1 } END { printf "%.3f", b / a }') (flat within 20 %: <= 1.2)"
} >"$scal"
cat "$scal"

# Table 3: threads.  granum --threads 1 against --threads 2, wall seconds
# of the whole process (start-up included), OMP_WAIT_POLICY=passive (the
# setting granum-dem(1) gives for shared machines: idle threads sleep), 3
# alternating runs each; speed-up = 1-thread time / 2-thread time run by
# run.  BENCH_DEM_THREADS="RX RY RZ:STEPS ..." overrides the sizes.
thr="$out/bench-dem-threads.tsv"
{
  echo "# bench-dem.sh: granum --threads 1 and 2 on the scene of table 1, wall seconds of the whole process, OMP_WAIT_POLICY=passive, 3 alternating runs; $(nproc 2>/dev/null || echo '?') processors, load average $(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null)"
  printf 'N\treplicas\tsteps\tthreads1_min_s\tthreads1_median_s\tthreads1_max_s\tthreads2_min_s\tthreads2_median_s\tthreads2_max_s\tspeedup_min\tspeedup_median\tspeedup_max\n'
} >"$thr"
tsizes=${BENCH_DEM_THREADS:-"1x1x1:2000 2x2x3:200"}
for rs in $tsizes; do
  rep=${rs%:*} NS=${rs#*:}
  IFS=x read -r RX RY RZ <<EOR
$rep
EOR
  scene3 $RX $RY $RZ
  N=$(awk '/^ITEM: PARTICLES/ { print $3; exit }' "$W/$S.dump")
  bench_alternate wall 3 env OMP_WAIT_POLICY=passive sh -c "$(gcmd $S $NS) --threads 1" -- \
    env OMP_WAIT_POLICY=passive sh -c "$(gcmd $S $NS) --threads 2"
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep $NS "$(echo $ta | bench_stats)" "$(echo $tb | bench_stats)" "$(echo $tr | bench_stats)" >>"$thr"
done
cat "$thr"

# accuracy against dt
acc="$out/bench-dem-dt.tsv"
"$GRANUM" dem -n 1000 --nu 0.70 --rate 1e-2 --gas-time 5 --relax-time 50 --every 1000000 \
  -o "$W/acc.dump" --log /dev/null
cat "$(dirname "$0")/../tests/data/dem/pair.dump" >"$W/pair.dump"
eref=$(awk -v m="$meff" 'BEGIN { pi = atan2(0, -1); eta = 1000 / (2 * m); w = sqrt(1e5 / m - eta * eta); printf "%.17g", exp(-pi * eta / w) }')
{
  echo "# bench-dem.sh: accuracy against the time step dt = F t_c (t_c of the smallest pair)"
  echo "# energy: undamped frictionless packing (N 1000, w 1.5, nu 0.70), largest |E(t) - E(0)|/E(0) over 20 t_c, sampled every step"
  echo "# restitution: head-on pair (kn 1e5, gn 1000), |e - exp(-pi eta/omega)|/e for the predicted (granum) and half-step (--lammps, LAMMPS's) dashpot velocity"
  printf 'dt_factor\tenergy_error\tenergy_cpu_s\te_error_predicted\te_error_halfstep\n'
} >"$acc"
for F in 0.08 0.04 0.02 0.01 0.005; do
  S=$(awk -v f=$F 'BEGIN { printf "%d", 20 / f + 0.5 }')
  tE=$(cpu "$GRANUM" dem -i "$W/acc.dump" --protocol gas --steps $S --every 1 --dt-factor $F \
    --gn 0 --gb 0 --log "$W/e$F.tsv")
  dE=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    { e = $c["Ekin"] + $c["Epot"]; if (!n++) e0 = e; d = (e - e0) / e0; if (d < 0) d = -d; if (d > m) m = d }
    END { printf "%.3e", m }' "$W/e$F.tsv")
  for mode in "" --lammps; do
    Sp=$(awk -v f=$F 'BEGIN { printf "%d", 4 / f }')
    "$GRANUM" dem -i "$W/pair.dump" $mode --protocol gas --steps $Sp --every $Sp --dt-factor $F \
      --gn 1000 --gb 0 -o "$W/p.dump" --log /dev/null
    er=$(awk -v ref="$eref" '/^ITEM: PARTICLES/ { for (i = 4; i <= NF; i++) c[$i] = i - 3; b++; next } /^ITEM:/ { next }
      b == 2 && $1 == 1 { v1 = $c["vx"] } b == 2 && $1 == 2 { v2 = $c["vx"] }
      END { e = (v2 - v1) / 0.1; d = (e - ref) / ref; if (d < 0) d = -d; printf "%.3e", d }' "$W/p.dump")
    if [ -z "$mode" ]; then ep=$er; else eh=$er; fi
  done
  printf '%s\t%s\t%s\t%s\t%s\n' $F "$dE" "$tE" "$ep" "$eh" >>"$acc"
done
cat "$acc"
if command -v gnuplot >/dev/null 2>&1; then
  gnuplot <<GP && echo "bench-dem: chart $out/bench-dem-dt.png"
set terminal png size 900,600
set output '$out/bench-dem-dt.png'
set datafile separator '\t'
set datafile columnheaders
set logscale xy
set format y '%.0e'
set xlabel 'dt / t_c'
set ylabel 'relative error'
set key left top
set title 'granum dem: accuracy against the time step'
plot '$acc' using 'dt_factor':'energy_error' with linespoints title 'energy, undamped packing (max over 20 t_c)', \
     '' using 'dt_factor':'e_error_predicted' with linespoints title 'restitution, predicted velocity (granum)', \
     '' using 'dt_factor':'e_error_halfstep' with linespoints title 'restitution, half-step velocity (LAMMPS)', \
     '' using 'dt_factor':(column('energy_error')*0+1e-4*(column('dt_factor')/0.02)**2) with lines dt 2 title 'slope 2'
GP
else
  echo "bench-dem: gnuplot not found, chart skipped"
fi
