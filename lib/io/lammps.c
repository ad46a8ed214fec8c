/* io_lammps.c -- LAMMPS and LIGGGHTS text dumps: a `dump custom` of atoms
 * with a `dump local` of contacts (granum-dump(5), LAMMPS AND LIGGGHTS).
 *
 * Both files are sequences of snapshots
 *   ITEM: TIMESTEP / step [ITEM: TIME / t] [ITEM: UNITS / u]
 *   ITEM: NUMBER OF <label> / n
 *   ITEM: BOX BOUNDS [xy xz yz] xx yy zz / 3 lines of bounds (and tilts)
 *   ITEM: <label> col1 col2 ... / n rows
 * read one snapshot at a time from each (memory: one snapshot).  Atom
 * columns are found by their names (id, x|xs|xu|xsu, ..., radius or
 * diameter, vx vy vz, mass, ix iy iz, omegax omegay omegaz, type, fx fy
 * fz, and the 8 columns f_ID[1..8] of fix wall/gran ... contacts, read as
 * wall contacts: see plan_walls); contact
 * columns through a column map (a preset and/or "key=COLUMN,..."), since a
 * dump local names only compute references.  A path with '%' is the set of
 * per-processor files (% = 0, 1, ...); every piece of a snapshot is read.
 * gzip'ed files are read transparently.
 *
 * Conventions checked against LAMMPS 29Sep2021 (Debian's lmp) in a run
 * (tests/data/lammps/in.hooke, in.granular): for pair gran/hooke/history
 * and pair granular, compute pair/local's fx fy fz are the NORMAL force on
 * atom patom1 (fpair*(x1-x2)), p1 p2 p3 its tangential force on patom1,
 * dist = |x1 - x2|; for pair granular p10 p11 p12 are x1 - x2 (the branch
 * vector from patom2 to patom1, minimum image); and
 *   compute pressure NULL virial = (1/V) sum (fn + ft) (x) (x1 - x2)
 * to 1e-15.  Without `cutoff radius` the computes list every neighbour pair
 * within the force cutoff, touching or not: rows whose dist is at least
 * r1 + r2 are dropped here when `dist` is mapped (the contact criterion of
 * compute contact/atom).
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/mem_impl.h"
#include "io/io_impl.h"
#include "io/text_impl.h"

/* ------------------------------------------------------------ streams */

typedef struct {
  gni_text **piece;
  size_t npiece;
  const char *what; /* "atoms" / "contacts", for messages */
  char *headerless; /* per piece: rows only, no ITEM: lines (see below) */
} dstream;

/* LAMMPS (29Sep2021) writes the ITEM: header of a per-processor `dump
 * local` into piece 0 only, with piece 0's own row count; pieces 1, 2, ...
 * hold rows only.  Their rows are told apart by the `index` column, which
 * numbers the rows of a snapshot across the pieces in order (piece 0: 1..n0,
 * piece 1: n0+1, ...): a headerless piece's rows belong to the snapshot
 * while they continue that numbering. */
#define ROWS_BY_INDEX ((size_t)-1)

typedef struct {
  long step;
  int has_time;
  double time;
  gn_box box;
  size_t n;       /* rows of this snapshot over all pieces */
  size_t *npiece; /* rows per piece */
  char *cols;     /* column names of the first piece (copy) */
  size_t ncol;
  char **colv; /* pointers into cols */
  size_t colv_cap, cols_cap;
  long line;     /* line of ITEM: TIMESTEP in piece 0 */
  long box_line; /* line of ITEM: BOX BOUNDS in piece 0 */
  int index_col; /* the `index` column, for headerless pieces (-1) */
} dhead;

static int
file_exists(const char *p)
{
  struct stat st;
  return stat(p, &st) == 0;
}

static void
stream_close(dstream *d)
{
  for (size_t k = 0; k < d->npiece; k++)
    gni_text_close(&d->piece[k]);
  free(d->piece);
  free(d->headerless);
  d->piece = NULL;
  d->headerless = NULL;
  d->npiece = 0;
}

/* Open path, or every per-processor piece when it holds a '%'. */
static int
stream_open(gn_io_reader *r, dstream *d, const char *path, const char *what,
            gn_errctx *e)
{
  memset(d, 0, sizeof *d);
  d->what = what;
  const char *pc = strchr(path, '%');
  if (!pc) {
    d->piece = calloc(1, sizeof *d->piece);
    if (!d->piece)
      return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
    d->npiece = 1;
    d->headerless = calloc(1, 1);
    if (!d->headerless)
      return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
    return gni_io_text_open(r, path, &d->piece[0], e);
  }
  size_t len = strlen(path) + 24;
  char *name = malloc(len);
  if (!name)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  int rc = GN_OK;
  for (long k = 0;; k++) {
    snprintf(name, len, "%.*s%ld%s", (int)(pc - path), path, k, pc + 1);
    if (!file_exists(name))
      break;
    gni_text **p = realloc(d->piece, (d->npiece + 1) * sizeof *p);
    if (!p) {
      rc = gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
      break;
    }
    d->piece = p;
    d->piece[d->npiece] = NULL;
    rc = gni_text_open(&d->piece[d->npiece], name, e);
    if (rc != GN_OK)
      break;
    d->npiece++;
  }
  if (rc == GN_OK && d->npiece > 0) {
    d->headerless = calloc(d->npiece, 1);
    if (!d->headerless)
      rc = gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  }
  if (rc == GN_OK && d->npiece == 0)
    rc = gn_error_set(e, GN_EIO, path, 0,
                      "no per-processor file (%% replaced by 0, 1, ...)");
  free(name);
  return rc;
}

/* ------------------------------------------------------------ headers */

static int
next_line(gni_text *t, char **line, gn_errctx *e)
{
  size_t len;
  return gni_text_line(t, line, &len, e);
}

static int
expect_number_line(gni_text *t, const char *after, double *v, long *l,
                   gn_errctx *e)
{
  char *line;
  int rc = next_line(t, &line, e);
  if (rc == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                        "file ends after ITEM: %s", after);
  if (rc != GN_OK)
    return rc;
  char *p = gni_text_skip_blanks(line);
  int bad = l ? gni_text_long(&p, l) : gni_text_double(&p, v);
  if (bad || *gni_text_skip_blanks(p))
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                        "after ITEM: %s: expected %s, found '%.40s'", after,
                        l ? "an integer" : "a finite number", line);
  return GN_OK;
}

static int
is_item(const char *line, const char *item)
{
  return strncmp(line, "ITEM: ", 6) == 0 && gni_text_word_is(line + 6, item);
}

static int
save_columns(dhead *h, const char *names, gn_errctx *e, const char *path,
             long line)
{
  size_t len = strlen(names) + 1;
  if (len > h->cols_cap) {
    char *c = realloc(h->cols, len);
    if (!c)
      return gn_error_set(e, GN_ENOMEM, path, line, "out of memory");
    h->cols = c;
    h->cols_cap = len;
  }
  memcpy(h->cols, names, len);
  size_t n = gni_text_count_fields(h->cols);
  if (n > h->colv_cap) {
    char **v = realloc(h->colv, n * sizeof *v);
    if (!v)
      return gn_error_set(e, GN_ENOMEM, path, line, "out of memory");
    h->colv = v;
    h->colv_cap = n;
  }
  h->ncol = 0;
  char *p = h->cols;
  for (;;) {
    p = gni_text_skip_blanks(p);
    if (!*p)
      break;
    h->colv[h->ncol++] = p;
    p = gni_text_skip_field(p);
    if (*p)
      *p++ = '\0';
  }
  return GN_OK;
}

/* Parse "ITEM: BOX BOUNDS [xy xz yz] f f f" and its three lines. */
static int
read_box(gni_text *t, const char *line, gn_box *b, gn_errctx *e)
{
  memset(b, 0, sizeof *b);
  const char *p = line + strlen("ITEM: BOX BOUNDS");
  int tilt = 0;
  char tok[3][8];
  int nflag = 0;
  char buf[128];
  snprintf(buf, sizeof buf, "%s", p);
  /* the words of the rest of the line, split in place (reentrant: the
   * readers promise thread safety, strtok has hidden state) */
  for (char *s = gni_text_skip_blanks(buf), *end; *s;
       s = gni_text_skip_blanks(end)) {
    end = gni_text_skip_field(s);
    if (*end)
      *end++ = '\0';
    if (!strcmp(s, "xy") || !strcmp(s, "xz") || !strcmp(s, "yz")) {
      tilt = 1;
      continue;
    }
    if (nflag < 3 && strlen(s) == 2)
      snprintf(tok[nflag++], sizeof tok[0], "%s", s);
    else
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "BOX BOUNDS: unexpected '%s'", s);
  }
  for (int k = 0; k < nflag; k++)
    b->periodic[k] = tok[k][0] == 'p' && tok[k][1] == 'p';
  if (nflag != 0 && nflag != 3)
    return gn_error_set(
        e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
        "BOX BOUNDS: expected three boundary flags (pp ff ...)");
  double v[3][3] = { { 0 } };
  for (int k = 0; k < 3; k++) {
    char *l;
    int rc = next_line(t, &l, e);
    if (rc == GN_EOF)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "file ends inside BOX BOUNDS");
    if (rc != GN_OK)
      return rc;
    char *q = gni_text_skip_blanks(l);
    int want = tilt ? 3 : 2;
    for (int c = 0; c < want; c++) {
      if (gni_text_double(&q, &v[k][c]))
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "BOX BOUNDS: expected %d finite numbers", want);
      q = gni_text_skip_blanks(q);
    }
    if (*q)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "BOX BOUNDS: expected %d numbers", want);
    /* (a tilted cell's bounding box: its lo < hi holds for the cell too
     * when it holds here, as the tilt only widens the bounding box) */
    if (!(v[k][0] < v[k][1]))
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "BOX BOUNDS: %s = %.17g is not above %s = %.17g",
                          k == 0   ? "xhi"
                          : k == 1 ? "yhi"
                                   : "zhi",
                          v[k][1],
                          k == 0   ? "xlo"
                          : k == 1 ? "ylo"
                                   : "zlo",
                          v[k][0]);
  }
  if (tilt) {
    /* LAMMPS writes the bounding box of the tilted cell (Howto triclinic) */
    double xy = v[0][2], xz = v[1][2], yz = v[2][2];
    double lo = fmin(fmin(0.0, xy), fmin(xz, xy + xz));
    double hi = fmax(fmax(0.0, xy), fmax(xz, xy + xz));
    b->lo[0] = v[0][0] - lo;
    b->hi[0] = v[0][1] - hi;
    b->lo[1] = v[1][0] - fmin(0.0, yz);
    b->hi[1] = v[1][1] - fmax(0.0, yz);
    b->lo[2] = v[2][0];
    b->hi[2] = v[2][1];
    b->xy = xy;
    b->xz = xz;
    b->yz = yz;
  } else {
    for (int k = 0; k < 3; k++) {
      b->lo[k] = v[k][0];
      b->hi[k] = v[k][1];
    }
  }
  return GN_OK;
}

