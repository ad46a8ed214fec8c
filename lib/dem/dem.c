/* dem.c -- granum's reference DEM kernel (gn_dem.h): contact laws, velocity
 * Verlet in a periodic deformable orthogonal box, Verlet list from a cell
 * list, deformation stages, observables and snapshots. */
#include <config.h>

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <granum/gn_dem.h>
#include "core/util_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

struct gn_dem {
  gn_dem_params p;
  size_t n;
  int friction; /* mu > 0: tangential forces, history, rotation */
  double L[3];
  double *x, *v, *f, *r, *m; /* 3n, 3n, 3n, n, n */
  double *om, *tq, *inertia; /* 3n, 3n, n (friction only) */
  double *vp, *omp;          /* velocities used by the forces */
  double *du;                /* fluctuating displacement since build */
  double rmin, rmax, skin;   /* skin in length units */
  long step;
  double time, dt;
  /* neighbour list: pairs (i, nb_j[k]) for k in nb_start[i]..nb_start[i+1] */
  size_t *nb_start, *nb_j, nb_cap, npairs;
  double *pfn;      /* normal force of each pair at the last evaluation */
  double *xi, *pft; /* tangential spring and force, 3 per pair (friction) */
  size_t *old_start, *old_j, old_cap;
  double *old_xi;
  double Lbuild[3];
  long rebuilds;
  size_t *cell_head, *cell_next, cell_cap;
  /* the deformation stage */
  gn_dem_shape shape;
  double L0[3], L1[3], t0, D;
  double Edot[3]; /* diagonal strain rate dL/dt / L */
  /* from the last force evaluation */
  size_t ncontact, nslide;
};

int
gn_dem_model_parse(const char *name, gn_dem_model *m)
{
  if (name && strcmp(name, "linear") == 0)
    *m = GN_DEM_MODEL_LINEAR;
  else if (name && strcmp(name, "hertz") == 0)
    *m = GN_DEM_MODEL_HERTZ;
  else
    return GN_EINVAL;
  return GN_OK;
}

const char *
gn_dem_model_name(gn_dem_model m)
{
  return m == GN_DEM_MODEL_HERTZ ? "hertz" : "linear";
}

void
gn_dem_params_init(gn_dem_params *p)
{
  memset(p, 0, sizeof *p);
  p->model = GN_DEM_MODEL_LINEAR;
  p->kn = 1e5;
  p->gn = 0;
  p->kt = -1;
  p->gt = -1;
  p->mu = 0;
  p->density = 2000;
  p->dt = 0;
  p->dt_factor = 0.02;
  p->hertz_overlap = 0.01;
  p->skin = 0.3;
  p->lammps = 0;
}

int
gn_dem_viscosity_for_restitution(double kn, double mstar, double e, double *gn)
{
  if (!(kn > 0) || !(mstar > 0) || !(e > 0 && e <= 1) || !isfinite(kn)
      || !isfinite(mstar))
    return GN_EDOM;
  double le = log(e);
  *gn = -2.0 * le * sqrt(mstar * kn / (M_PI * M_PI + le * le));
  return GN_OK;
}

int
gn_dem_contact_time(const gn_dem_params *p, double mstar, double rstar,
                    double *tc)
{
  if (!(mstar > 0) || !(rstar > 0) || !(p->kn > 0))
    return GN_EDOM;
  if (p->model == GN_DEM_MODEL_LINEAR) {
    double eta = p->gn / (2.0 * mstar);
    double w2 = p->kn / mstar - eta * eta;
    if (!(w2 > 0))
      return GN_EDOM; /* overdamped: no rebound */
    *tc = M_PI / sqrt(w2);
  } else {
    double de = p->hertz_overlap * 2.0 * rstar;
    if (!(de > 0))
      return GN_EDOM;
    double keff = 1.5 * p->kn * sqrt(rstar * de);
    *tc = M_PI * sqrt(mstar / keff);
  }
  return GN_OK;
}

/* The contact law (gn_dem.h). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
contact_law(const gn_dem_params *p, int friction, const double n[3],
            double delta, const double u[3], const double uh[3], double rstar,
            double dt, double xi[3], double *f_n, double ft[3], int *sliding)
{
  /* dt = 0: evaluate without advancing the spring (the forces at t = 0).
   * u: the relative velocity for the dashpots (predicted at t + dt); uh:
   * that over the step, v(t + dt/2), for the spring's stretch, so that the
   * spring moves with the positions (a stretch by the predicted velocity
   * is an error of order dt: a sticking contact does not conserve
   * energy) */
  double vn = gn_dot3(u, n);
  double s = p->model == GN_DEM_MODEL_HERTZ ? sqrt(rstar * delta) : 1.0;
  *f_n = s * (p->kn * delta - p->gn * vn); /* delta' = -vn */
  *sliding = 0;
  if (!friction) {
    ft[0] = ft[1] = ft[2] = 0;
    return;
  }
  double vt[3] = { u[0] - vn * n[0], u[1] - vn * n[1], u[2] - vn * n[2] };
  double vhn = gn_dot3(uh, n);
  double vh[3] = { uh[0] - vhn * n[0], uh[1] - vhn * n[1], uh[2] - vhn * n[2] };
  /* the contact plane turned since the last step: bring the spring back
   * into it, keeping its length (a plain projection would shorten it by
   * cos of the angle turned every step, a loss of order dt that does not
   * vanish over a rolling contact's life), then stretch it by v_t dt;
   * lammps = 1 projects only, as gran/hooke/history does */
  double x2 = gn_dot3(xi, xi);
  if (x2 > 0) {
    double xn = gn_dot3(xi, n);
    for (int a = 0; a < 3; a++)
      xi[a] -= xn * n[a];
    double p2 = gn_dot3(xi, xi);
    double sc = p->lammps ? 1.0 : p2 > 0 ? sqrt(x2 / p2) : 0.0;
    for (int a = 0; a < 3; a++)
      xi[a] = xi[a] * sc + vh[a] * dt;
  } else {
    for (int a = 0; a < 3; a++)
      xi[a] = vh[a] * dt;
  }
  double kt = s * p->kt, gt = s * p->gt;
  for (int a = 0; a < 3; a++)
    ft[a] = -(kt * xi[a] + gt * vt[a]);
  double ftm = sqrt(gn_dot3(ft, ft));
  double lim = p->mu * fabs(*f_n);
  if (ftm > lim && p->lammps && gn_dot3(xi, xi) == 0) {
    /* LAMMPS gran/hooke/history: no spring yet, the dashpot alone over
     * the limit gives no tangential force */
    ft[0] = ft[1] = ft[2] = 0;
    *sliding = 1;
  } else if (ftm > lim) {
    double sc = ftm > 0 ? lim / ftm : 0.0;
    double ikt = kt > 0 ? 1.0 / kt : 0.0;
    for (int a = 0; a < 3; a++) {
      ft[a] *= sc;
      xi[a] = -(ft[a] + gt * vt[a]) * ikt;
    }
    *sliding = 1;
  }
}

