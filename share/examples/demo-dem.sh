#!/bin/sh
# demo-dem.sh -- demo step: prepare 300 frictionless polydisperse spheres
# (w = 1.5) with granum's reference DEM kernel -- random gas, isotropic
# compression along imole-2014 Eq. 1 to nu = 0.70, relaxation -- then a
# uniaxial loading/unloading cycle (strain 0.03), and analyse the dump with
# granum state.  Run by `make demo` as: sh demo-dem.sh OUTDIR (GRANUM set).
# Writes OUTDIR/dem.dump (native), OUTDIR/dem-log.tsv and, when granum has
# `state`, OUTDIR/dem-state.tsv.
set -e
out=${1:?usage: demo-dem.sh OUTDIR}
: "${GRANUM:=granum}"
mkdir -p "$out"
"$GRANUM" dem -n 300 -w 1.5 --nu 0.70 --rate 5e-3 --relax-time 200 \
  --protocol uniaxial --strain 0.03 --every 250 \
  -o "$out/dem.dump" --log "$out/dem-log.tsv"
awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
  $c["stage"] == 2 { relax = $0 } $c["ezz"] > emax { emax = $c["ezz"]; peak = $0 } { n++ }
  END { split(relax, r, "\t"); split(peak, q, "\t")
        printf "demo-dem: %d snapshots; relaxed at nu = %.4f: C = %.3f, p = %.5g, Ekin/Epot = %.2g\n",
               n, r[c["nu"]], r[c["C"]], r[c["p"]], r[c["ratio"]]
        printf "demo-dem: uniaxial peak ezz = %.4f: nu = %.4f, p = %.5g, szz/sxx = %.4f\n",
               q[c["ezz"]], q[c["nu"]], q[c["p"]], q[c["szz"]] / q[c["sxx"]] }' "$out/dem-log.tsv"
if "$GRANUM" --help 2>&1 | grep -q '^ *state'; then
  "$GRANUM" state "$out/dem.dump" -o "$out/dem-state.tsv"
  awk -F'\t' '/^#/ { next } !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next } { last = $0 }
    END { split(last, f, "\t"); printf "demo-dem: granum state, last snapshot: C* = %.3f, phi_r = %.3f, sdev = %.4f, Fdev = %.4f\n",
          f[c["Cstar"]], f[c["phi_r"]], f[c["sdev"]], f[c["Fdev"]] }' "$out/dem-state.tsv"
else
  echo "demo-dem: granum state not available, dem-state.tsv skipped"
fi
