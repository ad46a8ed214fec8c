/* cli.c -- shared helpers of the granum subcommands (see cli.h). */
#include <config.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include <granum/gn_common.h>

void
cli_init(cli_ctx *c, const char *cmd, int argc, char **argv)
{
  c->cmd = cmd;
  c->argc = argc;
  c->argv = argv;
  c->nerrors = 0;
  /* "granum CMD ARGS...", each argument single-quoted when the shell would
   * need it; truncated with "..." past the buffer */
  size_t len = (size_t)snprintf(c->cmdline, sizeof c->cmdline, "granum");
  for (int k = 0; k < argc && len < sizeof c->cmdline; k++) {
    const char *a = argv[k];
    int plain = *a != '\0';
    for (const char *p = a; *p; p++)
      if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                  "0123456789-_=+.,:/@%^",
                  *p))
        plain = 0;
    char piece[1024];
    if (plain) {
      snprintf(piece, sizeof piece, " %s", a);
    } else {
      size_t q = 0;
      piece[q++] = ' ';
      piece[q++] = '\'';
      for (const char *p = a; *p && q + 6 < sizeof piece; p++) {
        if (*p == '\'') {
          memcpy(piece + q, "'\\''", 4);
          q += 4;
        } else {
          piece[q++] = *p;
        }
      }
      piece[q++] = '\'';
      piece[q] = '\0';
    }
    size_t plen = strlen(piece);
    if (len + plen + 4 >= sizeof c->cmdline) {
      memcpy(c->cmdline + len, " ...", 5);
      break;
    }
    memcpy(c->cmdline + len, piece, plen + 1);
    len += plen;
  }
}

void
cli_fputs_quoted(const char *s, FILE *fp)
{
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    int c1 = p[0] == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f;
    if (*p < 0x20 || *p == 0x7f || c1) {
      fprintf(fp, "\\x%02x", *p);
      if (c1)
        fprintf(fp, "\\x%02x", *++p);
    } else {
      fputc(*p, fp);
    }
  }
}

static void
vmessage(const cli_ctx *c, const char *fmt, va_list ap)
{
  char buf[4096];
  vsnprintf(buf, sizeof buf, fmt, ap);
  fprintf(stderr, "granum %s: ", c->cmd);
  cli_fputs_quoted(buf, stderr);
  fputc('\n', stderr);
}

void
cli_error(const cli_ctx *c, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vmessage(c, fmt, ap);
  va_end(ap);
}

void
cli_usage(cli_ctx *c, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vmessage(c, fmt, ap);
  va_end(ap);
  c->nerrors++;
}

int
cli_usage_exit(const cli_ctx *c)
{
  fprintf(stderr, "Try 'granum %s --help'.\n", c->cmd);
  return CLI_EXIT_USAGE;
}

void
cli_input_error(const cli_ctx *c, const gn_errctx *e)
{
  char buf[GN_ERRCTX_MSGLEN + 300];
  gn_errctx_format(e, buf, sizeof buf);
  fprintf(stderr, "granum %s: ", c->cmd);
  cli_fputs_quoted(buf, stderr); /* a hand-filled e may be raw */
  fputc('\n', stderr);
}

int
cli_exit_status(int status)
{
  switch (status) {
  case GN_OK:
  case GN_EOF:
    return CLI_EXIT_OK;
  case GN_EIO:
  case GN_EFORMAT:
  case GN_ENOMEM:
  case GN_ENOTSUP:
    return CLI_EXIT_INPUT;
  case GN_EINVAL:
    return CLI_EXIT_USAGE;
  default:
    return CLI_EXIT_NUMERIC;
  }
}

/* The project's numbers are decimal: strtod's hexadecimal forms ("0x10",
 * "0x1p3", also after spaces: " 0x10") and a control character before the
 * number ('\f', '\v', '\t', '\n', which strtod and strtol skip) are no
 * number. */
