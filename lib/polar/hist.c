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
#include "core/util_impl.h"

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
  h->fn_k = calloc(9 * nbins, sizeof *h->fn_k);
  if (binning == GN_POLAR_BINNING_WIDTH) {
    h->edge_c = malloc(2 * (nbins + 1) * sizeof *h->edge_c);
    h->guess = malloc(GN_POLAR_GUESS * sizeof *h->guess);
  }
  if (!h->count || !h->psi_n || !h->fn_k
      || (binning == GN_POLAR_BINNING_WIDTH && (!h->edge_c || !h->guess))) {
    gn_polar_hist_free(h);
    return GN_ENOMEM;
  }
  double *a = h->fn_k;
  h->fn_s1 = a + nbins;
  h->fn_s2 = a + 2 * nbins;
  h->ft_k = a + 3 * nbins;
  h->ft_s1 = a + 4 * nbins;
  h->ft_s2 = a + 5 * nbins;
  h->psi_k = a + 6 * nbins;
  h->psi_s1 = a + 7 * nbins;
  h->psi_s2 = a + 8 * nbins;
  double range = h->fold ? M_PI / 2 : M_PI;
  if (binning == GN_POLAR_BINNING_WIDTH) {
    h->edge_s = h->edge_c + nbins + 1;
    for (size_t b = 0; b <= nbins; b++) {
      double e = b == nbins ? range : (double)b * (range / (double)nbins);
      h->edge_c[b] = cos(e);
      h->edge_s[b] = sin(e);
    }
    /* cell i holds x = cos theta (folded) or (1 + cos theta)/2 in
     * [i, i+1)/GUESS: its guess is the bin of its largest theta */
    for (size_t i = 0; i < GN_POLAR_GUESS; i++) {
      double x = (double)i / GN_POLAR_GUESS;
      double th = acos(h->fold ? x : 2.0 * x - 1.0);
      size_t b = (size_t)(th / (range / (double)nbins));
      h->guess[i] = (unsigned)(b < nbins ? b : nbins - 1);
    }
    h->inv_w = h->fold ? (double)GN_POLAR_GUESS : 0.5 * GN_POLAR_GUESS;
  } else
    h->inv_w = (double)nbins / (h->fold ? 1.0 : 2.0);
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
    memset(h->fn_k, 0, 9 * b * sizeof *h->fn_k);
  }
  memset(h->msum, 0, sizeof h->msum);
}

void
gn_polar_hist_free(gn_polar_hist *h)
{
  free(h->count);
  free(h->psi_n);
  free(h->fn_k);
  free(h->edge_c);
  free(h->guess);
  memset(h, 0, sizeof *h);
}

/* the shifted sums of one value entering a bin that now holds k values */
static inline void
shifted(double *k0, double *s1, double *s2, size_t k, double v)
{
  if (k == 1)
    *k0 = v;
  double d = v - *k0;
  *s1 += d;
  *s2 += d * d;
}

/* The width bin of (c, s): theta in [e_b, e_b+1) without atan2.  A guess
 * from the cell of cos theta, then theta < e exactly when sin(theta - e) =
 * s cos e - c sin e < 0 (theta and e in [0, pi]): the same bins as
 * floor(atan2(s, c)/dtheta) but for contacts within rounding of an edge.
 * The guess is the bin of the cell's largest theta, so the walk is
 * downwards, more than one step only where a cell spans bins (near the
 * pole with many bins). */
static inline size_t
width_bin(const gn_polar_hist *h, double c, double s)
{
  size_t nb = h->nbins;
  double g = (h->fold ? c : c + 1.0) * h->inv_w;
  size_t i = g > 0 ? (size_t)g : 0;
  size_t b = h->guess[i < GN_POLAR_GUESS ? i : GN_POLAR_GUESS - 1];
  const double *ec = h->edge_c, *es = h->edge_s;
  while (b > 0 && s * ec[b] - c * es[b] < 0)
    b--;
  while (b + 1 < nb && !(s * ec[b + 1] - c * es[b + 1] < 0))
    b++;
  return b;
}

