/* dem.c -- granum's reference DEM kernel (gn_dem.h): contact laws, velocity
 * Verlet in a periodic deformable orthogonal box, Verlet list from a cell
 * list, deformation stages, observables and snapshots. */
#include <config.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <granum/gn_dem.h>
#include "core/outfile_impl.h"
#include "core/util_impl.h"
#include "core/gsl_impl.h"
#include "core/error_impl.h"
#include "core/enum_impl.h"
#include "core/mem_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The loops over the threads' partitions: for (t = 0; t < nt; t++), one
 * partition a thread when built with OpenMP, in turn without; each
 * partition's work and where it goes do not depend on which thread does
 * it, so that a run's result depends on nt alone (gn_dem_set_threads). */
#ifdef _OPENMP
#define PAR_FOR _Pragma("omp parallel for num_threads(nt) schedule(static, 1)")
#else
#define PAR_FOR
#endif

/* A force evaluation's sums over a partition of the rows (contacts,
 * sliding contacts, largest overlap, diagonal virial); the first half of
 * a step's (sum of coordinates and velocities, largest squared velocity
 * and displacement). */
struct force_acc {
  size_t nc, nsl;
  double maxdel, W[3];
  double sum, v2max, du2max;
};

struct gn_dem {
  gn_dem_params p;
  size_t n;
  int friction; /* mu > 0: tangential forces, history, rotation */
  double L[3];
  double T[3]; /* tilt factors xy, xz, yz: edges A = (L_x, 0, 0), B = (xy,
                * L_y, 0), C = (xz, yz, L_z) (gn_box.h, LAMMPS) */
  int tilted;  /* some T != 0 (now or at the last build) */
  double *x, *v, *f, *r, *m; /* 3n, 3n, 3n, n, n */
  size_t *id;                /* particle number of each row */
  double *om, *tq, *inertia; /* 3n, 3n, n (friction only) */
  double *khm, *khi;         /* the kicks' dt/(2 m_i), dt/(2 I_i) (n, n: the
                              * second with friction), of the step kick_dt */
  double kick_dt;
  int kick_pending; /* 1: the last step's second half-kick is not done yet:
                     * the next step's first half does it (one_step) */
  double *vp, *omp; /* velocities used by the forces */
  double *du;       /* fluctuating displacement since build */
  double rmin, rmax, skin; /* skin in length units */
  long step;
  double time, dt;
  /* neighbour list: pairs (i, NB_J(nb_j[k])) for k in
   * nb_start[i]..nb_start[i+1]; NB_IMAGE(nb_j[k]) the periodic image of j
   * nearest to i at the build: (c_x + 1) + 3 (c_y + 1) + 9 (c_z + 1), the
   * branch vector x_i - x_j + c L.  The positions are wrapped into the
   * box only at the builds, so that the image of a pair holds until the
   * next (it moves less than the skin) */
  size_t *nb_start, nb_cap, npairs;
  size_t pair_cap; /* capacity of pfn, xi, pft (pairs) */
  uint32_t *nb_j;
  uint32_t *nb_i; /* the row i of each pair (list_pairs) */
  /* the partners the force loop prefetches (PF_MIN_N particles on,
   * prefetch_list): pf_j[pf_row[i]..pf_row[i+1]-1] those of row i's pairs
   * (pf_cap words), pf_last scratch (n) */
  uint32_t *pf_j, *pf_last;
  size_t *pf_row, pf_cap;
  size_t row_max;   /* the most pairs of a row */
  double *geo;      /* GEO_N per contact of a block of pairs (forces_k) */
  uint32_t *geo_k;  /* each such contact's pair, its offset in the block,
                     * then (from geo_cap on) each pair not in contact's */
  size_t geo_cap;   /* its capacity in pairs, a block */
  size_t geo_len;   /* its length in doubles, all blocks */
  double *pfn;      /* normal force of each pair at the last evaluation */
  long failed_step; /* > 0: a step failed (the state is left as it was,
                     * its stored pair forces of an earlier step): not
                     * written (gn_dem_snapshot, checkpoints) */
  double *pmeff;    /* m_i m_j/(m_i + m_j) of each pair (GN_DEM_DAMPING_MASS),
                     * filled with the list (list_pairs): no division in
                     * the force loop */
  int save_pairs;   /* 1: the force loop stores pfn, pft (the steps a
                     * callback or the caller may observe; not the others) */
  double *xi, *pft; /* tangential spring and force, 3 per pair (friction) */
  /* the springs carried through a build, keyed by the new row of the
   * pair's first particle */
  size_t *old_start, old_cap;
  uint32_t *old_j;
  double *old_xi;
  double Lbuild[3], Tbuild[3];
  long rebuilds;
  /* cells: Morton rank of each cell, particles by rank (cell_start), rows
   * in that order (cell_order); scratch for the re-ordering */
  size_t *cell_rank, *cell_start, *cell_order, *perm, *inv, cell_cap;
  size_t nc_rank[3];
  double *scratch, *scratch1; /* 3n, n */
  size_t *scratch_id;
  double max_delta; /* largest overlap of the last evaluation */
  /* the deformation stage */
  gn_dem_shape shape;
  double L0[3], L1[3], t0, D;
  double T0[3], T1[3]; /* the stage's tilts at its start and end */
  double Edot[3];      /* diagonal strain rate dL/dt / L at the step's end (the
                        * dashpots', with the predicted velocities there) */
  double Eo[3];        /* its off-diagonal part E_xy, E_xz, E_yz (a shear) */
  double Eho[3];       /* likewise of Eh */
  double Eh[3];        /* the step's affine rate (1 - 1/s_a)/dt of its map
                        * x_a -> s_a x_a: Eh_a l_a dt is exactly the affine part
                        * of the step's relative displacement (the springs') */
  /* a controlled stage (gn_dem_run_control): ctl = 1 while it runs,
   * servo = 1 when an axis is stress- or pressure-controlled */
  int ctl, servo;
  gn_dem_control c;
  double cL0[3], ct0; /* box and time at its start */
  double Lw[3];       /* wall velocities dL_a/dt of the servo axes */
  double Lwp;         /* dL/dt of the PRESSURE axes' mean length */
  double mw, gw;      /* wall mass and damping */
  double W[3];        /* diagonal contact virial sum f_a l_a (AF instance) */
  /* from the last force evaluation */
  size_t ncontact, nslide;
  /* threads (gn_dem_set_threads): nthreads partitions of the rows, the
   * force partition trow[0..nthreads] (equal numbers of list pairs; valid
   * while part_ok), each partition's own force and torque arrays tf, ttq
   * (partition 0 writes d->f, d->tq; partition t >= 1 the t-th 3n block),
   * its pair-search buffer tb_j (tb_cap) and its partial sums tacc */
  int nthreads, part_ok;
  size_t *trow;
  double *tf, *ttq;
  uint32_t **tb_j;
  size_t *tb_cap;
  struct force_acc *tacc;
};

GNI_ENUM_DEFINE(gn_dem_model, "linear", "hertz")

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
  p->damping = GN_DEM_DAMPING_VISCOSITY;
  p->sort = 1;
  p->max_overlap = 0.5;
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
    double eta = p->damping == GN_DEM_DAMPING_MASS ? 0.5 * p->gn
                                                   : p->gn / (2.0 * mstar);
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

/* The contact law (gn_dem.h).  friction, hertz and lammps are the
 * parameters' flags, passed apart so that the force loop's instances fold
 * them as constants; gs multiplies g_n and g_t (m* for GN_DEM_DAMPING_MASS,
 * else 1). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
contact_law(const gn_dem_params *p, int friction, int hertz, int lammps,
            double gs, const double n[3], double delta, const double u[3],
            const double uh[3], double rstar, double dt, double xi[3],
            double *f_n, double ft[3], int *sliding)
{
  /* dt = 0: evaluate without advancing the spring (the forces at t = 0).
   * u: the relative velocity for the dashpots (predicted at t + dt); uh:
   * that over the step, v(t + dt/2), for the spring's stretch, so that the
   * spring moves with the positions (a stretch by the predicted velocity
   * is an error of order dt: a sticking contact does not conserve
   * energy) */
  double vn = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
  double s = hertz ? sqrt(rstar * delta) : 1.0;
  *f_n = s * (p->kn * delta - gs * p->gn * vn); /* delta' = -vn */
  *sliding = 0;
  if (!friction) {
    ft[0] = ft[1] = ft[2] = 0;
    return;
  }
  /* written out component by component: GCC -O2 keeps loops over the
   * three axes (a third of the force loop's instructions) */
  const double n0 = n[0], n1 = n[1], n2 = n[2];
  const double vt0 = u[0] - vn * n0, vt1 = u[1] - vn * n1, vt2 = u[2] - vn * n2;
  double vh0 = vt0, vh1 = vt1, vh2 = vt2;
  if (uh != u) {
    double vhn = uh[0] * n0 + uh[1] * n1 + uh[2] * n2;
    vh0 = uh[0] - vhn * n0;
    vh1 = uh[1] - vhn * n1;
    vh2 = uh[2] - vhn * n2;
  }
  /* the contact plane turned since the last step: bring the spring back
   * into it, keeping its length (a plain projection would shorten it by
   * cos of the angle turned every step, a loss of order dt that does not
   * vanish over a rolling contact's life), then stretch it by v_t dt;
   * lammps = 1 projects only, as gran/hooke/history does */
  double h0 = xi[0], h1 = xi[1], h2 = xi[2];
  double x2 = lammps ? 0.0 : h0 * h0 + h1 * h1 + h2 * h2;
  if (lammps) {
    /* the projection of a zero spring is zero: no test */
    double xn = h0 * n0 + h1 * n1 + h2 * n2;
    h0 -= xn * n0;
    h1 -= xn * n1;
    h2 -= xn * n2;
    h0 += vh0 * dt;
    h1 += vh1 * dt;
    h2 += vh2 * dt;
  } else if (x2 > 0) {
    double xn = h0 * n0 + h1 * n1 + h2 * n2;
    h0 -= xn * n0;
    h1 -= xn * n1;
    h2 -= xn * n2;
    double p2 = h0 * h0 + h1 * h1 + h2 * h2;
    double sc = p2 > 0 ? sqrt(x2 / p2) : 0.0;
    h0 *= sc;
    h1 *= sc;
    h2 *= sc;
    h0 += vh0 * dt;
    h1 += vh1 * dt;
    h2 += vh2 * dt;
  } else {
    h0 = vh0 * dt;
    h1 = vh1 * dt;
    h2 = vh2 * dt;
  }
  double kt = s * p->kt, gt = s * gs * p->gt;
  double f0 = -(kt * h0 + gt * vt0), f1 = -(kt * h1 + gt * vt1),
         f2 = -(kt * h2 + gt * vt2);
  double ft2 = f0 * f0 + f1 * f1 + f2 * f2;
  double lim = p->mu * fabs(*f_n);
  if (ft2 > lim * lim) {
    if (lammps && h0 == 0 && h1 == 0 && h2 == 0) {
      /* LAMMPS gran/hooke/history: no spring yet, the dashpot alone over
       * the limit gives no tangential force */
      f0 = f1 = f2 = 0;
    } else {
      double sc = lim / sqrt(ft2);
      double ikt = kt > 0 ? 1.0 / kt : 0.0;
      f0 *= sc;
      f1 *= sc;
      f2 *= sc;
      h0 = -(f0 + gt * vt0) * ikt;
      h1 = -(f1 + gt * vt1) * ikt;
      h2 = -(f2 + gt * vt2) * ikt;
    }
    *sliding = 1;
  }
  xi[0] = h0;
  xi[1] = h1;
  xi[2] = h2;
  ft[0] = f0;
  ft[1] = f1;
  ft[2] = f2;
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
  contact_law(&q, q.mu > 0, q.model == GN_DEM_MODEL_HERTZ, q.lammps, 1.0, n,
              delta, u_rel, u_rel, rstar, dt, xi ? xi : dummy, f_n, ft,
              sliding);
}

