/* granum-moduli.c -- `granum moduli MODE`: effective moduli of
 * la-ragione-2016 (granum-moduli(1)).  Modes: integrals (I1, I2 of a table
 * of b, c), hertz (Fig. 2), linear (Figs. 3, 4), rose (Fig. 5), stiffness
 * (Voigt constants or matrices, K_N != K_T).  Options, columns and
 * printing only; the physics is in lib/moduli/moduli.c and
 * lib/moduli/hertz_integrals.c.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_moduli.h>

typedef enum {
  MODE_NONE = -1,
  MODE_INTEGRALS,
  MODE_HERTZ,
  MODE_LINEAR,
  MODE_ROSE,
  MODE_STIFFNESS
} mode_t_;

static const char *const mode_names[]
    = { "integrals", "hertz", "linear", "rose", "stiffness" };

typedef struct {
  mode_t_ mode;
  gn_hertz_method method;
  double tol;
  long order;
  double *gamma; /* --gamma */
  size_t ngamma;
  double *eps; /* --eps */
  size_t neps;
  const char *path; /* --path */
  double delta0, kratio, khat, nu;
  int exact, kt_only, matrix, have_state, have_legendre;
  unsigned given;     /* G_* bits of the options on the command line */
  double legendre[3]; /* --legendre e2,e4,e6 */
  double state_b, state_c;
  long points;
  gn_moduli_model model;
  char **inputs;
  int ninputs;
  cli_output out;
} moduli_opts;

enum {
  OPT_TOL = CLI_OPT_FIRST_FREE,
  OPT_ORDER,
  OPT_PATH,
  OPT_DELTA0,
  OPT_EXACT,
  OPT_MODEL,
  OPT_STATE,
  OPT_KHAT,
  OPT_NU,
  OPT_KTONLY,
  OPT_MATRIX,
  OPT_LEGENDRE
};

static const struct option longopts[]
    = { { "method", required_argument, NULL, 'm' },
        { "tol", required_argument, NULL, OPT_TOL },
        { "order", required_argument, NULL, OPT_ORDER },
        { "gamma", required_argument, NULL, 'g' },
        { "path", required_argument, NULL, OPT_PATH },
        { "delta0", required_argument, NULL, OPT_DELTA0 },
        { "kratio", required_argument, NULL, 'k' },
        { "eps", required_argument, NULL, 'e' },
        { "exact", no_argument, NULL, OPT_EXACT },
        { "points", required_argument, NULL, 'n' },
        { "model", required_argument, NULL, OPT_MODEL },
        { "state", required_argument, NULL, OPT_STATE },
        { "khat", required_argument, NULL, OPT_KHAT },
        { "nu", required_argument, NULL, OPT_NU },
        { "kt-only", no_argument, NULL, OPT_KTONLY },
        { "matrix", no_argument, NULL, OPT_MATRIX },
        { "legendre", required_argument, NULL, OPT_LEGENDRE },
        CLI_OUTPUT_LONGOPTS,
        { NULL, 0, NULL, 0 } };

