/* jam.c -- state and jamming laws of kumar-2014 and the luding slides
 * (see gn_jam.h).
 *
 * Error estimates: every law here is a handful of floating-point operations
 * on exact inputs.  The one place accuracy is at risk is u = nu/nuc - 1 near
 * jamming; it is computed as (nu - nuc)/nuc, where the subtraction is exact
 * (Sterbenz) for nuc/2 <= nu <= 2 nuc, so u carries a relative error of at
 * most 2 eps instead of the eps/u of the naive form.  The estimates below
 * are (number of rounded operations + propagation) * eps * the magnitudes
 * of the terms, which bounds the rounding of the evaluation.
 */
#include <config.h>

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <granum/gn_jam.h>
#include <granum/gn_table.h>
#include "core/enum_impl.h"

#define EPS DBL_EPSILON

/* Outside the domain: status GN_EDOM, val = err = NaN (as gsl_sf's
 * GSL_EDOM), so a caller that ignores the status cannot mistake it for a
 * value. */
static int
domain(gn_result *r)
{
  r->val = NAN;
  r->err = NAN;
  return GN_EDOM;
}

static int
finite_pos(double x)
{
  return isfinite(x) && x > 0;
}

/* ---- Eq. 11 ---------------------------------------------------------------
 */

int
gn_jam_nuc_e(double w, double nuc0, double nuc_inf, gn_result *r)
{
  if (!(w >= 1.0) || !isfinite(nuc0) || !isfinite(nuc_inf))
    return domain(r);
  /* t = 3 w^-2 - 2 w^-3 = iw^2 (3 - 2 iw), iw = 1/w in (0, 1]: no overflow
   * for large w, t -> 0 (nuc -> nuc_inf) as w -> inf, t = 1 at w = 1. */
  double iw = 1.0 / w;
  double t = iw * iw * (3.0 - 2.0 * iw);
  double d = nuc_inf - nuc0;
  r->val = nuc_inf - d * t;
  r->err = EPS * (fabs(nuc_inf) + 6.0 * fabs(d * t) + fabs(r->val));
  return GN_OK;
}

double
gn_jam_nuc(double w, double nuc0, double nuc_inf)
{
  gn_result r;
  return gn_jam_nuc_e(w, nuc0, nuc_inf, &r) == GN_OK ? r.val : NAN;
}

/* kumar-2014 Table 2 */
static const double table2[4][2] = {
  { 0.6453, 0.6710 }, /* ISO */
  { 0.6394, 0.6675 }, /* UNI */
  { 0.6381, 0.6647 }, /* DEV */
  { 0.6500, 0.6828 }, /* Ogarko and Luding (2012) */
};

GNI_ENUM_DEFINE(gn_jam_mode, "iso", "uni", "dev", "ol2012")

int
gn_jam_table2(gn_jam_mode m, double *nuc0, double *nuc_inf)
{
  if ((unsigned)m >= 4)
    return GN_EINVAL;
  *nuc0 = table2[m][0];
  *nuc_inf = table2[m][1];
  return GN_OK;
}

int
gn_jam_nuc_mode_e(gn_jam_mode m, double w, gn_result *r)
{
  double a, b;
  if (gn_jam_table2(m, &a, &b) != GN_OK) {
    r->val = r->err = NAN;
    return GN_EINVAL;
  }
  return gn_jam_nuc_e(w, a, b, r);
}

/* ---- isotropic state laws ---------------------------------------------------
 */

void
gn_jam_state_init(gn_jam_state *s)
{
  s->nuc = s->nuc_c = NAN;
  s->p0 = s->gamma_p = NAN;
  s->C0 = 6.0;
  s->C1 = NAN;
  s->alpha = 0.60;
  s->phi_c = s->phi_v = NAN;
  s->g3 = NAN;
}

int
gn_jam_strain_e(double nu, double nuc, gn_result *r)
{
  if (!finite_pos(nu) || !finite_pos(nuc))
    return domain(r);
  /* -ln(nu/nuc) = -log1p((nu - nuc)/nuc): accurate near jamming */
  double u = (nu - nuc) / nuc;
  r->val = -log1p(u);
  r->err = 4.0 * EPS * fabs(r->val);
  return GN_OK;
}

