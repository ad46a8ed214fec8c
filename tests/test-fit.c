/* test-fit.c -- gn_fit: recovery of known parameters from synthetic data
 * (fixed-seed GSL RNG, Gaussian noise of known sigma) within the reported
 * errors, honesty of those errors (coverage over many noise draws), exact
 * recovery from noise-free data, the refit of Eq. 11 to kumar-2014 Table
 * A1's nuc against Table 2, and every failure path. */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <granum/gn_fit.h>
#include "tap.h"

#define N 80

/* The laws written out again here (not through gn_fit) to make the data */
static double
law_pstar(const double *p, double nu, double C)
{
  double x = log(nu / p[0]);
  return p[1] * x * (1 - p[2] * x) * nu * C / p[0];
}
static double
coord(double nu)
{
  /* C = C*(1 - phi_r) with kumar-2014 Table A1 ISO w = 2 */
  double u = nu / 0.6577 - 1;
  return (6 + 8.8795 * pow(u, 0.6)) * (1 - 0.065 * exp(-28.6337 * u));
}
static double
law_evol(const double *p, double e)
{
  return p[0] - (p[0] - p[1]) * exp(-p[2] * e);
}
static double
law_q(const double *p, double nu)
{
  return p[1] + p[2] * exp(-p[3] * (nu / p[0] - 1));
}

typedef struct {
  double x[N], y[N], z[N], s[N];
} dataset;

/* the error context of every fit here */
static gn_errctx fe;

static gn_fit_data
as_data(dataset *d, size_t n, int with_z, int weighted)
{
  gn_fit_data fd
      = { n, d->x, d->y, with_z ? d->z : NULL, weighted ? d->s : NULL };
  return fd;
}

/* every free parameter within 3 standard errors of the truth, errors
 * positive, chi2/dof within 3 sd of 1 for N - p degrees of freedom */
static void
check_recovery(const char *name, const gn_fit_result *r, const double *truth)
{
  tap_ok(r->status == GN_OK && r->method, "%s: fit succeeds (%s)", name,
         r->method ? r->method : fe.msg);
  for (size_t k = 0; k < r->npar; k++) {
    if (!((r->free_mask >> k) & 1u))
      continue;
    double z = fabs(r->par[k] - truth[k]) / r->err[k];
    tap_ok(r->err[k] > 0 && z < 3,
           "%s: %s = %.6g +- %.2g vs true %.6g (%.2f sd)", name,
           gn_fit_law_parname(r->law, k), r->par[k], r->err[k], truth[k], z);
  }
  double sd = sqrt(2.0 / (double)r->dof);
  tap_ok(fabs(r->chi2_dof - 1) < 3 * sd, "%s: chi2/dof = %.3f (dof %zu)", name,
         r->chi2_dof, r->dof);
}

