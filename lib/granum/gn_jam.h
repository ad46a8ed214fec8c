/* gn_jam.h -- state and jamming laws of frictionless granular packings
 * (kumar-2014 Eqs. 10-19, Tables 2, 3, A1; luding-slides "Constitutive model
 * for Pressure", "Table of Parameters" of Imole et al. 2013).  The
 * Wyart-Cates model of dense suspensions is in gn_wc.h.
 *
 * Conventions.
 *  - nu is the volume fraction (sum of particle volumes / box volume, the
 *    overlaps not subtracted, kumar-2014 Sec. 2.1), nuc the jamming volume
 *    fraction.  nu <= 1 is not enforced (overlapping soft spheres).
 *  - eps_v is the FULL volumetric (logarithmic) strain relative to jamming,
 *    the trace integral of kumar-2014 Sec. 2.2 (not the 1/3 tr E of Eq. 1),
 *    with compression negative: eps_v = -ln(nu/nuc) (luding-slides,
 *    "Scaled Pressure").  The laws take x = -eps_v = ln(nu/nuc) >= 0.
 *  - C is the coordination number with rattlers in the count of particles
 *    (C = M4/N, luding-slides "Coordination number"), C* = M4/N4 the
 *    corrected one, phi_r the rattler fraction, so C = C* (1 - phi_r).
 *  - p is the non-dimensional pressure p = 2<r> tr(sigma) / (3k) (Eq. 9);
 *    p*, B are non-dimensional in the same units.
 *  - Every law returns GN_EDOM (never NaN) outside its domain: w < 1,
 *    nu < nuc for the laws of the jammed state (Eqs. 10, 12, 13, 18),
 *    non-finite or non-positive arguments where the law needs them.
 *  - Error estimates (gn_result.err) treat the arguments and parameters as
 *    exact and bound the rounding of the evaluation (a few ulps of the
 *    terms, see jam.c); they are absolute and >= 0.
 */
#ifndef GN_JAM_H
#define GN_JAM_H

#include <stddef.h>

#include "gn_common.h"
#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- jamming volume fraction against polydispersity ----------------------
 * Eq. 11 (Ogarko & Luding 2012):
 *   nuc(w) = nuc_inf - (nuc_inf - nuc0) (3 w^-2 - 2 w^-3),
 * w = r_max/r_min >= 1 (w = +inf allowed: nuc_inf); nuc0 = nuc(1),
 * nuc_inf = nuc(w -> inf).  GN_EDOM for w < 1 or NaN. */
int gn_jam_nuc_e(double w, double nuc0, double nuc_inf, gn_result *r);
double gn_jam_nuc(double w, double nuc0, double nuc_inf);

/* The deformation modes of kumar-2014 Table 2. */
typedef enum {
  GN_JAM_MODE_ISO = 0,   /* isotropic compression */
  GN_JAM_MODE_UNI = 1,   /* uniaxial compression */
  GN_JAM_MODE_DEV = 2,   /* volume-conserving deviatoric */
  GN_JAM_MODE_OL2012 = 3 /* hard spheres, Ogarko & Luding (2012) */
} gn_jam_mode;
/* "iso", "uni", "dev", "ol2012" (case-insensitive) -> mode; GN_EINVAL. */
int gn_jam_mode_parse(const char *s, gn_jam_mode *m);
const char *gn_jam_mode_name(gn_jam_mode m);
/* Table 2: nuc0 and nuc_inf of a mode.  GN_EINVAL for an unknown mode. */
int gn_jam_table2(gn_jam_mode m, double *nuc0, double *nuc_inf);
/* Eq. 11 with Table 2's parameters of mode m. */
int gn_jam_nuc_mode_e(gn_jam_mode m, double w, gn_result *r);

/* ---- isotropic state laws ------------------------------------------------ */
typedef struct {
  double nuc;           /* jamming volume fraction of Eq. 10 */
  double nuc_c;         /* jamming volume fraction used in Eqs. 12, 13
                           (= nuc unless a set fitted it separately) */
  double p0, gamma_p;   /* Eq. 10 */
  double C0, C1, alpha; /* Eq. 12 (C0 = 6: isostatic, frictionless) */
  double phi_c, phi_v;  /* Eq. 13 */
  double g3;            /* polydispersity factor of F_v = g3 nu C (Eq. 8);
                           NaN when unknown */
} gn_jam_state;