/* Read the header of the next snapshot of one piece.  GN_EOF when the
 * piece ends cleanly before ITEM: TIMESTEP. */
static int
read_piece_header(gni_text *t, dhead *h, int first, size_t *nrows, gn_errctx *e)
{
  char *line;
  int rc, has_time = 0;
  double tm = 0;
  for (;;) {
    rc = gni_text_next_content(t, &line, 0, e); /* blank lines skipped */
    if (rc == GN_EOF && has_time)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "truncated snapshot: file ends after ITEM: TIME");
    if (rc != GN_OK)
      return rc;
    /* LAMMPS writes ITEM: UNITS (first snapshot) and ITEM: TIME before
     * ITEM: TIMESTEP (dump_modify units yes / time yes) */
    if (is_item(line, "UNITS")) {
      if ((rc = next_line(t, &line, e)) != GN_OK)
        return rc == GN_EOF ? gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                                           gni_text_lineno(t),
                                           "file ends after ITEM: UNITS")
                            : rc;
    } else if (is_item(line, "TIME")) {
      if ((rc = expect_number_line(t, "TIME", &tm, NULL, e)) != GN_OK)
        return rc;
      has_time = 1;
    } else {
      break;
    }
  }
  if (!is_item(line, "TIMESTEP"))
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                        "expected ITEM: TIMESTEP, found '%.40s'", line);
  long at = gni_text_lineno(t);
  long step;
  if ((rc = expect_number_line(t, "TIMESTEP", NULL, &step, e)) != GN_OK)
    return rc;
  if (first) {
    h->step = step;
    h->line = at;
    h->has_time = has_time;
    h->time = tm;
  } else if (step != h->step) {
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), at,
                        "per-processor piece at step %ld, the first piece "
                        "at step %ld",
                        step, h->step);
  }
  long n = -1;
  int have_box = 0;
  for (;;) {
    rc = next_line(t, &line, e);
    if (rc == GN_EOF)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "truncated snapshot: file ends in the header of "
                          "step %ld",
                          step);
    if (rc != GN_OK)
      return rc;
    if (strncmp(line, "ITEM: ", 6) != 0)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "expected an ITEM: line, found '%.40s'", line);
    if (is_item(line, "TIME")) { /* after TIMESTEP: accepted too */
      double t_after;
      if ((rc = expect_number_line(t, "TIME", &t_after, NULL, e)) != GN_OK)
        return rc;
      if (first) {
        h->has_time = 1;
        h->time = t_after;
      }
    } else if (is_item(line, "UNITS")) {
      if ((rc = next_line(t, &line, e)) != GN_OK)
        return rc == GN_EOF ? gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                                           gni_text_lineno(t),
                                           "file ends after ITEM: UNITS")
                            : rc;
    } else if (strncmp(line + 6, "NUMBER OF", 9) == 0) {
      if ((rc = expect_number_line(t, "NUMBER OF", NULL, &n, e)) != GN_OK)
        return rc;
      if (n < 0)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "negative NUMBER OF");
    } else if (is_item(line, "BOX BOUNDS")
               || strncmp(line, "ITEM: BOX BOUNDS", 16) == 0) {
      gn_box b;
      if ((rc = read_box(t, line, &b, e)) != GN_OK)
        return rc;
      if (first) {
        h->box = b;
        h->box_line = gni_text_lineno(t) - 3;
      }
      have_box = 1;
    } else {
      /* ITEM: ATOMS / ENTRIES / <label> col1 col2 ... */
      if (n < 0 || !have_box)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "column line before NUMBER OF and BOX BOUNDS");
      char *cols = gni_text_skip_field(line + 6);
      if (first) {
        if ((rc
             = save_columns(h, cols, e, gni_text_path(t), gni_text_lineno(t)))
            != GN_OK)
          return rc;
      } else {
        /* the pieces must agree on the columns */
        size_t k = 0;
        char *p = cols;
        for (;; k++) {
          p = gni_text_skip_blanks(p);
          if (!*p)
            break;
          char *q = gni_text_skip_field(p);
          if (k >= h->ncol || strlen(h->colv[k]) != (size_t)(q - p)
              || strncmp(h->colv[k], p, (size_t)(q - p)) != 0)
            break;
          p = q;
        }
        if (*p || k != h->ncol)
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "per-processor pieces with different columns");
      }
      if (h->ncol == 0)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "no column names");
      *nrows = (size_t)n;
      return GN_OK;
    }
  }
}

/* The header of the next snapshot over all pieces; GN_EOF when every piece
 * ends there, an error when only some do. */
static int
read_header(dstream *d, dhead *h, gn_errctx *e)
{
  if (!h->npiece) {
    h->npiece = calloc(d->npiece, sizeof *h->npiece);
    if (!h->npiece)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  h->n = 0;
  size_t neof = 0;
  for (size_t k = 0; k < d->npiece; k++) {
    gni_text *t = d->piece[k];
    if (k > 0 && !d->headerless[k]) {
      /* a piece > 0 whose first line is a row: LAMMPS's dump local */
      char *line;
      int rc = next_line(t, &line, e);
      if (rc != GN_OK && rc != GN_EOF)
        return rc;
      if (gni_text_lineno(t) <= 1
          && (rc == GN_EOF || strncmp(line, "ITEM:", 5) != 0))
        d->headerless[k] = 1;
      if (rc == GN_OK)
        gni_text_unget(t);
    }
    if (d->headerless[k]) {
      if (neof) { /* piece 0 has ended: nothing may be left here */
        char *line;
        int rc = next_line(t, &line, e);
        if (rc == GN_OK)
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "rows after the last snapshot of the first "
                              "per-processor piece");
        if (rc != GN_EOF)
          return rc;
        neof++;
        continue;
      }
      h->npiece[k] = ROWS_BY_INDEX;
      continue;
    }
    int rc = read_piece_header(t, h, k == neof, &h->npiece[k], e);
    if (rc == GN_EOF) {
      if (k != neof)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(d->piece[k]),
                            gni_text_lineno(d->piece[k]),
                            "per-processor piece ends before the others");
      neof++;
      h->npiece[k] = 0;
      continue;
    }
    if (rc != GN_OK)
      return rc;
    if (neof)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(d->piece[0]),
                          gni_text_lineno(d->piece[0]),
                          "per-processor piece ends before the others");
    h->n += h->npiece[k];
  }
  h->index_col = -1;
  if (neof == 0)
    for (size_t k = 0; k < d->npiece && h->index_col < 0; k++)
      if (d->headerless[k]) {
        for (size_t c = 0; c < h->ncol; c++)
          if (!strcmp(h->colv[c], "index"))
            h->index_col = (int)c;
        if (h->index_col < 0)
          return gn_error_set(e, GN_EFORMAT, gni_text_path(d->piece[k]), 1,
                              "a per-processor piece without ITEM: lines "
                              "(LAMMPS writes the dump local header in piece "
                              "0 only): its rows are assigned by the `index` "
                              "column, which this dump does not have");
      }
  return neof == d->npiece ? GN_EOF : GN_OK;
}

/* The next row of piece pc of the current snapshot into *line: GN_OK, or
 * GN_EOF when the piece has no more rows for it.  `got` rows of the piece
 * and `total` of the snapshot were read before. */
static int next_row(gni_text *t, char **line, size_t got, size_t want,
                    long step, gn_errctx *e);
static int
piece_row(const dstream *d, const dhead *h, size_t pc, size_t got, size_t total,
          char **line, gn_errctx *e)
{
  gni_text *t = d->piece[pc];
  if (h->npiece[pc] != ROWS_BY_INDEX) {
    if (got < h->npiece[pc])
      return next_row(t, line, got, h->npiece[pc], h->step, e);
    /* the rows end at an ITEM: line or the end of the piece: one more row
     * means a wrong count, and the snapshot is refused before any of it
     * is used */
    int rc = next_line(t, line, e);
    if (rc == GN_EOF)
      return GN_EOF;
    if (rc != GN_OK)
      return rc;
    long at = gni_text_lineno(t);
    gni_text_unget(t);
    if (strncmp(*line, "ITEM:", 5) != 0 && !d->headerless[pc])
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), at,
                          "a row beyond the %zu rows that step %ld announces "
                          "(a wrong NUMBER OF?)",
                          h->npiece[pc], h->step);
    return GN_EOF;
  }
  int rc = next_line(t, line, e);
  if (rc != GN_OK)
    return rc;
  char *p = gni_text_skip_blanks(*line);
  for (int c = 0; c < h->index_col && *p; c++)
    p = gni_text_skip_blanks(gni_text_skip_field(p));
  long idx;
  if (!*p || gni_text_long(&p, &idx))
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                        "column index: not an integer");
  if (idx != (long)total + 1) { /* the next snapshot's rows */
    gni_text_unget(t);
    return GN_EOF;
  }
  return GN_OK;
}

/* The next data row of a piece: error when the file ends or an ITEM:
 * line comes before `want` rows were read. */
