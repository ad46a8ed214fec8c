#!/bin/sh
# moduli.sh -- granum moduli: every mode, the values where they are known
# in closed form (la-ragione-2016 Eqs. 16-17 special cases, 31, 35, 36, 38,
# 21), consistency between modes, and the error paths.
. "$top_srcdir/tests/tools/lib.sh"
bc="$top_srcdir/tests/data/moduli-bc.tsv"
G="$GRANUM moduli"

# ---- integrals: special values of Eqs. 16, 17
run $G integrals "$bc"
ok $rc "integrals exits 0 on the region table"
column I1 "$TMPD/out" > "$TMPD/i1"; column I2 "$TMPD/out" > "$TMPD/i2"
column status "$TMPD/out" > "$TMPD/st"
row() { # row N FILE: its Nth line, as sed -n Np (the shell's read, no process)
  rw_k=0
  while IFS= read -r rw_l || [ -n "$rw_l" ]; do
    rw_k=$((rw_k + 1)); [ "$rw_k" -eq "$1" ] && { printf '%s\n' "$rw_l"; return 0; }
  done <"$2"
}
near "$(row 1 "$TMPD/i1")" 1.3333333333333333 1e-15; ok $? "c = 0: I1 = 4 sqrt(b)/3"
near "$(row 1 "$TMPD/i2")" 0.66666666666666667 1e-15; ok $? "c = 0: I2 = 2 sqrt(b)/3"
near "$(row 2 "$TMPD/i1")" 0.5 1e-15; ok $? "b = 0: I1 = sqrt(c)/2"
near "$(row 6 "$TMPD/i1")" 1.1780972450961724 1e-15; ok $? "b + c = 0: I1 = 3 pi sqrt(b)/8"
near "$(row 6 "$TMPD/i2")" 0.39269908169872414 1e-15; ok $? "b + c = 0: I2 = pi sqrt(b)/8"
[ "$(row 10 "$TMPD/i1")" = 0 ] && [ "$(row 10 "$TMPD/i2")" = 0 ]; ok $? "b, c < 0: every contact open, I1 = I2 = 0"
near "$(row 11 "$TMPD/i2")" 5e149 1e-15; ok $? "b = 1e-300, c = 1e300: I2 = sqrt(c)/2 without overflow"
[ "$(sort -u "$TMPD/st")" = 0 ]; ok $? "auto: status 0 on every row"

# quad agrees with auto to its tolerance; gauss within its error estimate
run $G integrals -m quad --tol 1e-13 "$bc"
ok $rc "integrals -m quad exits 0"
column I1 "$TMPD/out" > "$TMPD/q1"
paste "$TMPD/q1" "$TMPD/i1" | near_rows 1e-11 0; ok $? "quad I1 = auto I1 to 1e-11 on every row"

# paper: nan outside b, c > 0 (status -1), overflow at c = 1e300 -> exit 3
run $G integrals -m paper "$bc"
[ $rc -eq 3 ]; ok $? "paper: a row that overflows makes the exit status 3"
column status "$TMPD/out" > "$TMPD/pst"
[ "$(row 5 "$TMPD/pst")" = -1 ] && [ "$(row 11 "$TMPD/pst")" = -10 ]; ok $? "paper: c < 0 is status -1, c = 1e300 is -10"
column I1 "$TMPD/out" > "$TMPD/p1"
[ "$(row 5 "$TMPD/p1")" = nan ]; ok $? "paper: nan outside its domain"
grep -q "moduli-bc.tsv:13: b=1e-300 c=1e+300" "$TMPD/err"; ok $? "paper: the failing row is named FILE:LINE"

