/* granum-fit.c -- `granum fit`: fit a named law of kumar-2014 / the luding
 * slides to columns of a table, with parameter errors.  The fitting is in
 * lib/fit.c; here: options, reading columns by name, writing the result. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include <granum/gn_fit.h>
#include <granum/gn_table.h>

/* default columns of each law (the column names of `granum jam`) */
static const char *const def_x[GN_FIT_NLAWS]
    = { "nu", "nu", "nu", "w", "eps_dev", "nu" };
static const char *const def_y[GN_FIT_NLAWS]
    = { "p", "cstar", "phi_r", "nuc", "sdev", "sdevmax" };

typedef struct {
  int have_law;
  gn_fit_law law;
  const char *xcol, *ycol, *zcol, *scol;
  const char *fix, *free_list, *start;
  long maxiter;
  double max_rel_err; /* 1; INFINITY: no check */
  long curve;         /* 0: at the data points */
  int params_table;
  const char *input;
  cli_output out;
} opts;

enum {
  O_LAW = CLI_OPT_FIRST_FREE,
  O_X,
  O_Y,
  O_Z,
  O_SIGMA,
  O_FIX,
  O_FREE,
  O_START,
  O_MAXITER,
  O_MAXREL,
  O_CURVE,
  O_PTABLE
};

static const struct option longopts[]
    = { { "law", required_argument, NULL, 'l' },
        { "x", required_argument, NULL, 'x' },
        { "y", required_argument, NULL, 'y' },
        { "z", required_argument, NULL, 'z' },
        { "sigma", required_argument, NULL, 's' },
        { "fix", required_argument, NULL, O_FIX },
        { "free", required_argument, NULL, O_FREE },
        { "start", required_argument, NULL, O_START },
        { "maxiter", required_argument, NULL, O_MAXITER },
        { "max-rel-err", required_argument, NULL, O_MAXREL },
        { "curve", required_argument, NULL, O_CURVE },
        { "params-table", no_argument, NULL, O_PTABLE },
        CLI_OUTPUT_LONGOPTS,
        { NULL, 0, NULL, 0 } };

static void
help(void)
{
  printf(
      "Usage: granum fit --law LAW [OPTIONS] [FILE]\n"
      "granum fit: fit a law of kumar-2014 / the luding slides to columns of "
      "a\n"
      "table (FILE or stdin), with standard errors and chi2/dof.\n"
      "\n"
      "  -l, --law LAW          the law and its parameters (free by default "
      "*):\n"
      "                         pstar      p = p0 x (1 - gamma_p x) nu C/nuc, "
      "x = ln(nu/nuc)\n"
      "                                    (Eq. 10): nuc* p0* gamma_p*\n"
      "                         cstar      C* = C0 + C1 (nu/nuc - 1)^alpha "
      "(Eq. 12):\n"
      "                                    nuc C0=6 C1* alpha=0.6\n"
      "                         rattlers   phi_r = phi_c exp(-phi_v (nu/nuc - "
      "1)) (Eq. 13):\n"
      "                                    nuc phi_c* phi_v*\n"
      "                         nuc-w      Eq. 11: nuc0* nuc_inf*\n"
      "                         evolution  Q = Qmax - (Qmax - Q0) exp(-beta "
      "eps_dev)\n"
      "                                    (Eqs. 16, 17): Qmax* Q0* beta*\n"
      "                         qlaw       Q = Qmax + Qv exp(-alpha (nu/nuc - "
      "1)) (Eq. 18):\n"
      "                                    nuc Qmax* Qv* alpha*\n"
      "  -x, --x NAME           column of the abscissa [nu; w; eps_dev]\n"
      "  -y, --y NAME           column of the data [p cstar phi_r nuc sdev "
      "sdevmax]\n"
      "  -z, --z NAME           column of C for pstar [C]\n"
      "  -s, --sigma NAME       column of the standard deviations of y [none:\n"
      "                         errors from the scatter]\n"
      "      --fix N=V,...      hold parameters at values (e.g. nuc=0.6577)\n"
      "      --free N,...       fit these parameters too (e.g. alpha)\n"
      "      --start N=V,...    starting values of free parameters "
      "[automatic]\n"
      "      --maxiter N        iterations of the nonlinear solver [200]\n"
      "      --max-rel-err R    fail (exit 3) when a free parameter's "
      "standard\n"
      "                         error exceeds R x |value| (inf: never) [1]\n"
      "      --curve N          write the fitted law at N points over the "
      "data's\n"
      "                         x range instead of at the data points\n"
      "      --params-table     write one row of parameters and errors "
      "instead\n" CLI_OUTPUT_HELP "\n"
      "`man granum-fit` documents the laws, the output and the exit status.\n");
}

