/* poly.c -- size distributions, moments, g3 and C (see gn_poly.h).
 *
 * Derivations (checked with mpmath, tests/gen/poly-ref.py):
 *
 * 1. Omega without cancellation.  With R = <r>, s = R/(r+R) (the sine of
 *    the half-angle of the cone a neighbour of radius R subtends) and
 *    c = sqrt(1 - s^2) = sqrt(r(r+2R))/(r+R),
 *      Omega = 2 pi (1 - c) = 2 pi s^2/(1 + c)
 *            = 2 pi R^2 / ((r+R)(r + R + sqrt(r(r+2R)))),
 *    a quotient of positive terms: no cancellation as r -> infinity, where
 *    the slides' form 1 - c loses every digit.  We work with
 *      h(u) = 4 pi/Omega = 2 (1+u)(1 + u + sqrt(u(u+2))),   u = r/R,
 *    so that C(r) = cs h(r/R), C = cs <h>, g3 = <u^3 h>/(<u^3> <h>).
 *
 * 2. Eq. 8 is the second-order Taylor expansion of h(u)/h(1) about u = 1.
 *    With a(x) = Omega/(4 pi) at u = 1 + x, a = (1 - c)/2, s = 1/(2+x):
 *      a'  = -s^3/(2c),  a'' = (3 s^4/c + s^6/c^3)/2;
 *    at x = 0 (s = 1/2, c = sqrt(3)/2): a2 = (1 - sqrt(3)/2)/2,
 *    a' = -1/(8 sqrt 3), a'' = 5 sqrt(3)/72.  Then a2/a(x) = 1 + B2 x +
 *    C2 x^2 + O(x^3) with
 *      B2 = -a'/a2 = sqrt(3)/(24 a2) = 1/2 + 1/sqrt(3) = 1.0773502691896...
 *      C2 = B2^2 - a''/(2 a2) = B2 (B2 - 5/6) = (3 + sqrt 3)/18 = 0.26289...
 *    which is what the slides write ("B2 = sqrt(3)/24 a2" means
 *    sqrt(3)/(24 a2), PAPER-NOTES).  Putting 1 + B2 x + C2 x^2 into
 *    g3 = <u^3 h>/(<u^3><h>) and using <x> = 0 gives Eq. 8 term by term:
 *    numerator (1 - B2 + C2) + (B2 - 2 C2) <r^4>/(R <r^3>) + C2 <r^5>/(R^2
 *    <r^3>), denominator 1 + C2 <x^2> = 1 + C2 (<r^2>/R^2 - 1).
 *
 * 3. Moments of f ~ r^k on [rmin, rmin w], t = ln w:
 *      int_rmin^rmax r^(m-1) dr = rmin^m t phi(m t),  phi(x) = expm1(x)/x,
 *    so <r^n> = rmin^n phi((n+k+1)t)/phi((k+1)t) and rmin = <r>
 *    phi((k+1)t)/phi((k+2)t) (for k = 0: 2<r>/(w+1), Eq. 7).  phi is
 *    evaluated to a few ulps for every x (expm1), so there is no
 *    cancellation as w -> 1, unlike (w^(n+1) - 1)/(w - 1); for large t the
 *    same quotient is taken in logarithms.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <granum/gn_poly.h>
#include "core/gsl_impl.h"

#define EPS DBL_EPSILON
#define QUAD_LIMIT 1000 /* subintervals of the QAGS/QAGI workspace */

static int
fail(gn_result *r, int status)
{
  if (r) {
    r->val = NAN;
    r->err = NAN;
  }
  return status;
}

/* ---- small numerics ---------------------------------------------------- */

/* phi(x) = expm1(x)/x, phi(0) = 1; a few ulps for every finite x. */
static double
phi(double x)
{
  return x == 0.0 ? 1.0 : expm1(x) / x;
}

/* ln phi(x) without overflow (for |x| large). */
static double
ln_phi(double x)
{
  if (x > 1.0)
    return x + log1p(-exp(-x)) - log(x);
  if (x < -1.0)
    return log(-expm1(x)) - log(-x);
  return log(phi(x));
}

