/* gn_poly.h -- particle size distributions, their moments, the polydispersity
 * factor g3 and the coordination number of the "solid angle" model.
 *
 * Sources: kumar-2014 §4.1 (Eq. 7: the distribution uniform in radius;
 * Eq. 8: the approximate g3) and the luding slides ("Coordination number -
 * Analytical model", "Trace of fabric": the solid angle Omega(r), C(r),
 * C and the exact g3 as a ratio of integrals).
 *
 * A distribution is a small value type, gn_poly_dist, filled by one of the
 * constructors below and then passed by const pointer.  It owns no memory:
 * the discrete kind (mixtures, empirical lists of radii) points into the
 * caller's arrays, which must outlive it -- so a snapshot analyser can wrap
 * the radius array of a dump without copying.  Radii are in any length
 * unit; every function is homogeneous of the degree that its formula says
 * (moments <r^n> have the unit of r^n, g3, Omega and C are numbers).
 *
 * Error codes: GN_EDOM for arguments outside the domain (w < 1, NaN,
 * radii <= 0, negative weights, divergent moments), GN_EINVAL for missing
 * data (NULL arrays, an empty list, a tolerance GSL cannot meet),
 * GN_ERANGE when a moment overflows, GN_ELOSS / GN_EMAXITER / GN_ESOLVER
 * when GSL's quadrature does not reach the tolerance (val and err are then
 * GSL's best estimate; on every other error they are NaN).  The plain
 * double functions return NaN on any error.
 */
#ifndef GN_POLY_H
#define GN_POLY_H

#include <stddef.h>

#include "gn_common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Eq. 8's constants as kumar-2014 prints them (rounded). */
#define GN_POLY_B2_PAPER 1.077
#define GN_POLY_C2_PAPER 0.2629
/* The luding slides' exact constants (checked with mpmath, 50 digits):
 *   a2 = Omega(<r>)/(4 pi) = (1 - sqrt(3)/2)/2,
 *   B2 = sqrt(3)/(24 a2) = 1/2 + 1/sqrt(3),
 *   C2 = B2 (B2 - 5/6)   = (3 + sqrt(3))/18.
 * B2 and C2 are the first- and second-order Taylor coefficients of
 * Omega(<r>)/Omega(r) in x = r/<r> - 1 (derivation in poly.c). */
#define GN_POLY_A2 0.06698729810778067661813841
#define GN_POLY_B2 1.077350269189625764509149
#define GN_POLY_C2 0.2628917115316042940848581

typedef enum {
  GN_POLY_KIND_POWER = 1, /* f(r) proportional to r^k on [rmin, rmax] */
  GN_POLY_KIND_LOGNORMAL, /* ln r normal with standard deviation sigma */
  GN_POLY_KIND_DISCRETE   /* sum_i x_i delta(r - r_i): mixtures, empirical */
} gn_poly_kind;

typedef struct {
  gn_poly_kind kind;
  double mean; /* <r> > 0, every kind */
  /* GN_POLY_KIND_POWER: k = 0 uniform in radius (Eq. 7), 1 uniform in surface,
   * 2 uniform in volume; w = rmax/rmin >= 1 (+inf allowed when k > -1:
   * rmin = 0, the w -> infinity limit) */
  double k, w, rmin, rmax;
  /* GN_POLY_KIND_LOGNORMAL: standard deviation of ln r (>= 0) */
  double sigma;
  /* GN_POLY_KIND_DISCRETE: n radii and number weights (caller-owned; weight
   * NULL = equal weights); wsum = sum of the weights */
  size_t n;
  const double *radius;
  const double *weight;
  double wsum;
} gn_poly_dist;

/* ---- constructors (GN_OK, or GN_EDOM / GN_EINVAL; *d untouched then) -- */

/* Eq. 7: f(r) = (w+1)/(2(w-1)<r>) on [2<r>/(w+1), 2w<r>/(w+1)],
 * mean > 0, w >= 1 (w = 1: monodisperse; w = +inf: uniform on [0, 2<r>]). */
int gn_poly_uniform(gn_poly_dist *d, double mean, double w);
/* Uniform in particle surface (number density flat in 4 pi r^2):
 * f(r) ~ r on [rmin, w rmin], with mean <r>. */
int gn_poly_surface(gn_poly_dist *d, double mean, double w);
/* Uniform in particle volume (number density flat in 4 pi r^3/3):
 * f(r) ~ r^2 on [rmin, w rmin], with mean <r>. */
int gn_poly_volume(gn_poly_dist *d, double mean, double w);
/* The family behind the three: f(r) ~ r^k on [rmin, w rmin], any finite
 * k (k = -3 puts equal particle volume in equal radius intervals), w >= 1,
 * w = +inf only when k > -1.  rmin follows from the mean. */
int gn_poly_power(gn_poly_dist *d, double k, double mean, double w);
/* Log-normal: ln r ~ N(ln<r> - sigma^2/2, sigma^2), so <r> = mean and
 * <r^n> = mean^n exp(n(n-1) sigma^2/2); sigma >= 0 (0: monodisperse). */
