/* test-cg.c -- coarse-grained fields and per-particle quantities (gn_cg.h).
 *
 * References, all independent of the code under test:
 *  - the kernels: unit integral, Lucy's variance 2c^2/21 (closed form,
 *    derived in gn_cg.h), the CDFs against a composite Simpson rule of the
 *    kernel values (10^4 panels);
 *  - the box integrals of every field against gn_state_compute (the global
 *    state of imole-2014 Eqs. 12, 15) on a random periodic snapshot;
 *  - the line integral of one contact against a composite Simpson rule of
 *    the kernel's cell weight along the branch vector (10^5 panels) and,
 *    for bins, the closed-form fraction of the segment inside each bin;
 *  - the Gaussian's line integral on a 3D grid (cell means and point
 *    values, pieces of up to 5.8 widths) against Simpson's rule with
 *    Richardson extrapolation between every kink of the cell weights, the
 *    weights from the kernel's erf form (gn_cg_kernel_cdf/value, not the
 *    table of the code under test);
 *  - a lattice in affine shear: the imposed velocity gamma z and zero
 *    kinetic stress;
 *  - per-particle sums against gn_state (sum S_p = V sigma_contact, sum C_p
 *    = M, rattlers N4).
 */
#include <config.h>

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tap.h"
#include "testutil.h"
#include <granum/gn_cg.h>
#include <granum/gn_state.h>
#include "cg/cg_impl.h"

/* tap_near with a printf-formatted name */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static int
near(double got, double ref, double rel, double abs_tol, const char *fmt, ...)
{
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return tap_near(got, ref, rel, abs_tol, buf);
}

static uint64_t rng = 88172645463325252u;
static double
unif(void)
{
  return (double)(tu_xorshift64star(&rng) >> 11) * 0x1.0p-53;
}

/* ---- kernels ------------------------------------------------------------- */

static double
simpson(const gn_cg_opts *o, double a, double b, int n)
{
  double h = (b - a) / n,
         s = gn_cg_kernel_value(o, a) + gn_cg_kernel_value(o, b);
  for (int k = 1; k < n; k++)
    s += (k % 2 ? 4 : 2) * gn_cg_kernel_value(o, a + k * h);
  return s * h / 3;
}

static void
kernels(void)
{
  gn_cg_opts o;
  gn_cg_opts_init(&o);
  o.kernel = GN_CG_KERNEL_LUCY;
  o.width = 1.7;
  /* the kernel has kinks at 0 and +-c: integrate piecewise */
  double i1 = simpson(&o, -1.7, 0, 10000) + simpson(&o, 0, 1.7, 10000);
  near(i1, 1.0, 1e-13, 0, "lucy: unit integral (Simpson)");
  double var = 0, h = 1.7 / 20000;
  for (int k = 0; k < 20000; k++) {
    /* midpoint rule of x^2 phi on [0, c], doubled; error O(h^2) */
    double x = (k + 0.5) * h;
    var += 2 * h * x * x * gn_cg_kernel_value(&o, x);
  }
  near(var, 2 * 1.7 * 1.7 / 21, 1e-8, 0,
       "lucy: variance 2c^2/21 (closed form)");
  double xs[] = { -1.2, -0.3, 0.0, 0.4, 1.69 };
  for (int k = 0; k < 5; k++) {
    double ref = simpson(&o, -1.7, fmin(xs[k], 0), 10000)
                 + (xs[k] > 0 ? simpson(&o, 0, xs[k], 10000) : 0);
    near(gn_cg_kernel_cdf(&o, xs[k]), ref, 1e-12, 1e-15,
         "lucy: cdf(%g) = Simpson of the values", xs[k]);
  }
  tap_ok(gn_cg_kernel_value(&o, 1.7) == 0 && gn_cg_kernel_cdf(&o, 2) == 1
             && gn_cg_kernel_cdf(&o, -2) == 0,
         "lucy: zero beyond c, cdf 0 and 1 outside");
  o.kernel = GN_CG_KERNEL_GAUSS;
  o.width = 0.8;
  o.cutoff = 3;
  double ig = simpson(&o, -2.4, 2.4, 10000);
  near(ig, 1.0, 1e-13, 0, "gauss cut at 3w: unit integral (renormalised)");
  /* the uncut Gaussian's value at 0 is 1/(sqrt(2 pi) w); the cut one is
   * larger by 1/erf(3/sqrt 2) = 1/(1 - 2.6998e-3) */
  near(gn_cg_kernel_value(&o, 0) * sqrt(2 * M_PI) * 0.8,
       1 / (1 - 2.6997960632601866e-3), 1e-14, 0,
       "gauss: peak renormalised by 1/erf(3/sqrt 2) (erfc(3/sqrt 2) "
       "from mpmath)");
  for (int k = 0; k < 5; k++) {
    double x = xs[k];
    double ref = simpson(&o, -2.4, x, 10000);
    near(gn_cg_kernel_cdf(&o, x), ref, 1e-12, 1e-15,
         "gauss: cdf(%g) = Simpson of the values", x);
  }
  gn_cg_kernel k;
  tap_ok(gn_cg_kernel_parse("lucy", &k) == GN_OK && k == GN_CG_KERNEL_LUCY
             && gn_cg_kernel_parse("box", &k) == GN_EINVAL,
         "kernel names");
}

/* ---- a random periodic snapshot ------------------------------------------ */

static void
random_snapshot(gn_snapshot *s, size_t n, size_t nc, size_t nwall,
                const double L[3])
{
  gn_snapshot_init(s);
  s->step = 7;
  for (int a = 0; a < 3; a++) {
    s->box.lo[a] = -0.3 * a;
    s->box.hi[a] = s->box.lo[a] + L[a];
    s->box.periodic[a] = 1;
  }
  gn_snapshot_reserve_particles(s, n, GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS);
  for (size_t p = 0; p < n; p++) {
    double x[3];
    for (int a = 0; a < 3; a++)
      x[a] = s->box.lo[a] + L[a] * unif();
    gn_snapshot_add_particle(s, (long)p + 1, x, 0.3 + 0.2 * unif());
  }
  s->has |= GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS;
  for (size_t p = 0; p < n; p++) {
    s->mass[p] = 1 + unif();
    for (int a = 0; a < 3; a++)
      s->v[3 * p + a] = unif() - 0.5;
  }
  gn_snapshot_reserve_contacts(s, nc + nwall, GN_SNAPSHOT_HAS_BRANCH);
  s->has |= GN_SNAPSHOT_HAS_BRANCH;
  for (size_t c = 0; c < nc + nwall; c++) {
    size_t i = (size_t)(unif() * (double)n) % n;
    size_t j = (size_t)(unif() * (double)n) % n;
    if (j == i)
      j = (i + 1) % n;
    double f[3];
    for (int a = 0; a < 3; a++)
      f[a] = unif() - 0.3;
    gn_snapshot_add_contact(s, i, c < nc ? j : GN_SNAPSHOT_NO_PARTICLE, f);
    double *l = s->branch + 3 * c;
    if (c < nc) {
      gn_box_min_image(&s->box, s->x + 3 * i, s->x + 3 * j, l);
    } else {
      for (int a = 0; a < 3; a++)
        l[a] = 0.6 * (unif() - 0.5);
    }
  }
}

/* sum over cells of field * cell volume / box volume */
typedef struct {
  double nu, num, mom[3], flux[9], sc[9], fab[9], coord;
} integral;

static void
integrate(const gn_cg_grid *g, double V, integral *I)
{
  memset(I, 0, sizeof *I);
  double dv = g->cell_volume / V;
  for (size_t k = 0; k < g->ncell; k++) {
    gn_cg_cell c;
    gn_cg_cell_get(g, k, &c);
    I->nu += dv * c.nu;
    I->num += dv * c.number;
    I->coord += dv * c.coord;
    for (int q = 0; q < 3; q++)
      I->mom[q] += dv * c.mom[q];
    for (int q = 0; q < 9; q++) {
      I->flux[q] += dv * c.flux[q];
      I->sc[q] += dv * (c.sc[q] + c.sb[q]);
      I->fab[q] += dv * c.fabric[q];
    }
  }
}

static double
maxabs9(const double *t)
{
  double m = 0;
  for (int q = 0; q < 9; q++)
    m = fmax(m, fabs(t[q]));
  return m;
}

