#!/bin/sh
# fulldisk.sh -- outputs on a full disk (issue 9): granum convert -o out.h5
# used to fail to write and then segfault (exit 139) in libhdf5's exit
# clean-up.  Every writer must end with exit 1, a one-line error naming the
# output, no file under the name and no temporary file left.  Two ways to
# fill the disk: a 16 KiB tmpfs mounted in the test (needs the right to
# mount: skipped with a message otherwise) and a file size limit (ulimit -f
# with SIGXFSZ ignored: write() then fails with EFBIG), which needs nothing.
. "$top_srcdir/tests/tools/lib.sh"
mnt=$TMPD/mnt
mkdir -p "$mnt"
trap 'umount "$mnt" 2>/dev/null; rm -rf "$TMPD"' EXIT
d="$top_srcdir/tests/data/lammps"
# a dump of some 20 KB: more than the limits below
"$GRANUM" convert --preset lammps-hooke "$d/hooke-atoms.dump.gz" \
  --contacts "$d/hooke-pairs.dump.gz" -o "$TMPD/big.dump"
[ "$(wc -c < "$TMPD/big.dump")" -gt 16384 ]; ok $? "the input dump is larger than 16 KiB"

check() { # check WHAT DIR NAME: exit 1, one line naming NAME, nothing left in DIR
  [ "$rc" -eq 1 ] && [ "$(wc -l < "$TMPD/err")" -eq 1 ] && grep -q "$3" "$TMPD/err" &&
    [ -z "$(ls "$2" | grep -v '^fill$' | grep -v '^big.dump$' | grep "^$3")" ]
  ok $? "$1: exit $rc (1), one line naming $3, no file or temporary file left"
  [ "$rc" -eq 1 ] || diag "$TMPD/err"
}

# 1. a file size limit (8 blocks of 512 or 1024 bytes); SIGXFSZ ignored
lim() { # lim OUT CMD...: run CMD with the limit, rc and err as run() keeps them
  (trap '' XFSZ; ulimit -f 8; exec "$@") >"$TMPD/out" 2>"$TMPD/err"
  rc=$?
}
lim "$GRANUM" convert -o "$TMPD/lim.h5" "$TMPD/big.dump"
check "convert -o lim.h5 beyond ulimit -f" "$TMPD" lim.h5
lim "$GRANUM" convert -o "$TMPD/lim.dump" "$TMPD/big.dump"
check "convert -o lim.dump (native) beyond ulimit -f" "$TMPD" lim.dump
lim "$GRANUM" jam -q nuc --w 1:2000:0.01 -o "$TMPD/lim.tsv"
check "jam -o lim.tsv (200,000 rows) beyond ulimit -f" "$TMPD" lim.tsv

# 2. a full tmpfs (root with CAP_SYS_ADMIN, e.g. CI's container)
if mount -t tmpfs -o size=16k tmpfs "$mnt" 2>/dev/null; then
  run "$GRANUM" convert -o "$mnt/out.h5" "$TMPD/big.dump"
  check "convert -o out.h5 on a 16 KiB tmpfs" "$mnt" out.h5
  run "$GRANUM" convert -o "$mnt/out.dump" "$TMPD/big.dump"
  check "convert -o out.dump on a 16 KiB tmpfs" "$mnt" out.dump
  # full before the first byte: the HDF5 file cannot even be created
  head -c 65536 /dev/zero > "$mnt/fill" 2>/dev/null
  run "$GRANUM" convert -o "$mnt/full.h5" "$TMPD/big.dump"
  check "convert -o full.h5 on a full tmpfs" "$mnt" full.h5
  run "$GRANUM" jam -q nuc -o "$mnt/full.tsv"
  check "jam -o full.tsv on a full tmpfs" "$mnt" full.tsv
  umount "$mnt"
else
  for k in 1 2 3 4; do skip "cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN)"; done
fi
done_testing
