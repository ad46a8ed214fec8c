/* hist.c -- the polar histogram of gn_polar.h: constant-width and
 * constant-height bins about an axis (imole-2014 App. A), per-bin force
 * means, and the moment sums of P_2, P_4, P_6, in one pass over the
 * contacts.
 */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_state.h>
#include <granum/gn_polar.h>

#include "polar/polar_impl.h"

int
gn_polar_hist_init(gn_polar_hist *h, size_t nbins, gn_polar_binning binning,
                   int fold, double mu)
{
  memset(h, 0, sizeof *h);
  if (nbins < 1 || nbins > ((size_t)1 << 26)
      || (binning != GN_POLAR_BINNING_WIDTH
          && binning != GN_POLAR_BINNING_HEIGHT))
    return GN_EINVAL;
  h->nbins = nbins;
  h->binning = binning;
  h->fold = fold ? 1 : 0;
  h->mu = mu;
  h->count = calloc(nbins, sizeof *h->count);
  h->psi_n = calloc(nbins, sizeof *h->psi_n);
  h->fn_mean = calloc(6 * nbins, sizeof *h->fn_mean);
  if (!h->count || !h->psi_n || !h->fn_mean) {
    gn_polar_hist_free(h);
    return GN_ENOMEM;
  }
  h->fn_m2 = h->fn_mean + nbins;
  h->ft_mean = h->fn_mean + 2 * nbins;
  h->ft_m2 = h->fn_mean + 3 * nbins;
  h->psi_mean = h->fn_mean + 4 * nbins;
  h->psi_m2 = h->fn_mean + 5 * nbins;
  return GN_OK;
}

void
gn_polar_hist_reset(gn_polar_hist *h)
{
  size_t b = h->nbins;
  h->n = h->skipped = 0;
  if (h->count) {
    memset(h->count, 0, b * sizeof *h->count);
    memset(h->psi_n, 0, b * sizeof *h->psi_n);
    memset(h->fn_mean, 0, 6 * b * sizeof *h->fn_mean);
  }
  memset(h->psum, 0, sizeof h->psum);
  memset(h->pprod, 0, sizeof h->pprod);
}

void
gn_polar_hist_free(gn_polar_hist *h)
{
  free(h->count);
  free(h->psi_n);
  free(h->fn_mean);
  memset(h, 0, sizeof *h);
}

/* Welford's update of a running mean and sum of squared deviations. */
static inline void
welford(double *mean, double *m2, size_t n, double v)
{
  double d = v - *mean;
  *mean += d / (double)n;
  *m2 += d * (v - *mean);
}

/* the bin and the per-bin means of one contact (no moment sums) */
static void
add_bin(gn_polar_hist *h, double c, double s, double fn, double ft)
{
  if (h->fold && c < 0)
    c = -c;
  size_t b, nb = h->nbins;
  if (h->binning == GN_POLAR_BINNING_WIDTH) {
    double dth = (h->fold ? M_PI / 2 : M_PI) / (double)nb;
    double th = atan2(s, c);
    b = th > 0 ? (size_t)(th / dth) : 0;
  } else {
    double dh = (h->fold ? 1.0 : 2.0) / (double)nb;
    /* 1 - c without cancellation near the pole */
    double u = c > 0 ? s * s / (1.0 + c) : 1.0 - c;
    b = u > 0 ? (size_t)(u / dh) : 0;
  }
  if (b >= nb)
    b = nb - 1;
  h->n++;
  size_t k = ++h->count[b];
  welford(&h->fn_mean[b], &h->fn_m2[b], k, fn);
  welford(&h->ft_mean[b], &h->ft_m2[b], k, ft);
  if (h->mu > 0 && fn > 0 && isfinite(ft)) {
    size_t q = ++h->psi_n[b];
    welford(&h->psi_mean[b], &h->psi_m2[b], q, ft / (h->mu * fn));
  }
}

/* the moment sums of P_2, P_4, P_6 at x */
static void
add_moments(gn_polar_hist *h, const double p[3])
{
  for (int l = 0; l < 3; l++) {
    h->psum[l] += p[l];
    for (int m = 0; m < 3; m++)
      h->pprod[l][m] += p[l] * p[m];
  }
}

void
gn_polar_hist_add(gn_polar_hist *h, double c, double s, double fn, double ft)
{
  double p[3];
  add_bin(h, c, s, fn, ft);
  gni_polar_legendre(c, p);
  add_moments(h, p);
}

int
gn_polar_contact(const gn_snapshot *s, size_t k, double n[3], double *fn,
                 double *ft, int *open)
{
  *open = 0;
  if ((s->has & GN_SNAPSHOT_HAS_DELTA) && s->delta[k] < 0) {
    *open = 1;
    return 0;
  }
  double l[3];
  if (!gn_state_branch(s, k, l))
    return 0;
  double len = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
  if (!(len > 0))
    return 0;
  const double *f = s->f + 3 * k;
  for (int a = 0; a < 3; a++)
    n[a] = l[a] / len;
  *fn = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
  double t[3];
  for (int a = 0; a < 3; a++)
    t[a] = (s->has & GN_SNAPSHOT_HAS_FT) ? s->ft[3 * k + a] : f[a] - *fn * n[a];
  *ft = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  return 1;
}

