/* h5md.c -- the H5MD layout (H5MD 1.1, https://nongnu.org/h5md/;
 * granum-dump(5), H5MD LAYOUT): what LAMMPS `dump h5md` writes and OVITO
 * and MDAnalysis read.
 *
 *   /h5md                  version = [1, 1]; author (name), creator (name
 *                          "granum", version)
 *   /particles/all/        H5MD time-dependent elements, each a group of
 *                          step (int64 [T]), time (float64 [T], when the
 *                          snapshots have one) and value [T][N](...):
 *                          position, id, radius, and as the snapshots carry
 *                          them velocity, angular_velocity, mass, image
 *                          (int32), species (int32), force; step and time
 *                          are hard links to position's (spec: "may be hard
 *                          links" when sampled at equal times, and must be
 *                          for image and box)
 *     box/                 dimension = 3, boundary = "periodic" | "none" x
 *                          3; edges: value [T][3] (the diagonal L = hi - lo)
 *                          or, when the first snapshot is triclinic,
 *                          [T][3][3] (rows the edge vectors (Lx, 0, 0),
 *                          (xy, Ly, 0), (xz, yz, Lz)); granum_bounds:
 *                          value [T][2][3] (lo, hi: H5MD 1.1 has no box
 *                          origin, and lo + (hi - lo) is not always hi)
 *   /granum/contacts/      granum's contacts (a group H5MD leaves to the
 *                          application): step, time (hard links), offset,
 *                          count (int64 [T]): the snapshot's contacts are
 *                          rows offset .. offset + count - 1 of i, j (int64
 *                          [R]: rows of particles/all/.../value at the same
 *                          step, j = -1 for a wall), force [R][3], and as
 *                          carried tangential_force, branch, contact_point,
 *                          normal [R][3], overlap, tangential_overlap [R]
 *
 * A particle count that changes: value is [T][Nmax](...), Nmax the widest
 * snapshot's count for every element (also one with its own steps that the
 * widest snapshot does not carry: row p of every element at a step is the
 * particle of id row p), the rows of a snapshot with fewer particles have
 * the id fill value INT64_MIN (H5MD: "the particle is considered
 * non-existing") and the other elements' fill value, 0, in chunks that are
 * all written (app_fill).  Every dataset is chunked (one snapshot's rows,
 * as wide as the element's first, at most ~1 MiB a chunk), shuffled and
 * deflated, and extended snapshot by snapshot.  No units: granum's dumps
 * carry none.
 *
 * The reader takes granum's files and those of other writers (LAMMPS:
 * particles sorted by id, no id element -- ids are then 1 + the row --, no
 * radius: an error, the radii must be added).  Elements may be
 * time-dependent with their own steps (a row is taken at the position's
 * step; a field absent at that step is absent from the snapshot) or fixed
 * datasets [N](...).  Safety: the structure is walked first (hdf5.c); every
 * dataset is checked before H5Dread: class and size of its type, rank
 * before the dimensions, the extent, the layout (contiguous inside the
 * file, compact or chunked), no external file, filters deflate, shuffle or
 * fletcher32 only, and its decompressed size at most 1032 times the file's
 * (deflate's largest ratio).
 */
#include <config.h>

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "io/io_impl.h"
#include "io/hdf5_impl.h"
#include "core/outfile_impl.h"

#define ID_FILL INT64_MIN
#define CHUNK_BYTES (1u << 20)
#define DEFLATE_LEVEL 4
#define DEFLATE_RATIO 1032 /* deflate's largest decompression ratio */

/* The particle elements, in the order written. */
enum {
  P_POS,
  P_ID,
  P_R,
  P_V,
  P_OMEGA,
  P_MASS,
  P_IMAGE,
  P_SPECIES,
  P_FORCE,
  NP
};
/* kind: 0 float64, 1 int64 (long), 2 int32 (int) */
static const struct {
  const char *name;
  unsigned bit; /* 0: always */
  int cols, kind;
} pel[NP] = {
  { "position", 0, 3, 0 },
  { "id", 0, 1, 1 },
  { "radius", 0, 1, 0 },
  { "velocity", GN_SNAPSHOT_HAS_V, 3, 0 },
  { "angular_velocity", GN_SNAPSHOT_HAS_OMEGA, 3, 0 },
  { "mass", GN_SNAPSHOT_HAS_MASS, 1, 0 },
  { "image", GN_SNAPSHOT_HAS_IMAGE, 3, 2 },
  { "species", GN_SNAPSHOT_HAS_SPECIES, 1, 2 },
  { "force", GN_SNAPSHOT_HAS_FORCE, 3, 0 },
};

static void *
pel_data(const gn_snapshot *s, int k)
{
  switch (k) {
  case P_POS:
    return s->x;
  case P_ID:
    return s->id;
  case P_R:
    return s->r;
  case P_V:
    return s->v;
  case P_OMEGA:
    return s->omega;
  case P_MASS:
    return s->mass;
  case P_IMAGE:
    return s->image;
  case P_SPECIES:
    return s->species;
  default:
    return s->force;
  }
}

/* The contact datasets after i and j. */
enum { C_F, C_FT, C_BRANCH, C_CPOINT, C_NORMAL, C_DELTA, C_DELTA_T, NC };
static const struct {
  const char *name;
  unsigned bit;
  int cols;
} cel[NC] = {
  { "force", 0, 3 },
  { "tangential_force", GN_SNAPSHOT_HAS_FT, 3 },
  { "branch", GN_SNAPSHOT_HAS_BRANCH, 3 },
  { "contact_point", GN_SNAPSHOT_HAS_CPOINT, 3 },
  { "normal", GN_SNAPSHOT_HAS_NORMAL, 3 },
  { "overlap", GN_SNAPSHOT_HAS_DELTA, 1 },
  { "tangential_overlap", GN_SNAPSHOT_HAS_DELTA_T, 1 },
};

static double *
cel_data(const gn_snapshot *s, int k)
{
  switch (k) {
  case C_F:
    return s->f;
  case C_FT:
    return s->ft;
  case C_BRANCH:
    return s->branch;
  case C_CPOINT:
    return s->cpoint;
  case C_NORMAL:
    return s->normal;
  case C_DELTA:
    return s->delta;
  default:
    return s->delta_t;
  }
}

static hid_t
file_type(int kind)
{
  return kind == 0 ? H5T_IEEE_F64LE : kind == 1 ? H5T_STD_I64LE : H5T_STD_I32LE;
}

static hid_t
mem_type(int kind)
{
  return kind == 0   ? H5T_NATIVE_DOUBLE
         : kind == 1 ? H5T_NATIVE_INT64
                     : H5T_NATIVE_INT;
}

/* ------------------------------------------------------------ writer */

typedef struct {
  hid_t d; /* -1: not written */
  int rank;
  int grow; /* dimension 1 is the particle count: extended as it grows */
  hsize_t dims[3];
  /* grow: the file type and its size, the id's fill value (else 0), the
   * chunk's dimension 1 (for the fill writes, app_fill) */
  hid_t ftype;
  size_t esize;
  int fill_id;
  hsize_t chunk1;
} app;

/* A particle element: its value and, unless it shares position's (linked),
 * its own step and time. */
typedef struct {
  app v, st, tm;
  int made, linked;
} wel;

typedef struct {
  gni_h5w b; /* the file, its name, the snapshots and comments written */
  int timed; /* the snapshots have a time */
  int tri, per[3];
  long last_step;
  hsize_t crows;  /* contact rows written */
  hsize_t cchunk; /* their chunk */
  app offset, ccount, cfields;
  wel p[NP];
  app edges, bounds;
  app ci, cj, c[NC];
  int64_t *tmp; /* contact indices as int64 */
  size_t tmp_cap;
} h5mdw;

/* An extendible dataset of rank `rank` (at most 3) in loc, its first
 * dimension 0 and the others dims[1..]; chunks of `crows` rows (particle
 * elements: one snapshot's rows, cut at CHUNK_BYTES), shuffled and
 * deflated; `fill`: the int64 fill value, or NULL. */
