#!/bin/sh
# tensor.sh -- granum tensor: columns, options, sign conventions, errors.
# Expected values are closed forms:
#  [[2,1,0],[1,2,0],[0,0,5]]: e = 5, 3, 1; n1 = z, n2 = (1,1,0)/sqrt2,
#    n3 = (-1,1,0)/sqrt2; Tv = 3; d = 2, 0, -2; J2 = 4; J3 = 0;
#    sqrt(3 J2) = sqrt(12); sgn(Qzz - (Qxx+Qyy)/2) = sgn(3) = 1; shape 0;
#    Lode 30; devstar = 3/2 d(z) = 3
#  diag(3,3,1): Tv = 7/3, d = 2/3, 2/3, -4/3, J2 = 4/3, sqrt(3J2) = 2,
#    sgn = -1, shape 1, Lode 60, flags 1 (e1 = e2), devstar = -2
#  zero tensor: flags 7 (both pairs, shape undefined), shape 0
. "$top_srcdir/tests/tools/lib.sh"
T="$TMPD"

cat >"$T/a.tsv" <<'EOF'
# a stress history
# second comment
time	strain	xx	yy	zz	xy	xz	yz
0	0	2	2	5	1	0	0
1	-0.01	3	3	1	0	0	0
2	-0.02	0	0	0	0	0	0
EOF

run "$GRANUM" tensor --keep time,strain "$T/a.tsv"
ok $rc "6 components from the header, --keep time,strain: exit 0"
cp "$T/out" "$T/a.out"
hdr=$(grep -v '^#' "$T/a.out" | head -1)
want="time	strain	Tv	dev	J2	J3	e1	e2	e3	d1	d2	d3	n1x	n1y	n1z	n2x	n2y	n2z	n3x	n3y	n3z	theta1	theta2	theta3	shape	lode	flags	sgn	devstar"
[ "$hdr" = "$want" ]; ok $? "column names exactly as documented"
[ "$(value time 2 "$T/a.out")" = 1 ] && [ "$(value strain 2 "$T/a.out")" = -0.01 ]
ok $? "--keep carries time and strain through unchanged"

printf 'time xx yy zz xy xz yz\n0.005 1 2 3 0 0 0\n0.1 1 2 3 0 0 0\n' >"$T/k.tsv"
run "$GRANUM" tensor --keep time "$T/k.tsv"
[ "$(column time "$T/out" | tr '\n' ' ')" = "0.005 0.1 " ]
ok $? "kept values keep their shortest round-trip form (0.005, 0.1)"

o="$T/a.out"
table_values "$o" # read once for chk (lib.sh tv)
chk() { # chk NAME ROW EXPECTED TOL MESSAGE
  tv "$1" "$2"; v=$tv
  if [ "$3" = 0 ]; then
    near_abs "$v" 0 "$4"
  else
    near "$v" "$3" "$4"
  fi
  ok $? "$5 ($1 = $v, expected $3)"
}
chk e1 1 5 1e-15 "block tensor: e1 = 5"
chk e2 1 3 1e-15 "block tensor: e2 = 3"
chk e3 1 1 1e-14 "block tensor: e3 = 1"
chk n1z 1 1 1e-15 "block tensor: n1 = z"
chk n2x 1 0.70710678118654752 1e-15 "block tensor: n2x = 1/sqrt2"
chk n2y 1 0.70710678118654752 1e-15 "block tensor: n2y = 1/sqrt2"
chk n3x 1 -0.70710678118654752 1e-15 "block tensor: n3x = -1/sqrt2 (right-handed)"
chk n3y 1 0.70710678118654752 1e-15 "block tensor: n3y = 1/sqrt2"
chk Tv 1 3 1e-15 "block tensor: Tv = 3"
chk d1 1 2 1e-15 "block tensor: d1 = 2"
chk d2 1 0 1e-15 "block tensor: d2 = 0"
chk J2 1 4 1e-15 "block tensor: J2 = 4"
chk J3 1 0 1e-14 "block tensor: J3 = 0"
chk dev 1 3.4641016151377546 1e-15 "block tensor: dev = +sqrt(12)"
chk theta1 1 0 1e-12 "block tensor: theta1 = 0"
chk theta2 1 90 1e-14 "block tensor: theta2 = 90"
chk shape 1 0 1e-15 "block tensor: shape = 0"
[ "$(value lode 1 "$o")" = 30 ]; ok $? "block tensor (d2 = 0): Lode = 30 exactly"
chk devstar 1 3 1e-15 "block tensor: devstar = 3"
chk flags 1 0 0 "block tensor: flags 0"
chk Tv 2 2.3333333333333333 1e-15 "diag(3,3,1): Tv = 7/3"
chk dev 2 -2 1e-15 "diag(3,3,1): dev = -2 (unloaded, sign -1)"
chk sgn 2 -1 0 "diag(3,3,1): sgn = -1"
chk J2 2 1.3333333333333333 1e-15 "diag(3,3,1): J2 = 4/3"
chk shape 2 1 1e-15 "diag(3,3,1): shape = 1"
chk lode 2 60 1e-14 "diag(3,3,1): Lode = 60"
chk devstar 2 -2 1e-15 "diag(3,3,1): devstar = -2"
[ "$(value flags 2 "$o")" = 1 ]; ok $? "diag(3,3,1): flags = 1 (e1 = e2)"
[ "$(value flags 3 "$o")" = 7 ] && [ "$(value shape 3 "$o")" = 0 ]
ok $? "zero tensor: flags 7, shape 0 (not NaN)"
grep -q '^# input: .*a.tsv$' "$o"; ok $? "provenance names the input"

