/* harmonic.c -- the anisotropy descriptors eps2, eps4, eps6 of imole-2014
 * Eq. 25 (gn_polar.h): the unbinned moment estimate, the binned fits M1-M3
 * of Appendix B as linear least squares (gn_fit_lsq, LAPACKE), the force
 * fits, and the Wald test of the order.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <lapacke.h>

#include <granum/gn_fit.h>
#include <granum/gn_polar.h>

#include "polar/polar_impl.h"
#include "core/gsl_impl.h"
#include "core/enum_impl.h"

/* Y_l = c_l P_l, c_l = 2, 8, 16 (imole Eq. 25), and (2l+1)/c_l: the factor
 * of the moment estimate eps_l = ((2l+1)/c_l) <P_l> */
static const double c_l[3] = { 2.0, 8.0, 16.0 };

double
gn_polar_Y(int l, double x)
{
  double u = x * x;
  switch (l) {
  case 0:
    return 1.0;
  case 2:
    return 3.0 * u - 1.0;
  case 4:
    return (35.0 * u - 30.0) * u + 3.0;
  case 6:
    return ((231.0 * u - 315.0) * u + 105.0) * u - 5.0;
  default:
    return NAN;
  }
}

double
gn_polar_Y_int(int l, double x)
{
  double u = x * x;
  switch (l) {
  case 0:
    return x;
  case 2:
    return (u - 1.0) * x;
  case 4:
    return ((7.0 * u - 10.0) * u + 3.0) * x;
  case 6:
    return (((33.0 * u - 63.0) * u + 35.0) * u - 5.0) * x;
  default:
    return NAN;
  }
}

void
gn_polar_fit_opts_init(gn_polar_fit_opts *o)
{
  o->quantity = GN_POLAR_QUANTITY_CONTACTS;
  o->method = GN_POLAR_METHOD_MOMENT;
  o->order = 6;
  o->weight = GN_POLAR_WEIGHT_PAPER;
}

static void
set_nan(gn_polar_fit *r)
{
  r->a0 = r->a0_err = NAN;
  for (int l = 0; l < 3; l++)
    r->eps[l] = r->eps_err[l] = NAN;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      r->cov[i][j] = NAN;
  r->chi2 = r->dof = NAN;
}

/* Zero the coefficients beyond the order (not in the model) and fill the
 * errors from the covariance. */
static void
finish(gn_polar_fit *r)
{
  int ne = r->order / 2;
  for (int l = ne; l < 3; l++) {
    r->eps[l] = 0.0;
    for (int j = 0; j < 4; j++)
      r->cov[l + 1][j] = r->cov[j][l + 1] = 0.0;
  }
  r->a0_err = sqrt(r->cov[0][0]);
  for (int l = 0; l < 3; l++)
    r->eps_err[l] = sqrt(r->cov[l + 1][l + 1]);
}

double
gn_polar_fit_eval(const gn_polar_fit *r, double x)
{
  double v = 1.0;
  for (int l = 0; l < 3; l++)
    v += r->eps[l] * gn_polar_Y(2 * l + 2, x);
  return r->a0 * v;
}

double
gn_polar_fit_integral(const gn_polar_fit *r, double x_lo, double x_hi)
{
  double g = r->fold ? 2.0 : 1.0, v = x_hi - x_lo;
  for (int l = 0; l < 3; l++)
    v += r->eps[l]
         * (gn_polar_Y_int(2 * l + 2, x_hi) - gn_polar_Y_int(2 * l + 2, x_lo));
  return g * r->a0 * v;
}

/* Pearson's chi2 of the counts of h against the bin probabilities of the
 * density result r; dof = bins - 1 - number of eps. */
static void
pearson(const gn_polar_hist *h, gn_polar_fit *r)
{
  double N = (double)h->n, chi2 = 0;
  for (size_t b = 0; b < h->nbins; b++) {
    double tl, th, xl, xh, dx;
    gni_polar_bin_edges(h, b, &tl, &th, &xl, &xh, &dx);
    double p = gn_polar_fit_integral(r, xl, xh), c = (double)h->count[b];
    if (p > 0)
      chi2 += (c - N * p) * (c - N * p) / (N * p);
    else if (c > 0) {
      chi2 = INFINITY;
      r->flags |= GN_POLAR_FLAG_NEG_DENSITY;
    }
  }
  r->chi2 = chi2;
  r->dof = (double)h->nbins - 1.0 - (double)(r->order / 2);
}

