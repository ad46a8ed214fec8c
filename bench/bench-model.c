/* bench-model.c -- `make bench`: CVODE on the anisotropy model, tolerance
 * against error and time per path, BDF against Adams.
 *
 * The path: the reduced model (Eqs. 16, 17) on a D2 load to eps = 0.1 and
 * unload (eps_dev 0 -> sqrt(3)/10 -> 0) at nu = 0.72, w = 1.5 (kumar-2014
 * Table A1 DEV, Table 3), 1000 output points; the reference is the closed
 * form of Eq. 16 (exact on this constant-volume path), the error the largest
 * |s_dev - s_dev,closed| over the points (s_dev ~ 0.1).  For each rtol
 * (atol = rtol/100) and each method: the median, min and max wall time per
 * path over repeats, the CVODE steps, and the time ratio to the closed form
 * and to the other multistep method in the same run.  The full model (Eq.
 * 15) on the same path and on the uniaxial one is timed too (no closed
 * form: its error is against a run at rtol 1e-13).
 * Writes OUTDIR/bench-model.tsv and, with gnuplot, OUTDIR/bench-model.png
 * (error and time against rtol). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_jam.h>
#include <granum/gn_model.h>

#include "bench.h"

#define NOUT 1000
#define NREP 21

static gn_model_params P;
static double tout[NOUT];
static gn_model_point out[NOUT], ref[NOUT];

static int
cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* median, min, max of NREP runs, microseconds per path */
static int
timeit(const gn_model_opts *o, const gn_model_init *in, const gn_model_path *p,
       double t[3], gn_model_stats *s)
{
  double v[NREP];
  gn_errctx e;
  for (int r = 0; r < NREP; r++) {
    double t0 = bench_now();
    int st = gn_model_run(&P, o, in, p, NOUT, tout, out, s, &e);
    v[r] = 1e6 * (bench_now() - t0);
    if (st != GN_OK) {
      fprintf(stderr, "bench-model: %s\n", e.msg);
      return st;
    }
  }
  qsort(v, NREP, sizeof *v, cmpd);
  t[0] = v[NREP / 2];
  t[1] = v[0];
  t[2] = v[NREP - 1];
  return GN_OK;
}

static double
maxerr(const gn_model_point *a, const gn_model_point *b)
{
  double m = 0;
  for (int k = 0; k < NOUT; k++) {
    double d = fabs(a[k].s_dev - b[k].s_dev);
    m = d > m || isnan(d) ? d : m;
  }
  return m;
}