static int
gn_dem_radii_uniform_gsl(size_t n, double rmean, double w, unsigned long seed,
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

int
gn_dem_radii_uniform(size_t n, double rmean, double w, unsigned long seed,
                     double *r)
{
  gni_gsl_enter();
  int v = gn_dem_radii_uniform_gsl(n, rmean, w, seed, r);
  gni_gsl_leave();
  return v;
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

/* The minimum image of l (in place) in the box L with tilt T: along z
 * (the edge C), then y (B), then x (A), LAMMPS's order for its restricted
 * triclinic boxes; c[3] the multiples of A, B, C added.  With T = 0 the
 * orthogonal min_image per axis. */
static inline void
min_image_h(double l[3], const double L[3], const double T[3], int c[3])
{
  int cz = l[2] > 0.5 * L[2] ? -1 : l[2] < -0.5 * L[2] ? 1 : 0;
  if (cz) {
    l[2] += cz * L[2];
    l[1] += cz * T[2];
    l[0] += cz * T[1];
  }
  int cy = l[1] > 0.5 * L[1] ? -1 : l[1] < -0.5 * L[1] ? 1 : 0;
  if (cy) {
    l[1] += cy * L[1];
    l[0] += cy * T[0];
  }
  int cx = 0;
  while (l[0] > 0.5 * L[0]) {
    l[0] -= L[0];
    cx--;
  }
  while (l[0] < -0.5 * L[0]) {
    l[0] += L[0];
    cx++;
  }
  c[0] = cx;
  c[1] = cy;
  c[2] = cz;
}

/* The branch vector l = x_i - x_j by minimum image in the box L (tilt T);
 * returns |l|^2.  x and L are passed (not d) so that the hot loops can
 * keep them in registers across their stores to d's arrays. */
static inline double
branch(const double *x, const double L[3], const double T[3], size_t i,
       size_t j, double l[3])
{
  const double *xi = x + 3 * i, *xj = x + 3 * j;
  l[0] = xi[0] - xj[0];
  l[1] = xi[1] - xj[1];
  l[2] = xi[2] - xj[2];
  int c[3];
  min_image_h(l, L, T, c);
  return gn_dot3(l, l);
}

/* A position wrapped into the box L with tilt T (fractional coordinates
 * in [0, 1)): z, then y, then x, as min_image_h. */
static void
wrap_h(double *p, const double L[3], const double T[3])
{
  if (p[2] >= L[2] || p[2] < 0) {
    double k = floor(p[2] / L[2]);
    p[2] -= k * L[2];
    p[1] -= k * T[2];
    p[0] -= k * T[1];
    if (p[2] >= L[2] || p[2] < 0)
      p[2] = 0;
  }
  double y = p[1] - T[2] * (p[2] / L[2]);
  if (y >= L[1] || y < 0) {
    double k = floor(y / L[1]);
    p[1] -= k * L[1];
    p[0] -= k * T[0];
    y = p[1] - T[2] * (p[2] / L[2]);
    if (y >= L[1] || y < 0)
      p[1] = T[2] * (p[2] / L[2]);
  }
  double x = p[0] - T[0] * (y / L[1]) - T[1] * (p[2] / L[2]);
  if (x >= L[0] || x < 0) {
    double k = floor(x / L[0]);
    p[0] -= k * L[0];
    x = p[0] - T[0] * (y / L[1]) - T[1] * (p[2] / L[2]);
    if (x >= L[0] || x < 0)
      p[0] = T[0] * (y / L[1]) + T[1] * (p[2] / L[2]);
  }
}

/* The fractional coordinates of p in the box L, tilt T (x = s_x A + s_y B
 * + s_z C). */
static inline void
frac_h(const double *p, const double L[3], const double T[3], double sf[3])
{
  sf[2] = p[2] / L[2];
  double y = p[1] - T[2] * sf[2];
  sf[1] = y / L[1];
  sf[0] = (p[0] - T[0] * sf[1] - T[1] * sf[2]) / L[0];
}

/* Box path of the current stage at time t (since the stage began). */
static void path_lengths(const gn_dem *d, double t, double L[3],
                         double Ldot[3]);

/* Box path of the current stage at time t: lengths, tilts and their
 * rates.  The tilts go from T0 to T1 as phi(t): RATE t/D (a constant shear
 * rate, LAMMPS's erate for a tilt), COSINE (1 - cos(pi t/D))/2, CYCLE (1 -
 * cos(2 pi t/D))/2 (back to T0 at D); held in a controlled stage. */
static void
path(const gn_dem *d, double t, double L[3], double Ldot[3], double T[3],
     double Tdot[3])
{
  path_lengths(d, t, L, Ldot);
  double D = d->D, ph = 0, dph = 0;
  if (!d->ctl && t < D && D > 0) {
    switch (d->shape) {
    case GN_DEM_SHAPE_RATE:
      ph = t / D;
      dph = 1 / D;
      break;
    case GN_DEM_SHAPE_COSINE:
      ph = 0.5 * (1 - cos(M_PI * t / D));
      dph = 0.5 * M_PI / D * sin(M_PI * t / D);
      break;
    case GN_DEM_SHAPE_CYCLE:
      ph = 0.5 * (1 - cos(2 * M_PI * t / D));
      dph = M_PI / D * sin(2 * M_PI * t / D);
      break;
    default:
      break;
    }
  } else if (!d->ctl && d->shape != GN_DEM_SHAPE_HOLD
             && d->shape != GN_DEM_SHAPE_CYCLE) {
    ph = 1;
  }
  /* the tilts follow the box as an affine map diag(L/L0) does (xy, xz
   * with L_x, yz with L_y: a tilted box compressed stays the same shape
   * of cell, its shear strains xy/L_y ... scaled by L_x/L_y ...), plus the
   * stage's shear, T1 - T0 L1/L0, as phi(t) */
  for (int a = 0; a < 3; a++) {
    int ax = a < 2 ? 0 : 1;
    if (d->T0[a] == 0) {
      double dT = d->T1[a];
      T[a] = dT != 0 ? dT * ph : 0.0;
      Tdot[a] = dT * dph;
      continue;
    }
    double L0 = d->L0[ax], T0 = d->T0[a];
    double Ts = L[ax] == L0 ? T0 : T0 * (L[ax] / L0);
    double dT = d->T1[a] - (d->L1[ax] == L0 ? T0 : T0 * (d->L1[ax] / L0));
    T[a] = dT != 0 ? Ts + dT * ph : Ts;
    Tdot[a] = T0 * (Ldot[ax] / L0) + dT * dph;
  }
}

static void
path_lengths(const gn_dem *d, double t, double L[3], double Ldot[3])
{
  if (d->ctl) {
    double eps, rate;
    gn_dem_control_strain(&d->c, d->time - d->ct0, &eps, &rate);
    double dt = d->dt, Lg = 1;
    int np = 0;
    for (int a = 0; a < 3; a++)
      if (d->c.axis[a] == GN_DEM_AXIS_PRESSURE) {
        Lg *= d->L[a];
        np++;
      }
    Lg = np ? pow(Lg, 1.0 / np) : 1;
    for (int a = 0; a < 3; a++)
      switch (d->c.axis[a]) {
      case GN_DEM_AXIS_STRESS:
        L[a] = d->L[a] + d->Lw[a] * dt;
        Ldot[a] = d->Lw[a];
        break;
      case GN_DEM_AXIS_PRESSURE:
        L[a] = d->L[a] * (1 + d->Lwp * dt / Lg);
        Ldot[a] = d->Lwp * L[a] / Lg;
        break;
      default:
        L[a] = d->cL0[a] * exp(d->c.D[a] * eps);
        Ldot[a] = d->c.D[a] * rate * L[a];
        break;
      }
    return;
  }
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

#define NB_SHIFT 27
#define NB_MAXN ((size_t)1 << NB_SHIFT)
#define NB_J(w) ((size_t)((w) & ((1u << NB_SHIFT) - 1u)))
#define NB_IMAGE(w) ((unsigned)((w) >> NB_SHIFT))

/* Grow *a (capacity *cap) to hold at least need words. */
static int
grow_words(uint32_t **a, size_t *cap, size_t need)
{
  if (need <= *cap)
    return GN_OK;
  size_t nc = *cap ? *cap : 256;
  while (nc < need)
    nc *= 2;
  if (gni_mem_grow((void **)a, *cap * sizeof **a, nc * sizeof **a) != GN_OK)
    return GN_ENOMEM;
  *cap = nc;
  return GN_OK;
}

/* An array of elem-byte elements grown from old to nc of them, its
 * contents kept: in huge pages from GNI_MEM_BIG bytes on (gni_mem_grow). */
static int
grow_array(void *a, size_t old, size_t nc, size_t elem)
{
  if (nc > SIZE_MAX / elem)
    return GN_ENOMEM;
  return gni_mem_grow((void **)a, old * elem, nc * elem);
}

/* A zeroed array of count elements (in huge pages when large: the
 * particles' rows, reserve_pairs). */
static void *
dem_zalloc(size_t count, size_t elem)
{
  void *p = NULL;
  if (count == 0)
    count = 1;
  if (grow_array(&p, 0, count, elem) != GN_OK)
    return NULL;
  memset(p, 0, count * elem);
  return p;
}

/* Room for cap pairs: the list words (nb_cap) and the per-pair forces and
 * springs (pair_cap).  The pair and particle arrays are in 2 MiB pages
 * when large (gni_mem_grow): the force loop reads some ten streams of
 * them at once, and the partners' rows a few pages apart, far more 4 KiB
 * pages than the processor's TLB holds at N 10^5 and more. */
static int
reserve_pairs(gn_dem *d, size_t cap)
{
  if (grow_words(&d->nb_j, &d->nb_cap, cap) != GN_OK)
    return GN_ENOMEM;
  if (cap <= d->pair_cap)
    return GN_OK;
  size_t nc = d->pair_cap ? d->pair_cap : 256, oc = d->pair_cap;
  while (nc < cap)
    nc *= 2;
  if (grow_array(&d->pfn, oc, nc, sizeof *d->pfn) != GN_OK
      || grow_array(&d->nb_i, oc, nc, sizeof *d->nb_i) != GN_OK
      || grow_array(&d->pmeff, oc, nc, sizeof *d->pmeff) != GN_OK)
    return GN_ENOMEM;
  if (d->friction
      && (grow_array(&d->xi, 3 * oc, 3 * nc, sizeof *d->xi) != GN_OK
          || grow_array(&d->pft, 3 * oc, 3 * nc, sizeof *d->pft) != GN_OK))
    return GN_ENOMEM;
  d->pair_cap = nc;
  return GN_OK;
}

static double
cut_max(const gn_dem *d)
{
  return 2.0 * d->rmax + d->skin;
}

/* The list word of pair (i, j), j > i, when within r_i + r_j + skin; else
 * 0 (a word is never 0: j >= 1).  *far = 1 when the pair's image is more
 * than one edge away along some edge (a box tilted too far for its size:
 * the 27 codes cannot hold it). */
static inline uint32_t
pair_word(const gn_dem *d, size_t i, size_t j, int *far)
{
  double l[3];
  double c = d->r[i] + d->r[j] + d->skin;
  const double *xi = d->x + 3 * i, *xj = d->x + 3 * j;
  l[0] = xi[0] - xj[0];
  l[1] = xi[1] - xj[1];
  l[2] = xi[2] - xj[2];
  int cs[3];
  min_image_h(l, d->L, d->T, cs);
  if (gn_dot3(l, l) >= c * c)
    return 0;
  unsigned code = 0, w = 1;
  for (int a = 0; a < 3; a++, w *= 3) {
    if (cs[a] < -1 || cs[a] > 1) {
      *far = 1;
      return 0;
    }
    code += w * (unsigned)(cs[a] + 1);
  }
  return (uint32_t)j | ((uint32_t)code << NB_SHIFT);
}

/* Bits of a spread three apart (Morton code of 10-bit coordinates). */
static uint32_t
spread3(uint32_t v)
{
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

static int
cmp_u64(const void *a, const void *b)
{
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

/* cell_rank[c] = rank of cell c along the Z curve (recomputed only when
 * the cell grid changes). */
static int
rank_cells(gn_dem *d, const size_t nc[3])
{
  size_t ncell = nc[0] * nc[1] * nc[2];
  if (d->nc_rank[0] == nc[0] && d->nc_rank[1] == nc[1]
      && d->nc_rank[2] == nc[2])
    return GN_OK;
  uint64_t *key = malloc(ncell * sizeof *key);
  if (!key)
    return GN_ENOMEM;
  for (size_t c = 0; c < ncell; c++) {
    uint32_t cx = (uint32_t)(c % nc[0]), cy = (uint32_t)((c / nc[0]) % nc[1]),
             cz = (uint32_t)(c / (nc[0] * nc[1]));
    uint64_t m = spread3(cx) | (spread3(cy) << 1) | (spread3(cz) << 2);
    key[c] = (m << 32) | (uint64_t)c;
  }
  qsort(key, ncell, sizeof *key, cmp_u64);
  for (size_t k = 0; k < ncell; k++)
    d->cell_rank[key[k] & 0xffffffffu] = k;
  free(key);
  memcpy(d->nc_rank, nc, sizeof d->nc_rank);
  return GN_OK;
}

static inline size_t
cell_of(const gn_dem *d, size_t i, const size_t nc[3], size_t ci[3])
{
  double sf[3];
  frac_h(d->x + 3 * i, d->L, d->T, sf);
  for (int a = 0; a < 3; a++) {
    double qd = sf[a] * (double)nc[a];
    size_t q = qd > 0 ? (size_t)qd : 0;
    ci[a] = q >= nc[a] ? nc[a] - 1 : q;
  }
  return ci[0] + nc[0] * (ci[1] + nc[1] * ci[2]);
}

/* Re-order the rows by d->perm (new row k = old row perm[k]). */
static void
permute3(gn_dem *d, double **a)
{
  double *t = d->scratch, *src = *a;
  for (size_t k = 0; k < d->n; k++) {
    const double *q = src + 3 * d->perm[k];
    t[3 * k] = q[0];
    t[3 * k + 1] = q[1];
    t[3 * k + 2] = q[2];
  }
  d->scratch = src;
  *a = t;
}

static void
permute1(gn_dem *d, double **a)
{
  double *t = d->scratch1, *src = *a;
  for (size_t k = 0; k < d->n; k++)
    t[k] = src[d->perm[k]];
  d->scratch1 = src;
  *a = t;
}

/* The springs of the current list, keyed by the new rows (inv: old row ->
 * new row, NULL: the same), into old_start/old_j/old_xi: for each new row
 * a the partners b > a and the spring of (a, b) (a spring is turned
 * round, xi -> -xi, when the pair's order flips). */
static int
stash_springs(gn_dem *d, const size_t *inv)
{
  size_t n = d->n;
  if (d->old_cap < d->npairs || !d->old_j) {
    size_t cap = d->npairs > 0 ? d->npairs : 1;
    uint32_t *oj = realloc(d->old_j, cap * sizeof *oj);
    if (oj)
      d->old_j = oj;
    double *ox = realloc(d->old_xi, 3 * cap * sizeof *ox);
    if (ox)
      d->old_xi = ox;
    if (!oj || !ox)
      return GN_ENOMEM;
    d->old_cap = cap;
  }
  size_t *st = d->old_start;
  memset(st, 0, (n + 1) * sizeof *st);
  if (d->rebuilds == 0)
    return GN_OK;
  for (size_t i = 0; i < n; i++)
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      const double *h = d->xi + 3 * k;
      if (h[0] == 0 && h[1] == 0 && h[2] == 0)
        continue;
      size_t j = NB_J(d->nb_j[k]);
      size_t a = inv ? inv[i] : i, b = inv ? inv[j] : j;
      st[(a < b ? a : b) + 1]++;
    }
  for (size_t i = 0; i < n; i++)
    st[i + 1] += st[i];
  /* fill with a moving cursor per row (st[a] advanced, then shifted back) */
  for (size_t i = 0; i < n; i++)
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      const double *h = d->xi + 3 * k;
      if (h[0] == 0 && h[1] == 0 && h[2] == 0)
        continue;
      size_t j = NB_J(d->nb_j[k]);
      size_t a = inv ? inv[i] : i, b = inv ? inv[j] : j;
      double sg = 1.0;
      if (b < a) {
        size_t t = a;
        a = b;
        b = t;
        sg = -1.0;
      }
      size_t q = st[a]++;
      d->old_j[q] = (uint32_t)b;
      for (int c = 0; c < 3; c++)
        d->old_xi[3 * q + c] = sg * h[c];
    }
  for (size_t i = n; i > 0; i--)
    st[i] = st[i - 1];
  st[0] = 0;
  return GN_OK;
}

/* The pairs (i, j > i) of rows i0..i1-1 in row order into *buf (capacity
 * *cap, grown), start[i] the offset of row i's first pair in *buf, *count
 * the number found: by cells (nc, the rows' cell order in cell_start,
 * cell_order; ident = 1: cell_order is the identity, the rows sorted) or,
 * brute = 1, against every later row.  The list does not depend on how
 * the rows are split. */
static int
search_rows(const gn_dem *d, size_t i0, size_t i1, const size_t nc[3],
            int brute, int ident, uint32_t **buf, size_t *cap, size_t *start,
            size_t *count)
{
  size_t np = 0, n = d->n;
  int rc = GN_OK, far = 0;
  const size_t *cs = d->cell_start, *ord = d->cell_order;
#define PUSH(word)                                                             \
  do {                                                                         \
    if (np == *cap && (rc = grow_words(buf, cap, np + 1)) != GN_OK)            \
      goto out;                                                                \
    (*buf)[np++] = (word);                                                     \
  } while (0)
  for (size_t i = i0; i < i1; i++) {
    start[i] = np;
    if (brute) {
      for (size_t j = i + 1; j < n; j++) {
        uint32_t w = pair_word(d, i, j, &far);
        if (w)
          PUSH(w);
      }
      continue;
    }
    size_t ci[3], nb[3][3];
    cell_of(d, i, nc, ci);
    /* the cells -1, 0, +1 along each axis, periodic (nc >= 3), the
     * strides of y and z folded in */
    for (int a = 0; a < 3; a++) {
      size_t s = a == 0 ? 1 : a == 1 ? nc[0] : nc[0] * nc[1];
      nb[a][0] = (ci[a] == 0 ? nc[a] - 1 : ci[a] - 1) * s;
      nb[a][1] = ci[a] * s;
      nb[a][2] = (ci[a] + 1 == nc[a] ? 0 : ci[a] + 1) * s;
    }
    for (int dz = 0; dz < 3; dz++)
      for (int dy = 0; dy < 3; dy++)
        for (int dx = 0; dx < 3; dx++) {
          size_t c = d->cell_rank[nb[0][dx] + nb[1][dy] + nb[2][dz]];
          size_t q = cs[c], qe = cs[c + 1];
          if (ident) {
            /* rows in cell order (row q is the q-th of cell_order): the
             * partners j > i are the cell's rows from i + 1 on */
            for (q = q > i ? q : i + 1; q < qe; q++) {
              uint32_t w = pair_word(d, i, q, &far);
              if (w)
                PUSH(w);
            }
            continue;
          }
          for (; q < qe; q++) {
            size_t j = ord[q];
            if (j > i) {
              uint32_t w = pair_word(d, i, j, &far);
              if (w)
                PUSH(w);
            }
          }
        }
  }
#undef PUSH
out:
  *count = np;
  if (rc == GN_OK && far)
    rc = GN_EDOM;
  return rc;
}

/* The force loop's block buffer (forces_k): GEO_N doubles and an offset
 * per contact of a block of at most GEO_ROWS rows and at least GEO_BLOCK
 * pairs and of any row, a block per thread. */
#define GEO_N 8
#define GEO_BLOCK 128
#define GEO_ROWS 64
/* the force loop's prefetches: from this many particles on (their
 * arrays beyond a core's L2 cache), what the contact laws and geometry
 * read and write of the partners of the rows up to PF_ROWS past the
 * block (prefetch_ahead), of the partners j > i + PF_NEAR of a row i
 * (nearer ones: in the rows' own streams, which the hardware prefetches)
 * not already a partner of one of the PF_AGAIN rows before (still in the
 * cache; prefetch_list) */
#define PF_MIN_N 32768
#ifndef PF_ROWS
#define PF_ROWS 32
#endif
#ifndef PF_NEAR
#define PF_NEAR 32
#endif
#ifndef PF_AGAIN
#define PF_AGAIN 256
#endif
static int
reserve_geo(gn_dem *d)
{
  size_t cap = d->row_max > GEO_BLOCK ? d->row_max : GEO_BLOCK;
  size_t need = cap * GEO_N * (size_t)d->nthreads;
  if (need > d->geo_len) {
    double *g = realloc(d->geo, need * sizeof *g);
    if (!g)
      return GN_ENOMEM;
    d->geo = g;
    uint32_t *gk
        = realloc(d->geo_k, 2 * cap * (size_t)d->nthreads * sizeof *gk);
    if (!gk)
      return GN_ENOMEM;
    d->geo_k = gk;
    d->geo_len = need;
  }
  d->geo_cap = cap;
  return GN_OK;
}

/* The partners the force loop prefetches (PF_MIN_N particles on): of
 * each row i the partners j > i + PF_NEAR that none of the PF_AGAIN rows
 * before had as a partner (nor the earlier pairs of the row), in pair
 * order. */
static int
prefetch_list(gn_dem *d)
{
  size_t n = d->n;
  if (n < PF_MIN_N)
    return GN_OK;
  if (grow_words(&d->pf_j, &d->pf_cap, d->npairs) != GN_OK)
    return GN_ENOMEM;
  if (!d->pf_row && !(d->pf_row = dem_zalloc(n + 1, sizeof *d->pf_row)))
    return GN_ENOMEM;
  if (!d->pf_last && !(d->pf_last = malloc(n * sizeof *d->pf_last)))
    return GN_ENOMEM;
  uint32_t *last = d->pf_last; /* the last row (+ 1) with j as a partner */
  memset(last, 0, n * sizeof *last);
  size_t q = 0;
  for (size_t i = 0; i < n; i++) {
    d->pf_row[i] = q;
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      size_t j = NB_J(d->nb_j[k]);
      if (j > i + PF_NEAR && (last[j] == 0 || last[j] + PF_AGAIN <= i + 1))
        d->pf_j[q++] = (uint32_t)j;
      last[j] = (uint32_t)(i + 1);
    }
  }
  d->pf_row[n] = q;
  return GN_OK;
}

/* What the force loop reads of each pair besides its word, once a list
 * (at each build and when a checkpoint's list is read): its row i, the
 * most pairs of a row and the block buffer for them, and the reduced
 * mass m_i m_j/(m_i + m_j) (GN_DEM_DAMPING_MASS's dashpots). */
static int
list_pairs(gn_dem *d)
{
  d->row_max = 0;
  for (size_t i = 0; i < d->n; i++) {
    size_t c = d->nb_start[i + 1] - d->nb_start[i];
    if (c > d->row_max)
      d->row_max = c;
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++)
      d->nb_i[k] = (uint32_t)i;
  }
  if (reserve_geo(d) != GN_OK || prefetch_list(d) != GN_OK)
    return GN_ENOMEM;
  if (d->p.damping != GN_DEM_DAMPING_MASS)
    return GN_OK;
  const double *m = d->m;
  for (size_t i = 0; i < d->n; i++)
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      size_t j = NB_J(d->nb_j[k]);
      d->pmeff[k] = m[i] * m[j] / (m[i] + m[j]);
    }
  return GN_OK;
}

