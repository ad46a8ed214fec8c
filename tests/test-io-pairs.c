/* test-io-pairs.c -- the reader's test that each particle pair is listed
 * once (lib/io/validate.c check_pairs), on contact lists grouped by their
 * first atom as dump writers list them (the path without the counting
 * sort, grouped_once) and on lists that are not.
 *
 * Reference: a brute-force search over all pairs of listings, O(m^2): the
 * first listing k2 (in the order read) of a pair {a, b} met before at some
 * k1 < k2, in either order, (a, b) or (b, a).  The reader must refuse
 * exactly the lists that have one, naming the line of k2 and of the first
 * listing of its pair; and read the others.  Inputs: random LAMMPS atom and
 * contact dumps of 40 atoms: each atom's partners in a group (partners
 * below and above it), with a repeated pair put in as (a, b) again in a's
 * group or as (b, a) in b's group (before or after a's), some lists
 * shuffled (not grouped), and one list of a long group with many partners
 * listing it again the other way round (the scan's budget; no pair
 * twice).  Then the finite test of the values (validate.c all_finite,
 * two values at a time and a tail): a writer given a snapshot of 3 or 4
 * particles (9 or 12 coordinates) with a NaN, +inf or -inf at each place
 * in turn refuses it (non-finite); with -0, DBL_MAX, DBL_MIN / 2 and
 * 5e-324 there, which are finite, takes it.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_io.h>
#include <granum/gn_snapshot.h>

#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

#define NATOM 40
#define MAXC 400

static uint64_t rng = 0x2545f4914f6cdd1du;
static unsigned
rnd(unsigned n)
{
  return (unsigned)(tu_xorshift64star(&rng) % n);
}

static char dir[512];

/* The atom dump of NATOM atoms on a line (ids 1..NATOM) and the contact
 * dump of the m listings id1[k] id2[k]. */
