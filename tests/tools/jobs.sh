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

# a series is read by one reader per worker, each over whole files: the
# bytes of --jobs 1 (rows, '# incomplete:' and '--dedup' lines, message,
# exit status) whatever the number of threads
same_as_serial() { # NAME ARGS...: --jobs 2, 3 and 8 against --jobs 1
  name=$1; shift
  run "$GRANUM" state "$@"; nocmd "$TMPD/ser"; cp "$TMPD/err" "$TMPD/sere"; rcs=$rc
  for j in 2 3 8; do
    run "$GRANUM" state --jobs $j "$@"; nocmd "$TMPD/par"
    [ $rc -eq $rcs ] && [ -s "$TMPD/par" ] && cmp -s "$TMPD/par" "$TMPD/ser" && cmp -s "$TMPD/err" "$TMPD/sere"
    ok $? "$name: --jobs $j = --jobs 1 byte for byte (exit $rcs)"
  done
}
for k in 1 2 3 4 5 6 7; do cp "$d/state-random.dump" "$TMPD/f.$k.dump"; done
same_as_serial "a series of 7 files of 3 snapshots" "$TMPD/f.*.dump"
[ $rcs -eq 0 ] && [ "$(grep -c '^[0-9]' "$TMPD/ser")" -eq 21 ]; ok $? "  21 rows"
cp "$TMPD/bad.dump" "$TMPD/f.4.dump"
same_as_serial "an error in snapshot 3 of file 4 of 7" "$TMPD/f.*.dump"
[ $rcs -eq 1 ] && [ "$(grep -c '^[0-9]' "$TMPD/ser")" -eq 11 ] \
  && grep -q '^# incomplete: error after 11 snapshots: .*f.4.dump:600' "$TMPD/ser"
ok $? "  11 rows, then the incomplete line naming f.4.dump:600"
cp "$d/state-random.dump" "$TMPD/f.4.dump"; : > "$TMPD/f.5.dump"
same_as_serial "an empty file 5 of 7" "$TMPD/f.*.dump"
[ $rcs -eq 1 ] && grep -q '^# incomplete: error after 12 snapshots: .*f.5.dump: no snapshot' "$TMPD/ser"
ok $? "  12 rows, then 'f.5.dump: no snapshot'"
cp "$d/state-random.dump" "$TMPD/f.5.dump"
# a computation error (GN_EDOM: the --region outside the box) in file 6:
# the work of a worker fails
awk '/^ITEM: BOX/ { print; for (a = 0; a < 3; a++) { getline; print $1 + 1000, $2 + 1000 } next } 1' \
  "$d/state-random.dump" > "$TMPD/f.6.dump"
same_as_serial "--region outside the box of file 6 of 7" --region 1:2,1:2,1:2 "$TMPD/f.*.dump"
[ $rcs -eq 1 ] && [ "$(grep -c '^[0-9]' "$TMPD/ser")" -eq 15 ] \
  && grep -q '^# incomplete: error after 15 snapshots: .*f.6.dump: the region is not inside the box' "$TMPD/ser"
ok $? "  15 rows, then the region's error naming f.6.dump"
# a stress that overflows (tests/tools/state.sh's file) as file 6: the
# error of the row writer (exit 3), on the calling thread
printf 'ITEM: FORMAT granum 1\nITEM: TIMESTEP\n0\nITEM: BOX pp pp pp\n0 1e-104\n0 1e-104\n0 1e-104\nITEM: PARTICLES 2 id x y z radius\n1 0 0 0 3e-105\n2 5e-105 0 0 3e-105\nITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 1e100 1e100 1e100\n' > "$TMPD/f.6.dump"
same_as_serial "a stress that overflows in file 6 of 7" "$TMPD/f.*.dump"
[ $rcs -eq 3 ] && [ "$(grep -c '^[0-9]' "$TMPD/ser")" -eq 15 ]; ok $? "  15 rows, then exit 3"
cp "$d/state-random.dump" "$TMPD/f.6.dump"
# --dedup: a contact listed twice in file 3's first snapshot; the note after
# that file's rows
awk 'NR == 75 { $3 = 195 } { print } NR == 76 { print }' "$d/state-random.dump" > "$TMPD/f.3.dump"
same_as_serial "--dedup, a repeat in file 3" --dedup "$TMPD/f.*.dump"
[ $rcs -eq 0 ] && [ "$(awk '/^#.*f.3.dump: 1 repeated contact listings dropped/ { print n } /^[0-9]/ { n++ }' "$TMPD/ser")" = 9 ]
ok $? "  the --dedup note of file 3 after its 9th row"
# HDF5 files (libhdf5 called by one thread at a time)
# (the first two snapshots of state-random.dump without the time of the
# first, as h5md.sh: H5MD keeps the first's periodicity and time fields)
sed '4,5d' "$d/state-random.dump" | awk '/^ITEM: TIMESTEP/ { s++ } s <= 2' > "$TMPD/nt.dump"
for k in 1 2 3 4; do "$GRANUM" convert "$TMPD/nt.dump" -o "$TMPD/h.$k.h5md"; done
"$GRANUM" convert "$TMPD/nt.dump" -o "$TMPD/h.5.h5"
same_as_serial "an H5MD series and an HDF5 file" "$TMPD/h.*"
[ $rcs -eq 0 ] && [ "$(grep -c '^[0-9]' "$TMPD/ser")" -eq 10 ]; ok $? "  10 rows"

run "$GRANUM" state --jobs 0 "$d/state-random.dump"
[ $rc -eq 2 ] && grep -q -- "--jobs: '0' is not a whole number" "$TMPD/err"; ok $? "--jobs 0: usage error"
done_testing
