/* gsl_impl.h -- private: every call into GSL runs between gni_gsl_enter()
 * and gni_gsl_leave(), so that GSL's error handler never aborts a granum
 * call, whatever handler the caller has (or has not) installed.
 *
 * GSL reports every error (a bad tolerance, roundoff detected by QAG, an
 * iteration limit, a failed allocation, a domain error of gsl_sf/gsl_cdf)
 * through gsl_error(), which calls one process-global handler; the default
 * one aborts.  Checking arguments first cannot prevent all of them (QAG's
 * roundoff and iteration limits depend on the integrand, allocations can
 * fail), and saving/restoring the handler around each call is not thread
 * safe.  So granum installs, once (pthread_once, at the first GSL-using
 * call), a handler that
 *   - inside a granum call on this thread (a thread-local depth > 0) does
 *     nothing: the GSL status is returned and mapped to a GN_ status;
 *   - elsewhere passes the error to the handler that was in place before
 *     (the caller's), or, when that was GSL's default, does what the
 *     default does (message on stderr, abort()): the caller's own GSL
 *     calls behave as without granum.
 * The one remaining way to reach an aborting handler: the caller installs
 * one with gsl_set_error_handler() AFTER granum's first GSL-using call;
 * that replaces granum's handler (GSL keeps one).  HACKING and
 * libgranum(3) say so: install yours before, or use
 * gsl_set_error_handler_off(). */
#ifndef GN_CORE_GSL_IMPL_H
#define GN_CORE_GSL_IMPL_H

void gni_gsl_enter(void);
void gni_gsl_leave(void);

#endif /* GN_CORE_GSL_IMPL_H */
