# lib.sh -- helpers of the shell benchmarks (bench-cg.sh, bench-jobs.sh,
# bench-h5md.sh, bench-startup.sh):
# timing one process, alternating two commands, min/median/max, the
# lattice scene.  Source it with W set to a scratch directory:
#   . "$(dirname "$0")/lib.sh"

# bench_time CLOCK OUT CMD...: the seconds of one run of CMD, its stdout in
# OUT (its stderr shown when it fails).  CLOCK cpu: user + system of the
# process, from wait4 by bench/bench-time when $BENCH_TIME names it (make
# bench sets it: microseconds), else GNU time (Debian package `time`, 10 ms
# steps; wall seconds when /usr/bin/time is missing, as bench_clock says);
# wall: elapsed seconds.
bench_time() {
  bt_clock=$1 bt_out=$2
  shift 2
  if [ "$bt_clock" = cpu ] && [ -n "${BENCH_TIME:-}" ]; then
    # one line: WALL CPU USER SYS RSS STATUS
    "$BENCH_TIME" 1 "$bt_out" "$@" >"$W/time" 2>"$W/stderr" &&
      awk 'NF == 6 && $6 == 0 { printf "%.6f", $2; ok = 1 } END { exit !ok }' "$W/time" ||
      { cat "$W/stderr" >&2; return 1; }
  elif [ "$bt_clock" = cpu ] && [ -x /usr/bin/time ]; then
    /usr/bin/time -f '%U %S' -o "$W/time" "$@" >"$bt_out" 2>"$W/stderr" || { cat "$W/stderr" >&2; return 1; }
    awk '{ printf "%.3f", $1 + $2 }' "$W/time"
  else
    bt_t0=$(date +%s.%N)
    "$@" >"$bt_out" 2>"$W/stderr" || { cat "$W/stderr" >&2; return 1; }
    awk -v a="$bt_t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }'
  fi
}
# bench_clock CLOCK: what bench_time CLOCK measures, for a table's header
bench_clock() {
  if [ "$1" != cpu ]; then echo "wall seconds"
  elif [ -n "${BENCH_TIME:-}" ]; then echo "CPU seconds (bench/bench-time: wait4 user + system)"
  elif [ -x /usr/bin/time ]; then echo "CPU seconds (GNU time)"
  else echo "wall seconds (no /usr/bin/time)"; fi
}
# bench_stats: min, median and max (tab-separated) of the numbers on stdin
# (blank- or newline-separated)
bench_stats() {
  tr ' ' '\n' | awk 'NF' | sort -g | awk '{ v[NR] = $1 } END { printf "%s\t%s\t%s", v[1], (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2), v[NR] }'
}
# bench_alternate CLOCK RUNS A... -- B...: the commands A and B in turn
# (A B A B ...), RUNS times each, timed by bench_time CLOCK, so that a drift
# of the shared machine's speed hits both alike.  Sets ta and tb (the times
# of A's and B's runs) and tr (the ratios A/B run by run), blank-separated
# lists for bench_stats; the outputs of the latest pair are in $W/a.out and
# $W/b.out, and a function bench_after, when the script defines one, is
# called after each pair (to check the outputs).
bench_alternate() {
  ba_clock=$1 ba_runs=$2
  shift 2
  ba_n=0
  for ba_x in "$@"; do
    [ "$ba_x" = -- ] && break
    ba_n=$((ba_n + 1))
  done
  [ "$ba_n" -lt $# ] || { echo "bench_alternate: no -- between the commands" >&2; return 1; }
  # the two commands as lists of positional parameters, for eval
  ba_a="" ba_b="" ba_i=1
  while [ "$ba_i" -le $# ]; do
    if [ "$ba_i" -le "$ba_n" ]; then ba_a="$ba_a \"\${$ba_i}\""
    elif [ "$ba_i" -gt $((ba_n + 1)) ]; then ba_b="$ba_b \"\${$ba_i}\""; fi
    ba_i=$((ba_i + 1))
  done
  ta="" tb="" tr="" ba_r=0
  while [ "$ba_r" -lt "$ba_runs" ]; do
    ba_x=$(eval "bench_time \"\$ba_clock\" \"\$W/a.out\" $ba_a") || return 1
    ba_y=$(eval "bench_time \"\$ba_clock\" \"\$W/b.out\" $ba_b") || return 1
    ta="$ta $ba_x" tb="$tb $ba_y"
    tr="$tr $(awk -v a="$ba_x" -v b="$ba_y" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }')"
    if command -v bench_after >/dev/null 2>&1; then bench_after || return 1; fi
    ba_r=$((ba_r + 1))
  done
}
# bench_lattice K SNAPS [HEADER]: a granum native dump (on stdout) of SNAPS
# snapshots (steps 0, 100, ...) of a periodic simple cubic lattice of K^3
# spheres (r = 1/2, spacing 1, centres jittered by up to 0.05) with its 3N
# neighbour contacts (random repulsive forces: 1 to 2 along the bond, up to
# 0.05 across), the same random numbers for the same K and SNAPS (srand 7);
# HEADER, when given, is written as the first line (ITEM: FORMAT granum 1)
bench_lattice() {
  awk -v k="$1" -v ns="$2" -v head="$3" 'BEGIN {
    srand(7); n = k * k * k
    if (head != "") print head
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
        printf "%d %d %.6f %.6f %.6f\n", j, i, 0.1 * (rand() - 0.5), 0.1 * (rand() - 0.5), 1 + rand() } } }'
}
