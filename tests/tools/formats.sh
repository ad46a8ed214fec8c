#!/bin/sh
# formats.sh -- -F auto recognises a dump by its content (granum-dump(5),
# FORMAT DETECTION): whatever its name, gzip'ed or not, from stdin too; the
# answers are the ones the same data gives under its usual name, or with -F.
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
m="$top_srcdir/tests/data/mercury"
only="--only step,N,contacts,C,p,sxx,szz"

# reference outputs: the usual names, formats given with -F
run "$GRANUM" convert --preset lammps-hooke "$d/hooke-atoms.dump.gz" --contacts "$d/hooke-pairs.dump.gz" -o "$TMPD/a.h5"
ok $rc "LAMMPS -> HDF5 exits 0"
run "$GRANUM" convert "$TMPD/a.h5" -o "$TMPD/a.txt"
ok $rc "HDF5 -> native exits 0"
"$GRANUM" state $only --no-header -F hdf5 "$TMPD/a.h5" > "$TMPD/ref" 2>&1
grep -q '^200	' "$TMPD/ref"; ok $? "reference row of step 200 ($(cat "$TMPD/ref"))"

same() { # same NAME: $TMPD/out equals the reference
  cmp -s "$TMPD/out" "$TMPD/ref"; ok $? "$1"
}

# HDF5 under a name that says nothing
cp "$TMPD/a.h5" "$TMPD/run.dat"
run "$GRANUM" state $only --no-header "$TMPD/run.dat"
same "HDF5 named run.dat: recognised by its signature"
# HDF5 with a 512-byte user block (h5jam's layout) is found there too
if command -v h5jam >/dev/null 2>&1; then
  head -c 512 /dev/zero > "$TMPD/ub"
  h5jam -i "$TMPD/a.h5" -u "$TMPD/ub" -o "$TMPD/ub.h5" >/dev/null 2>&1 \
    && cp "$TMPD/ub.h5" "$TMPD/ub.bin"
  run "$GRANUM" state $only --no-header "$TMPD/ub.bin"
  # (granum's hardened HDF5 reader wants the superblock at byte 0: it is
  # the one that refuses the file, and says why)
  [ $rc -eq 1 ] && grep -q 'ub.bin: not a granum HDF5 dump: no HDF5 signature at the start' "$TMPD/err"
  ok $? "HDF5 with a 512-byte user block: handed to the HDF5 reader ($(cat "$TMPD/err"))"
else
  skip "h5jam not installed"
fi
# HDF5 from a pipe or gzip'ed: a one-line error that says why
run sh -c "cat '$TMPD/a.h5' | '$GRANUM' state"
[ $rc -eq 1 ] && grep -q '<stdin>: HDF5 from a pipe' "$TMPD/err"; ok $? "HDF5 on stdin: exit 1, says why ($(cat "$TMPD/err"))"
[ "$(wc -l < "$TMPD/err")" -eq 1 ]; ok $? "HDF5 on stdin: one line on stderr"
gzip -c "$TMPD/a.h5" > "$TMPD/a.h5.gz"
run "$GRANUM" state "$TMPD/a.h5.gz"
[ $rc -eq 1 ] && grep -q "a.h5.gz: a gzip'ed HDF5 file" "$TMPD/err"; ok $? "gzip'ed HDF5: exit 1, says why ($(cat "$TMPD/err"))"

# native text named .h5, on stdin, gzip'ed on stdin
cp "$TMPD/a.txt" "$TMPD/n.h5"
run "$GRANUM" state $only --no-header "$TMPD/n.h5"
same "native text named n.h5: read as native (the content wins)"
run sh -c "gzip -c '$TMPD/a.txt' | '$GRANUM' state $only --no-header"
same "gzip'ed native on stdin"
sed '/^ITEM: FORMAT/d' "$TMPD/a.txt" > "$TMPD/noformat.log"
run "$GRANUM" state $only --no-header "$TMPD/noformat.log"
same "native without ITEM: FORMAT, named .log"

