/* test-jam.c -- the state and jamming laws of gn_jam (kumar-2014, luding
 * slides), the shipped tables of share/data and the parameter-set loader.
 *
 * Wyart-Cates: DST boundary and shear-jamming line against closed forms
 * (Lambert W) derived in test_wc.
 *
 * Reference values: closed forms derived by hand (stated at each check),
 * kumar-2014's tables (pasted from the paper), and mpmath at 50 digits
 * (tests/gen/jam_ref.py, output pasted). */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_lambert.h>

#include <granum/gn_jam.h>
#include <granum/gn_table.h>
#include <granum/gn_wc.h>
#include "tap.h"

#define EPS DBL_EPSILON
/* NULL: gn_datadir(), i.e. GRANUM_DATADIR, which make check sets to the
 * source tree's share/data */
#define DATADIR NULL

/* |val - ref| within the reported error (plus a tolerance for the reference
 * itself, 2 eps |ref|), err finite and >= 0, and err not absurdly large
 * (below tol_rel |ref|). */
static void
check_result(int st, const gn_result *r, double ref, double tol_rel,
             const char *name)
{
  int ok = st == GN_OK && isfinite(r->err) && r->err >= 0
           && fabs(r->val - ref) <= r->err + 2 * EPS * fabs(ref)
           && r->err <= tol_rel * fabs(ref) + DBL_MIN;
  tap_ok(ok, "%s", name);
  if (!ok)
    tap_diag("status %d, val %.17g err %.3g, ref %.17g (diff %.3g)", st, r->val,
             r->err, ref, fabs(r->val - ref));
}

static void
check_edom(int st, const gn_result *r, const char *name)
{
  tap_ok(st == GN_EDOM && isnan(r->val), "%s gives GN_EDOM", name);
}

/* kumar-2014 Table A1, nuc column (w = 1, 1.3, 1.5, 2, ..., 5, 10) */
static const double A1_w[11]
    = { 1.0, 1.3, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 10.0 };
static const double A1_nuc[3][11]
    = { { 0.6478, 0.6491, 0.6514, 0.6577, 0.6624, 0.6648, 0.6668, 0.6674,
          0.6675, 0.6680, 0.6696 },
        { 0.6423, 0.6440, 0.6463, 0.6525, 0.6576, 0.6605, 0.6625, 0.6634,
          0.6644, 0.6647, 0.6662 },
        { 0.6389, 0.6427, 0.6444, 0.6500, 0.6557, 0.6587, 0.6599, 0.6609,
          0.6614, 0.6620, 0.6634 } };

static void
test_nuc(void)
{
  gn_result r;
  double a = 0.6453, b = 0.6710;
  /* Eq. 11 by hand: t(1) = 1 -> nuc0; t(2) = 3/4 - 1/4 = 1/2 -> midpoint;
   * t(3) = 3/9 - 2/27 = 7/27; t(inf) = 0 -> nuc_inf */
  check_result(gn_jam_nuc_e(1.0, a, b, &r), &r, a, 8 * EPS,
               "Eq. 11 at w = 1 is nuc0");
  check_result(gn_jam_nuc_e(2.0, a, b, &r), &r, 0.5 * (a + b), 8 * EPS,
               "Eq. 11 at w = 2 is (nuc0 + nuc_inf)/2");
  check_result(gn_jam_nuc_e(3.0, a, b, &r), &r, b - (b - a) * 7.0 / 27.0,
               8 * EPS, "Eq. 11 at w = 3: t = 7/27");
  check_result(gn_jam_nuc_e(INFINITY, a, b, &r), &r, b, 8 * EPS,
               "Eq. 11 at w = inf is nuc_inf");
  check_result(gn_jam_nuc_e(1e200, a, b, &r), &r, b, 8 * EPS,
               "Eq. 11 at w = 1e200: no overflow");
  check_edom(gn_jam_nuc_e(0.999, a, b, &r), &r, "Eq. 11 at w < 1");
  check_edom(gn_jam_nuc_e(NAN, a, b, &r), &r, "Eq. 11 at w = NaN");
  tap_ok(isnan(gn_jam_nuc(0.5, a, b)), "gn_jam_nuc returns NaN outside");

  gn_jam_mode m;
  tap_ok(gn_jam_mode_parse("ISO", &m) == GN_OK && m == GN_JAM_MODE_ISO
             && gn_jam_mode_parse("ol2012", &m) == GN_OK
             && m == GN_JAM_MODE_OL2012
             && gn_jam_mode_parse("foo", &m) == GN_EINVAL,
         "mode names parse");
  /* Table 2 as printed in kumar-2014 */
  double t2[4][2] = { { 0.6453, 0.6710 },
                      { 0.6394, 0.6675 },
                      { 0.6381, 0.6647 },
                      { 0.6500, 0.6828 } };
  int ok = 1;
  for (int k = 0; k < 4; k++) {
    double x, y;
    ok &= gn_jam_table2((gn_jam_mode)k, &x, &y) == GN_OK && x == t2[k][0]
          && y == t2[k][1];
  }
  tap_ok(ok, "gn_jam_table2 holds kumar-2014 Table 2");

  /* Table A1's nuc column against Eq. 11 with Table 2: the paper fitted
   * w > 1.2 (Fig. 7); there the largest deviation is 9.0e-4 (ISO), 9.5e-4
   * (UNI), 1.4e-3 (DEV); at w = 1 (local crystallisation, excluded from the
   * fit) ISO and UNI lie 2.5e-3 and 2.9e-3 above the curve. */
  for (int m2 = 0; m2 < 3; m2++) {
    double maxd = 0;
    for (int i = 1; i < 11; i++) {
      gn_jam_nuc_mode_e((gn_jam_mode)m2, A1_w[i], &r);
      maxd = fmax(maxd, fabs(r.val - A1_nuc[m2][i]));
    }
    tap_ok(maxd < 1.5e-3,
           "Table A1 nuc (%s, w >= 1.3) within 1.5e-3 of Eq. 11 "
           "with Table 2 (max %.2g)",
           gn_jam_mode_name((gn_jam_mode)m2), maxd);
    tap_diag("%s: max |Table A1 - Eq. 11| = %.5f for w >= 1.3",
             gn_jam_mode_name((gn_jam_mode)m2), maxd);
  }
  gn_jam_nuc_mode_e(GN_JAM_MODE_ISO, 1.0, &r);
  tap_ok(A1_nuc[0][0] - r.val > 2e-3,
         "w = 1 ISO lies above Eq. 11 (crystallisation, kumar-2014 Fig. 7)");
}

