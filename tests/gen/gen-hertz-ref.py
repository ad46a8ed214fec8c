#!/usr/bin/python3
"""Reference values of I1(b,c), I2(b,c) (la-ragione-2016 Eqs. 16, 17, the
integrand zero where b + c cos^2 < 0) for tests/test-moduli.c and
bench/bench-moduli.c.

Each value is computed twice, independently, with mpmath:
  (1) tanh-sinh quadrature (mpmath.quad) at 50 digits of
      I1 = 2 int (1-x^2) sqrt(b + c x^2) dx, I2 = 2 int x^2 sqrt(...) dx over
      the contact support, split at x = sqrt(|b/c|) where that lies in (0,1);
  (2) the closed forms (I1 directly, not as a difference) (Appendix C for b, c > 0; arcsine forms for c < 0;
      arccosh forms for b < 0 < b + c) at 1300 digits, so that their
      cancellation (up to 600 digits for c/b = 1e-300) does not matter;
and the script stops unless they agree to 1e-30 relative (quadrature at 50 digits reaches ~1e-39 next to b + c = 0).  The value printed
is (2) rounded once to the nearest double.

Run: /usr/bin/python3 tests/gen/gen-hertz-ref.py [grid|sweep] > rows
Output: C rows {b, c, I1, I2}, with a comment naming the point's kind."""
import sys
import mpmath as mp
from mpmath import mpf

def closed(b, c):
    b = mpf(b); c = mpf(c)
    if b > 0 and c == 0:
        return 4 * mp.sqrt(b) / 3, 2 * mp.sqrt(b) / 3
    if b <= 0 and b + c <= 0:
        return mpf(0), mpf(0)
    if b == 0:
        return mp.sqrt(c) / 2, mp.sqrt(c) / 2
    if b > 0 and c > 0:          # Appendix C (C1), (C2)
        sbc, sc = mp.sqrt(b + c), mp.sqrt(c)
        L = mp.log((sbc + sc) / (sbc - sc))
        i1 = (4 * c * sc - 2 * b * sc) / (8 * c * sc) * sbc + (4 * b * c + b * b) / (8 * c * sc) * L
        i2 = (4 * c * sc + 2 * b * sc) / (8 * c * sc) * sbc - b * b / (8 * c * sc) * L
        return i1, i2
    if b > 0:                    # c < 0: x = sin(w)/q, q = sqrt(-c/b)
        q = mp.sqrt(-c / b)
        if q <= 1:
            al = mp.asin(q)
        else:
            al = mp.pi / 2
        # int_0^xmax sqrt(1 - q^2 x^2) dx = (al/2 + sin(2al)/4)/q
        # int_0^xmax x^2 sqrt(...) dx = (al/8 - sin(4al)/32)/q^3
        j0 = (al / 2 + mp.sin(2 * al) / 4) / q
        j2 = (al / 8 - mp.sin(4 * al) / 32) / q ** 3
        sb = mp.sqrt(b)
        return 2 * sb * (j0 - j2), 2 * sb * j2
    # b < 0 < b + c: x = p cosh v on [p, 1], p = sqrt(-b/c), V = acosh(1/p)
    p = mp.sqrt(-b / c); V = mp.acosh(1 / p); sc = mp.sqrt(c)
    j0 = p ** 2 * (mp.sinh(2 * V) / 4 - V / 2)
    j2 = p ** 4 * (mp.sinh(4 * V) / 4 - V) / 8
    return 2 * sc * (j0 - j2), 2 * sc * j2

