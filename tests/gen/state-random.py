#!/usr/bin/python3
"""state-random.py -- a random polydisperse dump and, computed from its
text by numpy, the reference values of granum-state(1) for it.

Writes tests/data/state-random.dump (three snapshots, 64 spheres) and
tests/data/state-random.ref (every column of `granum state --mu 0.4 --k 1000`
except time), tests/data/state-random-single.ref (the rattler columns of
`--single-pass`).  The reference does not share code or algorithm with
lib/state/state.c: the dump is parsed back with numpy.loadtxt, the branch
vectors come from numpy's rint minimum image, the rattlers from recounting
the contacts among the survivors until nothing changes (not a queue over an
adjacency list), the eigen-decomposition from numpy.linalg.eigh (LAPACK
syevd, not gn_tensor), and every definition is written out below from the
papers: imole-2014 Eqs. 12-13 (stress, p), 14 (sigma_dev), 15-16 (fabric),
18-20 (F_dev, F*_dev, angles), 21 (pnd), 22-23 (weak/strong), §IV E
(sliding); kumar-2014 §2.1 (C, C*, phi_r), Eq. 3 (F_v = g3 nu C), Eq. 6
(the uniaxial sign, also of the Eq. 15 fabric); luding-slides
"Coordination number" (nu*).

The snapshots exercise the three ways of getting a branch vector:
  10: box pp pp ff, velocities and masses (kinetic stress), contact points
      (cx cy cz) and overlaps; wall contacts at z = 0 and z = Lz; a few
      open contacts (delta < 0, skipped); friction with some contacts at
      the Coulomb limit |ft| = mu fn;
  20: the same particles moved, no velocities; fnx fny fnz + ftx fty ftz;
      branch vectors by minimum image of the centres; one wall contact
      without geometry (counted, out of stress and fabric: flag 2);
  30: fully periodic, branch vectors given (lx ly lz).
Usage (from the source tree): tests/gen/state-random.py
"""
import io
import sys

import numpy as np

MU, K, CMIN, SLIDE_TOL, STRONG_TOL = 0.4, 1000.0, 4, 1e-9, 1e-9
rng = np.random.default_rng(20261214)


def mi(d, L, per):
    d = d.copy()
    for a in range(3):
        if per[a]:
            d[..., a] -= L[a] * np.rint(d[..., a] / L[a])
    return d


def make_snapshot(step, x, r, L, per, style):
    """Dump text of one snapshot; style: 'cpoint', 'split' or 'branch'."""
    n = len(r)
    out = io.StringIO()
    out.write("ITEM: TIMESTEP\n%d\n" % step)
    if style == "cpoint":
        out.write("ITEM: TIME\n%.17g\n" % (step * 0.05))
    out.write("ITEM: BOX %s\n" % " ".join("pp" if p else "ff" for p in per))
    for a in range(3):
        out.write("0 %.17g\n" % L[a])
    cols = "id x y z radius"
    if style == "cpoint":
        cols += " vx vy vz mass"
        v = rng.normal(0, 0.3, (n, 3))
        m = 4 / 3 * np.pi * r ** 3 * 2.5
    out.write("ITEM: PARTICLES %d %s\n" % (n, cols))
    ids = 3 * np.arange(n) + 7  # not dense: the hash lookup
    for p in range(n):
        row = [x[p, 0], x[p, 1], x[p, 2], r[p]]
        if style == "cpoint":
            row += list(v[p]) + [m[p]]
        out.write("%d " % ids[p] + " ".join("%.17g" % q for q in row) + "\n")
    rows = []
    for i in range(n):
        for j in range(i + 1, n):
            d = mi(x[i] - x[j], L, per)
            dist = np.sqrt(d @ d)
            delta = r[i] + r[j] - dist
            if delta < -0.04:
                continue
            nv = d / dist
            fn = K * max(delta, 0.0) * (0.5 + rng.random())
            t = np.cross(nv, rng.normal(size=3))
            t /= np.sqrt(t @ t)
            u = rng.random()
            ftm = MU * fn * (1.0 if u < 0.25 else 1.3 * u - 0.3)
            ftm = max(ftm, 0.0)
            a, b = (i, j) if rng.random() < 0.5 else (j, i)
            sgn = 1.0 if a == i else -1.0  # n points from b to a
            rows.append((a, b, sgn * fn * nv, sgn * ftm * t, delta,
                         x[b] + sgn * nv * (r[b] - delta / 2), sgn * d))
    walls = []
    if style in ("cpoint", "split"):
        for p in range(n):
            if x[p, 2] - r[p] < 0:
                walls.append((p, np.array([0, 0, K * (r[p] - x[p, 2])]),
                              np.array([x[p, 0], x[p, 1], 0.0]),
                              r[p] - x[p, 2]))
            if x[p, 2] + r[p] > L[2]:
                walls.append((p, np.array([0, 0, -K * (x[p, 2] + r[p] - L[2])]),
                              np.array([x[p, 0], x[p, 1], L[2]]),
                              x[p, 2] + r[p] - L[2]))
        if style == "split":
            walls = walls[:1]
    if style == "cpoint":
        cols = "id1 id2 fx fy fz cx cy cz delta"
    elif style == "split":
        cols = "id1 id2 fnx fny fnz ftx fty ftz"
    else:
        cols = "id1 id2 fx fy fz ftx fty ftz lx ly lz"
    out.write("ITEM: CONTACTS %d %s\n" % (len(rows) + len(walls), cols))
    for a, b, fnv, ftv, delta, cp, lv in rows:
        cp = cp - L * np.floor(cp / L) * np.array(per)  # wrapped into the box
        if style == "cpoint":
            vals = list(fnv + ftv) + list(cp) + [delta]
        elif style == "split":
            vals = list(fnv) + list(ftv)
        else:
            vals = list(fnv + ftv) + list(ftv) + list(lv)
        out.write("%d %d " % (ids[a], ids[b])
                  + " ".join("%.17g" % q for q in vals) + "\n")
    for p, f, cp, delta in walls:
        if style == "cpoint":
            vals = list(f) + list(cp) + [delta]
        else:
            vals = list(f) + [0, 0, 0]
        out.write("%d wall " % ids[p] + " ".join("%.17g" % q for q in vals)
                  + "\n")
    return out.getvalue()


