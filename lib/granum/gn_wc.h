/* gn_wc.h -- the Wyart-Cates model of dense frictional suspensions
 * (ramola-slides Eqs. 2, 3, 4, 7, 8): flow curves, the DST boundary, the
 * shear-jamming line and the viscosity eta(mu).
 *
 * Conventions: phi the packing fraction, sigma the shear stress (> 0),
 * gdot the shear rate, eta = sigma/gdot the secant viscosity; every
 * function returns a GN_ status (GN_EDOM outside the model's domain, never
 * NaN) and writes its results through pointers.
 */
#ifndef GN_WC_H
#define GN_WC_H

#include <stddef.h>

#include "gn_common.h"
#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- dense suspensions: the Wyart-Cates model (ramola-slides) -------------
 * Fraction of frictional contacts f(sigma), sigma the shear stress > 0:
 *   GN_WC_FFORM_EXP_INV: f = exp(-sigma_star/sigma)     (Mari et al., Singh et
 * al.) GN_WC_FFORM_ONE_EXP: f = 1 - exp(-sigma/sigma_star) (Wyart & Cates 2014)
 * (the slides write phi_J(p), f of the pressure: with mu = sigma/P fixed
 * that is f(sigma) with sigma_star = mu P_star).
 * Eq. 8: phi_J(f) = phi_m f + phi_0 (1 - f), phi_m < phi_0 (frictional
 * jamming below frictionless).
 * Eq. 7: P = lambda gdot (phi_J - phi)^-2, with the stress ratio
 * mu = sigma/P held constant (the model's assumption), so that
 *   gdot(sigma) = sigma (phi_J(f(sigma)) - phi)^2 / (mu lambda),
 *   eta(phi, sigma) = sigma/gdot = mu lambda (phi_J - phi)^-2 (the secant
 *   viscosity; the differential one is d sigma/d gdot), for phi < phi_J.
 * At phi >= phi_J(f(sigma)) no flowing state exists (shear jammed):
 * GN_EDOM. */
typedef enum { GN_WC_FFORM_EXP_INV = 0, GN_WC_FFORM_ONE_EXP = 1 } gn_wc_fform;
typedef struct {
  double phi0;       /* frictionless jamming fraction (f = 0) */
  double phim;       /* frictional jamming fraction (f = 1), < phi0 */
  double sigma_star; /* onset stress of friction, > 0 */
  double lambda;     /* prefactor of Eq. 7 (a viscosity), > 0 */
  double mu;         /* stress ratio sigma/P, > 0 */
  gn_wc_fform fform;
} gn_wc_params;
/* phi0 = 0.64, phim = 0.58, sigma_star = 1, lambda = 1, mu = 1,
 * f = exp(-sigma_star/sigma). */
void gn_wc_params_init(gn_wc_params *p);
/* GN_EINVAL unless 0 < phim < phi0 and sigma_star, lambda, mu > 0, finite. */
int gn_wc_params_check(const gn_wc_params *p);
/* "expinv" | "oneexp" -> form; GN_EINVAL. */
int gn_wc_fform_parse(const char *s, gn_wc_fform *f);
const char *gn_wc_fform_name(gn_wc_fform f);

/* f(sigma) and df/dsigma; sigma > 0 (GN_EDOM otherwise). */
int gn_wc_fraction(const gn_wc_params *p, double sigma, double *f,
                   double *dfds);
/* Eq. 8 at the stress sigma: phi_J(f(sigma)). */
int gn_wc_phij(const gn_wc_params *p, double sigma, double *phij);
/* Eq. 7: the pressure P at phi, shear rate gdot >= 0 and stress sigma
 * (which sets f); phi < phi_J. */
int gn_wc_pressure(const gn_wc_params *p, double phi, double gdot, double sigma,
                   double *P);
/* The flow curve gdot(sigma) at phi, and d gdot / d sigma. */
int gn_wc_rate(const gn_wc_params *p, double phi, double sigma, double *gdot,
               double *dgdot_ds);
/* Secant viscosity eta(phi, sigma) = sigma/gdot. */
int gn_wc_viscosity(const gn_wc_params *p, double phi, double sigma,
                    double *eta);
/* All stresses sigma in [slo, shi] on the flow curve at phi with
 * gdot(sigma) = gdot (one on a monotonic curve, up to three on an S-shaped
 * one), found by scanning ln sigma on n_scan >= 3 points for sign
 * changes -- and, where the samples approach zero without crossing, by GSL
 * Brent minimisation for a dip through zero (two roots closer than the scan
 * step) -- and refining each bracket with GSL's Brent solver to 1e-14 in
 * ln sigma.  roots[] holds up to max_roots, ascending; *n their number.
 * GN_ESOLVER/GN_EMAXITER when GSL fails. */
int gn_wc_stress_roots(const gn_wc_params *p, double phi, double gdot,
                       double slo, double shi, size_t n_scan, double *roots,
                       size_t max_roots, size_t *n);
/* The DST boundary (Eq. 3): the stresses where d gdot/d sigma = 0 at phi,
 * in [slo, shi], by the same scan + Brent on d ln gdot/d ln sigma =
 *   1 + 2 sigma phi_J'(sigma)/(phi_J - phi).
 * For phi below the onset there are none (*n = 0). */
int gn_wc_dst_stresses(const gn_wc_params *p, double phi, double slo,
                       double shi, size_t n_scan, double *roots,
                       size_t max_roots, size_t *n);
/* The DST boundary as phi(sigma) (closed form from Eq. 3):
 *   phi_DST(sigma) = phi_J(sigma) + 2 sigma phi_J'(sigma). */
int gn_wc_dst_phi(const gn_wc_params *p, double sigma, double *phi);
/* The shear-jamming line phi = phi_J(f(sigma)) solved for sigma at phi
 * (phim < phi < phi0: one root; GN_EDOM outside), by Brent on
 * phi_J(sigma) - phi bracketed in [1e-12, 1e12] sigma_star. */
int gn_wc_jamming_stress(const gn_wc_params *p, double phi, double *sigma);
/* Eq. 2: eta = K mu / (mu - mu_c)^2, mu > mu_c >= 0, K > 0. */
int gn_wc_eta_mu_e(double K, double mu, double muc, gn_result *r);
/* Eq. 4's right-hand side (mu - mu_c)/(mu + mu_c), which follows from
 * Eqs. 2, 3 when eta is the secant viscosity sigma/gdot. */
int gn_wc_dst_mu_rhs(double mu, double muc, double *rhs);

#ifdef __cplusplus
}
#endif
#endif /* GN_WC_H */
