#!/bin/sh
# jam.sh -- granum jam: columns, values against closed forms computed here
# with awk (independently of libgranum), parameter sets, errors.
. "$top_srcdir/tests/tools/lib.sh"

# nuc: Eq. 11 with Table 2 (ISO 0.6453, 0.6710) against awk's closed form
run "$GRANUM" jam --w 1:5:0.5
ok $rc "nuc mode runs"
hdr=$(grep -v '^#' "$TMPD/out" | head -1)
[ "$hdr" = "$(printf 'w\tnuc')" ]; ok $? "nuc columns are 'w nuc'"
n=$(column w "$TMPD/out" | wc -l); [ "$n" -eq 9 ]; ok $? "range 1:5:0.5 gives 9 rows ($n)"
grep -v '^#' "$TMPD/out" | awk -F'\t' 'NR > 1 {
  a = 0.6453; b = 0.6710; w = $1; printf "%s %.17g\n", $2, b - (b - a) * (3 / w^2 - 2 / w^3) }' |
  near_rows 0 1e-15; ok $? "nuc(w) equals Eq. 11 with Table 2 ISO"
grep -q '^# parameters: nuc0 = 0.6453' "$TMPD/out"; ok $? "provenance names the parameters"
for m in uni:0.6394 dev:0.6381 ol2012:0.65; do
  run "$GRANUM" jam --mode "${m%%:*}" --w 1 --no-header
  v=$(cut -f2 "$TMPD/out"); near "$v" "${m#*:}" 1e-15; ok $? "mode ${m%%:*}: nuc(1) = nuc0 = ${m#*:}"
