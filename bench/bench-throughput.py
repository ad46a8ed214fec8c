#!/usr/bin/python3
"""bench-throughput.py -- the numpy peer of `granum state` in
bench-throughput.c: read a LAMMPS atom dump (`dump custom`) and a contact
dump (`dump local`) snapshot by snapshot with numpy.loadtxt, find the atoms
of every contact by id, take the branch vector x1 - x2 by minimum image in
the periodic box, and print the contact stress of every snapshot,
sigma = (1/V) sum f (x) l, one row per snapshot (step and the nine
components), as granum state's sxx ... columns do.

Given its best plain route: loadtxt reads the rows straight from the open
file (max_rows, no Python loop over lines), only the columns it needs
(usecols, found by name in the ITEM: line as granum finds them).
Usage: bench-throughput.py ATOMS PAIRS [ID1 ID2 FX FY FZ]
"""
import sys

import numpy as np


def snapshots(f, want):
    """Yield (step, lo, hi, columns) per snapshot: the columns `want`
    (names of the ITEM: line) as a 2-D array, in that order."""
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
        names = f.readline().split()[2:]  # ITEM: ATOMS / ENTRIES ...
        cols = [names.index(w) for w in want]
        rows = np.loadtxt(f, max_rows=n, usecols=cols, ndmin=2)
        yield step, lo, hi, rows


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
            ids = atoms[:, 0].astype(np.int64)
            index = np.full(ids.max() + 1, -1, dtype=np.int64)
            index[ids] = np.arange(len(ids))
            x = atoms[:, 1:4]
            i = index[pairs[:, 0].astype(np.int64)]
            j = index[pairs[:, 1].astype(np.int64)]
            L = hi - lo
            l = x[i] - x[j]
            l -= L * np.rint(l / L)
            S = pairs[:, 2:5].T @ l / np.prod(L)
            out.write("%d\t%s\n" % (sa, "\t".join(repr(v) for v in S.ravel())))


main()
