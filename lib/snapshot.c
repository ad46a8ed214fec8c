/* snapshot.c -- storage of one DEM snapshot (see gn_snapshot.h). */
#include <config.h>

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_snapshot.h>

#include "core/mem_impl.h"

void
gn_snapshot_init(gn_snapshot *s)
{
  memset(s, 0, sizeof *s);
}

/* The arrays of one side of a snapshot: where the pointer is, the size of
 * an element (a particle's or a contact's share) and the GN_SNAPSHOT_HAS_*
 * bit that makes the array present (0: always there). */
typedef struct {
  size_t off, elem;
  unsigned bit;
} array_field;

#define FIELD(name, k, bit)                                                    \
  {                                                                            \
    offsetof(gn_snapshot, name), (k) * sizeof *((gn_snapshot *)0)->name, bit   \
  }
static const array_field particle_fields[] = {
  FIELD(id, 1, 0),
  FIELD(x, 3, 0),
  FIELD(r, 1, 0),
  FIELD(v, 3, GN_SNAPSHOT_HAS_V),
  FIELD(omega, 3, GN_SNAPSHOT_HAS_OMEGA),
  FIELD(mass, 1, GN_SNAPSHOT_HAS_MASS),
  FIELD(image, 3, GN_SNAPSHOT_HAS_IMAGE),
  FIELD(species, 1, GN_SNAPSHOT_HAS_SPECIES),
  FIELD(force, 3, GN_SNAPSHOT_HAS_FORCE),
};
static const array_field contact_fields[] = {
  FIELD(i, 1, 0),
  FIELD(j, 1, 0),
  FIELD(f, 3, 0),
  FIELD(ft, 3, GN_SNAPSHOT_HAS_FT),
  FIELD(branch, 3, GN_SNAPSHOT_HAS_BRANCH),
  FIELD(cpoint, 3, GN_SNAPSHOT_HAS_CPOINT),
  FIELD(delta, 1, GN_SNAPSHOT_HAS_DELTA),
  FIELD(delta_t, 1, GN_SNAPSHOT_HAS_DELTA_T),
  FIELD(normal, 3, GN_SNAPSHOT_HAS_NORMAL),
};
#undef FIELD
#define NFIELDS(a) (sizeof(a) / sizeof *(a))

static void **
field_ptr(gn_snapshot *s, const array_field *f)
{
  return (void **)((char *)s + f->off);
}

void
gn_snapshot_free(gn_snapshot *s)
{
  for (size_t k = 0; k < NFIELDS(particle_fields); k++)
    free(*field_ptr(s, &particle_fields[k]));
  for (size_t k = 0; k < NFIELDS(contact_fields); k++)
    free(*field_ptr(s, &contact_fields[k]));
  free(s->lookup);
  gn_snapshot_init(s);
}

void
gn_snapshot_clear(gn_snapshot *s)
{
  s->n = 0;
  s->m = 0;
  s->has = 0;
  s->step = 0;
  s->time = 0.0;
  memset(&s->box, 0, sizeof s->box);
  /* the id table describes the particles it was built from: none now (its
   * memory kept for the next gn_snapshot_index) */
  s->lookup_cap = 0;
  s->lookup_direct = 0;
}

/* Grow *p from old to cap elements of size elem (contents kept; large
 * arrays in huge pages, core/mem_impl.h). */
static int
grow(void *pp, size_t elem, size_t old, size_t cap)
{
  if (cap > SIZE_MAX / elem)
    return GN_ENOMEM;
  return gni_mem_grow(pp, *(void **)pp ? old * elem : 0, cap * elem);
}

/* The capacity for n elements: cap itself when it holds them, else cap (64
 * when 0) doubled until it does. */
static size_t
grown_cap(size_t cap, size_t n)
{
  if (n > cap) {
    cap = cap ? cap : 64;
    while (cap < n)
      cap *= 2;
  }
  return cap;
}

/* Grow one side's arrays (fields[0 .. nf), capacity *capp) to hold n
 * elements, the optional ones that `has` or the snapshot has; an array
 * newly allocated at the new capacity is fine: its contents are defined by
 * the reader before use. */
static int
reserve(gn_snapshot *s, const array_field *fields, size_t nf, size_t *capp,
        size_t n, unsigned has)
{
  /* fields asked for now must exist at the current capacity too */
  size_t cap = grown_cap(*capp, n);
  unsigned newbits = has & ~s->has, h = has | s->has, optional = 0;
  int all = cap != *capp;
  for (size_t k = 0; k < nf; k++) {
    unsigned bit = fields[k].bit;
    optional |= bit;
    /* an optional field's array holds the old capacity when the snapshot
     * has the field; else its contents are not used (it may be older and
     * smaller) */
    int want = bit ? (h & bit) && (all || (newbits & bit)) : all;
    size_t old = !bit || (s->has & bit) ? *capp : 0;
    if (want && grow(field_ptr(s, &fields[k]), fields[k].elem, old, cap))
      return GN_ENOMEM;
  }
  *capp = cap;
  s->has |= has & optional;
  return GN_OK;
}

