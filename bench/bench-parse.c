/* bench-parse.c -- throughput of granum's LAMMPS dump reader (the hot path
 * of every analysis), against `wc -l` and against numpy.loadtxt on the
 * same files in the same run (bench/bench-parse.py), and its peak memory
 * for 1x and 4x the file length (/usr/bin/time -v).
 *
 *   bench-parse OUTDIR [CONTACTS]     (make bench; CONTACTS default 2e6,
 *                                      or $GN_BENCH_PARSE_CONTACTS)
 *   bench-parse --read ATOMS PAIRS    (the reader alone: prints the sums)
 *   bench-parse --generate ATOMS PAIRS NSNAP   (only write the dumps)
 *
 * The generated files (in OUTDIR, deleted at the end): a `dump custom` of
 * 25000 atoms "id x y z radius" and a `dump local` "index c_pp[1] c_pp[2]
 * c_pl[1] c_pl[2] c_pl[3] c_pl[4]" (ids, dist, fx fy fz) of 1e5 contacts
 * per snapshot, every float with 17 significant digits (the worst case for
 * the parser: the 128-bit path for every field), 100 snapshots for 1e7
 * contacts.  The 4x file repeats the 1x files four times.
 * The default, 2e6 contacts (230 MB, 0.9 GB for the 4x copy), took 17 s
 * on a loaded 2-core machine; the 1e7 (1.1 GB + 4.6 GB, 1 min 52
 * s) with `bench-parse OUTDIR 1e7` or
 * `GN_BENCH_PARSE_CONTACTS=1e7 make bench`.
 * Every run computes S = sum f (x) l (l by minimum image in the periodic
 * box); the table shows that granum and numpy agree on it.
 * The generated values are of order 0.5..100, which the parser's fast
 * paths take; a second table gives the cost per %.17g field by magnitude
 * against strtod: below about 1e-5 (17 digits and an exponent under -21,
 * e.g. overlaps, torques) the parser falls back to strtod.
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

#include <granum/gn_io.h>
#include "io/text_impl.h"

#include "bench.h"

enum { NATOMS = 25000, PER_SNAP = 100000 };

static const char *MAP
    = "id1=c_pp[1],id2=c_pp[2],dist=c_pl[1],fx=c_pl[2],fy=c_pl[3],fz=c_pl[4]";

/* CPU time (user + sys) of this process / of its waited-for children */
static double
cpu_self(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double
cpu_children(void)
{
  struct rusage u;
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec
         + 1e-6 * u.ru_stime.tv_usec;
}

static uint64_t rng = 0x853c49e6748fea9bu;

static int
generate(const char *atoms, const char *pairs, long nsnap)
{
  FILE *fa = fopen(atoms, "w"), *fp = fopen(pairs, "w");
  if (!fa || !fp)
    return -1;
  const double L = 40.0;
  static double r[NATOMS];
  for (long s = 0; s < nsnap; s++) {
    long step = 1000 * s;
    fprintf(fa,
            "ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%d\n"
            "ITEM: BOX BOUNDS pp pp pp\n0 %.17g\n0 %.17g\n0 %.17g\n"
            "ITEM: ATOMS id x y z radius\n",
            step, NATOMS, L, L, L);
    for (int k = 0; k < NATOMS; k++) {
      r[k] = 0.5 + 0.1 * bench_u01(&rng);
      fprintf(fa, "%d %.17g %.17g %.17g %.17g\n", k + 1, L * bench_u01(&rng),
              L * bench_u01(&rng), L * bench_u01(&rng), r[k]);
    }
    fprintf(fp,
            "ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ENTRIES\n%d\n"
            "ITEM: BOX BOUNDS pp pp pp\n0 %.17g\n0 %.17g\n0 %.17g\n"
            "ITEM: ENTRIES index c_pp[1] c_pp[2] c_pl[1] c_pl[2] c_pl[3] "
            "c_pl[4]\n",
            step, PER_SNAP, L, L, L);
    for (int c = 0; c < PER_SNAP; c++) {
      int i = (int)(bench_u01(&rng) * NATOMS),
          j = (int)(bench_u01(&rng) * NATOMS);
      if (j == i)
        j = (i + 1) % NATOMS;
      double dist = (r[i] + r[j]) * (0.9 + 0.09 * bench_u01(&rng));
      fprintf(fp, "%d %d %d %.17g %.17g %.17g %.17g\n", c + 1, i + 1, j + 1,
              dist, 100 * (bench_u01(&rng) - 0.5),
              100 * (bench_u01(&rng) - 0.5), 100 * (bench_u01(&rng) - 0.5));
    }
  }
  int bad = ferror(fa) || ferror(fp);
  bad |= fclose(fa) != 0;
  bad |= fclose(fp) != 0;
  return bad ? -1 : 0;
}

/* Read everything with granum's reader; S and the contact count. */
static int
read_all(const char *atoms, const char *pairs, double S[3], long *m)
{
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.format = GN_IO_FORMAT_LAMMPS;
  o.path = atoms;
  o.path2 = pairs;
  o.map = MAP;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_reader *r;
  gn_snapshot s;
  gn_snapshot_init(&s);
  int rc = gn_io_reader_open(&r, &o, &e);
  *m = 0;
  S[0] = S[1] = S[2] = 0;
  if (rc == GN_OK) {
    while ((rc = gn_io_reader_next(r, &s, &e)) == GN_OK) {
      for (size_t c = 0; c < s.m; c++)
        for (int d = 0; d < 3; d++)
          S[d] += s.f[3 * c + d] * s.branch[3 * c + d];
      *m += (long)s.m;
    }
    gn_io_reader_close(&r);
  }
  gn_snapshot_free(&s);
  if (rc != GN_EOF) {
    char buf[700];
    gn_errctx_format(&e, buf, sizeof buf);
    fprintf(stderr, "bench-parse: %s\n", buf);
    return -1;
  }
  return 0;
}

static double
file_mb(const char *p)
{
  struct stat st;
  return stat(p, &st) == 0 ? st.st_size / 1e6 : 0;
}

/* Run a shell command, return its wall time (or -1) and its CPU time. */
static double
timed(const char *cmd, double *cpu)
{
  double t0 = bench_now(), c0 = cpu_children();
  int rc = system(cmd);
  double t = bench_now() - t0;
  if (cpu)
    *cpu = cpu_children() - c0;
  return rc == 0 ? t : -1;
}

/* max RSS in kB from a /usr/bin/time -v log */
static long
max_rss(const char *log)
{
  FILE *f = fopen(log, "r");
  if (!f)
    return -1;
  char line[256];
  long kb = -1;
  while (fgets(line, sizeof line, f))
    if (sscanf(line, " Maximum resident set size (kbytes): %ld", &kb) == 1)
      break;
  fclose(f);
  return kb;
}

/* CPU ns per field of gni_text_double and of strtod on 1e6 fields printed
 * with %.17g at each magnitude; "bits_equal" counts the fields whose two
 * results have the same bits. */
static void
field_costs(void)
{
  enum { NF = 1000000 };
  static const double mag[] = { 1, 1e-3, 1e-5, 1e-6, 1e-9, 1e6, 1e20 };
  char *buf = malloc((size_t)NF * 32);
  double *a = malloc(NF * sizeof *a), *b = malloc(NF * sizeof *b);
  if (!buf || !a || !b) {
    free(buf), free(a), free(b);
    printf("# field costs: out of memory\n");
    return;
  }
  printf("\n\n# block: cost per %%.17g field by magnitude (CPU time)\n");
  printf("method\tmagnitude\tns_per_field\tratio_to_strtod\tbits_equal\n");
  for (size_t k = 0; k < sizeof mag / sizeof mag[0]; k++) {
    char *p = buf;
    for (int i = 0; i < NF; i++)
      p += sprintf(p, "%.17g ", mag[k] * (0.5 + bench_u01(&rng)));
    double t = cpu_self();
    p = buf;
    for (int i = 0; i < NF; i++) {
      if (gni_text_double(&p, &a[i]))
        a[i] = NAN;
      p = gni_text_skip_blanks(p);
    }
    double tg = cpu_self() - t;
    t = cpu_self();
    p = buf;
    for (int i = 0; i < NF; i++)
      b[i] = strtod(p, &p);
    double ts = cpu_self() - t;
    long same = 0;
    for (int i = 0; i < NF; i++)
      same += memcmp(&a[i], &b[i], sizeof a[i]) == 0;
    printf("granum\t%g\t%.1f\t%.2f\t%ld\n", mag[k], 1e9 * tg / NF, tg / ts,
           same);
    printf("strtod\t%g\t%.1f\t1\t%d\n", mag[k], 1e9 * ts / NF, NF);
  }
  free(buf), free(a), free(b);
}

int
main(int argc, char **argv)
{
  if (argc == 4 && !strcmp(argv[1], "--read")) {
    double S[3];
    long m;
    if (read_all(argv[2], argv[3], S, &m))
      return 1;
    printf("%ld %.17g %.17g %.17g\n", m, S[0], S[1], S[2]);
    return 0;
  }
  if (argc == 5 && !strcmp(argv[1], "--generate"))
    return generate(argv[2], argv[3], atol(argv[4])) ? 1 : 0;
  if (argc < 2) {
    fprintf(stderr, "usage: bench-parse OUTDIR [CONTACTS]\n");
    return 2;
  }
  const char *out = argv[1];
  const char *want = argc > 2 ? argv[2] : getenv("GN_BENCH_PARSE_CONTACTS");
  long ncontacts = 2000000L;
  if (want && *want) {
    char *end;
    double d = strtod(want, &end);
    if (*end || !(d >= 1 && d <= 1e10)) {
      fprintf(stderr,
              "bench-parse: CONTACTS '%s': expected a number in "
              "1..1e10 (e.g. 1e7)\n",
              want);
      return 2;
    }
    ncontacts = (long)d;
  }
  long nsnap = ncontacts / PER_SNAP;
  if (nsnap < 1)
    nsnap = 1;
  char a1[512], p1[512], a4[512], p4[512], cmd[4096], log[512];
  snprintf(a1, sizeof a1, "%s/bench-atoms.dump", out);
  snprintf(p1, sizeof p1, "%s/bench-pairs.dump", out);
  snprintf(a4, sizeof a4, "%s/bench-atoms-4x.dump", out);
  snprintf(p4, sizeof p4, "%s/bench-pairs-4x.dump", out);
  snprintf(log, sizeof log, "%s/bench-parse-time.log", out);
  double t0 = bench_now();
  if (generate(a1, p1, nsnap)) {
    fprintf(stderr,
            "bench-parse: cannot write the dumps in %s (disk "
            "full? try a smaller CONTACTS)\n",
            out);
    return 1;
  }
  double mb = file_mb(a1) + file_mb(p1);
  long total = nsnap * PER_SNAP;
  printf("# bench-parse: %ld snapshots of %d atoms and %d contacts "
         "(%ld contacts), %.0f MB (atoms %.0f MB + contacts %.0f MB), "
         "generated in %.1f s\n",
         nsnap, NATOMS, PER_SNAP, total, mb, file_mb(a1), file_mb(p1),
         bench_now() - t0);
  /* warm the page cache so every reader sees the same cached files */
  snprintf(cmd, sizeof cmd, "cat '%s' '%s' > /dev/null", a1, p1);
  if (system(cmd) != 0)
    return 1;

  /* granum, best of 2 */
  double S[3], best = 1e30, cbest = 1e30;
  long m = 0;
  for (int rep = 0; rep < 2; rep++) {
    double t = bench_now(), c = cpu_self();
    if (read_all(a1, p1, S, &m))
      return 1;
    t = bench_now() - t;
    c = cpu_self() - c;
    best = t < best ? t : best;
    cbest = c < cbest ? c : cbest;
  }
  double t_gn = best, c_gn = cbest, c_wc = 0, c_np = 0;
  /* wc -l */
  snprintf(cmd, sizeof cmd, "wc -l '%s' '%s' > /dev/null", a1, p1);
  double t_wc = timed(cmd, &c_wc);
  /* numpy */
  char py[700], pyout[512];
  const char *src = getenv("top_srcdir");
  snprintf(py, sizeof py, "%s/bench/bench-parse.py", src && *src ? src : ".");
  snprintf(pyout, sizeof pyout, "%s/bench-parse-numpy.out", out);
  snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' '%s' > '%s'", py, a1,
           p1, pyout);
  double t_np = timed(cmd, &c_np);
  long m_np = 0;
  double S_np[3] = { NAN, NAN, NAN };
  FILE *f = fopen(pyout, "r");
  if (f) {
    if (fscanf(f, "%ld %lf %lf %lf", &m_np, &S_np[0], &S_np[1], &S_np[2]) != 4)
      m_np = 0;
    fclose(f);
  }
  double agree = 0;
  for (int d = 0; d < 3; d++)
    agree = fmax(agree, fabs(S[d] - S_np[d]) / fabs(S[d]));

  /* peak memory, 1x and 4x */
  snprintf(cmd, sizeof cmd,
           "for k in 1 2 3 4; do cat '%s'; done > '%s' && "
           "for k in 1 2 3 4; do cat '%s'; done > '%s'",
           a1, a4, p1, p4);
  long rss1 = -1, rss4 = -1;
  double t4 = -1;
  if (system(cmd) == 0) {
    snprintf(cmd, sizeof cmd,
             "/usr/bin/time -v '%s' --read '%s' '%s' > /dev/null 2> '%s'",
             argv[0], a1, p1, log);
    if (system(cmd) == 0)
      rss1 = max_rss(log);
    snprintf(cmd, sizeof cmd,
             "/usr/bin/time -v '%s' --read '%s' '%s' > /dev/null 2> '%s'",
             argv[0], a4, p4, log);
    t4 = timed(cmd, NULL);
    if (t4 > 0)
      rss4 = max_rss(log);
  }
  remove(a4);
  remove(p4);

  printf("# S = sum f (x) l: granum %.17g %.17g %.17g (%ld contacts)\n", S[0],
         S[1], S[2], m);
  printf("# numpy agrees to %.2g relative (%ld contacts)\n", agree, m_np);
  printf("method\tcontacts\tMB\twall_s\tcpu_s\tMB_per_cpu_s\t"
         "contacts_per_cpu_s\tMB_per_wall_s\tcpu_ratio_to_granum\t"
         "S_rel_diff\n");
  printf("granum\t%ld\t%.0f\t%.3f\t%.3f\t%.1f\t%.3g\t%.1f\t1\t0\n", m, mb, t_gn,
         c_gn, mb / c_gn, m / c_gn, mb / t_gn);
  if (t_wc > 0)
    printf("wc-l\t%ld\t%.0f\t%.3f\t%.3f\t%.1f\t%.3g\t%.1f\t%.3f\tnan\n", total,
           mb, t_wc, c_wc, mb / c_wc, total / c_wc, mb / t_wc, c_wc / c_gn);
  if (t_np > 0)
    printf("numpy.loadtxt\t%ld\t%.0f\t%.3f\t%.3f\t%.1f\t%.3g\t%.1f\t%.3f\t"
           "%.2g\n",
           m_np, mb, t_np, c_np, mb / c_np, m_np / c_np, mb / t_np, c_np / c_gn,
           agree);
  else
    printf("# numpy run failed\n");
  printf("# cpu_s: user + sys CPU time (one core; the machine is shared, "
         "wall times vary with its load)\n"
         "# cpu_ratio_to_granum: CPU time of the method / CPU time of "
         "granum's reader (best of 2)\n"
         "# S_rel_diff: max_a |S_aa - S_aa(granum)| / |S_aa(granum)| of the "
         "method's sum f (x) l (wc -l counts lines only: nan)\n");
  printf("# peak memory (max RSS, /usr/bin/time -v): 1x file %ld kB, 4x "
         "file %ld kB (%.0f MB read in %.1f s)\n",
         rss1, rss4, 4 * mb, t4);

  /* chart */
  char dat[512], png[512];
  snprintf(dat, sizeof dat, "%s/bench-parse.tsv", out);
  snprintf(png, sizeof png, "%s/bench-parse.png", out);
  f = fopen(dat, "w");
  if (f) {
    fprintf(f, "method\tMB_per_cpu_s\n\"granum\"\t%.1f\n", mb / c_gn);
    if (t_wc > 0)
      fprintf(f, "\"wc -l\"\t%.1f\n", mb / c_wc);
    if (t_np > 0)
      fprintf(f, "\"numpy.loadtxt\"\t%.1f\n", mb / c_np);
    fclose(f);
    snprintf(
        cmd, sizeof cmd,
        "command -v gnuplot >/dev/null 2>&1 && gnuplot -e \"set "
        "terminal png size 640,400; set output '%s'; set style fill "
        "solid; set boxwidth 0.6; set ylabel 'MB per CPU second'; set title "
        "'LAMMPS dump parsing, %ld contacts'; set yrange [0:*]; "
        "plot '%s' using 0:2:xtic(1) with boxes notitle\"",
        png, total, dat);
    if (system(cmd) == 0)
      printf("# chart: %s\n", png);
    else
      printf("# chart skipped (no gnuplot)\n");
  }
  remove(a1);
  remove(p1);
  field_costs();
  return 0;
}
