/* gn_polar.h -- directional micro-structure: polar distributions of the
 * contacts and their forces about an axis, the harmonic anisotropy
 * descriptors eps2, eps4, eps6, force PDFs in cones, per-size statistics.
 *
 * Sources: imole-2014 §V, Appendix A (constant bin width and constant
 * height averaging), Appendix B (fit methods M1-M3), Eqs. 24-25, Table III;
 * §IV F (force PDFs in cones |n.a| > chi); kumar-2014 Figs. 4, 9, 13,
 * Eq. 7 (C(r)), Eq. 14 (per-radius fabric).
 *
 * Angles.  theta is the angle between the contact normal n and the unit
 * axis a, computed as atan2(|n x a|, n.a) (no loss near the pole).  With
 * fold (the default of the tools) n and -n are the same contact and theta
 * is folded onto [0, pi/2] (x = |cos theta| in [0, 1]); else theta is in
 * [0, pi] (x = cos theta in [-1, 1]).
 *
 * Normalisation (imole App. A.1): the density P over the sphere, azimuth
 * averaged, with int_0^pi P(theta) sin theta dtheta = 1, so that an
 * isotropic set has P = 1/2 = a0 (Eq. 24, "a0 ~ 0.5").  The bin estimate
 * uses the exact solid angle of the annulus, P_b = phi_b / (g dx_b) with
 * dx_b = cos theta_lo - cos theta_hi and g = 2 when folded (each bin stands
 * for its mirror image too), 1 unfolded; the paper's sin theta dtheta form,
 * P_sin = phi_b / (g dtheta sin theta_mid), is reported beside it.
 *
 * Harmonics (imole Eq. 25, Y_l as written there, not the orthonormal
 * spherical harmonics): Y2 = 3x^2 - 1, Y4 = 35x^4 - 30x^2 + 3,
 * Y6 = 231x^6 - 315x^4 + 105x^2 - 5, i.e. Y_l = c_l P_l with c_l = 2, 8,
 * 16 (P_l the Legendre polynomials), and
 *     P(theta) = a0 [1 + eps2 Y2 + eps4 Y4 + eps6 Y6]      (Eq. 25)
 * (Eq. 24 is order 2).  The descriptors, by method:
 *   moment  eps_l = ((2l+1)/c_l) <P_l(x)> over the contacts (unbiased, no
 *           bins; a0 = 1/2 exactly), standard error from the sample
 *           covariance of the P_l over sqrt(N);
 *   m1      the density P_b of constant-width bins fitted with Eq. 25
 *           (a0 free);
 *   m2      the fractions phi_b of constant-height bins fitted with a0 =
 *           1/2 held;
 *   m3      the fractions phi_b of constant-width bins fitted with Eq. 25
 *           times the bin's solid angle (a0 free).
 * Each bin's model is the exact integral of Eq. 25 over the bin (in x),
 * so no method carries a bin-width bias; the paper's point-wise forms are
 * the midpoint approximations of these.  The binned fits are linear least
 * squares (gn_fit_lsq, LAPACKE) in (a0, a0 eps_l) -- or eps_l for m2 --;
 * with GN_POLAR_WEIGHT_PAPER (the default) every bin has weight 1 in the
 * method's own quantity as in imole App. B (m1 then weights the noisy
 * pole bins up, m3 down), with GN_POLAR_WEIGHT_COUNTS the bins are
 * weighted by the inverse multinomial variance (iterated twice; m1 and m3
 * then coincide).  Standard errors come from the per-bin counts, not from
 * the scatter: the multinomial covariance of the fractions at the fitted
 * density, propagated through the linear estimator (the sandwich
 * (A'WA)^-1 A'W S W A (A'WA)^-1), and eps_l = (a0 eps_l)/a0 by the delta
 * method.
 *
 * Forces.  fn(theta), ft(theta), psi(theta) = <f_t/(mu f_n)> (App. A.1)
 * are per-bin means; their fits take the same Eq. 25 form f(theta) =
 * b0 [1 + sum eps_l Y_l] with b0 free (the a0 fields), by every method:
 *   moment  no bins: least squares over the contacts of f = g0 + sum g_l
 *           P_l(x), i.e. the moment equations <q (f - q'g)> = 0 with q =
 *           (1, P_2, P_4, P_6), from sums kept beside the bins; b0 = g0,
 *           eps_l = g_l/(c_l g0).  Unbiased for the conditional mean
 *           whatever the contact density (with an isotropic density it is
 *           eps_l = ((2l+1)/c_l) <f P_l>/<f>, the analogue of the density's
 *           moment estimate).  Errors by the delete-a-group jackknife over
 *           GN_POLAR_GROUPS groups of the contacts (no assumption on the
 *           spread of f; with fewer than one contact per group: NaN and
 *           FEW_CONTACTS);
 *   m1, m2  the bin means of width (m1) or height (m2) bins, each bin's
 *           model the average of Eq. 25 over the bin;
 *   m3      the bin means times the bin's solid angle g dx (width bins)
 *           against Eq. 25 times g dx.
 * With GN_POLAR_WEIGHT_PAPER every bin has unit weight in its method's
 * quantity, with GN_POLAR_WEIGHT_COUNTS the inverse squared standard
 * error of its mean (m1 and m3 then coincide); bins with fewer than two
 * values are left out.  The errors are the sandwich with the bins'
 * squared standard errors; when a bin's values are equal up to rounding
 * (se below 1e-12 of the largest |mean|) count weights fall back to unit
 * weights and the errors to the scatter about the fit.
 *
 * Goodness of fit: chi2 is Pearson's sum (C_b - N p_b)^2 / (N p_b) of the
 * counts against the fitted bin probabilities p_b (for the moment method
 * on the width bins the caller supplies), dof = bins - 1 - (number of
 * eps); for the force fits sum ((mean_b - <f>_b)/se_b)^2 of the bin means
 * against the fitted function's bin averages (moment: on the histogram
 * given), over the bins with two or more values and se_b above 1e-12 of
 * the largest |mean_b|, dof = those bins - parameters.
 *
 * Order selection (gn_polar_order_select): the lowest order L in {2, 4,
 * 6} whose left-out coefficients eps_l, l > L, of the order-6 result are
 * jointly consistent with zero by a Wald test at level alpha:
 * W = e' C^-1 e < chi2_k quantile 1 - alpha (k = number of left-out
 * coefficients).  A chi-squared, not an F, test: the variances are known
 * from the counting statistics, not estimated from the residuals; and a
 * stated level rather than AIC (AIC adds a term when its Delta chi2 > 2,
 * a test at the fixed level 16 % for one coefficient).
 */
