/* state.c -- the micro-macro state of a snapshot (see gn_state.h). */
#include <config.h>

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_state.h>
#include "core/box_impl.h"
#include "core/mem_impl.h"
#include "core/util_impl.h"

#if defined(__SSE2__) && (!defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD == 0)
#include <emmintrin.h>
#define GNI_STATE_SSE2 1
#endif

#define GN_PI 3.14159265358979323846

/* ---- two doubles at a time, for the contact pass's tensor sums ---------
 * SSE2's packed operations are the scalar IEEE operations two lanes at a
 * time (no contraction, no other rounding), so a sum kept in pairs gets
 * the same bits as element by element; elsewhere a pair of doubles. */
#ifdef GNI_STATE_SSE2
typedef __m128d v2;
static inline v2
v2_load(const double *p)
{
  return _mm_loadu_pd(p);
}
static inline v2
v2_load1(const double *p)
{
  return _mm_load_sd(p);
}
static inline void
v2_store(double *p, v2 a)
{
  _mm_storeu_pd(p, a);
}
static inline void
v2_store1(double *p, v2 a)
{
  _mm_store_sd(p, a);
}
static inline v2
v2_add(v2 a, v2 b)
{
  return _mm_add_pd(a, b);
}
static inline v2
v2_sub(v2 a, v2 b)
{
  return _mm_sub_pd(a, b);
}
static inline v2
v2_mul(v2 a, v2 b)
{
  return _mm_mul_pd(a, b);
}
static inline v2
v2_add1(v2 a, v2 b)
{
  return _mm_add_sd(a, b);
}
static inline v2
v2_sub1(v2 a, v2 b)
{
  return _mm_sub_sd(a, b);
}
static inline v2
v2_mul1(v2 a, v2 b)
{
  return _mm_mul_sd(a, b);
}
/* (a.lo, b.lo), (a.hi, b.hi), (a.hi, b.lo) */
static inline v2
v2_lolo(v2 a, v2 b)
{
  return _mm_unpacklo_pd(a, b);
}
static inline v2
v2_hihi(v2 a, v2 b)
{
  return _mm_unpackhi_pd(a, b);
}
static inline v2
v2_hilo(v2 a, v2 b)
{
  return _mm_shuffle_pd(a, b, 1);
}
static inline double
v2_lo(v2 a)
{
  return _mm_cvtsd_f64(a);
}
static inline v2
v2_set1(double x)
{
  return _mm_set1_pd(x);
}
#else
typedef struct {
  double lo, hi;
} v2;
static inline v2
v2_make(double lo, double hi)
{
  v2 r = { lo, hi };
  return r;
}
static inline v2
v2_load(const double *p)
{
  return v2_make(p[0], p[1]);
}
static inline v2
v2_load1(const double *p)
{
  return v2_make(p[0], 0);
}
static inline void
v2_store(double *p, v2 a)
{
  p[0] = a.lo;
  p[1] = a.hi;
}
static inline void
v2_store1(double *p, v2 a)
{
  p[0] = a.lo;
}
static inline v2
v2_add(v2 a, v2 b)
{
  return v2_make(a.lo + b.lo, a.hi + b.hi);
}
static inline v2
v2_sub(v2 a, v2 b)
{
  return v2_make(a.lo - b.lo, a.hi - b.hi);
}
static inline v2
v2_mul(v2 a, v2 b)
{
  return v2_make(a.lo * b.lo, a.hi * b.hi);
}
static inline v2
v2_add1(v2 a, v2 b)
{
  return v2_make(a.lo + b.lo, a.hi);
}
static inline v2
v2_sub1(v2 a, v2 b)
{
  return v2_make(a.lo - b.lo, a.hi);
}
static inline v2
v2_mul1(v2 a, v2 b)
{
  return v2_make(a.lo * b.lo, a.hi);
}
static inline v2
v2_lolo(v2 a, v2 b)
{
  return v2_make(a.lo, b.lo);
}
static inline v2
v2_hihi(v2 a, v2 b)
{
  return v2_make(a.hi, b.hi);
}
static inline v2
v2_hilo(v2 a, v2 b)
{
  return v2_make(a.hi, b.lo);
}
static inline double
v2_lo(v2 a)
{
  return a.lo;
}
static inline v2
v2_set1(double x)
{
  return v2_make(x, x);
}
#endif
static inline double
v2_hi(v2 a)
{
  return v2_lo(v2_hihi(a, a));
}

/* 1 when both lanes of l are non-zero and twice their magnitude is at most
 * lim's lane: the shortcut test of branch_near, two components at once
 * (2|x| is |x| + |x| exactly; NaN fails it, as the scalar test). */
static inline int
v2_near(v2 l, v2 lim)
{
#ifdef GNI_STATE_SSE2
  __m128d a = _mm_andnot_pd(_mm_set1_pd(-0.0), l);
  __m128d ok = _mm_and_pd(_mm_cmpneq_pd(l, _mm_setzero_pd()),
                          _mm_cmple_pd(_mm_add_pd(a, a), lim));
  return _mm_movemask_pd(ok) == 3;
#else
  return l.lo != 0 && l.hi != 0 && 2 * fabs(l.lo) <= lim.lo
         && 2 * fabs(l.hi) <= lim.hi;
#endif
}

/* A tensor of 9 in pairs, row-major: (t0 t1) (t2 t3) (t4 t5) (t6 t7) t8
 * (in q8's low lane); written out, no loops or arrays, so that the
 * compiler keeps the pairs in registers. */
typedef struct {
  v2 q0, q2, q4, q6, q8;
} v9;

static inline v9
v9_load(const double t[9])
{
  v9 r = { v2_load(t), v2_load(t + 2), v2_load(t + 4), v2_load(t + 6),
           v2_load1(t + 8) };
  return r;
}

static inline void
v9_store(double t[9], v9 a)
{
  v2_store(t, a.q0);
  v2_store(t + 2, a.q2);
  v2_store(t + 4, a.q4);
  v2_store(t + 6, a.q6);
  v2_store1(t + 8, a.q8);
}

/* The products a[r] b[q] of a (x) b, a = (a01, a2), b = (b01, b2) (the
 * pairs of elements 0 1 and the low lane 2): each the one multiplication
 * outer_add(t, a, b, 1) and outer_nn make of it (a[r] b[q] and b[q] a[r]
 * are one product). */
static inline v9
v9_outer(v2 a01, v2 a2, v2 b01, v2 b2)
{
  v9 r = {
    v2_mul(v2_lolo(a01, a01), b01),              /* a0b0 a0b1 */
    v2_mul(a01, v2_lolo(b2, b01)),               /* a0b2 a1b0 */
    v2_mul(v2_hihi(a01, a01), v2_hilo(b01, b2)), /* a1b1 a1b2 */
    v2_mul(v2_lolo(a2, a2), b01),                /* a2b0 a2b1 */
    v2_mul1(a2, b2)                              /* a2b2 */
  };
  return r;
}

static inline v9
v9_add(v9 t, v9 d)
{
  v9 r = { v2_add(t.q0, d.q0), v2_add(t.q2, d.q2), v2_add(t.q4, d.q4),
           v2_add(t.q6, d.q6), v2_add1(t.q8, d.q8) };
  return r;
}

/* t += d in memory */
static inline void
v9_add_to(double t[9], v9 d)
{
  v9_store(t, v9_add(v9_load(t), d));
}

void
gn_state_opts_init(gn_state_opts *o)
{
  o->want = GN_STATE_WANT_ALL;
  o->cmin = 4;
  o->single_pass = 0;
  o->mu = NAN;
  o->slide_tol = 1e-9;
  o->strong_tol = 1e-9;
  o->tension_positive = 0;
  o->k = NAN;
  o->normal = GN_STATE_NORMAL_BRANCH;
  gn_tensor_opts_init(&o->tensor);
  o->strain_ref = NULL;
  o->region = NULL;
  o->region_weight = GN_REGION_WEIGHT_VOLUME;
  o->volume = NAN;
  o->external = 0;
  o->gravity[0] = o->gravity[1] = o->gravity[2] = 0;
}

static void fn_free(void *fnb);

void
gn_state_work_free(gn_state_work *w)
{
  fn_free(w->fnb);
  free(w->count);
  free(w->start);
  free(w->adj);
  free(w->queue);
  free(w->gone);
  free(w->w);
  free(w->res);
  memset(w, 0, sizeof *w);
}

/* The rattler test's CSR adjacency is 32-bit: its offsets go up to 2m,
 * its entries and queue up to n.  A graph beyond that (4 10^9 contact
 * ends) is swept to the end instead. */
static int
csr_fits(size_t n, size_t m)
{
  return n < UINT32_MAX - 1 && m < (UINT32_MAX - 1) / 2;
}

/* Grow the workspace to n particles (the counts) and, for the rattler
 * test (`graph`), its gone and, when they fit in 32 bits (csr_fits), the
 * start, queue and adjacency of m contacts (contents not kept: each pass
 * writes its arrays before reading them; large ones in huge pages,
 * core/mem_impl.h).  C alone needs the counts, 8 bytes a particle. */
static int
work_reserve(gn_state_work *w, size_t n, size_t m, int graph)
{
  if (n + 1 > SIZE_MAX / sizeof(size_t) - 1)
    return GN_ENOMEM;
  size_t cap = n + 1;
  if (cap > w->ncap) {
    void *c = w->count;
    int rc = gni_mem_grow(&c, 0, cap * sizeof *w->count);
    w->count = c;
    if (rc != GN_OK)
      return GN_ENOMEM;
    w->ncap = cap;
  }
  if (!graph)
    return GN_OK;
  int csr = csr_fits(n, m);
  if (cap > w->gcap) {
    void *st = w->start, *q = w->queue, *g = w->gone;
    int rc = gni_mem_grow(&g, 0, cap);
    w->gone = g;
    if (rc == GN_OK && csr)
      rc = gni_mem_grow(&st, 0, (cap + 1) * sizeof *w->start);
    w->start = st;
    if (rc == GN_OK && csr)
      rc = gni_mem_grow(&q, 0, cap * sizeof *w->queue);
    w->queue = q;
    if (rc != GN_OK)
      return GN_ENOMEM;
    if (csr)
      w->gcap = cap;
  }
  if (csr && 2 * m + 1 > w->mcap) {
    size_t mc = 2 * m + 1;
    void *a = w->adj;
    if (gni_mem_grow(&a, 0, mc * sizeof *w->adj) != GN_OK)
      return GN_ENOMEM;
    w->adj = a;
    w->mcap = mc;
  }
  return GN_OK;
}