static void
resolve_params(gn_dem_params *p)
{
  if (p->kt < 0)
    p->kt = 0.2 * p->kn;
  if (p->gt < 0)
    p->gt = 0.2 * p->gn;
}

void
gn_dem_contact_force(const gn_dem_params *p, const double n[3], double delta,
                     const double u_rel[3], double rstar, double dt,
                     double xi[3], double *f_n, double ft[3], int *sliding)
{
  gn_dem_params q = *p;
  resolve_params(&q);
  double dummy[3] = { 0, 0, 0 };
  contact_law(&q, q.mu > 0, n, delta, u_rel, u_rel, rstar, dt, xi ? xi : dummy,
              f_n, ft, sliding);
}

int
gn_dem_radii_uniform(size_t n, double rmean, double w, unsigned long seed,
                     double *r)
{
  if (!(rmean > 0) || !(w >= 1) || !isfinite(rmean) || !isfinite(w))
    return GN_EDOM;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!rng)
    return GN_ENOMEM;
  gsl_rng_set(rng, seed);
  double rmin = 2.0 * rmean / (1.0 + w), rmax = w * rmin;
  for (size_t k = 0; k < n; k++)
    r[k] = w == 1 ? rmean : rmin + (rmax - rmin) * gsl_rng_uniform(rng);
  gsl_rng_free(rng);
  return GN_OK;
}

/* ------------------------------------------------------------ geometry */

static inline double
min_image(double d, double L)
{
  if (d > 0.5 * L)
    d -= L;
  else if (d < -0.5 * L)
    d += L;
  return d;
}

static inline double
wrap(double x, double L)
{
  if (x >= L || x < 0) {
    x -= floor(x / L) * L;
    if (x >= L || x < 0)
      x = 0;
  }
  return x;
}

/* The branch vector l = x_i - x_j by minimum image in the box L; returns
 * |l|^2.  x and L are passed (not d) so that the hot loops can keep them
 * in registers across their stores to d's arrays. */
static inline double
branch(const double *x, const double L[3], size_t i, size_t j, double l[3])
{
  const double *xi = x + 3 * i, *xj = x + 3 * j;
  /* written out: GCC -O2 keeps a loop over a (6% of a frictionless run) */
  l[0] = min_image(xi[0] - xj[0], L[0]);
  l[1] = min_image(xi[1] - xj[1], L[1]);
  l[2] = min_image(xi[2] - xj[2], L[2]);
  return gn_dot3(l, l);
}

/* Box path of the current stage at time t (since the stage began). */
static void
path(const gn_dem *d, double t, double L[3], double Ldot[3])
{
  double D = d->D;
  for (int a = 0; a < 3; a++) {
    double L0 = d->L0[a], L1 = d->L1[a];
    switch (d->shape) {
    case GN_DEM_SHAPE_RATE:
      if (t >= D || L0 == L1) {
        L[a] = t >= D ? L1 : L0;
        Ldot[a] = 0;
      } else {
        double rate = log(L1 / L0) / D;
        L[a] = L0 * exp(rate * t);
        Ldot[a] = rate * L[a];
      }
      break;
    case GN_DEM_SHAPE_COSINE:
      if (t >= D) {
        L[a] = L1;
        Ldot[a] = 0;
      } else {
        L[a] = L1 + 0.5 * (L0 - L1) * (1 + cos(M_PI * t / D));
        Ldot[a] = -0.5 * (L0 - L1) * (M_PI / D) * sin(M_PI * t / D);
      }
      break;
    case GN_DEM_SHAPE_CYCLE:
      if (t >= D) {
        L[a] = L0;
        Ldot[a] = 0;
      } else {
        L[a] = L1 + 0.5 * (L0 - L1) * (1 + cos(2 * M_PI * t / D));
        Ldot[a] = -0.5 * (L0 - L1) * (2 * M_PI / D) * sin(2 * M_PI * t / D);
      }
      break;
    default:
      L[a] = L0;
      Ldot[a] = 0;
      break;
    }
  }
}

/* ------------------------------------------------------ neighbour list */

