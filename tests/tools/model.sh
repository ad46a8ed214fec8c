#!/bin/sh
# model.sh -- granum model: the man page's example outputs, the closed form
# against CVODE through the tool, the isotropic path against granum jam's
# Eq. 10, parameter provenance and overrides, --params FILE, --compare, and
# the error paths (usage 2, input 1, numerical 3).
. "$top_srcdir/tests/tools/lib.sh"
G="$GRANUM"
D="$top_srcdir/tests/data/model"
page="$top_srcdir/man/granum-model.1"

# the EXAMPLES' outputs as printed in the man page
ex() { # ex N: the output lines of example N (after its "$ granum" line)
  awk -v n="$1" '/^\.SH EXAMPLES/ {on=1} on && /^\$ granum/ {k++; grab = (k == n); next}
    on && grab && /^\.fi/ {grab = 0} on && grab {print}' "$page" |
    sed -e 's/\\-/-/g'
}
run sh -c "\"$G\" model --path d2 --points 3 --precision 5 --no-header | cut -f 1-9"
ex 1 > "$TMPD/ex1"
[ -s "$TMPD/ex1" ] && diff "$TMPD/out" "$TMPD/ex1" > /dev/null
ok $? "man page example 1 (full model, d2) output as printed"
run sh -c "\"$G\" model --path d2 --model reduced --points 3 --precision 5 --no-header | cut -f 1,5,7"
ex 2 > "$TMPD/ex2"
[ -s "$TMPD/ex2" ] && diff "$TMPD/out" "$TMPD/ex2" > /dev/null
ok $? "man page example 2 (reduced, closed form) output as printed"
run sh -c "\"$G\" model --path uniaxial --w 5 --strain 0.13 --load-only --points 3 --precision 4 --no-header | cut -f 3,4,7,9,20-22"
ex 3 > "$TMPD/ex3"
[ -s "$TMPD/ex3" ] && diff "$TMPD/out" "$TMPD/ex3" > /dev/null
ok $? "man page example 3 (uniaxial, Sec. 5.3) output as printed"

# closed form (auto) against CVODE at tight tolerances, d3 load/unload
"$G" model --path d3 --model reduced --points 51 --no-header > "$TMPD/c" 2>&1
"$G" model --path d3 --model reduced --points 51 --method cvode --rtol 1e-12 \
  --atol 1e-14 --no-header > "$TMPD/v" 2>&1
paste "$TMPD/v" "$TMPD/c" | awk -F'\t' '{print $7, $29; print $9, $31}' |
  near_rows 0 1e-10
ok $? "d3 reduced: CVODE (rtol 1e-12) = closed form to 1e-10 (s_dev, F_dev)"
grep -q '^# model: reduced.*method closed' "$TMPD/c" 2>/dev/null ||
  "$G" model --path d3 --model reduced --points 3 | grep -q '^# model: reduced.*method closed'
ok $? "--method auto picks the closed form on d3"

# iso path: P = p(nu) of granum jam -q state (Eq. 10)
"$G" model --path iso --strain 0.03 --load-only --points 5 --rtol 1e-11 \
  --atol 1e-14 --no-header | cut -f 4,5 > "$TMPD/iso"
nus=$(cut -f 1 "$TMPD/iso" | paste -sd, -)
"$G" jam -q state -p kumar2014:dev --w 1.5 --nu "$nus" --no-header | cut -f 7 > "$TMPD/jam"
paste "$TMPD/iso" "$TMPD/jam" | awk '{print $2, $3}' | near_rows 1e-9 0
ok $? "iso path: P = p(nu) of granum jam (Eq. 10) to 1e-9"

# provenance: every parameter, with its source
run "$G" model --p0 0.05 --points 3
grep -q '^# param: p0 = 0.05 (option --p0)' "$TMPD/out" &&
  grep -q '^# param: C1 = 8.5451 (set kumar2014:dev)' "$TMPD/out" &&
  grep -q '^# param: betaA = law: beta_A = beta_F' "$TMPD/out" &&
  grep -q '^# state laws: kumar-2014 Table A1' "$TMPD/out"
