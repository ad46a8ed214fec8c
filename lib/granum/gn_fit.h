/* gn_fit.h -- least-squares fits of the state and jamming laws of gn_jam.h
 * (kumar-2014 Eqs. 10-13, 16-18), with parameter errors.
 *
 * Nonlinear fits use GSL's multifit_nlinear (Levenberg-Marquardt trust
 * region, More scaling, finite-difference Jacobian); a fit whose free
 * parameters enter the law linearly (Eq. 11; Eq. 12 with nuc and alpha
 * held; Eq. 18 with nuc and alpha held) is solved directly by linear least
 * squares with LAPACKE (dgels: QR; the covariance from R^-1 R^-T).
 *
 * Errors: with per-point standard deviations sigma_i the residuals are
 * weighted by 1/sigma_i and the covariance is (J^T W J)^-1 (errors from the
 * given sigma_i; chi2/dof then tests the fit); without them the covariance
 * is scaled by chi2/dof (errors from the scatter).  err[k] = sqrt(cov[k][k]).
 *
 * Every fit returns a status: GN_OK, or GN_EINVAL (too few points, a
 * non-finite datum, a datum outside the law's domain -- both named by
 * index in bad_point --, a parameter that is held but not given), GN_EDOM (the
 * law is not finite at the starting point, or the fit converged outside the
 * law's domain, e.g. beta < 0, nuc <= 0), GN_ESING (the data do not determine
 * the parameters: singular J^T J or R), GN_EMAXITER (no convergence within
 * maxiter), GN_ESOLVER (GSL/LAPACKE failure), with a one-line message in
 * the caller's gn_errctx (the 1-based index of the datum a GN_EINVAL names
 * as its line, no file: the data are in memory).  A failed fit never
 * leaves plausible-looking numbers: par, err are NaN.
 */
#ifndef GN_FIT_H
#define GN_FIT_H

#include <stddef.h>

#include "gn_common.h"
#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  /* (nu, p, C) -> nuc, p0, gamma_p:  p = p0 x (1 - gamma_p x) nu C/nuc,
   * x = ln(nu/nuc)  (Eq. 10 with eps_v = -ln(nu/nuc)); p = 0 for
   * nu < nuc (x < 0: no pressure below jamming) */
  GN_FIT_LAW_PSTAR = 0,
  /* (nu, C*) -> nuc, C0, C1, alpha:  C* = C0 + C1 (nu/nuc - 1)_+^alpha
   * (Eq. 12); by default only C1 is free (nuc given, C0 = 6,
   * alpha = 0.60) */
  GN_FIT_LAW_CSTAR = 1,
  /* (nu, phi_r) -> nuc, phi_c, phi_v:  phi_r = phi_c exp(-phi_v (nu/nuc-1))
   * (Eq. 13); by default phi_c, phi_v free, nuc given */
  GN_FIT_LAW_RATTLERS = 2,
  /* (w, nuc) -> nuc0, nuc_inf:  Eq. 11 (linear) */
  GN_FIT_LAW_NUC_W = 3,
  /* (eps_dev, Q) -> Q_max, Q_0, beta:  Q = Q_max - (Q_max - Q_0) e^(-beta
   * eps_dev)  (Eqs. 16, 17: s_dev or F_dev) */
  GN_FIT_LAW_EVOLUTION = 4,
  /* (nu, Q) -> nuc, Q_max, Q_v, alpha:  Q = Q_max + Q_v e^(-alpha
   * (nu/nuc - 1))  (Eq. 18); by default nuc given, the rest free */
  GN_FIT_LAW_QLAW = 5
} gn_fit_law;

#define GN_FIT_NLAWS 6
#define GN_FIT_MAXPAR 4

/* Law names: "pstar", "cstar", "rattlers", "nuc-w", "evolution", "qlaw". */
int gn_fit_law_parse(const char *s, gn_fit_law *law);
const char *gn_fit_law_name(gn_fit_law law);
/* Number and names of the law's parameters (in order), e.g. pstar:
 * "nuc", "p0", "gamma_p"; cstar: "nuc", "C0", "C1", "alpha"; rattlers:
 * "nuc", "phi_c", "phi_v"; nuc-w: "nuc0", "nuc_inf"; evolution: "Qmax",
 * "Q0", "beta"; qlaw: "nuc", "Qmax", "Qv", "alpha". */
size_t gn_fit_law_npar(gn_fit_law law);
const char *gn_fit_law_parname(gn_fit_law law, size_t k);
/* Index of parameter `name` of the law, or -1. */
int gn_fit_law_parindex(gn_fit_law law, const char *name);