static int
reserve_pairs(gn_dem *d, size_t cap)
{
  if (cap <= d->nb_cap)
    return GN_OK;
  size_t nc = d->nb_cap ? d->nb_cap : 256;
  while (nc < cap)
    nc *= 2;
  size_t *j = realloc(d->nb_j, nc * sizeof *j);
  if (!j)
    return GN_ENOMEM;
  d->nb_j = j;
  double *fn = realloc(d->pfn, nc * sizeof *fn);
  if (!fn)
    return GN_ENOMEM;
  d->pfn = fn;
  if (d->friction) {
    double *xi = realloc(d->xi, 3 * nc * sizeof *xi);
    if (!xi)
      return GN_ENOMEM;
    d->xi = xi;
    double *pft = realloc(d->pft, 3 * nc * sizeof *pft);
    if (!pft)
      return GN_ENOMEM;
    d->pft = pft;
  }
  d->nb_cap = nc;
  return GN_OK;
}

static double
cut_max(const gn_dem *d)
{
  return 2.0 * d->rmax + d->skin;
}

/* Append pair (i, j) when within r_i + r_j + skin. */
static inline int
try_pair(gn_dem *d, size_t i, size_t j)
{
  double l[3];
  double c = d->r[i] + d->r[j] + d->skin;
  if (branch(d->x, d->L, i, j, l) >= c * c)
    return GN_OK;
  if (d->npairs == d->nb_cap && reserve_pairs(d, d->npairs + 1) != GN_OK)
    return GN_ENOMEM;
  d->nb_j[d->npairs++] = j;
  return GN_OK;
}

static int
build_list(gn_dem *d, gn_errctx *e)
{
  double cut = cut_max(d);
  for (int a = 0; a < 3; a++)
    if (!(d->L[a] >= 2.0 * cut))
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "box length %.6g along %c is below 2 (2 r_max + "
                          "skin) = %.6g",
                          d->L[a], "xyz"[a], 2.0 * cut);
  size_t n = d->n;
  /* keep the old list for the tangential history */
  if (d->friction) {
    size_t *ts = d->old_start;
    d->old_start = d->nb_start;
    d->nb_start = ts;
    if (d->old_cap < d->nb_cap) {
      size_t *oj = realloc(d->old_j, d->nb_cap * sizeof *oj);
      double *ox = realloc(d->old_xi, 3 * d->nb_cap * sizeof *ox);
      if (oj)
        d->old_j = oj;
      if (ox)
        d->old_xi = ox;
      if (!oj || !ox)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      d->old_cap = d->nb_cap;
    }
    if (d->rebuilds > 0) {
      memcpy(d->old_j, d->nb_j, d->npairs * sizeof *d->old_j);
      memcpy(d->old_xi, d->xi, 3 * d->npairs * sizeof *d->old_xi);
    } else {
      for (size_t i = 0; i <= n; i++)
        d->old_start[i] = 0;
    }
  }
  d->npairs = 0;
  size_t nc[3];
  int brute = 0;
  for (int a = 0; a < 3; a++) {
    double q = floor(d->L[a] / cut);
    nc[a] = q > 1000 ? 1000 : (size_t)q;
    if (nc[a] < 3)
      brute = 1;
  }
  if (!brute && nc[0] * nc[1] * nc[2] > 4 * n + 64) {
    /* a dilute gas: fewer, larger cells (still >= cut) */
    while (nc[0] * nc[1] * nc[2] > 4 * n + 64 && nc[0] > 3 && nc[1] > 3
           && nc[2] > 3) {
      nc[0]--, nc[1]--, nc[2]--;
    }
  }
  if (brute) {
    for (size_t i = 0; i < n; i++) {
      d->nb_start[i] = d->npairs;
      for (size_t j = i + 1; j < n; j++)
        if (try_pair(d, i, j) != GN_OK)
          return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    }
  } else {
    size_t ncell = nc[0] * nc[1] * nc[2];
    if (ncell > d->cell_cap) {
      size_t *h = realloc(d->cell_head, ncell * sizeof *h);
      if (!h)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      d->cell_head = h;
      d->cell_cap = ncell;
    }
    for (size_t c = 0; c < ncell; c++)
      d->cell_head[c] = SIZE_MAX;
    for (size_t i = n; i-- > 0;) {
      size_t ci[3];
      for (int a = 0; a < 3; a++) {
        size_t q = (size_t)(d->x[3 * i + a] / d->L[a] * (double)nc[a]);
        ci[a] = q >= nc[a] ? nc[a] - 1 : q;
      }
      size_t c = ci[0] + nc[0] * (ci[1] + nc[1] * ci[2]);
      d->cell_next[i] = d->cell_head[c];
      d->cell_head[c] = i;
    }
    for (size_t i = 0; i < n; i++) {
      d->nb_start[i] = d->npairs;
      size_t ci[3];
      for (int a = 0; a < 3; a++) {
        size_t q = (size_t)(d->x[3 * i + a] / d->L[a] * (double)nc[a]);
        ci[a] = q >= nc[a] ? nc[a] - 1 : q;
      }
      for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
          for (int dx = -1; dx <= 1; dx++) {
            size_t cx = (ci[0] + nc[0] + (size_t)(long)dx) % nc[0];
            size_t cy = (ci[1] + nc[1] + (size_t)(long)dy) % nc[1];
            size_t cz = (ci[2] + nc[2] + (size_t)(long)dz) % nc[2];
            size_t c = cx + nc[0] * (cy + nc[1] * cz);
            for (size_t j = d->cell_head[c]; j != SIZE_MAX; j = d->cell_next[j])
              if (j > i && try_pair(d, i, j) != GN_OK)
                return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
          }
    }
  }
  d->nb_start[n] = d->npairs;
  if (d->friction) {
    /* carry the springs of the pairs that stay in the list */
    for (size_t i = 0; i < n; i++)
      for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
        size_t j = d->nb_j[k];
        double *xk = d->xi + 3 * k;
        xk[0] = xk[1] = xk[2] = 0;
        for (size_t q = d->old_start[i]; q < d->old_start[i + 1]; q++)
          if (d->old_j[q] == j) {
            memcpy(xk, d->old_xi + 3 * q, 3 * sizeof *xk);
            break;
          }
      }
  }
  for (size_t k = 0; k < 3 * n; k++)
    d->du[k] = 0;
  memcpy(d->Lbuild, d->L, sizeof d->L);
  d->rebuilds++;
  return GN_OK;
}