# LAMMPS: the atoms from stdin (gunzipped by zcat) with the contact file
run sh -c "gzip -dc '$d/hooke-atoms.dump.gz' | '$GRANUM' state $only --no-header --preset lammps-hooke --contacts '$d/hooke-pairs.dump.gz' -"
same "LAMMPS atoms on stdin"
run sh -c "gzip -dc '$d/hooke-atoms.dump.gz' > '$TMPD/atoms.txt'; gzip -dc '$d/hooke-pairs.dump.gz' > '$TMPD/pairs.txt'; '$GRANUM' state $only --no-header --preset lammps-hooke --contacts '$TMPD/pairs.txt' '$TMPD/atoms.txt'"
same "LAMMPS as .txt files"
# a LAMMPS dump recognised as such: without its contact file, read by the
# LAMMPS reader without contacts (flag 2048; the native reader would
# complain about ITEM: NUMBER)
run sh -c "gzip -dc '$d/hooke-atoms.dump.gz' | '$GRANUM' state --only step,flags --no-header"
[ $rc -eq 0 ] && [ "$(cat "$TMPD/out")" = "200	2048" ] && [ ! -s "$TMPD/err" ]
ok $? "LAMMPS atoms on stdin without --contacts: read without contacts, flag 2048 ($(cat "$TMPD/out" "$TMPD/err"))"
# ITEM: TIME and ITEM: UNITS before ITEM: TIMESTEP (dump_modify time/units yes)
{ printf 'ITEM: UNITS\nlj\nITEM: TIME\n0.5\n'; gzip -dc "$d/hooke-atoms.dump.gz"; } > "$TMPD/atoms-units.txt"
run "$GRANUM" state --only step,flags --no-header "$TMPD/atoms-units.txt"
[ $rc -eq 0 ] && [ "$(cat "$TMPD/out")" = "200	2048" ]; ok $? "LAMMPS with ITEM: UNITS first: recognised"

# MercuryDPM under .txt names (a --contacts alone would have meant LAMMPS);
# the reference without stderr: its box has walls, granum state warns (flag 256)
cp "$m/hand.data" "$TMPD/d.txt"; cp "$m/hand.fstat" "$TMPD/f.txt"
"$GRANUM" state --only step,contacts,C --no-header "$m/hand.data" --contacts "$m/hand.fstat" > "$TMPD/ref" 2> /dev/null
run "$GRANUM" state --only step,contacts,C --no-header "$TMPD/d.txt" --contacts "$TMPD/f.txt"
same "MercuryDPM as .txt files"
[ "$(wc -l < "$TMPD/ref")" -eq 2 ]; ok $? "MercuryDPM: two snapshots"
run sh -c "'$GRANUM' state --only step,contacts,C --no-header --contacts '$m/hand.fstat' < '$m/hand.data'"
same "MercuryDPM .data on stdin"

# a file that is none of them: the native reader's message with a line
printf 'hello\n' > "$TMPD/hello.txt"
run "$GRANUM" state "$TMPD/hello.txt"
[ $rc -eq 1 ] && grep -q 'hello.txt:1:' "$TMPD/err"; ok $? "unknown content: read as native, FILE:LINE error ($(cat "$TMPD/err"))"
# a missing file: the reader's own error
run "$GRANUM" state "$TMPD/none.dump"
[ $rc -eq 1 ] && grep -q 'none.dump: cannot open' "$TMPD/err"; ok $? "missing file: cannot open ($(cat "$TMPD/err"))"

