/* test-io-native.c -- granum's native text dump (io_native.c):
 *  - round trip bit-for-bit of snapshots with random bit patterns in every
 *    field (normal, subnormal, huge, tiny, -0), plain and gzip'ed, several
 *    snapshots per file, every optional field;
 *  - reading a hand-written file (fn + ft split, wall contacts, comments);
 *  - every bad-input case of issue 5 for this format, with the line number
 *    and message the reader must give;
 *  - outputs that are not regular files (a FIFO, as /dev/null) and symbolic
 *    links: written into or through, never replaced.
 * The reference for the round trip is the snapshot itself (memcmp of the
 * arrays); the references for the bad inputs are the line numbers of the
 * hand-written files below, counted by hand. */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <zlib.h>

#include <granum/gn_io.h>
#include "tap.h"
#include "testutil.h"

static char tmpdir[256];

static uint64_t rng = 0x9e3779b97f4a7c15u;
static uint64_t
next64(void)
{
  return tu_xorshift64star(&rng);
}
/* A finite double with random bits (all exponents, subnormals, -0). */
static double
rand_bits(void)
{
  for (;;) {
    uint64_t u = next64();
    double d;
    memcpy(&d, &u, sizeof d);
    if (isfinite(d))
      return d;
  }
}
static double
rand_pos(void)
{
  return fabs(rand_bits()) + 1e-300; /* positive (radius, mass) */
}

static void
make_snapshot(gn_snapshot *s, long step, size_t n, size_t m, unsigned has)
{
  gn_snapshot_clear(s);
  s->step = step;
  s->box.lo[0] = -1.5;
  s->box.hi[0] = 2.25;
  s->box.lo[1] = rand_bits();
  s->box.hi[1] = nextafter(s->box.lo[1], INFINITY) * 2 + 1;
  if (!(s->box.hi[1] > s->box.lo[1]) || !isfinite(s->box.hi[1])) {
    s->box.lo[1] = -0.1;
    s->box.hi[1] = 0.3;
  }
  s->box.lo[2] = 0;
  s->box.hi[2] = 1e300;
  s->box.periodic[0] = 1;
  s->box.periodic[2] = 1;
  if (has & GN_SNAPSHOT_HAS_TIME) {
    s->time = rand_bits();
    s->box.xy = rand_bits();
    s->box.xz = -0.0;
    s->box.yz = 5e-324;
  }
  gn_snapshot_reserve_particles(s, n, has);
  gn_snapshot_reserve_contacts(s, m, has);
  s->has |= has & GN_SNAPSHOT_HAS_TIME;
  for (size_t p = 0; p < n; p++) {
    double x[3] = { rand_bits(), rand_bits(), rand_bits() };
    gn_snapshot_add_particle(s, (long)(next64() >> 40) * 1000 + (long)p - 7, x,
                             rand_pos());
    for (int a = 0; a < 3; a++) {
      if (has & GN_SNAPSHOT_HAS_V)
        s->v[3 * p + a] = rand_bits();
      if (has & GN_SNAPSHOT_HAS_OMEGA)
        s->omega[3 * p + a] = rand_bits();
      if (has & GN_SNAPSHOT_HAS_IMAGE)
        s->image[3 * p + a] = (int)(next64() % 2001) - 1000;
    }
    if (has & GN_SNAPSHOT_HAS_MASS)
      s->mass[p] = rand_pos();
    if (has & GN_SNAPSHOT_HAS_SPECIES)
      s->species[p] = (int)(next64() % 7);
  }
  for (size_t c = 0; c < m; c++) {
    double f[3] = { rand_bits(), rand_bits(), rand_bits() };
    /* distinct pairs (a pair listed twice is refused by the reader:
     * offsets 1 + c / n < n / 2 from i = c mod n) */
    size_t i = c % n, j = (i + 1 + c / n) % n;
    if (c % 5 == 4)
      j = GN_SNAPSHOT_NO_PARTICLE; /* a wall contact */
    gn_snapshot_add_contact(s, i, j, f);
    for (int a = 0; a < 3; a++) {
      if (has & GN_SNAPSHOT_HAS_FT)
        s->ft[3 * c + a] = rand_bits();
      if (has & GN_SNAPSHOT_HAS_BRANCH)
        s->branch[3 * c + a] = rand_bits();
      if (has & GN_SNAPSHOT_HAS_CPOINT)
        s->cpoint[3 * c + a] = rand_bits();
    }
    if (has & GN_SNAPSHOT_HAS_DELTA)
      s->delta[c] = rand_bits();
    if (has & GN_SNAPSHOT_HAS_DELTA_T)
      s->delta_t[c] = rand_bits();
  }
}