int
gn_snapshot_reserve_particles(gn_snapshot *s, size_t n, unsigned has)
{
  return reserve(s, particle_fields, NFIELDS(particle_fields), &s->n_cap, n,
                 has);
}

int
gn_snapshot_reserve_contacts(gn_snapshot *s, size_t m, unsigned has)
{
  return reserve(s, contact_fields, NFIELDS(contact_fields), &s->m_cap, m, has);
}

int
gn_snapshot_add_particle(gn_snapshot *s, long id, const double x[3], double r)
{
  if (s->n == s->n_cap
      && gn_snapshot_reserve_particles(s, s->n + 1, s->has) != GN_OK)
    return GN_ENOMEM;
  size_t k = s->n++;
  s->id[k] = id;
  memcpy(s->x + 3 * k, x, 3 * sizeof *x);
  s->r[k] = r;
  return GN_OK;
}

int
gn_snapshot_add_contact(gn_snapshot *s, size_t i, size_t j, const double f[3])
{
  if (s->m == s->m_cap
      && gn_snapshot_reserve_contacts(s, s->m + 1, s->has) != GN_OK)
    return GN_ENOMEM;
  size_t c = s->m++;
  s->i[c] = i;
  s->j[c] = j;
  memcpy(s->f + 3 * c, f, 3 * sizeof *f);
  return GN_OK;
}

/* ------------------------------------------------------------ id lookup */

static size_t
hash_id(long id, size_t mask)
{
  /* splitmix64 finaliser: ids are often consecutive, spread them */
  uint64_t z = (uint64_t)id + 0x9e3779b97f4a7c15u;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
  z ^= z >> 31;
  return (size_t)z & mask;
}

/* The ids' range [*lo, *lo + *span) is compact enough for a direct table
 * (the readers' rule: at most 4n + 1024 slots); 0 when it is not. */
static int
compact_ids(const gn_snapshot *s, long *lo, size_t *span)
{
  long a = s->id[0], b = s->id[0];
  for (size_t k = 1; k < s->n; k++) {
    a = s->id[k] < a ? s->id[k] : a;
    b = s->id[k] > b ? s->id[k] : b;
  }
  /* in doubles: b - a may overflow a long */
  double d = (double)b - (double)a + 1;
  if (!(d <= 4.0 * (double)s->n + 1024))
    return 0;
  *lo = a;
  *span = (size_t)((unsigned long)b - (unsigned long)a) + 1;
  return 1;
}

/* Room for cap slots of the lookup (a block that holds them is kept). */
static int
lookup_room(gn_snapshot *s, size_t cap)
{
  if (cap > SIZE_MAX / sizeof *s->lookup)
    return GN_ENOMEM;
  void *p = s->lookup;
  if (gni_mem_grow(&p, 0, cap * sizeof *s->lookup) != GN_OK)
    return GN_ENOMEM;
  s->lookup = p;
  return GN_OK;
}

static int
twice(gn_snapshot *s, size_t k, gn_errctx *e)
{
  s->lookup_cap = 0; /* no half-built table is used */
  return gn_error_set(e, GN_EFORMAT, NULL, 0, "particle id %ld appears twice",
                      s->id[k]);
}