/* phi(a)/phi(b) for any finite a, b. */
static double
phi_ratio(double a, double b)
{
  if (fabs(a) < 700.0 && fabs(b) < 700.0)
    return phi(a) / phi(b);
  return exp(ln_phi(a) - ln_phi(b));
}

/* psi(x) = d ln phi(x)/dx = 1/(1 - e^-x) - 1/x, in (0, 1), psi(0) = 1/2;
 * only used for error estimates (a rough value suffices). */
static double
psi(double x)
{
  if (fabs(x) < 1e-4)
    return 0.5 + x / 12.0;
  if (x > 700.0)
    return 1.0 - 1.0 / x;
  return -1.0 / expm1(-x) - 1.0 / x;
}

/* Neumaier's compensated sum: error ~ 2 eps sum|x_i| independent of n. */
typedef struct {
  double s, c, abs;
} ksum;

static void
ksum_add(ksum *k, double x)
{
  double t = k->s + x;
  if (fabs(k->s) >= fabs(x))
    k->c += (k->s - t) + x;
  else
    k->c += (x - t) + k->s;
  k->s = t;
  k->abs += fabs(x);
}

static double
ksum_val(const ksum *k)
{
  return k->s + k->c;
}

/* h(u) = 4 pi/Omega(u R) = 2 (1+u)(1 + u + sqrt(u(u+2))), u >= 0. */
static double
h_of_u(double u)
{
  return 2.0 * (1.0 + u) * (1.0 + u + sqrt(u * (u + 2.0)));
}

/* ln h(u) from ln u, without overflow for huge u. */
static double
ln_h_of_lnu(double lnu)
{
  if (lnu <= 0.0) {
    double u = exp(lnu);
    return log(h_of_u(u));
  }
  double iu = exp(-lnu); /* 1/u <= 1 */
  return M_LN2 + 2.0 * lnu + log1p(iu) + log(1.0 + iu + sqrt(1.0 + 2.0 * iu));
}

/* ---- constructors ------------------------------------------------------- */

int
gn_poly_power(gn_poly_dist *d, double k, double mean, double w)
{
  if (!d)
    return GN_EINVAL;
  if (!isfinite(k) || !(mean > 0) || !isfinite(mean) || !(w >= 1.0))
    return GN_EDOM;
  gn_poly_dist p = { 0 };
  p.kind = GN_POLY_KIND_POWER;
  p.mean = mean;
  p.k = k;
  p.w = w;
  if (isinf(w)) {
    /* rmin = 0; f = (k+1) r^k / rmax^(k+1) needs k > -1 */
    if (!(k > -1.0))
      return GN_EDOM;
    p.rmin = 0.0;
    p.rmax = mean * (k + 2.0) / (k + 1.0);
  } else {
    /* <r> = rmin phi((k+2)t)/phi((k+1)t) = rmax phi(-(k+2)t)/phi(-(k+1)t);
     * the form with arguments <= 0 cannot overflow */
    double t = log1p(w - 1.0);
    if (k >= -1.0) {
      p.rmax = mean * phi_ratio(-(k + 1.0) * t, -(k + 2.0) * t);
      p.rmin = p.rmax / w;
    } else {
      p.rmin = mean * phi_ratio((k + 1.0) * t, (k + 2.0) * t);
      p.rmax = p.rmin * w;
    }
    if (!(p.rmin > 0) || !isfinite(p.rmax))
      return GN_EDOM;
  }
  *d = p;
  return GN_OK;
}

int
gn_poly_uniform(gn_poly_dist *d, double mean, double w)
{
  return gn_poly_power(d, 0.0, mean, w);
}

int
gn_poly_surface(gn_poly_dist *d, double mean, double w)
{
  return gn_poly_power(d, 1.0, mean, w);
}

int
gn_poly_volume(gn_poly_dist *d, double mean, double w)
{
  return gn_poly_power(d, 2.0, mean, w);
}

int
gn_poly_lognormal(gn_poly_dist *d, double mean, double sigma)
{
  if (!d)
    return GN_EINVAL;
  if (!(mean > 0) || !isfinite(mean) || !(sigma >= 0) || !isfinite(sigma))
    return GN_EDOM;
  gn_poly_dist p = { 0 };
  p.kind = GN_POLY_KIND_LOGNORMAL;
  p.mean = mean;
  p.sigma = sigma;
  *d = p;
  return GN_OK;
}

