/* test-moduli.c -- gn_moduli: the integrals I1, I2 of la-ragione-2016
 * (Eqs. 16, 17) by every method against mpmath references
 * (tests/hertz-ref.h, from tests/gen/gen-hertz-ref.py), and the moduli
 * (Eqs. 15, 18, 19, 27-36, 38, A17) against an independent integration over
 * the sphere with the symmetry condition solved by LAPACKE. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <lapacke.h>

#include <granum/gn_moduli.h>
#include "tap.h"

#include "hertz-ref.h"

#define NREF (sizeof hertz_ref / sizeof *hertz_ref)
#define NCHECK (sizeof hertz_check / sizeof *hertz_check)

/* Is err an honest bound on |val - exact|?  ref is the exact value rounded
 * once to double.  Where some contact is closed (b > 0 or b + c > 0) the
 * exact value is > 0; when ref is subnormal or 0 it may differ from the
 * exact value by up to DBL_TRUE_MIN/2, so there err must exceed |val - ref|
 * strictly (doubles below DBL_MIN are multiples of DBL_TRUE_MIN).  A value
 * of 0 with err = 0 for a result that underflowed is not honest. */
static int
honest(double val, double ref, double err, double b, double c)
{
  double d = fabs(val - ref);
  if (!(d <= err))
    return 0;
  if ((b > 0 || (c > 0 && b + c > 0)) && fabs(ref) < DBL_MIN)
    return d < err;
  return 1;
}

/* ulps between got and ref; ref == 0 requires got == 0 exactly */
static double
ulps0(double got, double ref)
{
  if (ref == 0)
    return got == 0 ? 0 : INFINITY;
  return tap_ulps(got, ref);
}

static void
test_auto(void)
{
  double worst = 0, worst_b = 0, worst_c = 0;
  size_t bad = 0, nonfinite = 0, dishonest = 0, badstatus = 0;
  for (size_t k = 0; k < NREF; k++) {
    double b = hertz_ref[k][0], c = hertz_ref[k][1];
    gn_result i1, i2;
    int st = gn_hertz_integrals_e(b, c, &i1, &i2);
    if (st != GN_OK)
      badstatus++;
    if (!isfinite(i1.val) || !isfinite(i2.val) || !isfinite(i1.err)
        || !isfinite(i2.err))
      nonfinite++;
    double u
        = fmax(ulps0(i1.val, hertz_ref[k][2]), ulps0(i2.val, hertz_ref[k][3]));
    if (u > worst) {
      worst = u;
      worst_b = b;
      worst_c = c;
    }
    if (u > 4) {
      bad++;
      if (bad <= 5)
        tap_diag("auto %g ulp at b=%.17g c=%.17g: I1 %.17g (ref %.17g) I2 "
                 "%.17g (ref %.17g)",
                 u, b, c, i1.val, hertz_ref[k][2], i2.val, hertz_ref[k][3]);
    }
    if (!honest(i1.val, hertz_ref[k][2], i1.err, b, c)
        || !honest(i2.val, hertz_ref[k][3], i2.err, b, c)) {
      if (dishonest < 3)
        tap_diag("auto: b=%.17g c=%.17g: I1 %.17g err %.3g, I2 %.17g err "
                 "%.3g; ref %.17g %.17g",
                 b, c, i1.val, i1.err, i2.val, i2.err, hertz_ref[k][2],
                 hertz_ref[k][3]);
      dishonest++;
    }
    /* the plain forms return the same values */
    if (gn_hertz_I1(b, c) != i1.val || gn_hertz_I2(b, c) != i2.val)
      bad++;
  }
  tap_ok(badstatus == 0, "auto: GN_OK at all %zu reference points",
         (size_t)NREF);
  tap_ok(nonfinite == 0, "auto: finite values and errors everywhere (%zu not)",
         nonfinite);
  if (LDBL_MANT_DIG >= 64)
    tap_ok(bad == 0,
           "auto: within 4 ulp of mpmath at all %zu points (worst "
           "%.2f ulp at b=%g c=%g)",
           (size_t)NREF, worst, worst_b, worst_c);
  else /* the closed forms rely on x87 extended or quad long double */
    tap_skip("long double has no extra precision here: 4 ulp not claimed");
  tap_ok(dishonest == 0, "auto: |val - ref| <= err everywhere (%zu not)",
         dishonest);
}

/* auto on the second reference set (tests/gen/gen-hertz-check.py: random
 * scales and distances next to every branch boundary, an mpmath quadrature
 * of the definitions): within 4 ulp where the reference is a normal number,
 * equal where it is 0 or subnormal, err honest, GN_OK */
static void
test_check(void)
{
  double worst = 0;
  size_t bad = 0, dishonest = 0;
  for (size_t k = 0; k < NCHECK; k++) {
    double b = hertz_check[k][0], c = hertz_check[k][1];
    gn_result i1, i2;
    int st = gn_hertz_integrals_e(b, c, &i1, &i2);
    const double v[2] = { i1.val, i2.val }, e[2] = { i1.err, i2.err };
    for (int j = 0; j < 2; j++) {
      double r = hertz_check[k][2 + j];
      double u = fabs(r) >= DBL_MIN               ? tap_ulps(v[j], r)
                 : fabs(v[j] - r) <= DBL_TRUE_MIN ? 0
                                                  : INFINITY;
      worst = fmax(worst, u);
      if (st != GN_OK || !(u <= 4)) {
        if (bad < 3)
          tap_diag("auto: b=%.17g c=%.17g I%d=%.17g ref %.17g (%g ulp)", b, c,
                   j + 1, v[j], r, u);
        bad++;
      }
      if (!honest(v[j], r, e[j], b, c))
        dishonest++;
    }
  }
  if (LDBL_MANT_DIG >= 64)
    tap_ok(bad == 0,
           "auto: GN_OK and within 4 ulp at the %zu points of "
           "gen-hertz-check.py (worst %.2f)",
           (size_t)NCHECK, worst);
  else
    tap_skip("long double has no extra precision here: 4 ulp not claimed");
  tap_ok(dishonest == 0,
         "auto: err covers the error at the %zu points of "
         "gen-hertz-check.py, underflowing ones included (%zu not)",
         (size_t)NCHECK, dishonest);
}