#ifndef GN_POLAR_H
#define GN_POLAR_H

#include <stddef.h>

#include "gn_error.h"
#include "gn_state.h"
#include "gn_snapshot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_POLAR_BINNING_WIDTH = 0, /* constant dtheta (imole App. A.1) */
  GN_POLAR_BINNING_HEIGHT = 1 /* constant dh = d(cos theta) (App. A.2) */
} gn_polar_binning;

typedef enum {
  GN_POLAR_METHOD_MOMENT = 0,
  GN_POLAR_METHOD_M1 = 1,
  GN_POLAR_METHOD_M2 = 2,
  GN_POLAR_METHOD_M3 = 3
} gn_polar_method;
#define GN_POLAR_NMETHODS 4

typedef enum {
  GN_POLAR_QUANTITY_CONTACTS = 0, /* the contact density P(theta) */
  GN_POLAR_QUANTITY_FN = 1,       /* mean normal force f_n(theta) */
  GN_POLAR_QUANTITY_FT = 2,       /* mean tangential force f_t(theta) */
  GN_POLAR_QUANTITY_PSI = 3       /* mobilised friction psi_t(theta) */
} gn_polar_quantity;
#define GN_POLAR_NQUANTITIES 4

typedef enum {
  GN_POLAR_WEIGHT_PAPER = 0, /* unit weight in each method's quantity */
  GN_POLAR_WEIGHT_COUNTS = 1 /* inverse multinomial variance */
} gn_polar_weight;

