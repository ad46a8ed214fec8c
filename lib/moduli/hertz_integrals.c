/* hertz_integrals.c -- I1(b,c), I2(b,c) of la-ragione-2016 (Eqs. 16, 17)
 * on the whole (b, c) plane, by six methods (gn_moduli.h).
 *
 * With x = cos(theta) and the integrand zero where b + c x^2 < 0,
 *   I1 = 2 int_0^1 (1 - x^2) sqrt(b + c x^2)_+ dx,
 *   I2 = 2 int_0^1 x^2 sqrt(b + c x^2)_+ dx.
 * The regions of the plane and the forms used by CLOSED (t = c/b; each is
 * derived in the comment of its branch):
 *   S  b > 0, |t| <= 1/2:        Taylor series in t;
 *   A  b > 0, t > 1/2:           algebraic in sigma^2 = b/c;
 *   B1 b > 0, -1 <= t < -1/2:    trigonometric in alpha = atan2(q, k),
 *                                q^2 = -t, k^2 = (b + c)/b;
 *   B2 b > 0, b + c < 0:         contacts open beyond x = 1/q: algebraic;
 *   C  b <= 0 < b + c:           contacts open below x = p, p^2 = -b/c:
 *                                series in r^2 = (b + c)/c for r^2 <= 1/2
 *                                (every term positive), algebraic above;
 *   0  b <= 0, b + c <= 0:       every contact open, I1 = I2 = 0.
 * Every form keeps the scale outside (sqrt(b) or sqrt(c) times a function
 * of a ratio), so nothing overflows or underflows for |b|, |c| in
 * [1e-300, 1e300].  The forms are evaluated in long double: the remaining
 * cancellation (at most a factor ~30 at the switch points) costs < 5 of the
 * 11 extra bits of x87 extended precision, so the result rounds to double
 * within ~0.5 ulp.  Where long double is double, the error estimate says so
 * (CLOSED_AMP * LDBL_EPSILON).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <granum/gn_moduli.h>
#include "moduli/moduli_impl.h"
#include "core/gsl_impl.h"
#include "core/enum_impl.h"

typedef long double xr;

#define PI_L 3.141592653589793238462643383279502884L

/* Worst amplification of long-double rounding errors in CLOSED (cancellation
 * at the branch switches, ~28 at r^2 = 1/2 in region C), with margin. */
#define CLOSED_AMP 64.0

GNI_ENUM_DEFINE(gn_hertz_method, "auto", "paper", "closed", "series", "quad",
                "gauss")

static void
set_nan(gn_result *r)
{
  r->val = NAN;
  r->err = NAN;
}

/* Underflow: I1, I2 are > 0 wherever some contact is closed (b > 0, or
 * b + c > 0), but can lie below DBL_MIN (e.g. I2 ~ pi b^2/(8 |c|^(3/2))
 * for b + c < 0 is 1e-748 at b = 1e-298, c = -1e101) or below the smallest
 * subnormal, where they round to 0.  A subnormal result carries an
 * absolute rounding error of up to DBL_TRUE_MIN/2 per rounding, which no
 * relative estimate covers: add `k` DBL_TRUE_MIN (k = the roundings that
 * can happen below DBL_MIN).  No contact closed: I = 0 exactly, nothing to
 * add. */
static double
underflow_err(double b, double c, double val, double k)
{
  int closed = b > 0 || (c > 0 && b + c > 0);
  return closed && fabs(val) < DBL_MIN ? k * DBL_TRUE_MIN : 0.0;
}

/* ---- SERIES --------------------------------------------------------------
 * sqrt(1 + t x^2) = sum_k binom(1/2,k) t^k x^(2k), |t| < 1, so
 *   I1/sqrt(b) = sum_k 4 binom(1/2,k) t^k / ((2k+1)(2k+3)),
 *   I2/sqrt(b) = sum_k 2 binom(1/2,k) t^k / (2k+3).
 * Coefficients from tests/gen/gen-hertz-coef.py (exact rationals rounded
 * once).  For |t| <= 1/8 the 18-term Horner sum truncates at
 * < 8^-18 * 1.3e-5 / (2/3) ~ 1e-21 relative. */
