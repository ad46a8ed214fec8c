"""granum_export -- write a YADE simulation as a granum native dump.

From a YADE script (or the YADE prompt), with the directory this file is
installed in (make install writes it here; pkg-config --variable=yadedir
granum prints it):

    import sys; sys.path.append("/usr/local/share/granum/yade")  # or PYTHONPATH
    from granum_export import write
    write(O, "run.dump")                  # one snapshot; again with append=True

or on a saved simulation:

    yade -n -x /usr/local/share/granum/yade/granum_export.py saved.yade.gz run.dump

The dump is granum's native text format (granum-dump(5)), read by every
granum tool (granum state, polar, cg, convert, ...).  What is written, and
YADE's conventions it takes care of:

  particles  the spheres (clump members included, the clumps themselves and
             non-spherical bodies not): id, the position wrapped into the
             periodic cell with its image flags ix iy iz, radius, and with
             velocities=True vx vy vz, omegax omegay omegaz, mass;
  box        periodic: the cell [0, hSize] (O.cell.hSize must be upper
             triangular, the restricted triclinic form granum shares with
             LAMMPS: its off-diagonal entries are the tilts xy xz yz);
             otherwise the bounding box of the spheres, not periodic;
  contacts   every real interaction:
             fx fy fz   the force on id1 by id2: -(phys.normalForce +
                        phys.shearForce).  YADE's normalForce and shearForce
                        are the force on id2 (Law2_*: applyForceAtContactPoint
                        puts -F on id1 and +F on id2), so the sign is flipped;
             ftx fty ftz its tangential part, -phys.shearForce;
             lx ly lz   the branch vector from id2 to id1 exactly as YADE's
                        utils.getStress() takes it: pos1 - pos2 -
                        hSize * cellDist (the periodic image of id2 that id1
                        touches; positions unwrapped);
             cx cy cz   geom.contactPoint, shifted with id1 into the cell;
             delta      geom.penetrationDepth (when the geometry has it);
             nx ny nz   YADE's own contact normal -geom.normal (geom.normal
                        points from id1 to id2; granum's normals, like its
                        branch vectors, point from id2 to id1).
             An interaction of a sphere with a non-spherical body (a wall, a
             facet) is a wall contact: the sphere is id1, id2 is `wall`,
             the branch vector runs from the contact point to its centre.

Then `granum state --tension-positive` gives utils.getStress() (YADE's
stress is negative in compression; write velocities=False, since
getStress() has no kinetic part), the column C is avgNumInteractions(),
and `granum state --normal dump` gives the fabric F of
utils.fabricTensor() (granum's default, --normal branch, takes the branch
direction instead).
"""

import gzip
import math
import os
import sys

__all__ = ["write"]


def _num(x):
    # the shortest text that reads back as the same double (%.17g at most)
    x = float(x)
    if not math.isfinite(x):
        raise ValueError("granum_export: a non-finite value (%r)" % x)
    return repr(x)


def _vec(v):
    return " ".join(_num(v[k]) for k in range(3))


def _is_sphere(b):
    return b is not None and b.shape is not None and \
        type(b.shape).__name__ == "Sphere" and not b.isClump


def _cell(O):
    """The box: (lo, hi, tilt or None, periodic, hSize rows, inverse)."""
    if not O.periodic:
        return None
    h = O.cell.hSize
    H = [[float(h[r][c]) for c in range(3)] for r in range(3)]
    if H[1][0] != 0 or H[2][0] != 0 or H[2][1] != 0:
        raise ValueError(
            "granum_export: O.cell.hSize is not upper triangular (its lower "
            "entries %r, %r, %r): granum's triclinic box is LAMMPS's "
            "restricted form; rotate the cell first" % (H[1][0], H[2][0], H[2][1]))
    return H


def _solve_upper(H, x):
    """s with H s = x for an upper triangular H (cell coordinates)."""
    s2 = x[2] / H[2][2]
    s1 = (x[1] - H[1][2] * s2) / H[1][1]
    s0 = (x[0] - H[0][1] * s1 - H[0][2] * s2) / H[0][0]
    return (s0, s1, s2)


def _mul(H, s):
    return [sum(H[r][c] * s[c] for c in range(3)) for r in range(3)]


