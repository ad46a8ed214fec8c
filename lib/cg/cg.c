/* cg.c -- coarse-grained fields on a profile or a grid (see gn_cg.h). */
#include <config.h>

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define CG_AVX2 1 /* the AVX2 and AVX-512 kernels: chosen at run time */
#endif

int gni_cg_simd = 2;

#include <granum/gn_cg.h>
#include <granum/gn_state.h>
#include "core/box_impl.h"
#include "core/util_impl.h"
#include "core/enum_impl.h"
#include "core/mem_impl.h"
#include "cg/cg_impl.h"

#define GN_PI 3.14159265358979323846
#define CG_MAXW 128  /* cells a kernel may span along one axis */
#define CG_MAXQ 24   /* Gauss-Legendre nodes */
#define GTAB 2048    /* intervals of the Gaussian's table on [-c, c] */
#define CG_QTAB 110  /* rules of 1..10 nodes: x, w of k nodes at k(k-1) */
#define CG_PIECES 32 /* deposit_segment: pieces whose node counts it keeps */

/* accumulator layout (per cell); symmetric tensors xx yy zz xy xz yz */
enum {
  A_MASS = 0,
  A_VOL = 1,
  A_NUM = 2,
  A_MOM = 3,
  A_COORD = 6,
  A_FLUX = 7,
  A_FAB = 13,
  A_B = 19,
  A_KIN = 22,
  A_END = 28
};
_Static_assert(A_END == GN_CG_NACC, "accumulator layout");
/* sacc layout: contact stress (full 3x3), boundary stress */
enum { S_SC = 0, S_SB = 9, S_END = 18 };
_Static_assert(S_END == GN_CG_NSACC, "stress accumulator layout");

static const int sym_a[6] = { 0, 1, 2, 0, 0, 1 };
static const int sym_b[6] = { 0, 1, 2, 1, 2, 2 };

void
gn_cg_opts_init(gn_cg_opts *o)
{
  memset(o, 0, sizeof *o);
  o->want = GN_CG_WANT_ALL;
  o->kernel = GN_CG_KERNEL_GAUSS;
  o->width = NAN;
  o->cutoff = 3.0;
  o->sample = GN_CG_SAMPLE_CELL;
  o->geom = GN_CG_GEOM_GRID;
  o->axis = 2;
  o->n[0] = o->n[1] = o->n[2] = 1;
}

static const gni_enum_alias kernel_aliases[]
    = { { "gaussian", GN_CG_KERNEL_GAUSS }, { NULL, 0 } };
GNI_ENUM_DEFINE_ALIASES(gn_cg_kernel, kernel_aliases, "gauss", "lucy",
                        "heaviside")

/* ---- the 1D kernels ------------------------------------------------------ */

/* Lucy: (5/(4c)) (1 + 3u)(1 - u)^3 = (5/(4c)) (1 - 6u^2 + 8u^3 - 3u^4) */
static double
lucy_value(double c, double x)
{
  double u = fabs(x) / c;
  if (u >= 1)
    return 0;
  return 1.25 / c * (1 + u * u * (-6 + u * (8 - 3 * u)));
}

/* int_{-inf}^x: 1/2 + sgn(x) (5/4)(u - 2u^3 + 2u^4 - (3/5)u^5) */
static double
lucy_cdf(double c, double x)
{
  double u = fabs(x) / c;
  if (u >= 1)
    return x > 0 ? 1.0 : 0.0;
  double half = 1.25 * u * (1 + u * u * (-2 + u * (2 - 0.6 * u)));
  return x >= 0 ? 0.5 + half : 0.5 - half;
}

static double
gauss_value(double w, double k, double x)
{
  if (fabs(x) >= k * w)
    return 0;
  return exp(-0.5 * (x / w) * (x / w))
         / (sqrt(2 * GN_PI) * w * erf(k / sqrt(2.0)));
}

static double
gauss_cdf(double w, double k, double x)
{
  if (x >= k * w)
    return 1;
  if (x <= -k * w)
    return 0;
  return 0.5 + 0.5 * erf(x / (sqrt(2.0) * w)) / erf(k / sqrt(2.0));
}

double
gn_cg_kernel_value(const gn_cg_opts *o, double x)
{
  switch (o->kernel) {
  case GN_CG_KERNEL_GAUSS:
    return gauss_value(o->width, o->cutoff, x);
  case GN_CG_KERNEL_LUCY:
    return lucy_value(o->width, x);
  case GN_CG_KERNEL_HEAVISIDE:
    return fabs(x) < 0.5 * o->width ? 1.0 / o->width : 0.0;
  }
  return NAN;
}

double
gn_cg_kernel_cdf(const gn_cg_opts *o, double x)
{
  switch (o->kernel) {
  case GN_CG_KERNEL_GAUSS:
    return gauss_cdf(o->width, o->cutoff, x);
  case GN_CG_KERNEL_LUCY:
    return lucy_cdf(o->width, x);
  case GN_CG_KERNEL_HEAVISIDE: {
    double h = 0.5 * o->width;
    return x >= h ? 1.0 : x <= -h ? 0.0 : (x + h) / o->width;
  }
  }
  return NAN;
}

/* ---- one axis ------------------------------------------------------------ */

typedef struct {
  int smooth; /* 0: bins; 1: the kernel */
  int lucy;   /* the kernel is Lucy (else Gauss) */
  int point;  /* point sampling */
  int wrap;   /* indices modulo n */
  int image;  /* periodic, region narrower than the period */
  long n;
  double lo, h, hinv, L, centre;
  double c;           /* support half-width */
  double w, k;        /* Gauss */
  double gnorm;       /* Gauss: 1/erf(k/sqrt 2) */
  const double *tab;  /* Gauss: cdf, pdf, pdf' at -c + k dx, k = 0..GTAB */
  const double *ptab; /* Gauss: the cdf's cubic on each interval */
  int gcell;          /* Gauss, cell sampling: ax_weights by ptab */
  double tinv, tdx;   /* 1/dx, dx */
  int mmax;           /* most cells a point weighs in (ax_weights) */
} cg_axis;

static void
axis_setup(const gn_cg_grid *g, int a, cg_axis *ax)
{
  memset(ax, 0, sizeof *ax);
  const gn_cg_opts *o = &g->o;
  ax->n = (long)g->n[a];
  ax->lo = g->lo[a];
  ax->h = g->h[a];
  ax->hinv = 1.0 / g->h[a];
  ax->L = g->period[a];
  ax->centre = 0.5 * (g->lo[a] + g->hi[a]);
  ax->wrap = g->wrap[a];
  ax->image = g->periodic[a] && !g->wrap[a];
  int along = o->geom == GN_CG_GEOM_GRID || a == o->axis;
  ax->smooth = along && o->kernel != GN_CG_KERNEL_HEAVISIDE;
  ax->lucy = o->kernel == GN_CG_KERNEL_LUCY;
  ax->point = ax->smooth && o->sample == GN_CG_SAMPLE_POINT;
  if (ax->smooth) {
    ax->w = o->width;
    ax->k = o->cutoff;
    ax->c = ax->lucy ? o->width : o->width * o->cutoff;
    ax->gnorm = 1.0 / erf(o->cutoff / sqrt(2.0));
    ax->tab = g->gtab;
    ax->ptab = g->gtab ? g->gtab + 3 * (GTAB + 2) : NULL;
    ax->gcell = !ax->lucy && !ax->point && ax->ptab;
    ax->tinv = GTAB / (2 * ax->c);
    ax->tdx = 1.0 / ax->tinv;
  }
  /* ax_weights: k1 - k0 <= 2c/h + 1 cells plus the last one */
  double span = ax->smooth ? 2 * ax->c * ax->hinv : 0;
  ax->mmax = span + 3 < CG_MAXW ? (int)span + 3 : CG_MAXW;
}

/* floor and ceil without libm's calls (|t| < 2^62: cell indices) */
static inline long
ifloor(double t)
{
  long k = (long)t;
  return k - (t < (double)k);
}

static inline long
iceil(double t)
{
  long k = (long)t;
  return k + (t > (double)k);
}

/* The image of x nearest the region (axes narrower than the period). */
static double
axis_image(const cg_axis *ax, double x)
{
  if (ax->image)
    x -= ax->L * nearbyint((x - ax->centre) / ax->L);
  return x;
}

/* The Gaussian's cdf and pdf by cubic Hermite interpolation in a table of
 * the cdf (erf) and its two derivatives: the interpolation error is at
 * most dx^4/384 max|f^(4)| (dx = 2c/2048): below 1e-13 of the peak for the
 * cdf and the pdf (tests/test-cg.c compares with erf and exp).  The table
 * ends at +-c with the cdf exactly 0 and 1, so the cell weights of a point
 * still telescope to exactly 1. */
static inline double
hermite(const cg_axis *ax, double u, int deriv)
{
  double t = (u + ax->c) * ax->tinv;
  long k = (long)t;
  if (k >= GTAB)
    k = GTAB - 1;
  if (k < 0)
    k = 0;
  double th = t - (double)k, dx = ax->tdx;
  const double *a = ax->tab + 3 * k + deriv, *b = a + 3;
  double y0 = a[0], y1 = b[0], d0 = a[1] * dx, d1 = b[1] * dx;
  double t2 = th * th, t3 = t2 * th;
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + th) * d0
         + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * d1;
}

static inline double
ax_cdf(const cg_axis *ax, double u)
{
  if (ax->lucy)
    return lucy_cdf(ax->c, u);
  if (u >= ax->c)
    return 1;
  if (u <= -ax->c)
    return 0;
  return hermite(ax, u, 0);
}

/* The Gaussian's cdf from the cubics of the table: the Hermite
 * interpolant of hermite() in Horner form (3 multiply-adds). */
static inline double
gauss_cdf_fast(const cg_axis *ax, double u)
{
  if (u >= ax->c)
    return 1;
  if (u <= -ax->c)
    return 0;
  double t = (u + ax->c) * ax->tinv;
  long k = (long)t;
  if (k >= GTAB)
    k = GTAB - 1;
  double th = t - (double)k;
  const double *P = ax->ptab + 4 * k;
  return ((P[3] * th + P[2]) * th + P[1]) * th + P[0];
}

static double
ax_value(const cg_axis *ax, double u)
{
  if (ax->lucy)
    return lucy_value(ax->c, u);
  if (fabs(u) >= ax->c)
    return 0;
  return hermite(ax, u, 1);
}

static int
gauss_table(gn_cg_grid *g)
{
  double w = g->o.width, kc = g->o.cutoff, c = w * kc;
  double *t = malloc((3 * (GTAB + 2) + 4 * (GTAB + 1)) * sizeof *t);
  if (!t)
    return GN_ENOMEM;
  double gnorm = 1.0 / erf(kc / sqrt(2.0));
  for (int k = 0; k <= GTAB + 1; k++) {
    double u = -c + 2 * c * (double)k / GTAB;
    double pdf = gnorm * exp(-0.5 * (u / w) * (u / w)) / (sqrt(2 * GN_PI) * w);
    t[3 * k] = 0.5 + 0.5 * gnorm * erf(u / (sqrt(2.0) * w));
    t[3 * k + 1] = pdf;
    t[3 * k + 2] = -u / (w * w) * pdf;
  }
  t[0] = 0;
  t[3 * GTAB] = 1;
  /* the same cubic on each interval in powers of th (gauss_cdf) */
  double dx = 2 * c / GTAB, *P = t + 3 * (GTAB + 2);
  for (int k = 0; k < GTAB; k++) {
    double y0 = t[3 * k], y1 = t[3 * k + 3];
    double d0 = t[3 * k + 1] * dx, d1 = t[3 * k + 4] * dx;
    P[4 * k] = y0;
    P[4 * k + 1] = d0;
    P[4 * k + 2] = 3 * (y1 - y0) - 2 * d0 - d1;
    P[4 * k + 3] = 2 * (y0 - y1) + d0 + d1;
  }
  /* interval GTAB: the constant 1 at and beyond +c (gcell_weights) */
  P[4 * GTAB] = 1;
  P[4 * GTAB + 1] = P[4 * GTAB + 2] = P[4 * GTAB + 3] = 0;
  g->gtab = t;
  return GN_OK;
}

/* Map a cell index of the infinite lattice to the grid: -1 when outside. */
static long
ax_index(const cg_axis *ax, long k)
{
  if (ax->wrap) {
    k %= ax->n;
    return k < 0 ? k + ax->n : k;
  }
  return k >= 0 && k < ax->n ? k : -1;
}

/* ax_index of the raw cells k0, k0 + 1, ..., k0 + n - 1 into map[0..n):
 * one modulo for the first (the others step on from it), so the same
 * indices without a division a cell. */
static void
ax_map(const cg_axis *ax, long k0, long n, long *map)
{
  if (n <= 0)
    return;
  if (!ax->wrap) {
    for (long k = 0; k < n; k++)
      map[k] = k0 + k >= 0 && k0 + k < ax->n ? k0 + k : -1;
    return;
  }
  long r = ax_index(ax, k0);
  for (long k = 0; k < n; k++) {
    map[k] = r;
    r = r + 1 == ax->n ? 0 : r + 1;
  }
}

/* The cell-mean weights of axis ax at x between the raw cells k0..k1,
 * whose edges lo + k h lie within (x - c, x + c]: the outer edges' cdf are
 * 0 and 1 without evaluating them, so the weights telescope to 1 and cost
 * k1 - k0 kernel cdf.  fast (a constant at every call, so that the branch
 * folds away): the Gaussian's cdf from the Horner cubics (gauss_cdf_fast),
 * else ax_cdf.  Returns the count k1 - k0 + 1. */