static const double series_i1[18] = {
  1.3333333333333333,      0.13333333333333333,     -0.014285714285714285,
  0.003968253968253968,    -0.0015782828282828283,  0.0007648601398601399,
  -0.00042067307692307695, 0.0002527573529411765,   -0.00016213053889318886,
  0.00010937377623746867,  -7.679941244500517e-05,  5.5714482846467394e-05,
  -4.1527924714265044e-05, 3.1669173356369236e-05,  -2.4627525363535983e-05,
  1.9478133696614823e-05,  -1.5634680529693504e-05, 1.2714052608804813e-05
};
static const double series_i2[18] = { 0.6666666666666666,
                                      0.2,
                                      -0.03571428571428571,
                                      0.013888888888888888,
                                      -0.007102272727272727,
                                      0.004206730769230769,
                                      -0.002734375,
                                      0.0018956801470588235,
                                      -0.0013781095805921052,
                                      0.0010390508742559525,
                                      -0.0008063938306725544,
                                      0.000640716552734375,
                                      -0.000519099058928313,
                                      0.00042753384031098466,
                                      -0.00035709911777127173,
                                      0.00030191107229752976,
                                      -0.0002579722287399428,
                                      0.00022249592065408424 };

/* Horner sums for |t| <= 1/8, in double.  Rounding: each Horner step adds
 * <= 1/2 ulp of a partial sum dominated by the first coefficient; the total
 * relative error is < 1.5 DBL_EPSILON (|t| <= 1/8 makes later steps
 * contribute < 1/7 each), plus sqrt and one product: < 2.5 DBL_EPSILON. */
static void
series_small(double b, double t, gn_result *I1, gn_result *I2)
{
  double s1 = series_i1[17], s2 = series_i2[17];
  for (int k = 16; k >= 0; k--) {
    s1 = s1 * t + series_i1[k];
    s2 = s2 * t + series_i2[k];
  }
  double sb = sqrt(b);
  I1->val = sb * s1;
  I2->val = sb * s2;
  I1->err = 2.5 * DBL_EPSILON * fabs(I1->val);
  I2->err = 2.5 * DBL_EPSILON * fabs(I2->val);
}

/* The series in long double for |t| <= 1/2 (CLOSED, region S): terms
 * g_k t^k with g_k = binom(1/2, k), summed until below LDBL_EPSILON/16 of
 * the sum; |t| <= 1/2 needs <= 60 terms. */
static void
series_l(xr t, xr *f1, xr *f2)
{
  xr g = 1.0L, s1 = 0.0L, s2 = 0.0L;
  for (int k = 0; k < 200; k++) {
    xr d = 2 * k + 3;
    xr a2 = g / d;
    xr a1 = a2 / (2 * k + 1);
    s1 += a1;
    s2 += a2;
    if (k > 2 && fabsl(a2) < LDBL_EPSILON / 16 * fabsl(s2))
      break;
    g *= t * (0.5L - k) / (k + 1);
  }
  *f1 = 4 * s1;
  *f2 = 2 * s2;
}

/* SERIES method on |t| < 1, in double, with the tail bound
 * |tail| <= |next term| / (1 - |t|) (the coefficients decrease in size). */
static int
series_method(double b, double c, gn_result *I1, gn_result *I2)
{
  if (!(b > 0) || !(fabs(c) < b)) {
    set_nan(I1);
    set_nan(I2);
    return GN_EDOM;
  }
  double t = c / b;
  if (fabs(t) <= 0.125) {
    series_small(b, t, I1, I2);
    return GN_OK;
  }
  double g = 1.0, s1 = 0.0, s2 = 0.0, a1 = 0.0, a2 = 0.0;
  int k, converged = 0;
  for (k = 0; k < 4000; k++) {
    a2 = 2.0 * g / (2 * k + 3);
    a1 = 2.0 * a2 / (2 * k + 1);
    s1 += a1;
    s2 += a2;
    g *= t * (0.5 - k) / (k + 1);
    if (k > 2 && fabs(a2) < 0.25 * DBL_EPSILON * fabs(s2)
        && fabs(a1) < 0.25 * DBL_EPSILON * fabs(s1)) {
      converged = 1;
      break;
    }
  }
  double sb = sqrt(b), tail = 1.0 / (1.0 - fabs(t));
  I1->val = sb * s1;
  I2->val = sb * s2;
  /* rounding: ~ (k + 2) half-ulps of the running sums, bounded by the sum
   * of |terms| which stays within 1.2 |sum| for these series */
  I1->err = sb * (fabs(a1) * tail + (k + 4) * DBL_EPSILON * fabs(s1));
  I2->err = sb * (fabs(a2) * tail + (k + 4) * DBL_EPSILON * fabs(s2));
  return converged ? GN_OK : GN_EMAXITER;
}

