/* granum-polar.c -- `granum polar rose|fit|pdf|sizes`: directional
 * micro-structure of every snapshot of a DEM dump (granum-polar(1)).
 * Options, the columns and the printing; the numerics are in lib/polar/. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <gsl/gsl_errno.h>
#include <granum/gn_io.h>
#include <granum/gn_polar.h>
#include <granum/gn_state.h>
#include <granum/gn_tensor.h>

enum { MODE_ROSE, MODE_FIT, MODE_PDF, MODE_SIZES, NMODES };
static const char *const mode_names[NMODES] = { "rose", "fit", "pdf", "sizes" };
enum { AXIS_FIXED, AXIS_FABRIC, AXIS_STRESS };

/* the columns of each mode, in output order */
static const char *const rose_cols[]
    = { "step", "bin",    "theta_lo", "theta_hi", "theta", "count",
        "frac", "P",      "P_err",    "P_sin",    "fn",    "fn_err",
        "ft",   "ft_err", "psi",      "psi_err",  "psi_n", "flags" };
static const char *const fit_cols[]
    = { "step",    "quantity", "method", "order",     "order_auto",
        "p_order", "a0",       "a0_err", "eps2",      "eps2_err",
        "eps4",    "eps4_err", "eps6",   "eps6_err",  "chi2",
        "dof",     "contacts", "bins",   "bins_used", "flags" };
static const char *const pdf_cols[]
    = { "step", "bin",    "f_lo",   "f_hi",   "f",    "Pn_all",
        "Pn_1", "Pn_2",   "Pn_3",   "Pt_all", "Pt_1", "Pt_2",
        "Pt_3", "frac_1", "frac_2", "frac_3", "flags" };
static const char *const sizes_cols[]
    = { "step", "class", "rsc_lo", "rsc_hi",  "rsc",  "r",        "N",
        "N4",   "C",     "Cstar",  "delta_r", "Fxx",  "Fyy",      "Fzz",
        "Fxy",  "Fxz",   "Fyz",    "Fv",      "Fdev", "C_theory", "flags" };
#define NCOLS_(a) (sizeof(a) / sizeof(a[0]))
static const char *const *const mode_cols[NMODES]
    = { rose_cols, fit_cols, pdf_cols, sizes_cols };
static const size_t mode_ncols[NMODES]
    = { NCOLS_(rose_cols), NCOLS_(fit_cols), NCOLS_(pdf_cols),
        NCOLS_(sizes_cols) };
#define MAXCOLS 32

typedef struct {
  cli_output out;
  cli_loop loop;
  int mode;
  int axis_kind;
  double axis[3];
  const char *axis_arg;
  long bins; /* 0: the mode's default */
  int fold;
  double mu; /* NaN: none */
  gn_polar_binning binning;
  unsigned methods;    /* bit per gn_polar_method */
  unsigned quantities; /* bit per gn_polar_quantity */
  int order;           /* 0: auto */
  double alpha;
  gn_polar_weight weight;
  gn_polar_pdf_opts pdf;
  int fmin_set;
  int cmin;
  int single_pass; /* sizes: one rattler test */
  int normal;      /* 1: the dump's contact normals where it has them */
  const char *only;
  size_t cols[MAXCOLS];
  size_t ncols;
  unsigned mode_only; /* options given that belong to one mode (bits) */
} polar_opts;

static void
usage(FILE *fp)
{
  fputs("Usage: granum polar MODE [OPTIONS] [FILE...]\n"
        "Directional micro-structure of every snapshot of a DEM dump (one "
        "block\n"
        "or row per snapshot):\n"
        "  rose   polar distributions about an axis: P(theta) by constant "
        "width\n"
        "         (exact solid angle) or constant height, fn, ft, psi per bin\n"
        "         (imole-2014 App. A)\n"
        "  fit    anisotropy descriptors eps2, eps4, eps6 (Eq. 25) by the "
        "moment\n"
        "         estimate and the fits M1-M3 (App. B), the order the data\n"
        "         justify (Wald test)\n"
        "  pdf    normal and tangential force PDFs in cones |n.a| > chi (§IV "
        "F)\n"
        "  sizes  per-size C, C*, <delta>/<r>, fabric F(r) (kumar-2014 Eq. "
        "14),\n"
        "         the C(r) theory\n"
        "FILE '-' or none: stdin.\n"
        "\n"
        "Input:\n",
        fp);
  cli_input_help(fp);
  cli_walls_help(fp);
  fputs("\n"
        "Analysis:\n"
        "      --axis A           x, y, z, a,b,c, fabric or stress (the "
        "major\n"
        "                         eigenvector of each snapshot's fabric or\n"
        "                         stress) [z]; pdf: the cones about A and\n"
        "                         two axes normal to it, or about the three\n"
        "                         eigenvectors [x, y, z]\n"
        "      --bins N           angle bins (rose, fit) [18], force bins "
        "(pdf)\n"
        "                         [40], radius classes (sizes) [10]\n"
        "      --no-fold          theta in [0, 180] (else folded onto [0, "
        "90]:\n"
        "                         n and -n are one contact)\n"
        "      --mu X             friction coefficient (> 0) for psi = "
        "ft/(mu fn)\n"
        "                         [none: psi is nan]\n",
        fp);
  /* the names from the library's registries (HACKING, section 9) */
  CLI_HELP_ENUM(fp, "      --binning B", "rose: ", gn_polar_binning_name,
                " [width]");
  fputs("      --only NAMES       print only these columns (comma list)\n", fp);
  CLI_HELP_ENUM(fp, "      --methods LIST", "fit: a comma list of ",
                gn_polar_method_name, " [all]");
  CLI_HELP_ENUM(fp, "      --quantities LIST", "fit: a comma list of ",
                gn_polar_quantity_name, " [contacts]");
  fputs("      --order K          fit: 2, 4, 6 or auto [auto]\n"
        "      --alpha X          fit: level of the order test [0.05]\n",
        fp);
  CLI_HELP_ENUM(fp, "      --weights W", "fit: ", gn_polar_weight_name,
                " [paper]");
  fputs("      --chi X            pdf: cone cut-off in [0, 1] [0.8]\n"
        "      --fmax X           pdf: upper end of f/<f> [5]\n"
        "      --fmin X           pdf: lower end of f/<f> [0; 1e-3 with "
        "--log]\n"
        "      --log              pdf: logarithmic force bins\n"
        "      --cmin N           sizes: rattler: fewer than N contacts [4]\n"
        "      --single-pass      sizes: one rattler test, no iterative\n"
        "                         removal\n"
        "      --normal dump|branch contact normal: the dump's own (nx ny\n"
        "                         nz, YADE) or the branch direction [branch]\n"
        "      --progress         a progress line on stderr [when a "
        "terminal]\n"
        "\n"
        "Output:\n" CLI_OUTPUT_HELP "\n"
        "Columns and equations: man granum-polar.\n",
        fp);
}

