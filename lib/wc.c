/* wc.c -- the Wyart-Cates model of dense frictional suspensions
 * (ramola-slides Eqs. 2-4, 7, 8; see gn_wc.h).
 *
 * With the stress ratio mu = sigma/P constant, Eq. 7 gives the flow curve
 *   gdot(sigma) = sigma (phi_J(sigma) - phi)^2 / (mu lambda),
 * and
 *   d ln gdot / d ln sigma = 1 + 2 sigma phi_J'(sigma) / (phi_J - phi),
 * with phi_J' = -(phi0 - phim) f'(sigma) < 0.  The DST boundary (Eq. 3,
 * d gdot/d sigma = 0) is where this vanishes; solved for phi it is the
 * closed form phi_DST = phi_J + 2 sigma phi_J'.  Root finding works in
 * x = ln sigma, where the flow curve is smooth over many decades; brackets
 * come from a scan on a log grid and are refined with GSL's Brent solver.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include <granum/gn_wc.h>
#include "core/gsl_impl.h"
#include "core/enum_impl.h"

void
gn_wc_params_init(gn_wc_params *p)
{
  p->phi0 = 0.64;
  p->phim = 0.58;
  p->sigma_star = 1.0;
  p->lambda = 1.0;
  p->mu = 1.0;
  p->fform = GN_WC_FFORM_EXP_INV;
}

static int
pos(double x)
{
  return isfinite(x) && x > 0;
}

int
gn_wc_params_check(const gn_wc_params *p)
{
  if (!pos(p->phim) || !pos(p->phi0) || !(p->phim < p->phi0)
      || !pos(p->sigma_star) || !pos(p->lambda) || !pos(p->mu)
      || (p->fform != GN_WC_FFORM_EXP_INV && p->fform != GN_WC_FFORM_ONE_EXP))
    return GN_EINVAL;
  return GN_OK;
}

GNI_ENUM_DEFINE(gn_wc_fform, "expinv", "oneexp")

int
gn_wc_fraction(const gn_wc_params *p, double sigma, double *f, double *dfds)
{
  if (gn_wc_params_check(p) != GN_OK)
    return GN_EINVAL;
  if (!pos(sigma))
    return GN_EDOM;
  double s = p->sigma_star;
  if (p->fform == GN_WC_FFORM_EXP_INV) {
    double x = s / sigma;
    double e = exp(-x);
    *f = e;
    if (dfds)
      *dfds = e * x / sigma; /* (s/sigma^2) e^(-s/sigma) */
  } else {
    double y = sigma / s;
    *f = -expm1(-y);
    if (dfds)
      *dfds = exp(-y) / s;
  }
  return GN_OK;
}

int
gn_wc_phij(const gn_wc_params *p, double sigma, double *phij)
{
  double f;
  int st = gn_wc_fraction(p, sigma, &f, NULL);
  if (st != GN_OK)
    return st;
  /* Eq. 8, written phi0 - (phi0 - phim) f: exact phi0 at f = 0 */
  *phij = p->phi0 - (p->phi0 - p->phim) * f;
  return GN_OK;
}

/* phi_J - phi and sigma phi_J' at sigma */
static int
gap(const gn_wc_params *p, double phi, double sigma, double *g, double *sdj)
{
  double f, df;
  int st = gn_wc_fraction(p, sigma, &f, &df);
  if (st != GN_OK)
    return st;
  double d = p->phi0 - p->phim;
  *g = (p->phi0 - phi) - d * f;
  *sdj = -d * sigma * df;
  return GN_OK;
}

int
gn_wc_pressure(const gn_wc_params *p, double phi, double gdot, double sigma,
               double *P)
{
  double g, sdj;
  int st = gap(p, phi, sigma, &g, &sdj);
  if (st != GN_OK)
    return st;
  if (!(g > 0) || !(gdot >= 0) || !isfinite(gdot) || !isfinite(phi))
    return GN_EDOM;
  *P = p->lambda * gdot / (g * g); /* Eq. 7 */
  return GN_OK;
}

