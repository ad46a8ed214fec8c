/* io.c -- format dispatch of the dump readers and writers (see gn_io.h). */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_impl.h"
#include "io/text_impl.h"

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

/* ------------------------------------------------------------ sniffing
 *
 * GN_IO_FORMAT_AUTO looks into the particle file (or stdin) first: the
 * first SNIFF_BYTES bytes, decompressed when it is gzip'ed (zlib reads
 * plain input through), are offered to each format's sniffer in turn. */

enum { SNIFF_BYTES = 1 << 16 };

typedef struct {
  const char *data; /* the first bytes of the input, decompressed */
  size_t len;
  int compressed; /* the input is gzip'ed */
} peek;

/* The next whole line of the peek after *at (a line cut by the end of the
 * peek does not count unless the input ends there): its start and length
 * in line/n, 1; 0 when there is none. */
static int
peek_line(const peek *pk, size_t *at, const char **line, size_t *n)
{
  if (*at >= pk->len)
    return 0;
  const char *s = pk->data + *at;
  const char *nl = memchr(s, '\n', pk->len - *at);
  if (!nl)
    return 0;
  *line = s;
  *n = (size_t)(nl - s);
  if (*n > 0 && s[*n - 1] == '\r')
    (*n)--;
  *at = (size_t)(nl - pk->data) + 1;
  return 1;
}

/* The next line with a field that is not a '#' comment, NUL-terminated in
 * buf (at most len - 1 characters kept); 0 when there is none. */
static int
peek_content(const peek *pk, size_t *at, char *buf, size_t len)
{
  const char *line;
  size_t n;
  while (peek_line(pk, at, &line, &n)) {
    size_t k = 0;
    while (k < n && (line[k] == ' ' || line[k] == '\t'))
      k++;
    if (k == n || line[k] == '#')
      continue;
    n -= k;
    if (n >= len)
      n = len - 1;
    memcpy(buf, line + k, n);
    buf[n] = '\0';
    return 1;
  }
  return 0;
}

static int
item_is(const char *line, const char *item)
{
  return strncmp(line, "ITEM: ", 6) == 0 && gni_text_word_is(line + 6, item);
}

/* The ITEM: lines of a native or LAMMPS snapshot: 1 native, 2 LAMMPS, 0
 * neither (decided on the first ITEM: line that tells them apart). */
static int
items_kind(const peek *pk)
{
  size_t at = 0;
  char line[256];
  int first = 1;
  while (peek_content(pk, &at, line, sizeof line)) {
    if (strncmp(line, "ITEM: ", 6) != 0) {
      if (first)
        return 0;
      continue; /* the value lines */
    }
    first = 0;
    if (item_is(line, "FORMAT")) /* native only, "ITEM: FORMAT granum 1" */
      return strncmp(line + 6, "FORMAT granum", 13) == 0 ? 1 : 0;
    if (item_is(line, "TIMESTEP") || item_is(line, "TIME"))
      continue; /* both */
    if (item_is(line, "NUMBER") || item_is(line, "UNITS")
        || strncmp(line + 6, "BOX BOUNDS", 10) == 0)
      return 2;
    if (item_is(line, "BOX") || item_is(line, "TILT")
        || item_is(line, "PARTICLES"))
      return 1;
    return 0;
  }
  return 0;
}

static int
sniff_native(const peek *pk)
{
  return items_kind(pk) == 1;
}

static int
sniff_lammps(const peek *pk)
{
  return items_kind(pk) == 2;
}

/* The number of fields of line when every one is a number, else -1. */
static long
numeric_fields(char *line)
{
  long n = 0;
  char *p = gni_text_skip_blanks(line);
  while (*p) {
    double v;
    if (gni_text_double(&p, &v))
      return -1;
    n++;
    p = gni_text_skip_blanks(p);
  }
  return n;
}

