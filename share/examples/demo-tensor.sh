#!/bin/sh
# demo-tensor.sh -- demo step: decompose the stress history of the bundled
# uniaxial compression/unloading (share/examples/stress-uniaxial.tsv) with
# granum tensor.  Run by `make demo` as: sh demo-tensor.sh OUTDIR
# (GRANUM and srcdir set by make).
set -e
out=${1:?usage: demo-tensor.sh OUTDIR}
: "${GRANUM:=granum}"
# the source tree's input under make demo, else the installed one beside
# this script (PKGDATADIR/examples)
if [ -n "${srcdir-}" ]; then in="$srcdir/share/examples/stress-uniaxial.tsv"
else in="$(dirname "$0")/stress-uniaxial.tsv"; fi
mkdir -p "$out"
"$GRANUM" tensor --keep time,strain --columns sxx,syy,szz,sxy,sxz,syz \
  --mode uniaxial --axis z "$in" -o "$out/tensor-stress-uniaxial.tsv"
# a one-line summary: peak signed deviatoric stress, and the final state
awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  { if ($c["dev"] > m) { m = $c["dev"]; t = $c["time"] } last = $0 }
  END { split(last, f, "\t");
        printf "demo-tensor: peak dev = %.4g kPa at time %s; final dev = %.4g kPa, shape %s, flags %s\n",
               m, t, f[c["dev"]], f[c["shape"]], f[c["flags"]] }' \
  "$out/tensor-stress-uniaxial.tsv"
if command -v gnuplot >/dev/null 2>&1; then
  gnuplot <<GP && echo "demo-tensor: chart $out/tensor-stress-uniaxial.png"
set terminal png size 900,600
set output '$out/tensor-stress-uniaxial.png'
set datafile separator '\t'
set datafile columnheaders
set multiplot layout 2,1 title 'granum tensor: uniaxial compression and unloading (synthetic)'
set xlabel 'time tau'
set ylabel 'kPa'
plot '$out/tensor-stress-uniaxial.tsv' using 'time':'dev' with lines title 'dev = Fsgn sqrt(3 J2)', \
     '' using 'time':'devstar' with lines title 'devstar (Eq. 19)', \
     '' using 'time':'Tv' with lines title 'Tv = p'
set ylabel ''
plot '$out/tensor-stress-uniaxial.tsv' using 'time':'shape' with lines title 'shape d2/d1', \
     '' using 'time':(column('theta1')/90) with lines title 'theta1/90 deg'
unset multiplot
GP
else
  echo "demo-tensor: gnuplot not found, chart skipped"
fi