enum {
  OPT_AXIS = CLI_OPT_FIRST_FREE,
  OPT_BINS,
  OPT_NOFOLD,
  OPT_MU,
  OPT_BINNING,
  OPT_ONLY,
  OPT_METHODS,
  OPT_QUANTITIES,
  OPT_ORDER,
  OPT_ALPHA,
  OPT_WEIGHTS,
  OPT_CHI,
  OPT_FMAX,
  OPT_FMIN,
  OPT_LOG,
  OPT_CMIN,
  OPT_SINGLE,
  OPT_NORMAL,
  OPT_PROGRESS
};

/* which mode an option belongs to (bit of the mode), 0: every mode */
static unsigned
opt_modes(int opt)
{
  switch (opt) {
  case OPT_BINNING:
    return 1u << MODE_ROSE;
  case OPT_ONLY:
    return 0;
  case OPT_METHODS:
  case OPT_QUANTITIES:
  case OPT_ORDER:
  case OPT_ALPHA:
  case OPT_WEIGHTS:
    return 1u << MODE_FIT;
  case OPT_CHI:
  case OPT_FMAX:
  case OPT_FMIN:
  case OPT_LOG:
    return 1u << MODE_PDF;
  case OPT_CMIN:
  case OPT_SINGLE:
    return 1u << MODE_SIZES;
  case OPT_NOFOLD:
  case OPT_MU:
    return 1u << MODE_ROSE | 1u << MODE_FIT;
  case OPT_AXIS:
    return 1u << MODE_ROSE | 1u << MODE_FIT | 1u << MODE_PDF;
  default:
    return 0;
  }
}

/* a comma list of names of a parse function into a bit set */
static int
parse_set(const char *s, int (*parse)(const char *, int *), unsigned *set)
{
  char **names;
  size_t n;
  if (cli_parse_names(s, &names, &n) || n == 0)
    return -1;
  unsigned v = 0;
  int bad = 0;
  for (size_t k = 0; k < n; k++) {
    int i;
    if (parse(names[k], &i))
      bad = 1;
    else
      v |= 1u << i;
  }
  cli_free_names(names, n);
  *set = v;
  return bad ? -1 : 0;
}

static int
parse_method(const char *s, int *i)
{
  gn_polar_method m;
  int st = gn_polar_method_parse(s, &m);
  *i = (int)m;
  return st;
}

static int
parse_quantity(const char *s, int *i)
{
  gn_polar_quantity q;
  int st = gn_polar_quantity_parse(s, &q);
  *i = (int)q;
  return st;
}

/* a column of the mode *ctx (cli_only_columns) */
static int
find_col(const char *name, void *ctx, size_t *k)
{
  int mode = *(const int *)ctx;
  for (*k = 0; *k < mode_ncols[mode]; (*k)++)
    if (strcmp(name, mode_cols[mode][*k]) == 0)
      return 0;
  return -1;
}

static void
select_columns(cli_ctx *c, polar_opts *o)
{
  char hint[64];
  snprintf(hint, sizeof hint, " in granum polar %s", mode_names[o->mode]);
  cli_only_columns(c, o->only, find_col, &o->mode, mode_ncols[o->mode], hint,
                   o->cols, MAXCOLS, &o->ncols);
}

