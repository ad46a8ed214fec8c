/* gn_state.h -- the micro-macro state of one snapshot: volume fraction,
 * coordination number, rattlers, stress, fabric, strong/weak and
 * sliding/sticking contact classes.
 *
 * Sources: imole-2014 §III C-D (stress Eq. 12, pressure Eq. 13, fabric
 * Eqs. 15-16, non-dimensional pressure Eq. 21) and §IV D-E (strong/weak
 * Eq. 23, sliding/sticking, the classes wsl wst ssl sst); kumar-2014 §2.1
 * (C = M/N, rattlers, C* = M4/N4, phi_r); luding-slides "Coordination
 * number" (nu*, the rattler-free volume fraction).
 *
 * Conventions (those of gn_snapshot.h):
 *  - f is the total force on particle i[c] exerted by j[c];
 *  - the branch vector l points from j[c] to i[c]: the snapshot's branch
 *    field when present; else, from the contact point c,
 *        l = mi(x_i - c) - mi(x_j - c)
 *    (mi = minimum image; right even when r_i + r_j exceeds half the box);
 *    else the minimum-image difference mi(x_i - x_j) of the centres;
 *  - n = l/|l| is the contact normal (pointing into i), the normal force
 *    f_n = f.n (> 0 for repulsion); the tangential force is the snapshot's
 *    ft when present, else f - f_n n;
 *  - wall contacts (j = GN_SNAPSHOT_NO_PARTICLE) count as contacts of particle
 * i (in M, C, C*, the rattler test, fabric and the classes) and enter the
 *    stress with l = the branch field (read as the vector from the contact
 *    point to the centre of i), else x_i - c from the contact point.  A
 *    wall contact with neither has no lever arm: it is counted, but left
 *    out of stress and fabric, and GN_STATE_FLAG_WALL_NOGEOM is set;
 *  - a contact with an overlap field delta < 0 is open (kumar-2014 §2.1:
 *    only delta >= 0 contributes to the force network) and is skipped
 *    entirely; the number skipped is reported.
 *
 * Stress (imole Eq. 12), compression positive (the papers' convention):
 *     sigma_ab = (1/V) [ sum_p m_p v_a v_b  +  sum_c f_a l_b ]
 * where, with f the force on i and l from j to i, a repulsive contact
 * gives a positive-definite f (x) l.  (Eq. 12 writes "- sum f l" with the
 * branch vector taken from the particle to the contact; with this
 * snapshot's orientation the contact sum enters with +.)  The kinetic
 * term is present when the snapshot has velocities and masses.  With
 * tension_positive (LAMMPS `compute stress/atom`, YADE) both parts change
 * sign.  V is the box volume.  Units: force/length^2.
 *
 * Strong and weak (imole Eqs. 22-23: f* = f_n/<f_n> > 1 or < 1): strong
 * when f_n > <f_n> + strong_tol |<f_n>|, weak otherwise, so f* = 1 (equal
 * forces up to rounding, as on a lattice) is weak.  Sliding when |f_t| >=
 * mu f_n (1 - slide_tol) (every contact with f_n <= 0 slides).
 *
 * Fabric: Eq. 16 F_ab = (1/Nc) sum_c n_a n_b (Nc the contacts used; tr F =
 * 1), and Eq. 15, the volume-weighted F^v_ab = (1/V) sum_p V_p sum_{c of p}
 * n_a n_b = (1/V) sum_c (V_i + V_j) n_a n_b (V_j = 0 for a wall);
 * F_v = tr F^v (kumar-2014 Eq. 3 and below: F_v = g3 nu C), and the measured
 * g3 = F_v / (nu C).
 *
 * Regions (opts.region): the state of the material in a region R of volume
 * V_R (gn_region.h).  Particle p weighs w_p in R: the fraction of its
 * volume inside (GN_REGION_WEIGHT_VOLUME, the default: exact, so that nu
 * is right however small the region) or 1 when its centre is inside
 * (GN_REGION_WEIGHT_CENTRE, the Heaviside coarse graining of gn_cg).
 * Contact c weighs w_c, the fraction of its branch vector inside R (the
 * weighting under which the stresses of sub-volumes add up to that of the
 * whole, and the Heaviside limit of gn_cg's line integral).  Then
 *     N = sum_p w_p,  nu = sum_p w_p V_p / V_R,  <r> = sum_p w_p r_p / N,
 *     M = sum_p w_p C_p (C_p the contacts of p, all of them), C = M / N,
 *     N4, M4, nu* the same over the non-rattlers (rattlers are found on
 *     the whole network),
 *     sigma = (1/V_R) [ sum_p w_p m_p v v + sum_c w_c f (x) l ],
 *     F = sum_c w_c n n / sum_c w_c,
 *     F^v = (1/V_R) sum_c (w_i V_i + w_j V_j) n n,
 *     <f_n> and the classes with the contacts weighted by w_c;
 * `contacts` and `walls` count the records with w_c > 0.  Without a region,
 * opts.volume (when not NaN) replaces the box volume, all weights 1.  When
 * neither is given and the box is not periodic along some axis, flag
 * GN_STATE_FLAG_NONPERIODIC says that the state is a box average.
 *
 * External forces (opts.external): when the snapshot has the total force
 * F_i on each particle (GN_SNAPSHOT_HAS_FORCE, LAMMPS fx fy fz), the
 * residual r_i = F_i - sum_c f_ic - m_i g (the contacts of the snapshot on
 * i, opts.gravity g) is the force of walls and fixes the dump does not
 * list.  It enters the stress as a boundary contact at the particle's
 * surface opposite to it: (1/V) sum_i w_i r_i (x) b_i, b_i = a_i r_i/|r_i|
 * (the branch vector from that point to the centre; exact in direction
 * for a frictionless flat wall, off by the overlap in length; tilted with
 * the force by wall friction, so that its normal part is a_i cos(theta),
 * theta = atan(|f_t|/f_n), instead of a_i - delta: 1.7 % low on the wall
 * term of tests/tools/lammps-bed.sh), w_i the fraction of b_i inside a
 * region (1 without one).  Wall contacts in the snapshot (LAMMPS's fix
 * wall/gran ... contacts columns) are exact and are not in the residual;
 * prefer them (granum-state(1), Walls).
 *
 * The work is one pass over the contacts for every quantity but two: the
 * strong/weak split needs <f_n> first (the classes' contacts are summed in
 * buckets of f_n during the pass, a 2-byte key each in the workspace, and
 * only those of the bucket the threshold falls in are taken one by one
 * again: exact classes, sums that differ from the order read by rounding),
 * and the iterative rattler removal walks the contact graph (O(N + M),
 * adjacency in the workspace).  Only what o->want asks for is computed; the
 * workspace holds O(N + M) indices when rattlers are asked, and a 2-byte
 * key a contact with the f_n buckets when the strong/weak classes are.
 */
