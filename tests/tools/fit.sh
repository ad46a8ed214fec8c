#!/bin/sh
# fit.sh -- granum fit: round trips through granum jam, the Table A1 refit,
# noisy data within the reported errors, column selection, every exit status.
. "$top_srcdir/tests/tools/lib.sh"
A1="$top_srcdir/share/data/kumar2014-tableA1-uni.tsv"

# nuc-w: the curve of Eq. 11 with Table 2 UNI gives Table 2 back
"$GRANUM" jam --mode uni --w 1.3:10:0.1 > "$TMPD/nuc.tsv"
run "$GRANUM" fit --law nuc-w --params-table "$TMPD/nuc.tsv"
ok $rc "nuc-w fit of granum jam's table"
near "$(column nuc0 "$TMPD/out")" 0.6394 1e-12; ok $? "nuc0 = 0.6394 recovered"
near "$(column nuc_inf "$TMPD/out")" 0.6675 1e-12; ok $? "nuc_inf = 0.6675 recovered"
hdr=$(grep -v '^#' "$TMPD/out" | head -1)
[ "$hdr" = "$(printf 'nuc0\tnuc0_err\tnuc_inf\tnuc_inf_err\tchi2\tdof\tchi2_dof')" ]
ok $? "params-table columns"
# Table A1 UNI, w > 1.2 (kumar-2014 Fig. 7), from stdin: numpy lstsq gives
# (tests/gen/fit_ref.py)
# 0.63946336 +- 0.00048468, 0.66756723 +- 0.00028828
{ grep '^#' "$A1"; grep -v '^#' "$A1" | awk 'NR == 1 || $1 > 1.2'; } > "$TMPD/a1.tsv"
run sh -c "\"$GRANUM\" fit --law nuc-w --params-table < \"$TMPD/a1.tsv\""
ok $rc "Table A1 UNI from stdin"
near "$(column nuc0 "$TMPD/out")" 0.63946336 2e-8; ok $? "nuc0 as numpy's lstsq"
near "$(column nuc_inf_err "$TMPD/out")" 0.00028828 1e-4; ok $? "err(nuc_inf) as numpy's"
grep -q '^# points: 10 used, 0 skipped' "$TMPD/out"; ok $? "10 rows used"

# state laws of Table A1 ISO w = 2, fitted back (nan rows skipped)
"$GRANUM" jam -q state -p kumar2014:iso --w 2 --nu 0.6:0.85:0.005 > "$TMPD/st.tsv"
run "$GRANUM" fit --law cstar --fix nuc=0.6577 --free alpha --params-table "$TMPD/st.tsv"
ok $rc "cstar with alpha free"
near "$(column C1 "$TMPD/out")" 8.8795 1e-10; ok $? "C1 = 8.8795 recovered"
near "$(column alpha "$TMPD/out")" 0.6 1e-10; ok $? "alpha = 0.6 recovered"
grep -q '^# points: 39 used, 12 skipped' "$TMPD/out"; ok $? "rows below jamming skipped and counted"
run "$GRANUM" fit --law pstar --params-table "$TMPD/st.tsv"
near "$(column nuc "$TMPD/out")" 0.6577 1e-10; ok $? "pstar: nuc recovered"
near "$(column gamma_p "$TMPD/out")" 0.1299 1e-8; ok $? "pstar: gamma_p recovered"
run "$GRANUM" fit --law rattlers --fix nuc=0.6577 --curve 7 "$TMPD/st.tsv"
ok $rc "rattlers with --curve"
[ "$(column fit "$TMPD/out" | wc -l)" -eq 7 ]; ok $? "--curve 7 gives 7 rows"
near "$(column fit "$TMPD/out" | head -1)" "$(awk 'BEGIN { printf "%.17g", 0.065 * exp(-28.6337 * (0.66 / 0.6577 - 1)) }')" 1e-9
ok $? "the curve is Eq. 13 with the fitted parameters"

# noisy Eq. 16 data with a sigma column: within 3 reported errors
awk 'BEGIN { print "# synthetic s_dev: Qmax 0.12, Q0 0.01, beta 25, noise +-0.003";
  print "eps_dev\tsdev\tsd"; s = 0.003;
  for (i = 0; i < 60; i++) { e = 0.4 * i / 59;
    n = s * 1.7 * sin(i * 12.9898 + 78.233);   # deterministic, zero-mean-ish
    printf "%.17g\t%.17g\t%g\n", e, 0.12 - 0.11 * exp(-25 * e) + n, s } }' > "$TMPD/ev.tsv"