# the same tensors under other names, and without a header
awk 'NR > 2 { $3 = $3; print }' OFS='\t' "$T/a.tsv" |
  sed '1s/xx/sxx/; 1s/yy/syy/; 1s/zz/szz/; 1s/xy/sxy/; 1s/xz/sxz/; 1s/yz/syz/' \
  >"$T/b.tsv"
run "$GRANUM" tensor --columns sxx,syy,szz,sxy,sxz,syz "$T/b.tsv"
ok $rc "--columns with other names: exit 0"
[ "$(column e1 "$T/out")" = "$(column e1 "$T/a.out")" ]; ok $? "... same eigenvalues"
sed 1d "$T/b.tsv" >"$T/c.tsv"
run "$GRANUM" tensor --columns 3,4,5,6,7,8 --keep 1 <"$T/c.tsv"
ok $rc "headerless stdin with --columns 3,...,8 --keep 1: exit 0"
[ "$(column e2 "$T/out")" = "$(column e2 "$T/a.out")" ] &&
  [ "$(column 1 "$T/out" | head -1)" = 0 ]
ok $? "... same results, kept column named 1"
run "$GRANUM" tensor "$T/c.tsv"
[ $rc -eq 1 ] && grep -q "c.tsv:1: no line of column names" "$T/err"
ok $? "headerless input without --columns: exit 1 with FILE:LINE"

# 9 components: symmetric input equals the 6-component result; asymmetric
# input is symmetrized, asym = ||skew||/||T|| and flag 32
cat >"$T/f.tsv" <<'EOF'
xx xy xz yx yy yz zx zy zz
2 1 0 1 2 0 0 0 5
2 0 0 2 2 0 0 0 5
EOF
run "$GRANUM" tensor "$T/f.tsv"
ok $rc "9 components: exit 0"
[ "$(value e1 1 "$T/out")" = "$(value e1 1 "$T/a.out")" ] &&
  [ "$(value asym 1 "$T/out")" = 0 ] && [ "$(value flags 1 "$T/out")" = 0 ]
ok $? "symmetric 9-component row = the 6-component result, asym 0"
# second row: symmetric part = block tensor; skew xy = -1, yx = 1:
# ||skew||^2 = 2, ||T||^2 = 4+4+4+25 = 37
near "$(value asym 2 "$T/out")" "$(awk 'BEGIN { printf "%.17g", sqrt(2/37) }')" 1e-14
ok $? "asymmetric row: asym = sqrt(2/37)"
[ "$(value flags 2 "$T/out")" = 32 ] && near "$(value e1 2 "$T/out")" 5 1e-15
ok $? "asymmetric row: symmetrized (e1 = 5), flag 32"
grep -q 'components: 9 (symmetric part' "$T/out"; ok $? "provenance says it symmetrizes"

