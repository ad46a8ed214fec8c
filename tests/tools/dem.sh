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

# the deviatoric modes (kumar-2014 §3.4): D2 keeps Ly and the volume, D3
# keeps Lx = Ly and the volume; the box follows L_a0 exp(D_a eps) and
# returns to L0 after the cycle; eps reaches --strain
run "$G" dem $small --nu 0.68 --protocol d2 --strain 0.04 --rate 1e-2 --every 20
ok $rc "d2 loading and unloading"
cp "$TMPD/out" "$TMPD/d2.tsv"
awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["stage"] == 2 { x0 = $c["Lx"]; y0 = $c["Ly"]; z0 = $c["Lz"]; nu0 = $c["nu"] }
  $c["stage"] == 4 { n++; e = $c["eps"]
    d = $c["Lx"] / (x0 * exp(e)) - 1; if (d < 0) d = -d; if (d > m) m = d
    d = $c["Lz"] / (z0 * exp(-e)) - 1; if (d < 0) d = -d; if (d > m) m = d
    if ($c["Ly"] != y0) bad++
    d = $c["nu"] / nu0 - 1; if (d < 0) d = -d; if (d > mv) mv = d
    if (e > emax) emax = e; last = $c["Lx"] - x0 }
  END { printf "%d %.3g %d %.3g %.17g %.17g\n", n, m, bad, mv, emax, last }' "$TMPD/d2.tsv" >"$TMPD/d2.chk"
read n m bad mv emax last <"$TMPD/d2.chk"
[ "$n" -gt 5 ] && lt "$m" 1e-14 && [ "$bad" = 0 ]; ok $? "d2: Lx = Lx0 e^eps, Lz = Lz0 e^-eps, Ly fixed ($n rows, $m)"
lt "$mv" 1e-13; ok $? "d2: volume fraction constant ($mv)"
gt "$emax" 0.039 && le "$emax" 0.04; ok $? "d2: largest eps $emax close to 0.04"
near_abs "$last" 0 1e-12; ok $? "d2: back to Lx0 ($last)"
run "$G" dem $small --nu 0.68 --protocol d3 --strain 0.04 --rate 1e-2 --load-only --every 50
ok $rc "d3 loading"
awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["stage"] == 2 { nu0 = $c["nu"] }
  $c["stage"] == 4 { if ($c["Lx"] != $c["Ly"]) bad++; d = $c["nu"] / nu0 - 1; if (d < 0) d = -d; if (d > mv) mv = d; e = $c["eps"] }
  END { printf "%d %.3g %.17g\n", bad, mv, e }' "$TMPD/out" >"$TMPD/d3.chk"
read bad mv e <"$TMPD/d3.chk"
[ "$bad" = 0 ] && lt "$mv" 1e-13; ok $? "d3: Lx = Ly, volume constant ($mv)"
near "$e" 0.04 1e-12; ok $? "d3 --load-only ends at eps = 0.04 ($e)"
# cyclic pure shear, two cycles of a triangle wave: eps in [-A, A], back to L0
run "$G" dem $small --nu 0.68 --protocol cyclic --cycles 2 --wave linear --strain 0.02 --rate 1e-2 --every 10
ok $rc "cyclic pure shear, 2 cycles"
lo=$(column eps "$TMPD/out" | sort -g | head -1); hi=$(column eps "$TMPD/out" | sort -g | tail -1)
ge "$hi" 0.019 && le "$hi" 0.02 && le "$lo" -0.019 && ge "$lo" -0.02; ok $? "cyclic: eps from $lo to $hi"
st=$(column stage "$TMPD/out" | tail -1); ez=$(column ezz "$TMPD/out" | tail -1)
[ "$st" = 5 ] && near_abs "$ez" 0 1e-14; ok $? "cyclic: stage 5, ends at Lz0 ($ez)"
# simple shear (--protocol shear): gamma_xy = xy/L_y along the closed form
# of a linear leg, gamma = rate (t - t0) up to the amplitude (t0 the end of
# the relaxation), the lengths and the volume kept; the tilted dump read
# back by granum state gives the log's stress
run "$G" dem $small --nu 0.68 --protocol shear --strain 0.1 --rate 1e-2 --wave linear --load-only --every 20 -o "$TMPD/sh.dump"
ok $rc "simple shear, linear loading"
cp "$TMPD/out" "$TMPD/sh.tsv"
awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["stage"] == 2 { t0 = $c["time"]; x0 = $c["Lx"]; y0 = $c["Ly"]; z0 = $c["Lz"]; nu0 = $c["nu"] }
  $c["stage"] == 8 { n++; g = 0.01 * ($c["time"] - t0); if (g > 0.1) g = 0.1
    d = $c["eps"] - g; if (d < 0) d = -d; if (d > m) m = d
    if ($c["Lx"] != x0 || $c["Ly"] != y0 || $c["Lz"] != z0) bad++
    d = $c["nu"] / nu0 - 1; if (d < 0) d = -d; if (d > mv) mv = d
    e = $c["eps"]; s = $c["sxy"]; p = $c["p"]; if (n == 1) s0 = s }
  END { printf "%d %.3g %d %.3g %.17g %.17g %.17g %.17g\n", n, m, bad, mv, e, s0, s, p }' "$TMPD/sh.tsv" >"$TMPD/sh.chk"
