/* granum-poly.c -- `granum poly`: moments of a particle size distribution,
 * g3 by Eq. 8 (paper's and exact constants) and by the exact integral, the
 * mean coordination C of the solid-angle model, or C(r) (granum-poly(1)).
 * Options and printing only; the physics is in lib/poly.c. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_poly.h>

enum {
  DIST_UNIFORM,
  DIST_VOLUME,
  DIST_SURFACE,
  DIST_POWER,
  DIST_LOGNORMAL,
  DIST_MIXTURE,
  DIST_EMPIRICAL
};
static const char *const dist_names[]
    = { "uniform",   "volume",  "surface",   "power",
        "lognormal", "mixture", "empirical", NULL };

typedef struct {
  int dist;     /* DIST_* */
  int dist_set; /* --dist given */
  double mean;  /* --mean */
  int mean_set;
  double k; /* --power */
  int k_set;
  double *w; /* --w list */
  size_t nw;
  double *sigma; /* --sigma list */
  size_t nsigma;
  double *sizes; /* --sizes */
  size_t nsizes;
  double *fractions; /* --fractions */
  size_t nfractions;
  int by_volume;     /* --by volume */
  const char *radii; /* --radii FILE */
  const char *dump;  /* --dump FILE */
  cli_loop in;       /* its format (-F) */
  int in_set;
  const char *column; /* --column NAME */
  double cs;          /* --cs */
  double tol;         /* --tol */
  double *cr;         /* --cr LIST */
  size_t ncr;
  int cr_auto; /* --cr auto */
  cli_output out;
} poly_opts;

enum {
  OPT_DIST = CLI_OPT_FIRST_FREE,
  OPT_W,
  OPT_MEAN,
  OPT_POWER,
  OPT_SIGMA,
  OPT_SIZES,
  OPT_FRACTIONS,
  OPT_BY,
  OPT_RADII,
  OPT_COLUMN,
  OPT_CS,
  OPT_TOL,
  OPT_CR,
  OPT_DUMP
};

static const struct option longopts[]
    = { { "dist", required_argument, NULL, OPT_DIST },
        { "w", required_argument, NULL, OPT_W },
        { "mean", required_argument, NULL, OPT_MEAN },
        { "power", required_argument, NULL, OPT_POWER },
        { "sigma", required_argument, NULL, OPT_SIGMA },
        { "sizes", required_argument, NULL, OPT_SIZES },
        { "fractions", required_argument, NULL, OPT_FRACTIONS },
        { "by", required_argument, NULL, OPT_BY },
        { "radii", required_argument, NULL, OPT_RADII },
        { "column", required_argument, NULL, OPT_COLUMN },
        { "cs", required_argument, NULL, OPT_CS },
        { "tol", required_argument, NULL, OPT_TOL },
        { "cr", required_argument, NULL, OPT_CR },
        { "dump", required_argument, NULL, OPT_DUMP },
        CLI_INPUT_LONGOPTS,
        CLI_OUTPUT_LONGOPTS,
        { NULL, 0, NULL, 0 } };