static int
far_error(const gn_dem *d, gn_errctx *e)
{
  return gn_error_set(e, GN_EDOM, NULL, 0,
                      "the box (%.6g %.6g %.6g, tilt %.6g %.6g %.6g) is "
                      "tilted too far for its size: a pair's image is more "
                      "than one edge away",
                      d->L[0], d->L[1], d->L[2], d->T[0], d->T[1], d->T[2]);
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
  if (d->T[0] != 0 || d->T[1] != 0 || d->T[2] != 0) {
    for (size_t i = 0; i < n; i++)
      wrap_h(d->x + 3 * i, d->L, d->T);
  } else {
    for (size_t k = 0; k < 3 * n; k++)
      d->x[k] = wrap(d->x[k], d->L[k % 3]);
  }
  /* the cells are in fractional coordinates: a pair within cut spans at
   * most cut f_a / L_a of them along a (f = 1 untilted) */
  double fz = 1, fy = 1 + fabs(d->T[2]) / d->L[2],
         fx = 1 + fabs(d->T[0]) * fy / d->L[1] + fabs(d->T[1]) / d->L[2];
  double fa[3] = { fx, fy, fz };
  size_t nc[3];
  int brute = 0;
  for (int a = 0; a < 3; a++) {
    double q = floor(d->L[a] / (cut * fa[a]));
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
  size_t ncell = brute ? 0 : nc[0] * nc[1] * nc[2];
  int sorted = 0;
  if (!brute) {
    if (ncell > d->cell_cap) {
      size_t *rk = realloc(d->cell_rank, ncell * sizeof *rk);
      if (rk)
        d->cell_rank = rk;
      size_t *cs = rk ? realloc(d->cell_start, (ncell + 1) * sizeof *cs) : NULL;
      if (cs)
        d->cell_start = cs;
      if (!rk || !cs)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      d->cell_cap = ncell;
      d->nc_rank[0] = 0;
    }
    if (rank_cells(d, nc) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    /* counting sort of the rows by the rank of their cell */
    size_t *cs = d->cell_start, ci[3];
    memset(cs, 0, (ncell + 1) * sizeof *cs);
    for (size_t i = 0; i < n; i++)
      d->inv[i] = d->cell_rank[cell_of(d, i, nc, ci)];
    for (size_t i = 0; i < n; i++)
      cs[d->inv[i] + 1]++;
    for (size_t c = 0; c < ncell; c++)
      cs[c + 1] += cs[c];
    for (size_t i = 0; i < n; i++)
      d->cell_order[cs[d->inv[i]]++] = i;
    for (size_t c = ncell; c > 0; c--)
      cs[c] = cs[c - 1];
    cs[0] = 0;
    if (d->p.sort) {
      /* rows in curve order: perm = cell_order, inv its inverse */
      memcpy(d->perm, d->cell_order, n * sizeof *d->perm);
      for (size_t k = 0; k < n; k++)
        d->inv[d->perm[k]] = k;
      sorted = 1;
    }
  }
  if (d->friction && stash_springs(d, sorted ? d->inv : NULL) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (sorted) {
    permute3(d, &d->x);
    permute3(d, &d->v);
    permute3(d, &d->vp);
    permute1(d, &d->r);
    permute1(d, &d->m);
    permute1(d, &d->khm);
    if (d->friction) {
      permute3(d, &d->om);
      permute3(d, &d->omp);
      permute1(d, &d->inertia);
      permute1(d, &d->khi);
    }
    size_t *t = d->scratch_id;
    for (size_t k = 0; k < n; k++)
      t[k] = d->id[d->perm[k]];
    d->scratch_id = d->id;
    d->id = t;
    for (size_t k = 0; k < n; k++)
      d->cell_order[k] = k;
  }
  size_t np = 0;
  int nt = d->nthreads;
  if (nt <= 1) {
    int src = search_rows(d, 0, n, nc, brute, sorted, &d->nb_j, &d->nb_cap,
                          d->nb_start, &np);
    if (src == GN_EDOM)
      return far_error(d, e);
    if (src != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  } else {
    /* each partition of rows into its own buffer, then joined in order:
     * the same list as one thread's */
    size_t *cnt = d->trow; /* scratch: counts, the partition is redone */
    PAR_FOR
    for (int t = 0; t < nt; t++) {
      size_t i0 = n * (size_t)t / (size_t)nt,
             i1 = n * (size_t)(t + 1) / (size_t)nt;
      int src = search_rows(d, i0, i1, nc, brute, sorted, &d->tb_j[t],
                            &d->tb_cap[t], d->nb_start, &cnt[t]);
      if (src != GN_OK)
        cnt[t] = src == GN_EDOM ? SIZE_MAX - 1 : SIZE_MAX;
    }
    for (int t = 0; t < nt; t++) {
      if (cnt[t] == SIZE_MAX - 1)
        return far_error(d, e);
      if (cnt[t] == SIZE_MAX)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      np += cnt[t];
    }
    if (grow_words(&d->nb_j, &d->nb_cap, np) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    size_t base = 0;
    for (int t = 0; t < nt; t++) {
      size_t i0 = n * (size_t)t / (size_t)nt,
             i1 = n * (size_t)(t + 1) / (size_t)nt;
      for (size_t i = i0; i < i1; i++)
        d->nb_start[i] += base;
      if (cnt[t])
        memcpy(d->nb_j + base, d->tb_j[t], cnt[t] * sizeof *d->nb_j);
      base += cnt[t];
    }
  }
  d->npairs = np;
  d->nb_start[n] = np;
  d->part_ok = 0;
  if (reserve_pairs(d, np) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (d->friction) {
    /* carry the springs of the pairs that stay in the list */
    PAR_FOR
    for (int t = 0; t < nt; t++) {
      size_t i0 = n * (size_t)t / (size_t)nt,
             i1 = n * (size_t)(t + 1) / (size_t)nt;
      for (size_t i = i0; i < i1; i++)
        for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
          size_t j = NB_J(d->nb_j[k]);
          double *xk = d->xi + 3 * k;
          xk[0] = xk[1] = xk[2] = 0;
          for (size_t q = d->old_start[i]; q < d->old_start[i + 1]; q++)
            if (d->old_j[q] == j) {
              memcpy(xk, d->old_xi + 3 * q, 3 * sizeof *xk);
              break;
            }
        }
    }
  }
  for (size_t k = 0; k < 3 * n; k++)
    d->du[k] = 0;
  if (list_pairs(d) != GN_OK)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  memcpy(d->Lbuild, d->L, sizeof d->L);
  memcpy(d->Tbuild, d->T, sizeof d->T);
  d->rebuilds++;
  return GN_OK;
}

/* ------------------------------------------------------------- forces */

/* The fields of the force loop's block buffer (forces_k), each a column
 * of geo_cap doubles: the branch vector l, |l|^2, r_i + r_j, then the
 * unit normal l/|l| and the overlap r_i + r_j - |l| (over |l|^2). */
enum { G_L0, G_L1, G_L2, G_D2, G_RS, G_N0, G_N1, G_N2 };
#define G_DEL G_D2

/* The normals and overlaps of the ncb contacts of a block buffer (cap its
 * column length); returns the largest overlap, or m if none is larger. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline double
geo_normals(double *restrict g, size_t cap, size_t ncb, double m)
{
  double *restrict l0 = g + G_L0 * cap, *restrict l1 = g + G_L1 * cap,
                   *restrict l2 = g + G_L2 * cap, *restrict d2 = g + G_D2 * cap,
                   *restrict rs = g + G_RS * cap, *restrict n0 = g + G_N0 * cap,
                   *restrict n1 = g + G_N1 * cap, *restrict n2 = g + G_N2 * cap;
  size_t q = 0;
#ifdef __SSE2__
  /* maxpd(a, b) is a > b ? a : b lane by lane, as the scalar test below
   * (a NaN overlap is not taken) */
  __m128d mx = _mm_set1_pd(m);
  for (; q + 2 <= ncb; q += 2) {
    __m128d dist = _mm_sqrt_pd(_mm_loadu_pd(d2 + q));
    __m128d idist = _mm_div_pd(_mm_set1_pd(1.0), dist);
    _mm_storeu_pd(n0 + q, _mm_mul_pd(_mm_loadu_pd(l0 + q), idist));
    _mm_storeu_pd(n1 + q, _mm_mul_pd(_mm_loadu_pd(l1 + q), idist));
    _mm_storeu_pd(n2 + q, _mm_mul_pd(_mm_loadu_pd(l2 + q), idist));
    __m128d del = _mm_sub_pd(_mm_loadu_pd(rs + q), dist);
    _mm_storeu_pd(d2 + q, del);
    mx = _mm_max_pd(del, mx);
  }
  double mv[2];
  _mm_storeu_pd(mv, mx);
  m = mv[1] > mv[0] ? mv[1] : mv[0];
#endif
  for (; q < ncb; q++) {
    double dist = sqrt(d2[q]);
    double idist = 1.0 / dist;
    n0[q] = l0[q] * idist;
    n1[q] = l1[q] * idist;
    n2[q] = l2[q] * idist;
    d2[q] = rs[q] - dist;
    if (d2[q] > m)
      m = d2[q];
  }
  return m;
}

/* What the force loop's two halves (geo_block, laws_block) read: the
 * particles' and pairs' arrays and the step's constants, filled once a
 * call of forces_k. */
struct force_ctx {
  const gn_dem_params *p;
  const double *x, *r, *vp, *omp, *v, *om, *pme;
  const uint32_t *nbi, *nbj, *pfj;
  const size_t *pfrow, *nbs;
  size_t pq, pk; /* the next partner (pf_j) and pair to prefetch */
  double *f, *tq, *pfn, *pft, *hist;
  double dt;
  int stretch_half;
  double E0, E1, E2, E01, E02, E12; /* the rate at the step's end */
  double H0, H1, H2, H01, H02, H12; /* the step's affine rate */
  double T[27][3];                  /* the image shifts c L of the codes */
};

/* The sums of a force evaluation's contact laws. */
struct law_sums {
  size_t nsl;
  double W0, W1, W2;
};

/* Software prefetches of what the force loop reads and writes of the
 * partners in pf_j (prefetch_list) of the rows up to ir: position, radius,
 * velocities, force and torque, both ends of each 3-vector (a 24-byte row
 * crosses a cache line in one row of four), and of their pairs' springs
 * and reduced masses; c->pq and c->pk the next to prefetch.  A partner j > i is
 * often first touched in a step as the partner of an earlier row, ahead of the
 * hardware's prefetch of the rows' own streams (a cache miss each at large N);
 * issued for the rows up to PF_ROWS past a block before its geometry, in a loop
 * of its own (in the geometry loop the prefetches' base pointers were
 * spilled: measured, N 1000188, 119.4 -> 110.3 ns a particle-step against
 * the position and radius 16 pairs on and the rest at the pair). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
prefetch_ahead(struct force_ctx *restrict c, size_t ir, const int FR,
               const int MD)
{
#if defined(__GNUC__)
  const double *x = c->x, *r = c->r, *vp = c->vp, *omp = c->omp;
  double *f = c->f, *tq = c->tq;
  const uint32_t *pj = c->pfj;
  size_t q = c->pq, qt = c->pfrow[ir];
  for (; q < qt; q++) {
    const size_t j3 = 3 * (size_t)pj[q];
    __builtin_prefetch(x + j3);
    __builtin_prefetch(x + j3 + 2);
    __builtin_prefetch(r + j3 / 3);
    __builtin_prefetch(vp + j3);
    __builtin_prefetch(vp + j3 + 2);
    __builtin_prefetch(f + j3, 1);
    __builtin_prefetch(f + j3 + 2, 1);
    if (FR) {
      __builtin_prefetch(omp + j3);
      __builtin_prefetch(omp + j3 + 2);
      __builtin_prefetch(tq + j3, 1);
      __builtin_prefetch(tq + j3 + 2, 1);
    }
  }
  c->pq = qt;
  /* the springs and reduced masses of the pairs, a cache line at a time
   * (streams, but one of many the hardware follows: 110.7 -> 107.1 ns at
   * N 1000188 when they were issued pair by pair) */
  size_t kp = c->pk, kt = c->nbs[ir];
  if (FR)
    for (size_t b = 3 * kp * sizeof *c->hist; b < 3 * kt * sizeof *c->hist;
         b += 64)
      __builtin_prefetch((const char *)c->hist + b, 1);
  if (MD)
    for (size_t b = kp * sizeof *c->pme; b < kt * sizeof *c->pme; b += 64)
      __builtin_prefetch((const char *)c->pme + b);
  c->pk = kt;
#else
  (void)c;
  (void)ir;
  (void)FR;
  (void)MD;
#endif
}

/* The geometry of pairs kb..ke-1 (a block): those in contact kept in
 * order, without a branch, gk their offsets k - kb, gbuf their geometry;
 * the others' offsets in gk + cap, their springs set to 0 after the loop;
 * returns the number in contact. */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline size_t
geo_block(const struct force_ctx *restrict c, size_t kb, size_t ke,
          double *restrict gbuf, size_t cap, uint32_t *restrict gk,
          const int FR)
{
  const double *restrict x = c->x, *restrict r = c->r;
  const uint32_t *restrict nbi = c->nbi, *restrict nbj = c->nbj;
  uint32_t *restrict gkn = gk + cap; /* the pairs not in contact */
  size_t ncb = 0;
  for (size_t k = kb; k < ke; k++) {
    const size_t i = nbi[k];
    uint32_t w = nbj[k];
    size_t j = NB_J(w);
    const double *sh = c->T[NB_IMAGE(w)];
    double l0 = x[3 * i] - x[3 * j] + sh[0],
           l1 = x[3 * i + 1] - x[3 * j + 1] + sh[1],
           l2 = x[3 * i + 2] - x[3 * j + 2] + sh[2];
    double d2 = l0 * l0 + l1 * l1 + l2 * l2;
    double rs = r[i] + r[j];
    const size_t in = d2 < rs * rs;
    gbuf[G_L0 * cap + ncb] = l0;
    gbuf[G_L1 * cap + ncb] = l1;
    gbuf[G_L2 * cap + ncb] = l2;
    gbuf[G_D2 * cap + ncb] = d2;
    gbuf[G_RS * cap + ncb] = rs;
    const uint32_t off = (uint32_t)(k - kb);
    /* both stored: the one not taken is overwritten by the next pair of
     * its kind, or is past the end */
    if (FR)
      gkn[off - ncb] = off; /* off - ncb: the pairs not in contact so far */
    gk[ncb] = off;
    ncb += in;
  }
  if (FR)
    /* the springs of the pairs not in contact */
    for (size_t m = 0; m < ke - kb - ncb; m++) {
      double *h = c->hist + 3 * (kb + gkn[m]);
      h[0] = h[1] = h[2] = 0;
    }
  return ncb;
}
/* The contact laws of the ncb contacts of a block (its geometry in gbuf,
 * their offsets from kb in gk, rows from ib): the forces and torques on
 * j into c->f, c->tq, row i's own into its slot of fb, tb, the springs
 * advanced, the sums into s; SV: the pair forces stored (pfn, pft). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
laws_block(const struct force_ctx *restrict c, size_t kb, size_t ib, size_t ncb,
           const double *restrict gbuf, size_t cap, const uint32_t *restrict gk,
           double *restrict fb, double *restrict tb,
           struct law_sums *restrict s, const int FR, const int HZ,
           const int LM, const int MD, const int AF, const int SV)
{
  const gn_dem_params *p = c->p;
  const double *restrict r = c->r, *restrict vp = c->vp, *restrict omp = c->omp,
                         *restrict v = c->v, *restrict om = c->om,
                         *restrict pme = c->pme;
  const uint32_t *restrict nbi = c->nbi, *restrict nbj = c->nbj;
  double *restrict f = c->f, *restrict tq = c->tq, *restrict pfn = c->pfn,
                   *restrict pft = c->pft, *restrict hist = c->hist;
  const double dt = c->dt;
  for (size_t q = 0; q < ncb; q++) {
    const size_t k = kb + gk[q];
    const size_t i = nbi[k];
    size_t j = NB_J(nbj[k]);
    const double ri = r[i], rj = r[j];
    const double l[3]
        = { gbuf[G_L0 * cap + q], gbuf[G_L1 * cap + q], gbuf[G_L2 * cap + q] };
    const double nv[3]
        = { gbuf[G_N0 * cap + q], gbuf[G_N1 * cap + q], gbuf[G_N2 * cap + q] };
    double delta = gbuf[G_DEL * cap + q];
    /* each particle's arrays by a pointer to its row (GCC otherwise shares
     * the offsets 3 j + 1, 3 j + 2 between arrays, a register each) */
    const double *vi = vp + 3 * i, *vj = vp + 3 * j;
    double *fj = f + 3 * j;
    double u[3] = { vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2] };
    if (AF) {
      u[0] += c->E0 * l[0] + c->E01 * l[1] + c->E02 * l[2];
      u[1] += c->E1 * l[1] + c->E12 * l[2];
      u[2] += c->E2 * l[2];
    }
    double ai = ri, aj = rj;
    double uhb[3];
    const double *uh = u;
    if (FR) {
      if (!LM) {
        ai -= 0.5 * delta;
        aj -= 0.5 * delta;
      }
      const double *oi = omp + 3 * i, *oj = omp + 3 * j;
      double wr[3] = { ai * oi[0] + aj * oj[0], ai * oi[1] + aj * oj[1],
                       ai * oi[2] + aj * oj[2] };
      double wn[3];
      gn_cross3(wr, nv, wn);
      u[0] -= wn[0];
      u[1] -= wn[1];
      u[2] -= wn[2];
      if (c->stretch_half) {
        /* the spring stretches with v(t + dt/2) (contact_law); else
         * vp = v, or no stretch */
        const double *hi = om + 3 * i, *hj = om + 3 * j;
        double wh[3] = { ai * hi[0] + aj * hj[0], ai * hi[1] + aj * hj[1],
                         ai * hi[2] + aj * hj[2] };
        gn_cross3(wh, nv, wn);
        uhb[0] = v[3 * i] - v[3 * j] - wn[0];
        uhb[1] = v[3 * i + 1] - v[3 * j + 1] - wn[1];
        uhb[2] = v[3 * i + 2] - v[3 * j + 2] - wn[2];
        if (AF) {
          /* the affine part of the step's displacement (not the rate
           * at its end, which is 0 in the step where a path stops) */
          uhb[0] += c->H0 * l[0] + c->H01 * l[1] + c->H02 * l[2];
          uhb[1] += c->H1 * l[1] + c->H12 * l[2];
          uhb[2] += c->H2 * l[2];
        }
        uh = uhb;
      }
    }
    double rstar = HZ ? ri * rj / (ri + rj) : 0.0;
    double gs = MD ? pme[k] : 1.0;
    double fnm, ft[3];
    int sl;
    contact_law(p, FR, HZ, LM, gs, nv, delta, u, uh, rstar, dt,
                FR ? hist + 3 * k : NULL, &fnm, ft, &sl);
    double F0 = fnm * nv[0] + ft[0], F1 = fnm * nv[1] + ft[1],
           F2 = fnm * nv[2] + ft[2];
    double *fr = fb + 3 * (i - ib);
    fr[0] += F0;
    fr[1] += F1;
    fr[2] += F2;
    if (AF) {
      s->W0 += F0 * l[0];
      s->W1 += F1 * l[1];
      s->W2 += F2 * l[2];
    }
    fj[0] -= F0;
    fj[1] -= F1;
    fj[2] -= F2;
    if (SV)
      pfn[k] = fnm;
    if (FR) {
      if (SV) {
        pft[3 * k] = ft[0];
        pft[3 * k + 1] = ft[1];
        pft[3 * k + 2] = ft[2];
      }
      double t[3];
      gn_cross3(nv, ft, t); /* n x ft */
      double *tr = tb + 3 * (i - ib);
      tr[0] -= ai * t[0];
      tr[1] -= ai * t[1];
      tr[2] -= ai * t[2];
      double *tj = tq + 3 * j;
      tj[0] -= aj * t[0];
      tj[1] -= aj * t[1];
      tj[2] -= aj * t[2];
      s->nsl += (size_t)sl;
    }
  }
}