static int
next_row(gni_text *t, char **line, size_t got, size_t want, long step,
         gn_errctx *e)
{
  int rc = next_line(t, line, e);
  if (rc == GN_EOF
      || (rc == GN_OK && (*line)[0] == 'I' && strncmp(*line, "ITEM:", 5) == 0))
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                        "truncated snapshot: step %ld announces %zu rows, "
                        "%s after %zu",
                        step, want,
                        rc == GN_EOF ? "the file ends" : "the next ITEM: comes",
                        got);
  return rc;
}

/* Parse the fields of one row into vals[slot[k]] for the columns k with
 * slot[k] >= 0 (others are only counted). */
static int
parse_row(gni_text *t, char *line, const dhead *h, const int *slot,
          double *vals, gn_errctx *e)
{
  char *p = line;
  size_t k;
  int bad = gni_text_row(&p, h->ncol, slot, vals, &k);
  if (!bad)
    return GN_OK;
  if (bad == GNI_TEXT_FEW || bad == GNI_TEXT_MANY)
    return gn_error_set(
        e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
        "%zu fields, the header names %zu columns",
        bad == GNI_TEXT_FEW ? k : h->ncol + gni_text_count_fields(p), h->ncol);
  char *end = gni_text_skip_field(p);
  return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                      "column %s: %s field '%.*s'", h->colv[k],
                      bad == GNI_TEXT_NONFINITE ? "non-finite" : "non-numeric",
                      (int)(end - p > 40 ? 40 : end - p), p);
}

/* Row r of piece pc by gni_text_fast_row, when it is one of the rows the
 * header counts: 1 when read (into vals, *line its line).  Tried while it
 * reads more rows of the snapshot than it misses, after 16 misses (a dump
 * of %.17g fields has few short rows: its rows then go the usual way at
 * once). */
typedef struct {
  int on;
  size_t ok, miss;
} fast_rows;
static inline int
fast_row(fast_rows *fr, gni_text *t, const dhead *h, size_t pc, size_t r,
         const int *slot, double *vals, char **line)
{
  if (!fr->on || h->npiece[pc] == ROWS_BY_INDEX || r >= h->npiece[pc])
    return 0;
  if (gni_text_fast_row(t, h->ncol, slot, vals, line) == 0) {
    fr->ok++;
    return 1;
  }
  if (++fr->miss > 16 && fr->miss > fr->ok)
    fr->on = 0;
  return 0;
}

/* ------------------------------------------------------------ atoms */

enum {
  A_ID,
  A_X,
  A_Y,
  A_Z,
  A_R,
  A_VX,
  A_VY,
  A_VZ,
  A_MASS,
  A_IX,
  A_IY,
  A_IZ,
  A_WX,
  A_WY,
  A_WZ,
  A_TYPE,
  A_FX,
  A_FY,
  A_FZ,
  A_N
};

/* The per-atom array of LAMMPS's `fix wall/gran ... contacts` (and of
 * fix wall/gran/region): 8 columns f_ID[1..8], dumped by `dump custom`.
 * As fix_wall_gran.cpp (29Sep2021) fills them for an atom touching the
 * wall (all 8 are 0 otherwise): [1] 1 (the atom's id in older
 * versions), [2..4] the force of the wall on the atom (normal + tangential,
 * the force the fix adds), [5..7] x - dx, the atom's centre less the vector
 * from the wall to it: the point of the wall surface nearest the centre
 * (the foot of the normal), [8] the atom's radius.  One contact per atom
 * and fix.  WALL_SETS fixes per dump at most. */
#define WALL_COLS 8
#define WALL_SETS 16
#define WALL_VALS 7 /* kept per atom and set: flag, force 3, point 3 */

typedef struct {
  int slot[A_N]; /* column of each field, -1 when absent */
  int scaled[3]; /* xs / xsu */
  int unwrapped[3];
  int diameter; /* `diameter` instead of `radius` */
  unsigned has;
  int nwall;                       /* sets of wall-contact columns */
  int wslot[WALL_SETS][WALL_COLS]; /* their columns */
} atom_plan;

/* "f_ID[k]" with k a decimal integer >= 1: the length of "f_ID" and k;
 * 0 when name is not of that form. */
static size_t
fix_column(const char *name, long *k)
{
  if (strncmp(name, "f_", 2) != 0)
    return 0;
  const char *br = strchr(name, '[');
  if (!br || br == name + 2)
    return 0;
  const char *d = br + 1;
  long v = 0;
  int nd = 0;
  while (*d >= '0' && *d <= '9' && nd < 9) {
    v = 10 * v + (*d++ - '0');
    nd++;
  }
  if (!nd || v < 1 || d[0] != ']' || d[1])
    return 0;
  *k = v;
  return (size_t)(br - name);
}

/* Is the prefix p[0..n) ("f_3") one of the '+'-separated names of list? */
static int
in_list(const char *list, const char *p, size_t n)
{
  while (*list) {
    size_t k = strcspn(list, "+");
    if (k == n && !strncmp(list, p, n))
      return 1;
    list += k;
    if (*list == '+')
      list++;
  }
  return 0;
}

/* Find the wall-contact column sets of the ITEM line (after the named atom
 * fields are placed in cs): those named by `want` ("f_3+f_4"; "none": no
 * set), or, when it is NULL, every fix ID whose columns are exactly
 * f_ID[1] .. f_ID[8], each once. */
static int
plan_walls(const dhead *h, const char *want, atom_plan *a, int *cs,
           gn_errctx *e, const char *path)
{
  a->nwall = 0;
  if (want && !strcmp(want, "none"))
    return GN_OK;
  /* the fix IDs met: column of their first column, prefix length, and
   * whether their columns are not (only) 1..8 */
  size_t first[WALL_SETS], plen[WALL_SETS];
  int bad[WALL_SETS], nset = 0;
  for (size_t c = 0; c < h->ncol; c++) {
    long k;
    size_t len = fix_column(h->colv[c], &k);
    if (!len || cs[c] >= 0 || (want && !in_list(want, h->colv[c], len)))
      continue;
    int q = 0;
    while (q < nset
           && !(plen[q] == len && !strncmp(h->colv[first[q]], h->colv[c], len)))
      q++;
    if (q == nset) {
      if (nset == WALL_SETS)
        return gn_error_set(e, GN_EFORMAT, path, h->line,
                            "more than %d fix arrays f_ID[k] to consider as "
                            "fix wall/gran contacts (--map wall=...)",
                            WALL_SETS);
      first[q] = c;
      plen[q] = len;
      bad[q] = 0;
      for (int j = 0; j < WALL_COLS; j++)
        a->wslot[q][j] = -1;
      nset++;
    }
    if (k > WALL_COLS || a->wslot[q][k - 1] >= 0)
      bad[q] = 1;
    else
      a->wslot[q][k - 1] = (int)c;
  }
  for (int q = 0; q < nset; q++) {
    for (int j = 0; j < WALL_COLS; j++)
      bad[q] |= a->wslot[q][j] < 0;
    if (bad[q] && want)
      return gn_error_set(e, GN_EFORMAT, path, h->line,
                          "map wall=%.*s: the columns %.*s[k] are not "
                          "exactly k = 1 .. 8 (fix wall/gran contacts)",
                          (int)plen[q], h->colv[first[q]], (int)plen[q],
                          h->colv[first[q]]);
    if (!bad[q])
      memcpy(a->wslot[a->nwall++], a->wslot[q], sizeof a->wslot[q]);
  }
  for (const char *p = want; p && *p;) { /* every named prefix found */
    size_t n = strcspn(p, "+");
    int found = 0;
    for (int q = 0; q < nset && !found; q++)
      found = plen[q] == n && !strncmp(h->colv[first[q]], p, n);
    if (!found)
      return gn_error_set(e, GN_EFORMAT, path, h->line,
                          "map wall=%.*s: no columns %.*s[1] .. %.*s[8] in "
                          "the atom dump",
                          (int)n, p, (int)n, p, (int)n, p);
    p += n;
    if (*p == '+')
      p++;
  }
  for (int q = 0; q < a->nwall; q++)
    for (int j = 0; j < WALL_COLS; j++)
      cs[a->wslot[q][j]] = A_N + WALL_COLS * q + j;
  return GN_OK;
}

static int
plan_atoms(const dhead *h, const char *wall, atom_plan *a, int **colslot,
           gn_errctx *e, const char *path)
{
  for (int k = 0; k < A_N; k++)
    a->slot[k] = -1;
  memset(a->scaled, 0, sizeof a->scaled);
  memset(a->unwrapped, 0, sizeof a->unwrapped);
  a->diameter = 0;
  static const char *const names[A_N]
      = { "id",     "x",    "y",  "z",  "radius", "vx",     "vy",
          "vz",     "mass", "ix", "iy", "iz",     "omegax", "omegay",
          "omegaz", "type", "fx", "fy", "fz" };
  int *cs = realloc(*colslot, (h->ncol ? h->ncol : 1) * sizeof *cs);
  if (!cs)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  *colslot = cs;
  for (size_t c = 0; c < h->ncol; c++) {
    const char *n = h->colv[c];
    int f = -1;
    for (int k = 0; k < A_N; k++)
      if (!strcmp(n, names[k]))
        f = k;
    for (int d = 0; d < 3 && f < 0; d++) {
      static const char *const sx[3][3] = { { "xs", "ys", "zs" },
                                            { "xu", "yu", "zu" },
                                            { "xsu", "ysu", "zsu" } };
      for (int v = 0; v < 3; v++)
        if (!strcmp(n, sx[v][d])) {
          f = A_X + d;
          a->scaled[d] = v != 1;
          a->unwrapped[d] = v != 0;
        }
    }
    if (f < 0 && !strcmp(n, "diameter")) {
      f = A_R;
      a->diameter = 1;
    }
    if (f >= 0 && a->slot[f] >= 0)
      return gn_error_set(e, GN_EFORMAT, path, h->line,
                          "two columns for the atom field %s", names[f]);
    cs[c] = f;
    if (f >= 0)
      a->slot[f] = (int)c;
  }
  const char *missing = NULL;
  if (a->slot[A_ID] < 0)
    missing = "id";
  else if (a->slot[A_X] < 0 || a->slot[A_Y] < 0 || a->slot[A_Z] < 0)
    missing = "x y z (or xs, xu, xsu)";
  else if (a->slot[A_R] < 0)
    missing = "radius (or diameter)";
  if (missing)
    return gn_error_set(e, GN_EFORMAT, path, h->line,
                        "the atom dump has no column %s", missing);
  if ((a->scaled[0] || a->scaled[1] || a->scaled[2])
      && !(a->scaled[0] && a->scaled[1] && a->scaled[2]))
    return gn_error_set(e, GN_EFORMAT, path, h->line,
                        "scaled and unscaled coordinates mixed");
  a->has = 0;
#define ALL3(s0)                                                               \
  (a->slot[s0] >= 0 && a->slot[s0 + 1] >= 0 && a->slot[s0 + 2] >= 0)
  if (ALL3(A_VX))
    a->has |= GN_SNAPSHOT_HAS_V;
  if (ALL3(A_WX))
    a->has |= GN_SNAPSHOT_HAS_OMEGA;
  if (ALL3(A_FX))
    a->has |= GN_SNAPSHOT_HAS_FORCE;
  if (ALL3(A_IX) || a->unwrapped[0] || a->unwrapped[1] || a->unwrapped[2])
    a->has |= GN_SNAPSHOT_HAS_IMAGE;
#undef ALL3
  if (a->slot[A_MASS] >= 0)
    a->has |= GN_SNAPSHOT_HAS_MASS;
  if (a->slot[A_TYPE] >= 0)
    a->has |= GN_SNAPSHOT_HAS_SPECIES;
  return plan_walls(h, wall, a, cs, e, path);
}

