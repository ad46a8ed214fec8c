/* bench-poly.c -- g3 of the distribution uniform in radius (kumar-2014
 * Eq. 7): the exact integral by GSL QAGS (gn_poly_g3_e) at several
 * tolerances, a fixed Gauss-Legendre rule (GSL glfixed, the non-adaptive
 * peer), and Eq. 8 with the paper's and with the exact constants -- error
 * against mpmath (50 digits, tests/gen/poly-ref.py) and time per call, side
 * by side, against w.  Writes OUTDIR/bench-poly.tsv, OUTDIR/poly-g3.tsv and
 * the chart OUTDIR/poly-g3.png (gnuplot).
 *
 * Usage: bench/bench-poly OUTDIR     (run by `make bench`) */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <granum/gn_poly.h>

#include "bench.h"

/* exact g3 of Eq. 7 with <r> = 1, mpmath 50 digits (tests/gen/poly-ref.py) */
static const double ref[][2]
    = { { 1.01, 1.0000266658844786411 },    { 1.5, 1.0417336913435144726 },
        { 2.0, 1.1098693948072213431 },     { 3.0, 1.2249760423483493548 },
        { 5.0, 1.3571402469403363323 },     { 10.0, 1.4816522184799899764 },
        { 100.0, 1.6139806876359433864 },   { 1e4, 1.62998435297425637 },
        { INFINITY, 1.6301492192495142773 } };
#define NREF (sizeof ref / sizeof ref[0])

/* The peer: g3 = int u^3 h du / (<u^3> int h du) on [rmin, rmax] with an
 * n-point Gauss-Legendre rule, h = 4 pi/Omega. */
typedef struct {
  double j;
} gl_par;

static double
gl_integrand(double u, void *p)
{
  const gl_par *g = p;
  return pow(u, g->j) * 4.0 * M_PI / gn_poly_solid_angle(u, 1.0);
}

static double
g3_gl(const gn_poly_dist *d, gsl_integration_glfixed_table *t)
{
  gl_par p3 = { 3.0 }, p0 = { 0.0 };
  gsl_function F3 = { gl_integrand, &p3 }, F0 = { gl_integrand, &p0 };
  double num = gsl_integration_glfixed(&F3, d->rmin, d->rmax, t);
  double den = gsl_integration_glfixed(&F0, d->rmin, d->rmax, t);
  return num / (gn_poly_moment(d, 3) * den);
}

enum { M_QAGS, M_GL, M_EQ8, M_EQ8X };

typedef struct {
  double val, err_est, seconds;
  int status;
} run_out;

/* one method, repeated until at least 20 ms have passed */
static run_out
run(int method, const gn_poly_dist *d, double tol, int n,
    gsl_integration_glfixed_table *t)
{
  run_out o = { NAN, NAN, 0, GN_OK };
  long reps = 0;
  double t0 = bench_now(), t1;
  do {
    gn_result r;
    switch (method) {
    case M_QAGS:
      o.status = gn_poly_g3_e(d, tol, &r);
      o.val = r.val;
      o.err_est = r.err;
      break;
    case M_GL:
      o.val = g3_gl(d, t);
      break;
    case M_EQ8:
      o.status = gn_poly_g3_eq8_e(d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, &r);
      o.val = r.val;
      o.err_est = r.err;
      break;
    case M_EQ8X:
      o.status = gn_poly_g3_eq8_e(d, GN_POLY_B2, GN_POLY_C2, &r);
      o.val = r.val;
      o.err_est = r.err;
      break;
    }
    reps++;
    t1 = bench_now();
  } while (t1 - t0 < 0.02);
  (void)n;
  o.seconds = (t1 - t0) / (double)reps;
  return o;
}

