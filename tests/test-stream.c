/* test-stream.c -- contacts in blocks: gn_io_reader_next_blocks with
 * gn_state_begin/add/end against gn_io_reader_next with gn_state_compute.
 *
 * The reference is the materialised path itself (the whole snapshot read,
 * validated and computed at once), an independent route through the
 * reader's and the state's code: the streamed state must equal it to the
 * last bit (every double compared as its bit pattern), for block sizes
 * from 1 contact up, on
 *  - LAMMPS's own dumps of tests/data/lammps (hooke, granular, the 2-rank
 *    per-processor hookemp, the triclinic 2-rank tri: gzip'ed, %), read by
 *    the presets as test-io-lammps reads them;
 *  - generated pairs of dumps (3 snapshots, 400 spheres in a periodic box,
 *    ~1000 contacts each, %.17g and %g fields, neighbour pairs beyond
 *    contact dropped by a dist column);
 *  - with a region and with the rattler test single-pass.
 * And bad input: a snapshot refused whole is refused streamed with the
 * same status and the same message (file, line, text), the snapshots
 * before it read alike: a pair listed again as (j, i) in a later block, a
 * pair listed again as (i, j), a self contact, a non-finite force, a
 * non-finite force followed by a non-numeric field in a later block (the
 * read error first, as when read whole), an unknown atom id, a short
 * row.  A consumer's error stops the reading with that error.
 */
#include <config.h>

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <granum/gn_io.h>
#include <granum/gn_state.h>
#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

static char tmpdir[256];
/* the snapshots compared whose classes split both ways (strong and weak,
 * sliding and sticking): the classes were exercised, not all NaN or 0 */
static long split_both;
static char data[512];
/* compare()'s stream: its window (gn_state_stream_window), whether a
 * GN_ELOSS end is accepted (the snapshot then not compared), the ends
 * that were, the most records kept and the most contacts of a snapshot */
static int g_window, g_loss_ok;
static size_t g_sample;
static long g_nloss;
static size_t g_records, g_contacts;

static const char *
tmp(const char *name)
{
  return tu_path(tmpdir, name);
}

/* the bits of n doubles equal */
static int
same(const double *a, const double *b, size_t n)
{
  return memcmp(a, b, n * sizeof *a) == 0;
}

/* every field of two states bit for bit; the first that differs in *what */
static int
same_state(const gn_state *a, const gn_state *b, const char **what)
{
  static const struct {
    const char *name;
    size_t off, n;
  } f[] = {
    { "volume", offsetof(gn_state, volume), 1 },
    { "nw", offsetof(gn_state, nw), 1 },
    { "rmean", offsetof(gn_state, rmean), 1 },
    { "nu", offsetof(gn_state, nu), 1 },
    { "M", offsetof(gn_state, M), 1 },
    { "C", offsetof(gn_state, C), 1 },
    { "N4", offsetof(gn_state, N4), 1 },
    { "M4", offsetof(gn_state, M4), 1 },
    { "Cstar", offsetof(gn_state, Cstar), 1 },
    { "phi_r", offsetof(gn_state, phi_r), 1 },
    { "nustar", offsetof(gn_state, nustar), 1 },
    { "sigma", offsetof(gn_state, sigma), 9 },
    { "sigma_kin", offsetof(gn_state, sigma_kin), 9 },
    { "fabric", offsetof(gn_state, fabric), 9 },
    { "fabric_v", offsetof(gn_state, fabric_v), 9 },
    { "Fv", offsetof(gn_state, Fv), 1 },
    { "g3", offsetof(gn_state, g3), 1 },
    { "pnd", offsetof(gn_state, pnd), 1 },
    { "sigma_dec.e", offsetof(gn_state, sigma_dec.e), 3 },
    { "fabric_dec.e", offsetof(gn_state, fabric_dec.e), 3 },
    { "fabric_v_dec.e", offsetof(gn_state, fabric_v_dec.e), 3 },
    { "fn_mean", offsetof(gn_state, fn_mean), 1 },
    { "n_strong", offsetof(gn_state, n_strong), 1 },
    { "n_weak", offsetof(gn_state, n_weak), 1 },
    { "n_sliding", offsetof(gn_state, n_sliding), 1 },
    { "n_sticking", offsetof(gn_state, n_sticking), 1 },
    { "n_wsl", offsetof(gn_state, n_wsl), 1 },
    { "n_wst", offsetof(gn_state, n_wst), 1 },
    { "n_ssl", offsetof(gn_state, n_ssl), 1 },
    { "n_sst", offsetof(gn_state, n_sst), 1 },
    { "sigma_strong", offsetof(gn_state, sigma_strong), 9 },
    { "sigma_weak", offsetof(gn_state, sigma_weak), 9 },
    { "fabric_strong", offsetof(gn_state, fabric_strong), 9 },
    { "fabric_weak", offsetof(gn_state, fabric_weak), 9 },
  };
  for (size_t k = 0; k < sizeof f / sizeof f[0]; k++)
    if (!same((const double *)((const char *)a + f[k].off),
              (const double *)((const char *)b + f[k].off), f[k].n)) {
      *what = f[k].name;
      return 0;
    }
  if (a->done != b->done || a->flags != b->flags || a->n != b->n
      || a->contacts != b->contacts || a->walls != b->walls
      || a->open != b->open || a->step != b->step) {
    *what = "counts, flags or step";
    return 0;
  }
  return 1;
}