static void
test_synthetic(gsl_rng *rng)
{
  dataset d;
  gn_fit_opts o;
  gn_fit_result r;
  gn_fit_data fd;

  /* Eq. 10: nuc, p0, gamma_p all free */
  double tp[3] = { 0.6577, 0.0428, 0.1299 };
  for (int i = 0; i < N; i++) {
    d.x[i] = 0.665 + 0.155 * i / (N - 1.0);
    d.z[i] = coord(d.x[i]);
    d.s[i] = 2e-4;
    d.y[i] = law_pstar(tp, d.x[i], d.z[i]) + gsl_ran_gaussian(rng, d.s[i]);
  }
  fd = as_data(&d, N, 1, 1);
  gn_fit_opts_init(GN_FIT_LAW_PSTAR, &o);
  gn_fit(GN_FIT_LAW_PSTAR, &fd, &o, &r, &fe);
  check_recovery("pstar", &r, tp);
  tap_ok(!r.linear && r.weighted, "pstar is a weighted nonlinear fit");

  /* Eq. 10 with the unjammed start of the compression in the data: 20
   * points below nuc carry p = 0 (plus noise); the fit must take p = 0
   * there (not the negative extrapolation of Eq. 10) and recover nuc */
  for (int i = 0; i < N; i++) {
    d.x[i] = 0.64 + 0.18 * i / (N - 1.0);
    d.z[i] = d.x[i] > tp[0] ? coord(d.x[i]) : 4.0; /* C of loose packing */
    d.s[i] = 2e-4;
    d.y[i] = (d.x[i] > tp[0] ? law_pstar(tp, d.x[i], d.z[i]) : 0.0)
             + gsl_ran_gaussian(rng, d.s[i]);
  }
  fd = as_data(&d, N, 1, 1);
  gn_fit_opts_init(GN_FIT_LAW_PSTAR, &o);
  gn_fit(GN_FIT_LAW_PSTAR, &fd, &o, &r, &fe);
  check_recovery("pstar with unjammed points (p = 0)", &r, tp);

  /* Eq. 12: C1 and alpha free, nuc = 0.66 and C0 = 6 held */
  double tc[4] = { 0.66, 6, 8.5, 0.6 };
  for (int i = 0; i < N; i++) {
    d.x[i] = 0.665 + 0.155 * i / (N - 1.0);
    d.s[i] = 0.05;
    d.y[i] = tc[1] + tc[2] * pow(d.x[i] / tc[0] - 1, tc[3])
             + gsl_ran_gaussian(rng, d.s[i]);
  }
  fd = as_data(&d, N, 0, 1);
  gn_fit_opts_init(GN_FIT_LAW_CSTAR, &o);
  o.value[0] = 0.66;
  o.free_mask |= 1u << 3;
  gn_fit(GN_FIT_LAW_CSTAR, &fd, &o, &r, &fe);
  check_recovery("cstar (C1, alpha)", &r, tc);
  /* alpha held at 0.6: linear in C1 -> LAPACKE */
  gn_fit_opts_init(GN_FIT_LAW_CSTAR, &o);
  o.value[0] = 0.66;
  gn_fit(GN_FIT_LAW_CSTAR, &fd, &o, &r, &fe);
  check_recovery("cstar (C1 only, linear)", &r, tc);
  tap_ok(r.linear, "cstar with nuc, alpha held is solved by linear LSQ");
  /* nuc free as well */
  gn_fit_opts_init(GN_FIT_LAW_CSTAR, &o);
  o.free_mask = 0xd; /* nuc, C1, alpha */
  o.value[0] = 0.655;
  gn_fit(GN_FIT_LAW_CSTAR, &fd, &o, &r, &fe);
  check_recovery("cstar (nuc, C1, alpha)", &r, tc);

  /* Eq. 13 with nuc held */
  double tr[3] = { 0.66, 0.1, 20 };
  for (int i = 0; i < N; i++) {
    d.x[i] = 0.66 + 0.16 * i / (N - 1.0);
    d.s[i] = 0.002;
    d.y[i] = tr[1] * exp(-tr[2] * (d.x[i] / tr[0] - 1))
             + gsl_ran_gaussian(rng, d.s[i]);
  }
  fd = as_data(&d, N, 0, 1);
  gn_fit_opts_init(GN_FIT_LAW_RATTLERS, &o);
  o.value[0] = 0.66;
  gn_fit(GN_FIT_LAW_RATTLERS, &fd, &o, &r, &fe);
  check_recovery("rattlers", &r, tr);

  /* Eqs. 16/17 */
  double te[3] = { 0.12, 0.01, 25 };
  for (int i = 0; i < N; i++) {
    d.x[i] = 0.4 * i / (N - 1.0);
    d.s[i] = 0.003;
    d.y[i] = law_evol(te, d.x[i]) + gsl_ran_gaussian(rng, d.s[i]);
  }
  fd = as_data(&d, N, 0, 1);
  gn_fit_opts_init(GN_FIT_LAW_EVOLUTION, &o);
  gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe);
  check_recovery("evolution", &r, te);
  /* NULL options are the defaults (HACKING, section 5): the same fit to
   * the last bit */
  {
    gn_fit_result rn;
    gn_fit(GN_FIT_LAW_EVOLUTION, &fd, NULL, &rn, &fe);
    tap_ok(rn.status == GN_OK && rn.par[0] == r.par[0] && rn.par[1] == r.par[1]
               && rn.par[2] == r.par[2] && rn.err[2] == r.err[2],
           "gn_fit with NULL options = gn_fit_opts_init's defaults");
  }
  /* unweighted: errors from the scatter (chi2/dof scales cov); they must
   * then be close to the weighted ones (sigma is constant) */
  {
    double werr = r.err[2];
    gn_fit_data fu = as_data(&d, N, 0, 0);
    gn_fit_result ru;
    gn_fit(GN_FIT_LAW_EVOLUTION, &fu, &o, &ru, &fe);
    tap_ok(ru.status == GN_OK && !ru.weighted
               && fabs(ru.par[2] - r.par[2]) < 1e-6 * r.par[2]
               && fabs(ru.err[2] / werr - sqrt(r.chi2_dof)) < 1e-4,
           "unweighted fit: same beta, error scaled by sqrt(chi2/dof)");
  }

  /* Eq. 18 with nuc held: Qmax, Qv, alpha (Table 3's s_dev^max, w = 3) */
  double tq[4] = { 0.6587, 0.1226, 0.11, 12 };
  for (int i = 0; i < N; i++) {
    d.x[i] = 0.66 + 0.2 * i / (N - 1.0);
    d.s[i] = 0.002;
    d.y[i] = law_q(tq, d.x[i]) + gsl_ran_gaussian(rng, d.s[i]);
  }
  fd = as_data(&d, N, 0, 1);
  gn_fit_opts_init(GN_FIT_LAW_QLAW, &o);
  o.value[0] = 0.6587;
  gn_fit(GN_FIT_LAW_QLAW, &fd, &o, &r, &fe);
  check_recovery("qlaw", &r, tq);
  /* and F_dev^max-like: Qmax held at 0 */
  gn_fit_opts_init(GN_FIT_LAW_QLAW, &o);
  o.value[0] = 0.6587;
  o.value[1] = 0;
  o.free_mask = 0xc;
  double tf[4] = { 0.6587, 0, 0.1789, 4.8 };
  for (int i = 0; i < N; i++)
    d.y[i] = law_q(tf, d.x[i]) + gsl_ran_gaussian(rng, d.s[i]);
  gn_fit(GN_FIT_LAW_QLAW, &fd, &o, &r, &fe);
  check_recovery("qlaw (Qmax = 0 held)", &r, tf);
  tap_ok(r.par[1] == 0 && r.err[1] == 0,
         "a held parameter keeps its value, err 0");
}