done
run "$GRANUM" jam --mode dev --w 2 --no-header
near "$(cut -f2 "$TMPD/out")" 0.6514 1e-14; ok $? "dev nuc(2) = (nuc0 + nuc_inf)/2 = 0.6514"
run "$GRANUM" jam --w 0.5
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum jam: --w: '0.5' is not a width >= 1" "$TMPD/err"
ok $? "w < 1 is a usage error: exit 2 ($rc), named, no table"
for args in "--w nan" "--w 2,nan" "-q state --nuc 0.65 --nu 0.7,nan" "-q evolution --w 3 --nu 0.7 --eps-dev -0.1" \
            "-q wc-flow --sigma 0,1" "-q wc-stress --phi 0.57 --gdot -1" "-q eta-mu --muc -1" \
            "-q eta-mu --eta-scale 0" "-q state -p kumar2014:iso --w 2 --nu 0.7 --g3 0.5" \
            "-q wc-flow --lambda 0" "-q nuc --nu 0.7" "-q nuc --interp" "-q nuc --g3 1.2" \
            "-q wc-phase --phi 0.57" "-q state -p imole2013:uni --w 2" \
            "-q qlaws --qparams imole2013 --nuc 0.66 --w 3" "-q wc-flow --sigma 1 --sigma-log 1:2:3" \
            "-x" "--nu"; do
  run "$GRANUM" jam $args
  [ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && has "$TMPD/err" "granum jam: *" "*Try 'granum jam --help'*"
  ok $? "usage error exits 2 with a message: jam $args"
done
run "$GRANUM" jam -q nuc --phi 0.5 --p0 1
[ "$(grep -c 'does not apply to --quantity nuc' "$TMPD/err")" -eq 2 ]; ok $? "every option that does not apply is named"
run "$GRANUM" jam --mode foo
[ $rc -eq 2 ] && grep -q "Try 'granum jam --help'" "$TMPD/err"; ok $? "bad mode is a usage error"
run "$GRANUM" jam --nu 0.7 --mode iso --quantity state
[ $rc -eq 2 ]; ok $? "--mode with state is a usage error"

# state: Table A1 ISO w = 2 at nu = 0.70 vs mpmath (tests/gen/jam_ref.py)
run "$GRANUM" jam -q state -p kumar2014:iso --w 2 --nu 0.65,0.70 --g3 1.25
ok $rc "state with kumar2014:iso w = 2"
near "$(column C "$TMPD/out" | sed -n 2p)" 7.6320152226434522423 1e-14; ok $? "C at 0.70 vs mpmath"
near "$(column p "$TMPD/out" | sed -n 2p)" 0.021494610839781884481 1e-13; ok $? "p at 0.70 vs mpmath"
near "$(column B "$TMPD/out" | sed -n 2p)" 0.4177123648786807531 1e-13; ok $? "B at 0.70 vs mpmath.diff"
near "$(column Fv "$TMPD/out" | sed -n 2p)" "$(awk 'BEGIN { printf "%.17g", 1.25 * 0.70 * 7.6320152226434522423 }')" 1e-14
ok $? "Fv = g3 nu C"
[ "$(column cstar "$TMPD/out" | sed -n 1p)" = nan ]; ok $? "below jamming (0.65 < 0.6577): nan"
grep -q 'row w = 2' "$TMPD/out" && ! grep -q interpolated "$TMPD/out"; ok $? "provenance: Table A1 row, not interpolated"
hdr=$(grep -v '^#' "$TMPD/out" | head -1)
[ "$hdr" = "$(printf 'nu\teps_v\tcstar\tphi_r\tC\tpstar\tp\tB\tFv')" ]
ok $? "state has the documented columns, in order"
run "$GRANUM" jam -q state -p kumar2014:iso --w 2.2 --nu 0.7
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "not a row" "$TMPD/err"; ok $? "w = 2.2 without --interp: exit 2, no table"
run "$GRANUM" jam -q state -p kumar2014:iso --w 2.2 --interp --nu 0.7
ok $rc "w = 2.2 with --interp"
grep -q 'interpolated linearly in w = 2.2 between rows w = 2 and w = 2.5' "$TMPD/out"; ok $? "provenance says interpolated"
run "$GRANUM" jam -q state -p imole2013:uni --nu 0.7 --precision 17
ok $rc "imole2013:uni set"
# the slides' UNI row: C1 8.37, alpha 0.5998, nuc_C 0.6625 -> C* by awk
near "$(column cstar "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 6 + 8.37 * ((0.7 - 0.6625) / 0.6625)^0.5998 }')" 1e-13
ok $? "imole2013:uni C* = 6 + 8.37 (nu/0.6625 - 1)^0.5998"
run env GRANUM_DATADIR="$top_srcdir/share/data" "$GRANUM" jam -q state -p kumar2014:uni --w 3 --nu 0.7
ok $rc "GRANUM_DATADIR is honoured"
grep -q "$top_srcdir/share/data/kumar2014-tableA1-uni.tsv" "$TMPD/out"; ok $? "and named in the provenance"
# no build-tree fallback: a GRANUM_DATADIR without the tables is an input
# error naming the file looked for
run env GRANUM_DATADIR=/nonexistent "$GRANUM" jam -q state -p kumar2014:uni --w 3 --nu 0.7
[ $rc -eq 1 ] && grep -q '/nonexistent/kumar2014-tableA1-uni.tsv' "$TMPD/err"
ok $? "a GRANUM_DATADIR without the tables: exit 1 naming the file"
# the installed binary carries no build-tree path (the source tree's name
# is nowhere in the library or the program)
if command -v strings >/dev/null 2>&1; then
  lib=$(ls "$top_builddir"/lib/.libs/libgranum.so.* 2>/dev/null | head -n 1)
  bin="$top_builddir/tools/.libs/granum"; [ -f "$bin" ] || bin="$top_builddir/tools/granum"
  n=$(cat "$lib" "$bin" | strings | grep -c "$(cd "$top_srcdir" && pwd)/share")
  [ "$n" -eq 0 ]; ok $? "no source-tree path compiled into libgranum or granum"
else
  skip "strings not installed"
fi

# g3 of the uniform radius distribution, w = 2: mpmath quadrature of the
# slides' integral gives 1.10986939480722134314
run "$GRANUM" jam -q state -p kumar2014:iso --w 2 --nu 0.70 --g3 exact
fv=$(column Fv "$TMPD/out"); cc=$(column C "$TMPD/out")
near "$(awk -v f="$fv" -v c="$cc" 'BEGIN { printf "%.17g", f / (0.70 * c) }')" 1.10986939480722134314 1e-10
ok $? "--g3 exact: F_v/(nu C) = g3(w = 2) of mpmath"
grep -q 'g3 = 1.109869395 from the uniform radius distribution' "$TMPD/out"; ok $? "and the provenance says where g3 came from"
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.7 --g3 exact
[ $rc -eq 2 ]; ok $? "--g3 exact without --w: usage error"