static int
not_decimal(const char *s)
{
  while (*s == ' ') /* strtod skips them too */
    s++;
  if ((unsigned char)*s < ' ' || *s == 0x7f)
    return 1;
  const char *h = s + (*s == '-' || *s == '+');
  return h[0] == '0' && (h[1] == 'x' || h[1] == 'X');
}

int
cli_parse_double(const char *s, double *v)
{
  if (!s || !*s || not_decimal(s))
    return -1;
  char *end;
  errno = 0;
  double x = strtod(s, &end);
  if (end == s || *end != '\0' || (errno == ERANGE && fabs(x) > 1.0))
    return -1;
  *v = x;
  return 0;
}

int
cli_parse_long(const char *s, long *v)
{
  if (!s || !*s || not_decimal(s))
    return -1;
  char *end;
  errno = 0;
  long x = strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE)
    return -1;
  *v = x;
  return 0;
}

static int
push(double **v, size_t *n, size_t *cap, double x)
{
  if (*n == *cap) {
    size_t nc = *cap ? 2 * *cap : 16;
    double *p = realloc(*v, nc * sizeof *p);
    if (!p)
      return -1;
    *v = p;
    *cap = nc;
  }
  (*v)[(*n)++] = x;
  return 0;
}

int
cli_parse_doubles(const char *s, double **vp, size_t *np)
{
  return cli_parse_doubles_why(s, vp, np, NULL, 0);
}

/* *why (len bytes) gets what is wrong with an element (may be NULL). */
int
cli_parse_doubles_why(const char *s, double **vp, size_t *np, char *why,
                      size_t len)
{
  *vp = NULL;
  *np = 0;
  char dummy[1];
  if (!why) {
    why = dummy;
    len = sizeof dummy;
  }
  why[0] = '\0';
  if (!s || !*s) {
    snprintf(why, len, "empty");
    return -1;
  }
  char *copy = strdup(s);
  if (!copy) {
    snprintf(why, len, "out of memory");
    return -1;
  }
  double *v = NULL;
  size_t n = 0, cap = 0;
  int rc = 0;
  char *save = NULL;
  for (char *tok = strtok_r(copy, ",", &save); tok && rc == 0;
       tok = strtok_r(NULL, ",", &save)) {
    char *c1 = strchr(tok, ':');
    if (!c1) {
      double x;
      if ((rc = cli_parse_double(tok, &x)) != 0)
        snprintf(why, len, "'%s' is not a number", tok);
      else if ((rc = push(&v, &n, &cap, x)) != 0)
        snprintf(why, len, "out of memory");
      continue;
    }
    char *c2 = strchr(c1 + 1, ':');
    if (!c2) {
      snprintf(why, len, "'%s' is a range without its step (lo:hi:step)", tok);
      rc = -1;
      break;
    }
    *c1 = *c2 = '\0';
    double lo, hi, step;
    const char *bad = cli_parse_double(tok, &lo)        ? tok
                      : cli_parse_double(c1 + 1, &hi)   ? c1 + 1
                      : cli_parse_double(c2 + 1, &step) ? c2 + 1
                                                        : NULL;
    rc = -1;
    if (bad)
      snprintf(why, len, "'%s' (in range %s:%s:%s) is not a number", bad, tok,
               c1 + 1, c2 + 1);
    else if (!isfinite(lo) || !isfinite(hi) || !isfinite(step))
      snprintf(why, len, "range %s:%s:%s: not finite", tok, c1 + 1, c2 + 1);
    else if (!(step != 0.0))
      snprintf(why, len, "range %s:%s:%s: the step is 0", tok, c1 + 1, c2 + 1);
    else if ((hi - lo) / step < -1e-9)
      snprintf(why, len,
               "range %s:%s:%s: lo %s hi with a %s step (%s: "
               "%s:%s:%s%s)",
               tok, c1 + 1, c2 + 1, lo > hi ? ">" : "<",
               step > 0 ? "positive" : "negative",
               step > 0 ? "descending" : "ascending", tok, c1 + 1,
               /* the step's sign turned: "0.01" and "+0.01" give "-0.01",
                * "-0.01" gives "0.01" */
               step > 0 ? "-" : "", c2 + 1 + (c2[1] == '-' || c2[1] == '+'));
    else if (floor((hi - lo) / step + 1e-9) > 1e8)
      snprintf(why, len, "range %s:%s:%s: more than 10^8 values", tok, c1 + 1,
               c2 + 1);
    else
      rc = 0;
    if (rc != 0)
      break;
    double count = floor((hi - lo) / step + 1e-9);
    /* x_k = lo + k*step, computed by multiplication: no accumulated error */
    for (long k = 0; k <= (long)count && rc == 0; k++)
      rc = push(&v, &n, &cap, lo + (double)k * step);
    if (rc != 0)
      snprintf(why, len, "out of memory");
  }
  free(copy);
  if (rc == 0 && n == 0) {
    snprintf(why, len, "no value");
    rc = -1;
  }
  if (rc != 0) {
    free(v);
    return -1;
  }
  *vp = v;
  *np = n;
  return 0;
}

