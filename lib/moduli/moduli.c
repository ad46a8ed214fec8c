/* moduli.c -- effective moduli of la-ragione-2016 (gn_moduli.h): the Hertz
 * tensor A (Eq. 15/A18), the linear tensor B (Eq. 28 and its exact
 * counterpart), Q (A17, Eq. 27), the shear moduli (Eqs. 18, 19, 29, 30), G
 * (Eq. 31), the normalised moduli (Eqs. 33-36), the path of Eq. (32), the
 * fabric (Eq. 38), the density (Eq. 21), and the full stiffness with
 * K_N != K_T.
 *
 * One derivation covers both models.  With M = alpha I + beta h h the
 * second moment of the stiffness-weighted contact density, the stress is
 * sigma = a (D + R) M (Eqs. 13, 24; R antisymmetric).  Its symmetry,
 * (D + R) M = M (D - R), gives, with h = e3,
 *   D M - M D = -(R M + M R)  =>  R12 = 0,  R13 = -kappa D13,
 *   R23 = -kappa D23,  kappa = beta/(2 alpha + beta),
 * which is Q of Eq. (A17) (Hertz: kappa = (2 I2 - I1)/(2 I2 + I1)) and
 * R of Eq. (27) (linear: kappa = 3 eps/(5 + eps), exact).  Then
 *   C_ijst = alpha/2 (d_is d_tj + d_it d_sj) + beta kappa h_i h_j h_s h_t
 *          + alpha kappa/2 (d_is h_t h_j + d_it h_s h_j + d_js h_t h_i
 *                           + d_jt h_s h_i),
 * which is Eq. (15) with alpha = k I1/4, beta = k (2 I2 - I1)/4, and gives
 *   C1212 = alpha/2,  C1313 = alpha (alpha + beta)/(2 alpha + beta).
 * For the linear model alpha = k sqrt(D0) (5 - 2e)/15, beta = k sqrt(D0)
 * 2e/5 (Eq. 38): C1212 is Eq. (29) and C1313 = k sqrt(D0) (5-2e)(5+4e)/
 * (30 (5+e)), whose first order in e is Eq. (30) -- Eq. (28) is first
 * order only in its 1313 components (C1111, C3333, C1212 are exact).
 */
#include <float.h>
#include <math.h>

#include <granum/gn_moduli.h>
#include "moduli/moduli_impl.h"

#define PI 3.14159265358979323846

static double
kron(int i, int j)
{
  return i == j ? 1.0 : 0.0;
}

static double
axis(int i)
{
  return i == 2 ? 1.0 : 0.0;
}

static void
finish_state(gn_moduli_state *st)
{
  double den = 2 * st->alpha + st->beta;
  st->kappa = den > 0 ? st->beta / den : 0.0;
}

int
gn_moduli_hertz_state(double b, double c, double khat, gn_moduli_state *st)
{
  gn_result i1, i2;
  int s = gn_hertz_integrals_e(b, c, &i1, &i2);
  if (s != GN_OK || !isfinite(khat)) {
    st->alpha = st->beta = st->kappa = NAN;
    return s != GN_OK ? s : GN_EDOM;
  }
  st->alpha = khat * i1.val / 4;
  st->beta = khat * (2 * i2.val - i1.val) / 4;
  finish_state(st);
  return GN_OK;
}

int
gn_moduli_linear_state(double eps, double khat, double delta0,
                       gn_moduli_state *st)
{
  if (!(fabs(eps) <= 1) || !(delta0 > 0) || !isfinite(khat)
      || !isfinite(delta0)) {
    st->alpha = st->beta = st->kappa = NAN;
    return GN_EDOM;
  }
  double s = khat * sqrt(delta0);
  st->alpha = s * (5 - 2 * eps) / 15;
  st->beta = s * 2 * eps / 5;
  finish_state(st);
  return GN_OK;
}

