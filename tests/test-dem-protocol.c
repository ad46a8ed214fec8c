/* test-dem-protocol.c -- the protocols' stage sequences (gn_dem.h,
 * "Protocols", lib/dem/protocol.c) against closed forms.
 *
 * References (independent of the code under test):
 *  - imole-2014 Eq. 1, z(t) = z_f + (z_0 - z_f)/2 (1 + cos 2 pi f t), whose
 *    largest strain rate the paper gives as pi f (z_0 - z_f)/z_0 (§II B 1):
 *    here checked by differentiating Eq. 1 numerically (a 20001-point
 *    central difference written in this file) over the stage, for the
 *    compression (half a period, D = T/2) and the uniaxial test (a whole
 *    period);
 *  - constant true strain rate: ln(L0/L1)/D = rate;
 *  - the particle volume kept: nu (L0/L1)^3 = the target;
 *  - the controlled stages' periods from the strain waves of gn_dem.h
 *    differentiated by hand: cos load-unload A (1 - cos 2 pi t/T)/2 has
 *    the largest rate pi A/T, linear 2A/T, load only pi A/(2T) and A/T,
 *    symmetric A sin 2 pi t/T 2 pi A/T and the triangle 4A/T, so that
 *    T = pi A/R, 2A/R, pi A/(2R), A/R, 2 pi A/R, 4A/R (A = 0.02, R = 0.05:
 *    the decimal values written below);
 *  - the directions of kumar-2014 §3.2-3.4: d2 (1, 0, -1), d3 (1/2, 1/2,
 *    -1), uniaxial (0, 0, -1);
 *  - simple shear (protocol shear): a leg's largest rate of gamma_xy =
 *    A t/D is A/D, of A (1 - cos pi t/D)/2 it is pi A/(2D) (by hand: D =
 *    0.4 and 0.6283185307179586 for A = 0.02, R = 0.05), 1, 2 or 4 legs a
 *    cycle; on a kernel the tilt xy reaches +-A L_y at a leg's end and
 *    returns to 0 after whole cycles, to round-off of the accumulated
 *    time (1e-14 here), the lengths untouched (exactly). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <granum/granum.h>

#include "tap.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Eq. 1 over a whole period T: z(t) */
static double
eq1(double z0, double zf, double T, double t)
{
  return zf + 0.5 * (z0 - zf) * (1 + cos(2 * M_PI * t / T));
}

/* max |dz/dt| / z0 over [0, tend] of Eq. 1 of period T, numerically */
static double
eq1_max_rate(double z0, double zf, double T, double tend)
{
  double m = 0, h = tend / 20000;
  for (int k = 1; k < 20000; k++) {
    double t = k * h;
    double r = fabs(eq1(z0, zf, T, t + h) - eq1(z0, zf, T, t - h)) / (2 * h);
    m = r > m ? r : m;
  }
  return m / z0;
}

/* tap_near with a printf-formatted name */
#define NEAR(got, ref, rel, ...)                                               \
  do {                                                                         \
    char nm_[200];                                                             \
    snprintf(nm_, sizeof nm_, __VA_ARGS__);                                    \
    tap_near((got), (ref), (rel), 0, nm_);                                     \
  } while (0)

static int
build(const gn_dem_protocol_opts *o, gn_dem_protocol_stage *st, int *n,
      gn_errctx *e)
{
  static const double L[3] = { 20, 21, 22 };
  return gn_dem_protocol_build(o, L, 0.3, 0.5, 0.01, st, n, e);
}

/* a kernel of 64 spheres of the default parameters, a gas at nu 0.3 (seed
 * as given), and its observables */
static int
small_gas(unsigned long seed, gn_dem **d, gn_dem_obs *ob, gn_errctx *e)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  gn_dem_gas g = { 64, 1, 1.2, NULL, 0.3, 0.1, seed };
  memset(ob, 0, sizeof *ob);
  int rc = gn_dem_create_gas(d, &p, &g, e);
  if (rc == GN_OK)
    gn_dem_observe(*d, ob);
  return rc;
}

/* the extreme tilts xy seen by a callback, and whether a length moved */
struct shear_track {
  double min, max;
  int lengths_moved;
  long calls;
};
static int
track_tilt(gn_dem *d, void *user)
{
  struct shear_track *t = user;
  gn_dem_obs ob;
  gn_dem_observe(d, &ob);
  static double L0[3];
  if (t->calls++ == 0)
    memcpy(L0, ob.L, sizeof L0);
  t->min = ob.tilt[0] < t->min ? ob.tilt[0] : t->min;
  t->max = ob.tilt[0] > t->max ? ob.tilt[0] : t->max;
  t->lengths_moved |= ob.L[0] != L0[0] || ob.L[1] != L0[1] || ob.L[2] != L0[2];
  return 0;
}

