/* granum-tensor.c -- `granum tensor`: decompose the symmetric 3x3 tensor of
 * each row of a table (stress, fabric, strain): T_v, signed deviatoric
 * magnitude, J2, J3, eigenvalues and eigenvectors, deviator eigenvalues,
 * angles to an axis, shape factor, Lode angle, flags (granum-tensor(1)).
 * Options and printing only; the mathematics is in lib/tensor.c. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <zlib.h>

#include "cli.h"
#include <granum/gn_tensor.h>

static const char *const names6[6] = { "xx", "yy", "zz", "xy", "xz", "yz" };
static const char *const names9[9]
    = { "xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz" };
/* the output columns after the --keep ones */
static const char *const out_names[]
    = { "Tv",     "dev",   "J2",   "J3",    "e1",  "e2",     "e3",
        "d1",     "d2",    "d3",   "n1x",   "n1y", "n1z",    "n2x",
        "n2y",    "n2z",   "n3x",  "n3y",   "n3z", "theta1", "theta2",
        "theta3", "shape", "lode", "flags", "sgn", "devstar" };
#define N_OUT (sizeof out_names / sizeof out_names[0])

typedef struct {
  char **columns; /* --columns: 6 or 9 names (NULL: from the header) */
  size_t ncolumns;
  char **keep; /* --keep */
  size_t nkeep;
  gn_tensor_opts t;
  char **inputs; /* the FILE arguments */
  int ninputs;
  cli_output out;
} tensor_opts;

enum {
  OPT_COLUMNS = CLI_OPT_FIRST_FREE,
  OPT_KEEP,
  OPT_AXIS,
  OPT_MODE,
  OPT_SOLVER,
  OPT_TOL
};

static const struct option longopts[]
    = { { "columns", required_argument, NULL, 'c' },
        { "keep", required_argument, NULL, 'k' },
        { "axis", required_argument, NULL, 'a' },
        { "mode", required_argument, NULL, 'm' },
        { "solver", required_argument, NULL, 's' },
        { "tol", required_argument, NULL, OPT_TOL },
        CLI_OUTPUT_LONGOPTS,
        { NULL, 0, NULL, 0 } };

static int
usage(void)
{
  printf(
      "Usage: granum tensor [OPTIONS] [FILE...]\n"
      "granum tensor: decompose the symmetric 3x3 tensor of every row of a\n"
      "table (imole-2014 Sec. III, kumar-2014 Eq. 6): Tv, signed sqrt(3 J2),\n"
      "J2, J3, eigenvalues e1>=e2>=e3 and right-handed eigenvectors, deviator\n"
      "eigenvalues, angles to an axis, shape factor d2/d1, Lode angle, flags.\n"
      "FILE '-' or none reads stdin.\n"
      "\n"
      "Input:\n"
      "  -c, --columns LIST     the component columns, by name or number:\n"
      "                         6 in the order xx,yy,zz,xy,xz,yz or 9 in the\n"
      "                         order xx,xy,xz,yx,yy,yz,zx,zy,zz (9: the\n"
      "                         symmetric part is decomposed) [the columns\n"
      "                         named xx ... zz, 9 when all nine are there]\n"
      "  -k, --keep LIST        input columns copied in front of the output,\n"
      "                         e.g. time,strain [none]\n"
      "Decomposition:\n"
      "  -a, --axis AXIS        x, y, z or ax,ay,az (normalised): the axis of\n"
      "                         theta1..3, of the uniaxial and general sign\n"
      "                         conventions and of devstar [z]\n"
      "  -m, --mode MODE        sign of dev: uniaxial sgn(Qaa-(trQ-Qaa)/2),\n"
      "                         deviatoric sgn(Qyy-Qxx), general sgn(d) of "
      "the\n"
      "                         eigenvector nearest the axis [uniaxial]\n"
      "  -s, --solver NAME      auto (analytic, checked, LAPACK fallback),\n"
      "                         analytic, lapack (LAPACKE dsyevr) [auto]\n"
      "      --tol TOL          relative tolerance (to ||T||) of the flags:\n"
      "                         equal eigenvalues, undefined shape, zero "
      "sign,\n"
      "                         asymmetric 9-component input [1e-10]\n"
      "Output:\n" CLI_OUTPUT_HELP "\n"
      "Columns: [--keep columns] Tv dev J2 J3 e1 e2 e3 d1 d2 d3 n1x n1y n1z\n"
      "n2x n2y n2z n3x n3y n3z theta1 theta2 theta3 shape lode flags sgn\n"
      "devstar [asym, 9 components only]; flags: 1 e1=e2, 2 e2=e3, 4 shape\n"
      "undefined, 8 LAPACK fallback, 16 J2/J3 out of range, 32 asymmetric.\n"
      "Exit status: 0 ok, 1 bad input or I/O, 2 usage, 3 numerical failure.\n"
      "Every column, with its unit and equation: man granum-tensor.\n");
  return CLI_EXIT_OK;
}

