/* bench-jam.c -- `make bench`: accuracy and time of the methods with
 * alternatives in gn_jam / gn_fit:
 *  1. the DST boundary of the Wyart-Cates model at a given phi: scan of
 *     ln sigma + GSL Brent (gn_wc_dst_stresses, any f) against the closed
 *     form with Lambert W (GSL gsl_sf_lambert_W0/Wm1; f =
 * exp(-sigma_star/sigma) only), for several scan sizes: time per phi, worst
 * relative difference, and the DST stresses missed (the two roots merge at the
 * onset; before the minimisation step was added, a coarse scan missed up to 280
 * of 600 near it);
 *  2. a fit linear in its parameters (Eq. 11, 2 parameters, n points):
 *     LAPACKE dgels against GSL multifit_nlinear on the same data.
 * Prints a table (method, accuracy, time, ratio to the peer measured in the
 * same run) and writes it to OUTDIR/bench-jam.tsv. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_lambert.h>

#include <granum/gn_fit.h>
#include <granum/gn_jam.h>
#include <granum/gn_wc.h>

#include "bench.h"

typedef struct {
  char method[64];
  double acc;     /* worst relative difference to the reference */
  double time_us; /* per problem */
  double ratio;   /* time / peer time */
  long missed;
} row;

static void
print_row(FILE *fp, const char *task, const row *r)
{
  fprintf(fp, "%s\t%s\t%.3g\t%.4g\t%.3g\t%ld\n", task, r->method, r->acc,
          r->time_us, r->ratio, r->missed);
}