/* index of P_i P_j (i <= j) in gn_polar_msum.pp */
static const int pp_idx[3][3] = { { 0, 1, 2 }, { 1, 3, 4 }, { 2, 4, 5 } };

/* the moment sums of all groups */
static void
msum_total(const gn_polar_hist *h, gn_polar_msum *t)
{
  memset(t, 0, sizeof *t);
  double *d = (double *)t;
  size_t n = sizeof *t / sizeof(double);
  for (size_t g = 0; g < GN_POLAR_GROUPS; g++) {
    const double *a = (const double *)&h->msum[g];
    for (size_t i = 0; i < n; i++)
      d[i] += a[i];
  }
}

static int
fit_moment(const gn_polar_hist *h, gn_polar_fit *r)
{
  double N = (double)h->n;
  gn_polar_msum t;
  msum_total(h, &t);
  r->a0 = 0.5;
  double k[3], m[3];
  for (int l = 0; l < 3; l++) {
    k[l] = (4.0 * l + 5.0) / c_l[l]; /* (2l+1)/c_l with l -> 2l+2 */
    m[l] = t.p[l] / N;
    r->eps[l] = k[l] * m[l];
  }
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      r->cov[i][j] = 0.0;
  if (h->n < 2) {
    r->flags |= GN_POLAR_FLAG_FEW_CONTACTS;
    for (int i = 1; i < 4; i++)
      for (int j = 1; j < 4; j++)
        r->cov[i][j] = NAN;
  } else
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        /* sample covariance of P_i, P_j over N: the covariance of the
         * means */
        double s = (t.pp[pp_idx[i][j]] - N * m[i] * m[j]) / (N - 1.0);
        if (i == j && !(s > 0))
          s = 0.0; /* identical values: rounding may leave s < 0 */
        r->cov[i + 1][j + 1] = k[i] * k[j] * s / N;
      }
  finish(r);
  r->a0_err = 0.0;
  r->nbins = h->nbins;
  for (size_t b = 0; b < h->nbins; b++)
    r->nbins_used += h->count[b] > 0;
  if (h->nbins > 0)
    pearson(h, r);
  return GN_OK;
}

/* The fitted parameters x (covariance C, np x np) to (a0, eps) in r:
 * directly when a0 is held (x = eps), else eps_l = x_l / x_0 with the
 * covariance by the delta method (Jacobian J, cov = J C J'). */
static void
to_eps(const double *x, const double *C, size_t np, size_t ne, int a0_held,
       gn_polar_fit *r)
{
  double J[4][4] = { { 0 } };
  if (a0_held) {
    r->a0 = 0.5;
    for (size_t l = 0; l < ne; l++) {
      r->eps[l] = x[l];
      J[l + 1][l] = 1.0;
    }
  } else {
    r->a0 = x[0];
    J[0][0] = 1.0;
    for (size_t l = 0; l < ne; l++) {
      r->eps[l] = x[l + 1] / x[0];
      J[l + 1][0] = -x[l + 1] / (x[0] * x[0]);
      J[l + 1][l + 1] = 1.0 / x[0];
    }
  }
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double v = 0;
      for (size_t k = 0; k < np; k++)
        for (size_t l = 0; l < np; l++)
          v += J[i][k] * C[k * np + l] * J[j][l];
      r->cov[i][j] = v;
    }
}

/* The weighted rows of a least-squares problem: A = diag(sqrt w) X and
 * yw = diag(sqrt w) y, n rows of np columns. */
static void
weigh(size_t n, size_t np, const double *X, const double *y, const double *w,
      double *A, double *yw)
{
  for (size_t i = 0; i < n; i++) {
    double sw = sqrt(w[i]);
    for (size_t j = 0; j < np; j++)
      A[i * np + j] = sw * X[i * np + j];
    yw[i] = sw * y[i];
  }
}

/* The sandwich covariance C = G M G of np x np matrices (G the unscaled
 * covariance of the weighted fit, M the covariance of its normal
 * equations' right-hand side). */
