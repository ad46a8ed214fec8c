/* gn_moduli.h -- effective moduli of an aggregate of elastic frictional
 * spheres with Hertz (nonlinear) or linear contacts: La Ragione, Gammariello
 * & Recchia, Phys. Rev. E 94, 062904 (2016), cited below as [LR16].
 *
 * Notation of [LR16]: the compressive normal displacement of a contact with
 * direction d = (sin t cos p, sin t sin p, cos t) is rho = d (b + c cos^2 t)/3
 * (Eq. 9) with b = Delta - 2 gamma, c = 6 gamma, Delta the volume strain
 * -(2 E11 + E33) (compression positive; the paper's "-(2E11 - E33)" is a
 * misprint) and 2 gamma = E11 - E33.  The axis of symmetry h is e3.
 * A contact with rho < 0 is open and carries no stiffness.
 *
 * Units: b, c, Delta, gamma are strains (1).  Moduli are returned either
 * divided by the prefactor a = n mu d^3 / (sqrt(3) (2 - nu)) of Eq. (13)
 * (then per unit a, with k-hat the coordination number) or normalised by the
 * isotropic G of Eq. (31) (then dimensionless).
 */
#ifndef GN_MODULI_H
#define GN_MODULI_H

#include <stddef.h>

#include "gn_common.h"
#include "gn_hertz.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- tensors of the two contact models ----------------------------------
 *
 * Both models give an incremental stress sigma_ij = a (D_in + R_in) M_nj
 * with an axisymmetric second moment M = alpha I + beta h h of the contact
 * stiffness; R = Q D follows from the symmetry of the stress (Eqs. 25, A5).
 * A gn_moduli_state holds alpha, beta and what follows from them.
 *   Hertz [Eqs. 13-19, A17, A18]: alpha = k I1/4, beta = k (2 I2 - I1)/4.
 *   linear [Eqs. 24-30, exact in eps]: alpha = k sqrt(Delta0) (5-2eps)/15,
 *     beta = k sqrt(Delta0) 2 eps/5 (the fabric of Eq. 38 times k
 *     sqrt(Delta0)).
 * Tensors are per unit a (Eq. 13), 3x3x3x3 arrays t[i][j][s][l], indices
 * 0..2 (index 2 = the axis h).
 */
typedef struct {
  double alpha, beta; /* M = alpha I + beta h h */
  double kappa;       /* Q = kappa eps_mqn eps_qsz h_t h_z, (A17):
                         kappa = beta/(2 alpha + beta) (0 when M = 0) */
} gn_moduli_state;

/* Hertz state from (b, c) and k-hat (Eqs. 15-17); I1, I2 by AUTO. */
int gn_moduli_hertz_state(double b, double c, double khat, gn_moduli_state *st);
/* Linear state from eps (Eq. 21, |eps| <= 1 keeps f >= 0), k-hat and
 * Delta0 > 0. */
int gn_moduli_linear_state(double eps, double khat, double delta0,
                           gn_moduli_state *st);

/* The stiffness C_ijst (per unit a): Eq. (15)/(A18) for a Hertz state; for a
 * linear state the exact counterpart of Eq. (28). */
void gn_moduli_tensor(const gn_moduli_state *st, double C[3][3][3][3]);
/* Eq. (28) as printed (first order in eps), per unit a. */
void gn_moduli_linear_tensor_eq28(double eps, double khat, double delta0,
                                  double B[3][3][3][3]);
/* Q_mnst of Eq. (A17) (R = Q D, Eq. A12); for a linear state Eq. (27). */
void gn_moduli_rotation(const gn_moduli_state *st, double Q[3][3][3][3]);

/* Shear moduli per unit a: C1212 (Eqs. 18, 29) and C1313 (Eqs. 19, 30
 * exact: k sqrt(D0) (5-2e)(5+4e)/(30(5+e))). */
double gn_moduli_c1212(const gn_moduli_state *st);
double gn_moduli_c1313(const gn_moduli_state *st);

/* Isotropic shear modulus per unit a, G/a = k0 sqrt(Delta0)/6 (Eq. 31). */
double gn_moduli_g_iso(double k0, double delta0);

/* Normalised Hertz moduli on a state (b, c) with k-hat/k0 = kratio and the
 * initial volume strain Delta0 > 0 (Eqs. 33, 34):
 *   A1212/G = (3 kratio/4) I1/sqrt(Delta0),
 *   A1313/G = 3 kratio I1 I2/(sqrt(Delta0) (2 I2 + I1)).
 * Finite and continuous on the whole plane (0 when every contact is open).
 * err fields carry the propagated error of I1, I2. */
int gn_moduli_hertz_normalised(double b, double c, double delta0, double kratio,
                               gn_result *a1212_g, gn_result *a1313_g);
/* Normalised linear moduli (Eqs. 35, 36): first order as printed (exact = 0)
 * or exact in eps (exact = 1): B1313/G = kratio (5-2e)(5+4e)/(5(5+e)). */
void gn_moduli_linear_normalised(double eps, double kratio, int exact,
                                 double *b1212_g, double *b1313_g);

/* The strain path of Eq. (32): Delta/Delta0 = 1 - 0.8 (gamma/Delta0)^2, and
 * b = Delta - 2 gamma, c = 6 gamma (Eq. 9).  g = gamma/Delta0. */
void gn_moduli_path_eq32(double g, double delta0, double *delta, double *b,
                         double *c);

