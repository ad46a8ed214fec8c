/* test-gsl-handler.c -- the library never reaches GSL's aborting error
 * handler, whatever its caller did.
 *
 * This program never calls gsl_set_error_handler*() on the library's
 * behalf (the other tests and the tools switch the handler off, which hid
 * the aborts): GSL's default handler is in place, and every GSL-using entry
 * point of libgranum is driven through its failure paths (tolerances GSL
 * cannot reach, roundoff, singular data, iteration limits, underflow in
 * gsl_cdf).  Before core/gsl.c the first call below was killed with
 * SIGABRT (exit 134): QAGP's "tolerance cannot be achieved".  Each call
 * must return a granum status.  Two children check that the caller's own
 * GSL calls still behave as without granum: the default handler still
 * aborts them, and a handler installed by the caller before granum's first
 * call still receives them (and none of granum's). */
#include <config.h>

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <granum/granum.h>

#include "tap.h"

/* a GN_ status: gn_strerror knows it */
static int
is_status(int s)
{
  return strcmp(gn_strerror(s), "unknown status") != 0;
}

static double
one(double x, void *p)
{
  (void)p;
  return x;
}

/* the caller's own failing GSL call: an impossible tolerance */
static int
caller_gsl_error(void)
{
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(10);
  gsl_function F = { one, NULL };
  double r, err;
  int s
      = gsl_integration_qag(&F, 0, 1, 0, 0, 10, GSL_INTEG_GAUSS21, w, &r, &err);
  gsl_integration_workspace_free(w);
  return s;
}

static int caller_handler_calls;
static void
caller_handler(const char *reason, const char *file, int line, int err)
{
  (void)reason, (void)file, (void)line, (void)err;
  caller_handler_calls++;
}

static int
hertz_quad_fails(void)
{
  gn_result a, b;
  return gn_hertz_integrals_method_e(1, -0.999999999, GN_HERTZ_METHOD_QUAD,
                                     1e-15, NULL, &a, &b);
}

