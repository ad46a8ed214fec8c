/* test-io-parse.c -- the exact field parser of the text readers
 * (lib/io/text.c) against the C library's strtod, bit for bit.
 *
 * Reference: glibc strtod, which rounds correctly (round to nearest even)
 * for every decimal input; the parser must give the same bits.  Inputs:
 * random doubles printed with %.17g / %.16e / %.6g / %.3f (the forms dumps
 * use), random digit strings of 1..25 significant digits with exponents
 * -30..30 (these hit the 128-bit paths and their edges), halfway cases
 * (the exact decimal expansion of a midpoint between two doubles, and its
 * neighbours one unit in the last digit away), the ends of the range
 * (subnormals, underflow, DBL_MAX), 19-20 digit integers, an 800-digit
 * mantissa, hexadecimal forms (refused, although strtod takes them), and
 * hand-picked edges.  The short fields of %g and fixed-point dumps (at most
 * 15 bytes, [+-]digits[.digits], up to 8 digits either side: the 16-byte
 * path of gni_text_double_row) once more inside rows: each field followed
 * by a blank or the line's end and more text within its 16 bytes, against
 * strtod on the field alone, with every other byte value put into fields to
 * see them refused as the general scan refuses them.
 */
#include <config.h>

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/text_impl.h"
#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

static uint64_t rng = 0x9e3779b97f4a7c15u;
static uint64_t
next(void)
{
  return tu_xorshift64star(&rng);
}

static long nbad = 0, nchecked = 0;
static char firstbad[128];

/* Both parsers, gni_text_double and gni_text_double_row (the 8-bytes-at-
 * a-time scan of the readers' lines, given the zeros gni_text keeps after
 * a line: buf is zeroed past the string), against strtod. */
static void
check(const char *s)
{
  char buf[128], buf2[128];
  memset(buf2, 0, sizeof buf2);
  snprintf(buf, sizeof buf, "%s", s);
  snprintf(buf2, sizeof buf2 - 16, "%s", s); /* 16 zero bytes after it */
  char *p = buf, *p2 = buf2, *end;
  double got = 0, got2 = 0, ref = strtod(s, &end);
  int rc = gni_text_double(&p, &got);
  int rc2 = gni_text_double_row(&p2, &got2);
  nchecked++;
  int ok = rc == 0 && memcmp(&got, &ref, sizeof got) == 0 && *p == '\0'
           && rc2 == 0 && memcmp(&got2, &ref, sizeof got2) == 0 && *p2 == '\0';
  if (!ok && nbad++ == 0)
    snprintf(firstbad, sizeof firstbad,
             "%s -> %.17g rc %d, row %.17g rc %d (strtod %.17g)", s, got, rc,
             got2, rc2, ref);
}

/* A short field as the 16-byte path of gni_text_double_row takes them: a
 * sign or none, 0..8 digits, a point or none, 0..8 digits (leading and
 * trailing zeros likely), at most 15 bytes; into f (NUL-terminated). */
static void
short_field(char *f)
{
  static const char dig[] = "0123456789000111999";
  int k = 0;
  uint64_t u = next();
  if (u & 1)
    f[k++] = (u & 2) ? '-' : '+';
  int ni = (int)(next() % 9), nf = (int)(next() % 9);
  for (int i = 0; i < ni; i++)
    f[k++] = dig[next() % (sizeof dig - 1)];
  if (nf > 0 || ni == 0 || (next() & 1))
    f[k++] = '.';
  for (int i = 0; i < nf; i++)
    f[k++] = dig[next() % (sizeof dig - 1)];
  if (ni == 0 && nf == 0)
    f[k++] = '7';
  if (k > 15)
    k = 15;
  f[k] = '\0';
}

/* Field f inside a row: f, then a blank (or the line's end) and random
 * text after it, in a buffer with 16 zero bytes after the line (as
 * gni_text keeps them).  gni_text_double_row must give what strtod gives
 * on f alone -- the same bits and the end of f when strtod takes all of f
 * as a finite number; GNI_TEXT_NONFINITE for nan/inf; otherwise
 * GNI_TEXT_NOTNUM -- and the same as gni_text_double on f.  0 when it
 * does; the fault into why. */
static int
check_in_row(const char *f, char *why, size_t whylen)
{
  static const char tail[] = "0123456789.-+eE x\t";
  char line[96];
  size_t n = strlen(f);
  memset(line, 0, sizeof line);
  memcpy(line, f, n);
  int sep = (int)(next() % 3);
  if (sep < 2) { /* ' ' or '\t', then more fields; else the line ends */
    line[n] = sep ? '\t' : ' ';
    size_t more = next() % 30;
    for (size_t k = 0; k < more; k++)
      line[n + 1 + k] = tail[next() % (sizeof tail - 1)];
  }
  char alone[64], *end;
  snprintf(alone, sizeof alone, "%s", f);
  double ref = strtod(alone, &end);
  int hex = strpbrk(alone, "xX") != NULL;
  /* a control character first is no number (strtod would skip it) */
  int ctl = n > 0 && (unsigned char)alone[0] <= ' ';
  int want = end == alone + n && n > 0 && !hex && !ctl
                 ? (isfinite(ref) ? 0 : GNI_TEXT_NONFINITE)
                 : GNI_TEXT_NOTNUM;
  char *p = line, *q = alone;
  double a = 0, b = 0;
  int ra = gni_text_double_row(&p, &a), rb = gni_text_double(&q, &b);
  int ok = ra == want && rb == want;
  if (ok && want == 0)
    ok = memcmp(&a, &ref, sizeof a) == 0 && memcmp(&b, &ref, sizeof b) == 0
         && p == line + n;
  if (!ok)
    snprintf(why, whylen,
             "'%s' + '%s': rc %d/%d, want %d, %.17g/%.17g "
             "(strtod %.17g)",
             f, line + n, ra, rb, want, a, b, ref);
  return ok ? 0 : 1;
}

/* A random string of the characters numbers are made of (digits, sign,
 * point, exponent, blank, a letter), parsed as a field by both parsers:
 * where strtod takes the whole field (up to a blank or the end) as a
 * finite number, both must give its bits and stop where it stops; where
 * it is not finite, both must say non-finite; where strtod stops inside
 * the field or takes nothing, both must refuse it; and the two parsers
 * must agree on everything, the end of the field too.  0 when they do. */