/* One instance of the force loop per combination of friction, hertz,
 * lammps and mass damping (the flags are constants in each): the forces
 * and torques, the tangential springs advanced by v_t dt (dt = 0: the
 * forces of the initial state, as LAMMPS's setup does), the contact
 * counts and the largest overlap.  Newton's third law on a half list.
 * By blocks of rows: the pairs' geometry (branch vector, contact) with
 * the pairs in contact kept in gbuf and gk (geo_block), their normals and
 * overlaps (geo_normals), then their contact laws in one loop
 * (laws_block), each in a loop of its own: the square root and division
 * of one pair do not wait for the contact law of the one before (a chain
 * too long for the processor to overlap two pairs of one loop).  The
 * contact laws in two copies, with and without the stores of the pair
 * forces (observed steps), so that the test is not in the loop; at large
 * N the partners' rows prefetched a block ahead (prefetch_ahead). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
forces_k(const gn_dem *d, double dt, size_t i0, size_t i1, double *restrict f,
         double *restrict tq, double *restrict gbuf, uint32_t *restrict gk,
         struct force_acc *acc, const int FR, const int HZ, const int LM,
         const int MD, const int AF, const size_t CAP)
{
  double fb[3 * GEO_ROWS], tb[3 * GEO_ROWS]; /* the block's rows' own sums */
  /* CAP: the block buffer's column length as a constant (the columns at
   * fixed offsets from one register), or 0: d->geo_cap */
  const size_t cap = CAP ? CAP : d->geo_cap;
  struct force_ctx c;
  c.p = &d->p;
  c.x = d->x;
  c.r = d->r;
  /* lammps: the forces take v(t + dt/2) itself */
  c.vp = LM ? d->v : d->vp;
  c.omp = LM ? d->om : d->omp;
  c.v = d->v;
  c.om = d->om;
  c.pme = d->pmeff;
  c.nbi = d->nb_i;
  c.nbj = d->nb_j;
  c.pfj = d->pf_j;
  c.f = f;
  c.tq = tq;
  c.pfn = d->pfn;
  c.pft = d->pft;
  c.hist = d->xi;
  c.dt = dt;
  c.stretch_half = FR && !LM && dt != 0;
  for (unsigned m = 0; m < 27; m++) {
    double cx = (double)(m % 3) - 1.0, cy = (double)((m / 3) % 3) - 1.0,
           cz = (double)(m / 9) - 1.0;
    /* cx A + cy B + cz C; with no tilt the terms added are 0 */
    c.T[m][0] = cx * d->L[0] + cy * d->T[0] + cz * d->T[1];
    c.T[m][1] = cy * d->L[1] + cz * d->T[2];
    c.T[m][2] = cz * d->L[2];
  }
  c.E0 = AF ? d->Edot[0] : 0.0;
  c.E1 = AF ? d->Edot[1] : 0.0;
  c.E2 = AF ? d->Edot[2] : 0.0;
  c.H0 = AF ? d->Eh[0] : 0.0;
  c.H1 = AF ? d->Eh[1] : 0.0;
  c.H2 = AF ? d->Eh[2] : 0.0;
  /* the off-diagonal (shear) parts: E.l = (E00 l0 + E01 l1 + E02 l2,
   * E11 l1 + E12 l2, E22 l2) */
  c.E01 = AF ? d->Eo[0] : 0.0;
  c.E02 = AF ? d->Eo[1] : 0.0;
  c.E12 = AF ? d->Eo[2] : 0.0;
  c.H01 = AF ? d->Eho[0] : 0.0;
  c.H02 = AF ? d->Eho[1] : 0.0;
  c.H12 = AF ? d->Eho[2] : 0.0;
  const int save = d->save_pairs;
  /* software prefetches when the particles outgrow the caches */
  const int pf = d->n >= PF_MIN_N && d->pf_row;
  const size_t *restrict nbs = d->nb_start;
  c.nbs = nbs;
  c.pfrow = d->pf_row;
  c.pk = nbs[i0];
  c.pq = pf ? d->pf_row[i0] : 0;
  /* f and tq were zeroed by the first half of the step (kick_drift_k),
   * or are zero at the start (gn_dem_create) */
  size_t nc = 0;
  double maxdel = 0;
  struct law_sums s = { 0, 0, 0, 0 };
  for (size_t ib = i0, ie; ib < i1; ib = ie) {
    /* a block of at most GEO_ROWS rows and geo_cap pairs (a row has at
     * most row_max <= geo_cap) */
    const size_t kb = nbs[ib];
    ie = ib + 1;
    while (ie < i1 && ie - ib < GEO_ROWS && nbs[ie + 1] - kb <= cap)
      ie++;
    const size_t ke = nbs[ie];
    if (save && ke > kb) {
      /* no stale force for a pair that the observables find in contact
       * at other positions (lammps = 1: after the map; ke > kb: the
       * arrays are NULL while the list has no pair) */
      memset(c.pfn + kb, 0, (ke - kb) * sizeof *c.pfn);
      if (FR)
        memset(c.pft + 3 * kb, 0, 3 * (ke - kb) * sizeof *c.pft);
    }
    if (pf)
      prefetch_ahead(&c, ie + PF_ROWS < i1 ? ie + PF_ROWS : i1, FR, MD);
    size_t ncb = geo_block(&c, kb, ke, gbuf, cap, gk, FR);
    /* the contacts' distance, normal and overlap (two at a time where
     * the processor has SSE2: the same roundings as one by one) */
    maxdel = geo_normals(gbuf, cap, ncb, maxdel);
    /* then the contact laws: row i's own sums are added in order into
     * its slot of fb, tb (zero at the block's start) and added to f, tq
     * after the loop: the sums of a loop per row, without the
     * mispredicted branch at the end of each row's few contacts (and
     * without six running sums in registers, which the loop has too few
     * of: they were spilled) */
    memset(fb, 0, 3 * (ie - ib) * sizeof *fb);
    if (FR)
      memset(tb, 0, 3 * (ie - ib) * sizeof *tb);
    if (save)
      laws_block(&c, kb, ib, ncb, gbuf, cap, gk, fb, tb, &s, FR, HZ, LM, MD, AF,
                 1);
    else
      laws_block(&c, kb, ib, ncb, gbuf, cap, gk, fb, tb, &s, FR, HZ, LM, MD, AF,
                 0);
    nc += ncb;
    /* the rows' own sums: their partners j > i of this block and the
     * blocks before have all been added */
    for (size_t i = ib; i < ie; i++) {
      const double *fr = fb + 3 * (i - ib);
      f[3 * i] += fr[0];
      f[3 * i + 1] += fr[1];
      f[3 * i + 2] += fr[2];
      if (FR) {
        const double *tr = tb + 3 * (i - ib);
        tq[3 * i] += tr[0];
        tq[3 * i + 1] += tr[1];
        tq[3 * i + 2] += tr[2];
      }
    }
  }
  acc->nc = nc;
  acc->nsl = s.nsl;
  acc->maxdel = maxdel;
  acc->W[0] = s.W0;
  acc->W[1] = s.W1;
  acc->W[2] = s.W2;
}

#define FORCES_CASE(c)                                                         \
  case c:                                                                      \
    forces_k(d, dt, i0, i1, f, tq, g, gk, acc, (c)&1, ((c) >> 1) & 1,          \
             ((c) >> 2) & 1, ((c) >> 3) & 1, ((c) >> 4) & 1, GEO_BLOCK);       \
    break

/* The forces of rows i0..i1-1 and their partners into f, tq (zero where
 * written, on entry), the partial sums into acc: by the instance of the
 * flags when no row has more than GEO_BLOCK pairs (the block buffer's
 * columns GEO_BLOCK long), else by one instance that tests the flags
 * (the same operations: the same results). */
static void
forces_rows(const gn_dem *d, double dt, size_t i0, size_t i1, double *f,
            double *tq, double *g, uint32_t *gk, struct force_acc *acc)
{
  const gn_dem_params *p = &d->p;
  int affine = d->Edot[0] != 0 || d->Edot[1] != 0 || d->Edot[2] != 0
               || d->Eh[0] != 0 || d->Eh[1] != 0 || d->Eh[2] != 0
               || d->Eo[0] != 0 || d->Eo[1] != 0 || d->Eo[2] != 0
               || d->Eho[0] != 0 || d->Eho[1] != 0 || d->Eho[2] != 0
               || d->servo; /* the servo needs the virial */
  int key = (d->friction ? 1 : 0) | (p->model == GN_DEM_MODEL_HERTZ ? 2 : 0)
            | (p->lammps ? 4 : 0) | (p->damping == GN_DEM_DAMPING_MASS ? 8 : 0)
            | (affine ? 16 : 0);
  if (d->geo_cap != GEO_BLOCK) {
    forces_k(d, dt, i0, i1, f, tq, g, gk, acc, key & 1, (key >> 1) & 1,
             (key >> 2) & 1, (key >> 3) & 1, (key >> 4) & 1, 0);
    return;
  }
  switch (key) {
    FORCES_CASE(0);
    FORCES_CASE(1);
    FORCES_CASE(2);
    FORCES_CASE(3);
    FORCES_CASE(4);
    FORCES_CASE(5);
    FORCES_CASE(6);
    FORCES_CASE(7);
    FORCES_CASE(8);
    FORCES_CASE(9);
    FORCES_CASE(10);
    FORCES_CASE(11);
    FORCES_CASE(12);
    FORCES_CASE(13);
    FORCES_CASE(14);
    FORCES_CASE(15);
    FORCES_CASE(16);
    FORCES_CASE(17);
    FORCES_CASE(18);
    FORCES_CASE(19);
    FORCES_CASE(20);
    FORCES_CASE(21);
    FORCES_CASE(22);
    FORCES_CASE(23);
    FORCES_CASE(24);
    FORCES_CASE(25);
    FORCES_CASE(26);
    FORCES_CASE(27);
    FORCES_CASE(28);
    FORCES_CASE(29);
    FORCES_CASE(30);
  default:
    forces_k(d, dt, i0, i1, f, tq, g, gk, acc, 1, 1, 1, 1, 1, GEO_BLOCK);
    break;
  }
}

