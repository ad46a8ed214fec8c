/* io_native.c -- granum's native text dump: reader and writer.
 *
 * The format is documented in granum-dump(5), section "NATIVE FORMAT".  In
 * short, a file is a sequence of snapshots, each
 *
 *   ITEM: TIMESTEP            then one line: the step (an integer)
 *   ITEM: TIME                (optional) then one line: the time
 *   ITEM: BOX bx by bz        bx.. = pp (periodic) or anything else (fixed),
 *                             then three lines "lo hi" for x, y, z
 *   ITEM: TILT xy xz yz       (optional) then one line: the tilt factors
 *   ITEM: PARTICLES n COLS..  then n rows of the named columns
 *   ITEM: CONTACTS m COLS..   then m rows of the named columns
 *
 * optionally preceded by "ITEM: FORMAT granum 1".  Lines beginning with '#'
 * and blank lines are skipped everywhere.  The reader streams one snapshot
 * at a time (memory: one snapshot), reads gzip'ed files transparently
 * (zlib's gzread also passes plain files through) and "-" as stdin; every
 * malformed line is reported with its file and line.  The writer prints
 * every double with %.17g, so that a snapshot read back is bit-for-bit the
 * one written, into a temporary file renamed into place on a committed
 * close (or to stdout for "-"; gzip'ed when the name ends in ".gz").
 */
#include <config.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include "io/io_impl.h"
#include "core/outfile_impl.h"
#include "io/text_impl.h"
#include "core/error_impl.h"

/* ------------------------------------------------------------ columns */

/* Particle columns: the order of this list is the order the writer uses. */
enum {
  P_ID,
  P_X,
  P_Y,
  P_Z,
  P_R,
  P_VX,
  P_VY,
  P_VZ,
  P_WX,
  P_WY,
  P_WZ,
  P_MASS,
  P_IX,
  P_IY,
  P_IZ,
  P_SPECIES,
  P_NCOL
};
static const char *const pcol_name[P_NCOL]
    = { "id",     "x",      "y",      "z",    "radius", "vx", "vy", "vz",
        "omegax", "omegay", "omegaz", "mass", "ix",     "iy", "iz", "species" };

enum {
  C_ID1,
  C_ID2,
  C_FX,
  C_FY,
  C_FZ,
  C_FTX,
  C_FTY,
  C_FTZ,
  C_FNX,
  C_FNY,
  C_FNZ,
  C_LX,
  C_LY,
  C_LZ,
  C_CX,
  C_CY,
  C_CZ,
  C_DELTA,
  C_DELTAT,
  C_NX,
  C_NY,
  C_NZ,
  C_NCOL
};
static const char *const ccol_name[C_NCOL]
    = { "id1", "id2",   "fx",     "fy", "fz", "ftx", "fty", "ftz",
        "fnx", "fny",   "fnz",    "lx", "ly", "lz",  "cx",  "cy",
        "cz",  "delta", "deltat", "nx", "ny", "nz" };

#define MAX_COLS 64

/* The optional fields of the snapshot: the first column of each and the
 * GN_SNAPSHOT_HAS_* bit it sets. */
typedef struct {
  int col;
  unsigned has;
} col_has;
static const col_has pcol_has[] = {
  { P_VX, GN_SNAPSHOT_HAS_V },
  { P_WX, GN_SNAPSHOT_HAS_OMEGA },
  { P_MASS, GN_SNAPSHOT_HAS_MASS },
  { P_IX, GN_SNAPSHOT_HAS_IMAGE },
  { P_SPECIES, GN_SNAPSHOT_HAS_SPECIES },
};
static const col_has ccol_has[] = {
  { C_FTX, GN_SNAPSHOT_HAS_FT },         { C_LX, GN_SNAPSHOT_HAS_BRANCH },
  { C_CX, GN_SNAPSHOT_HAS_CPOINT },      { C_DELTA, GN_SNAPSHOT_HAS_DELTA },
  { C_DELTAT, GN_SNAPSHOT_HAS_DELTA_T }, { C_NX, GN_SNAPSHOT_HAS_NORMAL },
};
#define NGROUPS(a) (sizeof(a) / sizeof *(a))

/* The fields of the columns `present` (a bit per column). */
static unsigned
has_bits(unsigned present, const col_has *map, size_t n)
{
  unsigned has = 0;
  for (size_t k = 0; k < n; k++)
    if (present & (1u << map[k].col))
      has |= map[k].has;
  return has;
}

/* ------------------------------------------------------------- reader */

typedef struct {
  gni_text *t;   /* the line source (io_text.h: plain, gzip'ed, stdin) */
  char *label;   /* file name in messages ("<stdin>" for "-") */
  char *buf;     /* the current line (NUL-terminated, no newline), in t */
  long line;     /* its number */
  int have_line; /* buf holds a line not yet consumed (peek) */
  int status;    /* sticky error / EOF status */
  gn_errctx err; /* the sticky error */
  long snapshots;
  int dense; /* particle ids are id0, id0+1, ... in file order */
  long id0;
  long *pline, *cline; /* the line of each particle / contact row */
  size_t pline_cap, cline_cap;
  long snap_line;      /* the line of the snapshot's ITEM: TIMESTEP */
  gn_io_reader *owner; /* its ids_distinct */
} native_reader;