void
gn_moduli_tensor(const gn_moduli_state *st, double C[3][3][3][3])
{
  double al = st->alpha, bk = st->beta * st->kappa, ak = al * st->kappa / 2;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int s = 0; s < 3; s++)
        for (int t = 0; t < 3; t++)
          C[i][j][s][t]
              = al / 2 * (kron(i, s) * kron(t, j) + kron(i, t) * kron(s, j))
                + bk * axis(i) * axis(j) * axis(s) * axis(t)
                + ak
                      * (kron(i, s) * axis(t) * axis(j)
                         + kron(i, t) * axis(s) * axis(j)
                         + kron(j, s) * axis(t) * axis(i)
                         + kron(j, t) * axis(s) * axis(i));
}

void
gn_moduli_linear_tensor_eq28(double eps, double khat, double delta0,
                             double B[3][3][3][3])
{
  double s = khat * sqrt(delta0), c1 = s * (5 - 2 * eps) / 30,
         c2 = s * eps / 10;
  /* Eq. (28), indices (i j m n) */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int m = 0; m < 3; m++)
        for (int n = 0; n < 3; n++)
          B[i][j][m][n]
              = c1 * (kron(i, m) * kron(n, j) + kron(i, n) * kron(m, j))
                + c2
                      * (kron(i, m) * axis(j) * axis(n)
                         + kron(j, m) * axis(i) * axis(n)
                         + kron(i, n) * axis(j) * axis(m)
                         + kron(j, n) * axis(i) * axis(m));
}

static double
levi(int i, int j, int k)
{
  return (double)((i - j) * (j - k) * (k - i)) / 2.0;
}

void
gn_moduli_rotation(const gn_moduli_state *st, double Q[3][3][3][3])
{
  /* Q_mnst = kappa eps_mqn eps_qsz h_t h_z (A17) with the sign that gives
   * R13 = -kappa D13: A17 as printed is (2I2 - I1)/(2I2 + I1) = kappa. */
  for (int m = 0; m < 3; m++)
    for (int n = 0; n < 3; n++)
      for (int s = 0; s < 3; s++)
        for (int t = 0; t < 3; t++) {
          double v = 0;
          for (int q = 0; q < 3; q++)
            v += levi(m, q, n) * levi(q, s, 2) * axis(t);
          Q[m][n][s][t] = st->kappa * v;
        }
}

double
gn_moduli_c1212(const gn_moduli_state *st)
{
  return st->alpha / 2;
}

double
gn_moduli_c1313(const gn_moduli_state *st)
{
  double den = 2 * st->alpha + st->beta;
  return den > 0 ? st->alpha * (st->alpha + st->beta) / den : 0.0;
}

double
gn_moduli_g_iso(double k0, double delta0)
{
  return k0 * sqrt(delta0) / 6;
}

int
gn_moduli_hertz_normalised(double b, double c, double delta0, double kratio,
                           gn_result *a1212_g, gn_result *a1313_g)
{
  gn_result i1, i2;
  int s = gn_hertz_integrals_e(b, c, &i1, &i2);
  if (s != GN_OK || !(delta0 > 0) || !isfinite(delta0) || !isfinite(kratio)) {
    a1212_g->val = a1212_g->err = a1313_g->val = a1313_g->err = NAN;
    return s != GN_OK ? s : GN_EDOM;
  }
  double sd = sqrt(delta0);
  /* Eq. (33) */
  a1212_g->val = 0.75 * kratio * i1.val / sd;
  a1212_g->err = 0.75 * fabs(kratio) * i1.err / sd
                 + 2 * DBL_EPSILON * fabs(a1212_g->val);
  /* Eq. (34); d/dI1 of I1 I2/(2 I2 + I1) is 2 I2^2/(..)^2, d/dI2 is
   * I1^2/(..)^2 */
  double den = 2 * i2.val + i1.val;
  if (den > 0) {
    double f = i1.val * i2.val / den;
    a1313_g->val = 3 * kratio * f / sd;
    a1313_g->err
        = 3 * fabs(kratio) / sd
              * (2 * i2.val * i2.val * i1.err + i1.val * i1.val * i2.err)
              / (den * den)
          + 4 * DBL_EPSILON * fabs(a1313_g->val);
  } else {
    a1313_g->val = 0;
    a1313_g->err = 0;
  }
  return GN_OK;
}

