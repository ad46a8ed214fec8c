#!/bin/sh
# bench-polar.sh -- throughput of `granum polar fit` against `granum state
# --only C` on the same dump: parsing should dominate, the fits must not
# (issue 10: at most 1.3x).  The dump: one native snapshot of NP particles
# and NC contacts (random positions, forces and contact points; written
# by awk here), 10^6 contacts by default (GRANUM_BENCH_CONTACTS), sized
# for a small machine.  Each command runs 3 times; min/median/max CPU
# seconds and the ratio of the medians, into OUTDIR/bench-polar-throughput.tsv.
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
# machine the wall time measures the other jobs; wall time without it
if [ -x /usr/bin/time ]; then clock="CPU (user + system)"; else clock="wall"; fi
timeit() { # prints min med max of 3 runs of "$@"
  for k in 1 2 3; do
    if [ -x /usr/bin/time ]; then
      /usr/bin/time -f '%U %S' -o "$out/.t" "$@" > /dev/null || return 1
      awk '{ print $1 + $2 }' "$out/.t"
    else
      t0=$(date +%s.%N); "$@" > /dev/null || return 1; t1=$(date +%s.%N)
      echo "$t1 - $t0" | bc -l
    fi
  done | sort -g | awk '{ t[NR] = $1 } END { printf "%.3f\t%.3f\t%.3f\n", t[1], t[2], t[3] }'
}
s=$(timeit "$GRANUM" state --only C "$dump") || exit 1
f=$(timeit "$GRANUM" polar fit "$dump") || exit 1
r=$(timeit "$GRANUM" polar rose "$dump") || exit 1
tab="$out/bench-polar-throughput.tsv"
{
  echo "# granum polar fit / rose against granum state --only C on one snapshot of $nc contacts, $np particles; $clock seconds of 3 runs"
  printf 'command\tt_min\tt_med\tt_max\tratio_state\n'
  med=$(echo "$s" | cut -f2)
  printf 'state --only C\t%s\t1\n' "$s"
  printf 'polar fit\t%s\t%.3f\n' "$f" "$(echo "$(echo "$f" | cut -f2) / $med" | bc -l)"
  printf 'polar rose\t%s\t%.3f\n' "$r" "$(echo "$(echo "$r" | cut -f2) / $med" | bc -l)"
} > "$tab"
cat "$tab"
rm -f "$dump" "$out/.t"
