/* protocol.c -- the papers' loading protocols as sequences of stages
 * (gn_dem.h, "Protocols"): the stage durations of kumar-2014 §3 and
 * imole-2014 §II from named parameters, the compression's scale, the
 * uniaxial period, the deviatoric, cyclic, triaxial, pressure and simple
 * shear stages.  The stages themselves run in dem.c (gn_dem_run,
 * gn_dem_run_shear, gn_dem_run_control). */
#include <config.h>

#include <math.h>
#include <stddef.h>

#include <granum/gn_dem.h>
#include "core/enum_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

GNI_ENUM_DEFINE(gn_dem_protocol, "gas", "iso", "uniaxial", "d2", "d3", "cyclic",
                "triaxial", "pressure", "shear")
GNI_ENUM_DEFINE(gn_dem_phase, "gas", "compress", "relax", "uniaxial",
                "deviatoric", "cyclic", "triaxial", "pressure", "shear")
GNI_ENUM_DEFINE(gn_dem_compression, "cos", "rate")
GNI_ENUM_DEFINE(gn_dem_damping, "viscosity", "mass")

void
gn_dem_protocol_opts_init(gn_dem_protocol_opts *o)
{
  o->protocol = GN_DEM_PROTOCOL_ISO;
  o->nu = 0.7;
  o->rate = 1e-3;
  o->compression = GN_DEM_COMPRESSION_COSINE;
  o->gas_time = 50;
  o->gas_steps = -1;
  o->relax_time = 500;
  o->strain = 0.05;
  o->period = NAN;
  o->load_only = 0;
  o->symmetric = 0;
  o->cycles = 1;
  o->wave = GN_DEM_WAVE_COSINE;
  o->pressure = NAN;
  o->servo_time = 2000;
  o->wall_mass = 0;
  o->wall_damping = -1;
}

/* finite and > 0 */
static int
pos(double x)
{
  return x > 0 && isfinite(x);
}

/* The first parameter out of its domain, as a message; NULL when all are
 * in it. */
static const char *
opts_bad(const gn_dem_protocol_opts *o)
{
  if (!gn_dem_protocol_name(o->protocol))
    return "unknown protocol";
  if (!gn_dem_compression_name(o->compression))
    return "unknown compression path";
  if (!gn_dem_wave_name(o->wave))
    return "unknown strain wave";
  if (!(o->nu > 0 && o->nu < 1))
    return "the target volume fraction nu is not in (0, 1)";
  if (!pos(o->rate))
    return "the strain rate is not > 0";
  if (!(o->gas_time >= 0) || !isfinite(o->gas_time))
    return "the gas time is not >= 0";
  if (!(o->relax_time >= 0) || !isfinite(o->relax_time))
    return "the relaxation time is not >= 0";
  if (!(o->strain > 0 && o->strain < 1))
    return "the strain is not in (0, 1)";
  if (!isnan(o->period) && !pos(o->period))
    return "the period is not > 0";
  if (o->cycles < 1)
    return "the number of cycles is not >= 1";
  if (o->load_only && o->cycles > 1)
    return "loading only and more than one cycle exclude each other";
  if (o->load_only && o->symmetric)
    return "loading only and symmetric cycles exclude each other";
  if (!isnan(o->pressure) && !pos(o->pressure))
    return "the pressure is not > 0";
  if (o->protocol == GN_DEM_PROTOCOL_PRESSURE && isnan(o->pressure))
    return "the pressure protocol needs a target pressure";
  if (!pos(o->servo_time))
    return "the servo time is not > 0";
  if (!(o->wall_mass >= 0) || !isfinite(o->wall_mass))
    return "the wall mass is not >= 0";
  if (!isfinite(o->wall_damping))
    return "the wall damping is not finite";
  return NULL;
}

/* A shear stage's legs a cycle: 1, 2 or 4 (LOAD, LOAD_UNLOAD, SYMMETRIC). */
static long
legs_per_cycle(gn_dem_cycle c)
{
  return c == GN_DEM_CYCLE_LOAD ? 1 : c == GN_DEM_CYCLE_LOAD_UNLOAD ? 2 : 4;
}