static void
opts_free(tensor_opts *o)
{
  cli_free_names(o->columns, o->ncolumns);
  cli_free_names(o->keep, o->nkeep);
}

static int
parse(cli_ctx *c, tensor_opts *o, int argc, char **argv, int *done)
{
  *done = 0;
  memset(o, 0, sizeof *o);
  gn_tensor_opts_init(&o->t);
  cli_output_init(&o->out);
  int opt;
  optind = 1;
  while ((opt = cli_getopt(c, argc, argv, ":c:k:a:m:s:o:hV", longopts)) != -1) {
    if (cli_output_option(c, &o->out, opt, optarg))
      continue;
    switch (opt) {
    case 'h':
      *done = 1;
      return usage();
    case 'V':
      *done = 1;
      return cli_version(c);
    case 'c':
      cli_free_names(o->columns, o->ncolumns);
      o->columns = NULL;
      o->ncolumns = 0;
      if (cli_parse_names(optarg, &o->columns, &o->ncolumns) != 0
          || (o->ncolumns != 6 && o->ncolumns != 9)) {
        cli_usage(c, "--columns: '%s' is not a list of 6 or 9 column names",
                  optarg);
        cli_free_names(o->columns, o->ncolumns);
        o->columns = NULL;
        o->ncolumns = 0;
      }
      break;
    case 'k':
      cli_free_names(o->keep, o->nkeep);
      o->keep = NULL;
      o->nkeep = 0;
      if (cli_parse_names(optarg, &o->keep, &o->nkeep) != 0)
        cli_usage(c, "--keep: '%s' is not a list of column names", optarg);
      break;
    case 'a':
      if (cli_parse_axis(optarg, o->t.axis) != 0)
        cli_usage(c,
                  "--axis: '%s' is not x, y, z or a non-zero vector "
                  "ax,ay,az",
                  optarg);
      break;
    case 'm':
      if (gn_tensor_mode_parse(optarg, &o->t.mode) != GN_OK)
        CLI_USAGE_ENUM(c, "--mode", optarg, "", gn_tensor_mode_name);
      break;
    case 's':
      if (gn_tensor_solver_parse(optarg, &o->t.solver) != GN_OK)
        CLI_USAGE_ENUM(c, "--solver", optarg, "", gn_tensor_solver_name);
      break;
    case OPT_TOL:
      cli_option_double(c, "tol", optarg, CLI_OPEN01, &o->t.tol);
      break;
    }
  }
  return CLI_EXIT_OK;
}

/* The line of the column names of a named regular file (for messages
 * about a missing column): the first line that is neither blank nor a
 * comment, found by reading the file again.  For stdin, pipes and FIFOs
 * (which cannot be read twice: a FIFO would even block) the comment lines
 * the reader saw, plus one, which is exact unless blank lines come before
 * the names (the reader does not say which line held them). */