/* Flag bits (the `flags` columns of granum-polar(1)). */
enum {
  GN_POLAR_FLAG_NO_CONTACTS = 1,   /* no contact: everything NaN */
  GN_POLAR_FLAG_FEW_CONTACTS = 2,  /* fewer than 2 contacts (or, per bin,
                                      in the bin): no standard error */
  GN_POLAR_FLAG_FEW_BINS = 4,      /* fewer non-empty (usable) bins than
                                      parameters: fit not done, NaN */
  GN_POLAR_FLAG_NO_MU = 8,         /* psi asked without mu > 0: NaN */
  GN_POLAR_FLAG_NEG_DENSITY = 16,  /* the fitted density is <= 0 in a bin
                                      holding contacts: chi2 = inf */
  GN_POLAR_FLAG_SINGULAR = 32,     /* the design is rank-deficient */
  GN_POLAR_FLAG_NO_AXIS = 64,      /* the eigen-axis is not defined (two
                                      largest eigenvalues equal) */
  GN_POLAR_FLAG_EMPTY_CONE = 128,  /* no contact in the cone: PDF NaN */
  GN_POLAR_FLAG_ZERO_BRANCH = 256, /* contacts without a direction (|l| = 0,
                                      or a wall contact without geometry)
                                      were left out */
  GN_POLAR_FLAG_NOT_DEFINED = 512, /* not defined (sizes: equal radii) */
  GN_POLAR_FLAG_OPEN_BOX = 1024    /* granum polar: the box is not periodic
                                      along some axis (walls, a free
                                      surface): the statistics are over
                                      every contact in the box */
};

/* ---- the histogram: one pass over the contacts ---------------------- */

/* The sums over the contacts that the unbinned (moment) estimates need,
 * kept in GN_POLAR_GROUPS groups (contact k of a histogram goes to group
 * k mod GN_POLAR_GROUPS) so that the force fits get jackknife errors.
 * With q = (P_2, P_4, P_6)(cos theta): n, sum q, sum q_i q_j (upper
 * triangle 22 24 26 44 46 66) over all contacts; per force quantity Q (f_n,
 * f_t, psi): sum Q, sum Q q, sum Q^2; and n, sum q, sum q q over the
 * contacts that enter psi (f_n > 0, f_t finite, mu > 0). */
#define GN_POLAR_GROUPS 20
#define GN_POLAR_GUESS 1024
typedef struct {
  double n, p[3], pp[6];
  double q[3][5]; /* [fn, ft, psi][sum Q, sum Q P2, Q P4, Q P6, sum Q^2] */
  double psi_n, psi_p[3], psi_pp[6];
} gn_polar_msum;

/* Per-bin accumulators of one snapshot (caller-owned; init allocates, reset
 * empties for the next snapshot, free releases).  The per-bin force sums
 * are shifted by the first value k that entered the bin (the shifted-data
 * algorithm: no division per contact, no loss when the mean is large
 * against the spread): s1 = sum (v - k), s2 = sum (v - k)^2, so that the
 * mean is k + s1/C and the sum of squared deviations s2 - s1^2/C. */
typedef struct {
  size_t nbins;
  gn_polar_binning binning;
  int fold;       /* 1: theta in [0, pi/2] */
  double mu;      /* friction coefficient for psi; NaN or <= 0: no psi */
  size_t n;       /* contacts added */
  size_t skipped; /* contacts without direction (gn_polar_hist_snapshot) */
  size_t *count;  /* contacts per bin */
  double *fn_k, *fn_s1, *fn_s2; /* shifted sums, see above */
  double *ft_k, *ft_s1, *ft_s2;
  double *psi_k, *psi_s1, *psi_s2;
  size_t *psi_n; /* contacts with f_n > 0 that enter psi */
  gn_polar_msum msum[GN_POLAR_GROUPS]; /* the moment sums by group */
  /* bin location (internal): cos and sin of the width bins' edges
   * (nbins + 1 each), 1/dh; width bins: a first guess of the bin in
   * GN_POLAR_GUESS cells of cos theta, corrected against the edges */
  double *edge_c, *edge_s, inv_w;
  unsigned *guess;
} gn_polar_hist;