/* Room for k + 1 entries in a line array. */
static int
line_slot(long **a, size_t *cap, size_t k)
{
  if (k < *cap)
    return GN_OK;
  size_t c = *cap ? 2 * *cap : 1024;
  while (c <= k)
    c *= 2;
  long *p = realloc(*a, c * sizeof *p);
  if (!p)
    return GN_ENOMEM;
  *a = p;
  *cap = c;
  return GN_OK;
}

/* The next line that is neither blank nor a comment into r->buf: 1, 0 at
 * EOF, < 0 (I/O error, set in e).  r->line is the number of the last line
 * read (a skipped comment too). */
static int
next_line(native_reader *r, gn_errctx *e)
{
  if (r->have_line) {
    r->have_line = 0;
    return 1;
  }
  int rc = gni_text_next_content(r->t, &r->buf, '#', e);
  r->line = gni_text_lineno(r->t);
  if (rc == GN_EOF)
    return 0;
  return rc == GN_OK ? 1 : rc;
}

/* Split s in place at blanks; returns the number of fields (may exceed
 * max, then only max are stored). */
static size_t
split(char *s, char **tok, size_t max)
{
  size_t n = 0;
  for (;;) {
    s = gni_text_skip_blanks(s);
    if (*s == '\0')
      return n;
    if (n < max)
      tok[n] = s;
    n++;
    s = gni_text_skip_field(s);
    if (*s == '\0')
      return n;
    *s++ = '\0';
  }
}

static int
fmt_error(native_reader *r, gn_errctx *e, const char *fmt, const char *a,
          const char *b)
{
  return gn_error_set(e, GN_EFORMAT, r->label, r->line, fmt, a, b);
}

/* Parse a finite double filling the whole token. */
static int
parse_num(native_reader *r, gn_errctx *e, const char *tok, const char *col,
          double *v)
{
  /* gni_text_double: correctly rounded like strtod (io_text.h), faster */
  char *q = (char *)tok;
  double x;
  int rc = gni_text_double(&q, &x);
  if (rc == GNI_TEXT_NONFINITE)
    return fmt_error(r, e, "column %s: non-finite value '%s'", col, tok);
  if (rc != 0 || *q != '\0')
    return fmt_error(r, e, "column %s: '%s' is not a number", col, tok);
  *v = x;
  return GN_OK;
}

static int
parse_long(native_reader *r, gn_errctx *e, const char *tok, const char *col,
           long *v)
{
  /* strict decimal integer: [+-]digits, nothing else */
  const char *p = tok;
  int neg = 0;
  if (*p == '+' || *p == '-')
    neg = *p++ == '-';
  if (*p < '0' || *p > '9')
    return fmt_error(r, e, "column %s: '%s' is not an integer", col, tok);
  unsigned long u = 0;
  const unsigned long lim = neg ? (unsigned long)LONG_MAX + 1 : LONG_MAX;
  for (; *p >= '0' && *p <= '9'; p++) {
    unsigned d = (unsigned)(*p - '0');
    if (u > (lim - d) / 10)
      return fmt_error(r, e, "column %s: integer '%s' out of range", col, tok);
    u = 10 * u + d;
  }
  if (*p != '\0')
    return fmt_error(r, e, "column %s: '%s' is not an integer", col, tok);
  *v = neg ? (u == (unsigned long)LONG_MAX + 1 ? LONG_MIN : -(long)u) : (long)u;
  return GN_OK;
}

/* "ITEM: NAME rest": 1 when the current line is an ITEM line, with *rest
 * pointing after "ITEM:" (blanks skipped). */
static int
is_item(const char *line, const char **rest)
{
  while (*line == ' ' || *line == '\t')
    line++;
  if (strncmp(line, "ITEM:", 5) != 0)
    return 0;
  line += 5;
  while (*line == ' ' || *line == '\t')
    line++;
  *rest = line;
  return 1;
}

/* Expect the next content line to be "ITEM: name ...": returns GN_OK and
 * sets *rest, or an error naming what was expected. */
static int
expect_item(native_reader *r, gn_errctx *e, const char *name, const char **rest)
{
  int rc = next_line(r, e);
  if (rc < 0)
    return rc;
  if (rc == 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "truncated snapshot: end of input where "
                        "'ITEM: %s' was expected",
                        name);
  if (!is_item(r->buf, rest) || !gni_text_word_is(*rest, name))
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "expected 'ITEM: %s', found '%.60s'%s", name, r->buf,
                        is_item(r->buf, rest)
                                && gni_text_word_is(*rest, "NUMBER")
                            ? " (a LAMMPS dump? read it with -F lammps, "
                              "--contacts FILE for its contacts)"
                            : "");
  *rest += strlen(name);
  return GN_OK;
}

/* One data line of exactly `want` numbers (the line after an ITEM). */
static int
value_line(native_reader *r, gn_errctx *e, const char *what, size_t want,
           const char *const *names, double *v)
{
  int rc = next_line(r, e);
  if (rc < 0)
    return rc;
  if (rc == 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "truncated snapshot: end of input in %s", what);
  char *tok[MAX_COLS];
  size_t n = split(r->buf, tok, MAX_COLS);
  if (n != want)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "%s: expected %zu fields, found %zu", what, want, n);
  for (size_t k = 0; k < want; k++) {
    rc = parse_num(r, e, tok[k], names[k], &v[k]);
    if (rc != GN_OK)
      return rc;
  }
  return GN_OK;
}

