/* test-dem.c -- the reference DEM kernel (gn_dem.h) against closed forms.
 *
 * References (all independent of the code under test):
 *  - linear spring-dashpot, m* x'' + g x' + k x = 0 for the overlap x with
 *    x(0) = 0, x'(0) = v0: x(t) = (v0/w) exp(-eta t) sin(w t), eta = g/(2m*),
 *    w = sqrt(k/m* - eta^2).  The contact ends when x returns to 0, at
 *    t_c = pi/w, with x'(t_c) = -v0 exp(-eta pi/w): e = exp(-pi eta/w)
 *    (Luding, "Collisions & contacts between two particles", 1998; Schaefer,
 *    Dippel and Wolf, J. Phys. I France 6, 5 (1996)); the force is not
 *    clipped at 0 in the kernel, so this is exact for it.
 *  - Hertz, m* x'' = -k_h x^(3/2) with k_h = (4/3) E* sqrt(R*): energy
 *    conservation gives x_max = (5 m* v^2/(4 k_h))^(2/5) and
 *    t_c = 2 (x_max/v) int_0^1 dy/sqrt(1 - y^(5/2))
 *        = 2 (15/16)^(2/5) sqrt(pi) Gamma(7/5)/Gamma(9/10)
 *          (m*^2/(R* E*^2 v))^(1/5)
 *        = 2.8682656991953313822 (...)^(1/5)   (mpmath, 30 digits; the
 *    "2.87" of Landau-Lifshitz §9 / Johnson, Contact Mechanics §11.1).
 *  - Coulomb: |f_t| <= mu |f_n|, equality while sliding.
 *  - Momentum: pair forces cancel exactly; angular momentum with the lever
 *    arms r - delta/2 (sum = distance of the centres).
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include <granum/gn_state.h>
#include <granum/gn_dem.h>
#include <granum/gn_io.h>
#include "tap.h"
#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Hertz t_c constant (see top). */
#define HERTZ_TC_CONST 2.8682656991953313822

/* The kernel's row of particle q (the rows follow a space-filling curve). */
static size_t
row_of(const gn_dem *d, size_t q)
{
  const size_t *id = gn_dem_id(d);
  for (size_t k = 0; k < gn_dem_n(d); k++)
    if (id[k] == q)
      return k;
  return 0;
}

typedef struct {
  double e, tc, vmax_overlap;
  int ok;
} collision;

/* Head-on collision of two equal spheres (radius 1) at relative speed v0
 * along x; measures e (from the velocities after separation) and the
 * contact duration (zero crossings of the overlap, interpolated linearly). */
static collision
head_on(const gn_dem_params *p, double v0, double xshift)
{
  collision c = { NAN, NAN, 0, 0 };
  double L[3] = { 20, 20, 20 };
  double x[6] = { 10 - 1.0 - 0.5 * v0 * 0.0 + xshift - 0.01,
                  10,
                  10,
                  10 + 1.0 + xshift + 0.01,
                  10,
                  10 };
  double r[2] = { 1, 1 };
  double v[6] = { 0.5 * v0, 0, 0, -0.5 * v0, 0, 0 };
  for (int k = 0; k < 6; k += 3)
    x[k] = fmod(x[k] + 20.0, 20.0);
  gn_dem *d;
  gn_errctx e;
  if (gn_dem_create(&d, p, 2, L, x, r, v, NULL, &e) != GN_OK) {
    tap_diag("create: %s", e.msg);
    return c;
  }
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double dt = o.dt;
  double t_in = NAN, t_out = NAN, prev = -1, t = 0;
  for (long k = 0; k < 1000000; k++) {
    const double *xx = gn_dem_x(d);
    size_t a = row_of(d, 0), b = row_of(d, 1);
    double dx = xx[3 * a] - xx[3 * b];
    dx -= 20.0 * nearbyint(dx / 20.0);
    double delta = 2.0 - fabs(dx);
    if (prev <= 0 && delta > 0 && isnan(t_in))
      t_in = t - dt * delta / (delta - prev);
    if (prev > 0 && delta <= 0 && !isnan(t_in)) {
      t_out = t - dt * delta / (delta - prev);
      break;
    }
    prev = delta;
    if (gn_dem_step(d, 1, &e) != GN_OK)
      break;
    t += dt;
  }
  gn_dem_step(d, 5, &e); /* well apart */
  const double *vv = gn_dem_v(d);
  c.e = -(vv[3 * row_of(d, 0)] - vv[3 * row_of(d, 1)]) / v0;
  c.tc = t_out - t_in;
  c.ok = isfinite(c.tc);
  gn_dem_free(&d);
  return c;
}

static void
test_linear_collision(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.kn = 1e5;
  p.gn = 1000; /* imole-2014 Table I */
  p.density = 2000;
  double m = 2000 * 4.0 / 3.0 * M_PI, ms = 0.5 * m;
  double eta = p.gn / (2 * ms), w = sqrt(p.kn / ms - eta * eta);
  double e_ref = exp(-M_PI * eta / w), tc_ref = M_PI / w;
  tap_diag("linear: e = %.10f, t_c = %.10f (closed form)", e_ref, tc_ref);
  tap_near(tc_ref, 0.64, 0.01, 0, "t_c of imole-2014 Table I is 0.64");
  double err_e[2], err_t[2];
  for (int q = 0; q < 2; q++) {
    p.dt_factor = q == 0 ? 0.02 : 0.01;
    collision c = head_on(&p, 0.1, 0);
    tap_ok(c.ok, "linear collision at dt = %g t_c ends", p.dt_factor);
    err_e[q] = fabs(c.e - e_ref) / e_ref;
    err_t[q] = fabs(c.tc - tc_ref) / tc_ref;
    tap_diag("dt = t_c*%g: e = %.10f (rel err %.2e), t_c = %.10f (%.2e)",
             p.dt_factor, c.e, err_e[q], c.tc, err_t[q]);
  }
  /* second order: the error at t_c/50 is below 1e-3, and halving dt
   * divides it by about 4 */
  tap_ok(err_e[0] < 1e-3 && err_t[0] < 1e-3, "e, t_c within 1e-3 at t_c/50");
  tap_ok(err_e[0] / err_e[1] > 3 && err_e[0] / err_e[1] < 5.5,
         "restitution error is second order in dt (ratio %.2f)",
         err_e[0] / err_e[1]);
  tap_ok(err_t[0] / err_t[1] > 3 && err_t[0] / err_t[1] < 5.5,
         "duration error is second order in dt (ratio %.2f)",
         err_t[0] / err_t[1]);
  /* LAMMPS's half-step velocity in the dashpot: first order */
  p.lammps = 1;
  double el[2];
  for (int q = 0; q < 2; q++) {
    p.dt_factor = q == 0 ? 0.02 : 0.01;
    collision c = head_on(&p, 0.1, 0);
    el[q] = fabs(c.e - e_ref) / e_ref;
  }
  tap_ok(el[0] / el[1] > 1.5 && el[0] / el[1] < 2.5,
         "lammps = 1: restitution error first order (ratio %.2f, %.2e)",
         el[0] / el[1], el[0]);
  /* the restitution inverse */
  double g;
  tap_ok(gn_dem_viscosity_for_restitution(p.kn, ms, 0.7, &g) == GN_OK,
         "viscosity for e = 0.7");
  double eta2 = g / (2 * ms), w2 = sqrt(p.kn / ms - eta2 * eta2);
  tap_near(exp(-M_PI * eta2 / w2), 0.7, 1e-14, 0, "... gives e = 0.7 back");
  tap_ok(gn_dem_viscosity_for_restitution(p.kn, ms, 0, &g) == GN_EDOM
             && gn_dem_viscosity_for_restitution(p.kn, ms, 1.5, &g) == GN_EDOM,
         "e outside (0, 1] is GN_EDOM");
  tap_ok(gn_dem_viscosity_for_restitution(p.kn, ms, 1, &g) == GN_OK && g == 0,
         "e = 1 is g = 0");
  /* overdamped */
  p.gn = 2.0 * sqrt(ms * p.kn) * 1.01;
  p.dt = 0;
  double tc;
  tap_ok(gn_dem_contact_time(&p, ms, 0.5, &tc) == GN_EDOM,
         "overdamped pair has no contact time");
}

static void
test_periodic_collision(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.gn = 500;
  collision a = head_on(&p, 0.1, 0);
  collision b = head_on(&p, 0.1, -10.0); /* the contact sits on x = 0 */
  tap_ok(a.ok && b.ok, "collisions in the middle and across the boundary");
  tap_near(b.e, a.e, 1e-12, 0, "same restitution across the boundary");
  tap_near(b.tc, a.tc, 1e-9, 0, "same duration across the boundary");
  /* one particle crossing the boundary many times comes back where it was */
  double L[3] = { 6, 6, 6 }, x[3] = { 5.9, 3, 3 }, r[1] = { 1 },
         v[3] = { 1.0, 0.5, -0.25 };
  gn_dem *d;
  gn_errctx e;
  p.dt = 0.01;
  tap_ok(gn_dem_create(&d, &p, 1, L, x, r, v, NULL, &e) == GN_OK,
         "single particle");
  gn_dem_step(d, 2400, &e); /* t = 24: 4 boxes in x, 2 in y, 1 in z */
  const double *xx = gn_dem_x(d);
  tap_ok(fabs(xx[0] - 5.9) < 1e-9 && fabs(xx[1] - 3) < 1e-9
             && fabs(xx[2] - 3) < 1e-9,
         "periodic wrap: back at the start (%.12g %.12g %.12g)", xx[0], xx[1],
         xx[2]);
  tap_ok(xx[0] >= 0 && xx[0] < 6, "wrapped into [0, L)");
  gn_dem_free(&d);
}

static void
test_hertz_collision(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.model = GN_DEM_MODEL_HERTZ;
  p.kn = 1e5; /* (4/3) E* */
  p.gn = 0;
  p.hertz_overlap = 0.005;
  double m = 2000 * 4.0 / 3.0 * M_PI, ms = 0.5 * m, Rs = 0.5, v0 = 0.1;
  double Es = 0.75 * p.kn;
  double tc_ref = HERTZ_TC_CONST * pow(ms * ms / (Rs * Es * Es * v0), 0.2);
  double err[2];
  for (int q = 0; q < 2; q++) {
    p.dt_factor = q == 0 ? 0.02 : 0.01;
    collision c = head_on(&p, v0, 0);
    tap_ok(c.ok, "hertz collision ends");
    err[q] = fabs(c.tc - tc_ref) / tc_ref;
    tap_diag("hertz dt = t_c*%g: t_c = %.10f vs %.10f (%.2e), e = %.12f",
             p.dt_factor, c.tc, tc_ref, err[q], c.e);
    tap_near(c.e, 1.0, 1e-4, 0, "undamped hertz: e = 1");
  }
  tap_ok(err[0] < 2e-3, "hertz t_c within 2e-3 of 2.868 (m*^2/(R*E*^2v))^0.2");
  tap_ok(err[1] < err[0], "hertz t_c error falls with dt");
  /* damped hertz: e < 1 and falls with the impact speed's... at least < 1 */
  p.gn = 5000;
  p.dt_factor = 0.02;
  collision c = head_on(&p, v0, 0);
  tap_ok(c.ok && c.e < 1 && c.e > 0.5, "damped hertz: 0.5 < e = %.4f < 1", c.e);
}

