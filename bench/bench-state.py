#!/usr/bin/python3
"""bench-state.py -- the numpy peer of bench-state.c: read a granum native
dump (the layout bench-state.c writes: BOX pp pp pp, PARTICLES n id x y z
radius, CONTACTS m id1 id2 fx fy fz, dense ids 1..n) with numpy.loadtxt per
section and compute the same sum over snapshots of tr(sigma),
sigma = (1/V) sum f (x) l with l = x_i - x_j by minimum image.
Prints "seconds trace"."""
import itertools
import sys
import time

import numpy as np


def main(path):
    t0 = time.monotonic()
    trace = 0.0
    with open(path) as f:
        lo = hi = None
        for line in f:
            if line.startswith("ITEM: BOX"):
                b = np.loadtxt(itertools.islice(f, 3))
                lo, hi = b[:, 0], b[:, 1]
            elif line.startswith("ITEM: PARTICLES"):
                n = int(line.split()[2])
                p = np.loadtxt(itertools.islice(f, n), ndmin=2)
                x = p[:, 1:4]
            elif line.startswith("ITEM: CONTACTS"):
                m = int(line.split()[2])
                c = np.loadtxt(itertools.islice(f, m), ndmin=2)
                i = c[:, 0].astype(np.int64) - 1
                j = c[:, 1].astype(np.int64) - 1
                L = hi - lo
                d = x[i] - x[j]
                d -= L * np.rint(d / L)
                trace += np.sum(c[:, 2:5] * d) / np.prod(L)
    print("%.6f %.17g" % (time.monotonic() - t0, trace))


if __name__ == "__main__":
    main(sys.argv[1])
