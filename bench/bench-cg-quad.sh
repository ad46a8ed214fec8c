#!/bin/sh
# bench-cg-quad.sh -- the accuracy of granum cg's contact stress against
# its time, by the line integral's node count (`make bench`; run as
# sh bench/bench-cg-quad.sh OUTDIR with $GRANUM set).
# The scene and the command of bench-cg.sh (its lattice of K^3 spheres with
# its 3N contacts, a Gaussian of width 0.5 cut at 3 widths, G^3 cells with
# G = 64 (N/10^6)^(1/3), every column), with --quad N (N Gauss-Legendre
# nodes on every piece of a branch vector between its kinks) for N = 2 to
# 8, and the default rule (the nodes of a piece by its length, documented
# within 1e-12 of a contact's total; "auto").
# err: the largest difference over the cells and the 6 components of the
# contact stress (scxx ... scyz) from --quad 24, in units of the largest
# |component| of the reference; both use the same cdf table, whose own
# interpolation error (1e-13) is common to both and cancels, so err is the
# quadrature's.  p_err: |mean over the cells of pc - granum state's p| /
# p: the cell means' sum is the global stress at round-off for every node
# count (each node's cell weights sum to 1 and a piece's node weights to
# its length), so a looser rule costs no global consistency; what it
# costs is the field's local error err, by which the field's divergence
# departs from the contact forces' density (the exact line integral
# satisfies the momentum balance exactly).
# Time: CPU seconds of the whole command, cg and state in turn
# (bench_alternate), BENCH_CG_RUNS (3) of each: min/median/max of cg and
# of the ratio cg/state run by run.
# K = 100 (10^6 particles, the issue's size) by default; BENCH_CG_QUAD_K
# sets it (K = 46: 10^5).
set -e
out=${1:?usage: bench-cg-quad.sh OUTDIR}
: "${GRANUM:=granum}"
K=${BENCH_CG_QUAD_K:-100}
RUNS=${BENCH_CG_RUNS:-3}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-cg-quad.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
clock=$(bench_clock cpu)
tab="$out/bench-cg-quad.tsv"
n=$((K * K * K))
g=$(awk -v n=$n 'BEGIN { g = int(64 * (n / 1e6) ^ (1 / 3) + 0.5); print g < 1 ? 1 : g }')
{
  echo "# bench-cg-quad.sh: granum cg's contact stress by the nodes of a piece (--quad N; auto: the default rule), $n particles, $((3 * n)) contacts, ${g}^3 cells, gauss w = 0.5"
  echo "# err: max over cells and scxx..scyz of |value - --quad 24's| / max |--quad 24's|; p_err: |mean of pc over the cells - state's p| / p"
  echo "# time: $clock of the whole command (every column); cg and state in turn, $RUNS runs each; ratio cg/state run by run"
  printf 'quad\terr\tp_err\tcg_min\tcg_med\tcg_max\tstate_med\tratio_min\tratio_med\tratio_max\n'
} >"$tab"
bench_lattice "$K" 1 "ITEM: FORMAT granum 1" >"$W/l.dump"
cols=scxx,scyy,sczz,scxy,scxz,scyz,pc
"$GRANUM" state "$W/l.dump" >"$W/state.out"
p=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i == "p") c = i; h = 1; next } { print $c }' "$W/state.out")
"$GRANUM" cg --width 0.5 --grid $g,$g,$g --quad 24 --only $cols "$W/l.dump" >"$W/ref.out"
for q in 2 3 4 5 6 7 8 auto; do
  opt=""
  [ "$q" = auto ] || opt="--quad $q"
  # shellcheck disable=SC2086 # opt: no option or two words
  "$GRANUM" cg --width 0.5 --grid $g,$g,$g $opt --only $cols "$W/l.dump" >"$W/q.out"
  err=$(awk -F'\t' -v p="$p" '/^#/ || NF == 0 { next }
    FNR == NR { if (!h1) { h1 = 1; next } n1++; for (c = 1; c <= 6; c++) { r[n1, c] = $c; a = $c < 0 ? -$c : $c; if (a > m) m = a } next }
    !h2 { h2 = 1; next }
    { n2++; for (c = 1; c <= 6; c++) { d = $c - r[n2, c]; if (d < 0) d = -d; if (!(d <= e)) e = d } s += $7; k++ }
    END { if (n1 != n2 || k == 0) { print "bench-cg-quad.sh: the tables differ in rows" > "/dev/stderr"; exit 1 } pe = s / k - p; if (pe < 0) pe = -pe; printf "%.2g\t%.2g", e / m, pe / p }' "$W/ref.out" "$W/q.out")
  # shellcheck disable=SC2086
  bench_alternate cpu "$RUNS" "$GRANUM" cg --width 0.5 --grid $g,$g,$g $opt "$W/l.dump" \
    -- "$GRANUM" state "$W/l.dump"
  c3=$(echo $ta | bench_stats); s3=$(echo $tb | bench_stats | cut -f2); r3=$(echo $tr | bench_stats)
  printf '%s\t%s\t%s\t%s\t%s\n' "$q" "$err" "$c3" "$s3" "$r3" >>"$tab"
done
cat "$tab"
