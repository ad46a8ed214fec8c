/* test-state.c -- gn_state on hand-made snapshots whose every
 * quantity is known in closed form (derived by hand in the comments of each
 * case; no value here was copied from the code's output):
 *   1. a pair (frictional force, non-symmetric stress, sliding test);
 *   2. a periodic simple cubic lattice (contacts across the boundary by
 *      minimum image, strong/weak sub-networks), periodic FCC and BCC
 *      lattices (C = 12, 8; equal forces are neither strong nor split);
 *   3. an equilateral triangle (fabric off the axes, rattler threshold);
 *   4. one contact across a periodic boundary, by centres, by contact point
 *      and by branch vector;
 *   5. a graph in which removing a rattler makes its neighbour a rattler
 *      (iterative vs single pass);
 *   6. walls, open contacts, kinetic stress, the sign convention, zero
 *      contacts, bad options;
 *   7. gn_snapshot_residual (the residual forces of opts.external and
 *      granum cg --external) on three particles, a pair contact, an open
 *      one and a wall contact under gravity, against the sums by hand;
 *   8. the strong/weak classes against their definition computed here;
 *   9. gn_snapshot_index / gn_snapshot_find over compact and sparse ids.
 * Tolerances: results that are sums of exact binary products are compared
 * exactly or within a few ulps; the ones through sqrt or pi within
 * 8 DBL_EPSILON relative. */
#include <config.h>

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_state.h>
#include "tap.h"
#include "testutil.h"

#define EPS8 (8 * DBL_EPSILON)
static const double PI = 3.14159265358979323846;

static gn_state_work work;

static void
compute(const gn_snapshot *s, const gn_state_opts *o, gn_state *st)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  int rc = gn_state_compute(s, o, &work, st, &e);
  if (!tap_ok(rc == GN_OK, "snapshot %ld: state computed", s->step))
    tap_diag("%s", e.msg);
}

static void
box(gn_snapshot *s, double lo, double hi, int px, int py, int pz)
{
  for (int a = 0; a < 3; a++) {
    s->box.lo[a] = lo;
    s->box.hi[a] = hi;
  }
  s->box.periodic[0] = px;
  s->box.periodic[1] = py;
  s->box.periodic[2] = pz;
}

static void
add_p(gn_snapshot *s, long id, double x, double y, double z, double r)
{
  double v[3] = { x, y, z };
  gn_snapshot_add_particle(s, id, v, r);
}

static void
add_c(gn_snapshot *s, size_t i, size_t j, double fx, double fy, double fz)
{
  double f[3] = { fx, fy, fz };
  gn_snapshot_add_contact(s, i, j, f);
}

/* The two touching spheres of pair() (described there). */
static void
pair_snapshot(gn_snapshot *s, long step)
{
  gn_snapshot_init(s);
  s->step = step;
  box(s, -2, 3, 0, 0, 0);
  add_p(s, 10, 1, 0, 0, 0.5);
  add_p(s, 20, 0, 0, 0, 0.5);
  add_c(s, 0, 1, 2, 1, 0);
}

static void
pair(void)
{
  /* Box [-2,3]^3, V = 125, not periodic.  i = particle 0 at (1,0,0),
   * j = particle 1 at (0,0,0), radii 0.5 (touching, |l| = 1).  Force on i:
   * f = (2, 1, 0): normal part f.n = 2 along n = (1,0,0), tangential 1.
   * sigma_ab = f_a l_b / V: sigma_xx = 2/125, sigma_yx = 1/125, others 0;
   * symmetric xy part 0.5/125, antisymmetric magnitude 0.5/125.
   * Fabric (Eq. 16) = diag(1,0,0).  F^v (Eq. 15) = (V_i + V_j)/V diag(1,0,0)
   * with V_i = pi/6: (pi/3)/125.  nu = 2 (pi/6)/125; C = 2/2 = 1; F_v =
   * nu C so g3 = 1.  With cmin = 4 both are rattlers (C* undefined,
   * phi_r = 1); with cmin = 1 none (C* = 1). */
  gn_snapshot s;
  pair_snapshot(&s, 1);
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.mu = 0.5;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.volume == 125, "pair: V = 125");
  tap_near(st.nu, 2 * (PI / 6) / 125, EPS8, 0, "pair: nu = 2 (pi/6)/125");
  tap_ok(st.M == 2 && st.C == 1, "pair: M = 2, C = 1");
  tap_ok(st.N4 == 0 && st.phi_r == 1 && isnan(st.Cstar)
             && (st.flags & GN_STATE_FLAG_NO_RATTLER_FREE),
         "pair, cmin 4: both rattlers, C* nan with its flag");
  tap_ok(st.sigma[0] == 2.0 / 125 && st.sigma[3] == 1.0 / 125
             && st.sigma[1] == 0 && st.sigma[4] == 0 && st.sigma[8] == 0,
         "pair: sigma = f (x) l / V, row = force component");
  tap_ok(st.fabric[0] == 1 && st.fabric[4] == 0 && st.fabric[8] == 0
             && st.fabric[1] == 0,
         "pair: fabric diag(1,0,0)");
  tap_near(st.fabric_v[0], (PI / 3) / 125, EPS8, 0, "pair: F^v_xx = (pi/3)/V");
  tap_near(st.g3, 1.0, EPS8, 0, "pair: g3 = 1 (monodisperse)");
  tap_ok(st.fn_mean == 2 && st.n_strong == 0 && st.n_weak == 1,
         "pair: <f_n> = 2, the contact is weak (f_n = <f_n>)");
  /* |f_t| = 1 = mu f_n exactly: sliding at mu = 0.5, sticking at 0.6 */
  tap_ok(st.n_sliding == 1 && st.n_wsl == 1 && st.n_sticking == 0,
         "pair: |ft| = mu fn is sliding (weak sliding)");
  o.mu = 0.6;
  compute(&s, &o, &st);
  tap_ok(st.n_sliding == 0 && st.n_wst == 1, "pair: mu = 0.6: weak sticking");
  o.mu = 0.5 * (1 + 1e-7); /* beyond the tolerance 1e-9 */
  compute(&s, &o, &st);
  tap_ok(st.n_sticking == 1, "pair: mu 1e-7 above |ft|/fn: sticking");
  o.mu = 0.5 * (1 + 1e-10); /* within the tolerance 1e-9 */
  compute(&s, &o, &st);
  tap_ok(st.n_sliding == 1, "pair: mu 1e-10 above |ft|/fn: still sliding");
  o.cmin = 1;
  o.mu = NAN;
  compute(&s, &o, &st);
  tap_ok(st.N4 == 2 && st.M4 == 2 && st.Cstar == 1 && st.phi_r == 0,
         "pair, cmin 1: no rattler, C* = 1");
  tap_ok(isnan(st.n_sliding) && (st.flags & GN_STATE_FLAG_NO_MU),
         "pair: no mu -> sliding nan, flagged");
  /* tension positive: the same tensor with the opposite sign */
  o.tension_positive = 1;
  compute(&s, &o, &st);
  tap_ok(st.sigma[0] == -2.0 / 125 && st.sigma[3] == -1.0 / 125,
         "pair: tension-positive flips the sign");
  /* only the fabric asked for: nothing else computed */
  gn_state_opts_init(&o);
  o.want = GN_STATE_WANT_FABRIC;
  compute(&s, &o, &st);
  tap_ok(st.done == GN_STATE_WANT_FABRIC && st.fabric[0] == 1
             && st.sigma[0] == 0 && st.C == 0 && st.nu == 0,
         "pair: want = fabric computes the fabric only");
  o.want = GN_STATE_WANT_NU;
  compute(&s, &o, &st);
  tap_ok(st.done == GN_STATE_WANT_NU && st.nu > 0 && st.contacts == 0
             && st.flags == GN_STATE_FLAG_NONPERIODIC,
         "pair: want = nu: no pass over the contacts (none counted, no flag "
         "but 256: the box is not periodic)");
  gn_snapshot_free(&s);
}

