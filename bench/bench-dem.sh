#!/bin/sh
# bench-dem.sh -- granum's reference DEM kernel (`make bench`; run as
# sh bench/bench-dem.sh OUTDIR with $GRANUM set):
#  1. speed against LAMMPS (lmp -in, one process, pair gran/hooke/history,
#     fix nve/sphere) on the scene of issue 12 (see below), N = 1000,
#     9261, 111132 and 1000188 from the same positions, 3 alternating
#     rounds, min/median/max of the whole-process and the step-only ratios
#     and each program's list builds (bench-dem-speed.tsv); the scaling of
#     granum's cost per particle-step with N at equal phases (every N the
#     same warm-up to a checkpoint, then the same timed steps from it),
#     sorted and in the given (random) order, with the list builds of the
#     timed steps (bench-dem-scaling.tsv); the speed-up of 2 threads over
#     1 at N 9261, 111132 and 1000188 from the same checkpoints, with the
#     machine's load (bench-dem-threads.tsv).  The whole took 16 CPU
#     minutes here (49 wall at load 10-22), most of it at N 1000188 (its
#     rows: one warm-up of 1000 steps, 200-step runs, 40 steps against
#     LAMMPS); the BENCH_DEM_* variables below choose the sizes and steps
#     (BENCH_DEM_ACCURACY=0 skips part 2);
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

# Timing.  tm CMD...: one run of CMD (its stdout in $W/run.out, stderr in
# $W/run.err), sets Tw and Tc, the wall and CPU seconds of the whole
# process (bench/bench-time: wait4's user + system, threads included;
# GNU time when $BENCH_TIME is not set).
tm() {
  if [ -n "${BENCH_TIME:-}" ]; then
    set -- $("$BENCH_TIME" 1 - sh -c 'exec "$@" >"$0.out" 2>"$0.err"' "$W/run" "$@")
    Tw=$1 Tc=$2 st=$6
  else
    st=0
    /usr/bin/time -f '%e %U %S' -o "$W/time" "$@" >"$W/run.out" 2>"$W/run.err" || st=1
    read -r Tw tu ts <"$W/time"
    Tc=$(awk -v u="$tu" -v s="$ts" 'BEGIN { printf "%.3f", u + s }')
  fi
  [ "$st" = 0 ] || { cat "$W/run.err" >&2; echo "bench-dem: failed: $*" >&2; exit 1; }
}
clock=$([ -n "${BENCH_TIME:-}" ] && echo "bench/bench-time (wait4 user + system)" || bench_clock cpu)
# lastcol FILE COL: column COL (by name) of the last row of a granum log
lastcol() {
  awk -F'\t' -v col="$2" '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    { if (!n++) a = $c[col]; b = $c[col] } END { print b }' "$1"
}
# builds FILE: the list builds between the first and the last row of a log
builds() {
  awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
    { if (!n++) a = $c["builds"]; b = $c["builds"] } END { print b - a }' "$1"
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a / b }'; }
nsps() { # nsps T T0 N STEPS: ns per particle-step of T less T0
  awk -v a="$1" -v c="$2" -v n="$3" -v s="$4" 'BEGIN { printf "%.1f", 1e9 * (a - c) / (n * s) }'
}
med() { bench_stats | cut -f2; }
# idle share of the machine's processors between two reads of /proc/stat
cpustat() { awk '/^cpu / { print $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9, $5 + $6; exit }' /proc/stat 2>/dev/null || echo "0 0"; }
idle() { # idle "TOTAL0 IDLE0" "TOTAL1 IDLE1": percent idle
  echo "$1 $2" | awk '{ d = $3 - $1; printf "%.0f", (d > 0 ? 100 * ($4 - $2) / d : -1) }'
}
loadavg() { cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo '?'; }
# LAMMPS without an orted daemon (one process: Open MPI's singleton)
OMPI_MCA_ess_singleton_isolated=1
export OMPI_MCA_ess_singleton_isolated

GOPT="--lammps --damping mass --protocol gas --dt $dtb --kn 1e5 --kt $kt --gn 2 --gt 1 --mu 0.5 --gb 0 --density $rho --skin $skin --max-overlap 0"
grun() { # grun S STEPS [extra]: granum on scene S from its dump (log $W/g.tsv)
  g1=$1 g2=$2; shift 2
  e=$g2; [ "$e" -gt 0 ] || e=1 # --every >= 1 (0 steps: the start-up alone)
  tm "$GRANUM" dem -i "$W/$g1.dump" $GOPT --steps $g2 --every $e --log "$W/g.tsv" "$@"
}
rrun() { # rrun CK STEPS [extra]: granum from checkpoint CK (log $W/g.tsv)
  g1=$1 g2=$2; shift 2
  e=$g2; [ "$e" -gt 0 ] || e=1
  tm "$GRANUM" dem --restart "$g1" --protocol gas --steps $g2 --every $e --log "$W/g.tsv" "$@"
}
lrun() { # lrun S STEPS: LAMMPS on scene S (log $W/l.log)
  tm "$LMP" -in "$W/in.bench" -var data "$W/$1.data" -var kt "$kt" -var dt "$dtb" -var nsteps $2 \
    -log "$W/l.log" -screen none
}
lbuilds() { awk '/^Neighbor list builds/ { print $NF }' "$W/l.log"; }