static int
usage(void)
{
  printf(
      "Usage: granum moduli MODE [OPTIONS] [FILE...]\n"
      "granum moduli: effective moduli of an aggregate of spheres with Hertz\n"
      "or linear contacts (la-ragione-2016): the integrals I1, I2 (Eqs. 16,\n"
      "17) on the whole (b, c) plane, the normalised shear moduli along the\n"
      "loading path (Figs. 2-4), rose diagrams (Fig. 5) and the full\n"
      "transversely isotropic stiffness.\n"
      "\n"
      "Modes:\n"
      "  integrals   read tables with columns b, c (FILE '-' or none: stdin);\n"
      "              write b c I1 I2 I1_err I2_err status\n"
      "  hertz       Hertz model along Eq. 32 (or --path): gamma delta b c I1\n"
      "              I2 A1212_G A1313_G (Eqs. 9, 16, 17, 33, 34)\n"
      "  linear      linear model: eps B1212_G B1313_G F11 F33 FD (Eqs. 35,\n"
      "              36, 38)\n"
      "  rose        contact density of Eq. 21, one block per eps: eps theta\n"
      "              f r x z\n"
      "  stiffness   Voigt constants C11 C33 C13 C44 C66 C12 (per unit a),\n"
      "              with K_N/K_T from nu (Eqs. 5-7); --matrix: 6x6 blocks\n"
      "\n"
      "An option the mode (or method, model) does not use is a usage error.\n"
      "\n"
      "Integrals (b, c must be finite):\n"
      "  -m, --method NAME      auto, paper (Appendix C), closed, series, "
      "quad\n"
      "                         (GSL QAG/QAGS), gauss (GSL Gauss-Legendre)\n"
      "                         [auto]\n"
      "      --tol TOL          relative tolerance of -m quad, in (0, 1) "
      "[1e-12]\n"
      "      --order N          order of -m gauss, even >= 4 [32]\n"
      "Loading (hertz, stiffness):\n"
      "  -g, --gamma LIST       gamma/Delta0 values, list or lo:hi:step\n"
      "                         [0:0.6:0.01; stiffness: 0.2]\n"
      "      --path FILE        a table with columns gamma, delta "
      "(gamma/Delta0,\n"
      "                         Delta/Delta0) replacing Eq. 32 (hertz)\n"
      "      --delta0 D0        initial volume strain Delta0 > 0 (also linear\n"
      "                         stiffness) [1]\n"
      "  -k, --kratio K         k-hat/k0 of Eqs. 33-36 (hertz, linear) [1]\n"
      "Anisotropy (linear, rose, stiffness):\n"
      "  -e, --eps LIST         strength of anisotropy eps of Eq. 21, "
      "|eps|<=1\n"
      "                         [linear: 0:0.15:0.01; rose: 0,0.05,0.1,0.15;\n"
      "                         stiffness: 0.1]\n"
      "      --exact            linear: B1313_G exact in eps, not first order\n"
      "  -n, --points N         rose: angles from 0 to 2 pi per diagram [73]\n"
      "Stiffness:\n"
      "      --model NAME       hertz or linear [hertz; linear with "
      "--legendre\n"
      "                         unless --gamma or --state is given]\n"
      "      --state B,C        Hertz state (b, c) itself instead of --gamma\n"
      "                         (and --delta0)\n"
      "      --khat K           coordination number k-hat [6]\n"
      "      --nu NU            Poisson ratio of the grains: K_N/K_T =\n"
      "                         (2-nu)/(2(1-nu)) [0.2]\n"
      "      --kt-only          K_N = K_T (the paper's approximation)\n"
      "      --matrix           print the 6x6 Voigt matrix of each state\n"
      "      --legendre E2,E4,E6  contact density 1 + E2 Y2 + E4 Y4 + E6 Y6\n"
      "                         (imole-2014 Eq. 25) instead of Eq. 21; with\n"
      "                         --model hertz (needs --gamma or --state) both\n"
      "                         anisotropies at once\n"
      "Output:\n" CLI_OUTPUT_HELP);
  return CLI_EXIT_OK;
}

static void
opts_free(moduli_opts *o)
{
  free(o->gamma);
  free(o->eps);
}

/* The options a mode uses (bits of moduli_opts.given); any other is a
 * usage error rather than silently ignored. */
enum {
  G_METHOD = 1 << 0,
  G_TOL = 1 << 1,
  G_ORDER = 1 << 2,
  G_GAMMA = 1 << 3,
  G_PATH = 1 << 4,
  G_DELTA0 = 1 << 5,
  G_KRATIO = 1 << 6,
  G_EPS = 1 << 7,
  G_EXACT = 1 << 8,
  G_POINTS = 1 << 9,
  G_MODEL = 1 << 10,
  G_STATE = 1 << 11,
  G_KHAT = 1 << 12,
  G_NU = 1 << 13,
  G_KTONLY = 1 << 14,
  G_MATRIX = 1 << 15,
  G_LEGENDRE = 1 << 16
};
static const struct {
  unsigned bit;
  const char *name;
} given_names[] = { { G_METHOD, "--method" },    { G_TOL, "--tol" },
                    { G_ORDER, "--order" },      { G_GAMMA, "--gamma" },
                    { G_PATH, "--path" },        { G_DELTA0, "--delta0" },
                    { G_KRATIO, "--kratio" },    { G_EPS, "--eps" },
                    { G_EXACT, "--exact" },      { G_POINTS, "--points" },
                    { G_MODEL, "--model" },      { G_STATE, "--state" },
                    { G_KHAT, "--khat" },        { G_NU, "--nu" },
                    { G_KTONLY, "--kt-only" },   { G_MATRIX, "--matrix" },
                    { G_LEGENDRE, "--legendre" } };
static const unsigned mode_uses[]
    = { G_METHOD | G_TOL | G_ORDER,             /* integrals */
        G_GAMMA | G_PATH | G_DELTA0 | G_KRATIO, /* hertz */
        G_EPS | G_EXACT | G_KRATIO,             /* linear */
        G_EPS | G_POINTS,                       /* rose */
        G_MODEL | G_GAMMA | G_STATE | G_DELTA0 | G_EPS | G_KHAT | G_NU
            | G_KTONLY | G_MATRIX | G_LEGENDRE }; /* stiffness */

