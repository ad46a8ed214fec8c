#!/bin/sh
# h5md.sh -- the H5MD layout (issue 15; granum-dump(5), H5MD LAYOUT):
# native -> H5MD -> native byte for byte (every double kept), a file of
# several snapshots whose fields and particle count change (appended one by
# one), granum state on the H5MD file = on the native file, the layout
# checked by h5py against the requirements of the H5MD 1.1 specification
# (tests/tools/h5md-check.py, written from the specification's text), the
# virial from the H5MD file by numpy = LAMMPS's (tests/data/lammps/
# hooke.thermo, an independent peer), a file laid out as LAMMPS's dump h5md
# writes it (made by h5py from LAMMPS's src/H5MD/dump_h5md.cpp layout:
# Debian's lmp has no H5MD package), and damaged H5MD files: exit 1 naming
# the file and the object, never a silently different snapshot.
. "$top_srcdir/tests/tools/lib.sh"
d="$top_srcdir/tests/data/lammps"
in="--preset lammps-hooke $d/hooke-atoms.dump.gz --contacts $d/hooke-pairs.dump.gz"
PY=/usr/bin/python3

# --- one snapshot: LAMMPS -> native, native -> H5MD -> native
run "$GRANUM" convert $in -o "$TMPD/a.txt"
ok $rc "LAMMPS -> native exits 0"
run "$GRANUM" convert "$TMPD/a.txt" -o "$TMPD/a.h5md"
ok $rc "native -> H5MD (by the suffix .h5md) exits 0"
run "$GRANUM" convert "$TMPD/a.h5md" -o "$TMPD/b.txt"
ok $rc "H5MD -> native exits 0"
cmp -s "$TMPD/a.txt" "$TMPD/b.txt"; ok $? "native -> H5MD -> native, byte for byte"
run "$GRANUM" convert $in --to h5md -o "$TMPD/c.out"
ok $rc "LAMMPS -> H5MD (--to h5md) exits 0"
run "$GRANUM" convert -F h5md "$TMPD/c.out"
cmp -s "$TMPD/out" "$TMPD/a.txt"; ok $? "LAMMPS -> H5MD -> native (-F h5md, stdout) = LAMMPS -> native"
cp "$TMPD/a.h5md" "$TMPD/named.h5"
run "$GRANUM" convert "$TMPD/named.h5"
cmp -s "$TMPD/out" "$TMPD/a.txt"; ok $? "an H5MD file named .h5: recognised by its /h5md group"
run "$GRANUM" convert -F hdf5 "$TMPD/a.h5md"
cmp -s "$TMPD/out" "$TMPD/a.txt"; ok $? "-F hdf5 on an H5MD file reads it as H5MD"
run "$GRANUM" convert "$TMPD/a.txt" -o "$TMPD/g.h5"
run "$GRANUM" convert -F h5md "$TMPD/g.h5"
[ "$rc" -eq 1 ] && grep -q "g.h5: .*h5md" "$TMPD/err"
ok $? "-F h5md on granum's own HDF5 layout: exit 1, no /h5md group named ($rc)"

# --- several snapshots: fields that come and go, a particle fewer
# (tests/data/state-random.dump without its time, and its second snapshot
# again at step 40 without particle 64 and its contacts)
sed '4,5d' "$top_srcdir/tests/data/state-random.dump" |
  awk '/^ITEM: TIMESTEP/ { s++ } s <= 2' > "$TMPD/m2.dump"
awk '/^ITEM: TIMESTEP/ { s++ } s == 2' "$TMPD/m2.dump" | awk '
/^ITEM: TIMESTEP/ { print; getline; print 40; next }
/^ITEM: PARTICLES/ { sec = "p"; ph = $0; next }
/^ITEM: CONTACTS/ { sec = "c"; ch = $0; next }
/^ITEM:/ { sec = ""; print; next }
sec == "" { print; next }
sec == "p" && $1 != 64 { P[++np] = $0 }
sec == "c" && $1 != 64 && $2 != 64 { C[++nc] = $0 }
END {
  n = split(ph, h, " "); h[3] = np; o = h[1]; for (k = 2; k <= n; k++) o = o " " h[k]
  print o; for (k = 1; k <= np; k++) print P[k]
  n = split(ch, h, " "); h[3] = nc; o = h[1]; for (k = 2; k <= n; k++) o = o " " h[k]
  print o; for (k = 1; k <= nc; k++) print C[k]
}' > "$TMPD/m3.dump"
cat "$TMPD/m2.dump" "$TMPD/m3.dump" > "$TMPD/m.dump"
run "$GRANUM" convert "$TMPD/m.dump" -o "$TMPD/m.txt"
run "$GRANUM" convert "$TMPD/m.txt" -o "$TMPD/m.h5md"
ok $rc "three snapshots (v, mass, contact points, overlaps only in the first; 64, 64, 63 particles) -> H5MD"
run "$GRANUM" convert "$TMPD/m.h5md" -o "$TMPD/m2.txt"
cmp -s "$TMPD/m.txt" "$TMPD/m2.txt"; ok $? "three snapshots: native -> H5MD -> native, byte for byte"
n=$(awk '/^ITEM: PARTICLES/ { printf "%s ", $3 }' "$TMPD/m2.txt")
[ "$n" = "64 64 63 " ]; ok $? "particle counts 64 64 63 ($n)"
"$GRANUM" state "$TMPD/m.dump" 2>/dev/null | grep -v '^# command' > "$TMPD/s1"
"$GRANUM" state "$TMPD/m.h5md" 2>/dev/null | grep -v '^# command' > "$TMPD/s2"
[ "$(grep -c '^[0-9]' "$TMPD/s1")" -eq 3 ] && cmp -s "$TMPD/s1" "$TMPD/s2"
ok $? "granum state: the H5MD file's three rows = the native file's"

