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
  *ohdr96-hsize*|*fuzz-leak-root*|*fuzz-oom-header*|*fuzz-leak-mkroot*) echo "structure at /" ;;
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
  [ "$rc" -eq 1 ] && oneline "$TMPD/err" "$b" && grep -qF "$o" "$TMPD/err" && [ ! -e "$TMPD/c.dump" ]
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
# corpus SRC DIR WHAT: the corruptions of SRC (tests/gen/h5-corrupt.py) in
# DIR, more than 500, each through the reader without a crash
# (fuzz-replay hdf5); the messages of every file, as granum convert would
# print them, read in one process (fuzz-replay hdf5-messages: the reader on
# the file itself, its gn_errctx formatted as the tools print it), each
# refusal an input error (exit 1 in the tools: GN_EIO, GN_EFORMAT,
# GN_ENOMEM, GN_ENOTSUP) on one line naming the file; and granum convert
# itself on every 32nd file (a process each): exit 1, one line naming the
# file.  4 tests.
corpus() {
  /usr/bin/python3 "$top_srcdir/tests/gen/h5-corrupt.py" "$1" "$2" >"$TMPD/gen" 2>&1
  n=$(ls "$2" | wc -l)
  [ "$n" -gt 500 ]; ok $? "$3 corpus generated ($n files)"
  TMPDIR=$TMPD "$top_builddir/tests/fuzz-replay" hdf5 "$2"/*.h5 >"$TMPD/replay" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] && [ "$(grep -c '^ok ' "$TMPD/replay")" -eq "$n" ]
  ok $? "$3: every corrupted file through the reader without a crash (exit $rc)"
  TMPDIR=$TMPD "$top_builddir/tests/fuzz-replay" hdf5-messages "$2"/*.h5 >"$TMPD/msgs" 2>&1
  bad=$(awk -F '\t' -v n="$n" '
    { f = $1; sub(/.*\//, "", f) }
    NF != 3 || ($2 != 1 && ($2 !~ /^-(3|4|5|11)$/ || index($3, f) == 0)) {
      bad++; if (bad <= 5) print "# " $0 > "/dev/stderr" }
    END { if (NR != n) bad++; print bad + 0 }' "$TMPD/msgs")
  [ "$bad" -eq 0 ]; ok $? "$3: every refusal an input error, one line naming the file ($bad otherwise)"
  bad=0
  for f in $(ls "$2"/*.h5 | awk 'NR % 32 == 1'); do
    "$GRANUM" convert "$f" >/dev/null 2>"$TMPD/err"
    rc=$?
    if [ "$rc" -ne 0 ] && { [ "$rc" -ne 1 ] || ! oneline "$TMPD/err" "${f##*/}"; }; then
      bad=$((bad + 1))
      [ $bad -le 5 ] && echo "# ${f##*/}: exit $rc: $(cat "$TMPD/err")"
    fi
  done
  [ $bad -eq 0 ]; ok $? "$3: granum convert on every 32nd file: each refusal exit 1, one line naming the file ($bad otherwise)"
}
if /usr/bin/python3 -c 'import h5py' 2>/dev/null; then
  "$GRANUM" convert -o "$TMPD/base.h5" "$top_srcdir/tests/data/state-example.dump"
  corpus "$TMPD/base.h5" "$TMPD/corp" "superblock 0"
  # superblock 3, object headers 2, compact new-style groups (h5py
  # libver='latest'; issue 9: these went to libhdf5 unwalked): the valid
  # file reads as the granum-written one; its corruptions (with the
  # checksum kept and made right again) never crash the reader, and each
  # refusal is exit 1 naming the file
  /usr/bin/python3 - "$TMPD/base.h5" "$TMPD/v3.h5" "$TMPD/dense.h5" <<'PY'
import sys, h5py
src = h5py.File(sys.argv[1], 'r')
def copy(out, extra):
    f = h5py.File(out, 'w', libver='latest')
    for k, v in src.attrs.items():
        f.attrs[k] = v
    def cp(name, obj):
        if isinstance(obj, h5py.Group):
            g = f.require_group(name)
            for k, v in obj.attrs.items():
                g.attrs[k] = v
        else:
            d = f.create_dataset(name, data=obj[()])
            for k, v in obj.attrs.items():
                d.attrs[k] = v
    src.visititems(cp)
    for k in range(extra):  # more links than the compact limit (8)
        f.create_group('snapshot_0000000/extra%d' % k)
    f.close()
copy(sys.argv[2], 0)
copy(sys.argv[3], 9)
PY
  "$GRANUM" state --no-header "$TMPD/base.h5" >"$TMPD/s0"
  run "$GRANUM" state --no-header "$TMPD/v3.h5"
  [ "$rc" -eq 0 ] && [ "$(head -c 9 "$TMPD/v3.h5" | tail -c 1 | od -An -tu1 | tr -d ' ')" = 3 ] &&
    cmp -s "$TMPD/out" "$TMPD/s0"
  ok $? "superblock 3 (h5py libver='latest'): walked, the same rows as the granum-written file"
  run "$GRANUM" state "$TMPD/dense.h5"
  [ "$rc" -eq 1 ] && grep -q "dense.h5: damaged HDF5 structure at /snapshot_0000000: a group with dense link storage" "$TMPD/err"
  ok $? "a group with 9 more links (dense storage, a fractal heap): refused, named ($(cat "$TMPD/err"))"
  corpus "$TMPD/v3.h5" "$TMPD/corp3" "superblock 3"
else
  for k in 1 2 3 4 5 6 7 8 9 10; do skip "/usr/bin/python3 without h5py: the corpus is not generated"; done
fi
done_testing
