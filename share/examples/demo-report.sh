#!/bin/sh
# demo-report.sh -- the last demo step: hold the DEM run of demo-dem.sh
# against the theory.  Run by `make demo` as: sh demo-report.sh OUTDIR
# (GRANUM set), after demo-dem.sh has written OUTDIR/dem.dump.
#   1. granum state  -> the measured state of every snapshot (k = kn = 1e5,
#                       the kernel's default, for the non-dimensional p);
#   2. granum poly   -> g3 of the run's size distribution (w = 1.5);
#   3. granum jam    -> C*(nu), phi_r(nu) and p(nu) of kumar-2014 Eqs. 10-13
#                       with the parameters of Table A1 (ISO, w = 1.5);
#   4. granum tensor -> the decomposition of the measured stress history;
#   5. a table OUTDIR/report.tsv (measured against predicted at the relaxed
#      state) and, with gnuplot, the chart OUTDIR/report.png.
set -e
out=${1:?usage: demo-report.sh OUTDIR}
: "${GRANUM:=granum}"
w=1.5
kn=1e5
[ -f "$out/dem.dump" ] || { echo "demo-report: $out/dem.dump missing (run demo-dem.sh first)" >&2; exit 1; }

"$GRANUM" state --k "$kn" --only step,nu,C,Cstar,phi_r,pnd,g3,sxx,syy,szz,sxy,sxz,syz,sdev,Fdev \
  "$out/dem.dump" -o "$out/report-state.tsv"
"$GRANUM" poly --w "$w" -o "$out/report-poly.tsv"
"$GRANUM" jam -q state -p kumar2014:iso --w "$w" --nu 0.60:0.80:0.0025 -o "$out/report-theory.tsv"
"$GRANUM" tensor --keep step,nu --mode uniaxial "$out/report-state.tsv" \
  --columns sxx,syy,szz,sxy,sxz,syz -o "$out/report-tensor.tsv"

# the relaxed isotropic state: the snapshot with the largest nu before the
# uniaxial stage (the log's stage 2); compare with the laws at that nu
step=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["stage"] == 2 { s = $c["step"] } END { print s }' "$out/dem-log.tsv")
nu=$(awk -F'\t' -v s="$step" '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["step"] == s { print $c["nu"] }' "$out/report-state.tsv")
"$GRANUM" jam -q state -p kumar2014:iso --w "$w" --nu "$nu" -o "$out/report-at-nu.tsv"
g3=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next } { print $c["g3_exact"] }' "$out/report-poly.tsv")

awk -F'\t' -v s="$step" -v g3="$g3" -v OFS='\t' '
  FNR == 1 { f++ }
  /^#/ || NF == 0 { next }
  !(f in h) { for (i = 1; i <= NF; i++) c[f, $i] = i; h[f] = 1; next }
  f == 1 && $c[1, "step"] == s { nu = $c[1, "nu"]; cs = $c[1, "Cstar"]; pr = $c[1, "phi_r"]
                                 p = $c[1, "pnd"]; gm = $c[1, "g3"] }
  f == 2 { tcs = $c[2, "cstar"]; tpr = $c[2, "phi_r"]; tp = $c[2, "p"] }
  END {
    print "# granum demo report: the relaxed DEM state (step " s ") against the theory"
    print "# predicted: kumar-2014 Eqs. 10-13, Table A1 (ISO, w = 1.5); g3: the exact integral (granum poly)"
    print "quantity", "measured", "predicted", "rel_diff"
    printf "nu\t%.6g\t%.6g\t%.3g\n", nu, nu, 0
    printf "Cstar\t%.6g\t%.6g\t%.3g\n", cs, tcs, (cs - tcs) / tcs
    printf "phi_r\t%.6g\t%.6g\t%.3g\n", pr, tpr, (pr - tpr) / tpr
    printf "p\t%.6g\t%.6g\t%.3g\n", p, tp, (p - tp) / tp
    printf "g3\t%.6g\t%.6g\t%.3g\n", gm, g3, (gm - g3) / g3
  }' "$out/report-state.tsv" "$out/report-at-nu.tsv" > "$out/report.tsv"
echo "demo-report: measured vs predicted at the relaxed state ($out/report.tsv):"
grep -v '^#' "$out/report.tsv" | column -t 2>/dev/null || grep -v '^#' "$out/report.tsv"

if command -v gnuplot >/dev/null 2>&1; then
  gnuplot <<GP && echo "demo-report: chart $out/report.png"
set terminal png size 1100,800 noenhanced
set output '$out/report.png'
set datafile separator '\t'
set datafile columnheaders
set key left top
set multiplot layout 2,2 title 'granum demo: a 300-sphere DEM run (w = 1.5) against kumar-2014 (ISO, Table A1)'
set xlabel 'nu'
set xrange [0.62:0.76]
set ylabel 'C*'
plot '$out/report-theory.tsv' using 'nu':'cstar' with lines title 'C*(nu), Eq. 12', \
     '$out/report-state.tsv' using 'nu':'Cstar' with points pt 7 title 'DEM (granum state)'
set ylabel 'phi_r'
set key right top
plot '$out/report-theory.tsv' using 'nu':'phi_r' with lines title 'phi_r(nu), Eq. 13', \
     '$out/report-state.tsv' using 'nu':'phi_r' with points pt 7 title 'DEM'
set ylabel 'p = 2<r> tr(sigma)/(3k)'
set key left top
set logscale y
plot '$out/report-theory.tsv' using 'nu':'p' with lines title 'p(nu), Eq. 10', \
     '$out/report-state.tsv' using 'nu':'pnd' with points pt 7 title 'DEM'
unset logscale y
set xlabel 'step (uniaxial loading and unloading along z)'
set xrange [$step:*]
set ylabel ''
plot '$out/report-tensor.tsv' using 'step':(column('dev')/column('Tv')) with linespoints title 'stress dev/p = s_dev, signed (granum tensor)', \
     '$out/report-state.tsv' using 'step':(10*column('Fdev')) with linespoints title '10 F_dev (fabric, Eq. 18)'
unset multiplot
GP
else
  echo "demo-report: gnuplot not found, chart skipped"
fi