/* every field's integral against gn_state; tol relative to the largest
 * component of each tensor */
static void
check_integrals(const gn_snapshot *s, const gn_cg_opts *o, double tol,
                const char *what)
{
  gn_cg_grid g;
  gn_errctx e;
  int rc = gn_cg_grid_init(&g, o, &s->box, &e);
  if (rc == GN_OK)
    rc = gn_cg_add(&g, s, NULL, &e);
  if (!tap_ok(rc == GN_OK, "%s: grid and add", what)) {
    tap_diag("%s", e.msg);
    return;
  }
  gn_state st;
  gn_state_work w;
  memset(&w, 0, sizeof w);
  gn_state_compute(s, NULL, &w, &st, &e);
  gn_state_work_free(&w);
  integral I;
  integrate(&g, st.volume, &I);
  double V = st.volume;
  near(I.nu, st.nu, tol, 0, "%s: int nu = nu", what);
  near(I.num, (double)s->n / V, tol, 0, "%s: int n = N/V", what);
  near(I.coord / I.num, st.C, tol, 0, "%s: int C_p phi / int phi = C", what);
  double mom[3] = { 0, 0, 0 }, ms = 0;
  for (size_t p = 0; p < s->n; p++)
    for (int a = 0; a < 3; a++) {
      mom[a] += s->mass[p] * s->v[3 * p + a] / V;
      ms = fmax(ms, fabs(s->mass[p] * s->v[3 * p + a] / V));
    }
  double err = 0;
  for (int a = 0; a < 3; a++)
    err = fmax(err, fabs(I.mom[a] - mom[a]));
  tap_ok(err <= tol * ms * (double)s->n,
         "%s: int momentum = sum m v / V (err %.3g)", what, err);
  double sc[9], es = 0, ek = 0, ef = 0;
  for (int q = 0; q < 9; q++)
    sc[q] = st.sigma[q] - st.sigma_kin[q];
  double ms_c = maxabs9(sc), ms_k = maxabs9(st.sigma_kin),
         ms_f = maxabs9(st.fabric_v);
  for (int q = 0; q < 9; q++) {
    es = fmax(es, fabs(I.sc[q] - sc[q]));
    ek = fmax(ek, fabs(I.flux[q] - st.sigma_kin[q]));
    ef = fmax(ef, fabs(I.fab[q] - st.fabric_v[q]));
  }
  tap_ok(es <= tol * ms_c && ms_c > 0,
         "%s: int (contact + boundary) stress = gn_state contact part "
         "(rel err %.3g)",
         what, es / ms_c);
  tap_ok(ek <= tol * ms_k && ms_k > 0,
         "%s: int momentum flux = gn_state kinetic part (rel err %.3g)", what,
         ek / ms_k);
  tap_ok(ef <= tol * ms_f && ms_f > 0,
         "%s: int fabric density = F^v of Eq. 15 (rel err %.3g)", what,
         ef / ms_f);
  gn_cg_grid_free(&g);
}

static void
integrals(void)
{
  double L[3] = { 5, 6, 7 };
  gn_snapshot s;
  random_snapshot(&s, 80, 200, 6, L);
  gn_cg_opts o;
  const double round = 1e-12; /* a few hundred additions of O(1) terms */
  gn_cg_opts_init(&o);
  o.kernel = GN_CG_KERNEL_HEAVISIDE;
  o.n[0] = 4;
  o.n[1] = 5;
  o.n[2] = 6;
  check_integrals(&s, &o, round, "heaviside grid 4x5x6");
  o.kernel = GN_CG_KERNEL_LUCY;
  o.width = 1.3;
  check_integrals(&s, &o, round, "lucy c=1.3 grid 4x5x6");
  o.kernel = GN_CG_KERNEL_GAUSS;
  o.width = 0.6;
  check_integrals(&s, &o, round, "gauss w=0.6 grid 4x5x6 (cell)");
  for (int a = 0; a < 3; a++) {
    gn_cg_opts_init(&o);
    o.geom = GN_CG_GEOM_PROFILE;
    o.axis = a;
    o.n[a] = 9;
    o.kernel = GN_CG_KERNEL_LUCY;
    o.width = 0.9;
    char what[64];
    snprintf(what, sizeof what, "lucy profile along %c", "xyz"[a]);
    check_integrals(&s, &o, round, what);
  }
  /* point sampling: the cell sum is a trapezoid rule of a periodic smooth
   * function, error ~ exp(-2 pi^2 w^2/h^2) (Poisson summation) plus the
   * cut's jump of exp(-cutoff^2/2) of the peak */
  gn_cg_opts_init(&o);
  o.sample = GN_CG_SAMPLE_POINT;
  o.kernel = GN_CG_KERNEL_GAUSS;
  o.n[0] = 16;
  o.n[1] = 18;
  o.n[2] = 20;
  o.width = 0.45; /* >= 1.28 h: exp(-2 pi^2 1.28^2) = 1e-14 */
  o.cutoff = 5;   /* kink at 5w: 3.7e-6 of the peak */
  check_integrals(&s, &o, 1e-5, "gauss w=1.28h point sampling, cut at 5w");
  gn_snapshot_free(&s);
}

/* ---- the line integral of one contact --------------------------------------
 * Non-periodic box [0,10]^3, contact from x_i = (5, 5, 6.3) with l = (0.4,
 * -0.2, 1.7) (x_j = x_i - l); profile along z with 10 cells of 1.  The
 * weight of cell k is int_0^1 W_k(z_i - s l_z) ds, W_k(z) = cdf(e_{k+1} - z)
 * - cdf(e_k - z): referenced by composite Simpson over s with 10^5 panels
 * (the kinks make it O(h^2) there: error < 1e-9). */
static double
cell_weight_ref(const gn_cg_opts *o, double z0, double lz, double e0, double e1)
{
  int n = 100000;
  double h = 1.0 / n, sum = 0;
  for (int k = 0; k <= n; k++) {
    double z = z0 - k * h * lz;
    double v = gn_cg_kernel_cdf(o, e1 - z) - gn_cg_kernel_cdf(o, e0 - z);
    sum += (k == 0 || k == n ? 1 : k % 2 ? 4 : 2) * v;
  }
  return sum * h / 3;
}

