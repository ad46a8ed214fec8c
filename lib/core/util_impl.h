/* util_impl.h -- private: small 3-vector helpers shared by the library's
 * modules (contacts, dem, tensor, cg, region), so that each does not define its
 * own. Header-only and static inline: they sit in the DEM kernel's inner loops,
 * where a call into another translation unit would cost (no LTO). */
#ifndef GN_UTIL_IMPL_H
#define GN_UTIL_IMPL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* 1 on a little-endian host (the .vti byte_order, HDF5's stored
 * little-endian data) */
static inline int
gni_host_little_endian(void)
{
  const uint16_t one = 1;
  unsigned char b;
  memcpy(&b, &one, 1);
  return b == 1;
}

/* a . b */
static inline double
gn_dot3(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* c = a x b (c must not alias a or b) */
static inline void
gn_cross3(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* |a| without overflow or underflow of the squares (a force of 1e200 has a
 * finite length; hypot's scaling, taken only beyond 1e150 or below 1e-150) */
static inline double
gni_norm3(const double a[3])
{
  double s = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  if (s < 1e300 && s > 1e-300)
    return sqrt(s);
  double m = fmax(fabs(a[0]), fmax(fabs(a[1]), fabs(a[2])));
  if (!(m > 0) || isinf(m))
    return m > 0 ? m : sqrt(s);
  double x = a[0] / m, y = a[1] / m, z = a[2] / m;
  return m * sqrt(x * x + y * y + z * z);
}

/* A sum of finite terms (every reader bounds its values, gn_snapshot_check)
 * is nan only when terms of both signs overflowed (inf - inf): returned as
 * +inf, so that an overflow is never taken for the documented nan of a
 * missing value (the tools refuse an inf row, issue 9). */
static inline double
gni_overflowed(double x)
{
  return isnan(x) ? INFINITY : x;
}

/* Gauss-Legendre nodes x and weights w of order n on [0, 1] (Newton on
 * P_n; shared by the cg line integrals and the region volumes). */
static inline void
gni_gauss_legendre(int n, double *x, double *w)
{
  for (int i = 0; i < n; i++) {
    double z = cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; it++) {
      double p0 = 1, p1 = z; /* P_{n-1}, P_n after the loop */
      for (int k = 2; k <= n; k++) {
        double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      double dz = p1 / dp;
      z -= dz;
      if (fabs(dz) < 1e-16)
        break;
    }
    x[i] = 0.5 * (1 - z);
    w[i] = 1.0 / ((1 - z * z) * dp * dp);
  }
}

#endif
