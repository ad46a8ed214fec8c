/* fit.c -- least-squares fits of the jamming and state laws (gn_fit.h).
 *
 * One model function per law evaluates the law with the full parameter
 * vector; the fit varies the free subset.  Nonlinear: GSL multifit_nlinear
 * (trust region, Levenberg-Marquardt, More scaling, forward-difference
 * Jacobian), covariance by gsl_multifit_nlinear_covar.  Linear in the free
 * parameters: the design matrix is built from the model itself (column j =
 * model(e_j) - model(0), exact for a law linear in those parameters) and
 * solved with LAPACKE_dgels; cov = R^-1 R^-T (LAPACKE_dtrtri).
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <lapacke.h>

#include <granum/gn_fit.h>
#include "core/gsl_impl.h"
#include "core/enum_impl.h"

/* the variance inflation factor above which a parameter with an error
 * larger than max_rel_err x |value| is ill-determined (gn_fit) */
#define VIF_MAX 100.0

static const size_t law_npar[GN_FIT_NLAWS] = { 3, 4, 3, 2, 3, 4 };
static const char *const par_names[GN_FIT_NLAWS][GN_FIT_MAXPAR]
    = { { "nuc", "p0", "gamma_p", NULL },  { "nuc", "C0", "C1", "alpha" },
        { "nuc", "phi_c", "phi_v", NULL }, { "nuc0", "nuc_inf", NULL, NULL },
        { "Qmax", "Q0", "beta", NULL },    { "nuc", "Qmax", "Qv", "alpha" } };

GNI_ENUM_DEFINE(gn_fit_law, "pstar", "cstar", "rattlers", "nuc-w", "evolution",
                "qlaw")

size_t
gn_fit_law_npar(gn_fit_law law)
{
  return (unsigned)law < GN_FIT_NLAWS ? law_npar[law] : 0;
}

const char *
gn_fit_law_parname(gn_fit_law law, size_t k)
{
  return (unsigned)law < GN_FIT_NLAWS && k < law_npar[law] ? par_names[law][k]
                                                           : NULL;
}

int
gn_fit_law_parindex(gn_fit_law law, const char *name)
{
  for (size_t k = 0; k < gn_fit_law_npar(law); k++)
    if (name && strcmp(name, par_names[law][k]) == 0)
      return (int)k;
  return -1;
}

void
gn_fit_opts_init(gn_fit_law law, gn_fit_opts *o)
{
  for (int k = 0; k < GN_FIT_MAXPAR; k++)
    o->value[k] = NAN;
  o->maxiter = 200;
  o->max_rel_err = 1.0;
  o->xtol = 1e-12;
  o->gtol = 1e-12;
  o->nonlinear = 0;
  switch (law) {
  case GN_FIT_LAW_PSTAR:
    o->free_mask = 0x7;
    break;
  case GN_FIT_LAW_CSTAR:
    o->free_mask = 0x4; /* C1 */
    o->value[1] = 6.0;  /* C0: isostatic, frictionless */
    o->value[3] = 0.60; /* alpha, kumar-2014 */
    break;
  case GN_FIT_LAW_RATTLERS:
    o->free_mask = 0x6;
    break;
  case GN_FIT_LAW_NUC_W:
    o->free_mask = 0x3;
    break;
  case GN_FIT_LAW_EVOLUTION:
    o->free_mask = 0x7;
    break;
  case GN_FIT_LAW_QLAW:
    o->free_mask = 0xe;
    break;
  default:
    o->free_mask = 0;
    break;
  }
}

/* ---- the laws ------------------------------------------------------------ */

static int
model(gn_fit_law law, const double *p, double x, double z, double *y)
{
  double v = NAN;
  switch (law) {
  case GN_FIT_LAW_PSTAR:
    if (p[0] > 0 && x > 0) {
      /* below jamming (X < 0) the packing carries no pressure: p = 0, as
       * cstar takes (nu/nuc - 1)_+, so that unjammed points (p = 0) of a
       * compression can stay in the data */
      double X = log(x / p[0]);
      v = X > 0 ? p[1] * X * (1.0 - p[2] * X) * x * z / p[0] : 0.0;
    }
    break;
  case GN_FIT_LAW_CSTAR:
    if (p[0] > 0) {
      double u = (x - p[0]) / p[0];
      v = p[1] + p[2] * pow(u > 0 ? u : 0.0, p[3]);
    }
    break;
  case GN_FIT_LAW_RATTLERS:
    if (p[0] > 0)
      v = p[1] * exp(-p[2] * (x - p[0]) / p[0]);
    break;
  case GN_FIT_LAW_NUC_W:
    if (x >= 1) {
      double iw = 1.0 / x, t = iw * iw * (3.0 - 2.0 * iw);
      v = p[1] - (p[1] - p[0]) * t;
    }
    break;
  case GN_FIT_LAW_EVOLUTION:
    v = p[1] - (p[0] - p[1]) * expm1(-p[2] * x);
    break;
  case GN_FIT_LAW_QLAW:
    if (p[0] > 0)
      v = p[1] + p[2] * exp(-p[3] * (x - p[0]) / p[0]);
    break;
  }
  *y = v;
  return isfinite(v) ? GN_OK : GN_EDOM;
}