static void
line_integral(void)
{
  gn_snapshot s;
  gn_snapshot_init(&s);
  for (int a = 0; a < 3; a++) {
    s.box.lo[a] = 0;
    s.box.hi[a] = 10;
  }
  double xi[3] = { 5, 5, 6.3 }, l[3] = { 0.4, -0.2, 1.7 }, xj[3];
  for (int a = 0; a < 3; a++)
    xj[a] = xi[a] - l[a];
  gn_snapshot_add_particle(&s, 1, xi, 0.9);
  gn_snapshot_add_particle(&s, 2, xj, 0.9);
  double f[3] = { 1.1, -0.4, 3.0 };
  gn_snapshot_add_contact(&s, 0, 1, f);
  gn_cg_kernel ks[3]
      = { GN_CG_KERNEL_LUCY, GN_CG_KERNEL_GAUSS, GN_CG_KERNEL_HEAVISIDE };
  for (int kk = 0; kk < 3; kk++) {
    gn_cg_opts o;
    gn_cg_opts_init(&o);
    o.geom = GN_CG_GEOM_PROFILE;
    o.axis = 2;
    o.n[2] = 10;
    o.kernel = ks[kk];
    o.width = kk == 0 ? 1.3 : 0.5;
    gn_cg_grid g;
    gn_errctx e;
    gn_cg_grid_init(&g, &o, &s.box, &e);
    gn_cg_add(&g, &s, NULL, &e);
    gn_cg_opts ref = o;
    if (kk == 2)
      ref.width = 1e-300; /* bins: the kernel's cdf is a step */
    double err = 0, tot = 0;
    for (size_t k = 0; k < 10; k++) {
      gn_cg_cell c;
      gn_cg_cell_get(&g, k, &c);
      double w;
      if (kk == 2) {
        /* fraction of z in [6.3 - 1.7, 6.3] inside [k, k+1] */
        double a0 = fmax(4.6, (double)k), a1 = fmin(6.3, (double)k + 1);
        w = a1 > a0 ? (a1 - a0) / 1.7 : 0;
      } else {
        w = cell_weight_ref(&ref, 6.3, 1.7, (double)k, (double)k + 1);
      }
      /* sc_zz = f_z l_z w / (cell volume 100) */
      double want = f[2] * l[2] * w / 100.0;
      err = fmax(err, fabs(c.sc[8] - want));
      tot += c.sc[8];
    }
    double tol = kk == 1 ? 1e-9 : 1e-12; /* gauss: 6 nodes a piece */
    tap_ok(err <= tol * fabs(f[2] * l[2] / 100.0),
           "%s: line integral of one contact per cell (rel err %.3g, %d "
           "nodes a piece)",
           gn_cg_kernel_name(ks[kk]), err / fabs(f[2] * l[2] / 100.0), g.nq);
    near(tot, f[2] * l[2] / 100.0, 1e-14, 0,
         "%s: the cells' weights of the contact sum to 1",
         gn_cg_kernel_name(ks[kk]));
    gn_cg_grid_free(&g);
  }
  /* the Gaussian's default quadrature against 24 nodes, on a grid */
  gn_cg_opts o;
  gn_cg_opts_init(&o);
  o.n[0] = o.n[1] = o.n[2] = 10;
  o.width = 0.45;
  double res[2][1000];
  int nq[2] = { 0, 24 };
  for (int t = 0; t < 2; t++) {
    o.quad = nq[t];
    gn_cg_grid g;
    gn_errctx e;
    gn_cg_grid_init(&g, &o, &s.box, &e);
    gn_cg_add(&g, &s, NULL, &e);
    for (size_t k = 0; k < 1000; k++) {
      gn_cg_cell c;
      gn_cg_cell_get(&g, k, &c);
      res[t][k] = c.sc[8];
    }
    gn_cg_grid_free(&g);
  }
  double err = 0, big = 0;
  for (size_t k = 0; k < 1000; k++) {
    err = fmax(err, fabs(res[0][k] - res[1][k]));
    big = fmax(big, fabs(res[1][k]));
  }
  tap_ok(err <= 1e-5 * big && big > 0,
         "gauss grid: default quadrature vs 24 nodes: max err %.3g of the "
         "largest cell",
         err / big);
  gn_snapshot_free(&s);
}

/* ---- the Gaussian's cell weights where the support spans a whole number
 * of cells ------------------------------------------------------------------
 * Non-periodic box [0,L]^3, 10^3 cells, the Gaussian of width 0.5 cut at
 * 3 widths (2c = 3): L = 15 makes 2c exactly two cells, so that a point at
 * x = 6 has both ends of its support on cell faces (4.5 and 7.5) and the
 * count of faces inside it turns on rounding (gn_cg's per-point fallback);
 * L = 16 for cells of 1.6.  A contact from x_i = (X0, 7.2, 7.9) along
 * l = (1.7, 0, 0): sc_xx of cell (k, j, m) is f_x l_x W_k w_j w_m / V,
 * w_j, w_m the fixed y and z cell weights (differences of
 * gn_cg_kernel_cdf, libm's erf) and W_k = int_0^1 [cdf(e_{k+1} - x(s)) -
 * cdf(e_k - x(s))] ds by composite Simpson with 2000 panels on each piece
 * between the kinks (where a face crosses x(s) +- c; error < 1e-14 on the
 * smooth pieces).  The default quadrature is documented within 1e-12 of
 * the contact (the cdf table's 1e-13 included); the cells' sum is exactly
 * f_x l_x / V up to round-off. */
static double
piece_simpson(const gn_cg_opts *o, double x0, double lx, double e0, double e1,
              double s0, double s1)
{
  int n = 2000;
  double h = (s1 - s0) / n, sum = 0;
  for (int k = 0; k <= n; k++) {
    double x = x0 - (s0 + k * h) * lx;
    double v = gn_cg_kernel_cdf(o, e1 - x) - gn_cg_kernel_cdf(o, e0 - x);
    sum += (k == 0 || k == n ? 1 : k % 2 ? 4 : 2) * v;
  }
  return sum * h / 3;
}

static int
cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void
whole_support(void)
{
  const double Ls[2] = { 15, 16 }, X0s[2] = { 6.0, 6.3 };
  for (int t = 0; t < 4; t++) {
    double L = Ls[t / 2], X0 = X0s[t % 2], h = L / 10, lx = 1.7;
    gn_snapshot s;
    gn_snapshot_init(&s);
    for (int a = 0; a < 3; a++) {
      s.box.lo[a] = 0;
      s.box.hi[a] = L;
    }
    double xi[3] = { X0, 7.2, 7.9 }, xj[3] = { X0 - lx, 7.2, 7.9 };
    double f[3] = { 2.3, 0.4, -0.1 };
    gn_snapshot_add_particle(&s, 1, xi, 0.9);
    gn_snapshot_add_particle(&s, 2, xj, 0.9);
    gn_snapshot_add_contact(&s, 0, 1, f);
    gn_cg_opts o;
    gn_cg_opts_init(&o);
    o.n[0] = o.n[1] = o.n[2] = 10;
    o.width = 0.5;
    gn_cg_grid g;
    gn_errctx e;
    int rc = gn_cg_grid_init(&g, &o, &s.box, &e);
    if (rc == GN_OK)
      rc = gn_cg_add(&g, &s, NULL, &e);
    tap_ok(rc == GN_OK, "whole support L = %g x0 = %g: the grid (%d)", L, X0,
           rc);
    double c = o.width * o.cutoff, V = h * h * h, T = f[0] * lx / V;
    double wy[10], wz[10], wx[10];
    for (int k = 0; k < 10; k++) {
      double e0 = k * h, e1 = (k + 1) * h;
      wy[k] = gn_cg_kernel_cdf(&o, e1 - 7.2) - gn_cg_kernel_cdf(&o, e0 - 7.2);
      wz[k] = gn_cg_kernel_cdf(&o, e1 - 7.9) - gn_cg_kernel_cdf(&o, e0 - 7.9);
      /* kinks: s where a face e of cell k crosses x(s) +- c */
      double brk[8] = { 0, 1 };
      int nb = 2;
      const double es[2] = { e0, e1 }, sg[2] = { -1, 1 };
      for (int i = 0; i < 2; i++)
        for (int q = 0; q < 2; q++) {
          double sb = (X0 - es[i] + sg[q] * c) / lx;
          if (sb > 0 && sb < 1)
            brk[nb++] = sb;
        }
      qsort(brk, (size_t)nb, sizeof *brk, cmp_double);
      wx[k] = 0;
      for (int p = 0; p + 1 < nb; p++)
        wx[k] += piece_simpson(&o, X0, lx, e0, e1, brk[p], brk[p + 1]);
    }
    double err = 0, sum = 0;
    size_t nonzero = 0;
    for (size_t m = 0; rc == GN_OK && m < 10; m++)
      for (size_t j = 0; j < 10; j++)
        for (size_t k = 0; k < 10; k++) {
          gn_cg_cell cell;
          gn_cg_cell_get(&g, k + 10 * (j + 10 * m), &cell);
          double want = T * wx[k] * wy[j] * wz[m];
          double d = fabs(cell.sc[0] - want);
          err = !(d <= err) ? d : err; /* NaN sticks */
          sum += cell.sc[0];
          nonzero += cell.sc[0] != 0;
        }
    tap_ok(err <= 1e-12 * fabs(T) && nonzero >= 18,
           "whole support L = %g x0 = %g: sc_xx of %zu cells within %.3g of "
           "the contact (Simpson between the kinks; 1e-12 documented)",
           L, X0, nonzero, err / fabs(T));
    near(sum, T, 1e-14, 0,
         "whole support L = %g x0 = %g: the cells' sc_xx sum to f_x l_x / V", L,
         X0);
    gn_cg_grid_free(&g);
    gn_snapshot_free(&s);
  }
}

/* ---- affine shear of a lattice --------------------------------------------
 * Simple cubic lattice, spacing 1, sites (i+1/2, j+1/2, k+1/2) in a box
 * periodic in x, y ([0,6)) and walled in z ([0,8]); v = (gamma z, 0, 0).
 * Bins of 1 along z: every bin's particles sit at its centre, so v_x =
 * gamma z_k and the fluctuation about V(x_p) is zero up to round-off.  The
 * Gaussian (w = 0.5, cut 1.5) gives the same in the cells at least 2 away
 * from the walls (the lattice is symmetric about each cell centre). */