/* A frictionless gas (no damping): energy is conserved to O(dt^2). */
static double
gas_energy_drift(double dtf, int lammps)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.dt_factor = dtf;
  p.lammps = lammps;
  gn_dem_gas g = { 64, 1.0, 1.5, NULL, 0.3, 1.0, 7 };
  gn_dem *d;
  gn_errctx e;
  if (gn_dem_create_gas(&d, &p, &g, &e) != GN_OK) {
    tap_diag("gas: %s", e.msg);
    return NAN;
  }
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double e0 = o.ekin + o.epot, dmax = 0;
  double tend = 0.02 / dtf * 2000 * o.dt; /* the same time for every dt */
  long nsteps = (long)(tend / o.dt + 0.5);
  for (long k = 0; k < nsteps; k++) {
    gn_dem_step(d, 1, &e);
    gn_dem_observe(d, &o);
    double de = fabs(o.ekin + o.epot - e0) / e0;
    if (de > dmax)
      dmax = de;
  }
  gn_dem_free(&d);
  return dmax;
}

static void
test_energy(void)
{
  double a = gas_energy_drift(0.02, 0), b = gas_energy_drift(0.01, 0);
  tap_diag("energy: max |dE|/E = %.3e (t_c/50), %.3e (t_c/100)", a, b);
  tap_ok(a < 1e-3, "frictionless gas: energy within 1e-3 at t_c/50");
  tap_ok(a / b > 3 && a / b < 5.5, "energy error second order (ratio %.2f)",
         a / b);
}

static void
test_friction_law(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.kn = 1e5;
  p.kt = 2e4;
  p.gn = 0;
  p.gt = 0;
  p.mu = 0.5;
  double n[3] = { 0, 0, 1 }, u[3] = { 0.1, 0, 0 }, xi[3] = { 0, 0, 0 };
  double delta = 0.01, dt = 0.01, fn, ft[3];
  int sl, stuck_ok = 1, slide_ok = 1, k;
  double lim = p.mu * p.kn * delta; /* 500 */
  for (k = 1; k <= 400; k++) {
    gn_dem_contact_force(&p, n, delta, u, 1.0, dt, xi, &fn, ft, &sl);
    double stick = p.kt * 0.1 * dt * k; /* |f_t| = k_t |xi| */
    if (stick < lim * (1 - 1e-12)) {
      if (sl || fabs(ft[0] + stick) > 1e-9 * lim)
        stuck_ok = 0;
    } else if (stick > lim * (1 + 1e-12)) {
      if (!sl || fabs(ft[0] + lim) > 1e-12 * lim)
        slide_ok = 0;
    }
  }
  tap_near(fn, p.kn * delta, 1e-15, 0, "f_n = k_n delta");
  tap_ok(stuck_ok, "sticks with f_t = -k_t xi while |f_t| < mu f_n");
  tap_ok(slide_ok, "slides with |f_t| = mu f_n beyond");
  tap_near(xi[0], lim / p.kt, 1e-12, 0, "spring reset to mu f_n / k_t");
  /* reversal: sticks again, f_t unloads linearly */
  u[0] = -0.1;
  gn_dem_contact_force(&p, n, delta, u, 1.0, dt, xi, &fn, ft, &sl);
  tap_ok(!sl && fabs(ft[0] + (lim - p.kt * 0.1 * dt)) < 1e-9,
         "after reversal: sticking, f_t = %.6g", ft[0]);
  /* with a dashpot: the spring reset while sliding leaves k_t xi + g_t v_t
   * at the limit, so on reversal f_t = -mu f_n + 2 g_t |v_t| + k_t |v_t| dt
   * (the dashpot changes sign, the spring unloads by one step) */
  p.gt = 1000;
  u[0] = 0.1;
  for (k = 0; k < 5; k++)
    gn_dem_contact_force(&p, n, delta, u, 1.0, dt, xi, &fn, ft, &sl);
  tap_ok(sl && fabs(ft[0] + lim) < 1e-12 * lim, "damped: sliding at the limit");
  u[0] = -0.1;
  gn_dem_contact_force(&p, n, delta, u, 1.0, dt, xi, &fn, ft, &sl);
  tap_near(ft[0], -lim + 2 * p.gt * 0.1 + p.kt * 0.1 * dt, 1e-12, 0,
           "damped: after reversal f_t = -mu f_n + 2 g_t v + k_t v dt");
  tap_ok(!sl, "damped: sticking after the reversal");
  p.gt = 0;
  /* mu = 0: no tangential force at all, xi untouched */
  p.mu = 0;
  double xi0[3] = { 1, 2, 3 };
  gn_dem_contact_force(&p, n, delta, u, 1.0, dt, xi0, &fn, ft, &sl);
  tap_ok(ft[0] == 0 && ft[1] == 0 && ft[2] == 0 && xi0[0] == 1 && !sl,
         "mu = 0: f_t = 0, no history");
  /* hertz scaling */
  p.model = GN_DEM_MODEL_HERTZ;
  gn_dem_contact_force(&p, n, delta, u, 0.5, dt, NULL, &fn, ft, &sl);
  tap_near(fn, p.kn * sqrt(0.5 * delta) * delta, 1e-15, 0,
           "hertz f_n = k_n sqrt(R* delta) delta");
}

/* A contact that turns as a whole (the normal rotates about z by dth per
 * step, no relative motion at the contact point): the spring must turn with
 * it, staying in the tangent plane with its length.  Closed forms: after K
 * steps xi = s (-sin K dth, cos K dth, 0); with lammps = 1 (projection only,
 * as LAMMPS gran/hooke/history) |xi| = s cos^K(dth) exactly. */
static void
test_spring_rotation(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.kt = 2e4;
  p.mu = 10; /* never sliding */
  double s = 0.01, dth = 0.01, dt = 1e-3, u[3] = { 0, 0, 0 }, fn, ft[3];
  int K = 100, sl, anysl = 0;
  for (int lm = 0; lm <= 1; lm++) {
    p.lammps = lm;
    double xi[3] = { 0, s, 0 }, maxn = 0;
    for (int k = 1; k <= K; k++) {
      double n[3] = { cos(k * dth), sin(k * dth), 0 };
      gn_dem_contact_force(&p, n, 0.01, u, 1.0, dt, xi, &fn, ft, &sl);
      anysl |= sl;
      double xn = fabs(xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2]);
      maxn = xn > maxn ? xn : maxn;
    }
    double th = K * dth;
    if (!lm) {
      tap_ok(fabs(xi[0] + s * sin(th)) < 1e-14
                 && fabs(xi[1] - s * cos(th)) < 1e-14 && xi[2] == 0,
             "turning contact: the spring turns with it, (%.15g, %.15g)",
             xi[0] / s, xi[1] / s);
      tap_near(-ft[0], p.kt * xi[0], 1e-14, 0, "... and f_t = -k_t xi");
    } else {
      tap_near(hypot(hypot(xi[0], xi[1]), xi[2]), s * pow(cos(dth), K), 1e-13,
               0, "lammps = 1: projection only, |xi| = s cos^K(dth)");
    }
    tap_ok(maxn < 1e-17 && !anysl, "spring in the tangent plane (%.2g)", maxn);
  }
}

/* Oblique collision, gross sliding: |f_t| = mu |f_n| at every sliding
 * step, never above; linear and angular momentum conserved. */
static void
test_oblique(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.mu = 0.02;
  p.gn = 0;
  p.gt = 0;
  p.dt_factor = 0.005;
  double L[3] = { 20, 20, 20 };
  double x[6] = { 8.98, 10, 10, 11.22, 10.0, 10 };
  double r[2] = { 1, 1.2 };
  double v[6] = { 0.05, 0.025, 0, -0.05, -0.025, 0 };
  gn_dem *d;
  gn_errctx e;
  if (!tap_ok(gn_dem_create(&d, &p, 2, L, x, r, v, NULL, &e) == GN_OK,
              "oblique pair"))
    return;
  const double *m = gn_dem_mass(d);
  double I[2] = { 0.4 * m[0] * r[0] * r[0], 0.4 * m[1] * r[1] * r[1] };
  double L0 = 0;
  for (int i = 0; i < 2; i++)
    L0 += m[i] * (x[3 * i] * v[3 * i + 1] - x[3 * i + 1] * v[3 * i]);
  int nslide = 0, ncontact = 0, over = 0, eq = 1;
  for (int k = 0; k < 600; k++) {
    gn_dem_step(d, 1, &e);
    gn_dem_obs o;
    gn_dem_observe(d, &o);
    if (o.contacts < 1)
      continue;
    ncontact++;
    const double *xx = gn_dem_x(d), *F = gn_dem_force(d);
    double l[3] = { xx[0] - xx[3], xx[1] - xx[4], xx[2] - xx[5] };
    double dl = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    double fn = (F[0] * l[0] + F[1] * l[1] + F[2] * l[2]) / dl;
    double ft[3] = { F[0] - fn * l[0] / dl, F[1] - fn * l[1] / dl,
                     F[2] - fn * l[2] / dl };
    double ftm = sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
    if (ftm > p.mu * fabs(fn) * (1 + 1e-12) + 1e-300)
      over++;
    if (o.sliding > 0) {
      nslide++;
      if (fabs(ftm - p.mu * fabs(fn)) > 1e-12 * p.mu * fabs(fn))
        eq = 0;
    }
  }
  tap_diag("oblique: %d contact steps, %d sliding", ncontact, nslide);
  tap_ok(ncontact > 100 && nslide > 0.9 * ncontact, "gross sliding");
  tap_ok(eq, "sliding: |f_t| = mu |f_n| at every step");
  tap_ok(over == 0, "never |f_t| > mu |f_n|");
  const double *vv = gn_dem_v(d), *om = gn_dem_omega(d), *xx = gn_dem_x(d);
  tap_ok(om != NULL && fabs(om[2]) > 0, "the spheres spin (omega_z = %.4g)",
         om ? om[2] : 0);
  double Lz = I[0] * om[2] + I[1] * om[5];
  for (int i = 0; i < 2; i++)
    Lz += m[i] * (xx[3 * i] * vv[3 * i + 1] - xx[3 * i + 1] * vv[3 * i]);
  tap_diag("Lz = %.17g, L0 = %.17g", Lz, L0);
  tap_near(Lz, L0, 1e-12, 0, "angular momentum conserved");
  double P = m[0] * vv[1] + m[1] * vv[4], P0 = 0.025 * (m[0] - m[1]);
  tap_ok(fabs(P - P0) < 1e-13 * m[0], "linear momentum conserved (%.3g)",
         P - P0);
  gn_dem_free(&d);
}

