/* granum-model.c -- `granum model`: the anisotropy constitutive model of
 * kumar-2014 Eq. 15 (or its reduced form, Eqs. 16, 17) along a strain path,
 * as a table; with --compare, beside a DEM run's `granum state` table.
 * No physics here: lib/model (gn_model), lib/jam.c (the laws). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "cli.h"
#include <granum/gn_jam.h>
#include <granum/gn_model.h>

/* ---- the parameters, with where each value came from ------------------- */
enum {
  P_NUC,
  P_P0,
  P_GAMMAP,
  P_C0,
  P_C1,
  P_ALPHA,
  P_PHIC,
  P_PHIV,
  P_ALPHA0,
  P_BULK,
  P_GOCT,
  P_SDEVMAX,
  P_BETAS,
  P_FDEVMAX,
  P_BETAF,
  P_BETAA,
  P_AMAX,
  P_Q0, /* 12 Eq. 18 coefficients: sdevmax_Qmax ... betaf_alpha */
  P_COUNT = P_Q0 + 12
};
static const char *const pnames[P_Q0]
    = { "nuc",   "p0",      "gamma_p", "C0",    "C1",   "alpha",
        "phi_c", "phi_v",   "alpha0",  "bulk",  "goct", "sdevmax",
        "betas", "fdevmax", "betaf",   "betaA", "amax" };
static const char *const qpar[4] = { "sdevmax", "betas", "fdevmax", "betaf" };
static const char *const qcoef[3] = { "Qmax", "Qv", "alpha" };

static void
param_name(int k, char *buf, size_t len)
{
  if (k < P_Q0)
    snprintf(buf, len, "%s", pnames[k]);
  else
    snprintf(buf, len, "%s_%s", qpar[(k - P_Q0) / 3], qcoef[(k - P_Q0) % 3]);
}

/* The values parameter k may take, from an option or a --params FILE:
 * nuc a volume fraction, C1 and alpha Eq. 12's bounds, gamma_p and alpha0
 * any finite number (gamma_p's bound: cli_check_gamma_p), the Eq. 18
 * coefficients any finite number (Eq. 19's Q_max = -1 + 1.7 nuc may be
 * negative), the others >= 0. */
static cli_domain
param_domain(int k)
{
  return k == P_NUC                                    ? CLI_FRACTION
         : k == P_C1                                   ? CLI_C1
         : k == P_ALPHA                                ? CLI_EXPONENT
         : k == P_ALPHA0 || k == P_GAMMAP || k >= P_Q0 ? CLI_REAL
                                                       : CLI_NONNEG;
}

static double *
param_ptr(gn_model_params *m, int k)
{
  if (k < P_Q0) {
    double *const at[P_Q0]
        = { [P_NUC] = &m->st.nuc,        [P_P0] = &m->st.p0,
            [P_GAMMAP] = &m->st.gamma_p, [P_C0] = &m->st.C0,
            [P_C1] = &m->st.C1,          [P_ALPHA] = &m->st.alpha,
            [P_PHIC] = &m->st.phi_c,     [P_PHIV] = &m->st.phi_v,
            [P_ALPHA0] = &m->alpha0,     [P_BULK] = &m->B,
            [P_GOCT] = &m->goct,         [P_SDEVMAX] = &m->sdevmax,
            [P_BETAS] = &m->betas,       [P_FDEVMAX] = &m->fdevmax,
            [P_BETAF] = &m->betaf,       [P_BETAA] = &m->betaA,
            [P_AMAX] = &m->amax };
    return at[k];
  }
  gn_jam_qcoef *q = &m->q.q[(k - P_Q0) / 3];
  int j = (k - P_Q0) % 3;
  return j == 0 ? &q->Qmax : j == 1 ? &q->Qv : &q->alpha;
}

typedef struct {
  const char *path_arg; /* iso uniaxial d2 d3 cyclic or a FILE */
  int named;            /* 0: FILE; 1: a named direction; 2: cyclic */
  gn_model_dirname dir;
  gn_model_opts mo;
  double strain;
  int load_only;
  long cycles, points;
  double w, nu0, P0, sdev0, fdev0;
  const char *state_set, *qset, *params_file, *compare;
  const char *deviation; /* --deviation FILE */
  int skip_unjammed;     /* --skip-unjammed */
  int interp;
  double given[P_COUNT]; /* from the command line; NaN: not given */
  cli_output out;
} opts;

enum {
  O_PATH = CLI_OPT_FIRST_FREE,
  O_MODEL,
  O_FORM,
  O_METHOD,
  O_LMM,
  O_RTOL,
  O_ATOL,
  O_STRAIN,
  O_LOADONLY,
  O_CYCLES,
  O_POINTS,
  O_W,
  O_NU0,
  O_P0I,
  O_SDEV0,
  O_FDEV0,
  O_STATESET,
  O_QPARAMS,
  O_INTERP,
  O_PARAMS,
  O_COMPARE,
  O_DEVIATION,
  O_SKIP_UNJAMMED,
  O_PARAM0 /* O_PARAM0 + k: the parameter k < P_Q0 */
};