int
gn_poly_discrete(gn_poly_dist *d, size_t n, const double *radius,
                 const double *weight)
{
  if (!d || n == 0 || !radius)
    return GN_EINVAL;
  ksum W = { 0, 0, 0 }, M = { 0, 0, 0 };
  for (size_t i = 0; i < n; i++) {
    double x = weight ? weight[i] : 1.0;
    if (!(radius[i] > 0) || !isfinite(radius[i]) || !(x >= 0) || !isfinite(x))
      return GN_EDOM;
    ksum_add(&W, x);
    ksum_add(&M, x * radius[i]);
  }
  double wsum = ksum_val(&W);
  if (!(wsum > 0) || !isfinite(wsum))
    return GN_EDOM;
  gn_poly_dist p = { 0 };
  p.kind = GN_POLY_KIND_DISCRETE;
  p.n = n;
  p.radius = radius;
  p.weight = weight;
  p.wsum = wsum;
  p.mean = ksum_val(&M) / wsum;
  if (!(p.mean > 0) || !isfinite(p.mean))
    return GN_EDOM;
  *d = p;
  return GN_OK;
}

static int
valid(const gn_poly_dist *d)
{
  if (!d)
    return 0;
  switch (d->kind) {
  case GN_POLY_KIND_POWER:
    return d->mean > 0 && d->w >= 1.0 && isfinite(d->k);
  case GN_POLY_KIND_LOGNORMAL:
    return d->mean > 0 && d->sigma >= 0;
  case GN_POLY_KIND_DISCRETE:
    return d->n > 0 && d->radius && d->wsum > 0 && d->mean > 0;
  default:
    return 0;
  }
}

/* ---- moments ------------------------------------------------------------ */

static int
moment_power(const gn_poly_dist *d, double n, gn_result *r)
{
  double k = d->k;
  if (isinf(d->w)) {
    /* <r^n> = (k+1)/(n+k+1) rmax^n, finite when n + k + 1 > 0 */
    if (!(n + k + 1.0 > 0))
      return fail(r, GN_EDOM);
    double v = (k + 1.0) / (n + k + 1.0) * pow(d->rmax, n);
    if (!isfinite(v))
      return fail(r, GN_ERANGE);
    r->val = v;
    r->err = (4.0 + 2.0 * fabs(n)) * EPS * fabs(v);
    return GN_OK;
  }
  /* <r^n> = rmin^n phi(m t)/phi(b t) = rmax^n phi(-m t)/phi(-b t),
   * m = n+k+1, b = k+1: take the form whose phi arguments are <= 0 when
   * they agree in sign (no overflow), else either and logarithms when it
   * overflows. */
  double t = log1p(d->w - 1.0);
  double m = n + k + 1.0, b = k + 1.0;
  double base = d->rmax, sgn = -1.0;
  if (m < 0 && b < 0) {
    base = d->rmin;
    sgn = 1.0;
  }
  double a1 = sgn * m * t, a2 = sgn * b * t;
  double v = NAN;
  if (fabs(a1) < 700.0 && fabs(a2) < 700.0)
    v = pow(base, n) * (phi(a1) / phi(a2));
  /* Relative error: the base carries ~5 eps (two phi's, a quotient, mean),
   * pow multiplies that by |n|; the phi quotient ~5 eps; the rounding of
   * t (eps t) moves ln<r^n> by S eps t with the sensitivity
   *   S = d ln<r^n>/dt = n (b psi(bt) - (b+1) psi((b+1)t)) + m psi(mt)
   *       - b psi(bt),
   * (|S| <= |n|, and S -> 0 as t -> infinity when k > -1). */
  double S = n * (b * psi(b * t) - (b + 1.0) * psi((b + 1.0) * t))
             + m * psi(m * t) - b * psi(b * t);
  double rel = (5.0 * fabs(n) + 6.0 + fabs(S) * t + 1.0) * EPS;
  if (!(isfinite(v) && v > 0)) {
    double L = n * log(base) + ln_phi(a1) - ln_phi(a2);
    v = exp(L);
    rel += 4.0 * EPS
           * (fabs(n * log(base)) + fabs(ln_phi(a1)) + fabs(ln_phi(a2)));
  }
  if (!isfinite(v))
    return fail(r, GN_ERANGE);
  r->val = v;
  r->err = rel * v;
  return GN_OK;
}

