/* granum-jam.c -- `granum jam`: jamming and state laws of kumar-2014 and the
 * luding slides, and the Wyart-Cates model of dense suspensions
 * (ramola-slides), as tables.  No physics here: lib/jam.c, lib/wc.c.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include <granum/gn_jam.h>
#include <granum/gn_poly.h>
#include <granum/gn_wc.h>

enum {
  Q_NUC,
  Q_STATE,
  Q_QLAWS,
  Q_EVOLUTION,
  Q_WC_FLOW,
  Q_WC_PHASE,
  Q_WC_DST,
  Q_WC_STRESS,
  Q_ETA_MU,
  Q_COUNT
};
static const char *const qnames[Q_COUNT]
    = { "nuc",      "state",  "qlaws",     "evolution", "wc-flow",
        "wc-phase", "wc-dst", "wc-stress", "eta-mu" };

typedef struct {
  int quantity;
  gn_jam_mode mode;
  double *w;
  size_t nw;
  double *nu;
  size_t nnu;
  double *eps;
  size_t neps;
  double *phi;
  size_t nphi;
  double *sigma;
  size_t nsigma;
  double *gdot;
  size_t ngdot;
  double *mu;
  size_t nmu;
  const char *params;
  const char *qparams;
  int interp;
  /* explicit values (NaN: not given) */
  double nuc, nuc0, nuc_inf, p0, gamma_p, C0, C1, alpha, phi_c, phi_v, g3;
  double sdev0, fdev0;
  int g3_mode; /* 0: number (or none), 1: exact integral, 2: Eq. 8 */
  double muc, K;
  gn_wc_params wc;
  cli_output out;
} opts;

enum {
  O_QUANTITY = CLI_OPT_FIRST_FREE,
  O_MODE,
  O_W,
  O_NU,
  O_PARAMS,
  O_INTERP,
  O_NUC,
  O_NUC0,
  O_NUCINF,
  O_P0,
  O_GAMMAP,
  O_C0,
  O_C1,
  O_ALPHA,
  O_PHIC,
  O_PHIV,
  O_G3,
  O_QPARAMS,
  O_EPSDEV,
  O_SDEV0,
  O_FDEV0,
  O_PHI,
  O_SIGMA,
  O_SIGMALOG,
  O_GDOT,
  O_PHI0,
  O_PHIM,
  O_SIGMASTAR,
  O_LAMBDA,
  O_MU,
  O_FFORM,
  O_MUC,
  O_K,
  O_MUVAL
};

static const struct option longopts[]
    = { { "quantity", required_argument, NULL, 'q' },
        { "mode", required_argument, NULL, 'm' },
        { "w", required_argument, NULL, O_W },
        { "nu", required_argument, NULL, O_NU },
        { "params", required_argument, NULL, 'p' },
        { "interp", no_argument, NULL, O_INTERP },
        { "nuc", required_argument, NULL, O_NUC },
        { "nuc0", required_argument, NULL, O_NUC0 },
        { "nuc-inf", required_argument, NULL, O_NUCINF },
        { "p0", required_argument, NULL, O_P0 },
        { "gamma-p", required_argument, NULL, O_GAMMAP },
        { "c0", required_argument, NULL, O_C0 },
        { "c1", required_argument, NULL, O_C1 },
        { "alpha", required_argument, NULL, O_ALPHA },
        { "phi-c", required_argument, NULL, O_PHIC },
        { "phi-v", required_argument, NULL, O_PHIV },
        { "g3", required_argument, NULL, O_G3 },
        { "qparams", required_argument, NULL, O_QPARAMS },
        { "eps-dev", required_argument, NULL, O_EPSDEV },
        { "sdev0", required_argument, NULL, O_SDEV0 },
        { "fdev0", required_argument, NULL, O_FDEV0 },
        { "phi", required_argument, NULL, O_PHI },
        { "sigma", required_argument, NULL, O_SIGMA },
        { "sigma-log", required_argument, NULL, O_SIGMALOG },
        { "gdot", required_argument, NULL, O_GDOT },
        { "phi0", required_argument, NULL, O_PHI0 },
        { "phim", required_argument, NULL, O_PHIM },
        { "sigma-star", required_argument, NULL, O_SIGMASTAR },
        { "lambda", required_argument, NULL, O_LAMBDA },
        { "stress-ratio", required_argument, NULL, O_MU },
        { "f-form", required_argument, NULL, O_FFORM },
        { "muc", required_argument, NULL, O_MUC },
        { "eta-scale", required_argument, NULL, O_K },
        { "mu", required_argument, NULL, O_MUVAL },
        CLI_OUTPUT_LONGOPTS,
        { NULL, 0, NULL, 0 } };

/* Which quantities each option applies to (bit Q_*); an option given with
 * another quantity is a usage error rather than silently ignored. */