/* ---- CLOSED --------------------------------------------------------------*/
static void
closed_l(double b, double c, xr *i1, xr *i2)
{
  xr B = b, C = c;
  if (b > 0) {
    xr t = C / B;
    if (fabsl(t) <= 0.5L) { /* region S */
      xr f1, f2, sb = sqrtl(B);
      series_l(t, &f1, &f2);
      *i1 = sb * f1;
      *i2 = sb * f2;
    } else if (c > 0) {
      /* region A.  With s = sqrt(c/b), u = asinh(s) (Appendix C):
       *   I2 = sqrt(b) [(2s^2+1) s sqrt(1+s^2) - u]/(4 s^3),
       *   I1 = sqrt(b) [(4s^2+1) u + (2s^2-1) s sqrt(1+s^2)]/(4 s^3);
       * with sigma = 1/s and sqrt(b) = sigma sqrt(c):
       *   I2 = sqrt(c) [(2 + sigma^2) S - sigma^4 u]/4,
       *   I1 = sqrt(c) [u sigma^2 (4 + sigma^2) + S (2 - sigma^2)]/4,
       * S = sqrt(1 + sigma^2), u = log((1 + S)/sigma).  sigma^2 <= 2 here:
       * no cancellation beyond a factor 2. */
      xr s2 = B / C, sig = sqrtl(s2), S = sqrtl(1 + s2);
      xr u = logl((1 + S) / sig), sc = sqrtl(C);
      *i2 = sc * ((2 + s2) * S - s2 * s2 * u) / 4;
      *i1 = sc * (u * s2 * (4 + s2) + S * (2 - s2)) / 4;
    } else if (B + C >= 0) {
      /* region B1.  x = sin(w)/q on [0, 1], alpha = asin q, w = 2 alpha:
       *   I2 = sqrt(b) (2w - sin 2w)/(16 q^3),
       *   I1 = sqrt(b) [(2w - sin 2w)/4 + (sin w - w cos w)]/(4 q^3);
       * sin alpha = q, cos alpha = k = sqrt((b + c)/b) (accurate next to
       * b + c = 0), so sin w = 2 q k, cos w = (b + 2c)/b. */
      xr q2 = -t, q = sqrtl(q2), k = sqrtl((B + C) / B);
      xr w = 2 * atan2l(q, k), sw = 2 * q * k, cw = (B + 2 * C) / B;
      xr e2 = 2 * w - 2 * sw * cw, q3 = q2 * q, sb = sqrtl(B);
      *i2 = sb * e2 / (16 * q3);
      *i1 = sb * (e2 / 4 + (sw - w * cw)) / (4 * q3);
    } else {
      /* region B2.  Open beyond x = 1/q; x = sin(w)/q with alpha = pi/2:
       *   I2 = pi b^2/(8 |c|^(3/2)),  I1 = pi b (4|c| - b)/(8 |c|^(3/2)). */
      xr ac = -C, sac = sqrtl(ac), den = 8 * ac * sac;
      *i2 = PI_L * B * B / den;
      *i1 = PI_L * B * (4 * ac - B) / den;
    }
    return;
  }
  if (c <= 0 || B + C <= 0) { /* region 0 */
    *i1 = 0;
    *i2 = 0;
    return;
  }
  /* region C (b <= 0 < b + c).  sqrt(b + c x^2) = sqrt(c) sqrt(x^2 - p^2)
   * on [p, 1], r = sqrt(1 - p^2), A = atanh r = log((1 + r)/p):
   *   I2 = sqrt(c) [(1 + r^2) r - p^4 A]/4,
   *   I1 = sqrt(c) [(2 + p^2) r - p^2 (4 - p^2) A]/4.
   * Both cancel as r -> 0 (like r^3 and r^5); expanding A = sum
   * r^(2k+1)/(2k+1) gives series with terms of one sign:
   *   I2 = 2 sqrt(c) r^3 [1/3 - sum_{k>=2} r^(2k-2)/((2k+1)(2k-1)(2k-3))],
   *   I1 = 4 sqrt(c) r^5 sum_{j>=0} (j+1) r^(2j)/((2j+1)(2j+3)(2j+5)). */
  xr sc = sqrtl(C), r2 = (B + C) / C, r = sqrtl(r2);
  if (r2 <= 0.5L) {
    xr s1 = 0, s2 = 0, pw = 1;
    for (int j = 0; j < 200; j++) {
      xr d1 = (xr)(2 * j + 1) * (2 * j + 3) * (2 * j + 5);
      xr a1 = (j + 1) * pw / d1;
      xr a2 = pw / d1; /* k = j + 2: (2k+1)(2k-1)(2k-3) = d1 */
      s1 += a1;
      s2 += a2;
      if (a1 < LDBL_EPSILON / 16 * s1)
        break;
      pw *= r2;
    }
    *i1 = 4 * sc * r2 * r2 * r * s1;
    *i2 = 2 * sc * r2 * r * (1.0L / 3 - r2 * s2);
  } else {
    xr p2 = -B / C;
    xr A = log1pl(r) - 0.5L * logl(p2);
    if (p2 == 0) /* b == 0: A p^2 -> 0 */
      A = 0;
    *i2 = sc * ((1 + r2) * r - p2 * p2 * A) / 4;
    *i1 = sc * ((2 + p2) * r - p2 * (4 - p2) * A) / 4;
  }
}

