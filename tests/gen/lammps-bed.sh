#!/bin/sh
# lammps-bed.sh -- regenerate tests/data/lammps/bed-atoms.dump.gz and
# bed-pairs.dump.gz (tests/tools/lammps-bed.sh) with LAMMPS 29Sep2021
# (Debian's lmp; about a minute on one core):
#   tests/gen/lammps-bed.sh [LMP]      (from the source tree)
set -e
lmp=${1:-lmp}
d=$(cd "$(dirname "$0")/../data/lammps" && pwd)
t=$(mktemp -d)
trap 'rm -rf "$t"' EXIT
cd "$t"
"$lmp" -in "$d/in.bed" -log none -screen none
gzip -n -9 -c bed-atoms.dump > "$d/bed-atoms.dump.gz"
gzip -n -9 -c bed-pairs.dump > "$d/bed-pairs.dump.gz"