# ---------------------------------------------------------------- reference
def parse(text):
    """The snapshots of a native dump (the subset written above)."""
    lines = [ln for ln in text.splitlines() if ln and not ln.startswith("#")]
    snaps, k = [], 0
    while k < len(lines):
        s = {}
        assert lines[k] == "ITEM: TIMESTEP"
        s["step"] = int(lines[k + 1])
        k += 2
        if lines[k] == "ITEM: TIME":
            k += 2
        s["per"] = [w == "pp" for w in lines[k].split()[2:5]]
        box = np.loadtxt(lines[k + 1:k + 4])
        s["L"] = box[:, 1] - box[:, 0]
        k += 4
        hdr = lines[k].split()
        n, pcols = int(hdr[2]), hdr[3:]
        P = np.loadtxt(lines[k + 1:k + 1 + n], ndmin=2)
        k += 1 + n
        s["P"] = {c: P[:, q] for q, c in enumerate(pcols)}
        hdr = lines[k].split()
        m, ccols = int(hdr[2]), hdr[3:]
        crow = [ln.split() for ln in lines[k + 1:k + 1 + m]]
        k += 1 + m
        s["C"] = {c: np.array([row[q] for row in crow]) for q, c in
                  enumerate(ccols)}
        snaps.append(s)
    return snaps


def decomp(T, axis=np.array([0.0, 0.0, 1.0])):
    """Eigenvalues (descending), deviator, sqrt(3 J2), shape, angles, the
    uniaxial sign and F*_dev along the axis (granum-state(1))."""
    w, V = np.linalg.eigh(T)
    order = np.argsort(w)[::-1]
    w, V = w[order], V[:, order]
    p = np.trace(T) / 3
    d = w - p
    dev = np.sqrt(3 * 0.5 * np.sum(d * d))
    shape = d[1] / d[0] if d[0] != 0 else 0.0
    cosang = np.abs(axis @ V)
    theta = np.degrees(np.arccos(np.minimum(cosang, 1.0)))
    k = int(np.argmax(cosang))
    devstar = d[k] - (np.sum(d) - d[k]) / 2
    Taa = axis @ T @ axis
    sign = np.sign(Taa - (np.trace(T) - Taa) / 2)
    return dict(e=w, d=d, dev=dev, shape=shape, theta=theta,
                devstar=devstar, qdev=sign * dev)


