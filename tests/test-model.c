/* test-model.c -- gn_model: the anisotropy model of kumar-2014 Eq. 15 and
 * its reduced form (Eqs. 16, 17) along strain paths, with CVODE and in
 * closed form.
 *
 * References (independent of lib/model):
 *  - Eq. 16/17 in closed form through gn_jam_evolution_e (gn_jam's own
 *    evaluation of the paper's formula) with the parameters from
 *    gn_jam_qlaw_e, and the reversed branch written out here
 *    (s = -s^max + (s_r + s^max) exp(-beta |eps - eps_r|));
 *  - the isotropic path: d P = B d eps_v with B = nu dp/dnu integrates to
 *    the pressure law itself, p(nu) of gn_jam_pressure_law_e;
 *  - the full model with alpha0 = 0 on a constant-volume path is Eq. 16
 *    (G^oct is derived for that, gn_model.h).
 * CVODE is asked for rtol 1e-12 or 1e-13 where it is held to 1e-10 (the
 * global error is a few times the local tolerance). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_jam.h>
#include <granum/gn_model.h>
#include "tap.h"

#define DATADIR NULL /* gn_datadir(): GRANUM_DATADIR, set by make check */
#define NMAX 4001

static gn_model_params P;
static double qv[4]; /* the Eq. 18 laws at NU0 */
#define NU0 0.72
#define W 1.5

static void
material(void)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_model_params_init(&P);
  int s1
      = gn_jam_state_load(DATADIR, "kumar2014:dev", W, 0, &P.st, NULL, 0, &e);
  int s2 = gn_jam_qset_load(DATADIR, "kumar2014", W, 0, &P.q, NULL, 0, &e);
  tap_ok(s1 == GN_OK && s2 == GN_OK, "parameter sets kumar2014:dev and "
                                     "Table 3 at w = 1.5 load");
  for (int k = 0; k < 4; k++) {
    gn_result r;
    gn_jam_qlaw_e(&P.q.q[k], NU0, P.q.nuc, &r);
    qv[k] = r.val;
  }
}

/* a TABLE path with nodes at t = 0, 1, 2, ... */
static double pt_t[16], pt_v[16], pt_d[16];
static gn_model_path
table_path(size_t n, const double *ev, const double *ed)
{
  gn_model_path p;
  memset(&p, 0, sizeof p);
  p.kind = GN_MODEL_PATH_KIND_TABLE;
  p.n = n;
  for (size_t i = 0; i < n; i++) {
    pt_t[i] = (double)i;
    pt_v[i] = ev[i];
    pt_d[i] = ed[i];
  }
  p.t = pt_t;
  p.eps_v = pt_v;
  p.eps_dev = pt_d;
  p.dir[0] = p.dir[1] = p.dir[2] = NAN;
  return p;
}

static double tout[NMAX];
static gn_model_point out[NMAX];

static void
grid(double t0, double t1, size_t n)
{
  for (size_t k = 0; k < n; k++)
    tout[k] = t0 + (t1 - t0) * (double)k / (double)(n - 1);
  tout[n - 1] = t1;
}

static int
run(const gn_model_opts *o, const gn_model_init *in, const gn_model_path *p,
    size_t n, gn_model_stats *s, gn_errctx *e)
{
  gn_errctx_clear(e);
  return gn_model_run(&P, o, in, p, n, tout, out, s, e);
}

/* Eq. 16 along a D2 load (eps_dev 0 -> a) and unload (a -> 0): the loading
 * branch by gn_jam_evolution_e, the unloading one relaxing to -s^max */
static double
eq16_loadunload(double Qmax, double Q0, double beta, double a, double ed,
                int unloading)
{
  if (!unloading)
    return gn_jam_evolution(Qmax, Q0, beta, ed);
  double sr = gn_jam_evolution(Qmax, Q0, beta, a);
  return -Qmax + (sr + Qmax) * exp(-beta * (a - ed));
}