# ---- hertz: starts at 1 (Eq. 31), goes on through b < 0
run $G hertz -g 0:1:0.05
ok $rc "hertz exits 0"
column A1212_G "$TMPD/out" > "$TMPD/a12"; column A1313_G "$TMPD/out" > "$TMPD/a13"
column b "$TMPD/out" > "$TMPD/hb"
near "$(row 1 "$TMPD/a12")" 1 1e-15 && near "$(row 1 "$TMPD/a13")" 1 1e-15; ok $? "hertz: A/G = 1 at gamma = 0"
nneg=$(awk '$1 < 0' "$TMPD/hb" | wc -l)
[ "$nneg" -ge 10 ]; ok $? "hertz: the path reaches b < 0 ($nneg rows)"
# (all in one numcheck; counted one by one only when that fails)
set --; for a in $(cat "$TMPD/a12" "$TMPD/a13"); do set -- "$@" "$a" 0; done
nbad=0
if [ $# -gt 0 ] && ! gt "$@" 2>/dev/null; then
  for a in $(cat "$TMPD/a12" "$TMPD/a13"); do gt "$a" 0 || nbad=$((nbad + 1)); done
fi
[ "$nbad" -eq 0 ] && [ -s "$TMPD/a12" ]; ok $? "hertz: finite positive moduli on the whole path ($nbad not)"
# the Eq. 32 path as a --path table gives the same rows
awk 'BEGIN { print "gamma\tdelta"; for (k = 0; k <= 20; k++) { g = k * 0.05; printf "%.17g\t%.17g\n", g, 1 - 0.8 * g * g } }' > "$TMPD/path.tsv"
$G hertz --path "$TMPD/path.tsv" > "$TMPD/p.out"
column A1313_G "$TMPD/p.out" > "$TMPD/pa13"
paste "$TMPD/a13" "$TMPD/pa13" | near_rows 0 1e-14; ok $? "hertz --path with the Eq. 32 table = Eq. 32"
# A1212/G = (3/4) I1/sqrt(D0), whatever D0
run $G hertz -g 0.3 --delta0 1e-4 -k 1.2
column A1212_G "$TMPD/out" > "$TMPD/x"; column I1 "$TMPD/out" > "$TMPD/y"
near "$(cat "$TMPD/x")" "$(awk '{printf "%.17g", 0.75 * 1.2 * $1 / 0.01}' "$TMPD/y")" 1e-12; ok $? "hertz: A1212_G = (3 k/4 k0) I1/sqrt(Delta0) (Eq. 33)"

# ---- linear: Eqs. 35, 36, 38
run $G linear -e 0.15
column FD "$TMPD/out" > "$TMPD/x"; near "$(cat "$TMPD/x")" 0.06 1e-15; ok $? "linear: F^D = 0.06 at eps = 0.15"
column B1313_G "$TMPD/out" > "$TMPD/x"; near "$(cat "$TMPD/x")" 1.03 1e-15; ok $? "linear: B1313/G = 1.03 (Eq. 36)"
run $G linear -e 0.15 --exact
column B1313_G "$TMPD/out" > "$TMPD/x"; near "$(cat "$TMPD/x")" 1.0221359223300972 1e-15; ok $? "linear --exact: (5-2e)(5+4e)/(5(5+e))"

# ---- rose: r(0) = 1 + 2 eps, r(pi/2) = 1 - eps, one block per eps
run $G rose -e 0,0.15 -n 5
ok $rc "rose exits 0"
[ "$(grep -c '^# block: eps' "$TMPD/out")" -eq 2 ]; ok $? "rose: one block per eps"
awk -F'\t' '$1 > 0.1499 && $1 < 0.1501 && $2 == 0 {print $4}' "$TMPD/out" > "$TMPD/x"
near "$(cat "$TMPD/x")" 1.3 1e-15; ok $? "rose: r = 1 + 2 eps along the axis (Eq. 21)"

# ---- stiffness: with K_N = K_T, C66 = k I1/8 (Eq. 18) from the integrals mode
run $G stiffness --state 0.7,0.9 --khat 6 --kt-only
ok $rc "stiffness exits 0"
column C66 "$TMPD/out" > "$TMPD/c66"
printf 'b c\n0.7 0.9\n' | $G integrals | { column I1 /dev/stdin; } > "$TMPD/i1s"
near "$(cat "$TMPD/c66")" "$(awk '{printf "%.17g", 6 * $1 / 8}' "$TMPD/i1s")" 1e-14; ok $? "stiffness --kt-only: C66 = khat I1/8 (Eq. 18)"
run $G stiffness --state 0.7,0.9 --khat 6
column C66 "$TMPD/out" > "$TMPD/c66n"; column C11 "$TMPD/out" > "$TMPD/c11"; column C12 "$TMPD/out" > "$TMPD/c12"
near "$(cat "$TMPD/c66n")" "$(paste "$TMPD/c11" "$TMPD/c12" | awk '{printf "%.17g", ($1 - $2) / 2}')" 1e-13; ok $? "stiffness: transversely isotropic, C66 = (C11 - C12)/2"
gt "$(cat "$TMPD/c66n")" "$(cat "$TMPD/c66")"; ok $? "stiffness: K_N > K_T stiffens C66"
run $G stiffness --model linear -e 0,0.1 --matrix
[ "$(grep -c '^# block:' "$TMPD/out")" -eq 2 ] && [ "$(awk -F'\t' '$1 ~ /^[1-6]$/' "$TMPD/out" | wc -l)" -eq 12 ]; ok $? "stiffness --matrix: a 6x6 block per state"

# --legendre E2 is Eq. 21's eps (linear); negative densities are refused
run $G stiffness --model linear --legendre 0.1 --no-header
cp "$TMPD/out" "$TMPD/leg"
run $G stiffness --model linear -e 0.1 --no-header
cmp -s "$TMPD/out" "$TMPD/leg"; ok $? "stiffness --legendre 0.1 = --eps 0.1 (Eq. 21 is E2 = eps)"
run $G stiffness --legendre 0.1,-0.02,0.01 --no-header
ok $rc "stiffness --model hertz --legendre: both anisotropies at once"
run $G stiffness --legendre -0.8
[ $rc -eq 3 ] && grep -q "negative" "$TMPD/err"; ok $? "a negative --legendre density exits 3"

# ---- errors
printf 'x y\n1 2\n' > "$TMPD/bad.tsv"
run $G integrals "$TMPD/bad.tsv"
[ $rc -eq 1 ] && grep -q "bad.tsv:[0-9][0-9]*: no column 'b'" "$TMPD/err"; ok $? "a table without b, c: exit 1 naming the file"
printf 'b c\n1 2\n1 zz\n' > "$TMPD/bad2.tsv"
run $G integrals "$TMPD/bad2.tsv"
[ $rc -eq 1 ] && grep -q "bad2.tsv:3:" "$TMPD/err"; ok $? "a malformed number: exit 1 with FILE:LINE"
printf 'b c\n1 2\n1 nan\n' > "$TMPD/nan.tsv"
run $G integrals "$TMPD/nan.tsv"
[ $rc -eq 1 ] && grep -q "nan.tsv:3: b=1 c=nan: b and c must be finite" "$TMPD/err" && [ "$(wc -l < "$TMPD/err")" -eq 1 ]; ok $? "c = nan: exit 1, one line naming FILE:LINE"
printf 'b c\n-inf 1\n' > "$TMPD/inf.tsv"
run $G integrals "$TMPD/inf.tsv"
[ $rc -eq 1 ] && grep -q "inf.tsv:2:" "$TMPD/err"; ok $? "b = -inf: exit 1 with FILE:LINE"
: > "$TMPD/empty.tsv"
run $G integrals "$TMPD/empty.tsv"
[ $rc -eq 1 ] && grep -q "empty.tsv: empty input" "$TMPD/err"; ok $? "an empty file: exit 1 (no line of column names)"
printf 'b\tc\n' > "$TMPD/names.tsv"
run $G integrals --no-header "$TMPD/names.tsv"
[ $rc -eq 0 ] && [ ! -s "$TMPD/out" ]; ok $? "column names and no rows: an empty table, exit 0"
printf 'gamma delta\n0.1 0.99\n0.2 inf\n' > "$TMPD/pinf.tsv"
run $G hertz --path "$TMPD/pinf.tsv"
[ $rc -eq 1 ] && grep -q "pinf.tsv:3:" "$TMPD/err"; ok $? "hertz --path with delta = inf: exit 1 with FILE:LINE"
run $G hertz -g 0.1,nan
[ $rc -eq 2 ] && grep -q "gamma" "$TMPD/err"; ok $? "--gamma nan is a usage error"
# issue 9: --gamma 1e300 printed a -inf row with exit 0 (Eq. 32 overflows)
for m in hertz stiffness; do
  run $G $m --gamma 1e300
  [ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "gamma: 1e+300 is outside the range of Eq. 32" "$TMPD/err"
  ok $? "$m --gamma 1e300: usage error naming Eq. 32, no table"
done
run $G hertz --gamma 0.1,1e10 --delta0 1e300
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ]; ok $? "hertz --delta0 1e300 --gamma 1e10 (b overflows): usage error"
printf 'gamma delta\n0.1 0.99\n1e308 1e308\n' > "$TMPD/pbig.tsv"
run $G hertz --path "$TMPD/pbig.tsv"
[ $rc -eq 3 ] && grep -q "pbig.tsv:3:.*overflows" "$TMPD/err" && ! grep -q inf "$TMPD/out"
ok $? "hertz --path with b overflowing at line 3: exit 3 with FILE:LINE, no inf row"
run $G hertz -m quad
[ $rc -eq 2 ] && grep -q "method is not an option of mode hertz" "$TMPD/err"; ok $? "an option of another mode is a usage error"
run $G integrals --tol 1e-8 "$bc"
[ $rc -eq 2 ] && grep -q "tol is for --method quad" "$TMPD/err"; ok $? "--tol without -m quad is a usage error"
run $G integrals -m quad --order 8 "$bc"
[ $rc -eq 2 ]; ok $? "--order without -m gauss is a usage error"
run $G stiffness --state 1,1 -g 0.1
[ $rc -eq 2 ]; ok $? "--state and --gamma exclude each other"
run $G stiffness --model linear --state 1,1
[ $rc -eq 2 ]; ok $? "--state with --model linear is a usage error"
run $G stiffness -e 0.1
[ $rc -eq 2 ] && grep -q "eps is for --model linear" "$TMPD/err"; ok $? "--eps with --model hertz is a usage error"
run $G stiffness --nu 0.3 --kt-only
[ $rc -eq 2 ]; ok $? "--nu and --kt-only exclude each other"
run $G linear --points 5 --delta0 2
[ $rc -eq 2 ] && [ "$(grep -c 'not an option of mode linear' "$TMPD/err")" -eq 2 ]; ok $? "every usage error is reported before exiting"
run $G nomode
[ $rc -eq 2 ]; ok $? "an unknown mode exits 2"
run $G
[ $rc -eq 2 ]; ok $? "no mode exits 2"
run $G linear -e 2
[ $rc -eq 2 ] && grep -q "outside" "$TMPD/err"; ok $? "--eps 2 is a usage error"
run $G hertz "$bc"
[ $rc -eq 2 ]; ok $? "hertz takes no FILE"
run $G integrals -m simpson
[ $rc -eq 2 ] && grep -q "Try 'granum moduli --help'" "$TMPD/err"; ok $? "an unknown method exits 2"
run $G linear -o "$TMPD/dir/none/x.tsv"
[ $rc -eq 1 ]; ok $? "an unwritable output exits 1"
# stiffness --legendre of a measured fabric: the linear model unless a Hertz
# state is given (the Hertz default added gamma/Delta0 = 0.2 of a strain
# nobody measured: an isotropic fabric gave C33/C11 = 1.27).  Isotropy
# (independent of either model's formulas): C33 = C11, C13 = C12,
# C44 = C66 = (C11 - C12)/2; and the same row as --model linear -e 0
run $G stiffness --legendre 0,0,0 --no-header
c11=$(cut -f 7 "$TMPD/out") c33=$(cut -f 8 "$TMPD/out") c13=$(cut -f 9 "$TMPD/out")
c44=$(cut -f 10 "$TMPD/out") c66=$(cut -f 11 "$TMPD/out") c12=$(cut -f 12 "$TMPD/out")
[ $rc -eq 0 ] && near "$c33" "$c11" 1e-14 && near "$c13" "$c12" 1e-14 \
  && near "$c44" "$(awk -v a="$c11" -v b="$c12" 'BEGIN { printf "%.17g", (a - b) / 2 }')" 1e-14 \
  && near "$c66" "$c44" 1e-14
ok $? "stiffness --legendre 0,0,0 (no --model): isotropic, C33 $c33 = C11 $c11"
run $G stiffness --model linear -e 0 --no-header
[ $rc -eq 0 ] && [ "$(cut -f 7-12 "$TMPD/out")" = "$(printf '%s\t' "$c11" "$c33" "$c13" "$c44" "$c66" | sed 's/\t$//')	$c12" ]
ok $? "... the same stiffness as --model linear -e 0"
run $G stiffness --legendre 0.1 -g 0.2 --no-header
[ $rc -eq 0 ] && [ "$(cut -f 1 "$TMPD/out")" = 0.2 ]
ok $? "--legendre with --gamma: the Hertz model at that state"
run $G stiffness --legendre 0.1 --model hertz
[ $rc -eq 2 ] && grep -q "needs the Hertz state" "$TMPD/err"
ok $? "--legendre --model hertz without --gamma or --state: exit 2"
done_testing