/* Returns -1 to continue, or an exit status. */
static int
parse(cli_ctx *c, polar_opts *o, int argc, char **argv)
{
  static const struct option longopts[]
      = { CLI_OUTPUT_LONGOPTS,
          CLI_INPUT_LONGOPTS,
          CLI_WALLS_LONGOPTS,
          { "axis", required_argument, NULL, OPT_AXIS },
          { "bins", required_argument, NULL, OPT_BINS },
          { "no-fold", no_argument, NULL, OPT_NOFOLD },
          { "mu", required_argument, NULL, OPT_MU },
          { "binning", required_argument, NULL, OPT_BINNING },
          { "only", required_argument, NULL, OPT_ONLY },
          { "methods", required_argument, NULL, OPT_METHODS },
          { "quantities", required_argument, NULL, OPT_QUANTITIES },
          { "order", required_argument, NULL, OPT_ORDER },
          { "alpha", required_argument, NULL, OPT_ALPHA },
          { "weights", required_argument, NULL, OPT_WEIGHTS },
          { "chi", required_argument, NULL, OPT_CHI },
          { "fmax", required_argument, NULL, OPT_FMAX },
          { "fmin", required_argument, NULL, OPT_FMIN },
          { "log", no_argument, NULL, OPT_LOG },
          { "cmin", required_argument, NULL, OPT_CMIN },
          { "single-pass", no_argument, NULL, OPT_SINGLE },
          { "normal", required_argument, NULL, OPT_NORMAL },
          { "progress", no_argument, NULL, OPT_PROGRESS },
          { NULL, 0, NULL, 0 } };
  int opt, done = -1;
  long l;
  double x;
  while ((opt = cli_dump_getopt(c, argc, argv, ":ho:VF:", longopts, &o->out,
                                &o->loop, usage, &done))
         != -1) {
    unsigned m = opt_modes(opt);
    if (m && o->mode >= 0 && !(m & (1u << o->mode))) {
      const struct option *lo = longopts;
      while (lo->name && lo->val != opt)
        lo++;
      cli_usage(c, "--%s does not apply to granum polar %s",
                lo->name ? lo->name : "?", mode_names[o->mode]);
    }
    switch (opt) {
    case OPT_AXIS:
      o->axis_arg = optarg;
      if (strcmp(optarg, "fabric") == 0)
        o->axis_kind = AXIS_FABRIC;
      else if (strcmp(optarg, "stress") == 0)
        o->axis_kind = AXIS_STRESS;
      else if (cli_parse_axis(optarg, o->axis))
        cli_usage(c,
                  "--axis: '%s' is not x, y, z, a non-zero a,b,c, fabric "
                  "or stress",
                  optarg);
      else
        o->axis_kind = AXIS_FIXED;
      break;
    case OPT_BINS:
      if (cli_option_long(c, "bins", optarg, 1, 1000000, &l) == 0)
        o->bins = l;
      break;
    case OPT_NOFOLD:
      o->fold = 0;
      break;
    case OPT_MU:
      if (cli_parse_double(optarg, &x) || !(x > 0) || !isfinite(x))
        cli_usage(c,
                  "--mu: '%s' is not a number > 0 (psi = ft/(mu fn) is "
                  "undefined for mu = 0)",
                  optarg);
      else
        o->mu = x;
      break;
    case OPT_BINNING:
      if (gn_polar_binning_parse(optarg, &o->binning))
        CLI_USAGE_ENUM(c, "--binning", optarg, "", gn_polar_binning_name);
      break;
    case OPT_ONLY:
      o->only = optarg;
      break;
    case OPT_METHODS:
      if (parse_set(optarg, parse_method, &o->methods))
        CLI_USAGE_ENUM(c, "--methods", optarg, "a comma list of ",
                       gn_polar_method_name);
      break;
    case OPT_QUANTITIES:
      if (parse_set(optarg, parse_quantity, &o->quantities))
        CLI_USAGE_ENUM(c, "--quantities", optarg, "a comma list of ",
                       gn_polar_quantity_name);
      break;
    case OPT_ORDER:
      if (strcmp(optarg, "auto") == 0)
        o->order = 0;
      else if (cli_parse_long(optarg, &l) || (l != 2 && l != 4 && l != 6))
        cli_usage(c, "--order: '%s' is not 2, 4, 6 or auto", optarg);
      else
        o->order = (int)l;
      break;
    case OPT_ALPHA:
      cli_option_double(c, "alpha", optarg, CLI_OPEN01, &o->alpha);
      break;
    case OPT_WEIGHTS:
      if (gn_polar_weight_parse(optarg, &o->weight))
        CLI_USAGE_ENUM(c, "--weights", optarg, "", gn_polar_weight_name);
      break;
    case OPT_CHI:
      cli_option_double(c, "chi", optarg, CLI_UNIT, &o->pdf.chi);
      break;
    case OPT_FMAX:
      cli_option_double(c, "fmax", optarg, CLI_POSITIVE, &o->pdf.fmax);
      break;
    case OPT_FMIN:
      if (cli_option_double(c, "fmin", optarg, CLI_NONNEG, &o->pdf.fmin) == 0)
        o->fmin_set = 1;
      break;
    case OPT_LOG:
      o->pdf.log = 1;
      break;
    case OPT_CMIN:
      cli_option_int(c, "cmin", optarg, 1, 1000000, &o->cmin);
      break;
    case OPT_SINGLE:
      o->single_pass = 1;
      break;
    case OPT_NORMAL:
      o->normal
          = cli_option_pick(c, "normal", optarg,
                            (const char *const[]){ "dump", "branch", NULL })
            == 0;
      break;
    case OPT_PROGRESS:
      o->loop.progress = 1;
      break;
    }
  }
  if (done >= 0)
    return done;
  if (o->mode < 0)
    return -1;
  if (o->mode == MODE_PDF) {
    if (o->pdf.log && !o->fmin_set)
      o->pdf.fmin = 1e-3;
    if (o->pdf.log && !(o->pdf.fmin > 0))
      cli_usage(c, "--log needs --fmin > 0");
    if (!(o->pdf.fmax > o->pdf.fmin))
      cli_usage(c, "--fmax must exceed --fmin");
  }
  if (o->mode == MODE_FIT && o->methods == 0)
    cli_usage(c, "--methods: no method");
  if (o->mode == MODE_FIT && o->quantities == 0)
    cli_usage(c, "--quantities: no quantity");
  if (o->mode == MODE_FIT && (o->quantities & (1u << GN_POLAR_QUANTITY_PSI))
      && !(o->mu > 0))
    cli_usage(c, "--quantities psi needs --mu");
  long dflt[NMODES] = { 18, 18, 40, 10 };
  if (o->bins == 0)
    o->bins = dflt[o->mode];
  o->pdf.nbins = (size_t)o->bins;
  select_columns(c, o);
  return cli_loop_args(c, &o->loop, argc, argv);
}