int
main(void)
{
  const double L[3] = { 20, 21, 22 }, nu = 0.3, tc = 0.5, dt = 0.01;
  gn_dem_protocol_opts o;
  gn_dem_protocol_stage st[GN_DEM_PROTOCOL_MAX_STAGES];
  int n = -1;
  gn_errctx e;
  gn_errctx_clear(&e);

  /* the defaults of the header */
  gn_dem_protocol_opts_init(&o);
  tap_ok(o.protocol == GN_DEM_PROTOCOL_ISO && o.nu == 0.7 && o.rate == 1e-3
             && o.compression == GN_DEM_COMPRESSION_COSINE && o.gas_time == 50
             && o.gas_steps == -1 && o.relax_time == 500 && o.strain == 0.05
             && isnan(o.period) && o.cycles == 1 && o.wave == GN_DEM_WAVE_COSINE
             && isnan(o.pressure) && o.servo_time == 2000 && o.wall_mass == 0
             && o.wall_damping == -1,
         "gn_dem_protocol_opts_init: the header's defaults");

  /* gas: gas_time t_c, or exactly gas_steps steps */
  o.protocol = GN_DEM_PROTOCOL_GAS;
  int rc = gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(rc == GN_OK && n == 1 && st[0].phase == GN_DEM_PHASE_GAS
             && !st[0].controlled && st[0].path.shape == GN_DEM_SHAPE_HOLD
             && st[0].path.duration == 50 * tc,
         "gas: one HOLD stage of 50 t_c = %g", n ? st[0].path.duration : 0);
  o.gas_steps = 300;
  gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(ceil(st[0].path.duration / dt) == 300
             && gn_dem_protocol_stage_duration(&st[0]) < 300 * dt,
         "gas --steps 300: ceil(duration/dt) = 300 steps");
  o.gas_steps = 0;
  gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(gn_dem_protocol_stage_duration(&st[0]) == 0,
         "gas, 0 steps: duration 0 (not run)");
  o.gas_steps = -1;

  /* iso, Eq. 1: L1 = L0 (nu/nu1)^(1/3), largest rate of Eq. 1 = rate */
  o.protocol = GN_DEM_PROTOCOL_ISO;
  o.nu = 0.6;
  o.rate = 0.05;
  rc = gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(rc == GN_OK && n == 3 && st[0].phase == GN_DEM_PHASE_GAS
             && st[1].phase == GN_DEM_PHASE_COMPRESS
             && st[2].phase == GN_DEM_PHASE_RELAX
             && st[1].path.shape == GN_DEM_SHAPE_COSINE
             && st[2].path.shape == GN_DEM_SHAPE_HOLD
             && st[2].path.duration == 500 * tc,
         "iso: gas, compress (Eq. 1), relax 500 t_c");
  double nu1 = nu * pow(L[0] / st[1].path.L1[0], 3);
  NEAR(nu1, 0.6, 1e-14, "iso: nu (L0/L1)^3 = the target 0.6");
  tap_ok(fabs(st[1].path.L1[1] / st[1].path.L1[0] - 21.0 / 20) < 1e-15
             && fabs(st[1].path.L1[2] / st[1].path.L1[0] - 22.0 / 20) < 1e-15,
         "iso: the shape of the box kept");
  /* the compression is half a period of Eq. 1: T = 2D */
  double D = st[1].path.duration;
  NEAR(eq1_max_rate(L[0], st[1].path.L1[0], 2 * D, D), 0.05, 1e-6,
       "iso: the largest |dL/dt|/L0 of Eq. 1 over D = %g is the rate", D);
  o.compression = GN_DEM_COMPRESSION_RATE;
  gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(st[1].path.shape == GN_DEM_SHAPE_RATE, "iso, rate: RATE shape");
  tap_near(log(L[2] / st[1].path.L1[2]) / st[1].path.duration, 0.05, 1e-14, 0,
           "iso, rate: ln(L0/L1)/D = the rate");
  o.compression = GN_DEM_COMPRESSION_COSINE;

  /* uniaxial: one period of Eq. 1 to Lz (1 - strain), the paper's largest
   * rate pi strain/T = rate (imole-2014 §II B 1) */
  o.protocol = GN_DEM_PROTOCOL_UNIAXIAL;
  o.strain = 0.02;
  rc = gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  double Lz1 = st[1].path.L1[2];
  tap_ok(rc == GN_OK && n == 4 && st[3].phase == GN_DEM_PHASE_UNIAXIAL
             && st[3].path.shape == GN_DEM_SHAPE_CYCLE
             && st[3].path.L1[0] == st[1].path.L1[0]
             && st[3].path.L1[1] == st[1].path.L1[1]
             && fabs(st[3].path.L1[2] - 0.98 * Lz1) < 1e-14 * Lz1,
         "uniaxial: gas, compress, relax, uniaxial CYCLE to 0.98 Lz");
  double T = st[3].path.duration;
  NEAR(T, M_PI * 0.02 / 0.05, 1e-15, "uniaxial: T = pi strain/rate");
  NEAR(eq1_max_rate(Lz1, st[3].path.L1[2], T, T), 0.05, 1e-6,
       "uniaxial: the largest |dLz/dt|/Lz0 of Eq. 1 is the rate");
  o.load_only = 1;
  gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(st[3].path.shape == GN_DEM_SHAPE_COSINE
             && fabs(st[3].path.duration - 0.5 * T) < 1e-15,
         "uniaxial --load-only: half a period (COSINE)");
  o.load_only = 0;
  o.period = 7;
  gn_dem_protocol_build(&o, L, nu, tc, dt, st, &n, &e);
  tap_ok(st[3].path.duration == 7, "uniaxial: a given period is kept");
  o.period = NAN;

  /* the controlled stages: direction, cycle and the period of rate R */
  static const struct {
    gn_dem_protocol p;
    gn_dem_wave w;
    int load_only;
    long cycles;
    gn_dem_phase phase;
    gn_dem_cycle cycle;
    double D[3], T; /* T from the waves, by hand, A = 0.02, R = 0.05 */
  } ctl[] = {
    { GN_DEM_PROTOCOL_D2,
      GN_DEM_WAVE_COSINE,
      0,
      1,
      GN_DEM_PHASE_DEVIATORIC,
      GN_DEM_CYCLE_LOAD_UNLOAD,
      { 1, 0, -1 },
      1.2566370614359172 },
    { GN_DEM_PROTOCOL_D2,
      GN_DEM_WAVE_LINEAR,
      0,
      3,
      GN_DEM_PHASE_DEVIATORIC,
      GN_DEM_CYCLE_LOAD_UNLOAD,
      { 1, 0, -1 },
      0.8 },
    { GN_DEM_PROTOCOL_D3,
      GN_DEM_WAVE_COSINE,
      1,
      1,
      GN_DEM_PHASE_DEVIATORIC,
      GN_DEM_CYCLE_LOAD,
      { 0.5, 0.5, -1 },
      0.6283185307179586 },
    { GN_DEM_PROTOCOL_D3,
      GN_DEM_WAVE_LINEAR,
      1,
      1,
      GN_DEM_PHASE_DEVIATORIC,
      GN_DEM_CYCLE_LOAD,
      { 0.5, 0.5, -1 },
      0.4 },
    { GN_DEM_PROTOCOL_CYCLIC,
      GN_DEM_WAVE_COSINE,
      0,
      2,
      GN_DEM_PHASE_CYCLIC,
      GN_DEM_CYCLE_SYMMETRIC,
      { 1, 0, -1 },
      2.5132741228718345 },
    { GN_DEM_PROTOCOL_CYCLIC,
      GN_DEM_WAVE_LINEAR,
      0,
      1,
      GN_DEM_PHASE_CYCLIC,
      GN_DEM_CYCLE_SYMMETRIC,
      { 1, 0, -1 },
      1.6 },
    { GN_DEM_PROTOCOL_TRIAXIAL,
      GN_DEM_WAVE_COSINE,
      0,
      1,
      GN_DEM_PHASE_TRIAXIAL,
      GN_DEM_CYCLE_LOAD_UNLOAD,
      { 0, 0, -1 },
      1.2566370614359172 },
  };
  for (size_t k = 0; k < sizeof ctl / sizeof ctl[0]; k++) {
    gn_dem_protocol_opts_init(&o);
    o.protocol = ctl[k].p;
    o.rate = 0.05;
    o.strain = 0.02;
    o.wave = ctl[k].w;
    o.load_only = ctl[k].load_only;
    o.cycles = ctl[k].cycles;
    rc = build(&o, st, &n, &e);
    const gn_dem_control *c = &st[3].control;
    int dir_ok = 1;
    for (int a = 0; a < 3; a++)
      dir_ok &= c->D[a] == ctl[k].D[a];
    tap_ok(
        rc == GN_OK && n == 4 && st[3].controlled && st[3].phase == ctl[k].phase
            && c->cycle == ctl[k].cycle && c->wave == ctl[k].w
            && c->amplitude == 0.02 && c->cycles == ctl[k].cycles && dir_ok,
        "%s, %s%s: stage %s, direction, cycle, amplitude",
        gn_dem_protocol_name(ctl[k].p), gn_dem_wave_name(ctl[k].w),
        ctl[k].load_only ? ", load only" : "", gn_dem_phase_name(st[3].phase));
    NEAR(c->period, ctl[k].T, 1e-15, "  period = %.17g", ctl[k].T);
    NEAR(gn_dem_protocol_stage_duration(&st[3]),
         (double)ctl[k].cycles * ctl[k].T, 1e-15, "  duration = %ld periods",
         ctl[k].cycles);
  }
  /* triaxial: x, y stress-controlled, the target set at the start (NaN
   * until then) or given */
  o.protocol = GN_DEM_PROTOCOL_TRIAXIAL;
  o.cycles = 1;
  o.wave = GN_DEM_WAVE_COSINE;
  o.load_only = 0;
  build(&o, st, &n, &e);
  tap_ok(st[3].control.axis[0] == GN_DEM_AXIS_STRESS
             && st[3].control.axis[1] == GN_DEM_AXIS_STRESS
             && st[3].control.axis[2] == GN_DEM_AXIS_STRAIN
             && isnan(st[3].control.target[0])
             && isnan(st[3].control.target[1]),
         "triaxial: x, y STRESS (target at the start), z STRAIN");
  o.pressure = 50;
  o.wall_mass = 3;
  o.wall_damping = 4;
  build(&o, st, &n, &e);
  tap_ok(st[3].control.target[0] == 50 && st[3].control.target[1] == 50
             && st[3].control.wall_mass == 3 && st[3].control.wall_damping == 4,
         "triaxial --pressure 50: the lateral targets and the servo's wall");
  /* pressure: three PRESSURE axes, one LOAD period of servo_time t_c */
  gn_dem_protocol_opts_init(&o);
  o.protocol = GN_DEM_PROTOCOL_PRESSURE;
  o.pressure = 100;
  o.servo_time = 40;
  rc = build(&o, st, &n, &e);
  tap_ok(rc == GN_OK && n == 4 && st[3].phase == GN_DEM_PHASE_PRESSURE
             && st[3].controlled && st[3].control.cycle == GN_DEM_CYCLE_LOAD
             && st[3].control.axis[0] == GN_DEM_AXIS_PRESSURE
             && st[3].control.axis[1] == GN_DEM_AXIS_PRESSURE
             && st[3].control.axis[2] == GN_DEM_AXIS_PRESSURE
             && st[3].control.pressure == 100
             && gn_dem_protocol_stage_duration(&st[3]) == 40 * tc,
         "pressure: three PRESSURE axes to 100 over 40 t_c");

  /* shear: iso, then legs of simple shear gamma_xy, RATE (linear) or
   * COSINE, of duration D from the largest rate, 1, 2 or 4 legs a cycle */
  static const struct {
    gn_dem_wave w;
    int load_only, symmetric;
    long cycles;
    gn_dem_shape shape;
    double D, legs; /* by hand, A = 0.02, R = 0.05 */
  } sh[] = {
    { GN_DEM_WAVE_LINEAR, 1, 0, 1, GN_DEM_SHAPE_RATE, 0.4, 1 },
    { GN_DEM_WAVE_COSINE, 0, 0, 3, GN_DEM_SHAPE_COSINE, 0.6283185307179586, 6 },
    { GN_DEM_WAVE_LINEAR, 0, 1, 2, GN_DEM_SHAPE_RATE, 0.4, 8 },
  };
  for (size_t k = 0; k < sizeof sh / sizeof sh[0]; k++) {
    gn_dem_protocol_opts_init(&o);
    o.protocol = GN_DEM_PROTOCOL_SHEAR;
    o.rate = 0.05;
    o.strain = 0.02;
    o.wave = sh[k].w;
    o.load_only = sh[k].load_only;
    o.symmetric = sh[k].symmetric;
    o.cycles = sh[k].cycles;
    rc = build(&o, st, &n, &e);
    tap_ok(rc == GN_OK && n == 4 && st[3].phase == GN_DEM_PHASE_SHEAR
               && !st[3].controlled && st[3].path.shape == sh[k].shape
               && st[3].shear[0] == 0.02 && st[3].shear[1] == 0
               && st[3].shear[2] == 0 && st[3].path.L1[0] == st[1].path.L1[0]
               && st[3].path.L1[1] == st[1].path.L1[1]
               && st[3].path.L1[2] == st[1].path.L1[2],
           "shear, %s%s%s: stage shear, gamma_xy legs in the relaxed box",
           gn_dem_wave_name(sh[k].w), sh[k].load_only ? ", load only" : "",
           sh[k].symmetric ? ", symmetric" : "");
    NEAR(st[3].path.duration, sh[k].D, 1e-15, "  a leg lasts %.17g", sh[k].D);
    NEAR(gn_dem_protocol_stage_duration(&st[3]), sh[k].legs * sh[k].D, 1e-15,
         "  the stage lasts %g legs", sh[k].legs);
  }
  o.period = 7;
  build(&o, st, &n, &e);
  tap_ok(st[3].path.duration == 7.0 / 4 && st[3].control.period == 7,
         "shear --symmetric --period 7: legs of T/4");
  /* the tilt limit xy <= L_x/2: A <= L_x/(2 L_y) = 20/42 of the box */
  o.period = NAN;
  o.strain = 0.47;
  rc = build(&o, st, &n, &e);
  o.strain = 0.48;
  int rs = build(&o, st, &n, &e);
  tap_ok(rc == GN_OK && rs == GN_EINVAL && n == 0
             && strstr(e.msg, "tilt limit") != NULL,
         "shear: strain 0.47 within L_x/(2 L_y) = 0.476, 0.48 refused (%s)",
         e.msg);
  gn_errctx_clear(&e);
  o.strain = 0.02;
  o.load_only = 1;
  rs = build(&o, st, &n, &e);
  tap_ok(rs == GN_EINVAL && strstr(e.msg, "exclude") != NULL,
         "shear: loading only and symmetric exclude each other");
  gn_errctx_clear(&e);

  /* a shear stage on a kernel: the tilt at +-A L_y at the legs' ends, 0
   * after two symmetric cycles, the lengths untouched */
  {
    gn_dem *d = NULL;
    gn_dem_obs ob;
    rc = small_gas(5, &d, &ob, &e);
    gn_dem_protocol_opts_init(&o);
    o.protocol = GN_DEM_PROTOCOL_SHEAR;
    o.symmetric = 1;
    o.cycles = 2;
    o.strain = 0.1;
    o.wave = GN_DEM_WAVE_LINEAR;
    o.period = 40 * ob.dt;
    gn_dem_protocol_build(&o, ob.L, ob.nu, 1, ob.dt, st, &n, &e);
    for (int a = 0; a < 3; a++) /* the stage alone, in the box as it is */
      st[3].path.L1[a] = ob.L[a];
    struct shear_track t = { 0, 0, 0, 0 };
    rs = gn_dem_protocol_run_stage(d, &st[3], 1, track_tilt, &t, &e);
    gn_dem_obs ob2;
    gn_dem_observe(d, &ob2);
    double AL = 0.1 * ob.L[1];
    tap_ok(rc == GN_OK && rs == GN_OK && fabs(t.max - AL) <= 1e-14 * AL
               && fabs(t.min + AL) <= 1e-14 * AL
               && fabs(ob2.tilt[0]) <= 1e-14 * AL && ob2.tilt[1] == 0
               && ob2.tilt[2] == 0 && ob2.L[0] == ob.L[0] && ob2.L[1] == ob.L[1]
               && ob2.L[2] == ob.L[2] && t.lengths_moved == 0,
           "shear stage on a kernel: xy from %.17g to %.17g (+-A L_y = %.17g), "
           "0 after 2 cycles (%g), lengths kept",
           t.min, t.max, AL, ob2.tilt[0]);
    tap_ok(ob2.step - ob.step == 80 && t.calls == 80,
           "shear stage: 8 legs of 10 steps (%ld)", ob2.step - ob.step);
    gn_dem_free(&d);
  }

  /* gn_dem_protocol_begin on a kernel: the NaN targets become its p */
  {
    gn_dem *d = NULL;
    gn_dem_obs ob;
    rc = small_gas(3, &d, &ob, &e);
    gn_dem_protocol_opts_init(&o);
    o.protocol = GN_DEM_PROTOCOL_TRIAXIAL;
    gn_dem_protocol_build(&o, ob.L, ob.nu, 1, ob.dt, st, &n, &e);
    int rb = gn_dem_protocol_begin(d, &st[3]);
    tap_ok(rc == GN_OK && rb == GN_OK && ob.p > 0
               && st[3].control.target[0] == ob.p
               && st[3].control.target[1] == ob.p,
           "gn_dem_protocol_begin: the triaxial targets = the gas's p %g",
           ob.p);
    /* a stage of duration 0 is not run */
    gn_dem_protocol_stage z = st[0];
    z.path.duration = 0;
    rb = gn_dem_protocol_run_stage(d, &z, 0, NULL, NULL, &e);
    gn_dem_obs ob2;
    gn_dem_observe(d, &ob2);
    tap_ok(rb == GN_OK && ob2.step == ob.step,
           "gn_dem_protocol_run_stage: a stage of duration 0 runs no step");
    z.path.duration = 10.5 * ob.dt;
    rb = gn_dem_protocol_run_stage(d, &z, 0, NULL, NULL, &e);
    gn_dem_observe(d, &ob2);
    tap_ok(rb == GN_OK && ob2.step == ob.step + 11,
           "gn_dem_protocol_run_stage: a gas of 10.5 dt runs 11 steps");
    gn_dem_free(&d);
  }

  /* bad parameters: GN_EINVAL, a message naming the parameter, no stage */
  static const struct {
    const char *what, *word;
  } bad[] = { { "nu 1", "volume fraction" },
              { "nu 0", "volume fraction" },
              { "rate 0", "rate" },
              { "rate nan", "rate" },
              { "strain 0", "strain" },
              { "strain 1", "strain" },
              { "period -1", "period" },
              { "cycles 0", "cycles" },
              { "load only, 2 cycles", "exclude" },
              { "pressure protocol, no pressure", "pressure" },
              { "pressure -1", "pressure" },
              { "servo time 0", "servo" },
              { "relax time -1", "relaxation" },
              { "gas time inf", "gas" },
              { "wall mass -1", "wall mass" },
              { "protocol 99", "protocol" },
              { "compression 7", "compression" },
              { "box length 0", "box" },
              { "t_c 0", "contact time" } };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    gn_dem_protocol_opts_init(&o);
    o.protocol = GN_DEM_PROTOCOL_D2;
    double LL[3] = { 20, 21, 22 }, tcc = tc;
    switch (k) {
    case 0:
      o.nu = 1;
      break;
    case 1:
      o.nu = 0;
      break;
    case 2:
      o.rate = 0;
      break;
    case 3:
      o.rate = NAN;
      break;
    case 4:
      o.strain = 0;
      break;
    case 5:
      o.strain = 1;
      break;
    case 6:
      o.period = -1;
      break;
    case 7:
      o.cycles = 0;
      break;
    case 8:
      o.load_only = 1, o.cycles = 2;
      break;
    case 9:
      o.protocol = GN_DEM_PROTOCOL_PRESSURE;
      break;
    case 10:
      o.pressure = -1;
      break;
    case 11:
      o.servo_time = 0;
      break;
    case 12:
      o.relax_time = -1;
      break;
    case 13:
      o.gas_time = INFINITY;
      break;
    case 14:
      o.wall_mass = -1;
      break;
    case 15:
      o.protocol = (gn_dem_protocol)99;
      break;
    case 16:
      o.compression = (gn_dem_compression)7;
      break;
    case 17:
      LL[1] = 0;
      break;
    default:
      tcc = 0;
      break;
    }
    gn_errctx_clear(&e);
    n = 7;
    rc = gn_dem_protocol_build(&o, LL, nu, tcc, dt, st, &n, &e);
    tap_ok(rc == GN_EINVAL && e.status == GN_EINVAL && n == 0
               && strstr(e.msg, bad[k].word),
           "refused: %s (%s)", bad[k].what, e.msg);
  }
  tap_ok(gn_dem_protocol_build(NULL, L, nu, tc, dt, st, &n, NULL) == GN_EINVAL
             && gn_dem_protocol_begin(NULL, st) == GN_EINVAL
             && isnan(gn_dem_protocol_stage_duration(NULL)),
         "NULL options, kernel or stage: GN_EINVAL, NaN");
  return tap_done();
}