static long
header_line(const char *path, gn_table_reader *r)
{
  long line = 0;
  struct stat st;
  if (path && strcmp(path, "-") != 0 && stat(path, &st) == 0
      && S_ISREG(st.st_mode)) {
    gzFile fp = gzopen(path, "rb"); /* plain or gzip'ed, as the reader */
    if (fp) {
      int at_start = 1, blank = 1, comment = 0;
      int ch;
      line = 1;
      while ((ch = gzgetc(fp)) != -1) {
        if (ch == '\n') {
          if (!blank && !comment)
            break;
          line++;
          at_start = 1;
          blank = 1;
          comment = 0;
          continue;
        }
        if (ch == ' ' || ch == '\t' || ch == '\r' || ch == ',')
          continue;
        if (at_start && blank && ch == '#')
          comment = 1;
        blank = 0;
        at_start = 0;
      }
      gzclose(fp);
      return line;
    }
  }
  const char *cm = gn_table_reader_comments(r);
  for (const char *p = cm; *p; p++)
    line += (*p == '\n');
  return line + 1;
}

/* A kept input value as written in the input when possible: by
 * cli_format_double (so 0.005 stays 0.005 instead of 0.0050000000000000001);
 * --precision below 17 applies. */
static void
cell_kept(gn_table_writer *w, double v, int precision)
{
  char buf[40];
  if (!isfinite(v) || precision < 17) {
    gn_table_cell_double(w, v);
    return;
  }
  cli_format_double(buf, sizeof buf, v);
  gn_table_cell_str(w, buf);
}

/* Index of a column given by name, or by number 1..ncols when no column
 * has that name; -1 when neither. */
static long
find_column(gn_table_reader *r, const char *name)
{
  long k = gn_table_reader_find(r, name);
  if (k >= 0)
    return k;
  long num;
  if (cli_parse_long(name, &num) == 0 && num >= 1
      && (size_t)num <= gn_table_reader_ncols(r))
    return num - 1;
  return -1;
}

typedef struct {
  long comp[9];
  size_t ncomp;
  long *keep;
} layout;

/* Resolve the columns of one input; 0 or an error printed. */
static int
resolve(const cli_ctx *c, const tensor_opts *o, gn_table_reader *r,
        const char *path, const char *label, layout *L)
{
  const char *const *want;
  size_t nwant;
  if (o->columns) {
    want = (const char *const *)o->columns;
    nwant = o->ncolumns;
  } else if (!gn_table_reader_has_names(r) && gn_table_reader_ncols(r) > 0) {
    gn_errctx e;
    gn_error_set(&e, GN_EFORMAT, label, header_line(path, r),
                 "no line of column names: name the 6 or 9 component "
                 "columns with --columns (columns are numbered 1, 2, ...)");
    cli_input_error(c, &e);
    return -1;
  } else {
    int has9 = 1;
    for (size_t k = 0; k < 9; k++)
      has9 &= gn_table_reader_find(r, names9[k]) >= 0;
    want = has9 ? names9 : names6;
    nwant = has9 ? 9 : 6;
  }
  L->ncomp = nwant;
  for (size_t k = 0; k < nwant; k++) {
    L->comp[k] = find_column(r, want[k]);
    if (L->comp[k] < 0) {
      gn_errctx e;
      gn_error_set(&e, GN_EFORMAT, label, header_line(path, r),
                   "no column '%s'%s", want[k],
                   o->columns ? ""
                              : " (name the component columns with "
                                "--columns)");
      cli_input_error(c, &e);
      return -1;
    }
  }
  for (size_t k = 0; k < o->nkeep; k++) {
    L->keep[k] = find_column(r, o->keep[k]);
    if (L->keep[k] < 0) {
      gn_errctx e;
      gn_error_set(&e, GN_EFORMAT, label, header_line(path, r),
                   "no column '%s' (--keep)", o->keep[k]);
      cli_input_error(c, &e);
      return -1;
    }
  }
  return 0;
}