/* Wrap an unwrapped coordinate into the periodic box, counting images.
 * The cell is lo + sa A + sb B + sc C with the edges A = (Lx,0,0),
 * B = (xy,Ly,0), C = (xz,yz,Lz) (LAMMPS Howto triclinic); the fractional
 * coordinates are sc = (z - zlo)/Lz, sb = (y - ylo - sc yz)/Ly,
 * sa = (x - xlo - sb xy - sc xz)/Lx, and a periodic dimension k of an
 * unwrapped column moves by -floor(s_k) edges, as LAMMPS's remap does
 * (wrapped s_k in [0, 1)). */
static int
wrap(const gn_box *b, double x[3], int img[3], const int which[3])
{
  double L[3], s[3], n[3] = { 0, 0, 0 };
  for (int k = 0; k < 3; k++) {
    L[k] = b->hi[k] - b->lo[k];
    if (!(L[k] > 0))
      return 0;
  }
  s[2] = (x[2] - b->lo[2]) / L[2];
  s[1] = (x[1] - b->lo[1] - s[2] * b->yz) / L[1];
  s[0] = (x[0] - b->lo[0] - s[1] * b->xy - s[2] * b->xz) / L[0];
  for (int k = 0; k < 3; k++)
    if (which[k] && b->periodic[k]) {
      n[k] = floor(s[k]);
      if (!(fabs(n[k]) <= 1e9)) /* an image count must fit an int */
        return -1;
    }
  x[0] -= n[0] * L[0] + n[1] * b->xy + n[2] * b->xz;
  x[1] -= n[1] * L[1] + n[2] * b->yz;
  x[2] -= n[2] * L[2];
  for (int k = 0; k < 3; k++)
    img[k] += (int)n[k];
  return 0;
}

/* ------------------------------------------------------------ contacts */

enum {
  K_ID1,
  K_ID2,
  K_FX,
  K_FY,
  K_FZ,
  K_FNX,
  K_FNY,
  K_FNZ,
  K_FTX,
  K_FTY,
  K_FTZ,
  K_LX,
  K_LY,
  K_LZ,
  K_CX,
  K_CY,
  K_CZ,
  K_DELTA,
  K_DIST,
  K_N
};
static const char *const keynames[K_N]
    = { "id1", "id2", "fx", "fy", "fz", "fnx", "fny", "fnz",   "ftx", "fty",
        "ftz", "lx",  "ly", "lz", "cx", "cy",  "cz",  "delta", "dist" };

/* Column maps shipped with granum (granum-dump(5), COLUMN MAPS). */
static const struct {
  const char *name, *map;
} presets[] = {
  /* compute pp all property/local patom1 patom2 [cutoff radius]
   * compute pl all pair/local dist force fx fy fz p1 ... p10 [cutoff radius]
   * dump ... local N FILE index c_pp[1] c_pp[2] c_pl[*] */
  { "lammps-hooke",
    "id1=c_pp[1],id2=c_pp[2],dist=c_pl[1],fnx=c_pl[3],fny=c_pl[4],"
    "fnz=c_pl[5],ftx=c_pl[6],fty=c_pl[7],ftz=c_pl[8]" },
  /* pair granular, compute pl all pair/local dist force fx fy fz p1 ... p12:
   * p10..p12 (c_pl[15..17]) the branch vector */
  { "lammps-granular",
    "id1=c_pp[1],id2=c_pp[2],dist=c_pl[1],fnx=c_pl[3],fny=c_pl[4],"
    "fnz=c_pl[5],ftx=c_pl[6],fty=c_pl[7],ftz=c_pl[8],lx=c_pl[15],"
    "ly=c_pl[16],lz=c_pl[17]" },
  /* LIGGGHTS compute pair/gran/local with no keywords (pos vel id force
   * torque history contactArea): columns 13, 14 ids, 16..18 force */
  { "liggghts", "liggghts:pos,vel,id,force" },
};

typedef struct {
  char *col[K_N]; /* the column named for each key, NULL when unmapped */
  char *wall;     /* wall=: the atom dump's fix wall/gran arrays ("f_3+f_4",
                     "none"); NULL: found by their names */
} colmap;

static void
colmap_free(colmap *m)
{
  for (int k = 0; k < K_N; k++) {
    free(m->col[k]);
    m->col[k] = NULL;
  }
  free(m->wall);
  m->wall = NULL;
}

static int
set_key(colmap *m, const char *key, size_t klen, const char *val, size_t vlen,
        const char *what, gn_errctx *e)
{
  if (klen == 4 && !strncmp(key, "wall", 4)) {
    char *v = malloc(vlen + 1);
    if (!v)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    memcpy(v, val, vlen);
    v[vlen] = '\0';
    free(m->wall);
    m->wall = v;
    return GN_OK;
  }
  for (int k = 0; k < K_N; k++)
    if (strlen(keynames[k]) == klen && !strncmp(keynames[k], key, klen)) {
      char *v = malloc(vlen + 1);
      if (!v)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      memcpy(v, val, vlen);
      v[vlen] = '\0';
      free(m->col[k]);
      m->col[k] = v;
      return GN_OK;
    }
  return gn_error_set(e, GN_EINVAL, NULL, 0,
                      "%s: unknown key '%.*s' (keys: id1 id2 fx fy fz fnx fny "
                      "fnz ftx fty ftz lx ly lz cx cy cz delta dist wall)",
                      what, (int)klen, key);
}

static const struct {
  const char *name;
  int width; /* -1: history=N */
} lig_order[GNI_LIG_N]
    = { { "pos", 6 },    { "vel", 6 },          { "id", 3 },
        { "force", 3 },  { "force_normal", 3 }, { "force_tangential", 3 },
        { "torque", 3 }, { "history", -1 },     { "contactArea", 1 },
        { "delta", 1 },  { "contactPoint", 3 }, { "heatFlux", 1 } };

const char *
gni_liggghts_keyword(int k)
{
  return k >= 0 && k < GNI_LIG_N ? lig_order[k].name : "";
}

int
gni_liggghts_layout(const char *kw, const char *what, int start[GNI_LIG_N],
                    int *end, gn_errctx *e)
{
  int on[GNI_LIG_N] = { 0 }, hist = -1;
  const char *p = kw;
  while (*p) {
    size_t n = strcspn(p, ",");
    int found = 0;
    for (int k = 0; k < GNI_LIG_N; k++) {
      size_t l = strlen(lig_order[k].name);
      if (n >= l && !strncmp(p, lig_order[k].name, l)
          && (n == l || (k == GNI_LIG_HISTORY && p[l] == '='))) {
        on[k] = found = 1;
        if (k == GNI_LIG_HISTORY && n > l) {
          /* history=N: N digits up to the next comma, nothing else */
          const char *v = p + l + 1, *ve = p + n;
          char *q = NULL;
          long h = (v < ve && *v >= '0' && *v <= '9') ? strtol(v, &q, 10) : -1;
          if (h < 0 || q != ve || h > 1000)
            return gn_error_set(e, GN_EINVAL, NULL, 0,
                                "%s: history=%.*s: expected the number "
                                "of history values (an integer 0..1000)",
                                what, (int)(ve - v), v);
          hist = (int)h;
        }
      }
    }
    if (!found)
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "%s: unknown keyword '%.*s' (pos vel id force "
                          "force_normal force_tangential torque history=N "
                          "contactArea delta contactPoint heatFlux)",
                          what, (int)n, p);
    p += n;
    if (*p == ',')
      p++;
  }
  int col = 0, placed = 1;
  for (int k = 0; k < GNI_LIG_N; k++) {
    start[k] = !on[k] ? -1 : placed ? col : -2;
    if (!on[k] || !placed)
      continue;
    int w = lig_order[k].width;
    if (w < 0 && hist < 0) /* unknown width: later columns cannot be placed */
      placed = 0;
    else
      col += w < 0 ? hist : w;
  }
  *end = col;
  return GN_OK;
}

/* LIGGGHTS compute pair/gran/local (gni_liggghts_layout): the columns of
 * the keys granum reads. */
