#!/usr/bin/python3
"""h5md-check.py -- an H5MD file against the H5MD 1.1 specification
(https://nongnu.org/h5md/h5md.html, the items it requires) and granum's
/granum/contacts group (granum-dump(5), H5MD LAYOUT).

    /usr/bin/python3 tests/tools/h5md-check.py FILE.h5md

Prints one line per failed requirement and exits 1 when there is one;
prints "ok N" (the number of checks) otherwise.  Written from the
specification's text, not from granum's writer.
"""
import sys

import h5py
import numpy as np

fails = []
count = 0


def req(cond, what):
    global count
    count += 1
    if not cond:
        fails.append(what)


def is_str(v, dtype):
    return dtype.kind == 'S' or h5py.check_string_dtype(dtype) is not None


f = h5py.File(sys.argv[1], 'r')

# H5MD metadata: h5md group, version Integer[2] = [1, 1]; author/name and
# creator/name, creator/version: scalar fixed-length strings
req('h5md' in f and isinstance(f['h5md'], h5py.Group), "/h5md group")
h = f['h5md']
v = h.attrs.get('version')
req(v is not None and np.asarray(v).dtype.kind in 'iu'
    and np.asarray(v).shape == (2,) and list(v) == [1, 1],
    "/h5md version Integer[2] = [1, 1]")
for grp, names in (('author', ['name']), ('creator', ['name', 'version'])):
    req(grp in h and isinstance(h[grp], h5py.Group), "/h5md/" + grp)
    for n in names:
        a = h[grp].attrs.get_id(n) if n in h[grp].attrs else None
        req(a is not None and a.shape == () and a.dtype.kind == 'S',
            "/h5md/%s %s: scalar fixed-length string" % (grp, n))

# particles: each group has a box; box: dimension Integer[], boundary
# String[D] of periodic|none, edges an element of D-vectors or D x D
# matrices, step and time hard links to position's
req('particles' in f, "/particles group")
for gname, g in f['particles'].items():
    where = "/particles/" + gname
    req('box' in g, where + "/box")
    box = g['box']
    D = box.attrs.get('dimension')
    req(D is not None and np.asarray(D).shape == ()
        and np.asarray(D).dtype.kind in 'iu', where + "/box dimension Integer[]")
    b = box.attrs.get_id('boundary') if 'boundary' in box.attrs else None
    req(b is not None and b.dtype.kind == 'S' and b.shape == (D,),
        where + "/box boundary: fixed-length String[D]")
    bv = [x.decode() if isinstance(x, bytes) else x
          for x in box.attrs['boundary']]
    req(all(x in ('periodic', 'none') for x in bv),
        where + "/box boundary values periodic or none")

    def element(name, e, per_particle, inner):
        """a time-dependent element: step Integer[T] increasing, time
        [T] if present, value [T](...) chunked and compressed"""
        w = where + "/" + name
        req(isinstance(e, h5py.Group), w + ": a time-dependent group")
        st, val = e.get('step'), e.get('value')
        req(st is not None and st.dtype.kind in 'iu' and st.ndim == 1,
            w + "/step Integer[variable]")
        s = st[:]
        req(np.all(np.diff(s) > 0), w + "/step increasing")
        req(val is not None and val.shape[0] == s.shape[0],
            w + "/value: first dimension that of step")
        if 'time' in e:
            t = e['time']
            req(t.ndim == 1 and t.shape == st.shape
                and t.dtype.kind in 'fiu', w + "/time [variable], Float")
            req(np.all(np.diff(t[:]) >= 0), w + "/time increasing")
        shape = val.shape[1:]
        if per_particle:
            req(shape[1:] == inner, w + "/value shape [T][N]%s" % (inner,))
        else:
            req(shape == inner, w + "/value shape [T]%s" % (inner,))
        req(val.chunks is not None and val.compression == 'gzip',
            w + "/value chunked and deflated")
        return s

    req('position' in g, where + "/position")
    ps = element('position', g['position'], True, (3,))
    req(g['position/value'].dtype.kind == 'f', where + "/position Float")
    N = g['position/value'].shape[1]
    # edges: vectors [T][D] or matrices [T][D][D]; a time-dependent box's
    # step and time must be position's, by hard links
    e = box['edges']
    inner = (3,) if e['value'].ndim == 2 else (3, 3)
    element('box/edges', e, False, inner)
    req(e['step'] == g['position/step'], where + "/box/edges/step: a hard "
        "link to position/step")
    if 'time' in g['position']:
        req('time' in e and e['time'] == g['position/time'],
            where + "/box/edges/time: a hard link to position/time")
    for name, inner, kinds in (('velocity', (3,), 'f'), ('force', (3,), 'f'),
                               ('image', (3,), 'iu'), ('mass', (), 'f'),
                               ('species', (), 'iu'), ('id', (), 'iu'),
                               ('charge', (), 'fiu')):
        if name not in g:
            continue
        s = element(name, g[name], True, inner)
        req(g[name]['value'].dtype.kind in kinds,
            where + "/" + name + ": of the type the specification names")
        req(g[name]['value'].shape[1] == N,
            where + "/" + name + ": the particles of position")
        if name == 'image':  # must share position's step and time
            req(g['image/step'] == g['position/step'],
                where + "/image/step: a hard link to position/step")
    if 'id' in g:
        dc = g['id/value'].id.get_create_plist()
        req(dc.fill_value_defined() == h5py.h5d.FILL_VALUE_USER_DEFINED,
            where + "/id/value: a fill value for absent particles")

# granum's contacts: rows offset .. offset + count of each snapshot
if 'granum' in f:
    c = f['granum/contacts']
    req(c['step'] == f['particles/all/position/step'],
        "/granum/contacts/step: a hard link to position/step")
    off, cnt = c['offset'][:], c['count'][:]
    R = c['i'].shape[0]
    req(np.all(off[1:] == off[:-1] + cnt[:-1]) and off[0] == 0
        and off[-1] + cnt[-1] == R, "/granum/contacts offset/count tile i")
    N = f['particles/all/position/value'].shape[1]
    i, j = c['i'][:], c['j'][:]
    req(np.all((i >= 0) & (i < N)) and np.all((j >= -1) & (j < N)),
        "/granum/contacts i, j: particle rows (j = -1 a wall)")
    req(c['force'].shape == (R, 3), "/granum/contacts/force [R][3]")

for w in fails:
    print("FAIL " + w)
print("ok %d" % count if not fails else "%d of %d failed" % (len(fails), count))
sys.exit(1 if fails else 0)
