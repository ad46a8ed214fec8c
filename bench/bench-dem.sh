#!/bin/sh
# bench-dem.sh -- granum's reference DEM kernel (`make bench`; run as
# sh bench/bench-dem.sh OUTDIR with $GRANUM set):
#  1. speed against LAMMPS (lmp -in, one process, pair gran/hooke/history,
#     fix nve/sphere) on the scene of issue 12 (see below), N = 9261 and
#     74088 (and 1157625 with BENCH_DEM_BIG=1), three alternating runs,
#     min/median/max; the scaling of granum's cost with N, sorted and in
#     the given (random) order;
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
cpu() { # cpu CMD...: CPU seconds (user + sys) of CMD (GNU time, Debian
  # package `time`); wall seconds when it is missing (said in the table)
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -f '%U %S' -o "$W/time" "$@" >/dev/null 2>"$W/stderr" || { cat "$W/stderr" >&2; return 1; }
    awk '{ printf "%.3f", $1 + $2 }' "$W/time"
  else
    t0=$(date +%s.%N); "$@" >/dev/null 2>"$W/stderr" || { cat "$W/stderr" >&2; return 1; }
    awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }'
  fi
}
clock=$([ -x /usr/bin/time ] && echo "CPU seconds (GNU time)" || echo "wall seconds (no /usr/bin/time)")
rho=2000
meff=$(awk -v rho=$rho 'BEGIN { pi = atan2(0, -1); printf "%.17g", 0.5 * rho * 4 / 3 * pi }')
gn=1000; gt=200
gl=$(awk -v m="$meff" -v g=$gn 'BEGIN { printf "%.17g", g / m }')
gtl=$(awk -v m="$meff" -v g=$gt 'BEGIN { printf "%.17g", g / m }')
dt=$(awk -v m="$meff" 'BEGIN { pi = atan2(0, -1); eta = 1000 / (2 * m); printf "%.17g", pi / sqrt(1e5 / m - eta * eta) / 50 }')

# 1. speed against LAMMPS on the scene of issue 12: N = 9261 spheres, radii
# uniform in [0.8, 1.2], rho 2000, k_n 1e5, k_t 2 k_n/7, gamma_n 2,
# gamma_t 1 (LAMMPS's mass-scaled dashpots: granum --damping mass), mu 0.5,
# compressed and relaxed to nu 0.70 by granum dem, neighbour skin 0.2
# (LAMMPS `neighbor 0.2 bin`, granum --skin 0.2/r_min), dt = t_c/50 of the
# lightest pair, no output; both programs start from the same positions,
# velocities and angular velocities (tests/../bench/dem-scene.awk writes
# the scene for both, the particles in a random order); larger N: the
# same packing replicated R^3 times.  Three alternating runs of each,
# CPU seconds of the whole process (start-up and reading included).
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
scene() { # scene R: $W/sR.dump and $W/sR.data
  [ -s "$W/s$1.dump" ] || awk -v R=$1 -v seed=$1 -v rho=$rho -v dump="$W/s$1.dump" -v data="$W/s$1.data" -f "$SCENE" "$W/pack.dump"
}
scene 1
rmin=$(awk '/^ITEM: PARTICLES/ { p = 1; next } /^ITEM:/ { p = 0 } p { if (m == "" || $5 < m) m = $5 } END { printf "%.17g", m }' "$W/s1.dump")
dtb=$(awk -v r="$rmin" -v rho=$rho 'BEGIN { pi = atan2(0, -1); m = 0.5 * rho * 4 / 3 * pi * r ^ 3; printf "%.17g", pi / sqrt(1e5 / m - 1) / 50 }')
skin=$(awk -v r="$rmin" 'BEGIN { printf "%.17g", 0.2 / r }')
grun() { # grun R STEPS [extra]: CPU seconds of granum on scene R
  r=$1 s=$2; shift 2
  e=$s; [ "$e" -gt 0 ] || e=1 # --every >= 1 (0 steps: the start-up alone)
  cpu "$GRANUM" dem -i "$W/s$r.dump" --lammps --damping mass --protocol gas --steps $s --every $e \
    --dt "$dtb" --kn 1e5 --kt "$kt" --gn 2 --gt 1 --mu 0.5 --gb 0 --density $rho --skin "$skin" \
    --max-overlap 0 --log /dev/null "$@"
}
lrun() { # lrun R STEPS: CPU seconds of LAMMPS on scene R
  cpu "$LMP" -in "$W/in.bench" -var data "$W/s$1.data" -var kt "$kt" -var dt "$dtb" -var nsteps $2 \
    -log none -screen none
}
stats() { # stats V1 V2 ...: min median max
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { printf "%s\t%s\t%s", v[1], v[int((NR + 1) / 2)], v[NR] }'
}
speed="$out/bench-dem-speed.tsv"
sizes="1:5000 2:500"
[ -n "$BENCH_DEM_BIG" ] && sizes="$sizes 5:20"
{
  echo "# bench-dem.sh: the scene of issue 12 (N 9261 jammed at nu 0.70, w 1.5, hooke/history mu 0.5, gamma_n 2, gamma_t 1, skin 0.2, dt = t_c/50 = $dtb); larger N: R^3 replicas"
  echo "# granum: $("$GRANUM" --version 2>/dev/null | head -1) (--lammps --damping mass); LAMMPS: ${LMP:-none}; $clock of the whole process, start-up included; 3 alternating runs"
  echo "# ratio = LAMMPS time / granum time (granum's particle-steps/s over LAMMPS's), run by run"
  printf 'N\tsteps\tgranum_min_s\tgranum_median_s\tgranum_max_s\tlammps_min_s\tlammps_median_s\tlammps_max_s\tratio_min\tratio_median\tratio_max\tgranum_ns_per_particle_step\tlammps_ns_per_particle_step\n'
} >"$speed"
for rs in $sizes; do
  R=${rs%:*} S=${rs#*:}
  scene $R
  N=$(awk '/^ITEM: PARTICLES/ { print $3; exit }' "$W/s$R.dump")
  tg="" tl="" rr=""
  for k in 1 2 3; do
    a=$(grun $R $S)
    b=nan
    [ -n "$LMP" ] && b=$(lrun $R $S)
    tg="$tg $a" tl="$tl $b"
    rr="$rr $(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.3f", b / a }')"
  done
  set -- $(stats $tg); g1=$1 g2=$2 g3=$3
  set -- $(stats $tl); l1=$1 l2=$2 l3=$3
  set -- $(stats $rr); r1=$1 r2=$2 r3=$3
  ng=$(awk -v t="$g2" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * t / (n * s) }')
  nl=$(awk -v t="$l2" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * t / (n * s) }')
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $S $g1 $g2 $g3 $l1 $l2 $l3 $r1 $r2 $r3 $ng $nl >>"$speed"
done
cat "$speed"

