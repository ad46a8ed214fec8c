/* walls.c -- wall contacts from a second local stream: the dump local of
 * LIGGGHTS's `compute wall/gran/local` (gn_io.h, gn_io_walls_*).
 *
 * The file: snapshots of
 *     ITEM: TIMESTEP / step / ITEM: NUMBER OF ENTRIES / n /
 *     ITEM: BOX BOUNDS ... (3 lines) / ITEM: ENTRIES names... / n rows
 * (dump local; one file, not per-processor pieces).  The columns come in
 * LIGGGHTS's fixed order whatever the order of the compute's keywords,
 * as for pair/gran/local (io_impl.h gni_liggghts_layout): pos 6 (the contact
 * point on the wall, then the particle's centre), vel 6, id 3 (mesh id,
 * triangle id, particle id), force 3 (the wall's force on the particle),
 * force_normal 3, force_tangential 3, torque 3, history N, contactArea 1,
 * delta 1 (the overlap), contactPoint 3, heatFlux 1.  Needed: pos, id,
 * force; delta is used when given.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_impl.h"
#include "io/text_impl.h"
#include <granum/gn_io.h>
#include <granum/gn_state.h>

enum { WALL_MAXCOL = 64 };

struct gn_io_walls {
  gni_text *t;
  char *path;
  int col_cp, col_x, col_id, col_f, col_delta, col_fn, col_ft; /* 0-based */
  int need;  /* columns a row must have at least */
  int atend; /* the file is read to its end */
};

static int
walls_layout(gn_io_walls *w, const char *keys, gn_errctx *e)
{
  int start[GNI_LIG_N], end;
  int rc = gni_liggghts_layout(keys, "--walls-keys", start, &end, e);
  if (rc != GN_OK)
    return rc;
  if (start[GNI_LIG_POS] < 0 || start[GNI_LIG_ID] < 0
      || start[GNI_LIG_FORCE] < 0)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "--walls-keys: pos, id and force are needed (the "
                        "contact point, the particle id, the force)");
  if (start[GNI_LIG_DELTA] == -2) /* beyond a history of unknown width */
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "--walls-keys: give history=N (the number of "
                        "history values) to place delta");
  w->col_fn = w->col_ft = -1;
  w->col_cp = start[GNI_LIG_POS]; /* the contact point, then the centre */
  w->col_x = start[GNI_LIG_POS] + 3;
  w->col_id = start[GNI_LIG_ID] + 2; /* mesh, triangle, particle */
  w->col_f = start[GNI_LIG_FORCE];
  w->col_delta = start[GNI_LIG_DELTA];
  w->need = w->col_x + 3;
  if (w->col_id + 1 > w->need)
    w->need = w->col_id + 1;
  if (w->col_f + 3 > w->need)
    w->need = w->col_f + 3;
  if (w->col_delta + 1 > w->need)
    w->need = w->col_delta + 1;
  if (w->need > WALL_MAXCOL)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "--walls-keys: the columns used end at %d, beyond "
                        "the %d read",
                        w->need, WALL_MAXCOL);
  return GN_OK;
}

int
gn_io_walls_open(gn_io_walls **wp, const char *path, const char *keys,
                 gn_errctx *e)
{
  *wp = NULL;
  gn_io_walls *w = calloc(1, sizeof *w);
  if (!w || !(w->path = strdup(path))) {
    free(w);
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  }
  int rc = walls_layout(w, keys ? keys : "pos,vel,id,force", e);
  if (rc == GN_OK)
    rc = gni_text_open(&w->t, path, e);
  if (rc != GN_OK) {
    gn_io_walls_close(&w);
    return rc;
  }
  *wp = w;
  return GN_OK;
}

void
gn_io_walls_close(gn_io_walls **wp)
{
  gn_io_walls *w = *wp;
  if (!w)
    return;
  gni_text_close(&w->t);
  free(w->path);
  free(w);
  *wp = NULL;
}

