#!/bin/sh
# bench-polar.sh -- throughput of `granum polar fit` against `granum state
# --only C` on the same dump: parsing should dominate, the fits must not
# (issue 10: at most 1.3x).  The dump: one native snapshot of NP particles
# and NC contacts (random positions, forces and contact points; written
# by awk here; the pairs in random order, the worst case for the memory
# traffic of reading two particles' positions per contact), 10^6 contacts
# by default (GRANUM_BENCH_CONTACTS; the issue
# names 10^7, too large for a shared 2-core machine), into
# OUTDIR/bench-polar-throughput.tsv.
out=${1:-.}
: "${GRANUM:?set GRANUM}"
nc=${GRANUM_BENCH_CONTACTS:-1000000}
np=$((nc / 3))
dump="$out/polar-bench.dump"
awk -v np="$np" -v nc="$nc" 'BEGIN {
  srand(10); L = 100
  print "ITEM: TIMESTEP"; print 1
  print "ITEM: BOX pp pp pp"; for (k = 0; k < 3; k++) print 0, L
  print "ITEM: PARTICLES", np, "id x y z radius"
  for (p = 1; p <= np; p++) printf "%d %.17g %.17g %.17g %.17g\n", p, L * rand(), L * rand(), L * rand(), 0.5 + rand() * 0.25
  # each pair once (the readers refuse a repeated pair): contact c joins
  # perm[c mod np] and perm[c mod np + 1 + c div np], perm a random
  # permutation (random memory access, as random pairs were)
  for (p = 0; p < np; p++) perm[p] = p + 1
  for (p = np - 1; p > 0; p--) { q = int(rand() * (p + 1)); t = perm[p]; perm[p] = perm[q]; perm[q] = t }
  print "ITEM: CONTACTS", nc, "id1 id2 fx fy fz cx cy cz"
  for (c = 0; c < nc; c++) {
    a = c % np; i = perm[a]; j = perm[(a + 1 + int(c / np)) % np]
    printf "%d %d %.17g %.17g %.17g %.17g %.17g %.17g\n", i, j, rand() - 0.5, rand() - 0.5, rand() + 0.1, L * rand(), L * rand(), L * rand()
  }
}' > "$dump" || exit 1
# CPU seconds (user + system, /usr/bin/time) of each run: on a shared
# machine the wall time measures the other jobs; wall time without it.
# The commands run in turn (state, fit, rose, state, fit, rose, ...) after
# one warm-up each, RUNS times (GRANUM_BENCH_RUNS, 5), so that a drift of
# the machine's speed hits all three alike; the ratios are taken run by
# run (fit_k / state_k) and reported as min/median/max.
runs=${GRANUM_BENCH_RUNS:-5}
if [ -x /usr/bin/time ]; then clock="CPU (user + system)"; else clock="wall"; fi
t1() { # CPU (or wall) seconds of one run of "$@"
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -f '%U %S' -o "$out/.t" "$@" > /dev/null || return 1
    awk '{ printf "%.3f\n", $1 + $2 }' "$out/.t"
  else
    a=$(date +%s.%N); "$@" > /dev/null || return 1; b=$(date +%s.%N)
    echo "$b - $a" | bc -l
  fi
}
"$GRANUM" state --only C "$dump" > /dev/null || exit 1
"$GRANUM" polar fit "$dump" > /dev/null || exit 1
"$GRANUM" polar rose "$dump" > /dev/null || exit 1
: > "$out/.runs"
k=0
while [ $k -lt "$runs" ]; do
  s=$(t1 "$GRANUM" state --only C "$dump") || exit 1
  f=$(t1 "$GRANUM" polar fit "$dump") || exit 1
  r=$(t1 "$GRANUM" polar rose "$dump") || exit 1
  echo "$s $f $r" >> "$out/.runs"
  k=$((k + 1))
done
stat() { # min med max of column $1 of the runs (ratio to column 1 if $2)
  awk -v c="$1" -v r="${2:-0}" '{ print r ? $c / $1 : $c }' "$out/.runs" | sort -g |
    awk '{ t[NR] = $1 } END { m = NR % 2 ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
      printf "%.3f\t%.3f\t%.3f", t[1], m, t[NR] }'
}
tab="$out/bench-polar-throughput.tsv"
{
  echo "# granum polar fit / rose against granum state --only C on one snapshot of $nc contacts, $np particles (each pair once, random order); $clock seconds of $runs alternating runs after a warm-up; ratio: run by run to state"
  printf 'command\tt_min\tt_med\tt_max\tratio_min\tratio_med\tratio_max\n'
  printf 'state --only C\t%s\t1\t1\t1\n' "$(stat 1)"
  printf 'polar fit\t%s\t%s\n' "$(stat 2)" "$(stat 2 1)"
  printf 'polar rose\t%s\t%s\n' "$(stat 3)" "$(stat 3 1)"
} > "$tab"
cat "$tab"
# the same ratio inside one process (best of several repetitions: robust
# to the other jobs of a loaded machine), when make bench built it
b=${BENCH_POLAR:-bench/bench-polar}
if [ -x "$b" ]; then
  "$b" "$out" "$dump" > /dev/null && cat "$out/bench-polar-inprocess.tsv"
fi
rm -f "$dump" "$out/.t" "$out/.runs"