/* Parse "n col col ..." after PARTICLES/CONTACTS: count and column codes. */
static int
parse_header(native_reader *r, gn_errctx *e, const char *what, char *rest,
             const char *const *names, int ncodes, long *count, int *cols,
             size_t *ncols, unsigned *present)
{
  char *tok[MAX_COLS + 1];
  size_t n = split(rest, tok, MAX_COLS + 1);
  if (n < 1)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "ITEM: %s needs a count and column names", what);
  if (n > MAX_COLS + 1)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "ITEM: %s: more than %d columns", what, MAX_COLS);
  if (parse_long(r, e, tok[0], "count", count) != GN_OK)
    return GN_EFORMAT;
  if (*count < 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "ITEM: %s: negative count %ld", what, *count);
  *present = 0;
  *ncols = n - 1;
  for (size_t k = 1; k < n; k++) {
    int code = -1;
    for (int c = 0; c < ncodes; c++)
      if (strcmp(tok[k], names[c]) == 0)
        code = c;
    if (code < 0)
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "ITEM: %s: unknown column '%s' (granum-dump(5) "
                          "lists the columns)",
                          what, tok[k]);
    if (*present & (1u << code))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "ITEM: %s: column '%s' given twice", what, tok[k]);
    *present |= 1u << code;
    cols[k - 1] = code;
  }
  return GN_OK;
}

/* A group of columns must be all present or all absent. */
static int
group(native_reader *r, gn_errctx *e, const char *what, unsigned present,
      const char *const *names, int first, int count, int required)
{
  unsigned mask = ((1u << count) - 1) << first;
  unsigned got = present & mask;
  if (got == mask || (got == 0 && !required))
    return GN_OK;
  for (int c = first; c < first + count; c++)
    if (!(present & (1u << c)))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "ITEM: %s: column '%s' missing", what, names[c]);
  return GN_OK;
}

/* What to reserve for a section of `count` rows of ncols fields: what the
 * header announces when the file could hold it (gni_text_reserve_rows: a
 * wrong count must not allocate memory the data do not fill), else a
 * bounded first chunk; the arrays grow as rows come.  (The chunk alone
 * made 3e6 contacts grow twice, 2^20 -> 2^21 -> 2^22 rows, copying 3e6
 * rows into fresh pages.) */
static size_t
first_chunk(native_reader *r, long count, size_t ncols)
{
  return gni_text_reserve_rows(&r->t, 1, (size_t)count, ncols, (size_t)1 << 20);
}

/* Row k (0-based) of a section of `count` rows announced at header_line,
 * split into exactly ncols fields in tok. */
static int
next_row(native_reader *r, gn_errctx *e, const char *what, long count,
         long header_line, long k, char **tok, size_t ncols)
{
  int rc = next_line(r, e);
  if (rc < 0)
    return rc;
  const char *rest;
  if (rc == 0 || is_item(r->buf, &rest))
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "truncated snapshot: %ld %s rows announced at line "
                        "%ld, %ld found",
                        count, what, header_line, k);
  size_t n = split(r->buf, tok, MAX_COLS);
  if (n != ncols)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "%s row: expected %zu fields, found %zu", what, ncols,
                        n);
  return GN_OK;
}

/* Row k of the particle (contacts 0) or contact section: next_row, then
 * room for it in the snapshot (fields `has`) and its line recorded. */
static int
section_row(native_reader *r, gn_errctx *e, gn_snapshot *s, int contacts,
            long count, long header_line, long k, char **tok, size_t ncols,
            unsigned has)
{
  int rc = next_row(r, e, contacts ? "contact" : "particle", count, header_line,
                    k, tok, ncols);
  if (rc)
    return rc;
  size_t q = (size_t)k;
  if (contacts)
    rc = q < s->m_cap ? GN_OK : gn_snapshot_reserve_contacts(s, q + 1, has);
  else
    rc = q < s->n_cap ? GN_OK : gn_snapshot_reserve_particles(s, q + 1, has);
  long **line = contacts ? &r->cline : &r->pline;
  if (rc != GN_OK
      || line_slot(line, contacts ? &r->cline_cap : &r->pline_cap, q) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, r->label, r->line, "out of memory");
  (*line)[q] = r->line;
  return GN_OK;
}