static void
closed_method(double b, double c, gn_result *I1, gn_result *I2)
{
  xr i1, i2;
  closed_l(b, c, &i1, &i2);
  I1->val = (double)i1;
  I2->val = (double)i2;
  /* half an ulp of the final rounding plus the long-double error */
  const double e = 0.5 * DBL_EPSILON + CLOSED_AMP * LDBL_EPSILON;
  I1->err = e * fabs(I1->val) + underflow_err(b, c, I1->val, 1);
  I2->err = e * fabs(I2->val) + underflow_err(b, c, I2->val, 1);
}

/* ---- PAPER: Appendix C, Eqs. (C1), (C2), as printed, in double ----------*/
static int
paper_method(double b, double c, gn_result *I1, gn_result *I2)
{
  if (!(b > 0) || !(c > 0)) {
    set_nan(I1);
    set_nan(I2);
    return GN_EDOM;
  }
  double sbc = sqrt(b + c), sc = sqrt(c), c32 = c * sc;
  double L = log((sbc + sc) / (sbc - sc));
  double t1 = (4 * c32 - 2 * b * sc) / (8 * c32) * sbc;
  double k1 = (4 * b * c + b * b) / (8 * c32);
  double t2 = (4 * c32 + 2 * b * sc) / (8 * c32) * sbc;
  double k2 = b * b / (8 * c32);
  I1->val = t1 + k1 * L;
  I2->val = t2 - k2 * L; /* log((sbc - sc)/(sbc + sc)) = -L */
  /* L's argument loses (sbc + sc)/(sbc - sc) ulps in the difference; each
   * term carries a few roundings. */
  double eL = 2 * DBL_EPSILON * (fabs(L) + 2 * (sbc + sc) / (sbc - sc));
  I1->err = 4 * DBL_EPSILON * (fabs(t1) + fabs(k1 * L)) + fabs(k1) * eL;
  I2->err = 4 * DBL_EPSILON * (fabs(t2) + fabs(k2 * L)) + fabs(k2) * eL;
  if (!isfinite(I1->val) || !isfinite(I2->val) || !isfinite(I1->err)
      || !isfinite(I2->err)) {
    I1->err = I2->err = INFINITY;
    return GN_ERANGE;
  }
  return GN_OK;
}

/* ---- QUAD and GAUSS: the integrand on its support -----------------------*/
struct gn_hertz_workspace {
  gsl_integration_workspace *w;
  gsl_integration_glfixed_table *gl, *gl2;
  size_t order;
};

#define QUAD_LIMIT 1000

