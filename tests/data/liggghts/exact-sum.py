#!/usr/bin/python3
"""exact-sum.py -- how close granum and LIGGGHTS are to the exact stress.

For each committed snapshot: the virial stress sigma_aa = (1/V) sum f_a l_a
summed EXACTLY (fractions.Fraction) from the decimal numbers of the dumps
(l = x1 - x2 by minimum image), against granum state's sxx syy szz (atom
dump without velocities) and LIGGGHTS's compute pressure (pr[1..3] of
log.liggghts).  Not part of make check; run from a build directory:
    /usr/bin/python3 tests/data/liggghts/exact-sum.py tools/granum
Printed on 2026-12-14: both within 2.7e-15 relative of the exact sum.
"""
import gzip
import os
import subprocess
import sys
from fractions import Fraction as F

D = os.path.dirname(os.path.abspath(__file__))
granum = sys.argv[1] if len(sys.argv) > 1 else "granum"


def snapshots(path):
    lines = gzip.open(path, "rt").read().split("\n")
    i, out = 0, []
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[i + 1]), int(lines[i + 3])
            box = [lines[i + 5 + k].split() for k in range(3)]
            rows = [l.split() for l in lines[i + 9:i + 9 + n]]
            out.append((step, box, rows))
            i += 9 + n
        else:
            i += 1
    return out


atoms = snapshots(os.path.join(D, "atoms.dump.gz"))
pairs = snapshots(os.path.join(D, "pairs.dump.gz"))
# the atom dump without velocities: granum's stress is then the virial only
nov = []
for step, box, rows in atoms:
    nov += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(rows)),
            "ITEM: BOX BOUNDS pp pp pp"] + [" ".join(b) for b in box]
    nov += ["ITEM: ATOMS id x y z radius"] + [" ".join(r[:5]) for r in rows]
out = subprocess.run([granum, "state", "--preset", "liggghts", "--contacts",
                      os.path.join(D, "pairs.dump.gz"), "--only",
                      "step,sxx,syy,szz", "--no-header", "-"],
                     input="\n".join(nov) + "\n", capture_output=True,
                     text=True, check=True).stdout
gr = {int(l.split()[0]): [float(x) for x in l.split()[1:]]
      for l in out.split("\n") if l.strip()}
log = open(os.path.join(D, "log.liggghts")).read().split("\n")
lig = {}
for k, l in enumerate(log):
    if l.split()[:3] == ["Step", "Atoms", "cs"]:
        v = log[k + 1].split()
        lig[int(v[0])] = [float(x) for x in v[3:6]]
for (step, box, a), (_, _, p) in zip(atoms, pairs):
    L = [F(b[1]) - F(b[0]) for b in box]
    V = L[0] * L[1] * L[2]
    pos = {r[0]: [F(x) for x in r[1:4]] for r in a}
    S = [F(0)] * 3
    for r in p:
        x1, x2, f = pos[r[0]], pos[r[1]], [F(x) for x in r[3:6]]
        for k in range(3):
            d = x1[k] - x2[k]
            d -= L[k] * round(d / L[k])
            S[k] += f[k] * d
    ex = [float(s / V) for s in S]
    rel = lambda v: " ".join("%8.1e" % ((v[k] - ex[k]) / ex[k]) for k in range(3))
    print("step %d  granum - exact: %s   LIGGGHTS - exact: %s"
          % (step, rel(gr[step]), rel(lig[step])))