static long nnumbers = 0;
static int
check_random_string(char *why, size_t whylen)
{
  static const char alpha[] = "0123456789000000000011111.....--++eeEE  \tx";
  char t[48], u[64];
  int len = (int)(next() % 30);
  for (int i = 0; i < len; i++)
    t[i] = alpha[next() % (sizeof alpha - 1)];
  t[len] = '\0';
  if (t[0] == ' ' || t[0] == '\t') /* a field begins at a non-blank */
    t[0] = '7';
  memset(u, 0, sizeof u);
  memcpy(u, t, (size_t)len + 1);
  char *end;
  double ref = strtod(t, &end);
  const char *fe = t;
  while (*fe && *fe != ' ' && *fe != '\t')
    fe++;
  int hex = strpbrk(t, "xX") != NULL && strpbrk(t, "xX") < fe;
  int want = end == fe && end > t && !hex
                 ? (isfinite(ref) ? 0 : GNI_TEXT_NONFINITE)
                 : GNI_TEXT_NOTNUM;
  char *p = t, *q = u;
  double a = 0, b = 0;
  int ra = gni_text_double(&p, &a), rb = gni_text_double_row(&q, &b);
  int ok = ra == want && rb == want && p - t == q - u;
  if (ok && want == 0)
    ok = memcmp(&a, &ref, sizeof a) == 0 && memcmp(&b, &ref, sizeof b) == 0
         && p == fe;
  nnumbers += want == 0;
  if (!ok)
    snprintf(why, whylen, "'%s': rc %d/%d, want %d, %.17g/%.17g (strtod %.17g)",
             t, ra, rb, want, a, b, ref);
  return ok ? 0 : 1;
}

static void
check_random_digits(int ndig, int exp10)
{
  char s[64];
  int k = 0;
  if (next() & 1)
    s[k++] = '-';
  for (int i = 0; i < ndig; i++) {
    s[k++] = (char)('0' + next() % 10);
    if (i == 0 && ndig > 1 && (next() & 1))
      s[k++] = '.', exp10 -= ndig - 1;
  }
  snprintf(s + k, sizeof s - (size_t)k, "e%d", exp10);
  check(s);
}

static uint64_t
p10(int k)
{
  uint64_t x = 1;
  while (k-- > 0)
    x *= 10;
  return x;
}

