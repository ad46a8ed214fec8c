#!/bin/sh
# dem-lammps.sh -- granum dem against LAMMPS (placeholder until the scene
# comparison lands).
. "$top_srcdir/tests/tools/lib.sh"
if [ -z "$LMP" ]; then skip "LAMMPS not installed"; done_testing; exit 0; fi
skip "not written yet"
done_testing