static const struct option longopts[]
    = { { "path", required_argument, NULL, O_PATH },
        { "model", required_argument, NULL, O_MODEL },
        { "form", required_argument, NULL, O_FORM },
        { "method", required_argument, NULL, O_METHOD },
        { "lmm", required_argument, NULL, O_LMM },
        { "rtol", required_argument, NULL, O_RTOL },
        { "atol", required_argument, NULL, O_ATOL },
        { "strain", required_argument, NULL, O_STRAIN },
        { "load-only", no_argument, NULL, O_LOADONLY },
        { "cycles", required_argument, NULL, O_CYCLES },
        { "points", required_argument, NULL, O_POINTS },
        { "w", required_argument, NULL, O_W },
        { "nu0", required_argument, NULL, O_NU0 },
        { "P0", required_argument, NULL, O_P0I },
        { "sdev0", required_argument, NULL, O_SDEV0 },
        { "fdev0", required_argument, NULL, O_FDEV0 },
        { "state-params", required_argument, NULL, O_STATESET },
        { "qparams", required_argument, NULL, O_QPARAMS },
        { "interp", no_argument, NULL, O_INTERP },
        { "params", required_argument, NULL, O_PARAMS },
        { "compare", required_argument, NULL, O_COMPARE },
        { "deviation", required_argument, NULL, O_DEVIATION },
        { "skip-unjammed", no_argument, NULL, O_SKIP_UNJAMMED },
        { "nuc", required_argument, NULL, O_PARAM0 + P_NUC },
        { "p0", required_argument, NULL, O_PARAM0 + P_P0 },
        { "gamma-p", required_argument, NULL, O_PARAM0 + P_GAMMAP },
        { "c0", required_argument, NULL, O_PARAM0 + P_C0 },
        { "c1", required_argument, NULL, O_PARAM0 + P_C1 },
        { "alpha", required_argument, NULL, O_PARAM0 + P_ALPHA },
        { "phi-c", required_argument, NULL, O_PARAM0 + P_PHIC },
        { "phi-v", required_argument, NULL, O_PARAM0 + P_PHIV },
        { "alpha0", required_argument, NULL, O_PARAM0 + P_ALPHA0 },
        { "bulk", required_argument, NULL, O_PARAM0 + P_BULK },
        { "goct", required_argument, NULL, O_PARAM0 + P_GOCT },
        { "sdevmax", required_argument, NULL, O_PARAM0 + P_SDEVMAX },
        { "betas", required_argument, NULL, O_PARAM0 + P_BETAS },
        { "fdevmax", required_argument, NULL, O_PARAM0 + P_FDEVMAX },
        { "betaf", required_argument, NULL, O_PARAM0 + P_BETAF },
        { "beta-a", required_argument, NULL, O_PARAM0 + P_BETAA },
        { "amax", required_argument, NULL, O_PARAM0 + P_AMAX },
        CLI_OUTPUT_LONGOPTS,
        { NULL, 0, NULL, 0 } };

/* the long name of option value v */
static const char *
optname(int v)
{
  for (int j = 0; longopts[j].name; j++)
    if (longopts[j].val == v)
      return longopts[j].name;
  return "?";
}

static void
help(void)
{
  printf("Usage: granum model [OPTIONS]\n"
         "granum model: the anisotropy model of kumar-2014 Eq. 15 (or its "
         "reduced\n"
         "form, Eqs. 16, 17) along a strain path, integrated with SUNDIALS "
         "CVODE\n"
         "or in closed form; with --compare beside a DEM run's granum state "
         "table.\n"
         "\n"
         "Path and model:\n");
  CLI_HELP_ENUM(stdout, "      --path P", "", gn_model_pathname_name,
                ", or a FILE of strains [d2]");
  printf("      --strain X         amplitude eps of E = eps (direction), "
         "compression > 0 [0.1]\n"
         "      --load-only        no unloading back to zero strain\n"
         "      --cycles N         cycles of the cyclic path [1]\n"
         "      --points N         output points per leg or per cycle [101]\n");
  /* the names from the library's registries (HACKING, section 9) */
  CLI_HELP_ENUM(stdout, "      --model M", "", gn_model_kind_name,
                " [full]: Eq. 15, or its reduced form Eqs. 16, 17");
  CLI_HELP_ENUM(stdout, "      --form F", "", gn_model_form_name,
                ": where Eq. 15 puts D [kumar2014]");
  CLI_HELP_ENUM(stdout, "      --method M", "", gn_model_method_name,
                " [auto]");
  CLI_HELP_ENUM(stdout, "      --lmm L",
                "CVODE's multistep method: ", gn_model_lmm_name, " [bdf]");
  printf(
      "      --rtol X, --atol X CVODE tolerances [1e-8, 1e-12]\n"
      "      --compare FILE     drive the model along a granum state table's "
      "path\n"
      "                         from its first row; print measured beside "
      "predicted\n"
      "      --deviation FILE   with --compare: the deviation line as a "
      "one-row\n"
      "                         table in FILE\n"
      "      --skip-unjammed    with --compare: start at the first row above "
      "the\n"
      "                         pressure law's nuc (the rows before are "
      "left out)\n"
      "Material:\n"
      "      --w X              width r_max/r_min of the size distribution "
      "[1.5]\n"
      "      --nu0 X            initial volume fraction [0.72]\n"
      "      --P0 X, --sdev0 X, --fdev0 X  initial P, s_dev, F_dev [p(nu0), "
      "0, 0]\n"
      "      --state-params S   laws of p, C: kumar2014:iso|uni|dev, "
      "imole2013:... [kumar2014:dev]\n"
      "      --qparams Q        Eq. 18 coefficients: kumar2014, "
      "kumar2014:eq19, imole2013\n"
      "                         [kumar2014]\n"
      "      --interp           interpolate Table A1/3 linearly in w\n"
      "      --params FILE      parameters from a table (one row, columns by "
      "name)\n"
      "      --nuc X            jamming volume fraction, 0..1 (every law)\n"
      "      --p0 X, --gamma-p X, --c0 X, --c1 X, --alpha X, --phi-c X, "
      "--phi-v X\n"
      "                         laws of p* (Eq. 10), C* (Eq. 12), phi_r "
      "(Eq. 13);\n"
      "                         |gamma_p| < 1/ln(1/nuc), C1 in [0, 100], "
      "alpha in (0, 1]\n"
      "      --alpha0 X         A = alpha0 p0 nu C F_dev [1]\n"
      "      --bulk X, --goct X, --amax X  constant B, G^oct, A^max [laws]\n"
      "      --sdevmax X, --betas X, --fdevmax X, --betaf X, --beta-a X\n"
      "                         constants for Eqs. 16, 17, 15 [Eq. 18; "
      "beta_A = beta_F]\n" CLI_OUTPUT_HELP "\n"
      "`man granum-model` documents every column and equation.\n");
}