read n m bad mv e s0 s p <"$TMPD/sh.chk"
[ "$n" -gt 5 ] && lt "$m" 1e-12 && [ "$bad" = 0 ]; ok $? "shear: gamma_xy = rate (t - t0), lengths fixed ($n rows, $m)"
lt "$mv" 1e-13; ok $? "shear: volume fraction constant ($mv)"
near "$e" 0.1 1e-12; ok $? "shear: ends at gamma_xy = 0.1 ($e)"
lt "$s" "$s0"; ok $? "shear: the shear stress resists (sxy $s0 -> $s, compression positive)"
run "$G" dem $small --nu 0.68 --protocol shear --strain 0.1 --rate 1e-2 --wave linear --load-only --every 100000
tail -1 "$TMPD/out" >"$TMPD/sh.last"; tail -1 "$TMPD/sh.tsv" >"$TMPD/sh.last2"
cmp -s "$TMPD/sh.last" "$TMPD/sh.last2"; ok $? "shear: the same final row whatever --every"
grep -q "^ITEM: TILT xy xz yz" "$TMPD/sh.dump"; ok $? "shear: the dump carries the tilt"
run "$G" state --only p,sxy --no-header "$TMPD/sh.dump"
ok $rc "state reads the sheared dump"
read sp ssxy <<EOF2
$(tail -1 "$TMPD/out")
EOF2
near "$sp" "$p" 1e-12 && near "$ssxy" "$s" 1e-12; ok $? "state on the tilted dump: p $sp, sxy $ssxy as the log's"
# cyclic simple shear, two symmetric cycles of cosine legs: gamma from -A
# to A, back to 0
run "$G" dem $small --nu 0.68 --protocol shear --symmetric --cycles 2 --strain 0.05 --rate 1e-2 --every 10
ok $rc "cyclic simple shear, 2 cycles"
lo=$(column eps "$TMPD/out" | sort -g | head -1); hi=$(column eps "$TMPD/out" | sort -g | tail -1)
near "$hi" 0.05 1e-12 && near "$lo" -0.05 1e-12; ok $? "cyclic shear: gamma from $lo to $hi"
st=$(column stage "$TMPD/out" | tail -1); e=$(column eps "$TMPD/out" | tail -1)
[ "$st" = 8 ] && near_abs "$e" 0 1e-14; ok $? "cyclic shear: stage 8, ends at gamma 0 ($e)"
# the tilt limit xy <= Lx/2 (a cubic box: gamma <= 0.5), before any output
run "$G" dem $small --nu 0.68 --protocol shear --strain 0.6
[ $rc -eq 2 ] && [ ! -s "$TMPD/out" ] && grep -q "tilt limit" "$TMPD/err"; ok $? "shear --strain 0.6: exit 2, nothing written"
run "$G" dem --protocol d2 --symmetric
[ $rc -eq 2 ] && grep -q "symmetric" "$TMPD/err"; ok $? "--symmetric without --protocol shear: exit 2"
# triaxial: z compressed, x and y at the target held by the servo
run "$G" dem $small --nu 0.72 --protocol triaxial --strain 0.03 --rate 1e-2 --load-only --pressure 2000 --every 50
ok $rc "triaxial test"
grep -q "^# triaxial: sigma_xx = sigma_yy = 2000 held" "$TMPD/out"; ok $? "triaxial: the target in the provenance"
lx=$(column Lx "$TMPD/out" | tail -1); lx0=$(column Lx "$TMPD/out" | sed -n 2p)
[ "$lx" != "$lx0" ]; ok $? "triaxial: the servo moves x ($lx0 -> $lx)"
# pressure: the servo takes the packing to --pressure
run "$G" dem $small --nu 0.66 --protocol pressure --pressure 300 --servo-time 1500 --every 20
ok $rc "pressure protocol"
pm=$(awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["stage"] == 7 { p[n++] = $c["p"] } END { for (k = int(n / 2); k < n; k++) { s += p[k]; m++ } printf "%.6g", s / m }' "$TMPD/out")
near "$pm" 300 0.05; ok $? "pressure: mean p of the second half of the servo stage $pm = 300 (5 %)"
run "$G" dem --protocol pressure
[ $rc -eq 2 ] && grep -q "needs --pressure" "$TMPD/err"; ok $? "pressure without --pressure: exit 2"
run "$G" dem --protocol d4
[ $rc -eq 2 ]; ok $? "--protocol d4: exit 2"
run "$G" dem --protocol d2 --load-only --cycles 2
[ $rc -eq 2 ]; ok $? "--load-only with --cycles 2: exit 2"
run "$G" dem --wave square
[ $rc -eq 2 ]; ok $? "--wave square: exit 2"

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
cp "$TMPD/out" "$TMPD/noprog.tsv"
run "$G" dem -n 8 --nu0 0.05 --protocol gas --steps 10 --progress
tr '\r' '\n' < "$TMPD/err" | grep . | tail -1 | grep -q "^granum dem: 1 stages, done, 10 steps *$" \
  && [ "$(grep -v '^# command:' "$TMPD/out")" = "$(grep -v '^# command:' "$TMPD/noprog.tsv")" ]
ok $? "--progress: a progress line on stderr ending with done, stdout unchanged (but the command line)"
# issue 15: the fraction of the simulated time done, the time left at the
# rate so far, the stage and the step; the first report at the first output
# after the start (step 50 of the gas stage's 99.5 dt: 50 %)
run "$G" dem -n 8 --nu0 0.05 --protocol gas --steps 100 --every 50 --progress
tr '\r' '\n' < "$TMPD/err" | grep . > "$TMPD/prog"
head -1 "$TMPD/prog" | grep -q '^granum dem: 50% done, [0-9.]* s left, stage 1/1 gas, step 50, nu ' \
  && [ "$(wc -l < "$TMPD/prog")" -eq 2 ]
ok $? "--progress: 50% done, the time left, stage 1/1 gas, step 50 ($(head -1 "$TMPD/prog"))"
cp "$TMPD/out" "$TMPD/prog.tsv"
run "$G" dem -n 8 --nu0 0.05 --protocol gas --steps 100 --every 50
[ "$(grep -v '^# command:' "$TMPD/out")" = "$(grep -v '^# command:' "$TMPD/prog.tsv")" ] && [ "$(grep -c . "$TMPD/out")" -gt 5 ]
ok $? "--progress leaves the log on stdout unchanged (but the # command: line)"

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
run "$G" dem $small --nu 0.66 --mu 0.5 --every 100000 --checkpoint "$TMPD/none/x.ck" -o "$TMPD/ckd.dump" --log /dev/null
[ $rc -eq 1 ] && oneline "$TMPD/err" "none/x.ck: cannot write: " && [ ! -e "$TMPD/ckd.dump" ]
ok $? "unwritable checkpoint: exit 1, one line naming it, no dump ($(cat "$TMPD/err"))"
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
# ... and the dumps: the restarted run's dump (from its first snapshot, the
# state read back at +150) is the uninterrupted run's from +150, byte for byte
run "$G" dem --restart "$TMPD/prep.ck" --protocol gas --steps 400 --every 50 --log /dev/null -o "$TMPD/A.dump"
run "$G" dem --restart "$TMPD/mid.ck" --protocol gas --steps 250 --every 50 --log /dev/null -o "$TMPD/C.dump"
awk -v s=$((s0 + 150)) '/^ITEM: TIMESTEP/ { getline t; if (t == s) on = 1
       if (on) { print "ITEM: TIMESTEP"; print t }; next } on' "$TMPD/A.dump" >"$TMPD/a.tail"
