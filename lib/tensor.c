/* tensor.c -- symmetric 3x3 tensor decomposition (see gn_tensor.h). */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <lapacke.h>

#include <granum/gn_tensor.h>
#include "core/util_impl.h"
#include "core/enum_impl.h"

#define EPS DBL_EPSILON
#define RAD2DEG (180.0 / 3.14159265358979323846)
#define TWO_PI_3 2.09439510239319549230842892218633 /* 2 pi / 3 */
#define SQRT3 1.73205080756887729352744634150587

void
gn_tensor_opts_init(gn_tensor_opts *o)
{
  o->solver = GN_TENSOR_SOLVER_AUTO;
  o->mode = GN_TENSOR_MODE_UNIAXIAL;
  o->axis[0] = 0.0;
  o->axis[1] = 0.0;
  o->axis[2] = 1.0;
  o->tol = 1e-10;
  o->check_tol = 32 * EPS;
}

/* ------------------------------------------------------------ small helpers */

static double
max_abs6(const double t[6])
{
  double m = 0.0;
  for (int i = 0; i < 6; i++)
    if (fabs(t[i]) > m)
      m = fabs(t[i]);
  return m;
}

/* The exponent k of the power of two 2^k > m (m > 0, finite): m 2^-k is in
 * [0.5, 1).  From the bits for normal numbers (frexp is a library call). */
static int
scale_exp(double m)
{
  uint64_t b;
  memcpy(&b, &m, sizeof b);
  int ex = (int)((b >> 52) & 0x7ff);
  if (ex == 0) { /* subnormal */
    int k;
    frexp(m, &k);
    return k;
  }
  return ex - 1022;
}

/* x 2^k with the semantics of ldexp (exact unless the result is subnormal
 * or overflows), by one multiplication when 2^k is a normal double. */
static inline double
scale2(double x, int k)
{
  if (k >= -1022 && k <= 1023) {
    uint64_t b = (uint64_t)(k + 1023) << 52;
    double p;
    memcpy(&p, &b, sizeof p);
    return x * p;
  }
  return ldexp(x, k);
}

/* y = C x for C in 6 components. */
static void
matvec(const double c[6], const double x[3], double y[3])
{
  y[0] = c[0] * x[0] + c[3] * x[1] + c[4] * x[2];
  y[1] = c[3] * x[0] + c[1] * x[1] + c[5] * x[2];
  y[2] = c[4] * x[0] + c[5] * x[1] + c[2] * x[2];
}

/* ||C||_F of a symmetric tensor with entries of order 1. */
static double
frob6(const double c[6])
{
  return sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]
              + 2.0 * (c[3] * c[3] + c[4] * c[4] + c[5] * c[5]));
}

static void
identity(double n[3][3])
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      n[i][j] = (i == j);
}

/* The permutation p that sorts key descending, stable (insertion sort of
 * three indices): key[p[0]] >= key[p[1]] >= key[p[2]]. */
static void
order_desc3(const double key[3], int p[3])
{
  p[0] = 0;
  p[1] = 1;
  p[2] = 2;
  for (int i = 1; i < 3; i++)
    for (int j = i; j > 0 && key[p[j]] > key[p[j - 1]]; j--) {
      int tmp = p[j];
      p[j] = p[j - 1];
      p[j - 1] = tmp;
    }
}

/* Sort eigenpairs descending (stable), then the sign convention: the
 * largest component of n[0] and n[1] positive (first on ties), n[2] such
 * that det(n0, n1, n2) = +1. */
static void
sort_and_orient(double dl[3], double n[3][3])
{
  int p[3];
  order_desc3(dl, p);
  double sd[3], sn[3][3];
  for (int i = 0; i < 3; i++) {
    sd[i] = dl[p[i]];
    memcpy(sn[i], n[p[i]], sizeof sn[i]);
  }
  for (int i = 0; i < 2; i++) {
    int k = 0;
    for (int j = 1; j < 3; j++)
      if (fabs(sn[i][j]) > fabs(sn[i][k]))
        k = j;
    if (sn[i][k] < 0)
      for (int j = 0; j < 3; j++)
        sn[i][j] = -sn[i][j];
  }
  double c[3];
  gn_cross3(sn[0], sn[1], c);
  if (gn_dot3(c, sn[2]) < 0)
    for (int j = 0; j < 3; j++)
      sn[2][j] = -sn[2][j];
  memcpy(dl, sd, sizeof sd);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      n[i][j] = sn[i][j] + 0.0; /* no -0 in the output */
}