int
gn_wc_rate(const gn_wc_params *p, double phi, double sigma, double *gdot,
           double *dgdot_ds)
{
  double g, sdj;
  int st = gap(p, phi, sigma, &g, &sdj);
  if (st != GN_OK)
    return st;
  if (!(g > 0) || !isfinite(phi))
    return GN_EDOM; /* shear jammed: no flowing state */
  double ml = p->mu * p->lambda;
  *gdot = sigma * g * g / ml;
  if (dgdot_ds)
    *dgdot_ds = g * (g + 2.0 * sdj) / ml;
  return GN_OK;
}

int
gn_wc_viscosity(const gn_wc_params *p, double phi, double sigma, double *eta)
{
  double g, sdj;
  int st = gap(p, phi, sigma, &g, &sdj);
  if (st != GN_OK)
    return st;
  if (!(g > 0) || !isfinite(phi))
    return GN_EDOM;
  *eta = p->mu * p->lambda / (g * g);
  return GN_OK;
}

int
gn_wc_dst_phi(const gn_wc_params *p, double sigma, double *phi)
{
  double pj, sdj; /* gap() at phi = 0: phi_J and sigma phi_J' */
  int st = gap(p, 0.0, sigma, &pj, &sdj);
  if (st != GN_OK)
    return st;
  *phi = pj + 2.0 * sdj;
  return GN_OK;
}

/* ---- root finding in x = ln sigma -------------------------------------------
 */

typedef struct {
  const gn_wc_params *p;
  double phi;
  double target; /* ln gdot target (stress roots) */
  int kind; /* 0: ln gdot - target, 1: d ln gdot/d ln sigma, 2: phi_J - phi */
  int bad;  /* set when evaluated outside the flowing region */
} rootctx;

static double
rootfn(double x, void *vp)
{
  rootctx *c = vp;
  double sigma = exp(x), g, sdj;
  if (gap(c->p, c->phi, sigma, &g, &sdj) != GN_OK) {
    c->bad = 1;
    return GSL_NAN;
  }
  if (c->kind == 2)
    return g;
  if (!(g > 0)) {
    c->bad = 1;
    return GSL_NAN;
  }
  if (c->kind == 1)
    return 1.0 + 2.0 * sdj / g;
  double ml = c->p->mu * c->p->lambda;
  return x + 2.0 * log(g) - log(ml) - c->target;
}

static int
brent_gsl(rootctx *c, double lo, double hi, double *x)
{
  gsl_function F = { rootfn, c };
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s)
    return GN_ENOMEM;
  int st = gsl_root_fsolver_set(s, &F, lo, hi);
  if (st != GSL_SUCCESS) {
    gsl_root_fsolver_free(s);
    return GN_ESOLVER;
  }
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
    if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS || c->bad) {
      gsl_root_fsolver_free(s);
      return GN_ESOLVER;
    }
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
                                    gsl_root_fsolver_x_upper(s), 1e-14, 1e-14);
  }
  *x = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  return status == GSL_SUCCESS ? GN_OK : GN_EMAXITER;
}

static int
brent(rootctx *c, double lo, double hi, double *x)
{
  gni_gsl_enter();
  int v = brent_gsl(c, lo, hi, x);
  gni_gsl_leave();
  return v;
}

/* The largest flowing stress: sigma_SJ when phi > phim, else +inf. */
static double
flow_limit(const gn_wc_params *p, double phi)
{
  double s;
  if (phi > p->phim && gn_wc_jamming_stress(p, phi, &s) == GN_OK)
    return s;
  return INFINITY;
}

/* s * rootfn, for the minimizer */
typedef struct {
  rootctx *c;
  double sign;
} minctx;

static double
minfn(double x, void *vp)
{
  minctx *m = vp;
  return m->sign * rootfn(x, m->c);
}

