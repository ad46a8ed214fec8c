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
  has "$TMPD/out" "*granum $cmd*"; ok $? "granum $cmd --help names the command"
  run "$GRANUM" "$cmd" --no-such-option
  [ $rc -eq 2 ]; ok $? "granum $cmd --no-such-option exits 2"
  has "$TMPD/err" "*Try 'granum $cmd --help'*"; ok $? "granum $cmd: usage error points at --help"
  # the message is granum's own, not getopt's ("CMD: unrecognized option")
  # (first: the first line of stderr, read by the shell)
  first "$TMPD/err"
  [ "$first" = "granum $cmd: unknown option '--no-such-option'" ]
  ok $? "granum $cmd --no-such-option: 'granum $cmd: unknown option' ($first)"
  run "$GRANUM" "$cmd" -Z
  first "$TMPD/err"
  [ $rc -eq 2 ] && [ "$first" = "granum $cmd: unknown option '-Z'" ]
  ok $? "granum $cmd -Z: exit 2 ($rc), 'granum $cmd: unknown option' ($first)"
  ! has "$TMPD/err" "$cmd: *"; ok $? "granum $cmd: no getopt message"
  # the first long option of --help that takes an argument, given without it
  lopt=$("$GRANUM" "$cmd" --help | grep -oE -- '--[a-z][a-z0-9-]*[ =][A-Z]' | head -n 1 | sed 's/[ =].*//')
  if [ -n "$lopt" ]; then
    run "$GRANUM" "$cmd" "$lopt"
    first "$TMPD/err"
    [ $rc -eq 2 ] && [ "$first" = "granum $cmd: option '$lopt' needs an argument" ]
    ok $? "granum $cmd $lopt without its argument: exit 2 ($rc), 'granum $cmd: option '$lopt' needs an argument' ($first)"
  else
    skip "granum $cmd: no long option with an argument in --help"
  fi
done
# whole-number options through cli_option_long: the range named as checked
# (before, --cycles 2000000 said ">= 1" and moduli's --points "a number
# in"); number options through cli_option_double and its domains (state's,
# polar's and tensor's were hand-written checks): exit 2 naming the domain
while read -r cmd opt arg want; do
  run "$GRANUM" $cmd "$opt" "$arg"
  first "$TMPD/err"
  [ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] \
    && grep -qxF -- "granum $cmd: $opt: '$arg' is not $want" "$TMPD/err"
  ok $? "granum $cmd $opt $arg: exit 2, 'is not $want' ($first)"
done <<'EOF2'
dem --cycles 2000000 a whole number in [1, 1000000]
dem --steps -1 a whole number >= 0
dem --threads 0 a whole number in [1, 256]
fit --maxiter 0 a whole number >= 1
model --points 1 a whole number in [2, 10000000]
moduli --points x a whole number in [2, 1000000]
polar --bins 0 a whole number in [1, 1000000]
state --mu inf a finite number >= 0
state --slide-tol 1 a number in [0, 1)
state --k 0 a finite number > 0
state --volume nan a finite number > 0
tensor --tol 0 a number in (0, 1)
EOF2
run "$GRANUM" polar fit --alpha 1
[ $rc -eq 2 ] && grep -qxF -- "granum polar: --alpha: '1' is not a number in (0, 1)" "$TMPD/err"
ok $? "granum polar fit --alpha 1: exit 2, 'is not a number in (0, 1)' ($(head -n 1 "$TMPD/err"))"
# an unknown option with an argument, beside --contacts: one line and the
# --help hint, exit 2, nothing else (before: its argument was then read as
# a FILE, and "2 particle files but 1 contact files" and the command's
# other complaints followed; cg printed four lines)
dl="$top_srcdir/tests/data/lammps"
for cmd in state cg particles convert; do
  run "$GRANUM" "$cmd" --contacts "$dl/hooke-pairs.dump.gz" --foo 3 "$dl/hooke-atoms.dump.gz"
  [ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && [ "$(cat "$TMPD/err")" = "granum $cmd: unknown option '--foo'
Try 'granum $cmd --help'." ]
  ok $? "granum $cmd --contacts P --foo 3 A: exit 2, exactly the unknown-option line and the hint ($rc: $(cat "$TMPD/err"))"
done
done_testing
