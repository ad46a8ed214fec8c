/* run.c -- gn_model_run: the anisotropy model along a strain path, in closed
 * form (the reduced model on a constant-volume path: Eqs. 16, 17 between
 * reversals) or with SUNDIALS CVODE (see gn_model.h).
 *
 * CVODE (SUNDIALS >= 6: every object built against a SUNContext).  The
 * system is small (4 or 2 unknowns) and not stiff: its Jacobian's
 * eigenvalues are -beta |d eps_dev/dt| (beta_s, beta_A, beta_F <= ~150 per
 * unit strain for the papers' laws) plus the B d eps_v/P coupling, so both
 * BDF and Adams run with fixed-point (functional) iteration and no linear
 * solver.  The right-hand side jumps where the path has a kink (a TABLE
 * node: the integrator is stopped there with CVodeSetStopTime and
 * restarted), where the direction d of the deviatoric strain reverses on a
 * smooth path (found as a root of d eps_dev/dt), where nu crosses jamming
 * (a root of eps_v - eps_v,jam) and, in the full model, where P reaches 0 on
 * unloading (a root of P): at each root CVODE is re-initialised with the new
 * state instead of stepping across the discontinuity.
 *
 * Unknowns (full model) y = (P, sigma_dev, A) / P_ref and F_dev, P_ref the
 * initial pressure (p0 when that is 0), so that one absolute tolerance
 * suits all; (reduced) y = (s_dev, F_dev).
 */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <granum/gn_model.h>

#include "model/model_impl.h"

typedef struct {
  const gn_model_params *p;
  const gn_model_opts *o;
  const gn_model_path *path;
  double nu0, Pref, cA, cG;
  int d;         /* direction of eps_dev: +1, -1 */
  int jammed;    /* 1 while the packing carries stress */
  double ev_jam; /* eps_v where it jams / unjams */
  double ev_j;   /* eps_v where the current jammed phase began */
  double P_j;    /* P there (reduced model) */
  double plaw_j; /* the law's p there (reduced model) */
  int law_st;    /* first failure of a law inside the right-hand side */
  double law_nu; /* and the nu where it happened */
  int nroots, ir_p, ir_rev;
  double c_nu;         /* the nu of the cached moduli (NaN: none) */
  gn_model_moduli c_m; /* the moduli at c_nu (G^oct aside) */
  int c_st;
  double yinit[4];              /* the unknowns at the start */
  char cvmsg[GN_ERRCTX_MSGLEN]; /* CVODE's last message */
} run_ctx;

static int
nvars(gn_model_kind k)
{
  return k == GN_MODEL_KIND_FULL ? 4 : 2;
}

/* The moduli at nu and P: the laws are evaluated once per nu (a
 * constant-volume path evaluates them once), G^oct, which scales with P,
 * at every call. */
static int
moduli(run_ctx *r, double nu, double P, gn_model_moduli *m)
{
  if (nu != r->c_nu) {
    r->c_st = gn_model_moduli_at(r->p, r->o->form, nu, NAN, &r->c_m);
    r->c_nu = nu;
  }
  *m = r->c_m;
  if (r->c_st != GN_OK || !m->jammed)
    return r->c_st;
  m->goct = isnan(r->p->goct) ? m->betas * m->sdevmax * P / r->cG : r->p->goct;
  if (!isfinite(m->goct) && isfinite(P))
    return GN_EDOM;
  return GN_OK;
}

/* The pressure of the reduced model: the isotropic law's increment from the
 * start of the jammed phase (d P = B d eps_v, Eq. 15 without the A S
 * coupling), or B eps_v for a constant B. */
static double
reduced_P(const run_ctx *r, double ev, const gn_model_moduli *m)
{
  double P = isnan(r->p->B) ? r->P_j + (m->p_law - r->plaw_j)
                            : r->P_j + r->p->B * (ev - r->ev_j);
  return P > 0 ? P : 0.0;
}