int
gn_poly_moment_e(const gn_poly_dist *d, double n, gn_result *r)
{
  if (!r)
    return GN_EINVAL;
  if (!valid(d))
    return fail(r, GN_EINVAL);
  if (!isfinite(n))
    return fail(r, GN_EDOM);
  switch (d->kind) {
  case GN_POLY_KIND_POWER:
    return moment_power(d, n, r);
  case GN_POLY_KIND_LOGNORMAL: {
    double arg = 0.5 * n * (n - 1.0) * d->sigma * d->sigma;
    double v = pow(d->mean, n) * exp(arg);
    if (!isfinite(v))
      return fail(r, GN_ERANGE);
    r->val = v;
    r->err = (3.0 + 2.0 * fabs(arg)) * EPS * v;
    return GN_OK;
  }
  case GN_POLY_KIND_DISCRETE: {
    ksum S = { 0, 0, 0 };
    for (size_t i = 0; i < d->n; i++) {
      double x = d->weight ? d->weight[i] : 1.0;
      ksum_add(&S, x * pow(d->radius[i], n));
    }
    double v = ksum_val(&S) / d->wsum;
    if (!isfinite(v))
      return fail(r, GN_ERANGE);
    r->val = v;
    /* each term: pow (1 ulp) and a product; the sum 2 eps sum|x| (all
     * terms >= 0); the weight sum and the quotient: 3 eps */
    r->err = (6.0 + 2.0) * EPS * fabs(v);
    return GN_OK;
  }
  }
  return fail(r, GN_EINVAL);
}

double
gn_poly_moment(const gn_poly_dist *d, double n)
{
  gn_result r;
  return gn_poly_moment_e(d, n, &r) == GN_OK ? r.val : NAN;
}

/* ---- Omega, C(r) ----------------------------------------------------------
 */

int
gn_poly_solid_angle_e(double r, double mean, gn_result *res)
{
  if (!res)
    return GN_EINVAL;
  if (!(r >= 0) || !isfinite(r) || !(mean > 0) || !isfinite(mean))
    return fail(res, GN_EDOM);
  double u = r / mean;
  double h = h_of_u(u);
  if (!isfinite(h) || h == 0) {
    /* u beyond ~1e154: Omega = pi/u^2 (1 + O(1/u)), from logarithms */
    res->val = 4.0 * M_PI * exp(-ln_h_of_lnu(log(r) - log(mean)));
    res->err = 8.0 * EPS * res->val * (1.0 + fabs(log(u)));
    return res->val > 0 ? GN_OK : fail(res, GN_ERANGE);
  }
  /* all terms positive: ~6 roundings, plus 2 for u and the quotient */
  res->val = 4.0 * M_PI / h;
  res->err = 8.0 * EPS * res->val;
  return GN_OK;
}

double
gn_poly_solid_angle(double r, double mean)
{
  gn_result res;
  return gn_poly_solid_angle_e(r, mean, &res) == GN_OK ? res.val : NAN;
}

int
gn_poly_coord_r_e(double r, double mean, double cs, gn_result *res)
{
  if (!res)
    return GN_EINVAL;
  if (!(r >= 0) || !isfinite(r) || !(mean > 0) || !isfinite(mean) || !(cs >= 0)
      || !isfinite(cs))
    return fail(res, GN_EDOM);
  double h = h_of_u(r / mean);
  if (!isfinite(cs * h))
    return fail(res, GN_ERANGE);
  res->val = cs * h;
  res->err = 8.0 * EPS * res->val;
  return GN_OK;
}

double
gn_poly_coord_r(double r, double mean, double cs)
{
  gn_result res;
  return gn_poly_coord_r_e(r, mean, cs, &res) == GN_OK ? res.val : NAN;
}

