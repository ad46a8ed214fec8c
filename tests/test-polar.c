/* test-polar.c -- gn_polar: bins, the descriptors eps2, eps4, eps6 by the
 * moment estimate and M1-M3, their errors, the order test, the failure
 * cases.
 *
 * Reference values: contact sets are sampled at test time (GSL mt19937,
 * fixed seeds) from densities P(x) = (1/2)[1 + sum eps_l Y_l(x)] of known
 * eps_l (imole-2014 Eq. 25), by rejection from the uniform density; the
 * harmonics are checked against GSL's Legendre polynomials and their
 * integrals against Gauss-Legendre quadrature; the fabric relation against
 * gn_state_compute's Eq. 16 fabric and gn_tensor's F_dev.
 */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_legendre.h>

#include <granum/gn_state.h>
#include <granum/gn_polar.h>
#include <granum/gn_poly.h>
#include <granum/gn_tensor.h>

#include "tap.h"
#include "testutil.h"

/* one x = cos theta in [-1, 1] from (1/2)[1 + sum eps_l Y_l] */
static double
sample_x(gsl_rng *rng, const double eps[3])
{
  double M
      = 1.0 + 2.0 * fabs(eps[0]) + 8.0 * fabs(eps[1]) + 16.0 * fabs(eps[2]);
  for (;;) {
    double x = 2.0 * gsl_rng_uniform(rng) - 1.0;
    double f = 1.0 + eps[0] * gn_polar_Y(2, x) + eps[1] * gn_polar_Y(4, x)
               + eps[2] * gn_polar_Y(6, x);
    if (gsl_rng_uniform(rng) * M < f)
      return x;
  }
}

/* fill a width and a height histogram with N contacts of density eps */
static void
fill(gsl_rng *rng, const double eps[3], size_t N, gn_polar_hist *hw,
     gn_polar_hist *hh)
{
  gn_polar_hist_reset(hw);
  if (hh)
    gn_polar_hist_reset(hh);
  for (size_t k = 0; k < N; k++) {
    double x = sample_x(rng, eps), s = sqrt(1.0 - x * x);
    gn_polar_hist_add(hw, x, s, 1.0, 0.5);
    if (hh)
      gn_polar_hist_add(hh, x, s, 1.0, 0.5);
  }
}

static int
fit(const gn_polar_hist *h, gn_polar_method m, int order, gn_polar_weight w,
    gn_polar_fit *r)
{
  gn_polar_fit_opts o;
  gn_polar_fit_opts_init(&o);
  o.method = m;
  o.order = order;
  o.weight = w;
  return gn_polar_fit_compute(h, &o, r);
}

static const gn_polar_method methods[4]
    = { GN_POLAR_METHOD_MOMENT, GN_POLAR_METHOD_M1, GN_POLAR_METHOD_M2,
        GN_POLAR_METHOD_M3 };

static const gn_polar_hist *
hist_for(gn_polar_method m, const gn_polar_hist *hw, const gn_polar_hist *hh)
{
  return m == GN_POLAR_METHOD_M2 ? hh : hw;
}

static void
test_harmonics(void)
{
  static const double c[4] = { 1, 2, 8, 16 };
  double worst = 0;
  for (int l = 0; l <= 6; l += 2)
    for (int i = 0; i <= 20; i++) {
      double x = -1.0 + 0.1 * i;
      double d = fabs(gn_polar_Y(l, x) - c[l / 2] * gsl_sf_legendre_Pl(l, x));
      if (d > worst)
        worst = d;
    }
  tap_ok(worst <= 1e-13,
         "Y_l = c_l P_l (c_l = 1, 2, 8, 16; GSL Legendre): "
         "max |d| = %.2g",
         worst);
  tap_ok(gn_polar_Y(2, 1) == 2 && gn_polar_Y(4, 1) == 8
             && gn_polar_Y(6, 1) == 16 && gn_polar_Y(2, 0) == -1
             && gn_polar_Y(4, 0) == 3 && gn_polar_Y(6, 0) == -5,
         "Table III: Y_l at theta = 0, pi/2 are 2, 8, 16 and -1, 3, -5");
  tap_ok(isnan(gn_polar_Y(3, 0.5)), "Y_3 is not a harmonic of Eq. 25: NaN");
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(8);
  worst = 0;
  for (int l = 0; l <= 6; l += 2) {
    double a = -0.3, b = 0.95, ref = 0;
    for (size_t i = 0; i < 8; i++) {
      double xi, wi;
      gsl_integration_glfixed_point(a, b, i, &xi, &wi, t);
      ref += wi * gn_polar_Y(l, xi);
    }
    double d = fabs(gn_polar_Y_int(l, b) - gn_polar_Y_int(l, a) - ref);
    if (d > worst)
      worst = d;
  }
  gsl_integration_glfixed_table_free(t);
  tap_ok(worst <= 1e-13,
         "int Y_l against 8-point Gauss-Legendre (exact for degree 15): %.2g",
         worst);
}

static void
test_bins(gsl_rng *rng)
{
  const double iso[3] = { 0, 0, 0 };
  gn_polar_hist hw, hh;
  gn_polar_hist_init(&hw, 9, GN_POLAR_BINNING_WIDTH, 1, NAN);
  gn_polar_hist_init(&hh, 10, GN_POLAR_BINNING_HEIGHT, 1, NAN);
  size_t N = 200000;
  fill(rng, iso, N, &hw, &hh);
  double sum = 0, worst_z = 0, worst_sin = 0;
  double h = M_PI / 36; /* half of dtheta = pi/18 */
  for (size_t b = 0; b < hw.nbins; b++) {
    gn_polar_bin o;
    gn_polar_hist_bin(&hw, b, &o);
    sum += o.P * 2.0 * o.dx;
    double z = fabs(o.P - 0.5) / o.P_err;
    if (!(z <= worst_z))
      worst_z = z;
    /* dx = 2 sin(theta) sin(dtheta/2): P_sin / P = sin(h)/h exactly */
    double d = fabs(o.P_sin / o.P - sin(h) / h);
    if (!(d <= worst_sin))
      worst_sin = d;
  }
  tap_near(sum, 1.0, 1e-14, 0,
           "width bins: sum of P g dx = 1 "
           "(the exact solid angle normalisation)");
  tap_ok(worst_z <= 4.5,
         "isotropic set: P = a0 = 1/2 in every width bin "
         "(max %.2f standard errors)",
         worst_z);
  tap_ok(worst_sin <= 1e-13,
         "P_sin / P = sin(dtheta/2)/(dtheta/2) (the sin(theta) dtheta "
         "form's bias): %.2g",
         worst_sin);
  worst_z = 0;
  for (size_t b = 0; b < hh.nbins; b++) {
    gn_polar_bin o;
    gn_polar_hist_bin(&hh, b, &o);
    double z = fabs(o.frac - 0.1) / sqrt(0.09 / (double)N);
    if (!(z <= worst_z))
      worst_z = z;
  }
  tap_ok(worst_z <= 4.5,
         "height bins: equal fractions of an isotropic set (max %.2f sd)",
         worst_z);
  /* edges */
  gn_polar_bin o;
  gn_polar_hist_bin(&hh, 0, &o);
  tap_near(o.theta_hi, acos(0.9), 1e-14, 0, "height bin 0 ends at acos(0.9)");
  gn_polar_hist_bin(&hw, 8, &o);
  tap_near(o.theta_hi, M_PI / 2, 1e-15, 0, "folded width bins end at pi/2");
  tap_ok(gn_polar_hist_bin(&hw, 9, &o) == GN_EINVAL, "bin out of range: "
                                                     "GN_EINVAL");
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
  tap_ok(gn_polar_hist_init(&hw, 0, GN_POLAR_BINNING_WIDTH, 1, NAN)
             == GN_EINVAL,
         "0 bins: GN_EINVAL");
}