static int
read_particles(native_reader *r, gn_snapshot *s, gn_errctx *e, char *rest)
{
  long count;
  int cols[MAX_COLS];
  size_t ncols;
  unsigned pr;
  int rc = parse_header(r, e, "PARTICLES", rest, pcol_name, P_NCOL, &count,
                        cols, &ncols, &pr);
  if (rc != GN_OK)
    return rc;
  if ((rc = group(r, e, "PARTICLES", pr, pcol_name, P_ID, 1, 1))
      || (rc = group(r, e, "PARTICLES", pr, pcol_name, P_X, 3, 1))
      || (rc = group(r, e, "PARTICLES", pr, pcol_name, P_R, 1, 1))
      || (rc = group(r, e, "PARTICLES", pr, pcol_name, P_VX, 3, 0))
      || (rc = group(r, e, "PARTICLES", pr, pcol_name, P_WX, 3, 0))
      || (rc = group(r, e, "PARTICLES", pr, pcol_name, P_IX, 3, 0)))
    return rc;
  if (count == 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "empty snapshot: no particles");
  long header_line = r->line;
  unsigned has = has_bits(pr, pcol_has, NGROUPS(pcol_has));
  if (gn_snapshot_reserve_particles(s, first_chunk(r, count, ncols), has)
      != GN_OK)
    return gn_error_set(e, GN_ENOMEM, r->label, r->line, "out of memory");
  char *tok[MAX_COLS];
  for (long k = 0; k < count; k++) {
    if ((rc = section_row(r, e, s, 0, count, header_line, k, tok, ncols, has)))
      return rc;
    size_t p = (size_t)k;
    for (size_t c = 0; c < ncols; c++) {
      int code = cols[c];
      const char *name = pcol_name[code];
      double v;
      long l;
      switch (code) {
      case P_ID:
        rc = parse_long(r, e, tok[c], name, &l);
        s->id[p] = l;
        break;
      case P_IX:
      case P_IY:
      case P_IZ:
        rc = parse_long(r, e, tok[c], name, &l);
        if (rc == GN_OK && (l < INT_MIN || l > INT_MAX))
          rc = fmt_error(r, e, "column %s: '%s' out of range", name, tok[c]);
        if (rc == GN_OK)
          s->image[3 * p + (code - P_IX)] = (int)l;
        break;
      case P_SPECIES:
        rc = parse_long(r, e, tok[c], name, &l);
        if (rc == GN_OK && (l < INT_MIN || l > INT_MAX))
          rc = fmt_error(r, e, "column %s: '%s' out of range", name, tok[c]);
        if (rc == GN_OK)
          s->species[p] = (int)l;
        break;
      default:
        rc = parse_num(r, e, tok[c], name, &v);
        if (rc != GN_OK)
          break;
        switch (code) {
        case P_X:
        case P_Y:
        case P_Z:
          s->x[3 * p + (code - P_X)] = v;
          break;
        case P_R:
          if (!(v > 0))
            rc = fmt_error(r, e, "column %s: radius '%s' is not positive", name,
                           tok[c]);
          s->r[p] = v;
          break;
        case P_VX:
        case P_VY:
        case P_VZ:
          s->v[3 * p + (code - P_VX)] = v;
          break;
        case P_WX:
        case P_WY:
        case P_WZ:
          s->omega[3 * p + (code - P_WX)] = v;
          break;
        case P_MASS:
          if (!(v > 0))
            rc = fmt_error(r, e, "column %s: mass '%s' is not positive", name,
                           tok[c]);
          s->mass[p] = v;
          break;
        }
      }
      if (rc != GN_OK)
        return rc;
    }
    s->n = p + 1;
  }
  gn_errctx ie;
  gn_errctx_clear(&ie);
  if ((rc = gn_snapshot_index(s, &ie)) != GN_OK) {
    size_t first, second;
    if (rc == GN_EFORMAT && gni_io_find_duplicate(s, &first, &second))
      return gn_error_set(e, rc, r->label, r->pline[second],
                          "particle id %ld appears twice (first at line %ld)",
                          s->id[second], r->pline[first]);
    return gn_error_set(e, rc, r->label, header_line, "%s", ie.msg);
  }
  /* the ids were checked here (gn_snapshot_index refuses a repeated
   * one): the validation need not look again */
  r->owner->ids_distinct = 1;
  r->id0 = s->id[0];
  r->dense = s->id[0] <= LONG_MAX - (long)(s->n - 1);
  for (size_t p = 1; p < s->n && r->dense; p++)
    r->dense = s->id[p] == s->id[0] + (long)p;
  return GN_OK;
}

static int
contact_id(native_reader *r, gn_errctx *e, const gn_snapshot *s,
           const char *tok, const char *col, int wall_ok, size_t *idx)
{
  if (wall_ok && strcmp(tok, "wall") == 0) {
    *idx = GN_SNAPSHOT_NO_PARTICLE;
    return GN_OK;
  }
  long id;
  int rc = parse_long(r, e, tok, col, &id);
  if (rc != GN_OK)
    return rc;
  /* dense ids (the usual 1..N in order): the index is id - id0, no hash
   * lookup (which costs a cache miss per contact on large snapshots) */
  if (r->dense) {
    unsigned long k = (unsigned long)id - (unsigned long)r->id0;
    *idx = k < s->n ? (size_t)k : GN_SNAPSHOT_NO_PARTICLE;
  } else {
    *idx = gn_snapshot_find(s, id);
  }
  if (*idx == GN_SNAPSHOT_NO_PARTICLE)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "column %s: particle id %ld is not among the "
                        "particles of this snapshot",
                        col, id);
  return GN_OK;
}

