/* test-io-mercury.c -- the MercuryDPM .data/.fstat reader
 * (lib/io/mercury.c) on hand-made files whose every value is known, and
 * the bad-input cases.
 *
 * The files follow MercuryDPM's writer (DPMBase::writeFstatHeader,
 * BaseInteraction::writeToFStat): a pair written twice ("0 1 ... n t" and
 * "1 0 ... -n -t", n from the second particle to the first), a wall
 * contact written once with j = -1 and n, t flipped.  Reference values by
 * hand: force on 0 = fn n + ft t = 2 (-1,0,0) + 0.5 (0,1,0); branch
 * (r0 + r1 - delta) n = 0.9 (-1,0,0) = x0 - x1; wall force on 2 =
 * -(3 (0,0,-1)) = (0,0,3), branch x2 - c = (0,0,0.45).
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <granum/gn_io.h>
#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

static char dir[256];

static const char *
tmp(const char *name)
{
  return tu_path(dir, name);
}

#define DATA1                                                                  \
  "3 0.5 -1 -1 -1 2 2 6\n"                                                     \
  "0 0 0 1 2 3 0.5 0 0 0 0.1 0.2 0.3 0\n"                                      \
  "0.9 0 0 0 0 0 0.5 0 0 0 0 0 0 1\n"                                          \
  "0 0 5 0 0 0 0.5 0 0 0 0 0 0 2\n"
#define DATA2                                                                  \
  "3 1 -1 -1 -1 2 2 6\n"                                                       \
  "0 0 0 0 0 0 0.5 0 0 0 0 0 0 0\n"                                            \
  "1.5 0 0 0 0 0 0.5 0 0 0 0 0 0 1\n"                                          \
  "0 0 5 0 0 0 0.5 0 0 0 0 0 0 2\n"
#define FHEAD(t) "# " #t " 0\n# -1 -1 -1 2 2 6\n# 0.5 0.5 0.5 0.5 0.5 0.5\n"
#define FSTAT1                                                                 \
  FHEAD(0.5)                                                                   \
  "0.5 0 1 0.45 0 0 0.1 0.01 2.0 0.5 -1 0 0 0 1 0\n"                           \
  "0.5 1 0 0.45 0 0 0.1 0.01 2.0 0.5 1 0 0 0 -1 0\n"                           \
  "0.5 2 -1 0 0 4.55 0.1 0 3.0 0 0 0 -1 0 0 0\n"
#define FSTAT2 FHEAD(1)

static int
open_m(gn_io_reader **r, const char *d, const char *f, int dedup, gn_errctx *e)
{
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = d;
  o.path2 = f; /* format from the .data / .fstat names */
  o.dedup = dedup;
  tu_put(tmp("x.data"), "");
  return gn_io_reader_open(r, &o, e);
}