void
gn_moduli_linear_normalised(double eps, double kratio, int exact,
                            double *b1212_g, double *b1313_g)
{
  *b1212_g = kratio * (5 - 2 * eps) / 5; /* Eq. (35) */
  if (exact)
    *b1313_g = kratio * (5 - 2 * eps) * (5 + 4 * eps) / (5 * (5 + eps));
  else
    *b1313_g = kratio * (5 + eps) / 5; /* Eq. (36) */
}

void
gn_moduli_path_eq32(double g, double delta0, double *delta, double *b,
                    double *c)
{
  *delta = delta0 * (1 - 0.8 * g * g);
  *b = *delta - 2 * g * delta0;
  *c = 6 * g * delta0;
}

void
gn_moduli_fabric(double eps, double *f11, double *f33, double *fd)
{
  *f11 = (5 - 2 * eps) / 15;
  *f33 = *f11 + 2 * eps / 5;
  *fd = 2 * eps / 5;
}

double
gn_moduli_density(double eps, double theta)
{
  double ct = cos(theta);
  return ((1 - eps) + 3 * eps * ct * ct) / (4 * PI);
}

double
gn_moduli_kn_kt(double nu)
{
  if (!(nu > -1 && nu < 1))
    return NAN;
  return (2 - nu) / (2 * (1 - nu));
}

/* <prod of cos/sin powers>_phi for a copies of index 0 and bb of index 1 */
static double
phi_avg(int a, int bb)
{
  if (a % 2 || bb % 2)
    return 0;
  if (a + bb == 0)
    return 1;
  if (a + bb == 2)
    return 0.5;
  if (a == 2 && bb == 2)
    return 0.125;
  return 0.375; /* (4, 0) or (0, 4) */
}

/* 1 + e2 Y2 + e4 Y4 + e6 Y6 as a polynomial in x^2: d[0] + d[1] x^2 + ... */
static void
density_poly(const gn_moduli_general *g, double d[4])
{
  d[0] = 1 - g->e2 + 3 * g->e4 - 5 * g->e6;
  d[1] = 3 * g->e2 - 30 * g->e4 + 105 * g->e6;
  d[2] = 35 * g->e4 - 315 * g->e6;
  d[3] = 231 * g->e6;
}

static int
density_negative(const double d[4])
{
  for (int k = 0; k <= 2000; k++) {
    double y = (k / 2000.0) * (k / 2000.0); /* x^2 on [0, 1] */
    if (d[0] + y * (d[1] + y * (d[2] + y * d[3])) < -1e-12)
      return 1;
  }
  /* the extrema in y = x^2 of the cubic: d1 + 2 d2 y + 3 d3 y^2 = 0 */
  double A = 3 * d[3], B = 2 * d[2], Cc = d[1];
  double roots[2];
  int n = 0;
  if (A != 0) {
    double disc = B * B - 4 * A * Cc;
    if (disc >= 0) {
      roots[n++] = (-B + sqrt(disc)) / (2 * A);
      roots[n++] = (-B - sqrt(disc)) / (2 * A);
    }
  } else if (B != 0)
    roots[n++] = -Cc / B;
  for (int k = 0; k < n; k++) {
    double y = roots[k];
    if (y > 0 && y < 1 && d[0] + y * (d[1] + y * (d[2] + y * d[3])) < -1e-12)
      return 1;
  }
  return 0;
}