static inline int
cell_weights(const cg_axis *ax, double x, long k0, long k1, double *w, int fast)
{
  double prev = 0;
  int m = 0;
  for (long k = k0; k < k1; k++) {
    double u = ax->lo + (double)(k + 1) * ax->h - x;
    double next = fast ? gauss_cdf_fast(ax, u) : ax_cdf(ax, u);
    w[m++] = next - prev;
    prev = next;
  }
  w[m++] = 1 - prev;
  return m;
}

/* The cells of axis ax that x (already imaged) weighs in: the raw lattice
 * indices *k0, *k0 + 1, ... (map them with ax_index) and their weights,
 * summing to 1 over the infinite lattice for bins and cell sampling.
 * Returns the count.  Cell sampling: cell_weights (2 to 3 kernel cdf for a
 * support 2c of two cells). */
static inline int
ax_weights(const cg_axis *ax, double x, long *k0p, double *w)
{
  if (!ax->smooth) {
    *k0p = ifloor((x - ax->lo) / ax->h);
    w[0] = 1;
    return 1;
  }
  int m = 0;
  if (ax->point) {
    /* nodes z_k = lo + (k + 1/2) h with |z_k - x| < c */
    long k0 = iceil((x - ax->c - ax->lo) * ax->hinv - 0.5);
    long k1 = ifloor((x + ax->c - ax->lo) * ax->hinv - 0.5);
    *k0p = k0;
    for (long k = k0; k <= k1 && m < CG_MAXW; k++)
      w[m++] = ax->h * ax_value(ax, ax->lo + ((double)k + 0.5) * ax->h - x);
    return m;
  }
  long k0 = ifloor((x - ax->c - ax->lo) * ax->hinv);
  long k1 = ifloor((x + ax->c - ax->lo) * ax->hinv);
  if (k1 - k0 >= CG_MAXW)
    k1 = k0 + CG_MAXW - 1;
  *k0p = k0;
  if (ax->gcell)
    return cell_weights(ax, x, k0, k1, w, 1);
  return cell_weights(ax, x, k0, k1, w, 0);
}

/* gcell_weights' points with ne edges each (a constant at each call, so
 * that the loop over the edges unrolls); returns whether every point had
 * at most ne edges (else those by cell_weights, their counts in m) */
static inline __attribute__((always_inline)) int
gcell_points(const cg_axis *ax, double x0, double l, const double *s, size_t nn,
             int mm, double *w, long *k0, long *m, long *lo, long *hi,
             const int ne)
{
  long kl = LONG_MAX, kh = LONG_MIN;
  int uniform = 1;
  const double c = ax->c, hinv = ax->hinv, base = ax->lo, h = ax->h;
  const double tinv = ax->tinv, tmax = GTAB;
  const double *ptab = ax->ptab;
  for (size_t k = 0; k < nn; k++) {
    double x = x0 - s[k] * l, *wk = w + k * (size_t)mm;
    long a = ifloor((x - c - base) * hinv);
    long b = ifloor((x + c - base) * hinv);
    if (b - a >= CG_MAXW)
      b = a + CG_MAXW - 1;
    k0[k] = a;
    if (b - a > ne) {
      m[k] = cell_weights(ax, x, a, b, wk, 1);
      uniform = 0;
    } else {
      double prev = 0;
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
      for (int e = 0; e < ne; e++) {
        double u = base + (double)(a + e + 1) * h - x;
        double t = (u + c) * tinv;
        t = t > 0 ? t : 0;
        t = t < tmax ? t : tmax;
        long q = (long)t;
        double th = t - (double)q;
        const double *P = ptab + 4 * q;
        double next = ((P[3] * th + P[2]) * th + P[1]) * th + P[0];
        wk[e] = next - prev;
        prev = next;
      }
      wk[ne] = 1 - prev;
      wk[mm - 1] = 0; /* cg_contract_avx2's fourth lane when mm - 1 = 3 */
      m[k] = ne + 1;
      b = a + ne;
    }
    kl = a < kl ? a : kl;
    kh = b > kh ? b : kh;
  }
  *lo = nn > 0 ? kl : 0;
  *hi = nn > 0 ? kh : -1;
  return uniform;
}

#ifdef CG_AVX2
static int cg_avx2(void);
static int cg_avx512(void);

/* The 4 x 4 transpose of rows r0..r3 (lane j of column c = row j's c). */
static inline __attribute__((always_inline, target("avx2"))) void
transpose4(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d out[4])
{
  __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1),
          t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  out[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  out[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  out[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  out[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/* gcell_points four points at a time by AVX2: the same operations on each
 * point in the same order, so the same bits (floor for ifloor, max and min
 * for the clamps' conditionals, a truncation for the table's index; no
 * fused multiply-add).  The four cubics of an edge are read as four rows
 * of the table (one 32-byte load each, the cubic's coefficients side by
 * side) and transposed; when ne + 1 is 3 or 4 the weights are transposed
 * into the points' rows too.  The last nn % 4 points go as a group of four
 * padded with copies of the last point (only the real ones stored); a
 * group of which one point spans more than ne edges by gcell_points. */
static inline __attribute__((always_inline, target("avx2"))) int
gcell_points4(const cg_axis *ax, double x0, double l, const double *s,
              size_t nn, int mm, double *w, long *k0, long *m, long *lo,
              long *hi, const int ne)
{
  long kl = LONG_MAX, kh = LONG_MIN;
  int uniform = 1;
  const __m256d vx0 = _mm256_set1_pd(x0), vl = _mm256_set1_pd(l),
                vc = _mm256_set1_pd(ax->c), vbase = _mm256_set1_pd(ax->lo),
                vhinv = _mm256_set1_pd(ax->hinv), vh = _mm256_set1_pd(ax->h),
                vtinv = _mm256_set1_pd(ax->tinv), vtmax = _mm256_set1_pd(GTAB),
                zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1),
                vne = _mm256_set1_pd(ne);
  const double *ptab = ax->ptab;
  double tmp[4 * CG_MAXW], fa4[4], sp[4];
  for (size_t k = 0; k < nn; k += 4) {
    size_t nk = nn - k < 4 ? nn - k : 4;
    __m256d sv;
    if (nk == 4) {
      sv = _mm256_loadu_pd(s + k);
    } else {
      for (size_t j = 0; j < 4; j++)
        sp[j] = s[k + (j < nk ? j : nk - 1)];
      sv = _mm256_loadu_pd(sp);
    }
    __m256d x = _mm256_sub_pd(vx0, _mm256_mul_pd(sv, vl));
    __m256d fa = _mm256_floor_pd(
        _mm256_mul_pd(_mm256_sub_pd(_mm256_sub_pd(x, vc), vbase), vhinv));
    __m256d fb = _mm256_floor_pd(
        _mm256_mul_pd(_mm256_sub_pd(_mm256_add_pd(x, vc), vbase), vhinv));
    /* every point within ne edges (and no NaN) */
    if (_mm256_movemask_pd(
            _mm256_cmp_pd(_mm256_sub_pd(fb, fa), vne, _CMP_LE_OQ))
        != 15) {
      long l4 = 0, h4 = -1;
      uniform &= gcell_points(ax, x0, l, s + k, nk, mm, w + k * (size_t)mm,
                              k0 + k, m + k, &l4, &h4, ne);
      kl = l4 < kl ? l4 : kl;
      kh = h4 > kh ? h4 : kh;
      continue;
    }
    __m256d prev = zero, wv[4] = { zero, zero, zero, zero };
    for (int e = 0; e < ne; e++) {
      __m256d u = _mm256_sub_pd(
          _mm256_add_pd(
              vbase,
              _mm256_mul_pd(_mm256_add_pd(fa, _mm256_set1_pd(e + 1)), vh)),
          x);
      __m256d t = _mm256_mul_pd(_mm256_add_pd(u, vc), vtinv);
      t = _mm256_min_pd(_mm256_max_pd(t, zero), vtmax);
      __m128i q = _mm256_cvttpd_epi32(t);
      __m256d th = _mm256_sub_pd(t, _mm256_cvtepi32_pd(q));
      __m128i i4 = _mm_slli_epi32(q, 2);
      __m256d p[4];
      transpose4(_mm256_loadu_pd(ptab + _mm_cvtsi128_si32(i4)),
                 _mm256_loadu_pd(ptab + _mm_extract_epi32(i4, 1)),
                 _mm256_loadu_pd(ptab + _mm_extract_epi32(i4, 2)),
                 _mm256_loadu_pd(ptab + _mm_extract_epi32(i4, 3)), p);
      __m256d next = _mm256_add_pd(
          _mm256_mul_pd(
              _mm256_add_pd(
                  _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(p[3], th), p[2]),
                                th),
                  p[1]),
              th),
          p[0]);
      if (ne <= 3)
        wv[e] = _mm256_sub_pd(next, prev);
      else
        _mm256_storeu_pd(tmp + 4 * e, _mm256_sub_pd(next, prev));
      prev = next;
    }
    if (ne <= 3) {
      /* the points' rows: ne + 1 weights, then 0 (slot mm - 1) */
      __m256d r[4];
      wv[ne] = _mm256_sub_pd(one, prev);
      transpose4(wv[0], wv[1], wv[2], wv[3], r);
      /* one store a row, written out (a loop of them became a memcpy
       * through the stack) */
      double *wk = w + k * (size_t)mm;
      _mm256_storeu_pd(wk, r[0]);
      if (nk > 1)
        _mm256_storeu_pd(wk + mm, r[1]);
      if (nk > 2)
        _mm256_storeu_pd(wk + 2 * mm, r[2]);
      if (nk > 3)
        _mm256_storeu_pd(wk + 3 * mm, r[3]);
      for (size_t j = 0; ne == 3 && j < nk; j++)
        wk[j * (size_t)mm + 4] = 0;
    } else {
      _mm256_storeu_pd(tmp + 4 * ne, _mm256_sub_pd(one, prev));
      for (size_t j = 0; j < nk; j++) {
        double *wk = w + (k + j) * (size_t)mm;
        for (int e = 0; e <= ne; e++)
          wk[e] = tmp[4 * e + j];
        wk[mm - 1] = 0; /* as gcell_points */
      }
    }
    _mm256_storeu_pd(fa4, fa);
    for (size_t j = 0; j < nk; j++) {
      k0[k + j] = (long)fa4[j];
      m[k + j] = ne + 1;
    }
    /* the lowest and highest first cell (the padding copies a real one) */
    __m128d lo2
        = _mm_min_pd(_mm256_castpd256_pd128(fa), _mm256_extractf128_pd(fa, 1)),
        hi2
        = _mm_max_pd(_mm256_castpd256_pd128(fa), _mm256_extractf128_pd(fa, 1));
    long a0 = (long)_mm_cvtsd_f64(_mm_min_sd(lo2, _mm_unpackhi_pd(lo2, lo2)));
    long a1 = (long)_mm_cvtsd_f64(_mm_max_sd(hi2, _mm_unpackhi_pd(hi2, hi2)));
    kl = a0 < kl ? a0 : kl;
    kh = a1 + ne > kh ? a1 + ne : kh;
  }
  *lo = nn > 0 ? kl : 0;
  *hi = nn > 0 ? kh : -1;
  return uniform;
}

static __attribute__((target("avx2"))) int
gcell_weights_avx2(const cg_axis *ax, double x0, double l, const double *s,
                   size_t nn, int mm, double *w, long *k0, long *m, long *lo,
                   long *hi)
{
  switch (mm - 2) {
  case 2:
    return gcell_points4(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 2);
  case 3:
    return gcell_points4(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 3);
  default:
    return gcell_points4(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, mm - 2);
  }
}

/* gcell_points4 eight points at a time by AVX-512 (F and DQ): the same
 * operations on each point in the same order, so the same bits (floor by
 * roundscale toward -inf, max and min for the clamps, a truncation for the
 * table's index, no fused multiply-add).  The eight cubics of an edge are
 * read as eight rows of the table (32 bytes each, two rows a register)
 * and transposed; when ne + 1 is 3 or 4 the weights are transposed into
 * the points' rows too (rows of 4 then 0 in slot mm - 1, as
 * gcell_points4).  The last nn % 8 points go as a group of eight padded
 * with copies of the last point (only the real ones stored); a group of
 * which one point spans more than ne edges by gcell_points. */
static inline __attribute__((always_inline, target("avx512f,avx512dq"))) int
gcell_points8(const cg_axis *ax, double x0, double l, const double *s,
              size_t nn, int mm, double *w, long *k0, long *m, long *lo,
              long *hi, const int ne)
{
  long kl = LONG_MAX, kh = LONG_MIN;
  int uniform = 1;
  const __m512d vx0 = _mm512_set1_pd(x0), vl = _mm512_set1_pd(l),
                vc = _mm512_set1_pd(ax->c), vbase = _mm512_set1_pd(ax->lo),
                vhinv = _mm512_set1_pd(ax->hinv), vh = _mm512_set1_pd(ax->h),
                vtinv = _mm512_set1_pd(ax->tinv), vtmax = _mm512_set1_pd(GTAB),
                zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1),
                vne = _mm512_set1_pd(ne);
  /* the 4 x 4 transposes within each half (t0, t2 -> coefficient 0, 2) */
  const __m512i lohalf = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0),
                hihalf = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  /* four weight vectors to eight rows of 4: pairs, then rows two at a time */
  const __m512i pair_lo = _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0),
                pair_hi = _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4),
                rows_lo = _mm512_set_epi64(11, 10, 3, 2, 9, 8, 1, 0),
                rows_hi = _mm512_set_epi64(15, 14, 7, 6, 13, 12, 5, 4);
  const double *ptab = ax->ptab;
  double tmp[8 * CG_MAXW], sp[8];
  for (size_t k = 0; k < nn; k += 8) {
    size_t nk = nn - k < 8 ? nn - k : 8;
    __mmask8 live = (__mmask8)((1u << nk) - 1);
    __m512d sv;
    if (nk == 8) {
      sv = _mm512_loadu_pd(s + k);
    } else {
      for (size_t j = 0; j < 8; j++)
        sp[j] = s[k + (j < nk ? j : nk - 1)];
      sv = _mm512_loadu_pd(sp);
    }
    __m512d x = _mm512_sub_pd(vx0, _mm512_mul_pd(sv, vl));
    __m512d fa = _mm512_roundscale_pd(
        _mm512_mul_pd(_mm512_sub_pd(_mm512_sub_pd(x, vc), vbase), vhinv),
        _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    __m512d fb = _mm512_roundscale_pd(
        _mm512_mul_pd(_mm512_sub_pd(_mm512_add_pd(x, vc), vbase), vhinv),
        _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    /* every point within ne edges (and no NaN) */
    if (_mm512_cmp_pd_mask(_mm512_sub_pd(fb, fa), vne, _CMP_LE_OQ) != 0xff) {
      long l8 = 0, h8 = -1;
      uniform &= gcell_points(ax, x0, l, s + k, nk, mm, w + k * (size_t)mm,
                              k0 + k, m + k, &l8, &h8, ne);
      kl = l8 < kl ? l8 : kl;
      kh = h8 > kh ? h8 : kh;
      continue;
    }
    __m512d prev = zero, wv[4] = { zero, zero, zero, zero };
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
    for (int e = 0; e < ne; e++) {
      __m512d u = _mm512_sub_pd(
          _mm512_add_pd(
              vbase,
              _mm512_mul_pd(_mm512_add_pd(fa, _mm512_set1_pd(e + 1)), vh)),
          x);
      __m512d t = _mm512_mul_pd(_mm512_add_pd(u, vc), vtinv);
      t = _mm512_min_pd(_mm512_max_pd(t, zero), vtmax);
      __m256i q = _mm512_cvttpd_epi32(t);
      __m512d th = _mm512_sub_pd(t, _mm512_cvtepi32_pd(q));
      __m256i i4 = _mm256_slli_epi32(q, 2);
      __m128i ilo = _mm256_castsi256_si128(i4),
              ihi = _mm256_extracti128_si256(i4, 1);
      __m512d r0 = _mm512_insertf64x4(
                  _mm512_castpd256_pd512(
                      _mm256_loadu_pd(ptab + _mm_cvtsi128_si32(ilo))),
                  _mm256_loadu_pd(ptab + _mm_cvtsi128_si32(ihi)), 1),
              r1 = _mm512_insertf64x4(
                  _mm512_castpd256_pd512(
                      _mm256_loadu_pd(ptab + _mm_extract_epi32(ilo, 1))),
                  _mm256_loadu_pd(ptab + _mm_extract_epi32(ihi, 1)), 1),
              r2 = _mm512_insertf64x4(
                  _mm512_castpd256_pd512(
                      _mm256_loadu_pd(ptab + _mm_extract_epi32(ilo, 2))),
                  _mm256_loadu_pd(ptab + _mm_extract_epi32(ihi, 2)), 1),
              r3 = _mm512_insertf64x4(
                  _mm512_castpd256_pd512(
                      _mm256_loadu_pd(ptab + _mm_extract_epi32(ilo, 3))),
                  _mm256_loadu_pd(ptab + _mm_extract_epi32(ihi, 3)), 1);
      __m512d t0 = _mm512_unpacklo_pd(r0, r1), t1 = _mm512_unpackhi_pd(r0, r1),
              t2 = _mm512_unpacklo_pd(r2, r3), t3 = _mm512_unpackhi_pd(r2, r3);
      __m512d p0 = _mm512_permutex2var_pd(t0, lohalf, t2),
              p1 = _mm512_permutex2var_pd(t1, lohalf, t3),
              p2 = _mm512_permutex2var_pd(t0, hihalf, t2),
              p3 = _mm512_permutex2var_pd(t1, hihalf, t3);
      __m512d next = _mm512_add_pd(
          _mm512_mul_pd(
              _mm512_add_pd(
                  _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(p3, th), p2), th),
                  p1),
              th),
          p0);
      if (ne <= 3)
        wv[e] = _mm512_sub_pd(next, prev);
      else
        _mm512_storeu_pd(tmp + 8 * e, _mm512_sub_pd(next, prev));
      prev = next;
    }
    double *wk = w + k * (size_t)mm;
    if (ne <= 3) {
      /* the points' rows: ne + 1 weights, then 0 (slot mm - 1) */
      wv[ne] = _mm512_sub_pd(one, prev);
      __m512d a0 = _mm512_permutex2var_pd(wv[0], pair_lo, wv[1]),
              b0 = _mm512_permutex2var_pd(wv[2], pair_lo, wv[3]),
              a1 = _mm512_permutex2var_pd(wv[0], pair_hi, wv[1]),
              b1 = _mm512_permutex2var_pd(wv[2], pair_hi, wv[3]);
      __m512d r2[4] = { _mm512_permutex2var_pd(a0, rows_lo, b0),
                        _mm512_permutex2var_pd(a0, rows_hi, b0),
                        _mm512_permutex2var_pd(a1, rows_lo, b1),
                        _mm512_permutex2var_pd(a1, rows_hi, b1) };
      if (mm == 4 && nk == 8) { /* the eight rows side by side */
        _mm512_storeu_pd(wk, r2[0]);
        _mm512_storeu_pd(wk + 8, r2[1]);
        _mm512_storeu_pd(wk + 16, r2[2]);
        _mm512_storeu_pd(wk + 24, r2[3]);
      } else {
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 8
#endif
        for (size_t j = 0; j < nk; j++) {
          __m512d rr = r2[j >> 1];
          _mm256_storeu_pd(wk + j * (size_t)mm,
                           (j & 1) ? _mm512_extractf64x4_pd(rr, 1)
                                   : _mm512_castpd512_pd256(rr));
        }
        for (size_t j = 0; ne == 3 && j < nk; j++)
          wk[j * (size_t)mm + 4] = 0;
      }
    } else {
      _mm512_storeu_pd(tmp + 8 * ne, _mm512_sub_pd(one, prev));
      for (size_t j = 0; j < nk; j++) {
        double *wj = wk + j * (size_t)mm;
        for (int e = 0; e <= ne; e++)
          wj[e] = tmp[8 * e + j];
        wj[mm - 1] = 0; /* as gcell_points */
      }
    }
    _mm512_mask_storeu_epi64(k0 + k, live, _mm512_cvttpd_epi64(fa));
    _mm512_mask_storeu_epi64(m + k, live, _mm512_set1_epi64(ne + 1));
    /* the lowest and highest first cell (the padding copies a real one) */
    long a0 = (long)_mm512_reduce_min_pd(fa),
         a1 = (long)_mm512_reduce_max_pd(fa);
    kl = a0 < kl ? a0 : kl;
    kh = a1 + ne > kh ? a1 + ne : kh;
  }
  *lo = nn > 0 ? kl : 0;
  *hi = nn > 0 ? kh : -1;
  return uniform;
}