static void
test_momentum_gas(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.mu = 0.5;
  p.gn = 1000;
  gn_dem_gas g = { 100, 1.0, 2.0, NULL, 0.2, 2.0, 11 };
  gn_dem *d;
  gn_errctx e;
  if (!tap_ok(gn_dem_create_gas(&d, &p, &g, &e) == GN_OK, "frictional gas"))
    return;
  gn_dem_step(d, 3000, &e);
  const double *v = gn_dem_v(d), *m = gn_dem_mass(d);
  double P[3] = { 0, 0, 0 }, S = 0;
  for (size_t i = 0; i < gn_dem_n(d); i++)
    for (int a = 0; a < 3; a++) {
      P[a] += m[i] * v[3 * i + a];
      S += m[i] * fabs(v[3 * i + a]);
    }
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  tap_diag("gas: %.0f rebuilds, %.0f contacts, %.0f sliding", o.rebuilds,
           o.contacts, o.sliding);
  tap_ok(fabs(P[0]) + fabs(P[1]) + fabs(P[2]) < 1e-13 * S,
         "momentum conserved to round-off (%.3g of %.3g)",
         fabs(P[0]) + fabs(P[1]) + fabs(P[2]), S);
  tap_ok(o.rebuilds > 1, "the neighbour list was rebuilt");
  gn_dem_free(&d);
}

typedef struct {
  int calls;
  double tmid, Lmid, L0, L1, D;
  double maxerr;
} path_probe;

static int
probe_cb(gn_dem *d, void *user)
{
  path_probe *q = user;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double t = o.time - q->tmid;
  double ref = t >= q->D
                   ? q->L1
                   : q->L1 + 0.5 * (q->L0 - q->L1) * (1 + cos(M_PI * t / q->D));
  double err = fabs(o.L[2] - ref) / ref;
  if (err > q->maxerr)
    q->maxerr = err;
  q->calls++;
  return 0;
}

static void
test_deformation(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  double L[3] = { 12, 12, 12 }, x[6] = { 3, 3, 3, 9, 7, 5 }, r[2] = { 1, 1 };
  gn_dem *d;
  gn_errctx e;
  p.dt = 0.01;
  tap_ok(gn_dem_create(&d, &p, 2, L, x, r, NULL, NULL, &e) == GN_OK, "pair");
  gn_dem_stage st = { GN_DEM_SHAPE_COSINE, { 12, 12, 10 }, 1.0 };
  path_probe q = { 0, 0, 0, 12, 10, 1.0, 0 };
  tap_ok(gn_dem_run(d, &st, 10, probe_cb, &q, &e) == GN_OK, "cosine stage");
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  tap_ok(o.L[0] == 12 && o.L[1] == 12 && o.L[2] == 10,
         "uniaxial: L = (12, 12, 10) exactly (%.17g)", o.L[2]);
  tap_ok(q.calls == 10 && q.maxerr < 1e-14,
         "L_z(t) follows imole-2014 Eq. 1 (%d calls, %.2g)", q.calls, q.maxerr);
  const double *xx = gn_dem_x(d);
  tap_near(xx[2], 3.0 * 10 / 12, 1e-14, 0, "affine map of z");
  tap_near(xx[5], 5.0 * 10 / 12, 1e-14, 0, "affine map of z (2)");
  tap_ok(xx[0] == 3 && xx[3] == 9, "x untouched");
  gn_dem_stage rate = { GN_DEM_SHAPE_RATE, { 13, 13, 13 }, 0.555 };
  tap_ok(gn_dem_run(d, &rate, 0, NULL, NULL, &e) == GN_OK, "rate stage");
  gn_dem_observe(d, &o);
  tap_ok(o.L[0] == 13 && o.L[2] == 13, "rate stage lands on L1");
  gn_dem_stage bad = { GN_DEM_SHAPE_RATE, { 0, 13, 13 }, 1 };
  tap_ok(gn_dem_run(d, &bad, 0, NULL, NULL, &e) == GN_EINVAL, "L1 = 0 EINVAL");
  gn_dem_stage small = { GN_DEM_SHAPE_RATE, { 13, 13, 4 }, 1 };
  tap_ok(gn_dem_run(d, &small, 0, NULL, NULL, &e) == GN_EDOM,
         "compressing the box below 2 cut-offs: GN_EDOM (%s)", e.msg);
  gn_dem_free(&d);
}

/* The affine part of the relative velocity at a contact: a pair just
 * touching (delta = 0) at rest in a box compressed along x at the true
 * strain rate E = ln(0.9) approaches at -E d, so after the first step
 * f_n = k_n delta - g_n E d (the dashpot resists the approach; v = 0 still
 * in the forces of step 1: no force before it). */
typedef struct {
  double f0x, x0, x1, L;
  int calls;
} first_step;

static int
first_cb(gn_dem *d, void *user)
{
  first_step *q = user;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  q->f0x = gn_dem_force(d)[0];
  q->x0 = gn_dem_x(d)[0];
  q->x1 = gn_dem_x(d)[3];
  q->L = o.L[0];
  q->calls++;
  return 1; /* stop after the first step */
}

static void
test_affine_velocity(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.gn = 500;
  double L[3] = { 10, 10, 10 };
  double x[6] = { 4, 5, 5, 6, 5, 5 };
  double r[2] = { 1, 1 };
  gn_dem *d;
  gn_errctx e;
  if (!tap_ok(gn_dem_create(&d, &p, 2, L, x, r, NULL, NULL, &e) == GN_OK,
              "touching pair"))
    return;
  gn_dem_stage st = { GN_DEM_SHAPE_RATE, { 9, 10, 10 }, 1.0 };
  first_step q = { 0, 0, 0, 0, 0 };
  tap_ok(gn_dem_run(d, &st, 1, first_cb, &q, &e) == 1 && q.calls == 1,
         "one step of compression");
  double dist = q.x1 - q.x0, delta = 2 - dist, E = log(0.9);
  double fn = p.kn * delta - p.gn * E * dist; /* on particle 1, along +x */
  tap_diag("affine: delta = %.6g, f_0x = %.10g, ref %.10g", delta, q.f0x, -fn);
  tap_ok(delta > 0, "the pair overlaps after one step");
  tap_near(q.f0x, -fn, 1e-12, 0,
           "f_n = k_n delta - g_n E d: the affine approach in the dashpot");
  gn_dem_free(&d);
}

/* A spinning sphere against one at rest (frictional with mu so large that
 * the contact sticks, undamped, overlap 0.01, for 0.3 t_c): the tangential
 * spring slows the spin and turns the other sphere the other way, like
 * gears; the energy is conserved to O(dt^2) (the spring stretched by the
 * predicted v(t + dt) instead of v(t + dt/2) made it O(dt)). */
static double
spin_drift(double dtf, int *mono)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.mu = 1e3;
  p.dt_factor = dtf;
  double L[3] = { 20, 20, 20 };
  double x[6] = { 9, 10, 10, 10.99, 10, 10 };
  double r[2] = { 1, 1 };
  double om[6] = { 0, 0, 1, 0, 0, 0 };
  gn_dem *d;
  gn_errctx e;
  if (gn_dem_create(&d, &p, 2, L, x, r, NULL, om, &e) != GN_OK)
    return NAN;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double e0 = o.ekin + o.epot, de = 0, prev = 1;
  *mono = 1;
  for (int k = 0; k < (int)(15 * 0.02 / dtf + 0.5); k++) {
    gn_dem_step(d, 1, &e);
    gn_dem_observe(d, &o);
    const double *w = gn_dem_omega(d);
    if (!(w[2] < prev) || !(w[5] < 0) || o.sliding != 0 || o.contacts != 1)
      *mono = 0;
    prev = w[2];
    de = fmax(de, fabs(o.ekin + o.epot - e0) / e0);
  }
  gn_dem_free(&d);
  return de;
}

static void
test_spin_contact(void)
{
  int m1, m2;
  double a = spin_drift(0.02, &m1), b = spin_drift(0.01, &m2);
  tap_ok(m1 && m2, "friction slows the spin and counter-turns the other "
                   "sphere, sticking");
  tap_diag("spinning pair: max |dE|/E = %.3e (t_c/50), %.3e (t_c/100)", a, b);
  tap_ok(a < 1e-3, "spinning pair: energy within 1e-3 at t_c/50");
  tap_ok(a / b > 3 && a / b < 5.5,
         "spinning pair: energy error second order (ratio %.2f)", a / b);
}

/* The sticking spinning pair of spin_drift, once at rest in the middle of
 * the box and once drifting at vx = 5 across the boundary x = 0 = 20
 * (Galilean invariance: the same spins), which rebuilds the neighbour list
 * every few steps: the tangential spring must survive both the periodic
 * image and the rebuilds. */
static int
spin_run(double x0, double vx, double om_out[6], double *rebuilds)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.mu = 1e3;
  double L[3] = { 20, 20, 20 };
  double x[6] = { x0, 10, 10, x0 + 1.99, 10, 10 };
  double r[2] = { 1, 1 }, v[6] = { vx, 0, 0, vx, 0, 0 };
  double om[6] = { 0, 0, 1, 0, 0, 0 };
  gn_dem *d;
  gn_errctx e;
  if (gn_dem_create(&d, &p, 2, L, x, r, v, om, &e) != GN_OK
      || gn_dem_step(d, 15, &e) != GN_OK)
    return 0;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  *rebuilds = o.rebuilds;
  memcpy(om_out, gn_dem_omega(d), 6 * sizeof *om_out);
  gn_dem_free(&d);
  return o.contacts == 1;
}

static void
test_spring_across(void)
{
  double a[6] = { 0 }, b[6] = { 0 }, ra = 0, rb = 0;
  int ok = spin_run(9, 0, a, &ra) && spin_run(19, 5, b, &rb);
  tap_diag("spin: %.0f, %.0f list builds; omega_z %.15g %.15g, %.15g %.15g", ra,
           rb, a[2], b[2], a[5], b[5]);
  tap_ok(ok && ra == 1 && rb > 3, "drifting pair: the list was rebuilt");
  tap_ok(ok && fabs(a[2] - b[2]) < 1e-10 && fabs(a[5] - b[5]) < 1e-10
             && fabs(a[5]) > 0.05,
         "same spins across the boundary and the rebuilds (spring kept)");
}

/* An overlapping pair at rest, released: the elastic energy at t = 0 is the
 * work of the force law, int_0^delta f_n = k_n delta^2/2 (linear),
 * (2/5) k_n sqrt(R*) delta^(5/2) (hertz); after the (undamped) rebound it is
 * all kinetic. */
static void
test_elastic_energy(void)
{
  for (int hz = 0; hz <= 1; hz++) {
    gn_dem_params p;
    gn_dem_params_init(&p);
    p.model = hz ? GN_DEM_MODEL_HERTZ : GN_DEM_MODEL_LINEAR;
    double L[3] = { 20, 20, 20 }, delta = 0.02;
    double x[6] = { 9, 10, 10, 11 - delta, 10, 10 };
    double r[2] = { 1, 1 };
    gn_dem *d;
    gn_errctx e;
    if (!tap_ok(gn_dem_create(&d, &p, 2, L, x, r, NULL, NULL, &e) == GN_OK,
                "released pair"))
      return;
    gn_dem_obs o;
    gn_dem_observe(d, &o);
    double ref = hz ? 0.4 * p.kn * sqrt(0.5) * pow(delta, 2.5)
                    : 0.5 * p.kn * delta * delta;
    tap_near(o.epot, ref, 1e-12, 0,
             hz ? "hertz: elastic energy at t = 0"
                : "linear: elastic energy at t = 0");
    gn_dem_step(d, 400, &e);
    gn_dem_observe(d, &o);
    tap_ok(o.contacts == 0 && o.epot == 0, "the pair separated");
    tap_near(o.ekin, ref, 1e-3, 0,
             hz ? "hertz: all kinetic after the rebound"
                : "linear: all kinetic after the rebound");
    gn_dem_free(&d);
  }
}