int
main(int argc, char **argv)
{
  const char *outdir = argc > 1 ? argv[1] : ".";
  char path[4096];
  gn_errctx e;
  gn_model_params_init(&P);
  if (gn_jam_state_load(NULL, "kumar2014:dev", 1.5, 0, &P.st, NULL, 0, &e)
          != GN_OK
      || gn_jam_qset_load(NULL, "kumar2014", 1.5, 0, &P.q, NULL, 0, &e)
             != GN_OK) {
    fprintf(stderr, "bench-model: %s\n", e.msg);
    return 1;
  }
  FILE *fp = bench_fopen(path, sizeof path, outdir, "bench-model.tsv");
  if (!fp)
    return 1;
  double tt[3] = { 0, 1, 2 }, ev[3] = { 0, 0, 0 },
         ed[3] = { 0, sqrt(3.0) / 10, 0 };
  double evu[3] = { 0, 0.1, 0 }, edu[3] = { 0, 0.1, 0 };
  gn_model_path d2 = { GN_MODEL_PATH_KIND_TABLE, 3, tt, ev, ed, 0, 0, 0, 0,
                       { NAN, NAN, NAN } };
  gn_model_path uni = { GN_MODEL_PATH_KIND_TABLE, 3, tt, evu, edu, 0, 0, 0, 0,
                        { NAN, NAN, NAN } };
  for (int k = 0; k < NOUT; k++)
    tout[k] = 2.0 * k / (NOUT - 1);
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = 0.72;
  gn_model_opts o;
  gn_model_stats s;
  double tc[3];

  const char *hdr
      = "# bench-model: time per 1000-point path (microseconds: median, "
        "min, max of 21), error max |s_dev - reference|\n"
        "model\tpath\tmethod\trtol\terror\ttime_us\tmin_us\tmax_us\tsteps\t"
        "ratio_closed\tratio_other_lmm\n";
  fputs(hdr, stdout);
  fputs(hdr, fp);
  /* the closed form: the reference and the fastest method */
  gn_model_opts_init(&o);
  o.kind = GN_MODEL_KIND_REDUCED;
  if (timeit(&o, &in, &d2, tc, &s) != GN_OK)
    return 1;
  memcpy(ref, out, sizeof out);
  printf("reduced\td2\tclosed\t-\t0\t%.4g\t%.4g\t%.4g\t0\t1\t-\n", tc[0], tc[1],
         tc[2]);
  fprintf(fp, "reduced\td2\tclosed\tnan\t0\t%.4g\t%.4g\t%.4g\t0\t1\tnan\n",
          tc[0], tc[1], tc[2]);
  static const double rtols[] = { 1e-4, 1e-6, 1e-8, 1e-10, 1e-12 };
  for (int model = 0; model < 3; model++) {
    const gn_model_path *p = model == 2 ? &uni : &d2;
    if (model > 0) { /* the full model's reference: CVODE at 1e-13 */
      gn_model_opts_init(&o);
      o.rtol = 1e-13;
      o.atol = 1e-15;
      if (gn_model_run(&P, &o, &in, p, NOUT, tout, ref, NULL, &e) != GN_OK) {
        fprintf(stderr, "bench-model: %s\n", e.msg);
        return 1;
      }
    }
    for (size_t r = 0; r < sizeof rtols / sizeof *rtols; r++) {
      double tm[2][3], err[2];
      long steps[2];
      for (int lmm = 0; lmm < 2; lmm++) {
        gn_model_opts_init(&o);
        o.kind = model == 0 ? GN_MODEL_KIND_REDUCED : GN_MODEL_KIND_FULL;
        o.method = GN_MODEL_METHOD_CVODE;
        o.lmm = (gn_model_lmm)lmm;
        o.rtol = rtols[r];
        o.atol = rtols[r] / 100;
        if (timeit(&o, &in, p, tm[lmm], &s) != GN_OK)
          return 1;
        err[lmm] = maxerr(out, ref);
        steps[lmm] = s.steps;
      }
      for (int lmm = 0; lmm < 2; lmm++) {
        const char *mn = model == 0 ? "reduced" : "full";
        const char *pn = model == 2 ? "uniaxial" : "d2";
        double rc = model == 0 ? tm[lmm][0] / tc[0] : NAN;
        char line[512];
        snprintf(line, sizeof line,
                 "%s\t%s\tcvode-%s\t%.0e\t%.3g\t%.4g\t%.4g\t%.4g\t%ld\t%.3g\t"
                 "%.3g\n",
                 mn, pn, lmm ? "adams" : "bdf", rtols[r], err[lmm], tm[lmm][0],
                 tm[lmm][1], tm[lmm][2], steps[lmm], rc,
                 tm[lmm][0] / tm[1 - lmm][0]);
        fputs(line, stdout);
        fputs(line, fp);
      }
    }
  }
  fclose(fp);
  if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
    printf("gnuplot not found: chart skipped\n");
    return 0;
  }
  FILE *gp = popen("gnuplot 2>&1", "w");
  if (!gp) {
    printf("cannot run gnuplot: chart skipped\n");
    return 0;
  }
  fprintf(gp,
          "set terminal pngcairo size 1000,420\n"
          "set output '%s/bench-model.png'\n"
          "set datafile separator '\\t'\n"
          "set multiplot layout 1,2\n"
          "set logscale xy; set format x '10^{%%L}'; set format y "
          "'10^{%%L}'\n"
          "set xtics 1e-12,100,1e-4; set xlabel 'rtol'; set ylabel 'max "
          "|s_{dev} - s_{dev,ref}|'\n"
          "set key top left\n"
          "f = '%s/bench-model.tsv'\n"
          "plot f u (strcol(3) eq 'cvode-bdf' && strcol(1) eq 'reduced' ? $4 : "
          "1/0):5 w lp "
          "t 'reduced, BDF', "
          "f u (strcol(3) eq 'cvode-adams' && strcol(1) eq 'reduced' ? $4 : "
          "1/0):5 w lp t "
          "'reduced, Adams', "
          "f u (strcol(3) eq 'cvode-bdf' && strcol(2) eq 'uniaxial' ? $4 : "
          "1/0):5 w lp t "
          "'full uniaxial, BDF', "
          "f u (strcol(3) eq 'cvode-adams' && strcol(2) eq 'uniaxial' ? $4 : "
          "1/0):5 w lp t "
          "'full uniaxial, Adams', x t 'error = rtol'\n"
          "set ylabel 'time per 1000-point path (us)'; unset format y\n"
          "plot f u (strcol(3) eq 'cvode-bdf' && strcol(1) eq 'reduced' ? $4 : "
          "1/0):6 w lp "
          "t 'reduced, BDF', "
          "f u (strcol(3) eq 'cvode-adams' && strcol(1) eq 'reduced' ? $4 : "
          "1/0):6 w lp t "
          "'reduced, Adams', "
          "f u (strcol(3) eq 'cvode-bdf' && strcol(2) eq 'uniaxial' ? $4 : "
          "1/0):6 w lp t "
          "'full uniaxial, BDF', "
          "f u (strcol(3) eq 'cvode-adams' && strcol(2) eq 'uniaxial' ? $4 : "
          "1/0):6 w lp t "
          "'full uniaxial, Adams', %.4g t 'closed form'\n"
          "unset multiplot\n",
          outdir, outdir, tc[0]);
  if (pclose(gp) != 0)
    printf("gnuplot failed: chart skipped\n");
  else
    printf("chart: %s/bench-model.png\n", outdir);
  return 0;
}