typedef struct {
  gn_state_stream *ss;
  const gn_state_opts *o;
  int rc;    /* the first begin/add failure */
  long seen; /* blocks */
  size_t maxm;
  int fail_at; /* > 0: the consumer fails at this block */
} consumer;

static int
take(void *user, const gn_snapshot *s, size_t first, gn_errctx *e)
{
  consumer *c = user;
  c->seen++;
  if (c->fail_at && c->seen == c->fail_at)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "consumer says no");
  c->maxm = s->m > c->maxm ? s->m : c->maxm;
  if (first == 0)
    c->rc = gn_state_begin(c->ss, s, c->o, e);
  if (c->rc == GN_OK)
    c->rc = gn_state_add(c->ss, s, e);
  return GN_OK;
}

/* Read atoms/pairs whole and streamed in blocks of `block`; 1 when every
 * snapshot's state is the same bit for bit and both end alike (the same
 * status and message).  *nsnap the snapshots, *blocks the most blocks in
 * one snapshot, *msg the message of the end (empty at GN_EOF). */
static int
compare(const char *atoms, const char *pairs, const char *preset,
        const char *map, const gn_state_opts *o, size_t block, long *nsnap,
        long *blocks, char *msg, size_t msglen)
{
  gn_io_reader *r1 = NULL, *r2 = NULL;
  gn_errctx e1, e2;
  gn_errctx_clear(&e1);
  gn_errctx_clear(&e2);
  if (tu_open_lammps(&r1, atoms, pairs, preset, map, &e1) != GN_OK
      || tu_open_lammps(&r2, atoms, pairs, preset, map, &e2) != GN_OK) {
    gn_io_reader_close(&r1);
    snprintf(msg, msglen, "open: %s", e1.msg[0] ? e1.msg : e2.msg);
    return 0;
  }
  gn_snapshot s1, s2;
  gn_snapshot_init(&s1);
  gn_snapshot_init(&s2);
  gn_state_work w;
  memset(&w, 0, sizeof w);
  consumer c = { NULL, o, GN_OK, 0, 0, 0 };
  gn_state_stream_create(&c.ss, NULL);
  gn_state_stream_window(c.ss, g_window, g_sample);
  int ok = 1, rc1, rc2;
  *nsnap = 0;
  *blocks = 0;
  msg[0] = '\0';
  for (;;) {
    rc1 = gn_io_reader_next(r1, &s1, &e1);
    c.seen = 0;
    c.maxm = 0;
    rc2 = gn_io_reader_next_blocks(r2, &s2, block, take, &c, &e2);
    if (rc1 != rc2) {
      snprintf(msg, msglen, "status %d whole, %d streamed (%s / %s)", rc1, rc2,
               e1.msg, e2.msg);
      ok = 0;
      break;
    }
    if (rc1 != GN_OK) {
      if (rc1 != GN_EOF) {
        char a[GN_ERRCTX_MSGLEN + 600], b[GN_ERRCTX_MSGLEN + 600];
        gn_errctx_format(&e1, a, sizeof a);
        gn_errctx_format(&e2, b, sizeof b);
        if (strcmp(a, b)) {
          snprintf(msg, msglen, "whole: %.900s | streamed: %.900s", a, b);
          ok = 0;
        } else {
          snprintf(msg, msglen, "%s", a);
        }
      }
      break;
    }
    gn_state a, b;
    gn_errctx ce;
    gn_errctx_clear(&ce);
    int ca = gn_state_compute(&s1, o, &w, &a, &ce);
    int cb = c.rc == GN_OK ? gn_state_end(c.ss, &s2, &b, &ce) : c.rc;
    size_t kept = gn_state_stream_records(c.ss);
    g_records = kept > g_records ? kept : g_records;
    g_contacts = s1.m > g_contacts ? s1.m : g_contacts;
    const char *what = "";
    if (ca == GN_OK && cb == GN_ELOSS && g_loss_ok) {
      g_nloss++; /* no state: the caller computes it whole */
      (*nsnap)++;
      continue;
    }
    if (ca != GN_OK || cb != GN_OK || !same_state(&a, &b, &what)) {
      snprintf(msg, msglen, "snapshot %ld (step %ld): %s (rc %d %d)", *nsnap,
               s1.step, what, ca, cb);
      ok = 0;
      break;
    }
    if (a.n_strong > 0 && a.n_weak > 0 && a.n_sliding > 0 && a.n_sticking > 0
        && a.sigma_strong[0] != 0 && a.fabric_weak[0] > 0)
      split_both++;
    if (c.maxm > block) {
      snprintf(msg, msglen, "a block of %zu contacts > %zu", c.maxm, block);
      ok = 0;
      break;
    }
    *blocks = c.seen > *blocks ? c.seen : *blocks;
    (*nsnap)++;
  }
  gn_state_stream_free(&c.ss);
  gn_state_work_free(&w);
  gn_snapshot_free(&s1);
  gn_snapshot_free(&s2);
  gn_io_reader_close(&r1);
  gn_io_reader_close(&r2);
  return ok;
}