#define SAME(field, count)                                                     \
  ((a->field == NULL && b->field == NULL)                                      \
   || (a->field && b->field                                                    \
       && memcmp(a->field, b->field, (count) * sizeof *a->field) == 0))

static int
same_snapshot(const gn_snapshot *a, const gn_snapshot *b)
{
  unsigned opt = GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_OMEGA
                 | GN_SNAPSHOT_HAS_MASS | GN_SNAPSHOT_HAS_IMAGE
                 | GN_SNAPSHOT_HAS_SPECIES | GN_SNAPSHOT_HAS_FT
                 | GN_SNAPSHOT_HAS_BRANCH | GN_SNAPSHOT_HAS_CPOINT
                 | GN_SNAPSHOT_HAS_DELTA | GN_SNAPSHOT_HAS_DELTA_T
                 | GN_SNAPSHOT_HAS_TIME;
  if (a->step != b->step || a->n != b->n || a->m != b->m
      || (a->has & opt) != (b->has & opt))
    return 0;
  if (memcmp(&a->box, &b->box, sizeof a->box) != 0)
    return 0;
  if ((a->has & GN_SNAPSHOT_HAS_TIME)
      && memcmp(&a->time, &b->time, sizeof a->time))
    return 0;
  size_t n = a->n, m = a->m;
  int ok = SAME(id, n) && SAME(x, 3 * n) && SAME(r, n) && SAME(i, m)
           && SAME(j, m) && SAME(f, 3 * m);
  if (a->has & GN_SNAPSHOT_HAS_V)
    ok = ok && SAME(v, 3 * n);
  if (a->has & GN_SNAPSHOT_HAS_OMEGA)
    ok = ok && SAME(omega, 3 * n);
  if (a->has & GN_SNAPSHOT_HAS_MASS)
    ok = ok && SAME(mass, n);
  if (a->has & GN_SNAPSHOT_HAS_IMAGE)
    ok = ok && SAME(image, 3 * n);
  if (a->has & GN_SNAPSHOT_HAS_SPECIES)
    ok = ok && SAME(species, n);
  if (a->has & GN_SNAPSHOT_HAS_FT)
    ok = ok && SAME(ft, 3 * m);
  if (a->has & GN_SNAPSHOT_HAS_BRANCH)
    ok = ok && SAME(branch, 3 * m);
  if (a->has & GN_SNAPSHOT_HAS_CPOINT)
    ok = ok && SAME(cpoint, 3 * m);
  if (a->has & GN_SNAPSHOT_HAS_DELTA)
    ok = ok && SAME(delta, m);
  if (a->has & GN_SNAPSHOT_HAS_DELTA_T)
    ok = ok && SAME(delta_t, m);
  return ok;
}