int
gn_fit_eval(const gn_fit_result *r, double x, double z, double *y)
{
  if ((unsigned)r->law >= GN_FIT_NLAWS || r->status != GN_OK) {
    *y = NAN;
    return GN_EINVAL;
  }
  return model(r->law, r->par, x, z, y);
}

/* ---- the fit ------------------------------------------------------------- */

typedef struct {
  gn_fit_law law;
  const gn_fit_data *d;
  double p[GN_FIT_MAXPAR]; /* full vector; free entries overwritten */
  int idx[GN_FIT_MAXPAR];  /* free parameter j -> index in p */
  size_t nfree;
  gn_errctx *e; /* the caller's, may be NULL */
} fitctx;

static int
resid(const gsl_vector *x, void *vp, gsl_vector *f)
{
  fitctx *c = vp;
  double p[GN_FIT_MAXPAR];
  memcpy(p, c->p, sizeof p);
  for (size_t j = 0; j < c->nfree; j++)
    p[c->idx[j]] = gsl_vector_get(x, j);
  for (size_t i = 0; i < c->d->n; i++) {
    double y;
    if (model(c->law, p, c->d->x[i], c->d->z ? c->d->z[i] : 0.0, &y) != GN_OK)
      return GSL_EDOM;
    double s = c->d->sigma ? c->d->sigma[i] : 1.0;
    gsl_vector_set(f, i, (y - c->d->y[i]) / s);
  }
  return GSL_SUCCESS;
}

/* Least-squares line b + s t through (t_i, v_i); 0 on success. */
static int
line(const double *t, const double *v, size_t n, double *b, double *s)
{
  double st = 0, sv = 0, stt = 0, stv = 0;
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (isfinite(t[i]) && isfinite(v[i])) {
      st += t[i];
      sv += v[i];
      stt += t[i] * t[i];
      stv += t[i] * v[i];
      m++;
    }
  double den = (double)m * stt - st * st;
  if (m < 2 || !(fabs(den) > 0))
    return -1;
  *s = ((double)m * stv - st * sv) / den;
  *b = (sv - *s * st) / (double)m;
  return isfinite(*s) && isfinite(*b) ? 0 : -1;
}

