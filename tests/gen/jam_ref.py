#!/usr/bin/python3
# jam_ref.py -- reference values of tests/test-jam.c, computed with mpmath
# at 50 digits from the laws as printed in kumar-2014 (Eqs. 10, 12, 13) and
# the luding slides (B = nu dp/dnu, eps_v = -ln(nu/nuc)); B is obtained by
# numerical differentiation of p(nu) (mpmath.diff), independently of the
# analytic derivative in lib/jam.c.  Inputs are the exact binary doubles.
import mpmath as mp
mp.mp.dps = 50
D = lambda x: mp.mpf(float(x))  # the double nearest the decimal literal
# kumar-2014 Table A1, ISO, w = 2
nuc, p0, gp, C1, phic, phiv = map(D, ("0.6577", "0.0428", "0.1299", "8.8795", "0.0650", "28.6337"))
C0, al = D(6), D("0.60")
def cstar(nu): return C0 + C1 * ((nu - nuc) / nuc) ** al
def phir(nu): return phic * mp.exp(-phiv * ((nu - nuc) / nuc))
def coord(nu): return cstar(nu) * (1 - phir(nu))
def pres(nu):
    x = mp.log(nu / nuc)
    return p0 * x * (1 - gp * x) * nu * coord(nu) / nuc
for s in ("0.70", "0.82"):
    nu = D(s)
    B = nu * mp.diff(pres, nu)
    print(s, "cstar", mp.nstr(cstar(nu), 20), "phir", mp.nstr(phir(nu), 20),
          "C", mp.nstr(coord(nu), 20), "p", mp.nstr(pres(nu), 20), "B", mp.nstr(B, 20))
# near jamming: nu = nuc (1 + 2^-40) rounded to double
nu = D(float(nuc) * (1 + 2.0**-40))
print("near", repr(float(nu)), "cstar", mp.nstr(cstar(nu), 20), "epsv", mp.nstr(-mp.log(nu / nuc), 20),
      "B", mp.nstr(nu * mp.diff(pres, nu), 20))
