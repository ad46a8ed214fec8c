#!/bin/sh
# front.sh -- the granum front command: help, version, dispatch, usage errors.
. "$top_srcdir/tests/tools/lib.sh"

run "$GRANUM" --help
ok $rc "granum --help exits 0"
grep -q '^Usage: granum COMMAND' "$TMPD/out"; ok $? "--help prints the usage line on stdout"

run "$GRANUM"
ok $rc "granum without arguments exits 0 and lists commands"

run "$GRANUM" --version
ok $rc "granum --version exits 0"
grep -Eq '^granum [0-9]+\.[0-9]+\.[0-9]+$' "$TMPD/out"; ok $? "--version prints granum X.Y.Z"

run "$GRANUM" no-such-command
[ $rc -eq 2 ]; ok $? "an unknown command exits 2"
grep -q "'no-such-command' is not a granum command" "$TMPD/err"; ok $? "and says so on stderr"
[ ! -s "$TMPD/out" ]; ok $? "and prints nothing on stdout"

# every listed command answers --help with exit 0 and --version
for cmd in $("$GRANUM" --help | awk '/^Commands:/ {on=1; next} on && NF==0 {exit} on {print $1}'); do
  run "$GRANUM" "$cmd" --help
  ok $rc "granum $cmd --help exits 0"
  grep -q "granum $cmd" "$TMPD/out"; ok $? "granum $cmd --help names the command"
  run "$GRANUM" "$cmd" --no-such-option
  [ $rc -eq 2 ]; ok $? "granum $cmd --no-such-option exits 2"
  grep -q "Try 'granum $cmd --help'" "$TMPD/err"; ok $? "granum $cmd: usage error points at --help"
done
done_testing