ok $? "provenance: each parameter's value and source"
# --params FILE (a granum fit --params-table row) and an unknown column
printf 'nuc\tnuc_err\tp0\tp0_err\tgamma_p\tchi2\n0.6444\t0\t0.05\t1e-3\t0.1\t1\n' > "$TMPD/par.tsv"
run "$G" model --params "$TMPD/par.tsv" --points 3
[ $rc -eq 0 ] && grep -q "^# param: p0 = 0.05 ($TMPD/par.tsv:2)" "$TMPD/out"
ok $? "--params FILE: values and file:line as the source"
printf 'p0\tbogus\n0.05\t1\n' > "$TMPD/bad.tsv"
run "$G" model --params "$TMPD/bad.tsv"
[ $rc -eq 1 ] && grep -q "unknown parameter column 'bogus'" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "--params FILE with an unknown column: exit 1, no output"
# every value of --params FILE in its option's domain (issue 9: C1 and
# alpha were taken as they were; the bounds are the options', man page)
for case in "C1 200 C1 \[0, 100\]" "alpha 3 alpha (0, 1\]" "alpha nan alpha (0, 1\]" \
  "nuc 1.5 nuc 0 < x < 1" "sdevmax_alpha inf sdevmax_alpha finite"; do
  set -- $case
  printf 'p0\t%s\n0.05\t%s\n' "$1" "$2" >"$TMPD/dom.tsv"
  run "$G" model --params "$TMPD/dom.tsv" --points 3
  [ $rc -eq 1 ] && [ "$(wc -l <"$TMPD/err")" -eq 1 ] && [ ! -s "$TMPD/out" ] \
    && grep -q "dom.tsv:2: parameter $1 = $2 is not .*$4" "$TMPD/err"
  ok $? "--params FILE with $1 = $2: exit 1, one line naming FILE:2 and $1 ($(cat "$TMPD/err"))"
done
# gamma_p's bound depends on nuc (cli_check_gamma_p): out of it in the
# file, an input error as the others (it was exit 2, a usage error)
printf 'nuc\tgamma_p\n0.6444\t2.3\n' >"$TMPD/dom.tsv"
run "$G" model --params "$TMPD/dom.tsv" --points 3
[ $rc -eq 1 ] && [ "$(wc -l <"$TMPD/err")" -eq 1 ] && [ ! -s "$TMPD/out" ] \
  && grep -q "dom.tsv:2: gamma_p = 2.3 is outside" "$TMPD/err"
ok $? "--params FILE with gamma_p 2.3 beyond 1/ln(1/nuc) = 2.27: exit 1 naming FILE:2 ($(cat "$TMPD/err"))"
run "$G" model --nuc 1.5 --points 3
[ $rc -eq 2 ] && grep -q "nuc.*volume fraction" "$TMPD/err"; ok $? "--nuc 1.5: usage error"
# an override changes the result: --alpha0 0 makes the full model reduced on d2
"$G" model --alpha0 0 --points 11 --rtol 1e-12 --atol 1e-14 --no-header | cut -f 7 > "$TMPD/a0"
"$G" model --model reduced --points 11 --no-header | cut -f 7 > "$TMPD/red"
paste "$TMPD/a0" "$TMPD/red" | near_rows 0 1e-10
ok $? "--alpha0 0: the full model is Eq. 16 on d2"

# cyclic: reversals found as roots, the table's d column flips
run "$G" model --path cyclic --cycles 2 --points 41 --method cvode
grep -q '^# cvode: .* 4 roots' "$TMPD/out"
ok $? "cyclic, 2 cycles: 4 reversals found by CVODE's rootfinding"

# --compare on the reduced model's own prediction, its columns renamed as
# granum state writes them (pnd = p = P, sqdev = sdev_stress, Fqdev =
# F_dev): the reduced model must give it back (dP_rel = ds = 0 to the 8
# digits kept)
run "$G" model --path uniaxial --model reduced --strain 0.05 --points 11 --precision 8 --no-header
awk -F'\t' 'BEGIN { OFS = "\t"; print "time", "eps_v", "eps_dev", "nu", "pnd", "p", "sqdev", "Fqdev" }
  { print $1, $2, $3, $4, $5, $5, $6, $9 }' "$TMPD/out" > "$TMPD/self.tsv"
run "$G" model --compare "$TMPD/self.tsv" --model reduced --no-header
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 21 ]; ok $? "--compare on the reduced model's own path: 21 rows"
awk -F'\t' '{print $26, 0}' "$TMPD/out" | near_rows 0 2e-8
ok $? "--compare, reduced on its own prediction: dP_rel = 0 (8 digits kept)"
awk -F'\t' 'NR > 1 {print $7, $24}' "$TMPD/out" | near_rows 1e-6 1e-9
ok $? "--compare: s_dev = s_dev_dem (sqdev/p) along the path"

