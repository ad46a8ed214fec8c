/* gn_dem.h -- granum's minimal reference DEM kernel: polydisperse spheres in
 * a periodic, deformable orthogonal box (kumar-2014 §2, imole-2014 §II).
 *
 * Box and deformation.  The box is [0, L_x) x [0, L_y) x [0, L_z), periodic
 * in all three directions, orthogonal.  A deformation stage prescribes the
 * lengths L_a(t) (diagonal strain-rate tensor E_a = (dL_a/dt)/L_a, no shear).
 * The particle velocities v are the FLUCTUATING velocities (about the
 * affine flow); the total velocity is u = v + E.x.  Each step the positions
 * are first moved by v dt and then mapped affinely with the box,
 * x_a -> x_a L_a(t+dt)/L_a(t) (imole-2014 §II B 3, "homogeneous strain-rate
 * controlled"): dx/dt = v + E.x, m dv/dt = F.  The term -m E.v of the SLLOD
 * equations is neglected (it is of order E v, negligible in the quasistatic
 * regime these protocols are for).  Contact relative velocities include the
 * affine part of the branch vector l's motion: in the dashpots E(t+dt).l,
 * the rate at the step's end with the predicted velocities there; in the
 * tangential springs' stretch the step's own affine increment
 * (1 - 1/s_a) l_a with s_a = L_a(t+dt)/L_a(t) the step's map, that is
 * the rate (1 - 1/s_a)/dt = E_a(t + dt/2) + O(dt^2) of the step's
 * midpoint, with the midpoint velocities v(t + dt/2): the springs stretch
 * by exactly the relative displacement of the positions in the step
 * (also in the step where a path stops, whose end rate is 0).  lammps = 1
 * follows LAMMPS's fix deform ... remap x instead: the positions are
 * mapped at the END of the step, after the forces (which are those of the
 * box before the step's map), and the contacts see no affine velocity at
 * all (LAMMPS's pair styles take v_i - v_j; remap x leaves v alone), so
 * that its springs stretch by the fluctuating motion only (the
 * observables of a step then pair the forces of the box before its map
 * with the branch vectors after it; a pair in contact at only one of the
 * two counts with zero force).  Kinetic
 * energy and the kinetic stress use v.
 *
 * Contacts (pair i, j; l = x_i - x_j by minimum image, d = |l|, n = l/d
 * from j to i, overlap delta = r_i + r_j - d > 0, m* = m_i m_j/(m_i + m_j),
 * R* = r_i r_j/(r_i + r_j); delta' = -(u_i - u_j).n the overlap rate):
 *   linear (kumar-2014 §2, imole-2014 §II):
 *     f_n = k_n delta + g_n delta'
 *   hertz (Hertz spring; viscoelastic damping with the same sqrt(R* delta)
 *   factor, as LAMMPS gran/hertz/history):
 *     f_n = sqrt(R* delta) (k_n delta + g_n delta'),   k_n = (4/3) E*
 *   f_n is NOT clipped at 0 (the dashpot may pull at the end of a collision;
 *   this keeps the closed form e = exp(-pi eta/omega) exact).
 *   Tangential (only when mu > 0): a spring xi (history) and a dashpot,
 *     f_t = -(k_t xi + g_t v_t)        (times sqrt(R* delta) for hertz)
 *   with v_t the tangential relative velocity at the contact point,
 *   each step xi is first turned into the new tangent plane (projected and
 *   rescaled to its former length, so that a contact that rotates as a
 *   whole keeps its spring; lammps = 1 projects only, as LAMMPS
 *   gran/hooke/history), then xi += v_t dt; when
 *   |f_t| > mu |f_n| (Coulomb), f_t is scaled to mu |f_n| and xi is reset
 *   to -(f_t + g_t v_t)/k_t (sliding).  With mu = 0 no tangential force,
 *   no history and no rotation are computed at all.
 *   Lever arms: a_i = r_i - delta/2, a_j = r_j - delta/2 (the contact point
 *   midway in the overlap: a_i + a_j = d, so angular momentum is conserved),
 *   or r_i, r_j when lammps = 1.
 *   Background damping (optional): -g_b v on each particle and -g_br omega
 *   on its rotation.
 *
 * Integration: velocity Verlet (kick v += a dt/2, drift, box map, forces,
 * kick).  The dashpots take the predicted v(t+dt) = v(t+dt/2) + a(t) dt/2,
 * which keeps the scheme second order in dt with damping; the tangential
 * spring stretches by the relative displacement of the step, v(t+dt/2) dt
 * (with the predicted velocity it would be first order); lammps = 1 takes
 * v(t+dt/2) instead, as LAMMPS's fix nve/sphere does (first order in the
 * damping terms, but step-for-step comparable with LAMMPS).
 *
 * Time step: dt = dt_factor * t_c with t_c the contact duration of the
 * smallest pair (m* = m_min/2, R* = r_min/2): linear t_c = pi/omega,
 * omega = sqrt(k_n/m* - eta^2), eta = g_n/(2 m*) (gamma_n/2 with
 * GN_DEM_DAMPING_MASS); hertz the linearised
 * duration at the expected overlap delta_e (hertz_overlap, a fraction of
 * r_min): t_c = pi/sqrt(k_eff/m*), k_eff = df_n/ddelta = (3/2) k_n
 * sqrt(R* delta_e).  gn_dem_contact_time() gives these.
 *
 * Particle order: with sort = 1 (the default) the particles are kept in
 * the Morton (Z-curve) order of their cells, re-sorted at every list
 * build and carrying their contact springs with them, so that the cost
 * per particle-step does not depend on the order they were given in.  The
 * arrays of the accessors below are in the kernel's current order;
 * gn_dem_id() gives each row's particle number (its index at creation).
 * Snapshots list the particles by that number (id = number + 1).
 *
 * Neighbours: a Verlet list (pairs closer than r_i + r_j + skin) built with
 * a cell list (O(N)); all pairs when the box holds fewer than 3 cells along
 * an axis.  It is rebuilt when twice the largest fluctuating displacement
 * since the last build (times the largest ratio L_a(now)/L_a(build) when
 * above 1) exceeds the smallest margin lambda (c + skin) - c of a pair of
 * contact distance c in [2 r_min, 2 r_max], lambda the smallest ratio
 * L_a(now)/L_a(build) (the affine map scales every pair's separation by
 * L_a(now)/L_a(build) along a): c = 2 r_max when lambda < 1 (compression),
 * c = 2 r_min when lambda >= 1 (expansion).  The box must be at
 * least 2 (2 r_max + skin) long in every direction (else GN_EDOM).
 *
 * Stability: a time step given as dt must not exceed t_c/2 of the
 * smallest pair (velocity Verlet is unstable beyond 2/omega = 0.64 t_c;
 * GN_EDOM at creation).  A run stops with GN_EDOM and a message naming the
 * step when a position or velocity becomes non-finite, a particle moves
 * more than r_min in one step, or an overlap exceeds max_overlap r_min;
 * the state is then that of the failed step.
 *
 * Units: any consistent set (kumar-2014 Table 1 uses mm, microseconds,
 * micrograms).  Stress: sigma = (1/V)[sum_p m v (x) v + sum_c f (x) l],
 * compression positive, f the force on i, l from j to i (imole-2014
 * Eq. 12 with the orientation of gn_snapshot.h; the same as gn_state).
 *
 * The library never prints; the context is caller-owned; every function
 * returns a GN_ status.
 */
