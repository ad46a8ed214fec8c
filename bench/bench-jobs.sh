#!/bin/sh
# bench-jobs.sh -- granum state --jobs 1 against --jobs 2 on one dump of
# many snapshots (`make bench`; run as sh bench/bench-jobs.sh OUTDIR with
# $GRANUM set).  The scene: BENCH_JOBS_SNAPS (20) snapshots of a periodic
# simple cubic lattice of 22^3 spheres with their 3N neighbour contacts
# (random forces, bench/lib.sh's bench_lattice, as bench-cg.sh), granum's
# native text dump; every column (rattlers, fabric, eigenvalues: the
# analysis weighs more than the parsing).
# Time: WALL seconds (the point of threads; CPU time grows with them), the
# two runs alternating (bench_alternate), BENCH_JOBS_RUNS (3) of each;
# min/median/max of each and of the speed-up wall(1)/wall(2) run by run.
# The machine is shared: the other users' load lowers the speed-up; the
# rows are checked equal after every pair.
set -e
out=${1:?usage: bench-jobs.sh OUTDIR}
: "${GRANUM:=granum}"
SNAPS=${BENCH_JOBS_SNAPS:-20}
RUNS=${BENCH_JOBS_RUNS:-3}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-jobs.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
bench_lattice 22 "$SNAPS" >"$W/s.dump"
same=yes
bench_after() { cmp -s "$W/a.out" "$W/b.out" || same=no; }
bench_alternate wall "$RUNS" "$GRANUM" state --no-header --jobs 1 "$W/s.dump" \
  -- "$GRANUM" state --no-header --jobs 2 "$W/s.dump"
tab="$out/bench-jobs.tsv"
{
  echo "# bench-jobs.sh: granum state (every column) --jobs 1 vs --jobs 2, $SNAPS snapshots of 22^3 spheres, 3N contacts, one native dump"
  echo "# time: wall seconds, $RUNS alternating runs each ($(nproc) cores, shared); speedup = wall(1)/wall(2) run by run; same: the rows byte-identical"
  printf 'snapshots\tj1_min\tj1_med\tj1_max\tj2_min\tj2_med\tj2_max\tspeedup_min\tspeedup_med\tspeedup_max\tsame\n'
  printf '%d\t%s\t%s\t%s\t%s\n' "$SNAPS" "$(echo $ta | bench_stats)" "$(echo $tb | bench_stats)" "$(echo $tr | bench_stats)" "$same"
} >"$tab"
cat "$tab"
