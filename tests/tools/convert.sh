#!/bin/sh
# convert.sh -- granum convert: LAMMPS -> HDF5 -> native equals LAMMPS ->
# native byte for byte (so both paths keep every double), h5dump reads the
# file, failures leave no output and name FILE:LINE, usage errors exit 2.
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
in="--preset lammps-hooke $d/hooke-atoms.dump.gz --contacts $d/hooke-pairs.dump.gz"

run "$GRANUM" convert $in -o "$TMPD/a.h5"
ok $rc "LAMMPS -> HDF5 exits 0"
run "$GRANUM" convert $in -o "$TMPD/a.txt"
ok $rc "LAMMPS -> native exits 0"
run "$GRANUM" convert "$TMPD/a.h5" -o "$TMPD/b.txt"
ok $rc "HDF5 -> native exits 0"
cmp -s "$TMPD/a.txt" "$TMPD/b.txt"; ok $? "LAMMPS -> HDF5 -> native = LAMMPS -> native, byte for byte"
run "$GRANUM" convert -F native "$TMPD/a.txt" --to hdf5 -o "$TMPD/c.h5"
ok $rc "native -> HDF5 (--to hdf5) exits 0"
run "$GRANUM" convert "$TMPD/c.h5"
cmp -s "$TMPD/out" "$TMPD/a.txt"; ok $? "native -> HDF5 -> native (stdout) reproduces the text"
grep -c . "$TMPD/a.txt" > /dev/null
n=$(awk '/^ITEM: CONTACTS/ {print $3}' "$TMPD/a.txt")
[ "$n" = 81 ]; ok $? "81 contacts in the converted snapshot ($n)"

if command -v h5dump >/dev/null 2>&1; then
  h5dump -a /snapshot_0000000/step "$TMPD/a.h5" > "$TMPD/h5" 2>&1
  grep -q '(0): 200' "$TMPD/h5"; ok $? "h5dump reads the step attribute (200)"
  h5dump -d /snapshot_0000000/contacts/f "$TMPD/a.h5" > "$TMPD/h5" 2>&1
  grep -q 'SIMPLE { ( 81, 3 )' "$TMPD/h5"; ok $? "h5dump: contacts/f is 81 x 3"
else
  skip "h5dump not installed"; skip "h5dump not installed"
fi

# MercuryDPM (tests/data/mercury/hand.*: a pair listed from both sides and a
# wall contact, then a step without contacts; values in test-io-mercury.c)
m="$top_srcdir/tests/data/mercury"
run "$GRANUM" convert "$m/hand.data" --contacts "$m/hand.fstat" -o "$TMPD/m.h5"
ok $rc "MercuryDPM -> HDF5 exits 0"
run "$GRANUM" convert "$TMPD/m.h5"
awk '/^ITEM: CONTACTS/ {printf "%s ", $3}' "$TMPD/out" > "$TMPD/mc"
[ "$(cat "$TMPD/mc")" = "2 0 " ]; ok $? "MercuryDPM: 2 contacts (pair kept once + wall), then 0 ($(cat "$TMPD/mc"))"
grep -q '^0 1 -2 0.5 0 ' "$TMPD/out"; ok $? "MercuryDPM: force on particle 0 by 1 is (-2, 0.5, 0)"

# h5py (python3-h5py) reads the layout: the virial from the HDF5 file
# equals LAMMPS's compute pressure NULL virial (tests/data/lammps/hooke.thermo)
cat > "$TMPD/virial.py" <<'PY'
import sys, h5py, numpy as np
ref = [float(v) for v in open(sys.argv[2]).read().split("\n")[1].split()[1:7]]
with h5py.File(sys.argv[1], "r") as h:
    assert h.attrs["granum_format"] in (b"granum-dump", "granum-dump")
    g = h["snapshot_0000000"]
    V = np.prod(g.attrs["box_hi"] - g.attrs["box_lo"])
    S = np.einsum("ca,cb->ab", g["contacts/f"][:], g["contacts/branch"][:]) / V
    got = [S[0, 0], S[1, 1], S[2, 2], S[1, 0], S[2, 0], S[2, 1]]
    err = max(abs(a - b) for a, b in zip(got, ref)) / abs(ref[0])
    print(err)
    sys.exit(0 if err < 1e-13 else 1)
