#!/usr/bin/python3
"""bench-throughput.py -- the numpy peer of `granum state` in
bench-throughput.c: read a LAMMPS atom dump (`dump custom`) and a contact
dump (`dump local`) snapshot by snapshot with numpy.loadtxt, find the atoms
of every contact by id, take the branch vector x1 - x2 by minimum image in
the periodic box, and print the contact stress of every snapshot,
sigma = (1/V) sum f (x) l, one row per snapshot (step and the nine
components), as granum state's sxx ... columns do.

Given its best plain route (bench/lammpsdump.py): loadtxt reads the rows
straight from the open file, only the columns it needs (found by name in
the ITEM: line as granum finds them).
Usage: bench-throughput.py ATOMS PAIRS [ID1 ID2 FX FY FZ]
"""
import sys

import numpy as np

from lammpsdump import branches, snapshots


def main():
    keys = sys.argv[3:8] if len(sys.argv) >= 8 else ["id1", "id2", "fx", "fy", "fz"]
    out = sys.stdout
    out.write("step\tsxx\tsxy\tsxz\tsyx\tsyy\tsyz\tszx\tszy\tszz\n")
    with open(sys.argv[1]) as fa, open(sys.argv[2]) as fp:
        for (sa, lo, hi, atoms), (sp, _, _, pairs) in zip(
            snapshots(fa, ["id", "x", "y", "z"]), snapshots(fp, keys)
        ):
            if sa != sp:
                raise SystemExit("timestep mismatch")
            l, L = branches(atoms, pairs[:, 0], pairs[:, 1], lo, hi)
            S = pairs[:, 2:5].T @ l / np.prod(L)
            out.write("%d\t%s\n" % (sa, "\t".join(repr(v) for v in S.ravel())))


main()
