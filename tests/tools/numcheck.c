/* numcheck.c -- the numeric checks of the shell tests (tests/tools/lib.sh).
 *
 *   numcheck near A B RELTOL   |A - B| <= RELTOL * max(|B|, 1e-300)
 *   numcheck abs A B TOL       |A - B| <= TOL
 *   numcheck lt|le|gt|ge A B   A < B, A <= B, A > B, A >= B
 *                              (near, abs: A B TOL may be repeated, lt ...
 *                              ge: A B; every one must hold, checked in
 *                              turn: the status of the first that does
 *                              not, as `CHECK A B && CHECK C D` -- one
 *                              process for a list of values)
 *   numcheck finite A...       every A is a finite number
 *   numcheck rows RELTOL ABSTOL
 *                              stdin has at least one line and every line is
 *                              two numbers A B with
 *                              |A - B| <= RELTOL * |B| + ABSTOL
 *   numcheck output RELTOL EXPECTED GOT [fold]
 *                              the text GOT is the text EXPECTED (a man
 *                              page example's output, see below)
 *
 * Exit status 0 when the relation holds, 1 when it does not, 2 when an
 * argument is not a finite decimal number (NaN, Inf, empty, "abc", "1e",
 * leading or trailing blanks, hexadecimal), with a message on stderr.  It
 * replaces an awk expression: awk turns "nan" into NaN (mawk compares it as
 * inside any tolerance) and "" into 0 or a string, so a missing or broken
 * value could pass.  C's strtod and isfinite decide here, the same whatever
 * awk the machine has.
 */
/*
 * numcheck output compares a command's output GOT with the output a man
 * page shows for it, EXPECTED (tests/tools/examples.sh; the convention is
 * in HACKING, section 11):
 *   - lines are compared as blank-separated fields, so that a page may
 *     align columns with spaces where the program writes TABs;
 *   - with "fold", an expected line that begins with a blank continues
 *     the line before (a row folded in the page);
 *   - an expected line "..." stands for any number of lines (none too):
 *     it skips output lines up to the first that matches the line after
 *     it (or the rest of the output when it is the last line);
 *   - an expected line whose last field is "..." matches a line that
 *     begins with its other fields;
 *   - two fields that are both finite decimal numbers match when
 *     |G - E| <= RELTOL |E| + u, u one unit in the last printed digit of
 *     the one with more digits (an integer written without a point or
 *     exponent has none: two such integers -- counts, steps, ids -- must
 *     be equal); any other field (nan, a name) must be the same text.
 * Exit status 0 when they match, 1 when they do not (the first line that
 * differs named on stderr), 2 on a usage error or unreadable file.
 */
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <regex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

static int
number(const char *s, double *x)
{
  char *end;
  if (s[0] == '\0' || isspace((unsigned char)s[0]) || strpbrk(s, "xX")) {
    fprintf(stderr, "numcheck: '%s' is not a decimal number\n", s);
    return 0;
  }
  errno = 0;
  *x = strtod(s, &end);
  if (*end != '\0') {
    fprintf(stderr, "numcheck: '%s' is not a decimal number\n", s);
    return 0;
  }
  if (!isfinite(*x)) {
    fprintf(stderr, "numcheck: '%s' is not a finite number\n", s);
    return 0;
  }
  return 1; /* an underflow to 0 or a subnormal is still the number */
}

static int
usage(void)
{
  fputs("usage: numcheck near|abs A B TOL... | lt|le|gt|ge A B... | finite "
        "A... | "
        "rows RELTOL ABSTOL <PAIRS | output RELTOL EXPECTED GOT [fold]\n",
        stderr);
  return 2;
}

