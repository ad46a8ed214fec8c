#!/bin/sh
# dem-input.sh -- granum dem -i: the tangential springs from a dump's
# tangential contact forces (--springs, gn_dem_springs_from_forces) and
# tilted (triclinic) boxes, against closed forms and against the exact
# --restart; the bad inputs.  (LAMMPS's own continuation:
# dem-lammps-restart.sh.)
. "$top_srcdir/tests/tools/lib.sh"
G=$GRANUM
D=$top_srcdir/tests/data/dem
cd "$TMPD" || exit 1
# two.dump FT V OMEGA X2: spheres of radius 1 at x = 5 and X2 (overlap
# 2 - (X2 - 5) along x), sphere 1 with velocity (0, V, 0) and angular
# velocity (0, 0, OMEGA), the contact's tangential force (0, 3, 4) x FT
two() {
  cat >two.dump <<EOD
ITEM: TIMESTEP
7
ITEM: BOX ${5:-pp pp pp}
0 20
0 20
0 20
ITEM: PARTICLES 2 id x y z radius vx vy vz omegax omegay omegaz
1 5 10 10 1 0 $2 0 0 0 $3
2 $4 10 10 1 0 0 0 0 0 0
ITEM: CONTACTS 1 id1 id2 fx fy fz ftx fty ftz
1 2 -10000 $(awk -v f="$1" 'BEGIN { printf "%.17g %.17g 0 %.17g %.17g", 3 * f, 4 * f, 3 * f, 4 * f }')
EOD
}
opts="--mu 0.5 --kn 1e5 --gn 1000 --kt 1000 --gt 10 --gb 0 --protocol gas --steps 0"
# the step-0 contact of the dump written: ftx fty ftz deltat
contact0() { awk '/^ITEM: CONTACTS/ { getline; print $6, $7, $8, $13; exit }' "$1"; }

# 1. closed forms.  xi = -(ft/s + g_t v_t)/k_t with v_t the tangential
# relative velocity at the contact point: v1 - (a1 omega1) x n, n = (-1,
# 0, 0) from 2 to 1, a1 = r - delta/2 (granum) or r (--lammps): (omega1 e_z)
# x n = -omega1 e_y, so v_t = (0, V + a1 OMEGA, 0); the spring's length
# (the dump's deltat) |xi| = |(0, 3 + g_t v_t, 4)|/k_t, and the first
# evaluation gives back ft (the springs not advanced).
two 1 0 0 6.9
rm -f o.dump; run "$G" dem -i two.dump $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
ok $rc "-i two spheres in contact with a tangential force runs"
near "$2" 3 1e-12 && near "$3" 4 1e-12 && near_abs "$1" 0 1e-12
ok $? "at rest: the first evaluation gives back ft = (0, 3, 4) ($1 $2 $3)"
near "$4" 0.005 1e-12; ok $? "at rest: |xi| = |ft|/k_t = 5/1000 ($4)"
[ ! -s err ]; ok $? "no warning"
two 1 0.01 1 6.9
rm -f o.dump; run "$G" dem -i two.dump $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
ref=$(awk 'BEGIN { d = 2 - (6.9 - 5); a = 1 - d / 2; vt = 0.01 + a * 1
  printf "%.17g", sqrt((3 + 10 * vt) ^ 2 + 16) / 1000 }')
near "$4" "$ref" 1e-12 && near "$2" 3 1e-12 && near "$3" 4 1e-12
ok $? "moving and spinning: |xi| = |ft + g_t v_t|/k_t, lever r - delta/2 ($4 = $ref), ft given back"
rm -f o.dump; run "$G" dem -i two.dump $opts --lammps -o o.dump --log /dev/null
set -- $(contact0 o.dump)
ref=$(awk 'BEGIN { vt = 0.01 + 1 * 1; printf "%.17g", sqrt((3 + 10 * vt) ^ 2 + 16) / 1000 }')
near "$4" "$ref" 1e-12 && near "$2" 3 1e-12 && near "$3" 4 1e-12
ok $? "--lammps: lever r ($4 = $ref), ft given back"
rm -f o.dump; run "$G" dem -i two.dump $opts --model hertz --kn 1e6 -o o.dump --log /dev/null
set -- $(contact0 o.dump)
ref=$(awk 'BEGIN { d = 2 - (6.9 - 5); a = 1 - d / 2; vt = 0.01 + a; s = sqrt(0.5 * d)
  printf "%.17g", sqrt((3 / s + 10 * vt) ^ 2 + (4 / s) ^ 2) / 1000 }')
