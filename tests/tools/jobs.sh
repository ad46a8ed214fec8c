#!/bin/sh
# jobs.sh -- granum state --jobs N: the snapshots analysed on N threads give
# the bytes of the serial run (--jobs 1, the loop every other test checks),
# in the same order, on a multi-snapshot file, a file series and a file
# with an error in its third snapshot (rows of the first two, the same
# '# incomplete:' line, message and exit status).
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data"

# three snapshots of three contact layouts, every column (strain against
# the first snapshot's box included); repeated to give the ring of 2N
# slots more snapshots than it holds
cat "$d/state-random.dump" "$d/state-random.dump" "$d/state-random.dump" > "$TMPD/nine.dump"
"$GRANUM" state --no-header "$TMPD/nine.dump" > "$TMPD/ref" 2>/dev/null
[ "$(wc -l < "$TMPD/ref")" -eq 9 ]; ok $? "serial: 9 rows ($(wc -l < "$TMPD/ref"))"
for j in 2 3 8; do
  run "$GRANUM" state --no-header --jobs $j "$TMPD/nine.dump"
  [ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/ref"; ok $? "--jobs $j: the rows of --jobs 1, byte for byte"
done
run "$GRANUM" state --no-header --jobs 2 --strain-ref 20 "$TMPD/nine.dump"
"$GRANUM" state --no-header --strain-ref 20 "$TMPD/nine.dump" > "$TMPD/ref2" 2>/dev/null
[ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/ref2"; ok $? "--jobs 2 --strain-ref STEP (rows held until the step comes): as --jobs 1"

# a LAMMPS series (one file per step, tests/data/lammps/in.series)
l="$d/lammps"
st="state --preset lammps-hooke --no-header"
"$GRANUM" $st --contacts "$l/series-all-pairs.dump.gz" "$l/series-all-atoms.dump.gz" > "$TMPD/ref" 2>/dev/null
run "$GRANUM" $st --jobs 2 --contacts "$l/series-pairs.*.dump.gz" "$l/series-atoms.*.dump.gz"
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 5 ] && cmp -s "$TMPD/out" "$TMPD/ref"
ok $? "--jobs 2 on a file series of 5 steps: the rows of the run in one file"

# an error in the third snapshot (line 600 damaged): two rows, then the
# '# incomplete' line, exit 1, under every --jobs
sed '600s/.*/1 2 x/' "$d/state-random.dump" > "$TMPD/bad.dump"
# (with the header, where the incomplete line goes; its '# command:' line
# names --jobs and is left out)
nocmd() { grep -v '^# command:' "$TMPD/out" > "$1"; }
run "$GRANUM" state "$TMPD/bad.dump"
nocmd "$TMPD/bad1"; cp "$TMPD/err" "$TMPD/bad1e"; rc1=$rc
[ $rc1 -eq 1 ] && [ "$(grep -c '^[0-9]' "$TMPD/bad1")" -eq 2 ] \
  && grep -q '^# incomplete: error after 2 snapshots: .*bad.dump:600' "$TMPD/bad1"
ok $? "serial: 2 rows and '# incomplete: error after 2 snapshots: FILE:600'"
for j in 2 4; do
  run "$GRANUM" state --jobs $j "$TMPD/bad.dump"
  nocmd "$TMPD/badj"
  [ $rc -eq $rc1 ] && cmp -s "$TMPD/badj" "$TMPD/bad1" && cmp -s "$TMPD/err" "$TMPD/bad1e"
  ok $? "--jobs $j, an error in snapshot 3: the same rows, incomplete line, message and exit status"
done
# the error in snapshot 3 of a series of 3 files: rows of files 1 and 2 only
cp "$d/state-random.dump" "$TMPD/s.1.dump"; cp "$d/state-random.dump" "$TMPD/s.2.dump"; cp "$TMPD/bad.dump" "$TMPD/s.3.dump"
run "$GRANUM" state --jobs 2 "$TMPD/s.*.dump"
[ $rc -eq 1 ] && [ "$(grep -c '^[0-9]' "$TMPD/out")" -eq 8 ] \
  && grep -q '^# incomplete: error after 8 snapshots: .*s.3.dump:600' "$TMPD/out"
ok $? "--jobs 2 on a series with an error in file 3: its 8 rows before, the incomplete line naming s.3.dump:600"
# -o FILE is not created when the run fails
run "$GRANUM" state --jobs 2 -o "$TMPD/none.tsv" "$TMPD/bad.dump"
[ $rc -eq 1 ] && [ ! -e "$TMPD/none.tsv" ]; ok $? "--jobs 2 -o FILE: no file on an error"

run "$GRANUM" state --jobs 0 "$d/state-random.dump"
[ $rc -eq 2 ] && grep -q -- "--jobs: '0' is not a whole number" "$TMPD/err"; ok $? "--jobs 0: usage error"
done_testing