# --compare on a real DEM run (tests/gen/model-uniaxial-dem.sh: granum dem
# uniaxial cycle of 1000 spheres -> granum state --k 1e5): the table feeds
# granum model as it is; the deviation line is there, finite, and equals
# the rms and max recomputed here from the printed columns
U="$D/uniaxial-state.tsv"
awk -F'\t' '/^#/ { next } !h { for (k = 1; k <= NF; k++) c[$k] = k; h = 1; next }
  !n0 { n0 = $c["nu"] } { printf "%.17g %s\n", log($c["nu"] / n0), $c["eps_v"] }' "$U" | near_rows 0 2e-10
ok $? "DEM state table: eps_v = ln(nu/nu0) on every row (10 digits of nu: within 2e-10)"
run "$G" model --compare "$U" --w 1.5 --state-params kumar2014:uni
[ $rc -eq 0 ] && [ "$(grep -c '^[0-9]' "$TMPD/out")" -eq "$(grep -c '^[0-9]' "$U")" ]
ok $? "--compare on the DEM table: exit 0, one row per snapshot"
dev=$(grep '^# deviation: ' "$TMPD/out")
[ -n "$dev" ]; ok $? "--compare: a '# deviation:' line"
set -- $(echo "$dev" | sed 's/.*rms dP_rel \([^,]*\), max |dP_rel| \([^ ]*\) at.*rms ds \([^,]*\), max |ds| \([^ ]*\) at.*/\1 \2 \3 \4/')
rp=$1 mp=$2 rs=$3 ms=$4
awk -F'\t' '/^#/ { next } !h { for (k = 1; k <= NF; k++) c[$k] = k; h = 1; next }
  ++r > 1 { p = $c["dP_rel"]; d = $c["ds"]; sp += p * p; ss += d * d; n++
            if (p < 0) p = -p; if (d < 0) d = -d; if (p > mp) mp = p; if (d > ms) ms = d }
  END { printf "%.17g %.17g %.17g %.17g\n", sqrt(sp / n), mp, sqrt(ss / n), ms }' "$TMPD/out" > "$TMPD/dev"
read -r ap amp as ams < "$TMPD/dev"
near "$rp" "$ap" 1e-12 && near "$mp" "$amp" 1e-12 && near "$rs" "$as" 1e-12 && near "$ms" "$ams" 1e-12
ok $? "the deviation line = the rms and max of dP_rel and ds over rows 2.. ($rp $mp $rs $ms)"
awk -F'\t' '/^#/ { next } !h { for (k = 1; k <= NF; k++) c[$k] = k; h = 1; next }
  { printf "%s %.17g\n", $c["ds"], $c["s_dev"] - $c["s_dev_dem"] }' "$TMPD/out" | near_rows 1e-15 1e-15
ok $? "ds = s_dev - s_dev_dem"
run "$G" model --compare "$U" --w 1.5 --state-params kumar2014:uni --deviation "$TMPD/dev.tsv" -o "$TMPD/cmp.tsv"
[ $rc -eq 0 ] && [ "$(value rows 1 "$TMPD/dev.tsv")" = "$(grep -c '^[0-9]' "$U")" ] &&
  near "$(value rms_dP_rel 1 "$TMPD/dev.tsv")" "$rp" 1e-15 && near "$(value max_dP_rel 1 "$TMPD/dev.tsv")" "$mp" 1e-15 &&
  near "$(value rms_ds 1 "$TMPD/dev.tsv")" "$rs" 1e-15 && near "$(value max_ds 1 "$TMPD/dev.tsv")" "$ms" 1e-15
