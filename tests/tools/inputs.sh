#!/bin/sh
# inputs.sh -- granum convert and granum state take and refuse the same
# inputs (issue 9): the validation layer of the readers (granum-dump(5),
# VALIDATION) whatever the format, one line naming the input file and the
# line (or HDF5 object), exit 1, no row and no output for a bad snapshot.
. "$top_srcdir/tests/tools/lib.sh"

# a native snapshot of three spheres in a row, two contacts (lib.sh's snap3)
snap3 0 >"$TMPD/good.dump"
# both (convert, state) on one input: statuses in $rc_c, $rc_s
both() { # (stderr and stdout straight to their files: no cp)
  "$GRANUM" convert "$@" -o "$TMPD/conv.dump" >"$TMPD/out" 2>"$TMPD/err_c"
  rc_c=$?
  "$GRANUM" state "$@" >"$TMPD/out_s" 2>"$TMPD/err_s"
  rc_s=$?
}
# refused NAME PATTERN ARGS...: both exit 1, both name PATTERN, no output
refused() {
  name=$1; pat=$2; shift 2
  rm -f "$TMPD/conv.dump"
  both "$@"
  [ "$rc_c" -eq 1 ] && [ "$rc_s" -eq 1 ] && grep -q -e "$pat" "$TMPD/err_c" \
    && grep -q -e "$pat" "$TMPD/err_s" && [ ! -e "$TMPD/conv.dump" ] \
    && ! grep -q '^[0-9-]' "$TMPD/out_s"
  ok $? "$name: convert and state exit 1 naming '$pat', no output, no row ($(cat "$TMPD/err_c"))"
}

both "$TMPD/good.dump"
[ "$rc_c" -eq 0 ] && [ "$rc_s" -eq 0 ]; ok $? "the good snapshot: both exit 0"
C_ref=$(value C 1 "$TMPD/out_s")

# a contact line repeated: counted twice before (C 4/3 -> 2); an error now,
# merged with --dedup (C of the file without the repeat: the reference)
sed '$p' "$TMPD/good.dump" | sed 's/CONTACTS 2/CONTACTS 3/' >"$TMPD/dup.dump"
refused "a contact line twice" "dup.dump:14: contact 2-3 listed twice (first at line 13)" "$TMPD/dup.dump"
# (i, j) and (j, i)
sed 's/CONTACTS 2/CONTACTS 3/' "$TMPD/good.dump" >"$TMPD/rev.dump"
echo "2 1 1 0 0" >>"$TMPD/rev.dump"
refused "(i, j) and (j, i)" "rev.dump:14: contact 2-1 listed twice (first at line 12)" "$TMPD/rev.dump"
run "$GRANUM" state --dedup "$TMPD/rev.dump"
C_dedup=$(value C 1 "$TMPD/out")
[ "$rc" -eq 0 ] && [ -n "$C_ref" ] && near "$C_dedup" "$C_ref" 0 \
  && grep -q "^# contacts: --dedup" "$TMPD/out" \
  && grep -q "1 repeated contact listings dropped" "$TMPD/out"
ok $? "state --dedup: C = $C_dedup, as without the repeat ($C_ref), and the table says so"
run "$GRANUM" convert --dedup "$TMPD/dup.dump" -o "$TMPD/dd.dump"
[ "$rc" -eq 0 ] && grep -q "^# granum convert --dedup" "$TMPD/dd.dump" \
  && grep -q "CONTACTS 2 " "$TMPD/dd.dump"
ok $? "convert --dedup: the pair once, and a comment saying so"
# two repeats, of pairs whose lower particles come in the other order: the
# first repeat in the order read is named (line 15, not line 16), and
# --dedup keeps the three first listings (C = 2 * 3 / 3 = 2, by hand)
sed 's/CONTACTS 2/CONTACTS 5/' "$TMPD/good.dump" >"$TMPD/two.dump"
printf '1 3 -1 0 0\n3 2 1 0 0\n2 1 1 0 0\n' >>"$TMPD/two.dump"
refused "two repeats" "two.dump:15: contact 3-2 listed twice (first at line 13)" "$TMPD/two.dump"
run "$GRANUM" state --dedup --only C "$TMPD/two.dump"
[ "$rc" -eq 0 ] && near "$(value C 1 "$TMPD/out")" 2 0 \
  && grep -q "2 repeated contact listings dropped" "$TMPD/out"