def _snapshot(O, out, velocities):
    H = _cell(O)
    spheres = [b for b in O.bodies if _is_sphere(b)]
    if not spheres:
        raise ValueError("granum_export: no spherical body in O.bodies")
    w = out.write
    w("ITEM: TIMESTEP\n%d\n" % O.iter)
    w("ITEM: TIME\n%s\n" % _num(O.time))
    shift = {}  # id -> the cell translation taken off its position
    if H is not None:
        w("ITEM: BOX pp pp pp\n")
        for a in range(3):
            w("0 %s\n" % _num(H[a][a]))
        if H[0][1] != 0 or H[0][2] != 0 or H[1][2] != 0:
            w("ITEM: TILT xy xz yz\n%s %s %s\n" % (
                _num(H[0][1]), _num(H[0][2]), _num(H[1][2])))
    else:
        lo = [min(float(b.state.pos[a]) - float(b.shape.radius) for b in spheres)
              for a in range(3)]
        hi = [max(float(b.state.pos[a]) + float(b.shape.radius) for b in spheres)
              for a in range(3)]
        w("ITEM: BOX ff ff ff\n")
        for a in range(3):
            w("%s %s\n" % (_num(lo[a]), _num(hi[a])))
    cols = "id x y z radius"
    if velocities:
        cols += " vx vy vz omegax omegay omegaz mass"
    if H is not None:
        cols += " ix iy iz"
    w("ITEM: PARTICLES %d %s\n" % (len(spheres), cols))
    for b in spheres:
        x = [float(b.state.pos[a]) for a in range(3)]
        line = ""
        if H is not None:
            img = [math.floor(s) for s in _solve_upper(H, x)]
            t = _mul(H, img)
            xw = [x[a] - t[a] for a in range(3)]
            shift[b.id] = t
            line = "%d %s %s" % (b.id, _vec(xw), _num(b.shape.radius))
        else:
            shift[b.id] = [0.0, 0.0, 0.0]
            line = "%d %s %s" % (b.id, _vec(x), _num(b.shape.radius))
        if velocities:
            line += " %s %s %s" % (_vec(b.state.vel), _vec(b.state.angVel),
                                   _num(b.state.mass))
        if H is not None:
            line += " %d %d %d" % tuple(img)
        w(line + "\n")
    rows = []
    for i in O.interactions:
        if not i.isReal:
            continue
        b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
        s1, s2 = _is_sphere(b1), _is_sphere(b2)
        if not (s1 or s2):
            continue
        g, p = i.geom, i.phys
        F = [float(p.normalForce[a]) + float(p.shearForce[a]) for a in range(3)]
        Ft = [float(p.shearForce[a]) for a in range(3)]
        n = [float(g.normal[a]) for a in range(3)]
        cp = [float(g.contactPoint[a]) for a in range(3)]
        delta = getattr(g, "penetrationDepth", None)
        if s1 and s2:
            # on id1: -F; branch id2 -> id1 with id2's periodic image
            l = [float(b1.state.pos[a]) - float(b2.state.pos[a]) for a in range(3)]
            if H is not None:
                cd = _mul(H, [float(i.cellDist[a]) for a in range(3)])
                l = [l[a] - cd[a] for a in range(3)]
            me, other, sign = b1, "%d" % b2.id, -1.0
        else:
            # a wall contact: the sphere is id1, the branch from the
            # contact point to its centre
            me = b1 if s1 else b2
            sign = -1.0 if s1 else 1.0
            other = "wall"
            l = [float(me.state.pos[a]) - cp[a] for a in range(3)]
        t = shift[me.id]
        row = "%d %s %s %s %s %s" % (
            me.id, other,
            _vec([sign * F[a] for a in range(3)]),
            _vec([sign * Ft[a] for a in range(3)]),
            _vec(l), _vec([cp[a] - t[a] for a in range(3)]))
        if delta is not None:
            row += " " + _num(delta)
        row += " " + _vec([sign * n[a] for a in range(3)])
        rows.append((row, delta is not None))
    with_delta = all(d for _, d in rows)
    cols = "id1 id2 fx fy fz ftx fty ftz lx ly lz cx cy cz"
    if with_delta:
        cols += " delta"
    cols += " nx ny nz"
    w("ITEM: CONTACTS %d %s\n" % (len(rows), cols))
    for row, d in rows:
        if d and not with_delta:  # drop the delta field
            f = row.split(" ")
            row = " ".join(f[:14] + f[15:])
        w(row + "\n")


def _yade_version():
    try:
        import yade.config
        return yade.config.version
    except Exception:  # not run inside YADE: say so, do not fail
        return "(version unknown)"


def write(O, path, append=False, velocities=True, comment=None):
    """Write the current state of the simulation O as one snapshot of a
    granum native dump at `path` ("-": standard output; a name ending in
    .gz is gzip'ed).  append=True adds the snapshot to the end of the file
    (one file for a run: call write() every N steps, e.g. from a
    PyRunner); otherwise the file is replaced, and only once the snapshot
    is complete.  velocities=False leaves out the velocities, angular
    velocities and masses (granum's stress then has no kinetic part, as
    YADE's utils.getStress())."""
    opener = gzip.open if path.endswith(".gz") else open
    if path == "-":
        out, tmp = sys.stdout, None
    elif append and os.path.exists(path):
        out, tmp = opener(path, "at"), None
    else:
        tmp = "%s.tmp%d" % (path, os.getpid())
        out = opener(tmp, "wt")
    try:
        if tmp is not None or path == "-":
            out.write("ITEM: FORMAT granum 1\n")
            out.write("# written by granum_export.py from YADE %s\n" %
                      _yade_version())
        if comment:
            out.write("# %s\n" % " ".join(str(comment).split()))
        _snapshot(O, out, velocities)
    except BaseException:
        if tmp is not None:
            out.close()
            os.unlink(tmp)
        raise
    if out is not sys.stdout:
        out.close()
    if tmp is not None:
        os.replace(tmp, path)


if __name__ == "__main__" and len(sys.argv) == 3:
    # yade -n -x granum_export.py SAVED.yade[.gz] OUT.dump
    O.load(sys.argv[1])  # noqa: F821 (YADE's global)
    write(O, sys.argv[2])  # noqa: F821
    sys.exit(0)