/* Automatic starting values for the free parameters left NaN. */
static int
start_values(gn_fit_law law, const gn_fit_data *d, double *p, unsigned mask)
{
  size_t n = d->n;
  double *t = malloc(n * sizeof *t), *v = malloc(n * sizeof *v);
  if (!t || !v) {
    free(t);
    free(v);
    return GN_ENOMEM;
  }
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  size_t imin = 0, imax = 0;
  for (size_t i = 0; i < n; i++) {
    if (d->x[i] < xmin) {
      xmin = d->x[i];
      imin = i;
    }
    if (d->x[i] > xmax) {
      xmax = d->x[i];
      imax = i;
    }
    ymin = fmin(ymin, d->y[i]);
    ymax = fmax(ymax, d->y[i]);
  }
#define AUTO(k) (((mask >> (k)) & 1u) && isnan(p[k]))
  double b, s;
  switch (law) {
  case GN_FIT_LAW_PSTAR:
    /* q = p/(nu C) ~ (p0/nuc)(ln nu - ln nuc) for small strains */
    for (size_t i = 0; i < n; i++) {
      t[i] = d->x[i] > 0 ? log(d->x[i]) : NAN;
      v[i] = d->z && d->z[i] > 0 ? d->y[i] / (d->x[i] * d->z[i]) : NAN;
    }
    if (line(t, v, n, &b, &s) == 0 && s > 0) {
      double nuc = exp(-b / s);
      if (AUTO(0))
        p[0] = nuc;
      if (AUTO(1))
        p[1] = s * (isnan(p[0]) ? nuc : p[0]);
    }
    if (AUTO(0))
      p[0] = 0.99 * xmin;
    if (AUTO(1))
      p[1] = 0.04;
    if (AUTO(2))
      p[2] = 0.0;
    break;
  case GN_FIT_LAW_CSTAR:
    if (AUTO(0))
      p[0] = 0.99 * xmin;
    if (AUTO(1))
      p[1] = 6.0;
    if (AUTO(3))
      p[3] = 0.6;
    if (AUTO(2)) {
      double num = 0, den = 0;
      for (size_t i = 0; i < n; i++) {
        double u = (d->x[i] - p[0]) / p[0];
        if (u > 0) {
          double g = pow(u, p[3]);
          num += g * (d->y[i] - p[1]);
          den += g * g;
        }
      }
      p[2] = den > 0 ? num / den : 8.0;
    }
    break;
  case GN_FIT_LAW_RATTLERS:
    if (AUTO(0))
      p[0] = 0.99 * xmin;
    for (size_t i = 0; i < n; i++) {
      t[i] = (d->x[i] - p[0]) / p[0];
      v[i] = d->y[i] > 0 ? log(d->y[i]) : NAN;
    }
    if (line(t, v, n, &b, &s) == 0) {
      if (AUTO(1))
        p[1] = exp(b);
      if (AUTO(2))
        p[2] = -s;
    }
    if (AUTO(1))
      p[1] = ymax;
    if (AUTO(2))
      p[2] = 10.0;
    break;
  case GN_FIT_LAW_NUC_W:
    if (AUTO(0))
      p[0] = ymin;
    if (AUTO(1))
      p[1] = ymax;
    break;
  case GN_FIT_LAW_EVOLUTION: {
    double q0 = d->y[imin], qm = d->y[imax];
    if (AUTO(0))
      p[0] = qm;
    if (AUTO(1))
      p[1] = q0;
    if (AUTO(2)) {
      /* the first strain where Q has covered half of Q0 -> Qmax:
       * beta = ln 2 / eps_half */
      double half = 0.5 * (p[0] + p[1]), eh = NAN;
      for (size_t i = 0; i < n; i++)
        if ((p[0] > p[1] ? d->y[i] >= half : d->y[i] <= half) && d->x[i] > xmin
            && (isnan(eh) || d->x[i] < eh))
          eh = d->x[i];
      p[2] = isfinite(eh) && eh > xmin ? log(2.0) / (eh - xmin)
                                       : 5.0 / (xmax - xmin);
    }
    break;
  }
  case GN_FIT_LAW_QLAW:
    if (AUTO(0))
      p[0] = 0.99 * xmin;
    if (AUTO(1))
      p[1] = ymin - 0.01 * fabs(ymax - ymin);
    for (size_t i = 0; i < n; i++) {
      t[i] = (d->x[i] - p[0]) / p[0];
      v[i] = d->y[i] - p[1] > 0 ? log(d->y[i] - p[1]) : NAN;
    }
    if (line(t, v, n, &b, &s) == 0) {
      if (AUTO(2))
        p[2] = exp(b);
      if (AUTO(3))
        p[3] = -s;
    }
    if (AUTO(2))
      p[2] = ymax - ymin;
    if (AUTO(3))
      p[3] = 5.0;
    break;
  }
#undef AUTO
  free(t);
  free(v);
  return GN_OK;
}

/* a failed fit: the status and message into e (the datum r->bad_point,
 * 1-based, as its line), NaN for every fitted value */
static int
fail(gn_fit_result *r, gn_errctx *e, int status, const char *fmt,
     const char *arg)
{
  char msg[GN_ERRCTX_MSGLEN];
  r->status = status;
  snprintf(msg, sizeof msg, fmt, arg ? arg : "");
  gn_error_set(e, status, NULL,
               r->bad_point == (size_t)-1 ? 0 : (long)r->bad_point + 1, "%s",
               msg);
  for (size_t k = 0; k < GN_FIT_MAXPAR; k++) {
    if ((r->free_mask >> k) & 1u)
      r->par[k] = NAN;
    r->err[k] = NAN;
  }
  r->chi2 = r->chi2_dof = NAN;
  return status;
}

/* the law's domain for the fitted parameters */
static const char *
out_of_domain(gn_fit_law law, const double *p)
{
  switch (law) {
  case GN_FIT_LAW_PSTAR:
  case GN_FIT_LAW_RATTLERS:
  case GN_FIT_LAW_QLAW:
    return p[0] > 0 ? NULL : "nuc <= 0";
  case GN_FIT_LAW_CSTAR:
    return !(p[0] > 0) ? "nuc <= 0" : !(p[3] > 0) ? "alpha <= 0" : NULL;
  case GN_FIT_LAW_EVOLUTION:
    return p[2] >= 0 ? NULL : "beta < 0 (a law that diverges)";
  default:
    return NULL;
  }
}

