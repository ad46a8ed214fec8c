/* bench-cg-nodes.c -- the calibration of gn_cg's node rule for the
 * Gaussian's line integral (lib/cg/cg.c gauss_nodes, man/granum-cg.1 "The
 * line integral"): for n = 3..10 Gauss-Legendre nodes, the longest piece
 * lam (in widths, |l| ds / w) such that every piece up to lam has its cell
 * weights within TOL ds of a reference (24 nodes on 4 sub-pieces of the
 * same piece), for TOL = 4e-14, 1e-13, 5e-13 and 1e-12.
 *
 * Each trial draws a branch vector of 0 to 6 widths (a quarter of them
 * within 1 degree of the x axis, the rest in uniform random directions:
 * axis-aligned to diagonal), cells of 0.5 to 6 widths, a start anywhere
 * in a cell; cuts it where a cell edge crosses x +- c (cell means) or a
 * cell centre crosses x +- c (point values), as deposit_segment does, and
 * compares every cell that a piece reaches.  The kernel: the Gaussian of
 * width 1 cut at 3 widths and renormalised (gn_cg.h), from libm's erf and
 * exp, not granum's table.  Piece lengths are binned by 0.01 width; the
 * bound of n nodes is the lower edge of the first bin where the running
 * maximum of the error exceeds TOL (3.00: none up to 3 widths).
 *
 * Writes OUTDIR/bench-cg-nodes.tsv (one row per sampling and TOL).
 * BENCH_CG_NODES_TRIALS (1500) branch vectors per sampling.
 *
 * Usage: bench/bench-cg-nodes OUTDIR     (run by `make bench`) */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_integration.h>

#include "bench.h"

#define W 1.0  /* width */
#define KC 3.0 /* cutoff in widths */
#define NBIN 300
#define NMIN 3
#define NMAX 10

static double xg[25][25], wg[25][25], gnorm;

typedef struct {
  double x0[3], l[3], h;
  int point;
} seg;

static double
cdf(double u)
{
  double c = KC * W;
  if (u >= c)
    return 1;
  if (u <= -c)
    return 0;
  return 0.5 + 0.5 * gnorm * erf(u / (sqrt(2.0) * W));
}

static double
pdf(double u)
{
  if (fabs(u) >= KC * W)
    return 0;
  return gnorm * exp(-0.5 * u * u / (W * W)) / (sqrt(2 * M_PI) * W);
}

/* the weight of cell k at x0 - s l: cell mean or h times the point value */
static double
weight(const seg *g, const long k[3], double s)
{
  double p = 1;
  for (int a = 0; a < 3; a++) {
    double x = g->x0[a] - s * g->l[a], h = g->h;
    p *= g->point ? h * pdf(((double)k[a] + 0.5) * h - x)
                  : cdf((double)(k[a] + 1) * h - x) - cdf((double)k[a] * h - x);
  }
  return p;
}

static double
gl(const seg *g, const long k[3], double s0, double s1, int n)
{
  double r = 0, ds = s1 - s0;
  for (int q = 0; q < n; q++)
    r += wg[n][q] * weight(g, k, s0 + ds * xg[n][q]);
  return r * ds;
}

static int
cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the error maxima of one branch vector into emax[n][bin] */
static void
trial(const seg *g, double len, double emax[][NBIN])
{
  double brk[256], c = KC * W, off = g->point ? 0.5 * g->h : 0;
  int nb = 0;
  brk[nb++] = 0;
  for (int a = 0; a < 3; a++) {
    if (g->l[a] == 0)
      continue;
    double x1 = g->x0[a] - g->l[a];
    double lo = fmin(g->x0[a], x1), hi = fmax(g->x0[a], x1);
    for (int sg = -1; sg <= 1; sg += 2) {
      double b = sg * c + off;
      for (long m = (long)ceil((lo - b) / g->h);
           m <= (long)floor((hi - b) / g->h) && nb < 250; m++) {
        double s = (g->x0[a] - (b + (double)m * g->h)) / g->l[a];
        if (s > 0 && s < 1)
          brk[nb++] = s;
      }
    }
  }
  brk[nb++] = 1;
  qsort(brk, (size_t)nb, sizeof *brk, cmp);
  for (int p = 0; p + 1 < nb; p++) {
    double s0 = brk[p], s1 = brk[p + 1], ds = s1 - s0;
    if (!(ds > 1e-9))
      continue;
    int bin = (int)(len / W * ds / 0.01);
    if (bin >= NBIN)
      continue;
    long kr[3][2];
    for (int a = 0; a < 3; a++) {
      double x = g->x0[a] - 0.5 * (s0 + s1) * g->l[a];
      kr[a][0] = (long)floor((x - c) / g->h) - g->point;
      kr[a][1] = (long)floor((x + c) / g->h) + g->point;
    }
    long k[3];
    for (k[0] = kr[0][0]; k[0] <= kr[0][1]; k[0]++)
      for (k[1] = kr[1][0]; k[1] <= kr[1][1]; k[1]++)
        for (k[2] = kr[2][0]; k[2] <= kr[2][1]; k[2]++) {
          double ref = 0;
          for (int sub = 0; sub < 4; sub++)
            ref += gl(g, k, s0 + ds * sub / 4, s0 + ds * (sub + 1) / 4, 24);
          for (int n = NMIN; n <= NMAX; n++) {
            double e = fabs(gl(g, k, s0, s1, n) - ref) / ds;
            if (e > emax[n][bin])
              emax[n][bin] = e;
          }
        }
  }
}