/* Minimum image a - c: gn_box_min_image, with a fast path for orthogonal
 * boxes: nothing to do when |d| <= L/2, one subtraction of L when
 * L/2 < |d| <= 3L/2 (wrapped coordinates), nearbyint only beyond.  The
 * result is gn_box_min_image's except at exact ties |d/L| = 1/2 or 3/2,
 * where both images are equally near. */
static void
mi(const gn_box *b, const double *a, const double *c, double d[3])
{
  if (b->xy != 0 || b->xz != 0 || b->yz != 0) {
    gn_box_min_image(b, a, c, d);
    return;
  }
  for (int k = 0; k < 3; k++) {
    double x = a[k] - c[k];
    if (b->periodic[k]) {
      double L = b->hi[k] - b->lo[k], h = 0.5 * L;
      if (x > h) {
        if (x <= 3 * h)
          x -= L;
        else
          x -= nearbyint(x / L) * L;
      } else if (x < -h) {
        if (x >= -3 * h)
          x += L;
        else
          x -= nearbyint(x / L) * L;
      }
    }
    d[k] = x;
  }
}

static int branch_other(const gn_snapshot *s, size_t c, double l[3]);

/* gn_state_branch inside the passes: the stored branch, or the minimum
 * image of a pair's centres, without a call */
static inline int
branch_of(const gn_snapshot *s, size_t c, double l[3])
{
  if (s->has & GN_SNAPSHOT_HAS_BRANCH) {
    memcpy(l, s->branch + 3 * c, 3 * sizeof *l);
    return 1;
  }
  size_t j = s->j[c];
  if (!(s->has & GN_SNAPSHOT_HAS_CPOINT) && j != GN_SNAPSHOT_NO_PARTICLE) {
    gni_box_min_image(&s->box, s->x + 3 * s->i[c], s->x + 3 * j, l);
    return 1;
  }
  return branch_other(s, c, l);
}

int
gn_state_branch(const gn_snapshot *s, size_t c, double l[3])
{
  return branch_of(s, c, l);
}

/* The contact pass's branch vectors from the centres: gni_box_min_image's
 * bits, with a shortcut for a pair nearer than half an edge along every
 * periodic axis (nearly every contact).  There the image counts are all
 * +-0 and gni_box_min_image subtracts +-0 (n L, n yz, ...) from each
 * component, which leaves a non-zero finite component as it is: the
 * difference a - c itself, when no component is 0 (whose sign the
 * subtractions may change) and 2|d_k| <= lim[k] for every k.  lim[k] is
 * the edge of a periodic axis, +inf along the others; near_limits
 * returns 0 (no shortcut) for a tilted box or a periodic edge that is not
 * finite and positive. */
static int
near_limits(const gn_box *b, double lim[3])
{
  if (b->xy != 0 || b->xz != 0 || b->yz != 0)
    return 0;
  for (int k = 0; k < 3; k++) {
    double L = b->hi[k] - b->lo[k];
    if (b->periodic[k] && !(L > 0 && L < INFINITY))
      return 0;
    lim[k] = b->periodic[k] ? L : INFINITY;
  }
  return 1;
}

static inline int
branch_near(const gn_snapshot *s, size_t c, const double *lim, double l[3])
{
  if (lim && !(s->has & (GN_SNAPSHOT_HAS_BRANCH | GN_SNAPSHOT_HAS_CPOINT))) {
    size_t j = s->j[c];
    if (j != GN_SNAPSHOT_NO_PARTICLE) {
      const double *a = s->x + 3 * s->i[c], *b = s->x + 3 * j;
      double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
      if (d0 != 0 && d1 != 0 && d2 != 0 && 2 * fabs(d0) <= lim[0]
          && 2 * fabs(d1) <= lim[1] && 2 * fabs(d2) <= lim[2]) {
        l[0] = d0;
        l[1] = d1;
        l[2] = d2;
        return 1;
      }
    }
  }
  return branch_of(s, c, l);
}

static int
branch_other(const gn_snapshot *s, size_t c, double l[3])
{
  if (s->has & GN_SNAPSHOT_HAS_BRANCH) {
    memcpy(l, s->branch + 3 * c, 3 * sizeof *l);
    return 1;
  }
  const double *xi = s->x + 3 * s->i[c];
  size_t j = s->j[c];
  if (s->has & GN_SNAPSHOT_HAS_CPOINT) {
    const double *cp = s->cpoint + 3 * c;
    double a[3], b[3] = { 0, 0, 0 };
    mi(&s->box, xi, cp, a);
    if (j != GN_SNAPSHOT_NO_PARTICLE)
      mi(&s->box, s->x + 3 * j, cp, b);
    for (int k = 0; k < 3; k++)
      l[k] = a[k] - b[k];
    return 1;
  }
  if (j == GN_SNAPSHOT_NO_PARTICLE) {
    l[0] = l[1] = l[2] = NAN;
    return 0;
  }
  /* the readers' minimum image (gn_io_reader_opts.omit_branch: the same
   * bits as the branch they would have stored) */
  gni_box_min_image(&s->box, xi, s->x + 3 * j, l);
  return 1;
}

/* The rattler test's sweeps before the adjacency: states of gone[p] */
enum {
  ALIVE = 0,
  PENDING = 1,
  DONE = 2,
  NEXT = 3
}; /* ALIVE 0: rattler_sweep */
#define RATTLER_SWEEPS 1

/* Contact c between two particles (not a wall's) and, when closed is
 * given, closed: the contacts the rattler test counts. */
static inline int
particle_pair(const gn_snapshot *s, const unsigned char *closed, size_t c)
{
  return (!closed || closed[c]) && s->j[c] != GN_SNAPSHOT_NO_PARTICLE;
}

/* A sweep's step on the contact of i and j (gi, gj their gone[]): one
 * contact taken off the alive one's count when the other is PENDING,
 * which makes it NEXT when the count falls below cm (rattler_sweep). */
static inline void
sweep_pair(size_t i, size_t j, unsigned gi, unsigned gj, size_t cm,
           size_t *count, unsigned char *gone)
{
  if (gi == PENDING && gj == ALIVE) {
    if (--count[j] < cm)
      gone[j] = NEXT;
  } else if (gj == PENDING && gi == ALIVE) {
    if (--count[i] < cm)
      gone[i] = NEXT;
  }
}

/* The end of a sweep: PENDING -> DONE, NEXT -> PENDING; the particles
 * pending now. */
static __attribute__((noinline)) size_t
sweep_next(unsigned char *gone, size_t n)
{
  size_t pending = 0;
  for (size_t p = 0; p < n; p++) {
    if (gone[p] == PENDING)
      gone[p] = DONE;
    else if (gone[p] == NEXT) {
      gone[p] = PENDING;
      pending++;
    }
  }
  return pending;
}

/* One sweep of the removal over the closed pair contacts: a contact of a
 * PENDING particle (removed, its contacts not yet taken off) with an ALIVE
 * one takes one off the alive one's count, which is NEXT (pending in the
 * next sweep) when it falls below cm.  Then PENDING -> DONE, NEXT ->
 * PENDING; the particles pending now. */
static size_t
rattler_sweep(const gn_snapshot *s, const unsigned char *closed, size_t cm,
              size_t *count, unsigned char *gone, size_t *walls)
{
  /* the arrays and the count in locals: a store to gone[] (unsigned char)
   * may alias *s, which would reload them every contact */
  const size_t *si = s->i, *sj = s->j, m = s->m;
  size_t nw = 0; /* closed wall contacts */
  for (size_t c = 0; c < m; c++) {
    size_t i = si[c], j = sj[c];
    if (j == GN_SNAPSHOT_NO_PARTICLE) {
      nw += !closed || closed[c];
      continue; /* particle_pair */
    }
    unsigned gi = gone[i], gj = gone[j];
    if ((gi | gj) == ALIVE) /* ALIVE is 0: both alive, most contacts */
      continue;
    if (closed && !closed[c])
      continue; /* particle_pair */
    sweep_pair(i, j, gi, gj, cm, count, gone);
  }
  size_t pending = sweep_next(gone, s->n);
  *walls = nw;
  return pending;
}

/* rattler_sweep on a stream's closed pair contacts, pr[2c] and pr[2c +
 * 1] (no wall, every one closed). */
static size_t
rattler_sweep_pairs(const uint32_t *pr, size_t m, size_t n, size_t cm,
                    size_t *count, unsigned char *gone)
{
  for (size_t c = 0; c < m; c++) {
    uint32_t i = pr[2 * c], j = pr[2 * c + 1];
    unsigned gi = gone[i], gj = gone[j];
    if ((gi | gj) == ALIVE)
      continue;
    sweep_pair(i, j, gi, gj, cm, count, gone);
  }
  return sweep_next(gone, n);
}

/* Iterative (or single-pass) rattler removal on the counts in w->count:
 * gone[p] 1 for the particles removed, count[p] of the others their
 * contacts with the others.  The removal is the fixed point (the k-core
 * of the contact graph, k = cmin: unique, whatever the order of removal):
 * first up to RATTLER_SWEEPS sweeps over the contacts, which touch no
 * memory but the counts and gone; a cascade deeper than that is finished
 * on a 32-bit CSR adjacency (8 bytes a contact, 8 a particle), from the
 * particles still pending: each sweep reads every contact's ends and
 * their states to find the few hundred contacts of the pending particles
 * (~9 sweeps a snapshot of the bench's packing: 18 instructions a contact
 * each), the adjacency is built in about two such passes.  Beyond 32 bits
 * (csr_fits) the sweeps go on to the end. */