static int
is_linear(gn_fit_law law, unsigned mask)
{
  switch (law) {
  case GN_FIT_LAW_NUC_W:
    return 1;
  case GN_FIT_LAW_CSTAR:
    return (mask & 0x9u) == 0; /* nuc, alpha held */
  case GN_FIT_LAW_QLAW:
    return (mask & 0x9u) == 0;
  default:
    return 0;
  }
}

static int
fit_linear(fitctx *c, gn_fit_result *r)
{
  const gn_fit_data *d = c->d;
  size_t n = d->n, m = c->nfree;
  double *A = malloc(n * m * sizeof *A), *b = malloc(n * sizeof *b);
  if (!A || !b) {
    free(A);
    free(b);
    return fail(r, c->e, GN_ENOMEM, "out of memory%s", NULL);
  }
  int st = GN_OK;
  for (size_t i = 0; i < n && st == GN_OK; i++) {
    double p0[GN_FIT_MAXPAR], y0, yj;
    memcpy(p0, c->p, sizeof p0);
    for (size_t j = 0; j < m; j++)
      p0[c->idx[j]] = 0.0;
    double zi = d->z ? d->z[i] : 0.0, s = d->sigma ? d->sigma[i] : 1.0;
    st = model(c->law, p0, d->x[i], zi, &y0);
    for (size_t j = 0; j < m && st == GN_OK; j++) {
      double pj[GN_FIT_MAXPAR];
      memcpy(pj, p0, sizeof pj);
      pj[c->idx[j]] = 1.0;
      st = model(c->law, pj, d->x[i], zi, &yj);
      A[i * m + j] = (yj - y0) / s;
    }
    b[i] = (d->y[i] - y0) / s;
  }
  if (st != GN_OK) {
    free(A);
    free(b);
    return fail(r, c->e, GN_EDOM, "the law is not finite at a data point%s",
                NULL);
  }
  double chi2 = 0, x[GN_FIT_MAXPAR], cov[GN_FIT_MAXPAR * GN_FIT_MAXPAR];
  st = gn_fit_lsq(n, m, A, b, x, cov, &chi2);
  free(A);
  free(b);
  if (st == GN_ESING)
    return fail(r, c->e, GN_ESING,
                "the data do not determine the parameters (design matrix "
                "numerically rank-deficient)%s",
                NULL);
  if (st != GN_OK)
    return fail(r, c->e, st, "linear least squares (LAPACKE) failed%s", NULL);
  r->chi2 = chi2;
  r->dof = n - m;
  r->chi2_dof = chi2 / (double)r->dof;
  double scale = d->sigma ? 1.0 : r->chi2_dof;
  for (size_t j = 0; j < m; j++)
    c->p[c->idx[j]] = x[j];
  for (size_t j = 0; j < m; j++)
    for (size_t k = 0; k < m; k++)
      r->cov[c->idx[j]][c->idx[k]] = cov[j * m + k] * scale;
  r->linear = 1;
  return GN_OK;
}

/* The extreme singular values of J with its columns scaled to unit norm
 * (a column of zeros stays zero); 0, or -1 without memory. */
static int
scaled_sv_ratio(const gsl_matrix *J, double *smin, double *smax)
{
  size_t n = J->size1, m = J->size2;
  gsl_matrix *A = gsl_matrix_alloc(n, m);
  gsl_matrix *V = gsl_matrix_alloc(m, m);
  gsl_vector *S = gsl_vector_alloc(m);
  gsl_vector *work = gsl_vector_alloc(m);
  int rc = -1;
  if (A && V && S && work) {
    gsl_matrix_memcpy(A, J);
    for (size_t j = 0; j < m; j++) {
      gsl_vector_view col = gsl_matrix_column(A, j);
      double nrm = gsl_blas_dnrm2(&col.vector);
      if (nrm > 0 && isfinite(nrm))
        gsl_vector_scale(&col.vector, 1.0 / nrm);
    }
    *smin = *smax = 0;
    if (gsl_linalg_SV_decomp(A, V, S, work) == GSL_SUCCESS) {
      *smax = gsl_vector_max(S);
      *smin = gsl_vector_min(S);
    }
    rc = 0;
  }
  if (A)
    gsl_matrix_free(A);
  if (V)
    gsl_matrix_free(V);
  if (S)
    gsl_vector_free(S);
  if (work)
    gsl_vector_free(work);
  return rc;
}

