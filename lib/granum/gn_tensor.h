/* gn_tensor.h -- symmetric 3x3 tensors: isotropic/deviatoric split,
 * eigenvalues and eigenvectors, invariants, deviatoric magnitude, shape
 * factor, eigenvector angles to an axis, sign conventions, Lode angle.
 *
 * Sources: imole-2014 §III A-E (Eqs. 4-9, 14, 18-20); kumar-2014 Eq. 6 and
 * §4.3 (the sign function Fsgn).
 *
 * Component order of a symmetric tensor T (6 doubles):
 *     t[0]=xx t[1]=yy t[2]=zz t[3]=xy t[4]=xz t[5]=yz      (GN_TENSOR_XX ...
 * GN_TENSOR_YZ) A full tensor (9 doubles) is row-major: xx xy xz yx yy yz zx zy
 * zz.
 *
 * Everything here is allocation-free, reentrant and cheap enough to call on
 * every snapshot (stress, fabric, strain).  Units: those of the input (J2 in
 * unit^2, J3 in unit^3); angles in degrees.
 *
 * Eigen-solvers (gn_tensor_solver):
 *   GN_TENSOR_SOLVER_ANALYTIC  closed form on the deviator scaled to O(1): the
 *       isolated eigenvalue (the one farthest from the other two) by the
 *       trigonometric formula, which is well conditioned for it; its
 *       eigenvector from the largest cross product of two rows of
 *       (C - delta I); the other two from one exact 2x2 Jacobi rotation in
 *       the plane orthogonal to it.  No iteration; stable for exactly or
 *       nearly equal pairs (the usual axisymmetric case d2 = d3).
 *   GN_TENSOR_SOLVER_LAPACK    LAPACKE_dsyevr_work (MRRR) on the same scaled
 *       deviator, with stack workspaces (no allocation).
 *   GN_TENSOR_SOLVER_AUTO      ANALYTIC, then an a-posteriori check: the
 * residual max_i ||C n_i - delta_i n_i||_2 <= check_tol ||C||_F and the
 *       orthogonality max_ij |n_i.n_j - delta_ij| <= check_tol.  A pair
 *       (N, delta) passing both is the exact eigensystem of a matrix within
 *       ~2 check_tol ||C|| of C (backward stability, the guarantee LAPACK
 *       gives), and its eigenvalues are within the residual of the exact
 *       ones (symmetric residual bound).  When the check fails, LAPACK is
 *       used and GN_TENSOR_FLAG_FALLBACK is set.  A gap criterion was rejected:
 *       the analytic path is designed to be accurate at small gaps, so a gap
 *       test would send the common axisymmetric case to LAPACK for nothing,
 *       while the residual test catches whatever actually goes wrong.
 *
 * Scaling.  T is divided by the power of two nearest above max|T_ij|, the
 * deviator again by the power of two above its own largest entry (exact
 * operations), so entries from 1e-308 to 1e308 neither overflow nor
 * underflow in the solver, and a small deviator on a large pressure keeps
 * full relative accuracy of the computed deviator.  Quantities that are not
 * representable (J2 = 1e600 for T ~ 1e300) come out inf or 0 and set
 * GN_TENSOR_FLAG_RANGE.
 *
 * Eigenvectors.  e[0] >= e[1] >= e[2] with n[0], n[1], n[2] orthonormal and
 * right-handed (n[0] x n[1] = n[2]).  Sign convention: the component of
 * largest magnitude of n[0] and of n[1] is positive (the first such
 * component on ties); n[2] follows from right-handedness.  When two
 * eigenvalues coincide (gap <= tol ||T||_F) the vectors of that pair are
 * not defined by T: any orthonormal basis of their plane is returned (for a
 * tensor diagonal in x, y, z it is the coordinate axes), the distinct
 * eigenvector is accurate, and GN_TENSOR_FLAG_DEGEN12 or GN_TENSOR_FLAG_DEGEN23
 * is set.  The zero tensor and isotropic tensors give the coordinate axes with
 * both bits set.
 *
 * Lode angle (convention of this library):
 *     theta_L = atan2(d2 - d3, sqrt(3) d1)  in [0, 60] degrees,
 * equivalently cos(3 theta_L) = (3 sqrt(3)/2) J3 / J2^(3/2), with
 * d1 = 2 sqrt(J2/3) cos(theta_L).  theta_L = 0 when d2 = d3 (one distinct
 * largest eigenvalue: axial compression with compression positive,
 * shape = -1/2), 30 when d2 = 0 (pure shear, shape = 0), 60 when d1 = d2
 * (axial extension, shape = 1).  tan(theta_L) = (1 + 2 shape)/sqrt(3).
 * The atan2 form is used because the arccos form loses half the digits
 * near 0 and 60 degrees; between 20 and 40 degrees the same angle is
 * evaluated as 30 + atan2(sqrt(3) d2, d1 - d3), exactly 30 when d2 = 0.
 */