ok $? "--deviation FILE: the line's numbers as a one-row table"
run "$G" model --path d2 --deviation "$TMPD/dev2.tsv"
[ $rc -eq 2 ] && [ ! -e "$TMPD/dev2.tsv" ]; ok $? "--deviation without --compare: usage error, no file"
# --skip-unjammed: with nuc = 0.75 the rows up to nu = 0.75 are left out
# (the laws have no pressure there; the DEM's P0 > 0 would be refused)
run "$G" model --compare "$U" --w 1.5 --nuc 0.75
[ $rc -eq 3 ]; ok $? "--compare from a row below the laws' nuc with P0 > 0: exit 3"
nskip=$(awk -F'\t' '/^#/ { next } !h { for (k = 1; k <= NF; k++) c[$k] = k; h = 1; next }
  $c["nu"] > 0.75 { print n + 0; exit } { n++ }' "$U")
run "$G" model --compare "$U" --w 1.5 --nuc 0.75 --skip-unjammed
[ $rc -eq 0 ] && grep -q "^# --skip-unjammed: the first $nskip rows left out" "$TMPD/out" &&
  [ "$(grep -c '^[0-9]' "$TMPD/out")" -eq $(( $(grep -c '^[0-9]' "$U") - nskip )) ] &&
  lt 0.75 "$(value nu 1 "$TMPD/out")"
ok $? "--skip-unjammed: the first $nskip rows (nu <= 0.75) left out, said, the path starts above nuc"
run "$G" model --compare "$U" --w 1.5 --nuc 0.9 --skip-unjammed
[ $rc -eq 1 ] && grep -q 'skip-unjammed: 0 of 37 rows above nuc' "$TMPD/err"; ok $? "--skip-unjammed with no row above nuc: exit 1, said"
run "$G" model --path d2 --skip-unjammed
[ $rc -eq 2 ]; ok $? "--skip-unjammed without --compare: usage error"
# the physics, on this run (a regression bound, the figures are in
# granum-model(1)): the pressure follows the DEM within 10 % everywhere,
# s_dev within 0.1 (of a ratio of order 0.1)
lt "$mp" 0.1 && lt "$ms" 0.1 && lt 0.001 "$rs"
ok $? "DEM uniaxial cycle: max |dP_rel| < 0.1, max |ds| < 0.1, and the model is not the data (rms ds > 0.001)"
run "$G" model --compare "$D/uniaxial-state.tsv" --path d2
[ $rc -eq 2 ]; ok $? "--compare with --path: usage error"
printf 'time\teps_v\teps_dev\n0\t0\t0\n1\t0\t0.1\n' > "$TMPD/nop.tsv"
run "$G" model --compare "$TMPD/nop.tsv"
[ $rc -eq 1 ] && grep -q "no column 'nu'" "$TMPD/err"; ok $? "--compare without nu: exit 1"

# a path FILE: exx eyy ezz; a non-monotonic time is an input error with the line
printf '# a uniaxial path\nt\texx\teyy\tezz\n0\t0\t0\t0\n1\t0\t0\t0.02\n2\t0\t0\t0.04\n' > "$TMPD/p.tsv"
run "$G" model --path "$TMPD/p.tsv" --no-header
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 3 ] &&
  [ "$(cut -f 2 "$TMPD/out" | tail -1)" = "0.04" ] &&
  [ "$(cut -f 3 "$TMPD/out" | tail -1)" = "0.04" ]
ok $? "path FILE with exx eyy ezz: eps_v = eps_dev = ezz, one row per row"
printf 't\teps_v\teps_dev\n0\t0\t0\n2\t0\t0.1\n1\t0\t0.2\n' > "$TMPD/nm.tsv"
run "$G" model --path "$TMPD/nm.tsv"
[ $rc -eq 1 ] && grep -q "nm.tsv:4: .*does not increase" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "non-monotonic path time: exit 1, FILE:LINE, no output"
printf 't\teps_v\teps_dev\n0\t0\t0\n1\t0\t0\n2\t0\t0.1\n' > "$TMPD/z.tsv"
run "$G" model --path "$TMPD/z.tsv" --no-header
[ $rc -eq 0 ] && [ "$(sed -n 1p "$TMPD/out" | cut -f 5,7)" = "$(sed -n 2p "$TMPD/out" | cut -f 5,7)" ]
ok $? "a zero strain increment: the state is held"

# below jamming; P0 > 0 there is a numerical-domain error (exit 3)
run "$G" model --nu0 0.6 --points 3 --no-header
[ $rc -eq 0 ] && [ "$(cut -f 5,18 "$TMPD/out" | sort -u)" = "$(printf '0\t0')" ]
ok $? "nu0 < nuc: P = 0, jammed = 0"
run "$G" model --nu0 0.6 --P0 0.01
[ $rc -eq 3 ] && grep -q "not jammed" "$TMPD/err"; ok $? "P0 > 0 below jamming: exit 3"

# usage errors
for bad in "--method closed" "--method closed --model reduced --path uniaxial" \
           "--model none" "--form x" "--lmm rk4" "--rtol 0" "--cycles 2" \
           "--points 1" "--w 0.5" "--bogus" "--gamma-p 2.3" "--gamma-p -1e300" \
           "--c1 101" "--alpha 1.5" "--alpha 1e300"; do
  run "$G" model $bad
  [ $rc -eq 2 ] && grep -q "Try 'granum model --help'" "$TMPD/err"
  ok $? "usage error: $bad"
done
# a CVODE failure: exit 3 with the flag name
run "$G" model --path uniaxial --rtol 1e-300 --atol 1e-300 --method cvode
[ $rc -eq 3 ] && grep -q "CV_" "$TMPD/err" && [ ! -s "$TMPD/out" ]
ok $? "CVODE failure: exit 3 with its flag name, no output"
diag "$TMPD/err"
done_testing