static __attribute__((target("avx512f,avx512dq"))) int
gcell_weights_avx512(const cg_axis *ax, double x0, double l, const double *s,
                     size_t nn, int mm, double *w, long *k0, long *m, long *lo,
                     long *hi)
{
  switch (mm - 2) {
  case 2:
    return gcell_points8(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 2);
  case 3:
    return gcell_points8(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 3);
  default:
    return gcell_points8(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, mm - 2);
  }
}
#endif

/* ax_weights of a Gaussian cell-mean axis at the nn points x0 - s[k] l,
 * in one loop: weights at w + k mm, first raw cell k0[k], count m[k];
 * the lowest first cell and the highest last one into *lo, *hi.  Every
 * point gets the same count mm - 1 of cells (mm = ax->mmax): the cdf at
 * the mm - 2 edges above its first cell, without branches: the table's
 * coordinate clamped to [0, GTAB], whose ends give 0 and 1 exactly (the
 * table's interval GTAB is the constant 1), so that an edge beyond x + c
 * gives a weight 0, the weights of the other cells are gauss_cdf_fast's,
 * bit for bit (but for an edge within rounding of x + c, whose t rounds
 * to GTAB: 1 here, the cubic of interval GTAB - 1 at th = 1 there), and
 * they still telescope to 1.  A point spanning more edges (only when
 * mm = CG_MAXW, or within rounding of a whole 2c / h) by cell_weights.
 * Returns whether every point had mm - 1 cells. */
static int
gcell_weights(const cg_axis *ax, double x0, double l, const double *s,
              size_t nn, int mm, double *w, long *k0, long *m, long *lo,
              long *hi)
{
#ifdef CG_AVX2
  if (nn >= 4 && mm >= 4 && cg_avx512())
    return gcell_weights_avx512(ax, x0, l, s, nn, mm, w, k0, m, lo, hi);
  if (nn >= 4 && mm >= 4 && cg_avx2())
    return gcell_weights_avx2(ax, x0, l, s, nn, mm, w, k0, m, lo, hi);
#endif
  switch (mm - 2) {
  case 1:
    return gcell_points(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 1);
  case 2:
    return gcell_points(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 2);
  case 3:
    return gcell_points(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 3);
  case 4:
    return gcell_points(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, 4);
  default:
    return gcell_points(ax, x0, l, s, nn, mm, w, k0, m, lo, hi, mm - 2);
  }
}

/* Breakpoints of the weights of axis ax along x(s) = x0 - s l, s in (0,1),
 * appended to brk (capacity checked by the caller: ax_nbreak). */
static size_t
ax_breaks(const cg_axis *ax, double x0, double l, double *brk)
{
  if (l == 0)
    return 0;
  double x1 = x0 - l, linv = 1.0 / l;
  /* fmin and fmax without libm's calls (x0 is not nan) */
  double ymin = x1 < x0 ? x1 : x0, ymax = x1 > x0 ? x1 : x0;
  double offs[3];
  int no = 0;
  double base = ax->lo;
  if (!ax->smooth) {
    offs[no++] = 0;
  } else {
    if (ax->point)
      base += 0.5 * ax->h;
    offs[no++] = -ax->c;
    offs[no++] = ax->c;
    if (ax->lucy)
      offs[no++] = 0;
  }
  size_t nb = 0;
  for (int q = 0; q < no; q++) {
    double b = base + offs[q];
    long m0 = iceil((ymin - b) * ax->hinv);
    long m1 = ifloor((ymax - b) * ax->hinv);
    for (long mm = m0; mm <= m1; mm++) {
      double s = (x0 - (b + (double)mm * ax->h)) * linv;
      if (s > 0 && s < 1)
        brk[nb++] = s;
    }
  }
  return nb;
}

static size_t
ax_nbreak(const cg_axis *ax, double l)
{
  if (l == 0)
    return 0;
  return 3 * ((size_t)(fabs(l) / ax->h) + 2);
}

/* ---- the grid ------------------------------------------------------------ */

void
gn_cg_grid_free(gn_cg_grid *g)
{
  free(g->acc);
  free(g->sacc);
  free(g->nbuf);
  free(g->ibuf);
  free(g->cur);
  free(g->pdata);
  free(g->brk);
  free(g->seg);
  free(g->gtab);
  free(g->qtab);
  free(g->ord);
  free(g->bucket);
  free(g->qx);
  memset(g, 0, sizeof *g);
}

/* The sums are cleared by the next gn_cg_add (stale): granum cg resets the
 * grid after each snapshot's rows, and after the last one 96 MB of a 64^3
 * grid were cleared for nothing. */
void
gn_cg_grid_reset(gn_cg_grid *g)
{
  g->stale = 1;
  g->nsnap = 0;
  g->flags = 0;
  g->contacts = g->walls = 0;
}

static const char axis_name[3] = { 'x', 'y', 'z' };