#ifndef GN_TENSOR_H
#define GN_TENSOR_H

#include "gn_common.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  GN_TENSOR_XX = 0,
  GN_TENSOR_YY = 1,
  GN_TENSOR_ZZ = 2,
  GN_TENSOR_XY = 3,
  GN_TENSOR_XZ = 4,
  GN_TENSOR_YZ = 5
};

typedef enum {
  GN_TENSOR_SOLVER_AUTO
  = 0, /* analytic, checked, LAPACK when the check fails */
  GN_TENSOR_SOLVER_ANALYTIC = 1, /* analytic only */
  GN_TENSOR_SOLVER_LAPACK = 2    /* LAPACKE dsyevr only */
} gn_tensor_solver;

/* Sign convention Fsgn (kumar-2014 Eq. 6 and §4.3).  With a the axis
 * (default z):
 *   UNIAXIAL:   sgn(T_aa - (tr T - T_aa)/2), T_aa = a.T.a; for a = z this is
 *               sgn(Q_zz - (Q_xx + Q_yy)/2) exactly as in the paper;
 *   DEVIATORIC: sgn(Q_yy - Q_xx) in the x, y, z frame (the axis is not
 *               used: x expands, y compresses, z is fixed);
 *   GENERAL:    sgn(d_k), the deviator eigenvalue of the eigenvector n_k
 *               nearest to a (largest |n_k.a|, lowest k on ties).
 * The sign is 0 when the signed quantity is within tol ||T||_F of 0. */
typedef enum {
  GN_TENSOR_MODE_UNIAXIAL = 0,
  GN_TENSOR_MODE_DEVIATORIC = 1,
  GN_TENSOR_MODE_GENERAL = 2
} gn_tensor_mode;

/* Flag bits of gn_tensor_decomp.flags (also the `flags` column of
 * granum-tensor(1)). */
enum {
  GN_TENSOR_FLAG_DEGEN12 = 1, /* e1 - e2 <= tol ||T||_F: n1, n2 not defined */
  GN_TENSOR_FLAG_DEGEN23 = 2, /* e2 - e3 <= tol ||T||_F: n2, n3 not defined */
  GN_TENSOR_FLAG_SHAPE_UNDEF
  = 4, /* d1 <= tol ||T||_F: shape and lode set to 0 */
  GN_TENSOR_FLAG_FALLBACK
  = 8,                       /* auto: analytic failed the check, LAPACK used */
  GN_TENSOR_FLAG_RANGE = 16, /* J2, J3 or ||T|| not representable (inf/0) */
  GN_TENSOR_FLAG_ASYM = 32   /* 9-component input was not symmetric (set by
                           gn_tensor_sym_from9, symmetrized) */
};

typedef struct {
  gn_tensor_solver solver; /* GN_TENSOR_SOLVER_AUTO */
  gn_tensor_mode mode;     /* GN_TENSOR_MODE_UNIAXIAL */
  double axis[3];          /* unit vector a, default (0, 0, 1) */
  double tol;              /* relative tolerance for the degenerate-pair,
                              shape and zero-sign tests [1e-10] */
  double check_tol;        /* auto: residual/orthogonality acceptance
                              [32 DBL_EPSILON]; must be > 0 */
} gn_tensor_opts;

/* Defaults as listed above. */
void gn_tensor_opts_init(gn_tensor_opts *o);