static void
iso_w2(gn_jam_state *s)
{
  /* kumar-2014 Table A1, ISO, w = 2 */
  gn_jam_state_init(s);
  s->nuc = s->nuc_c = 0.6577;
  s->p0 = 0.0428;
  s->gamma_p = 0.1299;
  s->C1 = 8.8795;
  s->phi_c = 0.0650;
  s->phi_v = 28.6337;
}

static void
test_state(void)
{
  gn_jam_state s;
  gn_result r;
  gn_jam_state_init(&s);
  tap_ok(s.C0 == 6.0 && s.alpha == 0.60 && isnan(s.C1) && isnan(s.nuc),
         "state_init: C0 = 6, alpha = 0.60, others NaN");

  /* exact binary case: nuc_c = 1/2, nu = 17/32 -> u = 1/16, u^(1/2) = 1/4,
   * C* = 6 + 8/4 = 8 */
  s.nuc = s.nuc_c = 0.5;
  s.C1 = 8;
  s.alpha = 0.5;
  check_result(gn_jam_cstar_e(&s, 0.53125, &r), &r, 8.0, 16 * EPS,
               "Eq. 12 exact case C* = 8");
  check_result(gn_jam_cstar_e(&s, 0.5, &r), &r, 6.0, 16 * EPS,
               "Eq. 12 at nu = nuc is C0");
  check_edom(gn_jam_cstar_e(&s, 0.4999999, &r), &r, "Eq. 12 below jamming");
  s.alpha = -1;
  check_edom(gn_jam_cstar_e(&s, 0.6, &r), &r, "Eq. 12 with alpha < 0");
  s.alpha = 0.5;
  /* Eq. 13 by hand: phi_c exp(-phi_v/16) */
  s.phi_c = 0.1;
  s.phi_v = 16;
  check_result(gn_jam_rattlers_e(&s, 0.53125, &r), &r, 0.1 * exp(-1.0),
               16 * EPS, "Eq. 13: phi_c e^-1 at phi_v u = 1");
  check_edom(gn_jam_rattlers_e(&s, 0.49, &r), &r, "Eq. 13 below jamming");

  /* Eq. 10 by hand: x = 1/4, p0 = 0.04, gamma_p = 0.5: p* = 0.04 * 0.25 *
   * 0.875 = 0.00875 */
  s.p0 = 0.04;
  s.gamma_p = 0.5;
  check_result(gn_jam_pstar_e(&s, 0.25, &r), &r, 0.00875, 16 * EPS,
               "Eq. 10: p* = p0 x (1 - gamma_p x)");
  check_result(gn_jam_pstar_e(&s, 0.0, &r), &r, 0.0, 0,
               "Eq. 10: p* = 0 at jamming");
  tap_ok(r.val == 0.0, "p*(0) is exactly 0");
  check_edom(gn_jam_pstar_e(&s, -1e-3, &r), &r,
             "Eq. 10 below jamming (-eps_v < 0)");

  /* strain: eps_v = -ln(nu/nuc); nu = e nuc -> -1 */
  check_result(gn_jam_strain_e(M_E * 0.6, 0.6, &r), &r, -1.0, 8 * EPS,
               "eps_v = -ln(nu/nuc) = -1 at nu = e nuc");
  check_edom(gn_jam_strain_e(-0.1, 0.6, &r), &r, "eps_v at nu < 0");

  /* mpmath references (tests/gen/jam_ref.py), Table A1 ISO w = 2 */
  iso_w2(&s);
  static const struct {
    double nu, cstar, phir, C, p, B;
  } ref[2] = {
    { 0.70, 7.7114965454628796291, 0.010306860977094109663,
      7.6320152226434522423, 0.021494610839781884481, 0.4177123648786807531 },
    { 0.82, 9.8349783661404661801, 0.000055491606999995580243,
      9.8344326073861188547, 0.11242749619148708869, 0.74025723946314320434 }
  };
  for (int k = 0; k < 2; k++) {
    char nm[96];
    snprintf(nm, sizeof nm, "Eq. 12 C* at nu = %.2f vs mpmath", ref[k].nu);
    check_result(gn_jam_cstar_e(&s, ref[k].nu, &r), &r, ref[k].cstar, 1e-14,
                 nm);
    snprintf(nm, sizeof nm, "Eq. 13 phi_r at nu = %.2f vs mpmath", ref[k].nu);
    check_result(gn_jam_rattlers_e(&s, ref[k].nu, &r), &r, ref[k].phir, 1e-13,
                 nm);
    snprintf(nm, sizeof nm, "C = C*(1 - phi_r) at nu = %.2f vs mpmath",
             ref[k].nu);
    check_result(gn_jam_coord_e(&s, ref[k].nu, &r), &r, ref[k].C, 1e-14, nm);
    snprintf(nm, sizeof nm, "Eq. 10 p at nu = %.2f vs mpmath", ref[k].nu);
    check_result(gn_jam_pressure_law_e(&s, ref[k].nu, &r), &r, ref[k].p, 1e-13,
                 nm);
    snprintf(nm, sizeof nm, "B = nu dp/dnu at nu = %.2f vs mpmath.diff",
             ref[k].nu);
    check_result(gn_jam_bulk_law_e(&s, ref[k].nu, &r), &r, ref[k].B, 1e-13, nm);
  }
  /* near jamming: nu = nuc (1 + 2^-40); the naive nu/nuc - 1 would lose
   * 12 digits of u, the (nu - nuc)/nuc form keeps them */
  double nu = 0.6577 * (1 + 0x1p-40);
  check_result(gn_jam_cstar_e(&s, nu, &r), &r, 6.0000005292666102219, 1e-14,
               "Eq. 12 near jamming (u = 2^-40) vs mpmath");
  check_result(gn_jam_strain_e(nu, 0.6577, &r), &r, -9.0951522832258226794e-13,
               1e-14, "eps_v near jamming vs mpmath (no cancellation)");
  check_result(gn_jam_bulk_law_e(&s, nu, &r), &r, 0.24010803388955536016, 1e-12,
               "B near jamming vs mpmath.diff");
  /* B at jamming by hand: x = 0 -> B = p0 nu C/nuc = p0 C0 (1 - phi_c) */
  check_result(gn_jam_bulk_law_e(&s, 0.6577, &r), &r, 0.0428 * 6 * (1 - 0.065),
               1e-14, "B at nu = nuc is p0 C0 (1 - phi_c)");
  /* B with the caller's C and dlnF/dx: C const (dlnF/dx = 1) by hand:
   * B = p0 nu C/nuc [1 - 2 g x + x (1 - g x)] */
  {
    double x = log(0.75 / 0.6577), g = 0.1299 * x;
    double ref_b = 0.0428 * 0.75 * 7.0 / 0.6577 * (1 - 2 * g + x * (1 - g));
    check_result(gn_jam_bulk_e(&s, 0.75, 7.0, 1.0, &r), &r, ref_b, 1e-14,
                 "B with C given (constant C: dlnF_v/dx = 1)");
  }
  check_edom(gn_jam_bulk_law_e(&s, 0.65, &r), &r, "B below jamming");
  check_edom(gn_jam_pressure_e(&s, 0.70, -1.0, &r), &r, "p with C < 0");
  /* F_v = g3 nu C */
  check_result(gn_jam_fabric_e(1.25, 0.8, 7.5, &r), &r, 7.5, 8 * EPS,
               "F_v = g3 nu C");
  check_edom(gn_jam_fabric_e(0.9, 0.8, 7.5, &r), &r, "F_v with g3 < 1");
}

