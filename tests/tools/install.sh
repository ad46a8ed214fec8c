#!/bin/sh
# install.sh -- what make install writes besides the programs (Makefile.am's
# install/data part), installed under a DESTDIR with its own directories:
# the YADE exporter's usage comment names the directory it is installed in
# (install-data-hook), and granum.pc says where the data are.
. "$top_srcdir/tests/tools/lib.sh"
(unset MAKEFLAGS MFLAGS MAKELEVEL; ${MAKE:-make} -s -C "$top_builddir" install-data \
  DESTDIR="$TMPD/inst" yadedir=/opt/x/yade) > "$TMPD/inst.log" 2>&1
ok $? "make install-data DESTDIR=... yadedir=/opt/x/yade"
diag "$TMPD/inst.log"
f="$TMPD/inst/opt/x/yade/granum_export.py"
grep -q 'sys.path.append("/opt/x/yade")' "$f" && grep -q 'yade -n -x /opt/x/yade/granum_export.py' "$f" \
  && ! grep -q /usr/local "$f"
ok $? "the installed YADE exporter's usage names /opt/x/yade, not /usr/local"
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
done_testing
