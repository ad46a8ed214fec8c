/* test-tensor.c -- gn_tensor at its failure points, for every solver.
 *
 * References (none taken from lib/tensor.c):
 *  - closed forms: diagonal tensors, a block tensor with eigenvalues 5, 3, 1,
 *    a rotation about x by 30 degrees (angles 90, 60, 30), uniaxial stress
 *    diag(1, 1, 3) (T_v = 5/3, d = 4/3, -2/3, -2/3, J2 = 4/3, J3 = 16/27,
 *    sqrt(3 J2) = 2, shape -1/2, Lode 0), pure shear diag(1, 0, -1)
 *    (shape 0, Lode 30), axial extension diag(2, 2, -1) (shape 1, Lode 60);
 *  - tensors of known spectrum R diag(l) R^T with R from a quaternion
 *    normalised in __float128 (tests/tensor-ref.h), rounded once to double;
 *    the exact eigenvalues and eigenvectors of that double tensor from a
 *    cyclic Jacobi in __float128; residuals and orthogonality evaluated in
 *    __float128 on the double results;
 *  - the Lode angle against the independent closed form
 *    cos(3 theta) = (3 sqrt 3 / 2) J3 / J2^(3/2) with J2, J3 from the
 *    __float128 eigenvalues.
 * Tolerances: residual and orthogonality 1e-14 (the bound, about
 * 45 eps); eigenvalues within 4 ulp of ||T||_F (ulp = 2^(e-52) of ||T||_F).
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <string.h>

#include <granum/gn_tensor.h>
#include "tap.h"
#include "tensor-ref.h"

static const gn_tensor_solver solvers[3]
    = { GN_TENSOR_SOLVER_AUTO, GN_TENSOR_SOLVER_ANALYTIC,
        GN_TENSOR_SOLVER_LAPACK };
#define DEG (180.0 / 3.14159265358979323846)

static gn_tensor_decomp
run(const double t[6], gn_tensor_solver s, gn_tensor_mode mode, int *rc)
{
  gn_tensor_opts o;
  gn_tensor_opts_init(&o);
  o.solver = s;
  o.mode = mode;
  gn_tensor_decomp d;
  *rc = gn_tensor_decompose(t, &o, &d);
  return d;
}

/* |a.b| for unit vectors, and the angle between the lines */
static double
line_angle(const double a[3], const double b[3])
{
  double c = fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
  double x[3] = { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                  a[0] * b[1] - a[1] * b[0] };
  return atan2(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), c);
}

static int
right_handed(double n[3][3])
{
  double x[3] = { n[0][1] * n[1][2] - n[0][2] * n[1][1],
                  n[0][2] * n[1][0] - n[0][0] * n[1][2],
                  n[0][0] * n[1][1] - n[0][1] * n[1][0] };
  double det = x[0] * n[2][0] + x[1] * n[2][1] + x[2] * n[2][2];
  return fabs(det - 1.0) <= 1e-14;
}

/* the sign convention: largest |component| of n0, n1 positive */
static int
sign_convention(double n[3][3])
{
  for (int i = 0; i < 2; i++) {
    int k = 0;
    for (int j = 1; j < 3; j++)
      if (fabs(n[i][j]) > fabs(n[i][k]))
        k = j;
    if (n[i][k] < 0)
      return 0;
  }
  return 1;
}