static void
sandwich(const double *G, const double *M, size_t np, double *C)
{
  for (size_t i = 0; i < np; i++)
    for (size_t j = 0; j < np; j++) {
      double v = 0;
      for (size_t k = 0; k < np; k++)
        for (size_t l = 0; l < np; l++)
          v += G[i * np + k] * M[k * np + l] * G[l * np + j];
      C[i * np + j] = v;
    }
}

/* The binned density fits M1, M2, M3.  Rows are bins; the parameters are
 * (a0, a0 eps_l) for m1 and m3, eps_l for m2 (a0 = 1/2 held).  y = s phi
 * is the datum of each row (s = 1/(g dx) for m1, 1 else). */
static int
fit_density(const gn_polar_hist *h, const gn_polar_fit_opts *o, gn_polar_fit *r)
{
  size_t B = h->nbins, ne = (size_t)o->order / 2;
  int m2 = o->method == GN_POLAR_METHOD_M2;
  size_t np = m2 ? ne : ne + 1, used = 0;
  double g = h->fold ? 2.0 : 1.0, N = (double)h->n;
  for (size_t b = 0; b < B; b++)
    used += h->count[b] > 0;
  r->nbins = B;
  r->nbins_used = used;
  if (used < ne + 1 || B < np) {
    r->flags |= GN_POLAR_FLAG_FEW_BINS;
    return GN_OK;
  }
  /* rows (unscaled) and data */
  double *X = malloc(B * np * sizeof *X), *A = malloc(B * np * sizeof *A);
  double *y = malloc(B * sizeof *y), *yw = malloc(B * sizeof *yw);
  double *s = malloc(B * sizeof *s), *w = malloc(B * sizeof *w);
  double *p = malloc(B * sizeof *p);
  int st = GN_OK;
  if (!X || !A || !y || !yw || !s || !w || !p) {
    st = GN_ENOMEM;
    goto out;
  }
  for (size_t b = 0; b < B; b++) {
    double tl, th, xl, xh, dx, Iy[3];
    gni_polar_bin_edges(h, b, &tl, &th, &xl, &xh, &dx);
    for (int l = 0; l < 3; l++)
      Iy[l] = gn_polar_Y_int(2 * l + 2, xh) - gn_polar_Y_int(2 * l + 2, xl);
    double phi = (double)h->count[b] / N, *row = X + b * np;
    if (o->method == GN_POLAR_METHOD_M1) {
      s[b] = 1.0 / (g * dx);
      y[b] = phi * s[b];
      row[0] = 1.0; /* the bin average of Eq. 25 */
      for (size_t l = 0; l < ne; l++)
        row[l + 1] = Iy[l] / dx;
    } else if (o->method == GN_POLAR_METHOD_M3) {
      s[b] = 1.0;
      y[b] = phi;
      row[0] = g * dx; /* Eq. 25 times the bin's solid angle */
      for (size_t l = 0; l < ne; l++)
        row[l + 1] = g * Iy[l];
    } else {
      s[b] = 1.0;
      y[b] = phi - 0.5 * g * dx;
      for (size_t l = 0; l < ne; l++)
        row[l] = 0.5 * g * Iy[l];
    }
    /* paper: unit weights; counts: start from the observed fractions
     * (the same start for m1 and m3, which then coincide) */
    double q = phi > 0.5 / N ? phi : 0.5 / N;
    w[b] = o->weight == GN_POLAR_WEIGHT_COUNTS
               ? 1.0 / (s[b] * s[b] * q * (1.0 - q) / N)
               : 1.0;
  }
  double x[4] = { 0 }, G[16] = { 0 };
  int iters = o->weight == GN_POLAR_WEIGHT_COUNTS ? 3 : 1;
  for (int it = 0; it < iters; it++) {
    weigh(B, np, X, y, w, A, yw);
    st = gn_fit_lsq(B, np, A, yw, x, G, NULL);
    if (st != GN_OK)
      goto out;
    /* the fitted bin probabilities p_b = y_model / s */
    for (size_t b = 0; b < B; b++) {
      double v = 0.0;
      for (size_t j = 0; j < np; j++)
        v += X[b * np + j] * x[j];
      v /= s[b];
      if (m2) {
        double tl, th, xl, xh, dx;
        gni_polar_bin_edges(h, b, &tl, &th, &xl, &xh, &dx);
        v += 0.5 * g * dx;
      }
      p[b] = v > 0 ? v : 0.0;
    }
    /* a multinomial covariance needs probabilities summing to 1 (the
     * fitted density may be negative in some bins, clamped to 0 above) */
    double ps = 0;
    for (size_t b = 0; b < B; b++)
      ps += p[b];
    for (size_t b = 0; b < B; b++)
      p[b] = ps > 0 ? p[b] / ps : 1.0 / (double)B;
    if (it + 1 < iters)
      for (size_t b = 0; b < B; b++) {
        /* var(phi_b) = p(1 - p)/N, floored at half a count */
        double q = p[b] > 0.5 / N ? p[b] : 0.5 / N;
        w[b] = 1.0 / (s[b] * s[b] * q * (1.0 - q) / N);
      }
  }
  /* sandwich: Cov = G M G, M = A'W S W A with S the multinomial covariance
   * of the data y = s phi at the fitted p:  S = (diag(p) - p p')/N */
  double M[16] = { 0 }, u[4] = { 0 };
  for (size_t b = 0; b < B; b++) {
    double ws = w[b] * s[b];
    for (size_t i = 0; i < np; i++) {
      u[i] += ws * p[b] * X[b * np + i];
      for (size_t j = 0; j < np; j++)
        M[i * np + j] += ws * ws * p[b] * X[b * np + i] * X[b * np + j];
    }
  }
  double C[16];
  for (size_t i = 0; i < np; i++)
    for (size_t j = 0; j < np; j++)
      M[i * np + j] = (M[i * np + j] - u[i] * u[j]) / N;
  sandwich(G, M, np, C);
  to_eps(x, C, np, ne, m2, r);
  finish(r);
  pearson(h, r);
out:
  free(X);
  free(A);
  free(y);
  free(yw);
  free(s);
  free(w);
  free(p);
  return st;
}