/* the bin and the per-bin sums of one contact (no moment sums) */
static inline void
add_bin(gn_polar_hist *h, double c, double s, double fn, double ft)
{
  if (h->fold && c < 0)
    c = -c;
  size_t b, nb = h->nbins;
  if (h->binning == GN_POLAR_BINNING_WIDTH)
    b = width_bin(h, c, s);
  else {
    /* u = 1 - cos theta: the subtraction is exact for c >= 1/2, and an
     * absolute error of c of 1e-16 moves no contact at any bin count */
    double g = (1.0 - c) * h->inv_w;
    b = g > 0 ? (size_t)g : 0;
    if (b >= nb)
      b = nb - 1;
  }
  h->n++;
  size_t k = ++h->count[b];
  shifted(&h->fn_k[b], &h->fn_s1[b], &h->fn_s2[b], k, fn);
  shifted(&h->ft_k[b], &h->ft_s1[b], &h->ft_s2[b], k, ft);
  if (h->mu > 0 && fn > 0 && isfinite(ft)) {
    size_t q = ++h->psi_n[b];
    shifted(&h->psi_k[b], &h->psi_s1[b], &h->psi_s2[b], q, ft / (h->mu * fn));
  }
}

/* The moment sums of one contact with P_l(cos theta) = p[], forces fn, ft
 * and r = ft/fn (r_ok: the contact enters psi; psi = r/mu is applied when
 * the sums are added to a histogram). */
static inline void
msum_add(gn_polar_msum *a, const double p[3], double fn, double ft, int r_ok,
         double r)
{
  double pp[6] = { p[0] * p[0], p[0] * p[1], p[0] * p[2],
                   p[1] * p[1], p[1] * p[2], p[2] * p[2] };
  a->n += 1.0;
  for (int l = 0; l < 3; l++)
    a->p[l] += p[l];
  for (int l = 0; l < 6; l++)
    a->pp[l] += pp[l];
  double v[3] = { fn, ft, r };
  for (int q = 0; q < 2 + r_ok; q++) {
    a->q[q][0] += v[q];
    a->q[q][1] += v[q] * p[0];
    a->q[q][2] += v[q] * p[1];
    a->q[q][3] += v[q] * p[2];
    a->q[q][4] += v[q] * v[q];
  }
  if (r_ok) {
    a->psi_n += 1.0;
    for (int l = 0; l < 3; l++)
      a->psi_p[l] += p[l];
    for (int l = 0; l < 6; l++)
      a->psi_pp[l] += pp[l];
  }
}

/* Add the group sums a[] of contacts counted from 0 to h, whose contacts
 * before them were n0 (group g of a goes to group (n0 + g) mod G of h). */
static void
msum_merge(gn_polar_hist *h, const gn_polar_msum *a, size_t n0)
{
  int psi = h->mu > 0;
  double im = psi ? 1.0 / h->mu : 0.0;
  for (size_t g = 0; g < GN_POLAR_GROUPS; g++) {
    gn_polar_msum *d = &h->msum[(n0 + g) % GN_POLAR_GROUPS];
    const gn_polar_msum *s = &a[g];
    d->n += s->n;
    for (int l = 0; l < 3; l++)
      d->p[l] += s->p[l];
    for (int l = 0; l < 6; l++)
      d->pp[l] += s->pp[l];
    for (int q = 0; q < 2; q++)
      for (int l = 0; l < 5; l++)
        d->q[q][l] += s->q[q][l];
    if (!psi)
      continue;
    for (int l = 0; l < 4; l++)
      d->q[2][l] += s->q[2][l] * im;
    d->q[2][4] += s->q[2][4] * im * im;
    d->psi_n += s->psi_n;
    for (int l = 0; l < 3; l++)
      d->psi_p[l] += s->psi_p[l];
    for (int l = 0; l < 6; l++)
      d->psi_pp[l] += s->psi_pp[l];
  }
}

void
gn_polar_hist_add(gn_polar_hist *h, double c, double s, double fn, double ft)
{
  double p[3];
  gni_polar_legendre(c, p);
  /* straight into the contact's group, psi = ft/(mu fn) as it is */
  int r_ok = h->mu > 0 && fn > 0 && isfinite(ft);
  msum_add(&h->msum[h->n % GN_POLAR_GROUPS], p, fn, ft, r_ok,
           r_ok ? ft / (h->mu * fn) : 0.0);
  add_bin(h, c, s, fn, ft);
}

/* The unit normal and the forces of contact k (gn_polar_contact without
 * its argument checks) */
static inline int
contact(const gn_snapshot *s, size_t k, double n[3], double *fn, double *ft,
        int *open)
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
  double il = 1.0 / len;
  for (int a = 0; a < 3; a++)
    n[a] = l[a] * il;
  double v = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
  *fn = v;
  double t[3];
  if (s->has & GN_SNAPSHOT_HAS_FT)
    for (int a = 0; a < 3; a++)
      t[a] = s->ft[3 * k + a];
  else
    for (int a = 0; a < 3; a++)
      t[a] = f[a] - v * n[a];
  *ft = gni_norm3(t);
  return 1;
}

