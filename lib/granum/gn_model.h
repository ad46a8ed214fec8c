/* gn_model.h -- the anisotropy constitutive model of kumar-2014 Sec. 5
 * (Eq. 15; luding-slides "Anisotropy Model") and its reduced form (Eqs. 16,
 * 17; luding-slides "Reduced Theoretical Model") along strain paths,
 * integrated with SUNDIALS CVODE or, where it is exact, in closed form.
 *
 * Conventions (man granum-model says the same, with the equations).
 *  - Strains are true (logarithmic) strains, COMPRESSION POSITIVE, like the
 *    stress.  eps_v is the FULL volumetric strain (the trace integral of
 *    kumar-2014 Sec. 2.2, not Eq. 1's (1/3) tr E): eps_v = ln(nu/nu0), so
 *    that nu = nu0 exp(eps_v).  Eq. 15's D B delta eps_v with Eq. 1's eps_v
 *    and D = 3 is B delta eps_v here (B = nu dP/dnu, gn_jam_bulk_law_e).
 *  - eps_dev is the signed deviatoric strain Fsgn sqrt(3 J2(E)) (kumar-2014
 *    Eq. 6) with Fsgn = sgn(E_zz - (E_xx + E_yy)/2) (Sec. 4.3, uniaxial).
 *  - Stresses P, sigma_dev (signed, the same Fsgn), A, B, G^oct are in the
 *    unit of gn_jam's non-dimensional pressure, k/(2<r>) (kumar-2014 Eq. 9).
 *  - The direction d = sign(delta eps_dev) (+1 at the start) turns Eq. 15
 *    into a model that reverses: S = 1 - d s_dev/s_dev^max and
 *    delta A = beta_A (d A^max - A) |delta eps_dev|.  Read literally, Eq. 15's
 *    beta_A sign(de)(A^max - A) de = beta_A (A^max - A)|de| drives A to
 *    +A^max in both directions and S = 1 - s/s^max lets s_dev run away to
 *    -infinity on unloading; for d = +1 both readings are the paper's.
 *  - A = alpha0 p0 nu C F_dev: the slides' A ~ a0 F_v F_dev (k/(2<r>) units)
 *    with a0 = alpha0 p0/g3 (F_v = g3 nu C), for which the slides' other
 *    form A ~ alpha0* F_dev P nuc^2/(nu - nuc) is the same to first order
 *    in nu - nuc with alpha0* = alpha0.  alpha0 = 1 by default (no source
 *    calibrates it); alpha0 = 0 switches the coupling off.
 *  - G^oct = beta_s s_dev^max P / c_G, derived so that on a constant-volume
 *    path with A = 0 the model is Eq. 16 exactly (c_G = 1 in kumar-2014's
 *    form, D = 3 in the slides'): the product c_G G^oct, not G^oct, is what
 *    the calibration fixes, so both forms then differ only in the factor of
 *    the A delta eps_v coupling (c_A = 1 kumar-2014, 1/3 slides).
 *  - Below jamming (nu <= nu_jam, nu_jam = the pressure law's nuc until the
 *    pressure of the full model reaches 0 on unloading, then the nu where it
 *    did) the packing carries no stress: P = sigma_dev = A = s_dev = F_dev
 *    = 0, S = 1, and the memory of s_dev and A is lost.  The laws of Eq. 18
 *    below their own nuc take their value at it (Q_max + Q_v).
 *  - No globals; the library never prints: CVODE's messages are caught by
 *    an error handler and end up in the gn_errctx of the call.
 */
#ifndef GN_MODEL_H
#define GN_MODEL_H

#include <stddef.h>

#include "gn_common.h"
#include "gn_error.h"
#include "gn_jam.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_MODEL_KIND_FULL = 0,   /* Eq. 15: y = (P, sigma_dev, A) */
  GN_MODEL_KIND_REDUCED = 1 /* Eqs. 16, 17 as ODEs: y = (s_dev, F_dev),
                          P = the isotropic law of Eq. 10 */
} gn_model_kind;
typedef enum {
  GN_MODEL_FORM_KUMAR2014 = 0, /* d sigma_dev = D A d eps_v + G S d eps_dev */
  GN_MODEL_FORM_LUDING = 1     /* d sigma_dev = A d eps_v + D G S d eps_dev */
} gn_model_form;
typedef enum {
  GN_MODEL_METHOD_AUTO = 0,  /* closed form where exact, CVODE elsewhere */
  GN_MODEL_METHOD_CVODE = 1, /* CVODE */
  GN_MODEL_METHOD_CLOSED = 2 /* closed form: reduced model, constant volume */
} gn_model_method;
typedef enum { GN_MODEL_LMM_BDF = 0, GN_MODEL_LMM_ADAMS = 1 } gn_model_lmm;

