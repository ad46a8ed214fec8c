/* test-dem-probe.c -- the stiffness probe (gn_dem_probe_stiffness) and
 * the kernel copy it starts each increment from (gn_dem_clone), against
 * the closed forms of a simple cubic lattice.
 *
 * The lattice: equal spheres of radius r on a simple cubic lattice of
 * spacing a = 2r - delta0 (each sphere pressed by delta0 into its six
 * neighbours), linear normal springs k_n, tangential springs k_t (friction
 * on, mu large enough that nothing slides), at rest.  One sphere per cell
 * of volume a^3 and three contacts per sphere (along x, y, z).  With
 * sigma = (1/V) sum_c f (x) l (compression positive, gn_dem.h) and the
 * true strains eps_b = -ln(L_b/L_b0) (compression positive), the lattice
 * deforms affinely (a Bravais lattice: every sphere is a centre of
 * symmetry, no non-affine motion, no rotation), so that exactly
 *   sigma_xx = k_n (2r - a_x) a_x / (a_x a_y a_z) = k_n (2r - a_x)/(a_y a_z)
 * and, at a_x = a_y = a_z = a,
 *   C11 = d sigma_xx / d eps_x = k_n a_x/(a_y a_z) = k_n / a
 *       (= k_n/(2r) for delta0 -> 0),
 *   C12 = d sigma_xx / d eps_y = k_n (2r - a)/a^2 = sigma0,
 * the prestress (0 for delta0 -> 0).  The probe's error estimate, the
 * asymmetry |s(+d) + s(-d) - 2 s(0)|/(2d) of s(eps) = k_n (2r - a
 * exp(-eps))/a^2, is (k_n/a)(2 cosh d - 2)/(2d) = C11 d/2 to O(d^3).
 *
 * C44, derived here: shear is not a deformation of the kernel's
 * orthogonal box, so it is measured on the same lattice turned by 45
 * degrees about z, where a diagonal strain e = diag(e1, e2, 0) (extension
 * positive) is a pure shear of the lattice.  Contacts l = a n1,
 * n1 = (1, 1, 0)/sqrt 2, and l = a n2, n2 = (-1, 1, 0)/sqrt 2 (and z).
 * For n1 the relative displacement e.l = a (e1, e2, 0)/sqrt 2 has the
 * normal part a (e1 + e2)/2 and, along t1 = (1, -1, 0)/sqrt 2, the
 * tangential part a (e1 - e2)/2, so the force increment is
 *   df = -k_n a (e1 + e2)/2 n1 - k_t a (e1 - e2)/2 t1
 * and df_x l_x = -(a^2/4) [k_n (e1 + e2) + k_t (e1 - e2)]; n2 gives the
 * same; per sphere V = a^3, so with eps = -e
 *   d sigma_xx = (1/(2a)) [(k_n + k_t) eps1 + (k_n - k_t) eps2]:
 *   C'11 = (k_n + k_t)/(2a),  C'12 = (k_n - k_t)/(2a),  C'33 = k_n/a,
 * plus the prestress's geometric terms: with f0 = k_n (2r - a) the force
 * of each contact, n1's normal force contributes f_n l_x^2/(|l| V) with
 * |l| = a (1 + (e1 + e2)/2), l_x^2 = (a^2/2)(1 + 2 e1), V = a^3 (1 + e1)
 * (1 + e2) to first order: (1/(2a^2)) f0 (1 + e1/2 - 3 e2/2) for each of
 * n1, n2, so that
 *   C'11 = (k_n + k_t)/(2a) - f0/(2a^2),  C'12 = (k_n - k_t)/(2a)
 *   + 3 f0/(2a^2),  C'13 = f0/a^2 (the in-plane forces over V(e3)).
 * The cubic tensor turned by 45 degrees has C'11 = (C11 + C12)/2 + C44,
 * so that C'11 - (C11 + C12)/2 = k_t/(2a) - f0/a^2, and
 *   C44 = k_t/(2a) = k_t/(4r) for delta0 -> 0.
 * The tangential springs are the only source of C44: with normal springs
 * alone the simple cubic lattice has no shear stiffness. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <granum/granum.h>

#include "tap.h"

#define NEAR(got, ref, rel, abs, ...)                                          \
  do {                                                                         \
    char nm_[200];                                                             \
    snprintf(nm_, sizeof nm_, __VA_ARGS__);                                    \
    tap_near((got), (ref), (rel), (abs), nm_);                                 \
  } while (0)

static const double R = 1, A = 1.9999, KN = 1e5, KT = 4e4;

static void
params(gn_dem_params *p)
{
  gn_dem_params_init(p);
  p->kn = KN;
  p->kt = KT;
  p->gn = 50;
  p->gt = 10;
  p->mu = 10; /* nothing slides */
  p->gb = 20;
}