/* one large sample: every method within 3 reported errors of the truth */
static void
test_recovery(gsl_rng *rng, int fold)
{
  const double eps[3] = { 0.12, -0.025, 0.006 };
  gn_polar_hist hw, hh;
  gn_polar_hist_init(&hw, 18, GN_POLAR_BINNING_WIDTH, fold, NAN);
  gn_polar_hist_init(&hh, 18, GN_POLAR_BINNING_HEIGHT, fold, NAN);
  fill(rng, eps, 40000, &hw, &hh);
  for (int wi = 0; wi < 2; wi++)
    for (int k = 0; k < 4; k++) {
      if (wi && k == 0)
        continue;
      gn_polar_fit r;
      int st = fit(hist_for(methods[k], &hw, &hh), methods[k], 6,
                   (gn_polar_weight)wi, &r);
      double zmax = 0;
      for (int l = 0; l < 3; l++) {
        double z = fabs(r.eps[l] - eps[l]) / r.eps_err[l];
        if (!(z <= zmax))
          zmax = z;
      }
      double za = methods[k] == GN_POLAR_METHOD_M2 || k == 0
                      ? (r.a0 == 0.5 ? 0 : INFINITY)
                      : fabs(r.a0 - 0.5) / r.a0_err;
      tap_ok(st == GN_OK && zmax <= 3 && za <= 3 && r.flags == 0,
             "%s, %s weights, %s: eps2 %.4f +- %.4f, eps4 %.4f +- %.4f, "
             "eps6 %.4f +- %.4f within 3 errors of 0.12, -0.025, 0.006 "
             "(max %.2f); a0 %.4f",
             gn_polar_method_name(methods[k]),
             gn_polar_weight_name((gn_polar_weight)wi),
             fold ? "folded" : "unfolded", r.eps[0], r.eps_err[0], r.eps[1],
             r.eps_err[1], r.eps[2], r.eps_err[2], zmax, r.a0);
      double p = gsl_cdf_chisq_Q(r.chi2, r.dof);
      tap_ok(p > 1e-4 && r.dof == 18 - 1 - 3,
             "%s: Pearson chi2 %.1f on %g dof is plausible (p = %.3g)",
             gn_polar_method_name(methods[k]), r.chi2, r.dof, p);
    }
  /* with count weights m1 and m3 are the same estimator */
  gn_polar_fit r1, r3;
  fit(&hw, GN_POLAR_METHOD_M1, 6, GN_POLAR_WEIGHT_COUNTS, &r1);
  fit(&hw, GN_POLAR_METHOD_M3, 6, GN_POLAR_WEIGHT_COUNTS, &r3);
  double d = 0;
  for (int l = 0; l < 3; l++)
    d = fmax(d,
             fabs(r1.eps[l] - r3.eps[l]) + fabs(r1.eps_err[l] - r3.eps_err[l]));
  tap_ok(d <= 1e-10, "count weights: m1 and m3 coincide (|d| = %.2g)", d);
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
}

/* the reported errors are honest: ~68 % of many seeds within one error */
static void
test_coverage(void)
{
  const double eps[3] = { 0.1, -0.02, 0.005 };
  enum { SEEDS = 400 };
  gn_polar_hist hw, hh;
  gn_polar_hist_init(&hw, 12, GN_POLAR_BINNING_WIDTH, 1, NAN);
  gn_polar_hist_init(&hh, 12, GN_POLAR_BINNING_HEIGHT, 1, NAN);
  int within[4][2] = { { 0 } }, tot = 0, sel2 = 0;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  for (int seed = 1; seed <= SEEDS; seed++) {
    gsl_rng_set(rng, 1000 + seed);
    fill(rng, eps, 3000, &hw, &hh);
    for (int k = 0; k < 4; k++) {
      gn_polar_fit r;
      fit(hist_for(methods[k], &hw, &hh), methods[k], 6, GN_POLAR_WEIGHT_PAPER,
          &r);
      for (int l = 0; l < 3; l++) {
        double z = fabs(r.eps[l] - eps[l]) / r.eps_err[l];
        within[k][0] += z <= 1;
        within[k][1] += z <= 2;
      }
    }
    tot += 3;
    /* the order test on an order-2 set: accepted at 1 - alpha */
    const double e2[3] = { 0.1, 0, 0 };
    fill(rng, e2, 3000, &hw, NULL);
    gn_polar_fit r;
    int order;
    double pv;
    fit(&hw, GN_POLAR_METHOD_MOMENT, 6, GN_POLAR_WEIGHT_PAPER, &r);
    gn_polar_order_select(&r, 0.05, &order, &pv);
    sel2 += order == 2;
  }
  gsl_rng_free(rng);
  /* binomial sd of a fraction over 1200 (3 per seed): 0.013 */
  for (int k = 0; k < 4; k++) {
    double f1 = within[k][0] / (double)tot, f2 = within[k][1] / (double)tot;
    tap_ok(fabs(f1 - 0.6827) <= 0.05 && fabs(f2 - 0.9545) <= 0.03,
           "%s: %.1f %% within 1 error, %.1f %% within 2 (expect 68.3, 95.4; "
           "%d seeds x 3 descriptors)",
           gn_polar_method_name(methods[k]), 100 * f1, 100 * f2, SEEDS);
  }
  double fs = sel2 / (double)SEEDS;
  tap_ok(fabs(fs - 0.95) <= 0.035,
         "order test at alpha = 0.05 keeps order 2 for %.1f %% of order-2 "
         "sets (expect 95)",
         100 * fs);
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
}

