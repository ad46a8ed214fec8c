/* validate.c -- the invariants of a snapshot, checked once for every reader
 * (io_impl.h, granum-dump(5) VALIDATION).
 *
 * The readers parse; gn_io_reader_next() then hands the snapshot here before
 * the caller sees it, so that no format lets through what another refuses:
 *  - at least one particle; a box with finite lo < hi, finite tilt and a
 *    finite, non-zero volume; a finite time;
 *  - particles: finite positions, velocities, spins; radii and masses
 *    finite and > 0; ids distinct and below 2^53 in magnitude (what a
 *    double holds exactly: tables and peers carry ids as doubles);
 *  - contacts: both particles in the snapshot (j may be a wall), never a
 *    particle with itself, finite forces, branch vectors, contact points,
 *    overlaps; each pair listed once -- a pair listed again, as (i, j) or
 *    (j, i), is an error, or with dedup dropped (the first listing kept);
 * Finite but absurd magnitudes (coordinates near 1e308, a radius of 1e120)
 * are carried as they are, bit for bit (a converter must not change them);
 * the analyses flag what overflows in their own arithmetic.
 * The first violation is reported with the file and line (text formats) or
 * the object (HDF5) where the offending row was read.
 */
#include <config.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem_impl.h"
#include "io/io_impl.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

/* 2^53: above it a double does not hold every integer */
#define ID_LIMIT 9007199254740992.0

void
gni_io_check_free(gni_io_check *c)
{
  free(c->slot);
  free(c->start);
  free(c->list);
  free(c->stamp);
  free(c->first);
  free(c->dup);
  memset(c, 0, sizeof *c);
}