/* 3 x 3 x 3 cells of the lattice along the axes */
static int
cubic(gn_dem **d, gn_errctx *e)
{
  enum { M = 3 };
  double x[3 * M * M * M], r[M * M * M], L[3] = { M * A, M * A, M * A };
  size_t n = 0;
  for (int i = 0; i < M; i++)
    for (int j = 0; j < M; j++)
      for (int k = 0; k < M; k++, n++) {
        x[3 * n] = (i + 0.5) * A;
        x[3 * n + 1] = (j + 0.5) * A;
        x[3 * n + 2] = (k + 0.5) * A;
        r[n] = R;
      }
  gn_dem_params p;
  params(&p);
  return gn_dem_create(d, &p, n, L, x, r, NULL, NULL, e);
}

/* the lattice turned by 45 degrees about z: sites (u, w) a/sqrt 2 with
 * u + w even, u, w in 0 .. 2M-1 (the box M a sqrt 2 wide), 3 layers */
static int
turned(gn_dem **d, int lammps, gn_errctx *e)
{
  enum { M = 2, MZ = 3, N = 2 * M * M * MZ };
  double s = A / sqrt(2.0);
  double x[3 * N], r[N], L[3] = { 2 * M * s, 2 * M * s, MZ * A };
  size_t n = 0;
  for (int u = 0; u < 2 * M; u++)
    for (int w = 0; w < 2 * M; w++)
      if ((u + w) % 2 == 0)
        for (int k = 0; k < MZ; k++, n++) {
          x[3 * n] = (u + 0.5) * s;
          x[3 * n + 1] = (w + 0.5) * s;
          x[3 * n + 2] = (k + 0.5) * A;
          r[n] = R;
        }
  gn_dem_params p;
  params(&p);
  p.lammps = lammps;
  return gn_dem_create(d, &p, n, L, x, r, NULL, NULL, e);
}

/* gn_dem_clone: a copy of the 27-sphere D runs the next 50 steps bit for
 * bit as D (step, stress, tilt, positions, spins); D has run them too. */
static int
clone_same(gn_dem *d, gn_errctx *e)
{
  gn_dem *c = NULL;
  int rc = gn_dem_clone(&c, d, e);
  gn_dem_step(d, 50, e);
  if (rc != GN_OK)
    return 0;
  gn_dem_step(c, 50, e);
  gn_dem_obs o1, o2;
  gn_dem_observe(d, &o1);
  gn_dem_observe(c, &o2);
  int same
      = o1.step == o2.step && memcmp(o1.sigma, o2.sigma, sizeof o1.sigma) == 0
        && memcmp(o1.tilt, o2.tilt, sizeof o1.tilt) == 0
        && memcmp(gn_dem_x(d), gn_dem_x(c), 3 * 27 * sizeof(double)) == 0
        && memcmp(gn_dem_omega(d), gn_dem_omega(c), 3 * 27 * sizeof(double))
               == 0;
  gn_dem_free(&c);
  return same;
}

