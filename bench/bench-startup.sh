#!/bin/sh
# bench-startup.sh -- the start-up of a granum process (`make bench`; run as
# sh bench/bench-startup.sh OUTDIR with $GRANUM (a binary, not libtool's
# wrapper script) and $BENCH_TIME (bench/bench-time) set).  Issue 15's
# target: under 10 ms for `granum --version` and for `granum state` on one
# small snapshot (tests/data/state-example.dump's first: 27 spheres), since
# batch runs over thousands of small dumps pay it each time.  Beside them a
# process that does nothing (`true`, the floor of fork + exec + wait on
# this machine).  BENCH_STARTUP_RUNS (31) alternating rounds; wall and CPU
# (user + sys) milliseconds of the whole process, min/median/max.  A shared
# machine's load lengthens wall times (waiting for a core): read CPU, and
# wall's minimum.
set -e
out=${1:?usage: bench-startup.sh OUTDIR}
: "${GRANUM:=granum}"
: "${BENCH_TIME:?the path of bench/bench-time}"
: "${top_srcdir:=$(dirname "$0")/..}"
RUNS=${BENCH_STARTUP_RUNS:-31}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-startup.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
awk '/^ITEM: TIMESTEP/ { s++ } s <= 1' "$top_srcdir/tests/data/state-example.dump" > "$W/one.dump"
"$GRANUM" state --no-header "$W/one.dump" > "$W/check" 2>/dev/null
[ "$(wc -l < "$W/check")" -eq 1 ] || { echo "bench-startup: granum state on one snapshot failed" >&2; exit 1; }
TRUE=$(command -v true)
w0=""; c0=""; w1=""; c1=""; w2=""; c2=""
r=0
while [ $r -lt "$RUNS" ]; do
  set -- $("$BENCH_TIME" 1 - "$TRUE"); w0="$w0 $1"; c0="$c0 $2"
  set -- $("$BENCH_TIME" 1 - "$GRANUM" --version); w1="$w1 $1"; c1="$c1 $2"
  set -- $("$BENCH_TIME" 1 - "$GRANUM" state "$W/one.dump"); w2="$w2 $1"; c2="$c2 $2"
  r=$((r + 1))
done
ms() { for v in $1; do awk -v v="$v" 'BEGIN { printf "%.3f ", 1e3 * v }'; done; }
tab="$out/bench-startup.tsv"
{
  echo "# bench-startup.sh: the start-up of a granum process (issue 15 target: < 10 ms), $RUNS alternating rounds ($(nproc) cores, shared, load $(cut -d' ' -f1 /proc/loadavg))"
  echo "# ms of the whole process (fork to wait4): wall, and cpu = user + sys; min/median/max; 'true' is the floor of starting any process here"
  printf 'command\twall_ms_min\twall_ms_med\twall_ms_max\tcpu_ms_min\tcpu_ms_med\tcpu_ms_max\n'
  printf 'true\t%s\t%s\n' "$(echo $(ms "$w0") | bench_stats)" "$(echo $(ms "$c0") | bench_stats)"
  printf 'granum --version\t%s\t%s\n' "$(echo $(ms "$w1") | bench_stats)" "$(echo $(ms "$c1") | bench_stats)"
  printf 'granum state, one snapshot of 27 spheres\t%s\t%s\n' "$(echo $(ms "$w2") | bench_stats)" "$(echo $(ms "$c2") | bench_stats)"
} >"$tab"
cat "$tab"