/* nbins >= 1; GN_EINVAL (bad arguments) or GN_ENOMEM. */
int gn_polar_hist_init(gn_polar_hist *h, size_t nbins, gn_polar_binning binning,
                       int fold, double mu);
void gn_polar_hist_reset(gn_polar_hist *h);
void gn_polar_hist_free(gn_polar_hist *h);

/* One contact with cos theta = c = n.a, sin theta = s = |n x a| (s >= 0,
 * c^2 + s^2 = 1), normal force fn, tangential force magnitude ft (NaN when
 * unknown). */
void gn_polar_hist_add(gn_polar_hist *h, double c, double s, double fn,
                       double ft);

/* The direction and forces of contact k of a snapshot (the conventions of
 * gn_state.h: branch from j to i, f_n = f.n, f_t = |ft| or
 * |f - f_n n|): unit normal n, fn, ft.  Returns 1, or 0 when the contact
 * has no direction (|l| = 0, a wall contact without geometry) or is open
 * (delta < 0, skipped as gn_state_compute does) -- *open tells which. */
int gn_polar_contact(const gn_snapshot *s, size_t k, double n[3], double *fn,
                     double *ft, int *open);

/* Add every closed contact of s about the unit axis a (|a| = 1 within
 * 1e-12, else GN_EINVAL) to each of the nh histograms h[] (one pass over
 * the contacts); contacts without direction are counted in h[k]->skipped. */
int gn_polar_hist_snapshot(gn_polar_hist *const *h, size_t nh,
                           const gn_snapshot *s, const double a[3]);

/* The geometry and estimates of bin b. */
typedef struct {
  double theta_lo, theta_hi, theta; /* edges and centre (radians); for
                                       height bins theta is the angle of
                                       the segment's mid-height */
  double dx;       /* cos theta_lo - cos theta_hi (exact solid angle / 2pi) */
  size_t count;    /* C_b */
  double frac;     /* phi_b = C_b / N */
  double P, P_err; /* phi_b / (g dx), binomial standard error */
  double P_sin;    /* phi_b / (g dtheta sin theta) (imole App. A.1) */
  double fn, fn_err, ft, ft_err; /* per-bin means, sd/sqrt(C_b) */
  double psi, psi_err;
  size_t psi_n;
  unsigned flags;
} gn_polar_bin;

int gn_polar_hist_bin(const gn_polar_hist *h, size_t b, gn_polar_bin *out);

/* ---- the descriptors ------------------------------------------------ */

typedef struct {
  gn_polar_quantity quantity; /* GN_POLAR_QUANTITY_CONTACTS */
  gn_polar_method method;     /* GN_POLAR_METHOD_MOMENT */
  int order;                  /* 2, 4 or 6 [6] */
  gn_polar_weight weight;     /* GN_POLAR_WEIGHT_PAPER */
} gn_polar_fit_opts;

void gn_polar_fit_opts_init(gn_polar_fit_opts *o);

typedef struct {
  gn_polar_quantity quantity;
  gn_polar_method method;
  int order;
  int fold;                  /* as the histogram (g = 2 when folded) */
  size_t n;                  /* contacts */
  size_t nbins;              /* bins of the fit (0 for moment) */
  size_t nbins_used;         /* non-empty (usable) bins */
  double a0, a0_err;         /* a0 (b0 for forces) */
  double eps[3], eps_err[3]; /* eps2, eps4, eps6 (0, err 0 beyond order) */
  double cov[4][4];          /* covariance of (a0, eps2, eps4, eps6) */
  double chi2, dof;          /* see above (NaN when not defined) */
  unsigned flags;            /* GN_POLAR_FLAG_* */
  int status;
} gn_polar_fit;

