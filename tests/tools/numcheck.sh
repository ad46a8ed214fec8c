#!/bin/sh
# numcheck.sh -- the numeric checks of lib.sh (tests/tools/numcheck.c) fail on
# NaN, Inf, empty and non-numeric values and hold exactly where the relation
# does.  Each case states the status it must give: 0 holds, 1 does not hold,
# 2 not a finite decimal number.
. "$top_srcdir/tests/tools/lib.sh"
expect() { # expect STATUS NAME CHECK ARGS...
  want=$1 name=$2; shift 2
  "$@" 2>"$TMPD/err"; got=$?
  [ "$got" -eq "$want" ]; ok $? "$name: status $got (want $want)"
}
for v in nan -nan NaN inf -inf Inf infinity '' abc 1e 1e+ . - ' 1' '1 ' 0x10 1e999 '1,5'; do
  expect 2 "near '$v' 5 1e-9" near "$v" 5 1e-9
  expect 2 "near 5 '$v' 1e-9" near 5 "$v" 1e-9
  expect 2 "near 5 5 '$v'" near 5 5 "$v"
  expect 2 "lt '$v' 1" lt "$v" 1
  expect 2 "gt '$v' 0" gt "$v" 0
  expect 2 "finite 1 '$v'" finite 1 "$v"