#ifndef GN_STATE_H
#define GN_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "gn_error.h"
#include "gn_region.h"
#include "gn_snapshot.h"
#include "gn_tensor.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What to compute (gn_state_opts.want); each bit brings in what it needs. */
enum {
  GN_STATE_WANT_NU = 1u << 0,       /* V, nu, <r> */
  GN_STATE_WANT_COORD = 1u << 1,    /* M, C */
  GN_STATE_WANT_RATTLERS = 1u << 2, /* N4, M4, C*, phi_r, nu* */
  GN_STATE_WANT_STRESS = 1u << 3, /* contact stress (+ kinetic when present) */
  GN_STATE_WANT_FABRIC = 1u << 4, /* Eq. 16 */
  GN_STATE_WANT_FABRIC_V = 1u << 5, /* Eq. 15, F_v, g3 */
  GN_STATE_WANT_CLASSES = 1u << 6,  /* <f_n>, strong/weak, sliding, wsl.. sst */
  GN_STATE_WANT_SUBNET = 1u << 7,   /* stress and fabric of strong and weak */
  GN_STATE_WANT_SIGMA_DEC = 1u << 8,     /* decomposition of the stress */
  GN_STATE_WANT_FABRIC_DEC = 1u << 9,    /* ... of the fabric of Eq. 16 */
  GN_STATE_WANT_FABRIC_V_DEC = 1u << 10, /* ... of the fabric of Eq. 15 */
  GN_STATE_WANT_STRAIN = 1u << 11,       /* the box's true strain against
                                            gn_state_opts.strain_ref */
  GN_STATE_WANT_ALL = (1u << 12) - 1
};