static void
good(void)
{
  tu_put(tmp("m.data"), DATA1 DATA2);
  tu_put(tmp("m.fstat"), FSTAT1 FSTAT2);
  for (int dedup = 1; dedup >= 0; dedup--) {
    gn_io_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = open_m(&r, tmp("m.data"), tmp("m.fstat"), dedup, &e);
    if (rc == GN_OK)
      rc = gn_io_reader_next(r, &s, &e);
    if (!tap_ok(rc == GN_OK, "dedup %d: first step read (%s)", dedup, e.msg))
      return;
    if (dedup) {
      tap_ok(s.n == 3 && s.step == 0 && s.time == 0.5 && s.box.lo[0] == -1
                 && s.box.hi[2] == 6 && s.id[2] == 2 && s.r[1] == 0.5
                 && s.x[3] == 0.9 && s.v[2] == 3 && s.omega[1] == 0.2
                 && s.species[2] == 2 && !s.box.periodic[0],
             "step 0: 3 particles, time 0.5, box, ids = indices, v, omega, "
             "species");
      tap_ok(s.m == 2, "step 0: the pair kept once, plus the wall: %zu", s.m);
    } else {
      /* the two sides are the format's: one kept whatever dedup says */
      tap_ok(s.m == 2,
             "dedup off: the pair still kept once (the format "
             "lists both sides), plus the wall: %zu",
             s.m);
    }
    if (s.m >= 2) {
      tap_ok(s.i[0] == 0 && s.j[0] == 1 && s.f[0] == -2 && s.f[1] == 0.5
                 && s.f[2] == 0 && s.ft[0] == 0 && s.ft[1] == 0.5,
             "dedup %d: force on 0 by 1 = fn n + ft t = (-2, 0.5, 0)", dedup);
      tap_ok(fabs(s.branch[0] + 0.9) < 1e-15 && s.branch[1] == 0
                 && s.branch[2] == 0 && s.delta[0] == 0.1
                 && s.delta_t[0] == 0.01 && s.cpoint[0] == 0.45,
             "dedup %d: branch (r0 + r1 - delta) n = x0 - x1 = (-0.9,0,0); "
             "overlaps, contact point",
             dedup);
      size_t w = s.m - 1;
      tap_ok(s.i[w] == 2 && s.j[w] == GN_SNAPSHOT_NO_PARTICLE
                 && s.f[3 * w + 2] == 3 && s.f[3 * w] == 0
                 && fabs(s.branch[3 * w + 2] - 0.45) < 1e-15,
             "dedup %d: wall contact j = -1: force -(fn n) = (0,0,3), branch "
             "x - c = (0,0,0.45)",
             dedup);
    }
    rc = gn_io_reader_next(r, &s, &e);
    if (dedup)
      tap_ok(rc == GN_OK && s.step == 1 && s.time == 1 && s.m == 0
                 && s.x[3] == 1.5,
             "step 1: time 1, zero contacts (%s)", e.msg);
    rc = gn_io_reader_next(r, &s, &e);
    if (dedup)
      tap_ok(rc == GN_EOF, "then end of input");
    gn_io_reader_close(&r);
    gn_snapshot_free(&s);
  }
  /* an empty step (N = 0, no contacts) is refused, as by every reader
   * (issue 9: convert and state take and refuse the same inputs) */
  {
    tu_put(tmp("e.data"), "0 0 0 0 0 1 1 1\n");
    tu_put(tmp("e.fstat"), FHEAD(0));
    gn_io_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = open_m(&r, tmp("e.data"), tmp("e.fstat"), 1, &e), rc2 = rc;
    if (rc == GN_OK) {
      rc = gn_io_reader_next(r, &s, &e);
      rc2 = gn_io_reader_next(r, &s, &e);
      gn_io_reader_close(&r);
    }
    tap_ok(rc == GN_EFORMAT && strstr(e.msg, "empty snapshot: no particles")
               && e.line == 1 && rc2 == GN_EFORMAT,
           "an empty step is refused at its header line (%s)", e.msg);
    gn_snapshot_free(&s);
  }
  /* 2-D .data */
  tu_put(tmp("m2.data"),
         "2 0 -1 -1 2 2\n0 0 0 0 0.5 0 0 0\n0.9 0 0 0 0.5 0 1 1\n");
  tu_put(tmp("m2.fstat"), FHEAD(0) "0 0 1 0.45 0 0 0.1 0 2 0 -1 0 0 0 0 0\n");
  gn_io_reader *r;
  gn_errctx e;
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = open_m(&r, tmp("m2.data"), tmp("m2.fstat"), 1, &e);
  if (rc == GN_OK) {
    rc = gn_io_reader_next(r, &s, &e);
    gn_io_reader_close(&r);
  }
  tap_ok(rc == GN_OK && s.n == 2 && s.x[5] == 0 && s.omega[5] == 1 && s.m == 1
             && s.f[0] == -2,
         "2-D .data (z = 0, omega_z) (%s)", e.msg);
  gn_snapshot_free(&s);
}

typedef struct {
  const char *name, *data, *fstat, *file;
  long line;
  const char *msg;
} bad_case;

