#!/bin/sh
# cg.sh -- granum cg.  References:
#  - the periodic lattice of granum-state(1)'s example (27 spheres r = 1/2 in
#    a box 3^3, normal forces 2, 1, 1 along x, y, z): each of 3 slabs holds 9
#    spheres: n = 1, nu = pi/6, C = 6, and the contact stress is the box's,
#    diag(2, 1, 1) (by hand: every slab is cut by the same contacts);
#  - tests/data/state-random.dump (numpy-made, box pp pp ff): the mean over
#    bins tiling the box of nu, n C, and the contact + boundary pressure
#    equal granum state's nu, C and p - pkin (the integrals of cell means
#    are exact, gn_cg.h);
#  - the bad-input cases of the man page.
. "$top_srcdir/tests/tools/lib.sh"
ex="$top_srcdir/tests/data/state-example.dump"
rnd="$top_srcdir/tests/data/state-random.dump"

run "$GRANUM" cg --kernel heaviside --profile z:3 --average 0:0 "$ex"
ok $rc "heaviside profile runs (exit 0)"
cp "$TMPD/out" "$TMPD/lat"
missing=$(columns_missing "$TMPD/lat" x y z rho nu vx vy vz sxx syy szz sxy sxz syz p \
         skxx scxx sbxx pk pc pb Fvxx C flags)
[ -z "$missing" ]; ok $? "the issue's columns are there${missing:+ (missing:$missing)}"
[ "$(column z "$TMPD/lat" | wc -l)" -eq 3 ]; ok $? "three rows, one a slab"
pi6=0.52359877559829887
# (the table read once, lib.sh table_values; the 21 values in one numcheck)
table_values "$TMPD/lat"
set --
for r in 1 2 3; do
  for q in nu:$pi6 n:1 C:6 sxx:2 syy:1 szz:1 sxy:0; do
    tv "${q%%:*}" $r; set -- "$@" "$tv" "${q#*:}" 1e-15
  done
done
near "$@"; good=$?
ok $good "lattice slabs: n = 1, nu = pi/6, C = 6, stress diag(2,1,1)"
# sigdev = sqrt(3 J2) of s = diag(2, 1, 1) (by hand: deviator (2, -1, -1)/3,
# J2 = 1/3): 1, sdev = 1/p = 3/4; the simple cubic fabric is isotropic: Fvdev 0
set --; fv=
for r in 1 2 3; do
  tv sigdev $r; set -- "$@" "$tv" 1 1e-15
  tv sdev $r; set -- "$@" "$tv" 0.75 1e-15
  tv Fvdev $r; fv="$fv $tv 0 1e-15"
done
good=0
near "$@" || good=1
# shellcheck disable=SC2086
near_abs $fv || good=1
ok $good "lattice slabs: sigdev = 1, sdev = 3/4, Fvdev = 0 (by hand)"
grep -q '^# averaged over 1 snapshots, steps 0 to 0' "$TMPD/lat"
ok $? "the number of snapshots averaged is in the provenance"

# one block per snapshot without --average
run "$GRANUM" cg --kernel heaviside --profile x:3 "$ex"
[ $rc -eq 0 ] && [ "$(grep -c '^# block: step' "$TMPD/out")" -eq 2 ]
ok $? "without --average: one block per snapshot"

# the box integrals against granum state (snapshot at step 10)
run "$GRANUM" cg --kernel heaviside --grid 2,2,4 --average 10:10 "$rnd"
ok $rc "heaviside grid on the random dump"
cp "$TMPD/out" "$TMPD/g"
"$GRANUM" state --only step,nu,C,p,pkin "$rnd" | awk -F'\t' '!/^#/ && $1 == 10' >"$TMPD/st"
awk -F'\t' '
  NR == FNR { nu = $2; C = $3; pc = $4 - $5; next }
  /^#/ { next }
  !h { for (i = 1; i <= NF; i++) col[$i] = i; h = 1; next }
  { k++; snu += $col["nu"]; sn += $col["n"]; sc += $col["coord"];
    sp += $col["pc"] + $col["pb"] }
  END {
    if (k != 16) exit 1
    e1 = snu / k - nu; e2 = sc / sn - C; e3 = sp / k - pc
    if (e1 < 0) e1 = -e1; if (e2 < 0) e2 = -e2; if (e3 < 0) e3 = -e3
    printf "# errors: nu %.3g C %.3g p %.3g\n", e1, e2, e3
    exit !(e1 <= 1e-14 && e2 <= 1e-13 && e3 <= 1e-13 * (pc < 0 ? -pc : pc) && pc != 0)
  }' "$TMPD/st" "$TMPD/g" >"$TMPD/res"
