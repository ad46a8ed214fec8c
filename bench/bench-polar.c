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

#include <granum/gn_io.h>
#include <granum/gn_polar.h>
#include <granum/gn_state.h>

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

/* bench-polar OUTDIR DUMP: the whole-command ratio of granum polar fit to
 * granum state --only C estimated inside one process, where the best of
 * several repetitions filters out the other jobs of a shared machine: the
 * read of the dump's first snapshot (best of 2), gn_state_compute with
 * the coordination only (what state --only C computes; best of 10), and
 * polar fit's work (the width and height histograms in one pass, the four
 * order-6 fits, the order test and the refit at the selected order; best
 * of 10), in thread CPU seconds.  ratio = (read + polar)/(read + state);
 * table OUTDIR/bench-polar-inprocess.tsv. */
static double
cpu_now(void)
{
  return bench_clock(CLOCK_THREAD_CPUTIME_ID);
}

static int
inprocess(const char *outdir, const char *dump)
{
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.path = dump;
  gn_errctx e;
  gn_snapshot s;
  gn_snapshot_init(&s);
  double t_read = INFINITY;
  for (int rep = 0; rep < 2; rep++) {
    gn_io_reader *r;
    double t0 = cpu_now();
    if (gn_io_reader_open(&r, &o, &e) != GN_OK)
      return 1;
    int rc = gn_io_reader_next(r, &s, &e);
    gn_io_reader_close(&r);
    t_read = fmin(t_read, cpu_now() - t0);
    if (rc != GN_OK) {
      fprintf(stderr, "bench-polar: %s: %s\n", dump, e.msg);
      return 1;
    }
  }
  gn_state_work w;
  memset(&w, 0, sizeof w);
  gn_state_opts so;
  gn_state_opts_init(&so);
  so.want = GN_STATE_WANT_COORD;
  double t_state = INFINITY, t_polar = INFINITY;
  for (int rep = 0; rep < 10; rep++) {
    gn_state st;
    double t0 = cpu_now();
    gn_state_compute(&s, &so, &w, &st, &e);
    t_state = fmin(t_state, cpu_now() - t0);
  }
  gn_polar_hist hw, hh;
  if (gn_polar_hist_init(&hw, 18, GN_POLAR_BINNING_WIDTH, 1, NAN) != GN_OK
      || gn_polar_hist_init(&hh, 18, GN_POLAR_BINNING_HEIGHT, 1, NAN) != GN_OK)
    return 1;
  gn_polar_hist *hs[2] = { &hw, &hh };
  const double z[3] = { 0, 0, 1 };
  double sink = 0;
  for (int rep = 0; rep < 10; rep++) {
    double t0 = cpu_now();
    gn_polar_hist_reset(&hw);
    gn_polar_hist_reset(&hh);
    gn_polar_hist_snapshot(hs, 2, &s, z);
    for (int m = 0; m < GN_POLAR_NMETHODS; m++) {
      gn_polar_fit_opts fo;
      gn_polar_fit_opts_init(&fo);
      fo.method = (gn_polar_method)m;
      gn_polar_fit r, r2;
      const gn_polar_hist *h = m == GN_POLAR_METHOD_M2 ? &hh : &hw;
      gn_polar_fit_compute(h, &fo, &r);
      int order;
      double pv;
      gn_polar_order_select(&r, 0.05, &order, &pv);
      fo.order = order ? order : 6;
      gn_polar_fit_compute(h, &fo, &r2);
      sink += r2.eps[0];
    }
    t_polar = fmin(t_polar, cpu_now() - t0);
  }
  char path[1024];
  FILE *fp
      = bench_fopen(path, sizeof path, outdir, "bench-polar-inprocess.tsv");
  if (!fp)
    return 1;
  double M = (double)s.m;
  fprintf(fp,
          "# in one process, thread CPU seconds (best of 2 reads, 10 "
          "analyses): %s, %zu particles, %zu contacts (eps2 sum %.3g)\n",
          dump, s.n, s.m, sink);
  fprintf(fp, "part\tseconds\tns_per_contact\n");
  fprintf(fp, "read\t%.4f\t%.1f\n", t_read, 1e9 * t_read / M);
  fprintf(fp, "state --only C analysis\t%.4f\t%.1f\n", t_state,
          1e9 * t_state / M);
  fprintf(fp, "polar fit analysis\t%.4f\t%.1f\n", t_polar, 1e9 * t_polar / M);
  fprintf(fp, "# ratio (read + polar)/(read + state) = %.3f\n",
          (t_read + t_polar) / (t_read + t_state));
  fclose(fp);
  printf("table: %s\n", path);
  gn_polar_hist_free(&hw);
  gn_polar_hist_free(&hh);
  gn_state_work_free(&w);
  gn_snapshot_free(&s);
  return 0;
}

int
main(int argc, char **argv)
{
  const char *outdir = argc > 1 ? argv[1] : ".";
  gsl_set_error_handler_off();
  if (argc > 2)
    return inprocess(outdir, argv[2]);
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