/* ---- the right-hand side: Eq. 15 (full), Eqs. 16/17 as ODEs (reduced) --- */
static int
rhs(sunrealtype t, N_Vector yv, N_Vector ydotv, void *data)
{
  run_ctx *r = data;
  const double *y = N_VGetArrayPointer(yv);
  double *f = N_VGetArrayPointer(ydotv);
  int nv = nvars(r->o->kind);
  double ev, ed, dv, de;
  gn_model_path_eval(r->path, t, &ev, &ed, &dv, &de);
  for (int k = 0; k < nv; k++)
    f[k] = 0.0;
  if (!r->jammed)
    return 0;
  double nu = r->nu0 * exp(ev);
  gn_model_moduli m;
  double P = r->o->kind == GN_MODEL_KIND_FULL ? y[0] * r->Pref : NAN;
  int st = moduli(r, nu, P, &m);
  if (st != GN_OK) {
    if (r->law_st == GN_OK) {
      r->law_st = st;
      r->law_nu = nu;
    }
    return -1; /* unrecoverable: the laws are undefined there */
  }
  if (!m.jammed)
    return 0; /* a trial step past jamming: the root will stop there */
  double d = r->d;
  if (r->o->kind == GN_MODEL_KIND_REDUCED) {
    /* d s = beta_s (s^max - d s) d eps_dev (Eq. 16 differentiated: s
     * relaxes to d s^max), the same for F_dev (Eq. 17) */
    f[0] = m.betas * (m.sdevmax - d * y[0]) * de;
    f[1] = m.betaf * (m.fdevmax - d * y[1]) * de;
    return 0;
  }
  double sig = y[1] * r->Pref, A = y[2] * r->Pref;
  double PSs = P * m.sdevmax - d * sig; /* P s^max S */
  double S = P > 0 ? PSs / (P * m.sdevmax) : 1.0;
  double GS = isnan(r->p->goct) ? m.betas * PSs : r->cG * m.goct * S;
  f[0] = (m.B * dv + A * S * de) / r->Pref;
  f[1] = (r->cA * A * dv + GS * de) / r->Pref;
  f[2] = m.betaA * (m.amax - d * A) * de / r->Pref;
  f[3] = m.betaf * (m.fdevmax - d * y[3]) * de;
  return 0;
}

/* roots: [0] eps_v - eps_v,jam; [ir_p] P (full model, jammed);
 * [ir_rev] d eps_dev/dt (smooth paths) */
static int
roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *data)
{
  run_ctx *r = data;
  const double *y = N_VGetArrayPointer(yv);
  double ev, ed, dv, de;
  gn_model_path_eval(r->path, t, &ev, &ed, &dv, &de);
  g[0] = ev - r->ev_jam;
  if (r->ir_p > 0)
    g[r->ir_p] = y[0];
  if (r->ir_rev > 0)
    g[r->ir_rev] = de;
  return 0;
}

static void
root_layout(run_ctx *r)
{
  int n = 1;
  r->ir_p = (r->o->kind == GN_MODEL_KIND_FULL && r->jammed) ? n++ : -1;
  r->ir_rev = r->path->kind == GN_MODEL_PATH_KIND_SINE ? n++ : -1;
  r->nroots = n;
}

/* CVODE's messages go here instead of stderr (the library never prints) */
static void
err_handler(int code, const char *module, const char *function, char *msg,
            void *data)
{
  run_ctx *r = data;
  (void)code;
  snprintf(r->cvmsg, sizeof r->cvmsg, "%s/%s: %s", module ? module : "",
           function ? function : "", msg ? msg : "");
}

static int
cv_fail(run_ctx *r, const char *fn, int flag, double t, gn_errctx *e)
{
  if (flag == CV_RHSFUNC_FAIL && r->law_st != GN_OK)
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "the model's laws are undefined at nu = %.17g "
                        "(t = %.17g): a parameter is missing or outside "
                        "its domain",
                        r->law_nu, t);
  /* SUNDIALS 6 returns the name in memory the caller frees */
  char *name = CVodeGetReturnFlagName(flag);
  int st = gn_error_set(
      e, GN_ESOLVER, NULL, 0, "%s failed with %s at t = %.17g%s%s", fn,
      name ? name : "an unknown flag", t, r->cvmsg[0] ? ": " : "", r->cvmsg);
  free(name);
  return st;
}

