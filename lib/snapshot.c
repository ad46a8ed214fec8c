/* snapshot.c -- storage of one DEM snapshot (see gn_snapshot.h). */
#include <config.h>

#include <math.h>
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

void
gn_snapshot_free(gn_snapshot *s)
{
  free(s->id);
  free(s->x);
  free(s->r);
  free(s->v);
  free(s->omega);
  free(s->mass);
  free(s->image);
  free(s->species);
  free(s->force);
  free(s->i);
  free(s->j);
  free(s->f);
  free(s->ft);
  free(s->branch);
  free(s->cpoint);
  free(s->delta);
  free(s->delta_t);
  free(s->normal);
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

/* Ensure array *p (present when `want`) holds cap elements (it held old:
 * 0 when it is new).  A field whose array is newly allocated at size cap
 * is fine: its contents are defined by the reader before use. */
#define GROW_IF(want, ptr, elem, old, cap)                                     \
  do {                                                                         \
    if ((want) && grow(&(ptr), (elem), (old), (cap)) != GN_OK)                 \
      return GN_ENOMEM;                                                        \
  } while (0)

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

int
gn_snapshot_reserve_particles(gn_snapshot *s, size_t n, unsigned has)
{
  /* fields asked for now must exist at the current capacity too */
  size_t cap = grown_cap(s->n_cap, n);
  unsigned newbits = has & ~s->has;
  if (cap != s->n_cap || newbits) {
    int all = cap != s->n_cap;
    GROW_IF(all, s->id, sizeof *s->id, s->n_cap, cap);
    GROW_IF(all, s->x, 3 * sizeof *s->x, s->n_cap, cap);
    GROW_IF(all, s->r, sizeof *s->r, s->n_cap, cap);
    unsigned h = has | s->has;
#define WANT(bit) ((h & (bit)) && (all || (newbits & (bit))))
/* an optional field's array holds the old capacity when the snapshot has
 * the field; else its contents are not used (it may be older and smaller) */
#define KEPT(bit, old) ((s->has & (bit)) ? (old) : 0)
    GROW_IF(WANT(GN_SNAPSHOT_HAS_V), s->v, 3 * sizeof *s->v,
            KEPT(GN_SNAPSHOT_HAS_V, s->n_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_OMEGA), s->omega, 3 * sizeof *s->omega,
            KEPT(GN_SNAPSHOT_HAS_OMEGA, s->n_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_MASS), s->mass, sizeof *s->mass,
            KEPT(GN_SNAPSHOT_HAS_MASS, s->n_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_IMAGE), s->image, 3 * sizeof *s->image,
            KEPT(GN_SNAPSHOT_HAS_IMAGE, s->n_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_SPECIES), s->species, sizeof *s->species,
            KEPT(GN_SNAPSHOT_HAS_SPECIES, s->n_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_FORCE), s->force, 3 * sizeof *s->force,
            KEPT(GN_SNAPSHOT_HAS_FORCE, s->n_cap), cap);
#undef WANT
#undef KEPT
    s->n_cap = cap;
  }
  s->has |= has
            & (GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_OMEGA | GN_SNAPSHOT_HAS_MASS
               | GN_SNAPSHOT_HAS_IMAGE | GN_SNAPSHOT_HAS_SPECIES
               | GN_SNAPSHOT_HAS_FORCE);
  return GN_OK;
}

int
gn_snapshot_reserve_contacts(gn_snapshot *s, size_t m, unsigned has)
{
  size_t cap = grown_cap(s->m_cap, m);
  unsigned newbits = has & ~s->has;
  if (cap != s->m_cap || newbits) {
    int all = cap != s->m_cap;
    unsigned h = has | s->has;
#define WANT(bit) ((h & (bit)) && (all || (newbits & (bit))))
#define KEPT(bit, old) ((s->has & (bit)) ? (old) : 0)
    GROW_IF(all, s->i, sizeof *s->i, s->m_cap, cap);
    GROW_IF(all, s->j, sizeof *s->j, s->m_cap, cap);
    GROW_IF(all, s->f, 3 * sizeof *s->f, s->m_cap, cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_FT), s->ft, 3 * sizeof *s->ft,
            KEPT(GN_SNAPSHOT_HAS_FT, s->m_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_BRANCH), s->branch, 3 * sizeof *s->branch,
            KEPT(GN_SNAPSHOT_HAS_BRANCH, s->m_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_CPOINT), s->cpoint, 3 * sizeof *s->cpoint,
            KEPT(GN_SNAPSHOT_HAS_CPOINT, s->m_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_DELTA), s->delta, sizeof *s->delta,
            KEPT(GN_SNAPSHOT_HAS_DELTA, s->m_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_DELTA_T), s->delta_t, sizeof *s->delta_t,
            KEPT(GN_SNAPSHOT_HAS_DELTA_T, s->m_cap), cap);
    GROW_IF(WANT(GN_SNAPSHOT_HAS_NORMAL), s->normal, 3 * sizeof *s->normal,
            KEPT(GN_SNAPSHOT_HAS_NORMAL, s->m_cap), cap);
#undef WANT
#undef KEPT
    s->m_cap = cap;
  }
  s->has |= has
            & (GN_SNAPSHOT_HAS_FT | GN_SNAPSHOT_HAS_BRANCH
               | GN_SNAPSHOT_HAS_CPOINT | GN_SNAPSHOT_HAS_DELTA
               | GN_SNAPSHOT_HAS_DELTA_T | GN_SNAPSHOT_HAS_NORMAL);
  return GN_OK;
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

int
gn_snapshot_index(gn_snapshot *s, gn_errctx *e)
{
  size_t cap = 16;
  while (cap < 2 * s->n)
    cap *= 2;
  if (cap != s->lookup_cap) {
    size_t *t = realloc(s->lookup, cap * sizeof *t);
    if (!t)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    s->lookup = t;
    s->lookup_cap = cap;
  }
  for (size_t k = 0; k < cap; k++)
    s->lookup[k] = GN_SNAPSHOT_NO_PARTICLE;
  size_t mask = cap - 1;
  for (size_t k = 0; k < s->n; k++) {
    size_t h = hash_id(s->id[k], mask);
    while (s->lookup[h] != GN_SNAPSHOT_NO_PARTICLE) {
      if (s->id[s->lookup[h]] == s->id[k])
        return gn_error_set(e, GN_EFORMAT, NULL, 0,
                            "particle id %ld appears twice", s->id[k]);
      h = (h + 1) & mask;
    }
    s->lookup[h] = k;
  }
  return GN_OK;
}

size_t
gn_snapshot_find(const gn_snapshot *s, long id)
{
  if (!s->lookup || s->lookup_cap == 0)
    return GN_SNAPSHOT_NO_PARTICLE;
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