static void
test_reduced_d2(void)
{
  /* D2 to eps_dev = 0.3 and back, at constant volume */
  double ev[3] = { 0, 0, 0 }, ed[3] = { 0, 0.3, 0 };
  gn_model_path p = table_path(3, ev, ed);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = NU0;
  in.sdev0 = 0.02;
  in.fdev0 = 0.01;
  size_t n = 1001;
  grid(0, 2, n);
  for (int lmm = 0; lmm < 2; lmm++) {
    gn_model_opts o;
    gn_model_opts_init(&o);
    o.kind = GN_MODEL_KIND_REDUCED;
    o.method = GN_MODEL_METHOD_CVODE;
    o.lmm = (gn_model_lmm)lmm;
    o.rtol = 1e-13;
    o.atol = 1e-14;
    gn_model_stats s;
    gn_errctx e;
    int st = run(&o, &in, &p, n, &s, &e);
    double es = 0, ef = 0;
    for (size_t k = 0; k < n; k++) {
      int un = out[k].t > 1;
      double rs
          = eq16_loadunload(qv[0], in.sdev0, qv[1], 0.3, out[k].eps_dev, un);
      double rf
          = eq16_loadunload(qv[2], in.fdev0, qv[3], 0.3, out[k].eps_dev, un);
      double ds = fabs(out[k].s_dev - rs), df = fabs(out[k].F_dev - rf);
      es = ds > es || isnan(ds) ? ds : es;
      ef = df > ef || isnan(df) ? df : ef;
    }
    tap_ok(st == GN_OK && s.used == GN_MODEL_METHOD_CVODE && es <= 1e-10
               && ef <= 1e-10,
           "reduced model, D2 load/unload, CVODE %s: s_dev, F_dev = Eq. 16, "
           "17 to 1e-10 (max err %.2g, %.2g; %ld steps)",
           lmm ? "Adams" : "BDF", es, ef, s.steps);
    if (st != GN_OK)
      tap_diag("%s", e.msg);
  }
  /* the closed form of the library */
  gn_model_opts o;
  gn_model_opts_init(&o);
  o.kind = GN_MODEL_KIND_REDUCED;
  gn_model_stats s;
  gn_errctx e;
  int st = run(&o, &in, &p, n, &s, &e);
  double es = 0;
  for (size_t k = 0; k < n; k++) {
    double rs = eq16_loadunload(qv[0], in.sdev0, qv[1], 0.3, out[k].eps_dev,
                                out[k].t > 1);
    double ds = fabs(out[k].s_dev - rs);
    es = ds > es || isnan(ds) ? ds : es;
  }
  tap_ok(st == GN_OK && s.used == GN_MODEL_METHOD_CLOSED && es <= 1e-15,
         "reduced model, D2, method auto: the closed form (max err %.2g)", es);
  /* P of the reduced model is the isotropic law at nu0 */
  gn_result pr;
  gn_jam_pressure_law_e(&P.st, NU0, &pr);
  tap_near(out[n - 1].P, pr.val, 1e-15, 0, "reduced model: P = p(nu0)");
  tap_near(out[500].sdev_stress, out[500].s_dev * pr.val, 1e-15, 0,
           "reduced model: sigma_dev = s_dev P");
  /* full model with A = 0: Eq. 16 too */
  gn_model_params keep = P;
  P.alpha0 = 0;
  gn_model_opts_init(&o);
  o.rtol = 1e-12;
  o.atol = 1e-14;
  st = run(&o, &in, &p, n, &s, &e);
  P = keep;
  es = 0;
  for (size_t k = 0; k < n; k++) {
    double rs = eq16_loadunload(qv[0], in.sdev0, qv[1], 0.3, out[k].eps_dev,
                                out[k].t > 1);
    double ds = fabs(out[k].s_dev - rs);
    es = ds > es || isnan(ds) ? ds : es;
  }
  tap_ok(st == GN_OK && es <= 1e-10 && out[n - 1].P == out[0].P,
         "full model, alpha0 = 0, D2: Eq. 16 to 1e-10, P constant (max err "
         "%.2g)",
         es);
}