/* ---- the output point from the unknowns ------------------------------- */
static int
fill(run_ctx *r, double t, const double *y, gn_model_point *pt)
{
  double ev, ed, dv, de;
  gn_model_path_eval(r->path, t, &ev, &ed, &dv, &de);
  memset(pt, 0, sizeof *pt);
  pt->t = t;
  pt->eps_v = ev;
  pt->eps_dev = ed;
  pt->nu = r->nu0 * exp(ev);
  pt->direction = r->d;
  pt->S = 1.0;
  if (r->jammed) {
    double P = r->o->kind == GN_MODEL_KIND_FULL ? y[0] * r->Pref : NAN;
    gn_model_moduli m;
    int st = moduli(r, pt->nu, P, &m);
    if (st != GN_OK)
      return st;
    if (r->o->kind == GN_MODEL_KIND_REDUCED) {
      P = reduced_P(r, ev, &m);
      if (isnan(r->p->goct)) /* G^oct at the reduced model's P */
        m.goct = m.betas * m.sdevmax * P / r->cG;
      pt->s_dev = y[0];
      pt->F_dev = y[1];
      pt->sdev_stress = y[0] * P;
      pt->A = m.ascale * y[1];
    } else {
      pt->sdev_stress = y[1] * r->Pref;
      pt->A = y[2] * r->Pref;
      pt->F_dev = y[3];
      pt->s_dev = P > 0 ? pt->sdev_stress / P : 0.0;
    }
    pt->P = P;
    pt->S = 1.0 - r->d * pt->s_dev / m.sdevmax;
    pt->m = m;
  }
  const double *dir = r->path->dir;
  for (int k = 0; k < 3; k++)
    pt->sigma[k] = isfinite(dir[k]) ? pt->P + pt->sdev_stress * dir[k] : NAN;
  return GN_OK;
}

static int
sgn(double x, int keep)
{
  return x > 0 ? 1 : x < 0 ? -1 : keep;
}

/* the initial direction: that of the first change of eps_dev */
static int
first_direction(const gn_model_path *p)
{
  if (p->kind == GN_MODEL_PATH_KIND_SINE)
    return sgn(p->amp_dev, 1);
  for (size_t i = 0; i + 1 < p->n; i++)
    if (p->eps_dev[i + 1] != p->eps_dev[i])
      return sgn(p->eps_dev[i + 1] - p->eps_dev[i], 1);
  return 1;
}

/* ---- closed form: the reduced model on a constant-volume path -----------
 * nu, hence every parameter, is constant; between two reversals Eq. 16
 *   s = d s^max + (s_r - d s^max) exp(-beta_s |eps_dev - eps_dev,r|)
 * (and Eq. 17 for F_dev) holds exactly, written with expm1. */
static double
relax(double s, int d, double smax, double beta, double de)
{
  return s + (d * smax - s) * (-expm1(-beta * fabs(de)));
}

