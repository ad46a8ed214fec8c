#!/usr/bin/python3
"""Independent reference for tests/data/lammps/tri-* (test-io-lammps.c).

Reads the LAMMPS dumps with plain Python (no granum code), keeps the
dump local rows whose dist < r1 + r2 (the contact criterion), takes the
branch vector x1 - x2 as the shortest of the 27 periodic images
(a brute-force minimum image, not LAMMPS's or granum's reduction) and prints,
per snapshot, the step, the number of contacts, the rows and
(1/V) sum f (x) l in LAMMPS's order pxx pyy pzz pxy pxz pyz (pab = sum
l_a f_b / V).  Run from tests/data/lammps:
    /usr/bin/python3 ../../gen/lammps-triclinic.py
The contact counts are pasted into test-io-lammps.c; the virial agrees
with LAMMPS's own (tri.virial) to 1e-15 relative.
"""
import gzip
import itertools

import numpy as np


def lines(path):
    with gzip.open(path, "rt") as f:
        return f.read().split("\n")


def read_atoms(paths):
    snaps = {}
    for p in paths:
        L = lines(p)
        i = 0
        while i < len(L) and L[i].startswith("ITEM: TIMESTEP"):
            step, n = int(L[i + 1]), int(L[i + 3])
            bb = [list(map(float, L[i + 5 + k].split())) for k in range(3)]
            cols = L[i + 8].split()[2:]
            d = snaps.setdefault(step, {"bb": bb, "cols": cols, "rows": []})
            d["rows"] += [L[i + 9 + k].split() for k in range(n)]
            i += 9 + n
    return snaps


def read_pairs(paths):
    """piece 0 has the headers; later pieces hold rows only, continuing the
    `index` numbering of the snapshot they belong to"""
    snaps, order = {}, []
    L = lines(paths[0])
    i = 0
    while i < len(L) and L[i].startswith("ITEM: TIMESTEP"):
        step, n = int(L[i + 1]), int(L[i + 3])
        snaps[step] = [L[i + 9 + k].split() for k in range(n)]
        order.append(step)
        i += 9 + n
    for p in paths[1:]:
        si, expect = 0, len(snaps[order[0]]) + 1
        for r in (l.split() for l in lines(p) if l.strip()):
            while int(r[0]) != expect:
                si += 1
                expect = len(snaps[order[si]]) + 1
            snaps[order[si]].append(r)
            expect += 1
    return snaps


def main():
    A = read_atoms(["tri-atoms.0.dump.gz", "tri-atoms.1.dump.gz"])
    P = read_pairs(["tri-pairs.0.dump.gz", "tri-pairs.1.dump.gz"])
    for step in sorted(A):
        d = A[step]
        bb = d["bb"]
        xy, xz, yz = bb[0][2], bb[1][2], bb[2][2]
        xlo = bb[0][0] - min(0, xy, xz, xy + xz)
        xhi = bb[0][1] - max(0, xy, xz, xy + xz)
        ylo, yhi = bb[1][0] - min(0, yz), bb[1][1] - max(0, yz)
        zlo, zhi = bb[2][0], bb[2][1]
        a = np.array([xhi - xlo, 0, 0])
        b = np.array([xy, yhi - ylo, 0])
        c = np.array([xz, yz, zhi - zlo])
        V = a[0] * b[1] * c[2]
        ci = {n: k for k, n in enumerate(d["cols"])}
        pos, rad = {}, {}
        for r in d["rows"]:
            i = int(r[ci["id"]])
            pos[i] = np.array([float(r[ci[k]]) for k in ("x", "y", "z")])
            rad[i] = float(r[ci["radius"]])
        S = np.zeros((3, 3))
        m = 0
        for r in P[step]:
            i, j, dist = int(float(r[1])), int(float(r[2])), float(r[3])
            if dist >= rad[i] + rad[j]:
                continue
            f = np.array([float(r[5 + k]) + float(r[8 + k]) for k in range(3)])
            d0 = pos[i] - pos[j]
            l = min((d0 + n[0] * a + n[1] * b + n[2] * c
                     for n in itertools.product((-1, 0, 1), repeat=3)),
                    key=lambda v: v @ v)
            m += 1
            S += np.outer(l, f) / V  # S[a][b] = sum l_a f_b / V
        p = [S[0, 0], S[1, 1], S[2, 2], S[0, 1], S[0, 2], S[1, 2]]
        print(step, m, len(P[step]), " ".join("%.17g" % v for v in p))


main()