/* The force partition: trow[t] the first row of partition t, rows split
 * where the list's pairs are split in nt equal parts. */
static void
partition(gn_dem *d)
{
  int nt = d->nthreads;
  size_t i = 0;
  d->trow[0] = 0;
  for (int t = 1; t < nt; t++) {
    size_t target = d->npairs / (size_t)nt * (size_t)t
                    + d->npairs % (size_t)nt * (size_t)t / (size_t)nt;
    while (i < d->n && d->nb_start[i] < target)
      i++;
    d->trow[t] = i;
  }
  d->trow[nt] = d->n;
  d->part_ok = 1;
}

/* The forces; the tangential springs advance by v_t dt unless setup = 1
 * (the forces of the initial state, as LAMMPS's setup does).  With nt > 1
 * threads, partition t >= 1 sums into its own arrays, zeroed from its
 * first row on (its pairs' partners j > i come after it), and these are
 * added to partition 0's (d->f, d->tq) in the order t = 1, 2, ...: a
 * fixed order, so that a run with the same threads repeats itself bit for
 * bit (and one thread is the serial loop itself). */
static void
forces(gn_dem *d, int setup)
{
  const gn_dem_params *p = &d->p;
  double dt = setup ? 0.0 : d->dt;
  size_t n = d->n, n3 = 3 * n;
  int nt = d->nthreads, fr = d->friction;
  struct force_acc a;
  if (nt <= 1) {
    forces_rows(d, dt, 0, n, d->f, d->tq, d->geo, d->geo_k, &a);
  } else {
    if (!d->part_ok)
      partition(d);
    PAR_FOR
    for (int t = 0; t < nt; t++) {
      size_t i0 = d->trow[t], i1 = d->trow[t + 1];
      double *f = d->f, *tq = d->tq;
      if (t > 0) {
        f = d->tf + (size_t)(t - 1) * n3;
        memset(f + 3 * i0, 0, 3 * (n - i0) * sizeof *f);
        if (fr) {
          tq = d->ttq + (size_t)(t - 1) * n3;
          memset(tq + 3 * i0, 0, 3 * (n - i0) * sizeof *tq);
        }
      }
      forces_rows(d, dt, i0, i1, f, tq, d->geo + (size_t)t * GEO_N * d->geo_cap,
                  d->geo_k + (size_t)t * 2 * d->geo_cap, &d->tacc[t]);
    }
    PAR_FOR
    for (int t = 0; t < nt; t++) {
      size_t k0 = 3 * (n * (size_t)t / (size_t)nt),
             k1 = 3 * (n * (size_t)(t + 1) / (size_t)nt);
      for (int u = 1; u < nt; u++) {
        size_t b = 3 * d->trow[u] > k0 ? 3 * d->trow[u] : k0;
        const double *src = d->tf + (size_t)(u - 1) * n3;
        for (size_t k = b; k < k1; k++)
          d->f[k] += src[k];
        if (fr) {
          src = d->ttq + (size_t)(u - 1) * n3;
          for (size_t k = b; k < k1; k++)
            d->tq[k] += src[k];
        }
      }
    }
    a = d->tacc[0];
    for (int t = 1; t < nt; t++) {
      const struct force_acc *b = &d->tacc[t];
      a.nc += b->nc;
      a.nsl += b->nsl;
      if (b->maxdel > a.maxdel)
        a.maxdel = b->maxdel;
      for (int c = 0; c < 3; c++)
        a.W[c] += b->W[c];
    }
  }
  d->ncontact = a.nc;
  d->nslide = a.nsl;
  d->max_delta = a.maxdel;
  memcpy(d->W, a.W, sizeof d->W);
  const double *vp = p->lammps ? d->v : d->vp;
  if (p->gb > 0)
    for (size_t k = 0; k < n3; k++)
      d->f[k] -= p->gb * vp[k];
  if (d->friction && p->gbr > 0) {
    const double *omp = p->lammps ? d->om : d->omp;
    for (size_t k = 0; k < n3; k++)
      d->tq[k] -= p->gbr * omp[k];
  }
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
      size_t j = NB_J(d->nb_j[k]);
      double l[3];
      double d2 = branch(d->x, d->L, d->T, i, j, l);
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

/* ------------------------------------------------------------- create */

static void
free_threads(gn_dem *d)
{
  if (d->tb_j)
    for (int t = 0; t < d->nthreads; t++)
      free(d->tb_j[t]);
  free(d->tb_j);
  free(d->tb_cap);
  free(d->trow);
  free(d->tf);
  free(d->ttq);
  free(d->tacc);
  d->tb_j = NULL;
  d->tb_cap = NULL;
  d->trow = NULL;
  d->tf = d->ttq = NULL;
  d->tacc = NULL;
  d->nthreads = 1;
  d->part_ok = 0;
}

int
gn_dem_threads_available(void)
{
#ifdef _OPENMP
  return 1;
#else
  return 0;
#endif
}

int
gn_dem_set_threads(gn_dem *d, int nthreads, gn_errctx *e)
{
  if (nthreads < 1 || nthreads > GN_DEM_MAX_THREADS)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "threads %d: must be in 1 .. %d",
                        nthreads, GN_DEM_MAX_THREADS);
  if (nthreads > 1 && !gn_dem_threads_available())
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "threads %d: granum was built without OpenMP "
                        "(configure --enable-openmp)",
                        nthreads);
  if (nthreads == d->nthreads)
    return GN_OK;
  free_threads(d);
  if (nthreads == 1)
    return GN_OK;
  size_t n3 = 3 * d->n, nt = (size_t)nthreads;
  if (n3 > SIZE_MAX / sizeof(double) / nt)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  d->tb_j = calloc(nt, sizeof *d->tb_j);
  d->tb_cap = calloc(nt, sizeof *d->tb_cap);
  d->trow = calloc(nt + 1, sizeof *d->trow);
  d->tacc = calloc(nt, sizeof *d->tacc);
  d->tf = dem_zalloc((nt - 1) * n3, sizeof *d->tf);
  if (d->friction)
    d->ttq = dem_zalloc((nt - 1) * n3, sizeof *d->ttq);
  if (!d->tb_j || !d->tb_cap || !d->trow || !d->tacc || !d->tf
      || (d->friction && !d->ttq)) {
    free_threads(d);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  d->nthreads = nthreads;
  if (reserve_geo(d) != GN_OK) {
    free_threads(d);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  return GN_OK;
}

int
gn_dem_get_threads(const gn_dem *d)
{
  return d->nthreads;
}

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
  free(d->khm);
  free(d->khi);
  free(d->vp);
  free(d->omp);
  free(d->du);
  free(d->nb_start);
  free(d->nb_j);
  free(d->nb_i);
  free(d->pf_j);
  free(d->pf_row);
  free(d->pf_last);
  free(d->geo);
  free(d->geo_k);
  free(d->pfn);
  free(d->pmeff);
  free(d->xi);
  free(d->pft);
  free(d->old_start);
  free(d->old_j);
  free(d->old_xi);
  free(d->id);
  free(d->cell_rank);
  free(d->cell_start);
  free(d->cell_order);
  free(d->perm);
  free(d->inv);
  free(d->scratch);
  free(d->scratch1);
  free(d->scratch_id);
  free_threads(d);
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
  BAD(p->damping != GN_DEM_DAMPING_VISCOSITY
          && p->damping != GN_DEM_DAMPING_MASS,
      "unknown damping");
  BAD(!(p->max_overlap >= 0) || !isfinite(p->max_overlap),
      "max_overlap must be >= 0");
  BAD(p->model == GN_DEM_MODEL_HERTZ
          && !(p->hertz_overlap > 0 && p->hertz_overlap < 1),
      "hertz_overlap not in (0, 1)");
#undef BAD
  return GN_OK;
}

/* LAMMPS's restricted triclinic limits on the tilts T = (xy, xz, yz) of a
 * box of edges L: |xy|, |xz| <= L_x/2, |yz| <= L_y/2 (false for NaN) */
static int
tilt_within(const double T[3], const double L[3])
{
  return fabs(T[0]) <= 0.5 * L[0] && fabs(T[1]) <= 0.5 * L[0]
         && fabs(T[2]) <= 0.5 * L[1];
}

#define ALLOC(ptr, count)                                                      \
  do {                                                                         \
    (ptr) = dem_zalloc((count), sizeof *(ptr));                                \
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
  return gn_dem_create_tilted(dp, pin, n, L, NULL, x, r, v, omega, e);
}

int
gn_dem_create_tilted(gn_dem **dp, const gn_dem_params *pin, size_t n,
                     const double L[3], const double tilt[3], const double *x,
                     const double *r, const double *v, const double *omega,
                     gn_errctx *e)
{
  *dp = NULL;
  gn_dem_params p = *pin;
  resolve_params(&p);
  int rc = check_params(&p, e);
  if (rc != GN_OK)
    return rc;
  if (n < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "no particles");
  if (n >= NB_MAXN || n > SIZE_MAX / 64)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "too many particles");
  for (int a = 0; a < 3; a++)
    if (!(L[a] > 0) || !isfinite(L[a]))
      return gn_error_set(e, GN_EINVAL, NULL, 0, "box lengths must be > 0");
  double T[3] = { 0, 0, 0 };
  if (tilt) {
    memcpy(T, tilt, sizeof T);
    /* LAMMPS's restricted triclinic limits, as gn_dem_run_shear's */
    if (!tilt_within(T, L))
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "tilt %.6g %.6g %.6g beyond half the box (|xy|, "
                          "|xz| <= L_x/2, |yz| <= L_y/2)",
                          T[0], T[1], T[2]);
  }
  gn_dem *d = calloc(1, sizeof *d);
  if (!d)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  d->p = p;
  d->n = n;
  d->nthreads = 1;
  d->friction = p.mu > 0;
  memcpy(d->L, L, sizeof d->L);
  memcpy(d->T, T, sizeof d->T);
  memcpy(d->T0, T, sizeof d->T0);
  memcpy(d->T1, T, sizeof d->T1);
  d->tilted = T[0] != 0 || T[1] != 0 || T[2] != 0;
  ALLOC(d->x, 3 * n);
  ALLOC(d->v, 3 * n);
  ALLOC(d->f, 3 * n);
  ALLOC(d->vp, 3 * n);
  ALLOC(d->du, 3 * n);
  ALLOC(d->r, n);
  ALLOC(d->m, n);
  ALLOC(d->khm, n);
  ALLOC(d->nb_start, n + 1);
  ALLOC(d->old_start, n + 1);
  ALLOC(d->id, n);
  ALLOC(d->perm, n);
  ALLOC(d->inv, n);
  ALLOC(d->cell_order, n);
  ALLOC(d->scratch, 3 * n);
  ALLOC(d->scratch1, n);
  ALLOC(d->scratch_id, n);
  for (size_t i = 0; i < n; i++)
    d->id[i] = i;
  if (d->friction) {
    ALLOC(d->om, 3 * n);
    ALLOC(d->omp, 3 * n);
    ALLOC(d->tq, 3 * n);
    ALLOC(d->inertia, n);
    ALLOC(d->khi, n);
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
      /* a tilted box: wrapped by build_list (wrap_h) */
      d->x[3 * i + a] = d->tilted ? x[3 * i + a] : wrap(x[3 * i + a], L[a]);
      d->v[3 * i + a] = v ? v[3 * i + a] : 0.0;
      if (d->friction)
        d->om[3 * i + a] = omega ? omega[3 * i + a] : 0.0;
    }
  }
  d->skin = p.skin * d->rmin;
  double mmin = p.density * 4.0 / 3.0 * M_PI * pow(d->rmin, 3);
  double tc;
  if (gn_dem_contact_time(&p, 0.5 * mmin, 0.5 * d->rmin, &tc) != GN_OK) {
    gn_dem_free(&d);
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "no contact duration (overdamped: g_n >= 2 sqrt(m* "
                        "k_n) for the smallest pair)");
  }
  if (p.dt > 0) {
    if (p.dt > 0.5 * tc) {
      gn_dem_free(&d);
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "time step %.6g exceeds t_c/2 = %.6g of the "
                          "smallest pair (stiffness and mass)",
                          p.dt, 0.5 * tc);
    }
    d->dt = p.dt;
  } else {
    d->dt = p.dt_factor * tc;
  }
  d->shape = GN_DEM_SHAPE_HOLD;
  memcpy(d->L0, L, sizeof d->L0);
  memcpy(d->L1, L, sizeof d->L1);
  if ((rc = build_list(d, e)) != GN_OK) {
    gn_dem_free(&d);
    return rc;
  }
  /* f = 0 so far: vp = v */
  memcpy(d->vp, d->v, 3 * n * sizeof *d->vp);
  if (d->friction)
    memcpy(d->omp, d->om, 3 * n * sizeof *d->omp);
  d->save_pairs = 1;
  forces(d, 1);
  *dp = d;
  return GN_OK;
}

static int
gn_dem_create_gas_gsl(gn_dem **dp, const gn_dem_params *p, const gn_dem_gas *g,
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

int
gn_dem_create_gas(gn_dem **dp, const gn_dem_params *p, const gn_dem_gas *g,
                  gn_errctx *e)
{
  gni_gsl_enter();
  int v = gn_dem_create_gas_gsl(dp, p, g, e);
  gni_gsl_leave();
  return v;
}

/* --------------------------------------------------------------- step */

/* The kicks' per-particle constants dt/(2 m_i), dt/(2 I_i) for the step
 * d->dt: made when the step changes (not a division a particle and kick;
 * a list build re-orders them with the particles). */
static void
kick_consts(gn_dem *d)
{
  double h = 0.5 * d->dt;
  for (size_t i = 0; i < d->n; i++)
    d->khm[i] = h / d->m[i];
  if (d->friction)
    for (size_t i = 0; i < d->n; i++)
      d->khi[i] = h / d->inertia[i];
  d->kick_dt = d->dt;
}

/* A half-kick of one row's 3-vector w (v or omega) by k t (k = dt/2m or
 * dt/2I, t the force or torque), after the last step's pending second
 * half-kick when pk (kick_rows, the same operations in the same order);
 * the new w in *w0..*w2 and, when pred is not NULL, the next half-kick's
 * prediction w + k t in pred. */
static inline void
kick3(double *restrict w, const double *t, double k, int pk,
      double *restrict pred, double *w0, double *w1, double *w2)
{
  double a = w[0], b = w[1], c = w[2];
  if (pk) {
    a += k * t[0];
    b += k * t[1];
    c += k * t[2];
  }
  a += k * t[0];
  b += k * t[1];
  c += k * t[2];
  w[0] = a;
  w[1] = b;
  w[2] = c;
  if (pred) {
    pred[0] = a + k * t[0];
    pred[1] = b + k * t[1];
    pred[2] = c + k * t[2];
  }
  *w0 = a;
  *w1 = b;
  *w2 = c;
}

/* The first half of a step: kick v += a dt/2, drift x += v dt, the box's
 * affine map by s[a] (SC = 1 when some s[a] != 1), the predicted
 * velocities (vp = v + a dt/2; not with lammps), the displacement since
 * the list build (the positions are wrapped at the builds).  Returns the
 * largest squared displacement since the build; *sum the sum of the new
 * coordinates and velocities (non-finite when one of them is) and *v2max
 * the largest squared velocity.  Written out per axis (GCC -O2 keeps
 * loops over the axes). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void
kick_drift_k(const gn_dem *d, const double s[6], size_t i0, size_t i1,
             struct force_acc *out, const int FR, const int LM, const int SC,
             const int PK)
{
  double dt = d->dt;
  double *restrict x = d->x, *restrict v = d->v, *restrict du = d->du;
  double *restrict vp = d->vp, *restrict om = d->om, *restrict omp = d->omp;
  const double *restrict khm = d->khm, *restrict khi = d->khi;
  /* f, tq are read (the kick) and then zeroed for the next forces: one
   * pointer each, no restrict between the two uses */
  const double *f = d->f, *tq = d->tq;
  double *fz = d->f, *tz = d->tq;
  const double s0 = s[0], s1 = s[1], s2 = s[2];
  double maxdu2 = 0, acc = 0, vmax = 0;
  for (size_t i = i0; i < i1; i++) {
    double im = khm[i];
    double *xx = x + 3 * i, *vv = v + 3 * i, *uu = du + 3 * i;
    const double *ff = f + 3 * i;
    double v0, v1, v2;
    kick3(vv, ff, im, PK, LM ? NULL : vp + 3 * i, &v0, &v1, &v2);
    double x0 = xx[0] + v0 * dt, x1 = xx[1] + v1 * dt, x2 = xx[2] + v2 * dt;
    if (SC == 2) {
      /* a sheared map: x -> M x, M upper triangular (s[3..5] = M01 M02
       * M12) */
      x0 = s0 * x0 + s[3] * x1 + s[4] * x2;
      x1 = s1 * x1 + s[5] * x2;
      x2 *= s2;
    } else if (SC) {
      x0 *= s0;
      x1 *= s1;
      x2 *= s2;
    }
    xx[0] = x0;
    xx[1] = x1;
    xx[2] = x2;
    double u0 = uu[0] + v0 * dt, u1 = uu[1] + v1 * dt, u2 = uu[2] + v2 * dt;
    uu[0] = u0;
    uu[1] = u1;
    uu[2] = u2;
    acc += (x0 + x1 + x2) + (v0 + v1 + v2);
    double q = u0 * u0 + u1 * u1 + u2 * u2, w = v0 * v0 + v1 * v1 + v2 * v2;
    fz[3 * i] = fz[3 * i + 1] = fz[3 * i + 2] = 0; /* for the forces */
    if (q > maxdu2)
      maxdu2 = q;
    if (w > vmax)
      vmax = w;
    if (FR) {
      double ii = khi[i];
      double *oo = om + 3 * i;
      const double *tt = tq + 3 * i;
      double o0, o1, o2;
      kick3(oo, tt, ii, PK, LM ? NULL : omp + 3 * i, &o0, &o1, &o2);
      tz[3 * i] = tz[3 * i + 1] = tz[3 * i + 2] = 0;
    }
  }
  out->sum = acc;
  out->v2max = vmax;
  out->du2max = maxdu2;
}

