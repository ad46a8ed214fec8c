/* io_mercury.c -- MercuryDPM .data (particles) + .fstat (contacts)
 * (granum-dump(5), MERCURYDPM).
 *
 * .data, per step: a header "N time xmin ymin zmin xmax ymax zmax", then N
 * lines "x y z vx vy vz r alpha beta gamma wx wy wz species" (3-D; the 2-D
 * form "N time xmin ymin xmax ymax" + "x y vx vy r alpha wz species" is
 * read too, with z = 0).  Particle k of a step (0-based) has index k: the
 * .fstat refers to particles by this index, and it becomes the id.
 *
 * .fstat, per step: three '#' lines ("# time 0", "# xmin ymin zmin xmax
 * ymax zmax", "# rmin rmax ..."), then one line per contact side
 * "time i j cx cy cz delta deltat fn ft nx ny nz tx ty tz".  Checked against
 * MercuryDPM's BaseInteraction::writeToFStat and setFStatData: a
 * particle-particle contact is written twice, "P I ... n t" and
 * "I P ... -n -t", n the unit normal from the second particle to the first;
 * the force on the first is fn n + ft t, and the centres are
 * r_i + r_j - delta apart along n.  A wall contact is written once, with
 * j = -(wall index) - 1 and n, t printed with a flipped sign (an old
 * MercuryDPM convention its own reader undoes): the force on the particle
 * is -(fn n + ft t).  Lines whose particle is fixed are not written by
 * MercuryDPM.
 *
 * Here: the force f on i, its tangential part ft t, the contact point, the
 * overlaps; the branch vector (r_i + r_j - delta) n (exact across periodic
 * boundaries, which MercuryDPM does not record in these files), and for a
 * wall contact x_i - c (from the contact point to the centre).  Each pair
 * is kept once, from the first line that names it (the format lists both
 * sides; gn_io_reader_opts.dedup is about pairs listed again beyond that and
 * does not apply here).  Steps are matched by time (relative 1e-9).
 *
 * The .data alone (no .fstat): its particles, each snapshot marked
 * GN_SNAPSHOT_HAS_CONTACTS_UNREAD (the contacts unknown, not none), as a LAMMPS
 * atom dump without its dump local.
 */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_impl.h"
#include "io/text_impl.h"

typedef struct {
  gni_text *data, *fstat;
  int dedup;
  long count;
  uint64_t *seen; /* open-addressing set of pairs (dedup) */
  size_t seen_cap;
  long dline;  /* the .data header line of the snapshot */
  long *cline; /* the .fstat line of each kept contact */
  size_t cline_cap;
} mercury_state;

static void
mercury_locate(void *st, int what, size_t k, gni_io_loc *loc)
{
  mercury_state *M = st;
  if (what == GNI_LOC_CONTACT && M->fstat && k < M->cline_cap) {
    loc->file = gni_text_path(M->fstat);
    loc->line = M->cline[k];
  } else {
    loc->file = gni_text_path(M->data);
    /* particle k is the k-th line after the header (no blank lines) */
    loc->line = M->dline + (what == GNI_LOC_PARTICLE ? (long)k + 1 : 0);
  }
}

static void
mercury_close(void *st)
{
  mercury_state *M = st;
  if (!M)
    return;
  gni_text_close(&M->data);
  gni_text_close(&M->fstat);
  free(M->seen);
  free(M->cline);
  free(M);
}

/* Parse up to `max` numbers of a line; returns how many (-1: a field is
 * not a number, -2: non-finite), *bad the offending field. */
static int
parse_numbers(char *line, double *v, int max, char **bad)
{
  char *p = gni_text_skip_blanks(line);
  int n = 0;
  while (*p) {
    if (n == max)
      return max + 1;
    *bad = p;
    int rc = gni_text_double(&p, &v[n]);
    if (rc)
      return rc == GNI_TEXT_NONFINITE ? -2 : -1;
    n++;
    p = gni_text_skip_blanks(p);
  }
  return n;
}

static int
field_error(gni_text *t, int rc, char *bad, gn_errctx *e)
{
  char *end = gni_text_skip_field(bad);
  return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                      "%s field '%.*s'",
                      rc == -2 ? "non-finite" : "non-numeric",
                      (int)(end - bad > 40 ? 40 : end - bad), bad);
}

/* The first line of a step of either file: its next content line, and
 * that line's number into *hline. */