/* ------------------------------------------------------------- forces */

/* The forces; the tangential springs advance by v_t dt unless setup = 1
 * (the forces of the initial state, as LAMMPS's setup does). */
static void
forces(gn_dem *d, int setup)
{
  size_t n = d->n;
  const gn_dem_params *p = &d->p;
  int fr = d->friction;
  memset(d->f, 0, 3 * n * sizeof *d->f);
  if (fr)
    memset(d->tq, 0, 3 * n * sizeof *d->tq);
  size_t nc = 0, nsl = 0;
  const double *x = d->x, *vp = d->vp, *r = d->r;
  const double L[3] = { d->L[0], d->L[1], d->L[2] };
  double dt = setup ? 0.0 : d->dt;
  for (size_t i = 0; i < n; i++) {
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      size_t j = d->nb_j[k];
      double l[3];
      double d2 = branch(x, L, i, j, l);
      double rs = r[i] + r[j];
      if (d2 >= rs * rs) {
        d->pfn[k] = 0;
        if (fr) {
          double *h = d->xi + 3 * k;
          h[0] = h[1] = h[2] = 0;
          d->pft[3 * k] = d->pft[3 * k + 1] = d->pft[3 * k + 2] = 0;
        }
        continue;
      }
      double dist = sqrt(d2);
      double idist = 1.0 / dist;
      double nv[3] = { l[0] * idist, l[1] * idist, l[2] * idist };
      double delta = rs - dist;
      double u[3];
      for (int a = 0; a < 3; a++)
        u[a] = vp[3 * i + a] - vp[3 * j + a] + d->Edot[a] * l[a];
      double ai = r[i], aj = r[j];
      double uh[3] = { u[0], u[1], u[2] };
      if (fr) {
        if (!p->lammps) {
          ai -= 0.5 * delta;
          aj -= 0.5 * delta;
        }
        const double *oi = d->omp + 3 * i, *oj = d->omp + 3 * j;
        double w[3] = { ai * oi[0] + aj * oj[0], ai * oi[1] + aj * oj[1],
                        ai * oi[2] + aj * oj[2] };
        double wn[3];
        gn_cross3(w, nv, wn);
        for (int a = 0; a < 3; a++)
          u[a] -= wn[a];
        if (p->lammps || dt == 0) { /* vp = v, or no stretch */
          memcpy(uh, u, sizeof uh);
        } else { /* the spring stretches with v(t + dt/2) (contact_law) */
          const double *hi = d->om + 3 * i, *hj = d->om + 3 * j;
          double wh[3] = { ai * hi[0] + aj * hj[0], ai * hi[1] + aj * hj[1],
                           ai * hi[2] + aj * hj[2] };
          gn_cross3(wh, nv, wn);
          for (int a = 0; a < 3; a++)
            uh[a]
                = d->v[3 * i + a] - d->v[3 * j + a] + d->Edot[a] * l[a] - wn[a];
        }
      }
      double rstar = p->model == GN_DEM_MODEL_HERTZ ? r[i] * r[j] / rs : 0.0;
      double fnm, ft[3];
      int sl;
      contact_law(p, fr, nv, delta, u, uh, rstar, dt, fr ? d->xi + 3 * k : NULL,
                  &fnm, ft, &sl);
      double F[3]
          = { fnm * nv[0] + ft[0], fnm * nv[1] + ft[1], fnm * nv[2] + ft[2] };
      for (int a = 0; a < 3; a++) {
        d->f[3 * i + a] += F[a];
        d->f[3 * j + a] -= F[a];
      }
      d->pfn[k] = fnm;
      if (fr) {
        memcpy(d->pft + 3 * k, ft, 3 * sizeof *ft);
        double t[3];
        gn_cross3(nv, ft, t); /* n x ft */
        for (int a = 0; a < 3; a++) {
          d->tq[3 * i + a] -= ai * t[a];
          d->tq[3 * j + a] -= aj * t[a];
        }
        nsl += (size_t)sl;
      }
      nc++;
    }
  }
  if (p->gb > 0)
    for (size_t k = 0; k < 3 * n; k++)
      d->f[k] -= p->gb * vp[k];
  if (fr && p->gbr > 0)
    for (size_t k = 0; k < 3 * n; k++)
      d->tq[k] -= p->gbr * d->omp[k];
  d->ncontact = nc;
  d->nslide = nsl;
}

/* Contact stress sum, elastic energy and overlaps from the forces of the
 * last evaluation (kept per pair), only when observed: the hot loop does
 * not carry them. */