static int
usage(void)
{
  printf(
      "Usage: granum poly [OPTIONS]\n"
      "granum poly: moments <r^n> of a size distribution, g3 by Eq. 8\n"
      "(kumar-2014) and by the exact integral (luding slides), and the\n"
      "coordination number C = 4 pi cs <1/Omega> or C(r) = 4 pi cs/Omega(r).\n"
      "\n"
      "Distribution:\n"
      "      --dist NAME        uniform (Eq. 7, flat in r), volume (flat in\n"
      "                         r^3), surface (flat in r^2), power (f ~ r^K),\n"
      "                         lognormal, mixture, empirical [uniform]\n"
      "      --w LIST           widths w = rmax/rmin >= 1, a list 1,1.5,2 or "
      "a\n"
      "                         range 1:5:0.5; inf allowed [1]\n"
      "      --mean R           mean radius <r> (uniform ... lognormal) [1]\n"
      "      --power K          exponent of --dist power (f ~ r^K) [0]\n"
      "      --sigma LIST       lognormal: standard deviations of ln r\n"
      "      --sizes LIST       mixture: the radii, e.g. 1,2 or 0.5,1,3\n"
      "      --fractions LIST   mixture: their fractions (any scale) [equal]\n"
      "      --by number|volume the fractions count particles or particle\n"
      "                         volume [number]\n"
      "      --radii FILE       empirical: a table of radii ('-': stdin)\n"
      "      --column NAME      the column of --radii [radius]\n"
      "      --dump FILE        empirical: the radii of the first snapshot of\n"
      "                         a DEM dump (granum-dump(5)), read "
      "with:\n");
  cli_input_help(stdout);
  printf(
      "Computation:\n"
      "      --cs CS            compacity (shielded surface fraction) [1]\n"
      "      --tol TOL          relative tolerance of the quadrature, from\n"
      "                         1.2e-14 to 0.1 [1e-10]\n"
      "      --cr LIST|auto     print C(r) at the radii LIST (or at 21 radii\n"
      "                         across the distribution) instead of g3\n"
      "Output:\n" CLI_OUTPUT_HELP);
  return CLI_EXIT_OK;
}

static void
opts_free(poly_opts *o)
{
  free(o->w);
  free(o->sigma);
  free(o->sizes);
  free(o->fractions);
  free(o->cr);
}