static void
test_closed_forms(gn_tensor_solver s)
{
  const char *sn = gn_tensor_solver_name(s);
  int rc;
  /* diag(3, 2, 1): eigenvalues exact, axes exact */
  {
    double t[6] = { 3, 2, 1, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_OK && d.e[0] == 3 && d.e[1] == 2 && d.e[2] == 1,
           "%s: diag(3,2,1) eigenvalues exact (%.17g %.17g %.17g)", sn, d.e[0],
           d.e[1], d.e[2]);
    tap_ok(fabs(d.n[0][0] - 1) <= 1e-15 && fabs(d.n[1][1] - 1) <= 1e-15
               && fabs(d.n[2][2] - 1) <= 1e-15,
           "%s: diag(3,2,1) eigenvectors x, y, z", sn);
    tap_ok(d.flags == 0, "%s: diag(3,2,1) no flags (%u)", sn, d.flags);
  }
  /* [[2,1,0],[1,2,0],[0,0,5]]: 5 (z), 3 ((1,1,0)/sqrt2), 1 ((-1,1,0)/sqrt2) */
  {
    double t[6] = { 2, 2, 5, 1, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    double r = sqrt(0.5);
    double n0[3] = { 0, 0, 1 }, n1[3] = { r, r, 0 }, n2[3] = { -r, r, 0 };
    int ok = rc == GN_OK;
    for (int i = 0; i < 3; i++)
      ok &= fabs(d.n[0][i] - n0[i]) <= 2e-16 && fabs(d.n[1][i] - n1[i]) <= 2e-16
            && fabs(d.n[2][i] - n2[i]) <= 2e-16;
    tap_ok(ok,
           "%s: block tensor eigenvectors z, (1,1,0)/r2, (-1,1,0)/r2 "
           "with the sign convention",
           sn);
    tap_ok(fabs(d.e[0] - 5) <= 4 * DBL_EPSILON * 5
               && fabs(d.e[1] - 3) <= 4 * DBL_EPSILON * 5
               && fabs(d.e[2] - 1) <= 4 * DBL_EPSILON * 5,
           "%s: block tensor eigenvalues 5 3 1 (%.17g %.17g %.17g)", sn, d.e[0],
           d.e[1], d.e[2]);
    tap_near(d.theta[0], 0, 0, 1e-12, "block tensor theta1 = 0");
    tap_near(d.theta[1], 90, 0, 1e-12, "block tensor theta2 = 90");
  }
  /* rotation by 30 degrees about x of diag(3, 2, 1) */
  {
    double c = cos(30 / DEG), si = sin(30 / DEG);
    /* T = R diag(3,2,1) R^T, R = rot_x(30): yy = 2c^2 + s^2, zz = 2s^2 + c^2,
     * yz = (2 - 1) c s */
    double t[6] = { 3, 2 * c * c + si * si, 2 * si * si + c * c, 0, 0, c * si };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_near(d.theta[0], 90, 0, 1e-12, "rot30: theta1 (x) = 90");
    tap_near(d.theta[1], 60, 0, 1e-12, "rot30: theta2 = 60");
    tap_near(d.theta[2], 30, 0, 1e-12, "rot30: theta3 = 30");
    tap_ok(d.axial == 2, "%s: rot30: the axial eigenvector is n3", sn);
  }
  /* uniaxial stress diag(1, 1, 3) */
  {
    double t[6] = { 1, 1, 3, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_OK, "%s: uniaxial diag(1,1,3) ok", sn);
    tap_near(d.tv, 5.0 / 3, 2 * DBL_EPSILON, 0, "uniaxial: Tv = 5/3");
    tap_near(d.d[0], 4.0 / 3, 4 * DBL_EPSILON, 0, "uniaxial: d1 = 4/3");
    tap_near(d.d[1], -2.0 / 3, 4 * DBL_EPSILON, 0, "uniaxial: d2 = -2/3");
    tap_near(d.d[2], -2.0 / 3, 4 * DBL_EPSILON, 0, "uniaxial: d3 = -2/3");
    tap_near(d.j2, 4.0 / 3, 4 * DBL_EPSILON, 0, "uniaxial: J2 = 4/3");
    tap_near(d.j3, 16.0 / 27, 8 * DBL_EPSILON, 0, "uniaxial: J3 = 16/27");
    tap_near(d.sdev, 2, 4 * DBL_EPSILON, 0, "uniaxial: sqrt(3 J2) = 2");
    tap_ok(d.sgn == 1, "%s: uniaxial: Fsgn = sgn(Qzz - (Qxx+Qyy)/2) = +1", sn);
    tap_near(d.qdev, 2, 4 * DBL_EPSILON, 0, "uniaxial: signed dev = 2");
    tap_near(d.devstar, 2, 4 * DBL_EPSILON, 0,
             "uniaxial: F*dev (Eq. 19) = 2 = sqrt(3 J2) when d2 = d3");
    tap_near(d.shape, -0.5, 4 * DBL_EPSILON, 0, "uniaxial: shape = -1/2");
    tap_near(d.lode, 0, 0, 1e-12, "uniaxial: Lode = 0");
    tap_ok(fabs(d.n[0][2] - 1) <= 1e-15, "%s: uniaxial: n1 = z exactly", sn);
    tap_near(d.theta[0], 0, 0, 1e-12, "uniaxial: theta1 = 0");
    tap_near(d.theta[1], 90, 0, 1e-12, "uniaxial: theta2 = 90");
    tap_near(d.theta[2], 90, 0, 1e-12, "uniaxial: theta3 = 90");
    tap_ok((d.flags & GN_TENSOR_FLAG_DEGEN23)
               && !(d.flags & GN_TENSOR_FLAG_DEGEN12),
           "%s: uniaxial: pair 2-3 flagged, pair 1-2 not (flags %u)", sn,
           d.flags);
    /* after unloading: lateral stress larger, sign and F*dev negative */
    double t2[6] = { 3, 3, 1, 0, 0, 0 };
    d = run(t2, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(d.sgn == -1, "%s: unloaded diag(3,3,1): Fsgn = -1", sn);
    tap_near(d.qdev, -2, 4 * DBL_EPSILON, 0, "unloaded: signed dev = -2");
    tap_near(d.devstar, -2, 4 * DBL_EPSILON, 0, "unloaded: F*dev = -2");
    tap_near(d.shape, 1, 4 * DBL_EPSILON, 0, "unloaded: shape = 1");
    tap_near(d.lode, 60, 0, 1e-12, "unloaded: Lode = 60");
    d = run(t2, s, GN_TENSOR_MODE_GENERAL, &rc);
    tap_ok(d.sgn == -1 && d.axial == 2,
           "%s: general mode: sign of the axial deviator eigenvalue = -1", sn);
  }
  /* pure shear, deviatoric mode */
  {
    double t[6] = { 1, 0, -1, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_DEVIATORIC, &rc);
    tap_near(d.shape, 0, 0, 4 * DBL_EPSILON, "pure shear: shape = 0");
    tap_ok(d.lode == 30, "%s: pure shear: Lode = 30 exactly (%.17g)", sn,
           d.lode);
    tap_near(d.j3, 0, 0, 4 * DBL_EPSILON, "pure shear: J3 = 0");
    tap_ok(d.sgn == -1, "%s: deviatoric: sgn(Qyy - Qxx) = sgn(0-1) = -1", sn);
    double t2[6] = { 0, 1, -1, 0, 0, 0 };
    d = run(t2, s, GN_TENSOR_MODE_DEVIATORIC, &rc);
    tap_ok(d.sgn == 1, "%s: deviatoric: sgn(1-0) = +1", sn);
    double t3[6] = { 1, 1, -2, 0, 0, 0 };
    d = run(t3, s, GN_TENSOR_MODE_DEVIATORIC, &rc);
    tap_ok(d.sgn == 0, "%s: deviatoric: Qyy = Qxx gives 0", sn);
  }
  /* axial extension diag(2,2,-1) */
  {
    double t[6] = { 2, 2, -1, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok((d.flags & GN_TENSOR_FLAG_DEGEN12)
               && !(d.flags & GN_TENSOR_FLAG_DEGEN23),
           "%s: diag(2,2,-1): pair 1-2 flagged (flags %u)", sn, d.flags);
    tap_ok(fabs(d.n[2][2]) >= 1 - 1e-15,
           "%s: diag(2,2,-1): distinct axis n3 = z", sn);
  }
}

static void
test_special(gn_tensor_solver s)
{
  const char *sn = gn_tensor_solver_name(s);
  int rc;
  /* the zero tensor */
  {
    double t[6] = { 0, 0, 0, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_OK, "%s: zero tensor ok", sn);
    tap_ok(d.e[0] == 0 && d.e[1] == 0 && d.e[2] == 0 && d.j2 == 0 && d.j3 == 0
               && d.sdev == 0 && d.tv == 0,
           "%s: zero tensor: all zero", sn);
    tap_ok(d.shape == 0 && d.lode == 0 && !isnan(d.shape),
           "%s: zero tensor: shape and Lode 0, not NaN", sn);
    tap_ok(d.flags
               == (GN_TENSOR_FLAG_DEGEN12 | GN_TENSOR_FLAG_DEGEN23
                   | GN_TENSOR_FLAG_SHAPE_UNDEF),
           "%s: zero tensor: flags 1|2|4 (%u)", sn, d.flags);
    tap_ok(d.n[0][0] == 1 && d.n[1][1] == 1 && d.n[2][2] == 1,
           "%s: zero tensor: coordinate axes", sn);
    tap_ok(d.sgn == 0, "%s: zero tensor: sign 0", sn);
  }
  /* isotropic */
  {
    double t[6] = { 5, 5, 5, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_OK && d.e[0] == 5 && d.e[2] == 5 && d.d[0] == 0
               && (d.flags & 7) == 7,
           "%s: isotropic 5I: e = 5, d = 0, flags 1|2|4", sn);
  }
  /* shape flag: d1 relative to ||T|| below / above tol = 1e-10 */
  {
    double t[6] = { 1 + 2e-12, 1 - 1e-12, 1 - 1e-12, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok((d.flags & GN_TENSOR_FLAG_SHAPE_UNDEF) && d.shape == 0
               && !isnan(d.shape),
           "%s: d1 = 2e-12 ||T||: shape flagged, 0, not NaN", sn);
    double u[6] = { 1 + 2e-9, 1 - 1e-9, 1 - 1e-9, 0, 0, 0 };
    d = run(u, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    /* exact shape of the rounded diagonal tensor, in __float128 */
    ref_quad q = ((ref_quad)u[0] + u[1] + u[2]) / 3;
    double exact = (double)(((ref_quad)u[1] - q) / ((ref_quad)u[0] - q));
    tap_ok(!(d.flags & GN_TENSOR_FLAG_SHAPE_UNDEF),
           "%s: d1 = 2e-9: shape defined", sn);
    tap_ok(fabs(d.shape - exact) <= d.shape_err && d.shape_err < 1e-5,
           "%s: d1 = 2e-9: |shape - exact| = %.3g <= shape_err = %.3g", sn,
           fabs(d.shape - exact), d.shape_err);
  }
  /* non-finite input, bad options */
  {
    double t[6] = { 1, NAN, 0, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_EDOM && isnan(d.e[0]), "%s: NaN entry -> GN_EDOM", sn);
    double u[6] = { 1, 0, INFINITY, 0, 0, 0 };
    d = run(u, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_EDOM, "%s: inf entry -> GN_EDOM", sn);
    gn_tensor_opts o;
    gn_tensor_opts_init(&o);
    o.solver = s;
    o.axis[2] = 2;
    double v[6] = { 1, 2, 3, 0, 0, 0 };
    tap_ok(gn_tensor_decompose(v, &o, &d) == GN_EINVAL,
           "%s: non-unit axis -> GN_EINVAL", sn);
    gn_tensor_opts_init(&o);
    o.tol = 0;
    tap_ok(gn_tensor_decompose(v, &o, &d) == GN_EINVAL,
           "%s: tol 0 -> GN_EINVAL", sn);
  }
  /* eigenvalue beyond DBL_MAX */
  {
    double t[6] = { DBL_MAX, DBL_MAX, 0, DBL_MAX, 0, 0 };
    (void)run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    tap_ok(rc == GN_ERANGE, "%s: eigenvalue 2 DBL_MAX -> GN_ERANGE (%d)", sn,
           rc);
  }
  /* dynamic range: diag(1e300, 1, 1e-300) and huge/tiny mixtures */
  {
    double t[6] = { 1e-300, 1e300, 1, 0, 0, 0 };
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    /* relative to ||T|| = 1e300 the entries 1 and 1e-300 are zero: e1 to an
     * ulp, n1 = y exactly, the 2-3 pair flagged (its axes are x and z for
     * the analytic paths, which take a diagonal tensor exactly) */
    tap_ok(rc == GN_OK && fabs(d.e[0] - 1e300) <= tap_ulp(1e300)
               && fabs(d.e[1]) <= 4 * tap_ulp(1e300) && fabs(d.n[0][1]) == 1
               && (d.flags & GN_TENSOR_FLAG_DEGEN23),
           "%s: diag(1e-300, 1e300, 1): e1 = 1e300, n1 = y, pair 2-3 "
           "flagged",
           sn);
    if (s != GN_TENSOR_SOLVER_LAPACK)
      tap_ok(d.e[0] == 1e300 && d.e[1] == 1 && d.e[2] == 1e-300
                 && d.n[1][2] == 1 && d.n[2][0] == 1,
             "%s: a diagonal tensor is taken exactly (e = 1e300, 1, 1e-300; "
             "axes y, z, x)",
             sn);
    tap_ok(rc == GN_OK && (d.flags & GN_TENSOR_FLAG_RANGE),
           "%s: ... J2 ~ 1e600 flagged as out of range", sn);
    tap_near(d.sdev, 1e300, 4 * DBL_EPSILON, 0,
             "... sqrt(3 J2) = 1e300 (1 + O(1e-300)) without overflow");
  }
}

/* Random rotations of known spectra: one summary assertion per metric. */
typedef struct {
  double resid, orth, eig_ulp, axis, pair_perp, est, shape_est;
  int handed, sorted, convention, flag_bad;
} worst;

static void
check_one(const double t[6], gn_tensor_solver s, int distinct, int expect_flag,
          worst *w)
{
  int rc;
  gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
  if (rc != GN_OK) {
    w->flag_bad++;
    return;
  }
  double nt = ref_frob(t);
  ref_quad eq[3], vq[3][3];
  ref_jacobi_q(t, eq, vq);
  /* The representable floor: a result of a subnormal tensor is rounded to
   * the nearest 2^-1074 = DBL_TRUE_MIN, whatever the solver; it counts
   * once in the residual and once in the eigenvalue bound (for normal
   * tensors it is 1e-308 of ||T|| and changes nothing). */
  double r = fmax(ref_residual(t, d.e, d.n) - DBL_TRUE_MIN, 0.0) / nt;
  double o = ref_orth(d.n);
  if (r > w->resid)
    w->resid = r;
  if (o > w->orth)
    w->orth = o;
  for (int i = 0; i < 3; i++) {
    double err = fabs((double)((ref_quad)d.e[i] - eq[i]));
    double u = fmax(err - DBL_TRUE_MIN, 0.0) / tap_ulp(nt);
    if (u > w->eig_ulp)
      w->eig_ulp = u;
    if (err > d.eig_err && err / d.eig_err > w->est)
      w->est = err / d.eig_err;
  }
  /* shape_err must bound the error of the shape factor of this double
   * tensor (reference d2/d1 from the __float128 eigenvalues) */
  if (!(d.flags & GN_TENSOR_FLAG_SHAPE_UNDEF)) {
    ref_quad mq = (eq[0] + eq[1] + eq[2]) / 3;
    double sref = (double)((eq[1] - mq) / (eq[0] - mq));
    double err = fabs(d.shape - sref) - 2 * DBL_EPSILON * fabs(sref);
    if (err > d.shape_err && err / d.shape_err > w->shape_est)
      w->shape_est = err / d.shape_err;
  }
  if (!right_handed(d.n))
    w->handed++;
  if (!(d.e[0] >= d.e[1] && d.e[1] >= d.e[2]))
    w->sorted++;
  if (!sign_convention(d.n))
    w->convention++;
  if (distinct >= 0) {
    double ref[3] = { (double)vq[distinct][0], (double)vq[distinct][1],
                      (double)vq[distinct][2] };
    double a = line_angle(d.n[distinct], ref);
    if (a > w->axis)
      w->axis = a;
    for (int i = 0; i < 3; i++)
      if (i != distinct) {
        double p = fabs(d.n[i][0] * ref[0] + d.n[i][1] * ref[1]
                        + d.n[i][2] * ref[2]);
        if (p > w->pair_perp)
          w->pair_perp = p;
      }
  }
  if (expect_flag >= 0) {
    unsigned bit
        = distinct == 0 ? GN_TENSOR_FLAG_DEGEN23 : GN_TENSOR_FLAG_DEGEN12;
    if (!!(d.flags & bit) != expect_flag)
      w->flag_bad++;
  }
}

/* Bounds asserted: the 1e-14 and 4 ulp for the analytic paths.
 * LAPACK dsyevr (MRRR) does not reach them on 3x3: measured here
 * orthogonality up to 3.5e-13 for pairs with relative gap 1e-12 and
 * eigenvalue errors up to 23 ulp of ||T||_F (dsyev reaches 7.4 ulp and
 * 1.7e-15 on the same tensors); its own bounds are asserted for it, 1e-12
 * and 32 ulp, so that a regression still shows. */
static void
report(const char *what, gn_tensor_solver s, const worst *w, int distinct)
{
  const char *sn = gn_tensor_solver_name(s);
  int lap = (s == GN_TENSOR_SOLVER_LAPACK);
  double orth_tol = lap ? 1e-12 : 1e-14, ulp_tol = lap ? 32 : 4;
  tap_ok(w->resid <= 1e-14, "%s: %s: residual max %.3g <= 1e-14 ||T||", sn,
         what, w->resid);
  tap_ok(w->orth <= orth_tol, "%s: %s: orthogonality max %.3g <= %g", sn, what,
         w->orth, orth_tol);
  tap_ok(w->eig_ulp <= ulp_tol,
         "%s: %s: eigenvalues within %.2f ulp of ||T|| (<= %g)", sn, what,
         w->eig_ulp, ulp_tol);
  tap_ok(w->est == 0,
         "%s: %s: eig_err bounds every eigenvalue error "
         "(worst ratio %.3g)",
         sn, what, w->est);
  tap_ok(w->shape_est == 0,
         "%s: %s: shape_err bounds every shape error "
         "(worst ratio %.3g)",
         sn, what, w->shape_est);
  tap_ok(w->handed == 0 && w->sorted == 0 && w->convention == 0,
         "%s: %s: sorted, right-handed, sign convention (%d %d %d bad)", sn,
         what, w->sorted, w->handed, w->convention);
  if (distinct >= 0) {
    tap_ok(w->axis <= 1e-14, "%s: %s: distinct axis within %.3g rad", sn, what,
           w->axis);
    tap_ok(w->pair_perp <= 1e-14,
           "%s: %s: pair vectors orthogonal to it (%.3g)", sn, what,
           w->pair_perp);
  }
  tap_ok(w->flag_bad == 0, "%s: %s: status GN_OK%s (%d wrong)", sn, what,
         distinct >= 0 ? ", degenerate-pair flag as expected" : "",
         w->flag_bad);
}

static void
test_random(gn_tensor_solver s)
{
  ref_rng g = { 0x9E3779B97F4A7C15ULL };
  /* general spectra in [-1, 1] */
  worst w = { 0 };
  for (int it = 0; it < 2000; it++) {
    ref_quad r[3][3], l[3];
    ref_rotation(&g, r);
    for (int i = 0; i < 3; i++)
      l[i] = 2 * ref_uniform(&g) - 1;
    double t[6];
    ref_tensor(r, l, t);
    check_one(t, s, -1, -1, &w);
  }
  report("random spectra", s, &w, -1);

  /* exact and near-degenerate pairs, relative gaps 0, 1e-15, 1e-12, 1e-8,
   * pair on top (distinct = 2) and below (distinct = 0, the axisymmetric
   * compression case d2 = d3) */
  static const double gaps[4] = { 0, 1e-15, 1e-12, 1e-8 };
  for (int gi = 0; gi < 4; gi++)
    for (int pos = 0; pos < 2; pos++) {
      worst wd = { 0 };
      for (int it = 0; it < 300; it++) {
        ref_quad r[3][3], l[3];
        ref_rotation(&g, r);
        ref_quad base = (ref_quad)(0.2 + 0.8 * ref_uniform(&g));
        ref_quad gap = (ref_quad)gaps[gi] * base;
        if (pos == 0) { /* l1 distinct, l2 ~ l3 */
          l[0] = base;
          l[1] = -base / 2;
          l[2] = -base / 2 - gap;
        } else {
          l[0] = base / 2 + gap;
          l[1] = base / 2;
          l[2] = -base;
        }
        /* add a pressure so that e != d */
        ref_quad pr = (ref_quad)(ref_uniform(&g) * 2);
        for (int i = 0; i < 3; i++)
          l[i] += pr;
        double t[6];
        ref_tensor(r, l, t);
        /* tol 1e-10: gaps <= 1e-12 are flagged, 1e-8 is not; the double
         * rounding perturbs the gap by ~1e-16, far from the tolerance */
        check_one(t, s, pos == 0 ? 0 : 2, gaps[gi] < 1e-10, &wd);
      }
      char what[96];
      snprintf(what, sizeof what, "gap %g, pair %s", gaps[gi],
               pos == 0 ? "2-3" : "1-2");
      report(what, s, &wd, pos == 0 ? 0 : 2);
    }

  /* scaling: by 2^+-997 the result must scale exactly (all internal
   * scaling is by powers of two); by 1e+-300 within the usual bounds */
  int exact = 1;
  worst ws = { 0 };
  for (int it = 0; it < 200; it++) {
    ref_quad r[3][3], l[3];
    ref_rotation(&g, r);
    for (int i = 0; i < 3; i++)
      l[i] = 2 * ref_uniform(&g) - 1;
    if (it % 2)
      l[2] = l[1]; /* degenerate half of the time */
    double t[6], tb[6], ts[6];
    ref_tensor(r, l, t);
    for (int i = 0; i < 6; i++) {
      tb[i] = ldexp(t[i], 997);
      ts[i] = ldexp(t[i], -997);
    }
    int rc;
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    gn_tensor_decomp db = run(tb, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    int rcb = rc;
    gn_tensor_decomp ds = run(ts, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    for (int i = 0; i < 3; i++) {
      exact &= rcb == GN_OK && rc == GN_OK;
      exact &= db.e[i] == ldexp(d.e[i], 997) && ds.e[i] == ldexp(d.e[i], -997);
      exact &= memcmp(db.n, d.n, sizeof d.n) == 0
               && memcmp(ds.n, d.n, sizeof d.n) == 0;
    }
    exact &= db.sdev == ldexp(d.sdev, 997) && ds.sdev == ldexp(d.sdev, -997);
    exact &= (db.flags & GN_TENSOR_FLAG_RANGE)
             && (ds.flags & GN_TENSOR_FLAG_RANGE);
    for (int sc = 0; sc < 2; sc++) {
      double tt[6];
      for (int i = 0; i < 6; i++)
        tt[i] = (double)((ref_quad)t[i]
                         * (sc ? (ref_quad)1e300 : (ref_quad)1e-300));
      check_one(tt, s, -1, -1, &ws);
    }
  }
  tap_ok(exact,
         "%s: scaling by 2^+-997: eigenvalues, vectors, sqrt(3J2) "
         "scale exactly, J2/J3 flagged out of range",
         gn_tensor_solver_name(s));
  report("scaled by 1e+-300", s, &ws, -1);
}

/* Adversarial tensors (the classes a reviewer tries first), each checked
 * by check_one against the __float128 Jacobi eigensystem of the double
 * tensor, with the same bounds as above. */
static double
pow10u(ref_rng *g, double lo, double hi)
{
  return pow(10.0, lo + (hi - lo) * ref_uniform(g));
}

static void
test_adversarial(gn_tensor_solver s)
{
  ref_rng g = { 0x5DEECE66DULL + (uint64_t)s };
  enum {
    NEARDIAG,
    NEARDIAG_TIE,
    RANGE,
    ONEZERO,
    NEGDEF,
    SUBNORMAL,
    MIXED,
    NCLS
  };
  static const char *const what[NCLS]
      = { "nearly diagonal, off-diagonals 1e-300..1e-1",
          "diag(1, 1, -1 or -2) + off-diagonals 1e-30..1e-5",
          "entries 1e-300..1e300 in one tensor",
          "one zero eigenvalue",
          "negative definite",
          "subnormal entries",
          "subnormal off-diagonals on a normal diagonal" };
  for (int c = 0; c < NCLS; c++) {
    worst w = { 0 };
    for (int it = 0; it < 300; it++) {
      double t[6];
      ref_quad r[3][3], l[3];
      switch (c) {
      case NEARDIAG:
        for (int i = 0; i < 6; i++)
          t[i] = (2 * ref_uniform(&g) - 1) * (i < 3 ? 1 : pow10u(&g, -300, -1));
        break;
      case NEARDIAG_TIE: /* the pair's vectors turn by O(1) for any size
                            of the perturbation */
        t[0] = t[1] = 1;
        t[2] = it % 2 ? -1 : -2;
        for (int i = 3; i < 6; i++)
          t[i] = (2 * ref_uniform(&g) - 1) * pow10u(&g, -30, -5);
        break;
      case RANGE:
        for (int i = 0; i < 6; i++)
          t[i] = (ref_uniform(&g) < 0.5 ? -1 : 1) * pow10u(&g, -300, 300);
        break;
      case SUBNORMAL:
        for (int i = 0; i < 6; i++)
          t[i] = (2 * ref_uniform(&g) - 1) * 4e-310;
        break;
      case MIXED:
        for (int i = 0; i < 6; i++)
          t[i] = (2 * ref_uniform(&g) - 1) * (i < 3 ? 1e-300 : 4e-310);
        break;
      default:
        ref_rotation(&g, r);
        for (int i = 0; i < 3; i++)
          l[i]
              = c == NEGDEF ? -0.01 - ref_uniform(&g) : 2 * ref_uniform(&g) - 1;
        if (c == ONEZERO)
          l[it % 3] = 0;
        ref_tensor(r, l, t);
        break;
      }
      check_one(t, s, -1, -1, &w);
    }
    report(what[c], s, &w, -1);
  }

  /* exact triple degeneracy under a random rotation: the rounded tensor
   * has a deviator of rounding size only, so all pairs are flagged, the
   * shape is undefined and every eigenvalue is the common value */
  int bad = 0;
  for (int it = 0; it < 300; it++) {
    ref_quad r[3][3], l[3];
    ref_rotation(&g, r);
    l[0] = l[1] = l[2] = 4 * ref_uniform(&g) - 2;
    double t[6];
    ref_tensor(r, l, t);
    int rc;
    gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
    double lam = (double)l[0];
    for (int i = 0; i < 3; i++)
      bad += !(fabs(d.e[i] - lam) <= 4 * tap_ulp(ref_frob(t)));
    bad += rc != GN_OK || (d.flags & 7) != 7 || d.shape != 0 || d.lode != 0
           || d.sgn != 0 || !right_handed(d.n);
  }
  tap_ok(bad == 0,
         "%s: rotated c I: e = c to 4 ulp, flags 1|2|4, shape, "
         "Lode, sign 0, right-handed (%d bad)",
         gn_tensor_solver_name(s), bad);
}

/* Tensors of known Lode angle: eigenvalues pr + 2 p cos(theta - 2 pi k/3),
 * k = 0, 1, 2 (long double cosine), randomly rotated, rounded once.  The
 * reference is theta itself, including the ends 0 and 60 degrees where the
 * arccos form of the other test is ill-conditioned.  Bound: the angle
 * atan2(d2 - d3, sqrt3 d1) moves by at most (2 + sqrt3)/(2 sqrt3 p) < 1.1/p
 * radians per unit of eigenvalue error, and the eigenvalues are within
 * ulp_tol ulp(||T||) (this test's bound above) plus the rounding of the
 * tensor (< 2 ulp(||T||), Weyl). */
static void
test_lode_known(gn_tensor_solver s)
{
  static const double angles[]
      = { 0, 1e-9, 1e-5, 0.5, 15, 30, 45, 59.5, 60 - 1e-5, 60 - 1e-9, 60 };
  const double ulp_tol = s == GN_TENSOR_SOLVER_LAPACK ? 32 : 4;
  ref_rng g = { 0xC0FFEEULL + (uint64_t)s };
  double worst_ratio = 0, worst_deg = 0;
  for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++)
    for (int it = 0; it < 100; it++) {
      long double th = angles[a] / 180.0L * 3.141592653589793238462643L;
      long double p = 0.2L + 0.8L * ref_uniform(&g);
      long double pr = 2.0L * ref_uniform(&g) - 1.0L;
      ref_quad r[3][3], l[3];
      for (int k = 0; k < 3; k++)
        l[k] = (ref_quad)(pr + 2 * p * cosl(th - k * 2.094395102393195492L));
      ref_rotation(&g, r);
      double t[6];
      ref_tensor(r, l, t);
      int rc;
      gn_tensor_decomp d = run(t, s, GN_TENSOR_MODE_UNIAXIAL, &rc);
      double bound
          = 1.1 / (double)p * (ulp_tol + 2) * tap_ulp(ref_frob(t)) * DEG;
      double e = fabs(d.lode - angles[a]);
      if (rc != GN_OK)
        e = INFINITY;
      if (e / bound > worst_ratio) {
        worst_ratio = e / bound;
        worst_deg = e;
      }
    }
  tap_ok(worst_ratio <= 1,
         "%s: known Lode angles 0..60 (ends included) "
         "within the derived bound (worst %.3g deg, %.3g "
         "of the bound)",
         gn_tensor_solver_name(s), worst_deg, worst_ratio);
}

static void
test_lode(void)
{
  ref_rng g = { 12345 };
  double worst_deg = 0;
  for (int it = 0; it < 500; it++) {
    ref_quad r[3][3], l[3];
    ref_rotation(&g, r);
    for (int i = 0; i < 3; i++)
      l[i] = 2 * ref_uniform(&g) - 1;
    double t[6];
    ref_tensor(r, l, t);
    gn_tensor_decomp d;
    gn_tensor_decompose(t, NULL, &d);
    ref_quad eq[3], vq[3][3];
    ref_jacobi_q(t, eq, vq);
    ref_quad m = (eq[0] + eq[1] + eq[2]) / 3;
    double d1 = (double)(eq[0] - m), d2 = (double)(eq[1] - m),
           d3 = (double)(eq[2] - m);
    double j2 = (d1 * d1 + d2 * d2 + d3 * d3) / 2, j3 = d1 * d2 * d3;
    double c3 = 1.5 * sqrt(3.0) * j3 / pow(j2, 1.5);
    if (c3 > 1)
      c3 = 1;
    if (c3 < -1)
      c3 = -1;
    double ref = acos(c3) / 3 * DEG;
    /* arccos loses digits near +-1: skip those from the comparison */
    if (fabs(c3) < 0.999) {
      double e = fabs(d.lode - ref);
      if (e > worst_deg)
        worst_deg = e;
    }
  }
  tap_ok(worst_deg <= 1e-9,
         "Lode angle = arccos((3 sqrt3/2) J3/J2^1.5)/3 within %.3g deg",
         worst_deg);
}

static void
test_fallback_and_eigen(void)
{
  double t[6] = { 1.5, -0.3, 0.7, 0.2, -0.4, 0.9 };
  gn_tensor_opts o;
  gn_tensor_opts_init(&o);
  o.check_tol = 1e-300; /* nothing passes: auto must fall back */
  gn_tensor_decomp a, l;
  int rc = gn_tensor_decompose(t, &o, &a);
  o.solver = GN_TENSOR_SOLVER_LAPACK;
  gn_tensor_decompose(t, &o, &l);
  tap_ok(rc == GN_OK && (a.flags & GN_TENSOR_FLAG_FALLBACK)
             && memcmp(a.e, l.e, sizeof a.e) == 0
             && memcmp(a.n, l.n, sizeof a.n) == 0,
         "auto with an impossible check falls back to LAPACK (flag 8, same "
         "result)");
  gn_tensor_opts_init(&o);
  gn_tensor_decompose(t, &o, &a);
  tap_ok(!(a.flags & GN_TENSOR_FLAG_FALLBACK), "auto with the default check "
                                               "takes the analytic path here");
  double e[3], n[3][3];
  unsigned fl;
  for (int k = 0; k < 3; k++) {
    o.solver = solvers[k];
    gn_tensor_decompose(t, &o, &a);
    rc = gn_tensor_eigen(t, solvers[k], 0, e, n, &fl);
    tap_ok(rc == GN_OK && memcmp(e, a.e, sizeof e) == 0
               && memcmp(n, a.n, sizeof n) == 0,
           "gn_tensor_eigen(%s) = gn_tensor_decompose's e, n",
           gn_tensor_solver_name(solvers[k]));
  }
  double bad[6] = { NAN, 0, 0, 0, 0, 0 };
  tap_ok(gn_tensor_eigen(bad, GN_TENSOR_SOLVER_AUTO, 0, e, n, &fl) == GN_EDOM,
         "gn_tensor_eigen: NaN -> GN_EDOM");
}

static void
test_helpers(void)
{
  /* invariants of [[1,2,3],[2,4,5],[3,5,6]]: I1 = 11, I2 = (4-4)+(6-9)+(24-25)
   * = -4, I3 = det = -1; deviator J2 from the closed form
   * J2 = (I1^2 - 3 I2)/3 = (121 + 12)/3 = 133/3,
   * J3 = (2 I1^3 - 9 I1 I2 + 27 I3)/27 = (2662 + 396 - 27)/27 = 3031/27 */
  double t[6] = { 1, 4, 6, 2, 3, 5 };
  gn_tensor_inv inv;
  int rc = gn_tensor_invariants(t, &inv);
  tap_ok(rc == GN_OK, "invariants ok");
  tap_near(inv.i1, 11, 2 * DBL_EPSILON, 0, "I1 = 11");
  tap_near(inv.i2, -4, 8 * DBL_EPSILON, 0, "I2 = -4");
  tap_near(inv.i3, -1, 64 * DBL_EPSILON, 0, "I3 = -1");
  tap_near(inv.j2, 133.0 / 3, 8 * DBL_EPSILON, 0, "J2 = 133/3");
  tap_near(inv.j3, 3031.0 / 27, 64 * DBL_EPSILON, 0, "J3 = 3031/27");
  gn_tensor_decomp d;
  gn_tensor_decompose(t, NULL, &d);
  tap_near(d.j2, 133.0 / 3, 8 * DBL_EPSILON, 0, "decompose J2 = 133/3");
  tap_near(d.j3, 3031.0 / 27, 1e-13, 0, "decompose J3 = 3031/27");
  double big[6] = { 1e300, 1e300, 0, 0, 0, 0 };
  tap_ok(gn_tensor_invariants(big, &inv) == GN_ERANGE && isinf(inv.i2)
             && inv.i1 == 2e300,
         "invariants of 1e300 entries: I2 overflows -> GN_ERANGE");

  double t9[9] = { 1, 2, 3, 4, 5, 6, 7, 8, 9 }, s6[6], w[3];
  gn_tensor_sym_from9(t9, s6);
  tap_ok(s6[0] == 1 && s6[1] == 5 && s6[2] == 9 && s6[3] == 3 && s6[4] == 5
             && s6[5] == 7,
         "sym_from9: (T + T^T)/2");
  gn_tensor_skew_from9(t9, w);
  tap_ok(w[0] == -1 && w[1] == -2 && w[2] == -1, "skew_from9: (T - T^T)/2");
  /* ||skew||_F^2 = 2 (1 + 4 + 1) = 12, ||T||_F^2 = 285 */
  tap_near(gn_tensor_asymmetry(t9), sqrt(12.0 / 285), 4 * DBL_EPSILON, 0,
           "asymmetry = sqrt(12/285)");
  double z9[9] = { 0 };
  tap_ok(gn_tensor_asymmetry(z9) == 0, "asymmetry of zero = 0");
  double b9[9];
  gn_tensor_to9(s6, b9);
  tap_ok(gn_tensor_asymmetry(b9) == 0 && b9[1] == 3 && b9[3] == 3 && b9[5] == 7
             && b9[7] == 7,
         "to9 gives a symmetric full tensor");
  double dev[6];
  double tv = gn_tensor_deviator(t, dev);
  tap_ok(fabs(tv - 11.0 / 3) <= 4e-16 * 4 && dev[3] == 2
             && fabs(dev[0] + dev[1] + dev[2]) <= 4 * DBL_EPSILON * 6,
         "deviator: traceless, off-diagonals kept");
  gn_tensor_solver sv;
  gn_tensor_mode md;
  tap_ok(gn_tensor_solver_parse("lapack", &sv) == GN_OK
             && sv == GN_TENSOR_SOLVER_LAPACK
             && gn_tensor_solver_parse("fast", &sv) == GN_EINVAL
             && gn_tensor_mode_parse("general", &md) == GN_OK
             && md == GN_TENSOR_MODE_GENERAL
             && gn_tensor_mode_parse("x", &md) == GN_EINVAL,
         "solver and mode names parse");
}

/* The angles of an equal pair (gn_tensor.h): 90 when the distinct vector
 * lies along the axis, NaN when not defined.  References: the geometry of
 * the diagonal tensors and of a rotated uniaxial one (exact by hand). */
static void
test_pair_angles(gn_tensor_solver solver)
{
  const char *sn = gn_tensor_solver_name(solver);
  gn_tensor_opts o;
  gn_tensor_opts_init(&o);
  o.solver = solver;
  gn_tensor_decomp d;
  /* uniaxial along z: distinct e = 2 along z, pair in the xy plane */
  const double uni[6] = { 1, 1, 2, 0, 0, 0 };
  gn_tensor_decompose(uni, &o, &d);
  tap_ok((d.flags & GN_TENSOR_FLAG_DEGEN23) && d.theta[0] == 0.0
             && d.theta[1] == 90.0 && d.theta[2] == 90.0,
         "%s: diag(1,1,2), axis z: theta = 0, 90, 90 with the pair flagged "
         "(got %g %g %g, flags %u)",
         sn, d.theta[0], d.theta[1], d.theta[2], d.flags);
  /* the same with the axis along x: the pair plane holds x, no value */
  o.axis[0] = 1;
  o.axis[2] = 0;
  gn_tensor_decompose(uni, &o, &d);
  tap_ok(d.theta[0] == 90.0 && isnan(d.theta[1]) && isnan(d.theta[2]),
         "%s: diag(1,1,2), axis x: theta = 90, nan, nan (got %g %g %g)", sn,
         d.theta[0], d.theta[1], d.theta[2]);
  /* extension along z: distinct e = 1 is e3, the pair is e1 = e2 */
  o.axis[0] = 0;
  o.axis[2] = 1;
  const double ext[6] = { 2, 2, 1, 0, 0, 0 };
  gn_tensor_decompose(ext, &o, &d);
  tap_ok((d.flags & GN_TENSOR_FLAG_DEGEN12) && d.theta[0] == 90.0
             && d.theta[1] == 90.0 && d.theta[2] == 0.0,
         "%s: diag(2,2,1), axis z: theta = 90, 90, 0 (got %g %g %g)", sn,
         d.theta[0], d.theta[1], d.theta[2]);
  /* the axis 45 degrees off the distinct vector: not defined */
  o.axis[1] = o.axis[2] = sqrt(0.5);
  gn_tensor_decompose(uni, &o, &d);
  tap_near(d.theta[0], 45.0, 1e-13, 0,
           "diag(1,1,2), axis (0,1,1)/sqrt2: theta1 = 45");
  tap_ok(isnan(d.theta[1]) && isnan(d.theta[2]),
         "%s: ... and the pair's angles nan", sn);
  /* all equal: nothing defined */
  o.axis[1] = 0;
  o.axis[2] = 1;
  const double iso[6] = { 3, 3, 3, 0, 0, 0 };
  gn_tensor_decompose(iso, &o, &d);
  tap_ok(isnan(d.theta[0]) && isnan(d.theta[1]) && isnan(d.theta[2]),
         "%s: 3 I: all three angles nan", sn);
  /* distinct, nothing flagged: the angles of the vectors themselves */
  const double gen[6] = { 3, 2, 1, 0, 0, 0 };
  gn_tensor_decompose(gen, &o, &d);
  tap_ok(d.flags == 0 && d.theta[0] == 90.0 && d.theta[1] == 90.0
             && d.theta[2] == 0.0,
         "%s: diag(3,2,1): 90, 90, 0, no flag", sn);
}

int
main(void)
{
  (void)tap_skip;
  (void)tap_ulps;
  tap_diag("reference precision: %s", REF_QUAD_NAME);
  for (int k = 0; k < 3; k++) {
    test_closed_forms(solvers[k]);
    test_special(solvers[k]);
    test_random(solvers[k]);
    test_adversarial(solvers[k]);
    test_lode_known(solvers[k]);
    test_pair_angles(solvers[k]);
  }
  test_lode();
  test_fallback_and_eigen();
  test_helpers();
  return tap_done();
}