static void
write_dumps(const char *ap, const char *pp, const int *id1, const int *id2,
            int m)
{
  FILE *f = fopen(ap, "w");
  if (!f)
    exit(99);
  fprintf(f, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%d\n", NATOM);
  fprintf(f, "ITEM: BOX BOUNDS pp pp pp\n0 %d\n0 4\n0 4\n", 2 * NATOM);
  fprintf(f, "ITEM: ATOMS id type x y z radius\n");
  for (int a = 1; a <= NATOM; a++)
    fprintf(f, "%d 1 %d.5 1.5 1.5 0.6\n", a, 2 * a - 2);
  fclose(f);
  f = fopen(pp, "w");
  if (!f)
    exit(99);
  fprintf(f, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n%d\n", m);
  fprintf(f, "ITEM: BOX BOUNDS pp pp pp\n0 %d\n0 4\n0 4\n", 2 * NATOM);
  fprintf(f, "ITEM: ENTRIES index id1 id2 fx fy fz\n");
  for (int k = 0; k < m; k++)
    fprintf(f, "%d %d %d 1.5 -0.25 0.125\n", k + 1, id1[k], id2[k]);
  fclose(f);
}

/* The brute-force answer: the first repeating listing (-1: none) and the
 * first listing of its pair in *first. */
static int
first_repeat(const int *id1, const int *id2, int m, int *first)
{
  for (int k2 = 0; k2 < m; k2++)
    for (int k1 = 0; k1 < k2; k1++)
      if ((id1[k1] == id1[k2] && id2[k1] == id2[k2])
          || (id1[k1] == id2[k2] && id2[k1] == id1[k2])) {
        *first = k1;
        return k2;
      }
  return -1;
}

/* Read the dumps; 1 when the reader does as the brute force says (why
 * says what it did). */
static int
agrees(const int *id1, const int *id2, int m, char *why, size_t whylen)
{
  char ap[600], pp[600];
  snprintf(ap, sizeof ap, "%s/a.dump", dir);
  snprintf(pp, sizeof pp, "%s/p.dump", dir);
  write_dumps(ap, pp, id1, id2, m);
  int first = -1, bad = first_repeat(id1, id2, m, &first);
  gn_io_reader *r = NULL;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = tu_open_lammps(&r, ap, pp, NULL, "id1=id1,id2=id2,fx=fx,fy=fy,fz=fz",
                          &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(r, &s, &e);
  char msg[1200];
  gn_errctx_format(&e, msg, sizeof msg);
  int ok;
  if (bad < 0) {
    ok = rc == GN_OK && s.m == (size_t)m;
  } else {
    /* the header's 9 lines, then the rows: listing k on line 10 + k */
    char want[200];
    snprintf(want, sizeof want,
             "p.dump:%d: contact %d-%d listed twice (first at line %d)",
             10 + bad, id1[bad], id2[bad], 10 + first);
    ok = rc == GN_EFORMAT && strstr(msg, want) != NULL;
  }
  snprintf(why, whylen, "m %d, first repeat %d (of %d): rc %d %s", m, bad,
           first, rc, rc == GN_OK ? "" : msg);
  gn_io_reader_close(&r);
  gn_snapshot_free(&s);
  return ok;
}

/* A random list grouped by the first atom: each atom a its partners b
 * (b != a, each pair once) as (a, b); then, with repeat, one pair of it
 * listed again as (a, b) in a's group or as (b, a) in b's group; with
 * shuffle, two listings swapped.  Returns m. */
static int
random_list(int *id1, int *id2, int repeat, int shuffle)
{
  static unsigned char used[NATOM + 1][NATOM + 1];
  memset(used, 0, sizeof used);
  int m = 0;
  for (int a = 1; a <= NATOM; a++) {
    int deg = (int)rnd(6);
    for (int q = 0; q < deg && m < MAXC - 2; q++) {
      int b = 1 + (int)rnd(NATOM);
      if (b == a || used[a][b])
        continue;
      used[a][b] = used[b][a] = 1;
      id1[m] = a;
      id2[m] = b;
      m++;
    }
  }
  if (repeat && m > 0) {
    int k = (int)rnd((unsigned)m), a = id1[k], b = id2[k];
    int rev = (int)rnd(2), g = rev ? b : a, o = rev ? a : b;
    /* the place: anywhere within group g (its end when g has none) */
    int lo = 0;
    while (lo < m && id1[lo] < g)
      lo++;
    int hi = lo;
    while (hi < m && id1[hi] == g)
      hi++;
    int at = lo + (int)rnd((unsigned)(hi - lo + 1));
    memmove(id1 + at + 1, id1 + at, (size_t)(m - at) * sizeof *id1);
    memmove(id2 + at + 1, id2 + at, (size_t)(m - at) * sizeof *id2);
    id1[at] = g;
    id2[at] = o;
    m++;
  }
  if (shuffle && m > 1) {
    int x = (int)rnd((unsigned)m), y = (int)rnd((unsigned)m), t;
    t = id1[x], id1[x] = id1[y], id1[y] = t;
    t = id2[x], id2[x] = id2[y], id2[y] = t;
  }
  return m;
}

int
main(void)
{
  tu_scratch(dir, sizeof dir, "test-io-pairs");
  static int id1[MAXC], id2[MAXC];
  char why[1400], firstwhy[1400] = "";
  /* trials by kind: no repeat grouped, a repeat grouped, shuffled */
  long nbad[3] = { 0, 0, 0 }, nref[3] = { 0, 0, 0 }, ntrial = 300;
  for (long t = 0; t < 3 * ntrial; t++) {
    int kind = (int)(t % 3);
    int m
        = random_list(id1, id2, kind == 1 || (kind == 2 && rnd(2)), kind == 2);
    int first;
    nref[kind] += first_repeat(id1, id2, m, &first) >= 0;
    if (!agrees(id1, id2, m, why, sizeof why) && nbad[kind]++ == 0)
      snprintf(firstwhy, sizeof firstwhy, "%s", why);
  }
  tap_ok(nbad[0] == 0 && nref[0] == 0,
         "grouped lists, each pair once: all %ld read%s%s", ntrial,
         nbad[0] ? ": " : "", nbad[0] ? firstwhy : "");
  tap_ok(nbad[1] == 0 && nref[1] == ntrial,
         "grouped lists with a pair again, (a, b) or (b, a): all %ld refused "
         "at the brute force's line%s%s",
         ntrial, nbad[1] ? ": " : "", nbad[1] ? firstwhy : "");
  tap_ok(nbad[2] == 0 && nref[2] > ntrial / 4 && nref[2] < ntrial,
         "lists with two listings swapped, %ld of %ld with a pair again: as "
         "the brute force "
         "says%s%s",
         nref[2], ntrial, nbad[2] ? ": " : "", nbad[2] ? firstwhy : "");
  /* atom 1 with partners 2..20, then atoms 21..40 each listing atom 1
   * (new pairs): each scan of group 1 (19 listings) spends the budget of
   * m = 39 by the third, and the counting sort decides */
  int m = 0;
  for (int b = 2; b <= 20; b++)
    id1[m] = 1, id2[m++] = b;
  for (int b = 21; b <= NATOM; b++)
    id1[m] = b, id2[m++] = 1;
  int ok = agrees(id1, id2, m, why, sizeof why);
  id1[m] = NATOM, id2[m++] = 1; /* and (40, 1) again */
  int ok2 = agrees(id1, id2, m, why, sizeof why);
  tap_ok(ok && ok2,
         "a group of 19 and 20 partners listing it again the other way "
         "round (the scan's budget spent): read, and a pair twice after it "
         "refused: %s",
         why);
  /* the finite test at each place of x */
  long nwrong = 0, ntry = 0;
  char firstbad[700] = "";
  const double nonfin[3] = { NAN, INFINITY, -INFINITY },
               fin[4] = { -0.0, DBL_MAX, DBL_MIN / 2, 5e-324 };
  for (size_t n = 3; n <= 4; n++)
    for (size_t k = 0; k < 3 * n; k++)
      for (int q = 0; q < 7; q++) {
        gn_snapshot s;
        gn_snapshot_init(&s);
        s.box.hi[0] = s.box.hi[1] = s.box.hi[2] = 10;
        gn_snapshot_reserve_particles(&s, n, 0);
        for (size_t p = 0; p < n; p++) {
          double x[3] = { 1.0 + (double)p, 2, 3 };
          gn_snapshot_add_particle(&s, (long)p + 1, x, 0.5);
        }
        s.x[k] = q < 3 ? nonfin[q] : fin[q - 3];
        char path[600];
        snprintf(path, sizeof path, "%s/w.dump", dir);
        gn_io_writer *w = NULL;
        gn_errctx e;
        gn_errctx_clear(&e);
        int rc = gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, path, &e);
        if (rc == GN_OK)
          rc = gn_io_writer_put(w, &s, &e);
        gn_io_writer_close(&w, 0, &e);
        int right = q < 3 ? rc == GN_EINVAL && strstr(e.msg, "non-finite")
                          : rc == GN_OK;
        ntry++;
        if (!right && nwrong++ == 0)
          snprintf(firstbad, sizeof firstbad, "n %zu, x[%zu] = %g: rc %d %s", n,
                   k, s.x[k], rc, rc == GN_OK ? "" : e.msg);
        gn_snapshot_free(&s);
      }
  tap_ok(nwrong == 0 && ntry == 7 * 21,
         "a NaN or an inf at each of 9 and 12 coordinates refused, -0, "
         "DBL_MAX and subnormals there taken: %ld of %ld wrong%s%s",
         nwrong, ntry, nwrong ? ": " : "", firstbad);
  if (tu_rmtree(dir))
    tap_diag("could not remove %s", dir);
  return tap_done();
}