static int
read_contacts(native_reader *r, gn_snapshot *s, gn_errctx *e, char *rest)
{
  long count;
  int cols[MAX_COLS];
  size_t ncols;
  unsigned pr;
  int rc = parse_header(r, e, "CONTACTS", rest, ccol_name, C_NCOL, &count, cols,
                        &ncols, &pr);
  if (rc != GN_OK)
    return rc;
  const unsigned f_bits = 7u << C_FX, fn_bits = 7u << C_FNX;
  if ((pr & f_bits) && (pr & fn_bits))
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "ITEM: CONTACTS: give either fx fy fz or fnx fny fnz "
                        "(with ftx fty ftz), not both");
  int split_nt = (pr & fn_bits) != 0;
  if ((rc = group(r, e, "CONTACTS", pr, ccol_name, C_ID1, 2, 1))
      || (rc = group(r, e, "CONTACTS", pr, ccol_name, split_nt ? C_FNX : C_FX,
                     3, 1))
      || (rc = group(r, e, "CONTACTS", pr, ccol_name, C_FTX, 3, split_nt))
      || (rc = group(r, e, "CONTACTS", pr, ccol_name, C_LX, 3, 0))
      || (rc = group(r, e, "CONTACTS", pr, ccol_name, C_CX, 3, 0))
      || (rc = group(r, e, "CONTACTS", pr, ccol_name, C_NX, 3, 0)))
    return rc;
  long header_line = r->line;
  unsigned has = has_bits(pr, ccol_has, NGROUPS(ccol_has));
  if (gn_snapshot_reserve_contacts(s, first_chunk(r, count, ncols), has)
      != GN_OK)
    return gn_error_set(e, GN_ENOMEM, r->label, r->line, "out of memory");
  char *tok[MAX_COLS];
  for (long k = 0; k < count; k++) {
    if ((rc = section_row(r, e, s, 1, count, header_line, k, tok, ncols, has)))
      return rc;
    size_t c = (size_t)k;
    double fn[3] = { 0, 0, 0 };
    for (size_t q = 0; q < ncols; q++) {
      int code = cols[q];
      const char *name = ccol_name[code];
      double v = 0;
      if (code == C_ID1)
        rc = contact_id(r, e, s, tok[q], name, 0, &s->i[c]);
      else if (code == C_ID2)
        rc = contact_id(r, e, s, tok[q], name, 1, &s->j[c]);
      else
        rc = parse_num(r, e, tok[q], name, &v);
      if (rc != GN_OK)
        return rc;
      switch (code) {
      case C_FX:
      case C_FY:
      case C_FZ:
        s->f[3 * c + (code - C_FX)] = v;
        break;
      case C_FNX:
      case C_FNY:
      case C_FNZ:
        fn[code - C_FNX] = v;
        break;
      case C_FTX:
      case C_FTY:
      case C_FTZ:
        s->ft[3 * c + (code - C_FTX)] = v;
        break;
      case C_LX:
      case C_LY:
      case C_LZ:
        s->branch[3 * c + (code - C_LX)] = v;
        break;
      case C_CX:
      case C_CY:
      case C_CZ:
        s->cpoint[3 * c + (code - C_CX)] = v;
        break;
      case C_DELTA:
        s->delta[c] = v;
        break;
      case C_DELTAT:
        s->delta_t[c] = v;
        break;
      case C_NX:
      case C_NY:
      case C_NZ:
        s->normal[3 * c + (code - C_NX)] = v;
        break;
      default:
        break;
      }
    }
    if (s->i[c] == s->j[c])
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "contact of particle %ld with itself",
                          s->id[s->i[c]]);
    if (split_nt)
      for (int a = 0; a < 3; a++)
        s->f[3 * c + a] = fn[a] + s->ft[3 * c + a];
    s->m = c + 1;
  }
  return GN_OK;
}

