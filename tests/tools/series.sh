#!/bin/sh
# series.sh -- LAMMPS file series (`dump ... *`: one file per step):
# quoted wildcards expanded in step order, shell-expanded lists, repeated
# --contacts; the pairs matched by the step; every series reads as the
# same run dumped into one file (tests/data/lammps/in.series wrote both
# from one LAMMPS run: series-atoms.STEP.dump.gz, series-pairs.STEP.dump.gz
# and series-all-{atoms,pairs}.dump.gz, steps 0 50 100 150 200).
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
st="state --preset lammps-hooke --only step,N,contacts,C,p,sxx,syy,szz,sxy,sxz,syz --no-header"

"$GRANUM" $st --contacts "$d/series-all-pairs.dump.gz" "$d/series-all-atoms.dump.gz" > "$TMPD/ref" 2>&1
[ "$(cut -f1 "$TMPD/ref" | tr '\n' ' ')" = "0 50 100 150 200 " ]
ok $? "the run in one file: steps 0 50 100 150 200 ($(cut -f1 "$TMPD/ref" | tr '\n' ' '))"
same() { cmp -s "$TMPD/out" "$TMPD/ref"; ok $? "$1"; }

run "$GRANUM" $st --contacts "$d/series-pairs.*.dump.gz" "$d/series-atoms.*.dump.gz"
same "quoted wildcards: the series reads as the single file, in step order (0 50 100, not 0 100 150 200 50)"
# the shell's expansion is alphabetical (0 100 150 200 50): put in step order
run "$GRANUM" $st --contacts "$d/series-pairs.*.dump.gz" "$d"/series-atoms.*.dump.gz
same "shell-expanded atom files with a quoted contact wildcard"
set -- "$d"/series-pairs.*.dump.gz
args=""; for f in "$@"; do args="$args --contacts $f"; done
run "$GRANUM" $st $args "$d"/series-atoms.*.dump.gz
same "matching lists: --contacts repeated, atom files listed"
run "$GRANUM" convert --preset lammps-hooke --contacts "$d/series-pairs.*.dump.gz" "$d/series-atoms.*.dump.gz" -o "$TMPD/series.txt"
ok $rc "granum convert reads the series"
run "$GRANUM" convert --preset lammps-hooke --contacts "$d/series-all-pairs.dump.gz" "$d/series-all-atoms.dump.gz" -o "$TMPD/all.txt"
cmp -s "$TMPD/series.txt" "$TMPD/all.txt"; ok $? "granum convert: the series and the single file convert to the same bytes"
run "$GRANUM" polar fit --preset lammps-hooke --contacts "$d/series-pairs.*.dump.gz" "$d/series-atoms.*.dump.gz"
steps=$(column step "$TMPD/out" | uniq | tr '\n' ' ')
[ $rc -eq 0 ] && [ "$steps" = "0 50 100 150 200 " ]; ok $? "granum polar fit: the steps of the series in order ($steps)"

run sh -c "cd '$TMPD' && '$GRANUM' report --preset lammps-hooke --section state --contacts '$d/series-pairs.*.dump.gz' '$d/series-atoms.*.dump.gz' -o rep"
steps=$(column step "$TMPD/rep/state.tsv" | tr '\n' ' ')
[ $rc -eq 0 ] && [ "$steps" = "0 50 100 150 200 " ]; ok $? "granum report on a series: a state row per step ($steps)"

# a step without its partner: a usage error naming the file and its step
run "$GRANUM" $st --contacts "$d/series-pairs.*.dump.gz" "$d"/series-atoms.[012]*.dump.gz
[ $rc -eq 2 ] && grep -q 'series-pairs.50.dump.gz: no particle file of its step 50' "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "an atom file missing: exit 2, the contact file without partner named, no row ($(head -1 "$TMPD/err"))"
run "$GRANUM" $st --contacts "$d/series-pairs.[01]*.dump.gz" "$d/series-atoms.*.dump.gz"
[ $rc -eq 2 ] && grep -q 'series-atoms.50.dump.gz: no contact file of its step 50' "$TMPD/err"
ok $? "a contact file missing: exit 2, named ($(head -1 "$TMPD/err"))"
# names that say one step, contents another: the reader's one-line error
# naming both files
cp "$d/series-atoms.0.dump.gz" "$TMPD/a.0.dump.gz"; cp "$d/series-atoms.0.dump.gz" "$TMPD/a.50.dump.gz"
cp "$d/series-pairs.0.dump.gz" "$TMPD/p.0.dump.gz"; cp "$d/series-pairs.50.dump.gz" "$TMPD/p.50.dump.gz"
run "$GRANUM" $st --contacts "$TMPD/p.*.dump.gz" "$TMPD/a.*.dump.gz"
[ $rc -eq 1 ] && grep -q 'p.50.dump.gz:1: timestep 50, but the atom dump .*a.50.dump.gz:1 is at timestep 0' "$TMPD/err" \
  && [ "$(wc -l < "$TMPD/err")" -eq 1 ]