/* ---- a path table (FILE or --compare) ----------------------------------- */
typedef struct {
  size_t n;
  double *t, *ev, *ed;
  long *line;
  size_t skipped; /* --skip-unjammed: the rows left out */
  /* measured (compare): nu, pnd, s_dev = sqdev/p, Fqdev; NaN when absent */
  double *nu, *P, *s, *F;
  char tcol[16];
} ptable;

static void
ptable_free(ptable *t)
{
  free(t->t);
  free(t->ev);
  free(t->ed);
  free(t->line);
  free(t->nu);
  free(t->P);
  free(t->s);
  free(t->F);
  memset(t, 0, sizeof *t);
}

/* Read a path table: time from t | time | step (else the row number),
 * strains from eps_v eps_dev (else exx eyy ezz: eps_v = the trace,
 * eps_dev = Fsgn sqrt(3 J2), Fsgn = sgn(ezz - (exx + eyy)/2)). */
static int
ptable_read(const cli_ctx *c, const char *path, int compare, ptable *pt)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  memset(pt, 0, sizeof *pt);
  gn_table_reader *r;
  int st = cli_table_reader_open(c, &r, path, NULL);
  if (st != GN_OK)
    return st;
  size_t nc = gn_table_reader_ncols(r);
  long ct = -1;
  const char *tn[3] = { "t", "time", "step" };
  for (int k = 0; k < 3 && ct < 0; k++)
    if ((ct = gn_table_reader_find(r, tn[k])) >= 0)
      snprintf(pt->tcol, sizeof pt->tcol, "%s", tn[k]);
  long cv = gn_table_reader_find(r, "eps_v");
  long cd = gn_table_reader_find(r, "eps_dev");
  long cx = -1, cy = -1, cz = -1;
  if (cv < 0 || cd < 0) {
    cx = gn_table_reader_find(r, "exx");
    cy = gn_table_reader_find(r, "eyy");
    cz = gn_table_reader_find(r, "ezz");
    if (cx < 0 || cy < 0 || cz < 0) {
      cli_find_column(c, r, path, cv < 0 ? "eps_v" : "eps_dev",
                      "a path needs eps_v and eps_dev, or exx eyy ezz "
                      "(granum state writes both)");
      gn_table_reader_close(&r);
      return GN_EFORMAT;
    }
  }
  long cnu = -1, cp = -1, cq = -1, cpp = -1, cf = -1;
  if (compare) {
    const char *need[3] = { "nu", "pnd", "sqdev" };
    long *col[3] = { &cnu, &cp, &cq };
    for (int k = 0; k < 3; k++)
      if ((*col[k] = cli_find_column(
               c, r, path, need[k],
               k == 1 ? "--compare needs the non-dimensional pressure: run "
                        "granum state with --k"
                      : NULL))
          < 0) {
        gn_table_reader_close(&r);
        return GN_EFORMAT;
      }
    cpp = gn_table_reader_find(r, "p");
    cf = gn_table_reader_find(r, "Fqdev");
    if (cpp < 0) {
      cli_find_column(c, r, path, "p", NULL);
      gn_table_reader_close(&r);
      return GN_EFORMAT;
    }
  }
  double *row = malloc((nc ? nc : 1) * sizeof *row);
  size_t cap = 0;
  st = row ? GN_OK : GN_ENOMEM;
  while (st == GN_OK && (st = gn_table_reader_next(r, row, &e)) == GN_OK) {
    if (pt->n == cap) {
      cap = cap ? 2 * cap : 256;
      double **arr[8]
          = { &pt->t, &pt->ev, &pt->ed, &pt->nu, &pt->P, &pt->s, &pt->F, NULL };
      for (int k = 0; arr[k]; k++) {
        double *nv = realloc(*arr[k], cap * sizeof *nv);
        if (!nv) {
          st = GN_ENOMEM;
          break;
        }
        *arr[k] = nv;
      }
      long *nl = realloc(pt->line, cap * sizeof *nl);
      if (!nl)
        st = GN_ENOMEM;
      else
        pt->line = nl;
      if (st != GN_OK)
        break;
    }
    size_t i = pt->n++;
    pt->line[i] = gn_table_reader_line(r);
    pt->t[i] = ct >= 0 ? row[ct] : (double)i;
    if (cv >= 0 && cd >= 0) {
      pt->ev[i] = row[cv];
      pt->ed[i] = row[cd];
    } else {
      double x = row[cx], y = row[cy], z = row[cz];
      double dev = sqrt(
          0.5 * ((x - y) * (x - y) + (y - z) * (y - z) + (z - x) * (z - x)));
      double f = z - 0.5 * (x + y);
      pt->ev[i] = x + y + z;
      pt->ed[i] = f > 0 ? dev : f < 0 ? -dev : 0.0;
    }
    pt->nu[i] = cnu >= 0 ? row[cnu] : NAN;
    pt->P[i] = cp >= 0 ? row[cp] : NAN;
    pt->s[i] = cq >= 0 && cpp >= 0 ? row[cq] / row[cpp] : NAN;
    pt->F[i] = cf >= 0 ? row[cf] : NAN;
  }
  free(row);
  if (st == GN_EOF)
    st = GN_OK;
  if (st == GN_ENOMEM)
    cli_error(c, "out of memory");
  else if (st != GN_OK)
    cli_input_error(c, &e);
  else if (pt->n < 2) {
    cli_error(c, "%s: a path needs at least 2 rows (has %zu)", path, pt->n);
    st = GN_EFORMAT;
  }
  gn_table_reader_close(&r);
  if (st != GN_OK)
    ptable_free(pt);
  return st;
}