static void
test_cyclic(void)
{
  gn_model_path p;
  memset(&p, 0, sizeof p);
  p.kind = GN_MODEL_PATH_KIND_SINE;
  p.amp_dev = 0.05;
  p.period = 1;
  p.t_end = 3;
  p.dir[0] = p.dir[1] = p.dir[2] = NAN;
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = NU0;
  size_t n = 601;
  grid(0, 3, n);
  gn_model_opts o;
  gn_model_opts_init(&o);
  o.kind = GN_MODEL_KIND_REDUCED;
  gn_model_stats sc, sv;
  gn_errctx e;
  int st1 = run(&o, &in, &p, n, &sc, &e);
  static gn_model_point ref[NMAX];
  memcpy(ref, out, n * sizeof *out);
  o.method = GN_MODEL_METHOD_CVODE;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  int st2 = run(&o, &in, &p, n, &sv, &e);
  double es = 0;
  for (size_t k = 0; k < n; k++) {
    double d = fabs(out[k].s_dev - ref[k].s_dev);
    es = d > es || isnan(d) ? d : es;
  }
  tap_ok(st1 == GN_OK && st2 == GN_OK && sc.used == GN_MODEL_METHOD_CLOSED
             && es <= 1e-10 && sv.roots == 6,
         "cyclic pure shear, 3 cycles: CVODE with rootfinding at the 6 "
         "reversals = closed form to 1e-10 (err %.2g, roots %ld)",
         es, sv.roots);
  /* after a reversal s_dev heads to -s^max: the first minimum (t = 3/4) is
   * below zero by the closed form's own numbers */
  tap_ok(
      ref[150].s_dev < 0 && ref[150].direction == -1 && ref[0].direction == 1,
      "cyclic: s_dev negative at t = 3/4 (%.4g), direction -1", ref[150].s_dev);
  /* the full model on the same path: runs, reverses, stays finite */
  o.kind = GN_MODEL_KIND_FULL;
  o.rtol = 1e-8;
  int st3 = run(&o, &in, &p, n, &sv, &e);
  int fin = 1;
  for (size_t k = 0; k < n; k++)
    fin &= isfinite(out[k].P) && isfinite(out[k].s_dev) && out[k].P > 0;
  tap_ok(st3 == GN_OK && fin && sv.roots == 6,
         "cyclic, full model: finite, P > 0, 6 reversals found as roots");
}

static void
test_iso(void)
{
  /* isotropic compression from 0.70 to 0.78 and back: P = p(nu) */
  double a = log(0.78 / 0.70);
  double ev[3] = { 0, a, 0 }, ed[3] = { 0, 0, 0 };
  gn_model_path p = table_path(3, ev, ed);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = 0.70;
  size_t n = 401;
  grid(0, 2, n);
  for (int kind = 0; kind < 2; kind++) {
    gn_model_opts o;
    gn_model_opts_init(&o);
    o.kind = (gn_model_kind)kind;
    o.rtol = 1e-11;
    o.atol = 1e-14;
    gn_errctx e;
    int st = run(&o, &in, &p, n, NULL, &e);
    double err = 0;
    for (size_t k = 0; k < n; k++) {
      gn_result r;
      gn_jam_pressure_law_e(&P.st, out[k].nu, &r);
      double d = fabs(out[k].P - r.val) / r.val;
      err = d > err || isnan(d) ? d : err;
    }
    tap_ok(st == GN_OK && err <= 1e-9 && out[n - 1].s_dev == 0,
           "isotropic load/unload, %s model: P = p(nu) of Eq. 10 to 1e-9 "
           "(max rel err %.2g), s_dev = 0",
           kind ? "reduced" : "full", err);
  }
}