/* Are the errors honest?  Over 300 noise draws the fitted beta must lie
 * within one reported error of the truth in 68.3% of the cases (binomial
 * sd 2.7%: accept 60%..77%). */
static void
test_coverage(gsl_rng *rng)
{
  dataset d;
  double te[3] = { 0.12, 0.01, 25 };
  int inside = 0, ok = 1, trials = 300;
  for (int t = 0; t < trials; t++) {
    for (int i = 0; i < 30; i++) {
      d.x[i] = 0.3 * i / 29.0;
      d.s[i] = 0.004;
      d.y[i] = law_evol(te, d.x[i]) + gsl_ran_gaussian(rng, d.s[i]);
    }
    gn_fit_data fd = as_data(&d, 30, 0, 1);
    gn_fit_opts o;
    gn_fit_result r;
    gn_fit_opts_init(GN_FIT_LAW_EVOLUTION, &o);
    ok &= gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe) == GN_OK;
    inside += fabs(r.par[2] - te[2]) < r.err[2];
  }
  double frac = (double)inside / trials;
  tap_ok(ok, "300 evolution fits succeed");
  tap_ok(frac > 0.60 && frac < 0.77,
         "reported errors are honest: %.1f%% within 1 sd (expect 68.3%%)",
         100 * frac);
}