#ifndef GN_DEM_H
#define GN_DEM_H

#include <stddef.h>

#include "gn_error.h"
#include "gn_snapshot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { GN_DEM_MODEL_LINEAR = 0, GN_DEM_MODEL_HERTZ = 1 } gn_dem_model;

/* "linear", "hertz" <-> enum; GN_EINVAL for an unknown name. */
int gn_dem_model_parse(const char *name, gn_dem_model *m);
const char *gn_dem_model_name(gn_dem_model m);

/* The dashpots' coefficients (kumar-2014 §2 uses fixed viscosities;
 * LAMMPS gran/hooke/history and gran/hertz/history scale them by the
 * pair's reduced mass):
 *   GN_DEM_DAMPING_VISCOSITY  g_n, g_t are viscosities (M/T), the same
 *                             for every pair;
 *   GN_DEM_DAMPING_MASS       g_n, g_t are rates gamma_n, gamma_t (1/T)
 *                             and the dashpot of a pair is m* gamma
 *                             (F = m* gamma v), as LAMMPS's gamma_n,
 *                             gamma_t. */
typedef enum {
  GN_DEM_DAMPING_VISCOSITY = 0,
  GN_DEM_DAMPING_MASS = 1
} gn_dem_damping;
/* "viscosity", "mass" <-> enum (case-insensitive); GN_EINVAL, NULL. */
int gn_dem_damping_parse(const char *name, gn_dem_damping *m);
const char *gn_dem_damping_name(gn_dem_damping m);

typedef struct {
  gn_dem_model model; /* [GN_DEM_MODEL_LINEAR] */
  double kn;      /* normal stiffness: linear F/L; hertz (4/3)E*, F/L^2 [1e5] */
  double gn;      /* normal viscosity: linear M/T; hertz M/(T L) [0] */
  double kt;      /* tangential stiffness (same units as kn) [0.2 kn] */
  double gt;      /* tangential viscosity [0.2 gn] (with kt < 0, gt < 0) */
  double mu;      /* Coulomb friction coefficient; 0: frictionless [0] */
  double gb;      /* background damping of translation, M/T [0] */
  double gbr;     /* background damping of rotation, M L^2/T [0] */
  double density; /* particle density, M/L^3 [2000] */
  double dt;      /* time step; 0: dt_factor * t_c [0] */
  double dt_factor;       /* dt = dt_factor t_c [0.02 = t_c/50] */
  double hertz_overlap;   /* hertz: expected overlap / r_min for t_c [0.01] */
  double skin;            /* neighbour-list skin as a fraction of r_min [0.3] */
  int lammps;             /* 1: LAMMPS conventions (see above) [0] */
  gn_dem_damping damping; /* what gn, gt mean [GN_DEM_DAMPING_VISCOSITY] */
  double max_overlap;     /* a run stops (GN_EDOM) when an overlap exceeds this
                           * fraction of r_min; 0: never [0.5] */
  int sort; /* 1: re-order the particles along a space-filling curve at
             * each neighbour-list build (Morton order of the cells), so
             * that neighbours are neighbours in memory; 0: keep the order
             * given [1] */
} gn_dem_params;

/* Defaults as in the brackets (kumar-2014 Table 1 / imole-2014 Table I:
 * k_n = 1e5, density 2000; kt < 0 and gt < 0 mean "0.2 kn", "0.2 gn"). */
void gn_dem_params_init(gn_dem_params *p);

/* Normal viscosity of the linear model for a restitution coefficient e in
 * (0, 1] of the pair of reduced mass mstar: from e = exp(-pi eta/omega),
 * eta = g_n/(2 m*), omega^2 = k/m* - eta^2:
 *   g_n = -2 ln(e) sqrt(m* k / (pi^2 + ln^2 e)).
 * GN_EDOM outside the domain. */