/* numcheck rows: the pairs of stdin, one a line, blank-separated */
static int
rows(double rel, double abst)
{
  char line[1024];
  long n = 0;
  while (fgets(line, sizeof line, stdin)) {
    n++;
    size_t len = strcspn(line, "\n");
    if (line[len] != '\n' && !feof(stdin)) {
      fprintf(stderr, "numcheck: line %ld is too long\n", n);
      return 2;
    }
    line[len] = '\0';
    char *save = NULL, *f[3];
    f[0] = strtok_r(line, " \t", &save);
    f[1] = f[0] ? strtok_r(NULL, " \t", &save) : NULL;
    f[2] = f[1] ? strtok_r(NULL, " \t", &save) : NULL;
    if (!f[1] || f[2]) {
      fprintf(stderr, "numcheck: line %ld is not two values\n", n);
      return 2;
    }
    double a, b;
    if (!number(f[0], &a) || !number(f[1], &b)) {
      fprintf(stderr, "numcheck: (line %ld)\n", n);
      return 2;
    }
    if (!(fabs(a - b) <= rel * fabs(b) + abst)) {
      fprintf(stderr,
              "numcheck: line %ld: %s and %s differ by %.3g (tolerance "
              "%g |B| + %g)\n",
              n, f[0], f[1], fabs(a - b), rel, abst);
      return 1;
    }
  }
  if (n == 0) {
    fputs("numcheck: no rows\n", stderr);
    return 2;
  }
  return 0;
}

/* ---- numcheck output ---------------------------------------------------- */

typedef struct {
  char **f; /* fields */
  int n;
  int prefix; /* the last field was "...": match a line beginning so */
  int skip;   /* the line "...": any number of lines */
  long no;    /* line number in its file (the first of a folded row) */
} text_line;

typedef struct {
  text_line *l;
  int n;
  char *buf;
} text;

static void
text_free(text *t)
{
  for (int i = 0; i < t->n; i++)
    free(t->l[i].f);
  free(t->l);
  free(t->buf);
}

/* reads the whole file into t->buf and splits it into lines of fields;
 * expected: mark "..." lines and prefixes; fold: a line beginning with a
 * blank continues the line before */
static int
text_read(const char *path, int expected, int fold, text *t)
{
  FILE *fp = fopen(path, "r");
  t->l = NULL;
  t->n = 0;
  t->buf = NULL;
  if (!fp) {
    fprintf(stderr, "numcheck: cannot read %s\n", path);
    return 0;
  }
  size_t cap = 4096, len = 0;
  t->buf = malloc(cap);
  size_t k;
  while (t->buf && (k = fread(t->buf + len, 1, cap - len - 1, fp)) > 0) {
    len += k;
    if (cap - len < 2) {
      char *b = realloc(t->buf, 2 * cap);
      if (!b) {
        free(t->buf);
        t->buf = NULL;
        break;
      }
      t->buf = b;
      cap *= 2;
    }
  }
  fclose(fp);
  if (!t->buf) {
    fputs("numcheck: out of memory\n", stderr);
    return 0;
  }
  t->buf[len] = '\0';
  int lcap = 0;
  long no = 0;
  char *p = t->buf;
  while (*p) {
    char *e = strchr(p, '\n');
    if (e)
      *e = '\0';
    no++;
    size_t lead = strspn(p, " \t");
    int cont = fold && t->n > 0 && lead > 0 && strcmp(p + lead, "...") != 0;
    /* the fields of this line */
    char *save = NULL, *w;
    int first = 1;
    if (!cont) {
      if (t->n == lcap) {
        lcap = lcap ? 2 * lcap : 64;
        text_line *nl = realloc(t->l, (size_t)lcap * sizeof *nl);
        if (!nl) {
          fputs("numcheck: out of memory\n", stderr);
          return 0;
        }
        t->l = nl;
      }
      t->l[t->n] = (text_line){ NULL, 0, 0, 0, no };
      t->n++;
    }
    text_line *L = &t->l[t->n - 1];
    int fcap = L->n;
    while ((w = strtok_r(first ? p : NULL, " \t\r", &save))) {
      first = 0;
      if (L->n == fcap) {
        fcap = fcap ? 2 * fcap : 16;
        char **nf = realloc(L->f, (size_t)fcap * sizeof *nf);
        if (!nf) {
          fputs("numcheck: out of memory\n", stderr);
          return 0;
        }
        L->f = nf;
      }
      L->f[L->n++] = w;
    }
    if (!e)
      break;
    p = e + 1;
  }
  if (expected)
    for (int i = 0; i < t->n; i++) {
      text_line *L = &t->l[i];
      if (L->n == 1 && strcmp(L->f[0], "...") == 0)
        L->skip = 1;
      else if (L->n > 0 && strcmp(L->f[L->n - 1], "...") == 0) {
        L->prefix = 1;
        L->n--;
      }
    }
  return 1;
}