/* Fabric of Eq. (38) for the density of Eq. (21): F11 = F22 =
 * (5 - 2 eps)/15, F33 = F11 + 2 eps/5, F^D = F33 - F11 = 2 eps/5. */
void gn_moduli_fabric(double eps, double *f11, double *f33, double *fd);

/* Contact density of Eq. (21) divided by k-hat: f(t)/k =
 * [(1 - eps) + 3 eps cos^2 t]/(4 pi), per steradian; t the polar angle. */
double gn_moduli_density(double eps, double theta);

/* ---- beyond the paper: K_N != K_T, Voigt stiffness ----------------------
 *
 * The full contact stiffness K = K_N dd + K_T (I - dd) (Eq. 5): the rotation
 * R is unchanged (K_N - K_T multiplies a symmetric dd, which drops out of
 * the symmetry condition), and the stiffness gains
 *   (K_N/K_T - 1) a int f w d_i d_j d_s d_t dOmega
 * with w the same weight as M.  ratio_nt = K_N/K_T = (2 - nu)/(2 (1 - nu))
 * (Eqs. 6, 7) for both models.
 *
 * Voigt form of a transversely isotropic C (axis 3): c[0]=C11, c[1]=C33,
 * c[2]=C13, c[3]=C44 (= C2323), c[4]=C66 (= C1212), c[5]=C12. */
typedef enum {
  GN_MODULI_MODEL_LINEAR = 0, /* numbered as gn_dem_model */
  GN_MODULI_MODEL_HERTZ = 1
} gn_moduli_model;

typedef struct {
  gn_moduli_model model;
  double b, c;     /* Hertz: the state (Eq. 9) */
  double eps;      /* linear: the anisotropy of Eq. (21), |eps| <= 1 */
  double delta0;   /* linear: the initial volume strain (stiffness) */
  double khat;     /* coordination number */
  double ratio_nt; /* K_N/K_T: 1 is the paper's neglect (Eqs. 12, 24);
                      gn_moduli_kn_kt(nu) for grains of Poisson ratio nu */
} gn_moduli_stiffness_spec;

/* K_N/K_T = (2 - nu)/(2 (1 - nu)) from Eqs. (6), (7) (9/8 at nu = 0.2);
 * NaN unless -1 < nu < 1. */
double gn_moduli_kn_kt(double nu);

/* The full stiffness C_ijst per unit a.  The fourth moment of the Hertz
 * weight uses a GSL QAGS integral over the contact support (relative
 * tolerance 1e-13); the linear one is exact.  Returns GN_OK, GN_EINVAL
 * (bad spec), or the status of the quadrature (GN_ELOSS, GN_ESOLVER,
 * GN_ENOMEM). */
int gn_moduli_full_tensor(const gn_moduli_stiffness_spec *spec,
                          double C[3][3][3][3]);
/* ---- beyond the paper: the general engine --------------------------------
 *
 * An axisymmetric contact density given by its Legendre coefficients in the
 * normalisation of imole-2014 (Eq. 25, the Y_l^0 as written there, not the
 * orthonormal ones):
 *   f(theta)/k = [1 + e2 Y2 + e4 Y4 + e6 Y6]/(4 pi),  x = cos(theta),
 *   Y2 = 3x^2 - 1,  Y4 = 35x^4 - 30x^2 + 3,  Y6 = 231x^6 - 315x^4 + 105x^2 - 5
 * (Eq. 21 of [LR16] is e2 = eps, e4 = e6 = 0), and a contact law with
 * stiffness ~ rho^exponent: exponent 0 (linear, K_T from rho = d Delta0/3,
 * weight sqrt(Delta0)) or 1/2 (Hertz, weight sqrt(b + c x^2)_+).  Both
 * anisotropies at once: exponent 1/2 with e2, e4, e6 != 0.  The moments
 * int f w x^j use I1, I2 for j <= 2 and GSL QAG/QAGS (a private moment
 * quadrature, tolerance 1e-13) above; the linear ones are exact. */
typedef struct {
  double e2, e4, e6; /* Legendre coefficients (imole-2014 Eq. 25) */
  double exponent;   /* 0 or 0.5 */
  double b, c;       /* exponent 0.5: the state (Eq. 9) */
  double delta0;     /* exponent 0: initial volume strain (> 0) */
  double khat;       /* coordination number */
  double ratio_nt;   /* K_N/K_T (1: the paper's neglect) */
} gn_moduli_general;

/* The stiffness C_ijst per unit a, and (if st != NULL) the state alpha,
 * beta, kappa of its K_T part.  GN_EDOM when the density is negative
 * somewhere on the sphere (checked at 2001 points of x and at the extrema
 * of the polynomial), GN_EINVAL for an exponent other than 0 or 0.5 or a
 * bad parameter, or the status of the quadrature. */
int gn_moduli_general_tensor(const gn_moduli_general *g, double C[3][3][3][3],
                             gn_moduli_state *st);

/* 6x6 Voigt matrix of a tensor with minor symmetries (order 11 22 33 23 13
 * 12, engineering shear strains), and the constants of a transversely
 * isotropic one: c5[0..5] = C11 C33 C13 C44 C66 C12. */
void gn_moduli_voigt(double C[3][3][3][3], double V[6][6]);
void gn_moduli_voigt_ti(double V[6][6], double c5[6]);

#ifdef __cplusplus
}
#endif
#endif /* GN_MODULI_H */
