#!/bin/sh
# stream.sh -- granum state with --jobs 1 and columns that are sums reads
# the contacts of a LAMMPS pair of dumps in blocks of 65536 (granum-state(1),
# --jobs): the rows must be those of the whole snapshot byte for byte, the
# reference being --jobs 2, which reads every snapshot whole; a pair listed
# twice across blocks, and a bad field in a later block after a self
# contact in an earlier one, are refused with the same message, exit status
# and '# incomplete:' line.  The dumps: 30^3 spheres on a lattice of
# spacing 1 in a periodic box of 30 (radius 0.55), the +x, +y, +z
# neighbour pairs, 81 000 contacts a snapshot (two snapshots; a block is
# 65 536), written by awk below.
. "$top_srcdir/tests/tools/lib.sh"

# gen BAD: atoms to $TMPD/a.dump, contacts to $TMPD/p.dump; BAD 1: row
# 70001 of step 100 repeats row 3 as (j, i); BAD 2: row 5 of step 100 a
# self contact and row 70001 a field 1.2.3; BAD 3: the forces of the rows
# after 65536 (the second block) 20 times larger; BAD 4: so in step 100
# only
gen() {
  awk -v bad="$1" -v A="$TMPD/a.dump" -v P="$TMPD/p.dump" 'BEGIN {
    n = 30; N = n * n * n; srand(7)
    for (s = 0; s < 2; s++) {
      printf "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n", 100 * s, N > A
      printf "ITEM: BOX BOUNDS pp pp pp\n0 %d\n0 %d\n0 %d\n", n, n, n > A
      print "ITEM: ATOMS id type x y z radius" > A
      for (k = 0; k < N; k++) {
        x[k] = k % n + 0.5 + 0.02 * (rand() - 0.5)
        y[k] = int(k / n) % n + 0.5 + 0.02 * (rand() - 0.5)
        z[k] = int(k / (n * n)) + 0.5 + 0.02 * (rand() - 0.5)
        printf "%d 1 %.17g %.17g %.17g 0.55\n", k + 1, x[k], y[k], z[k] > A
      }
      printf "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ENTRIES\n%d\n", 100 * s, 3 * N + (bad == 1 && s == 1) > P
      printf "ITEM: BOX BOUNDS pp pp pp\n0 %d\n0 %d\n0 %d\n", n, n, n > P
      print "ITEM: ENTRIES index id1 id2 fx fy fz" > P
      row = 0
      for (k = 0; k < N; k++)
        for (d = 0; d < 3; d++) {
          ix = k % n; iy = int(k / n) % n; iz = int(k / (n * n))
          if (d == 0) ix = (ix + 1) % n; else if (d == 1) iy = (iy + 1) % n; else iz = (iz + 1) % n
          j = ix + n * iy + n * n * iz
          row++
          if (bad == 1 && s == 1 && row == 70001) {
            printf "%d %d %d 1 2 3\n", row, j3, i3 > P; row++
          }
          if (row == 3) { i3 = k + 1; j3 = j + 1 }
          jj = j + 1; f = "%.17g"
          if (bad == 2 && s == 1 && row == 5) jj = k + 1
          fz = sprintf("%.17g", 10 + rand())
          if (bad == 2 && s == 1 && row == 70001) fz = "1.2.3"
          sc = (bad == 3 || bad == 4 && s == 1) && row > 65536 ? 20 : 1
          if (sc != 1) fz = sprintf("%.17g", sc * fz)
          printf "%d %d %d %.17g %.17g %s\n", row, k + 1, jj, sc * 10 * rand(), sc * (rand() - 0.5), fz > P
        }
    }
  }'
}
cols="p,sxx,syy,szz,sxy,sxz,syz,Fxx,Fyy,Fzz,Fxy,C,Cstar,N4,M4,phi_r,nu,nustar,Fv,g3,sdev,rmean"
st="state --map id1=id1,id2=id2,fx=fx,fy=fy,fz=fz --only $cols"
gen 0
[ "$(grep -c . "$TMPD/p.dump")" -gt 160000 ]; ok $? "the contact dump has two snapshots of 81000 rows"
"$GRANUM" $st --jobs 2 --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/ref" 2>/dev/null
run "$GRANUM" $st --contacts "$TMPD/p.dump" "$TMPD/a.dump"
grep -v '^# command:' "$TMPD/ref" > "$TMPD/ref.x"; grep -v '^# command:' "$TMPD/out" > "$TMPD/out.x"
[ $rc -eq 0 ] && [ "$(grep -vc '^#' "$TMPD/out")" -eq 3 ] && cmp -s "$TMPD/out.x" "$TMPD/ref.x"
ok $? "sums streamed in blocks (--jobs 1): the rows of the whole snapshots (--jobs 2), byte for byte"
c=$(column C "$TMPD/out" | head -1)
near "$c" 6 1e-12; ok $? "C = 6 on the lattice ($c)"
# every column (the classes): read whole either way, the same rows
"$GRANUM" state --no-header --map id1=id1,id2=id2,fx=fx,fy=fy,fz=fz --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/all1" 2>/dev/null
"$GRANUM" state --no-header --jobs 2 --map id1=id1,id2=id2,fx=fx,fy=fy,fz=fz --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/all2" 2>/dev/null
[ -s "$TMPD/all1" ] && cmp -s "$TMPD/all1" "$TMPD/all2"; ok $? "every column streamed (the classes' window holds): --jobs 1 = --jobs 2"
# the classes' threshold far from the first block's (forces 20x larger
# after it): the window misses, each snapshot is read again whole; from
# stdin (not to be read twice) they are read whole at once
gen 3
m="--map id1=id1,id2=id2,fx=fx,fy=fy,fz=fz"
"$GRANUM" state --no-header $m --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/all1" 2>"$TMPD/err1"
rc1=$?
"$GRANUM" state --no-header --jobs 2 $m --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/all2" 2>/dev/null
"$GRANUM" state --no-header $m --contacts "$TMPD/p.dump" - < "$TMPD/a.dump" > "$TMPD/all3" 2>/dev/null
[ $rc1 -eq 0 ] && [ ! -s "$TMPD/err1" ] && [ "$(grep -c . "$TMPD/all1")" -eq 2 ] \
  && cmp -s "$TMPD/all1" "$TMPD/all2" && cmp -s "$TMPD/all1" "$TMPD/all3"