static void
shear(void)
{
  gn_snapshot s;
  gn_snapshot_init(&s);
  double gam = 0.1;
  for (int a = 0; a < 3; a++) {
    s.box.lo[a] = 0;
    s.box.hi[a] = a < 2 ? 6 : 8;
    s.box.periodic[a] = a < 2;
  }
  gn_snapshot_reserve_particles(&s, 6 * 6 * 8,
                                GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS);
  for (int k = 0; k < 8; k++)
    for (int j = 0; j < 6; j++)
      for (int i = 0; i < 6; i++) {
        double x[3] = { i + 0.5, j + 0.5, k + 0.5 };
        gn_snapshot_add_particle(&s, (long)s.n + 1, x, 0.5);
      }
  s.has |= GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS;
  for (size_t p = 0; p < s.n; p++) {
    s.mass[p] = 2.0;
    s.v[3 * p] = gam * s.x[3 * p + 2];
    s.v[3 * p + 1] = s.v[3 * p + 2] = 0;
  }
  for (int kk = 0; kk < 3; kk++) {
    gn_cg_opts o;
    gn_cg_opts_init(&o);
    const char *what;
    if (kk == 0) {
      o.kernel = GN_CG_KERNEL_HEAVISIDE;
      o.geom = GN_CG_GEOM_PROFILE;
      o.n[2] = 8;
      what = "heaviside profile";
    } else if (kk == 1) {
      o.width = 0.5;
      o.geom = GN_CG_GEOM_PROFILE;
      o.n[2] = 8;
      what = "gauss profile w=0.5";
    } else {
      o.width = 0.5;
      o.n[0] = 6;
      o.n[1] = 6;
      o.n[2] = 8;
      what = "gauss grid w=0.5";
    }
    gn_cg_grid g;
    gn_errctx e;
    gn_cg_grid_init(&g, &o, &s.box, &e);
    gn_cg_add(&g, &s, NULL, &e);
    double ev = 0, ek = 0, rho_err = 0;
    for (size_t c = 0; c < g.ncell; c++) {
      gn_cg_cell cell;
      gn_cg_cell_get(&g, c, &cell);
      double z = cell.x[2];
      if (kk > 0 && (z < 2 || z > 6))
        continue;
      ev = fmax(ev,
                fabs(cell.v[0] - gam * z) + fabs(cell.v[1]) + fabs(cell.v[2]));
      ek = fmax(ek, maxabs9(cell.sk));
      rho_err = fmax(rho_err, fabs(cell.rho - 2.0));
      if (isnan(cell.v[0]) || isnan(cell.sk[0]))
        ev = NAN;
    }
    /* scale: rho gamma^2 L^2 = 2 * 0.01 * 64 = 1.28 */
    tap_ok(ev <= 1e-14, "%s: v = (gamma z, 0, 0) (max err %.3g)", what, ev);
    tap_ok(ek <= 1e-14, "%s: kinetic stress 0 for affine motion (max %.3g)",
           what, ek);
    tap_ok(rho_err <= 1e-13, "%s: rho = m / a^3 = 2 (max err %.3g)", what,
           rho_err);
    gn_cg_grid_free(&g);
  }
  gn_snapshot_free(&s);
}

/* ---- bad input ------------------------------------------------------------
 */

static void
bad_input(void)
{
  double L[3] = { 4, 4, 4 };
  gn_snapshot s;
  random_snapshot(&s, 20, 10, 0, L);
  gn_cg_opts o;
  gn_cg_grid g;
  gn_errctx e;
  gn_cg_opts_init(&o);
  o.width = 0.5;
  o.n[1] = 0;
  tap_ok(gn_cg_grid_init(&g, &o, &s.box, &e) == GN_EINVAL
             && strstr(e.msg, "zero cells along y"),
         "zero cells: GN_EINVAL, '%s'", e.msg);
  gn_cg_opts_init(&o);
  tap_ok(gn_cg_grid_init(&g, &o, &s.box, &e) == GN_EINVAL
             && strstr(e.msg, "width"),
         "no width: GN_EINVAL, '%s'", e.msg);
  o.width = 0.7; /* 2 * 3 * 0.7 = 4.2 > 4 */
  tap_ok(gn_cg_grid_init(&g, &o, &s.box, &e) == GN_EDOM
             && strstr(e.msg, "wider than the period"),
         "kernel wider than the box: GN_EDOM, '%s'", e.msg);
  o.width = 0.5;
  o.use_region = 1;
  for (int a = 0; a < 3; a++) {
    o.lo[a] = s.box.lo[a];
    o.hi[a] = s.box.hi[a];
  }
  s.box.periodic[2] = 0;
  o.lo[2] = 10;
  o.hi[2] = 12;
  tap_ok(gn_cg_grid_init(&g, &o, &s.box, &e) == GN_EDOM
             && strstr(e.msg, "outside the box"),
         "region outside the box: GN_EDOM, '%s'", e.msg);
  o.lo[2] = 1;
  o.hi[2] = 1;
  tap_ok(gn_cg_grid_init(&g, &o, &s.box, &e) == GN_EDOM
             && strstr(e.msg, "no length"),
         "region of no length: GN_EDOM, '%s'", e.msg);
  o.lo[0] = -1;
  o.hi[0] = 5;
  o.lo[2] = 0;
  o.hi[2] = 4;
  tap_ok(gn_cg_grid_init(&g, &o, &s.box, &e) == GN_EDOM
             && strstr(e.msg, "longer than the period"),
         "region longer than the period: GN_EDOM, '%s'", e.msg);
  /* a region with no particle in it: a flag, cells of no mass */
  gn_cg_opts_init(&o);
  o.kernel = GN_CG_KERNEL_HEAVISIDE;
  o.use_region = 1;
  for (int a = 0; a < 3; a++) {
    o.lo[a] = s.box.lo[a];
    o.hi[a] = s.box.hi[a];
  }
  o.lo[2] = s.box.lo[2] + 1;
  o.hi[2] = s.box.lo[2] + 1.5;
  gn_snapshot t;
  gn_snapshot_init(&t); /* gn_snapshot_copy frees dst's arrays first */
  gn_snapshot_copy(&t, &s);
  for (size_t p = 0; p < t.n; p++)
    t.x[3 * p + 2] = s.box.lo[2] + 3 + 0.5 * unif();
  int rc = gn_cg_grid_init(&g, &o, &t.box, &e);
  rc = rc ? rc : gn_cg_add(&g, &t, NULL, &e);
  gn_cg_cell c;
  gn_cg_cell_get(&g, 0, &c);
  tap_ok(rc == GN_OK && (g.flags & GN_CG_FLAG_EMPTY)
             && (c.flags & GN_CG_FLAG_EMPTY) && c.rho == 0 && isnan(c.v[0]),
         "no particle in the region: flag EMPTY, rho 0, v nan");
  gn_cg_grid_free(&g);
  t.n = 0;
  gn_cg_opts_init(&o);
  o.kernel = GN_CG_KERNEL_HEAVISIDE;
  gn_cg_grid_init(&g, &o, &t.box, &e);
  tap_ok(gn_cg_add(&g, &t, NULL, &e) == GN_EDOM
             && strstr(e.msg, "no particles"),
         "snapshot without particles: GN_EDOM, '%s'", e.msg);
  gn_cg_grid_free(&g);
  /* a changed box along a wrapped axis */
  gn_cg_grid_init(&g, &o, &s.box, &e);
  gn_snapshot_copy(&t, &s);
  t.box.hi[0] += 0.1;
  tap_ok(gn_cg_add(&g, &t, NULL, &e) == GN_EDOM && strstr(e.msg, "is not"),
         "box changed between snapshots: GN_EDOM, '%s'", e.msg);
  gn_cg_grid_free(&g);
  gn_snapshot_free(&t);
  gn_snapshot_free(&s);
}

/* ---- per-particle ---------------------------------------------------------
 */

