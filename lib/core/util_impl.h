/* util_impl.h -- private: small 3-vector helpers shared by the library's
 * modules (contacts, dem, tensor), so that each does not define its own.
 * Header-only and static inline: they sit in the DEM kernel's inner loops,
 * where a call into another translation unit would cost (no LTO). */
#ifndef GN_UTIL_IMPL_H
#define GN_UTIL_IMPL_H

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

#endif