/* ------------------------------------------------------- analytic solver */

/* Eigen-decomposition of a symmetric C of order 1 (max |c| in [0.5, 1)):
 * dl[i], n[i] unsorted.  Returns 0, or -1 when the construction broke down
 * (cannot happen for finite input of order 1; kept as a guard). */
static int
solve_analytic(const double c[6], double dl[3], double n[3][3])
{
  /* shift by the mean: C is a deviator up to rounding, but be exact */
  double q = (c[0] + c[1] + c[2]) / 3.0;
  double b[6] = { c[0] - q, c[1] - q, c[2] - q, c[3], c[4], c[5] };
  double j2 = 0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) + b[3] * b[3]
              + b[4] * b[4] + b[5] * b[5];
  if (j2 == 0.0) { /* C = q I */
    dl[0] = dl[1] = dl[2] = q;
    identity(n);
    return 0;
  }
  /* Trigonometric form: eigenvalues of B are 2 p cos(phi + 2 pi k / 3),
   * p = sqrt(J2/3), cos(3 phi) = J3 / (2 p^3).  Only the isolated eigenvalue
   * is taken from it (largest when cos 3phi >= 0, smallest otherwise):
   * d(iso)/d(cos 3phi) stays bounded there, so it is accurate to a few eps
   * even when the other two nearly coincide (where their own trigonometric
   * values lose half the digits). */
  double p = sqrt(j2 / 3.0);
  double det = b[0] * (b[1] * b[2] - b[5] * b[5])
               - b[3] * (b[3] * b[2] - b[5] * b[4])
               + b[4] * (b[3] * b[5] - b[1] * b[4]);
  double r = det / (2.0 * p * p * p);
  if (r > 1.0)
    r = 1.0;
  if (r < -1.0)
    r = -1.0;
  double phi = acos(r) / 3.0;
  double iso = (r >= 0) ? 2.0 * p * cos(phi) : 2.0 * p * cos(phi + TWO_PI_3);

  /* Its eigenvector: the largest cross product of two rows of B - iso I
   * (the rows span the plane orthogonal to it; its gap to the others is at
   * least sqrt(3) p, so the cross product is well conditioned). */
  double r0[3] = { b[0] - iso, b[3], b[4] };
  double r1[3] = { b[3], b[1] - iso, b[5] };
  double r2[3] = { b[4], b[5], b[2] - iso };
  double x[3][3];
  gn_cross3(r0, r1, x[0]);
  gn_cross3(r0, r2, x[1]);
  gn_cross3(r1, r2, x[2]);
  int best = 0;
  double nb = gn_dot3(x[0], x[0]);
  for (int i = 1; i < 3; i++) {
    double ni = gn_dot3(x[i], x[i]);
    if (ni > nb) {
      nb = ni;
      best = i;
    }
  }
  if (!(nb > 0.0) || !isfinite(nb))
    return -1;
  double v[3], inv = 1.0 / sqrt(nb);
  for (int i = 0; i < 3; i++)
    v[i] = x[best][i] * inv;

  /* An orthonormal basis u, w of the plane orthogonal to v: u from the
   * coordinate axis with the smallest |v_k| (cyclic successor of the largest
   * component on ties, so that v = x gives u = y, w = z). */
  int jm = 0;
  for (int i = 1; i < 3; i++)
    if (fabs(v[i]) > fabs(v[jm]))
      jm = i;
  int k1 = (jm + 1) % 3, k2 = (jm + 2) % 3;
  int k = fabs(v[k1]) <= fabs(v[k2]) ? k1 : k2;
  double u[3] = { -v[k] * v[0], -v[k] * v[1], -v[k] * v[2] };
  u[k] += 1.0;
  inv = 1.0 / sqrt(gn_dot3(u, u));
  for (int i = 0; i < 3; i++)
    u[i] *= inv;
  double w[3];
  gn_cross3(v, u, w);

  /* B restricted to span(u, w), and one exact Jacobi rotation (Golub & Van
   * Loan, symmetric Schur decomposition): stable for any gap, no rotation
   * when the pair is exactly degenerate in this basis. */
  double bv[3], bu[3], bw[3];
  matvec(b, v, bv);
  matvec(b, u, bu);
  matvec(b, w, bw);
  double a11 = gn_dot3(u, bu), a12 = gn_dot3(u, bw), a22 = gn_dot3(w, bw);
  double cs = 1.0, sn = 0.0, t = 0.0;
  if (a12 != 0.0) {
    double tau = (a22 - a11) / (2.0 * a12);
    double at = fabs(tau);
    t = (at > 1e150) ? 0.5 / at : 1.0 / (at + sqrt(1.0 + tau * tau));
    if (tau < 0)
      t = -t;
    cs = 1.0 / sqrt(1.0 + t * t);
    sn = t * cs;
  }
  dl[0] = q + gn_dot3(v, bv); /* Rayleigh quotient of the isolated pair */
  dl[1] = q + (a11 - t * a12);
  dl[2] = q + (a22 + t * a12);
  for (int i = 0; i < 3; i++) {
    n[0][i] = v[i];
    n[1][i] = cs * u[i] - sn * w[i];
    n[2][i] = sn * u[i] + cs * w[i];
  }
  return 0;
}