/* auto on the c/b sweep of the bench chart (b = 1, c = +-10^(k/4)) */
static void
test_sweep(void)
{
  double worst = 0;
  size_t n = sizeof hertz_sweep / sizeof *hertz_sweep;
  for (size_t k = 0; k < n; k++) {
    gn_result i1, i2;
    gn_hertz_integrals_e(hertz_sweep[k][0], hertz_sweep[k][1], &i1, &i2);
    worst = fmax(worst, fmax(ulps0(i1.val, hertz_sweep[k][2]),
                             ulps0(i2.val, hertz_sweep[k][3])));
  }
  if (LDBL_MANT_DIG >= 64)
    tap_ok(worst <= 4,
           "auto: within 4 ulp on the c/b sweep (%zu points, "
           "worst %.2f)",
           n, worst);
  else
    tap_skip("long double has no extra precision here: 4 ulp not claimed");
}

/* Random (b, c) over the whole double range (fixed-seed LCG): auto is
 * finite and >= 0, homogeneous of degree 1/2 bit for bit (I(4b, 4c) =
 * 2 I(b, c): every form is sqrt(b) or sqrt(c) times a function of a
 * ratio) wherever the result is a normal number, and agrees with quad. */
static double
lcg(unsigned long long *s)
{
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

static void
test_random(void)
{
  unsigned long long seed = 20161219;
  size_t bad_finite = 0, bad_homog = 0, bad_quad = 0, n = 20000, nq = 0;
  gn_hertz_workspace *ws = gn_hertz_workspace_alloc(0);
  double worst = 0;
  for (size_t k = 0; k < n; k++) {
    double b = (lcg(&seed) < 0.5 ? -1 : 1) * pow(10, 616 * lcg(&seed) - 308);
    double c = (lcg(&seed) < 0.5 ? -1 : 1) * pow(10, 616 * lcg(&seed) - 308);
    if (k % 4 == 1) /* near |c| = |b| and the boundaries */
      c = (lcg(&seed) < 0.5 ? -1 : 1) * b * (1 + 1e-3 * (lcg(&seed) - 0.5));
    gn_result i1, i2, h1, h2, q1, q2;
    gn_hertz_integrals_e(b, c, &i1, &i2);
    if (!isfinite(i1.val) || !isfinite(i2.val) || i1.val < 0 || i2.val < 0)
      bad_finite++;
    if (fabs(b) < 1e300 && fabs(c) < 1e300 && fabs(b) > 1e-290
        && fabs(c) > 1e-290) {
      gn_hertz_integrals_e(4 * b, 4 * c, &h1, &h2);
      /* (not for subnormal results, which carry fewer bits) */
      if ((h1.val != 2 * i1.val && fabs(i1.val) >= DBL_MIN)
          || (h2.val != 2 * i2.val && fabs(i2.val) >= DBL_MIN))
        bad_homog++;
    }
    if (k % 20 == 0) {
      int st = gn_hertz_integrals_method_e(b, c, GN_HERTZ_METHOD_QUAD, 1e-12,
                                           ws, &q1, &q2);
      if (st == GN_OK) {
        nq++;
        for (int j = 0; j < 2; j++) {
          double v = j ? i2.val : i1.val, q = j ? q2.val : q1.val,
                 e = j ? q2.err : q1.err;
          double d = fabs(v - q);
          worst = fmax(worst, q != 0 ? d / q : d);
          if (d > 2 * e + 1e-300)
            bad_quad++;
        }
      }
    }
  }
  gn_hertz_workspace_free(&ws);
  tap_ok(bad_finite == 0,
         "auto: finite and >= 0 at %zu random points over "
         "+-[1e-308, 1e308] (%zu not)",
         n, bad_finite);
  tap_ok(bad_homog == 0, "auto: I(4b, 4c) = 2 I(b, c) bit for bit (%zu not)",
         bad_homog);
  tap_ok(nq > 500 && bad_quad == 0,
         "auto = quad within quad's error at %zu "
         "random points (worst rel %.2g, %zu not)",
         nq, worst, bad_quad);
}

/* A method against the references where it claims GN_OK: the error
 * estimate must cover the true error, and the value must be within tol. */
static void
test_method_on(gn_hertz_method m, double tol, gn_hertz_workspace *ws,
               const double (*ref)[4], size_t nref, const char *set)
{
  size_t used = 0, dishonest = 0, off = 0, domain = 0, nfail = 0;
  double worst = 0;
  for (size_t k = 0; k < nref; k++) {
    double b = ref[k][0], c = ref[k][1];
    gn_result i1, i2;
    int st = gn_hertz_integrals_method_e(b, c, m, 1e-12, ws, &i1, &i2);
    if (st == GN_EDOM) {
      domain++;
      if (!isnan(i1.val) || !isnan(i2.err))
        off++;
      continue;
    }
    /* a failing status (GN_ELOSS, GN_EMAXITER, GN_ERANGE) still owes an
     * honest error estimate; only GN_OK rows count for the tolerance */
    if (st != GN_OK)
      nfail++;
    else
      used++;
    const double *r = ref[k] + 2;
    const double v[2] = { i1.val, i2.val }, e[2] = { i1.err, i2.err };
    for (int j = 0; j < 2; j++) {
      if (isnan(v[j]) && st != GN_OK) /* no value claimed (paper 0/0) */
        continue;
      double d = fabs(v[j] - r[j]);
      if (!honest(v[j], r[j], e[j], b, c)) {
        if (dishonest < 3)
          tap_diag("%s: b=%.17g c=%.17g I%d=%.17g ref %.17g err %.3g",
                   gn_hertz_method_name(m), b, c, j + 1, v[j], r[j], e[j]);
        dishonest++;
      }
      if (st != GN_OK)
        continue;
      double rel = r[j] != 0 ? d / fabs(r[j]) : d;
      if (rel > worst)
        worst = rel;
      if (!(rel <= tol) && tol > 0)
        off++;
    }
  }
  tap_ok(used > 0 && dishonest == 0,
         "%s (%s): err covers |val - ref| at %zu points with GN_OK and %zu "
         "with a failing status (%zu not)",
         gn_hertz_method_name(m), set, used, nfail, dishonest);
  if (tol > 0)
    tap_ok(off == 0,
           "%s (%s): relative error <= %g (worst %.3g; %zu "
           "GN_EDOM)",
           gn_hertz_method_name(m), set, tol, worst, domain);
}

static void
test_method(gn_hertz_method m, double tol, gn_hertz_workspace *ws)
{
  test_method_on(m, tol, ws, hertz_ref, NREF, "grid");
  test_method_on(m, tol, ws, hertz_check, NCHECK, "random");
}

static void
test_domains(void)
{
  gn_result i1, i2;
  tap_ok(gn_hertz_integrals_e(NAN, 1, &i1, &i2) == GN_EDOM && isnan(i1.val)
             && isnan(i2.err),
         "auto: NaN input is GN_EDOM with NaN value and error");
  tap_ok(isnan(gn_hertz_I1(1, NAN)) && isnan(gn_hertz_I2(NAN, NAN)),
         "plain forms: NaN for NaN input");
  tap_ok(gn_hertz_I1(INFINITY, 1) == INFINITY
             && gn_hertz_I2(1, INFINITY) == INFINITY
             && gn_hertz_I1(-INFINITY, 1) == 0 && gn_hertz_I2(1, -INFINITY) == 0
             && gn_hertz_I1(-INFINITY, -INFINITY) == 0
             && isnan(gn_hertz_I1(INFINITY, -INFINITY)),
         "plain forms: the limits at infinite b or c (+Inf against -Inf: NaN)");
  tap_ok(gn_hertz_integrals_method_e(1, -0.5, GN_HERTZ_METHOD_PAPER, 0, NULL,
                                     &i1, &i2)
             == GN_EDOM,
         "paper: c < 0 is outside Appendix C (GN_EDOM)");
  tap_ok(gn_hertz_integrals_method_e(-1, 2, GN_HERTZ_METHOD_PAPER, 0, NULL, &i1,
                                     &i2)
             == GN_EDOM,
         "paper: b < 0 is outside Appendix C (GN_EDOM)");
  tap_ok(gn_hertz_integrals_method_e(1, 0, GN_HERTZ_METHOD_PAPER, 0, NULL, &i1,
                                     &i2)
             == GN_EDOM,
         "paper: undefined at c = 0, the isotropic state (GN_EDOM)");
  int st = gn_hertz_integrals_method_e(1, 1e300, GN_HERTZ_METHOD_PAPER, 0, NULL,
                                       &i1, &i2);
  tap_ok(st == GN_ERANGE, "paper: c = 1e300 overflows (GN_ERANGE, got %d)", st);
  tap_ok(gn_hertz_integrals_method_e(1, 1.5, GN_HERTZ_METHOD_SERIES, 0, NULL,
                                     &i1, &i2)
             == GN_EDOM,
         "series: |c/b| >= 1 is outside its disc (GN_EDOM)");
  /* The paper's forms lose accuracy as c/b -> 0 (the reason for the other
   * methods): at c/b = 1e-12 the error exceeds 1e-6 relative, and the
   * error estimate says so. */
  st = gn_hertz_integrals_method_e(1, 1e-12, GN_HERTZ_METHOD_PAPER, 0, NULL,
                                   &i1, &i2);
  double ref2 = 2.0 / 3 * (1 + 0.3e-12); /* series: 2/3 + t/5 */
  tap_ok(st == GN_OK && fabs(i2.val - ref2) > 1e-6 && i2.err > 1e-6,
         "paper: at c/b = 1e-12 I2 is off by %.2g and err says %.2g",
         fabs(i2.val - ref2), i2.err);
  const char *names[]
      = { "auto", "paper", "closed", "series", "quad", "gauss" };
  int okp = 1;
  for (int k = 0; k < 6; k++) {
    gn_hertz_method m;
    okp &= gn_hertz_method_parse(names[k], &m) == GN_OK && (int)m == k
           && strcmp(gn_hertz_method_name(m), names[k]) == 0;
  }
  gn_hertz_method m;
  /* case-insensitive, as every enum name (HACKING, section 9) */
  okp &= gn_hertz_method_parse("Quad", &m) == GN_OK
         && m == GN_HERTZ_METHOD_QUAD;
  okp &= gn_hertz_method_parse("quadx", &m) == GN_EINVAL;
  okp &= gn_hertz_method_name((gn_hertz_method)17) == NULL;
  tap_ok(okp, "method names round-trip (Quad too); unknown names are "
              "GN_EINVAL");
  tap_ok(gn_hertz_workspace_alloc(7) == NULL,
         "an odd Gauss-Legendre order is refused");
}

/* Continuity across the branch boundaries: values on both sides of each
 * switch (nextafter) differ by no more than the function's own change. */
static void
test_continuity(void)
{
  struct {
    double b, c;
    const char *what;
  } pt[] = { { 1, 0.125, "c/b = 1/8 (series/closed)" },
             { 1, -0.125, "c/b = -1/8" },
             { 1, 0.5, "c/b = 1/2" },
             { 1, -0.5, "c/b = -1/2" },
             { 1, -1, "b + c = 0, b > 0" },
             { 1, 0, "c = 0" },
             { 0, 1, "b = 0" },
             { -0.5, 1, "(b+c)/c = 1/2" },
             { -1, 1, "b + c = 0, b < 0" } };
  for (size_t k = 0; k < sizeof pt / sizeof *pt; k++) {
    double b = pt[k].b, c = pt[k].c, worst = 0;
    gn_result a1, a2, z1, z2;
    gn_hertz_integrals_e(b, c, &z1, &z2);
    const double dirs[4][2] = { { 1, 0 }, { -1, 0 }, { 0, 1 }, { 0, -1 } };
    for (int d = 0; d < 4; d++) {
      double bb = dirs[d][0] ? nextafter(b, dirs[d][0] * INFINITY) : b;
      double cc = dirs[d][1] ? nextafter(c, dirs[d][1] * INFINITY) : c;
      gn_hertz_integrals_e(bb, cc, &a1, &a2);
      double s = fmax(fabs(z1.val), fabs(z2.val));
      /* the change of the function over one ulp of b or c is below ~1e-15
       * relative except next to b + c = 0 where I ~ (b+c)^(3/2) */
      double j = fmax(fabs(a1.val - z1.val), fabs(a2.val - z2.val));
      worst = fmax(worst, s > 0 ? j / s : j);
    }
    tap_ok(worst < 8 * DBL_EPSILON, "continuous at %s (jump %.2g relative)",
           pt[k].what, worst);
  }
}

/* ---- the moduli against an independent integration over the sphere ------
 * W(theta): the stiffness-weighted contact density per unit a; theta by GSL
 * QAGP with the truncation points as breakpoints, phi by the 16-point
 * trapezoid rule (exact for the trigonometric polynomials of degree <= 4
 * met here).  The symmetry condition eps_qij sigma_ij = 0 is solved for the
 * axial vector w of R (R_mn = eps_mkn w_k, Eq. A4) with LAPACKE_dgesv. */
static double
levi(int i, int j, int k)
{
  return (double)((i - j) * (j - k) * (k - i)) / 2.0;
}

typedef struct {
  int hertz;
  double b, c, eps, khat, delta0;
  double e4, e6; /* higher Legendre terms (imole-2014 Eq. 25); eps = e2 */
} wspec;

static double
weight(const wspec *w, double th)
{
  double x = cos(th), x2 = x * x;
  /* imole-2014 Eq. 25 as printed; e4 = e6 = 0 gives Eq. 21 of la-ragione */
  double rho = 1 + w->eps * (3 * x2 - 1) + w->e4 * (35 * x2 * x2 - 30 * x2 + 3)
               + w->e6 * (231 * x2 * x2 * x2 - 315 * x2 * x2 + 105 * x2 - 5);
  if (w->hertz) {
    double v = w->b + w->c * x2;
    return w->khat / (4 * M_PI) * rho * (v > 0 ? sqrt(v) : 0);
  }
  return w->khat / (4 * M_PI) * sqrt(w->delta0) * rho;
}

struct comp {
  const wspec *w;
  int idx[4], n; /* product of n unit-vector components */
};

static double
theta_integrand(double th, void *p)
{
  const struct comp *cp = p;
  double s = 0;
  const int nphi = 16;
  for (int k = 0; k < nphi; k++) {
    double ph = 2 * M_PI * k / nphi;
    double d[3] = { sin(th) * cos(ph), sin(th) * sin(ph), cos(th) };
    double v = 1;
    for (int j = 0; j < cp->n; j++)
      v *= d[cp->idx[j]];
    s += v;
  }
  return weight(cp->w, th) * s * (2 * M_PI / nphi) * sin(th);
}

static double
sphere(const wspec *w, int n, const int *idx, gsl_integration_workspace *ws)
{
  struct comp cp = { w, { 0, 0, 0, 0 }, n };
  for (int j = 0; j < n; j++)
    cp.idx[j] = idx[j];
  gsl_function F = { theta_integrand, &cp };
  double pts[4];
  size_t np = 0;
  pts[np++] = 0;
  if (w->hertz && w->c != 0 && -w->b / w->c > 0 && -w->b / w->c < 1) {
    double th = acos(sqrt(-w->b / w->c));
    pts[np++] = th;
    pts[np++] = M_PI - th;
  }
  pts[np++] = M_PI;
  double v, e;
  int s = gsl_integration_qagp(&F, pts, np, 1e-14, 1e-13, 1000, ws, &v, &e);
  if (s) { /* no reference: NaN makes every comparison with it fail */
    tap_diag("qagp status %d", s);
    return NAN;
  }
  return v;
}

/* The full stiffness per unit a by sphere integration: sigma = (D + R) M +
 * (ratio - 1) P : D.  Returns R for D = sym(e_s e_t) in Rst[s][t]. */
static void
sphere_tensor(const wspec *w, double ratio, double C[3][3][3][3],
              double Rst[3][3][3][3])
{
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
  double M[3][3], P[3][3][3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      int ij[2] = { i, j };
      M[i][j] = sphere(w, 2, ij, ws);
      for (int s = 0; s < 3; s++)
        for (int t = 0; t < 3; t++) {
          int id[4] = { i, j, s, t };
          P[i][j][s][t] = sphere(w, 4, id, ws);
        }
    }
  gsl_integration_workspace_free(ws);
  for (int s = 0; s < 3; s++)
    for (int t = 0; t < 3; t++) {
      double D[3][3] = { { 0 } };
      D[s][t] += 0.5;
      D[t][s] += 0.5;
      /* eps_qij (D + R)_in M_nj = 0 with R_in = eps_ikn w_k:
       * sum_k [eps_qij eps_ikn M_nj] w_k = -eps_qij D_in M_nj */
      double L[9], rhs[3];
      for (int q = 0; q < 3; q++) {
        rhs[q] = 0;
        for (int k = 0; k < 3; k++)
          L[q * 3 + k] = 0;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) {
            double e = levi(q, i, j);
            if (e == 0)
              continue;
            for (int n = 0; n < 3; n++) {
              rhs[q] -= e * D[i][n] * M[n][j];
              for (int k = 0; k < 3; k++)
                L[q * 3 + k] += e * levi(i, k, n) * M[n][j];
            }
          }
      }
      lapack_int piv[3];
      lapack_int info
          = LAPACKE_dgesv(LAPACK_ROW_MAJOR, 3, 1, L, 3, piv, rhs, 1);
      if (info != 0) { /* singular: no reference (NaN fails the tests) */
        tap_diag("dgesv info %d", (int)info);
        rhs[0] = rhs[1] = rhs[2] = NAN;
      }
      double R[3][3];
      for (int m = 0; m < 3; m++)
        for (int n = 0; n < 3; n++) {
          R[m][n] = 0;
          for (int k = 0; k < 3; k++)
            R[m][n] += levi(m, k, n) * rhs[k];
          Rst[m][n][s][t] = R[m][n];
        }
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          double v = 0;
          for (int n = 0; n < 3; n++)
            v += (D[i][n] + R[i][n]) * M[n][j];
          for (int m = 0; m < 3; m++)
            for (int n = 0; n < 3; n++)
              v += (ratio - 1) * P[i][j][m][n] * D[m][n];
          C[i][j][s][t] = v;
        }
    }
}