"$GRANUM" dem -n 1000 -w 1.5 --rmean 1 --nu 0.70 --rate 1e-2 --gas-time 5 --relax-time 20 \
  --mu 0.5 --max-overlap 0 --every 1000000 -o "$W/pack1k.dump" --log /dev/null
awk -v R=1 -v seed=7 -v rho=$rho -v dump="$W/sk.dump" -v data="$W/sk.data" -f "$SCENE" "$W/pack1k.dump"
scene() { # scene k | RXxRYxRZ: $W/S.dump and .data made; sets S (its name) and N
  if [ "$1" = k ]; then S=sk; else
    S=s$1
    IFS=x read -r RX RY RZ <<EOR
$1
EOR
    [ -s "$W/$S.dump" ] || awk -v RX=$RX -v RY=$RY -v RZ=$RZ -v seed=$RX$RY$RZ -v rho=$rho \
      -v dump="$W/$S.dump" -v data="$W/$S.data" -f "$SCENE" "$W/pack.dump"
  fi
  N=$(awk '/^ITEM: PARTICLES/ { print $3; exit }' "$W/$S.dump")
}
R=${BENCH_DEM_ROUNDS:-3}

# Table 1: granum against LAMMPS, both from the same scene (positions,
# velocities, angular velocities; no tangential springs in either), the
# same steps.  Sizes: RX x RY x RZ replicas of the 9261 scene (k: the N
# 1000 packing prepared as the scene), steps fewer at the large sizes;
# BENCH_DEM_SIZES="REP:STEPS ..." overrides (default below: about 4 CPU
# minutes here, 1000188 the most of it), BENCH_DEM_ROUNDS the rounds [3].
# Per size each round runs granum 0 steps, LAMMPS 0 steps, granum STEPS,
# LAMMPS STEPS in turn: whole-process ratios (start-up and reading
# included, the issue's figure) and step-only ratios (each program's STEPS
# run less its 0-step run of the same round: the steps alone), min/median/
# max over the rounds; the list builds of each program during the steps
# (granum's log column builds less its first build; LAMMPS's "Neighbor
# list builds"), so that a reader sees both ran the same phase; the
# issue's target (1.5 at 9261, 1 elsewhere) beside them.
sizes=${BENCH_DEM_SIZES:-"k:20000 1x1x1:5000 2x2x3:400 6x6x3:40"}
speed="$out/bench-dem-speed.tsv"
{
  echo "# bench-dem.sh: the scene of issue 12 (N 9261 jammed at nu 0.70, w 1.5, hooke/history mu 0.5, gamma_n 2, gamma_t 1, skin 0.2, dt = t_c/50 = $dtb); larger N: RX x RY x RZ replicas; N 1000: its own packing"
  echo "# granum: $("$GRANUM" --version 2>/dev/null | head -1) (--lammps --damping mass, 1 thread); LAMMPS: ${LMP:-none} (1 process); CPU seconds of the whole process, $clock; $R rounds (granum 0 steps, LAMMPS 0 steps, granum, LAMMPS in turn); load average $(loadavg) at the start"
  echo "# ratio = LAMMPS time / granum time round by round (granum's particle-steps/s over LAMMPS's): whole process, and steps only (each run less the 0-step run of its round); ns per particle-step of the steps only (medians); builds: neighbour-list builds during the steps; target: the issue's least ratio"
  printf 'N\treplicas\tsteps\tgranum_min_s\tgranum_median_s\tgranum_max_s\tlammps_min_s\tlammps_median_s\tlammps_max_s\tratio_min\tratio_median\tratio_max\tgranum_setup_s\tlammps_setup_s\tstep_ratio_min\tstep_ratio_median\tstep_ratio_max\tgranum_ns_per_particle_step\tlammps_ns_per_particle_step\tgranum_builds\tlammps_builds\ttarget\n'
} >"$speed"
for rs in $sizes; do
  rep=${rs%:*} NS=${rs#*:}
  scene $rep
  tg="" tl="" t0g="" t0l="" rr="" sr="" pg="" pl="" k=0
  while [ $k -lt $R ]; do
    grun $S 0; a0=$Tc; b0=nan
    [ -n "$LMP" ] && { lrun $S 0; b0=$Tc; }
    grun $S $NS; a=$Tc; b=nan bg=$(($(lastcol "$W/g.tsv" builds) - 1)) bl=-
    [ -n "$LMP" ] && { lrun $S $NS; b=$Tc bl=$(lbuilds); }
    tg="$tg $a" tl="$tl $b" t0g="$t0g $a0" t0l="$t0l $b0"
    rr="$rr $(ratio $b $a)"
    sr="$sr $(awk -v a="$a" -v b="$b" -v c="$a0" -v d="$b0" 'BEGIN { printf "%.3f", (b - d) / (a - c) }')"
    pg="$pg $(nsps $a $a0 $N $NS)" pl="$pl $(nsps $b $b0 $N $NS)"
    k=$((k + 1))
  done
  target=1; [ "$N" = 9261 ] && target=1.5
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep $NS "$(echo $tg | bench_stats)" \
    "$(echo $tl | bench_stats)" "$(echo $rr | bench_stats)" $(echo $t0g | med) $(echo $t0l | med) \
    "$(echo $sr | bench_stats)" $(echo $pg | med) $(echo $pl | med) $bg $bl $target >>"$speed"
done
cat "$speed"

# Table 2: scaling, granum's ns per particle-step against N at equal
# phases.  Every N runs the same protocol: WARM steps from its scene
# (no springs yet: the packing rearranges and the list is rebuilt often
# at first, every ~80 steps at N 9261 against ~500 after 1000 steps),
# which write a checkpoint (springs included); then from that checkpoint
# (--restart: exact) a 0-step run and a STEPS run in turn, ROUNDS times;
# ns per particle-step = (STEPS run - 0-step run) / (N STEPS), min/median/
# max over the rounds, and the list builds in those STEPS (the same in
# every round: the restart is exact).  Sorted: the default (re-sorted
# along the Z curve at every build); given order: the same protocol with
# --no-sort from the scene's random order (warm-up included), one round,
# for N <= BENCH_DEM_GIVEN_MAX [200000].  Flat within 20 % is the issue's
# aim: each sorted row over the rows' median, and the largest over the
# smallest.  The rounds are R ceil(NREF / N) below N NREF (a 200-step
# run at N 1000 is 20 ms against a start-up of 80: the median of many
# differences), R above; the given order takes one in R of them.
# BENCH_DEM_SCALING="REP ..." (default k 1x1x1 2x2x3 6x6x3: N 1000 to
# 1000188), BENCH_DEM_WARM [1000], BENCH_DEM_STEPS [200],
# BENCH_DEM_NREF [20000].
ssizes=${BENCH_DEM_SCALING:-"k 1x1x1 2x2x3 6x6x3"}
WARM=${BENCH_DEM_WARM:-1000}
NS=${BENCH_DEM_STEPS:-200}
GMAX=${BENCH_DEM_GIVEN_MAX:-200000}
NREF=${BENCH_DEM_NREF:-20000}
scal="$out/bench-dem-scaling.tsv"
: >"$W/scal"
for rep in $ssizes; do
  scene $rep
  tm "$GRANUM" dem -i "$W/$S.dump" $GOPT --steps $WARM --every $WARM --log /dev/null --checkpoint "$W/$S.ck"
  tw=$Tc pg="" k=0
  # more rounds where a run is short (N < NREF): R ceil(NREF / N)
  RN=$(awk -v r=$R -v n=$N -v m=$NREF 'BEGIN { k = int((m + n - 1) / n); print r * (k > 1 ? k : 1) }')
  while [ $k -lt $RN ]; do
    rrun "$W/$S.ck" 0; a0=$Tc
    rrun "$W/$S.ck" $NS; a=$Tc
    pg="$pg $(nsps $a $a0 $N $NS)" b=$(builds "$W/g.tsv")
    k=$((k + 1))
  done
  gv=- gb=-
  if [ "$N" -le "$GMAX" ]; then
    tm "$GRANUM" dem -i "$W/$S.dump" $GOPT --no-sort --steps $WARM --every $WARM --log /dev/null \
      --checkpoint "$W/$S.ckg"
    pv="" k=0
    while [ $k -lt $((RN / R)) ]; do
      rrun "$W/$S.ckg" 0; a0=$Tc
      rrun "$W/$S.ckg" $NS; pv="$pv $(nsps $Tc $a0 $N $NS)" gb=$(builds "$W/g.tsv")
      k=$((k + 1))
    done
    gv=$(echo $pv | med)
    rm -f "$W/$S.ckg"
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep "$(echo $pg | bench_stats)" $b $gv $gb $tw $RN >>"$W/scal"
done
m=$(cut -f4 "$W/scal" | med)
{
  echo "# bench-dem.sh: ns per particle-step against N at equal phases: every N $WARM warm-up steps from its scene to a checkpoint, then rounds (R ceil($NREF/N), R = $R) of a 0-step and a $NS-step run from it (--restart), the difference over N x $NS; $clock; load average $(loadavg) at the end"
  echo "# sorted: the default order (Z curve at every build); given: --no-sort from the scene's random order (the same protocol, one round; - above N $GMAX); builds: neighbour-list builds in the $NS timed steps; over_median: the sorted median over the rows' median"
  printf 'N\treplicas\tsorted_min_ns\tsorted_median_ns\tsorted_max_ns\tbuilds\tgiven_order_ns\tgiven_builds\twarmup_cpu_s\trounds\tover_median\n'
  while IFS='	' read -r N rep a b c bd gv gb tw rn; do
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep $a $b $c $bd $gv $gb $tw $rn "$(ratio $b $m)"
  done <"$W/scal"
  cut -f4 "$W/scal" | sort -g | awk 'NR == 1 { a = $1 } { b = $1 } END { r = b / a
    printf "# sorted medians: largest over smallest %.3f (flat within 20 %%: <= 1.2: %s)\n", r, r <= 1.2 ? "yes" : "no" }'
} >"$scal"
cat "$scal"