/* The bin's row of the force model f = b0 + sum b0 eps_l Y_l: its
 * average over the bin in x (1, <Y_2>, <Y_4>, <Y_6>). */
static void
mean_row(const gn_polar_hist *h, size_t b, size_t ne, double *row, double *dx)
{
  double tl, th, xl, xh;
  gni_polar_bin_edges(h, b, &tl, &th, &xl, &xh, dx);
  row[0] = 1.0;
  for (size_t l = 0; l < ne; l++)
    row[l + 1] = (gn_polar_Y_int(2 * (int)l + 2, xh)
                  - gn_polar_Y_int(2 * (int)l + 2, xl))
                 / *dx;
}

/* chi2 of the bin means of h against the fitted force function of r:
 * sum ((mean_b - <f>_b)/se_b)^2 over the bins with at least two values
 * and se_b above 1e-12 of the largest |mean_b| (not equal up to
 * rounding), dof = those bins - parameters. */
static void
means_chi2(const gn_polar_hist *h, gn_polar_quantity q, gn_polar_fit *r)
{
  size_t ne = (size_t)r->order / 2, used = 0;
  double chi2 = 0, scale = 0;
  for (size_t b = 0; b < h->nbins; b++) {
    double mean, se, m2;
    if (gni_polar_bin_stat(h, q, b, &mean, &se, &m2) >= 2 && isfinite(se))
      scale = fmax(scale, fabs(mean));
  }
  for (size_t b = 0; b < h->nbins; b++) {
    double mean, se, m2, row[4], dx;
    if (gni_polar_bin_stat(h, q, b, &mean, &se, &m2) < 2
        || !(se > 1e-12 * scale))
      continue;
    mean_row(h, b, ne, row, &dx);
    double f = 1.0;
    for (size_t l = 0; l < ne; l++)
      f += r->eps[l] * row[l + 1];
    double z = (mean - r->a0 * f) / se;
    chi2 += z * z;
    used++;
  }
  r->chi2 = chi2;
  r->dof = (double)used - (double)(ne + 1);
}

/* Binned fits of the per-bin means of f_n, f_t, psi: f = b0 [1 + sum
 * eps_l Y_l], the model of a bin its average over x; m1 (width) and m2
 * (height bins) fit the means, m3 the means times the bin's solid angle
 * g dx (width bins).  Weights: paper, unit in each method's quantity;
 * counts, 1/variance (m1 = m3).  Errors by the sandwich with the bins'
 * squared standard errors (= (A'WA)^-1 with count weights). */