/* (NaN, e.g. a failed reference, propagates: fmax would drop it) */
static double
maxabs4(double A[3][3][3][3])
{
  double m = 0;
  for (int i = 0; i < 81; i++) {
    double v = fabs((&A[0][0][0][0])[i]);
    if (isnan(v))
      return NAN;
    m = fmax(m, v);
  }
  return m;
}

static double
maxdiff4(double A[3][3][3][3], double B[3][3][3][3])
{
  double m = 0;
  for (int i = 0; i < 81; i++) {
    double d = fabs((&A[0][0][0][0])[i] - (&B[0][0][0][0])[i]);
    if (isnan(d))
      return NAN;
    m = fmax(m, d);
  }
  return m;
}

/* largest violation of the minor and major symmetries */
static double
asym4(double C[3][3][3][3])
{
  double m = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int s = 0; s < 3; s++)
        for (int t = 0; t < 3; t++) {
          m = fmax(m, fabs(C[i][j][s][t] - C[j][i][s][t]));
          m = fmax(m, fabs(C[i][j][s][t] - C[i][j][t][s]));
          m = fmax(m, fabs(C[i][j][s][t] - C[s][t][i][j]));
        }
  return m;
}

/* Eq. (15) typed from the paper, per unit a, with I1, I2 given */
static void
eq15(double I1, double I2, double k, double A[3][3][3][3])
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int s = 0; s < 3; s++)
        for (int t = 0; t < 3; t++) {
          double d[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } },
                 h[3] = { 0, 0, 1 };
          A[i][j][s][t]
              = k / 8 * (d[i][s] * d[t][j] + d[i][t] * d[s][j]) * I1
                + k / 4 * (2 * I2 - I1) * (2 * I2 - I1) / (2 * I2 + I1) * h[t]
                      * h[i] * h[s] * h[j]
                - k / 8 * I1 * (I1 - 2 * I2) / (2 * I2 + I1)
                      * (d[i][s] * h[t] * h[j] + d[i][t] * h[s] * h[j]
                         + d[j][s] * h[t] * h[i] + d[j][t] * h[s] * h[i]);
        }
}