static unsigned
given_bit(int opt)
{
  switch (opt) {
  case 'm':
    return G_METHOD;
  case OPT_TOL:
    return G_TOL;
  case OPT_ORDER:
    return G_ORDER;
  case 'g':
    return G_GAMMA;
  case OPT_PATH:
    return G_PATH;
  case OPT_DELTA0:
    return G_DELTA0;
  case 'k':
    return G_KRATIO;
  case 'e':
    return G_EPS;
  case OPT_EXACT:
    return G_EXACT;
  case 'n':
    return G_POINTS;
  case OPT_MODEL:
    return G_MODEL;
  case OPT_STATE:
    return G_STATE;
  case OPT_KHAT:
    return G_KHAT;
  case OPT_NU:
    return G_NU;
  case OPT_KTONLY:
    return G_KTONLY;
  case OPT_MATRIX:
    return G_MATRIX;
  case OPT_LEGENDRE:
    return G_LEGENDRE;
  default:
    return 0;
  }
}

/* Options given together that exclude each other, or that the chosen
 * method or model does not use. */
static void
check_given(cli_ctx *c, const moduli_opts *o)
{
  unsigned g = o->given;
  for (size_t k = 0; k < sizeof given_names / sizeof *given_names; k++)
    if ((g & given_names[k].bit) && !(mode_uses[o->mode] & given_names[k].bit))
      cli_usage(c, "%s is not an option of mode %s", given_names[k].name,
                mode_names[o->mode]);
  g &= mode_uses[o->mode];
  if ((g & G_TOL) && o->method != GN_HERTZ_METHOD_QUAD)
    cli_usage(c, "--tol is for --method quad");
  if ((g & G_ORDER) && o->method != GN_HERTZ_METHOD_GAUSS)
    cli_usage(c, "--order is for --method gauss");
  if ((g & G_PATH) && (g & G_GAMMA))
    cli_usage(c, "--path and --gamma exclude each other");
  if ((g & G_STATE) && (g & G_GAMMA))
    cli_usage(c, "--state and --gamma exclude each other");
  if ((g & G_NU) && (g & G_KTONLY))
    cli_usage(c, "--nu and --kt-only exclude each other");
  if ((g & G_LEGENDRE) && (g & G_EPS))
    cli_usage(c, "--legendre and --eps exclude each other");
  if (o->mode == MODE_STIFFNESS && o->model == GN_MODULI_MODEL_LINEAR
      && (g & (G_GAMMA | G_STATE)))
    cli_usage(c, "%s is for --model hertz",
              g & G_GAMMA ? "--gamma" : "--state");
  if (o->mode == MODE_STIFFNESS && o->model == GN_MODULI_MODEL_HERTZ
      && (g & G_EPS))
    cli_usage(c, "--eps is for --model linear (with --model hertz, "
                 "--legendre gives the density)");
  if (o->mode == MODE_STIFFNESS && o->model == GN_MODULI_MODEL_HERTZ
      && (g & G_LEGENDRE) && !(g & (G_GAMMA | G_STATE)))
    cli_usage(c, "--legendre with --model hertz needs the Hertz state: give "
                 "--gamma or --state (or --model linear for the fabric "
                 "alone)");
  if (o->mode == MODE_STIFFNESS && o->model == GN_MODULI_MODEL_HERTZ
      && (g & G_STATE) && (g & G_DELTA0))
    cli_usage(c, "--delta0 is not used with --state");
}