# ---- tables (granum fit, tensor, model, report --from-state): plain or
# gzip'ed, a file or stdin, the same rows as the plain file gives
t="$top_srcdir/tests/data/tensor-example.tsv"
"$GRANUM" tensor --no-header --keep time "$t" > "$TMPD/ref" 2>&1
[ "$(wc -l < "$TMPD/ref")" -eq 2 ]; ok $? "tensor: reference rows ($(wc -l < "$TMPD/ref"))"
gzip -c "$t" > "$TMPD/t.tsv.gz"
run "$GRANUM" tensor --no-header --keep time "$TMPD/t.tsv.gz"
same "tensor: a gzip'ed table"
run sh -c "'$GRANUM' tensor --no-header --keep time - < '$TMPD/t.tsv.gz'"
same "tensor: a gzip'ed table on stdin"
run sh -c "'$GRANUM' tensor --no-header --keep time --columns xx,yy,zz,xy,xz,yzz - < '$TMPD/t.tsv.gz'"
[ $rc -eq 1 ] && grep -q "(stdin):1: no column 'yzz'" "$TMPD/err"
ok $? "tensor: a missing column of a gzip'ed stdin names the line of the names ($(cat "$TMPD/err"))"
run "$GRANUM" tensor --columns xx,yy,zz,xy,xz,yzz "$TMPD/t.tsv.gz"
[ $rc -eq 1 ] && grep -q "t.tsv.gz:1: no column 'yzz'" "$TMPD/err"
ok $? "tensor: the same for a gzip'ed file ($(cat "$TMPD/err"))"
# a gzip'ed table cut short: an error naming the file, exit 1
"$GRANUM" jam -q state -p kumar2014:iso --w 2 --nu 0.6:0.85:0.001 > "$TMPD/st.tsv"
gzip -c "$TMPD/st.tsv" > "$TMPD/st.tsv.gz"
head -c $(($(wc -c < "$TMPD/st.tsv.gz") / 2)) "$TMPD/st.tsv.gz" > "$TMPD/cut.tsv.gz"
run "$GRANUM" fit --law pstar --params-table "$TMPD/cut.tsv.gz"
[ $rc -eq 1 ] && grep -q "cut.tsv.gz:[0-9]*: read error" "$TMPD/err"
ok $? "fit: a gzip'ed table cut short is a read error, not fewer rows ($(cat "$TMPD/err"))"
"$GRANUM" fit --law pstar --params-table "$TMPD/st.tsv" > "$TMPD/ref" 2>&1
grep -q "^# points: 193 used, 58 skipped" "$TMPD/ref"; ok $? "fit: reference: 193 of the 251 rows (nu below jamming: no p)"
run "$GRANUM" fit --law pstar --params-table "$TMPD/st.tsv.gz"
grep -v '^# \(command\|input\)' "$TMPD/out" > "$TMPD/o1"; grep -v '^# \(command\|input\)' "$TMPD/ref" > "$TMPD/r1"
cmp -s "$TMPD/o1" "$TMPD/r1"; ok $? "fit: a gzip'ed table gives the same fit"
run sh -c "gzip -c '$TMPD/st.tsv' | '$GRANUM' fit --law pstar --params-table"
grep -v '^# \(command\|input\)' "$TMPD/out" > "$TMPD/o1"
cmp -s "$TMPD/o1" "$TMPD/r1"; ok $? "fit: a gzip'ed table on stdin gives the same fit"
# granum report --from-state: its state.tsv is the rows of the table given
"$GRANUM" state --preset lammps-hooke "$d/hooke-atoms.dump.gz" --contacts "$d/hooke-pairs.dump.gz" > "$TMPD/state.tsv"
gzip -c "$TMPD/state.tsv" > "$TMPD/state.tsv.gz"
run "$GRANUM" report --from-state --section state "$TMPD/state.tsv.gz" -o "$TMPD/rep"
[ $rc -eq 0 ] && cmp -s "$TMPD/rep/state.tsv" "$TMPD/state.tsv"
ok $? "report --from-state: a gzip'ed state table ($rc, $(head -c 200 "$TMPD/err"))"
run sh -c "cd '$TMPD' && '$GRANUM' report --from-state --section state - -o rep2 < state.tsv.gz"
[ $rc -eq 0 ] && cmp -s "$TMPD/rep2/state.tsv" "$TMPD/state.tsv"
ok $? "report --from-state -: a gzip'ed state table on stdin ($rc, $(head -c 200 "$TMPD/err"))"

