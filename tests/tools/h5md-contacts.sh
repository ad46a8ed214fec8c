#!/bin/sh
# h5md-contacts.sh -- H5MD particles with the contacts of a separate LAMMPS
# `dump local` (--contacts), as users of LAMMPS `dump h5md` + `dump local`
# have them (issue 15): the snapshots paired by step as an atom dump's with
# its contact dump.  References: the same LAMMPS run read from its text
# atom dump (tests/data/lammps/in.series and in.hooke wrote both), whose
# reading other tests check against LAMMPS's own thermo output; for the
# stress, LAMMPS's compute pressure NULL virial (hooke.thermo) directly.
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
st="state --preset lammps-hooke --no-header"

# the particles of the series run alone (native, no contacts) as H5MD: one
# file of all 5 steps and one file per step
"$GRANUM" convert --preset lammps-hooke --contacts "$d/series-all-pairs.dump.gz" \
  "$d/series-all-atoms.dump.gz" -o "$TMPD/all.txt"
awk '/^ITEM: CONTACTS/ { print "ITEM: CONTACTS 0 id1 id2 fx fy fz"; skip = 1; next }
     /^ITEM:/ { skip = 0 } !skip' "$TMPD/all.txt" > "$TMPD/p.txt"
run "$GRANUM" convert "$TMPD/p.txt" -o "$TMPD/p.h5md"
ok $rc "the series' particles without contacts -> H5MD"
for s in 0 50 100 150 200; do
  awk -v s=$s 'NR == 1 { print; next } /^ITEM: TIMESTEP/ { getline; k = ($1 == s)
       if (k) { print "ITEM: TIMESTEP"; print } next } k' "$TMPD/p.txt" > "$TMPD/p.$s.txt"
  "$GRANUM" convert "$TMPD/p.$s.txt" -o "$TMPD/p.$s.h5md"
done