/* Fit the descriptors.  For the contact density: moment needs h (any
 * binning; its bins give chi2) -- or NULL bins for no chi2, i.e. pass the
 * width histogram --, m1 and m3 a width histogram, m2 a height histogram;
 * the same for the forces (moment: any binning, its bins give chi2).  A
 * wrong binning is GN_EINVAL.  A fit that cannot be done (no contacts, too
 * few bins, psi without mu, a singular design) returns GN_OK with NaN
 * results and the flag; GN_ESOLVER/GN_ENOMEM for failures. */
int gn_polar_fit_compute(const gn_polar_hist *h, const gn_polar_fit_opts *o,
                         gn_polar_fit *r);

/* The lowest order accepted by the Wald test at level alpha (0 < alpha <
 * 1) on the left-out coefficients of r (an order-6 result), and the
 * p-value of the test at that order (1 for order 6).  GN_EINVAL when r is
 * not of order 6; GN_EDOM (order 0, p NaN) when r's errors are NaN. */
int gn_polar_order_select(const gn_polar_fit *r, double alpha, int *order,
                          double *pvalue);

/* The fitted function at cos theta = x (density: P; forces: the mean),
 * and the probability of the interval [x_lo, x_hi] of x under a density
 * result (folded or not as the histogram: g (x_hi - x_lo) a0 [...]). */
double gn_polar_fit_eval(const gn_polar_fit *r, double x);
double gn_polar_fit_integral(const gn_polar_fit *r, double x_lo, double x_hi);

/* Y_l of imole Eq. 25 (l = 0, 2, 4, 6; NaN for others) and its integral
 * int_0^x Y_l. */
double gn_polar_Y(int l, double x);
double gn_polar_Y_int(int l, double x);

/* ---- force PDFs in cones (imole-2014 §IV F) --------------------------- */

/* The normalised normal-force density P(f/<f_all>) of the contacts within
 * the cone |n.a_k| > chi about each of three axes a_k and of all contacts,
 * and the same for the tangential force (normalised by <f_t> of all
 * contacts).  P = count / (n_set df) in each bin of f* = f/<f_all>, so
 * that sum P df = the fraction of the set inside [fmin, fmax]. */
typedef struct {
  size_t nbins; /* force bins [40] */
  int log;      /* 1: logarithmic bins (geometric edges) [0] */
  double fmin;  /* lower end of f* [0; 1e-3 with log] */
  double fmax;  /* upper end of f* [5] */
  double chi;   /* cone cut-off in [0, 1] [0.8] */
} gn_polar_pdf_opts;

void gn_polar_pdf_opts_init(gn_polar_pdf_opts *o);

/* Sets of gn_polar_pdf.count: normal all, normal in cones 1-3, tangential
 * all, tangential in cones 1-3. */
#define GN_POLAR_PDF_NSETS 8

typedef struct {
  gn_polar_pdf_opts o;
  size_t n;         /* contacts with a direction */
  size_t n_cone[3]; /* in the cone about each axis */
  double fn_mean;   /* <f_n> over all contacts (the scale of f*) */
  double ft_mean;   /* <|f_t|> over all contacts */
  size_t *count;    /* GN_POLAR_PDF_NSETS x nbins */
  size_t outside[GN_POLAR_PDF_NSETS]; /* beyond [fmin, fmax] */
  unsigned flags; /* NO_CONTACTS; EMPTY_CONE (some cone is empty) */
} gn_polar_pdf;

/* GN_EINVAL for bad options (nbins < 1, chi outside [0, 1], fmax <= fmin,
 * fmin <= 0 with log), GN_ENOMEM. */
int gn_polar_pdf_init(gn_polar_pdf *p, const gn_polar_pdf_opts *o);
void gn_polar_pdf_free(gn_polar_pdf *p);
/* Two passes over the contacts of s (the means, then the bins) about the
 * unit axes a[0..2]. */