/* Flag bits of gn_state.flags (the `flags` column of granum-state(1)). */
enum {
  GN_STATE_FLAG_NO_CONTACTS = 1, /* no (closed) contact: fabric, <f_n> NaN */
  GN_STATE_FLAG_WALL_NOGEOM = 2, /* a wall contact without branch or contact
                               point was left out of stress and fabric */
  GN_STATE_FLAG_NO_KINETIC = 4,  /* no velocities or masses: kinetic part 0 */
  GN_STATE_FLAG_ZERO_BRANCH = 8, /* a contact with |l| = 0 (coincident centres):
                               left out of fabric and classes */
  GN_STATE_FLAG_NO_MU = 16,      /* sliding classes asked without mu: NaN */
  GN_STATE_FLAG_NO_RATTLER_FREE = 32,  /* every particle is a rattler: C* NaN */
  GN_STATE_FLAG_SIGMA_DEGEN = 64,      /* two stress eigenvalues equal: their
                                          angles NaN (gn_tensor.h) */
  GN_STATE_FLAG_FABRIC_DEGEN = 128,    /* the same for the fabric of Eq. 16 */
  GN_STATE_FLAG_NONPERIODIC = 256,     /* the box is not periodic along some
                                          axis (LAMMPS ff, fm, fs, sm ...) and
                                          the state is over the whole box:
                                          V includes empty space, nu and the
                                          stress are not bulk values */
  GN_STATE_FLAG_REGION_EMPTY = 512,    /* no particle weighs in the region:
                                          rmean, C, phi_r nan */
  GN_STATE_FLAG_NO_FORCE = 1024,       /* external asked, but the snapshot
                                          has no per-particle forces */
  GN_STATE_FLAG_CONTACTS_UNREAD = 2048 /* the snapshot's contacts were not
                                          read (the snapshot's bit
                                          GN_SNAPSHOT_HAS_CONTACTS_UNREAD):
                                          every column that needs them is
                                          NaN (C, rattlers, stress but pkin,
                                          fabric, classes), not the values of
                                          a packing without contacts; flags
                                          1 and 32 are not set */
};

enum { GN_STATE_NORMAL_BRANCH = 0, GN_STATE_NORMAL_DUMP = 1 };

typedef struct {
  unsigned want;         /* GN_STATE_* bits [GN_STATE_WANT_ALL] */
  int cmin;              /* rattler: fewer than cmin contacts [4] */
  int single_pass;       /* 1: one pass of the rattler test, no removal [0] */
  double mu;             /* friction coefficient for sliding; NaN = none */
  double slide_tol;      /* sliding when |f_t| >= mu f_n (1 - slide_tol)
                            [1e-9] */
  double strong_tol;     /* strong when f_n > <f_n> + strong_tol |<f_n>|
                            [1e-9] */
  int tension_positive;  /* stress sign: 0 compression positive [0] */
  double k;              /* normal stiffness for pnd; NaN = none [NaN] */
  int normal;            /* the contact normal n of the fabrics and of f_n:
                            GN_STATE_NORMAL_BRANCH the unit branch vector
                            [default], GN_STATE_NORMAL_DUMP the dump's own
                            normals where it has them (YADE's geometric
                            normal: utils.fabricTensor) */
  gn_tensor_opts tensor; /* axis and sign mode of the decompositions
                            [gn_tensor_opts_init] */
  const gn_box *strain_ref;       /* the reference box of the strain (caller's;
                                     must outlive the call); NULL: no strain is
                                     computed, its columns are NaN [NULL] */
  const gn_region *region;        /* the state of this region (gn_region.h; see
                                     "Regions" above) [NULL: the whole box] */
  gn_region_weight region_weight; /* how particles weigh in it
                                     [GN_REGION_WEIGHT_VOLUME] */
  double volume;     /* without a region: V instead of the box volume (the
                        material's volume, known to the caller) [NaN] */
  int external;      /* 1: add the boundary stress of the residual forces
                        (see "External forces" above) [0] */
  double gravity[3]; /* body force per unit mass taken out of the residual
                        (needs masses when not 0) [0 0 0] */
} gn_state_opts;

void gn_state_opts_init(gn_state_opts *o);

/* The results.  Tensors are full 3x3 row-major (xx xy xz yx yy yz zx zy
 * zz); the stress is not symmetric in general (friction, walls). */