static int
write_header(gn_table_writer *w, const tensor_opts *o, size_t ncomp)
{
  const gn_tensor_opts *t = &o->t;
  if (o->ninputs == 0)
    gn_table_comment(w, "input: (stdin)");
  for (int k = 0; k < o->ninputs; k++)
    gn_table_comment(w, "input: %s",
                     strcmp(o->inputs[k], "-") == 0 ? "(stdin)" : o->inputs[k]);
  gn_table_comment(w, "components: %zu%s", ncomp,
                   ncomp == 9 ? " (symmetric part (T+T^T)/2 decomposed; "
                                "column asym = ||T_skew||/||T||)"
                              : "");
  gn_table_comment(w,
                   "mode: %s  axis: %.17g,%.17g,%.17g  solver: %s  "
                   "tol: %g",
                   gn_tensor_mode_name(t->mode), t->axis[0], t->axis[1],
                   t->axis[2], gn_tensor_solver_name(t->solver), t->tol);
  gn_table_comment(w, "units: Tv dev e d devstar as the input, J2 input^2, "
                      "J3 input^3, theta lode degrees, n shape sgn flags 1");
  gn_table_comment(w, "flags: 1 e1=e2, 2 e2=e3, 4 shape undefined (d1~0), "
                      "8 LAPACK fallback, 16 J2/J3 out of range, "
                      "32 asymmetric input");
  size_t n = o->nkeep + N_OUT + (ncomp == 9);
  const char **names = malloc(n * sizeof *names);
  if (!names)
    return GN_ENOMEM;
  size_t m = 0;
  for (size_t k = 0; k < o->nkeep; k++)
    names[m++] = o->keep[k];
  for (size_t k = 0; k < N_OUT; k++)
    names[m++] = out_names[k];
  if (ncomp == 9)
    names[m++] = "asym";
  int rc = gn_table_columns(w, n, names);
  free(names);
  return rc;
}