static int
fit_nonlinear_gsl(fitctx *c, const gn_fit_opts *o, gn_fit_result *r)
{
  const gn_fit_data *d = c->d;
  size_t n = d->n, m = c->nfree;
  gsl_multifit_nlinear_fdf fdf;
  memset(&fdf, 0, sizeof fdf);
  fdf.f = resid;
  fdf.df = NULL; /* forward differences */
  fdf.fvv = NULL;
  fdf.n = n;
  fdf.p = m;
  fdf.params = c;
  gsl_multifit_nlinear_parameters prm
      = gsl_multifit_nlinear_default_parameters();
  prm.trs = gsl_multifit_nlinear_trs_lm;
  prm.scale = gsl_multifit_nlinear_scale_more;
  gsl_multifit_nlinear_workspace *w
      = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, n, m);
  gsl_vector *x0 = gsl_vector_alloc(m);
  gsl_matrix *cov = gsl_matrix_alloc(m, m);
  if (!w || !x0 || !cov) {
    if (w)
      gsl_multifit_nlinear_free(w);
    if (x0)
      gsl_vector_free(x0);
    if (cov)
      gsl_matrix_free(cov);
    return fail(r, c->e, GN_ENOMEM, "out of memory%s", NULL);
  }
  for (size_t j = 0; j < m; j++)
    gsl_vector_set(x0, j, c->p[c->idx[j]]);
  int st = GN_OK;
  int gs = gsl_multifit_nlinear_init(x0, &fdf, w);
  if (gs == GSL_EDOM) {
    st = fail(r, c->e, GN_EDOM,
              "the law is not finite at the starting point (give other "
              "starting values)%s",
              NULL);
    goto out;
  }
  if (gs != GSL_SUCCESS) {
    st = fail(r, c->e, GN_ESOLVER, "gsl_multifit_nlinear_init failed%s", NULL);
    goto out;
  }
  int info = 0;
  gs = gsl_multifit_nlinear_driver(o->maxiter, o->xtol, o->gtol, 0.0, NULL,
                                   NULL, &info, w);
  r->iter = gsl_multifit_nlinear_niter(w);
  gsl_vector *xs = gsl_multifit_nlinear_position(w);
  gsl_vector *fs = gsl_multifit_nlinear_residual(w);
  double chi2;
  if (gsl_blas_ddot(fs, fs, &chi2) != GSL_SUCCESS || !isfinite(chi2)) {
    st = fail(r, c->e, GN_ESOLVER, "the residuals are not finite%s", NULL);
    goto out;
  }
  for (size_t j = 0; j < m; j++)
    c->p[c->idx[j]] = gsl_vector_get(xs, j);
  if (gs == GSL_EMAXITER) {
    char it[32];
    snprintf(it, sizeof it, "%zu", o->maxiter);
    st = fail(r, c->e, GN_EMAXITER,
              "no convergence within %s iterations (try other starting "
              "values or more iterations)",
              it);
    goto out;
  }
  if (gs == GSL_ENOPROG) {
    /* no further progress: accept only at a stationary point, i.e. when
     * the scaled gradient J^T f is negligible against chi2 */
    gsl_vector *g = gsl_vector_alloc(m);
    double gmax = INFINITY;
    if (g
        && gsl_blas_dgemv(CblasTrans, 1.0, gsl_multifit_nlinear_jac(w), fs, 0.0,
                          g)
               == GSL_SUCCESS) {
      gmax = 0;
      for (size_t j = 0; j < m; j++)
        gmax = fmax(gmax, fabs(gsl_vector_get(g, j))
                              * fmax(fabs(gsl_vector_get(xs, j)), 1.0));
    }
    if (g)
      gsl_vector_free(g);
    if (!(gmax <= 1e-6 * fmax(chi2, DBL_MIN))) {
      st = fail(r, c->e, GN_ESOLVER,
                "the solver made no progress away from a non-stationary "
                "point (try other starting values)%s",
                NULL);
      goto out;
    }
  } else if (gs == GSL_EDOM) {
    st = fail(r, c->e, GN_EDOM, "the law became undefined during the fit%s",
              NULL);
    goto out;
  } else if (gs != GSL_SUCCESS) {
    st = fail(r, c->e, GN_ESOLVER, "gsl_multifit_nlinear_driver: %s",
              gsl_strerror(gs));
    goto out;
  }
  const char *dom = out_of_domain(c->law, c->p);
  if (dom) {
    st = fail(r, c->e, GN_EDOM,
              "the fit converged outside the law's domain: %s (try other "
              "starting values)",
              dom);
    goto out;
  }
  /* the data must determine every free parameter: the Jacobian, its
   * columns scaled to unit length, must have full rank.  Its smallest
   * singular value over the largest is ~1e-8 for parameters the data
   * cannot tell apart (the forward differences' noise: e.g. pstar on a
   * constant nu, where only p0 x (1 - gamma_p x)/nuc is seen: 1.3e-9), >= 0.03
   * in every nonlinear fit of the tests; 1e-6 is the line between. */
  if (m > 1) {
    double smin = 0, smax = 0;
    if (scaled_sv_ratio(gsl_multifit_nlinear_jac(w), &smin, &smax) != 0) {
      st = fail(r, c->e, GN_ENOMEM, "out of memory%s", NULL);
      goto out;
    }
    if (!(smin > 1e-6 * smax)) {
      char why[200];
      snprintf(why, sizeof why,
               "the data do not determine the %zu free parameters together "
               "(the scaled Jacobian's singular values span %.3g: e.g. every "
               "abscissa equal); hold some with --fix",
               m, smax / fmax(smin, DBL_MIN));
      st = fail(r, c->e, GN_ESING, "%s", why);
      goto out;
    }
  }
  gs = gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 1e-13, cov);
  if (gs != GSL_SUCCESS) {
    st = fail(r, c->e, GN_ESOLVER, "gsl_multifit_nlinear_covar: %s",
              gsl_strerror(gs));
    goto out;
  }
  r->chi2 = chi2;
  r->dof = n - m;
  r->chi2_dof = chi2 / (double)r->dof;
  double scale = d->sigma ? 1.0 : r->chi2_dof;
  for (size_t j = 0; j < m; j++) {
    double cjj = gsl_matrix_get(cov, j, j);
    if (!(cjj > 0) || !isfinite(cjj)) {
      st = fail(r, c->e, GN_ESING,
                "the data do not determine parameter '%s' (singular J^T J)",
                par_names[c->law][c->idx[j]]);
      goto out;
    }
    for (size_t k = 0; k < m; k++)
      r->cov[c->idx[j]][c->idx[k]] = gsl_matrix_get(cov, j, k) * scale;
  }
