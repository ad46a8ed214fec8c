#!/bin/sh
# dem-input.sh -- granum dem -i: tilted (triclinic) boxes against a closed
# form; the bad boxes.  (LAMMPS's tilted box: dem-lammps.sh.)
. "$top_srcdir/tests/tools/lib.sh"
G=$GRANUM
cd "$TMPD" || exit 1
# 1. a tilted box: a head-on collision through the tilted y face.  Sphere
# 2's image below the box is shifted by -xy along x, onto sphere 1: they
# collide only if the tilt is taken (orthogonally they are xy = 5 apart in
# x and pass); restitution e = exp(-pi eta/omega) (dem-lammps.sh's closed
# form, within 1e-3 at t_c/50)
cat >tilt.dump <<'EOD'
ITEM: TIMESTEP
0
ITEM: BOX pp pp pp
0 20
0 20
0 20
ITEM: TILT xy xz yz
5 0 0
ITEM: PARTICLES 2 id x y z radius vx vy vz
1 10 1.05 10 1 0 -0.05 0
2 15 18.95 10 1 0 0.05 0
ITEM: CONTACTS 0 id1 id2 fx fy fz
EOD
ms=$(awk 'BEGIN { pi = atan2(0, -1); printf "%.17g", 0.5 * 2000 * 4 / 3 * pi }')
set -- $(awk -v m="$ms" 'BEGIN { pi = atan2(0, -1); eta = 1000 / (2 * m); w = sqrt(1e5 / m - eta * eta)
  printf "%.17g %.17g", exp(-pi * eta / w), pi / w }')
eref=$1; dt=$(awk -v t="$2" 'BEGIN { printf "%.17g", t / 50 }')
run "$G" dem -i tilt.dump --protocol gas --steps 300 --every 300 --dt "$dt" --gn 1000 --gb 0 -o t.dump --log t.tsv
ok $rc "-i a native dump with ITEM: TILT"
e=$(awk '/^ITEM: PARTICLES/ { for (i = 4; i <= NF; i++) c[$i] = i - 3; b++; next } /^ITEM:/ { next }
  b == 2 && $1 == 1 { v1 = $c["vy"] } b == 2 && $1 == 2 { v2 = $c["vy"] } END { printf "%.17g", (v1 - v2) / 0.1 }' t.dump)
near "$e" "$eref" 1e-3; ok $? "the collision through the tilted face: e = $e = exp(-pi eta/omega) = $eref (1e-3)"
t=$(awk '/^ITEM: TILT/ { getline; t = $0 } END { print t }' t.dump)
[ "$t" = "5 0 0" ]; ok $? "the dump keeps the tilt ($t)"

# 2. bad boxes: one line naming the file and step, exit 1
sed 's/^ITEM: BOX pp pp pp$/ITEM: BOX ff pp pp/' tilt.dump >ff.dump
run "$G" dem -i ff.dump --log /dev/null
[ $rc -eq 1 ] && oneline err "ff.dump: step 0: the box must be periodic along x, y and z"
ok $? "a box not periodic along x: exit 1, one line naming file and step ($(cat err))"
sed 's/^5 0 0$/11 0 0/' tilt.dump >tilt11.dump
run "$G" dem -i tilt11.dump --log /dev/null
[ $rc -eq 1 ] && oneline err "tilt11.dump: step 0: tilt xy 11 xz 0 yz 0 beyond LAMMPS's limits"
ok $? "a tilt beyond L_x/2: exit 1, one line naming file and step ($(cat err))"
done_testing
