#!/bin/sh
# bench-dem.sh -- granum's reference DEM kernel (`make bench`; run as
# sh bench/bench-dem.sh OUTDIR with $GRANUM set):
#  1. speed: CPU time per particle-step for N = 1000..8000 frictional
#     (mu = 0.5, hooke/history) monodisperse spheres jammed at nu = 0.70,
#     and LAMMPS (lmp -in, one process, pair gran/hooke/history, fix
#     nve/sphere) on the same scene for the same number of steps, measured
#     in the same run (CPU seconds by /usr/bin/time, start-up included for
#     both; the scene is read from a file by both);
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
kn=1e5 kt=2e4 rho=2000
meff=$(awk -v rho=$rho 'BEGIN { pi = atan2(0, -1); printf "%.17g", 0.5 * rho * 4 / 3 * pi }')
gn=1000; gt=200
gl=$(awk -v m="$meff" -v g=$gn 'BEGIN { printf "%.17g", g / m }')
gtl=$(awk -v m="$meff" -v g=$gt 'BEGIN { printf "%.17g", g / m }')
dt=$(awk -v m="$meff" 'BEGIN { pi = atan2(0, -1); eta = 1000 / (2 * m); printf "%.17g", pi / sqrt(1e5 / m - eta * eta) / 50 }')

# native dump (last snapshot) -> LAMMPS data file
todata() {
  awk '/^ITEM: BOX/ { getline bx; getline by; getline bz; next }
    /^ITEM: PARTICLES/ { n = $3; delete c; for (i = 4; i <= NF; i++) c[$i] = i - 3; np = 0; inp = 1; next }
    /^ITEM:/ { inp = 0; next }
    inp { np++; id[np] = $1; x[np] = $c["x"]; y[np] = $c["y"]; z[np] = $c["z"]; r[np] = $c["radius"]
          vx[np] = $c["vx"]; vy[np] = $c["vy"]; vz[np] = $c["vz"] }
    END { printf "granum packing\n\n%d atoms\n1 atom types\n\n%s xlo xhi\n%s ylo yhi\n%s zlo zhi\n\nAtoms # sphere\n\n", n, bx, by, bz
      for (k = 1; k <= n; k++) printf "%d 1 %.17g %s %s %s %s\n", id[k], 2 * r[k], rho, x[k], y[k], z[k]
      printf "\nVelocities\n\n"
      for (k = 1; k <= n; k++) printf "%d %s %s %s 0 0 0\n", id[k], vx[k], vy[k], vz[k] }' rho=$rho "$1"
}
cat >"$W/in.bench" <<'EOD'
units lj
atom_style sphere
boundary p p p
read_data ${data}
pair_style gran/hooke/history ${kn} ${kt} ${gl} ${gtl} 0.5 1
pair_coeff * *
comm_modify vel yes
neighbor ${skin} bin
neigh_modify delay 0 every 1 check yes
timestep ${dt}
fix 1 all nve/sphere
thermo ${nsteps}
run ${nsteps}
EOD

speed="$out/bench-dem-speed.tsv"
{
  echo "# bench-dem.sh: CPU time per particle-step, jammed frictional packing (nu 0.70, mu 0.5, w 1)"
  echo "# granum: $("$GRANUM" --version 2>/dev/null | head -1); LAMMPS: ${LMP:-none}; times: $clock, start-up and reading the scene included"
  printf 'N\tsteps\tcontacts_per_particle\tgranum_s\tgranum_ns_per_particle_step\tlammps_s\tlammps_ns_per_particle_step\tratio_granum_over_lammps\n'
} >"$speed"
for N in 1000 2000 4000 8000; do
  "$GRANUM" dem -n $N -w 1 --nu 0.70 --rate 1e-2 --gas-time 5 --relax-time 20 \
    --mu 0.5 --every 1000000 -o "$W/pack$N.dump" --log "$W/pack$N.tsv"
  S=$((16000000 / N))
  C=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i == "C") c = i; h = 1; next } { v = $c } END { print v }' "$W/pack$N.tsv")
  tg=$(cpu "$GRANUM" dem -i "$W/pack$N.dump" --lammps --protocol gas --steps $S \
    --every $S --dt "$dt" --kn $kn --kt $kt --gn $gn --gt $gt --mu 0.5 --gb 0 --density $rho --log /dev/null)
  tl=nan rl=nan ratio=nan
  if [ -n "$LMP" ]; then
    todata "$W/pack$N.dump" >"$W/pack$N.data"
    # the same Verlet skin as granum (0.3 r_min)
    tl=$(cpu "$LMP" -in "$W/in.bench" -var data "$W/pack$N.data" -var kn $kn -var kt $kt \
      -var gl "$gl" -var gtl "$gtl" -var dt "$dt" -var nsteps $S -var skin 0.3 -log none -screen none)
    rl=$(awk -v t="$tl" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * t / (n * s) }')
    ratio=$(awk -v a="$tg" -v b="$tl" 'BEGIN { printf "%.3f", a / b }')
  fi
  rg=$(awk -v t="$tg" -v n=$N -v s=$S 'BEGIN { printf "%.1f", 1e9 * t / (n * s) }')
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $N $S "$C" "$tg" "$rg" "$tl" "$rl" "$ratio" >>"$speed"
done
cat "$speed"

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
