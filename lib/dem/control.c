/* control.c -- the controlled stages' strain paths and names (gn_dem.h,
 * "Controlled stages"): closed forms of eps(t), the modes' directions.
 * The stage itself runs in dem.c (gn_dem_run_control). */
#include <config.h>

#include <math.h>
#include <stddef.h>
#include <strings.h>

#include <granum/gn_dem.h>
#include "core/enum_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

GNI_ENUM_DEFINE(gn_dem_wave, "linear", "cos")
GNI_ENUM_DEFINE(gn_dem_cycle, "load", "load-unload", "symmetric")
GNI_ENUM_DEFINE(gn_dem_axis, "strain", "stress", "pressure")

int
gn_dem_mode_direction(const char *name, double D[3])
{
  static const char *const names[] = { "iso", "uniaxial", "d2", "d3" };
  static const double dir[4][3]
      = { { -1, -1, -1 }, { 0, 0, -1 }, { 1, 0, -1 }, { 0.5, 0.5, -1 } };
  int k = gni_enum_parse(names, 4, NULL, name);
  if (k < 0)
    return GN_EINVAL;
  for (int a = 0; a < 3; a++)
    D[a] = dir[k][a];
  return GN_OK;
}

void
gn_dem_control_init(gn_dem_control *c)
{
  for (int a = 0; a < 3; a++) {
    c->D[a] = 0;
    c->axis[a] = GN_DEM_AXIS_STRAIN;
    c->target[a] = 0;
  }
  c->amplitude = 0;
  c->wave = GN_DEM_WAVE_COSINE;
  c->cycle = GN_DEM_CYCLE_LOAD_UNLOAD;
  c->period = 1;
  c->cycles = 1;
  c->pressure = 0;
  c->wall_mass = 0;
  c->wall_damping = -1;
}

static int
control_ok(const gn_dem_control *c)
{
  if (!c || (unsigned)c->wave > 1 || (unsigned)c->cycle > 2 || !(c->period > 0)
      || !isfinite(c->period) || c->cycles < 1
      || (c->cycle == GN_DEM_CYCLE_LOAD && c->cycles != 1)
      || !isfinite(c->amplitude) || !isfinite(c->pressure)
      || !(c->wall_mass >= 0) || !isfinite(c->wall_mass)
      || !isfinite(c->wall_damping))
    return 0;
  for (int a = 0; a < 3; a++)
    if ((unsigned)c->axis[a] > 2 || !isfinite(c->D[a])
        || !isfinite(c->target[a]))
      return 0;
  return 1;
}

double
gn_dem_control_duration(const gn_dem_control *c)
{
  if (!control_ok(c))
    return NAN;
  return c->cycle == GN_DEM_CYCLE_LOAD ? c->period
                                       : (double)c->cycles * c->period;
}

double
gn_dem_control_max_rate(const gn_dem_control *c)
{
  if (!control_ok(c))
    return NAN;
  double A = fabs(c->amplitude), T = c->period;
  int cs = c->wave == GN_DEM_WAVE_COSINE;
  switch (c->cycle) {
  case GN_DEM_CYCLE_LOAD:
    return cs ? M_PI * A / (2 * T) : A / T;
  case GN_DEM_CYCLE_LOAD_UNLOAD:
    return cs ? M_PI * A / T : 2 * A / T;
  default:
    return cs ? 2 * M_PI * A / T : 4 * A / T;
  }
}

int
gn_dem_control_strain(const gn_dem_control *c, double t, double *eps,
                      double *rate)
{
  if (!control_ok(c) || !isfinite(t)) {
    *eps = *rate = NAN;
    return GN_EINVAL;
  }
  double A = c->amplitude, T = c->period;
  double dur = gn_dem_control_duration(c);
  int held = 0;
  if (t >= dur) {
    t = dur;
    held = 1;
  } else if (t < 0) {
    t = 0;
    held = 1;
  }
  double tau = t / T;
  int cs = c->wave == GN_DEM_WAVE_COSINE;
  double e = 0, r = 0;
  if (c->cycle == GN_DEM_CYCLE_LOAD) {
    if (cs) {
      e = 0.5 * A * (1 - cos(M_PI * tau));
      r = 0.5 * A * M_PI / T * sin(M_PI * tau);
    } else {
      e = A * tau;
      r = A / T;
    }
  } else {
    double f = tau - floor(tau);
    if (held && t == dur)
      f = 0; /* whole cycles: back at 0 */
    if (c->cycle == GN_DEM_CYCLE_LOAD_UNLOAD) {
      if (cs) {
        e = 0.5 * A * (1 - cos(2 * M_PI * f));
        r = A * M_PI / T * sin(2 * M_PI * f);
      } else {
        e = A * (1 - fabs(1 - 2 * f));
        r = f < 0.5 ? 2 * A / T : -2 * A / T;
      }
    } else if (cs) {
      e = A * sin(2 * M_PI * f);
      r = 2 * M_PI * A / T * cos(2 * M_PI * f);
    } else {
      if (f < 0.25) {
        e = 4 * A * f;
        r = 4 * A / T;
      } else if (f < 0.75) {
        e = A * (2 - 4 * f);
        r = -4 * A / T;
      } else {
        e = A * (4 * f - 4);
        r = 4 * A / T;
      }
    }
  }
  *eps = e;
  *rate = held ? 0.0 : r;
  return GN_OK;
}
