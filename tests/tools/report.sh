#!/bin/sh
# report.sh -- granum report (granum-report(1)): the directory, the page
# checked by tests/tools/report-check.py (it parses, refers to nothing
# outside the directory, every chart exists, every number equals its
# table's cell), the sections that say why they are missing, the
# replacement of DIR only when complete, the coarse-grained profiles
# against granum cg run by hand, --axis, repeated --contacts, --progress,
# signals mid-run, and a headless browser's rendering when chromium is
# installed.
. "$top_srcdir/tests/tools/lib.sh"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
check="$top_srcdir/tests/tools/report-check.py"
cd "$TMPD" || exit 1

# a small DEM run: compression to nu = 0.68 and relaxation, 64 spheres, a
# snapshot every 1000 steps (86 snapshots, 2.2 MB; every command of each
# report reads them all: every 500 steps gave the same sections and 4.3 MB)
run "$GRANUM" dem -n 64 -w 1.5 --nu 0.68 --every 1000 -o run.dump
ok $rc "granum dem makes the test run"

run "$GRANUM" report --k 1e5 --mu 0.5 run.dump -o rep
ok $rc "granum report exits 0"
# the gas snapshots before the compression jams have every particle a
# rattler (flag 32), the expected kind granum state does not warn of: the
# note on the page, nothing on stderr (granum-report(1))
[ ! -s "$TMPD/err" ] && grep -q 'Note (granum state, state.tsv): the rattler rule .* so it suits the material' rep/index.html
ok $? "the expected flag-32 note on the page only, stderr empty ($(head -c 160 "$TMPD/err"))"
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
# the stiffness the measured fabric predicts: the linear model, whose only
# anisotropy is the network's (the Hertz default -g 0.2 added that of an
# unmeasured strain: C33/C11 1.27 for an isotropic fabric); stiffness.tsv
# = granum moduli stiffness --model linear --legendre run by hand with the
# last snapshot's moment descriptors of polar-fit.tsv
leg=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["quantity"] == "contacts" && $c["method"] == "moment" { l = $c["eps2"] "," $c["eps4"] "," $c["eps6"] }
  END { print l }' rep/polar-fit.tsv)