int gn_dem_viscosity_for_restitution(double kn, double mstar, double e,
                                     double *gn);

/* Contact duration of a pair (m*, R*) under p: linear pi/omega with
 * omega^2 = k_n/m* - eta^2, eta = g_n/(2 m*) (GN_EDOM when overdamped,
 * eta >= sqrt(k_n/m*)); hertz pi sqrt(m* / k_eff), k_eff = (3/2) k_n
 * sqrt(R* delta_e), at the expected overlap delta_e = hertz_overlap * 2 R*
 * (= hertz_overlap * r_min for the smallest pair of equal spheres, the pair
 * gn_dem_create takes).  The Hertz collision of impact speed v lasts
 * 2.868 (m*^2/(R* E*^2 v))^(1/5) (test-dem.c); this linearised value is a
 * time-step scale, not that duration. */
int gn_dem_contact_time(const gn_dem_params *p, double mstar, double rstar,
                        double *tc);

/* The contact law of one pair, for tests and other codes: given the normal
 * n (unit, from j to i), overlap delta > 0, the relative velocity u_rel =
 * u_i - u_j at the contact point (rotation included), R*, the tangential
 * spring xi[3] (updated in place: xi += v_t dt, projected, reset when
 * sliding; ignored when p->mu = 0), fills the normal force f_n (on i,
 * along n) and the tangential force ft[3] (on i); *sliding = 1 when the
 * Coulomb limit was hit. */
void gn_dem_contact_force(const gn_dem_params *p, const double n[3],
                          double delta, const double u_rel[3], double rstar,
                          double dt, double xi[3], double *f_n, double ft[3],
                          int *sliding);

/* Radii of a uniform-in-radius distribution of width w = r_max/r_min >= 1
 * with mean rmean (kumar-2014 §4.1): r_min = 2 rmean/(1 + w).  Drawn with
 * GSL's mt19937 from seed. */
int gn_dem_radii_uniform(size_t n, double rmean, double w, unsigned long seed,
                         double *r);

typedef struct gn_dem gn_dem;

/* A simulation of n particles in the box L[3] (lo = 0) with positions x
 * (3n, wrapped into the box), radii r (n), velocities v (3n, fluctuating;
 * NULL: 0) and angular velocities omega (3n or NULL).  Masses from the
 * density.  GN_EINVAL for bad parameters, GN_EDOM for a box too small for
 * the neighbour list or an overdamped contact, GN_ENOMEM. */
int gn_dem_create(gn_dem **d, const gn_dem_params *p, size_t n,
                  const double L[3], const double *x, const double *r,
                  const double *v, const double *omega, gn_errctx *e);
/* gn_dem_create in a tilted (triclinic) periodic box: tilt[3] = xy, xz, yz
 * (gn_box.h: edges A = (L_x, 0, 0), B = (xy, L_y, 0), C = (xz, yz, L_z),
 * LAMMPS's restricted triclinic box with lo = 0), within |xy|, |xz| <=
 * L_x/2, |yz| <= L_y/2 (GN_EINVAL beyond); positions wrapped into it
 * (z, then y, then x, as the minimum image of gn_dem_run_shear).  tilt
 * NULL or zero: gn_dem_create. */
int gn_dem_create_tilted(gn_dem **d, const gn_dem_params *p, size_t n,
                         const double L[3], const double tilt[3],
                         const double *x, const double *r, const double *v,
                         const double *omega, gn_errctx *e);

/* The tangential springs of a state read from a dump, from its contacts'
 * tangential forces (before the first step; mu > 0, k_t > 0): contact c
 * joins particles pi[c] and pj[c] (their numbers at creation) with ft[3c..]
 * the tangential force on pi[c] by pj[c], computed at the state the kernel
 * was created with (its positions, velocities v and angular velocities:
 * LAMMPS's compute pair/local p1 p2 p3 of gran/hooke/history or
 * gran/hertz/history at a dump).  Each spring is the contact law solved
 * for it at that state:
 *   xi = -(ft/s + g_t v_t)/k_t
 * (s = 1 linear, sqrt(R* delta) hertz; g_t m* with GN_DEM_DAMPING_MASS;
 * v_t the tangential relative velocity at the contact point with the
 * kernel's lever arms, from v and omega), so that the forces of the state,
 * evaluated again at the end (as at creation, the springs not advanced),
 * give back ft; a zero ft gives a zero spring.  A pair that is not in
 * contact at the state is skipped when its ft is 0 (LAMMPS's pair/local
 * lists every pair within the cutoff) or when its gap is at most gap_tol
 * (>= 0: the rounding of a dump's printed positions and radii -- a pair
 * barely touching in the run that wrote a %g dump can lie a little apart
 * in the numbers printed; it has no spring, as no contact); GN_EINVAL,
 * with e->line the contact's number (1-based), for a non-zero ft of a
 * pair apart by more, a pair given twice, a particle number >= n, a
 * non-finite ft or spring.  After the evaluation each contact's tangential
 * force is compared with the given one: it differs when the given |ft|
 * exceeds the Coulomb limit mu f_n of the kernel's parameters (a lower mu,
 * another model than the run's, or the rounding of a dump's normal
 * overlaps), where the law caps it.  tilt_rate (NULL: none): the tilt
 * rates d(xy, xz, yz)/dt of a box sheared at that state with its lengths
 * held, when the run's contacts saw total velocities (LAMMPS's fix deform
 * ... remap v) and v are the peculiar ones: the relative velocities then
 * carry the affine part E l (E = hdot h^-1, l the branch vector) in the
 * solve and in the evaluation, as that run's pair forces saw them.  info
 * (may be NULL) says what was found.  On an error no spring is changed.
 * GN_ENOMEM. */
