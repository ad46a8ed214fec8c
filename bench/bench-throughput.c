/* bench-throughput.c -- `granum state` end to end on LAMMPS-style pairs of
 * files (a `dump custom` of atoms + a `dump local` of contacts), the command
 * users run, against a plain numpy.loadtxt script doing the same stress sum
 * (bench/bench-throughput.py), in the three field shapes users have.
 *
 *   bench-throughput OUTDIR [CONTACTS]   (make bench; CONTACTS default 2e6,
 *                                         or $GN_BENCH_E2E_CONTACTS)
 *   bench-throughput --generate SHAPE CONTACTS NSNAP ATOMS PAIRS
 *                                        (only write the two dumps)
 *
 * The scene: N = n^3 spheres on a jittered simple cubic lattice of spacing
 * 1 in a periodic box (radius 0.5..0.52, so lattice neighbours overlap),
 * ids 1..N in lattice order (as `dump_modify sort id` writes them); the
 * contacts are lattice neighbour pairs (+x, +y, +z of each particle, the
 * periodic ones across the box), each present with probability 0.9 (C about
 * 5.4, some rattlers), listed particle by particle as a half neighbour list
 * lists them; the force is a repulsion along the branch vector of 1..100
 * plus a tangential part.  Columns:
 *   ITEM: ATOMS id type x y z radius
 *   ITEM: ENTRIES index id1 id2 fx fy fz
 * read with --map id1=id1,id2=id2,fx=fx,fy=fy,fz=fz.
 * SHAPE: g (LAMMPS's default %g), 17g (%.17g: round trip), fixed (%.8f).
 *
 * Rows: per shape, `granum state` with every column, with --only p,sxx,..
 * (stress, fabric and coordination: the sums), and the numpy script; CPU
 * seconds (user + sys of the child, wait4), MB of input per CPU second,
 * peak RSS of the child, the ratio numpy / granum; min, median and max of
 * alternating runs.  The machine may be shared: CPU time, not wall time,
 * is the figure; the spread says how noisy it was.
 */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"

enum { SHAPE_G, SHAPE_17G, SHAPE_FIXED, NSHAPES };
static const char *const shape_name[NSHAPES] = { "g", "17g", "fixed" };
static const char *const shape_fmt[NSHAPES] = { "%g", "%.17g", "%.8f" };

/* A deterministic hash of (snapshot, particle, direction): whether the
 * contact is present and its random numbers, the same in both passes. */
static uint64_t
hash3(uint64_t a, uint64_t b, uint64_t c)
{
  uint64_t z = a * 0x9e3779b97f4a7c15u ^ b * 0xbf58476d1ce4e5b9u
               ^ c * 0x94d049bb133111ebu;
  z ^= z >> 31;
  z *= 0xd6e8feb86659fd93u;
  z ^= z >> 32;
  return z ? z : 1;
}

/* Print v with fmt into p; the end. */
static char *
put(char *p, const char *fmt, double v)
{
  return p + sprintf(p, fmt, v);
}