static int
fit_means(const gn_polar_hist *h, const gn_polar_fit_opts *o, gn_polar_fit *r)
{
  size_t B = h->nbins, ne = (size_t)o->order / 2, np = ne + 1, used = 0;
  int zero_se = 0, counts = o->weight == GN_POLAR_WEIGHT_COUNTS;
  double g = h->fold ? 2.0 : 1.0;
  double *X = malloc(B * np * sizeof *X), *A = malloc(B * np * sizeof *A);
  double *y = malloc(B * sizeof *y), *yw = malloc(B * sizeof *yw);
  double *var = malloc(B * sizeof *var), *w = malloc(B * sizeof *w);
  int st = GN_OK;
  if (!X || !A || !y || !yw || !var || !w) {
    st = GN_ENOMEM;
    goto out;
  }
  for (size_t b = 0; b < B; b++) {
    double mean, se, m2, dx;
    if (gni_polar_bin_stat(h, o->quantity, b, &mean, &se, &m2) < 2
        || !isfinite(mean) || !isfinite(se))
      continue;
    double *row = X + used * np;
    mean_row(h, b, ne, row, &dx);
    double t = o->method == GN_POLAR_METHOD_M3 ? g * dx : 1.0;
    for (size_t j = 0; j < np; j++)
      row[j] *= t;
    y[used] = t * mean;
    var[used] = t * t * se * se;
    used++;
  }
  /* a bin whose values are equal up to rounding (se below 1e-12 of the
   * quantity's scale) has no usable variance */
  double scale = 0;
  for (size_t i = 0; i < used; i++)
    scale = fmax(scale, fabs(y[i]));
  for (size_t i = 0; i < used; i++)
    if (!(sqrt(var[i]) > 1e-12 * scale))
      zero_se = 1;
  r->nbins = B;
  r->nbins_used = used;
  if (used < np) {
    r->flags |= GN_POLAR_FLAG_FEW_BINS;
    goto out;
  }
  /* count weights 1/var; a bin of identical values (var = 0) makes every
   * weight 1 and the errors come from the scatter */
  int scatter = counts && zero_se;
  for (size_t i = 0; i < used; i++)
    w[i] = counts && !scatter ? 1.0 / var[i] : 1.0;
  weigh(used, np, X, y, w, A, yw);
  double x[4] = { 0 }, G[16] = { 0 }, C[16] = { 0 }, rss = 0;
  st = gn_fit_lsq(used, np, A, yw, x, G, &rss);
  if (st != GN_OK)
    goto out;
  double dof = (double)(used - np);
  if (scatter)
    for (size_t i = 0; i < np * np; i++)
      C[i] = G[i] * (dof > 0 ? rss / dof : NAN);
  else {
    /* Cov = G (sum_b w_b^2 var_b x_b x_b') G */
    double M[16] = { 0 };
    for (size_t b = 0; b < used; b++) {
      double k = w[b] * w[b] * var[b];
      for (size_t i = 0; i < np; i++)
        for (size_t j = 0; j < np; j++)
          M[i * np + j] += k * X[b * np + i] * X[b * np + j];
    }
    sandwich(G, M, np, C);
  }
  to_eps(x, C, np, ne, 0, r);
  finish(r);
  means_chi2(h, o->quantity, r);
out:
  free(X);
  free(A);
  free(y);
  free(yw);
  free(var);
  free(w);
  return st;
}

/* The unbinned fit of a force quantity from the moment sums S: least
 * squares over the contacts of Q = g0 + sum g_l P_l(x) (the moment
 * equations <q (Q - q'g)> = 0), b0 = g0, eps_l = g_l/(c_l g0).  out[] =
 * (b0, eps2, eps4, eps6), 0 beyond the order.  GN_ESING when the normal
 * equations are singular (contacts at fewer angles than parameters). */