int
main(void)
{
  char s[64];
  /* random doubles in the forms dumps use */
  for (int n = 0; n < 200000; n++) {
    uint64_t u = next();
    double d;
    /* uniform bits over a useful range of exponents: 1e-30 .. 1e30 */
    int ex = (int)(next() % 200) - 100;
    d = ldexp((double)(u >> 11) / 9007199254740992.0 + 0.5, ex);
    if (next() & 1)
      d = -d;
    snprintf(s, sizeof s, "%.17g", d);
    check(s);
    snprintf(s, sizeof s, "%.16e", d);
    check(s);
    snprintf(s, sizeof s, "%.6g", d);
    check(s);
    snprintf(s, sizeof s, "%.3f", fmod(d, 1e6));
    check(s);
  }
  tap_ok(nbad == 0, "printed random doubles: %ld of %ld differ from strtod%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");
  nbad = nchecked = 0;
  for (int n = 0; n < 200000; n++)
    check_random_digits(1 + (int)(next() % 25), (int)(next() % 61) - 30);
  tap_ok(nbad == 0, "random digit strings: %ld of %ld differ from strtod%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");
  /* exact halfway cases: d = m 2^e (m of 53 bits), the midpoint
   * (2m+1) 2^(e-1) printed exactly with 1-e decimals (a dyadic rational has
   * a finite decimal expansion; long double holds its 54 bits exactly) */
  nbad = nchecked = 0;
  for (int n = 0; n < 100000; n++) {
    int e = (int)(next() % 31) - 20;
    uint64_t mm = (next() >> 11) | (UINT64_C(1) << 52);
    long double mid = ldexpl((long double)(2 * mm + 1), e - 1);
    char t[96];
    snprintf(t, sizeof t, "%.*Lf", e < 1 ? 1 - e : 0, mid);
    check(t);
  }
  tap_ok(nbad == 0, "exact halfway strings: %ld of %ld differ from strtod%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");
  /* 17- to 19-digit strings around halfway points (the sticky-bit path) */
  nbad = nchecked = 0;
  for (int n = 0; n < 100000; n++) {
    double d = ldexp((double)(next() >> 11) + 0.5, -53 - (int)(next() % 40));
    long double mid = (long double)d;
    snprintf(s, sizeof s, "%.18Le", mid);
    check(s);
    snprintf(s, sizeof s, "%.17Le", mid);
    check(s);
  }
  tap_ok(nbad == 0, "19-digit near-halfway strings: %ld of %ld differ%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");

  /* the ends of the double range: random digit strings of 1..40 digits
   * with exponents from -345 to 310 (subnormals, underflow to 0, DBL_MAX
   * and its neighbours; those that overflow strtod to inf are left to the
   * non-finite checks below), and every double's bits printed with 1..17
   * digits (uniform over all exponents, subnormals included) */
  nbad = nchecked = 0;
  for (int n = 0; n < 100000; n++) {
    char t[96];
    int ndig = 1 + (int)(next() % 40), k = 0, ex = (int)(next() % 656) - 345;
    if (next() & 1)
      t[k++] = (next() & 1) ? '-' : '+';
    for (int i = 0; i < ndig; i++) {
      t[k++] = (char)('0' + next() % 10);
      if (i == 0 && (next() & 1))
        t[k++] = '.';
    }
    snprintf(t + k, sizeof t - (size_t)k, "e%d", ex);
    if (isfinite(strtod(t, NULL)))
      check(t);
    uint64_t bits = next() & ~(UINT64_C(1) << 63);
    double d;
    memcpy(&d, &bits, sizeof d);
    if (isfinite(d)) {
      snprintf(t, sizeof t, "%.*e", (int)(next() % 17), d);
      if (isfinite(strtod(t, NULL))) /* "2e+308": DBL_MAX rounded up */
        check(t);
    }
  }
  tap_ok(nbad == 0,
         "digit strings near 1e-324..1e308 and all-exponent doubles: %ld of "
         "%ld differ from strtod%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");
  /* 19- and 20-digit integers (around 2^64: the limit of the 64-bit
   * mantissa accumulator), plain and scaled by 10^-k */
  nbad = nchecked = 0;
  for (int n = 0; n < 100000; n++) {
    char t[64];
    uint64_t u = next() >> (next() % 4);
    snprintf(t, sizeof t, "%llu", (unsigned long long)u);
    check(t);
    snprintf(t, sizeof t, "%llue-%d", (unsigned long long)u,
             (int)(next() % 30));
    check(t);
  }
  tap_ok(nbad == 0,
         "19-20 digit integers, also times 10^-k: %ld of %ld "
         "differ from strtod%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");
  /* a mantissa of 800 digits: the exact midpoint 1 + 2^-53 between 1 and
   * its successor (rounds to even, 1), and the same with a 1 in the 800th
   * digit (just above the midpoint: rounds up); both against strtod */
  {
    static char t[1024];
    const char *mid = "1.00000000000000011102230246251565404236316680908203125";
    size_t k = strlen(mid);
    memcpy(t, mid, k);
    memset(t + k, '0', 800 - k);
    t[800] = '\0';
    char *p = t;
    double a, b;
    int ra = gni_text_double(&p, &a);
    t[799] = '1';
    p = t;
    int rb = gni_text_double(&p, &b);
    tap_ok(ra == 0 && a == 1.0 && rb == 0 && b == nextafter(1.0, 2.0),
           "800-digit mantissa: the midpoint 1 + 2^-53 -> 1 (even), one unit "
           "in the 800th digit above it -> 1 + 2^-52");
  }

  /* random strings of number characters, and the readers' field shapes:
   * %.8f and %g of random doubles, fixed-point with 1..12 decimals,
   * integers of 1..19 digits (the 8-digit chunks' edges) */
  {
    long bad = 0, n;
    char why[200] = "";
    for (n = 0; n < 400000; n++)
      bad += check_random_string(why, bad ? 0 : sizeof why);
    tap_ok(bad == 0,
           "random strings of number characters: %ld of %ld (%ld of them "
           "numbers) handled otherwise than strtod says%s%s",
           bad, n, nnumbers, bad ? ": " : "", bad ? why : "");
    tap_ok(nnumbers > n / 20 && nnumbers < n - n / 20,
           "the random strings mix numbers (%ld) and non-numbers", nnumbers);
  }
  /* the short fields inside rows (check_in_row): random short fields; the
   * same with one byte replaced by any byte value 1..255 (a digit, sign,
   * point or blank may make another number or end the field early; 0x80
   * and above are not digits); %g and %.8f of random doubles, whose
   * exponents ("1e-05") and 17+ digit forms take the other paths; edges */
  {
    long bad = 0, n = 0, nnum = 0, nrand = 0;
    char why[240] = "", f[64];
    for (int r = 0; r < 300000; r++) {
      short_field(f);
      if (r % 3 == 1) {
        size_t len = strlen(f);
        f[next() % len] = (char)(1 + next() % 255);
        f[strcspn(f, " \t")] = '\0'; /* a blank ends the field */
      }
      if (!f[0])
        continue;
      char *end;
      double v = strtod(f, &end);
      nnum += *end == '\0' && isfinite(v);
      nrand++;
      n++;
      bad += check_in_row(f, why, bad ? 0 : sizeof why);
    }
    for (int r = 0; r < 100000; r++, n += 2) {
      double d = ldexp((double)(next() >> 11), -(int)(next() % 80) + 10);
      if (next() & 1)
        d = -d;
      snprintf(f, sizeof f, "%g", d);
      bad += check_in_row(f, why, bad ? 0 : sizeof why);
      snprintf(f, sizeof f, "%.8f", fmod(d, 1e6));
      bad += check_in_row(f, why, bad ? 0 : sizeof why);
    }
    static const char *const redges[] = { "0",
                                          "-0",
                                          "+0",
                                          "0.",
                                          ".0",
                                          "-.0",
                                          "+.5",
                                          "5.",
                                          "-0.00000000",
                                          "99999999.99999999",
                                          "999999.99999999",
                                          "12345678.1234567",
                                          "00000000.00000001",
                                          "-1.5",
                                          "1234567",
                                          "12345678",
                                          "123456789",
                                          "123456789012345",
                                          "1234567890123456",
                                          "0.000000001",
                                          "1e5",
                                          "1.5e-300",
                                          "4.9406564584124654e-324",
                                          "2.2250738585072014e-308",
                                          "1.7976931348623157e308",
                                          "1.00000000000000011102230246251565",
                                          "12345678901234567890",
                                          "-",
                                          "+",
                                          ".",
                                          "-.",
                                          "..5",
                                          "1..5",
                                          "1.2.3",
                                          "--1",
                                          "+-1",
                                          "1-",
                                          "1+",
                                          "nan",
                                          "-nan",
                                          "inf",
                                          "-inf",
                                          "Infinity",
                                          "1e400",
                                          "1e",
                                          "0x10",
                                          "1,5",
                                          "\xb9"
                                          "1",
                                          "1\xb9",
                                          "9\x80",
                                          "1.5\r",
                                          NULL };
    for (int k = 0; redges[k]; k++, n++)
      bad += check_in_row(redges[k], why, bad ? 0 : sizeof why);
    tap_ok(bad == 0,
           "short fields inside rows, %%g and %%.8f fields, edges: %ld of "
           "%ld differ from strtod%s%s",
           bad, n, bad ? ": " : "", bad ? why : "");
    tap_ok(nnum > nrand / 2 && nnum < nrand - nrand / 10,
           "the random short fields mix numbers (%ld of %ld) and non-numbers",
           nnum, nrand);
  }
  {
    /* white space strtod skips, inside a field: a field of it before a
     * blank is not the number after the blank (strtod would read "6" and
     * end beyond the field), alone or in a row; before the digits of the
     * same field it is no number either (strtod would say 12.5: numbers
     * are decimal and start with a sign, a digit or a point) */
    char a[32] = "\f 6", b[32] = "\v\t6", c[32] = "\v12.5 3", d[32] = "1 \r 6";
    char *pa = a, *pb = b, *pc = c, *pd = d;
    double va = 0, vb = 0, vc = 0, vd[2] = { 0, 0 };
    int ra = gni_text_double_row(&pa, &va), rb = gni_text_double(&pb, &vb),
        rc = gni_text_double_row(&pc, &vc);
    static const int slot2[2] = { 0, 1 };
    size_t col = 9;
    int rd = gni_text_row(&pd, 2, slot2, vd, &col);
    tap_ok(ra == GNI_TEXT_NOTNUM && pa == a && rb == GNI_TEXT_NOTNUM && pb == b
               && rc == GNI_TEXT_NOTNUM && pc == c && rd == GNI_TEXT_NOTNUM
               && col == 1 && pd == d + 2,
           "a field of \\f, \\v or \\r before a blank refused (%d, %d; the "
           "row '1 \\r 6': %d at column %zu), \\v12.5 refused too (%d, %g)",
           ra, rb, rd, col, rc, vc);
  }

  nbad = nchecked = 0;
  for (int n = 0; n < 200000; n++) {
    double d = ldexp((double)(next() >> 11), -(int)(next() % 60));
    if (next() & 1)
      d = -d;
    snprintf(s, sizeof s, "%.8f", fmod(d, 1e10));
    check(s);
    snprintf(s, sizeof s, "%g", d);
    check(s);
    snprintf(s, sizeof s, "%.*f", 1 + (int)(next() % 12), fmod(d, 1e7));
    check(s);
    snprintf(s, sizeof s, "%llu",
             (unsigned long long)(next() % p10(1 + (int)(next() % 19))));
    check(s);
  }
  tap_ok(nbad == 0,
         "%%.8f, %%g, fixed-point and 1..19-digit integer fields: %ld of %ld "
         "differ from strtod%s%s",
         nbad, nchecked, nbad ? ": " : "", nbad ? firstbad : "");

  /* edges, each against strtod */
  static const char *edges[]
      = { "0", "-0", "0.0", "+0e5", "1", "-1", "9007199254740992",
          "9007199254740993", "18446744073709551615", "18446744073709551616",
          "1e22", "1e23", "1e-22", "1e-21", "4.9406564584124654e-324",
          "2.2250738585072014e-308", "1.7976931348623157e308", "0.1", "0.3",
          "123456789012345678901234567890", "1.00000000000000000000000000001",
          "2.000000000000000111022302462515654042363166809082031250", ".5",
          "5.", "-.5e-3", "1E5", "1e+05", "0.000000000000000000000000001",
          "9999999999999999999", "99999999999999999999e-21",
          /* underflow: below half the least subnormal -> 0 (strtod's rounding),
           * the least subnormal's neighbourhood, the largest subnormal, the
           * least normal, and DBL_MAX's rounding edge */
          "1e-400", "-1e-400", "2.4703282292062327e-324",
          "2.4703282292062328e-324", "2.2250738585072009e-308",
          "2.2250738585072011e-308", "1.7976931348623158e308",
          "1.797693134862315807e308", "+1.5", "-0.0e0", "+0", "1e-99999999999",
          "0e99999999999", NULL };
  nbad = nchecked = 0;
  for (int k = 0; edges[k]; k++)
    check(edges[k]);
  tap_ok(nbad == 0, "%ld hand-picked edges agree with strtod%s%s", nchecked,
         nbad ? ": " : "", nbad ? firstbad : "");

  /* rejections */
  /* hexadecimal floating constants are refused although strtod takes
   * them (io_text.h: no dump writer prints them) */
  static const char *bad[]
      = { "",         "-",   "+",   ".",    "e5",  "1e",    "1e+",
          "1.2.3",    "abc", "1x",  "--1",  "0x",  "0x1p3", "-0X10",
          "+0x1.8p1", "0x0", "1,5", "1.5f", "1d5", "+-1",   NULL };
  int nrej = 0, k;
  for (k = 0; bad[k]; k++) {
    char b[16], *p = b;
    double v;
    snprintf(b, sizeof b, "%s", bad[k]);
    nrej += gni_text_double(&p, &v) == GNI_TEXT_NOTNUM;
  }
  tap_ok(nrej == k, "%d of %d non-numbers rejected", nrej, k);
  static const char *nonfin[]
      = { "nan",      "-nan",          "inf",
          "-inf",     "NaN",           "Infinity",
          "1e400",    "-1e400",        "1.7976931348623159e308",
          "nan(123)", "1e99999999999", "+INF",
          NULL };
  int nnf = 0;
  for (k = 0; nonfin[k]; k++) {
    char b[32], *p = b;
    double v;
    snprintf(b, sizeof b, "%s", nonfin[k]);
    nnf += gni_text_double(&p, &v) == GNI_TEXT_NONFINITE;
  }
  tap_ok(nnf == k, "%d of %d nan/inf spellings flagged non-finite", nnf, k);
  {
    char b[] = "1.5\t-2e3 x", *p = b;
    double a, c;
    int r1 = gni_text_double(&p, &a);
    p = gni_text_skip_blanks(p);
    int r2 = gni_text_double(&p, &c);
    p = gni_text_skip_blanks(p);
    tap_ok(r1 == 0 && r2 == 0 && a == 1.5 && c == -2000.0 && *p == 'x',
           "fields end at blanks and the cursor advances");
  }
  {
    char b[] = "17 -3 17.0 1.7e1 17.5 99999999999999999999", *p = b;
    long v[4];
    int rc = 0;
    for (int i = 0; i < 4; i++) {
      rc |= gni_text_long(&p, &v[i]);
      p = gni_text_skip_blanks(p);
    }
    long w;
    int r5 = gni_text_long(&p, &w);
    p = gni_text_skip_field(p);
    p = gni_text_skip_blanks(p);
    int r6 = gni_text_long(&p, &w);
    tap_ok(rc == 0 && v[0] == 17 && v[1] == -3 && v[2] == 17 && v[3] == 17
               && r5 == GNI_TEXT_NOTNUM && r6 == GNI_TEXT_NOTNUM,
           "integer fields: 17 -3 17.0 1.7e1 accepted, 17.5 and 2^66 not");
  }
  {
    /* the whole range of long, exactly (no trip through a double) */
    char b[] = "9223372036854775807 -9223372036854775808 1234567890123456789 "
               "-0 +5 9223372036854775808 -9223372036854775809 1e15 "
               "9007199254740993.0";
    char *p = b;
    long v[5];
    int rc = 0;
    for (int i = 0; i < 5; i++) {
      rc |= gni_text_long(&p, &v[i]);
      p = gni_text_skip_blanks(p);
    }
    int rej = 0;
    for (int i = 0; i < 2; i++) {
      long w;
      rej += gni_text_long(&p, &w) == GNI_TEXT_NOTNUM;
      p = gni_text_skip_blanks(gni_text_skip_field(p));
    }
    long w1, w2;
    int r8 = gni_text_long(&p, &w1);
    p = gni_text_skip_blanks(p);
    int r9 = gni_text_long(&p, &w2);
    tap_ok(rc == 0 && v[0] == LONG_MAX && v[1] == LONG_MIN
               && v[2] == 1234567890123456789L && v[3] == 0 && v[4] == 5
               && rej == 2 && r8 == 0 && w1 == 1000000000000000L
               && r9 == GNI_TEXT_NOTNUM,
           "integer fields: LONG_MAX, LONG_MIN and 19 digits exact; one "
           "beyond either end refused; 1e15 taken; 9007199254740993.0 (2^53 "
           "+ 1, which a double rounds to 2^53) refused");
  }
  {
    /* gni_text_row: rows of 1..12 fields in the forms dumps print (%g,
     * %.17g, %.8f, %.6e, integers), blanks of 1..3 spaces or tabs before,
     * between and after them, some columns skipped (slot -1), into a
     * buffer with the 16 zero bytes gni_text keeps; against strtod on each
     * field alone (split at blanks by hand), bit for bit, the skipped
     * slots left untouched.  Then the faults: one field fewer (FEW, *col
     * the fields there), one more (MANY, *p at it), a field made
     * non-numeric or "nan" (NOTNUM / NONFINITE, *col its column and *p at
     * its first byte). */
    static const char *const fmt[] = { "%g", "%.17g", "%.8f", "%.6e" };
    long rows = 0, rbad = 0;
    char why[200] = "";
    for (int it = 0; it < 100000; it++) {
      char line[600], *fld[12];
      size_t off[12], len[12];
      memset(line, 0, sizeof line);
      size_t ncol = 1 + next() % 12, n = 0;
      int slot[12];
      double want[12], vals[12];
      for (size_t q = 0; q < ncol; q++) {
        size_t nb = (q == 0 ? 0 : 1) + next() % 3;
        for (size_t b = 0; b < nb; b++)
          line[n++] = (next() & 3) ? ' ' : '\t';
        off[q] = n;
        uint64_t u = next();
        double x = (double)(int64_t)next() / 9.2233720368547758e18
                   * pow(10.0, (double)(next() % 16) - 8.0);
        if (u % 5 == 4)
          n += (size_t)sprintf(line + n, "%ld", (long)(next() % 100000));
        else
          n += (size_t)sprintf(line + n, fmt[u % 4], x);
        len[q] = n - off[q];
        slot[q] = (next() % 4) ? (int)(ncol - 1 - q) : -1;
        vals[q] = -7.5; /* untouched where slot is -1 */
      }
      for (size_t b = next() % 3; b > 0; b--)
        line[n++] = ' ';
      for (size_t q = 0; q < ncol; q++) {
        char f[64];
        memcpy(f, line + off[q], len[q]);
        f[len[q]] = '\0';
        want[q] = strtod(f, NULL);
        fld[q] = line + off[q];
      }
      rows++;
      char *p = line;
      size_t col = 99;
      int rc = gni_text_row(&p, ncol, slot, vals, &col);
      int ok = rc == 0 && col == ncol && *p == '\0';
      for (size_t q = 0; q < ncol && ok; q++)
        ok = slot[q] < 0
                 ? vals[ncol - 1 - q] == -7.5
                 : memcmp(&vals[slot[q]], &want[q], sizeof want[q]) == 0;
      /* one column more than the fields: FEW with the count */
      if (ncol < 12) {
        p = line;
        int r2 = gni_text_row(&p, ncol + 1, slot, vals, &col);
        ok = ok && r2 == GNI_TEXT_FEW && col == ncol;
      }
      /* one column fewer: MANY, *p at the last field */
      if (ncol > 1) {
        p = line;
        int r3 = gni_text_row(&p, ncol - 1, slot, vals, &col);
        ok = ok && r3 == GNI_TEXT_MANY && p == fld[ncol - 1];
      }
      /* a field spoiled (in a copy): its column and its first byte */
      size_t kb = next() % ncol;
      if (slot[kb] >= 0) {
        char spoilt[600];
        memcpy(spoilt, line, sizeof spoilt);
        int nan = (next() & 1) && len[kb] >= 3;
        if (nan)
          memcpy(spoilt + off[kb], len[kb] == 3 ? "nan" : "nan ",
                 len[kb] == 3 ? 3 : 4);
        else
          spoilt[off[kb]] = 'x';
        p = spoilt;
        int r4 = gni_text_row(&p, ncol, slot, vals, &col);
        ok = ok && r4 == (nan ? GNI_TEXT_NONFINITE : GNI_TEXT_NOTNUM)
             && col == kb && p == spoilt + off[kb];
      }
      if (!ok && rbad++ == 0)
        snprintf(why, sizeof why, "'%.150s' (%zu columns): rc %d col %zu", line,
                 ncol, rc, col);
    }
    tap_ok(rbad == 0,
           "%ld rows by gni_text_row: strtod's bits, skipped "
           "columns untouched, FEW/MANY/NOTNUM/NONFINITE with their column "
           "and field%s%s",
           rows, rbad ? ": " : "", why);
  }
  {
    /* gni_text_line's newline search (16 bytes at a time, text.c find_nl)
     * over a 3 MB file of random lines of 0..200 bytes (the lengths around
     * 16 and 32 more often; printable bytes, blanks and tabs; some ending
     * in \r\n), so that lines cross the 1 MB buffer's refills: every line
     * back as written (the \r dropped), the count, then GN_EOF.  The
     * reference is the list of lines the test wrote. */
    char dir[512];
    tu_scratch(dir, sizeof dir, "test-io-parse");
    const char *path = tu_path(dir, "lines.txt");
    FILE *f = fopen(path, "w");
    if (!f)
      return 99;
    size_t nlines = 0, total = 0;
    uint64_t seed = rng;
    while (total < 3000000) {
      char l[256];
      size_t n = next() % 4 ? next() % 201 : 14 + next() % 20;
      for (size_t q = 0; q < n; q++) {
        uint64_t u = next() % 100;
        l[q] = u < 10 ? ' ' : u < 12 ? '\t' : (char)('!' + u % 94);
      }
      fwrite(l, 1, n, f);
      fputs(next() % 8 ? "\n" : "\r\n", f);
      total += n + 1;
      nlines++;
    }
    fclose(f);
    rng = seed; /* the same lines again, to compare */
    gni_text *t;
    gn_errctx e;
    gn_errctx_clear(&e);
    size_t got = 0, wrong = 0, first = 0;
    int rc = gni_text_open(&t, path, &e);
    if (rc == GN_OK) {
      char *line;
      size_t len;
      while ((rc = gni_text_line(t, &line, &len, &e)) == GN_OK) {
        char l[256];
        size_t n = next() % 4 ? next() % 201 : 14 + next() % 20;
        for (size_t q = 0; q < n; q++) {
          uint64_t u = next() % 100;
          l[q] = u < 10 ? ' ' : u < 12 ? '\t' : (char)('!' + u % 94);
        }
        (void)next();
        got++;
        if ((len != n || memcmp(line, l, n) != 0 || line[n] != '\0')
            && !wrong++)
          first = got;
      }
      gni_text_close(&t);
    }
    tap_ok(got == nlines && wrong == 0 && rc == GN_EOF,
           "%zu of %zu random lines (0..200 bytes, 3 MB: across the buffer's "
           "refills) read back as written; %zu differ (the first: line %zu)",
           got, nlines, wrong, first);
    tu_rmtree(dir);
  }
  /* every row reader the processor has (gni_text_simd: 3 and 2 AVX-512, 1
   * SSE2), each against gni_text_line + gni_text_row */
  for (int lvl = 3; lvl >= 1; lvl--) {
    int in_use = gni_text_simd(lvl);
    printf("# row reader %d (asked %d)\n", in_use, lvl);
    {
      /* gni_text_fast_row against gni_text_line + gni_text_row on a 3 MB
       * file of rows (across the 1 MB buffer's refills) of 1..8 columns:
       * short fields mostly, with long ones (%.17g), exponents, 9 to 14
       * digits before or after a point, integers of 1..9 digits with a sign
       * or none and leading zeros (-0, +007), "\r\n" ends,
       * rows of a field fewer or more, a non-number, blank and ITEM: lines,
       * leading and trailing blanks; read twice, once by gni_text_fast_row
       * falling back to the pair where it gives 1, once by the pair alone:
       * the same codes, values (bits), columns and line numbers on every
       * line, and a fast row pushed back comes back NUL-terminated. */
      char dir[512];
      tu_scratch(dir, sizeof dir, "test-io-parse");
      const char *path = tu_path(dir, "rows.txt");
      FILE *f = fopen(path, "w");
      if (!f)
        return 99;
      size_t total = 0, nrow = 0;
      while (total < 3000000) {
        char l[400];
        int n = 0;
        uint64_t kind = next() % 64;
        if (kind == 0) {
          n = sprintf(l, "ITEM: ATOMS id x");
        } else if (kind == 1) {
          n = sprintf(l, "%s", (next() & 1) ? "" : "   ");
        } else {
          size_t nf = 4 + (kind == 2) - (kind == 3);
          for (size_t q = 0; q < nf; q++) {
            uint64_t u = next() % 40;
            double x = (double)(int64_t)next() / 9.2233720368547758e18
                       * pow(10.0, (double)(next() % 12) - 6.0);
            n += sprintf(l + n, "%s",
                         q == 0         ? ((next() % 8) ? "" : "  ")
                         : (next() % 4) ? " "
                                        : "\t ");
            if (u == 0)
              n += sprintf(l + n, "%.17g", x);
            else if (u == 1)
              n += sprintf(l + n, "x%g", x);
            else if (u == 2) /* 9 to 14 decimals: over 8 a side */
              n += sprintf(l + n, "%.*f", 9 + (int)(next() % 6), fmod(x, 10.0));
            else if (u == 3) /* 9 to 14 digits before the point */
              n += sprintf(l + n, "%lld%s",
                           (long long)(next() % 100000000000000u),
                           (next() & 1) ? ".5" : "");
            else if (u < 8) { /* a sign or none, 1..9 digits (the 8-digit
                               * integer path and one past it), leading
                               * zeros likely: "-0", "+007" */
              static const char dg[] = "0123456789000999";
              uint64_t w = next();
              if (w % 3)
                l[n++] = w % 3 == 1 ? '-' : '+';
              for (int nd = 1 + (int)(next() % 9); nd > 0; nd--)
                l[n++] = dg[next() % (sizeof dg - 1)];
              l[n] = '\0';
            } else if (u < 20)
              n += sprintf(l + n, "%ld", (long)(next() % 10000000));
            else if (u < 30)
              n += sprintf(l + n, "%.8f", x);
            else
              n += sprintf(l + n, "%g", x);
          }
          if (!(next() % 8))
            n += sprintf(l + n, "  ");
        }
        fwrite(l, 1, (size_t)n, f);
        fputs(next() % 16 ? "\n" : "\r\n", f);
        total += (size_t)n + 1;
        nrow++;
      }
      fclose(f);
      static const int slot[4] = { 0, -1, 1, 2 };
      gni_text *ta = NULL, *tb = NULL;
      gn_errctx e;
      gn_errctx_clear(&e);
      size_t nfast = 0, nlines = 0, wrong = 0, first = 0, nback = 0;
      int ra = gni_text_open(&ta, path, &e), rb = gni_text_open(&tb, path, &e);
      while (ra == GN_OK && rb == GN_OK) {
        double va[3] = { -1, -1, -1 }, vb[3] = { -1, -1, -1 };
        char *la, *lb, *pa, *pb;
        size_t len, ca = 0, cb = 0;
        int fa = -1, fb = -1, fast = 0;
        if (gni_text_fast_row(ta, 4, slot, va, &la) == 0) {
          fast = 1;
          fa = 0;
          nfast++;
          if (nfast % 7 == 0) { /* pushed back, read again as a string */
            gni_text_unget(ta);
            char *again;
            nback++;
            if (gni_text_line(ta, &again, &len, &e) != GN_OK || again != la
                || strlen(again) != len || strchr(again, '\n'))
              fa = -9;
          }
        } else if ((ra = gni_text_line(ta, &la, &len, &e)) == GN_OK) {
          pa = la;
          fa = gni_text_row(&pa, 4, slot, va, &ca);
        }
        if ((rb = gni_text_line(tb, &lb, &len, &e)) == GN_OK) {
          pb = lb;
          fb = gni_text_row(&pb, 4, slot, vb, &cb);
        }
        if (ra != GN_OK || rb != GN_OK)
          break;
        nlines++;
        /* a fast row is a row gni_text_row reads; its values the same */
        int ok = fa == fb && gni_text_lineno(ta) == gni_text_lineno(tb)
                 && (fast ? fb == 0 : ca == cb)
                 && (fb != 0 || memcmp(va, vb, sizeof va) == 0);
        if (!ok && !wrong++)
          first = nlines;
      }
      gni_text_close(&ta);
      gni_text_close(&tb);
      tap_ok(
          ra == GN_EOF && rb == GN_EOF && nlines == nrow && wrong == 0
              && (GNI_TEXT_FAST_ROW
                      ? nfast > nrow / 4 && nfast < nrow - nrow / 8 && nback > 0
                      : nfast == 0),
          "gni_text_fast_row = gni_text_line + gni_text_row on %zu of %zu "
          "lines (%zu fast, %zu of them pushed back; short, long, exponent, "
          "CRLF, few, many, bad, blank, ITEM: rows): %zu differ (the first: "
          "line %zu)",
          nlines, nrow, nfast, nback, wrong, first);
      tu_rmtree(dir);
    }
    {
      /* a CRLF row one field short whose last column is not read: "1 2 \r"
       * is 2 fields for gni_text_row (the '\r' of the line's end is no
       * field), so gni_text_fast_row must not take the '\r' for the third
       * one (it read the row as complete); the whole rows around it are
       * still read, fast or not, with their values (the first line is read
       * by gni_text_line: nothing is in the buffer before) */
      char dir[512];
      tu_scratch(dir, sizeof dir, "test-io-parse-cr");
      const char *path = tu_path(dir, "cr.txt");
      FILE *f = fopen(path, "w");
      if (!f)
        return 99;
      /* rows after them: 64 bytes in the buffer from the CRLF row on,
       * which the AVX-512 reader's load needs */
      fputs("7 8 y\n1 2 \r\n5 6 x\n", f);
      for (int r = 0; r < 16; r++)
        fputs("5 6 x\n", f);
      fclose(f);
      static const int slot[3] = { 0, 1, -1 };
      gni_text *t = NULL;
      gn_errctx e;
      gn_errctx_clear(&e);
      double v[2] = { -1, -1 };
      int rows[3] = { -1, -1, -1 }, nfast = 0;
      size_t col[3] = { 0, 0, 0 };
      int rc = gni_text_open(&t, path, &e);
      for (int r = 0; r < 3 && rc == GN_OK; r++) {
        char *line, *p;
        size_t len;
        if (gni_text_fast_row(t, 3, slot, v, &line) == 0) {
          rows[r] = 0;
          col[r] = 3;
          nfast++;
        } else if ((rc = gni_text_line(t, &line, &len, &e)) == GN_OK) {
          p = line;
          rows[r] = gni_text_row(&p, 3, slot, v, &col[r]);
        }
      }
      gni_text_close(&t);
      tap_ok(rc == GN_OK && rows[0] == 0 && rows[1] == GNI_TEXT_FEW
                 && col[1] == 2 && rows[2] == 0 && v[0] == 5 && v[1] == 6
                 && nfast == GNI_TEXT_FAST_ROW,
             "a CRLF row \"1 2 \\r\" of 3 columns, the third not read: %d "
             "(GNI_TEXT_FEW %d) after %zu fields; the rows around it %d %d, "
             "the last %g %g; %d fast (the last)",
             rows[1], GNI_TEXT_FEW, col[1], rows[0], rows[2], v[0], v[1],
             nfast);
      tu_rmtree(dir);
    }
  }
  {
    /* rows of short fields of every shape ([+-], 0..15 digits around a
     * point anywhere or none: ".5", "5.", "-0", "+007", leading and
     * trailing zeros; one in 8 with 1..10 more leading zeros (up to 25
     * digits, 15 significant: row reader 3 takes them, up to 15 after the
     * point), one in 16 with 16..19 significant digits (no row reader's);
     * one in 64 with a sign, point or letter inside, which makes the row
     * an error), 1..18 columns (row reader 3 takes up to 16, of which up
     * to 8 read; 2 the others), one or two blanks or tabs between, mostly
     * under 64 bytes (the AVX-512 readers' load) and some over it, a
     * skipped column of any bytes, the slots in the columns' order or
     * reversed: read by gni_text_fast_row with each row reader (3, 2 and 1
     * by turns on three readers of one file), every value against strtod
     * on its field, bit for bit; the readers also read the same rows fast
     * or not (the same line numbers). */
    char dir[512];
    tu_scratch(dir, sizeof dir, "test-io-parse-512");
    const char *path = tu_path(dir, "rows512.txt");
    FILE *f = fopen(path, "w");
    if (!f)
      return 99;
    enum { NROW = 40000, NCOL = 18 };
    static char text[NROW][NCOL][32];
    static int ncols[NROW];
    for (int r = 0; r < NROW; r++) {
      int nc = 1 + (int)(next() % NCOL), n = 0;
      ncols[r] = nc;
      char l[512];
      if (next() % 4 == 0)
        l[n++] = ' ';
      for (int q = 0; q < nc; q++) {
        char *fl = text[r][q];
        int nb = 0;
        if (q == 1 && nc > 2) { /* the skipped column: any bytes */
          int w = 1 + (int)(next() % 5);
          for (int z = 0; z < w; z++)
            fl[nb++] = (char)(33 + next() % 94);
        } else {
          uint64_t w = next();
          if (w % 3)
            fl[nb++] = w % 3 == 1 ? '-' : '+';
          int nd = (int)(next() % 16), lead = 0;
          uint64_t shape = next() % 16;
          if (shape < 2) /* more leading zeros */
            lead = 1 + (int)(next() % 10);
          else if (shape == 2) /* too many significant digits */
            nd = 16 + (int)(next() % 4);
          else if (nc > 12) /* many columns in 64 bytes */
            nd %= 3;
          int pt = (int)(next() % (nd + lead + 2)) - 1;
          static const char dg[] = "01234567890000999";
          if (nd + lead == 0)
            fl[nb++] = '0';
          for (int z = 0; z < nd + lead; z++) {
            if (z == pt)
              fl[nb++] = '.';
            fl[nb++] = z < lead               ? '0'
                       : shape == 2 && z == 0 ? '1' /* significant */
                                              : dg[next() % (sizeof dg - 1)];
          }
          if (pt == nd + lead)
            fl[nb++] = '.';
          if (next() % 64 == 0) { /* a sign, point or letter inside */
            static const char odd[] = "-+.e/:x";
            fl[(nb > 1 ? 1 + next() % (uint64_t)(nb - 1) : 0)]
                = odd[next() % (sizeof odd - 1)];
          }
        }
        fl[nb] = '\0';
        if (q > 0)
          n += sprintf(l + n, "%s",
                       (next() % 4)   ? " "
                       : (next() & 1) ? "\t"
                                      : "  ");
        n += sprintf(l + n, "%s", fl);
      }
      if (next() % 8 == 0)
        l[n++] = ' ';
      l[n] = '\0';
      fprintf(f, "%s\n", l);
    }
    fclose(f);
    gni_text *tx[3] = { NULL, NULL, NULL };
    gn_errctx e;
    gn_errctx_clear(&e);
    size_t nfast[3] = { 0, 0, 0 }, wrong = 0, first = 0, nvals = 0, nbadrow = 0;
    int rx[3];
    for (int i = 0; i < 3; i++)
      rx[i] = gni_text_open(&tx[i], path, &e);
    for (int r = 0;
         r < NROW && rx[0] == GN_OK && rx[1] == GN_OK && rx[2] == GN_OK; r++) {
      int nc = ncols[r], slot[NCOL], rev = r % 3 == 2;
      double vx[3][NCOL];
      for (int q = 0; q < nc; q++) {
        slot[q] = q == 1 && nc > 2 ? -1 : rev ? nc - 1 - q : q;
        vx[0][q] = vx[1][q] = vx[2][q] = -1;
      }
      int fx[3], rowbad = 0;
      for (int i = 0; i < 3; i++) { /* row readers 3, 2, 1 */
        char *l;
        size_t len;
        gni_text_simd(3 - i);
        fx[i] = gni_text_fast_row(tx[i], (size_t)nc, slot, vx[i], &l);
        nfast[i] += fx[i] == 0;
        /* a row none reads fast (a field of 16 bytes or more for the
         * SSE2 one) is read by gni_text_row on all */
        if (fx[i] && (rx[i] = gni_text_line(tx[i], &l, &len, &e)) == GN_OK) {
          char *p = l;
          size_t col;
          fx[i] = gni_text_row(&p, (size_t)nc, slot, vx[i], &col);
        }
      }
      /* a field strtod does not take whole (or at all: "e5" is no
       * number, nor is "-" alone), or takes as inf ("3e048979857") or
       * as hexadecimal ("+0x5.07", which the readers refuse), makes the
       * row an error */
      int numbers = 1;
      for (int q = 0; q < nc; q++) {
        char *end;
        if (slot[q] >= 0) {
          double x = strtod(text[r][q], &end);
          if (*end || end == text[r][q] || !isfinite(x)
              || !strpbrk(text[r][q], "0123456789")
              || strchr(text[r][q], 'x')) /* hexadecimal: refused */
            numbers = 0;
        }
      }
      for (int i = 0; i < 3; i++)
        if (rx[i] != GN_OK || gni_text_lineno(tx[i]) != r + 1 || fx[i] != fx[0]
            || (fx[i] != 0) == numbers)
          rowbad = 1;
      nbadrow += !numbers;
      for (int q = 0; q < nc && !rowbad && numbers; q++) {
        if (slot[q] < 0)
          continue;
        char *end;
        double ref = strtod(text[r][q], &end);
        nvals++;
        for (int i = 0; i < 3; i++)
          if (memcmp(&vx[i][slot[q]], &ref, sizeof ref) != 0)
            rowbad = 1;
      }
      if (rowbad && !wrong++) {
        first = (size_t)r + 1;
        printf("# line %d: codes %d %d %d, numbers %d:", r + 1, fx[0], fx[1],
               fx[2], numbers);
        for (int q = 0; q < nc; q++)
          if (slot[q] >= 0)
            printf(" '%s' %.17g %.17g %.17g", text[r][q], vx[0][slot[q]],
                   vx[1][slot[q]], vx[2][slot[q]]);
          else
            printf(" '%s' (skipped)", text[r][q]);
        printf("\n");
      }
    }
    for (int i = 0; i < 3; i++)
      gni_text_close(&tx[i]);
    int top = gni_text_simd(3);
    tap_ok(rx[0] == GN_OK && rx[1] == GN_OK && rx[2] == GN_OK && wrong == 0
               && nvals > NROW * 3 && nbadrow > NROW / 200
               && (!GNI_TEXT_FAST_ROW
                   || (nfast[2] > NROW / 5 && (top < 2 || nfast[1] > NROW / 5)
                       && (top < 3 || nfast[0] > nfast[1]))),
           "rows of short fields of every shape, 1..%d columns: %zu values "
           "against strtod, %zu rows with a field that is none refused, "
           "read fast %zu, %zu and %zu times by row readers 3, 2 and 1 (the "
           "best here %d); %zu rows wrong (the first: line %zu)",
           NCOL, nvals, nbadrow, nfast[0], nfast[1], nfast[2], top, wrong,
           first);
    tu_rmtree(dir);
  }
  tap_ok(gni_text_count_fields("  a b\t c  ") == 3
             && gni_text_count_fields("") == 0,
         "field count");
  return tap_done();
}