/* The first half of a step over rows i0..i1-1 (the instance for the
 * flags; pk: the last step's second half-kick first, in the same loop). */
#define KD(FR, LM, SC)                                                         \
  (pk ? kick_drift_k(d, s, i0, i1, out, FR, LM, SC, 1)                         \
      : kick_drift_k(d, s, i0, i1, out, FR, LM, SC, 0))
static void
kick_drift_rows(const gn_dem *d, const double s[6], int scale, int pk,
                size_t i0, size_t i1, struct force_acc *out)
{
  int fr = d->friction, lm = d->p.lammps;
  if (scale == 2) {
    /* a sheared map (rare: the shear stages) */
    if (fr)
      lm ? KD(1, 1, 2) : KD(1, 0, 2);
    else
      lm ? KD(0, 1, 2) : KD(0, 0, 2);
    return;
  }
  if (fr) {
    if (lm)
      scale ? KD(1, 1, 1) : KD(1, 1, 0);
    else
      scale ? KD(1, 0, 1) : KD(1, 0, 0);
  } else {
    if (lm)
      scale ? KD(0, 1, 1) : KD(0, 1, 0);
    else
      scale ? KD(0, 0, 1) : KD(0, 0, 0);
  }
}
#undef KD

/* The second half: kick v += a dt/2. */
static void
kick_rows(gn_dem *d, size_t i0, size_t i1)
{
  double *restrict v = d->v, *restrict om = d->om;
  const double *restrict f = d->f, *restrict tq = d->tq, *restrict khm = d->khm,
                         *restrict khi = d->khi;
  for (size_t i = i0; i < i1; i++) {
    double im = khm[i];
    v[3 * i] += im * f[3 * i];
    v[3 * i + 1] += im * f[3 * i + 1];
    v[3 * i + 2] += im * f[3 * i + 2];
  }
  if (d->friction)
    for (size_t i = i0; i < i1; i++) {
      double ii = khi[i];
      om[3 * i] += ii * tq[3 * i];
      om[3 * i + 1] += ii * tq[3 * i + 1];
      om[3 * i + 2] += ii * tq[3 * i + 2];
    }
}

/* The second half-kick of the last step, done now (kick_pending). */
static void
kick_pending_flush(gn_dem *d)
{
  size_t n = d->n;
  int nt = d->nthreads;
  if (nt <= 1) {
    kick_rows(d, 0, n);
  } else {
    PAR_FOR
    for (int t = 0; t < nt; t++)
      kick_rows(d, n * (size_t)t / (size_t)nt,
                n * (size_t)(t + 1) / (size_t)nt);
  }
  d->kick_pending = 0;
}

/* The box's map x -> M x at the end of a step (lammps = 1): M diagonal
 * s[0..2], its off-diagonal M01 M02 M12 in s[3..5]. */
static void
map_rows(gn_dem *d, const double s[6])
{
  double *restrict x = d->x;
  const double s0 = s[0], s1 = s[1], s2 = s[2];
  if (s[3] != 0 || s[4] != 0 || s[5] != 0) {
    for (size_t i = 0; i < d->n; i++) {
      double *p = x + 3 * i;
      p[0] = s0 * p[0] + s[3] * p[1] + s[4] * p[2];
      p[1] = s1 * p[1] + s[5] * p[2];
      p[2] *= s2;
    }
    return;
  }
  for (size_t i = 0; i < d->n; i++) {
    x[3 * i] *= s0;
    x[3 * i + 1] *= s1;
    x[3 * i + 2] *= s2;
  }
}

/* Upper-triangular 3x3 matrices as (d0, d1, d2, o01, o02, o12).  The box
 * h = (L0 T0 T1; 0 L1 T2; 0 0 L2) (columns A, B, C). */
static void
tri_mul(const double a[6], const double b[6], double c[6])
{
  c[0] = a[0] * b[0];
  c[1] = a[1] * b[1];
  c[2] = a[2] * b[2];
  c[3] = a[0] * b[3] + a[3] * b[1];
  c[4] = a[0] * b[4] + a[3] * b[5] + a[4] * b[2];
  c[5] = a[1] * b[5] + a[5] * b[2];
}

static void
tri_inv(const double a[6], double c[6])
{
  c[0] = 1 / a[0];
  c[1] = 1 / a[1];
  c[2] = 1 / a[2];
  c[3] = -a[3] / (a[0] * a[1]);
  c[5] = -a[5] / (a[1] * a[2]);
  c[4] = (a[3] * a[5] - a[4] * a[1]) / (a[0] * a[1] * a[2]);
}

static void
box_h(const double L[3], const double T[3], double h[6])
{
  h[0] = L[0];
  h[1] = L[1];
  h[2] = L[2];
  h[3] = T[0];
  h[4] = T[1];
  h[5] = T[2];
}

/* Bounds of the singular values of the upper-triangular a: sigma_max <=
 * sqrt(|a|_1 |a|_inf), sigma_min >= 1/sqrt(|a^-1|_1 |a^-1|_inf). */
static void
tri_sv_bounds(const double a[6], double *smin, double *smax)
{
  double ai[6];
  tri_inv(a, ai);
  const double *m[2] = { a, ai };
  double nrm[2];
  for (int q = 0; q < 2; q++) {
    const double *t = m[q];
    double c0 = fabs(t[0]), c1 = fabs(t[3]) + fabs(t[1]),
           c2 = fabs(t[4]) + fabs(t[5]) + fabs(t[2]);
    double r0 = fabs(t[0]) + fabs(t[3]) + fabs(t[4]),
           r1 = fabs(t[1]) + fabs(t[5]), r2 = fabs(t[2]);
    double n1 = fmax(c0, fmax(c1, c2)), ni = fmax(r0, fmax(r1, r2));
    nrm[q] = sqrt(n1 * ni);
  }
  *smax = nrm[0];
  *smin = 1 / nrm[1];
}

/* A run-time failure at the current step (GN_EDOM): the state is left as
 * it is, the message names the step. */
static int
unstable(gn_dem *d, gn_errctx *e, const char *what, size_t row)
{
  const double *x = d->x + 3 * row, *v = d->v + 3 * row;
  return gn_error_set(e, GN_EDOM, NULL, 0,
                      "step %ld: particle %zu %s (x %.6g %.6g %.6g, v %.6g "
                      "%.6g %.6g): time step too large for the stiffness "
                      "and mass?",
                      d->step, d->id[row] + 1, what, x[0], x[1], x[2], v[0],
                      v[1], v[2]);
}

/* The walls of the servo axes (imole-2014 Eq. 3) after a step: the
 * stress sigma_aa = (sum m v_a^2 + sum f_a l_a)/V of the new state, the
 * wall velocities advanced by dt (the lengths follow in the next step's
 * path: symplectic Euler). */
static void
servo_update(gn_dem *d)
{
  double K[3] = { 0, 0, 0 };
  for (size_t i = 0; i < d->n; i++) {
    const double *v = d->v + 3 * i;
    K[0] += d->m[i] * v[0] * v[0];
    K[1] += d->m[i] * v[1] * v[1];
    K[2] += d->m[i] * v[2] * v[2];
  }
  double V = d->L[0] * d->L[1] * d->L[2], dt = d->dt;
  double pm = 0, Lg = 1;
  int np = 0;
  for (int a = 0; a < 3; a++) {
    double sig = (K[a] + d->W[a]) / V;
    if (d->c.axis[a] == GN_DEM_AXIS_STRESS) {
      double F = (sig - d->c.target[a]) * V / d->L[a];
      d->Lw[a] += dt * (F - d->gw * d->Lw[a]) / d->mw;
    } else if (d->c.axis[a] == GN_DEM_AXIS_PRESSURE) {
      pm += sig;
      Lg *= d->L[a];
      np++;
    }
  }
  if (np) {
    pm /= np;
    Lg = pow(Lg, 1.0 / np);
    double F = (pm - d->c.pressure) * V / Lg;
    d->Lwp += dt * (F - d->gw * d->Lwp) / d->mw;
  }
}

static int
one_step(gn_dem *d, gn_errctx *e)
{
  size_t n = d->n;
  double dt = d->dt;
  d->step++;
  d->time += dt;
  double Lnew[3], Ldot[3], s[6] = { 1, 1, 1, 0, 0, 0 }, Tnew[3], Tdot[3];
  path(d, d->time - d->t0, Lnew, Ldot, Tnew, Tdot);
  int scale = 0;
  for (int a = 0; a < 3; a++) {
    s[a] = Lnew[a] / d->L[a];
    if (s[a] != 1.0)
      scale = 1;
  }
  /* a tilted box: the map M = h_new h_old^-1 (upper triangular; its
   * diagonal the s_a above), the affine rates E = hdot h^-1 at the step's
   * end and Eh = (1 - M^-1)/dt of the step */
  int shear = Tnew[0] != d->T[0] || Tnew[1] != d->T[1] || Tnew[2] != d->T[2];
  double Mi[6] = { 0 }, Eof[3] = { 0, 0, 0 };
  if (shear || d->tilted) {
    double ho[6], hn[6], hoi[6], hni[6], M[6], hd[6], E[6];
    box_h(d->L, d->T, ho);
    box_h(Lnew, Tnew, hn);
    tri_inv(ho, hoi);
    tri_inv(hn, hni);
    tri_mul(hn, hoi, M);
    tri_mul(ho, hni, Mi);
    box_h(Ldot, Tdot, hd);
    tri_mul(hd, hni, E);
    for (int q = 0; q < 3; q++) {
      s[3 + q] = M[3 + q];
      Eof[q] = E[3 + q];
    }
    if (s[3] != 0 || s[4] != 0 || s[5] != 0)
      scale = 2;
  }
  /* lammps = 1: LAMMPS's fix deform (remap x) maps the positions at the
   * end of the step, after the forces, and its pair styles see no affine
   * velocity: the map comes after the second kick (map_rows), the forces
   * are those of the box before it */
  int lm = d->p.lammps, nt = d->nthreads;
  int scale_now = lm ? 0 : scale;
  if (d->kick_dt != dt) {
    if (d->kick_pending)
      kick_pending_flush(d); /* by the constants of its own step */
    kick_consts(d);
  }
  struct force_acc ka;
  int pk = d->kick_pending;
  d->kick_pending = 0;
  if (nt <= 1) {
    kick_drift_rows(d, s, scale_now, pk, 0, n, &ka);
  } else {
    PAR_FOR
    for (int t = 0; t < nt; t++)
      kick_drift_rows(d, s, scale_now, pk, n * (size_t)t / (size_t)nt,
                      n * (size_t)(t + 1) / (size_t)nt, &d->tacc[t]);
    ka = d->tacc[0];
    for (int t = 1; t < nt; t++) {
      ka.sum += d->tacc[t].sum;
      if (d->tacc[t].v2max > ka.v2max)
        ka.v2max = d->tacc[t].v2max;
      if (d->tacc[t].du2max > ka.du2max)
        ka.du2max = d->tacc[t].du2max;
    }
  }
  double sum = ka.sum, v2max = ka.v2max, maxdu2 = ka.du2max;
  double lmin = INFINITY, lmax = 0;
  for (int a = 0; a < 3; a++) {
    if (lm) {
      d->Edot[a] = d->Eh[a] = d->Eo[a] = d->Eho[a] = 0;
    } else {
      d->L[a] = Lnew[a];
      d->T[a] = Tnew[a];
      d->Edot[a] = Ldot[a] / Lnew[a];
      d->Eh[a] = s[a] != 1.0 ? (s[a] - 1.0) / (s[a] * dt) : 0.0;
      d->Eo[a] = Eof[a];
      d->Eho[a] = -Mi[3 + a] / dt;
    }
    double lam = d->L[a] / d->Lbuild[a];
    if (lam < lmin)
      lmin = lam;
    if (lam > lmax)
      lmax = lam;
  }
  d->tilted = d->T[0] != 0 || d->T[1] != 0 || d->T[2] != 0 || d->Tbuild[0] != 0
              || d->Tbuild[1] != 0 || d->Tbuild[2] != 0 || shear;
  if (d->tilted) {
    /* the affine map since the build, h h_build^-1: the bounds of its
     * singular values for the list's margin */
    double hb[6], hbi[6], hc[6], Mb[6];
    box_h(d->Lbuild, d->Tbuild, hb);
    box_h(d->L, d->T, hc);
    tri_inv(hb, hbi);
    tri_mul(hc, hbi, Mb);
    tri_sv_bounds(Mb, &lmin, &lmax);
  }
  if (!isfinite(sum)) {
    for (size_t k = 0; k < 3 * n; k++)
      if (!isfinite(d->x[k]) || !isfinite(d->v[k]))
        return unstable(d, e, "has a non-finite position or velocity", k / 3);
    return unstable(d, e, "overflows", 0);
  }
  /* a particle that moves more than r_min in one step can pass through
   * another between two evaluations: the run is meaningless */
  if (v2max * dt * dt > d->rmin * d->rmin) {
    for (size_t i = 0; i < n; i++)
      if (gn_dot3(d->v + 3 * i, d->v + 3 * i) * dt * dt > d->rmin * d->rmin)
        return unstable(d, e, "moved more than r_min in one step", i);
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
  forces(d, 0);
  /* the second half-kick; on a step nobody observes (save_pairs = 0: the
   * step loop goes on to another step at once) and without the servo
   * (which reads v) it is left to the next step's first half, in its
   * loop: one pass over the particles' rows a step instead of two (at
   * large N a pass costs what it reads from memory) */
  d->kick_pending = 1;
  if (d->save_pairs || d->servo)
    kick_pending_flush(d);
  if (lm && scale) {
    map_rows(d, s);
    memcpy(d->L, Lnew, sizeof d->L);
    memcpy(d->T, Tnew, sizeof d->T);
  }
  if (d->servo)
    servo_update(d);
  if (d->p.max_overlap > 0 && d->max_delta > d->p.max_overlap * d->rmin) {
    if (d->kick_pending)
      kick_pending_flush(d);
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "step %ld: an overlap of %.6g = %.3g r_min exceeds "
                        "max_overlap %.3g r_min (time step too large, or "
                        "the loading too fast for k_n?)",
                        d->step, d->max_delta, d->max_delta / d->rmin,
                        d->p.max_overlap);
  }
  return GN_OK;
}

int
gn_dem_step(gn_dem *d, long nsteps, gn_errctx *e)
{
  for (long k = 0; k < nsteps; k++) {
    d->save_pairs = k == nsteps - 1;
    int rc = one_step(d, e);
    d->save_pairs = 1;
    if (rc != GN_OK) {
      d->failed_step = d->step;
      return rc;
    }
  }
  return GN_OK;
}