/* MercuryDPM .data: "N time xmin ymin zmin xmax ymax zmax" (N an integer)
 * and then, when N > 0, a particle line of 14 numbers (the 2-D form: 6
 * and 8). */
static int
sniff_mercury(const peek *pk)
{
  size_t at = 0;
  char line[1024];
  if (!peek_content(pk, &at, line, sizeof line))
    return 0;
  char *p = gni_text_skip_blanks(line);
  long n;
  if (gni_text_long(&p, &n) || n < 0)
    return 0;
  long nh = numeric_fields(line);
  if (nh != 8 && nh != 6)
    return 0;
  if (n == 0)
    return 1;
  if (!peek_content(pk, &at, line, sizeof line))
    return 0;
  return numeric_fields(line) == (nh == 8 ? 14 : 8);
}

/* The HDF5 signature at 0 or at a user block of 512, 1024, 2048, ...
 * bytes. */
static const char hdf5_magic[8]
    = { '\211', 'H', 'D', 'F', '\r', '\n', '\032', '\n' };

static int
sniff_hdf5(const peek *pk)
{
  for (size_t off = 0; off + 8 <= pk->len; off = off ? 2 * off : 512)
    if (memcmp(pk->data + off, hdf5_magic, 8) == 0)
      return 1;
  return 0;
}

/* H5MD: an HDF5 file whose first bytes name its /h5md group (the root
 * group's link names: in its local heap, or in link messages of a newer
 * object header, near the start of every file HDF5 writes).  Only a guess:
 * both HDF5 readers look for the /h5md group and read the layout they
 * find. */
static int
sniff_h5md(const peek *pk)
{
  if (!sniff_hdf5(pk))
    return 0;
  for (size_t k = 0; k + 4 <= pk->len; k++)
    if (memcmp(pk->data + k, "h5md", 4) == 0)
      return 1;
  return 0;
}

/* LAMMPS is the two-file text format the contact-column options are for. */
static int
options_lammps(const gn_io_reader_opts *o)
{
  return o->path2 || o->map || o->preset;
}

/* The HDF5 formats with a separate --contacts dump local (LAMMPS `dump
 * h5md` + `dump local`): the particles by the format's reader, the
 * contacts and the pairing by step by the LAMMPS reader. */
static int
open_h5md(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e)
{
  return o->path2 ? gni_io_lammps_particles_open(r, o, GN_IO_FORMAT_H5MD, e)
                  : gni_io_h5md_open(r, o, e);
}

static int
open_hdf5(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e)
{
  return o->path2 ? gni_io_lammps_particles_open(r, o, GN_IO_FORMAT_HDF5, e)
                  : gni_io_hdf5_open(r, o, e);
}

/* The dump formats, one row each: everything format-specific outside its
 * reader (gn_io.h, gn_io_format_info).  GN_IO_FORMAT_AUTO picks the first
 * row whose sniffer accepts the first bytes of the particle file, else
 * whose suffixes end its name, else whose suffixes2 end the contact
 * file's name, else whose by_options accepts the options, else the native
 * format.  A new format: its reader, one row here, its enum constant. */