static int
step_line(gni_text *t, char **line, long *hline, gn_errctx *e)
{
  int rc = gni_text_next_content(t, line, 0, e);
  if (rc == GN_OK)
    *hline = gni_text_lineno(t);
  return rc;
}

/* The .data step whose header is `line` (line hline). */
static int
read_data(mercury_state *M, gn_snapshot *s, char *line, long hline,
          gn_errctx *e)
{
  gni_text *t = M->data;
  char *bad = NULL;
  double h[8];
  int rc, n = parse_numbers(line, h, 8, &bad);
  if (n < 0)
    return field_error(t, n, bad, e);
  int dim = n == 8 ? 3 : n == 6 ? 2 : 0;
  if (!dim || !(h[0] >= 0 && h[0] <= 1e15) || h[0] != floor(h[0]))
    return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                        "expected a step header 'N time xmin ymin zmin xmax "
                        "ymax zmax', found %d fields",
                        n);
  size_t np = (size_t)h[0];
  s->time = h[1];
  s->has |= GN_SNAPSHOT_HAS_TIME;
  for (int k = 0; k < 3; k++) {
    s->box.lo[k] = k < dim ? h[2 + k] : 0;
    s->box.hi[k] = k < dim ? h[2 + dim + k] : 0;
  }
  unsigned has
      = GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_OMEGA | GN_SNAPSHOT_HAS_SPECIES;
  /* the count is the file's: reserve no more than a first chunk (the
   * arrays grow as the lines come) */
  if ((rc = gn_snapshot_reserve_particles(s, np < 4096 ? np : 4096, has))
      != GN_OK)
    return gn_error_set(e, rc, NULL, 0, "out of memory");
  int ncol = dim == 3 ? 14 : 8;
  double v[15];
  for (size_t k = 0; k < np; k++) {
    rc = gni_text_line(t, &line, &(size_t){ 0 }, e);
    if (rc == GN_EOF || (rc == GN_OK && *gni_text_skip_blanks(line) == '\0'))
      return gn_error_set(
          e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
          "truncated step: the header at line %ld announces "
          "%zu particles, %s after %zu",
          hline, np, rc == GN_EOF ? "the file ends" : "a blank line comes", k);
    if (rc != GN_OK)
      return rc;
    n = parse_numbers(line, v, ncol, &bad);
    if (n < 0)
      return field_error(t, n, bad, e);
    if (n != ncol)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "%d fields, a %d-D particle line has %d", n, dim,
                          ncol);
    double x[3], vel[3], w[3], r, sp;
    if (dim == 3) {
      memcpy(x, v, sizeof x);
      memcpy(vel, v + 3, sizeof vel);
      r = v[6];
      memcpy(w, v + 10, sizeof w);
      sp = v[13];
    } else {
      x[0] = v[0], x[1] = v[1], x[2] = 0;
      vel[0] = v[2], vel[1] = v[3], vel[2] = 0;
      r = v[4];
      w[0] = w[1] = 0, w[2] = v[6];
      sp = v[7];
    }
    if (!(r > 0))
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "particle %zu: radius %.17g is not positive", k, r);
    if (!(fabs(sp) <= 1e9) || sp != floor(sp))
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "particle %zu: species %.17g is not an integer in "
                          "[-10^9, 10^9]",
                          k, sp);
    if ((rc = gn_snapshot_add_particle(s, (long)k, x, r)) != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "out of memory");
    memcpy(s->v + 3 * k, vel, sizeof vel);
    memcpy(s->omega + 3 * k, w, sizeof w);
    s->species[k] = (int)sp;
  }
  return GN_OK;
}

/* dedup set of unordered pairs (i < j packed in 64 bits) */
static int
seen_reset(mercury_state *M, size_t m)
{
  size_t cap = 64;
  while (cap < 2 * m + 2)
    cap *= 2;
  if (cap > M->seen_cap) {
    uint64_t *p = realloc(M->seen, cap * sizeof *p);
    if (!p)
      return GN_ENOMEM;
    M->seen = p;
    M->seen_cap = cap;
  }
  memset(M->seen, 0xff, M->seen_cap * sizeof *M->seen);
  return GN_OK;
}

/* 1 when the pair was seen before (else inserted). */
static int
seen_check(mercury_state *M, uint64_t key)
{
  size_t mask = M->seen_cap - 1;
  uint64_t z = key * 0x9e3779b97f4a7c15u;
  size_t h = (size_t)(z >> 20) & mask;
  while (M->seen[h] != UINT64_MAX) {
    if (M->seen[h] == key)
      return 1;
    h = (h + 1) & mask;
  }
  M->seen[h] = key;
  return 0;
}