/* Minimize sign * f over [a, b] from x0 (f(x0) below both ends); the
 * position and value of the minimum. */
static int
minimize_gsl(rootctx *c, double sign, double a, double x0, double b, double *xm,
             double *fm)
{
  minctx m = { c, sign };
  gsl_function F = { minfn, &m };
  gsl_min_fminimizer *s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  if (!s)
    return GN_ENOMEM;
  if (gsl_min_fminimizer_set(s, &F, x0, a, b) != GSL_SUCCESS) {
    gsl_min_fminimizer_free(s);
    return GN_ESOLVER;
  }
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
    if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS || c->bad) {
      gsl_min_fminimizer_free(s);
      return GN_ESOLVER;
    }
    /* stop early once the minimum is below zero: a sign change exists */
    if (gsl_min_fminimizer_f_minimum(s) < 0)
      break;
    status = gsl_min_test_interval(gsl_min_fminimizer_x_lower(s),
                                   gsl_min_fminimizer_x_upper(s), 1e-13, 0);
  }
  *xm = gsl_min_fminimizer_x_minimum(s);
  *fm = gsl_min_fminimizer_f_minimum(s);
  gsl_min_fminimizer_free(s);
  return GN_OK;
}

static int
minimize(rootctx *c, double sign, double a, double x0, double b, double *xm,
         double *fm)
{
  gni_gsl_enter();
  int v = minimize_gsl(c, sign, a, x0, b, xm, fm);
  gni_gsl_leave();
  return v;
}

static int
cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* All roots of rootfn in [slo, shi] (restricted to the flowing region): a
 * scan of n_scan points in ln sigma brackets the sign changes; where the
 * samples come close to zero without changing sign (a local minimum of |f|
 * between two samples), Brent minimisation looks for a dip through zero --
 * two roots closer together than the scan step, as at the onset of DST --
 * and brackets them too.  Each bracket is refined by Brent's method. */
static int
scan_roots(rootctx *c, double slo, double shi, size_t n_scan, double *roots,
           size_t max_roots, size_t *n)
{
  *n = 0;
  if (gn_wc_params_check(c->p) != GN_OK)
    return GN_EINVAL;
  if (!pos(slo) || !pos(shi) || !(slo < shi) || n_scan < 3 || !isfinite(c->phi))
    return GN_EDOM;
  if (!(c->phi < c->p->phi0))
    return GN_EDOM; /* jammed at every stress */
  double lim = flow_limit(c->p, c->phi);
  if (lim <= slo)
    return GN_EDOM;
  /* stay strictly inside the flowing region */
  double xhi = log(shi), xlo = log(slo);
  if (lim < shi)
    xhi = log(lim) - 1e-9;
  double *xs = malloc(n_scan * sizeof *xs), *fs = malloc(n_scan * sizeof *fs);
  size_t cap = 2 * n_scan + 2, nr = 0;
  double *found = malloc(cap * sizeof *found);
  int st = GN_OK;
  if (!xs || !fs || !found) {
    st = GN_ENOMEM;
    goto out;
  }
  for (size_t k = 0; k < n_scan; k++) {
    xs[k] = xlo + (xhi - xlo) * (double)k / (double)(n_scan - 1);
    fs[k] = rootfn(xs[k], c);
    if (c->bad) {
      st = GN_EDOM;
      goto out;
    }
    if (fs[k] == 0.0)
      found[nr++] = xs[k];
  }
  for (size_t k = 1; k < n_scan && st == GN_OK; k++) {
    if (fs[k - 1] != 0.0 && fs[k] != 0.0 && (fs[k - 1] < 0) != (fs[k] < 0)) {
      double xr;
      if ((st = brent(c, xs[k - 1], xs[k], &xr)) == GN_OK)
        found[nr++] = xr;
    } else if (k + 1 < n_scan && fs[k] != 0.0 && (fs[k - 1] < 0) == (fs[k] < 0)
               && (fs[k + 1] < 0) == (fs[k] < 0)
               && fabs(fs[k]) < fabs(fs[k - 1])
               && fabs(fs[k]) < fabs(fs[k + 1])) {
      double sign = fs[k] > 0 ? 1.0 : -1.0, xm, fm;
      if ((st = minimize(c, sign, xs[k - 1], xs[k], xs[k + 1], &xm, &fm))
          != GN_OK)
        break;
      if (fm < 0) {
        double xa, xb;
        if ((st = brent(c, xs[k - 1], xm, &xa)) == GN_OK
            && (st = brent(c, xm, xs[k + 1], &xb)) == GN_OK) {
          found[nr++] = xa;
          found[nr++] = xb;
        }
      }
    }
  }
  if (st == GN_OK) {
    qsort(found, nr, sizeof *found, cmp_double);
    for (size_t k = 0; k < nr; k++) {
      if (*n < max_roots)
        roots[*n] = exp(found[k]);
      (*n)++;
    }
    if (*n > max_roots)
      *n = max_roots;
  }
out:
  free(xs);
  free(fs);
  free(found);
  return st;
}