# sign conventions and the axis
printf 'xx yy zz xy xz yz\n1 2 0 0 0 0\n2 1 0 0 0 0\n3 1 1 0 0 0\n' >"$T/s.tsv"
run "$GRANUM" tensor --mode deviatoric "$T/s.tsv"
[ "$(column sgn "$T/out" | tr '\n' ' ')" = "1 -1 -1 " ]
ok $? "--mode deviatoric: sgn(Qyy - Qxx) = 1, -1, -1"
run "$GRANUM" tensor --axis x "$T/s.tsv"
[ "$(value sgn 3 "$T/out")" = 1 ] && [ "$(value theta1 3 "$T/out")" = 0 ] &&
  near "$(value devstar 3 "$T/out")" 2 1e-15
ok $? "--axis x on diag(3,1,1): sgn 1, theta1 0, devstar 2"
run "$GRANUM" tensor --axis z "$T/s.tsv"
[ "$(value sgn 3 "$T/out")" = -1 ]; ok $? "--axis z on diag(3,1,1): sgn -1"
run "$GRANUM" tensor --mode general --axis 1,1,0 "$T/s.tsv"
[ "$(value sgn 1 "$T/out")" = 1 ] && [ "$(value sgn 3 "$T/out")" = 1 ]
ok $? "--mode general --axis 1,1,0: sign of the eigenvalue nearest the axis"
near "$(value theta1 1 "$T/out")" 45 1e-13
ok $? "--axis 1,1,0 on diag(1,2,0): theta1 = 45"

# solvers agree
for s in analytic lapack; do
  run "$GRANUM" tensor --solver $s "$T/a.tsv"
  near "$(value e3 1 "$T/out")" 1 1e-14 && near "$(value n2x 1 "$T/out")" 0.70710678118654752 1e-14
  ok $? "--solver $s: same decomposition"
done
run "$GRANUM" tensor --solver lapack "$T/a.tsv"
grep -q 'solver: lapack' "$T/out"; ok $? "provenance records the solver"

# output options
run "$GRANUM" tensor --format csv --no-header -o "$T/o.csv" "$T/a.tsv"
[ $rc -eq 0 ] && [ ! -s "$T/out" ] && [ "$(wc -l <"$T/o.csv")" -eq 3 ] &&
  head -1 "$T/o.csv" | grep -q '^3,3.46'
ok $? "-o FILE --format csv --no-header: 3 comma-separated rows"
run "$GRANUM" tensor --precision 3 "$T/a.tsv"
[ "$(value dev 1 "$T/out")" = 3.46 ]; ok $? "--precision 3"

# several inputs into one table
run "$GRANUM" tensor "$T/a.tsv" "$T/a.tsv"
[ "$(grep -vc '^#' "$T/out")" -eq 7 ]; ok $? "two inputs: one header, 6 rows"
printf '# nothing here\n' >"$T/empty.tsv"
run "$GRANUM" tensor "$T/empty.tsv"
[ $rc -eq 0 ] && grep -q '^Tv' "$T/out"; ok $? "an input without rows: exit 0, column names"

# bad input: FILE:LINE and exit 1
run "$GRANUM" tensor --columns xx,yy,zz,xy,xz,qq "$T/a.tsv"
[ $rc -eq 1 ] && grep -q "a.tsv:3: no column 'qq'" "$T/err"
ok $? "missing column: exit 1, FILE:3 (the header line)"
printf '# c\nxx yy zz xy xz qq\n1 2 3 0 0 0\n' >"$T/q.tsv"
run "$GRANUM" tensor <"$T/q.tsv"
[ $rc -eq 1 ] && grep -q "(stdin):2: no column 'yz'" "$T/err"
ok $? "missing column on stdin: exit 1, (stdin):2 (the line of the names)"
run "$GRANUM" tensor --keep nope "$T/a.tsv"
[ $rc -eq 1 ] && grep -q "a.tsv:3: no column 'nope'" "$T/err"
ok $? "missing --keep column: exit 1, FILE:LINE"
sed '5s/^1	-0.01	3/1	-0.01	3x/' "$T/a.tsv" >"$T/bad.tsv"
run "$GRANUM" tensor "$T/bad.tsv"
[ $rc -eq 1 ] && grep -q "bad.tsv:5: .*not a number" "$T/err"
ok $? "non-numeric field: exit 1, FILE:5"
sed '5s/^1	-0.01	3/1	-0.01	nan/' "$T/a.tsv" >"$T/nan.tsv"
run "$GRANUM" tensor "$T/nan.tsv"
[ $rc -eq 1 ] && grep -q "nan.tsv:5: column 'xx': NaN" "$T/err"
ok $? "NaN component: exit 1, FILE:5"
sed '5s/^1	-0.01/1	nan/' "$T/a.tsv" >"$T/nan2.tsv"
run "$GRANUM" tensor "$T/nan2.tsv"
ok $rc "NaN in a column that is not a component: accepted (missing value)"
printf 'xx yy zz xy xz yz\n1 2 3 0 0 0\n1 2 3 0 0\n' >"$T/short.tsv"
run "$GRANUM" tensor "$T/short.tsv"
[ $rc -eq 1 ] && grep -q "short.tsv:3: 5 fields, expected 6" "$T/err" &&
  [ "$(wc -l <"$T/err")" -eq 1 ]