# ---- the contact normal columns nx ny nz (granum-dump(5)): kept through
# HDF5 and back bit for bit; --normal dump takes the fabric from them
cat > "$TMPD/nrm.dump" <<'DUMP'
ITEM: FORMAT granum 1
ITEM: TIMESTEP
7
ITEM: BOX pp pp pp
0 10
0 10
0 10
ITEM: PARTICLES 2 id x y z radius
1 5.5 5 5 0.6
2 4.5 5 5 0.6
ITEM: CONTACTS 1 id1 id2 fx fy fz nx ny nz
1 2 1 0 0 0.6 0.8 0
DUMP
run "$GRANUM" convert "$TMPD/nrm.dump" -o "$TMPD/nrm.h5"
run "$GRANUM" convert "$TMPD/nrm.h5" -o "$TMPD/nrm2.dump"
grep -q '^ITEM: CONTACTS 1 id1 id2 fx fy fz nx ny nz$' "$TMPD/nrm2.dump" && grep -q '^1 2 1 0 0 0.59999999999999998 0.80000000000000004 0$' "$TMPD/nrm2.dump"
ok $? "nx ny nz: native -> HDF5 -> native keeps them ($(tail -1 "$TMPD/nrm2.dump"))"
run "$GRANUM" state --only Fxx,Fyy,Fxy "$TMPD/nrm.dump"
[ "$(grep -v '^#' "$TMPD/out" | tail -1)" = "$(printf '1\t0\t0')" ]; ok $? "--normal branch: F = l l/|l|^2 = e_x e_x"
run "$GRANUM" state --normal dump --only Fxx,Fyy,Fxy "$TMPD/nrm2.dump"
near "$(column Fxx "$TMPD/out")" 0.36 1e-15 && near "$(column Fyy "$TMPD/out")" 0.64 1e-15 && near "$(column Fxy "$TMPD/out")" 0.48 1e-15
ok $? "--normal dump: F = n n with n = (0.6, 0.8, 0): 0.36 0.64 0.48"
grep -q "^# contact normal: the dump's own" "$TMPD/out"; ok $? "--normal dump is said in the table"
run "$GRANUM" state --normal dumpp "$TMPD/nrm.dump"
[ $rc -eq 2 ] && grep -q "normal: 'dumpp' is not dump or branch" "$TMPD/err"; ok $? "--normal dumpp: usage error"
# a tool's own choices are case-insensitive, as the library's enum names
# (HACKING section 9; tools/cli.c cli_option_pick)
run "$GRANUM" state --normal DUMP --only Fxx "$TMPD/nrm2.dump"
[ $rc -eq 0 ] && near "$(column Fxx "$TMPD/out")" 0.36 1e-15; ok $? "--normal DUMP = --normal dump (Fxx 0.36)"
printf 'ITEM: TIMESTEP\n1\nITEM: BOX pp pp pp\n0 1\n0 1\n0 1\nITEM: PARTICLES 2 id x y z radius\n1 .2 .5 .5 .2\n2 .5 .5 .5 .2\nITEM: CONTACTS 1 id1 id2 fx fy fz nx ny\n1 2 1 0 0 1 0\n' > "$TMPD/nrm-bad.dump"
run "$GRANUM" state "$TMPD/nrm-bad.dump"
[ $rc -eq 1 ] && grep -q "nrm-bad.dump:10: ITEM: CONTACTS: column 'nz' missing" "$TMPD/err"; ok $? "nx ny without nz: FILE:LINE error ($(cat "$TMPD/err"))"
# -F auto and a name with '%' that is no file: LAMMPS's per-processor
# pieces (dump ... %), read as the one dump they are, as with -F lammps;
# before, the name went to the native reader ("cannot open")
run "$GRANUM" state --only step,N,nu --no-header "$d/tri-atoms.%.dump.gz"
ref=$("$GRANUM" state -F lammps --only step,N,nu --no-header "$d/tri-atoms.%.dump.gz" 2>/dev/null)
[ $rc -eq 0 ] && [ -s "$TMPD/out" ] && [ "$(cat "$TMPD/out")" = "$ref" ] && [ "$(head -1 "$TMPD/out" | cut -f2)" = 90 ]
ok $? "-F auto, tri-atoms.%.dump.gz: both pieces as one dump, N 90, as -F lammps ($(head -1 "$TMPD/out") $(head -1 "$TMPD/err"))"
run "$GRANUM" state "$d/nope.%.dump.gz"
[ $rc -eq 1 ] && oneline "$TMPD/err" "nope.%.dump.gz: no per-processor file (% replaced by 0, 1, ...)"
ok $? "-F auto, a '%' name with no piece: exit 1, one line naming it ($(cat "$TMPD/err"))"
# per-processor pieces given as a shell glob are separate inputs: the
# first snapshots of tri-atoms.0 and .1 have the same step and box and the
# names differ in one run of digits, so one warning line and a '# warning'
# name the % form (the binary before this change read them silently, each
# as a packing with part of the particles); the rows stay those of the two
# files read alone; --jobs 2 warns the same once.  Names that differ
# otherwise, or files that begin at different steps, get no warning.
run "$GRANUM" state -F lammps --only step,N "$d/tri-atoms.0.dump.gz" "$d/tri-atoms.1.dump.gz"
ref=$(for k in 0 1; do "$GRANUM" state -F lammps --only step,N --no-header "$d/tri-atoms.$k.dump.gz"; done)
[ $rc -eq 0 ] && oneline "$TMPD/err" "warning: $d/tri-atoms.0.dump.gz and $d/tri-atoms.1.dump.gz both begin at step 1000 in the same box: read as separate inputs; if they are the per-processor pieces of one LAMMPS dump, give them as one name, $d/tri-atoms.%.dump.gz" &&
  grep -q "^# warning: .*tri-atoms.0.dump.gz and .*tri-atoms.1.dump.gz both begin at step 1000 in the same box" "$TMPD/out" &&
  [ "$(grep -v '^#' "$TMPD/out" | tail -n +2)" = "$ref" ]