done
# an empty value against a reference of 0 (awk took it as 0)
expect 2 "near '' 0 1e-9" near '' 0 1e-9
expect 2 "near_abs '' 0 1" near_abs '' 0 1
expect 2 "negative tolerance" near 1 1 -1e-9
expect 2 "missing argument" near 1 1
# exact, within, outside tolerance: the bounds by hand
expect 0 "exact" near 0.1 0.1 0
expect 0 "exact zero against zero" near 0 0 0
expect 0 "exponent forms" near 1.5e-3 0.0015 0
expect 0 "within: |1.000001 - 1| = 1e-6 <= 2e-6" near 1.000001 1 2e-6
expect 1 "outside: |1.00001 - 1| = 1e-5 > 2e-6" near 1.00001 1 2e-6
expect 0 "relative to |B|: |-2.0002 + 2| = 1e-4 * 2" near -2.0002 -2 1.0001e-4
expect 1 "relative to |B|, not |A|" near 2 1 0.6
expect 1 "sign matters" near -1 1 1
expect 1 "tiny against zero is not zero" near 1e-200 0 1e-9
expect 0 "absolute: |1e-13| <= 1e-12" near_abs 1e-13 0 1e-12
expect 1 "absolute: |2e-12| > 1e-12" near_abs -2e-12 0 1e-12
expect 0 "lt" lt 1 2
expect 1 "lt equal" lt 2 2
expect 0 "le equal" le 2 2
expect 1 "le" le 3 2
expect 0 "gt" gt 1e-3 -1
expect 1 "gt equal" gt 0 0
expect 0 "ge equal" ge -0 0
expect 1 "ge" ge -1 0
expect 0 "finite" finite 1 -2.5e-300 0
expect 0 "an underflow is a number" near 1e-400 0 0
# lists (one process for several values): every pair or triple must hold,
# in turn; the status of the first that does not (as CHECK A B && CHECK C D)
expect 0 "lt list" lt 1 2 3 4
expect 1 "lt list, the second pair false" lt 1 2 4 3
expect 2 "lt list, nan in the second pair" lt 1 2 nan 3
expect 1 "lt list, false before a nan: the first decides" lt 2 1 nan 3
expect 2 "lt list, a value short" lt 1 2 3
expect 0 "ge list" ge 2 2 3 -3
expect 0 "near list" near 1 1 0 2 2.000000001 1e-9
expect 1 "near list, the second triple outside" near 1 1 0 2 2.1 0.01
expect 2 "near list, empty in the second triple" near 1 1 0 '' 0 1
expect 2 "near list, a tolerance short" near 1 1 0 2 2
expect 1 "abs list, the second triple outside" near_abs 0 1e-13 1e-12 0 2e-12 1e-12
# rows: a table of pairs on stdin
rows() { # rows STATUS NAME RELTOL ABSTOL TEXT
  want=$1 name=$2
  printf "$5" | near_rows "$3" "$4" 2>"$TMPD/err"; got=$?
  [ "$got" -eq "$want" ]; ok $? "near_rows, $name: status $got (want $want)"
}
rows 0 "all within" 1e-9 0 '1 1\n2\t2.000000001\n-3 -3\n'
rows 0 "absolute part" 0 1e-12 '0 1e-13\n'
rows 1 "one row outside" 1e-9 0 '1 1\n2 2.1\n3 3\n'
rows 2 "no rows" 1 1 ''
rows 2 "nan in a row" 1 1 '1 1\nnan 1\n'
rows 2 "-nan in a row" 1 1 '1 -nan\n'
rows 2 "inf in a row" 1 1 'inf inf\n'
rows 2 "an empty field" 1 1 '1\t\n'
rows 2 "a blank line" 1 1 '1 1\n\n'
rows 2 "three fields" 1 1 '1 1 1\n'
rows 2 "non-numeric" 1 1 'abc 1\n'
# output: a man page example's output (EXPECTED, as the page shows it)
# against a command's (GOT); the rules are numcheck.c's
outp() { # outp STATUS NAME EXPECTED GOT [RELTOL [fold]]
  want=$1 name=$2
  printf "$3" > "$TMPD/exp"; printf "$4" > "$TMPD/got"
  "$NUMCHECK" output "${5:-1e-12}" "$TMPD/exp" "$TMPD/got" $6 2>"$TMPD/err"; got=$?
  [ "$got" -eq "$want" ]; ok $? "output, $name: status $got (want $want)"
}
outp 0 "same text" 'a\t1.5\n' 'a\t1.5\n'
outp 0 "blanks for TABs" 'a   1.5  x\n' 'a\t1.5\tx\n'
outp 1 "a field differs" 'a 1.5 x\n' 'a 1.5 y\n'
outp 1 "a field more" 'a 1.5\n' 'a 1.5 x\n'
outp 1 "a line more" 'a\n' 'a\nb\n'
outp 1 "a line less" 'a\nb\n' 'a\n'
outp 0 "nothing shown, nothing printed" '' ''
outp 1 "nothing shown, something printed" '' 'a\n'
outp 0 "one unit in the last digit shown" '1.2345\n' '1.2346\n'
outp 1 "two units" '1.2345\n' '1.2347\n'
outp 0 "the longer text's unit: 0.5 for 0.51" '0.5\n' '0.51\n'
outp 1 "the longer text's unit: not 0.45 for 0.5" '0.5\n' '0.45\n'
outp 1 "1e-05 is not 1.4e-05" '1e-05\n' '1.4e-05\n'
outp 0 "exponent forms" '1.5e-3\n' '0.0015\n'
outp 1 "integers exact" '200\n' '201\n'
outp 0 "integers exact" '200\n' '200\n'
outp 0 "17 digits, 1e-12 relative" '0.52359877559829882\n' '0.52359877559829771\n'
outp 1 "17 digits, beyond 1e-12" '0.5235987755982988\n' '0.5235987755992988\n'
outp 0 "a tolerance stated" '1435.3\n' '1436\n' 1e-3
outp 0 "nan is nan" 'nan\n' 'nan\n'
outp 1 "nan is not a number" 'nan\n' '0\n'
outp 1 "a number is not nan" '0\n' 'nan\n'
outp 1 "nor -nan" 'nan\n' '-nan\n'
outp 1 "nor inf" '1e308\n' 'inf\n'
outp 0 "... for lines left out" 'a\n...\nd\n' 'a\nb\nc\nd\n'
outp 0 "... for no line" 'a\n...\nd\n' 'a\nd\n'
outp 0 "... at the end" 'a\n ...\n' 'a\nb\nc\n'
outp 0 "... at the start" '...\nc\n' 'a\nb\nc\n'
outp 0 "an integer against a tiny number" '0\n' '1e-17\n'
outp 1 "an integer against a fraction" '200\n' '200.5\n'
outp 1 "... but the line after it is missing" 'a\n...\nz\n' 'a\nb\nc\n'
outp 0 "a line ending in ..." 'a 1 ...\n' 'a 1 2 3\n'
outp 1 "a line ending in ...: the start differs" 'a 2 ...\n' 'a 1 2 3\n'
outp 1 "folded rows need fold" '1 2\n  3 4\n' '1 2 3 4\n'
outp 0 "folded rows" '1 2\n  3 4\n' '1\t2\t3\t4\n' 1e-12 fold
outp 0 "fold: ... is no continuation" 'a\n ...\n' 'a\nb\n' 1e-12 fold
outp 2 "a missing file" 'a\n' 'a\n' 1e-12 foldx