/* ---- per snapshot ------------------------------------------------------ */

typedef struct {
  const polar_opts *o;
  gn_table_writer *w;
  gn_polar_hist hw, hh; /* width and height histograms */
  gn_polar_pdf pdf;
  gn_polar_sizes sizes;
  gn_state_work work;
  /* --normal dump: the branch vectors turned onto the dump's normals */
  double *view;
  size_t view_cap;
  /* for the notes at the end: snapshots, those in a box not periodic along
   * some axis (and which), those without the normals --normal dump asks
   * for; the closed contacts and of them the wall contacts */
  long nsnap, nbox, nnonormal;
  int fixed[3];
  size_t contacts, walls;
} job_t;

/* The cone axes of pdf about a given unit axis a: a, then the coordinate
 * axis least aligned with a (the first of equals) made orthogonal to a,
 * then a x that (a right-handed orthonormal frame; x gives x, y, z). */
static void
pdf_frame(const double a[3], double f[3][3])
{
  int k = 0;
  for (int q = 1; q < 3; q++)
    if (fabs(a[q]) < fabs(a[k]))
      k = q;
  double e[3] = { 0, 0, 0 }, d = a[k];
  e[k] = 1;
  for (int q = 0; q < 3; q++)
    e[q] -= d * a[q];
  double ne = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  for (int q = 0; q < 3; q++) {
    f[0][q] = a[q];
    f[1][q] = e[q] / ne;
  }
  f[2][0] = a[1] * f[1][2] - a[2] * f[1][1];
  f[2][1] = a[2] * f[1][0] - a[0] * f[1][2];
  f[2][2] = a[0] * f[1][1] - a[1] * f[1][0];
}

/* The eigenvectors of the snapshot's fabric or stress (rows of n, major
 * first); 0 when the major one is not defined. */
static int
eigen_axes(job_t *j, const gn_snapshot *s, double n[3][3], gn_errctx *e,
           int *rc)
{
  gn_state_opts so;
  gn_state_opts_init(&so);
  if (j->o->normal)
    so.normal = GN_STATE_NORMAL_DUMP;
  so.want = j->o->axis_kind == AXIS_FABRIC ? GN_STATE_WANT_FABRIC
                                           : GN_STATE_WANT_STRESS;
  gn_state st;
  *rc = gn_state_compute(s, &so, &j->work, &st, e);
  if (*rc != GN_OK)
    return 0;
  double t6[6];
  gn_tensor_sym_from9(j->o->axis_kind == AXIS_FABRIC ? st.fabric : st.sigma,
                      t6);
  gn_tensor_decomp d;
  if (gn_tensor_decompose(t6, NULL, &d) != GN_OK
      || (d.flags & GN_TENSOR_FLAG_DEGEN12))
    return 0;
  memcpy(n, d.n, sizeof d.n);
  return 1;
}

static int
write_error(const polar_opts *o, gn_errctx *e)
{
  return gn_error_set(e, GN_EIO, o->out.output ? o->out.output : "<stdout>", 0,
                      "write error");
}

/* One cell of an output row: a whole number, a double or a string. */
typedef struct {
  enum { CELL_LONG, CELL_DOUBLE, CELL_STR } kind;
  long l;
  double d;
  const char *s;
} pcell;
#define CL(v) ((pcell){ .kind = CELL_LONG, .l = (v) })
#define CD(v) ((pcell){ .kind = CELL_DOUBLE, .d = (v) })
#define CS(v) ((pcell){ .kind = CELL_STR, .s = (v) })

/* v, or NaN when the snapshot has no axis (GN_POLAR_FLAG_NO_AXIS). */
static double
on_axis(int noaxis, double v)
{
  return noaxis ? NAN : v;
}

/* The columns --only selects of one row (row[k]: column k of the mode's
 * list), then the end of the row. */
static int
put_row(job_t *j, const pcell *row, gn_errctx *e)
{
  const polar_opts *o = j->o;
  for (size_t k = 0; k < o->ncols; k++) {
    const pcell *c = &row[o->cols[k]];
    if (c->kind == CELL_LONG)
      gn_table_cell_long(j->w, c->l);
    else if (c->kind == CELL_STR)
      gn_table_cell_str(j->w, c->s);
    else
      gn_table_cell_double(j->w, c->d);
  }
  return gn_table_endrow(j->w) != GN_OK ? write_error(o, e) : GN_OK;
}