static void
particles(void)
{
  double L[3] = { 5, 6, 7 };
  gn_snapshot s;
  random_snapshot(&s, 80, 200, 6, L);
  gn_state st;
  gn_state_work w;
  memset(&w, 0, sizeof w);
  gn_errctx e;
  gn_state_compute(&s, NULL, &w, &st, &e);
  gn_state_work_free(&w);
  for (int split = 0; split < 2; split++) {
    gn_cg_particle_opts o;
    gn_cg_particle_opts_init(&o);
    o.half_split = split;
    gn_cg_particles P;
    memset(&P, 0, sizeof P);
    int rc = gn_cg_particles_compute(&s, &o, &P, &e);
    double S[9] = { 0 }, M = 0, n4 = 0;
    for (size_t p = 0; p < s.n; p++) {
      M += P.C[p];
      n4 += !P.rattler[p];
      for (int q = 0; q < 9; q++)
        S[q] += P.S[9 * p + q];
    }
    double err = 0, big = 0;
    for (int q = 0; q < 9; q++) {
      double ref = (st.sigma[q] - st.sigma_kin[q]) * st.volume;
      err = fmax(err, fabs(S[q] - ref));
      big = fmax(big, fabs(ref));
    }
    tap_ok(rc == GN_OK && err <= 1e-13 * big,
           "particles (%s): sum S_p = V sigma_contact (rel err %.3g)",
           split ? "half split" : "contact point", err / big);
    tap_ok(M == st.M && n4 == st.N4 && P.n4 == st.N4,
           "particles: sum C_p = M, rattler-free count = N4");
    gn_cg_particles_free(&P);
  }
  /* one pair along x, touching: i at 1, j at 0, radii 0.3, 0.7: the
   * contact point at x = 0.7; f = (2, 1, 0) on i. S_i = -f (x) (c - x_i)
   * = -f (x) (-0.3, 0, 0): S_i xx = 0.6, yx = 0.3; S_j = -(-f) (x) (0.7,0,0)
   * = xx 1.4, yx 0.7.  Mobilised friction |ft|/fn = 1/2. */
  gn_snapshot t;
  gn_snapshot_init(&t);
  for (int a = 0; a < 3; a++) {
    t.box.lo[a] = -3;
    t.box.hi[a] = 3;
  }
  double xi[3] = { 1, 0, 0 }, xj[3] = { 0, 0, 0 }, f[3] = { 2, 1, 0 };
  gn_snapshot_add_particle(&t, 1, xi, 0.3);
  gn_snapshot_add_particle(&t, 2, xj, 0.7);
  gn_snapshot_add_contact(&t, 0, 1, f);
  gn_cg_particles P;
  memset(&P, 0, sizeof P);
  gn_cg_particles_compute(&t, NULL, &P, &e);
  near(P.S[0], 0.6, 1e-15, 0, "pair: S_i xx = 0.6");
  near(P.S[3], 0.3, 1e-15, 0, "pair: S_i yx = 0.3");
  near(P.S[9], 1.4, 1e-15, 0, "pair: S_j xx = 1.4");
  near(P.mob_max[0], 0.5, 1e-15, 0, "pair: mobilised friction 1/2");
  near(P.fsum[1], sqrt(5.0), 1e-15, 0, "pair: |f| sum sqrt 5");
  tap_ok(P.rattler[0] && P.rattler[1], "pair: both rattlers (cmin 4)");
  gn_cg_particles_free(&P);
  gn_snapshot_free(&t);
  gn_snapshot_free(&s);
}

/* One axis of the grid of 10 cells of 1 on [0, 10]: the weight of cell k
 * at x (cell mean: the cdf difference; point: h phi(k + 1/2 - x)). */
static double
ref_axis_weight(const gn_cg_opts *o, int k, double x)
{
  if (o->sample == GN_CG_SAMPLE_POINT)
    return gn_cg_kernel_value(o, k + 0.5 - x);
  return gn_cg_kernel_cdf(o, k + 1 - x) - gn_cg_kernel_cdf(o, k - x);
}

/* ref[1000]: int_0^1 prod_a W_a(x0_a - s l_a) ds for every cell, by
 * Simpson's rule on each piece between the kinks (x0_a - s l_a = an edge
 * or node +- c), 2n and n panels combined by Richardson: O(panel^6). */
static void
ref_grid_weights(const gn_cg_opts *o, const double x0[3], const double l[3],
                 double *ref)
{
  double c = o->width * o->cutoff, brk[200];
  int nb = 0;
  brk[nb++] = 0;
  brk[nb++] = 1;
  double off = o->sample == GN_CG_SAMPLE_POINT ? 0.5 : 0;
  for (int a = 0; a < 3; a++)
    for (int e = -1; e <= 11; e++)
      for (int sg = -1; sg <= 1; sg += 2) {
        double s = (x0[a] - (e + off + sg * c)) / l[a];
        if (s > 0 && s < 1)
          brk[nb++] = s;
      }
  for (int i = 1; i < nb; i++)
    for (int j = i; j > 0 && brk[j - 1] > brk[j]; j--) {
      double t = brk[j];
      brk[j] = brk[j - 1];
      brk[j - 1] = t;
    }
  memset(ref, 0, 1000 * sizeof *ref);
  double *part = calloc(2000, sizeof *part);
  for (int p = 0; p + 1 < nb; p++) {
    double s0 = brk[p], len = brk[p + 1] - s0;
    if (!(len > 0))
      continue;
    for (int r = 0; r < 2; r++) {
      int n = r == 0 ? 1024 : 2048; /* panels, even */
      double *S = part + 1000 * r;
      memset(S, 0, 1000 * sizeof *S);
      for (int q = 0; q <= n; q++) {
        /* the ends just inside the piece: point values jump at the
         * kinks, the limit from inside is wanted (the shift of 1e-11 of
         * the piece changes its end values by ~1e-11, its sum by 1e-15) */
        double u = q == 0 ? 1e-11 : q == n ? 1 - 1e-11 : (double)q / n;
        double s = s0 + len * u, wq = q == 0 || q == n ? 1 : q % 2 ? 4 : 2;
        double W[3][10];
        for (int a = 0; a < 3; a++)
          for (int k = 0; k < 10; k++)
            W[a][k] = ref_axis_weight(o, k, x0[a] - s * l[a]);
        for (int kz = 0; kz < 10; kz++)
          for (int ky = 0; ky < 10; ky++)
            for (int kx = 0; kx < 10; kx++)
              S[kx + 10 * (ky + 10 * kz)]
                  += wq * W[0][kx] * W[1][ky] * W[2][kz];
      }
      for (int k = 0; k < 1000; k++)
        S[k] *= len / (3.0 * n);
    }
    for (int k = 0; k < 1000; k++)
      ref[k] += (16 * part[1000 + k] - part[k]) / 15;
  }
  free(part);
}

/* The Gaussian's automatic quadrature on a grid against ref_grid_weights:
 * every cell's weight within 1e-12 of the contact's total (the documented
 * accuracy, gn_cg.h; 6 nodes a piece, the default before, err by 4.5e-12
 * to 3.6e-8 here).  The first branch vector is the one that found that;
 * the others: one along x tilted by 3 and 2 hundredths (bench-cg.sh's
 * lattice bonds), one along the diagonal, one 2.3 long (pieces cut at the
 * rule's longest), four in random directions of random lengths 0.2 to 2.5
 * (xorshift, seed 13): up to 8 widths of 0.3.  With gauss_nodes' bounds
 * 1.5 times larger all four fail (1.7e-12 to 7.5e-12). */
