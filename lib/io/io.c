/* io.c -- format dispatch of the dump readers and writers (see gn_io.h). */
#include <config.h>

#include <stdlib.h>
#include <string.h>

#include "io/io_impl.h"

static const struct {
  const char *name;
  gn_io_format fmt;
} formats[] = {
  { "auto", GN_IO_FORMAT_AUTO },       { "native", GN_IO_FORMAT_NATIVE },
  { "lammps", GN_IO_FORMAT_LAMMPS },   { "liggghts", GN_IO_FORMAT_LIGGGHTS },
  { "mercury", GN_IO_FORMAT_MERCURY }, { "hdf5", GN_IO_FORMAT_HDF5 }
};

int
gn_io_format_parse(const char *name, gn_io_format *fmt)
{
  for (size_t k = 0; k < sizeof formats / sizeof formats[0]; k++)
    if (strcmp(name, formats[k].name) == 0) {
      *fmt = formats[k].fmt;
      return GN_OK;
    }
  return GN_EINVAL;
}

const char *
gn_io_format_name(gn_io_format fmt)
{
  for (size_t k = 0; k < sizeof formats / sizeof formats[0]; k++)
    if (formats[k].fmt == fmt)
      return formats[k].name;
  return "unknown";
}

void
gn_io_reader_opts_init(gn_io_reader_opts *o)
{
  memset(o, 0, sizeof *o);
  o->format = GN_IO_FORMAT_AUTO;
  o->dedup = 0;
}

static int
ends_with(const char *s, const char *suffix)
{
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && strcmp(s + n - k, suffix) == 0;
}

gn_io_format
gn_io_format_for_output(const char *path)
{
  if (path && (ends_with(path, ".h5") || ends_with(path, ".hdf5")))
    return GN_IO_FORMAT_HDF5;
  return GN_IO_FORMAT_NATIVE;
}

/* Guess a format from the file name (the contents are checked by the
 * format's own reader, which reports a mismatch with file and line). */
static gn_io_format
guess(const gn_io_reader_opts *o)
{
  const char *p = o->path ? o->path : "-";
  if (ends_with(p, ".h5") || ends_with(p, ".hdf5"))
    return GN_IO_FORMAT_HDF5;
  if (ends_with(p, ".data") || (o->path2 && ends_with(o->path2, ".fstat")))
    return GN_IO_FORMAT_MERCURY;
  if (o->path2 || o->map || o->preset)
    return GN_IO_FORMAT_LAMMPS;
  return GN_IO_FORMAT_NATIVE;
}

int
gn_io_reader_open(gn_io_reader **rp, const gn_io_reader_opts *o, gn_errctx *e)
{
  *rp = NULL;
  gn_io_reader *r = calloc(1, sizeof *r);
  if (!r)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  gn_io_format fmt = o->format == GN_IO_FORMAT_AUTO ? guess(o) : o->format;
  int rc;
  switch (fmt) {
  case GN_IO_FORMAT_NATIVE:
    rc = gni_io_native_open(r, o, e);
    break;
  case GN_IO_FORMAT_LAMMPS:
    rc = gni_io_lammps_open(r, o, e);
    break;
  case GN_IO_FORMAT_LIGGGHTS:
    rc = gni_io_liggghts_open(r, o, e);
    break;
  case GN_IO_FORMAT_MERCURY:
    rc = gni_io_mercury_open(r, o, e);
    break;
  case GN_IO_FORMAT_HDF5:
    rc = gni_io_hdf5_open(r, o, e);
    break;
  default:
    rc = gn_error_set(e, GN_EINVAL, o->path, 0, "unknown dump format");
  }
  if (rc != GN_OK) {
    free(r);
    return rc;
  }
  r->dedup = o->dedup;
  *rp = r;
  return GN_OK;
}

int
gn_io_reader_next(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  if (r->status != GN_OK) { /* sticky: an error (or the end) stays */
    if (e && r->status != GN_EOF)
      *e = r->err;
    return r->status;
  }
  gn_errctx_clear(&r->err);
  int rc = r->next(r->state, s, &r->err);
  if (rc == GN_OK)
    rc = gni_io_validate(r, s, &r->err);
  if (rc == GN_EOF && r->snapshots == 0) {
    /* an input of no snapshot at all (empty, blank or comments only) is
     * an error for every reader and every tool alike */
    gni_io_loc loc;
    memset(&loc, 0, sizeof loc);
    r->locate(r->state, GNI_LOC_SNAPSHOT, 0, &loc);
    rc = gn_error_set(&r->err, GN_EFORMAT, loc.file, 0,
                      "no snapshot in the input (empty, or only blank lines "
                      "and comments)");
  }
  if (rc == GN_OK) {
    r->snapshots++;
    return GN_OK;
  }
  r->status = rc;
  gn_snapshot_clear(s); /* no half-read snapshot is handed out */
  if (e && rc != GN_EOF)
    *e = r->err;
  return rc;
}

size_t
gn_io_reader_merged(const gn_io_reader *r)
{
  return r ? r->merged : 0;
}

void
gn_io_reader_close(gn_io_reader **rp)
{
  gn_io_reader *r = *rp;
  if (!r)
    return;
  *rp = NULL;
  if (r->close)
    r->close(r->state);
  gni_io_check_free(&r->check);
  free(r);
}

int
gn_io_writer_open(gn_io_writer **wp, gn_io_format fmt, const char *path,
                  gn_errctx *e)
{
  *wp = NULL;
  gn_io_writer *w = calloc(1, sizeof *w);
  if (!w)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  int rc;
  switch (fmt) {
  case GN_IO_FORMAT_NATIVE:
    rc = gni_io_native_writer(w, path, e);
    break;
  case GN_IO_FORMAT_HDF5:
    rc = gni_io_hdf5_writer(w, path, e);
    break;
  default:
    rc = gn_error_set(e, GN_ENOTSUP, path, 0,
                      "granum writes only the native and hdf5 formats");
  }
  if (rc != GN_OK) {
    free(w);
    return rc;
  }
  *wp = w;
  return GN_OK;
}

int
gn_io_writer_put(gn_io_writer *w, const gn_snapshot *s, gn_errctx *e)
{
  return w->put(w->state, s, e);
}

int
gn_io_writer_comment(gn_io_writer *w, const char *text, gn_errctx *e)
{
  return w->comment(w->state, text, e);
}

int
gn_io_writer_close(gn_io_writer **wp, int commit, gn_errctx *e)
{
  gn_io_writer *w = *wp;
  if (!w)
    return GN_OK;
  *wp = NULL;
  int rc = w->close(w->state, commit, e);
  free(w);
  return rc;
}