/* "a=1,b=2" -> values into o->value (and mask updates) */
static int
parse_assign(cli_ctx *c, const char *opt, const char *arg, gn_fit_law law,
             gn_fit_opts *fo, int fix)
{
  char **items;
  size_t n;
  if (cli_parse_names(arg, &items, &n) != 0) {
    cli_usage(c, "--%s: '%s' is not NAME=VALUE,...", opt, arg);
    return -1;
  }
  int rc = 0;
  for (size_t k = 0; k < n; k++) {
    char *eq = strchr(items[k], '=');
    double v;
    if (!eq) {
      cli_usage(c, "--%s: '%s' is not NAME=VALUE", opt, items[k]);
      rc = -1;
      continue;
    }
    *eq = '\0';
    int idx = gn_fit_law_parindex(law, items[k]);
    if (idx < 0) {
      cli_usage(c, "--%s: '%s' is not a parameter of %s", opt, items[k],
                gn_fit_law_name(law));
      rc = -1;
    } else if (cli_parse_double(eq + 1, &v) != 0 || !isfinite(v)) {
      cli_usage(c, "--%s: '%s' is not a number", opt, eq + 1);
      rc = -1;
    } else {
      fo->value[idx] = v;
      if (fix)
        fo->free_mask &= ~(1u << idx);
      else if (!((fo->free_mask >> idx) & 1u)) {
        cli_usage(c, "--start: '%s' is held; --free it first", items[k]);
        rc = -1;
      }
    }
  }
  cli_free_names(items, n);
  return rc;
}

static int
parse_free(cli_ctx *c, const char *arg, gn_fit_law law, gn_fit_opts *fo)
{
  char **items;
  size_t n;
  if (cli_parse_names(arg, &items, &n) != 0) {
    cli_usage(c, "--free: '%s' is not a list of names", arg);
    return -1;
  }
  int rc = 0;
  for (size_t k = 0; k < n; k++) {
    int idx = gn_fit_law_parindex(law, items[k]);
    if (idx < 0) {
      cli_usage(c, "--free: '%s' is not a parameter of %s", items[k],
                gn_fit_law_name(law));
      rc = -1;
    } else {
      fo->free_mask |= 1u << idx;
      fo->value[idx] = NAN; /* its default (C0 = 6, alpha = 0.6) is then
                               only a start if --start does not say */
    }
  }
  cli_free_names(items, n);
  return rc;
}

typedef struct {
  size_t n, cap;
  double *x, *y, *z, *s;
  long *line; /* input line of each point, for messages */
  size_t skipped;
} columns;

static int
push(columns *d, double x, double y, double z, double s, long line)
{
  if (d->n == d->cap) {
    size_t nc = d->cap ? 2 * d->cap : 256;
    double **arr[4] = { &d->x, &d->y, &d->z, &d->s };
    for (int k = 0; k < 4; k++) {
      double *a = realloc(*arr[k], nc * sizeof *a);
      if (!a)
        return -1; /* the arrays kept so far stay valid for columns_free */
      *arr[k] = a;
    }
    long *g = realloc(d->line, nc * sizeof *g);
    if (!g)
      return -1;
    d->line = g;
    d->cap = nc;
  }
  d->x[d->n] = x;
  d->y[d->n] = y;
  d->z[d->n] = z;
  d->s[d->n] = s;
  d->line[d->n] = line;
  d->n++;
  return 0;
}

static void
columns_free(columns *d)
{
  free(d->x);
  free(d->y);
  free(d->z);
  free(d->s);
  free(d->line);
}

/* read the named columns; rows with a missing value (nan) in them are
 * skipped and counted */