# lib.sh's table_values/tv: a later table's lookups never see an earlier
# table's values (a column or row it lacks gives "")
printf '# a note\np\tq\n1.5\t2\n3\t4\n' >"$TMPD/tva.tsv"
printf 'q\n7\n' >"$TMPD/tvb.tsv"
table_values "$TMPD/tva.tsv"; tv p 2; tvp=$tv; tv q 1; tvq=$tv
[ "$tvp" = 3 ] && [ "$tvq" = 2 ]; ok $? "tv: row 2 of p = 3, row 1 of q = 2 ($tvp, $tvq)"
table_values "$TMPD/tvb.tsv"; tv p 2; tvp=$tv; tv q 1; tvq=$tv; tv q 2
[ -z "$tvp" ] && [ "$tvq" = 7 ] && [ -z "$tv" ]
ok $? "tv after a second table_values: p and row 2 gone, q = 7 ('$tvp', $tvq, '$tv')"
# two processes of a test checking at once (a background job and the test
# itself) take turns at the server (lib.sh's lock on fd 7): each gets its own
# answers, failures included; without the lock both waited forever, so the
# pair runs under timeout (which ends the whole group)
cat >"$TMPD/two.sh" <<'EOF'
. "$top_srcdir/tests/tools/lib.sh"
(k=0; while [ $k -lt 40 ]; do
  near 1 1 0 && ! near 1 2 0.1 2>/dev/null || exit 1; k=$((k + 1)); done) &
bg=$!
k=0; while [ $k -lt 40 ]; do
  lt 1 2 && ! gt 1 2 || exit 1; k=$((k + 1)); done
wait $bg
EOF
timeout 60 sh "$TMPD/two.sh"
ok $? "two processes checking at once: both get their own answers (no hang)"
# a server gone after its first request (a numcheck whose serve reads
# only that one): the later checks go to numcheck itself, with their own
# answers, in the test and in a subshell alike (the write's SIGPIPE ended
# the test, or a subshell holding the lock, which left the test waiting)
cat >"$TMPD/once" <<EOF
#!/bin/sh
[ "\$1" = serve ] || exec "$NUMCHECK" "\$@"
head -n 5 | "$NUMCHECK" serve
EOF
chmod +x "$TMPD/once"
cat >"$TMPD/gone.sh" <<'EOF'
. "$top_srcdir/tests/tools/lib.sh"
near 1 1 0 || exit 1
x=$(near 1 2 0.1 2>/dev/null; echo $?)
[ "$x" = 1 ] || exit 1
near 2 2 0 && ! gt 1 2 && lt 1 2 && [ "$nc_on" = 0 ]
EOF
NUMCHECK="$TMPD/once" timeout 60 sh "$TMPD/gone.sh"
ok $? "a server gone: the later checks answered by numcheck itself"
# a grep of a file whose name holds a newline (the protocol's separator)
# is grep's own: sent to the server, the name's last line "1" was read as
# the count of a next request, the server waited for its argument and the
# test for its answer, forever
cat >"$TMPD/nlgrep.sh" <<'EOF'
. "$top_srcdir/tests/tools/lib.sh"
f="$TMPD/g
1"
printf 'abc\n' >"$f"
grep -q abc "$f" && ! grep -q xyz "$f" && near 1 1 0 && [ "$nc_on" = 1 ]
EOF
timeout 20 sh "$TMPD/nlgrep.sh"
ok $? "grep of a file whose name has a newline: grep's answer, the server kept (no hang)"
done_testing
