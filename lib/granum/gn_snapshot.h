/* gn_snapshot.h -- one snapshot of a DEM run: box, particles, contacts.
 *
 * The snapshot is the one in-memory form between the readers (gn_io.h) and
 * the analysers (gn_state.h ...).  Arrays are structure-of-arrays, vectors
 * stored xyz-interleaved (x[3*k+0..2]).  Optional fields are NULL when the
 * dump does not carry them; `has` says which are present.
 *
 * Conventions (granum-dump(5)):
 *  - contact c joins particles i[c] and j[c] (indices into the particle
 *    arrays, not ids); j[c] = GN_SNAPSHOT_NO_PARTICLE for a wall contact;
 *  - f[3c..] is the total force on particle i[c] exerted by j[c];
 *  - ft[3c..] (optional) its tangential part, the normal part is f - ft;
 *  - branch[3c..] (optional) the branch vector l from the centre of j[c] to
 *    the centre of i[c] (minimum image in periodic boxes);
 *  - cpoint[3c..] (optional) the contact point;
 *  - delta[c] (optional) the normal overlap (> 0 in contact), delta_t[c]
 *    (optional) the magnitude of the tangential spring.
 * A reader may keep each pair once (as here) even when the dump lists it
 * twice (MercuryDPM's .fstat); see gn_io.h.
 */
#ifndef GN_SNAPSHOT_H
#define GN_SNAPSHOT_H

#include <stddef.h>

#include "gn_box.h"
#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GN_SNAPSHOT_NO_PARTICLE ((size_t)-1)

/* Bits of gn_snapshot.has */
enum {
  GN_SNAPSHOT_HAS_V = 1u << 0,        /* particle velocities */
  GN_SNAPSHOT_HAS_OMEGA = 1u << 1,    /* particle angular velocities */
  GN_SNAPSHOT_HAS_MASS = 1u << 2,     /* particle masses */
  GN_SNAPSHOT_HAS_IMAGE = 1u << 3,    /* periodic image flags */
  GN_SNAPSHOT_HAS_FT = 1u << 4,       /* tangential part of the contact force */
  GN_SNAPSHOT_HAS_BRANCH = 1u << 5,   /* contact branch vectors */
  GN_SNAPSHOT_HAS_CPOINT = 1u << 6,   /* contact points */
  GN_SNAPSHOT_HAS_DELTA = 1u << 7,    /* normal overlaps */
  GN_SNAPSHOT_HAS_DELTA_T = 1u << 8,  /* tangential overlaps */
  GN_SNAPSHOT_HAS_TIME = 1u << 9,     /* `time` is set (else only `step`) */
  GN_SNAPSHOT_HAS_SPECIES = 1u << 10, /* particle species */
  GN_SNAPSHOT_HAS_NORMAL = 1u << 11,  /* the code's own contact normals */
  GN_SNAPSHOT_HAS_FORCE = 1u << 12,   /* total force on each particle */
  /* not a field: the contacts were not read (a LAMMPS atom dump without
   * its contact dump, a MercuryDPM .data without its .fstat), so m = 0
   * says nothing about the packing's contacts; gn_state gives nan for what
   * needs them (GN_STATE_FLAG_CONTACTS_UNREAD) */
  GN_SNAPSHOT_HAS_CONTACTS_UNREAD = 1u << 13,
  /* its first name (before HAS_, HACKING section 1), kept for
   * compatibility: the same bit */
  GN_SNAPSHOT_CONTACTS_UNREAD = GN_SNAPSHOT_HAS_CONTACTS_UNREAD
};