static int
app_create(app *a, hid_t loc, const char *name, hid_t ftype, size_t esize,
           int rank, const hsize_t *dims, int grow, hsize_t crows,
           const int64_t *fill)
{
  hsize_t cur[3], max[3], chunk[3];
  cur[0] = 0;
  max[0] = H5S_UNLIMITED;
  chunk[0] = crows;
  size_t row = esize;
  for (int k = 1; k < rank; k++) {
    cur[k] = dims[k];
    max[k] = grow && k == 1 ? H5S_UNLIMITED : dims[k];
    chunk[k] = dims[k] ? dims[k] : 1;
    row *= (size_t)chunk[k];
  }
  if (grow && row > CHUNK_BYTES) /* a snapshot's rows in several chunks */
    chunk[1] = (hsize_t)(CHUNK_BYTES / (row / chunk[1]));
  int rc = 0;
  hid_t sp = H5Screate_simple(rank, cur, max);
  hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
  /* grow: a chunk's part that no write covers holds the fill value (fill
   * at allocation, the chunks allocated as they are written); the chunks
   * that no row's data reach are written with it by app_fill */
  if (sp < 0 || pl < 0 || H5Pset_chunk(pl, rank, chunk) < 0
      || H5Pset_shuffle(pl) < 0 || H5Pset_deflate(pl, DEFLATE_LEVEL) < 0
      || (grow && H5Pset_fill_time(pl, H5D_FILL_TIME_ALLOC) < 0)
      || (fill && H5Pset_fill_value(pl, H5T_NATIVE_INT64, fill) < 0))
    rc = -1;
  a->d = rc ? -1
            : H5Dcreate2(loc, name, ftype, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
  if (a->d < 0)
    rc = -1;
  if (pl >= 0 && H5Pclose(pl) < 0)
    rc = -1;
  if (sp >= 0 && H5Sclose(sp) < 0)
    rc = -1;
  a->rank = rank;
  a->grow = grow;
  for (int k = 0; k < rank; k++)
    a->dims[k] = cur[k];
  a->ftype = ftype;
  a->esize = esize;
  a->fill_id = fill != NULL;
  a->chunk1 = rank > 1 ? chunk[1] : 1;
  return rc;
}

/* The block start[0..] + count[0..] of dataset d (total elements) written
 * from or read into buf as memtype, through a one-dimensional memory
 * space. */
static int
slab(hid_t d, hid_t memtype, const hsize_t *start, const hsize_t *count,
     hsize_t total, const void *wbuf, void *rbuf)
{
  if (total == 0)
    return 0;
  hid_t fs = H5Dget_space(d);
  hid_t ms = H5Screate_simple(1, &total, NULL);
  int rc = 0;
  if (fs < 0 || ms < 0
      || H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) < 0
      || (wbuf ? H5Dwrite(d, memtype, ms, fs, H5P_DEFAULT, wbuf)
               : H5Dread(d, memtype, ms, fs, H5P_DEFAULT, rbuf))
             < 0)
    rc = -1;
  if (ms >= 0 && H5Sclose(ms) < 0)
    rc = -1;
  if (fs >= 0 && H5Sclose(fs) < 0)
    rc = -1;
  return rc;
}

/* Write `rows` rows of memtype data from row `start` of a (extending it);
 * a particle element (grow): one row of n particles, dimension 1 extended
 * to n when larger (the rest of the row keeps the fill value). */
static int
app_write(app *a, hid_t memtype, hsize_t start0, hsize_t rows, hsize_t n,
          const void *data)
{
  hsize_t start[3] = { start0, 0, 0 }, count[3], ext[3] = { 0, 0, 0 };
  hsize_t total = rows;
  for (int k = 0; k < a->rank; k++)
    ext[k] = a->dims[k];
  if (start0 + rows > ext[0])
    ext[0] = start0 + rows;
  count[0] = rows;
  for (int k = 1; k < a->rank; k++) {
    count[k] = a->grow && k == 1 ? n : a->dims[k];
    if (a->grow && k == 1 && n > ext[1])
      ext[1] = n;
    total *= count[k];
  }
  if (H5Dset_extent(a->d, ext) < 0)
    return -1;
  for (int k = 0; k < a->rank; k++)
    a->dims[k] = ext[k];
  return slab(a->d, memtype, start, count, total, data, NULL);
}

/* Particle element a: rows [row0, row0 + rows), columns (dimension 1)
 * from col0 rounded up to a chunk's boundary to dims[1] written with the
 * fill value (the id's, else 0).  Those are whole chunks that no data
 * write reaches -- the new columns of the earlier rows when a snapshot
 * widens the element, the columns past a narrower snapshot's particles --
 * and granum's HDF5 walk refuses a chunk index without every chunk of the
 * extent (the roundtrip fuzz harness: 2 then 27 particles wrote a file
 * granum refused).  The chunk that holds col0 - 1 was written with the
 * data before col0, its rest at the fill value (fill at allocation).
 * Rows in blocks of at most CHUNK_BYTES of fill values in memory.  0, -1,
 * -2 out of memory. */
static int
app_fill(app *a, hsize_t row0, hsize_t rows, hsize_t col0)
{
  hsize_t c0 = (col0 + a->chunk1 - 1) / a->chunk1 * a->chunk1;
  if (rows == 0 || c0 >= a->dims[1])
    return 0;
  hsize_t cols = a->dims[1] - c0;
  size_t per = a->esize * (a->rank > 2 ? (size_t)a->dims[2] : 1);
  size_t rowb = (size_t)cols * per; /* one row's bytes */
  hsize_t block = rowb >= CHUNK_BYTES ? 1 : CHUNK_BYTES / rowb;
  if (block > rows)
    block = rows;
  size_t nb = (size_t)block * rowb;
  unsigned char *buf = a->fill_id ? malloc(nb) : calloc(nb, 1);
  if (!buf)
    return -2;
  if (a->fill_id) {
    int64_t f = ID_FILL;
    for (size_t k = 0; k < nb / 8; k++)
      memcpy(buf + 8 * k, &f, 8);
  }
  /* the file type as the memory type: the bytes are already its own */
  hid_t mt = a->fill_id ? H5T_NATIVE_INT64 : a->ftype;
  int rc = 0;
  for (hsize_t r = 0; rc == 0 && r < rows; r += block) {
    hsize_t k = rows - r < block ? rows - r : block;
    hsize_t start[3] = { row0 + r, c0, 0 }, count[3] = { k, cols, 0 };
    hsize_t total = k * cols;
    if (a->rank > 2) {
      count[2] = a->dims[2];
      total *= a->dims[2];
    }
    rc = slab(a->d, mt, start, count, total, buf, NULL);
  }
  free(buf);
  return rc;
}

/* Dimension 1 of a particle element widened to n when narrower: every
 * element of the group is as wide as the widest snapshot written so far
 * (position's [N]), also one the current snapshot does not carry, so that
 * row p of every element is the particle of id row p at that step (H5MD:
 * the particle index is the second dimension).  The new columns of the
 * rows written hold the fill value. */
static int
app_widen(app *a, hsize_t n)
{
  if (a->d < 0 || !a->grow || a->dims[1] >= n)
    return 0;
  hsize_t ext[3], old = a->dims[1];
  for (int k = 0; k < a->rank; k++)
    ext[k] = a->dims[k];
  ext[1] = n;
  if (H5Dset_extent(a->d, ext) < 0)
    return -1;
  a->dims[1] = n;
  return app_fill(a, 0, a->dims[0], old);
}

/* ... at its end; a particle element's row of fewer particles than its
 * width: the chunks past them written with the fill value */
static int
app_put(app *a, hid_t memtype, hsize_t rows, hsize_t n, const void *data)
{
  hsize_t at = a->dims[0];
  int rc = app_write(a, memtype, at, rows, n, data);
  if (rc == 0 && a->grow && n < a->dims[1])
    rc = app_fill(a, at, rows, n);
  return rc;
}

static int
app_close(app *a)
{
  int rc = 0;
  if (a->d >= 0 && H5Dclose(a->d) < 0)
    rc = -1;
  a->d = -1;
  return rc;
}