typedef struct {
  double norm;      /* ||T||_F */
  double tv;        /* T_v = tr(T)/3 (imole Eq. 5; p for stress, Eq. 13) */
  double dev[6];    /* the deviator T_D = T - T_v I (Eq. 5), 6 components */
  double e[3];      /* eigenvalues of T, e[0] >= e[1] >= e[2] */
  double d[3];      /* deviator eigenvalues d_i = e_i - T_v (Eq. 6) */
  double n[3][3];   /* n[i][0..2]: unit eigenvector of e[i] */
  double j2;        /* J2 = (d1^2 + d2^2 + d3^2)/2 (Eq. 8) */
  double j3;        /* J3 = d1 d2 d3 = det T_D (Eq. 9) */
  double sdev;      /* sqrt(3 J2) >= 0 (Eqs. 11, 14, 18) */
  int sgn;          /* Fsgn in {-1, 0, 1} (kumar §4.3, see gn_tensor_mode) */
  double qdev;      /* sgn * sqrt(3 J2) (kumar-2014 Eq. 6) */
  int axial;        /* index k of the eigenvector nearest the axis */
  double devstar;   /* F*_dev = d_k - (d_i + d_j)/2 = 3 d_k / 2, k = axial
                       (imole Eq. 19: the eigenvalue of the axial
                       direction minus the mean of the other two) */
  double shape;     /* Lambda = d2/d1 in [-1/2, 1] (imole §III B, C);
                       0 with GN_TENSOR_FLAG_SHAPE_UNDEF when d1 <= tol ||T|| */
  double shape_err; /* absolute error estimate of shape (0 if undefined) */
  double lode;      /* Lode angle, degrees in [0, 60] (see above) */
  double theta[3];  /* angle of n[i] to the axis, degrees in [0, 90]:
                       arccos |n_i . a| (imole Eq. 20), computed as
                       atan2(|n_i x a|, |n_i . a|).  For the two vectors of
                       a flagged pair (GN_TENSOR_FLAG_DEGEN12/23): 90 when the
                       distinct vector lies along the axis (within 1e-8
                       rad), else NaN (not defined); all NaN when all
                       three eigenvalues are equal */
  double eig_err;   /* absolute error estimate of each e[i], d[i] */
  double resid;     /* max_i ||T n_i - e_i n_i||_2 / ||T||_F (a posteriori) */
  double orth;      /* max_ij |n_i . n_j - delta_ij| */
  unsigned flags;   /* GN_TENSOR_* bits */
} gn_tensor_decomp;

/* Full decomposition of the symmetric tensor t (6 components).  o may be
 * NULL (defaults).  Returns GN_OK; GN_EDOM when an entry is NaN or
 * infinite (d is then filled with NaN); GN_EINVAL for a bad option (axis
 * not a unit vector, tol or check_tol not positive); GN_ERANGE when an
 * eigenvalue is beyond DBL_MAX (entries near DBL_MAX); GN_ESOLVER when
 * LAPACK reports a failure. */
int gn_tensor_decompose(const double t[6], const gn_tensor_opts *o,
                        gn_tensor_decomp *d);

/* Eigenvalues e[0] >= e[1] >= e[2] and right-handed orthonormal
 * eigenvectors n[i] of t, with the sign convention above, and nothing else
 * (the cheapest call).  *flags (may be NULL) receives GN_TENSOR_FLAG_FALLBACK
 * only; the degenerate-pair bits need a tolerance and are set by
 * gn_tensor_decompose.  check_tol is used by GN_TENSOR_SOLVER_AUTO only (<= 0:
 * the default 32 DBL_EPSILON).  Returns as gn_tensor_decompose. */
int gn_tensor_eigen(const double t[6], gn_tensor_solver solver,
                    double check_tol, double e[3], double n[3][3],
                    unsigned *flags);

/* Principal invariants I1 = tr T, I2 = sum of principal 2x2 minors,
 * I3 = det T, and the deviator invariants J2, J3 (imole Eqs. 8, 9), from
 * the components (no eigen-solve), computed on T scaled to O(1).  Returns
 * GN_OK, GN_EDOM for a non-finite entry, GN_ERANGE when a result overflows
 * (it is then +-inf) or underflows to 0. */
typedef struct {
  double i1, i2, i3, j2, j3;
} gn_tensor_inv;
int gn_tensor_invariants(const double t[6], gn_tensor_inv *inv);

/* Symmetric part (T + T^T)/2 of a full tensor (9 components, row-major)
 * into 6 components (imole Eq. 4). */
void gn_tensor_sym_from9(const double t9[9], double t[6]);
/* Antisymmetric part (T - T^T)/2 as its three upper components
 * w[0] = xy, w[1] = xz, w[2] = yz (imole Eq. 4). */
void gn_tensor_skew_from9(const double t9[9], double w[3]);
/* ||T_skew||_F / ||T||_F (0 for the zero tensor), computed without
 * overflow; the relative asymmetry of a full tensor. */
double gn_tensor_asymmetry(const double t9[9]);
/* 6 components -> full row-major 9. */
void gn_tensor_to9(const double t[6], double t9[9]);
/* The deviator T - (tr T/3) I into dev (may alias t); returns T_v. */
double gn_tensor_deviator(const double t[6], double dev[6]);

/* Parse "auto"/"analytic"/"lapack" and "uniaxial"/"deviatoric"/"general";
 * GN_OK or GN_EINVAL.  The names of a value (static strings). */
int gn_tensor_solver_parse(const char *s, gn_tensor_solver *v);
int gn_tensor_mode_parse(const char *s, gn_tensor_mode *v);
const char *gn_tensor_solver_name(gn_tensor_solver v);
const char *gn_tensor_mode_name(gn_tensor_mode v);

#ifdef __cplusplus
}
#endif
#endif /* GN_TENSOR_H */