static void
round_trip(const char *name, const unsigned *hass, int nsnap)
{
  char path[400];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot ref[4], got;
  gn_io_writer *w;
  int rc = gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, path, &e);
  tap_ok(rc == GN_OK, "%s: writer opens", name);
  if (rc != GN_OK)
    return;
  for (int k = 0; k < nsnap; k++) {
    gn_snapshot_init(&ref[k]);
    make_snapshot(&ref[k], 1000L * k - 5, 37 + 11 * (size_t)k, 53, hass[k]);
    rc = gn_io_writer_put(w, &ref[k], &e);
    if (!tap_ok(rc == GN_OK, "%s: snapshot %d written", name, k))
      tap_diag("%s", e.msg);
  }
  tap_ok(access(path, F_OK) != 0,
         "%s: nothing under the final name before the close", name);
  rc = gn_io_writer_close(&w, 1, &e);
  tap_ok(rc == GN_OK, "%s: writer commits", name);
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = path;
  gn_io_reader *r;
  rc = gn_io_reader_open(&r, &o, &e);
  if (!tap_ok(rc == GN_OK, "%s: reader opens", name))
    tap_diag("%s", e.msg);
  if (rc != GN_OK)
    return;
  gn_snapshot_init(&got);
  for (int k = 0; k < nsnap; k++) {
    rc = gn_io_reader_next(r, &got, &e);
    if (!tap_ok(rc == GN_OK, "%s: snapshot %d read", name, k))
      tap_diag("%s:%ld: %s", e.file, e.line, e.msg);
    tap_ok(rc == GN_OK && same_snapshot(&ref[k], &got),
           "%s: snapshot %d bit-for-bit", name, k);
    gn_snapshot_free(&ref[k]);
  }
  rc = gn_io_reader_next(r, &got, &e);
  tap_ok(rc == GN_EOF, "%s: end of input after %d snapshots", name, nsnap);
  gn_io_reader_close(&r);
  gn_snapshot_free(&got);
}

static void
write_file(const char *path, const char *text, int gz)
{
  if (gz) {
    gzFile g = gzopen(path, "wb");
    gzputs(g, text);
    gzclose(g);
  } else {
    FILE *fp = fopen(path, "w");
    fputs(text, fp);
    fclose(fp);
  }
}

/* Read every snapshot of `text`; returns the status of the first failure
 * (or GN_EOF), with the number of snapshots read before it. */
static int
read_all(const char *text, int gz, int *nread, gn_errctx *e, gn_snapshot *last)
{
  char path[400];
  snprintf(path, sizeof path, "%s/in%s", tmpdir, gz ? ".gz" : ".dump");
  write_file(path, text, gz);
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = path;
  o.format = GN_IO_FORMAT_NATIVE;
  gn_io_reader *r;
  gn_errctx_clear(e);
  int rc = gn_io_reader_open(&r, &o, e);
  if (rc != GN_OK)
    return rc;
  *nread = 0;
  while ((rc = gn_io_reader_next(r, last, e)) == GN_OK)
    (*nread)++;
  /* the error is sticky: asking again gives it again */
  gn_errctx e2;
  gn_errctx_clear(&e2);
  int rc2 = gn_io_reader_next(r, last, &e2);
  if (rc2 != rc || (rc != GN_EOF && e2.line != e->line))
    rc = 999;
  gn_io_reader_close(&r);
  return rc;
}

#define HEAD                                                                   \
  "ITEM: TIMESTEP\n"                                                           \
  "10\n"                                                                       \
  "ITEM: BOX pp pp ff\n"                                                       \
  "0 4\n"                                                                      \
  "0 4\n"                                                                      \
  "0 4\n"
/* lines 1-6 */
#define PARTS                                                                  \
  "ITEM: PARTICLES 3 id x y z radius\n"                                        \
  "1 1 1 1 0.5\n"                                                              \
  "2 2 1 1 0.5\n"                                                              \
  "3 3 1 1 0.5\n"
/* lines 7-10 */