/* The .fstat step whose first '#' line is `line`. */
static int
read_fstat(mercury_state *M, gn_snapshot *s, char *line, double *time,
           gn_errctx *e)
{
  gni_text *t = M->fstat;
  char *bad = NULL;
  double h[8];
  int rc;
  for (int k = 0; k < 3; k++) {
    if (k > 0) {
      rc = gni_text_line(t, &line, &(size_t){ 0 }, e);
      if (rc == GN_EOF)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "truncated step: the file ends in the three '#' "
                            "lines of a step");
      if (rc != GN_OK)
        return rc;
    }
    char *p = gni_text_skip_blanks(line);
    if (*p != '#')
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "expected the '#' line %d of a step, found "
                          "'%.40s'",
                          k + 1, line);
    if (k == 0) {
      int n = parse_numbers(p + 1, h, 8, &bad);
      if (n < 0)
        return field_error(t, n, bad, e);
      if (n < 1)
        return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                            "expected '# time ...'");
      *time = h[0];
    }
  }
  if (M->dedup && (rc = seen_reset(M, 1024)) != GN_OK)
    return gn_error_set(e, rc, NULL, 0, "out of memory");
  unsigned has = GN_SNAPSHOT_HAS_FT | GN_SNAPSHOT_HAS_BRANCH
                 | GN_SNAPSHOT_HAS_CPOINT | GN_SNAPSHOT_HAS_DELTA
                 | GN_SNAPSHOT_HAS_DELTA_T;
  if ((rc = gn_snapshot_reserve_contacts(s, 0, has)) != GN_OK)
    return gn_error_set(e, rc, NULL, 0, "out of memory");
  for (;;) {
    rc = gni_text_line(t, &line, &(size_t){ 0 }, e);
    if (rc == GN_EOF)
      break;
    if (rc != GN_OK)
      return rc;
    char *p = gni_text_skip_blanks(line);
    if (*p == '\0')
      continue;
    if (*p == '#') {
      gni_text_unget(t);
      break;
    }
    double v[17];
    int n = parse_numbers(line, v, 16, &bad);
    if (n < 0)
      return field_error(t, n, bad, e);
    if (n != 16)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "%d fields, a contact line has 16 (time i j cx cy cz "
                          "delta deltat fn ft nx ny nz tx ty tz)",
                          n > 16 ? 17 : n);
    double di = v[1], dj = v[2];
    if (di != floor(di) || dj != floor(dj) || di < 0 || di >= (double)s->n
        || dj >= (double)s->n)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "contact %.17g %.17g: no such particle in the .data "
                          "step (%zu particles, indices from 0)",
                          di, dj, s->n);
    size_t i = (size_t)di;
    int wall = dj < 0;
    size_t j = wall ? GN_SNAPSHOT_NO_PARTICLE : (size_t)dj;
    if (!wall && j == i)
      return gn_error_set(e, GN_EFORMAT, gni_text_path(t), gni_text_lineno(t),
                          "contact of particle %zu with itself", i);
    if (M->dedup && !wall) {
      if (2 * (s->m + 1) >= M->seen_cap) { /* grow and re-insert */
        size_t old = M->seen_cap;
        if ((rc = seen_reset(M, 2 * old)) != GN_OK)
          return gn_error_set(e, rc, NULL, 0, "out of memory");
        for (size_t c = 0; c < s->m; c++)
          if (s->j[c] != GN_SNAPSHOT_NO_PARTICLE) {
            size_t a = s->i[c] < s->j[c] ? s->i[c] : s->j[c];
            size_t b = s->i[c] ^ s->j[c] ^ a;
            seen_check(M, ((uint64_t)a << 32) | b);
          }
      }
      size_t a = i < j ? i : j, b = i ^ j ^ a;
      if (seen_check(M, ((uint64_t)a << 32) | b))
        continue;
    }
    double sg = wall ? -1.0 : 1.0;
    double f[3], ft[3];
    for (int d = 0; d < 3; d++) {
      ft[d] = sg * v[9] * v[13 + d] + 0.0; /* + 0.0: no -0 */
      f[d] = sg * v[8] * v[10 + d] + ft[d] + 0.0;
    }
    size_t c = s->m;
    if (c >= M->cline_cap) {
      size_t cap = M->cline_cap ? 2 * M->cline_cap : 1024;
      long *nl = realloc(M->cline, cap * sizeof *nl);
      if (!nl)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      M->cline = nl;
      M->cline_cap = cap;
    }
    M->cline[c] = gni_text_lineno(t);
    if ((rc = gn_snapshot_add_contact(s, i, j, f)) != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "out of memory");
    memcpy(s->ft + 3 * c, ft, sizeof ft);
    memcpy(s->cpoint + 3 * c, v + 3, 3 * sizeof *v);
    s->delta[c] = v[6];
    s->delta_t[c] = v[7];
    for (int d = 0; d < 3; d++)
      s->branch[3 * c + d] = wall ? s->x[3 * i + d] - v[3 + d]
                                  : (s->r[i] + s->r[j] - v[6]) * v[10 + d];
  }
  return GN_OK;
}