void
cli_only_columns(cli_ctx *c, const char *only,
                 int (*find)(const char *name, void *ctx, size_t *k), void *ctx,
                 size_t all, const char *hint, size_t *cols, size_t max,
                 size_t *n)
{
  *n = 0;
  if (!only) {
    for (size_t k = 0; k < all && k < max; k++)
      cols[(*n)++] = k;
    return;
  }
  char **names;
  size_t nn;
  if (cli_parse_names(only, &names, &nn)) {
    cli_usage(c, "--only: '%s' is not a comma list of column names", only);
    return;
  }
  for (size_t q = 0; q < nn; q++) {
    size_t k;
    if (find(names[q], ctx, &k) != 0)
      cli_usage(c, "--only: no column '%s'%s", names[q], hint);
    else if (*n < max)
      cols[(*n)++] = k;
  }
  cli_free_names(names, nn);
}

int
cli_parse_names(const char *s, char ***namesp, size_t *np)
{
  *namesp = NULL;
  *np = 0;
  if (!s || !*s)
    return -1;
  size_t cap = 1;
  for (const char *p = s; *p; p++)
    cap += (*p == ',');
  char **names = calloc(cap, sizeof *names);
  if (!names)
    return -1;
  size_t n = 0;
  const char *p = s;
  for (;;) {
    const char *q = strchr(p, ',');
    size_t len = q ? (size_t)(q - p) : strlen(p);
    if (len == 0) {
      cli_free_names(names, n);
      return -1;
    }
    names[n] = malloc(len + 1);
    if (!names[n]) {
      cli_free_names(names, n);
      return -1;
    }
    memcpy(names[n], p, len);
    names[n++][len] = '\0';
    if (!q)
      break;
    p = q + 1;
  }
  *namesp = names;
  *np = n;
  return 0;
}

void
cli_free_names(char **names, size_t n)
{
  if (!names)
    return;
  for (size_t k = 0; k < n; k++)
    free(names[k]);
  free(names);
}

int
cli_parse_axis(const char *s, double axis[3])
{
  if (s && s[0] && !s[1]) {
    double unit[3] = { 0, 0, 0 };
    switch (s[0]) {
    case 'x':
      unit[0] = 1;
      break;
    case 'y':
      unit[1] = 1;
      break;
    case 'z':
      unit[2] = 1;
      break;
    default:
      return -1;
    }
    memcpy(axis, unit, sizeof unit);
    return 0;
  }
  double *v;
  size_t n;
  if (cli_parse_doubles(s, &v, &n) != 0)
    return -1;
  if (n != 3) {
    free(v);
    return -1;
  }
  double norm = hypot(hypot(v[0], v[1]), v[2]);
  if (!(norm > 0) || !isfinite(norm)) {
    free(v);
    return -1;
  }
  for (int k = 0; k < 3; k++)
    axis[k] = v[k] / norm;
  free(v);
  return 0;
}