ok $? "mean of the bins = granum state's nu, C and contact pressure ($(cat "$TMPD/res"))"

# the same with Lucy on the periodic lattice (cell means: exact too)
run "$GRANUM" cg --kernel lucy --width 1.0 --grid 3,3,3 --average 0:0 --only nu,p "$ex"
awk -F'\t' '/^#/ { next } !h { h = 1; next }
  { s += $1; q += $2; k++ }
  END { d = s / k - 0.52359877559829887; e = q / k - 4 / 3;
        if (d < 0) d = -d; if (e < 0) e = -e
        exit !(k == 27 && d <= 1e-15 && e <= 1e-14) }' "$TMPD/out"
ok $? "lucy grid on the lattice: mean nu = pi/6, mean p = 4/3"

# VTK image data: well-formed XML, one value per cell of each scalar array
run "$GRANUM" cg --width 0.5 --grid 3,2,2 --average : --vti "$TMPD/f.vti" --only nu "$ex"
ok $rc "--vti runs"
# the .vti opened through gni_outfile_fopen (shared with the tables and the
# DEM checkpoints): a file that cannot be made is one line naming it, exit 1
run "$GRANUM" cg --width 0.5 --grid 3,2,2 --average : --vti "$TMPD/none/f.vti" --only nu "$ex"
[ $rc -eq 1 ] && oneline "$TMPD/err" "none/f.vti: cannot write: " && [ ! -e "$TMPD/none" ]
ok $? "--vti into a missing directory: exit 1, one line naming the file ($(cat "$TMPD/err"))"
# the .vti checks: the system python3 (stdlib only) before a python3 of
# PATH (a pyenv shim there costs 0.35 s of CPU a start, /usr/bin/python3 0.035)
PY=/usr/bin/python3; [ -x "$PY" ] || PY=$(command -v python3)
if [ -n "$PY" ]; then
  "$PY" - "$TMPD/f.vti" <<'PY' >"$TMPD/py" 2>&1
import sys, xml.etree.ElementTree as ET
r = ET.parse(sys.argv[1]).getroot()
img = r.find('ImageData')
assert r.get('type') == 'ImageData' and img.get('WholeExtent') == '0 3 0 2 0 2'
arrays = {a.get('Name'): a for a in img.iter('DataArray')}
for name, nc in (('rho', 1), ('nu', 1), ('velocity', 3), ('stress', 9)):
    vals = arrays[name].text.split()
    assert len(vals) == 12 * nc, (name, len(vals))
    [float(v) for v in vals]
PY
  ok $? "the .vti parses as VTK ImageData with 12 cells ($(head -c 200 "$TMPD/py"))"
else
  skip "python3 not found"
fi

# bad input and usage
run "$GRANUM" cg --profile z:3 "$ex"
[ $rc -eq 2 ] && grep -q 'width is required' "$TMPD/err"; ok $? "no --width: exit 2"
# a bad value: one line naming the option as given (--width and --cutoff
# were printed as '----width')
for a in "--width -1" "--cutoff 0" "--quad 25"; do
  run "$GRANUM" cg --grid 1,1,1 $a "$ex"
  [ $rc -eq 2 ] && grep -q -- "^granum cg: ${a% *}: '${a#* }' is not" "$TMPD/err"
  ok $? "cg $a: exit 2 naming ${a% *} ($(head -n 1 "$TMPD/err"))"
