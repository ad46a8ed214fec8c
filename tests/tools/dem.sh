#!/bin/sh
# dem.sh -- granum dem: the protocol reaches its targets, the dump feeds
# granum state (whose stress equals the kernel's log), HDF5, restart from a
# dump, usage errors.
. "$top_srcdir/tests/tools/lib.sh"
G=$GRANUM
small="-n 60 --nu0 0.2 --rate 5e-3 --relax-time 200 --gas-time 20"

run "$G" dem --help
ok $rc "--help exits 0"
grep -q "granum dem" "$TMPD/out"; ok $? "--help names granum dem"

run "$G" dem $small --nu 0.72 --every 500 -o "$TMPD/d.dump" --log "$TMPD/log.tsv"
ok $rc "iso protocol runs (exit $rc)"
[ ! -s "$TMPD/out" ]; ok $? "nothing on stdout with --log"
nu=$(column nu "$TMPD/log.tsv" | tail -1)
near "$nu" 0.72 1e-12; ok $? "target nu reached ($nu)"
stage=$(column stage "$TMPD/log.tsv" | tail -1)
[ "$stage" = 2 ]; ok $? "last row is the relaxation (stage $stage)"
ratio=$(column ratio "$TMPD/log.tsv" | tail -1)
lt "$ratio" 1e-3; ok $? "relaxed: Ekin/Epot = $ratio < 1e-3"
run "$G" state --only step,nu,C,Cstar,p "$TMPD/d.dump"
ok $rc "granum state reads the dump"
cp "$TMPD/out" "$TMPD/state.tsv"
nl=$(column step "$TMPD/log.tsv" | wc -l); ns=$(column step "$TMPD/state.tsv" | wc -l)
[ "$nl" = "$ns" ] && [ "$nl" -gt 5 ]; ok $? "one snapshot per log row ($nl, $ns)"
C=$(column Cstar "$TMPD/state.tsv" | tail -1)
gt "$C" 4; ok $? "C* = $C > 4 at nu = 0.72"
column p "$TMPD/state.tsv" >"$TMPD/ps"; column p "$TMPD/log.tsv" >"$TMPD/pl"
paste "$TMPD/ps" "$TMPD/pl" | near_rows 1e-12 0
ok $? "granum state's p of every snapshot equals the kernel's (1e-12)"
column C "$TMPD/state.tsv" >"$TMPD/cs"; column C "$TMPD/log.tsv" >"$TMPD/cl"
cmp -s "$TMPD/cs" "$TMPD/cl"; ok $? "granum state's C equals the kernel's"

# the same run is reproducible; another seed is not the same
run "$G" dem $small --nu 0.72 --every 500 --no-header
cp "$TMPD/out" "$TMPD/a"
grep -v '^#' "$TMPD/log.tsv" | tail -n +2 | cmp -s - "$TMPD/a"; ok $? "same seed, same log"
run "$G" dem $small --nu 0.72 --every 500 --no-header --seed 2
cmp -s "$TMPD/out" "$TMPD/a"; [ $? -ne 0 ]; ok $? "another seed, another run"

# restart from the dump's last snapshot: 0 steps reproduce its state (C
# exactly; p to 1e-8: the restart evaluates the dashpots with v(t), the run
# with the predicted velocity v(t) + a(t) dt/2, and the dump has no a)
run "$G" dem -i "$TMPD/d.dump" --protocol gas --steps 0 --no-header
pr=$(cut -f12 "$TMPD/out"); pd=$(tail -1 "$TMPD/pl")
near "$pr" "$pd" 1e-8; ok $? "restart: the last snapshot's p ($pr, $pd)"
[ "$(cut -f10 "$TMPD/out")" = "$(tail -1 "$TMPD/cl")" ]; ok $? "restart: the last snapshot's C"
run "$G" dem -i "$TMPD/d.dump" --protocol gas --steps 100 --every 50 --no-header
[ $rc -eq 0 ] && [ "$(wc -l <"$TMPD/out")" -eq 3 ]; ok $? "restart: 100 more steps"