/* Every geometric overlap (all pairs, minimum image) is a contact the
 * kernel sees: counts the steps where they differ. */
static int
overlap_cb(gn_dem *d, void *user)
{
  int *q = user; /* steps with a miss, steps with an overlap */
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  const double *x = gn_dem_x(d), *r = gn_dem_r(d);
  size_t n = gn_dem_n(d), nov = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double d2 = 0;
      for (int a = 0; a < 3; a++) {
        double l = x[3 * i + a] - x[3 * j + a];
        l -= o.L[a] * round(l / o.L[a]);
        d2 += l * l;
      }
      nov += d2 < (r[i] + r[j]) * (r[i] + r[j]);
    }
  if ((double)nov != o.contacts)
    q[0]++;
  if (nov > 0)
    q[1]++;
  return 0;
}

/* Three spheres (centres x, radii r, velocities v or NULL) in a 12^3 box
 * through the stages st[0 .. n-1], overlap_cb on every step into q:
 * asserts that the stages ran (`what`) and that no overlap was missed by
 * the neighbour list; 1 when the stages ran. */
static int
list_run(const char *what, const double x[9], const double r[3],
         const double *v, const gn_dem_stage *st, size_t n, int q[2])
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  double L[3] = { 12, 12, 12 };
  gn_dem *d;
  gn_errctx e;
  q[0] = q[1] = 0;
  if (!tap_ok(gn_dem_create(&d, &p, 3, L, x, r, v, NULL, &e) == GN_OK,
              "%s: create", what))
    return 0;
  int ok = 1;
  for (size_t k = 0; k < n && ok; k++)
    ok = gn_dem_run(d, &st[k], 1, overlap_cb, q, &e) == GN_OK;
  tap_ok(ok, "%s", what);
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  tap_diag("%s: %.0f list builds", what, o.rebuilds);
  tap_ok(q[0] == 0, "no overlap missed by the neighbour list (%d steps)", q[0]);
  gn_dem_free(&d);
  return ok;
}

/* The neighbour list after an expansion of the box.  The list is built at
 * L = 12 with two small spheres (r = 0.5) 1.16 apart, just outside their
 * cut-off r_i + r_j + skin = 1.15, and one large sphere (r = 1) far away;
 * the box grows by 1.5 (the pair is then 1.74 apart, its list margin
 * 1.5 * 1.15 - 1 = 0.725), then the pair closes at relative speed 0.1.  A
 * margin taken from the largest pair (1.5 * 2.15 - 2 = 1.225) lets the pair
 * overlap by up to 0.08 before the list is rebuilt: a missed contact. */
static void
test_list_expansion(void)
{
  double x[9] = { 2, 2, 2, 6 - 0.58, 6, 6, 6 + 0.58, 6, 6 };
  double r[3] = { 1, 0.5, 0.5 };
  double v[9] = { 0, 0, 0, 0.05, 0, 0, -0.05, 0, 0 };
  gn_dem_stage st[2] = { { GN_DEM_SHAPE_RATE, { 18, 18, 18 }, 0.2 },
                         { GN_DEM_SHAPE_HOLD, { 0, 0, 0 }, 9.0 } };
  int q[2];
  if (list_run("expansion, then the pair closes", x, r, v, st, 2, q))
    tap_ok(q[1] > 20, "the pair collided (%d steps in contact)", q[1]);
}

/* The neighbour list under compression: two large spheres (r = 1) at rest
 * 2.16 apart, just outside their cut-off 2 + skin = 2.15 (skin 0.3 r_min,
 * r_min = 0.5 from a third sphere far away), the box shrunk by 0.9 along
 * x: the pair is carried into contact (1.944 apart) by the affine map
 * alone.  The list margin 0.9 * 2.15 - 2 < 0 asks for a rebuild; that of
 * the smallest pair (0.9 * 1.15 - 1 > 0) would miss the contact. */
static void
test_list_compression(void)
{
  double x[9] = { 6 - 1.08, 6, 6, 6 + 1.08, 6, 6, 2, 2, 2 };
  double r[3] = { 1, 1, 0.5 };
  gn_dem_stage st = { GN_DEM_SHAPE_RATE, { 10.8, 12, 12 }, 1.0 };
  int q[2];
  if (list_run("compression along x", x, r, NULL, &st, 1, q))
    tap_ok(q[1] > 0, "the pair was carried into contact (%d steps)", q[1]);
}

static void
test_errors(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  gn_dem *d = NULL;
  gn_errctx e;
  double L[3] = { 4, 20, 20 }, x[3] = { 1, 1, 1 }, r[1] = { 1 };
  tap_ok(gn_dem_create(&d, &p, 1, L, x, r, NULL, NULL, &e) == GN_EDOM
             && d == NULL,
         "box too small: GN_EDOM (%s)", e.msg);
  L[0] = 20;
  p.kn = -1;
  tap_ok(gn_dem_create(&d, &p, 1, L, x, r, NULL, NULL, &e) == GN_EINVAL,
         "k_n < 0: GN_EINVAL");
  gn_dem_params_init(&p);
  r[0] = 0;
  tap_ok(gn_dem_create(&d, &p, 1, L, x, r, NULL, NULL, &e) == GN_EINVAL,
         "r = 0: GN_EINVAL");
  gn_dem_gas g = { 100, 1.0, 1.5, NULL, 0.5, 1.0, 1 };
  tap_ok(gn_dem_create_gas(&d, &p, &g, &e) == GN_EDOM,
         "gas too dense for the lattice: GN_EDOM");
  double rr[4];
  tap_ok(gn_dem_radii_uniform(4, 1.0, 0.5, 1, rr) == GN_EDOM, "w < 1: EDOM");
  double *big = malloc(4000 * sizeof *big);
  gn_dem_radii_uniform(4000, 1.0, 3.0, 5, big);
  double mn = 1e9, mx = 0, mean = 0;
  for (int k = 0; k < 4000; k++) {
    mn = big[k] < mn ? big[k] : mn;
    mx = big[k] > mx ? big[k] : mx;
    mean += big[k] / 4000;
  }
  /* r uniform on [0.5, 1.5]: sd of the mean 0.2887/sqrt(4000) = 0.0046 */
  tap_ok(mn >= 0.5 && mx <= 1.5 && fabs(mean - 1) < 0.02 && mx / mn > 2.9,
         "uniform radii in [rmin, w rmin], mean <r> (%.4f, %.4f..%.4f)", mean,
         mn, mx);
  free(big);
  gn_dem_model m;
  tap_ok(gn_dem_model_parse("hertz", &m) == GN_OK && m == GN_DEM_MODEL_HERTZ
             && gn_dem_model_parse("hooke", &m) == GN_EINVAL,
         "model names");
}

/* A relaxed frictionless packing of 150 spheres at nu (w = 1.5): a gas
 * compressed by Eq. 1 over 4000 steps, then relaxed for 3000.  With q,
 * overlap_cb watches every 20th step of the compression.  GN_OK with *d,
 * or the status with *d NULL and the message in e. */
static int
packing(double nu, double gb, int q[2], gn_dem **d, gn_errctx *e)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.gn = 1000;
  p.gb = gb;
  gn_dem_gas g = { 150, 1.0, 1.5, NULL, 0.2, 0.5, 3 };
  int rc = gn_dem_create_gas(d, &p, &g, e);
  if (rc != GN_OK)
    return rc;
  gn_dem_obs o;
  gn_dem_observe(*d, &o);
  double s = cbrt(o.nu / nu);
  gn_dem_stage st = { GN_DEM_SHAPE_COSINE,
                      { o.L[0] * s, o.L[1] * s, o.L[2] * s },
                      4000 * o.dt };
  gn_dem_stage relax = { GN_DEM_SHAPE_HOLD, { 0, 0, 0 }, 3000 * o.dt };
  if ((rc = gn_dem_run(*d, &st, q ? 20 : 0, q ? overlap_cb : NULL, q, e))
          != GN_OK
      || (rc = gn_dem_run(*d, &relax, 0, NULL, NULL, e)) != GN_OK)
    gn_dem_free(d);
  return rc;
}

static gn_dem *
make_packing(double nu, double gb)
{
  gn_dem *d = NULL;
  gn_errctx e;
  packing(nu, gb, NULL, &d, &e);
  return d;
}

/* A tiny packing compressed isotropically above jamming: nu reached, C > 4,
 * and granum state's stress equals the kernel's. */
static void
test_packing(void)
{
  gn_dem *d = NULL;
  gn_errctx e;
  int q[2] = { 0, 0 };
  double nu_t = 0.75;
  int rc = packing(nu_t, 2000, q, &d, &e);
  tap_ok(rc == GN_OK, "packing gas, compression, relaxation (%s)",
         rc ? e.msg : "ok");
  if (!d)
    return;
  tap_ok(q[0] == 0 && q[1] > 0,
         "compression: no overlap missed by the neighbour list (%d of %d)",
         q[0], q[1]);
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  tap_near(o.nu, nu_t, 1e-12, 0, "target nu = 0.75 reached");
  tap_diag("packing: C = %.3f p = %.4g Ekin/Epot = %.3g", o.C, o.p,
           o.ekin / o.epot);
  gn_snapshot sn;
  gn_snapshot_init(&sn);
  tap_ok(gn_dem_snapshot(d, &sn, &e) == GN_OK, "snapshot");
  gn_state_opts so;
  gn_state_opts_init(&so);
  gn_state_work w;
  memset(&w, 0, sizeof w);
  gn_state stt;
  tap_ok(gn_state_compute(&sn, &so, &w, &stt, &e) == GN_OK, "gn_state");
  tap_ok(stt.C > 4 && stt.Cstar > 4, "C = %.3f, C* = %.3f > 4 above jamming",
         stt.C, stt.Cstar);
  tap_near(stt.nu, o.nu, 1e-13, 0, "state nu = kernel nu");
  tap_near(stt.C, o.C, 0, 0, "state C = kernel C");
  double maxd = 0, scale = fabs(o.p);
  for (int k = 0; k < 9; k++)
    maxd = tu_maxerr(maxd, fabs(stt.sigma[k] - o.sigma[k]));
  tap_ok(maxd <= 1e-12 * scale,
         "state stress = kernel virial (max diff %.3g "
         "of p = %.6g)",
         maxd, scale);
  /* through the native writer and reader: the same */
  char path[] = "/tmp/granum-test-dem-XXXXXX";
  int fd = mkstemp(path);
  if (fd >= 0) {
    gn_io_writer *wr;
    int ok = gn_io_writer_open(&wr, GN_IO_FORMAT_NATIVE, path, &e) == GN_OK
             && gn_io_writer_put(wr, &sn, &e) == GN_OK
             && gn_io_writer_close(&wr, 1, &e) == GN_OK;
    gn_io_reader_opts ro;
    gn_io_reader_opts_init(&ro);
    ro.format = GN_IO_FORMAT_NATIVE;
    ro.path = path;
    gn_io_reader *rd;
    gn_snapshot s2;
    gn_snapshot_init(&s2);
    gn_state st2;
    ok = ok && gn_io_reader_open(&rd, &ro, &e) == GN_OK;
    ok = ok && gn_io_reader_next(rd, &s2, &e) == GN_OK;
    if (ok)
      gn_io_reader_close(&rd);
    ok = ok && gn_state_compute(&s2, &so, &w, &st2, &e) == GN_OK;
    tap_ok(ok && memcmp(st2.sigma, stt.sigma, sizeof st2.sigma) == 0
               && st2.C == stt.C,
           "native dump read back: the same state bit for bit");
    gn_snapshot_free(&s2);
    remove(path);
    close(fd);
  }
  gn_snapshot_free(&sn);
  gn_state_work_free(&w);
  gn_dem_free(&d);
}