tail -n +2 "$TMPD/C.dump" >"$TMPD/c.tail"
[ "$(grep -c '^ITEM: TIMESTEP' "$TMPD/c.tail")" -eq 6 ] && [ "$(grep -c '^ITEM: CONTACTS [1-9]' "$TMPD/c.tail")" -eq 6 ] \
  && cmp -s "$TMPD/a.tail" "$TMPD/c.tail"
ok $? "interrupted at +150 and restarted: the dump's 6 snapshots +150..+400 (with contacts) byte for byte the uninterrupted run's"
# the stiffness probe of the relaxed frictional packing: C11 C22 C33 > 0
# with finite errors, C12 between 0 and C11, C44 C55 C66 > 0 (the tangential
# springs and the packing's shear stiffness) below C11; the copies
# leave the run itself alone (log and checkpoint as without --probe)
run "$G" dem --restart "$TMPD/prep.ck" --protocol gas --steps 10 --every 10 \
  --probe "$TMPD/probe.tsv" --probe-relax 300 --checkpoint "$TMPD/p1.ck"
grep -v '^#' "$TMPD/out" >"$TMPD/p1.tsv"
ok $rc "--probe runs"
run "$G" dem --restart "$TMPD/prep.ck" --protocol gas --steps 10 --every 10 --checkpoint "$TMPD/p2.ck"
grep -v '^#' "$TMPD/out" | cmp -s - "$TMPD/p1.tsv" && cmp -s "$TMPD/p1.ck" "$TMPD/p2.ck"
ok $? "--probe: the log and the checkpoint as without it"
C11=$(column C11 "$TMPD/probe.tsv"); C22=$(column C22 "$TMPD/probe.tsv"); C33=$(column C33 "$TMPD/probe.tsv")
C12=$(column C12 "$TMPD/probe.tsv"); e11=$(column err_C11 "$TMPD/probe.tsv"); C44=$(column C44 "$TMPD/probe.tsv")
gt "$C11" 0 && gt "$C22" 0 && gt "$C33" 0 && gt "$C12" 0 && lt "$C12" "$C11" && lt "$e11" "$C11" && gt "$C44" 0 && lt "$C44" "$C11"
ok $? "--probe: C11 $C11, C22 $C22, C33 $C33 > 0, 0 < C12 $C12 < C11, err_C11 $e11 < C11, 0 < C44 $C44 < C11"
[ "$(grep -v '^#' "$TMPD/probe.tsv" | wc -l)" -eq 2 ] && grep -q '^# stiffness probe at step' "$TMPD/probe.tsv"
ok $? "--probe: one row under the names and its comment"
run "$G" dem --protocol gas --steps 1 --probe-strain 0
[ $rc -eq 2 ]; ok $? "--probe-strain 0: usage error"
# -i from a granum dump takes the springs from its tangential forces, no
# warning (the warning without them: dem-input.sh)
run "$G" dem -i "$TMPD/prep.dump" --mu 0.5 --protocol gas --steps 1
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ]
ok $? "-i with --mu 0.5 from a granum dump: springs from its forces, no warning"
run "$G" dem -i "$TMPD/prep.dump" --protocol gas --steps 1
[ $rc -eq 0 ] && [ ! -s "$TMPD/err" ]; ok $? "-i without friction: no warning"
printf 'granum dem checkpoint 1\nmodel 7\n' >"$TMPD/bad.ck"
run "$G" dem --restart "$TMPD/bad.ck"
[ $rc -eq 1 ] && grep -q "bad.ck:2:" "$TMPD/err"; ok $? "a bad checkpoint: exit 1 with FILE:LINE"
head -c 3000 "$TMPD/mid.ck" >"$TMPD/cut.ck"
run "$G" dem --restart "$TMPD/cut.ck"
[ $rc -eq 1 ] && grep -q "cut.ck:" "$TMPD/err"; ok $? "a truncated checkpoint: exit 1 with FILE:LINE"
# a field name, the particles' heading and the end line each misspelt (the
# reader's one name check, ck_expect): exit 1, FILE:LINE naming the word
for w in skin ncontact particles end; do
  awk -v w="$w" '$1 == w && !done { sub(w, w "x"); done = 1 } { print }' "$TMPD/prep.ck" >"$TMPD/w.ck"
  ln=$(grep -n "^${w}x" "$TMPD/w.ck" | cut -d: -f1)
  run "$G" dem --restart "$TMPD/w.ck"
  [ $rc -eq 1 ] && oneline "$TMPD/err" "w.ck:$ln: checkpoint: '$w' expected (at '${w}x')"
  ok $? "checkpoint with ${w}x: exit 1 naming line $ln and '$w' ($(cat "$TMPD/err"))"