#define QB(x) (1u << (x))
#define Q_KUMAR (QB(Q_STATE) | QB(Q_QLAWS) | QB(Q_EVOLUTION))
#define Q_WC (QB(Q_WC_FLOW) | QB(Q_WC_PHASE) | QB(Q_WC_DST) | QB(Q_WC_STRESS))
static unsigned
applies_to(int opt)
{
  switch (opt) {
  case 'm':
  case O_NUC0:
  case O_NUCINF:
    return QB(Q_NUC);
  case O_W:
    return QB(Q_NUC) | Q_KUMAR;
  case O_NU:
  case O_INTERP:
  case O_NUC:
    return Q_KUMAR;
  case 'p':
  case O_P0:
  case O_GAMMAP:
  case O_C0:
  case O_C1:
  case O_ALPHA:
  case O_PHIC:
  case O_PHIV:
  case O_G3:
    return QB(Q_STATE);
  case O_QPARAMS:
    return QB(Q_QLAWS) | QB(Q_EVOLUTION);
  case O_EPSDEV:
  case O_SDEV0:
  case O_FDEV0:
    return QB(Q_EVOLUTION);
  case O_PHI:
    return QB(Q_WC_FLOW) | QB(Q_WC_DST) | QB(Q_WC_STRESS);
  case O_GDOT:
    return QB(Q_WC_STRESS);
  case O_SIGMA:
  case O_SIGMALOG:
  case O_PHI0:
  case O_PHIM:
  case O_SIGMASTAR:
  case O_LAMBDA:
  case O_MU:
  case O_FFORM:
    return Q_WC;
  case O_MUC:
  case O_K:
  case O_MUVAL:
    return QB(Q_ETA_MU);
  default:
    return ~0u; /* -q, output options */
  }
}

/* index of opt in longopts (every option has a long form), or -1 */
static int
long_index(int opt)
{
  for (int k = 0; longopts[k].name; k++)
    if (longopts[k].val == opt)
      return k;
  return -1;
}

static void
mark_seen(unsigned char *seen, int opt)
{
  int k = long_index(opt);
  if (k >= 0)
    seen[k] = 1;
}

static int
was_seen(const unsigned char *seen, int opt)
{
  int k = long_index(opt);
  return k >= 0 && seen[k];
}

static void
opts_free(opts *o)
{
  free(o->w);
  free(o->nu);
  free(o->eps);
  free(o->phi);
  free(o->sigma);
  free(o->gdot);
  free(o->mu);
}

static void
help(void)
{
  printf(
      "Usage: granum jam [OPTIONS]\n"
      "granum jam: jamming and state laws (kumar-2014, luding slides) and the\n"
      "Wyart-Cates model of dense suspensions (ramola slides), as tables.\n"
      "\n"
      "  -q, --quantity Q       what to tabulate [nuc]:\n"
      "                         nuc        nuc(w), Eq. 11: w nuc\n"
      "                         state      Eqs. 10, 12, 13, B, F_v against nu\n"
      "                         qlaws      Eq. 18/19: s_dev^max beta_s "
      "F_dev^max beta_F\n"
      "                         evolution  Eqs. 16, 17 against eps_dev\n"
      "                         wc-flow    Wyart-Cates flow curves "
      "gdot(sigma)\n"
      "                         wc-phase   DST boundary and shear-jamming line "
      "phi(sigma)\n"
      "                         wc-dst     DST and shear-jamming stresses at "
      "each phi\n"
      "                         wc-stress  the stresses of a shear rate "
      "(S-curve roots)\n"
      "                         eta-mu     Eq. 2: eta = K mu/(mu - mu_c)^2\n"
      "  -m, --mode MODE        Table 2 parameters of Eq. 11: iso uni dev "
      "ol2012 [iso]\n"
      "      --w LIST           widths w = r_max/r_min: a,b,c or lo:hi:step\n"
      "                         [nuc: 1:5:0.5; else one value]\n"
      "      --nu LIST          volume fractions [0.64:0.82:0.01]\n"
      "  -p, --params NAME      state parameters: kumar2014:iso|uni|dev (Table "
      "A1,\n"
      "                         by --w) or imole2013:iso_g|iso|uni|d2|d3\n"
      "      --interp           interpolate Table A1/3 linearly in w between "
      "rows\n"
      "      --nuc X            jamming volume fraction (overrides the set)\n"
      "      --nuc0 X, --nuc-inf X  Eq. 11 parameters (override --mode)\n"
      "      --p0 X, --gamma-p X    Eq. 10 parameters (p0 > 0,\n"
      "                         |gamma_p| < 1/ln(1/nuc))\n"
      "      --c0 X, --c1 X, --alpha X  Eq. 12 parameters C0 >= 0,\n"
      "                         C1 in [0, 100], alpha in (0, 1]\n"
      "                         [C0 6, alpha 0.60]\n"
      "      --phi-c X, --phi-v X   Eq. 13 parameters\n"
      "      --g3 X|exact|eq8   polydispersity factor of F_v = g3 nu C: a "
      "number,\n"
      "                         or from --w for the uniform radius "
      "distribution\n"
      "                         (exact integral or Eq. 8, gn_poly) [none]\n"
      "      --qparams NAME     Eq. 18 coefficients: kumar2014 (Table 3 by "
      "--w),\n"
      "                         kumar2014:eq19, imole2013 [kumar2014:eq19]\n"
      "      --eps-dev LIST     deviatoric strains [0:0.5:0.01]\n"
      "      --sdev0 X, --fdev0 X   initial s_dev, F_dev of Eqs. 16, 17 [0]\n"
      "      --phi LIST         suspension packing fractions [0.57]\n"
      "      --sigma LIST       shear stresses (list or lo:hi:step)\n"
      "      --sigma-log LO:HI:N  N log-spaced stresses [1e-3:1e3:121 sigma*]\n"
      "      --gdot LIST        shear rates (wc-stress)\n"
      "      --phi0 X, --phim X     frictionless, frictional jamming [0.64, "
      "0.58]\n"
      "      --sigma-star X     onset stress of friction [1]\n"
      "      --lambda X         prefactor of Eq. 7 [1]\n"
      "      --stress-ratio X   mu = sigma/P of the suspension model [1]\n"
      "      --f-form F         expinv: f = exp(-sigma*/sigma); oneexp:\n"
      "                         f = 1 - exp(-sigma/sigma*) [expinv]\n"
      "      --mu LIST          stress anisotropies for eta-mu [0.3:1:0.05]\n"
      "      --muc X, --eta-scale X  Eq. 2 parameters mu_c, K [0.285, "
      "1]\n" CLI_OUTPUT_HELP "\n"
      "`man granum-jam` documents every column and equation.\n");
}