/* The next line, or an error naming what was expected at the end. */
static int
next_line(gn_io_walls *w, char **line, const char *what, gn_errctx *e)
{
  size_t len;
  int rc = gni_text_line(w->t, line, &len, e);
  if (rc == GN_EOF)
    return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                        "the file ends where %s was expected", what);
  return rc;
}

static int
bad(gn_io_walls *w, gn_errctx *e, const char *msg)
{
  return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t), "%s", msg);
}

int
gn_io_walls_add(gn_io_walls *w, gn_snapshot *s, gn_errctx *e)
{
  char *line;
  size_t len;
  int rc;
  /* the header of the next snapshot: its step must be s's */
  do {
    rc = w->atend ? GN_EOF : gni_text_line(w->t, &line, &len, e);
    if (rc == GN_EOF) {
      w->atend = 1;
      return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                          "no wall snapshot for step %ld (the file ends)",
                          s->step);
    }
    if (rc != GN_OK)
      return rc;
  } while (len == 0);
  if (!gni_text_word_is(line, "ITEM:")
      || !gni_text_word_is(gni_text_skip_blanks(line + 5), "TIMESTEP"))
    return bad(w, e,
               "expected 'ITEM: TIMESTEP' (a LAMMPS/LIGGGHTS dump "
               "local of compute wall/gran/local)");
  long step, n;
  if ((rc = next_line(w, &line, "the timestep", e)) != GN_OK)
    return rc;
  char *p = gni_text_skip_blanks(line);
  if (gni_text_long(&p, &step) != 0)
    return bad(w, e, "the timestep is not an integer");
  if (step != s->step)
    return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                        "wall snapshot of step %ld where the particles' "
                        "snapshot is of step %ld (the files are paired "
                        "snapshot by snapshot)",
                        step, s->step);
  if ((rc = next_line(w, &line, "ITEM: NUMBER OF ENTRIES", e)) != GN_OK)
    return rc;
  if (strncmp(line, "ITEM: NUMBER OF ENTRIES", 23) != 0)
    return bad(w, e, "expected 'ITEM: NUMBER OF ENTRIES'");
  if ((rc = next_line(w, &line, "the number of entries", e)) != GN_OK)
    return rc;
  p = gni_text_skip_blanks(line);
  if (gni_text_long(&p, &n) != 0 || n < 0)
    return bad(w, e, "the number of entries is not an integer >= 0");
  if ((rc = next_line(w, &line, "ITEM: BOX BOUNDS", e)) != GN_OK)
    return rc;
  if (strncmp(line, "ITEM: BOX BOUNDS", 16) != 0)
    return bad(w, e, "expected 'ITEM: BOX BOUNDS'");
  for (int k = 0; k < 3; k++)
    if ((rc = next_line(w, &line, "the box bounds", e)) != GN_OK)
      return rc;
  if ((rc = next_line(w, &line, "ITEM: ENTRIES", e)) != GN_OK)
    return rc;
  if (strncmp(line, "ITEM: ENTRIES", 13) != 0)
    return bad(w, e, "expected 'ITEM: ENTRIES'");
  size_t ncol = gni_text_count_fields(line + 13);
  if (ncol < (size_t)w->need)
    return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                        "%zu columns, the keywords of --walls-keys need %d",
                        ncol, w->need);
  /* the snapshot's own id table (the LAMMPS and native readers built it;
   * gn_snapshot_clear drops a table of an earlier snapshot: the HDF5, H5MD
   * and MercuryDPM readers' second snapshot looked its ids up in the
   * first's before) */
  if (s->lookup_cap == 0 && (rc = gn_snapshot_index(s, e)) != GN_OK)
    return rc;
  /* the pair contacts' branch vectors stored (the same values gn_state
   * takes from positions or contact points), so that the walls' can be */
  size_t m0 = s->m;
  int had_branch = (s->has & GN_SNAPSHOT_HAS_BRANCH) != 0;
  double l[3];
  if ((rc = gn_snapshot_reserve_contacts(s, m0 + (size_t)n,
                                         s->has | GN_SNAPSHOT_HAS_BRANCH))
      != GN_OK)
    return gn_error_set(e, rc, w->path, 0, "out of memory");
  if (!had_branch) {
    s->has &= ~(unsigned)GN_SNAPSHOT_HAS_BRANCH;
    for (size_t c = 0; c < m0; c++) {
      gn_state_branch(s, c, l);
      memcpy(s->branch + 3 * c, l, sizeof l);
    }
    s->has |= GN_SNAPSHOT_HAS_BRANCH;
  }
  double v[WALL_MAXCOL];
  for (long r = 0; r < n; r++) {
    if ((rc = next_line(w, &line, "a wall contact row", e)) != GN_OK)
      return rc;
    p = gni_text_skip_blanks(line);
    int k = 0;
    for (; k < w->need && *p; k++) {
      int st = gni_text_double_row(&p, &v[k]);
      if (st != 0 || !(fabs(v[k]) <= 1e100))
        return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                            "column %d is not a finite number within "
                            "+-1e100",
                            k + 1);
      p = gni_text_skip_blanks(p);
    }
    if (k < w->need)
      return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                          "%d columns, %d needed", k, w->need);
    double idv = v[w->col_id];
    if (idv != floor(idv) || fabs(idv) > 9007199254740992.0)
      return bad(w, e, "the particle id is not an integer");
    size_t i = gn_snapshot_find(s, (long)idv);
    if (i == GN_SNAPSHOT_NO_PARTICLE)
      return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                          "particle %ld is not in the snapshot of step %ld",
                          (long)idv, s->step);
    /* the particle's centre of the row is the snapshot's (the same step):
     * within half its radius */
    double dx[3];
    gn_box_min_image(&s->box, v + w->col_x, s->x + 3 * i, dx);
    if (!(sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]) <= 0.5 * s->r[i]))
      return gn_error_set(e, GN_EFORMAT, w->path, gni_text_lineno(w->t),
                          "particle %ld is at %g %g %g here but at %g %g %g "
                          "in the particles' snapshot of step %ld",
                          (long)idv, v[w->col_x], v[w->col_x + 1],
                          v[w->col_x + 2], s->x[3 * i], s->x[3 * i + 1],
                          s->x[3 * i + 2], s->step);
    size_t m = s->m;
    if ((rc
         = gn_snapshot_add_contact(s, i, GN_SNAPSHOT_NO_PARTICLE, v + w->col_f))
        != GN_OK)
      return gn_error_set(e, rc, w->path, 0, "out of memory");
    const double *cp = v + w->col_cp;
    gn_box_min_image(&s->box, s->x + 3 * i, cp, l);
    memcpy(s->branch + 3 * m, l, sizeof l);
    double d = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    if (!(d > 0))
      return bad(w, e,
                 "the contact point is the particle's centre: no "
                 "branch vector");
    const double *f = v + w->col_f;
    if (s->has & GN_SNAPSHOT_HAS_FT) {
      double fn = (f[0] * l[0] + f[1] * l[1] + f[2] * l[2]) / d;
      for (int a = 0; a < 3; a++)
        s->ft[3 * m + a] = f[a] - fn * l[a] / d;
    }
    if (s->has & GN_SNAPSHOT_HAS_CPOINT)
      memcpy(s->cpoint + 3 * m, cp, 3 * sizeof *cp);
    if (s->has & GN_SNAPSHOT_HAS_DELTA)
      s->delta[m] = w->col_delta >= 0 ? v[w->col_delta] : s->r[i] - d;
    if (s->has & GN_SNAPSHOT_HAS_DELTA_T)
      s->delta_t[m] = 0; /* not dumped by wall/gran/local */
    if (s->has & GN_SNAPSHOT_HAS_NORMAL)
      for (int a = 0; a < 3; a++)
        s->normal[3 * m + a] = l[a] / d;
  }
  return GN_OK;
}