/* every column but the external forces: the classes and sub-networks
 * too, with a friction coefficient (the sliding counts) */
static void
streamable_opts(gn_state_opts *o)
{
  gn_state_opts_init(o);
  o->k = 1e5;
  o->mu = 0.3;
}

static void
real_data(void)
{
  static const struct {
    const char *name, *preset;
  } runs[] = { { "hooke-%s.dump.gz", "lammps-hooke" },
               { "granular-%s.dump.gz", "lammps-granular" },
               { "hookemp-%s.%%.dump.gz", "lammps-hooke" },
               { "tri-%s.%%.dump.gz", "lammps-hooke" } };
  static const size_t blocks[] = { 1, 2, 7, 100000 };
  gn_state_opts o;
  streamable_opts(&o);
  for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++)
    for (size_t q = 0; q < sizeof blocks / sizeof blocks[0]; q++) {
      char fa[1200], fp[1200], pa[100], pp[100], msg[2000];
      snprintf(pa, sizeof pa, runs[k].name, "atoms");
      snprintf(pp, sizeof pp, runs[k].name, "pairs");
      snprintf(fa, sizeof fa, "%s/%s", data, pa);
      snprintf(fp, sizeof fp, "%s/%s", data, pp);
      long n, nb;
      int ok = compare(fa, fp, runs[k].preset, NULL, &o, blocks[q], &n, &nb,
                       msg, sizeof msg);
      tap_ok(ok && n > 0 && (blocks[q] > 10 || nb > 1),
             "%s, blocks of %zu: %ld snapshots streamed (up to %ld blocks) "
             "= whole bit for bit %s",
             pa, blocks[q], n, nb, msg);
    }
}

/* ---- generated dumps ---------------------------------------------------- */

enum { GN_ = 400, GSNAP = 3 };

/* A pair of dumps: 400 spheres in a periodic box of 8^3 (jittered), the
 * pairs of particles closer than 1.15, listed from one side, with a dist
 * column (> r_i + r_j: a neighbour pair, dropped by the reader).  `bad`
 * plants one fault in snapshot 2 (0: none), see below. */