static void
contact_sums(const gn_dem *d, double S[9], double *epot, double *maxov,
             double *sumov)
{
  const gn_dem_params *p = &d->p;
  memset(S, 0, 9 * sizeof *S);
  *epot = *maxov = *sumov = 0;
  for (size_t i = 0; i < d->n; i++)
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      size_t j = d->nb_j[k];
      double l[3];
      double d2 = branch(d->x, d->L, i, j, l);
      double rs = d->r[i] + d->r[j];
      if (d2 >= rs * rs)
        continue;
      double dist = sqrt(d2), delta = rs - dist;
      double F[3];
      for (int a = 0; a < 3; a++)
        F[a] = d->pfn[k] * l[a] / dist + (d->friction ? d->pft[3 * k + a] : 0);
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          S[3 * a + b] += F[a] * l[b];
      double s = 1.0;
      if (p->model == GN_DEM_MODEL_HERTZ) {
        s = sqrt(d->r[i] * d->r[j] / rs * delta);
        *epot += 0.4 * p->kn * s * delta * delta;
      } else {
        *epot += 0.5 * p->kn * delta * delta;
      }
      if (d->friction) {
        const double *h = d->xi + 3 * k;
        *epot += 0.5 * s * p->kt * gn_dot3(h, h);
      }
      *sumov += delta;
      if (delta > *maxov)
        *maxov = delta;
    }
}

static void
predict(gn_dem *d)
{
  size_t n = d->n;
  double h = d->p.lammps ? 0.0 : 0.5 * d->dt;
  for (size_t i = 0; i < n; i++) {
    double im = h / d->m[i];
    for (int a = 0; a < 3; a++)
      d->vp[3 * i + a] = d->v[3 * i + a] + im * d->f[3 * i + a];
    if (d->friction) {
      double ii = h / d->inertia[i];
      for (int a = 0; a < 3; a++)
        d->omp[3 * i + a] = d->om[3 * i + a] + ii * d->tq[3 * i + a];
    }
  }
}

/* ------------------------------------------------------------- create */

void
gn_dem_free(gn_dem **dp)
{
  if (!dp || !*dp)
    return;
  gn_dem *d = *dp;
  free(d->x);
  free(d->v);
  free(d->f);
  free(d->r);
  free(d->m);
  free(d->om);
  free(d->tq);
  free(d->inertia);
  free(d->vp);
  free(d->omp);
  free(d->du);
  free(d->nb_start);
  free(d->nb_j);
  free(d->pfn);
  free(d->xi);
  free(d->pft);
  free(d->old_start);
  free(d->old_j);
  free(d->old_xi);
  free(d->cell_head);
  free(d->cell_next);
  free(d);
  *dp = NULL;
}

static int
check_params(const gn_dem_params *p, gn_errctx *e)
{
#define BAD(cond, what)                                                        \
  if (cond)                                                                    \
  return gn_error_set(e, GN_EINVAL, NULL, 0, "%s", what)
  BAD(p->model != GN_DEM_MODEL_LINEAR && p->model != GN_DEM_MODEL_HERTZ,
      "unknown model");
  BAD(!(p->kn > 0) || !isfinite(p->kn), "k_n must be positive");
  BAD(!(p->gn >= 0) || !isfinite(p->gn), "g_n must be >= 0");
  BAD(!(p->kt >= 0) || !isfinite(p->kt), "k_t must be >= 0");
  BAD(!(p->gt >= 0) || !isfinite(p->gt), "g_t must be >= 0");
  BAD(!(p->mu >= 0) || !isfinite(p->mu), "mu must be >= 0");
  BAD(!(p->gb >= 0) || !isfinite(p->gb), "g_b must be >= 0");
  BAD(!(p->gbr >= 0) || !isfinite(p->gbr), "g_br must be >= 0");
  BAD(!(p->density > 0) || !isfinite(p->density), "density must be positive");
  BAD(!(p->dt >= 0) || !isfinite(p->dt), "dt must be >= 0");
  BAD(!(p->dt_factor > 0 && p->dt_factor <= 0.5), "dt_factor not in (0, 0.5]");
  BAD(!(p->skin > 0) || !isfinite(p->skin), "skin must be positive");
  BAD(p->model == GN_DEM_MODEL_HERTZ
          && !(p->hertz_overlap > 0 && p->hertz_overlap < 1),
      "hertz_overlap not in (0, 1)");
#undef BAD
  return GN_OK;
}