/* --compare: how far the prediction is from the measured path, over the
 * rows after the first (where both start from the same state): the rms and
 * the largest |.| of dP_rel = (P - P_dem)/P_dem and of the absolute
 * difference ds = s_dev - s_dev_dem (s_dev is a ratio already; its
 * relative difference has no meaning where s_dev_dem crosses 0), over the
 * rows where they are finite.  One '# deviation:' line. */
typedef struct {
  size_t n, np, ns;  /* rows; of rows 2..n, those with finite values */
  double rp, mp, tp; /* rms and max |dP_rel|, t at the max */
  double rs, ms, ts; /* the same of ds */
} deviation;

/* A finite v (at t) into one deviation's sum of squares, count, largest
 * |v| and the t of that. */
static void
deviation_add(double v, double t, double *sq, size_t *n, double *max,
              double *tmax)
{
  if (!isfinite(v))
    return;
  *sq += v * v;
  (*n)++;
  if (fabs(v) > *max) {
    *max = fabs(v);
    *tmax = t;
  }
}

static void
deviation_of(const ptable *pt, const gn_model_point *out, size_t n,
             deviation *d)
{
  double sp = 0, ss = 0, mp = -1, ms = -1;
  memset(d, 0, sizeof *d);
  d->n = n;
  d->tp = d->ts = NAN;
  for (size_t k = 1; k < n; k++) {
    double dp = pt->P[k] != 0 ? (out[k].P - pt->P[k]) / pt->P[k] : NAN;
    double ds = out[k].s_dev - pt->s[k];
    deviation_add(dp, out[k].t, &sp, &d->np, &mp, &d->tp);
    deviation_add(ds, out[k].t, &ss, &d->ns, &ms, &d->ts);
  }
  d->rp = d->np ? sqrt(sp / (double)d->np) : NAN;
  d->mp = d->np ? mp : NAN;
  d->rs = d->ns ? sqrt(ss / (double)d->ns) : NAN;
  d->ms = d->ns ? ms : NAN;
}

static void
deviation_line(gn_table_writer *w, const deviation *d)
{
  gn_table_comment(
      w,
      "deviation: P: rms dP_rel %s, max |dP_rel| %s at t = %s (%zu rows); "
      "s_dev: rms ds %s, max |ds| %s at t = %s (%zu rows); rows 2..%zu, "
      "ds = s_dev - s_dev_dem",
      cli_num(d->rp).s, cli_num(d->mp).s, cli_num(d->tp).s, d->np,
      cli_num(d->rs).s, cli_num(d->ms).s, cli_num(d->ts).s, d->ns, d->n);
}

/* --deviation FILE: the same numbers as a one-row table. */
static int
deviation_table(const cli_ctx *c, const cli_output *out, const char *file,
                const char *path, const deviation *d)
{
  cli_output o = *out;
  o.output = file;
  gn_table_writer *w = cli_table_open(c, &o);
  if (!w)
    return CLI_EXIT_INPUT;
  gn_table_comment(w,
                   "the deviation of the model from the measured path %s "
                   "over its rows 2..%zu (granum-model(1), --deviation)",
                   path, d->n);
  gn_table_comment(w, "units: 1 (dP_rel = (P - P_dem)/P_dem, ds = s_dev - "
                      "s_dev_dem); t in the path's time");
  static const char *const names[]
      = { "rows", "n_P",    "rms_dP_rel", "max_dP_rel", "t_max_dP",
          "n_s",  "rms_ds", "max_ds",     "t_max_ds" };
  gn_table_columns(w, 9, names);
  double row[9] = { (double)d->n,  (double)d->np, d->rp, d->mp, d->tp,
                    (double)d->ns, d->rs,         d->ms, d->ts };
  gn_table_row(w, 9, row);
  return cli_table_close(c, &w, CLI_EXIT_OK);
}

/* ---- parameters: set, FILE, options ------------------------------------- */
typedef struct {
  gn_model_params m;
  char src[P_COUNT][160];
  char note_state[1024], note_q[1024];
} material;

static void
set_src(material *mt, int k, const char *s)
{
  snprintf(mt->src[k], sizeof mt->src[k], "%s", s);
}