int
gn_cg_grid_init(gn_cg_grid *g, const gn_cg_opts *o, const gn_box *box,
                gn_errctx *e)
{
  memset(g, 0, sizeof *g);
  g->o = *o;
  if (o->geom != GN_CG_GEOM_GRID && o->geom != GN_CG_GEOM_PROFILE)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "unknown geometry");
  if (o->geom == GN_CG_GEOM_PROFILE && (o->axis < 0 || o->axis > 2))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the profile axis must be 0, 1 or 2 (x, y, z)");
  if (o->kernel != GN_CG_KERNEL_HEAVISIDE
      && !(o->width > 0 && isfinite(o->width)))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the kernel width must be a number > 0 (got %g)",
                        o->width);
  if (o->kernel == GN_CG_KERNEL_GAUSS && !(o->cutoff >= 1 && o->cutoff <= 10))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the Gaussian cutoff must be in [1, 10] widths "
                        "(got %g)",
                        o->cutoff);
  if (o->quad < 0 || o->quad > CG_MAXQ)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the quadrature nodes must be 0 (auto) to %d", CG_MAXQ);
  if (o->sample != GN_CG_SAMPLE_CELL && o->sample != GN_CG_SAMPLE_POINT)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "unknown sampling");
  g->tilted = box->xy != 0 || box->xz != 0 || box->yz != 0;
  g->tilt[0] = box->xy;
  g->tilt[1] = box->xz;
  g->tilt[2] = box->yz;
  for (int a = 0; a < 3; a++)
    g->origin[a] = box->lo[a];
  if (g->tilted
      && !(isfinite(box->xy) && isfinite(box->xz) && isfinite(box->yz)))
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "the box's tilt is not finite (%g %g %g)", box->xy,
                        box->xz, box->yz);
  size_t ncell = 1;
  for (int a = 0; a < 3; a++) {
    size_t n = o->geom == GN_CG_GEOM_PROFILE ? (a == o->axis ? o->n[a] : 1)
                                             : o->n[a];
    if (n == 0)
      return gn_error_set(e, GN_EINVAL, NULL, 0, "zero cells along %c",
                          axis_name[a]);
    if (n > 100000000
        || ncell > SIZE_MAX / (GN_CG_NACC + GN_CG_NSACC) / sizeof(double) / n)
      return gn_error_set(e, GN_EINVAL, NULL, 0, "too many cells");
    ncell *= n;
    g->n[a] = n;
    double blo = box->lo[a], bhi = box->hi[a], L = bhi - blo;
    if (!(L > 0) || !isfinite(L))
      return gn_error_set(e, GN_EDOM, NULL, 0, "the box has no length along %c",
                          axis_name[a]);
    double lo = o->use_region ? o->lo[a] : blo;
    double hi = o->use_region ? o->hi[a] : bhi;
    if (!(hi > lo) || !isfinite(lo) || !isfinite(hi))
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "the region has no length along %c (%g:%g)",
                          axis_name[a], lo, hi);
    g->periodic[a] = box->periodic[a] != 0;
    g->period[a] = L;
    if (g->periodic[a]) {
      if (hi - lo > L * (1 + 1e-12))
        return gn_error_set(e, GN_EDOM, NULL, 0,
                            "the region %g:%g is longer than the period %g "
                            "along %c",
                            lo, hi, L, axis_name[a]);
      g->wrap[a] = fabs((hi - lo) - L) <= 1e-12 * L;
      if (g->wrap[a]) /* a full period: the grid is the box, shifted */
        hi = lo + L;
    } else if (hi <= blo || lo >= bhi) {
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "the region %g:%g lies outside the box %g:%g "
                          "along %c",
                          lo, hi, blo, bhi, axis_name[a]);
    }
    g->lo[a] = lo;
    g->hi[a] = hi;
    g->h[a] = (hi - lo) / (double)n;
  }
  g->ncell = ncell;
  int smooth_axes = 0;
  for (int a = 0; a < 3; a++) {
    cg_axis ax;
    axis_setup(g, a, &ax);
    if (!ax.smooth)
      continue;
    smooth_axes++;
    double len = g->hi[a] - g->lo[a];
    /* the support named as the user sets it: Lucy's 2c (c the width),
     * the Gaussian's 2 K w (K the cutoff, w the width) */
    double lim = g->periodic[a] ? g->period[a] : len;
    const char *what = g->periodic[a] ? "period" : "region";
    if (2 * ax.c > lim && ax.lucy)
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "the kernel's support 2c = %g (c the width %g) is "
                          "wider than the %s along %c (%g)",
                          2 * ax.c, ax.w, what, axis_name[a], lim);
    if (2 * ax.c > lim)
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "the kernel's support 2Kw = %g (cutoff K %g, width "
                          "w %g) is wider than the %s along %c (%g)",
                          2 * ax.c, ax.k, ax.w, what, axis_name[a], lim);
    if (ax.image && len + 2 * ax.c > g->period[a])
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "the region %g:%g and the kernel's support %s = %g "
                          "overlap their own periodic image along %c",
                          g->lo[a], g->hi[a], ax.lucy ? "2c" : "2Kw", 2 * ax.c,
                          axis_name[a]);
    if (2 * ax.c / g->h[a] + 3 > CG_MAXW)
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "the kernel spans more than %d cells along %c: "
                          "use fewer cells or a smaller width",
                          CG_MAXW - 8, axis_name[a]);
  }
  int nq = o->quad;
  if (nq == 0) {
    if (o->kernel == GN_CG_KERNEL_HEAVISIDE)
      nq = 1;
    else if (o->kernel == GN_CG_KERNEL_LUCY) {
      /* degree per smooth axis: 5 (cell), 4 (point); 2 nq - 1 >= degree */
      int deg = (o->sample == GN_CG_SAMPLE_POINT ? 4 : 5) * smooth_axes;
      nq = (deg + 2) / 2;
    } else
      nq = 0; /* adaptive: gauss_nodes */
  }
  g->nq = nq;
  if (nq > 0)
    gni_gauss_legendre(nq, g->gx, g->gw);
  g->cell_volume = g->h[0] * g->h[1] * g->h[2];
  for (int q = 0; q < GN_CG_NACC; q++)
    g->acc_slot[q] = -1;
  g->sacc_slot[0] = g->sacc_slot[1] = -1;
  /* huge pages (core/mem_impl.h), cleared by the first gn_cg_add */
  if (gni_mem_grow((void **)&g->cur, 0, ncell * 4 * sizeof *g->cur) != GN_OK)
    g->cur = NULL;
  g->cur_zero = 0;
  if (nq == 0 && (g->qtab = malloc(CG_QTAB * sizeof *g->qtab)) != NULL)
    for (int k = 1; k <= 10; k++)
      gni_gauss_legendre(k, g->qtab + k * (k - 1), g->qtab + k * k);
  if (!g->cur || (nq == 0 && !g->qtab)
      || (o->kernel == GN_CG_KERNEL_GAUSS && gauss_table(g) != GN_OK)) {
    gn_cg_grid_free(g);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory (%zu cells)",
                        ncell);
  }
  return GN_OK;
}

/* The weights of point x on the grid: per axis lists. */
typedef struct {
  int m[3];
  long idx[3][CG_MAXW];
  double w[3][CG_MAXW];
  int inside;  /* weighs in some cell along every axis */
  int partial; /* and part of its weight fell outside the grid */
} cg_stencil;

static void
stencil(const cg_axis ax[3], const double x[3], cg_stencil *st)
{
  st->inside = 1;
  st->partial = 0;
  for (int a = 0; a < 3; a++) {
    long *idx = st->idx[a];
    double *w = st->w[a], lost = 0;
    long k0;
    int m = ax_weights(&ax[a], axis_image(&ax[a], x[a]), &k0, w), mm = 0;
    for (int q = 0; q < m; q++) {
      long k = ax_index(&ax[a], k0 + q);
      if (k < 0) {
        lost += w[q];
      } else if (w[q] != 0) {
        idx[mm] = k;
        w[mm++] = w[q];
      }
    }
    st->m[a] = mm;
    if (mm == 0)
      st->inside = 0;
    else if (lost > 1e-12)
      st->partial = 1;
  }
}

/* acc[cell*NACC + off + q] += scale * W(cell) * val[q], q < nv */
static void
deposit(const gn_cg_grid *g, double *base, size_t stride, const cg_stencil *st,
        double scale, const double *val, int nv)
{
  size_t n0 = g->n[0], n1 = g->n[1];
  for (int c = 0; c < st->m[2]; c++) {
    double wz = scale * st->w[2][c];
    size_t kz = (size_t)st->idx[2][c] * n1;
    for (int b = 0; b < st->m[1]; b++) {
      double wyz = wz * st->w[1][b];
      size_t kyz = (kz + (size_t)st->idx[1][b]) * n0;
      for (int a = 0; a < st->m[0]; a++) {
        double ww = wyz * st->w[0][a];
        double *p = base + (kyz + (size_t)st->idx[0][a]) * stride;
        for (int q = 0; q < nv; q++)
          p[q] += ww * val[q];
      }
    }
  }
}

/* deposit of the fields act[0..na) of val only (the others are zero),
 * field act[q] at slot[q] of a cell's acc_n.  When the slots follow each
 * other (always but when a later snapshot widened the record), the values
 * are gathered once in slot order and each cell adds them in one run: the
 * same products and sums. */
static void
deposit_sel(const gn_cg_grid *g, const cg_stencil *st, const double *val,
            const int *act, const int *slot, int na)
{
  size_t an = (size_t)g->acc_n;
  size_t n0 = g->n[0], n1 = g->n[1];
  int run = na > 0 && na <= A_KIN;
  for (int q = 1; run && q < na; q++)
    run = slot[q] == slot[0] + q;
  double pv[A_KIN];
  for (int q = 0; run && q < na; q++)
    pv[q] = val[act[q]];
  double *acc0 = g->acc + (run ? slot[0] : 0);
  for (int c = 0; c < st->m[2]; c++) {
    double wz = st->w[2][c];
    size_t kz = (size_t)st->idx[2][c] * n1;
    for (int b = 0; b < st->m[1]; b++) {
      double wyz = wz * st->w[1][b];
      size_t kyz = (kz + (size_t)st->idx[1][b]) * n0;
      for (int a = 0; a < st->m[0]; a++) {
        double ww = wyz * st->w[0][a];
        double *p = acc0 + (kyz + (size_t)st->idx[0][a]) * an;
        if (!run) {
          for (int q = 0; q < na; q++)
            p[slot[q]] += ww * val[act[q]];
          continue;
        }
        int q = 0;
#ifdef __SSE2__ /* two at a time: the same products and sums */
        __m128d w2 = _mm_set1_pd(ww);
        for (; q + 2 <= na; q += 2)
          _mm_storeu_pd(p + q,
                        _mm_add_pd(_mm_loadu_pd(p + q),
                                   _mm_mul_pd(w2, _mm_loadu_pd(pv + q))));
#endif
        for (; q < na; q++)
          p[q] += ww * pv[q];
      }
    }
  }
}

/* brk[0..n) in increasing order (a few values: insertion) */
static void
sort_breaks(double *brk, size_t n)
{
  for (size_t i = 1; i < n; i++) {
    double v = brk[i];
    size_t j = i;
    for (; j > 0 && brk[j - 1] > v; j--)
      brk[j] = brk[j - 1];
    brk[j] = v;
  }
}

/* Gaussian, automatic quadrature: the nodes for a piece of length lam
 * widths (|l| ds / w), 3 to 10; longer pieces are split in equal parts
 * (deposit_segment) of at most the last bound.  The bounds keep the Gauss-
 * Legendre error of the product of three cell weights along the piece
 * below 5e-13 of its length ds, so that the pieces' errors sum to less
 * than 1e-12 of a contact's total: bench/bench-cg-nodes's calibration
 * against 24 nodes on 4 sub-pieces (random branch vectors, axis-aligned to
 * diagonal, cells of 0.5 to 6 widths), 2 to 7 % below its bounds.  Point
 * values (h times the pdf) need more nodes than cell means. */
static const double gauss_bound[2][8]
    = { { 0.09, 0.31, 0.67, 1.1, 1.58, 2.18, 2.7, 2.8 },
        { 0.05, 0.2, 0.46, 0.8, 1.22, 1.68, 2.2, 2.7 } };

static int
gauss_nodes(double lam, int point)
{
  for (int k = 0; k < 7; k++)
    if (lam <= gauss_bound[point][k])
      return 3 + k;
  return 10;
}

static int
grow(void **p, size_t *cap, size_t need, size_t size)
{
  if (need <= *cap)
    return GN_OK;
  size_t c = need * 2;
  void *q = realloc(*p, c * size);
  if (!q)
    return GN_ENOMEM;
  *p = q;
  *cap = c;
  return GN_OK;
}

/* The nodes of a segment (deposit_segment's pass 2): per axis the cell
 * weights of each node (one set when the segment does not move along it),
 * the first raw cell, the count; the block's lowest cell and size (nk[0]:
 * the stride of its rows, one more than its x cells). */
typedef struct {
  size_t nn;
  const double *nw;
  const double *wa[3];
  const long *k0a[3], *ma[3];
  long kmin[3], nk[3];
  int fixed[3], mm[3];
} cg_nodes;

/* The block's cell weights: sum over the nodes of the node's weight times
 * the product of its three axes' cell weights.  cx > 0: every node has
 * cx cells along x (a constant at each call: the inner loop unrolls);
 * 0: each node's own count.  The same products and sums in the same order
 * either way. */