int
gn_dem_protocol_build(const gn_dem_protocol_opts *o, const double L[3],
                      double nu, double tc, double dt,
                      gn_dem_protocol_stage st[GN_DEM_PROTOCOL_MAX_STAGES],
                      int *nstages, gn_errctx *e)
{
  *nstages = 0;
  if (!o)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "protocol: no options");
  const char *bad = opts_bad(o);
  if (!bad && !(pos(L[0]) && pos(L[1]) && pos(L[2])))
    bad = "the box lengths are not > 0";
  if (!bad && !(nu > 0 && nu < 1))
    bad = "the current volume fraction is not in (0, 1)";
  if (!bad && (!pos(tc) || !pos(dt)))
    bad = "the contact time or the time step is not > 0";
  if (bad)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "protocol %s: %s",
                        gn_dem_protocol_name(o->protocol)
                            ? gn_dem_protocol_name(o->protocol)
                            : "?",
                        bad);
  int n = 0;
  for (int k = 0; k < GN_DEM_PROTOCOL_MAX_STAGES; k++) {
    st[k].phase = GN_DEM_PHASE_GAS;
    st[k].controlled = 0;
    st[k].path.shape = GN_DEM_SHAPE_HOLD;
    st[k].path.L1[0] = st[k].path.L1[1] = st[k].path.L1[2] = 0;
    st[k].path.duration = 0;
    gn_dem_control_init(&st[k].control);
    st[k].shear[0] = st[k].shear[1] = st[k].shear[2] = 0;
  }
  /* the gas: gas_steps steps exactly (ceil((N - 1/2) dt / dt) = N), or
   * gas_time t_c */
  st[n].phase = GN_DEM_PHASE_GAS;
  st[n].path.duration = o->gas_steps >= 0 ? ((double)o->gas_steps - 0.5) * dt
                                          : o->gas_time * tc;
  if (st[n].path.duration < 0)
    st[n].path.duration = 0;
  n++;
  double L1[3] = { L[0], L[1], L[2] };
  if (o->protocol != GN_DEM_PROTOCOL_GAS) {
    /* isotropic compression to nu: every length by s = (nu_now/nu)^(1/3)
     * (the particle volume kept) */
    double s = cbrt(nu / o->nu);
    for (int a = 0; a < 3; a++)
      L1[a] = L[a] * s;
    /* the largest strain rate R: constant true rate ln(L0/L1)/D; Eq. 1
     * (imole-2014 §II B 1) pi/(2D) (L0 - L1)/L0 */
    double D = o->compression == GN_DEM_COMPRESSION_RATE
                   ? fabs(log(s)) / o->rate
                   : M_PI * fabs(1.0 - s) / (2.0 * o->rate);
    st[n].phase = GN_DEM_PHASE_COMPRESS;
    st[n].path.shape = o->compression == GN_DEM_COMPRESSION_RATE
                           ? GN_DEM_SHAPE_RATE
                           : GN_DEM_SHAPE_COSINE;
    for (int a = 0; a < 3; a++)
      st[n].path.L1[a] = L1[a];
    st[n++].path.duration = D;
    st[n].phase = GN_DEM_PHASE_RELAX;
    st[n++].path.duration = o->relax_time * tc;
  }
  gn_dem_control *cc = &st[n].control;
  switch (o->protocol) {
  case GN_DEM_PROTOCOL_PRESSURE:
    /* the servo takes the relaxed packing to the pressure, the box's shape
     * kept (imole-2014 §II B 2) */
    cc->cycle = GN_DEM_CYCLE_LOAD;
    cc->period = o->servo_time * tc;
    for (int a = 0; a < 3; a++)
      cc->axis[a] = GN_DEM_AXIS_PRESSURE;
    cc->pressure = o->pressure;
    cc->wall_mass = o->wall_mass;
    cc->wall_damping = o->wall_damping;
    st[n].controlled = 1;
    st[n++].phase = GN_DEM_PHASE_PRESSURE;
    break;
  case GN_DEM_PROTOCOL_UNIAXIAL: {
    /* Eq. 1 over a whole period T (to 1 - strain and back), of largest
     * strain rate pi strain/T = rate; half a period when loading only */
    double T = isnan(o->period) ? M_PI * o->strain / o->rate : o->period;
    st[n].phase = GN_DEM_PHASE_UNIAXIAL;
    st[n].path.shape = o->load_only ? GN_DEM_SHAPE_COSINE : GN_DEM_SHAPE_CYCLE;
    st[n].path.L1[0] = L1[0];
    st[n].path.L1[1] = L1[1];
    st[n].path.L1[2] = L1[2] * (1.0 - o->strain);
    st[n++].path.duration = o->load_only ? 0.5 * T : T;
    break;
  }
  case GN_DEM_PROTOCOL_D2:
  case GN_DEM_PROTOCOL_D3:
  case GN_DEM_PROTOCOL_CYCLIC:
  case GN_DEM_PROTOCOL_TRIAXIAL:
    gn_dem_mode_direction(o->protocol == GN_DEM_PROTOCOL_D3         ? "d3"
                          : o->protocol == GN_DEM_PROTOCOL_TRIAXIAL ? "uniaxial"
                                                                    : "d2",
                          cc->D);
    cc->amplitude = o->strain;
    cc->wave = o->wave;
    cc->cycle = o->protocol == GN_DEM_PROTOCOL_CYCLIC ? GN_DEM_CYCLE_SYMMETRIC
                : o->load_only                        ? GN_DEM_CYCLE_LOAD
                               : GN_DEM_CYCLE_LOAD_UNLOAD;
    cc->cycles = o->load_only ? 1 : o->cycles;
    /* the period that makes the largest strain rate `rate` */
    cc->period = 1;
    cc->period
        = isnan(o->period) ? gn_dem_control_max_rate(cc) / o->rate : o->period;
    if (o->protocol == GN_DEM_PROTOCOL_TRIAXIAL) {
      cc->axis[0] = cc->axis[1] = GN_DEM_AXIS_STRESS;
      /* NaN: the pressure at the stage's start (gn_dem_protocol_begin) */
      cc->target[0] = cc->target[1] = o->pressure;
      cc->wall_mass = o->wall_mass;
      cc->wall_damping = o->wall_damping;
    }
    st[n].controlled = 1;
    st[n++].phase = o->protocol == GN_DEM_PROTOCOL_CYCLIC ? GN_DEM_PHASE_CYCLIC
                    : o->protocol == GN_DEM_PROTOCOL_TRIAXIAL
                        ? GN_DEM_PHASE_TRIAXIAL
                        : GN_DEM_PHASE_DEVIATORIC;
    break;
  case GN_DEM_PROTOCOL_SHEAR: {
    /* simple shear gamma_xy in legs 0 -> A (-> 0 ...): the path of a
     * controlled stage in gamma_xy, each leg RATE or COSINE over D */
    if (!(o->strain * L1[1] <= 0.5 * L1[0]))
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "protocol shear: the shear strain %g exceeds the "
                          "tilt limit L_x/(2 L_y) = %.6g",
                          o->strain, 0.5 * L1[0] / L1[1]);
    cc->amplitude = o->strain;
    cc->wave = o->wave;
    cc->cycle = o->load_only   ? GN_DEM_CYCLE_LOAD
                : o->symmetric ? GN_DEM_CYCLE_SYMMETRIC
                               : GN_DEM_CYCLE_LOAD_UNLOAD;
    cc->cycles = o->load_only ? 1 : o->cycles;
    long legs = legs_per_cycle(cc->cycle);
    /* a leg's largest rate: A/D linear, pi A/(2D) cosine */
    double D = o->wave == GN_DEM_WAVE_LINEAR ? o->strain / o->rate
                                             : M_PI * o->strain / (2 * o->rate);
    if (!isnan(o->period))
      D = o->period / (double)legs;
    cc->period = D * (double)legs;
    st[n].phase = GN_DEM_PHASE_SHEAR;
    st[n].path.shape = o->wave == GN_DEM_WAVE_LINEAR ? GN_DEM_SHAPE_RATE
                                                     : GN_DEM_SHAPE_COSINE;
    for (int a = 0; a < 3; a++)
      st[n].path.L1[a] = L1[a];
    st[n].path.duration = D;
    st[n++].shear[0] = o->strain;
    break;
  }
  default:
    break;
  }
  *nstages = n;
  return GN_OK;
}