static int
set_default(double **v, size_t *n, double lo, double hi, double step)
{
  if (*v)
    return 0;
  char buf[128];
  snprintf(buf, sizeof buf, "%.17g:%.17g:%.17g", lo, hi, step);
  return cli_parse_doubles(buf, v, n);
}

static void
log_grid(cli_ctx *c, const char *arg, double **v, size_t *n)
{
  double lo, hi, cnt;
  char *copy = strdup(arg), *a = copy, *b = NULL, *d = NULL;
  if (copy && (b = strchr(a, ':')) && (*b++ = '\0', (d = strchr(b, ':'))))
    *d++ = '\0';
  if (!copy || !b || !d || cli_parse_double(a, &lo) || cli_parse_double(b, &hi)
      || cli_parse_double(d, &cnt) || !(lo > 0) || !(hi > lo) || !isfinite(hi)
      || cnt < 2 || cnt > 1e6 || cnt != floor(cnt)) {
    cli_usage(c, "--sigma-log: '%s' is not LO:HI:N with 0 < LO < HI, N >= 2",
              arg);
    free(copy);
    return;
  }
  free(copy);
  free(*v);
  *n = (size_t)cnt;
  *v = malloc(*n * sizeof **v);
  if (!*v) {
    *n = 0;
    cli_usage(c, "out of memory");
    return;
  }
  for (size_t k = 0; k < *n; k++)
    (*v)[k] = lo * pow(hi / lo, (double)k / (double)(*n - 1));
}

static double
res_or_nan(int st, const gn_result *r)
{
  return st == GN_OK ? r->val : NAN;
}

/* ---- the tables ---------------------------------------------------------- */

static int
do_nuc(const opts *o, gn_table_writer *w)
{
  double a, b;
  gn_jam_table2(o->mode, &a, &b);
  if (!isnan(o->nuc0))
    a = o->nuc0;
  if (!isnan(o->nuc_inf))
    b = o->nuc_inf;
  gn_table_comment(w, "quantity: nuc(w), kumar-2014 Eq. 11: nuc = nuc_inf - "
                      "(nuc_inf - nuc0) (3 w^-2 - 2 w^-3)");
  gn_table_comment(
      w, "parameters: nuc0 = %s, nuc_inf = %s (%s)", cli_num(a).s, cli_num(b).s,
      (isnan(o->nuc0) && isnan(o->nuc_inf)) ? "kumar-2014 Table 2" : "given");
  gn_table_comment(w, "mode: %s", gn_jam_mode_name(o->mode));
  gn_table_comment(w, "units: w=1 nuc=1");
  const char *cols[] = { "w", "nuc" };
  gn_table_columns(w, 2, cols);
  int bad = 0;
  for (size_t k = 0; k < o->nw; k++) {
    gn_result r;
    int st = gn_jam_nuc_e(o->w[k], a, b, &r);
    bad |= st != GN_OK;
    double row[2] = { o->w[k], res_or_nan(st, &r) };
    gn_table_row(w, 2, row);
  }
  return bad ? GN_EDOM : GN_OK;
}

static int
load_state(cli_ctx *c, const opts *o, gn_jam_state *s, char *note, size_t len)
{
  gn_jam_state_init(s);
  note[0] = '\0';
  if (o->params) {
    gn_errctx e;
    gn_errctx_clear(&e);
    double w = o->nw ? o->w[0] : NAN;
    int st = gn_jam_state_load(NULL, o->params, w, o->interp, s, note, len, &e);
    if (st != GN_OK) {
      cli_input_error(c, &e);
      return st;
    }
  }
#define OVR(field, val)                                                        \
  if (!isnan(val))                                                             \
  s->field = val
  OVR(nuc, o->nuc);
  OVR(nuc_c, o->nuc);
  OVR(p0, o->p0);
  OVR(gamma_p, o->gamma_p);
  OVR(C0, o->C0);
  OVR(C1, o->C1);
  OVR(alpha, o->alpha);
  OVR(phi_c, o->phi_c);
  OVR(phi_v, o->phi_v);
  OVR(g3, o->g3);
#undef OVR
  if ((!isnan(o->gamma_p) || !isnan(o->nuc))
      && cli_check_gamma_p(c, s->gamma_p, s->nuc,
                           !isnan(o->gamma_p) ? "--gamma-p" : "--nuc")
             != 0)
    return GN_EINVAL;
  if (o->g3_mode) {
    gn_poly_dist d;
    gn_result g;
    double w = o->nw ? o->w[0] : NAN;
    int st = gn_poly_uniform(&d, 1.0, w);
    if (st == GN_OK)
      st = o->g3_mode == 1
               ? gn_poly_g3_e(&d, 1e-12, &g)
               : gn_poly_g3_eq8_e(&d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, &g);
    if (st != GN_OK) {
      cli_error(c, "--g3 %s: needs --w >= 1 (%s)",
                o->g3_mode == 1 ? "exact" : "eq8", gn_strerror(st));
      return GN_EINVAL;
    }
    s->g3 = g.val;
    size_t len0 = strlen(note);
    snprintf(note + len0, len - len0,
             "%sg3 = %.10g from the uniform radius distribution of width "
             "w = %g (%s)",
             len0 ? "; " : "", g.val, w,
             o->g3_mode == 1 ? "exact integral of the luding slides"
                             : "kumar-2014 Eq. 8, B2 = 1.077, C2 = 0.2629");
  }
  return GN_OK;
}

