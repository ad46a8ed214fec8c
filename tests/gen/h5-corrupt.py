#!/usr/bin/python3
"""h5-corrupt.py -- structured corruptions of a granum HDF5 dump (issue 9).

    /usr/bin/python3 tests/gen/h5-corrupt.py BASE.h5 OUTDIR [OBJECTS]

Writes OUTDIR/NAME.h5 for each corruption of BASE.h5 (made by granum
convert), and with OBJECTS a file of lines "NAME<TAB>PATH": the object
(every path of it, '|' between them) whose header (its first block, or a
continuation block of a version 2 header) or chunk index each ohdr*-,
ochk-, fahd*-, fadb*-, ea*- and bt*- corruption damages, the path that a
refusal must name (h5corrupt.sh, h5md.sh): not random byte flips, which hardly ever reach libhdf5's fragile
paths, but the fields that drive its reads, each set to a value past the
end of the file, to zero, or to a huge count:
  trunc-N          the file cut to N bytes
  sb-*             the superblock's end-of-file address, root object
                   header, B-tree and heap addresses
  tree-*           a v1 B-tree node (TREE): entries used, level, siblings,
                   child addresses
  heap-*           a local heap (HEAP): data segment size and address
  snod-*           a symbol table node (SNOD): number of symbols, an
                   entry's object header address
  ohdr-*           an object header (v1): number of messages, header size,
                   a message's size; dataspace rank and dimensions,
                   datatype size, layout address and size, attribute sizes
  fahd*-, fadb*-   a fixed array chunk index (layout version 4; h5py
                   libver='latest'): its header's and data block's fields
  eahd*-, eaib*-, easb*-, eadb*-
                   an extensible array chunk index (one unlimited axis):
                   its header's, index block's, super blocks' and data
                   blocks' fields (element addresses, sizes, block
                   addresses: past the end, undefined, the block itself,
                   repeated)
  bthd*-, btin*-, btlf*-
                   a version 2 B-tree of chunks (two unlimited axes) or of
                   dense storage's names and creation orders: its
                   header's and nodes' fields (record counts, chunk
                   addresses and sizes, scaled offsets, a record repeated,
                   child pointers; heap ids, name hashes, two records
                   swapped)
  frhp*-, fhib*-, fhdb*-
                   a fractal heap of dense link or attribute storage: its
                   header's fields (sizes of its doubling table, counts,
                   the root block), its blocks' (header address, offset,
                   children, checksum) and a direct block's first object
  addr-*           any 8-byte word that points at an object header, a
                   TREE, HEAP or SNOD, moved past the end of the file
The object headers are found with h5py (their addresses), the rest by
their signatures.  The regression cases of tests/data/fuzz/hdf5-* were
chosen from this corpus: those that crashed the reader before 7d1900d
(granum convert at 4334e82: SIGSEGV, SIGABRT, or more than 10 s).
"""
import os
import struct
import sys

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from jenkins import lookup3  # noqa: E402

base, out = sys.argv[1], sys.argv[2]
objects = sys.argv[3] if len(sys.argv) > 3 else None
data = open(base, 'rb').read()
size = len(data)
os.makedirs(out, exist_ok=True)
made = {}


def emit(name, buf):
    if name in made or bytes(buf) == data:
        return
    made[name] = 1
    with open(os.path.join(out, name + '.h5'), 'wb') as f:
        f.write(bytes(buf))


def put(name, off, fmt, val):
    if off < 0 or off + struct.calcsize(fmt) > size:
        return
    b = bytearray(data)
    struct.pack_into(fmt, b, off, val)
    emit(name, b)


PAST = size + 4096
HUGE8 = (1 << 62)
ADDRS = [('past', PAST), ('huge', HUGE8), ('last', size - 3), ('zero', 0)]