static int
force_moment_solve(const gn_polar_msum *S, int q, size_t ne, double out[4])
{
  size_t np = ne + 1;
  const double n = q == 2 ? S->psi_n : S->n;
  const double *p = q == 2 ? S->psi_p : S->p;
  const double *pp = q == 2 ? S->psi_pp : S->pp;
  double M[16], v[4];
  for (size_t i = 0; i < np; i++) {
    v[i] = S->q[q][i];
    for (size_t j = 0; j < np; j++)
      M[i * np + j] = i == 0 && j == 0 ? n
                      : i == 0         ? p[j - 1]
                      : j == 0         ? p[i - 1]
                                       : pp[pp_idx[i - 1][j - 1]];
  }
  if (!(n >= (double)np))
    return GN_ESING;
  /* equilibrate so that a rank test is scale-free */
  double d[4];
  for (size_t i = 0; i < np; i++)
    d[i] = M[i * np + i] > 0 ? 1.0 / sqrt(M[i * np + i]) : 0.0;
  for (size_t i = 0; i < np; i++) {
    if (d[i] == 0)
      return GN_ESING;
    v[i] *= d[i];
    for (size_t j = 0; j < np; j++)
      M[i * np + j] *= d[i] * d[j];
  }
  /* Cholesky factor and solve in one call (dposv leaves the factor U in
   * M): the smallest pivot of the equilibrated matrix's factor, squared,
   * bounds its smallest eigenvalue from above */
  lapack_int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)np, 1, M,
                                  (lapack_int)np, v, 1);
  if (info != 0)
    return GN_ESING;
  for (size_t i = 0; i < np; i++)
    if (!(M[i * np + i] * M[i * np + i] > 1e-12))
      return GN_ESING;
  for (size_t i = 0; i < np; i++)
    v[i] *= d[i];
  out[0] = v[0];
  for (size_t l = 0; l < 3; l++)
    out[l + 1] = l < ne ? v[l + 1] / (c_l[l] * v[0]) : 0.0;
  return GN_OK;
}

/* The moment method for f_n, f_t, psi: the unbinned fit over the
 * contacts, errors by the delete-a-group jackknife over the
 * GN_POLAR_GROUPS groups of the histogram (contact k in group k mod G). */
static int
fit_force_moment(const gn_polar_hist *h, const gn_polar_fit_opts *o,
                 gn_polar_fit *r)
{
  int q = o->quantity == GN_POLAR_QUANTITY_FN   ? 0
          : o->quantity == GN_POLAR_QUANTITY_FT ? 1
                                                : 2;
  size_t ne = (size_t)o->order / 2, G = GN_POLAR_GROUPS;
  gn_polar_msum t;
  msum_total(h, &t);
  r->nbins = h->nbins;
  for (size_t b = 0; b < h->nbins; b++)
    r->nbins_used
        += (q == 2 ? h->psi_n[b] : h->count[b]) > 0 ? (size_t)1 : (size_t)0;
  double full[4];
  int st = force_moment_solve(&t, q, ne, full);
  if (st != GN_OK)
    return st;
  r->a0 = full[0];
  for (int l = 0; l < 3; l++)
    r->eps[l] = full[l + 1];
  /* jackknife: every group must hold contacts and leave a solvable rest */
  double th[GN_POLAR_GROUPS][4], mean[4] = { 0 };
  int ok = 1;
  for (size_t g = 0; g < G && ok; g++) {
    const gn_polar_msum *a = &h->msum[g];
    if (!((q == 2 ? a->psi_n : a->n) > 0)) {
      ok = 0;
      break;
    }
    gn_polar_msum d = t;
    double *dd = (double *)&d;
    const double *aa = (const double *)a;
    for (size_t i = 0; i < sizeof d / sizeof(double); i++)
      dd[i] -= aa[i];
    if (force_moment_solve(&d, q, ne, th[g]) != GN_OK)
      ok = 0;
    for (int i = 0; i < 4 && ok; i++)
      mean[i] += th[g][i] / (double)G;
  }
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double v = 0;
      if (ok)
        for (size_t g = 0; g < G; g++)
          v += (th[g][i] - mean[i]) * (th[g][j] - mean[j]);
      r->cov[i][j] = ok ? v * (double)(G - 1) / (double)G : NAN;
    }
  if (!ok)
    r->flags |= GN_POLAR_FLAG_FEW_CONTACTS;
  finish(r);
  means_chi2(h, o->quantity, r);
  return GN_OK;
}

