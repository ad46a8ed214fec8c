#!/usr/bin/python3
"""Coefficients of the Taylor series of I1, I2 (la-ragione-2016 Eqs. 16, 17)
in t = c/b, printed as C arrays for lib/moduli/hertz_integrals.c:
  I1/sqrt(b) = sum_k s1[k] t^k,  s1[k] = 4 binom(1/2,k)/((2k+1)(2k+3))
  I2/sqrt(b) = sum_k s2[k] t^k,  s2[k] = 2 binom(1/2,k)/(2k+3)
from  I1 = 2 int_0^1 (1-x^2) sqrt(b + c x^2) dx,  I2 = 2 int_0^1 x^2 sqrt(...) dx
and sqrt(1 + t x^2) = sum_k binom(1/2,k) t^k x^(2k).  Exact rationals, each
rounded once to the nearest double (Python's float(Fraction)).
Run: /usr/bin/python3 tests/gen/gen-hertz-coef.py 18"""
import sys
from fractions import Fraction

n = int(sys.argv[1]) if len(sys.argv) > 1 else 18
g = Fraction(1)
s1, s2 = [], []
for k in range(n):
    s1.append(4 * g / ((2 * k + 1) * (2 * k + 3)))
    s2.append(2 * g / (2 * k + 3))
    g = g * (Fraction(1, 2) - k) / (k + 1)
for name, s in (("series_i1", s1), ("series_i2", s2)):
    print("static const double %s[%d] = {" % (name, n))
    print(",\n".join("  %s" % repr(float(v)) for v in s))
    print("};")
