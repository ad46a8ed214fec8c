/* tensor-ref.h -- independent references for the tests and the benchmark of
 * gn_tensor: a cyclic Jacobi eigen-solver in extended precision (quad
 * __float128 where the compiler has it, else long double, and a long double
 * instance for speed), random rotations from quaternions normalised in that
 * precision, and tensors R diag(l) R^T of known spectrum built in it and
 * rounded once to double.  Header-only (static); nothing here comes from
 * lib/tensor.c.
 */
#ifndef GN_TENSOR_REF_H
#define GN_TENSOR_REF_H

#include <math.h>
#include <stdint.h>

#if defined(__GNUC__)
#define REF_UNUSED __attribute__((unused))
#else
#define REF_UNUSED
#endif

#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 ref_quad;
#define REF_QUAD_NAME "__float128"
#else
typedef long double ref_quad;
#define REF_QUAD_NAME "long double"
#endif

/* sqrt by Newton from a long double start (two steps: 64 -> 128 bits) */
REF_UNUSED static ref_quad
ref_sqrtq(ref_quad a)
{
  if (!(a > 0))
    return 0;
  ref_quad x = (ref_quad)sqrtl((long double)a);
  x = (x + a / x) / 2;
  x = (x + a / x) / 2;
  return x;
}
REF_UNUSED static long double
ref_sqrtl(long double a)
{
  return a > 0 ? sqrtl(a) : 0.0L;
}

/* Cyclic Jacobi on the symmetric 3x3 t (6 components xx yy zz xy xz yz,
 * taken exactly): eigenvalues e[0] >= e[1] >= e[2], eigenvector i in
 * v[i][0..2].  Rotations as in Golub & Van Loan Alg. 8.5.2/8.5.3; sweeps
 * until the off-diagonal part is below the working precision. */
#define REF_JACOBI(NAME, REAL, SQRT, TOL)                                      \
  static REF_UNUSED void NAME(const double t[6], REAL e[3], REAL v[3][3])      \
  {                                                                            \
    REAL a[3][3] = { { t[0], t[3], t[4] },                                     \
                     { t[3], t[1], t[5] },                                     \
                     { t[4], t[5], t[2] } };                                   \
    REAL q[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };                  \
    for (int sweep = 0; sweep < 60; sweep++) {                                 \
      REAL off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];    \
      REAL dg = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];     \
      if (off == 0 || off < dg * (REAL)TOL)                                    \
        break;                                                                 \
      for (int p = 0; p < 2; p++)                                              \
        for (int r = p + 1; r < 3; r++) {                                      \
          if (a[p][r] == 0)                                                    \
            continue;                                                          \
          REAL tau = (a[r][r] - a[p][p]) / (2 * a[p][r]);                      \
          REAL tt = 1 / ((tau < 0 ? -tau : tau) + SQRT(1 + tau * tau));        \
          if (tau < 0)                                                         \
            tt = -tt;                                                          \
          REAL c = 1 / SQRT(1 + tt * tt), s = tt * c;                          \
          for (int k = 0; k < 3; k++) { /* A <- A J */                         \
            REAL akp = a[k][p], akr = a[k][r];                                 \
            a[k][p] = c * akp - s * akr;                                       \
            a[k][r] = s * akp + c * akr;                                       \
          }                                                                    \
          for (int k = 0; k < 3; k++) { /* A <- J^T A */                       \
            REAL apk = a[p][k], ark = a[r][k];                                 \
            a[p][k] = c * apk - s * ark;                                       \
            a[r][k] = s * apk + c * ark;                                       \
          }                                                                    \
          for (int k = 0; k < 3; k++) { /* Q <- Q J */                         \
            REAL qkp = q[k][p], qkr = q[k][r];                                 \
            q[k][p] = c * qkp - s * qkr;                                       \
            q[k][r] = s * qkp + c * qkr;                                       \
          }                                                                    \
        }                                                                      \
    }                                                                          \
    int idx[3] = { 0, 1, 2 };                                                  \
    for (int i = 1; i < 3; i++)                                                \
      for (int j = i; j > 0 && a[idx[j]][idx[j]] > a[idx[j - 1]][idx[j - 1]];  \
           j--) {                                                              \
        int tmp = idx[j];                                                      \
        idx[j] = idx[j - 1];                                                   \
        idx[j - 1] = tmp;                                                      \
      }                                                                        \
    for (int i = 0; i < 3; i++) {                                              \
      e[i] = a[idx[i]][idx[i]];                                                \
      for (int k = 0; k < 3; k++)                                              \
        v[i][k] = q[k][idx[i]];                                                \
    }                                                                          \
  }
