/* bench-moduli.c -- speed against accuracy of the methods for I1, I2
 * (la-ragione-2016 Eqs. 16, 17): for every method, over the same grid of
 * mpmath references (tests/hertz-ref.h: 770 points over b, c in
 * +-[1e-300, 1e300] and next to every branch boundary), the maximum and
 * median relative error and the time per (I1, I2) pair; the peer is a plain
 * GSL QAG (21-point Gauss-Kronrod, epsrel 1e-12, preallocated workspace) of
 * the theta-integrals of the paper, measured in the same run.  Writes
 * OUTDIR/bench-moduli.tsv, OUTDIR/bench-moduli-sweep.tsv and, when gnuplot
 * is there, OUTDIR/bench-moduli-error.png (error against c/b, paper vs
 * auto) and OUTDIR/bench-moduli-speed.png (error against time, every
 * method).  Usage: bench-moduli [OUTDIR]. */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <granum/gn_moduli.h>

#include "../tests/hertz-ref.h"
#include "bench.h"

#define NREF (sizeof hertz_ref / sizeof *hertz_ref)
#define NSWEEP (sizeof hertz_sweep / sizeof *hertz_sweep)

static double
relerr(double got, double ref)
{
  if (isnan(got))
    return NAN;
  if (ref == 0)
    return got == 0 ? 0 : INFINITY;
  return fabs(got - ref) / fabs(ref);
}

static int
cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the peer: GSL QAG on the theta form of Eqs. (16), (17) as a user would
 * write it, with the open contacts set to zero */
struct peer {
  double b, c;
  int which;
};

static double
peer_f(double th, void *p)
{
  const struct peer *q = p;
  double ct = cos(th), st = sin(th), v = q->b + q->c * ct * ct;
  double s = v > 0 ? sqrt(v) : 0;
  return q->which == 1 ? s * st * st * st : s * ct * ct * st;
}

static int
peer_qag(double b, double c, gsl_integration_workspace *w, double *i1,
         double *i2)
{
  struct peer q = { b, c, 1 };
  gsl_function F = { peer_f, &q };
  double e;
  int s1 = gsl_integration_qag(&F, 0, M_PI, 0, 1e-12, 1000, GSL_INTEG_GAUSS21,
                               w, i1, &e);
  q.which = 2;
  int s2 = gsl_integration_qag(&F, 0, M_PI, 0, 1e-12, 1000, GSL_INTEG_GAUSS21,
                               w, i2, &e);
  return s1 ? s1 : s2;
}

typedef struct {
  const char *name;
  double maxerr, mederr, ns;
  size_t nok, nval;
} row;

static volatile double sink;

/* one method over the grid: errors, and time per pair over `reps` passes of
 * the points where it returns a value */
/* the Eq. 32 path rows of the grid (b = 1 - 0.8 g^2 - 2 g, c = 6 g):
 * the states of Fig. 2, where a user of the paper spends the time */
static int
on_path(size_t k)
{
  double b = hertz_ref[k][0], c = hertz_ref[k][1], g = c / 6;
  return c >= 0 && c <= 6.0000001 && b <= 1 && b >= -2
         && b == 1 - 0.8 * g * g - 2 * g;
}

static row
measure(int method, gn_hertz_workspace *ws, gsl_integration_workspace *gw,
        int reps, int path_only)
{
  row r = {
    method < 0 ? "gsl-qag-1e-12" : gn_hertz_method_name(method), 0, 0, 0, 0, 0
  };
  double *err = malloc(NREF * sizeof *err);
  int *use = calloc(NREF, sizeof *use);
  for (size_t k = 0; k < NREF; k++) {
    if (path_only && !on_path(k))
      continue;
    double b = hertz_ref[k][0], c = hertz_ref[k][1], v1, v2;
    int st;
    if (method < 0)
      st = peer_qag(b, c, gw, &v1, &v2);
    else {
      gn_result i1, i2;
      st = gn_hertz_integrals_method_e(b, c, method, 1e-12, ws, &i1, &i2);
      v1 = i1.val;
      v2 = i2.val;
    }
    if (st == GN_OK)
      r.nok++;
    if (!isfinite(v1) || !isfinite(v2))
      continue;
    use[k] = 1;
    double e = fmax(relerr(v1, hertz_ref[k][2]), relerr(v2, hertz_ref[k][3]));
    err[r.nval++] = e;
    r.maxerr = fmax(r.maxerr, e);
  }
  qsort(err, r.nval, sizeof *err, cmp);
  r.mederr = r.nval ? err[r.nval / 2] : NAN;
  /* CPU time of this thread: the machine is shared, so wall time would
   * charge other processes' time to whichever method ran beside them */
  double t0 = bench_clock(CLOCK_THREAD_CPUTIME_ID), acc = 0;
  size_t calls = 0;
  for (int rep = 0; rep < reps; rep++)
    for (size_t k = 0; k < NREF; k++) {
      if (!use[k])
        continue;
      double b = hertz_ref[k][0], c = hertz_ref[k][1], v1, v2;
      if (method < 0)
        peer_qag(b, c, gw, &v1, &v2);
      else {
        gn_result i1, i2;
        gn_hertz_integrals_method_e(b, c, method, 1e-12, ws, &i1, &i2);
        v1 = i1.val;
        v2 = i2.val;
      }
      acc += v1 + v2;
      calls++;
    }
  r.ns
      = calls ? (bench_clock(CLOCK_THREAD_CPUTIME_ID) - t0) / calls * 1e9 : NAN;
  sink = acc;
  free(err);
  free(use);
  return r;
}