typedef struct {
  size_t missing;   /* the kernel's contacts the list did not give (their
                     * springs stay 0) */
  size_t apart;     /* pairs with a non-zero ft apart by at most gap_tol:
                     * skipped */
  double max_gap;   /* the largest of their gaps (0: none) */
  size_t apart_at;  /* the contact (1-based) of that gap, 0: none */
  size_t capped;    /* contacts whose evaluated ft differs from the given
                     * one by more than 1e-9 |ft| (a non-zero ft) */
  double max_diff;  /* the largest |ft_evaluated - ft|/|ft| of those */
  size_t capped_at; /* its contact (1-based), 0: none */
  double ft_given, ft_eval; /* that contact's |ft| given and evaluated */
} gn_dem_springs_info;
int gn_dem_springs_from_forces(gn_dem *d, size_t m, const size_t *pi,
                               const size_t *pj, const double *ft,
                               const double *tilt_rate, double gap_tol,
                               gn_dem_springs_info *info, gn_errctx *e);

/* A random gas (imole-2014 §II A (i)): n particles with radii r (or, when r
 * is NULL, uniform in radius of width w and mean rmean, drawn with seed + 1)
 * on the sites of the smallest cubic lattice of ns^3 >= n sites, chosen at
 * random, each displaced at random within its site, in a cubic box of
 * volume fraction nu0, with Gaussian velocities of rms vrms per component
 * and zero total momentum; GSL mt19937 from seed.  GN_EDOM when the
 * lattice spacing L/ns is below the largest diameter (lower nu0), or when
 * the box is too small for the neighbour list. */
typedef struct {
  size_t n;
  double rmean, w; /* when r is NULL */
  const double *r; /* given radii, or NULL */
  double nu0;      /* volume fraction of the gas, in (0, pi/6) */
  double vrms;     /* rms velocity per component, >= 0 */
  unsigned long seed;
} gn_dem_gas;
int gn_dem_create_gas(gn_dem **d, const gn_dem_params *p, const gn_dem_gas *g,
                      gn_errctx *e);

void gn_dem_free(gn_dem **d);

/* Threads (OpenMP): the force loop, the neighbour search and the
 * integration run in nthreads partitions of the rows, one a thread
 * (default 1; at most GN_DEM_MAX_THREADS).  The force partitions hold
 * equal numbers of list pairs; each partition after the first sums the
 * forces and torques on its pairs' partners into arrays of its own, added
 * to the first's in the order of the partitions after the loop (a fixed
 * order, no atomics).  The neighbour list and the integration do not
 * depend on nthreads; the force sums do, by round-off: a run repeats
 * itself bit for bit for the same input and nthreads, and nthreads = 1 is
 * the serial kernel.  GN_EINVAL for nthreads outside 1 .. max, or > 1 when
 * built without OpenMP (gn_dem_threads_available() = 0); GN_ENOMEM. */
#define GN_DEM_MAX_THREADS 256
int gn_dem_set_threads(gn_dem *d, int nthreads, gn_errctx *e);
int gn_dem_get_threads(const gn_dem *d);
int gn_dem_threads_available(void);

/* A deformation stage: the box goes from its current lengths L0 to L1 over
 * `duration` (then stays at L1):
 *   GN_DEM_SHAPE_HOLD      L1 = L0 (relaxation), duration as given;
 *   GN_DEM_SHAPE_RATE      constant true strain rate: L(t) = L0 (L1/L0)^(t/D);
 *   GN_DEM_SHAPE_COSINE    imole-2014 Eq. 1 over half a period T = 2D:
 *                    L(t) = L1 + (L0 - L1)/2 (1 + cos(pi t/D));
 *   GN_DEM_SHAPE_CYCLE     Eq. 1 over a whole period T = D: to L1 at D/2 and
 *                    back to L0 at D (loading and unloading).
 * Simple shear (gn_dem_run_shear; not with HOLD): the tilt factors (gn_box.h:
 * edges A = (L_x, 0, 0), B = (xy, L_y, 0), C = (xz, yz, L_z), LAMMPS's
 * restricted triclinic box) change over the stage by
 *   xy += shear[0] L_y,  xz += shear[1] L_z,  yz += shear[2] L_z
 * (L at the stage's start; shear[k] the engineering shear strains
 * gamma_xy = du_x/dy, gamma_xz = du_x/dz, gamma_yz = du_y/dz) as phi(t):
 * RATE t/D (a constant shear rate, LAMMPS's fix deform erate for a tilt),
 * COSINE (1 - cos(pi t/D))/2, CYCLE (1 - cos(2 pi t/D))/2 (back at D).
 * The positions follow the map x -> h(t+dt) h(t)^-1 x of the box matrix h
 * = (A B C); the contacts see the affine velocity E.l with E = hdot h^-1
 * (the springs the step's (1 - h(t) h(t+dt)^-1) l, as for the lengths).
 * The tilts must stay within |xy|, |xz| <= L_x/2, |yz| <= L_y/2 (GN_EINVAL;
 * there is no flip of the box).  The neighbour list, the images and the
 * minimum image (z, then y, then x, as LAMMPS) take the tilt. */
typedef enum {
  GN_DEM_SHAPE_HOLD = 0,
  GN_DEM_SHAPE_RATE,
  GN_DEM_SHAPE_COSINE,
  GN_DEM_SHAPE_CYCLE
} gn_dem_shape;
typedef struct {
  gn_dem_shape shape;
  double L1[3];
  double duration;
} gn_dem_stage;

