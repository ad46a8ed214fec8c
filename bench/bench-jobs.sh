#!/bin/sh
# bench-jobs.sh -- granum state --jobs 1 against --jobs 2 (`make bench`; run
# as sh bench/bench-jobs.sh OUTDIR with $GRANUM and $BENCH_TIME (bench/
# bench-time) set).  The scene: BENCH_JOBS_SNAPS (20) snapshots of a
# periodic simple cubic lattice of 22^3 spheres with their 3N neighbour
# contacts (random forces, bench/lib.sh's bench_lattice, as bench-cg.sh),
# granum's native text, every column (rattlers, fabric, eigenvalues), in
# two shapes: one file of all the snapshots (one reader feeds the workers)
# and a file series, one file per step (each worker reads whole files with
# its own reader).
# Time: whole process (bench-time), wall seconds (the point of threads) and
# CPU seconds (user + sys: what the threads cost), the two runs alternating,
# BENCH_JOBS_RUNS (3) of each; min/median/max of each and of the speed-up
# wall(1)/wall(2) run by run.  The machine is shared: the other users' load
# lowers the speed-up; the rows are checked equal after every pair.
set -e
out=${1:?usage: bench-jobs.sh OUTDIR}
: "${GRANUM:=granum}"
: "${BENCH_TIME:?the path of bench/bench-time}"
SNAPS=${BENCH_JOBS_SNAPS:-20}
RUNS=${BENCH_JOBS_RUNS:-3}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-jobs.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
bench_lattice 22 "$SNAPS" >"$W/s.dump"
awk -v dir="$W" '/^ITEM: TIMESTEP/ { getline; f = dir "/series." $1 ".dump"
  print "ITEM: TIMESTEP" > f; print $1 > f; next } { print > f }' "$W/s.dump"
tab="$out/bench-jobs.tsv"
{
  echo "# bench-jobs.sh: granum state (every column) --jobs 1 vs --jobs 2, $SNAPS snapshots of 22^3 spheres, 3N contacts: one native dump, and a series of one file per snapshot"
  echo "# time: whole process, $RUNS alternating runs each ($(nproc) cores, shared): wall and cpu (user + sys) seconds; speedup = wall(1)/wall(2) run by run; same: the rows byte-identical"
  printf 'input\tsnapshots\tj1_wall_min\tj1_wall_med\tj1_wall_max\tj2_wall_min\tj2_wall_med\tj2_wall_max\tj1_cpu_min\tj1_cpu_med\tj1_cpu_max\tj2_cpu_min\tj2_cpu_med\tj2_cpu_max\tspeedup_min\tspeedup_med\tspeedup_max\tsame\n'
} >"$tab"
for shape in file series; do
  if [ $shape = file ]; then in="$W/s.dump"; else in="$W/series.*.dump"; fi
  w1=""; w2=""; c1=""; c2=""; sp=""; same=yes
  r=0
  while [ $r -lt "$RUNS" ]; do
    set -- $("$BENCH_TIME" 1 "$W/o1" "$GRANUM" state --no-header --jobs 1 "$in")
    [ "$6" = 0 ] || { echo "bench-jobs: granum state --jobs 1 failed" >&2; exit 1; }
    w1="$w1 $1"; c1="$c1 $2"; a=$1
    set -- $("$BENCH_TIME" 1 "$W/o2" "$GRANUM" state --no-header --jobs 2 "$in")
    [ "$6" = 0 ] || { echo "bench-jobs: granum state --jobs 2 failed" >&2; exit 1; }
    w2="$w2 $1"; c2="$c2 $2"
    cmp -s "$W/o1" "$W/o2" || same=no
    sp="$sp $(awk -v a="$a" -v b="$1" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')"
    r=$((r + 1))
  done
  [ "$(wc -l < "$W/o1")" -eq "$SNAPS" ] || same=no
  printf '%s\t%d\t%s\t%s\t%s\t%s\t%s\t%s\n' $shape "$SNAPS" "$(echo $w1 | bench_stats)" "$(echo $w2 | bench_stats)" \
    "$(echo $c1 | bench_stats)" "$(echo $c2 | bench_stats)" "$(echo $sp | bench_stats)" "$same" >>"$tab"
done
cat "$tab"
