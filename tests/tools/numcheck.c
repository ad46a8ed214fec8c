/* numcheck.c -- the numeric checks of the shell tests (tests/tools/lib.sh).
 *
 *   numcheck near A B RELTOL   |A - B| <= RELTOL * max(|B|, 1e-300)
 *   numcheck abs A B TOL       |A - B| <= TOL
 *   numcheck lt|le|gt|ge A B   A < B, A <= B, A > B, A >= B
 *   numcheck finite A...       every A is a finite number
 *   numcheck rows RELTOL ABSTOL
 *                              stdin has at least one line and every line is
 *                              two numbers A B with
 *                              |A - B| <= RELTOL * |B| + ABSTOL
 *
 * Exit status 0 when the relation holds, 1 when it does not, 2 when an
 * argument is not a finite decimal number (NaN, Inf, empty, "abc", "1e",
 * leading or trailing blanks, hexadecimal), with a message on stderr.  It
 * replaces an awk expression: awk turns "nan" into NaN (mawk compares it as
 * inside any tolerance) and "" into 0 or a string, so a missing or broken
 * value could pass.  C's strtod and isfinite decide here, the same whatever
 * awk the machine has.
 */
#include <config.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
  fputs("usage: numcheck near|abs A B TOL | lt|le|gt|ge A B | finite A... | "
        "rows RELTOL ABSTOL <PAIRS\n",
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

int
main(int argc, char **argv)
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
  if (strcmp(op, "near") == 0 || strcmp(op, "abs") == 0) {
    if (argc != 5)
      return usage();
    if (!number(argv[2], &a) || !number(argv[3], &b) || !number(argv[4], &t))
      return 2;
    if (t < 0) {
      fprintf(stderr, "numcheck: tolerance '%s' is negative\n", argv[4]);
      return 2;
    }
    double d = fabs(a - b);
    double m = op[0] == 'n' ? fmax(fabs(b), 1e-300) : 1;
    if (d <= t * m)
      return 0;
    fprintf(stderr, "numcheck: %s and %s differ by %.3g (%s tolerance %s)\n",
            argv[2], argv[3], op[0] == 'n' ? d / m : d,
            op[0] == 'n' ? "relative" : "absolute", argv[4]);
    return 1;
  }
  if (argc != 4)
    return usage();
  if (!number(argv[2], &a) || !number(argv[3], &b))
    return 2;
  if (strcmp(op, "lt") == 0)
    return !(a < b);
  if (strcmp(op, "le") == 0)
    return !(a <= b);
  if (strcmp(op, "gt") == 0)
    return !(a > b);
  if (strcmp(op, "ge") == 0)
    return !(a >= b);
  return usage();
}
