/* gn_cg.h -- coarse graining: local continuum fields of a snapshot (mass
 * density, volume fraction, momentum and velocity, kinetic, contact and
 * boundary stress, fabric and coordination densities) on a profile along
 * one axis or on a 3D grid; per-particle quantities.
 *
 * Method: Goldhirsch (2010, Granular Matter 12:239) and Weinhart, Thornton,
 * Luding & Bokhove (2012, Granular Matter 14:289), the method of
 * MercuryCG; the luding slides' "local coarse graining".  A field q is a
 * sum over particles with a coarse-graining function phi of width w,
 *     rho(r)    = sum_p m_p phi(r - x_p)                 (mass density)
 *     nu(r)     = sum_p V_p phi(r - x_p)                 (volume fraction)
 *     j(r)      = sum_p m_p v_p phi(r - x_p),  V = j/rho (momentum, velocity)
 * and the contact stress integrates phi along each branch vector (so that
 * the fields satisfy the momentum balance exactly, Goldhirsch Eq. 25),
 *     sigma^c_ab(r) = sum_c f_a l_b  int_0^1 phi(r - x_i + s l) ds ,
 * with f the force on i, l the branch vector from j to i (gn_snapshot.h)
 * and compression positive (imole-2014 Eq. 12 with this orientation of l).
 * Wall contacts (j = GN_SNAPSHOT_NO_PARTICLE) give the boundary stress
 * sigma^b with the same integral along l from the centre of i to its
 * contact point (Weinhart 2012 Eq. 23).  The kinetic stress is
 *     sigma^k_ab(r) = sum_p m_p v'_a v'_b phi(r - x_p),  v' = v_p - V(x_p),
 * the fluctuation about the mean velocity AT THE PARTICLE, V interpolated
 * linearly between the cell centres of the same snapshot: it vanishes for
 * an affine motion (a linear shear of a lattice).  (Goldhirsch and
 * MercuryCG take v_p - V(r), which adds a term of order rho w^2 |grad V|^2.)
 * The momentum flux sum_p m_p v v phi, whose box integral is the kinetic
 * part of gn_state's stress, is kept too.  Fabric density (imole-2014
 * Eq. 15): F^v_ab(r) = sum_p V_p sum_{c of p} n_a n_b phi(r - x_p);
 * coordination density sum_p C_p phi(r - x_p) (C_p contacts of p).
 *
 * Kernels (one dimension; on a grid the kernel is the product of the 1D
 * kernel along x, y, z -- for the Gaussian the 3D Gaussian, for Lucy not
 * the radial Lucy polynomial of MercuryCG):
 *   GN_CG_KERNEL_GAUSS      exp(-x^2/(2w^2)), w the standard deviation, cut
 *                           at |x| = cutoff w (default 3) and renormalised
 *                           to unit integral: the cut kernel differs from
 *                           the full Gaussian by erfc(cutoff/sqrt 2) of its
 *                           mass (2.7e-3 at 3w, 6.3e-5 at 4w, 5.7e-7 at 5w)
 *                           per axis; integrals stay exact.
 *   GN_CG_KERNEL_LUCY       (5/(4c)) (1 + 3u)(1 - u)^3, u = |x|/c < 1, with
 *                           c = width the support radius; its standard
 *                           deviation is c sqrt(2/21) = 0.3086 c.
 *   GN_CG_KERNEL_HEAVISIDE  bins: phi is the indicator of the cell over its
 *                           volume; the width is the cell size.
 * Across the axes of a profile (GN_CG_GEOM_PROFILE) the kernel is the
 * indicator of the region (bins of one cell).
 *
 * Sampling.  GN_CG_SAMPLE_CELL (default) gives the mean of each field over
 * each cell: the kernel is integrated over the cell exactly (its
 * cumulative function: a polynomial for Lucy, erf for the Gaussian), so
 * the cells' weights of any point sum to one and the sum over the cells of
 * field x cell volume is the field's integral, exact to round-off for every
 * kernel, whatever the quadrature along the branch vectors.  For a
 * periodic box tiled by the grid it equals the global state of gn_state
 * (sum_p V_p / V, sum_c f l / V, ...).  GN_CG_SAMPLE_POINT gives the value
 * at the cell centres (MercuryCG's convention); its cell sum differs from
 * the integral by the aliasing error of the kernel on the grid.
 *
 * Line integral along the branch vector.  The segment x_i - s l, s in
 * [0,1], is cut where the kernel's cell weights change form (cell edges,
 * the support's ends, the kink of |x| for Lucy), and each piece is
 * integrated by Gauss-Legendre with `quad` nodes.  Heaviside: one node per
 * piece, exact (the fraction of the branch vector inside each cell).
 * Lucy: exact for the default node counts (cell weights are polynomials of
 * degree 5 along a piece, 4 for point sampling: 3 nodes on a profile, 8 on
 * a grid).  Gaussian: not polynomial; by default (quad 0) the nodes of a
 * piece follow its length lam = |l| ds / w in widths: 3 to 10 nodes up to
 * lam = 2.8 for cell means, 2.7 for point values, longer pieces cut in
 * equal parts -- each piece within 5e-13 of its length (calibrated by
 * bench/bench-cg-nodes), so every cell's weight of a contact is within
 * 1e-12 of the contact's total (tests/test-cg.c: 3e-14 for cell means,
 * 1e-13 for point values, against Simpson's rule extrapolated between the
 * kinks; a fixed 6 nodes erred there by 5e-12 to 4e-8).
 *
 * Triclinic (tilted) boxes, edge vectors A, B, C of gn_box.h: the grid
 * lies in the box's lattice coordinates q = o + D H^-1 (x - o), H the
 * edge matrix (columns A, B, C), D = diag(Lx, Ly, Lz), o the box's low
 * corner in the first snapshot added:
 *     q_z = z,  q_y = y - yz (z - o_z)/Lz,
 *     q_x = x - xy (q_y - o_y)/Ly - xz (z - o_z)/Lz ,
 * so that the box is the orthogonal box lo..hi in q, its periodic images
 * the translations by Lx, Ly, Lz along q (the triclinic minimum image),
 * and each cell a parallelepiped with the box's tilt (cell volume = box
 * volume / cells: det D H^-1 = 1, so densities in q are densities in x).
 * The region lo..hi (o.use_region) is in q: a parallelepiped leaning as
 * the box (a z range is the Cartesian z slab; a y range the slab between
 * two planes parallel to A and C; an x range between two parallel to B
 * and C).  A profile along axis a is along the lattice direction: bins
 * between planes spanned by the two other edges.  The kernel is the
 * product kernel in q (the Cartesian kernel for an orthogonal box): for
 * a tilted box it is the Cartesian one sheared with the box,
 * phi(D H^-1 d) -- a tilt of xy/Ly = 0.1 moves its Gaussian's principal
 * widths by about 5 % -- its width w measured along the lattice
 * coordinates; it has unit integral in x.  Positions and branch vectors
 * are mapped to q for the kernel only; every vector and tensor field
 * (velocity, forces, f l, v v, n n) stays Cartesian.  An affine velocity
 * V = V0 + G x is linear in q too, so the kinetic stress of an affinely
 * sheared lattice is zero (linear interpolation in q).  Integrals over
 * the whole periodic box are gn_state's exactly as for orthogonal boxes.
 * Every snapshot must have the first one's tilt (and periods); cell
 * centres (gn_cg_cell.x) are Cartesian, x = o + H D^-1 (q - o).
 *
 * Periodic images: along a periodic axis spanned by the grid the cells
 * wrap (a particle near one face also weighs in the cells of the other);
 * a region narrower than the period takes each point at its image nearest
 * the region's centre.  Along a non-periodic axis, kernel mass outside the
 * region is lost (fields near its faces are low; bins have no such loss).
 *
 * No printing, no global state; statuses of gn_error.h.
 */