static int
parse(cli_ctx *c, moduli_opts *o, int argc, char **argv, int *done)
{
  *done = 0;
  memset(o, 0, sizeof *o);
  o->mode = MODE_NONE;
  o->method = GN_HERTZ_METHOD_AUTO;
  o->tol = 1e-12;
  o->order = 32;
  o->delta0 = 1;
  o->kratio = 1;
  o->khat = 6;
  o->nu = 0.2;
  o->points = 73;
  o->model = GN_MODULI_MODEL_HERTZ;
  cli_output_init(&o->out);
  int opt;
  optind = 1;
  while ((opt = cli_getopt(c, argc, argv, ":m:g:k:e:n:o:hV", longopts)) != -1) {
    if (cli_output_option(c, &o->out, opt, optarg))
      continue;
    o->given |= given_bit(opt);
    switch (opt) {
    case 'h':
      *done = 1;
      return usage();
    case 'V':
      *done = 1;
      return cli_version(c);
    case 'm':
      if (gn_hertz_method_parse(optarg, &o->method) != GN_OK)
        CLI_USAGE_ENUM(c, "--method", optarg, "", gn_hertz_method_name);
      break;
    case OPT_TOL:
      if (cli_option_double(c, "tol", optarg, CLI_POSITIVE, &o->tol) == 0
          && !(o->tol < 1))
        cli_usage(c, "--tol: '%s' is not a number in (0, 1)", optarg);
      break;
    case OPT_ORDER:
      if (cli_parse_long(optarg, &o->order) != 0 || o->order < 4 || o->order % 2
          || o->order > 100000)
        cli_usage(c, "--order: '%s' is not an even number >= 4", optarg);
      break;
    case 'g':
      cli_option_doubles(c, "gamma", optarg, CLI_REAL, &o->gamma, &o->ngamma);
      break;
    case OPT_PATH:
      o->path = optarg;
      break;
    case OPT_DELTA0:
      cli_option_double(c, "delta0", optarg, CLI_POSITIVE, &o->delta0);
      break;
    case 'k':
      cli_option_double(c, "kratio", optarg, CLI_POSITIVE, &o->kratio);
      break;
    case 'e':
      cli_option_doubles(c, "eps", optarg, CLI_REAL, &o->eps, &o->neps);
      for (size_t k = 0; k < o->neps; k++)
        if (!(fabs(o->eps[k]) <= 1)) {
          cli_usage(c, "--eps: %g is outside [-1, 1] (Eq. 21 needs f >= 0)",
                    o->eps[k]);
          break;
        }
      break;
    case OPT_EXACT:
      o->exact = 1;
      break;
    case 'n':
      cli_option_long(c, "points", optarg, 2, 1000000, &o->points);
      break;
    case OPT_MODEL:
      switch (
          cli_option_pick(c, "model", optarg,
                          (const char *const[]){ "hertz", "linear", NULL })) {
      case 0:
        o->model = GN_MODULI_MODEL_HERTZ;
        break;
      case 1:
        o->model = GN_MODULI_MODEL_LINEAR;
        break;
      }
      break;
    case OPT_STATE: {
      double *v = NULL;
      size_t n = 0;
      if (cli_parse_doubles(optarg, &v, &n) != 0 || n != 2 || !isfinite(v[0])
          || !isfinite(v[1]))
        cli_usage(c, "--state: '%s' is not two numbers B,C", optarg);
      else {
        o->state_b = v[0];
        o->state_c = v[1];
        o->have_state = 1;
      }
      free(v);
      break;
    }
    case OPT_KHAT:
      cli_option_double(c, "khat", optarg, CLI_POSITIVE, &o->khat);
      break;
    case OPT_NU:
      if (cli_parse_double(optarg, &o->nu) != 0 || !(o->nu > -1)
          || !(o->nu < 1))
        cli_usage(c, "--nu: '%s' is not a number in (-1, 1)", optarg);
      break;
    case OPT_KTONLY:
      o->kt_only = 1;
      break;
    case OPT_MATRIX:
      o->matrix = 1;
      break;
    case OPT_LEGENDRE: {
      double *v = NULL;
      size_t n = 0;
      if (cli_option_doubles(c, "legendre", optarg, CLI_REAL, &v, &n) != 0)
        ; /* reported */
      else if (n < 1 || n > 3)
        cli_usage(c,
                  "--legendre: '%s' is not one to three numbers "
                  "E2[,E4[,E6]]",
                  optarg);
      else {
        o->legendre[0] = o->legendre[1] = o->legendre[2] = 0;
        for (size_t k = 0; k < n; k++)
          o->legendre[k] = v[k];
        o->have_legendre = 1;
      }
      free(v);
      break;
    }
    }
  }
  /* Eq. 32 must give a finite state at every gamma (|gamma| ~ 1e154 and
   * beyond overflow Delta/Delta0 = 1 - 0.8 gamma^2) */
  for (size_t k = 0; k < o->ngamma; k++) {
    double d, b, cc, d1, b1, c1;
    gn_moduli_path_eq32(o->gamma[k], o->delta0, &d, &b, &cc);
    gn_moduli_path_eq32(o->gamma[k], 1, &d1, &b1, &c1);
    if (!isfinite(d) || !isfinite(b) || !isfinite(cc) || !isfinite(d1)
        || !isfinite(b1) || !isfinite(c1)) {
      cli_usage(c,
                "--gamma: %g is outside the range of Eq. 32 (Delta/Delta0 = "
                "1 - 0.8 gamma^2 and b = Delta - 2 gamma overflow)",
                o->gamma[k]);
      break;
    }
  }
  if (optind < argc) {
    for (size_t k = 0; k < sizeof mode_names / sizeof *mode_names; k++)
      if (strcmp(argv[optind], mode_names[k]) == 0)
        o->mode = (mode_t_)k;
    if (o->mode == MODE_NONE)
      cli_usage(c,
                "'%s' is not a mode (integrals, hertz, linear, rose, "
                "stiffness)",
                argv[optind]);
    optind++;
  } else
    cli_usage(c, "no mode given (integrals, hertz, linear, rose, "
                 "stiffness)");
  o->inputs = argv + optind;
  o->ninputs = argc - optind;
  if (o->mode != MODE_INTEGRALS && o->mode != MODE_NONE && o->ninputs > 0)
    cli_usage(c, "mode %s takes no FILE arguments ('%s')", mode_names[o->mode],
              o->inputs[0]);
  /* a measured fabric (--legendre) alone is the linear model's: the
   * Hertz default would add gamma/Delta0 = 0.2 of a strain nobody gave */
  if (o->mode == MODE_STIFFNESS && o->have_legendre && !(o->given & G_MODEL)
      && !(o->given & (G_GAMMA | G_STATE)))
    o->model = GN_MODULI_MODEL_LINEAR;
  if (o->mode != MODE_NONE)
    check_given(c, o);
  return CLI_EXIT_OK;
}

