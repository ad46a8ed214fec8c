/* lapacke_load.c -- liblapacke loaded at the first LAPACKE call instead of
 * at start-up (see lib/io/hdf5_load.c for the HDF5 twin and the reasons).
 *
 * liblapacke brings liblapack and a BLAS -- with Debian's OpenBLAS chosen
 * as the BLAS alternative, its start-up (CPU detection, buffers, a thread
 * pool) was some 7 ms of every granum process, while only the fits and the
 * eigen-solver fallback call LAPACKE.  So libgranum does not link it
 * (configure.ac, GN_LAPACKE_SONAME): this file defines the LAPACKE
 * functions the library calls, with LAPACKE's own prototypes; the first
 * call dlopen()s the library (pthread_once) and each function then calls
 * the library's.  The names are local to libgranum (it exports only
 * gn_*).  If the library cannot be loaded, every function returns
 * LAPACK_WORK_MEMORY_ERROR and the callers report a solver failure.
 * A new LAPACKE call: one line in GNI_LAPACKE_FUNCS. */
#include <config.h>

#include <pthread.h>

#include <lapacke.h>

#include "core/dl_impl.h"

/* X(name, parameters, arguments) -- every one returns lapack_int */
#define GNI_LAPACKE_FUNCS(X)                                                   \
  X(LAPACKE_dgels,                                                             \
    (int a, char b, lapack_int c, lapack_int d, lapack_int e, double *f,       \
     lapack_int g, double *h, lapack_int i),                                   \
    (a, b, c, d, e, f, g, h, i))                                               \
  X(LAPACKE_dposv,                                                             \
    (int a, char b, lapack_int c, lapack_int d, double *e, lapack_int f,       \
     double *g, lapack_int h),                                                 \
    (a, b, c, d, e, f, g, h))                                                  \
  X(LAPACKE_dtrcon,                                                            \
    (int a, char b, char c, char d, lapack_int e, const double *f,             \
     lapack_int g, double *h),                                                 \
    (a, b, c, d, e, f, g, h))                                                  \
  X(LAPACKE_dtrtri,                                                            \
    (int a, char b, char c, lapack_int d, double *e, lapack_int f),            \
    (a, b, c, d, e, f))                                                        \
  X(LAPACKE_dsyevr_work,                                                       \
    (int a, char b, char c, char d, lapack_int e, double *f, lapack_int g,     \
     double h, double i, lapack_int j, lapack_int k, double l, lapack_int *m,  \
     double *n, double *o, lapack_int p, lapack_int *q, double *r,             \
     lapack_int s, lapack_int *t, lapack_int u),                               \
    (a, b, c, d, e, f, g, h, i, j, k, l, m, n, o, p, q, r, s, t, u))

static struct {
#define POINTER(name, params, args) lapack_int(*name) params;
  GNI_LAPACKE_FUNCS(POINTER)
#undef POINTER
} lp;

#define SYM(name, params, args) { #name, (void **)&lp.name },
static const gni_dl_sym lp_syms[] = { GNI_LAPACKE_FUNCS(SYM) };
#undef SYM

static pthread_once_t lp_once = PTHREAD_ONCE_INIT;
static int lp_ok; /* written once, inside pthread_once */

static void
lp_load(void)
{
  /* the handle stays open for the life of the process */
  (void)gni_dl_load(GN_LAPACKE_SONAME, lp_syms,
                    sizeof lp_syms / sizeof lp_syms[0], &lp_ok);
}

#define FORWARD(name, params, args)                                            \
  lapack_int name params                                                       \
  {                                                                            \
    pthread_once(&lp_once, lp_load);                                           \
    return lp_ok ? lp.name args : LAPACK_WORK_MEMORY_ERROR;                    \
  }
GNI_LAPACKE_FUNCS(FORWARD)
#undef FORWARD