static int
parse(cli_ctx *c, poly_opts *o, int argc, char **argv)
{
  int opt;
  optind = 1;
  while ((opt = cli_getopt(c, argc, argv, ":o:hVF:", longopts)) != -1) {
    if (cli_output_option(c, &o->out, opt, optarg))
      continue;
    if (cli_input_option(c, &o->in.in, opt, optarg)) {
      o->in_set = 1;
      continue;
    }
    switch (opt) {
    case 'h':
      return usage() + 1;
    case 'V':
      return cli_version(c) + 1;
    case OPT_DIST: {
      int found = -1;
      for (int k = 0; dist_names[k]; k++)
        if (strcmp(optarg, dist_names[k]) == 0)
          found = k;
      if (found < 0)
        cli_usage(c,
                  "--dist: '%s' is not one of uniform volume surface "
                  "power lognormal mixture empirical",
                  optarg);
      else
        o->dist = found;
      o->dist_set = 1;
      break;
    }
    case OPT_W:
      /* "inf" is a number for strtod: w = inf is the w -> infinity limit */
      cli_option_doubles(c, "w", optarg, CLI_WIDTH, &o->w, &o->nw);
      break;
    case OPT_MEAN:
      cli_option_double(c, "mean", optarg, CLI_POSITIVE, &o->mean);
      o->mean_set = 1;
      break;
    case OPT_POWER:
      cli_option_double(c, "power", optarg, CLI_REAL, &o->k);
      o->k_set = 1;
      break;
    case OPT_SIGMA:
      cli_option_doubles(c, "sigma", optarg, CLI_NONNEG, &o->sigma, &o->nsigma);
      break;
    case OPT_SIZES:
      cli_option_doubles(c, "sizes", optarg, CLI_POSITIVE, &o->sizes,
                         &o->nsizes);
      break;
    case OPT_FRACTIONS:
      if (cli_option_doubles(c, "fractions", optarg, CLI_NONNEG, &o->fractions,
                             &o->nfractions)
          == 0) {
        size_t k = 0;
        while (k < o->nfractions && o->fractions[k] == 0)
          k++;
        if (k == o->nfractions)
          cli_usage(c, "--fractions: '%s': not every fraction may be 0",
                    optarg);
      }
      break;
    case OPT_BY:
      switch (cli_option_pick(
          c, "by", optarg, (const char *const[]){ "number", "volume", NULL })) {
      case 0:
        o->by_volume = 0;
        break;
      case 1:
        o->by_volume = 1;
        break;
      }
      break;
    case OPT_RADII:
      o->radii = optarg;
      break;
    case OPT_DUMP:
      o->dump = optarg;
      break;
    case OPT_COLUMN:
      o->column = optarg;
      break;
    case OPT_CS:
      cli_option_double(c, "cs", optarg, CLI_UNIT, &o->cs);
      break;
    case OPT_TOL:
      if (cli_parse_double(optarg, &o->tol) || !(o->tol >= 1.2e-14)
          || !(o->tol <= 0.1))
        cli_usage(c, "--tol: '%s' is not a number from 1.2e-14 to 0.1", optarg);
      break;
    case OPT_CR:
      if (strcmp(optarg, "auto") == 0) {
        o->cr_auto = 1;
        free(o->cr);
        o->cr = NULL;
        o->ncr = 0;
        break;
      }
      o->cr_auto = 0;
      cli_option_doubles(c, "cr", optarg, CLI_NONNEG, &o->cr, &o->ncr);
      break;
    }
  }
  if (optind < argc)
    cli_usage(c,
              "unexpected argument '%s' (radii are read with --radii or "
              "--dump)",
              argv[optind]);
  /* --radii or --dump alone means --dist empirical */
  if ((o->radii || o->dump) && !o->dist_set)
    o->dist = DIST_EMPIRICAL;
  if (o->radii && o->dump)
    cli_usage(c, "--radii and --dump both give the radii: use one");
  if (o->in_set && !o->dump)
    cli_usage(c, "--in-format, --contacts, --map, --preset apply to --dump "
                 "only");
  int d = o->dist;
  int power_family = d <= DIST_POWER;
  if (o->nw && !power_family && d != DIST_MIXTURE && d != DIST_EMPIRICAL)
    cli_usage(c, "--w applies to --dist uniform, volume, surface, power");
  if (o->nw && (d == DIST_MIXTURE || d == DIST_EMPIRICAL))
    cli_usage(c,
              "--w does not apply to --dist %s (its width is rmax/rmin "
              "of its radii)",
              dist_names[d]);
  if (o->k_set && d != DIST_POWER)
    cli_usage(c, "--power applies to --dist power only");
  if (d == DIST_LOGNORMAL && !o->nsigma)
    cli_usage(c, "--dist lognormal needs --sigma");
  if (d != DIST_LOGNORMAL && o->nsigma)
    cli_usage(c, "--sigma applies to --dist lognormal only");
  if (d == DIST_MIXTURE && !o->nsizes)
    cli_usage(c, "--dist mixture needs --sizes");
  if (d != DIST_MIXTURE && (o->nsizes || o->nfractions))
    cli_usage(c, "--sizes and --fractions apply to --dist mixture only");
  if (o->nfractions && o->nfractions != o->nsizes)
    cli_usage(c, "--fractions has %zu values for %zu --sizes", o->nfractions,
              o->nsizes);
  if (d == DIST_EMPIRICAL && !o->radii && !o->dump)
    cli_usage(c, "--dist empirical needs --radii FILE or --dump FILE");
  if (d != DIST_EMPIRICAL && (o->radii || o->dump))
    cli_usage(c, "--radii and --dump apply to --dist empirical only");
  if ((d != DIST_EMPIRICAL || o->dump) && o->column)
    cli_usage(c, "--column applies to --radii only");
  if ((d == DIST_MIXTURE || d == DIST_EMPIRICAL) && o->mean_set)
    cli_usage(c,
              "--mean does not apply to --dist %s (its mean follows "
              "from its radii)",
              dist_names[d]);
  int cr = o->cr_auto || o->ncr;
  if (cr && power_family && o->nw > 1)
    cli_usage(c, "--cr tabulates one distribution: give one --w");
  if (cr && d == DIST_LOGNORMAL && o->nsigma > 1)
    cli_usage(c, "--cr tabulates one distribution: give one --sigma");
  return 0;
}