/* The legs of a shear stage: control.cycles cycles (1 when LOAD) of
 * legs_per_cycle. */
static long
shear_legs(const gn_dem_protocol_stage *s)
{
  const gn_dem_control *c = &s->control;
  long cycles = c->cycle == GN_DEM_CYCLE_LOAD || c->cycles < 1 ? 1 : c->cycles;
  return legs_per_cycle(c->cycle) * cycles;
}

double
gn_dem_protocol_stage_duration(const gn_dem_protocol_stage *s)
{
  if (!s)
    return NAN;
  if (s->phase == GN_DEM_PHASE_SHEAR && !s->controlled)
    return s->path.duration > 0 ? (double)shear_legs(s) * s->path.duration : 0;
  if (s->controlled) {
    /* a target still to be set does not change the duration */
    gn_dem_control c = s->control;
    for (int a = 0; a < 3; a++)
      if (isnan(c.target[a]))
        c.target[a] = 0;
    if (isnan(c.pressure))
      c.pressure = 0;
    return gn_dem_control_duration(&c);
  }
  return s->path.duration > 0 ? s->path.duration : 0;
}

int
gn_dem_protocol_begin(const gn_dem *d, gn_dem_protocol_stage *s)
{
  if (!d || !s)
    return GN_EINVAL;
  if (!s->controlled)
    return GN_OK;
  gn_dem_obs ob;
  int rc = gn_dem_observe(d, &ob);
  if (rc != GN_OK)
    return rc;
  gn_dem_control *c = &s->control;
  for (int a = 0; a < 3; a++)
    if (c->axis[a] == GN_DEM_AXIS_STRESS && isnan(c->target[a]))
      c->target[a] = ob.p;
  if (isnan(c->pressure))
    c->pressure = ob.p;
  return GN_OK;
}

