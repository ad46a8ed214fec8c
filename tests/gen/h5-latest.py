#!/usr/bin/python3
"""h5-latest.py -- a copy of an HDF5 file as h5py writes it with
libver='latest', its chunked datasets indexed as KIND asks (issue 9: the
version 4 chunk indices of HDF5 1.10, HDF5 File Format Specification
IV.A.2.i and III.H):

    /usr/bin/python3 tests/gen/h5-latest.py SRC.h5 OUT.h5 KIND

KIND: fixed     chunks as in SRC (cut to the extent), shuffle and deflate as
                in SRC, a fixed maximum extent: fixed arrays (a dataset of
                one chunk: a single chunk index)
      paged     as fixed, with chunks of one element and a dataset /pad of
                2000 of them: a fixed array of two pages
      single    one chunk, the whole dataset, filtered: single chunk
      implicit  unfiltered, allocated early: implicit
      appendable  chunks and maximum extents as in SRC (granum's H5MD:
                the first axis unlimited, and the particles' second too):
                extensible arrays (one unlimited axis, III.I) and version 2
                B-trees (two, III.A.2), with datasets /pad (300 filtered
                chunks: a super block and its data blocks), /pad2 (3 x 50
                of at most 4 x unlimited: the chunk order swizzled, a
                quarter of the index's elements unused),
                /pad3 (100 x 2 of two unlimited axes, filtered: a B-tree
                of depth 1) and /pad4 (5 x 2, two unlimited, unfiltered)
      dense     as fixed, every group made with track_order=True, the
                root, particles/all/box and particles/all/position/value
                given 12 more attributes (dense attribute storage: a
                fractal heap, B-trees of name hashes and, in groups, of
                creation order; box's boundary and dimension, which granum
                reads, among them), a group /many of 12 datasets (dense link
                storage: a fractal heap and B-trees of name hashes and of
                creation order) and /many2 of 60 links to one dataset (the
                heap's root an indirect block, the B-trees of depth 1)
Every group, attribute and hard link is copied (the H5MD step and time
links stay links).  Prints the chunk index types the file holds (1 single
chunk, 2 implicit, 3 fixed array, 4 extensible array, 5 v2 B-tree), read
from the layout messages of its object headers.
"""
import struct
import sys

import h5py
import numpy as np

src, out, kind = h5py.File(sys.argv[1], 'r'), sys.argv[2], sys.argv[3]
f = h5py.File(out, 'w', libver='latest')
done = {}


def attrs(a, b):
    for k, v in a.attrs.items():
        b.attrs[k] = v


def copy(name, obj):
    addr = h5py.h5o.get_info(obj.id).addr
    if addr in done:  # another hard link to an object copied already
        f[name] = f[done[addr]]
        return
    done[addr] = name
    if isinstance(obj, h5py.Group):
        if kind == 'dense':
            attrs(obj, f.create_group(name, track_order=True))
        else:
            attrs(obj, f.require_group(name))
        return
    data = obj[()]
    if obj.chunks is None or data.size == 0:
        attrs(obj, f.create_dataset(name, data=data))
        return
    ch = tuple(min(c, n) for c, n in zip(obj.chunks, data.shape))
    filt = dict(compression=obj.compression, shuffle=obj.shuffle)
    fill = obj.fillvalue if obj.dtype.kind in 'iu' else None
    if kind == 'implicit':
        dcpl = h5py.h5p.create(h5py.h5p.DATASET_CREATE)
        dcpl.set_chunk(ch)
        dcpl.set_alloc_time(h5py.h5d.ALLOC_TIME_EARLY)
        if fill:
            dcpl.set_fill_value(np.array(fill, dtype=obj.dtype))
        grp, _, leaf = name.rpartition('/')
        d = h5py.h5d.create((f[grp] if grp else f).id, leaf.encode(),
                            h5py.h5t.py_create(obj.dtype),
                            h5py.h5s.create_simple(data.shape), dcpl=dcpl)
        d.write(h5py.h5s.ALL, h5py.h5s.ALL, np.ascontiguousarray(data))
        attrs(obj, f[name])
        return
    if kind == 'paged':
        ch = (1,) * data.ndim
    elif kind == 'single':
        ch = data.shape
    mx = obj.maxshape if kind == 'appendable' else None
    d = f.create_dataset(name, data=data, chunks=ch, fillvalue=fill,
                         maxshape=mx, **filt)
    attrs(obj, d)


def walk(g, prefix):
    for k in g:
        copy(prefix + k, g[k])
        if isinstance(g[k], h5py.Group):
            walk(g[k], prefix + k + '/')


attrs(src, f)
walk(src, '')
if kind == 'paged':
    f.create_dataset('pad', data=np.arange(2000.0), chunks=(1,),
                     compression='gzip', shuffle=True)
if kind == 'appendable':
    f.create_dataset('pad', data=np.arange(300.0), chunks=(1,),
                     maxshape=(None,), compression='gzip', shuffle=True)
    f.create_dataset('pad2', data=np.arange(150.0).reshape(3, 50),
                     chunks=(1, 1), maxshape=(4, None))
    f.create_dataset('pad3', data=np.arange(200.0).reshape(100, 2),
                     chunks=(1, 1), maxshape=(None, None), compression='gzip')
    f.create_dataset('pad4', data=np.arange(10.0).reshape(5, 2),
                     chunks=(1, 1), maxshape=(None, None))
if kind == 'dense':
    g = f.create_group('many', track_order=True)
    for k in range(12):
        g['d%d' % k] = np.arange(3.0) + k
    g = f.create_group('many2', track_order=True)
    g['dataset0'] = np.arange(2.0)
    for k in range(1, 60):  # hard links to one dataset: one object header
        g['dataset%d' % k] = g['dataset0']
    for o in (f, f['particles/all/box'], f['particles/all/position/value']):
        for k in range(12):
            o.attrs['pad%d' % k] = np.arange(k + 1.0)
f.close()

# the index types: the layout messages (type 8, version 4, class 2) of
# every object header (version 2: OHDR, messages from its first block)
data = open(out, 'rb').read()
types = set()
with h5py.File(out, 'r') as g:
    addrs = set()
    g.visititems(lambda n, o: addrs.add(h5py.h5o.get_info(o.id).addr))
for a in addrs:
    fl = data[a + 5]
    pre = 6 + (16 if fl & 0x20 else 0) + (4 if fl & 0x10 else 0)
    cw = 1 << (fl & 3)
    c0 = int.from_bytes(data[a + pre:a + pre + cw], 'little')
    m, end, mh = a + pre + cw, a + pre + cw + c0, 6 if fl & 0x04 else 4
    while m + mh <= end:
        typ, msz = data[m], struct.unpack_from('<H', data, m + 1)[0]
        d = m + mh
        if typ == 8 and data[d] == 4 and data[d + 1] == 2:
            types.add(data[d + 5 + data[d + 3] * data[d + 4]])
        m = d + msz
print(' '.join(str(t) for t in sorted(types)))