static void
generate(const char *atoms, const char *pairs, const char *fmt, int bad)
{
  FILE *fa = fopen(atoms, "w"), *fp = fopen(pairs, "w");
  if (!fa || !fp)
    exit(99);
  uint64_t rng = 12345;
  double L = 8, x[GN_][3], r[GN_];
  for (int s = 0; s < GSNAP; s++) {
    for (int k = 0; k < GN_; k++) {
      for (int d = 0; d < 3; d++)
        x[k][d] = L * (double)(tu_xorshift64(&rng) >> 11) * 0x1p-53;
      r[k] = 0.45 + 0.1 * (double)(tu_xorshift64(&rng) >> 11) * 0x1p-53;
    }
    fprintf(fa,
            "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX "
            "BOUNDS pp pp pp\n0 8\n0 8\n0 8\nITEM: ATOMS id type x y z "
            "radius vx vy vz mass\n",
            100 * s, GN_);
    for (int k = 0; k < GN_; k++) {
      fprintf(fa, "%d 1", k + 1);
      for (int d = 0; d < 3; d++) {
        fputc(' ', fa);
        fprintf(fa, fmt, x[k][d]);
      }
      fputc(' ', fa);
      fprintf(fa, fmt, r[k]);
      for (int d = 0; d < 3; d++) {
        fputc(' ', fa);
        fprintf(fa, fmt, (double)(tu_xorshift64(&rng) >> 11) * 0x1p-53 - 0.5);
      }
      fputc(' ', fa);
      fprintf(fa, fmt, 1.0 + r[k]);
      fputc('\n', fa);
    }
    /* the rows, then the header with their count */
    char *rows = NULL;
    size_t len = 0;
    FILE *mf = open_memstream(&rows, &len);
    int m = 0;
    for (int i = 0; i < GN_; i++)
      for (int j = i + 1; j < GN_; j++) {
        double l[3], d2 = 0;
        for (int d = 0; d < 3; d++) {
          l[d] = x[i][d] - x[j][d];
          l[d] -= L * nearbyint(l[d] / L);
          d2 += l[d] * l[d];
        }
        double dist = sqrt(d2);
        if (dist > 1.15)
          continue;
        m++;
        int a = i + 1, b = j + 1;
        if ((tu_xorshift64(&rng) & 1) == 0) { /* either side first */
          a = j + 1;
          b = i + 1;
        }
        double f[3], scale = 1;
        if (bad == 9) /* f_n growing along the listing: 1x to 5x */
          scale = 1 + 4.0 * i / GN_;
        if (bad == 10) /* spread as an exponential law, in random order */
          scale = -log(((double)(tu_xorshift64(&rng) >> 11) + 1) * 0x1p-53);
        for (int d = 0; d < 3; d++)
          f[d] = (a == i + 1 ? 1 : -1) * 100 * scale * l[d] / dist
                 + (double)(tu_xorshift64(&rng) >> 11) * 0x1p-53 - 0.5;
        char fx[64];
        snprintf(fx, sizeof fx, fmt, f[0]);
        if (s == 1 && bad == 4 && m == 30)
          snprintf(fx, sizeof fx, "nan");
        fprintf(mf, "%d %d %d %s", m, a, b, fx);
        for (int d = 1; d < 3; d++) {
          fputc(' ', mf);
          if (s == 1 && bad == 5 && m == 700 && d == 2)
            fprintf(mf, "1.2.3");
          else
            fprintf(mf, fmt, f[d]);
        }
        fputc(' ', mf);
        fprintf(mf, fmt, dist);
        fputc('\n', mf);
        /* the planted rows are contacts (dist 0.5 < r_i + r_j) */
        if (s == 1 && bad == 1 && m == 700) { /* (j, i) again, later */
          m++;
          fprintf(mf, "%d %d %d 1 2 3 0.5\n", m, b, a);
        }
        if (s == 1 && bad == 2 && m == 20) { /* (i, j) again, at once */
          m++;
          fprintf(mf, "%d %d %d 1 2 3 0.5\n", m, a, b);
          m++;
          fprintf(mf, "%d %d %d 1 2 3 0.5\n", m, a, b);
        }
        if (s == 1 && (bad == 3 || bad == 5) && m == 30) { /* self */
          m++;
          fprintf(mf, "%d %d %d 1 2 3 0.5\n", m, a, a);
        }
        if (s == 1 && bad == 6 && m == 650) {
          m++;
          fprintf(mf, "%d %d 9999 1 2 3 0.5\n", m, a);
        }
        if (s == 1 && bad == 8 && m == 640) {
          m++;
          fprintf(mf, "%d %d %d 1 2\n", m, a, b);
        }
      }
    fclose(mf);
    fprintf(fp,
            "ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ENTRIES\n%d\nITEM: BOX "
            "BOUNDS pp pp pp\n0 8\n0 8\n0 8\nITEM: ENTRIES index id1 id2 fx "
            "fy fz dist\n",
            100 * s, m);
    fwrite(rows, 1, len, fp);
    free(rows);
  }
  if (fclose(fa) || fclose(fp))
    exit(99);
}