ok $? "pieces as a glob: one warning naming the % form, a '# warning' line, the rows unchanged ($(cat "$TMPD/err"))"
run "$GRANUM" state -F lammps --jobs 2 --only step,N "$d/tri-atoms.0.dump.gz" "$d/tri-atoms.1.dump.gz"
[ $rc -eq 0 ] && [ "$(grep -c 'warning: .*both begin at step 1000' "$TMPD/err")" -eq 1 ]
ok $? "pieces as a glob, --jobs 2: the warning once ($(head -1 "$TMPD/err"))"
cp "$d/tri-atoms.0.dump.gz" "$TMPD/left.dump.gz"; cp "$d/tri-atoms.1.dump.gz" "$TMPD/right.dump.gz"
run "$GRANUM" state -F lammps --only step,N "$TMPD/left.dump.gz" "$TMPD/right.dump.gz"
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ] && ! grep -qE '^# (note|warning): .*both begin' "$TMPD/out"
ok $? "the same files under names apart in letters: no warning ($(head -1 "$TMPD/err"))"
run "$GRANUM" state -F lammps --only step,N "$d/series-atoms.0.dump.gz" "$d/series-atoms.50.dump.gz"
[ $rc -eq 0 ] && ! grep -q 'both begin' "$TMPD/err" "$TMPD/out"
ok $? "a series (steps 0, 50): no warning ($(head -1 "$TMPD/err"))"