# HDF5
run "$G" dem $small --nu 0.7 --every 2000 -o "$TMPD/d.h5" --log "$TMPD/log5.tsv"
ok $rc "HDF5 dump"
run "$G" state --only p "$TMPD/d.h5"
p5=$(column p "$TMPD/out" | tail -1); pl5=$(column p "$TMPD/log5.tsv" | tail -1)
near "$p5" "$pl5" 1e-12; ok $? "granum state on the HDF5 dump ($p5)"

# uniaxial, frictional, Hertz: the cycle returns to Lz0; load-only ends at the strain
run "$G" dem $small --nu 0.66 --mu 0.3 --protocol uniaxial --strain 0.04 --rate 1e-2 --every 20
ok $rc "uniaxial cycle with friction"
cp "$TMPD/out" "$TMPD/uni.tsv"
lz=$(awk -F'\t' '/^#/ { next } !h { h = 1; next } { if ($3 == 2) z = $6; last = $6 } END { print z - last }' "$TMPD/uni.tsv")
lt "$lz" 1e-12 && gt "$lz" -1e-12; ok $? "cycle returns to Lz0 (diff $lz)"
emax=$(column ezz "$TMPD/uni.tsv" | sort -g | tail -1)
gt "$emax" 0.035 && le "$emax" 0.040000000000001; ok $? "largest ezz $emax close to 0.04"
sl=$(column sliding "$TMPD/uni.tsv" | sort -g | tail -1)
gt "$sl" 0; ok $? "some contacts slide ($sl)"
run "$G" dem $small --nu 0.66 --model hertz --gn 2000 --protocol uniaxial --strain 0.04 --rate 1e-2 --load-only --every 100000
ok $rc "hertz uniaxial loading"
ez=$(column ezz "$TMPD/out" | tail -1)
near "$ez" 0.04 1e-12; ok $? "load-only ends at ezz = 0.04 ($ez)"
lx=$(column Lx "$TMPD/out" | tail -2 | head -1); lx2=$(column Lx "$TMPD/out" | tail -1)
[ "$lx" = "$lx2" ]; ok $? "x fixed during uniaxial"

# --restitution: g_n = -2 ln(e) sqrt(m* k/(pi^2 + ln^2 e)) of the smallest
# pair (w = 1: all pairs, m* = m/2), written in the provenance
run "$G" dem -n 8 -w 1 --nu0 0.05 --protocol gas --steps 1 --restitution 0.8
g=$(sed -n 's/^# model linear: kn [^ ]* gn \([^ ]*\) .*/\1/p' "$TMPD/out")
gref=$(awk 'BEGIN { pi = atan2(0, -1); m = 0.5 * 2000 * 4 / 3 * pi; l = log(0.8);
  printf "%.17g", -2 * l * sqrt(m * 1e5 / (pi * pi + l * l)) }')
near "$g" "$gref" 1e-14; ok $? "--restitution 0.8: gn = $g ($gref)"
# progress: only with --progress when stderr is not a terminal
run "$G" dem -n 8 --nu0 0.05 --protocol gas --steps 10
[ ! -s "$TMPD/err" ]; ok $? "no progress line when stderr is not a terminal"
run "$G" dem -n 8 --nu0 0.05 --protocol gas --steps 10 --progress
grep -q "granum dem: done" "$TMPD/err"; ok $? "--progress: a progress line on stderr"

