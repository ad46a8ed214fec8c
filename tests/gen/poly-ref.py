#!/usr/bin/python3
# poly-ref.py -- reference values for tests/test-poly.c, from mpmath at 50
# digits, by methods independent of lib/poly.c:
#  * moments <r^n> of f(r) ~ r^k on [rmin, rmax] from the textbook formula
#    (rmax^(n+k+1) - rmin^(n+k+1)) / (n+k+1) / norm, evaluated at 50 digits
#    (lib/poly.c uses expm1 ratios instead);
#  * Omega(r) as the slides write it, 2 pi (1 - sqrt((r+R)^2 - R^2)/(r+R))
#    (lib/poly.c uses the cancellation-free rewritten form);
#  * the g3 and C integrals by mpmath.quad (tanh-sinh), not GSL;
#  * Eq. 8 from those moments, with B2 = 1.077, C2 = 0.2629 and with the
#    slides' a2, B2 = sqrt(3)/(24 a2), C2 = B2 (B2 - 5/6) evaluated as written.
# Run: /usr/bin/python3 tests/gen/poly-ref.py   (values pasted into test-poly.c)
import mpmath as mp

mp.mp.dps = 50

def omega(r, R):
    s = r + R
    return 2 * mp.pi * (1 - mp.sqrt(s * s - R * R) / s)

def power_support(k, mean, w):
    """[rmin, rmax] of f ~ r^k with <r> = mean and rmax/rmin = w."""
    w = mp.mpf(w); k = mp.mpf(k)
    # <r> = rmin * J(k+1)/J(k), J(j) = int_1^w x^j dx
    def J(j):
        if j == -1:
            return mp.log(w)
        return (w ** (j + 1) - 1) / (j + 1)
    rmin = mean * J(k) / J(k + 1)
    return rmin, rmin * w

def power_moment(n, k, mean, w):
    rmin, rmax = power_support(k, mean, w)
    def I(j):  # int_rmin^rmax r^j dr
        if j == -1:
            return mp.log(rmax / rmin)
        return (rmax ** (j + 1) - rmin ** (j + 1)) / (j + 1)
    return I(n + k) / I(k)

def power_g3_C(k, mean, w):
    rmin, rmax = power_support(k, mean, w)
    R = power_moment(1, k, mean, w)
    f = lambda r: r ** k
    num = mp.quad(lambda r: r ** 3 * f(r) / omega(r, R), [rmin, rmax])
    den = mp.quad(lambda r: f(r) / omega(r, R), [rmin, rmax])
    nrm = mp.quad(f, [rmin, rmax])
    r3 = power_moment(3, k, mean, w)
    return num / (r3 * den), 4 * mp.pi * den / nrm

def eq8(m, B2, C2):
    r1, r2, r3, r4, r5 = m
    return (1 - B2 + C2 + (B2 - 2 * C2) * r4 / (r1 * r3)
            + C2 * r5 / (r1 ** 2 * r3)) / (1 + C2 * (r2 / r1 ** 2 - 1))

a2 = (1 - mp.sqrt(3) / 2) / 2
B2x = mp.sqrt(3) / (24 * a2)
C2x = B2x * (B2x - mp.mpf(5) / 6)
print("/* a2 = %s */" % mp.nstr(a2, 25))
print("/* B2 = %s  C2 = %s */" % (mp.nstr(B2x, 25), mp.nstr(C2x, 25)))
print("/* Omega(<r>)/(4 pi) = %s */" % mp.nstr(omega(1, 1) / (4 * mp.pi), 25))

def fmt(x):
    return mp.nstr(x, 20, min_fixed=-3, max_fixed=3)

print("/* power family: k, w, <r^1..5>, g3_eq8 (paper), g3_eq8 (exact), g3, C/cs */")
for k in (0, 1, 2, -3):
    for w in (1 + 1e-12, 1 + 1e-6, 1.01, 1.5, 2.0, 3.0, 5.0, 10.0, 100.0, 1e4) + ((1e200,) if k == 0 else ()):
        m = [power_moment(n, k, 1, w) for n in (1, 2, 3, 4, 5)]
        g3, C = power_g3_C(k, 1, w)
        vals = m + [eq8(m, mp.mpf('1.077'), mp.mpf('0.2629')), eq8(m, B2x, C2x), g3, C]
        print("  {%d, %r, {%s}}," % (k, w, ", ".join(fmt(v) for v in vals)))