#ifndef GN_CG_H
#define GN_CG_H

#include <stddef.h>
#include <stdint.h>

#include "gn_error.h"
#include "gn_snapshot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_CG_KERNEL_GAUSS = 0,
  GN_CG_KERNEL_LUCY,
  GN_CG_KERNEL_HEAVISIDE
} gn_cg_kernel;

typedef enum { GN_CG_GEOM_GRID = 0, GN_CG_GEOM_PROFILE } gn_cg_geom;

typedef enum { GN_CG_SAMPLE_CELL = 0, GN_CG_SAMPLE_POINT } gn_cg_sample;

/* Flag bits of gn_cg_grid.flags and gn_cg_cell.flags. */
enum {
  GN_CG_FLAG_NO_MASS = 1,         /* no masses or velocities in a snapshot:
                                     rho, velocity, kinetic stress nan */
  GN_CG_FLAG_EMPTY = 2,           /* (cell) no mass in the cell: velocity
                                     nan; (grid) no particle weighs in the
                                     region in some snapshot */
  GN_CG_FLAG_WALL_NOGEOM = 4,     /* a wall contact without branch or
                                     contact point was left out */
  GN_CG_FLAG_EDGE_LOSS = 8,       /* kernel mass fell outside a
                                     non-periodic region face */
  GN_CG_FLAG_NO_CONTACTS = 16,    /* no closed contact in a snapshot */
  GN_CG_FLAG_CONTACTS_UNREAD = 32 /* a snapshot's contacts were not read
                                     (GN_SNAPSHOT_HAS_CONTACTS_UNREAD: a
                                     LAMMPS atom dump without --contacts):
                                     coord, C, fabric, sc, sb and s nan */
};