/* ---- expectations <u^j h(u)>, u = r/<r> ------------------------------------
 */

typedef struct {
  double j;     /* power of u */
  double kp;    /* power-law: exponent of u in the integrand */
  double a;     /* power-law finite w: rmin/<r> */
  double sigma; /* log-normal */
} integrand_par;

/* power law, finite w, in x = ln(r/rmin): u = a e^x, f dr ~ u^(k+1) dx */
static double
integrand_power_log(double x, void *vp)
{
  const integrand_par *p = vp;
  double u = p->a * exp(x);
  return pow(u, p->kp) * h_of_u(u);
}

/* power law, w = inf, in u on [0, rho]: f du ~ u^k du */
static double
integrand_power_lin(double u, void *vp)
{
  const integrand_par *p = vp;
  return pow(u, p->kp) * h_of_u(u);
}

/* log-normal in z: u = exp(-sigma^2/2 + sigma z), density N(0,1) */
static double
integrand_lognormal(double z, void *vp)
{
  const integrand_par *p = vp;
  double lnu = p->sigma * (z - 0.5 * p->sigma);
  double L = -0.5 * z * z - 0.91893853320467274178 /* ln sqrt(2 pi) */
             + p->j * lnu + ln_h_of_lnu(lnu);
  return exp(L);
}

static int
map_gsl(int st)
{
  switch (st) {
  case GSL_SUCCESS:
    return GN_OK;
  case GSL_EMAXITER:
    return GN_EMAXITER;
  case GSL_EROUND:
  case GSL_EDIVERGE:
    return GN_ELOSS;
  case GSL_ESING:
    return GN_ESING;
  case GSL_EBADTOL:
  case GSL_EINVAL:
    return GN_EINVAL;
  case GSL_ENOMEM:
    return GN_ENOMEM;
  default:
    return GN_ESOLVER;
  }
}

static int
tol_ok(double tol)
{
  return tol >= 50.0 * EPS && tol < 1.0;
}