static void
test_qlaws(void)
{
  gn_result r;
  gn_jam_qcoef q = { 0.1, 0.2, 10 };
  /* Eq. 18 by hand: at nu = nuc -> Qmax + Qv; at nu/nuc - 1 = 0.1 ->
   * Qmax + Qv e^-1 */
  check_result(gn_jam_qlaw_e(&q, 0.6, 0.6, &r), &r, 0.3, 8 * EPS,
               "Eq. 18 at nuc is Q_c = Q_max + Q_v");
  check_result(gn_jam_qlaw_e(&q, 0.66, 0.6, &r), &r, 0.1 + 0.2 * exp(-1.0),
               1e-14, "Eq. 18 one decay length above nuc");
  check_edom(gn_jam_qlaw_e(&q, 0.59, 0.6, &r), &r, "Eq. 18 below jamming");
  /* Eq. 19 by hand: s_dev^max at nuc: -1 + 1.7 nuc + 0.11 */
  double nuc = 0.6587;
  check_result(gn_jam_eq19_e(GN_JAM_QPARAM_SDEV_MAX, nuc, nuc, &r), &r,
               -1 + 1.7 * nuc + 0.11, 1e-14, "Eq. 19 s_dev^max at nuc");
  check_result(gn_jam_eq19_e(GN_JAM_QPARAM_FDEV_MAX, nuc * 1.1, nuc, &r), &r,
               (-0.9 + 1.6 * nuc) * exp(-0.48), 1e-13,
               "Eq. 19 F_dev^max at 1.1 nuc (alpha = 4.8)");
  check_result(gn_jam_eq19_e(GN_JAM_QPARAM_BETA_S, nuc * 1.05, nuc, &r), &r,
               31 + 116 * exp(-1.1), 1e-13, "Eq. 19 beta_s (Table 3)");
  check_result(gn_jam_eq19_e(GN_JAM_QPARAM_BETA_F, nuc * 1.05, nuc, &r), &r,
               72 * exp(-0.3), 1e-13, "Eq. 19 beta_F (Table 3)");
  tap_ok(gn_jam_eq19_e(GN_JAM_QPARAM_BETA_F, 0.7, 1.5, &r) == GN_EDOM,
         "Eq. 19 with nuc > 1 gives GN_EDOM");
  /* Eq. 19's linear laws against Table 3's w-dependent columns (nuc from
   * Table 3): s_dev^max's Q_max within 8.5e-3, F_dev^max's Q_v only within
   * 2.9e-2 (both largest at w = 3.5: Q_max 0.1303 printed, 0.1218 from the
   * law; Q_v 0.1830 printed, 0.1558 from the law). */
  static const double t3_nuc[11]
      = { 0.6389, 0.6427, 0.6444, 0.6500, 0.6557, 0.6587,
          0.6599, 0.6609, 0.6614, 0.6620, 0.6634 };
  static const double t3_sq[11]
      = { 0.0888, 0.0935, 0.0976, 0.1106, 0.1164, 0.1226,
          0.1303, 0.1292, 0.1278, 0.1279, 0.1273 };
  static const double t3_fq[11]
      = { 0.1308, 0.1386, 0.1491, 0.1684, 0.1741, 0.1789,
          0.1830, 0.1810, 0.1777, 0.1782, 0.1751 };
  double ds = 0, df = 0;
  for (int i = 0; i < 11; i++) {
    gn_jam_qcoef a, b;
    gn_jam_eq19_coef(GN_JAM_QPARAM_SDEV_MAX, t3_nuc[i], &a);
    gn_jam_eq19_coef(GN_JAM_QPARAM_FDEV_MAX, t3_nuc[i], &b);
    ds = fmax(ds, fabs(a.Qmax - t3_sq[i]));
    df = fmax(df, fabs(b.Qv - t3_fq[i]));
  }
  tap_diag("Eq. 19 vs Table 3: max |Q_max - (-1 + 1.7 nuc)| = %.4f, "
           "max |Q_v - (-0.9 + 1.6 nuc)| = %.4f",
           ds, df);
  tap_ok(ds < 9e-3, "Eq. 19 Q_max(nuc) of s_dev^max within 9e-3 of Table 3");
  tap_ok(df < 3e-2 && df > 1e-2,
         "Eq. 19 Q_v(nuc) of F_dev^max within 3e-2 of Table 3 (a rough law)");

  /* Eqs. 16, 17 by hand */
  check_result(gn_jam_evolution_e(0.12, 0.01, 20, 0, &r), &r, 0.01, 8 * EPS,
               "Eq. 16 at eps_dev = 0 is s_dev^0");
  check_result(gn_jam_evolution_e(0.12, 0.01, 20, log(2.0) / 20, &r), &r,
               0.12 - 0.11 / 2, 1e-14, "Eq. 16 at beta eps = ln 2");
  check_result(gn_jam_evolution_e(0.12, 0.01, 20, 100, &r), &r, 0.12, 8 * EPS,
               "Eq. 16 saturates at s_dev^max");
  check_edom(gn_jam_evolution_e(0.12, 0.01, 20, -0.1, &r), &r,
             "Eq. 16 at eps_dev < 0");
  check_edom(gn_jam_evolution_e(0.12, 0.01, -1, 0.1, &r), &r,
             "Eq. 16 with beta < 0");
  gn_jam_qparam p;
  tap_ok(gn_jam_qparam_parse("fdevmax", &p) == GN_OK
             && p == GN_JAM_QPARAM_FDEV_MAX
             && gn_jam_qparam_parse("x", &p) == GN_EINVAL,
         "parameter names parse");
}