static void
rattlers(const gn_snapshot *s, const uint32_t *pr, const unsigned char *closed,
         int cmin, int single_pass, int own, gn_state_work *w,
         unsigned char *gone, double *n4, double *m4)
{
  size_t n = s->n;
  size_t cm = (size_t)cmin;
  size_t *count = w->count;
  size_t pending = 0;
  int csr = csr_fits(n, s->m) && w->adj && w->mcap >= 2 * s->m + 1
            && w->gcap >= n + 1;
  /* the CSR offsets from the counts before the sweeps take any off: when
   * they are the closed contacts of s itself (`own`; a stream's count its
   * walls, which its graph does not keep) and s has no closed wall contact
   * (the sweep counts them), they are the pair contacts the CSR holds */
  uint32_t *start = csr ? w->start : NULL;
  if (start)
    start[0] = 0;
  for (size_t p = 0; p < n; p++) {
    gone[p] = count[p] < cm ? PENDING : ALIVE;
    pending += gone[p] == PENDING;
    if (start && own)
      start[p + 1] = start[p] + (uint32_t)count[p];
  }
  size_t sweeps = csr ? RATTLER_SWEEPS : SIZE_MAX, walls = SIZE_MAX;
  for (size_t k = 0; !single_pass && pending > 0 && k < sweeps; k++) {
    if (pr) { /* a stream's pairs: no wall */
      pending = rattler_sweep_pairs(pr, s->m, n, cm, count, gone);
      walls = 0;
    } else {
      pending = rattler_sweep(s, closed, cm, count, gone, &walls);
    }
  }
  if (!single_pass && pending > 0) {
    /* CSR adjacency of the pair contacts */
    uint32_t *adj = w->adj;
    const size_t *si = s->i, *sj = s->j, m = s->m;
    if (!own || walls != 0) { /* the offsets counted from the pairs */
      memset(start, 0, (n + 1) * sizeof *start);
      for (size_t c = 0; pr && c < m; c++) {
        start[pr[2 * c] + 1]++;
        start[pr[2 * c + 1] + 1]++;
      }
      for (size_t c = 0; !pr && c < m; c++) {
        if (!particle_pair(s, closed, c))
          continue;
        start[si[c] + 1]++;
        start[sj[c] + 1]++;
      }
      for (size_t p = 0; p < n; p++)
        start[p + 1] += start[p];
    }
    uint32_t *fill = w->queue; /* reused as the fill pointer, then queue */
    memcpy(fill, start, n * sizeof *fill);
    for (size_t c = 0; pr && c < m; c++) {
      uint32_t i = pr[2 * c], j = pr[2 * c + 1];
      adj[fill[i]++] = j;
      adj[fill[j]++] = i;
    }
    for (size_t c = 0; !pr && c < m; c++) {
      if (!particle_pair(s, closed, c))
        continue;
      size_t i = si[c], j = sj[c];
      adj[fill[i]++] = (uint32_t)j;
      adj[fill[j]++] = (uint32_t)i;
    }
    size_t head = 0, tail = 0;
    uint32_t *queue = w->queue;
    for (size_t p = 0; p < n; p++)
      if (gone[p] == PENDING)
        queue[tail++] = (uint32_t)p;
    while (head < tail) {
      size_t p = queue[head++];
      for (size_t k = start[p]; k < start[p + 1]; k++) {
        size_t q = adj[k];
        if (gone[q] != ALIVE)
          continue;
        count[q]--; /* its contact with the rattler p no longer counts */
        if (count[q] < cm) {
          gone[q] = PENDING;
          queue[tail++] = (uint32_t)q;
        }
      }
    }
  }
  for (size_t p = 0; p < n; p++)
    gone[p] = gone[p] != ALIVE;
  double a = 0, b = 0;
  for (size_t p = 0; p < n; p++)
    if (!gone[p]) {
      a += 1;
      b += (double)count[p];
    }
  *n4 = a;
  *m4 = b;
}

/* 1 when contact c is closed (no overlap field, or delta >= 0). */
static int
is_closed(const gn_snapshot *s, size_t c)
{
  return !(s->has & GN_SNAPSHOT_HAS_DELTA) || !(s->delta[c] < 0);
}

/* *closed = NULL when every contact is closed (no overlaps, or none
 * negative), else a malloc'ed mask closed[c] (free it). */
static int
closed_mask(const gn_snapshot *s, unsigned char **closed)
{
  *closed = NULL;
  if (!(s->has & GN_SNAPSHOT_HAS_DELTA))
    return GN_OK;
  size_t c = 0;
  while (c < s->m && is_closed(s, c))
    c++;
  if (c == s->m)
    return GN_OK;
  unsigned char *mask = malloc(s->m);
  if (!mask)
    return GN_ENOMEM;
  for (c = 0; c < s->m; c++)
    mask[c] = (unsigned char)is_closed(s, c);
  *closed = mask;
  return GN_OK;
}

static void
count_contacts(const gn_snapshot *s, gn_state_work *w)
{
  memset(w->count, 0, s->n * sizeof *w->count);
  for (size_t c = 0; c < s->m; c++) {
    if (!is_closed(s, c))
      continue;
    w->count[s->i[c]]++;
    if (s->j[c] != GN_SNAPSHOT_NO_PARTICLE)
      w->count[s->j[c]]++;
  }
}