# qlaws and evolution: Eq. 19 at w = 3 by awk
run "$GRANUM" jam -q qlaws --w 3 --nu 0.7
nuc=$(awk 'BEGIN { printf "%.17g", 0.6647 - (0.6647 - 0.6381) * (3 / 9 - 2 / 27) }')
near "$(column sdevmax "$TMPD/out")" "$(awk -v c="$nuc" 'BEGIN { printf "%.17g", -1 + 1.7 * c + 0.11 * exp(-12 * (0.7 / c - 1)) }')" 1e-13
ok $? "s_dev^max by Eq. 19 at w = 3"
near "$(column betaf "$TMPD/out")" "$(awk -v c="$nuc" 'BEGIN { printf "%.17g", 72 * exp(-6 * (0.7 / c - 1)) }')" 1e-13
ok $? "beta_F by Eq. 19 at w = 3"
run "$GRANUM" jam -q qlaws --qparams kumar2014 --w 3 --nu 0.7
near "$(column fdevmax "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 0.1789 * exp(-4.8 * (0.7 / 0.6587 - 1)) }')" 1e-13
ok $? "F_dev^max with Table 3's w = 3 row"
run "$GRANUM" jam -q evolution --qparams imole2013 --nuc 0.6581 --nu 0.7 --eps-dev 0,0.05 --sdev0 0.02
ok $rc "evolution with the slides' calibration"
near "$(column sdev "$TMPD/out" | sed -n 1p)" 0.02 1e-15; ok $? "s_dev(0) = s_dev^0"
ref=$(awk 'BEGIN { u = 0.7 / 0.6581 - 1; sm = 0.1137 + 0.09166 * exp(-7.916 * u);
  b = 30.76 + 57.00 * exp(-16.86 * u); printf "%.17g", sm - (sm - 0.02) * exp(-b * 0.05) }')
near "$(column sdev "$TMPD/out" | sed -n 2p)" "$ref" 1e-13; ok $? "s_dev(0.05) by Eqs. 16, 18"
run "$GRANUM" jam -q evolution --nu 0.6 --w 3
[ $rc -eq 3 ]; ok $? "evolution below jamming exits 3"

# Wyart-Cates
run "$GRANUM" jam -q wc-dst --phi 0.56,0.57,0.60
ok $rc "wc-dst runs"
[ "$(column n_dst "$TMPD/out" | tr '\n' ' ')" = "0 2 1 " ]; ok $? "DST stresses: none, two (S-curve), one"
s1=$(column sigma_dst1 "$TMPD/out" | sed -n 2p); s2=$(column sigma_dst2 "$TMPD/out" | sed -n 2p)
g1=$(column gdot_dst1 "$TMPD/out" | sed -n 2p); g2=$(column gdot_dst2 "$TMPD/out" | sed -n 2p)
gt "$g1" "$g2"; ok $? "S-shape: gdot falls between the DST stresses"
# the closed form phi_DST = phi0 - (phi0 - phim) e^-x (1 + 2x), x = sigma*/sigma
for s in "$s1" "$s2"; do
  p=$(awk -v s="$s" 'BEGIN { x = 1 / s; printf "%.17g", 0.64 - 0.06 * exp(-x) * (1 + 2 * x) }')
  near "$p" 0.57 1e-12; ok $? "DST stress $s lies on phi_DST(sigma) = 0.57"
done
sj=$(column sigma_sj "$TMPD/out" | sed -n 3p)
near "$sj" "$(awk 'BEGIN { printf "%.17g", 1 / -log((0.64 - 0.60) / 0.06) }')" 1e-12
ok $? "shear-jamming stress at 0.60 = sigma*/(-ln r)"
gm=$(awk -v a="$g1" -v b="$g2" 'BEGIN { printf "%.17g", sqrt(a * b) }')
run "$GRANUM" jam -q wc-stress --phi 0.57 --gdot "$gm"
[ "$(column n "$TMPD/out")" = 3 ]; ok $? "three stresses at a rate inside the S"
run "$GRANUM" jam -q wc-flow --phi 0.57,0.6 --sigma-log 0.01:100:9
ok $rc "wc-flow runs"
[ "$(grep -c '^# block: phi' "$TMPD/out")" -eq 2 ]; ok $? "one block per phi"
[ "$(column gdot "$TMPD/out" | tail -1)" = nan ]; ok $? "shear jammed at phi = 0.6, sigma = 100: nan"
run "$GRANUM" jam -q wc-flow --phim 0.7
[ $rc -eq 2 ]; ok $? "phim >= phi0 is a usage error"
run "$GRANUM" jam -q wc-phase --sigma 1 --no-header
near "$(cut -f4 "$TMPD/out")" "$(awk 'BEGIN { printf "%.17g", 0.64 - 0.06 * exp(-1) * 3 }')" 1e-14
ok $? "phi_dst(sigma*) = phi0 - 3 e^-1 (phi0 - phim)"
run "$GRANUM" jam -q eta-mu --mu 0.2,0.5 --muc 0.25 --no-header
[ "$(cut -f2 "$TMPD/out" | tr '\n' ' ')" = "nan 8 " ]; ok $? "Eq. 2: nan below mu_c, 8 at mu = 0.5"

