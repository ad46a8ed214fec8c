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
# (flag 1024: the box of the first two snapshots is pp pp ff)
awk -F'\t' 'NF == 0 || /^#/ { next } $2 != "nan" || $3 != 0 || $4 % 1024 != 128 || $1 == "nan" { bad = 1 } END { exit bad }' "$TMPD/out"; ok $? "pdf --chi 1: empty cones (nan, fraction 0, flag 128), all contacts still counted"
run "$GRANUM" polar pdf --bins 50 --fmax 1000 "$ex"
awk -F'\t' '/^#/ || NF == 0 || $1 == "step" { next } { s[$1] += $6 * ($4 - $3) } END { for (k in s) print s[k], 1 }' "$TMPD/out" > "$TMPD/sums"
near_rows 1e-12 0 < "$TMPD/sums"; ok $? "pdf: sum of Pn_all df = 1 when the range holds every force"
run "$GRANUM" polar sizes --bins 3 "$iso"
ok $rc "sizes of equal spheres exits 0"
[ "$(awk -F'\t' '!/^#/ && NF && $1 != "step" { print $NF }' "$TMPD/out" | sort -u | tr '\n' ' ')" = "512 513 " ]; ok $? "equal radii: one class (flag 512), the others empty (513)"

# pdf about a given axis: cone 1 about it, 2 and 3 normal to it
run "$GRANUM" polar pdf --bins 4 --only Pn_1,Pt_1,frac_1 --no-header --axis z "$ex"
cp "$TMPD/out" "$TMPD/pz"
run "$GRANUM" polar pdf --bins 4 --only Pn_3,Pt_3,frac_3 --no-header "$ex"
cmp -s "$TMPD/out" "$TMPD/pz"; ok $? "pdf --axis z: cone 1 is the default's cone 3 (z)"
run "$GRANUM" polar pdf --bins 4 --only Pn_1,Pt_1,frac_1 --no-header --axis 0,0,2 "$ex"
cmp -s "$TMPD/out" "$TMPD/pz"; ok $? "pdf --axis 0,0,2 = --axis z (the vector made unit)"
run "$GRANUM" polar pdf --bins 4 --axis 1,1,0 "$ex"
ok $rc "pdf --axis 1,1,0 exits 0"
grep -q '^# cones .*a_1 = 0\.707106781186547[0-9]*,0\.707106781186547[0-9]*,0 (--axis), a_2 = 0,0,1, a_3 = 0\.707106781186547[0-9]*,-0\.707106781186547[0-9]*,0' "$TMPD/out"; ok $? "pdf --axis 1,1,0: the header names the frame a_1, a_2 = z, a_3 = a_1 x z"
awk -F'\t' '/^#/ || NF == 0 || $1 == "step" { next } $2 == 0 { print $1, $14, $16 }' "$TMPD/out" > "$TMPD/c110"
# the fraction in the cone |n.a| > 0.8 is the first of 5 constant-height
# bins of the rose about the same axis (|cos theta| in (0.8, 1]): another
# code path
run "$GRANUM" polar rose --binning height --bins 5 --axis 1,1,0 --only step,bin,frac --no-header "$ex"
awk '$2 == 0 { print $1, $3 }' "$TMPD/out" > "$TMPD/h110"
awk '{ print $1, $2 }' "$TMPD/c110" | paste -d' ' - "$TMPD/h110" | awk '{ printf "%.17g %.17g\n", $2, $4 }' > "$TMPD/pairs"
[ "$(wc -l < "$TMPD/pairs")" -eq 3 ] && near_rows 1e-15 0 < "$TMPD/pairs"; ok $? "pdf --axis 1,1,0: frac_1 = the rose's first height bin about 1,1,0 (3 snapshots)"
run "$GRANUM" polar pdf --bins 4 --axis 1,-1,0 --only step,bin,frac_1 --no-header "$ex"
awk '$2 == 0 { print $3 }' "$TMPD/out" > "$TMPD/f1m"
awk '{ print $3 }' "$TMPD/c110" | paste -d' ' - "$TMPD/f1m" > "$TMPD/pairs"
near_rows 0 0 < "$TMPD/pairs"; ok $? "pdf: cone 3 of --axis 1,1,0 is cone 1 of --axis 1,-1,0"
run "$GRANUM" polar pdf --axis 0,0,0 "$ex"
[ $rc -eq 2 ]; ok $? "pdf --axis 0,0,0: exit 2"