REF_JACOBI(ref_jacobi_q, ref_quad, ref_sqrtq, 1e-70)
REF_JACOBI(ref_jacobi_l, long double, ref_sqrtl, 1e-42)

/* xorshift64* : deterministic, seeded per test */
typedef struct {
  uint64_t s;
} ref_rng;
REF_UNUSED static double
ref_uniform(ref_rng *g) /* in [0, 1) */
{
  g->s ^= g->s >> 12;
  g->s ^= g->s << 25;
  g->s ^= g->s >> 27;
  return (double)((g->s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

/* A random rotation (columns r[.][i] orthonormal to the working precision)
 * from a random quaternion normalised in ref_quad. */
REF_UNUSED static void
ref_rotation(ref_rng *g, ref_quad r[3][3])
{
  ref_quad w, x, y, z, nn;
  do {
    w = 2 * ref_uniform(g) - 1;
    x = 2 * ref_uniform(g) - 1;
    y = 2 * ref_uniform(g) - 1;
    z = 2 * ref_uniform(g) - 1;
    nn = w * w + x * x + y * y + z * z;
  } while (nn < (ref_quad)0.01 || nn > 1);
  ref_quad s = 1 / ref_sqrtq(nn);
  w *= s;
  x *= s;
  y *= s;
  z *= s;
  r[0][0] = 1 - 2 * (y * y + z * z);
  r[0][1] = 2 * (x * y - w * z);
  r[0][2] = 2 * (x * z + w * y);
  r[1][0] = 2 * (x * y + w * z);
  r[1][1] = 1 - 2 * (x * x + z * z);
  r[1][2] = 2 * (y * z - w * x);
  r[2][0] = 2 * (x * z - w * y);
  r[2][1] = 2 * (y * z + w * x);
  r[2][2] = 1 - 2 * (x * x + y * y);
}

/* t = round(R diag(l) R^T), computed in ref_quad, rounded once. */
REF_UNUSED static void
ref_tensor(ref_quad r[3][3], const ref_quad l[3], double t[6])
{
  static const int ij[6][2]
      = { { 0, 0 }, { 1, 1 }, { 2, 2 }, { 0, 1 }, { 0, 2 }, { 1, 2 } };
  for (int c = 0; c < 6; c++) {
    int i = ij[c][0], j = ij[c][1];
    ref_quad s = 0;
    for (int k = 0; k < 3; k++)
      s += r[i][k] * l[k] * r[j][k];
    t[c] = (double)s;
  }
}

/* max_i ||T n_i - e_i n_i||_2 in ref_quad for the double T, e, n */
REF_UNUSED static double
ref_residual(const double t[6], const double e[3], double n[3][3])
{
  ref_quad a[3][3]
      = { { t[0], t[3], t[4] }, { t[3], t[1], t[5] }, { t[4], t[5], t[2] } };
  ref_quad worst = 0;
  for (int i = 0; i < 3; i++) {
    ref_quad s2 = 0;
    for (int k = 0; k < 3; k++) {
      ref_quad y = -(ref_quad)e[i] * n[i][k];
      for (int m = 0; m < 3; m++)
        y += a[k][m] * n[i][m];
      s2 += y * y;
    }
    ref_quad r = ref_sqrtq(s2);
    if (r > worst)
      worst = r;
  }
  return (double)worst;
}

/* max_ij |n_i.n_j - delta_ij| in ref_quad */
REF_UNUSED static double
ref_orth(double n[3][3])
{
  ref_quad worst = 0;
  for (int i = 0; i < 3; i++)
    for (int j = i; j < 3; j++) {
      ref_quad s = -(ref_quad)(i == j);
      for (int k = 0; k < 3; k++)
        s += (ref_quad)n[i][k] * n[j][k];
      if (s < 0)
        s = -s;
      if (s > worst)
        worst = s;
    }
  return (double)worst;
}

/* ||T||_F in long double (no overflow for the ranges used here) */
REF_UNUSED static double
ref_frob(const double t[6])
{
  long double s = 0;
  for (int i = 0; i < 6; i++)
    s += (i < 3 ? 1.0L : 2.0L) * (long double)t[i] * t[i];
  return (double)sqrtl(s);
}

#endif /* GN_TENSOR_REF_H */