/* --------------------------------------------------------- LAPACK solver */

static int
solve_lapack(const double c[6], double dl[3], double n[3][3])
{
  /* column-major, upper triangle used */
  double a[9] = { c[0], c[3], c[4], c[3], c[1], c[5], c[4], c[5], c[2] };
  double w[3], z[9], work[256];
  lapack_int iwork[64], isuppz[6], m = 0;
  lapack_int info = LAPACKE_dsyevr_work(LAPACK_COL_MAJOR, 'V', 'A', 'U', 3, a,
                                        3, 0.0, 0.0, 0, 0, DBL_MIN, &m, w, z, 3,
                                        isuppz, work, 256, iwork, 64);
  if (info != 0 || m != 3)
    return -1;
  for (int i = 0; i < 3; i++) {
    dl[i] = w[i];
    for (int j = 0; j < 3; j++)
      n[i][j] = z[3 * i + j];
  }
  return 0;
}

/* max_i ||C n_i - dl_i n_i||_2 and max_ij |n_i.n_j - delta_ij|. */
static void
check_pairs(const double c[6], const double dl[3], double n[3][3],
            double *resid, double *orth)
{
  double rmax = 0.0, omax = 0.0;
  for (int i = 0; i < 3; i++) {
    double y[3];
    matvec(c, n[i], y);
    for (int j = 0; j < 3; j++)
      y[j] -= dl[i] * n[i][j];
    double r = sqrt(gn_dot3(y, y));
    if (!(r <= rmax)) /* NaN propagates */
      rmax = r;
    for (int j = i; j < 3; j++) {
      double o = fabs(gn_dot3(n[i], n[j]) - (i == j));
      if (!(o <= omax))
        omax = o;
    }
  }
  *resid = rmax;
  *orth = omax;
}

/* ------------------------------------------------------------ the core */

/* What the scaled solve leaves behind: T = 2^k (qa I + 2^j C). */
typedef struct {
  int k, j;
  double qa;     /* tr(A)/3, A = T 2^-k */
  double nfa;    /* ||A||_F */
  double c[6];   /* scaled deviator, max |c| in [0.5, 1), or 0 */
  int isotropic; /* deviator exactly zero (C = 0) */
  double dl[3];  /* eigenvalues of C, descending */
  double n[3][3];
  double resid_c; /* max residual of (C, dl, n), absolute */
  double orth;
  unsigned flags;  /* GN_TENSOR_FLAG_FALLBACK */
  int diagonal;    /* T was diagonal: e exact in ediag */
  double ediag[3]; /* the diagonal of T, sorted like dl */
} core;

static int
finite6(const double t[6])
{
  for (int i = 0; i < 6; i++)
    if (!isfinite(t[i]))
      return 0;
  return 1;
}

/* The core of an isotropic T (C = 0: every direction an eigenvector). */
static int
zero_deviator(core *s)
{
  s->j = 0;
  memset(s->c, 0, sizeof s->c);
  s->isotropic = 1;
  s->dl[0] = s->dl[1] = s->dl[2] = 0.0;
  identity(s->n);
  return GN_OK;
}