/* The values of a list option, or when it was not given (v NULL) its default
 * 0, 0.01, ..., 0.01 (n - 1) in def[n]; *count their number. */
static const double *
list_or_steps(const double *v, size_t nv, double *def, size_t n, size_t *count)
{
  if (v) {
    *count = nv;
    return v;
  }
  for (size_t k = 0; k < n; k++)
    def[k] = (double)k * 0.01;
  *count = n;
  return def;
}

/* ---- integrals ---------------------------------------------------------*/
static int
run_integrals(const cli_ctx *c, const moduli_opts *o)
{
  static const char *const cols[]
      = { "b", "c", "I1", "I2", "I1_err", "I2_err", "status" };
  gn_hertz_workspace *ws = gn_hertz_workspace_alloc((size_t)o->order);
  if (!ws) {
    cli_error(c, "out of memory");
    return CLI_EXIT_INPUT;
  }
  gn_table_writer *w = cli_table_open(c, &o->out);
  if (!w) {
    gn_hertz_workspace_free(&ws);
    return CLI_EXIT_INPUT;
  }
  gn_table_comment(w, "method: %s%s", gn_hertz_method_name(o->method),
                   o->method == GN_HERTZ_METHOD_QUAD ? " (GSL QAG/QAGS)"
                   : o->method == GN_HERTZ_METHOD_GAUSS
                       ? " (GSL Gauss-Legendre)"
                       : "");
  if (o->method == GN_HERTZ_METHOD_QUAD)
    gn_table_comment(w, "tol: %g", o->tol);
  if (o->method == GN_HERTZ_METHOD_GAUSS)
    gn_table_comment(w, "order: %ld", o->order);
  gn_table_comment(w, "units: b=1 c=1 (strains) I1, I2 = sqrt(strain)");
  gn_table_columns(w, 7, cols);
  int status = CLI_EXIT_OK;
  long nfail = 0;
  int nin = o->ninputs ? o->ninputs : 1;
  for (int f = 0; f < nin && status == CLI_EXIT_OK; f++) {
    const char *path = o->ninputs ? o->inputs[f] : "-";
    const char *label = strcmp(path, "-") == 0 ? "(stdin)" : path;
    gn_table_reader *r;
    gn_errctx e;
    gn_errctx_clear(&e);
    if (cli_table_reader_open(c, &r, path, label) != GN_OK) {
      status = CLI_EXIT_INPUT;
      break;
    }
    long kb = cli_find_column(c, r, label, "b", "columns needed: b, c");
    long kc = kb < 0
                  ? -1
                  : cli_find_column(c, r, label, "c", "columns needed: b, c");
    if (kb < 0 || kc < 0) {
      gn_table_reader_close(&r);
      status = CLI_EXIT_INPUT;
      break;
    }
    double *row = malloc(gn_table_reader_ncols(r) * sizeof *row);
    if (!row) {
      cli_error(c, "out of memory");
      gn_table_reader_close(&r);
      status = CLI_EXIT_INPUT;
      break;
    }
    int rs;
    while ((rs = gn_table_reader_next(r, row, &e)) == GN_OK) {
      if (!isfinite(row[kb]) || !isfinite(row[kc])) {
        /* (the library has limits for infinite b, c; a table of strains
         * with nan or inf in it is a broken table) */
        gn_error_set(&e, GN_EFORMAT, label, gn_table_reader_line(r),
                     "b=%g c=%g: b and c must be finite strains", row[kb],
                     row[kc]);
        rs = GN_EFORMAT;
        break;
      }
      gn_result i1, i2;
      int st = gn_hertz_integrals_method_e(row[kb], row[kc], o->method, o->tol,
                                           ws, &i1, &i2);
      if (st != GN_OK && st != GN_EDOM) {
        if (nfail < 5) {
          gn_errctx m;
          gn_error_set(&m, st, label, gn_table_reader_line(r), "b=%g c=%g: %s",
                       row[kb], row[kc], gn_strerror(st));
          cli_input_error(c, &m);
        }
        nfail++;
      }
      const double v[7]
          = { row[kb], row[kc], i1.val, i2.val, i1.err, i2.err, (double)st };
      if (gn_table_row(w, 7, v) != GN_OK)
        break;
    }
    if (rs != GN_EOF && rs != GN_OK) {
      cli_input_error(c, &e);
      status = CLI_EXIT_INPUT;
    }
    free(row);
    gn_table_reader_close(&r);
  }
  gn_hertz_workspace_free(&ws);
  status = cli_table_close(c, &w, status);
  if (status == CLI_EXIT_OK && nfail) {
    cli_error(c,
              "%ld row(s) with a numerical failure (see the status "
              "column)",
              nfail);
    status = CLI_EXIT_NUMERIC;
  }
  return status;
}