static void
test_tensors(void)
{
  static const struct {
    int hertz;
    double b, c, eps;
    const char *what;
  } cases[]
      = { { 1, 1, 0.5, 0, "Hertz b=1 c=0.5" },
          { 1, 1, 3, 0, "Hertz b=1 c=3" },
          { 1, 1, -0.7, 0, "Hertz b=1 c=-0.7" },
          { 1, 1, -2, 0, "Hertz b=1 c=-2 (contacts open beyond cos^2=1/2)" },
          { 1, -0.3, 1, 0, "Hertz b=-0.3 c=1 (lateral contacts open)" },
          { 1, 1 - 0.8 * 0.36 - 1.2, 3.6, 0, "Hertz Eq. 32 path g=0.6 (b<0)" },
          { 0, 0, 0, 0.1, "linear eps=0.1" },
          { 0, 0, 0, 0.6, "linear eps=0.6" },
          { 0, 0, 0, -0.3, "linear eps=-0.3" } };
  const double khat = 5.5, delta0 = 0.02;
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    wspec w = { cases[k].hertz, cases[k].b, cases[k].c, cases[k].eps,
                khat,           delta0,     0,          0 };
    gn_moduli_state st;
    if (w.hertz)
      gn_moduli_hertz_state(w.b, w.c, khat, &st);
    else
      gn_moduli_linear_state(w.eps, khat, delta0, &st);
    double C[3][3][3][3], S[3][3][3][3], R[3][3][3][3], Q[3][3][3][3];
    gn_moduli_tensor(&st, C);
    sphere_tensor(&w, 1.0, S, R);
    double sc = maxabs4(S);
    tap_ok(maxdiff4(C, S) <= 1e-12 * sc,
           "%s: tensor (Eq. 15 / exact Eq. 28) = sphere integration "
           "(%.2g relative)",
           cases[k].what, maxdiff4(C, S) / sc);
    tap_ok(asym4(C) <= 4 * DBL_EPSILON * sc, "%s: major and minor symmetries",
           cases[k].what);
    gn_moduli_rotation(&st, Q);
    double rd = 0;
    for (int s = 0; s < 3; s++)
      for (int t = 0; t < 3; t++)
        for (int m = 0; m < 3; m++)
          for (int n = 0; n < 3; n++) {
            /* R = Q D with D = sym(e_s e_t) */
            double v = 0.5 * (Q[m][n][s][t] + Q[m][n][t][s]);
            rd = isnan(v - R[m][n][s][t]) ? INFINITY
                                          : fmax(rd, fabs(v - R[m][n][s][t]));
          }
    tap_ok(rd <= 1e-12,
           "%s: R = Q D (A17 / Eq. 27) matches the solved "
           "symmetry condition (%.2g)",
           cases[k].what, rd);
    tap_near(gn_moduli_c1212(&st), S[0][1][0][1], 1e-12, 0,
             "C1212 (Eq. 18 / 29) = sphere");
    tap_near(gn_moduli_c1313(&st), S[0][2][0][2], 1e-12, 0,
             "C1313 (Eq. 19 / exact 30) = sphere");
    if (w.hertz) {
      gn_result i1, i2;
      gn_hertz_integrals_e(w.b, w.c, &i1, &i2);
      double A[3][3][3][3];
      eq15(i1.val, i2.val, khat, A);
      tap_ok(maxdiff4(A, C) <= 8 * DBL_EPSILON * sc,
             "%s: gn_moduli_tensor is Eq. (15) as printed", cases[k].what);
    }
    /* K_N != K_T: nu = 0.2, K_N/K_T = 9/8 (Eqs. 6, 7) */
    gn_moduli_stiffness_spec sp
        = { w.hertz ? GN_MODULI_MODEL_HERTZ : GN_MODULI_MODEL_LINEAR,
            w.b,
            w.c,
            w.eps,
            delta0,
            khat,
            gn_moduli_kn_kt(0.2) };
    double F[3][3][3][3];
    int stt = gn_moduli_full_tensor(&sp, F);
    sphere_tensor(&w, 9.0 / 8.0, S, R);
    tap_ok(stt == GN_OK && maxdiff4(F, S) <= 1e-12 * maxabs4(S)
               && asym4(F) <= 4 * DBL_EPSILON * maxabs4(S),
           "%s: full stiffness K_N/K_T = 9/8 = sphere (%.2g), symmetric",
           cases[k].what, maxdiff4(F, S) / maxabs4(S));
  }
  tap_near(gn_moduli_kn_kt(0.2), 9.0 / 8.0, 2 * DBL_EPSILON, 0,
           "K_N/K_T = 9/8 at nu = 0.2 (PAPER-NOTES)");
  tap_ok(isnan(gn_moduli_kn_kt(1)), "K_N/K_T undefined at nu = 1");
}