#define ALLOC(ptr, count)                                                      \
  do {                                                                         \
    (ptr) = calloc((count) > 0 ? (count) : 1, sizeof *(ptr));                  \
    if (!(ptr)) {                                                              \
      gn_dem_free(&d);                                                         \
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");             \
    }                                                                          \
  } while (0)

int
gn_dem_create(gn_dem **dp, const gn_dem_params *pin, size_t n,
              const double L[3], const double *x, const double *r,
              const double *v, const double *omega, gn_errctx *e)
{
  *dp = NULL;
  gn_dem_params p = *pin;
  resolve_params(&p);
  int rc = check_params(&p, e);
  if (rc != GN_OK)
    return rc;
  if (n < 1 || n > SIZE_MAX / 64)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "no particles");
  for (int a = 0; a < 3; a++)
    if (!(L[a] > 0) || !isfinite(L[a]))
      return gn_error_set(e, GN_EINVAL, NULL, 0, "box lengths must be > 0");
  gn_dem *d = calloc(1, sizeof *d);
  if (!d)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  d->p = p;
  d->n = n;
  d->friction = p.mu > 0;
  memcpy(d->L, L, sizeof d->L);
  ALLOC(d->x, 3 * n);
  ALLOC(d->v, 3 * n);
  ALLOC(d->f, 3 * n);
  ALLOC(d->vp, 3 * n);
  ALLOC(d->du, 3 * n);
  ALLOC(d->r, n);
  ALLOC(d->m, n);
  ALLOC(d->nb_start, n + 1);
  ALLOC(d->old_start, n + 1);
  ALLOC(d->cell_next, n);
  if (d->friction) {
    ALLOC(d->om, 3 * n);
    ALLOC(d->omp, 3 * n);
    ALLOC(d->tq, 3 * n);
    ALLOC(d->inertia, n);
  }
  d->rmin = INFINITY;
  d->rmax = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(r[i] > 0) || !isfinite(r[i])) {
      gn_dem_free(&d);
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "radius of particle %zu is not positive", i);
    }
    d->r[i] = r[i];
    d->m[i] = p.density * 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    if (d->friction)
      d->inertia[i] = 0.4 * d->m[i] * r[i] * r[i];
    if (r[i] < d->rmin)
      d->rmin = r[i];
    if (r[i] > d->rmax)
      d->rmax = r[i];
    for (int a = 0; a < 3; a++) {
      if (!isfinite(x[3 * i + a]) || (v && !isfinite(v[3 * i + a]))) {
        gn_dem_free(&d);
        return gn_error_set(e, GN_EINVAL, NULL, 0,
                            "particle %zu: non-finite position or velocity", i);
      }
      d->x[3 * i + a] = wrap(x[3 * i + a], L[a]);
      d->v[3 * i + a] = v ? v[3 * i + a] : 0.0;
      if (d->friction)
        d->om[3 * i + a] = omega ? omega[3 * i + a] : 0.0;
    }
  }
  d->skin = p.skin * d->rmin;
  if (p.dt > 0) {
    d->dt = p.dt;
  } else {
    double mmin = p.density * 4.0 / 3.0 * M_PI * pow(d->rmin, 3);
    double tc;
    if (gn_dem_contact_time(&p, 0.5 * mmin, 0.5 * d->rmin, &tc) != GN_OK) {
      gn_dem_free(&d);
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "no contact duration (overdamped: g_n >= 2 sqrt(m* "
                          "k_n) for the smallest pair)");
    }
    d->dt = p.dt_factor * tc;
  }
  d->shape = GN_DEM_SHAPE_HOLD;
  memcpy(d->L0, L, sizeof d->L0);
  memcpy(d->L1, L, sizeof d->L1);
  if ((rc = build_list(d, e)) != GN_OK) {
    gn_dem_free(&d);
    return rc;
  }
  predict(d); /* f = 0 so far: vp = v */
  forces(d, 1);
  *dp = d;
  return GN_OK;
}

int
gn_dem_create_gas(gn_dem **dp, const gn_dem_params *p, const gn_dem_gas *g,
                  gn_errctx *e)
{
  *dp = NULL;
  size_t n = g->n;
  if (n < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "no particles");
  if (!(g->nu0 > 0 && g->nu0 < M_PI / 6) || !(g->vrms >= 0)
      || !isfinite(g->vrms))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "gas volume fraction not in (0, pi/6) or bad vrms");
  double *r = malloc(n * sizeof *r), *x = malloc(3 * n * sizeof *x),
         *v = malloc(3 * n * sizeof *v);
  size_t *site = NULL;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  int rc = GN_OK;
  if (!r || !x || !v || !rng) {
    rc = gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    goto done;
  }
  gsl_rng_set(rng, g->seed);
  if (g->r) {
    memcpy(r, g->r, n * sizeof *r);
  } else if ((rc = gn_dem_radii_uniform(n, g->rmean, g->w, g->seed + 1, r))
             != GN_OK) {
    rc = gn_error_set(e, rc, NULL, 0, "bad size distribution (rmean, w)");
    goto done;
  }
  double vsum = 0, rmax = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(r[i] > 0) || !isfinite(r[i])) {
      rc = gn_error_set(e, GN_EINVAL, NULL, 0, "radius %zu not positive", i);
      goto done;
    }
    vsum += 4.0 / 3.0 * M_PI * r[i] * r[i] * r[i];
    if (r[i] > rmax)
      rmax = r[i];
  }
  double Lbox = cbrt(vsum / g->nu0);
  size_t ns = 1;
  while (ns * ns * ns < n)
    ns++;
  double a = Lbox / (double)ns;
  if (a < 2.0 * rmax * 1.0001) {
    rc = gn_error_set(e, GN_EDOM, NULL, 0,
                      "gas volume fraction %.4g too high for a lattice of "
                      "%zu^3 sites of the largest sphere (lower nu0)",
                      g->nu0, ns);
    goto done;
  }
  size_t nsite = ns * ns * ns;
  site = malloc(nsite * sizeof *site);
  if (!site) {
    rc = gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    goto done;
  }
  for (size_t k = 0; k < nsite; k++)
    site[k] = k;
  gsl_ran_shuffle(rng, site, nsite, sizeof *site);
  double vm[3] = { 0, 0, 0 }, mt = 0;
  for (size_t i = 0; i < n; i++) {
    size_t s = site[i];
    size_t c[3] = { s % ns, (s / ns) % ns, s / (ns * ns) };
    double play = 0.5 * a - r[i] * 1.00005;
    for (int q = 0; q < 3; q++) {
      x[3 * i + q] = ((double)c[q] + 0.5) * a
                     + play * (2.0 * gsl_rng_uniform(rng) - 1.0);
      v[3 * i + q] = gsl_ran_gaussian_ziggurat(rng, g->vrms);
    }
    double mi = r[i] * r[i] * r[i];
    for (int q = 0; q < 3; q++)
      vm[q] += mi * v[3 * i + q];
    mt += mi;
  }
  for (size_t i = 0; i < n; i++)
    for (int q = 0; q < 3; q++)
      v[3 * i + q] -= vm[q] / mt;
  double L[3] = { Lbox, Lbox, Lbox };
  rc = gn_dem_create(dp, p, n, L, x, r, v, NULL, e);