int
main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: bench-cg-nodes OUTDIR\n");
    return 2;
  }
  const char *env = getenv("BENCH_CG_NODES_TRIALS");
  long trials = env ? atol(env) : 1500;
  gnorm = 1 / erf(KC / sqrt(2.0));
  for (int n = 1; n <= 24; n++) {
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(n);
    if (!t)
      return 1;
    for (int q = 0; q < n; q++)
      gsl_integration_glfixed_point(0, 1, (size_t)q, &xg[n][q], &wg[n][q], t);
    gsl_integration_glfixed_table_free(t);
  }
  char path[4096];
  FILE *fp = bench_fopen(path, sizeof path, argv[1], "bench-cg-nodes.tsv");
  if (!fp)
    return 1;
  fprintf(fp,
          "# bench-cg-nodes: the longest piece (widths) that n Gauss-"
          "Legendre nodes integrate within TOL of its length, %ld branch "
          "vectors per sampling (gauss_nodes, lib/cg/cg.c)\n",
          trials);
  fprintf(fp, "sample\ttol");
  for (int n = NMIN; n <= NMAX; n++)
    fprintf(fp, "\tn%d", n);
  fprintf(fp, "\n");
  static const double tols[] = { 4e-14, 1e-13, 5e-13, 1e-12 };
  for (int point = 0; point < 2; point++) {
    static double emax[NMAX + 1][NBIN];
    for (int n = 0; n <= NMAX; n++)
      for (int b = 0; b < NBIN; b++)
        emax[n][b] = 0;
    uint64_t rng = 0x9e3779b97f4a7c15ULL + (uint64_t)point;
    for (long t = 0; t < trials; t++) {
      seg g;
      g.point = point;
      g.h = W * (0.5 + 5.5 * bench_u01(&rng));
      double len = 6 * W * bench_u01(&rng), d[3], nd = 0;
      for (int a = 0; a < 3; a++)
        d[a] = 2 * bench_u01(&rng) - 1;
      if (t % 4 == 0) { /* near the x axis */
        d[0] = 1;
        d[1] *= 0.017;
        d[2] *= 0.017;
      }
      for (int a = 0; a < 3; a++)
        nd += d[a] * d[a];
      nd = sqrt(nd);
      for (int a = 0; a < 3; a++) {
        g.l[a] = len * d[a] / nd;
        g.x0[a] = 20 + g.h * bench_u01(&rng);
      }
      trial(&g, len, emax);
    }
    for (size_t k = 0; k < sizeof tols / sizeof tols[0]; k++) {
      fprintf(fp, "%s\t%g", point ? "point" : "cell", tols[k]);
      for (int n = NMIN; n <= NMAX; n++) {
        double env_max = 0;
        int b = 0;
        for (; b < NBIN; b++) {
          env_max = fmax(env_max, emax[n][b]);
          if (env_max > tols[k])
            break;
        }
        fprintf(fp, "\t%.2f", 0.01 * b);
      }
      fprintf(fp, "\n");
    }
  }
  if (fclose(fp) != 0) {
    perror(path);
    return 1;
  }
  fp = fopen(path, "r");
  for (int ch; fp && (ch = getc(fp)) != EOF;)
    putchar(ch);
  if (fp)
    fclose(fp);
  return 0;
}