done
run "$GRANUM" cg --kernel heaviside "$ex"
[ $rc -eq 2 ] && grep -q 'profile' "$TMPD/err"; ok $? "no --profile/--grid: exit 2"
run "$GRANUM" cg --kernel heaviside --grid 0,1,1 "$ex"
[ $rc -eq 2 ]; ok $? "zero cells: exit 2"
run "$GRANUM" cg --width 0.6 --profile z:3 "$ex"
[ $rc -eq 1 ] && grep -q "the kernel's support 2Kw = 3.6 (cutoff K 3, width w 0.6) is wider than the period along z (3)" "$TMPD/err"
ok $? "kernel wider than the box: exit 1, the Gaussian's support 2 K w named as such ($(cat "$TMPD/err"))"
run "$GRANUM" cg --kernel lucy --width 2 --profile z:3 "$ex"
[ $rc -eq 1 ] && grep -q "the kernel's support 2c = 4 (c the width 2) is wider than the period along z (3)" "$TMPD/err"
ok $? "  Lucy's support 2c ($(cat "$TMPD/err"))"
run "$GRANUM" cg --kernel heaviside --profile z:3 --region :,:,5:7 "$rnd"
[ $rc -eq 1 ] && grep -q 'outside the box' "$TMPD/err"
ok $? "region outside the box: exit 1 ($(cat "$TMPD/err"))"
run "$GRANUM" cg --kernel heaviside --profile z:3 --vti x.vti "$ex"
[ $rc -eq 2 ]; ok $? "--vti without --average: exit 2"
run "$GRANUM" cg --kernel heaviside --profile z:3 --average 5:7 "$ex"
[ $rc -eq 1 ] && grep -q 'no snapshot with a step' "$TMPD/err"
ok $? "no snapshot in the --average range: exit 1"
run "$GRANUM" cg --kernel heaviside --profile z:2 --average 10:10 \
  --region ,,4.2:4.4 --only nu,rho,vx,flags "$rnd"
[ $rc -eq 0 ]; ok $? "a region above the particles runs"
f=$(value flags 1 "$TMPD/out"); v=$(value vx 1 "$TMPD/out")
[ $((f & 2)) -eq 2 ] && [ "$v" = nan ]
ok $? "an empty cell: flag 2, vx nan (flags $f, vx $v)"

# issue 9: finite inputs whose values overflow (lib.sh's ov_stress) -- exit 3
# naming the step and the column; before, inf was printed as a number with
# exit 0
# (cg: the grid is laid on the first box, and inside a box of 4 no value
# can overflow; in the box of 1e-104 the number density n = 2/1e-312 does:
# its snapshot alone)
ov_stress 1 >"$TMPD/ov1.dump"
run "$GRANUM" cg --grid 1,1,1 --kernel heaviside "$TMPD/ov1.dump"
[ $rc -eq 3 ] && grep -q "step 1: n overflows the range of a double" "$TMPD/err" \
  && ! grep -v '^#' "$TMPD/out" | grep -qi inf && tail -n 1 "$TMPD/out" | grep -q '^# incomplete:' \
  && [ "$(grep -v '^#' "$TMPD/out" | grep -c .)" -eq 1 ] && ! grep -q '^# block:' "$TMPD/out"
ok $? "cg: a density that overflows: exit 3 naming step 1 and n, the names line only ($(cat "$TMPD/err"))"
run "$GRANUM" cg --grid 1,1,1 --kernel heaviside --average : "$TMPD/ov1.dump"
[ $rc -eq 3 ] && grep -q "overflows" "$TMPD/err" && ! grep -v '^#' "$TMPD/out" | grep -qi inf
ok $? "cg --average over it: exit 3, no row with inf ($(cat "$TMPD/err"))"
# --vti with an overflow outside the printed columns (issue 9): before, the
# stress inf of a 1e-104 box was written as 0 in the .vti (exit 0)
printf 'ITEM: TIMESTEP\n1\nITEM: BOX pp pp pp\n0 1e-104\n0 1e-104\n0 1e-104\nITEM: PARTICLES 2 id x y z radius\n1 0 0 0 3e-105\n2 5e-105 0 0 3e-105\nITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 1e100 1e100 1e100\n' >"$TMPD/vov.dump"
run "$GRANUM" cg --grid 1,1,1 --kernel heaviside --average : --only C --vti "$TMPD/vov.vti" "$TMPD/vov.dump"
[ $rc -eq 3 ] && grep -q "vov.vti: cell 0 (0,0,0), .*: inf (overflows the range of a double); no file written" "$TMPD/err" \
  && [ ! -e "$TMPD/vov.vti" ]; ok $? "--vti: an infinite field refused, no file ($(cat "$TMPD/err"))"