static const char *gmap = "id1=id1,id2=id2,fx=fx,fy=fy,fz=fz,dist=dist";

static void
generated(void)
{
  static const char *const fmts[] = { "%.17g", "%g" };
  static const size_t blocks[] = { 1, 64, 333, 1000000 };
  gn_state_opts o;
  streamable_opts(&o);
  o.mu = 0.005; /* |f_t| / f_n of these forces is up to ~0.01 */
  for (int k = 0; k < 2; k++) {
    generate(tmp("ga.dump"), tmp("gp.dump"), fmts[k], 0);
    split_both = 0;
    for (size_t q = 0; q < sizeof blocks / sizeof blocks[0]; q++) {
      long n, nb;
      char msg[2000];
      int ok = compare(tmp("ga.dump"), tmp("gp.dump"), NULL, gmap, &o,
                       blocks[q], &n, &nb, msg, sizeof msg);
      tap_ok(ok && n == GSNAP && (blocks[q] > 1000 || nb > 1)
                 && split_both == (long)(q + 1) * GSNAP,
             "generated %s fields, blocks of %zu: %ld snapshots (up to %ld "
             "blocks) = whole bit for bit %s",
             fmts[k], blocks[q], n, nb, msg);
    }
  }
  /* a region (contacts weighted by their branch inside) and single-pass
   * rattlers (no graph kept) */
  gn_region reg;
  gn_errctx e;
  int rc = gn_region_parse("slab:z:2:5", &reg, &e);
  gn_state_opts orr = o;
  orr.region = &reg;
  long n, nb;
  char msg[2000];
  int ok = rc == GN_OK
           && compare(tmp("ga.dump"), tmp("gp.dump"), NULL, gmap, &orr, 50, &n,
                      &nb, msg, sizeof msg);
  tap_ok(ok && n == GSNAP, "a region slab:z:2:5, blocks of 50: = whole %s",
         rc == GN_OK ? msg : e.msg);
  gn_state_opts os = o;
  os.single_pass = 1;
  os.cmin = 2;
  ok = compare(tmp("ga.dump"), tmp("gp.dump"), NULL, gmap, &os, 50, &n, &nb,
               msg, sizeof msg);
  tap_ok(ok && n == GSNAP, "single-pass rattlers, cmin 2, blocks of 50 %s",
         msg);
  /* the classes without the sub-networks (no f, l, n kept), without mu
   * (no |f_t|), and with the dumped normal */
  gn_state_opts ok2 = o;
  ok2.want = GN_STATE_WANT_ALL & ~GN_STATE_WANT_SUBNET;
  ok2.mu = NAN;
  ok = compare(tmp("ga.dump"), tmp("gp.dump"), NULL, gmap, &ok2, 64, &n, &nb,
               msg, sizeof msg);
  tap_ok(ok && n == GSNAP,
         "the classes without sub-networks or mu, blocks of 64 = whole %s",
         msg);
  gn_state_opts oc = o;
  oc.external = 1;
  tap_ok(!gn_state_streams(&oc) && gn_state_streams(&o),
         "the external forces need the whole snapshot, the classes do not");
  gn_state_stream *ss = NULL;
  gn_state_stream_create(&ss, NULL);
  gn_snapshot s;
  gn_snapshot_init(&s);
  tap_ok(gn_state_begin(ss, &s, &oc, NULL) == GN_EINVAL,
         "gn_state_begin refuses the external forces (GN_EINVAL)");
  gn_state_stream_free(&ss);
  gn_state_stream_free(&ss);
  tap_ok(ss == NULL, "gn_state_stream_free sets NULL, takes NULL");
}