int gn_polar_pdf_snapshot(gn_polar_pdf *p, const gn_snapshot *s,
                          const double a[3][3]);
/* Bin b: edges of f*, its centre (arithmetic; geometric with log) and the
 * densities of the sets (NaN for an empty set or a zero mean force). */
int gn_polar_pdf_bin(const gn_polar_pdf *p, size_t b, double *lo, double *hi,
                     double *mid, double P[GN_POLAR_PDF_NSETS]);

/* ---- per-size quantities (kumar-2014 Figs. 4, 9, 13, Eqs. 7, 14) ----- */

/* Per class of the scaled radius r_sc = (r - r_min)/(r_max - r_min) in
 * nbins equal classes (r_min, r_max of the snapshot). */
typedef struct {
  double rsc_lo, rsc_hi, rsc; /* class edges and centre */
  double r;                   /* mean radius of the class's particles */
  size_t N;                   /* particles in the class */
  size_t N4;                  /* of which not rattlers */
  double C;                   /* contacts per particle (all particles) */
  double Cstar;               /* contacts per non-rattler, rattlers removed */
  double delta_r;  /* <delta>/<r>: mean overlap of the class's contacts
                      over the mean radius of the snapshot (kumar Fig. 4) */
  double F[6];     /* Eq. 14 fabric F(r) (xx yy zz xy xz yz) */
  double Fv;       /* tr F(r) */
  double Fdev;     /* sqrt(3 J2) of F(r) (Fig. 13) */
  double C_theory; /* 4 pi cs / Omega(r) at r (gn_poly_coord_r) */
  unsigned flags;
} gn_polar_size_class;

typedef struct {
  size_t nbins;
  int cmin;        /* rattlers: fewer than cmin contacts [4] */
  int single_pass; /* in, set by the caller (zero-initialised: 0): 1 one
                      rattler test, no iterative removal (gn_state's
                      single_pass) */
  double rmin, rmax, rmean;
  double Cstar; /* M4/N4 of the snapshot */
  double cs;    /* compacity of the theory curve (see below) */
  gn_polar_size_class *cls;
  unsigned char *gone; /* per particle: rattler */
  size_t gone_cap;
  unsigned flags;
} gn_polar_sizes;

/* Compute the classes of s.  The theory curve: C(r) = 4 pi cs/Omega(r)
 * (luding slides, gn_poly_coord_r) with the compacity cs fixed so that its
 * mean over kumar-2014 Eq. 7 (uniform in radius with the snapshot's <r>
 * and w = r_max/r_min, gn_poly_coord) equals the measured C*.  Overlaps
 * are the dump's delta, else r_i + r_j - |l| (pairs only).  w (may be
 * NULL) is gn_state's workspace for the rattler removal.  GN_EINVAL for
 * nbins < 1 or cmin < 1, GN_ENOMEM; a snapshot of equal radii has one
 * class (flag NOT_DEFINED: r_sc is 0/0). */
int gn_polar_sizes_compute(gn_polar_sizes *z, const gn_snapshot *s,
                           size_t nbins, int cmin, gn_state_work *w,
                           gn_errctx *e);
void gn_polar_sizes_free(gn_polar_sizes *z);

/* Names: "width"/"height", "moment"/"m1"/"m2"/"m3", "contacts"/"fn"/
 * "ft"/"psi", "paper"/"counts"; parse returns GN_OK or GN_EINVAL. */
const char *gn_polar_method_name(gn_polar_method m);
int gn_polar_method_parse(const char *s, gn_polar_method *m);
const char *gn_polar_quantity_name(gn_polar_quantity q);
int gn_polar_quantity_parse(const char *s, gn_polar_quantity *q);
const char *gn_polar_binning_name(gn_polar_binning b);
int gn_polar_binning_parse(const char *s, gn_polar_binning *b);
const char *gn_polar_weight_name(gn_polar_weight w);
int gn_polar_weight_parse(const char *s, gn_polar_weight *w);

#ifdef __cplusplus
}
#endif
#endif /* GN_POLAR_H */