# A MercuryDPM .data without its .fstat: read without contacts as a LAMMPS
# atom dump alone (flag 2048 + 256 for its walls), nu from the particles against awk on the file (sum 4/3 pi r^3 /
# the header's box volume), C nan; also under a .txt name with -F mercury.
# The binary before this change refused the file ("MercuryDPM needs the
# .data file and the .fstat file").
ref=$(awk 'NF == 8 { V = ($6 - $3) * ($7 - $4) * ($8 - $5); s = 0; next } NF == 14 { s += 4 / 3 * 3.14159265358979324 * $7 ^ 3 } END { printf "%.17g", s / V }' "$m/hand.data")
run "$GRANUM" state --only step,N,nu,C,flags --no-header "$m/hand.data"
set -- $(cat "$TMPD/out")
[ $rc -eq 0 ] && [ $# -eq 10 ] && [ "$1 $2 $4 $5 $6 $7 $9 ${10}" = "0 3 nan 2304 1 3 nan 2304" ] &&
  grep -q "^granum state: warning: $m/hand.data: the contacts were not read" "$TMPD/err"
ok $? "MercuryDPM .data without .fstat: 2 snapshots of 3 particles, C nan, flag 2048 + 256 (2304), the warning ($rc: $(cat "$TMPD/out"))"
near "$3" "$ref" 1e-14 && near "$8" "$ref" 1e-14; ok $? "MercuryDPM .data without .fstat: nu = sum V_p / V ($3 $8, awk $ref)"
run "$GRANUM" state -F mercury --only step,N,flags --no-header "$TMPD/d.txt"
[ $rc -eq 0 ] && [ "$(cat "$TMPD/out")" = "0	3	2304
1	3	2304" ]; ok $? "MercuryDPM .data as .txt with -F mercury, no .fstat: read, flag 2048 ($rc: $(cat "$TMPD/out" "$TMPD/err"))"
# numbers are decimal: a field that is a control character and then a hex
# form ("\f0x10", which strtod reads as 16 after skipping the '\f': the
# hex check looked before that) is refused in one line naming the file and
# the line, in an atom dump (lib/io) and in a table (granum tensor's
# reader); on the command line "0x10" and "\f0.5" are no number either.
# The binaries before this change read 16 (and --nu 0x10 as 16).
printf '\f0x10' > "$TMPD/ff"; ff=$(cat "$TMPD/ff")
gzip -dc "$top_srcdir/tests/data/lammps/hooke-atoms.dump.gz" | awk -v f="$ff" 'NR == 10 { $3 = f } { print }' > "$TMPD/hex.dump"
run "$GRANUM" state --only N,nu --no-header "$TMPD/hex.dump"
[ $rc -eq 1 ] && [ ! -s "$TMPD/out" ] && oneline "$TMPD/err" "$TMPD/hex.dump:10:"
ok $? "an atom dump field \\f0x10: refused, exit 1 naming the file and line 10 ($rc: $(cat "$TMPD/out" "$TMPD/err" | tr '\f' '?'))"
printf 'xx\tyy\tzz\txy\txz\tyz\n1\t%s\t1\t0\t0\t0\n' "$ff" > "$TMPD/hex.tsv"
run "$GRANUM" tensor "$TMPD/hex.tsv"
[ $rc -eq 1 ] && grep -q "hex.tsv:2: field 2 (yy): .* is not a number" "$TMPD/err" && [ "$(wc -l < "$TMPD/err")" -eq 1 ]
ok $? "a table field \\f0x10: refused in one line naming the file and line 2 ($rc: $(tr '\f' '?' < "$TMPD/err"))"
run "$GRANUM" jam -q state --nuc 0.65 --nu 0x0.b
[ $rc -eq 2 ] && grep -q "^granum jam: --nu: '0x0.b' is not a list" "$TMPD/err"; ok $? "--nu 0x0.b (0.6875 to strtod): a usage error ($rc: $(head -1 "$TMPD/err"))"
run "$GRANUM" jam -q state --nuc 0.65 --nu "${ff%0x10}0.7"
[ $rc -eq 2 ]; ok $? "--nu \\f0.7: a usage error ($rc)"
# after spaces, which strtod skips, as well (the binary before read
# ' 0x0.a' as 0.625; second reading)
run "$GRANUM" jam -q state --nuc ' 0x0.a' --nu 0.6
[ $rc -eq 2 ] && grep -q "^granum jam: --nuc" "$TMPD/err"; ok $? "--nuc ' 0x0.a': a usage error ($rc: $(head -1 "$TMPD/err"))"
run "$GRANUM" jam -q state --nuc ' 0.65' --nu 0.6
[ $rc -eq 0 ]; ok $? "--nuc ' 0.65' (decimal after a space) still read ($rc: $(head -1 "$TMPD/err"))"
done_testing
