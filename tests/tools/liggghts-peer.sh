#!/bin/sh
# liggghts-peer.sh -- granum state against a real peer, LIGGGHTS.
#
# tests/data/liggghts/ holds a scene (in.jam + snapshot.in: 343 polydisperse
# spheres, periodic box, pair gran model hertz tangential history, friction
# 0.5, compressed by fix deform to nu = 0.706 and relaxed; three snapshots)
# and what Debian's LIGGGHTS 3.8.0 wrote when it ran it (README): the atoms
# (dump custom, %.17g, with velocities, masses, image flags), the contacts
# (compute pair/gran/local with every keyword, dump local of its columns
# 13-18 = id1 id2 periodic-flag fx fy fz; for the last snapshot also the
# normal/tangential split 19-24, delta 32 and the contact point 33-35), and
# LIGGGHTS's own references on the thermo line of log.liggghts (%.17g):
# compute contact/atom summed (cs), compute pressure with the virial only
# (pr) and with the kinetic part (pt), compute stress/atom summed (ss), the
# sum of r^3 (vs) and the volume.  Required:
#   - N, 2 x contacts = sum of contact/atom (exactly), C = cs/N, nu =
#     (4 pi/3) vs / V (1e-12);
#   - the stress of the atom dump without velocities against pr, with them
#     against pt and against -ss/V: diagonal components to 1e-12 relative,
#     off-diagonal ones (LIGGGHTS's pxy = (1/V) sum l_x f_y = granum's
#     sigma_yx = sxy - axy, see granum-state(1)) to 1e-12 relative to p;
#   - for the last snapshot, the same through the liggghts:KEYWORD,...
#     preset of the compute, and through an explicit --map of the normal
#     and tangential parts (f = fn + ft) with the branch vector from the
#     contact point;
#   - the liggghts:... preset with delta and contactPoint: LIGGGHTS 3.8.0
#     writes delta (column 32) BEFORE contactPoint (33-35) (granum had them
#     the other way round until c91fec5).
# When a liggghts binary is present ($LIGGGHTS, else `liggghts` on PATH) the
# scene is re-run live (about 2 s) and the same comparisons are made on its
# output; and, with MPIRUN=mpirun (Open MPI), once more on 2 ranks with
# per-processor dump files (snapshot-mpi.in; dump local with `index`, which
# places the rows of the pieces: LIGGGHTS writes the dump local header in
# piece 0 only); otherwise those parts are TAP SKIPs.
. "$top_srcdir/tests/tools/lib.sh"
data="$top_srcdir/tests/data/liggghts"
tol=1e-12

# refs LOG: the thermo rows of the snapshots (header line with "cs") as
# "step name value" lines
refs() {
  awk '/^ *Step / { hdr = 0; for (i = 1; i <= NF; i++) if ($i == "cs") hdr = 1;
         if (hdr) { n = NF; for (i = 1; i <= NF; i++) h[i] = $i; getline;
           for (i = 2; i <= n; i++) print $1 "\t" h[i] "\t" $i } }' "$1"
}

# noveloc: an atom dump without the velocity and mass columns
noveloc() {
  gzip -dcf "$1" | awk '/^ITEM: ATOMS/ { print "ITEM: ATOMS id x y z radius ix iy iz";
      a = 1; next } /^ITEM:/ { a = 0 } a { print $1, $2, $3, $4, $5, $10, $11, $12;
      next } { print }'
}

# laststep: the last snapshot of an atom dump
laststep() {
  gzip -dcf "$1" | awk -v n="$(gzip -dcf "$1" | grep -c '^ITEM: TIMESTEP')" '
      /^ITEM: TIMESTEP/ { k++ } k == n'
}

cols=step,N,contacts,C,nu,V,p,sxx,syy,szz,sxy,sxz,syz,axy,axz,ayz

