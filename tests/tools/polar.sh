#!/bin/sh
# polar.sh -- granum polar rose|fit|pdf|sizes on the test dumps: the
# normalisation of the rose, eps2 of the moment method against granum
# state's fabric (an independent code path: (15/4)(Fzz - 1/3)), the
# failure cases (no eigen-axis, empty cone, mu = 0), usage and input errors.
. "$top_srcdir/tests/tools/lib.sh"
ex="$top_srcdir/tests/data/state-random.dump"
iso="$top_srcdir/tests/data/polar/isotropic.dump"

run "$GRANUM" polar rose --bins 9 "$ex"
ok $rc "rose exits 0"
grep -q '^# theta: .*folded onto \[0, 90\] degrees' "$TMPD/out"; ok $? "the header says theta is folded"
[ "$(grep -c '^# block: step' "$TMPD/out")" -eq 3 ]; ok $? "one block per snapshot (3)"
# per block: sum of frac = 1 and sum of P * 2 (cos lo - cos hi) = 1
awk -F'\t' '/^#/ || NF == 0 { next } $1 == "step" { next }
  { pi = atan2(0, -1); d = cos($3 * pi / 180) - cos($4 * pi / 180);
    f[$1] += $7; p[$1] += $8 * 2 * d }
  END { for (s in f) print f[s], 1; for (s in p) print p[s], 1 }' "$TMPD/out" > "$TMPD/sums"
near_rows 1e-12 0 < "$TMPD/sums"; ok $? "rose: sum of frac = 1 and sum of P g dx = 1 in every block"
cnt=$(awk -F'\t' '/^#/ || NF == 0 || $1 == "step" { next } $1 == 10 { n += $6 } END { print n }' "$TMPD/out")
near "$cnt" 179 0; ok $? "rose: the counts of step 10 add up to its 179 contacts with a direction"

run "$GRANUM" polar rose --binning height --bins 4 --only step,bin,theta_lo,theta_hi "$ex"
near "$(value theta_hi 1 "$TMPD/out")" 41.409622109270856 1e-13; ok $? "height bins: the first ends at acos(3/4)"

# eps2 of the moment method = (15/4)(Fzz - 1/3) of granum state's fabric
"$GRANUM" state --only Fzz --no-header "$ex" > "$TMPD/fzz"
"$GRANUM" polar fit --methods moment --order 6 --only eps2 --no-header "$ex" > "$TMPD/eps2"
paste "$TMPD/eps2" "$TMPD/fzz" | awk '{ printf "%.17g %.17g\n", $1, 3.75 * ($2 - 1/3) }' > "$TMPD/pairs"
near_rows 1e-12 1e-15 < "$TMPD/pairs"; ok $? "fit: moment eps2 = (15/4)(Fzz - 1/3) of granum state on every snapshot"

run "$GRANUM" polar fit --mu 0.3 --quantities contacts,fn,psi "$ex"
ok $rc "fit with forces exits 0"
[ "$(grep -v '^#' "$TMPD/out" | awk -F'\t' 'NR > 1' | wc -l)" -eq 36 ]; ok $? "fit: 3 snapshots x 3 quantities x 4 methods rows"
awk -F'\t' '/^#/ || $1 == "step" { next } $4 != $5 { bad = 1 } END { exit bad }' "$TMPD/out"; ok $? "fit --order auto: order = order_auto on every row"
run "$GRANUM" polar fit --order 4 --methods m2 --only order,eps6,eps6_err --no-header "$ex"
[ "$(sort -u "$TMPD/out")" = "$(printf '4\t0\t0')" ]; ok $? "fit --order 4: eps6 = 0 with error 0"

# failure cases
run "$GRANUM" polar fit --axis fabric --methods moment --only flags,eps2 --no-header "$iso"
[ "$(cut -f1 "$TMPD/out")" = 64 ] && grep -q nan "$TMPD/out"; ok $? "isotropic fabric: no major axis, nan with flag 64"
run "$GRANUM" polar pdf --chi 1 --bins 3 --only Pn_all,Pn_3,frac_3,flags --no-header "$ex"
awk -F'\t' 'NF == 0 || /^#/ { next } $2 != "nan" || $3 != 0 || $4 != 128 || $1 == "nan" { bad = 1 } END { exit bad }' "$TMPD/out"; ok $? "pdf --chi 1: empty cones (nan, fraction 0, flag 128), all contacts still counted"
run "$GRANUM" polar pdf --bins 50 --fmax 1000 "$ex"
awk -F'\t' '/^#/ || NF == 0 || $1 == "step" { next } { s[$1] += $6 * ($4 - $3) } END { for (k in s) print s[k], 1 }' "$TMPD/out" > "$TMPD/sums"
near_rows 1e-12 0 < "$TMPD/sums"; ok $? "pdf: sum of Pn_all df = 1 when the range holds every force"
run "$GRANUM" polar sizes --bins 3 "$iso"
ok $rc "sizes of equal spheres exits 0"
[ "$(awk -F'\t' '!/^#/ && NF && $1 != "step" { print $NF }' "$TMPD/out" | sort -u | tr '\n' ' ')" = "512 513 " ]; ok $? "equal radii: one class (flag 512), the others empty (513)"

# usage and input errors
run "$GRANUM" polar rose --mu 0 "$ex"
[ $rc -eq 2 ] && grep -q "undefined for mu = 0" "$TMPD/err"; ok $? "--mu 0: exit 2, psi undefined"
run "$GRANUM" polar "$ex"
[ $rc -eq 2 ]; ok $? "no mode: exit 2"
run "$GRANUM" polar spin "$ex"
[ $rc -eq 2 ] && grep -q "'spin' is not a mode" "$TMPD/err"; ok $? "unknown mode: exit 2"
run "$GRANUM" polar rose --chi 0.5 "$ex"
[ $rc -eq 2 ] && grep -q "does not apply to granum polar rose" "$TMPD/err"; ok $? "a pdf option with rose: exit 2"
run "$GRANUM" polar fit --quantities psi "$ex"
[ $rc -eq 2 ]; ok $? "fit psi without --mu: exit 2"
run "$GRANUM" polar fit --order 3 "$ex"
[ $rc -eq 2 ]; ok $? "--order 3: exit 2"
run "$GRANUM" polar rose --only P,nope "$ex"
[ $rc -eq 2 ]; ok $? "--only with an unknown column: exit 2"
head -300 "$ex" > "$TMPD/cut.dump"
run "$GRANUM" polar fit -o "$TMPD/fit.tsv" "$TMPD/cut.dump"
[ $rc -eq 1 ] && grep -q "cut.dump:" "$TMPD/err" && [ ! -e "$TMPD/fit.tsv" ]; ok $? "a truncated dump: exit 1 with FILE:LINE, -o not written"
run "$GRANUM" polar fit "$TMPD/cut.dump"
tail -1 "$TMPD/out" | grep -q '^# incomplete:'; ok $? "a truncated dump: stdout ends with # incomplete:"
done_testing