/* u = nu/nuc - 1 >= 0, or -1 when outside the domain */
static double
excess(double nu, double nuc)
{
  if (!finite_pos(nu) || !finite_pos(nuc) || nu < nuc)
    return -1.0;
  return (nu - nuc) / nuc;
}

int
gn_jam_cstar_e(const gn_jam_state *s, double nu, gn_result *r)
{
  double u = excess(nu, s->nuc_c);
  if (u < 0 || !isfinite(s->C0) || !isfinite(s->C1) || !(s->alpha > 0)
      || !isfinite(s->alpha))
    return domain(r);
  double t = s->C1 * pow(u, s->alpha);
  r->val = s->C0 + t;
  r->err
      = EPS * (fabs(s->C0) + (3.0 + 2.0 * s->alpha) * fabs(t) + fabs(r->val));
  return GN_OK;
}

double
gn_jam_cstar(const gn_jam_state *s, double nu)
{
  gn_result r;
  return gn_jam_cstar_e(s, nu, &r) == GN_OK ? r.val : NAN;
}

int
gn_jam_rattlers_e(const gn_jam_state *s, double nu, gn_result *r)
{
  double u = excess(nu, s->nuc_c);
  if (u < 0 || !isfinite(s->phi_c) || !isfinite(s->phi_v))
    return domain(r);
  double a = s->phi_v * u;
  r->val = s->phi_c * exp(-a);
  r->err = EPS * fabs(r->val) * (3.0 + 3.0 * fabs(a));
  return GN_OK;
}

double
gn_jam_rattlers(const gn_jam_state *s, double nu)
{
  gn_result r;
  return gn_jam_rattlers_e(s, nu, &r) == GN_OK ? r.val : NAN;
}

int
gn_jam_coord_e(const gn_jam_state *s, double nu, gn_result *r)
{
  gn_result c, f;
  if (gn_jam_cstar_e(s, nu, &c) != GN_OK
      || gn_jam_rattlers_e(s, nu, &f) != GN_OK)
    return domain(r);
  double q = 1.0 - f.val;
  r->val = c.val * q;
  r->err = c.err * fabs(q) + fabs(c.val) * (f.err + EPS * (1.0 + fabs(f.val)))
           + EPS * fabs(r->val);
  return GN_OK;
}

int
gn_jam_pstar_e(const gn_jam_state *s, double x, gn_result *r)
{
  if (!(x >= 0) || !isfinite(x) || !isfinite(s->p0) || !isfinite(s->gamma_p))
    return domain(r);
  double g = s->gamma_p * x;
  r->val = s->p0 * x * (1.0 - g);
  r->err = EPS * (4.0 * fabs(r->val) + 2.0 * fabs(s->p0 * x * g));
  return GN_OK;
}

double
gn_jam_pstar(const gn_jam_state *s, double x)
{
  gn_result r;
  return gn_jam_pstar_e(s, x, &r) == GN_OK ? r.val : NAN;
}

int
gn_jam_pressure_e(const gn_jam_state *s, double nu, double C, gn_result *r)
{
  double u = excess(nu, s->nuc);
  if (u < 0 || !(C >= 0) || !isfinite(C))
    return domain(r);
  gn_result ps;
  double x = log1p(u); /* -eps_v = ln(nu/nuc), relative error <= 3 eps */
  if (gn_jam_pstar_e(s, x, &ps) != GN_OK)
    return domain(r);
  double f = nu * C / s->nuc;
  r->val = ps.val * f;
  r->err
      = ps.err * fabs(f) + EPS * fabs(r->val) * 6.0
        + 3.0 * EPS * fabs(s->p0 * x * f) * (1.0 + 2.0 * fabs(s->gamma_p * x));
  return GN_OK;
}

int
gn_jam_pressure_law_e(const gn_jam_state *s, double nu, gn_result *r)
{
  gn_result c;
  if (gn_jam_coord_e(s, nu, &c) != GN_OK)
    return domain(r);
  int st = gn_jam_pressure_e(s, nu, c.val, r);
  if (st == GN_OK && c.val != 0)
    r->err += fabs(r->val) * c.err / fabs(c.val);
  return st;
}

