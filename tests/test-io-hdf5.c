/* test-io-hdf5.c -- granum's HDF5 layout (lib/io_hdf5.c): write, read
 * back bit for bit, and reject what is not a granum HDF5 dump.
 *
 * Reference: the snapshots written (every optional field, a wall contact,
 * an empty snapshot, awkward doubles: -0, subnormals, 1 ulp from 1, huge)
 * compared with memcmp to what is read back.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include <granum/gn_io.h>
#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

static uint64_t rng = 88172645463325252u;
static double
rnd(void)
{
  tu_xorshift64(&rng);
  static const double odd[] = { -0.0,
                                4.9406564584124654e-324,
                                2.2250738585072009e-308,
                                1.0000000000000002,
                                1.7976931348623157e308,
                                -1e-300 };
  if (rng % 7 == 0)
    return odd[(rng >> 8) % 6];
  return ldexp((double)(rng >> 11), (int)(rng % 64) - 80)
         * ((rng & 1) ? -1 : 1);
}

static void
fill(gn_snapshot *s, size_t n, size_t m, unsigned has, long step)
{
  gn_snapshot_clear(s);
  s->step = step;
  s->box.lo[0] = -1.5;
  s->box.hi[0] = 2.25;
  /* an odd but valid edge (the readers refuse lo >= hi, an infinite edge) */
  s->box.lo[1] = rnd();
  s->box.hi[1] = rnd();
  if (s->box.lo[1] > s->box.hi[1]) {
    double t = s->box.lo[1];
    s->box.lo[1] = s->box.hi[1];
    s->box.hi[1] = t;
  }
  if (!(s->box.hi[1] > s->box.lo[1])
      || !isfinite(s->box.hi[1] - s->box.lo[1])) {
    s->box.lo[1] = -1e-300;
    s->box.hi[1] = 1.0000000000000002;
  }
  s->box.lo[2] = 0;
  s->box.hi[2] = 1e-3;
  s->box.xy = 0.1;
  s->box.xz = -0.0;
  s->box.yz = 3e-17;
  s->box.periodic[0] = 1;
  s->box.periodic[2] = 1;
  if (has & GN_SNAPSHOT_HAS_TIME) {
    s->time = 0.1 + 0.2;
    s->has |= GN_SNAPSHOT_HAS_TIME;
  }
  gn_snapshot_reserve_particles(s, n, has);
  gn_snapshot_reserve_contacts(s, m, has);
  for (size_t k = 0; k < n; k++) {
    double x[3] = { rnd(), rnd(), rnd() };
    double rad = fabs(rnd());
    gn_snapshot_add_particle(s, (long)(1000 - 7 * k), x,
                             rad > 0 ? rad : 4.9406564584124654e-324);
    for (int d = 0; d < 3; d++) {
      if (has & GN_SNAPSHOT_HAS_V)
        s->v[3 * k + d] = rnd();
      if (has & GN_SNAPSHOT_HAS_OMEGA)
        s->omega[3 * k + d] = rnd();
      if (has & GN_SNAPSHOT_HAS_IMAGE)
        s->image[3 * k + d] = (int)(k % 5) - 2 - d;
    }
    if (has & GN_SNAPSHOT_HAS_MASS)
      s->mass[k] = fabs(rnd()) > 0 ? fabs(rnd()) + 5e-324 : 1.5;
    if (has & GN_SNAPSHOT_HAS_SPECIES)
      s->species[k] = (int)k % 3;
  }
  for (size_t c = 0; c < m; c++) {
    double f[3] = { rnd(), rnd(), rnd() };
    /* each pair once (offsets 1 + c / n < n / 2) */
    gn_snapshot_add_contact(
        s, c % n, c == 1 ? GN_SNAPSHOT_NO_PARTICLE : (c % n + 1 + c / n) % n,
        f);
    for (int d = 0; d < 3; d++) {
      if (has & GN_SNAPSHOT_HAS_FT)
        s->ft[3 * c + d] = rnd();
      if (has & GN_SNAPSHOT_HAS_BRANCH)
        s->branch[3 * c + d] = rnd();
      if (has & GN_SNAPSHOT_HAS_CPOINT)
        s->cpoint[3 * c + d] = rnd();
    }
    if (has & GN_SNAPSHOT_HAS_DELTA)
      s->delta[c] = rnd();
    if (has & GN_SNAPSHOT_HAS_DELTA_T)
      s->delta_t[c] = rnd();
  }
}

