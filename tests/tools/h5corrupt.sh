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
# file and the object, in bounded memory.  The generated corpora (when
# /usr/bin/python3 has h5py) of the granum-written file (superblock 0,
# about 850 files) and of its h5py libver='latest' copy (superblock 3,
# about 1100) are checked alike: see corpus() below.
. "$top_srcdir/tests/tools/lib.sh"
cases="$top_srcdir/tests/data/fuzz"
obj() { # the object each case must name
  case $1 in
  *ohdr3536-m1-t3*) echo "snapshot_0000000/particles/id" ;;
  *ohdr16800-m1-t3*) echo "snapshot_0000001/contacts/i" ;;
  *ohdr6184-m3-t8*) echo "/snapshot_0000000/particles/x" ;;
  *ohdr952-hsize*|*fuzz-attr-overflow*|*heap-freelist-loop*) echo "/snapshot_0000000" ;;
  *ohdr96-hsize*|*fuzz-leak-root*|*fuzz-oom-header*|*fuzz-leak-mkroot*|*attr-bitfield*) echo "structure at /" ;;
  *sb-eof-small*) echo "end of file" ;;
  *chunk-short*) echo "/particles/all/id/value" ;;
  *filter-mask*|*pipeline-no-deflate*|*deflate-short*) echo "/granum/contacts/force" ;;
  *fill-size*) echo "/particles/all/id/value" ;;
  *chunk-beyond-max*|*chunk-inflate*) echo "/particles/all/box/edges/value" ;;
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
  [ "$rc" -eq 1 ] && oneline "$TMPD/err" "$b" && [ -n "$o" ] && grep -qF "$o" "$TMPD/err" &&
    [ ! -e "$TMPD/c.dump" ]
  ok $? "$b: exit 1, one line naming the file and $o, no output"
  [ "$rc" -eq 1 ] || diag "$TMPD/err"
  if [ $have_time = 1 ]; then
    # peak RSS in KB, the last line (GNU time writes "Command exited with
    # non-zero status 1" before it); the old reader: 3.6 to 4.2 GB on t3
    last "$TMPD/rss"; rss=$last
    lt "$rss" 262144; ok $? "$b: peak memory $rss KB < 256 MB"
  else
    skip "no GNU time (/usr/bin/time): peak memory not measured"
  fi
done

# attr-bitfield (make fuzz: SEGV in libhdf5's H5T__bit_find under H5Aread):
# the root attribute nsnapshots, an 8-byte integer, with a bit offset of
# 64768
# chunk-short (make fuzz, an H5MD file: heap-buffer-overflow in libhdf5's
# H5VM_memcpyvv under ASan): an unfiltered chunk of 16 bytes stored in 12
# filter-mask (make fuzz, an H5MD file: heap-buffer-overflow in libhdf5's
# H5VM_memcpyvv under H5Dread, ASan): the deflated 69-byte chunk of
# /granum/contacts/force (1024 x 3 doubles) with filter mask 0x6172 (two
# bytes of granum convert's file of state-example.dump), read undeflated
# pipeline-no-deflate (make fuzz, an H5MD file: heap-buffer-overflow in
# libhdf5's H5VM_memcpyvv under H5Dread, ASan): filter-mask's chunk with its
# mask right but the pipeline's filter count 2 made 1 (shuffle only), so the
# 69 deflated bytes are read as shuffled ones of a 24 KB chunk
# deflate-short (made by hand in the same way from the same fuzz corpus
# file: that chunk replaced by zlib's level-4 stream of 100 zero bytes,
# padded to 69 bytes; the same overflow): a deflate stream that inflates to
# less than its chunk -- both refused since the walk inflates every
# filtered chunk (lib/io/hdf5.c unfilter_check)
# fill-size (make fuzz, an H5MD file: heap-buffer-overflow in libhdf5's
# H5P_get_fill_value under H5Pget_fill_value, ASan): the particle ids'
# defined fill value of another size than their 8-byte datatype (the same
# input's second mutation, the chunk address of /granum/contacts/j 2 bytes
# past its deflate stream, set back to it at file offset 42168 since
# unfilter_check refuses such a chunk first: the case still reaches the
# fill value check)
# chunk-beyond-max (make fuzz, an H5MD file: SEGV in libhdf5's
# H5VM_memcpyvv under H5Dread, also in the plain build): the box edges'
# chunk of 256 x 524291 doubles in a dataset of fixed second dimension 3
# (HDF5 allows no chunk beyond a fixed maximum dimension)
# chunk-inflate (made by hand from granum convert's H5MD file of
# state-example.dump, the edges' chunk dimension 256 patched to 2^24): a
# 400 MB chunk stored in 40 deflated bytes, beyond deflate's 1032:1 --
# libhdf5 1.10.8 reads it, but such a chunk is no chunk of its dataset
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