/* "full"|"reduced", "kumar2014"|"luding", "auto"|"cvode"|"closed",
 * "bdf"|"adams" -> enum value; GN_EINVAL for others.  *_name the reverse. */
int gn_model_kind_parse(const char *s, gn_model_kind *k);
int gn_model_form_parse(const char *s, gn_model_form *f);
int gn_model_method_parse(const char *s, gn_model_method *m);
int gn_model_lmm_parse(const char *s, gn_model_lmm *l);
const char *gn_model_kind_name(gn_model_kind k);
const char *gn_model_form_name(gn_model_form f);
const char *gn_model_method_name(gn_model_method m);
const char *gn_model_lmm_name(gn_model_lmm l);

/* ---- the material ----------------------------------------------------------
 * The laws come from gn_jam: the isotropic state (p, C, B: Eqs. 10, 12, 13)
 * and the Eq. 18 coefficients of s_dev^max, beta_s, F_dev^max, beta_F.
 * Any of the constants below, when not NaN, replaces its law. */
typedef struct {
  gn_jam_state st; /* Eq. 10 (p0, gamma_p, nuc), Eqs. 12, 13 (C) */
  gn_jam_qset q;   /* Eq. 18 coefficients and their nuc (q.nuc) */
  double alpha0;   /* A = alpha0 p0 nu C F_dev [1] */
  double B;        /* bulk modulus (constant) */
  double goct;     /* octahedral shear modulus G^oct (constant) */
  double sdevmax, betas, fdevmax, betaf; /* Eqs. 16, 17 (constants) */
  double betaA; /* beta_A [beta_F, the reduced model's assumption] */
  double amax;  /* A^max [alpha0 p0 nu C F_dev^max] */
} gn_model_params;
/* alpha0 = 1, every override NaN; st, q as gn_jam_state_init and NaN. */
void gn_model_params_init(gn_model_params *p);

/* The moduli and parameters at volume fraction nu (and pressure P, for
 * G^oct).  jammed = 0 when nu <= st.nuc: then every modulus is 0. */
typedef struct {
  int jammed;
  double p_law; /* Eq. 10 pressure at nu, gn_jam_pressure_law_e */
  double C;     /* coordination number C* (1 - phi_r) (Eqs. 12, 13) */
  double B;     /* bulk modulus nu dp/dnu */
  double sdevmax, betas, fdevmax, betaf, betaA; /* Eq. 18 at nu */
  double ascale; /* A per unit F_dev: alpha0 p0 nu C */
  double amax;   /* A^max */
  double goct;   /* G^oct at P (derived unless given) */
} gn_model_moduli;
/* GN_EDOM when a law needed is undefined (a parameter missing or NaN),
 * GN_EINVAL for nu <= 0.  P = NaN: G^oct is not evaluated (NaN). */
int gn_model_moduli_at(const gn_model_params *p, gn_model_form form, double nu,
                       double P, gn_model_moduli *m);

/* ---- strain paths ----------------------------------------------------------
 * TABLE: nodes (t, eps_v, eps_dev), t strictly increasing, linear in t
 *        between nodes (every node is a kink: the integrator restarts there,
 *        and the direction d is that of the next segment with a change of
 *        eps_dev; a zero increment keeps d).
 * SINE:  eps_v = amp_v sin(2 pi t/period), eps_dev = amp_dev sin(...) on
 *        [0, t_end] (cyclic pure shear: amp_v = 0): smooth, the reversals
 *        where d eps_dev/dt = 0 are found by CVODE's rootfinding.
 * dir:   the unit stress-deviator direction (diagonal, sqrt(3 J2) = 1) for
 *        the stress tensor sigma = P I + sigma_dev dir; NaN when the path
 *        has none. */
typedef enum {
  GN_MODEL_PATH_KIND_TABLE = 0,
  GN_MODEL_PATH_KIND_SINE = 1
} gn_model_path_kind;
typedef struct {
  gn_model_path_kind kind;
  size_t n;
  const double *t, *eps_v, *eps_dev;    /* TABLE */
  double amp_v, amp_dev, period, t_end; /* SINE */
  double dir[3];
} gn_model_path;

/* The named directions of kumar-2014 Sec. 3 (compression positive): strain
 * E = eps * (direction): iso (1,1,1), uniaxial (0,0,1), d2 (-1,0,1),
 * d3 (-1/2,-1/2,1).  Per unit eps: *dv = d eps_v, *dd = d eps_dev, and dir
 * the unit stress-deviator direction (iso: 0). */