def quad(b, c):
    b = mpf(b); c = mpf(c)
    lo, hi = mpf(0), mpf(1)
    if b <= 0 and (c <= 0 or b + c <= 0):
        return mpf(0), mpf(0)
    pts = [lo, hi]
    if b > 0 and b + c < 0:
        pts = [lo, mp.sqrt(-b / c)]
    elif b < 0:
        pts = [mp.sqrt(-b / c), hi]
    if c != 0:
        x0 = mp.sqrt(abs(b / c))
        if pts[0] < x0 < pts[-1]:
            pts = [pts[0], x0, pts[-1]]
            # also split the decades below x0 for the near-singular cases
        if b > 0 and c > 0 and x0 < mpf(1) / 1000:
            extra = []
            x = x0 * 10
            while x < 1:
                extra.append(x); x *= 10
            pts = sorted(set(pts + extra))
    m = max(abs(b), abs(c))
    bs, cs = b / m, c / m
    def f(x):
        v = bs + cs * x * x
        return mp.sqrt(v) if v > 0 else mpf(0)
    # mpmath.quad's stopping test is absolute: map each piece onto [0, 1]
    # and divide by the largest value of the integrand there, so that every
    # piece is of order one.
    def piece(w, a, z):
        h = z - a
        g = lambda y: w(a + h * y) * f(a + h * y)
        fm = max(abs(g(mpf(k) / 8)) for k in range(9)) or mpf(1)
        return h * fm * mp.quad(lambda y: g(y) / fm, [0, 1])
    i1 = i2 = mpf(0)
    for a, z in zip(pts[:-1], pts[1:]):
        i1 += piece(lambda x: 1 - x * x, a, z)
        i2 += piece(lambda x: x * x, a, z)
    s = 2 * mp.sqrt(m)
    return s * i1, s * i2

def points():
    mags = [1e-300, 1e-150, 1e-20, 1e-3, 1.0, 7.0, 1e20, 1e150, 1e300]
    out = []
    for bm in mags:
        for cm in mags:
            for sb in (1, -1):
                for sc in (1, -1):
                    out.append((sb * bm, sc * cm, "grid"))
    for bm in (1.0, 1e-300, 3e150):
        out.append((bm, 0.0, "c = 0"))
        out.append((0.0, bm, "b = 0"))
        out.append((-bm, 0.0, "c = 0, b < 0"))
        for k in (1, 2, 4, 8, 12, 16, 17, 20, 40, 150, 300):
            for s in (1, -1):
                out.append((bm, s * bm * 10.0 ** -k, "c/b -> 0%s" % "+-"[s < 0]))
                out.append((s * bm * 10.0 ** -k, bm, "b -> 0%s" % "+-"[s < 0]))
                out.append((bm, -bm * (1 + s * 10.0 ** -k), "b + c -> 0, b > 0"))
                out.append((-bm, bm * (1 + s * 10.0 ** -k), "b + c -> 0, b < 0"))
        for t in (0.124, 0.125, 0.126, 0.49, 0.5, 0.51, 0.9, 1.1, 2.0, 100.0):
            for s in (1, -1):
                out.append((bm, s * t * bm, "switch c/b = %g" % (s * t)))
        for r2 in (0.49, 0.5, 0.51, 0.9):
            # b < 0 < b + c with (b + c)/c = r2
            out.append((-(1 - r2) * bm, bm, "switch (b+c)/c = %g" % r2))
    # the paper's path, Eq. (32): b = 1 - 0.8 g^2 - 2 g, c = 6 g
    for k in range(0, 101):
        g = k * 0.01
        out.append((1 - 0.8 * g * g - 2 * g, 6 * g, "Eq. 32 path g = %.2f" % g))
    return out

def sweep():
    """b = 1, c = +-10^(k/4): the error-vs-c/b chart of bench-moduli"""
    out = []
    for k in range(-64, 13):
        out.append((1.0, 10.0 ** (k / 4.0), "sweep c/b > 0"))
    for k in range(-64, 0):
        out.append((1.0, -(10.0 ** (k / 4.0)), "sweep c/b < 0"))
    return out

def main():
    rows = []
    which = sys.argv[1] if len(sys.argv) > 1 else "grid"
    for b, c, kind in (sweep() if which == "sweep" else points()):
        mp.mp.dps = 1300
        i1c, i2c = closed(b, c)
        mp.mp.dps = 50
        i1q, i2q = quad(b, c)
        for x, y in ((i1c, i1q), (i2c, i2q)):
            if abs(x - y) > mpf(10) ** -30 * abs(x):
                sys.exit("disagree at b=%r c=%r: %s %s" % (b, c, x, y))
        rows.append("  {%r, %r, %r, %r}, /* %s */" % (b, c, float(i1c), float(i2c), kind))
    print("/* generated by tests/gen/gen-hertz-ref.py (mpmath %s): %d points */" % (mp.__version__, len(rows)))
    print("\n".join(rows))

main()