static const struct {
  gn_io_format_info info;
  const char *suffixes2; /* of the contact file (path2) */
  int (*sniff)(const peek *pk);
  int (*by_options)(const gn_io_reader_opts *o);
  int (*open)(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e);
  int (*writer)(gn_io_writer *w, const char *path, gn_errctx *e);
} formats[] = {
  { { GN_IO_FORMAT_NATIVE, "native", "native", NULL, 1 },
    NULL,
    sniff_native,
    NULL,
    gni_io_native_open,
    gni_io_native_writer },
  { { GN_IO_FORMAT_LAMMPS, "lammps", "LAMMPS", NULL, 0 },
    NULL,
    sniff_lammps,
    options_lammps,
    gni_io_lammps_open,
    NULL },
  { { GN_IO_FORMAT_LIGGGHTS, "liggghts", "LIGGGHTS", NULL, 0 },
    NULL,
    NULL, /* its dumps are LAMMPS's: -F liggghts or --preset liggghts */
    NULL,
    gni_io_liggghts_open,
    NULL },
  { { GN_IO_FORMAT_MERCURY, "mercury", "MercuryDPM", ".data", 0 },
    ".fstat",
    sniff_mercury,
    NULL,
    gni_io_mercury_open,
    NULL },
  { { GN_IO_FORMAT_H5MD, "h5md", "H5MD", ".h5md", 1 },
    NULL,
    sniff_h5md, /* before hdf5: an H5MD file is an HDF5 file */
    NULL,
    open_h5md,
    gni_io_h5md_writer },
  { { GN_IO_FORMAT_HDF5, "hdf5", "HDF5", ".h5 .hdf5", 1 },
    NULL,
    sniff_hdf5,
    NULL,
    open_hdf5,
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

/* Guess a format from the first bytes of the particle file (a name with '%'
 * that is no file: LAMMPS's per-processor pieces), else from the
 * file names and options (the contents are checked by the format's own
 * reader, which reports a mismatch with file and line).  The input opened
 * to look into it is kept in r->sniffed for the reader.  GN_OK, or an
 * error for an input no reader can take as it is (HDF5 from a pipe or
 * gzip'ed). */
static int
guess(gn_io_reader *r, const gn_io_reader_opts *o, gn_io_format *fmt,
      gn_errctx *e)
{
  const char *p = o->path ? o->path : "-";
  gni_text *t = NULL;
  gn_errctx ignore;
  /* a file that cannot be opened or read is reported by its reader */
  if (gni_text_open(&t, p, &ignore) == GN_OK) {
    peek pk = { NULL, 0, 0 };
    if (gni_text_peek(t, SNIFF_BYTES, &pk.data, &pk.len, &ignore) == GN_OK) {
      pk.compressed = gni_text_compressed(t);
      for (size_t k = 0; k < NFORMATS; k++)
        if (formats[k].sniff && formats[k].sniff(&pk)) {
          *fmt = formats[k].info.fmt;
          break;
        }
    }
    const char *label = gni_text_path(t);
    int binary = *fmt == GN_IO_FORMAT_HDF5 || *fmt == GN_IO_FORMAT_H5MD;
    if (binary && (pk.compressed || strcmp(p, "-") == 0)) {
      int rc = gn_error_set(e, GN_ENOTSUP, label, 0, "%s",
                            pk.compressed
                                ? "a gzip'ed HDF5 file: gunzip it first (HDF5 "
                                  "compresses inside the file)"
                                : "HDF5 from a pipe: HDF5 is read by offsets, "
                                  "give the file's name");
      gni_text_close(&t);
      return rc;
    }
    if (*fmt != GN_IO_FORMAT_AUTO && !binary) {
      r->sniffed_path = strdup(p);
      if (r->sniffed_path)
        r->sniffed = t;
      else
        gni_text_close(&t);
      return GN_OK;
    }
    gni_text_close(&t);
    if (*fmt != GN_IO_FORMAT_AUTO)
      return GN_OK;
  } else if (strchr(p, '%')) {
    /* no such file: LAMMPS's per-processor mark (dump ... %), whose reader
     * opens the pieces or says that none matches */
    *fmt = GN_IO_FORMAT_LAMMPS;
    return GN_OK;
  }
  for (size_t k = 0; k < NFORMATS; k++)
    if (ends_with_any(p, formats[k].info.suffixes)) {
      *fmt = formats[k].info.fmt;
      return GN_OK;
    }
  for (size_t k = 0; k < NFORMATS; k++)
    if (ends_with_any(o->path2, formats[k].suffixes2)) {
      *fmt = formats[k].info.fmt;
      return GN_OK;
    }
  for (size_t k = 0; k < NFORMATS; k++)
    if (formats[k].by_options && formats[k].by_options(o)) {
      *fmt = formats[k].info.fmt;
      return GN_OK;
    }
  *fmt = GN_IO_FORMAT_NATIVE;
  return GN_OK;
}

int
gni_io_text_open(gn_io_reader *r, const char *path, gni_text **t, gn_errctx *e)
{
  if (r->sniffed && strcmp(path, r->sniffed_path) == 0) {
    *t = r->sniffed;
    r->sniffed = NULL;
    return GN_OK;
  }
  return gni_text_open(t, path, e);
}

static void
sniffed_free(gn_io_reader *r)
{
  gni_text_close(&r->sniffed);
  free(r->sniffed_path);
  r->sniffed_path = NULL;
}

int
gn_io_reader_open(gn_io_reader **rp, const gn_io_reader_opts *o, gn_errctx *e)
{
  *rp = NULL;
  gn_io_reader *r = calloc(1, sizeof *r);
  if (!r)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  gn_io_format fmt = o->format;
  int rc = fmt == GN_IO_FORMAT_AUTO ? guess(r, o, &fmt, e) : GN_OK;
  long k = row_of(fmt);
  if (rc == GN_OK)
    rc = k < 0 ? gn_error_set(e, GN_EINVAL, o->path, 0, "unknown dump format")
               : formats[k].open(r, o, e);
  sniffed_free(r); /* when the reader did not take it */
  if (rc != GN_OK) {
    free(r);
    return rc;
  }
  r->dedup = o->dedup;
  *rp = r;
  return GN_OK;
}

/* The end of a reader's next call, whole or in blocks: an input of no
 * snapshot at all (empty, blank or comments only) is an error for every
 * reader and every tool alike; an error (or the end) is sticky and hands
 * out no half-read snapshot. */
static int
next_done(gn_io_reader *r, gn_snapshot *s, int rc, gn_errctx *e)
{
  if (rc == GN_EOF && r->snapshots == 0) {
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
  gn_snapshot_clear(s);
  if (e && rc != GN_EOF)
    *e = r->err;
  return rc;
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
  r->ids_distinct = 0;
  int rc = r->next(r->state, s, &r->err);
  if (rc == GN_OK)
    rc = gni_io_validate(r, s, &r->err);
  return next_done(r, s, rc, e);
}

int
gn_io_reader_next_blocks(gn_io_reader *r, gn_snapshot *s, size_t block,
                         gn_io_block_fn fn, void *user, gn_errctx *e)
{
  if (r->status != GN_OK) {
    if (e && r->status != GN_EOF)
      *e = r->err;
    return r->status;
  }
  if (block == 0 || !fn)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "gn_io_reader_next_blocks: a block size and a "
                        "consumer");
  gn_errctx_clear(&r->err);
  r->block = r->dedup ? 0 : block; /* dedup compacts the whole snapshot */
  r->block_fn = fn;
  r->block_user = user;
  r->first = 0;
  r->began = 0;
  r->deferred = 0;
  r->ids_distinct = 0;
  int rc = r->next(r->state, s, &r->err);
  if (rc == GN_OK && r->began) /* streamed: the last block, the checks */
    rc = gni_io_flush_end(r, s, &r->err);
  else if (rc == GN_OK && (rc = gni_io_validate(r, s, &r->err)) == GN_OK)
    rc = fn(user, s, 0, &r->err); /* read whole */
  r->block = 0;
  r->first = 0;
  return next_done(r, s, rc, e);
}

int
gn_io_reader_progress(const gn_io_reader *r, double *f)
{
  *f = 0;
  if (!r || !r->progress || r->progress(r->state, f) != 0)
    return GN_ENOTSUP;
  if (!(*f >= 0))
    *f = 0;
  if (*f > 1)
    *f = 1;
  return GN_OK;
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
  free(r->key);
  free(r->klist);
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