static int
run_closed(run_ctx *r, const gn_model_init *in, size_t nout, const double *tout,
           gn_model_point *out, gn_errctx *e)
{
  const gn_model_path *p = r->path;
  /* the boundaries of the monotonic pieces: the TABLE's nodes, or 0, the
   * reversals (2j + 1) period/4 and t_end of a SINE */
  size_t nb;
  double *bt = NULL, *be = NULL;
  if (p->kind == GN_MODEL_PATH_KIND_SINE) {
    double q = p->period / 4.0;
    size_t nrev = (size_t)(p->t_end / (2.0 * q) + 2.0);
    bt = malloc((nrev + 2) * sizeof *bt);
    be = malloc((nrev + 2) * sizeof *be);
    if (!bt || !be) {
      free(bt);
      free(be);
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    }
    nb = 0;
    bt[nb++] = 0.0;
    for (size_t j = 0; (2.0 * (double)j + 1.0) * q < p->t_end; j++)
      bt[nb++] = (2.0 * (double)j + 1.0) * q;
    bt[nb++] = p->t_end;
    for (size_t i = 0; i < nb; i++) {
      double ev, dv, de;
      gn_model_path_eval(p, bt[i], &ev, &be[i], &dv, &de);
    }
  } else {
    nb = p->n;
  }
  const double *T = bt ? bt : p->t, *E = be ? be : p->eps_dev;
  double s = in->sdev0, F = in->fdev0;
  size_t i = 0;
  int d = r->d, st = GN_OK;
  gn_model_moduli m;
  if (r->jammed
      && (st = gn_model_moduli_at(r->p, r->o->form, r->nu0, r->P_j, &m))
             != GN_OK) {
    st = gn_error_set(e, st, NULL, 0,
                      "the model's laws are undefined at nu = %.17g", r->nu0);
    goto out;
  }
  for (size_t k = 0; k < nout; k++) {
    double t = tout[k];
    while (i + 2 < nb && t > T[i + 1]) { /* to the next boundary */
      d = sgn(E[i + 1] - E[i], d);
      if (r->jammed) {
        s = relax(s, d, m.sdevmax, m.betas, E[i + 1] - E[i]);
        F = relax(F, d, m.fdevmax, m.betaf, E[i + 1] - E[i]);
      }
      i++;
    }
    int dseg = sgn(E[i + 1] - E[i], d);
    double ev, ed, dv, de;
    gn_model_path_eval(p, t, &ev, &ed, &dv, &de);
    double y[2] = { 0, 0 };
    if (r->jammed) {
      y[0] = relax(s, dseg, m.sdevmax, m.betas, ed - E[i]);
      y[1] = relax(F, dseg, m.fdevmax, m.betaf, ed - E[i]);
    }
    r->d = dseg;
    if ((st = fill(r, t, y, &out[k])) != GN_OK) {
      st = gn_error_set(e, st, NULL, 0,
                        "the model's laws are undefined at "
                        "nu = %.17g",
                        out[k].nu);
      goto out;
    }
  }
out:
  free(bt);
  free(be);
  return st;
}

/* ---- CVODE ---------------------------------------------------------------
 */

/* the end of the piece that starts in TABLE segment i: the next node where
 * the slope changes (a kink), merging collinear segments */
static size_t
piece_end(const gn_model_path *p, size_t i)
{
  size_t j = i + 1;
  double h = p->t[i + 1] - p->t[i];
  double sv = (p->eps_v[i + 1] - p->eps_v[i]) / h;
  double sd = (p->eps_dev[i + 1] - p->eps_dev[i]) / h;
  while (j + 1 < p->n) {
    double hj = p->t[j + 1] - p->t[j];
    double sv2 = (p->eps_v[j + 1] - p->eps_v[j]) / hj;
    double sd2 = (p->eps_dev[j + 1] - p->eps_dev[j]) / hj;
    double tol = 1e-13 * (fabs(sv) + fabs(sd));
    if (fabs(sv2 - sv) > tol || fabs(sd2 - sd) > tol)
      break;
    j++;
  }
  return j;
}

typedef struct {
  SUNContext ctx;
  N_Vector y;
  void *mem;
  SUNNonlinearSolver nls;
} cv_objs;

static void
cv_free(cv_objs *c)
{
  if (c->mem)
    CVodeFree(&c->mem);
  if (c->nls)
    SUNNonlinSolFree(c->nls);
  if (c->y)
    N_VDestroy(c->y);
  if (c->ctx)
    SUNContext_Free(&c->ctx);
  memset(c, 0, sizeof *c);
}