void
cli_output_init(cli_output *o)
{
  o->output = NULL;
  o->format = GN_TABLE_FORMAT_TSV;
  o->precision = 17;
  o->header = 1;
}

int
cli_output_option(cli_ctx *c, cli_output *o, int opt, const char *arg)
{
  long p;
  switch (opt) {
  case 'o':
    o->output = arg;
    return 1;
  case CLI_OPT_FORMAT:
    switch (cli_option_pick(c, "format", arg,
                            (const char *const[]){ "tsv", "csv", NULL })) {
    case 0:
      o->format = GN_TABLE_FORMAT_TSV;
      break;
    case 1:
      o->format = GN_TABLE_FORMAT_CSV;
      break;
    }
    return 1;
  case CLI_OPT_PRECISION:
    if (cli_parse_long(arg, &p) || p < 1 || p > 17)
      cli_usage(c, "--precision: '%s' is not a whole number from 1 to 17", arg);
    else
      o->precision = (int)p;
    return 1;
  case CLI_OPT_NOHEADER:
    o->header = 0;
    return 1;
  default:
    return 0;
  }
}

gn_table_writer *
cli_table_open(const cli_ctx *c, const cli_output *o)
{
  gn_table_writer *w;
  gn_errctx e;
  gn_errctx_clear(&e);
  if (gn_table_writer_open(&w, o->output, o->format, &e) != GN_OK) {
    cli_input_error(c, &e);
    return NULL;
  }
  gn_table_writer_set_precision(w, o->precision);
  gn_table_writer_set_header(w, o->header);
  gn_table_comment(w, "granum %s %s", c->cmd, gn_version());
  gn_table_comment(w, "command: %s", c->cmdline);
  return w;
}

int
cli_table_close(const cli_ctx *c, gn_table_writer **w, int status_so_far)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  int rc = gn_table_writer_close(w, status_so_far == CLI_EXIT_OK, &e);
  if (rc != GN_OK) {
    cli_input_error(c, &e);
    return status_so_far ? status_so_far : CLI_EXIT_INPUT;
  }
  return status_so_far;
}

int
cli_version(const cli_ctx *c)
{
  printf("granum %s %s\n", c->cmd, gn_version());
  return CLI_EXIT_OK;
}

/* The --contacts arguments in the order given: a process-wide list (one
 * command per process), freed at exit. */
static const char **contacts_list;
static int ncontacts_list;

static void
contacts_free(void)
{
  free(contacts_list);
  contacts_list = NULL;
  ncontacts_list = 0;
}

int
cli_contacts_add(const char *arg)
{
  const char **l
      = realloc(contacts_list, (size_t)(ncontacts_list + 1) * sizeof *l);
  if (!l)
    return -1;
  if (!contacts_list)
    atexit(contacts_free);
  contacts_list = l;
  contacts_list[ncontacts_list++] = arg;
  return 0;
}

int
cli_contacts(const char *const **list)
{
  *list = contacts_list;
  return ncontacts_list;
}

int
cli_input_option(cli_ctx *c, gn_io_reader_opts *o, int opt, const char *arg)
{
  switch (opt) {
  case 'F':
  case CLI_OPT_INFORMAT:
    if (gn_io_format_parse(arg, &o->format) != GN_OK) {
      char names[256];
      cli_usage(c, "--in-format: '%s' is not one of %s", arg,
                cli_format_names(names, sizeof names));
    }
    return 1;
  case CLI_OPT_CONTACTS:
    /* the first is the contact file; every one given is kept for a
     * series (cli_loop_files pairs them with the particle files) */
    if (!o->path2)
      o->path2 = arg;
    if (cli_contacts_add(arg) != 0)
      cli_usage(c, "--contacts: out of memory");
    return 1;
  case CLI_OPT_MAP:
    o->map = arg;
    return 1;
  case CLI_OPT_PRESET:
    o->preset = arg;
    return 1;
  case CLI_OPT_DEDUP:
    o->dedup = 1;
    return 1;
  default:
    return 0;
  }
}

