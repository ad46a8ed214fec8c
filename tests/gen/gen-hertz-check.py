#!/usr/bin/python3
"""A second, independent set of reference values of I1(b,c), I2(b,c)
(la-ragione-2016 Eqs. 16, 17, the integrand zero where b + c cos^2 < 0) for
tests/test-moduli.c (table hertz_check in tests/hertz-ref.h), written from
the integral definitions without the closed forms or the changes of
variable of lib/moduli/hertz_integrals.c or of gen-hertz-ref.py:

  I1 = 2 int_0^1 (1 - x^2) sqrt(b + c x^2)_+ dx,
  I2 = 2 int_0^1 x^2 sqrt(b + c x^2)_+ dx      (x = cos(theta), even in x)

by mpmath tanh-sinh quadrature at 50 digits on the contact support, split
at the truncation point, at the knee x = sqrt(|b/c|) and on a ladder of
points 4, 16, 64, ... times the bend's width away from it.  mpmath.quad's
stopping test is absolute, so each piece is mapped onto [0, 1] and divided
by the size of its integrand; a piece whose error estimate exceeds 1e-30
of its value stops the script.  For b, c > 0 with 1e-30 < c/b < 1e80 the
value is also checked against Appendix C (C1, C2) at 150 digits.

The points: 50 from a fixed seed (random.seed(314159)): 20 with b, c of
random sign and magnitude log-uniform in [1e-300, 1e300]; 30 next to a
branch boundary at a random scale in [1e-290, 1e290] and a random distance
1e-16 ... 1e-1: c/b -> 0+-, b + c -> 0+- (b > 0 and b < 0), b -> 0+-, the
switches c/b = +-1/8 and +-1/2 of auto and closed, (b + c)/c = 1/2, and
c/b ~ 1e32.

Run: /usr/bin/python3 tests/gen/gen-hertz-check.py > rows
Output: C rows {b, c, I1, I2} (the values rounded once to double), with a
comment giving the 20-digit value of each."""
import random
import sys
import mpmath as mp

mp.mp.dps = 50


def integrals(b, c):
    b = mp.mpf(b)
    c = mp.mpf(c)
    lo, hi = mp.mpf(0), mp.mpf(1)
    if c == 0:
        if b <= 0:
            return mp.mpf(0), mp.mpf(0)
    elif c > 0:
        if b + c <= 0:
            return mp.mpf(0), mp.mpf(0)
        if b < 0:
            lo = mp.sqrt(-b / c)
    else:
        if b <= 0:
            return mp.mpf(0), mp.mpf(0)
        if b + c < 0:
            hi = mp.sqrt(b / -c)
    pts = {lo, hi}
    if c != 0:
        knee = mp.sqrt(abs(b / c))   # b > 0 < c: the bend; b < 0 < c: lo
        x = knee
        while x < hi:
            if x > lo:
                pts.add(x)
            x *= 4
        if b > 0 > c and b + c > 0:  # the bend next to x = 1 as b + c -> 0+
            d = (b + c) / -c
            while d < 1:
                pts.add(1 - d)
                d *= 4
    pts = sorted(pts)
    f = lambda x: mp.sqrt(max(b + c * x * x, mp.mpf(0)))

    def piece(g, p, q):
        h = q - p
        s = max(abs(g(p + h * mp.mpf(k) / 8)) for k in range(9))
        if s == 0:
            return mp.mpf(0)
        v, e = mp.quad(lambda u: g(p + h * u) / s, [0, 1], error=True)
        if e > mp.mpf(10) ** -30 * abs(v):
            sys.exit("quadrature error %s at b=%r c=%r" % (e, float(b), float(c)))
        return h * s * v

    g1 = lambda x: f(x) * (1 - x * x)
    g2 = lambda x: f(x) * x * x
    i1 = 2 * mp.fsum(piece(g1, p, q) for p, q in zip(pts[:-1], pts[1:]))
    i2 = 2 * mp.fsum(piece(g2, p, q) for p, q in zip(pts[:-1], pts[1:]))
    return i1, i2


def appendix_c(b, c):
    with mp.workdps(150):
        b = mp.mpf(b)
        c = mp.mpf(c)
        s, r = mp.sqrt(b + c), mp.sqrt(c)
        c32 = c * r
        L = mp.log((s + r) / (s - r))
        i1 = (4 * c32 - 2 * b * r) / (8 * c32) * s + (4 * b * c + b * b) / (8 * c32) * L
        i2 = (4 * c32 + 2 * b * r) / (8 * c32) * s - b * b / (8 * c32) * L
        return +i1, +i2


def points():
    random.seed(314159)
    lu = lambda: 10.0 ** random.uniform(-300, 300)
    sg = lambda: random.choice((-1.0, 1.0))
    out = []
    for k in range(20):
        out.append((sg() * lu(), sg() * lu(), "random"))
    for k in range(30):
        s = 10.0 ** random.uniform(-290, 290)
        d = 10.0 ** random.uniform(-16, -1)
        kind = k % 10
        if kind == 0:
            out.append((s, sg() * s * d, "c/b -> 0"))
        elif kind == 1:
            out.append((s, -s * (1 + sg() * d), "b + c -> 0, b > 0"))
        elif kind == 2:
            out.append((sg() * s * d, s, "b -> 0"))
        elif kind == 3:
            out.append((-s, s * (1 + sg() * d), "b + c -> 0, b < 0"))
        elif kind == 4:
            out.append((s, s * (0.125 * (1 + sg() * d)), "c/b = 1/8"))
        elif kind == 5:
            out.append((s, -s * (0.125 * (1 + sg() * d)), "c/b = -1/8"))
        elif kind == 6:
            out.append((s, s * 0.5 * (1 + sg() * d), "c/b = 1/2"))
        elif kind == 7:
            out.append((s, -s * 0.5 * (1 + sg() * d), "c/b = -1/2"))
        elif kind == 8:
            out.append((-s * 0.5 * (1 + sg() * d), s, "(b+c)/c = 1/2"))
        else:
            out.append((s * d * d, s, "c/b large"))
    return out


def main():
    rows = []
    for b, c, kind in points():
        i1, i2 = integrals(b, c)
        if b > 0 and c > 0 and 1e-30 < c / b < 1e80:
            j1, j2 = appendix_c(b, c)
            for u, v in ((i1, j1), (i2, j2)):
                if abs(u - v) > mp.mpf(10) ** -30 * abs(v):
                    sys.exit("quadrature and (C1, C2) disagree at b=%r c=%r" % (b, c))
        rows.append("  {%r, %r, %r, %r}, /* %s: %s %s */"
                    % (b, c, float(i1), float(i2), kind, mp.nstr(i1, 20), mp.nstr(i2, 20)))
    print("/* generated by tests/gen/gen-hertz-check.py (mpmath %s): %d points */"
          % (mp.__version__, len(rows)))
    print("\n".join(rows))


main()