done

# threads: --threads 1 is the default run itself; with OpenMP, 2 threads
# twice give the same dump and log rows byte for byte (a frictional packing
# compressed and relaxed: contacts, list builds, sliding); its pressure
# equals the serial run's to round-off amplified by the packing's chaos
# (the force sums' order differs: measured 1.3e-12 relative at the end of
# the compression, 3.5e-12 after the 1000 steps of relaxation, 1.5e-9
# after 5000; 1e-8), while a real difference between the two is of order
# 1; bounds refused.  The relaxation is 20 time units and a snapshot is
# dumped every 1000 steps (15 snapshots; 1329 contacts at the end, up to
# 190 sliding): the four runs took 4.1 s of CPU with 100 and every 400
thr="-n 400 --nu0 0.2 --rate 5e-3 --relax-time 20 --gas-time 20 --nu 0.66 --mu 0.5 --every 1000"
run "$G" dem $thr -o "$TMPD/t0.dump" --log "$TMPD/t0.tsv"
ok $rc "frictional run, 1 thread (exit $rc)"
run "$G" dem $thr --threads 1 -o "$TMPD/t1.dump" --log "$TMPD/t1.tsv"
grep -v '^#' "$TMPD/t0.tsv" >"$TMPD/t0.rows"; grep -v '^#' "$TMPD/t1.tsv" >"$TMPD/t1.rows"
cmp -s "$TMPD/t0.dump" "$TMPD/t1.dump" && cmp -s "$TMPD/t0.rows" "$TMPD/t1.rows"; ok $? "--threads 1 = the default run, byte for byte (dump, log rows)"
run "$G" dem $thr --threads 0
[ $rc -eq 2 ] && grep -q -- "--threads" "$TMPD/err"; ok $? "--threads 0: exit 2"
run "$G" dem $thr --threads 257
[ $rc -eq 2 ]; ok $? "--threads 257: exit 2"
run "$G" dem $thr --threads 2 -o "$TMPD/t2.dump" --log "$TMPD/t2.tsv"
if grep -q "without OpenMP" "$TMPD/err"; then
  [ $rc -eq 2 ]; ok $? "built without OpenMP: --threads 2 is exit 2"
  skip "built without OpenMP: no threaded runs"
  skip "built without OpenMP: no threaded runs"
