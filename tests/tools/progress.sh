#!/bin/sh
# progress.sh -- the progress line of the commands that read dumps (issue
# 15, Progress: state, convert, cg, polar; report and dem have theirs in
# report.sh and dem.sh), with --progress and standard error a file: the
# first snapshot's line ("N% read, ... 1 snapshots, step S" for a file,
# "1 snapshots, step S" for a pipe), the closing "K snapshots, done", and
# standard output the bytes of the same run without --progress.  The
# references: the steps and the number of snapshots of the input
# (tests/data/state-example.dump: steps 0 and 100, two snapshots).
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data"
rnd="$d/state-example.dump"
steps=$(awk '/^ITEM: TIMESTEP/ { getline; printf "%s ", $1 }' "$rnd")
[ "$steps" = "0 100 " ]; ok $? "the input: steps 0 100"

# check 'CMD [MODE]' ARGS...: the lines of --progress on a file and on a pipe
check() {
  words=$1; cmd=${1%% *}; shift
  run "$GRANUM" $words "$@" "$rnd"
  grep -v '^# command:' "$TMPD/out" > "$TMPD/plain"; rc0=$rc
  run "$GRANUM" $words --progress "$@" "$rnd"
  tr '\r' '\n' < "$TMPD/err" | sed 's/ *$//' | awk 'NF' > "$TMPD/lines"
  first=$(head -1 "$TMPD/lines"); last=$(tail -1 "$TMPD/lines")
  pct=$(echo "$first" | sed -n "s/^granum $cmd: \([0-9]*\)% read.*, 1 snapshots, step 0\$/\1/p")
  [ $rc -eq 0 ] && [ $rc0 -eq 0 ] && [ -n "$pct" ] && [ "$pct" -le 100 ] \
    && [ "$last" = "granum $cmd: 2 snapshots, done" ] && grep -v '^# command:' "$TMPD/out" | cmp -s - "$TMPD/plain"
  ok $? "$cmd --progress, a file: '$first' ... '$last', stdout unchanged (but its '# command:' line)"
  run sh -c "cat '$rnd' | '$GRANUM' $words --progress $* -"
  tr '\r' '\n' < "$TMPD/err" | sed 's/ *$//' | awk 'NF' > "$TMPD/lines"
  first=$(head -1 "$TMPD/lines"); last=$(tail -1 "$TMPD/lines")
  [ $rc -eq 0 ] && [ "$first" = "granum $cmd: 1 snapshots, step 0" ] \
    && [ "$last" = "granum $cmd: 2 snapshots, done" ]
  ok $? "$cmd --progress, a pipe: '$first' ... '$last'"
  run "$GRANUM" $words "$@" "$rnd"
  [ ! -s "$TMPD/err" ]; ok $? "$cmd without --progress, stderr not a terminal: no progress line"
}
check state --only step,C
check convert
check cg --kernel heaviside --profile z:2
check "polar rose" --bins 4

# --jobs 2 on a file series (a reader per thread): the files' fraction
for k in 1 2 3; do cp "$rnd" "$TMPD/s.$k.dump"; done
run "$GRANUM" state --progress --jobs 2 --only step "$TMPD/s.*.dump"
tr '\r' '\n' < "$TMPD/err" | sed 's/ *$//' | awk 'NF' > "$TMPD/lines"
first=$(head -1 "$TMPD/lines"); last=$(tail -1 "$TMPD/lines")
pct=$(echo "$first" | sed -n 's/^granum state: \([0-9]*\)% read.*, 1 snapshots, step 0$/\1/p')
[ $rc -eq 0 ] && [ -n "$pct" ] && [ "$pct" -le 34 ] && [ "$last" = "granum state: 6 snapshots, done" ]
ok $? "state --jobs 2 on a series of 3 files: '$first' (at most a third read) ... '$last'"
done_testing