# a stress sum that overflows in both signs (lib.sh's ov_cancel, inf - inf):
# before, sxx and p printed nan with exit 0 and flags 0, as a missing value
{ snap3 0; ov_cancel 1; } >"$TMPD/ovc.dump"
run "$GRANUM" cg --grid 1,1,1 --kernel heaviside --only sxx,p,flags "$TMPD/ovc.dump"
ovcheck "cg: a stress sum that overflows in both signs" '^# block: step 0$'
ov_cancel 1 >"$TMPD/ovc1.dump"
run "$GRANUM" cg --grid 1,1,1 --kernel heaviside --average : --only C --vti "$TMPD/ovc.vti" "$TMPD/ovc1.dump"
[ $rc -eq 3 ] && grep -q "ovc.vti: cell 0 (0,0,0), .*: inf (overflows the range of a double); no file written" "$TMPD/err" \
  && [ ! -e "$TMPD/ovc.vti" ]; ok $? "--vti: inf - inf refused as an overflow, no file ($(cat "$TMPD/err"))"
# the documented nan of --vti (cells without mass: flag 2) written as 0,
# the flags array saying which; the other cells as printed
run "$GRANUM" cg --kernel heaviside --grid 1,1,2 --average 10:10 \
  --region ,,4.0:4.4 --vti "$TMPD/e.vti" --only vx,flags --no-header "$rnd"
if [ $rc -eq 0 ] && [ -n "$PY" ]; then
  "$PY" - "$TMPD/e.vti" "$TMPD/out" <<'PY' >"$TMPD/py" 2>&1
import sys, math, xml.etree.ElementTree as ET
img = ET.parse(sys.argv[1]).getroot().find('ImageData')
a = {d.get('Name'): d.text.split() for d in img.iter('DataArray')}
rows = [l.split() for l in open(sys.argv[2]) if not l.startswith('#')]
assert len(rows) == 2 and len(a['flags']) == 2, (rows, a['flags'])
empty = 0
for k, (vx, fl) in enumerate(rows):
    f = int(fl)
    assert int(float(a['flags'][k])) == f, (k, a['flags'][k], f)
    v = float(a['velocity'][3 * k])
    if f & 2:
        empty += 1
        assert vx == 'nan' and v == 0.0, (k, vx, v)
    else:
        assert math.isfinite(float(vx)) and v == float(vx), (k, vx, v)
assert empty == 1, empty
PY
  ok $? "--vti: a cell without mass (flag 2, vx nan) written as velocity 0, the other as printed ($(head -c 300 "$TMPD/py"))"
else
  [ $rc -eq 0 ]; ok $? "--vti on a half-empty region runs (python3 not found for the file check)"
fi
# --only computes only the fields of its columns (gn_cg_opts.want: without
# stress columns no line integrals, ...): each group of columns, printed
# alone, byte for byte the full run's same columns.  The LAMMPS bed of
# lammps-bed.sh (masses, velocities, wall contacts, per-atom forces for
# --external), so that every group has values that are not 0 or nan
bed="$top_srcdir/tests/data/lammps"
gzip -dc "$bed/bed-atoms.dump.gz" >"$TMPD/ba" && gzip -dc "$bed/bed-pairs.dump.gz" >"$TMPD/bp"
cgbed() { "$GRANUM" cg --preset lammps-hooke --contacts "$TMPD/bp" --external --gravity 0,0,-1 \
  --width 0.5 --grid 2,2,8 "$@" "$TMPD/ba"; }
cgbed >"$TMPD/full" 2>"$TMPD/err"
ok $? "cg on the LAMMPS bed with --external runs ($(head -c 200 "$TMPD/err"))"
# the columns of the full run by name, in the order asked
pick() {
  awk -F'\t' -v cols="$1" 'BEGIN { nc = split(cols, want, ",") }
    /^#/ { next }
    !h { for (i = 1; i <= NF; i++) at[$i] = i; h = 1 }
    { s = $at[want[1]]; for (k = 2; k <= nc; k++) s = s "\t" $at[want[k]]; print s }' "$TMPD/full"
}
nz=""
for c in n rho nu C pk pc pb Fv bz sdev; do
  pick $c | awk 'NR > 1 && $1 != 0 && $1 != "nan" { f = 1 } END { exit !f }' || nz="$nz $c"