typedef enum {
  GN_MODEL_DIRNAME_ISO = 0,
  GN_MODEL_DIRNAME_UNIAXIAL = 1,
  GN_MODEL_DIRNAME_D2 = 2,
  GN_MODEL_DIRNAME_D3 = 3
} gn_model_dirname;
int gn_model_direction(gn_model_dirname d, double *dv, double *dd,
                       double dir[3]);
/* "iso", "uniaxial", "d2", "d3" -> direction; GN_EINVAL. */
int gn_model_dirname_parse(const char *s, gn_model_dirname *d);
/* The named paths (granum model --path): loading (and unloading) along
 * the direction of the same number (ISO .. D3 = GN_MODEL_DIRNAME_ISO ..
 * D3), or cyclic pure shear along d2 (CYCLIC).  "iso", "uniaxial", "d2",
 * "d3", "cyclic" <-> enum (case-insensitive); GN_EINVAL, NULL. */
typedef enum {
  GN_MODEL_PATHNAME_ISO = 0,
  GN_MODEL_PATHNAME_UNIAXIAL = 1,
  GN_MODEL_PATHNAME_D2 = 2,
  GN_MODEL_PATHNAME_D3 = 3,
  GN_MODEL_PATHNAME_CYCLIC = 4
} gn_model_pathname;
int gn_model_pathname_parse(const char *s, gn_model_pathname *p);
const char *gn_model_pathname_name(gn_model_pathname p);

/* GN_EINVAL with the node's index (0-based) in e->line = index + 1 and a
 * message when: fewer than 2 nodes, non-finite values, t not strictly
 * increasing (a non-monotonic path time); SINE: period, t_end <= 0. */
int gn_model_path_check(const gn_model_path *p, gn_errctx *e);
/* eps_v, eps_dev and their t-derivatives at t (right derivative at a
 * TABLE node; t clamped to the path's range). */
void gn_model_path_eval(const gn_model_path *p, double t, double *ev,
                        double *ed, double *dev, double *ded);
/* 1 when eps_v is the same at every t (a constant-volume path). */
int gn_model_path_isochoric(const gn_model_path *p);

/* ---- integration ----------------------------------------------------------
 */
typedef struct {
  gn_model_kind kind;     /* [full] */
  gn_model_form form;     /* [kumar2014] */
  gn_model_method method; /* [auto] */
  gn_model_lmm lmm;       /* [bdf] */
  double rtol;            /* relative tolerance [1e-8] */
  double atol;            /* absolute tolerance, in the unit of the
                             initial pressure (full) or of s_dev, F_dev
                             (reduced) [1e-12] */
  long max_steps;         /* CVODE steps per output interval [100000] */
} gn_model_opts;
void gn_model_opts_init(gn_model_opts *o);

/* The initial state at t = path start: nu0 > 0; P0 NaN: the Eq. 10 law at
 * nu0; s_dev^0 and F_dev^0 (Eqs. 16, 17) [0]. */
typedef struct {
  double nu0, P0, sdev0, fdev0;
} gn_model_init;
void gn_model_init_init(gn_model_init *i);

/* One output point. */
typedef struct {
  double t, eps_v, eps_dev, nu;
  double P, sdev_stress, s_dev, A, F_dev, S;
  double sigma[3]; /* sxx syy szz (NaN without a path direction) */
  gn_model_moduli m;
  int direction; /* d = +1 or -1 */
} gn_model_point;

typedef struct {
  gn_model_method used; /* GN_MODEL_METHOD_CLOSED or GN_MODEL_METHOD_CVODE */
  long steps, rhs_evals, roots, restarts;
} gn_model_stats;

/* Integrate along the path and fill out[k] at tout[k] (k < nout, tout
 * non-decreasing within the path's range).  Errors: GN_EINVAL (bad
 * options, path, tout; method closed where no closed form is exact:
 * the full model or a path that changes the volume), GN_EDOM (a law
 * undefined at a state reached, P0 > 0 below jamming), GN_ESOLVER (a CVODE
 * failure: the message has CVodeGetReturnFlagName's flag, the time and
 * CVODE's own message), GN_ENOMEM.  stats may be NULL. */
int gn_model_run(const gn_model_params *p, const gn_model_opts *o,
                 const gn_model_init *init, const gn_model_path *path,
                 size_t nout, const double *tout, gn_model_point *out,
                 gn_model_stats *stats, gn_errctx *e);

#ifdef __cplusplus
}
#endif
#endif /* GN_MODEL_H */