void
cli_walls_help(FILE *fp)
{
  fputs("      --walls FILE       wall contacts: the dump local of LIGGGHTS's\n"
        "                         compute wall/gran/local, paired by step;\n"
        "                         a series: a quoted wildcard, by step\n"
        "      --walls-keys KEYS  the keywords of that compute, comma list\n"
        "                         (pos, id, force needed; delta used)\n"
        "                         [pos,vel,id,force: no keywords]\n",
        fp);
}

int
cli_walls_option(cli_loop *L, int opt, const char *arg)
{
  if (opt == CLI_OPT_WALLS)
    L->walls = arg;
  else if (opt == CLI_OPT_WALLS_KEYS)
    L->walls_keys = arg;
  else
    return 0;
  return 1;
}

int
cli_dump_getopt(cli_ctx *c, int argc, char **argv, const char *optstring,
                const struct option *longopts, cli_output *out, cli_loop *L,
                void (*usage)(FILE *), int *done)
{
  int opt;
  while ((opt = cli_getopt(c, argc, argv, optstring, longopts)) != -1) {
    if (cli_output_option(c, out, opt, optarg)
        || cli_input_option(c, &L->in, opt, optarg)
        || cli_walls_option(L, opt, optarg))
      continue;
    if (opt == 'h') {
      usage(stdout);
      *done = CLI_EXIT_OK;
      return -1;
    }
    if (opt == 'V') {
      *done = cli_version(c);
      return -1;
    }
    return opt;
  }
  return -1;
}

/* The registry's names (titles = 0) or titles joined by sep, after
 * `first` (may be ""). */
static const char *
format_list(char *buf, size_t len, const char *first, const char *sep,
            int titles)
{
  size_t n = (size_t)snprintf(buf, len, "%s", first);
  for (size_t k = 0; k < gn_io_format_count() && n < len; k++) {
    const gn_io_format_info *f = gn_io_format_get(k);
    n += (size_t)snprintf(buf + n, len - n, "%s%s", n ? sep : "",
                          titles ? f->title : f->name);
  }
  return buf;
}

const char *
cli_format_names(char *buf, size_t len)
{
  return format_list(buf, len, "auto", " ", 0);
}

const char *
cli_format_titles(char *buf, size_t len)
{
  return format_list(buf, len, "", ", ", 1);
}

void
cli_input_help(FILE *fp)
{
  /* "auto" and the registry's names filled into the option's text, in
   * lines of at most 75 columns */
  const char *indent = "                         ";
  const char *tail = "[auto: from the content, else the name]";
  int col = fprintf(fp, "  -F, --in-format FMT    dump format:");
  for (size_t k = 0; k <= gn_io_format_count(); k++) {
    const char *w = k == 0 ? "auto" : gn_io_format_get(k - 1)->name;
    if (col + 1 + (int)strlen(w) > 75)
      col = fprintf(fp, "\n%s%s", indent, w) - 1;
    else
      col += fprintf(fp, " %s", w);
  }
  if (col + 1 + (int)strlen(tail) > 75)
    fprintf(fp, "\n%s%s\n", indent, tail);
  else
    fprintf(fp, " %s\n", tail);
  fputs(
      "      --contacts FILE    the contact file of two-file formats (LAMMPS\n"
      "                         dump local, also beside H5MD; MercuryDPM\n"
      "                         .fstat); a series: a quoted wildcard or once\n"
      "                         per FILE, by step; a LAMMPS atom dump or a\n"
      "                         .data without it: read without contacts (nan)\n"
      "      --map KEY=COL,...  contact columns of a LAMMPS/LIGGGHTS dump "
      "local;\n"
      "                         wall=f_ID|none: fix wall/gran contacts\n"
      "      --preset NAME      a named column map (e.g. lammps-hooke)\n"
      "      --dedup            keep a contact pair listed twice once (its "
      "first\n"
      "                         listing) [an error]\n",
      fp);
}