def reference(s, single_pass=False):
    P, C, L, per = s["P"], s["C"], s["L"], s["per"]
    ids = P["id"].astype(np.int64)
    index = {q: p for p, q in enumerate(ids)}
    x = np.column_stack([P["x"], P["y"], P["z"]])
    r = P["radius"]
    n = len(r)
    V = np.prod(L)
    i = np.array([index[int(q)] for q in C["id1"]])
    wall = C["id2"] == "wall"
    j = np.array([-1 if q == "wall" else index[int(q)] for q in C["id2"]])
    num = lambda c: C[c].astype(float)
    if "fx" in C:
        f = np.column_stack([num("fx"), num("fy"), num("fz")])
    else:
        f = np.column_stack([num("fnx") + num("ftx"), num("fny") + num("fty"),
                             num("fnz") + num("ftz")])
    ft = (np.column_stack([num("ftx"), num("fty"), num("ftz")])
          if "ftx" in C else None)
    closed = num("delta") >= 0 if "delta" in C else np.ones(len(i), bool)
    geom = np.ones(len(i), bool)
    if "lx" in C:
        l = np.column_stack([num("lx"), num("ly"), num("lz")])
    elif "cx" in C:
        cp = np.column_stack([num("cx"), num("cy"), num("cz")])
        xj = np.where(wall[:, None], cp, x[j])
        l = mi(x[i] - cp, L, per) - mi(xj - cp, L, per)
    else:
        l = mi(x[i] - x[np.where(wall, 0, j)], L, per)
        geom = ~wall
    flags = 0
    if not all(per):
        flags |= 256  # a box average over a box with walls
    # counts, rattlers (recounted among the survivors to a fixed point)
    use = closed
    count = np.bincount(i[use], minlength=n) + np.bincount(
        j[use & ~wall], minlength=n)
    M = count.sum()
    gone = count < CMIN
    pair = use & ~wall
    while True:
        alive_pair = pair & ~gone[i] & ~gone[np.where(wall, 0, j)]
        eff = (np.bincount(i[alive_pair], minlength=n)
               + np.bincount(j[alive_pair], minlength=n)
               + np.bincount(i[use & wall], minlength=n))
        if single_pass:
            eff = count
            break
        new = gone | (eff < CMIN)
        if (new == gone).all():
            break
        gone = new
    N4 = int((~gone).sum())
    M4 = eff[~gone].sum()
    if N4 == 0:
        flags |= 32
    vol = 4 / 3 * np.pi * r ** 3
    out = dict(step=s["step"], N=n, contacts=int(closed.sum()),
               walls=int((closed & wall).sum()), open=int((~closed).sum()),
               V=V, rmean=r.mean(), nu=vol.sum() / V, M=M, C=M / n, N4=N4,
               M4=M4, Cstar=M4 / N4 if N4 else np.nan, phi_r=(n - N4) / n,
               nustar=vol[~gone].sum() / V)
    if single_pass:
        return out
    # stress (Eq. 12, compression positive, f on id1, l from id2 to id1)
    sel = closed & geom
    if (closed & ~geom).any():
        flags |= 2
    sig = np.einsum("ca,cb->ab", f[sel], l[sel]) / V
    if "vx" in P:
        v = np.column_stack([P["vx"], P["vy"], P["vz"]])
        kin = np.einsum("p,pa,pb->ab", P["mass"], v, v) / V
        out["pkin"] = np.trace(kin) / 3
    else:
        kin = np.zeros((3, 3))
        out["pkin"] = np.nan
        flags |= 4
    sig = sig + kin
    S = (sig + sig.T) / 2
    A = (sig - sig.T) / 2
    for name, (a, b) in dict(xx=(0, 0), yy=(1, 1), zz=(2, 2), xy=(0, 1),
                             xz=(0, 2), yz=(1, 2)).items():
        out["s" + name] = S[a, b]
        if a != b:
            out["a" + name] = A[a, b]
    out["sskew"] = np.sqrt(A[0, 1] ** 2 + A[0, 2] ** 2 + A[1, 2] ** 2)
    p = np.trace(S) / 3
    out["p"] = p
    out["pnd"] = 2 * r.mean() * np.trace(sig) / (3 * K)  # Eq. 21
    dS = decomp(S)
    out.update(sigdev=dS["dev"], sdev=dS["dev"] / p, sqdev=dS["qdev"],
               sdevstar=dS["devstar"], sshape=dS["shape"])
    for q in range(3):
        out["s%d" % (q + 1)] = dS["e"][q]
        out["sd%d" % (q + 1)] = dS["d"][q]
        out["stheta%d" % (q + 1)] = dS["theta"][q]
    # fabric, Eqs. 16 and 15
    nv = l[sel] / np.sqrt(np.sum(l[sel] ** 2, axis=1))[:, None]
    F = np.einsum("ca,cb->ab", nv, nv) / len(nv)
    Vj = np.where(wall[sel], 0.0, vol[np.where(wall, 0, j)][sel])
    Fv = np.einsum("c,ca,cb->ab", vol[i[sel]] + Vj, nv, nv) / V
    dF = decomp(F)
    for name, (a, b) in dict(xx=(0, 0), yy=(1, 1), zz=(2, 2), xy=(0, 1),
                             xz=(0, 2), yz=(1, 2)).items():
        out["F" + name] = F[a, b]
        out["Fv" + name] = Fv[a, b]
    dFv = decomp(Fv)
    out.update(Fdev=dF["dev"], Fqdev=dF["qdev"], Fdevstar=dF["devstar"],
               Fshape=dF["shape"], Fv=np.trace(Fv),
               g3=np.trace(Fv) / (out["nu"] * out["C"]), Fvdev=dFv["dev"],
               Fvqdev=dFv["qdev"], Fvdevstar=dFv["devstar"])
    for q in range(3):
        out["F%d" % (q + 1)] = dF["e"][q]
        out["Fd%d" % (q + 1)] = dF["d"][q]
        out["Ftheta%d" % (q + 1)] = dF["theta"][q]
    # classes (imole §IV D-E)
    fs, ls = f[sel], l[sel]
    fn = np.sum(fs * nv, axis=1)
    mean = fn.mean()
    strong = fn > mean + STRONG_TOL * abs(mean)
    ftv = ft[sel] if ft is not None else fs - fn[:, None] * nv
    sliding = np.sqrt(np.sum(ftv ** 2, axis=1)) >= MU * fn * (1 - SLIDE_TOL)
    nc = len(fn)
    out.update(fnmean=mean, strong=strong.mean(), weak=1 - strong.mean(),
               sliding=sliding.mean(), sticking=1 - sliding.mean(),
               wsl=(~strong & sliding).sum() / nc,
               wst=(~strong & ~sliding).sum() / nc,
               ssl=(strong & sliding).sum() / nc,
               sst=(strong & ~sliding).sum() / nc)
    for tag, m in (("s", strong), ("w", ~strong)):
        Ssub = np.einsum("ca,cb->ab", fs[m], ls[m]) / V
        Ssub = (Ssub + Ssub.T) / 2
        Fsub = np.einsum("ca,cb->ab", nv[m], nv[m]) / m.sum()
        for name, (a, b) in dict(xx=(0, 0), yy=(1, 1), zz=(2, 2), xy=(0, 1),
                                 xz=(0, 2), yz=(1, 2)).items():
            out["s%s_%s" % (name, tag)] = Ssub[a, b]
            out["F%s_%s" % (name, tag)] = Fsub[a, b]
        out["p_" + tag] = np.trace(Ssub) / 3
        out["Fdev_" + tag] = decomp(Fsub)["dev"]
    out["flags"] = flags
    return out