int gn_poly_lognormal(gn_poly_dist *d, double mean, double sigma);
/* Discrete: radius[0..n-1] > 0 with number weights weight[] >= 0 (any
 * scale, not all 0), or weight = NULL for an empirical list (each radius
 * counts once).  Binary and ternary mixtures are n = 2, 3.  n = 0 or
 * radius = NULL: GN_EINVAL; a radius <= 0 or not finite, a negative or
 * non-finite weight, or all weights 0: GN_EDOM.  The arrays are not
 * copied. */
int gn_poly_discrete(gn_poly_dist *d, size_t n, const double *radius,
                     const double *weight);

/* ---- moments -------------------------------------------------------- */

/* <r^n> = int r^n f(r) dr for any finite real n.  Closed forms:
 *   power:  rmin^n phi((n+k+1)t) / phi((k+1)t), t = ln w,
 *           phi(x) = expm1(x)/x (no cancellation as w -> 1);
 *   lognormal: mean^n exp(n(n-1) sigma^2/2);
 *   discrete: sum x_i r_i^n / sum x_i (compensated summation).
 * GN_EDOM when the moment diverges (w = inf and n + k + 1 <= 0),
 * GN_ERANGE when it overflows. */
int gn_poly_moment_e(const gn_poly_dist *d, double n, gn_result *r);
double gn_poly_moment(const gn_poly_dist *d, double n);

/* ---- solid angle, C(r), C ------------------------------------------- */

/* The solid angle that a neighbour of radius <r> = mean subtends at the
 * centre of a particle of radius r (luding slides):
 *   Omega(r) = 2 pi (1 - sqrt((r+<r>)^2 - <r>^2)/(r+<r>)),
 * evaluated without cancellation as
 *   Omega(r) = 2 pi <r>^2 / ((r+<r>) (r + <r> + sqrt(r (r + 2<r>)))).
 * r >= 0, mean > 0 (else GN_EDOM).  Omega(0) = 2 pi, Omega(<r>) = 4 pi a2,
 * Omega ~ pi <r>^2/r^2 as r -> infinity. */
int gn_poly_solid_angle_e(double r, double mean, gn_result *res);
double gn_poly_solid_angle(double r, double mean);
/* C(r) = 4 pi cs / Omega(r): the contacts of a particle of radius r when a
 * fraction cs (compacity, the shielded fraction of its surface) is covered
 * by neighbours of radius <r>.  cs >= 0 (else GN_EDOM). */
int gn_poly_coord_r_e(double r, double mean, double cs, gn_result *res);
double gn_poly_coord_r(double r, double mean, double cs);
/* C = int C(r) f(r) dr = 4 pi cs int f(r)/Omega(r) dr.  Continuous kinds by
 * GSL QAGS (power) or QAGI (log-normal) to relative tolerance tol
 * (50 DBL_EPSILON <= tol < 1, else GN_EINVAL); discrete kinds by a sum
 * (tol ignored). */
int gn_poly_coord_e(const gn_poly_dist *d, double cs, double tol,
                    gn_result *res);
double gn_poly_coord(const gn_poly_dist *d, double cs, double tol);

/* ---- g3 --------------------------------------------------------------- */

/* Eq. 8 (kumar-2014; luding slides):
 *   g3 ~ [1 - B2 + C2 + (B2 - 2 C2) <r^4>/(<r><r^3>) + C2 <r^5>/(<r>^2<r^3>)]
 *        / [1 + C2 (<r^2>/<r>^2 - 1)],
 * the exact g3 below with Omega(<r>)/Omega(r) replaced by its second-order
 * Taylor polynomial 1 + B2 x + C2 x^2, x = r/<r> - 1.  Pass
 * GN_POLY_B2_PAPER, GN_POLY_C2_PAPER (the paper's) or GN_POLY_B2,
 * GN_POLY_C2 (exact); any finite B2, C2 are accepted.  g3 = 1 when
 * monodisperse.  The moments <r^4>, <r^5> must exist. */
int gn_poly_g3_eq8_e(const gn_poly_dist *d, double B2, double C2,
                     gn_result *res);
double gn_poly_g3_eq8(const gn_poly_dist *d, double B2, double C2);
/* The exact g3 of the slides, tr F = g3 nu C:
 *   g3 = int r^3 f/Omega dr / (<r^3> int f/Omega dr),
 * quadrature (tolerance tol, as gn_poly_coord_e) for the continuous kinds,
 * a closed-form sum for the discrete ones.  err adds the quadrature error
 * estimates of both integrals to the rounding of the closed forms. */
int gn_poly_g3_e(const gn_poly_dist *d, double tol, gn_result *res);
double gn_poly_g3(const gn_poly_dist *d, double tol);

#ifdef __cplusplus
}
#endif
#endif /* GN_POLY_H */