/* a finite decimal number, quietly; *unit: one unit in its last digit
 * (0 for an integer written without a point or exponent) */
static int
decimal(const char *s, double *x, double *unit)
{
  char *end;
  if (!s[0] || strpbrk(s, "xXpP"))
    return 0;
  errno = 0;
  *x = strtod(s, &end);
  if (*end || end == s || !isfinite(*x))
    return 0;
  const char *dot = strchr(s, '.'), *ex = strpbrk(s, "eE");
  if (!dot && !ex) {
    *unit = 0;
    return 1;
  }
  int dec = 0;
  if (dot)
    for (const char *q = dot + 1; isdigit((unsigned char)*q); q++)
      dec++;
  long e10 = ex ? strtol(ex + 1, NULL, 10) : 0;
  *unit = pow(10.0, (double)(e10 - dec));
  return 1;
}

static int
field_match(const char *e, const char *g, double rel)
{
  double x, y, ux, uy;
  if (decimal(e, &x, &ux) && decimal(g, &y, &uy)) {
    /* the unit of the text with more digits; both integers: exact */
    double u = ux == 0 ? uy : uy == 0 ? ux : fmin(ux, uy);
    return fabs(y - x) <= rel * fabs(x) + u;
  }
  return strcmp(e, g) == 0;
}

static int
line_match(const text_line *e, const text_line *g, double rel)
{
  if (e->prefix ? g->n < e->n : g->n != e->n)
    return 0;
  for (int i = 0; i < e->n; i++)
    if (!field_match(e->f[i], g->f[i], rel))
      return 0;
  return 1;
}

static void
line_print(const char *what, const text_line *L)
{
  fprintf(stderr, "numcheck: %s line %ld:", what, L->no);
  for (int i = 0; i < L->n; i++)
    fprintf(stderr, " %s", L->f[i]);
  fputs(L->prefix ? " ...\n" : "\n", stderr);
}

static int
output(double rel, const char *exp_path, const char *got_path, int fold)
{
  text E, G;
  if (!text_read(exp_path, 1, fold, &E)) {
    text_free(&E);
    return 2;
  }
  if (!text_read(got_path, 0, 0, &G)) {
    text_free(&E);
    text_free(&G);
    return 2;
  }
  int i = 0, j = 0, st = 0;
  while (i < E.n) {
    if (E.l[i].skip) {
      if (i + 1 == E.n) { /* the rest of the output */
        j = G.n;
        i++;
        continue;
      }
      while (j < G.n && !line_match(&E.l[i + 1], &G.l[j], rel))
        j++;
      if (j == G.n) {
        line_print("no output line after '...' matches expected", &E.l[i + 1]);
        st = 1;
        break;
      }
      i++;
      continue;
    }
    if (j == G.n) {
      line_print("the output ends before expected", &E.l[i]);
      st = 1;
      break;
    }
    if (!line_match(&E.l[i], &G.l[j], rel)) {
      line_print("expected", &E.l[i]);
      line_print("got     ", &G.l[j]);
      st = 1;
      break;
    }
    i++;
    j++;
  }
  if (!st && j < G.n) {
    line_print("the output goes on after the expected lines: got", &G.l[j]);
    st = 1;
  }
  text_free(&E);
  text_free(&G);
  return st;
}