# w -> infinity for Eq. 7: f uniform on [0, 2<r>]
R = mp.mpf(1)
m = [mp.mpf(2) ** n / (n + 1) for n in (1, 2, 3, 4, 5)]
num = mp.quad(lambda r: r ** 3 / omega(r, R), [0, 2]) / 2
den = mp.quad(lambda r: 1 / omega(r, R), [0, 2]) / 2
print("/* uniform, w = inf: g3_eq8 paper %s exact-constants %s, g3 %s, C/cs %s */" % (
    fmt(eq8(m, mp.mpf('1.077'), mp.mpf('0.2629'))), fmt(eq8(m, B2x, C2x)),
    fmt(num / (m[2] * den)), fmt(4 * mp.pi * den)))

# log-normal, <r> = 1, sigma of ln r: moments and g3 by quadrature over r
print("/* lognormal: sigma, <r^1..5>, g3, C/cs */")
for s in (1e-8, 0.1, 0.3, 0.5, 1.0):
    s = mp.mpf(s)
    mu = -s * s / 2
    pdf = lambda r: mp.exp(-(mp.log(r) - mu) ** 2 / (2 * s * s)) / (r * s * mp.sqrt(2 * mp.pi))
    lo, hi = mp.exp(mu - 40 * s), mp.exp(mu + 40 * s)
    pts = [lo] + [mp.exp(mu + j * s) for j in range(-10, 11)] + [hi]
    mom = [mp.quad(lambda r: r ** n * pdf(r), pts) for n in (1, 2, 3, 4, 5)]
    num = mp.quad(lambda r: r ** 3 * pdf(r) / omega(r, 1), pts)
    den = mp.quad(lambda r: pdf(r) / omega(r, 1), pts)
    print("  {%s, {%s}}," % (mp.nstr(s, 3), ", ".join(fmt(v) for v in mom + [num / (mom[2] * den), 4 * mp.pi * den])))

# discrete: binary 1:2 by number 50/50, ternary 0.5,1,3 with 0.2,0.5,0.3
print("/* discrete: radii, number fractions, <r^1..5>, g3_eq8 paper, exact consts, g3, C/cs */")
for radii, x in (([1, 2], [0.5, 0.5]), ([0.5, 1, 3], [0.2, 0.5, 0.3]), ([1.0], [1.0])):
    radii = [mp.mpf(r) for r in radii]; x = [mp.mpf(v) for v in x]
    X = sum(x)
    mom = [sum(xi * r ** n for xi, r in zip(x, radii)) / X for n in (1, 2, 3, 4, 5)]
    R = mom[0]
    num = sum(xi * r ** 3 / omega(r, R) for xi, r in zip(x, radii)) / X
    den = sum(xi / omega(r, R) for xi, r in zip(x, radii)) / X
    print("  /* %s */ {%s}," % (radii, ", ".join(fmt(v) for v in mom + [
        eq8(mom, mp.mpf('1.077'), mp.mpf('0.2629')), eq8(mom, B2x, C2x),
        num / (mom[2] * den), 4 * mp.pi * den])))

# Omega(r) for <r> = 1 (as the slides write it, at 50 digits: no cancellation
# at this precision for r <= 1e8; r = 1e150 at 600 digits)
print("/* Omega(r), <r> = 1: r, Omega */")
for r in (0, 0.25, 1, 3, 1e3, 1e8):
    print("  {%r, %s}," % (float(r), fmt(omega(mp.mpf(r), 1))))
mp.mp.dps = 600
print("  {%r, %s}," % (1e150, fmt(omega(mp.mpf(1e150), 1))))
mp.mp.dps = 50

# non-integer and negative moments of Eq. 7
print("/* Eq. 7 moments, <r> = 1: w, n, <r^n> */")
for w in (3.0, 1 + 1e-9):
    for n in (-1, -0.5, 0.5, 2.5):
        print("  {%r, %r, %s}," % (w, n, fmt(power_moment(mp.mpf(n), 0, 1, w))))