else
  ok $rc "2 threads (exit $rc)"
  run "$G" dem $thr --threads 2 -o "$TMPD/t2b.dump" --log "$TMPD/t2b.tsv"
  grep -v '^#' "$TMPD/t2.tsv" >"$TMPD/t2.rows"; grep -v '^#' "$TMPD/t2b.tsv" >"$TMPD/t2b.rows"
  cmp -s "$TMPD/t2.dump" "$TMPD/t2b.dump" && cmp -s "$TMPD/t2.rows" "$TMPD/t2b.rows"; ok $? "2 threads twice: the same dump and log rows, byte for byte"
  p1=$(column p "$TMPD/t0.tsv" | tail -1); p2=$(column p "$TMPD/t2.tsv" | tail -1)
  near "$p2" "$p1" 1e-8; ok $? "2 threads: p $p2 = 1 thread's $p1 (1e-8)"
fi

# stability (issue 9): --dt beyond t_c/2 is a usage error; an unstable run
# stops with exit 3 naming the step, the dump and log so far kept
run "$G" dem -n 60 --dt 1e6
[ $rc -eq 2 ] && grep -q "exceeds t_c/2" "$TMPD/err"; ok $? "--dt 1e6: exit 2"
run "$G" dem -n 60 --dt 1
[ $rc -eq 2 ]; ok $? "--dt 1 (2 t_c): exit 2"
run "$G" dem -i "$TMPD/d.dump" --protocol gas --steps 3000 --dt-factor 0.5 --gn 0 --gb 0 --every 5 -o "$TMPD/f.dump" --log "$TMPD/f.tsv"
cp "$TMPD/err" "$TMPD/f.err"
[ $rc -eq 3 ] && grep -q "step [0-9]*:" "$TMPD/err"; ok $? "unstable run (dt = t_c/2, undamped packing): exit 3, step named"
run "$G" state --only step "$TMPD/f.dump"
nd=$(column step "$TMPD/out" | wc -l); nl=$(column step "$TMPD/f.tsv" | wc -l)
[ $rc -eq 0 ] && [ "$nd" -ge 1 ] && [ "$nd" = "$nl" ]; ok $? "the dump so far is valid ($nd snapshots, $nl log rows)"
# ... and consistent: its last snapshot is the last row's step, before the
# failed one (nothing of the failed step leaks), and the pressure granum
# state recomputes from that snapshot's contact forces and branch vectors
# (an independent sum over the dumped contacts) is the log's
sfail=$(sed -n 's/.*step \([0-9]*\): .*/\1/p' "$TMPD/f.err" | head -1)
run "$G" state --only step,p --no-header "$TMPD/f.dump"
ld=$(tail -1 "$TMPD/out"); ll=$(grep -v '^#' "$TMPD/f.tsv" | grep -v '^step' | tail -1 | cut -f1,12)
pd=$(printf '%s' "$ld" | cut -f2); pl=$(printf '%s' "$ll" | cut -f2)
[ "$(printf '%s' "$ld" | cut -f1)" = "$(printf '%s' "$ll" | cut -f1)" ] \
  && [ "$(printf '%s' "$ld" | cut -f1)" -lt "$sfail" ] && near "$pd" "$pl" 1e-12
