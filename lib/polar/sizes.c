/* sizes.c -- per-size quantities against the scaled radius (kumar-2014
 * Figs. 4, 9, 13; Eq. 14 per-radius fabric; the C(r) theory with Eq. 7),
 * gn_polar.h.
 */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_state.h>
#include <granum/gn_polar.h>
#include <granum/gn_poly.h>
#include <granum/gn_tensor.h>

void
gn_polar_sizes_free(gn_polar_sizes *z)
{
  free(z->cls);
  free(z->gone);
  memset(z, 0, sizeof *z);
}

static size_t
class_of(const gn_polar_sizes *z, double r)
{
  if (!(z->rmax > z->rmin))
    return 0;
  double u = (r - z->rmin) / (z->rmax - z->rmin);
  size_t b = u > 0 ? (size_t)(u * (double)z->nbins) : 0;
  return b < z->nbins ? b : z->nbins - 1;
}

/* one end of a contact at particle p: counts, overlap and Eq. 14 sum
 * (vsum: the class's sum of V_p n n, 6 components in F) */
static void
add_end(gn_polar_sizes *z, const gn_snapshot *s, size_t p, int both4,
        const double n[3], double delta, double *dsum, size_t *dn)
{
  size_t b = class_of(z, s->r[p]);
  gn_polar_size_class *c = &z->cls[b];
  double vp = 4.0 / 3.0 * M_PI * s->r[p] * s->r[p] * s->r[p];
  c->C += 1.0;
  if (both4 && !z->gone[p])
    c->Cstar += 1.0;
  if (isfinite(delta)) {
    dsum[b] += delta;
    dn[b]++;
  }
  c->F[0] += vp * n[0] * n[0];
  c->F[1] += vp * n[1] * n[1];
  c->F[2] += vp * n[2] * n[2];
  c->F[3] += vp * n[0] * n[1];
  c->F[4] += vp * n[0] * n[2];
  c->F[5] += vp * n[1] * n[2];
}

int
gn_polar_sizes_compute(gn_polar_sizes *z, const gn_snapshot *s, size_t nbins,
                       int cmin, gn_state_work *w, gn_errctx *e)
{
  if (nbins < 1 || nbins > ((size_t)1 << 24) || cmin < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "bad size classes or cmin");
  if (z->nbins != nbins) {
    free(z->cls);
    z->cls = NULL;
  }
  z->nbins = nbins;
  z->cmin = cmin;
  z->flags = 0;
  if (!z->cls && !(z->cls = calloc(nbins, sizeof *z->cls)))
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (z->gone_cap < s->n) {
    unsigned char *g = realloc(z->gone, s->n ? s->n : 1);
    if (!g)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    z->gone = g;
    z->gone_cap = s->n;
  }
  memset(z->cls, 0, nbins * sizeof *z->cls);
  double *dsum = calloc(nbins, sizeof *dsum), *vol = calloc(nbins, sizeof *vol);
  size_t *dn = calloc(nbins, sizeof *dn);
  if (!dsum || !vol || !dn) {
    free(dsum);
    free(vol);
    free(dn);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  z->rmin = INFINITY;
  z->rmax = -INFINITY;
  double rs = 0, vtot = 0;
  for (size_t p = 0; p < s->n; p++) {
    z->rmin = fmin(z->rmin, s->r[p]);
    z->rmax = fmax(z->rmax, s->r[p]);
    rs += s->r[p];
  }
  z->rmean = s->n ? rs / (double)s->n : NAN;
  if (!(z->rmax > z->rmin))
    z->flags |= GN_POLAR_FLAG_NOT_DEFINED;
  double n4 = 0, m4 = 0;
  int st = s->n ? gn_state_rattlers(s, cmin, z->single_pass != 0, w, z->gone,
                                    &n4, &m4, e)
                : GN_OK;
  if (st != GN_OK)
    goto out;
  z->Cstar = n4 > 0 ? m4 / n4 : NAN;
  for (size_t p = 0; p < s->n; p++) {
    size_t b = class_of(z, s->r[p]);
    double vp = 4.0 / 3.0 * M_PI * s->r[p] * s->r[p] * s->r[p];
    z->cls[b].N++;
    z->cls[b].N4 += !z->gone[p];
    z->cls[b].r += s->r[p];
    vol[b] += vp;
    vtot += vp;
  }
  for (size_t k = 0; k < s->m; k++) {
    double n[3], fn, ft;
    int open;
    if (!gn_polar_contact(s, k, n, &fn, &ft, &open))
      continue;
    size_t i = s->i[k], j = s->j[k];
    int wall = j == GN_SNAPSHOT_NO_PARTICLE;
    int both4 = !z->gone[i] && (wall || !z->gone[j]);
    double delta = NAN;
    if (s->has & GN_SNAPSHOT_HAS_DELTA)
      delta = s->delta[k];
    else if (!wall) {
      double l[3];
      gn_state_branch(s, k, l);
      delta = s->r[i] + s->r[j] - sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
    }
    add_end(z, s, i, both4, n, delta, dsum, dn);
    if (!wall)
      add_end(z, s, j, both4, n, delta, dsum, dn);
  }
  /* the theory curve: cs from C* and Eq. 7 */
  gn_poly_dist d;
  gn_result cr;
  z->cs = NAN;
  if (isfinite(z->Cstar) && z->rmean > 0
      && gn_poly_uniform(&d, z->rmean, z->rmax / z->rmin) == GN_OK
      && gn_poly_coord_e(&d, 1.0, 1e-10, &cr) == GN_OK && cr.val > 0)
    z->cs = z->Cstar / cr.val;
  double V = gn_box_volume(&s->box);
  for (size_t b = 0; b < nbins; b++) {
    gn_polar_size_class *c = &z->cls[b];
    double B = (double)nbins;
    c->rsc_lo = (double)b / B;
    c->rsc_hi = (double)(b + 1) / B;
    c->rsc = (b + 0.5) / B;
    c->delta_r = dn[b] ? dsum[b] / (double)dn[b] / z->rmean : NAN;
    if (c->N == 0) {
      c->r = c->C = c->Cstar = c->Fv = c->Fdev = c->C_theory = NAN;
      for (int q = 0; q < 6; q++)
        c->F[q] = NAN;
      c->flags |= GN_POLAR_FLAG_NO_CONTACTS;
      continue;
    }
    c->r /= (double)c->N;
    c->C /= (double)c->N;
    c->Cstar = c->N4 ? c->Cstar / (double)c->N4 : NAN;
    /* Eq. 14: F(r) = (1/V)(sum V^P / sum V_r) sum_{P in r} V^P sum n n */
    double scale = vtot / (V * vol[b]);
    for (int q = 0; q < 6; q++)
      c->F[q] *= scale;
    c->Fv = c->F[0] + c->F[1] + c->F[2];
    gn_tensor_decomp td;
    c->Fdev = gn_tensor_decompose(c->F, NULL, &td) == GN_OK ? td.sdev : NAN;
    c->C_theory = gn_poly_coord_r(c->r, z->rmean, z->cs);
  }
out:
  free(dsum);
  free(vol);
  free(dn);
  return st;
}