int
gn_state_rattlers(const gn_snapshot *s, int cmin, int single_pass,
                  gn_state_work *w, unsigned char *gone, double *n4, double *m4,
                  gn_errctx *e)
{
  if (cmin < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "cmin must be at least 1");
  if (work_reserve(w, s->n, s->m, 1) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  count_contacts(s, w);
  unsigned char *closed;
  if (closed_mask(s, &closed) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  rattlers(s, NULL, closed, cmin, single_pass, 1, w, gone, n4, m4);
  free(closed);
  return GN_OK;
}

/* n = l/|l|: 1, or 0 when |l| = 0 (coincident centres). */
static int
unit(const double l[3], double n[3])
{
  double l2 = gn_dot3(l, l);
  if (!(l2 > 0))
    return 0;
  double inv = 1.0 / sqrt(l2);
  for (int k = 0; k < 3; k++)
    n[k] = l[k] * inv;
  return 1;
}

/* |f_t| of a contact (f, unit normal nv, f_n = f.nv; ft the dumped
 * tangential force or NULL): the one formula of both passes. */
static inline double
ft_mag(const double *f, const double nv[3], double fn, const double *ft)
{
  double ftv[3];
  if (ft) {
    memcpy(ftv, ft, sizeof ftv);
  } else {
    for (int a = 0; a < 3; a++)
      ftv[a] = f[a] - fn * nv[a];
  }
  return gni_norm3(ftv);
}

/* t += w a (x) b.  With w = 1 (no region) w a[r] is a[r] exactly: the
 * multiplication is skipped, the sums are the same to the bit.  Written out
 * (a loop kept t in memory and was most of the contact pass); each t[q]
 * gets the same product as the loop gave, (w a[r]) b[q], so the sums are
 * the same to the bit.  t must not overlap a or b. */
static inline void
outer_add(double t[9], const double *a, const double *b, double w)
{
  double a0 = a[0], a1 = a[1], a2 = a[2], b0 = b[0], b1 = b[1], b2 = b[2];
  if (w != 1.0) {
    a0 = w * a0;
    a1 = w * a1;
    a2 = w * a2;
  }
  t[0] += a0 * b0;
  t[1] += a0 * b1;
  t[2] += a0 * b2;
  t[3] += a1 * b0;
  t[4] += a1 * b1;
  t[5] += a1 * b2;
  t[6] += a2 * b0;
  t[7] += a2 * b1;
  t[8] += a2 * b2;
}

/* t += n (x) n (a fabric without weight): the same sums as outer_add(t,
 * n, n, 1) -- n[r] n[q] and n[q] n[r] are one product -- with 6 of its 9
 * multiplications. */
static inline void
outer_nn(double t[9], const double n[3])
{
  double x01 = n[0] * n[1], x02 = n[0] * n[2], x12 = n[1] * n[2];
  t[0] += n[0] * n[0];
  t[1] += x01;
  t[2] += x02;
  t[3] += x01;
  t[4] += n[1] * n[1];
  t[5] += x12;
  t[6] += x02;
  t[7] += x12;
  t[8] += n[2] * n[2];
}

static void
scale9(double t[9], double k)
{
  for (int q = 0; q < 9; q++)
    t[q] *= k;
}

static void
fill9(double t[9], double v)
{
  for (int q = 0; q < 9; q++)
    t[q] = v;
}

/* ---- gn_state_compute, one function per group of want bits ------------ */

static int
check_opts(const gn_state_opts *o, gn_errctx *e)
{
  if (o->cmin < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "cmin must be at least 1");
  if (!(o->slide_tol >= 0 && o->slide_tol < 1))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the sliding tolerance must be in [0, 1)");
  if (!(o->strong_tol >= 0 && o->strong_tol < 1))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the strong/weak tolerance must be in [0, 1)");
  if (!isnan(o->k) && !(o->k > 0 && isfinite(o->k)))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the stiffness k must be positive (or NaN)");
  if (o->strain_ref)
    for (int a = 0; a < 3; a++) {
      double L = o->strain_ref->hi[a] - o->strain_ref->lo[a];
      if (!(L > 0) || !isfinite(L))
        return gn_error_set(e, GN_EINVAL, NULL, 0,
                            "the strain's reference box has a length %g "
                            "that is not positive",
                            L);
    }
  if (!isnan(o->volume)
      && (o->region || !(o->volume > 0 && isfinite(o->volume))))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the volume must be positive and not given with a "
                        "region");
  if (o->region && !gn_region_weight_name(o->region_weight))
    return gn_error_set(e, GN_EINVAL, NULL, 0, "bad region weight");
  return GN_OK;
}

/* The want bits with what each brings in. */
static unsigned
closure(unsigned want)
{
  want &= GN_STATE_WANT_ALL;
  if (want & GN_STATE_WANT_SIGMA_DEC)
    want |= GN_STATE_WANT_STRESS;
  if (want & GN_STATE_WANT_FABRIC_DEC)
    want |= GN_STATE_WANT_FABRIC;
  if (want & GN_STATE_WANT_FABRIC_V_DEC)
    want |= GN_STATE_WANT_FABRIC_V;
  if (want & GN_STATE_WANT_SUBNET)
    want |= GN_STATE_WANT_CLASSES;
  if (want & GN_STATE_WANT_RATTLERS)
    want |= GN_STATE_WANT_COORD | GN_STATE_WANT_NU;
  if (want & GN_STATE_WANT_FABRIC_V)
    want |= GN_STATE_WANT_NU | GN_STATE_WANT_COORD;
  return want;
}

static const double vol_k = 4.0 * GN_PI / 3.0;

/* The weight of particle p in the region (1 without one). */
static inline double
pw(const double *w, size_t p)
{
  return w ? w[p] : 1.0;
}

/* GN_STATE_WANT_NU: <r> and nu. */
static void
particles(const gn_snapshot *s, const double *w, gn_state *st)
{
  double rs = 0, vs = 0;
  for (size_t p = 0; p < s->n; p++) {
    double r = s->r[p], q = pw(w, p);
    rs += q * r;
    vs += q * r * r * r;
  }
  st->rmean = st->nw > 0 ? rs / st->nw : NAN;
  st->nu = vol_k * vs / st->volume;
}

/* The weight of contact c with branch vector l in the region R (1 without
 * one): the fraction of l inside. */
static inline double
cw(const gn_snapshot *s, const gn_region *R, size_t c, const double l[3])
{
  return R ? gn_region_segment(R, s->x + 3 * s->i[c], l) : 1.0;
}

/* The sums of the one pass over the contacts. */
typedef struct {
  double sig[9], fab[9], fabv[9];
  double nfab, fnsum, nfn;
} contact_sums;

/* The second pass's inputs kept by a stream (gn_state_add), one record
 * of `stride` doubles a contact that the pass counts (closed, with a
 * branch, weight > 0) within the window of f_n buckets
 * (gn_state_stream_window; every one without), in the order read: with
 * the sub-networks f and l (n = l/|l| and f_n = f.n recomputed, the same
 * bits), and n too with the dump's normal; without them f_n; then the
 * weight with a region, |f_t| with mu.  Without a region or mu: 48 bytes
 * a contact with the sub-networks, 8 without. */
typedef struct {
  double **chunk;    /* REC_CHUNK records each, allocated as needed, kept */
  size_t *chunk_len; /* the doubles each holds */
  size_t nchunk, chunk_cap;
  size_t n, stride;
  int subnet, dump_normal, region, have_mu;
  /* the keys of f_n whose contacts are recorded (gn_state_stream_window):
   * all [0, FN_NONE) until the window is set, then the buckets within
   * `window` keys of the threshold's estimate; a bucket's records are
   * counted in its nrec (all kept: nrec = cnt) */
  unsigned klo, khi;
  int window, win_set;
  size_t sample; /* the contacts counted before the window is set */
} class_rec;

/* Records a chunk: a chunked list, not one array grown by doubling, so
 * that the peak is the records and a chunk, not twice them during a copy
 * (a fresh page costs its clearing, the largest kernel time here). */
#define REC_CHUNK ((size_t)131072)

static inline double *
rec_at(const class_rec *rec, size_t c)
{
  return rec->chunk[c / REC_CHUNK] + rec->stride * (c % REC_CHUNK);
}

/* ---- the classes without a second pass over the contacts ------------
 * Their threshold, <f_n> (up to strong_tol), is known only after the pass.
 * Instead of a second pass (a third of granum state's time on 10^6
 * contacts: the branch, normal and force of every contact again, issue
 * 15), the contacts the classes count are summed as they come in buckets
 * of f_n: the key of a bucket is the sign, the binary exponent and the
 * first FN_SUB_BITS bits of the mantissa of f_n (a monotone key: a larger
 * key, a larger or equal f_n), each bucket holding what class_add would add
 * for its contacts and their least and largest f_n.  Given the threshold
 * T, a bucket whose least f_n is above T is strong whole, one whose
 * largest is not is weak whole, and only the contacts of the buckets T
 * falls in (one, or two at a sign change of zero; a few percent of the
 * contacts) are added one by one, in the order read.  The bucket sums are
 * taken in the order of their keys; the classes are exact (each contact
 * is strong or weak as by its own test), the sums of the sub-networks
 * the same up to the order of the additions. */
#define FN_SUB_BITS 4
#define FN_SUB (1u << FN_SUB_BITS)
#define FN_TOP (1u << (16 - FN_SUB_BITS)) /* sign and exponent: 4096 */
#define FN_NONE 0xffffu /* a contact the classes do not count */

typedef struct {
  double s[9], f[9];  /* sums of w f (x) l and of w n (x) n (sub-networks) */
  double w, wsl, wst; /* sums of the weights: all, sliding, sticking */
  double lo, hi;      /* the least and the largest f_n */
  size_t cnt;         /* contacts */
  int odd;            /* a NaN f_n, or the threshold inside: added one by one */
  size_t nrec;        /* the records a stream kept of its contacts (fewer than
                         cnt: some were outside gn_state_stream_window's window) */
} fn_bucket;

typedef struct gni_state_fnb {
  int map[FN_TOP]; /* sign and exponent -> block of FN_SUB buckets, or -1 */
  fn_bucket *pool;
  size_t nblock, cap; /* blocks in use, allocated */
  /* gn_state_compute: each contact's key, or FN_NONE (a stream keeps
   * records instead, class_rec) */
  uint16_t *key;
  size_t keycap;
  int subnet, have_mu, use_key;
  double mu, thresh;
} gni_state_fnb;

static inline unsigned
fn_key(double fn)
{
  uint64_t u;
  memcpy(&u, &fn, sizeof u);
  u = (u >> 63) ? ~u : u | ((uint64_t)1 << 63);
  unsigned k = (unsigned)(u >> 48);
  return k == FN_NONE ? FN_NONE - 1 : k; /* FN_NONE: a NaN's key */
}

static fn_bucket *
fn_block_new(gni_state_fnb *fb, unsigned top)
{
  if (fb->nblock == fb->cap) {
    size_t cap = fb->cap ? 2 * fb->cap : 16;
    fn_bucket *p = realloc(fb->pool, cap * FN_SUB * sizeof *p);
    if (!p)
      return NULL;
    fb->pool = p;
    fb->cap = cap;
  }
  fn_bucket *b = fb->pool + fb->nblock * FN_SUB;
  memset(b, 0, FN_SUB * sizeof *b);
  for (unsigned q = 0; q < FN_SUB; q++) {
    b[q].lo = INFINITY;
    b[q].hi = -INFINITY;
  }
  fb->map[top] = (int)fb->nblock++;
  return b;
}

/* The bucket of key k (made when it is the first; NULL: out of memory). */
static inline fn_bucket *
fn_bucket_of(gni_state_fnb *fb, unsigned k)
{
  int b = fb->map[k >> FN_SUB_BITS];
  fn_bucket *blk = b >= 0 ? fb->pool + (size_t)b * FN_SUB
                          : fn_block_new(fb, k >> FN_SUB_BITS);
  return blk ? blk + (k & (FN_SUB - 1)) : NULL;
}

/* A counted contact into bucket b: what class_add adds, the same
 * products. */
static inline void
fn_add(const gni_state_fnb *fb, fn_bucket *b, double fn, double wc, double ftm,
       const double *f, const double *l, const double *nv)
{
  b->cnt++;
  b->w += wc;
  b->lo = fn < b->lo ? fn : b->lo;
  b->hi = fn > b->hi ? fn : b->hi;
  b->odd |= fn != fn;
  if (fb->subnet) {
    outer_add(b->s, f, l, wc);
    if (wc == 1.0)
      outer_nn(b->f, nv);
    else
      outer_add(b->f, nv, nv, wc);
  }
  if (!fb->have_mu)
    return;
  if (ftm >= fb->mu * fn * fb->thresh)
    b->wsl += wc;
  else
    b->wst += wc;
}

/* Room for the keys of m contacts, which contact_pass writes (a
 * snapshot's for gn_state_compute, a stream's block's). */
static int
fn_keys(gni_state_fnb *fb, size_t m)
{
  fb->use_key = 1;
  if (m <= fb->keycap)
    return GN_OK;
  void *k = fb->key;
  if (m > SIZE_MAX / sizeof *fb->key
      || gni_mem_grow(&k, 0, m * sizeof *fb->key) != GN_OK)
    return GN_ENOMEM;
  fb->key = k;
  fb->keycap = m;
  return GN_OK;
}

/* The buckets emptied for a snapshot of m contacts (keys kept for
 * gn_state_compute when use_key), with the options' mu and tolerance. */
static int
fn_reset(gn_state_work *w, const gn_state_opts *o, unsigned want, size_t m,
         int use_key)
{
  gni_state_fnb *fb = w->fnb;
  if (!fb) {
    fb = calloc(1, sizeof *fb);
    if (!fb)
      return GN_ENOMEM;
    w->fnb = fb;
  }
  memset(fb->map, 0xff, sizeof fb->map); /* -1 */
  fb->nblock = 0;
  fb->subnet = (want & GN_STATE_WANT_SUBNET) != 0;
  fb->have_mu = !isnan(o->mu);
  fb->mu = o->mu;
  fb->thresh = 1.0 - o->slide_tol;
  fb->use_key = 0;
  return use_key ? fn_keys(fb, m) : GN_OK;
}

static void
fn_free(void *fnb)
{
  gni_state_fnb *fb = fnb;
  if (!fb)
    return;
  free(fb->pool);
  free(fb->key);
  free(fb);
}

/* The one pass over the contacts: the counts (into w->count) for the
 * coordination groups, the sums of stress, fabrics and <f_n>, the
 * classes' buckets.  Returns 1 when it ran (0: nothing asked needs the
 * contacts; -1: out of memory). */
static int
contact_pass(const gn_snapshot *s, const gn_region *R, unsigned want,
             int dump_normal, gn_state_work *w, gn_state *st, contact_sums *cs)
{
  int has_ft = (s->has & GN_SNAPSHOT_HAS_FT) != 0;
  const double *pwt = R ? w->w : NULL;
  int need_counts
      = (want & (GN_STATE_WANT_COORD | GN_STATE_WANT_RATTLERS)) != 0;
  int need_geom = (want
                   & (GN_STATE_WANT_STRESS | GN_STATE_WANT_FABRIC
                      | GN_STATE_WANT_FABRIC_V | GN_STATE_WANT_CLASSES))
                  != 0;
  /* nothing asked that needs the contacts (e.g. nu alone): no pass */
  if (!need_counts && !need_geom)
    return 0;
  int has_delta = (s->has & GN_SNAPSHOT_HAS_DELTA) != 0;
  /* the per-contact scalars in locals (through st and cs, which the
   * count stores may alias, each was a store and a reload a contact) */
  size_t open = st->open, contacts = st->contacts, walls = st->walls;
  unsigned flags = st->flags;
  double nfab = cs->nfab, fnsum = cs->fnsum, nfn = cs->nfn;
  double sig[9], fab[9], fabv[9];
  memcpy(sig, cs->sig, sizeof sig);
  memcpy(fab, cs->fab, sizeof fab);
  memcpy(fabv, cs->fabv, sizeof fabv);
  /* the classes' buckets, and each contact's key (gn_state_compute) */
  gni_state_fnb *fb = (want & GN_STATE_WANT_CLASSES) ? w->fnb : NULL;
  uint16_t *key = fb && fb->use_key ? fb->key : NULL;
  double lim[3];
  const double *near = near_limits(&s->box, lim) ? lim : NULL;
  size_t c = 0;
  /* the plain case, every sum asked (granum state's default columns): no
   * region, overlaps, dumped normals, branches or contact points, a
   * box without tilt; the loop below with its tests decided
   * once, the same operations in the same order (the same bits).  It
   * stops at the first wall contact, which the loop below takes on. */
  const unsigned all = GN_STATE_WANT_STRESS | GN_STATE_WANT_FABRIC
                       | GN_STATE_WANT_FABRIC_V | GN_STATE_WANT_CLASSES;
  if (!R && !has_delta && !dump_normal && near && need_counts
      && (want & all) == all
      && !(s->has & (GN_SNAPSHOT_HAS_BRANCH | GN_SNAPSHOT_HAS_CPOINT))) {
    /* in pairs (v9): the products of f (x) l and n (x) n made once for
     * both their sums (sig and the bucket's, fab and the bucket's) */
    const size_t *si = s->i, *sj = s->j;
    const double *x = s->x, *r = s->r, *sf = s->f;
    size_t *count = w->count;
    const v2 lxy = v2_load(lim);
    const double lz = lim[2];
    int have_mu = fb->have_mu, subnet = fb->subnet;
    v9 vsig = v9_load(sig), vfab = v9_load(fab), vfabv = v9_load(fabv);
    for (; c < s->m; c++) {
      size_t i = si[c], j = sj[c];
      if (j == GN_SNAPSHOT_NO_PARTICLE)
        break;
      if (key)
        key[c] = FN_NONE;
      count[i]++;
      count[j]++;
      const double *a = x + 3 * i, *b = x + 3 * j;
      v2 l01 = v2_sub(v2_load(a), v2_load(b));
      v2 l2v = v2_sub1(v2_load1(a + 2), v2_load1(b + 2));
      double l2 = v2_lo(l2v);
      if (!(v2_near(l01, lxy) && l2 != 0 && 2 * fabs(l2) <= lz)) {
        double l[3];
        gni_box_min_image(&s->box, a, b, l);
        l01 = v2_load(l);
        l2v = v2_load1(l + 2);
        l2 = l[2];
      }
      double l0 = v2_lo(l01), l1 = v2_hi(l01);
      contacts++;
      const double *f = sf + 3 * c;
      v2 f01 = v2_load(f), f2 = v2_load1(f + 2);
      v9 fl = v9_outer(f01, f2, l01, l2v);
      vsig = v9_add(vsig, fl);
      double ll = l0 * l0 + l1 * l1 + l2 * l2; /* unit(), inline */
      if (!(ll > 0)) {
        flags |= GN_STATE_FLAG_ZERO_BRANCH;
        continue;
      }
      double inv = 1.0 / sqrt(ll);
      v2 vinv = v2_set1(inv);
      v2 n01 = v2_mul(l01, vinv), n2 = v2_mul1(l2v, vinv);
      v9 nn = v9_outer(n01, n2, n01, n2);
      vfab = v9_add(vfab, nn);
      nfab += 1.0;
      double ri = r[i], rj = r[j];
      v2 rw = v2_set1(ri * ri * ri + rj * rj * rj);
      vfabv
          = v9_add(vfabv, v9_outer(v2_mul(rw, n01), v2_mul1(n2, rw), n01, n2));
      v2 fn01 = v2_mul(f01, n01);
      double fn = v2_lo(fn01) + v2_hi(fn01) + v2_lo(v2_mul1(f2, n2));
      fnsum += fn;
      nfn += 1.0;
      double ftm = 0;
      if (have_mu) {
        double nv[3];
        v2_store(nv, n01);
        v2_store1(nv + 2, n2);
        ftm = ft_mag(f, nv, fn, has_ft ? s->ft + 3 * c : NULL);
      }
      unsigned k = fn_key(fn);
      fn_bucket *bk = fn_bucket_of(fb, k);
      if (!bk)
        return -1;
      if (key)
        key[c] = (uint16_t)k;
      /* fn_add(fb, bk, fn, 1.0, ftm, f, l, nv) */
      bk->cnt++;
      bk->w += 1.0;
      bk->lo = fn < bk->lo ? fn : bk->lo;
      bk->hi = fn > bk->hi ? fn : bk->hi;
      bk->odd |= fn != fn;
      if (subnet) {
        v9_add_to(bk->s, fl);
        v9_add_to(bk->f, nn);
      }
      if (have_mu) {
        if (ftm >= fb->mu * fn * fb->thresh)
          bk->wsl += 1.0;
        else
          bk->wst += 1.0;
      }
    }
    v9_store(sig, vsig);
    v9_store(fab, vfab);
    v9_store(fabv, vfabv);
  }
  for (; c < s->m; c++) {
    if (key)
      key[c] = FN_NONE;
    if (has_delta && s->delta[c] < 0) {
      open++;
      continue;
    }
    size_t i = s->i[c], j = s->j[c];
    if (need_counts) {
      w->count[i]++;
      if (j != GN_SNAPSHOT_NO_PARTICLE)
        w->count[j]++;
    }
    /* the branch only where it is used: --only C and the rattler test
       need the contact graph alone, not a minimum image per contact */
    double l[3], wc = 1.0;
    int geom = (need_geom || R) ? branch_near(s, c, near, l) : 0;
    if (R) /* a contact without geometry weighs as its particle */
      wc = geom ? cw(s, R, c, l) : (pwt[i] > 0);
    if (wc > 0) {
      contacts++;
      if (j == GN_SNAPSHOT_NO_PARTICLE)
        walls++;
    }
    if (!need_geom)
      continue;
    if (!geom) {
      flags |= GN_STATE_FLAG_WALL_NOGEOM;
      continue;
    }
    const double *f = s->f + 3 * c;
    if (want & GN_STATE_WANT_STRESS)
      outer_add(sig, f, l, wc);
    if (!(want
          & (GN_STATE_WANT_FABRIC | GN_STATE_WANT_FABRIC_V
             | GN_STATE_WANT_CLASSES)))
      continue;
    double nv[3];
    if (!unit(l, nv)) {
      flags |= GN_STATE_FLAG_ZERO_BRANCH;
      continue;
    }
    if (dump_normal)
      memcpy(nv, s->normal + 3 * c, sizeof nv);
    if (want & GN_STATE_WANT_FABRIC) {
      if (wc == 1.0)
        outer_nn(fab, nv);
      else
        outer_add(fab, nv, nv, wc);
      nfab += wc;
    }
    if (want & GN_STATE_WANT_FABRIC_V) {
      double ri = s->r[i];
      double rj = j == GN_SNAPSHOT_NO_PARTICLE ? 0.0 : s->r[j];
      double wj = j == GN_SNAPSHOT_NO_PARTICLE ? 0.0 : pw(pwt, j);
      outer_add(fabv, nv, nv, pw(pwt, i) * ri * ri * ri + wj * rj * rj * rj);
    }
    if (want & GN_STATE_WANT_CLASSES) {
      double fn = gn_dot3(f, nv);
      fnsum += wc * fn;
      nfn += wc;
      double ftm = 0;
      if (wc > 0 && fb->have_mu)
        ftm = ft_mag(f, nv, fn, has_ft ? s->ft + 3 * c : NULL);
      if (wc > 0) {
        unsigned k = fn_key(fn);
        fn_bucket *b = fn_bucket_of(fb, k);
        if (!b)
          return -1;
        if (key)
          key[c] = (uint16_t)k;
        fn_add(fb, b, fn, wc, ftm, f, l, nv);
      }
    }
  }
  st->open = open;
  st->contacts = contacts;
  st->walls = walls;
  st->flags = flags;
  cs->nfab = nfab;
  cs->fnsum = fnsum;
  cs->nfn = nfn;
  memcpy(cs->sig, sig, sizeof sig);
  memcpy(cs->fab, fab, sizeof fab);
  memcpy(cs->fabv, fabv, sizeof fabv);
  return 1;
}

/* GN_STATE_WANT_COORD: M and C from the counts. */
static void
coordination(const gn_snapshot *s, const double *pwt, const gn_state_work *w,
             gn_state *st)
{
  double M = 0;
  for (size_t p = 0; p < s->n; p++)
    M += pw(pwt, p) * (double)w->count[p];
  st->M = M;
  st->C = st->nw > 0 ? M / st->nw : NAN;
}

/* GN_STATE_WANT_RATTLERS: N4, M4, C*, phi_r, nu*. */
static int
rattler_group(const gn_snapshot *s, const gn_snapshot *graph,
              const uint32_t *pr, const double *pwt, const gn_state_opts *o,
              gn_state_work *w, gn_state *st, gn_errctx *e)
{
  size_t n = s->n;
  unsigned char *closed = NULL;
  if (!pr && closed_mask(graph, &closed) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  rattlers(graph, pr, closed, o->cmin, o->single_pass, graph == s, w, w->gone,
           &st->N4, &st->M4);
  free(closed);
  if (pwt) { /* the same over the particles weighted in the region */
    double a = 0, b = 0;
    for (size_t p = 0; p < n; p++)
      if (!w->gone[p]) {
        a += pwt[p];
        b += pwt[p] * (double)w->count[p];
      }
    st->N4 = a;
    st->M4 = b;
  }
  st->phi_r = st->nw > 0 ? (st->nw - st->N4) / st->nw : NAN;
  if (st->N4 > 0) {
    st->Cstar = st->M4 / st->N4;
  } else {
    st->Cstar = NAN;
    st->flags |= GN_STATE_FLAG_NO_RATTLER_FREE;
  }
  double vs = 0;
  for (size_t p = 0; p < n; p++)
    if (!w->gone[p])
      vs += pw(pwt, p) * s->r[p] * s->r[p] * s->r[p];
  st->nustar = vol_k * vs / st->volume;
  return GN_OK;
}

/* GN_STATE_WANT_STRESS: contact + kinetic stress of Eq. 12 with the sign
 * sgn, and p* = 2<r>p/k when <r> and k are there. */
static void
stress(const gn_snapshot *s, const double *pwt, const gn_state_opts *o,
       unsigned want, const double sig[9], const double ext[9], double sgn,
       gn_state *st)
{
  double kin[9] = { 0 }, V = st->volume;
  if ((s->has & GN_SNAPSHOT_HAS_V) && (s->has & GN_SNAPSHOT_HAS_MASS)) {
    for (size_t p = 0; p < s->n; p++)
      outer_add(kin, s->v + 3 * p, s->v + 3 * p, s->mass[p] * pw(pwt, p));
  } else {
    st->flags |= GN_STATE_FLAG_NO_KINETIC;
  }
  for (int q = 0; q < 9; q++) {
    st->sigma_kin[q] = gni_overflowed(sgn * kin[q] / V);
    st->sigma_ext[q] = gni_overflowed(sgn * ext[q] / V);
    st->sigma[q] = gni_overflowed(sgn * (sig[q] + kin[q] + ext[q]) / V);
  }
  double p = (st->sigma[0] + st->sigma[4] + st->sigma[8]) / 3.0;
  st->pnd = (want & GN_STATE_WANT_NU) && !isnan(o->k)
                ? 2.0 * st->rmean * p / o->k
                : NAN;
}

/* GN_STATE_WANT_FABRIC (Eq. 16) and GN_STATE_WANT_FABRIC_V (Eq. 15). */
static void
fabrics(unsigned want, const contact_sums *cs, gn_state *st)
{
  if (want & GN_STATE_WANT_FABRIC) {
    memcpy(st->fabric, cs->fab, sizeof cs->fab);
    if (cs->nfab > 0)
      scale9(st->fabric, 1.0 / cs->nfab);
    else
      fill9(st->fabric, NAN);
  }
  if (want & GN_STATE_WANT_FABRIC_V) {
    memcpy(st->fabric_v, cs->fabv, sizeof cs->fabv);
    scale9(st->fabric_v, vol_k / st->volume);
    for (int q = 0; q < 9; q++)
      st->fabric_v[q] = gni_overflowed(st->fabric_v[q]);
    st->Fv = st->fabric_v[0] + st->fabric_v[4] + st->fabric_v[8];
    st->g3 = st->nu * st->C > 0 ? st->Fv / (st->nu * st->C) : NAN;
  }
}

/* The counts of the second pass: a struct of its own, whose address the
 * passes do not let escape, so that the compiler keeps them in registers
 * (in one struct with the tensors, selected by pointer, each was a store
 * and a reload a contact: a third of the pass's time, issue 15). */
typedef struct {
  double ns, nw, nsl, nst, wsl, wst, ssl, sst;
} class_counts;

/* The counts and sums of the second pass. */
typedef struct {
  double ss[9], sw[9], fs[9], fw[9]; /* stress and fabric, strong/weak */
  class_counts c;
} class_sums;

/* The thresholds of the second pass, given <f_n>: strong when f_n >
 * <f_n> beyond rounding (imole Eq. 23); a contact whose f_n equals the
 * mean up to strong_tol |<f_n>| is weak, so that equal forces (a lattice)
 * are not split by the last bits of f.n; sliding when |f_t| >= mu f_n (1 -
 * slide_tol). */
typedef struct {
  double strong_above, mu, thresh;
  int have_mu, subnet;
} class_rule;

static class_rule
class_rule_of(const gn_state_opts *o, unsigned want, double mean)
{
  class_rule cr;
  cr.strong_above = mean + o->strong_tol * fabs(mean);
  cr.mu = o->mu;
  cr.thresh = 1.0 - o->slide_tol;
  cr.have_mu = !isnan(o->mu);
  cr.subnet = (want & GN_STATE_WANT_SUBNET) != 0;
  return cr;
}

/* One contact of the second pass: f_n, weight wc > 0, |f_t| (read only
 * with mu); f, l, nv only for the sub-networks. */
static inline void
class_add(const class_rule *cr, class_counts *n, class_sums *k, double fn,
          double wc, double ftm, const double *f, const double *l,
          const double *nv)
{
  int strong = fn > cr->strong_above;
  if (strong)
    n->ns += wc;
  else
    n->nw += wc;
  if (cr->subnet) {
    outer_add(strong ? k->ss : k->sw, f, l, wc);
    if (wc == 1.0)
      outer_nn(strong ? k->fs : k->fw, nv);
    else
      outer_add(strong ? k->fs : k->fw, nv, nv, wc);
  }
  if (!cr->have_mu)
    return;
  if (ftm >= cr->mu * fn * cr->thresh) { /* sliding */
    n->nsl += wc;
    if (strong)
      n->ssl += wc;
    else
      n->wsl += wc;
  } else {
    n->nst += wc;
    if (strong)
      n->sst += wc;
    else
      n->wst += wc;
  }
}

/* 1 when contact key k (FN_NONE: not counted) is in a bucket whose
 * contacts are added one by one. */
static inline int
fn_odd(const gni_state_fnb *fb, unsigned k)
{
  if (k == FN_NONE)
    return 0;
  int b = fb->map[k >> FN_SUB_BITS];
  return fb->pool[(size_t)b * FN_SUB + (k & (FN_SUB - 1))].odd;
}

/* The bucket sums into the classes, given the threshold: each bucket that
 * is strong or weak whole (in the order of the keys); the others marked
 * odd.  1 when some are. */
static int
fn_sums(gni_state_fnb *fb, const class_rule *cr, class_counts *n, class_sums *k)
{
  int odd = 0;
  double T = cr->strong_above;
  for (unsigned top = 0; top < FN_TOP; top++) {
    if (fb->map[top] < 0)
      continue;
    fn_bucket *blk = fb->pool + (size_t)fb->map[top] * FN_SUB;
    for (unsigned q = 0; q < FN_SUB; q++) {
      fn_bucket *b = blk + q;
      if (b->cnt == 0)
        continue;
      int strong = b->lo > T;
      if (b->odd || !(strong || !(b->hi > T))) {
        b->odd = 1;
        odd = 1;
        continue;
      }
      if (strong)
        n->ns += b->w;
      else
        n->nw += b->w;
      if (cr->subnet) {
        double *ts = strong ? k->ss : k->sw, *tf = strong ? k->fs : k->fw;
        for (int r = 0; r < 9; r++) {
          ts[r] += b->s[r];
          tf[r] += b->f[r];
        }
      }
      if (!cr->have_mu)
        continue;
      n->nsl += b->wsl;
      n->nst += b->wst;
      if (strong) {
        n->ssl += b->wsl;
        n->sst += b->wst;
      } else {
        n->wsl += b->wsl;
        n->wst += b->wst;
      }
    }
  }
  return odd;
}

/* The second pass over the contacts of the odd buckets, given <f_n>. */
static void
class_pass(const gn_snapshot *s, const gn_region *R, const gn_state_opts *o,
           const gni_state_fnb *fb, const class_rule *cr, class_sums *k)
{
  class_counts n = k->c; /* in registers: see class_counts */
  int has_ft = (s->has & GN_SNAPSHOT_HAS_FT) != 0;
  int has_delta = (s->has & GN_SNAPSHOT_HAS_DELTA) != 0;
  const uint16_t *key = fb->key;
#ifdef GNI_STATE_SSE2
  /* the key of the odd bucket when there is one (the threshold's; with
   * finite forces f_n is never NaN): the keys are scanned 8 at a time
   * against it, the groups without it skipped; with more, one by one */
  unsigned odd = FN_NONE, nodd = 0;
  for (unsigned top = 0; top < FN_TOP && nodd < 2; top++) {
    if (fb->map[top] < 0)
      continue;
    const fn_bucket *blk = fb->pool + (size_t)fb->map[top] * FN_SUB;
    for (unsigned q = 0; q < FN_SUB; q++)
      if (blk[q].odd && nodd++ == 0)
        odd = (top << FN_SUB_BITS) | q;
  }
  const __m128i k0 = _mm_set1_epi16((short)odd);
#endif
  for (size_t c = 0; c < s->m; c++) {
#ifdef GNI_STATE_SSE2
    if (nodd == 1 && c % 8 == 0) {
      while (c + 8 <= s->m
             && !_mm_movemask_epi8(_mm_cmpeq_epi16(
                 _mm_loadu_si128((const __m128i *)(key + c)), k0)))
        c += 8;
      if (c >= s->m)
        break;
    }
#endif
    if (!fn_odd(fb, key[c]))
      continue;
    if (has_delta && s->delta[c] < 0)
      continue;
    double l[3], nv[3];
    if (!branch_of(s, c, l) || !unit(l, nv))
      continue;
    double wc = cw(s, R, c, l);
    if (!(wc > 0))
      continue;
    if (o->normal == GN_STATE_NORMAL_DUMP && (s->has & GN_SNAPSHOT_HAS_NORMAL))
      memcpy(nv, s->normal + 3 * c, sizeof nv);
    const double *f = s->f + 3 * c;
    double fn = gn_dot3(f, nv);
    double ftm
        = cr->have_mu ? ft_mag(f, nv, fn, has_ft ? s->ft + 3 * c : NULL) : 0;
    class_add(cr, &n, k, fn, wc, ftm, f, l, nv);
  }
  k->c = n;
}

/* A fabric of one sub-network: the sum normalised by its count. */
static void
subnet_fabric(double out[9], const double sum[9], double count)
{
  memcpy(out, sum, 9 * sizeof *out);
  if (count > 0)
    scale9(out, 1.0 / count);
  else
    fill9(out, NAN);
}

/* 1 when a bucket added one by one lacks records of some of its contacts
 * (a stream's window missed the threshold). */
static int
fn_odd_norec(const gni_state_fnb *fb)
{
  for (size_t b = 0; b < fb->nblock * FN_SUB; b++)
    if (fb->pool[b].odd && fb->pool[b].nrec != fb->pool[b].cnt)
      return 1;
  return 0;
}

/* GN_STATE_WANT_CLASSES and GN_STATE_WANT_SUBNET (they need <f_n>).
 * GN_ELOSS when a stream kept too few records (its window). */
static int
classes(const gn_snapshot *s, const gn_region *R, const gn_state_opts *o,
        unsigned want, gn_state_work *w, const contact_sums *cs,
        const class_rec *rec, double sgn, gn_state *st)
{
  int have_mu = !isnan(o->mu);
  if (!have_mu)
    st->flags |= GN_STATE_FLAG_NO_MU;
  st->n_sliding = st->n_sticking = NAN;
  st->n_wsl = st->n_wst = st->n_ssl = st->n_sst = NAN;
  if (cs->nfn == 0) {
    st->fn_mean = NAN;
    if (want & GN_STATE_WANT_SUBNET) {
      fill9(st->fabric_strong, NAN);
      fill9(st->fabric_weak, NAN);
    }
    return GN_OK;
  }
  st->fn_mean = cs->fnsum / cs->nfn;
  class_sums k;
  memset(&k, 0, sizeof k);
  class_rule cr = class_rule_of(o, want, st->fn_mean);
  gni_state_fnb *fb = w->fnb;
  class_counts nb0 = k.c;
  int odd = fn_sums(fb, &cr, &nb0, &k);
  k.c = nb0;
  if (!odd) {
    /* every bucket strong or weak whole */
  } else if (rec) { /* streamed: the records of the contacts, in order */
    if (fn_odd_norec(fb))
      return GN_ELOSS;
    class_counts n = k.c;
    for (size_t c = 0; c < rec->n; c++) {
      const double *d = rec_at(rec, c), *f = NULL, *l = NULL;
      double nb[3], fn;
      const double *nv = nb;
      if (rec->subnet) {
        f = d;
        l = d + 3;
        d += 6;
        if (rec->dump_normal) {
          nv = d;
          d += 3;
        } else {
          unit(l, nb); /* |l| > 0: it was counted */
        }
        fn = gn_dot3(f, nv);
      } else {
        fn = *d++;
      }
      if (!fn_odd(fb, fn_key(fn)))
        continue;
      double wc = rec->region ? *d++ : 1.0;
      double ftm = rec->have_mu ? *d : 0;
      class_add(&cr, &n, &k, fn, wc, ftm, f, l, nv);
    }
    k.c = n;
  } else {
    class_pass(s, R, o, fb, &cr, &k);
  }
  st->n_strong = k.c.ns;
  st->n_weak = k.c.nw;
  if (have_mu) {
    st->n_sliding = k.c.nsl;
    st->n_sticking = k.c.nst;
    st->n_wsl = k.c.wsl;
    st->n_wst = k.c.wst;
    st->n_ssl = k.c.ssl;
    st->n_sst = k.c.sst;
  }
  if (want & GN_STATE_WANT_SUBNET) {
    for (int q = 0; q < 9; q++) {
      st->sigma_strong[q] = gni_overflowed(sgn * k.ss[q] / st->volume);
      st->sigma_weak[q] = gni_overflowed(sgn * k.sw[q] / st->volume);
    }
    subnet_fabric(st->fabric_strong, k.fs, k.c.ns);
    subnet_fabric(st->fabric_weak, k.fw, k.c.nw);
  }
  return GN_OK;
}

/* The decomposition of the symmetric part of t (gn_tensor_decompose
 * leaves it all NaN, flags 0, when it fails); `degen` into st->flags when
 * two eigenvalues are equal. */
static void
decompose(const double t9[9], const gn_tensor_opts *o, unsigned degen,
          gn_tensor_decomp *d, gn_state *st)
{
  double t6[6];
  gn_tensor_sym_from9(t9, t6);
  if (gn_tensor_decompose(t6, o, d) == GN_OK
      && (d->flags & (GN_TENSOR_FLAG_DEGEN12 | GN_TENSOR_FLAG_DEGEN23)))
    st->flags |= degen;
}

/* The boundary stress sum of the residual forces (gn_state.h, "External
 * forces") into ext (not divided by V). */
static int
external(const gn_snapshot *s, const gn_region *R, const gn_state_opts *o,
         gn_state_work *w, double ext[9], gn_state *st, gn_errctx *e)
{
  if (!(s->has & GN_SNAPSHOT_HAS_FORCE)) {
    st->flags |= GN_STATE_FLAG_NO_FORCE;
    return GN_OK;
  }
  if (3 * s->n > w->rescap) {
    double *q = realloc(w->res, 3 * s->n * sizeof *q);
    if (!q)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    w->res = q;
    w->rescap = 3 * s->n;
  }
  double *res = w->res;
  int rc = gn_snapshot_residual(s, o->gravity, res, e);
  if (rc != GN_OK)
    return rc;
  for (size_t p = 0; p < s->n; p++) {
    const double *r = res + 3 * p;
    double m = sqrt(gn_dot3(r, r));
    if (!(m > 0))
      continue;
    double b[3];
    for (int a = 0; a < 3; a++)
      b[a] = s->r[p] * r[a] / m;
    double wt = R ? gn_region_segment(R, s->x + 3 * p, b) : 1.0;
    outer_add(ext, r, b, wt);
  }
  return GN_OK;
}

/* The particle weights w->w[p] in the resolved region R and their sum. */
static int
region_weights(const gn_snapshot *s, const gn_region *R, gn_region_weight how,
               gn_state_work *w, gn_state *st)
{
  if (s->n > w->wcap) {
    double *q = realloc(w->w, s->n * sizeof *q);
    if (!q)
      return GN_ENOMEM;
    w->w = q;
    w->wcap = s->n;
  }
  double sum = 0;
  for (size_t p = 0; p < s->n; p++) {
    const double *x = s->x + 3 * p;
    double q;
    if (how == GN_REGION_WEIGHT_CENTRE) {
      q = gn_region_contains(R, x);
    } else {
      double a = s->r[p];
      q = gn_region_sphere_volume(R, x, a) / (vol_k * a * a * a);
      q = q > 1 ? 1 : q < 0 ? 0 : q;
    }
    w->w[p] = q;
    sum += q;
  }
  st->nw = sum;
  if (!(sum > 0))
    st->flags |= GN_STATE_FLAG_REGION_EMPTY;
  return GN_OK;
}

/* The part of gn_state_compute before the contacts: the options checked,
 * st set up, the region resolved into *reg (*R = reg, or NULL), the
 * particles' sums; m contacts to make room for in the workspace. */
static int
setup(const gn_snapshot *s, const gn_state_opts *o, size_t m, gn_state_work *w,
      gn_state *st, gn_region *reg, gn_region **R, gn_errctx *e)
{
  int rc = check_opts(o, e);
  if (rc != GN_OK)
    return rc;
  unsigned want = closure(o->want);

  memset(st, 0, sizeof *st);
  st->step = s->step;
  st->time = (s->has & GN_SNAPSHOT_HAS_TIME) ? s->time : NAN;
  st->n = s->n;
  st->done = want;
  st->pnd = NAN;
  st->box = s->box;
  double V = gn_box_volume(&s->box);
  st->volume = V;
  *R = NULL;
  if (!(V > 0) || !isfinite(V))
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "snapshot %ld: the box volume %g is not positive",
                        s->step, V);
  if (s->n == 0)
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "empty snapshot (step %ld): no particles", s->step);
  if ((want & (GN_STATE_WANT_COORD | GN_STATE_WANT_RATTLERS))
      && work_reserve(w, s->n, m, (want & GN_STATE_WANT_RATTLERS) != 0)
             != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  st->nw = (double)s->n;
  if (o->region) {
    *R = reg;
    if ((rc = gn_region_resolve(o->region, &s->box, reg, e)) != GN_OK)
      return rc;
    st->volume = gn_region_volume(reg);
    if ((rc = region_weights(s, reg, o->region_weight, w, st)) != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "out of memory");
  } else if (!isnan(o->volume)) {
    st->volume = o->volume;
  } else if (!(s->box.periodic[0] && s->box.periodic[1]
               && s->box.periodic[2])) {
    st->flags |= GN_STATE_FLAG_NONPERIODIC;
  }
  const double *pwt = *R ? w->w : NULL;
  if (want & GN_STATE_WANT_NU)
    particles(s, pwt, st);
  if (want & (GN_STATE_WANT_COORD | GN_STATE_WANT_RATTLERS))
    memset(w->count, 0, s->n * sizeof *w->count);
  /* the contacts' keys for gn_state_compute's m > 0 (a stream, m = 0,
   * keeps records) */
  if ((want & GN_STATE_WANT_CLASSES) && fn_reset(w, o, want, m, m > 0) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  return GN_OK;
}

/* The part after the contact pass (cs, st->contacts ... from it; `ran`
 * whether it ran, m the snapshot's contacts); the rattler test on the
 * contacts of `graph` (s itself, or the closed pairs a stream kept). */
static int
finish(const gn_snapshot *s, const gn_snapshot *graph, const uint32_t *pr,
       const gn_state_opts *o, const gn_region *R, int ran, size_t m,
       gn_state_work *w, const contact_sums *cs, const class_rec *rec,
       gn_state *st, gn_errctx *e)
{
  unsigned want = closure(o->want);
  const double *pwt = R ? w->w : NULL;
  int rc;
  /* without a pass, "no contacts" is known only when there are none */
  if ((ran || m == 0) && st->contacts == 0)
    st->flags |= GN_STATE_FLAG_NO_CONTACTS;
  double sgn = o->tension_positive ? -1.0 : 1.0;
  if (want & GN_STATE_WANT_COORD)
    coordination(s, pwt, w, st);
  if ((want & GN_STATE_WANT_RATTLERS)
      && (rc = rattler_group(s, graph, pr, pwt, o, w, st, e)) != GN_OK)
    return rc;
  double ext[9] = { 0 };
  st->ext = o->external != 0;
  if ((want & GN_STATE_WANT_STRESS) && o->external
      && (rc = external(s, R, o, w, ext, st, e)) != GN_OK)
    return rc;
  if (want & GN_STATE_WANT_STRESS)
    stress(s, pwt, o, want, cs->sig, ext, sgn, st);
  fabrics(want, cs, st);
  if ((want & GN_STATE_WANT_CLASSES)
      && classes(s, R, o, want, w, cs, rec, sgn, st) != GN_OK)
    return gn_error_set(e, GN_ELOSS, NULL, 0,
                        "snapshot %ld: the threshold <f_n> = %g fell outside "
                        "the streamed window of kept contacts (compute the "
                        "snapshot whole)",
                        s->step, st->fn_mean);
  if (want & GN_STATE_WANT_SIGMA_DEC)
    decompose(st->sigma, &o->tensor, GN_STATE_FLAG_SIGMA_DEGEN, &st->sigma_dec,
              st);
  if (want & GN_STATE_WANT_FABRIC_DEC)
    decompose(st->fabric, &o->tensor, GN_STATE_FLAG_FABRIC_DEGEN,
              &st->fabric_dec, st);
  if (want & GN_STATE_WANT_FABRIC_V_DEC)
    decompose(st->fabric_v, &o->tensor, 0, &st->fabric_v_dec, st);
  if (want & GN_STATE_WANT_STRAIN)
    gn_state_strain(st, o->strain_ref, &o->tensor); /* NaN without a ref */
  if (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD)     /* unknown, not none */
    st->flags = (st->flags
                 & ~(unsigned)(GN_STATE_FLAG_NO_CONTACTS
                               | GN_STATE_FLAG_NO_RATTLER_FREE))
                | GN_STATE_FLAG_CONTACTS_UNREAD;
  return GN_OK;
}

int
gn_state_compute(const gn_snapshot *s, const gn_state_opts *oin,
                 gn_state_work *w, gn_state *st, gn_errctx *e)
{
  gn_state_opts def;
  if (!oin) {
    gn_state_opts_init(&def);
    oin = &def;
  }
  const gn_state_opts *o = oin;
  gn_region reg, *R;
  int rc = setup(s, o, s->m, w, st, &reg, &R, e);
  if (rc != GN_OK)
    return rc;
  contact_sums cs;
  memset(&cs, 0, sizeof cs);
  int dump_normal
      = o->normal == GN_STATE_NORMAL_DUMP && (s->has & GN_SNAPSHOT_HAS_NORMAL);
  int ran = contact_pass(s, R, closure(o->want), dump_normal, w, st, &cs);
  if (ran < 0)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  return finish(s, s, NULL, o, R, ran, s->m, w, &cs, NULL, st, e);
}

/* ---- the state of a snapshot whose contacts come in blocks ------------ */

struct gn_state_stream {
  gn_state_opts o;
  gn_region reg, *R;
  gn_state_work w;
  contact_sums cs;
  gn_state st;
  int ran, dump_normal, begun;
  size_t m; /* contacts added */
  /* the closed pair contacts, for the rattler test: graph.n, .m and the
   * two particle indices of each in pr (8 bytes a contact, only with the
   * rattlers asked; fewer than 2^32 particles: csr_fits) */
  gn_snapshot graph;
  uint32_t *pr;
  size_t pr_cap; /* pairs */
  /* the classes' second pass (8 to 88 bytes a record) */
  class_rec rec;
};

/* Room for n records: chunks allocated (or grown for a longer record)
 * as needed, kept across snapshots. */
static int
rec_reserve(class_rec *rec, size_t n)
{
  size_t need = n / REC_CHUNK + 1, len = REC_CHUNK * rec->stride;
  if (need > rec->chunk_cap) {
    size_t cap = 2 * need;
    double **c = realloc(rec->chunk, cap * sizeof *c);
    if (!c)
      return GN_ENOMEM;
    rec->chunk = c;
    size_t *cl = realloc(rec->chunk_len, cap * sizeof *cl);
    if (!cl)
      return GN_ENOMEM;
    rec->chunk_len = cl;
    rec->chunk_cap = cap;
  }
  for (size_t k = 0; k < need; k++) {
    if (k < rec->nchunk && rec->chunk_len[k] >= len)
      continue;
    if (k < rec->nchunk) { /* a longer record than it was made for */
      free(rec->chunk[k]);
      rec->chunk[k] = NULL;
    } else {
      rec->chunk[k] = NULL;
      rec->nchunk = k + 1;
    }
    rec->chunk_len[k] = 0;
    void *q = NULL;
    if (gni_mem_grow(&q, 0, len * sizeof(double)) != GN_OK)
      return GN_ENOMEM;
    rec->chunk[k] = q;
    rec->chunk_len[k] = len;
  }
  return GN_OK;
}

/* The records of a block's counted contacts within the window (their keys
 * from contact_pass), computed as class_pass computes them (the same
 * bits), counted in their bucket's nrec. */
static void
stream_records(gn_state_stream *ss, const gn_snapshot *s)
{
  class_rec *rec = &ss->rec;
  gni_state_fnb *fb = ss->w.fnb;
  const uint16_t *key = fb->key;
  int has_ft = (s->has & GN_SNAPSHOT_HAS_FT) != 0;
  double lim[3];
  const double *near = near_limits(&s->box, lim) ? lim : NULL;
  for (size_t c = 0; c < s->m; c++) {
    unsigned k = key[c];
    if (k == FN_NONE)
      continue;
    if (k - rec->klo > rec->khi - rec->klo) /* outside [klo, khi] */
      continue;
    fn_bucket_of(fb, k)->nrec++; /* made by the pass */
    double l[3], nv[3];
    branch_near(s, c, near, l); /* counted: a branch, |l| > 0 */
    unit(l, nv);
    double wc = cw(s, ss->R, c, l);
    if (ss->dump_normal)
      memcpy(nv, s->normal + 3 * c, sizeof nv);
    const double *f = s->f + 3 * c;
    double fn = gn_dot3(f, nv);
    double *d = rec_at(rec, rec->n++); /* room made by gn_state_add */
    if (rec->subnet) {
      memcpy(d, f, 3 * sizeof *d);
      memcpy(d + 3, l, 3 * sizeof *d);
      d += 6;
      if (rec->dump_normal) {
        memcpy(d, nv, 3 * sizeof *d);
        d += 3;
      }
    } else {
      *d++ = fn;
    }
    if (rec->region)
      *d++ = wc;
    if (rec->have_mu)
      *d = ft_mag(f, nv, fn, has_ft ? s->ft + 3 * c : NULL);
  }
}

size_t
gn_state_stream_records(const gn_state_stream *ss)
{
  return ss ? ss->rec.n : 0;
}

int
gn_state_stream_window(gn_state_stream *ss, int keys, size_t sample)
{
  if (!ss || keys < 0)
    return GN_EINVAL;
  ss->rec.window = keys;
  ss->rec.sample = sample;
  return GN_OK;
}

int
gn_state_streams(const gn_state_opts *o)
{
  return o && !o->external;
}

int
gn_state_stream_create(gn_state_stream **out, gn_errctx *e)
{
  *out = calloc(1, sizeof **out);
  if (!*out)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  gn_snapshot_init(&(*out)->graph);
  return GN_OK;
}

void
gn_state_stream_free(gn_state_stream **p)
{
  if (!p || !*p)
    return;
  gn_state_work_free(&(*p)->w);
  free((*p)->pr);
  for (size_t k = 0; k < (*p)->rec.nchunk; k++)
    free((*p)->rec.chunk[k]);
  free((*p)->rec.chunk);
  free((*p)->rec.chunk_len);
  free(*p);
  *p = NULL;
}

int
gn_state_begin(gn_state_stream *ss, const gn_snapshot *s,
               const gn_state_opts *o, gn_errctx *e)
{
  ss->begun = 0;
  if (!gn_state_streams(o))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "the external forces need the whole snapshot "
                        "(gn_state_compute)");
  ss->o = *o;
  int rc = setup(s, &ss->o, 0, &ss->w, &ss->st, &ss->reg, &ss->R, e);
  if (rc != GN_OK)
    return rc;
  memset(&ss->cs, 0, sizeof ss->cs);
  ss->ran = 0;
  ss->m = 0;
  ss->dump_normal
      = o->normal == GN_STATE_NORMAL_DUMP && (s->has & GN_SNAPSHOT_HAS_NORMAL);
  ss->graph.n = s->n;
  ss->graph.m = 0;
  unsigned want = closure(o->want);
  class_rec *rec = &ss->rec;
  rec->n = 0;
  rec->subnet = (want & GN_STATE_WANT_SUBNET) != 0;
  rec->dump_normal = ss->dump_normal;
  rec->region = ss->R != NULL;
  rec->have_mu = !isnan(o->mu);
  rec->stride = (rec->subnet ? 6 + 3 * (size_t)rec->dump_normal : 1)
                + (size_t)rec->region + (size_t)rec->have_mu;
  rec->klo = 0; /* every record until the window is set */
  rec->khi = FN_NONE - 1;
  rec->win_set = 0;
  ss->begun = 1;
  return GN_OK;
}

int
gn_state_add(gn_state_stream *ss, const gn_snapshot *s, gn_errctx *e)
{
  if (!ss->begun)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "gn_state_add before begin");
  unsigned want = closure(ss->o.want);
  class_rec *rec = NULL;
  if (want & GN_STATE_WANT_CLASSES) {
    rec = &ss->rec;
    if (rec_reserve(rec, rec->n + s->m) != GN_OK
        || fn_keys(ss->w.fnb, s->m) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  int ran
      = contact_pass(s, ss->R, want, ss->dump_normal, &ss->w, &ss->st, &ss->cs);
  if (ran < 0)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (rec && ran) {
    if (rec->window > 0 && !rec->win_set && ss->cs.nfn > 0
        && ss->cs.nfn >= (double)rec->sample) {
      /* the window about the threshold of the contacts so far (this
       * block's with those before) */
      double mean = ss->cs.fnsum / ss->cs.nfn;
      unsigned kc = fn_key(mean + ss->o.strong_tol * fabs(mean));
      unsigned kw = (unsigned)rec->window;
      rec->klo = kc > kw ? kc - kw : 0;
      rec->khi = kc + kw < FN_NONE ? kc + kw : FN_NONE - 1;
      rec->win_set = 1;
    }
    stream_records(ss, s);
  }
  ss->ran |= ran;
  ss->m += s->m;
  if (!(want & GN_STATE_WANT_RATTLERS) || ss->o.single_pass)
    return GN_OK;
  gn_snapshot *g = &ss->graph;
  if (s->n >= UINT32_MAX - 1)
    return gn_error_set(
        e, GN_ENOMEM, NULL, 0,
        "2^32 - 2 particles or more: compute the snapshot whole");
  if (g->m + s->m > ss->pr_cap) {
    size_t cap = ss->pr_cap ? ss->pr_cap : 4096;
    while (cap < g->m + s->m)
      cap *= 2;
    if (cap > SIZE_MAX / (2 * sizeof *ss->pr))
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    void *q = ss->pr;
    if (gni_mem_grow(&q, 2 * g->m * sizeof *ss->pr, 2 * cap * sizeof *ss->pr)
        != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    ss->pr = q;
    ss->pr_cap = cap;
  }
  uint32_t *pr = ss->pr + 2 * g->m;
  const size_t *si = s->i, *sj = s->j;
  size_t k = 0, c = 0;
  if (!(s->has & GN_SNAPSHOT_HAS_DELTA)) /* every one closed: to a wall */
    for (; c < s->m && sj[c] != GN_SNAPSHOT_NO_PARTICLE; c++) {
      pr[2 * c] = (uint32_t)si[c];
      pr[2 * c + 1] = (uint32_t)sj[c];
    }
  k = c;
  for (; c < s->m; c++)
    if (is_closed(s, c) && sj[c] != GN_SNAPSHOT_NO_PARTICLE) {
      pr[2 * k] = (uint32_t)si[c];
      pr[2 * k + 1] = (uint32_t)sj[c];
      k++;
    }
  g->m += k;
  return GN_OK;
}

int
gn_state_end(gn_state_stream *ss, const gn_snapshot *s, gn_state *st,
             gn_errctx *e)
{
  if (!ss->begun)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "gn_state_end before begin");
  ss->begun = 0;
  unsigned want = closure(ss->o.want);
  if ((want & GN_STATE_WANT_RATTLERS)
      && work_reserve(&ss->w, s->n, ss->graph.m, 1) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  ss->graph.n = s->n;
  int rc = finish(s, &ss->graph, ss->pr, &ss->o, ss->R, ss->ran, ss->m, &ss->w,
                  &ss->cs, (want & GN_STATE_WANT_CLASSES) ? &ss->rec : NULL,
                  &ss->st, e);
  *st = ss->st;
  return rc;
}