out:
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x0);
  gsl_matrix_free(cov);
  return st;
}

static int
fit_nonlinear(fitctx *c, const gn_fit_opts *o, gn_fit_result *r)
{
  gni_gsl_enter();
  int v = fit_nonlinear_gsl(c, o, r);
  gni_gsl_leave();
  return v;
}

/* The law's domain in x (and z = C for pstar): NULL, or what is wrong. */
static const char *
datum_outside(gn_fit_law law, double x, double z)
{
  switch (law) {
  case GN_FIT_LAW_PSTAR:
    return !(x > 0) ? "nu <= 0" : !(z >= 0) ? "C < 0" : NULL;
  case GN_FIT_LAW_NUC_W:
    return x >= 1 ? NULL : "w < 1 (Eq. 11 needs w = r_max/r_min >= 1)";
  case GN_FIT_LAW_EVOLUTION:
    return x >= 0 ? NULL : "eps_dev < 0 (Eqs. 16, 17 start at eps_dev = 0)";
  default:
    return NULL;
  }
}

/* The variance inflation factors of the m free parameters idx[] of the
 * covariance r->cov: vif[j] = (P^-1)_jj of their correlation matrix P (1: the
 * parameter is uncorrelated with the others; cov_jj / vif[j] is its
 * variance with the others held).  Cholesky P = L L^T, (P^-1)_jj =
 * |L^-1 e_j|^2; a P that is not numerically positive definite gives
 * INFINITY. */
