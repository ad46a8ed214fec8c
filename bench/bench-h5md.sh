#!/bin/sh
# bench-h5md.sh -- reading H5MD against text, end to end (`make bench`; run
# as sh bench/bench-h5md.sh OUTDIR with $GRANUM, $BENCH_TIME (bench/
# bench-time) and $BENCH_THROUGHPUT (bench/bench-throughput, its scene
# generator) set).  One snapshot of bench-throughput's scene with
# BENCH_H5MD_CONTACTS (500000) contacts written by LAMMPS's rules (%.17g
# fields: a dump custom of atoms + a dump local of contacts), converted by
# granum convert to granum's native text and to H5MD (deflate 4 + shuffle);
# `granum state` with every column on each of the three, BENCH_H5MD_RUNS
# (5) alternating rounds; CPU seconds (user + sys) and wall seconds of the
# whole process, min/median/max, the input's MB per CPU second, and the
# ratio of each to the H5MD run round by round.  The rows of the three are
# checked byte-identical (the copies keep every double).
set -e
out=${1:?usage: bench-h5md.sh OUTDIR}
: "${GRANUM:=granum}"
: "${BENCH_TIME:?the path of bench/bench-time}"
: "${BENCH_THROUGHPUT:?the path of bench/bench-throughput}"
M=${BENCH_H5MD_CONTACTS:-500000}
RUNS=${BENCH_H5MD_RUNS:-5}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-h5md.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
map="--map id1=id1,id2=id2,fx=fx,fy=fy,fz=fz"
"$BENCH_THROUGHPUT" --generate 17g "$M" 1 "$W/atoms.dump" "$W/pairs.dump"
"$GRANUM" convert $map --contacts "$W/pairs.dump" "$W/atoms.dump" -o "$W/s.txt"
"$GRANUM" convert "$W/s.txt" -o "$W/s.h5md"
mb() { awk -v b="$(cat "$@" | wc -c)" 'BEGIN { printf "%.2f", b / 1e6 }'; }
mb_l=$(mb "$W/atoms.dump" "$W/pairs.dump"); mb_n=$(mb "$W/s.txt"); mb_h=$(mb "$W/s.h5md")
# one round: each command once, in turn; "wall cpu" of each appended
cl=""; wl=""; cn=""; wn=""; ch=""; wh=""; rl=""; rn=""; same=yes
r=0
while [ $r -lt "$RUNS" ]; do
  set -- $("$BENCH_TIME" 1 "$W/o.l" "$GRANUM" state --no-header $map --contacts "$W/pairs.dump" "$W/atoms.dump")
  [ "$6" = 0 ] || { echo "bench-h5md: granum state on the LAMMPS text failed" >&2; exit 1; }
  wl="$wl $1"; cl="$cl $2"; a=$2
  set -- $("$BENCH_TIME" 1 "$W/o.n" "$GRANUM" state --no-header "$W/s.txt")
  [ "$6" = 0 ] || { echo "bench-h5md: granum state on the native text failed" >&2; exit 1; }
  wn="$wn $1"; cn="$cn $2"; b=$2
  set -- $("$BENCH_TIME" 1 "$W/o.h" "$GRANUM" state --no-header "$W/s.h5md")
  [ "$6" = 0 ] || { echo "bench-h5md: granum state on the H5MD copy failed" >&2; exit 1; }
  wh="$wh $1"; ch="$ch $2"
  rl="$rl $(awk -v a="$a" -v h="$2" 'BEGIN { printf "%.3f", (h > 0 ? a / h : 0) }')"
  rn="$rn $(awk -v a="$b" -v h="$2" 'BEGIN { printf "%.3f", (h > 0 ? a / h : 0) }')"
  cmp -s "$W/o.l" "$W/o.h" && cmp -s "$W/o.n" "$W/o.h" || same=no
  r=$((r + 1))
done
rate() { # MB CPU-MEDIAN
  awk -v m="$1" -v c="$2" 'BEGIN { printf "%.1f", (c > 0 ? m / c : 0) }'; }
med() { echo $1 | bench_stats | cut -f2; }
tab="$out/bench-h5md.tsv"
{
  echo "# bench-h5md.sh: granum state (every column) on one snapshot of $M contacts: LAMMPS text (atoms + dump local, %.17g), granum's native text, H5MD (deflate 4, shuffle), all three converted from one another"
  echo "# time: whole process, $RUNS alternating rounds ($(nproc) cores, shared): cpu = user + sys, wall; MB_per_cpu_s = the input's MB / median cpu; vs_h5md = cpu of this input / cpu of H5MD, round by round; same: the rows byte-identical"
  printf 'input\tMB\tcpu_min\tcpu_med\tcpu_max\twall_min\twall_med\twall_max\tMB_per_cpu_s\tvs_h5md_min\tvs_h5md_med\tvs_h5md_max\tsame\n'
  printf 'lammps\t%s\t%s\t%s\t%s\t%s\t%s\n' "$mb_l" "$(echo $cl | bench_stats)" "$(echo $wl | bench_stats)" "$(rate "$mb_l" "$(med "$cl")")" "$(echo $rl | bench_stats)" "$same"
  printf 'native\t%s\t%s\t%s\t%s\t%s\t%s\n' "$mb_n" "$(echo $cn | bench_stats)" "$(echo $wn | bench_stats)" "$(rate "$mb_n" "$(med "$cn")")" "$(echo $rn | bench_stats)" "$same"
  printf 'h5md\t%s\t%s\t%s\t%s\t1\t1\t1\t%s\n' "$mb_h" "$(echo $ch | bench_stats)" "$(echo $wh | bench_stats)" "$(rate "$mb_h" "$(med "$ch")")" "$same"
} >"$tab"
cat "$tab"