typedef struct {
  unsigned done;  /* GN_STATE_* bits computed */
  unsigned flags; /* GN_STATE_* flag bits */
  long step;
  double time;             /* the snapshot's time; NaN when it has none */
  size_t n;                /* particles N */
  size_t contacts;         /* contact records used (closed; pairs + walls) */
  size_t walls;            /* of which wall contacts */
  size_t open;             /* records skipped for delta < 0 (these three
                              when any bit but GN_STATE_WANT_NU is asked) */
  double volume;           /* V: box volume, region volume or opts.volume */
  double nw;               /* particles in the region, sum of their weights
                              w_p (n without a region) */
  double rmean;            /* <r>, mean radius */
  double nu;               /* sum V_p / V */
  double M;                /* sum over particles of their contacts (a pair
                              counts for both: M = 2 pairs + walls) */
  double C;                /* M/N */
  double N4, M4;           /* particles with >= cmin contacts, their contacts */
  double Cstar;            /* M4/N4 */
  double phi_r;            /* (N - N4)/N */
  double nustar;           /* volume fraction without rattlers */
  double sigma[9];         /* stress, contact + kinetic */
  double sigma_kin[9];     /* its kinetic part */
  double sigma_ext[9];     /* its external part (opts.external) */
  int ext;                 /* opts.external was set */
  double fabric[9];        /* Eq. 16 */
  double fabric_v[9];      /* Eq. 15 */
  double Fv;               /* tr F^v */
  double g3;               /* F_v / (nu C) */
  double fn_mean;          /* <f_n> over the contacts */
  double n_strong, n_weak; /* f_n > <f_n> + strong_tol |<f_n>|, the others */
  double n_sliding, n_sticking; /* |f_t| >= mu f_n (1 - tol) or not */
  double n_wsl, n_wst, n_ssl, n_sst;
  double sigma_strong[9], sigma_weak[9];   /* contact stress of each */
  double fabric_strong[9], fabric_weak[9]; /* Eq. 16 within each */
  double pnd; /* 2 <r> p / k (imole Eq. 21); NaN without k or WANT_NU */
  /* the decompositions of the symmetric parts (all NaN when one fails) */
  gn_tensor_decomp sigma_dec, fabric_dec, fabric_v_dec;
  gn_box box;       /* the snapshot's box (always copied) */
  double strain[6]; /* true strain xx yy zz xy xz yz, compression positive
                       (gn_state_strain) */
  double eps_v;     /* full volumetric strain ln(V0/V) = tr strain */
  double eps_dev;   /* Fsgn sqrt(3 J2) of the strain (kumar-2014 Eq. 6) */
} gn_state;

/* Caller-owned workspace, reused across snapshots (no allocation after the
 * largest snapshot has been seen).  Zero-initialise it, free with
 * gn_state_work_free. */
typedef struct {
  size_t ncap, mcap, wcap;
  double *w;   /* particle weights in the region */
  double *res; /* residual forces (opts.external), 3 n */
  size_t rescap;
  size_t *count;   /* contacts per particle */
  uint32_t *start; /* CSR adjacency of the rattler test (32-bit) */
  uint32_t *adj;
  uint32_t *queue;
  unsigned char *gone;
  size_t gcap; /* start, queue, gone: only for the rattler test */
  void *fnb;   /* the classes' sums by f_n (private to gn_state) */
} gn_state_work;

void gn_state_work_free(gn_state_work *w);

/* The branch vector l of contact c (from j to i; see above) into l.
 * Returns 1 when it is defined, 0 for a wall contact without branch or
 * contact point. */
int gn_state_branch(const gn_snapshot *s, size_t c, double l[3]);

/* Compute the quantities in o->want (NULL: all, defaults).  Returns GN_OK,
 * GN_EINVAL for bad options (cmin < 1, slide_tol or strong_tol outside
 * [0, 1), k neither NaN nor positive, a volume given with a region or not
 * positive), GN_EDOM for a box of non-positive volume or no particles or
 * a region that is not inside the box (gn_region_resolve), GN_ENOTSUP for
 * a region cut along a non-periodic axis of a triclinic box whose faces
 * across it lean (gn_region_resolve), GN_ENOMEM.  Quantities that are not
 * defined for the snapshot (fabric without contacts) are NaN with a flag.  (A
 * bad o->tensor is not an error: the decompositions are then NaN.) */