static void
line_integral_grid(void)
{
  double ls[8][3] = { { 0.4, -0.2, 1.7 },
                      { 0.98, 0.03, -0.02 },
                      { 0.7, 0.7, 0.7 },
                      { -1.3, 1.6, 0.9 } };
  uint64_t seed = 13;
  for (int v = 4; v < 8; v++) {
    double len = 0.2 + 2.3 * (double)(tu_xorshift64(&seed) >> 11) / 0x1p53, n2;
    do {
      n2 = 0;
      for (int a = 0; a < 3; a++) {
        ls[v][a] = 2 * (double)(tu_xorshift64(&seed) >> 11) / 0x1p53 - 1;
        n2 += ls[v][a] * ls[v][a];
      }
    } while (!(n2 > 0.01 && n2 <= 1));
    for (int a = 0; a < 3; a++)
      ls[v][a] *= len / sqrt(n2);
  }
  static const double widths[2] = { 0.45, 0.3 };
  double *ref = malloc(1000 * sizeof *ref);
  for (int sm = 0; sm < 2; sm++)
    for (int t = 0; t < 2; t++) {
      double err = 0, tot = 1;
      int rc = GN_OK;
      for (int v = 0; v < 8 && rc == GN_OK; v++) {
        gn_snapshot s;
        gn_snapshot_init(&s);
        for (int a = 0; a < 3; a++) {
          s.box.lo[a] = 0;
          s.box.hi[a] = 10;
        }
        double xi[3] = { 5.13, 4.92, 6.3 }, *l = ls[v], xj[3];
        for (int a = 0; a < 3; a++)
          xj[a] = xi[a] - l[a];
        gn_snapshot_add_particle(&s, 1, xi, 0.9);
        gn_snapshot_add_particle(&s, 2, xj, 0.9);
        double f[3] = { 0, 0, 1 };
        gn_snapshot_add_contact(&s, 0, 1, f);
        gn_cg_opts o;
        gn_cg_opts_init(&o);
        o.n[0] = o.n[1] = o.n[2] = 10;
        o.width = widths[t];
        o.sample = sm ? GN_CG_SAMPLE_POINT : GN_CG_SAMPLE_CELL;
        ref_grid_weights(&o, xi, l, ref);
        gn_cg_grid g;
        gn_errctx e;
        rc = gn_cg_grid_init(&g, &o, &s.box, &e);
        if (rc == GN_OK)
          rc = gn_cg_add(&g, &s, NULL, &e);
        double sum = 0;
        for (size_t k = 0; rc == GN_OK && k < 1000; k++) {
          gn_cg_cell c;
          gn_cg_cell_get(&g, k, &c);
          /* sc_zz = f_z l_z W / (cell volume 1) */
          err = tu_maxerr(err, fabs(c.sc[8] / l[2] - ref[k]));
          sum += ref[k];
        }
        tot = fmin(tot, sum);
        if (rc == GN_OK)
          gn_cg_grid_free(&g);
        gn_snapshot_free(&s);
      }
      tap_ok(rc == GN_OK && err <= 1e-12 && tot > 0.5,
             "gauss w=%g grid, %s, 8 branch vectors: line integral per "
             "cell within %.3g of the contact's total (<= 1e-12; Simpson-"
             "Richardson between the kinks)",
             widths[t], sm ? "point values" : "cell means", err);
    }
  free(ref);
}

/* ---- gn_cg_opts.want ------------------------------------------------------
 * Each bit alone (and the three stress bits of s together): its fields bit
 * for bit those of a grid with every bit (the skipped passes add nothing to
 * them), every other field nan; a grid of fewer fields refused by the
 * .vti writer before it opens its file. */
static const struct {
  const char *name;
  unsigned want;
  size_t off, n;
} want_fields[] = {
  { "number", GN_CG_WANT_NUMBER, offsetof(gn_cg_cell, number), 1 },
  { "rho", GN_CG_WANT_MASS, offsetof(gn_cg_cell, rho), 1 },
  { "nu", GN_CG_WANT_VOLUME, offsetof(gn_cg_cell, nu), 1 },
  { "mom", GN_CG_WANT_MASS, offsetof(gn_cg_cell, mom), 3 },
  { "v", GN_CG_WANT_MASS, offsetof(gn_cg_cell, v), 3 },
  { "C", GN_CG_WANT_COORD, offsetof(gn_cg_cell, C), 1 },
  { "coord", GN_CG_WANT_COORD, offsetof(gn_cg_cell, coord), 1 },
  { "flux", GN_CG_WANT_FLUX, offsetof(gn_cg_cell, flux), 9 },
  { "sk", GN_CG_WANT_KINETIC, offsetof(gn_cg_cell, sk), 9 },
  { "sc", GN_CG_WANT_CONTACT, offsetof(gn_cg_cell, sc), 9 },
  { "sb", GN_CG_WANT_BOUNDARY, offsetof(gn_cg_cell, sb), 9 },
  { "s", GN_CG_WANT_KINETIC | GN_CG_WANT_CONTACT | GN_CG_WANT_BOUNDARY,
    offsetof(gn_cg_cell, s), 9 },
  { "fabric", GN_CG_WANT_FABRIC, offsetof(gn_cg_cell, fabric), 9 },
  { "b", GN_CG_WANT_BODY, offsetof(gn_cg_cell, b), 3 },
};

static void
want_bits(void)
{
  double L[3] = { 5, 6, 7 }, fext[3 * 80];
  gn_snapshot s;
  random_snapshot(&s, 80, 200, 6, L);
  for (size_t p = 0; p < 3 * s.n; p++) /* body forces of +-0.5 */
    fext[p] = (double)((p * 37) % 11) / 10 - 0.5;
  gn_cg_opts o;
  gn_cg_opts_init(&o);
  o.width = 0.6;
  o.fext_stress = 1;
  o.n[0] = 4;
  o.n[1] = 5;
  o.n[2] = 6;
  gn_cg_grid full;
  gn_errctx e;
  int rc = gn_cg_grid_init(&full, &o, &s.box, &e);
  if (rc == GN_OK)
    rc = gn_cg_add(&full, &s, fext, &e);
  if (!tap_ok(rc == GN_OK && o.want == GN_CG_WANT_ALL,
              "want: the default is GN_CG_WANT_ALL, the full grid runs")) {
    gn_snapshot_free(&s);
    return;
  }
  const unsigned sall
      = GN_CG_WANT_KINETIC | GN_CG_WANT_CONTACT | GN_CG_WANT_BOUNDARY;
  for (int b = 0; b <= 10; b++) {
    o.want = b < 10 ? 1u << b : sall;
    gn_cg_grid g;
    rc = gn_cg_grid_init(&g, &o, &s.box, &e);
    if (rc == GN_OK)
      rc = gn_cg_add(&g, &s, fext, &e);
    size_t same = 0, nans = 0, bad = 0, nonzero = 0;
    const char *first = NULL;
    for (size_t k = 0; rc == GN_OK && k < g.ncell; k++) {
      gn_cg_cell cf, cw;
      gn_cg_cell_get(&full, k, &cf);
      gn_cg_cell_get(&g, k, &cw);
      for (size_t f = 0; f < sizeof want_fields / sizeof *want_fields; f++) {
        const double *a
            = (const double *)((const char *)&cf + want_fields[f].off),
            *w = (const double *)((const char *)&cw + want_fields[f].off);
        int in = (want_fields[f].want & o.want) == want_fields[f].want;
        for (size_t q = 0; q < want_fields[f].n; q++) {
          int ok = in ? memcmp(&a[q], &w[q], sizeof *a) == 0 : isnan(w[q]);
          same += in && ok;
          nans += !in && ok;
          nonzero += in && ok && a[q] != 0 && !isnan(a[q]);
          if (!ok && !bad++)
            first = want_fields[f].name;
        }
      }
    }
    tap_ok(rc == GN_OK && bad == 0 && same > 0 && nonzero > 0 && nans > 0,
           "want 0x%x alone: %zu values bit for bit the full grid's (%zu not "
           "0 or nan), %zu others nan%s%s",
           o.want, same, nonzero, nans, bad ? "; differs: " : "",
           bad ? first : "");
    if (b == 10) {
      rc = gn_cg_write_vti(&g, "/nonexistent-granum-dir/x.vti", &e);
      tap_ok(rc == GN_ENOTSUP,
             "gn_cg_write_vti of a grid without every field: GN_ENOTSUP "
             "before the file (%d: %s)",
             rc, e.msg);
    }
    gn_cg_grid_free(&g);
  }
  gn_cg_grid_free(&full);
  gn_snapshot_free(&s);
}

/* ---- the sums' layout: fields added by a later snapshot ------------------ */

/* Snapshot A (masses, pairs only) then B (wall contacts and external
 * forces, which A lacks: the sums widen after A's deposits) against the
 * same two in the other order (B first: no widening).  Every field of
 * every cell agrees to round-off (the mean of two snapshots in another
 * order of addition). */
static double
diff_n(const double *pa, const double *pb, int n, double *scale)
{
  double d = 0;
  for (int q = 0; q < n; q++) {
    if (isnan(pa[q]) && isnan(pb[q]))
      continue;
    d = fmax(d, isnan(pa[q] - pb[q]) ? INFINITY : fabs(pa[q] - pb[q]));
    *scale = fmax(*scale, fabs(pb[q]));
  }
  return d;
}