/* What to compute (gn_cg_opts.want): the fields of gn_cg_cell that each
 * bit brings in.  A field outside o.want is nan in gn_cg_cell_get, and its
 * pass is skipped in gn_cg_add: without CONTACT and BOUNDARY the contacts'
 * line integrals (most of the cost), without KINETIC the second particle
 * pass; s (and p) needs KINETIC, CONTACT and BOUNDARY.  The flags of a
 * cell are those of the passes that ran (every bit: all of them). */
enum {
  GN_CG_WANT_NUMBER = 1u << 0,   /* number */
  GN_CG_WANT_MASS = 1u << 1,     /* rho, mom, v; the cell flag EMPTY */
  GN_CG_WANT_VOLUME = 1u << 2,   /* nu */
  GN_CG_WANT_COORD = 1u << 3,    /* coord, C */
  GN_CG_WANT_FLUX = 1u << 4,     /* flux */
  GN_CG_WANT_FABRIC = 1u << 5,   /* fabric */
  GN_CG_WANT_BODY = 1u << 6,     /* b */
  GN_CG_WANT_KINETIC = 1u << 7,  /* sk */
  GN_CG_WANT_CONTACT = 1u << 8,  /* sc */
  GN_CG_WANT_BOUNDARY = 1u << 9, /* sb */
  GN_CG_WANT_ALL = (1u << 10) - 1
};

typedef struct {
  unsigned want;       /* GN_CG_WANT_* bits [GN_CG_WANT_ALL] */
  gn_cg_kernel kernel; /* [GN_CG_KERNEL_GAUSS] */
  double width;        /* Gauss: standard deviation w; Lucy: support radius
                          c; Heaviside: unused.  > 0 (not Heaviside) */
  double cutoff;       /* Gauss: cut at cutoff * width [3], in [1, 10] */
  gn_cg_sample sample; /* [GN_CG_SAMPLE_CELL] */
  gn_cg_geom geom;     /* [GN_CG_GEOM_GRID] */
  int axis;            /* profile axis 0, 1, 2 [2] */
  size_t n[3];         /* cells along x, y, z (profile: n[axis]) [1 1 1] */
  int use_region;      /* 0: the box of the first snapshot; 1: lo..hi */
  double lo[3], hi[3];
  int quad;             /* Gauss-Legendre nodes per piece, 1..24; 0: auto */
  int tension_positive; /* stress sign [0: compression positive] */
  int fext_stress;      /* 1: the external forces of gn_cg_add also enter
                           the boundary stress [0] */
} gn_cg_opts;

void gn_cg_opts_init(gn_cg_opts *o);
const char *gn_cg_kernel_name(gn_cg_kernel k);
/* "gauss", "lucy", "heaviside" -> kernel; GN_EINVAL else. */
int gn_cg_kernel_parse(const char *name, gn_cg_kernel *k);

/* The 1D kernel of o at x (1/length) and its cumulative integral from
 * -inf to x (Heaviside: the box of width o->width centred at 0). */
double gn_cg_kernel_value(const gn_cg_opts *o, double x);
double gn_cg_kernel_cdf(const gn_cg_opts *o, double x);

/* Number of accumulators per cell (raw sums; private layout): the
 * particles' fields in acc, the contact and boundary stresses (9 + 9) in
 * sacc, apart so that the contacts' deposits touch 72 bytes a cell.  Each
 * holds only the fields some snapshot added so far (acc_slot, sacc_slot;
 * a field made later widens the arrays), so that a dump without masses or
 * wall contacts costs 9 + 9 doubles a cell, not 28 + 18. */
#define GN_CG_NACC 28
#define GN_CG_NSACC 18