/* ---- hertz -------------------------------------------------------------*/
static int
hertz_row(gn_table_writer *w, const moduli_opts *o, double g, double dn)
{
  double d0 = o->delta0, b = d0 * (dn - 2 * g), cc = 6 * g * d0;
  if (!isfinite(b) || !isfinite(cc))
    return GN_ERANGE; /* finite input, b or c overflows: not a state */
  gn_result i1, i2, a12, a13;
  int st = gn_hertz_integrals_e(b, cc, &i1, &i2);
  if (st == GN_OK)
    st = gn_moduli_hertz_normalised(b, cc, d0, o->kratio, &a12, &a13);
  if (st != GN_OK)
    return st;
  const double v[8] = { g, dn, b, cc, i1.val, i2.val, a12.val, a13.val };
  for (int k = 0; k < 8; k++)
    if (!isfinite(v[k]))
      return GN_ERANGE;
  return gn_table_row(w, 8, v);
}

static int
run_hertz(const cli_ctx *c, const moduli_opts *o)
{
  static const char *const cols[]
      = { "gamma", "delta", "b", "c", "I1", "I2", "A1212_G", "A1313_G" };
  gn_table_reader *r = NULL;
  long kg = -1, kd = -1;
  gn_errctx e;
  gn_errctx_clear(&e);
  if (o->path) {
    if (cli_table_reader_open(c, &r, o->path, NULL) != GN_OK)
      return CLI_EXIT_INPUT;
    const char *hint = "columns needed: gamma, delta";
    kg = cli_find_column(c, r, o->path, "gamma", hint);
    kd = kg < 0 ? -1 : cli_find_column(c, r, o->path, "delta", hint);
    if (kg < 0 || kd < 0) {
      gn_table_reader_close(&r);
      return CLI_EXIT_INPUT;
    }
  }
  gn_table_writer *w = cli_table_open(c, &o->out);
  if (!w) {
    gn_table_reader_close(&r);
    return CLI_EXIT_INPUT;
  }
  if (o->path)
    gn_table_comment(w,
                     "path: %s (gamma = gamma/Delta0, delta = "
                     "Delta/Delta0)",
                     o->path);
  else
    gn_table_comment(w, "path: Eq. 32, Delta/Delta0 = 1 - 0.8 "
                        "(gamma/Delta0)^2");
  gn_table_comment(w, "Delta0: %.17g  khat/k0: %.17g", o->delta0, o->kratio);
  gn_table_comment(w, "b = Delta - 2 gamma, c = 6 gamma (Eq. 9); I1, I2 "
                      "by method auto");
  gn_table_comment(w, "units: gamma=Delta0 delta=Delta0 b=1 c=1 "
                      "I1=sqrt(strain) I2=sqrt(strain) A1212_G=1 A1313_G=1");
  gn_table_columns(w, 8, cols);
  int status = CLI_EXIT_OK;
  if (r) {
    double *row = malloc(gn_table_reader_ncols(r) * sizeof *row);
    int rs = GN_ENOMEM;
    if (row) {
      while ((rs = gn_table_reader_next(r, row, &e)) == GN_OK) {
        if (!isfinite(row[kg]) || !isfinite(row[kd])) {
          gn_error_set(&e, GN_EFORMAT, o->path, gn_table_reader_line(r),
                       "gamma=%g delta=%g: not a finite state", row[kg],
                       row[kd]);
          rs = GN_EFORMAT;
          break;
        }
        int st = hertz_row(w, o, row[kg], row[kd]);
        if (st != GN_OK) {
          gn_error_set(&e, st, o->path, gn_table_reader_line(r),
                       "gamma=%g delta=%g: %s", row[kg], row[kd],
                       gn_strerror(st));
          rs = st;
          break;
        }
      }
    }
    if (rs != GN_EOF) {
      if (rs == GN_ENOMEM)
        cli_error(c, "out of memory");
      else
        cli_input_error(c, &e);
      status = cli_exit_status(rs); /* input 1, no finite moduli 3 */
    }
    free(row);
    gn_table_reader_close(&r);
  } else {
    double def[61];
    size_t n;
    const double *g = list_or_steps(o->gamma, o->ngamma, def, 61, &n);
    for (size_t k = 0; k < n; k++) {
      double dn, bb, cc; /* Eq. 32 with Delta0 = 1: dn = Delta/Delta0 */
      gn_moduli_path_eq32(g[k], 1, &dn, &bb, &cc);
      int st = hertz_row(w, o, g[k], dn);
      if (st != GN_OK) {
        cli_error(c, "gamma=%g: %s", g[k], gn_strerror(st));
        status = cli_exit_status(st);
        break;
      }
    }
  }
  return cli_table_close(c, &w, status);
}