def write_ref(path, rows):
    names = list(rows[0])
    with open(path, "w") as fp:
        fp.write("# reference values of granum-state(1) for state-random.dump"
                 ", computed by tests/gen/state-random.py (numpy %s)\n"
                 % np.__version__)
        fp.write("\t".join(names) + "\n")
        for row in rows:
            fp.write("\t".join(repr(float(row[c])) if not isinstance(
                row[c], (int, np.integer)) else str(row[c]) for c in names)
                + "\n")


def main():
    n = 64
    L = np.array([4.4, 4.4, 4.4])
    r = 0.52 + 0.2 * rng.random(n)
    x = rng.random((n, 3)) * L
    text = "# granum native dump: tests/gen/state-random.py\n"
    text += make_snapshot(10, x, r, L, [1, 1, 0], "cpoint")
    x2 = x + rng.normal(0, 0.05, (n, 3))
    x2[:, :2] %= L[:2]
    text += make_snapshot(20, x2, r, L, [1, 1, 0], "split")
    text += make_snapshot(30, x2 % L, r, L, [1, 1, 1], "branch")
    snaps = parse(text)
    full = [reference(s) for s in snaps]
    single = [reference(s, single_pass=True) for s in snaps]
    for a in full:
        assert 0 < a["N4"] < a["N"], "every snapshot has rattlers"
    assert any(a["N4"] != b["N4"] for a, b in zip(full, single)), \
        "one snapshot at least has a rattler cascade"
    assert full[0]["open"] > 0 and full[0]["walls"] > 0 and full[1]["walls"]
    with open("tests/data/state-random.dump", "w") as fp:
        fp.write(text)
    write_ref("tests/data/state-random.ref", full)
    write_ref("tests/data/state-random-single.ref",
              [{k: row[k] for k in ("step", "N4", "M4", "Cstar", "phi_r",
                                    "nustar")} for row in single])


if __name__ == "__main__":
    sys.exit(main())