ok $? "mismatched timesteps: exit 1, one line naming both files ($(cat "$TMPD/err"))"
run "$GRANUM" state --preset lammps-hooke --only step --contacts "$TMPD/p.*.dump.gz" "$TMPD/a.*.dump.gz"
[ "$(column step "$TMPD/out")" = 0 ] && grep -q '^# incomplete: error after 1 snapshot: .*p.50.dump.gz:1: timestep 50' "$TMPD/out"
ok $? "mismatched timesteps: the row of step 0, then the table says where it stops"
# a wildcard that matches nothing
run "$GRANUM" $st --contacts "$d/series-pairs.*.dump.gz" "$d/nothing.*.dump"
[ $rc -eq 1 ] && grep -q 'nothing.\*.dump: no file matches' "$TMPD/err"; ok $? "a wildcard matching nothing: exit 1, named ($(cat "$TMPD/err"))"
# native files: a quoted wildcard in natural order as well
for s in 0 50 100; do
  "$GRANUM" convert --preset lammps-hooke --contacts "$d/series-pairs.$s.dump.gz" "$d/series-atoms.$s.dump.gz" -o "$TMPD/n.$s.dump"
done
run "$GRANUM" state --only step --no-header "$TMPD/n.*.dump"
[ "$(tr '\n' ' ' < "$TMPD/out")" = "0 50 100 " ]; ok $? "native files by a quoted wildcard: in step order ($(tr '\n' ' ' < "$TMPD/out"))"

# --progress: the fraction read and the time left (the first report comes
# at the first snapshot, then at most twice a second): after the first of 5
# one-snapshot files, 20 %; the last line says done
run "$GRANUM" state --progress --preset lammps-hooke --only step --contacts "$d/series-pairs.*.dump.gz" "$d/series-atoms.*.dump.gz"
tr '\r' '\n' < "$TMPD/err" | grep . > "$TMPD/prog"
head -1 "$TMPD/prog" | grep -q '^granum state: 20% read, [0-9.]* s left, 1 snapshots, step 0 *$' \
  && tail -1 "$TMPD/prog" | grep -q '^granum state: 5 snapshots, done *$'
ok $? "state --progress: 20% read, time left, then done ($(head -1 "$TMPD/prog"))"
run "$GRANUM" convert --progress "$TMPD/all.txt" -o "$TMPD/all.h5"
tail -1 "$(printf '%s' "$TMPD/err")" | tr '\r' '\n' | grep -q 'granum convert: 5 snapshots, done'; ok $? "convert --progress ends with done"
run "$GRANUM" state --progress --only step "$TMPD/all.h5"
tr '\r' '\n' < "$TMPD/err" | grep -q '^granum state: 20% read, .*1 snapshots, step 0'; ok $? "HDF5: the fraction of the snapshots (20% after 1 of 5)"
run sh -c "'$GRANUM' state --progress --only step < '$TMPD/all.txt'"
tr '\r' '\n' < "$TMPD/err" | grep . | head -1 | grep -q '^granum state: 1 snapshots, step 0 *$'; ok $? "stdin: no fraction, the snapshots and the step"

# a per-processor series (dump ... * with %: STEP.PIECE): the quoted
# wildcard before the % is expanded by the steps of piece 0, each step's
# pieces gathered by the % reader into one snapshot.  The pieces are
# tests/data/lammps/hookemp-*.{0,1}.dump.gz (2 MPI ranks, in.hookemp) copied
# as steps 0 and 100; the reference is the % reading of one step.
mkdir "$TMPD/pp"
for s in 0 100; do for k in 0 1; do
  cp "$d/hookemp-atoms.$k.dump.gz" "$TMPD/pp/atoms.$s.$k.dump.gz"
  cp "$d/hookemp-pairs.$k.dump.gz" "$TMPD/pp/pairs.$s.$k.dump.gz"
done; done
"$GRANUM" $st --contacts "$d/hookemp-pairs.%.dump.gz" "$d/hookemp-atoms.%.dump.gz" > "$TMPD/one" 2>/dev/null
cat "$TMPD/one" "$TMPD/one" > "$TMPD/ref"
run "$GRANUM" $st --contacts "$TMPD/pp/pairs.*.%.dump.gz" "$TMPD/pp/atoms.*.%.dump.gz"
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 2 ] && cmp -s "$TMPD/out" "$TMPD/ref"
ok $? "a per-processor series 'atoms.*.%.dump.gz': one snapshot per step, its 2 pieces merged (the % reading of each step)"

done_testing