near "$4" "$ref" 1e-12 && near "$2" 3 1e-12 && near "$3" 4 1e-12
ok $? "hertz: |xi| = |ft/sqrt(R* delta) + g_t v_t|/k_t ($4 = $ref), ft given back"
rm -f o.dump; run "$G" dem -i two.dump $opts --damping mass --gn 0.1 --gt 0.05 -o o.dump --log /dev/null
set -- $(contact0 o.dump)
ref=$(awk 'BEGIN { pi = atan2(0, -1); m = 2000 * 4 / 3 * pi; ms = m / 2; d = 2 - (6.9 - 5)
  vt = 0.01 + (1 - d / 2); printf "%.17g", sqrt((3 + 0.05 * ms * vt) ^ 2 + 16) / 1000 }')
[ $rc -eq 0 ] && near "$4" "$ref" 1e-12; ok $? "--damping mass: g_t = m* gamma_t ($4 = $ref)"
rm -f o.dump; run "$G" dem -i two.dump $opts --springs zero -o o.dump --log /dev/null
set -- $(contact0 o.dump)
near_abs "$4" 0 0 && [ ! -s err ]; ok $? "--springs zero: no spring, no warning ($4)"
# a zero tangential force: a zero spring; for a pair out of contact: skipped
two 0 0.01 1 6.9
rm -f o.dump; run "$G" dem -i two.dump $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
near_abs "$4" 0 0; ok $? "zero ft: zero spring ($4)"
two 0 0 0 8
run "$G" dem -i two.dump $opts --log /dev/null
ok $rc "zero ft for a pair out of contact: skipped"