# compare LABEL TABLE REF KIND: granum's table against the references,
# KIND pr / pt (compute pressure) or ss (-stress/atom / V); prints
# "status message" lines and the largest relative deviation reached
compare() {
  awk -F'\t' -v kind="$4" -v tol="$tol" -v label="$1" '
    function abs(x) { return x < 0 ? -x : x }
    FNR == NR { r[$1, $2] = $3; steps[$1] = 1; next }
    /^#/ { next }
    !hdr { for (i = 1; i <= NF; i++) c[$i] = i; hdr = 1; next }
    {
      s = $c["step"]; nrow++
      if (!(s in steps)) { print 1, label ": step " s " has no LIGGGHTS row"; next }
      V = r[s, "Volume"]
      split("sxx syy szz", dn, " "); split("sxy sxz syz", on, " ")
      split("axy axz ayz", an, " ")
      for (k = 1; k <= 6; k++) {
        ref = kind == "ss" ? -r[s, "ss[" k "]"] / V : r[s, kind "[" k "]"]
        rname = kind == "ss" ? "-ss[" k "]/V" : kind "[" k "]"
        if (k <= 3) { got = $c[dn[k]]; scale = abs(ref); what = dn[k] }
        else { got = $c[on[k-3]] - $c[an[k-3]]; scale = abs($c["p"]);
               what = on[k-3] "-" an[k-3] }
        d = abs(got - ref) / scale; if (d > worst) worst = d
        printf "%d %s: step %s %s = %.17g vs LIGGGHTS %s %.17g (rel %.2g)\n",
          !(d <= tol), label, s, what, got, rname, ref, d
      }
    }
    END { printf "# %s: largest relative deviation %.3g over %d snapshots\n",
            label, worst, nrow }' "$3" "$2"
}

# counts LABEL TABLE REF: N, contacts, C, nu against LIGGGHTS
counts() {
  awk -F'\t' -v tol="$tol" -v label="$1" '
    function abs(x) { return x < 0 ? -x : x }
    FNR == NR { r[$1, $2] = $3; next }
    /^#/ { next }
    !hdr { for (i = 1; i <= NF; i++) c[$i] = i; hdr = 1; next }
    {
      s = $c["step"]; n = r[s, "Atoms"]; cs = r[s, "cs"]
      print !($c["N"] == n), label ": step " s " N = " $c["N"] " (LIGGGHTS " n ")"
      print !(2 * $c["contacts"] == cs), label ": step " s " 2 x contacts = " \
        2 * $c["contacts"] " = sum of compute contact/atom " cs
      d = abs($c["C"] - cs / n) / (cs / n)
      print !(d <= tol), label ": step " s " C = " $c["C"] " = cs/N (rel " d ")"
      nu = 4 * atan2(0, -1) / 3 * r[s, "vs"] / r[s, "Volume"]
      d = abs($c["nu"] - nu) / nu
      printf "%d %s: step %s nu = %.17g vs (4 pi/3) vs/V = %.17g (rel %.2g)\n",
        !(d <= tol), label, s, $c["nu"], nu, d
      d = abs($c["V"] - r[s, "Volume"]) / r[s, "Volume"]
      print !(d <= tol), label ": step " s " V = " $c["V"] " (LIGGGHTS " r[s, "Volume"] ")"
    }' "$3" "$2"
}

# report CMD...: runs CMD and feeds its "status message" lines to ok, its
# "# ..." lines to the TAP stream (no pipe: ok must count in this shell)
report() {
  "$@" > "$TMPD/report"
  while IFS= read -r line; do
    case $line in
    '#'*) echo "$line" ;;
    *) ok "${line%% *}" "${line#* }" ;;
    esac
  done < "$TMPD/report"
}

nocp=liggghts:pos,vel,id,force,force_normal,force_tangential,torque,history=3,contactArea,delta
full=$nocp,contactPoint
splitmap='id1=c_pgl[13],id2=c_pgl[14],fnx=c_pgl[19],fny=c_pgl[20],fnz=c_pgl[21],ftx=c_pgl[22],fty=c_pgl[23],ftz=c_pgl[24],delta=c_pgl[32],cx=c_pgl[33],cy=c_pgl[34],cz=c_pgl[35]'