static void
cubic(void)
{
  /* 27 spheres r = 1/2 on the integer lattice of the periodic box [0,3)^3
   * (V = 27).  Each is joined to its +x, +y, +z neighbour (wrapping: 2 -> 0
   * is the image at distance 1): 81 contacts, 6 per particle, C = C* = 6,
   * phi_r = 0, nu = 27 (pi/6)/27 = pi/6.  Contact (id1 = neighbour, id2 =
   * particle): l = +e_a by minimum image; force on id1 = F_a e_a with
   * F_x = 2, F_y = F_z = 1.  sigma = (1/27) sum f (x) l = diag(2, 1, 1)
   * (27 contacts per axis).  Fabric = diag(1,1,1)/3; F^v = 2 (pi/6) (27/27)
   * diag(1,1,1) = (pi/3) I, F_v = pi = nu C -> g3 = 1.  <f_n> = 4/3: the
   * 27 x-contacts are strong (fraction 1/3); sigma_strong = diag(2,0,0),
   * sigma_weak = diag(0,1,1); fabric_strong = diag(1,0,0), fabric_weak =
   * diag(0, 1/2, 1/2). */
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 2;
  box(&s, 0, 3, 1, 1, 1);
  for (int x = 0; x < 3; x++)
    for (int y = 0; y < 3; y++)
      for (int z = 0; z < 3; z++)
        add_p(&s, 100 + 9 * x + 3 * y + z, x, y, z, 0.5);
  for (int x = 0; x < 3; x++)
    for (int y = 0; y < 3; y++)
      for (int z = 0; z < 3; z++) {
        size_t p = (size_t)(9 * x + 3 * y + z);
        add_c(&s, (size_t)(9 * ((x + 1) % 3) + 3 * y + z), p, 2, 0, 0);
        add_c(&s, (size_t)(9 * x + 3 * ((y + 1) % 3) + z), p, 0, 1, 0);
        add_c(&s, (size_t)(9 * x + 3 * y + (z + 1) % 3), p, 0, 0, 1);
      }
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.mu = 0.3;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.contacts == 81 && st.M == 162 && st.C == 6,
         "cubic: 81 contacts, M = 162, C = 6");
  tap_ok(st.N4 == 27 && st.M4 == 162 && st.Cstar == 6 && st.phi_r == 0
             && st.nustar == st.nu,
         "cubic: no rattler, C* = 6, nu* = nu");
  tap_near(st.nu, PI / 6, EPS8, 0, "cubic: nu = pi/6");
  int diag_ok = 1;
  double want_sig[9] = { 2, 0, 0, 0, 1, 0, 0, 0, 1 };
  for (int q = 0; q < 9; q++)
    diag_ok = diag_ok && fabs(st.sigma[q] - want_sig[q]) <= 4 * DBL_EPSILON;
  tap_ok(diag_ok, "cubic: sigma = diag(2,1,1) (contacts across the boundary "
                  "by minimum image)");
  int fab_ok = 1;
  for (int q = 0; q < 9; q++)
    fab_ok
        = fab_ok
          && fabs(st.fabric[q] - (q % 4 == 0 ? 1.0 / 3 : 0)) <= 4 * DBL_EPSILON;
  tap_ok(fab_ok, "cubic: fabric = I/3");
  tap_near(st.fabric_v[0], PI / 3, EPS8, 0, "cubic: F^v_xx = pi/3");
  tap_near(st.Fv, PI, EPS8, 0, "cubic: F_v = pi");
  tap_near(st.g3, 1, EPS8, 0, "cubic: g3 = 1");
  tap_near(st.fn_mean, 4.0 / 3, 4 * DBL_EPSILON, 0, "cubic: <f_n> = 4/3");
  tap_ok(st.n_strong == 27 && st.n_weak == 54, "cubic: 27 strong, 54 weak");
  /* frictionless forces: f_t = 0 < mu f_n: all sticking */
  tap_ok(st.n_sst == 27 && st.n_wst == 54 && st.n_sliding == 0,
         "cubic: no tangential force: 27 sst, 54 wst");
  tap_ok(fabs(st.sigma_strong[0] - 2) <= 4 * DBL_EPSILON
             && st.sigma_strong[4] == 0 && st.sigma_weak[0] == 0
             && fabs(st.sigma_weak[4] - 1) <= 4 * DBL_EPSILON
             && fabs(st.sigma_weak[8] - 1) <= 4 * DBL_EPSILON,
         "cubic: sub-network stresses diag(2,0,0) and diag(0,1,1)");
  tap_ok(st.fabric_strong[0] == 1 && st.fabric_strong[4] == 0
             && st.fabric_weak[0] == 0 && st.fabric_weak[4] == 0.5
             && st.fabric_weak[8] == 0.5,
         "cubic: sub-network fabrics diag(1,0,0), diag(0,1/2,1/2)");
  /* the same with the box not periodic: the 27 wrapping contacts per axis
   * get l = -2 e_a and the stress changes: sigma_xx = (18*2 - 9*2*2)/27 = 0 */
  s.box.periodic[0] = 0;
  compute(&s, &o, &st);
  tap_ok(fabs(st.sigma[0]) <= 8 * DBL_EPSILON,
         "cubic, x not periodic: wrapping contacts reverse (sigma_xx = 0)");
  gn_snapshot_free(&s);
}

/* Periodic FCC (kind 0) or BCC (kind 1) lattice of cells^3 unit cells,
 * nearest neighbours at distance 1, r = 1/2, a unit repulsive normal force
 * on every nearest-neighbour contact (found by distance in the test).
 * Closed forms: C = C* = 12 (FCC) or 8 (BCC), phi_r = 0; nu = pi/(3 sqrt 2)
 * (FCC: 4 spheres of volume pi/6 in a^3, a = sqrt 2) or pi sqrt(3)/8 (BCC:
 * 2 in a^3, a = 2/sqrt 3); fabric I/3 by cubic symmetry (each neighbour
 * shell is invariant under the 48 cube symmetries, so sum n n is a multiple
 * of I, of trace = number of contacts); with |l| = 1 and f = n the stress is
 * (1/V) sum n (x) n = (M/2)/(3V) I (M/2 pair contacts), F_v = nu C (g3 = 1
 * for equal spheres); every f_n equals <f_n> = 1, so no contact is strong
 * (imole Eq. 23 f* > 1) -- although f.n differs from 1 in its last bits. */
static void
lattice(int kind, int cells)
{
  static const double fcc[4][3]
      = { { 0, 0, 0 }, { 0.5, 0.5, 0 }, { 0.5, 0, 0.5 }, { 0, 0.5, 0.5 } };
  static const double bcc[2][3] = { { 0, 0, 0 }, { 0.5, 0.5, 0.5 } };
  int nb = kind == 0 ? 4 : 2;
  double a = kind == 0 ? sqrt(2.0) : 2 / sqrt(3.0), L = cells * a;
  const char *name = kind == 0 ? "FCC" : "BCC";
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 7;
  box(&s, 0, L, 1, 1, 1);
  long id = 1;
  for (int x = 0; x < cells; x++)
    for (int y = 0; y < cells; y++)
      for (int z = 0; z < cells; z++)
        for (int b = 0; b < nb; b++) {
          const double *o = kind == 0 ? fcc[b] : bcc[b];
          add_p(&s, id++, (x + o[0]) * a, (y + o[1]) * a, (z + o[2]) * a, 0.5);
        }
  for (size_t i = 0; i < s.n; i++)
    for (size_t j = i + 1; j < s.n; j++) {
      double d[3];
      gn_box_min_image(&s.box, s.x + 3 * i, s.x + 3 * j, d);
      double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (fabs(r - 1) < 1e-9)
        add_c(&s, i, j, d[0] / r, d[1] / r, d[2] / r);
    }
  double cn = kind == 0 ? 12 : 8;
  double nu = kind == 0 ? PI / (3 * sqrt(2.0)) : PI * sqrt(3.0) / 8;
  double N = (double)s.n, V = L * L * L;
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.mu = 0.5;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.contacts == (size_t)(cn * N / 2) && st.C == cn && st.N4 == N
             && st.Cstar == cn && st.phi_r == 0,
         "%s: C = C* = %g, no rattler (%zu contacts)", name, cn, st.contacts);
  char what[96];
  snprintf(what, sizeof what, "%s: nu = %.16g", name, nu);
  tap_near(st.nu, nu, EPS8, 0, what);
  int fab_ok = 1, sig_ok = 1;
  double p_ref = (cn * N / 2) / (3 * V);
  for (int q = 0; q < 9; q++) {
    double want = q % 4 == 0 ? 1.0 / 3 : 0;
    fab_ok = fab_ok && fabs(st.fabric[q] - want) <= 64 * DBL_EPSILON;
    sig_ok = sig_ok && fabs(st.sigma[q] - 3 * p_ref * want) <= 1e-13 * p_ref;
  }
  tap_ok(fab_ok, "%s: fabric = I/3 (cubic symmetry)", name);
  tap_ok(sig_ok, "%s: sigma = (M/2)/(3V) I = %.16g I to 1e-13", name, p_ref);
  snprintf(what, sizeof what, "%s: F_v = nu C", name);
  tap_near(st.Fv, nu * cn, 1e-13, 0, what);
  snprintf(what, sizeof what, "%s: g3 = 1", name);
  tap_near(st.g3, 1, 1e-13, 0, what);
  snprintf(what, sizeof what, "%s: <f_n> = 1", name);
  tap_near(st.fn_mean, 1, 1e-15, 0, what);
  tap_ok(st.n_strong == 0 && st.n_weak == cn * N / 2,
         "%s: equal forces: no strong contact (f* = 1 up to rounding)", name);
  tap_ok(st.n_sliding == 0 && st.n_sst == 0 && st.n_wst == cn * N / 2,
         "%s: frictionless forces at mu = 0.5: every contact weak sticking",
         name);
  gn_snapshot_free(&s);
}

static void
triangle(void)
{
  /* Equilateral triangle of side 1 in the xy plane, r = 1/2, box [-5,5]^3
   * (V = 1000).  Normals at 0, 60 and 120 degrees: sum n n = diag(3/2,
   * 3/2, 0) (cos^2: 1 + 1/4 + 1/4; sin cos: 0 + sqrt3/4 - sqrt3/4), fabric
   * = diag(1/2, 1/2, 0).  Unit repulsive forces: sigma = diag(3/2,3/2,0)/V.
   * C = 2: cmin 2 keeps all, cmin 3 removes all (N4 = 0, phi_r = 1). */
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 3;
  box(&s, -5, 5, 0, 0, 0);
  double h = sqrt(3.0) / 2;
  add_p(&s, 1, 0, 0, 0, 0.5);
  add_p(&s, 2, 1, 0, 0, 0.5);
  add_p(&s, 3, 0.5, h, 0, 0.5);
  add_c(&s, 1, 0, 1, 0, 0);    /* 2 <- 1, n = (1,0,0) */
  add_c(&s, 2, 0, 0.5, h, 0);  /* 3 <- 1, n = (1/2, h) */
  add_c(&s, 2, 1, -0.5, h, 0); /* 3 <- 2, n = (-1/2, h) */
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.cmin = 2;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.C == 2 && st.N4 == 3 && st.Cstar == 2, "triangle: C = C* = 2");
  tap_near(st.fabric[0], 0.5, EPS8, 0, "triangle: Fxx = 1/2");
  tap_near(st.fabric[4], 0.5, EPS8, 0, "triangle: Fyy = 1/2");
  tap_ok(fabs(st.fabric[1]) <= EPS8 && st.fabric[8] == 0,
         "triangle: Fxy = 0, Fzz = 0");
  tap_near(st.sigma[0], 1.5e-3, EPS8, 0, "triangle: sxx = 3/2 / V");
  tap_near(st.sigma[4], 1.5e-3, EPS8, 0, "triangle: syy = 3/2 / V");
  tap_ok(fabs(st.sigma[1]) <= 1e-3 * EPS8 && fabs(st.sigma[3]) <= 1e-3 * EPS8,
         "triangle: sxy = syx = 0");
  o.cmin = 3;
  compute(&s, &o, &st);
  tap_ok(st.N4 == 0 && st.phi_r == 1 && isnan(st.Cstar),
         "triangle, cmin 3: all three are rattlers");
  gn_snapshot_free(&s);
}