static void
test_order(gsl_rng *rng)
{
  gn_polar_hist hw;
  gn_polar_hist_init(&hw, 18, GN_POLAR_BINNING_WIDTH, 1, NAN);
  const double e6[3] = { 0.1, -0.03, 0.02 }, e4[3] = { 0.1, -0.03, 0 };
  int order;
  double pv;
  gn_polar_fit r;
  fill(rng, e6, 50000, &hw, NULL);
  fit(&hw, GN_POLAR_METHOD_MOMENT, 6, GN_POLAR_WEIGHT_PAPER, &r);
  gn_polar_order_select(&r, 0.05, &order, &pv);
  tap_ok(order == 6,
         "an order-6 set (eps6 = 0.02, N = 5e4) selects order "
         "6 (got %d)",
         order);
  fill(rng, e4, 50000, &hw, NULL);
  fit(&hw, GN_POLAR_METHOD_M1, 6, GN_POLAR_WEIGHT_PAPER, &r);
  int st = gn_polar_order_select(&r, 0.01, &order, &pv);
  tap_ok(st == GN_OK && order == 4 && pv > 0.01 && pv <= 1,
         "an order-4 set, m1 fit: selects 4 (got %d, p = %.3g)", order, pv);
  fit(&hw, GN_POLAR_METHOD_M1, 4, GN_POLAR_WEIGHT_PAPER, &r);
  tap_ok(gn_polar_order_select(&r, 0.05, &order, &pv) == GN_EINVAL,
         "order test of an order-4 result: GN_EINVAL");
  tap_ok(r.eps[2] == 0 && r.eps_err[2] == 0,
         "order 4: eps6 = 0 with error 0 (not in the model)");
  gn_polar_hist_free(&hw);
}

static void
test_forces(gsl_rng *rng)
{
  gn_polar_hist hw, hh;
  gn_polar_hist_init(&hw, 15, GN_POLAR_BINNING_WIDTH, 1, 0.5);
  gn_polar_hist_init(&hh, 15, GN_POLAR_BINNING_HEIGHT, 1, 0.5);
  const double iso[3] = { 0.05, 0, 0 };
  for (int k = 0; k < 30000; k++) {
    double x = sample_x(rng, iso), s = sqrt(1 - x * x);
    /* fn(theta) = 2 [1 + 0.15 Y2], ft = 0.4 [1 - 0.1 Y2 + 0.05 Y4] */
    double fn
        = 2.0 * (1 + 0.15 * gn_polar_Y(2, x)) + gsl_ran_gaussian(rng, 0.3);
    double ft = 0.4 * (1 - 0.1 * gn_polar_Y(2, x) + 0.05 * gn_polar_Y(4, x))
                + gsl_ran_gaussian(rng, 0.05);
    gn_polar_hist_add(&hw, x, s, fn, ft);
    gn_polar_hist_add(&hh, x, s, fn, ft);
  }
  gn_polar_fit_opts o;
  gn_polar_fit_opts_init(&o);
  for (int m = 1; m <= 2; m++) {
    gn_polar_fit r;
    o.method = (gn_polar_method)m;
    o.quantity = GN_POLAR_QUANTITY_FN;
    o.order = 2;
    gn_polar_fit_compute(m == 1 ? &hw : &hh, &o, &r);
    tap_ok(fabs(r.eps[0] - 0.15) <= 3 * r.eps_err[0]
               && fabs(r.a0 - 2) <= 3 * r.a0_err,
           "fn by %s: b0 %.4f +- %.4f, eps2 %.4f +- %.4f (2, 0.15)",
           gn_polar_method_name(o.method), r.a0, r.a0_err, r.eps[0],
           r.eps_err[0]);
    o.quantity = GN_POLAR_QUANTITY_FT;
    o.order = 4;
    gn_polar_fit_compute(m == 1 ? &hw : &hh, &o, &r);
    tap_ok(fabs(r.eps[0] + 0.1) <= 3 * r.eps_err[0]
               && fabs(r.eps[1] - 0.05) <= 3 * r.eps_err[1]
               && gsl_cdf_chisq_Q(r.chi2, r.dof) > 1e-4,
           "ft by %s: eps2 %.4f +- %.4f, eps4 %.4f +- %.4f (-0.1, 0.05), "
           "chi2 %.1f/%g",
           gn_polar_method_name(o.method), r.eps[0], r.eps_err[0], r.eps[1],
           r.eps_err[1], r.chi2, r.dof);
  }
  gn_polar_fit r;
  o.method = GN_POLAR_METHOD_M1;
  o.quantity = GN_POLAR_QUANTITY_PSI;
  gn_polar_fit_compute(&hw, &o, &r);
  tap_ok(r.status == GN_OK && r.flags == 0 && isfinite(r.eps[0]),
         "psi with mu = 0.5 is fitted");
  gn_polar_bin b;
  gn_polar_hist_bin(&hw, 3, &b);
  tap_ok(b.psi_n > 0 && isfinite(b.psi) && isfinite(b.psi_err),
         "psi per bin with mu = 0.5");
  gn_polar_hist_free(&hw);
  /* mu = 0: psi undefined */
  gn_polar_hist_init(&hw, 15, GN_POLAR_BINNING_WIDTH, 1, 0.0);
  gn_polar_hist_add(&hw, 1, 0, 1, 0.2);
  gn_polar_hist_add(&hw, 1, 0, 1, 0.3);
  gn_polar_fit_compute(&hw, &o, &r);
  gn_polar_hist_bin(&hw, 0, &b);
  tap_ok((r.flags & GN_POLAR_FLAG_NO_MU) && isnan(r.eps[0]) && isnan(b.psi)
             && (b.flags & GN_POLAR_FLAG_NO_MU) && isfinite(b.fn),
         "mu = 0: psi NaN with NO_MU, fn still defined");
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
}

/* Force sets with known coefficients: contacts from the density
 * (1/2)[1 + sum e_l Y_l] of eps_c (not isotropic, so that an estimator that
 * ignored the density would be biased), forces with heteroscedastic noise
 * (gamma, sd proportional to the mean):
 *   set 0: fn = Fn(x) G1, ft = Ft(x) G2 (G1, G2 independent, mean 1)
 *   set 1: fn = Fn(x) G1, ft = mu fn Psi(x) U (U uniform on [0.5, 1.5]),
 *          so that psi = ft/(mu fn) has the conditional mean Psi(x)
 * with F(x) = b0 [1 + sum eps_l Y_l(x)] of the coefficients below. */