# check WHAT OUTDIR ATOMS PAIRS SPLIT LOG: every comparison on one set of
# files (OUTDIR: scratch)
check() {
  w=$1 dir=$2 atoms=$3 pairs=$4 split=$5
  refs "$6" > "$dir/ref"
  nref=$(awk '{ print $1 }' "$dir/ref" | sort -u | wc -l)
  [ "$nref" -eq 3 ]; ok $? "$w: LIGGGHTS reference rows for 3 snapshots ($nref)"
  noveloc "$atoms" > "$dir/atoms-nov.dump"

  # the virial alone, default preset (columns 13, 14, 16..18)
  run "$GRANUM" state -F liggghts --preset liggghts --contacts "$pairs" \
    --only "$cols" "$dir/atoms-nov.dump"
  ok $rc "$w: granum state reads the dumps without velocities (--preset liggghts)"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  cp "$TMPD/out" "$dir/virial.tsv"
  n=$(grep -vc '^#' "$dir/virial.tsv")
  [ "$n" -eq 4 ]; ok $? "$w: one row per snapshot ($((n - 1)))"
  report counts "$w" "$dir/virial.tsv" "$dir/ref"
  report compare "$w virial" "$dir/virial.tsv" "$dir/ref" pr

  # with velocities and masses: the kinetic part, against compute pressure
  # (virial + compute temp's tensor) and against compute stress/atom
  run "$GRANUM" state -F liggghts --preset liggghts --contacts "$pairs" \
    --only "$cols" "$atoms"
  ok $rc "$w: granum state reads the dumps with velocities and masses"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  cp "$TMPD/out" "$dir/kin.tsv"
  report compare "$w virial+kinetic" "$dir/kin.tsv" "$dir/ref" pt
  report compare "$w stress/atom" "$dir/kin.tsv" "$dir/ref" ss

  # a control: the same contacts with id1 and id2 swapped (the force taken
  # to act on id2, the branch vector reversed) must disagree -- the force
  # of pair/gran/local acts on its first id
  run "$GRANUM" state -F liggghts --contacts "$pairs" --only "$cols" \
    --map 'id1=c_pgl[14],id2=c_pgl[13],fx=c_pgl[16],fy=c_pgl[17],fz=c_pgl[18]' \
    "$dir/atoms-nov.dump"
  [ $rc -eq 0 ] && compare "$w" "$TMPD/out" "$dir/ref" pr | grep -v '^#' |
    awk '$1 == 0 { agree = 1 } END { exit agree }'
  ok $? "$w: with id1, id2 swapped no component agrees (force on the first id)"

  # last snapshot, the dump with the split, the overlap and the contact
  # point: through the preset of the compute's keywords (without
  # contactPoint: f = columns 16-18, fn 19-21, ft 22-24, delta 32) ...
  laststep "$atoms" > "$dir/atoms-last.dump"
  run "$GRANUM" state -F liggghts --preset "$nocp" --contacts "$split" \
    --only "$cols" "$dir/atoms-last.dump"
  ok $rc "$w: granum state with --preset liggghts:pos,...,contactArea,delta"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  report compare "$w last, keyword preset" "$TMPD/out" "$dir/ref" pt
  # ... and through a --map of fn and ft only (f = fn + ft) with the branch
  # vector from the contact point (pt: this atom dump has velocities)
  run "$GRANUM" state -F liggghts --map "$splitmap" --contacts "$split" \
    --only "$cols" "$dir/atoms-last.dump"
  ok $rc "$w: granum state with --map of fn, ft, delta, contact point"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  report compare "$w last, fn+ft, contact point" "$TMPD/out" "$dir/ref" pt

  # ... and through the preset naming delta and contactPoint too (the
  # branch vector from the contact point, columns 33-35)
  run "$GRANUM" state -F liggghts --preset "$full" --contacts "$split" \
    --only "$cols" "$dir/atoms-last.dump"
  ok $rc "$w: granum state with --preset liggghts:...,delta,contactPoint"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  report compare "$w last, preset with contactPoint" "$TMPD/out" "$dir/ref" pt
}

