#!/bin/sh
# report.sh -- granum report (granum-report(1)): the directory, the page
# checked by tests/tools/report-check.py (it parses, refers to nothing
# outside the directory, every chart exists, every number equals its
# table's cell), the sections that say why they are missing, the
# replacement of DIR only when complete, and a headless browser's rendering
# when chromium is installed.
. "$top_srcdir/tests/tools/lib.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
check="$top_srcdir/tests/tools/report-check.py"
cd "$TMPD" || exit 1

# a small DEM run: compression to nu = 0.68 and relaxation, 64 spheres
run "$GRANUM" dem -n 64 -w 1.5 --nu 0.68 --every 500 -o run.dump
ok $rc "granum dem makes the test run"

run "$GRANUM" report --k 1e5 --mu 0.5 run.dump -o rep
ok $rc "granum report exits 0"
[ "$(cat "$TMPD/out")" = "rep/index.html" ]; ok $? "it prints the page's path"
for f in index.html state.tsv poly.tsv theory.tsv nuc.tsv report.log \
         coordination.svg coordination.png coordination.gp cstar.svg; do
  [ -s "rep/$f" ]; ok $? "rep/$f written"
done
"$PY" "$check" rep > check.out; st=$?
ok $st "the page checks out (report-check.py)"; diag check.out
grep -q '^ok every number ([1-9][0-9]*)' check.out; ok $? "the page has numbers to check"
# the numbers are the tables': the first snapshot's N is that of state.tsv
n=$(value N 1 rep/state.tsv)
grep -q "data-table=\"state.tsv\" data-col=\"N\" data-row=\"0\">$n<" rep/index.html
ok $? "the page's N is state.tsv's ($n)"
# w on the page is granum poly's, which is max/min of the dump's radii
w=$(value w 1 rep/poly.tsv)
wref=$(awk '/^ITEM: PARTICLES/ { if (seen) exit; seen = 1; for (i = 4; i <= NF; i++) if ($i == "radius") c = i - 3; next }
  seen && /^ITEM/ { exit } seen { r = $c; if (min == "" || r < min) min = r; if (r > max) max = r }
  END { printf "%.17g\n", max / min }' run.dump)
near "$w" "$wref" 1e-12; ok $? "w = r_max/r_min of the first snapshot ($w, $wref from the dump text)"
# nothing refers outside the directory
! grep -E -q '(src|href)="(https?:|/)' rep/index.html; ok $? "no reference outside the directory"
grep -q '<svg' rep/index.html; ok $? "charts inline as SVG"
grep -q '<h2 id="model">' rep/index.html; ok $? "the page has the model section"
grep -q '<li>dump run.dump (' rep/index.html; ok $? "the input named as given"

# a broken page would be caught: a number changed by hand fails the checker
sed 's/data-col="N" data-row="0">[0-9]*</data-col="N" data-row="0">12345</' rep/index.html > bad.html
mkdir -p bad && cp rep/*.tsv rep/*.svg rep/*.png rep/*.gp rep/report.log bad/ && mv bad.html bad/index.html
"$PY" "$check" bad > /dev/null; [ $? -ne 0 ]; ok $? "the checker fails on a wrong number"

# Markdown
run "$GRANUM" report --format md --section state --k 1e5 run.dump -o md
ok $rc "--format md exits 0"
grep -q '^!\[coordination\](coordination.png)' md/index.md; ok $? "index.md shows the PNG charts"
[ ! -e md/index.html ]; ok $? "no index.html with --format md"

# without gnuplot: the tables and the page, and a line saying so
mkdir -p nognu
for t in sh awk sed cat; do p=$(command -v $t) && ln -sf "$p" nognu/$t; done
PATH="$TMPD/nognu" run "$GRANUM" report --k 1e5 run.dump -o rep-nognu
ok $rc "without gnuplot: exit 0"
[ -s rep-nognu/index.html ] && [ -s rep-nognu/state.tsv ] && [ -s rep-nognu/coordination.gp ]
ok $? "without gnuplot: the page, the tables and the charts' scripts"
grep -q 'Not shown: every chart: gnuplot was not found' rep-nognu/index.html
ok $? "without gnuplot: the page says the charts are missing"
[ ! -e rep-nognu/coordination.svg ]; ok $? "without gnuplot: no chart"

# one snapshot without contacts and its radii: what cannot be computed
cat > gas.dump <<'DUMP'
ITEM: TIMESTEP
0
ITEM: BOX pp pp pp
0 10
0 10
0 10
ITEM: PARTICLES 3 id x y z radius
1 1 1 1 0.5
2 5 5 5 0.6
3 8 2 4 0.7
ITEM: CONTACTS 0 id1 id2 fx fy fz
DUMP
run "$GRANUM" report gas.dump -o gas
ok $rc "one snapshot without contacts: exit 0"
grep -q 'One snapshot' gas/index.html; ok $? "one snapshot: said"
grep -q 'Not shown: the dump has no contacts' gas/index.html; ok $? "no contacts: said"
grep -q 'Not shown: the fit of Eq. 10' gas/index.html; ok $? "no jammed snapshot: the fit of nu_c said missing"
"$PY" "$check" gas > check.out; ok $? "the gas page checks out"; diag check.out

# a state table without radii: the theory needs --w
run "$GRANUM" state --k 1e5 run.dump -o st.tsv
run "$GRANUM" report --from-state st.tsv -o fs
ok $rc "--from-state exits 0"
grep -q 'Not shown: the theory needs the width w' fs/index.html; ok $? "--from-state without --w: the theory says why"
grep -q 'Not shown: the polar distribution needs the contacts' fs/index.html; ok $? "--from-state: polar says why"
run "$GRANUM" report --from-state --w 1.5 st.tsv -o fs2
grep -q 'data-table="theory.tsv\|data-table="theory-at-nu.tsv"' fs2/index.html; ok $? "--from-state --w: the theory is there"

# the model section on a real DEM uniaxial cycle (tests/gen/model-uniaxial-dem.sh:
# a granum state table with the strains and pnd; every snapshot is jammed)
U="$top_srcdir/tests/data/model/uniaxial-state.tsv"
run "$GRANUM" report --from-state --w 1.5 "$U" -o mod
ok $rc "--from-state on the DEM uniaxial cycle: exit 0"
sed -n '/<h2 id="model">/,$p' mod/index.html > model-part.html
[ -s model-part.html ] && ! grep -q 'Not shown' model-part.html; ok $? "the model section is made"
for f in model-path.tsv model.tsv model-deviation.tsv model-pressure.svg model-pressure.png \
         model-pressure.gp model-sdev.svg model-sdev.png model-sdev.gp; do
  [ -s "mod/$f" ]; ok $? "mod/$f written"
done
[ "$(grep -c '^[0-9]' mod/model-path.tsv)" -eq "$(grep -c '^[0-9]' "$U")" ]
ok $? "model-path.tsv: every snapshot of the jammed run"
for c in rms_dP_rel max_dP_rel rms_ds max_ds; do
  grep -q "data-table=\"model-deviation.tsv\" data-col=\"$c\" data-row=\"0\">[0-9.e-]*<" model-part.html || break
done
ok $? "the page shows the deviation (rms and max of dP_rel and ds)"
grep -q 'data-table="model.tsv" data-col="P_dem"' model-part.html && grep -q 'data-chart="model-sdev"' model-part.html
ok $? "the page shows model.tsv's P_dem and the s_dev chart"
"$PY" "$check" mod > check.out; ok $? "the model page checks out (report-check.py)"; diag check.out
# model.tsv is granum model's: the same command by hand gives the same deviation
run "$GRANUM" model --compare mod/model-path.tsv --skip-unjammed --w 1.5 --state-params kumar2014:iso --interp --deviation "$TMPD/dev.tsv"
near "$(value rms_dP_rel 1 "$TMPD/dev.tsv")" "$(value rms_dP_rel 1 mod/model-deviation.tsv)" 1e-15 &&
  near "$(value max_ds 1 "$TMPD/dev.tsv")" "$(value max_ds 1 mod/model-deviation.tsv)" 1e-15 &&
  near "$(value P 37 mod/model.tsv)" "$(value P 37 "$TMPD/out")" 1e-15
ok $? "model.tsv and model-deviation.tsv = granum model --compare by hand"
# finite deviations, and the DEM's P is followed within 10 %
lt "$(value max_dP_rel 1 mod/model-deviation.tsv)" 0.1 && lt 0 "$(value rms_ds 1 mod/model-deviation.tsv)"
ok $? "the deviation is finite: max |dP_rel| < 0.1, rms ds > 0"
# what the model section says when it cannot be made
run "$GRANUM" state --k 1e5 --only step,nu,C,p,pnd,sqdev run.dump -o nostrain.tsv
run "$GRANUM" report --from-state --w 1.5 nostrain.tsv -o ns
grep -q 'Not shown: the state table has no strain columns' ns/index.html; ok $? "no strain columns: the model says why"
"$GRANUM" state run.dump -o st-nok.tsv
run "$GRANUM" report --from-state --w 1.5 st-nok.tsv -o nk
grep -q 'Not shown: the model.s pressure is in units of k/(2&lt;r&gt;): give --k' nk/index.html; ok $? "no pnd: the model asks for --k"
run "$GRANUM" report --from-state st.tsv -o fs3 --section model
grep -q 'Not shown: the model.s laws need the width w' fs3/index.html; ok $? "no w: the model asks for --w"

# DIR replaced only when complete: a failing run leaves the old one
run "$GRANUM" report --k 1e5 no-such.dump -o rep
[ $rc -eq 1 ]; ok $? "a missing dump: exit 1"
grep -q 'no-such.dump' "$TMPD/err"; ok $? "the message names the file"
[ -s rep/index.html ] && [ -s rep/state.tsv ]; ok $? "the old report is untouched"
ls -d rep.tmp.* >/dev/null 2>&1; [ $? -ne 0 ]; ok $? "no temporary directory left"
printf 'ITEM: TIMESTEP\nabc\n' > bad.dump
run "$GRANUM" report bad.dump -o rep
[ $rc -eq 1 ]; ok $? "a bad dump: exit 1"
grep -q 'bad.dump:2' "$TMPD/err"; ok $? "the message names the file and line"
: > afile
run "$GRANUM" report --k 1e5 run.dump -o afile
[ $rc -eq 1 ]; ok $? "-o naming a file that is not a directory: exit 1"
# a re-run replaces the directory
run "$GRANUM" report --section read run.dump -o rep
ok $rc "a re-run into an existing DIR"
! grep -q 'id="theory"' rep/index.html; ok $? "it replaced the old report"

# usage errors
for args in "run.dump" "-o x" "--section nope run.dump -o x" \
            "--theory foo run.dump -o x" "--format pdf run.dump -o x" \
            "--k -1 run.dump -o x" "--from-state --contacts a st.tsv -o x"; do
  # shellcheck disable=SC2086
  run "$GRANUM" report $args
  [ $rc -eq 2 ]; ok $? "usage error: granum report $args"
done

# a headless browser renders it (when chromium is installed)
if command -v chromium >/dev/null 2>&1; then
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic \
    --no-first-run --disable-background-networking --disable-component-update \
    --disable-sync --user-data-dir="$TMPD/chr" --window-size=1000,1400 \
    --screenshot="$TMPD/shot.png" "file://$TMPD/rep/index.html" >/dev/null 2>&1
  [ -s shot.png ]; ok $? "chromium renders the page"
  # not blank: the PNG of a blank page compresses to a few kB
  sz=$(wc -c < shot.png)
  gt "$sz" 20000; ok $? "the screenshot is not blank ($sz bytes)"
else
  skip "chromium is not installed: the page is not rendered"
  skip "chromium is not installed"
fi
done_testing