/* ---- linear ------------------------------------------------------------*/
static int
run_linear(const cli_ctx *c, const moduli_opts *o)
{
  static const char *const cols[]
      = { "eps", "B1212_G", "B1313_G", "F11", "F33", "FD" };
  gn_table_writer *w = cli_table_open(c, &o->out);
  if (!w)
    return CLI_EXIT_INPUT;
  gn_table_comment(w, "khat/k0: %.17g  B1313_G: %s", o->kratio,
                   o->exact ? "exact in eps" : "Eq. 36 (first order)");
  gn_table_comment(w, "units: all columns 1");
  gn_table_columns(w, 6, cols);
  double def[16];
  size_t n;
  const double *e = list_or_steps(o->eps, o->neps, def, 16, &n);
  for (size_t k = 0; k < n; k++) {
    double b12, b13, f11, f33, fd;
    gn_moduli_linear_normalised(e[k], o->kratio, o->exact, &b12, &b13);
    gn_moduli_fabric(e[k], &f11, &f33, &fd);
    const double v[6] = { e[k], b12, b13, f11, f33, fd };
    if (gn_table_row(w, 6, v) != GN_OK)
      break;
  }
  return cli_table_close(c, &w, CLI_EXIT_OK);
}

/* ---- rose --------------------------------------------------------------*/
static int
run_rose(const cli_ctx *c, const moduli_opts *o)
{
  static const char *const cols[] = { "eps", "theta", "f", "r", "x", "z" };
  gn_table_writer *w = cli_table_open(c, &o->out);
  if (!w)
    return CLI_EXIT_INPUT;
  gn_table_comment(w, "f = contact density / khat (Eq. 21), r = 4 pi f, "
                      "x = r sin(theta), z = r cos(theta)");
  gn_table_comment(w, "units: eps=1 theta=rad f=1/sr r=1 x=1 z=1");
  gn_table_columns(w, 6, cols);
  static const double def[] = { 0, 0.05, 0.1, 0.15 };
  const double *e = o->eps ? o->eps : def;
  size_t n = o->eps ? o->neps : 4;
  for (size_t k = 0; k < n; k++) {
    gn_table_block(w, "eps = %g", e[k]);
    for (long j = 0; j < o->points; j++) {
      double th = 2 * M_PI * (double)j / (double)(o->points - 1);
      double f = gn_moduli_density(e[k], th), r = 4 * M_PI * f;
      const double v[6] = { e[k], th, f, r, r * sin(th), r * cos(th) };
      gn_table_row(w, 6, v);
    }
  }
  return cli_table_close(c, &w, CLI_EXIT_OK);
}

