"""lammpsdump.py -- the LAMMPS dump reader of the numpy peers
(bench-parse.py, bench-throughput.py): a dump read snapshot by snapshot
with numpy.loadtxt, and the branch vectors of its contacts."""
import numpy as np


def snapshots(f, want=None):
    """Yield (step, lo, hi, rows) per snapshot of a LAMMPS dump (`dump
    custom` or `dump local`): rows the columns `want` (names of the ITEM:
    line) as a 2-D array, in that order, or every column when want is None.
    loadtxt reads the rows straight from the open file (max_rows, no Python
    loop over lines), only the columns asked for (usecols)."""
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
        cols = None if want is None else [names.index(w) for w in want]
        rows = np.loadtxt(f, max_rows=n, usecols=cols, ndmin=2)
        yield step, lo, hi, rows


def branches(atoms, id1, id2, lo, hi):
    """The branch vectors x1 - x2 of the contacts (id1, id2: their atoms'
    ids) by minimum image in the periodic box [lo, hi), atoms the columns
    id x y z first; and the box lengths."""
    ids = atoms[:, 0].astype(np.int64)
    index = np.full(ids.max() + 1, -1, dtype=np.int64)
    index[ids] = np.arange(len(ids))
    x = atoms[:, 1:4]
    i = index[id1.astype(np.int64)]
    j = index[id2.astype(np.int64)]
    L = hi - lo
    l = x[i] - x[j]
    l -= L * np.rint(l / L)
    return l, L