# the writer's refusals: a step that does not increase, a box that
# changes its periodicity (both fixed by H5MD's layout)
awk '/^ITEM: TIMESTEP/ { s++ } s == 1' "$TMPD/m2.dump" > "$TMPD/r1.dump"
cat "$TMPD/r1.dump" "$TMPD/r1.dump" > "$TMPD/rr.dump"
run "$GRANUM" convert "$TMPD/rr.dump" -o "$TMPD/rr.h5md"
[ "$rc" -eq 1 ] && grep -q "rr.h5md: H5MD output: step 10 after step 10" "$TMPD/err" && [ ! -e "$TMPD/rr.h5md" ]
ok $? "the same step twice: exit 1 naming the output and the steps, no file ($rc)"
run "$GRANUM" convert "$top_srcdir/tests/data/state-random.dump" -o "$TMPD/rp.h5md"
[ "$rc" -eq 1 ] && grep -q "rp.h5md: H5MD output: the snapshot of step 20 has a time" "$TMPD/err" && [ ! -e "$TMPD/rp.h5md" ]
ok $? "a time in the first snapshot only: exit 1 naming the step, no file ($rc)"

# --- the part by h5py.  Every Python step of it runs in one interpreter
# (tests/gen/pyrun.py: h5py and numpy imported once, not eleven times; each
# script as its own __main__, its output in a file, its exit status in
# py.status), so the inputs the scripts read are made first: base.h5md and
# v0.h5 from tests/data/state-example.dump (granum convert), and the
# scripts written below from the heredocs
"$GRANUM" convert -o "$TMPD/base.h5md" "$top_srcdir/tests/data/state-example.dump"
"$GRANUM" convert "$TMPD/base.h5md" > "$TMPD/base.txt"
"$GRANUM" convert -o "$TMPD/v0.h5" "$top_srcdir/tests/data/state-example.dump"
"$GRANUM" convert "$TMPD/v0.h5" > "$TMPD/v0.txt"
# pystatus OUT: the exit status of the script whose output is OUT
pystatus() { awk -F '\t' -v f="$1" '$1 == f { s = $2 } END { print s == "" ? 9 : s }' "$TMPD/py.status"; }
printf 'import h5py, numpy\n' > "$TMPD/probe.py"
# the virial from the H5MD file = LAMMPS's compute pressure NULL virial
# (the contacts' force x branch / V, V from box/edges)
cat > "$TMPD/virial.py" <<'PY'
import sys, h5py, numpy as np
ref = [float(v) for v in open(sys.argv[2]).read().split("\n")[1].split()[1:7]]
with h5py.File(sys.argv[1], "r") as h:
    c = h["granum/contacts"]
    o, n = c["offset"][0], c["count"][0]
    V = np.prod(h["particles/all/box/edges/value"][0])
    S = np.einsum("ca,cb->ab", c["force"][o:o + n], c["branch"][o:o + n]) / V
    got = [S[0, 0], S[1, 1], S[2, 2], S[1, 0], S[2, 0], S[2, 1]]
    err = max(abs(a - b) for a, b in zip(got, ref)) / abs(ref[0])
    print(err)
    sys.exit(0 if err < 1e-13 else 1)