/* the general engine: Legendre density (e2, e4, e6) times a linear or
 * Hertz stiffness, K_N != K_T, against the sphere integration */
static void
test_general(void)
{
  static const struct {
    int hertz;
    double b, c, e2, e4, e6, ratio;
    const char *what;
  } cases[] = {
    { 1, 1, 0.8, 0.1, -0.02, 0.01, 9.0 / 8, "Hertz + P6 density, K_N/K_T=9/8" },
    { 1, -0.3, 1, 0.15, 0, 0, 9.0 / 8,
      "Hertz b<0 + eps2=0.15 (both anisotropies)" },
    { 1, 1, -2, 0.05, 0.03, 0, 1, "Hertz b+c<0 + P4 density, K_N=K_T" },
    { 0, 0, 0, 0.1, -0.03, 0.02, 9.0 / 8, "linear + P6 density, K_N/K_T=9/8" },
    { 0, 0, 0, -0.2, 0.05, 0, 1.3, "linear + P4 density, K_N/K_T=1.3" }
  };
  const double khat = 4.5, delta0 = 0.003;
  for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
    wspec w = { cases[k].hertz, cases[k].b, cases[k].c,  cases[k].e2,
                khat,           delta0,     cases[k].e4, cases[k].e6 };
    gn_moduli_general g
        = { cases[k].e2,   cases[k].e4, cases[k].e6, cases[k].hertz ? 0.5 : 0.0,
            cases[k].b,    cases[k].c,  delta0,      khat,
            cases[k].ratio };
    double C[3][3][3][3], S[3][3][3][3], R[3][3][3][3], Q[3][3][3][3];
    gn_moduli_state st;
    int s = gn_moduli_general_tensor(&g, C, &st);
    sphere_tensor(&w, cases[k].ratio, S, R);
    double sc = maxabs4(S);
    tap_ok(s == GN_OK && maxdiff4(C, S) <= 1e-12 * sc
               && asym4(C) <= 4 * DBL_EPSILON * sc,
           "general: %s = sphere integration (%.2g), symmetric", cases[k].what,
           maxdiff4(C, S) / sc);
    gn_moduli_rotation(&st, Q);
    double rd = 0;
    for (int a = 0; a < 3; a++)
      for (int t = 0; t < 3; t++)
        for (int m = 0; m < 3; m++)
          for (int n = 0; n < 3; n++)
            rd = isnan(R[m][n][a][t])
                     ? INFINITY
                     : fmax(rd, fabs(0.5 * (Q[m][n][a][t] + Q[m][n][t][a])
                                     - R[m][n][a][t]));
    tap_ok(rd <= 1e-12, "general: %s: R = Q D (%.2g)", cases[k].what, rd);
  }
  /* the engine reduces to the paper's linear model (Eq. 21 is e2 = eps) */
  gn_moduli_general g = { 0.12, 0, 0, 0, 0, 0, 0.01, 6, 1 };
  gn_moduli_state a, b;
  double C[3][3][3][3];
  gn_moduli_general_tensor(&g, C, &a);
  gn_moduli_linear_state(0.12, 6, 0.01, &b);
  tap_ok(fabs(a.alpha - b.alpha) <= 4 * DBL_EPSILON * b.alpha
             && fabs(a.beta - b.beta) <= 8 * DBL_EPSILON * fabs(b.beta),
         "general with e2 = eps, exponent 0 is the linear state of Eq. 38");
  g.e2 = -0.8; /* 1 - 0.8 (3x^2 - 1) < 0 at the poles */
  tap_ok(gn_moduli_general_tensor(&g, C, NULL) == GN_EDOM,
         "a density negative somewhere is GN_EDOM");
  g.e2 = 0;
  g.e6 = 0.3; /* 1 + 0.3 Y6 reaches -0.99 at x^2 ~ 0.23 */
  tap_ok(gn_moduli_general_tensor(&g, C, NULL) == GN_EDOM,
         "e6 = 0.3 makes the density negative (GN_EDOM)");
  g.e6 = 0;
  g.exponent = 1;
  tap_ok(gn_moduli_general_tensor(&g, C, NULL) == GN_EINVAL,
         "exponent 1 is GN_EINVAL");
}

