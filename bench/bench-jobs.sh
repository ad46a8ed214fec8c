#!/bin/sh
# bench-jobs.sh -- granum state --jobs 1 against --jobs 2 on one dump of
# many snapshots (`make bench`; run as sh bench/bench-jobs.sh OUTDIR with
# $GRANUM set).  The scene: BENCH_JOBS_SNAPS (20) snapshots of a periodic
# simple cubic lattice of 22^3 spheres with their 3N neighbour contacts
# (random forces, as bench-cg.sh), granum's native text dump; every column
# (rattlers, fabric, eigenvalues: the analysis weighs more than the parsing).
# Time: WALL seconds (the point of threads; CPU time grows with them), the
# two runs alternating, BENCH_JOBS_RUNS (3) of each; min/median/max of each
# and of the speed-up wall(1)/wall(2) run by run.  The machine is shared:
# the other users' load lowers the speed-up; the rows are checked equal.
set -e
out=${1:?usage: bench-jobs.sh OUTDIR}
: "${GRANUM:=granum}"
SNAPS=${BENCH_JOBS_SNAPS:-20}
RUNS=${BENCH_JOBS_RUNS:-3}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-jobs.XXXXXX")
trap 'rm -rf "$W"' EXIT
wall() { # wall OUT CMD...: the wall seconds of CMD, its stdout in OUT
  o=$1; shift
  t0=$(date +%s.%N); "$@" >"$o" 2>"$W/stderr" || { cat "$W/stderr" >&2; return 1; }
  awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }'
}
stats() { tr ' ' '\n' | awk 'NF' | sort -g | awk '{ v[NR] = $1 } END { printf "%s\t%s\t%s", v[1], (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2), v[NR] }'; }
awk -v k=22 -v ns="$SNAPS" 'BEGIN {
  srand(7); n = k * k * k
  for (s = 0; s < ns; s++) {
    print "ITEM: TIMESTEP"; print 100 * s
    print "ITEM: BOX pp pp pp"; for (a = 0; a < 3; a++) print 0, k
    print "ITEM: PARTICLES", n, "id x y z radius"
    for (z = 0; z < k; z++) for (y = 0; y < k; y++) for (x = 0; x < k; x++) {
      id = 1 + x + k * (y + k * z)
      printf "%d %.6f %.6f %.6f 0.5\n", id, x + 0.5 + 0.1 * (rand() - 0.5),
        y + 0.5 + 0.1 * (rand() - 0.5), z + 0.5 + 0.1 * (rand() - 0.5) }
    print "ITEM: CONTACTS", 3 * n, "id1 id2 fx fy fz"
    for (z = 0; z < k; z++) for (y = 0; y < k; y++) for (x = 0; x < k; x++) {
      i = 1 + x + k * (y + k * z)
      j = 1 + (x + 1) % k + k * (y + k * z)
      printf "%d %d %.6f %.6f %.6f\n", j, i, 1 + rand(), 0.1 * (rand() - 0.5), 0.1 * (rand() - 0.5)
      j = 1 + x + k * ((y + 1) % k + k * z)
      printf "%d %d %.6f %.6f %.6f\n", j, i, 0.1 * (rand() - 0.5), 1 + rand(), 0.1 * (rand() - 0.5)
      j = 1 + x + k * (y + k * ((z + 1) % k))
      printf "%d %d %.6f %.6f %.6f\n", j, i, 0.1 * (rand() - 0.5), 0.1 * (rand() - 0.5), 1 + rand() } } }' >"$W/s.dump"
t1=""; t2=""; sp=""; same=yes
r=0
while [ $r -lt "$RUNS" ]; do
  a=$(wall "$W/o1" "$GRANUM" state --no-header --jobs 1 "$W/s.dump")
  b=$(wall "$W/o2" "$GRANUM" state --no-header --jobs 2 "$W/s.dump")
  cmp -s "$W/o1" "$W/o2" || same=no
  t1="$t1 $a"; t2="$t2 $b"
  sp="$sp $(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')"
  r=$((r + 1))
done
tab="$out/bench-jobs.tsv"
{
  echo "# bench-jobs.sh: granum state (every column) --jobs 1 vs --jobs 2, $SNAPS snapshots of 22^3 spheres, 3N contacts, one native dump"
  echo "# time: wall seconds, $RUNS alternating runs each ($(nproc) cores, shared); speedup = wall(1)/wall(2) run by run; same: the rows byte-identical"
  printf 'snapshots\tj1_min\tj1_med\tj1_max\tj2_min\tj2_med\tj2_max\tspeedup_min\tspeedup_med\tspeedup_max\tsame\n'
  printf '%d\t%s\t%s\t%s\t%s\n' "$SNAPS" "$(echo $t1 | stats)" "$(echo $t2 | stats)" "$(echo $sp | stats)" "$same"
} >"$tab"
cat "$tab"
