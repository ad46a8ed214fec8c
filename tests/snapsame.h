/* snapsame.h -- same_snapshot(): two snapshots equal bit for bit (the
 * fuzz harnesses' round trip, fuzz-replay hdf5-messages --same and
 * h5-open-ids --same), and read_hdf5_all(): the snapshots of the
 * reference file those two compare with.  Static functions: include it in
 * one file of a program. */
#ifndef GN_TESTS_SNAPSAME_H
#define GN_TESTS_SNAPSAME_H

#include <string.h>

#include <granum/gn_io.h>
#include <granum/gn_snapshot.h>

static int
same(const void *a, const void *b, size_t bytes)
{
  return (!a && !b) || bytes == 0 || (a && b && memcmp(a, b, bytes) == 0);
}

/* same() for an optional array: 1 when x lacks it (has == 0). */
static int
same_if(unsigned has, const void *a, const void *b, size_t bytes)
{
  return !has || same(a, b, bytes);
}

/* 1 when y holds x's snapshot bit for bit: counts, step, box, time and
 * every array x has (the has bits equal). */
static int
same_snapshot(const gn_snapshot *x, const gn_snapshot *y)
{
  size_t n = x->n, m = x->m;
  unsigned h = x->has;
  if (y->n != n || y->m != m || y->has != h || y->step != x->step
      || memcmp(&x->box, &y->box, sizeof x->box) != 0)
    return 0;
  return same_if(h & GN_SNAPSHOT_HAS_TIME, &x->time, &y->time, sizeof x->time)
         && same(x->id, y->id, n * sizeof *x->id)
         && same(x->x, y->x, 3 * n * sizeof *x->x)
         && same(x->r, y->r, n * sizeof *x->r)
         && same_if(h & GN_SNAPSHOT_HAS_V, x->v, y->v, 3 * n * 8)
         && same_if(h & GN_SNAPSHOT_HAS_OMEGA, x->omega, y->omega, 3 * n * 8)
         && same_if(h & GN_SNAPSHOT_HAS_MASS, x->mass, y->mass, n * 8)
         && same_if(h & GN_SNAPSHOT_HAS_IMAGE, x->image, y->image, 3 * n * 4)
         && same_if(h & GN_SNAPSHOT_HAS_SPECIES, x->species, y->species, n * 4)
         && same(x->i, y->i, m * sizeof *x->i)
         && same(x->j, y->j, m * sizeof *x->j) && same(x->f, y->f, 3 * m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_FT, x->ft, y->ft, 3 * m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_BRANCH, x->branch, y->branch, 3 * m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_CPOINT, x->cpoint, y->cpoint, 3 * m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_DELTA, x->delta, y->delta, m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_DELTA_T, x->delta_t, y->delta_t, m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_NORMAL, x->normal, y->normal, 3 * m * 8)
         && same_if(h & GN_SNAPSHOT_HAS_FORCE, x->force, y->force, 3 * n * 8);
}

/* The snapshots of the HDF5 file PATH (at most MAX) in ref[0..*nref): 0,
 * or the reader's status.  Inline: the fuzz harnesses include this file
 * without calling it. */
static inline int
read_hdf5_all(const char *path, gn_snapshot *ref, size_t max, size_t *nref,
              gn_errctx *e)
{
  gn_errctx_clear(e);
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.format = GN_IO_FORMAT_HDF5;
  o.path = path;
  gn_io_reader *r;
  *nref = 0;
  int st = gn_io_reader_open(&r, &o, e);
  if (st != GN_OK)
    return st;
  while (st == GN_OK && *nref < max) {
    gn_snapshot_init(&ref[*nref]);
    if ((st = gn_io_reader_next(r, &ref[*nref], e)) == GN_OK)
      (*nref)++;
    else
      gn_snapshot_free(&ref[*nref]);
  }
  gn_io_reader_close(&r);
  return st == GN_OK || st == GN_EOF ? GN_OK : st;
}

#endif