/* Read the radii of an empirical distribution; exit status or 0. */
static int
read_radii(const cli_ctx *c, const poly_opts *o, double **rp, size_t *np)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_table_reader *r = NULL;
  const char *label = strcmp(o->radii, "-") == 0 ? "(stdin)" : o->radii;
  int st = cli_table_reader_open(c, &r, o->radii, label);
  if (st != GN_OK)
    return CLI_EXIT_INPUT;
  const char *name = o->column ? o->column : "radius";
  long col = cli_find_column(c, r, label, name,
                             o->column ? NULL : "choose one with --column");
  if (col < 0) {
    gn_table_reader_close(&r);
    return CLI_EXIT_INPUT;
  }
  gn_table_reader_allow_nonfinite(r, 0);
  size_t ncols = gn_table_reader_ncols(r), n = 0, cap = 0;
  double *row = malloc(ncols * sizeof *row), *v = NULL;
  int rc = row ? 0 : CLI_EXIT_INPUT;
  while (rc == 0 && (st = gn_table_reader_next(r, row, &e)) == GN_OK) {
    double x = row[col];
    if (!(x > 0)) {
      cli_error(c, "%s:%ld: radius %g is not positive", label,
                gn_table_reader_line(r), x);
      rc = CLI_EXIT_INPUT;
      break;
    }
    if (n == cap) {
      cap = cap ? 2 * cap : 1024;
      double *p = realloc(v, cap * sizeof *p);
      if (!p) {
        cli_error(c, "out of memory");
        rc = CLI_EXIT_INPUT;
        break;
      }
      v = p;
    }
    v[n++] = x;
  }
  if (rc == 0 && st != GN_EOF) {
    cli_input_error(c, &e);
    rc = CLI_EXIT_INPUT;
  }
  if (rc == 0 && n == 0) {
    cli_error(c, "%s: no radii in column '%s'", label, name);
    rc = CLI_EXIT_INPUT;
  }
  free(row);
  gn_table_reader_close(&r);
  if (rc) {
    free(v);
    return rc;
  }
  *rp = v;
  *np = n;
  return 0;
}

typedef struct {
  double *v;
  size_t n;
} dump_radii;

/* Keep the radii of the first snapshot (a cli_loop_fn). */
static int
first_radii(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
            gn_errctx *e)
{
  dump_radii *out = user;
  if (s->n == 0)
    return gn_error_set(e, GN_EFORMAT, pos->label, 0,
                        "the first snapshot has no particles");
  /* the readers reject radii <= 0 (granum-dump(5)) */
  if (!(out->v = malloc(s->n * sizeof *out->v)))
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  memcpy(out->v, s->r, s->n * sizeof *out->v);
  out->n = s->n;
  return CLI_LOOP_STOP;
}

/* The radii of the first snapshot of a DEM dump; exit status or 0. */
static int
read_dump(const cli_ctx *c, poly_opts *o, double **rp, size_t *np)
{
  o->in.nfiles = 1;
  o->in.files = (char **)&o->dump;
  o->in.allow_empty = 1; /* worded below */
  dump_radii out = { NULL, 0 };
  int rc = cli_loop_run(c, &o->in, first_radii, &out);
  if (rc == 0 && o->in.nsnap == 0) {
    cli_error(c, "%s: no snapshot in the dump", o->dump);
    rc = CLI_EXIT_INPUT;
  }
  if (rc != 0) {
    free(out.v);
    return rc;
  }
  *rp = out.v;
  *np = out.n;
  return 0;
}

/* Report a numerical failure of one row; returns the exit status. */
static int
numeric(const cli_ctx *c, const char *what, double param, const char *qty,
        int st)
{
  cli_error(c, "%s = %g: %s: %s", what, param, qty, gn_strerror(st));
  return CLI_EXIT_NUMERIC;
}