typedef struct {
  long step;   /* timestep (or snapshot counter) */
  double time; /* simulation time when GN_SNAPSHOT_HAS_TIME */
  gn_box box;
  unsigned has;

  /* particles */
  size_t n, n_cap;
  long *id;      /* ids as in the dump */
  double *x;     /* positions, 3n */
  double *r;     /* radii, n */
  double *v;     /* velocities, 3n (GN_SNAPSHOT_HAS_V) */
  double *omega; /* angular velocities, 3n (GN_SNAPSHOT_HAS_OMEGA) */
  double *mass;  /* masses, n (GN_SNAPSHOT_HAS_MASS) */
  int *image;    /* image flags, 3n (GN_SNAPSHOT_HAS_IMAGE) */
  int *species;  /* species, n (GN_SNAPSHOT_HAS_SPECIES) */
  double *force; /* total force on each particle -- contacts, walls, body
                    forces and fixes (LAMMPS fx fy fz) --, 3n
                    (GN_SNAPSHOT_HAS_FORCE) */

  /* contacts */
  size_t m, m_cap;
  size_t *i, *j; /* particle indices; j may be GN_SNAPSHOT_NO_PARTICLE (wall) */
  double *f;     /* total force on i by j, 3m */
  double *ft;    /* tangential part, 3m (GN_SNAPSHOT_HAS_FT) */
  double *branch;  /* branch vector j -> i, 3m (GN_SNAPSHOT_HAS_BRANCH) */
  double *cpoint;  /* contact point, 3m (GN_SNAPSHOT_HAS_CPOINT) */
  double *delta;   /* normal overlap, m (GN_SNAPSHOT_HAS_DELTA) */
  double *delta_t; /* tangential overlap, m (GN_SNAPSHOT_HAS_DELTA_T) */
  double *normal;  /* the DEM code's unit contact normal, pointing from j to
                      i as the branch vector, 3m (GN_SNAPSHOT_HAS_NORMAL) */

  /* id -> index lookup, built by gn_snapshot_index(): when lookup_direct,
   * a direct table lookup[id - lookup_lo] over the lookup_cap ids from
   * lookup_lo on (compact ids, LAMMPS's 1..N: no hash, sequential
   * access), else open addressing over lookup_cap slots (a power of 2) */
  size_t *lookup;
  size_t lookup_cap;
  long lookup_lo;
  int lookup_direct;
} gn_snapshot;

/* An empty snapshot (no allocation). */
void gn_snapshot_init(gn_snapshot *s);
/* Free every array; the snapshot is left empty and may be reused. */
void gn_snapshot_free(gn_snapshot *s);
/* Forget particles, contacts and the id table (gn_snapshot_find finds
 * nothing until gn_snapshot_index runs again) but keep the memory (for the
 * next read). */
void gn_snapshot_clear(gn_snapshot *s);

/* Make room for n particles / m contacts with the optional fields in
 * `has` (existing contents kept).  GN_OK or GN_ENOMEM. */
int gn_snapshot_reserve_particles(gn_snapshot *s, size_t n, unsigned has);
int gn_snapshot_reserve_contacts(gn_snapshot *s, size_t m, unsigned has);

/* Append a particle / a contact (growing the arrays geometrically); the
 * optional arguments may be NULL when the field is absent.  Returns the
 * status; the new index is s->n - 1 / s->m - 1. */
int gn_snapshot_add_particle(gn_snapshot *s, long id, const double x[3],
                             double r);
int gn_snapshot_add_contact(gn_snapshot *s, size_t i, size_t j,
                            const double f[3]);

/* Build the id -> index table (after all particles are in).  GN_EFORMAT
 * (with the id in e) when two particles share an id. */
int gn_snapshot_index(gn_snapshot *s, gn_errctx *e);
/* The index of particle `id`, or GN_SNAPSHOT_NO_PARTICLE. Needs
 * gn_snapshot_index. */
size_t gn_snapshot_find(const gn_snapshot *s, long id);

/* Deep copy (dst is freed first). */
int gn_snapshot_copy(gn_snapshot *dst, const gn_snapshot *src);

/* The residual force on each particle, res[3p..3p+2] = F_p - sum_c f_pc -
 * m_p g: F the snapshot's total forces (GN_SNAPSHOT_HAS_FORCE), f_pc the
 * forces of its closed contacts on p (a contact with delta < 0 is open and
 * left out; f on i, -f on j), g the gravity (NULL or zero for none).  It
 * is the force of the walls and fixes the dump does not list as contacts:
 * gn_state's opts.external and granum cg --external use it.  GN_EINVAL
 * (message naming the step) without the total forces, with contacts not
 * read (GN_SNAPSHOT_HAS_CONTACTS_UNREAD), or with a nonzero gravity and no
 * masses. */
int gn_snapshot_residual(const gn_snapshot *s, const double g[3], double *res,
                         gn_errctx *e);

#ifdef __cplusplus
}
#endif
#endif /* GN_SNAPSHOT_H */