int
gn_wc_stress_roots(const gn_wc_params *p, double phi, double gdot, double slo,
                   double shi, size_t n_scan, double *roots, size_t max_roots,
                   size_t *n)
{
  *n = 0;
  if (!pos(gdot))
    return GN_EDOM;
  rootctx c = { p, phi, log(gdot), 0, 0 };
  return scan_roots(&c, slo, shi, n_scan, roots, max_roots, n);
}

int
gn_wc_dst_stresses(const gn_wc_params *p, double phi, double slo, double shi,
                   size_t n_scan, double *roots, size_t max_roots, size_t *n)
{
  rootctx c = { p, phi, 0, 1, 0 };
  return scan_roots(&c, slo, shi, n_scan, roots, max_roots, n);
}

int
gn_wc_jamming_stress(const gn_wc_params *p, double phi, double *sigma)
{
  if (gn_wc_params_check(p) != GN_OK)
    return GN_EINVAL;
  if (!(phi > p->phim && phi < p->phi0))
    return GN_EDOM;
  rootctx c = { p, phi, 0, 2, 0 };
  /* phi_J - phi decreases monotonically in sigma from phi0 - phi > 0 to
   * phim - phi < 0: one root.  Bracket in ln sigma over 600 e-folds either
   * side of sigma_star (f underflows/saturates cleanly there). */
  double xs = log(p->sigma_star);
  double lo = xs - 600.0, hi = xs + 600.0;
  double flo = rootfn(lo, &c), fhi = rootfn(hi, &c);
  if (c.bad)
    return GN_EDOM;
  if (!(flo > 0) || !(fhi < 0))
    return GN_ERANGE;
  double x;
  int st = brent(&c, lo, hi, &x);
  if (st != GN_OK)
    return st;
  *sigma = exp(x);
  return GN_OK;
}

int
gn_wc_eta_mu_e(double K, double mu, double muc, gn_result *r)
{
  if (!pos(K) || !isfinite(mu) || !(muc >= 0) || !isfinite(muc)
      || !(mu > muc)) {
    r->val = r->err = NAN;
    return GN_EDOM;
  }
  /* mu - muc is exact when muc <= mu <= 2 muc (Sterbenz); otherwise its
   * rounding is eps |mu - muc|.  Five rounded operations in all. */
  double d = mu - muc;
  r->val = K * mu / (d * d);
  r->err = 6.0 * DBL_EPSILON * fabs(r->val);
  return GN_OK;
}

int
gn_wc_dst_mu_rhs(double mu, double muc, double *rhs)
{
  if (!isfinite(mu) || !(muc >= 0) || !isfinite(muc) || !(mu > muc))
    return GN_EDOM;
  *rhs = (mu - muc) / (mu + muc);
  return GN_OK;
}
