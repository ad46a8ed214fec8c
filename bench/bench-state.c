/* bench-state.c -- throughput of the native dump reader and of the state
 * analysis (gn_state_compute), against `wc -l` and against numpy (bench/
 * bench-state.py: numpy.loadtxt per section + the same stress sum) on the
 * same file in the same run.
 *
 *   bench-state OUTDIR [CONTACTS]      (make bench; CONTACTS default 4e6)
 *
 * The file (OUTDIR/bench-state.dump, deleted at the end) is written by the
 * native writer: 25000 spheres in a periodic box 40^3, snapshots of 1e5
 * contacts between random particles (dense ids 1..N), random forces, every
 * double with %.17g (17 significant digits: the parser's worst case).
 * Rows: the writer; wc -l; the reader alone; reader + the stress only
 * (--only sxx style, one pass); reader + every quantity (incl. iterative
 * rattlers, classes and sub-networks: two passes and the contact graph);
 * numpy; then the analysis alone per quantity (what --only selects), on
 * one snapshot in memory.  Accuracy: the relative difference of sum_snapshots
 * tr(sigma) from the granum value (numpy sums in another order).  Peak memory
 * of this process (getrusage): bounded by one snapshot.
 */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include <granum/gn_state.h>
#include <granum/gn_io.h>

#include "bench.h"

enum { NATOMS = 25000, PER_SNAP = 100000 };

static uint64_t rng = 0x2545f4914f6cdd1du;

static int
generate(const char *path, long nsnap)
{
  gn_errctx e;
  gn_io_writer *w;
  if (gn_io_writer_open(&w, GN_IO_FORMAT_NATIVE, path, &e) != GN_OK)
    return -1;
  gn_snapshot s;
  gn_snapshot_init(&s);
  const double L = 40.0;
  int rc = 0;
  for (long k = 0; k < nsnap && rc == 0; k++) {
    gn_snapshot_clear(&s);
    s.step = 1000 * k;
    for (int a = 0; a < 3; a++) {
      s.box.lo[a] = 0;
      s.box.hi[a] = L;
      s.box.periodic[a] = 1;
    }
    for (int p = 0; p < NATOMS; p++) {
      double x[3]
          = { L * bench_u01(&rng), L * bench_u01(&rng), L * bench_u01(&rng) };
      gn_snapshot_add_particle(&s, p + 1, x, 0.5 + 0.1 * bench_u01(&rng));
    }
    for (int c = 0; c < PER_SNAP; c++) {
      size_t i = (size_t)(bench_u01(&rng) * NATOMS),
             j = (size_t)(bench_u01(&rng) * NATOMS);
      if (i == j)
        j = (j + 1) % NATOMS;
      double f[3] = { bench_u01(&rng) - 0.2, bench_u01(&rng) - 0.5,
                      bench_u01(&rng) - 0.5 };
      gn_snapshot_add_contact(&s, i, j, f);
    }
    rc = gn_io_writer_put(w, &s, &e) == GN_OK ? 0 : -1;
  }
  gn_snapshot_free(&s);
  if (gn_io_writer_close(&w, rc == 0, &e) != GN_OK)
    rc = -1;
  return rc;
}

/* Read the file; want = 0: the reader alone.  Returns seconds; *trace the
 * sum of tr(sigma) over the snapshots, *m the contacts. */
static double
run(const char *path, unsigned want, double *trace, double *m)
{
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = path;
  o.format = GN_IO_FORMAT_NATIVE;
  gn_errctx e;
  gn_io_reader *r;
  double t0 = bench_now();
  if (gn_io_reader_open(&r, &o, &e) != GN_OK)
    return NAN;
  gn_snapshot s;
  gn_snapshot_init(&s);
  gn_state_work w;
  memset(&w, 0, sizeof w);
  gn_state_opts so;
  gn_state_opts_init(&so);
  so.want = want;
  so.mu = 0.5;
  *trace = 0;
  *m = 0;
  int rc;
  while ((rc = gn_io_reader_next(r, &s, &e)) == GN_OK) {
    *m += (double)s.m;
    if (want) {
      gn_state st;
      if (gn_state_compute(&s, &so, &w, &st, &e) != GN_OK)
        break;
      *trace += st.sigma[0] + st.sigma[4] + st.sigma[8];
    }
  }
  double t = bench_now() - t0;
  if (rc != GN_EOF)
    fprintf(stderr, "bench-state: %s:%ld: %s\n", e.file, e.line, e.msg);
  gn_io_reader_close(&r);
  gn_snapshot_free(&s);
  gn_state_work_free(&w);
  return rc == GN_EOF ? t : NAN;
}

/* The analysis alone, per quantity (what --only selects), on the first
 * snapshot held in memory: milliseconds per snapshot, best of `rep`. */
