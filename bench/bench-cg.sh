#!/bin/sh
# bench-cg.sh -- granum cg against granum state reading the same dump
# (`make bench`; run as sh bench/bench-cg.sh OUTDIR with $GRANUM set).
# The scene: a periodic simple cubic lattice of N spheres (r = 1/2, spacing
# 1, centres jittered by up to 0.05) with its 3N neighbour contacts
# (random repulsive forces), granum's native text dump (bench/lib.sh's
# bench_lattice).
# granum cg: a Gaussian of width <r> = 0.5 (cut at 3 widths) on a grid of
# G^3 cells with G = 64 (N/10^6)^(1/3), so that the kernel's support in cells
# is fixed (the issue's 64^3 at 10^6); every field, in the two outputs a
# 3D-grid user writes: VTK image data alone (-o FILE.vti, binary: the
# issue's output for 3D grids, what ParaView opens) and the text table
# (the default columns, 17 digits).
# Time: CPU seconds of the whole command (reading and writing included),
# cg and state run in turn (bench_alternate), BENCH_CG_RUNS (3) of each;
# min/median/max of each (state's over the runs beside both) and of the
# ratio cg/state taken run by run; "met"
# says whether the median ratio of the .vti run is within the issue's 3x
# (the table's ratio beside it).  Accuracy: the
# mean over the cells of the contact pressure against granum state's p
# (exact for cell means, gn_cg.h), and of nu against state's nu.
# The rest: granum cg --only with every column but the stresses (and
# flags, which asks for every field) against state in turn as well: the
# time without the contacts' line integrals (and 31 fewer columns
# printed), so that the table says how much of cg's time they take.
# N = 10^4, 10^5 and 10^6 (the issue's size: a 166 MB dump, a 170 MB
# table; minutes on a busy machine) by default; BENCH_CG_NMAX=100000 stops
# at 10^5.
set -e
out=${1:?usage: bench-cg.sh OUTDIR}
: "${GRANUM:=granum}"
NMAX=${BENCH_CG_NMAX:-1000000}
RUNS=${BENCH_CG_RUNS:-3}
mkdir -p "$out"
W=$(mktemp -d "${TMPDIR:-/tmp}/bench-cg.XXXXXX")
trap 'rm -rf "$W"' EXIT
. "$(dirname "$0")/lib.sh"
clock=$(bench_clock cpu)
tab="$out/bench-cg.tsv"
{
  echo "# bench-cg.sh: granum cg (gauss w = <r>, G^3 cells, every field) vs granum state (every column) on the same native dump"
  echo "# time: $clock of the whole command; cg and state in turn, $RUNS runs each; ratio cg/state run by run; vti: cg -o FILE.vti (the image data alone), cg: the text table; met: median vti ratio <= 3"
  echo "# p_err, nu_err: |mean over cells - state's| / state's; rest: cg --only without the stress columns (no line integrals), its median and median ratio to state"
  printf 'N\tcontacts\tG\tstate_min\tstate_med\tstate_max\tvti_min\tvti_med\tvti_max\tvti_ratio_min\tvti_ratio_med\tvti_ratio_max\tcg_min\tcg_med\tcg_max\tratio_min\tratio_med\tratio_max\tmet\tp_err\tnu_err\trest_med\trest_ratio_med\n'
} >"$tab"
# the mean over the cells of cg's column $2 against state's column $1
cell_err() {
  ref=$(awk -F'\t' -v col="$1" '/^#/ { next } !h { for (i = 1; i <= NF; i++) if ($i == col) c = i; h = 1; next } { print $c }' "$W/b.out")
  awk -F'\t' -v p="$ref" -v col="$2" '/^#/ || NF == 0 { next } !h { for (i = 1; i <= NF; i++) if ($i == col) c = i; h = 1; next }
    { s += $c; k++ } END { d = s / k - p; if (d < 0) d = -d; printf "%.2g", d / p }' "$W/a.out"
}
for k in 22 46 100; do
  n=$((k * k * k))
  [ "$n" -le "$NMAX" ] || continue
  bench_lattice $k 1 "ITEM: FORMAT granum 1" >"$W/l.dump"
  g=$(awk -v n=$n 'BEGIN { g = int(64 * (n / 1e6) ^ (1 / 3) + 0.5); print g < 1 ? 1 : g }')
  bench_alternate cpu "$RUNS" "$GRANUM" cg --width 0.5 --grid $g,$g,$g -o "$W/l.vti" "$W/l.dump" \
    -- "$GRANUM" state "$W/l.dump"
  v3=$(echo $ta | bench_stats); vr3=$(echo $tr | bench_stats); sv=$tb
  met=$(echo "$vr3" | awk -F'\t' '{ print ($2 <= 3 ? "yes" : "no") }')
  rm -f "$W/l.vti"
  bench_alternate cpu "$RUNS" "$GRANUM" cg --width 0.5 --grid $g,$g,$g "$W/l.dump" \
    -- "$GRANUM" state "$W/l.dump"
  err=$(cell_err p pc)
  nerr=$(cell_err nu nu)
  s3=$(echo $sv $tb | bench_stats); c3=$(echo $ta | bench_stats); r3=$(echo $tr | bench_stats)
  bench_alternate cpu "$RUNS" "$GRANUM" cg --width 0.5 --grid $g,$g,$g \
    --only x,y,z,n,rho,nu,vx,vy,vz,jx,jy,jz,C,coord,Fvxx,Fvyy,Fvzz,Fvxy,Fvxz,Fvyz,Fv,Fvdev,bx,by,bz \
    "$W/l.dump" -- "$GRANUM" state "$W/l.dump"
  rest=$(echo $ta | bench_stats | cut -f2); rr=$(echo $tr | bench_stats | cut -f2)
  printf '%d\t%d\t%d\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' $n $((3 * n)) $g "$s3" "$v3" "$vr3" "$c3" "$r3" "$met" "$err" "$nerr" "$rest" "$rr" >>"$tab"
done
cat "$tab"
