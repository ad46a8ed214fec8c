/* polar_impl.h -- helpers shared by the files of lib/polar (not installed).
 */
#ifndef GN_POLAR_IMPL_H
#define GN_POLAR_IMPL_H

#include <granum/gn_polar.h>

/* P_2, P_4, P_6 at x (Legendre polynomials, Horner in x^2). */
static inline void
gni_polar_legendre(double x, double p[3])
{
  double u = x * x;
  p[0] = 0.5 * (3.0 * u - 1.0);
  p[1] = ((35.0 * u - 30.0) * u + 3.0) * 0.125;
  p[2] = (((231.0 * u - 315.0) * u + 105.0) * u - 5.0) * 0.0625;
}

/* cos and sin of the angle between unit vectors n and a: c = n.a,
 * s = |n x a| (no loss near the pole). */
void gni_polar_angle(const double n[3], const double a[3], double *c,
                     double *s);

/* Edges of bin b of h in theta and in x = cos theta (x_lo < x_hi), and
 * dx = x_hi - x_lo computed without cancellation. */
void gni_polar_bin_edges(const gn_polar_hist *h, size_t b, double *th_lo,
                         double *th_hi, double *x_lo, double *x_hi, double *dx);

/* The mean of quantity q (fn, ft or psi) in bin b of h, its standard
 * error sd/sqrt(n) and the sum of squared deviations (NaN without values;
 * se NaN with fewer than 2); returns the number of values n. */
size_t gni_polar_bin_stat(const gn_polar_hist *h, gn_polar_quantity q, size_t b,
                          double *mean, double *se, double *m2);

#endif /* GN_POLAR_IMPL_H */
