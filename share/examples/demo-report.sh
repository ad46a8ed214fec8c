#!/bin/sh
# demo-report.sh -- the last demo step: the report of the DEM run of
# demo-dem.sh (granum report: the state of every snapshot against the
# theory at the run's w, the fabric's polar distribution, force PDFs; the
# tables, the charts and OUTDIR/report/index.html).  Run by `make demo` as:
#   sh demo-report.sh OUTDIR        (GRANUM set), after demo-dem.sh.
# k = kn = 1e5 (the kernel's default) for the non-dimensional pressure;
# (the demo's run is frictionless: no --mu).
set -e
out=${1:?usage: demo-report.sh OUTDIR}
: "${GRANUM:=granum}"
[ -f "$out/dem.dump" ] || { echo "demo-report: $out/dem.dump missing (run demo-dem.sh first)" >&2; exit 1; }
page=$("$GRANUM" report --k 1e5 --title 'granum demo: a 300-sphere DEM run (w = 1.5)' \
  "$out/dem.dump" -o "$out/report")
# every section of the demo's page is made: a "Not shown" line there
# (a data table not found, a command that failed) fails the demo
if grep -q 'class="missing"' "$page"; then
  echo "demo-report: $page: sections not made:" >&2
  sed -n 's/.*<p class="missing">\(Not shown: [^<]*\)<.*/  \1/p' "$page" >&2
  exit 1
fi
echo "demo-report: the report is $page"