static void
test_exact(void)
{
  dataset d;
  gn_fit_opts o;
  gn_fit_result r;
  double tq[4] = { 0.65, 0.1, 0.2, 8 };
  for (int i = 0; i < 20; i++) {
    d.x[i] = 0.65 + 0.01 * i;
    d.y[i] = law_q(tq, d.x[i]);
  }
  gn_fit_data fd = { 20, d.x, d.y, NULL, NULL };
  gn_fit_opts_init(GN_FIT_LAW_QLAW, &o);
  o.value[0] = 0.65;
  gn_fit(GN_FIT_LAW_QLAW, &fd, &o, &r, &fe);
  tap_ok(r.status == GN_OK && fabs(r.par[1] - 0.1) < 1e-9
             && fabs(r.par[2] - 0.2) < 1e-9 && fabs(r.par[3] - 8) < 1e-7,
         "noise-free Eq. 18 data: exact parameters (nonlinear)");
  o.value[3] = 8;
  o.free_mask = 0x6;
  gn_fit(GN_FIT_LAW_QLAW, &fd, &o, &r, &fe);
  tap_ok(r.status == GN_OK && r.linear && fabs(r.par[1] - 0.1) < 1e-14
             && fabs(r.par[2] - 0.2) < 1e-14,
         "noise-free Eq. 18 data, alpha held: exact (linear LAPACKE)");
  double y;
  tap_ok(gn_fit_eval(&r, 0.7, 0, &y) == GN_OK
             && fabs(y - law_q(tq, 0.7)) < 1e-14,
         "gn_fit_eval gives the fitted curve");
}

/* kumar-2014 Table A1 nuc column, w > 1.2 (the paper's fit range, Fig. 7) */
static void
test_table_a1(void)
{
  static const double w[10]
      = { 1.3, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 10.0 };
  static const double nuc[3][10]
      = { { 0.6491, 0.6514, 0.6577, 0.6624, 0.6648, 0.6668, 0.6674, 0.6675,
            0.6680, 0.6696 },
          { 0.6440, 0.6463, 0.6525, 0.6576, 0.6605, 0.6625, 0.6634, 0.6644,
            0.6647, 0.6662 },
          { 0.6427, 0.6444, 0.6500, 0.6557, 0.6587, 0.6599, 0.6609, 0.6614,
            0.6620, 0.6634 } };
  /* kumar-2014 Table 2 */
  static const double t2[3][2]
      = { { 0.6453, 0.6710 }, { 0.6394, 0.6675 }, { 0.6381, 0.6647 } };
  /* numpy.linalg.lstsq (LAPACK gelsd, SVD) on the same rows, with the
   * covariance s^2 (A^T A)^-1: tests/gen/fit_ref.py, output pasted */
  static const double np_par[3][2] = { { 0.64531238, 0.67103408 },
                                       { 0.63946336, 0.66756723 },
                                       { 0.63817901, 0.66476028 } };
  static const double np_err[3][2] = { { 0.00048677, 0.00028952 },
                                       { 0.00048468, 0.00028828 },
                                       { 0.00066174, 0.00039359 } };
  const char *mode[3] = { "ISO", "UNI", "DEV" };
  for (int m = 0; m < 3; m++) {
    gn_fit_data fd = { 10, w, nuc[m], NULL, NULL };
    gn_fit_opts o;
    gn_fit_result r;
    gn_fit_opts_init(GN_FIT_LAW_NUC_W, &o);
    gn_fit(GN_FIT_LAW_NUC_W, &fd, &o, &r, &fe);
    tap_ok(r.status == GN_OK && r.linear, "%s: Eq. 11 refit to Table A1",
           mode[m]);
    tap_near(r.par[0], np_par[m][0], 2e-8, 0, "nuc0 equals numpy lstsq");
    tap_near(r.par[1], np_par[m][1], 2e-8, 0, "nuc_inf equals numpy lstsq");
    tap_near(r.err[0], np_err[m][0], 2e-5, 0, "err(nuc0) equals numpy's");
    tap_near(r.err[1], np_err[m][1], 2e-5, 0, "err(nuc_inf) equals numpy's");
    /* agreement with Table 2: within 8e-5, i.e. within the rounding of
     * the printed 4 digits plus a little, and far inside the errors */
    double d0 = fabs(r.par[0] - t2[m][0]), d1 = fabs(r.par[1] - t2[m][1]);
    tap_diag("%s: refit nuc0 = %.5f +- %.5f (Table 2: %.4f), nuc_inf = %.5f "
             "+- %.5f (Table 2: %.4f)",
             mode[m], r.par[0], r.err[0], t2[m][0], r.par[1], r.err[1],
             t2[m][1]);
    tap_ok(d0 < 8e-5 && d1 < 8e-5 && d0 < r.err[0] && d1 < r.err[1],
           "%s: refit reproduces Table 2 (|d| = %.1e, %.1e)", mode[m], d0, d1);
    /* the same fit by the nonlinear solver: same minimum and covariance */
    gn_fit_result rn;
    o.nonlinear = 1;
    gn_fit(GN_FIT_LAW_NUC_W, &fd, &o, &rn, &fe);
    tap_ok(rn.status == GN_OK && !rn.linear
               && fabs(rn.par[0] - r.par[0]) < 1e-10
               && fabs(rn.par[1] - r.par[1]) < 1e-10
               && fabs(rn.err[0] / r.err[0] - 1) < 1e-5
               && fabs(rn.err[1] / r.err[1] - 1) < 1e-5,
           "%s: GSL multifit_nlinear agrees with LAPACKE dgels", mode[m]);
  }
}

