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
# Then the writer on many small snapshots (bench-h5md-write.tsv): granum
# convert native -> H5MD of BENCH_H5MD_SERIES (2000) snapshots of a 5^3
# lattice (125 particles, 375 contacts: bench_lattice) and of
# BENCH_H5MD_GROW (400) snapshots of a growing one (a pour with insertion:
# snapshot t has the first 8 + 992 t / 399 particles of a 10^3 lattice and
# their +x, +y, +z neighbour contacts), BENCH_H5MD_RUNS rounds: CPU seconds
# min/median/max, the file's MB and bytes per particle row.
# BENCH_H5MD_VS, the path of another granum (an older build), alternates
# with $GRANUM round by round: its CPU and file, and the CPU ratio
# GRANUM / VS of each round.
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

# --- the writer on many small snapshots
SERIES=${BENCH_H5MD_SERIES:-2000}
GROW=${BENCH_H5MD_GROW:-400}
bench_lattice 5 "$SERIES" "ITEM: FORMAT granum 1" >"$W/series.dump"
awk -v T="$GROW" 'BEGIN {
  srand(7); print "ITEM: FORMAT granum 1"
  for (t = 0; t < T; t++) {
    n = int(8 + 992 * t / (T > 1 ? T - 1 : 1))
    print "ITEM: TIMESTEP"; print 100 * t
    print "ITEM: BOX pp pp pp"; for (a = 0; a < 3; a++) print 0, 10
    print "ITEM: PARTICLES", n, "id x y z radius"
    for (k = 0; k < n; k++)
      printf "%d %.6f %.6f %.6f 0.5\n", k + 1, k % 10 + 0.5 + 0.1 * (rand() - 0.5),
        int(k / 10) % 10 + 0.5 + 0.1 * (rand() - 0.5), int(k / 100) + 0.5 + 0.1 * (rand() - 0.5)
    m = 0
    for (k = 0; k < n; k++) {
      if (k % 10 < 9 && k + 1 < n) c[m++] = (k + 1) " " (k + 2)
      if (int(k / 10) % 10 < 9 && k + 10 < n) c[m++] = (k + 1) " " (k + 11)
      if (k + 100 < n) c[m++] = (k + 1) " " (k + 101)
    }
    print "ITEM: CONTACTS", m, "id1 id2 fx fy fz"
    for (q = 0; q < m; q++) printf "%s %.6f %.6f %.6f\n", c[q], 1 + rand(), 0.1 * (rand() - 0.5), 0.1 * (rand() - 0.5)
  } }' >"$W/grow.dump"
rows() { awk '/^ITEM: PARTICLES/ { n += $3 } END { print n }' "$1"; }
size() { wc -c <"$1" | tr -d ' '; }
wtab="$out/bench-h5md-write.tsv"
{
  echo "# bench-h5md.sh: granum convert native -> H5MD, $SERIES snapshots of 125 particles (series) and $GROW snapshots growing from 8 to 1000 (grow); $RUNS alternating rounds${BENCH_H5MD_VS:+ against $BENCH_H5MD_VS}"
  echo "# cpu = user + sys of the whole process (s); MB the H5MD file; B_per_row its bytes / the particle rows of all snapshots (the contacts included); vs_cpu, vs_MB: the other granum's; cpu_ratio: GRANUM / VS, round by round"
  printf 'dump\tsnapshots\trows\tcpu_min\tcpu_med\tcpu_max\tMB\tB_per_row\tvs_cpu_min\tvs_cpu_med\tvs_cpu_max\tvs_MB\tcpu_ratio_min\tcpu_ratio_med\tcpu_ratio_max\n'
} >"$wtab"
for kind in series grow; do
  f="$W/$kind.dump"
  nrow=$(rows "$f")
  nsnap=$(grep -c '^ITEM: TIMESTEP' "$f")
  ca="" cb="" cr=""
  r=0
  while [ $r -lt "$RUNS" ]; do
    rm -f "$W/a.h5md" "$W/b.h5md"
    set -- $("$BENCH_TIME" 1 "$W/o.w" "$GRANUM" convert -o "$W/a.h5md" "$f")
    [ "$6" = 0 ] || { echo "bench-h5md: granum convert of the $kind dump failed" >&2; exit 1; }
    ca="$ca $2"; a=$2
    if [ -n "${BENCH_H5MD_VS:-}" ]; then
      set -- $("$BENCH_TIME" 1 "$W/o.w" "$BENCH_H5MD_VS" convert -o "$W/b.h5md" "$f")
      [ "$6" = 0 ] || { echo "bench-h5md: $BENCH_H5MD_VS convert of the $kind dump failed" >&2; exit 1; }
      cb="$cb $2"
      cr="$cr $(awk -v a="$a" -v b="$2" 'BEGIN { printf "%.3f", (b > 0 ? a / b : 0) }')"
    fi
    r=$((r + 1))
  done
  mb_a=$(mb "$W/a.h5md")
  bpr=$(awk -v b="$(size "$W/a.h5md")" -v n="$nrow" 'BEGIN { printf "%.1f", b / n }')
  if [ -n "${BENCH_H5MD_VS:-}" ]; then
    vs="$(echo $cb | bench_stats)	$(mb "$W/b.h5md")	$(echo $cr | bench_stats)"
  else
    vs="-	-	-	-	-	-	-"
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$kind" "$nsnap" "$nrow" "$(echo $ca | bench_stats)" "$mb_a" "$bpr" "$vs" >>"$wtab"
done
cat "$wtab"