int
cli_in_domain(double x, cli_domain d)
{
  switch (d) {
  case CLI_REAL:
    return isfinite(x);
  case CLI_POSITIVE:
    return isfinite(x) && x > 0;
  case CLI_NONNEG:
    return isfinite(x) && x >= 0;
  case CLI_WIDTH:
    return x >= 1.0; /* false for NaN; +inf allowed */
  case CLI_FRACTION:
    return x > 0 && x < 1; /* false for NaN */
  case CLI_UNIT:
    return x >= 0 && x <= 1;
  case CLI_EXPONENT:
    return x > 0 && x <= 1;
  case CLI_C1:
    return x >= 0 && x <= 100;
  case CLI_OPEN01:
    return x > 0 && x < 1;
  case CLI_TOL01:
    return x >= 0 && x < 1;
  }
  return 0;
}

const char *
cli_domain_name(cli_domain d)
{
  switch (d) {
  case CLI_REAL:
    return "a finite number";
  case CLI_POSITIVE:
    return "a finite number > 0";
  case CLI_NONNEG:
    return "a finite number >= 0";
  case CLI_WIDTH:
    return "a width >= 1 (inf allowed)";
  case CLI_FRACTION:
    return "a volume fraction 0 < x < 1";
  case CLI_UNIT:
    return "a number in [0, 1]";
  case CLI_EXPONENT:
    return "an exponent in (0, 1]";
  case CLI_C1:
    return "a number in [0, 100]";
  case CLI_OPEN01:
    return "a number in (0, 1)";
  case CLI_TOL01:
    return "a number in [0, 1)";
  }
  return "a number";
}

int
cli_rows_begin(gn_table_writer *w, gn_errctx *e)
{
  int st = gn_table_hold(w);
  if (st != GN_OK)
    return gn_error_set(e, st, NULL, 0, "%s", gn_strerror(st));
  return GN_OK;
}

int
cli_rows_end(gn_table_writer *w, long step, const char *inf_col,
             const char *out, gn_errctx *e)
{
  const char *inf = inf_col ? inf_col : gn_table_held_inf(w);
  if (inf) {
    int st = gn_error_set(e, GN_ERANGE, NULL, 0,
                          "step %ld: %s overflows the range of a double "
                          "(inf); no row written",
                          step, inf);
    gn_table_release(w, 0);
    return st;
  }
  if (gn_table_release(w, 1) != GN_OK)
    return gn_error_set(e, GN_EIO, out ? out : "<stdout>", 0, "write error");
  return GN_OK;
}

int
cli_check_gamma_p(const cli_ctx *c, double gamma_p, double nuc,
                  const char *what)
{
  if (isnan(gamma_p) || !(nuc > 0 && nuc < 1))
    return 0;
  double xmax = -log(nuc); /* -eps_v at nu = 1 */
  if (fabs(gamma_p) * xmax < 1)
    return 0;
  cli_error(c,
            "%s: gamma_p = %g is outside Eq. 10's domain |gamma_p| < "
            "1/ln(1/nuc) = %.4g for nuc = %g (the non-linear term of p* "
            "would outgrow the linear one before nu = 1)",
            what, gamma_p, 1 / xmax, nuc);
  return -1;
}