int
gn_polar_fit_compute(const gn_polar_hist *h, const gn_polar_fit_opts *o,
                     gn_polar_fit *r)
{
  gn_polar_fit_opts d;
  if (!o) {
    gn_polar_fit_opts_init(&d);
    o = &d;
  }
  memset(r, 0, sizeof *r);
  r->quantity = o->quantity;
  r->method = o->method;
  r->order = o->order;
  r->fold = h->fold;
  r->n = h->n;
  set_nan(r);
  r->status = GN_EINVAL;
  if ((o->order != 2 && o->order != 4 && o->order != 6)
      || (unsigned)o->method >= GN_POLAR_NMETHODS
      || (unsigned)o->quantity >= GN_POLAR_NQUANTITIES
      || (o->weight != GN_POLAR_WEIGHT_PAPER
          && o->weight != GN_POLAR_WEIGHT_COUNTS))
    return GN_EINVAL;
  int forces = o->quantity != GN_POLAR_QUANTITY_CONTACTS;
  gn_polar_binning need = o->method == GN_POLAR_METHOD_M2
                              ? GN_POLAR_BINNING_HEIGHT
                              : GN_POLAR_BINNING_WIDTH;
  if (o->method != GN_POLAR_METHOD_MOMENT && h->binning != need)
    return GN_EINVAL;
  if (h->n == 0) {
    r->flags |= GN_POLAR_FLAG_NO_CONTACTS;
    return r->status = GN_OK;
  }
  if (o->quantity == GN_POLAR_QUANTITY_PSI && !(h->mu > 0)) {
    r->flags |= GN_POLAR_FLAG_NO_MU;
    return r->status = GN_OK;
  }
  int st;
  if (forces && o->method == GN_POLAR_METHOD_MOMENT)
    st = fit_force_moment(h, o, r);
  else if (forces)
    st = fit_means(h, o, r);
  else if (o->method == GN_POLAR_METHOD_MOMENT)
    st = fit_moment(h, r);
  else
    st = fit_density(h, o, r);
  if (st == GN_ESING) {
    set_nan(r);
    r->flags |= GN_POLAR_FLAG_SINGULAR;
    st = GN_OK;
  } else if (st != GN_OK)
    set_nan(r);
  return r->status = st;
}

int
gn_polar_order_select(const gn_polar_fit *r, double alpha, int *order,
                      double *pvalue)
{
  *order = 0;
  *pvalue = NAN;
  if (r->order != 6 || !(alpha > 0 && alpha < 1))
    return GN_EINVAL;
  /* L = 2: (eps4, eps6); L = 4: eps6 */
  for (int L = 2; L <= 4; L += 2) {
    int lo = L / 2 + 1, k = 4 - lo; /* cov indices lo..3 */
    double C[4] = { 0 }, e[2] = { 0 };
    for (int i = 0; i < k; i++) {
      e[i] = r->eps[lo - 1 + i];
      for (int j = 0; j < k; j++)
        C[i * k + j] = r->cov[lo + i][lo + j];
    }
    for (int i = 0; i < k; i++)
      if (!isfinite(e[i]) || !(C[i * k + i] > 0))
        return GN_EDOM;
    double z[2] = { e[0], e[1] };
    lapack_int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', k, 1, C, k, z, 1);
    if (info != 0)
      return GN_EDOM;
    double W = 0;
    for (int i = 0; i < k; i++)
      W += e[i] * z[i];
    if (!(W >= 0) || !isfinite(W))
      return GN_EDOM;
    gni_gsl_enter(); /* gsl_cdf reports domain errors to the handler */
    double p = gsl_cdf_chisq_Q(W, (double)k);
    gni_gsl_leave();
    if (p > alpha) {
      *order = L;
      *pvalue = p;
      return GN_OK;
    }
  }
  *order = 6;
  *pvalue = 1.0;
  return GN_OK;
}

/* ---- names ----------------------------------------------------------- */

GNI_ENUM_DEFINE(gn_polar_method, "moment", "m1", "m2", "m3")
GNI_ENUM_DEFINE(gn_polar_quantity, "contacts", "fn", "ft", "psi")
GNI_ENUM_DEFINE(gn_polar_binning, "width", "height")
GNI_ENUM_DEFINE(gn_polar_weight, "paper", "counts")