static hid_t
new_group(hid_t loc, const char *name)
{
  return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

static int
close_group(hid_t g)
{
  return g >= 0 && H5Gclose(g) < 0 ? -1 : 0;
}

/* step and time of an element: hard links to position's */
static int
link_time(h5mdw *w, hid_t g)
{
  int rc = H5Lcreate_hard(w->b.file, "/particles/all/position/step", g, "step",
                          H5P_DEFAULT, H5P_DEFAULT)
                   < 0
               ? -1
               : 0;
  if (rc == 0 && w->timed
      && H5Lcreate_hard(w->b.file, "/particles/all/position/time", g, "time",
                        H5P_DEFAULT, H5P_DEFAULT)
             < 0)
    rc = -1;
  return rc;
}

/* Particle element k, at its first snapshot: a group with the value
 * dataset, `width` particles wide (the group's, position's), and step and
 * time (own ones, or links to position's). */
static int
make_element(h5mdw *w, int k, hsize_t width, int linked)
{
  wel *e = &w->p[k];
  hid_t g = H5Gopen2(w->b.file, "/particles/all", H5P_DEFAULT);
  hid_t eg = g < 0 ? -1 : new_group(g, pel[k].name);
  int rc = eg < 0 ? -1 : 0;
  hsize_t none[1] = { 0 };
  if (rc == 0 && linked && k != P_POS)
    rc = link_time(w, eg);
  else if (rc == 0) {
    rc |= app_create(&e->st, eg, "step", H5T_STD_I64LE, 8, 1, none, 0, 1024,
                     NULL);
    if (w->timed)
      rc |= app_create(&e->tm, eg, "time", H5T_IEEE_F64LE, 8, 1, none, 0, 1024,
                       NULL);
  }
  hsize_t dims[3] = { 0, width, (hsize_t)pel[k].cols };
  int64_t fill = ID_FILL;
  if (rc == 0)
    rc = app_create(&e->v, eg, "value", file_type(pel[k].kind),
                    pel[k].kind == 2 ? 4 : 8, pel[k].cols > 1 ? 3 : 2, dims, 1,
                    1, k == P_ID ? &fill : NULL);
  rc |= close_group(eg);
  rc |= close_group(g);
  e->made = 1;
  e->linked = linked && k != P_POS;
  return rc;
}

/* The file's structure, from the first snapshot: position (its step and
 * time the ones the others link to), id, radius, the box, the contacts. */
static int
h5md_layout(h5mdw *w, const gn_snapshot *s)
{
  w->timed = (s->has & GN_SNAPSHOT_HAS_TIME) != 0;
  w->tri = s->box.xy != 0 || s->box.xz != 0 || s->box.yz != 0;
  for (int k = 0; k < 3; k++)
    w->per[k] = s->box.periodic[k];
  int rc = 0;
  hid_t gpart = new_group(w->b.file, "particles");
  hid_t gall = gpart < 0 ? -1 : new_group(gpart, "all");
  rc |= close_group(gall);
  rc |= close_group(gpart);
  if (gall < 0)
    return -1;
  rc |= make_element(w, P_POS, s->n, 0);
  rc |= make_element(w, P_ID, s->n, 1);
  rc |= make_element(w, P_R, s->n, 1);
  /* image: its step and time must be position's (H5MD 1.1) */
  if (rc == 0 && (s->has & GN_SNAPSHOT_HAS_IMAGE))
    rc = make_element(w, P_IMAGE, s->n, 1);
  /* box */
  gall = rc ? -1 : H5Gopen2(w->b.file, "/particles/all", H5P_DEFAULT);
  hid_t gb = gall < 0 ? -1 : new_group(gall, "box");
  rc |= close_group(gall);
  if (gb < 0)
    rc = -1;
  if (rc == 0) {
    int32_t dim = 3;
    hid_t t = H5Tcopy(H5T_C_S1);
    char bnd[3][9];
    hsize_t three = 3;
    for (int k = 0; k < 3; k++) {
      memset(bnd[k], 0, sizeof bnd[k]);
      snprintf(bnd[k], sizeof bnd[k], "%s", w->per[k] ? "periodic" : "none");
    }
    rc |= gni_h5_write_attr(gb, "dimension", H5T_NATIVE_INT32, 0, NULL, &dim);
    if (t < 0 || H5Tset_size(t, 9) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0
        || gni_h5_write_attr(gb, "boundary", t, 1, &three, bnd) < 0)
      rc = -1;
    if (t >= 0 && H5Tclose(t) < 0)
      rc = -1;
    hid_t ge = new_group(gb, "edges");
    rc |= ge < 0 ? -1 : link_time(w, ge);
    hsize_t ed[3] = { 0, 3, 3 };
    if (ge >= 0)
      rc |= app_create(&w->edges, ge, "value", H5T_IEEE_F64LE, 8,
                       w->tri ? 3 : 2, ed, 0, 256, NULL);
    rc |= close_group(ge);
    hid_t gbd = rc ? -1 : new_group(gb, "granum_bounds");
    rc |= gbd < 0 ? -1 : link_time(w, gbd);
    hsize_t bd[3] = { 0, 2, 3 };
    if (gbd >= 0)
      rc |= app_create(&w->bounds, gbd, "value", H5T_IEEE_F64LE, 8, 3, bd, 0,
                       256, NULL);
    rc |= close_group(gbd);
  }
  rc |= close_group(gb);
  /* contacts: chunks of the first snapshot's contacts (at least 1024 and
   * at most CHUNK_BYTES of vectors) */
  hid_t gg = rc ? -1 : new_group(w->b.file, "granum");
  hid_t gc = gg < 0 ? -1 : new_group(gg, "contacts");
  if (gc < 0)
    rc = -1;
  w->cchunk = s->m < 1024 ? 1024 : s->m;
  if (w->cchunk > CHUNK_BYTES / 24)
    w->cchunk = CHUNK_BYTES / 24;
  if (rc == 0) {
    int32_t ver = 1;
    rc |= gni_h5_write_attr(gg, "layout", H5T_NATIVE_INT32, 0, NULL, &ver);
    rc |= gni_h5_write_string_attr(gc, "particles_group", "/particles/all");
    rc |= link_time(w, gc);
    hsize_t none[1] = { 0 };
    rc |= app_create(&w->offset, gc, "offset", H5T_STD_I64LE, 8, 1, none, 0,
                     1024, NULL);
    rc |= app_create(&w->ccount, gc, "count", H5T_STD_I64LE, 8, 1, none, 0,
                     1024, NULL);
    rc |= app_create(&w->cfields, gc, "fields", H5T_STD_I32LE, 4, 1, none, 0,
                     1024, NULL);
    rc |= app_create(&w->ci, gc, "i", H5T_STD_I64LE, 8, 1, none, 0, w->cchunk,
                     NULL);
    rc |= app_create(&w->cj, gc, "j", H5T_STD_I64LE, 8, 1, none, 0, w->cchunk,
                     NULL);
  }
  rc |= close_group(gc);
  rc |= close_group(gg);
  return rc;
}

static int
contact_index(h5mdw *w, const size_t *v, size_t m)
{
  if (m > w->tmp_cap) {
    int64_t *t = realloc(w->tmp, m * sizeof *t);
    if (!t)
      return -2;
    w->tmp = t;
    w->tmp_cap = m;
  }
  for (size_t k = 0; k < m; k++)
    w->tmp[k] = v[k] == GN_SNAPSHOT_NO_PARTICLE ? -1 : (int64_t)v[k];
  return 0;
}

/* contact field k's dataset, made at its first snapshot: the rows of the
 * snapshots before, which do not carry it, are zeros (written: every chunk
 * is in the file, as the reader's structure walk wants) */
static int
make_contact_field(h5mdw *w, int k)
{
  int cols = cel[k].cols;
  hid_t gc = H5Gopen2(w->b.file, "/granum/contacts", H5P_DEFAULT);
  hsize_t d3[2] = { 0, 3 };
  int rc = gc < 0 ? -1
                  : app_create(&w->c[k], gc, cel[k].name, H5T_IEEE_F64LE, 8,
                               cols > 1 ? 2 : 1, d3, 0, w->cchunk, NULL);
  rc |= close_group(gc);
  if (rc || w->crows == 0)
    return rc;
  double *z = calloc((size_t)w->cchunk * (size_t)cols, sizeof *z);
  if (!z)
    return -2;
  for (hsize_t at = 0; rc == 0 && at < w->crows; at += w->cchunk) {
    hsize_t n = w->crows - at < w->cchunk ? w->crows - at : w->cchunk;
    rc = app_write(&w->c[k], H5T_NATIVE_DOUBLE, at, n, 0, z);
  }
  free(z);
  return rc;
}

static int
h5md_put_snapshot(h5mdw *w, const gn_snapshot *s)
{
  int rc = 0;
  if (w->b.count == 0)
    rc = h5md_layout(w, s);
  if (rc)
    return rc;
  int64_t step = s->step;
  rc |= app_put(&w->p[P_POS].st, H5T_NATIVE_INT64, 1, 0, &step);
  if (w->timed)
    rc |= app_put(&w->p[P_POS].tm, H5T_NATIVE_DOUBLE, 1, 0, &s->time);
  /* one width for every element: the widest snapshot's (the fuzz
   * harness's roundtrip: velocity in a 2-particle snapshot only, then 27
   * particles without, was a velocity/value 2 wide beside a position 27
   * wide, which the reader refuses) */
  hsize_t width = w->p[P_POS].v.dims[1];
  if (s->n > width)
    width = s->n;
  for (int k = 0; rc == 0 && k < NP; k++)
    rc = app_widen(&w->p[k].v, width);
  for (int k = 0; rc == 0 && k < NP; k++) {
    wel *e = &w->p[k];
    if (pel[k].bit && !(s->has & pel[k].bit))
      continue;
    if (!e->made)
      rc = make_element(w, k, width, 0);
    if (rc == 0 && !e->linked && k != P_POS) {
      rc |= app_put(&e->st, H5T_NATIVE_INT64, 1, 0, &step);
      if (w->timed)
        rc |= app_put(&e->tm, H5T_NATIVE_DOUBLE, 1, 0, &s->time);
    }
    if (rc == 0)
      rc = app_put(&e->v, mem_type(pel[k].kind), 1, s->n, pel_data(s, k));
  }
  const gn_box *b = &s->box;
  double L[3]
      = { b->hi[0] - b->lo[0], b->hi[1] - b->lo[1], b->hi[2] - b->lo[2] };
  double m[9] = { L[0], 0, 0, b->xy, L[1], 0, b->xz, b->yz, L[2] };
  double bd[6] = { b->lo[0], b->lo[1], b->lo[2], b->hi[0], b->hi[1], b->hi[2] };
  if (rc == 0)
    rc |= app_put(&w->edges, H5T_NATIVE_DOUBLE, 1, 3, w->tri ? m : L);
  if (rc == 0)
    rc |= app_put(&w->bounds, H5T_NATIVE_DOUBLE, 1, 2, bd);
  /* contacts */
  int64_t off = (int64_t)w->crows, cnt = (int64_t)s->m;
  int32_t fields = 0;
  for (int k = 1; k < NC; k++)
    fields |= (int32_t)(s->has & cel[k].bit);
  if (rc == 0)
    rc |= app_put(&w->offset, H5T_NATIVE_INT64, 1, 0, &off);
  if (rc == 0)
    rc |= app_put(&w->ccount, H5T_NATIVE_INT64, 1, 0, &cnt);
  if (rc == 0)
    rc |= app_put(&w->cfields, H5T_NATIVE_INT32, 1, 0, &fields);
  if (rc == 0 && (rc = contact_index(w, s->i, s->m)) == 0)
    rc = app_write(&w->ci, H5T_NATIVE_INT64, w->crows, s->m, 0, w->tmp);
  if (rc == 0 && (rc = contact_index(w, s->j, s->m)) == 0)
    rc = app_write(&w->cj, H5T_NATIVE_INT64, w->crows, s->m, 0, w->tmp);
  for (int k = 0; rc == 0 && k < NC; k++) {
    if (cel[k].bit && !(s->has & cel[k].bit))
      continue;
    if (w->c[k].d < 0)
      rc = make_contact_field(w, k);
    if (rc == 0)
      rc = app_write(&w->c[k], H5T_NATIVE_DOUBLE, w->crows, s->m, 0,
                     cel_data(s, k));
  }
  if (rc == 0)
    w->crows += s->m;
  return rc;
}

static int
h5md_put(void *st, const gn_snapshot *s, gn_errctx *e)
{
  h5mdw *w = st;
  int rc = gni_io_check_writable(s, w->b.path, e);
  if (rc != GN_OK)
    return rc;
  /* what H5MD fixes at the first snapshot, and its increasing steps */
  if (w->b.count > 0) {
    const char *why = NULL;
    if (!w->timed != !(s->has & GN_SNAPSHOT_HAS_TIME))
      why = "has a time and the first not, or the reverse (one time "
            "dataset for position)";
    else if (w->p[P_IMAGE].linked && !(s->has & GN_SNAPSHOT_HAS_IMAGE))
      why = "has no image flags (H5MD: image shares position's steps)";
    else if (s->box.periodic[0] != w->per[0] || s->box.periodic[1] != w->per[1]
             || s->box.periodic[2] != w->per[2])
      why = "is periodic along other axes than the first (box/boundary is "
            "one attribute)";
    else if (!w->tri && (s->box.xy != 0 || s->box.xz != 0 || s->box.yz != 0))
      why = "is triclinic, the first was not (box/edges holds vectors)";
    if (why)
      return gn_error_set(e, GN_ENOTSUP, w->b.path, 0,
                          "H5MD output: the snapshot of step %ld %s", s->step,
                          why);
    if (s->step <= w->last_step)
      return gn_error_set(e, GN_ENOTSUP, w->b.path, 0,
                          "H5MD output: step %ld after step %ld (H5MD steps "
                          "increase)",
                          s->step, w->last_step);
  }
  for (size_t k = 0; k < s->n; k++)
    if ((int64_t)s->id[k] == ID_FILL)
      return gn_error_set(e, GN_ENOTSUP, w->b.path, 0,
                          "H5MD output: particle id %ld is the fill value "
                          "of id",
                          s->id[k]);
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  rc = h5md_put_snapshot(w, s);
  gni_h5_quiet_off(&q);
  if ((rc = gni_h5w_put_status(&w->b, rc, s, e)) == GN_OK)
    w->last_step = s->step;
  return rc;
}

static int
h5md_comment(void *st, const char *text, gn_errctx *e)
{
  h5mdw *w = st;
  return gni_h5w_comment(&w->b, "h5md", text, e);
}

/* Every dataset the writer keeps open, into all (at most NAPP). */
enum { NAPP = 7 + 3 * NP + NC };
static size_t
h5mdw_apps(h5mdw *w, app **all)
{
  app *fixed[] = { &w->offset, &w->ccount, &w->cfields, &w->edges,
                   &w->bounds, &w->ci,     &w->cj };
  size_t n = 0;
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
    all[n++] = fixed[k];
  for (int k = 0; k < NP; k++) {
    all[n++] = &w->p[k].v;
    all[n++] = &w->p[k].st;
    all[n++] = &w->p[k].tm;
  }
  for (int k = 0; k < NC; k++)
    all[n++] = &w->c[k];
  return n;
}

static int
h5md_wclose(void *st, int commit, gn_errctx *e)
{
  h5mdw *w = st;
  app *all[NAPP];
  size_t n = h5mdw_apps(w, all);
  int bad = 0;
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  for (size_t k = 0; k < n; k++)
    bad |= app_close(all[k]);
  gni_h5_quiet_off(&q);
  int rc = gni_h5w_close(&w->b, bad, commit, e);
  free(w->tmp);
  free(w);
  return rc;
}

/* the /h5md group: version, author, creator */
static int
h5md_wsetup(hid_t file)
{
  hid_t g = new_group(file, "h5md");
  int32_t ver[2] = { 1, 1 };
  hsize_t two = 2;
  int bad = g < 0;
  if (!bad)
    bad |= gni_h5_write_attr(g, "version", H5T_NATIVE_INT32, 1, &two, ver);
  hid_t ga = bad ? -1 : new_group(g, "author");
  bad |= ga < 0 || gni_h5_write_string_attr(ga, "name", "N/A");
  bad |= close_group(ga);
  hid_t gc = bad ? -1 : new_group(g, "creator");
  bad |= gc < 0 || gni_h5_write_string_attr(gc, "name", "granum")
         || gni_h5_write_string_attr(gc, "version", PACKAGE_VERSION);
  bad |= close_group(gc);
  bad |= close_group(g);
  return bad;
}

int
gni_io_h5md_writer(gn_io_writer *wr, const char *path, gn_errctx *e)
{
  h5mdw *w = calloc(1, sizeof *w);
  if (!w)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  app *all[NAPP];
  size_t n = h5mdw_apps(w, all);
  for (size_t k = 0; k < n; k++)
    all[k]->d = -1;
  int rc = gni_h5w_open(&w->b, path, "H5MD", h5md_wsetup, e);
  if (rc != GN_OK) {
    free(w);
    return rc;
  }
  return gni_io_writer_set(wr, w, h5md_put, h5md_comment, h5md_wclose);
}

/* ------------------------------------------------------------ reader */

/* An element of the particle group: a time-dependent group (its value
 * dataset, its steps) or a fixed dataset. */
typedef struct {
  hid_t d;        /* value dataset (or the fixed dataset); -1: absent */
  int timed;      /* rows by step */
  int64_t *steps; /* its steps (NULL: position's) */
  size_t nsteps;
  int rank;
  hsize_t dims[4];
  int64_t fill; /* id: the fill value (when fill_set) */
  int fill_set;
  int narrow; /* a timed particle element less wide than position */
} rel;

typedef struct {
  hid_t file;
  char path[256];
  int fd;
  uint64_t fsize;
  size_t next; /* the row of position to read */
  char where[160];
  char pbase[80]; /* the particle group, /particles/NAME */
  int64_t *steps; /* position's steps, T */
  double *times;  /* position's times or NULL */
  size_t T, N;
  rel p[NP], edges, bounds;
  int per[3];
  /* /granum/contacts */
  int has_contacts;
  int64_t *coff, *ccnt, *cfields; /* cfields: NULL when absent */
  hid_t ci, cj, c[NC];
  hsize_t crows, crows_of[NC];
  /* per snapshot scratch */
  int64_t *i64;
  size_t i64_cap;
  size_t *keep; /* new index of each row, or SIZE_MAX for a fill id */
  size_t keep_cap;
} h5mdr;

/* The checks before anything of dataset d is read (see the header).  The
 * rank must be one of ranks[0..] (ranks end in 0); then *rank and dims.
 * kind 0: a float of 4 or 8 bytes; 1: an integer of at most 8 bytes; 2:
 * at most 4.  0 or -1 (with what is wrong in *why). */
static int
check_dataset(const h5mdr *r, hid_t d, int kind, const int *ranks, int *rank,
              hsize_t *dims, const char **why)
{
  hid_t t = H5Dget_type(d);
  H5T_class_t cl = t < 0 ? H5T_NO_CLASS : H5Tget_class(t);
  size_t sz = t < 0 ? 0 : H5Tget_size(t);
  if (t >= 0 && H5Tclose(t) < 0)
    cl = H5T_NO_CLASS;
  if (kind == 0 ? cl != H5T_FLOAT || (sz != 4 && sz != 8)
                : cl != H5T_INTEGER || sz < 1 || sz > (kind == 1 ? 8u : 4u)) {
    *why = kind == 0 ? "not a dataset of 4- or 8-byte floats"
                     : "not a dataset of integers of the expected size";
    return -1;
  }
  hid_t sp = H5Dget_space(d);
  int rk = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
  int ok = 0;
  for (int k = 0; ranks[k]; k++)
    ok |= rk == ranks[k];
  /* the rank before the dimensions: a damaged one would write past dims */
  if (sp < 0 || H5Sget_simple_extent_type(sp) != H5S_SIMPLE || !ok
      || H5Sget_simple_extent_dims(sp, dims, NULL) != rk) {
    if (sp >= 0)
      (void)H5Sclose(sp);
    *why = "a dataspace of an unexpected rank";
    return -1;
  }
  if (H5Sclose(sp) < 0) {
    *why = "an unreadable dataspace";
    return -1;
  }
  /* the decompressed size, in doubles, at most GNI_H5_DEFLATE_RATIO times the
   * file's */
  uint64_t n = 1, cap = r->fsize * (uint64_t)GNI_H5_DEFLATE_RATIO / 8 + 1;
  for (int k = 0; k < rk; k++) {
    if (dims[k] != 0 && n > cap / dims[k]) {
      *why = "larger than the file could hold compressed";
      return -1;
    }
    n *= dims[k];
  }
  hid_t pl = H5Dget_create_plist(d);
  H5D_layout_t lay = pl < 0 ? H5D_LAYOUT_ERROR : H5Pget_layout(pl);
  int nf = pl < 0 ? -1 : H5Pget_nfilters(pl);
  int bad = lay != H5D_CONTIGUOUS && lay != H5D_CHUNKED && lay != H5D_COMPACT;
  bad |= nf < 0 || nf > 8 || H5Pget_external_count(pl) != 0;
  if (!bad && lay == H5D_CHUNKED) {
    hsize_t cd[32];
    bad |= H5Pget_chunk(pl, 32, cd) != rk;
  }
  for (int k = 0; !bad && k < nf; k++) {
    unsigned flags, cv[8];
    size_t ncv = 8;
    char nm[64];
    H5Z_filter_t id = H5Pget_filter2(pl, (unsigned)k, &flags, &ncv, cv,
                                     sizeof nm, nm, NULL);
    bad |= id != H5Z_FILTER_DEFLATE && id != H5Z_FILTER_SHUFFLE
           && id != H5Z_FILTER_FLETCHER32;
  }
  if (pl >= 0 && H5Pclose(pl) < 0)
    bad = 1;
  if (bad) {
    *why = "a layout, filter or external file that granum does not read";
    return -1;
  }
  if (lay == H5D_CONTIGUOUS && n > 0) {
    haddr_t off = H5Dget_offset(d);
    hsize_t st = H5Dget_storage_size(d);
    if (off != HADDR_UNDEF && (off > r->fsize || st > r->fsize - off)) {
      *why = "its data lie beyond the end of the file";
      return -1;
    }
  }
  *rank = rk;
  return 0;
}

/* rows [row, row + count) (first dimension) of d into buf as memtype; the
 * other dimensions whole up to `n1` of dimension 1 when n1 > 0. */
static int
read_rows(hid_t d, hid_t memtype, int rank, const hsize_t *dims, hsize_t row,
          hsize_t count, void *buf)
{
  hsize_t start[4] = { row, 0, 0, 0 }, cnt[4];
  hsize_t total = count;
  cnt[0] = count;
  for (int k = 1; k < rank; k++) {
    cnt[k] = dims[k];
    total *= dims[k];
  }
  return slab(d, memtype, start, cnt, total, NULL, buf);
}

/* A whole rank-1 dataset loc/name of integers (kind 1) or floats (kind 0)
 * into a new array of *n elements.  0, 1 absent, -1 bad (why), -2 memory. */
static int
read_vector(h5mdr *r, hid_t loc, const char *name, int kind, void **out,
            size_t *n, const char **why)
{
  htri_t ex = H5Lexists(loc, name, H5P_DEFAULT);
  if (ex == 0)
    return 1;
  hid_t d = ex < 0 ? -1 : H5Dopen2(loc, name, H5P_DEFAULT);
  if (d < 0) {
    *why = "not a dataset";
    return -1;
  }
  static const int one[] = { 1, 0 };
  int rank;
  hsize_t dims[4];
  int rc = check_dataset(r, d, kind, one, &rank, dims, why);
  void *buf = NULL;
  if (rc == 0) {
    buf = malloc(dims[0] ? (size_t)dims[0] * 8 : 8);
    if (!buf)
      rc = -2;
    else if (read_rows(d, kind ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, 1, dims,
                       0, dims[0], buf)
             < 0) {
      *why = "unreadable";
      rc = -1;
    }
  }
  if (H5Dclose(d) < 0 && rc == 0) {
    *why = "unreadable";
    rc = -1;
  }
  if (rc) {
    free(buf);
    return rc;
  }
  *out = buf;
  *n = (size_t)dims[0];
  return 0;
}

static void
h5mdr_free(h5mdr *r)
{
  rel *all[NP + 2];
  for (int k = 0; k < NP; k++)
    all[k] = &r->p[k];
  all[NP] = &r->edges;
  all[NP + 1] = &r->bounds;
  for (int k = 0; k < NP + 2; k++) {
    if (all[k]->d >= 0)
      (void)H5Dclose(all[k]->d);
    free(all[k]->steps);
  }
  hid_t cd[NC + 2] = { r->ci, r->cj };
  for (int k = 0; k < NC; k++)
    cd[k + 2] = r->c[k];
  for (int k = 0; k < NC + 2; k++)
    if (cd[k] >= 0)
      (void)H5Dclose(cd[k]);
  if (r->file >= 0)
    (void)H5Fclose(r->file);
  if (r->fd >= 0)
    close(r->fd);
  free(r->steps);
  free(r->times);
  free(r->coff);
  free(r->ccnt);
  free(r->cfields);
  free(r->i64);
  free(r->keep);
  free(r);
}

/* s appended to r->where (a dataset of the element it names). */
static void
where_add(h5mdr *r, const char *s)
{
  size_t l = strlen(r->where);
  snprintf(r->where + l, sizeof r->where - l, "%s", s);
}

/* An element of group g: `name` a time-dependent group (step, value) or a
 * fixed dataset.  cols: the data's last dimension (1: none).  For the
 * particles (N > 0) dimension 1 (timed) or 0 (fixed) must be N.  0 (absent
 * leaves e->d = -1), -1 (why), -2 memory. */
static int
open_element(h5mdr *r, hid_t g, const char *name, int kind, int cols,
             int matrix, size_t N, int narrow, rel *e, const char **why)
{
  e->d = -1;
  e->narrow = 0;
  htri_t ex = H5Lexists(g, name, H5P_DEFAULT);
  if (ex == 0)
    return 0;
  if (ex < 0) {
    *why = "unreadable";
    return -1;
  }
  hid_t ob = H5Oopen(g, name, H5P_DEFAULT);
  H5I_type_t type = ob < 0 ? H5I_BADID : H5Iget_type(ob);
  if (ob < 0 || H5Oclose(ob) < 0) {
    *why = "unreadable";
    return -1;
  }
  int base;
  hid_t vd;
  if (type == H5I_GROUP) {
    hid_t eg = H5Gopen2(g, name, H5P_DEFAULT);
    if (eg < 0) {
      *why = "unreadable";
      return -1;
    }
    int64_t *st = NULL;
    size_t ns = 0;
    int rc = read_vector(r, eg, "step", 1, (void **)&st, &ns, why);
    if (rc == -1) /* the dataset, for the message */
      where_add(r, "/step");
    if (rc == 1) {
      *why = "a time-dependent element without its step dataset (or with "
             "fixed step storage, which granum does not read)";
      rc = -1;
    }
    for (size_t k = 1; rc == 0 && k < ns; k++)
      if (st[k] <= st[k - 1]) {
        *why = "steps that do not increase";
        rc = -1;
      }
    vd = rc ? -1 : H5Dopen2(eg, "value", H5P_DEFAULT);
    if (rc == 0 && vd < 0) {
      *why = "a time-dependent element without its value dataset";
      where_add(r, "/value");
      rc = -1;
    }
    if (H5Gclose(eg) < 0 && rc == 0) {
      *why = "unreadable";
      rc = -1;
    }
    if (rc) {
      if (vd >= 0)
        (void)H5Dclose(vd);
      free(st);
      return rc;
    }
    e->timed = 1;
    e->steps = st;
    e->nsteps = ns;
    base = 1;
  } else if (type == H5I_DATASET) {
    vd = H5Dopen2(g, name, H5P_DEFAULT);
    if (vd < 0) {
      *why = "unreadable";
      return -1;
    }
    e->timed = 0;
    base = 0;
  } else {
    *why = "neither a group nor a dataset";
    return -1;
  }
  e->d = vd;
  /* ranks: base + (particles: 1) + (cols > 1: 1) + (matrix: 1) */
  int want = base + (N ? 1 : 0) + (cols > 1 ? 1 : 0) + (matrix ? 1 : 0);
  int ranks[2] = { want, 0 };
  if (check_dataset(r, vd, kind, ranks, &e->rank, e->dims, why))
    return -1;
  int at = base;
  if (e->timed && e->dims[0] != e->nsteps) {
    *why = "a value dataset whose first dimension is not the number of steps";
    return -1;
  }
  /* narrow: a time-dependent particle element of fewer columns than
   * position (granum before 378e853 wrote an element that only some
   * snapshots carry as wide as the widest of those; its rows are read
   * only when the snapshot's particles fit in it, get_snapshot) */
  if (N && e->dims[at] != N
      && !(narrow && e->timed && e->dims[at] > 0 && e->dims[at] < N)) {
    *why = "another number of particles than position";
    return -1;
  }
  if (N)
    e->narrow = e->dims[at++] != N;
  if (cols > 1 && e->dims[at] != (hsize_t)cols) {
    *why = "vectors of another dimension than 3 (granum reads 3-D data)";
    return -1;
  }
  if (matrix && e->dims[at + 1] != (hsize_t)cols) {
    *why = "a matrix that is not 3 x 3";
    return -1;
  }
  return 0;
}

/* The row of element e for the position row t: its own steps searched for
 * position's step.  -1 when e has no row at that step. */
static long
element_row(const h5mdr *r, const rel *e, size_t t)
{
  if (!e->timed)
    return 0;
  if (!e->steps)
    return (long)t;
  int64_t want = r->steps[t];
  size_t lo = 0, hi = e->nsteps;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (e->steps[mid] < want)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < e->nsteps && e->steps[lo] == want ? (long)lo : -1;
}

static int
read_boundary(h5mdr *r, hid_t gb, const char **why)
{
  int32_t dim = 0;
  if (gni_h5_read_attr(gb, "dimension", H5T_NATIVE_INT32, H5T_INTEGER, 1, 8, 1,
                       0, &dim)) {
    *why = "no integer attribute dimension";
    return -1;
  }
  if (dim != 3) {
    *why = "a dimension other than 3 (granum reads 3-D boxes)";
    return -1;
  }
  /* three fixed-length strings of at most 32 bytes, read as
   * NUL-terminated strings of 33 */
  char buf[3][33];
  memset(buf, 0, sizeof buf);
  hid_t mt = H5Tcopy(H5T_C_S1);
  int bad = mt < 0 || H5Tset_size(mt, sizeof buf[0]) < 0
            || H5Tset_strpad(mt, H5T_STR_NULLTERM) < 0
            || gni_h5_read_attr(gb, "boundary", mt, H5T_STRING, 1, 32, 3,
                                GNI_H5_ATTR_VECTOR, buf);
  if (mt >= 0 && H5Tclose(mt) < 0)
    bad = 1;
  if (bad) {
    *why = "no attribute boundary of 3 fixed-length strings";
    return -1;
  }
  for (int k = 0; k < 3; k++) {
    buf[k][32] = '\0';
    if (!strcmp(buf[k], "periodic"))
      r->per[k] = 1;
    else if (!strcmp(buf[k], "none"))
      r->per[k] = 0;
    else {
      *why = "a boundary other than periodic or none";
      return -1;
    }
  }
  return 0;
}

/* The particle group: /particles/all, else the only group of /particles. */
static hid_t
open_particles(h5mdr *r, const char **why)
{
  hid_t gp = H5Lexists(r->file, "particles", H5P_DEFAULT) > 0
                 ? H5Gopen2(r->file, "particles", H5P_DEFAULT)
                 : -1;
  if (gp < 0) {
    *why = "no particles group";
    return -1;
  }
  char name[64] = "all";
  if (H5Lexists(gp, "all", H5P_DEFAULT) <= 0) {
    H5G_info_t gi;
    ssize_t len = -1;
    if (H5Gget_info(gp, &gi) >= 0 && gi.nlinks == 1)
      len = H5Lget_name_by_idx(gp, ".", H5_INDEX_NAME, H5_ITER_INC, 0, name,
                               sizeof name, H5P_DEFAULT);
    if (len <= 0 || (size_t)len >= sizeof name) {
      (void)H5Gclose(gp);
      *why = "no particles/all and not exactly one particle group";
      return -1;
    }
  }
  snprintf(r->where, sizeof r->where, "/particles/%s", name);
  hid_t g = H5Gopen2(gp, name, H5P_DEFAULT);
  if (H5Gclose(gp) < 0 && g >= 0) {
    (void)H5Gclose(g);
    g = -1;
  }
  if (g < 0)
    *why = "not a group";
  return g;
}

static int
open_contacts(h5mdr *r, const char **why)
{
  /* a file of granum's has them (even empty): /granum without them is a
   * damaged one */
  if (H5Lexists(r->file, "granum", H5P_DEFAULT) <= 0)
    return 0;
  snprintf(r->where, sizeof r->where, "/granum/contacts");
  if (H5Lexists(r->file, "granum/contacts", H5P_DEFAULT) <= 0) {
    *why = "missing";
    return -1;
  }
  hid_t g = H5Gopen2(r->file, "granum/contacts", H5P_DEFAULT);
  if (g < 0) {
    *why = "not a group";
    return -1;
  }
  int64_t *st = NULL;
  size_t ns = 0, no = 0, nc = 0;
  int rc = read_vector(r, g, "step", 1, (void **)&st, &ns, why);
  if (rc == 0 && (ns != r->T || memcmp(st, r->steps, 8 * ns) != 0)) {
    *why = "steps other than position's";
    rc = -1;
  }
  free(st);
  if (rc == 0) {
    snprintf(r->where, sizeof r->where, "/granum/contacts/offset");
    rc = read_vector(r, g, "offset", 1, (void **)&r->coff, &no, why);
  }
  if (rc == 0) {
    snprintf(r->where, sizeof r->where, "/granum/contacts/count");
    rc = read_vector(r, g, "count", 1, (void **)&r->ccnt, &nc, why);
  }
  size_t nf = r->T;
  if (rc == 0) {
    snprintf(r->where, sizeof r->where, "/granum/contacts/fields");
    rc = read_vector(r, g, "fields", 1, (void **)&r->cfields, &nf, why);
    if (rc == 1) {
      nf = r->T;
      rc = 0;
    }
  }
  if (rc == 1) {
    *why = "missing";
    rc = -1;
  }
  if (rc == 0 && (no != r->T || nc != r->T || nf != r->T)) {
    *why = "not one row per step";
    rc = -1;
  }
  const char *names[NC + 2] = { "i", "j" };
  hid_t *ds[NC + 2] = { &r->ci, &r->cj };
  for (int k = 0; k < NC; k++) {
    names[k + 2] = cel[k].name;
    ds[k + 2] = &r->c[k];
  }
  for (int k = 0; rc == 0 && k < NC + 2; k++) {
    snprintf(r->where, sizeof r->where, "/granum/contacts/%s", names[k]);
    htri_t ex = H5Lexists(g, names[k], H5P_DEFAULT);
    if (ex == 0 && k > 2)
      continue;
    *ds[k] = ex > 0 ? H5Dopen2(g, names[k], H5P_DEFAULT) : -1;
    if (*ds[k] < 0) {
      *why = "missing or not a dataset";
      rc = -1;
      break;
    }
    int cols = k < 2 ? 1 : cel[k - 2].cols;
    int ranks[2] = { cols > 1 ? 2 : 1, 0 }, rank;
    hsize_t dims[4];
    rc = check_dataset(r, *ds[k], k < 2 ? 1 : 0, ranks, &rank, dims, why);
    if (rc == 0 && k == 0)
      r->crows = dims[0];
    /* a field that the later snapshots lack has fewer rows */
    if (rc == 0 && (k < 3 ? dims[0] != r->crows : dims[0] > r->crows)) {
      *why = "more rows than the contacts' i, or the required ones fewer";
      rc = -1;
    }
    if (rc == 0 && cols > 1 && dims[1] != 3) {
      *why = "not vectors of 3";
      rc = -1;
    }
    if (rc == 0 && k >= 2)
      r->crows_of[k - 2] = dims[0];
  }
  /* every snapshot's rows inside the datasets */
  for (size_t t = 0; rc == 0 && t < r->T; t++)
    if (r->coff[t] < 0 || r->ccnt[t] < 0 || (uint64_t)r->coff[t] > r->crows
        || (uint64_t)r->ccnt[t] > r->crows - (uint64_t)r->coff[t]) {
      snprintf(r->where, sizeof r->where, "/granum/contacts/offset");
      *why = "a snapshot's rows beyond the contact datasets";
      rc = -1;
    }
  if (H5Gclose(g) < 0 && rc == 0) {
    *why = "unreadable";
    rc = -1;
  }
  r->has_contacts = rc == 0;
  return rc;
}

static int
h5md_setup(h5mdr *r, const char **why)
{
  /* /h5md: version [1, y] */
  snprintf(r->where, sizeof r->where, "/h5md");
  hid_t g = H5Gopen2(r->file, "h5md", H5P_DEFAULT);
  if (g < 0) {
    *why = "no h5md group";
    return -1;
  }
  int32_t ver[2] = { 0, 0 };
  int bad = gni_h5_read_attr(g, "version", H5T_NATIVE_INT32, H5T_INTEGER, 1, 8,
                             2, GNI_H5_ATTR_VECTOR, ver)
            != 0;
  (void)H5Gclose(g);
  if (bad || ver[0] != 1) {
    *why = bad ? "no attribute version of two integers"
               : "a major version other than 1";
    return -1;
  }
  hid_t gp = open_particles(r, why);
  if (gp < 0)
    return -1;
  char base[80];
  snprintf(base, sizeof base, "%.79s", r->where);
  memcpy(r->pbase, base, sizeof base);
  int rc = 0;
  /* position first: it sets T and N */
  snprintf(r->where, sizeof r->where, "%s/position", base);
  if (H5Lexists(gp, "position", H5P_DEFAULT) <= 0) {
    *why = "missing";
    rc = -1;
  }
  if (rc == 0) {
    hid_t pg = H5Gopen2(gp, "position", H5P_DEFAULT);
    if (pg < 0) {
      *why = "not a time-dependent element";
      rc = -1;
    } else {
      (void)H5Gclose(pg);
      /* the particle count from the value dataset's dimension 1 */
      hid_t vd = H5Dopen2(gp, "position/value", H5P_DEFAULT);
      static const int three[] = { 3, 0 };
      int rank;
      hsize_t dims[4];
      rc = vd < 0 ? -1 : check_dataset(r, vd, 0, three, &rank, dims, why);
      if (vd < 0)
        *why = "no value dataset";
      if (vd >= 0)
        (void)H5Dclose(vd);
      if (rc == 0 && dims[1] == 0) {
        *why = "no particles";
        rc = -1;
      }
      r->N = rc == 0 ? (size_t)dims[1] : 0;
    }
  }
  if (rc == 0)
    rc = open_element(r, gp, "position", 0, 3, 0, r->N, 0, &r->p[P_POS], why);
  if (rc == 0) {
    r->steps = r->p[P_POS].steps;
    r->T = r->p[P_POS].nsteps;
    r->p[P_POS].steps = NULL;
    size_t nt = 0;
    hid_t pg = H5Gopen2(gp, "position", H5P_DEFAULT);
    snprintf(r->where, sizeof r->where, "%s/position/time", base);
    rc = pg < 0 ? -1
                : read_vector(r, pg, "time", 0, (void **)&r->times, &nt, why);
    if (pg >= 0)
      (void)H5Gclose(pg);
    if (rc == 1)
      rc = 0;
    else if (rc == 0 && nt != r->T) {
      *why = "not one time per step";
      rc = -1;
    }
  }
  for (int k = 1; rc == 0 && k < NP; k++) {
    snprintf(r->where, sizeof r->where, "%s/%s", base, pel[k].name);
    rc = open_element(r, gp, pel[k].name, pel[k].kind, pel[k].cols, 0, r->N,
                      k != P_ID, &r->p[k], why);
    if (rc == 0 && k == P_ID && r->p[k].d >= 0) {
      hid_t pl = H5Dget_create_plist(r->p[k].d);
      H5D_fill_value_t fv;
      if (pl >= 0 && H5Pfill_value_defined(pl, &fv) >= 0
          && fv == H5D_FILL_VALUE_USER_DEFINED
          && H5Pget_fill_value(pl, H5T_NATIVE_INT64, &r->p[k].fill) >= 0)
        r->p[k].fill_set = 1;
      if (pl >= 0)
        (void)H5Pclose(pl);
    }
    if (rc == 0 && k == P_R && r->p[k].d < 0) {
      *why = "missing: granum needs the radii (LAMMPS's dump h5md writes "
             "none; add them as a fixed dataset [N] or an element)";
      rc = -1;
    }
  }
  /* each element with its own steps: equal to position's means row t */
  for (int k = 0; rc == 0 && k < NP; k++)
    if (r->p[k].steps && r->p[k].nsteps == r->T
        && memcmp(r->p[k].steps, r->steps, 8 * r->T) == 0) {
      free(r->p[k].steps);
      r->p[k].steps = NULL;
    }
  /* box */
  hid_t gb = -1;
  if (rc == 0) {
    snprintf(r->where, sizeof r->where, "%s/box", base);
    gb = H5Lexists(gp, "box", H5P_DEFAULT) > 0
             ? H5Gopen2(gp, "box", H5P_DEFAULT)
             : -1;
    if (gb < 0) {
      *why = "missing";
      rc = -1;
    }
  }
  if (rc == 0)
    rc = read_boundary(r, gb, why);
  if (rc == 0) {
    snprintf(r->where, sizeof r->where, "%s/box/edges", base);
    /* a vector or, triclinic, a matrix (the rank tells which) */
    rc = open_element(r, gb, "edges", 0, 3, 0, 0, 0, &r->edges, why);
    if (rc == -1 && r->edges.d >= 0) {
      (void)H5Dclose(r->edges.d);
      free(r->edges.steps);
      memset(&r->edges, 0, sizeof r->edges);
      rc = open_element(r, gb, "edges", 0, 3, 1, 0, 0, &r->edges, why);
    }
    if (rc == 0 && r->edges.d < 0) {
      *why = "missing";
      rc = -1;
    }
  }
  if (rc == 0) {
    snprintf(r->where, sizeof r->where, "%s/box/granum_bounds", base);
    /* [T][2][3]: lo and hi as two "particles" of a vector element */
    rc = open_element(r, gb, "granum_bounds", 0, 3, 0, 2, 0, &r->bounds, why);
  }
  rel *bx[2] = { &r->edges, &r->bounds };
  for (int k = 0; rc == 0 && k < 2; k++)
    if (bx[k]->steps && bx[k]->nsteps == r->T
        && memcmp(bx[k]->steps, r->steps, 8 * r->T) == 0) {
      free(bx[k]->steps);
      bx[k]->steps = NULL;
    }
  if (gb >= 0)
    (void)H5Gclose(gb);
  (void)H5Gclose(gp);
  if (rc == 0)
    rc = open_contacts(r, why);
  return rc;
}

/* One element's row for position row t into buf (memtype): 1 read, 0 the
 * element has no row at that step (or is absent), -1 error. */
static int
read_element(h5mdr *r, const rel *e, size_t t, hid_t memtype, void *buf)
{
  if (e->d < 0)
    return 0;
  long row = element_row(r, e, t);
  if (row < 0)
    return 0;
  if (!e->timed)
    return read_rows(e->d, memtype, e->rank, e->dims, 0, e->dims[0], buf) < 0
               ? -1
               : 1;
  return read_rows(e->d, memtype, e->rank, e->dims, (hsize_t)row, 1, buf) < 0
             ? -1
             : 1;
}

static int
grow_i64(h5mdr *r, size_t n)
{
  if (n <= r->i64_cap)
    return 0;
  int64_t *p = realloc(r->i64, n * sizeof *p);
  if (!p)
    return -2;
  r->i64 = p;
  r->i64_cap = n;
  return 0;
}

/* Keep the rows whose id is not the fill value: compact every array. */
static void
compact(h5mdr *r, gn_snapshot *s, size_t N)
{
  size_t n = 0;
  for (size_t k = 0; k < N; k++) {
    if (r->keep[k] == SIZE_MAX)
      continue;
    r->keep[k] = n;
    if (n != k) {
      s->id[n] = s->id[k];
      s->r[n] = s->r[k];
      memcpy(s->x + 3 * n, s->x + 3 * k, 3 * sizeof *s->x);
      if (s->has & GN_SNAPSHOT_HAS_V)
        memcpy(s->v + 3 * n, s->v + 3 * k, 3 * sizeof *s->v);
      if (s->has & GN_SNAPSHOT_HAS_OMEGA)
        memcpy(s->omega + 3 * n, s->omega + 3 * k, 3 * sizeof *s->omega);
      if (s->has & GN_SNAPSHOT_HAS_FORCE)
        memcpy(s->force + 3 * n, s->force + 3 * k, 3 * sizeof *s->force);
      if (s->has & GN_SNAPSHOT_HAS_IMAGE)
        memcpy(s->image + 3 * n, s->image + 3 * k, 3 * sizeof *s->image);
      if (s->has & GN_SNAPSHOT_HAS_MASS)
        s->mass[n] = s->mass[k];
      if (s->has & GN_SNAPSHOT_HAS_SPECIES)
        s->species[n] = s->species[k];
    }
    n++;
  }
  s->n = n;
}

/* The snapshot of position row t.  0, -1 (the object in r->where), -2
 * memory, -3 a contact index outside the particles, -4 a narrow element
 * without the rows of one of the snapshot's particles. */
static int
get_snapshot(h5mdr *r, size_t t, gn_snapshot *s)
{
  size_t N = r->N;
  unsigned has = 0;
  for (int k = 3; k < NP; k++)
    if (r->p[k].d >= 0 && element_row(r, &r->p[k], t) >= 0)
      has |= pel[k].bit;
  if (r->times)
    has |= GN_SNAPSHOT_HAS_TIME;
  unsigned phas = has; /* the particles' (the contacts' reserved below) */
  int contacts = r->has_contacts;
  for (int k = 1; contacts && k < NC; k++)
    if (r->c[k] >= 0 && (!r->cfields || ((uint64_t)r->cfields[t] & cel[k].bit)))
      has |= cel[k].bit;
  if (gn_snapshot_reserve_particles(s, N, phas) != GN_OK)
    return -2;
  s->step = (long)r->steps[t];
  if (r->times)
    s->time = r->times[t];
  const char *base = r->pbase;
  int got_narrow[NP] = { 0 };
  for (int k = 0; k < NP; k++) {
    if (k != P_ID && k >= 3 && !(has & pel[k].bit))
      continue;
    snprintf(r->where, sizeof r->where, "%s/%s%s (step %ld)", base, pel[k].name,
             r->p[k].timed ? "/value" : "", s->step);
    int got
        = read_element(r, &r->p[k], t, mem_type(pel[k].kind), pel_data(s, k));
    if (got < 0)
      return -1;
    got_narrow[k] = got == 1 && r->p[k].narrow;
    if (got == 0 && k == P_R)
      return -1;               /* radii at every step */
    if (got == 0 && k == P_ID) /* LAMMPS: sorted by id, none written */
      for (size_t p = 0; p < N; p++)
        s->id[p] = (long)p + 1;
  }
  /* rows of a fill id are not particles */
  if (N > r->keep_cap) {
    size_t *p = realloc(r->keep, N * sizeof *p);
    if (!p)
      return -2;
    r->keep = p;
    r->keep_cap = N;
  }
  int holes = 0;
  for (size_t p = 0; p < N; p++) {
    int fill = r->p[P_ID].fill_set && (int64_t)s->id[p] == r->p[P_ID].fill;
    r->keep[p] = fill ? SIZE_MAX : p;
    holes |= fill;
  }
  /* a narrow element's rows: every particle of the snapshot among them
   * (the rows past its width, not read, fill rows only) */
  for (int k = 0; k < NP; k++)
    for (size_t p = got_narrow[k] ? (size_t)r->p[k].dims[1] : N; p < N; p++)
      if (r->keep[p] != SIZE_MAX) {
        snprintf(r->where, sizeof r->where, "%s/%s/value (step %ld)", base,
                 pel[k].name, s->step);
        return -4;
      }
  s->has = phas; /* the contacts' bits: by gn_snapshot_reserve_contacts */
  s->n = N;
  if (holes)
    compact(r, s, N);
  /* the box */
  double m[9];
  snprintf(r->where, sizeof r->where, "%s/box/edges%s (step %ld)", base,
           r->edges.timed ? "/value" : "", s->step);
  if (read_element(r, &r->edges, t, H5T_NATIVE_DOUBLE, m) != 1)
    return -1;
  int tri = r->edges.rank == r->edges.timed + 2;
  if (tri && (m[1] != 0 || m[2] != 0 || m[5] != 0))
    return -1; /* a general triclinic box: not LAMMPS's restricted form */
  double L[3] = { tri ? m[0] : m[0], tri ? m[4] : m[1], tri ? m[8] : m[2] };
  double bd[6];
  snprintf(r->where, sizeof r->where, "%s/box/granum_bounds%s (step %ld)", base,
           r->bounds.timed ? "/value" : "", s->step);
  int gotb = read_element(r, &r->bounds, t, H5T_NATIVE_DOUBLE, bd);
  if (gotb < 0)
    return -1;
  for (int k = 0; k < 3; k++) {
    s->box.lo[k] = gotb ? bd[k] : 0;
    s->box.hi[k] = gotb ? bd[3 + k] : L[k];
    s->box.periodic[k] = r->per[k];
  }
  s->box.xy = tri ? m[3] : 0;
  s->box.xz = tri ? m[6] : 0;
  s->box.yz = tri ? m[7] : 0;
  if (!contacts)
    return 0;
  /* contacts */
  size_t mm = (size_t)r->ccnt[t];
  hsize_t off = (hsize_t)r->coff[t];
  if (gn_snapshot_reserve_contacts(s, mm, has) != GN_OK || grow_i64(r, mm))
    return -2;
  hsize_t d1[1] = { r->crows }, d3[2] = { r->crows, 3 };
  hid_t idx[2] = { r->ci, r->cj };
  size_t *out[2] = { s->i, s->j };
  for (int q = 0; q < 2; q++) {
    snprintf(r->where, sizeof r->where, "/granum/contacts/%s (step %ld)",
             q ? "j" : "i", s->step);
    if (read_rows(idx[q], H5T_NATIVE_INT64, 1, d1, off, mm, r->i64) < 0)
      return -1;
    for (size_t c = 0; c < mm; c++) {
      int64_t v = r->i64[c];
      if (v == -1 && q == 1)
        out[q][c] = GN_SNAPSHOT_NO_PARTICLE;
      else if (v >= 0 && (uint64_t)v < N && r->keep[v] != SIZE_MAX)
        out[q][c] = r->keep[v];
      else
        return -3;
    }
  }
  for (int k = 0; k < NC; k++) {
    if (r->c[k] < 0 || (cel[k].bit && !(has & cel[k].bit)))
      continue;
    snprintf(r->where, sizeof r->where, "/granum/contacts/%s (step %ld)",
             cel[k].name, s->step);
    if (r->crows_of[k] < off || mm > r->crows_of[k] - off)
      return -1;
    if (read_rows(r->c[k], H5T_NATIVE_DOUBLE, cel[k].cols > 1 ? 2 : 1,
                  cel[k].cols > 1 ? d3 : d1, off, mm, cel_data(s, k))
        < 0)
      return -1;
  }
  s->m = mm;
  return 0;
}

static int
h5md_next(void *st, gn_snapshot *s, gn_errctx *e)
{
  h5mdr *r = st;
  if (r->next >= r->T)
    return GN_EOF;
  gn_snapshot_clear(s);
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  int rc = get_snapshot(r, r->next, s);
  gni_h5_quiet_off(&q);
  if (rc)
    return gni_h5r_status(rc, r->path, r->where, "H5MD LAYOUT", e);
  if (!r->has_contacts) /* LAMMPS's dump h5md: particles only */
    s->has |= GN_SNAPSHOT_HAS_CONTACTS_UNREAD;
  r->next++;
  return GN_OK;
}

static void
h5md_locate(void *st, int what, size_t k, gni_io_loc *loc)
{
  h5mdr *r = st;
  loc->file = r->path;
  loc->line = 0;
  size_t t = r->next ? r->next - 1 : 0;
  long step = r->T ? (long)r->steps[t] : 0;
  if (what == GNI_LOC_PARTICLE)
    snprintf(loc->object, sizeof loc->object,
             "/particles step %ld particle row %zu", step, k);
  else if (what == GNI_LOC_CONTACT)
    snprintf(loc->object, sizeof loc->object,
             "/granum/contacts step %ld row %zu", step, k);
  else if (r->next)
    snprintf(loc->object, sizeof loc->object, "/particles step %ld", step);
}

static int
h5md_progress(void *st, double *f)
{
  const h5mdr *r = st;
  if (r->T == 0)
    return -1;
  *f = (double)r->next / (double)r->T;
  return 0;
}

static void
h5md_rclose(void *st)
{
  if (!st)
    return;
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  h5mdr_free(st);
  gni_h5_quiet_off(&q);
}

int
gni_io_h5md_open(gn_io_reader *rd, const gn_io_reader_opts *o, gn_errctx *e)
{
  if (!o->path || !strcmp(o->path, "-"))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "H5MD input needs a file name, not stdin");
  int fd = -1;
  uint64_t fsize = 0;
  int rc = gni_h5_check_file(o->path, "an HDF5 file", &fd, &fsize, e);
  if (rc != GN_OK)
    return rc;
  return gni_h5md_open_checked(rd, o, fd, fsize, H5I_INVALID_HID, e);
}