int
main(void)
{
  /* child 1: the caller's handler, installed before any granum call,
   * sees the caller's error and none of granum's */
  pid_t pid = fork();
  if (pid == 0) {
    gsl_set_error_handler(caller_handler);
    int s = hertz_quad_fails();
    int before = caller_handler_calls;
    int t = caller_gsl_error();
    _exit(s != GN_OK && before == 0 && t == GSL_EBADTOL
                  && caller_handler_calls == 1
              ? 0
              : 1);
  }
  int ws;
  waitpid(pid, &ws, 0);
  tap_ok(WIFEXITED(ws) && WEXITSTATUS(ws) == 0,
         "a handler the caller installed first gets the caller's GSL error "
         "and none of granum's");

  /* ---- every GSL-using entry point, through its failure paths ---- */
  gn_result I1, I2, r;
  int s = hertz_quad_fails();
  tap_ok(s != GN_OK && is_status(s),
         "hertz QUAD b = 1, c = -0.999999999, tol 1e-15: returns %d (%s)", s,
         gn_strerror(s));
  s = gn_hertz_integrals_method_e(1, 3, GN_HERTZ_METHOD_QUAD, 1e-300, NULL, &I1,
                                  &I2);
  tap_ok(is_status(s), "hertz QUAD tol 1e-300: returns %d (%s)", s,
         gn_strerror(s));
  s = gn_hertz_integrals_method_e(1e-9, 1e9, GN_HERTZ_METHOD_QUAD, 1e-15, NULL,
                                  &I1, &I2);
  tap_ok(is_status(s), "hertz QUAD c/b = 1e18, tol 1e-15: returns %d (%s)", s,
         gn_strerror(s));
  s = gn_hertz_integrals_method_e(1, -0.999999999, GN_HERTZ_METHOD_GAUSS, 0,
                                  NULL, &I1, &I2);
  tap_ok(is_status(s), "hertz GAUSS at the bend: returns %d (%s)", s,
         gn_strerror(s));
  gn_hertz_workspace *hw = gn_hertz_workspace_alloc(4);
  tap_ok(hw != NULL, "hertz workspace of order 4");
  s = gn_hertz_integrals_method_e(1e-12, 1e12, GN_HERTZ_METHOD_QUAD, 1e-15, hw,
                                  &I1, &I2);
  tap_ok(is_status(s), "hertz QUAD with a workspace, c/b = 1e24: %d (%s)", s,
         gn_strerror(s));
  gn_hertz_workspace_free(&hw);

  double C[3][3][3][3];
  gn_moduli_stiffness_spec sp
      = { GN_MODULI_MODEL_HERTZ, 1, -0.999999999, 0, 0, 6, 1.2 };
  s = gn_moduli_full_tensor(&sp, C);
  tap_ok(is_status(s), "moduli full tensor at b + c -> 0+: %d (%s)", s,
         gn_strerror(s));
  gn_moduli_general g = { 0.3, 0.2, 0.1, 0.5, 1e-12, 1e12, 0, 6, 1.2 };
  s = gn_moduli_general_tensor(&g, C, NULL);
  tap_ok(is_status(s),
         "moduli general tensor (moment quadrature), c/b = "
         "1e24: %d (%s)",
         s, gn_strerror(s));

  gn_poly_dist d;
  gn_poly_lognormal(&d, 1, 3);
  s = gn_poly_coord_e(&d, 6, 50 * 2.220446049250313e-16, &r);
  tap_ok(is_status(s), "poly coord, lognormal sigma 3, tol 50 eps: %d (%s)", s,
         gn_strerror(s));
  s = gn_poly_g3_e(&d, 50 * 2.220446049250313e-16, &r);
  tap_ok(is_status(s), "poly g3, lognormal sigma 3, tol 50 eps: %d (%s)", s,
         gn_strerror(s));
  gn_poly_power(&d, -3.5, 1, 1e6);
  s = gn_poly_g3_e(&d, 50 * 2.220446049250313e-16, &r);
  tap_ok(is_status(s), "poly g3, power -3.5, w = 1e6: %d (%s)", s,
         gn_strerror(s));

  gn_wc_params wp;
  gn_wc_params_init(&wp);
  double roots[3], sig;
  size_t n;
  s = gn_wc_stress_roots(&wp, 0.6, 1e-300, 1e-300, 1e300, 3, roots, 3, &n);
  tap_ok(is_status(s), "wc stress roots over 600 decades, 3 points: %d (%s)", s,
         gn_strerror(s));
  s = gn_wc_dst_stresses(&wp, 0.63999999, 1e-300, 1e300, 3, roots, 3, &n);
  tap_ok(is_status(s), "wc DST stresses next to phi0: %d (%s)", s,
         gn_strerror(s));
  s = gn_wc_jamming_stress(&wp, 0.58 + 1e-15, &sig);
  tap_ok(is_status(s), "wc jamming stress next to phim: %d (%s)", s,
         gn_strerror(s));

  /* singular data: every x equal; and one iteration allowed */
  double x[5] = { 0.7, 0.7, 0.7, 0.7, 0.7 }, y[5] = { 1, 2, 3, 4, 5 };
  double z[5] = { 6, 6, 6, 6, 6 };
  gn_fit_data fd = { 5, x, y, z, NULL };
  gn_fit_opts fo;
  gn_fit_result fr;
  gn_fit_opts_init(GN_FIT_LAW_PSTAR, &fo);
  fo.nonlinear = 1;
  s = gn_fit(GN_FIT_LAW_PSTAR, &fd, &fo, &fr, NULL);
  tap_ok(s != GN_OK && is_status(s), "fit pstar, every x equal: %d (%s)", s,
         gn_strerror(s));
  double x2[5] = { 0.65, 0.66, 0.67, 0.68, 0.69 };
  fd.x = x2;
  gn_fit_opts_init(GN_FIT_LAW_CSTAR, &fo);
  fo.nonlinear = 1;
  fo.maxiter = 1;
  fo.xtol = fo.gtol = 1e-300;
  s = gn_fit(GN_FIT_LAW_CSTAR, &fd, &fo, &fr, NULL);
  tap_ok(is_status(s), "fit cstar, one iteration, tol 1e-300: %d (%s)", s,
         gn_strerror(s));

  double rad[4];
  s = gn_dem_radii_uniform(4, 1, 2, 1, rad);
  tap_ok(s == GN_OK && rad[0] >= 2.0 / 3 && rad[0] <= 4.0 / 3,
         "dem radii (GSL mt19937)");

  /* gsl_cdf_chisq_Q underflows (an error report) for a huge W */
  gn_polar_fit pf;
  memset(&pf, 0, sizeof pf);
  pf.order = 6;
  pf.eps[1] = pf.eps[2] = 1e3;
  for (int k = 0; k < 4; k++)
    pf.cov[k][k] = 1e-9;
  int order;
  double pv;
  s = gn_polar_order_select(&pf, 0.05, &order, &pv);
  tap_ok(is_status(s), "polar order test, W = 1e15 (Q underflows): %d (%s)", s,
         gn_strerror(s));

  /* child 2: after all this, the caller's own GSL error still meets GSL's
   * default handler (abort), as it would without granum */
  pid = fork();
  if (pid == 0) {
    int devnull = open("/dev/null", 1);
    if (devnull >= 0)
      dup2(devnull, 2);
    caller_gsl_error();
    _exit(0);
  }
  waitpid(pid, &ws, 0);
  tap_ok(WIFSIGNALED(ws) && WTERMSIG(ws) == SIGABRT,
         "the caller's own GSL error still aborts under GSL's default "
         "handler");
  return tap_done();
}