# truncations
for n in sorted({8, 40, 56, 96, 100, 136, 200, 300, 512, 800, 1024,
                 size // 4, size // 3, size // 2, 2 * size // 3,
                 3 * size // 4, size - 512, size - 100, size - 8, size - 1}):
    if 0 < n < size:
        emit('trunc-%d' % n, data[:n])

# superblock v0 (h5py/libhdf5 default): eof address at 40, root entry at
# 56: name offset 56, object header 64, cache type 72, scratch B-tree 80,
# heap 88
if data[:8] == b'\x89HDF\r\n\x1a\n' and data[8] == 0:
    for tag, v in ADDRS + [('small', 200)]:
        put('sb-eof-' + tag, 40, '<Q', v)
        put('sb-root-' + tag, 64, '<Q', v)
        put('sb-btree-' + tag, 80, '<Q', v)
        put('sb-heap-' + tag, 88, '<Q', v)
    put('sb-offsets-4', 13, '<B', 4)
    put('sb-lengths-2', 14, '<B', 2)
    put('sb-leafk-0', 16, '<H', 0)
    put('sb-intk-0', 18, '<H', 0)


def find_all(sig):
    k = data.find(sig)
    while k >= 0:
        yield k
        k = data.find(sig, k + 1)


targets = set()
for t in find_all(b'TREE'):
    targets.add(t)
    put('tree%d-used-ffff' % t, t + 6, '<H', 0xffff)
    put('tree%d-used-0' % t, t + 6, '<H', 0)
    put('tree%d-level-200' % t, t + 5, '<B', 200)
    put('tree%d-type-7' % t, t + 4, '<B', 7)
    for tag, v in ADDRS[:2]:
        put('tree%d-left-%s' % (t, tag), t + 8, '<Q', v)
        put('tree%d-right-%s' % (t, tag), t + 16, '<Q', v)
    # group node (type 0): key (8 bytes, heap offset), child (8), key ...
    for k in range(2):
        put('tree%d-child%d-past' % (t, k), t + 24 + 8 + 16 * k, '<Q', PAST)
        put('tree%d-key%d-huge' % (t, k), t + 24 + 16 * k, '<Q', HUGE8)
for h in find_all(b'HEAP'):
    targets.add(h)
    put('heap%d-size-huge' % h, h + 8, '<Q', HUGE8)
    put('heap%d-size-past' % h, h + 8, '<Q', PAST)
    put('heap%d-free-huge' % h, h + 16, '<Q', HUGE8)
    put('heap%d-addr-past' % h, h + 24, '<Q', PAST)
    put('heap%d-addr-last' % h, h + 24, '<Q', size - 3)
for s in find_all(b'SNOD'):
    targets.add(s)
    put('snod%d-n-ffff' % s, s + 6, '<H', 0xffff)
    put('snod%d-n-0' % s, s + 6, '<H', 0)
    for k in range(3):
        e = s + 8 + 40 * k
        put('snod%d-e%d-name-huge' % (s, k), e, '<Q', HUGE8)
        put('snod%d-e%d-ohdr-past' % (s, k), e + 8, '<Q', PAST)
        put('snod%d-e%d-ohdr-last' % (s, k), e + 8, '<Q', size - 3)
        put('snod%d-e%d-cache-1' % (s, k), e + 16, '<I', 1)
        put('snod%d-e%d-btree-past' % (s, k), e + 24, '<Q', PAST)

# object headers (v1): version 1, reserved, nmessages (2), refcount (4),
# header size (4), padding to 16; messages: type (2), size (2), flags (1),
# reserved (3), data padded to 8
ohdrs = {}


def visit(g, prefix):
    # every path of each object: an object of several hard links (H5MD's
    # shared step and time datasets) is named by whichever one the reader
    # reaches first, so every one is allowed ('|' between them)
    for k in g:
        if g.get(k, getlink=True).__class__ is not h5py.HardLink:
            continue
        o = g[k]
        a = h5py.h5o.get_info(o.id).addr
        ohdrs[a] = ohdrs[a] + '|' + prefix + k if a in ohdrs else prefix + k
        if isinstance(o, h5py.Group):
            visit(o, prefix + k + '/')


with h5py.File(base, 'r') as f:
    ohdrs[h5py.h5o.get_info(f.id).addr] = '/'
    visit(f, '')
for a in sorted(ohdrs):
    targets.add(a)
    if a + 16 > size or data[a] != 1:
        continue
    put('ohdr%d-nmsg-ffff' % a, a + 2, '<H', 0xffff)
    put('ohdr%d-nmsg-0' % a, a + 2, '<H', 0)
    put('ohdr%d-hsize-huge' % a, a + 8, '<I', 0xffffffff)
    put('ohdr%d-hsize-0' % a, a + 8, '<I', 0)
    put('ohdr%d-version-2' % a, a, '<B', 2)
    nmsg, hsize = struct.unpack_from('<HxxxxI', data, a + 2)
    m, end, k = a + 16, a + 16 + hsize, 0
    while m + 8 <= min(end, size) and k < 40:
        typ, msz = struct.unpack_from('<HH', data, m)
        d = m + 8
        tag = 'ohdr%d-m%d-t%d' % (a, k, typ)
        put(tag + '-size-ffff', m + 2, '<H', 0xffff)
        put(tag + '-type-ff', m, '<H', 0xff)
        if typ == 0x0001:  # dataspace: version, rank, flags, ...
            ver, rank = data[d], data[d + 1]
            put(tag + '-rank-255', d + 1, '<B', 255)
            put(tag + '-rank-33', d + 1, '<B', 33)
            dims = d + (8 if ver == 1 else 4)
            for j in range(rank):
                put(tag + '-dim%d-huge' % j, dims + 8 * j, '<Q', HUGE8)
                put(tag + '-dim%d-max' % j, dims + 8 * j, '<Q', (1 << 64) - 1)
                put(tag + '-dim%d-big' % j, dims + 8 * j, '<Q', 1 << 31)
        elif typ == 0x0003:  # datatype: class+version, bits (3), size (4)
            put(tag + '-size-huge', d + 4, '<I', 0xffffffff)
            put(tag + '-size-0', d + 4, '<I', 0)
            put(tag + '-class-ff', d, '<B', 0x1f)
        elif typ == 0x0008:  # layout v3: version, class, address, size
            if data[d] == 3 and data[d + 1] == 1:
                put(tag + '-addr-past', d + 2, '<Q', PAST)
                put(tag + '-addr-last', d + 2, '<Q', size - 3)
                put(tag + '-size-huge', d + 10, '<Q', HUGE8)
            put(tag + '-class-2', d + 1, '<B', 2)
            put(tag + '-version-9', d, '<B', 9)
        elif typ == 0x000C:  # attribute v1: version, reserved, name size,
            # datatype size, dataspace size (2 each)
            put(tag + '-namesz-ffff', d + 2, '<H', 0xffff)
            put(tag + '-typesz-ffff', d + 4, '<H', 0xffff)
            put(tag + '-spacesz-ffff', d + 6, '<H', 0xffff)
        elif typ == 0x0011:  # symbol table: B-tree address, heap address
            put(tag + '-btree-past', d, '<Q', PAST)
            put(tag + '-heap-past', d + 8, '<Q', PAST)
            put(tag + '-btree-last', d, '<Q', size - 3)
        m = d + msz
        k += 1

# any 8-byte word pointing at a structure: moved past the end
for off in range(0, size - 7):
    v = struct.unpack_from('<Q', data, off)[0]
    if v in targets and off not in targets:
        put('addr%d-past' % off, off, '<Q', PAST)
        put('addr%d-next' % off, off, '<Q', v + 8)



# superblock 2/3, object header 2 (a file of h5py libver='latest'; issue
# 9): the structures carry a checksum (Jenkins' lookup3), so each field
# corruption is written twice, with the old checksum (caught by it) and
# with the checksum made right again (reaching the field's own check;
# lookup3 of tests/gen/jenkins.py)
def put2(name, off, fmt, val, block):
    """put, then again with the checksum of block (start, end) fixed."""
    if off < 0 or off + struct.calcsize(fmt) > size:
        return
    b = bytearray(data)
    struct.pack_into(fmt, b, off, val)
    emit(name, b)
    s0, e0 = block
    struct.pack_into('<I', b, e0 - 4, lookup3(b[s0:e0 - 4]))
    emit(name + '-ck', b)


def ohdr2(st):
    """The first block of the version 2 object header at st: its flags,
    the offset and width of its size field, where its messages start and
    end (the checksum after them)."""
    fl = data[st + 5]
    pre = 6 + (16 if fl & 0x20 else 0) + (4 if fl & 0x10 else 0)
    cw = 1 << (fl & 3)
    c0 = int.from_bytes(data[st + pre:st + pre + cw], 'little')
    return fl, pre, cw, st + pre + cw, st + pre + cw + c0


if data[:8] == b'\x89HDF\r\n\x1a\n' and data[8] in (2, 3):
    sb = (0, 48)
    put2('sb2-eof-small', 28, '<Q', size - 1, sb)
    put2('sb2-eof-big', 28, '<Q', size + 1, sb)
    put2('sb2-root-past', 36, '<Q', PAST, sb)
    put2('sb2-root-zero', 36, '<Q', 0, sb)
    put2('sb2-ext-past', 20, '<Q', PAST, sb)
    put2('sb2-ext-root', 20, '<Q', struct.unpack_from('<Q', data, 36)[0], sb)
    put2('sb2-sizes', 9, '<B', 4, sb)
    # the continuation blocks' lengths and header flags: from the
    # continuation messages (0x10) of every header block, OCHK's included
    ochk_of, todo = {}, [i for i in find_all(b'OHDR')]
    while todo:
        st = todo.pop()
        if data[st:st + 4] == b'OHDR':
            fl, _, _, m, end = ohdr2(st)
        else:
            fl, ln = ochk_of[st]
            m, end = st + 4, st + ln - 4
        mh = 6 if fl & 0x04 else 4
        while m + mh <= min(end, size):
            typ, msz = data[m], struct.unpack_from('<H', data, m + 1)[0]
            if typ == 0x10 and m + mh + 16 <= size:
                a, ln = struct.unpack_from('<QQ', data, m + mh)
                if a not in ochk_of and data[a:a + 4] == b'OCHK':
                    ochk_of[a] = (fl, ln)
                    todo.append(a)
            m += mh + msz
    blocks = []
    for sig in (b'OHDR', b'OCHK'):
        i = data.find(sig)
        while i >= 0:
            blocks.append((sig, i))
            i = data.find(sig, i + 1)
    for sig, st in blocks:
        if sig == b'OHDR':
            fl, pre, cw, m0, end = ohdr2(st)
            m0, end = m0 - st, end + 4
            tag = 'ohdr2-%d' % st
            put2(tag + '-version', st + 4, '<B', 1, (st, end))
            put2(tag + '-flags', st + 5, '<B', fl | 0xC0, (st, end))
            put2(tag + '-chunk-huge', st + pre, '<B' if cw == 1 else '<H',
                 0xff if cw == 1 else 0xffff, (st, end))
        else:
            # a continuation's length is in its parent's message (one of
            # the continuation messages of the headers; the flags those of
            # its header); else the block up to the next structure
            fl, m0 = ochk_of.get(st, (0, 0))
            nxt = [o for _, o in blocks if o > st]
            end = st + m0 if m0 else min(nxt) if nxt else size
            m0 = 4
            tag = 'ochk-%d' % st
            m0 += st
        if sig == b'OHDR':
            m0 += st
        if end > size or end - 4 <= m0:
            continue
        mh = 6 if fl & 0x04 else 4
        m, k = m0, 0
        while m + mh <= end - 4 and k < 64:
            typ = data[m]
            msz = struct.unpack_from('<H', data, m + 1)[0]
            d = m + mh
            t = '%s-m%d-t%d' % (tag, k, typ)
            bl = (st, end)
            put2(t + '-size-huge', m + 1, '<H', 0xffff, bl)
            put2(t + '-shared', m + 3, '<B', data[m + 3] | 0x02, bl)
            if typ == 0x01:  # dataspace: rank, a dimension
                put2(t + '-rank', d + 1, '<B', 40, bl)
                put2(t + '-dim-huge', d + 4, '<Q', HUGE8, bl)
            elif typ == 0x08 and data[d] == 4 and data[d + 1] == 2:
                # layout v4, chunked: flags, rank + 1, the dimensions'
                # width, the dimensions, the index type, its parameters,
                # its address (the message's last 8 bytes)
                nd, enc = data[d + 3], data[d + 4]
                it = d + 5 + nd * enc
                put2(t + '-ndims', d + 3, '<B', 40, bl)
                put2(t + '-enc', d + 4, '<B', 9, bl)
                put2(t + '-dim0-huge', d + 5, '<B', 0xff, bl)
                put2(t + '-dim0-zero', d + 5, '<B', 0, bl)
                put2(t + '-itype-earray', it, '<B', 4, bl)
                put2(t + '-itype-9', it, '<B', 9, bl)
                put2(t + '-itype-single', it, '<B', 1, bl)
                put2(t + '-itype-implicit', it, '<B', 2, bl)
                put2(t + '-index-past', d + msz - 8, '<Q', PAST, bl)
                put2(t + '-index-last', d + msz - 8, '<Q', size - 3, bl)
                if data[it] == 1 and data[d + 2] & 2:  # filtered single chunk
                    put2(t + '-csize-huge', it + 1, '<Q', HUGE8, bl)
                    put2(t + '-csize-past', it + 1, '<Q', size, bl)
                if data[it] == 3:
                    put2(t + '-pagebits', it + 1, '<B', 0, bl)
            elif typ == 0x08:  # layout: class, address, size
                put2(t + '-class', d + 1, '<B', 2, bl)
                put2(t + '-addr-past', d + 2, '<Q', PAST, bl)
                put2(t + '-len-huge', d + 10, '<Q', HUGE8, bl)
            elif typ == 0x0C:  # attribute v3: name, datatype, space sizes
                put2(t + '-namesz', d + 2, '<H', 0xffff, bl)
                put2(t + '-typesz', d + 4, '<H', 0xffff, bl)
                put2(t + '-spacesz', d + 6, '<H', 0xffff, bl)
            elif typ == 0x06:  # link: the address at its end, name length
                put2(t + '-target-past', d + msz - 8, '<Q', PAST, bl)
                put2(t + '-target-zero', d + msz - 8, '<Q', 0, bl)
                put2(t + '-target-self', d + msz - 8, '<Q', st, bl)
                put2(t + '-namelen', d + 2 + (1 if data[d + 1] & 8 else 0)
                     + (8 if data[d + 1] & 4 else 0)
                     + (1 if data[d + 1] & 16 else 0), '<B', 0xff, bl)
            elif typ == 0x02:  # link info: the fractal heap address
                at = d + 2 + (8 if data[d + 1] & 1 else 0)
                put2(t + '-heap-past', at, '<Q', PAST, bl)
            elif typ == 0x10:  # continuation: address, length
                put2(t + '-addr-past', d, '<Q', PAST, bl)
                put2(t + '-len-huge', d + 8, '<Q', HUGE8, bl)
                put2(t + '-len-zero', d + 8, '<Q', 0, bl)
            m = d + msz
            k += 1

# fixed array chunk indices (layout v4; III.H): the header FAHD (version,
# client, element size, page bits, number of elements, data block
# address, checksum) and its data block FADB (signature, version, client,
# header address, [page bitmap], elements: chunk address [, size, filter
# mask], checksum), each field corrupted with the checksum kept and fixed
fahd = list(find_all(b'FAHD')) if data[8] in (2, 3) else []
for h in fahd:
    bl = (h, h + 28)
    put2('fahd%d-version' % h, h + 4, '<B', 1, bl)
    put2('fahd%d-client' % h, h + 5, '<B', data[h + 5] ^ 1, bl)
    put2('fahd%d-esize' % h, h + 6, '<B', 255, bl)
    put2('fahd%d-pagebits' % h, h + 7, '<B', 1, bl)
    put2('fahd%d-n-huge' % h, h + 8, '<Q', HUGE8, bl)
    put2('fahd%d-n-1' % h, h + 8, '<Q', 1, bl)
    put2('fahd%d-dblk-past' % h, h + 16, '<Q', PAST, bl)
    put2('fahd%d-dblk-last' % h, h + 16, '<Q', size - 3, bl)
    put2('fahd%d-dblk-undef' % h, h + 16, '<Q', (1 << 64) - 1, bl)
    n, db = struct.unpack_from('<QQ', data, h + 8)
    es, pb = data[h + 6], data[h + 7]
    if db + 14 > size or data[db:db + 4] != b'FADB':
        continue
    npages = (n + (1 << pb) - 1) >> pb if n > (1 << pb) else 0
    pre = 14 + (npages + 7) // 8 + (4 if npages else 0)
    bl = (db, db + (pre if npages else pre + n * es + 4))
    put2('fadb%d-header' % db, db + 6, '<Q', h + 8, bl)
    put2('fadb%d-client' % db, db + 5, '<B', data[db + 5] ^ 1, bl)
    if npages:
        put2('fadb%d-bitmap-0' % db, db + 14, '<B', 0, bl)
        e0, bl = db + pre, (db + pre, db + pre + (1 << pb) * es + 4)
    else:
        e0 = db + 14
    for k in range(min(n, 3)):
        e = e0 + k * es
        put2('fadb%d-e%d-addr-past' % (db, k), e, '<Q', PAST, bl)
        put2('fadb%d-e%d-addr-last' % (db, k), e, '<Q', size - 3, bl)
        put2('fadb%d-e%d-addr-undef' % (db, k), e, '<Q', (1 << 64) - 1, bl)
        if es > 8:
            put2('fadb%d-e%d-size-huge' % (db, k), e + 8, '<B', 0xff, bl)
            put2('fadb%d-e%d-size-0' % (db, k), e + 8, '<%s' % {1: 'B', 2: 'H', 4: 'I'}.get(es - 12, 'B'), 0, bl)


# extensible array chunk indices (III.I) and version 2 B-trees of chunks
# (III.A.2), the indices of datasets with unlimited axes: each found from
# its header (EAHD, BTHD) by walking it as libhdf5 does, so that every
# block's length (and so its checksum) is known; the fields of the header,
# of the index block, and of the first three and last two super blocks,
# data blocks and B-tree nodes corrupted, checksums kept and fixed
U64 = lambda a: struct.unpack_from('<Q', data, a)[0]
UNDEF = (1 << 64) - 1
index_of = {}  # a block's address -> its header's


def le(a, n):
    return int.from_bytes(data[a:a + n], 'little')


def earray(h):
    """The blocks of the extensible array of header h: (sig, addr, len,
    first element's offset, element size, elements)."""
    es, bits, iblk, dmin, smin = data[h + 6:h + 11]
    ib = U64(h + 60)
    if ib == UNDEF or ib + 14 > size or data[ib:ib + 4] != b'EAIB':
        return []
    aos, ld, ls = (bits + 7) // 8, dmin.bit_length() - 1, smin.bit_length() - 1
    nsblks, ibs = 1 + bits - ld, 2 * ls
    ndb, nsb = 2 * (smin - 1), nsblks - ibs
    out = [('EAIB', ib, 14 + iblk * es + 8 * (ndb + nsb) + 4, 14, es, iblk)]
    da = ib + 14 + iblk * es
    info = lambda u: (1 << (u // 2), (1 << ((u + 1) // 2)) * dmin)
    for u in range(ibs):
        nd, ne = info(u)
        for j in range(nd):
            a = U64(da)
            da += 8
            if a != UNDEF and a < size:
                out.append(('EADB', a, 14 + aos + ne * es + 4, 14 + aos, es, ne))
    for k in range(nsb):
        a = U64(ib + 14 + iblk * es + 8 * ndb + 8 * k)
        if a == UNDEF or a >= size:
            continue
        nd, ne = info(ibs + k)
        out.append(('EASB', a, 14 + aos + 8 * nd + 4, 14 + aos, 8, nd))
        for j in range(nd):
            b = U64(a + 14 + aos + 8 * j)
            if b != UNDEF and b < size:
                out.append(('EADB', b, 14 + aos + ne * es + 4, 14 + aos, es, ne))
    return out


def enc(n):
    return n.bit_length() // 8 + 1 if n else 1


def btree2(h):
    """The nodes of the v2 B-tree of header h: (sig, addr, len, records,
    depth, child pointer width)."""
    nsize, rrec, depth = struct.unpack_from('<IHH', data, h + 6)
    root, rootn = U64(h + 16), struct.unpack_from('<H', data, h + 24)[0]
    maxn = [(nsize - 10) // rrec]
    cum, mnr, cums = [maxn[0]], enc(maxn[0]), [0]
    for d in range(1, depth + 1):
        pw = 8 + mnr + (cums[d - 1] if d > 1 else 0)
        maxn.append((nsize - 10 - pw) // (rrec + pw))
        cum.append((maxn[d] + 1) * cum[d - 1] + maxn[d])
        cums.append(enc(cum[d]))
    out, todo = [], [(root, depth, rootn)]
    while todo:
        a, d, n = todo.pop()
        if a == UNDEF or a + 10 > size:
            continue
        pw = 8 + mnr + (cums[d - 1] if d > 1 else 0) if d else 0
        out.append(('BTIN' if d else 'BTLF', a, 6 + n * rrec
                    + ((n + 1) * pw if d else 0) + 4, n, d, pw))
        for k in range(n + 1 if d else 0):
            p = a + 6 + n * rrec + k * pw
            todo.append((U64(p), d - 1, le(p + 8, mnr)))
    return sorted(out, key=lambda b: b[1])


def pick(blocks):
    return blocks if len(blocks) <= 5 else blocks[:3] + blocks[-2:]


for h in (find_all(b'EAHD') if data[8] in (2, 3) else []):
    bl = (h, h + 72)
    index_of[h] = h
    for tag, off, fmt, v in [
            ('version', 4, '<B', 1), ('client', 5, '<B', data[h + 5] ^ 1),
            ('esize', 6, '<B', 255), ('bits-0', 7, '<B', 0),
            ('bits-64', 7, '<B', 64), ('iblk-0', 8, '<B', 0),
            ('dmin-3', 9, '<B', 3), ('smin-0', 10, '<B', 0),
            ('pagebits-0', 11, '<B', 0), ('maxset-huge', 44, '<Q', HUGE8),
            ('maxset-0', 44, '<Q', 0), ('maxset-1', 44, '<Q', 1),
            ('iblock-past', 60, '<Q', PAST), ('iblock-last', 60, '<Q', size - 3),
            ('iblock-undef', 60, '<Q', UNDEF), ('iblock-self', 60, '<Q', h)]:
        put2('eahd%d-%s' % (h, tag), h + off, fmt, v, bl)
    blocks = earray(h)
    for b in blocks:
        index_of[b[1]] = h
    chosen = [b for b in blocks if b[0] == 'EAIB'] + pick(
        [b for b in blocks if b[0] == 'EASB']) + pick(
        [b for b in blocks if b[0] == 'EADB'])
    for sig, a, ln, e0, es, n in chosen:
        if a + ln > size:
            continue
        bl, t = (a, a + ln), '%s%d-' % (sig.lower(), a)
        put2(t + 'client', a + 5, '<B', data[a + 5] ^ 1, bl)
        put2(t + 'header-past', a + 6, '<Q', PAST, bl)
        put2(t + 'header-other', a + 6, '<Q', h + 8, bl)
        for k in range(min(n, 2)):
            e = a + e0 + k * es
            put2(t + 'e%d-addr-past' % k, e, '<Q', PAST, bl)
            put2(t + 'e%d-addr-last' % k, e, '<Q', size - 3, bl)
            put2(t + 'e%d-addr-undef' % k, e, '<Q', UNDEF, bl)
            put2(t + 'e%d-addr-self' % k, e, '<Q', a, bl)
            if es > 8:
                put2(t + 'e%d-size-huge' % k, e + 8, '<B', 0xff, bl)
                put2(t + 'e%d-size-0' % k, e + 8, '<B', 0, bl)
            if n > 1 and k == 0:  # a pointer repeated (a block twice)
                put2(t + 'e0-dup', e, '<Q', U64(e + es), bl)
        if sig == 'EAIB':  # the data and super block addresses
            d0 = a + 14 + n * es
            for k, tag in ((0, 'dblk0'), (6, 'sblk0')):
                if d0 + 8 * k + 8 <= a + ln - 4:
                    put2(t + tag + '-past', d0 + 8 * k, '<Q', PAST, bl)
                    put2(t + tag + '-undef', d0 + 8 * k, '<Q', UNDEF, bl)
                    put2(t + tag + '-self', d0 + 8 * k, '<Q', a, bl)

# (of the B-trees of dense storage, the first three and last two)
dense_bt = set(pick([h for h in (find_all(b'BTHD') if data[8] in (2, 3) else [])
                     if data[h + 5] in (5, 6, 8, 9)]))
for h in (find_all(b'BTHD') if data[8] in (2, 3) else []):
    if data[h + 5] in (5, 6, 8, 9) and h not in dense_bt:
        continue
    bl = (h, h + 38)
    index_of[h] = h
    nsize, rrec, depth = struct.unpack_from('<IHH', data, h + 6)
    rootn, total = struct.unpack_from('<HQ', data, h + 24)
    for tag, off, fmt, v in [
            ('version', 4, '<B', 1), ('type', 5, '<B', data[h + 5] ^ 1),
            ('nsize-0', 6, '<I', 0), ('nsize-huge', 6, '<I', 0xffffffff),
            ('nsize-small', 6, '<I', 12), ('rrec-0', 10, '<H', 0),
            ('rrec-1', 10, '<H', rrec + 1), ('depth-1', 12, '<H', depth + 1),
            ('depth-huge', 12, '<H', 0xffff), ('split-0', 14, '<B', 0),
            ('root-past', 16, '<Q', PAST), ('root-last', 16, '<Q', size - 3),
            ('root-undef', 16, '<Q', UNDEF), ('root-self', 16, '<Q', h),
            ('rootn-ffff', 24, '<H', 0xffff), ('rootn-1', 24, '<H', rootn + 1),
            ('rootn-0', 24, '<H', 0), ('total-huge', 26, '<Q', HUGE8),
            ('total-1', 26, '<Q', total + 1)]:
        put2('bthd%d-%s' % (h, tag), h + off, fmt, v, bl)
    nodes = btree2(h)
    for b in nodes:
        index_of[b[1]] = h
    for sig, a, ln, n, d, pw in pick([b for b in nodes if b[0] == 'BTIN'])\
            + pick([b for b in nodes if b[0] == 'BTLF']):
        if a + ln > size or n == 0:
            continue
        bl, t = (a, a + ln), '%s%d-' % (sig.lower(), a)
        put2(t + 'type', a + 5, '<B', data[a + 5] ^ 1, bl)
        for k in range(min(n, 2)):
            r = a + 6 + k * rrec
            put2(t + 'r%d-addr-past' % k, r, '<Q', PAST, bl)
            put2(t + 'r%d-addr-last' % k, r, '<Q', size - 3, bl)
            put2(t + 'r%d-addr-undef' % k, r, '<Q', UNDEF, bl)
            if data[h + 5] == 11:
                put2(t + 'r%d-size-huge' % k, r + 8, '<B', 0xff, bl)
                put2(t + 'r%d-size-0' % k, r + 8, '<B', 0, bl)
            # the last scaled offset of the record (its fastest axis)
            put2(t + 'r%d-scaled-huge' % k, r + rrec - 8, '<Q', HUGE8, bl)
            if n > 1 and k == 0:  # the second record's chunk again
                b2 = bytearray(data)
                b2[r:r + rrec] = data[r + rrec:r + 2 * rrec]
                emit(t + 'r0-dup', b2)
                struct.pack_into('<I', b2, a + ln - 4, lookup3(b2[a:a + ln - 4]))
                emit(t + 'r0-dup-ck', b2)
        if d:  # the first child pointer: address, records
            p = a + 6 + n * rrec
            put2(t + 'c0-past', p, '<Q', PAST, bl)
            put2(t + 'c0-self', p, '<Q', a, bl)
            put2(t + 'c0-n-1', p + 8, '<B', data[p + 8] + 1, bl)
            put2(t + 'c0-n-0', p + 8, '<B', 0, bl)

# fractal heaps (III.G) of dense link and attribute storage (h5py
# libver='latest' or track_order=True: more than 8 links or attributes):
# the header FRHP's fields, and of the first three and last two of its
# direct (FHDB) and indirect (FHIB) blocks, found by walking the doubling
# table from the root: signature and version, the header's address, the
# block's offset, a child's address (past the end, the block itself,
# undefined), a direct block's checksum and its first object's bytes (the
# checksum made right again: lookup3 of the whole block with its field as
# zeros); and of the first leaf of each B-tree of the dense storage (record
# types 5, 6, 8, 9) its first record's heap id: offset, length, type
def fheap(h):
    """The blocks of the fractal heap of header h: (sig, addr, len)."""
    width, start, maxd, bits = struct.unpack_from('<HQQH', data, h + 110)
    root, rows = U64(h + 132), struct.unpack_from('<H', data, h + 140)[0]
    ob = (bits + 7) // 8
    drows = maxd.bit_length() - start.bit_length() + 2
    rs = lambda r: start if r < 2 else start << (r - 1)
    out, todo = [], [(root, rows)]
    while todo and len(out) < 10000:
        a, n = todo.pop()
        if a == UNDEF or a + 13 > size:
            continue
        if n == 0:
            out.append(('FHDB', a, start if a == root else n))
            continue
        ln = 13 + ob + 8 * n * width + 4
        out.append(('FHIB', a, ln))
        for r in range(n):
            for c in range(width):
                e = a + 13 + ob + 8 * (r * width + c)
                if e + 8 > size:
                    continue
                ca = U64(e)
                if ca == UNDEF or ca + 13 > size:
                    continue
                if r < drows:
                    out.append(('FHDB', ca, rs(r)))
                else:
                    todo.append((ca, r - (width.bit_length() - 1)))
    return sorted(out, key=lambda b: b[1]), ob


def put_fhdb(name, a, ln, ob, off, fmt, val):
    """put in direct block (a, ln), then with its checksum made right."""
    if off < 0 or off + struct.calcsize(fmt) > size or a + ln > size:
        return
    b = bytearray(data)
    struct.pack_into(fmt, b, off, val)
    emit(name, b)
    ck = a + 13 + ob
    b[ck:ck + 4] = b'\0\0\0\0'
    struct.pack_into('<I', b, ck, lookup3(b[a:a + ln]))
    emit(name + '-ck', b)


for h in pick(list(find_all(b'FRHP')) if data[8] in (2, 3) else []):
    if h + 146 > size:
        continue
    bl = (h, h + 146)
    index_of[h] = h
    nobj = U64(h + 70)
    for tag, off, fmt, v in [
            ('version', 4, '<B', 1), ('idlen-0', 5, '<H', 0),
            ('idlen-huge', 5, '<H', 0xffff), ('filters', 7, '<H', 8),
            ('flags-sum', 9, '<B', data[h + 9] ^ 2), ('maxman-0', 10, '<I', 0),
            ('nobj-1', 70, '<Q', nobj + 1), ('nobj-huge', 70, '<Q', HUGE8),
            ('nhuge-1', 86, '<Q', 1), ('ntiny-1', 102, '<Q', 1),
            ('width-0', 110, '<H', 0), ('width-3', 110, '<H', 3),
            ('width-huge', 110, '<H', 0x8000), ('start-0', 112, '<Q', 0),
            ('start-3', 112, '<Q', 3), ('start-huge', 112, '<Q', HUGE8),
            ('maxd-small', 120, '<Q', 256), ('maxd-huge', 120, '<Q', 1 << 62),
            ('bits-0', 128, '<H', 0), ('bits-64', 128, '<H', 64),
            ('bits-huge', 128, '<H', 0xffff), ('root-past', 132, '<Q', PAST),
            ('root-last', 132, '<Q', size - 3), ('root-undef', 132, '<Q', UNDEF),
            ('root-self', 132, '<Q', h), ('rows-1', 140, '<H', 1),
            ('rows-0', 140, '<H', 0), ('rows-huge', 140, '<H', 0xffff)]:
        put2('frhp%d-%s' % (h, tag), h + off, fmt, v, bl)
    blocks, ob = fheap(h)
    for sig, a, ln in pick([b for b in blocks if b[0] == 'FHIB']) + pick(
            [b for b in blocks if b[0] == 'FHDB']):
        if a + ln > size or ln < 13 + ob + 4:
            continue
        t = '%s%d-' % (sig.lower(), a)
        if sig == 'FHIB':
            bl = (a, a + ln)
            put2(t + 'version', a + 4, '<B', 1, bl)
            put2(t + 'header-other', a + 5, '<Q', h + 8, bl)
            put2(t + 'offset-1', a + 13, '<B', data[a + 13] + 1, bl)
            put2(t + 'c0-past', a + 13 + ob, '<Q', PAST, bl)
            put2(t + 'c0-self', a + 13 + ob, '<Q', a, bl)
            put2(t + 'c0-last', a + 13 + ob, '<Q', size - 3, bl)
            put2(t + 'c0-undef', a + 13 + ob, '<Q', UNDEF, bl)
        else:
            put_fhdb(t + 'version', a, ln, ob, a + 4, '<B', 1)
            put_fhdb(t + 'header-other', a, ln, ob, a + 5, '<Q', h + 8)
            put_fhdb(t + 'offset-1', a, ln, ob, a + 13, '<B', data[a + 13] + 1)
            put(t + 'sum', a + 13 + ob, '<I', U64(a + 13 + ob) & 0xffffffff ^ 1)
            o = a + 13 + ob + 4  # the first object: a link or attribute message
            put_fhdb(t + 'o0-version', a, ln, ob, o, '<B', 7)
            # its name's length (a link message: after the flags' optional
            # fields; an attribute message: bytes 2-3)
            fl, k = data[o + 1], o + 2
            if data[o] == 1:
                k += (fl & 8 != 0) + 8 * (fl & 4 != 0) + (fl & 16 != 0)
            put_fhdb(t + 'o0-namelen-huge', a, ln, ob, k, '<B', 0xff)
            put_fhdb(t + 'o0-namelen-0', a, ln, ob, k, '<B', 0)
            put_fhdb(t + 'o0-b6', a, ln, ob, o + 6, '<B', 0xff)
    # the B-trees of the dense storage: their first leaf's first record's
    # heap id (record types 5 and 6: after a 4- or 8-byte key; 8 and 9:
    # first), offset and length
for h in (find_all(b'BTHD') if data[8] in (2, 3) else []):
    typ = data[h + 5]
    if typ not in (5, 6, 8, 9) or h not in dense_bt:
        continue
    rrec = struct.unpack_from('<H', data, h + 10)[0]
    leaves = [b for b in btree2(h) if b[0] == 'BTLF' and b[3] > 0]
    for sig, a, ln, n, d, pw in leaves[:1]:
        if a + ln > size:
            continue
        bl, t = (a, a + ln), 'btlf%d-' % a
        i = a + 6 + {5: 4, 6: 8, 8: 0, 9: 0}[typ]
        put2(t + 'id-type', i, '<B', 0x20, bl)
        put2(t + 'id-off-huge', i + 1, '<I', 0xffffffff, bl)
        put2(t + 'id-off-0', i + 1, '<I', 0, bl)
        put2(t + 'id-len-huge', i + 5, '<H', 0xffff, bl)
        put2(t + 'id-len-0', i + 5, '<H', 0, bl)
        if typ in (5, 8):
            k = a + 6 + (0 if typ == 5 else 13)
            put2(t + 'hash', k, '<I', le(k, 4) ^ 1, bl)
        if n > 1:  # the second record's key before the first's
            b2 = bytearray(data)
            b2[a + 6:a + 6 + rrec] = data[a + 6 + rrec:a + 6 + 2 * rrec]
            b2[a + 6 + rrec:a + 6 + 2 * rrec] = data[a + 6:a + 6 + rrec]
            struct.pack_into('<I', b2, a + ln - 4, lookup3(b2[a:a + ln - 4]))
            emit(t + 'swap-ck', b2)

# the object of each header corruption: the header's address (h5py), or a
# continuation block's, found in the continuation messages (0x10) of the
# version 2 headers, whose blocks carry their owner's path
if objects:
    owner = dict(ohdrs)
    ochk_end, ochk_mh = {}, {}
    todo = [a for a in ohdrs if data[a:a + 4] == b'OHDR']
    while todo:
        st = todo.pop()
        if data[st:st + 4] == b'OHDR':
            fl, _, _, m, end = ohdr2(st)
            mh = 6 if fl & 0x04 else 4
        else:
            m, end, mh = st + 4, ochk_end[st], ochk_mh[st]
        while m + mh <= end:
            typ = data[m]
            msz = struct.unpack_from('<H', data, m + 1)[0]
            d = m + mh
            if typ == 0x08 and data[d] == 4 and data[d + 1] == 2:
                # a fixed array index: its header and data block
                it = d + 5 + data[d + 3] * data[d + 4]
                ia = struct.unpack_from('<Q', data, d + msz - 8)[0]
                if data[it] == 3 and data[ia:ia + 4] == b'FAHD':
                    owner[ia] = owner[st]
                    owner[struct.unpack_from('<Q', data, ia + 16)[0]] = owner[st]
                for b, hd in index_of.items():  # EA and B-tree blocks
                    if hd == ia:
                        owner[b] = owner[st]
            if typ in (0x02, 0x15) and data[d] == 0:
                # dense storage: its heap, its blocks and its B-trees'
                # nodes are the object's
                at = d + 2 + ((8 if typ == 0x02 else 2) if data[d + 1] & 1 else 0)
                for k in range(3 if data[d + 1] & 2 else 2):
                    if at + 8 * k + 8 > size:
                        break
                    x = U64(at + 8 * k)
                    if x == UNDEF or x + 146 > size:
                        continue
                    owner[x] = owner[st]
                    if k == 0 and data[x:x + 4] == b'FRHP':
                        for b in fheap(x)[0]:
                            owner.setdefault(b[1], owner[st])
                    if k > 0 and data[x:x + 4] == b'BTHD':
                        for b in btree2(x):
                            owner.setdefault(b[1], owner[st])
            if typ == 0x10 and m + mh + 16 <= end:
                a, ln = struct.unpack_from('<QQ', data, m + mh)
                if a not in owner and a + 4 <= size:
                    owner[a] = owner[st]
                    ochk_end[a] = a + ln - 4
                    ochk_mh[a] = mh
                    todo.append(a)
            m += mh + msz
    with open(objects, 'w') as o:
        for name in sorted(made):
            for pfx in ('ohdr2-', 'ochk-', 'ohdr', 'fahd', 'fadb', 'eahd',
                        'eaib', 'easb', 'eadb', 'bthd', 'btin', 'btlf',
                        'frhp', 'fhib', 'fhdb'):
                if name.startswith(pfx):
                    a = int(name[len(pfx):].split('-')[0])
                    if a in owner:
                        o.write('%s\t%s\n' % (name, owner[a]))
                    break

print('%d corruptions of %s (%d bytes) in %s' % (len(made), base, size, out))