PY
# the command line a user would type for a triclinic run on 2 ranks
# (tests/data/lammps/in.triclinic: % per-processor files, gzip'ed, five
# snapshots): h5py reads every object of the documented layout with its
# documented type and shape, and the virial of every snapshot, all six
# components, from the HDF5 file equals LAMMPS's (tri.virial)
cat > "$TMPD/layout.py" <<'PY'
import sys, h5py, numpy as np
ref = [[float(v) for v in l.split()] for l in open(sys.argv[2]) if l.strip()]
with h5py.File(sys.argv[1], "r") as h:
    assert h.attrs["granum_layout"] == 1 and h.attrs["nsnapshots"] == len(ref)
    names = sorted(k for k in h if k.startswith("snapshot_"))
    assert names == ["snapshot_%07d" % k for k in range(len(ref))], names
    worst = 0
    for name, row in zip(names, ref):
        g = h[name]
        assert g.attrs["step"] == row[0] and g.attrs["step"].dtype == np.int64
        assert list(g.attrs["box_tilt"]) == [0.7, -0.5, 0.6]
        assert list(g.attrs["box_periodic"]) == [1, 1, 1]
        assert g.attrs["box_periodic"].dtype == np.int32
        assert g.attrs["has"].dtype == np.uint32
        p, c = g["particles"], g["contacts"]
        n, m = p["id"].shape[0], c["i"].shape[0]
        for k, dt, shape in (("id", np.int64, (n,)), ("x", np.float64, (n, 3)),
                             ("r", np.float64, (n,)), ("image", np.int32, (n, 3))):
            assert p[k].dtype == dt and p[k].shape == shape, k
        for k, dt, shape in (("i", np.int64, (m,)), ("j", np.int64, (m,)),
                             ("f", np.float64, (m, 3)), ("ft", np.float64, (m, 3)),
                             ("branch", np.float64, (m, 3)), ("delta", np.float64, (m,))):
            assert c[k].dtype == dt and c[k].shape == shape, k
        assert c["i"][:].min() >= 0 and c["j"][:].max() < n
        V = np.prod(g.attrs["box_hi"] - g.attrs["box_lo"])
        assert V == row[7]
        S = np.einsum("ca,cb->ab", c["branch"][:], c["f"][:]) / V  # l_a f_b
        got = [S[0, 0], S[1, 1], S[2, 2], S[0, 1], S[0, 2], S[1, 2]]
        worst = max(worst, max(abs(a - b) for a, b in zip(got, row[1:7])) / abs(row[1]))
    print(worst)
    sys.exit(0 if worst < 1e-13 else 1)
PY
run "$GRANUM" convert --preset lammps-hooke "$d/tri-atoms.%.dump.gz" --contacts "$d/tri-pairs.%.dump.gz" -o "$TMPD/tri.h5"
tri_rc=$rc
# whether h5py is there and both checks in one interpreter
# (tests/gen/pyrun.py: h5py and numpy imported once, not four times)
printf 'import h5py, numpy\n' > "$TMPD/probe.py"
/usr/bin/python3 "$top_srcdir/tests/gen/pyrun.py" "$TMPD/probe.out" "$TMPD/probe.py" :: \
  "$TMPD/py1" "$TMPD/virial.py" "$TMPD/a.h5" "$d/hooke.thermo" :: \
  "$TMPD/py2" "$TMPD/layout.py" "$TMPD/tri.h5" "$d/tri.virial" \
  > "$TMPD/py.status" 2> "$TMPD/py.err"
have_h5py=0
grep -q "^$TMPD/probe.out	0\$" "$TMPD/py.status" && have_h5py=1
if [ $have_h5py = 1 ]; then
  grep -q "^$TMPD/py1	0\$" "$TMPD/py.status"
  ok $? "h5py: the virial from the HDF5 file = LAMMPS's ($(cat "$TMPD/py1"))"
else
  skip "h5py not installed (Debian python3-h5py)"
fi
ok $tri_rc "triclinic LAMMPS run on 2 ranks (% files, gzip) -> HDF5 exits 0"
if [ $have_h5py = 1 ]; then
  grep -q "^$TMPD/py2	0\$" "$TMPD/py.status"
  ok $? "h5py: documented layout, types and shapes; virial of 5 triclinic snapshots = LAMMPS's ($(tail -1 "$TMPD/py2"))"
else
  skip "h5py not installed (Debian python3-h5py)"
fi
[ -s "$TMPD/py.err" ] && diag "$TMPD/py.err"

# a failure leaves no file, and an existing file as it was
zcat "$d/hooke-atoms.dump.gz" | head -20 > "$TMPD/trunc.dump"
run "$GRANUM" convert --preset lammps-hooke "$TMPD/trunc.dump" --contacts "$d/hooke-pairs.dump.gz" -o "$TMPD/x.h5"
[ $rc -eq 1 ]; ok $? "truncated atom dump exits 1"
[ ! -e "$TMPD/x.h5" ] && [ -z "$(ls "$TMPD" | grep 'x.h5.tmp')" ]; ok $? "and leaves no file"
grep -q "^granum convert: $TMPD/trunc.dump:20: truncated snapshot" "$TMPD/err"; ok $? "one-line FILE:LINE message"
[ "$(wc -l < "$TMPD/err")" -eq 1 ]; ok $? "exactly one line on stderr"
cp "$TMPD/a.txt" "$TMPD/keep.txt"
run "$GRANUM" convert --preset lammps-hooke "$TMPD/trunc.dump" --contacts "$d/hooke-pairs.dump.gz" -o "$TMPD/keep.txt"
[ $rc -eq 1 ] && cmp -s "$TMPD/keep.txt" "$TMPD/a.txt"; ok $? "a failed run leaves an existing output untouched"