int
cli_option_double(cli_ctx *c, const char *opt, const char *arg, cli_domain d,
                  double *v)
{
  double x;
  if (cli_parse_double(arg, &x) != 0 || !cli_in_domain(x, d)) {
    cli_usage(c, "--%s: '%s' is not %s", opt, arg ? arg : "",
              cli_domain_name(d));
    return -1;
  }
  *v = x;
  return 0;
}

int
cli_option_long(cli_ctx *c, const char *opt, const char *arg, long lo, long hi,
                long *v)
{
  long l;
  if (cli_parse_long(arg, &l) != 0 || l < lo || l > hi) {
    if (hi == LONG_MAX)
      cli_usage(c, "--%s: '%s' is not a whole number >= %ld", opt,
                arg ? arg : "", lo);
    else
      cli_usage(c, "--%s: '%s' is not a whole number in [%ld, %ld]", opt,
                arg ? arg : "", lo, hi);
    return -1;
  }
  *v = l;
  return 0;
}

int
cli_option_pick(cli_ctx *c, const char *opt, const char *arg,
                const char *const *names)
{
  size_t n = 0;
  for (; names[n]; n++)
    if (arg && strcasecmp(arg, names[n]) == 0)
      return (int)n;
  char list[256];
  cli_join_names(list, sizeof list, names, n);
  cli_usage(c, "--%s: '%s' is not %s", opt, arg ? arg : "", list);
  return -1;
}

int
cli_option_int(cli_ctx *c, const char *opt, const char *arg, long lo, long hi,
               int *v)
{
  long l;
  if (cli_option_long(c, opt, arg, lo, hi, &l) != 0)
    return -1;
  *v = (int)l;
  return 0;
}

int
cli_option_vec3(cli_ctx *c, const char *opt, const char *arg, const char *what,
                double v[3])
{
  char **s;
  size_t n;
  double x[3];
  int bad = cli_parse_names(arg, &s, &n) || n != 3;
  for (size_t k = 0; !bad && k < 3; k++)
    bad = cli_parse_double(s[k], &x[k]) || !isfinite(x[k]);
  if (n)
    cli_free_names(s, n);
  if (bad) {
    cli_usage(c, "--%s: '%s' is not three numbers %s", opt, arg ? arg : "",
              what);
    return -1;
  }
  memcpy(v, x, sizeof x);
  return 0;
}

int
cli_option_doubles(cli_ctx *c, const char *opt, const char *arg, cli_domain d,
                   double **v, size_t *n)
{
  free(*v);
  *v = NULL;
  *n = 0;
  double *x;
  size_t m;
  char why[256];
  if (cli_parse_doubles_why(arg, &x, &m, why, sizeof why) != 0) {
    cli_usage(c, "--%s: '%s' is not a list a,b,c or a range lo:hi:step: %s",
              opt, arg ? arg : "", why);
    return -1;
  }
  for (size_t k = 0; k < m; k++)
    if (!cli_in_domain(x[k], d)) {
      if (m == 1)
        cli_usage(c, "--%s: '%s' is not %s", opt, arg, cli_domain_name(d));
      else
        cli_usage(c, "--%s: %g (in '%s') is not %s", opt, x[k], arg,
                  cli_domain_name(d));
      free(x);
      return -1;
    }
  *v = x;
  *n = m;
  return 0;
}

/* A missing argument is collected with the other usage errors; an unknown
 * option ends the parsing at once (its one line and the hint, exit 2):
 * what follows it cannot be read right (its argument, if it takes one,
 * would be taken for a FILE and bring messages of its own). */
static void
getopt_error(cli_ctx *c, int opt, char *const *argv)
{
  const char *arg = optind > 0 ? argv[optind - 1] : "";
  if (opt == ':') {
    cli_usage(c, "option '%s' needs an argument", arg);
    return;
  }
  if (optopt && optopt < 128 && strncmp(arg, "--", 2) != 0)
    cli_usage(c, "unknown option '-%c'", optopt);
  else
    cli_usage(c, "unknown option '%s'", arg);
  fflush(stdout);
  exit(cli_usage_exit(c));
}

