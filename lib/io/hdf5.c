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

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>
#include <zlib.h>

#include "io/io_impl.h"
#include "io/hdf5_impl.h"
#include "core/outfile_impl.h"
#include "core/error_impl.h"
#include "core/util_impl.h"

#define LAYOUT_VERSION 1

/* libhdf5's error printing off for the duration of a call (h5md.c too) */
void
gni_h5_quiet_on(gni_h5_quiet *q)
{
  q->func = NULL;
  q->data = NULL;
  if (H5Eget_auto2(H5E_DEFAULT, &q->func, &q->data) < 0)
    q->func = NULL;
  (void)H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

void
gni_h5_quiet_off(const gni_h5_quiet *q)
{
  (void)H5Eset_auto2(H5E_DEFAULT, q->func, q->data);
}

/* ------------------------------------------------------------ writer */

typedef gni_h5w h5w;

int
gni_h5_write_attr(hid_t loc, const char *name, hid_t type, int rank,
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

int
gni_h5_write_string_attr(hid_t loc, const char *name, const char *val)
{
  hid_t t = H5Tcopy(H5T_C_S1);
  if (t < 0)
    return -1;
  int rc = 0;
  if (H5Tset_size(t, strlen(val) + 1) < 0
      || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0)
    rc = -1;
  if (rc == 0)
    rc = gni_h5_write_attr(loc, name, t, 0, NULL, val);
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

/* The optional datasets of granum's layout (LAYOUT_VERSION), a row each,
 * shared by the writer and the reader, in the order both take them: the
 * GN_SNAPSHOT_HAS_* bit that makes the dataset present, its name in its
 * group (particles or contacts), its columns, int32 (int arrays) or else
 * float64 (double arrays), and where its array is in gn_snapshot. */
typedef struct {
  unsigned bit;
  const char *name;
  int cols, i32;
  size_t off;
} opt_field;

#define OPT(has, name, cols)                                                   \
  {                                                                            \
    GN_SNAPSHOT_HAS_##has, #name, cols, sizeof *((gn_snapshot *)0)->name == 4, \
        offsetof(gn_snapshot, name)                                            \
  }
static const opt_field particle_opt[] = {
  OPT(V, v, 3),         OPT(OMEGA, omega, 3),     OPT(MASS, mass, 1),
  OPT(IMAGE, image, 3), OPT(SPECIES, species, 1), OPT(FORCE, force, 3),
};
static const opt_field contact_opt[] = {
  OPT(FT, ft, 3),       OPT(BRANCH, branch, 3),   OPT(CPOINT, cpoint, 3),
  OPT(DELTA, delta, 1), OPT(DELTA_T, delta_t, 1), OPT(NORMAL, normal, 3),
};
#undef OPT
#define NOPT(a) (sizeof(a) / sizeof *(a))
_Static_assert(sizeof(int) == 4, "int32 datasets are int arrays");

/* The datasets of fields[0 .. nf) that s->has names, n rows each, into
 * group g (each written even after one failed: the file is dropped). */
static int
write_opt(hid_t g, const gn_snapshot *s, const opt_field *fields, size_t nf,
          size_t n)
{
  int rc = 0;
  for (size_t k = 0; k < nf; k++) {
    const opt_field *f = &fields[k];
    const void *data = *(void *const *)((const char *)s + f->off);
    if (!(s->has & f->bit))
      continue;
    if (f->i32)
      rc |= write_ds(g, f->name, H5T_NATIVE_INT, H5T_STD_I32LE, n, f->cols,
                     data);
    else
      rc |= write_ds(g, f->name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, n, f->cols,
                     data);
  }
  return rc;
}

static int
put_particles(hid_t gp, const gn_snapshot *s)
{
  size_t n = s->n;
  hid_t D = H5T_NATIVE_DOUBLE, DF = H5T_IEEE_F64LE;
  int rc = write_ds(gp, "id", H5T_NATIVE_LONG, H5T_STD_I64LE, n, 1, s->id);
  rc |= write_ds(gp, "x", D, DF, n, 3, s->x);
  rc |= write_ds(gp, "r", D, DF, n, 1, s->r);
  return rc | write_opt(gp, s, particle_opt, NOPT(particle_opt), n);
}

static int
put_contacts(hid_t gc, const gn_snapshot *s)
{
  size_t m = s->m;
  int rc = write_index(gc, "i", s->i, m);
  if (rc == 0)
    rc = write_index(gc, "j", s->j, m);
  if (rc == 0) {
    rc |= write_ds(gc, "f", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, m, 3, s->f);
    rc |= write_opt(gc, s, contact_opt, NOPT(contact_opt), m);
  }
  return rc;
}

/* Group `name` of g, its datasets written by put.  0, -1 or -2 (out of
 * memory). */
static int
put_group(hid_t g, const char *name, const gn_snapshot *s,
          int (*put)(hid_t, const gn_snapshot *))
{
  hid_t h = H5Gcreate2(g, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (h < 0)
    return -1;
  int rc = put(h, s);
  if (H5Gclose(h) < 0)
    rc = -1;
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
  rc |= gni_h5_write_attr(g, "step", H5T_NATIVE_INT64, 0, NULL, &step);
  if (s->has & GN_SNAPSHOT_HAS_TIME)
    rc |= gni_h5_write_attr(g, "time", H5T_NATIVE_DOUBLE, 0, NULL, &s->time);
  rc |= gni_h5_write_attr(g, "has", H5T_NATIVE_UINT, 0, NULL, &has);
  rc |= gni_h5_write_attr(g, "box_lo", H5T_NATIVE_DOUBLE, 1, &three, s->box.lo);
  rc |= gni_h5_write_attr(g, "box_hi", H5T_NATIVE_DOUBLE, 1, &three, s->box.hi);
  rc |= gni_h5_write_attr(g, "box_tilt", H5T_NATIVE_DOUBLE, 1, &three, tilt);
  rc |= gni_h5_write_attr(g, "box_periodic", H5T_NATIVE_INT, 1, &three, per);
  if (rc == 0)
    rc = put_group(g, "particles", s, put_particles);
  if (rc == 0)
    rc = put_group(g, "contacts", s, put_contacts);
  if (H5Gclose(g) < 0)
    rc = -1;
  return rc;
}

static int
hdf5_put(void *st, const gn_snapshot *s, gn_errctx *e)
{
  h5w *w = st;
  int rc = gni_io_check_writable(s, w->path, e);
  if (rc != GN_OK)
    return rc;
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  rc = put_snapshot(w, s);
  gni_h5_quiet_off(&q);
  return gni_h5w_put_status(w, rc, s, e);
}

static int
hdf5_comment(void *st, const char *text, gn_errctx *e)
{
  return gni_h5w_comment(st, NULL, text, e);
}

static int
hdf5_wclose(void *st, int commit, gn_errctx *e)
{
  h5w *w = st;
  int bad = 0;
  if (commit) {
    int64_t n = (int64_t)w->count;
    gni_h5_quiet q;
    gni_h5_quiet_on(&q);
    bad = gni_h5_write_attr(w->file, "nsnapshots", H5T_NATIVE_INT64, 0, NULL,
                            &n);
    gni_h5_quiet_off(&q);
  }
  int rc = gni_h5w_close(w, bad, commit, e);
  free(w);
  return rc;
}

/* granum's layout's root attributes */
static int
hdf5_setup(hid_t file)
{
  int32_t ver = LAYOUT_VERSION;
  return gni_h5_write_string_attr(file, "granum_format", "granum-dump")
         | gni_h5_write_attr(file, "granum_layout", H5T_NATIVE_INT32, 0, NULL,
                             &ver);
}

int
gni_io_hdf5_writer(gn_io_writer *wr, const char *path, gn_errctx *e)
{
  h5w *w = calloc(1, sizeof *w);
  if (!w)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  int rc = gni_h5w_open(w, path, "HDF5", hdf5_setup, e);
  if (rc != GN_OK) {
    free(w);
    return rc;
  }
  return gni_io_writer_set(wr, w, hdf5_put, hdf5_comment, hdf5_wclose);
}

/* ------------------------------------------------ writers' common part */

int
gni_h5w_open(gni_h5w *w, const char *path, const char *what,
             int (*setup)(hid_t file), gn_errctx *e)
{
  if (!path || !strcmp(path, "-"))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "%s output needs a file name (-o FILE)", what);
  /* the shared output-file mechanism makes the empty temporary file (mode
   * 0666 less the umask); HDF5 then truncates and writes it */
  int fd = gni_outfile_open(&w->out, path, e);
  if (fd < 0)
    return e ? e->status : GN_EIO;
  close(fd);
  w->path = w->out.path;
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  w->file = H5Fcreate(gni_outfile_name(&w->out), H5F_ACC_TRUNC, H5P_DEFAULT,
                      H5P_DEFAULT);
  int bad = w->file < 0 || setup(w->file);
  if (bad && w->file >= 0)
    (void)H5Fclose(w->file); /* failing anyway; the file is removed */
  gni_h5_quiet_off(&q);
  if (bad) {
    gni_outfile_finish(&w->out, 0, NULL);
    return gn_error_set(e, GN_EIO, path, 0, "cannot create the HDF5 file");
  }
  return GN_OK;
}

int
gni_h5w_put_status(gni_h5w *w, int rc, const gn_snapshot *s, gn_errctx *e)
{
  if (rc == -2)
    return gn_error_set(e, GN_ENOMEM, w->path, 0, "out of memory");
  if (rc)
    return gn_error_set(e, GN_EIO, w->path, 0,
                        "HDF5 error writing snapshot %zu (step %ld)", w->count,
                        s->step);
  w->count++;
  return GN_OK;
}

int
gni_h5w_comment(gni_h5w *w, const char *group, const char *text, gn_errctx *e)
{
  char name[32];
  snprintf(name, sizeof name, "comment_%d", w->ncomment);
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  hid_t g = group ? H5Gopen2(w->file, group, H5P_DEFAULT) : w->file;
  int rc = g < 0 ? -1 : gni_h5_write_string_attr(g, name, text);
  if (group && g >= 0 && H5Gclose(g) < 0)
    rc = -1;
  gni_h5_quiet_off(&q);
  if (rc)
    return gn_error_set(e, GN_EIO, w->path, 0, "HDF5 error writing %s", name);
  w->ncomment++;
  return GN_OK;
}

int
gni_h5w_close(gni_h5w *w, int bad, int commit, gn_errctx *e)
{
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  if (H5Fclose(w->file) < 0)
    bad = 1;
  gni_h5_quiet_off(&q);
  int rc = GN_OK;
  if (commit && bad)
    rc = gn_error_set(e, GN_EIO, w->path, 0, "HDF5 error closing the file");
  int frc = gni_outfile_finish(&w->out, commit && rc == GN_OK, e);
  return rc == GN_OK ? frc : rc;
}

/* ------------------------------------------------------------ reader */

typedef struct {
  hid_t file;
  char path[256];
  size_t next;
  char where[64]; /* the object an error is about */
  char why[96];   /* a structure walk's message made for the case */
  int fd;         /* the same file, for the raw reads of the data */
  uint64_t fsize; /* its size in bytes */
  int64_t nsnap;  /* the root attribute nsnapshots */
  /* the structure walk's copy of the whole file when it has at most
   * WALK_IMAGE bytes (NULL: each read is a pread) */
  const unsigned char *img;
} h5r;

/* A damaged file must not reach libhdf5's fragile paths (issue 9: with
 * libhdf5 1.10.8 a corrupted file crashed granum convert, 35 ASan reports
 * inside the library, gigabytes allocated for a 44 KB file).  So every
 * object is checked before its data are touched: the attribute's class,
 * size, byte order and extent; the dataset's type (exactly the one the
 * writer writes), rank (before the dimensions are fetched), extent,
 * layout (contiguous, no filter, no external file) and its data's place
 * inside the file; and the data themselves are then read by pread() from
 * that place, never through H5Dread (the chunk, filter and conversion
 * code).  Only the metadata (object headers, group indices) still goes
 * through libhdf5. */

int
gni_h5_read_attr(hid_t loc, const char *name, hid_t memtype, H5T_class_t cls,
                 size_t minsize, size_t maxsize, size_t count, unsigned flags,
                 void *val)
{
  htri_t ex = H5Aexists(loc, name);
  if (ex < 0)
    return -1;
  if (ex == 0)
    return 1;
  hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0)
    return -1;
  int rc = 0;
  hid_t t = H5Aget_type(a);
  size_t sz = t < 0 ? 0 : H5Tget_size(t);
  if (t < 0 || H5Tget_class(t) != cls || sz < minsize || sz > maxsize
      || ((flags & GNI_H5_ATTR_LE) && H5Tget_order(t) != H5T_ORDER_LE)
      || (cls == H5T_STRING && H5Tis_variable_str(t) != 0))
    rc = -1;
  hid_t mt = rc || memtype >= 0 ? -1 : H5Tcopy(t);
  if (rc == 0 && memtype < 0 && mt < 0)
    rc = -1;
  if (t >= 0 && H5Tclose(t) < 0)
    rc = -1;
  hid_t sp = rc ? -1 : H5Aget_space(a);
  if (rc == 0) {
    H5S_class_t sc = sp < 0 ? H5S_NO_CLASS : H5Sget_simple_extent_type(sp);
    int rank = sp < 0 ? -1 : H5Sget_simple_extent_ndims(sp);
    hssize_t np = sp < 0 ? -1 : H5Sget_simple_extent_npoints(sp);
    if ((sc != H5S_SCALAR && sc != H5S_SIMPLE) || rank < 0 || rank > 1
        || ((flags & GNI_H5_ATTR_VECTOR) && rank != 1) || np != (hssize_t)count
        || H5Aread(a, memtype >= 0 ? memtype : mt, val) < 0)
      rc = -1;
  }
  if (mt >= 0 && H5Tclose(mt) < 0)
    rc = -1;
  if (sp >= 0 && H5Sclose(sp) < 0)
    rc = -1;
  if (H5Aclose(a) < 0)
    rc = -1;
  return rc;
}

/* An attribute of granum's layout: exactly the class and size the writer
 * writes, little-endian, `count` elements; required.  0 or -1. */
static int
read_attr(hid_t loc, const char *name, hid_t memtype, H5T_class_t cls,
          size_t size, size_t count, void *val)
{
  return gni_h5_read_attr(loc, name, memtype, cls, size, size, count,
                          GNI_H5_ATTR_LE, val)
             ? -1
             : 0;
}

/* bytes at `off` of the file into buf (elements of `size` bytes, stored
 * little-endian: swapped on a big-endian host).  0 or -1. */
static int
read_raw(const h5r *r, uint64_t off, size_t bytes, size_t size, void *buf)
{
  unsigned char *p = buf;
  size_t got = 0;
  while (got < bytes) {
    ssize_t k = pread(r->fd, p + got, bytes - got, (off_t)(off + got));
    if (k <= 0)
      return -1;
    got += (size_t)k;
  }
  if (!gni_host_little_endian())
    for (size_t e = 0; e + size <= bytes; e += size)
      for (size_t i = 0; i < size / 2; i++) {
        unsigned char c = p[e + i];
        p[e + i] = p[e + size - 1 - i];
        p[e + size - 1 - i] = c;
      }
  return 0;
}

/* Check dataset g/name: file type exactly `ftype`, rank 1 (cols 1) or 2
 * (n x cols), n rows (n_want, or any when n_want is NULL-like: *n is then
 * set), contiguous storage inside the file.  Then read its n * cols
 * elements of `size` bytes into buf (when buf is not NULL).
 * 0 ok, -1 an inconsistency. */
static int
check_ds(h5r *r, hid_t g, const char *name, hid_t ftype, size_t size, int cols,
         int any_n, size_t *n, void *buf)
{
  /* an error names the dataset: "snapshot_0000003/particles/x" (the
   * snapshot's reading stops at the first that fails) */
  size_t wl = strlen(r->where);
  snprintf(r->where + wl, sizeof r->where - wl, "/%s", name);
  hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
  if (d < 0)
    return -1;
  int rc = 0;
  hid_t t = H5Dget_type(d);
  if (t < 0 || H5Tequal(t, ftype) <= 0)
    rc = -1;
  if (t >= 0 && H5Tclose(t) < 0)
    rc = -1;
  hid_t sp = rc ? -1 : H5Dget_space(d);
  hsize_t dims[2] = { 0, 0 };
  if (rc == 0) {
    int want = cols > 1 ? 2 : 1;
    /* the rank before the dimensions: a damaged rank would write past
     * dims */
    if (sp < 0 || H5Sget_simple_extent_type(sp) != H5S_SIMPLE
        || H5Sget_simple_extent_ndims(sp) != want
        || H5Sget_simple_extent_dims(sp, dims, NULL) != want
        || (cols > 1 && dims[1] != (hsize_t)cols))
      rc = -1;
  }
  if (sp >= 0 && H5Sclose(sp) < 0)
    rc = -1;
  /* every size against the file's: n * cols * size bytes must fit in it */
  if (rc == 0 && dims[0] > r->fsize / ((uint64_t)cols * size))
    rc = -1;
  if (rc == 0 && !any_n && dims[0] != (hsize_t)*n)
    rc = -1;
  uint64_t bytes = rc ? 0 : (uint64_t)dims[0] * (uint64_t)cols * size;
  if (rc == 0) {
    hid_t pl = H5Dget_create_plist(d);
    if (pl < 0 || H5Pget_layout(pl) != H5D_CONTIGUOUS
        || H5Pget_nfilters(pl) != 0 || H5Pget_external_count(pl) != 0)
      rc = -1;
    if (pl >= 0 && H5Pclose(pl) < 0)
      rc = -1;
  }
  haddr_t off = HADDR_UNDEF;
  if (rc == 0 && bytes > 0) {
    off = H5Dget_offset(d);
    if (off == HADDR_UNDEF || off > r->fsize || bytes > r->fsize - off
        || H5Dget_storage_size(d) != bytes)
      rc = -1;
  }
  if (H5Dclose(d) < 0)
    rc = -1;
  if (rc == 0) {
    *n = (size_t)dims[0];
    if (buf && bytes > 0 && read_raw(r, off, (size_t)bytes, size, buf) != 0)
      rc = -1;
  }
  if (rc == 0)
    r->where[wl] = '\0';
  return rc;
}

/* A float64 dataset of n rows of cols into buf. */
static int
read_f64(h5r *r, hid_t g, const char *name, size_t n, int cols, double *buf)
{
  return check_ds(r, g, name, H5T_IEEE_F64LE, 8, cols, 0, &n, buf);
}

/* The datasets of fields[0 .. nf) that `has` names, n rows each, from
 * group g into s's arrays, up to the first that fails. */
static int
read_opt(h5r *r, hid_t g, gn_snapshot *s, unsigned has, const opt_field *fields,
         size_t nf, size_t n)
{
  int rc = 0;
  for (size_t k = 0; rc == 0 && k < nf; k++) {
    const opt_field *f = &fields[k];
    size_t nk = n;
    if (!(has & f->bit))
      continue;
    rc = check_ds(r, g, f->name, f->i32 ? H5T_STD_I32LE : H5T_IEEE_F64LE,
                  f->i32 ? 4 : 8, f->cols, 0, &nk,
                  *(void **)((char *)s + f->off));
  }
  return rc;
}

static int
read_indices(h5r *r, hid_t g, const char *name, size_t m, size_t n, size_t *out,
             int allow_wall)
{
  int64_t *t = malloc((m ? m : 1) * sizeof *t);
  if (!t)
    return -2;
  int rc = check_ds(r, g, name, H5T_STD_I64LE, 8, 1, 0, &m, t);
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

/* Group `side` of snapshot group g into *gs (< 0: it did not open) and
 * its row count into *n: the extent of its int64 dataset `first` (the ids,
 * the i), checked against the file's size before reserve(s, *n, has)
 * makes room for the rows.  0, -1 or -2 (out of memory). */
static int
open_side(h5r *r, hid_t g, const char *side, const char *first,
          int (*reserve)(gn_snapshot *, size_t, unsigned), gn_snapshot *s,
          unsigned has, hid_t *gs, size_t *n)
{
  *n = 0;
  *gs = H5Gopen2(g, side, H5P_DEFAULT);
  if (*gs < 0)
    return -1;
  snprintf(r->where, sizeof r->where, "snapshot_%07zu/%s", r->next, side);
  if (check_ds(r, *gs, first, H5T_STD_I64LE, 8, 1, 1, n, NULL))
    return -1;
  return reserve(s, *n, has) != GN_OK ? -2 : 0;
}

static int
get_snapshot(h5r *r, hid_t g, gn_snapshot *s)
{
  int64_t step;
  unsigned has;
  int per[3];
  double tilt[3];
  snprintf(r->where, sizeof r->where, "snapshot_%07zu", r->next);
  const H5T_class_t I = H5T_INTEGER, F = H5T_FLOAT;
  if (read_attr(g, "step", H5T_NATIVE_INT64, I, 8, 1, &step)
      || read_attr(g, "has", H5T_NATIVE_UINT, I, sizeof has, 1, &has)
      || read_attr(g, "box_lo", H5T_NATIVE_DOUBLE, F, 8, 3, s->box.lo)
      || read_attr(g, "box_hi", H5T_NATIVE_DOUBLE, F, 8, 3, s->box.hi)
      || read_attr(g, "box_tilt", H5T_NATIVE_DOUBLE, F, 8, 3, tilt)
      || read_attr(g, "box_periodic", H5T_NATIVE_INT, I, sizeof(int), 3, per))
    return -1;
  if (step < LONG_MIN || step > LONG_MAX)
    return -1;
  /* a bit of `has` this reader does not fill would leave its array as
   * the last snapshot or the allocator left it */
  _Static_assert(GN_SNAPSHOT_HAS_FORCE == 1u << 12, "the last bit of has");
  if (has >> 13)
    return -1;
  s->step = (long)step;
  s->box.xy = tilt[0];
  s->box.xz = tilt[1];
  s->box.yz = tilt[2];
  for (int k = 0; k < 3; k++)
    s->box.periodic[k] = per[k];
  if (has & GN_SNAPSHOT_HAS_TIME) {
    if (read_attr(g, "time", H5T_NATIVE_DOUBLE, F, 8, 1, &s->time))
      return -1;
    s->has |= GN_SNAPSHOT_HAS_TIME;
  }
  _Static_assert(sizeof(long) == 8, "int64 ids are read into long");
  hid_t gp;
  size_t nn;
  int rc = open_side(r, g, "particles", "id", gn_snapshot_reserve_particles, s,
                     has, &gp, &nn);
  if (gp < 0)
    return rc;
  if (rc == 0) {
    rc = check_ds(r, gp, "id", H5T_STD_I64LE, 8, 1, 0, &nn, s->id);
    if (rc == 0)
      rc = read_f64(r, gp, "x", nn, 3, s->x);
    if (rc == 0)
      rc = read_f64(r, gp, "r", nn, 1, s->r);
    if (rc == 0)
      rc = read_opt(r, gp, s, has, particle_opt, NOPT(particle_opt), nn);
    if (rc == 0)
      s->n = nn;
  }
  if (H5Gclose(gp) < 0 && rc == 0)
    rc = -1;
  if (rc)
    return rc;
  hid_t gc;
  size_t mm;
  rc = open_side(r, g, "contacts", "i", gn_snapshot_reserve_contacts, s, has,
                 &gc, &mm);
  if (gc < 0)
    return rc;
  if (rc == 0) {
    rc = read_indices(r, gc, "i", mm, s->n, s->i, 0);
    if (rc == 0)
      rc = read_indices(r, gc, "j", mm, s->n, s->j, 1);
    if (rc == 0) {
      rc = read_f64(r, gc, "f", mm, 3, s->f);
      if (rc == 0)
        rc = read_opt(r, gc, s, has, contact_opt, NOPT(contact_opt), mm);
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
  snprintf(r->where, sizeof r->where, "%s", name);
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  htri_t ex = H5Lexists(r->file, name, H5P_DEFAULT);
  int rc = 0, last = (int64_t)r->next >= r->nsnap;
  if (ex > 0 && !last) {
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
  gni_h5_quiet_off(&q);
  if (ex < 0)
    return gn_error_set(e, GN_EIO, r->path, 0, "HDF5 error looking up %s",
                        name);
  /* the snapshots are those the file says it has: none dropped, none
   * beyond */
  if (last && ex > 0)
    return gn_error_set(e, GN_EFORMAT, r->path, 0,
                        "%s: beyond the %lld snapshots of the root attribute "
                        "nsnapshots",
                        name, (long long)r->nsnap);
  if (last)
    return GN_EOF;
  if (ex == 0)
    return gn_error_set(e, GN_EFORMAT, r->path, 0,
                        "%s: missing (the root attribute nsnapshots says "
                        "%lld)",
                        name, (long long)r->nsnap);
  if (rc)
    return gni_h5r_status(rc, r->path, r->where, "HDF5 LAYOUT", e);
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
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  /* a read-only file: a failing close loses nothing, and close() has no
   * way to report (gn_io_reader_close returns void) */
  (void)H5Fclose(r->file);
  gni_h5_quiet_off(&q);
  if (r->fd >= 0)
    close(r->fd);
  free(r);
}

static uint32_t
le32(const unsigned char *p)
{
  return p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16
         | (uint32_t)p[3] << 24;
}

static uint64_t
le64(const unsigned char *p)
{
  uint64_t v = 0;
  for (int k = 7; k >= 0; k--)
    v = v << 8 | p[k];
  return v;
}

/* The superblock, read by hand before libhdf5 sees the file (HDF5 File
 * Format Specification, section II.A): the signature at offset 0 (granum
 * writes no user block), 8-byte offsets and lengths, base address 0, the
 * end-of-file address and the root object header inside the file.  NULL
 * when fine, else what is wrong.  Sets r->fsize. */
static const char *
superblock_check(h5r *r)
{
  struct stat sb;
  if (fstat(r->fd, &sb) != 0 || !S_ISREG(sb.st_mode))
    return "not a regular file";
  r->fsize = (uint64_t)sb.st_size;
  unsigned char b[96];
  memset(b, 0, sizeof b);
  ssize_t got = pread(r->fd, b, sizeof b, 0);
  static const unsigned char sig[8]
      = { 0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n' };
  if (got < 48 || memcmp(b, sig, 8) != 0)
    return "no HDF5 signature at the start of the file";
  unsigned ver = b[8];
  unsigned so, sl;
  uint64_t base, eof, root;
  if (ver == 0 || ver == 1) {
    so = b[13];
    sl = b[14];
    size_t at = ver == 0 ? 24 : 28; /* v1 has 4 more bytes of B-tree K */
    if ((size_t)got < at + 48)
      return "truncated superblock";
    base = le64(b + at);
    eof = le64(b + at + 16);
    root = le64(b + at + 40); /* the root symbol table entry's header */
  } else if (ver == 2 || ver == 3) {
    so = b[9];
    sl = b[10];
    base = le64(b + 12);
    eof = le64(b + 28);
    root = le64(b + 36);
  } else {
    return "unknown superblock version";
  }
  if (so != 8 || sl != 8)
    return "offsets or lengths other than 8 bytes";
  if (base != 0)
    return "a base address other than 0";
  if (eof > r->fsize)
    return "truncated (the superblock's end of file lies beyond it)";
  if (root >= r->fsize)
    return "the root group lies beyond the end of the file";
  return NULL;
}

/* The snapshots read of those the file says it has. */
static int
hdf5_progress(void *st, double *f)
{
  const h5r *r = st;
  if (r->nsnap <= 0)
    return -1;
  *f = (double)r->next / (double)r->nsnap;
  return 0;
}

/* A chunk's filter mask (HDF5 File Format Specification III.A.1, III.H,
 * III.I, IV.A.2.i) marks filters of the pipeline that were not applied to
 * it: libhdf5 1.10.8 then reads the chunk without them, and a deflated
 * chunk read as if stored plain is shorter than the chunk -- a
 * heap-buffer-overflow read in H5VM_memcpyvv under H5Dread (fuzz,
 * tests/data/fuzz/hdf5-filter-mask.h5: mask 0x6172 on the 69-byte chunk of
 * a 24 KB chunk).  No writer granum reads skips a filter (HDF5 does only
 * for an optional filter that fails), so every nonzero mask is refused. */
#define SKIPPED_FILTERS                                                        \
  "a chunk stored with filters skipped (a nonzero filter mask)"

/* The object structure of the file (superblocks 0 and 1; 2 and 3 with
 * version 2 object headers, new-style compact groups and checksums, see
 * walk_ohdr2 and structure_check), walked by hand
 * before libhdf5 opens it (libhdf5 1.10.8 leaks or worse on object headers
 * and groups whose sizes or addresses are damaged; the format: HDF5 File
 * Format Specification, sections III.A (B-tree v1), III.C (symbol table
 * nodes), III.D (local heaps), IV.A.1.a (object headers v1), IV.A.2
 * (messages)).  From the root group every object reachable through the
 * symbol tables: its object header (version 1, inside the file, every
 * message and continuation block inside it, no more messages than it
 * says), the symbol table's local heap and B-tree (signatures, versions,
 * entry counts within the node capacity of the superblock, children and
 * names inside the file and the heap, depth at most 16), and the layout
 * of datasets (contiguous or compact, the data inside the file).  Each
 * address is visited once; at most WALK_MAX objects.  NULL when fine, else
 * what is wrong, with the object in r->where. */
enum { WALK_MAX = 1 << 20, WALK_DEPTH = 16, WALK_IMAGE = 1 << 20 };

typedef struct {
  h5r *r;
  unsigned leaf_k, node_k;
  unsigned chunk_k; /* the chunk B-trees' node capacity (superblock v1, else
                       HDF5's fixed 32) */
  uint64_t *seen;
  size_t nseen, cap;
  char path[64];
  int depth; /* of the object whose header is being walked */
  int group; /* a symbol table or link info message seen in it */
  uint64_t root_btree, root_heap; /* of the root group */
  /* dense storage's fractal heap blocks and heap objects read so far, in
   * every heap of the file: at most the file's size and twice it (its
   * blocks lie apart; each object is named once in each of two indexes),
   * so that many heaps of blocks that overlap cannot make the walk read
   * the file many times over */
  uint64_t fh_bytes, fh_objbytes;
  uint64_t (*span)[2]; /* the chunks of the dataset walked: address, size */
  size_t nspan, capspan;
  struct chunkst {
    /* the object being walked (saved around a link's walk): a chunked
     * dataset's B-tree (UINT64_MAX: none) and chunk dimensions (the last
     * one the element size) */
    uint64_t ctree;
    unsigned cdims;
    uint32_t cdim[33];
    unsigned erank; /* and its extent (the dataspace message) */
    uint64_t ext[32];
    uint64_t tsize;    /* its datatype's element size (0: none, or shared) */
    uint64_t fsize;    /* its defined fill value's size (0: none) */
    uint64_t nchunks;  /* the chunks found in its index */
    uint64_t emax[32]; /* its maximum extent (the extent when not given) */
    unsigned nfilt;    /* its filter pipeline's filters (0: none), their ids */
    unsigned char filt[32]; /* in pipeline (writing) order */
    /* a version 4 layout's chunk index (HDF5 File Format Specification
     * IV.A.2.i): 0 none (version 3: ctree, a v1 B-tree), 1 single chunk,
     * 2 implicit, 3 fixed array, 4 extensible array, 5 v2 B-tree; the
     * layout's flags, its address (ctree), the filtered single chunk's
     * size, the fixed array's page bits, the extensible array's and the
     * B-tree's parameters as the layout gives them */
    unsigned itype, iflags, pagebits;
    uint64_t ssize;
    unsigned char ipar[6];
  } c;
} walker;

/* The structures' checksums compared (SUM_OK), except in the h5walk fuzz
 * harness's build (tests/fuzz/run.sh: GN_FUZZ_BUILD), which sets
 * gni_h5_walk_nosum so that its mutations reach the checks behind the
 * checksums; that harness runs the walk alone, never libhdf5. */
#ifdef GN_FUZZ_BUILD
int gni_h5_walk_nosum;
#define SUM_OK(a, b) (gni_h5_walk_nosum || (a) == (b))
#else
#define SUM_OK(a, b) ((a) == (b))
#endif

static int
rd_at(const walker *w, uint64_t off, void *buf, size_t n)
{
  if (off > w->r->fsize || n > w->r->fsize - off)
    return -1;
  if (w->r->img) {
    memcpy(buf, w->r->img + off, n);
    return 0;
  }
  return pread(w->r->fd, buf, n, (off_t)off) == (ssize_t)n ? 0 : -1;
}

/* 1 when a was visited before, 0 after adding it, -1 when full or out of
 * memory (an open-addressing set of addresses + 1, so that 0 is empty). */
static int
seen_before(walker *w, uint64_t a)
{
  if (2 * (w->nseen + 1) > w->cap) {
    size_t nc = w->cap ? 2 * w->cap : 256;
    uint64_t *p = nc <= 2 * (size_t)WALK_MAX ? calloc(nc, sizeof *p) : NULL;
    if (!p)
      return -1;
    for (size_t k = 0; k < w->cap; k++)
      if (w->seen[k]) {
        size_t h = (size_t)(w->seen[k] * 0x9e3779b97f4a7c15u) & (nc - 1);
        while (p[h])
          h = (h + 1) & (nc - 1);
        p[h] = w->seen[k];
      }
    free(w->seen);
    w->seen = p;
    w->cap = nc;
  }
  uint64_t v = a + 1;
  size_t h = (size_t)(v * 0x9e3779b97f4a7c15u) & (w->cap - 1);
  while (w->seen[h]) {
    if (w->seen[h] == v)
      return 1;
    h = (h + 1) & (w->cap - 1);
  }
  w->seen[h] = v;
  w->nseen++;
  return 0;
}

static const char *walk_object(walker *w, uint64_t addr, int depth);
static uint32_t lookup3(const unsigned char *k, size_t len);

/* Room for one more element of ELEM bytes in p (n of *cap used): p, or
 * p moved with its capacity doubled (FIRST at first) when full; NULL out
 * of memory (p kept). */
static void *
grow_one(void *p, size_t n, size_t *cap, size_t elem, size_t first)
{
  if (n < *cap)
    return p;
  size_t nc = *cap ? 2 * *cap : first;
  void *q = nc < SIZE_MAX / elem ? realloc(p, nc * elem) : NULL;
  if (q)
    *cap = nc;
  return q;
}

/* A chunk of the dataset being walked, [a, a + size) (inside the file):
 * noted, for chunks_apart.  NULL or "out of memory". */
static const char *
note_chunk(walker *w, uint64_t a, uint64_t size)
{
  void *p = grow_one(w->span, w->nspan, &w->capspan, 16, 64);
  if (!p)
    return "out of memory";
  w->span = p;
  w->span[w->nspan][0] = a;
  w->span[w->nspan++][1] = size;
  return NULL;
}

static int
span_cmp(const void *x, const void *y)
{
  uint64_t a = *(const uint64_t *)x, b = *(const uint64_t *)y;
  return a < b ? -1 : a > b;
}

/* The dataset's chunks apart from each other in the file: an index whose
 * checksums were made right again can name one chunk twice, and libhdf5
 * would read its data for both (a silently wrong number). */
static const char *
chunks_apart(walker *w)
{
  if (w->nspan < 2)
    return NULL; /* none noted yet: w->span may be NULL, and qsort's base
                    must not be (UBSan, nonnull attribute) */
  qsort(w->span, w->nspan, sizeof *w->span, span_cmp);
  for (size_t k = 1; k < w->nspan; k++)
    if (w->span[k - 1][1] > w->span[k][0] - w->span[k - 1][0])
      return "chunks that overlap in the file (a chunk named twice)";
  return NULL;
}

/* A datatype's properties (HDF5 File Format Specification IV.A.2.d) of
 * sz bytes at d: a fixed-point or floating-point type's bit offset and
 * precision within its size, a float's sign, exponent and mantissa fields
 * within the precision -- libhdf5 1.10.8 converts by these bit positions
 * as given (a bit offset of 64768 in an 8-byte integer attribute: SEGV in
 * H5T__bit_find, make fuzz).  Other classes: NULL (not read as numbers). */
static const char *
dtype_check(const unsigned char *d, uint64_t sz)
{
  unsigned cls = d[0] & 15;
  if (cls > 1)
    return NULL;
  if (sz < (cls == 0 ? 12u : 20u))
    return "a truncated datatype message";
  uint64_t bits = 8 * (uint64_t)le32(d + 4);
  unsigned off = d[8] | (unsigned)d[9] << 8,
           prec = d[10] | (unsigned)d[11] << 8;
  if (prec == 0 || off + (uint64_t)prec > bits)
    return "a numeric datatype whose bits do not fit in its size";
  if (cls == 1) {
    unsigned sign = d[2], epos = d[12], esize = d[13], mpos = d[14],
             msize = d[15], hi = off + prec;
    if (esize == 0 || msize == 0 || epos < off || epos + esize > hi
        || mpos < off || mpos + msize > hi || sign < off || sign >= hi)
      return "a floating-point datatype whose fields do not fit in its "
             "precision";
  }
  return NULL;
}

/* An attribute message (versions 1 to 3) of sz bytes at d: its name,
 * datatype and dataspace inside it, the name NUL-terminated, the dataspace
 * of rank <= 32 with its dimensions inside it, and the data (the product
 * of the dimensions times the datatype's size) inside the message --
 * libhdf5 1.10.8 copies these sizes as given (heap-buffer-overflow found
 * by make fuzz). */
static const char *
attr_check(const unsigned char *d, uint64_t sz)
{
  if (sz < 8 || d[0] < 1 || d[0] > 3)
    return "an attribute message of an unknown version or too short";
  unsigned ver = d[0];
  uint64_t nsz = d[2] | (unsigned)d[3] << 8, tsz = d[4] | (unsigned)d[5] << 8,
           ssz = d[6] | (unsigned)d[7] << 8;
  uint64_t at = ver == 3 ? 9 : 8;
#define PAD8(x) (ver == 1 ? ((x) + 7) / 8 * 8 : (x))
  uint64_t name = at, type = name + PAD8(nsz), space = type + PAD8(tsz),
           data = space + PAD8(ssz);
#undef PAD8
  if (nsz == 0 || tsz < 8 || ssz < 4 || data > sz)
    return "an attribute message whose parts do not fit in it";
  if (d[name + nsz - 1] != '\0')
    return "an attribute name that is not terminated";
  const char *why = dtype_check(d + type, tsz);
  if (why)
    return why;
  uint64_t esize = (uint64_t)d[type + 4] | (uint64_t)d[type + 5] << 8
                   | (uint64_t)d[type + 6] << 16 | (uint64_t)d[type + 7] << 24;
  unsigned sver = d[space], rank = d[space + 1];
  uint64_t dims = space + (sver == 1 ? 8 : 4);
  if (rank > 32 || dims + 8 * (uint64_t)rank > space + ssz)
    return "an attribute dataspace of a bad rank or size";
  uint64_t n = 1;
  for (unsigned k = 0; k < rank; k++) {
    uint64_t dk = le64(d + dims + 8 * k);
    if (dk != 0 && n > (sz - data) / dk)
      return "an attribute's data does not fit in its message";
    n *= dk;
  }
  if (esize != 0 && n > (sz - data) / esize)
    return "an attribute's data does not fit in its message";
  return NULL;
}

static const char *one_message(walker *w, unsigned type, unsigned mflags,
                               const unsigned char *d, uint64_t sz,
                               uint64_t *btree, uint64_t *heap,
                               uint64_t cont[][2], int *ncont);

/* A link message (version 1): its name and link inside it; a hard link's
 * object walked (under the link's name), a soft link (a path, resolved by
 * libhdf5 to an object reached otherwise or to nothing) skipped, an
 * external link (another file) refused. */
static const char *
link_message_h(walker *w, const unsigned char *d, uint64_t sz, uint32_t *hash,
               int walk)
{
  if (sz < 2 || d[0] != 1)
    return "a link message of an unknown version";
  unsigned fl = d[1], ltype = 0;
  uint64_t at = 2;
  if (fl & 0x08) {
    if (at + 1 > sz)
      return "a truncated link message";
    ltype = d[at++];
  }
  if (fl & 0x04)
    at += 8; /* creation order */
  if (fl & 0x10)
    at += 1; /* character set */
  unsigned lw = 1u << (fl & 3);
  if (at + lw > sz)
    return "a truncated link message";
  uint64_t nlen = 0;
  for (unsigned k = 0; k < lw; k++)
    nlen |= (uint64_t)d[at + k] << (8 * k);
  at += lw;
  if (nlen == 0 || nlen > sz - at)
    return "a link name that does not fit in its message";
  const unsigned char *name = d + at;
  if (hash) /* the name's hash, a dense group's name index's key */
    *hash = lookup3(name, (size_t)nlen);
  at += nlen;
  if (ltype == 1 || ltype == 64) { /* soft, external: a length and a value */
    if (at + 2 > sz || (uint64_t)(d[at] | d[at + 1] << 8) > sz - at - 2)
      return "a truncated link message";
    if (ltype == 64)
      return "an external link (another file; not walked, so refused)";
    return NULL;
  }
  if (ltype != 0)
    return "a link of an unknown type";
  if (at + 8 > sz)
    return "a truncated link message";
  if (!walk)
    return NULL;
  char keep[64];
  memcpy(keep, w->path, sizeof keep);
  size_t pl = strlen(w->path);
  int nl = nlen > 38 ? 38 : (int)nlen;
  snprintf(w->path + pl, sizeof w->path - pl, "%s%.*s", pl > 1 ? "/" : "", nl,
           (const char *)name);
  struct chunkst c0 = w->c; /* the linking object's, kept */
  const char *why = walk_object(w, le64(d + at), w->depth + 1);
  w->c = c0;
  if (!why)
    memcpy(w->path, keep, sizeof keep);
  return why;
}

static const char *
link_message(walker *w, const unsigned char *d, uint64_t sz)
{
  return link_message_h(w, d, sz, NULL, 1);
}

/* A chunked layout message (version 3, class 2): the dimensionality (the
 * dataset's rank + 1) in 2 .. 33, every chunk dimension > 0 and the chunk
 * (their product) at most 4 GiB, as the format allows; the B-tree's
 * address is walked after the header (walk_chunks). */
static const char *
chunk_layout(walker *w, const unsigned char *d, uint64_t sz)
{
  unsigned nd = sz >= 3 ? d[2] : 0;
  if (nd < 2 || nd > 33 || sz < 11 + 4 * (uint64_t)nd)
    return "a chunked layout of a bad dimensionality or size";
  uint64_t bytes = 1;
  for (unsigned k = 0; k < nd; k++) {
    const unsigned char *p = d + 11 + 4 * k;
    uint32_t c = p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16
                 | (uint32_t)p[3] << 24;
    if (c == 0 || bytes > UINT32_MAX / c)
      return "a chunk of a zero dimension or larger than 4 GiB";
    bytes *= c;
    w->c.cdim[k] = c;
  }
  w->c.cdims = nd;
  w->c.ctree = le64(d + 3);
  return NULL;
}

/* A chunked layout message of version 4 (IV.A.2.i): flags (bit 0: edge
 * chunks unfiltered, bit 1: a filtered single chunk), the dimensionality
 * (rank + 1) in 2 .. 33, the chunk dimensions in 1 to 8 bytes each (the
 * last the element size), every one > 0 and the chunk at most 4 GiB, the
 * index type and its parameters, the index's address; the index itself is
 * walked after the header (walk_index4). */
static const char *
chunk_layout4(walker *w, const unsigned char *d, uint64_t sz)
{
  if (sz < 5 || (d[2] & ~3u) || d[3] < 2 || d[3] > 33 || d[4] < 1 || d[4] > 8)
    return "a chunked layout of a bad dimensionality or size";
  unsigned nd = d[3], enc = d[4];
  uint64_t at = 5 + (uint64_t)nd * enc, bytes = 1;
  if (at + 1 > sz)
    return "a truncated layout message";
  for (unsigned k = 0; k < nd; k++) {
    uint64_t c = 0;
    for (unsigned b = 0; b < enc; b++)
      c |= (uint64_t)d[5 + k * enc + b] << (8 * b);
    if (c == 0 || c > UINT32_MAX || bytes > UINT32_MAX / c)
      return "a chunk of a zero dimension or larger than 4 GiB";
    bytes *= c;
    w->c.cdim[k] = (uint32_t)c;
  }
  unsigned it = d[at++];
  static const unsigned npar[6] = { 0, 0, 0, 1, 5, 6 };
  if (it < 1 || it > 5)
    return "a chunk index of an unknown type";
  uint64_t par = npar[it] + (it == 1 && (d[2] & 2) ? 12 : 0);
  if (at + par + 8 > sz)
    return "a truncated layout message";
  if (it == 1 && (d[2] & 2)) {
    w->c.ssize = le64(d + at);
    if (le32(d + at + 8) != 0)
      return SKIPPED_FILTERS;
  }
  if (it == 3)
    w->c.pagebits = d[at];
  if (it == 3 && (d[at] < 1 || d[at] > 32))
    return "a fixed array chunk index of bad page bits";
  memcpy(w->c.ipar, d + at, npar[it]);
  w->c.cdims = nd;
  w->c.itype = it;
  w->c.iflags = d[2];
  w->c.ctree = le64(d + at + par);
  return NULL;
}

/* A filter pipeline message (versions 1 and 2): at most 32 filters, each
 * inside the message, and only deflate (1), shuffle (2) and fletcher32 (3):
 * libhdf5 would look for any other in plugins named by the environment. */
static const char *
filters_check(walker *w, const unsigned char *d, uint64_t sz)
{
  w->c.nfilt = 0;
  if (sz < 2 || d[0] < 1 || d[0] > 2 || d[1] > 32)
    return "a filter pipeline of an unknown version or too many filters";
  uint64_t at = d[0] == 1 ? 8 : 2;
  for (unsigned f = 0; f < d[1]; f++) {
    if (at + (d[0] == 1 ? 8 : 6) > sz)
      return "a filter pipeline whose filters do not fit in it";
    unsigned id = d[at] | (unsigned)d[at + 1] << 8;
    if (id < 1 || id > 3)
      return "a filter other than deflate, shuffle or fletcher32";
    w->c.filt[w->c.nfilt++] = (unsigned char)id;
    uint64_t nlen = 0, nval;
    if (d[0] == 1) {
      nlen = d[at + 2] | (unsigned)d[at + 3] << 8;
      nval = d[at + 6] | (unsigned)d[at + 7] << 8;
      at += 8 + (nlen + 7) / 8 * 8 + 4 * nval + (nval % 2 ? 4 : 0);
    } else {
      nval = d[at + 4] | (unsigned)d[at + 5] << 8;
      at += 6 + 4 * nval;
    }
    if (at > sz)
      return "a filter pipeline whose filters do not fit in it";
  }
  /* the pipeline unfilter_check can follow without undoing it: one deflate
   * at most, and nothing but fletcher32 applied after it (its checksum
   * comes off the end of the stored bytes); h5py, H5MD writers and the
   * HDF5 tools order shuffle, deflate, fletcher32 */
  unsigned ndeflate = 0, shuffled_after = 0;
  for (unsigned f = 0; f < w->c.nfilt; f++) {
    ndeflate += w->c.filt[f] == 1;
    shuffled_after |= ndeflate && w->c.filt[f] == 2;
  }
  if (ndeflate > 1 || shuffled_after)
    return "a filter pipeline with deflate twice or shuffle after deflate";
  return NULL;
}

/* A fill value message (versions 1 to 3): a defined value inside it, its
 * size in *fsize (0 when none is defined). */
static const char *
fill_check(const unsigned char *d, uint64_t sz, uint64_t *fsize)
{
  *fsize = 0;
  if (sz < 1 || d[0] < 1 || d[0] > 3)
    return "a fill value message of an unknown version";
  uint64_t at;
  if (d[0] == 1)
    at = 4;
  else if (d[0] == 2) {
    if (sz < 4 || !d[3])
      return sz < 4 ? "a truncated fill value message" : NULL;
    at = 4;
  } else {
    if (sz < 2 || !(d[1] & 0x20))
      return sz < 2 ? "a truncated fill value message" : NULL;
    at = 2;
  }
  if (at + 4 > sz)
    return "a truncated fill value message";
  uint64_t n = d[at] | (uint64_t)d[at + 1] << 8 | (uint64_t)d[at + 2] << 16
               | (uint64_t)d[at + 3] << 24;
  if (n > sz - at - 4)
    return "a fill value that does not fit in its message";
  *fsize = n;
  return NULL;
}

/* The bytes of one chunk of the layout (the product of its dimensions, the
 * last the element size); UINT64_MAX beyond 4 GiB, no chunk's size. */
static uint64_t
chunk_bytes(const walker *w)
{
  uint64_t n = 1;
  for (unsigned k = 0; k < w->c.cdims; k++) {
    if (w->c.cdim[k] && n > UINT32_MAX / w->c.cdim[k])
      return UINT64_MAX;
    n *= w->c.cdim[k];
  }
  return n;
}

/* A filtered chunk stored in `size` bytes that cannot be the chunk:
 * deflate expands at most GNI_H5_DEFLATE_RATIO = 1032 : 1 (zlib's bound),
 * shuffle and fletcher32 not at all, so a chunk of more than 1032 (size +
 * 1) bytes is a damaged index or layout (walk_index4 bounds the chunk by
 * the whole file; this by its own stored bytes).  libhdf5 1.10.8 reads
 * such a chunk (its decompressed bytes, whatever it claims:
 * tests/data/fuzz/hdf5-chunk-inflate.h5, 400 MB in 40 bytes), so this
 * only refuses what no writer can have made. */
static int
chunk_inflates_too_far(const walker *w, uint64_t size)
{
  uint64_t cb = chunk_bytes(w);
  return size < UINT64_MAX / GNI_H5_DEFLATE_RATIO - 1
         && cb > GNI_H5_DEFLATE_RATIO * (size + 1);
}

/* The bytes the deflate stream stored in [a, a + n) of the file inflates
 * to, counted up to bound + 1 (the stream is not followed further); -1
 * when the stream is damaged or does not end within the n bytes. */
static int64_t
inflated_size(const walker *w, uint64_t a, uint64_t n, uint64_t bound)
{
  unsigned char in[16384], out[16384];
  z_stream z;
  memset(&z, 0, sizeof z);
  if (inflateInit(&z) != Z_OK)
    return -1;
  uint64_t done = 0, got = 0;
  int st = Z_OK, full = 0; /* full: the last call filled out (more may wait) */
  while (st == Z_OK && got <= bound) {
    if (z.avail_in == 0 && !full) {
      size_t k = n - done < sizeof in ? (size_t)(n - done) : sizeof in;
      if (k == 0 || rd_at(w, a + done, in, k) != 0)
        break;
      z.next_in = in;
      z.avail_in = (uInt)k;
      done += k;
    }
    z.next_out = out;
    z.avail_out = sizeof out;
    st = inflate(&z, Z_NO_FLUSH);
    got += sizeof out - z.avail_out;
    full = z.avail_out == 0;
    if (st == Z_BUF_ERROR && z.avail_in == 0)
      st = Z_OK; /* more input wanted: the next piece, or the end */
  }
  inflateEnd(&z);
  return st == Z_STREAM_END || got > bound ? (int64_t)got : -1;
}

/* A filtered chunk of `size` stored bytes at a that does not unfilter to
 * its chunk's bytes: libhdf5 1.10.8 copies the whole chunk out of what its
 * pipeline returns, whatever its length, so a deflate stream of fewer
 * bytes (tests/data/fuzz/hdf5-deflate-short.h5: 100 bytes for a 24 KB
 * chunk) or a pipeline without its deflate (hdf5-pipeline-no-deflate.h5:
 * the 69 deflated bytes read as shuffled ones) was a heap-buffer-overflow
 * read in H5VM_memcpyvv under H5Dread (fuzz).  The pipeline's sizes
 * followed backwards (filters_check allows no other): fletcher32 takes 4
 * bytes, shuffle none, deflate is inflated here and counted. */
static const char *
unfilter_check(const walker *w, uint64_t a, uint64_t size)
{
  uint64_t cb = chunk_bytes(w), n = size;
  if (cb == UINT64_MAX)
    return "a chunk of more than 4 GiB";
  unsigned f = w->c.nfilt;
  for (; f > 0 && w->c.filt[f - 1] != 1; f--)
    if (w->c.filt[f - 1] == 3) {
      if (n < 4)
        return "a filtered chunk shorter than its checksum";
      n -= 4;
    }
  if (f > 0) { /* deflate, then what was applied before it */
    uint64_t before = 0;
    for (unsigned g = 0; g + 1 < f; g++)
      before += w->c.filt[g] == 3 ? 4 : 0;
    int64_t got = inflated_size(w, a, n, cb + before);
    if (got < 0)
      return "a compressed chunk whose deflate stream is damaged";
    if ((uint64_t)got < before)
      return "a filtered chunk shorter than its checksum";
    n = (uint64_t)got - before;
  }
  return n == cb ? NULL
                 : "a filtered chunk that does not unfilter to its chunk's "
                   "size";
}

/* Every filtered chunk noted (w->span) as unfilter_check wants it. */
static const char *
chunks_unfilter(const walker *w)
{
  if (!w->c.nfilt)
    return NULL;
  for (size_t k = 0; k < w->nspan; k++) {
    const char *why = unfilter_check(w, w->span[k][0], w->span[k][1]);
    if (why)
      return why;
  }
  return NULL;
}

/* The two kinds of version 1 B-tree node the walk reads (HDF5 File Format
 * Specification III.A.1): its node type, the deepest level it accepts, and
 * the messages of the checks of btree_node, in order (the node beyond the
 * end of the file, its signature, its level, its number of entries, its
 * keys and children beyond the end of the file). */
typedef struct {
  unsigned type, max_level;
  const char *why[5];
} btree_kind;
static const btree_kind chunk_btree
    = { 1,
        16,
        { "a chunk B-tree node lies beyond the end of the file",
          "a chunk B-tree node without its signature",
          "a chunk B-tree node at the wrong level",
          "a chunk B-tree node with more entries than it can hold",
          "a chunk B-tree node runs past the end of the file" } };
static const btree_kind group_btree
    = { 0,
        8,
        { "a group's B-tree node lies beyond the end of the file",
          "a group's B-tree node without its signature",
          "a B-tree node at the wrong level",
          "a B-tree node with more entries than it can hold",
          "a B-tree node runs past the end of the file" } };

/* The version 1 B-tree node of kind bk at `node`: signature "TREE", its
 * node type, one level below level_above (any level at the root, -1), at
 * most 2 k entries; then its used keys of ks bytes and children (8 bytes)
 * and the last key into *body (malloc'ed, the caller frees it).  NULL, or
 * what is wrong (*body NULL). */
static const char *
btree_node(walker *w, uint64_t node, const btree_kind *bk, int level_above,
           unsigned k, size_t ks, unsigned *level, unsigned *used,
           unsigned char **body)
{
  *body = NULL;
  unsigned char h[24];
  if (rd_at(w, node, h, sizeof h) != 0)
    return bk->why[0];
  if (memcmp(h, "TREE", 4) != 0 || h[4] != bk->type)
    return bk->why[1];
  *level = h[5];
  *used = h[6] | (unsigned)h[7] << 8;
  if ((level_above >= 0 && (int)*level != level_above - 1)
      || *level > bk->max_level)
    return bk->why[2];
  if (*used > 2 * k)
    return bk->why[3];
  size_t n = (size_t)*used * (ks + 8) + ks;
  unsigned char *b = malloc(n);
  if (!b)
    return "out of memory";
  if (rd_at(w, node + 24, b, n) != 0) {
    free(b);
    return bk->why[4];
  }
  *body = b;
  return NULL;
}

/* A chunked dataset's B-tree (version 1, node type 1; HDF5 File Format
 * Specification III.A.1): signature, levels decreasing by one, at most
 * 2 K entries (K of the superblock), keys of chunk size, filter mask and
 * offsets; every offset a multiple of the chunk dimension (the last, the
 * element, 0) and every chunk inside the file. */
static const char *
walk_chunks(walker *w, uint64_t node, int level_above, int depth)
{
  if (depth > WALK_DEPTH)
    return "a chunk B-tree nested too deep";
  int sb = seen_before(w, node);
  if (sb)
    return sb < 0 ? "too many objects" : "a chunk B-tree node seen twice";
  size_t ks = 8 + 8 * (size_t)w->c.cdims; /* chunk size, mask, offsets */
  unsigned level, used;
  unsigned char *b;
  const char *why = btree_node(w, node, &chunk_btree, level_above, w->chunk_k,
                               ks, &level, &used, &b);
  if (why)
    return why;
  for (unsigned k = 0; !why && k < used; k++) {
    const unsigned char *key = b + k * (ks + 8);
    uint64_t child = le64(key + ks);
    uint32_t csz = key[0] | (uint32_t)key[1] << 8 | (uint32_t)key[2] << 16
                   | (uint32_t)key[3] << 24;
    for (unsigned a = 0; !why && a < w->c.cdims; a++) {
      uint64_t off = le64(key + 8 + 8 * a);
      if (a + 1 == w->c.cdims ? off != 0 : off % w->c.cdim[a] != 0)
        why = "a chunk offset that is not a multiple of the chunk";
      else if (a + 1 < w->c.cdims && (a >= w->c.erank || off >= w->c.ext[a]))
        why = "a chunk outside the dataset's extent";
    }
    /* the keys in increasing order (libhdf5 searches them) */
    if (!why && k > 0) {
      const unsigned char *prev = key - (ks + 8);
      int cmp = 0;
      for (unsigned a = 0; !cmp && a < w->c.cdims; a++) {
        uint64_t x = le64(prev + 8 + 8 * a), y = le64(key + 8 + 8 * a);
        cmp = x < y ? -1 : x > y;
      }
      if (cmp >= 0)
        why = "chunk B-tree keys out of order";
    }
    if (why)
      break;
    if (level > 0)
      why = walk_chunks(w, child, (int)level, depth + 1);
    else if (child > w->r->fsize || csz > w->r->fsize - child)
      why = "a chunk lies beyond the end of the file";
    else if (le32(key + 4) != 0)
      why = SKIPPED_FILTERS;
    else if (w->c.nfilt ? csz == 0 : csz != chunk_bytes(w))
      /* libhdf5 1.10.8 copies a whole chunk out of an unfiltered one's
       * stored bytes: 12 stored for a 16-byte chunk was a heap overflow
       * in H5VM_memcpyvv (fuzz, tests/data/fuzz/hdf5-chunk-short.h5) */
      why = w->c.nfilt ? "a filtered chunk of size 0"
                       : "an unfiltered chunk whose stored size is not "
                         "the chunk's";
    else if (w->c.nfilt && chunk_inflates_too_far(w, csz))
      why = "a filtered chunk too small for its chunk size";
    else {
      w->c.nchunks++;
      why = note_chunk(w, child, csz);
    }
  }
  free(b);
  return why;
}

/* The chunks along each axis of the dataset's extent (n_ext) and of its
 * maximum extent (n_max; 0 when unlimited), and their products (want:
 * the chunks that must be present; nmax; UINT64_MAX on overflow). */
static void
chunk_grid(const walker *w, uint64_t *n_ext, uint64_t *n_max, uint64_t *want,
           uint64_t *nmax)
{
  *want = *nmax = 1;
  for (unsigned k = 0; k < w->c.erank; k++) {
    uint64_t c = w->c.cdim[k];
    n_ext[k] = w->c.ext[k] / c + (w->c.ext[k] % c != 0);
    n_max[k] = w->c.emax[k] == UINT64_MAX
                   ? 0
                   : w->c.emax[k] / c + (w->c.emax[k] % c != 0);
    *want = n_ext[k] && *want > UINT64_MAX / n_ext[k] ? UINT64_MAX
                                                      : *want * n_ext[k];
    *nmax = n_max[k] == 0 || (*nmax > UINT64_MAX / n_max[k]) ? UINT64_MAX
                                                             : *nmax * n_max[k];
  }
}

/* The chunk grid in the order of a chunk index's linear indices (last
 * axis fastest): n[k] the chunks along axis k of the maximum extent (n[0]
 * unused: the slowest axis may be unlimited), ext[k] along the extent. */
typedef struct {
  unsigned rank;
  uint64_t n[32], ext[32];
} cgrid;

/* The elements of a fixed or extensible array (III.H, III.I: a chunk's
 * address, and filtered its size in esize - 12 bytes and a filter mask)
 * of client 0 (unfiltered: 8 bytes) or 1 (filtered: 13 to 20) as the
 * dataset is filtered or not. */
static int
element_kind_ok(const walker *w, unsigned client, unsigned esize)
{
  return client == (unsigned)(w->c.nfilt != 0)
         && (client == 0 ? esize == 8 : esize >= 13 && esize <= 20);
}

/* An array's elements e[0 .. n) (of the linear chunk indices first ..
 * first + n of grid g): each chunk inside the file, those of the extent
 * counted in w->c.nchunks. */
static const char *
chunk_elements(walker *w, const unsigned char *e, uint64_t first, uint64_t n,
               unsigned esize, const cgrid *g, uint64_t cbytes)
{
  unsigned L = esize > 8 ? esize - 12 : 0;
  for (uint64_t j = 0; j < n; j++, e += esize) {
    uint64_t idx = first + j, in = 1;
    for (unsigned k = g->rank; k-- > 1;) {
      in &= idx % g->n[k] < g->ext[k];
      idx /= g->n[k];
    }
    in &= idx < g->ext[0];
    uint64_t a = le64(e), size = L ? 0 : cbytes;
    for (unsigned b = 0; b < L; b++)
      size |= (uint64_t)e[8 + b] << (8 * b);
    if (a == UINT64_MAX)
      continue; /* not allocated: counted missing below when in the extent */
    if (L && le32(e + 8 + L) != 0)
      return SKIPPED_FILTERS;
    if (a > w->r->fsize || size > w->r->fsize - a || size == 0)
      return "a chunk lies beyond the end of the file";
    if (L && chunk_inflates_too_far(w, size))
      return "a filtered chunk too small for its chunk size";
    w->c.nchunks += in;
    if (note_chunk(w, a, size))
      return "out of memory";
  }
  return NULL;
}

/* One block of a chunk index, `what` (len bytes at a, read into a new
 * buffer): visited once, inside the file, its signature and version 0,
 * its checksum the last 4 bytes; NULL and *why set when not. */
static unsigned char *
index_block(walker *w, uint64_t a, uint64_t len, const char *sig,
            const char *what, const char **why)
{
  int sb = seen_before(w, a);
  unsigned char *b = NULL;
  const char *m = NULL;
  if (sb)
    m = sb < 0 ? NULL : "seen twice";
  else if (a > w->r->fsize || len < 10 || len > w->r->fsize - a
           || !(b = malloc((size_t)len)) || rd_at(w, a, b, (size_t)len) != 0)
    m = b || len < 10 || a > w->r->fsize || len > w->r->fsize - a
            ? "lies beyond the end of the file"
            : NULL;
  else if (memcmp(b, sig, 4) != 0 || b[4] != 0)
    m = "without its signature";
  else if (!SUM_OK(lookup3(b, (size_t)len - 4), le32(b + len - 4)))
    m = "with a wrong checksum";
  else
    return b;
  free(b);
  if (!m)
    *why = sb < 0 ? "too many objects" : "out of memory";
  else {
    snprintf(w->r->why, sizeof w->r->why, "%s %s", what, m);
    *why = w->r->why;
  }
  return NULL;
}

/* A fixed array chunk index (HDF5 File Format Specification III.H): the
 * header FAHD (version 0, the client of filtered chunks or not as the
 * dataset, element size, page bits as the layout's, as many elements as
 * the maximum extent has chunks, its checksum) and its data block FADB
 * (signature, header address, checksum; paged when it holds more than
 * 2^page bits elements: a bitmap of the pages written, each page with its
 * checksum); every block inside the file before anything is allocated for
 * it. */
static const char *
walk_fixed_array(walker *w, const cgrid *g, uint64_t nmax, uint64_t cbytes)
{
  uint64_t fs = w->r->fsize;
  const char *why = NULL;
  if (nmax == UINT64_MAX)
    return "a fixed array chunk index of a dataset without a fixed maximum "
           "extent";
  unsigned char *h
      = index_block(w, w->c.ctree, 28, "FAHD", "a fixed array header", &why);
  if (!h)
    return why;
  unsigned client = h[5], esize = h[6];
  uint64_t n = le64(h + 8), db = le64(h + 16);
  unsigned pb = h[7];
  free(h);
  if (!element_kind_ok(w, client, esize))
    return "a fixed array of another kind of element than its dataset's";
  if (pb != w->c.pagebits || n != nmax)
    return "a fixed array whose size or pages are not its dataset's";
  if (nmax > fs / esize)
    return "a fixed array larger than the file";
  if (db == UINT64_MAX)
    return NULL; /* nothing written: every chunk missing */
  uint64_t page = (uint64_t)1 << w->c.pagebits;
  uint64_t npages = nmax > page ? (nmax + page - 1) / page : 0;
  uint64_t pre = 14 + (npages + 7) / 8 + (npages ? 4 : 0);
  unsigned char *b = index_block(w, db, npages ? pre : pre + nmax * esize + 4,
                                 "FADB", "a fixed array data block", &why);
  if (!b)
    return why;
  if (b[5] != client || le64(b + 6) != w->c.ctree)
    why = "a fixed array data block of another header";
  else if (!npages)
    why = chunk_elements(w, b + 14, 0, nmax, esize, g, cbytes);
  /* the pages after the block's prefix, each its elements and a checksum */
  uint64_t at = db + pre, plen = page * esize + 4;
  unsigned char *pg = why || !npages ? NULL : malloc((size_t)plen);
  if (!why && npages && !pg)
    why = "out of memory";
  for (uint64_t k = 0; !why && k < npages; k++) {
    uint64_t m = k + 1 < npages ? page : nmax - k * page;
    uint64_t l = m * esize + 4;
    if (!(b[14 + k / 8] & (0x80u >> (k % 8))))
      continue; /* a page not written: its chunks missing */
    if (at > fs || l > fs - at || rd_at(w, at, pg, (size_t)l) != 0)
      why = "a fixed array page lies beyond the end of the file";
    else if (!SUM_OK(lookup3(pg, (size_t)l - 4), le32(pg + l - 4)))
      why = "a fixed array page with a wrong checksum";
    else
      why = chunk_elements(w, pg, k * page, m, esize, g, cbytes);
    at += plen;
  }
  free(pg);
  free(b);
  return why;
}

/* An extensible array (III.I) of a dataset of one unlimited axis: the
 * parameters of its header EAHD and the sizes they imply.  The linear
 * chunk index runs over the grid with the unlimited axis moved first
 * (libhdf5's swizzle); super block u has 2^(u/2) data blocks of
 * 2^((u+1)/2) dmin elements each, after the index block's own elements. */
typedef struct {
  unsigned client, esize, bits, iblk, dmin, smin, pagebits, aos;
  unsigned nsblks, ib_sblks; /* super blocks; those the index block holds */
  uint64_t maxset;           /* the elements ever set: the rest fill */
  const cgrid *g;
  uint64_t cbytes;
} eainfo;

/* An extensible array data block (EADB) at a of n elements from `first`:
 * its header, checksum and elements (unpaged; a paged one refused). */
static const char *
ea_dblock(walker *w, const eainfo *ea, uint64_t a, uint64_t first, uint64_t n)
{
  if (a == UINT64_MAX || first >= ea->maxset)
    return NULL; /* not allocated, or never set: fill values */
  if (n > ((uint64_t)1 << ea->pagebits))
    return "an extensible array with paged data blocks (not walked, so "
           "refused)";
  const char *why = NULL;
  uint64_t pre = 14 + ea->aos;
  if (n > w->r->fsize / ea->esize)
    return "an extensible array data block lies beyond the end of the file";
  unsigned char *b = index_block(w, a, pre + n * ea->esize + 4, "EADB",
                                 "an extensible array data block", &why);
  if (!b)
    return why;
  if (b[5] != ea->client || le64(b + 6) != w->c.ctree)
    why = "an extensible array data block of another header";
  else
    why = chunk_elements(w, b + pre, first,
                         n < ea->maxset - first ? n : ea->maxset - first,
                         ea->esize, ea->g, ea->cbytes);
  free(b);
  return why;
}

/* Super block u's data blocks: how many, their elements, the first's
 * linear index. */
static void
ea_sblock_info(const eainfo *ea, unsigned u, uint64_t *nd, uint64_t *ne,
               uint64_t *first)
{
  *nd = (uint64_t)1 << (u / 2);
  *ne = ((uint64_t)1 << ((u + 1) / 2)) * ea->dmin;
  *first = ea->iblk + (((uint64_t)1 << u) - 1) * ea->dmin;
}

/* An extensible array super block (EASB) at a, super block u. */
static const char *
ea_sblock(walker *w, const eainfo *ea, uint64_t a, unsigned u)
{
  uint64_t nd, ne, first;
  ea_sblock_info(ea, u, &nd, &ne, &first);
  if (a == UINT64_MAX || first >= ea->maxset)
    return NULL;
  if (ne > ((uint64_t)1 << ea->pagebits))
    return "an extensible array with paged data blocks (not walked, so "
           "refused)";
  if (nd > w->r->fsize / 8)
    return "an extensible array super block lies beyond the end of the file";
  const char *why = NULL;
  uint64_t pre = 14 + ea->aos;
  unsigned char *b = index_block(w, a, pre + 8 * nd + 4, "EASB",
                                 "an extensible array super block", &why);
  if (!b)
    return why;
  if (b[5] != ea->client || le64(b + 6) != w->c.ctree)
    why = "an extensible array super block of another header";
  for (uint64_t j = 0; !why && j < nd; j++)
    why = ea_dblock(w, ea, le64(b + pre + 8 * j), first + j * ne, ne);
  free(b);
  return why;
}

/* An extensible array chunk index: the header EAHD (version 0, client and
 * element size as the dataset's, the parameters the layout's, checksum),
 * its index block EAIB (elements, data block and super block addresses,
 * checksum), their super blocks EASB and data blocks EADB (each with the
 * header's address and a checksum); every block inside the file, visited
 * once, before anything is allocated for it; the elements beyond the
 * largest index ever set (fill values to libhdf5) not counted. */
static const char *
walk_earray(walker *w, const uint64_t *n_ext, const uint64_t *n_max,
            uint64_t cbytes)
{
  cgrid g;
  unsigned u = 32, nunlim = 0;
  for (unsigned k = 0; k < w->c.erank; k++)
    if (n_max[k] == 0)
      u = k, nunlim++;
  if (nunlim != 1)
    return "an extensible array chunk index of a dataset without exactly "
           "one unlimited dimension";
  g.rank = w->c.erank;
  g.n[0] = 0;
  g.ext[0] = n_ext[u];
  for (unsigned k = 0, j = 1; k < w->c.erank; k++)
    if (k != u) {
      g.n[j] = n_max[k];
      g.ext[j++] = n_ext[k];
    }
  const char *why = NULL;
  unsigned char *h = index_block(w, w->c.ctree, 72, "EAHD",
                                 "an extensible array header", &why);
  if (!h)
    return why;
  /* the layout gives max bits, index block elements, super block minimum
   * pointers, data block minimum elements, page bits; the header the
   * minima the other way round */
  const unsigned char *p = w->c.ipar;
  eainfo ea = { h[5], h[6], h[7], h[8],         h[9], h[10], h[11],
                0,    0,    0,    le64(h + 44), &g,   cbytes };
  uint64_t ib = le64(h + 60);
  free(h);
  unsigned ld = 0, ls = 0;
  while (ld < 31 && (1u << ld) < ea.dmin)
    ld++;
  while (ls < 31 && (1u << ls) < ea.smin)
    ls++;
  if (!element_kind_ok(w, ea.client, ea.esize))
    return "an extensible array of another kind of element than its "
           "dataset's";
  if (ea.bits != p[0] || ea.iblk != p[1] || ea.smin != p[2] || ea.dmin != p[3]
      || ea.pagebits != p[4])
    return "an extensible array whose parameters are not its layout's";
  if (ea.bits < 1 || ea.bits > 56 || ea.iblk < 1 || ea.dmin != (1u << ld)
      || ea.smin != (1u << ls) || ld > ea.bits || ea.pagebits > 32
      || 2 * ls > 1 + ea.bits - ld)
    return "an extensible array of parameters libhdf5 cannot use";
  ea.aos = (ea.bits + 7) / 8;
  ea.nsblks = 1 + ea.bits - ld;
  ea.ib_sblks = 2 * ls;
  if (ib == UINT64_MAX)
    return NULL; /* nothing written: every chunk missing */
  /* the index block: its elements, the data blocks of the super blocks
   * before ib_sblks, the addresses of the other super blocks */
  uint64_t ndb = 2 * ((uint64_t)ea.smin - 1), nsb = ea.nsblks - ea.ib_sblks;
  uint64_t pre = 14, len = pre + ea.iblk * ea.esize + 8 * (ndb + nsb) + 4;
  unsigned char *b = index_block(w, ib, len, "EAIB",
                                 "an extensible array index block", &why);
  if (!b)
    return why;
  if (b[5] != ea.client || le64(b + 6) != w->c.ctree)
    why = "an extensible array index block of another header";
  else
    why = chunk_elements(w, b + pre, 0,
                         ea.iblk < ea.maxset ? ea.iblk : ea.maxset, ea.esize,
                         &g, cbytes);
  const unsigned char *da = b + pre + ea.iblk * ea.esize, *sa = da + 8 * ndb;
  for (unsigned s = 0; !why && s < ea.ib_sblks; s++) {
    uint64_t nd, ne, first;
    ea_sblock_info(&ea, s, &nd, &ne, &first);
    for (uint64_t j = 0; !why && j < nd; j++, da += 8)
      why = ea_dblock(w, &ea, le64(da), first + j * ne, ne);
  }
  for (uint64_t s = 0; !why && s < nsb; s++)
    why = ea_sblock(w, &ea, le64(sa + 8 * s), ea.ib_sblks + (unsigned)s);
  free(b);
  return why;
}

/* A version 2 B-tree (III.A.2): the header's node size, record size and
 * depth, and the sizes libhdf5 derives from them (H5B2 node info): the
 * records a node of each depth holds, and the widths of an internal
 * node's child pointers (address, the child's records, below depth 1 the
 * records of its subtree).  Its records are checked by rec: chunks (record
 * types 10 and 11, n_ext and cbytes, last the previous chunk's scaled
 * offsets) or a dense group's or object's links and attributes (types 5,
 * 6, 8, 9: the objects in the fractal heap fh, lastkey the previous
 * record's hash or creation order).  what names the tree in messages. */
typedef struct fheap fheap;
typedef struct bt2info bt2info;
struct bt2info {
  unsigned type, rrec, L, depth, mnr_size, cum_size[WALK_DEPTH + 1];
  uint64_t nsize, maxn[WALK_DEPTH + 1], cum[WALK_DEPTH + 1], cbytes;
  const uint64_t *n_ext;
  uint64_t last[32]; /* the previous record's chunk (scaled offsets) */
  int have_last;
  const char *what;
  const char *(*rec)(walker *w, bt2info *bt, const unsigned char *r);
  fheap *fh;
  uint64_t lastkey;
  uint64_t *ids; /* the heap offsets of the objects of its records */
  size_t nids, capids;
};

/* "what tail" in w->r->why (the version-2 B-trees' and the fractal
 * heaps' messages: what names the structure, e.g. "a dense link name
 * index"). */
static const char *
what_why(walker *w, const char *what, const char *tail)
{
  snprintf(w->r->why, sizeof w->r->why, "%s %s", what, tail);
  return w->r->why;
}

/* The bytes an unsigned up to l takes (libhdf5's H5VM_limit_enc_size). */
static unsigned
enc_size(uint64_t l)
{
  unsigned b = 0;
  while (l >>= 1)
    b++;
  return b / 8 + 1;
}

static uint64_t
le_n(const unsigned char *p, unsigned n)
{
  uint64_t v = 0;
  for (unsigned k = 0; k < n; k++)
    v |= (uint64_t)p[k] << (8 * k);
  return v;
}

/* One chunk record: the chunk inside the file, of its stored size when
 * filtered, inside the extent, after the previous one (libhdf5 searches
 * the records by their scaled offsets). */
static const char *
bt2_record(walker *w, bt2info *bt, const unsigned char *r)
{
  uint64_t a = le64(r), size = bt->L ? le_n(r + 8, bt->L) : bt->cbytes;
  const unsigned char *sc = r + 8 + (bt->L ? bt->L + 4 : 0);
  int cmp = bt->have_last ? 0 : 1;
  for (unsigned k = 0; k < w->c.erank; k++) {
    uint64_t x = le64(sc + 8 * k);
    if (x >= bt->n_ext[k])
      return "a chunk outside the dataset's extent";
    if (!cmp)
      cmp = x > bt->last[k] ? 1 : x < bt->last[k] ? -1 : 0;
    bt->last[k] = x;
  }
  if (cmp <= 0)
    return "chunk B-tree records out of order";
  if (bt->L && le32(r + 8 + bt->L) != 0)
    return SKIPPED_FILTERS;
  bt->have_last = 1;
  if (a > w->r->fsize || size == 0 || size > w->r->fsize - a)
    return "a chunk lies beyond the end of the file";
  w->c.nchunks++;
  return note_chunk(w, a, size);
}

/* A node (BTIN at depth d > 0, BTLF at 0) of nrec records and `total` in
 * its subtree: the records and children in order, each child's counts
 * its pointer's. */
static const char *
bt2_node(walker *w, bt2info *bt, uint64_t a, unsigned d, uint64_t nrec,
         uint64_t total)
{
  if (nrec > bt->maxn[d])
    return what_why(w, bt->what, "node with more records than it can hold");
  if (a > w->r->fsize || bt->nsize > w->r->fsize - a) /* libhdf5 reads it all */
    return what_why(w, bt->what, "node lies beyond the end of the file");
  unsigned pw = d ? 8 + bt->mnr_size + (d > 1 ? bt->cum_size[d - 1] : 0) : 0;
  uint64_t len = 6 + nrec * bt->rrec + (d ? (nrec + 1) * pw : 0) + 4;
  const char *why = NULL;
  char what[64];
  snprintf(what, sizeof what, "%s node", bt->what);
  unsigned char *b = index_block(w, a, len, d ? "BTIN" : "BTLF", what, &why);
  if (!b)
    return why;
  if (b[5] != bt->type)
    why = what_why(w, bt->what, "node of another record type");
  uint64_t sum = nrec;
  const unsigned char *ptr = b + 6 + nrec * bt->rrec;
  for (uint64_t k = 0; !why && k <= nrec; k++) {
    if (d) {
      const unsigned char *p = ptr + k * pw;
      uint64_t cn = le_n(p + 8, bt->mnr_size);
      uint64_t ct
          = d > 1 ? le_n(p + 8 + bt->mnr_size, bt->cum_size[d - 1]) : cn;
      if (ct > total - (sum < total ? sum : total) || ct < cn)
        why = what_why(w, bt->what, "node whose counts do not add up");
      else {
        sum += ct;
        why = bt2_node(w, bt, le64(p), d - 1, cn, ct);
      }
    }
    if (!why && k < nrec)
      why = bt->rec(w, bt, b + 6 + k * bt->rrec);
  }
  if (!why && sum != total)
    why = what_why(w, bt->what, "node whose counts do not add up");
  free(b);
  return why;
}

/* A version 2 B-tree's header BTHD at a (version 0, checksum): its record
 * type, node size, record size, depth into bt, its root, the root's
 * records and the tree's; *par: its node size, split and merge
 * percentages are those of p (6 bytes, a layout's; NULL: not compared). */
static const char *
bt2_header(walker *w, uint64_t a, bt2info *bt, const unsigned char *p, int *par,
           uint64_t *root, uint64_t *rootn, uint64_t *total)
{
  const char *why = NULL;
  char what[64];
  snprintf(what, sizeof what, "%s header", bt->what);
  unsigned char *h = index_block(w, a, 38, "BTHD", what, &why);
  if (!h)
    return why;
  bt->type = h[5];
  bt->nsize = le32(h + 6);
  bt->rrec = h[10] | (unsigned)h[11] << 8;
  bt->depth = h[12] | (unsigned)h[13] << 8;
  *par = !p || (memcmp(h + 6, p, 4) == 0 && h[14] == p[4] && h[15] == p[5]);
  *root = le64(h + 16);
  *rootn = h[24] | (unsigned)h[25] << 8;
  *total = le64(h + 26);
  free(h);
  return NULL;
}

/* From the header's fields: the node info, then from the root every node
 * inside the file, visited once, with its checksum, and every record. */
static const char *
bt2_walk(walker *w, bt2info *bt, uint64_t root, uint64_t rootn, uint64_t total)
{
  if (bt->depth > WALK_DEPTH)
    return what_why(w, bt->what, "nested too deep");
  if (bt->rrec == 0 || bt->nsize > w->r->fsize
      || total > w->r->fsize / bt->rrec)
    return what_why(w, bt->what, "larger than the file");
  /* the node info (H5B2__hdr_init): 10 bytes of signature, version, type
   * and checksum in every node */
  bt->maxn[0] = bt->nsize > 10 ? (bt->nsize - 10) / bt->rrec : 0;
  bt->cum[0] = bt->maxn[0];
  bt->mnr_size = enc_size(bt->maxn[0]);
  for (unsigned d = 1; d <= bt->depth; d++) {
    uint64_t pw = 8 + bt->mnr_size + (d > 1 ? bt->cum_size[d - 1] : 0);
    bt->maxn[d]
        = bt->nsize > 10 + pw ? (bt->nsize - 10 - pw) / (bt->rrec + pw) : 0;
    bt->cum[d] = bt->cum[d - 1] > UINT64_MAX / (bt->maxn[d] + 2)
                     ? UINT64_MAX
                     : (bt->maxn[d] + 1) * bt->cum[d - 1] + bt->maxn[d];
    bt->cum_size[d] = enc_size(bt->cum[d]);
    if (bt->cum_size[d] > 8)
      bt->cum_size[d] = 8;
  }
  for (unsigned d = 0; d <= bt->depth; d++)
    if (bt->maxn[d] == 0)
      return what_why(w, bt->what, "whose nodes cannot hold a record");
  if (root == UINT64_MAX)
    return total ? what_why(w, bt->what, "without a root and with records")
                 : NULL;
  if (bt->depth == 0 && rootn != total)
    return what_why(w, bt->what, "node whose counts do not add up");
  return bt2_node(w, bt, root, bt->depth, rootn, total);
}

/* A version 2 B-tree chunk index: the header (record type 10 unfiltered
 * or 11 filtered as the dataset, node size, split and merge percentages
 * the layout's, the record size of the dataset's rank, depth at most 16,
 * as many records as the file could hold), then every node and every
 * record a chunk of the extent inside the file, in increasing order. */
static const char *
walk_bt2(walker *w, const uint64_t *n_ext, uint64_t cbytes)
{
  bt2info bt;
  memset(&bt, 0, sizeof bt);
  bt.what = "a chunk B-tree";
  bt.rec = bt2_record;
  bt.cbytes = cbytes;
  bt.n_ext = n_ext;
  int par;
  uint64_t root, rootn, total;
  const char *why
      = bt2_header(w, w->c.ctree, &bt, w->c.ipar, &par, &root, &rootn, &total);
  if (why)
    return why;
  uint64_t base = 8 + 8 * (uint64_t)w->c.erank;
  bt.L = bt.rrec > base + 4 ? (unsigned)(bt.rrec - base - 4) : 0;
  if (bt.type != (w->c.nfilt ? 11u : 10u)
      || bt.rrec != (w->c.nfilt ? base + 4 + bt.L : base)
      || (w->c.nfilt && (bt.L < 1 || bt.L > 8)))
    return "a chunk B-tree of another kind of record than its dataset's";
  if (!par)
    return "a chunk B-tree whose parameters are not its layout's";
  return bt2_walk(w, &bt, root, rootn, total);
}

/* A fractal heap (HDF5 File Format Specification III.G) of a group's
 * links or an object's attributes (dense storage): its header FRHP, and
 * its blocks, walked from the root before any object is read: the
 * doubling table of `width` blocks a row, row 0 and 1 of the starting
 * size, each next row twice the last, direct blocks up to the maximum
 * direct size, rows beyond that indirect blocks of fewer rows.  Every
 * direct block (FHDB: signature, version 0, the header's address, its
 * offset in the heap, its checksum when the header says so) noted in
 * blk (heap offset, file address, size; in increasing offset), so that a
 * heap id's object is found inside one of them. */
enum { FH_MAXROWS = 64 };
struct fheap {
  uint64_t addr, start, maxdirect, nobj, maxman;
  unsigned idlen, offbytes, lenbytes, width, lgwidth, lgstart, drows, sum;
  unsigned maxbits;
  uint64_t (*blk)[3];
  size_t nblk, capblk;
  const char *what;
};

/* log2 of v when a power of two, else -1. */
static int
lg2(uint64_t v)
{
  if (v == 0 || (v & (v - 1)))
    return -1;
  int k = 0;
  while (v >>= 1)
    k++;
  return k;
}

/* Row r's block size (the starting size in rows 0 and 1). */
static uint64_t
fh_rowsize(const fheap *fh, unsigned r)
{
  return r < 2 ? fh->start : fh->start << (r - 1);
}

/* Reads len bytes of the heap's blocks at a, counted against the file's
 * size; NULL and *why when outside the file or beyond that count. */
static unsigned char *
fh_read(walker *w, fheap *fh, uint64_t a, uint64_t len, const char *what,
        const char **why)
{
  unsigned char *b = NULL;
  if (len > w->r->fsize - w->fh_bytes) {
    snprintf(w->r->why, sizeof w->r->why,
             "%s %s: the heaps' blocks add up to more than the file", fh->what,
             what);
    *why = w->r->why;
    return NULL;
  }
  if (a > w->r->fsize || len > w->r->fsize - a) {
    snprintf(w->r->why, sizeof w->r->why,
             "%s %s lies beyond the end of the file", fh->what, what);
    *why = w->r->why;
    return NULL;
  }
  int sb = seen_before(w, a);
  if (sb) {
    if (sb < 0)
      *why = "too many objects";
    else {
      snprintf(w->r->why, sizeof w->r->why, "%s %s seen twice", fh->what, what);
      *why = w->r->why;
    }
    return NULL;
  }
  if (!(b = malloc(len ? (size_t)len : 1))) {
    *why = "out of memory";
    return NULL;
  }
  if (rd_at(w, a, b, (size_t)len) != 0) {
    free(b);
    snprintf(w->r->why, sizeof w->r->why,
             "%s %s lies beyond the end of the file", fh->what, what);
    *why = w->r->why;
    return NULL;
  }
  w->fh_bytes += len;
  return b;
}

/* The heap's block header common to both kinds: signature, version 0,
 * the heap header's address, the block's offset in the heap (offbytes). */
static const char *
fh_block_head(walker *w, const fheap *fh, const unsigned char *b,
              const char *sig, uint64_t off, const char *what)
{
  if (memcmp(b, sig, 4) != 0 || b[4] != 0) {
    snprintf(w->r->why, sizeof w->r->why, "%s %s without its signature",
             fh->what, what);
    return w->r->why;
  }
  if (le64(b + 5) != fh->addr || le_n(b + 13, fh->offbytes) != off) {
    snprintf(w->r->why, sizeof w->r->why, "%s %s of another heap or offset",
             fh->what, what);
    return w->r->why;
  }
  return NULL;
}

static const char *
fh_direct(walker *w, fheap *fh, uint64_t a, uint64_t off, uint64_t size)
{
  const char *why = NULL;
  uint64_t pre = 13 + fh->offbytes + (fh->sum ? 4 : 0);
  if (size < pre)
    return what_why(w, fh->what, "direct block smaller than its header");
  unsigned char *b = fh_read(w, fh, a, size, "direct block", &why);
  if (!b)
    return why;
  why = fh_block_head(w, fh, b, "FHDB", off, "direct block");
  if (!why && fh->sum) {
    /* the checksum of the whole block with its own field as zeros */
    unsigned char *ck = b + 13 + fh->offbytes;
    uint32_t want = le32(ck);
    memset(ck, 0, 4);
    if (!SUM_OK(lookup3(b, (size_t)size), want))
      why = what_why(w, fh->what, "direct block with a wrong checksum");
  }
  free(b);
  if (why)
    return why;
  void *p = grow_one(fh->blk, fh->nblk, &fh->capblk, 24, 16);
  if (!p)
    return "out of memory";
  fh->blk = p;
  fh->blk[fh->nblk][0] = off;
  fh->blk[fh->nblk][1] = a;
  fh->blk[fh->nblk++][2] = size;
  return NULL;
}

/* An indirect block (FHIB) of nrows rows at a, heap offset off: its
 * header, checksum, and each child: direct blocks in the rows below the
 * maximum direct size, indirect blocks of fewer rows beyond it. */
static const char *
fh_indirect(walker *w, fheap *fh, uint64_t a, uint64_t off, unsigned nrows,
            int depth)
{
  if (depth > WALK_DEPTH)
    return what_why(w, fh->what, "nested too deep");
  const char *why = NULL;
  uint64_t pre = 13 + fh->offbytes;
  uint64_t len = pre + 8 * (uint64_t)nrows * fh->width + 4;
  unsigned char *b = fh_read(w, fh, a, len, "indirect block", &why);
  if (!b)
    return why;
  why = fh_block_head(w, fh, b, "FHIB", off, "indirect block");
  if (!why && !SUM_OK(lookup3(b, (size_t)len - 4), le32(b + len - 4)))
    why = what_why(w, fh->what, "indirect block with a wrong checksum");
  const unsigned char *e = b + pre;
  for (unsigned r = 0; !why && r < nrows; r++) {
    uint64_t rs = fh_rowsize(fh, r);
    for (unsigned c = 0; !why && c < fh->width; c++, e += 8, off += rs) {
      uint64_t ca = le64(e);
      if (ca == UINT64_MAX)
        continue; /* not allocated */
      if (r < fh->drows)
        why = fh_direct(w, fh, ca, off, rs);
      else if (r <= fh->lgwidth) /* spans less than a row 0 */
        why = what_why(w, fh->what, "indirect block where none can be");
      else /* a block of rs bytes of heap: rows r - log2(width) */
        why = fh_indirect(w, fh, ca, off, r - fh->lgwidth, depth + 1);
    }
  }
  free(b);
  return why;
}

/* The header at a and every block of the heap; fh->what names it. */
static const char *
fh_open(walker *w, fheap *fh, uint64_t a)
{
  const char *why = NULL;
  char what[64];
  snprintf(what, sizeof what, "%s header", fh->what);
  unsigned char *h = index_block(w, a, 146, "FRHP", what, &why);
  if (!h)
    return why;
  fh->addr = a;
  fh->idlen = h[5] | (unsigned)h[6] << 8;
  unsigned filt = h[7] | (unsigned)h[8] << 8, flags = h[9];
  fh->maxman = le32(h + 10);
  fh->nobj = le64(h + 70);
  uint64_t nhuge = le64(h + 86), ntiny = le64(h + 102);
  fh->width = h[110] | (unsigned)h[111] << 8;
  fh->start = le64(h + 112);
  fh->maxdirect = le64(h + 120);
  fh->maxbits = h[128] | (unsigned)h[129] << 8;
  uint64_t root = le64(h + 132);
  unsigned rows = h[140] | (unsigned)h[141] << 8;
  free(h);
  fh->sum = (flags & 2) != 0;
  int lw = lg2(fh->width), ls = lg2(fh->start), ld = lg2(fh->maxdirect);
  if (filt != 0)
    return what_why(w, fh->what, "with filters (not walked, so refused)");
  if (nhuge || ntiny)
    return what_why(w, fh->what,
                    "with huge or tiny objects (not walked, so refused)");
  if (lw < 0 || lw > 16 || ls < 0 || ld < ls || fh->maxbits > 63
      || fh->maxbits < (unsigned)ld || (unsigned)(lw + ls) > fh->maxbits)
    return what_why(w, fh->what, "whose doubling table libhdf5 cannot use");
  fh->lgwidth = (unsigned)lw;
  fh->lgstart = (unsigned)ls;
  fh->drows = (unsigned)(ld - ls) + 2;
  fh->offbytes = (fh->maxbits + 7) / 8;
  unsigned dl = ((unsigned)ld + 7) / 8, ml = enc_size(fh->maxman);
  fh->lenbytes = dl < ml ? dl : ml;
  if (fh->idlen < 1 + fh->offbytes + fh->lenbytes || fh->idlen > 64)
    return what_why(w, fh->what,
                    "whose heap ids cannot hold an offset and a length");
  /* the rows the heap's offsets allow: an indirect block of n rows spans
   * width x start x 2^(n-1) bytes, at most 2^maxbits */
  unsigned maxrows = fh->maxbits - (unsigned)(lw + ls) + 1;
  if (rows > maxrows || rows > FH_MAXROWS)
    return what_why(w, fh->what,
                    "root block of more rows than its offsets allow");
  if (root == UINT64_MAX)
    return fh->nobj
               ? what_why(w, fh->what, "without a root block and with objects")
               : NULL;
  return rows == 0 ? fh_direct(w, fh, root, 0, fh->start)
                   : fh_indirect(w, fh, root, 0, rows, 0);
}

/* The object of the heap id at id: a managed object (type 0; huge and
 * tiny ones refused by fh_open), inside one direct block after its
 * header, read into a new buffer (*len bytes), counted in w->fh_objbytes
 * (at most the file's size); NULL and *why when not. */
static unsigned char *
fh_object(walker *w, bt2info *bt, const unsigned char *id, uint64_t *len,
          const char **why)
{
  fheap *fh = bt->fh;
  *why = NULL;
  if (id[0] != 0) {
    *why = what_why(w, fh->what, "id of an unknown version or type");
    return NULL;
  }
  uint64_t off = le_n(id + 1, fh->offbytes);
  uint64_t n = le_n(id + 1 + fh->offbytes, fh->lenbytes);
  size_t lo = 0, hi = fh->nblk;
  while (hi - lo > 1) { /* the last block starting at or before off */
    size_t mid = lo + (hi - lo) / 2;
    if (fh->blk[mid][0] <= off)
      lo = mid;
    else
      hi = mid;
  }
  uint64_t pre = 13 + fh->offbytes + (fh->sum ? 4 : 0);
  uint64_t in = fh->nblk ? off - fh->blk[lo][0] : 0; /* into its block */
  if (fh->nblk == 0 || fh->blk[lo][0] > off || in < pre || in >= fh->blk[lo][2]
      || n == 0 || n > fh->maxman || n > fh->blk[lo][2] - in) {
    *why = what_why(w, fh->what, "object outside its blocks");
    return NULL;
  }
  if (n > 2 * w->r->fsize - w->fh_objbytes) {
    *why = what_why(w, fh->what,
                    "whose objects read add up to more than twice the file");
    return NULL;
  }
  w->fh_objbytes += n;
  void *ids = grow_one(bt->ids, bt->nids, &bt->capids, 8, 64);
  if (!ids) {
    *why = "out of memory";
    return NULL;
  }
  bt->ids = ids;
  bt->ids[bt->nids++] = off;
  unsigned char *b = malloc((size_t)n);
  if (!b || rd_at(w, fh->blk[lo][1] + in, b, (size_t)n)) {
    free(b);
    *why = b ? what_why(w, fh->what, "object outside its blocks")
             : "out of memory";
    return NULL;
  }
  *len = n;
  return b;
}

/* The name hash of a record (4 bytes at h) in non-decreasing order. */
static const char *
bt2_hash_order(walker *w, bt2info *bt, const unsigned char *h)
{
  uint64_t v = le32(h);
  if (bt->have_last && v < bt->lastkey)
    return what_why(w, bt->what, "records out of order");
  bt->have_last = 1;
  bt->lastkey = v;
  return NULL;
}

/* A creation order (8 or 4 bytes) in increasing order. */
static const char *
bt2_corder(walker *w, bt2info *bt, uint64_t v)
{
  if (bt->have_last && v <= bt->lastkey)
    return what_why(w, bt->what, "records out of order");
  bt->have_last = 1;
  bt->lastkey = v;
  return NULL;
}

/* A link name record (type 5: the name's hash, the heap id): the link
 * message in the heap (and its object walked), its name's hash the
 * record's. */
static const char *
rec_link_name(walker *w, bt2info *bt, const unsigned char *r)
{
  const char *why = bt2_hash_order(w, bt, r);
  uint64_t n;
  unsigned char *m = why ? NULL : fh_object(w, bt, r + 4, &n, &why);
  if (!m)
    return why;
  uint32_t hash = 0;
  why = link_message_h(w, m, n, &hash, 1);
  free(m);
  if (!why && hash != le32(r))
    why = what_why(w, bt->what, "record whose hash is not its link name's");
  return why;
}

/* A link creation order record (type 6: the order, the heap id): a link
 * message in the heap (its object walked through the name index). */
static const char *
rec_link_corder(walker *w, bt2info *bt, const unsigned char *r)
{
  const char *why = bt2_corder(w, bt, le64(r));
  uint64_t n;
  unsigned char *m = why ? NULL : fh_object(w, bt, r + 8, &n, &why);
  if (!m)
    return why;
  why = link_message_h(w, m, n, NULL, 0);
  free(m);
  return why;
}

/* An attribute name record (type 8: heap id, message flags, creation
 * order, the name's hash): an attribute message in the heap, not shared,
 * its name's hash the record's. */
static const char *
rec_attr_name(walker *w, bt2info *bt, const unsigned char *r)
{
  const char *why = bt2_hash_order(w, bt, r + 13);
  if (!why && (r[8] & 0x02))
    why = "a shared object header message (not walked)";
  uint64_t n;
  unsigned char *m = why ? NULL : fh_object(w, bt, r, &n, &why);
  if (!m)
    return why;
  why = attr_check(m, n);
  if (!why) { /* the name: after 8 bytes (versions 1, 2) or 9 (3) */
    uint64_t at = m[0] == 3 ? 9 : 8, nsz = m[2] | (unsigned)m[3] << 8;
    if (lookup3(m + at, (size_t)nsz - 1) != le32(r + 13))
      why = what_why(w, bt->what,
                     "record whose hash is not its attribute name's");
  }
  free(m);
  return why;
}

/* An attribute creation order record (type 9: heap id, message flags,
 * creation order): an attribute message in the heap. */
static const char *
rec_attr_corder(walker *w, bt2info *bt, const unsigned char *r)
{
  const char *why = bt2_corder(w, bt, le32(r + 9));
  if (!why && (r[8] & 0x02))
    why = "a shared object header message (not walked)";
  uint64_t n;
  unsigned char *m = why ? NULL : fh_object(w, bt, r, &n, &why);
  if (!m)
    return why;
  why = attr_check(m, n);
  free(m);
  return why;
}

/* Dense storage (IV.A.2.c link info, IV.A.2.v attribute info): the
 * fractal heap at heap, the name index B-tree at name (record type 5 for
 * links, 8 for attributes) and, when indexed, the creation order B-tree
 * at corder (6, 9; UINT64_MAX: none), each with exactly the heap's
 * objects; every object checked (links: their objects walked). */
static const char *
walk_dense(walker *w, int links, uint64_t heap, uint64_t name, uint64_t corder)
{
  fheap fh;
  memset(&fh, 0, sizeof fh);
  fh.what = links ? "a dense group's heap" : "a dense attribute heap";
  const char *why = fh_open(w, &fh, heap);
  for (int k = 0; !why && k < 2; k++) {
    uint64_t a = k ? corder : name;
    if (k && a == UINT64_MAX)
      break;
    bt2info bt;
    memset(&bt, 0, sizeof bt);
    bt.fh = &fh;
    bt.what = links
                  ? (k ? "a link creation order B-tree" : "a link name B-tree")
                  : (k ? "an attribute creation order B-tree"
                       : "an attribute name B-tree");
    bt.rec = links ? (k ? rec_link_corder : rec_link_name)
                   : (k ? rec_attr_corder : rec_attr_name);
    unsigned want_type = links ? 5u + (unsigned)k : 8u + (unsigned)k;
    uint64_t want_rec
        = links ? (k ? 8 : 4) + (uint64_t)fh.idlen : (k ? 13u : 17u);
    int par;
    uint64_t root, rootn, total;
    why = bt2_header(w, a, &bt, NULL, &par, &root, &rootn, &total);
    if (why)
      break;
    if (bt.type != want_type || bt.rrec != want_rec
        || (!links && fh.idlen != 8))
      why = what_why(w, bt.what, "of another kind of record");
    else if (total != fh.nobj)
      why = what_why(w, bt.what, "of another number of records than its heap");
    else
      why = bt2_walk(w, &bt, root, rootn, total);
    /* each object named once: a record repeated in place of another
     * would hide a link or attribute from libhdf5's lookups */
    if (!why && bt.nids > 1) {
      qsort(bt.ids, bt.nids, sizeof *bt.ids, span_cmp);
      for (size_t j = 1; !why && j < bt.nids; j++)
        if (bt.ids[j] == bt.ids[j - 1])
          why = what_why(w, bt.what, "of records naming one heap object twice");
    }
    free(bt.ids);
  }
  free(fh.blk);
  return why;
}

/* A version 4 layout's chunk index after the object header: the chunk
 * (dimensions x element size) at most what the file could hold deflated,
 * then by index type: a single chunk (the extent within it, the chunk
 * inside the file, of its stored size when filtered), implicit (unfiltered
 * chunks side by side from the address, as many as the maximum extent
 * has, inside the file), a fixed array, an extensible array, a version
 * 2 B-tree.  Counts the chunks of the extent
 * present in w->c.nchunks; `want` is their number. */
static const char *
walk_index4(walker *w, uint64_t want)
{
  uint64_t n_ext[32], n_max[32], want2, nmax, fs = w->r->fsize;
  chunk_grid(w, n_ext, n_max, &want2, &nmax);
  uint64_t cbytes = 1;
  for (unsigned k = 0; k < w->c.cdims; k++)
    cbytes *= w->c.cdim[k]; /* at most 4 GiB: chunk_layout4 */
  if (cbytes / GNI_H5_DEFLATE_RATIO > fs)
    return "a chunk larger than the file could hold compressed";
  uint64_t a = w->c.ctree;
  if (want == 0)
    return NULL; /* nothing to read */
  if (w->c.itype == 1) {
    uint64_t size = (w->c.iflags & 2) ? w->c.ssize : cbytes;
    if (!(w->c.iflags & 2) != !w->c.nfilt)
      return "a single chunk filtered or not unlike its dataset";
    if (want != 1)
      return "a single-chunk index of a dataset of several chunks";
    if (a == UINT64_MAX)
      return NULL;
    if (a > fs || size == 0 || size > fs - a)
      return "a chunk lies beyond the end of the file";
    if ((w->c.iflags & 2) && chunk_inflates_too_far(w, size))
      return "a filtered chunk too small for its chunk size";
    w->c.nchunks = 1;
    return note_chunk(w, a, size);
  }
  if (w->c.itype == 2) {
    if (w->c.nfilt)
      return "an implicit chunk index of a filtered dataset";
    if (nmax == UINT64_MAX)
      return "an implicit chunk index of a dataset without a fixed maximum "
             "extent";
    if (a == UINT64_MAX)
      return NULL;
    if (a > fs || nmax > (fs - a) / cbytes)
      return "a dataset's chunks lie beyond the end of the file";
    w->c.nchunks = want;
    return NULL;
  }
  if (w->c.itype == 4)
    return walk_earray(w, n_ext, n_max, cbytes);
  if (w->c.itype == 5)
    return walk_bt2(w, n_ext, cbytes);
  cgrid g;
  g.rank = w->c.erank;
  for (unsigned k = 0; k < w->c.erank; k++) {
    g.n[k] = n_max[k];
    g.ext[k] = n_ext[k];
  }
  return walk_fixed_array(w, &g, nmax, cbytes);
}

/* The messages of one block [at, at + len) of an object header. */
static const char *
walk_messages(walker *w, uint64_t at, uint64_t len, unsigned *nmsg,
              uint64_t *btree, uint64_t *heap, uint64_t cont[][2], int *ncont)
{
  /* the block inside the file before anything is allocated for it */
  if (at > w->r->fsize || len > w->r->fsize - at)
    return "an object header block lies beyond the end of the file";
  unsigned char *b = malloc(len ? len : 1);
  if (!b)
    return "out of memory";
  if (rd_at(w, at, b, len) != 0) {
    free(b);
    return "an object header block lies beyond the end of the file";
  }
  const char *why = NULL;
  uint64_t m = 0;
  while (!why && m + 8 <= len) {
    unsigned type = b[m] | (unsigned)b[m + 1] << 8;
    uint64_t sz = b[m + 2] | (unsigned)b[m + 3] << 8;
    const unsigned char *d = b + m + 8;
    if (sz > len - m - 8) {
      why = "a message runs past the end of its object header";
      break;
    }
    if (*nmsg == 0) {
      why = "more messages than the object header says";
      break;
    }
    (*nmsg)--;
    why = one_message(w, type, b[m + 4], d, sz, btree, heap, cont, ncont);
    m += 8 + sz;
  }
  free(b);
  return why;
}

/* The checks of one message (type, its flags, its sz bytes at d) of an
 * object header of either version; a link message's object is walked at
 * once, a continuation and a symbol table message noted for the caller. */
static const char *
one_message(walker *w, unsigned type, unsigned mflags, const unsigned char *d,
            uint64_t sz, uint64_t *btree, uint64_t *heap, uint64_t cont[][2],
            int *ncont)
{
  const char *why = NULL;
  /* a shared message's data is a reference, not the message (granum and
   * h5py write none shared): not walked, so refused */
  if (mflags & 0x02)
    return "a shared object header message (not walked)";
  if (type > 0x0018) /* libhdf5 skips unknown ones: a filter, a layout or a
                        continuation would be lost unseen */
    return "an object header message of an unknown type";
  /* datatype (not a shared one, a reference): version 1 to 3, a known
   * class, a size; dataspace: v1 8 bytes before the sizes, v2 4 */
  if (type == 0x0003 && !(mflags & 0x02)) {
    if (sz < 8 || (d[0] >> 4) < 1 || (d[0] >> 4) > 3 || (d[0] & 15) > 10)
      why = "a datatype of an unknown version or class";
    else if ((w->c.tsize = le32(d + 4)) == 0)
      why = "a datatype of size 0";
    else
      why = dtype_check(d, sz);
  } else if (type == 0x0001) {
    uint64_t hdr = sz >= 1 && d[0] == 1 ? 8 : 4;
    if (sz < hdr || d[0] < 1 || d[0] > 2 || d[1] > 32
        || (uint64_t)d[1] * 8 > sz - hdr)
      why = "a dataspace message of a bad rank or size";
    else if ((d[2] & 1) && (uint64_t)d[1] * 16 > sz - hdr)
      why = "a dataspace message of a bad rank or size";
    else { /* its extent (and maximum), for the chunks' offsets */
      w->c.erank = d[1];
      for (unsigned k = 0; k < w->c.erank; k++) {
        w->c.ext[k] = le64(d + hdr + 8 * k);
        w->c.emax[k]
            = (d[2] & 1) ? le64(d + hdr + 8 * (d[1] + k)) : w->c.ext[k];
        if (w->c.ext[k] > w->c.emax[k])
          why = "a dataspace whose extent exceeds its maximum";
      }
    }
  } else if (type == 0x0008) { /* layout, version 3 or 4 */
    if (sz < 2 || d[0] < 3 || d[0] > 4 || d[1] > 2)
      why = "a dataset layout other than contiguous, compact or chunked";
    else if (d[1] == 2 && d[0] == 4) /* chunked, a version 4 index */
      why = chunk_layout4(w, d, sz);
    else if (d[1] == 2) /* chunked (H5MD): a version 1 B-tree of chunks */
      why = chunk_layout(w, d, sz);
    else if (d[1] == 1 && sz >= 18) {
      uint64_t a = le64(d + 2), n = le64(d + 10);
      if (a != UINT64_MAX && (a > w->r->fsize || n > w->r->fsize - a))
        why = "a dataset's data lies beyond the end of the file";
    } else if (d[1] == 1 || sz < 4 || (uint64_t)(d[2] | d[3] << 8) > sz - 4)
      why = "a truncated layout message";
  } else if (type == 0x000B) { /* filter pipeline */
    why = filters_check(w, d, sz);
  } else if (type == 0x0005) { /* fill value */
    why = fill_check(d, sz, &w->c.fsize);
  } else if (type == 0x0004) { /* the old fill value: a size, the value */
    uint64_t n = sz >= 4 ? le32(d) : 0;
    if (sz < 4 || n > sz - 4)
      why = "a fill value that does not fit in its message";
    else if (!w->c.fsize)
      w->c.fsize = n;
  } else if (type == 0x000C) { /* attribute */
    why = attr_check(d, sz);
  } else if (type == 0x0010) { /* continuation */
    if (sz < 16 || *ncont >= 64)
      why = "a bad or too long chain of header continuations";
    else if (le64(d) == 0 || le64(d) == UINT64_MAX || le64(d + 8) == 0)
      why = "a header continuation at address 0, undefined or empty";
    else {
      cont[*ncont][0] = le64(d);
      cont[*ncont][1] = le64(d + 8);
      (*ncont)++;
    }
  } else if (type == 0x0011) { /* symbol table */
    if (sz < 16)
      why = "a truncated symbol table message";
    else {
      *btree = le64(d);
      *heap = le64(d + 8);
      w->group = 1;
    }
  } else if (type == 0x0002 || type == 0x0015) { /* link or attribute info */
    /* version 0, flags (bit 0: creation order tracked, bit 1: indexed),
     * [the largest creation index], the fractal heap and name index of
     * dense storage (both UNDEF for compact storage), [the creation order
     * index]: dense storage walked */
    uint64_t at = 2;
    if (sz >= 2 && (d[1] & 1))
      at += type == 0x0002 ? 8 : 2;
    if (sz < 2 || d[0] != 0 || (d[1] & ~3u))
      why = "a link or attribute info message of an unknown version";
    else if (sz < at + 16 + ((d[1] & 2) ? 8 : 0))
      why = "a truncated link or attribute info message";
    else {
      if (type == 0x0002)
        w->group = 1;
      uint64_t fha = le64(d + at), name = le64(d + at + 8),
               co = (d[1] & 2) ? le64(d + at + 16) : UINT64_MAX;
      if (fha != UINT64_MAX || name != UINT64_MAX || co != UINT64_MAX)
        why = walk_dense(w, type == 0x0002, fha, name, co);
    }
  } else if (type == 0x0006) { /* link */
    why = link_message(w, d, sz);
  }
  return why;
}

/* A group's symbol table: the local heap, then the B-tree from `node`. */
static const char *
walk_btree(walker *w, uint64_t node, uint64_t heapdata, uint64_t heapsize,
           int level_above, int depth)
{
  if (depth > WALK_DEPTH)
    return "groups or B-trees nested too deep";
  unsigned level, used;
  unsigned char *b; /* keys: offsets into the group's heap (8 bytes) */
  const char *why = btree_node(w, node, &group_btree, level_above, w->node_k, 8,
                               &level, &used, &b);
  if (why)
    return why;
  for (unsigned k = 0; !why && k < used; k++) {
    uint64_t key = le64(b + 16 * k), child = le64(b + 16 * k + 8);
    if (key >= heapsize && !(k == 0 && key == 0))
      why = "a B-tree key outside the group's heap";
    else if (level > 0)
      why = walk_btree(w, child, heapdata, heapsize, (int)level, depth + 1);
    else {
      unsigned char sn[8];
      if (rd_at(w, child, sn, 8) != 0)
        why = "a symbol table node lies beyond the end of the file";
      else if (memcmp(sn, "SNOD", 4) != 0 || sn[4] != 1)
        why = "a symbol table node without its signature";
      else {
        unsigned ns = sn[6] | (unsigned)sn[7] << 8;
        if (ns > 2 * w->leaf_k)
          why = "a symbol table node with more entries than it can hold";
        unsigned char *en = why ? NULL : malloc(40 * (size_t)(ns ? ns : 1));
        if (!why && !en)
          why = "out of memory";
        if (!why && rd_at(w, child + 8, en, 40 * (size_t)ns) != 0)
          why = "a symbol table node runs past the end of the file";
        for (unsigned j = 0; !why && j < ns; j++) {
          uint64_t name = le64(en + 40 * j), oh = le64(en + 40 * j + 8);
          if (name >= heapsize)
            why = "a link name outside the group's heap";
          else {
            /* the name, for messages: up to the heap's end or NUL */
            char nm[40];
            size_t len = sizeof nm - 1;
            if (len > heapsize - name)
              len = (size_t)(heapsize - name);
            memset(nm, 0, sizeof nm);
            if (rd_at(w, heapdata + name, nm, len) != 0)
              why = "a link name outside the file";
            else {
              char keep[64];
              memcpy(keep, w->path, sizeof keep);
              size_t pl = strlen(w->path);
              snprintf(w->path + pl, sizeof w->path - pl, "%s%s",
                       pl > 1 ? "/" : "", nm);
              why = walk_object(w, oh, depth + 1);
              if (!why)
                memcpy(w->path, keep, sizeof keep);
            }
          }
        }
        free(en);
      }
    }
  }
  free(b);
  return why;
}

/* Bob Jenkins' lookup3 hashlittle() with initval 0: the checksum of the
 * version 2 structures (superblock 2 and 3, object header 2; HDF5 File
 * Format Specification, Appendix C), little-endian byte order. */
static uint32_t
lookup3(const unsigned char *k, size_t len)
{
#define ROT(x, n) (((x) << (n)) | ((x) >> (32 - (n))))
  uint32_t a, b, c;
  a = b = c = 0xdeadbeefu + (uint32_t)len;
  while (len > 12) {
    a += le32(k);
    b += le32(k + 4);
    c += le32(k + 8);
    a -= c, a ^= ROT(c, 4), c += b;
    b -= a, b ^= ROT(a, 6), a += c;
    c -= b, c ^= ROT(b, 8), b += a;
    a -= c, a ^= ROT(c, 16), c += b;
    b -= a, b ^= ROT(a, 19), a += c;
    c -= b, c ^= ROT(b, 4), b += a;
    len -= 12;
    k += 12;
  }
  /* the last 1 to 12 bytes, byte i into word i / 4 at bit 8 (i % 4)
   * (the specification's fall-through switch); none: c as it is */
  if (len == 0)
    return c;
  uint32_t *word[3] = { &a, &b, &c };
  for (size_t i = 0; i < len; i++)
    *word[i / 4] += (uint32_t)k[i] << (8 * (i % 4));
  c ^= b, c -= ROT(b, 14);
  a ^= c, a -= ROT(c, 11);
  b ^= a, b -= ROT(a, 25);
  c ^= b, c -= ROT(b, 16);
  a ^= c, a -= ROT(c, 4);
  b ^= a, b -= ROT(a, 14);
  c ^= b, c -= ROT(b, 24);
#undef ROT
  return c;
}

/* One block of a version 2 object header (the first, from its OHDR, or a
 * continuation, from its OCHK), len bytes at `at` ending in the checksum:
 * the block inside the file, the checksum right, the messages from m0 to
 * the checksum each inside the block (a gap shorter than a message header
 * may end it; hflags bit 2: two bytes of creation order per message). */
static const char *
walk_block2(walker *w, uint64_t at, uint64_t len, uint64_t m0, const char *sig,
            unsigned hflags, uint64_t *btree, uint64_t *heap,
            uint64_t cont[][2], int *ncont)
{
  if (at > w->r->fsize || len > w->r->fsize - at)
    return "an object header block lies beyond the end of the file";
  if (len < m0 + 4)
    return "an object header block too short for its messages";
  unsigned char *b = malloc(len);
  if (!b)
    return "out of memory";
  const char *why = NULL;
  if (rd_at(w, at, b, len) != 0)
    why = "an object header block lies beyond the end of the file";
  else if (memcmp(b, sig, 4) != 0)
    why = "an object header block without its signature";
  else if (!SUM_OK(lookup3(b, len - 4), le32(b + len - 4)))
    why = "an object header block with a wrong checksum";
  uint64_t m = m0, end = len - 4, mh = (hflags & 0x04) ? 6 : 4;
  while (!why && m + mh <= end) {
    unsigned type = b[m];
    uint64_t sz = b[m + 1] | (unsigned)b[m + 2] << 8;
    if (sz > end - m - mh) {
      why = "a message runs past the end of its object header";
      break;
    }
    why = one_message(w, type, b[m + 3], b + m + mh, sz, btree, heap, cont,
                      ncont);
    m += mh + sz;
  }
  free(b);
  return why;
}

/* A version 2 object header at addr (IV.A.1.b): OHDR, version 2, flags,
 * [times], [attribute phase change values], the size of its first block
 * (1, 2, 4 or 8 bytes), the messages, the checksum; continuations OCHK. */
static const char *
walk_ohdr2(walker *w, uint64_t addr, uint64_t *btree, uint64_t *heap)
{
  unsigned char h[6 + 16 + 4 + 8];
  if (rd_at(w, addr, h, 6) != 0)
    return "its object header lies beyond the end of the file";
  if (h[4] != 2)
    return "an object header of a version other than 1 or 2";
  unsigned fl = h[5];
  if (fl & 0xC0)
    return "an object header with unknown flags";
  uint64_t pre = 6 + (fl & 0x20 ? 16 : 0) + (fl & 0x10 ? 4 : 0);
  unsigned cw = 1u << (fl & 3);
  if (rd_at(w, addr, h, (size_t)(pre + cw)) != 0)
    return "its object header lies beyond the end of the file";
  uint64_t c0 = 0;
  for (unsigned k = 0; k < cw; k++)
    c0 |= (uint64_t)h[pre + k] << (8 * k);
  if (c0 > w->r->fsize)
    return "an object header block lies beyond the end of the file";
  uint64_t cont[64][2];
  int ncont = 0;
  const char *why = walk_block2(w, addr, pre + cw + c0 + 4, pre + cw, "OHDR",
                                fl, btree, heap, cont, &ncont);
  for (int k = 0; !why && k < ncont; k++)
    why = walk_block2(w, cont[k][0], cont[k][1], 4, "OCHK", fl, btree, heap,
                      cont, &ncont);
  return why;
}

static const char *
walk_object(walker *w, uint64_t addr, int depth)
{
  if (depth > WALK_DEPTH)
    return "groups nested too deep";
  int sb = seen_before(w, addr);
  if (sb < 0)
    return "too many objects";
  if (sb)
    return NULL; /* a hard link to an object walked already */
  unsigned char h[16];
  if (rd_at(w, addr, h, sizeof h) != 0)
    return "its object header lies beyond the end of the file";
  uint64_t btree = UINT64_MAX, heap = UINT64_MAX, cont[64][2];
  int ncont = 0, depth0 = w->depth, group0 = w->group;
  const char *why = NULL;
  w->depth = depth;
  w->group = 0;
  w->c.ctree = UINT64_MAX;
  w->c.cdims = 0;
  w->c.erank = 0;
  w->c.tsize = 0;
  w->c.fsize = 0;
  w->c.nfilt = 0;
  w->c.itype = 0;
  if (memcmp(h, "OHDR", 4) == 0) {
    why = walk_ohdr2(w, addr, &btree, &heap);
  } else if (h[0] != 1) {
    why = "an object header of a version other than 1 or 2";
  } else {
    unsigned nmsg = h[2] | (unsigned)h[3] << 8;
    uint64_t hsize = (uint64_t)h[8] | (uint64_t)h[9] << 8
                     | (uint64_t)h[10] << 16 | (uint64_t)h[11] << 24;
    why = walk_messages(w, addr + 16, hsize, &nmsg, &btree, &heap, cont,
                        &ncont);
    for (int k = 0; !why && k < ncont; k++)
      why = walk_messages(w, cont[k][0], cont[k][1], &nmsg, &btree, &heap, cont,
                          &ncont);
    if (!why && nmsg != 0)
      why = "fewer messages than the object header says";
  }
  /* a chunked layout's element size (its last dimension) is the
   * datatype's: libhdf5 1.10.8 sets up the chunk cache before it compares
   * them and, when the chunk it then computes is too large, fails the open
   * without freeing the cache (4176 bytes a dataset, LeakSanitizer on the
   * damaged-H5MD corpus of h5md.sh) */
  if (!why && w->c.cdims && w->c.tsize
      && w->c.tsize != w->c.cdim[w->c.cdims - 1])
    why = "a chunked dataset whose element size is not its datatype's";
  /* a defined fill value of its datatype's size: H5Pget_fill_value copied
   * 8 bytes out of a 1-byte one (heap-buffer-overflow read in libhdf5
   * 1.10.8's H5P_get_fill_value; fuzz, tests/data/fuzz/hdf5-fill-size.h5) */
  if (!why && w->c.fsize && w->c.tsize && w->c.fsize != w->c.tsize)
    why = "a fill value of another size than its datatype";
  if (!why && w->c.cdims) {
    /* every chunk of the extent present: a missing one would read as fill
     * values, unseen (granum and LAMMPS write every chunk) */
    uint64_t want = w->c.erank + 1 == w->c.cdims ? 1 : 0;
    for (unsigned k = 0; want && k < w->c.erank; k++) {
      uint64_t c = (w->c.ext[k] + w->c.cdim[k] - 1) / w->c.cdim[k];
      want = c && want > UINT64_MAX / c ? UINT64_MAX : want * c;
    }
    w->c.nchunks = 0;
    w->nspan = 0;
    if (w->c.erank + 1 != w->c.cdims)
      why = "a chunked layout of another rank than its dataspace";
    /* no chunk beyond a fixed maximum dimension (HDF5's rule, H5Pset_chunk):
     * 256 x 524291 doubles for the box edges of maximum (inf, 3) was a SEGV
     * in libhdf5 1.10.8's H5VM_memcpyvv under H5Dread (fuzz,
     * tests/data/fuzz/hdf5-chunk-beyond-max.h5) */
    for (unsigned k = 0; !why && k < w->c.erank; k++)
      if (w->c.emax[k] != UINT64_MAX && w->c.emax[k] > 0
          && w->c.cdim[k] > w->c.emax[k])
        why = "a chunk larger than its dataset's fixed maximum extent";
    if (why)
      ; /* reported below */
    else if (w->c.itype)
      why = walk_index4(w, want);
    else if (w->c.ctree != UINT64_MAX)
      why = walk_chunks(w, w->c.ctree, -1, depth);
    if (!why && w->c.nchunks != want)
      why = "a chunked dataset whose chunks are not all in its chunk index";
    if (!why)
      why = chunks_apart(w);
    if (!why)
      why = chunks_unfilter(w);
  }
  int group = w->group;
  w->depth = depth0;
  w->group = group0;
  if (!why && depth == 0 && !group)
    why = "the root object is not a group";
  if (!why && depth == 0 && w->root_heap != UINT64_MAX
      && (btree != w->root_btree || heap != w->root_heap))
    why = "the superblock's cached root symbol table is not the root "
          "group's";
  if (why || heap == UINT64_MAX)
    return why; /* not a group (or an error) */
  unsigned char lh[32];
  if (rd_at(w, heap, lh, sizeof lh) != 0)
    return "a group's heap lies beyond the end of the file";
  if (memcmp(lh, "HEAP", 4) != 0 || lh[4] != 0)
    return "a group's heap without its signature";
  uint64_t hs = le64(lh + 8), hd = le64(lh + 24);
  if (hd > w->r->fsize || hs > w->r->fsize - hd)
    return "a group's heap data lies beyond the end of the file";
  /* the heap's free list (III.D: from the offset at byte 16, blocks of
   * "next offset, size" inside the data segment, 1 = the end): libhdf5
   * 1.10.8 follows it without a bound, so a block naming itself as the
   * next made it allocate a list entry per turn until memory ran out
   * (tests/data/fuzz/hdf5-heap-freelist-loop.h5).  Each block at least
   * its own 16 bytes and inside the segment; at most hs / 16 of them. */
  uint64_t fl = le64(lh + 16);
  for (uint64_t n = 0; fl != 1; n++) {
    unsigned char fb[16];
    if (n >= hs / 16 || fl > hs || hs - fl < 16
        || rd_at(w, hd + fl, fb, sizeof fb) != 0)
      return "a group's heap with a damaged free list";
    uint64_t size = le64(fb + 8);
    if (size < 16 || size > hs - fl)
      return "a group's heap with a damaged free list";
    fl = le64(fb);
  }
  return walk_btree(w, btree, hd, hs, -1, depth);
}

static const char *
structure_check(h5r *r)
{
  unsigned char b[128];
  memset(b, 0, sizeof b);
  if (r->img ? r->fsize < 96 : pread(r->fd, b, sizeof b, 0) < 96)
    return "truncated superblock";
  if (r->img)
    memcpy(b, r->img, r->fsize < sizeof b ? r->fsize : sizeof b);
  walker w;
  memset(&w, 0, sizeof w);
  w.r = r;
  w.root_btree = w.root_heap = UINT64_MAX;
  const char *why = NULL;
  uint64_t root;
  if (b[8] >= 2) { /* superblocks 2 and 3 (II.A.2): 44 bytes, a checksum */
    if (!SUM_OK(lookup3(b, 44), le32(b + 44)))
      return "a superblock with a wrong checksum";
    if (le64(b + 28) != r->fsize)
      return "the superblock's end of file is not the file's size "
             "(truncated or extended)";
    /* B-tree capacities are in the superblock extension (not read): the
     * largest a node can say */
    w.leaf_k = w.node_k = w.chunk_k = 32767;
    root = le64(b + 36);
    uint64_t ext = le64(b + 20);
    if (ext != UINT64_MAX) {
      snprintf(w.path, sizeof w.path, "(the superblock extension)");
      why = walk_object(&w, ext, 0);
    }
  } else {
    size_t at = b[8] == 0 ? 24 : 28;
    if (le64(b + at + 16) != r->fsize)
      return "the superblock's end of file is not the file's size "
             "(truncated or extended)";
    w.leaf_k = b[16] | (unsigned)b[17] << 8;
    w.node_k = b[18] | (unsigned)b[19] << 8;
    w.chunk_k = b[8] == 1 ? (b[24] | (unsigned)b[25] << 8) : 32;
    if (w.leaf_k == 0 || w.node_k == 0 || w.chunk_k == 0)
      return "a B-tree node capacity of 0 in the superblock";
    root = le64(b + at + 40);
    /* the root entry's scratch pad: its symbol table (cache type 1) */
    if ((b[at + 48] | b[at + 49] << 8 | b[at + 50] << 16
         | (unsigned)b[at + 51] << 24)
        == 1) {
      w.root_btree = le64(b + at + 56);
      w.root_heap = le64(b + at + 64);
    }
  }
  if (!why) {
    snprintf(w.path, sizeof w.path, "/");
    why = walk_object(&w, root, 0);
  }
  if (why)
    snprintf(r->where, sizeof r->where, "%s", w.path);
  free(w.seen);
  free(w.span);
  return why;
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
  int rc
      = gni_h5_check_file(o->path, "a granum HDF5 dump", &r->fd, &r->fsize, e);
  if (rc != GN_OK) {
    free(r);
    return rc;
  }
  gni_h5_quiet q;
  gni_h5_quiet_on(&q);
  r->file = H5Fopen(o->path, H5F_ACC_RDONLY, H5P_DEFAULT);
  char fmt[32] = "";
  int32_t ver = 0;
  int bad = r->file < 0 ? 1 : 0;
  if (!bad) {
    if (gni_h5_read_attr(r->file, "granum_format", H5I_INVALID_HID, H5T_STRING,
                         1, sizeof fmt - 1, 1, 0, fmt)
        != 0)
      fmt[0] = '\0';
    if (fmt[0] == '\0' && H5Lexists(r->file, "h5md", H5P_DEFAULT) > 0)
      bad = 4; /* an H5MD file: read by its own reader */
    else if (strcmp(fmt, "granum-dump") != 0
             || read_attr(r->file, "granum_layout", H5T_NATIVE_INT32,
                          H5T_INTEGER, 4, 1, &ver)
             || ver != LAYOUT_VERSION)
      bad = 2;
    /* the number of snapshots, bounded by what the file can hold */
    else if (read_attr(r->file, "nsnapshots", H5T_NATIVE_INT64, H5T_INTEGER, 8,
                       1, &r->nsnap)
             || r->nsnap < 0 || (uint64_t)r->nsnap > r->fsize / 64)
      bad = 3;
    if (bad && bad != 4)
      (void)H5Fclose(r->file); /* failing anyway: the first error is kept */
  }
  gni_h5_quiet_off(&q);
  if (bad == 4) {
    /* walked and open already: the H5MD reader takes both over */
    int fd = r->fd;
    uint64_t fsize = r->fsize;
    hid_t file = r->file;
    free(r);
    return gni_h5md_open_checked(rd, o, fd, fsize, file, e);
  }
  if (bad) {
    close(r->fd);
    free(r);
    if (bad == 3)
      return gn_error_set(e, GN_EFORMAT, o->path, 0,
                          "the root attribute nsnapshots is missing or not "
                          "a count this file can hold");
    return bad == 1 ? gn_error_set(e, GN_EIO, o->path, 0,
                                   "cannot open as an HDF5 file")
                    : gn_error_set(e, GN_EFORMAT, o->path, 0,
                                   "not a granum HDF5 dump (granum_format "
                                   "\"granum-dump\", layout %d)",
                                   LAYOUT_VERSION);
  }
  return gni_io_reader_set(rd, r, hdf5_next, hdf5_rclose, hdf5_locate,
                           hdf5_progress);
}

/* ------------------------------------------------ shared with h5md.c */

int
gni_h5r_status(int rc, const char *path, const char *where, const char *layout,
               gn_errctx *e)
{
  if (rc == -2)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  if (rc == -3)
    return gn_error_set(e, GN_EFORMAT, path, 0,
                        "%s: a contact index is outside the particles", where);
  if (rc == -4)
    return gn_error_set(e, GN_EFORMAT, path, 0,
                        "%s: fewer columns than the snapshot's particles "
                        "(granum-dump(5), %s)",
                        where, layout);
  return gn_error_set(e, GN_EFORMAT, path, 0,
                      "%s: missing, misshapen or unreadable object "
                      "(granum-dump(5), %s)",
                      where, layout);
}

int
gni_h5_check_file(const char *path, const char *what, int *fd, uint64_t *fsize,
                  gn_errctx *e)
{
  h5r *r = calloc(1, sizeof *r);
  if (!r)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  r->fd = open(path, O_RDONLY);
  if (r->fd < 0) {
    int err = errno;
    free(r);
    return gn_error_set(e, GN_EIO, path, 0, "cannot open: %s",
                        GNI_STRERROR(err));
  }
  int rc = GN_OK;
  const char *why = superblock_check(r);
  /* a small file is walked in memory: one read instead of one a header,
   * node and heap (the walk of a 48 KB H5MD file made ~300 preads) */
  unsigned char *img = NULL;
  if (!why && r->fsize <= WALK_IMAGE && (img = malloc(r->fsize ? r->fsize : 1))
      && read_raw(r, 0, r->fsize, 1, img) == 0)
    r->img = img;
  if (why)
    rc = gn_error_set(e, GN_EFORMAT, path, 0, "not %s: %s", what, why);
  else if ((why = structure_check(r)))
    rc = r->where[0]
             ? gn_error_set(e, GN_EFORMAT, path, 0,
                            "damaged HDF5 structure at %s: %s", r->where, why)
             : gn_error_set(e, GN_EFORMAT, path, 0,
                            "damaged HDF5 structure: %s", why);
  free(img);
  if (rc != GN_OK)
    close(r->fd);
  else {
    *fd = r->fd;
    *fsize = r->fsize;
  }
  free(r);
  return rc;
}