static int
mercury_next(void *st, gn_snapshot *s, gn_errctx *e)
{
  mercury_state *M = st;
  gn_snapshot_clear(s);
  long dline = 0, fline = 0;
  char *line;
  int rd = step_line(M->data, &line, &dline, e);
  if (rd == GN_OK)
    rd = read_data(M, s, line, dline, e);
  M->dline = dline;
  if (rd != GN_OK && rd != GN_EOF)
    return rd;
  if (!M->fstat) { /* the .data alone: its particles, contacts not read */
    if (rd == GN_EOF)
      return GN_EOF;
    s->has |= GN_SNAPSHOT_HAS_CONTACTS_UNREAD;
    s->step = M->count++;
    return GN_OK;
  }
  double tf = 0;
  int rf = step_line(M->fstat, &line, &fline, e);
  if (rd == GN_EOF) {
    if (rf == GN_EOF)
      return GN_EOF;
    if (rf != GN_OK)
      return rf;
    return gn_error_set(
        e, GN_EFORMAT, gni_text_path(M->fstat), gni_text_lineno(M->fstat),
        "a contact step, but the .data file %s ends at line %ld",
        gni_text_path(M->data), gni_text_lineno(M->data));
  }
  if (rf == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, gni_text_path(M->data), dline,
                        "a particle step at time %.17g, but the .fstat file "
                        "%s ends at line %ld",
                        s->time, gni_text_path(M->fstat),
                        gni_text_lineno(M->fstat));
  if (rf == GN_OK)
    rf = read_fstat(M, s, line, &tf, e);
  if (rf != GN_OK)
    return rf;
  if (fabs(tf - s->time) > 1e-9 * fmax(fabs(tf), fabs(s->time)))
    return gn_error_set(e, GN_EFORMAT, gni_text_path(M->fstat), fline,
                        "time %.17g, but the .data file %s:%ld is at time "
                        "%.17g",
                        tf, gni_text_path(M->data), dline, s->time);
  s->step = M->count++;
  return GN_OK;
}

static int
mercury_progress(void *st, double *f)
{
  mercury_state *M = st;
  double d1, t1, d2, t2;
  if (gni_text_bytes(M->data, &d1, &t1) != 0)
    return -1;
  if (!M->fstat) {
    *f = d1 / t1;
    return 0;
  }
  if (gni_text_bytes(M->fstat, &d2, &t2) != 0)
    return -1;
  *f = (d1 + d2) / (t1 + t2);
  return 0;
}

int
gni_io_mercury_open(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e)
{
  /* the .data without its .fstat (path2 NULL): the particles, every
   * snapshot marked GN_SNAPSHOT_HAS_CONTACTS_UNREAD (as a LAMMPS atom dump
   * alone) */
  if (!o->path)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "MercuryDPM needs the .data file (and the .fstat "
                        "file, --contacts FILE, for the contacts)");
  mercury_state *M = calloc(1, sizeof *M);
  if (!M)
    return gn_error_set(e, GN_ENOMEM, o->path, 0, "out of memory");
  M->dedup = 1; /* the format's two sides of a pair: one kept */
  int rc = gni_io_text_open(r, o->path, &M->data, e);
  if (rc == GN_OK && o->path2)
    rc = gni_text_open(&M->fstat, o->path2, e);
  if (rc != GN_OK) {
    mercury_close(M);
    return rc;
  }
  return gni_io_reader_set(r, M, mercury_next, mercury_close, mercury_locate,
                           mercury_progress);
}