static void
across(void)
{
  /* Box [0,10)^3 periodic in x.  i at x = 0.4, j at x = 9.6 (r = 0.5):
   * their contact goes through the boundary, l = 0.4 - 9.6 + 10 = 0.8 (not
   * -9.2).  f on i = (1,0,0): sigma_xx = 0.8/1000. */
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 4;
  box(&s, 0, 10, 1, 0, 0);
  add_p(&s, 1, 0.4, 5, 5, 0.5);
  add_p(&s, 2, 9.6, 5, 5, 0.5);
  add_c(&s, 0, 1, 1, 0, 0);
  gn_state_opts o;
  gn_state_opts_init(&o);
  gn_state st;
  compute(&s, &o, &st);
  tap_near(st.sigma[0], 0.8e-3, 1e-14, 0,
           "across the boundary, by centres: sxx = 0.8/V");
  tap_ok(st.fabric[0] == 1, "across: fabric along x");
  double l[3];
  gn_state_branch(&s, 0, l);
  tap_near(l[0], 0.8, 1e-14, 0, "across: branch vector +0.8 (minimum image)");
  /* unwrapped coordinates (i three boxes further, image flag 3): the same
   * contact; |d| > 3L/2 goes through nearbyint, as gn_box_min_image */
  s.x[0] = 30.4;
  gn_state_branch(&s, 0, l);
  double ref[3];
  gn_box_min_image(&s.box, s.x, s.x + 3, ref);
  tap_ok(l[0] == ref[0] && fabs(l[0] - 0.8) <= 1e-14,
         "across, unwrapped by 3 boxes: l = 0.8 = gn_box_min_image's");
  s.x[0] = -9.6; /* d = -19.2: one box the other way, +2 L */
  gn_state_branch(&s, 0, l);
  gn_box_min_image(&s.box, s.x, s.x + 3, ref);
  tap_ok(l[0] == ref[0] && fabs(l[0] - 0.8) <= 1e-14,
         "across, unwrapped by -2 boxes: l = 0.8 = gn_box_min_image's");
  s.x[0] = 0.4;
  /* by the contact point at x = 0 (= 10): l = mi(0.4 - 0) - mi(9.6 - 0) */
  gn_snapshot_reserve_contacts(&s, 1, GN_SNAPSHOT_HAS_CPOINT);
  s.cpoint[0] = 10;
  s.cpoint[1] = 5;
  s.cpoint[2] = 5;
  compute(&s, &o, &st);
  tap_near(st.sigma[0], 0.8e-3, 1e-14, 0, "across, by contact point: 0.8/V");
  /* by the branch field, which takes precedence */
  gn_snapshot_reserve_contacts(&s, 1, GN_SNAPSHOT_HAS_BRANCH);
  s.branch[0] = 0.75;
  s.branch[1] = 0;
  s.branch[2] = 0;
  compute(&s, &o, &st);
  tap_ok(st.sigma[0] == 0.75e-3 || fabs(st.sigma[0] - 0.75e-3) <= 1e-18,
         "across, by branch field: it is used as given");
  /* a triclinic box, tilt xy = 0.5, periodic in y (L = 10): j at
   * (1.5, 9.6) seen from i at (2, 0.4) is the image j - (xy, Ly, 0) =
   * (1.0, -0.4), so l = (1.0, 0.8), not (0.5, -9.2) nor (0.5, 0.8) */
  gn_snapshot_clear(&s);
  box(&s, 0, 10, 0, 1, 0);
  s.box.xy = 0.5;
  add_p(&s, 1, 2.0, 0.4, 5, 0.64);
  add_p(&s, 2, 1.5, 9.6, 5, 0.64);
  add_c(&s, 0, 1, 1, 0, 0);
  gn_state_branch(&s, 0, l);
  tap_ok(fabs(l[0] - 1.0) <= 1e-15 && fabs(l[1] - 0.8) <= 1e-14 && l[2] == 0,
         "triclinic box: the branch vector through the tilted boundary is "
         "(1.0, 0.8, 0)");
  compute(&s, &o, &st);
  tap_ok(fabs(st.sigma[0] - 1.0e-3) <= 1e-17
             && fabs(st.sigma[1] - 0.8e-3) <= 1e-17 && st.sigma[3] == 0,
         "triclinic: sigma_xx = 1.0/V, sigma_xy = 0.8/V (V = 1000)");
  gn_snapshot_free(&s);
}

static void
cascade(void)
{
  /* Contact graph (geometry irrelevant): a complete graph K5 on particles
   * 0-4 (4 contacts each), particle 5 (B) joined to 0, 1, 2 and to
   * particle 6 (R), which has no other contact.  cmin 4:
   *   single pass: R (1 contact) is the only rattler; N4 = 6,
   *     M4 = 4+1 + 4+1 + 4+1 + 4 + 4 + 4 (B) = 27, C* = 27/6, phi_r = 1/7;
   *   iterative: removing R leaves B with 3 < 4, B goes too; 0, 1, 2 fall
   *     back to 4: N4 = 5, M4 = 20, C* = 4, phi_r = 2/7.
   * M = 2 (10 + 3 + 1) = 28, C = 4 either way. */
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 5;
  box(&s, 0, 100, 0, 0, 0);
  for (int p = 0; p < 7; p++)
    add_p(&s, p + 1, 10 + 10 * p, 10 + 3 * p, 50, 0.5);
  for (size_t a = 0; a < 5; a++)
    for (size_t b = a + 1; b < 5; b++)
      add_c(&s, a, b, 1, 0, 0);
  add_c(&s, 5, 0, 1, 0, 0);
  add_c(&s, 1, 5, 1, 0, 0);
  add_c(&s, 5, 2, 1, 0, 0);
  add_c(&s, 6, 5, 1, 0, 0);
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.single_pass = 1;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.M == 28 && st.C == 4, "cascade: M = 28, C = 4");
  tap_ok(st.N4 == 6 && st.M4 == 27 && st.Cstar == 27.0 / 6
             && st.phi_r == 1.0 / 7,
         "cascade, single pass: N4 = 6, M4 = 27, phi_r = 1/7");
  o.single_pass = 0;
  compute(&s, &o, &st);
  tap_ok(st.N4 == 5 && st.M4 == 20 && st.Cstar == 4 && st.phi_r == 2.0 / 7,
         "cascade, iterative: B becomes a rattler: N4 = 5, C* = 4, "
         "phi_r = 2/7");
  tap_near(st.nustar, 5 * (PI / 6) / 1e6, EPS8, 0,
           "cascade: nu* counts the 5 remaining spheres");
  unsigned char gone[7];
  double n4, m4;
  gn_errctx e;
  int rc = gn_state_rattlers(&s, 4, 0, &work, gone, &n4, &m4, &e);
  tap_ok(rc == GN_OK && gone[5] && gone[6] && !gone[0] && !gone[4] && n4 == 5
             && m4 == 20,
         "gn_state_rattlers: particles 5 and 6 are the rattlers");
  gn_snapshot_free(&s);
}

static void
deep_cascade(int tail)
{
  /* A ring of 10 particles (0-9, each with its two neighbours) and a path
   * of `tail` particles hanging from particle 0 (10 joined to 0, 11 to 10,
   * ...).  cmin 2: the free end has 1 contact, goes, and its neighbour
   * then has 1: the whole path peels, one particle a round (deeper than
   * the one sweep before the adjacency when tail > 1); the ring is left
   * with 2 contacts each.  Closed form: N4 = 10, M4 = 20, C* = 2, phi_r =
   * tail / (10 + tail). */
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 6;
  box(&s, 0, 100, 0, 0, 0);
  int n = 10 + tail;
  for (int p = 0; p < n; p++)
    add_p(&s, p + 1, 1 + p, 50, 50, 0.4);
  for (size_t a = 0; a < 10; a++)
    add_c(&s, a, (a + 1) % 10, 1, 0, 0);
  for (size_t a = 10; a < (size_t)n; a++)
    add_c(&s, a, a == 10 ? 0 : a - 1, 1, 0, 0);
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.cmin = 2;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.N4 == 10 && st.M4 == 20 && st.Cstar == 2
             && st.phi_r == (double)tail / n,
         "rattler path of %d on a ring, cmin 2: the path peels, N4 = 10, "
         "M4 = 20, C* = 2, phi_r = %d/%d (N4 %g, M4 %g)",
         tail, tail, n, st.N4, st.M4);
  unsigned char gone[80];
  double n4, m4;
  gn_errctx e;
  int rc = gn_state_rattlers(&s, 2, 0, &work, gone, &n4, &m4, &e);
  int ok = rc == GN_OK && n4 == 10 && m4 == 20;
  for (int p = 0; p < n; p++)
    ok &= gone[p] == (p >= 10);
  tap_ok(ok,
         "gn_state_rattlers, path of %d: gone = 1 for the path, 0 for "
         "the ring",
         tail);
  gn_snapshot_free(&s);
}

static uint64_t kc_rng = 0x2545f4914f6cdd1du;

/* The k-core by its definition, slowly: remove every particle with fewer
 * than cmin contacts among those left, all at once, until none is removed
 * (one full scan of the contacts a round, no adjacency); the reference of
 * random_cores.  gone[p] 1 for the removed; *m4 the contacts among the
 * others counted from both ends. */
static size_t
naive_core(const gn_snapshot *s, size_t cmin, unsigned char *gone, double *m4)
{
  size_t n = s->n, left = n;
  size_t *deg = calloc(n ? n : 1, sizeof *deg);
  memset(gone, 0, n);
  for (int more = 1; more;) {
    memset(deg, 0, n * sizeof *deg);
    for (size_t c = 0; c < s->m; c++)
      if (!gone[s->i[c]] && !gone[s->j[c]]) {
        deg[s->i[c]]++;
        deg[s->j[c]]++;
      }
    more = 0;
    for (size_t p = 0; p < n; p++)
      if (!gone[p] && deg[p] < cmin) {
        gone[p] = 1;
        left--;
        more = 1;
      }
  }
  double m = 0;
  for (size_t c = 0; c < s->m; c++)
    if (!gone[s->i[c]] && !gone[s->j[c]])
      m += 2;
  *m4 = m;
  free(deg);
  return left;
}