done:
  free(r);
  free(x);
  free(v);
  free(site);
  if (rng)
    gsl_rng_free(rng);
  return rc;
}

/* --------------------------------------------------------------- step */

static int
one_step(gn_dem *d, gn_errctx *e)
{
  size_t n = d->n;
  double dt = d->dt, h = 0.5 * dt;
  double maxdu2 = 0;
  for (size_t i = 0; i < n; i++) {
    double im = h / d->m[i];
    for (int a = 0; a < 3; a++) {
      double *vv = d->v + 3 * i + a;
      *vv += im * d->f[3 * i + a];
      d->x[3 * i + a] += *vv * dt;
      d->du[3 * i + a] += *vv * dt;
    }
    const double *u = d->du + 3 * i;
    double q = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    if (q > maxdu2)
      maxdu2 = q;
    if (d->friction) {
      double ii = h / d->inertia[i];
      for (int a = 0; a < 3; a++)
        d->om[3 * i + a] += ii * d->tq[3 * i + a];
    }
  }
  d->step++;
  d->time += dt;
  double Lnew[3], Ldot[3];
  path(d, d->time - d->t0, Lnew, Ldot);
  double lmin = INFINITY, lmax = 0;
  for (int a = 0; a < 3; a++) {
    double s = Lnew[a] / d->L[a];
    if (s != 1.0)
      for (size_t i = 0; i < n; i++)
        d->x[3 * i + a] *= s;
    d->L[a] = Lnew[a];
    d->Edot[a] = Ldot[a] / Lnew[a];
    double lam = Lnew[a] / d->Lbuild[a];
    if (lam < lmin)
      lmin = lam;
    if (lam > lmax)
      lmax = lam;
  }
  for (size_t k = 0; k < 3 * n; k++) {
    double xx = d->x[k];
    if (!isfinite(xx))
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "particle %zu: non-finite position at step %ld "
                          "(time step too large?)",
                          k / 3, d->step);
    d->x[k] = wrap(xx, d->L[k % 3]);
  }
  /* a pair (i, j) outside the list was at least c + skin apart at the
   * build, c = r_i + r_j, and is now at least lmin (c + skin) - (the
   * displacements) apart: its margin lmin (c + skin) - c is smallest at
   * the largest c when the box shrank (lmin < 1), at the smallest c when
   * it grew */
  double cw = lmin < 1 ? 2.0 * d->rmax : 2.0 * d->rmin;
  double margin = lmin * (cw + d->skin) - cw;
  if (2.0 * sqrt(maxdu2) * (lmax > 1 ? lmax : 1.0) >= margin) {
    int rc = build_list(d, e);
    if (rc != GN_OK)
      return rc;
  }
  predict(d);
  forces(d, 0);
  for (size_t i = 0; i < n; i++) {
    double im = h / d->m[i];
    for (int a = 0; a < 3; a++)
      d->v[3 * i + a] += im * d->f[3 * i + a];
    if (d->friction) {
      double ii = h / d->inertia[i];
      for (int a = 0; a < 3; a++)
        d->om[3 * i + a] += ii * d->tq[3 * i + a];
    }
  }
  return GN_OK;
}

int
gn_dem_step(gn_dem *d, long nsteps, gn_errctx *e)
{
  for (long k = 0; k < nsteps; k++) {
    int rc = one_step(d, e);
    if (rc != GN_OK)
      return rc;
  }
  return GN_OK;
}

int
gn_dem_run(gn_dem *d, const gn_dem_stage *st, long every, gn_dem_callback cb,
           void *user, gn_errctx *e)
{
  if (!(st->duration >= 0) || !isfinite(st->duration) || every < 0)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "bad stage duration or every");
  if (st->shape != GN_DEM_SHAPE_HOLD)
    for (int a = 0; a < 3; a++)
      if (!(st->L1[a] > 0) || !isfinite(st->L1[a]))
        return gn_error_set(e, GN_EINVAL, NULL, 0,
                            "stage box lengths must be positive");
  if (st->shape != GN_DEM_SHAPE_HOLD && st->shape != GN_DEM_SHAPE_RATE
      && st->shape != GN_DEM_SHAPE_COSINE && st->shape != GN_DEM_SHAPE_CYCLE)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "unknown stage shape");
  d->shape = st->shape;
  memcpy(d->L0, d->L, sizeof d->L0);
  if (st->shape == GN_DEM_SHAPE_HOLD)
    memcpy(d->L1, d->L, sizeof d->L1);
  else
    memcpy(d->L1, st->L1, sizeof d->L1);
  d->t0 = d->time;
  d->D = st->duration;
  double q = ceil(st->duration / d->dt - 1e-9);
  if (q > (double)LONG_MAX / 2)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "stage too long for dt");
  long nsteps = (long)q;
  if (st->duration > 0 && nsteps < 1)
    nsteps = 1;
  int rc = GN_OK;
  for (long k = 1; k <= nsteps; k++) {
    if ((rc = one_step(d, e)) != GN_OK)
      break;
    if (cb && ((every > 0 && k % every == 0) || k == nsteps)) {
      rc = cb(d, user);
      if (rc != 0)
        break;
    }
  }
  /* the stage is over: the box stays where it is */
  d->shape = GN_DEM_SHAPE_HOLD;
  memcpy(d->L0, d->L, sizeof d->L0);
  memcpy(d->L1, d->L, sizeof d->L1);
  d->Edot[0] = d->Edot[1] = d->Edot[2] = 0;
  return rc;
}