# 2. a frictional packing continued from its dump against the exact
# --restart from its checkpoint: with the springs from the dump's ft the
# pressure and shear stress follow the restart (measured: p within 6e-10,
# sxy within 2e-10 p over 500 steps, 60 spheres; not exactly: the dump's ft
# are of the predicted velocity, the dump holds v(t)); with --springs zero
# p drops at once (measured -7.6 %; -9.6 % within 100 steps on 500)
small="-n 60 --nu0 0.2 --rate 5e-3 --relax-time 200 --gas-time 20"
run "$G" dem $small --nu 0.66 --mu 0.5 --every 100000 --checkpoint prep.ck -o prep.dump --log /dev/null
ok $rc "frictional packing, checkpoint and dump"
run "$G" dem --restart prep.ck --protocol gas --steps 500 --every 100 --log r.tsv
run "$G" dem -i prep.dump --mu 0.5 --protocol gas --steps 500 --every 100 --log i.tsv
ok $rc "-i from the dump, the springs from its tangential forces"
run "$G" dem -i prep.dump --mu 0.5 --springs zero --protocol gas --steps 500 --every 100 --log z.tsv
# the largest differences, a NaN kept (!(a <= dp)), so that lt fails on it
set -- $(awk -F'\t' 'function ab(u) { return u < 0 ? -u : u }
  FNR == 1 { f++; h = 0 } /^#/ { next } !h { h = 1; next }
  { q = n[f]++; p[f, q] = $12; s[f, q] = $16 }
  END { for (q = 0; q < n[1]; q++) { a = ab(p[2, q] - p[1, q]) / p[1, q]; if (!(a <= dp)) dp = a
          b = ab(s[2, q] - s[1, q]) / p[1, q]; if (!(b <= ds)) ds = b
          c = (p[3, q] - p[1, q]) / p[1, q]; if (!(c >= dz)) dz = c }
        printf "%.3g %.3g %.3g %d\n", dp, ds, dz, n[1] }' r.tsv i.tsv z.tsv)
[ "$4" -eq 6 ] && lt "$1" 1e-8 && lt "$2" 1e-7
ok $? "-i with the springs follows the exact restart: p within $1, sxy within $2 p over $4 rows"
lt "$3" -1e-2; ok $? "--springs zero: p drops ($3 of p)"

# 3. a tilted box: a head-on collision through the tilted y face.  Sphere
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

# 4. bad boxes: one line naming the file and step, exit 1
sed 's/^ITEM: BOX pp pp pp$/ITEM: BOX ff pp pp/' tilt.dump >ff.dump
run "$G" dem -i ff.dump --log /dev/null
[ $rc -eq 1 ] && oneline err "ff.dump: step 0: the box must be periodic along x, y and z"
ok $? "a box not periodic along x: exit 1, one line naming file and step ($(cat err))"
sed 's/^5 0 0$/11 0 0/' tilt.dump >tilt11.dump
run "$G" dem -i tilt11.dump --log /dev/null
[ $rc -eq 1 ] && oneline err "tilt11.dump: step 0: tilt xy 11 xz 0 yz 0 beyond LAMMPS's limits"
ok $? "a tilt beyond L_x/2: exit 1, one line naming file and step ($(cat err))"
# 5. bad input: one line naming the file (and step, contact, ids), exit 1,
# no dump written
two 1 0 0 8
run "$G" dem -i two.dump $opts -o bad.dump --log /dev/null
[ $rc -eq 1 ] && [ ! -e bad.dump ] && oneline err "two.dump: step 7: contact 1 (ids 1 2): a tangential force for a pair not in contact (gap 1, beyond the tolerance 0.00031)"
ok $? "a tangential force for a pair not in contact: exit 1, one line, no dump ($(cat err))"
two 1 0 0 6.9
sed 's/^1 2 -10000 3 4 0 3 4$/1 2 -10000 3 4 0 nan 4/' two.dump >nan.dump
run "$G" dem -i nan.dump $opts --log /dev/null
[ $rc -eq 1 ] && oneline err "nan.dump:11: column fty: non-finite value"
ok $? "a non-finite tangential force: the reader's one line with file and line ($(cat err))"
sed 's/^1 2 -10000/1 9 -10000/' two.dump >id.dump
run "$G" dem -i id.dump $opts --log /dev/null
[ $rc -eq 1 ] && oneline err "id.dump:11: column id2: particle id 9 is not among the particles"
ok $? "a contact naming a missing id: file and line ($(cat err))"
sed 's/^ITEM: CONTACTS 1 /ITEM: CONTACTS 2 /' two.dump >twice.dump; echo "2 1 10000 -3 -4 0 -3 -4" >>twice.dump
run "$G" dem -i twice.dump $opts --log /dev/null
[ $rc -eq 1 ] && oneline err "twice.dump:12: contact 2-1 listed twice"
ok $? "a pair listed twice: file and line ($(cat err))"
run "$G" dem -i twice.dump $opts --dedup --log /dev/null
ok $rc "--dedup keeps its first listing"
run "$G" dem -i two.dump $opts --springs forces --mu 0 --log /dev/null
[ $rc -eq 2 ] && grep -q -- "--springs forces needs friction" err; ok $? "--springs forces with --mu 0: usage error"
run "$G" dem -i two.dump $opts --springs sideways --log /dev/null
[ $rc -eq 2 ] && grep -q "is not forces or zero" err; ok $? "--springs sideways: usage error"
run "$G" dem $opts --contacts two.dump --log /dev/null
[ $rc -eq 2 ] && grep -q "go with -i" err; ok $? "--contacts without -i: usage error"
run "$G" dem -i prep.dump --mu 0.5 --kt 0 --springs forces --protocol gas --steps 0 --log /dev/null
[ $rc -eq 2 ] && grep -q -- "--springs forces needs a tangential stiffness" err; ok $? "--springs forces with --kt 0: usage error"
# no tangential forces: springs at zero, with the warning naming the file
awk '/^ITEM: CONTACTS/ { print "ITEM: CONTACTS 1 id1 id2 fx fy fz"; getline; print $1, $2, $3, $4, $5; next } { print }' two.dump >noft.dump
run "$G" dem -i noft.dump $opts --log /dev/null
[ $rc -eq 0 ] && oneline err "warning: -i starts every tangential spring at zero (noft.dump gives no tangential"
ok $? "no ft columns: springs at zero, the warning names the file ($(cat err))"
# no contacts in the dump at all (an atom dump without --contacts) but
# one in the kernel: the same warning (fails before review25's fix: the
# warning looked at the snapshot's contacts only)
awk '/^ITEM: CONTACTS/ { print "ITEM: CONTACTS 0 id1 id2 fx fy fz"; exit } { print }' two.dump >nocont.dump
run "$G" dem -i nocont.dump $opts --log /dev/null
[ $rc -eq 0 ] && oneline err "warning: -i starts every tangential spring at zero (nocont.dump gives no tangential"
ok $? "no contacts in the dump, one in the kernel: springs at zero, the warning ($(cat err))"
run "$G" dem -i nocont.dump $opts --mu 0 --log /dev/null
[ $rc -eq 0 ] && [ ! -s err ]; ok $? "  none without friction"
run "$G" dem -i noft.dump $opts --springs forces --log /dev/null
[ $rc -eq 1 ] && oneline err "noft.dump: step 7: --springs forces: the contacts carry no tangential forces"
ok $? "--springs forces without ft columns: exit 1, one line ($(cat err))"
# a kernel contact the dump does not list: its spring at zero, a warning
cat >three.dump <<'EOD'
ITEM: TIMESTEP
3
ITEM: BOX pp pp pp
0 20
0 20
0 20
ITEM: PARTICLES 3 id x y z radius
1 5 10 10 1
2 6.9 10 10 1
3 8.8 10 10 1
ITEM: CONTACTS 1 id1 id2 fx fy fz ftx fty ftz
1 2 -10000 3 4 0 3 4
EOD
run "$G" dem -i three.dump $opts --log /dev/null
[ $rc -eq 0 ] && oneline err "warning: 1 contacts of three.dump's step 3 are not listed in three.dump"
ok $? "a contact not listed: its spring at zero, with a warning ($(cat err))"
# 6. a dumped ft above the kernel's Coulomb limit (a lower --mu, another
# --model than the run's): capped at the first evaluation, with one warning
# line naming the file, the count and the largest (the reviewer's
# reproducer: ft (6000, 8000), f_n 1e4 at overlap 0.1, --mu 0.5: mu f_n =
# 5000, so |ft| 10000 -> 5000, 0.5 relative; silent before)
two 2000 0 0 6.9
rm -f o.dump; run "$G" dem -i two.dump $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
[ $rc -eq 0 ] && near "$2" 3000 1e-12 && near "$3" 4000 1e-12
ok $? "ft above mu f_n: capped to mu f_n = 5000 along ft ($2 $3)"
oneline err "warning: two.dump: step 7: 1 contacts' tangential forces exceed the Coulomb limit mu |f_n| of --mu 0.5 (f_n their dumped normal forces) and are capped" \
  && grep -q "contact 1, ids 1 2, |ft| 10000 > mu |f_n| 5000 by 1 relative" err
ok $? "  one warning line: file, step, count, the largest ($(cat err))"
# exactly at the limit (|ft| = mu f_n = 5000): no warning
two 1000 0 0 6.9
run "$G" dem -i two.dump $opts --log /dev/null
[ $rc -eq 0 ] && [ ! -s err ]; ok $? "  |ft| = mu f_n exactly: no warning ($(cat err))"

# 7. a %g dump (LAMMPS's default format): a pair touching by less than the
# printed digits resolve, with a tangential force, reads as apart (here
# its centres 2 - 4e-7 apart print as 7 at %g, gap 0): not a contact, no
# spring, one warning naming file, step and the rounding (6 digits: the
# bound 2 (3 x 5e-5 + 5e-6) = 3.1e-4 from the box's 20 and the radius 1);
# failed the whole -i before ("not in contact (gap 0)")
x2=$(awk 'BEGIN { printf "%g", 5 + 2 - 4e-7 }')
two 1 0 0 "$x2"
rm -f o.dump; run "$G" dem -i two.dump $opts -o o.dump --log /dev/null
[ $rc -eq 0 ] && [ "$x2" = 7 ] && oneline err "warning: two.dump: step 7: 1 contacts with a tangential force are apart in the printed numbers, within their rounding (6 significant digits: 0.00031; the largest gap 0, contact 1, ids 1 2)"
ok $? "a %g dump, a contact's overlap below print precision: no contact, a warning ($(cat err))"
n=$(awk '/^ITEM: CONTACTS/ { print $3; exit }' o.dump)
[ "$n" = 0 ]; ok $? "  no contact written (${n:-none})"
# a gap beyond that rounding is still an error
two 1 0 0 7.001
run "$G" dem -i two.dump $opts --log /dev/null
[ $rc -eq 1 ] && oneline err "two.dump: step 7: contact 1 (ids 1 2): a tangential force for a pair not in contact (gap 0.001, beyond the tolerance 0.00031)"
ok $? "  a gap of 1e-3 beyond it: exit 1, one line ($(cat err))"
# a %.17g dump resolves the same pair: a contact with its spring
# (ft 5e-3 below mu f_n = 0.5 x 1e5 x 4e-7 = 0.02)
x2=$(awk 'BEGIN { printf "%.17g", 5 + 2 - 4e-7 }')
two 0.001 0 0 "$x2"
rm -f o.dump; run "$G" dem -i two.dump $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
[ $rc -eq 0 ] && [ ! -s err ] && near "$4" 5e-6 1e-9; ok $? "  at %.17g: the contact and its spring |ft|/k_t = 5e-6 ($4)"

# 8. a tilted box compressed: the tilt scales with the box (xy with L_x),
# as an affine map diag(L/L0) takes the cell, so xy/L_x = 5/20 stays; the
# absolute tilt kept made L_x 8.9 < 2 xy = 10 an error (exit 2) before
rm -f c.dump; run "$G" dem -i tilt.dump --protocol iso --nu 0.012 --every 100000 -o c.dump --log /dev/null
set -- $(awk '/^ITEM: BOX/ { getline; lx = $2 - $1 } /^ITEM: TILT/ { getline; t = $1 } END { printf "%.17g %.17g", t / lx, lx }' c.dump)
[ $rc -eq 0 ] && near "$1" 0.25 1e-13 && lt "$2" 10; ok $? "a tilted box compressed to L_x $2 < 2 xy: xy/L_x = $1 = 0.25 kept ($(cat err))"
# a shear on top of the tilt read beyond the limit: a usage error naming
# -i's file and the largest --strain, before any output
rm -f s.dump; run "$G" dem -i tilt.dump --protocol shear --strain 0.3 -o s.dump --log /dev/null
[ $rc -eq 2 ] && [ ! -e s.dump ] && grep -q "the box of -i tilt.dump is tilted already (xy 5, L_x 20, L_y 20) and the shear adds to it: xy would reach 11, .*a --strain of at most 0.25" err
ok $? "--protocol shear past the limit from a tilted -i: usage error naming the file ($(head -1 err))"
run "$G" dem -i tilt.dump --protocol shear --nu 0.005 --strain 0.2 --rate 1e-2 --load-only --log /dev/null
ok $rc "  --strain 0.2 within it runs"

# 9. a second --contacts: a usage error (the second was ignored): a LAMMPS
# atoms dump and its dump local (the pair of two.dump at step 7)
cat >atoms.dump <<'EOD'
ITEM: TIMESTEP
7
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp pp pp
0 20
0 20
0 20
ITEM: ATOMS id radius x y z
1 1 5 10 10
2 1 6.9 10 10
EOD
cat >a.dump <<'EOD'
ITEM: TIMESTEP
7
ITEM: NUMBER OF ENTRIES
1
ITEM: BOX BOUNDS pp pp pp
0 20
0 20
0 20
ITEM: ENTRIES index c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8]
1 1 2 1.9 10000 -10000 0 0 0 3 4
EOD
sed 's/ 0 3 4$/ 0 6 8/' a.dump >b.dump
rm -f o.dump; run "$G" dem -i atoms.dump --contacts a.dump --preset lammps-hooke $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
[ $rc -eq 0 ] && near "$2" 3 1e-12 && near "$3" 4 1e-12; ok $? "-i a LAMMPS atoms dump, --contacts its dump local: ft (0, 3, 4) ($2 $3)"
run "$G" dem -i atoms.dump --contacts a.dump --contacts b.dump --preset lammps-hooke $opts --log /dev/null
[ $rc -eq 2 ] && grep -q "^granum dem: --contacts given 2 times ('a.dump', 'b.dump'): -i starts from one snapshot" err
ok $? "--contacts twice: usage error ($(head -1 err))"
# 10. --total-velocities XY,XZ,YZ: total velocities (LAMMPS's fix deform
# ... remap v) with the streaming part of the tilt rates h = d(xy, xz,
# yz)/dt, u = (h_xy lambda_y + h_xz lambda_z, h_yz lambda_z, 0).  Two
# spheres moving with the stream of h_xy = 0.2 in a box of 20 (vx = 0.2
# y/20), touching across the y face: 1 at y 0.5, 2 at y 19.4 (its image at
# -0.6, l = x1 - x2 = (0, 1.1, 0)).  Peculiar velocities 0; the contact's
# relative velocity is the stream's E l = (0.2/20) 1.1 = 0.011 along x
# (LAMMPS's ghost of 2 carries vx - h_xy), so the spring is
# |xi| = |(3 + g_t 0.011, 0, 4)|/k_t; without the option the velocities are
# taken as peculiar, relative 0.005 - 0.194 across the face:
# |(3 - 1.89, 0, 4)|/k_t
cat >tv.dump <<'EOD'
ITEM: TIMESTEP
7
ITEM: BOX pp pp pp
0 20
0 20
0 20
ITEM: PARTICLES 2 id x y z radius vx vy vz
1 10 0.5 10 1 0.005 0 0
2 10 19.4 10 1 0.194 0 0
ITEM: CONTACTS 1 id1 id2 fx fy fz ftx fty ftz
1 2 3 10000 4 3 0 4
EOD
rm -f o.dump; run "$G" dem -i tv.dump $opts --total-velocities 0.2,0,0 -o o.dump --log v.tsv
set -- $(contact0 o.dump)
ref=$(awk 'BEGIN { printf "%.17g", sqrt(3.11 ^ 2 + 16) / 1000 }')
[ $rc -eq 0 ] && [ ! -s err ] && near "$4" "$ref" 1e-12 && near "$1" 3 1e-12 && near "$3" 4 1e-12
ok $? "--total-velocities: the spring of a contact across the sheared face takes the stream's E l ($4 = $ref), ft given back"
ek=$(value Ekin 1 v.tsv)
near_abs "$ek" 0 1e-15; ok $? "  the peculiar velocities are 0: Ekin $ek"
v=$(awk '/^ITEM: PARTICLES/ { getline; print $6; exit }' o.dump)
near_abs "$v" 0 1e-15; ok $? "  the dump's vx is peculiar ($v)"
rm -f o.dump; run "$G" dem -i tv.dump $opts -o o.dump --log /dev/null
set -- $(contact0 o.dump)
ref=$(awk 'BEGIN { printf "%.17g", sqrt(1.11 ^ 2 + 16) / 1000 }')
near "$4" "$ref" 1e-12; ok $? "  without it the velocities are peculiar ($4 = $ref)"
run "$G" dem -i tv.dump $opts --total-velocities 0.2,0 --log /dev/null
[ $rc -eq 2 ] && grep -q "^granum dem: --total-velocities: '0.2,0' is not three numbers XY,XZ,YZ" err
ok $? "--total-velocities 0.2,0: usage error ($(head -1 err))"
run "$G" dem $opts --total-velocities 0.2,0,0 --log /dev/null
[ $rc -eq 2 ] && grep -q "go with -i" err; ok $? "--total-velocities without -i: usage error"
done_testing