static int
generate(int shape, long ncontacts, long nsnap, const char *atoms,
         const char *pairs)
{
  long per = ncontacts / nsnap;
  long n = lround(cbrt((double)per / 2.7));
  if (n < 3)
    n = 3;
  long N = n * n * n;
  double L = (double)n;
  const char *fmt = shape_fmt[shape];
  FILE *fa = fopen(atoms, "w"), *fp = fopen(pairs, "w");
  double *x = malloc(3 * (size_t)N * sizeof *x),
         *r = malloc((size_t)N * sizeof *r);
  if (!fa || !fp || !x || !r) {
    free(x), free(r);
    if (fa)
      fclose(fa);
    if (fp)
      fclose(fp);
    return -1;
  }
  char line[512];
  for (long s = 0; s < nsnap; s++) {
    uint64_t rng = hash3((uint64_t)s, 7, 11);
    long step = 1000 * s;
    fprintf(fa,
            "ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%ld\n"
            "ITEM: BOX BOUNDS pp pp pp\n0 %.17g\n0 %.17g\n0 %.17g\n"
            "ITEM: ATOMS id type x y z radius\n",
            step, N, L, L, L);
    for (long k = 0; k < N; k++) {
      long ix = k % n, iy = (k / n) % n, iz = k / (n * n);
      long c[3] = { ix, iy, iz };
      for (int d = 0; d < 3; d++)
        x[3 * k + d] = (double)c[d] + 0.5 + 0.05 * (bench_u01(&rng) - 0.5);
      r[k] = 0.5 + 0.02 * bench_u01(&rng);
      char *p = line + sprintf(line, "%ld 1 ", k + 1);
      for (int d = 0; d < 3; d++) {
        p = put(p, fmt, x[3 * k + d]);
        *p++ = ' ';
      }
      p = put(p, fmt, r[k]);
      *p++ = '\n';
      fwrite(line, 1, (size_t)(p - line), fa);
    }
    /* the contacts: count, then write (the same hash decides) */
    long m = 0;
    for (int pass = 0; pass < 2; pass++) {
      if (pass == 1)
        fprintf(fp,
                "ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ENTRIES\n%ld\n"
                "ITEM: BOX BOUNDS pp pp pp\n0 %.17g\n0 %.17g\n0 %.17g\n"
                "ITEM: ENTRIES index id1 id2 fx fy fz\n",
                step, m, L, L, L);
      long row = 0;
      for (long k = 0; k < N; k++) {
        long ix = k % n, iy = (k / n) % n, iz = k / (n * n);
        for (int d = 0; d < 3; d++) {
          uint64_t h = hash3((uint64_t)s, (uint64_t)k, (uint64_t)d);
          if ((h >> 11) % 10 == 9)
            continue; /* absent: 10 % */
          if (pass == 0) {
            m++;
            continue;
          }
          long jx = ix + (d == 0), jy = iy + (d == 1), jz = iz + (d == 2);
          long j = jx % n + n * (jy % n) + n * n * (jz % n);
          double l[3], len = 0;
          for (int a = 0; a < 3; a++) {
            l[a] = x[3 * k + a] - x[3 * j + a];
            if (l[a] > 0.5 * L)
              l[a] -= L;
            else if (l[a] < -0.5 * L)
              l[a] += L;
            len += l[a] * l[a];
          }
          len = sqrt(len);
          uint64_t g = h;
          double fn = 1 + 99 * bench_u01(&g);
          double f[3];
          for (int a = 0; a < 3; a++)
            f[a] = fn * l[a] / len + 0.3 * fn * (bench_u01(&g) - 0.5);
          char *p = line + sprintf(line, "%ld %ld %ld ", ++row, k + 1, j + 1);
          for (int a = 0; a < 3; a++) {
            p = put(p, fmt, f[a]);
            *p++ = a < 2 ? ' ' : '\n';
          }
          fwrite(line, 1, (size_t)(p - line), fp);
        }
      }
    }
  }
  free(x);
  free(r);
  int bad = ferror(fa) || ferror(fp);
  bad |= fclose(fa) != 0;
  bad |= fclose(fp) != 0;
  return bad ? -1 : 0;
}

/* ---------------------------------------------------------- measuring */

typedef struct {
  double cpu, maxrss_mb;
  int ok;
} run_t;

/* Run argv (stdout to `out`, or /dev/null) as a child; its CPU time (user
 * + sys) and peak RSS from wait4. */
static run_t
run(char *const *argv, const char *out)
{
  run_t r = { NAN, NAN, 0 };
  pid_t pid = fork();
  if (pid < 0)
    return r;
  if (pid == 0) {
    FILE *f = freopen(out ? out : "/dev/null", "w", stdout);
    if (!f)
      _exit(126);
    execv(argv[0], argv);
    _exit(127);
  }
  int st;
  struct rusage u;
  if (wait4(pid, &st, 0, &u) != pid)
    return r;
  r.cpu = u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec
          + 1e-6 * u.ru_stime.tv_usec;
  r.maxrss_mb = u.ru_maxrss / 1024.0;
  r.ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
  return r;
}

static int
cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double
file_mb(const char *p)
{
  struct stat st;
  return stat(p, &st) == 0 ? st.st_size / 1e6 : 0;
}

/* sxx of the first data row of a granum table or the numpy script's
 * output (the column named "sxx"); NaN when absent. */
static double
first_sxx(const char *path)
{
  FILE *f = fopen(path, "r");
  if (!f)
    return NAN;
  char line[1 << 14];
  int col = -1;
  double v = NAN;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#')
      continue;
    char *save = NULL, *tok = strtok_r(line, "\t\n", &save);
    for (int k = 0; tok; k++, tok = strtok_r(NULL, "\t\n", &save)) {
      if (col < 0 && !strcmp(tok, "sxx"))
        col = k;
      else if (col >= 0 && k == col) {
        v = atof(tok);
        break;
      }
    }
    if (!isnan(v))
      break;
  }
  fclose(f);
  return v;
}