int gn_state_compute(const gn_snapshot *s, const gn_state_opts *o,
                     gn_state_work *w, gn_state *st, gn_errctx *e);

/* ---- Streaming: the state of a snapshot whose contacts come in blocks --
 * (gn_io_reader_next_blocks), so that no more than a block of them is
 * held: begin with the particles, add each block of contacts in the
 * order read, end.  The result is gn_state_compute's on the whole snapshot
 * bit for bit (the same sums in the same order).  opts.external (a
 * residual per particle after all the contacts) needs the whole snapshot;
 * gn_state_streams says whether o asks for it.  The rattler test keeps the
 * closed pair contacts' two particle indices (8 bytes a contact, unless
 * single_pass; fewer than 2^32 - 2 particles, GN_ENOMEM else); the
 * classes (GN_STATE_WANT_CLASSES: <f_n> first, then a second pass) a
 * record of each contact they count, or of those near the threshold
 * (gn_state_stream_window): f_n, the weight with a region, |f_t| with mu
 * (8 to 24 bytes), with the sub-networks (_SUBNET) its force and branch
 * instead of f_n (48) and the dump's normal with GN_STATE_NORMAL_DUMP (24
 * more); and a 2-byte key a contact of the block being added; everything
 * else is O(N).  The stream object holds its own workspace and is reused
 * across snapshots. */
typedef struct gn_state_stream gn_state_stream;

/* 1 when the state o asks for can be computed from blocks of contacts
 * (o not NULL and no o->external). */
int gn_state_streams(const gn_state_opts *o);
/* Keep the classes' records of fewer contacts (set once, kept across
 * snapshots): keys = 0 [default] keeps every counted contact's record, as
 * above, and the end is always exact.  keys > 0: only the contacts whose
 * f_n bucket (1/16 of an octave: the sign, exponent and first 4 mantissa
 * bits of f_n) lies within `keys` buckets of the threshold's estimate
 * <f_n> + strong_tol |<f_n>| over the first `sample` contacts counted (at
 * the end of the block that reaches it, whose records are filtered too;
 * every record is kept before; sample 0: the first block that counts
 * one).  The buckets whose contacts
 * are all strong or all weak are summed whole and need no record, so the
 * end is the same bit for bit whenever the final threshold's bucket kept
 * every record.  When it did not (contacts in an order far from random,
 * whose first block's <f_n> is off by more than the window: sorted by
 * force, or by depth under gravity), gn_state_end returns GN_ELOSS and no
 * state: compute the snapshot whole (gn_state_compute, e.g. reading it
 * again, as granum state does).  keys = 2 (5 buckets, about +-13 %) over
 * a sample of 65536 kept 10 % of the records of issue 15's 10^6-contact
 * packing.  GN_OK, or GN_EINVAL for keys < 0 or ss NULL. */
int gn_state_stream_window(gn_state_stream *ss, int keys, size_t sample);
/* The classes' records the stream keeps now (those of the snapshot begun
 * last, or ended last): a measure of its memory, 8 to 88 bytes each. */
size_t gn_state_stream_records(const gn_state_stream *ss);
/* A stream object into *ss (GN_ENOMEM); freed by gn_state_stream_free,
 * which takes NULL and sets *ss = NULL. */
int gn_state_stream_create(gn_state_stream **ss, gn_errctx *e);
void gn_state_stream_free(gn_state_stream **ss);
/* Start the state of snapshot s (its particles, box, step; s->m is not
 * read) with options o (not NULL; copied, but o->region and o->strain_ref
 * must outlive gn_state_end): gn_state_compute's errors, and GN_EINVAL
 * when !gn_state_streams(o). */
int gn_state_begin(gn_state_stream *ss, const gn_snapshot *s,
                   const gn_state_opts *o, gn_errctx *e);
/* Add the s->m contacts s holds now (the next block; s's particles the
 * same as at begin).  GN_OK, GN_ENOMEM, or GN_EINVAL without a begin. */
int gn_state_add(gn_state_stream *ss, const gn_snapshot *s, gn_errctx *e);
/* The state into *st (s: the particles of begin; its contacts are not
 * read); as gn_state_compute's return, and GN_ELOSS when a window
 * (gn_state_stream_window) missed the threshold.  The next snapshot
 * begins again. */