static int
eigen_core(const double t[6], gn_tensor_solver solver, double check_tol,
           int want_check, core *s)
{
  s->flags = 0;
  s->resid_c = 0.0;
  s->orth = 0.0;
  s->diagonal = 0;
  double m = max_abs6(t);
  if (m == 0.0) {
    s->k = 0;
    s->qa = 0.0;
    s->nfa = 0.0;
    return zero_deviator(s);
  }
  s->k = scale_exp(m);
  double a[6];
  for (int i = 0; i < 6; i++)
    a[i] = scale2(t[i], -s->k);
  s->nfa = frob6(a);
  s->qa = (a[0] + a[1] + a[2]) / 3.0;
  double b[6] = { a[0] - s->qa, a[1] - s->qa, a[2] - s->qa, a[3], a[4], a[5] };
  double mb = max_abs6(b);
  if (mb == 0.0)
    return zero_deviator(s);
  s->isotropic = 0;
  s->j = scale_exp(mb);
  for (int i = 0; i < 6; i++)
    s->c[i] = scale2(b[i], -s->j);

  /* A diagonal T (common for coaxial element tests): the eigenvalues are
   * its entries, exactly; the analytic paths take them as they are. */
  if (solver != GN_TENSOR_SOLVER_LAPACK && t[3] == 0.0 && t[4] == 0.0
      && t[5] == 0.0) {
    double dd[3] = { s->c[0], s->c[1], s->c[2] }, ee[3] = { t[0], t[1], t[2] };
    int p[3];
    order_desc3(ee, p); /* stable, descending: as sort_and_orient */
    for (int i = 0; i < 3; i++) {
      s->dl[i] = dd[p[i]];
      s->ediag[i] = ee[p[i]];
      for (int q = 0; q < 3; q++)
        s->n[i][q] = (p[i] == q);
    }
    s->diagonal = 1;
    sort_and_orient(s->dl, s->n); /* no-op on the order; fixes handedness */
    return GN_OK;
  }

  int rc = -1;
  if (solver != GN_TENSOR_SOLVER_LAPACK)
    rc = solve_analytic(s->c, s->dl, s->n);
  if (solver == GN_TENSOR_SOLVER_ANALYTIC) {
    if (rc != 0)
      return GN_ESOLVER;
    if (want_check)
      check_pairs(s->c, s->dl, s->n, &s->resid_c, &s->orth);
  } else if (solver == GN_TENSOR_SOLVER_AUTO) {
    int ok = (rc == 0);
    if (ok) {
      check_pairs(s->c, s->dl, s->n, &s->resid_c, &s->orth);
      double lim = check_tol > 0 ? check_tol : 32 * EPS;
      ok = s->resid_c <= lim * frob6(s->c) && s->orth <= lim;
    }
    if (!ok) {
      if (solve_lapack(s->c, s->dl, s->n) != 0)
        return GN_ESOLVER;
      s->flags |= GN_TENSOR_FLAG_FALLBACK;
      if (want_check)
        check_pairs(s->c, s->dl, s->n, &s->resid_c, &s->orth);
    }
  } else {
    if (solve_lapack(s->c, s->dl, s->n) != 0)
      return GN_ESOLVER;
    if (want_check)
      check_pairs(s->c, s->dl, s->n, &s->resid_c, &s->orth);
  }
  sort_and_orient(s->dl, s->n);
  return GN_OK;
}

static int
valid_solver(gn_tensor_solver v)
{
  return v == GN_TENSOR_SOLVER_AUTO || v == GN_TENSOR_SOLVER_ANALYTIC
         || v == GN_TENSOR_SOLVER_LAPACK;
}

int
gn_tensor_eigen(const double t[6], gn_tensor_solver solver, double check_tol,
                double e[3], double n[3][3], unsigned *flags)
{
  if (flags)
    *flags = 0;
  if (!finite6(t)) {
    for (int i = 0; i < 3; i++) {
      e[i] = NAN;
      for (int j = 0; j < 3; j++)
        n[i][j] = NAN;
    }
    return GN_EDOM;
  }
  if (!valid_solver(solver))
    return GN_EINVAL;
  core s;
  int rc = eigen_core(t, solver, check_tol, 0, &s);
  if (rc != GN_OK)
    return rc;
  int bad = 0;
  for (int i = 0; i < 3; i++) {
    e[i] = s.diagonal ? s.ediag[i] : scale2(s.qa + scale2(s.dl[i], s.j), s.k);
    bad |= !isfinite(e[i]);
    memcpy(n[i], s.n[i], sizeof n[i]);
  }
  if (flags)
    *flags = s.flags;
  return bad ? GN_ERANGE : GN_OK;
}

