/* gn_common.h -- types shared by all granum modules.
 *
 * gn_result follows gsl_sf_result: a value with an honest absolute error
 * estimate.  Functions `int gn_<module>_<name>_e(..., gn_result *r)` fill
 * it and return a status; the plain `double gn_<module>_<name>(...)`
 * returns r.val or NaN on error (HACKING, section 4).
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

/* The directory of granum's data tables (the papers' tables that
 * gn_jam_state_load and gn_jam_qset_load read): $GRANUM_DATADIR when it is
 * set and not empty, else the installed $(pkgdatadir)/data compiled in at
 * configure time.  Never a build-tree path.  A static or environment
 * string: do not free it. */
const char *gn_datadir(void);

/* Remove every temporary file of an output being written (the library
 * writes each output file under a temporary name beside it and renames it
 * into place when complete).  Async-signal-safe: meant for a handler of
 * SIGINT, SIGTERM, SIGHUP that then ends the process; the writers'
 * handles are not usable afterwards.  Returns the number removed.  Only
 * the first 64 outputs open at once are tracked. */
int gn_tempfiles_unlink(void);

#ifdef __cplusplus
}
#endif
#endif /* GN_COMMON_H */