static int
do_state(const opts *o, const gn_jam_state *sp, const char *note,
         gn_table_writer *w)
{
  gn_jam_state s = *sp;
  gn_table_comment(w, "quantity: state laws against nu: kumar-2014 Eqs. 10, "
                      "12, 13; B and F_v from the luding slides");
  if (note[0])
    gn_table_comment(w, "parameters from: %s", note);
  else
    gn_table_comment(w, "parameters from: the command line");
  gn_table_comment(w,
                   "parameters: nuc = %s nuc_c = %s p0 = %s gamma_p = %s "
                   "C0 = %s C1 = %s alpha = %s phi_c = %s phi_v = %s g3 = %s",
                   cli_num(s.nuc).s, cli_num(s.nuc_c).s, cli_num(s.p0).s,
                   cli_num(s.gamma_p).s, cli_num(s.C0).s, cli_num(s.C1).s,
                   cli_num(s.alpha).s, cli_num(s.phi_c).s, cli_num(s.phi_v).s,
                   cli_num(s.g3).s);
  gn_table_comment(w, "eps_v = -ln(nu/nuc) (full volumetric strain, "
                      "compression negative); nan: outside a law's domain "
                      "(nu < nuc) or a parameter not given");
  gn_table_comment(w, "units: all dimensionless (p, pstar, B in units of "
                      "k/(2<r>), Eq. 9)");
  const char *cols[]
      = { "nu", "eps_v", "cstar", "phi_r", "C", "pstar", "p", "B", "Fv" };
  gn_table_columns(w, 9, cols);
  for (size_t k = 0; k < o->nnu; k++) {
    double nu = o->nu[k];
    gn_result r, ev, cc;
    double row[9];
    row[0] = nu;
    int sev = gn_jam_strain_e(nu, s.nuc, &ev);
    row[1] = res_or_nan(sev, &ev);
    row[2] = res_or_nan(gn_jam_cstar_e(&s, nu, &r), &r);
    row[3] = res_or_nan(gn_jam_rattlers_e(&s, nu, &r), &r);
    int sc = gn_jam_coord_e(&s, nu, &cc);
    row[4] = res_or_nan(sc, &cc);
    row[5]
        = sev == GN_OK ? res_or_nan(gn_jam_pstar_e(&s, -ev.val, &r), &r) : NAN;
    row[6] = res_or_nan(gn_jam_pressure_law_e(&s, nu, &r), &r);
    row[7] = res_or_nan(gn_jam_bulk_law_e(&s, nu, &r), &r);
    row[8] = sc == GN_OK ? res_or_nan(gn_jam_fabric_e(s.g3, nu, cc.val, &r), &r)
                         : NAN;
    gn_table_row(w, 9, row);
  }
  return GN_OK;
}

static int
load_qset(cli_ctx *c, const opts *o, gn_jam_qset *q, char *note, size_t len)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  const char *spec = o->qparams ? o->qparams : "kumar2014:eq19";
  double w = o->nw ? o->w[0] : NAN;
  int st = gn_jam_qset_load(NULL, spec, w, o->interp, q, note, len, &e);
  if (st != GN_OK) {
    cli_input_error(c, &e);
    return st;
  }
  if (!isnan(o->nuc))
    q->nuc = o->nuc;
  if (isnan(q->nuc)) {
    cli_error(c, "%s: no jamming fraction: give --nuc", spec);
    return GN_EINVAL;
  }
  return GN_OK;
}

static int
do_qlaws(const opts *o, const gn_jam_qset *qp, const char *note,
         gn_table_writer *w)
{
  gn_jam_qset q = *qp;
  gn_table_comment(w, "quantity: parameter laws, kumar-2014 Eq. 18: Q = "
                      "Q_max + Q_v exp(-alpha (nu/nuc - 1))");
  gn_table_comment(w, "parameters from: %s", note);
  gn_table_comment(w, "nuc = %s", cli_num(q.nuc).s);
  for (int k = 0; k < 4; k++)
    gn_table_comment(w, "%s: Q_max = %s Q_v = %s alpha = %s",
                     gn_jam_qparam_name((gn_jam_qparam)k),
                     cli_num(q.q[k].Qmax).s, cli_num(q.q[k].Qv).s,
                     cli_num(q.q[k].alpha).s);
  gn_table_comment(w, "nan: nu < nuc (outside Eq. 18's domain)");
  gn_table_comment(w, "units: all dimensionless");
  const char *cols[] = { "nu", "sdevmax", "betas", "fdevmax", "betaf" };
  gn_table_columns(w, 5, cols);
  for (size_t i = 0; i < o->nnu; i++) {
    double row[5] = { o->nu[i] };
    for (int k = 0; k < 4; k++) {
      gn_result r;
      row[k + 1] = res_or_nan(gn_jam_qlaw_e(&q.q[k], o->nu[i], q.nuc, &r), &r);
    }
    gn_table_row(w, 5, row);
  }
  return GN_OK;
}