static void
test_failures(void)
{
  dataset d;
  gn_fit_opts o;
  gn_fit_result r;
  for (int i = 0; i < 10; i++) {
    d.x[i] = 0.01 * i;
    d.y[i] = 0.1 - 0.09 * exp(-20 * d.x[i]);
    d.s[i] = 1e-3;
  }
  gn_fit_data fd = { 2, d.x, d.y, NULL, NULL };
  gn_fit_opts_init(GN_FIT_LAW_EVOLUTION, &o);
  tap_ok(gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe) == GN_EINVAL
             && strstr(fe.msg, "too few") && isnan(r.par[0]),
         "2 points for 3 parameters: GN_EINVAL, '%s', par NaN", fe.msg);
  fd.n = 10;
  o.maxiter = 1;
  o.value[2] = 1e-3; /* a bad start far from beta = 20 */
  int st = gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe);
  tap_ok(st == GN_EMAXITER && strstr(fe.msg, "iterations") && isnan(r.par[2])
             && isnan(r.err[2]),
         "one iteration from a bad start: GN_EMAXITER, '%s', par NaN", fe.msg);
  gn_fit_opts_init(GN_FIT_LAW_EVOLUTION, &o);
  o.value[2] = 1e-3;
  st = gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe);
  tap_ok(st == GN_OK && fabs(r.par[2] - 20) < 1e-6,
         "the same bad start converges with the default iterations");
  /* growing data: the least-squares beta is negative -> outside Eq. 16's
   * domain, reported, not returned as a fit */
  for (int i = 0; i < 10; i++)
    d.y[i] = 0.01 + 0.001 * expm1(50 * d.x[i]);
  /* exactly Qmax = 0.009, Q0 = 0.01, beta = -50; started on that side */
  o.value[0] = 0.0;
  o.value[2] = -10;
  st = gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe);
  tap_ok(st == GN_EDOM && strstr(fe.msg, "beta"),
         "diverging data: GN_EDOM '%s'", fe.msg);
  /* starting point where the law is undefined */
  gn_fit_opts_init(GN_FIT_LAW_PSTAR, &o);
  o.value[0] = -0.5;
  double C[10];
  for (int i = 0; i < 10; i++) {
    d.x[i] = 0.66 + 0.01 * i;
    C[i] = 6.5;
  }
  gn_fit_data fp = { 10, d.x, d.y, C, NULL };
  st = gn_fit(GN_FIT_LAW_PSTAR, &fp, &o, &r, &fe);
  tap_ok(st == GN_EDOM && strstr(fe.msg, "starting point"),
         "pstar started at nuc < 0: GN_EDOM '%s'", fe.msg);
  fp.z = NULL;
  tap_ok(gn_fit(GN_FIT_LAW_PSTAR, &fp, &o, &r, &fe) == GN_EINVAL,
         "pstar without C: GN_EINVAL");
  /* held parameter missing */
  gn_fit_opts_init(GN_FIT_LAW_RATTLERS, &o);
  gn_fit_data fr = { 10, d.x, d.y, NULL, NULL };
  st = gn_fit(GN_FIT_LAW_RATTLERS, &fr, &o, &r, &fe);
  tap_ok(st == GN_EINVAL && strstr(fe.msg, "nuc"),
         "rattlers without nuc: GN_EINVAL '%s'", fe.msg);
  /* degenerate: all widths equal -> Eq. 11's two columns are dependent */
  double ww[5] = { 2, 2, 2, 2, 2 }, nn[5] = { 0.65, 0.651, 0.652, 0.65, 0.651 };
  gn_fit_data fw = { 5, ww, nn, NULL, NULL };
  gn_fit_opts_init(GN_FIT_LAW_NUC_W, &o);
  st = gn_fit(GN_FIT_LAW_NUC_W, &fw, &o, &r, &fe);
  tap_ok(st == GN_ESING && isnan(r.par[0]), "one width only: GN_ESING '%s'",
         fe.msg);
  /* non-finite datum, bad sigma */
  nn[2] = NAN;
  ww[2] = 3;
  tap_ok(gn_fit(GN_FIT_LAW_NUC_W, &fw, &o, &r, &fe) == GN_EINVAL
             && r.bad_point == 2,
         "NaN datum: GN_EINVAL, bad_point names it (%zu)", r.bad_point);
  nn[2] = 0.66;
  /* data outside the law's domain, named by index */
  ww[3] = 0.5;
  st = gn_fit(GN_FIT_LAW_NUC_W, &fw, &o, &r, &fe);
  tap_ok(st == GN_EINVAL && r.bad_point == 3 && strstr(fe.msg, "w < 1")
             && isnan(r.par[0]),
         "w < 1 in the data: GN_EINVAL at point 3, '%s'", fe.msg);
  /* the error context: status, the datum (1-based) as its line, no file;
   * NULL is allowed; a good fit clears it */
  tap_ok(fe.status == GN_EINVAL && fe.line == 4 && fe.file[0] == '\0'
             && r.method == NULL,
         "gn_errctx: status %d, line %ld (the 4th datum), no file, no method",
         fe.status, fe.line);
  tap_ok(gn_fit(GN_FIT_LAW_NUC_W, &fw, &o, &r, NULL) == GN_EINVAL
             && r.bad_point == 3,
         "a NULL gn_errctx: the status alone");
  ww[3] = 2;
  tap_ok(gn_fit(GN_FIT_LAW_NUC_W, &fw, &o, &r, &fe) == GN_OK
             && r.bad_point == (size_t)-1 && fe.status == GN_OK
             && fe.msg[0] == '\0' && r.method && strstr(r.method, "linear"),
         "a good fit has no bad_point, a cleared gn_errctx and its method "
         "(%s)",
         r.method ? r.method : "NULL");
  {
    double ex[4] = { 0.0, 0.1, -0.05, 0.2 }, ey[4] = { 0.01, 0.05, 0.03, 0.1 };
    gn_fit_data fev = { 4, ex, ey, NULL, NULL };
    gn_fit_opts oe;
    gn_fit_opts_init(GN_FIT_LAW_EVOLUTION, &oe);
    tap_ok(gn_fit(GN_FIT_LAW_EVOLUTION, &fev, &oe, &r, &fe) == GN_EINVAL
               && r.bad_point == 2,
           "eps_dev < 0: GN_EINVAL at point 2 ('%s')", fe.msg);
    double px[4] = { 0.66, 0.67, 0.0, 0.7 }, pc[4] = { 6, 6.5, 7, 7.5 };
    gn_fit_data fp0 = { 4, px, ey, pc, NULL };
    gn_fit_opts_init(GN_FIT_LAW_PSTAR, &oe);
    tap_ok(gn_fit(GN_FIT_LAW_PSTAR, &fp0, &oe, &r, &fe) == GN_EINVAL
               && r.bad_point == 2,
           "pstar with nu = 0: GN_EINVAL at point 2 ('%s')", fe.msg);
    px[2] = 0.68;
    pc[1] = -1;
    tap_ok(gn_fit(GN_FIT_LAW_PSTAR, &fp0, &oe, &r, &fe) == GN_EINVAL
               && r.bad_point == 1,
           "pstar with C < 0: GN_EINVAL at point 1 ('%s')", fe.msg);
  }
  double sg[5] = { 1, 1, 0, 1, 1 };
  fw.sigma = sg;
  tap_ok(gn_fit(GN_FIT_LAW_NUC_W, &fw, &o, &r, &fe) == GN_EINVAL,
         "sigma = 0: GN_EINVAL");
  /* Eq. 12 with the data all below the fitted nuc: C1 undetermined */
  gn_fit_opts_init(GN_FIT_LAW_CSTAR, &o);
  o.value[0] = 0.9;
  o.free_mask = 0xc; /* C1, alpha */
  for (int i = 0; i < 10; i++)
    d.y[i] = 6 + 0.1 * i;
  gn_fit_data fc = { 10, d.x, d.y, NULL, NULL };
  st = gn_fit(GN_FIT_LAW_CSTAR, &fc, &o, &r, &fe);
  tap_ok(st != GN_OK && isnan(r.par[2]),
         "cstar with every nu below nuc: fails (%s: %s)", gn_strerror(st),
         fe.msg);
  gn_fit_law law;
  tap_ok(gn_fit_law_parse("nuc-w", &law) == GN_OK && law == GN_FIT_LAW_NUC_W
             && gn_fit_law_parse("x", &law) == GN_EINVAL
             && gn_fit_law_parindex(GN_FIT_LAW_QLAW, "Qv") == 2,
         "law and parameter names");
}