/* The steps of one stage: the pair forces are stored only on the steps
   that are observed (every EVERY-th, with a callback, and the last); the
   callback's non-zero return or a failed step ends the stage. */
static int
run_steps(gn_dem *d, long nsteps, long every, gn_dem_callback cb, void *user,
          gn_errctx *e)
{
  int rc = GN_OK;
  for (long k = 1; k <= nsteps; k++) {
    int obs = k == nsteps || (cb && every > 0 && k % every == 0);
    d->save_pairs = obs;
    rc = one_step(d, e);
    d->save_pairs = 1;
    if (rc != GN_OK) {
      d->failed_step = d->step;
      break;
    }
    if (cb && obs) {
      rc = cb(d, user);
      if (rc != 0)
        break;
    }
  }
  return rc;
}

/* A stage is over (gn_dem_run_shear, gn_dem_run_control): the box stays
 * where it is, its length and tilt rates zero. */
static void
hold_box(gn_dem *d)
{
  d->shape = GN_DEM_SHAPE_HOLD;
  memcpy(d->L0, d->L, sizeof d->L0);
  memcpy(d->L1, d->L, sizeof d->L1);
  memcpy(d->T0, d->T, sizeof d->T0);
  memcpy(d->T1, d->T, sizeof d->T1);
  d->Edot[0] = d->Edot[1] = d->Edot[2] = 0;
  d->Eh[0] = d->Eh[1] = d->Eh[2] = 0;
  d->Eo[0] = d->Eo[1] = d->Eo[2] = 0;
  d->Eho[0] = d->Eho[1] = d->Eho[2] = 0;
}

int
gn_dem_run(gn_dem *d, const gn_dem_stage *st, long every, gn_dem_callback cb,
           void *user, gn_errctx *e)
{
  return gn_dem_run_shear(d, st, NULL, every, cb, user, e);
}

int
gn_dem_run_shear(gn_dem *d, const gn_dem_stage *st, const double shear[3],
                 long every, gn_dem_callback cb, void *user, gn_errctx *e)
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
  double T1[3] = { d->T[0], d->T[1], d->T[2] };
  if (st->shape != GN_DEM_SHAPE_HOLD) {
    /* the tilt scaled with the box (affinely: xy, xz as L_x, yz as L_y;
     * path), then simple shears: xy by shear[0] L_y, xz by shear[1] L_z,
     * yz by shear[2] L_z, within LAMMPS's restricted triclinic limits */
    const double *L1 = st->L1;
    for (int a = 0; a < 3; a++)
      if (T1[a] != 0)
        T1[a] *= L1[a < 2 ? 0 : 1] / d->L[a < 2 ? 0 : 1];
    for (int a = 0; a < 3 && shear; a++)
      if (!isfinite(shear[a]))
        return gn_error_set(e, GN_EINVAL, NULL, 0, "stage shear not finite");
    if (shear) {
      T1[0] += shear[0] * d->L[1];
      T1[1] += shear[1] * d->L[2];
      T1[2] += shear[2] * d->L[2];
    }
    if (!tilt_within(T1, L1))
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "stage tilt %.6g %.6g %.6g beyond half the box "
                          "(|xy|, |xz| <= L_x/2, |yz| <= L_y/2)",
                          T1[0], T1[1], T1[2]);
  }
  d->shape = st->shape;
  memcpy(d->L0, d->L, sizeof d->L0);
  memcpy(d->T0, d->T, sizeof d->T0);
  memcpy(d->T1, T1, sizeof d->T1);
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
  int rc = run_steps(d, nsteps, every, cb, user, e);
  hold_box(d);
  return rc;
}

int
gn_dem_run_control(gn_dem *d, const gn_dem_control *c, long every,
                   gn_dem_callback cb, void *user, gn_errctx *e)
{
  double dur = gn_dem_control_duration(c);
  if (!isfinite(dur) || every < 0)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "bad control: period > 0, cycles >= 1 (1 for "
                        "load), finite directions and targets, wall mass "
                        ">= 0");
  double q = ceil(dur / d->dt - 1e-9);
  if (q > (double)LONG_MAX / 2)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "stage too long for dt");
  d->c = *c;
  d->servo = 0;
  for (int a = 0; a < 3; a++)
    if (c->axis[a] != GN_DEM_AXIS_STRAIN)
      d->servo = 1;
  double mtot = 0, rsum = 0;
  for (size_t i = 0; i < d->n; i++) {
    mtot += d->m[i];
    rsum += d->r[i];
  }
  d->mw = c->wall_mass > 0 ? c->wall_mass : mtot;
  if (c->wall_damping >= 0) {
    d->gw = c->wall_damping;
  } else {
    /* critical damping of the box mode: K = L dsigma/deps with dsigma/deps
     * = 3 C nu k/(2 pi <r>) for affine linear contacts, C nu = 4 */
    double k = d->p.kn, rm = rsum / (double)d->n;
    if (d->p.model == GN_DEM_MODEL_HERTZ)
      k = 1.5 * d->p.kn * sqrt(0.5 * rm * d->p.hertz_overlap * d->rmin);
    double Lm = cbrt(d->L[0] * d->L[1] * d->L[2]);
    d->gw = 2 * sqrt(d->mw * (6 / M_PI) * k * Lm / rm);
  }
  memcpy(d->cL0, d->L, sizeof d->cL0);
  /* the tilts scale with the controlled lengths from here (path) */
  memcpy(d->L0, d->L, sizeof d->L0);
  memcpy(d->T0, d->T, sizeof d->T0);
  memcpy(d->T1, d->T, sizeof d->T1);
  d->ct0 = d->time;
  d->Lw[0] = d->Lw[1] = d->Lw[2] = d->Lwp = 0;
  d->ctl = 1;
  long nsteps = (long)q;
  if (dur > 0 && nsteps < 1)
    nsteps = 1;
  int rc = run_steps(d, nsteps, every, cb, user, e);
  d->ctl = d->servo = 0;
  hold_box(d);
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
  memcpy(o->tilt, d->T, sizeof o->tilt);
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
  if (d->failed_step > 0)
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "step %ld failed: its state is not written (the "
                        "pair forces stored are of an earlier step)",
                        d->failed_step);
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
  s->box.xy = d->T[0];
  s->box.xz = d->T[1];
  s->box.yz = d->T[2];
  /* by particle number: row of each number */
  size_t *row = malloc(n * sizeof *row);
  if (!row)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  for (size_t k = 0; k < n; k++)
    row[d->id[k]] = k;
  for (size_t q = 0; q < n; q++) {
    size_t i = row[q];
    if (gn_snapshot_add_particle(s, (long)q + 1, d->x + 3 * i, d->r[i])
        != GN_OK) {
      free(row);
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    }
    memcpy(s->v + 3 * q, d->v + 3 * i, 3 * sizeof *s->v);
    s->mass[q] = d->m[i];
    if (d->friction)
      memcpy(s->omega + 3 * q, d->om + 3 * i, 3 * sizeof *s->omega);
  }
  free(row);
  for (size_t i = 0; i < n; i++)
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      size_t j = NB_J(d->nb_j[k]);
      double l[3];
      double d2 = branch(d->x, d->L, d->T, i, j, l);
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
      if (gn_snapshot_add_contact(s, d->id[i], d->id[j], f) != GN_OK)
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
const size_t *
gn_dem_id(const gn_dem *d)
{
  return d->id;
}

/* ---------------------------------------------------------- checkpoints */

/* The file (gn_dem.h): a header line, then "name value" pairs and arrays,
 * every double as a C99 hexadecimal float (%a: exact). */
#define CK_MAGIC "granum dem checkpoint 2"
#define CK_MAGIC1 "granum dem checkpoint 1" /* read: no tilt */

static void
ck_d(FILE *fp, const char *name, double x)
{
  fprintf(fp, "%s %a\n", name, x);
}

/* The checkpoint of d onto fp (not closed). */
static void
ck_write(const gn_dem *d, FILE *fp)
{
  const gn_dem_params *p = &d->p;
  fprintf(fp, "%s\n", CK_MAGIC);
  fprintf(fp, "model %d\nlammps %d\ndamping %d\nsort %d\n", (int)p->model,
          p->lammps, (int)p->damping, p->sort);
  ck_d(fp, "kn", p->kn);
  ck_d(fp, "gn", p->gn);
  ck_d(fp, "kt", p->kt);
  ck_d(fp, "gt", p->gt);
  ck_d(fp, "mu", p->mu);
  ck_d(fp, "gb", p->gb);
  ck_d(fp, "gbr", p->gbr);
  ck_d(fp, "density", p->density);
  ck_d(fp, "pdt", p->dt);
  ck_d(fp, "dt_factor", p->dt_factor);
  ck_d(fp, "hertz_overlap", p->hertz_overlap);
  ck_d(fp, "skin", p->skin);
  ck_d(fp, "max_overlap", p->max_overlap);
  fprintf(fp, "n %zu\nstep %ld\nrebuilds %ld\n", d->n, d->step, d->rebuilds);
  ck_d(fp, "time", d->time);
  ck_d(fp, "dt", d->dt);
  for (int a = 0; a < 3; a++) {
    ck_d(fp, "L", d->L[a]);
    ck_d(fp, "Lbuild", d->Lbuild[a]);
    ck_d(fp, "Edot", d->Edot[a]);
  }
  for (int a = 0; a < 3; a++) {
    ck_d(fp, "tilt", d->T[a]);
    ck_d(fp, "Tbuild", d->Tbuild[a]);
  }
  fprintf(fp, "ncontact %zu\nnslide %zu\n", d->ncontact, d->nslide);
  ck_d(fp, "max_delta", d->max_delta);
  /* rows: id r x v f du [omega torque] */
  fprintf(fp, "particles\n");
  int fr = d->friction;
  for (size_t i = 0; i < d->n; i++) {
    fprintf(fp, "%zu %a", d->id[i], d->r[i]);
    const double *arr[6] = { d->x, d->v, d->f, d->du, d->om, d->tq };
    for (int q = 0; q < (fr ? 6 : 4); q++)
      for (int a = 0; a < 3; a++)
        fprintf(fp, " %a", arr[q][3 * i + a]);
    fputc('\n', fp);
  }
  /* the list: per row its count, then j+image word, f_n [xi ft] */
  fprintf(fp, "pairs %zu\n", d->npairs);
  for (size_t i = 0; i < d->n; i++) {
    fprintf(fp, "%zu\n", d->nb_start[i + 1] - d->nb_start[i]);
    for (size_t k = d->nb_start[i]; k < d->nb_start[i + 1]; k++) {
      fprintf(fp, "%lu %a", (unsigned long)d->nb_j[k], d->pfn[k]);
      if (fr)
        for (int a = 0; a < 3; a++)
          fprintf(fp, " %a %a", d->xi[3 * k + a], d->pft[3 * k + a]);
      fputc('\n', fp);
    }
  }
  fprintf(fp, "end\n");
}

int
gn_dem_checkpoint_write(const gn_dem *d, const char *path, gn_errctx *e)
{
  if (d->failed_step > 0)
    return gn_error_set(e, GN_EDOM, path, 0,
                        "step %ld failed: its state is not written",
                        d->failed_step);
  gni_outfile o;
  FILE *fp;
  int rc = gni_outfile_fopen(&o, path, &fp, e);
  if (rc != GN_OK)
    return rc;
  ck_write(d, fp);
  int bad = ferror(fp);
  if (fclose(fp) != 0)
    bad = 1;
  if (bad) {
    gni_outfile_finish(&o, 0, NULL);
    return gn_error_set(e, GN_EIO, path, 0, "write error: %s",
                        GNI_STRERROR(errno));
  }
  return gni_outfile_finish(&o, 1, e);
}

typedef struct {
  FILE *fp;
  const char *path;
  long line;
  char tok[128];
  gn_errctx *e;
  int rc;
} ck_reader;

/* The next blank-separated word (line counted); 0 at the end. */
static int
ck_word(ck_reader *c)
{
  int ch;
  while ((ch = getc(c->fp)) != EOF && (ch == ' ' || ch == '\n' || ch == '\t'))
    if (ch == '\n')
      c->line++;
  size_t k = 0;
  while (ch != EOF && ch != ' ' && ch != '\n' && ch != '\t') {
    if (k + 1 < sizeof c->tok)
      c->tok[k++] = (char)ch;
    ch = getc(c->fp);
  }
  if (ch == '\n')
    ungetc(ch, c->fp);
  c->tok[k] = 0;
  return k > 0;
}

static int
ck_fail(ck_reader *c, const char *what)
{
  if (c->rc == GN_OK)
    c->rc = gn_error_set(c->e, GN_EFORMAT, c->path, c->line,
                         "checkpoint: %s (at '%.40s')", what, c->tok);
  return c->rc;
}

static double
ck_num(ck_reader *c)
{
  if (c->rc != GN_OK)
    return NAN;
  char *end;
  if (!ck_word(c))
    return ck_fail(c, "file ends early"), NAN;
  errno = 0;
  double x = strtod(c->tok, &end);
  if (*end || !isfinite(x))
    return ck_fail(c, "not a finite number"), NAN;
  return x;
}

static unsigned long long
ck_count(ck_reader *c, unsigned long long max)
{
  if (c->rc != GN_OK)
    return 0;
  char *end;
  if (!ck_word(c))
    return ck_fail(c, "file ends early"), 0;
  unsigned long long x = strtoull(c->tok, &end, 10);
  if (*end || c->tok[0] == '-' || x > max)
    return ck_fail(c, "not a whole number in range"), 0;
  return x;
}

/* The next word is `name` (1); else the reading fails (0). */
static int
ck_expect(ck_reader *c, const char *name)
{
  if (c->rc != GN_OK)
    return 0;
  if (!ck_word(c) || strcmp(c->tok, name) != 0) {
    char m[64];
    snprintf(m, sizeof m, "'%s' expected", name);
    ck_fail(c, m);
    return 0;
  }
  return 1;
}

static double
ck_named(ck_reader *c, const char *name)
{
  return ck_expect(c, name) ? ck_num(c) : NAN;
}

static unsigned long long
ck_named_count(ck_reader *c, const char *name, unsigned long long max)
{
  return ck_expect(c, name) ? ck_count(c, max) : 0;
}

/* A kernel from the checkpoint on fp of fsize bytes (not closed); path
 * names it in messages. */