"$GRANUM" moduli stiffness --model linear --legendre "$leg" > hand-stiff.tsv
grep -v '^#' rep/stiffness.tsv > a.tsv; grep -v '^#' hand-stiff.tsv > b.tsv
grep -q '^# model: linear ' rep/stiffness.tsv && [ -s b.tsv ] && cmp -s a.tsv b.tsv
ok $? "stiffness.tsv: the linear model of the moment descriptors ($leg), as by hand"
# the charts come from one gnuplot fed every script (granum-report(1)):
# each SVG and PNG is the one a fresh gnuplot makes from its script
mkdir fresh && cp rep/*.tsv rep/*.gp fresh/
(cd fresh && for g in *.gp; do gnuplot "$g" || exit 1; done) 2>fresh.err; st=$?
n=0; for f in rep/*.svg rep/*.png; do n=$((n + 1)); cmp -s "$f" "fresh/${f#rep/}" || { echo "# $f differs"; st=1; }; done
[ $n -ge 20 ] || st=1
ok $st "each of the $n images = a fresh gnuplot's from its script, byte for byte"; diag fresh.err

# a broken page would be caught: a number changed by hand fails the checker
sed 's/data-col="N" data-row="0">[0-9]*</data-col="N" data-row="0">12345</' rep/index.html > bad.html
mkdir -p bad && cp rep/*.tsv rep/*.svg rep/*.png rep/*.gp rep/report.log bad/ && mv bad.html bad/index.html
"$PY" "$check" bad > /dev/null; [ $? -ne 0 ]; ok $? "the checker fails on a wrong number"

# Markdown
# The runs below whose checks are on the tables and the page's text, not
# the charts, are made without gnuplot (nognu CMD...: CMD with a PATH of
# sh, awk, sed, cat and gzip only; granum report runs its commands by their
# path): gnuplot's rendering was half of each report's CPU time.  Whether
# charts are drawn changes no table (the tables are granum's, written
# before gnuplot reads them); the charts are checked on rep, gas, md, mod
# and cgz.
mkdir -p nognu
for t in sh awk sed cat gzip; do p=$(command -v $t) && ln -sf "$p" nognu/$t; done
nognu() { env PATH="$TMPD/nognu" "$@"; }
# the dump on standard input ("-"): every command of the report reads it
# again, from one copy (a pipe) or in place (a regular file); the tables
# (but their provenance lines) are those of the report on the file itself
same_tables() { # DIR: every table of rep/ in DIR, '#' lines aside
  n=0
  for t in rep/*.tsv; do
    grep -v '^#' "$t" > t1; grep -v '^#' "$1/${t#rep/}" > t2 2>/dev/null || return 1
    cmp -s t1 t2 || return 1; n=$((n + 1))
  done
  [ $n -ge 5 ]
}
size=$(wc -c < run.dump)
run nognu sh -c "cat run.dump | '$GRANUM' report --k 1e5 --mu 0.5 -o pipe -"
[ $rc -eq 0 ] && [ "$(cat "$TMPD/out")" = "pipe/index.html" ] && same_tables pipe
ok $? "a pipe on standard input: exit 0, the tables of the report on the file"
grep -q "<li>dump - (standard input, $size bytes)</li>" pipe/index.html
ok $? "  the page lists it as standard input of $size bytes"
[ -z "$(ls -a | grep stdin)" ]; ok $? "  no copy of the input left behind"
run nognu sh -c "gzip -c run.dump | '$GRANUM' report --k 1e5 --mu 0.5 -o gz -"
[ $rc -eq 0 ] && same_tables gz; ok $? "a gzip'ed pipe: the same tables"
run nognu sh -c "'$GRANUM' report --k 1e5 --mu 0.5 -o redir - < run.dump"
[ $rc -eq 0 ] && same_tables redir; ok $? "standard input a regular file (< run.dump): the same tables"
run sh -c "printf '' | '$GRANUM' report -o empty -"
[ $rc -eq 1 ] && [ ! -e empty ] && grep -q '<stdin>' "$TMPD/err" && [ -z "$(ls -a | grep stdin)" ]
ok $? "an empty pipe: exit 1 naming <stdin>, no DIR, no copy left ($(head -1 "$TMPD/err"))"

run "$GRANUM" report --format md --section state --k 1e5 run.dump -o md
ok $rc "--format md exits 0"
grep -q '^!\[coordination\](coordination.png)' md/index.md; ok $? "index.md shows the PNG charts"
[ ! -e md/index.html ]; ok $? "no index.html with --format md"

# without gnuplot: the tables and the page, and a line saying so
run nognu "$GRANUM" report --k 1e5 run.dump -o rep-nognu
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
# a chart gnuplot fails on (GPVAL_ERRNO != 0): without contacts every
# s_dev and F_dev is nan, and gnuplot stops the anisotropy chart's plot
# with "x range is invalid"; the report is still complete (exit 0 above,
# granum-report(1)), its page says so in one line naming the chart, the
# log has gnuplot's error, no partial image is left, and the next chart
# (shape, after "reset errors") is made
[ "$(grep -c 'Not shown: chart anisotropy (.*): gnuplot failed on it (see report.log)' gas/index.html)" -eq 1 ] &&
  grep -q '"anisotropy.gp" line [0-9]*: x range is invalid' gas/report.log
ok $? "a chart gnuplot fails on: one line on the page naming it, gnuplot's error in report.log"
[ ! -e gas/anisotropy.svg ] && [ ! -e gas/anisotropy.png ] && [ -s gas/anisotropy.gp ] &&
  ! ls -d gas.tmp.* >/dev/null 2>&1
ok $? "  no partial image of it left (its script kept), no temporary directory"
[ -s gas/shape.svg ] && [ -s gas/shape.png ] && grep -q 'data-chart="shape"' gas/index.html
ok $? "  the chart after it is made (gnuplot's error state reset)"

# a state table without radii: the theory needs --w
run "$GRANUM" state --k 1e5 run.dump -o st.tsv
run nognu "$GRANUM" report --from-state st.tsv -o fs --section theory,polar,cg,sizes
ok $rc "--from-state exits 0"
grep -q 'Not shown: the theory needs the width w' fs/index.html; ok $? "--from-state without --w: the theory says why"
grep -q 'Not shown: the polar distribution needs the contacts' fs/index.html; ok $? "--from-state: polar says why"
run nognu "$GRANUM" report --from-state --w 1.5 st.tsv -o fs2 --section theory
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
run nognu "$GRANUM" report --from-state --w 1.5 nostrain.tsv -o ns --section model
grep -q 'Not shown: the state table has no strain columns' ns/index.html; ok $? "no strain columns: the model says why"
"$GRANUM" state run.dump -o st-nok.tsv
run nognu "$GRANUM" report --from-state --w 1.5 st-nok.tsv -o nk --section model
grep -q 'Not shown: the model.s pressure is in units of k/(2&lt;r&gt;): give --k' nk/index.html; ok $? "no pnd: the model asks for --k"
run nognu "$GRANUM" report --from-state st.tsv -o fs3 --section model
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
[ $rc -eq 1 ] && grep -q 'afile exists and is not a directory' "$TMPD/err" && [ ! -s "$TMPD/out" ] &&
  [ "$(cat afile)" = "" ] && ! ls -d afile.tmp.* >/dev/null 2>&1
ok $? "-o naming a file that is not a directory: exit 1 at once, the file untouched"
# a re-run replaces the directory
run nognu "$GRANUM" report --section read run.dump -o rep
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

# the coarse-grained profiles (granum-report(1), Coarse-grained profiles):
# the run's box is periodic along every axis, so the axis is z and the
# width <r> of the last snapshot; the same granum cg command by hand (its
# options derived here from state.tsv as the man page says) gives the same
# table, and the page's numbers are that table's
run "$GRANUM" report --section cg,pdf,sizes run.dump -o cgz
ok $rc "--section cg,pdf,sizes exits 0"
for f in cg.tsv cg-summary.tsv profile-nu.svg profile-c.svg profile-stress.svg profile-stress.gp; do
  [ -s "cgz/$f" ]; ok $? "cgz/$f written"
done
last=$(grep -c '^[0-9]' cgz/state.tsv)
wcg=$(value rmean "$last" cgz/state.tsv)
lz=$(value Lz "$last" cgz/state.tsv)
scg=$(value step "$last" cgz/state.tsv)
ncg=$(awk -v l="$lz" -v w="$wcg" 'BEGIN { n = int(l / w); print (n < 4 ? 4 : (n > 50 ? 50 : n)) }')
"$GRANUM" cg --width "$wcg" --profile "z:$ncg" --average "$scg:$scg" --only z,nu,C,p,szz,flags run.dump -o hand-cg.tsv
grep -v '^#' cgz/cg.tsv > a.tsv; grep -v '^#' hand-cg.tsv > b.tsv
[ -s b.tsv ] && cmp -s a.tsv b.tsv; ok $? "cg.tsv = granum cg --width <r> --profile z:$ncg --average $scg:$scg by hand"
"$PY" "$check" --table cg.tsv="$TMPD/hand-cg.tsv" cgz > check.out; st=$?
[ $st -eq 0 ] && grep -q 'data-table="cg.tsv" data-col="nu" data-row="0"' cgz/index.html
ok $? "the page's profile table equals the table made by hand (report-check.py --table)"; diag check.out
[ "$(grep -c 'data-table="cg.tsv" data-col="nu"' cgz/index.html)" -eq "$ncg" ]
ok $? "the page shows every slab ($ncg)"
# cg-summary.tsv: recomputed here from the hand-made table, pairs of
# (report, awk) for the mean, min, max and spread of nu, C, p, szz
awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  { for (k = 1; k <= 4; k++) { q = k == 1 ? "nu" : k == 2 ? "C" : k == 3 ? "p" : "szz"; v = $c[q];
      s[q] += v; if (!(q in lo) || v < lo[q]) lo[q] = v; if (!(q in hi) || v > hi[q]) hi[q] = v } n++ }
  END { split("nu C p szz", qs, " "); for (k = 1; k <= 4; k++) { q = qs[k];
      m = s[q] / n; sp = hi[q] == lo[q] ? 0 : (hi[q] - lo[q]) / (m < 0 ? -m : m);
      printf "%.17g\n%.17g\n%.17g\n%.17g\n", m, lo[q], hi[q], sp } }' hand-cg.tsv > ref-sum
awk -F'\t' '/^#/ || /^quantity/ { next } { print $2; print $3; print $4; print $5 }' cgz/cg-summary.tsv > got-sum
paste -d ' ' got-sum ref-sum > pairs
[ "$(wc -l < pairs)" -eq 16 ] && near_rows 1e-12 0 < pairs
ok $? "cg-summary.tsv = the mean, min, max and spread of the hand-made profile (awk)"
# the slabs tile the periodic box: their mean nu is granum state's nu
# (granum-cg(1), Sampling: the cell means sum to the integral)
near "$(value mean 1 cgz/cg-summary.tsv)" "$(value nu "$last" cgz/state.tsv)" 1e-12
ok $? "the mean of the nu profile = granum state's nu of the last snapshot"
# no external force: szz is constant along z (the momentum balance), p is not
lt "$(value spread 4 cgz/cg-summary.tsv)" 1e-3 && lt 1e-3 "$(value spread 3 cgz/cg-summary.tsv)"
ok $? "szz is flat along z (spread $(value spread 4 cgz/cg-summary.tsv)), p is not ($(value spread 3 cgz/cg-summary.tsv))"
grep -q 'The box is periodic along every axis, without walls' cgz/index.html; ok $? "the page says why the profile is flat"
grep -q 'along z (the box is periodic along every axis' cgz/index.html; ok $? "the page says why the axis is z"
# the axis: --axis, or the box's first non-periodic axis
run nognu "$GRANUM" report --section cg --axis x run.dump -o cgx
grep -q -- '--profile x:' cgx/cg.tsv && grep -q 'data-table="cg.tsv" data-col="sxx"' cgx/index.html
ok $? "--axis x: the profile along x, with sxx"
run nognu "$GRANUM" report --section cg --axis 0.2,0.9,0.1 run.dump -o cgy
grep -q -- '--profile y:' cgy/cg.tsv; ok $? "--axis 0.2,0.9,0.1: the nearest coordinate axis, y"
sed '/^ITEM: BOX/s/.*/ITEM: BOX pp ff pp/' run.dump > wall.dump
run nognu "$GRANUM" report --section cg wall.dump -o cgw
grep -q -- '--profile y:' cgw/cg.tsv && grep -q 'the first axis along which the box is not periodic' cgw/index.html &&
  grep -q 'Along y the box is not periodic' cgw/index.html