static int
liggghts_map(colmap *m, const char *kw, gn_errctx *e)
{
  int start[GNI_LIG_N], end,
      rc = gni_liggghts_layout(kw, "liggghts", start, &end, e);
  if (rc != GN_OK)
    return rc;
  static const int first_key[GNI_LIG_N]
      = { -1, -1, K_ID1, K_FX, K_FNX, K_FTX, -1, -1, -1, K_DELTA, K_CX, -1 };
  static const int nkeys[GNI_LIG_N] = { 0, 0, 2, 3, 3, 3, 0, 0, 0, 1, 3, 0 };
  char buf[32];
  for (int k = 0; k < GNI_LIG_N; k++) {
    if (start[k] == -2)
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "liggghts: give history=N (the number of "
                          "history values) to place %s",
                          lig_order[k].name);
    if (start[k] < 0 || first_key[k] < 0)
      continue;
    for (int j = 0; j < nkeys[k]; j++) {
      snprintf(buf, sizeof buf, "c_*[%d]", start[k] + 1 + j);
      rc = set_key(m, keynames[first_key[k] + j],
                   strlen(keynames[first_key[k] + j]), buf, strlen(buf),
                   "liggghts", e);
      if (rc != GN_OK)
        return rc;
    }
  }
  return GN_OK;
}

static int
parse_map(colmap *m, const char *s, const char *what, gn_errctx *e)
{
  if (!strncmp(s, "liggghts:", 9))
    return liggghts_map(m, s + 9, e);
  const char *p = s;
  while (*p) {
    size_t n = strcspn(p, ",");
    const char *eq = memchr(p, '=', n);
    if (!eq || eq == p || eq + 1 == p + n)
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "%s: expected KEY=COLUMN, found '%.*s'", what, (int)n,
                          p);
    int rc = set_key(m, p, (size_t)(eq - p), eq + 1, (size_t)(p + n - eq - 1),
                     what, e);
    if (rc != GN_OK)
      return rc;
    p += n;
    if (*p == ',')
      p++;
  }
  return GN_OK;
}

/* Does dump column `name` match map value `pat`?  "c_*[k]" matches any
 * compute reference with index k. */
static int
col_match(const char *pat, const char *name)
{
  if (strncmp(pat, "c_*[", 4) != 0)
    return !strcmp(pat, name);
  if (strncmp(name, "c_", 2) != 0)
    return 0;
  const char *br = strchr(name, '[');
  return br && !strcmp(br, pat + 3);
}

typedef struct {
  int slot[K_N];
  unsigned has;
  int mode_f; /* 0 total given, 1 fn + ft, 2 fn only */
} contact_plan;

static int
plan_contacts(const dhead *h, const colmap *m, contact_plan *c, int **colslot,
              gn_errctx *e, const char *path)
{
  int *cs = realloc(*colslot, (h->ncol ? h->ncol : 1) * sizeof *cs);
  if (!cs)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  *colslot = cs;
  for (size_t k = 0; k < h->ncol; k++)
    cs[k] = -1;
  for (int k = 0; k < K_N; k++) {
    c->slot[k] = -1;
    if (!m->col[k])
      continue;
    for (size_t j = 0; j < h->ncol; j++)
      if (col_match(m->col[k], h->colv[j])) {
        if (c->slot[k] >= 0)
          return gn_error_set(e, GN_EFORMAT, path, h->line,
                              "map %s=%s matches two columns", keynames[k],
                              m->col[k]);
        if (cs[j] >= 0)
          return gn_error_set(e, GN_EFORMAT, path, h->line,
                              "column %s mapped to both %s and %s", h->colv[j],
                              keynames[cs[j]], keynames[k]);
        c->slot[k] = (int)j;
        cs[j] = k;
      }
    if (c->slot[k] < 0)
      return gn_error_set(e, GN_EFORMAT, path, h->line,
                          "map %s=%s: no such column in the contact dump",
                          keynames[k], m->col[k]);
  }
#define ALL3(k) (c->slot[k] >= 0 && c->slot[k + 1] >= 0 && c->slot[k + 2] >= 0)
#define ANY3(k) (c->slot[k] >= 0 || c->slot[k + 1] >= 0 || c->slot[k + 2] >= 0)
  if (c->slot[K_ID1] < 0 || c->slot[K_ID2] < 0)
    return gn_error_set(e, GN_EINVAL, path, h->line,
                        "the column map must give id1 and id2");
  int groups[] = { K_FX, K_FNX, K_FTX, K_LX, K_CX };
  for (int g = 0; g < 5; g++)
    if (ANY3(groups[g]) && !ALL3(groups[g]))
      return gn_error_set(e, GN_EINVAL, path, h->line,
                          "the column map gives only part of %s %s %s",
                          keynames[groups[g]], keynames[groups[g] + 1],
                          keynames[groups[g] + 2]);
  c->has = GN_SNAPSHOT_HAS_BRANCH;
  if (ALL3(K_FX))
    c->mode_f = 0;
  else if (ALL3(K_FNX))
    c->mode_f = ALL3(K_FTX) ? 1 : 2;
  else
    return gn_error_set(e, GN_EINVAL, path, h->line,
                        "the column map must give the force: fx fy fz, or "
                        "fnx fny fnz (+ ftx fty ftz)");
  if (ALL3(K_FTX) || (c->mode_f == 0 && ALL3(K_FNX)))
    c->has |= GN_SNAPSHOT_HAS_FT;
  if (ALL3(K_CX))
    c->has |= GN_SNAPSHOT_HAS_CPOINT;
  if (c->slot[K_DELTA] >= 0 || c->slot[K_DIST] >= 0)
    c->has |= GN_SNAPSHOT_HAS_DELTA;
#undef ALL3
#undef ANY3
  return GN_OK;
}

/* ------------------------------------------------------------ reader */

/* Where the rows of a snapshot were read, as runs: rows k0, k0 + 1, ...
 * of a run are lines line0, line0 + 1, ... of one piece.  A dump's rows
 * are one run per piece (a new one only after a row that was not kept:
 * a neighbour pair beyond contact), so this costs a few bytes a snapshot
 * where a file position per row cost 16 bytes a row. */
typedef struct {
  size_t k0, piece;
  long line0;
  int atoms; /* wall contacts: rows of the atom dump */
} row_run;

typedef struct {
  row_run *run;
  size_t n, cap;
  size_t rows; /* rows noted in this snapshot */
} row_map;

/* What a count from a file may reserve up front: no more than this many
 * rows (the arrays grow geometrically as rows come), so that a damaged
 * count (NUMBER OF ENTRIES 4294967296 in a small file) costs no memory the
 * file cannot fill. */
#define RESERVE_ROWS ((size_t)4096)

/* The rows to reserve for a snapshot announcing h->n: all of them when the
 * stream's files could hold them, else RESERVE_ROWS (gni_text_reserve_rows;
 * pages not filled are never touched). */
static size_t
reserve_rows(const dstream *d, const dhead *h)
{
  return gni_text_reserve_rows(d->piece, d->npiece, h->n, h->ncol,
                               RESERVE_ROWS);
}

typedef struct {
  dstream atoms, contacts;
  /* the particles from a reader of another format (H5MD with a separate
   * --contacts dump local: gni_io_lammps_particles_open), else NULL and
   * the atom dump `atoms` */
  gn_io_reader *inner;
  char *inner_path;
  long inner_step; /* of its last snapshot */
  dhead ha, hc;
  colmap map;
  atom_plan ap;
  contact_plan cp;
  int *aslot, *cslot;
  char *acols_planned, *ccols_planned; /* column lines the plans are for */
  /* where each particle / kept contact row of the snapshot was read */
  row_map at_a, at_c;
  /* the wall contacts of the atom dump: WALL_VALS values per atom and set */
  double *wallv;
  size_t wallv_cap;
  gn_io_reader *owner; /* its block size and gni_io_flush */
  int omit_branch;     /* gn_io_reader_opts.omit_branch */
  int omit_species;    /* gn_io_reader_opts.omit_species */
  int no_contacts;     /* no contact dump: GN_SNAPSHOT_HAS_CONTACTS_UNREAD */
} lammps_state;

/* Note that row k of a snapshot came from piece pc, line `line` of the
 * atom dump (atoms) or the other (rows are noted in order, k = 0 first). */
static int note_run(row_map *a, size_t k, size_t pc, long line, int atoms);
static inline int
note_row(row_map *a, size_t k, size_t pc, long line, int atoms)
{
  if (k == 0)
    a->n = 0;
  a->rows = k + 1;
  if (a->n > 0) { /* the row continues the last run: no call */
    const row_run *r = &a->run[a->n - 1];
    if (r->piece == pc && r->atoms == atoms
        && line - r->line0 == (long)(k - r->k0))
      return GN_OK;
  }
  return note_run(a, k, pc, line, atoms);
}

/* note_row's new run (row k begins it) */
static int
note_run(row_map *a, size_t k, size_t pc, long line, int atoms)
{
  if (a->n == a->cap) {
    size_t c = a->cap ? 2 * a->cap : 16;
    row_run *p = realloc(a->run, c * sizeof *p);
    if (!p)
      return GN_ENOMEM;
    a->run = p;
    a->cap = c;
  }
  a->run[a->n++] = (row_run){ k, pc, line, atoms };
  return GN_OK;
}

/* The piece and line of row k, and whether it is a row of the atom dump:
 * 0, or -1 when k was not noted. */
static int
row_where(const row_map *a, size_t k, size_t *pc, long *line, int *atoms)
{
  if (k >= a->rows || a->n == 0)
    return -1;
  size_t lo = 0, hi = a->n; /* the last run with k0 <= k */
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (a->run[mid].k0 <= k)
      lo = mid;
    else
      hi = mid;
  }
  *pc = a->run[lo].piece;
  *line = a->run[lo].line0 + (long)(k - a->run[lo].k0);
  *atoms = a->run[lo].atoms;
  return 0;
}

/* The index of particle `id`: gn_snapshot_index's table, direct when the
 * ids are compact (LAMMPS's 1..N: one load, no hash probe per contact end,
 * inline here). */
static size_t
find_id(const gn_snapshot *s, long id)
{
  if (s->lookup_direct && s->lookup_cap) {
    if (id < s->lookup_lo)
      return GN_SNAPSHOT_NO_PARTICLE;
    unsigned long k = (unsigned long)id - (unsigned long)s->lookup_lo;
    return k < s->lookup_cap ? s->lookup[k] : GN_SNAPSHOT_NO_PARTICLE;
  }
  return gn_snapshot_find(s, id);
}