static int
check(int argc, char **argv)
{
  double a, b, t;
  if (argc < 2)
    return usage();
  const char *op = argv[1];
  if (strcmp(op, "finite") == 0) {
    if (argc < 3)
      return usage();
    for (int i = 2; i < argc; i++)
      if (!number(argv[i], &a))
        return 2;
    return 0;
  }
  if (strcmp(op, "rows") == 0) {
    if (argc != 4)
      return usage();
    if (!number(argv[2], &a) || !number(argv[3], &b))
      return 2;
    if (a < 0 || b < 0) {
      fputs("numcheck: a tolerance is negative\n", stderr);
      return 2;
    }
    return rows(a, b);
  }
  if (strcmp(op, "output") == 0) {
    if (argc != 5 && !(argc == 6 && strcmp(argv[5], "fold") == 0))
      return usage();
    if (!number(argv[2], &a))
      return 2;
    if (a < 0) {
      fputs("numcheck: a tolerance is negative\n", stderr);
      return 2;
    }
    return output(a, argv[3], argv[4], argc == 6);
  }
  if (strcmp(op, "near") == 0 || strcmp(op, "abs") == 0) {
    if (argc < 5 || (argc - 2) % 3 != 0)
      return usage();
    for (int i = 2; i < argc; i += 3) { /* A B TOL, in turn */
      if (!number(argv[i], &a) || !number(argv[i + 1], &b)
          || !number(argv[i + 2], &t))
        return 2;
      if (t < 0) {
        fprintf(stderr, "numcheck: tolerance '%s' is negative\n", argv[i + 2]);
        return 2;
      }
      double d = fabs(a - b);
      double m = op[0] == 'n' ? fmax(fabs(b), 1e-300) : 1;
      if (!(d <= t * m)) {
        fprintf(stderr,
                "numcheck: %s and %s differ by %.3g (%s tolerance %s)\n",
                argv[i], argv[i + 1], op[0] == 'n' ? d / m : d,
                op[0] == 'n' ? "relative" : "absolute", argv[i + 2]);
        return 1;
      }
    }
    return 0;
  }
  int rel = strcmp(op, "lt") == 0   ? 0
            : strcmp(op, "le") == 0 ? 1
            : strcmp(op, "gt") == 0 ? 2
            : strcmp(op, "ge") == 0 ? 3
                                    : -1;
  if (rel < 0 || argc < 4 || (argc - 2) % 2 != 0)
    return usage();
  for (int i = 2; i < argc; i += 2) { /* A B, in turn */
    if (!number(argv[i], &a) || !number(argv[i + 1], &b))
      return 2;
    int holds = rel == 0   ? a < b
                : rel == 1 ? a <= b
                : rel == 2 ? a > b
                           : a >= b;
    if (!holds) {
      if (argc > 4) /* which pair, when there are several */
        fprintf(stderr, "numcheck: %s %s %s does not hold\n", argv[i], op,
                argv[i + 1]);
      return 1;
    }
  }
  return 0;
}

/* grepq FLAGS PATTERN FILE... (numcheck serve only): the status of
 * `grep -q[FLAGS] PATTERN FILE...` (0 a line selected, 1 none) for what
 * lib.sh's grep sends here: FLAGS among q F E v i x (x only with F), every
 * FILE a regular file.  3: "not decided here, run grep" -- the text or the
 * pattern has a byte that is not ASCII (grep's multibyte rules) or a NUL
 * (its binary files), a file is larger than 4 MB or unreadable, the
 * regular expression is empty or regcomp refuses it (grep's own rules for
 * such patterns differ), or a flag is not one of these.  A line is what
 * grep takes for one: the text between newlines, the last one without its
 * newline too.  The expressions are glibc's regcomp BRE/ERE, the library
 * GNU grep's matchers are specified by. */
static int
ascii_only(const char *p, size_t n)
{
  for (size_t i = 0; i < n; i++)
    if (p[i] == '\0' || (unsigned char)p[i] >= 0x80)
      return 0;
  return 1;
}