static void
random_cores(void)
{
  /* Random contact graphs of 300..3000 particles with cmin + 0.5 to cmin
   * + 3.5 contacts a particle on average, cmin 2..5 (the k-core peels in
   * cascades from one to dozens of rounds deep, through the sweep and the
   * 32-bit adjacency of state.c rattlers), some pairs repeated:
   * gn_state_rattlers' gone, N4 and M4 against naive_core, the
   * definition's repeated removal. */
  int bad = 0, graphs = 0, deep = 0;
  char why[160] = "";
  for (int g = 0; g < 60; g++) {
    gn_snapshot s;
    gn_snapshot_init(&s);
    s.step = g;
    box(&s, 0, 100, 0, 0, 0);
    size_t n = 300 + tu_xorshift64star(&kc_rng) % 2700;
    size_t cmin = 2 + (size_t)g % 4;
    double per = (double)cmin + 0.5
                 + 3.0 * (double)(tu_xorshift64star(&kc_rng) % 1000) / 1000;
    for (size_t p = 0; p < n; p++)
      add_p(&s, (long)p + 1, 1 + 0.01 * (double)p, 50, 50, 0.4);
    size_t m = (size_t)(per * (double)n / 2);
    for (size_t c = 0; c < m; c++) {
      size_t i = tu_xorshift64star(&kc_rng) % n;
      size_t j = (i + 1 + tu_xorshift64star(&kc_rng) % (n - 1)) % n;
      add_c(&s, i, j, 1, 0, 0);
    }
    unsigned char *gone = malloc(n), *ref = malloc(n);
    double n4, m4, rm4;
    gn_errctx e;
    int rc = gn_state_rattlers(&s, (int)cmin, 0, &work, gone, &n4, &m4, &e);
    size_t left = naive_core(&s, cmin, ref, &rm4);
    int ok = rc == GN_OK && n4 == (double)left && m4 == rm4
             && memcmp(gone, ref, n) == 0;
    deep += left > 0 && left < n;
    graphs++;
    if (!ok && bad++ == 0)
      snprintf(why, sizeof why,
               ": graph %d (n %zu, m %zu, cmin %zu): N4 %g vs %zu, M4 %g vs "
               "%g",
               g, n, m, cmin, n4, left, m4, rm4);
    free(gone);
    free(ref);
    gn_snapshot_free(&s);
  }
  tap_ok(bad == 0 && deep > 10,
         "%d random graphs (%d with a core and rattlers): gn_state_rattlers' "
         "gone, N4, M4 = the repeated removal's%s",
         graphs, deep, why);
}

static void
walls_and_more(void)
{
  /* One particle r = 1/2 at (0,0,0.5) on a wall z = 0 (contact point at the
   * origin), pushed up by f = (0,0,3): l = x_i - c = (0,0,0.5), sigma_zz =
   * 1.5/V, V = 8 (box [-1,1]^3).  Mass 2, velocity (1,0,0): kinetic
   * sigma_xx = 2/8.  A second record with delta < 0 is open: ignored. */
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 6;
  box(&s, -1, 1, 0, 0, 0);
  gn_snapshot_reserve_particles(&s, 2,
                                GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS);
  add_p(&s, 1, 0, 0, 0.5, 0.5);
  add_p(&s, 2, 0, 0, -0.6, 0.5);
  s.v[0] = 1;
  s.v[1] = s.v[2] = 0;
  s.mass[0] = 2;
  s.v[3] = s.v[4] = s.v[5] = 0;
  s.mass[1] = 1;
  gn_snapshot_reserve_contacts(&s, 2,
                               GN_SNAPSHOT_HAS_CPOINT | GN_SNAPSHOT_HAS_DELTA);
  add_c(&s, 0, GN_SNAPSHOT_NO_PARTICLE, 0, 0, 3);
  s.cpoint[0] = s.cpoint[1] = s.cpoint[2] = 0;
  s.delta[0] = 0;
  add_c(&s, 0, 1, 0, 0, 7);
  s.cpoint[3] = s.cpoint[4] = 0;
  s.cpoint[5] = -0.05;
  s.delta[1] = -0.1;
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.cmin = 1;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.contacts == 1 && st.walls == 1 && st.open == 1,
         "wall + open: 1 contact used (a wall), 1 open skipped");
  tap_ok(st.M == 1 && st.N4 == 1 && st.phi_r == 0.5,
         "wall contact counts for its particle only");
  tap_ok(st.sigma[8] == 1.5 / 8, "wall: sigma_zz = f l / V with l = x - c");
  tap_ok(st.sigma_kin[0] == 2.0 / 8 && st.sigma[0] == 2.0 / 8
             && !(st.flags & GN_STATE_FLAG_NO_KINETIC),
         "kinetic part m v v / V, compression positive");
  tap_ok(st.fabric[8] == 1, "wall contact in the fabric");
  /* without the contact point the wall contact has no lever arm */
  s.has &= ~(unsigned)GN_SNAPSHOT_HAS_CPOINT;
  compute(&s, &o, &st);
  tap_ok(st.sigma[8] == 0 && (st.flags & GN_STATE_FLAG_WALL_NOGEOM) && st.M == 1
             && (st.flags & GN_STATE_FLAG_NO_CONTACTS) == 0,
         "wall without geometry: counted, out of the stress, flagged");
  /* zero contacts */
  s.m = 0;
  s.has &= ~(unsigned)(GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS);
  compute(&s, &o, &st);
  tap_ok((st.flags & GN_STATE_FLAG_NO_CONTACTS)
             && (st.flags & GN_STATE_FLAG_NO_KINETIC) && st.C == 0
             && st.sigma[0] == 0 && isnan(st.fabric[0]) && isnan(st.fn_mean)
             && st.phi_r == 1,
         "zero contacts: C = 0, stress 0, fabric and <f_n> nan, flagged");
  /* bad options and a bad box */
  gn_errctx e;
  o.cmin = 0;
  tap_ok(gn_state_compute(&s, &o, &work, &st, &e) == GN_EINVAL,
         "cmin 0 is invalid");
  o.cmin = 4;
  o.slide_tol = 1;
  tap_ok(gn_state_compute(&s, &o, &work, &st, &e) == GN_EINVAL,
         "slide_tol 1 is invalid");
  o.slide_tol = 0;
  o.strong_tol = -1e-9;
  tap_ok(gn_state_compute(&s, &o, &work, &st, &e) == GN_EINVAL,
         "strong_tol < 0 is invalid");
  o.strong_tol = 0;
  s.box.hi[1] = s.box.lo[1];
  tap_ok(gn_state_compute(&s, &o, &work, &st, &e) == GN_EDOM,
         "a flat box is a domain error");
  gn_snapshot_free(&s);
}

/* The value of the column `name` of st (NaN, and a failed test, when there
 * is no such column). */
static double
col(const gn_state *st, const char *name)
{
  size_t k;
  if (!tap_ok(gn_state_column_find(name, &k) == GN_OK, "column %s exists",
              name))
    return NAN;
  return gn_state_column_value(st, k);
}

static void
columns(void)
{
  /* the registry: unique names that find() returns, units and meanings */
  size_t n = gn_state_column_count(), bad = 0;
  for (size_t k = 0; k < n; k++) {
    const gn_state_column *c = gn_state_column_get(k);
    size_t back;
    if (!c || !c->name[0] || !c->unit[0] || !c->meaning[0]
        || gn_state_column_find(c->name, &back) != GN_OK || back != k)
      bad++;
  }
  tap_ok(n >= 100 && bad == 0 && gn_state_column_get(n) == NULL,
         "columns: %zu, each named, with unit and meaning, found by name", n);
  size_t k;
  tap_ok(gn_state_column_find("nope", &k) == GN_EINVAL,
         "columns: an unknown name is GN_EINVAL");

  /* the pair of pair() with cmin 1, mu 0.5, k = 1/4: sigma = [[2, 0, 0],
   * [1, 0, 0], [0, 0, 0]]/125, so p = 2/375, s_xy = 1/250, A_xy = -1/250,
   * |A| = 1/250; p* = 2 <r> p / k = 2 (1/2) (2/375) 4 = 8/375.  The
   * symmetric part [[2, 1/2], [1/2, 0]]/125 (+ 0) has the eigenvalues
   * (1 +- sqrt(5/4))/125 and 0; sigma_dev = sqrt(3 J2) with J2 = the sum of
   * the squared deviator eigenvalues / 2.  Fabric diag(1, 0, 0): F_dev =
   * sqrt(3 (4/9 + 1/9 + 1/9)/2) = 1, its eigenvector x at 90 degrees to z;
   * e2 = e3 = 0 is a degenerate pair (flag 128). */
  gn_snapshot s;
  pair_snapshot(&s, 7);
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.cmin = 1;
  o.mu = 0.5;
  o.k = 0.25;
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(col(&st, "step") == 7 && isnan(col(&st, "time")) && col(&st, "N") == 2
             && col(&st, "V") == 125,
         "columns: step 7, time nan (none in the snapshot), N 2, V 125");
  tap_near(col(&st, "p"), 2.0 / 375, EPS8, 0, "columns: p = 2/375");
  tap_near(col(&st, "sxy"), 1.0 / 250, EPS8, 0, "columns: sxy = 1/250");
  tap_near(col(&st, "axy"), -1.0 / 250, EPS8, 0, "columns: axy = -1/250");
  tap_near(col(&st, "sskew"), 1.0 / 250, EPS8, 0, "columns: sskew = 1/250");
  tap_near(col(&st, "pnd"), 8.0 / 375, EPS8, 0, "columns: pnd = 8/375");
  double e1 = (1 + sqrt(1.25)) / 125, e3 = (1 - sqrt(1.25)) / 125;
  double pp = 2.0 / 375, d1 = e1 - pp, d2 = -pp, d3 = e3 - pp;
  double sdev = sqrt(1.5 * (d1 * d1 + d2 * d2 + d3 * d3));
  tap_near(col(&st, "s1"), e1, 1e-14, 0, "columns: s1 = (1 + sqrt(5/4))/125");
  tap_near(col(&st, "s2"), 0, 0, 1e-17, "columns: s2 = 0");
  tap_near(col(&st, "s3"), e3, 1e-14, 0, "columns: s3 = (1 - sqrt(5/4))/125");
  tap_near(col(&st, "sigdev"), sdev, 1e-14, 0, "columns: sigdev = sqrt(3 J2)");
  tap_near(col(&st, "sdev"), sdev / pp, 1e-14, 0, "columns: sdev = sigdev/p");
  tap_near(col(&st, "Fdev"), 1, 1e-14, 0, "columns: Fdev of diag(1,0,0) = 1");
  tap_near(col(&st, "Ftheta1"), 90, 1e-12, 0, "columns: Ftheta1 = 90 (x, z)");
  tap_ok(col(&st, "weak") == 1 && col(&st, "strong") == 0
             && col(&st, "sliding") == 1 && col(&st, "wsl") == 1,
         "columns: the one contact is weak and sliding");
  tap_ok((long)col(&st, "flags") & GN_STATE_FLAG_FABRIC_DEGEN,
         "columns: flags has 128 (fabric eigenvalues 0, 0)");
  tap_ok(gn_state_column_get(0)->integer && !gn_state_column_get(1)->integer,
         "columns: step is an integer, time not");
  o.k = NAN;
  compute(&s, &o, &st);
  tap_ok(isnan(col(&st, "pnd")), "columns: pnd nan without k");
  /* a column whose bits were not computed is nan, not 0 */
  o.want = GN_STATE_WANT_FABRIC;
  compute(&s, &o, &st);
  tap_ok(isnan(col(&st, "p")) && isnan(col(&st, "Fdev"))
             && col(&st, "Fxx") == 1,
         "columns: p and Fdev nan when only the fabric is computed");
  o.k = -1;
  gn_errctx e;
  gn_errctx_clear(&e);
  tap_ok(gn_state_compute(&s, &o, &work, &st, &e) == GN_EINVAL,
         "columns: k = -1 is GN_EINVAL");
  gn_snapshot_free(&s);
}