static void
test_full_departs(void)
{
  double ev[2] = { 0, 0 }, ed[2] = { 0, 0.3 };
  gn_model_path p = table_path(2, ev, ed);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = NU0;
  size_t n = 301;
  grid(0, 1, n);
  gn_model_opts o;
  gn_model_opts_init(&o);
  gn_errctx e;
  int st = run(&o, &in, &p, n, NULL, &e);
  double s16 = gn_jam_evolution(qv[0], 0, qv[1], 0.3);
  tap_ok(st == GN_OK && out[n - 1].P > out[0].P && out[n - 1].s_dev < s16
             && out[n - 1].s_dev > 0.5 * s16,
         "full model, D2: P grows by A S d eps_dev (%.4g -> %.4g), s_dev "
         "below Eq. 16 (%.6g < %.6g)",
         out[0].P, out[n - 1].P, out[n - 1].s_dev, s16);
  /* the two forms agree on a constant-volume path (they differ in the
   * factor of A d eps_v only, with G^oct derived) */
  static gn_model_point k14[NMAX];
  memcpy(k14, out, n * sizeof *out);
  o.form = GN_MODEL_FORM_LUDING;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_near(out[n - 1].s_dev, k14[n - 1].s_dev, 1e-7, 0,
           "D2: forms kumar2014 and luding agree (G^oct derived)");
  /* ... and not on the uniaxial path */
  double evu[2] = { 0, 0.1 }, edu[2] = { 0, 0.1 };
  p = table_path(2, evu, edu);
  o.form = GN_MODEL_FORM_KUMAR2014;
  run(&o, &in, &p, n, NULL, &e);
  double a = out[n - 1].sdev_stress;
  o.form = GN_MODEL_FORM_LUDING;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_OK && fabs(out[n - 1].sdev_stress - a) > 1e-6 * fabs(a),
         "uniaxial: the forms differ (sigma_dev %.6g vs %.6g)",
         out[n - 1].sdev_stress, a);
  /* uniaxial stress tensor: szz - sxx = sigma_dev, trace/3 = P */
  double d3[3];
  double dv, dd;
  gn_model_direction(GN_MODEL_DIRNAME_UNIAXIAL, &dv, &dd, d3);
  p.dir[0] = d3[0];
  p.dir[1] = d3[1];
  p.dir[2] = d3[2];
  st = run(&o, &in, &p, n, NULL, &e);
  const gn_model_point *q = &out[n - 1];
  tap_near(q->sigma[2] - q->sigma[0], q->sdev_stress, 1e-14, 1e-300,
           "uniaxial: szz - sxx = sigma_dev");
  tap_near((q->sigma[0] + q->sigma[1] + q->sigma[2]) / 3, q->P, 1e-14, 0,
           "uniaxial: (sxx + syy + szz)/3 = P");
}

static void
test_limits(void)
{
  /* S -> 0 and A -> A^max along a long D2 path */
  double ev[2] = { 0, 0 }, ed[2] = { 0, 2.0 };
  gn_model_path p = table_path(2, ev, ed);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = NU0;
  size_t n = 2001;
  grid(0, 1, n);
  gn_model_opts o;
  gn_model_opts_init(&o);
  gn_errctx e;
  int st = run(&o, &in, &p, n, NULL, &e);
  int okS = 1, okA = 1;
  for (size_t k = 0; k < n; k++) {
    okS &= out[k].S >= -1e-7 && out[k].S <= 1 && isfinite(out[k].S);
    okA &= out[k].A <= out[k].m.amax * (1 + 1e-7) && isfinite(out[k].A);
  }
  const gn_model_point *q = &out[n - 1];
  tap_ok(st == GN_OK && okS && fabs(q->S) < 1e-7,
         "S -> 0 on a long D2 path: 0 <= S <= 1 throughout, S = %.2g at the "
         "end",
         q->S);
  tap_ok(st == GN_OK && okA && fabs(q->A - q->m.amax) < 1e-7 * q->m.amax,
         "A -> A^max: A <= A^max throughout, |A/A^max - 1| = %.2g",
         fabs(q->A / q->m.amax - 1));
  /* starting beyond the limit state (s0 > s^max, S < 0) relaxes back */
  in.sdev0 = 2 * qv[0];
  gn_model_opts_init(&o);
  o.kind = GN_MODEL_KIND_REDUCED;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_near(out[n - 1].s_dev, qv[0], 1e-12, 0,
           "s_dev0 = 2 s^max (S < 0): relaxes to s^max");
}