static int
read_columns(cli_ctx *c, const opts *o, const char *xn, const char *yn,
             const char *zn, const char *sn, columns *d)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_table_reader *r;
  const char *path = o->input ? o->input : "-";
  int st
      = cli_table_reader_open(c, &r, path, strcmp(path, "-") ? path : "stdin");
  if (st != GN_OK)
    return CLI_EXIT_INPUT;
  const char *names[4] = { xn, yn, zn, sn };
  static const char *const hints[4]
      = { "choose one with --x", "choose one with --y", "choose one with --z",
          NULL };
  long col[4] = { -1, -1, -1, -1 };
  for (int k = 0; k < 4; k++) {
    if (!names[k])
      continue;
    col[k] = cli_find_column(c, r, strcmp(path, "-") ? path : "stdin", names[k],
                             hints[k]);
    if (col[k] < 0) {
      gn_table_reader_close(&r);
      return CLI_EXIT_INPUT;
    }
  }
  size_t nc = gn_table_reader_ncols(r);
  double *row = malloc((nc ? nc : 1) * sizeof *row);
  if (!row) {
    gn_table_reader_close(&r);
    cli_error(c, "out of memory");
    return CLI_EXIT_INPUT;
  }
  int rc = CLI_EXIT_OK;
  while ((st = gn_table_reader_next(r, row, &e)) == GN_OK) {
    double v[4] = { NAN, NAN, 0.0, 1.0 };
    int miss = 0;
    for (int k = 0; k < 4; k++)
      if (col[k] >= 0) {
        v[k] = row[col[k]];
        miss |= isnan(v[k]);
      }
    if (miss) {
      d->skipped++;
      continue;
    }
    int bad = -1;
    for (int k = 0; k < 4 && bad < 0; k++)
      if (col[k] >= 0 && !isfinite(v[k]))
        bad = k;
    if (bad >= 0 || (col[3] >= 0 && !(v[3] > 0))) {
      if (bad >= 0)
        gn_error_set(&e, GN_EFORMAT, strcmp(path, "-") ? path : "stdin",
                     gn_table_reader_line(r), "column '%s': %g is not finite",
                     names[bad], v[bad]);
      else
        gn_error_set(&e, GN_EFORMAT, strcmp(path, "-") ? path : "stdin",
                     gn_table_reader_line(r),
                     "column '%s': the standard deviation %g is not > 0",
                     names[3], v[3]);
      cli_input_error(c, &e);
      rc = CLI_EXIT_INPUT;
      break;
    }
    if (push(d, v[0], v[1], v[2], v[3], gn_table_reader_line(r)) != 0) {
      cli_error(c, "out of memory");
      rc = CLI_EXIT_INPUT;
      break;
    }
  }
  if (rc == CLI_EXIT_OK && st != GN_EOF) {
    cli_input_error(c, &e);
    rc = CLI_EXIT_INPUT;
  }
  free(row);
  gn_table_reader_close(&r);
  return rc;
}