static int
rose_block(job_t *j, const gn_snapshot *s, unsigned sflags, gn_errctx *e)
{
  const polar_opts *o = j->o;
  const gn_polar_hist *h
      = o->binning == GN_POLAR_BINNING_WIDTH ? &j->hw : &j->hh;
  int noaxis = sflags & GN_POLAR_FLAG_NO_AXIS, rc = GN_OK;
  double deg = 180.0 / M_PI;
  for (size_t b = 0; rc == GN_OK && b < h->nbins; b++) {
    gn_polar_bin r;
    gn_polar_hist_bin(h, b, &r);
    const pcell row[] = { CL(s->step),
                          CL((long)b),
                          CD(r.theta_lo * deg),
                          CD(r.theta_hi * deg),
                          CD(r.theta * deg),
                          CD(on_axis(noaxis, (double)r.count)),
                          CD(on_axis(noaxis, r.frac)),
                          CD(on_axis(noaxis, r.P)),
                          CD(on_axis(noaxis, r.P_err)),
                          CD(on_axis(noaxis, r.P_sin)),
                          CD(on_axis(noaxis, r.fn)),
                          CD(on_axis(noaxis, r.fn_err)),
                          CD(on_axis(noaxis, r.ft)),
                          CD(on_axis(noaxis, r.ft_err)),
                          CD(on_axis(noaxis, r.psi)),
                          CD(on_axis(noaxis, r.psi_err)),
                          CD(on_axis(noaxis, (double)r.psi_n)),
                          CL((long)(r.flags | sflags)) };
    _Static_assert(NCOLS_(row) == NCOLS_(rose_cols), "a cell per column");
    rc = put_row(j, row, e);
  }
  return rc;
}

static int
fit_rows(job_t *j, const gn_snapshot *s, unsigned sflags, gn_errctx *e)
{
  const polar_opts *o = j->o;
  for (int q = 0; q < GN_POLAR_NQUANTITIES; q++) {
    if (!(o->quantities & (1u << q)))
      continue;
    for (int m = 0; m < GN_POLAR_NMETHODS; m++) {
      if (!(o->methods & (1u << m)))
        continue;
      gn_polar_fit_opts fo;
      gn_polar_fit_opts_init(&fo);
      fo.quantity = (gn_polar_quantity)q;
      fo.method = (gn_polar_method)m;
      fo.weight = o->weight;
      fo.order = 6;
      const gn_polar_hist *h = m == GN_POLAR_METHOD_M2 ? &j->hh : &j->hw;
      gn_polar_fit r6, r;
      int st = gn_polar_fit_compute(h, &fo, &r6);
      if (st != GN_OK)
        return gn_error_set(e, st, NULL, 0, "%s fit of %s failed: %s",
                            gn_polar_method_name(fo.method),
                            gn_polar_quantity_name(fo.quantity),
                            gn_strerror(st));
      int oa = 0;
      double pv = NAN;
      gn_polar_order_select(&r6, o->alpha, &oa, &pv);
      fo.order = o->order ? o->order : (oa ? oa : 6);
      r = r6;
      if (fo.order != 6 && (st = gn_polar_fit_compute(h, &fo, &r)) != GN_OK)
        return gn_error_set(e, st, NULL, 0, "fit failed: %s", gn_strerror(st));
      int noaxis = sflags & GN_POLAR_FLAG_NO_AXIS;
      /* an infinite chi2 of a negative density: documented, flagged, not
       * an overflow (cli_rows_end) */
      pcell chi2
          = !noaxis && isinf(r.chi2) && (r.flags & GN_POLAR_FLAG_NEG_DENSITY)
                ? CS("inf")
                : CD(on_axis(noaxis, r.chi2));
      const pcell row[] = { CL(s->step),
                            CS(gn_polar_quantity_name(fo.quantity)),
                            CS(gn_polar_method_name(fo.method)),
                            CL(fo.order),
                            CL(noaxis ? 0 : oa),
                            CD(on_axis(noaxis, pv)),
                            CD(on_axis(noaxis, r.a0)),
                            CD(on_axis(noaxis, r.a0_err)),
                            CD(on_axis(noaxis, r.eps[0])),
                            CD(on_axis(noaxis, r.eps_err[0])),
                            CD(on_axis(noaxis, r.eps[1])),
                            CD(on_axis(noaxis, r.eps_err[1])),
                            CD(on_axis(noaxis, r.eps[2])),
                            CD(on_axis(noaxis, r.eps_err[2])),
                            chi2,
                            CD(on_axis(noaxis, r.dof)),
                            CL((long)r.n),
                            CL((long)r.nbins),
                            CL((long)r.nbins_used),
                            CL((long)(r.flags | sflags)) };
      _Static_assert(NCOLS_(row) == NCOLS_(fit_cols), "a cell per column");
      if ((st = put_row(j, row, e)) != GN_OK)
        return st;
    }
  }
  return GN_OK;
}