static void
bad(const char *name, const char *text, int want_read, long line,
    const char *substr)
{
  gn_errctx e;
  gn_snapshot s;
  gn_snapshot_init(&s);
  int nread = -1;
  int rc = read_all(text, 0, &nread, &e, &s);
  int ok = rc == GN_EFORMAT && nread == want_read && e.line == line
           && strstr(e.msg, substr) != NULL && strstr(e.file, "in.dump");
  tap_ok(ok, "bad input, %s: line %ld, '%s'", name, line, substr);
  if (!ok)
    tap_diag("rc %d, %d read, got %s:%ld: %s", rc, nread, e.file, e.line,
             e.msg);
  gn_snapshot_free(&s);
}

int
main(void)
{
  tu_scratch(tmpdir, sizeof tmpdir, "test-io-native");

  /* ---- round trips */
  unsigned all = GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_OMEGA
                 | GN_SNAPSHOT_HAS_MASS | GN_SNAPSHOT_HAS_IMAGE
                 | GN_SNAPSHOT_HAS_SPECIES | GN_SNAPSHOT_HAS_FT
                 | GN_SNAPSHOT_HAS_BRANCH | GN_SNAPSHOT_HAS_CPOINT
                 | GN_SNAPSHOT_HAS_DELTA | GN_SNAPSHOT_HAS_DELTA_T
                 | GN_SNAPSHOT_HAS_TIME;
  unsigned hass[3]
      = { 0, all,
          GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS | GN_SNAPSHOT_HAS_DELTA };
  round_trip("rt.dump", hass, 3);
  round_trip("rt.dump.gz", hass, 3);

  /* ---- a hand-written file: comments, fn + ft split, wall, time, tilt */
  {
    const char *text = "# a comment\n"
                       "ITEM: FORMAT granum 1\n"
                       "ITEM: TIMESTEP\n"
                       "7\n"
                       "ITEM: TIME\n"
                       "0.25\n"
                       "ITEM: BOX pp ff pp\n"
                       "-1 1\n"
                       "-2 2\n"
                       "0 3\n"
                       "ITEM: TILT xy xz yz\n"
                       "0.5 0 -0.25\n"
                       "\n"
                       "ITEM: PARTICLES 2 x y z radius id mass\n"
                       "0 0 0.5 0.5 17 2\n"
                       "0 0 1.5 0.5 -4 3\n"
                       "ITEM: CONTACTS 2 id2 id1 fnx fny fnz ftx fty ftz\n"
                       "17 -4 0 0 2 0.25 0 0\n"
                       "wall 17 0 0 1 0 0.5 0\n";
    for (int gz = 0; gz < 2; gz++) {
      gn_errctx e;
      gn_snapshot s;
      gn_snapshot_init(&s);
      int nread = 0;
      int rc = read_all(text, gz, &nread, &e, &s);
      if (!tap_ok(rc == GN_EOF && nread == 1, "hand-written file%s reads",
                  gz ? " (gzip'ed)" : ""))
        tap_diag("%s:%ld: %s", e.file, e.line, e.msg);
      /* read_all leaves s cleared after EOF; read once more directly */
      gn_snapshot_free(&s);
    }
    char path[400];
    snprintf(path, sizeof path, "%s/hand.dump", tmpdir);
    write_file(path, text, 0);
    gn_io_reader_opts o;
    gn_io_reader_opts_init(&o);
    o.path = path;
    gn_io_reader *r;
    gn_errctx e;
    gn_snapshot s;
    gn_snapshot_init(&s);
    int rc = gn_io_reader_open(&r, &o, &e);
    rc = rc == GN_OK ? gn_io_reader_next(r, &s, &e) : rc;
    tap_ok(rc == GN_OK, "hand-written file: snapshot read");
    if (rc == GN_OK) {
      tap_ok(s.step == 7 && (s.has & GN_SNAPSHOT_HAS_TIME) && s.time == 0.25,
             "step 7, time 0.25");
      tap_ok(s.box.periodic[0] == 1 && s.box.periodic[1] == 0
                 && s.box.periodic[2] == 1,
             "periodic flags pp ff pp");
      tap_ok(s.box.xy == 0.5 && s.box.xz == 0 && s.box.yz == -0.25
                 && s.box.lo[1] == -2 && s.box.hi[2] == 3,
             "bounds and tilt");
      tap_ok(s.n == 2 && s.id[0] == 17 && s.id[1] == -4 && s.mass[1] == 3
                 && (s.has & GN_SNAPSHOT_HAS_MASS)
                 && !(s.has & GN_SNAPSHOT_HAS_V),
             "particles in any column order, with mass, no velocity");
      tap_ok(s.m == 2 && s.i[0] == 1 && s.j[0] == 0
                 && s.j[1] == GN_SNAPSHOT_NO_PARTICLE && s.i[1] == 0,
             "contacts: id1/id2 in any order, 'wall' as id2");
      tap_ok((s.has & GN_SNAPSHOT_HAS_FT) && s.f[0] == 0.25 && s.f[2] == 2
                 && s.ft[0] == 0.25 && s.f[4] == 0.5 && s.f[5] == 1,
             "fn + ft: f is their sum, ft kept");
      gn_io_reader_close(&r);
    }
    gn_snapshot_free(&s);
  }

  /* ---- bad input: one case each, with the line */
  bad("wrong column count",
      HEAD "ITEM: PARTICLES 3 id x y z radius\n"
           "1 1 1 1 0.5\n"
           "2 2 1 1\n"
           "3 3 1 1 0.5\n"
           "ITEM: CONTACTS 0 id1 id2 fx fy fz\n",
      0, 9, "expected 5 fields, found 4");
  bad("non-numeric",
      HEAD PARTS "ITEM: CONTACTS 1 id1 id2 fx fy fz\n"
                 "1 2 1.0 abc 0\n",
      0, 12, "column fy: 'abc' is not a number");
  bad("nan",
      HEAD PARTS "ITEM: CONTACTS 1 id1 id2 fx fy fz\n"
                 "1 2 nan 0 0\n",
      0, 12, "non-finite value 'nan'");
  bad("inf",
      HEAD "ITEM: PARTICLES 3 id x y z radius\n"
           "1 1 1 1 0.5\n"
           "2 2 1 -inf 0.5\n",
      0, 9, "column z: non-finite value '-inf'");
  bad("overflow to inf",
      HEAD "ITEM: PARTICLES 1 id x y z radius\n"
           "1 1e999 1 1 0.5\n",
      0, 8, "non-finite value '1e999'");
  bad("unknown id",
      HEAD PARTS "ITEM: CONTACTS 2 id1 id2 fx fy fz\n"
                 "1 2 1 0 0\n"
                 "2 9 1 0 0\n",
      0, 13, "particle id 9 is not among the particles");
  bad("truncated last snapshot",
      HEAD PARTS "ITEM: CONTACTS 1 id1 id2 fx fy fz\n"
                 "1 2 1 0 0\n" HEAD PARTS "ITEM: CONTACTS 3 id1 id2 fx fy fz\n"
                 "1 2 1 0 0\n",
      1, 24, "truncated snapshot: 3 contact rows announced");
  bad("file cut inside the last number (1.25 -> 1.2, no newline)",
      HEAD PARTS "ITEM: CONTACTS 1 id1 id2 fx fy fz\n"
                 "1 2 1 0 1.2",
      0, 12, "the last line has no end");
  bad("truncated in the box", "ITEM: TIMESTEP\n5\nITEM: BOX pp pp pp\n0 1\n", 0,
      4, "truncated snapshot");
  bad("empty snapshot (no particles)",
      HEAD "ITEM: PARTICLES 0 id x y z radius\n"
           "ITEM: CONTACTS 0 id1 id2 fx fy fz\n",
      0, 7, "empty snapshot: no particles");
  bad("empty snapshot (timestep only)", "ITEM: TIMESTEP\nITEM: TIMESTEP\n1\n",
      0, 2, "empty snapshot");
  /* issue 9: the count one too small gave the snapshot (a row of state
   * written) before the error at the next snapshot; now no snapshot */
  bad("rows beyond the count",
      HEAD PARTS "ITEM: CONTACTS 1 id1 id2 fx fy fz\n"
                 "1 2 1 0 0\n"
                 "2 3 1 0 0\n",
      0, 13, "a row beyond the 1 contacts");
  bad("missing contacts section",
      HEAD PARTS HEAD PARTS "ITEM: CONTACTS 0 id1 id2 fx fy fz\n", 0, 11,
      "expected 'ITEM: CONTACTS'");
  bad("unknown column", HEAD "ITEM: PARTICLES 1 id x y z radius vxx\n", 0, 7,
      "unknown column 'vxx'");
  bad("incomplete vector", HEAD "ITEM: PARTICLES 1 id x y z radius vx vy\n", 0,
      7, "'vz' missing");
  bad("f and fn both",
      HEAD PARTS "ITEM: CONTACTS 0 id1 id2 fx fy fz fnx fny fnz ftx fty ftz\n",
      0, 11, "not both");
  bad("duplicate id",
      HEAD "ITEM: PARTICLES 2 id x y z radius\n"
           "1 1 1 1 0.5\n"
           "1 2 1 1 0.5\n"
           "ITEM: CONTACTS 0 id1 id2 fx fy fz\n",
      0, 9, "appears twice (first at line 8)"); /* issue 9: was line 7 */
  bad("self contact",
      HEAD PARTS "ITEM: CONTACTS 1 id1 id2 fx fy fz\n"
                 "2 2 1 0 0\n",
      0, 12, "with itself");
  bad("negative radius",
      HEAD "ITEM: PARTICLES 1 id x y z radius\n"
           "1 1 1 1 -0.5\n",
      0, 8, "not positive");
  bad("inverted box", "ITEM: TIMESTEP\n5\nITEM: BOX pp pp pp\n0 1\n2 1\n", 0, 5,
      "is not above");
  bad("non-integer id",
      HEAD "ITEM: PARTICLES 1 id x y z radius\n"
           "1.5 1 1 1 0.5\n",
      0, 8, "'1.5' is not an integer");
  bad("LAMMPS dump given as native",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n", 0, 3,
      "expected 'ITEM: BOX'");
  bad("not a dump", "hello world\n", 0, 1, "expected 'ITEM: TIMESTEP'");

  /* ---- zero contacts is a valid snapshot */
  {
    gn_errctx e;
    gn_snapshot s;
    gn_snapshot_init(&s);
    int nread = 0;
    int rc = read_all(HEAD PARTS "ITEM: CONTACTS 0 id1 id2 fx fy fz\n", 0,
                      &nread, &e, &s);
    tap_ok(rc == GN_EOF && nread == 1, "zero contacts: a valid snapshot");
    gn_snapshot_free(&s);
  }

  /* ---- an uncommitted writer leaves nothing behind */
  {
    char path[400];
    snprintf(path, sizeof path, "%s/aborted.dump", tmpdir);
    gn_errctx e;
    gn_io_writer *w;
    gn_snapshot s;
    gn_snapshot_init(&s);
    make_snapshot(&s, 1, 5, 3, 0);
    int rc = gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, path, &e);
    if (rc == GN_OK)
      gn_io_writer_put(w, &s, &e);
    gn_io_writer_close(&w, 0, &e);
    tap_ok(rc == GN_OK && access(path, F_OK) != 0,
           "writer closed without commit leaves no file");
    s.x[4] = NAN;
    rc = gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, path, &e);
    int rc2 = rc == GN_OK ? gn_io_writer_put(w, &s, &e) : rc;
    gn_io_writer_close(&w, 0, &e);
    tap_ok(rc2 == GN_EINVAL && strstr(e.msg, "non-finite"),
           "writer refuses a non-finite value (the reader would reject it)");
    gn_snapshot_free(&s);
  }

  /* ---- outputs that are not regular files: written into, not replaced */
  {
    gn_snapshot s;
    gn_snapshot_init(&s);
    make_snapshot(&s, 3, 7, 5, 0);
    gn_errctx e;
    gn_errctx_clear(&e);
    /* a FIFO (as /dev/null: a temporary renamed over it would replace the
     * device): a child copies what arrives into a regular file */
    char fifo[400], copy[420];
    snprintf(fifo, sizeof fifo, "%s/fifo", tmpdir);
    snprintf(copy, sizeof copy, "%s/fifo.copy", tmpdir);
    int made = mkfifo(fifo, 0600) == 0;
    pid_t pid = made ? fork() : -1;
    if (pid == 0) {
      alarm(20); /* a writer that replaced the FIFO would leave us blocked */
      FILE *in = fopen(fifo, "r"), *out = fopen(copy, "w");
      int ch;
      while (in && out && (ch = getc(in)) != EOF)
        putc(ch, out);
      _exit(in && out && fclose(out) == 0 ? 0 : 1);
    }
    int rc = GN_EIO, rc2 = GN_EIO, status = 1;
    if (pid > 0) {
      gn_io_writer *w;
      rc = gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, fifo, &e);
      if (rc == GN_OK) {
        rc = gn_io_writer_put(w, &s, &e);
        rc2 = gn_io_writer_close(&w, 1, &e);
      }
      waitpid(pid, &status, 0);
    }
    struct stat sb;
    tap_ok(rc == GN_OK && rc2 == GN_OK && WIFEXITED(status)
               && WEXITSTATUS(status) == 0 && stat(fifo, &sb) == 0
               && S_ISFIFO(sb.st_mode),
           "a FIFO as output: written into, still a FIFO afterwards");
    gn_snapshot got;
    gn_snapshot_init(&got);
    gn_io_reader_opts o;
    gn_io_reader_opts_init(&o);
    o.path = copy;
    gn_io_reader *r;
    rc = gn_io_reader_open(&r, &o, &e);
    if (rc == GN_OK) {
      rc = gn_io_reader_next(r, &got, &e);
      gn_io_reader_close(&r);
    }
    tap_ok(rc == GN_OK && same_snapshot(&s, &got),
           "a FIFO as output: what came through reads back bit for bit");
    /* a symbolic link to a dump: the target is replaced, the link stays */
    char target[400], link[400];
    snprintf(target, sizeof target, "%s/target.dump", tmpdir);
    snprintf(link, sizeof link, "%s/link.dump", tmpdir);
    write_file(target, "old\n", 0);
    rc = symlink("target.dump", link) == 0 ? GN_OK : GN_EIO;
    if (rc == GN_OK) {
      gn_io_writer *w;
      rc = gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, link, &e);
      if (rc == GN_OK) {
        rc = gn_io_writer_put(w, &s, &e);
        rc2 = gn_io_writer_close(&w, 1, &e);
      }
    }
    o.path = target;
    gn_snapshot_clear(&got);
    if (rc == GN_OK && rc2 == GN_OK && gn_io_reader_open(&r, &o, &e) == GN_OK) {
      rc = gn_io_reader_next(r, &got, &e);
      gn_io_reader_close(&r);
    } else {
      rc = GN_EIO;
    }
    tap_ok(rc == GN_OK && lstat(link, &sb) == 0 && S_ISLNK(sb.st_mode)
               && same_snapshot(&s, &got),
           "a symbolic link as output: its target written, the link kept");
    gn_snapshot_free(&got);
    gn_snapshot_free(&s);
  }

  if (tu_rmtree(tmpdir))
    tap_diag("could not remove %s", tmpdir);
  (void)tap_near; /* tap.h's helpers this test does not need */
  (void)tap_ulps;
  (void)tap_skip;
  return tap_done();
}