static void
bad(void)
{
  static const bad_case cases[] = {
    { "wrong column count in .data", "1 0 0 0 0 1 1 1\n0 0 0 0 0 0 0.5\n",
      FHEAD(0), "d", 2, "7 fields, a 3-D particle line has 14" },
    { "wrong column count in .fstat", DATA1,
      FHEAD(0.5) "0.5 0 1 0.45 0 0 0.1 0.01 2.0 0.5 -1 0 0 0 1\n", "f", 4,
      "15 fields, a contact line has 16" },
    { "non-numeric field", DATA1,
      FHEAD(0.5) "0.5 0 1 0.45 0 0 0.1 0.01 2.0 x 1 0 0 0 1 0\n", "f", 4,
      "non-numeric field 'x'" },
    { "NaN force", DATA1,
      FHEAD(0.5) "0.5 0 1 0.45 0 0 0.1 0.01 nan 0.5 -1 0 0 0 1 0\n", "f", 4,
      "non-finite field 'nan'" },
    { "Inf position", "1 0 0 0 0 1 1 1\ninf 0 0 0 0 0 0.5 0 0 0 0 0 0 0\n",
      FHEAD(0), "d", 2, "non-finite field 'inf'" },
    { "contact naming a particle not in .data", DATA1,
      FHEAD(0.5) "0.5 0 7 0.45 0 0 0.1 0.01 2 0.5 -1 0 0 0 1 0\n", "f", 4,
      "contact 0 7: no such particle" },
    { "truncated last .data step",
      DATA1 "3 1 -1 -1 -1 2 2 6\n0 0 0 0 0 0 0.5 0 0 0 0 0 0 0\n",
      FSTAT1 FSTAT2, "d", 6,
      "truncated step: the header at line 5 announces 3" },
    { "truncated .fstat header", DATA1 DATA2, FSTAT1 "# 1 0\n", "f", 7,
      "truncated step" },
    { "mismatched times", DATA1, FHEAD(0.75), "f", 1,
      "time 0.75, but the .data file" },
    { ".fstat ends first", DATA1 DATA2, FSTAT1, "d", 5,
      "a particle step at time 1, but the .fstat file" },
    { "not a .data header", "hello\n", FHEAD(0), "d", 1,
      "non-numeric field 'hello'" },
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    const bad_case *c = &cases[k];
    tu_put(tmp("b.data"), c->data);
    tu_put(tmp("b.fstat"), c->fstat);
    gn_io_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = open_m(&r, tmp("b.data"), tmp("b.fstat"), 1, &e), last = GN_OK;
    while (rc == GN_OK && (last = gn_io_reader_next(r, &s, &e)) == GN_OK)
      ;
    if (rc == GN_OK)
      gn_io_reader_close(&r);
    const char *want = c->file[0] == 'd' ? tmp("b.data") : tmp("b.fstat");
    int ok = rc == GN_OK && last == GN_EFORMAT && !strcmp(e.file, want)
             && e.line == c->line && strstr(e.msg, c->msg);
    tap_ok(ok, "bad input, %s: %s:%ld: %s", c->name,
           strrchr(e.file, '/') ? strrchr(e.file, '/') + 1 : e.file, e.line,
           e.msg);
    if (!ok)
      tap_diag("expected %s:%ld: ...%s...", c->file, c->line, c->msg);
    gn_snapshot_free(&s);
  }
}

/* The .data without its .fstat (path2 NULL, the format from the name): the
 * particles of each step as with it, no contact, every snapshot marked
 * GN_SNAPSHOT_HAS_CONTACTS_UNREAD (the reader before this change refused the
 * file: "needs the .data file and the .fstat file"); a .fstat that does
 * not exist is still an error naming it. */
static void
no_fstat(void)
{
  tu_put(tmp("alone.data"), DATA1 DATA2);
  gn_io_reader *r;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = open_m(&r, tmp("alone.data"), NULL, 1, &e);
  tap_ok(rc == GN_OK, "no .fstat: opened (%s)", e.msg);
  if (rc != GN_OK)
    return;
  int n = 0, good = 1;
  while ((rc = gn_io_reader_next(r, &s, &e)) == GN_OK) {
    good = good && s.n == 3 && s.m == 0 && s.step == n
           && s.time == (n ? 1.0 : 0.5)
           && (s.has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD)
           && s.x[3] == (n ? 1.5 : 0.9) && s.id[2] == 2;
    n++;
  }
  double f = -1;
  int prc = gn_io_reader_progress(r, &f);
  tap_ok(rc == GN_EOF && n == 2 && good,
         "no .fstat: 2 steps, 3 particles each, x1 0.9 then 1.5, no "
         "contact, marked unread (%d steps, rc %d: %s)",
         n, rc, e.msg);
  tap_ok(prc == 0 && f == 1, "no .fstat: progress 1 at the end (%g)", f);
  /* the HAS_ name (HACKING section 1) and the first one, kept: one bit */
  tap_ok(GN_SNAPSHOT_HAS_CONTACTS_UNREAD == GN_SNAPSHOT_CONTACTS_UNREAD
             && GN_SNAPSHOT_HAS_CONTACTS_UNREAD == 1u << 13,
         "GN_SNAPSHOT_HAS_CONTACTS_UNREAD = GN_SNAPSHOT_CONTACTS_UNREAD = "
         "2^13");
  gn_io_reader_close(&r);
  gn_errctx_clear(&e);
  rc = open_m(&r, tmp("alone.data"), tmp("nowhere.fstat"), 1, &e);
  tap_ok(rc != GN_OK && strstr(e.file, "nowhere.fstat"),
         "a missing .fstat: an error naming it (%s: %s)", e.file, e.msg);
  if (rc == GN_OK)
    gn_io_reader_close(&r);
  gn_snapshot_free(&s);
}

int
main(void)
{
  tu_scratch(dir, sizeof dir, "test-io-mercury");
  good();
  bad();
  no_fstat();
  if (tu_rmtree(dir))
    tap_diag("could not remove %s", dir);
  return tap_done();
}