static const double fc_eps[3] = { 0.1, -0.02, 0.005 };
static const double fn_true[4] = { 2.0, 0.15, -0.03, 0.01 };
static const double ft_true[4] = { 0.5, -0.1, 0.04, -0.01 };
static const double psi_true[4] = { 0.4, 0.12, 0.03, -0.008 };
#define FORCE_MU 0.5

static double
eq25(const double c[4], double x)
{
  return c[0]
         * (1 + c[1] * gn_polar_Y(2, x) + c[2] * gn_polar_Y(4, x)
            + c[3] * gn_polar_Y(6, x));
}

static void
fill_forces(gsl_rng *rng, int set, size_t N, gn_polar_hist *hw,
            gn_polar_hist *hh)
{
  gn_polar_hist_reset(hw);
  gn_polar_hist_reset(hh);
  for (size_t k = 0; k < N; k++) {
    double x = sample_x(rng, fc_eps), s = sqrt(1 - x * x);
    double fn = eq25(fn_true, x) * gsl_ran_gamma(rng, 4.0, 0.25);
    double ft = set == 0 ? eq25(ft_true, x) * gsl_ran_gamma(rng, 2.0, 0.5)
                         : FORCE_MU * fn * eq25(psi_true, x)
                               * (0.5 + gsl_rng_uniform(rng));
    gn_polar_hist_add(hw, x, s, fn, ft);
    gn_polar_hist_add(hh, x, s, fn, ft);
  }
}

static int
fit_q(const gn_polar_hist *hw, const gn_polar_hist *hh, gn_polar_quantity q,
      gn_polar_method m, gn_polar_weight w, gn_polar_fit *r)
{
  gn_polar_fit_opts o;
  gn_polar_fit_opts_init(&o);
  o.quantity = q;
  o.method = m;
  o.weight = w;
  o.order = 6;
  return gn_polar_fit_compute(hist_for(m, hw, hh), &o, r);
}

/* one large set per quantity: every method recovers b0 and eps2, eps4,
 * eps6 within 3 reported errors, and its chi2 is plausible */
static void
test_force_recovery(void)
{
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 424242);
  static const gn_polar_quantity qs[3]
      = { GN_POLAR_QUANTITY_FN, GN_POLAR_QUANTITY_FT, GN_POLAR_QUANTITY_PSI };
  const double *truth[3] = { fn_true, ft_true, psi_true };
  gn_polar_hist hw, hh;
  gn_polar_hist_init(&hw, 18, GN_POLAR_BINNING_WIDTH, 1, FORCE_MU);
  gn_polar_hist_init(&hh, 18, GN_POLAR_BINNING_HEIGHT, 1, FORCE_MU);
  for (int set = 0; set < 2; set++) {
    fill_forces(rng, set, 60000, &hw, &hh);
    for (int qi = set ? 2 : 0; qi < (set ? 3 : 2); qi++)
      for (int wi = 0; wi < 2; wi++)
        for (int k = 0; k < 4; k++) {
          if (wi && k == 0)
            continue; /* the moment method has no weights */
          gn_polar_fit r;
          int st = fit_q(&hw, &hh, qs[qi], methods[k], (gn_polar_weight)wi, &r);
          const double *t = truth[qi];
          double z = fabs(r.a0 - t[0]) / r.a0_err;
          for (int l = 0; l < 3; l++)
            z = tu_maxerr(z, fabs(r.eps[l] - t[l + 1]) / r.eps_err[l]);
          if (isnan(z))
            z = INFINITY;
          double p = gsl_cdf_chisq_Q(r.chi2, r.dof);
          tap_ok(st == GN_OK && r.flags == 0 && z <= 3 && p > 1e-4,
                 "%s by %s, %s weights: b0 %.4f +- %.4f, eps2 %.4f +- %.4f, "
                 "eps4 %.4f +- %.4f, eps6 %.4f +- %.4f within 3 errors of "
                 "%g, %g, %g, %g (max %.2f); chi2 %.1f/%g",
                 gn_polar_quantity_name(qs[qi]),
                 gn_polar_method_name(methods[k]),
                 gn_polar_weight_name((gn_polar_weight)wi), r.a0, r.a0_err,
                 r.eps[0], r.eps_err[0], r.eps[1], r.eps_err[1], r.eps[2],
                 r.eps_err[2], t[0], t[1], t[2], t[3], z, r.chi2, r.dof);
        }
  }
  /* count weights: m1 and m3 are the same estimator for the forces too */
  gn_polar_fit r1, r3;
  fit_q(&hw, &hh, GN_POLAR_QUANTITY_FN, GN_POLAR_METHOD_M1,
        GN_POLAR_WEIGHT_COUNTS, &r1);
  fit_q(&hw, &hh, GN_POLAR_QUANTITY_FN, GN_POLAR_METHOD_M3,
        GN_POLAR_WEIGHT_COUNTS, &r3);
  double d = 0;
  for (int l = 0; l < 3; l++)
    d = fmax(d,
             fabs(r1.eps[l] - r3.eps[l]) + fabs(r1.eps_err[l] - r3.eps_err[l]));
  tap_ok(d <= 1e-10, "forces, count weights: m1 and m3 coincide (|d| = %.2g)",
         d);
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
  gsl_rng_free(rng);
}