static void
test_jamming(void)
{
  gn_model_init in;
  gn_model_init_init(&in);
  double nuc = P.st.nuc;
  gn_model_opts o;
  gn_model_opts_init(&o);
  gn_errctx e;
  /* below jamming: no stress, documented zeros */
  double ev[2] = { 0, 0 }, ed[2] = { 0, 0.2 };
  gn_model_path p = table_path(2, ev, ed);
  in.nu0 = nuc - 0.01;
  size_t n = 11;
  grid(0, 1, n);
  int st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_OK && out[n - 1].P == 0 && out[n - 1].s_dev == 0
             && out[n - 1].A == 0 && !out[n - 1].m.jammed
             && out[n - 1].m.B == 0,
         "nu < nuc on D2: P = s_dev = A = B = 0, not jammed");
  in.nu0 = nuc;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_OK && out[n - 1].P == 0 && !out[n - 1].m.jammed,
         "nu = nuc: not jammed, P = 0");
  in.nu0 = nuc - 0.01;
  in.P0 = 0.01;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_EDOM && strstr(e.msg, "not jammed") != NULL,
         "P0 > 0 below jamming: GN_EDOM (%s)", e.msg);
  in.P0 = NAN;
  /* isotropic from below nuc to 0.70, back to below: P = p(nu) beyond nuc,
   * 0 below it, the crossings found as roots */
  double a = log(0.70 / in.nu0);
  double ev2[3] = { 0, a, 0 }, ed2[3] = { 0, 0, 0 };
  p = table_path(3, ev2, ed2);
  n = 401;
  grid(0, 2, n);
  for (int kind = 0; kind < 2; kind++) {
    gn_model_stats s;
    o.kind = (gn_model_kind)kind;
    o.rtol = 1e-11;
    o.atol = 1e-14;
    st = run(&o, &in, &p, n, &s, &e);
    double err = 0;
    int zero = 1;
    for (size_t k = 0; k < n; k++) {
      if (out[k].nu <= nuc) {
        zero &= out[k].P == 0;
        continue;
      }
      gn_result r;
      gn_jam_pressure_law_e(&P.st, out[k].nu, &r);
      double d = fabs(out[k].P - r.val);
      err = d > err || isnan(d) ? d : err;
    }
    /* error relative to the largest pressure, p(0.70) */
    gn_result pm;
    gn_jam_pressure_law_e(&P.st, 0.70, &pm);
    err /= pm.val;
    tap_ok(st == GN_OK && zero && err < 1e-9 && s.roots == 2,
           "iso across nuc and back, %s model: P = 0 below, p(nu) above "
           "(err %.2g of p(0.70)), 2 roots (%ld)",
           kind ? "reduced" : "full", err, s.roots);
    if (st)
      tap_diag("%s", e.msg);
  }
  /* uniaxial across jamming: s_dev starts from 0 at nuc and grows */
  double b = log(0.72 / in.nu0);
  double ev3[2] = { 0, b }, ed3[2] = { 0, b };
  p = table_path(2, ev3, ed3);
  grid(0, 1, n);
  o.kind = GN_MODEL_KIND_FULL;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_OK && out[n - 1].s_dev > 0 && out[n - 1].P > 0
             && isfinite(out[n - 1].s_dev),
         "uniaxial across nuc: s_dev %.4g, P %.4g after jamming",
         out[n - 1].s_dev, out[n - 1].P);
}