# 2. scaling: granum's cost per particle-step against N, N = 1000 (its
# own packing, prepared as the scene's) and the scene replicated R^3
# times (9261, 74088, 250047; 1157625 with BENCH_DEM_BIG=1), particles in
# random order, with the particles re-sorted along the Z curve (default)
# and in their given order (--no-sort), LAMMPS beside them; start-up
# subtracted (a run of 0 steps).  One run each; the last column is the
# sorted cost over its median across N (flat within 20 %: 0.8 .. 1.2).
scal="$out/bench-dem-scaling.tsv"
"$GRANUM" dem -n 1000 -w 1.5 --rmean 1 --nu 0.70 --rate 1e-2 --gas-time 5 --relax-time 20 \
  --mu 0.5 --max-overlap 0 --every 1000000 -o "$W/pack1k.dump" --log /dev/null
[ -s "$W/sk.dump" ] || awk -v R=1 -v seed=7 -v rho=$rho -v dump="$W/sk.dump" -v data="$W/sk.data" -f "$SCENE" "$W/pack1k.dump"
rsz="k:20000 1:2000 2:250 3:80"
[ -n "$BENCH_DEM_BIG" ] && rsz="$rsz 5:20"
: >"$W/scal"
for rs in $rsz; do
  R=${rs%:*} S=${rs#*:}
  [ "$R" = k ] || scene $R
  N=$(awk '/^ITEM: PARTICLES/ { print $3; exit }' "$W/s$R.dump")
  t0=$(grun $R 0); t1=$(grun $R $S)
  u0=$(grun $R 0 --no-sort); u1=$(grun $R $S --no-sort)
  l0=nan l1=nan
  [ -n "$LMP" ] && { l0=$(lrun $R 0); l1=$(lrun $R $S); }
  a=$(awk -v a="$t0" -v b="$t1" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * (b - a) / (n * s) }')
  b=$(awk -v a="$u0" -v b="$u1" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * (b - a) / (n * s) }')
  c=$(awk -v a="$l0" -v b="$l1" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * (b - a) / (n * s) }')
  printf '%s\t%s\t%s\t%s\t%s\n' $N $S $a $b $c >>"$W/scal"
done
med=$(cut -f3 "$W/scal" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
{
  echo "# bench-dem.sh: ns per particle-step against N (N 1000: its own packing prepared as the scene; larger: the scene of table 1 replicated R^3 times; random initial order); $clock, a 0-step run subtracted, one run each"
  printf 'N\tsteps\tsorted_ns_per_particle_step\tgiven_order_ns_per_particle_step\tlammps_ns_per_particle_step\tsorted_over_median\tlammps_over_granum\n'
  awk -F'\t' -v m="$med" -v OFS='\t' '{ print $0, sprintf("%.3f", $3 / m), sprintf("%.3f", $5 / $3) }' "$W/scal"
} >"$scal"
cat "$scal"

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