int
main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *outdir = argc > 1 ? argv[1] : ".";
  gn_hertz_workspace *ws = gn_hertz_workspace_alloc(0);
  gsl_integration_workspace *gw = gsl_integration_workspace_alloc(1000);
  if (!ws || !gw) {
    fprintf(stderr, "bench-moduli: out of memory\n");
    return 1;
  }
  /* passes sized so that each method runs for ~0.1-2 s */
  const struct {
    int method, reps;
  } plan[] = { { -1, 10 },
               { GN_HERTZ_METHOD_AUTO, 10000 },
               { GN_HERTZ_METHOD_PAPER, 10000 },
               { GN_HERTZ_METHOD_CLOSED, 5000 },
               { GN_HERTZ_METHOD_SERIES, 600 },
               { GN_HERTZ_METHOD_QUAD, 6 },
               { GN_HERTZ_METHOD_GAUSS, 500 } };
  const size_t np = sizeof plan / sizeof *plan;
  row rows[16], prow[16];
  for (size_t k = 0; k < np; k++) {
    rows[k] = measure(plan[k].method, ws, gw, plan[k].reps, 0);
    prow[k] = measure(plan[k].method, ws, gw, 4 * plan[k].reps, 1);
  }
  double peer_ns = rows[0].ns, ppeer_ns = prow[0].ns;

  char path[4096];
  snprintf(path, sizeof path, "%s/bench-moduli.tsv", outdir);
  FILE *fp = fopen(path, "w");
  printf("I1, I2 of la-ragione-2016 Eqs. 16-17: %zu mpmath reference points "
         "(tests/hertz-ref.h)\n",
         (size_t)NREF);
  printf("%-14s %8s %8s %12s %12s %11s %10s %11s %10s\n", "method", "n_value",
         "n_ok", "max_relerr", "median_rel", "ns/pair", "QAG/this", "ns(path)",
         "QAG/this");
  if (fp) {
    fprintf(fp,
            "# bench-moduli: I1, I2 over %zu mpmath points; peer GSL QAG "
            "epsrel 1e-12 on the theta form\n",
            (size_t)NREF);
    fprintf(fp, "method\tn_value\tn_ok\tmax_relerr\tmedian_relerr\tns_per_pair"
                "\tspeedup_vs_qag\tns_per_pair_path\tspeedup_vs_qag_path\n");
  }
  for (size_t k = 0; k < np; k++) {
    row *r = &rows[k];
    printf("%-14s %8zu %8zu %12.3g %12.3g %11.1f %10.1f %11.1f %10.1f\n",
           r->name, r->nval, r->nok, r->maxerr, r->mederr, r->ns,
           peer_ns / r->ns, prow[k].ns, ppeer_ns / prow[k].ns);
    if (fp)
      fprintf(fp, "%s\t%zu\t%zu\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\n", r->name,
              r->nval, r->nok, r->maxerr, r->mederr, r->ns, peer_ns / r->ns,
              prow[k].ns, ppeer_ns / prow[k].ns);
  }
  if (fp)
    fclose(fp);
  printf("(n_value: points with a finite value, n_ok: with status GN_OK; "
         "errors over the points with a value; ns: CPU time of the thread; "
         "ns(path): time on the %d "
         "points of the Eq. 32 path, g = 0..1; the peer's errors include the "
         "points where its plain integrand misses the open-contact "
         "structure)\n",
         101);

  /* the sweep: relative error of I2 (the one that cancels in Appendix C)
   * against c/b, b = 1 */
  snprintf(path, sizeof path, "%s/bench-moduli-sweep.tsv", outdir);
  fp = fopen(path, "w");
  if (!fp) {
    fprintf(stderr, "bench-moduli: cannot write %s\n", path);
    return 1;
  }
  fprintf(fp, "# relative error of I1, I2 against mpmath, b = 1 (floor "
              "1e-17 for plotting zeros)\n");
  fprintf(fp, "cb\tpaper_I1\tpaper_I2\tauto_I1\tauto_I2\tgauss_I2\n");
  for (size_t k = 0; k < NSWEEP; k++) {
    double b = hertz_sweep[k][0], c = hertz_sweep[k][1];
    gn_result p1, p2, a1, a2, g1, g2;
    gn_hertz_integrals_method_e(b, c, GN_HERTZ_METHOD_PAPER, 0, NULL, &p1, &p2);
    gn_hertz_integrals_e(b, c, &a1, &a2);
    gn_hertz_integrals_method_e(b, c, GN_HERTZ_METHOD_GAUSS, 0, ws, &g1, &g2);
    double e[5] = { relerr(p1.val, hertz_sweep[k][2]),
                    relerr(p2.val, hertz_sweep[k][3]),
                    relerr(a1.val, hertz_sweep[k][2]),
                    relerr(a2.val, hertz_sweep[k][3]),
                    relerr(g2.val, hertz_sweep[k][3]) };
    fprintf(fp, "%.17g", c / b);
    for (int j = 0; j < 5; j++)
      fprintf(fp, "\t%.6g", isnan(e[j]) ? NAN : fmax(e[j], 1e-17));
    fputc('\n', fp);
  }
  fclose(fp);
  gn_hertz_workspace_free(&ws);
  gsl_integration_workspace_free(gw);

  if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
    printf("gnuplot not found: chart skipped\n");
    return 0;
  }
  snprintf(path, sizeof path, "gnuplot 2>&1");
  FILE *gp = popen(path, "w");
  if (!gp) {
    printf("cannot run gnuplot: chart skipped\n");
    return 0;
  }
  fprintf(gp,
          "set terminal pngcairo size 900,560\n"
          "set output '%s/bench-moduli-error.png'\n"
          "set datafile columnheaders\nset datafile separator '\\t'\n"
          "set logscale xy\nset format x '10^{%%L}'\nset format y '10^{%%L}'\n"
          "set xlabel '|c/b|  (b = 1)'\nset ylabel 'relative error vs mpmath'\n"
          "set title 'I1, I2 of la-ragione-2016: Appendix C (paper) vs auto'\n"
          "set key top right\nset yrange [1e-17:10]\n"
          "f = '%s/bench-moduli-sweep.tsv'\n"
          "plot f using ($1>0?$1:1/0):'paper_I1' with linespoints title "
          "'paper I1 (C1)', \\\n"
          "     f using ($1>0?$1:1/0):'paper_I2' with linespoints title "
          "'paper I2 (C2)', \\\n"
          "     f using (abs($1)):'auto_I1' with points pt 7 ps 0.6 title "
          "'auto I1 (c/b > 0 and < 0)', \\\n"
          "     f using (abs($1)):'auto_I2' with points pt 6 title 'auto I2', "
          "\\\n"
          "     f using ($1>0?$1:1/0):'gauss_I2' with lines dt 2 title "
          "'gauss n=32 I2', \\\n"
          "     1.1e-16 with lines lc rgb 'gray' title '1/2 ulp'\n",
          outdir, outdir);
  /* the speed-vs-accuracy chart of the methods (full grid and path) */
  fprintf(
      gp,
      "reset\nset terminal pngcairo size 900,560\n"
      "set output '%s/bench-moduli-speed.png'\n"
      "set datafile columnheaders\nset datafile separator '\\t'\n"
      "set logscale xy\nset format y '10^{%%L}'\n"
      "set xlabel 'ns per (I1, I2) pair'\n"
      "set ylabel 'max relative error vs mpmath (floor 1e-17)'\n"
      "set title 'I1, I2: speed against accuracy of the methods (770 "
      "points)'\nset key top left\nset yrange [1e-17:1e3]\n"
      "f = '%s/bench-moduli.tsv'\n"
      "plot f using 'ns_per_pair':(column('max_relerr') < 1e-17 ? 1e-17 : "
      "column('max_relerr') > 1e3 ? 1e3 : column('max_relerr')):"
      "'method' with labels point pt 7 offset 1,0.6 left title 'full grid', "
      "\\\n"
      "     f using 'ns_per_pair_path':(column('max_relerr') < 1e-17 ? "
      "1e-17 : column('max_relerr') > 1e3 ? 1e3 : column('max_relerr')) "
      "with points pt 6 ps 1.5 title 'Eq. 32 path (same errors)'\n",
      outdir, outdir);
  int gs = pclose(gp);
  if (gs != 0)
    printf("gnuplot failed (status %d): chart skipped\n", gs);
  else
    printf("charts: %s/bench-moduli-error.png, %s/bench-moduli-speed.png\n",
           outdir, outdir);
  return 0;
}