typedef struct {
  size_t n;            /* number of points */
  const double *x;     /* nu (w for nuc-w, eps_dev for evolution) */
  const double *y;     /* p, C*, phi_r, nuc, Q */
  const double *z;     /* C for pstar; NULL otherwise */
  const double *sigma; /* standard deviations of y (> 0), or NULL */
} gn_fit_data;

typedef struct {
  /* Starting values of the free parameters and values of the held ones;
   * NaN: automatic starting value (free) -- a held parameter must be
   * given, except the law's defaults (C0 = 6, alpha = 0.60 for cstar). */
  double value[GN_FIT_MAXPAR];
  /* bit k set: parameter k free.  gn_fit_opts_init sets the law's
   * default. */
  unsigned free_mask;
  size_t maxiter; /* 200 */
  double xtol;    /* 1e-12: relative step size of convergence */
  double gtol;    /* 1e-12: scaled gradient of convergence */
  int nonlinear;  /* 1: use the nonlinear solver even for a law linear in
                     its free parameters (cross-checks, benchmarks); 0 */
  /* 1: a fit in which a free parameter's standard error exceeds
   * max_rel_err x |value| is ill-determined and fails with GN_ESING (the
   * data do not fix even its sign); INFINITY: no such check */
  double max_rel_err;
} gn_fit_opts;

void gn_fit_opts_init(gn_fit_law law, gn_fit_opts *o);

typedef struct {
  gn_fit_law law;
  size_t npar;               /* parameters of the law */
  unsigned free_mask;        /* which were fitted */
  double par[GN_FIT_MAXPAR]; /* all parameters (held ones as given) */
  double err[GN_FIT_MAXPAR]; /* standard errors (0 for held ones) */
  double cov[GN_FIT_MAXPAR][GN_FIT_MAXPAR]; /* covariance (0 rows/cols for
                                               held parameters) */
  double chi2; /* sum of squared (weighted) residuals */
  size_t dof;  /* n - number of free parameters */
  double chi2_dof;
  int weighted; /* 1 when sigma was given */
  int linear;   /* 1: solved by LAPACKE linear LSQ */
  size_t iter;  /* iterations of the nonlinear solver */
  int status;
  /* how the fit was solved, a static string ("linear least squares
   * (LAPACKE dgels)", "converged (GSL multifit_nlinear, trust region
   * LM)"); NULL when it failed -- the reason is in the gn_errctx */
  const char *method;
  /* index of the datum a GN_EINVAL names (not finite, sigma <= 0, or x
   * outside the law's domain: nu <= 0 or C < 0 for pstar, w < 1 for nuc-w,
   * eps_dev < 0 for evolution), else (size_t)-1 */
  size_t bad_point;
} gn_fit_result;

/* Fit `law` to `d` (o NULL: gn_fit_opts_init's defaults).  Returns (and
 * stores in r->status) the status; on failure e (may be NULL) holds the
 * status and a one-line message. */
int gn_fit(gn_fit_law law, const gn_fit_data *d, const gn_fit_opts *o,
           gn_fit_result *r, gn_errctx *e);

/* The fitted law at x (and z = C for pstar): GN_EDOM when the law is not
 * finite there. */
int gn_fit_eval(const gn_fit_result *r, double x, double z, double *y);

/* Linear least squares min ||A x - b||_2 by QR (LAPACKE dgels), for the
 * linear fits here and in gn_polar.  A is n x m row-major (rows already
 * scaled by the weights sqrt(w_i)), b has n entries; both are overwritten.
 * On success x[m] is the solution, cov[m*m] (row-major) the unscaled
 * covariance (A^T A)^-1 = R^-1 R^-T (LAPACKE dtrtri), *rss (may be NULL)
 * the residual sum of squares.  GN_EINVAL when m = 0, m >
 * GN_FIT_LSQ_MAXPAR or n < m; GN_EDOM for a non-finite entry; GN_ESING
 * when the design is rank-deficient (a zero pivot, or a reciprocal
 * condition number of the column-equilibrated R <= 1e-12); GN_ESOLVER when
 * LAPACK reports an argument error. */
#define GN_FIT_LSQ_MAXPAR 8
int gn_fit_lsq(size_t n, size_t m, double *A, double *b, double *x, double *cov,
               double *rss);

#ifdef __cplusplus
}
#endif
#endif /* GN_FIT_H */