/* One row of the g3 table for distribution d; first = the leading columns. */
static int
g3_row(const cli_ctx *c, gn_table_writer *w, const poly_opts *o,
       const gn_poly_dist *d, const double *first, size_t nfirst,
       const char *what, double param)
{
  int status = CLI_EXIT_OK;
  double row[18];
  size_t n = 0;
  for (size_t k = 0; k < nfirst; k++)
    row[n++] = first[k];
  gn_result r;
  for (int m = 1; m <= 5; m++) {
    int st = gn_poly_moment_e(d, m, &r);
    char qty[16];
    snprintf(qty, sizeof qty, "r%d", m);
    if (st != GN_OK)
      status = numeric(c, what, param, qty, st);
    row[n++] = r.val;
  }
  int st = gn_poly_g3_eq8_e(d, GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, &r);
  if (st != GN_OK)
    status = numeric(c, what, param, "g3_eq8", st);
  row[n++] = r.val;
  st = gn_poly_g3_eq8_e(d, GN_POLY_B2, GN_POLY_C2, &r);
  if (st != GN_OK)
    status = numeric(c, what, param, "g3_eq8x", st);
  row[n++] = r.val;
  st = gn_poly_g3_e(d, o->tol, &r);
  if (st != GN_OK)
    status = numeric(c, what, param, "g3_exact", st);
  row[n++] = r.val;
  row[n++] = r.err;
  st = gn_poly_coord_e(d, o->cs, o->tol, &r);
  if (st != GN_OK)
    status = numeric(c, what, param, "C", st);
  row[n++] = r.val;
  if (gn_table_row(w, n, row) != GN_OK) {
    cli_error(c, "write error");
    return CLI_EXIT_INPUT;
  }
  return status;
}

static const char *const tail_cols[]
    = { "r1",     "r2",      "r3",       "r4",     "r5",
        "g3_eq8", "g3_eq8x", "g3_exact", "g3_err", "C" };
#define NTAIL (sizeof tail_cols / sizeof tail_cols[0])

static int
columns(gn_table_writer *w, const char *const *first, size_t nfirst)
{
  const char *names[16];
  size_t n = 0;
  for (size_t k = 0; k < nfirst; k++)
    names[n++] = first[k];
  for (size_t k = 0; k < NTAIL; k++)
    names[n++] = tail_cols[k];
  return gn_table_columns(w, n, names);
}

/* C(r) table: r u Omega Cr */
static int
cr_table(const cli_ctx *c, gn_table_writer *w, const poly_opts *o,
         const gn_poly_dist *d)
{
  static const char *const names[] = { "r", "u", "Omega", "Cr" };
  gn_table_comment(w, "mean radius <r> = %.17g; u = r/<r>", d->mean);
  gn_table_columns(w, 4, names);
  double lo = 0, hi = 0;
  size_t n = o->ncr;
  if (o->cr_auto) {
    n = 21;
    if (d->kind == GN_POLY_KIND_POWER) {
      lo = d->rmin;
      hi = isfinite(d->rmax) ? d->rmax : 2 * d->mean;
    } else if (d->kind == GN_POLY_KIND_LOGNORMAL) {
      double mu = log(d->mean) - 0.5 * d->sigma * d->sigma;
      lo = exp(mu - 3 * d->sigma);
      hi = exp(mu + 3 * d->sigma);
    } else {
      lo = hi = d->radius[0];
      for (size_t k = 1; k < d->n; k++) {
        lo = fmin(lo, d->radius[k]);
        hi = fmax(hi, d->radius[k]);
      }
    }
  }
  int status = CLI_EXIT_OK;
  for (size_t k = 0; k < n; k++) {
    double r
        = o->cr_auto ? lo + (hi - lo) * (double)k / (double)(n - 1) : o->cr[k];
    gn_result om, cr;
    int st = gn_poly_solid_angle_e(r, d->mean, &om);
    if (st == GN_OK)
      st = gn_poly_coord_r_e(r, d->mean, o->cs, &cr);
    if (st != GN_OK) {
      status = numeric(c, "r", r, "C(r)", st);
      cr.val = NAN;
    }
    double row[4] = { r, r / d->mean, om.val, cr.val };
    if (gn_table_row(w, 4, row) != GN_OK)
      return CLI_EXIT_INPUT;
  }
  return status;
}