# logarithmic force bins: geometric centres; sum P df over (1e-9, 1000]
# plus the fraction below 1e-9 (one linear bin [0, 1e-9)) is 1
run "$GRANUM" polar pdf --bins 1 --fmin 0 --fmax 1e-9 --only step,Pn_all,f_hi --no-header "$ex"
awk 'NF { printf "%s\t%.17g\n", $1, $2 * $3 }' "$TMPD/out" > "$TMPD/below"
run "$GRANUM" polar pdf --log --fmin 1e-9 --fmax 1000 --bins 24 "$ex"
awk -F'\t' 'NR == FNR { b[$1] = $2; next } /^#/ || NF == 0 || $1 == "step" { next } { s[$1] += $6 * ($4 - $3); printf "%.17g %.17g\n", $5, sqrt($3 * $4) > "/dev/stderr" } END { for (k in s) print s[k] + b[k], 1 }' "$TMPD/below" "$TMPD/out" > "$TMPD/sums" 2> "$TMPD/mids"
[ "$(wc -l < "$TMPD/sums")" -eq 3 ] && near_rows 1e-12 0 < "$TMPD/sums" && near_rows 1e-14 0 < "$TMPD/mids"; ok $? "pdf --log: sum of Pn_all df + the fraction below fmin = 1, f = sqrt(f_lo f_hi)"
grep -q '^# f = .*logarithmic bins' "$TMPD/out"; ok $? "pdf --log: the header says logarithmic bins"

# a snapshot without contacts: every mode exits 0 with flag 1 and nan
# (and 1024: the box of that snapshot is pp pp ff)
sed -n '1,74p' "$ex" > "$TMPD/nocontacts.dump"
echo 'ITEM: CONTACTS 0 id1 id2 fx fy fz' >> "$TMPD/nocontacts.dump"
run "$GRANUM" polar fit --mu 0.3 --quantities contacts,fn,ft,psi --only flags,eps2 --no-header "$TMPD/nocontacts.dump"
[ $rc -eq 0 ] && [ "$(sort -u "$TMPD/out" | tr '\t\n' ' ')" = "1025 nan " ] && [ "$(wc -l < "$TMPD/out")" -eq 16 ]; ok $? "fit of a snapshot without contacts: 16 rows, nan with flag 1"
run "$GRANUM" polar rose --bins 3 --only count,P,flags --no-header "$TMPD/nocontacts.dump"
[ $rc -eq 0 ] && [ "$(grep -v '^#' "$TMPD/out" | sed '/^$/d' | sort -u | tr '\t\n' ' ')" = "0 nan 1025 " ]; ok $? "rose of a snapshot without contacts: count 0, P nan, flag 1"
run "$GRANUM" polar pdf --bins 3 --only Pn_all,frac_1,flags --no-header "$TMPD/nocontacts.dump"
[ $rc -eq 0 ] && [ "$(grep -v '^#' "$TMPD/out" | sed '/^$/d' | sort -u | tr '\t\n' ' ')" = "nan nan 1153 " ]; ok $? "pdf of a snapshot without contacts: nan, flags 1 + 128"

# the pipeline of the man page: the moment descriptors into granum moduli
e=$("$GRANUM" polar fit --methods moment --order 6 --only eps2,eps4,eps6 --no-header "$ex" | head -1 | tr '\t' ,)
run "$GRANUM" moduli stiffness --model linear --legendre "$e"
ok $rc "pipeline: granum moduli stiffness --legendre takes the fit's eps2,eps4,eps6"
near "$(value eps 1 "$TMPD/out")" "$(echo "$e" | cut -d, -f1)" 1e-15; ok $? "pipeline: the stiffness row's eps is the fit's eps2"
awk -F'\t' '/^#/ || $1 == "gamma" { next } { for (k = 7; k <= 12; k++) if (!($k + 0 > 0)) bad = 1 } END { exit bad }' "$TMPD/out"; ok $? "pipeline: C11 C33 C13 C44 C66 C12 positive"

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
# issue 9: forces of ~1e180 (the dump's times 2^600, exact): f_t was
# sqrt(t.t) with t.t > 1e308 = inf, and pdf printed nan with only the
# empty-cone flag; |t| is now scaled (gni_norm3), so pdf and fit (ratios
# and directions) are those of the unscaled dump bit for bit, and rose's
# second moments, which do overflow, exit 3 naming the column
awk 'BEGIN { s = 2 ^ 600 }
  /^ITEM: CONTACTS/ { c = 1; delete f; for (k = 5; k <= NF; k++) if ($k ~ /^f/) f[k - 3] = 1; print; next }
  /^ITEM:/ { c = 0 } c { for (k in f) $k = sprintf("%.17g", $k * s) } { print }' "$ex" >"$TMPD/big.dump"
for m in pdf fit; do
  "$GRANUM" polar $m "$ex" | grep -v '^#' >"$TMPD/small.$m"
  run "$GRANUM" polar $m "$TMPD/big.dump"
  [ $rc -eq 0 ] && [ -s "$TMPD/small.$m" ] && grep -v '^#' "$TMPD/out" | cmp -s - "$TMPD/small.$m"
  ok $? "polar $m on forces x 2^600 = on the dump's forces, byte for byte (exit $rc)"