static void
fill_nan(gn_tensor_decomp *d)
{
  double nan = NAN;
  d->norm = d->tv = d->j2 = d->j3 = d->sdev = d->qdev = d->devstar = nan;
  d->shape = d->shape_err = d->lode = d->eig_err = d->resid = d->orth = nan;
  for (int i = 0; i < 6; i++)
    d->dev[i] = nan;
  for (int i = 0; i < 3; i++) {
    d->e[i] = d->d[i] = d->theta[i] = nan;
    for (int j = 0; j < 3; j++)
      d->n[i][j] = nan;
  }
  d->sgn = 0;
  d->axial = 0;
  d->flags = 0;
}

/* x scaled by 2^e, flagging results that overflow or lose all precision */
static double
scaled(double x, int e, unsigned *flags)
{
  double y = scale2(x, e);
  if (x != 0.0 && (isinf(y) || fabs(y) < DBL_MIN))
    *flags |= GN_TENSOR_FLAG_RANGE;
  return y;
}

static int
sign_tol(double x, double thr)
{
  if (fabs(x) <= thr)
    return 0;
  return x > 0 ? 1 : -1;
}

/* The eigenvectors of a flagged pair are any orthonormal pair of their
 * plane, so the angles of the solver's pick mean nothing.  They have one
 * value only when the plane is normal to the axis (the distinct vector
 * along the axis, the axisymmetric state of a uniaxial test): 90 degrees.
 * Otherwise they are NaN, and all three are NaN when all eigenvalues are
 * equal.  "Along the axis": within 1e-8 rad, far below any angle a DEM
 * fabric or stress resolves, far above the rounding of the vectors. */
static void
pair_angles(gn_tensor_decomp *d, unsigned flags)
{
  const double along = 1e-8 * RAD2DEG;
  unsigned f = flags & (GN_TENSOR_FLAG_DEGEN12 | GN_TENSOR_FLAG_DEGEN23);
  if (f == (GN_TENSOR_FLAG_DEGEN12 | GN_TENSOR_FLAG_DEGEN23)) {
    d->theta[0] = d->theta[1] = d->theta[2] = NAN;
    return;
  }
  if (!f)
    return;
  int distinct = (f == GN_TENSOR_FLAG_DEGEN12) ? 2 : 0;
  double v = d->theta[distinct] <= along ? 90.0 : NAN;
  for (int i = 0; i < 3; i++)
    if (i != distinct)
      d->theta[i] = v;
}