int
main(void)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_dem *d = NULL;
  int rc = cubic(&d, &e);
  tap_ok(rc == GN_OK, "the simple cubic lattice (27 spheres): %s",
         rc ? e.msg : "made");
  if (rc != GN_OK)
    return tap_done();
  gn_dem_obs ob;
  gn_dem_observe(d, &ob);
  tap_ok(ob.contacts == 81, "81 contacts (3 a sphere), %g", ob.contacts);

  /* gn_dem_clone: the copy runs the next steps bit for bit as the original */
  {
    /* shake it first, so that the state is not trivial */
    gn_dem_stage st
        = { GN_DEM_SHAPE_RATE, { 3 * A * 0.999, 3 * A, 3 * A }, 20.5 * ob.dt };
    gn_dem_run(d, &st, 0, NULL, NULL, &e);
    tap_ok(clone_same(d, &e),
           "gn_dem_clone: 50 steps of the copy = the original's, bit for bit");
    gn_dem_free(&d);
    cubic(&d, &e);
    gn_dem_observe(d, &ob);
  }

  gn_dem_probe_opts po;
  gn_dem_probe_opts_init(&po);
  tap_ok(po.delta == 1e-4 && po.ramp_steps == 200 && po.relax_steps == 2000,
         "gn_dem_probe_opts_init: the header's defaults");
  po.delta = 1e-5;
  po.relax_steps = 500;
  gn_dem_stiffness s;
  rc = gn_dem_probe_stiffness(d, &po, &s, &e);
  tap_ok(rc == GN_OK, "probe of the cubic lattice: %s", rc ? e.msg : "ok");
  double C11 = KN / A, sigma0 = KN * (2 * R - A) / (A * A);
  NEAR(ob.p, sigma0, 1e-9, 0, "the lattice's prestress k_n (2r - a)/a^2");
  for (int k = 0; k < 3; k++)
    NEAR(s.C[k], C11, 1e-6, 0, "C%d%d = k_n/a = %g (%g +- %g)", k + 1, k + 1,
         C11, s.C[k], s.err[k]);
  for (int k = 3; k < 6; k++)
    NEAR(s.C[k], sigma0, 0, 1e-6 * C11,
         "C%s = sigma0 = %g, 0 as delta0 -> 0 "
         "(%g +- %g)",
         k == 3   ? "12"
         : k == 4 ? "13"
                  : "23",
         sigma0, s.C[k], s.err[k]);
  for (int k = 0; k < 3; k++)
    NEAR(s.err[k], C11 * po.delta / 2, 1e-3, 0,
         "err_C%d%d = C11 delta/2, the curvature of s(eps) (%g)", k + 1, k + 1,
         s.err[k]);
  int err_ok = 1;
  for (int k = 3; k < 6; k++)
    err_ok &= s.err[k] >= 0 && s.err[k] < 1e-6 * C11;
  tap_ok(err_ok, "err_C12 C13 C23 finite, below 1e-6 C11");
  {
    /* simple shear of the sheared box (derivation in the header): C44 =
     * k_t/(2a) - f0/a^2, the same along the three axes */
    double f0 = KN * (2 * R - A), c44 = KT / (2 * A) - f0 / (A * A);
    for (int k = 6; k < 9; k++)
      NEAR(s.C[k], c44, 1e-6, 0,
           "C%d%d = k_t/(2a) - f0/a^2 = %.10g from the tilt (%.10g +- %.3g)",
           k - 2, k - 2, c44, s.C[k], s.err[k]);
  }
  double C12 = s.C[3], C11m = s.C[0];
  gn_dem_free(&d);

  rc = turned(&d, 0, &e);
  tap_ok(rc == GN_OK, "the lattice turned by 45 degrees (24 spheres): %s",
         rc ? e.msg : "made");
  if (rc == GN_OK) {
    gn_dem_observe(d, &ob);
    tap_ok(ob.contacts == 72, "72 contacts (3 a sphere), %g", ob.contacts);
    rc = gn_dem_probe_stiffness(d, &po, &s, &e);
    tap_ok(rc == GN_OK, "probe of the turned lattice: %s", rc ? e.msg : "ok");
    double f0 = KN * (2 * R - A), c11 = (KN + KT) / (2 * A) - f0 / (2 * A * A);
    NEAR(s.C[0], c11, 1e-7, 0,
         "C'11 = (k_n + k_t)/(2a) - f0/(2a^2) = %.10g (%.10g)", c11, s.C[0]);
    NEAR(s.C[1], c11, 1e-7, 0, "C'22 = C'11 (%.10g)", s.C[1]);
    NEAR(s.C[2], KN / A, 1e-7, 0, "C'33 = k_n/a (%.10g)", s.C[2]);
    double c12 = (KN - KT) / (2 * A) + 1.5 * f0 / (A * A);
    NEAR(s.C[3], c12, 1e-7, 0,
         "C'12 = (k_n - k_t)/(2a) + 3 f0/(2a^2) = %.10g (%.10g)", c12, s.C[3]);
    NEAR(s.C[4], f0 / (A * A), 0, 1e-7 * KN / A, "C'13 = f0/a^2 (%.10g)",
         s.C[4]);
    double c44 = KT / (2 * A) - f0 / (A * A);
    NEAR(s.C[6], c44, 1e-6, 0, "C'44 = C44 (about z) = %.10g (%.10g +- %.3g)",
         c44, s.C[6], s.err[6]);
    NEAR(s.C[7], c44, 1e-6, 0, "C'55 = C44 = %.10g (%.10g +- %.3g)", c44,
         s.C[7], s.err[7]);
    double c66 = KN / (2 * A) - f0 / (2 * A * A);
    NEAR(s.C[8], c66, 1e-6, 0,
         "C'66 = (C11 - C12)/2 = k_n/(2a) - f0/(2a^2) = %.10g (%.10g +- "
         "%.3g)",
         c66, s.C[8], s.err[8]);
    NEAR(s.C[0] - 0.5 * (C11m + C12), c44, 1e-6, 0,
         "C'11 - (C11 + C12)/2 = k_t/(2a) - f0/a^2 = %.10g (C44 = k_t/(4r) "
         "at delta0 -> 0; %.10g)",
         c44, s.C[0] - 0.5 * (C11m + C12));
    gn_dem_free(&d);
  }

  /* The springs take every step's affine increment, the last one's too
   * (one_step once took the strain rate at the end of a step, 0 in the
   * step where a path stops, so that the springs missed 1/ramp of the
   * ramp).  The turned lattice in pure shear, L_x e^eps, L_y e^-eps
   * (true strains; the overlaps change only at O(eps^2)) over NR steps,
   * then held one step: it stays at rest (a Bravais lattice, the in-plane
   * torques of the n1 and n2 contacts cancel), so each in-plane contact's
   * spring is the tangential part of the affine motion of its branch
   * l = (b e^e, b e^-e, 0), b = a/sqrt 2 (n1; n2 alike), kept at its
   * length as the contact turns (gn_dem.h): with t = (b e^-e, -b e^e,
   * 0)/|l|, |l| = b sqrt(2 cosh 2e), dl = (b e^e, -b e^-e, 0) de,
   *   |xi| = int t.dl = a int_0^eps de / sqrt(cosh 2e)
   *        = a (eps - eps^3/3 + 7 eps^5/30 - ...)
   * (1/sqrt(cosh 2e) = 1 - e^2 + 7e^4/6 - ...), and the force
   * |f_t| = k_t |xi| once at rest (the dashpot sees no velocity in the
   * held step).  The discrete increments are exact to O(de^2) a step:
   * within 1e-6 at NR = 10, eps = 1e-3; the missing step was 1/NR = 10%.
   * lammps = 1 (LAMMPS's fix deform remap x: its pair styles see no
   * affine velocity): the springs stay 0 and the map follows the forces,
   * the box at L1 after the stage either way. */
  for (int lm = 0; lm < 2; lm++) {
    enum { NR = 10 };
    double eps = 1e-3;
    rc = turned(&d, lm, &e);
    tap_ok(rc == GN_OK, "lammps %d: turned lattice %s", lm,
           rc ? e.msg : "made");
    if (rc != GN_OK)
      break;
    gn_dem_observe(d, &ob);
    double L1x = ob.L[0] * exp(eps);
    gn_dem_stage st = { GN_DEM_SHAPE_RATE,
                        { L1x, ob.L[1] * exp(-eps), ob.L[2] },
                        NR * ob.dt };
    rc = gn_dem_run(d, &st, 0, NULL, NULL, &e);
    if (rc == GN_OK)
      rc = gn_dem_step(d, 1, &e);
    gn_snapshot sn;
    gn_snapshot_init(&sn);
    if (rc == GN_OK)
      rc = gn_dem_snapshot(d, &sn, &e);
    gn_dem_observe(d, &ob);
    tap_ok(rc == GN_OK && ob.step == NR + 1 && ob.L[0] == L1x,
           "lammps %d: %d ramp steps and one held, the box at L1 (%s)", lm, NR,
           rc ? e.msg : "ok");
    double ref
        = lm ? 0.0 : A * (eps - eps * eps * eps / 3 + 7 * pow(eps, 5) / 30);
    double wx = 0, wf = 0, vmax = 0;
    size_t nin = 0;
    for (size_t c = 0; c < sn.m; c++) {
      if (fabs(sn.branch[3 * c + 2]) > 0.5 * A) {
        /* along z: no tangential motion */
        wx = fmax(wx, sn.delta_t[c]);
        continue;
      }
      nin++;
      const double *ft = sn.ft + 3 * c;
      double fm = sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
      double ex = fabs(sn.delta_t[c] - ref), ef = fabs(fm - KT * ref);
      if (!(ex <= wx))
        wx = ex;
      if (!(ef <= wf))
        wf = ef;
    }
    for (size_t q = 0; q < 3 * sn.n; q++)
      vmax = fmax(vmax, fabs(sn.v[q]));
    double tol = lm ? 1e-15 : 1e-6 * ref;
    tap_ok(nin == 48 && wx <= tol && wf <= KT * tol && vmax < 1e-12,
           "lammps %d: each of the 48 in-plane springs |xi| = %s = %.12g, "
           "|f_t| = k_t |xi| (largest differences %.3g, %.3g; 0 along z; "
           "|v| < %.3g)",
           lm, lm ? "0 (no affine velocity)" : "a (eps - eps^3/3 + 7 eps^5/30)",
           ref, wx, wf, vmax);
    gn_snapshot_free(&sn);
    gn_dem_free(&d);
  }

  /* The sheared box: the cubic lattice under a simple shear gamma_xy =
   * 1e-5 over 40 steps stays at rest in the fluctuating velocities (the
   * total velocity is the affine profile u = E.x: u_x = gamma-dot y),
   * the box's tilt xy = gamma L_y at the stage's end (to round-off); a copy
   * (gn_dem_clone: the checkpoint's text, tilt included) runs the next 50
   * steps bit for bit as the original. */
  {
    rc = cubic(&d, &e);
    gn_dem_observe(d, &ob);
    double g = 1e-5, sh[3] = { g, 0, 0 };
    gn_dem_stage st
        = { GN_DEM_SHAPE_RATE, { ob.L[0], ob.L[1], ob.L[2] }, 40 * ob.dt };
    if (rc == GN_OK)
      rc = gn_dem_run_shear(d, &st, sh, 0, NULL, NULL, &e);
    gn_dem_observe(d, &ob);
    double vmax = 0;
    for (size_t q = 0; q < 3 * 27; q++)
      vmax = fmax(vmax, fabs(gn_dem_v(d)[q]));
    tap_ok(rc == GN_OK && fabs(ob.tilt[0] - g * 3 * A) <= 1e-15 * g * 3 * A
               && ob.tilt[1] == 0 && ob.tilt[2] == 0 && vmax < 1e-12,
           "simple shear of the lattice: tilt xy = gamma L_y = %.6g (%.6g), "
           "fluctuating |v| %.3g (the affine profile alone): %s",
           g * 3 * A, ob.tilt[0], vmax, rc ? e.msg : "ok");
    tap_ok(clone_same(d, &e),
           "the tilted box's copy: 50 steps = the original's, bit for bit");
    gn_snapshot sn;
    gn_snapshot_init(&sn);
    rc = gn_dem_snapshot(d, &sn, &e);
    tap_ok(rc == GN_OK && sn.box.xy == ob.tilt[0] && sn.box.xz == 0
               && sn.box.yz == 0,
           "the snapshot carries the tilt (box.xy %.6g)", sn.box.xy);
    gn_snapshot_free(&sn);
    gn_dem_free(&d);
  }

  /* Momentum across the sheared images: a frictional gas (200 spheres,
   * nu 0.3, no background damping) sheared by gamma_xy 0.3 and gamma_yz
   * 0.2 over 3000 steps, then 2000 steps in the tilted box: pair forces
   * cancel (the affine terms too), so the total fluctuating momentum
   * stays 0 to round-off, while contacts across the tilted images come
   * and go. */
  {
    gn_dem_params p;
    params(&p);
    p.gb = 0;
    p.mu = 0.5;
    gn_dem_gas g = { 200, 1, 1.2, NULL, 0.3, 0.5, 3 };
    rc = gn_dem_create_gas(&d, &p, &g, &e);
    if (rc == GN_OK) {
      gn_dem_observe(d, &ob);
      double sh[3] = { 0.3, 0, 0.2 };
      gn_dem_stage st
          = { GN_DEM_SHAPE_RATE, { ob.L[0], ob.L[1], ob.L[2] }, 3000 * ob.dt };
      rc = gn_dem_run_shear(d, &st, sh, 0, NULL, NULL, &e);
      if (rc == GN_OK)
        rc = gn_dem_step(d, 2000, &e);
    }
    double P[3] = { 0, 0, 0 }, Ps = 0;
    if (rc == GN_OK) {
      const double *v = gn_dem_v(d), *m = gn_dem_mass(d);
      for (size_t i = 0; i < 200; i++)
        for (int a = 0; a < 3; a++) {
          P[a] += m[i] * v[3 * i + a];
          Ps += m[i] * fabs(v[3 * i + a]);
        }
      gn_dem_observe(d, &ob);
    }
    double pe = fmax(fabs(P[0]), fmax(fabs(P[1]), fabs(P[2])));
    tap_ok(rc == GN_OK && Ps > 0 && pe <= 1e-12 * Ps && ob.rebuilds > 2
               && fabs(ob.tilt[0] - 0.3 * ob.L[1]) < 1e-12 * ob.L[1]
               && fabs(ob.tilt[2] - 0.2 * ob.L[2]) < 1e-12 * ob.L[2],
           "sheared gas: total momentum %.3g of sum m|v| %.3g (<= 1e-12), "
           "%g list builds, tilt %.4g %.4g: %s",
           pe, Ps, ob.rebuilds, ob.tilt[0], ob.tilt[2], rc ? e.msg : "ok");
    gn_dem_free(&d);
  }

  /* bad parameters */
  cubic(&d, &e);
  po.delta = 0;
  gn_errctx_clear(&e);
  rc = gn_dem_probe_stiffness(d, &po, &s, &e);
  tap_ok(rc == GN_EINVAL && e.msg[0] && isnan(s.C[0]), "delta 0 refused: %s",
         e.msg);
  gn_dem_probe_opts_init(&po);
  po.ramp_steps = 0;
  rc = gn_dem_probe_stiffness(d, &po, &s, &e);
  tap_ok(rc == GN_EINVAL, "a ramp of 0 steps refused");
  gn_dem_free(&d);
  return tap_done();
}