"$GRANUM" $st --contacts "$d/series-all-pairs.dump.gz" "$d/series-all-atoms.dump.gz" > "$TMPD/ref" 2>/dev/null
[ "$(cut -f1 "$TMPD/ref" | tr '\n' ' ')" = "0 50 100 150 200 " ]
ok $? "the text run: steps 0 50 100 150 200"
run "$GRANUM" $st --contacts "$d/series-all-pairs.dump.gz" "$TMPD/p.h5md"
[ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/ref"
ok $? "one H5MD file + one contact dump: every column of the text atom dump's rows, byte for byte"
run "$GRANUM" $st --contacts "$d/series-pairs.*.dump.gz" "$TMPD/p.*.h5md"
[ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/ref"
ok $? "an H5MD file series + a contact series (quoted wildcards): paired by step, the same rows"
run "$GRANUM" $st --jobs 2 --contacts "$d/series-pairs.*.dump.gz" "$TMPD/p.*.h5md"
[ $rc -eq 0 ] && cmp -s "$TMPD/out" "$TMPD/ref"
ok $? "the same with --jobs 2"
run "$GRANUM" convert --preset lammps-hooke --contacts "$d/series-all-pairs.dump.gz" "$TMPD/p.h5md" -o "$TMPD/back.txt"
cmp -s "$TMPD/back.txt" "$TMPD/all.txt"
ok $? "granum convert of H5MD + contacts = of the text atom dump + contacts, byte for byte"

# steps that do not pair: one line naming both files, the rows before kept
run "$GRANUM" state --preset lammps-hooke --only step --contacts "$d/series-pairs.50.dump.gz" "$TMPD/p.h5md"
[ $rc -eq 1 ] && grep -q 'series-pairs.50.dump.gz:1: timestep 50, but the particle file .*p.h5md is at step 0' "$TMPD/err" \
  && [ "$(wc -l < "$TMPD/err")" -eq 1 ] && grep -q '^# incomplete: error after 0 snapshots' "$TMPD/out"
ok $? "mismatched steps: exit 1, one line naming both ($(cat "$TMPD/err"))"
run "$GRANUM" state --preset lammps-hooke --only step --contacts "$d/series-pairs.0.dump.gz" "$TMPD/p.h5md"
[ $rc -eq 1 ] && [ "$(column step "$TMPD/out")" = 0 ] \
  && grep -q 'p.h5md: particles at step 50, but the contact dump .*series-pairs.0.dump.gz ends at line' "$TMPD/err"
ok $? "more particle snapshots than contact snapshots: the row of step 0, then exit 1 ($(cat "$TMPD/err"))"
run "$GRANUM" state --preset lammps-hooke --only step --contacts "$d/series-all-pairs.dump.gz" "$TMPD/p.0.h5md"
[ $rc -eq 1 ] && [ "$(column step "$TMPD/out")" = 0 ] \
  && grep -q 'series-all-pairs.dump.gz:[0-9]*: contacts at step 50, but the particle file .*p.0.h5md has no snapshot after step 0' "$TMPD/err"
ok $? "more contact snapshots than particle snapshots: exit 1 ($(cat "$TMPD/err"))"
# an H5MD file that has contacts of its own
"$GRANUM" convert "$TMPD/all.txt" -o "$TMPD/all.h5md"
run "$GRANUM" state --preset lammps-hooke --contacts "$d/series-all-pairs.dump.gz" "$TMPD/all.h5md"
[ $rc -eq 1 ] && grep -q 'all.h5md: step 0: the particle file carries contacts of its own (read it without --contacts)' "$TMPD/err"
ok $? "H5MD with /granum/contacts and --contacts: exit 1, said ($(cat "$TMPD/err"))"
run "$GRANUM" state --contacts "$d/series-all-pairs.dump.gz" "$TMPD/p.h5md"
[ $rc -eq 2 ] && grep -q 'series-all-pairs.dump.gz: a dump local names no contact fields' "$TMPD/err"
ok $? "no --preset or --map: the usage error of a LAMMPS contact dump"
run "$GRANUM" state --preset lammps-hooke --map wall=f_3 --contacts "$d/series-all-pairs.dump.gz" "$TMPD/p.h5md"
[ $rc -eq 2 ] && grep -q 'p.h5md: --map wall=f_3: wall contacts come from the columns of a LAMMPS atom dump, not from a h5md file' "$TMPD/err"
ok $? "--map wall= with H5MD particles: refused ($(cat "$TMPD/err"))"

# the layout LAMMPS's dump h5md writes (particles sorted by id, no id
# element, box 0..edges, image, velocity, no radius: added by the user as
# a fixed [N] dataset), made by h5py from tests/data/lammps/hooke-atoms,
# with LAMMPS's own dump local of the same step
PY=/usr/bin/python3
cat > "$TMPD/l.py" <<'PY'
import sys, h5py, numpy as np
rows = [l.split() for l in open(sys.argv[1]) if l[:1].isdigit() and len(l.split()) == 12]
a = np.array(sorted(rows, key=lambda r: int(r[0])), dtype=float)
assert (a[:, 0] == np.arange(1, len(a) + 1)).all()
with h5py.File(sys.argv[2], "w") as f:
    h = f.create_group("h5md")
    h.attrs["version"] = np.array([1, 0], dtype=np.int32)
    h.create_group("author").attrs["name"] = np.bytes_("N/A")
    c = h.create_group("creator")
    c.attrs["name"] = np.bytes_("lammps")
    c.attrs["version"] = np.bytes_("29Sep2021")
    g = f.create_group("particles/all")
    e = g.create_group("position")
    e.create_dataset("step", data=np.array([200], dtype=np.int32), maxshape=(None,))
    e.create_dataset("time", data=np.array([200 * 0.001]), maxshape=(None,))
    e.create_dataset("value", data=a[None, :, 1:4], maxshape=(None, len(a), 3))
    b = g.create_group("box")
    b.attrs["dimension"] = np.int32(3)
    b.attrs["boundary"] = np.array([b"periodic"] * 3, dtype="S9")
    e = b.create_group("edges")
    e["step"] = g["position/step"]
    e["time"] = g["position/time"]
    e.create_dataset("value", data=np.array([[3.0, 3.0, 3.0]]), maxshape=(None, 3))
    e = g.create_group("image")
    e["step"] = g["position/step"]
    e["time"] = g["position/time"]
    e.create_dataset("value", data=a[None, :, 9:12].astype(np.int32), maxshape=(None, len(a), 3))
    g["radius"] = a[:, 4]
PY
# whether h5py is there and the file in one interpreter (tests/gen/pyrun.py:
# h5py and numpy imported once, not twice)
zcat "$d/hooke-atoms.dump.gz" > "$TMPD/h.dump"
printf 'import h5py, numpy\n' > "$TMPD/probe.py"
$PY "$top_srcdir/tests/gen/pyrun.py" "$TMPD/probe.out" "$TMPD/probe.py" :: \
  "$TMPD/l.out" "$TMPD/l.py" "$TMPD/h.dump" "$TMPD/l.h5" > "$TMPD/py.status" 2>"$TMPD/py.err"
if grep -q "^$TMPD/probe.out	0\$" "$TMPD/py.status"; then
  [ -s "$TMPD/py.err" ] && diag "$TMPD/py.err"
  # (the text dump has velocities and masses, so its stress has a kinetic
  # part: the fabric, counts and forces are compared there)
  cols=step,N,contacts,C,M,Fxx,Fyy,Fzz,Fxy,Fxz,Fyz,fnmean,strong
  run "$GRANUM" state --preset lammps-hooke --no-header --only $cols --contacts "$d/hooke-pairs.dump.gz" "$TMPD/l.h5"
  "$GRANUM" state --preset lammps-hooke --no-header --only $cols --contacts "$d/hooke-pairs.dump.gz" "$d/hooke-atoms.dump.gz" > "$TMPD/href" 2>/dev/null
  [ $rc -eq 0 ] && [ -s "$TMPD/out" ] && cmp -s "$TMPD/out" "$TMPD/href"
  ok $? "LAMMPS's dump h5md layout (+ radius) with its dump local: the text atom dump's fabric, counts and forces"
  # no velocities: the contact stress alone, LAMMPS's compute pressure NULL
  # virial (hooke.thermo c_pr[1..3]; compression positive in both)
  run "$GRANUM" state --preset lammps-hooke --no-header --only sxx,syy,szz --contacts "$d/hooke-pairs.dump.gz" "$TMPD/l.h5"
  got=$(cat "$TMPD/out")
  want=$(awk 'NR == 2 { print $2, $3, $4 }' "$d/hooke.thermo")
  i=0; res=0
  for g in $got; do
    i=$((i + 1)); w=$(echo $want | cut -d' ' -f$i)
    near "$g" "$w" 1e-13 || res=1
  done
  [ $rc -eq 0 ] && [ $i -eq 3 ] && [ $res -eq 0 ]
  ok $? "  its stress = LAMMPS's virial pressure to 1e-13 ($got | $want)"
else
  skip "/usr/bin/python3 without h5py"
  skip "/usr/bin/python3 without h5py"
fi
done_testing