# the generated corpora: each through the reader in one process without a
# crash; every refusal an input error on one line naming the file and, for
# a damaged object header, that object (or one below it: a damaged link
# names its target) -- the map of tests/gen/h5-corrupt.py, from the
# undamaged file's object addresses (h5py); no libhdf5 id left open after
# any file (tests/h5-open-ids); the peak memory of the whole corpus in one
# process (so of each file) < 256 MB (GNU time) and no "out of memory"
# under a 600 MB address-space limit; and every STRIDE-th file through
# granum convert: exit 1, one line naming the file and its object, peak
# memory < 256 MB.  corpus NAME BASE STRIDE
have_ulimit=0
(ulimit -v 600000; "$top_builddir/tests/fuzz-replay" 2>/dev/null; [ $? -eq 2 ]) && have_ulimit=1
corpus() {
  c=$TMPD/corp-$1  # made from $2 by h5-corrupt.py in the one Python below
  n=$(ls "$c" | wc -l)
  [ "$n" -gt 500 ] && [ "$(wc -l < "$c.obj")" -gt 300 ]
  ok $? "$1: corpus generated ($n files, $(wc -l < "$c.obj") of them with an object header damaged)"
  TMPDIR=$TMPD "$top_builddir/tests/fuzz-replay" hdf5 "$c"/*.h5 >"$TMPD/replay" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] && [ "$(grep -c '^ok ' "$TMPD/replay")" -eq "$n" ]
  ok $? "$1: every corrupted file through the reader without a crash (exit $rc)"
  # the messages of every file, as granum convert would print them, read
  # in one process (fuzz-replay hdf5-messages: the reader on the file
  # itself, its gn_errctx formatted as the tools print it): each refusal
  # an input error (exit 1 in the tools: GN_EIO, GN_EFORMAT, GN_ENOMEM,
  # GN_ENOTSUP) on one line naming the file.  One reading gives the
  # messages, the peak memory (GNU time) and the run under the 600 MB
  # address-space limit below (no file asks for more: the same messages
  # as without the limit), where ulimit works
  tm=
  [ $have_time = 1 ] && tm="/usr/bin/time -f %M -o $TMPD/rss"
  if [ $have_ulimit = 1 ]; then
    (ulimit -v 600000; TMPDIR=$TMPD exec $tm "$top_builddir/tests/fuzz-replay" hdf5-messages "$c"/*.h5) >"$c.msgs" 2>&1
  else
    TMPDIR=$TMPD $tm "$top_builddir/tests/fuzz-replay" hdf5-messages "$c"/*.h5 >"$c.msgs" 2>&1
  fi
  msgs_rc=$?
  bad=$(awk -F '\t' -v n="$n" '
    { f = $1; sub(/.*\//, "", f) }
    NF != 3 || ($2 != 1 && ($2 !~ /^-(3|4|5|11)$/ || index($3, f) == 0)) {
      bad++; if (bad <= 5) print "# " $0 > "/dev/stderr" }
    END { if (NR != n) bad++; print bad + 0 }' "$c.msgs")
  [ "$bad" -eq 0 ]; ok $? "$1: every refusal an input error, one line naming the file ($bad otherwise)"
  bad=$(awk -F '\t' '
    NR == FNR { obj[$1] = $2; next }
    { f = $1; sub(/.*\//, "", f); sub(/\.h5$/, "", f) }
    (f in obj) && $2 != 1 { k++; o = obj[f]
      if (o != "/" && index($3, o) == 0) {
        bad++; if (bad <= 5) print "# " f " must name " o ": " $3 > "/dev/stderr" } }
    END { print (k > 300 ? bad + 0 : "none") }' "$c.obj" "$c.msgs")
  [ "$bad" = 0 ]; ok $? "$1: every refusal of a damaged object header names that object ($bad otherwise)"
  if [ $have_time = 1 ]; then
    last "$TMPD/rss"; rss=$last
    lt "$rss" 262144; ok $? "$1: peak memory over the whole corpus in one process $rss KB < 256 MB"
  else
    skip "no GNU time (/usr/bin/time): peak memory not measured"
  fi
  if [ $have_ulimit = 1 ]; then
    rc=$msgs_rc
    k=$(awk -F '\t' '$2 == -3' "$c.msgs" | wc -l)
    [ "$rc" -eq 0 ] && [ "$(wc -l < "$c.msgs")" -eq "$n" ] && [ "$k" -eq 0 ]
    ok $? "$1: under a 600 MB address-space limit no file asks for more (exit $rc, $k out of memory)"
  else
    skip "the binary does not run under ulimit -v (a sanitizer build)"
  fi
  "$top_builddir/tests/h5-open-ids" "$c"/*.h5 >"$TMPD/ids" 2>&1
  rc=$?
  k=$(awk -F '\t' 'NF == 3 && $3 == 0' "$TMPD/ids" | wc -l)
  [ "$rc" -eq 0 ] && [ "$k" -eq "$n" ]
  ok $? "$1: no libhdf5 id left open after any file ($k of $n files, exit $rc)"
  [ "$rc" -eq 0 ] || awk -F '\t' '$3 != 0' "$TMPD/ids" | head -n 5 | diag
  # through granum convert itself on every STRIDE-th file (a process each;
  # the files and the objects they must name listed by one awk, the peak
  # memories checked by one numcheck after the loop)
  bad=0 rsslist=
  ls "$c"/*.h5 | awk -F '\t' -v s="$3" -v objs="$c.obj" '
    BEGIN { while ((getline l < objs) > 0) { split(l, a, "\t"); if (a[2] != "/") obj[a[1]] = a[2] } }
    NR % s == 1 { f = $0; sub(/.*\//, "", f); sub(/\.h5$/, "", f); print $0 "\t" obj[f] }' >"$TMPD/stride"
  while IFS='	' read -r f o <&3; do
    b=${f##*/}
    if [ $have_time = 1 ]; then
      /usr/bin/time -f %M -o "$TMPD/rss" "$GRANUM" convert "$f" >/dev/null 2>"$TMPD/err"
      rc=$?
      last "$TMPD/rss"; rss=$last # its last line (lib.sh)
      rsslist="$rsslist $rss 262144"
    else
      "$GRANUM" convert "$f" >/dev/null 2>"$TMPD/err"
      rc=$?
      rss=0
    fi
    if [ "$rc" -ne 0 ] && { [ "$rc" -ne 1 ] || ! oneline "$TMPD/err" "$b" ||
         { [ -n "$o" ] && ! grep -qF "$o" "$TMPD/err"; }; }; then
      bad=$((bad + 1))
      [ $bad -le 5 ] && echo "# $b: exit $rc, $rss KB${o:+, must name $o}: $(cat "$TMPD/err")"
    fi
  done 3<"$TMPD/stride"
  if [ -n "$rsslist" ] && ! lt $rsslist 2>"$TMPD/err"; then
    bad=$((bad + 1)); echo "# peak memory: $(cat "$TMPD/err")"
  fi
  [ $bad -eq 0 ]; ok $? "$1: granum convert on 1 file in $3: each refusal exit 1, one line naming the file and its object, < 256 MB ($bad otherwise)"
}
# the Python steps in one interpreter (tests/gen/pyrun.py: h5py imported
# once, not four times): whether h5py is there, the v0 corpus, the copies of
# superblock 3 (v3.h5, and dense.h5 with 9 more links) and their corpus
"$GRANUM" convert -o "$TMPD/base.h5" "$top_srcdir/tests/data/state-example.dump"
printf 'import h5py\n' > "$TMPD/probe.py"
# superblock 3, object headers 2, compact new-style groups (h5py
# libver='latest'; issue 9: these went to libhdf5 unwalked)
cat > "$TMPD/v3.py" <<'PY'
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
/usr/bin/python3 "$top_srcdir/tests/gen/pyrun.py" "$TMPD/probe.out" "$TMPD/probe.py" :: \
  "$TMPD/gen-v0" "$top_srcdir/tests/gen/h5-corrupt.py" "$TMPD/base.h5" "$TMPD/corp-v0" "$TMPD/corp-v0.obj" :: \
  "$TMPD/v3.out" "$TMPD/v3.py" "$TMPD/base.h5" "$TMPD/v3.h5" "$TMPD/dense.h5" :: \
  "$TMPD/gen-v3" "$top_srcdir/tests/gen/h5-corrupt.py" "$TMPD/v3.h5" "$TMPD/corp-v3" "$TMPD/corp-v3.obj" \
  > "$TMPD/py.status" 2> "$TMPD/py.err"