int gn_state_end(gn_state_stream *ss, const gn_snapshot *s, gn_state *st,
                 gn_errctx *e);

/* Rattler removal alone: gone[p] = 1 for the rattlers of s (fewer than
 * cmin contacts; iterated to a fixed point unless single_pass), *n4 and
 * *m4 as in gn_state.  gone has s->n entries (caller-allocated). */
int gn_state_rattlers(const gn_snapshot *s, int cmin, int single_pass,
                      gn_state_work *w, unsigned char *gone, double *n4,
                      double *m4, gn_errctx *e);

/* The true (logarithmic, Hencky) strain of st->box relative to the box
 * ref, compression positive (the sign of the stress), into st->strain,
 * st->eps_v, st->eps_dev, and GN_STATE_WANT_STRAIN into st->done.
 * gn_state_compute calls it when o->strain_ref is set; a program that learns
 * the reference only later (granum state --strain-ref STEP) calls it on a
 * kept state.
 *
 * With the edge matrices H = [A B C] of gn_box.h (upper triangular: the
 * lengths on the diagonal, the tilts xy, xz, yz above it), the deformation
 * gradient from ref to box is F = H H_ref^-1 and the strain is the
 * Eulerian Hencky strain with the sign turned,
 *     strain = -ln V = -(1/2) ln(F F^T),
 * in the frame of the stress.  For orthogonal boxes strain_aa =
 * ln(L_ref,a / L_a) exactly.  eps_v = tr strain = ln(V_ref/V) (the
 * "volumetric strain" of kumar-2014 Sec. 2.2 and imole-2014 Sec. III B,
 * = ln(nu/nu_ref) at fixed particles: gn_model's eps_v); eps_dev = Fsgn
 * sqrt(3 J2(strain)) with the sign convention of o (NULL: the defaults,
 * uniaxial along z: sgn(e_zz - (e_xx + e_yy)/2)), gn_model's eps_dev.
 * Returns GN_OK; GN_EDOM (fields NaN, bit not set) when a length of either
 * box is not positive and finite, or o is bad. */
int gn_state_strain(gn_state *st, const gn_box *ref, const gn_tensor_opts *o);

/* ---- Columns: the named quantities of a computed state ------------------
 * The columns of granum-state(1), in its output order, each a number
 * computed from a gn_state: components of the symmetric and antisymmetric
 * parts, p, p*, ratios, class fractions, the sub-network F_dev, the
 * eigenvalues, angles and deviators of the three decompositions.  A
 * program that wants "p" and "Cstar" of a state:
 *
 *   size_t kp, kc;
 *   gn_state_column_find("p", &kp);  gn_state_column_find("Cstar", &kc);
 *   o.want = gn_state_column_get(kp)->want | gn_state_column_get(kc)->want;
 *   gn_state_compute(s, &o, &w, &st, &e);
 *   double p = gn_state_column_value(&st, kp);
 *
 * granum-state(1), OUTPUT, gives each column's definition in full. */
typedef struct {
  const char *name;    /* "p", "Cstar", "stheta1", ... (no spaces) */
  unsigned want;       /* GN_STATE_WANT_* bits gn_state_compute needs */
  const char *unit;    /* in the dump's units L, F, T: "F/L^2", "L", "L^3",
                          "F", "T", "deg", or "1" (a count or a ratio) */
  const char *meaning; /* one line, with the paper's equation */
  int integer;         /* 1: an integer (step, flags) */
} gn_state_column;

/* The number of columns; column k (NULL when k >= the count). */
size_t gn_state_column_count(void);
const gn_state_column *gn_state_column_get(size_t k);
/* The index of the column `name` into *k: GN_OK, or GN_EINVAL. */
int gn_state_column_find(const char *name, size_t *k);
/* The same in another table of n columns of this form (granum cg's): the
 * registry's lookup for the columns of other analyses. */
int gn_state_column_lookup(const gn_state_column *table, size_t n,
                           const char *name, size_t *k);
/* The value of column k of st; NaN when it is not defined (see its
 * flags) or st->done lacks a bit of its want, or k is out of range. */
double gn_state_column_value(const gn_state *st, size_t k);

#ifdef __cplusplus
}
#endif
#endif /* GN_STATE_H */