/* Stability (gn_dem.h): a time step beyond t_c/2 is refused; a run that
 * blows up stops with GN_EDOM and a message naming the step. */
static void
test_stability(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  double L[3] = { 20, 20, 20 }, x[6] = { 9, 10, 10, 11.05, 10, 10 };
  double r[2] = { 1, 1 }, v[6] = { 0.5, 0, 0, -0.5, 0, 0 };
  double ms = 0.5 * p.density * 4.0 / 3.0 * M_PI, tc;
  gn_dem_contact_time(&p, ms, 0.5, &tc);
  gn_dem *d = NULL;
  gn_errctx e;
  p.dt = 0.51 * tc;
  tap_ok(gn_dem_create(&d, &p, 2, L, x, r, v, NULL, &e) == GN_EDOM
             && strstr(e.msg, "t_c/2"),
         "dt = 0.51 t_c refused: %s", e.msg);
  p.dt = 0.5 * tc;
  tap_ok(gn_dem_create(&d, &p, 2, L, x, r, v, NULL, &e) == GN_OK,
         "dt = t_c/2 accepted");
  gn_dem_free(&d);
  /* an overlap beyond max_overlap r_min: a fast collision (closing at
   * 1.5, the overlap would reach v0 sqrt(m_s/k) = 0.31 undamped) */
  gn_dem_params_init(&p);
  p.max_overlap = 0.2;
  double vf[6] = { 0.75, 0, 0, -0.75, 0, 0 };
  int rc = GN_OK;
  if (gn_dem_create(&d, &p, 2, L, x, r, vf, NULL, &e) == GN_OK) {
    rc = gn_dem_step(d, 1000, &e);
    gn_dem_obs o;
    gn_dem_observe(d, &o);
    char want[32];
    snprintf(want, sizeof want, "step %ld:", o.step);
    tap_ok(rc == GN_EDOM && strstr(e.msg, "max_overlap") && strstr(e.msg, want)
               && o.max_overlap > 0.2 && o.max_overlap < 0.22,
           "overlap %.3g > 0.2 r_min stops the run: %s", o.max_overlap, e.msg);
    /* the failed step's state is not written: its positions are of step
     * N, the pair forces stored of an earlier one */
    gn_snapshot sn;
    gn_snapshot_init(&sn);
    gn_errctx e2;
    gn_errctx_clear(&e2);
    snprintf(want, sizeof want, "step %ld failed", o.step);
    tap_ok(gn_dem_snapshot(d, &sn, &e2) == GN_EDOM && strstr(e2.msg, want)
               && sn.n == 0 && sn.m == 0,
           "after the failed step no snapshot (nothing of it leaks): %s",
           e2.msg);
    gn_snapshot_free(&sn);
    gn_errctx_clear(&e2);
    tap_ok(gn_dem_checkpoint_write(d, "/nonexistent-dir/x.ck", &e2) == GN_EDOM
               && strstr(e2.msg, want),
           "... nor a checkpoint: %s", e2.msg);
    gn_dem_free(&d);
  } else {
    tap_ok(0, "overlap test: create");
  }
  /* non-finite: a velocity that overflows the position in one step
   * (k_n small, so that dt = t_c/50 is large) */
  gn_dem_params_init(&p);
  p.kn = 1e-3;
  p.density = 1;
  double vn[6] = { 1e308, 0, 0, 0, 0, 0 };
  if (gn_dem_create(&d, &p, 2, L, x, r, vn, NULL, &e) == GN_OK) {
    rc = gn_dem_step(d, 3, &e);
    tap_ok(rc == GN_EDOM && strstr(e.msg, "step 1:")
               && strstr(e.msg, "non-finite") && strstr(e.msg, "particle 1"),
           "non-finite position at step 1 stops the run: %s", e.msg);
    gn_dem_free(&d);
  } else {
    tap_ok(0, "non-finite test: create");
  }
  /* moved more than r_min in one step */
  double vm[6] = { 0, 0, 0, 0, 3e2, 0 };
  if (gn_dem_create(&d, &p, 2, L, x, r, vm, NULL, &e) == GN_OK) {
    rc = gn_dem_step(d, 3, &e);
    tap_ok(rc == GN_EDOM && strstr(e.msg, "step 1:")
               && strstr(e.msg, "moved more than r_min")
               && strstr(e.msg, "particle 2"),
           "a jump of v dt = %.3g > r_min stops the run: %s",
           3e2 * 0.02 * M_PI * sqrt(0.5 * 4.0 / 3.0 * M_PI / 1e-3), e.msg);
    gn_dem_free(&d);
  } else {
    tap_ok(0, "jump test: create");
  }
}

/* Mass-scaled damping (GN_DEM_DAMPING_MASS): a head-on collision of unequal
 * spheres (r 1 and 0.6) with gamma_n = 2 is the same collision as with the
 * viscosity g_n = m* gamma_n of that pair (to round-off: the dashpot
 * m* gamma_n computed per pair), and its restitution is near the closed
 * form e = exp(-pi eta/omega), eta = gamma_n/2, omega^2 = k_n/m* - eta^2. */
static double
unequal_pair(const gn_dem_params *p, double *tcout)
{
  double L[3] = { 20, 20, 20 }, x[6] = { 8.95, 10, 10, 10.65, 10, 10 };
  double r[2] = { 1, 0.6 }, v[6] = { 0.05, 0, 0, -0.05, 0, 0 };
  gn_dem *d;
  gn_errctx e;
  if (gn_dem_create(&d, p, 2, L, x, r, v, NULL, &e) != GN_OK)
    return NAN;
  gn_dem_step(d, (long)(3.0 / p->dt), &e);
  const double *vv = gn_dem_v(d);
  double eg = -(vv[0] - vv[3]) / 0.1;
  (void)tcout;
  gn_dem_free(&d);
  return eg;
}

static void
test_mass_damping(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  double m1 = p.density * 4.0 / 3.0 * M_PI, m2 = m1 * 0.216;
  double ms = m1 * m2 / (m1 + m2), eta = 1.0;
  double w = sqrt(p.kn / ms - eta * eta), eref = exp(-M_PI * eta / w);
  p.sort = 0;
  p.dt = M_PI / w / 100;
  p.damping = GN_DEM_DAMPING_MASS;
  p.gn = 2;
  double em = unequal_pair(&p, NULL);
  p.damping = GN_DEM_DAMPING_VISCOSITY;
  p.gn = 2 * ms;
  double ev = unequal_pair(&p, NULL);
  tap_diag("e = %.12f (mass), %.12f (viscosity m* gamma), closed form %.8f", em,
           ev, eref);
  tap_near(em, ev, 1e-13, 0, "mass damping = viscosity m* gamma_n of the pair");
  tap_near(em, eref, 2e-3, 0, "e near exp(-pi eta/omega) with eta = gamma_n/2");
}

/* Mean min-image distance between rows k and k + 1 over the box length
 * (cubic box L). */
static double
row_gap(const gn_dem *d, double L)
{
  const double *x = gn_dem_x(d);
  size_t n = gn_dem_n(d);
  double sum = 0;
  for (size_t k = 0; k + 1 < n; k++) {
    double s2 = 0;
    for (int c = 0; c < 3; c++) {
      double t = x[3 * k + c] - x[3 * (k + 1) + c];
      t -= L * nearbyint(t / L);
      s2 += t * t;
    }
    sum += sqrt(s2);
  }
  return sum / (double)(n - 1) / L;
}

/* Compress d from nu 0.2 to 0.62 (a constant-rate stage of 12 time
 * units) and hold it 200 steps; *o observed after. */
static int
compress_hold(gn_dem *d, gn_dem_obs *o, gn_errctx *e)
{
  gn_dem_observe(d, o);
  gn_dem_stage st = { GN_DEM_SHAPE_RATE, { 0, 0, 0 }, 12.0 };
  for (int a = 0; a < 3; a++)
    st.L1[a] = o->L[a] * cbrt(0.2 / 0.62);
  int rc = gn_dem_run(d, &st, 0, NULL, NULL, e);
  if (rc == GN_OK)
    rc = gn_dem_step(d, 200, e);
  gn_dem_observe(d, o);
  return rc;
}

/* The largest differences of position (periodic, box side L), velocity and
 * angular velocity between the same particles (by gn_dem_id) of a and b;
 * -1 (nothing set) when out of memory. */
static int
state_diff(const gn_dem *a, const gn_dem *b, double L, double *dx, double *dv,
           double *dw)
{
  size_t n = gn_dem_n(a);
  const size_t *ia = gn_dem_id(a), *ib = gn_dem_id(b);
  const double *xa = gn_dem_x(a), *xb = gn_dem_x(b), *va = gn_dem_v(a),
               *vb = gn_dem_v(b), *wa = gn_dem_omega(a), *wb = gn_dem_omega(b);
  size_t *row = malloc(n * sizeof *row);
  if (!row)
    return -1;
  for (size_t i = 0; i < n; i++)
    row[ib[i]] = i;
  *dx = *dv = *dw = 0;
  for (size_t i = 0; i < n; i++) {
    size_t j = row[ia[i]];
    for (int c = 0; c < 3; c++) {
      double t = xa[3 * i + c] - xb[3 * j + c];
      t -= L * nearbyint(t / L);
      *dx = tu_maxerr(*dx, fabs(t));
      *dv = tu_maxerr(*dv, fabs(va[3 * i + c] - vb[3 * j + c]));
      *dw = tu_maxerr(*dw, fabs(wa[3 * i + c] - wb[3 * j + c]));
    }
  }
  free(row);
  return 0;
}

/* The particles' order does not change the physics, and the sort does
 * order them.  A frictional gas (400 particles, shuffled lattice sites)
 * compressed from nu 0.2 to 0.62 and held, with re-sorting at each list
 * build (the default) and without: the scene must have contacts, sliding
 * and spinning particles and list builds (so that a sort that dropped or
 * misplaced a velocity, spin or carried spring would show); then the same
 * state particle by particle (through gn_dem_id) to round-off (the force
 * sums in another order).  Order: the mean distance between consecutive
 * rows over L is 0.4803 for rows in random order (the mean |x| of x
 * uniform in the cube [-1/2, 1/2]^3, 0.480295978 by mpmath quadrature):
 * the unsorted run must stay near it, the sorted one (rows along the Z
 * curve of cells >= 2 r_max + skin, L/5 here: 0.19 L measured) below
 * half of it (the random order's mean has a standard error 0.008 L). */
