/* pdf.c -- normal and tangential force PDFs in cones about three axes and
 * for all contacts (imole-2014 §IV F, Fig. 14), gn_polar.h.
 */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_polar.h>

#include "polar/polar_impl.h"

void
gn_polar_pdf_opts_init(gn_polar_pdf_opts *o)
{
  o->nbins = 40;
  o->log = 0;
  o->fmin = 0.0;
  o->fmax = 5.0;
  o->chi = 0.8;
}

int
gn_polar_pdf_init(gn_polar_pdf *p, const gn_polar_pdf_opts *o)
{
  memset(p, 0, sizeof *p);
  if (o->nbins < 1 || o->nbins > ((size_t)1 << 24) || !(o->chi >= 0)
      || !(o->chi <= 1) || !(o->fmax > o->fmin) || !isfinite(o->fmax)
      || !(o->fmin >= 0) || (o->log && !(o->fmin > 0)))
    return GN_EINVAL;
  p->o = *o;
  p->count = calloc(GN_POLAR_PDF_NSETS * o->nbins, sizeof *p->count);
  return p->count ? GN_OK : GN_ENOMEM;
}

void
gn_polar_pdf_free(gn_polar_pdf *p)
{
  free(p->count);
  memset(p, 0, sizeof *p);
}

/* the bin of f* (or nbins when outside [fmin, fmax]) */
static size_t
bin_of(const gn_polar_pdf_opts *o, double f)
{
  double u;
  if (!(f >= o->fmin) || !(f <= o->fmax))
    return o->nbins;
  if (o->log)
    u = log(f / o->fmin) / log(o->fmax / o->fmin);
  else
    u = (f - o->fmin) / (o->fmax - o->fmin);
  size_t b = (size_t)(u * (double)o->nbins);
  return b < o->nbins ? b : o->nbins - 1;
}

static void
put(gn_polar_pdf *p, int set, double f)
{
  size_t b = bin_of(&p->o, f);
  if (b < p->o.nbins)
    p->count[(size_t)set * p->o.nbins + b]++;
  else
    p->outside[set]++;
}

int
gn_polar_pdf_snapshot(gn_polar_pdf *p, const gn_snapshot *s,
                      const double a[3][3])
{
  for (int k = 0; k < 3; k++)
    if (!(fabs(a[k][0] * a[k][0] + a[k][1] * a[k][1] + a[k][2] * a[k][2] - 1.0)
          <= 1e-12))
      return GN_EINVAL;
  memset(p->count, 0, GN_POLAR_PDF_NSETS * p->o.nbins * sizeof *p->count);
  memset(p->outside, 0, sizeof p->outside);
  memset(p->n_cone, 0, sizeof p->n_cone);
  p->n = 0;
  p->flags = 0;
  double sfn = 0, sft = 0;
  for (size_t k = 0; k < s->m; k++) {
    double n[3], fn, ft;
    int open;
    if (gn_polar_contact(s, k, n, &fn, &ft, &open)) {
      p->n++;
      sfn += fn;
      sft += ft;
    }
  }
  if (!isfinite(sfn) || !isfinite(sft)) {
    /* the sum overflowed (forces near DBL_MAX): the mean of finite values
     * is finite, summed as fn/n (not used otherwise: the same rounding as
     * before for every representable sum) */
    sfn = sft = 0;
    for (size_t k = 0; k < s->m; k++) {
      double n[3], fn, ft;
      int open;
      if (gn_polar_contact(s, k, n, &fn, &ft, &open)) {
        sfn += fn / (double)p->n;
        sft += ft / (double)p->n;
      }
    }
    p->fn_mean = sfn;
    p->ft_mean = sft;
  } else {
    p->fn_mean = p->n ? sfn / (double)p->n : NAN;
    p->ft_mean = p->n ? sft / (double)p->n : NAN;
  }
  if (p->n == 0) {
    p->flags |= GN_POLAR_FLAG_NO_CONTACTS | GN_POLAR_FLAG_EMPTY_CONE;
    return GN_OK;
  }
  for (size_t k = 0; k < s->m; k++) {
    double n[3], fn, ft;
    int open;
    if (!gn_polar_contact(s, k, n, &fn, &ft, &open))
      continue;
    double fs = fn / p->fn_mean, ts = ft / p->ft_mean;
    put(p, 0, fs);
    put(p, 4, ts);
    for (int q = 0; q < 3; q++) {
      double c, sn;
      gni_polar_angle(n, a[q], &c, &sn);
      if (fabs(c) > p->o.chi) {
        p->n_cone[q]++;
        put(p, 1 + q, fs);
        put(p, 5 + q, ts);
      }
    }
  }
  for (int q = 0; q < 3; q++)
    if (p->n_cone[q] == 0)
      p->flags |= GN_POLAR_FLAG_EMPTY_CONE;
  return GN_OK;
}

int
gn_polar_pdf_bin(const gn_polar_pdf *p, size_t b, double *lo, double *hi,
                 double *mid, double P[GN_POLAR_PDF_NSETS])
{
  const gn_polar_pdf_opts *o = &p->o;
  if (b >= o->nbins)
    return GN_EINVAL;
  double B = (double)o->nbins;
  if (o->log) {
    double r = log(o->fmax / o->fmin);
    *lo = o->fmin * exp(r * (double)b / B);
    *hi = b + 1 == o->nbins ? o->fmax : o->fmin * exp(r * (double)(b + 1) / B);
    *mid = sqrt(*lo * *hi);
  } else {
    double d = (o->fmax - o->fmin) / B;
    *lo = o->fmin + d * (double)b;
    *hi = b + 1 == o->nbins ? o->fmax : o->fmin + d * (double)(b + 1);
    *mid = 0.5 * (*lo + *hi);
  }
  double df = *hi - *lo;
  for (int k = 0; k < GN_POLAR_PDF_NSETS; k++) {
    size_t n = k % 4 == 0 ? p->n : p->n_cone[k % 4 - 1];
    double scale = k < 4 ? p->fn_mean : p->ft_mean;
    P[k] = n > 0 && scale > 0 && isfinite(scale)
               ? (double)p->count[(size_t)k * o->nbins + b] / ((double)n * df)
               : NAN;
  }
  return GN_OK;
}