static int
do_evolution(const opts *o, const gn_jam_qset *qp, const char *note,
             const gn_result *r, gn_table_writer *w)
{
  gn_jam_qset q = *qp;
  double nu = o->nu[0];
  gn_table_comment(w, "quantity: evolution laws, kumar-2014 Eqs. 16, 17: "
                      "Q = Q_max - (Q_max - Q_0) exp(-beta eps_dev)");
  gn_table_comment(w, "parameters from: %s", note);
  gn_table_comment(w,
                   "at nu = %.17g, nuc = %.17g (Eq. 18): s_dev^max = %.17g "
                   "beta_s = %.17g F_dev^max = %.17g beta_F = %.17g; "
                   "s_dev^0 = %.17g F_dev^0 = %.17g",
                   nu, q.nuc, r[0].val, r[1].val, r[2].val, r[3].val, o->sdev0,
                   o->fdev0);
  gn_table_comment(w, "units: all dimensionless");
  const char *cols[] = { "eps_dev", "sdev", "fdev" };
  gn_table_columns(w, 3, cols);
  int bad = 0;
  for (size_t i = 0; i < o->neps; i++) {
    gn_result a, b;
    int s1 = gn_jam_evolution_e(r[0].val, o->sdev0, r[1].val, o->eps[i], &a);
    int s2 = gn_jam_evolution_e(r[2].val, o->fdev0, r[3].val, o->eps[i], &b);
    bad |= s1 != GN_OK || s2 != GN_OK;
    double row[3] = { o->eps[i], res_or_nan(s1, &a), res_or_nan(s2, &b) };
    gn_table_row(w, 3, row);
  }
  return bad ? GN_EDOM : GN_OK;
}

static void
wc_comments(const opts *o, gn_table_writer *w)
{
  const gn_wc_params *p = &o->wc;
  gn_table_comment(w,
                   "Wyart-Cates model (ramola-slides Eqs. 7, 8): f = %s, "
                   "phi_J = phim f + phi0 (1 - f), P = lambda gdot "
                   "(phi_J - phi)^-2, sigma = mu P",
                   p->fform == GN_WC_FFORM_EXP_INV ? "exp(-sigma*/sigma)"
                                                   : "1 - exp(-sigma/sigma*)");
  gn_table_comment(w,
                   "parameters: phi0 = %s phim = %s sigma* = %s lambda = %s "
                   "mu = %s",
                   cli_num(p->phi0).s, cli_num(p->phim).s,
                   cli_num(p->sigma_star).s, cli_num(p->lambda).s,
                   cli_num(p->mu).s);
  gn_table_comment(w, "units: sigma, P in the unit of sigma*; gdot in "
                      "sigma*/lambda; eta in lambda");
}

static int
do_wc_flow(const opts *o, gn_table_writer *w)
{
  wc_comments(o, w);
  gn_table_comment(w, "quantity: flow curves gdot(sigma) = sigma (phi_J - "
                      "phi)^2/(mu lambda); nan: shear jammed (phi >= phi_J)");
  const char *cols[]
      = { "phi", "sigma", "f", "phi_J", "P", "gdot", "eta", "dgdot_dsigma" };
  gn_table_columns(w, 8, cols);
  for (size_t i = 0; i < o->nphi; i++) {
    if (o->nphi > 1)
      gn_table_block(w, "phi = %.17g", o->phi[i]);
    for (size_t k = 0; k < o->nsigma; k++) {
      double s = o->sigma[k], f = NAN, pj = NAN, gd = NAN, dg = NAN, eta = NAN;
      gn_wc_fraction(&o->wc, s, &f, NULL);
      gn_wc_phij(&o->wc, s, &pj);
      if (gn_wc_rate(&o->wc, o->phi[i], s, &gd, &dg) == GN_OK)
        gn_wc_viscosity(&o->wc, o->phi[i], s, &eta);
      else
        gd = dg = NAN;
      double row[8] = { o->phi[i], s, f, pj, s / o->wc.mu, gd, eta, dg };
      gn_table_row(w, 8, row);
    }
  }
  return GN_OK;
}

static int
do_wc_phase(const opts *o, gn_table_writer *w)
{
  wc_comments(o, w);
  gn_table_comment(w, "quantity: phase diagram: DST boundary phi_dst(sigma) "
                      "= phi_J + 2 sigma phi_J' (Eq. 3) and shear-jamming "
                      "line phi_sj(sigma) = phi_J(f(sigma))");
  const char *cols[] = { "sigma", "f", "phi_sj", "phi_dst" };
  gn_table_columns(w, 4, cols);
  for (size_t k = 0; k < o->nsigma; k++) {
    double s = o->sigma[k], f = NAN, pj = NAN, pd = NAN;
    gn_wc_fraction(&o->wc, s, &f, NULL);
    gn_wc_phij(&o->wc, s, &pj);
    gn_wc_dst_phi(&o->wc, s, &pd);
    double row[4] = { s, f, pj, pd };
    gn_table_row(w, 4, row);
  }
  return GN_OK;
}

static int
do_wc_dst(cli_ctx *c, const opts *o, gn_table_writer *w)
{
  wc_comments(o, w);
  double slo = o->sigma[0], shi = o->sigma[o->nsigma - 1];
  gn_table_comment(w,
                   "quantity: stresses of the DST boundary (Eq. 3, d gdot/"
                   "d sigma = 0) and of shear jamming (phi = phi_J), by "
                   "GSL Brent root finding in ln sigma, bracketed by a "
                   "400-point scan of [%.6g, %.6g]",
                   slo, shi);
  gn_table_comment(w, "n_dst: number of DST stresses (0, 1 or 2); nan: none");
  const char *cols[] = { "phi",       "n_dst",     "sigma_dst1", "sigma_dst2",
                         "gdot_dst1", "gdot_dst2", "sigma_sj" };
  gn_table_columns(w, 7, cols);
  for (size_t i = 0; i < o->nphi; i++) {
    double roots[2] = { NAN, NAN }, g[2] = { NAN, NAN }, sj = NAN;
    size_t n = 0;
    int st = gn_wc_dst_stresses(&o->wc, o->phi[i], slo, shi, 400, roots, 2, &n);
    if (st != GN_OK && st != GN_EDOM) {
      cli_error(c, "wc-dst: phi = %g: %s", o->phi[i], gn_strerror(st));
      return st;
    }
    for (size_t k = 0; k < n; k++)
      gn_wc_rate(&o->wc, o->phi[i], roots[k], &g[k], NULL);
    if (gn_wc_jamming_stress(&o->wc, o->phi[i], &sj) != GN_OK)
      sj = NAN;
    double row[7]
        = { o->phi[i], (double)n, roots[0], roots[1], g[0], g[1], sj };
    gn_table_row(w, 7, row);
  }
  return GN_OK;
}