int
gn_jam_bulk_e(const gn_jam_state *s, double nu, double C, double dlnFv_dx,
              gn_result *r)
{
  double u = excess(nu, s->nuc);
  if (u < 0 || !(C >= 0) || !isfinite(C) || !isfinite(dlnFv_dx)
      || !isfinite(s->p0) || !isfinite(s->gamma_p))
    return domain(r);
  double x = log1p(u);
  double g = s->gamma_p * x;
  double pre = s->p0 * nu * C / s->nuc; /* p0 F_v/(g3 nuc) */
  double a = 1.0 - 2.0 * g, b = x * (1.0 - g) * dlnFv_dx;
  r->val = pre * (a + b);
  r->err = EPS * fabs(pre)
           * (6.0 * (fabs(a) + fabs(b)) + 4.0 * fabs(g) + 2.0 * fabs(a + b));
  return GN_OK;
}

int
gn_jam_bulk_law_e(const gn_jam_state *s, double nu, gn_result *r)
{
  double u = excess(nu, s->nuc);
  double uc = excess(nu, s->nuc_c);
  if (u < 0 || uc < 0 || !isfinite(s->p0) || !isfinite(s->gamma_p))
    return domain(r);
  gn_result cs, fr;
  if (gn_jam_cstar_e(s, nu, &cs) != GN_OK
      || gn_jam_rattlers_e(s, nu, &fr) != GN_OK)
    return domain(r);
  double q = 1.0 - fr.val;
  double C = cs.val * q;
  if (!(C > 0))
    return domain(r);
  double x = log1p(u);
  /* x dlnF_v/dx = x [1 + (nu/C) dC/dnu], with
   *   nu dC/dnu = nu [C*' (1 - phi_r) - C* phi_r'],
   *   nu C*'  = C1 alpha (nu/nuc_c) uc^(alpha - 1),
   *   nu phi_r' = -phi_v (nu/nuc_c) phi_r.
   * The term x uc^(alpha-1) is written (x/uc) uc^alpha, x/uc -> nuc_c/nuc
   * ... finite at uc = 0; when nuc = nuc_c, x/uc = log1p(u)/u -> 1. */
  double ratio = nu / s->nuc_c;
  double xs; /* x * uc^(alpha-1) */
  if (uc > 0)
    xs = (x / uc) * pow(uc, s->alpha);
  else
    xs = (s->alpha > 1.0 || x == 0) ? 0.0 : (s->alpha == 1.0 ? x : INFINITY);
  if (!isfinite(xs))
    return domain(r);
  double x_nuCs = s->C1 * s->alpha * ratio * xs * q; /* x nu C*' (1-phi_r) */
  double x_nuFr = -x * s->phi_v * ratio * fr.val;    /* x nu phi_r' */
  double xdln = x + (x_nuCs - cs.val * x_nuFr) / C;
  double g = s->gamma_p * x;
  double pre = s->p0 * nu * C / s->nuc;
  double a = 1.0 - 2.0 * g, b = (1.0 - g) * xdln;
  r->val = pre * (a + b);
  r->err = EPS * fabs(pre)
               * (10.0 * (fabs(a) + fabs(b)) + 4.0 * fabs(g)
                  + 10.0 * (1.0 + s->alpha) * fabs((1.0 - g) * x_nuCs / C))
           + fabs(r->val) * (cs.err / fabs(cs.val) + fr.err / fabs(q));
  return GN_OK;
}

int
gn_jam_fabric_e(double g3, double nu, double C, gn_result *r)
{
  if (!(g3 >= 1.0) || !isfinite(g3) || !finite_pos(nu) || !(C >= 0)
      || !isfinite(C))
    return domain(r);
  r->val = g3 * nu * C;
  r->err = 2.0 * EPS * fabs(r->val);
  return GN_OK;
}

/* ---- Eqs. 18, 19 --------------------------------------------------------- */