# files above 1 MiB: the HDF5 structure walk reads them by pread, the
# smaller ones above from a copy in memory (lib/io/hdf5.c, WALK_IMAGE);
# both layouts read back to the native text byte for byte (a 32^3 lattice
# with centres moved by up to 1e-3 and 31744 contacts along x, pseudo-random
# digits so that deflate leaves the H5MD file above 1 MiB too)
awk 'BEGIN { n = 32; srand(7)
  print "ITEM: TIMESTEP"; print 5; print "ITEM: BOX ff ff ff"
  for (k = 0; k < 3; k++) print "-0.5 " n - 0.5
  print "ITEM: PARTICLES " n * n * n " id x y z radius"
  for (i = 0; i < n; i++) for (j = 0; j < n; j++) for (k = 0; k < n; k++)
    printf "%d %.17g %.17g %.17g 0.5\n", i * n * n + j * n + k + 1,
      i + 1e-3 * rand(), j + 1e-3 * rand(), k + 1e-3 * rand()
  print "ITEM: CONTACTS " (n - 1) * n * n " id1 id2 fx fy fz"
  for (i = 0; i < n - 1; i++) for (j = 0; j < n; j++) for (k = 0; k < n; k++)
    printf "%d %d %.17g %.17g %.17g\n", i * n * n + j * n + k + 1,
      (i + 1) * n * n + j * n + k + 1, rand(), rand() - 0.5, rand() - 0.5 }' \
  > "$TMPD/big.dump"
run "$GRANUM" convert -F native "$TMPD/big.dump" -o "$TMPD/big.txt"
ok $rc "a 32768-particle native dump -> native exits 0"
for f in h5 h5md; do
  run "$GRANUM" convert -F native "$TMPD/big.dump" -o "$TMPD/big.$f"
  sz=$(wc -c < "$TMPD/big.$f")
  [ $rc -eq 0 ] && [ "$sz" -gt 1048576 ]; ok $? "native -> .$f of more than 1 MiB ($sz bytes)"
  run "$GRANUM" convert "$TMPD/big.$f" -o "$TMPD/big-$f.txt"
  [ $rc -eq 0 ] && cmp -s "$TMPD/big.txt" "$TMPD/big-$f.txt"; ok $? ".$f of more than 1 MiB -> native = native -> native, byte for byte"
done

# usage errors
run "$GRANUM" convert $in --to hdf5
[ $rc -eq 2 ] && grep -q "needs a file" "$TMPD/err"; ok $? "HDF5 to stdout: exit 2"
run "$GRANUM" convert $in --to xml -o "$TMPD/y"
[ $rc -eq 2 ] && grep -q "not native or h5md or hdf5" "$TMPD/err"; ok $? "--to xml: exit 2"
run "$GRANUM" convert --preset nosuch "$d/hooke-atoms.dump.gz" --contacts "$d/hooke-pairs.dump.gz" -o "$TMPD/z.txt"
[ $rc -eq 2 ] && grep -q "unknown preset" "$TMPD/err" && [ ! -e "$TMPD/z.txt" ]; ok $? "unknown preset: exit 2 (usage), no output"
# a LAMMPS atom dump without --contacts: written with no contacts, which
# reads back as "none", not "unknown": a note on stderr says so
run "$GRANUM" convert "$d/hooke-atoms.dump.gz" -o "$TMPD/u.txt"
[ $rc -eq 0 ] && grep -q "^ITEM: CONTACTS 0 " "$TMPD/u.txt" \
  && oneline "$TMPD/err" "granum convert: note: the contacts of 1 of 1 snapshots were not read"
ok $? "an atom dump without --contacts: converted, a one-line note on stderr ($(head -c 200 "$TMPD/err"))"
# what granum-convert(1)'s EXIT STATUS now lists: --preset without --contacts
# is a usage error with no output file (466565c converted the atoms alone);
# a MercuryDPM .data without its .fstat is converted without contacts, with
# the note (466565c refused it)
run "$GRANUM" convert --preset lammps-hooke "$d/hooke-atoms.dump.gz" -o "$TMPD/p.txt"
[ $rc -eq 2 ] && [ ! -e "$TMPD/p.txt" ] && grep -q "^granum convert: --preset lammps-hooke: a column map for reading the contacts, but no --contacts FILE" "$TMPD/err"
ok $? "--preset without --contacts: exit 2, no output ($rc: $(head -1 "$TMPD/err"))"
run "$GRANUM" convert "$m/hand.data" -o "$TMPD/md.txt"
[ $rc -eq 0 ] && [ "$(grep -c "^ITEM: CONTACTS 0 " "$TMPD/md.txt")" -eq 2 ] \
  && oneline "$TMPD/err" "granum convert: note: the contacts of 2 of 2 snapshots were not read"
ok $? "a MercuryDPM .data without --contacts: converted, 2 snapshots without contacts, the note ($rc: $(head -c 200 "$TMPD/err"))"
done_testing