static int
do_wc_stress(cli_ctx *c, const opts *o, gn_table_writer *w)
{
  wc_comments(o, w);
  double slo = o->sigma[0], shi = o->sigma[o->nsigma - 1];
  gn_table_comment(w,
                   "quantity: the stresses sigma on the flow curve with "
                   "gdot(sigma) = gdot (up to 3 on an S-shaped curve), "
                   "GSL Brent in ln sigma within [%.6g, %.6g]",
                   slo, shi);
  const char *cols[] = { "phi", "gdot", "n", "sigma1", "sigma2", "sigma3" };
  gn_table_columns(w, 6, cols);
  for (size_t i = 0; i < o->nphi; i++)
    for (size_t k = 0; k < o->ngdot; k++) {
      double r[3] = { NAN, NAN, NAN };
      size_t n = 0;
      int st = gn_wc_stress_roots(&o->wc, o->phi[i], o->gdot[k], slo, shi, 400,
                                  r, 3, &n);
      if (st != GN_OK && st != GN_EDOM) {
        cli_error(c, "wc-stress: phi = %g gdot = %g: %s", o->phi[i], o->gdot[k],
                  gn_strerror(st));
        return st;
      }
      double row[6] = { o->phi[i], o->gdot[k], (double)n, r[0], r[1], r[2] };
      gn_table_row(w, 6, row);
    }
  return GN_OK;
}

static int
do_eta_mu(const opts *o, gn_table_writer *w)
{
  gn_table_comment(w,
                   "quantity: eta = K mu/(mu - mu_c)^2 (ramola-slides Eq. "
                   "2); K = %.17g mu_c = %.17g; nan: mu <= mu_c",
                   o->K, o->muc);
  gn_table_comment(w, "units: eta in the unit of K (eta_0 in the slides)");
  const char *cols[] = { "mu", "eta" };
  gn_table_columns(w, 2, cols);
  for (size_t k = 0; k < o->nmu; k++) {
    gn_result r;
    double row[2]
        = { o->mu[k],
            res_or_nan(gn_wc_eta_mu_e(o->K, o->mu[k], o->muc, &r), &r) };
    gn_table_row(w, 2, row);
  }
  return GN_OK;
}