static gn_hertz_workspace *
gn_hertz_workspace_alloc_gsl(size_t order)
{
  if (order == 0)
    order = 32;
  if (order < 4 || order % 2)
    return NULL;
  gn_hertz_workspace *ws = calloc(1, sizeof *ws);
  if (!ws)
    return NULL;
  ws->order = order;
  ws->w = gsl_integration_workspace_alloc(QUAD_LIMIT);
  ws->gl = gsl_integration_glfixed_table_alloc(order);
  ws->gl2 = gsl_integration_glfixed_table_alloc(order / 2);
  if (!ws->w || !ws->gl || !ws->gl2)
    gn_hertz_workspace_free(&ws);
  return ws;
}

gn_hertz_workspace *
gn_hertz_workspace_alloc(size_t order)
{
  gni_gsl_enter();
  gn_hertz_workspace *v = gn_hertz_workspace_alloc_gsl(order);
  gni_gsl_leave();
  return v;
}

void
gn_hertz_workspace_free(gn_hertz_workspace **ws)
{
  if (!ws || !*ws)
    return;
  if ((*ws)->w)
    gsl_integration_workspace_free((*ws)->w);
  if ((*ws)->gl)
    gsl_integration_glfixed_table_free((*ws)->gl);
  if ((*ws)->gl2)
    gsl_integration_glfixed_table_free((*ws)->gl2);
  free(*ws);
  *ws = NULL;
}

/* The integrands of QUAD and GAUSS, after an exact change of variable
 * that puts every support on [0, 1] with the scale outside:
 *  kind 0 (b > 0, b + c >= 0): x in [0, 1], sqrt(b/m + (c/m) x^2) times
 *         (1 - x^2) or x^2, prefactor 2 sqrt(m), m = max(|b|, |c|);
 *  kind 1 (b > 0 > b + c, open beyond x1 = sqrt(b)/sqrt(-c)): x = x1 y,
 *         b + c x^2 = b (1 - y^2): I1 = 2 sqrt(b) x1 int sqrt(1 - y^2)
 *         (1 - x1^2 y^2) dy, I2 = 2 sqrt(b) x1^3 int y^2 sqrt(1 - y^2) dy;
 *  kind 2 (b <= 0 < b + c, open below x0 = p): x^2 = p^2 + r^2 y with
 *         p^2 = -b/c, r^2 = (b + c)/c, so that b + c x^2 = c r^2 y and
 *         1 - x^2 = r^2 (1 - y): I1 = sqrt(c) r^5 int sqrt(y) (1 - y)/x dy,
 *         I2 = sqrt(c) r^3 int sqrt(y) x dy -- no cancellation next to
 *         b + c = 0 nor at b = 0. */
struct integrand {
  int kind, which; /* which: 1 = I1, 2 = I2 */
  double u, v;     /* kind 0: b/m, c/m; 1: x1^2; 2: p^2, r^2 */
  double knee;     /* where the integrand bends on a scale much shorter than
                      [0, 1] (x = sqrt(b/c); 1 - (b+c)/(-c); y = p^2/r^2),
                      or -1 */
  double width;    /* that scale */
};

static double
integrand_y(double y, void *p)
{
  const struct integrand *f = p;
  if (f->kind == 0) {
    double x2 = y * y, v = f->u + f->v * x2;
    double s = v > 0 ? sqrt(v) : 0.0;
    return f->which == 1 ? s * (1 - x2) : s * x2;
  }
  if (f->kind == 1) {
    double y2 = y * y, s = y2 < 1 ? sqrt(1 - y2) : 0.0;
    return f->which == 1 ? s * (1 - f->u * y2) : s * y2;
  }
  double x = sqrt(f->u + f->v * y), sy = y > 0 ? sqrt(y) : 0.0;
  if (f->which == 1)
    return x > 0 ? sy * (1 - y) / x : 0.0;
  return sy * x;
}

/* Set up the integrand for (b, c): returns 0 when every contact is open;
 * pref[0], pref[1] multiply the integrals of I1, I2; *sing: the integrand
 * has a square-root end point (QAGS rather than QAG). */