typedef struct {
  gn_cg_opts o;
  size_t n[3], ncell;
  double lo[3], hi[3], h[3]; /* region and cell sizes */
  double cell_volume;
  int wrap[3];      /* periodic axis spanned by the grid */
  int tilted;       /* a triclinic box: the grid in lattice coordinates */
  double tilt[3];   /* its xy, xz, yz */
  double origin[3]; /* its low corner (the map's o) */
  int periodic[3];
  double period[3];
  int nq;                /* quadrature nodes per piece (0: adaptive) */
  double gx[24], gw[24]; /* Gauss-Legendre nodes/weights on [0,1] */
  size_t nsnap;          /* snapshots accumulated */
  unsigned flags;
  size_t contacts, walls;   /* contact records used (all snapshots) */
  double *acc;              /* ncell * acc_n (NULL before the first) */
  double *sacc;             /* ncell * sacc_n (NULL before the first) */
  int acc_slot[GN_CG_NACC]; /* a field's place in a cell's acc_n, or -1 */
  int sacc_slot[2];         /* contact, boundary stress: offset, or -1 */
  int acc_n, sacc_n;        /* doubles a cell */
  /* workspace (reused across snapshots) */
  double *cur;   /* this snapshot's mass, momentum: 4 ncell */
  double *pdata; /* per particle: count, fabric 6 */
  size_t pcap;
  double *brk; /* breakpoints of a segment */
  size_t bcap;
  double *seg; /* cell weights of a segment */
  size_t segcap;
  double *nbuf; /* a segment's nodes, weights and cell weights per axis */
  size_t ncap;
  long *ibuf; /* a segment's first cell and count per node and axis, and
                 the grid index of each raw one */
  size_t icap;
  double *gtab;           /* Gaussian: tabulated cdf and pdf */
  double *qtab;           /* Gauss-Legendre rules of 1..10 nodes */
  uint32_t *ord, *bucket; /* visiting orders, counting sort (32-bit) */
  size_t ord_cap, bucket_cap;
  double *qx; /* tilted box: the particles' lattice coordinates, 3 n */
  size_t qcap;
  int stale;                /* acc, sacc to be cleared (gn_cg_grid_reset) */
  int pdata_zero, cur_zero; /* still zero as allocated */
} gn_cg_grid;

/* Lay the grid: the region is o->lo..hi when o->use_region, else box.
 * Checks the options and the geometry: GN_EINVAL for zero cells, a width
 * <= 0 or not finite, a cutoff outside [1, 10], a bad axis or quad;
 * GN_EDOM for a region of no volume, a region outside the box, a region
 * longer than the period along a periodic axis, a kernel support (2 c)
 * wider than the region or the period, a kernel spanning more than 120
 * cells.  A triclinic box lays the grid in its lattice coordinates
 * (above).  Messages say which. */
int gn_cg_grid_init(gn_cg_grid *g, const gn_cg_opts *o, const gn_box *box,
                    gn_errctx *e);
void gn_cg_grid_free(gn_cg_grid *g);
/* Forget the sums (keep the geometry and the memory). */
void gn_cg_grid_reset(gn_cg_grid *g);

/* Add one snapshot's fields (time averaging: the fields are the mean over
 * the snapshots added).  fext (3 s->n, or NULL): external forces on the
 * particles (walls, gravity, fixes), coarse-grained as the body force
 * density b(r) = sum_p f_ext,p phi(r - x_p); with o.fext_stress each
 * nonzero one also enters the boundary stress sigma^b as a wall contact
 * at the particle's surface opposite to it: the line integral of
 * f_ext,p (x) b_p along b_p = r_p f_ext,p / |f_ext,p| from the centre
 * (the lever of gn_state's opts.external, gn_state.h; its box integral
 * is gn_state's sigma_ext V).  GN_EDOM for a snapshot without particles
 * or whose box differs from the grid's along a wrapped axis or in its
 * tilt; GN_ERANGE for 2^32 - 3 or more particles, contacts or cells (the
 * visiting orders are 32-bit); GN_ENOMEM. */
int gn_cg_add(gn_cg_grid *g, const gn_snapshot *s, const double *fext,
              gn_errctx *e);

/* The fields of one cell (index (ix, iy, iz) -> ix + n0 (iy + n1 iz)),
 * averaged over the snapshots added.  Tensors full 3x3 row-major. */
typedef struct {
  double x[3];      /* cell centre, Cartesian (profile: the region's
                       centre across) */
  double number;    /* number density sum phi, 1/length^3 */
  double rho;       /* mass density, mass/length^3 */
  double nu;        /* volume fraction */
  double mom[3];    /* momentum density j */
  double v[3];      /* velocity j/rho (nan without mass) */
  double C;         /* coordination: sum C_p phi / sum phi */
  double coord;     /* coordination density sum C_p phi */
  double flux[9];   /* momentum flux sum m v v phi */
  double sk[9];     /* kinetic stress (fluctuations) */
  double sc[9];     /* contact stress (pairs) */
  double sb[9];     /* boundary stress (wall contacts) */
  double s[9];      /* sk + sc + sb */
  double fabric[9]; /* F^v density (Eq. 15) */
  double b[3];      /* external (body) force density */
  unsigned flags;
} gn_cg_cell;