int
gn_moduli_general_tensor(const gn_moduli_general *g, double C[3][3][3][3],
                         gn_moduli_state *st_out)
{
  if (!g || !(g->ratio_nt > 0) || !isfinite(g->ratio_nt) || !isfinite(g->khat)
      || !isfinite(g->e2) || !isfinite(g->e4) || !isfinite(g->e6))
    return GN_EINVAL;
  int hertz = g->exponent == 0.5;
  if (!hertz && g->exponent != 0)
    return GN_EINVAL;
  if (!hertz && !(g->delta0 > 0 && isfinite(g->delta0)))
    return GN_EINVAL;
  if (hertz && !(isfinite(g->b) && isfinite(g->c)))
    return GN_EINVAL;
  double d[4];
  density_poly(g, d);
  if (density_negative(d))
    return GN_EDOM;
  /* J[j] = int_{-1}^{1} w(x) x^(2j) dx, j = 0..5 */
  double J[6];
  if (hertz) {
    gn_result i1, i2;
    int s = gn_hertz_integrals_e(g->b, g->c, &i1, &i2);
    if (s != GN_OK)
      return GN_EINVAL;
    J[0] = i1.val + i2.val;
    J[1] = i2.val;
    /* m[k] below needs J[k + i] for d[i] != 0, k <= 1 (k <= 2 with
     * K_N != K_T) */
    int top = 0;
    for (int i = 0; i < 4; i++)
      if (d[i] != 0)
        top = i;
    int jmax = top + (g->ratio_nt != 1 ? 2 : 1);
    for (int j = 2; j <= 5; j++) {
      J[j] = 0;
      if (j > jmax)
        continue;
      gn_result r;
      s = gni_hertz_moment_quad(g->b, g->c, 2 * j, 1e-13, &r);
      if (s != GN_OK)
        return s;
      J[j] = r.val;
    }
  } else {
    double sd = sqrt(g->delta0);
    for (int j = 0; j <= 5; j++)
      J[j] = sd * 2.0 / (2 * j + 1);
  }
  /* m[k] = int rho(x) w(x) x^(2k) dx, k = 0, 1, 2 */
  double m[3];
  for (int k = 0; k < 3; k++) {
    m[k] = 0;
    for (int i = 0; i < 4; i++)
      if (d[i] != 0)
        m[k] += d[i] * J[k + i];
  }
  gn_moduli_state st = { 0, 0, 0 };
  st.alpha = g->khat / 4 * (m[0] - m[1]);
  st.beta = g->khat / 2 * m[1] - st.alpha;
  finish_state(&st);
  if (st_out)
    *st_out = st;
  gn_moduli_tensor(&st, C);
  if (g->ratio_nt == 1)
    return GN_OK;
  /* (K_N/K_T - 1) int W d_i d_j d_s d_t dOmega, W = k/(4 pi) rho w:
   * = k/2 <.>_phi int rho w (1 - x^2)^((a+bb)/2) x^n3 dx */
  double kf = g->khat / 2 * (g->ratio_nt - 1);
  double mom[3] = { m[0] - 2 * m[1] + m[2], m[1] - m[2], m[2] }; /* n3=0,2,4 */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int a = 0; a < 3; a++)
        for (int t = 0; t < 3; t++) {
          int idx[4] = { i, j, a, t }, n[3] = { 0, 0, 0 };
          for (int k = 0; k < 4; k++)
            n[idx[k]]++;
          if (n[2] % 2)
            continue;
          C[i][j][a][t] += kf * phi_avg(n[0], n[1]) * mom[n[2] / 2];
        }
  return GN_OK;
}

int
gn_moduli_full_tensor(const gn_moduli_stiffness_spec *sp, double C[3][3][3][3])
{
  if (!sp)
    return GN_EINVAL;
  gn_moduli_general g
      = { 0, 0, 0, 0, sp->b, sp->c, sp->delta0, sp->khat, sp->ratio_nt };
  if (sp->model == GN_MODULI_MODEL_HERTZ)
    g.exponent = 0.5;
  else if (sp->model == GN_MODULI_MODEL_LINEAR) {
    if (!(fabs(sp->eps) <= 1))
      return GN_EINVAL;
    g.e2 = sp->eps; /* Eq. 21: 1 + eps (3 x^2 - 1) */
  } else
    return GN_EINVAL;
  return gn_moduli_general_tensor(&g, C, NULL);
}

static const int voigt_pair[6][2]
    = { { 0, 0 }, { 1, 1 }, { 2, 2 }, { 1, 2 }, { 0, 2 }, { 0, 1 } };

void
gn_moduli_voigt(double C[3][3][3][3], double V[6][6])
{
  for (int I = 0; I < 6; I++)
    for (int J = 0; J < 6; J++)
      V[I][J] = C[voigt_pair[I][0]][voigt_pair[I][1]][voigt_pair[J][0]]
                 [voigt_pair[J][1]];
}

void
gn_moduli_voigt_ti(double V[6][6], double c5[6])
{
  c5[0] = V[0][0];
  c5[1] = V[2][2];
  c5[2] = V[0][2];
  c5[3] = V[3][3];
  c5[4] = V[5][5];
  c5[5] = V[0][1];
}