static int
setup(double b, double c, struct integrand *f, double pref[2], int *sing)
{
  *sing = 0;
  if (b > 0 && b + c >= 0) {
    double m = fmax(fabs(b), fabs(c));
    f->kind = 0;
    f->u = b / m;
    f->v = c / m;
    pref[0] = pref[1] = 2 * sqrt(m);
    *sing = c < 0;
    f->knee = -1;
    f->width = 1;
    if (c > 0 && b < 0.25 * c) {
      f->width = sqrt(b) / sqrt(c);
      f->knee = f->width;
    } else if (c < 0 && b + c < -0.5 * c) {
      f->width = (b + c) / -c;
      f->knee = 1 - f->width;
    }
    return 1;
  }
  if (b > 0) {
    double x1 = sqrt(b) / sqrt(-c);
    f->kind = 1;
    f->u = x1 * x1;
    pref[0] = 2 * sqrt(b) * x1;
    pref[1] = pref[0] * x1 * x1;
    *sing = 1;
    f->knee = -1;
    f->width = 1;
    return 1;
  }
  if (c <= 0 || b + c <= 0)
    return 0;
  double r2 = (b + c) / c, r = sqrt(r2);
  f->kind = 2;
  f->u = -b / c;
  f->v = r2;
  pref[1] = sqrt(c) * r2 * r;
  pref[0] = pref[1] * r2;
  *sing = 1;
  f->knee = -1;
  f->width = 1;
  if (-b < 0.5 * (b + c)) {
    f->width = -b / (b + c);
    f->knee = f->width > 0 ? f->width : -1;
  }
  return 1;
}

static int
map_gsl(int s)
{
  switch (s) {
  case GSL_SUCCESS:
    return GN_OK;
  case GSL_EMAXITER:
    return GN_EMAXITER;
  case GSL_EROUND:
  case GSL_ESING:
  case GSL_EDIVERGE:
  case GSL_ETOL:
    return GN_ELOSS;
  case GSL_ENOMEM:
    return GN_ENOMEM;
  default:
    return GN_ESOLVER;
  }
}

/* QUAD and GAUSS on the integrand f of (b, c) that setup() made (the
 * dispatch has handled the case of every contact open). */
static int
quad_method_gsl(double b, double c, struct integrand *fp, const double pref[2],
                int sing, double tol, gn_hertz_workspace *ws, gn_result *I1,
                gn_result *I2)
{
  struct integrand f = *fp;
  gsl_function F = { integrand_y, &f };
  if (!(tol > 0))
    tol = 1e-12;
  int st = GN_OK;
  gn_result *out[2] = { I1, I2 };
  for (int k = 0; k < 2; k++) {
    double v = 0, e = 0;
    f.which = k + 1;
    int s;
    if (f.knee > 0) {
      /* QAGP with break points at the knee and at 4, 16, 64, ... times its
       * width away from it: the integrand's correction from the bend
       * decays like width/distance over all those scales, which a single
       * Gauss-Kronrod panel would neither integrate nor notice. */
      double pts[QUAD_LIMIT / 2];
      size_t np = 0;
      pts[np++] = 0;
      if (f.knee < 0.5) /* bend at the left end: knee = width */
        for (double x = f.knee; x < 0.5 && np < QUAD_LIMIT / 2 - 2; x *= 4)
          pts[np++] = x;
      else { /* bend at the right end: knee = 1 - width */
        size_t n0 = np;
        for (double d = f.width; d < 0.5 && np < QUAD_LIMIT / 2 - 2; d *= 4)
          pts[np++] = 1 - d;
        for (size_t i = n0, j = np - 1; i < j; i++, j--) { /* ascending */
          double tmp = pts[i];
          pts[i] = pts[j];
          pts[j] = tmp;
        }
      }
      pts[np++] = 1;
      s = gsl_integration_qagp(&F, pts, np, 0.0, tol, QUAD_LIMIT, ws->w, &v,
                               &e);
    } else if (sing)
      s = gsl_integration_qags(&F, 0, 1, 0.0, tol, QUAD_LIMIT, ws->w, &v, &e);
    else
      s = gsl_integration_qag(&F, 0, 1, 0.0, tol, QUAD_LIMIT, GSL_INTEG_GAUSS21,
                              ws->w, &v, &e);
    out[k]->val = pref[k] * v;
    /* pref[k] is a product of up to three factors, each of which may round
     * below DBL_MIN: 4 DBL_TRUE_MIN covers those roundings */
    out[k]->err = pref[k] * e + 2 * DBL_EPSILON * fabs(out[k]->val)
                  + underflow_err(b, c, out[k]->val, 4);
    if (s != GSL_SUCCESS && st == GN_OK)
      st = map_gsl(s);
  }
  return st;
}