static void
test_isotropic(void)
{
  /* Eq. (31): at c = 0 (Hertz) and eps = 0 (linear) every shear modulus is
   * G = a k0 sqrt(Delta0)/6 */
  const double d0[] = { 1e-4, 0.01, 1, 37 };
  double worst = 0;
  for (int k = 0; k < 4; k++) {
    double G = gn_moduli_g_iso(6, d0[k]);
    gn_moduli_state h, l;
    gn_moduli_hertz_state(d0[k], 0, 6, &h);
    gn_moduli_linear_state(0, 6, d0[k], &l);
    double v[4] = { gn_moduli_c1212(&h), gn_moduli_c1313(&h),
                    gn_moduli_c1212(&l), gn_moduli_c1313(&l) };
    for (int j = 0; j < 4; j++)
      worst = fmax(worst, tap_ulps(v[j], G));
    gn_result a12, a13;
    gn_moduli_hertz_normalised(d0[k], 0, d0[k], 1, &a12, &a13);
    worst = fmax(worst, fmax(tap_ulps(a12.val, 1), tap_ulps(a13.val, 1)));
  }
  tap_ok(worst <= 4,
         "isotropic limit: A1212 = A1313 = B1212 = B1313 = G "
         "(Eq. 31) and A/G = 1 within %.1f ulp (<= 4)",
         worst);
  double b12, b13;
  gn_moduli_linear_normalised(0, 1, 0, &b12, &b13);
  tap_ok(b12 == 1 && b13 == 1, "B/G = 1 at eps = 0 (Eqs. 35, 36)");
}