static double
cell_diff(const gn_cg_cell *a, const gn_cg_cell *b, double *scale)
{
  double d = diff_n(&a->number, &b->number, 1, scale);
  d = fmax(d, diff_n(&a->rho, &b->rho, 1, scale));
  d = fmax(d, diff_n(&a->nu, &b->nu, 1, scale));
  d = fmax(d, diff_n(a->mom, b->mom, 3, scale));
  d = fmax(d, diff_n(a->v, b->v, 3, scale));
  d = fmax(d, diff_n(&a->C, &b->C, 1, scale));
  d = fmax(d, diff_n(&a->coord, &b->coord, 1, scale));
  d = fmax(d, diff_n(a->flux, b->flux, 9, scale));
  d = fmax(d, diff_n(a->sk, b->sk, 9, scale));
  d = fmax(d, diff_n(a->sc, b->sc, 9, scale));
  d = fmax(d, diff_n(a->sb, b->sb, 9, scale));
  d = fmax(d, diff_n(a->s, b->s, 9, scale));
  d = fmax(d, diff_n(a->fabric, b->fabric, 9, scale));
  return fmax(d, diff_n(a->b, b->b, 3, scale));
}

static void
layout_widen(void)
{
  double L[3] = { 3.0, 3.2, 3.4 };
  gn_snapshot A, B;
  random_snapshot(&A, 60, 150, 0, L);
  random_snapshot(&B, 60, 150, 12, L);
  B.step = 8;
  double *fext = malloc(3 * B.n * sizeof *fext);
  for (size_t k = 0; fext && k < 3 * B.n; k++)
    fext[k] = unif() - 0.5;
  gn_cg_opts o;
  gn_cg_opts_init(&o);
  o.width = 0.35;
  o.n[0] = 5;
  o.n[1] = 4;
  o.n[2] = 6;
  gn_cg_grid g1, g2;
  gn_errctx e;
  int rc = fext ? GN_OK : GN_ENOMEM;
  if (rc == GN_OK)
    rc = gn_cg_grid_init(&g1, &o, &A.box, &e);
  if (rc == GN_OK)
    rc = gn_cg_grid_init(&g2, &o, &A.box, &e);
  int n1 = 0, s1 = 0;
  if (rc == GN_OK)
    rc = gn_cg_add(&g1, &A, NULL, &e);
  n1 = g1.acc_n;
  s1 = g1.sacc_n;
  if (rc == GN_OK)
    rc = gn_cg_add(&g1, &B, fext, &e);
  if (rc == GN_OK)
    rc = gn_cg_add(&g2, &B, fext, &e);
  if (rc == GN_OK)
    rc = gn_cg_add(&g2, &A, NULL, &e);
  if (!tap_ok(rc == GN_OK, "layout: two grids, two snapshots each")) {
    tap_diag("%s", e.msg);
    free(fext);
    return;
  }
  /* A: 22 particle fields with masses (no b), kinetic 6; the contact
   * stress; B adds b (3) and the boundary stress */
  tap_ok(n1 == 25 && s1 == 9 && g1.acc_n == 28 && g1.sacc_n == 18
             && g2.acc_n == 28 && g2.sacc_n == 18,
         "layout: A's sums are 25 + 9 doubles a cell, A and B's 28 + 18 "
         "(%d %d %d %d)",
         n1, s1, g1.acc_n, g1.sacc_n);
  double d = 0, scale = 0, sb = 0;
  for (size_t k = 0; k < g1.ncell; k++) {
    gn_cg_cell c1, c2;
    gn_cg_cell_get(&g1, k, &c1);
    gn_cg_cell_get(&g2, k, &c2);
    d = fmax(d, cell_diff(&c1, &c2, &scale));
    sb = fmax(sb, fabs(c2.sb[0]) + fabs(c2.b[0]));
  }
  tap_ok(d <= 1e-13 * scale && scale > 0 && sb > 0,
         "layout: A then B (the sums widened) = B then A in every field of "
         "%zu cells (max diff %.3g of %.3g)",
         g1.ncell, d, scale);
  gn_cg_grid_free(&g1);
  gn_cg_grid_free(&g2);
  gn_snapshot_free(&A);
  gn_snapshot_free(&B);
  free(fext);
}

/* The widening inside the contact pass: B's first wall contact, with no
 * external forces, widens the sums mid-pass (A then B, fext NULL) -- the
 * same sums as when B's external forces (all zero, fext_stress on) widen
 * them before the pass: every stress part bit for bit (the reviewer's
 * case of stop 24: the widening of layout_widen happens up front only). */
static void
layout_widen_walls(void)
{
  double L[3] = { 3.0, 3.2, 3.4 };
  gn_snapshot A, B;
  random_snapshot(&A, 60, 150, 0, L);
  random_snapshot(&B, 60, 150, 12, L);
  B.step = 8;
  double *zero = calloc(3 * B.n, sizeof *zero);
  gn_cg_opts o, o2;
  gn_cg_opts_init(&o);
  o.width = 0.35;
  o.n[0] = 5;
  o.n[1] = 4;
  o.n[2] = 6;
  o2 = o;
  o2.fext_stress = 1;
  gn_cg_grid g1, g2;
  gn_errctx e;
  int rc = zero ? GN_OK : GN_ENOMEM, s1 = 0;
  if (rc == GN_OK)
    rc = gn_cg_grid_init(&g1, &o, &A.box, &e);
  if (rc == GN_OK)
    rc = gn_cg_grid_init(&g2, &o2, &A.box, &e);
  if (rc == GN_OK)
    rc = gn_cg_add(&g1, &A, NULL, &e);
  if (rc == GN_OK) {
    s1 = g1.sacc_n;
    rc = gn_cg_add(&g1, &B, NULL, &e);
  }
  if (rc == GN_OK)
    rc = gn_cg_add(&g2, &A, NULL, &e);
  if (rc == GN_OK)
    rc = gn_cg_add(&g2, &B, zero, &e);
  if (!tap_ok(rc == GN_OK, "layout, walls: two grids, two snapshots each")) {
    tap_diag("%s", e.msg);
    free(zero);
    return;
  }
  size_t same = 0, bad = 0, nonzero = 0;
  for (size_t k = 0; k < g1.ncell; k++) {
    gn_cg_cell a, b;
    gn_cg_cell_get(&g1, k, &a);
    gn_cg_cell_get(&g2, k, &b);
    const double *pa[4] = { a.sk, a.sc, a.sb, a.s },
                 *pb[4] = { b.sk, b.sc, b.sb, b.s };
    for (int t = 0; t < 4; t++)
      for (int q = 0; q < 9; q++) {
        int ok = isfinite(pb[t][q]) && memcmp(&pa[t][q], &pb[t][q], 8) == 0;
        same += ok;
        bad += !ok;
        nonzero += ok && t == 2 && pb[t][q] != 0;
      }
  }
  tap_ok(bad == 0 && same > 0 && nonzero > 0 && s1 > 0 && g1.sacc_n > s1,
         "layout, walls: the sums widened by B's first wall contact (%d -> "
         "%d doubles) = widened before the pass: %zu stress values bit for "
         "bit (%zu boundary ones not 0), %zu differ",
         s1, g1.sacc_n, same, nonzero, bad);
  gn_cg_grid_free(&g1);
  gn_cg_grid_free(&g2);
  gn_snapshot_free(&A);
  gn_snapshot_free(&B);
  free(zero);
}

/* The branch vectors from the centres (a pair dump without branch or
 * contact-point columns: cg's inline minimum image) against the same
 * snapshot carrying gn_box_min_image's vectors as stored branches (the
 * public function, through gn_state_branch): every contact-stress sum bit
 * for bit, in an orthogonal and a tilted box, with pairs at random across
 * the box (most beyond half an edge along some axis) and some components
 * exactly 0 (particles sharing a coordinate). */