ok $? "a row with a field missing: exit 1, one line naming FILE:3"
printf 'xx yy zz xy xz yz\r\n3 2 1 0 0 0\r\n' >"$T/crlf.tsv"
run "$GRANUM" tensor "$T/crlf.tsv"
[ $rc -eq 0 ] && [ "$(column e1 "$T/out")" = 3 ] && [ "$(column n1x "$T/out")" = 1 ] &&
  [ "$(column n3z "$T/out")" = 1 ]
ok $? "CRLF line ends are read (diag(3,2,1): e1 = 3, n1 = x, n3 = z)"
run "$GRANUM" tensor "$T/no-such-file.tsv"
[ $rc -eq 1 ] && grep -q "no-such-file.tsv" "$T/err"; ok $? "missing file: exit 1"
printf 'xx yy zz xy xz yz\n1e308 1e308 0 1e308 0 0\n' >"$T/big.tsv"
run "$GRANUM" tensor "$T/big.tsv"
[ $rc -eq 3 ] && grep -q "big.tsv:2:" "$T/err"
ok $? "eigenvalue beyond DBL_MAX: numerical failure, exit 3, FILE:LINE"
printf 'xx yy zz xy xz yz\n1e300 1e300 3e300 0 0 0\n' >"$T/range.tsv"
run "$GRANUM" tensor "$T/range.tsv"
[ $rc -eq 0 ] && [ "$(column J2 "$T/out")" = inf ] && [ "$(column flags "$T/out")" = 18 ] &&
  near "$(column dev "$T/out")" 2e300 1e-15
ok $? "1e300 entries: dev = 2e300, J2 = inf with flag 16"

# a NUL byte (issue 9): gzgets copied it and the line's string ended there,
# so the table reader appended the next line: "0 2 2 5 \0" and "1 0 0"
# became the one row 0 2 2 5 1 0 0, exit 0; refused now, plain or gzip'ed
printf 'time xx yy zz xy xz yz\n0 2 2 5 @\n1 0 0\n' | tr '@' '\000' >"$T/nul.tsv"
gzip -c "$T/nul.tsv" >"$T/nul.tsv.gz"
for f in nul.tsv nul.tsv.gz; do
  run "$GRANUM" tensor -k time "$T/$f"
  [ $rc -eq 1 ] && grep -q "$f:2: a NUL byte" "$T/err" && ! grep -q '^[0-9]' "$T/out"
  ok $? "$f: a NUL byte: exit 1 naming line 2, no row ($(cat "$T/err"))"
done

# usage errors: exit 2
for args in "--mode sideways" "--solver fast" "--columns xx,yy" "--axis 0,0,0" \
            "--axis w" "--tol -1" "--tol 2" "--precision 0"; do
  run "$GRANUM" tensor $args "$T/a.tsv"
  [ $rc -eq 2 ] && grep -q "Try 'granum tensor --help'" "$T/err"
  ok $? "usage error '$args': exit 2"
done
run "$GRANUM" tensor "$T/a.tsv" --tol
[ $rc -eq 2 ] && grep -q "option '--tol' needs an argument" "$T/err"
ok $? "--tol without its argument: exit 2, named"
run "$GRANUM" tensor --mode sideways --solver fast "$T/a.tsv"
[ "$(grep -c '^granum tensor:' "$T/err")" -eq 2 ]; ok $? "all usage errors are reported"
done_testing