static void
test_linear(void)
{
  /* Fig. 3, 4 and the text: at eps = 0.15, F^D = 0.06 */
  double f11, f33, fd, b12, b13, x12, x13;
  gn_moduli_fabric(0.15, &f11, &f33, &fd);
  tap_near(fd, 0.06, 4 * DBL_EPSILON, 0,
           "F^D = 0.06 at eps = 0.15 (text "
           "below Fig. 4)");
  tap_near(2 * f11 + f33, 1, 4 * DBL_EPSILON, 0, "tr F = 1 (Eq. 38)");
  gn_moduli_linear_normalised(0.15, 1, 0, &b12, &b13);
  tap_near(b12, 0.94, 4 * DBL_EPSILON, 0,
           "B1212/G = 0.94 at eps = 0.15 "
           "(Eq. 35)");
  tap_near(b13, 1.03, 4 * DBL_EPSILON, 0,
           "B1313/G = 1.03 at eps = 0.15 "
           "(Eq. 36)");
  /* exact vs first order: B1313 - Eq. 30 = -9 e^2 k sqrt(D0)/(30 (5+e)) */
  int ok = 1;
  for (double e = 0.01; e <= 0.6; e *= 2) {
    gn_moduli_linear_normalised(e, 1, 1, &x12, &x13);
    gn_moduli_linear_normalised(e, 1, 0, &b12, &b13);
    ok &= fabs((x13 - b13) - (-9 * e * e / (5 * (5 + e)))) < 1e-15;
    ok &= x12 == b12;
    gn_moduli_state st;
    gn_moduli_linear_state(e, 1, 1, &st);
    double B28[3][3][3][3], C[3][3][3][3];
    gn_moduli_linear_tensor_eq28(e, 1, 1, B28);
    gn_moduli_tensor(&st, C);
    /* Eq. 28 differs from the exact tensor only in the 13 shear terms */
    ok &= fabs(B28[0][0][0][0] - C[0][0][0][0]) < 1e-15;
    ok &= fabs(B28[2][2][2][2] - C[2][2][2][2]) < 1e-15;
    ok &= fabs(B28[0][1][0][1] - C[0][1][0][1]) < 1e-15;
    ok &= fabs(B28[0][2][0][2] - C[0][2][0][2] - 9 * e * e / (30 * (5 + e)))
          < 1e-15;
  }
  tap_ok(ok, "linear: Eq. 28-30 are the first order of the exact tensor; "
             "the 1313 difference is 9 e^2/(30 (5 + e))");
  /* fabric and density by sphere integration (linear weight, k = D0 = 1) */
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
  wspec w = { 0, 0, 0, 0.37, 1, 1, 0, 0 };
  int i00[2] = { 0, 0 }, i22[2] = { 2, 2 };
  gn_moduli_fabric(0.37, &f11, &f33, &fd);
  tap_near(sphere(&w, 2, i00, ws), f11, 1e-13, 0, "F11 (Eq. 38) = sphere");
  tap_near(sphere(&w, 2, i22, ws), f33, 1e-13, 0, "F33 (Eq. 38) = sphere");
  tap_near(sphere(&w, 0, i00, ws), 1, 1e-13, 0,
           "the density of Eq. 21 / k integrates to 1");
  gsl_integration_workspace_free(ws);
  tap_near(gn_moduli_density(0.37, 0) / gn_moduli_density(0.37, M_PI / 2),
           (1 + 2 * 0.37) / (1 - 0.37), 4 * DBL_EPSILON, 0,
           "f(0)/f(pi/2) = (1 + 2 eps)/(1 - eps)");
}

