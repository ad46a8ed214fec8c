/* bench-tensor.c -- speed and accuracy of the 3x3 symmetric eigen-solvers:
 * gn_tensor analytic, auto, lapack (the library paths) against LAPACKE
 * dsyevr and dsyev called directly and GSL gsl_eigen_symmv, on the same
 * random tensors, in the same run.
 *
 *   ./bench/bench-tensor OUTDIR [N]        (N tensors, default 1000000)
 *
 * Tensors: R diag(l) R^T built in extended precision and rounded once
 * (tests/tensor-ref.h), in six classes cycled through: general spectra;
 * a pair with relative gap 10^-U(4,16); an exact pair (axisymmetric, the
 * uniaxial case d2 = d3); a small deviator 10^-U(3,12) on a pressure of 1;
 * general spectra scaled by 10^U(-300,300); diagonal tensors.
 * Reference: the eigenvalues of the double tensor by cyclic Jacobi in long
 * double (64-bit mantissa: 2^11 times finer than the errors measured).
 * Errors, all relative to ||T||_F and in units of DBL_EPSILON: eigenvalue
 * error max_i |e_i - e_i,ref|, residual max_i ||T n_i - e_i n_i||
 * (evaluated in long double), orthogonality max_ij |n_i.n_j - delta_ij|.
 * Time: CPU time of this thread per tensor over the whole set (the machine
 * is shared, so wall time is also printed but not used for the ratio),
 * solver call only (for
 * GSL: gsl_eigen_symmv + gsl_eigen_symmv_sort with a workspace allocated
 * once; for LAPACK: the _work interfaces with stack workspaces).
 * Writes OUTDIR/bench-tensor.tsv, OUTDIR/bench-tensor-classes.tsv and, with
 * gnuplot, OUTDIR/bench-tensor.png.
 */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <lapacke.h>

#include <granum/gn_tensor.h>
#include "../tests/tensor-ref.h"
#include "bench.h"

enum { M_ANALYTIC, M_AUTO, M_GNLAPACK, M_DECOMP, M_DSYEVR, M_DSYEV, M_GSL, NM };
static const char *const mname[NM]
    = { "gn analytic",    "gn auto",       "gn lapack", "gn decompose(auto)",
        "LAPACKE dsyevr", "LAPACKE dsyev", "GSL symmv" };
enum { C_GENERAL, C_NEAR, C_PAIR, C_SMALLDEV, C_SCALED, C_DIAG, NC };
static const char *const cname[NC] = { "general",   "near-pair", "exact-pair",
                                       "small-dev", "scaled",    "diagonal" };

typedef struct {
  double ns, ns_wall;
  double eig, res, orth; /* worst, in eps */
  double eig_c[NC];
  long fails, fallbacks;
} stats;

static void
make_tensor(ref_rng *g, int cls, double t[6])
{
  ref_quad r[3][3], l[3];
  ref_rotation(g, r);
  for (int i = 0; i < 3; i++)
    l[i] = 2 * ref_uniform(g) - 1;
  switch (cls) {
  case C_NEAR: {
    ref_quad gap = (ref_quad)pow(10.0, -4 - 12 * ref_uniform(g));
    l[1] = l[0] * (1 - gap);
    break;
  }
  case C_PAIR:
    l[2] = l[1];
    break;
  case C_SMALLDEV: {
    ref_quad s = (ref_quad)pow(10.0, -3 - 9 * ref_uniform(g));
    for (int i = 0; i < 3; i++)
      l[i] = 1 + s * l[i];
    break;
  }
  case C_SCALED: {
    ref_quad s = (ref_quad)pow(10.0, 600 * ref_uniform(g) - 300);
    for (int i = 0; i < 3; i++)
      l[i] *= s;
    break;
  }
  default:
    break;
  }
  if (cls == C_DIAG) {
    t[0] = (double)l[0];
    t[1] = (double)l[1];
    t[2] = (double)l[2];
    t[3] = t[4] = t[5] = 0;
    return;
  }
  ref_tensor(r, l, t);
}

/* residual and orthogonality in long double */
static void
errors(const double t[6], const double e[3], double n[3][3], double *res,
       double *orth)
{
  long double a[3][3]
      = { { t[0], t[3], t[4] }, { t[3], t[1], t[5] }, { t[4], t[5], t[2] } };
  long double rw = 0, ow = 0;
  for (int i = 0; i < 3; i++) {
    long double s2 = 0;
    for (int k = 0; k < 3; k++) {
      long double y = -(long double)e[i] * n[i][k];
      for (int m = 0; m < 3; m++)
        y += a[k][m] * n[i][m];
      s2 += y * y;
    }
    if (sqrtl(s2) > rw)
      rw = sqrtl(s2);
    for (int j = i; j < 3; j++) {
      long double s = -(long double)(i == j);
      for (int k = 0; k < 3; k++)
        s += (long double)n[i][k] * n[j][k];
      if (fabsl(s) > ow)
        ow = fabsl(s);
    }
  }
  *res = (double)rw;
  *orth = (double)ow;
}

#define CHUNK 20000