static void
test_load(void)
{
  gn_jam_state s;
  gn_errctx e;
  char note[512];
  gn_errctx_clear(&e);
  int st = gn_jam_state_load(DATADIR, "kumar2014:iso", 2.0, 0, &s, note,
                             sizeof note, &e);
  /* kumar-2014 Table A1, ISO w = 2.0 as printed */
  tap_ok(st == GN_OK && s.nuc == 0.6577 && s.p0 == 0.0428 && s.gamma_p == 0.1299
             && s.C1 == 8.8795 && s.phi_c == 0.0650 && s.phi_v == 28.6337
             && s.C0 == 6 && s.alpha == 0.6,
         "kumar2014:iso at w = 2 is Table A1's row");
  tap_ok(strstr(note, "Table A1") && !strstr(note, "interpolated"),
         "its note names the table, no interpolation");
  /* every nuc of the shipped Table A1 files equals the paper's */
  int ok = 1;
  for (int m = 0; m < 3; m++)
    for (int i = 0; i < 11; i++) {
      char spec[32];
      snprintf(spec, sizeof spec, "kumar2014:%s",
               gn_jam_mode_name((gn_jam_mode)m));
      ok &= gn_jam_state_load(DATADIR, spec, A1_w[i], 0, &s, NULL, 0, &e)
                == GN_OK
            && s.nuc == A1_nuc[m][i];
    }
  tap_ok(ok, "shipped Table A1 files hold the paper's nuc columns");
  st = gn_jam_state_load(DATADIR, "kumar2014:dev", 2.2, 0, &s, note,
                         sizeof note, &e);
  tap_ok(st == GN_EINVAL && strstr(e.msg, "not a row"),
         "w = 2.2 without interpolation is refused: %s", e.msg);
  st = gn_jam_state_load(DATADIR, "kumar2014:dev", 2.2, 1, &s, note,
                         sizeof note, &e);
  /* by hand: DEV rows 2.0 (0.6500) and 2.5 (0.6557), theta = 0.4 */
  tap_ok(st == GN_OK && fabs(s.nuc - (0.6500 + 0.4 * 0.0057)) < 1e-15
             && strstr(note, "interpolated"),
         "w = 2.2 interpolated between rows 2 and 2.5, and says so");
  st = gn_jam_state_load(DATADIR, "kumar2014:dev", 11, 1, &s, note, sizeof note,
                         &e);
  tap_ok(st == GN_EINVAL, "w = 11 outside Table A1 even when interpolating");
  st = gn_jam_state_load(DATADIR, "imole2013:d2", NAN, 0, &s, note, sizeof note,
                         &e);
  /* luding slides, Table of Parameters, D2 row */
  tap_ok(st == GN_OK && s.C1 == 7.9219 && s.alpha == 0.5769 && s.nuc_c == 0.6601
             && s.phi_c == 0.1363 && s.phi_v == 15.0010 && s.p0 == 0.03886
             && s.gamma_p == 0.03219 && s.nuc == 0.6581,
         "imole2013:d2 is the slides' D2 row");
  st = gn_jam_state_load(DATADIR, "kumar2014:foo", 2, 0, &s, NULL, 0, &e);
  tap_ok(st == GN_EINVAL, "unknown set name refused");
  st = gn_jam_state_load("/nonexistent", "kumar2014:iso", 2, 0, &s, NULL, 0,
                         &e);
  tap_ok(st == GN_EIO, "missing data directory is an I/O error (%d)", st);

  gn_jam_qset q;
  st = gn_jam_qset_load(DATADIR, "kumar2014", 3.0, 0, &q, note, sizeof note,
                        &e);
  /* Table 3, w = 3 row */
  tap_ok(st == GN_OK && q.nuc == 0.6587
             && q.q[GN_JAM_QPARAM_SDEV_MAX].Qmax == 0.1226
             && q.q[GN_JAM_QPARAM_SDEV_MAX].Qv == 0.11
             && q.q[GN_JAM_QPARAM_SDEV_MAX].alpha == 12
             && q.q[GN_JAM_QPARAM_FDEV_MAX].Qv == 0.1789
             && q.q[GN_JAM_QPARAM_FDEV_MAX].alpha == 4.8
             && q.q[GN_JAM_QPARAM_BETA_S].Qmax == 31
             && q.q[GN_JAM_QPARAM_BETA_S].Qv == 116
             && q.q[GN_JAM_QPARAM_BETA_S].alpha == 22
             && q.q[GN_JAM_QPARAM_BETA_F].Qmax == 0
             && q.q[GN_JAM_QPARAM_BETA_F].Qv == 72
             && q.q[GN_JAM_QPARAM_BETA_F].alpha == 6,
         "qset kumar2014 at w = 3 is Table 3's row");
  st = gn_jam_qset_load(DATADIR, "kumar2014:eq19", 3.0, 0, &q, note,
                        sizeof note, &e);
  tap_ok(st == GN_OK && fabs(q.nuc - (0.6647 - 0.0266 * 7.0 / 27.0)) < 1e-15
             && fabs(q.q[GN_JAM_QPARAM_SDEV_MAX].Qmax - (-1 + 1.7 * q.nuc))
                    < 1e-15,
         "qset kumar2014:eq19 at w = 3 uses Eq. 11 DEV and Eq. 19");
  st = gn_jam_qset_load(DATADIR, "imole2013", NAN, 0, &q, note, sizeof note,
                        &e);
  tap_ok(st == GN_OK && q.q[GN_JAM_QPARAM_SDEV_MAX].Qmax == 0.1137
             && q.q[GN_JAM_QPARAM_BETA_S].alpha == 16.86
             && q.q[GN_JAM_QPARAM_FDEV_MAX].Qv == 0.1694
             && q.q[GN_JAM_QPARAM_BETA_F].Qv == 57.89 && isnan(q.nuc),
         "qset imole2013 is the slides' calibration");

  /* the shipped Table 2 file and the compiled-in values agree */
  {
    gn_table_reader *rd = NULL;
    char t2[4096];
    snprintf(t2, sizeof t2, "%s/kumar2014-table2.tsv", gn_datadir());
    int good = gn_table_reader_open(&rd, t2, NULL, &e) == GN_OK;
    long cm = good ? gn_table_reader_find(rd, "mode") : -1;
    long c0 = good ? gn_table_reader_find(rd, "nuc0") : -1;
    long ci = good ? gn_table_reader_find(rd, "nuc_inf") : -1;
    double row[8];
    int rows = 0;
    good &= cm >= 0 && c0 >= 0 && ci >= 0;
    while (good && gn_table_reader_next(rd, row, &e) == GN_OK) {
      double a, b;
      good &= gn_jam_table2((gn_jam_mode)(row[cm] - 1), &a, &b) == GN_OK
              && a == row[c0] && b == row[ci];
      rows++;
    }
    if (rd)
      gn_table_reader_close(&rd);
    tap_ok(good && rows == 4,
           "kumar2014-table2.tsv equals gn_jam_table2 (4 modes)");
  }
}