ok $? "every column, the window missed (read again whole): --jobs 1 = --jobs 2 = from stdin, 2 rows, exit 0, nothing on stderr"
for bad in 1 2; do
  gen $bad
  run "$GRANUM" $st --jobs 2 --contacts "$TMPD/p.dump" "$TMPD/a.dump"
  rc2=$rc; cp "$TMPD/out" "$TMPD/out2"; cp "$TMPD/err" "$TMPD/err2"
  run "$GRANUM" $st --contacts "$TMPD/p.dump" "$TMPD/a.dump"
  case $bad in 1) want="listed twice" what="a pair repeated as (j, i) in the second block" ;;
               2) want="non-numeric" what="a self contact in block 1, a bad field in block 2" ;; esac
  grep -v '^# command:' "$TMPD/out" > "$TMPD/out.x"; grep -v '^# command:' "$TMPD/out2" > "$TMPD/out2.x"
  [ $rc -eq 1 ] && [ $rc2 -eq 1 ] && cmp -s "$TMPD/out.x" "$TMPD/out2.x" && cmp -s "$TMPD/err" "$TMPD/err2" \
    && grep -q "$want" "$TMPD/err" && grep -q "p.dump:" "$TMPD/err" && [ "$(grep -vc '^#' "$TMPD/out")" -eq 2 ] \
    && grep -q '^# incomplete: error after 1 snapshot' "$TMPD/out"
  ok $? "$what: streamed = whole (exit 1, one row, the same message and incomplete line: $(cat "$TMPD/err"))"
done
# the window holds at step 0 and misses at step 100: step 100 alone is
# read again whole, by a new reader that skips step 0 first
gen 4
"$GRANUM" state --no-header $m --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/all1" 2>"$TMPD/err1"
rc1=$?
"$GRANUM" state --no-header --jobs 2 $m --contacts "$TMPD/p.dump" "$TMPD/a.dump" > "$TMPD/all2" 2>/dev/null
[ $rc1 -eq 0 ] && [ ! -s "$TMPD/err1" ] && [ "$(grep -c . "$TMPD/all1")" -eq 2 ] \
  && [ "$(cut -f1 "$TMPD/all1" | tr '\n' ' ')" = "0 100 " ] && cmp -s "$TMPD/all1" "$TMPD/all2"
ok $? "every column, the window missed in the second snapshot only (it alone read again): --jobs 1 = --jobs 2, steps 0 and 100, exit 0, nothing on stderr"
done_testing