static void
test_path(void)
{
  /* Eqs. 33, 34 on the Eq. 32 path against the mpmath rows of the path
   * (hertz-ref.h, Delta0 = 1) */
  double worst = 0;
  size_t n = 0;
  for (size_t k = 0; k < NREF; k++) {
    double b = hertz_ref[k][0], c = hertz_ref[k][1];
    if (c < 0 || fabs(b - (1 - 0.8 * (c / 6) * (c / 6) - 2 * (c / 6))) > 0
        || c > 6.0000001 || b > 1 || b < -2)
      continue;
    double I1 = hertz_ref[k][2], I2 = hertz_ref[k][3];
    gn_result a12, a13;
    gn_moduli_hertz_normalised(b, c, 1, 1, &a12, &a13);
    worst = fmax(worst, fabs(a12.val - 0.75 * I1) / (0.75 * I1));
    worst = fmax(worst, fabs(a13.val - 3 * I1 * I2 / (2 * I2 + I1))
                            / (3 * I1 * I2 / (2 * I2 + I1)));
    n++;
  }
  tap_ok(n >= 90 && worst < 8 * DBL_EPSILON,
         "Eqs. 33, 34 on the Eq. 32 path at %zu mpmath points, worst %.2g", n,
         worst);
  /* through the point where lateral contacts open (b = 0 at g = 0.427):
   * finite, and continuous: no jump larger than the slope allows */
  double prev12 = 1, prev13 = 1, maxjump = 0;
  int finite = 1;
  for (int k = 0; k <= 20000; k++) {
    double g = k * 1e-4, d, b, c;
    gn_moduli_path_eq32(g, 1, &d, &b, &c);
    gn_result a12, a13;
    gn_moduli_hertz_normalised(b, c, 1, 1, &a12, &a13);
    finite
        &= isfinite(a12.val) && isfinite(a13.val) && a12.val > 0 && a13.val > 0;
    if (k)
      maxjump
          = fmax(maxjump, fmax(fabs(a12.val - prev12), fabs(a13.val - prev13)));
    prev12 = a12.val;
    prev13 = a13.val;
  }
  tap_ok(finite, "Hertz moduli finite and positive for g in [0, 2]");
  /* the slope is bounded except for a logarithm at b = 0 (I ~ b log|b|
   * terms), so a step of 1e-4 changes the moduli by well under 1e-3 */
  tap_ok(maxjump < 1e-3,
         "continuous along the path (largest step change "
         "%.2g for a step of 1e-4)",
         maxjump);
  /* across b = 0 itself (g0 = (sqrt(7.2) - 2)/1.6): the jump over
   * [g0 - h, g0 + h] shrinks like h log(1/h) */
  double g0 = (sqrt(7.2) - 2) / 1.6, prevj = INFINITY;
  int shrinks = 1;
  for (double h = 1e-3; h >= 1e-11; h *= 0.01) {
    double v[2][2];
    for (int sgn = 0; sgn < 2; sgn++) {
      double dd, bb, cc;
      gn_moduli_path_eq32(g0 + (sgn ? h : -h), 1, &dd, &bb, &cc);
      gn_result a12, a13;
      gn_moduli_hertz_normalised(bb, cc, 1, 1, &a12, &a13);
      v[sgn][0] = a12.val;
      v[sgn][1] = a13.val;
    }
    double j = fmax(fabs(v[1][0] - v[0][0]), fabs(v[1][1] - v[0][1]));
    shrinks &= j < 10 * h * log(1 / h) && j < prevj;
    prevj = j;
  }
  tap_ok(shrinks, "continuous across b = 0 (lateral contacts opening): "
                  "jump over 2h below 10 h log(1/h) for h = 1e-3 ... 1e-11");
  double d, b, c;
  gn_moduli_path_eq32(0.427, 1, &d, &b, &c);
  double b2;
  gn_moduli_path_eq32(0.428, 1, &d, &b2, &c);
  tap_ok(b > 0 && b2 < 0, "b changes sign between g = 0.427 and 0.428 "
                          "(PAPER-NOTES: before 0.45)");
}

int
main(void)
{
  gsl_set_error_handler_off();
  test_auto();
  test_check();
  test_sweep();
  test_random();
  gn_hertz_workspace *ws = gn_hertz_workspace_alloc(0);
  test_method(GN_HERTZ_METHOD_CLOSED, LDBL_MANT_DIG >= 64 ? 4 * DBL_EPSILON : 0,
              NULL);
  test_method(GN_HERTZ_METHOD_QUAD, 1e-11, ws);
  test_method(GN_HERTZ_METHOD_SERIES, 1e-14, NULL);
  test_method(GN_HERTZ_METHOD_PAPER, 0, NULL);
  test_method(GN_HERTZ_METHOD_GAUSS, 0, ws);
  gn_hertz_workspace_free(&ws);
  tap_ok(ws == NULL, "workspace free sets the pointer to NULL");
  test_domains();
  test_continuity();
  test_tensors();
  test_general();
  test_isotropic();
  test_linear();
  test_path();
  return tap_done();
}