static void
lammps_close(void *st)
{
  lammps_state *L = st;
  if (!L)
    return;
  gn_io_reader_close(&L->inner);
  free(L->inner_path);
  stream_close(&L->atoms);
  stream_close(&L->contacts);
  dhead *hs[2] = { &L->ha, &L->hc };
  for (int k = 0; k < 2; k++) {
    free(hs[k]->npiece);
    free(hs[k]->cols);
    free(hs[k]->colv);
  }
  colmap_free(&L->map);
  free(L->aslot);
  free(L->cslot);
  free(L->acols_planned);
  free(L->ccols_planned);
  free(L->at_a.run);
  free(L->at_c.run);
  free(L->wallv);
  free(L);
}

static void
lammps_locate(void *st, int what, size_t k, gni_io_loc *loc)
{
  lammps_state *L = st;
  const row_map *a = what == GNI_LOC_PARTICLE  ? &L->at_a
                     : what == GNI_LOC_CONTACT ? &L->at_c
                                               : NULL;
  size_t pc;
  long line;
  int atoms;
  if (L->inner && what != GNI_LOC_CONTACT) {
    L->inner->locate(L->inner->state, what, k, loc);
    return;
  }
  if (a && row_where(a, k, &pc, &line, &atoms) == 0) {
    const dstream *d
        = what == GNI_LOC_PARTICLE || atoms ? &L->atoms : &L->contacts;
    loc->file = gni_text_path(d->piece[pc]);
    loc->line = line;
  } else {
    loc->file = gni_text_path(L->atoms.piece[0]);
    loc->line = L->ha.box_line > 0 ? L->ha.box_line : L->ha.line;
  }
}

/* Re-plan when the column line differs from the one planned for. */
static int
columns_changed(char **planned, const dhead *h, gn_errctx *e)
{
  size_t len = 0;
  for (size_t k = 0; k < h->ncol; k++)
    len += strlen(h->colv[k]) + 1;
  char *s = malloc(len + 1);
  if (!s)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  s[0] = '\0';
  char *p = s;
  for (size_t k = 0; k < h->ncol; k++) {
    size_t l = strlen(h->colv[k]);
    memcpy(p, h->colv[k], l);
    p[l] = ' ';
    p += l + 1;
  }
  *p = '\0';
  int changed = !*planned || strcmp(*planned, s) != 0;
  free(*planned);
  *planned = s;
  return changed;
}

/* Field `col` (0-based) of a data line as written: its start and length
 * (for messages that must show the field itself, not its double). */
static int
field_of(char *line, int col, const char **f)
{
  gni_text_line_end(line); /* a row of gni_text_fast_row */
  char *p = gni_text_skip_blanks(line);
  for (int c = 0; c < col && *p; c++)
    p = gni_text_skip_blanks(gni_text_skip_field(p));
  char *q = gni_text_skip_field(p);
  *f = p;
  return (int)(q - p > 40 ? 40 : q - p);
}

/* Keep the wall-contact columns of atom k (id, radius rad) from the row's
 * values v, after checking that they are what fix wall/gran writes: all 0
 * without a contact, else column 8 the atom's radius (to the 6 digits of
 * LAMMPS's default %g). */
static int
keep_walls(lammps_state *L, gni_text *t, size_t k, long id, double rad,
           const double *v, gn_errctx *e)
{
  const atom_plan *a = &L->ap;
  size_t nw = (size_t)a->nwall, need = (k + 1) * nw * WALL_VALS;
  if (need > L->wallv_cap) {
    size_t cap = L->wallv_cap ? 2 * L->wallv_cap : 1024 * WALL_VALS;
    while (cap < need)
      cap *= 2;
    double *p = realloc(L->wallv, cap * sizeof *p);
    if (!p)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    L->wallv = p;
    L->wallv_cap = cap;
  }
  for (size_t q = 0; q < nw; q++) {
    const double *w = v + A_N + WALL_COLS * q;
    const char *c1 = L->ha.colv[a->wslot[q][0]];
    if (w[0] == 0) {
      for (int j = 1; j < WALL_COLS; j++)
        if (w[j] != 0)
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "atom %ld: %s = 0 (no wall contact) but %s = "
                              "%.17g: not the array of fix wall/gran ... "
                              "contacts (--map wall=none reads no wall "
                              "contacts)",
                              id, c1, L->ha.colv[a->wslot[q][j]], w[j]);
    } else if (!(fabs(w[7] - rad) <= 1e-6 * rad)) {
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "atom %ld: %s = %.10g is not its radius %.10g: not "
                          "the array of fix wall/gran ... contacts "
                          "(--map wall=none reads no wall contacts)",
                          id, L->ha.colv[a->wslot[q][7]], w[7], rad);
    }
    double *kept = L->wallv + (k * nw + q) * WALL_VALS;
    kept[0] = w[0] != 0;
    memcpy(kept + 1, w + 1, 6 * sizeof *w);
  }
  return GN_OK;
}

/* The kept wall contacts as contacts of the snapshot (j a wall), after the
 * pair contacts: for atom i, the wall's force f on it; the branch vector
 * l = x_i - p from the wall point p (minimum image); where the contact
 * dump gives them, the tangential part f - (f.n) n (n = l/|l|, the wall's
 * normal), the contact point p and the overlap r_i - |l|. */
static int
add_walls(lammps_state *L, gn_snapshot *s, gn_errctx *e)
{
  size_t nw = (size_t)L->ap.nwall;
  for (size_t k = 0; k < s->n; k++)
    for (size_t q = 0; q < nw; q++) {
      const double *w = L->wallv + (k * nw + q) * WALL_VALS;
      if (w[0] == 0)
        continue;
      size_t m = s->m;
      int rc = gn_snapshot_add_contact(s, k, GN_SNAPSHOT_NO_PARTICLE, w + 1);
      size_t pc = 0;
      long line = 0;
      int atoms;
      row_where(&L->at_a, k, &pc, &line, &atoms);
      if (rc == GN_OK)
        rc = note_row(&L->at_c, m, pc, line, 1);
      if (rc != GN_OK)
        return gn_error_set(e, rc, NULL, 0, "out of memory");
      double *l = s->branch + 3 * m;
      gn_box_min_image(&s->box, s->x + 3 * k, w + 4, l);
      double d = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      if (s->has & GN_SNAPSHOT_HAS_FT) {
        double fn = d > 0 ? (w[1] * l[0] + w[2] * l[1] + w[3] * l[2]) / d : 0;
        for (int a = 0; a < 3; a++)
          s->ft[3 * m + a] = w[1 + a] - (d > 0 ? fn * l[a] / d : 0);
      }
      if (s->has & GN_SNAPSHOT_HAS_CPOINT)
        memcpy(s->cpoint + 3 * m, w + 4, 3 * sizeof *w);
      if (s->has & GN_SNAPSHOT_HAS_DELTA)
        s->delta[m] = s->r[k] - d;
    }
  return GN_OK;
}

