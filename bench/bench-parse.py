#!/usr/bin/python3
"""bench-parse.py -- the numpy peer of granum's dump reader (bench-parse.c).

Reads the same LAMMPS atom dump + dump local, snapshot by snapshot, with
numpy.loadtxt on the rows of each snapshot, finds the atoms of every
contact by id, takes the branch vector x1 - x2 by minimum image in the
periodic box, and sums S = sum f (x) l over every contact -- what
bench-parse.c does with granum's reader.  Prints: contacts S_xx S_yy S_zz.
Usage: bench-parse.py ATOMS PAIRS
"""
import sys

import numpy as np

from lammpsdump import branches, snapshots


def main():
    S = np.zeros((3, 3))
    m = 0
    with open(sys.argv[1]) as fa, open(sys.argv[2]) as fp:
        for (sa, lo, hi, atoms), (sp, _, _, pairs) in zip(snapshots(fa), snapshots(fp)):
            if sa != sp:
                raise SystemExit("timestep mismatch")
            l, _ = branches(atoms, pairs[:, 1], pairs[:, 2], lo, hi)
            f = pairs[:, 4:7]
            S += f.T @ l
            m += len(pairs)
    print(m, repr(S[0, 0]), repr(S[1, 1]), repr(S[2, 2]))


main()