ok $? "a box not periodic along y: the profile along y, and the page says why"
# granum state's warning (flag 256: nu, C, stress are box averages) was
# only in report.log: now on the page below the command and on stderr,
# with the route to the options it advises (--region: the report's own
# options since trialA, passed to granum state)
grep -q "Warning (granum state, state.tsv): the box is not periodic along y .*(flag 256).*Those options are granum report's too: it passes them to granum state" cgw/index.html &&
  grep -q '^granum report: warning: state.tsv: the box is not periodic along y ' "$TMPD/err"
ok $? "  and granum state's note of it (flag 256) is on the page and on stderr"
! grep -q '(granum state, state.tsv): the box is not periodic' cgz/index.html; ok $? "  no such note for the periodic box"
run nognu "$GRANUM" report --section cg --cg-width 0.5 run.dump -o cgw2
grep -q -- '--width 0.5 ' cgw2/cg.tsv && grep -q -- "--profile z:$(awk -v l="$lz" 'BEGIN { print int(l / 0.5) }') " cgw2/cg.tsv
ok $? "--cg-width 0.5: that width, L/0.5 slabs"
run nognu "$GRANUM" report --section cg --cg-width 100 run.dump -o cgbig
[ $rc -eq 0 ] && grep -q 'Not shown: granum cg failed (exit 1): .*wider than the period.*give a smaller --cg-width' cgbig/index.html
ok $? "a kernel wider than the box: the section says why (cg's message)"
grep -q 'Not shown: the profiles need the particles' fs/index.html; ok $? "--from-state: the profiles say why"
"$PY" "$check" gas > /dev/null && grep -q 'data-table="cg-summary.tsv" data-col="spread" data-row="1">0<' gas/index.html
ok $? "no contacts: the C profile is 0 and its spread 0 (not 0/0)"