/* The classes' window (gn_state_stream_window): records of the contacts
 * near the threshold only, the same state bit for bit when it holds the
 * threshold's bucket, GN_ELOSS (never a wrong state) when not. */
static void
windowed(void)
{
  gn_state_opts o;
  streamable_opts(&o);
  o.mu = 0.005;
  static const size_t blocks[] = { 1, 64, 333 };
  long n, nb;
  char msg[2000];
  /* forces spread as an exponential law (most buckets summed whole), in
   * random order: the window holds, with a few of the records; blocks
   * of 64 and 333 end mid-particle (the contacts are listed by particle) */
  generate(tmp("wa.dump"), tmp("wp.dump"), "%.17g", 10);
  g_sample = 200; /* the first 200 to 333 contacts (of ~650) estimate it */
  for (size_t q = 0; q < sizeof blocks / sizeof blocks[0]; q++) {
    g_window = 4;
    g_nloss = 0;
    g_records = g_contacts = 0;
    int ok = compare(tmp("wa.dump"), tmp("wp.dump"), NULL, gmap, &o, blocks[q],
                     &n, &nb, msg, sizeof msg);
    tap_ok(ok && n == GSNAP && nb > 1 && g_nloss == 0 && g_records > 0
               && 4 * g_records < 3 * g_contacts,
           "window 4, sample 200, exponential forces, blocks of %zu: = whole "
           "bit for bit, %zu records for up to %zu contacts %s",
           blocks[q], g_records, g_contacts, msg);
  }
  /* no window: a record of every counted contact */
  g_window = 0;
  g_records = g_contacts = 0;
  int ok = compare(tmp("wa.dump"), tmp("wp.dump"), NULL, gmap, &o, 64, &n, &nb,
                   msg, sizeof msg);
  tap_ok(ok && n == GSNAP && 2 * g_records > g_contacts,
         "window 0: = whole, %zu records for up to %zu contacts %s", g_records,
         g_contacts, msg);
  /* f_n growing 5x along the listing: the first block's <f_n> is far
   * from the snapshot's, the window misses, and the end says so */
  generate(tmp("wa.dump"), tmp("wp.dump"), "%.17g", 10 - 1);
  g_window = 2;
  g_loss_ok = 1;
  g_nloss = 0;
  ok = compare(tmp("wa.dump"), tmp("wp.dump"), NULL, gmap, &o, 64, &n, &nb, msg,
               sizeof msg);
  tap_ok(ok && n == GSNAP && g_nloss == GSNAP,
         "window 2, f_n growing along the listing: GN_ELOSS at every snapshot "
         "(%ld of %ld) %s",
         g_nloss, n, msg);
  g_loss_ok = 0;
  g_window = 0;
  g_sample = 0;
  ok = compare(tmp("wa.dump"), tmp("wp.dump"), NULL, gmap, &o, 64, &n, &nb, msg,
               sizeof msg);
  tap_ok(ok && n == GSNAP, "the same without a window: = whole %s", msg);
  /* a whole snapshot in one block: its window is set on itself */
  g_window = 2;
  ok = compare(tmp("wa.dump"), tmp("wp.dump"), NULL, gmap, &o, 1000000, &n, &nb,
               msg, sizeof msg);
  tap_ok(ok && n == GSNAP, "window 2, one block a snapshot: = whole %s", msg);
  g_window = 0;
  gn_state_stream *ss = NULL;
  gn_state_stream_create(&ss, NULL);
  tap_ok(gn_state_stream_window(ss, -1, 0) == GN_EINVAL
             && gn_state_stream_window(NULL, 2, 0) == GN_EINVAL
             && gn_state_stream_window(ss, 0, 0) == GN_OK
             && gn_state_stream_records(NULL) == 0,
         "gn_state_stream_window refuses keys < 0 and NULL");
  gn_state_stream_free(&ss);
}

/* ---- a snapshot in memory, added in pieces -------------------------- */