int gn_cg_cell_get(const gn_cg_grid *g, size_t cell, gn_cg_cell *c);

/* Write the fields as a VTK image-data file (.vti, XML, ASCII; ParaView and
 * VisIt read it): one cell of the image per grid cell, origin the region's
 * low corner, spacing the cell sizes, CellData arrays rho, nu, number, C,
 * velocity (3), stress, kinetic_stress, contact_stress, boundary_stress,
 * fabric (9 each), p, body_force (3), flags; the documented nan values
 * (the fields of a cell without mass, C of a cell without particles) are
 * written as 0 (VTK's ASCII reader takes no nan), the flags say which;
 * any other non-finite value (an overflow) is refused before the file is
 * opened.  The file appears only complete (granum's output files).
 * GN_ERANGE (a non-finite value, naming the cell and the array), GN_EIO,
 * GN_ENOMEM, GN_EDOM (nothing added yet), GN_ENOTSUP for a grid of a
 * triclinic box (image data is an orthogonal lattice: its parallelepiped
 * cells have no place in it; nothing is written) or of fewer fields than
 * GN_CG_WANT_ALL (o.want). */
int gn_cg_write_vti(const gn_cg_grid *g, const char *path, gn_errctx *e);

/* The same image data with the arrays as raw appended binary data (VTK
 * XML file version 1.0, header_type UInt64, byte_order the machine's):
 * every value the double itself, nothing formatted, the documented nan
 * values kept as nan (binary data holds them; the flags say why), the
 * other refusals as gn_cg_write_vti's.  The arrays are written in place,
 * by seeking: a pipe is refused (GN_EIO, "cannot seek").  notes (NULL:
 * none): provenance lines, each ended by '\n' (the last one's optional),
 * written as the image's FieldData, a String array "provenance" of a
 * tuple a line (ParaView shows it among the field data; a reader that
 * does not want it skips it). */
int gn_cg_write_vti_raw(const gn_cg_grid *g, const char *path,
                        const char *notes, gn_errctx *e);

/* ---- per-particle quantities (granum particles) ----------------------
 * For each particle p: the number of closed contacts C_p; rattler (fewer
 * than cmin contacts, removed iteratively as in gn_state); the particle's
 * stress sum S_p = - sum_{c of p} f_p (x) (x_c - x_p), f_p the force on p
 * and x_c the contact point (the snapshot's, else on the line of centres
 * at x_p - r_p l/(r_p + r_q)), compression positive: sum_p S_p is the
 * contact sum of imole-2014 Eq. 12 (Christoffersen et al. 1981; Bagi
 * 1996).  With half_split, each contact gives f (x) l / 2 to both
 * particles (LAMMPS compute stress/atom, there with tension positive).
 * sum |f| over the contacts; the mobilised friction |f_t|/f_n, max and
 * mean over the contacts with f_n > 0 (nan when none). */
typedef struct {
  int cmin;             /* [4] */
  int single_pass;      /* [0] */
  int half_split;       /* [0] */
  int tension_positive; /* [0] */
} gn_cg_particle_opts;

void gn_cg_particle_opts_init(gn_cg_particle_opts *o);

typedef struct {
  size_t cap;
  double *C;                  /* n */
  unsigned char *rattler;     /* n */
  double *S;                  /* 9 n, force x length */
  double *fsum;               /* n */
  double *mob_max, *mob_mean; /* n */
  double n4, m4;              /* rattler-free particles and their contacts */
  /* GN_CG_FLAG_WALL_NOGEOM, GN_CG_FLAG_NO_CONTACTS; GN_CG_FLAG_CONTACTS_UNREAD
   * alone when the snapshot's contacts were not read
   * (GN_SNAPSHOT_HAS_CONTACTS_UNREAD): C, S, fsum, mob_*, n4, m4 nan,
   * rattler 0 */
  unsigned flags;
} gn_cg_particles;

int gn_cg_particles_compute(const gn_snapshot *s, const gn_cg_particle_opts *o,
                            gn_cg_particles *out, gn_errctx *e);
void gn_cg_particles_free(gn_cg_particles *p);

#ifdef __cplusplus
}
#endif
#endif /* GN_CG_H */