static int
quad_method(double b, double c, struct integrand *fp, const double pref[2],
            int sing, double tol, gn_hertz_workspace *ws, gn_result *I1,
            gn_result *I2)
{
  gni_gsl_enter();
  int v = quad_method_gsl(b, c, fp, pref, sing, tol, ws, I1, I2);
  gni_gsl_leave();
  return v;
}

static int
gauss_method_gsl(double b, double c, struct integrand *fp, const double pref[2],
                 gn_hertz_workspace *ws, gn_result *I1, gn_result *I2)
{
  struct integrand f = *fp;
  gsl_function F = { integrand_y, &f };
  gn_result *out[2] = { I1, I2 };
  /* Near an end point the nodes of an n-point rule are ~ 1/n^2 apart: a
   * bend narrower than a few of those is not resolved by either rule, and
   * |Q_n - Q_(n/2)| would not see the error.  Then say so. */
  double n = (double)ws->order;
  int unresolved = f.width < 16.0 / (n * n);
  for (int k = 0; k < 2; k++) {
    f.which = k + 1;
    double v = gsl_integration_glfixed(&F, 0, 1, ws->gl);
    double v2 = gsl_integration_glfixed(&F, 0, 1, ws->gl2);
    out[k]->val = pref[k] * v;
    out[k]->err = pref[k] * fabs(v - v2) + 4 * DBL_EPSILON * fabs(out[k]->val)
                  + underflow_err(b, c, out[k]->val, 4);
    if (unresolved)
      out[k]->err += fabs(out[k]->val);
  }
  return unresolved ? GN_ELOSS : GN_OK;
}

static int
gauss_method(double b, double c, struct integrand *fp, const double pref[2],
             gn_hertz_workspace *ws, gn_result *I1, gn_result *I2)
{
  gni_gsl_enter();
  int v = gauss_method_gsl(b, c, fp, pref, ws, I1, I2);
  gni_gsl_leave();
  return v;
}

/* ---- dispatch ------------------------------------------------------------*/
int
gn_hertz_integrals_method_e(double b, double c, gn_hertz_method method,
                            double tol, gn_hertz_workspace *ws, gn_result *I1,
                            gn_result *I2)
{
  /* AUTO takes infinite b, c (their limits); the others finite only */
  if (method != GN_HERTZ_METHOD_AUTO && !(isfinite(b) && isfinite(c))) {
    set_nan(I1);
    set_nan(I2);
    return GN_EDOM;
  }
  switch (method) {
  case GN_HERTZ_METHOD_AUTO:
    return gn_hertz_integrals_e(b, c, I1, I2);
  case GN_HERTZ_METHOD_PAPER:
    return paper_method(b, c, I1, I2);
  case GN_HERTZ_METHOD_CLOSED:
    closed_method(b, c, I1, I2);
    return GN_OK;
  case GN_HERTZ_METHOD_SERIES:
    return series_method(b, c, I1, I2);
  case GN_HERTZ_METHOD_QUAD:
  case GN_HERTZ_METHOD_GAUSS: {
    struct integrand f;
    double pref[2];
    int sing;
    if (!setup(b, c, &f, pref, &sing)) { /* every contact open */
      I1->val = I2->val = I1->err = I2->err = 0;
      return GN_OK;
    }
    gn_hertz_workspace *own = NULL;
    if (!ws) {
      ws = own = gn_hertz_workspace_alloc(0);
      if (!ws) {
        set_nan(I1);
        set_nan(I2);
        return GN_ENOMEM;
      }
    }
    int st = method == GN_HERTZ_METHOD_QUAD
                 ? quad_method(b, c, &f, pref, sing, tol, ws, I1, I2)
                 : gauss_method(b, c, &f, pref, ws, I1, I2);
    gn_hertz_workspace_free(&own);
    return st;
  }
  }
  set_nan(I1);
  set_nan(I2);
  return GN_EINVAL;
}

/* Infinite arguments: the limits.  b = +Inf (with c > -Inf) or c = +Inf
 * (with b > -Inf): every contact closed with infinite stiffness, +Inf;
 * b = -Inf (c < +Inf) or c = -Inf (b < +Inf): I -> 0 (Eqs. B2, region 0);
 * +Inf - Inf has no limit. */