int
gn_snapshot_index(gn_snapshot *s, gn_errctx *e)
{
  s->lookup_cap = 0;
  s->lookup_direct = 0;
  long lo = 0;
  size_t span = 0;
  if (s->n > 0 && compact_ids(s, &lo, &span)) {
    if (lookup_room(s, span) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    memset(s->lookup, 0xff, span * sizeof *s->lookup); /* NO_PARTICLE */
    for (size_t k = 0; k < s->n; k++) {
      size_t *q = &s->lookup[(unsigned long)s->id[k] - (unsigned long)lo];
      if (*q != GN_SNAPSHOT_NO_PARTICLE)
        return twice(s, k, e);
      *q = k;
    }
    s->lookup_lo = lo;
    s->lookup_direct = 1;
    s->lookup_cap = span;
    return GN_OK;
  }
  size_t cap = 16;
  while (cap < 2 * s->n)
    cap *= 2;
  if (lookup_room(s, cap) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  for (size_t k = 0; k < cap; k++)
    s->lookup[k] = GN_SNAPSHOT_NO_PARTICLE;
  size_t mask = cap - 1;
  for (size_t k = 0; k < s->n; k++) {
    size_t h = hash_id(s->id[k], mask);
    while (s->lookup[h] != GN_SNAPSHOT_NO_PARTICLE) {
      if (s->id[s->lookup[h]] == s->id[k])
        return twice(s, k, e);
      h = (h + 1) & mask;
    }
    s->lookup[h] = k;
  }
  s->lookup_cap = cap;
  return GN_OK;
}

size_t
gn_snapshot_find(const gn_snapshot *s, long id)
{
  if (!s->lookup || s->lookup_cap == 0)
    return GN_SNAPSHOT_NO_PARTICLE;
  if (s->lookup_direct) {
    if (id < s->lookup_lo)
      return GN_SNAPSHOT_NO_PARTICLE;
    unsigned long k = (unsigned long)id - (unsigned long)s->lookup_lo;
    return k < s->lookup_cap ? s->lookup[k] : GN_SNAPSHOT_NO_PARTICLE;
  }
  size_t mask = s->lookup_cap - 1;
  size_t h = hash_id(id, mask);
  while (s->lookup[h] != GN_SNAPSHOT_NO_PARTICLE) {
    if (s->id[s->lookup[h]] == id)
      return s->lookup[h];
    h = (h + 1) & mask;
  }
  return GN_SNAPSHOT_NO_PARTICLE;
}

/* ----------------------------------------------------------------- copy */

static int
dup_array(void *dstp, const void *src, size_t bytes)
{
  void **dst = dstp;
  *dst = NULL;
  if (!src)
    return GN_OK;
  *dst = malloc(bytes ? bytes : 1);
  if (!*dst)
    return GN_ENOMEM;
  memcpy(*dst, src, bytes);
  return GN_OK;
}

int
gn_snapshot_copy(gn_snapshot *dst, const gn_snapshot *src)
{
  gn_snapshot_free(dst);
  dst->step = src->step;
  dst->time = src->time;
  dst->box = src->box;
  dst->has = src->has;
  dst->n = dst->n_cap = src->n;
  dst->m = dst->m_cap = src->m;
  size_t n = src->n, m = src->m;
  int rc = GN_OK;
  rc |= dup_array(&dst->id, src->id, n * sizeof *src->id);
  rc |= dup_array(&dst->x, src->x, 3 * n * sizeof *src->x);
  rc |= dup_array(&dst->r, src->r, n * sizeof *src->r);
  rc |= dup_array(&dst->v, src->v, 3 * n * sizeof *src->v);
  rc |= dup_array(&dst->omega, src->omega, 3 * n * sizeof *src->omega);
  rc |= dup_array(&dst->mass, src->mass, n * sizeof *src->mass);
  rc |= dup_array(&dst->image, src->image, 3 * n * sizeof *src->image);
  rc |= dup_array(&dst->species, src->species, n * sizeof *src->species);
  rc |= dup_array(&dst->force, src->force, 3 * n * sizeof *src->force);
  rc |= dup_array(&dst->i, src->i, m * sizeof *src->i);
  rc |= dup_array(&dst->j, src->j, m * sizeof *src->j);
  rc |= dup_array(&dst->f, src->f, 3 * m * sizeof *src->f);
  rc |= dup_array(&dst->ft, src->ft, 3 * m * sizeof *src->ft);
  rc |= dup_array(&dst->branch, src->branch, 3 * m * sizeof *src->branch);
  rc |= dup_array(&dst->cpoint, src->cpoint, 3 * m * sizeof *src->cpoint);
  rc |= dup_array(&dst->delta, src->delta, m * sizeof *src->delta);
  rc |= dup_array(&dst->delta_t, src->delta_t, m * sizeof *src->delta_t);
  rc |= dup_array(&dst->normal, src->normal, 3 * m * sizeof *src->normal);
  if (rc != GN_OK) {
    gn_snapshot_free(dst);
    return GN_ENOMEM;
  }
  return GN_OK;
}

int
gn_snapshot_residual(const gn_snapshot *s, const double g[3], double *res,
                     gn_errctx *e)
{
  if (!(s->has & GN_SNAPSHOT_HAS_FORCE))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "snapshot %ld: no per-particle forces (fx fy fz) "
                        "for the external residual",
                        s->step);
  if (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "snapshot %ld: the contacts were not read (no "
                        "--contacts), so the external residual is unknown",
                        s->step);
  int body = g && (g[0] != 0 || g[1] != 0 || g[2] != 0);
  if (body && !(s->has & GN_SNAPSHOT_HAS_MASS))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "snapshot %ld: the gravity needs the particles' "
                        "masses",
                        s->step);
  for (size_t p = 0; p < s->n; p++)
    for (int a = 0; a < 3; a++)
      res[3 * p + a] = s->force[3 * p + a] - (body ? s->mass[p] * g[a] : 0);
  int has_delta = (s->has & GN_SNAPSHOT_HAS_DELTA) != 0;
  for (size_t c = 0; c < s->m; c++) {
    if (has_delta && s->delta[c] < 0)
      continue;
    const double *f = s->f + 3 * c;
    size_t i = s->i[c], j = s->j[c];
    for (int a = 0; a < 3; a++) {
      res[3 * i + a] -= f[a];
      if (j != GN_SNAPSHOT_NO_PARTICLE)
        res[3 * j + a] += f[a];
    }
  }
  return GN_OK;
}
