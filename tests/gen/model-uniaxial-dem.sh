#!/bin/sh
# model-uniaxial-dem.sh -- regenerate tests/data/model/uniaxial-state.tsv:
# the granum state table of a real DEM uniaxial cycle, the input of
# `granum model --compare` in tests/tools/model.sh and of the model section
# of granum report.
#
# The run: 1000 frictionless linear spheres, w = 1.5, k = 1e5 (granum dem's
# defaults: kumar-2014 Table 1, the material its laws are calibrated on),
# prepared by isotropic compression (imole-2014 Eq. 1) to nu = 0.72 and
# relaxed (checkpointed), then, restarted from the checkpoint so that the
# dump holds the uniaxial stage alone, one co-sinusoidal uniaxial cycle
# along z (imole-2014 Eq. 1) to the engineering strain 0.1 (nu 0.72 ->
# 0.80; kumar-2014 Sec. 5.3 goes on to 0.82, where single overlaps here
# pass granum dem's 0.5 r_min stop) and back; a snapshot
# every 1000 steps.  granum state then writes the columns the model needs
# (strains against the first snapshot, nu, pnd with --k 1e5, sqdev, p,
# Fqdev) and a few to look at.  Deterministic (fixed seed): the same
# binary gives the same table.  About 30 s of CPU.
#
# Usage (from the build tree): sh ../tests/gen/model-uniaxial-dem.sh
#   [GRANUM] [OUT]   (defaults tools/granum and
#   ../tests/data/model/uniaxial-state.tsv)
set -e
G=${1:-tools/granum}
case $G in /*) ;; */*) G=$(pwd)/$G ;; esac
out=${2:-$(dirname "$0")/../data/model/uniaxial-state.tsv}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/granum-gen.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prep="dem -n 1000 -w 1.5 --nu 0.72 --rate 2e-3 --relax-time 500 --protocol iso --seed 1"
cycle="dem --restart iso.ckpt --protocol uniaxial --steps 0 --relax-time 0 --nu 0.72 --strain 0.1 --rate 1e-3 --every 1000"
cols=step,time,N,nu,C,Cstar,Lx,Ly,Lz,exx,eyy,ezz,eps_v,eps_dev,p,pnd,sxx,syy,szz,sdev,sqdev,Fdev,Fqdev
# shellcheck disable=SC2086
"$G" $prep --every 1000000 --checkpoint "$tmp/iso.ckpt" --log "$tmp/iso-log.tsv"
# shellcheck disable=SC2086
(cd "$tmp" && "$G" $cycle -o uni.dump --log uni-log.tsv)
"$G" state --k 1e5 --precision 10 --only "$cols" "$tmp/uni.dump" -o "$tmp/state.tsv"
{
  echo "# A real DEM uniaxial cycle for granum model --compare, made by"
  echo "# tests/gen/model-uniaxial-dem.sh (read it for the whole recipe):"
  echo "#   granum $prep --checkpoint iso.ckpt"
  echo "#   granum $cycle -o uni.dump"
  echo "#   granum state --k 1e5 --precision 10 --only $cols uni.dump"
  echo "# granum dem's log of the cycle: $(grep -c '^[0-9]' "$tmp/uni-log.tsv") rows, stage 3 = uniaxial."
  cat "$tmp/state.tsv"
} > "$out.tmp"
mv "$out.tmp" "$out"
echo "model-uniaxial-dem: wrote $out ($(grep -c '^[0-9]' "$out") rows)"