# per size: sizes.tsv is granum polar sizes, the page's classes (those of
# the last snapshot) are its cells
"$GRANUM" polar sizes run.dump -o hand-sizes.tsv
grep -v '^#' cgz/sizes.tsv > a.tsv; grep -v '^#' hand-sizes.tsv > b.tsv
[ -s b.tsv ] && cmp -s a.tsv b.tsv; ok $? "sizes.tsv = granum polar sizes by hand"
"$PY" "$check" --table sizes.tsv="$TMPD/hand-sizes.tsv" cgz > check.out; st=$?
nlast=$(awk -F'\t' -v s="$scg" '$1 == s' hand-sizes.tsv | wc -l)
[ $st -eq 0 ] && [ "$nlast" -eq 10 ] && [ "$(grep -c 'data-table="sizes.tsv" data-col="C_theory"' cgz/index.html)" -eq "$nlast" ]
ok $? "the page's size classes are the last snapshot's $nlast rows of the hand-made table"; diag check.out
[ -s cgz/sizes.svg ] && grep -q "'C(r), theory (kumar-2014)'" cgz/sizes.gp; ok $? "the sizes chart"
nsame=$(awk -F'\t' -v s="$scg" '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $1 == s { a = $c["C"]; b = $c["Cstar"]; d = a - b; if (d < 0) d = -d; m = (a > b ? a : b); if (d <= 5e-3 * m) n++ }
  END { print n + 0 }' hand-sizes.tsv)
grep -q "C and C\* coincide within 0.5 % in $nsame of $nlast classes" cgz/index.html
ok $? "the caption says where C* hides C ($nsame of $nlast classes)"
grep -q 'Not shown: the size classes need the particles' fs/index.html; ok $? "--from-state: the sizes say why"

# --axis reaches granum polar pdf: its cones about the axis and two normal
run nognu "$GRANUM" report --section pdf --axis 1,1,0 run.dump -o ax
ok $rc "--axis 1,1,0 --section pdf"
grep -q '^# command: .*polar pdf --axis 1,1,0' ax/pdf.tsv; ok $? "pdf.tsv is granum polar pdf --axis 1,1,0"
"$GRANUM" polar pdf --axis 1,1,0 run.dump | grep -v '^#' > b.tsv; grep -v '^#' ax/pdf.tsv > a.tsv
[ -s b.tsv ] && cmp -s a.tsv b.tsv; ok $? "pdf.tsv = granum polar pdf --axis 1,1,0 by hand"
grep -v '^#' cgz/pdf.tsv > c.tsv
! cmp -s a.tsv c.tsv; ok $? "and it differs from the cones about x, y, z"
grep -q "title 'cone about a_1 = 0.70710678118654746,0.70710678118654746,0 (the axis)'" ax/pdf.gp &&
  grep -q "title 'cone about x'" cgz/pdf.gp
ok $? "the chart's legend names the cones' axes"

# repeated --contacts (a LAMMPS series as matching lists), as the wildcard
d="$top_srcdir/tests/data/lammps"
set -- "$d"/series-pairs.*.dump.gz
cargs=""; for f in "$@"; do cargs="$cargs --contacts $f"; done
# shellcheck disable=SC2086
run nognu "$GRANUM" report --preset lammps-hooke --section read,state,polar $cargs "$d"/series-atoms.*.dump.gz -o ser
ok $rc "--contacts repeated: exit 0"
steps=$(column step ser/state.tsv | tr '\n' ' ')
[ "$steps" = "0 50 100 150 200 " ]; ok $? "a state row per step ($steps)"
[ "$(grep -c '<li>contacts ' ser/index.html)" -eq 5 ]; ok $? "the page lists the 5 contact files"
"$GRANUM" poly --dump "$d/series-atoms.0.dump.gz" --contacts "$d/series-pairs.0.dump.gz" --preset lammps-hooke -o pref.tsv
near "$(value w 1 ser/poly.tsv)" "$(value w 1 pref.tsv)" 0; ok $? "poly.tsv: the first file of the series and its partner (w = $(value w 1 pref.tsv))"
steps=$(column step ser/polar-fit.tsv | uniq | tr '\n' ' ')
[ "$steps" = "0 50 100 150 200 " ]; ok $? "polar fit over the series ($steps)"
run nognu "$GRANUM" report --preset lammps-hooke --section read --contacts "$d/series-pairs.*.dump.gz" "$d/series-atoms.*.dump.gz" -o ser2
near "$(value w 1 ser2/poly.tsv)" "$(value w 1 pref.tsv)" 0; ok $? "a quoted wildcard: poly.tsv of the first pair too"
run "$GRANUM" report --preset lammps-hooke --contacts "$d/series-pairs.0.dump.gz" "$d"/series-atoms.*.dump.gz -o ser3
[ $rc -eq 2 ] && grep -q 'partner' "$TMPD/err"; ok $? "5 particle files and 1 contact file: a usage error"

# --progress: the stages in turn with the fraction done, then done
run "$GRANUM" report --progress --section read,state run.dump -o prog
tr '\r' '\n' < "$TMPD/err" | grep . > prog.lines
grep -q '^granum report: 1/4 state (0% done, [0-9.]* s)' prog.lines &&
  grep -q '^granum report: 2/4 poly (25% done, [0-9.]* s)' prog.lines &&
  grep -q '^granum report: 3/4 section read (50% done' prog.lines &&
  grep -q '^granum report: 4/4 section state (75% done' prog.lines &&
  grep -q '^granum report: 4 stages, done in [0-9.]* s *$' prog.lines &&
  [ "$(wc -l < prog.lines)" -eq 5 ]
ok $? "--progress: stages 1/4 .. 4/4 at 0, 25, 50, 75 %, then done"; diag prog.lines
run "$GRANUM" report --section read run.dump -o prog
# (granum state's warnings about the whole table may stand on stderr:
# granum-report(1); the run's expected flag-32 note no longer does, test 3)
! grep -v '^granum report: warning: state.tsv: ' "$TMPD/err" | grep -q .
ok $? "no progress line when stderr is not a terminal"
if command -v script >/dev/null 2>&1; then
  script -qec "'$GRANUM' report --section read run.dump -o prog2" /dev/null > tty.out 2>&1
  grep -q "granum report: 3 stages, done" tty.out; ok $? "on a terminal (script(1)): the progress line"
else
  skip "script(1) is not installed: the terminal's progress is not tested"
fi

# a signal mid-run (SIGTERM, SIGHUP, SIGINT; and ^C: SIGINT to the process
# group): the process ends by it (128 + N), the temporary directory is
# removed, the existing DIR is untouched and the running child is stopped.
# A gnuplot that waits stands for a long step; env --default-signal undoes
# the SIGINT that sh ignores in a background job, and a SIGHUP or SIGTERM
# ignored by whoever started make check (nohup), which granum keeps.
mkdir -p slow
printf '#!/bin/sh\n[ "$1" = --version ] && exit 0\necho $$ > "$MARK"\nexec sleep 60\n' > slow/gnuplot
chmod +x slow/gnuplot
cp -R rep rep-before
for case in TERM:15 HUP:1 INT:2 group-INT:2; do
  sig=${case%:*}; n=${case#*:}
  rm -f mark
  if [ "$sig" = group-INT ]; then
    MARK="$TMPD/mark" PATH="$TMPD/slow:$PATH" setsid env --default-signal=INT,TERM,HUP "$GRANUM" report --section state run.dump -o rep > /dev/null 2>&1 &
  else
    MARK="$TMPD/mark" PATH="$TMPD/slow:$PATH" env --default-signal=INT,TERM,HUP "$GRANUM" report --section state run.dump -o rep > /dev/null 2>&1 &
  fi
  pid=$!
  i=0; while [ ! -s mark ] && [ $i -lt 600 ]; do sleep 0.1; i=$((i + 1)); done
  child=$(cat mark 2>/dev/null)
  if [ "$sig" = group-INT ]; then kill -INT "-$pid"; else kill "-$sig" "$pid"; fi ||
    { kill -KILL "$pid" "$child"; echo "# kill failed"; }
  wait "$pid"; st=$?
  [ -n "$child" ] && [ $st -eq $((128 + n)) ]; ok $? "$sig mid-run: exit $st = 128 + $n"
  ls -d rep.tmp.* >/dev/null 2>&1; [ $? -ne 0 ]; ok $? "$sig: no temporary directory left"
  diff -r rep rep-before >/dev/null; ok $? "$sig: the existing DIR is untouched"
  i=0; while [ -n "$child" ] && kill -0 "$child" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
  [ -n "$child" ] && ! kill -0 "$child" 2>/dev/null; ok $? "$sig: the running child is stopped"
done

# a headless browser renders it (when chromium is installed; .ci/run
# installs it from deps.txt): one chromium (report-check.py --shots, over
# its DevTools pipe; as root it needs --no-sandbox; every host name
# resolves to nothing, --host-resolver-rules, so that neither the page nor
# chromium's own background services reach the network) takes the
# screenshot of each page in a tab of its own and lists the requests the
# tab made.  The checks can fail: a page with nothing but a remote image (a
# loopback port: nothing leaves the machine) is blank and makes a request.
if command -v chromium >/dev/null 2>&1; then
  printf '<!DOCTYPE html><html><body><img src="http://127.0.0.1:9/x.png" alt=""><script>new WebSocket("ws://127.0.0.1:9/ws");</script></body></html>\n' > remote.html
  timeout 120 "$PY" "$check" --shots chromium "$TMPD/chr" chr.log \
    "file://$TMPD/cgz/index.html" shot.png req.txt \
    "file://$TMPD/remote.html" remote.png req-remote.txt > shots.out 2>&1
  st=$?
  [ $st -eq 0 ] && [ -s shot.png ]; st=$?; ok $st "chromium renders the page"
  [ $st -eq 0 ] || diag shots.out chr.log
  ink=$("$PY" "$check" --png-ink shot.png)
  [ "${ink% *}" = "1000 1400" ] && gt "${ink##* }" 0.02
  ok $? "the screenshot is 1000x1400 and not blank (w h ink: $ink; > 2 % of the pixels not white)"
  "$PY" "$check" --requests req.txt > req.out; st=$?
  [ $st -eq 0 ] && [ "$(head -n 1 req.txt)" = "file://$TMPD/cgz/index.html" ]
  ok $? "the page made no network request (its tab's requests: the page itself, file: URLs only)"; diag req.out
  ink=$("$PY" "$check" --png-ink remote.png)
  lt "${ink##* }" 0.001; ok $? "a blank page's screenshot has no ink ($ink)"
  "$PY" "$check" --requests req-remote.txt > req.out; st=$?
  [ $st -eq 1 ] && grep -q '^http://127.0.0.1:9/x.png$' req.out && grep -q '^ws://127.0.0.1:9/ws$' req.out
  ok $? "a remote image and a WebSocket are caught in the tab's requests"
else
  for t in "renders" "not blank" "no network request" "blank page" "remote image"; do
    skip "chromium is not installed: the page is not rendered ($t)"
  done
fi
# ---- trialA: the options of granum state passed through --------------------
# the LAMMPS bed of lammps-bed.sh (950 spheres on a floor, fix wall/gran
# contacts in the atom dump, frictional: the default rattler rule removes
# every particle); the report's state.tsv must be, row for row, granum
# state's own table with the same options, and its polar sizes take the
# rattler rule too
gzip -dc "$top_srcdir/tests/data/lammps/bed-atoms.dump.gz" > bed-atoms.dump
gzip -dc "$top_srcdir/tests/data/lammps/bed-pairs.dump.gz" > bed-pairs.dump
so="--cmin 2 --single-pass --normal branch --region :,:,3:12 --weight centre --external"
run "$GRANUM" report --preset lammps-hooke --contacts bed-pairs.dump $so --section read,state,sizes,cg bed-atoms.dump -o repso
ok $rc "report with --cmin --single-pass --normal --region --weight --external exits 0"
"$GRANUM" state --preset lammps-hooke --contacts bed-pairs.dump $so bed-atoms.dump 2>/dev/null | grep -v '^#' > st-direct.tsv
grep -v '^#' repso/state.tsv > st-rep.tsv
[ -s st-direct.tsv ] && cmp -s st-direct.tsv st-rep.tsv; ok $? "its state.tsv is granum state $so, row for row"
n4=$(value N4 1 repso/state.tsv) nr=$(value N 1 repso/state.tsv)
gt "$n4" "$(awk -v n="$nr" 'BEGIN { print 0.95 * n }')" && lt "$nr" 500; ok $? "the region's frictional bed keeps its non-rattlers under --cmin 2 --single-pass (N4 = $n4 of N = $nr)"
s4=$(awk -F'\t' '/^#/ || $1 == "step" || NF == 0 { next } { s += $8 } END { print s }' repso/sizes.tsv)
"$GRANUM" state --preset lammps-hooke --contacts bed-pairs.dump --cmin 2 --single-pass --only N4 --no-header bed-atoms.dump > n4.txt 2>/dev/null
[ -n "$s4" ] && [ "$s4" = "$(cat n4.txt)" ]; ok $? "polar sizes took --cmin 2 --single-pass: its classes' N4 add up to state's over the box ($s4)"
grep -q 'granum cg .*--external' repso/report.log && ! grep -q 'granum cg .*--region' repso/report.log && ! grep -q 'polar sizes .*--region' repso/report.log
ok $? "cg takes --external, neither cg nor polar --region (report.log)"
grep -q 'The profile runs across the whole box: --region applies to granum state only' repso/index.html; ok $? "the page says the profile is not the region's"
"$PY" "$check" repso > check.out; ok $? "the page checks out (report-check.py)"; diag check.out

# --walls (LIGGGHTS's compute wall/gran/local) to state, polar and cg: the
# hand-made wall row of liggghts-walls.sh on the lattice example, given as
# a relative path (the commands run in the report's directory)
awk '/^ITEM: TIMESTEP/ { n++ } n <= 1' "$top_srcdir/tests/data/state-example.dump" > wex.dump
printf '%s\n' 'ITEM: TIMESTEP' 0 'ITEM: NUMBER OF ENTRIES' 1 'ITEM: BOX BOUNDS pp pp pp' '0 3' '0 3' '0 3' \
  'ITEM: ENTRIES c_w[1] c_w[2] c_w[3] c_w[4] c_w[5] c_w[6] c_w[7] c_w[8] c_w[9] c_w[10] c_w[11] c_w[12] c_w[13]' \
  '0.25 0 -0.375 0 0 0 0 0 1 0.5 0 1.5 0.125' > w1
wk=pos,id,force,delta
run "$GRANUM" report --walls w1 --walls-keys $wk --section read,state,polar,cg wex.dump -o repw
ok $rc "report --walls exits 0"
"$GRANUM" state --walls w1 --walls-keys $wk wex.dump 2>/dev/null | grep -v '^#' > stw-direct.tsv
grep -v '^#' repw/state.tsv > stw-rep.tsv
[ "$(value walls 1 repw/state.tsv)" = 1 ] && cmp -s stw-direct.tsv stw-rep.tsv; ok $? "state.tsv has the wall contact (walls 1), as granum state --walls"
grep -q '^# note: 1 of the [0-9]* closed contacts are wall contacts' repw/polar-fit.tsv; ok $? "polar fit counted it (its note)"
grep -q "granum cg .*--walls $TMPD/w1 --walls-keys $wk" repw/report.log; ok $? "cg got --walls as an absolute path"
run "$GRANUM" report --from-state --cmin 2 repw/state.tsv -o repx
[ $rc -eq 2 ] && grep -q 'the state options --cmin' "$TMPD/err"; ok $? "--from-state with --cmin: usage error"
run "$GRANUM" report --from-state --walls w1 repw/state.tsv -o repx
[ $rc -eq 2 ] && grep -q -- '--walls' "$TMPD/err"; ok $? "--from-state with --walls: usage error"
run "$GRANUM" report --cmin 0 wex.dump -o repx
[ $rc -eq 2 ] && grep -q "cmin: '0'" "$TMPD/err"; ok $? "--cmin 0: usage error"
run "$GRANUM" report --cg-axis w wex.dump -o repx
[ $rc -eq 2 ] && grep -q "cg-axis: 'w' is not x, y or z" "$TMPD/err"; ok $? "--cg-axis w: usage error"

# the profile's axis (trialA): a bed with side walls and a floor (the
# bed's box made ff pp ff: LAMMPS boundary f p f) is profiled along z, its
# depth, not along x, the first axis that is not periodic; --cg-axis x
# chooses x
sed 's/^ITEM: BOX BOUNDS pp pp ff/ITEM: BOX BOUNDS ff pp ff/' bed-atoms.dump > bedx-atoms.dump
sed 's/^ITEM: BOX BOUNDS pp pp ff/ITEM: BOX BOUNDS ff pp ff/' bed-pairs.dump > bedx-pairs.dump
run "$GRANUM" report --preset lammps-hooke --contacts bedx-pairs.dump --section cg bedx-atoms.dump -o repz
[ $rc -eq 0 ] && [ "$(grep -v '^#' repz/cg.tsv | head -1 | cut -f1)" = z ] && grep -q 'not periodic along z: a floor or a free surface' repz/index.html
ok $? "box f p f: the profile is along z, and the page says why"
# the bed: nu high at the bottom, 0 above the surface (H < 13 of 76)
nlo=$(awk -F'\t' '/^#/ || $1 == "z" { next } $1 > 3 && $1 < 8 { print $2; exit }' repz/cg.tsv)
nhi=$(awk -F'\t' '/^#/ || $1 == "z" { next } $1 > 30 { print $2; exit }' repz/cg.tsv)
gt "$nlo" 0.5 && lt "$nhi" 1e-9; ok $? "that profile shows the bed: nu = $nlo inside, $nhi above it"
run "$GRANUM" report --preset lammps-hooke --contacts bedx-pairs.dump --section cg --cg-axis x bedx-atoms.dump -o repx
[ $rc -eq 0 ] && [ "$(grep -v '^#' repx/cg.tsv | head -1 | cut -f1)" = x ] && grep -q 'along x (--cg-axis)' repx/index.html
ok $? "--cg-axis x: along x"
# cg-summary.tsv over the slabs where a column is a number (trialA): C is
# nan above the bed's surface, its mean was nan; now the mean of the
# others, and their number (awk over repz/cg.tsv)
ref=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } $3 != "nan" { s += $3; n++ } END { printf "%.17g %d", s / n, n }' repz/cg.tsv)
cm=$(value mean 2 repz/cg-summary.tsv) cn=$(value slabs 2 repz/cg-summary.tsv)
near "$cm" "${ref% *}" 1e-12 && [ "$cn" = "${ref#* }" ] && lt "$cn" "$(value slabs 1 repz/cg-summary.tsv)"
ok $? "cg-summary: C's mean over the $cn slabs with particles ($cm; awk: $ref), nu's over all"
# "What was read" with --region: the region's N and V (its rows say so),
# the --walls file listed (trialA)
grep -q 'volume of the region' repso/index.html && grep -q 'particles in the region' repso/index.html && ! grep -q 'box volume' repso/index.html
ok $? "with --region the page's N and V rows are the region's"
grep -q '<li>walls w1</li>' repw/index.html; ok $? "the page lists the --walls file"
# a bad value names the option as given (report printed '----volume',
# '----w', '----mu', '----k', '----cg-width')
for a in "--volume -1" "--w 0.5" "--mu -1" "--k 0" "--cg-width 0"; do
  run "$GRANUM" report -o rbad $a wex.dump
  [ $rc -eq 2 ] && grep -q -- "^granum report: ${a% *}: '${a#* }' is not" "$TMPD/err" && [ ! -e rbad ]
  ok $? "report $a: exit 2 naming ${a% *} ($(head -n 1 "$TMPD/err"))"
done
done_testing
