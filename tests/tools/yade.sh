#!/bin/sh
# yade.sh -- the YADE exporter (share/granum/yade/granum_export.py): a
# periodic, sheared YADE packing written by write(O, ...) gives, through
# granum state, YADE's own utils.getStress() (--tension-positive; granum's
# tensor is the symmetric part), avgNumInteractions() as C and, with
# --normal dump, utils.fabricTensor(), all to round-off.  The references are
# YADE's (tests/data/yade/periodic.py prints them with repr()).  Skipped
# when Debian's yade is not installed.
. "$top_srcdir/tests/tools/lib.sh"
if ! command -v yade >/dev/null 2>&1; then
  skip "yade not installed (Debian: apt-get install yade)"
  done_testing
  exit 0
fi
exp="$top_srcdir/share/granum/yade"
( cd "$TMPD" && timeout 600 yade -n -x "$top_srcdir/tests/data/yade/periodic.py" "$exp" "$TMPD/run.dump" "$TMPD/ref.txt" ) > "$TMPD/yade.log" 2>&1
ok $? "the YADE run writes its dump (yade -n -x periodic.py)"
[ -s "$TMPD/run.dump" ] && [ -s "$TMPD/ref.txt" ] || { diag "$TMPD/yade.log"; }
ref() { awk -v k="$1" '$1 == k { print $2 }' "$TMPD/ref.txt"; }
gt "$(ref ncelldist)" 10; ok $? "the packing has contacts across the periodic boundaries ($(ref ncelldist) with cellDist != 0)"
grep -q '^ITEM: TILT ' "$TMPD/run.dump"; ok $? "the sheared cell is written as a tilted box"

run "$GRANUM" state --tension-positive --normal dump --only N,contacts,C,sxx,syy,szz,sxy,sxz,syz,Fxx,Fyy,Fzz,Fxy,Fxz,Fyz "$TMPD/run.dump"
ok $rc "granum state reads the exported dump ($(head -c 200 "$TMPD/err"))"
v() { column "$1" "$TMPD/out"; }
[ "$(v N)" = "$(ref nbodies)" ]; ok $? "N = the number of YADE bodies ($(v N))"
near "$(v C)" "$(ref Z)" 1e-14; ok $? "C = avgNumInteractions() ($(v C) vs $(ref Z))"
# the scale of the stress, for the off-diagonal components
S=$(ref s00 | tr -d -)
for c in 00:sxx 11:syy 22:szz; do
  near "$(v ${c#*:})" "$(ref s${c%:*})" 1e-12; ok $? "${c#*:} = getStress()[${c%:*}] ($(v ${c#*:}) vs $(ref s${c%:*}))"
done
for c in 01:sxy 02:sxz 12:syz; do
  ij=${c%:*}; ji=$(echo "$ij" | rev)
  sym=$(awk -v a="$(ref s$ij)" -v b="$(ref s$ji)" 'BEGIN { printf "%.17g", (a + b) / 2 }')
  near_abs "$(v ${c#*:})" "$sym" "$(awk -v s="$S" 'BEGIN { print 1e-12 * s }')"
  ok $? "${c#*:} = (getStress()[$ij] + [$ji])/2 ($(v ${c#*:}) vs $sym)"
done
for c in 00:Fxx 11:Fyy 22:Fzz 01:Fxy 02:Fxz 12:Fyz; do
  near_abs "$(v ${c#*:})" "$(ref F${c%:*})" 1e-14; ok $? "${c#*:} (--normal dump) = fabricTensor()[${c%:*}] ($(v ${c#*:}) vs $(ref F${c%:*}))"
done
# the branch direction instead: another tensor, not YADE's
run "$GRANUM" state --only Fxx "$TMPD/run.dump"
d=$(awk -v a="$(column Fxx "$TMPD/out")" -v b="$(ref F00)" 'BEGIN { d = a - b; print (d < 0 ? -d : d) }')
gt "$d" 1e-12; ok $? "--normal branch (the default) differs from fabricTensor() ($d): the dump's normal is what matched"
# the exporter's force sign: compression positive by default
run "$GRANUM" state --only p "$TMPD/run.dump"
gt "$(column p "$TMPD/out")" 0; ok $? "a compressed packing has p > 0 (force on id1 = -(normalForce + shearForce))"
done_testing