/* the reported force errors are honest: ~68 % within one error */
static void
test_force_coverage(void)
{
  enum { SEEDS = 200 };
  gn_polar_hist hw, hh;
  gn_polar_hist_init(&hw, 12, GN_POLAR_BINNING_WIDTH, 1, FORCE_MU);
  gn_polar_hist_init(&hh, 12, GN_POLAR_BINNING_HEIGHT, 1, FORCE_MU);
  int within[2][4][2] = { { { 0 } } }, tot = 0;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  for (int seed = 1; seed <= SEEDS; seed++) {
    gsl_rng_set(rng, 5000 + seed);
    fill_forces(rng, 1, 3000, &hw, &hh);
    for (int qi = 0; qi < 2; qi++)
      for (int k = 0; k < 4; k++) {
        gn_polar_fit r;
        gn_polar_quantity q = qi ? GN_POLAR_QUANTITY_PSI : GN_POLAR_QUANTITY_FN;
        const double *t = qi ? psi_true : fn_true;
        fit_q(&hw, &hh, q, methods[k], GN_POLAR_WEIGHT_PAPER, &r);
        for (int l = 0; l < 3; l++) {
          double z = fabs(r.eps[l] - t[l + 1]) / r.eps_err[l];
          within[qi][k][0] += z <= 1;
          within[qi][k][1] += z <= 2;
        }
      }
    tot += 3;
  }
  gsl_rng_free(rng);
  /* binomial sd of a fraction over 600: 0.019; the jackknife's 19 degrees
   * of freedom (moment) put 67.0 % and 94.0 % within 1 and 2 errors */
  for (int qi = 0; qi < 2; qi++)
    for (int k = 0; k < 4; k++) {
      double f1 = within[qi][k][0] / (double)tot;
      double f2 = within[qi][k][1] / (double)tot;
      tap_ok(fabs(f1 - 0.6827) <= 0.06 && fabs(f2 - 0.9545) <= 0.04,
             "%s by %s: %.1f %% within 1 error, %.1f %% within 2 (expect "
             "68.3, 95.4; %d seeds x 3 descriptors)",
             qi ? "psi" : "fn", gn_polar_method_name(methods[k]), 100 * f1,
             100 * f2, SEEDS);
    }
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
}

/* where the force fits fail: too few contacts for the jackknife, every
 * contact at one angle, psi without mu, a bin of equal values */
static void
test_force_failures(void)
{
  gn_polar_hist hw;
  gn_polar_fit r;
  gn_polar_fit_opts o;
  gn_polar_fit_opts_init(&o);
  o.quantity = GN_POLAR_QUANTITY_FN;
  o.order = 2;
  gn_polar_hist_init(&hw, 6, GN_POLAR_BINNING_WIDTH, 1, 0.5);
  /* 12 contacts: fewer than the 20 jackknife groups */
  for (int k = 0; k < 12; k++) {
    double x = (k + 0.5) / 12.0;
    gn_polar_hist_add(&hw, x, sqrt(1 - x * x), 1.0 + 0.5 * x * x, 0.1);
  }
  gn_polar_fit_compute(&hw, &o, &r);
  tap_ok(r.status == GN_OK && isfinite(r.eps[0]) && isnan(r.eps_err[0])
             && (r.flags & GN_POLAR_FLAG_FEW_CONTACTS),
         "force moment fit of 12 contacts: values (eps2 %.4f), errors NaN "
         "with FEW_CONTACTS (fewer than 20 groups)",
         r.eps[0]);
  /* fn = 1 + x^2/2 exactly: b0 [1 + eps2 (3x^2 - 1)] with b0 = 7/6,
   * eps2 = 1/7 (1 + u/2 = 7/6 + (1/6)(3u - 1)) */
  tap_near(r.eps[0], 1.0 / 7.0, 1e-13, 1e-15,
           "an exact order-2 force: moment eps2 = 1/7");
  tap_near(r.a0, 7.0 / 6.0, 1e-13, 1e-15, "and b0 = 7/6");
  /* every contact at one angle: the design is singular */
  gn_polar_hist_reset(&hw);
  for (int k = 0; k < 100; k++)
    gn_polar_hist_add(&hw, 0.6, 0.8, 1.0 + 0.01 * k, 0.1);
  gn_polar_fit_compute(&hw, &o, &r);
  tap_ok(r.status == GN_OK && (r.flags & GN_POLAR_FLAG_SINGULAR)
             && isnan(r.eps[0]),
         "force moment fit, all contacts at one angle: NaN with SINGULAR");
  o.method = GN_POLAR_METHOD_M3;
  gn_polar_fit_compute(&hw, &o, &r);
  tap_ok(r.status == GN_OK && (r.flags & GN_POLAR_FLAG_FEW_BINS)
             && isnan(r.eps[0]),
         "force m3 fit, one non-empty bin: NaN with FEW_BINS");
  gn_polar_hist_free(&hw);
  /* psi without mu, by every method */
  gn_polar_hist_init(&hw, 6, GN_POLAR_BINNING_WIDTH, 1, NAN);
  for (int k = 0; k < 100; k++) {
    double x = (k + 0.5) / 100.0;
    gn_polar_hist_add(&hw, x, sqrt(1 - x * x), 1.0, 0.2);
  }
  o.quantity = GN_POLAR_QUANTITY_PSI;
  int ok = 1;
  for (int m = 0; m < 4; m++) {
    if (methods[m] == GN_POLAR_METHOD_M2)
      continue;
    o.method = methods[m];
    ok &= gn_polar_fit_compute(&hw, &o, &r) == GN_OK
          && (r.flags & GN_POLAR_FLAG_NO_MU) && isnan(r.eps[0]);
  }
  tap_ok(ok, "psi without mu: NaN with NO_MU (moment, m1, m3)");
  /* equal values in every bin (f_t = 0.2): count weights fall back to
   * unit weights, eps = 0 with error 0 from the scatter */
  o.quantity = GN_POLAR_QUANTITY_FT;
  o.method = GN_POLAR_METHOD_M1;
  o.weight = GN_POLAR_WEIGHT_COUNTS;
  gn_polar_fit_compute(&hw, &o, &r);
  tap_ok(r.status == GN_OK && fabs(r.a0 - 0.2) < 1e-14 && fabs(r.eps[0]) < 1e-12
             && r.eps_err[0] < 1e-12,
         "equal forces, count weights: b0 = 0.2, eps2 = 0 +- 0 (%.2g +- "
         "%.2g)",
         r.eps[0], r.eps_err[0]);
  gn_polar_hist_free(&hw);
}