static inline __attribute__((always_inline)) void
cg_contract(const cg_nodes *cn, double *blk, const long cx)
{
  const long nk0 = cn->nk[0], nk1 = cn->nk[1];
  for (size_t k = 0; k < cn->nn; k++) {
    size_t kx = cn->fixed[0] ? 0 : k, ky = cn->fixed[1] ? 0 : k,
           kz = cn->fixed[2] ? 0 : k;
    const double *restrict wx = cn->wa[0] + kx * (size_t)cn->mm[0],
                           *restrict wy = cn->wa[1] + ky * (size_t)cn->mm[1],
                           *restrict wz = cn->wa[2] + kz * (size_t)cn->mm[2];
    long mx = cx > 0 ? cx : cn->ma[0][kx], my = cn->ma[1][ky],
         mz = cn->ma[2][kz];
    long ox = cn->k0a[0][kx] - cn->kmin[0], oy = cn->k0a[1][ky] - cn->kmin[1],
         oz = cn->k0a[2][kz] - cn->kmin[2];
    double wq = cn->nw[k];
    for (long c = 0; c < mz; c++) {
      double wzq = wq * wz[c];
      double *row
          = blk + ((size_t)(oz + c) * (size_t)nk1 + (size_t)oy) * (size_t)nk0
            + ox;
      for (long b = 0; b < my; b++, row += nk0) {
        double wyz = wzq * wy[b];
        long a = 0;
#ifdef __SSE2__ /* two at a time: the same products and sums */
        if (cx > 0) {
          __m128d w2 = _mm_set1_pd(wyz);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
          for (; a + 1 < cx; a += 2)
            _mm_storeu_pd(row + a,
                          _mm_add_pd(_mm_loadu_pd(row + a),
                                     _mm_mul_pd(w2, _mm_loadu_pd(wx + a))));
        }
#endif
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 8
#endif
        for (; a < mx; a++)
          row[a] += wyz * wx[a];
      }
    }
  }
}

#ifdef CG_AVX2
/* cg_contract with every node's 3 (cx = 3: the fourth weight of each node
 * 0, read from its slot mm - 1 = 3) or 4 x cells, four at a time by AVX:
 * the same products and sums in the same order, so the same bits as the
 * SSE2 and scalar loops (a fourth lane adds wyz * 0 = +-0 to a cell of the
 * block or its padding, which leaves every sum as it was: no sum is -0). */
static inline __attribute__((always_inline, target("avx2"))) void
cg_contract4(const cg_nodes *cn, double *blk)
{
  const long nk0 = cn->nk[0], nk1 = cn->nk[1];
  for (size_t k = 0; k < cn->nn; k++) {
    size_t kx = cn->fixed[0] ? 0 : k, ky = cn->fixed[1] ? 0 : k,
           kz = cn->fixed[2] ? 0 : k;
    const double *restrict wx = cn->wa[0] + kx * (size_t)cn->mm[0],
                           *restrict wy = cn->wa[1] + ky * (size_t)cn->mm[1],
                           *restrict wz = cn->wa[2] + kz * (size_t)cn->mm[2];
    long my = cn->ma[1][ky], mz = cn->ma[2][kz];
    long ox = cn->k0a[0][kx] - cn->kmin[0], oy = cn->k0a[1][ky] - cn->kmin[1],
         oz = cn->k0a[2][kz] - cn->kmin[2];
    double wq = cn->nw[k];
    const __m256d x4 = _mm256_loadu_pd(wx);
    for (long c = 0; c < mz; c++) {
      double wzq = wq * wz[c];
      double *row
          = blk + ((size_t)(oz + c) * (size_t)nk1 + (size_t)oy) * (size_t)nk0
            + ox;
      for (long b = 0; b < my; b++, row += nk0) {
        __m256d w4 = _mm256_set1_pd(wzq * wy[b]);
        _mm256_storeu_pd(
            row, _mm256_add_pd(_mm256_loadu_pd(row), _mm256_mul_pd(w4, x4)));
      }
    }
  }
}

/* cg_contract4 when every node also has my cells along y and mz along z
 * (constants at each call): the nodes in runs of the same first cells
 * (the nodes of a piece), each run's my * mz rows of the block held in
 * registers while its nodes add to them, loaded before and stored after:
 * the same products added to each cell in the same order (node by node),
 * so the same bits as cg_contract4, without a store and a load of every
 * row at every node. */
static inline __attribute__((always_inline, target("avx2"))) void
cg_contract_runs(const cg_nodes *cn, double *blk, const long my, const long mz)
{
  const size_t nk0 = (size_t)cn->nk[0], nk1 = (size_t)cn->nk[1], nn = cn->nn;
  const size_t fx = !cn->fixed[0], fy = !cn->fixed[1], fz = !cn->fixed[2];
  const size_t sx = fx * (size_t)cn->mm[0], sy = fy * (size_t)cn->mm[1],
               sz = fz * (size_t)cn->mm[2];
  const long *k0x = cn->k0a[0], *k0y = cn->k0a[1], *k0z = cn->k0a[2];
  size_t k = 0;
  while (k < nn) {
    long ax0 = k0x[k * fx], ay0 = k0y[k * fy], az0 = k0z[k * fz];
    size_t end = k + 1;
    while (end < nn && k0x[end * fx] == ax0 && k0y[end * fy] == ay0
           && k0z[end * fz] == az0)
      end++;
    double *row0
        = blk
          + ((size_t)(az0 - cn->kmin[2]) * nk1 + (size_t)(ay0 - cn->kmin[1]))
                * nk0
          + (size_t)(ax0 - cn->kmin[0]);
    __m256d acc[4][4];
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
    for (long c = 0; c < mz; c++)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
      for (long b = 0; b < my; b++)
        acc[c][b] = _mm256_loadu_pd(row0 + ((size_t)c * nk1 + (size_t)b) * nk0);
    for (; k < end; k++) {
      const double *wx = cn->wa[0] + k * sx, *wy = cn->wa[1] + k * sy,
                   *wz = cn->wa[2] + k * sz;
      const __m256d x4 = _mm256_loadu_pd(wx);
      double wq = cn->nw[k];
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
      for (long c = 0; c < mz; c++) {
        double wzq = wq * wz[c];
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
        for (long b = 0; b < my; b++)
          acc[c][b] = _mm256_add_pd(
              acc[c][b], _mm256_mul_pd(_mm256_set1_pd(wzq * wy[b]), x4));
      }
    }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
    for (long c = 0; c < mz; c++)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
      for (long b = 0; b < my; b++)
        _mm256_storeu_pd(row0 + ((size_t)c * nk1 + (size_t)b) * nk0, acc[c][b]);
  }
}

/* yz3: every node has 3 cells along y and along z */
static __attribute__((target("avx2"))) void
cg_contract_avx2(const cg_nodes *cn, double *blk, int yz3)
{
  if (yz3)
    cg_contract_runs(cn, blk, 3, 3);
  else
    cg_contract4(cn, blk);
}

/* whether to run the AVX2 paths: the processor has AVX2 (libgcc's
 * record, read at each call: no state of our own) and gni_cg_simd */
static int
cg_avx2(void)
{
  return gni_cg_simd >= 1 && __builtin_cpu_supports("avx2");
}

/* and the AVX-512 paths (F and DQ; gni_cg_simd 2) */
static int
cg_avx512(void)
{
  return gni_cg_simd >= 2 && __builtin_cpu_supports("avx512f")
         && __builtin_cpu_supports("avx512dq");
}
#endif

/* four doubles (GCC's vector extension: two SSE2 halves, or one AVX
 * register in a function for AVX2) */
typedef double cg_v4d __attribute__((vector_size(32)));

/* 4 doubles from p, unaligned (no vector argument or return: their ABI
 * differs with AVX) */
#define V4_LOAD(v, p) memcpy(&(v), (p), sizeof(cg_v4d))

/* scatter_block's add of one cell: the 9 sums at acc += ww T, the first
 * eight as two vectors (t03, t47: T's, loaded once a block) */
#define SCATTER_ADD(accp, wwv)                                                 \
  do {                                                                         \
    double *acc_ = (accp), ww_ = (wwv);                                        \
    cg_v4d a03_, a47_;                                                         \
    V4_LOAD(a03_, acc_);                                                       \
    V4_LOAD(a47_, acc_ + 4);                                                   \
    a03_ += ww_ * t03;                                                         \
    a47_ += ww_ * t47;                                                         \
    memcpy(acc_, &a03_, sizeof a03_);                                          \
    memcpy(acc_ + 4, &a47_, sizeof a47_);                                      \
    acc_[8] += ww_ * T[8];                                                     \
  } while (0)

/* deposit_segment's pass 3: each nonzero cell ww of the block (rows of sx,
 * nk[0] cells used) into the grid's cells map[][] (-1: outside), ww T
 * added to the 9 sums at off, four at a time: the same products and sums
 * in each lane whatever the vector width.  dense (every cell of the block
 * in the grid, T finite): the cells of weight 0 too, without a test a
 * cell: they add ww T = +-0, which leaves every sum as it was (a sum
 * starts at +0 and is never -0: x + y is -0 only when both are), so the
 * same bits as skipping them. */
static inline __attribute__((always_inline)) void
scatter_block(const gn_cg_grid *g, const double *blk, long *const map[3],
              const long nk[3], long sx, const double T[9], int off, int dense,
              const long cx)
{
  size_t n0 = g->n[0], n1 = g->n[1], sn = (size_t)g->sacc_n;
  const long nx = cx > 0 ? cx : nk[0];
  const double *row = blk;
  cg_v4d t03, t47;
  V4_LOAD(t03, T);
  V4_LOAD(t47, T + 4);
  for (long c = 0; c < nk[2]; c++) {
    long kz = map[2][c];
    if (kz < 0) {
      row += (size_t)nk[1] * (size_t)sx;
      continue;
    }
    for (long b = 0; b < nk[1]; b++, row += sx) {
      long ky = map[1][b];
      if (ky < 0)
        continue;
      double *base
          = g->sacc + n0 * ((size_t)ky + n1 * (size_t)kz) * sn + (size_t)off;
      if (dense) { /* map[0] holds the x cells' offsets (kx sn) */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 4
#endif
        for (long a = 0; a < nx; a++) {
          SCATTER_ADD(base + map[0][a], row[a]);
        }
        continue;
      }
      for (long a = 0; a < nk[0]; a++) {
        double ww = row[a];
        long kx = map[0][a];
        if (ww == 0 || kx < 0)
          continue;
        SCATTER_ADD(base + (size_t)kx * sn, ww);
      }
    }
  }
}

#ifdef CG_AVX2
static __attribute__((target("avx2"))) void
scatter_block_avx2(const gn_cg_grid *g, const double *blk, long *const map[3],
                   const long nk[3], long sx, const double T[9], int off,
                   int dense)
{
  if (dense && nk[0] == 3)
    scatter_block(g, blk, map, nk, sx, T, off, 1, 3);
  else if (dense && nk[0] == 4)
    scatter_block(g, blk, map, nk, sx, T, off, 1, 4);
  else if (dense)
    scatter_block(g, blk, map, nk, sx, T, off, 1, 0);
  else
    scatter_block(g, blk, map, nk, sx, T, off, 0, 0);
}
#endif

/* The line integral of contact tensor T (9) along x0 - s l into sacc at
 * off.  Three passes: the quadrature nodes of the pieces between the
 * breakpoints; per axis, the cell weights at every node (once: an axis
 * the segment does not move along has one set for all nodes); the scalar
 * weight of each cell of the block the nodes reach, summed over the nodes;
 * then T is added once per cell, the block's raw indices mapped to the
 * grid's once per axis. */