#define SAME(field, count)                                                     \
  ((count) == 0 || (!a->field && !b->field)                                    \
   || (a->field && b->field                                                    \
       && !memcmp(a->field, b->field, (count) * sizeof *a->field)))
static int
identical(const gn_snapshot *a, const gn_snapshot *b)
{
  size_t n = a->n, m = a->m;
  if (a->n != b->n || a->m != b->m || a->has != b->has || a->step != b->step)
    return 0;
  if (memcmp(&a->box, &b->box, sizeof a->box))
    return 0;
  if ((a->has & GN_SNAPSHOT_HAS_TIME)
      && memcmp(&a->time, &b->time, sizeof a->time))
    return 0;
  unsigned h = a->has;
  return SAME(id, n) && SAME(x, 3 * n) && SAME(r, n)
         && (!(h & GN_SNAPSHOT_HAS_V) || SAME(v, 3 * n))
         && (!(h & GN_SNAPSHOT_HAS_OMEGA) || SAME(omega, 3 * n))
         && (!(h & GN_SNAPSHOT_HAS_MASS) || SAME(mass, n))
         && (!(h & GN_SNAPSHOT_HAS_IMAGE) || SAME(image, 3 * n))
         && (!(h & GN_SNAPSHOT_HAS_SPECIES) || SAME(species, n)) && SAME(i, m)
         && SAME(j, m) && SAME(f, 3 * m)
         && (!(h & GN_SNAPSHOT_HAS_FT) || SAME(ft, 3 * m))
         && (!(h & GN_SNAPSHOT_HAS_BRANCH) || SAME(branch, 3 * m))
         && (!(h & GN_SNAPSHOT_HAS_CPOINT) || SAME(cpoint, 3 * m))
         && (!(h & GN_SNAPSHOT_HAS_DELTA) || SAME(delta, m))
         && (!(h & GN_SNAPSHOT_HAS_DELTA_T) || SAME(delta_t, m));
}

/* The damaged-file cases below: fid, o's file opened read-write, was
 * damaged with the HDF5 API (st < 0: that failed); closes fid, then reads
 * the first n snapshots of the file into status[0..n-1] (every one GN_EIO
 * when the damage was not made or the file does not open).  1 when the
 * damage was made. */
static int
read_statuses(hid_t fid, herr_t st, const gn_io_reader_opts *o, gn_snapshot *s,
              gn_errctx *e, int n, int *status)
{
  if (fid < 0 || H5Fclose(fid) < 0)
    st = -1;
  gn_io_reader *r;
  for (int k = 0; k < n; k++)
    status[k] = GN_EIO;
  if (st < 0 || gn_io_reader_open(&r, o, e) != GN_OK)
    return st >= 0;
  for (int k = 0; k < n; k++)
    status[k] = gn_io_reader_next(r, s, e);
  gn_io_reader_close(&r);
  return 1;
}