int
gn_jam_qlaw_e(const gn_jam_qcoef *q, double nu, double nuc, gn_result *r)
{
  double u = excess(nu, nuc);
  if (u < 0 || !isfinite(q->Qmax) || !isfinite(q->Qv) || !isfinite(q->alpha))
    return domain(r);
  double a = q->alpha * u;
  double t = q->Qv * exp(-a);
  r->val = q->Qmax + t;
  r->err
      = EPS * (fabs(q->Qmax) + fabs(t) * (4.0 + 3.0 * fabs(a)) + fabs(r->val));
  return GN_OK;
}

GNI_ENUM_DEFINE(gn_jam_qparam, "sdevmax", "betas", "fdevmax", "betaf")

int
gn_jam_eq19_coef(gn_jam_qparam which, double nuc, gn_jam_qcoef *q)
{
  if (!(nuc > 0 && nuc <= 1))
    return GN_EDOM;
  /* kumar-2014 Table 3 (w-independent constants) and the two linear laws
   * below Eq. 19 */
  switch (which) {
  case GN_JAM_QPARAM_SDEV_MAX:
    q->Qmax = -1.0 + 1.7 * nuc;
    q->Qv = 0.11;
    q->alpha = 12.0;
    return GN_OK;
  case GN_JAM_QPARAM_BETA_S:
    q->Qmax = 31.0;
    q->Qv = 116.0;
    q->alpha = 22.0;
    return GN_OK;
  case GN_JAM_QPARAM_FDEV_MAX:
    q->Qmax = 0.0;
    q->Qv = -0.9 + 1.6 * nuc;
    q->alpha = 4.8;
    return GN_OK;
  case GN_JAM_QPARAM_BETA_F:
    q->Qmax = 0.0;
    q->Qv = 72.0;
    q->alpha = 6.0;
    return GN_OK;
  }
  return GN_EINVAL;
}

int
gn_jam_eq19_e(gn_jam_qparam which, double nu, double nuc, gn_result *r)
{
  gn_jam_qcoef q;
  int st = gn_jam_eq19_coef(which, nuc, &q);
  if (st != GN_OK) {
    r->val = r->err = NAN;
    return st;
  }
  st = gn_jam_qlaw_e(&q, nu, nuc, r);
  if (st == GN_OK
      && (which == GN_JAM_QPARAM_SDEV_MAX || which == GN_JAM_QPARAM_FDEV_MAX))
    r->err += 3.0 * EPS * (1.0 + 1.7 * nuc); /* the linear law's rounding */
  return st;
}

/* ---- Eqs. 16, 17 --------------------------------------------------------- */

int
gn_jam_evolution_e(double Qmax, double Q0, double beta, double eps_dev,
                   gn_result *r)
{
  if (!isfinite(Qmax) || !isfinite(Q0) || !(beta >= 0) || !isfinite(beta)
      || !(eps_dev >= 0) || !isfinite(eps_dev))
    return domain(r);
  /* Q = Q0 - (Qmax - Q0) expm1(-beta eps): exact at eps = 0, no
   * cancellation for small beta eps. */
  double a = beta * eps_dev;
  double d = Qmax - Q0;
  double t = d * expm1(-a);
  r->val = Q0 - t;
  r->err = EPS
           * (fabs(Q0) + 4.0 * fabs(t) + fabs(d) * a * exp(-a) * 2.0
              + fabs(r->val));
  return GN_OK;
}

double
gn_jam_evolution(double Qmax, double Q0, double beta, double eps_dev)
{
  gn_result r;
  return gn_jam_evolution_e(Qmax, Q0, beta, eps_dev, &r) == GN_OK ? r.val : NAN;
}

/* ---- parameter sets from share/data -------------------------------------- */

typedef struct {
  size_t nrows, ncols;
  double *v; /* row-major */
  char **names;
} table;

static void
table_free(table *t)
{
  for (size_t k = 0; t->names && k < t->ncols; k++)
    free(t->names[k]);
  free(t->names);
  free(t->v);
  memset(t, 0, sizeof *t);
}