int
main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *outdir = argc > 1 ? argv[1] : ".";
  char path[4096];
  FILE *fp = bench_fopen(path, sizeof path, outdir, "bench-poly.tsv");
  if (!fp)
    return 1;
  static const double tols[] = { 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1.2e-14 };
  static const int gln[] = { 8, 16, 32 };
  gsl_integration_glfixed_table *glt[3];
  for (int k = 0; k < 3; k++)
    if (!(glt[k] = gsl_integration_glfixed_table_alloc((size_t)gln[k]))) {
      fprintf(stderr, "bench-poly: out of memory\n");
      return 1;
    }

  const char *hdr = "w\tmethod\tg3\terr_actual\terr_est\ttime_us\t"
                    "time_vs_eq8\tstatus\n";
  fprintf(fp,
          "# bench-poly: g3 of kumar-2014 Eq. 7 (<r> = 1), error vs "
          "mpmath (50 digits) and time per call\n%s",
          hdr);
  printf("g3 of Eq. 7: exact integral (QAGS at tol; Gauss-Legendre n) vs "
         "Eq. 8 (paper / exact constants)\n");
  printf("%-6s %-15s %-19s %-9s %-9s %-9s %-8s %s\n", "w", "method", "g3",
         "err_act", "err_est", "time_us", "t/t_eq8", "status");
  int failures = 0;
  for (size_t i = 0; i < NREF; i++) {
    gn_poly_dist d;
    if (gn_poly_uniform(&d, 1.0, ref[i][0]) != GN_OK) {
      failures++;
      continue;
    }
    run_out eq8 = run(M_EQ8, &d, 0, 0, NULL);
    struct {
      char name[32];
      run_out o;
    } rows[16];
    int nr = 0;
    for (size_t k = 0; k < sizeof tols / sizeof tols[0]; k++) {
      snprintf(rows[nr].name, sizeof rows[nr].name, "qags tol=%.1g", tols[k]);
      rows[nr++].o = run(M_QAGS, &d, tols[k], 0, NULL);
    }
    if (isfinite(d.rmax))
      for (int k = 0; k < 3; k++) {
        snprintf(rows[nr].name, sizeof rows[nr].name, "gauss-leg n=%d", gln[k]);
        rows[nr++].o = run(M_GL, &d, 0, gln[k], glt[k]);
      }
    if (!isfinite(d.rmax)) /* w = inf: GL on [0, 2], sqrt at 0 */
      for (int k = 0; k < 3; k++) {
        snprintf(rows[nr].name, sizeof rows[nr].name, "gauss-leg n=%d", gln[k]);
        gn_poly_dist d2 = d;
        d2.rmin = 0.0;
        d2.rmax = 2.0;
        rows[nr++].o = run(M_GL, &d2, 0, gln[k], glt[k]);
      }
    snprintf(rows[nr].name, sizeof rows[nr].name, "eq8 paper");
    rows[nr++].o = eq8;
    snprintf(rows[nr].name, sizeof rows[nr].name, "eq8 exact-const");
    rows[nr++].o = run(M_EQ8X, &d, 0, 0, NULL);
    for (int k = 0; k < nr; k++) {
      const run_out *o = &rows[k].o;
      double ea = fabs(o->val - ref[i][1]);
      /* status: GN_OK, or what GSL's QAGS reported (e.g. round-off at
       * tol 1.2e-14: the value is then GSL's best estimate) */
      const char *stname = o->status ? gn_strerror(o->status) : "ok";
      fprintf(fp, "%g\t%s\t%.17g\t%.3g\t%.3g\t%.4g\t%.4g\t%s\n", ref[i][0],
              rows[k].name, o->val, ea, o->err_est, 1e6 * o->seconds,
              o->seconds / eq8.seconds, stname);
      printf("%-6g %-15s %-19.17g %-9.2e %-9.2e %-9.3g %-8.3g %s\n", ref[i][0],
             rows[k].name, o->val, ea, o->err_est, 1e6 * o->seconds,
             o->seconds / eq8.seconds, stname);
      /* the error estimate of QAGS must bound the actual error */
      if (strncmp(rows[k].name, "qags", 4) == 0 && !(ea <= o->err_est)) {
        printf("  ^ actual error above the estimate\n");
        failures++;
      }
    }
  }
  fclose(fp);
  for (int k = 0; k < 3; k++)
    gsl_integration_glfixed_table_free(glt[k]);

  /* g3 against w for the chart: Eq. 7 (three methods), volume, surface */
  fp = bench_fopen(path, sizeof path, outdir, "poly-g3.tsv");
  if (!fp)
    return 1;
  fprintf(fp, "# g3 against w (kumar-2014 Eq. 8 and the slides' exact "
              "integral, tol 1e-12)\n"
              "w\tg3_eq8\tg3_eq8x\tg3_exact\trel_eq8\trel_eq8x\t"
              "g3_volume\tg3_surface\n");
  double worst = 0, worst_w = 0;
  for (int k = 0; k <= 120; k++) {
    /* w = 1 + 10^(-3 + 7k/120): from 1.001 to ~1e4 */
    double w = 1.0 + pow(10.0, -3.0 + 7.0 * k / 120.0);
    gn_poly_dist d, dv, ds;
    gn_poly_uniform(&d, 1.0, w);
    gn_poly_volume(&dv, 1.0, w);
    gn_poly_surface(&ds, 1.0, w);
    double a = gn_poly_g3_eq8(&d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER);
    double b = gn_poly_g3_eq8(&d, GN_POLY_B2, GN_POLY_C2);
    double g = gn_poly_g3(&d, 1e-12);
    if (fabs(a - g) / g > worst) {
      worst = fabs(a - g) / g;
      worst_w = w;
    }
    fprintf(fp, "%.17g\t%.17g\t%.17g\t%.17g\t%.6g\t%.6g\t%.17g\t%.17g\n", w, a,
            b, g, (a - g) / g, (b - g) / g, gn_poly_g3(&dv, 1e-12),
            gn_poly_g3(&ds, 1e-12));
  }
  fclose(fp);
  gn_poly_dist dinf;
  gn_poly_uniform(&dinf, 1.0, INFINITY);
  printf("\nsaturation (w = inf): Eq. 8 paper %.6f, Eq. 8 exact constants "
         "%.6f, exact integral %.6f\n",
         gn_poly_g3_eq8(&dinf, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER),
         gn_poly_g3_eq8(&dinf, GN_POLY_B2, GN_POLY_C2),
         gn_poly_g3(&dinf, 1e-12));
  printf(
      "largest relative error of Eq. 8 (paper) on 1.001 <= w <= 1e4: %.3g at "
      "w = %.4g\n",
      worst, worst_w);

  /* the chart */
  snprintf(
      path, sizeof path,
      "command -v gnuplot >/dev/null 2>&1 && gnuplot -e \""
      "set terminal pngcairo size 1000,750 noenhanced;"
      "set output '%s/poly-g3.png';"
      "set datafile separator '\\t'; set datafile columnheaders;"
      "set multiplot layout 2,1;"
      "set logscale x; set xrange [1e-3:1e4]; set grid; set key bottom right;"
      "set ylabel 'g3'; set title 'g3 against w - 1 (uniform in radius, Eq. 7, "
      "<r> = 1)';"
      "plot '%s/poly-g3.tsv' using (column(1)-1):4 with lines lw 3 title "
      "'exact integral',"
      " '' using (column(1)-1):2 with lines lw 2 dt 2 title 'Eq. 8, B2=1.077 "
      "C2=0.2629',"
      " '' using (column(1)-1):3 with lines lw 1 title 'Eq. 8, exact B2 C2',"
      " '' using (column(1)-1):7 with lines lw 1 title 'exact, uniform in "
      "volume',"
      " '' using (column(1)-1):8 with lines lw 1 title 'exact, uniform in "
      "surface',"
      " 1.627 with lines dt 3 lc 'black' title 'paper: saturates near 1.627',"
      " 1.6301492 with lines dt 4 lc 'red' title 'exact limit 1.63015';"
      "set ylabel '|relative error| of Eq. 8'; set title '';"
      "set logscale y; set format y '%%.0e';"
      "set key bottom right; set xlabel 'w - 1  (w = rmax/rmin)';"
      "plot '%s/poly-g3.tsv' using (column(1)-1):(abs(column(5))) with lines "
      "lw 2 title 'paper constants (Eq. 8 < exact for all w > 1)',"
      " '' using (column(1)-1):(abs(column(6))) with lines lw 2 title 'exact "
      "constants';"
      "unset multiplot\"",
      outdir, outdir, outdir);
  if (system(path) == 0)
    printf("chart: %s/poly-g3.png\n", outdir);
  else
    printf("chart skipped: gnuplot not available or failed\n");
  printf("tables: %s/bench-poly.tsv %s/poly-g3.tsv\n", outdir, outdir);
  return failures ? 1 : 0;
}