/* C0 = 6, alpha = 0.60 (kumar-2014 Table A1), every other member NaN. */
void gn_jam_state_init(gn_jam_state *s);

/* eps_v = -ln(nu/nuc), the volumetric strain from jamming (compression
 * negative).  Defined for nu, nuc > 0 (both signs of the result). */
int gn_jam_strain_e(double nu, double nuc, gn_result *r);

/* Eq. 12: C*(nu) = C0 + C1 (nu/nuc_c - 1)^alpha, nu >= nuc_c, alpha > 0. */
int gn_jam_cstar_e(const gn_jam_state *s, double nu, gn_result *r);
double gn_jam_cstar(const gn_jam_state *s, double nu);

/* Eq. 13: phi_r(nu) = phi_c exp(-phi_v (nu/nuc_c - 1)), nu >= nuc_c. */
int gn_jam_rattlers_e(const gn_jam_state *s, double nu, gn_result *r);
double gn_jam_rattlers(const gn_jam_state *s, double nu);

/* C = C* (1 - phi_r), Eqs. 12 and 13 (luding-slides: C* = C/(1 - phi_r)). */
int gn_jam_coord_e(const gn_jam_state *s, double nu, gn_result *r);

/* Eq. 10: p* = p0 x (1 - gamma_p x), x = -eps_v >= 0 (GN_EDOM for x < 0:
 * below jamming, where the packing carries no pressure). */
int gn_jam_pstar_e(const gn_jam_state *s, double minus_eps_v, gn_result *r);
double gn_jam_pstar(const gn_jam_state *s, double minus_eps_v);

/* Eq. 10 solved for p: p = p*(x) nu C / nuc with x = ln(nu/nuc) and the
 * coordination number C given (C >= 0), nu >= nuc. */
int gn_jam_pressure_e(const gn_jam_state *s, double nu, double C, gn_result *r);
/* The same with C = C*(1 - phi_r) from Eqs. 12, 13. */
int gn_jam_pressure_law_e(const gn_jam_state *s, double nu, gn_result *r);

/* Bulk modulus (luding-slides "Constitutive model for Pressure"):
 *   B = dp/d(-eps_v) = nu dp/dnu
 *     = p0 F_v/(g3 nuc) [1 - 2 gamma_p x + x (1 - gamma_p x) dlnF_v/dx],
 * F_v = g3 nu C, so F_v/g3 = nu C and g3 cancels.
 * gn_jam_bulk_e takes C and dlnF_v/dx = 1 + (nu/C) dC/dnu from the caller;
 * gn_jam_bulk_law_e takes C = C*(1 - phi_r) from Eqs. 12, 13 and
 * differentiates it analytically (finite at nu = nuc for alpha > 0: the
 * term x dlnF_v/dx -> 0).  nu >= nuc. */
int gn_jam_bulk_e(const gn_jam_state *s, double nu, double C, double dlnFv_dx,
                  gn_result *r);
int gn_jam_bulk_law_e(const gn_jam_state *s, double nu, gn_result *r);

/* Isotropic fabric F_v = tr F = g3 nu C (kumar-2014 Sec. 2.2, Eq. 3);
 * g3 >= 1 (Eq. 8), nu > 0, C >= 0. */
int gn_jam_fabric_e(double g3, double nu, double C, gn_result *r);

/* ---- parameter laws of the reduced anisotropy model ----------------------
 * Eq. 18: Q(nu) = Q_max + Q_v exp(-alpha (nu/nuc - 1)), nu >= nuc. */
typedef struct {
  double Qmax, Qv, alpha;
} gn_jam_qcoef;
int gn_jam_qlaw_e(const gn_jam_qcoef *q, double nu, double nuc, gn_result *r);