/* Called every `every` steps during gn_dem_run (and after the last step of
 * the stage); a non-zero return stops the run and is returned. */
typedef int (*gn_dem_callback)(gn_dem *d, void *user);

/* Run one stage: ceil(duration/dt) steps (the last lands at or beyond
 * duration; the path is clamped there, so L1 is reached exactly).
 * every = 0: the callback only after the last step.  Returns GN_OK, the
 * callback's value, GN_EDOM when the box became too small or a particle
 * position non-finite (blow-up), GN_ENOMEM. */
int gn_dem_run(gn_dem *d, const gn_dem_stage *st, long every,
               gn_dem_callback cb, void *user, gn_errctx *e);
/* gn_dem_run with simple shears shear[3] = gamma_xy, gamma_xz, gamma_yz
 * over the stage (above; NULL: none).  GN_EINVAL also for a non-finite
 * shear or a tilt beyond the limits. */
int gn_dem_run_shear(gn_dem *d, const gn_dem_stage *st, const double shear[3],
                     long every, gn_dem_callback cb, void *user, gn_errctx *e);
/* nsteps steps in the current (fixed) box. */
int gn_dem_step(gn_dem *d, long nsteps, gn_errctx *e);

/* Controlled stages (kumar-2014 §3.2-3.4, imole-2014 §II B 2): each axis a
 * of the box is either strain-controlled along a direction D (true strain,
 * so that a traceless D conserves the volume exactly),
 *   L_a(t) = L_a(0) exp(D_a eps(t)),   E_aa = (dL_a/dt)/L_a = D_a deps/dt,
 * or stress-controlled by the damped box dynamics of imole-2014 Eq. 3,
 *   m_w d2L_a/dt2 = (sigma_aa - target_a) A_a - gamma_w dL_a/dt,
 * A_a = V/L_a the face normal to a, sigma compression positive (the box
 * grows while its stress is above the target), or, for the axes marked
 * PRESSURE, all of them together by one factor (the shape kept):
 *   m_w d2L/dt2 = (p_m - pressure) V/L - gamma_w dL/dt,
 * L the geometric mean of their lengths, p_m the mean of their sigma_aa
 * (three PRESSURE axes: the pressure tr(sigma)/3).  The wall equations are
 * integrated by symplectic Euler with the stress of each step (kinetic +
 * contact, as gn_dem_observe), the walls at rest at the start.
 *
 * The strain eps(t) (compression positive along an axis with D_a < 0)
 * follows, with tau = t/T (T = period) and f = tau - floor(tau):
 *   LOAD         0 -> A over one period: eps = A phi(tau), tau <= 1;
 *   LOAD_UNLOAD  0 -> A -> 0 in each period: eps = A phi(1 - |1 - 2f|)
 *                (cosine: A (1 - cos 2 pi f)/2, imole-2014 Eq. 1 in strain);
 *   SYMMETRIC    0 -> A -> 0 -> -A -> 0 in each period (cyclic shear):
 *                linear a triangle wave of slope 4A/T, cosine A sin(2 pi f);
 * phi(s) = s (LINEAR: constant strain rate) or (1 - cos pi s)/2 (COSINE:
 * smooth start and stop).  The stage lasts one period (LOAD) or `cycles`
 * periods; eps is held at its final value beyond (0 after whole cycles:
 * the box returns to its initial lengths exactly). */
typedef enum { GN_DEM_WAVE_LINEAR = 0, GN_DEM_WAVE_COSINE = 1 } gn_dem_wave;
typedef enum {
  GN_DEM_CYCLE_LOAD = 0,
  GN_DEM_CYCLE_LOAD_UNLOAD = 1,
  GN_DEM_CYCLE_SYMMETRIC = 2
} gn_dem_cycle;
typedef enum {
  GN_DEM_AXIS_STRAIN = 0,
  GN_DEM_AXIS_STRESS = 1,
  GN_DEM_AXIS_PRESSURE = 2
} gn_dem_axis;
/* "linear", "cos"; "load", "load-unload", "symmetric"; "strain",
 * "stress", "pressure" <-> enum (case-insensitive); GN_EINVAL, NULL. */
int gn_dem_wave_parse(const char *name, gn_dem_wave *w);
const char *gn_dem_wave_name(gn_dem_wave w);
int gn_dem_cycle_parse(const char *name, gn_dem_cycle *c);
const char *gn_dem_cycle_name(gn_dem_cycle c);
int gn_dem_axis_parse(const char *name, gn_dem_axis *a);
const char *gn_dem_axis_name(gn_dem_axis a);

/* The strain-rate directions D of the papers' modes by name:
 *   "iso"       (-1, -1, -1)  isotropic compression (kumar-2014 §3.2)
 *   "uniaxial"  (0, 0, -1)    uniaxial compression along z (§3.3)
 *   "d2"        (1, 0, -1)    volume conserving, two axes (§3.4, Eq. of
 *                             the deviatoric mode; pure shear)
 *   "d3"        (1/2, 1/2, -1) volume conserving, axisymmetric
 * GN_EINVAL for another name. */
int gn_dem_mode_direction(const char *name, double D[3]);