int
main_fit(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "fit", argc, argv);
  opts o;
  memset(&o, 0, sizeof o);
  o.maxiter = 200;
  o.max_rel_err = 1.0;
  cli_output_init(&o.out);
  int opt;
  optind = 1;
  while ((opt = cli_getopt(&c, argc, argv, ":l:x:y:z:s:o:hV", longopts))
         != -1) {
    if (cli_output_option(&c, &o.out, opt, optarg))
      continue;
    switch (opt) {
    case 'h':
      help();
      return CLI_EXIT_OK;
    case 'V':
      return cli_version(&c);
    case 'l':
      if (gn_fit_law_parse(optarg, &o.law) != GN_OK)
        CLI_USAGE_ENUM(&c, "--law", optarg, "", gn_fit_law_name);
      else
        o.have_law = 1;
      break;
    case 'x':
      o.xcol = optarg;
      break;
    case 'y':
      o.ycol = optarg;
      break;
    case 'z':
      o.zcol = optarg;
      break;
    case 's':
      o.scol = optarg;
      break;
    case O_FIX:
      o.fix = optarg;
      break;
    case O_FREE:
      o.free_list = optarg;
      break;
    case O_START:
      o.start = optarg;
      break;
    case O_MAXITER:
      cli_option_long(&c, "maxiter", optarg, 1, LONG_MAX, &o.maxiter);
      break;
    case O_MAXREL:
      if (strcasecmp(optarg, "inf") == 0)
        o.max_rel_err = INFINITY;
      else
        cli_option_double(&c, "max-rel-err", optarg, CLI_POSITIVE,
                          &o.max_rel_err);
      break;
    case O_CURVE:
      cli_option_long(&c, "curve", optarg, 2, 10000000, &o.curve);
      break;
    case O_PTABLE:
      o.params_table = 1;
      break;
    }
  }
  if (optind < argc)
    o.input = argv[optind++];
  if (optind < argc)
    cli_usage(&c, "more than one input file");
  if (!o.have_law)
    cli_usage(&c, "--law is required");
  gn_fit_opts fo;
  if (o.have_law) {
    gn_fit_opts_init(o.law, &fo);
    fo.maxiter = (size_t)o.maxiter;
    fo.max_rel_err = o.max_rel_err;
    if (o.free_list)
      parse_free(&c, o.free_list, o.law, &fo);
    if (o.fix)
      parse_assign(&c, "fix", o.fix, o.law, &fo, 1);
    if (o.start)
      parse_assign(&c, "start", o.start, o.law, &fo, 0);
    /* defaults kept as starting values when a parameter was freed */
    if (o.law == GN_FIT_LAW_CSTAR) {
      if (isnan(fo.value[1]) && !((fo.free_mask >> 1) & 1u))
        fo.value[1] = 6.0;
    }
    if (fo.free_mask == 0)
      cli_usage(&c, "no free parameter left");
    for (size_t k = 0; k < gn_fit_law_npar(o.law); k++)
      if (!((fo.free_mask >> k) & 1u) && isnan(fo.value[k]))
        cli_usage(&c,
                  "%s: parameter '%s' is held: give it with --fix %s=VALUE "
                  "or fit it with --free %s",
                  gn_fit_law_name(o.law), gn_fit_law_parname(o.law, k),
                  gn_fit_law_parname(o.law, k), gn_fit_law_parname(o.law, k));
    if (o.curve && o.law == GN_FIT_LAW_PSTAR)
      cli_usage(&c, "--curve: pstar needs C at each point; its curve is "
                    "written at the data points");
    if (o.zcol && o.law != GN_FIT_LAW_PSTAR)
      cli_usage(&c, "--z applies to pstar only");
  }
  if (o.curve && o.params_table)
    cli_usage(&c, "--curve and --params-table choose different outputs: "
                  "give one");
  if (c.nerrors)
    return cli_usage_exit(&c);

  const char *xn = o.xcol ? o.xcol : def_x[o.law];
  const char *yn = o.ycol ? o.ycol : def_y[o.law];
  const char *zn = o.law == GN_FIT_LAW_PSTAR ? (o.zcol ? o.zcol : "C") : NULL;
  columns d;
  memset(&d, 0, sizeof d);
  int status = read_columns(&c, &o, xn, yn, zn, o.scol, &d);
  if (status != CLI_EXIT_OK) {
    columns_free(&d);
    return status;
  }
  gn_fit_data fd = { d.n, d.x, d.y, zn ? d.z : NULL, o.scol ? d.s : NULL };
  gn_fit_result r;
  gn_errctx fe;
  int st = gn_fit(o.law, &fd, &fo, &r, &fe);
  const char *label = o.input && strcmp(o.input, "-") ? o.input : "stdin";
  if (st != GN_OK) {
    if (r.bad_point < d.n)
      cli_error(&c, "%s:%ld: %s fit: %s", label, d.line[r.bad_point],
                gn_fit_law_name(o.law), fe.msg);
    else if (d.skipped) /* say why there are so few: nan rows */
      cli_error(&c,
                "%s: %s fit failed (%zu points; %zu rows skipped for a "
                "missing value, nan, in %s%s%s%s%s%s%s): %s",
                label, gn_fit_law_name(o.law), d.n, d.skipped, xn, ", ", yn,
                zn ? ", " : "", zn ? zn : "", o.scol ? ", " : "",
                o.scol ? o.scol : "", fe.msg);
    else
      cli_error(&c, "%s: %s fit failed (%zu points): %s", label,
                gn_fit_law_name(o.law), d.n, fe.msg);
    columns_free(&d);
    return st == GN_EINVAL ? CLI_EXIT_INPUT : CLI_EXIT_NUMERIC;
  }
  gn_table_writer *w = cli_table_open(&c, &o.out);
  if (!w) {
    columns_free(&d);
    return CLI_EXIT_INPUT;
  }
  static const char *const eq[GN_FIT_NLAWS] = {
    "p = p0 x (1 - gamma_p x) nu C/nuc, x = ln(nu/nuc) = -eps_v (kumar-2014 "
    "Eq. 10)",
    "C* = C0 + C1 (nu/nuc - 1)^alpha (kumar-2014 Eq. 12)",
    "phi_r = phi_c exp(-phi_v (nu/nuc - 1)) (kumar-2014 Eq. 13)",
    "nuc = nuc_inf - (nuc_inf - nuc0) (3 w^-2 - 2 w^-3) (kumar-2014 Eq. 11)",
    "Q = Qmax - (Qmax - Q0) exp(-beta eps_dev) (kumar-2014 Eqs. 16, 17)",
    "Q = Qmax + Qv exp(-alpha (nu/nuc - 1)) (kumar-2014 Eq. 18)"
  };
  gn_table_comment(w, "input: %s", label);
  gn_table_comment(w, "law: %s: %s", gn_fit_law_name(o.law), eq[o.law]);
  gn_table_comment(w, "columns: x = %s, y = %s%s%s%s%s", xn, yn,
                   zn ? ", C = " : "", zn ? zn : "", o.scol ? ", sigma = " : "",
                   o.scol ? o.scol : "");
  gn_table_comment(w, "points: %zu used, %zu skipped (missing values)", d.n,
                   d.skipped);
  gn_table_comment(w, "method: %s; %s; %zu iterations", r.method,
                   r.weighted ? "weighted by 1/sigma^2, errors from sigma"
                              : "unweighted, errors scaled by chi2/dof",
                   r.iter);
  for (size_t k = 0; k < r.npar; k++) {
    int fr = (r.free_mask >> k) & 1u;
    if (fr)
      gn_table_comment(w, "param: %s = %.17g +- %.3g",
                       gn_fit_law_parname(o.law, k), r.par[k], r.err[k]);
    else
      gn_table_comment(w, "param: %s = %.17g (held)",
                       gn_fit_law_parname(o.law, k), r.par[k]);
  }
  gn_table_comment(w, "chi2 = %.6g, dof = %zu, chi2/dof = %.6g", r.chi2, r.dof,
                   r.chi2_dof);
  {
    /* at most 10 entries of ~40 characters */
    char cv[1024] = "";
    size_t len = 0;
    for (size_t j = 0; j < r.npar; j++)
      if ((r.free_mask >> j) & 1u)
        for (size_t k = j; k < r.npar; k++)
          if ((r.free_mask >> k) & 1u && len < sizeof cv) {
            int m = snprintf(cv + len, sizeof cv - len, " %s,%s=%.6g",
                             gn_fit_law_parname(o.law, j),
                             gn_fit_law_parname(o.law, k), r.cov[j][k]);
            if (m > 0)
              len += (size_t)m;
          }
    gn_table_comment(w, "covariance (free parameters):%s", cv);
  }
  if (o.params_table) {
    const char *cols[2 * GN_FIT_MAXPAR + 3];
    char names[GN_FIT_MAXPAR][32];
    size_t nc = 0;
    for (size_t k = 0; k < r.npar; k++) {
      cols[nc++] = gn_fit_law_parname(o.law, k);
      snprintf(names[k], sizeof names[k], "%s_err",
               gn_fit_law_parname(o.law, k));
      cols[nc++] = names[k];
    }
    cols[nc++] = "chi2";
    cols[nc++] = "dof";
    cols[nc++] = "chi2_dof";
    gn_table_columns(w, nc, cols);
    double row[2 * GN_FIT_MAXPAR + 3];
    size_t m = 0;
    for (size_t k = 0; k < r.npar; k++) {
      row[m++] = r.par[k];
      row[m++] = r.err[k];
    }
    row[m++] = r.chi2;
    row[m++] = (double)r.dof;
    row[m++] = r.chi2_dof;
    gn_table_row(w, m, row);
  } else if (o.curve) {
    const char *cols[2] = { xn, "fit" };
    gn_table_columns(w, 2, cols);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < d.n; i++) {
      lo = fmin(lo, d.x[i]);
      hi = fmax(hi, d.x[i]);
    }
    for (long k = 0; k < o.curve; k++) {
      double x = lo + (hi - lo) * (double)k / (double)(o.curve - 1), y;
      if (gn_fit_eval(&r, x, 0.0, &y) != GN_OK)
        y = NAN;
      double row[2] = { x, y };
      gn_table_row(w, 2, row);
    }
  } else {
    const char *cols[5];
    size_t nc = 0;
    cols[nc++] = xn;
    cols[nc++] = yn;
    if (zn)
      cols[nc++] = zn;
    cols[nc++] = "fit";
    cols[nc++] = "residual";
    gn_table_columns(w, nc, cols);
    for (size_t i = 0; i < d.n; i++) {
      double y;
      if (gn_fit_eval(&r, d.x[i], d.z[i], &y) != GN_OK)
        y = NAN;
      double row[5];
      size_t m = 0;
      row[m++] = d.x[i];
      row[m++] = d.y[i];
      if (zn)
        row[m++] = d.z[i];
      row[m++] = y;
      row[m++] = d.y[i] - y;
      gn_table_row(w, m, row);
    }
  }
  columns_free(&d);
  return cli_table_close(&c, &w, CLI_EXIT_OK);
}