/* restart at (t, y) after a kink or a root: new direction or phase */
static int
cv_restart(run_ctx *r, cv_objs *c, double t, double tstop, gn_errctx *e)
{
  int flag;
  root_layout(r);
  if ((flag = CVodeReInit(c->mem, t, c->y)) != CV_SUCCESS)
    return cv_fail(r, "CVodeReInit", flag, t, e);
  if ((flag = CVodeRootInit(c->mem, r->nroots, roots)) != CV_SUCCESS)
    return cv_fail(r, "CVodeRootInit", flag, t, e);
  if ((flag = CVodeSetStopTime(c->mem, tstop)) != CV_SUCCESS)
    return cv_fail(r, "CVodeSetStopTime", flag, t, e);
  return GN_OK;
}

/* the state at a root: (un)jamming, P = 0, a reversal */
static void
on_root(run_ctx *r, cv_objs *c, double t)
{
  int found[3] = { 0, 0, 0 };
  double *y = N_VGetArrayPointer(c->y);
  int nv = nvars(r->o->kind);
  CVodeGetRootInfo(c->mem, found);
  double ev, ed, dv, de;
  gn_model_path_eval(r->path, t, &ev, &ed, &dv, &de);
  if (found[0] != 0) {
    if (dv > 0 && !r->jammed) { /* jams: starts from zero stress */
      r->jammed = 1;
      r->ev_j = ev;
      r->P_j = 0.0;
      gn_model_moduli m;
      double nu = r->nu0 * exp(ev);
      r->plaw_j = gn_model_moduli_at(r->p, r->o->form, nu, 0.0, &m) == GN_OK
                      ? m.p_law
                      : 0.0;
      for (int k = 0; k < nv; k++)
        y[k] = 0.0;
    } else if (dv < 0 && r->jammed) { /* below jamming: no stress */
      r->jammed = 0;
      for (int k = 0; k < nv; k++)
        y[k] = 0.0;
    }
  }
  if (r->ir_p > 0 && found[r->ir_p] < 0 && r->jammed) {
    /* the full model's P reached 0 above nuc: the packing loses its
     * contacts here, and jams again only above this nu */
    r->jammed = 0;
    r->ev_jam = ev;
    for (int k = 0; k < nv; k++)
      y[k] = 0.0;
  }
  if (r->ir_rev > 0 && found[r->ir_rev] != 0)
    r->d = -r->d;
}