static int
deposit_segment(gn_cg_grid *g, const cg_axis ax[3], const double x0in[3],
                const double l[3], const double T[9], int off)
{
  double x0[3];
  size_t need = 2;
  for (int a = 0; a < 3; a++) {
    x0[a] = axis_image(&ax[a], x0in[a]);
    need += ax_nbreak(&ax[a], l[a]);
  }
  if (grow((void **)&g->brk, &g->bcap, need, sizeof *g->brk) != GN_OK)
    return GN_ENOMEM;
  double *brk = g->brk;
  size_t nb = 0;
  brk[nb++] = 0;
  for (int a = 0; a < 3; a++)
    nb += ax_breaks(&ax[a], x0[a], l[a], brk + nb);
  brk[nb++] = 1;
  if (nb > 3)
    sort_breaks(brk + 1, nb - 2);
  /* pass 1: the nodes (s, weight) of every piece */
  int adapt = g->nq == 0, point = g->o.sample == GN_CG_SAMPLE_POINT;
  double lw = adapt ? sqrt(gn_dot3(l, l)) / g->o.width : 0;
  double lmax = gauss_bound[point][7];
  size_t nn = 0;
  /* the first CG_PIECES pieces' node and part counts, kept for the nodes'
   * loop below (a contact has a few pieces; more are counted again) */
  int pnq[CG_PIECES], pnsub[CG_PIECES];
  for (size_t p = 0; p + 1 < nb; p++) {
    double ds = brk[p + 1] - brk[p];
    if (!(ds > 0))
      continue;
    if (!adapt) {
      nn += (size_t)g->nq;
      continue;
    }
    double lam = lw * ds;
    size_t nsub = 1;
    if (lam > lmax) {
      nsub = (size_t)ceil(lam / lmax);
      lam /= (double)nsub;
    }
    int nq = gauss_nodes(lam, point);
    if (p < CG_PIECES) {
      pnq[p] = nq;
      pnsub[p] = (int)nsub;
    }
    nn += nsub * (size_t)nq;
  }
  size_t wn = 2 * nn;
  for (int a = 0; a < 3; a++)
    wn += nn * (size_t)ax[a].mmax;
  if (grow((void **)&g->nbuf, &g->ncap, wn, sizeof *g->nbuf) != GN_OK
      || grow((void **)&g->ibuf, &g->icap, 6 * nn, sizeof *g->ibuf) != GN_OK)
    return GN_ENOMEM;
  double *ns = g->nbuf, *nw = ns + nn;
  size_t q = 0;
  for (size_t p = 0; p + 1 < nb; p++) {
    double s0 = brk[p], ds = brk[p + 1] - s0;
    if (!(ds > 0))
      continue;
    int nq = g->nq, nsub = 1;
    const double *gx = g->gx, *gw = g->gw;
    if (adapt && p < CG_PIECES) {
      nq = pnq[p];
      nsub = pnsub[p];
    } else if (adapt) {
      double lam = lw * ds;
      if (lam > lmax) {
        nsub = (int)ceil(lam / lmax);
        lam /= nsub;
      }
      nq = gauss_nodes(lam, point);
    }
    if (adapt) {
      gx = g->qtab + nq * (nq - 1);
      gw = gx + nq;
    }
    ds /= nsub;
    for (int sub = 0; sub < nsub; sub++, s0 += ds) {
      int k = 0;
#ifdef __SSE2__ /* two at a time: the same products and sums */
      const __m128d s2 = _mm_set1_pd(s0), d2 = _mm_set1_pd(ds);
      for (; k + 2 <= nq; k += 2, q += 2) {
        _mm_storeu_pd(ns + q,
                      _mm_add_pd(s2, _mm_mul_pd(d2, _mm_loadu_pd(gx + k))));
        _mm_storeu_pd(nw + q, _mm_mul_pd(d2, _mm_loadu_pd(gw + k)));
      }
#endif
      for (; k < nq; k++, q++) {
        ns[q] = s0 + ds * gx[k];
        nw[q] = ds * gw[k];
      }
    }
  }
  /* pass 2: per axis the cells' weights at each node, and the block */
  double *wa[3];
  long *k0a[3], *ma[3], kmin[3], nk[3];
  int fixed[3], uniform[3] = { 0, 0, 0 };
  size_t nblock = 1, nmap = 0;
  double *wp = nw + nn;
  for (int a = 0; a < 3; a++) {
    int mm = ax[a].mmax;
    wa[a] = wp;
    wp += nn * (size_t)mm;
    k0a[a] = g->ibuf + 2 * (size_t)a * nn;
    ma[a] = k0a[a] + nn;
    fixed[a] = l[a] == 0;
    size_t nq = fixed[a] ? (nn > 0) : nn;
    long lo = 0, hi = -1;
    if (ax[a].gcell)
      uniform[a] = gcell_weights(&ax[a], x0[a], l[a], ns, nq, mm, wa[a], k0a[a],
                                 ma[a], &lo, &hi);
    else
      for (size_t k = 0; k < nq; k++) {
        long k0;
        int m = ax_weights(&ax[a], x0[a] - ns[k] * l[a], &k0, wa[a] + k * mm);
        k0a[a][k] = k0;
        ma[a][k] = m;
        if (k == 0 || k0 < lo)
          lo = k0;
        if (k == 0 || k0 + m - 1 > hi)
          hi = k0 + m - 1;
      }
    kmin[a] = lo;
    nk[a] = hi - lo + 1;
    nblock *= (size_t)(nk[a] > 0 ? nk[a] : 0);
    nmap += (size_t)(nk[a] > 0 ? nk[a] : 0);
  }
  if (nblock == 0)
    return GN_OK;
  /* the block's rows one cell longer than its x cells, so that no row's
   * four lanes in cg_contract_avx2 overlap the next row's (a load that
   * overlaps the part of a store still in flight stalls) */
  const long sx = nk[0] + 1;
  nblock = (size_t)sx * (size_t)nk[1] * (size_t)nk[2];
  if (grow((void **)&g->seg, &g->segcap, nblock, sizeof *g->seg) != GN_OK
      || grow((void **)&g->ibuf, &g->icap, 6 * nn + nmap, sizeof *g->ibuf)
             != GN_OK)
    return GN_ENOMEM;
  for (int a = 0; a < 3; a++) { /* ibuf may have moved */
    k0a[a] = g->ibuf + 2 * (size_t)a * nn;
    ma[a] = k0a[a] + nn;
  }
  double *blk = g->seg;
  memset(blk, 0, nblock * sizeof *blk);
  /* the x cells' count a constant of the loop when every node has the
   * same (cg_contract) */
  cg_nodes cn = { nn,
                  nw,
                  { wa[0], wa[1], wa[2] },
                  { k0a[0], k0a[1], k0a[2] },
                  { ma[0], ma[1], ma[2] },
                  { kmin[0], kmin[1], kmin[2] },
                  { sx, nk[1], nk[2] }, /* the row stride sx */
                  { fixed[0], fixed[1], fixed[2] },
                  { ax[0].mmax, ax[1].mmax, ax[2].mmax } };
  int cx = uniform[0] ? ax[0].mmax - 1 : 0;
#ifdef CG_AVX2
  if ((cx == 3 || cx == 4) && cg_avx2())
    cx = -1;
#endif
  switch (cx) {
#ifdef CG_AVX2
  case -1:
    cg_contract_avx2(&cn, blk,
                     uniform[1] && uniform[2] && ax[1].mmax == 4
                         && ax[2].mmax == 4);
    break;
#endif
  case 2:
    cg_contract(&cn, blk, 2);
    break;
  case 3:
    cg_contract(&cn, blk, 3);
    break;
  case 4:
    cg_contract(&cn, blk, 4);
    break;
  case 5:
    cg_contract(&cn, blk, 5);
    break;
  default:
    cg_contract(&cn, blk, 0);
  }
  /* pass 3: the block into the grid */
  long *map[3];
  map[0] = g->ibuf + 6 * nn;
  map[1] = map[0] + nk[0];
  map[2] = map[1] + nk[1];
  /* dense: no cell of the block outside the grid, T finite */
  int dense = 1;
  for (int a = 0; a < 3; a++) {
    ax_map(&ax[a], kmin[a], nk[a], map[a]);
    dense &= ax[a].wrap || (kmin[a] >= 0 && kmin[a] + nk[a] <= ax[a].n);
  }
  double tz = 0; /* 0 when every T is finite, else nan */
  for (int t = 0; t < 9; t++)
    tz += 0 * T[t];
  dense &= tz == 0;
  for (long a = 0; dense && a < nk[0]; a++)
    map[0][a] *= (long)g->sacc_n;
#ifdef CG_AVX2
  if (cg_avx2()) {
    scatter_block_avx2(g, blk, map, nk, sx, T, off, dense);
    return GN_OK;
  }
#endif
  if (dense)
    scatter_block(g, blk, map, nk, sx, T, off, 1, 0);
  else
    scatter_block(g, blk, map, nk, sx, T, off, 0, 0);
  return GN_OK;
}

/* Velocity of this snapshot at x, linear between the cell centres. */
static void
velocity_at(const gn_cg_grid *g, const cg_axis ax[3], const double xin[3],
            const double *vel, const unsigned char *ok, double out[3])
{
  long idx[3][2];
  double w[3][2];
  int m[3];
  for (int a = 0; a < 3; a++) {
    long n = ax[a].n;
    if (n == 1) {
      m[a] = 1;
      idx[a][0] = 0;
      w[a][0] = 1;
      continue;
    }
    double x = axis_image(&ax[a], xin[a]);
    double t = (x - ax[a].lo) / ax[a].h - 0.5;
    long k0 = (long)floor(t);
    if (!ax[a].wrap) {
      if (k0 < 0)
        k0 = 0;
      if (k0 > n - 2)
        k0 = n - 2;
    }
    double fr = t - (double)k0;
    m[a] = 2;
    idx[a][0] = ax_index(&ax[a], k0);
    idx[a][1] = ax_index(&ax[a], k0 + 1);
    w[a][0] = 1 - fr;
    w[a][1] = fr;
  }
  double v[3] = { 0, 0, 0 }, wsum = 0, vp[3] = { 0, 0, 0 }, wp = 0;
  int all = 1;
  for (int c = 0; c < m[2]; c++)
    for (int b = 0; b < m[1]; b++)
      for (int a = 0; a < m[0]; a++) {
        size_t k
            = (size_t)idx[0][a]
              + g->n[0] * ((size_t)idx[1][b] + g->n[1] * (size_t)idx[2][c]);
        double ww = w[0][a] * w[1][b] * w[2][c];
        if (!ok[k]) {
          all = 0;
          continue;
        }
        for (int q = 0; q < 3; q++)
          v[q] += ww * vel[3 * k + q];
        wsum += ww;
        if (ww > 0) {
          for (int q = 0; q < 3; q++)
            vp[q] += ww * vel[3 * k + q];
          wp += ww;
        }
      }
  if (all) {
    memcpy(out, v, sizeof v);
  } else if (wp > 0) {
    for (int q = 0; q < 3; q++)
      out[q] = vp[q] / wp;
  } else {
    out[0] = out[1] = out[2] = NAN;
  }
}

/* A vector d in lattice coordinates, D H^-1 d (gn_cg.h, triclinic
 * boxes): H's columns A = (Lx,0,0), B = (xy,Ly,0), C = (xz,yz,Lz). */
static void
lattice_vec(const gn_cg_grid *g, const double d[3], double q[3])
{
  double sz = d[2] / g->period[2];
  double qy = d[1] - g->tilt[2] * sz;
  q[0] = d[0] - g->tilt[0] * qy / g->period[1] - g->tilt[1] * sz;
  q[1] = qy;
  q[2] = d[2];
}

/* The cell of x (ncell when outside the grid): the sort key. */
static size_t
home_cell(const gn_cg_grid *g, const cg_axis ax[3], const double x[3])
{
  size_t k = 0, mul = 1;
  for (int a = 0; a < 3; a++) {
    double t = (axis_image(&ax[a], x[a]) - ax[a].lo) / ax[a].h;
    long i = ax_index(&ax[a], (long)floor(t));
    if (i < 0)
      return g->ncell;
    k += mul * (size_t)i;
    mul *= g->n[a];
  }
  return k;
}

/* order[0..n) = the indices 0..n-1 sorted by key[via[p]] (via NULL: by
 * key[p]; counting sort, stable): particles and contacts are visited cell
 * by cell, so that the cells' accumulators stay in cache (a dump's order
 * is by id, not by place).  Contacts sort by their particle i's key, read
 * through via = s->i, without an array of their own. */
static int
sort_by_cell(gn_cg_grid *g, const uint32_t *key, const size_t *via, size_t n,
             uint32_t *order)
{
  size_t nb = g->ncell + 2;
  if (nb > g->bucket_cap) {
    uint32_t *b = realloc(g->bucket, nb * sizeof *b);
    if (!b)
      return GN_ENOMEM;
    g->bucket = b;
    g->bucket_cap = nb;
  }
  uint32_t *cnt = g->bucket;
  memset(cnt, 0, nb * sizeof *cnt);
  for (size_t p = 0; p < n; p++)
    cnt[key[via ? via[p] : p] + 1]++;
  for (size_t k = 1; k < nb; k++)
    cnt[k] += cnt[k - 1];
  for (size_t p = 0; p < n; p++)
    order[cnt[key[via ? via[p] : p]]++] = (uint32_t)p;
  return GN_OK;
}

/* gn_state_branch inline for a pair without stored branch vectors or
 * contact points (nearly every contact of a pair dump): the minimum image
 * of the centres by gni_box_min_image, the function gn_state_branch calls
 * there, so the same bits; the rest through gn_state_branch. */
static inline int
cg_branch(const gn_snapshot *s, size_t c, size_t i, size_t j, double l[3])
{
  if (!(s->has & (GN_SNAPSHOT_HAS_BRANCH | GN_SNAPSHOT_HAS_CPOINT))
      && j != GN_SNAPSHOT_NO_PARTICLE) {
    gni_box_min_image(&s->box, s->x + 3 * i, s->x + 3 * j, l);
    return 1;
  }
  return gn_state_branch(s, c, l);
}

/* Widen a cell's record of *arr (*n doubles a cell, unit k at slot[k] or
 * -1 when absent) by the absent units of want[0..nw), each of width
 * doubles, appended in that order; the sums so far moved to the new
 * places (none when stale: then all are cleared anyway). */
static int
widen(gn_cg_grid *g, double **arr, int *slot, int *n, const int *want, int nw,
      int width)
{
  int add = 0;
  for (int k = 0; k < nw; k++)
    add += slot[want[k]] < 0;
  if (add == 0)
    return GN_OK;
  size_t nn = (size_t)*n + (size_t)add * (size_t)width, ncell = g->ncell;
  /* in huge pages (core/mem_impl.h): 77 MB of a 64^3 grid faulted 4 KiB
   * at a time were half of granum cg's page faults */
  double *a = NULL;
  if (gni_mem_grow((void **)&a, 0, ncell * nn * sizeof *a) != GN_OK)
    return GN_ENOMEM;
  memset(a, 0, ncell * nn * sizeof *a);
  int next = *n;
  for (int k = 0; k < nw; k++)
    if (slot[want[k]] < 0) {
      slot[want[k]] = next;
      next += width;
    }
  if (*arr && !g->stale && *n > 0)
    for (size_t c = 0; c < ncell; c++)
      memcpy(a + c * nn, *arr + c * (size_t)*n, (size_t)*n * sizeof *a);
  free(*arr);
  *arr = a;
  *n = (int)nn;
  return GN_OK;
}