int
gn_polar_contact(const gn_snapshot *s, size_t k, double n[3], double *fn,
                 double *ft, int *open)
{
  return contact(s, k, n, fn, ft, open);
}

int
gn_polar_hist_snapshot(gn_polar_hist *const *h, size_t nh, const gn_snapshot *s,
                       const double a[3])
{
  if (!(fabs(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] - 1.0) <= 1e-12))
    return GN_EINVAL;
  /* the moment sums do not depend on the binning: once per contact, into
   * local groups merged into every histogram at the end */
  gn_polar_msum acc[GN_POLAR_GROUPS];
  size_t kept = 0, g = 0;
  memset(acc, 0, sizeof acc);
  /* the positions of the contacts' particles are read in the contacts'
   * order, which need not follow the particles': fetch them PF contacts
   * ahead (the branch vector itself when the dump gives it) */
  enum { PF = 16 };
  int pos = !(s->has & GN_SNAPSHOT_HAS_BRANCH);
  for (size_t k = 0; k < s->m; k++) {
    double n[3], fn, ft;
    int open;
    if (pos && k + PF < s->m) {
      size_t i = s->i[k + PF], j = s->j[k + PF];
      __builtin_prefetch(s->x + 3 * i);
      if (j != GN_SNAPSHOT_NO_PARTICLE)
        __builtin_prefetch(s->x + 3 * j);
    }
    if (!contact(s, k, n, &fn, &ft, &open)) {
      for (size_t q = 0; q < nh && !open; q++)
        h[q]->skipped++;
      continue;
    }
    double c, sn, p[3];
    gni_polar_angle(n, a, &c, &sn);
    gni_polar_legendre(c, p);
    int r_ok = fn > 0 && isfinite(ft);
    msum_add(&acc[g], p, fn, ft, r_ok, r_ok ? ft / fn : 0.0);
    if (++g == GN_POLAR_GROUPS)
      g = 0;
    kept++;
    for (size_t q = 0; q < nh; q++)
      add_bin(h[q], c, sn, fn, ft);
  }
  /* each histogram got the kept contacts after its h->n - kept before */
  for (size_t q = 0; q < nh; q++)
    msum_merge(h[q], acc, h[q]->n - kept);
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
  double m2;
  gni_polar_bin_stat(h, GN_POLAR_QUANTITY_FN, b, &o->fn, &o->fn_err, &m2);
  gni_polar_bin_stat(h, GN_POLAR_QUANTITY_FT, b, &o->ft, &o->ft_err, &m2);
  if (c < 2)
    o->flags |= GN_POLAR_FLAG_FEW_CONTACTS;
  if (!(h->mu > 0))
    o->flags |= GN_POLAR_FLAG_NO_MU;
  else
    gni_polar_bin_stat(h, GN_POLAR_QUANTITY_PSI, b, &o->psi, &o->psi_err, &m2);
  return GN_OK;
}

size_t
gni_polar_bin_stat(const gn_polar_hist *h, gn_polar_quantity q, size_t b,
                   double *mean, double *se, double *m2)
{
  const double *k0 = q == GN_POLAR_QUANTITY_FN   ? h->fn_k
                     : q == GN_POLAR_QUANTITY_FT ? h->ft_k
                                                 : h->psi_k;
  const double *s1 = q == GN_POLAR_QUANTITY_FN   ? h->fn_s1
                     : q == GN_POLAR_QUANTITY_FT ? h->ft_s1
                                                 : h->psi_s1;
  const double *s2 = q == GN_POLAR_QUANTITY_FN   ? h->fn_s2
                     : q == GN_POLAR_QUANTITY_FT ? h->ft_s2
                                                 : h->psi_s2;
  size_t n = q == GN_POLAR_QUANTITY_PSI ? h->psi_n[b] : h->count[b];
  *mean = *se = *m2 = NAN;
  if (n >= 1) {
    double C = (double)n;
    /* the sums of finite values overflow only for forces beyond ~1e154
     * (the squares): +inf then, never nan (gni_overflowed) */
    *mean = gni_overflowed(k0[b] + s1[b] / C);
    double v = gni_overflowed(s2[b] - s1[b] * s1[b] / C);
    *m2 = v > 0 ? v : 0.0; /* rounding may leave v < 0 for equal values */
    if (n >= 2)
      *se = sqrt(*m2 / (C - 1.0) / C);
  }
  return n;
}