/* ---- the strain of the box (gn_state_strain) ----------------------------
 * Boxes of known deformation against closed forms derived by hand:
 * stretches of an orthogonal box give ln(L0/L) per axis; an affine simple
 * shear F = I + g e_x e_z (tilt xz = g Lz) has F F^T with eigenvalues
 * 1 + g^2/2 +- g sqrt(1 + g^2/4) = exp(+-2 asinh(g/2)) and principal axes
 * at tan(2 theta) = 2/g in the x-z plane, so -ln V has
 *   e_xz = -asinh(g/2)/sqrt(1 + g^2/4),
 *   e_xx = -e_zz = -(g/2) asinh(g/2)/sqrt(1 + g^2/4),  e_yy = 0. */
static gn_box
obox(double lx, double ly, double lz)
{
  gn_box b;
  memset(&b, 0, sizeof b);
  /* lo = 0: hi - lo = L exactly, so that the references below are the
   * closed forms of the lengths as given */
  b.hi[0] = b.lo[0] + lx;
  b.hi[1] = b.lo[1] + ly;
  b.hi[2] = b.lo[2] + lz;
  return b;
}

static void
strain_case(const char *name, const gn_box *ref, const gn_box *cur,
            const double want[6], double ev, double ed, double rel, double abs)
{
  gn_state st;
  memset(&st, 0, sizeof st);
  st.box = *cur;
  int rc = gn_state_strain(&st, ref, NULL);
  tap_ok(rc == GN_OK && (st.done & GN_STATE_WANT_STRAIN), "%s: strain computed",
         name);
  static const char *comp[6] = { "exx", "eyy", "ezz", "exy", "exz", "eyz" };
  int ok = 1;
  for (int k = 0; k < 6; k++)
    if (!(fabs(st.strain[k] - want[k]) <= abs + rel * fabs(want[k]))) {
      tap_diag("%s: %s = %.17g, expected %.17g", name, comp[k], st.strain[k],
               want[k]);
      ok = 0;
    }
  tap_ok(ok, "%s: the six components", name);
  char what[128];
  snprintf(what, sizeof what, "%s: eps_v", name);
  tap_near(st.eps_v, ev, rel, abs, what);
  snprintf(what, sizeof what, "%s: eps_dev", name);
  tap_near(st.eps_dev, ed, rel, abs, what);
  /* the registry reads the same fields */
  size_t k;
  tap_ok(gn_state_column_find("eps_dev", &k) == GN_OK
             && gn_state_column_value(&st, k) == st.eps_dev
             && gn_state_column_find("ezz", &k) == GN_OK
             && gn_state_column_value(&st, k) == st.strain[2],
         "%s: columns eps_dev and ezz", name);
}

static void
strain(void)
{
  gn_box r = obox(2, 3, 4);
  /* uniaxial compression along z by 10 %: e_zz = ln(1/0.9) = eps_v =
   * eps_dev (sqrt(3 J2) of (0, 0, e) is |e|, the sign of e_zz - 0) */
  double ezz = -log(0.9);
  gn_box b = obox(2, 3, 4 * 0.9);
  double u[6] = { 0, 0, ezz, 0, 0, 0 };
  strain_case("uniaxial 10 %", &r, &b, u, ezz, ezz, 4 * DBL_EPSILON, 0);
  /* isotropic compression by 5 %: e = -ln 0.95 on each axis, eps_dev 0 */
  double ei = -log(0.95);
  b = obox(2 * 0.95, 3 * 0.95, 4 * 0.95);
  double iso[6] = { ei, ei, ei, 0, 0, 0 };
  strain_case("isotropic 5 %", &r, &b, iso, 3 * ei, 0, 8 * DBL_EPSILON, 1e-16);
  /* D2 (kumar-2014 Sec. 3.4): x stretched by e^a, z shortened by e^-a:
   * (-a, 0, a), eps_v 0, eps_dev = +sqrt(3) a */
  double a = 0.07;
  b = obox(2 * exp(a), 3, 4 * exp(-a));
  double d2[6] = { -a, 0, a, 0, 0, 0 };
  /* (the three logarithms of the rounded lengths sum to 0 within a few
   * 1e-16) */
  strain_case("D2", &r, &b, d2, 0, sqrt(3.0) * a, 1e-14, 4e-16);
  /* D3: x, y stretched by e^(a/2), z shortened by e^-a: eps_dev = +1.5 a */
  b = obox(2 * exp(0.5 * a), 3 * exp(0.5 * a), 4 * exp(-a));
  double d3[6] = { -a / 2, -a / 2, a, 0, 0, 0 };
  strain_case("D3", &r, &b, d3, 0, 1.5 * a, 1e-14, 4e-16);
  /* bounds away from 0: L = hi - lo rounds (|lo| = 10: within 2e-15) */
  gn_box rl = r, bl = obox(2, 3, 4 * 0.9);
  for (int k = 0; k < 3; k++) {
    rl.lo[k] -= 10;
    rl.hi[k] -= 10;
    bl.lo[k] -= 10;
    bl.hi[k] -= 10;
  }
  strain_case("uniaxial, lo = -10", &rl, &bl, u, ezz, ezz, 0, 2e-15);
  /* uniaxial extension: e_zz < 0, eps_dev < 0 (the uniaxial sign) */
  b = obox(2, 3, 4 * 1.2);
  double ext[6] = { 0, 0, -log(1.2), 0, 0, 0 };
  strain_case("extension", &r, &b, ext, -log(1.2), -log(1.2), 4 * DBL_EPSILON,
              0);
  /* a tiny strain keeps its digits: Lz = 4 (1 - 2^-40), e = -log1p(-2^-40)
   * (L0 - L exact), not a difference of logarithms near 1 */
  double t = ldexp(1.0, -40);
  b = obox(2, 3, 4 * (1 - t));
  double tiny[6] = { 0, 0, -log1p(-t), 0, 0, 0 };
  strain_case("tiny 2^-40", &r, &b, tiny, -log1p(-t), -log1p(-t),
              4 * DBL_EPSILON, 0);
  /* simple shear, tilt xz = g Lz (closed form above) */
  for (int k = 0; k < 2; k++) {
    double g = k == 0 ? 0.3 : 1e-9;
    b = obox(2, 3, 4);
    b.xz = g * 4;
    double h = asinh(0.5 * g) / sqrt(1 + 0.25 * g * g);
    double sh[6] = { -0.5 * g * h, 0, 0.5 * g * h, 0, -h, 0 };
    /* eps_dev: sqrt(3 J2) of the deviator (sh is traceless), sign of
     * e_zz - e_xx/2 > 0 */
    double j2 = 0.5 * (sh[0] * sh[0] + sh[2] * sh[2]) + sh[4] * sh[4];
    char name[64];
    snprintf(name, sizeof name, "simple shear g = %g", g);
    strain_case(name, &r, &b, sh, 0, sqrt(3 * j2), 1e-12, 1e-16 * g);
  }
  /* a tilted reference: the same box is no strain; the box scaled by s in
   * every edge (tilts too) is -ln s I, whatever the tilt */
  gn_box rt = obox(2, 3, 4);
  rt.xy = 0.4;
  rt.xz = -0.7;
  rt.yz = 0.25;
  double zero[6] = { 0, 0, 0, 0, 0, 0 };
  strain_case("tilted, unchanged", &rt, &rt, zero, 0, 0, 0, 1e-16);
  double sc = 0.97;
  b = obox(2 * sc, 3 * sc, 4 * sc);
  b.xy = 0.4 * sc;
  b.xz = -0.7 * sc;
  b.yz = 0.25 * sc;
  double es = -log(sc);
  double scaled[6] = { es, es, es, 0, 0, 0 };
  strain_case("tilted, scaled", &rt, &b, scaled, 3 * es, 0, 1e-13, 1e-15);

  /* errors: no reference, a flat box */
  gn_state st;
  memset(&st, 0, sizeof st);
  st.box = obox(2, 3, 4);
  st.done = GN_STATE_WANT_STRAIN;
  tap_ok(gn_state_strain(&st, NULL, NULL) == GN_EDOM && isnan(st.eps_v)
             && isnan(st.strain[2]) && !(st.done & GN_STATE_WANT_STRAIN),
         "strain without a reference: GN_EDOM, NaN, the bit cleared");
  st.box.hi[2] = st.box.lo[2];
  tap_ok(gn_state_strain(&st, &r, NULL) == GN_EDOM && isnan(st.eps_dev),
         "strain of a flat box: GN_EDOM, NaN");

  /* through gn_state_compute: NaN without strain_ref, values with it, a
   * bad reference is GN_EINVAL */
  gn_snapshot s;
  pair_snapshot(&s, 3);
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.want = GN_STATE_WANT_STRAIN;
  compute(&s, &o, &st);
  size_t kv, kl;
  gn_state_column_find("eps_v", &kv);
  gn_state_column_find("Lz", &kl);
  tap_ok(isnan(gn_state_column_value(&st, kv))
             && gn_state_column_value(&st, kl) == 5,
         "compute without strain_ref: eps_v nan, Lz = 5");
  gn_box big = s.box;
  big.hi[2] += 1; /* Lz0 = 6 */
  o.strain_ref = &big;
  compute(&s, &o, &st);
  tap_near(gn_state_column_value(&st, kv), log(6.0 / 5.0), 2 * DBL_EPSILON, 0,
           "compute with strain_ref: eps_v = ln(6/5)");
  big.hi[0] = big.lo[0];
  gn_errctx e;
  gn_errctx_clear(&e);
  tap_ok(gn_state_compute(&s, &o, &work, &st, &e) == GN_EINVAL,
         "a flat reference box: GN_EINVAL");
  gn_snapshot_free(&s);
}