/* A run of many steps in one gn_dem_step call (the steps nobody observes
 * leave their second half-kick to the next step's first half) against the
 * same steps one call each (every step's kick done at once): the same state
 * bit for bit, in granum's and LAMMPS's conventions (reference: the
 * unfused step itself). */
static void
test_step_split(void)
{
  for (int lm = 0; lm < 2; lm++) {
    gn_dem_params p;
    gn_dem_params_init(&p);
    p.mu = 0.5;
    p.gn = 1000;
    p.gbr = 50;
    p.lammps = lm;
    gn_dem *d[2] = { NULL, NULL };
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_dem_gas g = { 400, 1.0, 1.5, NULL, 0.2, 0.2, 5 };
    gn_dem_obs o[2];
    if (!tap_ok(gn_dem_create_gas(&d[0], &p, &g, &e) == GN_OK
                    && compress_hold(d[0], &o[0], &e) == GN_OK
                    && gn_dem_clone(&d[1], d[0], &e) == GN_OK,
                "lammps %d: compressed, held and cloned%s%s", lm,
                e.msg[0] ? ": " : "", e.msg))
      goto out;
    int rc = gn_dem_step(d[0], 300, &e);
    for (int k = 0; k < 300 && rc == GN_OK; k++)
      rc = gn_dem_step(d[1], 1, &e);
    if (!tap_ok(rc == GN_OK, "lammps %d: 300 steps both ways%s%s", lm,
                e.msg[0] ? ": " : "", e.msg))
      goto out;
    gn_dem_observe(d[0], &o[0]);
    gn_dem_observe(d[1], &o[1]);
    size_t n = gn_dem_n(d[0]);
    int same = n == gn_dem_n(d[1]) && o[0].contacts == o[1].contacts;
    const double *(*view[4])(const gn_dem *)
        = { gn_dem_x, gn_dem_v, gn_dem_omega, gn_dem_force };
    double vmax = 0;
    for (int q = 0; q < 4; q++)
      same = same
             && memcmp(view[q](d[0]), view[q](d[1]), 3 * n * sizeof(double))
                    == 0;
    for (size_t i = 0; i < 3 * n; i++)
      vmax = tu_maxerr(vmax, fabs(gn_dem_omega(d[0])[i]));
    tap_ok(o[0].contacts > 500 && vmax > 1e-4 && isfinite(vmax),
           "lammps %d: the scene has contacts (%g) and spin (%.3g)", lm,
           o[0].contacts, vmax);
    tap_ok(same,
           "lammps %d: 300 steps in one call = 300 calls of one step, bit "
           "for bit (x, v, omega, f)",
           lm);
  out:
    gn_dem_free(&d[0]);
    gn_dem_free(&d[1]);
  }
}

static void
test_sort(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.mu = 0.5;
  p.gn = 1000;
  gn_dem *d[2] = { NULL, NULL };
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_dem_gas g = { 400, 1.0, 1.5, NULL, 0.2, 0.2, 3 };
  gn_dem_obs o[2];
  double maxw[2] = { 0, 0 };
  for (int k = 0; k < 2; k++) {
    p.sort = k == 0;
    if (!tap_ok(gn_dem_create_gas(&d[k], &p, &g, &e) == GN_OK, "%s gas",
                k ? "unsorted" : "sorted"))
      goto out;
    if (!tap_ok(compress_hold(d[k], &o[k], &e) == GN_OK,
                "compressed and held, %s%s%s", k ? "unsorted" : "sorted",
                e.msg[0] ? ": " : "", e.msg))
      goto out;
    const double *w = gn_dem_omega(d[k]);
    for (size_t i = 0; i < 3 * gn_dem_n(d[k]); i++)
      maxw[k] = tu_maxerr(maxw[k], fabs(w[i]));
  }
  tap_ok(o[0].contacts > 500 && o[0].sliding > 0 && o[0].rebuilds > 2
             && maxw[0] > 1e-3 && isfinite(maxw[0]),
         "the scene has contacts (%g), sliding (%g), spin (%.3g) and builds "
         "(%g)",
         o[0].contacts, o[0].sliding, maxw[0], o[0].rebuilds);
  double L = o[0].L[0];
  const size_t *id = gn_dem_id(d[0]), *idb = gn_dem_id(d[1]);
  size_t moved = 0, badid = 0, n = gn_dem_n(d[0]);
  for (size_t k = 0; k < n; k++) {
    moved += id[k] != k;
    badid += idb[k] != k;
  }
  tap_ok(moved > n / 2 && badid == 0,
         "rows re-sorted (%zu of %zu moved), unsorted kept", moved, n);
  double dx = NAN, dv = NAN, dw = NAN;
  state_diff(d[0], d[1], L, &dx, &dv, &dw);
  tap_ok(dx < 1e-10 && dv < 1e-8 && dw < 1e-8,
         "same state sorted and unsorted (dx %.2g, dv %.2g, domega %.2g)", dx,
         dv, dw);
  tap_ok(o[1].contacts == o[0].contacts && o[1].rebuilds == o[0].rebuilds,
         "the same contacts (%g) and builds (%g) sorted and unsorted",
         o[1].contacts, o[1].rebuilds);
  double gs = row_gap(d[0], L), gu = row_gap(d[1], L);
  tap_ok(fabs(gu - 0.480295978) < 0.048,
         "unsorted: consecutive rows %.4f L apart (random order 0.4803 L)", gu);
  tap_ok(gs < 0.25 && gs > 0,
         "sorted: consecutive rows %.4f L apart (< 0.25 L, half of random)",
         gs);
out:
  for (int k = 0; k < 2; k++)
    gn_dem_free(&d[k]);
}

/* Threads (gn_dem_set_threads): the bounds refused; a frictional gas
 * (800 particles) compressed from nu 0.2 to 0.62 and held (list builds,
 * contacts, the affine instances of the force loop) with 3 threads twice
 * from the same start repeats itself bit for bit (positions, velocities,
 * angular velocities, forces, contact count); against the serial kernel
 * (1 thread: the reference, the force sums in one order) the same state
 * particle by particle to round-off, the same contacts and list builds;
 * 2 threads likewise.  Without OpenMP only 1 is accepted. */
static void
test_threads(void)
{
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.mu = 0.5;
  p.gn = 1000;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_dem_gas g = { 800, 1.0, 1.5, NULL, 0.2, 0.2, 5 };
  gn_dem *d[4] = { NULL, NULL, NULL, NULL };
  static const int nt[4] = { 1, 3, 3, 2 };
  for (int k = 0; k < 4; k++)
    if (!tap_ok(gn_dem_create_gas(&d[k], &p, &g, &e) == GN_OK, "gas %d", k))
      goto out;
  tap_ok(gn_dem_set_threads(d[0], 0, &e) == GN_EINVAL
             && gn_dem_set_threads(d[0], GN_DEM_MAX_THREADS + 1, &e)
                    == GN_EINVAL
             && gn_dem_get_threads(d[0]) == 1,
         "threads 0 and max + 1 refused, 1 kept");
  if (!gn_dem_threads_available()) {
    tap_ok(gn_dem_set_threads(d[1], 2, &e) == GN_EINVAL,
           "without OpenMP: 2 threads refused (%s)", e.msg);
    tap_skip("built without OpenMP: no threaded runs");
    goto out;
  }
  for (int k = 1; k < 4; k++)
    if (!tap_ok(gn_dem_set_threads(d[k], nt[k], &e) == GN_OK
                    && gn_dem_get_threads(d[k]) == nt[k],
                "%d threads set", nt[k]))
      goto out;
  gn_dem_obs o[4];
  for (int k = 0; k < 4; k++) {
    gn_errctx_clear(&e);
    if (!tap_ok(compress_hold(d[k], &o[k], &e) == GN_OK,
                "compressed and held, %d threads%s%s", nt[k],
                e.msg[0] ? ": " : "", e.msg))
      goto out;
  }
  size_t n = gn_dem_n(d[0]);
  int same = o[1].contacts == o[2].contacts;
  const double *(*view[4])(const gn_dem *)
      = { gn_dem_x, gn_dem_v, gn_dem_omega, gn_dem_force };
  for (int q = 0; q < 4; q++)
    same = same
           && memcmp(view[q](d[1]), view[q](d[2]), 3 * n * sizeof(double)) == 0;
  tap_ok(same, "3 threads, twice: the same state bit for bit");
  tap_ok(o[0].contacts > 1000 && o[0].rebuilds > 2,
         "the scene has contacts (%g) and list builds (%g)", o[0].contacts,
         o[0].rebuilds);
  for (int k = 1; k < 4; k += 2) {
    double dx = NAN, dv = NAN, dw = NAN;
    if (state_diff(d[0], d[k], o[0].L[0], &dx, &dv, &dw) != 0)
      break;
    tap_ok(dx < 1e-10 && dw < 1e-8,
           "%d threads = 1 thread to round-off (dx %.2g, domega %.2g)", nt[k],
           dx, dw);
    tap_ok(o[k].contacts == o[0].contacts && o[k].rebuilds == o[0].rebuilds,
           "%d threads: the same contacts (%g) and builds (%g) as 1", nt[k],
           o[k].contacts, o[k].rebuilds);
  }
out:
  for (int k = 0; k < 4; k++)
    gn_dem_free(&d[k]);
}

/* ------------------------------------------------------ controlled stages */

/* eps(t) of gn_dem_control_strain at chosen points against the formulas of
 * gn_dem.h written out here, its rate against a centred difference, and
 * the largest rate against a dense scan. */