static void
test_failures(void)
{
  gn_polar_hist hw;
  gn_polar_fit r;
  gn_polar_bin b;
  gn_polar_hist_init(&hw, 18, GN_POLAR_BINNING_WIDTH, 1, NAN);
  /* no contacts */
  int ok = 1;
  for (int k = 0; k < 4; k++) {
    if (methods[k] == GN_POLAR_METHOD_M2)
      continue;
    ok &= fit(&hw, methods[k], 6, GN_POLAR_WEIGHT_PAPER, &r) == GN_OK
          && (r.flags & GN_POLAR_FLAG_NO_CONTACTS) && isnan(r.eps[0])
          && isnan(r.eps_err[0]);
  }
  gn_polar_hist_bin(&hw, 0, &b);
  tap_ok(ok && isnan(b.P) && (b.flags & GN_POLAR_FLAG_NO_CONTACTS),
         "no contacts: NaN with NO_CONTACTS (fits and bins)");
  /* one contact */
  gn_polar_hist_add(&hw, 0.6, 0.8, 1, 0);
  fit(&hw, GN_POLAR_METHOD_MOMENT, 6, GN_POLAR_WEIGHT_PAPER, &r);
  tap_near(r.eps[0], 2.5 * gsl_sf_legendre_Pl(2, 0.6), 1e-14, 0,
           "one contact: moment eps2 = (5/2) P2(x)");
  tap_ok(isnan(r.eps_err[0]) && (r.flags & GN_POLAR_FLAG_FEW_CONTACTS),
         "one contact: error NaN with FEW_CONTACTS");
  int order;
  double pv;
  tap_ok(gn_polar_order_select(&r, 0.05, &order, &pv) == GN_EDOM && order == 0,
         "one contact: no order test (GN_EDOM, order 0)");
  fit(&hw, GN_POLAR_METHOD_M1, 2, GN_POLAR_WEIGHT_PAPER, &r);
  tap_ok(r.status == GN_OK && (r.flags & GN_POLAR_FLAG_FEW_BINS)
             && isnan(r.eps[0]) && r.nbins_used == 1,
         "one contact: m1 not fitted (FEW_BINS, NaN)");
  /* all contacts in one bin (at the pole) */
  for (int k = 0; k < 99; k++)
    gn_polar_hist_add(&hw, 0.6, 0.8, 1, 0);
  fit(&hw, GN_POLAR_METHOD_M3, 2, GN_POLAR_WEIGHT_COUNTS, &r);
  tap_ok((r.flags & GN_POLAR_FLAG_FEW_BINS) && isnan(r.eps[0]),
         "all contacts in one bin: m3 FEW_BINS");
  fit(&hw, GN_POLAR_METHOD_MOMENT, 2, GN_POLAR_WEIGHT_PAPER, &r);
  tap_ok(r.eps_err[0] < 1e-15 && r.flags == 0,
         "all contacts at one angle: moment error 0");
  /* more parameters than non-empty bins: 3 of 18 bins, order 6 */
  gn_polar_hist_reset(&hw);
  for (int k = 0; k < 300; k++) {
    double x = k % 3 == 0 ? 0.99 : k % 3 == 1 ? 0.5 : 0.01;
    gn_polar_hist_add(&hw, x, sqrt(1 - x * x), 1, 0);
  }
  fit(&hw, GN_POLAR_METHOD_M1, 6, GN_POLAR_WEIGHT_PAPER, &r);
  tap_ok((r.flags & GN_POLAR_FLAG_FEW_BINS) && isnan(r.eps[2])
             && r.nbins_used == 3,
         "3 non-empty bins, 4 parameters: FEW_BINS");
  fit(&hw, GN_POLAR_METHOD_M1, 4, GN_POLAR_WEIGHT_PAPER, &r);
  tap_ok(r.flags == GN_POLAR_FLAG_NEG_DENSITY && isfinite(r.eps[1])
             && isfinite(r.eps_err[1]) && r.chi2 == INFINITY,
         "3 non-empty bins, 3 parameters: fitted (empty bins are data), "
         "the fitted density of three spikes goes negative: NEG_DENSITY, "
         "chi2 = inf (flags %u)",
         r.flags);
  gn_polar_hist_free(&hw);
  /* wrong binning for the method */
  gn_polar_hist_init(&hw, 4, GN_POLAR_BINNING_HEIGHT, 1, NAN);
  tap_ok(fit(&hw, GN_POLAR_METHOD_M1, 6, GN_POLAR_WEIGHT_PAPER, &r)
             == GN_EINVAL,
         "m1 on height bins: GN_EINVAL");
  tap_ok(fit(&hw, GN_POLAR_METHOD_M2, 3, GN_POLAR_WEIGHT_PAPER, &r)
             == GN_EINVAL,
         "order 3: GN_EINVAL");
  gn_polar_hist_free(&hw);
  /* bins at the pole: 2000 bins, dx of the first = 3e-7 */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  gn_polar_hist_init(&hw, 2000, GN_POLAR_BINNING_WIDTH, 1, NAN);
  const double eps[3] = { 0.1, 0, 0 };
  fill(rng, eps, 20000, &hw, NULL);
  gn_polar_hist_bin(&hw, 0, &b);
  tap_ok(isfinite(b.P) && isfinite(b.P_sin) && b.dx > 0 && b.dx < 1e-6,
         "pole bin of 2000: P = %.3g, dx = %.3g finite", b.P, b.dx);
  int all = 1;
  for (int k = 1; k < 4; k++) {
    if (methods[k] == GN_POLAR_METHOD_M2)
      continue;
    fit(&hw, methods[k], 6, GN_POLAR_WEIGHT_PAPER, &r);
    all &= r.flags == 0 && fabs(r.eps[0] - 0.1) <= 3 * r.eps_err[0];
  }
  tap_ok(all, "2000 bins, mostly empty: m1, m3 recover eps2 within 3 "
              "errors");
  gn_polar_hist_free(&hw);
  gsl_rng_free(rng);
}

/* eps2 from the contacts equals (15/4)(F_zz - 1/3) and (5/2) F_dev of the
 * Eq. 16 fabric for an axisymmetric set (PAPER-NOTES: not F_dev/sqrt 3) */
