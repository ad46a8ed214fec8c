/* law.c -- gn_model: names, the material's moduli at a state, strain paths
 * (see gn_model.h).  The laws themselves are gn_jam's: nothing of Eqs. 10,
 * 12, 13, 18 is written out again here. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include <granum/gn_model.h>

#include "model/model_impl.h"
#include "core/enum_impl.h"

GNI_ENUM_DEFINE(gn_model_kind, "full", "reduced")
GNI_ENUM_DEFINE(gn_model_form, "kumar2014", "luding")
GNI_ENUM_DEFINE(gn_model_method, "auto", "cvode", "closed")
GNI_ENUM_DEFINE(gn_model_lmm, "bdf", "adams")
GNI_ENUM_PARSE(gn_model_dirname, "iso", "uniaxial", "d2", "d3")
GNI_ENUM_DEFINE(gn_model_pathname, "iso", "uniaxial", "d2", "d3", "cyclic")

void
gn_model_params_init(gn_model_params *p)
{
  gn_jam_state_init(&p->st);
  p->q.nuc = NAN;
  for (int k = 0; k < 4; k++)
    p->q.q[k].Qmax = p->q.q[k].Qv = p->q.q[k].alpha = NAN;
  p->alpha0 = 1.0;
  p->B = p->goct = NAN;
  p->sdevmax = p->betas = p->fdevmax = p->betaf = NAN;
  p->betaA = p->amax = NAN;
}

void
gn_model_opts_init(gn_model_opts *o)
{
  o->kind = GN_MODEL_KIND_FULL;
  o->form = GN_MODEL_FORM_KUMAR2014;
  o->method = GN_MODEL_METHOD_AUTO;
  o->lmm = GN_MODEL_LMM_BDF;
  o->rtol = 1e-8;
  o->atol = 1e-12;
  o->max_steps = 100000;
}

void
gn_model_init_init(gn_model_init *i)
{
  i->nu0 = NAN;
  i->P0 = NAN;
  i->sdev0 = 0.0;
  i->fdev0 = 0.0;
}

/* c_A and c_G of the two forms of Eq. 15's second line, for eps_v the full
 * volumetric strain (Eq. 15's D delta eps_v with Eq. 1's eps_v = delta
 * eps_v here, D = 3): kumar-2014 D A (1/3) d eps_v = A d eps_v and G S;
 * the slides A (1/3) d eps_v and D G S. */
void
gni_model_form_factors(gn_model_form f, double *cA, double *cG)
{
  if (f == GN_MODEL_FORM_LUDING) {
    *cA = 1.0 / 3.0;
    *cG = 3.0;
  } else {
    *cA = 1.0;
    *cG = 1.0;
  }
}

/* Eq. 18 law k at nu, clamped to its own nuc from below (value Q_max + Q_v
 * there), or the constant override. */
static int
qlaw(const gn_model_params *p, int k, double nu, double over, double *v)
{
  if (!isnan(over)) {
    *v = over;
    return GN_OK;
  }
  gn_result r;
  double nq = p->q.nuc;
  int st = gn_jam_qlaw_e(&p->q.q[k], nu > nq ? nu : nq, nq, &r);
  *v = r.val;
  return st;
}

int
gn_model_moduli_at(const gn_model_params *p, gn_model_form form, double nu,
                   double P, gn_model_moduli *m)
{
  memset(m, 0, sizeof *m);
  if (!(nu > 0) || !isfinite(nu))
    return GN_EINVAL;
  if (!isfinite(p->st.nuc))
    return GN_EDOM;
  if (!(nu > p->st.nuc)) {
    m->jammed = 0; /* no contacts carry force: every modulus is 0 */
    return GN_OK;
  }
  m->jammed = 1;
  gn_result r;
  int st = gn_jam_pressure_law_e(&p->st, nu, &r);
  if (st != GN_OK)
    return GN_EDOM;
  m->p_law = r.val;
  if ((st = gn_jam_coord_e(&p->st, nu, &r)) != GN_OK)
    return GN_EDOM;
  m->C = r.val;
  if (!isnan(p->B))
    m->B = p->B;
  else if ((st = gn_jam_bulk_law_e(&p->st, nu, &r)) == GN_OK)
    m->B = r.val;
  else
    return GN_EDOM;
  if (qlaw(p, GN_JAM_QPARAM_SDEV_MAX, nu, p->sdevmax, &m->sdevmax) != GN_OK
      || qlaw(p, GN_JAM_QPARAM_BETA_S, nu, p->betas, &m->betas) != GN_OK
      || qlaw(p, GN_JAM_QPARAM_FDEV_MAX, nu, p->fdevmax, &m->fdevmax) != GN_OK
      || qlaw(p, GN_JAM_QPARAM_BETA_F, nu, p->betaf, &m->betaf) != GN_OK)
    return GN_EDOM;
  if (!(m->sdevmax > 0) || !(m->betas >= 0) || !(m->betaf >= 0)
      || !isfinite(m->fdevmax))
    return GN_EDOM;
  m->betaA = isnan(p->betaA) ? m->betaf : p->betaA;
  if (!isfinite(p->alpha0) || !isfinite(p->st.p0))
    return GN_EDOM;
  m->ascale = p->alpha0 * p->st.p0 * nu * m->C;
  m->amax = isnan(p->amax) ? m->ascale * m->fdevmax : p->amax;
  double cA, cG;
  gni_model_form_factors(form, &cA, &cG);
  m->goct = isnan(p->goct) ? m->betas * m->sdevmax * P / cG : p->goct;
  if (!isfinite(m->B) || !isfinite(m->betaA) || !isfinite(m->amax)
      || (!isfinite(m->goct) && isfinite(P)))
    return GN_EDOM;
  return GN_OK;
}

