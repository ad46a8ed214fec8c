/* io_hdf5.c -- granum's HDF5 layout (granum-dump(5), HDF5 LAYOUT).
 *
 *   /                      attributes granum_format = "granum-dump",
 *                          granum_layout = 1, nsnapshots
 *   /snapshot_0000000/     one group per snapshot, numbered from 0 in the
 *                          order written; attributes step, time (when
 *                          known), has (the GN_SNAPSHOT_HAS_* bits), box_lo[3],
 *                          box_hi[3], box_tilt[3] (xy xz yz),
 *                          box_periodic[3]
 *     particles/           id (int64 n), x (float64 n x 3), r (n),
 *                          optional v, omega (n x 3), mass (n),
 *                          image (int32 n x 3), species (int32 n)
 *     contacts/            i, j (int64 m: 0-based particle indices, j = -1
 *                          for a wall), f (m x 3), optional ft, branch,
 *                          cpoint (m x 3), delta, delta_t (m)
 *
 * Doubles are stored as IEEE float64 little-endian, so a snapshot read back
 * is bit-for-bit the one written.  Every hid_t and herr_t is checked; the
 * HDF5 error printer is switched off around each call into this file (and
 * restored), so the library never prints.  The writer writes to a
 * temporary file renamed over PATH on a committed close only.
 */
#include <config.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "io/io_impl.h"
#include "core/outfile_impl.h"

#define LAYOUT_VERSION 1

/* Silence HDF5's own error printing for the duration of a call. */
typedef struct {
  H5E_auto2_t func;
  void *data;
} quiet;

/* (If these fail, HDF5 may print its error stack; nothing else changes,
 * every status below is still checked.) */
