#!/bin/sh
# install.sh -- what make install writes besides the programs (Makefile.am's
# install/data part), installed under a DESTDIR with its own directories:
# the YADE exporter's usage comment names the directory it is installed in
# (install-data-hook), granum.pc says where the data are, and the inputs of
# the man pages' examples are installed (examples.sh runs the examples in a
# copy of them).  The YADE directory has a & and a | (sed's replacement
# and delimiter characters), which the hook escapes.
. "$top_srcdir/tests/tools/lib.sh"
(unset MAKEFLAGS MFLAGS MAKELEVEL; ${MAKE:-make} -s -C "$top_builddir" install-data \
  DESTDIR="$TMPD/inst" yadedir='/opt/x&y|z/yade' gnexamplesdir=/opt/x/examples) > "$TMPD/inst.log" 2>&1
ok $? "make install-data DESTDIR=... yadedir='/opt/x&y|z/yade' gnexamplesdir=/opt/x/examples"
diag "$TMPD/inst.log"
f="$TMPD/inst/opt/x&y|z/yade/granum_export.py"
grep -q -F 'sys.path.append("/opt/x&y|z/yade")' "$f" && grep -q -F 'yade -n -x /opt/x&y|z/yade/granum_export.py' "$f" \
  && ! grep -q /usr/local "$f"
ok $? "the installed YADE exporter's usage names /opt/x&y|z/yade, not /usr/local"
# granum.pc (of the build tree) says where the data go
for v in pkgdatadir:granum examplesdir:granum/examples yadedir:granum/yade; do
  if command -v pkg-config > /dev/null 2>&1; then
    val=$(PKG_CONFIG_PATH="$top_builddir" pkg-config --variable="${v%%:*}" granum)
    case $val in /*/share/${v#*:}) true ;; *) false ;; esac
    ok $? "pkg-config --variable=${v%%:*} granum: '$val' (.../share/${v#*:})"
  else
    skip "pkg-config not installed"
  fi
done
# every file a man page's example reads is installed: the words of the
# pages' "$ " lines in EXAMPLES that name a file of the source tree's
# tests/data or share (the pages name them without a directory)
for page in "$top_srcdir"/man/*.1 "$top_srcdir"/man/libgranum.3; do
  awk '/^\.SH/ { on = ($0 ~ /EXAMPLES/) } on && /^\$ / { gsub(/\\-/, "-"); print }' "$page"
done | tr ' |<>;()' '\n' | sed -n 's/^\([A-Za-z0-9_.%-]*\.\(dump\|dump\.gz\|tsv\)\)$/\1/p' | sort -u > "$TMPD/named"
n=0
while read -r name; do
  src=$(cd "$top_srcdir" && find tests/data share -name "$(echo "$name" | sed 's/%/0/')" | head -n 1)
  [ -n "$src" ] || continue # made by an earlier example (state.tsv, ...)
  n=$((n + 1))
  [ -f "$TMPD/inst/opt/x/examples/$(echo "$name" | sed 's/%/0/')" ]
  ok $? "an example's input $name ($src) is installed in PKGDATADIR/examples"
done < "$TMPD/named"
[ "$n" -ge 10 ]; ok $? "the pages' examples read $n files of the source tree"
done_testing