/* ---- Wyart-Cates (ramola-slides) ------------------------------------------
 */

/* Closed forms of the DST boundary derived by hand from Eq. 3 with the
 * flow curve gdot = sigma (phi_J - phi)^2/(mu lambda):
 *   d gdot/d sigma = 0  <=>  phi = phi0 - (phi0 - phim) [f + 2 sigma f'].
 * f = exp(-s_star/sigma), x = s_star/sigma: e^-x (1 + 2x) = r, r =
 * (phi0-phi)/(phi0-phim)
 *   => x = -W_k(-r/(2 sqrt e)) - 1/2  (both real branches for r < 2/sqrt e).
 * f = 1 - exp(-sigma/s_star), y = sigma/s_star: 1 + (2y - 1) e^-y = r
 *   => y = 1/2 - W_k((1 - r) sqrt(e)/2).
 * Lambert W from GSL (gsl_sf_lambert_W0/Wm1): a method independent of the
 * scan + Brent on d ln gdot/d ln sigma in wc.c. */
static void
test_wc(void)
{
  gn_wc_params p;
  gn_wc_params_init(&p);
  p.phi0 = 0.64;
  p.phim = 0.58;
  p.sigma_star = 2.0;
  p.lambda = 0.5;
  p.mu = 0.4;
  tap_ok(gn_wc_params_check(&p) == GN_OK, "WC parameters valid");
  double f, df, v;
  /* f(s_star) = e^-1, f'(s_star) = e^-1/s_star (exp-inverse form) */
  tap_ok(gn_wc_fraction(&p, 2.0, &f, &df) == GN_OK
             && fabs(f - exp(-1.0)) < 4 * EPS
             && fabs(df - exp(-1.0) / 2) < 4 * EPS,
         "f = exp(-s_star/sigma) and f' at sigma = s_star");
  tap_ok(gn_wc_fraction(&p, 0.0, &f, &df) == GN_EDOM,
         "f at sigma = 0: GN_EDOM");
  /* Eq. 8 at f = e^-1 */
  tap_ok(gn_wc_phij(&p, 2.0, &v) == GN_OK
             && fabs(v - (0.58 * exp(-1.0) + 0.64 * (1 - exp(-1.0)))) < 4 * EPS,
         "Eq. 8 phi_J = phim f + phi0 (1 - f)");
  /* Eq. 7 and eta by hand at phi = 0.5, sigma = s_star: g = phi_J - phi */
  double g = 0.64 - 0.06 * exp(-1.0) - 0.5, P, gd, dgd, eta;
  tap_ok(gn_wc_pressure(&p, 0.5, 3.0, 2.0, &P) == GN_OK
             && fabs(P - 0.5 * 3.0 / (g * g)) < 8 * EPS * P,
         "Eq. 7: P = lambda gdot (phi_J - phi)^-2");
  tap_ok(gn_wc_rate(&p, 0.5, 2.0, &gd, &dgd) == GN_OK
             && fabs(gd - 2.0 * g * g / 0.2) < 8 * EPS * gd,
         "flow curve gdot = sigma (phi_J - phi)^2/(mu lambda)");
  tap_ok(gn_wc_viscosity(&p, 0.5, 2.0, &eta) == GN_OK
             && fabs(eta - 2.0 / gd) < 8 * EPS * eta,
         "eta = sigma/gdot");
  /* d gdot/d sigma against a central difference (step 1e-5: error ~1e-10) */
  {
    double a, b, h = 1e-5;
    gn_wc_rate(&p, 0.5, 2.0 + h, &a, NULL);
    gn_wc_rate(&p, 0.5, 2.0 - h, &b, NULL);
    tap_ok(fabs(dgd - (a - b) / (2 * h)) < 1e-8 * fabs(dgd),
           "d gdot/d sigma matches a central difference");
  }
  tap_ok(gn_wc_rate(&p, 0.6, 1e6, &gd, NULL) == GN_EDOM,
         "phi = 0.6 > phi_J at large stress: shear jammed, GN_EDOM");
  tap_ok(gn_wc_rate(&p, 0.65, 1e-3, &gd, NULL) == GN_EDOM,
         "phi > phi0: jammed at every stress");

  /* DST boundary, exp-inverse form: r in (1, 2/sqrt e): two stresses */
  double roots[8];
  size_t n;
  double phis[3] = { 0.575, 0.57, 0.5690 };
  for (int k = 0; k < 3; k++) {
    double r = (p.phi0 - phis[k]) / (p.phi0 - p.phim);
    double z = -r / (2 * sqrt(M_E));
    double x0 = -gsl_sf_lambert_W0(z) - 0.5, x1 = -gsl_sf_lambert_Wm1(z) - 0.5;
    double s_hi = p.sigma_star / x0, s_lo = p.sigma_star / x1;
    int st = gn_wc_dst_stresses(&p, phis[k], 1e-6, 1e6, 400, roots, 8, &n);
    tap_ok(st == GN_OK && n == 2, "DST at phi = %.4f: two stresses (n = %zu)",
           phis[k], n);
    if (n == 2) {
      tap_near(roots[0], s_lo, 1e-12, 0, "lower DST stress vs Lambert W_-1");
      tap_near(roots[1], s_hi, 1e-12, 0, "upper DST stress vs Lambert W_0");
      double ph;
      gn_wc_dst_phi(&p, roots[0], &ph);
      tap_near(ph, phis[k], 1e-13, 0, "closed form phi_DST(sigma) at the root");
    }
  }
  /* onset: phi_min = phi0 - (phi0 - phim) 2/sqrt(e); below it no DST */
  double phimin = p.phi0 - (p.phi0 - p.phim) * 2 / sqrt(M_E);
  gn_wc_dst_stresses(&p, phimin - 1e-4, 1e-6, 1e6, 400, roots, 8, &n);
  tap_ok(n == 0, "no DST below the onset phi = %.6f", phimin);
  /* just above the onset the two DST stresses nearly merge (a double root
   * of d ln gdot/d ln sigma): a 50-point scan sees no sign change, the
   * minimisation finds the dip; roots vs Lambert W (conditioning of a
   * near-double root: ~eps/sqrt(distance), hence 1e-9) */
  {
    double ph = phimin + 1e-9 * (p.phim - phimin);
    double r = (p.phi0 - ph) / (p.phi0 - p.phim), z = -r / (2 * sqrt(M_E));
    double s_lo = p.sigma_star / (-gsl_sf_lambert_Wm1(z) - 0.5);
    double s_hi = p.sigma_star / (-gsl_sf_lambert_W0(z) - 0.5);
    int st = gn_wc_dst_stresses(&p, ph, 1e-6, 1e6, 50, roots, 8, &n);
    tap_ok(st == GN_OK && n == 2,
           "1e-9 above the onset, 50-point scan: both DST stresses (n = %zu)",
           n);
    if (n == 2) {
      tap_near(roots[0], s_lo, 1e-9, 0, "near-onset lower stress vs Lambert W");
      tap_near(roots[1], s_hi, 1e-9, 0, "near-onset upper stress vs Lambert W");
    }
  }
  /* phim < phi < phi0: r < 1, one DST stress (x from W_0 ... here the
   * root with x > 1/2 is W_-1) and then shear jamming */
  {
    double ph = 0.60, r = (p.phi0 - ph) / (p.phi0 - p.phim);
    double x1 = -gsl_sf_lambert_Wm1(-r / (2 * sqrt(M_E))) - 0.5;
    int st = gn_wc_dst_stresses(&p, ph, 1e-6, 1e6, 400, roots, 8, &n);
    tap_ok(st == GN_OK && n == 1, "DST at phi = 0.60 > phim: one stress");
    if (n == 1)
      tap_near(roots[0], p.sigma_star / x1, 1e-12, 0,
               "DST stress at phi = 0.60 vs Lambert W_-1");
    double sj;
    st = gn_wc_jamming_stress(&p, ph, &sj);
    /* f(sigma_SJ) = r -> sigma_SJ = s_star/(-ln r) */
    tap_ok(st == GN_OK, "shear-jamming stress found");
    tap_near(sj, p.sigma_star / -log(r), 1e-13, 0,
             "shear-jamming line sigma = s_star/(-ln r) (exp-inverse form)");
    tap_ok(n == 1 && roots[0] < sj, "DST precedes shear jamming");
  }
  tap_ok(gn_wc_jamming_stress(&p, 0.57, &v) == GN_EDOM,
         "no shear jamming below phim");

  /* S-shaped flow curve at phi = 0.57: between the two DST stresses the
   * curve turns back; a rate between the turning rates has three stresses */
  {
    gn_wc_dst_stresses(&p, 0.57, 1e-6, 1e6, 400, roots, 8, &n);
    double ga, gb;
    gn_wc_rate(&p, 0.57, roots[0], &ga, NULL); /* local max of gdot */
    gn_wc_rate(&p, 0.57, roots[1], &gb, NULL); /* local min */
    tap_ok(ga > gb, "S-shape: gdot at the lower DST stress exceeds the upper");
    double gt = sqrt(ga * gb), sr[4];
    size_t m;
    int st = gn_wc_stress_roots(&p, 0.57, gt, 1e-6, 1e6, 400, sr, 4, &m);
    tap_ok(st == GN_OK && m == 3, "three stresses on the S-curve (m = %zu)", m);
    int good = m == 3;
    for (size_t k = 0; k < m; k++) {
      double gk;
      gn_wc_rate(&p, 0.57, sr[k], &gk, NULL);
      good &= fabs(gk - gt) < 1e-12 * gt;
    }
    tap_ok(good && sr[0] < roots[0] && roots[0] < sr[1] && sr[1] < roots[1]
               && roots[1] < sr[2],
           "each root has gdot(sigma) = target, interleaved with the DST "
           "stresses");
    st = gn_wc_stress_roots(&p, 0.55, 1.0, 1e-6, 1e6, 400, sr, 4, &m);
    tap_ok(st == GN_OK && m == 1,
           "monotonic flow curve below onset: one stress");
  }
  /* the other f: 1 - exp(-sigma/s_star) */
  {
    gn_wc_params q = p;
    q.fform = GN_WC_FFORM_ONE_EXP;
    double ph = 0.57, r = (q.phi0 - ph) / (q.phi0 - q.phim);
    /* r = 7/6 > 1: both branches of W at (1 - r) sqrt(e)/2 < 0 */
    double z = (1 - r) * sqrt(M_E) / 2;
    double y0 = 0.5 - gsl_sf_lambert_W0(z), y1 = 0.5 - gsl_sf_lambert_Wm1(z);
    int st = gn_wc_dst_stresses(&q, ph, 1e-6, 1e6, 400, roots, 8, &n);
    tap_ok(st == GN_OK && n == 2, "1 - exp form: two DST stresses at 0.57");
    if (n == 2) {
      tap_near(roots[0], q.sigma_star * y0, 1e-12, 0, "lower vs Lambert W_0");
      tap_near(roots[1], q.sigma_star * y1, 1e-12, 0, "upper vs Lambert W_-1");
    }
    double sj;
    st = gn_wc_jamming_stress(&q, 0.62, &sj);
    tap_near(sj, -q.sigma_star * log(1 - (q.phi0 - 0.62) / (q.phi0 - q.phim)),
             1e-13, 0, "shear-jamming line, 1 - exp form: -s_star ln(1 - r)");
  }
  /* Eq. 2 */
  gn_result er;
  check_result(gn_wc_eta_mu_e(1.0, 0.5, 0.25, &er), &er, 8.0, 1e-14,
               "Eq. 2: eta = mu/(mu - mu_c)^2 = 8 at mu = 0.5, mu_c = 0.25");
  check_edom(gn_wc_eta_mu_e(1.0, 0.25, 0.285, &er), &er, "Eq. 2 at mu < mu_c");
  /* Eq. 4 follows from Eqs. 2, 3 with the secant viscosity: take
   * mu(sigma) = mu_c + A exp(-sigma/B), find d gdot/d sigma = 0 for
   * gdot = sigma (mu - mu_c)^2/mu by bisection on a central-difference
   * derivative (independent of gn_wc), then compare (sigma/mu)|mu'| with
   * (mu - mu_c)/(mu + mu_c). */
  {
    const double muc = 0.285, A = 0.5, B = 1.0;
#define MU(s) (muc + A * exp(-(s) / B))
#define GD(s) ((s) * (MU(s) - muc) * (MU(s) - muc) / MU(s))
    double lo = 0.01, hi = 20, h = 1e-6;
    for (int it = 0; it < 200; it++) {
      double mid = 0.5 * (lo + hi);
      double d = (GD(mid + h) - GD(mid - h)) / (2 * h);
      if (d > 0)
        lo = mid;
      else
        hi = mid;
    }
    double s = 0.5 * (lo + hi), mu = MU(s), dmu = -A * exp(-s / B) / B;
    double rhs;
    gn_wc_dst_mu_rhs(mu, muc, &rhs);
    tap_near(s / mu * fabs(dmu), rhs, 1e-7, 0,
             "Eq. 4 holds at d gdot/d sigma = 0 (secant viscosity)");
#undef MU
#undef GD
  }
}

int
main(void)
{
  gsl_set_error_handler_off();
  test_nuc();
  test_state();
  test_qlaws();
  test_load();
  test_wc();
  return tap_done();
}