ok $? "the last snapshot (step $(printf '%s' "$ld" | cut -f1), failed at $sfail) is whole: p from its contacts $pd = the log's $pl"
# a non-finite log value (issue 9): two spheres at +-1e160 (finite input,
# moving 1e-15 a step at --dt 1e-175) give Ekin = m v^2 and p = inf: the
# row goes through the overflow helper as every table's (no row, exit 3
# naming the step and the column), never an inf row with exit 0
printf 'ITEM: TIMESTEP\n0\nITEM: BOX pp pp pp\n0 20\n0 20\n0 20\nITEM: PARTICLES 2 id x y z radius vx vy vz\n1 5 10 10 1 %s 0 0\n2 15 10 10 1 -%s 0 0\nITEM: CONTACTS 0 id1 id2 fx fy fz\n' 1e160 1e160 >"$TMPD/fast.dump"
run "$G" dem -i "$TMPD/fast.dump" --protocol gas --steps 2 --every 1 --dt 1e-175 --no-header
[ $rc -eq 3 ] && grep -q "step 0: p overflows the range of a double (inf); no row written" "$TMPD/err" \
  && [ ! -s "$TMPD/out" ]; ok $? "log value inf (p at v = 1e160): exit 3 naming step 0 and p, no row (exit $rc)"
# ... while the documented nan (ratio without contacts) stays a row
printf 'ITEM: TIMESTEP\n0\nITEM: BOX pp pp pp\n0 20\n0 20\n0 20\nITEM: PARTICLES 2 id x y z radius vx vy vz\n1 5 10 10 1 %s 0 0\n2 15 10 10 1 -%s 0 0\nITEM: CONTACTS 0 id1 id2 fx fy fz\n' 0.05 0.05 >"$TMPD/slow.dump"
run "$G" dem -i "$TMPD/slow.dump" --protocol gas --steps 2 --every 1
[ $rc -eq 0 ] && [ "$(column ratio "$TMPD/out" | sort -u)" = nan ] \
  && [ "$(column step "$TMPD/out" | wc -l)" -eq 3 ]; ok $? "no contacts: ratio nan in every row, exit 0 (exit $rc)"
done_testing
