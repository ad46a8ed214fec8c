/* tap.h -- a minimal TAP producer for granum's test programs.
 *
 * Every check prints "ok N - name" or "not ok N - name" (with the values
 * that failed as a "#" diagnostic); tap_done() prints the plan "1..N" and
 * returns the exit status (0 when all passed).  The Automake TAP driver
 * counts every check, so the test totals count assertions, not programs.
 *
 * Header-only, static functions: include it in exactly one file per test.
 */
#ifndef GN_TAP_H
#define GN_TAP_H

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int tap_n_ = 0, tap_fail_ = 0; /* one test program, one thread */

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline int
tap_ok(int cond, const char *fmt, ...)
{
  va_list ap;
  tap_n_++;
  if (!cond)
    tap_fail_++;
  printf("%sok %d - ", cond ? "" : "not ", tap_n_);
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  putchar('\n');
  fflush(stdout);
  return cond;
}

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static inline void
tap_diag(const char *fmt, ...)
{
  va_list ap;
  fputs("# ", stdout);
  va_start(ap, fmt);
  vprintf(fmt, ap);
  va_end(ap);
  putchar('\n');
}

/* |got - ref| <= abs_tol + rel_tol*|ref|; NaN never passes unless both NaN. */
static inline int
tap_near(double got, double ref, double rel_tol, double abs_tol,
         const char *name)
{
  int ok;
  if (isnan(ref))
    ok = isnan(got);
  else if (isinf(ref))
    ok = (got == ref);
  else
    ok = fabs(got - ref) <= abs_tol + rel_tol * fabs(ref);
  tap_ok(ok, "%s", name);
  if (!ok)
    tap_diag(
        "got %.17g, expected %.17g (rel err %.3g, rel tol %.3g, abs tol %.3g)",
        got, ref, ref != 0 ? fabs(got - ref) / fabs(ref) : fabs(got), rel_tol,
        abs_tol);
  return ok;
}

/* ulp of |x| = 2^(e-53) for |x| in [2^(e-1), 2^e); DBL_TRUE_MIN for a
 * subnormal x (the spacing of doubles there) */
static inline double
tap_ulp(double x)
{
  int ex;
  frexp(fabs(x), &ex);
  return fmax(ldexp(1.0, ex - 53), DBL_TRUE_MIN);
}

/* Distance in units in the last place between two doubles (same sign). */
static inline double
tap_ulps(double a, double b)
{
  if (a == b)
    return 0.0;
  return fabs(a - b) / tap_ulp(fmax(fabs(a), fabs(b)));
}

static inline int
tap_skip(const char *why)
{
  tap_n_++;
  printf("ok %d # SKIP %s\n", tap_n_, why);
  return 1;
}

static inline int
tap_done(void)
{
  printf("1..%d\n", tap_n_);
  return tap_fail_ ? 1 : 0;
}

#endif /* GN_TAP_H */
