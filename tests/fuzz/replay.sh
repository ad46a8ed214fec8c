#!/bin/sh
# tests/fuzz/replay.sh -- make check: every regression case the fuzz
# harnesses found (tests/data/fuzz/NAME-WHAT, NAME the harness of
# tests/fuzz/fuzz.c) run once through that harness, built without libFuzzer
# as tests/fuzz-replay.  A case passes when the harness returns (the input
# refused or read); a crash, an abort (a round trip that changed a
# snapshot) or, in the sanitizer build, a sanitizer report fails it.
. "$top_srcdir/tests/tools/lib.sh"
replay=$top_builddir/tests/fuzz-replay
n=0
for f in "$top_srcdir"/tests/data/fuzz/*-*; do
  [ -f "$f" ] || continue
  base=${f##*/}
  name=${base%%-*}
  TMPDIR=$TMPD run "$replay" "$name" "$f"
  [ "$rc" = 0 ] && grep -q "^ok " "$TMPD/out"
  ok $? "fuzz case $base through the $name harness (exit $rc)"
  [ "$rc" = 0 ] || diag "$TMPD/err"
  n=$((n + 1))
done
[ "$n" -gt 0 ]
ok $? "regression cases found in tests/data/fuzz ($n)"
done_testing