static int
table_read(const char *datadir, const char *file, table *t, char *path,
           size_t pathlen, gn_errctx *e)
{
  memset(t, 0, sizeof *t);
  if (!datadir)
    datadir = gn_datadir();
  snprintf(path, pathlen, "%s/%s", datadir, file);
  gn_table_reader *rd;
  int st = gn_table_reader_open(&rd, path, NULL, e);
  if (st != GN_OK)
    return st;
  t->ncols = gn_table_reader_ncols(rd);
  t->names = calloc(t->ncols ? t->ncols : 1, sizeof *t->names);
  double *row = malloc((t->ncols ? t->ncols : 1) * sizeof *row);
  size_t cap = 0;
  if (!t->names || !row) {
    st = gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
    goto out;
  }
  for (size_t k = 0; k < t->ncols; k++) {
    t->names[k] = strdup(gn_table_reader_colname(rd, k));
    if (!t->names[k]) {
      st = gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
      goto out;
    }
  }
  while ((st = gn_table_reader_next(rd, row, e)) == GN_OK) {
    if (t->nrows == cap) {
      cap = cap ? 2 * cap : 16;
      double *nv = realloc(t->v, cap * t->ncols * sizeof *nv);
      if (!nv) {
        st = gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
        goto out;
      }
      t->v = nv;
    }
    memcpy(t->v + t->nrows * t->ncols, row, t->ncols * sizeof *row);
    t->nrows++;
  }
  if (st == GN_EOF)
    st = GN_OK;
out:
  free(row);
  gn_table_reader_close(&rd);
  if (st != GN_OK)
    table_free(t);
  return st;
}

static long
table_col(const table *t, const char *name)
{
  for (size_t k = 0; k < t->ncols; k++)
    if (strcmp(t->names[k], name) == 0)
      return (long)k;
  return -1;
}

/* The columns names[0..n) of t into c[]: GN_OK, or GN_EFORMAT naming the
 * first one missing. */
static int
table_cols(const table *t, const char *const *names, int n, long *c,
           const char *path, gn_errctx *e)
{
  for (int k = 0; k < n; k++)
    if ((c[k] = table_col(t, names[k])) < 0)
      return gn_error_set(e, GN_EFORMAT, path, 0, "no column '%s'", names[k]);
  return GN_OK;
}

/* Find the row(s) for w: exact row (i0 = i1) or, when interpolating, the
 * bracketing rows and the weight of i1.  Rows sorted by w ascending. */
static int
table_w(const table *t, long cw, double w, int interpolate, const char *path,
        size_t *i0, size_t *i1, double *theta, gn_errctx *e)
{
  if (cw < 0)
    return gn_error_set(e, GN_EFORMAT, path, 0, "no column 'w'");
  if (!isfinite(w))
    return gn_error_set(e, GN_EINVAL, path, 0,
                        "this parameter set needs a width w");
  for (size_t i = 0; i < t->nrows; i++)
    if (t->v[i * t->ncols + (size_t)cw] == w) {
      *i0 = *i1 = i;
      *theta = 0;
      return GN_OK;
    }
  if (interpolate)
    for (size_t i = 0; i + 1 < t->nrows; i++) {
      double wa = t->v[i * t->ncols + (size_t)cw];
      double wb = t->v[(i + 1) * t->ncols + (size_t)cw];
      if (wa < w && w < wb) {
        *i0 = i;
        *i1 = i + 1;
        *theta = (w - wa) / (wb - wa);
        return GN_OK;
      }
    }
  char list[256] = "";
  for (size_t i = 0; i < t->nrows; i++) {
    size_t len = strlen(list);
    snprintf(list + len, sizeof list - len, "%s%g", i ? " " : "",
             t->v[i * t->ncols + (size_t)cw]);
  }
  return gn_error_set(e, GN_EINVAL, path, 0,
                      interpolate ? "w = %g is outside the table's range (%s)"
                                  : "w = %g is not a row of the table (rows: "
                                    "%s); interpolation in w not asked for",
                      w, list);
}

static double
table_get(const table *t, size_t i0, size_t i1, double theta, long c)
{
  double a = t->v[i0 * t->ncols + (size_t)c];
  double b = t->v[i1 * t->ncols + (size_t)c];
  return i0 == i1 ? a : a + theta * (b - a);
}

