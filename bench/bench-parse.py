#!/usr/bin/python3
"""bench-parse.py -- the numpy peer of granum's dump reader (bench-parse.c).

Reads the same LAMMPS atom dump + dump local, snapshot by snapshot, with
numpy.loadtxt on the rows of each snapshot, finds the atoms of every
contact by id, takes the branch vector x1 - x2 by minimum image in the
periodic box, and sums S = sum f (x) l over every contact -- what
bench-parse.c does with granum's reader.  Prints: contacts S_xx S_yy S_zz.
Usage: bench-parse.py ATOMS PAIRS
"""
import itertools
import sys

import numpy as np


def snapshots(f):
    """Yield (step, box lo, box hi, rows as a 2-D array) per snapshot."""
    while True:
        line = f.readline()
        if not line:
            return
        if not line.startswith("ITEM: TIMESTEP"):
            raise SystemExit("unexpected line: " + line)
        step = int(f.readline())
        f.readline()  # ITEM: NUMBER OF ...
        n = int(f.readline())
        f.readline()  # ITEM: BOX BOUNDS
        lo, hi = np.empty(3), np.empty(3)
        for k in range(3):
            a, b = f.readline().split()[:2]
            lo[k], hi[k] = float(a), float(b)
        f.readline()  # ITEM: ATOMS / ENTRIES ...
        rows = np.loadtxt(itertools.islice(f, n), ndmin=2)
        yield step, lo, hi, rows


def main():
    S = np.zeros((3, 3))
    m = 0
    with open(sys.argv[1]) as fa, open(sys.argv[2]) as fp:
        for (sa, lo, hi, atoms), (sp, _, _, pairs) in zip(snapshots(fa), snapshots(fp)):
            if sa != sp:
                raise SystemExit("timestep mismatch")
            ids = atoms[:, 0].astype(np.int64)
            index = np.full(ids.max() + 1, -1, dtype=np.int64)
            index[ids] = np.arange(len(ids))
            x = atoms[:, 1:4]
            i = index[pairs[:, 1].astype(np.int64)]
            j = index[pairs[:, 2].astype(np.int64)]
            L = hi - lo
            l = x[i] - x[j]
            l -= L * np.rint(l / L)
            f = pairs[:, 4:7]
            S += f.T @ l
            m += len(pairs)
    print(m, repr(S[0, 0]), repr(S[1, 1]), repr(S[2, 2]))


main()