/* 7.  Particles 0, 1, 2 of masses 2, 3, 4; contact 0-1 with f = (1,2,3) on
 * 0, contact 1-2 open (delta < 0: left out), a wall contact on 2 with
 * f = (0,0,5); g = (0,0,-10).  By hand, res = F - sum f - m g:
 *   res0 = F0 - (1,2,3) + (0,0,20),  res1 = F1 + (1,2,3) + (0,0,30),
 *   res2 = F2 - (0,0,5) + (0,0,40);
 * with F0 = (1,2,-17), F1 = (0.5,-2,-33), F2 = (0,0,-35) that is
 * res = (0,0,0), (1.5,0,0), (0,0,0), exactly (sums of small binary
 * numbers).  Without g, res1 = (1.5,0,-30), res0_z = -20. */
static void
residual(void)
{
  gn_snapshot s;
  gn_snapshot_init(&s);
  box(&s, -5, 5, 0, 0, 0);
  add_p(&s, 1, 0, 0, 0, 0.5);
  add_p(&s, 2, 1, 0, 0, 0.5);
  add_p(&s, 3, 2, 0, 0, 0.5);
  add_c(&s, 0, 1, 1, 2, 3);
  add_c(&s, 1, 2, -1, 0, 1);
  add_c(&s, 2, GN_SNAPSHOT_NO_PARTICLE, 0, 0, 5);
  double g[3] = { 0, 0, -10 }, res[9];
  gn_errctx e;
  gn_errctx_clear(&e);
  tap_ok(gn_snapshot_residual(&s, g, res, &e) == GN_EINVAL
             && strstr(e.msg, "fx fy fz") != NULL,
         "residual without total forces: GN_EINVAL naming fx fy fz");
  gn_snapshot_reserve_particles(&s, 3, s.has | GN_SNAPSHOT_HAS_FORCE);
  static const double F[9] = { 1, 2, -17, 0.5, -2, -33, 0, 0, -35 };
  memcpy(s.force, F, sizeof F);
  gn_errctx_clear(&e);
  tap_ok(gn_snapshot_residual(&s, g, res, &e) == GN_EINVAL
             && strstr(e.msg, "masses") != NULL,
         "residual with gravity and no masses: GN_EINVAL");
  gn_snapshot_reserve_particles(&s, 3, s.has | GN_SNAPSHOT_HAS_MASS);
  s.mass[0] = 2;
  s.mass[1] = 3;
  s.mass[2] = 4;
  gn_snapshot_reserve_contacts(&s, 3, s.has | GN_SNAPSHOT_HAS_DELTA);
  s.delta[0] = 0.01;
  s.delta[1] = -0.1;
  s.delta[2] = 0.02;
  static const double want[9] = { 0, 0, 0, 1.5, 0, 0, 0, 0, 0 };
  int ok = gn_snapshot_residual(&s, g, res, &e) == GN_OK;
  double d = 0;
  for (int k = 0; k < 9; k++)
    d = fmax(d, fabs(res[k] - want[k]));
  tap_ok(ok && d == 0 && isfinite(res[3]),
         "residual under gravity: by hand exactly (max diff %g)", d);
  ok = gn_snapshot_residual(&s, NULL, res, &e) == GN_OK;
  tap_ok(ok && res[3] == 1.5 && res[5] == -30 && res[2] == -20 && res[8] == -40,
         "residual without gravity: res1 = (1.5,0,-30), res0_z = -20, "
         "res2_z = -40");
  gn_snapshot_free(&s);
}

/* A deterministic uniform in [0, 1) (xorshift64*). */
static double
u01(uint64_t *z)
{
  *z ^= *z >> 12;
  *z ^= *z << 25;
  *z ^= *z >> 27;
  return (double)((*z * 0x2545f4914f6cdd1dULL) >> 11) * 0x1.0p-53;
}

/* The classes by their definition, two passes in the order read: the
 * mean f_n, then each contact strong when f_n > <f_n> (1 + tol) (Eq. 23,
 * strong_tol = tol, <f_n> > 0 here), sliding when |f_t| >= mu f_n (1 -
 * 1e-9); the sums of the sub-networks (f (x) l and n (x) n) and of their
 * magnitudes (the scale of their rounding). */
typedef struct {
  double ns, nw, nsl, nst, ssl, wsl;
  double ss[9], sw[9], fs[9], fw[9], as[9], af[9];
} direct_cls;

static void
direct_classes(const gn_snapshot *s, double mu, double tol, direct_cls *d)
{
  memset(d, 0, sizeof *d);
  double sum = 0;
  for (int pass = 0; pass < 2; pass++)
    for (size_t c = 0; c < s->m; c++) {
      const double *xi = s->x + 3 * s->i[c], *xj = s->x + 3 * s->j[c];
      const double *f = s->f + 3 * c;
      double l[3] = { xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2] };
      double inv = 1.0 / sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      double n[3] = { l[0] * inv, l[1] * inv, l[2] * inv };
      double fn = f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
      if (pass == 0) {
        sum += fn;
        continue;
      }
      double mean = sum / (double)s->m;
      int strong = fn > mean + tol * fabs(mean);
      double t[3] = { f[0] - fn * n[0], f[1] - fn * n[1], f[2] - fn * n[2] };
      int slide = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2])
                  >= mu * fn * (1.0 - 1e-9);
      *(strong ? &d->ns : &d->nw) += 1;
      *(slide ? &d->nsl : &d->nst) += 1;
      if (slide)
        *(strong ? &d->ssl : &d->wsl) += 1;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          (strong ? d->ss : d->sw)[3 * a + b] += f[a] * l[b];
          (strong ? d->fs : d->fw)[3 * a + b] += n[a] * n[b];
          d->as[3 * a + b] += fabs(f[a] * l[b]);
          d->af[3 * a + b] += fabs(n[a] * n[b]);
        }
    }
}

/* got within the rounding of two sums of m terms of magnitudes abs (each
 * at most (m - 1) u abs, Higham 2002 eq. 4.4) and of one division. */
static int
within_sum(double got, double ref, double abs, size_t m)
{
  return fabs(got - ref)
         <= 2.0 * (double)m * DBL_EPSILON * abs + 4 * DBL_EPSILON * fabs(ref);
}

static void
classes_check(const gn_snapshot *s, const char *what)
{
  gn_state_opts o;
  gn_state_opts_init(&o);
  o.mu = 0.5;
  gn_state st;
  compute(s, &o, &st);
  direct_cls d;
  direct_classes(s, o.mu, o.strong_tol, &d);
  tap_ok(st.n_strong == d.ns && st.n_weak == d.nw && st.n_sliding == d.nsl
             && st.n_sticking == d.nst && st.n_ssl == d.ssl
             && st.n_wsl == d.wsl,
         "%s: strong %g weak %g, sliding %g (strong %g, weak %g), each "
         "contact as by its own test",
         what, st.n_strong, st.n_weak, st.n_sliding, st.n_ssl, st.n_wsl);
  int ok = 1;
  double V = st.volume;
  for (int q = 0; q < 9; q++) {
    ok &= within_sum(st.sigma_strong[q] * V, d.ss[q], d.as[q], s->m);
    ok &= within_sum(st.sigma_weak[q] * V, d.sw[q], d.as[q], s->m);
    ok &= d.ns == 0
          || within_sum(st.fabric_strong[q] * d.ns, d.fs[q], d.af[q], s->m);
    ok &= d.nw == 0
          || within_sum(st.fabric_weak[q] * d.nw, d.fw[q], d.af[q], s->m);
  }
  tap_ok(ok && isfinite(st.sigma_strong[0]) && isfinite(st.fabric_weak[0]),
         "%s: the strong and weak stresses and fabrics = the sums in the "
         "order read, within their rounding",
         what);
}

