/* gn_common.h -- types shared by all granum modules.
 *
 * gn_result follows gsl_sf_result: a value with an honest absolute error
 * estimate.  Functions `int gn_X_e(..., gn_result *r)` fill it and return a
 * status; the plain `double gn_X(...)` returns r.val or NaN on error.
 */
#ifndef GN_COMMON_H
#define GN_COMMON_H

#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double val; /* the value */
  double err; /* absolute error estimate, >= 0 */
} gn_result;

/* Library version, e.g. "0.1.0". */
const char *gn_version(void);

#ifdef __cplusplus
}
#endif
#endif /* GN_COMMON_H */