/* ---- paths ----------------------------------------------------------------
 */

int
gn_model_direction(gn_model_dirname d, double *dv, double *dd, double dir[3])
{
  switch (d) {
  case GN_MODEL_DIRNAME_ISO: /* E = eps (1,1,1) */
    *dv = 3.0;
    *dd = 0.0;
    dir[0] = dir[1] = dir[2] = 0.0; /* no deviator */
    return GN_OK;
  case GN_MODEL_DIRNAME_UNIAXIAL: /* (0,0,1): deviator (-1,-1,2)/3, sqrt(3J2) =
                                     1 */
  case GN_MODEL_DIRNAME_D3: /* (-1/2,-1/2,1): traceless, sqrt(3J2) = 3/2 */
    *dv = d == GN_MODEL_DIRNAME_UNIAXIAL ? 1.0 : 0.0;
    *dd = d == GN_MODEL_DIRNAME_UNIAXIAL ? 1.0 : 1.5;
    dir[0] = dir[1] = -1.0 / 3.0;
    dir[2] = 2.0 / 3.0;
    return GN_OK;
  case GN_MODEL_DIRNAME_D2: /* (-1,0,1): traceless, sqrt(3J2) = sqrt(3) */
    *dv = 0.0;
    *dd = sqrt(3.0);
    dir[0] = -1.0 / sqrt(3.0);
    dir[1] = 0.0;
    dir[2] = 1.0 / sqrt(3.0);
    return GN_OK;
  }
  return GN_EINVAL;
}

int
gn_model_path_check(const gn_model_path *p, gn_errctx *e)
{
  if (p->kind == GN_MODEL_PATH_KIND_SINE) {
    if (!(p->period > 0) || !isfinite(p->period) || !(p->t_end > 0)
        || !isfinite(p->t_end) || !isfinite(p->amp_v) || !isfinite(p->amp_dev))
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "cyclic path: period and end time must be > 0, "
                          "amplitudes finite");
    return GN_OK;
  }
  if (p->kind != GN_MODEL_PATH_KIND_TABLE)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "unknown path kind");
  if (p->n < 2 || !p->t || !p->eps_v || !p->eps_dev)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "a strain path needs at least 2 points (has %zu)",
                        p->n);
  for (size_t i = 0; i < p->n; i++) {
    if (!isfinite(p->t[i]) || !isfinite(p->eps_v[i])
        || !isfinite(p->eps_dev[i]))
      return gn_error_set(e, GN_EINVAL, NULL, (long)i + 1,
                          "path point %zu: t, eps_v and eps_dev must be "
                          "finite",
                          i + 1);
    if (i > 0 && !(p->t[i] > p->t[i - 1]))
      return gn_error_set(e, GN_EINVAL, NULL, (long)i + 1,
                          "path point %zu: time %.17g does not increase "
                          "(previous %.17g): the path time must be strictly "
                          "increasing",
                          i + 1, p->t[i], p->t[i - 1]);
  }
  return GN_OK;
}

/* the segment [t[i], t[i+1]] holding t (the last one for t >= t[n-1]) */
size_t
gni_model_segment(const gn_model_path *p, double t)
{
  size_t lo = 0, hi = p->n - 1;
  if (t >= p->t[hi - 1])
    return hi - 1;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (p->t[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

void
gn_model_path_eval(const gn_model_path *p, double t, double *ev, double *ed,
                   double *dev, double *ded)
{
  if (p->kind == GN_MODEL_PATH_KIND_SINE) {
    double w = 2.0 * M_PI / p->period;
    double s = sin(w * t), c = cos(w * t);
    *ev = p->amp_v != 0 ? p->amp_v * s : 0.0;
    *ed = p->amp_dev * s;
    *dev = p->amp_v != 0 ? p->amp_v * w * c : 0.0;
    *ded = p->amp_dev * w * c;
    return;
  }
  if (t <= p->t[0])
    t = p->t[0];
  if (t >= p->t[p->n - 1])
    t = p->t[p->n - 1];
  size_t i = gni_model_segment(p, t);
  double h = p->t[i + 1] - p->t[i];
  double th = (t - p->t[i]) / h;
  double dv = p->eps_v[i + 1] - p->eps_v[i];
  double dd = p->eps_dev[i + 1] - p->eps_dev[i];
  /* exact at both nodes */
  *ev = th < 0.5 ? p->eps_v[i] + th * dv : p->eps_v[i + 1] - (1 - th) * dv;
  *ed = th < 0.5 ? p->eps_dev[i] + th * dd : p->eps_dev[i + 1] - (1 - th) * dd;
  *dev = dv / h;
  *ded = dd / h;
}

int
gn_model_path_isochoric(const gn_model_path *p)
{
  if (p->kind == GN_MODEL_PATH_KIND_SINE)
    return p->amp_v == 0;
  for (size_t i = 1; i < p->n; i++)
    if (p->eps_v[i] != p->eps_v[0])
      return 0;
  return 1;
}