static int
params_file(const cli_ctx *c, const char *path, material *mt)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_table_reader *r;
  int st = cli_table_reader_open(c, &r, path, NULL);
  if (st != GN_OK)
    return st;
  size_t nc = gn_table_reader_ncols(r);
  double *row = malloc((nc ? nc : 1) * sizeof *row);
  if (!row) {
    gn_table_reader_close(&r);
    cli_error(c, "out of memory");
    return GN_ENOMEM;
  }
  st = gn_table_reader_next(r, row, &e);
  if (st == GN_EOF) {
    cli_error(c, "%s: no row of parameters", path);
    st = GN_EFORMAT;
  } else if (st != GN_OK)
    cli_input_error(c, &e);
  for (size_t j = 0; st == GN_OK && j < nc; j++) {
    const char *name = gn_table_reader_colname(r, j);
    size_t len = strlen(name);
    if ((len > 4 && strcmp(name + len - 4, "_err") == 0)
        || strcmp(name, "chi2") == 0 || strcmp(name, "dof") == 0
        || strcmp(name, "chi2_dof") == 0 || strcmp(name, "w") == 0)
      continue; /* a fit's errors and goodness, a table's w */
    int k;
    char buf[64];
    for (k = 0; k < P_COUNT; k++) {
      param_name(k, buf, sizeof buf);
      if (strcmp(buf, name) == 0)
        break;
    }
    if (k == P_COUNT) {
      cli_error(c,
                "%s:%ld: unknown parameter column '%s' (names as the "
                "options, with _ for -, and the Eq. 18 coefficients "
                "sdevmax_Qmax ... betaf_alpha; see man granum-model)",
                path, gn_table_reader_names_line(r), name);
      st = GN_EFORMAT;
      break;
    }
    if (!cli_in_domain(row[j], param_domain(k))) {
      cli_error(c, "%s:%ld: parameter %s = %g is not %s", path,
                gn_table_reader_line(r), name, row[j],
                cli_domain_name(param_domain(k)));
      st = GN_EFORMAT;
      break;
    }
    *param_ptr(&mt->m, k) = row[j];
    char s[160];
    snprintf(s, sizeof s, "%s:%ld", path, gn_table_reader_line(r));
    set_src(mt, k, s);
    if (k == P_NUC) {
      mt->m.st.nuc_c = mt->m.q.nuc = row[j];
      set_src(mt, P_NUC, s);
    }
  }
  free(row);
  gn_table_reader_close(&r);
  return st;
}

/* Whether a parameter's source (set_src) is a line of --params FILE. */
static int
from_file(const opts *o, const char *src)
{
  size_t n = o->params_file ? strlen(o->params_file) : 0;
  return n > 0 && strncmp(src, o->params_file, n) == 0 && src[n] == ':';
}

/* --skip-unjammed: drop the leading rows at or below the pressure law's
 * nuc (where the laws have the packing unjammed but the DEM may measure a
 * pressure: gn_model refuses P0 > 0 there); at least 2 rows must remain. */
static int
skip_unjammed(const cli_ctx *c, const char *file, const material *mt,
              ptable *pt)
{
  double nuc = mt->m.st.nuc;
  size_t k = 0;
  while (k < pt->n && !(pt->nu[k] > nuc))
    k++;
  if (pt->n - k < 2) {
    cli_error(c,
              "%s: --skip-unjammed: %zu of %zu rows above nuc = %.17g of the "
              "pressure law: no path left",
              file, pt->n - k, pt->n, nuc);
    return GN_EFORMAT;
  }
  double **arr[8]
      = { &pt->t, &pt->ev, &pt->ed, &pt->nu, &pt->P, &pt->s, &pt->F, NULL };
  size_t m = pt->n - k;
  for (int a = 0; arr[a]; a++)
    memmove(*arr[a], *arr[a] + k, m * sizeof **arr[a]);
  memmove(pt->line, pt->line + k, m * sizeof *pt->line);
  pt->n = m;
  pt->skipped = k;
  return GN_OK;
}

static int
load_material(const cli_ctx *c, const opts *o, material *mt)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  memset(mt, 0, sizeof *mt);
  gn_model_params_init(&mt->m);
  const char *ss = o->state_set ? o->state_set : "kumar2014:dev";
  const char *qs = o->qset ? o->qset : "kumar2014";
  int st = gn_jam_state_load(NULL, ss, o->w, o->interp, &mt->m.st,
                             mt->note_state, sizeof mt->note_state, &e);
  if (st == GN_OK)
    st = gn_jam_qset_load(NULL, qs, o->w, o->interp, &mt->m.q, mt->note_q,
                          sizeof mt->note_q, &e);
  if (st != GN_OK) {
    cli_input_error(c, &e);
    return st;
  }
  char sset[160], qset[160];
  snprintf(sset, sizeof sset, "set %s", ss);
  snprintf(qset, sizeof qset, "set %s", qs);
  for (int k = 0; k < P_COUNT; k++)
    set_src(mt, k, k <= P_PHIV ? sset : k >= P_Q0 ? qset : "default");
  set_src(mt, P_ALPHA0, "default: no source calibrates it");
  if (o->params_file && (st = params_file(c, o->params_file, mt)) != GN_OK)
    return st;
  for (int k = 0; k < P_COUNT; k++)
    if (!isnan(o->given[k])) {
      *param_ptr(&mt->m, k) = o->given[k];
      char s[160];
      snprintf(s, sizeof s, "option --%s", optname(O_PARAM0 + k));
      set_src(mt, k, s);
      if (k == P_NUC)
        mt->m.st.nuc_c = mt->m.q.nuc = o->given[k];
    }
  if (isnan(mt->m.q.nuc))
    mt->m.q.nuc = mt->m.st.nuc; /* imole2013's set names none */
  if (cli_check_gamma_p(c, mt->m.st.gamma_p, mt->m.st.nuc, mt->src[P_GAMMAP])
      != 0)
    /* a bad value of --params FILE is an input error (exit 1) as every
     * other parameter of the file; of the options, a usage error */
    return from_file(o, mt->src[P_GAMMAP]) || from_file(o, mt->src[P_NUC])
               ? GN_EFORMAT
               : GN_EINVAL;
  return GN_OK;
}