static void
test_control_strain(void)
{
  gn_dem_control c;
  gn_dem_control_init(&c);
  c.amplitude = 0.1;
  c.period = 2.0;
  double eps, rate, maxerr = 0, maxrate_err = 0;
  static const gn_dem_wave waves[2]
      = { GN_DEM_WAVE_LINEAR, GN_DEM_WAVE_COSINE };
  static const gn_dem_cycle cyc[3]
      = { GN_DEM_CYCLE_LOAD, GN_DEM_CYCLE_LOAD_UNLOAD, GN_DEM_CYCLE_SYMMETRIC };
  for (int w = 0; w < 2; w++)
    for (int k = 0; k < 3; k++) {
      c.wave = waves[w];
      c.cycle = cyc[k];
      c.cycles = k == 0 ? 1 : 3;
      double dur = gn_dem_control_duration(&c), scan = 0;
      for (int q = 0; q <= 4000; q++) {
        double t = dur * q / 4000.0, f = t / 2.0 - floor(t / 2.0), ref;
        if (q == 4000)
          f = k == 0 ? 1 : 0;
        if (k == 0)
          ref = w ? 0.05 * (1 - cos(M_PI * t / 2)) : 0.1 * t / 2;
        else if (k == 1)
          ref = w ? 0.05 * (1 - cos(2 * M_PI * f))
                  : 0.1 * (1 - fabs(1 - 2 * f));
        else if (w)
          ref = 0.1 * sin(2 * M_PI * f);
        else
          ref = f < 0.25   ? 0.4 * f
                : f < 0.75 ? 0.1 * (2 - 4 * f)
                           : 0.4 * f - 0.4;
        gn_dem_control_strain(&c, t, &eps, &rate);
        maxerr = tu_maxerr(maxerr, fabs(eps - ref));
        scan = tu_maxerr(scan, fabs(rate));
        if (q > 0 && q < 4000 && fmod(4.0 * t / 2.0, 1.0) > 0.01
            && fmod(4.0 * t / 2.0, 1.0) < 0.99) {
          double h = 1e-6, ep, em, r2;
          gn_dem_control_strain(&c, t + h, &ep, &r2);
          gn_dem_control_strain(&c, t - h, &em, &r2);
          double fd = (ep - em) / (2 * h);
          maxrate_err = tu_maxerr(maxrate_err, fabs(fd - rate));
        }
      }
      double mr = gn_dem_control_max_rate(&c);
      tap_ok(fabs(scan - mr) <= 1e-5 * mr,
             "%s %s: largest rate %.10g = scan %.10g", gn_dem_wave_name(c.wave),
             gn_dem_cycle_name(c.cycle), mr, scan);
      tap_ok(dur == (k == 0 ? 2.0 : 6.0), "duration %g", dur);
    }
  tap_ok(maxerr < 1e-15, "eps(t) = the closed forms (max error %.3g)", maxerr);
  tap_ok(maxrate_err < 1e-7, "deps/dt = centred difference (max %.3g)",
         maxrate_err);
  gn_dem_control_strain(&c, 100.0, &eps, &rate);
  tap_ok(eps == 0 && rate == 0, "held at 0 after whole cycles");
  c.cycle = GN_DEM_CYCLE_LOAD;
  c.cycles = 2;
  tap_ok(gn_dem_control_strain(&c, 0.5, &eps, &rate) == GN_EINVAL
             && isnan(gn_dem_control_duration(&c)),
         "load with 2 cycles: GN_EINVAL");
  c.cycles = 1;
  c.period = 0;
  tap_ok(gn_dem_control_strain(&c, 0.5, &eps, &rate) == GN_EINVAL,
         "period 0: GN_EINVAL");
  double D[3];
  tap_ok(gn_dem_mode_direction("D3", D) == GN_OK && D[0] == 0.5 && D[1] == 0.5
             && D[2] == -1,
         "d3 = (1/2, 1/2, -1)");
  tap_ok(gn_dem_mode_direction("d2", D) == GN_OK && D[0] == 1 && D[1] == 0
             && D[2] == -1,
         "d2 = (1, 0, -1) (kumar-2014 §3.4)");
  tap_ok(gn_dem_mode_direction("d4", D) == GN_EINVAL, "d4: GN_EINVAL");
  gn_dem_cycle cy;
  gn_dem_wave wv;
  gn_dem_axis ax;
  tap_ok(gn_dem_cycle_parse("Load-Unload", &cy) == GN_OK
             && cy == GN_DEM_CYCLE_LOAD_UNLOAD
             && gn_dem_wave_parse("cos", &wv) == GN_OK
             && wv == GN_DEM_WAVE_COSINE
             && gn_dem_axis_parse("pressure", &ax) == GN_OK
             && ax == GN_DEM_AXIS_PRESSURE && gn_dem_axis_parse("x", &ax)
             && !gn_dem_cycle_name((gn_dem_cycle)7),
         "names of cycles, waves and axes");
}

typedef struct {
  double t0, Lz0, lo, hi;
  long n;
} cyc_probe;

static int
cyc_cb(gn_dem *d, void *user)
{
  cyc_probe *q = user;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double eps = log(q->Lz0 / o.L[2]); /* D_z = -1 */
  if (eps > q->hi)
    q->hi = eps;
  if (eps < q->lo)
    q->lo = eps;
  q->n++;
  return 0;
}

typedef struct {
  double L0[3], D[3], A, T, t0, V0;
  double maxerr, maxverr;
  double sig_peak[9], eps_peak;
  long calls;
} ctl_probe;

/* every step: the box against L_a(0) exp(D_a eps(t)) with eps = A (1 -
 * cos(2 pi t/T))/2 (load-unload, cosine) computed here, and the volume */
static int
ctl_cb(gn_dem *d, void *user)
{
  ctl_probe *q = user;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double t = o.time - q->t0, f = t / q->T - floor(t / q->T);
  double eps = 0.5 * q->A * (1 - cos(2 * M_PI * f));
  for (int a = 0; a < 3; a++) {
    double ref = q->L0[a] * exp(q->D[a] * eps);
    double err = fabs(o.L[a] - ref) / ref;
    if (err > q->maxerr)
      q->maxerr = err;
  }
  double ve = fabs(o.volume / q->V0 - 1);
  if (ve > q->maxverr)
    q->maxverr = ve;
  if (eps > q->eps_peak) {
    q->eps_peak = eps;
    memcpy(q->sig_peak, o.sigma, sizeof o.sigma);
  }
  q->calls++;
  return 0;
}

/* D2 and D3 (kumar-2014 §3.4): the box follows the closed form exactly,
 * the volume is conserved, it returns to its lengths after the cycle, and
 * the packing answers with sigma_zz > sigma_xx at the peak (compression
 * along z; a deviatoric response that could have either sign). */
static void
test_deviatoric(void)
{
  gn_dem *d0 = make_packing(0.70, 100);
  if (!tap_ok(d0 != NULL, "packing for the deviatoric modes"))
    return;
  static const char *const modes[2] = { "d2", "d3" };
  for (int m = 0; m < 2; m++) {
    gn_dem_obs o;
    gn_dem_observe(d0, &o);
    gn_dem_control c;
    gn_dem_control_init(&c);
    gn_dem_mode_direction(modes[m], c.D);
    c.amplitude = 0.05;
    c.period = 3000 * o.dt;
    c.cycle = GN_DEM_CYCLE_LOAD_UNLOAD;
    c.wave = GN_DEM_WAVE_COSINE;
    ctl_probe q;
    memset(&q, 0, sizeof q);
    memcpy(q.L0, o.L, sizeof q.L0);
    memcpy(q.D, c.D, sizeof q.D);
    q.A = c.amplitude;
    q.T = c.period;
    q.t0 = o.time;
    q.V0 = o.volume;
    double p0 = o.p;
    gn_errctx e;
    /* a checkpoint copy of the packing, so that both modes start from it */
    char path[] = "/tmp/granum-test-dem-ctl-XXXXXX";
    int fd = mkstemp(path);
    gn_dem *d = NULL;
    if (fd < 0 || gn_dem_checkpoint_write(d0, path, &e) != GN_OK
        || gn_dem_checkpoint_read(&d, path, &e) != GN_OK) {
      tap_ok(0, "checkpoint copy");
      if (fd >= 0)
        close(fd), remove(path);
      continue;
    }
    close(fd);
    remove(path);
    int rc = gn_dem_run_control(d, &c, 1, ctl_cb, &q, &e);
    tap_ok(rc == GN_OK, "%s: run (%s)", modes[m], rc ? e.msg : "ok");
    tap_ok(q.calls == 3000, "%s: %ld steps", modes[m], q.calls);
    tap_ok(q.maxerr < 1e-14,
           "%s: L_a(t) = L_a(0) exp(D_a eps(t)) at every step (max rel. "
           "error %.3g)",
           modes[m], q.maxerr);
    tap_ok(q.maxverr < 1e-14, "%s: volume conserved (max |V/V0 - 1| %.3g)",
           modes[m], q.maxverr);
    gn_dem_observe(d, &o);
    tap_ok(o.L[0] == q.L0[0] && o.L[1] == q.L0[1] && o.L[2] == q.L0[2],
           "%s: back to the initial box exactly", modes[m]);
    double sx = q.sig_peak[0], sz = q.sig_peak[8];
    tap_ok(isfinite(sx) && sz > sx && sz - sx > 0.05 * p0,
           "%s: at eps = %.3g sigma_zz %.5g > sigma_xx %.5g (p0 %.5g)",
           modes[m], q.eps_peak, sz, sx, p0);
    if (m == 1)
      tap_near(q.sig_peak[0], q.sig_peak[4], 0.25, 0,
               "d3: sigma_xx ~ sigma_yy (axisymmetric; within 25 percent)");
    gn_dem_free(&d);
  }
  /* cyclic pure shear: two symmetric cycles, triangle wave */
  gn_dem_obs o;
  gn_dem_observe(d0, &o);
  gn_dem_control c;
  gn_dem_control_init(&c);
  gn_dem_mode_direction("d2", c.D);
  c.amplitude = 0.02;
  c.period = 1000 * o.dt;
  c.cycles = 2;
  c.cycle = GN_DEM_CYCLE_SYMMETRIC;
  c.wave = GN_DEM_WAVE_LINEAR;
  double L0[3];
  memcpy(L0, o.L, sizeof L0);
  gn_errctx e;
  cyc_probe cp = { o.time, o.L[2], 0, 0, 0 };
  int rc = gn_dem_run_control(d0, &c, 1, cyc_cb, &cp, &e);
  tap_ok(rc == GN_OK, "cyclic: run (%s)", rc ? e.msg : "ok");
  gn_dem_observe(d0, &o);
  tap_ok(o.L[0] == L0[0] && o.L[1] == L0[1] && o.L[2] == L0[2],
         "cyclic: back to the initial box exactly after 2 cycles");
  tap_near(cp.hi, 0.02, 1e-12, 0, "cyclic: largest eps = ln(Lz0/Lz) = A");
  tap_near(cp.lo, -0.02, 1e-12, 0, "cyclic: smallest eps = -A");
  tap_ok(cp.n == 2000, "cyclic: 2000 steps (%ld)", cp.n);
  gn_dem_free(&d0);
}

typedef struct {
  long n, from;
  double sum[4], cnt; /* p, sigma_xx, sigma_yy, sigma_zz over the tail */
  double ratio_err, r0[2];
} servo_probe;

static int
servo_cb(gn_dem *d, void *user)
{
  servo_probe *q = user;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  q->n++;
  double r[2] = { o.L[0] / o.L[2], o.L[1] / o.L[2] };
  for (int k = 0; k < 2; k++)
    q->ratio_err = tu_maxerr(q->ratio_err, fabs(r[k] / q->r0[k] - 1));
  if (q->n > q->from) {
    q->sum[0] += o.p;
    q->sum[1] += o.sigma[0];
    q->sum[2] += o.sigma[4];
    q->sum[3] += o.sigma[8];
    q->cnt++;
  }
  return 0;
}

/* The servo (imole-2014 Eq. 3): a pressure-controlled box reaches the
 * target pressure (mean over the last 2000 of 8000 steps within 2 %, the
 * shape kept to round-off); a triaxial test (z compressed at a prescribed
 * strain, x and y held at sigma = p0) keeps its lateral stresses at the
 * target within 5 % at the end of the loading while sigma_zz rises. */