/* The contacts a..b of s as a snapshot of their own (the same particles):
 * the view gn_state_add gets of a block. */
static gn_snapshot
piece(const gn_snapshot *s, size_t a, size_t b)
{
  gn_snapshot v = *s;
  v.m = b - a;
  v.i = s->i + a;
  v.j = s->j + a;
  v.f = s->f + 3 * a;
  v.ft = s->ft + 3 * a;
  v.normal = s->normal + 3 * a;
  v.delta = s->delta + a;
  return v;
}

/* 300 spheres in a periodic box of 8^3, 1500 random pairs (some at a
 * negative overlap, some across the box) with a force, a tangential force
 * and a dumped normal that is not l/|l| (tilted): the streamed state with
 * the dump's normal, mu and a region = gn_state_compute's bit for bit.
 * (The LAMMPS reader gives no normal, so the files above cannot.) */
static void
in_memory(void)
{
  enum { N = 300, M = 1500 };
  gn_snapshot s;
  gn_snapshot_init(&s);
  s.n = N;
  s.m = M;
  s.has = GN_SNAPSHOT_HAS_DELTA | GN_SNAPSHOT_HAS_NORMAL | GN_SNAPSHOT_HAS_FT;
  for (int k = 0; k < 3; k++) {
    s.box.lo[k] = 0;
    s.box.hi[k] = 8;
    s.box.periodic[k] = 1;
  }
  s.id = calloc(N, sizeof *s.id);
  s.x = calloc(3 * N, sizeof *s.x);
  s.r = calloc(N, sizeof *s.r);
  s.i = calloc(M, sizeof *s.i);
  s.j = calloc(M, sizeof *s.j);
  s.f = calloc(3 * M, sizeof *s.f);
  s.ft = calloc(3 * M, sizeof *s.ft);
  s.normal = calloc(3 * M, sizeof *s.normal);
  s.delta = calloc(M, sizeof *s.delta);
  if (!s.id || !s.x || !s.r || !s.i || !s.j || !s.f || !s.ft || !s.normal
      || !s.delta)
    exit(99);
  uint64_t rng = 777;
#define U01() ((double)(tu_xorshift64(&rng) >> 11) * 0x1p-53)
  for (size_t p = 0; p < N; p++) {
    s.id[p] = (long)p + 1;
    for (int d = 0; d < 3; d++)
      s.x[3 * p + d] = 8 * U01();
    s.r[p] = 0.4 + 0.2 * U01();
  }
  for (size_t c = 0; c < M; c++) {
    s.i[c] = tu_xorshift64(&rng) % N;
    s.j[c] = (s.i[c] + 1 + tu_xorshift64(&rng) % (N - 1)) % N;
    double n2 = 0;
    for (int d = 0; d < 3; d++) {
      s.f[3 * c + d] = 10 * (U01() - 0.3);
      s.ft[3 * c + d] = U01() - 0.5;
      s.normal[3 * c + d] = U01() - 0.5;
      n2 += s.normal[3 * c + d] * s.normal[3 * c + d];
    }
    for (int d = 0; d < 3; d++)
      s.normal[3 * c + d] /= sqrt(n2);
    s.delta[c] = U01() - 0.1; /* a tenth open */
  }
#undef U01
  gn_region reg;
  int rrc = gn_region_parse("slab:z:2:5", &reg, NULL);
  static const size_t blocks[] = { 1, 37, 1500 };
  for (int variant = 0; variant < 2; variant++)
    for (size_t q = 0; q < sizeof blocks / sizeof blocks[0]; q++) {
      gn_state_opts o;
      gn_state_opts_init(&o);
      o.normal = GN_STATE_NORMAL_DUMP;
      o.mu = 0.1;
      if (variant == 1)
        o.region = rrc == GN_OK ? &reg : NULL;
      gn_state_work w;
      memset(&w, 0, sizeof w);
      gn_state a, b;
      gn_state_stream *ss = NULL;
      gn_state_stream_create(&ss, NULL);
      int ra = gn_state_compute(&s, &o, &w, &a, NULL);
      int rb = gn_state_begin(ss, &s, &o, NULL);
      for (size_t k = 0; k < M && rb == GN_OK; k += blocks[q]) {
        gn_snapshot v = piece(&s, k, k + blocks[q] < M ? k + blocks[q] : M);
        rb = gn_state_add(ss, &v, NULL);
      }
      if (rb == GN_OK)
        rb = gn_state_end(ss, &s, &b, NULL);
      const char *what = "";
      int ok = ra == GN_OK && rb == GN_OK && same_state(&a, &b, &what);
      tap_ok(ok && a.open > 0 && a.n_strong > 0 && a.n_weak > 0
                 && a.n_sliding > 0 && a.n_sticking > 0
                 && (variant == 0 || o.region),
             "in memory, the dump's normal, mu%s, blocks of %zu: streamed = "
             "whole bit for bit %s (%g strong, %g sliding, %zu open)",
             variant ? ", a region" : "", blocks[q], what, a.n_strong,
             a.n_sliding, a.open);
      gn_state_stream_free(&ss);
      gn_state_work_free(&w);
    }
  gn_snapshot_free(&s);
}