static int
ck_read(gn_dem **dp, FILE *fp, long long fsize, const char *path, gn_errctx *e)
{
  ck_reader c = { fp, path, 1, { 0 }, e, GN_OK };
  char head[64] = { 0 };
  int v1 = 0;
  if (!fgets(head, sizeof head, fp)
      || (strncmp(head, CK_MAGIC, strlen(CK_MAGIC))
          && !(v1 = !strncmp(head, CK_MAGIC1, strlen(CK_MAGIC1)))))
    c.rc = gn_error_set(e, GN_EFORMAT, path, 1, "not a granum dem checkpoint");
  c.line = 2; /* after the header line */
  gn_dem_params p;
  gn_dem_params_init(&p);
  p.model = (gn_dem_model)ck_named_count(&c, "model", 1);
  p.lammps = (int)ck_named_count(&c, "lammps", 1);
  p.damping = (gn_dem_damping)ck_named_count(&c, "damping", 1);
  int sort = (int)ck_named_count(&c, "sort", 1);
  p.kn = ck_named(&c, "kn");
  p.gn = ck_named(&c, "gn");
  p.kt = ck_named(&c, "kt");
  p.gt = ck_named(&c, "gt");
  p.mu = ck_named(&c, "mu");
  p.gb = ck_named(&c, "gb");
  p.gbr = ck_named(&c, "gbr");
  p.density = ck_named(&c, "density");
  p.dt = ck_named(&c, "pdt");
  p.dt_factor = ck_named(&c, "dt_factor");
  p.hertz_overlap = ck_named(&c, "hertz_overlap");
  p.skin = ck_named(&c, "skin");
  p.max_overlap = ck_named(&c, "max_overlap");
  /* every row takes at least 40 bytes: no count beyond the file */
  size_t n = (size_t)ck_named_count(&c, "n", (unsigned long long)(fsize / 40));
  long step = (long)ck_named_count(&c, "step", LONG_MAX);
  long rebuilds = (long)ck_named_count(&c, "rebuilds", LONG_MAX);
  double time = ck_named(&c, "time"), dt = ck_named(&c, "dt");
  double L[3], Lb[3], Ed[3];
  for (int a = 0; a < 3; a++) {
    L[a] = ck_named(&c, "L");
    Lb[a] = ck_named(&c, "Lbuild");
    Ed[a] = ck_named(&c, "Edot");
  }
  double Tt[3] = { 0, 0, 0 }, Tb[3] = { 0, 0, 0 };
  for (int a = 0; a < 3 && !v1; a++) {
    Tt[a] = ck_named(&c, "tilt");
    Tb[a] = ck_named(&c, "Tbuild");
  }
  size_t ncontact = (size_t)ck_named_count(&c, "ncontact", SIZE_MAX);
  size_t nslide = (size_t)ck_named_count(&c, "nslide", SIZE_MAX);
  double maxdel = ck_named(&c, "max_delta");
  ck_expect(&c, "particles");
  if (c.rc == GN_OK && n < 1)
    ck_fail(&c, "no particles");
  int fr = p.mu > 0;
  double *buf = c.rc == GN_OK ? malloc(n * 19 * sizeof *buf) : NULL;
  size_t *ids = c.rc == GN_OK ? calloc(n, sizeof *ids) : NULL;
  unsigned char *seen = c.rc == GN_OK ? calloc(n, 1) : NULL;
  if (c.rc == GN_OK && (!buf || !ids || !seen))
    c.rc = gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  /* buf: r (n), then x v f du om tq (3n each) */
  for (size_t i = 0; i < n && c.rc == GN_OK; i++) {
    ids[i] = (size_t)ck_count(&c, n - 1);
    if (c.rc == GN_OK && seen[ids[i]]++)
      ck_fail(&c, "particle number twice");
    buf[i] = ck_num(&c);
    for (int q = 0; q < (fr ? 6 : 4); q++)
      for (int a = 0; a < 3; a++)
        buf[n + 3 * n * (size_t)q + 3 * i + a] = ck_num(&c);
  }
  gn_dem *d = NULL;
  if (c.rc == GN_OK) {
    gn_dem_params q = p;
    q.sort = 0; /* the rows as they are */
    q.dt = dt;
    q.max_overlap = 0;
    c.rc = gn_dem_create(&d, &q, n, L, buf + n, buf, buf + 4 * n,
                         fr ? buf + 13 * n : NULL, e);
    if (c.rc != GN_OK && e && !e->file[0])
      snprintf(e->file, sizeof e->file, "%s", path);
  }
  if (c.rc == GN_OK) {
    d->p.dt = p.dt;
    d->p.sort = sort;
    d->p.max_overlap = p.max_overlap;
    d->dt = dt;
    d->step = step;
    d->time = time;
    d->rebuilds = rebuilds;
    memcpy(d->L, L, sizeof L);
    memcpy(d->L0, L, sizeof L);
    memcpy(d->L1, L, sizeof L);
    memcpy(d->Lbuild, Lb, sizeof Lb);
    memcpy(d->Edot, Ed, sizeof Ed);
    memcpy(d->T, Tt, sizeof Tt);
    memcpy(d->T0, Tt, sizeof Tt);
    memcpy(d->T1, Tt, sizeof Tt);
    memcpy(d->Tbuild, Tb, sizeof Tb);
    d->tilted = Tt[0] != 0 || Tt[1] != 0 || Tt[2] != 0 || Tb[0] != 0
                || Tb[1] != 0 || Tb[2] != 0;
    memcpy(d->id, ids, n * sizeof *ids);
    memcpy(d->x, buf + n, 3 * n * sizeof *buf);
    memcpy(d->v, buf + 4 * n, 3 * n * sizeof *buf);
    memcpy(d->f, buf + 7 * n, 3 * n * sizeof *buf);
    memcpy(d->du, buf + 10 * n, 3 * n * sizeof *buf);
    if (fr) {
      memcpy(d->om, buf + 13 * n, 3 * n * sizeof *buf);
      memcpy(d->tq, buf + 16 * n, 3 * n * sizeof *buf);
    }
    d->ncontact = ncontact;
    d->nslide = nslide;
    d->max_delta = maxdel;
    size_t np
        = (size_t)ck_named_count(&c, "pairs", (unsigned long long)(fsize / 8));
    if (c.rc == GN_OK && reserve_pairs(d, np) != GN_OK)
      c.rc = gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    size_t k = 0;
    for (size_t i = 0; i < n && c.rc == GN_OK; i++) {
      d->nb_start[i] = k;
      size_t cnt = (size_t)ck_count(&c, np - k);
      for (size_t q = 0; q < cnt && c.rc == GN_OK; q++, k++) {
        unsigned long long w = ck_count(&c, UINT32_MAX);
        if (c.rc == GN_OK && (NB_J(w) <= i || NB_J(w) >= n || NB_IMAGE(w) > 26))
          ck_fail(&c, "bad pair");
        d->nb_j[k] = (uint32_t)w;
        d->pfn[k] = ck_num(&c);
        if (fr)
          for (int a = 0; a < 3; a++) {
            d->xi[3 * k + a] = ck_num(&c);
            d->pft[3 * k + a] = ck_num(&c);
          }
      }
    }
    if (c.rc == GN_OK && k != np)
      ck_fail(&c, "pair count");
    d->nb_start[n] = k;
    d->npairs = k;
    ck_expect(&c, "end");
    if (c.rc == GN_OK && list_pairs(d) != GN_OK) /* the list read */
      c.rc = gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  free(buf);
  free(ids);
  free(seen);
  if (c.rc != GN_OK) {
    gn_dem_free(&d);
    return c.rc;
  }
  *dp = d;
  return GN_OK;
}

int
gn_dem_checkpoint_read(gn_dem **dp, const char *path, gn_errctx *e)
{
  *dp = NULL;
  FILE *fp = fopen(path, "r");
  if (!fp)
    return gn_error_set(e, GN_EIO, path, 0, "cannot open: %s",
                        GNI_STRERROR(errno));
  struct stat sb;
  long long fsize = fstat(fileno(fp), &sb) == 0 ? (long long)sb.st_size : 0;
  int rc = ck_read(dp, fp, fsize, path, e);
  fclose(fp);
  return rc;
}

int
gn_dem_clone(gn_dem **copy, const gn_dem *d, gn_errctx *e)
{
  *copy = NULL;
  if (d->failed_step > 0)
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "step %ld failed: its state is not copied",
                        d->failed_step);
  /* the checkpoint, in memory */
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  if (!fp)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  ck_write(d, fp);
  int bad = ferror(fp);
  if (fclose(fp) != 0 || bad || !buf) {
    free(buf);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  fp = fmemopen(buf, len, "r");
  int rc = fp ? ck_read(copy, fp, (long long)len, "(copy)", e)
              : gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  if (fp)
    fclose(fp);
  free(buf);
  return rc;
}

/* ------------------------------------------------- springs from a dump */

/* Row k's branch vector l = x_i - x_j + c of list pair k (i its row, j
 * NB_J, c its image's shift): as the force loop's geo_block. */
static double
pair_branch(const gn_dem *d, size_t k, double l[3])
{
  size_t i = d->nb_i[k], j = NB_J(d->nb_j[k]);
  unsigned m = NB_IMAGE(d->nb_j[k]);
  double cx = (double)(m % 3) - 1.0, cy = (double)((m / 3) % 3) - 1.0,
         cz = (double)(m / 9) - 1.0;
  double sh[3] = { cx * d->L[0] + cy * d->T[0] + cz * d->T[1],
                   cy * d->L[1] + cz * d->T[2], cz * d->L[2] };
  for (int a = 0; a < 3; a++)
    l[a] = d->x[3 * i + a] - d->x[3 * j + a] + sh[a];
  return l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
}

int
gn_dem_springs_from_forces(gn_dem *d, size_t m, const size_t *pi,
                           const size_t *pj, const double *ft,
                           const double *tilt_rate, double gap_tol,
                           gn_dem_springs_info *info, gn_errctx *e)
{
  gn_dem_springs_info in;
  memset(&in, 0, sizeof in);
  if (info)
    *info = in;
  if (!(gap_tol >= 0))
    return gn_error_set(e, GN_EINVAL, NULL, 0, "gap tolerance not >= 0");
  /* the affine rate E = hdot h^-1 of the tilt rates, the lengths held:
   * E l = (E01 l1 + E02 l2, E12 l2, 0) */
  double E01 = 0, E02 = 0, E12 = 0;
  if (tilt_rate) {
    for (int a = 0; a < 3; a++)
      if (!isfinite(tilt_rate[a]))
        return gn_error_set(e, GN_EINVAL, NULL, 0, "tilt rate not finite");
    E01 = tilt_rate[0] / d->L[1];
    E02 = tilt_rate[1] / d->L[2] - tilt_rate[0] * d->T[2] / (d->L[1] * d->L[2]);
    E12 = tilt_rate[2] / d->L[2];
  }
  if (!d->friction)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "no tangential springs without friction (mu = 0)");
  if (!(d->p.kt > 0))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "no tangential springs with k_t = 0");
  if (d->step != 0 || d->shape != GN_DEM_SHAPE_HOLD)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "springs are set before the first step only");
  size_t n = d->n;
  size_t *row = malloc(n * sizeof *row);
  unsigned char *set = calloc(d->npairs ? d->npairs : 1, 1);
  double *xi = malloc((d->npairs ? d->npairs : 1) * 3 * sizeof *xi);
  /* the pair of each contact (SIZE_MAX: skipped), for the comparison */
  size_t *kc = malloc((m ? m : 1) * sizeof *kc);
  if (!row || !set || !xi || !kc) {
    free(row);
    free(set);
    free(xi);
    free(kc);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  for (size_t k = 0; k < n; k++)
    row[d->id[k]] = k;
  if (d->npairs > 0) /* d->xi is NULL while the list has no pair */
    memcpy(xi, d->xi, d->npairs * 3 * sizeof *xi);
  int rc = GN_OK;
  const gn_dem_params *p = &d->p;
  for (size_t c = 0; c < m && rc == GN_OK; c++) {
    const double *fc = ft + 3 * c;
    if (!isfinite(fc[0]) || !isfinite(fc[1]) || !isfinite(fc[2])) {
      rc = gn_error_set(e, GN_EINVAL, NULL, c + 1,
                        "tangential force not finite");
      break;
    }
    if (pi[c] >= n || pj[c] >= n || pi[c] == pj[c]) {
      rc = gn_error_set(e, GN_EINVAL, NULL, c + 1,
                        "no such pair of particles (%zu, %zu)", pi[c], pj[c]);
      break;
    }
    int zero = fc[0] == 0 && fc[1] == 0 && fc[2] == 0;
    kc[c] = SIZE_MAX;
    size_t a = row[pi[c]], b = row[pj[c]];
    size_t lo = a < b ? a : b, hi = a < b ? b : a;
    double sg = a == lo ? 1.0 : -1.0; /* the force on lo */
    size_t k = d->nb_start[lo + 1];
    for (size_t q = d->nb_start[lo]; q < d->nb_start[lo + 1]; q++)
      if (NB_J(d->nb_j[q]) == hi) {
        k = q;
        break;
      }
    double l[3], rs = d->r[lo] + d->r[hi];
    /* a pair out of the list: its gap by minimum image, for the message */
    double d2 = k < d->nb_start[lo + 1] ? pair_branch(d, k, l)
                                        : branch(d->x, d->L, d->T, lo, hi, l);
    if (k == d->nb_start[lo + 1] || !(d2 < rs * rs)) {
      if (zero)
        continue; /* a listed pair out of contact (LAMMPS pair/local) */
      double gap = sqrt(d2) - rs;
      if (gap <= gap_tol) {
        /* apart only by the rounding of the printed numbers */
        in.apart++;
        if (!in.apart_at || gap > in.max_gap) {
          in.max_gap = gap;
          in.apart_at = c + 1;
        }
        continue;
      }
      rc = gn_error_set(e, GN_EINVAL, NULL, c + 1,
                        "a tangential force for a pair not in contact "
                        "(gap %.6g, beyond the tolerance %.3g)",
                        gap, gap_tol);
      break;
    }
    if (set[k]) {
      rc = gn_error_set(e, GN_EINVAL, NULL, c + 1, "the pair given twice");
      break;
    }
    set[k] = 1;
    kc[c] = k;
    double *h = xi + 3 * k;
    if (zero) {
      /* no spring (LAMMPS: a zero spring with the dashpot over the limit
       * gives no tangential force) */
      h[0] = h[1] = h[2] = 0;
      continue;
    }
    /* the force loop's geometry and contact velocity (laws_block) with
     * the velocities of the state, v and omega (the setup evaluation) */
    double dist = sqrt(d2), idist = 1.0 / dist;
    double nv[3] = { l[0] * idist, l[1] * idist, l[2] * idist };
    double delta = rs - dist;
    const double *vi = d->v + 3 * lo, *vj = d->v + 3 * hi;
    double u[3] = { vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2] };
    double ai = d->r[lo], aj = d->r[hi];
    if (!p->lammps) {
      ai -= 0.5 * delta;
      aj -= 0.5 * delta;
    }
    const double *oi = d->om + 3 * lo, *oj = d->om + 3 * hi;
    double wr[3] = { ai * oi[0] + aj * oj[0], ai * oi[1] + aj * oj[1],
                     ai * oi[2] + aj * oj[2] };
    double wn[3];
    gn_cross3(wr, nv, wn);
    for (int q = 0; q < 3; q++)
      u[q] -= wn[q];
    u[0] += E01 * l[1] + E02 * l[2];
    u[1] += E12 * l[2];
    double vn = u[0] * nv[0] + u[1] * nv[1] + u[2] * nv[2];
    double s = p->model == GN_DEM_MODEL_HERTZ
                   ? sqrt(d->r[lo] * d->r[hi] / (d->r[lo] + d->r[hi]) * delta)
                   : 1.0;
    double gs = p->damping == GN_DEM_DAMPING_MASS ? d->pmeff[k] : 1.0;
    double kt = s * p->kt, gt = s * gs * p->gt;
    for (int q = 0; q < 3; q++)
      h[q] = -(sg * fc[q] + gt * (u[q] - vn * nv[q])) / kt;
    if (!isfinite(h[0]) || !isfinite(h[1]) || !isfinite(h[2])) {
      rc = gn_error_set(e, GN_EINVAL, NULL, c + 1, "the spring is not finite");
      break;
    }
  }
  if (rc == GN_OK) {
    size_t miss = 0;
    for (size_t k = 0; k < d->npairs; k++) {
      double l[3], rs = d->r[d->nb_i[k]] + d->r[NB_J(d->nb_j[k])];
      if (!set[k] && pair_branch(d, k, l) < rs * rs)
        miss++;
    }
    in.missing = miss;
    if (d->npairs > 0)
      memcpy(d->xi, xi, d->npairs * 3 * sizeof *xi);
    /* the forces of the state with its springs (dt = 0: not advanced),
     * from zero as at creation */
    memset(d->f, 0, 3 * n * sizeof *d->f);
    memset(d->tq, 0, 3 * n * sizeof *d->tq);
    d->save_pairs = 1;
    /* the state's affine rate in the contacts for this evaluation only */
    double Eo[3] = { E01, E02, E12 };
    memcpy(d->Eo, Eo, sizeof Eo);
    memcpy(d->Eho, Eo, sizeof Eo);
    forces(d, 1);
    memset(d->Eo, 0, sizeof d->Eo);
    memset(d->Eho, 0, sizeof d->Eho);
    /* the evaluated tangential forces against the given: a difference is
     * the law's cap at mu f_n (solved exactly otherwise) */
    for (size_t c = 0; c < m; c++) {
      size_t k = kc[c];
      if (k == SIZE_MAX)
        continue;
      size_t lo = d->nb_i[k];
      double sg = d->id[lo] == pi[c] ? 1.0 : -1.0;
      const double *fc = ft + 3 * c, *fe = d->pft + 3 * k;
      double g2 = 0, d2 = 0, e2 = 0;
      for (int q = 0; q < 3; q++) {
        double g = sg * fc[q];
        g2 += g * g;
        e2 += fe[q] * fe[q];
        d2 += (fe[q] - g) * (fe[q] - g);
      }
      if (!(g2 > 0))
        continue;
      double rel = sqrt(d2 / g2);
      if (!(rel <= 1e-9)) {
        in.capped++;
        if (!(rel <= in.max_diff)) {
          in.max_diff = rel;
          in.capped_at = c + 1;
          in.ft_given = sqrt(g2);
          in.ft_eval = sqrt(e2);
        }
      }
    }
    if (info)
      *info = in;
  }
  free(kc);
  free(row);
  free(set);
  free(xi);
  return rc;
}