enum { NMETHOD = 3 };
static const char *const method_name[NMETHOD]
    = { "granum-all", "granum-sums", "numpy.loadtxt" };

int
main(int argc, char **argv)
{
  if (argc == 7 && !strcmp(argv[1], "--generate")) {
    int shape = -1;
    for (int k = 0; k < NSHAPES; k++)
      if (!strcmp(argv[2], shape_name[k]))
        shape = k;
    double m = atof(argv[3]);
    long ns = atol(argv[4]);
    if (shape < 0 || !(m >= 1) || ns < 1) {
      fprintf(stderr, "bench-throughput: --generate g|17g|fixed CONTACTS "
                      "NSNAP ATOMS PAIRS\n");
      return 2;
    }
    return generate(shape, (long)m, ns, argv[5], argv[6]) ? 1 : 0;
  }
  if (argc < 2) {
    fprintf(stderr, "usage: bench-throughput OUTDIR [CONTACTS]\n");
    return 2;
  }
  const char *out = argv[1];
  const char *want = argc > 2 ? argv[2] : getenv("GN_BENCH_E2E_CONTACTS");
  long ncontacts = 2000000L;
  if (want && *want) {
    char *end;
    double d = strtod(want, &end);
    if (*end || !(d >= 1000 && d <= 1e9)) {
      fprintf(stderr,
              "bench-throughput: CONTACTS '%s': expected a number "
              "in 1e3..1e9 (e.g. 1e7)\n",
              want);
      return 2;
    }
    ncontacts = (long)d;
  }
  /* snapshots of 10^6 contacts: several, so that the buffers are reused */
  long nsnap = ncontacts >= 2000000 ? ncontacts / 1000000 : 1;
  const char *g = getenv("GRANUM");
  char granum[600], py[700], src[512];
  snprintf(granum, sizeof granum, "%s", g && *g ? g : "tests/granum");
  const char *ts = getenv("top_srcdir");
  snprintf(src, sizeof src, "%s", ts && *ts ? ts : ".");
  snprintf(py, sizeof py, "%s/bench/bench-throughput.py", src);
  int runs = 3;
  const char *rs = getenv("GN_BENCH_E2E_RUNS");
  if (rs && atoi(rs) >= 1 && atoi(rs) <= 50)
    runs = atoi(rs);

  printf("# bench-throughput: granum state end to end on a LAMMPS pair of "
         "files (atoms: id type x y z radius; contacts: index id1 id2 fx fy "
         "fz), %ld contacts in %ld snapshot%s, against numpy.loadtxt doing "
         "the stress sum (bench/bench-throughput.py)\n",
         ncontacts, nsnap, nsnap == 1 ? "" : "s");
  printf("# granum-all: every column; granum-sums: --only %s\n",
         "p,sxx,syy,szz,sxy,sxz,syz,Fxx,Fyy,Fzz,C,nu");
  printf("# CPU s = user + sys of the child process (wait4), min/median/max "
         "of %d alternating runs; MB of input per median CPU second; peak = "
         "max RSS; the machine may be shared with other work\n",
         runs);
  printf("shape\tmethod\tMB\tcontacts\tcpu_min\tcpu_median\tcpu_max\t"
         "MB_per_cpu_s\tpeak_MB\tnumpy_over_this\tsxx_rel_diff\n");
  fflush(stdout);
  char atoms[600], pairs[600], res[NMETHOD][600];
  int bad = 0;
  for (int shape = 0; shape < NSHAPES && !bad; shape++) {
    snprintf(atoms, sizeof atoms, "%s/e2e-atoms-%s.dump", out,
             shape_name[shape]);
    snprintf(pairs, sizeof pairs, "%s/e2e-pairs-%s.dump", out,
             shape_name[shape]);
    if (generate(shape, ncontacts, nsnap, atoms, pairs)) {
      fprintf(stderr, "bench-throughput: cannot write %s (disk full?)\n",
              atoms);
      bad = 1;
      break;
    }
    double mb = file_mb(atoms) + file_mb(pairs);
    /* warm the page cache: every method reads cached files */
    char *cat[] = { "/bin/cat", atoms, pairs, NULL };
    run(cat, NULL);
    char *argv_all[]
        = { granum,       "state", "--map", "id1=id1,id2=id2,fx=fx,fy=fy,fz=fz",
            "--contacts", pairs,   atoms,   NULL };
    char *argv_sums[]
        = { granum,       "state",
            "--map",      "id1=id1,id2=id2,fx=fx,fy=fy,fz=fz",
            "--only",     "p,sxx,syy,szz,sxy,sxz,syz,Fxx,Fyy,Fzz,C,nu",
            "--contacts", pairs,
            atoms,        NULL };
    char *argv_np[] = { "/usr/bin/python3", py, atoms, pairs, NULL };
    char *const *argvs[NMETHOD] = { argv_all, argv_sums, argv_np };
    double cpu[NMETHOD][50], peak[NMETHOD] = { 0 };
    int okm[NMETHOD] = { 1, 1, 1 };
    for (int k = 0; k < NMETHOD; k++)
      snprintf(res[k], sizeof res[k], "%s/e2e-%s-%d.tsv", out,
               shape_name[shape], k);
    for (int r = 0; r < runs; r++)
      for (int k = 0; k < NMETHOD; k++) {
        if (!okm[k])
          continue;
        run_t t = run(argvs[k], res[k]);
        if (!t.ok) {
          okm[k] = 0;
          fprintf(stderr, "bench-throughput: %s failed on the %s files\n",
                  method_name[k], shape_name[shape]);
          continue;
        }
        cpu[k][r] = t.cpu;
        peak[k] = t.maxrss_mb > peak[k] ? t.maxrss_mb : peak[k];
      }
    double med[NMETHOD], sxx[NMETHOD];
    for (int k = 0; k < NMETHOD; k++) {
      qsort(cpu[k], (size_t)runs, sizeof cpu[k][0], cmp_double);
      med[k] = okm[k] ? cpu[k][runs / 2] : NAN;
      sxx[k] = first_sxx(res[k]);
    }
    for (int k = 0; k < NMETHOD; k++) {
      if (!okm[k]) {
        printf("%s\t%s\t%.0f\t%ld\tnan\tnan\tnan\tnan\tnan\tnan\tnan\n",
               shape_name[shape], method_name[k], mb, ncontacts);
        continue;
      }
      printf("%s\t%s\t%.0f\t%ld\t%.3f\t%.3f\t%.3f\t%.1f\t%.0f\t%.2f\t%.2g\n",
             shape_name[shape], method_name[k], mb, ncontacts, cpu[k][0],
             med[k], cpu[k][runs - 1], mb / med[k], peak[k], med[2] / med[k],
             fabs(sxx[k] - sxx[0]) / fabs(sxx[0]));
    }
    fflush(stdout);
    remove(atoms);
    remove(pairs);
    for (int k = 0; k < NMETHOD; k++)
      remove(res[k]);
  }
  if (bad)
    return 1;

  /* start-up: --version, and granum state on one small snapshot */
  snprintf(atoms, sizeof atoms, "%s/e2e-small-atoms.dump", out);
  snprintf(pairs, sizeof pairs, "%s/e2e-small-pairs.dump", out);
  if (generate(SHAPE_G, 100, 1, atoms, pairs))
    return 1;
  char *argv_ver[] = { granum, "--version", NULL };
  char *argv_one[]
      = { granum,       "state", "--map", "id1=id1,id2=id2,fx=fx,fy=fy,fz=fz",
          "--contacts", pairs,   atoms,   NULL };
  char *const *sargv[2] = { argv_ver, argv_one };
  static const char *const sname[2]
      = { "granum --version", "granum state, one snapshot of 100 contacts" };
  enum { NS = 31 };
  double sc[2][NS];
  for (int r = 0; r < NS; r++)
    for (int k = 0; k < 2; k++)
      sc[k][r] = run(sargv[k], NULL).cpu;
  printf("\n\n# block: start-up, CPU ms of the whole process (user + sys, "
         "min/median/max of %d alternating runs)\n",
         NS);
  printf("command\tcpu_ms_min\tcpu_ms_median\tcpu_ms_max\n");
  for (int k = 0; k < 2; k++) {
    qsort(sc[k], NS, sizeof sc[k][0], cmp_double);
    printf("%s\t%.2f\t%.2f\t%.2f\n", sname[k], 1e3 * sc[k][0],
           1e3 * sc[k][NS / 2], 1e3 * sc[k][NS - 1]);
  }
  remove(atoms);
  remove(pairs);
  return 0;
}