# Table 3: threads.  granum --threads 1 against --threads 2 from table 2's
# checkpoints (the same phase), OMP_WAIT_POLICY=passive (the setting
# granum-dem(1) gives for shared machines: idle threads sleep); per round
# a 0-step and a STEPS run at 1 thread, then at 2; wall seconds; speed-up
# = 1-thread over 2-thread time round by round, of the whole process and
# of the steps alone (less the 0-step runs), min/median/max; the CPU
# seconds of the 2-thread steps over the 1-thread ones; the load average
# before and after each row and the share of the machine's processors
# idle during it (other work on the second core makes the figure
# meaningless: read it on a quiet machine).  BENCH_DEM_THREADS="REP ..."
# (among table 2's sizes) [1x1x1 2x2x3 6x6x3], the steps BENCH_DEM_STEPS.
thr="$out/bench-dem-threads.tsv"
{
  echo "# bench-dem.sh: granum --threads 1 and 2 from table 2's checkpoints ($NS steps), OMP_WAIT_POLICY=passive, $R rounds; wall seconds; $(nproc 2>/dev/null || echo '?') processors; speed-up = 1-thread time / 2-thread time: whole process and steps only (0-step runs subtracted); cpu_ratio: 2-thread CPU of the steps over 1-thread's; idle: percent of the machine's processor time idle during the row"
  printf 'N\treplicas\tsteps\tthreads1_median_s\tthreads2_median_s\tspeedup_min\tspeedup_median\tspeedup_max\tstep_speedup_min\tstep_speedup_median\tstep_speedup_max\tcpu_ratio\tload_before\tload_after\tidle_percent\n'
} >"$thr"
tsizes=${BENCH_DEM_THREADS:-"1x1x1 2x2x3 6x6x3"}
OMP_WAIT_POLICY=passive
export OMP_WAIT_POLICY
for rep in $tsizes; do
  scene $rep
  [ -s "$W/$S.ck" ] || { echo "bench-dem: threads: $rep is not among BENCH_DEM_SCALING's sizes" >&2; continue; }
  l0=$(loadavg) c0=$(cpustat) w1="" w2="" sp="" ss="" cr="" k=0
  while [ $k -lt $R ]; do
    rrun "$W/$S.ck" 0 --threads 1; a0=$Tw c10=$Tc
    rrun "$W/$S.ck" $NS --threads 1; a=$Tw c1=$Tc
    rrun "$W/$S.ck" 0 --threads 2; b0=$Tw c20=$Tc
    rrun "$W/$S.ck" $NS --threads 2; b=$Tw c2=$Tc
    w1="$w1 $a" w2="$w2 $b" sp="$sp $(ratio $a $b)"
    ss="$ss $(awk -v a=$a -v c=$a0 -v b=$b -v d=$b0 'BEGIN { printf "%.3f", (a - c) / (b - d) }')"
    cr="$cr $(awk -v a=$c1 -v c=$c10 -v b=$c2 -v d=$c20 'BEGIN { printf "%.3f", (b - d) / (a - c) }')"
    k=$((k + 1))
  done
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $rep $NS $(echo $w1 | med) $(echo $w2 | med) \
    "$(echo $sp | bench_stats)" "$(echo $ss | bench_stats)" $(echo $cr | med) $l0 $(loadavg) "$(idle "$c0" "$(cpustat)")" >>"$thr"
done
cat "$thr"
unset OMP_WAIT_POLICY
for rep in $ssizes; do scene $rep; rm -f "$W/$S.ck"; done

# accuracy against dt (BENCH_DEM_ACCURACY=0 skips it)
[ "${BENCH_DEM_ACCURACY:-1}" != 0 ] || exit 0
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