int
gn_tensor_decompose(const double t[6], const gn_tensor_opts *o,
                    gn_tensor_decomp *d)
{
  gn_tensor_opts def;
  if (!o) {
    gn_tensor_opts_init(&def);
    o = &def;
  }
  if (!finite6(t)) {
    fill_nan(d);
    return GN_EDOM;
  }
  double an = sqrt(gn_dot3(o->axis, o->axis));
  if (!valid_solver(o->solver) || !(o->tol > 0) || !(o->check_tol > 0)
      || !(fabs(an - 1.0) <= 1e-12)
      || (o->mode != GN_TENSOR_MODE_UNIAXIAL
          && o->mode != GN_TENSOR_MODE_DEVIATORIC
          && o->mode != GN_TENSOR_MODE_GENERAL)) {
    fill_nan(d);
    return GN_EINVAL;
  }
  core s;
  int rc = eigen_core(t, o->solver, o->check_tol, 1, &s);
  if (rc != GN_OK) {
    fill_nan(d);
    return rc;
  }
  unsigned flags = s.flags;
  int kj = s.k + s.j;
  d->norm = scaled(s.nfa, s.k, &flags);
  d->tv = scale2(s.qa, s.k);
  for (int i = 0; i < 6; i++)
    d->dev[i] = scale2(s.c[i], kj);
  for (int i = 0; i < 3; i++) {
    d->e[i]
        = s.diagonal ? s.ediag[i] : scale2(s.qa + scale2(s.dl[i], s.j), s.k);
    d->d[i] = scale2(s.dl[i], kj);
    memcpy(d->n[i], s.n[i], sizeof d->n[i]);
  }
  for (int i = 0; i < 3; i++)
    if (!isfinite(d->e[i])) {
      fill_nan(d);
      return GN_ERANGE;
    }

  /* invariants of the scaled deviator C, then scaled back */
  const double *c = s.c;
  double j2c = 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) + c[3] * c[3]
               + c[4] * c[4] + c[5] * c[5];
  double j3c = s.dl[0] * s.dl[1] * s.dl[2];
  d->j2 = scaled(j2c, 2 * kj, &flags);
  d->j3 = scaled(j3c, 3 * kj, &flags);
  d->sdev = scale2(sqrt(3.0 * j2c), kj);

  /* Tolerances, in units of C: tol ||T||_F = tol ||A||_F 2^k, and C = B 2^-j
   * (2^-j may overflow to inf for a deviator at the underflow threshold: then
   * everything counts as degenerate, which is right). */
  double thr = s.isotropic ? INFINITY : scale2(o->tol * s.nfa, -s.j);
  if (s.dl[0] - s.dl[1] <= thr)
    flags |= GN_TENSOR_FLAG_DEGEN12;
  if (s.dl[1] - s.dl[2] <= thr)
    flags |= GN_TENSOR_FLAG_DEGEN23;

  /* error estimate of each eigenvalue: the residual bound (a symmetric
   * matrix has an eigenvalue within ||C n - l n|| of l for unit n) plus a
   * few eps of ||T|| for forming, shifting and scaling the deviator, plus
   * DBL_TRUE_MIN for the rounding of a result that is subnormal (a tensor
   * of subnormal entries has eigenvalues only to the nearest 2^-1074) */
  double err_c = s.resid_c + scale2(4 * EPS * s.nfa, -s.j);
  d->eig_err
      = scale2(4 * EPS * s.nfa + scale2(s.resid_c, s.j), s.k) + DBL_TRUE_MIN;
  d->resid = s.nfa > 0 ? scale2(s.resid_c, s.j) / s.nfa : 0.0;
  d->orth = s.orth;

  if (s.isotropic || s.dl[0] <= thr) {
    flags |= GN_TENSOR_FLAG_SHAPE_UNDEF;
    d->shape = 0.0;
    d->shape_err = 0.0;
    d->lode = 0.0;
  } else {
    d->shape = s.dl[1] / s.dl[0];
    d->shape_err
        = err_c * (1.0 + fabs(d->shape)) / s.dl[0] + EPS * fabs(d->shape);
    /* atan2(d2 - d3, sqrt3 d1) keeps full relative accuracy near 0 (and
     * 60 by the clamp); in the middle third the same angle as
     * 30 + atan2(sqrt3 d2, d1 - d3) (tan(theta - 30) = sqrt3 d2/(d1 - d3))
     * is exactly 30 for pure shear d2 = 0, where the first form gives
     * 30.000000000000004 from the rounding of sqrt3 */
    d->lode = atan2(s.dl[1] - s.dl[2], SQRT3 * s.dl[0]) * RAD2DEG;
    if (d->lode > 20.0 && d->lode < 40.0)
      d->lode = 30.0 + atan2(SQRT3 * s.dl[1], s.dl[0] - s.dl[2]) * RAD2DEG;
    d->lode = fmin(fmax(d->lode, 0.0), 60.0); /* rounding of RAD2DEG */
  }

  /* angles to the axis and the axial eigenvector */
  const double *ax = o->axis;
  int axial = 0;
  double best = -1.0;
  for (int i = 0; i < 3; i++) {
    double cr[3];
    gn_cross3(d->n[i], ax, cr);
    double ca = fabs(gn_dot3(d->n[i], ax));
    d->theta[i] = fmin(atan2(sqrt(gn_dot3(cr, cr)), ca) * RAD2DEG, 90.0);
    if (ca > best) {
      best = ca;
      axial = i;
    }
  }
  d->axial = axial;
  d->devstar = 1.5 * d->d[axial];
  pair_angles(d, flags);

  /* sign convention, in units of C */
  double x;
  switch (o->mode) {
  case GN_TENSOR_MODE_DEVIATORIC:
    x = c[1] - c[0];
    break;
  case GN_TENSOR_MODE_GENERAL:
    x = s.dl[axial];
    break;
  default: {
    double cax[3];
    matvec(c, ax, cax);
    x = 1.5 * gn_dot3(ax, cax);
  }
  }
  d->sgn = s.isotropic ? 0 : sign_tol(x, thr);
  d->qdev = d->sgn * d->sdev;
  d->flags = flags;
  return GN_OK;
}

/* ------------------------------------------------------------ helpers */