done
[ -z "$nz" ]; ok $? "the full run has values other than 0 and nan in every group${nz:+ (not:$nz)}"
bad="" rows=0
for cols in x,y,z n rho,vx,vy,vz,jx,jy,jz nu C,coord \
    sxx,syy,szz,sxy,sxz,syz,p,sigdev,sdev skxx,skyy,skzz,skxy,skxz,skyz,pk \
    scxx,scyy,sczz,scxy,scxz,scyz,pc sbxx,sbyy,sbzz,sbxy,sbxz,sbyz,pb \
    Fvxx,Fvyy,Fvzz,Fvxy,Fvxz,Fvyz,Fv,Fvdev bx,by,bz flags x,rho pc,x,nu,C; do
  if cgbed --only "$cols" >"$TMPD/part" 2>"$TMPD/err"; then
    pick "$cols" >"$TMPD/want"
    grep -v '^#' "$TMPD/part" | cmp -s - "$TMPD/want" || bad="$bad $cols"
    rows=$((rows + $(wc -l <"$TMPD/want")))
  else
    bad="$bad $cols(exit)"
  fi
done
[ -z "$bad" ] && [ "$rows" -eq $((14 * 33)) ]
ok $? "--only: each of 14 column lists as the full run's columns, byte for byte ($rows rows${bad:+; differ:$bad})"
# sigdev and Fvdev (sqrt(3 J2), Eq. 14) against awk's own arithmetic from
# the printed components of s and F^v, cell by cell (state-random.dump,
# 8 cells of a Gaussian); again with the first snapshot's forces times
# 2^400 (stresses beyond 2^300, which granum cg takes through the scaled
# deviator of gn_tensor_decompose)
dev_cols=sxx,syy,szz,sxy,sxz,syz,sigdev,Fvxx,Fvyy,Fvzz,Fvxy,Fvxz,Fvyz,Fvdev
j2() { awk -F'\t' -v o="$1" '/^#/ { next } !h { h = 1; next }
  { q = ($(o+1) + $(o+2) + $(o+3)) / 3; a = $(o+1) - q; b = $(o+2) - q; c = $(o+3) - q
    printf "%.17g %.17g\n", $(o+7), sqrt(3 * (0.5 * (a*a + b*b + c*c) + $(o+4)^2 + $(o+5)^2 + $(o+6)^2)) }' "$2"; }
awk 'BEGIN { k = 2 ^ 400 } /^ITEM: CONTACTS/ { c = (++nc == 1); print; next }
  /^ITEM:/ { c = 0 } c { $3 *= k; $4 *= k; $5 *= k; printf "%s %s", $1, $2; for (i = 3; i <= NF; i++) printf " %.17g", $i; print ""; next } { print }' \
  "$rnd" >"$TMPD/big.dump"
for d in "$rnd" "$TMPD/big.dump"; do
  run "$GRANUM" cg --width 0.6 --grid 2,2,2 --average 10:10 --only $dev_cols "$d"
  good=$rc nrow=0
  set --
  for o in 0 7; do
    while read -r got want; do
      nrow=$((nrow + 1))
      set -- "$@" "$got" "$want" 1e-13
    done <<EOF2
$(j2 $o "$TMPD/out")
EOF2
  done
  [ "$nrow" -gt 0 ] && { near "$@" || good=1; } # the 16 cells in one numcheck
  [ "$nrow" -eq 16 ] || good=1
  ok $good "sigdev and Fvdev: sqrt(3 J2) of the printed s and F^v in $nrow cells (awk; $(value sigdev 1 "$TMPD/out"))"
done
# --only's names (cli_only_columns, shared with state and polar): an unknown name and a
# list with an empty name are usage errors naming them, nothing on stdout
run "$GRANUM" cg --only p,nope --width 0.5 --grid 1,1,1 "$ex"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum cg: --only: no column 'nope' (see --list-columns)" "$TMPD/err"
ok $? "--only p,nope: exit 2 naming nope ($(head -1 "$TMPD/err"))"
run "$GRANUM" cg --only "p,,nu" --width 0.5 --grid 1,1,1 "$ex"
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "^granum cg: --only: 'p,,nu' is not a comma list of column names" "$TMPD/err"
ok $? "--only p,,nu: exit 2 naming the list ($(head -1 "$TMPD/err"))"
# --gravity through cli_option_vec3 (shared with granum state): three finite
# numbers X,Y,Z; a range lo:hi:step that makes three was taken before
for g in 0:2:1 1,2 1,2,nan; do
  run "$GRANUM" cg --width 0.5 --grid 1,1,1 --external --gravity "$g" --only p "$ex"
  [ $rc -eq 2 ] && grep -q "^granum cg: --gravity: '$g' is not three numbers GX,GY,GZ" "$TMPD/err"
  ok $? "--gravity $g: exit 2 naming it ($(head -1 "$TMPD/err"))"
done
# A LAMMPS atom dump without --contacts (id x y z radius vx vy vz mass) is
# read without contacts: nu, rho and the kinetic stress computed (the mean
# nu of the 8 Heaviside cells against awk's sum 4/3 pi r^3 / V, V = 27),
# coord, C, the fabric and the contact and total stresses nan with flag 32
# and a '# note', not the 0 of a packing without contacts (the binary
# before this change printed C 0 and p = pk); --external refused in one
# line naming the file and the snapshot; --vti writes the nan fields as 0
la="$top_srcdir/tests/data/lammps/hooke-atoms.dump.gz"
ref=$(gzip -dc "$la" | awk 'NR > 9 { nu += 4 / 3 * 3.14159265358979324 * $5 ^ 3 } END { printf "%.17g", nu / 27 }')
run "$GRANUM" cg --kernel heaviside --grid 2,2,2 --only nu,pk,C,coord,p,scxx,sxx,Fvxx,flags --no-header "$la"
good=$rc
[ -s "$TMPD/err" ] && good=1
[ "$(awk 'NF == 9 && $1 ~ /^[0-9.e+-]+$/ && $2 ~ /^[0-9.e+-]+$/ && $1 > 0 && $2 > 0 && $3 $4 $5 $6 $7 $8 == "nannannannannannan" && $9 == 32' "$TMPD/out" | wc -l)" -eq 8 ] || good=1
ok $good "no --contacts: 8 cells with nu, pk > 0 and C coord p scxx sxx Fvxx nan, flags 32, nothing on stderr ($(head -1 "$TMPD/out"))"
mnu=$(awk '{ s += $1 } END { if (NR) printf "%.17g", s / NR }' "$TMPD/out")
near "$mnu" "$ref" 1e-13; ok $? "no --contacts: mean nu of the cells = sum V_p / V ($mnu, awk $ref)"
run "$GRANUM" cg --kernel heaviside --grid 2,2,2 --only nu "$la"
grep -q "^# note: the contacts were not read (an atom dump without --contacts): .*(flag 32)" "$TMPD/out"
ok $? "no --contacts: a '# note' says why"
ba="$top_srcdir/tests/data/lammps/bed-atoms.dump.gz"
run "$GRANUM" cg --width 0.5 --profile z:4 --external --only nu "$ba"
[ $rc -eq 1 ] && oneline "$TMPD/err" "$ba: snapshot 70000: the contacts were not read (no --contacts), so the external residual is unknown"
ok $? "no --contacts with --external: exit 1, one line naming the file and snapshot ($(cat "$TMPD/err"))"
run "$GRANUM" cg --width 0.5 --grid 3,3,3 --average : --vti "$TMPD/nc.vti" --only nu "$la"
[ $rc -eq 0 ] && grep -q 'Name="contact_stress"' "$TMPD/nc.vti" && [ ! -s "$TMPD/err" ]
ok $? "no --contacts: --vti writes the file, the contact fields as 0 ($(head -1 "$TMPD/err"))"
# -o FILE.vti: the VTK image data alone, its arrays raw appended Float64
# (issue 13: a 3D-grid user pays for no table), no table written.  Every
# array against the table of the same run printed at 17 digits (which
# round-trips a double: equal, bit for bit), the stress tensors' symmetric
# parts against the s.. columns; nan kept where the table prints nan (a
# cell without mass, the contact fields without --contacts).  Before, -o
# f.vti wrote the table into f.vti.
if [ -n "$PY" ]; then
  cat >"$TMPD/rawvti.py" <<'PY'
import sys, struct, math, re
def read_vti(path):
    b = open(path, 'rb').read()
    assert b.startswith(b'<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" '), b[:80]
    i = b.index(b'<AppendedData encoding="raw">')
    u = b.index(b'_', i) + 1
    head = b[:u].decode()
    e = '<' if re.search(r'byte_order="(\w+)"', head).group(1) == 'LittleEndian' else '>'
    ext = [int(v) for v in re.search(r'WholeExtent="([^"]*)"', head).group(1).split()]
    nc = (ext[1] - ext[0]) * (ext[3] - ext[2]) * (ext[5] - ext[4])
    a, end = {}, 0
    for m in re.finditer(r'<DataArray type="Float64" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" offset="(\d+)"/>', head):
        k, off = int(m.group(2)), int(m.group(3))
        nb, = struct.unpack(e + 'Q', b[u + off:u + off + 8])
        assert off == end and nb == nc * k * 8, (m.group(1), off, end, nb)
        a[m.group(1)] = struct.unpack(e + '%dd' % (nb // 8), b[u + off + 8:u + off + 8 + nb])
        end = off + 8 + nb
    assert b[u + end:] == b'\n  </AppendedData>\n</VTKFile>\n', b[u + end:u + end + 60]
    return nc, a
nc, a = read_vti(sys.argv[1])
rows = [l.rstrip('\n').split('\t') for l in open(sys.argv[2]) if not l.startswith('#')]
cols, rows = rows[0], rows[1:]
assert len(rows) == nc and nc > 0, (len(rows), nc)
ci = {c: i for i, c in enumerate(cols)}
def same(v, t):
    t = float(t)
    return v == t or (math.isnan(v) and math.isnan(t))
nnan = nval = 0
for k, r in enumerate(rows):
    def chk(name, i, col):
        global nnan, nval
        v = a[name][i]
        assert same(v, r[ci[col]]), (k, name, i, col, v, r[ci[col]])
        nval += 1
        nnan += math.isnan(v)
    for name, col in (('rho', 'rho'), ('nu', 'nu'), ('number', 'n'), ('C', 'C'),
                      ('p', 'p'), ('flags', 'flags')):
        chk(name, k, col)
    for q, x in enumerate('xyz'):
        chk('velocity', 3 * k + q, 'v' + x)
        chk('body_force', 3 * k + q, 'b' + x)
    for name, pre in (('stress', 's'), ('kinetic_stress', 'sk'), ('contact_stress', 'sc'),
                      ('boundary_stress', 'sb'), ('fabric', 'Fv')):
        t = a[name][9 * k:9 * k + 9]
        for c in ('xx', 'yy', 'zz', 'xy', 'xz', 'yz'):
            i, j = 'xyz'.index(c[0]), 'xyz'.index(c[1])
            v = 0.5 * (t[3 * i + j] + t[3 * j + i])
            assert same(v, r[ci[pre + c]]), (k, name, c, v, r[ci[pre + c]])
            nval += 1
            nnan += math.isnan(v)
print(nc, 'cells,', nval, 'values,', nnan, 'nan')
assert nnan >= int(sys.argv[3]) and (nnan == 0) == (sys.argv[3] == '0'), nnan
PY
  for cs in "gauss|--width 0.7 --grid 3,4,2 --average 10:10|$rnd|0" \
            "empty|--kernel heaviside --grid 1,1,2 --average 10:10 --region ,,4.0:4.4|$rnd|1" \
            "nocontacts|--width 0.5 --grid 3,3,3|$la|27"; do
    IFS='|' read -r name opts file nmin <<EOF
$cs
EOF
    # shellcheck disable=SC2086
    run "$GRANUM" cg $opts -o "$TMPD/r.vti" "$file"
    good=$rc; [ -s "$TMPD/out" ] || [ -s "$TMPD/err" ] && good=1
    # shellcheck disable=SC2086
    [ $good -eq 0 ] && run "$GRANUM" cg $opts -o "$TMPD/r.tsv" "$file" && good=$rc
    [ $good -eq 0 ] && "$PY" "$TMPD/rawvti.py" "$TMPD/r.vti" "$TMPD/r.tsv" "$nmin" >"$TMPD/py" 2>&1
    good=$((good + $?))
    ok $good "-o FILE.vti ($name: $opts): raw image data alone, every array = the table's 17 digits ($(tail -c 300 "$TMPD/py"))"
  done
else
  skip "python3 not found"
fi
# several snapshots without --average: one grid does not hold them (exit
# 1, one line, no file); --only and the table's format options refused
run "$GRANUM" cg --width 0.7 --grid 2,2,2 -o "$TMPD/m.vti" "$rnd"
[ $rc -eq 1 ] && oneline "$TMPD/err" "step 20: a second snapshot (after step 10), and $TMPD/m.vti holds one grid: give --average" \
  && [ ! -e "$TMPD/m.vti" ] && [ ! -s "$TMPD/out" ]
ok $? "-o FILE.vti, several snapshots, no --average: exit 1, one line, no file ($(cat "$TMPD/err"))"
for bad in "--only nu" "--precision 6" "--format csv" "--no-header"; do
  # shellcheck disable=SC2086
  run "$GRANUM" cg --width 0.7 --grid 2,2,2 --average 10:10 $bad -o "$TMPD/m.vti" "$rnd"
  [ $rc -eq 2 ] && grep -q "^granum cg: -o $TMPD/m.vti: " "$TMPD/err" && [ ! -e "$TMPD/m.vti" ]
  ok $? "-o FILE.vti with $bad: exit 2 ($(head -1 "$TMPD/err"))"
done
# the arrays are written in place: a FIFO is refused in one line, before
# anything goes into it (the binary of 0e93792 wrote the XML, 1.8 kB of a
# file cut short, then refused)
if mkfifo "$TMPD/p.vti" 2>/dev/null; then
  timeout 20 cat "$TMPD/p.vti" >"$TMPD/p.got" &
  cpid=$!
  run "$GRANUM" cg --width 0.7 --grid 2,2,2 --average 10:10 -o "$TMPD/p.vti" "$rnd"
  wait "$cpid" 2>/dev/null
  [ $rc -eq 1 ] && oneline "$TMPD/err" "p.vti: cannot seek: " && [ -e "$TMPD/p.got" ] && [ ! -s "$TMPD/p.got" ]
  ok $? "-o FIFO.vti: exit 1, one line, nothing written into the pipe ($(wc -c < "$TMPD/p.got") bytes; $(cat "$TMPD/err"))"
  rm -f "$TMPD/p.vti"
else
  skip "mkfifo failed"
fi
# -o FILE.vti carries the table's provenance (issue 13: before, none): the
# "# " lines of the same run's table (its command line naming r.tsv for
# r.vti), one a tuple of the image's FieldData String array "provenance";
# VTK's own reader (python3-vtk9, when importable) reads the file back with
# the 13 cell arrays and that array.  On 15f4073 the file had no FieldData.
if [ -n "$PY" ]; then
  cat >"$TMPD/prov.py" <<'PY'
import sys, re
b = open(sys.argv[1], 'rb').read()
head = b[:b.index(b'<AppendedData')].decode()
m = re.search(r'<FieldData>\s*<DataArray type="String" Name="provenance" NumberOfTuples="(\d+)" format="ascii">([^<]*)</DataArray>\s*</FieldData>\s*<Piece', head)
assert m, head[:400]
codes = [int(v) for v in m.group(2).split()]
assert codes and codes[-1] == 0, codes[-5:]
got = bytes(codes[:-1]).decode().split('\0')
want = [l[2:].rstrip('\n').replace(sys.argv[3], sys.argv[1]) for l in open(sys.argv[2]) if l.startswith('# ')]
assert len(got) == int(m.group(1)) and got == want and len(want) >= 7, (got, want)
try:
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader
except ImportError:
    print(len(got), 'lines; vtk not importable'); sys.exit(0)
r = vtkXMLImageDataReader(); r.SetFileName(sys.argv[1]); r.Update()
d = r.GetOutput(); cd = d.GetCellData()
a = d.GetFieldData().GetAbstractArray('provenance')
names = sorted(cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays()))
assert cd.GetNumberOfArrays() == 13 and d.GetNumberOfCells() == int(sys.argv[4]), names
assert [a.GetValue(i) for i in range(a.GetNumberOfValues())] == want
print(len(got), 'lines; vtk read', d.GetNumberOfCells(), 'cells,', names)
PY
  sed -n '1,118p' "$ex" >"$TMPD/ex1.dump" # its first snapshot (step 0)
  for cs in "average|--width 0.7 --grid 3,4,2 --average 10:10|$rnd|24" \
            "one snapshot|--kernel heaviside --profile z:3|$TMPD/ex1.dump|3"; do
    rm -f "$TMPD/py"
    IFS='|' read -r name opts file nc <<EOF
$cs
EOF
    # shellcheck disable=SC2086
    run "$GRANUM" cg $opts -o "$TMPD/r.vti" "$file"
    good=$rc
    # shellcheck disable=SC2086
    [ $good -eq 0 ] && run "$GRANUM" cg $opts -o "$TMPD/r.tsv" "$file" && good=$rc
    [ $good -eq 0 ] && "$PY" "$TMPD/prov.py" "$TMPD/r.vti" "$TMPD/r.tsv" "$TMPD/r.tsv" "$nc" >"$TMPD/py" 2>&1
    good=$((good + $?))
    ok $good "-o FILE.vti ($name): the table's provenance lines as FieldData ($(tail -c 300 "$TMPD/py"))"
  done
else
  skip "python3 not found"
fi
done_testing