/* The four parameters of Eqs. 16, 17. */
typedef enum {
  GN_JAM_QPARAM_SDEV_MAX = 0, /* s_dev^max, Eq. 16 */
  GN_JAM_QPARAM_BETA_S = 1,   /* beta_s, Eq. 16 */
  GN_JAM_QPARAM_FDEV_MAX = 2, /* F_dev^max, Eq. 17 */
  GN_JAM_QPARAM_BETA_F = 3    /* beta_F, Eq. 17 */
} gn_jam_qparam;
/* "sdevmax", "betas", "fdevmax", "betaf" -> parameter; GN_EINVAL. */
int gn_jam_qparam_parse(const char *s, gn_jam_qparam *q);
const char *gn_jam_qparam_name(gn_jam_qparam q);

/* Eq. 19: the coefficients of parameter `which` as functions of nuc alone,
 * Table 3's w-independent constants and the two linear laws
 *   Q_max = -1 + 1.7 nuc (s_dev^max),  Q_v = -0.9 + 1.6 nuc (F_dev^max);
 * Q_max = 0 for F_dev^max and beta_F (Sec. 5.2).  nuc in (0, 1]. */
int gn_jam_eq19_coef(gn_jam_qparam which, double nuc, gn_jam_qcoef *q);
/* Eq. 19 evaluated: Q(nu, nuc) with the coefficients above. */
int gn_jam_eq19_e(gn_jam_qparam which, double nu, double nuc, gn_result *r);

/* A full set of the four laws (from Table 3 by w, from Eq. 19 or from the
 * slides' calibration of Imole et al. 2013). */
typedef struct {
  double nuc;        /* jamming volume fraction the laws refer to */
  gn_jam_qcoef q[4]; /* indexed by gn_jam_qparam */
} gn_jam_qset;

/* ---- evolution laws (Eqs. 16, 17) -----------------------------------------
 * Q(eps_dev) = Q_max - (Q_max - Q_0) exp(-beta eps_dev), eps_dev >= 0,
 * beta >= 0 (s_dev with Q_max = s_dev^max, beta = beta_s; F_dev with
 * F_dev^max, beta_F).  Written as Q_max - (Q_max - Q_0) expm1-safe form. */
int gn_jam_evolution_e(double Qmax, double Q0, double beta, double eps_dev,
                       gn_result *r);
double gn_jam_evolution(double Qmax, double Q0, double beta, double eps_dev);

/* ---- shipped parameter sets (share/data) ----------------------------------
 * gn_jam_state_load: `spec` names a set:
 *   kumar2014:iso | kumar2014:uni | kumar2014:dev   Table A1 (by w; C0 = 6,
 *        alpha = 0.60 per its caption), files kumar2014-tableA1-MODE.tsv;
 *   imole2013:iso_g | iso | uni | d2 | d3           the slides' "Table of
 *        Parameters" (Imole et al. 2013), file imole2013-state.tsv; w is
 *        not used (pass NaN); nuc is the p* fit's, nuc_c the C* fit's.
 * For Table A1, w must be one of its rows (1, 1.3, ..., 5, 10) unless
 * `interpolate` is set: then the parameters are interpolated linearly in w
 * between the two neighbouring rows (1 <= w <= 10), and `note` says so.
 * `datadir` is the directory holding the files; NULL: gn_datadir().
 * `note` (may be NULL) receives a one-line provenance: file, row(s), and
 * "interpolated" when it was.  Errors: GN_EINVAL (unknown name, w not in
 * the table), GN_EIO/GN_EFORMAT (file), with a message in e. */
int gn_jam_state_load(const char *datadir, const char *spec, double w,
                      int interpolate, gn_jam_state *s, char *note,
                      size_t notelen, gn_errctx *e);

/* gn_jam_qset_load: `spec` names a set of Eq. 18 coefficients:
 *   kumar2014            Table 3 by w (file kumar2014-table3.tsv; w as
 *                        above, nuc = its nuc column);
 *   kumar2014:eq19       Eq. 19 with nuc = Eq. 11 DEV (Table 2) at w
 *                        (w >= 1), no file;
 *   imole2013            the slides' calibration (DEV2), file
 *                        imole2013-evolution.tsv, nuc = NaN (the caller
 *                        gives it).                                   */
int gn_jam_qset_load(const char *datadir, const char *spec, double w,
                     int interpolate, gn_jam_qset *q, char *note,
                     size_t notelen, gn_errctx *e);

#ifdef __cplusplus
}
#endif
#endif /* GN_JAM_H */