static void
classes_direct(void)
{
  /* 1. 4000 contacts between random particles in random directions, f_n
   * from -50 to 150 (tension and compression: buckets of both signs) and a
   * tangential part; some with f along the tangent only (f_n about 0) */
  gn_snapshot s;
  gn_snapshot_init(&s);
  box(&s, -100, 100, 0, 0, 0);
  uint64_t z = 0x9e3779b97f4a7c15ULL;
  for (long p = 0; p < 1500; p++)
    add_p(&s, p + 1, 100 * u01(&z) - 50, 100 * u01(&z) - 50, 100 * u01(&z) - 50,
          1);
  for (size_t c = 0; c < 4000; c++) {
    size_t i = (size_t)(1500 * u01(&z)), j = (size_t)(1500 * u01(&z));
    if (i == j)
      j = (i + 1) % 1500;
    const double *xi = s.x + 3 * i, *xj = s.x + 3 * j;
    double l[3] = { xi[0] - xj[0], xi[1] - xj[1], xi[2] - xj[2] };
    double L = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    double a = c % 97 == 0 ? 0 : 200 * u01(&z) - 50;
    double t[3] = { u01(&z) - 0.5, u01(&z) - 0.5, u01(&z) - 0.5 };
    double tl = (t[0] * l[0] + t[1] * l[1] + t[2] * l[2]) / (L * L);
    add_c(&s, i, j, a * l[0] / L + 20 * (t[0] - tl * l[0]),
          a * l[1] / L + 20 * (t[1] - tl * l[1]),
          a * l[2] / L + 20 * (t[2] - tl * l[2]));
  }
  classes_check(&s, "4000 random contacts");
  gn_snapshot_free(&s);

  /* 2. the threshold inside a crowded bucket: contacts along x (l = (1, 0,
   * 0), n exact, f_n = fx exactly): 300 at f_n 1, 300 at 3, 395 at 2 and
   * five next to the threshold 2 (1 + 1e-9) (+ the mean's own shift): 2 +
   * 4e-9 and 2 + 3e-9 strong, 2 + 1e-9 and 2 + 1e-10 weak, 2 weak; the
   * buckets of 1 and 3 whole.  The mean: (300 + 900 + 2 * 400 +
   * 8.1e-9)/1000 = 2 + 8.1e-12, the threshold 2 + 2.0081e-9. */
  gn_snapshot_init(&s);
  box(&s, -2000, 2000, 0, 0, 0);
  const double near[5] = { 2 + 4e-9, 2 + 3e-9, 2 + 1e-9, 2 + 1e-10, 2 };
  for (size_t c = 0; c < 1000; c++) {
    double y = (double)c;
    add_p(&s, 2 * (long)c + 1, 1, y, 0, 0.6);
    add_p(&s, 2 * (long)c + 2, 0, y, 0, 0.6);
    double fx = c < 300 ? 1 : c < 600 ? 3 : c < 995 ? 2 : near[c - 995];
    add_c(&s, 2 * c, 2 * c + 1, fx, 0.5 * (double)(c % 7) - 1.5, 0);
  }
  classes_check(&s, "the threshold among 400 equal f_n");
  gn_state st;
  gn_state_opts o;
  gn_state_opts_init(&o);
  compute(&s, &o, &st);
  tap_ok(st.n_strong == 302 && st.n_weak == 698,
         "the threshold among 400 equal f_n: 300 + 2 strong, by hand");
  gn_snapshot_free(&s);

  /* 3. and 4. (the second reading of 1537afd): along x as in 2.  A mean
   * of exactly 0, so the threshold is 0 itself, with f_n = 0 of both signs
   * and the smallest subnormals on both sides (multiples of 2^-1074, whose
   * sums are exact in any order): +2d x 5, -2d x 5, +d x 4, -d x 4, +0 x
   * 3, -0 x 3 -- strong are the 9 above 0, by hand.  A negative mean -2
   * (tension): -2 x 20 (equal to the mean, below the threshold -2 + 2e-9),
   * -1 x 10, -3 x 10 -- strong are the 10 at -1, by hand. */
  const double d = 4.9406564584124654e-324; /* 2^-1074 (C11 DBL_TRUE_MIN) */
  const double zero[6] = { 2 * d, -2 * d, d, -d, 0.0, -0.0 };
  const size_t zcount[6] = { 5, 5, 4, 4, 3, 3 };
  const double neg[3] = { -2, -1, -3 };
  const size_t ncount[3] = { 20, 10, 10 };
  for (int which = 0; which < 2; which++) {
    gn_snapshot_init(&s);
    box(&s, -2000, 2000, 0, 0, 0);
    size_t c = 0, nv = which ? 3 : 6;
    for (size_t v = 0; v < nv; v++)
      for (size_t k = 0; k < (which ? ncount[v] : zcount[v]); k++, c++) {
        double y = (double)c;
        add_p(&s, 2 * (long)c + 1, 1, y, 0, 0.6);
        add_p(&s, 2 * (long)c + 2, 0, y, 0, 0.6);
        add_c(&s, 2 * c, 2 * c + 1, which ? neg[v] : zero[v], 0, 0);
      }
    const char *what = which ? "a negative mean -2 with 20 f_n equal to it"
                             : "a mean of 0 with f_n of +-0 and subnormals";
    if (which) /* subnormal forces' stresses underflow: 3. counts only */
      classes_check(&s, what);
    compute(&s, &o, &st);
    size_t want = which ? 10 : 9;
    tap_ok(st.n_strong == (double)want && st.n_weak == (double)(c - want),
           "%s: %zu strong, %zu weak, by hand (%g, %g)", what, want, c - want,
           st.n_strong, st.n_weak);
    gn_snapshot_free(&s);
  }
}

/* gn_snapshot_index and gn_snapshot_find against the ids as added: a
 * compact range (the direct table: ids 5..104 shuffled), a sparse one
 * (open addressing: multiples of 2^40, which a table over the range could
 * not hold), each with ids below, between and above the range absent and
 * a repeated id refused. */
static void
snapshot_index(void)
{
  for (int sparse = 0; sparse < 2; sparse++) {
    gn_snapshot s;
    gn_snapshot_init(&s);
    long scale = sparse ? 1L << 40 : 1;
    for (long k = 0; k < 100; k++) /* 37 is coprime with 100: a shuffle */
      add_p(&s, (5 + (37 * k) % 100) * scale, (double)k, 0, 0, 0.5);
    gn_errctx e;
    gn_errctx_clear(&e);
    int rc = gn_snapshot_index(&s, &e);
    int ok = rc == GN_OK && s.lookup_direct == !sparse;
    for (long k = 0; k < 100; k++)
      ok &= gn_snapshot_find(&s, (5 + (37 * k) % 100) * scale) == (size_t)k;
    /* absent: next to the range (times the scale), and far outside it */
    const long near[] = { 4, 105, 0, 1000 }, far[] = { -1, LONG_MIN, LONG_MAX };
    for (size_t q = 0; q < 4; q++)
      ok &= gn_snapshot_find(&s, near[q] * scale) == GN_SNAPSHOT_NO_PARTICLE;
    for (size_t q = 0; q < 3; q++)
      ok &= gn_snapshot_find(&s, far[q]) == GN_SNAPSHOT_NO_PARTICLE;
    if (sparse)
      ok &= gn_snapshot_find(&s, 5 * scale + 1) == GN_SNAPSHOT_NO_PARTICLE;
    tap_ok(ok,
           "gn_snapshot_index, %s ids: every id found at its index, "
           "ids outside the set not",
           sparse ? "sparse (hash)" : "compact (direct table)");
    add_p(&s, 42 * scale, 0, 0, 0, 0.5);
    gn_errctx_clear(&e);
    rc = gn_snapshot_index(&s, &e);
    tap_ok(rc == GN_EFORMAT && strstr(e.msg, "appears twice")
               && gn_snapshot_find(&s, 42 * scale) == GN_SNAPSHOT_NO_PARTICLE,
           "gn_snapshot_index, %s ids: a repeated id refused (%s), no table "
           "left",
           sparse ? "sparse" : "compact", e.msg);
    gn_snapshot_free(&s);
  }
}

/* n particles of radius r0 + dr (p mod 7) in a box of edge 4 from the
 * origin (box() set by the caller): a coordinate is, one time in four, one
 * of the edge cases below (0, -0, the box's faces and centre, outside it),
 * else uniform in [0, 4). */
static void
edge_particles(gn_snapshot *a, uint64_t *rng, size_t n, double r0, double dr)
{
  static const double edge[] = { 0.0, -0.0, 2.0, 4.0, 0.5, 3.5, 6.0, -2.5 };
  for (size_t p = 0; p < n; p++) {
    double x[3];
    for (int k = 0; k < 3; k++) {
      uint64_t u = tu_xorshift64star(rng);
      x[k] = (u & 3) == 0 ? edge[(u >> 2) % 8]
                          : 4.0 * (double)(u >> 11) / 9007199254740992.0;
    }
    add_p(a, (long)p + 1, x[0], x[1], x[2], r0 + dr * (double)(p % 7));
  }
}

/* The contact pass's minimum-image shortcut (state.c branch_near: the
 * difference of the centres itself when every component is non-zero and
 * within half a periodic edge) against gni_box_min_image's bits: each
 * snapshot computed twice, from the centres (the shortcut) and with the
 * branch array filled by the public gn_box_min_image (no shortcut: the
 * pass copies it), every sum compared bit for bit.  Boxes: each
 * combination of periodic axes, orthogonal, and one tilted (no shortcut);
 * pairs within half an edge, at exactly half an edge, beyond it, more
 * than one edge apart, with one component 0 or -0 (the sign a subtraction
 * of -0 would change), random forces.  A mutation letting pairs up to a
 * whole edge take the shortcut fails it. */