# check_mpi WHAT DIR: the live 2-rank run in DIR (per-processor pieces
# atoms%.dump, pairs%.dump with the index column; pairs-split.dump gathered)
check_mpi() {
  w=$1 dir=$2
  refs "$dir/log.liggghts" > "$dir/ref"
  run "$GRANUM" state -F liggghts --preset liggghts --contacts "$dir/pairs%.dump" \
    --only "$cols" "$dir/atoms%.dump"
  ok $rc "$w: granum state reads the per-processor pieces"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  cp "$TMPD/out" "$dir/kin.tsv"
  report counts "$w" "$dir/kin.tsv" "$dir/ref"
  report compare "$w virial+kinetic" "$dir/kin.tsv" "$dir/ref" pt
  report compare "$w stress/atom" "$dir/kin.tsv" "$dir/ref" ss
  for k in 0 1; do laststep "$dir/atoms$k.dump" > "$dir/last$k.dump"; done
  run "$GRANUM" state -F liggghts --preset "$nocp" --contacts "$dir/pairs-split.dump" \
    --only "$cols" "$dir/last%.dump"
  ok $rc "$w: granum state on the gathered split dump"
  [ $rc -eq 0 ] || diag "$TMPD/err"
  report compare "$w last, keyword preset" "$TMPD/out" "$dir/ref" pt
}

# the committed run
mkdir -p "$TMPD/committed"
check committed "$TMPD/committed" "$data/atoms.dump.gz" "$data/pairs.dump.gz" \
  "$data/pairs-split.dump.gz" "$data/log.liggghts"

# the live run
lig=${LIGGGHTS:-$(command -v liggghts 2>/dev/null)}
if [ -z "$lig" ] || [ ! -x "$lig" ]; then
  skip "liggghts not available (set \$LIGGGHTS or put liggghts on PATH)"
  done_testing
  exit $?
fi
live="$TMPD/live"
mkdir -p "$live"
cp "$data/in.jam" "$data/snapshot.in" "$live/"
(cd "$live" && "$lig" -in in.jam -log log.liggghts -screen none) \
  >"$TMPD/lig.out" 2>&1
rc=$?
ok $rc "LIGGGHTS ($lig) runs the scene"
[ $rc -eq 0 ] || diag "$TMPD/lig.out"
check live "$live" "$live/atoms.dump" "$live/pairs.dump" \
  "$live/pairs-split.dump" "$live/log.liggghts"
# the committed dumps are what this LIGGGHTS writes (a diagnostic only: a
# different build may round differently; the checks above are the test)
for f in atoms pairs pairs-split; do
  if gzip -dc "$data/$f.dump.gz" | cmp -s - "$live/$f.dump"; then
    echo "# live $f.dump is identical to the committed one"
  else
    echo "# live $f.dump differs from the committed one (another build?)"
  fi
done

# two MPI ranks, only when asked (MPIRUN=mpirun, Open MPI's: the run takes
# 10-30 s on a busy 2-core machine): per-processor dump files and the
# gathered one.  A different domain decomposition gives another trajectory:
# compared with its own LIGGGHTS references.
mpirun=${MPIRUN:-}
if [ -z "$mpirun" ] || ! "$mpirun" --version 2>/dev/null | grep -q 'Open MPI'; then
  skip "2-rank LIGGGHTS run not asked for (MPIRUN=mpirun, Open MPI)"
  done_testing
  exit $?
fi
mpi="$TMPD/mpi"
mkdir -p "$mpi"
cp "$data/in.jam" "$data/snapshot.in" "$data/snapshot-mpi.in" "$mpi/"
asroot=
[ "$(id -u)" -eq 0 ] && asroot=--allow-run-as-root
(cd "$mpi" && "$mpirun" $asroot --oversubscribe -np 2 "$lig" -in in.jam \
  -var snapshot snapshot-mpi.in -log log.liggghts -screen none) \
  >"$TMPD/mpi.out" 2>&1
rc=$?
ok $rc "LIGGGHTS runs the scene on 2 MPI ranks"
[ $rc -eq 0 ] || diag "$TMPD/mpi.out"
check_mpi "2 ranks" "$mpi"
done_testing