int
gni_h5md_open_checked(gn_io_reader *rd, const gn_io_reader_opts *o, int fd,
                      uint64_t fsize, hid_t file, gn_errctx *e)
{
  h5mdr *r = calloc(1, sizeof *r);
  if (!r) {
    gni_h5_quiet q;
    gni_h5_quiet_on(&q);
    if (file >= 0)
      (void)H5Fclose(file); /* failing anyway */
    gni_h5_quiet_off(&q);
    close(fd);
    return gn_error_set(e, GN_ENOMEM, o->path, 0, "out of memory");
  }
  r->file = -1;
  r->fd = -1;
  r->ci = r->cj = -1;
  for (int k = 0; k < NC; k++)
    r->c[k] = -1;
  for (int k = 0; k < NP; k++)
    r->p[k].d = -1;
  r->edges.d = r->bounds.d = -1;
  snprintf(r->path, sizeof r->path, "%s", o->path);
  r->fd = fd;
  r->fsize = fsize;
  int rc;
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  r->file = file >= 0 ? file : H5Fopen(o->path, H5F_ACC_RDONLY, H5P_DEFAULT);
  const char *why = "cannot open as an HDF5 file";
  int bad = r->file < 0 ? -1 : h5md_setup(r, &why);
  gni_h5_quiet_off(&q);
  if (bad == -2) {
    h5md_rclose(r);
    return gn_error_set(e, GN_ENOMEM, o->path, 0, "out of memory");
  }
  if (bad) {
    rc = r->file < 0 ? gn_error_set(e, GN_EIO, o->path, 0, "%s", why)
                     : gn_error_set(e, GN_EFORMAT, o->path, 0, "H5MD: %s: %s",
                                    r->where, why);
    h5md_rclose(r);
    return rc;
  }
  return gni_io_reader_set(rd, r, h5md_next, h5md_rclose, h5md_locate,
                           h5md_progress);
}