static void
test_servo(void)
{
  gn_dem *d = make_packing(0.70, 100);
  if (!tap_ok(d != NULL, "packing for the servo"))
    return;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double p0 = o.p, nu0 = o.nu;
  gn_dem_control c;
  gn_dem_control_init(&c);
  c.cycle = GN_DEM_CYCLE_LOAD;
  c.period = 8000 * o.dt;
  for (int a = 0; a < 3; a++)
    c.axis[a] = GN_DEM_AXIS_PRESSURE;
  c.pressure = 2 * p0;
  servo_probe q;
  memset(&q, 0, sizeof q);
  q.from = 6000;
  q.r0[0] = o.L[0] / o.L[2];
  q.r0[1] = o.L[1] / o.L[2];
  gn_errctx e;
  int rc = gn_dem_run_control(d, &c, 1, servo_cb, &q, &e);
  tap_ok(rc == GN_OK && q.cnt == 2000, "pressure servo: run (%s)",
         rc ? e.msg : "ok");
  double pm = q.sum[0] / q.cnt;
  gn_dem_observe(d, &o);
  tap_diag("pressure servo: target %.6g, <p> %.6g, final p %.6g", 2 * p0, pm,
           o.p);
  tap_near(pm, 2 * p0, 0.02, 0,
           "pressure servo: <p> over the last 2000 steps = target 2 p0 "
           "(within 2 percent)");
  tap_ok(o.nu > nu0, "pressure servo: compressed, nu %.4f -> %.4f", nu0, o.nu);
  tap_ok(q.ratio_err < 1e-12, "pressure servo: shape kept (%.3g)", q.ratio_err);
  /* triaxial: from this state, z strain-controlled, x and y at 2 p0 */
  gn_dem_control_init(&c);
  c.cycle = GN_DEM_CYCLE_LOAD;
  c.wave = GN_DEM_WAVE_COSINE;
  c.D[2] = -1;
  c.amplitude = 0.03;
  c.period = 8000 * o.dt;
  c.axis[0] = c.axis[1] = GN_DEM_AXIS_STRESS;
  c.target[0] = c.target[1] = 2 * p0;
  double Lz0 = o.L[2];
  memset(&q, 0, sizeof q);
  q.from = 7800;
  q.r0[0] = q.r0[1] = 1;
  rc = gn_dem_run_control(d, &c, 1, servo_cb, &q, &e);
  tap_ok(rc == GN_OK, "triaxial: run (%s)", rc ? e.msg : "ok");
  gn_dem_observe(d, &o);
  tap_near(o.L[2], Lz0 * exp(-0.03), 1e-14, 0,
           "triaxial: L_z = L_z0 exp(-A) at the end");
  double sx = q.sum[1] / q.cnt, sy = q.sum[2] / q.cnt, sz = q.sum[3] / q.cnt;
  tap_near(sx, 2 * p0, 0.05, 0, "triaxial: sigma_xx held at 2 p0 (5 percent)");
  tap_near(sy, 2 * p0, 0.05, 0, "triaxial: sigma_yy held at 2 p0 (5 percent)");
  tap_diag("triaxial: target %.6g, sigma_xx %.6g sigma_yy %.6g sigma_zz "
           "%.6g (means of the last 200 steps)",
           2 * p0, sx, sy, sz);
  /* frictionless: s_dev ~ 0.1 (kumar-2014 Fig. 12), sigma_zz - sigma_xx
   * about 0.1 p */
  tap_ok(sz > 1.02 * sx, "triaxial: sigma_zz %.5g > 1.02 sigma_xx %.5g", sz,
         sx);
  c.axis[0] = (gn_dem_axis)9;
  tap_ok(gn_dem_run_control(d, &c, 1, NULL, NULL, &e) == GN_EINVAL,
         "bad axis: GN_EINVAL (%s)", e.msg);
  gn_dem_free(&d);
}

/* Haff's law: a homogeneous cooling granular gas of smooth inelastic
 * spheres (restitution e, no background damping, mu = 0) cools as
 *   T(t) = T0/(1 + t/tau)^2,   1/tau = (1 - e^2) omega_E(T0)/6,
 *   omega_E = 4 sqrt(pi) n sigma^2 chi sqrt(T/m)
 * (P. K. Haff, J. Fluid Mech. 134, 401 (1983); N. V. Brilliantov and
 * T. Poeschel, Kinetic Theory of Granular Gases (OUP 2004) ch. 6:
 * dT/dt = -(1 - e^2) omega_E T/3 for a Maxwellian, derived again here
 * from the loss (m/4)(1 - e^2)(g.n)^2 per collision and <g^3> = (32/
 * sqrt(pi)) (T/m)^(3/2); the luding slides' mean-field E/E0 = (1 + alpha
 * (1 - r^2) v0 t)^-2 with alpha written out): T = m <v^2>/3, n = N/V,
 * sigma the diameter, omega_E the Enskog collision frequency per particle,
 * chi = (1 - nu/2)/(1 - nu)^3 the Carnahan-Starling contact value.
 * Equivalently E^(-1/2) grows linearly in t at the rate
 *   b = (1 - e^2) (2/3) sqrt(pi) n sigma^2 chi sqrt(2/(3 N m)),
 * whatever T0 -- the quantity tested (a line fitted to the run, its slope
 * against b, its residuals).
 * Where it holds: a dilute gas (nu = 0.05, chi = 1.14), hard (instant)
 * collisions, homogeneous (before clustering; here to t = tau, T/T0 =
 * 1/4), the Sonine correction (1 + 3 a2/16), a2 = -0.013 at e = 0.8,
 * neglected (0.2 %).  The linear dashpot (not clipped) gives every impact
 * the same e, as the theory assumes.  Soft contacts dissipate less (the
 * luding slides' I -> I exp(-c t_c/t_n)): measured with 2000 spheres to
 * t = 2 tau, the slope was 5.1 % low at t_c omega_E = 0.039 and 2.2 % low
 * at 0.015, going to 0 with t_c omega_E; this run starts at 0.016 (1000
 * spheres; seeds 11, 12, 13 gave 4.6, 3.6, 2.0 % low; another build's
 * rounding is another realisation), hence the tolerance of 8 % (chi
 * left out would be 14 % off, 1 - e for 1 - e^2 80 %) and the one-sided
 * check.  E is the kinetic plus
 * elastic energy (the energy held in springs during contacts is kinetic
 * energy of hard spheres); the comparison starts after 5 collisions per
 * particle (the gas starts on a lattice). */
typedef struct {
  double t[400], E[400];
  int n;
} haff_probe;

static int
haff_cb(gn_dem *d, void *user)
{
  haff_probe *q = user;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  if (q->n < 400) {
    q->t[q->n] = o.time;
    q->E[q->n] = o.ekin + o.epot;
    q->n++;
  }
  return 0;
}

static void
test_haff(void)
{
  const size_t N = 1000;
  const double e = 0.8, nu = 0.05, r = 1, sigma = 2 * r, rho = 2000;
  double *rad = malloc(N * sizeof *rad);
  for (size_t k = 0; k < N; k++)
    rad[k] = r;
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.density = rho;
  double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  gn_dem_viscosity_for_restitution(p.kn, 0.5 * m, e, &p.gn);
  p.gb = 0;
  p.mu = 0;
  double chi = (1 - nu / 2) / pow(1 - nu, 3);
  /* omega_E = (24 nu chi/(sqrt(pi) sigma)) sqrt(T/m): t_c omega_E = 0.05
   * at the start */
  double tc;
  gn_dem_contact_time(&p, 0.5 * m, 0.5 * r, &tc);
  double tcw = 0.02;
  double vrms = tcw / tc / (24 * nu * chi / (sqrt(M_PI) * sigma));
  gn_dem_gas g = { N, 0, 1, rad, nu, vrms, 11 };
  gn_dem *d;
  gn_errctx er;
  int rc = gn_dem_create_gas(&d, &p, &g, &er);
  free(rad);
  if (!tap_ok(rc == GN_OK, "Haff: gas (%s)", rc ? er.msg : "ok"))
    return;
  gn_dem_obs o;
  gn_dem_observe(d, &o);
  double n = (double)N / o.volume;
  double omega0 = 4 * sqrt(M_PI) * n * sigma * sigma * chi * vrms;
  /* 5 collisions per particle first */
  gn_dem_stage warm = { GN_DEM_SHAPE_HOLD, { 0, 0, 0 }, 5 / omega0 };
  gn_dem_run(d, &warm, 0, NULL, NULL, &er);
  gn_dem_observe(d, &o);
  double t1 = o.time, E1 = o.ekin + o.epot, T1 = 2 * E1 / (3.0 * N);
  double om1 = 4 * sqrt(M_PI) * n * sigma * sigma * chi * sqrt(T1 / m);
  double tau = 6 / ((1 - e * e) * om1);
  haff_probe q;
  q.n = 0;
  gn_dem_stage run = { GN_DEM_SHAPE_HOLD, { 0, 0, 0 }, tau };
  long steps = (long)ceil(tau / o.dt);
  rc = gn_dem_run(d, &run, steps / 40, haff_cb, &q, &er);
  tap_ok(rc == GN_OK && q.n >= 40, "Haff: %ld steps, %d samples (%s)", steps,
         q.n, rc ? er.msg : "ok");
  /* Haff's law is E^(-1/2) linear in t with the slope
   *   b = (1 - e^2) (2/3) sqrt(pi) n sigma^2 chi sqrt(2/(3 N m))
   * (T/E = 2/(3N)), whatever T1: a least-squares line through the
   * samples (intercept free), its slope against b and its residuals */
  double b = (1 - e * e) * (2.0 / 3.0) * sqrt(M_PI) * n * sigma * sigma * chi
             * sqrt(2.0 / (3.0 * (double)N * m));
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (int k = 0; k < q.n; k++) {
    double t = q.t[k] - t1, y = 1 / sqrt(q.E[k]);
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  double K = q.n;
  double bfit = (K * sty - st * sy) / (K * stt - st * st);
  double afit = (sy - bfit * st) / K;
  double maxres = 0;
  for (int k = 0; k < q.n; k++) {
    double t = q.t[k] - t1, ref = 1 / pow(afit + bfit * t, 2);
    double dev = fabs(q.E[k] / ref - 1);
    maxres = isnan(dev) ? INFINITY : fmax(dev, maxres);
  }
  tap_diag("Haff: e %.2g, nu %.2g, N %zu, t_c omega_E %.3g at t1, tau %.6g; "
           "slope of E^-1/2: %.6g, theory %.6g (ratio %.4f); T(end)/T1 "
           "%.4f; largest |E/E_fit - 1| %.3g",
           e, nu, N, tc * om1, tau, bfit, b, bfit / b, q.E[q.n - 1] / E1,
           maxres);
  tap_near(bfit, b, 0.08, 0,
           "Haff: cooling rate d(E^-1/2)/dt = kinetic theory's within 8 "
           "percent");
  tap_ok(bfit < b * 1.005,
         "Haff: not faster than the hard-sphere theory (soft contacts "
         "dissipate less, I exp(-c t_c/t_n) of the luding slides)");
  tap_ok(maxres < 0.02,
         "Haff: E(t) = E0/(1 + t/tau)^2 fits the run within 2 percent "
         "(%.3g)",
         maxres);
  gn_dem_free(&d);
}

int
main(void)
{
  gsl_set_error_handler_off();
  test_linear_collision();
  test_periodic_collision();
  test_hertz_collision();
  test_energy();
  test_friction_law();
  test_spring_rotation();
  test_oblique();
  test_momentum_gas();
  test_deformation();
  test_list_expansion();
  test_list_compression();
  test_affine_velocity();
  test_spin_contact();
  test_spring_across();
  test_elastic_energy();
  test_errors();
  test_packing();
  test_stability();
  test_mass_damping();
  test_sort();
  test_step_split();
  test_threads();
  test_control_strain();
  test_deviatoric();
  test_servo();
  test_haff();
  return tap_done();
}