typedef struct {
  double D[3];         /* strain direction of the STRAIN axes [0 0 0] */
  double amplitude;    /* A, the largest |eps| [0] */
  gn_dem_wave wave;    /* [GN_DEM_WAVE_COSINE] */
  gn_dem_cycle cycle;  /* [GN_DEM_CYCLE_LOAD_UNLOAD] */
  double period;       /* T > 0 [1] */
  long cycles;         /* >= 1; LOAD: 1 [1] */
  gn_dem_axis axis[3]; /* [STRAIN STRAIN STRAIN] */
  double target[3];    /* sigma_aa of the STRESS axes [0 0 0] */
  double pressure;     /* target of the PRESSURE axes [0] */
  double wall_mass;    /* m_w; 0: the particles' total mass (imole-2014
                        * §II B 2) [0] */
  double wall_damping; /* gamma_w (M/T); < 0: 2 sqrt(m_w K), critical for
                        * the box stiffness K = (6/pi) k L/<r> of a jammed
                        * linear packing (C nu = 4; k = k_n, or for hertz
                        * the stiffness at hertz_overlap) [-1] */
} gn_dem_control;
void gn_dem_control_init(gn_dem_control *c);

/* The strain path: eps(t) and deps/dt at time t since the stage began
 * (held beyond the stage's end); the stage's duration; the largest
 * |deps/dt| (LOAD: A/T linear, pi A/(2T) cosine; LOAD_UNLOAD twice
 * those; SYMMETRIC 4A/T, 2 pi A/T).  GN_EINVAL for a bad control. */
int gn_dem_control_strain(const gn_dem_control *c, double t, double *eps,
                          double *rate);
double gn_dem_control_duration(const gn_dem_control *c);
double gn_dem_control_max_rate(const gn_dem_control *c);

/* Run a controlled stage: ceil(duration/dt) steps, the callback as in
 * gn_dem_run.  GN_EINVAL for a bad control (message), GN_EDOM as
 * gn_dem_run (box too small, blow-up). */
int gn_dem_run_control(gn_dem *d, const gn_dem_control *c, long every,
                       gn_dem_callback cb, void *user, gn_errctx *e);

/* Protocols (kumar-2014 §3, imole-2014 §II): the sequence of stages of a
 * named protocol, built from named parameters and the state it starts
 * from (box lengths L, volume fraction nu, contact time t_c, time step
 * dt):
 *   gas       GAS: gas_steps steps exactly (duration (N - 1/2) dt, so that
 *             ceil(duration/dt) = N) or, when gas_steps < 0, gas_time t_c;
 *   iso       GAS, COMPRESS, RELAX: every length scaled by
 *             s = (nu_now/nu)^(1/3) to the target nu, over
 *               D = pi |1 - s| / (2 rate)   (COSINE: imole-2014 Eq. 1,
 *                     largest rate of |dL/dt|/L0 = pi (L0 - L1)/(2 D L0))
 *               D = |ln s| / rate           (RATE: constant true rate),
 *             then relax_time t_c at rest (HOLD);
 *   uniaxial  iso, then UNIAXIAL: L_z to L_z (1 - strain) and back by
 *             Eq. 1 over one period T = pi strain / rate (its largest
 *             rate of |dL_z/dt|/L_z0 is rate) unless period is given;
 *             load_only: half a period (COSINE shape);
 *   d2, d3    iso, then DEVIATORIC: a controlled stage along
 *             gn_dem_mode_direction "d2" or "d3" (kumar-2014 §3.4, volume
 *             conserving), amplitude strain, LOAD_UNLOAD cycles (LOAD when
 *             load_only), the period that makes the largest |deps/dt|
 *             (gn_dem_control_max_rate) equal to rate unless given;
 *   cyclic    iso, then CYCLIC: the same along d2, SYMMETRIC (pure shear
 *             0, A, 0, -A, 0 per cycle);
 *   triaxial  iso, then TRIAXIAL: z strain-controlled along "uniaxial", x
 *             and y STRESS axes held at `pressure` (NaN: the pressure at
 *             the stage's start, gn_dem_protocol_begin), the servo's
 *             wall_mass, wall_damping;
 *   pressure  iso, then PRESSURE: all three axes PRESSURE-controlled to
 *             `pressure` (required) for servo_time t_c (one LOAD period);
 *   shear     iso, then SHEAR: simple shear gamma_xy = du_x/dy (the box's
 *             tilt xy = gamma_xy L_y, flow along x, gradient along y; the
 *             lengths and the volume kept) of amplitude `strain`, in legs
 *             of gn_dem_run_shear from 0 to A (LOAD_UNLOAD: and back;
 *             `cycles` times; SYMMETRIC, cyclic simple shear: 0, A, 0, -A,
 *             0), each leg RATE (wave LINEAR: constant shear rate) or
 *             COSINE (phi = (1 - cos(pi t/D))/2, smooth start and stop)
 *             over D; D from the largest shear rate `rate` (A/D linear,
 *             pi A/(2D) cosine) or from `period` (one cycle: 1, 2 or 4
 *             legs); A L_y <= L_x/2 (LAMMPS's restricted triclinic
 *             limit; GN_EINVAL).
 * Times gas_time, relax_time, servo_time are in units of t_c. */
typedef enum {
  GN_DEM_PROTOCOL_GAS = 0,
  GN_DEM_PROTOCOL_ISO,
  GN_DEM_PROTOCOL_UNIAXIAL,
  GN_DEM_PROTOCOL_D2,
  GN_DEM_PROTOCOL_D3,
  GN_DEM_PROTOCOL_CYCLIC,
  GN_DEM_PROTOCOL_TRIAXIAL,
  GN_DEM_PROTOCOL_PRESSURE,
  GN_DEM_PROTOCOL_SHEAR
} gn_dem_protocol;
/* The stages' kinds, in this order the numbers of granum dem's `stage`
 * column. */