static void
test_paths(void)
{
  gn_errctx e;
  /* a zero increment: the state is held */
  double ev[4] = { 0, 0, 0, 0 }, ed[4] = { 0, 0.1, 0.1, 0.2 };
  gn_model_path p = table_path(4, ev, ed);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = NU0;
  size_t n = 31;
  grid(0, 3, n);
  gn_model_opts o;
  gn_model_opts_init(&o);
  int st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_OK && out[10].s_dev == out[20].s_dev && out[10].P == out[20].P
             && out[25].s_dev > out[20].s_dev && out[20].direction == 1,
         "a zero strain increment holds the state, keeps the direction");
  /* non-monotonic time */
  double tt[3] = { 0, 2, 1 };
  p.n = 3;
  p.t = tt;
  gn_errctx_clear(&e);
  st = gn_model_path_check(&p, &e);
  tap_ok(st == GN_EINVAL && e.line == 3 && strstr(e.msg, "increasing"),
         "a non-monotonic path time: GN_EINVAL at point 3 (%s)", e.msg);
  double tt2[3] = { 0, 1, 1 };
  p.t = tt2;
  gn_errctx_clear(&e);
  st = gn_model_run(&P, &o, &in, &p, 0, tout, out, NULL, &e);
  tap_ok(st == GN_EINVAL && e.line == 3, "a repeated path time: GN_EINVAL");
  p.t = pt_t;
  p.n = 1;
  st = gn_model_path_check(&p, &e);
  tap_ok(st == GN_EINVAL, "a one-point path: GN_EINVAL");
}

static void
test_errors(void)
{
  double ev[2] = { 0, 0.05 }, ed[2] = { 0, 0.05 };
  gn_model_path p = table_path(2, ev, ed);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = NU0;
  size_t n = 11;
  grid(0, 1, n);
  gn_model_opts o;
  gn_model_opts_init(&o);
  gn_errctx e;
  o.method = GN_MODEL_METHOD_CLOSED;
  int st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_EINVAL, "closed form on the uniaxial path: GN_EINVAL");
  double ev2[2] = { 0, 0 };
  p = table_path(2, ev2, ed);
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_EINVAL, "closed form with the full model: GN_EINVAL");
  o.method = GN_MODEL_METHOD_CVODE;
  o.max_steps = 1;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_ESOLVER && strstr(e.msg, "CV_TOO_MUCH_WORK") != NULL,
         "CVODE failure mapped to GN_ESOLVER with its flag name (%s)", e.msg);
  gn_model_opts_init(&o);
  o.rtol = 0;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_EINVAL, "rtol = 0: GN_EINVAL");
  gn_model_opts_init(&o);
  o.rtol = NAN;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_EINVAL, "rtol = NaN: GN_EINVAL");
  gn_model_opts_init(&o);
  gn_model_params keep = P;
  P.st.p0 = NAN;
  st = run(&o, &in, &p, n, NULL, &e);
  P = keep;
  tap_ok(st == GN_EDOM, "a missing law parameter: GN_EDOM (%s)", e.msg);
  in.nu0 = NAN;
  st = run(&o, &in, &p, n, NULL, &e);
  tap_ok(st == GN_EINVAL, "nu0 = NaN: GN_EINVAL");
  in.nu0 = NU0;
  tout[3] = 5;
  st = gn_model_run(&P, &o, &in, &p, n, tout, out, NULL, &e);
  tap_ok(st == GN_EINVAL, "an output time outside the path: GN_EINVAL");
  gn_model_kind k;
  gn_model_form f;
  tap_ok(
      gn_model_kind_parse("reduced", &k) == GN_OK && k == GN_MODEL_KIND_REDUCED
          && gn_model_form_parse("LUDING", &f) == GN_OK
          && f == GN_MODEL_FORM_LUDING && gn_model_kind_parse("x", &k) != GN_OK,
      "names parse");
}

int
main(void)
{
  material();
  test_reduced_d2();
  test_cyclic();
  test_iso();
  test_full_departs();
  test_limits();
  test_jamming();
  test_paths();
  test_errors();
  return tap_done();
}