done
run "$GRANUM" polar rose "$TMPD/big.dump"
[ $rc -eq 3 ] && grep -q "step [0-9]*: f[nt]_err overflows the range of a double" "$TMPD/err"
ok $? "polar rose on forces x 2^600: the squared forces overflow: exit 3 naming the column ($(cat "$TMPD/err"))"
# issue 9: a good snapshot, then one whose volume fractions overflow
# (lib.sh's overflow_dumps, ovcheck)
overflow_dumps
run "$GRANUM" polar sizes "$TMPD/ov2.dump"
ovcheck "polar sizes: a fabric that overflows" '^# block: step 0$'
# --normal dump (trialA): the third snapshot of the test dump (pp pp pp)
# with a random unit normal nx ny nz per contact (awk's srand(7)), unrelated
# to its branch vector.  The moment estimate of eps2 is (15/4)(<nz^2> - 1/3)
# of those normals (imole-2014 Eq. 25 with c_2 = 2: the reference computed
# by awk from the normals alone); --normal branch keeps the branch's eps2.
{ echo '# granum native dump'; sed -n '523,593p' "$ex"
  echo 'ITEM: CONTACTS 201 id1 id2 fx fy fz ftx fty ftz lx ly lz nx ny nz'
  sed -n '595,795p' "$ex" | awk 'BEGIN { srand(7) } {
    do { x = 2 * rand() - 1; y = 2 * rand() - 1; z = 2 * rand() - 1; q = x * x + y * y + z * z } while (q > 1 || q < 1e-4)
    q = sqrt(q); printf "%s %.17g %.17g %.17g\n", $0, x / q, y / q, z / q }'
} > "$TMPD/nrm.dump"
ref=$(awk '/^ITEM: CONTACTS/ { f = 1; next } f { s += $NF * $NF; n++ } END { printf "%.17g", 15 / 4 * (s / n - 1 / 3) }' "$TMPD/nrm.dump")
run "$GRANUM" polar fit --normal dump --methods moment --order 6 --only eps2 --no-header "$TMPD/nrm.dump"
near "$(cat "$TMPD/out")" "$ref" 1e-12; ok $? "fit --normal dump: eps2 = (15/4)(<nz^2> - 1/3) of the dump's normals ($(cat "$TMPD/out") vs $ref)"
run "$GRANUM" polar fit --methods moment --order 6 --only eps2 --no-header "$TMPD/nrm.dump"
b=$(cat "$TMPD/out")
run "$GRANUM" polar fit --normal branch --methods moment --order 6 --only eps2 --no-header "$ex"
[ "$b" = "$(sed -n 3p "$TMPD/out")" ] && ! near "$b" "$ref" 1e-3; ok $? "--normal branch (the default): the branch's eps2 ($b), not the normals'"
run "$GRANUM" polar rose --normal dump --bins 2 --only count "$TMPD/nrm.dump"
ref=$(awk '/^ITEM: CONTACTS/ { f = 1; next } f { z = $NF < 0 ? -$NF : $NF; if (z > sqrt(0.5)) n++ } END { print n }' "$TMPD/nrm.dump")
[ "$(grep -v '^#' "$TMPD/out" | sed -n 2p)" = "$ref" ]; ok $? "rose --normal dump: the first 45-degree bin holds the $ref normals with |nz| > cos 45"
grep -q "^# contact normal: the dump's own" "$TMPD/out"; ok $? "--normal dump is said in the table"
run "$GRANUM" polar pdf --normal dump "$ex"
[ $rc -eq 0 ] && grep -q "^# warning: --normal dump: the dump has no contact normals (nx ny nz) in 3 of 3 snapshots" "$TMPD/out" && grep -q 'warning: --normal dump' "$TMPD/err"
ok $? "--normal dump on a dump without normals: the branch, a note and a warning"
run "$GRANUM" polar fit --normal dumpp "$ex"
[ $rc -eq 2 ] && grep -q "normal: 'dumpp' is not dump or branch" "$TMPD/err"; ok $? "--normal dumpp: usage error"

# a box not periodic along some axis (trialA): flag 1024 on the rows of
# the snapshots whose box is (the first two of the test dump: pp pp ff),
# not on the third (pp pp pp), and a note at the end of the table
run "$GRANUM" polar rose --bins 2 --only step,flags "$ex"
[ "$(grep -v '^#' "$TMPD/out" | awk -F'\t' 'NF && $1 != "step" { print $1, int($2 / 1024) % 2 }' | sort -u | tr '\n' ' ')" = "10 1 20 1 30 0 " ]
ok $? "flag 1024 on the snapshots of a box not periodic along z (10, 20), not on 30"
grep -q '^# note: the box is not periodic along z (LAMMPS boundary ff, fm, fs, sm ...) in 2 of 3 snapshots' "$TMPD/out"
ok $? "the note: not periodic along z in 2 of 3 snapshots"
run "$GRANUM" polar sizes --bins 2 --only flags --no-header "$ex"
[ "$(grep -v '^#' "$TMPD/out" | awk 'NF { print int($1 / 1024) % 2 }' | tr -d '\n')" = "111100" ]; ok $? "sizes: flag 1024 too"