static int
run_cvode(run_ctx *r, size_t nout, const double *tout, gn_model_point *out,
          gn_model_stats *stats, gn_errctx *e)
{
  const gn_model_path *p = r->path;
  const gn_model_opts *o = r->o;
  cv_objs c;
  memset(&c, 0, sizeof c);
  int nv = nvars(o->kind), flag, st = GN_OK;
  double t0 = p->kind == GN_MODEL_PATH_KIND_SINE ? 0.0 : p->t[0];
  size_t seg = 0, pend_i = 0;
  double pend;
  if (p->kind == GN_MODEL_PATH_KIND_SINE)
    pend = p->t_end;
  else {
    pend_i = piece_end(p, 0);
    pend = p->t[pend_i];
    r->d = sgn(p->eps_dev[pend_i] - p->eps_dev[0], r->d);
  }
  if (SUNContext_Create(NULL, &c.ctx) != 0 || !(c.y = N_VNew_Serial(nv, c.ctx))
      || !(c.mem = CVodeCreate(o->lmm == GN_MODEL_LMM_ADAMS ? CV_ADAMS : CV_BDF,
                               c.ctx))) {
    cv_free(&c);
    return gn_error_set(e, GN_ENOMEM, NULL, 0,
                        "CVODE: cannot create its context, vector or memory");
  }
  double *y = N_VGetArrayPointer(c.y);
  for (int k = 0; k < nv; k++)
    y[k] = r->yinit[k];
  root_layout(r);
#define CV(call, name)                                                         \
  if ((flag = (call)) != CV_SUCCESS) {                                         \
    st = cv_fail(r, name, flag, t0, e);                                        \
    goto done;                                                                 \
  }
  CV(CVodeSetErrHandlerFn(c.mem, err_handler, r), "CVodeSetErrHandlerFn");
  CV(CVodeInit(c.mem, rhs, t0, c.y), "CVodeInit");
  CV(CVodeSStolerances(c.mem, o->rtol, o->atol), "CVodeSStolerances");
  CV(CVodeSetUserData(c.mem, r), "CVodeSetUserData");
  if (!(c.nls = SUNNonlinSol_FixedPoint(c.y, 0, c.ctx))) {
    st = gn_error_set(e, GN_ENOMEM, NULL, 0,
                      "CVODE: cannot create the fixed-point solver");
    goto done;
  }
  CV(CVodeSetNonlinearSolver(c.mem, c.nls), "CVodeSetNonlinearSolver");
  CV(CVodeSetMaxNumSteps(c.mem, o->max_steps), "CVodeSetMaxNumSteps");
  CV(CVodeRootInit(c.mem, r->nroots, roots), "CVodeRootInit");
  CV(CVodeSetStopTime(c.mem, pend), "CVodeSetStopTime");
#undef CV
  double t = t0;
  long nroot = 0, nrestart = 0;
  size_t k = 0;
  while (k < nout) {
    if (tout[k] <= t) {
      if ((st = fill(r, t, y, &out[k])) != GN_OK) {
        st = gn_error_set(e, st, NULL, 0,
                          "the model's laws are undefined at nu = %.17g",
                          out[k].nu);
        goto done;
      }
      k++;
      continue;
    }
    if (t >= pend && p->kind == GN_MODEL_PATH_KIND_TABLE && pend_i + 1 < p->n) {
      /* a kink (the points there were written with the arriving piece's
       * direction): the next piece, its direction, a restart */
      seg = pend_i;
      pend_i = piece_end(p, seg);
      pend = p->t[pend_i];
      r->d = sgn(p->eps_dev[pend_i] - p->eps_dev[seg], r->d);
      nrestart++;
      if ((st = cv_restart(r, &c, t, pend, e)) != GN_OK)
        goto done;
      continue;
    }
    double tg = tout[k] < pend ? tout[k] : pend, tret = t;
    flag = CVode(c.mem, tg, c.y, &tret, CV_NORMAL);
    if (flag == CV_ROOT_RETURN) {
      on_root(r, &c, tret);
      t = tret;
      nroot++;
      nrestart++;
      if ((st = cv_restart(r, &c, t, pend, e)) != GN_OK)
        goto done;
      continue;
    }
    if (flag < 0) {
      st = cv_fail(r, "CVode", flag, tret, e);
      goto done;
    }
    t = tret >= pend ? pend : tret;
  }
  if (stats) {
    long ns = 0, nf = 0;
    CVodeGetNumSteps(c.mem, &ns);
    CVodeGetNumRhsEvals(c.mem, &nf);
    stats->steps = ns;
    stats->rhs_evals = nf;
    stats->roots = nroot;
    stats->restarts = nrestart;
  }
done:
  cv_free(&c);
  return st;
}

