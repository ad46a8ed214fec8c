#!/bin/sh
# h5corrupt.sh -- damaged HDF5 dumps (issue 9).  The cases of
# tests/data/fuzz/hdf5-* come from the structured corruptions of
# tests/gen/h5-corrupt.py (a field that drives libhdf5's reads set past the
# end of the file, to zero or huge) of the HDF5 conversion of
# tests/data/state-example.dump, chosen because the reader before 7d1900d
# (4334e82) failed on them: *-t3-size-huge (a datatype of 4 GB) took 13 to
# 23 s and 3.6 to 4.2 GB before its exit 1; *-hsize-huge, *-t8-class-2,
# sb-eof-small and fuzz-leak-root (found by make fuzz) leaked inside
# libhdf5 (LeakSanitizer), as the reader of 7d1900d still did -- the
# object headers, groups, heaps and B-trees are now walked by hand before
# libhdf5 opens the file.  Each must give exit 1 with one line naming the
# file and the object, in bounded memory; the whole generated corpus
# (about 850 files, when /usr/bin/python3 has h5py) runs through the
# reader without a crash, every refusal an input error on one line naming
# the file (in one process; every 32nd file through granum convert).
. "$top_srcdir/tests/tools/lib.sh"
cases="$top_srcdir/tests/data/fuzz"
obj() { # the object each case must name
  case $1 in
  *ohdr3536-m1-t3*) echo "snapshot_0000000/particles/id" ;;
  *ohdr16800-m1-t3*) echo "snapshot_0000001/contacts/i" ;;
  *ohdr6184-m3-t8*) echo "/snapshot_0000000/particles/x" ;;
  *ohdr952-hsize*) echo "/snapshot_0000000" ;;
  *ohdr96-hsize*|*fuzz-leak-root*|*fuzz-oom-header*) echo "structure at /" ;;
  *sb-eof-small*) echo "end of file" ;;
  esac
}
have_time=0
[ -x /usr/bin/time ] && /usr/bin/time -f %M true >/dev/null 2>&1 && have_time=1
for f in "$cases"/hdf5-*.h5; do
  b=${f##*/}
  rm -f "$TMPD/c.dump"
  if [ $have_time = 1 ]; then
    /usr/bin/time -f '%M' -o "$TMPD/rss" "$GRANUM" convert -o "$TMPD/c.dump" "$f" >"$TMPD/out" 2>"$TMPD/err"
    rc=$?
  else
    run "$GRANUM" convert -o "$TMPD/c.dump" "$f"
  fi
  o=$(obj "$b")
  [ "$rc" -eq 1 ] && [ "$(wc -l < "$TMPD/err")" -eq 1 ] && grep -q "$b" "$TMPD/err" &&
    grep -qF "$o" "$TMPD/err" && [ ! -e "$TMPD/c.dump" ]
  ok $? "$b: exit 1, one line naming the file and $o, no output"
  [ "$rc" -eq 1 ] || diag "$TMPD/err"
  if [ $have_time = 1 ]; then
    # peak RSS in KB, the last line (GNU time writes "Command exited with
    # non-zero status 1" before it); the old reader: 3.6 to 4.2 GB on t3
    rss=$(tail -n 1 "$TMPD/rss")
    lt "$rss" 262144; ok $? "$b: peak memory $rss KB < 256 MB"
  else
    skip "no GNU time (/usr/bin/time): peak memory not measured"
  fi
done

# fuzz-oom-header (make fuzz: malloc(4294967295)): an object header of
# 4 GB in a 23 KB file was allocated before it was checked against the
# file; under a 600 MB address-space limit that was "out of memory"
if (ulimit -v 600000; "$GRANUM" --version) >/dev/null 2>&1; then
  (ulimit -v 600000; exec "$GRANUM" convert "$cases/hdf5-fuzz-oom-header.h5") >"$TMPD/out" 2>"$TMPD/err"
  rc=$?
  [ "$rc" -eq 1 ] && grep -q "beyond the end of the file" "$TMPD/err"
  ok $? "a 4 GB object header in 23 KB: checked against the file, not allocated (exit $rc)"
else
  skip "the binary does not run under ulimit -v (a sanitizer build)"
fi

# the generated corpus
if /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  "$GRANUM" convert -o "$TMPD/base.h5" "$top_srcdir/tests/data/state-example.dump"
  /usr/bin/python3 "$top_srcdir/tests/gen/h5-corrupt.py" "$TMPD/base.h5" "$TMPD/corp" >"$TMPD/gen" 2>&1
  n=$(ls "$TMPD/corp" | wc -l)
  [ "$n" -gt 500 ]; ok $? "corpus generated ($n files)"
  TMPDIR=$TMPD "$top_builddir/tests/fuzz-replay" hdf5 "$TMPD"/corp/*.h5 >"$TMPD/replay" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] && [ "$(grep -c '^ok ' "$TMPD/replay")" -eq "$n" ]
  ok $? "every corrupted file through the reader without a crash (exit $rc)"
  # the messages of every file, as granum convert would print them, read
  # in one process (fuzz-replay hdf5-messages: the reader on the file
  # itself, its gn_errctx formatted as the tools print it): each refusal
  # an input error (exit 1 in the tools: GN_EIO, GN_EFORMAT, GN_ENOMEM,
  # GN_ENOTSUP) on one line naming the file
  TMPDIR=$TMPD "$top_builddir/tests/fuzz-replay" hdf5-messages "$TMPD"/corp/*.h5 >"$TMPD/msgs" 2>&1
  bad=$(awk -F '\t' -v n="$n" '
    { f = $1; sub(/.*\//, "", f) }
    NF != 3 || ($2 != 1 && ($2 !~ /^-(3|4|5|11)$/ || index($3, f) == 0)) {
      bad++; if (bad <= 5) print "# " $0 > "/dev/stderr" }
    END { if (NR != n) bad++; print bad + 0 }' "$TMPD/msgs")
  [ "$bad" -eq 0 ]; ok $? "every refusal in the corpus: an input error, one line naming the file ($bad otherwise)"
  # and through granum convert itself on every 32nd file (a process each):
  # exit 1, one line naming the file
  bad=0
  for f in $(ls "$TMPD"/corp/*.h5 | awk 'NR % 32 == 1'); do
    "$GRANUM" convert "$f" >/dev/null 2>"$TMPD/err"
    rc=$?
    if [ "$rc" -ne 0 ] && { [ "$rc" -ne 1 ] || [ "$(wc -l < "$TMPD/err")" -ne 1 ] ||
         ! grep -q "${f##*/}" "$TMPD/err"; }; then
      bad=$((bad + 1))
      [ $bad -le 5 ] && echo "# ${f##*/}: exit $rc: $(cat "$TMPD/err")"
    fi
  done
  [ $bad -eq 0 ]; ok $? "granum convert on every 32nd file: each refusal exit 1, one line naming the file ($bad otherwise)"
else
  for k in 1 2 3 4; do skip "/usr/bin/python3 without h5py: the corpus is not generated"; done
fi
done_testing