PY
# a file as LAMMPS's dump h5md writes it (src/H5MD/dump_h5md.cpp, ch5md):
# particles sorted by id and no id element, position with step and time,
# box/edges [T][3] and image linked to them, velocity every second dump with
# its own step and time, species, no radius
cat > "$TMPD/lammps-layout.py" <<'PY'
import sys, h5py, numpy as np
rng = np.random.default_rng(15)
T, N = 4, 10
x = rng.uniform(-2, 2, (T, N, 3))
v = rng.normal(size=(T // 2, N, 3))
# (with a third argument: libver='latest' and every group track_order=True,
# a radius [N] and three more elements, force, charge and dipole, so that
# particles/all holds 9 links, and 12 more attributes on box: dense link
# and attribute storage, as h5py writes it)
latest = len(sys.argv) > 3
kw = dict(libver="latest", track_order=True) if latest else {}
with h5py.File(sys.argv[1], "w", **kw) as f:
    h = f.create_group("h5md")
    h.attrs["version"] = np.array([1, 0], dtype=np.int32)
    h.create_group("author").attrs["name"] = np.bytes_("N/A")
    c = h.create_group("creator")
    c.attrs["name"] = np.bytes_("lammps")
    c.attrs["version"] = np.bytes_("2Aug2023")
    g = f.create_group("particles/all")
    def elem(name, data, steps, like=None):
        e = g.create_group(name)
        if like is None:
            e.create_dataset("step", data=np.array(steps, dtype=np.int32), maxshape=(None,))
            e.create_dataset("time", data=0.005 * np.array(steps), maxshape=(None,))
        else:
            e["step"] = g[like + "/step"]
            e["time"] = g[like + "/time"]
        e.create_dataset("value", data=data, maxshape=(None,) + data.shape[1:],
                         chunks=(1,) + data.shape[1:])
    elem("position", x, [0, 100, 200, 300])
    b = g.create_group("box")
    b.attrs["dimension"] = np.int32(3)
    b.attrs["boundary"] = np.array([b"periodic", b"periodic", b"none"], dtype="S9")
    e = b.create_group("edges")
    e["step"] = g["position/step"]
    e["time"] = g["position/time"]
    e.create_dataset("value", data=np.tile([4.0, 4.0, 4.0], (T, 1)), maxshape=(None, 3))
    elem("image", np.zeros((T, N, 3), dtype=np.int32), None, like="position")
    elem("velocity", v, [0, 200])
    elem("species", np.ones((T, N), dtype=np.int32), [0, 100, 200, 300])
    if latest:
        g["radius"] = np.full(N, 0.25)
        elem("force", rng.normal(size=(T, N, 3)), None, like="position")
        elem("charge", rng.normal(size=(T, N)), None, like="position")
        elem("dipole", rng.normal(size=(T, N, 3)), None, like="position")
        for k in range(12):
            b.attrs["pad%d" % k] = np.arange(k + 1.0)
# what granum must read: ids 1..N, the positions, v at steps 0 and 200
with open(sys.argv[2], "w") as o:
    for t in range(T):
        for p in range(N):
            o.write("%d %d %.17g %.17g %.17g %s\n" % (100 * t, p + 1, *x[t, p],
                    " ".join("%.17g" % q for q in v[t // 2, p]) if t % 2 == 0 else "-"))
PY
# the same with a fixed radius dataset [N] (l-r.h5: a copy of l.h5)
cat > "$TMPD/radius.py" <<'PY'
import shutil, sys, h5py, numpy as np
shutil.copyfile(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "a") as f:
    f["particles/all/radius"] = np.full(10, 0.25)
PY
# the address of position/value's object header in base.h5md
cat > "$TMPD/addr.py" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    print(h5py.h5o.get_info(f["particles/all/position/value"].id).addr)
PY
# base.h5md with the deflate filter's id changed to 32001 (a plugin, blosc)
cat > "$TMPD/filter.py" <<'PY'
import sys, h5py, struct
data = bytearray(open(sys.argv[1], "rb").read())
# the filter pipeline message of position/value: version 1, 2 filters,
# shuffle (2) then deflate (1)
with h5py.File(sys.argv[1], "r") as f:
    addr = h5py.h5o.get_info(f["particles/all/position/value"].id).addr
k = data.find(b"\x01\x02\x00\x00\x00\x00\x00\x00\x02\x00", addr) + 8
u16 = lambda a: struct.unpack_from("<H", data, a)[0]
nlen, nval = u16(k + 2), u16(k + 6)
k += 8 + (nlen + 7) // 8 * 8 + 4 * nval + 4 * (nval % 2)
assert u16(k) == 1  # deflate
d1 = data[:]
d1[k], d1[k + 1] = 0x01, 0x7d  # its id: 1 -> 32001
open(sys.argv[2] + "-filter.h5", "wb").write(d1)
PY
# the groups of pyrun.py: OUT SCRIPT ARG... (h5-latest.py's output, the
# index types, in L-KIND.types; h5-corrupt.py's in gen-KIND)
set -- "$TMPD/probe.out" "$TMPD/probe.py" :: \
  "$TMPD/chk-a" "$top_srcdir/tests/tools/h5md-check.py" "$TMPD/a.h5md" :: \
  "$TMPD/chk-m" "$top_srcdir/tests/tools/h5md-check.py" "$TMPD/m.h5md" :: \
  "$TMPD/py" "$TMPD/virial.py" "$TMPD/a.h5md" "$d/hooke.thermo" :: \
  "$TMPD/l.out" "$TMPD/lammps-layout.py" "$TMPD/l.h5" "$TMPD/l.ref" :: \
  "$TMPD/ll.out" "$TMPD/lammps-layout.py" "$TMPD/ll.h5" "$TMPD/ll.ref" latest :: \
  "$TMPD/l-r.out" "$TMPD/radius.py" "$TMPD/l.h5" "$TMPD/l-r.h5" :: \
  "$TMPD/gen" "$top_srcdir/tests/gen/h5-corrupt.py" "$TMPD/base.h5md" "$TMPD/corp" :: \
  "$TMPD/addr" "$TMPD/addr.py" "$TMPD/base.h5md" :: \
  "$TMPD/x.out" "$TMPD/filter.py" "$TMPD/base.h5md" "$TMPD/x" ::
for k in fixed paged single implicit appendable dense; do
  set -- "$@" "$TMPD/L-$k.types" "$top_srcdir/tests/gen/h5-latest.py" "$TMPD/base.h5md" "$TMPD/L-$k.h5" "$k" :: \
    "$TMPD/gen-$k" "$top_srcdir/tests/gen/h5-corrupt.py" "$TMPD/L-$k.h5" "$TMPD/c4-$k" "$TMPD/c4-$k.obj" ::
done
$PY "$top_srcdir/tests/gen/pyrun.py" "$@" > "$TMPD/py.status" 2> "$TMPD/py.err"
have_h5py=0
[ "$(pystatus "$TMPD/probe.out")" = 0 ] && have_h5py=1

if [ $have_h5py = 1 ]; then
  # --- the specification's requirements, by h5py
  for f in a m; do
    [ "$(pystatus "$TMPD/chk-$f")" = 0 ]
    ok $? "$f.h5md: every item H5MD 1.1 requires ($(tail -n 1 "$TMPD/chk-$f"))"
    grep FAIL "$TMPD/chk-$f" | diag
  done
  [ "$(pystatus "$TMPD/py")" = 0 ]
  ok $? "h5py: the virial from the H5MD file = LAMMPS's ($(cat "$TMPD/py"))"
  [ "$(grep -c . "$TMPD/py.status")" -eq 22 ] && [ "$(awk -F '\t' '$2 != 0' "$TMPD/py.status" | wc -l)" -eq 0 ] ||
    { echo "# pyrun.py:"; diag "$TMPD/py.status" "$TMPD/py.err"; }

  # --- LAMMPS's layout (lammps-layout.py above)
  run "$GRANUM" convert "$TMPD/l.h5"
  [ "$rc" -eq 1 ] && grep -q "l.h5: H5MD: /particles/all/radius: missing" "$TMPD/err"
  ok $? "LAMMPS's layout: no radii, exit 1 naming the file and particles/all/radius ($rc)"
  run "$GRANUM" convert "$TMPD/l-r.h5"
  ok $rc "LAMMPS's layout with a fixed radius dataset [N]: read"
  awk '/^ITEM: TIMESTEP/ { getline; step = $1 }
       /^ITEM: PARTICLES/ { inp = 1; nv = ($0 ~ / vx /); next }
       /^ITEM:/ { inp = 0 }
       inp { printf "%s %s %s %s %s %s\n", step, $1, $2, $3, $4,
             nv ? $6 " " $7 " " $8 : "-" }' "$TMPD/out" > "$TMPD/l.got"
  [ "$(wc -l < "$TMPD/l.got")" -eq 40 ] && cmp -s "$TMPD/l.got" "$TMPD/l.ref"
  ok $? "LAMMPS's layout: 4 steps, ids 1..10, positions and the velocities of steps 0 and 200 bit for bit"
  grep -q '^ITEM: BOX pp pp ff' "$TMPD/out" && [ "$(awk '/^ITEM: BOX/ { getline; print; exit }' "$TMPD/out")" = "0 4" ]
  ok $? "LAMMPS's layout: boundary periodic periodic none, box 0..4 from edges (no origin in H5MD)"
  # no /granum/contacts (LAMMPS's dump h5md writes none): the contacts were
  # not read, C nan and flag 2048, not C = 0 (the binary before: 0, flag 1)
  run "$GRANUM" state --no-header --only step,C,flags "$TMPD/l-r.h5"
  [ "$rc" -eq 0 ] && [ "$(awk '$2 == "nan" && $3 == 2048 + 256' "$TMPD/out" | wc -l)" -eq 4 ]
  ok $? "LAMMPS's layout without contacts: C nan, flags 2048 + 256 in the 4 snapshots ($(head -n 1 "$TMPD/out"))"
  # the same written by h5py with libver='latest' and track_order=True
  # (dense link storage in particles/all, dense attributes on box): the
  # numbers h5py wrote (ll.ref), bit for bit
  run "$GRANUM" convert "$TMPD/ll.h5"
  awk '/^ITEM: TIMESTEP/ { getline; step = $1 }
       /^ITEM: PARTICLES/ { inp = 1; nv = ($0 ~ / vx /); next }
       /^ITEM:/ { inp = 0 }
       inp { printf "%s %s %s %s %s %s\n", step, $1, $2, $3, $4,
             nv ? $6 " " $7 " " $8 : "-" }' "$TMPD/out" > "$TMPD/ll.got"
  [ "$rc" -eq 0 ] && [ "$(wc -l < "$TMPD/ll.got")" -eq 40 ] && cmp -s "$TMPD/ll.got" "$TMPD/ll.ref" &&
    grep -q '^ITEM: BOX pp pp ff' "$TMPD/out"
  ok $? "LAMMPS's layout by h5py libver='latest', track_order (dense links and attributes): positions, velocities and boundary as h5py wrote them ($rc)"
  [ "$rc" -eq 0 ] || diag "$TMPD/err"

  # --- damaged files: the structured corruptions of tests/gen/h5-corrupt.py
  # on an H5MD file; each one exit 1 with the file named, or exit 0 with
  # exactly the snapshot of the undamaged file (a field no reader uses)
  n=$(ls "$TMPD/corp" | wc -l)
  [ "$n" -gt 500 ]; ok $? "corpus of damaged H5MD files generated ($n)"
  # Under LeakSanitizer (CI's sanitizer build) this replay found 84 blocks
  # (111 KB) that libhdf5 1.10.8 lost: a chunked dataset whose datatype
  # size was damaged made H5Dopen2 set up the chunk cache (4176 bytes),
  # then fail without freeing it.  The structure walk now refuses a chunked
  # layout whose element size is not the datatype's, so the replay runs
  # with no suppression; that the readers leave no id open is checked
  # below.  One process reads them all (h5-open-ids --same: the reader's
  # status and message, what granum convert prints, for an accepted file
  # whether it read the undamaged file's snapshot bit for bit -- the
  # columns of fuzz-replay hdf5-messages --same -- and the libhdf5 ids left
  # open after the file, from the one reading): a granum convert a file
  # cost ~9 s of the check, and a second pass over the corpus for the ids
  # ~1.5 s.  ids: the whole lines; msgs: their first three columns
  "$top_builddir/tests/h5-open-ids" --same "$TMPD/base.h5md" \
    "$TMPD"/corp/*.h5 > "$TMPD/ids" 2>&1
  idrc=$?
  awk -F '\t' -v OFS='\t' 'NF == 4 { print $1, $2, $3; next } { print }' "$TMPD/ids" > "$TMPD/corp.msgs"
  # (exit 1: an id left open, judged below; anything else: no reading)
  [ "$idrc" -le 1 ] && [ "$(wc -l < "$TMPD/corp.msgs")" -eq "$n" ]
  ok $? "every damaged H5MD file through the reader without a crash (exit $idrc)"
  # a chunked dataset whose datatype size was damaged (libhdf5 1.10.8 lost
  # its chunk cache on the failed H5Dopen2): refused by the walk, named
  addr=$(cat "$TMPD/addr")
  f=$(ls "$TMPD"/corp/ohdr$addr-m*-t3-size-huge.h5 2>/dev/null | head -n 1)
  run "$GRANUM" convert "${f:-none}"
  [ "$rc" -eq 1 ] && grep -q "${f##*/}: damaged HDF5 structure at /particles/all/position/value: a chunked dataset whose element size is not its datatype's" "$TMPD/err"
  ok $? "a chunked dataset's datatype of 4 GB: refused before libhdf5, naming file and dataset ($rc)"
  [ "$rc" -eq 1 ] || diag "$TMPD/err"
  # every libhdf5 id the reader opened is closed again, whatever the error
  # (the fourth column of the reading above)
  rc=$idrc
  k=$(awk -F '\t' 'NF == 4 && $4 == 0' "$TMPD/ids" | wc -l)
  [ "$rc" -eq 0 ] && [ "$k" -eq "$n" ]
  ok $? "no libhdf5 id left open after any damaged H5MD file ($k of $n, exit $rc)"
  [ "$rc" -eq 0 ] || awk -F '\t' 'NF != 4 || $4 != 0' "$TMPD/ids" | head -n 5 | diag
  # each file refused by an input error (GN_ENOMEM, GN_EIO, GN_EFORMAT,
  # GN_ENOTSUP: granum's exit 1, cli_exit_status) on one line naming the
  # file, or read to the undamaged snapshot (base.h5md's, bit for bit)
  bad=$(awk -F '\t' -v n="$n" '
    { f = $1; sub(/.*\//, "", f) }
    NF != 3 || ($2 == 1 && $3 != "same") ||
    ($2 != 1 && ($2 !~ /^-(3|4|5|11)$/ || index($3, f) == 0)) {
      bad++; if (bad <= 5) print "# " $0 > "/dev/stderr" }
    END { if (NR != n) bad++; print bad + 0 }' "$TMPD/corp.msgs")
  [ "$bad" -eq 0 ]; ok $? "the whole corpus: an input error on one line naming the file, or the undamaged snapshot ($bad otherwise)"
  # by hand: the deflate filter's id changed to 32001 (a plugin, blosc)
  run "$GRANUM" convert "$TMPD/x-filter.h5"
  [ "$rc" -eq 1 ] && grep -q "x-filter.h5: damaged HDF5 structure at /particles/all/position/value: a filter other than deflate" "$TMPD/err"
  ok $? "a filter other than deflate, shuffle, fletcher32 (a plugin): exit 1 naming file and dataset ($rc)"
  [ "$rc" -eq 1 ] || diag "$TMPD/err"

  # --- the version 4 chunk indices of h5py libver='latest' (issue 9;
  # tests/gen/h5-latest.py): the H5MD file copied with fixed arrays (one
  # page, and two pages), single chunks, implicit indices, as it is
  # (appendable: extensible arrays and version 2 B-trees), and with dense
  # link and attribute storage (dense: track_order=True groups, more than
  # 8 links in particles/all, granum/contacts, /many, /many2 and more than
  # 8 attributes on /, box and position/value; issue 15), each read to the
  # numbers of granum's own layout (superblock 0, contiguous) of the same
  # dump; each one's corpus (h5-corrupt.py: header fields, the layout
  # message's index fields, the fixed array header and data block fields,
  # the extensible array's blocks' and the B-tree's nodes' fields, the
  # fractal heaps' headers and blocks, the dense B-trees' heap ids,
  # truncations, addresses moved past the end) through the reader without
  # a crash, every refusal an input error on one line naming the file and,
  # for a damaged object header or chunk index, its dataset; no id left
  # open; every accepted file the undamaged snapshot
  # (the five copies and their corpora: made by the one Python above)
  for kt in fixed:"1 3" paged:3 single:1 implicit:"1 2" appendable:"4 5" dense:"1 3"; do
    k=${kt%%:*}
    t=$(cat "$TMPD/L-$k.types")
    run "$GRANUM" convert "$TMPD/L-$k.h5"
    [ "$rc" -eq 0 ] && [ "$t" = "${kt#*:}" ] && cmp -s "$TMPD/out" "$TMPD/v0.txt"
    ok $? "$k: chunk index types $t (${kt#*:} wanted), read to the numbers of the superblock-0 contiguous file ($rc)"
    [ "$rc" -eq 0 ] || diag "$TMPD/err"
    c=$TMPD/c4-$k
    n=$(ls "$c" | wc -l)
    # (one reading of each file for its message and its ids: h5-open-ids
    # --same, as above)
    "$top_builddir/tests/h5-open-ids" --same "$TMPD/L-$k.h5" "$c"/*.h5 > "$c.ids" 2>&1
    idrc=$?
    awk -F '\t' -v OFS='\t' 'NF == 4 { print $1, $2, $3; next } { print }' "$c.ids" > "$c.msgs"
    [ "$n" -gt 1000 ] && [ "$idrc" -le 1 ] && [ "$(wc -l < "$c.msgs")" -eq "$n" ]
    ok $? "$k: $n damaged files through the reader without a crash (exit $idrc)"
    bad=$(awk -F '\t' -v n="$n" '
      function named(m, o,  k, p) {  # o: the paths of one object, a|b|c
        k = split(o, p, "|"); for (; k > 0; k--) if (index(m, p[k])) return 1
        return 0 }
      NR == FNR { obj[$1] = $2; next }
      { f = $1; sub(/.*\//, "", f); b = f; sub(/\.h5$/, "", b) }
      NF != 3 || ($2 != 1 && ($2 !~ /^-(3|4|5|11)$/ || index($3, f) == 0)) ||
      ($2 != 1 && (b in obj) && obj[b] != "/" && !named($3, obj[b])) {
        bad++; if (bad <= 5) print "# " $0 > "/dev/stderr" }
      END { if (FNR != n) bad++; print bad + 0 }' "$c.obj" "$c.msgs")
    [ "$bad" -eq 0 ]; ok $? "$k: every refusal an input error, one line naming the file and the damaged object ($bad otherwise)"
    # (the undamaged L-$k.h5 reads to v0.txt's numbers: tested above)
    bad=$(awk -F '\t' '$2 == 1 && $3 != "same" { bad++ } END { print bad + 0 }' "$c.msgs")
    [ "$bad" -eq 0 ]; ok $? "$k: each accepted damaged file reads the undamaged snapshot bit for bit ($bad otherwise)"
    [ "$idrc" -eq 0 ] && [ "$(awk -F '\t' 'NF == 4 && $4 == 0' "$c.ids" | wc -l)" -eq "$n" ]
    ok $? "$k: no libhdf5 id left open after any damaged file"
  done
  # sizes beyond the file and a missing page, named
  for cm in fixed:fadb*-e0-addr-past-ck:"/value: a chunk lies beyond the end of the file" \
            fixed:fahd*-n-huge-ck:"a fixed array whose size or pages are not its dataset's" \
            paged:fadb*-bitmap-0-ck:"/pad: a chunked dataset whose chunks are not all in its chunk index" \
            single:ohdr2-*-csize-huge-ck:"a chunk lies beyond the end of the file" \
            implicit:ohdr2-*-index-last-ck:"beyond the end of the file" \
            appendable:eahd*-maxset-0-ck:"a chunked dataset whose chunks are not all in its chunk index" \
            appendable:eahd*-iblock-self-ck:"an extensible array index block seen twice" \
            appendable:eadb*-e0-dup-ck:"/pad: chunks that overlap in the file (a chunk named twice)" \
            appendable:easb*-e0-addr-past-ck:"/pad: an extensible array data block lies beyond the end of the file" \
            appendable:btlf*-r0-dup-ck:"chunk B-tree records out of order" \
            appendable:bthd*-total-1-ck:"a chunk B-tree node whose counts do not add up" \
            appendable:btin*-c0-self-ck:"/pad3: a chunk B-tree node seen twice" \
            appendable:bthd*-depth-huge-ck:"a chunk B-tree nested too deep" \
            dense:frhp*-nobj-1-ck:"B-tree of another number of records than its heap" \
            dense:frhp*-ntiny-1-ck:"heap with huge or tiny objects (not walked, so refused)" \
            dense:frhp*-rows-huge-ck:"heap root block of more rows than its offsets allow" \
            dense:frhp*-width-3-ck:"heap whose doubling table libhdf5 cannot use" \
            dense:frhp*-root-past-ck:"heap [a-z]* block lies beyond the end of the file" \
            dense:frhp*-filters-ck:"heap with filters (not walked, so refused)" \
            dense:fhdb*-sum:"heap direct block with a wrong checksum" \
            dense:fhdb*-offset-1-ck:"heap direct block of another heap or offset" \
            dense:fhdb*-o0-namelen-huge-ck:"\(a link name that does not fit in its message\|an attribute message whose parts do not fit in it\)" \
            dense:fhib*-c0-self-ck:"heap direct block seen twice" \
            dense:fhib*-c0-past-ck:"heap direct block lies beyond the end of the file" \
            dense:btlf*-id-off-huge-ck:"heap object outside its blocks" \
            dense:btlf*-id-type-ck:"heap id of an unknown version or type" \
            dense:btlf*-hash-ck:"record whose hash is not its" \
            dense:btlf*-r0-dup-ck:"records naming one heap object twice"; do
    k=${cm%%:*}; m=${cm#*:}; pat=${m%%:*}; m=${m#*:}
    f=$(ls "$TMPD"/c4-$k/$pat.h5 2>/dev/null | head -n 1)
    run "$GRANUM" convert "${f:-none}"
    [ -n "$f" ] && [ "$rc" -eq 1 ] && [ "$(wc -l < "$TMPD/err")" -eq 1 ] &&
      grep -q "${f##*/}: damaged HDF5 structure at .*$m" "$TMPD/err"
    ok $? "$k, ${f##*/}: exit 1, '$m' ($(cat "$TMPD/err"))"
  done
  # the fractal heaps' blocks of the whole file at most its size (their
  # blocks lie apart in a valid file): 40 datasets of 9 attributes (40
  # heaps) whose root direct blocks, each made 16 KB (its checksums made
  # right; blocks that overlap) add up to 25 x 16 KB of a 94 KB file:
  # refused (each heap alone within the file was accepted before, and the
  # walk read the file many times over); made 1 KB each (40 KB): read
  cat > "$TMPD/budget.py" <<'PY'
import struct, sys, h5py, numpy as np
out, big = sys.argv[1], int(sys.argv[2])
sys.dont_write_bytecode = True
sys.path.insert(0, sys.argv[3])
from jenkins import lookup3  # tests/gen/jenkins.py
with h5py.File(out, "w", libver="latest") as f:
    for k in range(40):
        d = f.create_dataset("d%02d" % k, data=np.arange(3.0))
        for j in range(9):
            d.attrs["a%d" % j] = j
data = bytearray(open(out, "rb").read())
size, n = len(data), 0
h = data.find(b"FRHP")
while h >= 0:
    root, rows = struct.unpack_from("<QH", data, h + 132)
    ob = (struct.unpack_from("<H", data, h + 128)[0] + 7) // 8
    # the root direct block made `big` bytes (the starting block size;
    # its objects still in its first 512), checksums made right
    if rows == 0 and root + big <= size and data[root:root + 4] == b"FHDB":
        struct.pack_into("<Q", data, h + 112, big)
        struct.pack_into("<I", data, h + 142, lookup3(data[h:h + 142]))
        ck = root + 13 + ob
        data[ck:ck + 4] = bytes(4)
        struct.pack_into("<I", data, ck, lookup3(data[root:root + big]))
        n += 1
    h = data.find(b"FRHP", h + 1)
open(out, "wb").write(data)
print(n, size)
PY
  # both files made in one interpreter (tests/gen/pyrun.py: h5py imported once)
  /usr/bin/python3 "$top_srcdir/tests/gen/pyrun.py" \
    /dev/null "$TMPD/budget.py" "$TMPD/bud-16384.h5" 16384 "$top_srcdir/tests/gen" :: \
    /dev/null "$TMPD/budget.py" "$TMPD/bud-1024.h5" 1024 "$top_srcdir/tests/gen" > /dev/null
  for bb in 16384:1 1024:0; do
    run "$GRANUM" convert -F hdf5 "$TMPD/bud-${bb%%:*}.h5"
    if [ "${bb#*:}" = 1 ]; then
      [ "$rc" -eq 1 ] && grep -q "bud-16384.h5: damaged HDF5 structure at /d[0-9]*: a dense attribute heap direct block: the heaps' blocks add up to more than the file" "$TMPD/err"
      ok $? "fractal heaps whose blocks add up to more than the file: refused, naming file and dataset ($(cat "$TMPD/err"))"
    else
      [ "$rc" -eq 1 ] && grep -q "bud-1024.h5: not a granum HDF5 dump" "$TMPD/err"
      ok $? "the same heaps of 1 KB blocks (40 KB in all): walked (then not a granum dump: $(cat "$TMPD/err"))"
    fi
  done
else
  for k in $(seq 74); do skip "/usr/bin/python3 without h5py"; done
fi

# a particle count that changes between snapshots (a pour with insertion),
# STEP:N:V each (V 1: with velocities, which the other snapshots lack).
# grow, 2 then 27 particles: the first row's new columns are chunks the
# writer must allocate (with the fill id): granum refused its own file
# ("a chunked dataset whose chunks are not all in its chunk index"; the
# roundtrip fuzz harness, stop 22).  vfirst, velocities in the 2-particle
# snapshot only (the harness's tests/data/fuzz/roundtrip-h5md-v-narrow*):
# velocity/value stayed 2 wide beside position's 27, and granum refused
# the file ("/particles/all/velocity: another number of particles than
# position"); then 3 particles with velocities in chunks 2 wide: the
# chunks past them are written with the fill value, no data write reaches
# them (the same refusal as grow's when they were not); vnarrow, 27 then 3
# with velocities: velocity/value made 3 wide, refused as vfirst.  Each element is now as wide as the widest
# snapshot (granum-dump(5), H5MD LAYOUT).  Each file read back: state rows
# identical to the dump's, and converted back to the same dump.
for c in grow:0:2:0,5:27:0 vfirst:0:2:1,5:27:0,9:3:1 vnarrow:0:27:0,5:3:1,9:2:0; do
  name=${c%%:*}
  awk -v snaps="${c#*:}" 'function snap(step, n, v,  k) {
       print "ITEM: TIMESTEP"; print step; print "ITEM: BOX pp pp pp"
       print "0 10"; print "0 10"; print "0 10"
       print "ITEM: PARTICLES " n " id x y z radius" (v ? " vx vy vz" : "")
       for (k = 0; k < n; k++)
         print k + 1, k % 3 * 3 + 1, int(k / 3) % 3 * 3 + 1, int(k / 9) * 3 + 1, 0.5 \
           (v ? " " k / 4 " " (1 - k) " 0.5" : "")
       print "ITEM: CONTACTS 0 id1 id2 fx fy fz" }
     BEGIN { print "ITEM: FORMAT granum 1"; ns = split(snaps, sn, ",")
             for (t = 1; t <= ns; t++) { split(sn[t], f, ":"); snap(f[1], f[2], f[3]) } }' > "$TMPD/$name.dump"
  "$GRANUM" convert -o "$TMPD/$name.h5md" "$TMPD/$name.dump" &&
    "$GRANUM" state --no-header "$TMPD/$name.h5md" > "$TMPD/$name-h5md.tsv" 2>/dev/null &&
    "$GRANUM" state --no-header "$TMPD/$name.dump" > "$TMPD/$name-dump.tsv" 2>/dev/null &&
    [ "$(wc -l < "$TMPD/$name-dump.tsv")" -eq "$(grep -c TIMESTEP "$TMPD/$name.dump")" ] &&
    cmp -s "$TMPD/$name-h5md.tsv" "$TMPD/$name-dump.tsv"
  ok $? "particle counts ${c#*:} (step:N:velocities): the H5MD file reads back, state rows identical to the dump's"
  "$GRANUM" convert -o "$TMPD/$name-2.dump" "$TMPD/$name.h5md" &&
    cmp -s "$TMPD/$name-2.dump" "$TMPD/$name.dump"
  ok $? "... and converts back to the same dump"
done
# granum's files from before 378e853: an element that only some snapshots
# carry (velocity) as wide as the widest of those, not as position; made
# from vfirst.h5md and vnarrow.h5md by h5py (velocity/value cut to 3
# columns: vfirst's velocities are in its snapshots of 2 and 3 particles,
# vnarrow's in that of 3), each read to its dump; cut to 2 columns, vfirst's
# snapshot of 3 particles with velocities does not fit: refused, naming the
# dataset and the step
cat > "$TMPD/old-narrow.py" <<'PY'
import shutil, sys, h5py
src, out, w = sys.argv[1], sys.argv[2], int(sys.argv[3])
shutil.copyfile(src, out)
with h5py.File(out, "a") as f:
    g = f["particles/all/velocity"]
    v = g["value"][:, :w]
    del g["value"]
    g.create_dataset("value", data=v, maxshape=(None, None, 3),
                     chunks=(1, w, 3), compression="gzip", shuffle=True)
PY
if [ $have_h5py = 1 ]; then
  # the three files made in one interpreter (tests/gen/pyrun.py: h5py
  # imported once, not three times)
  /usr/bin/python3 "$top_srcdir/tests/gen/pyrun.py" \
    /dev/null "$TMPD/old-narrow.py" "$TMPD/vfirst.h5md" "$TMPD/vfirst-old.h5md" 3 :: \
    /dev/null "$TMPD/old-narrow.py" "$TMPD/vnarrow.h5md" "$TMPD/vnarrow-old.h5md" 3 :: \
    /dev/null "$TMPD/old-narrow.py" "$TMPD/vfirst.h5md" "$TMPD/vfirst-cut2.h5md" 2 > /dev/null
  for nw in vfirst:3 vnarrow:3; do
    name=${nw%%:*}
    run "$GRANUM" convert -o "$TMPD/$name-old.dump" "$TMPD/$name-old.h5md"
    [ "$rc" -eq 0 ] && cmp -s "$TMPD/$name-old.dump" "$TMPD/$name.dump"
    ok $? "$name as granum wrote it before 378e853 (velocity/value 3 columns beside position's 27): reads to its dump ($rc)"
    [ "$rc" -eq 0 ] || diag "$TMPD/err"
  done
  run "$GRANUM" convert -o "$TMPD/vfirst-cut2.dump" "$TMPD/vfirst-cut2.h5md"
  [ "$rc" -eq 1 ] && [ "$(wc -l < "$TMPD/err")" -eq 1 ] && [ ! -e "$TMPD/vfirst-cut2.dump" ] &&
    grep -q "vfirst-cut2.h5md: /particles/all/velocity/value (step 9): fewer columns than the snapshot's particles" "$TMPD/err"
  ok $? "velocity/value of 2 columns, a snapshot of 3 particles with velocities: exit 1 naming the file, the dataset and the step ($(cat "$TMPD/err"))"
else
  for k in 1 2 3; do skip "/usr/bin/python3 without h5py"; done
fi
done_testing