static int
infinite_limits(double b, double c, gn_result *I1, gn_result *I2)
{
  double v;
  if ((b == INFINITY && c == -INFINITY) || (b == -INFINITY && c == INFINITY))
    v = NAN;
  else if (b == INFINITY || c == INFINITY)
    v = INFINITY;
  else
    v = 0;
  I1->val = I2->val = v;
  I1->err = I2->err = isnan(v) ? NAN : 0;
  return isnan(v) ? GN_EDOM : GN_OK;
}

int
gn_hertz_integrals_e(double b, double c, gn_result *I1, gn_result *I2)
{
  if (isnan(b) || isnan(c)) {
    set_nan(I1);
    set_nan(I2);
    return GN_EDOM;
  }
  if (isinf(b) || isinf(c))
    return infinite_limits(b, c, I1, I2);
  if (b > 0 && fabs(c) <= 0.125 * b)
    series_small(b, c / b, I1, I2);
  else
    closed_method(b, c, I1, I2);
  return GN_OK;
}

double
gn_hertz_I1(double b, double c)
{
  gn_result i1, i2;
  gn_hertz_integrals_e(b, c, &i1, &i2);
  return i1.val;
}

double
gn_hertz_I2(double b, double c)
{
  gn_result i1, i2;
  gn_hertz_integrals_e(b, c, &i1, &i2);
  return i2.val;
}

/* ---- moments for the full stiffness (moduli_impl.h) ---------------------
 * 2 int_0^1 x^n sqrt(b + c x^2)_+ dx with the variables of setup():
 * kind 0: 2 sqrt(m) int x^n sqrt(b/m + c/m x^2) dx; kind 1: 2 sqrt(b)
 * x1^(n+1) int y^n sqrt(1 - y^2) dy; kind 2: sqrt(c) r^3 int sqrt(y)
 * x^(n-1) dy. */
struct moment {
  struct integrand f;
  int power;
};

static double
moment_y(double y, void *p)
{
  const struct moment *m = p;
  const struct integrand *f = &m->f;
  if (f->kind == 0) {
    double v = f->u + f->v * y * y;
    return v > 0 ? sqrt(v) * pow(y, m->power) : 0.0;
  }
  if (f->kind == 1)
    return y < 1 ? pow(y, m->power) * sqrt(1 - y * y) : 0.0;
  double x = sqrt(f->u + f->v * y);
  return (y > 0 ? sqrt(y) : 0.0) * pow(x, m->power - 1);
}

static int
gni_hertz_moment_quad_gsl(double b, double c, int power, double tol,
                          gn_result *r)
{
  struct moment mo;
  double pref[2], pre;
  int sing;
  if (!isfinite(b) || !isfinite(c) || power < 1) {
    set_nan(r);
    return GN_EDOM;
  }
  if (!setup(b, c, &mo.f, pref, &sing)) {
    r->val = r->err = 0;
    return GN_OK;
  }
  mo.power = power;
  if (mo.f.kind == 0)
    pre = pref[0];
  else if (mo.f.kind == 1)
    pre = 2 * sqrt(b) * pow(sqrt(mo.f.u), power + 1);
  else
    pre = pref[1];
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(QUAD_LIMIT);
  if (!w) {
    set_nan(r);
    return GN_ENOMEM;
  }
  double v = 0, e = 0;
  gsl_function F = { moment_y, &mo };
  int s = sing ? gsl_integration_qags(&F, 0, 1, 0.0, tol, QUAD_LIMIT, w, &v, &e)
               : gsl_integration_qag(&F, 0, 1, 0.0, tol, QUAD_LIMIT,
                                     GSL_INTEG_GAUSS21, w, &v, &e);
  gsl_integration_workspace_free(w);
  r->val = pre * v;
  r->err = pre * e + 2 * DBL_EPSILON * fabs(r->val)
           + underflow_err(b, c, r->val, 4);
  return map_gsl(s);
}

int
gni_hertz_moment_quad(double b, double c, int power, double tol, gn_result *r)
{
  gni_gsl_enter();
  int v = gni_hertz_moment_quad_gsl(b, c, power, tol, r);
  gni_gsl_leave();
  return v;
}