int
main_poly(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "poly", argc, argv);
  poly_opts o;
  memset(&o, 0, sizeof o);
  o.dist = DIST_UNIFORM;
  o.mean = 1.0;
  o.cs = 1.0;
  o.tol = 1e-10;
  cli_output_init(&o.out);
  cli_loop_init(&o.in);
  int rc = parse(&c, &o, argc, argv);
  if (rc) {
    opts_free(&o);
    return rc - 1;
  }
  if (c.nerrors) {
    opts_free(&o);
    return cli_usage_exit(&c);
  }
  if (o.dist <= DIST_POWER && !o.nw) {
    o.w = malloc(sizeof *o.w);
    if (!o.w) {
      cli_error(&c, "out of memory");
      opts_free(&o);
      return CLI_EXIT_INPUT;
    }
    o.w[0] = 1.0;
    o.nw = 1;
  }
  double k = o.dist == DIST_VOLUME    ? 2.0
             : o.dist == DIST_SURFACE ? 1.0
             : o.dist == DIST_POWER   ? o.k
                                      : 0.0;

  /* discrete distributions: radii and number weights */
  double *radii = NULL, *weights = NULL;
  size_t nradii = 0;
  gn_poly_dist dd;
  if (o.dist == DIST_EMPIRICAL) {
    rc = o.dump ? read_dump(&c, &o, &radii, &nradii)
                : read_radii(&c, &o, &radii, &nradii);
    if (rc) {
      opts_free(&o);
      return rc;
    }
  } else if (o.dist == DIST_MIXTURE) {
    nradii = o.nsizes;
    radii = o.sizes;
    o.sizes = NULL;
    weights = malloc(nradii * sizeof *weights);
    if (!weights) {
      cli_error(&c, "out of memory");
      free(radii);
      opts_free(&o);
      return CLI_EXIT_INPUT;
    }
    for (size_t i = 0; i < nradii; i++) {
      double x = o.nfractions ? o.fractions[i] : 1.0;
      /* volume fraction phi_i = x_i r_i^3 / sum: x_i ~ phi_i / r_i^3 */
      weights[i] = o.by_volume ? x / (radii[i] * radii[i] * radii[i]) : x;
    }
  }
  if (o.dist == DIST_EMPIRICAL || o.dist == DIST_MIXTURE) {
    int st = gn_poly_discrete(&dd, nradii, radii, weights);
    if (st != GN_OK) {
      /* the radii and fractions were checked above; what is left is a
       * weight sum or a mean that overflows */
      cli_error(&c, "%s: the weights or the mean radius are not finite: %s",
                dist_names[o.dist], gn_strerror(st));
      free(radii);
      free(weights);
      opts_free(&o);
      return CLI_EXIT_NUMERIC;
    }
  }

  gn_table_writer *w = cli_table_open(&c, &o.out);
  if (!w) {
    free(radii);
    free(weights);
    opts_free(&o);
    return CLI_EXIT_INPUT;
  }
  int status = CLI_EXIT_OK;
  switch (o.dist) {
  case DIST_UNIFORM:
    gn_table_comment(w,
                     "dist: uniform in radius (kumar-2014 Eq. 7), "
                     "<r> = %.17g",
                     o.mean);
    break;
  case DIST_VOLUME:
  case DIST_SURFACE:
  case DIST_POWER:
    gn_table_comment(w,
                     "dist: f(r) ~ r^%g on [rmin, w rmin] (%s), <r> = "
                     "%.17g",
                     k,
                     o.dist == DIST_VOLUME    ? "uniform in volume"
                     : o.dist == DIST_SURFACE ? "uniform in surface"
                                              : "power law",
                     o.mean);
    break;
  case DIST_LOGNORMAL:
    gn_table_comment(w, "dist: log-normal, <r> = %.17g, sigma = sd of ln r",
                     o.mean);
    break;
  case DIST_MIXTURE:
    gn_table_comment(w, "dist: mixture of %zu sizes, fractions by %s", nradii,
                     o.by_volume ? "volume" : "number");
    break;
  case DIST_EMPIRICAL:
    if (o.dump)
      gn_table_comment(w,
                       "dist: empirical, the %zu radii of the first snapshot "
                       "of %s",
                       nradii, o.dump);
    else
      gn_table_comment(w, "dist: empirical, %zu radii from %s column %s",
                       nradii, o.radii, o.column ? o.column : "radius");
    break;
  }
  if (o.ncr || o.cr_auto) {
    gn_table_comment(w,
                     "C(r) = 4 pi cs/Omega(r), cs = %.17g (luding "
                     "slides)",
                     o.cs);
    gn_table_comment(w, "units: r=length u=1 Omega=sr Cr=1");
    gn_poly_dist d1 = dd;
    int st = GN_OK;
    if (o.dist <= DIST_POWER)
      st = gn_poly_power(&d1, k, o.mean, o.w[0]);
    else if (o.dist == DIST_LOGNORMAL)
      st = gn_poly_lognormal(&d1, o.mean, o.sigma[0]);
    if (st != GN_OK)
      status = numeric(&c, o.dist <= DIST_POWER ? "w" : "sigma",
                       o.dist <= DIST_POWER ? o.w[0] : o.sigma[0],
                       "distribution", st);
    else
      status = cr_table(&c, w, &o, &d1);
  } else {
    gn_table_comment(w,
                     "g3_eq8: B2 = %g, C2 = %g; g3_eq8x: B2 = %.17g, "
                     "C2 = %.17g",
                     GN_POLY_B2_PAPER, GN_POLY_C2_PAPER, GN_POLY_B2,
                     GN_POLY_C2);
    gn_table_comment(w,
                     "g3_exact: GSL quadrature, tol = %g; C = 4 pi cs "
                     "<1/Omega>, cs = %.17g",
                     o.tol, o.cs);
    gn_table_comment(w, "units: rmin rmax = length; rn = length^n; g3 C = 1");
    if (o.dist <= DIST_POWER) {
      static const char *const first[] = { "w", "rmin", "rmax" };
      columns(w, first, 3);
      for (size_t i = 0; i < o.nw; i++) {
        gn_poly_dist d;
        int st = gn_poly_power(&d, k, o.mean, o.w[i]);
        if (st != GN_OK) {
          status = numeric(&c, "w", o.w[i], "distribution", st);
          continue;
        }
        double f[3] = { o.w[i], d.rmin, d.rmax };
        int s = g3_row(&c, w, &o, &d, f, 3, "w", o.w[i]);
        if (s)
          status = s;
      }
    } else if (o.dist == DIST_LOGNORMAL) {
      static const char *const first[] = { "sigma" };
      columns(w, first, 1);
      for (size_t i = 0; i < o.nsigma; i++) {
        gn_poly_dist d;
        int st = gn_poly_lognormal(&d, o.mean, o.sigma[i]);
        if (st != GN_OK) {
          status = numeric(&c, "sigma", o.sigma[i], "distribution", st);
          continue;
        }
        int s = g3_row(&c, w, &o, &d, &o.sigma[i], 1, "sigma", o.sigma[i]);
        if (s)
          status = s;
      }
    } else {
      static const char *const first[] = { "w", "rmin", "rmax" };
      columns(w, first, 3);
      /* the width of the radii that carry weight */
      double lo = INFINITY, hi = 0;
      for (size_t i = 0; i < nradii; i++)
        if (!weights || weights[i] > 0) {
          lo = fmin(lo, radii[i]);
          hi = fmax(hi, radii[i]);
        }
      double f[3] = { hi / lo, lo, hi };
      status = g3_row(&c, w, &o, &dd, f, 3, "w", hi / lo);
    }
  }
  status = cli_table_close(&c, &w, status);
  free(radii);
  free(weights);
  opts_free(&o);
  return status;
}