# wall contacts counted, and said (trialA): the LAMMPS bed's fix wall/gran
# contacts (f_3[1] = 1 in the atom dump: counted by awk)
gzip -dc "$top_srcdir/tests/data/lammps/bed-atoms.dump.gz" > "$TMPD/bed-atoms.dump"
gzip -dc "$top_srcdir/tests/data/lammps/bed-pairs.dump.gz" > "$TMPD/bed-pairs.dump"
nw=$(awk '/^ITEM: ATOMS/ { f = 1; next } f && $13 == 1 { n++ } END { print n }' "$TMPD/bed-atoms.dump")
run "$GRANUM" polar fit --methods moment --only contacts --preset lammps-hooke --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
m=$(grep -v '^#' "$TMPD/out" | sed 1d)
grep -q "^# note: $nw of the $m closed contacts are wall contacts" "$TMPD/out"; ok $? "the note: $nw of the $m contacts are wall contacts (awk: $nw)"
run "$GRANUM" polar fit --methods moment --only contacts --no-header --preset lammps-hooke --map wall=none --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
[ "$(grep -v '^#' "$TMPD/out")" -eq $((m - nw)) ] && ! grep -q 'wall contacts' "$TMPD/out"; ok $? "--map wall=none leaves them out: $((m - nw)) contacts, no note"

for m in "" "--map wall=none"; do
  run "$GRANUM" polar fit --methods moment --order 6 --only eps2 --no-header --preset lammps-hooke $m --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump"
  e=$(cat "$TMPD/out")
  f=$("$GRANUM" state --only Fzz --no-header --preset lammps-hooke $m --contacts "$TMPD/bed-pairs.dump" "$TMPD/bed-atoms.dump" 2>/dev/null | awk '{ printf "%.17g", 15 / 4 * ($1 - 1 / 3) }')
  near "$e" "$f" 1e-12; ok $? "the bed ${m:-with its walls}: eps2 = granum state's (15/4)(Fzz - 1/3) ($e, $f)"
done

# sizes --single-pass (trialA): the classes' N4 add up to granum state's
# N4 with the same rule, snapshot by snapshot (on the test dump the rules
# differ: --cmin 5 leaves 6 13 27, --cmin 5 --single-pass 42 46 53)
for r in "--cmin 5 --single-pass" "--cmin 5" "--single-pass"; do
  run "$GRANUM" polar sizes $r --only step,N4 --no-header "$ex"
  n4=$(awk '!/^#/ && NF { s[$1] += $2 } END { for (k = 10; k <= 30; k += 10) printf "%s ", s[k] }' "$TMPD/out")
  "$GRANUM" state $r --only N4 --no-header "$ex" > "$TMPD/st" 2>/dev/null
  [ -n "$n4" ] && [ "$n4" = "$(grep -v '^#' "$TMPD/st" | tr '\n' ' ')" ]; ok $? "sizes $r: the sum of N4 = granum state's N4 ($n4)"
done
# a LAMMPS atom dump without --contacts: its contacts unknown (not none),
# every mode refuses it rather than print zero counts (granum-dump(5))
for mode in rose sizes; do
  run "$GRANUM" polar $mode -F lammps "$top_srcdir/tests/data/lammps/hooke-atoms.dump.gz"
  last "$TMPD/out"
  [ $rc -eq 1 ] && [ "$(grep -cv '^#' "$TMPD/out")" -eq 1 ] \
    && case $last in "# incomplete: error after 0 snapshots: "*) true ;; *) false ;; esac \
    && oneline "$TMPD/err" "hooke-atoms.dump.gz: step 200: read without contacts"
  ok $? "$mode of an atom dump without --contacts: exit 1 naming the file and step, no row ($(head -1 "$TMPD/err"))"
done
# --preset or --map without --contacts names the columns of no file: a
# usage error (exit 2), nothing on stdout (granum-polar(1), --preset)
run "$GRANUM" polar rose -F lammps --preset lammps-hooke "$top_srcdir/tests/data/lammps/hooke-atoms.dump.gz"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q -- "--preset lammps-hooke: a column map for reading the contacts, but no --contacts FILE" "$TMPD/err"
ok $? "rose --preset without --contacts: exit 2, no output ($(head -1 "$TMPD/err"))"
done_testing