int
gn_cg_add(gn_cg_grid *g, const gn_snapshot *s, const double *fext, gn_errctx *e)
{
  if (s->n == 0)
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "empty snapshot (step %ld): no particles", s->step);
  const double stilt[3] = { s->box.xy, s->box.xz, s->box.yz };
  static const char *const tilt_name[3] = { "xy", "xz", "yz" };
  for (int t = 0; t < 3; t++) {
    int ta = t == 2 ? 1 : 0; /* xy, xz lean along x, yz along y */
    double L = s->box.hi[ta] - s->box.lo[ta];
    if (!(fabs(stilt[t] - g->tilt[t]) <= 1e-12 * L))
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "snapshot %ld: the box's tilt %s = %g is not the "
                          "grid's (%g)",
                          s->step, tilt_name[t], stilt[t], g->tilt[t]);
  }
  for (int a = 0; a < 3; a++) {
    double L = s->box.hi[a] - s->box.lo[a];
    if ((s->box.periodic[a] != 0) != g->periodic[a]
        || (g->periodic[a] && fabs(L - g->period[a]) > 1e-12 * g->period[a])
        || (g->wrap[a] && fabs(s->box.lo[a] - g->lo[a]) > 1e-12 * L
            && !g->o.use_region))
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "snapshot %ld: the box along %c (%g:%g%s) is not "
                          "the grid's (%g:%g%s)",
                          s->step, axis_name[a], s->box.lo[a], s->box.hi[a],
                          s->box.periodic[a] ? ", periodic" : "", g->lo[a],
                          g->hi[a], g->periodic[a] ? ", periodic" : "");
  }
  size_t n = s->n, m = s->m, ncell = g->ncell;
  if (n > g->pcap) { /* huge pages (core/mem_impl.h), cleared below */
    free(g->pdata);
    g->pdata = NULL;
    g->pcap = 0;
    if (gni_mem_grow((void **)&g->pdata, 0, 6 * n * sizeof *g->pdata) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    g->pcap = n;
    g->pdata_zero = 0;
  }
  if (g->stale) {
    if (g->acc)
      memset(g->acc, 0, g->ncell * (size_t)g->acc_n * sizeof *g->acc);
    if (g->sacc)
      memset(g->sacc, 0, g->ncell * (size_t)g->sacc_n * sizeof *g->sacc);
    g->stale = 0;
  }
  cg_axis ax[3];
  for (int a = 0; a < 3; a++)
    axis_setup(g, a, &ax[a]);
  /* the positions the kernel sees: Cartesian, or lattice coordinates */
  const double *X = s->x;
  if (g->tilted) {
    if (n > g->qcap) {
      double *q = realloc(g->qx, 3 * n * sizeof *q);
      if (!q)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      g->qx = q;
      g->qcap = n;
    }
    for (size_t p = 0; p < n; p++) {
      double d[3];
      for (int a = 0; a < 3; a++)
        d[a] = s->x[3 * p + a] - g->origin[a];
      lattice_vec(g, d, g->qx + 3 * p);
      for (int a = 0; a < 3; a++)
        g->qx[3 * p + a] += g->origin[a];
    }
    X = g->qx;
  }
  /* visiting orders: particles, then contacts, by the cell of (their i),
   * in 32 bits (20 MB less at 10^6 particles than size_t) */
  if (n >= UINT32_MAX || m >= UINT32_MAX || ncell >= UINT32_MAX - 2)
    return gn_error_set(e, GN_ERANGE, NULL, 0,
                        "snapshot %ld: %zu particles, %zu contacts and %zu "
                        "cells: more than 2^32 - 3 of one",
                        s->step, n, m, ncell);
  /* the particles' contact counts in 32 bits (a contact counts once at
   * each end) */
  if (m >= UINT32_MAX / 2)
    return gn_error_set(e, GN_ERANGE, NULL, 0,
                        "snapshot %ld: %zu contacts: more than 2^31 - 2",
                        s->step, m);
  size_t need = 2 * n + m;
  if (need > g->ord_cap) {
    /* huge pages (core/mem_impl.h); the old orders are not kept */
    if (gni_mem_grow((void **)&g->ord, 0, need * sizeof *g->ord) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    g->ord_cap = need;
  }
  uint32_t *pkey = g->ord, *porder = pkey + n, *corder = porder + n;
  double sgn = g->o.tension_positive ? -1.0 : 1.0;
  int has_mass
      = (s->has & GN_SNAPSHOT_HAS_MASS) && (s->has & GN_SNAPSHOT_HAS_V);
  if (!has_mass)
    g->flags |= GN_CG_FLAG_NO_MASS;
  int has_delta = (s->has & GN_SNAPSHOT_HAS_DELTA) != 0;
  /* the passes o.want needs: the per-particle contact sums (coordination,
   * fabric), the contacts' line integrals, the particles' deposits (the
   * fields in act below), the kinetic stress */
  unsigned want = g->o.want;
  int want_pd = (want & (GN_CG_WANT_COORD | GN_CG_WANT_FABRIC)) != 0;
  int want_pair = (want & GN_CG_WANT_CONTACT) != 0;
  int want_wall = (want & GN_CG_WANT_BOUNDARY) != 0;
  int want_contacts = want_pd || want_pair || want_wall;
  int want_kin = has_mass && (want & GN_CG_WANT_KINETIC);
  int act[A_KIN] = { 0 }, nact = 0;
  for (int q = 0; q < A_KIN; q++) {
    unsigned bit = q == A_MASS || (q >= A_MOM && q < A_MOM + 3)
                       ? GN_CG_WANT_MASS
                   : q == A_VOL   ? GN_CG_WANT_VOLUME
                   : q == A_NUM   ? GN_CG_WANT_NUMBER | GN_CG_WANT_COORD
                   : q == A_COORD ? GN_CG_WANT_COORD
                   : q >= A_FLUX && q < A_FAB ? GN_CG_WANT_FLUX
                   : q >= A_FAB && q < A_B    ? GN_CG_WANT_FABRIC
                                              : GN_CG_WANT_BODY;
    /* the fields that can be nonzero in this snapshot */
    if ((want & bit)
        && (has_mass
            || (q != A_MASS && !(q >= A_MOM && q < A_MOM + 3)
                && !(q >= A_FLUX && q < A_FLUX + 6)))
        && (fext || !(q >= A_B && q < A_B + 3)))
      act[nact++] = q;
  }
  int want_particles = nact > 0 || want_kin;
  int want_fext = fext && g->o.fext_stress && want_wall;
  /* the sums this snapshot adds to (the boundary stress of wall contacts
   * when the first one comes) */
  int fields[A_END], nfields = 0;
  for (int q = 0; q < nact; q++)
    fields[nfields++] = act[q];
  for (int q = 0; want_kin && q < 6; q++)
    fields[nfields++] = A_KIN + q;
  static const int grp_sc = 0, grp_sb = 1;
  if (widen(g, &g->acc, g->acc_slot, &g->acc_n, fields, nfields, 1) != GN_OK
      || (want_pair
          && widen(g, &g->sacc, g->sacc_slot, &g->sacc_n, &grp_sc, 1, 9)
                 != GN_OK)
      || (want_fext
          && widen(g, &g->sacc, g->sacc_slot, &g->sacc_n, &grp_sb, 1, 9)
                 != GN_OK))
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  int slot[A_KIN];
  for (int q = 0; q < nact; q++)
    slot[q] = g->acc_slot[act[q]];
  for (size_t p = 0; (want_particles || want_contacts || want_fext) && p < n;
       p++)
    pkey[p] = (uint32_t)home_cell(g, ax, X + 3 * p);
  if (((want_particles || want_fext)
       && sort_by_cell(g, pkey, NULL, n, porder) != GN_OK)
      || (want_contacts && sort_by_cell(g, pkey, s->i, m, corder) != GN_OK))
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");

  /* ---- contacts: per-particle counts and sum n n; the stresses.  The
   * counts in pkey's place (no longer needed after the sorts: memory
   * already touched, 8 MB less at 10^6 particles than a double each) */
  double *pd = g->pdata;
  uint32_t *pcnt = pkey;
  if (want_pd && !g->pdata_zero)
    memset(pd, 0, 6 * n * sizeof *pd);
  if (want_pd)
    memset(pcnt, 0, n * sizeof *pcnt);
  if (want_pd)
    g->pdata_zero = 0;
  size_t used = 0;
  int lost = 0;
  /* one pass over the contacts, cell by cell of i: the counts and n n of
   * both particles, then the contact's line integral */
  for (size_t cc = 0; want_contacts && cc < m; cc++) {
    size_t c = corder[cc];
    if (has_delta && s->delta[c] < 0)
      continue;
    size_t i = s->i[c], j = s->j[c];
    int wall = j == GN_SNAPSHOT_NO_PARTICLE;
    used++;
    if (wall)
      g->walls++;
    if (want_pd) {
      pcnt[i]++;
      if (!wall)
        pcnt[j]++;
    }
    double l[3];
    if (!cg_branch(s, c, i, j, l)) {
      g->flags |= GN_CG_FLAG_WALL_NOGEOM;
      continue;
    }
    double l2 = gn_dot3(l, l);
    if (want_pd && l2 > 0) {
      double inv = 1.0 / l2, nn[6];
      for (int q = 0; q < 6; q++)
        nn[q] = l[sym_a[q]] * l[sym_b[q]] * inv;
      for (int q = 0; q < 6; q++) {
        pd[6 * i + q] += nn[q];
        if (!wall)
          pd[6 * j + q] += nn[q];
      }
    }
    if (!(wall ? want_wall : want_pair))
      continue;
    const double *f = s->f + 3 * c;
    double T[9];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        T[3 * a + b] = sgn * f[a] * l[b];
    double lq[3];
    if (g->tilted)
      lattice_vec(g, l, lq);
    if (wall && g->sacc_slot[1] < 0
        && widen(g, &g->sacc, g->sacc_slot, &g->sacc_n, &grp_sb, 1, 9) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    int rc = deposit_segment(g, ax, X + 3 * i, g->tilted ? lq : l, T,
                             g->sacc_slot[wall]);
    if (rc != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "out of memory");
  }
  g->contacts += used;
  if (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD) /* unknown, not none */
    g->flags |= GN_CG_FLAG_CONTACTS_UNREAD;
  else if (want_contacts && used == 0)
    g->flags |= GN_CG_FLAG_NO_CONTACTS;
  /* the external forces as wall contacts at r_p along them */
  for (size_t pp = 0; want_fext && pp < n; pp++) {
    size_t p = porder[pp];
    const double *r = fext + 3 * p;
    double fm = sqrt(gn_dot3(r, r));
    if (!(fm > 0))
      continue;
    double b[3], T[9];
    for (int a = 0; a < 3; a++)
      b[a] = s->r[p] * r[a] / fm;
    for (int a = 0; a < 3; a++)
      for (int q = 0; q < 3; q++)
        T[3 * a + q] = sgn * r[a] * b[q];
    double bq[3];
    if (g->tilted)
      lattice_vec(g, b, bq);
    int rc = deposit_segment(g, ax, X + 3 * p, g->tilted ? bq : b, T,
                             g->sacc_slot[1]);
    if (rc != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "out of memory");
  }

  /* ---- particles */
  double *cur = g->cur;
  if (want_kin && !g->cur_zero)
    memset(cur, 0, 4 * ncell * sizeof *cur);
  if (want_kin)
    g->cur_zero = 0;
  const double vk = 4.0 * GN_PI / 3.0;
  double inside = 0;
  cg_stencil st;
  for (size_t pp = 0; want_particles && pp < n; pp++) {
    size_t p = porder[pp];
    stencil(ax, X + 3 * p, &st);
    double r = s->r[p], Vp = vk * r * r * r;
    if (st.partial)
      lost = 1;
    inside += st.inside;
    /* the particle's 22 fields, in the accumulator layout A_MASS..A_B */
    double val[22];
    const double *v = has_mass ? s->v + 3 * p : NULL;
    double mp = has_mass ? s->mass[p] : 0;
    val[A_MASS] = mp;
    val[A_VOL] = Vp;
    val[A_NUM] = 1;
    for (int q = 0; q < 3; q++)
      val[A_MOM + q] = has_mass ? mp * v[q] : 0;
    val[A_COORD] = want_pd ? (double)pcnt[p] : 0;
    for (int q = 0; q < 6; q++) {
      val[A_FLUX + q] = has_mass ? sgn * mp * v[sym_a[q]] * v[sym_b[q]] : 0;
      val[A_FAB + q] = want_pd ? Vp * pd[6 * p + q] : 0;
    }
    for (int q = 0; q < 3; q++)
      val[A_B + q] = fext ? fext[3 * p + q] : 0;
    deposit_sel(g, &st, val, act, slot, nact);
    if (want_kin) {
      double mv[4] = { mp, val[A_MOM], val[A_MOM + 1], val[A_MOM + 2] };
      deposit(g, cur, 4, &st, 1.0, mv, 4);
    }
  }
  if (want_particles && !(inside > 0))
    g->flags |= GN_CG_FLAG_EMPTY;
  if (lost)
    g->flags |= GN_CG_FLAG_EDGE_LOSS;

  /* ---- kinetic stress: fluctuations about V(x_p) of this snapshot */
  if (want_kin) {
    /* velocity per cell in place of the momentum; ok = mass > 0 */
    unsigned char *ok = malloc(ncell);
    double *vel = NULL;
    if (gni_mem_grow((void **)&vel, 0, 3 * ncell * sizeof *vel) != GN_OK)
      vel = NULL;
    if (!ok || !vel) {
      free(ok);
      free(vel);
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    }
    for (size_t k = 0; k < ncell; k++) {
      double mk = cur[4 * k];
      ok[k] = mk > 0;
      for (int q = 0; q < 3; q++)
        vel[3 * k + q] = mk > 0 ? cur[4 * k + 1 + q] / mk : 0;
    }
    for (size_t pp = 0; pp < n; pp++) {
      size_t p = porder[pp];
      stencil(ax, X + 3 * p, &st);
      if (!st.inside)
        continue;
      double V[3], d[3], val[6];
      velocity_at(g, ax, X + 3 * p, vel, ok, V);
      for (int q = 0; q < 3; q++)
        d[q] = isnan(V[q]) ? 0 : s->v[3 * p + q] - V[q];
      for (int q = 0; q < 6; q++)
        val[q] = sgn * s->mass[p] * d[sym_a[q]] * d[sym_b[q]];
      deposit(g, g->acc + g->acc_slot[A_KIN], (size_t)g->acc_n, &st, 1.0, val,
              6);
    }
    free(ok);
    free(vel);
  }
  g->nsnap++;
  return GN_OK;
}

static void
sym_to9(const double *s6, double k, double t[9])
{
  for (int q = 0; q < 6; q++) {
    t[3 * sym_a[q] + sym_b[q]] = k * s6[q];
    t[3 * sym_b[q] + sym_a[q]] = k * s6[q];
  }
}

/* The fields of c outside want: nan (gn_cg_opts.want). */
static void
not_wanted(unsigned want, gn_cg_cell *c)
{
  if (!(want & GN_CG_WANT_NUMBER))
    c->number = NAN;
  if (!(want & GN_CG_WANT_MASS)) {
    c->rho = NAN;
    for (int q = 0; q < 3; q++)
      c->mom[q] = c->v[q] = NAN;
  }
  if (!(want & GN_CG_WANT_VOLUME))
    c->nu = NAN;
  if (!(want & GN_CG_WANT_COORD))
    c->C = c->coord = NAN;
  if (!(want & GN_CG_WANT_BODY))
    for (int q = 0; q < 3; q++)
      c->b[q] = NAN;
  unsigned sall = GN_CG_WANT_KINETIC | GN_CG_WANT_CONTACT | GN_CG_WANT_BOUNDARY;
  for (int q = 0; q < 9; q++) {
    if (!(want & GN_CG_WANT_FLUX))
      c->flux[q] = NAN;
    if (!(want & GN_CG_WANT_KINETIC))
      c->sk[q] = NAN;
    if (!(want & GN_CG_WANT_CONTACT))
      c->sc[q] = NAN;
    if (!(want & GN_CG_WANT_BOUNDARY))
      c->sb[q] = NAN;
    if ((want & sall) != sall)
      c->s[q] = NAN;
    if (!(want & GN_CG_WANT_FABRIC))
      c->fabric[q] = NAN;
  }
}

int
gn_cg_cell_get(const gn_cg_grid *g, size_t cell, gn_cg_cell *c)
{
  memset(c, 0, sizeof *c);
  if (cell >= g->ncell)
    return GN_EINVAL;
  if (g->nsnap == 0)
    return GN_EDOM;
  size_t ix = cell % g->n[0], iy = (cell / g->n[0]) % g->n[1],
         iz = cell / (g->n[0] * g->n[1]);
  size_t id[3] = { ix, iy, iz };
  for (int a = 0; a < 3; a++)
    c->x[a] = g->lo[a] + ((double)id[a] + 0.5) * g->h[a];
  if (g->tilted) { /* the centre in q to x = o + H D^-1 (q - o) */
    double u[3];
    for (int a = 0; a < 3; a++)
      u[a] = c->x[a] - g->origin[a];
    c->x[2] = g->origin[2] + u[2];
    c->x[1] = g->origin[1] + u[1] + g->tilt[2] * u[2] / g->period[2];
    c->x[0] = g->origin[0] + u[0] + g->tilt[0] * u[1] / g->period[1]
              + g->tilt[1] * u[2] / g->period[2];
  }
  /* the cell's sums in the full layout, 0 for those never added */
  double A[A_END] = { 0 }, S[S_END] = { 0 };
  const double *ra = g->acc ? g->acc + cell * (size_t)g->acc_n : NULL;
  for (int q = 0; ra && q < A_END; q++)
    if (g->acc_slot[q] >= 0)
      A[q] = ra[g->acc_slot[q]];
  const double *rs = g->sacc ? g->sacc + cell * (size_t)g->sacc_n : NULL;
  for (int q = 0; rs && q < 2; q++)
    if (g->sacc_slot[q] >= 0)
      memcpy(S + 9 * q, rs + g->sacc_slot[q], 9 * sizeof *S);
  double k = 1.0 / (g->cell_volume * (double)g->nsnap);
  int nomass = (g->flags & GN_CG_FLAG_NO_MASS) != 0;
  /* gni_overflowed: a sum that overflowed in both signs is +inf, never
   * taken for a documented nan (a cell without mass or particles) */
  c->number = k * A[A_NUM];
  c->rho = nomass ? NAN : k * A[A_MASS];
  c->nu = k * A[A_VOL];
  c->coord = k * A[A_COORD];
  c->C = A[A_NUM] > 0 ? A[A_COORD] / A[A_NUM] : NAN;
  for (int q = 0; q < 3; q++) {
    c->mom[q] = nomass ? NAN : gni_overflowed(k * A[A_MOM + q]);
    c->v[q] = !nomass && A[A_MASS] > 0
                  ? gni_overflowed(A[A_MOM + q] / A[A_MASS])
                  : NAN;
    c->b[q] = gni_overflowed(k * A[A_B + q]);
  }
  unsigned want = g->o.want;
  if (!nomass && (want & GN_CG_WANT_MASS) && !(A[A_MASS] > 0))
    c->flags |= GN_CG_FLAG_EMPTY;
  sym_to9(A + A_FLUX, k, c->flux);
  sym_to9(A + A_KIN, k, c->sk);
  sym_to9(A + A_FAB, k, c->fabric);
  for (int q = 0; q < 9; q++) {
    if (nomass) {
      c->flux[q] = NAN;
      c->sk[q] = 0;
    }
    c->sc[q] = gni_overflowed(k * S[S_SC + q]);
    c->sb[q] = gni_overflowed(k * S[S_SB + q]);
    c->s[q] = gni_overflowed(c->sk[q] + c->sc[q] + c->sb[q]);
    if (!nomass)
      c->flux[q] = gni_overflowed(c->flux[q]);
    c->fabric[q] = gni_overflowed(c->fabric[q]);
  }
  c->flags |= g->flags & ~(unsigned)GN_CG_FLAG_EMPTY;
  if (g->flags & GN_CG_FLAG_CONTACTS_UNREAD) /* no contacts to sum */
    want &= ~(unsigned)(GN_CG_WANT_COORD | GN_CG_WANT_FABRIC
                        | GN_CG_WANT_CONTACT | GN_CG_WANT_BOUNDARY);
  if ((want & GN_CG_WANT_ALL) != GN_CG_WANT_ALL)
    not_wanted(want, c);
  return GN_OK;
}

/* ---- per-particle quantities --------------------------------------------- */

void
gn_cg_particle_opts_init(gn_cg_particle_opts *o)
{
  o->cmin = 4;
  o->single_pass = 0;
  o->half_split = 0;
  o->tension_positive = 0;
}

void
gn_cg_particles_free(gn_cg_particles *p)
{
  free(p->C);
  free(p->rattler);
  free(p->S);
  free(p->fsum);
  free(p->mob_max);
  free(p->mob_mean);
  memset(p, 0, sizeof *p);
}

int
gn_cg_particles_compute(const gn_snapshot *s, const gn_cg_particle_opts *o,
                        gn_cg_particles *out, gn_errctx *e)
{
  gn_cg_particle_opts def;
  if (!o) {
    gn_cg_particle_opts_init(&def);
    o = &def;
  }
  if (o->cmin < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "cmin must be at least 1");
  size_t n = s->n;
  if (n == 0)
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "empty snapshot (step %ld): no particles", s->step);
  if (n > out->cap) {
    gn_cg_particles_free(out);
    out->C = malloc(n * sizeof *out->C);
    out->rattler = malloc(n);
    out->S = malloc(9 * n * sizeof *out->S);
    out->fsum = malloc(n * sizeof *out->fsum);
    out->mob_max = malloc(n * sizeof *out->mob_max);
    out->mob_mean = malloc(n * sizeof *out->mob_mean);
    if (!out->C || !out->rattler || !out->S || !out->fsum || !out->mob_max
        || !out->mob_mean) {
      gn_cg_particles_free(out);
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    }
    out->cap = n;
  }
  if (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD) {
    /* the contacts are unknown, not none: nan, no rattler test (0) */
    out->flags = GN_CG_FLAG_CONTACTS_UNREAD;
    for (size_t p = 0; p < n; p++) {
      out->C[p] = out->fsum[p] = out->mob_max[p] = out->mob_mean[p] = NAN;
      for (int k = 0; k < 9; k++)
        out->S[9 * p + k] = NAN;
    }
    memset(out->rattler, 0, n);
    out->n4 = out->m4 = NAN;
    return GN_OK;
  }
  out->flags = 0;
  memset(out->C, 0, n * sizeof *out->C);
  memset(out->S, 0, 9 * n * sizeof *out->S);
  memset(out->fsum, 0, n * sizeof *out->fsum);
  memset(out->mob_mean, 0, n * sizeof *out->mob_mean);
  for (size_t p = 0; p < n; p++)
    out->mob_max[p] = -1;
  double sgn = o->tension_positive ? -1.0 : 1.0;
  int has_delta = (s->has & GN_SNAPSHOT_HAS_DELTA) != 0;
  int has_ft = (s->has & GN_SNAPSHOT_HAS_FT) != 0;
  size_t used = 0;
  for (size_t c = 0; c < s->m; c++) {
    if (has_delta && s->delta[c] < 0)
      continue;
    used++;
    size_t i = s->i[c], j = s->j[c];
    int pair = j != GN_SNAPSHOT_NO_PARTICLE;
    out->C[i] += 1;
    if (pair)
      out->C[j] += 1;
    const double *f = s->f + 3 * c;
    double fm = sqrt(gn_dot3(f, f));
    out->fsum[i] += fm;
    if (pair)
      out->fsum[j] += fm;
    double l[3];
    if (!gn_state_branch(s, c, l)) {
      out->flags |= GN_CG_FLAG_WALL_NOGEOM;
      continue;
    }
    /* levers: from the centre of i to the contact point: -a_i l, and of j:
     * (1 - a_i) l, so that f (x) a_i l + (-f) (x) (-(1 - a_i) l) = f l */
    double ai;
    if (!pair)
      ai = 1;
    else if (o->half_split)
      ai = 0.5;
    else if (s->has & GN_SNAPSHOT_HAS_CPOINT) {
      double d[3];
      gn_box_min_image(&s->box, s->x + 3 * i, s->cpoint + 3 * c, d);
      double l2 = gn_dot3(l, l);
      ai = l2 > 0 ? gn_dot3(d, l) / l2 : 0.5;
    } else {
      double ri = s->r[i], rj = s->r[j];
      ai = ri + rj > 0 ? ri / (ri + rj) : 0.5;
    }
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        double t = sgn * f[a] * l[b];
        out->S[9 * i + 3 * a + b] += ai * t;
        if (pair)
          out->S[9 * j + 3 * a + b] += (1 - ai) * t;
      }
    double l2 = gn_dot3(l, l);
    if (l2 > 0) {
      double inv = 1 / sqrt(l2), nv[3], ftv[3];
      for (int a = 0; a < 3; a++)
        nv[a] = l[a] * inv;
      double fn = gn_dot3(f, nv);
      if (has_ft)
        memcpy(ftv, s->ft + 3 * c, sizeof ftv);
      else
        for (int a = 0; a < 3; a++)
          ftv[a] = f[a] - fn * nv[a];
      if (fn > 0) {
        double mob = gni_norm3(ftv) / fn;
        size_t pp[2] = { i, j };
        for (int q = 0; q < (pair ? 2 : 1); q++) {
          size_t p = pp[q];
          if (mob > out->mob_max[p])
            out->mob_max[p] = mob;
          out->mob_mean[p] += mob; /* divided by the count below */
        }
      }
    }
  }
  if (used == 0)
    out->flags |= GN_CG_FLAG_NO_CONTACTS;
  /* mean mobilisation: recount the contacts with f_n > 0 per particle */
  double *cnt = calloc(n, sizeof *cnt);
  if (!cnt)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  for (size_t c = 0; c < s->m; c++) {
    if (has_delta && s->delta[c] < 0)
      continue;
    double l[3];
    if (!gn_state_branch(s, c, l))
      continue;
    if (!(gn_dot3(s->f + 3 * c, l) > 0))
      continue;
    cnt[s->i[c]] += 1;
    if (s->j[c] != GN_SNAPSHOT_NO_PARTICLE)
      cnt[s->j[c]] += 1;
  }
  for (size_t p = 0; p < n; p++) {
    if (cnt[p] > 0) {
      out->mob_mean[p] /= cnt[p];
    } else {
      out->mob_mean[p] = NAN;
      out->mob_max[p] = NAN;
    }
  }
  free(cnt);
  gn_state_work w;
  memset(&w, 0, sizeof w);
  int rc = gn_state_rattlers(s, o->cmin, o->single_pass, &w, out->rattler,
                             &out->n4, &out->m4, e);
  gn_state_work_free(&w);
  return rc;
}
