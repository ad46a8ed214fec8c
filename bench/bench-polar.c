/* bench-polar.c -- the anisotropy descriptors eps2, eps4, eps6 (imole-2014
 * Eq. 25) by the moment estimate and the binned fits M1-M3 (App. B)
 * against the number of bins (8 ... 180): the error of the recovered
 * descriptors and the time, on the same synthetic sets.
 *
 * Sets: R sets of N contacts sampled (GSL mt19937, fixed seeds) from
 * P(x) = (1/2)[1 + 0.12 Y2 - 0.025 Y4 + 0.006 Y6].  Per method and bins:
 * the RMS error of each eps over the sets, the mean reported standard
 * error (an honest error equals the RMS error), and the time of one
 * snapshot's analysis: filling the histograms from the contacts' (cos,
 * sin) and the fit, min/median/max over the sets, with its ratio to the
 * moment estimate.  Table OUTDIR/bench-polar.tsv, chart
 * OUTDIR/polar-eps.png (gnuplot): RMS error of eps2 and eps6 against the
 * time. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include <granum/gn_polar.h>

#include "bench.h"

enum { R = 40, N = 20000 };
static const double eps_true[3] = { 0.12, -0.025, 0.006 };
static const int nbins[] = { 8, 12, 18, 30, 45, 90, 180 };
#define NB (sizeof nbins / sizeof nbins[0])

static double
sample_x(gsl_rng *rng)
{
  double M = 1.0 + 2.0 * fabs(eps_true[0]) + 8.0 * fabs(eps_true[1])
             + 16.0 * fabs(eps_true[2]);
  for (;;) {
    double x = 2.0 * gsl_rng_uniform(rng) - 1.0;
    double f = 1.0 + eps_true[0] * gn_polar_Y(2, x)
               + eps_true[1] * gn_polar_Y(4, x)
               + eps_true[2] * gn_polar_Y(6, x);
    if (gsl_rng_uniform(rng) * M < f)
      return x;
  }
}

static int
cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int
main(int argc, char **argv)
{
  const char *outdir = argc > 1 ? argv[1] : ".";
  gsl_set_error_handler_off();
  double *c = malloc((size_t)R * N * sizeof *c);
  double *s = malloc((size_t)R * N * sizeof *s);
  if (!c || !s)
    return 1;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 2014);
  for (size_t k = 0; k < (size_t)R * N; k++) {
    c[k] = sample_x(rng);
    s[k] = sqrt(1.0 - c[k] * c[k]);
  }
  gsl_rng_free(rng);
  char path[1024];
  FILE *fp = bench_fopen(path, sizeof path, outdir, "bench-polar.tsv");
  if (!fp)
    return 1;
  fprintf(fp,
          "# bench-polar: eps of Eq. 25 from %d sets of %d contacts "
          "(true 0.12 -0.025 0.006); time of one snapshot (fill + "
          "fit), microseconds\n",
          R, N);
  const char *hdr
      = "method\tbins\trms_eps2\trms_eps4\trms_eps6\terr_eps2\terr_eps4\t"
        "err_eps6\tt_min_us\tt_med_us\tt_max_us\tratio_moment\n";
  fputs(hdr, fp);
  fputs(hdr, stdout);
  int failures = 0;
  for (size_t ib = 0; ib < NB; ib++) {
    double tmed_moment = NAN;
    for (int m = 0; m < GN_POLAR_NMETHODS; m++) {
      gn_polar_hist h;
      gn_polar_binning bin = m == GN_POLAR_METHOD_M2 ? GN_POLAR_BINNING_HEIGHT
                                                     : GN_POLAR_BINNING_WIDTH;
      gn_polar_hist_init(&h, (size_t)nbins[ib], bin, 1, NAN);
      gn_polar_fit_opts o;
      gn_polar_fit_opts_init(&o);
      o.method = (gn_polar_method)m;
      double se[3] = { 0 }, er[3] = { 0 }, t[R];
      for (int r = 0; r < R; r++) {
        double t0 = bench_clock(CLOCK_THREAD_CPUTIME_ID);
        gn_polar_hist_reset(&h);
        const double *cr = c + (size_t)r * N, *sr = s + (size_t)r * N;
        for (int k = 0; k < N; k++)
          gn_polar_hist_add(&h, cr[k], sr[k], 1.0, 0.0);
        gn_polar_fit f;
        int st = gn_polar_fit_compute(&h, &o, &f);
        t[r] = 1e6 * (bench_clock(CLOCK_THREAD_CPUTIME_ID) - t0);
        if (st != GN_OK || f.flags & ~GN_POLAR_FLAG_NEG_DENSITY)
          failures++;
        for (int l = 0; l < 3; l++) {
          double d = f.eps[l] - eps_true[l];
          se[l] += d * d;
          er[l] += f.eps_err[l];
        }
      }
      qsort(t, R, sizeof t[0], cmp);
      double tmed = 0.5 * (t[R / 2 - 1] + t[R / 2]);
      if (m == GN_POLAR_METHOD_MOMENT)
        tmed_moment = tmed;
      char line[512];
      snprintf(line, sizeof line,
               "%s\t%d\t%.4g\t%.4g\t%.4g\t%.4g\t%.4g\t%.4g\t%.4g\t%.4g\t%.4g\t"
               "%.3f\n",
               gn_polar_method_name(o.method), nbins[ib], sqrt(se[0] / R),
               sqrt(se[1] / R), sqrt(se[2] / R), er[0] / R, er[1] / R,
               er[2] / R, t[0], tmed, t[R - 1], tmed / tmed_moment);
      fputs(line, fp);
      fputs(line, stdout);
      gn_polar_hist_free(&h);
    }
  }
  fclose(fp);
  free(c);
  free(s);
  snprintf(
      path, sizeof path,
      "command -v gnuplot >/dev/null 2>&1 && gnuplot -e \""
      "set terminal pngcairo size 1000,750 noenhanced;"
      "set output '%s/polar-eps.png';"
      "set datafile separator '\\t'; set datafile columnheaders;"
      "set multiplot layout 2,1; set grid; set logscale xy;"
      "set xlabel 'time of one snapshot (fill + fit), microseconds';"
      "set ylabel 'RMS error of eps2';"
      "set title 'eps of Eq. 25 from %d sets of %d contacts; bins 8 ... 180 "
      "along each line';"
      "f(m,v)=(strcol(1) eq m ? v : NaN);"
      "plot for [m in 'moment m1 m2 m3'] '%s/bench-polar.tsv' using "
      "(f(m,column(10))):(column(3)) with linespoints title m;"
      "set ylabel 'RMS error of eps6'; set title '';"
      "plot for [m in 'moment m1 m2 m3'] '%s/bench-polar.tsv' using "
      "(f(m,column(10))):(column(5)) with linespoints title m;"
      "unset multiplot\"",
      outdir, R, N, outdir, outdir);
  if (system(path) == 0)
    printf("chart: %s/polar-eps.png\n", outdir);
  else
    printf("chart skipped: gnuplot not available or failed\n");
  printf("table: %s/bench-polar.tsv (%d failed fits)\n", outdir, failures);
  return failures ? 1 : 0;
}