int
main(int argc, char **argv)
{
  gsl_set_error_handler_off();
  const char *outdir = argc > 1 ? argv[1] : ".";
  long n = argc > 2 ? atol(argv[2]) : 1000000;
  if (n < NC)
    n = NC;
  static double t[CHUNK][6], e[CHUNK][3], v[CHUNK][3][3];
  static long double eref[CHUNK][3];
  static int cls[CHUNK];
  static unsigned flg[CHUNK];
  static int rcs[CHUNK];
  stats st[NM];
  memset(st, 0, sizeof st);
  gsl_eigen_symmv_workspace *ws = gsl_eigen_symmv_alloc(3);
  gsl_matrix *gm = gsl_matrix_alloc(3, 3), *gv = gsl_matrix_alloc(3, 3);
  gsl_vector *gval = gsl_vector_alloc(3);
  if (!ws || !gm || !gv || !gval) {
    fprintf(stderr, "bench-tensor: out of memory\n");
    return 1;
  }
  ref_rng g = { 0xD1B54A32D192ED03ULL };
  double checksum = 0;
  for (long done = 0; done < n; done += CHUNK) {
    int m = (int)(n - done < CHUNK ? n - done : CHUNK);
    for (int i = 0; i < m; i++) {
      cls[i] = (int)((done + i) % NC);
      make_tensor(&g, cls[i], t[i]);
      long double vq[3][3];
      ref_jacobi_l(t[i], eref[i], vq);
    }
    for (int meth = 0; meth < NM; meth++) {
      double t0 = bench_clock(CLOCK_THREAD_CPUTIME_ID),
             w0 = bench_clock(CLOCK_MONOTONIC);
      if (meth > M_DECOMP) /* direct library calls: no gn flags */
        memset(flg, 0, sizeof flg);
      switch (meth) {
      case M_ANALYTIC:
      case M_AUTO:
      case M_GNLAPACK: {
        gn_tensor_solver s = meth == M_ANALYTIC ? GN_TENSOR_SOLVER_ANALYTIC
                             : meth == M_AUTO   ? GN_TENSOR_SOLVER_AUTO
                                                : GN_TENSOR_SOLVER_LAPACK;
        for (int i = 0; i < m; i++)
          rcs[i] = gn_tensor_eigen(t[i], s, 0, e[i], v[i], &flg[i]);
        break;
      }
      case M_DECOMP: {
        gn_tensor_opts o;
        gn_tensor_opts_init(&o);
        gn_tensor_decomp d;
        for (int i = 0; i < m; i++) {
          rcs[i] = gn_tensor_decompose(t[i], &o, &d);
          memcpy(e[i], d.e, sizeof d.e);
          memcpy(v[i], d.n, sizeof d.n);
          flg[i] = d.flags;
          checksum += d.shape;
        }
        break;
      }
      case M_DSYEVR:
      case M_DSYEV:
        for (int i = 0; i < m; i++) {
          double a[9] = { t[i][0], t[i][3], t[i][4], t[i][3], t[i][1],
                          t[i][5], t[i][4], t[i][5], t[i][2] };
          double w[3], z[9], work[256];
          lapack_int iwork[64], isuppz[6], mm = 3, info;
          if (meth == M_DSYEVR) {
            info = LAPACKE_dsyevr_work(LAPACK_COL_MAJOR, 'V', 'A', 'U', 3, a, 3,
                                       0, 0, 0, 0, 0.0, &mm, w, z, 3, isuppz,
                                       work, 256, iwork, 64);
          } else {
            info = LAPACKE_dsyev_work(LAPACK_COL_MAJOR, 'V', 'U', 3, a, 3, w,
                                      work, 256);
            memcpy(z, a, sizeof z);
          }
          rcs[i] = (info == 0 && mm == 3) ? 0 : -1;
          for (int k = 0; k < 3; k++) { /* descending */
            e[i][k] = w[2 - k];
            for (int j = 0; j < 3; j++)
              v[i][k][j] = z[3 * (2 - k) + j];
          }
        }
        break;
      case M_GSL:
        for (int i = 0; i < m; i++) {
          double a[9] = { t[i][0], t[i][3], t[i][4], t[i][3], t[i][1],
                          t[i][5], t[i][4], t[i][5], t[i][2] };
          memcpy(gm->data, a, sizeof a); /* 3x3, tda 3 */
          int rc = gsl_eigen_symmv(gm, gval, gv, ws);
          if (rc == GSL_SUCCESS)
            rc = gsl_eigen_symmv_sort(gval, gv, GSL_EIGEN_SORT_VAL_DESC);
          rcs[i] = rc == GSL_SUCCESS ? 0 : -1;
          for (int k = 0; k < 3; k++) {
            e[i][k] = gsl_vector_get(gval, k);
            for (int j = 0; j < 3; j++)
              v[i][k][j] = gsl_matrix_get(gv, j, k);
          }
        }
        break;
      }
      double t1 = bench_clock(CLOCK_THREAD_CPUTIME_ID),
             w1 = bench_clock(CLOCK_MONOTONIC);
      stats *s = &st[meth];
      s->ns += (t1 - t0) * 1e9;
      s->ns_wall += (w1 - w0) * 1e9;
      for (int i = 0; i < m; i++) {
        if (rcs[i] != 0) {
          s->fails++;
          continue;
        }
        if (flg[i] & GN_TENSOR_FLAG_FALLBACK)
          s->fallbacks++;
        checksum += e[i][0];
        double nt = ref_frob(t[i]);
        if (nt == 0)
          continue;
        double ee = 0;
        for (int k = 0; k < 3; k++) {
          double d = (double)fabsl((long double)e[i][k] - eref[i][k]);
          if (d > ee)
            ee = d;
        }
        double res, orth;
        errors(t[i], e[i], v[i], &res, &orth);
        ee /= nt * DBL_EPSILON;
        res /= nt * DBL_EPSILON;
        orth /= DBL_EPSILON;
        if (ee > s->eig)
          s->eig = ee;
        if (ee > s->eig_c[cls[i]])
          s->eig_c[cls[i]] = ee;
        if (res > s->res)
          s->res = res;
        if (orth > s->orth)
          s->orth = orth;
      }
    }
  }
  for (int meth = 0; meth < NM; meth++) {
    st[meth].ns /= (double)n;
    st[meth].ns_wall /= (double)n;
  }
  gsl_eigen_symmv_free(ws);
  gsl_matrix_free(gm);
  gsl_matrix_free(gv);
  gsl_vector_free(gval);

  char path[4096];
  snprintf(path, sizeof path, "%s/bench-tensor.tsv", outdir);
  FILE *fp = fopen(path, "w");
  FILE *outs[2] = { stdout, fp };
  for (int k = 0; k < 2; k++) {
    FILE *f = outs[k];
    if (!f)
      continue;
    fprintf(f,
            "# bench-tensor: %ld random symmetric 3x3 tensors (%d classes: "
            "general near-pair exact-pair small-dev scaled diagonal)\n",
            n, NC);
    fprintf(f,
            "# errors relative to ||T||_F in units of DBL_EPSILON = %.3g; "
            "reference: Jacobi in long double\n",
            DBL_EPSILON);
    fprintf(f, "# ns: CPU time per tensor; ratio: ns / ns of LAPACKE dsyevr, "
               "same run; ns_wall: wall clock (shared machine)\n");
    fprintf(f, "%-20s\t%9s\t%7s\t%9s\t%9s\t%9s\t%9s\t%8s\t%6s\n", "method",
            "ns", "ratio", "ns_wall", "eig_err", "residual", "orth", "fallback",
            "fails");
    for (int meth = 0; meth < NM; meth++)
      fprintf(f,
              "%-20s\t%9.1f\t%7.3f\t%9.1f\t%9.2f\t%9.2f\t%9.2f\t%8ld\t%6ld\n",
              mname[meth], st[meth].ns, st[meth].ns / st[M_DSYEVR].ns,
              st[meth].ns_wall, st[meth].eig, st[meth].res, st[meth].orth,
              st[meth].fallbacks, st[meth].fails);
  }
  if (fp)
    fclose(fp);
  else
    fprintf(stderr, "bench-tensor: cannot write %s\n", path);

  snprintf(path, sizeof path, "%s/bench-tensor-classes.tsv", outdir);
  fp = fopen(path, "w");
  outs[1] = fp;
  for (int k = 0; k < 2; k++) {
    FILE *f = outs[k];
    if (!f)
      continue;
    fprintf(f,
            "%s# max eigenvalue error by tensor class (units of eps "
            "||T||_F)\n",
            k == 0 ? "\n" : "");
    fprintf(f, "class");
    for (int meth = 0; meth < NM; meth++)
      fprintf(f, "\t\"%s\"", mname[meth]);
    fprintf(f, "\n");
    for (int c = 0; c < NC; c++) {
      fprintf(f, "%s", cname[c]);
      for (int meth = 0; meth < NM; meth++)
        fprintf(f, "\t%.3f", st[meth].eig_c[c]);
      fprintf(f, "\n");
    }
  }
  if (fp)
    fclose(fp);
  fprintf(stderr, "(checksum %g)\n", checksum);

  /* chart: max eigenvalue error per class and method */
  FILE *gp = popen("gnuplot 2>/dev/null", "w");
  int ok = 0;
  if (gp) {
    fprintf(
        gp,
        "set terminal png size 900,500\n"
        "set output '%s/bench-tensor.png'\n"
        "set title 'max eigenvalue error per tensor class (%ld tensors)'\n"
        "set ylabel 'max |e - e_{ref}| / (eps ||T||_F)'\n"
        "set style data histograms\nset style histogram cluster gap 1\n"
        "set style fill solid 0.8\nset key outside right\nset yrange [0:*]\n"
        "set datafile separator '\\t'\n"
        "plot for [k=2:%d] '%s' using k:xtic(1) title columnhead(k)\n",
        outdir, n, NM + 1, path);
    ok = pclose(gp) == 0;
  }
  if (ok)
    printf("chart: %s/bench-tensor.png\n", outdir);
  else
    printf("chart skipped: gnuplot not available\n");
  return 0;
}