static int
read_snapshot(native_reader *r, gn_snapshot *s, gn_errctx *e)
{
  const char *rest;
  gn_snapshot_clear(s);
  /* skip FORMAT lines; the first item of a snapshot is TIMESTEP */
  for (;;) {
    int rc = next_line(r, e);
    if (rc < 0)
      return rc;
    if (rc == 0)
      return GN_EOF;
    if (!is_item(r->buf, &rest))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "expected 'ITEM: TIMESTEP', found '%.60s'%s", r->buf,
                          r->snapshots ? " (a row beyond the count "
                                         "of the last section?)"
                                       : "");
    if (gni_text_word_is(rest, "FORMAT")) {
      char *tok[4];
      char *p = r->buf + (rest - r->buf) + 6;
      size_t n = split(p, tok, 4);
      if (n != 2 || strcmp(tok[0], "granum") != 0 || strcmp(tok[1], "1") != 0)
        return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                            "ITEM: FORMAT: expected 'granum 1' (this reader "
                            "reads version 1 of the native format)");
      continue;
    }
    if (gni_text_word_is(rest, "TIMESTEP"))
      break;
    if (gni_text_word_is(rest, "NUMBER"))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "'ITEM: %.40s' belongs to a LAMMPS dump: read it "
                          "with -F lammps (--contacts FILE for its contacts)",
                          rest);
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "expected 'ITEM: TIMESTEP', found 'ITEM: %.40s'", rest);
  }
  long ts_line = r->line;
  r->snap_line = ts_line;
  int rc = next_line(r, e);
  if (rc < 0)
    return rc;
  if (rc == 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "truncated snapshot: end of input after 'ITEM: "
                        "TIMESTEP'");
  {
    char *tok[2];
    if (is_item(r->buf, &rest))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "empty snapshot: 'ITEM: TIMESTEP' at line %ld is "
                          "followed by another item, not by the step",
                          ts_line);
    size_t n = split(r->buf, tok, 2);
    if (n != 1)
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "TIMESTEP: expected 1 field, found %zu", n);
    if ((rc = parse_long(r, e, tok[0], "step", &s->step)) != GN_OK)
      return rc;
  }
  /* optional TIME, then BOX */
  rc = next_line(r, e);
  if (rc < 0)
    return rc;
  if (rc == 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "truncated snapshot: end of input where 'ITEM: BOX' "
                        "was expected");
  if (is_item(r->buf, &rest) && gni_text_word_is(rest, "TIME")) {
    static const char *const tname[1] = { "time" };
    if ((rc = value_line(r, e, "TIME", 1, tname, &s->time)) != GN_OK)
      return rc;
    s->has |= GN_SNAPSHOT_HAS_TIME;
  } else {
    r->have_line = 1;
  }
  if ((rc = expect_item(r, e, "BOX", &rest)) != GN_OK)
    return rc;
  {
    char *tok[4];
    size_t n = split(r->buf + (rest - r->buf), tok, 4);
    if (n != 3)
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "ITEM: BOX: expected three boundary flags (pp for "
                          "periodic, ff for fixed), found %zu",
                          n);
    for (int a = 0; a < 3; a++) {
      if (strcmp(tok[a], "pp") == 0)
        s->box.periodic[a] = 1;
      else if (strlen(tok[a]) == 2 && !strchr(tok[a], 'p'))
        s->box.periodic[a] = 0;
      else
        return fmt_error(r, e,
                         "ITEM: BOX: boundary flag '%s' is not pp or "
                         "ff%s",
                         tok[a], "");
    }
    static const char *const lohi[3][2]
        = { { "xlo", "xhi" }, { "ylo", "yhi" }, { "zlo", "zhi" } };
    static const char *const axes[3] = { "BOX x", "BOX y", "BOX z" };
    for (int a = 0; a < 3; a++) {
      double v[2];
      if ((rc = value_line(r, e, axes[a], 2, lohi[a], v)) != GN_OK)
        return rc;
      if (!(v[0] < v[1]))
        return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                            "BOX: %s = %.17g is not above %s = %.17g",
                            lohi[a][1], v[1], lohi[a][0], v[0]);
      s->box.lo[a] = v[0];
      s->box.hi[a] = v[1];
    }
  }
  /* optional TILT, then PARTICLES */
  rc = next_line(r, e);
  if (rc < 0)
    return rc;
  if (rc == 0)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "truncated snapshot: end of input where 'ITEM: "
                        "PARTICLES' was expected");
  if (is_item(r->buf, &rest) && gni_text_word_is(rest, "TILT")) {
    static const char *const tn[3] = { "xy", "xz", "yz" };
    char *tok[4];
    size_t n = split(r->buf + (rest - r->buf) + 4, tok, 4);
    if (n != 3 || strcmp(tok[0], "xy") || strcmp(tok[1], "xz")
        || strcmp(tok[2], "yz"))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "expected 'ITEM: TILT xy xz yz'");
    double t[3];
    if ((rc = value_line(r, e, "TILT", 3, tn, t)) != GN_OK)
      return rc;
    s->box.xy = t[0];
    s->box.xz = t[1];
    s->box.yz = t[2];
  } else {
    r->have_line = 1;
  }
  if ((rc = expect_item(r, e, "PARTICLES", &rest)) != GN_OK)
    return rc;
  if ((rc = read_particles(r, s, e, r->buf + (rest - r->buf))) != GN_OK)
    return rc;
  if ((rc = expect_item(r, e, "CONTACTS", &rest)) != GN_OK)
    return rc;
  if ((rc = read_contacts(r, s, e, r->buf + (rest - r->buf))) != GN_OK)
    return rc;
  /* the snapshot ends at an ITEM: line or the end of the input: a row
   * beyond the count means the count is wrong, and the snapshot with it
   * (no row may be written for it) */
  rc = next_line(r, e);
  if (rc < 0)
    return rc;
  if (rc == 1) {
    if (!is_item(r->buf, &rest))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "a row beyond the %zu contacts that ITEM: CONTACTS "
                          "announces (a wrong count?)",
                          s->m);
    r->have_line = 1;
  }
  r->snapshots++;
  return GN_OK;
}

static int
native_next(void *state, gn_snapshot *s, gn_errctx *e)
{
  native_reader *r = state;
  if (r->status != GN_OK) {
    if (e && r->status != GN_EOF)
      *e = r->err;
    return r->status;
  }
  gn_errctx_clear(&r->err);
  int rc = read_snapshot(r, s, &r->err);
  if (rc != GN_OK) {
    r->status = rc;
    gn_snapshot_clear(s);
  }
  if (e && rc != GN_OK && rc != GN_EOF)
    *e = r->err;
  return rc;
}

static void
native_close(void *state)
{
  native_reader *r = state;
  if (!r)
    return;
  gni_text_close(&r->t);
  free(r->label);
  free(r->pline);
  free(r->cline);
  free(r);
}

static void
native_locate(void *state, int what, size_t k, gni_io_loc *loc)
{
  native_reader *r = state;
  loc->file = r->label;
  if (what == GNI_LOC_PARTICLE && k < r->pline_cap)
    loc->line = r->pline[k];
  else if (what == GNI_LOC_CONTACT && k < r->cline_cap)
    loc->line = r->cline[k];
  else
    loc->line = r->snap_line;
}

static int
native_progress(void *st, double *f)
{
  native_reader *r = st;
  double done, total;
  if (gni_text_bytes(r->t, &done, &total) != 0)
    return -1;
  *f = done / total;
  return 0;
}