int
gn_tensor_invariants(const double t[6], gn_tensor_inv *inv)
{
  if (!finite6(t)) {
    inv->i1 = inv->i2 = inv->i3 = inv->j2 = inv->j3 = NAN;
    return GN_EDOM;
  }
  double m = max_abs6(t);
  if (m == 0.0) {
    inv->i1 = inv->i2 = inv->i3 = inv->j2 = inv->j3 = 0.0;
    return GN_OK;
  }
  int k = scale_exp(m);
  double a[6];
  for (int i = 0; i < 6; i++)
    a[i] = scale2(t[i], -k);
  double q = (a[0] + a[1] + a[2]) / 3.0;
  double b[6] = { a[0] - q, a[1] - q, a[2] - q, a[3], a[4], a[5] };
  double i2 = a[0] * a[1] + a[0] * a[2] + a[1] * a[2] - a[3] * a[3]
              - a[4] * a[4] - a[5] * a[5];
  double i3 = a[0] * (a[1] * a[2] - a[5] * a[5])
              - a[3] * (a[3] * a[2] - a[5] * a[4])
              + a[4] * (a[3] * a[5] - a[1] * a[4]);
  double j2 = 0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) + b[3] * b[3]
              + b[4] * b[4] + b[5] * b[5];
  double j3 = b[0] * (b[1] * b[2] - b[5] * b[5])
              - b[3] * (b[3] * b[2] - b[5] * b[4])
              + b[4] * (b[3] * b[5] - b[1] * b[4]);
  unsigned flags = 0;
  inv->i1 = scaled(3.0 * q, k, &flags);
  inv->i2 = scaled(i2, 2 * k, &flags);
  inv->i3 = scaled(i3, 3 * k, &flags);
  inv->j2 = scaled(j2, 2 * k, &flags);
  inv->j3 = scaled(j3, 3 * k, &flags);
  return flags ? GN_ERANGE : GN_OK;
}

void
gn_tensor_sym_from9(const double t9[9], double t[6])
{
  t[0] = t9[0];
  t[1] = t9[4];
  t[2] = t9[8];
  t[3] = 0.5 * t9[1] + 0.5 * t9[3]; /* halves first: no overflow */
  t[4] = 0.5 * t9[2] + 0.5 * t9[6];
  t[5] = 0.5 * t9[5] + 0.5 * t9[7];
}

void
gn_tensor_skew_from9(const double t9[9], double w[3])
{
  w[0] = 0.5 * t9[1] - 0.5 * t9[3];
  w[1] = 0.5 * t9[2] - 0.5 * t9[6];
  w[2] = 0.5 * t9[5] - 0.5 * t9[7];
}

double
gn_tensor_asymmetry(const double t9[9])
{
  double m = 0.0;
  for (int i = 0; i < 9; i++)
    if (fabs(t9[i]) > m)
      m = fabs(t9[i]);
  if (m == 0.0 || !isfinite(m))
    return m == 0.0 ? 0.0 : NAN;
  int k = scale_exp(m);
  double a[9], w[3], all = 0.0;
  for (int i = 0; i < 9; i++) {
    a[i] = scale2(t9[i], -k);
    all += a[i] * a[i];
  }
  gn_tensor_skew_from9(a, w);
  return sqrt(2.0 * gn_dot3(w, w) / all);
}

void
gn_tensor_to9(const double t[6], double t9[9])
{
  t9[0] = t[0];
  t9[1] = t[3];
  t9[2] = t[4];
  t9[3] = t[3];
  t9[4] = t[1];
  t9[5] = t[5];
  t9[6] = t[4];
  t9[7] = t[5];
  t9[8] = t[2];
}

double
gn_tensor_deviator(const double t[6], double dev[6])
{
  /* t[i]/3 summed: no overflow for entries near DBL_MAX */
  double tv = t[0] / 3.0 + t[1] / 3.0 + t[2] / 3.0;
  double x[6];
  memcpy(x, t, sizeof x);
  dev[0] = x[0] - tv;
  dev[1] = x[1] - tv;
  dev[2] = x[2] - tv;
  dev[3] = x[3];
  dev[4] = x[4];
  dev[5] = x[5];
  return tv;
}

GNI_ENUM_DEFINE(gn_tensor_solver, "auto", "analytic", "lapack")
GNI_ENUM_DEFINE(gn_tensor_mode, "uniaxial", "deviatoric", "general")