int
main(void)
{
  char dir[256], path[300], path2[300];
  tu_scratch(dir, sizeof dir, "test-io-hdf5");
  snprintf(path, sizeof path, "%s/t.h5", dir);
  snprintf(path2, sizeof path2, "%s/u.h5", dir);

  enum { NS = 4 };
  gn_snapshot w[NS];
  unsigned all = GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_OMEGA
                 | GN_SNAPSHOT_HAS_MASS | GN_SNAPSHOT_HAS_IMAGE
                 | GN_SNAPSHOT_HAS_FT | GN_SNAPSHOT_HAS_BRANCH
                 | GN_SNAPSHOT_HAS_CPOINT | GN_SNAPSHOT_HAS_DELTA
                 | GN_SNAPSHOT_HAS_DELTA_T | GN_SNAPSHOT_HAS_TIME
                 | GN_SNAPSHOT_HAS_SPECIES;
  for (int k = 0; k < NS; k++)
    gn_snapshot_init(&w[k]);
  fill(&w[0], 50, 120, all, 0);
  fill(&w[1], 7, 9, GN_SNAPSHOT_HAS_BRANCH, 1000);
  fill(&w[2], 0, 0, 0, 2000); /* empty */
  fill(&w[3], 3, 0, GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS,
       -5); /* zero contacts */

  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_writer *wr;
  int rc = gn_io_writer_open(&wr, GN_IO_FORMAT_HDF5, path, &e);
  int refused = GN_OK;
  for (int k = 0; k < NS && rc == GN_OK; k++) {
    rc = gn_io_writer_put(wr, &w[k], &e);
    if (k == 2) { /* the empty one: refused (no reader would take it) */
      refused = rc;
      rc = GN_OK;
    }
  }
  tap_ok(rc == GN_OK, "wrote %d snapshots (%s)", NS - 1, e.msg);
  tap_ok(refused == GN_EINVAL, "an empty snapshot is refused by the writer");
  tap_ok(access(path, F_OK) != 0, "nothing at the path before the commit");
  rc = gn_io_writer_close(&wr, 1, &e);
  tap_ok(rc == GN_OK && access(path, F_OK) == 0, "committed close (%s)", e.msg);

  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = path; /* format from the .h5 suffix */
  gn_io_reader *r;
  gn_snapshot s;
  gn_snapshot_init(&s);
  rc = gn_io_reader_open(&r, &o, &e);
  tap_ok(rc == GN_OK, "opened (format guessed from .h5) (%s)", e.msg);
  if (rc == GN_OK) {
    const char *what[NS]
        = { "every optional field, a wall contact, odd doubles", "branch only",
            "an empty snapshot", "zero contacts" };
    for (int k = 0; k < NS; k++) {
      if (k == 2)
        continue; /* not written */
      rc = gn_io_reader_next(r, &s, &e);
      tap_ok(rc == GN_OK && identical(&w[k], &s),
             "snapshot %d (%s) read back bit for bit (%s)", k, what[k], e.msg);
    }
    rc = gn_io_reader_next(r, &s, &e);
    tap_ok(rc == GN_EOF, "then end of input");
    gn_io_reader_close(&r);
  }

  /* a damaged granum file: the x of snapshot 1 removed with the HDF5 API */
  {
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    herr_t st
        = fid < 0 ? -1
                  : H5Ldelete(fid, "snapshot_0000001/particles/x", H5P_DEFAULT);
    o.path = path;
    int rr[2];
    int made = read_statuses(fid, st, &o, &s, &e, 2, rr);
    int r0 = rr[0], r1 = rr[1];
    tap_ok(made && r0 == GN_OK && r1 == GN_EFORMAT && !strcmp(e.file, path)
               && strstr(e.msg, "snapshot_0000001/particles/x: missing"),
           "a dataset removed: error names the group (%s)", e.msg);
  }

  /* two optional datasets of snapshot 0 removed: the reading stops at v,
   * and the error names it (it named "particles/v/omega", an object that
   * is not in any file, when the reading went on to omega) */
  {
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    herr_t st
        = fid < 0 ? -1
                  : H5Ldelete(fid, "snapshot_0000000/particles/v", H5P_DEFAULT);
    if (st >= 0)
      st = H5Ldelete(fid, "snapshot_0000000/particles/omega", H5P_DEFAULT);
    o.path = path;
    int r0;
    int made = read_statuses(fid, st, &o, &s, &e, 1, &r0);
    tap_ok(made && r0 == GN_EFORMAT && !strcmp(e.file, path)
               && strstr(e.msg, "snapshot_0000000/particles/v: missing")
               && !strstr(e.msg, "omega"),
           "v and omega removed: the error names the first, v (%s)", e.msg);
  }

  /* then x removed too: the error names x, the first dataset that fails,
   * not v, which follows (what a reader that went on past x would report
   * last; that the reading stops at x, rather than keeping the first error,
   * is not visible from here) */
  {
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    herr_t st
        = fid < 0 ? -1
                  : H5Ldelete(fid, "snapshot_0000000/particles/x", H5P_DEFAULT);
    o.path = path;
    int r0;
    int made = read_statuses(fid, st, &o, &s, &e, 1, &r0);
    tap_ok(made && r0 == GN_EFORMAT && !strcmp(e.file, path)
               && strstr(e.msg, "snapshot_0000000/particles/x: missing")
               && !strstr(e.msg, "/v"),
           "x, v and omega removed: the error names the first, x (%s)", e.msg);
  }

  /* a damaged granum file: snapshot 0's particles/id replaced by a dataset
   * of rank 4: refused, naming the group.  (The overflow this case found --
   * H5Sget_simple_extent_dims writing 4 dimensions into room for 2 -- is
   * inside libhdf5, which ASan does not instrument: this test passed
   * before the fix too, because read_ds refuses the rank afterwards.) */
  {
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    herr_t st = fid < 0 ? -1
                        : H5Ldelete(fid, "snapshot_0000000/particles/id",
                                    H5P_DEFAULT);
    hsize_t dims[4] = { 2, 2, 2, 2 };
    hid_t sp = st < 0 ? -1 : H5Screate_simple(4, dims, NULL);
    hid_t d = sp < 0 ? -1
                     : H5Dcreate2(fid, "snapshot_0000000/particles/id",
                                  H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                                  H5P_DEFAULT);
    if (d < 0 || H5Dclose(d) < 0 || H5Sclose(sp) < 0)
      st = -1;
    o.path = path;
    int r0;
    int made = read_statuses(fid, st, &o, &s, &e, 1, &r0);
    tap_ok(made && r0 == GN_EFORMAT && !strcmp(e.file, path)
               && strstr(e.msg, "snapshot_0000000/particles"),
           "particles/id of rank 4: refused, naming the group (%s)", e.msg);
  }

  /* an uncommitted writer leaves nothing */
  rc = gn_io_writer_open(&wr, GN_IO_FORMAT_HDF5, path2, &e);
  if (rc == GN_OK)
    rc = gn_io_writer_put(wr, &w[1], &e);
  if (rc == GN_OK)
    rc = gn_io_writer_close(&wr, 0, &e);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "ls '%s' | grep -c u.h5 >/dev/null", dir);
  tap_ok(rc == GN_OK && access(path2, F_OK) != 0 && system(cmd) != 0,
         "an aborted write leaves neither the file nor its temporary");

  /* not a granum HDF5 file; not HDF5 at all; stdout */
  FILE *f = fopen(path2, "w");
  fputs("not hdf5\n", f);
  fclose(f);
  o.path = path2;
  o.format = GN_IO_FORMAT_HDF5;
  rc = gn_io_reader_open(&r, &o, &e);
  tap_ok(rc == GN_EFORMAT && strstr(e.msg, "no HDF5 signature")
             && !strcmp(e.file, path2),
         "a text file: %s", e.msg);
  rc = gn_io_writer_open(&wr, GN_IO_FORMAT_HDF5, "-", &e);
  tap_ok(rc == GN_EINVAL, "HDF5 to stdout refused: %s", e.msg);

  for (int k = 0; k < NS; k++)
    gn_snapshot_free(&w[k]);
  gn_snapshot_free(&s);
  if (tu_rmtree(dir))
    tap_diag("could not remove %s", dir);
  return tap_done();
}