if grep -q "^$TMPD/probe.out	0\$" "$TMPD/py.status"; then
  corpus v0 "$TMPD/base.h5" 32
  # the valid superblock-3 file reads as the granum-written one; its
  # corruptions (with the checksum kept and made right again) as above
  "$GRANUM" state --no-header "$TMPD/base.h5" >"$TMPD/s0"
  run "$GRANUM" state --no-header "$TMPD/v3.h5"
  [ "$rc" -eq 0 ] && [ "$(head -c 9 "$TMPD/v3.h5" | tail -c 1 | od -An -tu1 | tr -d ' ')" = 3 ] &&
    cmp -s "$TMPD/out" "$TMPD/s0"
  ok $? "superblock 3 (h5py libver='latest'): walked, the same rows as the granum-written file"
  # (refused by name before issue 15's walk of dense storage)
  run "$GRANUM" state --no-header "$TMPD/dense.h5"
  [ "$rc" -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/s0"
  ok $? "a group with 9 more links (dense storage, a fractal heap): walked, the same rows as the granum-written file ($rc)"
  [ "$rc" -eq 0 ] || diag "$TMPD/err"
  corpus v3 "$TMPD/v3.h5" 32
else
  for k in $(seq 18); do skip "/usr/bin/python3 without h5py: the corpora are not generated"; done
fi
done_testing