/* <u^j h(u)> with an absolute error estimate. */
static int
expect_uh_gsl(const gn_poly_dist *d, double j, double tol,
              gsl_integration_workspace *ws, gn_result *r)
{
  double R = d->mean;
  if (d->kind == GN_POLY_KIND_DISCRETE) {
    ksum S = { 0, 0, 0 };
    for (size_t i = 0; i < d->n; i++) {
      double x = d->weight ? d->weight[i] : 1.0;
      double u = d->radius[i] / R;
      ksum_add(&S, x * pow(u, j) * h_of_u(u));
    }
    r->val = ksum_val(&S) / d->wsum;
    /* per term ~10 roundings (u, pow, h, product); the sum 2 eps; the mean
     * R carries ~3 eps and |d ln(u^j h)/d ln u| <= j + 2 */
    r->err = (14.0 + 3.0 * (j + 2.0)) * EPS * fabs(r->val);
    return isfinite(r->val) ? GN_OK : fail(r, GN_ERANGE);
  }
  if (d->kind == GN_POLY_KIND_LOGNORMAL && d->sigma == 0.0) {
    r->val = h_of_u(1.0);
    r->err = 8.0 * EPS * r->val;
    return GN_OK;
  }
  if (d->kind == GN_POLY_KIND_POWER && d->w == 1.0) {
    r->val = h_of_u(1.0);
    r->err = 8.0 * EPS * r->val;
    return GN_OK;
  }
  integrand_par par = { j, 0.0, 0.0, 0.0 };
  gsl_function F;
  F.params = &par;
  double val = NAN, abserr = NAN, norm = 1.0, normrel = 0.0;
  int st;
  if (d->kind == GN_POLY_KIND_LOGNORMAL) {
    par.sigma = d->sigma;
    F.function = integrand_lognormal;
    st = gsl_integration_qagi(&F, 0.0, tol, QUAD_LIMIT, ws, &val, &abserr);
  } else if (isinf(d->w)) {
    double k = d->k, rho = d->rmax / R;
    par.kp = k + j;
    F.function = integrand_power_lin;
    st = gsl_integration_qags(&F, 0.0, rho, 0.0, tol, QUAD_LIMIT, ws, &val,
                              &abserr);
    norm = pow(rho, k + 1.0) / (k + 1.0); /* int_0^rho u^k du */
    normrel = (3.0 + fabs(k + 1.0)) * EPS;
  } else {
    double k = d->k, t = log1p(d->w - 1.0);
    if (k > -1.0 && t > 1.0) {
      /* mass towards rmax: integrate in u on [rmin, rmax]/<r>, f ~ u^k
       * (in ln u the rounding of t = ln w would move the upper limit) */
      double ua = d->rmin / R, ub = d->rmax / R, b = k + 1.0;
      par.kp = k + j;
      F.function = integrand_power_lin;
      st = gsl_integration_qags(&F, ua, ub, 0.0, tol, QUAD_LIMIT, ws, &val,
                                &abserr);
      /* int_ua^ub u^k du = ub^b (1 - w^-b)/b */
      norm = pow(ub, b) * (-expm1(-b * t) / b);
      normrel = (6.0 + 2.0 * b) * EPS;
    } else {
      /* mass towards rmin, or w <= e: integrate in x = ln(r/rmin) on
       * [0, t], f dr ~ u^(k+1) dx (the interval is exact: as w -> 1 the
       * rounding of rmin and rmax would swamp rmax - rmin) */
      par.a = d->rmin / R;
      par.kp = k + 1.0 + j;
      F.function = integrand_power_log;
      st = gsl_integration_qags(&F, 0.0, t, 0.0, tol, QUAD_LIMIT, ws, &val,
                                &abserr);
      /* int_0^t u^(k+1) dx = a^(k+1) t phi((k+1) t) */
      norm = pow(par.a, k + 1.0) * t * phi((k + 1.0) * t);
      normrel = (6.0 + fabs(k + 1.0) * 5.0) * EPS;
    }
  }
  int status = map_gsl(st);
  if (status != GN_OK && status != GN_EMAXITER && status != GN_ELOSS
      && status != GN_ESING)
    return fail(r, status);
  if (!isfinite(val) || !isfinite(norm) || !(norm > 0))
    return fail(r, GN_ERANGE);
  r->val = val / norm;
  r->err = (abserr + 2.0 * EPS * fabs(val)) / norm + normrel * fabs(r->val);
  return status;
}

static int
expect_uh(const gn_poly_dist *d, double j, double tol,
          gsl_integration_workspace *ws, gn_result *r)
{
  gni_gsl_enter();
  int v = expect_uh_gsl(d, j, tol, ws, r);
  gni_gsl_leave();
  return v;
}

static int
quad_begin_gsl(const gn_poly_dist *d, double tol,
               gsl_integration_workspace **ws)
{
  *ws = NULL;
  if (!valid(d))
    return GN_EINVAL;
  if (d->kind == GN_POLY_KIND_DISCRETE)
    return GN_OK;
  if (!tol_ok(tol))
    return GN_EINVAL;
  *ws = gsl_integration_workspace_alloc(QUAD_LIMIT);
  return *ws ? GN_OK : GN_ENOMEM;
}

static int
quad_begin(const gn_poly_dist *d, double tol, gsl_integration_workspace **ws)
{
  gni_gsl_enter();
  int v = quad_begin_gsl(d, tol, ws);
  gni_gsl_leave();
  return v;
}

int
gn_poly_coord_e(const gn_poly_dist *d, double cs, double tol, gn_result *res)
{
  if (!res)
    return GN_EINVAL;
  if (!(cs >= 0) || !isfinite(cs))
    return fail(res, GN_EDOM);
  gsl_integration_workspace *ws;
  int st = quad_begin(d, tol, &ws);
  if (st != GN_OK)
    return fail(res, st);
  gn_result H;
  st = expect_uh(d, 0.0, tol, ws, &H);
  gsl_integration_workspace_free(ws);
  if (!isfinite(H.val))
    return fail(res, st ? st : GN_ERANGE);
  res->val = cs * H.val;
  res->err = cs * H.err + EPS * fabs(res->val);
  return st;
}