static void
quiet_on(quiet *q)
{
  q->func = NULL;
  q->data = NULL;
  if (H5Eget_auto2(H5E_DEFAULT, &q->func, &q->data) < 0)
    q->func = NULL;
  (void)H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void
quiet_off(const quiet *q)
{
  (void)H5Eset_auto2(H5E_DEFAULT, q->func, q->data);
}

/* ------------------------------------------------------------ writer */

typedef struct {
  hid_t file;
  const char *path; /* final name, owned by out */
  gni_outfile out;  /* complete under its name only after a commit */
  size_t count;
  int ncomment;
} h5w;

static int
write_attr(hid_t loc, const char *name, hid_t type, int rank,
           const hsize_t *dims, const void *val)
{
  hid_t sp = rank ? H5Screate_simple(rank, dims, NULL) : H5Screate(H5S_SCALAR);
  if (sp < 0)
    return -1;
  hid_t a = H5Acreate2(loc, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = a < 0 ? -1 : H5Awrite(a, type, val);
  if (a >= 0 && H5Aclose(a) < 0)
    st = -1;
  if (H5Sclose(sp) < 0)
    st = -1;
  return st < 0 ? -1 : 0;
}

static int
write_string_attr(hid_t loc, const char *name, const char *val)
{
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0)
    return -1;
  int rc = 0;
  if (H5Tset_size(t, strlen(val) + 1) < 0
      || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0)
    rc = -1;
  if (rc == 0)
    rc = write_attr(loc, name, t, 0, NULL, val);
  if (H5Tclose(t) < 0)
    rc = -1;
  return rc;
}

/* A dataset of n rows of `cols` values (cols 1: a vector). */
static int
write_ds(hid_t g, const char *name, hid_t memtype, hid_t filetype, size_t n,
         int cols, const void *data)
{
  hsize_t dims[2] = { n, (hsize_t)cols };
  hid_t sp = H5Screate_simple(cols > 1 ? 2 : 1, dims, NULL);
  if (sp < 0)
    return -1;
  hid_t d = H5Dcreate2(g, name, filetype, sp, H5P_DEFAULT, H5P_DEFAULT,
                       H5P_DEFAULT);
  herr_t st = d < 0 ? -1 : 0;
  if (d >= 0 && n > 0)
    st = H5Dwrite(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (d >= 0 && H5Dclose(d) < 0)
    st = -1;
  if (H5Sclose(sp) < 0)
    st = -1;
  return st < 0 ? -1 : 0;
}

static int
write_index(hid_t g, const char *name, const size_t *v, size_t m)
{
  int64_t *t = malloc((m ? m : 1) * sizeof *t);
  if (!t)
    return -2;
  for (size_t k = 0; k < m; k++)
    t[k] = v[k] == GN_SNAPSHOT_NO_PARTICLE ? -1 : (int64_t)v[k];
  int rc = write_ds(g, name, H5T_NATIVE_INT64, H5T_STD_I64LE, m, 1, t);
  free(t);
  return rc;
}

static int
put_snapshot(h5w *w, const gn_snapshot *s)
{
  char name[64];
  snprintf(name, sizeof name, "snapshot_%07zu", w->count);
  hid_t g = H5Gcreate2(w->file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0)
    return -1;
  int rc = 0;
  hsize_t three = 3;
  int64_t step = s->step;
  unsigned has = s->has;
  int per[3] = { s->box.periodic[0], s->box.periodic[1], s->box.periodic[2] };
  double tilt[3] = { s->box.xy, s->box.xz, s->box.yz };
  rc |= write_attr(g, "step", H5T_NATIVE_INT64, 0, NULL, &step);
  if (s->has & GN_SNAPSHOT_HAS_TIME)
    rc |= write_attr(g, "time", H5T_NATIVE_DOUBLE, 0, NULL, &s->time);
  rc |= write_attr(g, "has", H5T_NATIVE_UINT, 0, NULL, &has);
  rc |= write_attr(g, "box_lo", H5T_NATIVE_DOUBLE, 1, &three, s->box.lo);
  rc |= write_attr(g, "box_hi", H5T_NATIVE_DOUBLE, 1, &three, s->box.hi);
  rc |= write_attr(g, "box_tilt", H5T_NATIVE_DOUBLE, 1, &three, tilt);
  rc |= write_attr(g, "box_periodic", H5T_NATIVE_INT, 1, &three, per);
  hid_t gp
      = rc ? -1
           : H5Gcreate2(g, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (gp < 0)
    rc = -1;
  if (rc == 0) {
    size_t n = s->n;
    hid_t D = H5T_NATIVE_DOUBLE, DF = H5T_IEEE_F64LE;
    rc |= write_ds(gp, "id", H5T_NATIVE_LONG, H5T_STD_I64LE, n, 1, s->id);
    rc |= write_ds(gp, "x", D, DF, n, 3, s->x);
    rc |= write_ds(gp, "r", D, DF, n, 1, s->r);
    if (s->has & GN_SNAPSHOT_HAS_V)
      rc |= write_ds(gp, "v", D, DF, n, 3, s->v);
    if (s->has & GN_SNAPSHOT_HAS_OMEGA)
      rc |= write_ds(gp, "omega", D, DF, n, 3, s->omega);
    if (s->has & GN_SNAPSHOT_HAS_MASS)
      rc |= write_ds(gp, "mass", D, DF, n, 1, s->mass);
    if (s->has & GN_SNAPSHOT_HAS_IMAGE)
      rc |= write_ds(gp, "image", H5T_NATIVE_INT, H5T_STD_I32LE, n, 3,
                     s->image);
    if (s->has & GN_SNAPSHOT_HAS_SPECIES)
      rc |= write_ds(gp, "species", H5T_NATIVE_INT, H5T_STD_I32LE, n, 1,
                     s->species);
  }
  if (gp >= 0 && H5Gclose(gp) < 0)
    rc = -1;
  hid_t gc
      = rc ? -1
           : H5Gcreate2(g, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (gc < 0)
    rc = -1;
  if (rc == 0) {
    size_t m = s->m;
    hid_t D = H5T_NATIVE_DOUBLE, DF = H5T_IEEE_F64LE;
    int r1 = write_index(gc, "i", s->i, m);
    int r2 = r1 ? r1 : write_index(gc, "j", s->j, m);
    rc = r2;
    if (rc == 0) {
      rc |= write_ds(gc, "f", D, DF, m, 3, s->f);
      if (s->has & GN_SNAPSHOT_HAS_FT)
        rc |= write_ds(gc, "ft", D, DF, m, 3, s->ft);
      if (s->has & GN_SNAPSHOT_HAS_BRANCH)
        rc |= write_ds(gc, "branch", D, DF, m, 3, s->branch);
      if (s->has & GN_SNAPSHOT_HAS_CPOINT)
        rc |= write_ds(gc, "cpoint", D, DF, m, 3, s->cpoint);
      if (s->has & GN_SNAPSHOT_HAS_DELTA)
        rc |= write_ds(gc, "delta", D, DF, m, 1, s->delta);
      if (s->has & GN_SNAPSHOT_HAS_DELTA_T)
        rc |= write_ds(gc, "delta_t", D, DF, m, 1, s->delta_t);
    }
  }
  if (gc >= 0 && H5Gclose(gc) < 0)
    rc = -1;
  if (H5Gclose(g) < 0)
    rc = -1;
  if (rc == 0)
    w->count++;
  return rc;
}

static int
hdf5_put(void *st, const gn_snapshot *s, gn_errctx *e)
{
  h5w *w = st;
  int rc = gni_io_check_writable(s, w->path, e);
  if (rc != GN_OK)
    return rc;
  quiet q;
  quiet_on(&q);
  rc = put_snapshot(w, s);
  quiet_off(&q);
  if (rc == -2)
    return gn_error_set(e, GN_ENOMEM, w->path, 0, "out of memory");
  if (rc)
    return gn_error_set(e, GN_EIO, w->path, 0,
                        "HDF5 error writing snapshot %zu (step %ld)", w->count,
                        s->step);
  return GN_OK;
}

static int
hdf5_comment(void *st, const char *text, gn_errctx *e)
{
  h5w *w = st;
  char name[32];
  snprintf(name, sizeof name, "comment_%d", w->ncomment);
  quiet q;
  quiet_on(&q);
  int rc = write_string_attr(w->file, name, text);
  quiet_off(&q);
  if (rc)
    return gn_error_set(e, GN_EIO, w->path, 0, "HDF5 error writing %s", name);
  w->ncomment++;
  return GN_OK;
}

static void
h5w_free(h5w *w)
{
  free(w);
}

static int
hdf5_wclose(void *st, int commit, gn_errctx *e)
{
  h5w *w = st;
  quiet q;
  quiet_on(&q);
  int bad = 0;
  if (commit) {
    int64_t n = (int64_t)w->count;
    bad |= write_attr(w->file, "nsnapshots", H5T_NATIVE_INT64, 0, NULL, &n);
  }
  if (H5Fclose(w->file) < 0)
    bad = 1;
  quiet_off(&q);
  int rc = GN_OK;
  if (commit && bad)
    rc = gn_error_set(e, GN_EIO, w->path, 0, "HDF5 error closing the file");
  int frc = gni_outfile_finish(&w->out, commit && rc == GN_OK, e);
  if (rc == GN_OK)
    rc = frc;
  h5w_free(w);
  return rc;
}

int
gni_io_hdf5_writer(gn_io_writer *wr, const char *path, gn_errctx *e)
{
  if (!path || !strcmp(path, "-"))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "HDF5 output needs a file name (-o FILE)");
  h5w *w = calloc(1, sizeof *w);
  if (!w)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  /* the shared output-file mechanism makes the empty temporary file (mode
   * 0666 less the umask); HDF5 then truncates and writes it */
  int fd = gni_outfile_open(&w->out, path, e);
  if (fd < 0) {
    h5w_free(w);
    return e ? e->status : GN_EIO;
  }
  close(fd);
  w->path = w->out.path;
  quiet q;
  quiet_on(&q);
  w->file = H5Fcreate(gni_outfile_name(&w->out), H5F_ACC_TRUNC, H5P_DEFAULT,
                      H5P_DEFAULT);
  int bad = w->file < 0;
  if (!bad) {
    int32_t ver = LAYOUT_VERSION;
    bad |= write_string_attr(w->file, "granum_format", "granum-dump");
    bad |= write_attr(w->file, "granum_layout", H5T_NATIVE_INT32, 0, NULL,
                      &ver);
    if (bad)
      (void)H5Fclose(w->file); /* failing anyway; the file is removed */
  }
  quiet_off(&q);
  if (bad) {
    gni_outfile_finish(&w->out, 0, NULL);
    int rc = gn_error_set(e, GN_EIO, path, 0, "cannot create the HDF5 file");
    h5w_free(w);
    return rc;
  }
  wr->state = w;
  wr->put = hdf5_put;
  wr->comment = hdf5_comment;
  wr->close = hdf5_wclose;
  return GN_OK;
}

/* ------------------------------------------------------------ reader */

typedef struct {
  hid_t file;
  char path[256];
  size_t next;
  char where[64]; /* the object an error is about */
} h5r;

/* Read attribute `name` of loc into val (memtype, count elements).
 * 1 when absent (and !required), 0 read, -1 error. */
static int
read_attr(hid_t loc, const char *name, hid_t memtype, size_t count, void *val,
          int required)
{
  htri_t ex = H5Aexists(loc, name);
  if (ex < 0)
    return -1;
  if (ex == 0)
    return required ? -1 : 1;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0)
    return -1;
  int rc = 0;
  hid_t sp = H5Aget_space(a);
  hssize_t np = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
  if (np != (hssize_t)count || H5Aread(a, memtype, val) < 0)
    rc = -1;
  if (sp >= 0 && H5Sclose(sp) < 0)
    rc = -1;
  if (H5Aclose(a) < 0)
    rc = -1;
  return rc;
}

/* Read dataset `name` (n rows of cols) into *buf (grown by realloc-like
 * reserve already done by the caller: buf must hold n*cols).  present:
 * whether the has-bit says it exists.  0 ok, -1 HDF5 error or shape
 * mismatch. */
static int
read_ds(hid_t g, const char *name, hid_t memtype, size_t n, int cols, void *buf)
{
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  if (d < 0)
    return -1;
  int rc = 0;
  hid_t sp = H5Dget_space(d);
  int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
  hsize_t dims[2] = { 0, 0 };
  if (rank != (cols > 1 ? 2 : 1)
      || H5Sget_simple_extent_dims(sp, dims, NULL) < 0 || dims[0] != n
      || (cols > 1 && dims[1] != (hsize_t)cols))
    rc = -1;
  if (rc == 0 && n > 0
      && H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
    rc = -1;
  if (sp >= 0 && H5Sclose(sp) < 0)
    rc = -1;
  if (H5Dclose(d) < 0)
    rc = -1;
  return rc;
}

/* The length of dataset g/name (first dimension), or -1. */
static long long
ds_len(hid_t g, const char *name)
{
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  if (d < 0)
    return -1;
  hid_t sp = H5Dget_space(d);
  hsize_t dims[2] = { 0, 0 };
  long long n = -1;
  /* the rank checked before dims is filled: a damaged file's dataset of
   * rank 3 or more would write past dims */
  int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
  if (rank >= 1 && rank <= 2 && H5Sget_simple_extent_dims(sp, dims, NULL) >= 0)
    n = (long long)dims[0];
  if (sp >= 0 && H5Sclose(sp) < 0)
    n = -1;
  if (H5Dclose(d) < 0)
    n = -1;
  return n;
}

static int
read_indices(hid_t g, const char *name, size_t m, size_t n, size_t *out,
             int allow_wall)
{
  int64_t *t = malloc((m ? m : 1) * sizeof *t);
  if (!t)
    return -2;
  int rc = read_ds(g, name, H5T_NATIVE_INT64, m, 1, t);
  for (size_t k = 0; rc == 0 && k < m; k++) {
    if (t[k] == -1 && allow_wall)
      out[k] = GN_SNAPSHOT_NO_PARTICLE;
    else if (t[k] >= 0 && (uint64_t)t[k] < n)
      out[k] = (size_t)t[k];
    else
      rc = -3;
  }
  free(t);
  return rc;
}

static int
get_snapshot(h5r *r, hid_t g, gn_snapshot *s)
{
  int64_t step;
  unsigned has;
  int per[3];
  double tilt[3];
  snprintf(r->where, sizeof r->where, "snapshot_%07zu", r->next);
  if (read_attr(g, "step", H5T_NATIVE_INT64, 1, &step, 1)
      || read_attr(g, "has", H5T_NATIVE_UINT, 1, &has, 1)
      || read_attr(g, "box_lo", H5T_NATIVE_DOUBLE, 3, s->box.lo, 1)
      || read_attr(g, "box_hi", H5T_NATIVE_DOUBLE, 3, s->box.hi, 1)
      || read_attr(g, "box_tilt", H5T_NATIVE_DOUBLE, 3, tilt, 1)
      || read_attr(g, "box_periodic", H5T_NATIVE_INT, 3, per, 1))
    return -1;
  s->step = (long)step;
  s->box.xy = tilt[0];
  s->box.xz = tilt[1];
  s->box.yz = tilt[2];
  for (int k = 0; k < 3; k++)
    s->box.periodic[k] = per[k];
  if (has & GN_SNAPSHOT_HAS_TIME) {
    if (read_attr(g, "time", H5T_NATIVE_DOUBLE, 1, &s->time, 1))
      return -1;
    s->has |= GN_SNAPSHOT_HAS_TIME;
  }
  hid_t gp = H5Gopen2(g, "particles", H5P_DEFAULT);
  if (gp < 0)
    return -1;
  snprintf(r->where, sizeof r->where, "snapshot_%07zu/particles", r->next);
  int rc = 0;
  long long n = ds_len(gp, "id");
  if (n < 0)
    rc = -1;
  if (rc == 0 && gn_snapshot_reserve_particles(s, (size_t)n, has) != GN_OK)
    rc = -2;
  if (rc == 0) {
    size_t nn = (size_t)n;
    hid_t D = H5T_NATIVE_DOUBLE;
    rc |= read_ds(gp, "id", H5T_NATIVE_LONG, nn, 1, s->id);
    rc |= read_ds(gp, "x", D, nn, 3, s->x);
    rc |= read_ds(gp, "r", D, nn, 1, s->r);
    if (has & GN_SNAPSHOT_HAS_V)
      rc |= read_ds(gp, "v", D, nn, 3, s->v);
    if (has & GN_SNAPSHOT_HAS_OMEGA)
      rc |= read_ds(gp, "omega", D, nn, 3, s->omega);
    if (has & GN_SNAPSHOT_HAS_MASS)
      rc |= read_ds(gp, "mass", D, nn, 1, s->mass);
    if (has & GN_SNAPSHOT_HAS_IMAGE)
      rc |= read_ds(gp, "image", H5T_NATIVE_INT, nn, 3, s->image);
    if (has & GN_SNAPSHOT_HAS_SPECIES)
      rc |= read_ds(gp, "species", H5T_NATIVE_INT, nn, 1, s->species);
    if (rc == 0)
      s->n = nn;
  }
  if (H5Gclose(gp) < 0 && rc == 0)
    rc = -1;
  if (rc)
    return rc;
  hid_t gc = H5Gopen2(g, "contacts", H5P_DEFAULT);
  if (gc < 0)
    return -1;
  snprintf(r->where, sizeof r->where, "snapshot_%07zu/contacts", r->next);
  long long m = ds_len(gc, "i");
  if (m < 0)
    rc = -1;
  if (rc == 0 && gn_snapshot_reserve_contacts(s, (size_t)m, has) != GN_OK)
    rc = -2;
  if (rc == 0) {
    size_t mm = (size_t)m;
    hid_t D = H5T_NATIVE_DOUBLE;
    rc = read_indices(gc, "i", mm, s->n, s->i, 0);
    if (rc == 0)
      rc = read_indices(gc, "j", mm, s->n, s->j, 1);
    if (rc == 0) {
      rc |= read_ds(gc, "f", D, mm, 3, s->f);
      if (has & GN_SNAPSHOT_HAS_FT)
        rc |= read_ds(gc, "ft", D, mm, 3, s->ft);
      if (has & GN_SNAPSHOT_HAS_BRANCH)
        rc |= read_ds(gc, "branch", D, mm, 3, s->branch);
      if (has & GN_SNAPSHOT_HAS_CPOINT)
        rc |= read_ds(gc, "cpoint", D, mm, 3, s->cpoint);
      if (has & GN_SNAPSHOT_HAS_DELTA)
        rc |= read_ds(gc, "delta", D, mm, 1, s->delta);
      if (has & GN_SNAPSHOT_HAS_DELTA_T)
        rc |= read_ds(gc, "delta_t", D, mm, 1, s->delta_t);
    }
    if (rc == 0)
      s->m = mm;
  }
  if (H5Gclose(gc) < 0 && rc == 0)
    rc = -1;
  s->has = has;
  return rc;
}

static int
hdf5_next(void *st, gn_snapshot *s, gn_errctx *e)
{
  h5r *r = st;
  char name[64];
  snprintf(name, sizeof name, "snapshot_%07zu", r->next);
  quiet q;
  quiet_on(&q);
  htri_t ex = H5Lexists(r->file, name, H5P_DEFAULT);
  int rc = 0;
  if (ex > 0) {
    hid_t g = H5Gopen2(r->file, name, H5P_DEFAULT);
    if (g < 0) {
      rc = -1;
    } else {
      gn_snapshot_clear(s);
      rc = get_snapshot(r, g, s);
      if (H5Gclose(g) < 0 && rc == 0)
        rc = -1;
    }
  }
  quiet_off(&q);
  if (ex == 0)
    return GN_EOF;
  if (ex < 0)
    return gn_error_set(e, GN_EIO, r->path, 0, "HDF5 error looking up %s",
                        name);
  if (rc == -2)
    return gn_error_set(e, GN_ENOMEM, r->path, 0, "out of memory");
  if (rc == -3)
    return gn_error_set(e, GN_EFORMAT, r->path, 0,
                        "%s: a contact index is outside the particles",
                        r->where);
  if (rc)
    return gn_error_set(e, GN_EFORMAT, r->path, 0,
                        "%s: missing, misshapen or unreadable object "
                        "(granum-dump(5), HDF5 LAYOUT)",
                        r->where);
  r->next++;
  return GN_OK;
}

static void
hdf5_locate(void *st, int what, size_t k, gni_io_loc *loc)
{
  h5r *r = st;
  loc->file = r->path;
  loc->line = 0;
  /* the snapshot just read is r->next - 1 */
  size_t g = r->next ? r->next - 1 : 0;
  if (what == GNI_LOC_PARTICLE)
    snprintf(loc->object, sizeof loc->object,
             "snapshot_%07zu/particles row %zu", g, k);
  else if (what == GNI_LOC_CONTACT)
    snprintf(loc->object, sizeof loc->object, "snapshot_%07zu/contacts row %zu",
             g, k);
  else if (r->next)
    snprintf(loc->object, sizeof loc->object, "snapshot_%07zu", g);
}

static void
hdf5_rclose(void *st)
{
  h5r *r = st;
  if (!r)
    return;
  quiet q;
  quiet_on(&q);
  /* a read-only file: a failing close loses nothing, and close() has no
   * way to report (gn_io_reader_close returns void) */
  (void)H5Fclose(r->file);
  quiet_off(&q);
  free(r);
}

int
gni_io_hdf5_open(gn_io_reader *rd, const gn_io_reader_opts *o, gn_errctx *e)
{
  if (!o->path || !strcmp(o->path, "-"))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "HDF5 input needs a file name, not stdin");
  h5r *r = calloc(1, sizeof *r);
  if (!r)
    return gn_error_set(e, GN_ENOMEM, o->path, 0, "out of memory");
  snprintf(r->path, sizeof r->path, "%s", o->path);
  quiet q;
  quiet_on(&q);
  r->file = H5Fopen(o->path, H5F_ACC_RDONLY, H5P_DEFAULT);
  char fmt[32] = "";
  int32_t ver = 0;
  int bad = r->file < 0 ? 1 : 0;
  if (!bad) {
    hid_t a = H5Aopen(r->file, "granum_format", H5P_DEFAULT);
    hid_t t = a < 0 ? -1 : H5Aget_type(a);
    if (t >= 0 && H5Tget_class(t) == H5T_STRING
        && H5Tget_size(t) < sizeof fmt) {
      hid_t mt = H5Tcopy(t);
      if (mt < 0 || H5Aread(a, mt, fmt) < 0)
        fmt[0] = '\0';
      if (mt >= 0 && H5Tclose(mt) < 0)
        fmt[0] = '\0';
    }
    if (t >= 0 && H5Tclose(t) < 0)
      fmt[0] = '\0';
    if (a >= 0 && H5Aclose(a) < 0)
      fmt[0] = '\0';
    if (strcmp(fmt, "granum-dump") != 0
        || read_attr(r->file, "granum_layout", H5T_NATIVE_INT32, 1, &ver, 1)
        || ver != LAYOUT_VERSION)
      bad = 2;
    if (bad)
      (void)H5Fclose(r->file); /* failing anyway: the first error is kept */
  }
  quiet_off(&q);
  if (bad) {
    free(r);
    return bad == 1 ? gn_error_set(e, GN_EIO, o->path, 0,
                                   "cannot open as an HDF5 file")
                    : gn_error_set(e, GN_EFORMAT, o->path, 0,
                                   "not a granum HDF5 dump (granum_format "
                                   "\"granum-dump\", layout %d)",
                                   LAYOUT_VERSION);
  }
  rd->state = r;
  rd->next = hdf5_next;
  rd->close = hdf5_rclose;
  rd->locate = hdf5_locate;
  return GN_OK;
}