static void
branch_inline(void)
{
  for (int tilt = 0; tilt < 2; tilt++) {
    double L[3] = { 3.0, 3.2, 3.4 };
    gn_snapshot A, B;
    uint64_t seed = rng;
    random_snapshot(&A, 60, 300, 0, L);
    rng = seed; /* B: the same snapshot */
    random_snapshot(&B, 60, 300, 0, L);
    if (tilt) {
      A.box.xy = B.box.xy = 0.4;
      A.box.xz = B.box.xz = -0.3;
      A.box.yz = B.box.yz = 0.25;
    }
    size_t zeros = 0, far = 0;
    for (size_t c = 0; c < A.m; c++) {
      size_t i = A.i[c], j = A.j[c];
      if (c % 7 == 0) /* share coordinate c % 3 */
        A.x[3 * j + c % 3] = B.x[3 * j + c % 3] = A.x[3 * i + c % 3];
    }
    for (size_t c = 0; c < A.m; c++) {
      const double *xi = A.x + 3 * A.i[c], *xj = A.x + 3 * A.j[c];
      gn_box_min_image(&A.box, xi, xj, A.branch + 3 * c);
      int f = 0, z = 0;
      for (int a = 0; a < 3; a++) {
        f |= 2 * fabs(xi[a] - xj[a]) > L[a];
        z |= xi[a] == xj[a];
      }
      far += f;
      zeros += z;
    }
    B.has &= ~(unsigned)GN_SNAPSHOT_HAS_BRANCH;
    gn_cg_opts o;
    gn_cg_opts_init(&o);
    o.width = 0.3;
    o.n[0] = 5;
    o.n[1] = 4;
    o.n[2] = 6;
    o.want = GN_CG_WANT_CONTACT;
    gn_cg_grid ga, gb;
    gn_errctx e;
    int rc = gn_cg_grid_init(&ga, &o, &A.box, &e);
    if (rc == GN_OK)
      rc = gn_cg_grid_init(&gb, &o, &B.box, &e);
    if (rc == GN_OK)
      rc = gn_cg_add(&ga, &A, NULL, &e);
    if (rc == GN_OK)
      rc = gn_cg_add(&gb, &B, NULL, &e);
    if (!tap_ok(rc == GN_OK, "branch, %s box: two grids",
                tilt ? "tilted" : "orthogonal")) {
      tap_diag("%s", e.msg);
      gn_snapshot_free(&A);
      gn_snapshot_free(&B);
      continue;
    }
    size_t same = 0, bad = 0, nonzero = 0;
    for (size_t k = 0; k < ga.ncell; k++) {
      gn_cg_cell a, b;
      gn_cg_cell_get(&ga, k, &a);
      gn_cg_cell_get(&gb, k, &b);
      for (int q = 0; q < 9; q++) {
        int ok = isfinite(b.sc[q]) && memcmp(&a.sc[q], &b.sc[q], 8) == 0;
        same += ok;
        bad += !ok;
        nonzero += ok && b.sc[q] != 0;
      }
    }
    tap_ok(bad == 0 && nonzero > 0 && far > 50 && zeros > 20,
           "branch, %s box: the contact stress from the centres = from "
           "gn_box_min_image's stored vectors, %zu values bit for bit (%zu "
           "not 0; %zu of %zu pairs beyond half an edge, %zu with a 0 "
           "component), %zu differ",
           tilt ? "tilted" : "orthogonal", same, nonzero, far, A.m, zeros, bad);
    gn_cg_grid_free(&ga);
    gn_cg_grid_free(&gb);
    gn_snapshot_free(&A);
    gn_snapshot_free(&B);
  }
}

/* The deposit kernels' AVX-512 and AVX2 paths (gcell_weights_avx512,
 * gcell_weights_avx2, cg_contract_avx2: chosen at run time) against their
 * SSE2 and scalar paths (gni_cg_simd = 2, 1 against 0): the contact stress
 * of every cell bit for bit, on random branch vectors (many nodes a
 * contact, groups of 8 and 4 nodes and the padded last ones) with 3 to 8
 * cells a node along each axis (mm = 4 to 9: the x count 3 and 4 of
 * cg_contract_avx2 and the general one) and a Gaussian of cut 3; on a
 * processor without AVX-512 or AVX2 the runs take the paths it has (said
 * in a diagnostic). */
static void
simd_paths(void)
{
#if defined(__x86_64__) && defined(__GNUC__)
  if (!__builtin_cpu_supports("avx2"))
    tap_diag("simd: no AVX2 here, every run takes the SSE2 path");
  else if (!__builtin_cpu_supports("avx512f")
           || !__builtin_cpu_supports("avx512dq"))
    tap_diag("simd: no AVX-512 F and DQ here, level 2 runs the AVX2 path");
#endif
  static const struct {
    double w;
    size_t n[3];
  } cf[] = { { 0.3, { 4, 4, 5 } },    /* 2c / h = 1.44, 1.53, 1.87: mm 4 */
             { 0.3, { 7, 7, 8 } },    /* mm 5 */
             { 0.3, { 12, 11, 13 } }, /* mm 7 */
             { 0.5, { 4, 7, 12 } } }; /* mm 5, 6, 9 */
  for (size_t q = 0; q < 2 * (sizeof cf / sizeof cf[0]); q++) {
    int level = q % 2 ? 1 : 2;
    const char *path = level == 2 ? "AVX-512" : "AVX2";
    double L[3] = { 5.0, 5.3, 5.6 };
    gn_snapshot s;
    random_snapshot(&s, 80, 400, 0, L);
    gn_cg_opts o;
    gn_cg_opts_init(&o);
    o.width = cf[q / 2].w;
    for (int a = 0; a < 3; a++)
      o.n[a] = cf[q / 2].n[a];
    o.want = GN_CG_WANT_CONTACT;
    gn_cg_grid ga, gb;
    gn_errctx e;
    gni_cg_simd = level;
    int rc = gn_cg_grid_init(&ga, &o, &s.box, &e);
    if (rc == GN_OK)
      rc = gn_cg_add(&ga, &s, NULL, &e);
    gni_cg_simd = 0;
    if (rc == GN_OK)
      rc = gn_cg_grid_init(&gb, &o, &s.box, &e);
    if (rc == GN_OK)
      rc = gn_cg_add(&gb, &s, NULL, &e);
    gni_cg_simd = 2;
    if (!tap_ok(rc == GN_OK, "simd: %s, w %g, two grids", path, o.width)) {
      tap_diag("%s", e.msg);
      gn_snapshot_free(&s);
      continue;
    }
    size_t same = 0, bad = 0, nonzero = 0;
    double sum[9] = { 0 };
    for (size_t k = 0; k < ga.ncell; k++) {
      gn_cg_cell a, b;
      gn_cg_cell_get(&ga, k, &a);
      gn_cg_cell_get(&gb, k, &b);
      for (int t = 0; t < 9; t++) {
        int ok = isfinite(b.sc[t]) && memcmp(&a.sc[t], &b.sc[t], 8) == 0;
        same += ok;
        bad += !ok;
        nonzero += ok && b.sc[t] != 0;
        sum[t] += a.sc[t];
      }
    }
    tap_ok(bad == 0 && nonzero > ga.ncell,
           "simd: w %g on %zux%zux%zu cells: the %s paths' contact stress "
           "= the SSE2 paths', %zu values bit for bit (%zu not 0), %zu differ",
           o.width, o.n[0], o.n[1], o.n[2], path, same, nonzero, bad);
    /* and the cells' mean is the global contact stress sum f l / V */
    double ref[9] = { 0 }, V = L[0] * L[1] * L[2];
    for (size_t c = 0; c < s.m; c++)
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          ref[3 * a + b] += s.f[3 * c + a] * s.branch[3 * c + b] / V;
    double err = 0, big = 0;
    for (int t = 0; t < 9; t++) {
      double d = fabs(sum[t] / (double)ga.ncell - ref[t]);
      err = isfinite(d) && d > err ? d : isfinite(d) ? err : INFINITY;
      big = fabs(ref[t]) > big ? fabs(ref[t]) : big;
    }
    near(err, 0, 0, 1e-13 * big,
         "simd: %s, w %g: the cells' mean contact stress "
         "= sum f l / V (%g of the largest)",
         path, o.width, err / big);
    gn_cg_grid_free(&ga);
    gn_cg_grid_free(&gb);
    gn_snapshot_free(&s);
  }
}

int
main(void)
{
  kernels();
  integrals();
  want_bits();
  line_integral();
  whole_support();
  line_integral_grid();
  layout_widen();
  layout_widen_walls();
  branch_inline();
  shear();
  bad_input();
  particles();
  simd_paths();
  return tap_done();
}