ok $? "state --dedup on two repeats: C = 2 (the three first listings), 2 listings dropped said"

# empty, blank and comment-only input (convert wrote an empty output before)
: >"$TMPD/empty.dump"
refused "an empty file" "empty.dump: no snapshot in the input" "$TMPD/empty.dump"
printf '# only a comment\n\n' >"$TMPD/comment.dump"
refused "a comment-only file" "comment.dump: no snapshot in the input" "$TMPD/comment.dump"

# LAMMPS: a self-contact (counted before, convert wrote a dump granum then
# refused), a box with xlo > xhi (taken before), atoms in one file, pairs
# in the other
A='ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp pp pp
0 10
0 10
0 10
ITEM: ATOMS id x y z radius
1 1 1 1 0.6
2 2 1 1 0.6'
P='ITEM: TIMESTEP
100
ITEM: NUMBER OF ENTRIES
1
ITEM: BOX BOUNDS pp pp pp
0 10
0 10
0 10
ITEM: ENTRIES c_c[1] c_c[2] c_c[3] c_c[4] c_c[5]'
map="id1=c_c[1],id2=c_c[2],fx=c_c[3],fy=c_c[4],fz=c_c[5]"
echo "$A" >"$TMPD/a.dump"
{ echo "$P"; echo "1 1 1 0 0"; } >"$TMPD/self.dump"
refused "a LAMMPS self-contact" "self.dump:10: contact of particle 1 with itself" \
  -F lammps --map "$map" --contacts "$TMPD/self.dump" "$TMPD/a.dump"
echo "$A" | sed '6s/0 10/10 0/' >"$TMPD/box.dump"
{ echo "$P"; echo "1 2 1 0 0"; } >"$TMPD/p.dump"
refused "a LAMMPS box with xlo > xhi" "box.dump:6: BOX BOUNDS: xhi = 0 is not above xlo = 10" \
  -F lammps --map "$map" --contacts "$TMPD/p.dump" "$TMPD/box.dump"
# NUMBER OF ENTRIES one too small: no row of the snapshot
{ echo "$P"; echo "1 2 1 0 0"; echo "2 1 -1 0 0"; } >"$TMPD/short.dump"
refused "LAMMPS: a count one too small" "short.dump:11: a row beyond the 1 rows" \
  -F lammps --map "$map" --contacts "$TMPD/short.dump" "$TMPD/a.dump"
# native: CONTACTS one too small (wrote a row of 1 of 2 contacts before)
sed 's/CONTACTS 2/CONTACTS 1/' "$TMPD/good.dump" >"$TMPD/short2.dump"
refused "native: a count one too small" "short2.dump:13: a row beyond the 1 contacts" "$TMPD/short2.dump"
run "$GRANUM" state --no-header "$TMPD/short2.dump"
[ "$rc" -eq 1 ] && [ ! -s "$TMPD/out" ]; ok $? "state --no-header: nothing at all on stdout"

# a NUL byte inside a line (issue 9): the line's string ended there, so a
# field cut by it was read short and exit 0 ("0\0007" read as fz = 0, the
# LAMMPS radius "0.6\0005" as 0.6); the same refusal plain and gzip'ed
nul() { # nul OUT SED-EXPR IN: IN with the line changed by SED-EXPR, '@' -> NUL
  sed "$2" "$3" | tr '@' '\000' >"$TMPD/$1"
  gzip -c "$TMPD/$1" >"$TMPD/$1.gz"
}
nul nul.dump 's/^2 3 -1 0 0$/2 3 -1 0 0@7/' "$TMPD/good.dump"
refused "native: a NUL byte" "nul.dump:13: a NUL byte" "$TMPD/nul.dump"
refused "native, gzip'ed: a NUL byte" "nul.dump.gz:13: a NUL byte" "$TMPD/nul.dump.gz"
nul nula.dump 's/^2 2 1 1 0.6$/2 2 1 1 0.6@5/' "$TMPD/a.dump"
refused "LAMMPS atoms: a NUL byte" "nula.dump:11: a NUL byte" \
  -F lammps --map "$map" --contacts "$TMPD/p.dump" "$TMPD/nula.dump"