typedef enum {
  GN_DEM_PHASE_GAS = 0,
  GN_DEM_PHASE_COMPRESS,
  GN_DEM_PHASE_RELAX,
  GN_DEM_PHASE_UNIAXIAL,
  GN_DEM_PHASE_DEVIATORIC,
  GN_DEM_PHASE_CYCLIC,
  GN_DEM_PHASE_TRIAXIAL,
  GN_DEM_PHASE_PRESSURE,
  GN_DEM_PHASE_SHEAR
} gn_dem_phase;
/* The path of the isotropic compression: Eq. 1 or constant true rate. */
typedef enum {
  GN_DEM_COMPRESSION_COSINE = 0,
  GN_DEM_COMPRESSION_RATE = 1
} gn_dem_compression;
/* "gas", "iso", "uniaxial", "d2", "d3", "cyclic", "triaxial",
 * "pressure", "shear"; "gas", "compress", "relax", "uniaxial",
 * "deviatoric", "cyclic", "triaxial", "pressure", "shear"; "cos", "rate"
 * <-> enum
 * (case-insensitive); GN_EINVAL, NULL. */
int gn_dem_protocol_parse(const char *name, gn_dem_protocol *v);
const char *gn_dem_protocol_name(gn_dem_protocol v);
int gn_dem_phase_parse(const char *name, gn_dem_phase *v);
const char *gn_dem_phase_name(gn_dem_phase v);
int gn_dem_compression_parse(const char *name, gn_dem_compression *v);
const char *gn_dem_compression_name(gn_dem_compression v);

typedef struct {
  gn_dem_protocol protocol;       /* [GN_DEM_PROTOCOL_ISO] */
  double nu;                      /* target of the compression, (0, 1) [0.7] */
  double rate;                    /* largest strain rate, 1/T [1e-3] */
  gn_dem_compression compression; /* [GN_DEM_COMPRESSION_COSINE] */
  double gas_time;                /* in t_c, >= 0 [50] */
  long gas_steps;                 /* >= 0: the gas stage's steps [-1] */
  double relax_time;              /* in t_c, >= 0 [500] */
  double strain;                  /* uniaxial: 1 - Lz/Lz0 at the largest;
                                   * the others: amplitude of eps, (0, 1)
                                   * [0.05] */
  double period;                  /* > 0; NaN: from rate [NaN] */
  int load_only;                  /* uniaxial, d2, d3, shear: loading only
                                   * [0] */
  int symmetric;                  /* shear: 0, A, 0, -A, 0 per cycle [0] */
  long cycles;                    /* d2, d3, cyclic, shear: >= 1 [1] */
  gn_dem_wave wave;               /* d2, d3, cyclic, triaxial, shear
                                   * [COSINE] */
  double pressure;                /* > 0; NaN: none [NaN] */
  double servo_time;              /* pressure: in t_c, > 0 [2000] */
  double wall_mass, wall_damping; /* the servo's (gn_dem_control) [0, -1] */
} gn_dem_protocol_opts;
void gn_dem_protocol_opts_init(gn_dem_protocol_opts *o);

/* One stage: a box path (controlled = 0: gn_dem_run), a controlled
 * stage (controlled = 1: gn_dem_run_control), or a simple-shear stage
 * (phase SHEAR, controlled = 0: legs of gn_dem_run_shear along `path`,
 * each of duration path.duration, of shear +shear or -shear in the
 * pattern of control.cycle -- LOAD +, LOAD_UNLOAD + -, SYMMETRIC + - - +
 * -- repeated control.cycles times; control.amplitude, wave and period
 * describe the same path as gamma_xy(t)). */
#define GN_DEM_PROTOCOL_MAX_STAGES 4
typedef struct {
  gn_dem_phase phase;
  int controlled;
  gn_dem_stage path;
  gn_dem_control control;
  double shear[3]; /* SHEAR: gamma_xy, gamma_xz, gamma_yz of a leg [0 0 0] */
} gn_dem_protocol_stage;
/* Fill st[0 .. *nstages - 1] for the protocol o started from L, nu, tc,
 * dt.  GN_EINVAL with a message naming the parameter for a value out of
 * its domain (brackets above), a pressure protocol without a pressure,
 * load_only with cycles > 1, or L, nu, tc, dt not > 0 (nu < 1);
 * *nstages = 0 then. */
int gn_dem_protocol_build(const gn_dem_protocol_opts *o, const double L[3],
                          double nu, double tc, double dt,
                          gn_dem_protocol_stage st[GN_DEM_PROTOCOL_MAX_STAGES],
                          int *nstages, gn_errctx *e);
/* A stage's simulated time (a path's duration, 0 when not > 0; a
 * shear stage's legs times theirs; a controlled stage's
 * gn_dem_control_duration); NaN for NULL. */
double gn_dem_protocol_stage_duration(const gn_dem_protocol_stage *s);
/* Set the targets left NaN (triaxial: sigma_xx = sigma_yy = the pressure
 * of d now; a NaN pressure likewise).  GN_EINVAL for NULL. */
int gn_dem_protocol_begin(const gn_dem *d, gn_dem_protocol_stage *s);
/* gn_dem_protocol_begin, then the stage by gn_dem_run_control,
 * gn_dem_run or (SHEAR) its legs by gn_dem_run_shear (a path of duration 0
 * is not run: GN_OK); returns theirs. */
int gn_dem_protocol_run_stage(gn_dem *d, gn_dem_protocol_stage *s, long every,
                              gn_dem_callback cb, void *user, gn_errctx *e);