static int
pdf_block(job_t *j, const gn_snapshot *s, unsigned sflags, gn_errctx *e)
{
  const gn_polar_pdf *p = &j->pdf;
  int noaxis = sflags & GN_POLAR_FLAG_NO_AXIS, rc = GN_OK;
  /* the cones' shares of the contacts */
  double fr[3];
  for (int k = 0; k < 3; k++)
    fr[k] = noaxis || p->n == 0 ? NAN : (double)p->n_cone[k] / (double)p->n;
  for (size_t b = 0; rc == GN_OK && b < p->o.nbins; b++) {
    double lo, hi, mid, P[GN_POLAR_PDF_NSETS];
    gn_polar_pdf_bin(p, b, &lo, &hi, &mid, P);
    /* Pn_all and Pt_all need no axis */
    const pcell row[] = { CL(s->step),
                          CL((long)b),
                          CD(lo),
                          CD(hi),
                          CD(mid),
                          CD(P[0]),
                          CD(on_axis(noaxis, P[1])),
                          CD(on_axis(noaxis, P[2])),
                          CD(on_axis(noaxis, P[3])),
                          CD(P[4]),
                          CD(on_axis(noaxis, P[5])),
                          CD(on_axis(noaxis, P[6])),
                          CD(on_axis(noaxis, P[7])),
                          CD(fr[0]),
                          CD(fr[1]),
                          CD(fr[2]),
                          CL((long)(p->flags | sflags)) };
    _Static_assert(NCOLS_(row) == NCOLS_(pdf_cols), "a cell per column");
    rc = put_row(j, row, e);
  }
  return rc;
}

static int
sizes_block(job_t *j, const gn_snapshot *s, unsigned sflags, gn_errctx *e)
{
  const gn_polar_sizes *z = &j->sizes;
  int rc = GN_OK;
  for (size_t b = 0; rc == GN_OK && b < z->nbins; b++) {
    const gn_polar_size_class *c = &z->cls[b];
    const pcell row[] = { CL(s->step),
                          CL((long)b),
                          CD(c->rsc_lo),
                          CD(c->rsc_hi),
                          CD(c->rsc),
                          CD(c->r),
                          CD((double)c->N),
                          CD((double)c->N4),
                          CD(c->C),
                          CD(c->Cstar),
                          CD(c->delta_r),
                          CD(c->F[0]),
                          CD(c->F[1]),
                          CD(c->F[2]),
                          CD(c->F[3]),
                          CD(c->F[4]),
                          CD(c->F[5]),
                          CD(c->Fv),
                          CD(c->Fdev),
                          CD(c->C_theory),
                          CL((long)(c->flags | z->flags | sflags)) };
    _Static_assert(NCOLS_(row) == NCOLS_(sizes_cols), "a cell per column");
    rc = put_row(j, row, e);
  }
  return rc;
}

/* The statistics of the snapshot s (eigen-axes from s0: the same with the
 * dump's branch vectors, for the stress) */