static void
near_images(void)
{
  uint64_t rng = 0x243f6a8885a308d3u;
  int bad = 0, cases = 0;
  for (int pm = 0; pm < 9; pm++) {
    gn_snapshot a, b;
    gn_snapshot_init(&a);
    gn_snapshot_init(&b);
    a.step = pm;
    box(&a, 0, 4, pm & 1, (pm >> 1) & 1, (pm >> 2) & 1);
    if (pm == 8) { /* tilted, all periodic */
      box(&a, 0, 4, 1, 1, 1);
      a.box.xy = 0.5;
      a.box.yz = -0.25;
    }
    size_t n = 64;
    edge_particles(&a, &rng, n, 0.3, 0);
    for (size_t c = 0; c < 400; c++) {
      size_t i = tu_xorshift64star(&rng) % n, j = tu_xorshift64star(&rng) % n;
      if (i == j)
        j = (j + 1) % n;
      double f[3];
      for (int k = 0; k < 3; k++)
        f[k] = (double)(tu_xorshift64star(&rng) >> 11) / 4503599627370496.0
               - 1.0;
      add_c(&a, i, j, f[0], f[1], f[2]);
    }
    gn_snapshot_copy(&b, &a);
    gn_snapshot_reserve_contacts(&b, b.m, b.has | GN_SNAPSHOT_HAS_BRANCH);
    for (size_t c = 0; c < b.m; c++)
      gn_box_min_image(&b.box, b.x + 3 * b.i[c], b.x + 3 * b.j[c],
                       b.branch + 3 * c);
    gn_state_opts o;
    gn_state_opts_init(&o);
    gn_state sa, sb;
    compute(&a, &o, &sa);
    compute(&b, &o, &sb);
    cases++;
    if (memcmp(sa.sigma, sb.sigma, sizeof sa.sigma)
        || memcmp(sa.fabric, sb.fabric, sizeof sa.fabric)
        || memcmp(sa.fabric_v, sb.fabric_v, sizeof sa.fabric_v)
        || memcmp(sa.sigma_strong, sb.sigma_strong, sizeof sa.sigma_strong)
        || memcmp(sa.fabric_weak, sb.fabric_weak, sizeof sa.fabric_weak)
        || sa.contacts != sb.contacts || sa.n_strong != sb.n_strong) {
      if (!bad++)
        tap_diag("box %d: sxx %.17g vs %.17g, Fxx %.17g vs %.17g", pm,
                 sa.sigma[0], sb.sigma[0], sa.fabric[0], sb.fabric[0]);
    }
    gn_snapshot_free(&a);
    gn_snapshot_free(&b);
  }
  tap_ok(bad == 0 && cases == 9,
         "minimum images from the centres (the shortcut within half an "
         "edge) = gn_box_min_image's branch array, bit for bit in every sum: "
         "%d of %d boxes differ",
         bad, cases);
}

/* The rattler test's adjacency offsets, taken from the contact counts
 * when they are the pair contacts (state.c rattlers): a graph whose
 * cascade outlasts the first sweep (so that the adjacency is built), with
 * wall contacts, whole (the counts include the walls: counted again) and
 * streamed (the stream's graph keeps the pairs only, its counts the walls
 * too).  By hand, cmin 4: K6 on 0-5 (5 contacts each); a chain 6-7-8-9-10
 * hung on 1 (10-1), 7 to 10 with two wall contacts each, so 6 has 1
 * contact, 7 to 10 have 4 and 1 has 6.  6 goes, then 7 (3 left), 8, 9, 10
 * in turn; 1 falls back to 5: N4 = 6, M4 = 30, C* = 5.  M = 2 (15 + 5) + 8
 * = 48. */
static void
rattler_walls(void)
{
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.step = 9;
  box(&s, 0, 100, 0, 0, 0);
  for (int p = 0; p < 11; p++)
    add_p(&s, p + 1, 10 + 7 * p, 20 + 3 * p, 50 - 2 * p, 0.5);
  for (size_t a = 0; a < 6; a++)
    for (size_t b = a + 1; b < 6; b++)
      add_c(&s, a, b, 1, 0, 0);
  for (size_t p = 6; p < 10; p++)
    add_c(&s, p, p + 1, 0, 1, 0);
  add_c(&s, 10, 1, 0, 0, 1);
  for (size_t p = 7; p < 11; p++) {
    add_c(&s, p, GN_SNAPSHOT_NO_PARTICLE, 0, 0, 2);
    add_c(&s, p, GN_SNAPSHOT_NO_PARTICLE, 0, 0, 3);
  }
  gn_state_opts o;
  gn_state_opts_init(&o);
  gn_state st;
  compute(&s, &o, &st);
  tap_ok(st.M == 48 && st.N4 == 6 && st.M4 == 30 && st.Cstar == 5,
         "rattlers with wall contacts, whole: M = 48, N4 = 6, M4 = 30, "
         "C* = 5 (%g %g %g %g)",
         st.M, st.N4, st.M4, st.Cstar);
  static const size_t blocks[] = { 1, 7, 28 };
  for (size_t q = 0; q < sizeof blocks / sizeof blocks[0]; q++) {
    gn_state_stream *ss = NULL;
    gn_state b;
    int rc = gn_state_stream_create(&ss, NULL);
    if (rc == GN_OK)
      rc = gn_state_begin(ss, &s, &o, NULL);
    for (size_t k = 0; k < s.m && rc == GN_OK; k += blocks[q]) {
      gn_snapshot v = s;
      v.m = k + blocks[q] < s.m ? blocks[q] : s.m - k;
      v.i = s.i + k;
      v.j = s.j + k;
      v.f = s.f + 3 * k;
      rc = gn_state_add(ss, &v, NULL);
    }
    if (rc == GN_OK)
      rc = gn_state_end(ss, &s, &b, NULL);
    tap_ok(rc == GN_OK && b.M == 48 && b.N4 == 6 && b.M4 == 30 && b.Cstar == 5,
           "rattlers with wall contacts, streamed in blocks of %zu: N4 = 6, "
           "M4 = 30, C* = 5 (%g %g %g)",
           blocks[q], b.N4, b.M4, b.Cstar);
    gn_state_stream_free(&ss);
  }
  gn_snapshot_free(&s);
}

/* The contact pass's plain loop (every sum asked, no region, overlaps,
 * branches or dumped normals, a box without tilt: state.c) against its
 * general loop, which takes the same snapshot when one of the sums is not
 * asked: random pairs in boxes periodic along some axes, centres on the
 * box's edges and coincident ones (|l| = 0), a wall contact in the middle
 * of half of them (the plain loop stops there, the general one goes on),
 * mu set in half (the sliding test's |f_t|).  Every sum the two runs
 * share, bit for bit: ALL against ALL without FABRIC_V (stress, fabric,
 * classes, counts) and against ALL without CLASSES (F^v). */
static void
plain_pass(void)
{
  uint64_t rng = 0x13198a2e03707344u;
  int bad = 0, cases = 0;
  for (int pm = 0; pm < 16; pm++) {
    gn_snapshot a;
    gn_snapshot_init(&a);
    a.step = pm;
    box(&a, 0, 4, pm & 1, (pm >> 1) & 1, (pm >> 2) & 1);
    size_t n = 64;
    edge_particles(&a, &rng, n, 0.2, 0.01);
    for (size_t c = 0; c < 400; c++) {
      size_t i = tu_xorshift64star(&rng) % n, j = tu_xorshift64star(&rng) % n;
      if (i == j)
        j = (j + 1) % n;
      if ((pm & 8) && c == 200)
        j = GN_SNAPSHOT_NO_PARTICLE;
      double f[3];
      for (int k = 0; k < 3; k++)
        f[k] = (double)(tu_xorshift64star(&rng) >> 11) / 4503599627370496.0
               - 1.0;
      add_c(&a, i, j, f[0], f[1], f[2]);
    }
    gn_state_opts o;
    gn_state_opts_init(&o);
    if (pm & 4)
      o.mu = 0.4;
    gn_state s0, s1, s2;
    o.want = GN_STATE_WANT_ALL;
    compute(&a, &o, &s0);
    o.want = GN_STATE_WANT_ALL & ~GN_STATE_WANT_FABRIC_V;
    compute(&a, &o, &s1);
    o.want = GN_STATE_WANT_ALL & ~GN_STATE_WANT_CLASSES & ~GN_STATE_WANT_SUBNET;
    compute(&a, &o, &s2);
    cases++;
    unsigned fl = GN_STATE_FLAG_WALL_NOGEOM | GN_STATE_FLAG_ZERO_BRANCH;
    if (memcmp(s0.sigma, s1.sigma, sizeof s0.sigma)
        || memcmp(s0.fabric, s1.fabric, sizeof s0.fabric)
        || memcmp(s0.fabric_v, s2.fabric_v, sizeof s0.fabric_v)
        || memcmp(s0.sigma_strong, s1.sigma_strong, sizeof s0.sigma_strong)
        || memcmp(s0.fabric_weak, s1.fabric_weak, sizeof s0.fabric_weak)
        || memcmp(&s0.fn_mean, &s1.fn_mean, sizeof s0.fn_mean)
        || memcmp(&s0.n_sliding, &s1.n_sliding, sizeof s0.n_sliding)
        || memcmp(&s0.N4, &s1.N4, sizeof s0.N4) || s0.M != s1.M
        || s0.contacts != s1.contacts || s0.walls != s1.walls
        || s0.n_strong != s1.n_strong || (s0.flags & fl) != (s1.flags & fl)
        || (s0.flags & fl) != (s2.flags & fl) || !isfinite(s0.sigma[0])
        || !isfinite(s0.fabric_v[0]) || s0.contacts != 400
        || s0.walls != (pm & 8 ? 1u : 0u)) {
      if (!bad++)
        tap_diag("box %d: sxx %.17g vs %.17g, Fvxx %.17g vs %.17g", pm,
                 s0.sigma[0], s1.sigma[0], s0.fabric_v[0], s2.fabric_v[0]);
    }
    gn_snapshot_free(&a);
  }
  tap_ok(bad == 0 && cases == 16,
         "the contact pass's plain loop (all sums asked) = its general loop, "
         "bit for bit in every sum, with walls, mu, |l| = 0: %d of %d boxes "
         "differ",
         bad, cases);
}

int
main(void)
{
  pair();
  columns();
  cubic();
  classes_direct();
  lattice(0, 3);
  lattice(1, 4);
  triangle();
  across();
  cascade();
  deep_cascade(10);
  deep_cascade(50);
  random_cores();
  walls_and_more();
  strain();
  residual();
  snapshot_index();
  near_images();
  plain_pass();
  rattler_walls();
  gn_state_work_free(&work);
  (void)tap_ulps;
  (void)tap_skip;
  return tap_done();
}