static void
provenance(gn_table_writer *w, const opts *o, const material *mt,
           const gn_model_stats *s)
{
  const gn_model_params *m = &mt->m;
  gn_table_comment(
      w,
      "model: %s (%s), form %s, method %s%s%s; rtol = %s "
      "atol = %s",
      gn_model_kind_name(o->mo.kind),
      o->mo.kind == GN_MODEL_KIND_FULL ? "kumar-2014 Eq. 15"
                                       : "kumar-2014 Eqs. 16, 17 "
                                         "as ODEs",
      gn_model_form_name(o->mo.form), gn_model_method_name(s->used),
      s->used == GN_MODEL_METHOD_CVODE ? " " : "",
      s->used == GN_MODEL_METHOD_CVODE ? gn_model_lmm_name(o->mo.lmm) : "",
      cli_num(o->mo.rtol).s, cli_num(o->mo.atol).s);
  if (s->used == GN_MODEL_METHOD_CVODE)
    gn_table_comment(w,
                     "cvode: %ld steps, %ld right-hand sides, %ld roots, "
                     "%ld restarts",
                     s->steps, s->rhs_evals, s->roots, s->restarts);
  gn_table_comment(w, "state laws: %s", mt->note_state);
  gn_table_comment(w, "Eq. 18 laws: %s", mt->note_q);
  if (o->params_file)
    gn_table_comment(w, "parameters also from: %s", o->params_file);
  for (int k = 0; k < P_COUNT; k++) {
    char buf[64];
    param_name(k, buf, sizeof buf);
    double v = *param_ptr((gn_model_params *)m, k);
    if (isnan(v) && k >= P_BULK && k <= P_AMAX) {
      static const char *const law[]
          = { "B = nu dp/dnu of Eqs. 10, 12, 13 (luding slides)",
              "G^oct = beta_s s_dev^max P / c_G (derived from Eq. 16)",
              "Eq. 18",
              "Eq. 18",
              "Eq. 18",
              "Eq. 18",
              "beta_A = beta_F (the reduced model's assumption)",
              "A^max = alpha0 p0 nu C F_dev^max" };
      gn_table_comment(w, "param: %s = law: %s", buf, law[k - P_BULK]);
      continue;
    }
    gn_table_comment(w, "param: %s = %s (%s)", buf, cli_num(v).s, mt->src[k]);
  }
  gn_table_comment(w, "param: nuc_c = %s (C*, phi_r laws), Eq. 18 nuc = %s",
                   cli_num(m->st.nuc_c).s, cli_num(m->q.nuc).s);
}