static int
read_atoms(lammps_state *L, gn_snapshot *s, gn_errctx *e)
{
  dhead *h = &L->ha;
  int ch = columns_changed(&L->acols_planned, h, e);
  if (ch < 0)
    return ch;
  if (ch) {
    int rc = plan_atoms(h, L->map.wall, &L->ap, &L->aslot, e,
                        gni_text_path(L->atoms.piece[0]));
    if (rc != GN_OK)
      return rc;
    /* omit_species: the type column skipped as an unread one (a field
     * less to parse a row, and no species array) */
    if (L->omit_species && L->ap.slot[A_TYPE] >= 0) {
      L->aslot[L->ap.slot[A_TYPE]] = -1;
      L->ap.slot[A_TYPE] = -1;
      L->ap.has &= ~(unsigned)GN_SNAPSHOT_HAS_SPECIES;
    }
  }
  const atom_plan *a = &L->ap;
  L->at_a.n = L->at_a.rows = 0;
  int rc = gn_snapshot_reserve_particles(s, reserve_rows(&L->atoms, h), a->has);
  if (rc != GN_OK)
    return gn_error_set(e, rc, NULL, 0, "out of memory");
  const gn_box *b = &s->box;
  const double L3[3]
      = { b->hi[0] - b->lo[0], b->hi[1] - b->lo[1], b->hi[2] - b->lo[2] };
  int any_unwrapped = a->unwrapped[0] || a->unwrapped[1] || a->unwrapped[2];
  int has_iflags
      = a->slot[A_IX] >= 0 && a->slot[A_IY] >= 0 && a->slot[A_IZ] >= 0;
  double v[A_N + WALL_COLS * WALL_SETS];
  fast_rows fr = { 1, 0, 0 };
  for (size_t pc = 0; pc < L->atoms.npiece; pc++) {
    gni_text *t = L->atoms.piece[pc];
    for (size_t r = 0;; r++) {
      char *line;
      /* the counted rows straight from the buffer when they can be */
      if (!fast_row(&fr, t, h, pc, r, L->aslot, v, &line)) {
        rc = piece_row(&L->atoms, h, pc, r, s->n, &line, e);
        if (rc == GN_EOF)
          break;
        if (rc != GN_OK)
          return rc;
        if ((rc = parse_row(t, line, h, L->aslot, v, e)) != GN_OK)
          return rc;
      }
      /* ids are read as doubles (LIGGGHTS writes them so): exact below
       * 2^53 (a double 2^53 may be the field 2^53 + 1 rounded) */
      if (!(fabs(v[A_ID]) < 9007199254740992.0)) {
        const char *f;
        int len = field_of(line, a->slot[A_ID], &f);
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "atom id %.*s is not below 2^53 in magnitude (a "
                            "double does not hold it exactly)",
                            len, f);
      }
      long id = (long)v[A_ID];
      if (v[A_ID] != (double)id)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "atom id %.17g is not an integer", v[A_ID]);
      double x[3] = { v[A_X], v[A_Y], v[A_Z] };
      if (a->scaled[0]) {
        double xs = x[0], ys = x[1], zs = x[2];
        x[0] = b->lo[0] + xs * L3[0] + ys * b->xy + zs * b->xz;
        x[1] = b->lo[1] + ys * L3[1] + zs * b->yz;
        x[2] = b->lo[2] + zs * L3[2];
      }
      double rad = a->diameter ? 0.5 * v[A_R] : v[A_R];
      if (!(rad > 0))
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "atom %ld: radius %.17g is not positive", id, rad);
      size_t k = s->n;
      int img[3] = { 0, 0, 0 };
      if (has_iflags)
        for (int d = 0; d < 3; d++) {
          /* checked before the cast: (int) of a double beyond int is UB */
          if (!(fabs(v[A_IX + d]) <= 1e9) || v[A_IX + d] != floor(v[A_IX + d]))
            return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                                gni_text_lineno(t),
                                "atom %ld: image flag %.17g is not an integer "
                                "in [-10^9, 10^9]",
                                id, v[A_IX + d]);
          img[d] = (int)v[A_IX + d];
        }
      if (any_unwrapped) {
        int cnt[3] = { 0, 0, 0 };
        if (wrap(b, x, cnt, a->unwrapped) != 0)
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "atom %ld: unwrapped position more than 10^9 "
                              "boxes away",
                              id);
        if (!has_iflags)
          memcpy(img, cnt, sizeof img);
      }
      if (k < s->n_cap) { /* gn_snapshot_add_particle's stores, no call */
        s->id[k] = id;
        memcpy(s->x + 3 * k, x, sizeof x);
        s->r[k] = rad;
        s->n = k + 1;
      } else if ((rc = gn_snapshot_add_particle(s, id, x, rad)) != GN_OK) {
        return gn_error_set(e, rc, NULL, 0, "out of memory");
      }
      if ((rc = note_row(&L->at_a, k, pc, gni_text_lineno(t), 0)) != GN_OK)
        return gn_error_set(e, rc, NULL, 0, "out of memory");
      if (a->has & GN_SNAPSHOT_HAS_V)
        for (int d = 0; d < 3; d++)
          s->v[3 * k + d] = v[A_VX + d];
      if (a->has & GN_SNAPSHOT_HAS_OMEGA)
        for (int d = 0; d < 3; d++)
          s->omega[3 * k + d] = v[A_WX + d];
      if (a->has & GN_SNAPSHOT_HAS_FORCE)
        for (int d = 0; d < 3; d++)
          s->force[3 * k + d] = v[A_FX + d];
      if (a->has & GN_SNAPSHOT_HAS_IMAGE)
        memcpy(s->image + 3 * k, img, sizeof img);
      if (a->has & GN_SNAPSHOT_HAS_MASS) {
        if (!(v[A_MASS] > 0))
          return gn_error_set(
              e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
              "atom %ld: mass %.17g is not positive", id, v[A_MASS]);
        s->mass[k] = v[A_MASS];
      }
      if (a->has & GN_SNAPSHOT_HAS_SPECIES) {
        if (!(fabs(v[A_TYPE]) <= 1e9) || v[A_TYPE] != floor(v[A_TYPE]))
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "atom %ld: type %.17g is not an integer in "
                              "[-10^9, 10^9]",
                              id, v[A_TYPE]);
        s->species[k] = (int)v[A_TYPE];
      }
      if (a->nwall && (rc = keep_walls(L, t, k, id, rad, v, e)) != GN_OK)
        return rc;
    }
  }
  gn_errctx ie;
  gn_errctx_clear(&ie);
  rc = gn_snapshot_index(s, &ie);
  if (rc != GN_OK) {
    size_t first, second;
    if (rc == GN_EFORMAT && gni_io_find_duplicate(s, &first, &second)) {
      size_t p1 = 0, p2 = 0;
      long l1 = 0, l2 = 0;
      int atoms;
      row_where(&L->at_a, first, &p1, &l1, &atoms);
      row_where(&L->at_a, second, &p2, &l2, &atoms);
      return gn_error_set(e, rc, gni_text_path(L->atoms.piece[p2]), l2,
                          "step %ld: atom id %ld appears twice (first at "
                          "%s:%ld)",
                          h->step, s->id[second],
                          gni_text_path(L->atoms.piece[p1]), l1);
    }
    return gn_error_set(e, rc, gni_text_path(L->atoms.piece[0]), h->line,
                        "step %ld: %s", h->step, ie.msg);
  }
  /* the ids were checked here: the validation need not look again */
  L->owner->ids_distinct = 1;
  return GN_OK;
}

static int
read_contacts(lammps_state *L, gn_snapshot *s, gn_errctx *e)
{
  dhead *h = &L->hc;
  int ch = columns_changed(&L->ccols_planned, h, e);
  if (ch < 0)
    return ch;
  if (ch) {
    int rc = plan_contacts(h, &L->map, &L->cp, &L->cslot, e,
                           gni_text_path(L->contacts.piece[0]));
    if (rc != GN_OK)
      return rc;
  }
  const contact_plan *c = &L->cp;
  L->at_c.n = L->at_c.rows = 0;
  /* streamed (gn_io_reader_next_blocks; not with wall contacts, which
   * are added after the pairs): blocks of `block` contacts, numbered from
   * base on */
  size_t block = L->ap.nwall ? 0 : L->owner->block, base = 0;
  size_t want = reserve_rows(&L->contacts, h);
  L->owner->key_hint = block ? want : 0;
  /* the minimum images of the centres left to gn_state_branch when asked
   * (omit_branch): 24 bytes a contact of fresh pages not cleared; wall
   * contacts, added after the pairs, need the array */
  unsigned has = c->has;
  if (c->slot[K_LX] < 0 && L->omit_branch && !L->ap.nwall)
    has &= ~(unsigned)GN_SNAPSHOT_HAS_BRANCH;
  int rc = gn_snapshot_reserve_contacts(s, block && want > block ? block : want,
                                        has);
  if (rc != GN_OK)
    return gn_error_set(e, rc, NULL, 0, "out of memory");
  double v[K_N];
  /* the total force and no tangential part: f copied (the loop below for
   * the other forms) */
  int f_only = c->mode_f == 0 && c->slot[K_FTX] < 0 && c->slot[K_FNX] < 0;
  size_t nrows = 0; /* rows of the snapshot so far (kept or not) */
  fast_rows fr = { 1, 0, 0 };
  for (size_t pc = 0; pc < L->contacts.npiece; pc++) {
    gni_text *t = L->contacts.piece[pc];
    for (size_t r = 0;; r++, nrows++) {
      char *line;
      if (!fast_row(&fr, t, h, pc, r, L->cslot, v, &line)) {
        rc = piece_row(&L->contacts, h, pc, r, nrows, &line, e);
        if (rc == GN_EOF)
          break;
        if (rc != GN_OK)
          return rc;
        if ((rc = parse_row(t, line, h, L->cslot, v, e)) != GN_OK)
          return rc;
      }
      size_t ij[2];
      for (int q = 0; q < 2; q++) {
        double idv = v[K_ID1 + q];
        if (!(fabs(idv) < 9007199254740992.0)) {
          const char *f;
          int len = field_of(line, c->slot[K_ID1 + q], &f);
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "%s %.*s is not below 2^53 in magnitude (a "
                              "double does not hold it exactly)",
                              keynames[K_ID1 + q], len, f);
        }
        long id = (long)idv;
        if (idv != (double)id)
          return gn_error_set(
              e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
              "%s %.17g is not an integer atom id", keynames[K_ID1 + q], idv);
        ij[q] = find_id(s, id);
        if (ij[q] == GN_SNAPSHOT_NO_PARTICLE)
          return gn_error_set(e, GN_EFORMAT, gni_text_path(t),
                              gni_text_lineno(t),
                              "contact names atom %ld, which is not in the "
                              "atom dump at step %ld",
                              id, h->step);
      }
      size_t i = ij[0], j = ij[1];
      if (c->slot[K_DIST] >= 0 && v[K_DIST] >= s->r[i] + s->r[j])
        continue; /* a neighbour pair, not a contact */
      double f[3], ft[3] = { 0, 0, 0 };
      if (f_only) /* the total force alone (the bench's columns) */
        memcpy(f, v + K_FX, sizeof f);
      else
        for (int d = 0; d < 3; d++) {
          if (c->mode_f == 0) {
            f[d] = v[K_FX + d];
            if (c->slot[K_FTX] >= 0)
              ft[d] = v[K_FTX + d];
            else if (c->slot[K_FNX] >= 0)
              ft[d] = f[d] - v[K_FNX + d];
          } else if (c->mode_f == 1) {
            ft[d] = v[K_FTX + d];
            f[d] = v[K_FNX + d] + ft[d];
          } else {
            f[d] = v[K_FNX + d];
          }
        }
      if (block && s->m == block) {
        if ((rc = gni_io_flush(L->owner, s, e)) != GN_OK)
          return rc;
        base += s->m;
        s->m = 0;
      }
      size_t m = s->m;
      if (m < s->m_cap) { /* gn_snapshot_add_contact's stores, no call */
        s->i[m] = i;
        s->j[m] = j;
        memcpy(s->f + 3 * m, f, sizeof f);
        s->m = m + 1;
      } else if ((rc = gn_snapshot_add_contact(s, i, j, f)) != GN_OK) {
        return gn_error_set(e, rc, NULL, 0, "out of memory");
      }
      if ((rc = note_row(&L->at_c, base + m, pc, gni_text_lineno(t), 0))
          != GN_OK)
        return gn_error_set(e, rc, NULL, 0, "out of memory");
      if (c->has & GN_SNAPSHOT_HAS_FT)
        memcpy(s->ft + 3 * m, ft, sizeof ft);
      if (c->slot[K_LX] >= 0) {
        for (int d = 0; d < 3; d++)
          s->branch[3 * m + d] = v[K_LX + d];
      } else if (has & GN_SNAPSHOT_HAS_BRANCH) {
        gn_box_min_image(&s->box, s->x + 3 * i, s->x + 3 * j,
                         s->branch + 3 * m);
      }
      if (c->has & GN_SNAPSHOT_HAS_CPOINT)
        for (int d = 0; d < 3; d++)
          s->cpoint[3 * m + d] = v[K_CX + d];
      if (c->has & GN_SNAPSHOT_HAS_DELTA)
        s->delta[m] = c->slot[K_DELTA] >= 0 ? v[K_DELTA]
                                            : s->r[i] + s->r[j] - v[K_DIST];
    }
  }
  return GN_OK;
}