/* An error about object k of kind `what`: "FILE:LINE: [object: ]message". */
static int fail(gn_io_reader *r, int what, size_t k, gn_errctx *e,
                const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

static int
fail(gn_io_reader *r, int what, size_t k, gn_errctx *e, const char *fmt, ...)
{
  gni_io_loc loc;
  memset(&loc, 0, sizeof loc);
  /* a block of a streamed snapshot: contact k of s is the snapshot's
   * first + k */
  r->locate(r->state, what, what == GNI_LOC_CONTACT ? r->first + k : k, &loc);
  char msg[GN_ERRCTX_MSGLEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (loc.object[0])
    return gn_error_set(e, GN_EFORMAT, loc.file, loc.line, "%s: %s", loc.object,
                        msg);
  return gn_error_set(e, GN_EFORMAT, loc.file, loc.line, "%s", msg);
}

/* A snapshot too large for the checks' 32-bit indices (2^32 - 1 particles
 * or contacts or more): GN_ENOMEM, naming the snapshot's file and line. */
static int
too_large(gn_io_reader *r, gn_errctx *e, const char *what)
{
  gni_io_loc loc;
  memset(&loc, 0, sizeof loc);
  r->locate(r->state, GNI_LOC_SNAPSHOT, 0, &loc);
  return gn_error_set(e, GN_ENOMEM, loc.file, loc.line,
                      "2^32 - 1 %s or more in one snapshot: more than the "
                      "checks' 32-bit indices hold",
                      what);
}

/* " (first at line L)" or " (first at OBJECT)": where the earlier listing
 * of a repeated id or pair is, for the message of the later one ("" when
 * the reader cannot tell). */
static void
first_at(gn_io_reader *r, int what, size_t k, char *where, size_t len)
{
  gni_io_loc at;
  memset(&at, 0, sizeof at);
  r->locate(r->state, what, what == GNI_LOC_CONTACT ? r->first + k : k, &at);
  where[0] = '\0';
  if (at.line > 0)
    snprintf(where, len, " (first at line %ld)", at.line);
  else if (at.object[0])
    snprintf(where, len, " (first at %s)", at.object);
}

/* The first of v[0..n) that is not finite, else -1. */
static long
bad_value(const double *v, size_t n)
{
  for (size_t k = 0; k < n; k++)
    if (!isfinite(v[k]))
      return (long)k;
  return -1;
}

/* 1 when every v[0..n) is finite: the exponent field of an inf or NaN
 * is all ones, and only then does adding 1 to it carry into the sign bit;
 * an OR of those sums over the values (one pass without a branch a value
 * nor the chain of floating-point additions a sum of v - v took; the
 * loops that name the offender run only when it is not). */
static int
all_finite(const double *v, size_t n)
{
  const uint64_t ex = UINT64_C(0x7ff0000000000000), one = UINT64_C(1) << 52;
  uint64_t acc = 0;
  size_t k = 0;
#if defined(__SSE2__)
  const __m128i vex = _mm_set1_epi64x((long long)ex),
                vone = _mm_set1_epi64x((long long)one);
  __m128i va = _mm_setzero_si128();
  for (; k + 2 <= n; k += 2) /* two at a time */
    va = _mm_or_si128(
        va,
        _mm_add_epi64(
            _mm_and_si128(
                _mm_loadu_si128((const __m128i *)(const void *)(v + k)), vex),
            vone));
  acc = _mm_movemask_pd(_mm_castsi128_pd(va)) ? UINT64_C(1) << 63 : 0;
#endif
  for (; k < n; k++) {
    uint64_t u;
    memcpy(&u, v + k, sizeof u);
    acc |= (u & ex) + one;
  }
  return (acc >> 63) == 0;
}

static const char *
axis(long k)
{
  static const char *const a[3] = { "x", "y", "z" };
  return a[k % 3];
}

static const char *
why(double v)
{
  (void)v;
  return "not finite";
}

static size_t
mix(uint64_t z, size_t mask)
{
  /* splitmix64 finaliser: ids and indices are often consecutive */
  z += 0x9e3779b97f4a7c15u;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  z ^= z >> 31;
  return (size_t)z & mask;
}

/* An open-addressing table of 2^k >= 2n empty slots in *t (grown when
 * *cap is smaller; *cap may be any size, the buffer being shared with
 * dup_id's direct table): *mask = 2^k - 1, the probe's mask.  (The mask was
 * *cap - 1: after a direct table of 513 slots, 512, two reachable slots
 * for three ids -- an endless probe, found by make fuzz.) */
static int
table(size_t **t, size_t *cap, size_t n, size_t *mask)
{
  size_t c = 16;
  while (c < 2 * n)
    c *= 2;
  if (c > *cap) {
    size_t *p = realloc(*t, c * sizeof *p);
    if (!p)
      return GN_ENOMEM;
    *t = p;
    *cap = c;
  }
  for (size_t k = 0; k < c; k++)
    (*t)[k] = GN_SNAPSHOT_NO_PARTICLE;
  *mask = c - 1;
  return GN_OK;
}

/* Every particle on the plane z = box.lo[2]. */
static int
flat_z(const gn_snapshot *s)
{
  for (size_t p = 0; p < s->n; p++)
    if (s->x[3 * p + 2] != s->box.lo[2])
      return 0;
  return 1;
}

static int
check_box(gn_io_reader *r, const gn_snapshot *s, gn_errctx *e)
{
  const gn_box *b = &s->box;
  static const char *const lo[3] = { "xlo", "ylo", "zlo" };
  static const char *const hi[3] = { "xhi", "yhi", "zhi" };
  for (int a = 0; a < 3; a++) {
    if (!isfinite(b->lo[a]) || !isfinite(b->hi[a]))
      return fail(r, GNI_LOC_SNAPSHOT, 0, e,
                  "box: %s = %.17g, %s = %.17g: not finite", lo[a], b->lo[a],
                  hi[a], b->hi[a]);
    if (a == 2 && b->lo[2] == b->hi[2] && flat_z(s))
      continue; /* a 2-D snapshot (MercuryDPM): every z on the plane */
    if (!(b->hi[a] > b->lo[a]))
      return fail(r, GNI_LOC_SNAPSHOT, 0, e,
                  "box: %s = %.17g is not above %s = %.17g", hi[a], b->hi[a],
                  lo[a], b->lo[a]);
    if (!isfinite(b->hi[a] - b->lo[a]))
      return fail(r, GNI_LOC_SNAPSHOT, 0, e,
                  "box: the edge %s - %s = %.17g - %.17g overflows a double",
                  hi[a], lo[a], b->hi[a], b->lo[a]);
  }
  const double t[3] = { b->xy, b->xz, b->yz };
  static const char *const tn[3] = { "xy", "xz", "yz" };
  for (int a = 0; a < 3; a++)
    if (!isfinite(t[a]))
      return fail(r, GNI_LOC_SNAPSHOT, 0, e, "box: tilt %s = %.17g: %s", tn[a],
                  t[a], why(t[a]));
  if ((s->has & GN_SNAPSHOT_HAS_TIME) && !isfinite(s->time))
    return fail(r, GNI_LOC_SNAPSHOT, 0, e, "time %.17g is not finite", s->time);
  return GN_OK;
}

/* The first particle (in order) whose id an earlier one has: *second, and
 * that earlier one *first; 1 when found, 0 when every id is distinct, -1
 * out of memory.  A direct table when the ids are compact (LAMMPS's 1..N:
 * sequential access), else open addressing. */
static int
dup_id(gni_io_check *c, const gn_snapshot *s, size_t *first, size_t *second)
{
  size_t n = s->n;
  long lo = s->id[0], hi = s->id[0];
  for (size_t p = 1; p < n; p++) {
    lo = s->id[p] < lo ? s->id[p] : lo;
    hi = s->id[p] > hi ? s->id[p] : hi;
  }
  /* |id| < 2^53 (checked above): the span is exact in a double */
  double span = (double)hi - (double)lo + 1;
  if (span <= 4.0 * (double)n + 1024) {
    size_t len = (size_t)span;
    if (len > c->slot_cap) {
      size_t *t = realloc(c->slot, len * sizeof *t);
      if (!t)
        return -1;
      c->slot = t;
      c->slot_cap = len;
    }
    memset(c->slot, 0xff, len * sizeof *c->slot); /* GN_SNAPSHOT_NO_PARTICLE */
    for (size_t p = 0; p < n; p++) {
      size_t *q = &c->slot[s->id[p] - lo];
      if (*q != GN_SNAPSHOT_NO_PARTICLE) {
        *first = *q;
        *second = p;
        return 1;
      }
      *q = p;
    }
    return 0;
  }
  size_t mask;
  if (table(&c->slot, &c->slot_cap, n, &mask) != GN_OK)
    return -1;
  for (size_t p = 0; p < n; p++) {
    size_t q = mix((uint64_t)s->id[p], mask);
    while (c->slot[q] != GN_SNAPSHOT_NO_PARTICLE) {
      if (s->id[c->slot[q]] == s->id[p]) {
        *first = c->slot[q];
        *second = p;
        return 1;
      }
      q = (q + 1) & mask;
    }
    c->slot[q] = p;
  }
  return 0;
}

/* 1 when the particles break none of the rules check_particles names. */
static int
particles_fine(const gn_snapshot *s)
{
  size_t n = s->n;
  unsigned h = s->has;
  int ok = all_finite(s->x, 3 * n) && all_finite(s->r, n);
  for (size_t p = 0; p < n && ok; p++)
    ok = fabs((double)s->id[p]) < ID_LIMIT && s->r[p] > 0;
  if (ok && (h & GN_SNAPSHOT_HAS_V))
    ok = all_finite(s->v, 3 * n);
  if (ok && (h & GN_SNAPSHOT_HAS_OMEGA))
    ok = all_finite(s->omega, 3 * n);
  if (ok && (h & GN_SNAPSHOT_HAS_MASS)) {
    ok = all_finite(s->mass, n);
    for (size_t p = 0; p < n && ok; p++)
      ok = s->mass[p] > 0;
  }
  return ok;
}

static int
check_particles(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  size_t n = s->n;
  unsigned h = s->has;
  /* the loop that names the first offender, when there is one */
  int fine = particles_fine(s);
  for (size_t p = 0; !fine && p < n; p++) {
    long id = s->id[p];
    if (!(fabs((double)id) < ID_LIMIT))
      return fail(r, GNI_LOC_PARTICLE, p, e,
                  "particle id %ld is not below 2^53 in magnitude (a double "
                  "does not hold every such id)",
                  id);
    long k;
    if ((k = bad_value(s->x + 3 * p, 3)) >= 0)
      return fail(r, GNI_LOC_PARTICLE, p, e, "particle %ld: %s = %.17g: %s", id,
                  axis(k), s->x[3 * p + k], why(s->x[3 * p + k]));
    double rad = s->r[p];
    if (!(rad > 0) || !isfinite(rad))
      return fail(r, GNI_LOC_PARTICLE, p, e,
                  "particle %ld: radius %.17g is not positive and finite", id,
                  rad);
    if ((h & GN_SNAPSHOT_HAS_V) && (k = bad_value(s->v + 3 * p, 3)) >= 0)
      return fail(r, GNI_LOC_PARTICLE, p, e, "particle %ld: v%s = %.17g: %s",
                  id, axis(k), s->v[3 * p + k], why(s->v[3 * p + k]));
    if ((h & GN_SNAPSHOT_HAS_OMEGA)
        && (k = bad_value(s->omega + 3 * p, 3)) >= 0)
      return fail(r, GNI_LOC_PARTICLE, p, e,
                  "particle %ld: omega%s = %.17g: %s", id, axis(k),
                  s->omega[3 * p + k], why(s->omega[3 * p + k]));
    if ((h & GN_SNAPSHOT_HAS_MASS) && !(s->mass[p] > 0 && isfinite(s->mass[p])))
      return fail(r, GNI_LOC_PARTICLE, p, e,
                  "particle %ld: mass %.17g is not positive and finite", id,
                  s->mass[p]);
  }
  /* distinct ids: the second listing is the one reported (a reader that
   * indexed the ids has refused a repeated one with its own message) */
  size_t first, second;
  int found = r->ids_distinct ? 0 : dup_id(&r->check, s, &first, &second);
  if (found < 0)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (found) {
    char where[128];
    first_at(r, GNI_LOC_PARTICLE, first, where, sizeof where);
    return fail(r, GNI_LOC_PARTICLE, second, e,
                "particle id %ld appears twice%s", s->id[second], where);
  }
  return GN_OK;
}

static long
idof(const gn_snapshot *s, size_t k)
{
  return k == GN_SNAPSHOT_NO_PARTICLE ? -1 : s->id[k];
}

/* "contact A-B" or "contact A-wall" into buf. */
static const char *
pair_name(char *buf, size_t len, long a, long b, int wall)
{
  if (wall)
    snprintf(buf, len, "contact %ld-wall", a);
  else
    snprintf(buf, len, "contact %ld-%ld", a, b);
  return buf;
}

/* The optional per-contact arrays that must be finite: bit, name, values
 * per contact, the array. */
typedef struct {
  unsigned bit;
  const char *name;
  int dim;
  const double *v;
} contact_field;

static void
contact_fields(const gn_snapshot *s, contact_field f[6])
{
  const contact_field all[6]
      = { { GN_SNAPSHOT_HAS_FT, "ft", 3, s->ft },
          { GN_SNAPSHOT_HAS_BRANCH, "l", 3, s->branch },
          { GN_SNAPSHOT_HAS_CPOINT, "c", 3, s->cpoint },
          { GN_SNAPSHOT_HAS_DELTA, "delta", 1, s->delta },
          { GN_SNAPSHOT_HAS_DELTA_T, "deltat", 1, s->delta_t },
          { GN_SNAPSHOT_HAS_NORMAL, "n", 3, s->normal } };
  memcpy(f, all, sizeof all);
}

/* 1 when the contacts break none of the rules check_contacts names. */
static int
contacts_fine(const gn_snapshot *s)
{
  size_t n = s->n, m = s->m;
  int ok = 1;
  for (size_t c = 0; c < m; c++) {
    size_t i = s->i[c], j = s->j[c];
    ok &= i < n && (j < n || j == GN_SNAPSHOT_NO_PARTICLE) && i != j;
  }
  if (!ok || !all_finite(s->f, 3 * m))
    return 0;
  contact_field f[6];
  contact_fields(s, f);
  for (int q = 0; q < 6; q++)
    if ((s->has & f[q].bit) && !all_finite(f[q].v, (size_t)f[q].dim * m))
      return 0;
  return 1;
}

static int
check_contacts(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  size_t n = s->n, m = s->m;
  unsigned h = s->has;
  /* the loop that names the first offender, when there is one */
  int fine = contacts_fine(s);
  for (size_t c = 0; !fine && c < m; c++) {
    size_t i = s->i[c], j = s->j[c];
    if (i >= n || (j >= n && j != GN_SNAPSHOT_NO_PARTICLE))
      return fail(r, GNI_LOC_CONTACT, c, e,
                  "contact %zu names a particle not in the snapshot",
                  r->first + c);
    long a = s->id[i], b = j == GN_SNAPSHOT_NO_PARTICLE ? 0 : s->id[j];
    if (i == j)
      return fail(r, GNI_LOC_CONTACT, c, e,
                  "contact of particle %ld with itself", a);
    /* the pair is named only in a message (an snprintf on every contact
     * was a third of the reader's time) */
    char pair[64];
    int wall = j == GN_SNAPSHOT_NO_PARTICLE;
    long k;
    if ((k = bad_value(s->f + 3 * c, 3)) >= 0)
      return fail(r, GNI_LOC_CONTACT, c, e, "%s: f%s = %.17g: %s",
                  pair_name(pair, sizeof pair, a, b, wall), axis(k),
                  s->f[3 * c + k], why(s->f[3 * c + k]));
    contact_field opt[6];
    contact_fields(s, opt);
    for (int q = 0; q < 6; q++) {
      if (!(h & opt[q].bit))
        continue;
      const double *v = opt[q].v + (size_t)opt[q].dim * c;
      if ((k = bad_value(v, (size_t)opt[q].dim)) >= 0)
        return fail(r, GNI_LOC_CONTACT, c, e, "%s: %s%s = %.17g: %s",
                    pair_name(pair, sizeof pair, a, b, wall), opt[q].name,
                    opt[q].dim == 3 ? axis(k) : "", v[k], why(v[k]));
    }
  }
  return GN_OK;
}

/* Make room for n entries of *p (kept between snapshots). */
static int
reserve(void **p, size_t *cap, size_t n, size_t elem)
{
  if (n <= *cap)
    return GN_OK;
  if (n > SIZE_MAX / elem)
    return GN_ENOMEM;
  /* contents not kept: every pass writes its arrays before reading them */
  if (gni_mem_grow(p, 0, n * elem) != GN_OK)
    return GN_ENOMEM;
  *cap = n;
  return GN_OK;
}

/* The pair checks' per-particle arrays start, stamp and first, n + 1
 * each (one capacity for the three). */
static int
reserve_starts(gni_io_check *c, size_t n)
{
  int rc = GN_OK;
  if (n + 1 > c->nstart_cap) {
    size_t cap = c->nstart_cap;
    rc = reserve((void **)&c->start, &cap, n + 1, sizeof *c->start);
    cap = c->nstart_cap;
    if (rc == GN_OK)
      rc = reserve((void **)&c->stamp, &cap, n + 1, sizeof *c->stamp);
    cap = c->nstart_cap;
    if (rc == GN_OK)
      rc = reserve((void **)&c->first, &cap, n + 1, sizeof *c->first);
    if (rc == GN_OK)
      c->nstart_cap = n + 1;
  }
  return rc;
}

/* The error of a pair listed again: contact bad, ids idi-idj, whose first
 * listing was contact bad_first. */
static int
pair_twice(gn_io_reader *r, size_t bad, size_t bad_first, long idi, long idj,
           gn_errctx *e)
{
  char where[128];
  first_at(r, GNI_LOC_CONTACT, bad_first, where, sizeof where);
  return fail(r, GNI_LOC_CONTACT, bad, e,
              "contact %ld-%ld listed twice%s: each pair once "
              "(--dedup keeps the first listing)",
              idi, idj, where);
}

/* The group scan's step (check_pairs): partner b of contact k in group a.
 * 1 when b was met before in the group (its first listing is first[b]),
 * else 0 with b marked as met at k. */
static inline int
met_before(uint32_t *stamp, uint32_t *first, size_t a, size_t b, size_t k)
{
  if (stamp[b] == a)
    return 1;
  stamp[b] = (uint32_t)a;
  first[b] = (uint32_t)k;
  return 0;
}

/* Each particle pair once: (i, j) and (j, i) are the same pair.  Wall
 * contacts are not compared (a particle may touch several walls).  The
 * contacts are grouped by their lower particle index a (a stable counting
 * sort: within a group in the order read); in group a, a partner b met
 * before in the same group is a pair listed again.  Dump writers list the
 * contacts particle by particle, so the passes run through memory in
 * order (a hash table of the pairs cost a cache miss per contact). */
/* The group scan of check_pairs: the first contact (in the order read)
 * that repeats a pair, *bad (GN_SNAPSHOT_NO_PARTICLE: none) with its
 * first listing *bad_first; with dup, every later listing marked. */
static void
pair_scan(const gn_snapshot *s, gni_io_check *c, unsigned char *dup,
          size_t *bad, size_t *bad_first)
{
  size_t n = s->n;
  const uint32_t *start = c->start, *list = c->list;
  uint32_t *stamp = c->stamp, *first = c->first;
  memset(stamp, 0xff, n * sizeof *stamp); /* no group yet */
  *bad = GN_SNAPSHOT_NO_PARTICLE;
  *bad_first = 0;
  for (size_t a = 0; a < n; a++)
    for (size_t q = start[a]; q < start[a + 1]; q++) {
      size_t k = list[q], b = s->i[k] ^ s->j[k] ^ a;
      if (met_before(stamp, first, a, b, k)) { /* listed before, first[b] */
        if (dup)
          dup[k] = 1;
        if (k < *bad) {
          *bad = k;
          *bad_first = first[b];
        }
      }
    }
}

/* The common case without the counting sort: the pair contacts grouped
 * by their first index i (i never decreasing in the order read, as dump
 * writers list them particle by particle; the wall contacts aside).  A
 * pair listed twice is then either twice (i, j) or twice (j, i), found by
 * the stamps of group i, or once (a, b) and once (b, a), a < b: group a
 * ended before group b began, and the scan of group a's contacts for
 * partner b at the listing (b, a) finds it.  start[a] is the first
 * contact of group a (start[a + 1] its end once group a + 1 or a later one
 * began).  1: every pair once; 0: a pair listed twice, the contacts not so
 * grouped, or the scans of earlier groups beyond m contacts in all (a
 * particle with a long group and many partners listing it again): the
 * counting sort's scan decides (and names the pair). */
static inline __attribute__((always_inline)) int
grouped_scan(size_t n, size_t m, const void *pi, const void *pj, int packed,
             gni_io_check *c)
{
  /* the pairs' i and j as the snapshot's size_t arrays (packed 0) or a
   * stream's packed uint32 keys, i at pi[2k] and j at pj[2k] (packed 1):
   * one body, each caller's copy inlined with its representation fixed */
#define GS_AT(p, k)                                                            \
  (packed ? (size_t)((const uint32_t *)(p))[2 * (k)] : ((const size_t *)(p))[k])
#define GS_I(k) GS_AT(pi, k)
#define GS_J(k) GS_AT(pj, k)
  size_t next = 0, budget = m;
  uint32_t *start = c->start, *stamp = c->stamp;
  memset(stamp, 0xff, n * sizeof *stamp); /* no group yet */
  for (size_t k = 0; k < m; k++) {
    size_t i = GS_I(k), j = GS_J(k);
    if (packed ? j == UINT32_MAX : j == GN_SNAPSHOT_NO_PARTICLE)
      continue;      /* a wall contact */
    if (i >= next) { /* group i begins (the groups before it ended) */
      for (; next <= i; next++)
        start[next] = (uint32_t)k;
    } else if (i + 1 != next) {
      return 0; /* not grouped */
    }
    if (stamp[j] == i)
      return 0;
    stamp[j] = (uint32_t)i;
    if (j < i) { /* group j ended: (j, i) in it? */
      size_t q = start[j], end = start[j + 1];
      if (end - q > budget)
        return 0;
      budget -= end - q;
      for (; q < end; q++)
        if (GS_J(q) == i)
          return 0;
    }
  }
  return 1;
#undef GS_I
#undef GS_J
#undef GS_AT
}

static int
grouped_once(const gn_snapshot *s, gni_io_check *c)
{
  return grouped_scan(s->n, s->m, s->i, s->j, 0, c);
}

static int
check_pairs(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  size_t m = s->m, n = s->n;
  gni_io_check *c = &r->check;
  if (m == 0)
    return GN_OK;
  /* 32-bit indices: half the memory of size_t, fresh pages the first
   * time (2^32 particles or contacts would be 170 GB of snapshot) */
  if (n >= UINT32_MAX || m >= UINT32_MAX)
    return too_large(r, e, n >= UINT32_MAX ? "particles" : "contacts");
  int rc = reserve_starts(c, n);
  if (rc != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (grouped_once(s, c))
    return GN_OK;
  rc = reserve((void **)&c->list, &c->list_cap, m, sizeof *c->list);
  if (rc != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  uint32_t *start = c->start, *list = c->list, *first = c->first;
  memset(start, 0, (n + 1) * sizeof *start);
  for (size_t k = 0; k < m; k++) {
    size_t i = s->i[k], j = s->j[k];
    if (j != GN_SNAPSHOT_NO_PARTICLE)
      start[(i < j ? i : j) + 1]++;
  }
  for (size_t p = 0; p < n; p++)
    start[p + 1] += start[p];
  uint32_t *fill = first; /* the fill pointers, then the first listings */
  memcpy(fill, start, n * sizeof *fill);
  for (size_t k = 0; k < m; k++) {
    size_t i = s->i[k], j = s->j[k];
    if (j != GN_SNAPSHOT_NO_PARTICLE)
      list[fill[i < j ? i : j]++] = (uint32_t)k;
  }
  size_t bad, bad_first;
  pair_scan(s, c, NULL, &bad, &bad_first);
  if (bad == GN_SNAPSHOT_NO_PARTICLE)
    return GN_OK;
  if (!r->dedup) /* the first listing (in the order read) that repeats */
    return pair_twice(r, bad, bad_first, idof(s, s->i[bad]), idof(s, s->j[bad]),
                      e);
  /* --dedup: the later listings marked (a second scan, only now) */
  if (reserve((void **)&c->dup, &c->dup_cap, m, 1) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  unsigned char *dup = c->dup;
  memset(dup, 0, m);
  pair_scan(s, c, dup, &bad, &bad_first);
  unsigned h = s->has;
  size_t kept = 0;
  for (size_t k = 0; k < m; k++) {
    if (dup[k]) {
      r->merged++;
      continue;
    }
    if (kept != k) {
      s->i[kept] = s->i[k];
      s->j[kept] = s->j[k];
      memcpy(s->f + 3 * kept, s->f + 3 * k, 3 * sizeof *s->f);
      if (h & GN_SNAPSHOT_HAS_FT)
        memcpy(s->ft + 3 * kept, s->ft + 3 * k, 3 * sizeof *s->ft);
      if (h & GN_SNAPSHOT_HAS_BRANCH)
        memcpy(s->branch + 3 * kept, s->branch + 3 * k, 3 * sizeof *s->f);
      if (h & GN_SNAPSHOT_HAS_CPOINT)
        memcpy(s->cpoint + 3 * kept, s->cpoint + 3 * k, 3 * sizeof *s->f);
      if (h & GN_SNAPSHOT_HAS_DELTA)
        s->delta[kept] = s->delta[k];
      if (h & GN_SNAPSHOT_HAS_DELTA_T)
        s->delta_t[kept] = s->delta_t[k];
      if (h & GN_SNAPSHOT_HAS_NORMAL)
        memcpy(s->normal + 3 * kept, s->normal + 3 * k, 3 * sizeof *s->f);
    }
    kept++;
  }
  s->m = kept;
  return GN_OK;
}

/* grouped_once on the packed keys of a streamed snapshot (the same test,
 * the same answer): 1 every pair once, 0 the counting sort decides. */
static int
grouped_once_keys(size_t n, size_t m, const uint32_t *key, gni_io_check *c)
{
  return grouped_scan(n, m, key, key + 1, 1, c);
}

/* The pairs of a streamed snapshot, r->key[2k], r->key[2k + 1] for its
 * contacts k < m in the order read (a wall: UINT32_MAX): check_pairs's
 * test and message (no dedup: gn_io_reader_next_blocks reads a snapshot
 * whole when it is asked), on 12 bytes a contact.  Its counting sort is
 * check_pairs's on the packed uint32 keys instead of the snapshot's size_t
 * i, j (and without its dedup), a second body on purpose: one for both
 * would need a representation switch inside the per-contact loops of the
 * reader's hot path; the grouped test is one body (grouped_scan, inlined
 * into each caller with its representation fixed) and the message is
 * shared (pair_twice). */
static int
check_pair_keys(gn_io_reader *r, gn_snapshot *s, size_t m, gn_errctx *e)
{
  size_t n = s->n;
  gni_io_check *c = &r->check;
  const uint32_t *key = r->key;
  if (m == 0)
    return GN_OK;
  int rc = reserve_starts(c, n);
  if (rc != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (grouped_once_keys(n, m, key, c))
    return GN_OK;
  rc = reserve((void **)&r->klist, &r->klist_cap, m, sizeof *r->klist);
  if (rc != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  uint32_t *start = c->start, *stamp = c->stamp, *first = c->first;
  uint32_t *list = r->klist;
  memset(start, 0, (n + 1) * sizeof *start);
  for (size_t k = 0; k < m; k++) {
    uint32_t i = key[2 * k], j = key[2 * k + 1];
    if (j != UINT32_MAX)
      start[(i < j ? i : j) + 1]++;
  }
  for (size_t p = 0; p < n; p++)
    start[p + 1] += start[p];
  uint32_t *fill = first;
  memcpy(fill, start, n * sizeof *fill);
  for (size_t k = 0; k < m; k++) {
    uint32_t i = key[2 * k], j = key[2 * k + 1];
    if (j != UINT32_MAX)
      list[fill[i < j ? i : j]++] = (uint32_t)k;
  }
  memset(stamp, 0xff, n * sizeof *stamp);
  size_t bad = GN_SNAPSHOT_NO_PARTICLE, bad_first = 0;
  for (size_t a = 0; a < n; a++)
    for (size_t q = start[a]; q < start[a + 1]; q++) {
      size_t k = list[q], b = (size_t)(key[2 * k] ^ key[2 * k + 1]) ^ a;
      if (met_before(stamp, first, a, b, k) && k < bad) {
        bad = k;
        bad_first = first[b];
      }
    }
  if (bad == GN_SNAPSHOT_NO_PARTICLE)
    return GN_OK;
  return pair_twice(r, bad, bad_first, s->id[key[2 * bad]],
                    s->id[key[2 * bad + 1]], e);
}

/* A failed check of a streamed snapshot: kept for the end (a read error
 * later in the snapshot comes first, as when it is read whole). */
static void
defer(gn_io_reader *r, int rc, const gn_errctx *e)
{
  if (!r->deferred) {
    r->deferred = rc;
    r->deferred_err = *e;
  }
}

int
gni_io_flush(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  gn_errctx ce;
  gn_errctx_clear(&ce);
  int rc;
  if (!r->began) {
    r->began = 1;
    if (s->n == 0)
      rc = fail(r, GNI_LOC_SNAPSHOT, 0, &ce, "empty snapshot: no particles");
    else if (s->n >= UINT32_MAX)
      rc = too_large(r, &ce, "particles");
    else if ((rc = check_box(r, s, &ce)) == GN_OK)
      rc = check_particles(r, s, &ce);
    if (rc != GN_OK)
      defer(r, rc, &ce);
  }
  if (!r->deferred && (rc = check_contacts(r, s, &ce)) != GN_OK)
    defer(r, rc, &ce);
  if (!r->deferred) {
    size_t m = r->first + s->m;
    if (m >= UINT32_MAX / 2)
      return gn_error_set(e, GN_ENOMEM, NULL, 0,
                          "2^31 contacts or more: read the snapshot whole");
    if (2 * m > r->key_cap) { /* grown keeping the pairs read */
      size_t cap = r->key_cap ? r->key_cap : 8192;
      if (cap < 2 * r->key_hint && r->key_hint < UINT32_MAX / 2)
        cap = 2 * r->key_hint; /* once, not by doubling (copies) */
      while (cap < 2 * m)
        cap *= 2;
      void *p = r->key;
      if (gni_mem_grow(&p, 2 * r->first * sizeof *r->key, cap * sizeof *r->key)
          != GN_OK)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      r->key = p;
      r->key_cap = cap;
    }
  }
  if (!r->deferred) {
    uint32_t *k = r->key + 2 * r->first;
    for (size_t c = 0; c < s->m; c++) {
      k[2 * c] = (uint32_t)s->i[c];
      k[2 * c + 1]
          = s->j[c] == GN_SNAPSHOT_NO_PARTICLE ? UINT32_MAX : (uint32_t)s->j[c];
    }
    if ((rc = r->block_fn(r->block_user, s, r->first, e)) != GN_OK)
      return rc;
  }
  r->first += s->m;
  return GN_OK;
}

int
gni_io_flush_end(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  int rc = gni_io_flush(r, s, e);
  if (rc != GN_OK)
    return rc;
  size_t m = r->first;
  r->first = 0; /* the pairs' indices are the snapshot's */
  if (r->deferred) {
    *e = r->deferred_err;
    return r->deferred;
  }
  return check_pair_keys(r, s, m, e);
}

int
gni_io_validate(gn_io_reader *r, gn_snapshot *s, gn_errctx *e)
{
  int rc;
  if (s->n == 0)
    return fail(r, GNI_LOC_SNAPSHOT, 0, e, "empty snapshot: no particles");
  if ((rc = check_box(r, s, e)) != GN_OK
      || (rc = check_particles(r, s, e)) != GN_OK
      || (rc = check_contacts(r, s, e)) != GN_OK)
    return rc;
  /* last: it compacts the contacts (the locations above are by index) */
  return check_pairs(r, s, e);
}

int
gni_io_find_duplicate(const gn_snapshot *s, size_t *first, size_t *second)
{
  size_t *t = NULL, cap = 0;
  size_t mask;
  if (table(&t, &cap, s->n, &mask) != GN_OK)
    return 0;
  int found = 0;
  for (size_t p = 0; p < s->n && !found; p++) {
    size_t q = mix((uint64_t)s->id[p], mask);
    while (t[q] != GN_SNAPSHOT_NO_PARTICLE) {
      if (s->id[t[q]] == s->id[p]) {
        *first = t[q];
        *second = p;
        found = 1;
        break;
      }
      q = (q + 1) & mask;
    }
    t[q] = p;
  }
  free(t);
  return found;
}

int
gni_io_check_writable(const gn_snapshot *s, const char *name, gn_errctx *e)
{
  unsigned h = s->has;
  size_t n = s->n, m = s->m;
  /* the readers reject what could not be read back: refuse it first */
  if (n == 0)
    return gn_error_set(e, GN_EINVAL, name, 0, "snapshot %ld has no particles",
                        s->step);
  int ok = all_finite(s->x, 3 * n) && all_finite(s->r, n)
           && all_finite(s->f, 3 * m) && all_finite(s->box.lo, 3)
           && all_finite(s->box.hi, 3) && isfinite(s->box.xy)
           && isfinite(s->box.xz) && isfinite(s->box.yz)
           && (!(h & GN_SNAPSHOT_HAS_TIME) || isfinite(s->time))
           && (!(h & GN_SNAPSHOT_HAS_V) || all_finite(s->v, 3 * n))
           && (!(h & GN_SNAPSHOT_HAS_OMEGA) || all_finite(s->omega, 3 * n))
           && (!(h & GN_SNAPSHOT_HAS_MASS) || all_finite(s->mass, n))
           && (!(h & GN_SNAPSHOT_HAS_FT) || all_finite(s->ft, 3 * m))
           && (!(h & GN_SNAPSHOT_HAS_BRANCH) || all_finite(s->branch, 3 * m))
           && (!(h & GN_SNAPSHOT_HAS_CPOINT) || all_finite(s->cpoint, 3 * m))
           && (!(h & GN_SNAPSHOT_HAS_DELTA) || all_finite(s->delta, m))
           && (!(h & GN_SNAPSHOT_HAS_DELTA_T) || all_finite(s->delta_t, m))
           && (!(h & GN_SNAPSHOT_HAS_NORMAL) || all_finite(s->normal, 3 * m));
  if (!ok)
    return gn_error_set(e, GN_EINVAL, name, 0,
                        "snapshot %ld holds a non-finite value", s->step);
  for (size_t c = 0; c < m; c++)
    if (s->i[c] >= n || (s->j[c] >= n && s->j[c] != GN_SNAPSHOT_NO_PARTICLE))
      return gn_error_set(e, GN_EINVAL, name, 0,
                          "snapshot %ld: contact %zu names no particle",
                          s->step, c);
  return GN_OK;
}
