/* gn_hertz.h -- the contact integrals I1, I2 of Hertz spheres under an
 * axisymmetric strain: La Ragione, Gammariello & Recchia, Phys. Rev. E 94,
 * 062904 (2016), cited as [LR16], Eqs. (16), (17) and Appendix C.  The
 * moduli built on them are in gn_moduli.h.
 *
 * Notation of [LR16]: b = Delta - 2 gamma, c = 6 gamma (Eq. 9), strains.
 */
#ifndef GN_HERTZ_H
#define GN_HERTZ_H

#include <stddef.h>

#include "gn_common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the integrals I1, I2 (Eqs. 16, 17) ---------------------------------
 *
 *   I1(b,c) = int_0^pi (b + c cos^2 t)_+^(1/2) sin^3 t dt
 *   I2(b,c) = int_0^pi (b + c cos^2 t)_+^(1/2) cos^2 t sin t dt
 *
 * where (x)_+ = max(x, 0): the integrand is zero where b + c cos^2 t < 0
 * (open contacts).  Defined on the whole plane; homogeneous of degree 1/2,
 * I(l b, l c) = sqrt(l) I(b, c).  Special values: c = 0, b > 0: I1 = 4
 * sqrt(b)/3, I2 = 2 sqrt(b)/3; b = 0, c > 0: I1 = I2 = sqrt(c)/2;
 * b <= 0 and b + c <= 0: I1 = I2 = 0.  Every err is an absolute bound on
 * |val - exact|; a result below DBL_MIN (which can underflow to 0 while
 * some contact is closed, e.g. I2 ~ pi b^2/(8 |c|^(3/2)) for b + c < 0)
 * has err >= DBL_TRUE_MIN.
 *
 * Methods:
 *  GN_HERTZ_METHOD_PAPER   Appendix C (C1, C2) of [LR16] as printed, in double.
 *                   Only b > 0, c > 0 (GN_EDOM elsewhere); cancels as
 *                   c/b -> 0 and overflows for c > ~1e205 (the honest err
 *                   estimate grows accordingly; non-finite -> GN_ERANGE).
 *  GN_HERTZ_METHOD_CLOSED  cancellation-free closed forms on the whole plane
 *                   (asinh, atan2, log1p forms; convergent positive series
 *                   next to the boundaries c/b -> 0, b + c -> 0+ with
 *                   b < 0), evaluated in long double, scale factored out.
 *  GN_HERTZ_METHOD_SERIES  Taylor series in t = c/b (b > 0, |t| < 1 only, else
 *                   GN_EDOM); GN_EMAXITER when 4000 terms are not enough.
 *  GN_HERTZ_METHOD_QUAD    GSL QAG (21-point Gauss-Kronrod) where the integrand
 * is smooth on the contact support, QAGS where it ends in a square-root zero,
 * at relative tolerance `tol` (default 1e-12); the support is found exactly and
 *                   mapped onto [0, 1] by an exact change of variable;
 *                   where the integrand bends sharply (c >> b, b + c -> 0)
 *                   QAGP gets break points at the bend and at 4, 16, 64...
 *                   times its width.
 *  GN_HERTZ_METHOD_GAUSS   GSL fixed-order Gauss-Legendre (order `order`,
 * default 32) on the support; err = |Q_n - Q_(n/2)|; GN_ELOSS (err >= |val|)
 * where the integrand bends on a scale the rule cannot resolve (c/b > ~n^2/16,
 * b + c -> 0). GN_HERTZ_METHOD_AUTO    the cheapest accurate one: series in
 * double for b > 0, |c| <= b/8, CLOSED elsewhere.  Within 4 ulp of the exact
 * value (measured: at most 2 ulp at 961 points; tests/test-moduli.c, two
 * independent sets of mpmath references) where long double is wider than double
 * (x87 80-bit, IEEE quad); where it is not, the error estimate of CLOSED grows
 * to ~65 DBL_EPSILON.
 */
typedef enum {
  GN_HERTZ_METHOD_AUTO = 0,
  GN_HERTZ_METHOD_PAPER,
  GN_HERTZ_METHOD_CLOSED,
  GN_HERTZ_METHOD_SERIES,
  GN_HERTZ_METHOD_QUAD,
  GN_HERTZ_METHOD_GAUSS
} gn_hertz_method;

/* "auto", "paper", "closed", "series", "quad", "gauss" (NULL if unknown). */
const char *gn_hertz_method_name(gn_hertz_method m);
/* Parse a method name; GN_OK or GN_EINVAL. */
int gn_hertz_method_parse(const char *name, gn_hertz_method *m);

/* Workspace for QUAD and GAUSS (GSL integration workspace and Gauss-Legendre
 * tables), reusable across calls, one per thread.  The other methods need
 * none. */
typedef struct gn_hertz_workspace gn_hertz_workspace;
/* order: Gauss-Legendre order (even, >= 4; 0 for the default 32).  NULL on
 * allocation failure. */
gn_hertz_workspace *gn_hertz_workspace_alloc(size_t order);
void gn_hertz_workspace_free(gn_hertz_workspace **ws);

/* I1, I2 by `method`.  tol: relative tolerance of QUAD (<= 0: 1e-12),
 * ignored by the others.  ws may be NULL (QUAD and GAUSS then allocate and
 * free one per call).  Returns GN_OK; GN_EDOM (val = err = NaN) for NaN
 * input or outside a method's domain; GN_ERANGE (PAPER overflow),
 * GN_EMAXITER (SERIES), GN_ELOSS/GN_ESOLVER (QUAD: the GSL status), each
 * with the best value found and its error estimate; GN_ENOMEM. */
int gn_hertz_integrals_method_e(double b, double c, gn_hertz_method method,
                                double tol, gn_hertz_workspace *ws,
                                gn_result *I1, gn_result *I2);
/* AUTO: GN_OK for every finite (b, c).  Infinite input gives the limit (0
 * or +Inf, GN_OK) except +Inf against -Inf (no limit: GN_EDOM, NaN); NaN
 * input is GN_EDOM.  (The other methods take finite input only.) */
int gn_hertz_integrals_e(double b, double c, gn_result *I1, gn_result *I2);
/* Plain forms (AUTO): NaN only for NaN input (and b, c = +-Inf, -+Inf). */
double gn_hertz_I1(double b, double c);
double gn_hertz_I2(double b, double c);

#ifdef __cplusplus
}
#endif
#endif /* GN_HERTZ_H */