/* lammps_next with the particles from L->inner: the snapshot of the
 * particle file and the contacts of the dump local at the same step. */
static int
inner_next(lammps_state *L, gn_snapshot *s, gn_errctx *e)
{
  int rc = read_header(&L->contacts, &L->hc, e);
  if (rc != GN_OK && rc != GN_EOF)
    return rc;
  gni_text *tc = L->contacts.piece[0];
  int ra = gn_io_reader_next(L->inner, s, e);
  if (ra != GN_OK && ra != GN_EOF)
    return ra;
  s->has &= ~(unsigned)GN_SNAPSHOT_HAS_CONTACTS_UNREAD; /* read here */
  if (ra == GN_EOF && rc == GN_EOF)
    return GN_EOF;
  if (ra == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(tc), L->hc.line,
                        "contacts at step %ld, but the particle file %s has "
                        "no snapshot after step %ld",
                        L->hc.step, L->inner_path, L->inner_step);
  L->inner_step = s->step;
  if (rc == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, L->inner_path, 0,
                        "particles at step %ld, but the contact dump %s ends "
                        "at line %ld",
                        s->step, gni_text_path(tc), gni_text_lineno(tc));
  if (s->step != L->hc.step)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(tc), L->hc.line,
                        "timestep %ld, but the particle file %s is at step "
                        "%ld",
                        L->hc.step, L->inner_path, s->step);
  if (s->m > 0)
    return gn_error_set(e, GN_EFORMAT, L->inner_path, 0,
                        "step %ld: the particle file carries contacts of its "
                        "own (read it without --contacts)",
                        s->step);
  /* the inner reader checked that the ids are distinct: only memory can
   * fail here */
  gn_errctx ie;
  gn_errctx_clear(&ie);
  if ((rc = gn_snapshot_index(s, &ie)) != GN_OK)
    return gn_error_set(e, rc, L->inner_path, 0, "step %ld: %s", s->step,
                        ie.msg);
  L->owner->ids_distinct = 1;
  return read_contacts(L, s, e);
}

/* s emptied, with the step, box and time of the atom dump's header */
static void
begin_snapshot(const lammps_state *L, gn_snapshot *s)
{
  gn_snapshot_clear(s);
  s->step = L->ha.step;
  s->box = L->ha.box;
  if (L->ha.has_time) {
    s->time = L->ha.time;
    s->has |= GN_SNAPSHOT_HAS_TIME;
  }
}

/* The snapshot of an atom dump read without its contact dump: the
 * particles, no contact, GN_SNAPSHOT_HAS_CONTACTS_UNREAD. */
static int
next_atoms_only(lammps_state *L, gn_snapshot *s, gn_errctx *e)
{
  begin_snapshot(L, s);
  int rc = read_atoms(L, s, e);
  if (rc == GN_OK)
    s->has |= GN_SNAPSHOT_HAS_CONTACTS_UNREAD;
  return rc;
}

static int
lammps_next(void *st, gn_snapshot *s, gn_errctx *e)
{
  lammps_state *L = st;
  if (L->inner)
    return inner_next(L, s, e);
  int ra = read_header(&L->atoms, &L->ha, e);
  if (ra != GN_OK && ra != GN_EOF)
    return ra;
  if (L->no_contacts)
    return ra == GN_OK ? next_atoms_only(L, s, e) : ra;
  int rc = read_header(&L->contacts, &L->hc, e);
  if (rc != GN_OK && rc != GN_EOF)
    return rc;
  gni_text *ta = L->atoms.piece[0], *tc = L->contacts.piece[0];
  if (ra == GN_EOF && rc == GN_EOF)
    return GN_EOF;
  if (ra == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(tc), L->hc.line,
                        "contacts at step %ld, but the atom dump %s ends at "
                        "line %ld",
                        L->hc.step, gni_text_path(ta), gni_text_lineno(ta));
  if (rc == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(ta), L->ha.line,
                        "atoms at step %ld, but the contact dump %s ends at "
                        "line %ld",
                        L->ha.step, gni_text_path(tc), gni_text_lineno(tc));
  if (L->ha.step != L->hc.step)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(tc), L->hc.line,
                        "timestep %ld, but the atom dump %s:%ld is at "
                        "timestep %ld",
                        L->hc.step, gni_text_path(ta), L->ha.line, L->ha.step);
  begin_snapshot(L, s);
  if ((rc = read_atoms(L, s, e)) != GN_OK)
    return rc;
  if ((rc = read_contacts(L, s, e)) != GN_OK)
    return rc;
  return L->ap.nwall ? add_walls(L, s, e) : GN_OK;
}

/* Both dumps, every piece: the bytes read of all their files. */
static int
lammps_progress(void *st, double *f)
{
  lammps_state *L = st;
  double done = 0, total = 0;
  if (L->inner) {
    /* the mean of the particle file's fraction and the contact dump's */
    double f1, d, t;
    if (gn_io_reader_progress(L->inner, &f1) != GN_OK
        || gni_text_bytes(L->contacts.piece[0], &d, &t) != 0 || !(t > 0))
      return -1;
    *f = 0.5 * (f1 + d / t);
    return 0;
  }
  const dstream *ds[2] = { &L->atoms, &L->contacts };
  for (int q = 0; q < (L->no_contacts ? 1 : 2); q++)
    for (size_t k = 0; k < ds[q]->npiece; k++) {
      double d, t;
      if (gni_text_bytes(ds[q]->piece[k], &d, &t) != 0)
        return -1;
      done += d;
      total += t;
    }
  if (!(total > 0))
    return -1;
  *f = done / total;
  return 0;
}

/* particles: GN_IO_FORMAT_AUTO for the atom dump o->path, else the format
 * of a particle file read by its own reader (contacts from the dump local
 * o->path2 all the same). */
static int
open_common(gn_io_reader *r, const gn_io_reader_opts *o,
            const char *default_preset, gn_io_format particles, gn_errctx *e)
{
  if (!o->path || (!o->path2 && particles != GN_IO_FORMAT_AUTO))
    return gn_error_set(
        e, GN_EINVAL, o->path && strcmp(o->path, "-") ? o->path : "<stdin>", 0,
        "a LAMMPS/LIGGGHTS dump needs the atom dump and the "
        "contact dump (--contacts FILE)");
  lammps_state *L = calloc(1, sizeof *L);
  if (!L)
    return gn_error_set(e, GN_ENOMEM, o->path, 0, "out of memory");
  int rc = GN_OK;
  /* an atom dump alone: its particles, the contacts not read
   * (GN_SNAPSHOT_HAS_CONTACTS_UNREAD); a preset or --map is not needed */
  L->no_contacts = !o->path2;
  const char *preset = o->preset ? o->preset : (o->map ? NULL : default_preset);
  if (L->no_contacts)
    preset = NULL;
  if (!preset && !o->map && !L->no_contacts)
    rc = gn_error_set(e, GN_EINVAL, o->path2, 0,
                      "a dump local names no contact fields: give --preset "
                      "(lammps-hooke, lammps-granular, liggghts) or --map");
  if (rc == GN_OK && preset) {
    const char *pm = NULL;
    for (size_t k = 0; k < sizeof presets / sizeof presets[0]; k++)
      if (!strcmp(presets[k].name, preset))
        pm = presets[k].map;
    if (!pm && !strncmp(preset, "liggghts:", 9))
      pm = preset;
    if (!pm)
      rc = gn_error_set(e, GN_EINVAL, NULL, 0,
                        "unknown preset '%s' (lammps-hooke, lammps-granular, "
                        "liggghts, liggghts:KEYWORD,...)",
                        preset);
    else if (!strncmp(pm, "liggghts:", 9))
      rc = liggghts_map(&L->map, pm + 9, e);
    else
      rc = parse_map(&L->map, pm, "preset", e);
  }
  if (rc == GN_OK && o->map)
    rc = parse_map(&L->map, o->map, "--map", e);
  if (rc == GN_OK && L->no_contacts && L->map.wall
      && strcmp(L->map.wall, "none"))
    rc = gn_error_set(e, GN_EINVAL, o->path, 0,
                      "--map wall=%s: an atom dump without --contacts is "
                      "read without contacts (give the contact dump too)",
                      L->map.wall);
  if (rc == GN_OK && particles != GN_IO_FORMAT_AUTO) {
    if (L->map.wall && strcmp(L->map.wall, "none"))
      rc = gn_error_set(e, GN_EINVAL, o->path, 0,
                        "--map wall=%s: wall contacts come from the columns "
                        "of a LAMMPS atom dump, not from a %s file",
                        L->map.wall, gn_io_format_name(particles));
    gn_io_reader_opts io;
    gn_io_reader_opts_init(&io);
    io.format = particles;
    io.path = o->path;
    if (rc == GN_OK)
      rc = gn_io_reader_open(&L->inner, &io, e);
    if (rc == GN_OK && !(L->inner_path = strdup(o->path)))
      rc = gn_error_set(e, GN_ENOMEM, o->path, 0, "out of memory");
  } else if (rc == GN_OK) {
    rc = stream_open(r, &L->atoms, o->path, "atoms", e);
  }
  if (rc == GN_OK && !L->no_contacts)
    rc = stream_open(r, &L->contacts, o->path2, "contacts", e);
  if (rc != GN_OK) {
    lammps_close(L);
    return rc;
  }
  L->owner = r;
  L->omit_branch = o->omit_branch != 0;
  L->omit_species = o->omit_species != 0;
  return gni_io_reader_set(r, L, lammps_next, lammps_close, lammps_locate,
                           lammps_progress);
}

int
gni_io_lammps_open(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e)
{
  return open_common(r, o, NULL, GN_IO_FORMAT_AUTO, e);
}

int
gni_io_lammps_particles_open(gn_io_reader *r, const gn_io_reader_opts *o,
                             gn_io_format particles, gn_errctx *e)
{
  return open_common(r, o, NULL, particles, e);
}

int
gni_io_liggghts_open(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e)
{
  return open_common(r, o, "liggghts", GN_IO_FORMAT_AUTO, e);
}