int
cli_getopt(cli_ctx *c, int argc, char *const *argv, const char *optstring,
           const struct option *longopts)
{
  /* a leading ':' makes getopt tell a missing argument from an unknown
   * option; opterr = 0 keeps it quiet */
  char os[128];
  snprintf(os, sizeof os, "%s%s", optstring[0] == ':' ? "" : ":", optstring);
  opterr = 0;
  for (;;) {
    int opt = getopt_long(argc, argv, os, longopts, NULL);
    if (opt != '?' && opt != ':')
      return opt;
    getopt_error(c, opt, argv);
  }
}

int
cli_table_reader_open(const cli_ctx *c, gn_table_reader **r, const char *path,
                      const char *label)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  int st = gn_table_reader_open(r, path, label, &e);
  if (st != GN_OK)
    cli_input_error(c, &e);
  return st;
}

long
cli_find_column(const cli_ctx *c, const gn_table_reader *r, const char *label,
                const char *name, const char *hint)
{
  long k = gn_table_reader_find(r, name);
  if (k >= 0)
    return k;
  size_t nc = gn_table_reader_ncols(r);
  if (nc == 0) {
    cli_error(c, "%s: empty input: no line of column names", label);
    return -1;
  }
  char list[512] = "";
  size_t len = 0;
  for (size_t j = 0; j < nc && len + 8 < sizeof list; j++) {
    int m = snprintf(list + len, sizeof list - len, "%s%s", j ? " " : "",
                     gn_table_reader_colname(r, j));
    if (m < 0 || (size_t)m >= sizeof list - len) {
      memcpy(list + sizeof list - 5, "...", 4);
      break;
    }
    len += (size_t)m;
  }
  long line = gn_table_reader_names_line(r);
  if (line > 0)
    cli_error(c, "%s:%ld: no column '%s' (columns: %s)%s%s", label, line, name,
              list, hint ? "; " : "", hint ? hint : "");
  else
    cli_error(c, "%s: no column '%s' (columns: %s)%s%s", label, name, list,
              hint ? "; " : "", hint ? hint : "");
  return -1;
}

void
cli_format_double(char *buf, size_t len, double v)
{
  for (int p = 15; p <= 17; p++) {
    snprintf(buf, len, "%.*g", p, v);
    if (strtod(buf, NULL) == v || isnan(v))
      break;
  }
}

cli_numbuf
cli_num(double x)
{
  cli_numbuf b = { { 0 } };
  cli_format_double(b.s, sizeof b.s, x);
  return b;
}

void
cli_help_item(FILE *fp, const char *opt, const char *fmt, ...)
{
  static const char indent[] = "                         "; /* 25 */
  char text[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  int col;
  if (strlen(opt) + 2 <= sizeof indent - 1)
    col = fprintf(fp, "%-25s", opt);
  else
    col = fprintf(fp, "%s\n%s", opt, indent) - (int)strlen(opt) - 1;
  char *save = NULL;
  int first = 1;
  for (char *w = strtok_r(text, " ", &save); w;
       w = strtok_r(NULL, " ", &save)) {
    int n = (int)strlen(w);
    if (!first && col + 1 + n > 75)
      col = fprintf(fp, "\n%s%s", indent, w) - 1;
    else
      col += fprintf(fp, first ? "%s" : " %s", w);
    first = 0;
  }
  fputc('\n', fp);
}

void
cli_join_names(char *buf, size_t len, const char *const *names, size_t n)
{
  size_t o = 0;
  if (len == 0)
    return;
  buf[0] = '\0';
  for (size_t k = 0; k < n && o < len; k++) {
    const char *sep = k == 0 ? "" : k + 1 == n ? " or " : ", ";
    int w = snprintf(buf + o, len - o, "%s%s", sep, names[k]);
    if (w < 0)
      break;
    o += (size_t)w;
  }
}