int
main_jam(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "jam", argc, argv);
  opts o;
  memset(&o, 0, sizeof o);
  o.quantity = Q_NUC;
  o.mode = GN_JAM_MODE_ISO;
  o.nuc = o.nuc0 = o.nuc_inf = o.p0 = o.gamma_p = o.C0 = o.C1 = o.alpha
      = o.phi_c = o.phi_v = o.g3 = NAN;
  o.sdev0 = o.fdev0 = 0;
  o.muc = 0.285;
  o.K = 1;
  gn_wc_params_init(&o.wc);
  cli_output_init(&o.out);
  int opt;
  unsigned char seen[sizeof longopts / sizeof longopts[0]] = { 0 };
  optind = 1;
  while ((opt = cli_getopt(&c, argc, argv, ":q:m:p:o:hV", longopts)) != -1) {
    if (cli_output_option(&c, &o.out, opt, optarg))
      continue;
    switch (opt) {
    case 'h':
      help();
      opts_free(&o);
      return CLI_EXIT_OK;
    case 'V':
      opts_free(&o);
      return cli_version(&c);
    case 'q': {
      int k;
      for (k = 0; k < Q_COUNT; k++)
        if (strcmp(optarg, qnames[k]) == 0)
          break;
      if (k == Q_COUNT)
        cli_usage(&c,
                  "--quantity: '%s' is not one of nuc state qlaws "
                  "evolution wc-flow wc-phase wc-dst wc-stress eta-mu",
                  optarg);
      else
        o.quantity = k;
      break;
    }
    case 'm':
      if (gn_jam_mode_parse(optarg, &o.mode) != GN_OK)
        CLI_USAGE_ENUM(&c, "--mode", optarg, "", gn_jam_mode_name);
      break;
    case O_W:
      cli_option_doubles(&c, "w", optarg, CLI_WIDTH, &o.w, &o.nw);
      break;
    case O_NU:
      cli_option_doubles(&c, "nu", optarg, CLI_FRACTION, &o.nu, &o.nnu);
      break;
    case 'p':
      o.params = optarg;
      break;
    case O_INTERP:
      o.interp = 1;
      break;
    case O_NUC:
      cli_option_double(&c, "nuc", optarg, CLI_FRACTION, &o.nuc);
      break;
    case O_NUC0:
      cli_option_double(&c, "nuc0", optarg, CLI_FRACTION, &o.nuc0);
      break;
    case O_NUCINF:
      cli_option_double(&c, "nuc-inf", optarg, CLI_FRACTION, &o.nuc_inf);
      break;
    case O_P0:
      cli_option_double(&c, "p0", optarg, CLI_POSITIVE, &o.p0);
      break;
    case O_GAMMAP:
      cli_option_double(&c, "gamma-p", optarg, CLI_REAL, &o.gamma_p);
      break;
    case O_C0:
      cli_option_double(&c, "c0", optarg, CLI_NONNEG, &o.C0);
      break;
    case O_C1:
      cli_option_double(&c, "c1", optarg, CLI_C1, &o.C1);
      break;
    case O_ALPHA:
      cli_option_double(&c, "alpha", optarg, CLI_EXPONENT, &o.alpha);
      break;
    case O_PHIC:
      cli_option_double(&c, "phi-c", optarg, CLI_UNIT, &o.phi_c);
      break;
    case O_PHIV:
      cli_option_double(&c, "phi-v", optarg, CLI_REAL, &o.phi_v);
      break;
    case O_G3:
      if (strcmp(optarg, "exact") == 0)
        o.g3_mode = 1;
      else if (strcmp(optarg, "eq8") == 0)
        o.g3_mode = 2;
      else if (cli_option_double(&c, "g3", optarg, CLI_REAL, &o.g3) == 0
               && !(o.g3 >= 1))
        cli_usage(&c, "--g3: %s is not >= 1 (g3 = 1 is monodisperse)", optarg);
      break;
    case O_QPARAMS:
      o.qparams = optarg;
      break;
    case O_EPSDEV:
      cli_option_doubles(&c, "eps-dev", optarg, CLI_NONNEG, &o.eps, &o.neps);
      break;
    case O_SDEV0:
      cli_option_double(&c, "sdev0", optarg, CLI_REAL, &o.sdev0);
      break;
    case O_FDEV0:
      cli_option_double(&c, "fdev0", optarg, CLI_REAL, &o.fdev0);
      break;
    case O_PHI:
      cli_option_doubles(&c, "phi", optarg, CLI_FRACTION, &o.phi, &o.nphi);
      break;
    case O_SIGMA:
      cli_option_doubles(&c, "sigma", optarg, CLI_POSITIVE, &o.sigma,
                         &o.nsigma);
      break;
    case O_SIGMALOG:
      log_grid(&c, optarg, &o.sigma, &o.nsigma);
      break;
    case O_GDOT:
      cli_option_doubles(&c, "gdot", optarg, CLI_POSITIVE, &o.gdot, &o.ngdot);
      break;
    case O_PHI0:
      cli_option_double(&c, "phi0", optarg, CLI_FRACTION, &o.wc.phi0);
      break;
    case O_PHIM:
      cli_option_double(&c, "phim", optarg, CLI_FRACTION, &o.wc.phim);
      break;
    case O_SIGMASTAR:
      cli_option_double(&c, "sigma-star", optarg, CLI_POSITIVE,
                        &o.wc.sigma_star);
      break;
    case O_LAMBDA:
      cli_option_double(&c, "lambda", optarg, CLI_POSITIVE, &o.wc.lambda);
      break;
    case O_MU:
      cli_option_double(&c, "stress-ratio", optarg, CLI_POSITIVE, &o.wc.mu);
      break;
    case O_FFORM:
      if (gn_wc_fform_parse(optarg, &o.wc.fform) != GN_OK)
        CLI_USAGE_ENUM(&c, "--f-form", optarg, "", gn_wc_fform_name);
      break;
    case O_MUC:
      cli_option_double(&c, "muc", optarg, CLI_NONNEG, &o.muc);
      break;
    case O_K:
      cli_option_double(&c, "eta-scale", optarg, CLI_POSITIVE, &o.K);
      break;
    case O_MUVAL:
      cli_option_doubles(&c, "mu", optarg, CLI_NONNEG, &o.mu, &o.nmu);
      break;
    }
    mark_seen(seen, opt);
  }
  if (optind < argc)
    cli_usage(&c, "unexpected argument '%s'", argv[optind]);
  /* consistency of the options with the quantity */
  int q = o.quantity;
  if (q == Q_STATE || q == Q_QLAWS || q == Q_EVOLUTION) {
    if (o.nw > 1)
      cli_usage(&c, "--w: %s takes one width, not a list", qnames[q]);
  }
  if (q == Q_EVOLUTION && o.nnu > 1)
    cli_usage(&c, "--nu: evolution takes one volume fraction");
  if (q == Q_EVOLUTION && o.nnu == 0)
    cli_usage(&c, "evolution needs --nu (the volume fraction of Eq. 18)");
  if (q >= Q_WC_FLOW && q <= Q_WC_STRESS && gn_wc_params_check(&o.wc) != GN_OK)
    cli_usage(&c, "suspension parameters: need 0 < --phim < --phi0 and "
                  "--sigma-star, --lambda, --stress-ratio > 0");
  if (q == Q_WC_STRESS && o.ngdot == 0)
    cli_usage(&c, "wc-stress needs --gdot");
  for (int k = 0; longopts[k].name; k++)
    if (seen[k] && !(applies_to(longopts[k].val) & QB(q)))
      cli_usage(&c, "--%s does not apply to --quantity %s", longopts[k].name,
                qnames[q]);
  /* options that apply to the quantity but not to the parameter set */
  int kumar_state = o.params && strncasecmp(o.params, "kumar2014:", 10) == 0;
  int kumar_q = !o.qparams || strncasecmp(o.qparams, "kumar2014", 9) == 0;
  int table_q = o.qparams && strcasecmp(o.qparams, "kumar2014") == 0;
  if (q == Q_STATE && o.nw && !kumar_state && !o.g3_mode)
    cli_usage(&c, "--w: state uses it only with --params kumar2014:MODE or "
                  "--g3 exact|eq8");
  if (q == Q_STATE && o.interp && !kumar_state)
    cli_usage(&c, "--interp: state interpolates Table A1 only (--params "
                  "kumar2014:MODE)");
  if ((q == Q_QLAWS || q == Q_EVOLUTION) && o.nw && !kumar_q)
    cli_usage(&c, "--w: --qparams %s does not depend on w", o.qparams);
  if ((q == Q_QLAWS || q == Q_EVOLUTION) && o.interp && !table_q)
    cli_usage(&c, "--interp: only --qparams kumar2014 (Table 3) is a table "
                  "in w");
  if (was_seen(seen, O_SIGMA) && was_seen(seen, O_SIGMALOG))
    cli_usage(&c, "--sigma and --sigma-log both give the stresses: use one");
  if (o.sigma && (q == Q_WC_DST || q == Q_WC_STRESS)) {
    int up = 1;
    for (size_t k = 1; k < o.nsigma; k++)
      up &= o.sigma[k] > o.sigma[k - 1];
    if (!up)
      cli_usage(&c, "--sigma: the scan range must increase");
    if (o.nsigma < 2)
      cli_usage(&c, "--sigma: the scan range needs two positive stresses");
  }
  if (c.nerrors) {
    opts_free(&o);
    return cli_usage_exit(&c);
  }
  int fail = 0;
  if (q == Q_NUC)
    fail |= set_default(&o.w, &o.nw, 1, 5, 0.5);
  fail |= set_default(&o.nu, &o.nnu, 0.64, 0.82, 0.01);
  fail |= set_default(&o.eps, &o.neps, 0, 0.5, 0.01);
  fail |= set_default(&o.phi, &o.nphi, 0.57, 0.57, 1);
  fail |= set_default(&o.mu, &o.nmu, 0.3, 1.0, 0.05);
  if (!o.sigma) {
    char buf[128];
    snprintf(buf, sizeof buf, "%.17g:%.17g:121", 1e-3 * o.wc.sigma_star,
             1e3 * o.wc.sigma_star);
    log_grid(&c, buf, &o.sigma, &o.nsigma);
  }
  int status = CLI_EXIT_OK;
  gn_table_writer *w = NULL;
  if (fail || c.nerrors) {
    cli_error(&c, "out of memory");
    status = CLI_EXIT_INPUT;
    goto out;
  }
  /* parameter sets are loaded before any output, so that a bad set name
   * or width leaves no table behind */
  gn_jam_state state;
  gn_jam_qset qset;
  gn_result qr[4];
  char note[1024] = "";
  if (q == Q_STATE) {
    int st = load_state(&c, &o, &state, note, sizeof note);
    if (st == GN_OK && isnan(state.nuc)) {
      cli_error(&c, "state: no jamming fraction: give --params or --nuc");
      st = GN_EINVAL;
    }
    if (st != GN_OK) {
      status = cli_exit_status(st);
      if (st == GN_EINVAL)
        cli_usage_exit(&c);
      goto out;
    }
  }
  if (q == Q_QLAWS || q == Q_EVOLUTION) {
    int st = load_qset(&c, &o, &qset, note, sizeof note);
    for (int k = 0; st == GN_OK && q == Q_EVOLUTION && k < 4; k++)
      if (gn_jam_qlaw_e(&qset.q[k], o.nu[0], qset.nuc, &qr[k]) != GN_OK) {
        cli_error(&c,
                  "evolution: --nu %g is outside Eq. 18's domain (nu >= "
                  "nuc = %g)",
                  o.nu[0], qset.nuc);
        st = GN_EDOM;
      }
    if (st != GN_OK) {
      status = cli_exit_status(st);
      if (st == GN_EINVAL)
        cli_usage_exit(&c);
      goto out;
    }
  }
  w = cli_table_open(&c, &o.out);
  if (!w) {
    status = CLI_EXIT_INPUT;
    goto out;
  }
  int st = GN_OK;
  switch (q) {
  case Q_NUC:
    st = do_nuc(&o, w);
    break;
  case Q_STATE:
    st = do_state(&o, &state, note, w);
    break;
  case Q_QLAWS:
    st = do_qlaws(&o, &qset, note, w);
    break;
  case Q_EVOLUTION:
    st = do_evolution(&o, &qset, note, qr, w);
    break;
  case Q_WC_FLOW:
    st = do_wc_flow(&o, w);
    break;
  case Q_WC_PHASE:
    st = do_wc_phase(&o, w);
    break;
  case Q_WC_DST:
    st = do_wc_dst(&c, &o, w);
    break;
  case Q_WC_STRESS:
    st = do_wc_stress(&c, &o, w);
    break;
  case Q_ETA_MU:
    st = do_eta_mu(&o, w);
    break;
  default:
    break;
  }
  if (st == GN_EDOM && (q == Q_NUC || q == Q_EVOLUTION)) {
    /* the options are checked at parsing (w >= 1, eps_dev >= 0): what is
     * left is a parameter set outside a law's domain (e.g. beta < 0) */
    cli_error(&c, "a law is outside its domain with these parameters; "
                  "those rows are nan");
    status = CLI_EXIT_NUMERIC;
  } else if (st != GN_OK) {
    status = cli_exit_status(st);
    if (status == CLI_EXIT_USAGE)
      status = CLI_EXIT_INPUT;
  }
  status = cli_table_close(&c, &w, status);
out:
  opts_free(&o);
  return status;
}