static void
test_fabric(gsl_rng *rng)
{
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.box.hi[0] = s.box.hi[1] = s.box.hi[2] = 100;
  double x0[3] = { 50, 50, 50 };
  gn_snapshot_add_particle(&s, 1, x0, 1.0);
  gn_snapshot_add_particle(&s, 2, x0, 1.0);
  gn_snapshot_reserve_contacts(&s, 4000, GN_SNAPSHOT_HAS_BRANCH);
  s.has |= GN_SNAPSHOT_HAS_BRANCH;
  const double eps[3] = { 0.15, -0.02, 0 };
  for (int k = 0; k < 1000; k++) {
    double x = sample_x(rng, eps), sn = sqrt(1 - x * x);
    double ph = 2 * M_PI * gsl_rng_uniform(rng);
    /* four azimuths ph + q pi/2: F_xx = F_yy, F_xy = F_xz = F_yz = 0 */
    for (int q = 0; q < 4; q++) {
      double f[3] = { 0, 0, 1 };
      gn_snapshot_add_contact(&s, 0, 1, f);
      double *l = s.branch + 3 * (s.m - 1);
      l[0] = sn * cos(ph + q * M_PI / 2);
      l[1] = sn * sin(ph + q * M_PI / 2);
      l[2] = x;
    }
  }
  gn_state_opts so;
  gn_state_opts_init(&so);
  so.want = GN_STATE_WANT_FABRIC;
  gn_state st;
  gn_state_work w = { 0 };
  gn_errctx e;
  gn_state_compute(&s, &so, &w, &st, &e);
  gn_state_work_free(&w);
  double F6[6];
  gn_tensor_sym_from9(st.fabric, F6);
  gn_tensor_decomp d;
  gn_tensor_decompose(F6, NULL, &d);
  gn_polar_hist hw;
  gn_polar_hist_init(&hw, 18, GN_POLAR_BINNING_WIDTH, 1, NAN);
  const double z[3] = { 0, 0, 1 };
  gn_polar_hist *hp = &hw;
  gn_polar_hist_snapshot(&hp, 1, &s, z);
  gn_polar_fit r;
  fit(&hw, GN_POLAR_METHOD_MOMENT, 6, GN_POLAR_WEIGHT_PAPER, &r);
  double ref = 3.75 * (st.fabric[8] - 1.0 / 3.0);
  tap_near(r.eps[0], ref, 1e-12, 1e-15,
           "moment eps2 = (15/4)(F_zz - 1/3) of gn_state's fabric");
  tap_near(fabs(r.eps[0]), 2.5 * d.sdev, 1e-10, 1e-14,
           "axisymmetric fabric: |eps2| = (5/2) F_dev (gn_tensor)");
  tap_ok(fabs(r.eps[0] - d.sdev / sqrt(3)) > 5 * r.eps_err[0],
         "and not F_dev/sqrt(3) (imole's remark needs its F^v): %.4f vs "
         "%.4f",
         r.eps[0], d.sdev / sqrt(3));
  /* the binned fits agree within their errors (times 2: each x is used
   * four times, the errors assume independent contacts) */
  int ok = 1;
  for (int k = 1; k < 4; k++) {
    if (methods[k] == GN_POLAR_METHOD_M2)
      continue;
    gn_polar_fit rf;
    fit(&hw, methods[k], 6, GN_POLAR_WEIGHT_PAPER, &rf);
    ok &= fabs(rf.eps[0] - ref) <= 3 * 2 * rf.eps_err[0];
  }
  tap_ok(ok, "m1, m3 eps2 = (15/4)(F_zz - 1/3) within their errors");
  tap_ok(hw.n == 4000 && hw.skipped == 0, "every contact of the snapshot "
                                          "binned");
  double bad[3] = { 0, 0, 2 };
  tap_ok(gn_polar_hist_snapshot(&hp, 1, &s, bad) == GN_EINVAL,
         "axis not a unit vector: GN_EINVAL");
  gn_polar_hist_free(&hw);
  gn_snapshot_free(&s);
}

/* a random snapshot: np particles of radii in [0.5, 1.5], m contacts
 * between random pairs with isotropic normals, exponential normal forces
 * (mean 1) and tangential forces of mean 0.3, overlaps 0.01 r_i */
static void
random_snapshot(gsl_rng *rng, gn_snapshot *s, size_t np, size_t m,
                int with_delta)
{
  gn_snapshot_init(s);
  s->box.hi[0] = s->box.hi[1] = s->box.hi[2] = 100;
  for (size_t p = 0; p < np; p++) {
    double x[3] = { 50, 50, 50 };
    gn_snapshot_add_particle(s, (long)p + 1, x, 0.5 + gsl_rng_uniform(rng));
  }
  unsigned has
      = GN_SNAPSHOT_HAS_BRANCH | (with_delta ? GN_SNAPSHOT_HAS_DELTA : 0);
  gn_snapshot_reserve_contacts(s, m, has);
  s->has |= has;
  for (size_t k = 0; k < m; k++) {
    size_t i = gsl_rng_uniform_int(rng, np), j;
    do
      j = gsl_rng_uniform_int(rng, np);
    while (j == i);
    double n[3];
    gsl_ran_dir_3d(rng, &n[0], &n[1], &n[2]);
    double fn = gsl_ran_exponential(rng, 1.0);
    double t[3], u[3] = { 1, 0, 0 };
    /* a tangential direction: u - (u.n) n */
    double un = n[0];
    for (int a = 0; a < 3; a++)
      t[a] = u[a] - un * n[a];
    double tl = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    double ft = gsl_ran_exponential(rng, 0.3);
    double f[3];
    for (int a = 0; a < 3; a++)
      f[a] = fn * n[a] + ft * t[a] / tl;
    gn_snapshot_add_contact(s, i, j, f);
    double d = 0.01 * s->r[i];
    double len = s->r[i] + s->r[j] - d;
    for (int a = 0; a < 3; a++)
      s->branch[3 * k + a] = len * n[a];
    if (with_delta)
      s->delta[k] = d;
  }
}