static void
bad_inputs(void)
{
  static const struct {
    int bad;
    const char *what, *expect;
  } cases[] = {
    { 1, "a pair listed again as (j, i), in block 11", "listed twice" },
    { 2, "a pair listed again as (i, j) at once", "listed twice" },
    { 3, "a self contact", "with itself" },
    { 4, "a nan force", "nan" },
    { 5, "a self contact, then a non-numeric field 10 blocks later",
      "non-numeric" },
    { 6, "an unknown atom id", "not in the atom dump" },
    { 8, "a short row", "fields" },
  };
  gn_state_opts o;
  streamable_opts(&o);
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    generate(tmp("ba.dump"), tmp("bp.dump"), "%.17g", cases[k].bad);
    long n, nb;
    char msg[2000];
    int ok = compare(tmp("ba.dump"), tmp("bp.dump"), NULL, gmap, &o, 64, &n,
                     &nb, msg, sizeof msg);
    tap_ok(ok && n == 1 && strstr(msg, cases[k].expect) && strstr(msg, ":"),
           "%s: refused as when read whole, after 1 snapshot: %s",
           cases[k].what, msg);
  }
  /* a consumer's error stops the reading with it */
  generate(tmp("ba.dump"), tmp("bp.dump"), "%.17g", 0);
  gn_io_reader *r = NULL;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot s;
  gn_snapshot_init(&s);
  gn_state_opts oo;
  streamable_opts(&oo);
  consumer c = { NULL, &oo, GN_OK, 0, 0, 3 };
  gn_state_stream_create(&c.ss, NULL);
  int rc = tu_open_lammps(&r, tmp("ba.dump"), tmp("bp.dump"), NULL, gmap, &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next_blocks(r, &s, 100, take, &c, &e);
  int rc2 = gn_io_reader_next_blocks(r, &s, 100, take, &c, &e);
  tap_ok(rc == GN_ENOMEM && rc2 == GN_ENOMEM && c.seen == 3
             && strstr(e.msg, "consumer says no") && s.n == 0,
         "the consumer's error at block 3 ends the reading (sticky, s "
         "emptied): %d %d after %ld blocks: %s",
         rc, rc2, c.seen, e.msg);
  gn_io_reader_close(&r);
  rc = tu_open_lammps(&r, tmp("ba.dump"), tmp("bp.dump"), NULL, gmap, &e);
  tap_ok(rc == GN_OK
             && gn_io_reader_next_blocks(r, &s, 0, take, &c, &e) == GN_EINVAL,
         "a block size 0 refused (GN_EINVAL)");
  gn_state_stream_free(&c.ss);
  gn_snapshot_free(&s);
  gn_io_reader_close(&r);
}

int
main(void)
{
  const char *td = getenv("TMPDIR");
  snprintf(tmpdir, sizeof tmpdir, "%s/test-stream.XXXXXX",
           td && *td ? td : "/tmp");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 99;
  }
  const char *src = getenv("top_srcdir");
  snprintf(data, sizeof data, "%s/tests/data/lammps", src && *src ? src : ".");
  real_data();
  generated();
  windowed();
  in_memory();
  bad_inputs();
  if (tu_rmtree(tmpdir))
    tap_diag("could not remove %s", tmpdir);
  return tap_done();
}