# usage errors and numerical failure
run "$G" dem --gn 10 --restitution 0.9
[ $rc -eq 2 ]; ok $? "--gn with --restitution: exit 2"
run "$G" dem --model hertz --restitution 0.9
[ $rc -eq 2 ]; ok $? "hertz --restitution: exit 2"
run "$G" dem --nu 0.1
[ $rc -eq 2 ]; ok $? "--nu below --nu0: exit 2"
run "$G" dem -n 0
[ $rc -eq 2 ] && grep -q "Try 'granum dem --help'" "$TMPD/err"; ok $? "-n 0: exit 2"
run "$G" dem --gn 1e9
[ $rc -eq 2 ]; ok $? "overdamped: exit 2"
run "$G" dem -n 1 --nu0 0.1 --protocol gas
[ $rc -eq 3 ] && grep -q "box length" "$TMPD/err"; ok $? "box too small: exit 3"
run "$G" dem $small --nu 0.7 -o /nonexistent/dir/x.dump
[ $rc -eq 1 ]; ok $? "unwritable dump: exit 1"
run "$G" dem -i /nonexistent.dump
[ $rc -eq 1 ]; ok $? "missing input dump: exit 1"
# exact restart: a checkpoint carries everything (tangential springs, the
# neighbour list, forces, displacements); --restart continues bit for bit
# as the uninterrupted run (frictional packing, so that the springs count)
run "$G" dem $small --nu 0.66 --mu 0.5 --every 100000 --checkpoint "$TMPD/prep.ck" -o "$TMPD/prep.dump" --log /dev/null
ok $rc "checkpoint written"
run "$G" dem --restart "$TMPD/prep.ck" --protocol gas --steps 400 --every 100 --no-header
cp "$TMPD/out" "$TMPD/A.tsv"
run "$G" dem --restart "$TMPD/prep.ck" --protocol gas --steps 150 --every 150 --no-header --checkpoint "$TMPD/mid.ck"
cp "$TMPD/out" "$TMPD/B.tsv"
run "$G" dem --restart "$TMPD/mid.ck" --protocol gas --steps 250 --every 50 --no-header
cp "$TMPD/out" "$TMPD/C.tsv"
ok $rc "--restart from the checkpoint runs"
s0=$(head -1 "$TMPD/A.tsv" | cut -f1)
[ "$s0" -gt 1000 ] 2>/dev/null; ok $? "restart continues the step count ($s0)"
awk -F'\t' -v s0="$s0" '($1 - s0) % 100 == 0 && $1 - s0 >= 200' "$TMPD/A.tsv" >"$TMPD/a"
awk -F'\t' -v s0="$s0" '($1 - s0) % 100 == 0 && $1 - s0 >= 200' "$TMPD/C.tsv" >"$TMPD/c"
[ "$(wc -l <"$TMPD/a")" -eq 3 ] && cmp -s "$TMPD/a" "$TMPD/c"; ok $? "interrupted at step +150 and restarted: rows +200..+400 bit for bit the same"
tail -1 "$TMPD/B.tsv" | cut -f11- >"$TMPD/b1"; head -1 "$TMPD/C.tsv" | cut -f11- >"$TMPD/c1"
cmp -s "$TMPD/b1" "$TMPD/c1"; ok $? "the restarted state: p, stresses and energies exactly those written (springs kept)"
printf 'granum dem checkpoint 1\nmodel 7\n' >"$TMPD/bad.ck"
run "$G" dem --restart "$TMPD/bad.ck"
[ $rc -eq 1 ] && grep -q "bad.ck:2:" "$TMPD/err"; ok $? "a bad checkpoint: exit 1 with FILE:LINE"
head -c 3000 "$TMPD/mid.ck" >"$TMPD/cut.ck"
run "$G" dem --restart "$TMPD/cut.ck"
[ $rc -eq 1 ] && grep -q "cut.ck:" "$TMPD/err"; ok $? "a truncated checkpoint: exit 1 with FILE:LINE"

# stability (issue 9): --dt beyond t_c/2 is a usage error; an unstable run
# stops with exit 3 naming the step, the dump and log so far kept
run "$G" dem -n 60 --dt 1e6
[ $rc -eq 2 ] && grep -q "exceeds t_c/2" "$TMPD/err"; ok $? "--dt 1e6: exit 2"
run "$G" dem -n 60 --dt 1
[ $rc -eq 2 ]; ok $? "--dt 1 (2 t_c): exit 2"
run "$G" dem -i "$TMPD/d.dump" --protocol gas --steps 3000 --dt-factor 0.5 --gn 0 --gb 0 --every 5 -o "$TMPD/f.dump" --log "$TMPD/f.tsv"
[ $rc -eq 3 ] && grep -q "step [0-9]*:" "$TMPD/err"; ok $? "unstable run (dt = t_c/2, undamped packing): exit 3, step named"
run "$G" state --only step "$TMPD/f.dump"
nd=$(column step "$TMPD/out" | wc -l); nl=$(column step "$TMPD/f.tsv" | wc -l)
[ $rc -eq 0 ] && [ "$nd" -ge 1 ] && [ "$nd" = "$nl" ]; ok $? "the dump so far is valid ($nd snapshots, $nl log rows)"
done_testing