static int
grepq(const char *flags, const char *pat, char **files, int nfiles)
{
  int F = 0, E = 0, v = 0, icase = 0, x = 0;
  for (const char *f = flags; *f; f++)
    switch (*f) {
    case 'q':
      break;
    case 'F':
      F = 1;
      break;
    case 'E':
      E = 1;
      break;
    case 'v':
      v = 1;
      break;
    case 'i':
      icase = 1;
      break;
    case 'x':
      x = 1;
      break;
    default:
      return 3;
    }
  size_t plen = strlen(pat);
  if ((x && !F) || (!F && plen == 0) || !ascii_only(pat, plen) || nfiles < 1)
    return 3;
  regex_t re;
  if (!F
      && regcomp(&re, pat,
                 (E ? REG_EXTENDED : 0) | (icase ? REG_ICASE : 0) | REG_NOSUB)
             != 0)
    return 3;
  int st = 1;
  char *buf = NULL;
  for (int k = 0; k < nfiles && st == 1; k++) {
    FILE *fp = fopen(files[k], "rb");
    struct stat sb;
    if (!fp || fstat(fileno(fp), &sb) != 0 || !S_ISREG(sb.st_mode)
        || sb.st_size > 4 * 1024 * 1024) {
      if (fp)
        fclose(fp);
      st = 3;
      break;
    }
    size_t n = (size_t)sb.st_size;
    free(buf);
    buf = malloc(n + 1);
    size_t got = buf ? fread(buf, 1, n, fp) : 0;
    int more = buf && getc(fp) != EOF; /* it grew while read */
    fclose(fp);
    if (!buf || got != n || more || !ascii_only(buf, n)) {
      st = 3;
      break;
    }
    buf[n] = '\0';
    for (char *l = buf; l < buf + n;) {
      char *e = strchr(l, '\n');
      if (e)
        *e = '\0';
      int m;
      if (F && x)
        m = (icase ? strcasecmp(l, pat) : strcmp(l, pat)) == 0;
      else if (F)
        m = (icase ? strcasestr(l, pat) : strstr(l, pat)) != NULL;
      else
        m = regexec(&re, l, 0, NULL, 0) == 0;
      if (m != v) {
        st = 0;
        break;
      }
      if (!e)
        break;
      l = e + 1;
    }
  }
  free(buf);
  if (!F)
    regfree(&re);
  return st;
}

/* table NAME ROW FILE (numcheck serve only): lib.sh's value NAME ROW
 * FILE (ROW >= 1) and column NAME FILE (ROW 0, every row), the rule of
 * their awk: the lines that begin with '#' and the empty ones skipped, the
 * first other line the header (the last field equal to NAME is the
 * column; none: "no column NAME" and status 1), the others the rows, split
 * at TABs (a row without that field: an empty value).  Each value on a
 * line of its own after '|'.  3, nothing written: not decided here (ROW
 * not a number, FILE not a regular ASCII file of at most 4 MB). */
static int
table(const char *name, const char *rowarg, const char *path)
{
  char *end;
  long row = strtol(rowarg, &end, 10);
  if (end == rowarg || *end != '\0' || row < 0)
    return 3;
  FILE *fp = fopen(path, "rb");
  struct stat sb;
  if (!fp || fstat(fileno(fp), &sb) != 0 || !S_ISREG(sb.st_mode)
      || sb.st_size > 4 * 1024 * 1024) {
    if (fp)
      fclose(fp);
    return 3;
  }
  size_t n = (size_t)sb.st_size;
  char *buf = malloc(n + 1);
  size_t got = buf ? fread(buf, 1, n, fp) : 0;
  int more = buf && getc(fp) != EOF;
  fclose(fp);
  if (!buf || got != n || more || !ascii_only(buf, n)) {
    free(buf);
    return 3;
  }
  buf[n] = '\0';
  if (row == 0) { /* a column: at most 300 lines here (the client holds
                     them in a shell variable), awk does longer ones */
    long lines = 0;
    for (size_t i = 0; i < n; i++)
      lines += buf[i] == '\n';
    if (lines > 300) {
      free(buf);
      return 3;
    }
  }
  long col = 0, k = 0; /* col: 1-based, 0 none yet */
  int hdr = 0, st = 0;
  for (char *l = buf; l < buf + n;) {
    char *e = strchr(l, '\n');
    if (e)
      *e = '\0';
    if (l[0] != '#' && l[0] != '\0') {
      if (!hdr) {
        hdr = 1;
        long i = 1;
        for (char *f = l;; i++) {
          char *t = strchr(f, '\t');
          size_t len = t ? (size_t)(t - f) : strlen(f);
          if (len == strlen(name) && strncmp(f, name, len) == 0)
            col = i;
          if (!t)
            break;
          f = t + 1;
        }
        if (!col) {
          printf("no column %s\n", name);
          st = 1;
          break;
        }
      } else if (row == 0 || ++k == row) {
        char *f = l;
        for (long i = 1; i < col && f; i++) {
          f = strchr(f, '\t');
          if (f)
            f++;
        }
        size_t len = f ? strcspn(f, "\t") : 0;
        printf("|%.*s\n", (int)len, f ? f : "");
        if (row != 0)
          break;
      }
    }
    if (!e)
      break;
    l = e + 1;
  }
  free(buf);
  return st;
}