/* Observables after the last step. */
typedef struct {
  long step;
  double time, dt;
  double L[3], volume, nu;
  double ekin;     /* 1/2 sum m v^2 + 1/2 sum I omega^2 (fluctuating) */
  double ekin_rot; /* its rotational part */
  double epot;     /* elastic energy: normal and tangential springs */
  double contacts; /* pairs with delta > 0 */
  double C;        /* 2 contacts / N */
  double sliding;  /* contacts at the Coulomb limit */
  double sigma[9]; /* stress (kinetic + contact), row-major */
  double p;        /* tr(sigma)/3 */
  double max_overlap, mean_overlap; /* over the contacts, L */
  double rebuilds;                  /* neighbour-list builds so far */
  double tilt[3];                   /* the box's xy, xz, yz (gn_box.h) */
} gn_dem_obs;
int gn_dem_observe(const gn_dem *d, gn_dem_obs *o);

/* The current state as a snapshot (particles with velocity, angular
 * velocity when mu > 0, mass; every contact with delta > 0 with f, ft,
 * branch, delta, delta_t = |xi|).  s is cleared first.  GN_EDOM once a
 * step has failed (its pair forces are of an earlier step: not written;
 * gn_dem_checkpoint_write likewise). */
int gn_dem_snapshot(const gn_dem *d, gn_snapshot *s, gn_errctx *e);

/* Read-only views (3n arrays, n for r and mass); f the total force on each
 * particle from the last evaluation (contacts + background damping). */
size_t gn_dem_n(const gn_dem *d);
const double *gn_dem_x(const gn_dem *d);
const double *gn_dem_v(const gn_dem *d);
const double *gn_dem_omega(const gn_dem *d); /* NULL when mu = 0 */
const double *gn_dem_r(const gn_dem *d);
const double *gn_dem_mass(const gn_dem *d);
const double *gn_dem_force(const gn_dem *d);
const gn_dem_params *gn_dem_get_params(const gn_dem *d);
/* Checkpoints: the complete state -- parameters, box, step and time, every
 * particle's number, radius, position, velocity, force, displacement since
 * the list build, angular velocity and torque, the neighbour list in its
 * order with each pair's image, tangential spring and forces -- in a text
 * file of C99 hexadecimal floats (exact).  The file appears only when
 * complete (written under a temporary name).  A kernel read back runs
 * the next steps bit for bit as the one written (a deformation stage
 * under way is not kept: call gn_dem_run again with the rest of it).
 * GN_EIO, GN_EFORMAT with the file and line, GN_ENOMEM. */
int gn_dem_checkpoint_write(const gn_dem *d, const char *path, gn_errctx *e);
int gn_dem_checkpoint_read(gn_dem **d, const char *path, gn_errctx *e);

/* Row k of the arrays above holds particle id[k] (its index at creation). */
const size_t *gn_dem_id(const gn_dem *d);

/* A copy of d that runs the next steps bit for bit as d (the checkpoint's
 * state, kept in memory: a deformation stage under way is not kept).
 * GN_EDOM once a step of d has failed, GN_ENOMEM; *copy NULL then. */
int gn_dem_clone(gn_dem **copy, const gn_dem *d, gn_errctx *e);

/* Stiffness probe (kumar-2014 §3.1, la-ragione-2016's question of
 * simulation): from a relaxed state d (left untouched), 13 copies
 * (gn_dem_clone): a reference, and for each axis b the box strained by
 * the true strain eps_b = -ln(L_b/L_b0) = +delta and -delta (compression
 * positive) at a constant rate over ramp_steps steps, each then relaxed
 * for relax_steps steps at rest (the reference for as many steps, no
 * strain).  With s+, s-, s0 their sigma_aa (gn_dem_observe),
 *   C_ab = (s+ - s-) / (2 delta)              (central difference)
 *   err_ab = |s+ + s- - 2 s0| / (2 delta)     (the +- asymmetry)
 * C11 C22 C33 are C_aa; C12 C13 C23 the mean of C_ab and C_ba, their
 * error the larger of the two asymmetries and |C_ab - C_ba|/2.  C44 C55
 * C66 from simple shears gamma_yz, gamma_xz, gamma_xy = +-delta of the
 * box's tilt (gn_dem_run_shear, the same ramp and relaxation), against
 * the tension-positive shear stresses -sigma_yz, -sigma_xz, -sigma_xy:
 *   C44 = -(s+ - s-)/(2 delta) with s = (sigma_yz + sigma_zy)/2 (C55
 *   of sigma_xz, C66 of sigma_xy), err = |s+ + s- - 2 s0|/(2 delta)
 * (the symmetric part: the antisymmetric one, the spheres' torques not
 * yet balanced, relaxes far more slowly than the rest).
 * Units: stress (F/L^2). */
typedef struct {
  double delta;     /* strain increment, (0, 0.1) [1e-4] */
  long ramp_steps;  /* >= 1 [200] */
  long relax_steps; /* >= 0 [2000] */
} gn_dem_probe_opts;
void gn_dem_probe_opts_init(gn_dem_probe_opts *o);
typedef struct {
  double C[9];      /* C11 C22 C33 C12 C13 C23 C44 C55 C66 (Voigt) */
  double err[9];    /* their error estimates */
  double sigma0[9]; /* the reference's stress, row-major */
} gn_dem_stiffness;
/* GN_EINVAL (message) for bad options; else the status of the copies'
 * runs (GN_EDOM on a blow-up, GN_ENOMEM).  NULL options: the defaults. */
int gn_dem_probe_stiffness(const gn_dem *d, const gn_dem_probe_opts *o,
                           gn_dem_stiffness *s, gn_errctx *e);

#ifdef __cplusplus
}
#endif
#endif /* GN_DEM_H */