/* Ill-determined fits (granum-fit(1), EXIT STATUS 3): a free parameter
 * whose standard error exceeds max_rel_err (1) x |value| while its
 * variance inflation factor is above 100 fails with GN_ESING.  Five points
 * of Eq. 11 within dw = 1e-5 with a scatter of 1e-5: nuc0 and nuc_inf are
 * determined only together (correlation -1 + 1e-10); the errors are
 * checked against the closed form of a straight-line regression of nuc on
 * f = 3 w^-2 - 2 w^-3 (nuc = nuc_inf + (nuc0 - nuc_inf) f: nuc0 is the
 * line at f = 1, var = s^2 (1/n + (1 - fbar)^2/Sff)). */
static void
test_ill_determined(void)
{
  dataset d;
  const size_t n = 5;
  double fb = 0, yb = 0, f[5];
  for (size_t i = 0; i < n; i++) {
    d.x[i] = 2 + 2.5e-6 * (double)i;
    f[i] = 3 / (d.x[i] * d.x[i]) - 2 / (d.x[i] * d.x[i] * d.x[i]);
    d.y[i] = 0.67 - 0.03 * f[i] + (i % 2 ? -1e-5 : 1e-5);
    fb += f[i] / (double)n;
    yb += d.y[i] / (double)n;
  }
  double sff = 0, sfy = 0, rss = 0;
  for (size_t i = 0; i < n; i++) {
    sff += (f[i] - fb) * (f[i] - fb);
    sfy += (f[i] - fb) * (d.y[i] - yb);
  }
  double b = sfy / sff, a = yb - b * fb;
  for (size_t i = 0; i < n; i++)
    rss += (d.y[i] - a - b * f[i]) * (d.y[i] - a - b * f[i]);
  double err0 = sqrt(rss / (double)(n - 2)
                     * (1.0 / (double)n + (1 - fb) * (1 - fb) / sff));
  gn_fit_data fd = as_data(&d, n, 0, 0);
  gn_fit_opts o;
  gn_fit_result r;
  gn_fit_opts_init(GN_FIT_LAW_NUC_W, &o);
  tap_ok(o.max_rel_err == 1, "gn_fit_opts_init: max_rel_err = 1");
  int st = gn_fit(GN_FIT_LAW_NUC_W, &fd, &o, &r, &fe);
  tap_ok(st == GN_ESING && strstr(fe.msg, "parameter 'nuc0'")
             && isnan(r.par[0]),
         "nuc-w on 5 points within dw 1e-5: GN_ESING, nuc0 named (%s)", fe.msg);
  o.max_rel_err = INFINITY;
  st = gn_fit(GN_FIT_LAW_NUC_W, &fd, &o, &r, &fe);
  tap_ok(st == GN_OK && fabs(r.err[0] / err0 - 1) < 1e-6 && r.err[0] > r.par[0],
         "... max_rel_err = inf: GN_OK, nuc0 = %.6g +- %.6g (closed form "
         "+- %.6g)",
         r.par[0], r.err[0], err0);
  o.max_rel_err = 0;
  st = gn_fit(GN_FIT_LAW_NUC_W, &fd, &o, &r, &fe);
  tap_ok(st == GN_EINVAL, "max_rel_err = 0: GN_EINVAL");
  o.max_rel_err = NAN;
  st = gn_fit(GN_FIT_LAW_NUC_W, &fd, &o, &r, &fe);
  tap_ok(st == GN_EINVAL, "max_rel_err = NaN: GN_EINVAL");
  /* the nonlinear path: Eq. 12 with alpha free on 5 points within
   * dnu 1e-5, scatter 1e-3: C1 and alpha confounded */
  for (size_t i = 0; i < n; i++) {
    d.x[i] = 0.70 + 2.5e-6 * (double)i;
    d.y[i] = 6 + 8 * pow(d.x[i] / 0.64 - 1, 0.6) + (i % 2 ? -1e-3 : 1e-3);
  }
  gn_fit_opts_init(GN_FIT_LAW_CSTAR, &o);
  o.value[0] = 0.64;
  o.free_mask |= 1u << 3;
  st = gn_fit(GN_FIT_LAW_CSTAR, &fd, &o, &r, &fe);
  tap_ok(st == GN_ESING && strstr(fe.msg, "do not determine parameter"),
         "cstar, C1 and alpha on 5 points within dnu 1e-5: GN_ESING (%s)",
         fe.msg);
  /* a parameter consistent with 0 that the data see on its own is
   * determined (small), not failed: Eq. 16 from Q0 = 0, 30 points over
   * eps_dev 0..0.3, a deterministic scatter of 0.004 */
  for (int i = 0; i < 30; i++) {
    d.x[i] = 0.3 * i / 29.0;
    d.y[i] = 0.12 - 0.12 * exp(-25 * d.x[i]) + 0.004 * sin(7.3 * i);
  }
  fd = as_data(&d, 30, 0, 0);
  gn_fit_opts_init(GN_FIT_LAW_EVOLUTION, &o);
  st = gn_fit(GN_FIT_LAW_EVOLUTION, &fd, &o, &r, &fe);
  tap_ok(st == GN_OK && r.err[1] > fabs(r.par[1]) && r.err[1] < 0.01,
         "evolution with Q0 = 0: GN_OK, Q0 = %.3g +- %.3g", r.par[1], r.err[1]);
}

int
main(void)
{
  gsl_set_error_handler_off();
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20140101);
  test_synthetic(rng);
  test_coverage(rng);
  gsl_rng_free(rng);
  test_exact();
  test_table_a1();
  test_failures();
  test_ill_determined();
  return tap_done();
}