static void
note_rows(char *note, size_t len, const char *path, const table *t, long cw,
          size_t i0, size_t i1, double w, const char *what)
{
  if (!note || !len)
    return;
  if (i0 == i1)
    snprintf(note, len, "%s (%s), row w = %g", what, path, w);
  else
    snprintf(note, len,
             "%s (%s), interpolated linearly in w = %g between rows w = %g "
             "and w = %g",
             what, path, w, t->v[i0 * t->ncols + (size_t)cw],
             t->v[i1 * t->ncols + (size_t)cw]);
}

int
gn_jam_state_load(const char *datadir, const char *spec, double w,
                  int interpolate, gn_jam_state *s, char *note, size_t notelen,
                  gn_errctx *e)
{
  char path[1024];
  table t;
  int st;
  gn_jam_state_init(s);
  if (note && notelen)
    note[0] = '\0';
  if (!spec)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "no parameter set named");
  if (strncasecmp(spec, "kumar2014:", 10) == 0) {
    gn_jam_mode m;
    if (gn_jam_mode_parse(spec + 10, &m) != GN_OK || m == GN_JAM_MODE_OL2012)
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "unknown parameter set '%s' (kumar2014:iso, "
                          "kumar2014:uni, kumar2014:dev)",
                          spec);
    char file[64];
    snprintf(file, sizeof file, "kumar2014-tableA1-%s.tsv",
             gn_jam_mode_name(m));
    if ((st = table_read(datadir, file, &t, path, sizeof path, e)) != GN_OK)
      return st;
    const char *cols[]
        = { "w", "nuc", "p0", "gamma_p", "C1", "phi_c", "phi_v" };
    long c[7];
    if ((st = table_cols(&t, cols, 7, c, path, e)) != GN_OK)
      goto done;
    size_t i0, i1;
    double th;
    if ((st = table_w(&t, c[0], w, interpolate, path, &i0, &i1, &th, e))
        != GN_OK)
      goto done;
    s->nuc = s->nuc_c = table_get(&t, i0, i1, th, c[1]);
    s->p0 = table_get(&t, i0, i1, th, c[2]);
    s->gamma_p = table_get(&t, i0, i1, th, c[3]);
    s->C1 = table_get(&t, i0, i1, th, c[4]);
    s->phi_c = table_get(&t, i0, i1, th, c[5]);
    s->phi_v = table_get(&t, i0, i1, th, c[6]);
    note_rows(note, notelen, path, &t, c[0], i0, i1, w, "kumar-2014 Table A1");
    goto done;
  }
  if (strncasecmp(spec, "imole2013:", 10) == 0) {
    static const char *const sets[] = { "iso_g", "iso", "uni", "d2", "d3" };
    int code = -1;
    for (int k = 0; k < 5; k++)
      if (strcasecmp(spec + 10, sets[k]) == 0)
        code = k + 1;
    if (code < 0)
      return gn_error_set(e, GN_EINVAL, NULL, 0,
                          "unknown parameter set '%s' (imole2013:iso_g, iso, "
                          "uni, d2, d3)",
                          spec);
    if ((st
         = table_read(datadir, "imole2013-state.tsv", &t, path, sizeof path, e))
        != GN_OK)
      return st;
    const char *cols[] = { "mode",  "C1", "alpha",   "nuc_C", "phi_c",
                           "phi_v", "p0", "gamma_p", "nuc_p" };
    long c[9];
    if ((st = table_cols(&t, cols, 9, c, path, e)) != GN_OK)
      goto done;
    size_t i;
    for (i = 0; i < t.nrows; i++)
      if (t.v[i * t.ncols + (size_t)c[0]] == code)
        break;
    if (i == t.nrows) {
      st = gn_error_set(e, GN_EFORMAT, path, 0, "no row with mode %d", code);
      goto done;
    }
    s->C1 = table_get(&t, i, i, 0, c[1]);
    s->alpha = table_get(&t, i, i, 0, c[2]);
    s->nuc_c = table_get(&t, i, i, 0, c[3]);
    s->phi_c = table_get(&t, i, i, 0, c[4]);
    s->phi_v = table_get(&t, i, i, 0, c[5]);
    s->p0 = table_get(&t, i, i, 0, c[6]);
    s->gamma_p = table_get(&t, i, i, 0, c[7]);
    s->nuc = table_get(&t, i, i, 0, c[8]);
    if (note && notelen)
      snprintf(note, notelen,
               "Imole et al. 2013 via luding-slides \"Table of Parameters\" "
               "(%s), row %s (mode %d); nuc from the p* fit, nuc_c from the "
               "C* fit",
               path, sets[code - 1], code);
    goto done;
  }
  return gn_error_set(e, GN_EINVAL, NULL, 0,
                      "unknown parameter set '%s' (kumar2014:iso|uni|dev, "
                      "imole2013:iso_g|iso|uni|d2|d3)",
                      spec);