/* ---- stiffness ---------------------------------------------------------*/
static int
run_stiffness(const cli_ctx *c, const moduli_opts *o)
{
  static const char *const cols[]
      = { "gamma", "b",   "c",   "eps", "khat", "kn_kt",
          "C11",   "C33", "C13", "C44", "C66",  "C12" };
  static const char *const mcols[]
      = { "i", "C1", "C2", "C3", "C4", "C5", "C6" };
  gn_table_writer *w = cli_table_open(c, &o->out);
  if (!w)
    return CLI_EXIT_INPUT;
  double ratio = o->kt_only ? 1.0 : gn_moduli_kn_kt(o->nu);
  gn_table_comment(w, "model: %s  khat: %.17g  K_N/K_T: %.17g (%s)",
                   o->model == GN_MODULI_MODEL_HERTZ ? "hertz" : "linear",
                   o->khat, ratio,
                   o->kt_only ? "--kt-only" : "Eqs. 6-7 from --nu");
  if (o->model == GN_MODULI_MODEL_LINEAR || !o->have_state)
    gn_table_comment(w, "Delta0: %.17g", o->delta0);
  if (o->have_legendre)
    gn_table_comment(w,
                     "density: 1 + %.17g Y2 + %.17g Y4 + %.17g Y6 "
                     "(imole-2014 Eq. 25; eps column = E2)",
                     o->legendre[0], o->legendre[1], o->legendre[2]);
  gn_table_comment(w, "units: stiffness per unit a = n mu d^3/(sqrt(3) "
                      "(2 - nu)) (Eq. 13); Voigt order 11 22 33 23 13 12");
  if (!o->matrix)
    gn_table_columns(w, 12, cols);
  static const double defg[] = { 0.2 }, defe[] = { 0.1 };
  const double *list;
  size_t n;
  if (o->model == GN_MODULI_MODEL_HERTZ) {
    list = o->have_state ? NULL : (o->gamma ? o->gamma : defg);
    n = o->have_state ? 1 : (o->gamma ? o->ngamma : 1);
  } else if (o->have_legendre) {
    list = o->legendre;
    n = 1;
  } else {
    list = o->eps ? o->eps : defe;
    n = o->eps ? o->neps : 1;
  }
  int status = CLI_EXIT_OK;
  for (size_t k = 0; k < n; k++) {
    gn_moduli_stiffness_spec sp
        = { o->model, NAN, NAN, NAN, o->delta0, o->khat, ratio };
    double g = NAN;
    if (o->model == GN_MODULI_MODEL_HERTZ) {
      if (o->have_state) {
        sp.b = o->state_b;
        sp.c = o->state_c;
      } else {
        double d;
        g = list[k];
        gn_moduli_path_eq32(g, o->delta0, &d, &sp.b, &sp.c);
      }
    } else
      sp.eps = list[k];
    double C[3][3][3][3], V[6][6], c5[6];
    int st;
    if (o->have_legendre) {
      gn_moduli_general gg
          = { o->legendre[0], o->legendre[1],
              o->legendre[2], o->model == GN_MODULI_MODEL_HERTZ ? 0.5 : 0.0,
              sp.b,           sp.c,
              o->delta0,      o->khat,
              ratio };
      sp.eps = o->legendre[0];
      st = gn_moduli_general_tensor(&gg, C, NULL);
    } else
      st = gn_moduli_full_tensor(&sp, C);
    if (st != GN_OK) {
      cli_error(c, "stiffness: %s%s", gn_strerror(st),
                st == GN_EDOM ? " (the contact density is negative somewhere)"
                              : "");
      status = cli_exit_status(st);
      break;
    }
    gn_moduli_voigt(C, V);
    gn_moduli_voigt_ti(V, c5);
    if (o->matrix) {
      if (o->model == GN_MODULI_MODEL_HERTZ)
        gn_table_block(w, "hertz gamma=%g b=%.17g c=%.17g", g, sp.b, sp.c);
      else
        gn_table_block(w, "linear eps=%g", sp.eps);
      gn_table_columns(w, 7, mcols);
      for (int i = 0; i < 6; i++) {
        double v[7]
            = { i + 1, V[i][0], V[i][1], V[i][2], V[i][3], V[i][4], V[i][5] };
        gn_table_row(w, 7, v);
      }
    } else {
      const double v[12] = { g,     sp.b,  sp.c,  sp.eps, o->khat, ratio,
                             c5[0], c5[1], c5[2], c5[3],  c5[4],   c5[5] };
      gn_table_row(w, 12, v);
    }
  }
  return cli_table_close(c, &w, status);
}

int
main_moduli(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "moduli", argc, argv);
  moduli_opts o;
  int done;
  int rc = parse(&c, &o, argc, argv, &done);
  if (done || c.nerrors) {
    opts_free(&o);
    return done ? rc : cli_usage_exit(&c);
  }
  switch (o.mode) {
  case MODE_INTEGRALS:
    rc = run_integrals(&c, &o);
    break;
  case MODE_HERTZ:
    rc = run_hertz(&c, &o);
    break;
  case MODE_LINEAR:
    rc = run_linear(&c, &o);
    break;
  case MODE_ROSE:
    rc = run_rose(&c, &o);
    break;
  case MODE_STIFFNESS:
    rc = run_stiffness(&c, &o);
    break;
  default:
    rc = CLI_EXIT_USAGE;
    break;
  }
  opts_free(&o);
  return rc;
}