static int
snapshot_rows(job_t *j, const gn_snapshot *s0, const gn_snapshot *s,
              unsigned sflags, gn_errctx *e)
{
  const polar_opts *o = j->o;
  int rc = GN_OK;
  double ax[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  if (o->mode != MODE_SIZES && o->axis_kind != AXIS_FIXED) {
    if (!eigen_axes(j, s0, ax, e, &rc)) {
      if (rc != GN_OK)
        return rc;
      sflags |= GN_POLAR_FLAG_NO_AXIS;
      memcpy(ax, (double[3][3]){ { 0, 0, 1 }, { 1, 0, 0 }, { 0, 1, 0 } },
             sizeof ax);
    }
  } else if (o->mode == MODE_ROSE || o->mode == MODE_FIT)
    memcpy(ax[0], o->axis, sizeof ax[0]);
  else if (o->mode == MODE_PDF && o->axis_arg)
    pdf_frame(o->axis, ax);
  if (o->mode == MODE_ROSE || o->mode == MODE_FIT) {
    gn_polar_hist *hs[2] = { &j->hw, &j->hh };
    gn_polar_hist_reset(&j->hw);
    gn_polar_hist_reset(&j->hh);
    size_t nh = o->mode == MODE_FIT                    ? 2
                : o->binning == GN_POLAR_BINNING_WIDTH ? 1
                                                       : 0;
    gn_polar_hist *const *hp = nh == 0 ? hs + 1 : hs;
    rc = gn_polar_hist_snapshot(hp, nh ? nh : 1, s, ax[0]);
    if (rc != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "axis is not a unit vector");
    if (hp[0]->skipped)
      sflags |= GN_POLAR_FLAG_ZERO_BRANCH;
  }
  if (o->mode != MODE_FIT && gn_table_block(j->w, "step %ld", s->step) != GN_OK)
    return write_error(o, e);
  switch (o->mode) {
  case MODE_ROSE:
    return rose_block(j, s, sflags, e);
  case MODE_FIT:
    return fit_rows(j, s, sflags, e);
  case MODE_PDF:
    if ((rc = gn_polar_pdf_snapshot(&j->pdf, s, (const double(*)[3])ax))
        != GN_OK)
      return gn_error_set(e, rc, NULL, 0, "bad cone axes");
    return pdf_block(j, s, sflags, e);
  default:
    j->sizes.single_pass = o->single_pass;
    rc = gn_polar_sizes_compute(&j->sizes, s, (size_t)o->bins, o->cmin,
                                &j->work, e);
    return rc != GN_OK ? rc : sizes_block(j, s, sflags, e);
  }
}

/* One snapshot (a cli_loop_fn): its rows whole or not at all, an infinite
 * cell being an overflow (cli_rows_end). */
static int
polar_snapshot(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
               gn_errctx *e)
{
  (void)pos;
  job_t *j = user;
  unsigned sflags = 0;
  if (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD) /* unknown, not none */
    return gn_error_set(e, GN_ENOTSUP, NULL, 0,
                        "step %ld: read without contacts (a LAMMPS atom "
                        "dump without --contacts): polar needs them",
                        s->step);
  j->nsnap++;
  if (!(s->box.periodic[0] && s->box.periodic[1] && s->box.periodic[2])) {
    sflags |= GN_POLAR_FLAG_OPEN_BOX;
    j->nbox++;
    for (int a = 0; a < 3; a++)
      j->fixed[a] |= !s->box.periodic[a];
  }
  int has_delta = (s->has & GN_SNAPSHOT_HAS_DELTA) != 0;
  for (size_t k = 0; k < s->m; k++)
    if (!has_delta || !(s->delta[k] < 0)) {
      j->contacts++;
      j->walls += s->j[k] == GN_SNAPSHOT_NO_PARTICLE;
    }
  /* --normal dump: a view of s whose branch vectors lie along the dump's
   * normals, their lengths kept (the overlaps of sizes), so that every
   * mode takes its directions from the normals */
  gn_snapshot v;
  const gn_snapshot *sv = s;
  if (j->o->normal && !(s->has & GN_SNAPSHOT_HAS_NORMAL))
    j->nnonormal++;
  else if (j->o->normal && s->m) {
    if (s->m > j->view_cap) {
      double *nv = realloc(j->view, 3 * s->m * sizeof *nv);
      if (!nv)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      j->view = nv;
      j->view_cap = s->m;
    }
    for (size_t k = 0; k < s->m; k++) {
      double l[3] = { 0, 0, 0 }, len = 0;
      if (gn_state_branch(s, k, l))
        len = sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      for (int a = 0; a < 3; a++)
        j->view[3 * k + a] = s->normal[3 * k + a] * len;
    }
    v = *s;
    v.branch = j->view;
    v.has |= GN_SNAPSHOT_HAS_BRANCH;
    sv = &v;
  }
  int rc = cli_rows_begin(j->w, e);
  if (rc != GN_OK)
    return rc;
  if ((rc = snapshot_rows(j, s, sv, sflags, e)) != GN_OK) {
    gn_table_release(j->w, 0);
    return rc;
  }
  return cli_rows_end(j->w, s->step, NULL, j->o->out.output, e);
}

/* The '# note:' lines at the end of the table: a box not periodic along
 * some axis (flag 1024), the wall contacts counted; a '# warning:' line
 * for --normal dump on a dump without normals (a warning on stderr too:
 * what was asked for was not done; granum(1) TABLES). */
static void
polar_notes(gn_table_writer *w, const job_t *j)
{
  char what[512];
  if (j->nbox > 0) {
    char axes[8] = "";
    for (int a = 0; a < 3; a++)
      if (j->fixed[a])
        strncat(axes, a == 0 ? "x" : a == 1 ? "y" : "z", 2);
    snprintf(what, sizeof what,
             "the box is not periodic along %s (LAMMPS boundary ff, fm, fs, "
             "sm ...) in %ld of %ld snapshots: the statistics are over "
             "every contact in the box, those of the layers at the walls "
             "and at a free surface included, not bulk values (flag 1024); "
             "granum state --region gives the fabric of a region "
             "(granum-polar(1), Boxes and walls)",
             axes, j->nbox, j->nsnap);
    gn_table_comment(w, "note: %s", what);
  }
  if (j->walls > 0) {
    snprintf(what, sizeof what,
             "%zu of the %zu closed contacts are wall contacts (a particle "
             "and a wall): counted in the distributions as the pairs are, "
             "as granum state counts them in C and the fabric; --map "
             "wall=none (the fix wall/gran columns of a LAMMPS dump) or no "
             "--walls leaves them out (granum-polar(1), Boxes and walls)",
             j->walls, j->contacts);
    gn_table_comment(w, "note: %s", what);
  }
  if (j->nnonormal > 0) {
    snprintf(what, sizeof what,
             "--normal dump: the dump has no contact normals (nx ny nz) in "
             "%ld of %ld snapshots: the branch direction was used there",
             j->nnonormal, j->nsnap);
    gn_table_comment(w, "warning: %s", what);
    fprintf(stderr, "granum polar: warning: %s\n", what);
  }
}

int
main_polar(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "polar", argc, argv);
  gsl_set_error_handler_off();
  polar_opts o;
  memset(&o, 0, sizeof o);
  cli_output_init(&o.out);
  cli_loop_init(&o.loop);
  o.loop.progress = CLI_PROGRESS_AUTO;
  o.mode = -1;
  o.axis[2] = 1;
  o.fold = 1;
  o.mu = NAN;
  o.methods = 0xfu;
  o.quantities = 1u << GN_POLAR_QUANTITY_CONTACTS;
  o.alpha = 0.05;
  o.cmin = 4;
  gn_polar_pdf_opts_init(&o.pdf);
  /* the mode is the first operand (before any option, like git) */
  if (argc >= 2 && argv[1][0] != '-') {
    for (int m = 0; m < NMODES; m++)
      if (strcmp(argv[1], mode_names[m]) == 0)
        o.mode = m;
    if (o.mode < 0) {
      cli_usage(&c, "'%s' is not a mode: rose, fit, pdf or sizes", argv[1]);
      return cli_usage_exit(&c);
    }
    argv[1] = argv[0];
    argc--;
    argv++;
  }
  int rc = parse(&c, &o, argc, argv);
  if (rc >= 0)
    return rc;
  if (o.mode < 0) {
    cli_usage(&c, "no mode: rose, fit, pdf or sizes");
    return cli_usage_exit(&c);
  }
  job_t j;
  memset(&j, 0, sizeof j);
  j.o = &o;
  int st = GN_OK;
  if (o.mode == MODE_ROSE || o.mode == MODE_FIT) {
    st = gn_polar_hist_init(&j.hw, (size_t)o.bins, GN_POLAR_BINNING_WIDTH,
                            o.fold, o.mu);
    if (st == GN_OK)
      st = gn_polar_hist_init(&j.hh, (size_t)o.bins, GN_POLAR_BINNING_HEIGHT,
                              o.fold, o.mu);
  } else if (o.mode == MODE_PDF)
    st = gn_polar_pdf_init(&j.pdf, &o.pdf);
  if (st != GN_OK) {
    cli_error(&c, "%s", gn_strerror(st));
    gn_polar_hist_free(&j.hw);
    gn_polar_hist_free(&j.hh);
    return cli_exit_status(st);
  }
  gn_table_writer *w = cli_table_open(&c, &o.out);
  if (!w) {
    gn_polar_hist_free(&j.hw);
    gn_polar_hist_free(&j.hh);
    gn_polar_pdf_free(&j.pdf);
    return CLI_EXIT_INPUT;
  }
  j.w = w;
  const char *axis = o.axis_kind == AXIS_FABRIC   ? "fabric (major eigenvector)"
                     : o.axis_kind == AXIS_STRESS ? "stress (major eigenvector)"
                                                  : NULL;
  if (o.mode == MODE_ROSE || o.mode == MODE_FIT) {
    if (axis)
      gn_table_comment(w, "axis: %s of each snapshot", axis);
    else
      gn_table_comment(w, "axis: %.17g,%.17g,%.17g", o.axis[0], o.axis[1],
                       o.axis[2]);
    gn_table_comment(w,
                     "theta: angle of the contact normal to the axis, %s; "
                     "%ld %s bins",
                     o.fold ? "folded onto [0, 90] degrees (n and -n are one "
                              "contact)"
                            : "in [0, 180] degrees (not folded)",
                     o.bins,
                     o.mode == MODE_FIT ? "width and height"
                                        : gn_polar_binning_name(o.binning));
    gn_table_comment(w, "P normalised as int_0^pi P sin(theta) dtheta = 1 "
                        "(isotropic: P = a0 = 1/2)");
    if (o.mu > 0)
      gn_table_comment(w, "mu: %.17g", o.mu);
  }
  if (o.mode == MODE_FIT)
    gn_table_comment(w,
                     "order: %s; order test: Wald chi2 at alpha = %g; "
                     "weights: %s",
                     o.order ? "as given" : "auto (order_auto)", o.alpha,
                     gn_polar_weight_name(o.weight));
  if (o.mode == MODE_PDF) {
    if (axis || !o.axis_arg)
      gn_table_comment(w, "cones |n.a_k| > chi = %.17g about %s", o.pdf.chi,
                       axis ? "the eigenvectors 1, 2, 3 (major first) of "
                              "each snapshot's fabric or stress"
                            : "x (1), y (2), z (3)");
    else {
      double f[3][3];
      pdf_frame(o.axis, f);
      gn_table_comment(w,
                       "cones |n.a_k| > chi = %.17g about a_1 = "
                       "%.17g,%.17g,%.17g (--axis), a_2 = %.17g,%.17g,%.17g, "
                       "a_3 = %.17g,%.17g,%.17g",
                       o.pdf.chi, f[0][0], f[0][1], f[0][2], f[1][0], f[1][1],
                       f[1][2], f[2][0], f[2][1], f[2][2]);
    }
    gn_table_comment(w,
                     "f = f_n/<f_n> (Pn) and f_t/<f_t> (Pt) over all "
                     "contacts; %s bins",
                     o.pdf.log ? "logarithmic" : "linear");
  }
  if (o.mode == MODE_SIZES)
    gn_table_comment(w,
                     "r_sc = (r - r_min)/(r_max - r_min) in %ld classes; "
                     "rattlers: fewer than %d contacts, %s",
                     o.bins, o.cmin,
                     o.single_pass ? "single pass" : "removed iteratively");
  if (o.normal)
    gn_table_comment(w, "contact normal: the dump's own (nx ny nz) where it "
                        "has them, else the branch direction");
  gn_table_comment(w, "units: lengths and forces of the dump; theta degrees");
  const char *names[MAXCOLS];
  for (size_t k = 0; k < o.ncols; k++)
    names[k] = mode_cols[o.mode][o.cols[k]];
  gn_table_columns(w, o.ncols, names);
  o.loop.table = w;
  int status = cli_loop_run(&c, &o.loop, polar_snapshot, &j);
  if (status == CLI_EXIT_OK)
    polar_notes(w, &j);
  free(j.view);
  gn_polar_hist_free(&j.hw);
  gn_polar_hist_free(&j.hh);
  gn_polar_pdf_free(&j.pdf);
  gn_polar_sizes_free(&j.sizes);
  gn_state_work_free(&j.work);
  return cli_table_close(&c, &w, status);
}