static int
process(const cli_ctx *c, const tensor_opts *o, const char *path,
        gn_table_writer **wp, int *header_done, size_t *ncomp_first)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_table_reader *r;
  const char *label = (!path || strcmp(path, "-") == 0) ? "(stdin)" : path;
  if (cli_table_reader_open(c, &r, path, label) != GN_OK)
    return CLI_EXIT_INPUT;
  int status = CLI_EXIT_OK;
  size_t nc = gn_table_reader_ncols(r);
  double *row = malloc((nc ? nc : 1) * sizeof *row);
  layout L;
  L.keep = malloc((o->nkeep ? o->nkeep : 1) * sizeof *L.keep);
  if (!row || !L.keep) {
    cli_error(c, "out of memory");
    status = CLI_EXIT_INPUT;
    goto out;
  }
  if (nc == 0) /* an input without any row: nothing to do */
    goto out;
  if (resolve(c, o, r, path, label, &L) != 0) {
    status = CLI_EXIT_INPUT;
    goto out;
  }
  if (*header_done && L.ncomp != *ncomp_first) {
    gn_error_set(&e, GN_EFORMAT, label, header_line(path, r),
                 "%zu components here, %zu in the first input", L.ncomp,
                 *ncomp_first);
    cli_input_error(c, &e);
    status = CLI_EXIT_INPUT;
    goto out;
  }
  if (!*wp) {
    *wp = cli_table_open(c, &o->out);
    if (!*wp) {
      status = CLI_EXIT_INPUT;
      goto out;
    }
  }
  gn_table_writer *w = *wp;
  if (!*header_done) {
    if (write_header(w, o, L.ncomp) != GN_OK) {
      cli_error(c, "out of memory");
      status = CLI_EXIT_INPUT;
      goto out;
    }
    *header_done = 1;
    *ncomp_first = L.ncomp;
  }
  int rc;
  while ((rc = gn_table_reader_next(r, row, &e)) == GN_OK) {
    long line = gn_table_reader_line(r);
    double comp[9] = { 0 }, t[6], asym = 0.0; /* comp: 6 or 9 set */
    for (size_t k = 0; k < L.ncomp; k++) {
      comp[k] = row[L.comp[k]];
      if (!isfinite(comp[k])) {
        gn_error_set(&e, GN_EFORMAT, label, line, "column '%s': %s component",
                     gn_table_reader_colname(r, (size_t)L.comp[k]),
                     isnan(comp[k]) ? "NaN" : "infinite");
        cli_input_error(c, &e);
        status = CLI_EXIT_INPUT;
        goto out;
      }
    }
    unsigned extra = 0;
    if (L.ncomp == 9) {
      gn_tensor_sym_from9(comp, t);
      asym = gn_tensor_asymmetry(comp);
      if (asym > o->t.tol)
        extra |= GN_TENSOR_FLAG_ASYM;
    } else {
      memcpy(t, comp, sizeof t);
    }
    gn_tensor_decomp d;
    rc = gn_tensor_decompose(t, &o->t, &d);
    if (rc != GN_OK) {
      gn_error_set(&e, rc, label, line, "%s", gn_strerror(rc));
      cli_input_error(c, &e);
      status = cli_exit_status(rc);
      goto out;
    }
    for (size_t k = 0; k < o->nkeep; k++)
      cell_kept(w, row[L.keep[k]], o->out.precision);
    double v[24]
        = { d.tv,      d.qdev,     d.j2,       d.j3,       d.e[0],    d.e[1],
            d.e[2],    d.d[0],     d.d[1],     d.d[2],     d.n[0][0], d.n[0][1],
            d.n[0][2], d.n[1][0],  d.n[1][1],  d.n[1][2],  d.n[2][0], d.n[2][1],
            d.n[2][2], d.theta[0], d.theta[1], d.theta[2], d.shape,   d.lode };
    for (size_t k = 0; k < 24; k++)
      gn_table_cell_double(w, v[k] + 0.0); /* + 0.0: no "-0" */
    gn_table_cell_long(w, (long)(d.flags | extra));
    gn_table_cell_long(w, d.sgn);
    gn_table_cell_double(w, d.devstar + 0.0);
    if (L.ncomp == 9)
      gn_table_cell_double(w, asym);
    if (gn_table_endrow(w) != GN_OK) {
      status = CLI_EXIT_INPUT; /* reported by cli_table_close */
      goto out;
    }
  }
  if (rc != GN_EOF) {
    cli_input_error(c, &e);
    status = CLI_EXIT_INPUT;
  }
out:
  free(row);
  free(L.keep);
  gn_table_reader_close(&r);
  return status;
}

int
main_tensor(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "tensor", argc, argv);
  tensor_opts o;
  int done;
  int status = parse(&c, &o, argc, argv, &done);
  if (done) {
    opts_free(&o);
    return status;
  }
  if (c.nerrors) {
    opts_free(&o);
    return cli_usage_exit(&c);
  }
  o.inputs = argv + optind;
  o.ninputs = argc - optind;
  gn_table_writer *w = NULL;
  int header_done = 0;
  size_t ncomp = 0;
  if (optind >= argc) {
    status = process(&c, &o, "-", &w, &header_done, &ncomp);
  } else {
    for (int k = optind; k < argc && status == CLI_EXIT_OK; k++)
      status = process(&c, &o, argv[k], &w, &header_done, &ncomp);
  }
  if (!w && status == CLI_EXIT_OK) { /* no rows at all: an empty table */
    w = cli_table_open(&c, &o.out);
    if (!w || write_header(w, &o, o.ncolumns == 9 ? 9 : 6) != GN_OK)
      status = CLI_EXIT_INPUT;
  }
  if (w)
    status = cli_table_close(&c, &w, status);
  opts_free(&o);
  return status;
}
