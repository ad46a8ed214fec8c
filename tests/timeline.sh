#!/bin/sh
# timeline.sh DRIVER ARGS... -- runs a test's log driver and appends
# one line to $GN_TIMELINE (default ./timeline.txt):
#   TEST-NAME START END USER SYS
# START and END in seconds since the epoch (date +%s.%N), USER and SYS the
# CPU seconds of the driver and everything it waited for.  For the
# critical path of make -jN check (see Makefile.am):
#   make -j2 check GN_TIMELINE=$PWD/timeline.txt
#   sort -k2 -n timeline.txt
name=
prev=
for a; do
  [ "$prev" = --test-name ] && name=$a
  prev=$a
done
out=${GN_TIMELINE:-timeline.txt}
s=$(date +%s.%N)
"$@"
rc=$?
e=$(date +%s.%N)
times >"$out.$$"
# times' second line: the children's user and system time, "0m1.234s 0m0.567s"
{ read -r _ && read -r cu cs; } <"$out.$$"
rm -f "$out.$$"
to_s() { m=${1%%m*}; r=${1#*m}; echo "$m ${r%s}" | awk '{ printf "%.3f", $1 * 60 + $2 }'; }
echo "$name $s $e $(to_s "$cu") $(to_s "$cs")" >>"$out"
exit $rc