/* ---------------------------------------------------------- observables */

int
gn_dem_observe(const gn_dem *d, gn_dem_obs *o)
{
  memset(o, 0, sizeof *o);
  o->step = d->step;
  o->time = d->time;
  o->dt = d->dt;
  memcpy(o->L, d->L, sizeof o->L);
  o->volume = d->L[0] * d->L[1] * d->L[2];
  double vs = 0, ek = 0, er = 0;
  double K[9] = { 0 };
  for (size_t i = 0; i < d->n; i++) {
    const double *v = d->v + 3 * i;
    vs += d->m[i] / d->p.density;
    ek += 0.5 * d->m[i] * gn_dot3(v, v);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        K[3 * a + b] += d->m[i] * v[a] * v[b];
    if (d->friction)
      er += 0.5 * d->inertia[i] * gn_dot3(d->om + 3 * i, d->om + 3 * i);
  }
  double Sc[9], epot, maxov, sumov;
  contact_sums(d, Sc, &epot, &maxov, &sumov);
  o->nu = vs / o->volume;
  o->ekin = ek + er;
  o->ekin_rot = er;
  o->epot = epot;
  o->contacts = (double)d->ncontact;
  o->C = 2.0 * (double)d->ncontact / (double)d->n;
  o->sliding = (double)d->nslide;
  for (int k = 0; k < 9; k++)
    o->sigma[k] = (K[k] + Sc[k]) / o->volume;
  o->p = (o->sigma[0] + o->sigma[4] + o->sigma[8]) / 3.0;
  o->max_overlap = maxov;
  o->mean_overlap = d->ncontact ? sumov / (double)d->ncontact : 0.0;
  o->rebuilds = (double)d->rebuilds;
  return GN_OK;
}

int
gn_dem_snapshot(const gn_dem *d, gn_snapshot *s, gn_errctx *e)
{
  gn_snapshot_clear(s);
  size_t n = d->n;
  unsigned ph = GN_SNAPSHOT_HAS_V | GN_SNAPSHOT_HAS_MASS
                | (d->friction ? GN_SNAPSHOT_HAS_OMEGA : 0u);
  unsigned ch = GN_SNAPSHOT_HAS_FT | GN_SNAPSHOT_HAS_BRANCH
                | GN_SNAPSHOT_HAS_DELTA | GN_SNAPSHOT_HAS_DELTA_T;
  if (gn_snapshot_reserve_particles(s, n, ph) != GN_OK
      || gn_snapshot_reserve_contacts(s, d->ncontact, ch) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  s->step = d->step;
  s->time = d->time;
  s->has |= GN_SNAPSHOT_HAS_TIME;
  for (int a = 0; a < 3; a++) {
    s->box.lo[a] = 0;
    s->box.hi[a] = d->L[a];
    s->box.periodic[a] = 1;
  }
  s->box.xy = s->box.xz = s->box.yz = 0;
  for (size_t i = 0; i < n; i++) {
    if (gn_snapshot_add_particle(s, (long)i + 1, d->x + 3 * i, d->r[i])
        != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    memcpy(s->v + 3 * i, d->v + 3 * i, 3 * sizeof *s->v);
    s->mass[i] = d->m[i];
    if (d->friction)
      memcpy(s->omega + 3 * i, d->om + 3 * i, 3 * sizeof *s->omega);
  }
  for (size_t i = 0; i < n; i++)
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      size_t j = d->nb_j[k];
      double l[3];
      double d2 = branch(d->x, d->L, i, j, l);
      double rs = d->r[i] + d->r[j];
      if (d2 >= rs * rs)
        continue;
      double dist = sqrt(d2);
      double fn = d->pfn[k];
      double ft[3] = { 0, 0, 0 };
      if (d->friction)
        memcpy(ft, d->pft + 3 * k, sizeof ft);
      double f[3];
      for (int a = 0; a < 3; a++)
        f[a] = fn * l[a] / dist + ft[a];
      if (gn_snapshot_add_contact(s, i, j, f) != GN_OK)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      size_t c = s->m - 1;
      memcpy(s->ft + 3 * c, ft, sizeof ft);
      memcpy(s->branch + 3 * c, l, sizeof l);
      s->delta[c] = rs - dist;
      s->delta_t[c]
          = d->friction ? sqrt(gn_dot3(d->xi + 3 * k, d->xi + 3 * k)) : 0.0;
    }
  return GN_OK;
}

size_t
gn_dem_n(const gn_dem *d)
{
  return d->n;
}
const double *
gn_dem_x(const gn_dem *d)
{
  return d->x;
}
const double *
gn_dem_v(const gn_dem *d)
{
  return d->v;
}
const double *
gn_dem_omega(const gn_dem *d)
{
  return d->om;
}
const double *
gn_dem_r(const gn_dem *d)
{
  return d->r;
}
const double *
gn_dem_mass(const gn_dem *d)
{
  return d->m;
}
const double *
gn_dem_force(const gn_dem *d)
{
  return d->f;
}
const gn_dem_params *
gn_dem_get_params(const gn_dem *d)
{
  return &d->p;
}