/* ---- main --------------------------------------------------------------- */
int
main_model(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "model", argc, argv);
  opts o;
  memset(&o, 0, sizeof o);
  gn_model_opts_init(&o.mo);
  o.path_arg = "d2";
  o.strain = 0.1;
  o.cycles = 1;
  o.points = 101;
  o.w = 1.5;
  o.nu0 = NAN;
  o.P0 = o.sdev0 = o.fdev0 = NAN;
  for (int k = 0; k < P_COUNT; k++)
    o.given[k] = NAN;
  cli_output_init(&o.out);
  int opt, seen_path = 0, seen_cycles = 0, seen_strain = 0;
  while ((opt = cli_getopt(&c, argc, argv, ":o:hV", longopts)) != -1) {
    if (cli_output_option(&c, &o.out, opt, optarg))
      continue;
    if (opt >= O_PARAM0 && opt < O_PARAM0 + P_Q0) {
      int k = opt - O_PARAM0;
      cli_option_double(&c, optname(opt), optarg, param_domain(k), &o.given[k]);
      continue;
    }
    switch (opt) {
    case 'h':
      help();
      return 0;
    case 'V':
      return cli_version(&c);
    case O_PATH:
      o.path_arg = optarg;
      seen_path = 1;
      break;
      /* the enum-valued fields F of gn_model_opts: gn_model_F_parse, the
       * usage error from gn_model_F_name */
#define ENUM_OPTION(opt_, name_, field_)                                       \
  case opt_:                                                                   \
    if (gn_model_##field_##_parse(optarg, &o.mo.field_) != GN_OK)              \
      CLI_USAGE_ENUM(&c, name_, optarg, "", gn_model_##field_##_name);         \
    break;
      ENUM_OPTION(O_MODEL, "--model", kind)
      ENUM_OPTION(O_FORM, "--form", form)
      ENUM_OPTION(O_METHOD, "--method", method)
      ENUM_OPTION(O_LMM, "--lmm", lmm)
#undef ENUM_OPTION
    case O_RTOL:
      cli_option_double(&c, "rtol", optarg, CLI_POSITIVE, &o.mo.rtol);
      break;
    case O_ATOL:
      cli_option_double(&c, "atol", optarg, CLI_POSITIVE, &o.mo.atol);
      break;
    case O_STRAIN:
      cli_option_double(&c, "strain", optarg, CLI_REAL, &o.strain);
      seen_strain = 1;
      break;
    case O_LOADONLY:
      o.load_only = 1;
      break;
    case O_CYCLES:
      cli_option_long(&c, "cycles", optarg, 1, 100000, &o.cycles);
      seen_cycles = 1;
      break;
    case O_POINTS:
      cli_option_long(&c, "points", optarg, 2, 10000000, &o.points);
      break;
    case O_W:
      cli_option_double(&c, "w", optarg, CLI_WIDTH, &o.w);
      break;
    case O_NU0:
      cli_option_double(&c, "nu0", optarg, CLI_POSITIVE, &o.nu0);
      break;
    case O_P0I:
      cli_option_double(&c, "P0", optarg, CLI_NONNEG, &o.P0);
      break;
    case O_SDEV0:
      cli_option_double(&c, "sdev0", optarg, CLI_REAL, &o.sdev0);
      break;
    case O_FDEV0:
      cli_option_double(&c, "fdev0", optarg, CLI_REAL, &o.fdev0);
      break;
    case O_STATESET:
      o.state_set = optarg;
      break;
    case O_QPARAMS:
      o.qset = optarg;
      break;
    case O_INTERP:
      o.interp = 1;
      break;
    case O_PARAMS:
      o.params_file = optarg;
      break;
    case O_COMPARE:
      o.compare = optarg;
      break;
    case O_DEVIATION:
      o.deviation = optarg;
      break;
    case O_SKIP_UNJAMMED:
      o.skip_unjammed = 1;
      break;
    default:
      break;
    }
  }
  if (optind < argc)
    cli_usage(&c, "unexpected argument '%s'", argv[optind]);
  gn_model_pathname pn;
  if (gn_model_pathname_parse(o.path_arg, &pn) == GN_OK) {
    o.named = pn == GN_MODEL_PATHNAME_CYCLIC ? 2 : 1;
    o.dir = (gn_model_dirname)pn; /* the same numbers (gn_model.h) */
  } else if (!o.compare && access(o.path_arg, F_OK) != 0)
    CLI_USAGE_ENUM(&c, "--path", o.path_arg, "a file, and not ",
                   gn_model_pathname_name);
  if (o.compare && seen_path)
    cli_usage(&c, "--compare takes its path from the state table: no --path");
  if (o.compare)
    o.named = 0;
  if (o.deviation && !o.compare)
    cli_usage(&c, "--deviation goes with --compare");
  if (o.skip_unjammed && !o.compare)
    cli_usage(&c, "--skip-unjammed goes with --compare");
  if (seen_cycles && o.named != 2)
    cli_usage(&c, "--cycles applies to --path cyclic only");
  if (o.named == 0 && (seen_strain || o.load_only))
    cli_usage(&c, "--strain, --load-only: a path table gives its strains");
  if (o.named == 2 && o.load_only)
    cli_usage(&c, "--load-only does not apply to --path cyclic");
  if (o.mo.method == GN_MODEL_METHOD_CLOSED
      && (o.mo.kind == GN_MODEL_KIND_FULL
          || (o.named == 1
              && (o.dir == GN_MODEL_DIRNAME_ISO
                  || o.dir == GN_MODEL_DIRNAME_UNIAXIAL))))
    cli_usage(&c, "--method closed: Eqs. 16/17 are exact in closed form only "
                  "for --model reduced on a constant-volume path (d2, d3, "
                  "cyclic)");
  if (c.nerrors)
    return cli_usage_exit(&c);

  int status = CLI_EXIT_OK, st;
  material mt;
  ptable pt;
  memset(&pt, 0, sizeof pt);
  double *tv = NULL, *ev = NULL, *ed = NULL, *tout = NULL;
  gn_model_point *out = NULL;
  gn_table_writer *w = NULL;
  if ((st = load_material(&c, &o, &mt)) != GN_OK) {
    status = cli_exit_status(st);
    if (status == CLI_EXIT_USAGE)
      cli_usage_exit(&c);
    goto done;
  }
  /* the path */
  gn_model_path path;
  memset(&path, 0, sizeof path);
  path.dir[0] = path.dir[1] = path.dir[2] = NAN;
  size_t nout;
  gn_model_init in;
  gn_model_init_init(&in);
  in.nu0 = isnan(o.nu0) ? 0.72 : o.nu0;
  if (o.named == 2) {
    double dv, dd;
    gn_model_direction(GN_MODEL_DIRNAME_D2, &dv, &dd, path.dir);
    path.kind = GN_MODEL_PATH_KIND_SINE;
    path.amp_dev = dd * o.strain;
    path.period = 1.0;
    path.t_end = (double)o.cycles;
    nout = (size_t)(o.cycles * (o.points - 1) + 1);
  } else if (o.named == 1) {
    double dv, dd;
    gn_model_direction(o.dir, &dv, &dd, path.dir);
    size_t nn = o.load_only ? 2 : 3;
    tv = malloc(3 * sizeof *tv);
    ev = malloc(3 * sizeof *ev);
    ed = malloc(3 * sizeof *ed);
    if (!tv || !ev || !ed)
      goto nomem;
    for (size_t i = 0; i < 3; i++) {
      tv[i] = (double)i;
      ev[i] = i == 1 ? dv * o.strain : 0.0;
      ed[i] = i == 1 ? dd * o.strain : 0.0;
    }
    path.kind = GN_MODEL_PATH_KIND_TABLE;
    path.n = nn;
    path.t = tv;
    path.eps_v = ev;
    path.eps_dev = ed;
    nout = (nn - 1) * (size_t)(o.points - 1) + 1;
  } else {
    const char *file = o.compare ? o.compare : o.path_arg;
    if ((st = ptable_read(&c, file, o.compare != NULL, &pt)) != GN_OK) {
      status = cli_exit_status(st);
      goto done;
    }
    if (o.skip_unjammed && (st = skip_unjammed(&c, file, &mt, &pt)) != GN_OK) {
      status = cli_exit_status(st);
      goto done;
    }
    path.kind = GN_MODEL_PATH_KIND_TABLE;
    path.n = pt.n;
    path.t = pt.t;
    path.eps_v = pt.ev;
    path.eps_dev = pt.ed;
    nout = pt.n;
    gn_errctx e;
    gn_errctx_clear(&e);
    if ((st = gn_model_path_check(&path, &e)) != GN_OK) {
      e.line = e.line > 0 ? pt.line[e.line - 1] : 0;
      snprintf(e.file, sizeof e.file, "%s", file);
      cli_input_error(&c, &e);
      status = CLI_EXIT_INPUT;
      goto done;
    }
    if (o.compare) {
      if (isnan(o.nu0))
        in.nu0 = pt.nu[0];
      if (isnan(o.P0))
        in.P0 = pt.P[0];
      if (isnan(o.sdev0))
        in.sdev0 = isfinite(pt.s[0]) ? pt.s[0] : 0.0;
      if (isnan(o.fdev0))
        in.fdev0 = isfinite(pt.F[0]) ? pt.F[0] : 0.0;
    }
  }
  if (!isnan(o.P0))
    in.P0 = o.P0;
  if (!isnan(o.sdev0))
    in.sdev0 = o.sdev0;
  if (!isnan(o.fdev0))
    in.fdev0 = o.fdev0;
  tout = malloc(nout * sizeof *tout);
  out = malloc(nout * sizeof *out);
  if (!tout || !out)
    goto nomem;
  if (path.kind == GN_MODEL_PATH_KIND_SINE)
    for (size_t k = 0; k < nout; k++)
      tout[k] = k + 1 == nout ? path.t_end : (double)k / (double)(o.points - 1);
  else if (o.named == 1)
    for (size_t k = 0; k < nout; k++)
      tout[k]
          = k + 1 == nout ? tv[path.n - 1] : (double)k / (double)(o.points - 1);
  else
    memcpy(tout, pt.t, nout * sizeof *tout);
  gn_model_stats stats;
  gn_errctx e;
  gn_errctx_clear(&e);
  st = gn_model_run(&mt.m, &o.mo, &in, &path, nout, tout, out, &stats, &e);
  if (st != GN_OK) {
    cli_error(&c, "%s", e.msg);
    status = st == GN_EINVAL ? CLI_EXIT_USAGE : CLI_EXIT_NUMERIC;
    if (st == GN_EINVAL)
      cli_usage_exit(&c);
    goto done;
  }
  w = cli_table_open(&c, &o.out);
  if (!w) {
    status = CLI_EXIT_INPUT;
    goto done;
  }
  if (o.named == 2)
    gn_table_comment(w,
                     "path: cyclic pure shear, E = eps sin(2 pi t) (-1,0,1), "
                     "eps = %s, %ld cycle(s), t in cycles",
                     cli_num(o.strain).s, o.cycles);
  else if (o.named == 1)
    gn_table_comment(w,
                     "path: %s, E = eps t (direction) to eps = %s at t = 1%s "
                     "(compression positive)",
                     o.path_arg, cli_num(o.strain).s,
                     o.load_only ? "" : ", back to 0 at t = 2");
  else {
    gn_table_comment(w, "path: %s (%zu rows; time column %s)",
                     o.compare ? o.compare : o.path_arg, pt.n,
                     pt.tcol[0] ? pt.tcol : "none: the row number");
    if (o.skip_unjammed)
      gn_table_comment(w,
                       "--skip-unjammed: the first %zu rows left out (nu <= "
                       "nuc = %s of the pressure law); the path starts at "
                       "the row of line %ld",
                       pt.skipped, cli_num(mt.m.st.nuc).s, pt.line[0]);
  }
  gn_table_comment(w, "initial: nu0 = %s P0 = %s s_dev0 = %s F_dev0 = %s%s",
                   cli_num(in.nu0).s, cli_num(out[0].P).s, cli_num(in.sdev0).s,
                   cli_num(in.fdev0).s,
                   o.compare ? " (from the first row unless given)" : "");
  provenance(w, &o, &mt, &stats);
  deviation dv = { 0 };
  if (o.compare) {
    deviation_of(&pt, out, nout, &dv);
    deviation_line(w, &dv);
  }
  gn_table_comment(w, "strains true, compression positive; eps_v = "
                      "ln(nu/nu0), the full volumetric strain");
  gn_table_comment(w, "units: strains 1; P sdev_stress A B Goct Amax sxx "
                      "syy szz in k/(2<r>) (kumar-2014 Eq. 9); others 1");
  const char *cols[]
      = { "t",         "eps_v",   "eps_dev", "nu",      "P",     "sdev_stress",
          "s_dev",     "A",       "F_dev",   "S",       "B",     "Goct",
          "Amax",      "sdevmax", "betas",   "fdevmax", "betaf", "jammed",
          "d",         "sxx",     "syy",     "szz",     "P_dem", "s_dev_dem",
          "F_dev_dem", "dP_rel",  "ds_rel",  "ds" };
  size_t ncol = o.compare ? 28 : 22;
  gn_table_columns(w, ncol, cols);
  for (size_t k = 0; k < nout; k++) {
    const gn_model_point *q = &out[k];
    double row[28]
        = { q->t,           q->eps_v,   q->eps_dev,  q->nu,        q->P,
            q->sdev_stress, q->s_dev,   q->A,        q->F_dev,     q->S,
            q->m.B,         q->m.goct,  q->m.amax,   q->m.sdevmax, q->m.betas,
            q->m.fdevmax,   q->m.betaf, q->m.jammed, q->direction, q->sigma[0],
            q->sigma[1],    q->sigma[2] };
    if (o.compare) {
      row[22] = pt.P[k];
      row[23] = pt.s[k];
      row[24] = pt.F[k];
      row[25] = pt.P[k] != 0 ? (q->P - pt.P[k]) / pt.P[k] : NAN;
      row[26] = pt.s[k] != 0 ? (q->s_dev - pt.s[k]) / fabs(pt.s[k]) : NAN;
      row[27] = q->s_dev - pt.s[k];
    }
    gn_table_row(w, ncol, row);
  }
  status = cli_table_close(&c, &w, status);
  if (status == CLI_EXIT_OK && o.deviation)
    status = deviation_table(&c, &o.out, o.deviation, o.compare, &dv);
  goto done;
nomem:
  cli_error(&c, "out of memory");
  status = CLI_EXIT_INPUT;
done:
  free(tv);
  free(ev);
  free(ed);
  free(tout);
  free(out);
  ptable_free(&pt);
  return status;
}