double
gn_poly_coord(const gn_poly_dist *d, double cs, double tol)
{
  gn_result res;
  return gn_poly_coord_e(d, cs, tol, &res) == GN_OK ? res.val : NAN;
}

/* ---- g3 -------------------------------------------------------------------
 */

int
gn_poly_g3_e(const gn_poly_dist *d, double tol, gn_result *res)
{
  if (!res)
    return GN_EINVAL;
  gsl_integration_workspace *ws;
  int st = quad_begin(d, tol, &ws);
  if (st != GN_OK)
    return fail(res, st);
  gn_result N, D, M3;
  int s1 = expect_uh(d, 3.0, tol, ws, &N);
  int s2 = expect_uh(d, 0.0, tol, ws, &D);
  gsl_integration_workspace_free(ws);
  int s3 = gn_poly_moment_e(d, 3.0, &M3);
  if (s3 != GN_OK)
    return fail(res, s3);
  if (!isfinite(N.val) || !isfinite(D.val))
    return fail(res, s1 ? s1 : s2 ? s2 : GN_ERANGE);
  double R = d->mean;
  double u3 = M3.val / (R * R * R);
  double g = N.val / (u3 * D.val);
  if (!isfinite(g) || !(D.val > 0))
    return fail(res, GN_ERANGE);
  res->val = g;
  res->err
      = fabs(g)
        * (N.err / fabs(N.val) + D.err / D.val + M3.err / M3.val + 6.0 * EPS);
  return s1 ? s1 : s2;
}

double
gn_poly_g3(const gn_poly_dist *d, double tol)
{
  gn_result res;
  return gn_poly_g3_e(d, tol, &res) == GN_OK ? res.val : NAN;
}

int
gn_poly_g3_eq8_e(const gn_poly_dist *d, double B2, double C2, gn_result *res)
{
  if (!res)
    return GN_EINVAL;
  if (!valid(d))
    return fail(res, GN_EINVAL);
  if (!isfinite(B2) || !isfinite(C2))
    return fail(res, GN_EDOM);
  gn_result m[6];
  for (int n = 1; n <= 5; n++) {
    int st = gn_poly_moment_e(d, (double)n, &m[n]);
    if (st != GN_OK)
      return fail(res, st);
  }
  double rel[6];
  for (int n = 1; n <= 5; n++)
    rel[n] = m[n].err / m[n].val;
  double r1 = m[1].val;
  double rho4 = m[4].val / (r1 * m[3].val);      /* <r^4>/(<r><r^3>) */
  double rho5 = m[5].val / (r1 * r1 * m[3].val); /* <r^5>/(<r>^2<r^3>) */
  double rho2 = m[2].val / (r1 * r1);            /* <r^2>/<r>^2 */
  double c0 = 1.0 - B2 + C2, c4 = B2 - 2.0 * C2;
  double num = c0 + c4 * rho4 + C2 * rho5;
  double den = 1.0 + C2 * (rho2 - 1.0);
  if (!(fabs(den) > 0) || !isfinite(num) || !isfinite(den))
    return fail(res, GN_ESING);
  double num_err
      = 3.0 * EPS * (fabs(c0) + fabs(c4 * rho4) + fabs(C2 * rho5) + 1.0)
        + fabs(c4 * rho4) * (rel[4] + rel[1] + rel[3] + 2.0 * EPS)
        + fabs(C2 * rho5) * (rel[5] + 2.0 * rel[1] + rel[3] + 3.0 * EPS);
  double den_err = 2.0 * EPS * (1.0 + fabs(C2) * (rho2 + 1.0))
                   + fabs(C2) * rho2 * (rel[2] + 2.0 * rel[1] + 2.0 * EPS);
  double g = num / den;
  res->val = g;
  res->err = fabs(g) * (num_err / fabs(num) + den_err / fabs(den) + EPS);
  if (!(num != 0))
    res->err = num_err / fabs(den);
  return GN_OK;
}

double
gn_poly_g3_eq8(const gn_poly_dist *d, double B2, double C2)
{
  gn_result res;
  return gn_poly_g3_eq8_e(d, B2, C2, &res) == GN_OK ? res.val : NAN;
}