int
gni_io_native_open(gn_io_reader *rd, const gn_io_reader_opts *o, gn_errctx *e)
{
  const char *path = o->path ? o->path : "-";
  if (o->path2)
    return gn_error_set(e, GN_EINVAL, path, 0,
                        "the native format keeps contacts in the same file "
                        "(no --contacts)");
  native_reader *r = calloc(1, sizeof *r);
  if (!r)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  int rc = gni_io_text_open(rd, path, &r->t, e);
  if (rc != GN_OK) {
    free(r);
    return rc;
  }
  if (!(r->label = strdup(gni_text_path(r->t)))) {
    native_close(r);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  r->owner = rd;
  return gni_io_reader_set(rd, r, native_next, native_close, native_locate,
                           native_progress);
}

/* ------------------------------------------------------------- writer */

typedef struct {
  FILE *fp;         /* plain output (NULL when gz) */
  gzFile gz;        /* gzip'ed output */
  const char *path; /* final name (NULL for stdout), owned by out */
  gni_outfile out;  /* complete under its name only after a commit */
  char *line;       /* line buffer */
  size_t cap, len;
  int failed;
  int wrote_magic;
} native_writer;

static void
out_reserve(native_writer *w, size_t more)
{
  if (w->failed || w->len + more <= w->cap)
    return;
  size_t nc = w->cap ? w->cap : 1024;
  while (nc < w->len + more)
    nc *= 2;
  char *p = realloc(w->line, nc);
  if (!p) {
    w->failed = GN_ENOMEM;
    return;
  }
  w->line = p;
  w->cap = nc;
}

static void
out_str(native_writer *w, const char *s)
{
  size_t n = strlen(s);
  out_reserve(w, n + 1);
  if (w->failed)
    return;
  memcpy(w->line + w->len, s, n);
  w->len += n;
}

/* A double, round-trip exact: %.17g (glibc prints and strtod reads back
 * correctly rounded decimal, so the value comes back bit-for-bit). */
static void
out_num(native_writer *w, double v, int sep)
{
  out_reserve(w, 32);
  if (w->failed)
    return;
  if (sep)
    w->line[w->len++] = ' ';
  w->len += (size_t)snprintf(w->line + w->len, 30, "%.17g", v);
}

static void
out_long(native_writer *w, long v, int sep)
{
  out_reserve(w, 32);
  if (w->failed)
    return;
  if (sep)
    w->line[w->len++] = ' ';
  w->len += (size_t)snprintf(w->line + w->len, 30, "%ld", v);
}

/* Flush the buffered text to the stream. */
static void
out_flush(native_writer *w)
{
  if (w->failed || w->len == 0)
    return;
  if (w->gz) {
    if (gzwrite(w->gz, w->line, (unsigned)w->len) != (int)w->len)
      w->failed = GN_EIO;
  } else if (fwrite(w->line, 1, w->len, w->fp) != w->len) {
    w->failed = GN_EIO;
  }
  w->len = 0;
}

static void
out_end(native_writer *w)
{
  out_reserve(w, 1);
  if (w->failed)
    return;
  w->line[w->len++] = '\n';
  if (w->len > 60000)
    out_flush(w);
}

/* The optional fields in the order the writer puts them: the bit, the
 * header's column names, where the array is, its values per row, whether
 * they are ints (else doubles). */
typedef struct {
  unsigned bit;
  const char *names;
  size_t off;
  int k, ints;
} out_field;
#define OUT_FIELD(bit, names, name, k, ints)                                   \
  {                                                                            \
    bit, names, offsetof(gn_snapshot, name), k, ints                           \
  }
static const out_field particle_out[] = {
  OUT_FIELD(GN_SNAPSHOT_HAS_V, " vx vy vz", v, 3, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_OMEGA, " omegax omegay omegaz", omega, 3, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_MASS, " mass", mass, 1, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_IMAGE, " ix iy iz", image, 3, 1),
  OUT_FIELD(GN_SNAPSHOT_HAS_SPECIES, " species", species, 1, 1),
};
static const out_field contact_out[] = {
  OUT_FIELD(GN_SNAPSHOT_HAS_FT, " ftx fty ftz", ft, 3, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_BRANCH, " lx ly lz", branch, 3, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_CPOINT, " cx cy cz", cpoint, 3, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_DELTA, " delta", delta, 1, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_DELTA_T, " deltat", delta_t, 1, 0),
  OUT_FIELD(GN_SNAPSHOT_HAS_NORMAL, " nx ny nz", normal, 3, 0),
};
#undef OUT_FIELD

/* The header names of the fields h holds. */
static void
out_names(native_writer *w, unsigned h, const out_field *f, size_t nf)
{
  for (size_t k = 0; k < nf; k++)
    if (h & f[k].bit)
      out_str(w, f[k].names);
}

/* Row `row`'s values of the fields h holds. */
static void
out_fields(native_writer *w, const gn_snapshot *s, unsigned h,
           const out_field *f, size_t nf, size_t row)
{
  for (size_t k = 0; k < nf; k++) {
    if (!(h & f[k].bit))
      continue;
    const void *a = *(const void *const *)((const char *)s + f[k].off);
    size_t at = (size_t)f[k].k * row;
    for (int c = 0; c < f[k].k; c++)
      if (f[k].ints)
        out_long(w, ((const int *)a)[at + c], 1);
      else
        out_num(w, ((const double *)a)[at + c], 1);
  }
}

static int
native_put(void *state, const gn_snapshot *s, gn_errctx *e)
{
  native_writer *w = state;
  const char *name = w->path ? w->path : "stdout";
  if (w->failed)
    return gn_error_set(e, GN_EIO, name, 0, "an earlier write failed");
  unsigned h = s->has;
  size_t n = s->n, m = s->m;
  int rc = gni_io_check_writable(s, name, e);
  if (rc != GN_OK)
    return rc;
  if (!w->wrote_magic) {
    out_str(w, "ITEM: FORMAT granum 1");
    out_end(w);
    w->wrote_magic = 1;
  }
  out_str(w, "ITEM: TIMESTEP");
  out_end(w);
  out_long(w, s->step, 0);
  out_end(w);
  if (h & GN_SNAPSHOT_HAS_TIME) {
    out_str(w, "ITEM: TIME");
    out_end(w);
    out_num(w, s->time, 0);
    out_end(w);
  }
  out_str(w, "ITEM: BOX");
  for (int a = 0; a < 3; a++)
    out_str(w, s->box.periodic[a] ? " pp" : " ff");
  out_end(w);
  for (int a = 0; a < 3; a++) {
    out_num(w, s->box.lo[a], 0);
    out_num(w, s->box.hi[a], 1);
    out_end(w);
  }
  if (s->box.xy != 0 || s->box.xz != 0 || s->box.yz != 0 || signbit(s->box.xy)
      || signbit(s->box.xz) || signbit(s->box.yz)) {
    out_str(w, "ITEM: TILT xy xz yz");
    out_end(w);
    out_num(w, s->box.xy, 0);
    out_num(w, s->box.xz, 1);
    out_num(w, s->box.yz, 1);
    out_end(w);
  }
  out_str(w, "ITEM: PARTICLES ");
  out_long(w, (long)n, 0);
  out_str(w, " id x y z radius");
  out_names(w, h, particle_out, NGROUPS(particle_out));
  out_end(w);
  for (size_t p = 0; p < n; p++) {
    out_long(w, s->id[p], 0);
    for (int a = 0; a < 3; a++)
      out_num(w, s->x[3 * p + a], 1);
    out_num(w, s->r[p], 1);
    out_fields(w, s, h, particle_out, NGROUPS(particle_out), p);
    out_end(w);
  }
  out_str(w, "ITEM: CONTACTS ");
  out_long(w, (long)m, 0);
  out_str(w, " id1 id2 fx fy fz");
  out_names(w, h, contact_out, NGROUPS(contact_out));
  out_end(w);
  for (size_t c = 0; c < m; c++) {
    out_long(w, s->id[s->i[c]], 0);
    if (s->j[c] == GN_SNAPSHOT_NO_PARTICLE)
      out_str(w, " wall");
    else
      out_long(w, s->id[s->j[c]], 1);
    for (int a = 0; a < 3; a++)
      out_num(w, s->f[3 * c + a], 1);
    out_fields(w, s, h, contact_out, NGROUPS(contact_out), c);
    out_end(w);
  }
  out_flush(w);
  if (w->failed)
    return gn_error_set(e, w->failed, name, 0, "%s",
                        w->failed == GN_ENOMEM ? "out of memory"
                                               : "write failed");
  return GN_OK;
}

static int
native_comment(void *state, const char *text, gn_errctx *e)
{
  native_writer *w = state;
  out_str(w, "# ");
  for (const char *p = text; *p; p++)
    if (*p == '\n' || *p == '\r') /* one line: the rest stays a comment */
      out_str(w, " ");
    else {
      char c[2] = { *p, 0 };
      out_str(w, c);
    }
  out_end(w);
  if (w->failed)
    return gn_error_set(e, w->failed, w->path ? w->path : "stdout", 0,
                        "write failed");
  return GN_OK;
}

static void
writer_free(native_writer *w)
{
  if (w->path)
    gni_outfile_finish(&w->out, 0, NULL);
  free(w->line);
  free(w);
}

static int
native_wclose(void *state, int commit, gn_errctx *e)
{
  native_writer *w = state;
  const char *name = w->path ? w->path : "stdout";
  int rc = GN_OK;
  out_flush(w);
  if (w->gz) {
    if (gzclose(w->gz) != Z_OK)
      w->failed = GN_EIO;
  } else if (w->fp == stdout) {
    if (fflush(stdout) != 0 || ferror(stdout))
      w->failed = GN_EIO;
  } else if (w->fp && fclose(w->fp) != 0) {
    w->failed = GN_EIO;
  }
  if (w->failed)
    rc = gn_error_set(e, GN_EIO, name, 0, "write failed: %s",
                      GNI_STRERROR(errno));
  if (w->path) {
    w->path = NULL; /* freed by gni_outfile_finish */
    int frc = gni_outfile_finish(&w->out, commit && rc == GN_OK, e);
    if (rc == GN_OK)
      rc = frc;
  }
  writer_free(w);
  return rc;
}

/* Open w's output on the file `path` (not stdout); gzip'ed when the name
 * ends in .gz. */
static int
writer_file(native_writer *w, const char *path, gn_errctx *e)
{
  int fd = gni_outfile_open(&w->out, path, e);
  if (fd < 0)
    return e ? e->status : GN_EIO;
  w->path = w->out.path;
  size_t n = strlen(path);
  if (n > 3 && strcmp(path + n - 3, ".gz") == 0)
    w->gz = gzdopen(fd, "wb6");
  else
    w->fp = fdopen(fd, "w");
  if (!w->gz && !w->fp) {
    int err = errno;
    close(fd);
    gni_outfile_finish(&w->out, 0, NULL);
    w->path = NULL;
    return gn_error_set(e, GN_EIO, path, 0, "cannot write: %s",
                        GNI_STRERROR(err));
  }
  return GN_OK;
}

int
gni_io_native_writer(gn_io_writer *wr, const char *path, gn_errctx *e)
{
  native_writer *w = calloc(1, sizeof *w);
  if (!w)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (!path || strcmp(path, "-") == 0) {
    w->fp = stdout;
  } else {
    int rc = writer_file(w, path, e);
    if (rc != GN_OK) {
      writer_free(w);
      return rc;
    }
  }
  return gni_io_writer_set(wr, w, native_put, native_comment, native_wclose);
}