refused "LAMMPS atoms, gzip'ed: a NUL byte" "nula.dump.gz:11: a NUL byte" \
  -F lammps --map "$map" --contacts "$TMPD/p.dump" "$TMPD/nula.dump.gz"
nul nulp.dump '$s/$/@1/' "$TMPD/p.dump"
refused "LAMMPS pairs, gzip'ed: a NUL byte" "nulp.dump.gz:10: a NUL byte" \
  -F lammps --map "$map" --contacts "$TMPD/nulp.dump.gz" "$TMPD/a.dump"
m="$top_srcdir/tests/data/mercury"
nul nulm.data '2s/$/@1/' "$m/hand.data"
refused "MercuryDPM .data: a NUL byte" "nulm.data:2: a NUL byte" \
  "$TMPD/nulm.data" --contacts "$m/hand.fstat"
nul nulm.fstat '4s/0$/0@1/' "$m/hand.fstat"
refused "MercuryDPM .fstat, gzip'ed: a NUL byte" "nulm.fstat.gz:4: a NUL byte" \
  "$m/hand.data" --contacts "$TMPD/nulm.fstat.gz"

# HDF5: what the text readers refuse, the HDF5 reader refuses too (it
# took negative radii, NaN forces, self-contacts, duplicate ids before;
# NaN gave exit 2 naming the output)
# The four damaged copies of g.h5 are made by one Python (importing h5py
# and numpy costs ~0.25 s of CPU a process): each NAME=STATEMENT argument
# copies g.h5 to NAME.h5 and runs the statement on it; exit 77 without h5py
# (and 77 without /usr/bin/python3 at all: python3 is optional, configure.ac)
run "$GRANUM" convert "$TMPD/good.dump" -o "$TMPD/g.h5"
py=77
if [ -x /usr/bin/python3 ]; then
/usr/bin/python3 - "$TMPD" \
  "negr=g['particles/r'][0] = -0.5" \
  "nanf=g['contacts/f'][1, 0] = numpy.nan" \
  "selfc=g['contacts/j'][0] = 0" \
  "dupid=g['particles/id'][2] = 1" > "$TMPD/h5.out" 2>&1 <<'PY'
import shutil, sys
try:
    import h5py, numpy
except ImportError:
    sys.exit(77)
d = sys.argv[1]
for a in sys.argv[2:]:
    name, stmt = a.split("=", 1)
    shutil.copyfile(d + "/g.h5", "%s/%s.h5" % (d, name))
    f = h5py.File("%s/%s.h5" % (d, name), "r+")
    g = f["snapshot_0000000"]
    exec(stmt)
    f.close()
PY
py=$?
fi
if [ $py -ne 77 ]; then
  [ $py -eq 0 ] || { echo "# h5py failed on the damaged copies (exit $py):"; diag "$TMPD/h5.out"; }
  refused "HDF5: a negative radius" "negr.h5: snapshot_0000000/particles row 0: particle 1: radius -0.5" "$TMPD/negr.h5"
  refused "HDF5: a NaN force" "nanf.h5: snapshot_0000000/contacts row 1: contact 2-3: fx = nan" "$TMPD/nanf.h5"
  refused "HDF5: a self-contact" "selfc.h5: snapshot_0000000/contacts row 0: contact of particle 1 with itself" "$TMPD/selfc.h5"
  refused "HDF5: a duplicate id" "dupid.h5: snapshot_0000000/particles row 2: particle id 1 appears twice (first at snapshot_0000000/particles row 0)" "$TMPD/dupid.h5"
else
  for t in "negative radius" "NaN force" "self-contact" "duplicate id"; do
    skip "HDF5 $t: no python3 h5py"
  done
fi
done_testing