int
main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *outdir = argc > 1 ? argv[1] : ".";
  char path[4096];
  FILE *out = bench_fopen(path, sizeof path, outdir, "bench-jam.tsv");
  if (!out)
    return 1;
  const char *hdr = "# bench-jam: accuracy and time per problem\n"
                    "task\tmethod\tmax_rel_diff\ttime_us\tratio\tmissed\n";
  fputs(hdr, stdout);
  fputs(hdr, out);

  /* 1. DST boundary.  phi over the S-curve range (two stresses), from the
   * onset phi_min + 1e-6 to phim, and above phim (one stress). */
  gn_wc_params p;
  gn_wc_params_init(&p);
  const int nphi = 400;
  double phimin = p.phi0 - (p.phi0 - p.phim) * 2 / sqrt(M_E);
  double *phis = malloc(nphi * sizeof *phis),
         *ref = malloc(2 * nphi * sizeof *ref);
  int *nref = malloc(nphi * sizeof *nref);
  if (!phis || !ref || !nref)
    return 1;
  double t_lambert = INFINITY; /* best of 3 passes */
  int reps = 20;
  for (int trial = 0; trial < 3; trial++) {
    double t0 = bench_now();
    for (int rep = 0; rep < reps; rep++)
      for (int k = 0; k < nphi; k++) {
        /* log-spaced approach to the onset, then up to 0.63 */
        double phi
            = k < nphi / 2
                  ? phimin
                        + pow(10, -6 + 6.0 * k / (nphi / 2)) * (p.phim - phimin)
                  : p.phim
                        + (0.63 - p.phim) * (k - nphi / 2 + 0.5) / (nphi / 2);
        phis[k] = phi;
        double r = (p.phi0 - phi) / (p.phi0 - p.phim);
        double z = -r / (2 * sqrt(M_E));
        double xm1 = -gsl_sf_lambert_Wm1(z) - 0.5;
        ref[2 * k] = p.sigma_star / xm1;
        if (r > 1) {
          double x0 = -gsl_sf_lambert_W0(z) - 0.5;
          ref[2 * k + 1] = p.sigma_star / x0;
          nref[k] = 2;
        } else
          nref[k] = 1;
      }
    t_lambert = fmin(t_lambert, (bench_now() - t0) / (reps * nphi) * 1e6);
  }
  row lam = { "Lambert W closed form (GSL)", 0, t_lambert, 1, 0 };
  print_row(stdout, "dst", &lam);
  print_row(out, "dst", &lam);
  size_t scans[4] = { 50, 100, 400, 1600 };
  for (int s = 0; s < 4; s++) {
    double worst = 0;
    long missed = 0;
    /* the best of 3 timed passes (the machine is shared: one pass can be
     * several times slower); accuracy from the first */
    int rr = scans[s] > 400 ? 2 : 5;
    double t = INFINITY;
    for (int trial = 0; trial < 3; trial++) {
      double t1 = bench_now();
      for (int rep = 0; rep < rr; rep++)
        for (int k = 0; k < nphi; k++) {
          double roots[4];
          size_t n = 0;
          gn_wc_dst_stresses(&p, phis[k], 1e-6, 1e6, scans[s], roots, 4, &n);
          if (rep == 0 && trial == 0) {
            if ((int)n < nref[k])
              missed += nref[k] - (long)n;
            /* compare the roots that were found with the nearest reference */
            for (size_t j = 0; j < n; j++) {
              double best = INFINITY;
              for (int q = 0; q < nref[k]; q++)
                best = fmin(best,
                            fabs(roots[j] - ref[2 * k + q]) / ref[2 * k + q]);
              worst = fmax(worst, best);
            }
          }
        }
      t = fmin(t, (bench_now() - t1) / (rr * nphi) * 1e6);
    }
    row br;
    snprintf(br.method, sizeof br.method,
             "scan %zu + GSL Brent (+ min refinement)", scans[s]);
    br.acc = worst;
    br.time_us = t;
    br.ratio = t / t_lambert;
    br.missed = missed;
    print_row(stdout, "dst", &br);
    print_row(out, "dst", &br);
  }
  free(phis);
  free(ref);
  free(nref);

  /* 2. linear fit: Eq. 11 on n noisy points, dgels vs multifit_nlinear */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  size_t sizes[3] = { 10, 1000, 100000 };
  for (int s = 0; s < 3; s++) {
    size_t n = sizes[s];
    double *w = malloc(n * sizeof *w), *y = malloc(n * sizeof *y);
    if (!w || !y)
      return 1;
    for (size_t i = 0; i < n; i++) {
      w[i] = 1.2 + 8.8 * (double)i / (double)(n - 1);
      y[i] = gn_jam_nuc(w[i], 0.6453, 0.6710) + gsl_ran_gaussian(rng, 5e-4);
    }
    gn_fit_data d = { n, w, y, NULL, NULL };
    gn_fit_opts o;
    gn_fit_opts_init(GN_FIT_LAW_NUC_W, &o);
    gn_fit_result rl, rn;
    int reps2 = n > 10000 ? 3 : (n > 100 ? 50 : 2000);
    double tl = INFINITY, tn = INFINITY; /* best of 3 passes, as above */
    for (int trial = 0; trial < 3; trial++) {
      o.nonlinear = 0;
      double t1 = bench_now();
      for (int rep = 0; rep < reps2; rep++)
        gn_fit(GN_FIT_LAW_NUC_W, &d, &o, &rl, NULL);
      tl = fmin(tl, (bench_now() - t1) / reps2 * 1e6);
      o.nonlinear = 1;
      t1 = bench_now();
      for (int rep = 0; rep < reps2; rep++)
        gn_fit(GN_FIT_LAW_NUC_W, &d, &o, &rn, NULL);
      tn = fmin(tn, (bench_now() - t1) / reps2 * 1e6);
    }
    /* accuracy: difference between the two solutions, relative to the
     * parameters' standard errors (both find the same minimum) */
    double dd = fmax(fabs(rl.par[0] - rn.par[0]) / rl.err[0],
                     fabs(rl.par[1] - rn.par[1]) / rl.err[1]);
    char task[32];
    snprintf(task, sizeof task, "fit-eq11-n%zu", n);
    row a = { "LAPACKE dgels (linear)", 0, tl, 1, rl.status != GN_OK };
    row b = { "GSL multifit_nlinear", dd, tn, tn / tl, rn.status != GN_OK };
    print_row(stdout, task, &a);
    print_row(out, task, &a);
    print_row(stdout, task, &b);
    print_row(out, task, &b);
    free(w);
    free(y);
  }
  gsl_rng_free(rng);
  fputs("# max_rel_diff: dst = worst |sigma - sigma_LambertW|/sigma_LambertW "
        "over the roots found; fit = |difference of the two solutions| in "
        "units of the standard error.  missed: DST stresses not found "
        "(dst), failed fits (fit).  ratio: time / the first method of the "
        "task.  Times: the best of 3 passes.\n",
        stdout);
  fclose(out);
  return 0;
}