static void
variance_inflation(const gn_fit_result *r, const int *idx, size_t m,
                   double *vif)
{
  double L[GN_FIT_MAXPAR][GN_FIT_MAXPAR] = { { 0 } };
  int pd = 1;
  for (size_t i = 0; i < m && pd; i++)
    for (size_t j = 0; j <= i && pd; j++) {
      double pij = r->cov[idx[i]][idx[j]]
                   / sqrt(r->cov[idx[i]][idx[i]] * r->cov[idx[j]][idx[j]]);
      for (size_t k = 0; k < j; k++)
        pij -= L[i][k] * L[j][k];
      if (i == j) {
        if (!(pij > 1e-15)) /* P = 1 on the diagonal: pivots relative to 1 */
          pd = 0;
        else
          L[i][i] = sqrt(pij);
      } else
        L[i][j] = pij / L[j][j];
    }
  for (size_t j = 0; j < m; j++) {
    if (!pd) {
      vif[j] = INFINITY;
      continue;
    }
    double y[GN_FIT_MAXPAR], s = 0; /* L y = e_j */
    for (size_t i = 0; i < m; i++) {
      double v = i == j ? 1.0 : 0.0;
      for (size_t k = 0; k < i; k++)
        v -= L[i][k] * y[k];
      y[i] = v / L[i][i];
      s += y[i] * y[i];
    }
    vif[j] = s;
  }
}

int
gn_fit(gn_fit_law law, const gn_fit_data *d, const gn_fit_opts *o,
       gn_fit_result *r, gn_errctx *e)
{
  memset(r, 0, sizeof *r);
  gn_errctx_clear(e);
  r->law = law;
  r->bad_point = (size_t)-1;
  if ((unsigned)law >= GN_FIT_NLAWS)
    return fail(r, e, GN_EINVAL, "unknown law%s", NULL);
  gn_fit_opts defaults;
  if (!o) { /* NULL options: the law's defaults (HACKING, section 5) */
    gn_fit_opts_init(law, &defaults);
    o = &defaults;
  }
  size_t np = law_npar[law];
  r->npar = np;
  unsigned mask = o->free_mask & ((1u << np) - 1u);
  r->free_mask = mask;
  for (size_t k = 0; k < GN_FIT_MAXPAR; k++)
    r->par[k] = k < np ? o->value[k] : NAN;
  fitctx c;
  c.law = law;
  c.d = d;
  c.e = e;
  c.nfree = 0;
  for (size_t k = 0; k < np; k++)
    if ((mask >> k) & 1u)
      c.idx[c.nfree++] = (int)k;
  if (c.nfree == 0)
    return fail(r, e, GN_EINVAL, "no free parameter%s", NULL);
  if (!(o->max_rel_err > 0))
    return fail(r, e, GN_EINVAL, "max_rel_err is not > 0%s", NULL);
  if (d->n <= c.nfree)
    return fail(r, e, GN_EINVAL,
                "too few points: need more points than free parameters%s",
                NULL);
  if (law == GN_FIT_LAW_PSTAR && !d->z)
    return fail(r, e, GN_EINVAL, "pstar needs the coordination number C%s",
                NULL);
  for (size_t i = 0; i < d->n; i++) {
    r->bad_point = i;
    if (!isfinite(d->x[i]) || !isfinite(d->y[i])
        || (d->z && !isfinite(d->z[i])))
      return fail(r, e, GN_EINVAL, "a datum is not finite%s", NULL);
    if (d->sigma && !(d->sigma[i] > 0 && isfinite(d->sigma[i])))
      return fail(r, e, GN_EINVAL, "a standard deviation is not > 0%s", NULL);
    const char *why = datum_outside(law, d->x[i], d->z ? d->z[i] : 0.0);
    if (why)
      return fail(r, e, GN_EINVAL, "a datum is outside the law's domain: %s",
                  why);
  }
  r->bad_point = (size_t)-1;
  for (size_t k = 0; k < np; k++)
    if (!((mask >> k) & 1u) && !isfinite(r->par[k]))
      return fail(r, e, GN_EINVAL, "parameter '%s' is held but not given",
                  par_names[law][k]);
  memcpy(c.p, r->par, sizeof c.p);
  int st = start_values(law, d, c.p, mask);
  if (st != GN_OK)
    return fail(r, e, st, "out of memory%s", NULL);
  for (size_t k = 0; k < np; k++)
    if (!isfinite(c.p[k]))
      return fail(r, e, GN_EDOM, "no usable starting value for '%s'",
                  par_names[law][k]);
  r->weighted = d->sigma != NULL;
  st = is_linear(law, mask) && !o->nonlinear ? fit_linear(&c, r)
                                             : fit_nonlinear(&c, o, r);
  if (st != GN_OK)
    return st;
  for (size_t k = 0; k < np; k++) {
    r->par[k] = c.p[k];
    r->err[k] = ((mask >> k) & 1u) ? sqrt(r->cov[k][k]) : 0.0;
  }
  /* ill-determined: a free parameter whose standard error exceeds
   * max_rel_err x |value| (the data do not fix its sign) because the data
   * cannot tell it from the other free parameters: its variance inflation
   * factor above VIF_MAX (its error more than 10 times the error it
   * would have with the others held).  A parameter near 0 that the data
   * see on its own (VIF small) is determined to be small, not failed. */
  double vif[GN_FIT_MAXPAR];
  variance_inflation(r, c.idx, c.nfree, vif);
  for (size_t j = 0; j < c.nfree; j++) {
    int k = c.idx[j];
    if (o->max_rel_err < INFINITY
        && !(r->err[k] <= o->max_rel_err * fabs(r->par[k]))
        && !(vif[j] <= VIF_MAX)) {
      char why[GN_ERRCTX_MSGLEN];
      snprintf(why, sizeof why,
               "the data do not determine parameter '%s' = %.6g +- %.3g (the "
               "error exceeds %g x |value|, %.3g times what it would be with "
               "the other parameters held: hold some with --fix or add points "
               "over a wider range)",
               par_names[law][k], r->par[k], r->err[k], o->max_rel_err,
               sqrt(vif[j]));
      return fail(r, e, GN_ESING, "%s", why);
    }
  }
  r->status = GN_OK;
  r->method = r->linear ? "linear least squares (LAPACKE dgels)"
                        : "converged (GSL multifit_nlinear, trust region LM)";
  return GN_OK;
}