run "$GRANUM" fit --law evolution --sigma sd --params-table "$TMPD/ev.tsv"
ok $rc "weighted evolution fit"
for pv in Qmax:0.12 Q0:0.01 beta:25; do
  p=${pv%%:*}; t=${pv#*:}
  v=$(column "$p" "$TMPD/out"); e=$(column "${p}_err" "$TMPD/out")
  finite "$v" "$e" && gt "$e" 0 && near_abs "$v" "$t" "$(awk -v e="$e" 'BEGIN { printf "%.17g", 3 * e }')"
  ok $? "$p = $v within 3 x $e of $t"
done
run "$GRANUM" fit --law evolution --y sdev --x eps_dev "$TMPD/ev.tsv"
grep -q 'unweighted, errors scaled by chi2/dof' "$TMPD/out"; ok $? "without --sigma: errors from the scatter"
hdr=$(grep -v '^#' "$TMPD/out" | head -1)
[ "$hdr" = "$(printf 'eps_dev\tsdev\tfit\tresidual')" ]
ok $? "data-point output has the columns eps_dev sdev fit residual"
# residual = y - fit on every row
grep -v '^#' "$TMPD/out" | awk -F'\t' 'NR > 1 { printf "%s %.17g\n", $4, $2 - $3 }' |
  near_rows 0 1e-15; ok $? "residual = sdev - fit on every row"

# errors
run "$GRANUM" fit --law evolution --y nosuch "$TMPD/ev.tsv"
[ $rc -eq 1 ] && grep -q "ev.tsv:[0-9][0-9]*: no column 'nosuch' (columns: eps_dev sdev sd)" "$TMPD/err"; ok $? "missing column: exit 1, the columns there are"
: > "$TMPD/void.tsv"
run "$GRANUM" fit --law evolution "$TMPD/void.tsv"
[ $rc -eq 1 ] && grep -q "void.tsv: empty input" "$TMPD/err"; ok $? "empty input: exit 1"
printf 'w\tnuc\n2\t0.65\n0.5\t0.64\n3\t0.66\n4\t0.665\n' > "$TMPD/w.tsv"
run "$GRANUM" fit --law nuc-w "$TMPD/w.tsv"
[ $rc -eq 1 ] && grep -q "w.tsv:3: nuc-w fit: .*w < 1" "$TMPD/err" && [ ! -s "$TMPD/out" ]; ok $? "w < 1 in the data: exit 1 with FILE:LINE"
printf 'eps_dev\tsdev\tsd\n0\t0.1\t1\n0.1\tinf\t1\n' > "$TMPD/inf.tsv"
run "$GRANUM" fit --law evolution --sigma sd "$TMPD/inf.tsv"
[ $rc -eq 1 ] && grep -q "inf.tsv:3: column 'sdev': inf is not finite" "$TMPD/err"; ok $? "infinite value: exit 1, FILE:LINE and column"
printf 'eps_dev\tsdev\tsd\n0\t0.1\t1\n0.1\t0.2\t0\n' > "$TMPD/sd0.tsv"
run "$GRANUM" fit --law evolution --sigma sd "$TMPD/sd0.tsv"
[ $rc -eq 1 ] && grep -q "sd0.tsv:3: column 'sd': the standard deviation 0 is not > 0" "$TMPD/err"; ok $? "sigma = 0: exit 1, FILE:LINE"
run "$GRANUM" fit --law evolution --curve 5 --params-table "$TMPD/ev.tsv"
[ $rc -eq 2 ]; ok $? "--curve with --params-table: exit 2"
run "$GRANUM" fit --law evolution -q "$TMPD/ev.tsv"
[ $rc -eq 2 ] && grep -q "^granum fit: unknown option '-q'" "$TMPD/err"; ok $? "unknown option: exit 2, named"
printf 'eps_dev\tsdev\n0\t0.1\n0.1\tx\n' > "$TMPD/bad.tsv"
run "$GRANUM" fit --law evolution "$TMPD/bad.tsv"
[ $rc -eq 1 ] && grep -q "bad.tsv:3:" "$TMPD/err"; ok $? "malformed field: exit 1 with FILE:LINE"
run "$GRANUM" fit "$TMPD/ev.tsv"
[ $rc -eq 2 ]; ok $? "no --law: exit 2"
run "$GRANUM" fit --law cstar "$TMPD/st.tsv"
[ $rc -eq 2 ] && grep -q "give it with --fix nuc=VALUE" "$TMPD/err"; ok $? "held nuc without a value: exit 2"
run "$GRANUM" fit --law cstar --fix foo=1 "$TMPD/st.tsv"
[ $rc -eq 2 ]; ok $? "unknown parameter: exit 2"
awk 'BEGIN { print "eps_dev\tsdev"; for (i = 0; i < 10; i++) printf "%g\t%.17g\n", 0.01 * i, 0.009 + 0.001 * exp(0.5 * i) }' > "$TMPD/div.tsv"
run "$GRANUM" fit --law evolution --start Qmax=0,beta=-10 "$TMPD/div.tsv"
[ $rc -eq 3 ] && grep -q "fit failed.*beta < 0" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "fit outside the domain: exit 3, reason, no table"
run "$GRANUM" fit --law evolution --maxiter 1 --start beta=0.001 "$TMPD/ev.tsv"
[ $rc -eq 3 ] && grep -q "no convergence" "$TMPD/err"; ok $? "no convergence: exit 3"
printf 'eps_dev\tsdev\n0\t0.1\n0.1\t0.2\n' > "$TMPD/two.tsv"
run "$GRANUM" fit --law evolution "$TMPD/two.tsv"
[ $rc -eq 1 ] && grep -q "too few points" "$TMPD/err"; ok $? "too few points: exit 1"
# issue 9: pstar on a constant nu used to report "converged" with exit 0
# (errors 1e5 times the values): p0, gamma_p and nuc are not separable when
# every x = ln(nu/nuc) is the same -- exit 3, the reason, no table
printf 'nu\tp\tC\n0.70\t0.01\t6.1\n0.70\t0.011\t6.2\n0.70\t0.012\t6.3\n0.70\t0.0105\t6.2\n0.70\t0.0108\t6.25\n' > "$TMPD/const.tsv"
run "$GRANUM" fit --law pstar "$TMPD/const.tsv"
[ $rc -eq 3 ] && grep -q "do not determine" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "pstar on a constant nu: exit 3, 'do not determine', no table"
run "$GRANUM" fit --law pstar --fix nuc=0.64,gamma_p=0 "$TMPD/const.tsv"
[ $rc -eq 0 ] && finite "$(sed -n 's/^# param: p0 = \([^ ]*\) .*/\1/p' "$TMPD/out")"
ok $? "... with nuc and gamma_p held, p0 alone is fitted (exit 0)"
# a granum state table without --k: its pnd is nan in every row, so every
# row is skipped; the message says so instead of only "too few points"
printf 'step\tnu\tC\tp\tpnd\n0\t0.64\t6\t3.8\tnan\n1\t0.65\t6.2\t4.1\tnan\n2\t0.66\t6.4\t4.3\tnan\n3\t0.67\t6.5\t4.6\tnan\n' >"$TMPD/st-nok.tsv"
run "$GRANUM" fit --law pstar --y pnd "$TMPD/st-nok.tsv"
[ $rc -eq 1 ] && oneline "$TMPD/err" "pstar fit failed (0 points; 4 rows skipped for a missing value, nan, in nu, pnd, C): too few points"
ok $? "every row nan in pnd: exit 1, the message counts the 4 skipped rows and names the columns ($(cat "$TMPD/err"))"
# an ill-determined fit (granum-fit(1), EXIT STATUS 3): 5 points of Eq. 11
# within dw 1e-5, scatter 1e-5, exited 0 with nuc0 = 0.64 +- 2.13; the
# error against the closed form of the line nuc = nuc_inf + (nuc0 -
# nuc_inf) f, f = 3 w^-2 - 2 w^-3, at f = 1 (awk)
awk 'BEGIN { print "w\tnuc"; for (i = 0; i < 5; i++) { w = 2 + 2.5e-6 * i; f = 3 / (w * w) - 2 / (w * w * w); printf "%.17g\t%.17g\n", w, 0.67 - 0.03 * f + (i % 2 ? -1e-5 : 1e-5) } }' > "$TMPD/narrow.tsv"
run "$GRANUM" fit --law nuc-w "$TMPD/narrow.tsv"
[ $rc -eq 3 ] && grep -q "do not determine parameter 'nuc0'" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "nuc-w on 5 points within dw 1e-5: exit 3, nuc0 named, no table"
run "$GRANUM" fit --law nuc-w --max-rel-err inf --params-table --no-header "$TMPD/narrow.tsv"
err0=$(awk 'NR > 1 { n++; y[n] = $2; f[n] = 3 / ($1 * $1) - 2 / ($1 * $1 * $1); fb += f[n]; yb += y[n] } END { fb /= n; yb /= n; for (i = 1; i <= n; i++) { sff += (f[i] - fb) ^ 2; sfy += (f[i] - fb) * (y[i] - yb) } b = sfy / sff; a = yb - b * fb; for (i = 1; i <= n; i++) rss += (y[i] - a - b * f[i]) ^ 2; printf "%.10g", sqrt(rss / (n - 2) * (1 / n + (1 - fb) ^ 2 / sff)) }' "$TMPD/narrow.tsv")
[ $rc -eq 0 ] && near "$(cut -f 2 "$TMPD/out")" "$err0" 1e-6
ok $? "... --max-rel-err inf: exit 0, nuc0_err $(cut -f 2 "$TMPD/out") = closed form $err0"
run "$GRANUM" fit --law nuc-w --max-rel-err 0 "$TMPD/narrow.tsv"
[ $rc -eq 2 ]; ok $? "--max-rel-err 0: exit 2"
awk 'BEGIN { print "eps_dev\tsdev"; for (i = 0; i < 30; i++) { x = 0.3 * i / 29; printf "%.17g\t%.17g\n", x, 0.12 - 0.12 * exp(-25 * x) + 0.004 * sin(7.3 * i) } }' > "$TMPD/q0.tsv"
run "$GRANUM" fit --law evolution --params-table --no-header "$TMPD/q0.tsv"
[ $rc -eq 0 ] && awk '{ exit !($4 > ($3 < 0 ? -$3 : $3) && $4 < 0.01) }' "$TMPD/out"
ok $? "evolution from Q0 = 0: exit 0 with Q0 = $(cut -f 3 "$TMPD/out") +- $(cut -f 4 "$TMPD/out") (small, seen on its own: not ill-determined)"
done_testing