# output to a file
run "$GRANUM" jam -o "$TMPD/t.tsv" --w 2
[ $rc -eq 0 ] && [ ! -s "$TMPD/out" ] && [ -s "$TMPD/t.tsv" ]; ok $? "-o writes the file"
run "$GRANUM" jam -o "$TMPD/u.tsv" --w 0.5
[ ! -e "$TMPD/u.tsv" ]; ok $? "a failed run leaves no file"
# granum-jam(1) has no angle anywhere: a theta (groff \(*h) in it is the
# viscosity eta (\(*y) misprinted (it was, three times)
n=$(grep -c '\\(\*h' "$top_srcdir/man/granum-jam.1")
[ "$n" -eq 0 ]; ok $? "granum-jam.1 writes the viscosity as eta, never theta"
n=$(grep -c '\\(\*y' "$top_srcdir/man/granum-jam.1")
[ "$n" -ge 3 ]; ok $? "granum-jam.1 writes eta = K mu/(mu - muc)^2 and eta = sigma/gdot"
# issue 9: the domain of every numeric option (a usage error, exit 2, one
# line naming the option); before, --nu 2 and --p0 -1 printed numbers
for args in "-q state --nuc 0.64 --nu 2" "-q state --nuc 0.64 --nu 0:0.5:0.1" \
            "-q state --nuc 1.5" "-q state --nuc 0" "-q nuc --nuc0 3" "-q nuc --nuc-inf 1" \
            "-q state --nuc 0.64 --p0 -1" "-q state --nuc 0.64 --p0 0" \
            "-q state --nuc 0.64 --c0 -5" "-q state --nuc 0.64 --alpha 0" \
            "-q state --nuc 0.64 --phi-c 1.5" "-q state --nuc 0.64 --phi-c -0.1" \
            "-q state --nuc 0.64 --g3 0.5" "-q state --nuc 0.64 --nu nan" \
            "-q wc-flow --phi 2" "-q wc-flow --phi0 1" "-q wc-flow --phim 0" \
            "-q wc-flow --sigma-star -1" "-q wc-flow --lambda 0" "-q wc-flow --stress-ratio -1" \
            "-q eta-mu --mu -1" "-q eta-mu --muc -0.1" "-q eta-mu --eta-scale 0" \
            "-q evolution --nu 0.7 --eps-dev -0.1" "-q nuc --w 0.5" "-q wc-stress --gdot -1" \
            "-q state --nuc 0.64 --gamma-p 2.25" "-q state --nuc 0.64 --gamma-p -1e300" \
            "-q state --nuc 0.64 --c1 101" "-q state --nuc 0.64 --c1 -1" \
            "-q state --nuc 0.64 --alpha 1.01" "-q state --nuc 0.64 --alpha 1e300"; do
  run "$GRANUM" jam $args
  nlines "$TMPD/err" "*granum jam: --*"
  [ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && [ "$nlines" -eq 1 ]
  ok $? "out of its domain: jam $args (exit 2, one line naming the option)"
done
# the upper bounds (issue 9: --gamma-p 1e300 printed p* = -3e299, --c1 1e300
# C* = 2e299, exit 0): |gamma_p| < 1/ln(1/nuc) = 2.2408 for nuc = 0.64 (by
# hand: ln 1.5625 = 0.44629), so 2.2 is taken and p* stays positive up to
# nu = 0.99 (1 - 2.2 ln(0.99/0.64) = 0.040 > 0); C1 = 100, alpha = 1 taken
run "$GRANUM" jam -q state --nuc 0.64 --p0 0.04 --gamma-p 2.2 --c1 100 --alpha 1 \
  --phi-c 0.1 --phi-v 15 --nu 0.99
ps=$(column pstar "$TMPD/out" | sed -n 1p)
[ $rc -eq 0 ] && gt "$ps" 0; ok $? "gamma_p = 2.2, C1 = 100, alpha = 1 at nuc = 0.64: taken, p*(0.99) = $ps > 0"
# a data table without one of the columns a parameter set reads (jam.c
# table_cols, shared by the three loaders): exit 1, one line naming the
# file and the column
mkdir "$TMPD/data" && cp "$top_srcdir"/share/data/*.tsv "$TMPD/data/"
dropcol() { # dropcol FILE NAME: FILE without its column NAME
  awk -F'\t' -v OFS='\t' -v name="$2" '
    /^#/ { print; next }
    !c { for (i = 1; i <= NF; i++) if ($i == name) c = i }
    { s = ""; n = 0
      for (i = 1; i <= NF; i++) if (i != c) s = s (n++ ? OFS : "") $i
      print s }' "$1" >"$1.new" && mv "$1.new" "$1"
}
while read -r file col args; do
  dropcol "$TMPD/data/$file" "$col"
  run env GRANUM_DATADIR="$TMPD/data" "$GRANUM" jam $args
  [ $rc -eq 1 ] && oneline "$TMPD/err" "data/$file: no column '$col'"
  ok $? "$file without $col: exit 1, one line naming both ($(cat "$TMPD/err"))"
done <<'EOF2'
kumar2014-tableA1-iso.tsv gamma_p -q state -p kumar2014:iso --w 2 --nu 0.7
imole2013-state.tsv phi_v -q state -p imole2013:iso --nu 0.7
kumar2014-table3.tsv betas_Qv -q qlaws --qparams kumar2014 --w 3 --nu 0.7
EOF2
# a range that runs the wrong way names the problem and the form that is
# accepted (before: only "is not a list a,b,c or a range lo:hi:step")
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.7:0.6:0.01
[ $rc -eq 2 ] && grep -qxF "granum jam: --nu: '0.7:0.6:0.01' is not a list a,b,c or a range lo:hi:step: range 0.7:0.6:0.01: lo > hi with a positive step (descending: 0.7:0.6:-0.01)" "$TMPD/err"
ok $? "--nu 0.7:0.6:0.01: lo > hi named, the descending form given ($(head -n 1 "$TMPD/err"))"
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.7:0.6:-0.01 --no-header
first "$TMPD/out"; first=${first%%	*}
[ $rc -eq 0 ] && [ "$(wc -l < "$TMPD/out")" -eq 11 ] && near "$first" 0.7 1e-15
ok $? "--nu 0.7:0.6:-0.01: accepted, 11 rows from 0.7 ($rc, $first)"
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.6:0.7
[ $rc -eq 2 ] && grep -qF "range without its step (lo:hi:step)" "$TMPD/err"
ok $? "--nu 0.6:0.7: the missing step named ($(head -n 1 "$TMPD/err"))"
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.6:0.7:0
[ $rc -eq 2 ] && grep -qF "range 0.6:0.7:0: the step is 0" "$TMPD/err"
ok $? "--nu 0.6:0.7:0: the zero step named ($(head -n 1 "$TMPD/err"))"
# a step written with its sign: the suggestion turns the sign, it does not
# put one before it (the binary before suggested 0.7:0.6:-+0.01)
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.7:0.6:+0.01
[ $rc -eq 2 ] && grep -qF "range 0.7:0.6:+0.01: lo > hi with a positive step (descending: 0.7:0.6:-0.01)" "$TMPD/err"
ok $? "--nu 0.7:0.6:+0.01: the descending form 0.7:0.6:-0.01 ($(head -n 1 "$TMPD/err"))"
run "$GRANUM" jam -q state --nuc 0.65 --nu 0.6:0.7:-0.01
[ $rc -eq 2 ] && grep -qF "range 0.6:0.7:-0.01: lo < hi with a negative step (ascending: 0.6:0.7:0.01)" "$TMPD/err"
ok $? "--nu 0.6:0.7:-0.01: the ascending form 0.6:0.7:0.01 ($(head -n 1 "$TMPD/err"))"
done_testing
