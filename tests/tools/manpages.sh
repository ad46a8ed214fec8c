#!/bin/sh
# manpages.sh -- every subcommand has a man page that documents every long
# option of its --help, renders without groff warnings, and has the sections
# NAME SYNOPSIS DESCRIPTION OPTIONS OUTPUT EXIT STATUS EXAMPLES SEE ALSO.
. "$top_srcdir/tests/tools/lib.sh"
man="$top_srcdir/man"

for page in "$man/granum.1" "$man/libgranum.3"; do
  [ -f "$page" ]; ok $? "$(basename "$page") exists"
done

for cmd in $("$GRANUM" --help | awk '/^Commands:/ {on=1; next} on && NF==0 {exit} on {print $1}'); do
  page="$man/granum-$cmd.1"
  [ -f "$page" ]; ok $? "granum-$cmd.1 exists"
  [ -f "$page" ] || continue
  missing=""
  for opt in $("$GRANUM" "$cmd" --help | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u); do
    # man pages write options as \-\-name or \fB\-\-name
    esc=$(printf '%s' "$opt" | sed 's/-/\\\\-/g')
    grep -q -- "$esc" "$page" || grep -q -- "$opt" "$page" || missing="$missing $opt"
  done
  [ -z "$missing" ]; ok $? "granum-$cmd.1 documents every option of --help"
  [ -z "$missing" ] || echo "# missing:$missing"
  for sec in NAME SYNOPSIS DESCRIPTION OPTIONS OUTPUT "EXIT STATUS" EXAMPLES "SEE ALSO"; do
    grep -q "^\.SH \"*$sec" "$page"; ok $? "granum-$cmd.1 has section $sec"
  done
  if command -v groff >/dev/null 2>&1; then
    w=$(groff -man -ww -z "$page" 2>&1)
    [ -z "$w" ]; ok $? "granum-$cmd.1 renders without groff warnings"
    [ -z "$w" ] || echo "# $w"
  else
    skip "groff not installed"
  fi
done
# libgranum(3) documents the whole public API: every function declared in
# lib/granum/*.h is named in the page
missing=""
for f in $(cat "$top_srcdir"/lib/granum/*.h | grep -oE '\bgn_[A-Za-z0-9_]+\(' |
           sed 's/(//' | sort -u); do
  grep -q "$f" "$man/libgranum.3" || missing="$missing $f"
done
[ -z "$missing" ]; ok $? "libgranum.3 names every function of lib/granum/*.h"
[ -z "$missing" ] || echo "# missing:$missing"
for h in "$top_srcdir"/lib/granum/gn_*.h; do
  b=$(basename "$h" | sed 's/\./\\./')
  grep -q "^\.SS $b " "$man/libgranum.3"; ok $? "libgranum.3 has a section for $(basename "$h")"
done
if command -v groff >/dev/null 2>&1; then
  w=$(groff -man -ww -z "$man/libgranum.3" 2>&1)
  [ -z "$w" ]; ok $? "libgranum.3 renders without groff warnings"
  [ -z "$w" ] || echo "# $w"
fi
done_testing