/* numcheck serve: the checks of lib.sh, many in one process (lib.sh's
 * nc: a fork and exec of numcheck cost ~2.5 ms of CPU here, ~840 of them a
 * make check).  Requests on stdin, each a line holding N and then N lines,
 * the arguments of one `numcheck ARG...` (a check, not rows or output:
 * they read stdin and files); after each, its messages and then the line
 * "status S ARGS" on stdout (ARGS its arguments, TAB-separated) (S the exit
 * status the command would have had). The fds above stderr are closed: the
 * server holds no pipe of the test's driver.  It ends at the end of stdin (the
 * test's shell exited). */
static int
serve(void)
{
  char *line = NULL, **args = NULL;
  size_t cap = 0, nargs = 0;
  for (int fd = 3; fd < 1024; fd++)
    close(fd);
  if (dup2(1, 2) < 0) /* the messages go with the status */
    return 2;
  for (;;) {
    ssize_t k = getline(&line, &cap, stdin);
    if (k <= 0)
      break;
    char *end;
    long n = strtol(line, &end, 10);
    if (end == line || *end != '\n' || n < 1 || n > 100000)
      return 2; /* not the protocol: the client's fault, stop */
    for (size_t i = 0; i < nargs; i++)
      free(args[i + 1]);
    char **na = realloc(args, (size_t)(n + 2) * sizeof *na);
    if (!na)
      return 2;
    args = na;
    args[0] = "numcheck";
    nargs = 0;
    for (long i = 0; i < n; i++) {
      k = getline(&line, &cap, stdin);
      if (k <= 0 || line[k - 1] != '\n')
        return 2;
      line[k - 1] = '\0';
      if (!(args[i + 1] = strdup(line)))
        return 2;
      nargs++;
    }
    args[n + 1] = NULL;
    int st;
    if (strcmp(args[1], "table") == 0)
      st = n == 4 ? table(args[2], args[3], args[4]) : 3;
    else if (strcmp(args[1], "grepq") == 0)
      st = n >= 4 ? grepq(args[2], args[3], args + 4, (int)n - 3) : 3;
    else if (strcmp(args[1], "rows") == 0 || strcmp(args[1], "output") == 0
             || strcmp(args[1], "serve") == 0)
      st = usage();
    else
      st = check((int)n + 1, args);
    /* the request's arguments after the status, TAB-separated: the client
       takes only its own, so that what a client killed while it read left
       behind is never taken for the answer to another request */
    printf("status %d ", st);
    for (long i = 1; i <= n; i++)
      printf("%s%s", i > 1 ? "\t" : "", args[i]);
    putchar('\n');
    if (fflush(stdout) != 0)
      return 2;
  }
  return 0;
}

int
main(int argc, char **argv)
{
  if (argc == 2 && strcmp(argv[1], "serve") == 0)
    return serve();
  return check(argc, argv);
}
