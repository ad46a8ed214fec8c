/* io.c -- format dispatch of the dump readers and writers (see gn_io.h). */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_impl.h"

static int
ends_with(const char *s, const char *suffix)
{
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && strcmp(s + n - k, suffix) == 0;
}

/* 1 when `path` ends in one of the space-separated `suffixes` (NULL: no). */
static int
ends_with_any(const char *path, const char *suffixes)
{
  if (!path || !suffixes)
    return 0;
  for (const char *p = suffixes; *p;) {
    size_t k = strcspn(p, " ");
    char one[16];
    if (k > 0 && k < sizeof one) {
      memcpy(one, p, k);
      one[k] = '\0';
      if (ends_with(path, one))
        return 1;
    }
    p += k;
    p += strspn(p, " ");
  }
  return 0;
}

/* LAMMPS is the two-file text format the contact-column options are for. */
static int
sniff_lammps(const gn_io_reader_opts *o)
{
  return o->path2 || o->map || o->preset;
}

/* The dump formats, one row each: everything format-specific outside its
 * reader (gn_io.h, gn_io_format_info).  GN_IO_FORMAT_AUTO picks the first
 * row whose suffixes end the particle file's name, else whose suffixes2
 * end the contact file's name, else whose sniffer accepts the options,
 * else the native format.  A new format: its reader, one row here, its
 * enum constant. */
static const struct {
  gn_io_format_info info;
  const char *suffixes2; /* of the contact file (path2) */
  int (*sniff)(const gn_io_reader_opts *o);
  int (*open)(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e);
  int (*writer)(gn_io_writer *w, const char *path, gn_errctx *e);
} formats[] = {
  { { GN_IO_FORMAT_NATIVE, "native", "native", NULL, 1 },
    NULL,
    NULL,
    gni_io_native_open,
    gni_io_native_writer },
  { { GN_IO_FORMAT_LAMMPS, "lammps", "LAMMPS", NULL, 0 },
    NULL,
    sniff_lammps,
    gni_io_lammps_open,
    NULL },
  { { GN_IO_FORMAT_LIGGGHTS, "liggghts", "LIGGGHTS", NULL, 0 },
    NULL,
    NULL,
    gni_io_liggghts_open,
    NULL },
  { { GN_IO_FORMAT_MERCURY, "mercury", "MercuryDPM", ".data", 0 },
    ".fstat",
    NULL,
    gni_io_mercury_open,
    NULL },
  { { GN_IO_FORMAT_HDF5, "hdf5", "HDF5", ".h5 .hdf5", 1 },
    NULL,
    NULL,
    gni_io_hdf5_open,
    gni_io_hdf5_writer },
};
#define NFORMATS (sizeof formats / sizeof formats[0])

size_t
gn_io_format_count(void)
{
  return NFORMATS;
}

const gn_io_format_info *
gn_io_format_get(size_t k)
{
  return k < NFORMATS ? &formats[k].info : NULL;
}

/* The row of fmt, or -1. */
static long
row_of(gn_io_format fmt)
{
  for (size_t k = 0; k < NFORMATS; k++)
    if (formats[k].info.fmt == fmt)
      return (long)k;
  return -1;
}

int
gn_io_format_parse(const char *name, gn_io_format *fmt)
{
  if (strcmp(name, "auto") == 0) {
    *fmt = GN_IO_FORMAT_AUTO;
    return GN_OK;
  }
  for (size_t k = 0; k < NFORMATS; k++)
    if (strcmp(name, formats[k].info.name) == 0) {
      *fmt = formats[k].info.fmt;
      return GN_OK;
    }
  return GN_EINVAL;
}

const char *
gn_io_format_name(gn_io_format fmt)
{
  if (fmt == GN_IO_FORMAT_AUTO)
    return "auto";
  long k = row_of(fmt);
  return k < 0 ? "unknown" : formats[k].info.name;
}

void
gn_io_reader_opts_init(gn_io_reader_opts *o)
{
  memset(o, 0, sizeof *o);
  o->format = GN_IO_FORMAT_AUTO;
  o->dedup = 0;
}

gn_io_format
gn_io_format_for_output(const char *path)
{
  for (size_t k = 0; k < NFORMATS; k++)
    if (formats[k].writer && ends_with_any(path, formats[k].info.suffixes))
      return formats[k].info.fmt;
  return GN_IO_FORMAT_NATIVE;
}

/* Guess a format from the file names and options (the contents are checked
 * by the format's own reader, which reports a mismatch with file and
 * line). */
static gn_io_format
guess(const gn_io_reader_opts *o)
{
  const char *p = o->path ? o->path : "-";
  for (size_t k = 0; k < NFORMATS; k++)
    if (ends_with_any(p, formats[k].info.suffixes))
      return formats[k].info.fmt;
  for (size_t k = 0; k < NFORMATS; k++)
    if (ends_with_any(o->path2, formats[k].suffixes2))
      return formats[k].info.fmt;
  for (size_t k = 0; k < NFORMATS; k++)
    if (formats[k].sniff && formats[k].sniff(o))
      return formats[k].info.fmt;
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
  long k = row_of(fmt);
  int rc = k < 0 ? gn_error_set(e, GN_EINVAL, o->path, 0, "unknown dump format")
                 : formats[k].open(r, o, e);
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
  long k = row_of(fmt);
  int rc;
  if (k >= 0 && formats[k].writer) {
    rc = formats[k].writer(w, path, e);
  } else {
    /* "the native and hdf5 formats": the rows with a writer */
    char list[256] = "";
    size_t nw = 0, len = 0;
    for (size_t q = 0; q < NFORMATS; q++)
      nw += formats[q].writer != NULL;
    for (size_t q = 0, i = 0; q < NFORMATS && len < sizeof list; q++)
      if (formats[q].writer) {
        const char *sep = i == 0 ? "" : i + 1 == nw ? " and " : ", ";
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", sep,
                                formats[q].info.name);
        i++;
      }
    rc = gn_error_set(e, GN_ENOTSUP, path, 0,
                      "granum writes only the %s formats", list);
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