static void
per_quantity(const char *path)
{
  static const struct {
    const char *name;
    unsigned want;
  } q[] = { { "nu", GN_STATE_WANT_NU },
            { "M, C", GN_STATE_WANT_COORD },
            { "C*, phi_r, nu* (iterative)", GN_STATE_WANT_RATTLERS },
            { "stress", GN_STATE_WANT_STRESS },
            { "fabric Eq. 16", GN_STATE_WANT_FABRIC },
            { "fabric Eq. 15, g3", GN_STATE_WANT_FABRIC_V },
            { "classes", GN_STATE_WANT_CLASSES },
            { "sub-networks", GN_STATE_WANT_SUBNET },
            { "all", GN_STATE_WANT_ALL } };
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = path;
  o.format = GN_IO_FORMAT_NATIVE;
  gn_errctx e;
  gn_io_reader *r;
  gn_snapshot s;
  gn_snapshot_init(&s);
  if (gn_io_reader_open(&r, &o, &e) != GN_OK)
    return;
  int rc = gn_io_reader_next(r, &s, &e);
  gn_io_reader_close(&r);
  if (rc != GN_OK)
    return;
  gn_state_work w;
  memset(&w, 0, sizeof w);
  gn_state_opts so;
  gn_state_opts_init(&so);
  so.mu = 0.5;
  printf("# the analysis alone, per --only quantity (first snapshot in "
         "memory, %zu particles, %zu contacts; best of 10)\n",
         s.n, s.m);
  printf("quantity\tms/snapshot\tns/contact\tratio to all\n");
  double t_all = NAN, t[sizeof q / sizeof q[0]];
  for (size_t k = sizeof q / sizeof q[0]; k-- > 0;) {
    gn_state st;
    so.want = q[k].want;
    t[k] = INFINITY;
    for (int rep = 0; rep < 10; rep++) {
      double t0 = bench_now();
      gn_state_compute(&s, &so, &w, &st, &e);
      t[k] = fmin(t[k], bench_now() - t0);
    }
    if (q[k].want == GN_STATE_WANT_ALL)
      t_all = t[k];
  }
  for (size_t k = 0; k < sizeof q / sizeof q[0]; k++)
    printf("%s\t%.3f\t%.1f\t%.2f\n", q[k].name, 1e3 * t[k],
           1e9 * t[k] / (double)s.m, t[k] / t_all);
  gn_snapshot_free(&s);
  gn_state_work_free(&w);
}

static double
timed_system(const char *cmd, char *out, size_t outlen)
{
  double t0 = bench_now();
  FILE *p = popen(cmd, "r");
  if (!p)
    return NAN;
  size_t n = fread(out, 1, outlen - 1, p);
  out[n] = '\0';
  int st = pclose(p);
  double t = bench_now() - t0;
  return st == 0 ? t : NAN;
}

int
main(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr, "usage: bench-state OUTDIR [CONTACTS]\n");
    return 2;
  }
  double want_m = argc > 2 ? atof(argv[2]) : 4e6;
  long nsnap = (long)ceil(want_m / PER_SNAP);
  if (nsnap < 1)
    nsnap = 1;
  char path[4096], cmd[8192], out[4096];
  snprintf(path, sizeof path, "%s/bench-state.dump", argv[1]);

  double t0 = bench_now();
  if (generate(path, nsnap) != 0) {
    fprintf(stderr, "bench-state: cannot write %s\n", path);
    return 1;
  }
  double t_write = bench_now() - t0;
  struct stat stt;
  stat(path, &stt);
  double mb = (double)stt.st_size / 1e6;
  double m = (double)nsnap * PER_SNAP;

  snprintf(cmd, sizeof cmd, "wc -l < '%s'", path);
  double t_wc = timed_system(cmd, out, sizeof out);

  double tr0, tr1, tr2, mm;
  double t_read = run(path, 0, &tr0, &mm);
  double t_stress = run(path, GN_STATE_WANT_STRESS, &tr1, &mm);
  double t_all = run(path, GN_STATE_WANT_ALL, &tr2, &mm);

  /* numpy: the script prints "seconds trace" */
  const char *srcdir = getenv("top_srcdir") ? getenv("top_srcdir") : ".";
  snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s/bench/bench-state.py' '%s'",
           srcdir, path);
  double t_np_wall = timed_system(cmd, out, sizeof out);
  double t_np = NAN, tr_np = NAN;
  if (!isnan(t_np_wall) && sscanf(out, "%lf %lf", &t_np, &tr_np) != 2)
    t_np = NAN;

  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);

  printf("# bench-state: native dump %.1f MB, %ld snapshots, %.0f contacts, "
         "%d particles per snapshot\n",
         mb, nsnap, m, NATOMS);
  printf("# peak memory of this process (generation, reading, analysis): "
         "%.1f MB (one snapshot: %.1f MB of arrays)\n",
         (double)ru.ru_maxrss / 1024.0,
         (NATOMS * (8.0 + 24 + 8) + PER_SNAP * (16.0 + 24)) / 1e6);
  printf("method\tseconds\tMB/s\tcontacts/s\ttime/wc\taccuracy\n");
#define ROW(name, t, acc)                                                      \
  printf("%s\t%.3f\t%.1f\t%.3g\t%.2f\t%s\n", name, t, mb / (t), m / (t),       \
         (t) / t_wc, acc)
  char acc[64];
  ROW("native writer (%.17g)", t_write, "-");
  ROW("wc -l", t_wc, "-");
  ROW("native reader", t_read, "-");
  ROW("reader + stress", t_stress, "reference");
  snprintf(acc, sizeof acc, "%.2g", fabs(tr2 - tr1) / fabs(tr1));
  ROW("reader + all quantities", t_all, acc);
  if (!isnan(t_np)) {
    snprintf(acc, sizeof acc, "%.2g", fabs(tr_np - tr1) / fabs(tr1));
    ROW("numpy.loadtxt + stress", t_np, acc);
  } else {
    printf("numpy.loadtxt + stress\tnan\tnan\tnan\tnan\t(python3/numpy "
           "failed)\n");
  }
  printf("# ratio granum reader + stress / numpy: %.1fx faster\n",
         t_np / t_stress);
  per_quantity(path);
  remove(path);
  return 0;
}