/* ---- linear least squares (shared with gn_polar) ------------------- */

int
gn_fit_lsq(size_t n, size_t m, double *A, double *b, double *x, double *cov,
           double *rss)
{
  if (m == 0 || m > GN_FIT_LSQ_MAXPAR || n < m)
    return GN_EINVAL;
  for (size_t i = 0; i < n * m; i++)
    if (!isfinite(A[i]))
      return GN_EDOM;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(b[i]))
      return GN_EDOM;
  lapack_int info = LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', (lapack_int)n,
                                  (lapack_int)m, 1, A, (lapack_int)m, b, 1);
  if (info > 0)
    return GN_ESING;
  if (info < 0)
    return GN_ESOLVER;
  /* dgels only detects an exactly zero diagonal of R; a numerically
   * rank-deficient design (e.g. every w equal in Eq. 11) shows as a tiny
   * reciprocal condition number of R (LAPACKE_dtrcon, 1-norm), after
   * scaling the columns to unit norm (equilibration) */
  double Rs[GN_FIT_LSQ_MAXPAR * GN_FIT_LSQ_MAXPAR], cn[GN_FIT_LSQ_MAXPAR];
  double rcond = 0;
  for (size_t j = 0; j < m; j++) {
    cn[j] = 0; /* column norms of R = column norms of the design */
    for (size_t i = 0; i <= j; i++)
      cn[j] = hypot(cn[j], A[i * m + j]);
  }
  for (size_t i = 0; i < m; i++)
    for (size_t j = 0; j < m; j++)
      Rs[i * m + j] = j >= i && cn[j] > 0 ? A[i * m + j] / cn[j] : 0.0;
  info = LAPACKE_dtrcon(LAPACK_ROW_MAJOR, '1', 'U', 'N', (lapack_int)m, Rs,
                        (lapack_int)m, &rcond);
  if (info != 0)
    return GN_ESOLVER;
  if (!(rcond > 1e-12))
    return GN_ESING;
  double chi2 = 0;
  for (size_t i = m; i < n; i++)
    chi2 += b[i] * b[i]; /* dgels leaves the residual components there */
  /* R (m x m, upper) is in A's first m rows; invert it */
  double R[GN_FIT_LSQ_MAXPAR * GN_FIT_LSQ_MAXPAR];
  for (size_t i = 0; i < m; i++)
    for (size_t j = 0; j < m; j++)
      R[i * m + j] = j >= i ? A[i * m + j] : 0.0;
  info = LAPACKE_dtrtri(LAPACK_ROW_MAJOR, 'U', 'N', (lapack_int)m, R,
                        (lapack_int)m);
  if (info != 0)
    return info > 0 ? GN_ESING : GN_ESOLVER;
  for (size_t j = 0; j < m; j++)
    x[j] = b[j];
  for (size_t j = 0; j < m; j++)
    for (size_t k = 0; k < m; k++) {
      double s = 0; /* (R^-1 R^-T)_jk = sum_l Ri_jl Ri_kl */
      for (size_t l = 0; l < m; l++)
        s += R[j * m + l] * R[k * m + l];
      cov[j * m + k] = s;
    }
  if (rss)
    *rss = chi2;
  return GN_OK;
}