int
gn_dem_protocol_run_stage(gn_dem *d, gn_dem_protocol_stage *s, long every,
                          gn_dem_callback cb, void *user, gn_errctx *e)
{
  if (!d || !s)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "protocol: no kernel or stage");
  int rc = gn_dem_protocol_begin(d, s);
  if (rc != GN_OK)
    return gn_error_set(e, rc, NULL, 0, "protocol: no observables");
  if (s->controlled)
    return gn_dem_run_control(d, &s->control, every, cb, user, e);
  if (!(s->path.duration > 0))
    return GN_OK;
  if (s->phase != GN_DEM_PHASE_SHEAR)
    return gn_dem_run(d, &s->path, every, cb, user, e);
  /* the legs: + (LOAD), + - (LOAD_UNLOAD), + - - + (SYMMETRIC), each from
   * where the last ended (whole cycles end at the tilt they began at, to
   * the round-off of the stage's clock) */
  long legs = shear_legs(s);
  for (long k = 0; k < legs && rc == GN_OK; k++) {
    double sg = s->control.cycle == GN_DEM_CYCLE_SYMMETRIC
                    ? (k % 4 == 0 || k % 4 == 3 ? 1.0 : -1.0)
                    : (k % 2 == 0 ? 1.0 : -1.0);
    double g[3] = { sg * s->shear[0], sg * s->shear[1], sg * s->shear[2] };
    rc = gn_dem_run_shear(d, &s->path, g, every, cb, user, e);
  }
  return rc;
}
