"""jenkins.py -- Bob Jenkins' lookup3 hashlittle() with initval 0, the
checksum of HDF5's version-2 structures (HDF5 File Format Specification,
Appendix C), for the tests' generators of damaged files
(tests/gen/h5-corrupt.py, tests/tools/h5md.sh) that make a checksum right
again after changing a field."""
import struct


def lookup3(k):
    """Bob Jenkins' hashlittle() with initval 0 (HDF5 spec, Appendix C)."""
    M = 0xffffffff

    def rot(x, n):
        return ((x << n) | (x >> (32 - n))) & M
    n = len(k)
    a = b = c = (0xdeadbeef + n) & M
    i = 0
    while n > 12:
        a = (a + struct.unpack_from('<I', k, i)[0]) & M
        b = (b + struct.unpack_from('<I', k, i + 4)[0]) & M
        c = (c + struct.unpack_from('<I', k, i + 8)[0]) & M
        a = (a - c) & M; a ^= rot(c, 4); c = (c + b) & M
        b = (b - a) & M; b ^= rot(a, 6); a = (a + c) & M
        c = (c - b) & M; c ^= rot(b, 8); b = (b + a) & M
        a = (a - c) & M; a ^= rot(c, 16); c = (c + b) & M
        b = (b - a) & M; b ^= rot(a, 19); a = (a + c) & M
        c = (c - b) & M; c ^= rot(b, 4); b = (b + a) & M
        n -= 12
        i += 12
    if n == 0:
        return c
    t = bytes(k[i:i + n]) + bytes(12 - n)
    a = (a + struct.unpack_from('<I', t, 0)[0]) & M
    b = (b + struct.unpack_from('<I', t, 4)[0]) & M
    c = (c + struct.unpack_from('<I', t, 8)[0]) & M
    c ^= b; c = (c - rot(b, 14)) & M
    a ^= c; a = (a - rot(c, 11)) & M
    b ^= a; b = (b - rot(a, 25)) & M
    c ^= b; c = (c - rot(b, 16)) & M
    a ^= c; a = (a - rot(c, 4)) & M
    b ^= a; b = (b - rot(a, 14)) & M
    c ^= b; c = (c - rot(b, 24)) & M
    return c