done:
  table_free(&t);
  return st;
}

int
gn_jam_qset_load(const char *datadir, const char *spec, double w,
                 int interpolate, gn_jam_qset *q, char *note, size_t notelen,
                 gn_errctx *e)
{
  char path[1024];
  table t;
  int st;
  static const char *const cols[4][3]
      = { { "sdevmax_Qmax", "sdevmax_Qv", "sdevmax_alpha" },
          { "betas_Qmax", "betas_Qv", "betas_alpha" },
          { "fdevmax_Qmax", "fdevmax_Qv", "fdevmax_alpha" },
          { "betaf_Qmax", "betaf_Qv", "betaf_alpha" } };
  if (note && notelen)
    note[0] = '\0';
  q->nuc = NAN;
  if (!spec)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "no parameter set named");
  if (strcasecmp(spec, "kumar2014:eq19") == 0) {
    gn_result nr;
    if (gn_jam_nuc_mode_e(GN_JAM_MODE_DEV, w, &nr) != GN_OK)
      return gn_error_set(e, GN_EDOM, NULL, 0,
                          "kumar2014:eq19 needs a width w >= 1");
    q->nuc = nr.val;
    for (int k = 0; k < 4; k++)
      gn_jam_eq19_coef((gn_jam_qparam)k, q->nuc, &q->q[k]);
    if (note && notelen)
      snprintf(note, notelen,
               "kumar-2014 Eq. 19 with Table 3's constants, nuc = Eq. 11 DEV "
               "(Table 2) at w = %g = %.4f",
               w, q->nuc);
    return GN_OK;
  }
  int kumar = strcasecmp(spec, "kumar2014") == 0;
  if (!kumar && strcasecmp(spec, "imole2013") != 0)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "unknown parameter set '%s' (kumar2014, "
                        "kumar2014:eq19, imole2013)",
                        spec);
  if ((st = table_read(
           datadir, kumar ? "kumar2014-table3.tsv" : "imole2013-evolution.tsv",
           &t, path, sizeof path, e))
      != GN_OK)
    return st;
  long c[4][3];
  for (int k = 0; k < 4; k++)
    if ((st = table_cols(&t, cols[k], 3, c[k], path, e)) != GN_OK)
      goto done;
  size_t i0 = 0, i1 = 0;
  double th = 0;
  if (kumar) {
    long cw = table_col(&t, "w"), cn = table_col(&t, "nuc");
    if (cn < 0) {
      st = gn_error_set(e, GN_EFORMAT, path, 0, "no column 'nuc'");
      goto done;
    }
    if ((st = table_w(&t, cw, w, interpolate, path, &i0, &i1, &th, e)) != GN_OK)
      goto done;
    q->nuc = table_get(&t, i0, i1, th, cn);
    note_rows(note, notelen, path, &t, cw, i0, i1, w, "kumar-2014 Table 3");
  } else {
    if (t.nrows != 1) {
      st = gn_error_set(e, GN_EFORMAT, path, 0, "expected one row, got %zu",
                        t.nrows);
      goto done;
    }
    if (note && notelen)
      snprintf(note, notelen,
               "Imole et al. 2013 via luding-slides \"Calibration of model "
               "parameters\" (DEV2) (%s)",
               path);
  }
  for (int k = 0; k < 4; k++) {
    q->q[k].Qmax = table_get(&t, i0, i1, th, c[k][0]);
    q->q[k].Qv = table_get(&t, i0, i1, th, c[k][1]);
    q->q[k].alpha = table_get(&t, i0, i1, th, c[k][2]);
  }
done:
  table_free(&t);
  return st;
}