int
gn_polar_hist_snapshot(gn_polar_hist *const *h, size_t nh, const gn_snapshot *s,
                       const double a[3])
{
  if (!(fabs(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] - 1.0) <= 1e-12))
    return GN_EINVAL;
  for (size_t k = 0; k < s->m; k++) {
    double n[3], fn, ft;
    int open;
    if (!gn_polar_contact(s, k, n, &fn, &ft, &open)) {
      for (size_t q = 0; q < nh && !open; q++)
        h[q]->skipped++;
      continue;
    }
    double c, sn, p[3];
    gni_polar_angle(n, a, &c, &sn);
    gni_polar_legendre(c, p); /* once for all the histograms */
    for (size_t q = 0; q < nh; q++) {
      add_bin(h[q], c, sn, fn, ft);
      add_moments(h[q], p);
    }
  }
  return GN_OK;
}

void
gni_polar_angle(const double n[3], const double a[3], double *c, double *s)
{
  double x[3] = { n[1] * a[2] - n[2] * a[1], n[2] * a[0] - n[0] * a[2],
                  n[0] * a[1] - n[1] * a[0] };
  *c = n[0] * a[0] + n[1] * a[1] + n[2] * a[2];
  *s = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
}

void
gni_polar_bin_edges(const gn_polar_hist *h, size_t b, double *th_lo,
                    double *th_hi, double *x_lo, double *x_hi, double *dx)
{
  size_t nb = h->nbins;
  if (h->binning == GN_POLAR_BINNING_WIDTH) {
    double dth = (h->fold ? M_PI / 2 : M_PI) / (double)nb;
    *th_lo = (double)b * dth;
    *th_hi = b + 1 == nb ? (h->fold ? M_PI / 2 : M_PI) : (double)(b + 1) * dth;
    *x_hi = cos(*th_lo);
    *x_lo = b + 1 == nb && h->fold ? 0.0 : cos(*th_hi);
    if (b + 1 == nb && !h->fold)
      *x_lo = -1.0;
    /* cos a - cos b = 2 sin((a+b)/2) sin((b-a)/2): no cancellation */
    *dx = 2.0 * sin(0.5 * (*th_lo + *th_hi)) * sin(0.5 * (*th_hi - *th_lo));
  } else {
    double dh = (h->fold ? 1.0 : 2.0) / (double)nb;
    *x_hi = 1.0 - (double)b * dh;
    *x_lo = b + 1 == nb ? (h->fold ? 0.0 : -1.0) : 1.0 - (double)(b + 1) * dh;
    *dx = *x_hi - *x_lo;
    /* theta = 2 asin(sqrt((1 - x)/2)): no loss near the pole */
    *th_lo = 2.0 * asin(sqrt(0.5 * (1.0 - *x_hi)));
    *th_hi = 2.0 * asin(sqrt(0.5 * (1.0 - *x_lo)));
  }
}

int
gn_polar_hist_bin(const gn_polar_hist *h, size_t b, gn_polar_bin *o)
{
  if (b >= h->nbins)
    return GN_EINVAL;
  double xlo, xhi, g = h->fold ? 2.0 : 1.0;
  memset(o, 0, sizeof *o);
  gni_polar_bin_edges(h, b, &o->theta_lo, &o->theta_hi, &xlo, &xhi, &o->dx);
  o->theta = h->binning == GN_POLAR_BINNING_WIDTH
                 ? 0.5 * (o->theta_lo + o->theta_hi)
                 : 2.0 * asin(sqrt(0.5 * (1.0 - 0.5 * (xlo + xhi))));
  size_t c = h->count[b];
  double N = (double)h->n;
  o->count = c;
  o->psi_n = h->psi_n[b];
  o->fn = o->fn_err = o->ft = o->ft_err = o->psi = o->psi_err = NAN;
  if (h->n == 0) {
    o->frac = o->P = o->P_err = o->P_sin = NAN;
    o->flags |= GN_POLAR_FLAG_NO_CONTACTS;
    return GN_OK;
  }
  o->frac = (double)c / N;
  o->P = o->frac / (g * o->dx);
  o->P_err = sqrt(o->frac * (1.0 - o->frac) / N) / (g * o->dx);
  o->P_sin = o->frac / (g * (o->theta_hi - o->theta_lo) * sin(o->theta));
  if (c >= 1) {
    o->fn = h->fn_mean[b];
    o->ft = h->ft_mean[b];
  }
  if (c >= 2) {
    o->fn_err = sqrt(h->fn_m2[b] / (double)(c - 1) / (double)c);
    o->ft_err = sqrt(h->ft_m2[b] / (double)(c - 1) / (double)c);
  } else
    o->flags |= GN_POLAR_FLAG_FEW_CONTACTS;
  if (!(h->mu > 0))
    o->flags |= GN_POLAR_FLAG_NO_MU;
  else {
    size_t q = h->psi_n[b];
    if (q >= 1)
      o->psi = h->psi_mean[b];
    if (q >= 2)
      o->psi_err = sqrt(h->psi_m2[b] / (double)(q - 1) / (double)q);
  }
  return GN_OK;
}