static void
test_pdf(gsl_rng *rng)
{
  gn_snapshot s;
  random_snapshot(rng, &s, 200, 40000, 1);
  gn_polar_pdf_opts o;
  gn_polar_pdf_opts_init(&o);
  o.fmax = 6;
  o.nbins = 30;
  gn_polar_pdf p;
  tap_ok(gn_polar_pdf_init(&p, &o) == GN_OK, "pdf: init");
  const double ax[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  gn_polar_pdf_snapshot(&p, &s, ax);
  /* isotropic normals: P(|n.a| > chi) = 1 - chi */
  double zmax = 0;
  for (int q = 0; q < 3; q++) {
    double f = (double)p.n_cone[q] / (double)p.n;
    double z = fabs(f - 0.2) / sqrt(0.2 * 0.8 / (double)p.n);
    zmax = fmax(zmax, z);
  }
  tap_ok(zmax <= 4,
         "isotropic normals: cone fraction 1 - chi = 0.2 "
         "(max %.2f sd)",
         zmax);
  /* normalised exponential forces: P(f*) = exp(-f*) with the sample mean
   * (the bin average of exp(-f*) over each bin) */
  double sum = 0, worst = 0;
  for (size_t b = 0; b < o.nbins; b++) {
    double lo, hi, mid, P[GN_POLAR_PDF_NSETS];
    gn_polar_pdf_bin(&p, b, &lo, &hi, &mid, P);
    sum += P[0] * (hi - lo);
    double ref = (exp(-lo) - exp(-hi)) / (hi - lo);
    double se = sqrt(ref / ((double)p.n * (hi - lo)));
    if (ref * (hi - lo) * p.n > 50)
      worst = fmax(worst, fabs(P[0] - ref) / se);
  }
  tap_near(sum + (double)p.outside[0] / (double)p.n, 1.0, 1e-12, 0,
           "pdf: sum P df + the fraction outside = 1");
  tap_ok(worst <= 5,
         "pdf of exponential forces: exp(-f*) (max %.2f sd; "
         "the mean is the sample's)",
         worst);
  gn_polar_pdf_free(&p);
  /* chi -> 1: every cone empty */
  o.chi = 1;
  gn_polar_pdf_init(&p, &o);
  gn_polar_pdf_snapshot(&p, &s, ax);
  double lo, hi, mid, P[GN_POLAR_PDF_NSETS];
  gn_polar_pdf_bin(&p, 0, &lo, &hi, &mid, P);
  tap_ok((p.flags & GN_POLAR_FLAG_EMPTY_CONE) && p.n_cone[2] == 0 && isnan(P[3])
             && isnan(P[7]) && isfinite(P[0]),
         "chi = 1: empty cones, their PDF NaN with EMPTY_CONE");
  gn_polar_pdf_free(&p);
  o.log = 1;
  o.fmin = 0;
  tap_ok(gn_polar_pdf_init(&p, &o) == GN_EINVAL, "log bins from 0: "
                                                 "GN_EINVAL");
  o.log = 0;
  o.chi = 1.5;
  tap_ok(gn_polar_pdf_init(&p, &o) == GN_EINVAL, "chi > 1: GN_EINVAL");
  /* no contacts */
  o.chi = 0.5;
  gn_polar_pdf_init(&p, &o);
  s.m = 0;
  gn_polar_pdf_snapshot(&p, &s, ax);
  gn_polar_pdf_bin(&p, 0, &lo, &hi, &mid, P);
  tap_ok((p.flags & GN_POLAR_FLAG_NO_CONTACTS) && isnan(P[0]),
         "pdf without contacts: NaN with NO_CONTACTS");
  gn_polar_pdf_free(&p);
  gn_snapshot_free(&s);
}

static void
test_sizes(gsl_rng *rng)
{
  gn_snapshot s;
  random_snapshot(rng, &s, 400, 1600, 0);
  gn_polar_sizes z;
  memset(&z, 0, sizeof z);
  gn_state_work w = { 0 };
  gn_errctx e;
  int st = gn_polar_sizes_compute(&z, &s, 5, 4, &w, &e);
  tap_ok(st == GN_OK && z.nbins == 5, "sizes: computed");
  /* references counted here, independently: contact ends per class */
  double ends[5] = { 0 }, npart[5] = { 0 }, vol[5] = { 0 }, vtot = 0;
  double dref[5] = { 0 };
  for (size_t k = 0; k < s.m; k++) {
    size_t ij[2] = { s.i[k], s.j[k] };
    for (int q = 0; q < 2; q++) {
      double u = (s.r[ij[q]] - z.rmin) / (z.rmax - z.rmin);
      int b = (int)(u * 5);
      ends[b > 4 ? 4 : b] += 1;
      dref[b > 4 ? 4 : b] += 0.01 * s.r[s.i[k]];
    }
  }
  for (size_t p = 0; p < s.n; p++) {
    double u = (s.r[p] - z.rmin) / (z.rmax - z.rmin);
    int b = (int)(u * 5);
    b = b > 4 ? 4 : b;
    npart[b] += 1;
    double v = 4.0 / 3.0 * M_PI * pow(s.r[p], 3);
    vol[b] += v;
    vtot += v;
  }
  int ok = 1;
  double Fv[6] = { 0 }, dworst = 0;
  for (int b = 0; b < 5; b++) {
    ok &= fabs(z.cls[b].C - ends[b] / npart[b]) <= 1e-12 * ends[b]
          && z.cls[b].N == (size_t)npart[b];
    for (int q = 0; q < 6; q++)
      Fv[q] += z.cls[b].F[q] * vol[b] / vtot;
    /* overlap r_i + r_j - |l| = 0.01 r_i of the contact's first particle */
    double dd = fabs(z.cls[b].delta_r * z.rmean - dref[b] / ends[b]);
    dworst = isfinite(dd) ? fmax(dworst, dd) : INFINITY;
  }
  tap_ok(ok, "C(r) = contact ends / particles of each class");
  gn_state_opts so;
  gn_state_opts_init(&so);
  so.want = GN_STATE_WANT_FABRIC_V | GN_STATE_WANT_RATTLERS;
  gn_state stt;
  gn_state_compute(&s, &so, &w, &stt, &e);
  double F6[6];
  gn_tensor_sym_from9(stt.fabric_v, F6);
  double d = 0;
  for (int q = 0; q < 6; q++)
    d = fmax(d, fabs(Fv[q] - F6[q]));
  tap_ok(d <= 1e-12 * fabs(F6[0]) && isfinite(d),
         "Eq. 14: sum_r (sum V_r / sum V^P) F(r) = the Eq. 15 fabric of "
         "gn_state (|d| = %.2g)",
         d);
  tap_near(z.Cstar, stt.Cstar, 1e-14, 0, "C* as gn_state's");
  tap_ok(dworst <= 1e-12,
         "<delta>(r) from r_i + r_j - |l| without a delta "
         "field (|d| = %.2g)",
         dworst);
  /* the theory: its mean over Eq. 7 is C* */
  gn_poly_dist pd;
  gn_poly_uniform(&pd, z.rmean, z.rmax / z.rmin);
  tap_near(gn_poly_coord(&pd, z.cs, 1e-10), z.Cstar, 1e-8, 0,
           "C_theory averages to C* over Eq. 7");
  /* equal radii: one class, flagged */
  for (size_t p = 0; p < s.n; p++)
    s.r[p] = 1.0;
  gn_polar_sizes_compute(&z, &s, 5, 4, &w, &e);
  tap_ok((z.flags & GN_POLAR_FLAG_NOT_DEFINED) && z.cls[0].N == s.n
             && z.cls[1].N == 0 && isnan(z.cls[1].C),
         "equal radii: all in class 0, NOT_DEFINED; empty classes NaN");
  gn_polar_sizes_free(&z);
  gn_state_work_free(&w);
  gn_snapshot_free(&s);
}

int
main(void)
{
  gsl_set_error_handler_off();
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20140624);
  test_harmonics();
  test_bins(rng);
  test_recovery(rng, 1);
  test_recovery(rng, 0);
  test_coverage();
  test_order(rng);
  test_forces(rng);
  test_force_recovery();
  test_force_coverage();
  test_failures();
  test_force_failures();
  test_fabric(rng);
  test_pdf(rng);
  test_sizes(rng);
  gsl_rng_free(rng);
  return tap_done();
}