int
gn_model_run(const gn_model_params *p, const gn_model_opts *o,
             const gn_model_init *in, const gn_model_path *path, size_t nout,
             const double *tout, gn_model_point *out, gn_model_stats *stats,
             gn_errctx *e)
{
  int st;
  if (stats)
    memset(stats, 0, sizeof *stats);
  if ((st = gn_model_path_check(path, e)) != GN_OK)
    return st;
  if ((unsigned)o->kind > 1 || (unsigned)o->form > 1 || (unsigned)o->method > 2
      || (unsigned)o->lmm > 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "unknown model option");
  if (!(o->rtol > 0) || !(o->rtol < 1) || !(o->atol > 0) || !isfinite(o->atol)
      || o->max_steps < 1)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "tolerances must be 0 < rtol < 1, atol > 0 (got "
                        "%g, %g); max_steps >= 1",
                        o->rtol, o->atol);
  if (!(in->nu0 > 0) || !isfinite(in->nu0) || !isfinite(in->sdev0)
      || !isfinite(in->fdev0) || isinf(in->P0))
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "initial state: nu0 > 0, s_dev0, F_dev0 and P0 "
                        "finite");
  double tlo = path->kind == GN_MODEL_PATH_KIND_SINE ? 0.0 : path->t[0];
  double thi = path->kind == GN_MODEL_PATH_KIND_SINE ? path->t_end
                                                     : path->t[path->n - 1];
  for (size_t k = 0; k < nout; k++)
    if (!(tout[k] >= tlo && tout[k] <= thi) || (k && tout[k] < tout[k - 1]))
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "output time %zu (%.17g) outside the path "
                          "[%.17g, %.17g] or before the previous one",
                          k + 1, tout[k], tlo, thi);
  run_ctx r;
  memset(&r, 0, sizeof r);
  r.p = p;
  r.o = o;
  r.path = path;
  gni_model_form_factors(o->form, &r.cA, &r.cG);
  r.d = first_direction(path);
  r.law_st = GN_OK;
  r.c_nu = NAN;
  if (!isfinite(p->st.nuc))
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "no jamming volume fraction (nuc) for the pressure "
                        "law");
  double ev0, ed0, dv0, de0;
  gn_model_path_eval(path, tlo, &ev0, &ed0, &dv0, &de0);
  /* nu0 is the volume fraction at the path's start (eps_v there may be
   * non-zero for a table): nu = nu0 exp(eps_v - eps_v(start)) */
  r.nu0 = in->nu0 * exp(-ev0);
  r.ev_jam = log(p->st.nuc / r.nu0);
  r.jammed = in->nu0 > p->st.nuc;
  gn_model_moduli m0;
  if (r.jammed) {
    if ((st = gn_model_moduli_at(p, o->form, in->nu0, 0.0, &m0)) != GN_OK)
      return gn_error_set(e, st, NULL, 0,
                          "the model's laws are undefined at nu0 = %.17g: "
                          "a parameter is missing or outside its domain",
                          in->nu0);
    r.P_j = isnan(in->P0) ? m0.p_law : in->P0;
    if (!(r.P_j >= 0))
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "initial pressure P0 = %.17g < 0", r.P_j);
    r.plaw_j = m0.p_law;
    r.ev_j = ev0;
  } else if (!isnan(in->P0) && in->P0 != 0) {
    return gn_error_set(e, GN_EDOM, NULL, 0,
                        "nu0 = %.17g <= nuc = %.17g: the packing is not "
                        "jammed and carries no pressure, P0 must be 0 "
                        "(got %.17g)",
                        in->nu0, p->st.nuc, in->P0);
  }
  r.Pref = r.P_j > 0 ? r.P_j : (p->st.p0 > 0 ? p->st.p0 : 1.0);
  if (r.jammed) {
    if (o->kind == GN_MODEL_KIND_FULL) {
      r.yinit[0] = r.P_j / r.Pref;
      r.yinit[1] = in->sdev0 * r.P_j / r.Pref;
      r.yinit[2] = m0.ascale * in->fdev0 / r.Pref;
      r.yinit[3] = in->fdev0;
    } else {
      r.yinit[0] = in->sdev0;
      r.yinit[1] = in->fdev0;
    }
  }
  int exact = o->kind == GN_MODEL_KIND_REDUCED && gn_model_path_isochoric(path);
  if (o->method == GN_MODEL_METHOD_CLOSED && !exact)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "no closed form is exact here: Eqs. 16/17 hold in "
                        "closed form only for the reduced model on a "
                        "constant-volume path");
  if (exact && o->method != GN_MODEL_METHOD_CVODE) {
    if (stats)
      stats->used = GN_MODEL_METHOD_CLOSED;
    return run_closed(&r, in, nout, tout, out, e);
  }
  if (stats)
    stats->used = GN_MODEL_METHOD_CVODE;
  return run_cvode(&r, nout, tout, out, stats, e);
}
