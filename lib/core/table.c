/* table.c -- text table writer and streaming reader (see gn_table.h). */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <zlib.h>

#include <granum/gn_table.h>
#include "core/gzin_impl.h"
#include "core/outfile_impl.h"
#include "core/error_impl.h"

/* ------------------------------------------------------------------ writer */

struct gn_table_writer {
  FILE *fp;
  int to_file;     /* 0 for stdout */
  gni_outfile out; /* the file, complete only on a committed close */
  gn_table_format fmt;
  int digits;
  int header;
  int nblocks;
  int ncell; /* cells written in the current row */
  int failed;
  /* gn_table_hold: the rows go to a memory stream until gn_table_release */
  FILE *real;   /* the output while held (fp is then the memory) */
  char *hbuf;   /* the memory stream's buffer */
  size_t hlen;  /* and its length */
  int hblocks;  /* nblocks when the hold began */
  int inf_col;  /* the column of the first +-inf cell held, -1 */
  char **names; /* the column names (gn_table_columns) */
  size_t nnames;
  char inf_name[32]; /* "column K" when the names are not known */
};

int
gn_table_writer_open(gn_table_writer **wp, const char *path,
                     gn_table_format fmt, gn_errctx *e)
{
  *wp = NULL;
  gn_table_writer *w = calloc(1, sizeof *w);
  if (!w)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  w->fmt = fmt;
  w->digits = 17;
  w->header = 1;
  if (!path || strcmp(path, "-") == 0) {
    w->fp = stdout;
  } else {
    int rc = gni_outfile_fopen(&w->out, path, &w->fp, e);
    if (rc != GN_OK) {
      free(w);
      return rc;
    }
    w->to_file = 1;
  }
  *wp = w;
  return GN_OK;
}

void
gn_table_writer_set_precision(gn_table_writer *w, int digits)
{
  if (digits < 1)
    digits = 1;
  if (digits > 17)
    digits = 17;
  w->digits = digits;
}

void
gn_table_writer_set_header(gn_table_writer *w, int header)
{
  w->header = header != 0;
}

FILE *
gn_table_writer_stream(gn_table_writer *w)
{
  return w->fp;
}

static int
check(gn_table_writer *w, int rc)
{
  if (rc < 0)
    w->failed = 1;
  return w->failed ? GN_EIO : GN_OK;
}

/* One '#' line: prefix, the formatted text, a newline; < 0 on error.  A
 * newline inside the text (a file name's, in the command line) goes on
 * in another "# " line, so that every line of it stays a comment (the
 * header is the first line that is not). */
static int
put_line(gn_table_writer *w, const char *prefix, const char *fmt, va_list ap)
{
  char buf[1024], *s = buf;
  va_list aq;
  va_copy(aq, ap);
  int n = vsnprintf(buf, sizeof buf, fmt, aq);
  va_end(aq);
  if (n < 0)
    return -1;
  if ((size_t)n >= sizeof buf) {
    if (!(s = malloc((size_t)n + 1)))
      return -1;
    vsnprintf(s, (size_t)n + 1, fmt, ap);
  }
  int rc = fputs(prefix, w->fp);
  for (const char *p = s; rc >= 0 && *p;) {
    const char *nl = strchr(p, '\n');
    size_t len = nl ? (size_t)(nl - p) : strlen(p);
    if (fwrite(p, 1, len, w->fp) != len)
      rc = -1;
    else if (nl)
      rc = fputs("\n# ", w->fp);
    p += len + (nl != NULL);
  }
  if (rc >= 0)
    rc = fputc('\n', w->fp);
  if (s != buf)
    free(s);
  return rc;
}

int
gn_table_comment(gn_table_writer *w, const char *fmt, ...)
{
  if (!w->header)
    return GN_OK;
  va_list ap;
  va_start(ap, fmt);
  int rc = put_line(w, "# ", fmt, ap);
  va_end(ap);
  return check(w, rc);
}

static char
sep(const gn_table_writer *w)
{
  return w->fmt == GN_TABLE_FORMAT_CSV ? ',' : '\t';
}

static void
free_names(gn_table_writer *w)
{
  for (size_t k = 0; k < w->nnames; k++)
    free(w->names[k]);
  free(w->names);
  w->names = NULL;
  w->nnames = 0;
}

int
gn_table_columns(gn_table_writer *w, size_t n, const char *const *names)
{
  /* kept for gn_table_held_inf (a copy: an out-of-memory only costs the
   * name in that message) */
  free_names(w);
  w->names = n ? calloc(n, sizeof *w->names) : NULL;
  if (w->names) {
    w->nnames = n;
    for (size_t k = 0; k < n; k++)
      w->names[k] = strdup(names[k]);
  }
  if (!w->header)
    return GN_OK;
  int rc = 0;
  for (size_t k = 0; k < n && rc >= 0; k++) {
    if (k)
      rc = fputc(sep(w), w->fp);
    if (rc >= 0)
      rc = fputs(names[k], w->fp);
  }
  if (rc >= 0)
    rc = fputc('\n', w->fp);
  return check(w, rc);
}

int
gn_table_block(gn_table_writer *w, const char *fmt, ...)
{
  int rc = 0;
  if (w->nblocks++ > 0)
    rc = fputs("\n\n", w->fp);
  if (rc >= 0 && w->header) {
    va_list ap;
    va_start(ap, fmt);
    rc = put_line(w, "# block: ", fmt, ap);
    va_end(ap);
  }
  return check(w, rc);
}

/* Exact decimal forms of a double without libc's multi-precision printf:
 * v = m 2^e, scaled by 10^s (s in [0, 27], 5^s < 2^63) into the 128-bit
 * integer Y = m 5^s over 2^t, t = -(e + s) in [1, 70].  N = Y / 2^t
 * rounded half to even is the P-digit decimal printf would give (it
 * rounds the exact value the same way), and whether N 10^-s reads back as
 * v is decided exactly against the half-gaps to v's neighbours (strtod
 * rounds half to even too).  Returns 0 when v is outside that range
 * (the caller then uses snprintf and strtod). */
#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;

static const uint64_t pow5[28] = { 1ull,
                                   5ull,
                                   25ull,
                                   125ull,
                                   625ull,
                                   3125ull,
                                   15625ull,
                                   78125ull,
                                   390625ull,
                                   1953125ull,
                                   9765625ull,
                                   48828125ull,
                                   244140625ull,
                                   1220703125ull,
                                   6103515625ull,
                                   30517578125ull,
                                   152587890625ull,
                                   762939453125ull,
                                   3814697265625ull,
                                   19073486328125ull,
                                   95367431640625ull,
                                   476837158203125ull,
                                   2384185791015625ull,
                                   11920928955078125ull,
                                   59604644775390625ull,
                                   298023223876953125ull,
                                   1490116119384765625ull,
                                   7450580596923828125ull };
static const uint64_t pow10[18] = { 1ull,
                                    10ull,
                                    100ull,
                                    1000ull,
                                    10000ull,
                                    100000ull,
                                    1000000ull,
                                    10000000ull,
                                    100000000ull,
                                    1000000000ull,
                                    10000000000ull,
                                    100000000000ull,
                                    1000000000000ull,
                                    10000000000000ull,
                                    100000000000000ull,
                                    1000000000000000ull,
                                    10000000000000000ull,
                                    100000000000000000ull };

/* floor(Y / 2^t) with Y = m 5^s, t = -(e + s); -1 if out of range */
static int
scaled(uint64_t m, int e, int s, u128 *Y, int *t)
{
  if (s < 0 || s > 27)
    return -1;
  *t = -(e + s);
  if (*t < 1 || *t > 70)
    return -1;
  *Y = (u128)m * pow5[s];
  return 0;
}

/* Digits of v (m 2^e, m < 2^53) to P significant digits: N, the decimal
 * exponent X of N 10^-s, and whether it reads back as v.  0 on success. */
static int
digits_of(uint64_t m, int e, int lowgap, int P, int e10, uint64_t *N, int *X,
          int *exact)
{
  u128 Y;
  int t;
  int s = P - 1 - e10;
  if (scaled(m, e, s, &Y, &t))
    return -1;
  u128 q = Y >> t;
  if (q < pow10[P - 1] || q >= pow10[P])
    return -2; /* e10 wrong */
  u128 rem = Y - (q << t), half = (u128)1 << (t - 1);
  if (rem > half || (rem == half && (q & 1)))
    q++;
  /* round trip: |q 2^t - Y| against 5^s / 2 (or / 4 below a power of 2) */
  u128 qt = q << t;
  int below = qt < Y;
  u128 d2 = (below ? Y - qt : qt - Y) << (below && lowgap ? 2 : 1);
  u128 g = pow5[s];
  *exact = d2 < g || (d2 == g && !(m & 1));
  *X = e10;
  if (q == pow10[P]) {
    q = pow10[P - 1];
    (*X)++;
  }
  *N = (uint64_t)q;
  return 0;
}

/* %.Pg of N 10^(X - P + 1) (10^(P-1) <= N < 10^P), as glibc prints it;
 * returns its length. */
static const char two_digits[201] = "0001020304050607080910111213141516171819"
                                    "2021222324252627282930313233343536373839"
                                    "4041424344454647484950515253545556575859"
                                    "6061626364656667686970717273747576777879"
                                    "8081828384858687888990919293949596979899";

/* the 8 decimal digits of x < 10^8 at d[0..8) */
static inline void
put8(char *d, uint32_t x)
{
  uint32_t hi = x / 10000, lo = x % 10000;
  memcpy(d, two_digits + 2 * (hi / 100), 2);
  memcpy(d + 2, two_digits + 2 * (hi % 100), 2);
  memcpy(d + 4, two_digits + 2 * (lo / 100), 2);
  memcpy(d + 6, two_digits + 2 * (lo % 100), 2);
}

/* buf must hold 40 bytes (every caller's): the digits go out in copies of a
 * fixed 16 or 17 bytes, inlined instead of a call to memcpy of a variable
 * length; what a copy writes past the number is overwritten or lies after
 * its end. */
static size_t
put_g(char *buf, int neg, uint64_t N, int P, int X)
{
  /* N's P digits (P <= 17) right-aligned in 24: three groups of 8, the
   * first of them one digit (N < 10^17), then 24 zeros a fixed copy may
   * read */
  char d24[48];
  memset(d24 + 24, '0', 24);
  put8(d24 + 16, (uint32_t)(N % 100000000));
  N /= 100000000;
  put8(d24 + 8, (uint32_t)(N % 100000000));
  d24[7] = (char)('0' + N / 100000000);
  const char *dig = d24 + 24 - P;
  int nd = P;
  while (nd > 1 && dig[nd - 1] == '0')
    nd--;
  char *p = buf;
  if (neg)
    *p++ = '-';
  if (X >= -4 && X < P) {
    if (X >= 0) {
      /* X + 1 <= P digits: those past nd are the trimmed zeros */
      memcpy(p, dig, 17);
      p += X + 1;
      if (nd > X + 1) {
        *p++ = '.';
        memcpy(p, dig + X + 1, 16);
        p += nd - X - 1;
      }
    } else {
      memcpy(p, "0.0000", 5);
      p += 1 - X;
      memcpy(p, dig, 17);
      p += nd;
    }
  } else {
    *p++ = dig[0];
    if (nd > 1) {
      *p++ = '.';
      memcpy(p, dig + 1, 16);
      p += nd - 1;
    }
    *p++ = 'e';
    *p++ = X < 0 ? '-' : '+';
    int ax = X < 0 ? -X : X;
    if (ax >= 100)
      *p++ = (char)('0' + ax / 100);
    *p++ = (char)('0' + ax / 10 % 10);
    *p++ = (char)('0' + ax % 10);
  }
  *p = '\0';
  return (size_t)(p - buf);
}

/* digits_of at P digits with the decimal exponent estimate e10 corrected
 * (*e10 one too low or too high: -2 from digits_of, tried again). */
static int
digits_near(uint64_t m, int e, int lowgap, int P, int *e10, uint64_t *N, int *X,
            int *exact)
{
  int rc = digits_of(m, e, lowgap, P, *e10, N, X, exact);
  if (rc == -2) {
    *e10 += 1;
    rc = digits_of(m, e, lowgap, P, *e10, N, X, exact);
    if (rc == -2) {
      *e10 -= 2;
      rc = digits_of(m, e, lowgap, P, *e10, N, X, exact);
    }
  }
  return rc;
}

/* A normal double v = (-1)^neg m 2^e with m's 53 bits, lowgap when the
 * next double below is nearer than the next above (m = 2^52), e10 =
 * floor(log10 |v|) or one less: floor((e + 52) log10(2)) from the binary
 * exponent alone (2^(e+52) <= |v| < 2^(e+53); log10(2) ~ 78913 / 2^18,
 * just below it, never rounds the estimate up: checked exactly for all
 * 2046 exponents, 615 of which can give one less); 0 when v is zero,
 * subnormal, infinite or nan. */
typedef struct {
  int neg;
  uint64_t m;
  int e, lowgap, e10;
} decoded;

static inline int
decode(double v, decoded *d)
{
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  int be = (int)((bits >> 52) & 0x7ff);
  if (be == 0 || be == 0x7ff)
    return 0;
  d->neg = (int)(bits >> 63);
  d->m = (bits & ((1ull << 52) - 1)) | (1ull << 52);
  d->e = be - 1075;
  d->lowgap = d->m == (1ull << 52) && be > 1;
  d->e10 = (int)(((long)(d->e + 52) * 78913) >> 18);
  return 1;
}

/* shortest_one at 17 - k digits (k10 = 10^k, a constant at each call, so
 * that its division is a multiplication): q17 / k10 rounded half to even
 * with the exact remainder r = (q17 mod k10) 2^t + rem, in *N; whether it
 * reads back as v: 2 |N k10 2^t - Y| < 5^s (4 | | below a power of two
 * when the decimal is below v), ties to the even mantissa.  Rounded up the
 * decimal is above Y by k10 2^t - r, else below it by r. */
static inline int
round_at(const decoded *d, uint64_t q17, u128 rem, int t, u128 g, uint64_t k10,
         uint64_t *N)
{
  uint64_t n = q17 / k10;
  u128 r = ((u128)(q17 - n * k10) << t) + rem, half = (u128)k10 << (t - 1);
  u128 d2;
  if (r > half || (r == half && (n & 1))) {
    n++;
    d2 = (((u128)k10 << t) - r) << 1;
  } else {
    d2 = r << (r > 0 && d->lowgap ? 2 : 1);
  }
  *N = n;
  return d2 < g || (d2 == g && !(d->m & 1));
}

/* The shortest of %.15g, %.16g, %.17g from one product: v 10^s = Y / 2^t
 * at 17 digits (s = 16 - e10), the 15 and 16 digits the quotients of its
 * floor by 100 and 10 rounded half to even with the exact remainder (as
 * digits_of at their own s); each reads back as v when |N 10^k 2^t - Y|
 * (k = 17 - P) is below half of 5^s (a quarter for a decimal below a
 * power of two), the same half-gap at every P: 2 |N 10^k 2^t - Y| < 5^s
 * is |N 10^(s-k)... - v| < 2^(e-1).  Its length; 0 outside scaled()'s
 * range at 17 digits (the caller tries digits_of, then snprintf). */
static int
shortest_one(char *buf, const decoded *d)
{
  int e10 = d->e10, s = 0, t = 0;
  u128 Y = 0, q = 0;
  for (int k = 0;; k++) { /* e10 may be one off (digits_near) */
    s = 16 - e10;
    if (scaled(d->m, d->e, s, &Y, &t))
      return 0;
    q = Y >> t;
    if (q >= pow10[16] && q < pow10[17])
      break;
    if (k == 1)
      return 0;
    e10 += q < pow10[16] ? -1 : 1;
  }
  u128 rem = Y - (q << t), g = pow5[s];
  uint64_t q17 = (uint64_t)q, N, N15;
  int P;
  /* 16 digits first: when the nearest 16-digit decimal does not read
   * back, no 15-digit one does (it is a 16-digit decimal no nearer to v,
   * and the half-gaps around v are the same on both sides), so a value
   * of 17 digits costs one test, not two.  Below a power of two
   * (lowgap) the gap under v is half the one above: a 15-digit decimal
   * above v may read back where the nearest 16-digit one, below it, does
   * not; there 15 is tried first. */
  if (d->lowgap && round_at(d, q17, rem, t, g, 100, &N15)) {
    P = 15;
    N = N15;
  } else if (round_at(d, q17, rem, t, g, 10, &N)) {
    P = 16;
    if (!d->lowgap && round_at(d, q17, rem, t, g, 100, &N15)) {
      P = 15;
      N = N15;
    }
  } else {
    P = 17; /* always reads back: rounded half to even only */
    u128 half = (u128)1 << (t - 1);
    N = q17 + (rem > half || (rem == half && (q17 & 1)));
  }
  int X = e10;
  if (N == pow10[P]) {
    N = pow10[P - 1];
    X++;
  }
  return (int)put_g(buf, d->neg, N, P, X);
}

/* The shortest of %.15g, %.16g, %.17g reading back as v, without libc:
 * its length; 0 when v is zero, subnormal or outside about [1e-11, 1e17). */
static int
shortest_fast(char *buf, double v)
{
  decoded d;
  if (!decode(v, &d))
    return 0;
  int n = shortest_one(buf, &d);
  if (n > 0)
    return n;
  for (int P = 15; P <= 17; P++) {
    uint64_t N;
    int X, exact,
        rc = digits_near(d.m, d.e, d.lowgap, P, &d.e10, &N, &X, &exact);
    if (rc != 0)
      return 0;
    if (exact || P == 17)
      return (int)put_g(buf, d.neg, N, P, X);
  }
  return 0;
}

/* %.Pg of v (P < 17) without libc: digits_of's N rounded half to even is
 * what printf prints: its length; 0 outside its range (zero, subnormals,
 * about [10^(P-28), 10^(P-1))): the caller uses snprintf. */
static int
fixed_fast(char *buf, double v, int P)
{
  decoded d;
  if (!decode(v, &d))
    return 0;
  uint64_t N;
  int X, exact, rc = digits_near(d.m, d.e, d.lowgap, P, &d.e10, &N, &X, &exact);
  if (rc != 0)
    return 0;
  return (int)put_g(buf, d.neg, N, P, X);
}
#else /* no 128-bit integers: snprintf and strtod always */
static int
shortest_fast(char *buf, double v)
{
  (void)buf;
  (void)v;
  return 0;
}

static int
fixed_fast(char *buf, double v, int P)
{
  (void)buf;
  (void)v;
  (void)P;
  return 0;
}
#endif

/* The shortest of %.15g, %.16g, %.17g that reads back as the same double
 * (0.005, not 0.0050000000000000001): at 17 digits every double round-trips,
 * so the loop always ends; a smaller `digits` is printed as asked.  The
 * usual range goes through shortest_fast (the same bytes, ~9x faster than
 * three snprintf and two strtod: tests/test-table.c compares the two).
 * Returns the length written (the row writer needs no strlen). */
static size_t
format_double(char *buf, size_t len, double v, int digits)
{
  int n;
  if (digits < 17) {
    if ((n = fixed_fast(buf, v, digits)) > 0)
      return (size_t)n;
    snprintf(buf, len, "%.*g", digits, v);
    return strlen(buf);
  }
  if (v == 0) {
    size_t z = 0;
    if (signbit(v))
      buf[z++] = '-';
    buf[z++] = '0';
    buf[z] = '\0';
    return z;
  }
  if ((n = shortest_fast(buf, v)) > 0)
    return (size_t)n;
  for (int d = 15; d <= 17; d++) {
    snprintf(buf, len, "%.*g", d, v);
    if (d == 17 || strtod(buf, NULL) == v)
      break;
  }
  return strlen(buf);
}

static int
begin_cell(gn_table_writer *w)
{
  int rc = 0;
  if (w->ncell++ > 0)
    rc = fputc(sep(w), w->fp);
  return rc;
}

int
gn_table_cell_double(gn_table_writer *w, double v)
{
  int rc = begin_cell(w);
  if (rc >= 0) {
    if (isnan(v))
      rc = fputs("nan", w->fp);
    else if (isinf(v)) {
      if (w->real && w->inf_col < 0)
        w->inf_col = w->ncell - 1;
      rc = fputs(v > 0 ? "inf" : "-inf", w->fp);
    } else {
      char buf[40];
      format_double(buf, sizeof buf, v, w->digits);
      rc = fputs(buf, w->fp);
    }
  }
  return check(w, rc);
}

int
gn_table_cell_long(gn_table_writer *w, long v)
{
  int rc = begin_cell(w);
  if (rc >= 0)
    rc = fprintf(w->fp, "%ld", v);
  return check(w, rc);
}

int
gn_table_cell_str(gn_table_writer *w, const char *s)
{
  int rc = begin_cell(w);
  if (rc >= 0)
    rc = fputs(s, w->fp);
  return check(w, rc);
}

int
gn_table_endrow(gn_table_writer *w)
{
  w->ncell = 0;
  return check(w, fputc('\n', w->fp));
}

/* The row formatted in a local buffer and written in pieces of about 4 kB
 * (one stdio call instead of two a cell). */
int
gn_table_row(gn_table_writer *w, size_t n, const double *vals)
{
  char buf[4096];
  size_t len = 0;
  int rc = 0;
  char sp = sep(w);
  for (size_t k = 0; k < n && rc >= 0; k++) {
    if (len > sizeof buf - 48) {
      rc = fwrite(buf, 1, len, w->fp) == len ? 0 : -1;
      len = 0;
    }
    if (w->ncell++ > 0)
      buf[len++] = sp;
    double v = vals[k];
    const char *word = NULL;
    if (isnan(v)) {
      word = "nan";
    } else if (isinf(v)) {
      if (w->real && w->inf_col < 0)
        w->inf_col = w->ncell - 1;
      word = v > 0 ? "inf" : "-inf";
    }
    if (word) {
      size_t wl = strlen(word);
      memcpy(buf + len, word, wl);
      len += wl;
    } else {
      len += format_double(buf + len, 40, v, w->digits);
    }
  }
  buf[len++] = '\n';
  w->ncell = 0;
  if (rc >= 0)
    rc = fwrite(buf, 1, len, w->fp) == len ? 0 : -1;
  return check(w, rc);
}

int
gn_table_hold(gn_table_writer *w)
{
  if (w->real)
    return check(w, 0);
  FILE *m = open_memstream(&w->hbuf, &w->hlen);
  if (!m)
    return GN_ENOMEM;
  w->real = w->fp;
  w->fp = m;
  w->hblocks = w->nblocks;
  w->inf_col = -1;
  return check(w, 0);
}

const char *
gn_table_held_inf(gn_table_writer *w)
{
  if (!w->real || w->inf_col < 0)
    return NULL;
  size_t k = (size_t)w->inf_col;
  if (k < w->nnames && w->names[k])
    return w->names[k];
  snprintf(w->inf_name, sizeof w->inf_name, "column %zu", k + 1);
  return w->inf_name;
}

int
gn_table_release(gn_table_writer *w, int keep)
{
  if (!w->real)
    return check(w, 0);
  FILE *m = w->fp;
  w->fp = w->real;
  w->real = NULL;
  int rc = fclose(m) == 0 ? 0 : -1; /* hbuf, hlen final only now */
  if (rc >= 0 && keep && w->hlen > 0)
    rc = fwrite(w->hbuf, 1, w->hlen, w->fp) == w->hlen ? 0 : -1;
  if (!keep) {
    w->nblocks = w->hblocks;
    w->ncell = 0;
  }
  free(w->hbuf);
  w->hbuf = NULL;
  w->hlen = 0;
  w->inf_col = -1;
  return check(w, rc);
}

int
gn_table_writer_close(gn_table_writer **wp, int commit, gn_errctx *e)
{
  gn_table_writer *w = *wp;
  if (!w)
    return GN_OK;
  *wp = NULL;
  if (w->real)
    gn_table_release(w, commit);
  free_names(w);
  int status = GN_OK;
  if (fflush(w->fp) != 0 || ferror(w->fp))
    w->failed = 1;
  if (w->to_file) {
    char name[300];
    snprintf(name, sizeof name, "%s", w->out.path);
    if (fclose(w->fp) != 0)
      w->failed = 1;
    status = gni_outfile_finish(&w->out, commit && !w->failed, e);
    if (status == GN_OK && w->failed)
      status = gn_error_set(e, GN_EIO, name, 0, "write error");
  } else if (w->failed) {
    status = gn_error_set(e, GN_EIO, "(stdout)", 0, "write error");
  }
  free(w);
  return status;
}

/* ------------------------------------------------------------------ reader */

struct gn_table_reader {
  gzFile gz; /* plain or gzip'ed, a file or stdin (zlib reads both) */
  char *label;
  char *buf; /* current line */
  size_t cap;
  long line; /* line number of buf */
  long row_line;
  long names_line; /* line of the column names, 0 when none */
  size_t ncols;
  char **names;
  int has_names;
  int allow_nonfinite;
  int pending; /* buf holds a data row not yet returned */
  char *comments;
  size_t ncomments;
};

/* Read one line into r->buf; 0 on success, -1 at EOF, -2 on a read error,
 * -3 out of memory, -4 a NUL byte in the line (gzgets copies it, and a
 * string ending at it would merge the line with the next: the bytes read,
 * counted by gztell, differ from the string's length). */
static int
read_line(gn_table_reader *r)
{
  size_t n = 0;
  z_off_t at = gztell(r->gz);
  for (;;) {
    if (r->cap - n < 2) {
      size_t nc = r->cap ? 2 * r->cap : 4096;
      char *b = realloc(r->buf, nc);
      if (!b)
        return -3;
      r->buf = b;
      r->cap = nc;
    }
    size_t room = r->cap - n;
    if (room > (size_t)1 << 30)
      room = (size_t)1 << 30;
    if (!gzgets(r->gz, r->buf + n, (int)room)) {
      int zerr;
      gzerror(r->gz, &zerr);
      if (zerr != Z_OK && zerr != Z_STREAM_END)
        return -2;
      if (n == 0)
        return -1;
      break; /* a last line without its newline */
    }
    size_t got = strlen(r->buf + n);
    z_off_t now = gztell(r->gz);
    if (at >= 0 && now >= 0 && (z_off_t)got != now - at)
      return -4;
    at = now;
    n += got;
    if (n > 0 && r->buf[n - 1] == '\n')
      break;
  }
  r->line++;
  while (n > 0 && (r->buf[n - 1] == '\n' || r->buf[n - 1] == '\r'))
    r->buf[--n] = '\0';
  return 0;
}

/* The error of a read_line status -2, -3 or -4, at the line after the
 * last one read. */
static int
line_error(const gn_table_reader *r, int rc, gn_errctx *e)
{
  if (rc == -3)
    return gn_error_set(e, GN_ENOMEM, r->label, r->line + 1, "out of memory");
  if (rc == -4)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line + 1,
                        "a NUL byte (a binary or damaged file?)");
  return gn_error_set(e, GN_EIO, r->label, r->line + 1,
                      "read error (a damaged gzip file?)");
}

static int
is_blank(const char *s)
{
  while (*s == ' ' || *s == '\t' || *s == ',')
    s++;
  return *s == '\0';
}

static int
is_comment(const char *s)
{
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '#';
}

/* Split buf in place; returns the number of fields (up to max, counting all).
 */
static size_t
split(char *s, char **fields, size_t max)
{
  size_t n = 0;
  for (;;) {
    while (*s == ' ' || *s == '\t')
      s++;
    if (*s == '\0')
      break;
    char *start = s;
    while (*s && *s != ' ' && *s != '\t' && *s != ',')
      s++;
    if (n < max)
      fields[n] = start;
    n++;
    char *end = s;
    while (*s == ' ' || *s == '\t')
      s++;
    if (*s == ',')
      s++;
    *end = '\0';
    /* an empty field between two commas */
    while (*s == ' ' || *s == '\t')
      s++;
    if (*s == ',') {
      if (n < max)
        fields[n] = s; /* points at ",": not a number, reported as such */
      n++;
      *s++ = '\0';
    }
  }
  return n;
}

static int
parse_number(const char *s, double *v)
{
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  if (end == s || *end != '\0')
    return -1;
  if (errno == ERANGE && fabs(*v) > 1.0)
    return -2; /* overflow; underflow to subnormal/0 is accepted */
  return 0;
}

static void
append_comment(gn_table_reader *r, const char *s)
{
  size_t len = strlen(s);
  char *c = realloc(r->comments, r->ncomments + len + 2);
  if (!c)
    return;
  r->comments = c;
  memcpy(c + r->ncomments, s, len);
  r->ncomments += len;
  c[r->ncomments++] = '\n';
  c[r->ncomments] = '\0';
}

int
gn_table_reader_open(gn_table_reader **rp, const char *path, const char *label,
                     gn_errctx *e)
{
  *rp = NULL;
  gn_table_reader *r = calloc(1, sizeof *r);
  if (!r)
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  r->allow_nonfinite = 1;
  int is_stdin = (!path || strcmp(path, "-") == 0);
  const char *lab = label ? label : (is_stdin ? "(stdin)" : path);
  r->label = strdup(lab);
  if (!r->label) {
    free(r);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  r->gz = gni_gzin_open(path);
  if (!r->gz) {
    int err = errno;
    int status = gn_error_set(e, GN_EIO, lab, 0, "cannot open: %s",
                              err ? GNI_STRERROR(err) : "out of memory");
    free(r->label);
    free(r);
    return status;
  }
  /* find the first non-comment, non-blank line */
  int rc;
  while ((rc = read_line(r)) == 0) {
    if (is_comment(r->buf)) {
      append_comment(r, r->buf);
      continue;
    }
    if (!is_blank(r->buf))
      break;
  }
  if (rc <= -2) {
    int status = line_error(r, rc, e);
    gn_table_reader_close(&r);
    return status;
  }
  if (rc == -1) { /* no data at all */
    *rp = r;
    return GN_OK;
  }
  /* the fields counted as split() counts them (an empty field between two
   * commas is one), then split into an array of that size */
  char *copy = strdup(r->buf);
  if (!copy) {
    gn_table_reader_close(&r);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  size_t n = split(copy, NULL, 0);
  strcpy(copy, r->buf);
  char **fields = malloc((n ? n : 1) * sizeof *fields);
  r->names = calloc(n ? n : 1, sizeof *r->names);
  if (!fields || !r->names) {
    free(fields);
    free(copy);
    gn_table_reader_close(&r);
    return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  n = split(copy, fields, n);
  r->ncols = n;
  int numeric = 1;
  for (size_t k = 0; k < n; k++) {
    double v;
    /* a number out of range still is a number (reported by next()) */
    if (parse_number(fields[k], &v) == -1)
      numeric = 0;
  }
  for (size_t k = 0; k < n; k++) {
    char tmp[32];
    const char *nm = fields[k];
    if (numeric) {
      snprintf(tmp, sizeof tmp, "%zu", k + 1);
      nm = tmp;
    }
    if (!(r->names[k] = strdup(nm))) {
      free(copy);
      free(fields);
      gn_table_reader_close(&r);
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    }
  }
  free(copy);
  free(fields);
  r->has_names = !numeric;
  r->names_line = numeric ? 0 : r->line;
  r->pending = numeric; /* the line is data: hand it out first */
  *rp = r;
  return GN_OK;
}

size_t
gn_table_reader_ncols(const gn_table_reader *r)
{
  return r->ncols;
}

int
gn_table_reader_has_names(const gn_table_reader *r)
{
  return r->has_names;
}

const char *
gn_table_reader_colname(const gn_table_reader *r, size_t k)
{
  return k < r->ncols ? r->names[k] : NULL;
}

long
gn_table_reader_find(const gn_table_reader *r, const char *name)
{
  for (size_t k = 0; k < r->ncols; k++)
    if (strcmp(r->names[k], name) == 0)
      return (long)k;
  return -1;
}

int
gn_table_reader_set_names(gn_table_reader *r, size_t n,
                          const char *const *names, gn_errctx *e)
{
  if (n != r->ncols)
    return gn_error_set(e, GN_EINVAL, r->label, 0,
                        "%zu column names given for %zu columns", n, r->ncols);
  for (size_t k = 0; k < n; k++) {
    char *s = strdup(names[k]);
    if (!s)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    free(r->names[k]);
    r->names[k] = s;
  }
  r->has_names = 1;
  return GN_OK;
}

void
gn_table_reader_allow_nonfinite(gn_table_reader *r, int allow)
{
  r->allow_nonfinite = allow != 0;
}

long
gn_table_reader_names_line(const gn_table_reader *r)
{
  return r->names_line;
}

long
gn_table_reader_line(const gn_table_reader *r)
{
  return r->row_line;
}

const char *
gn_table_reader_comments(const gn_table_reader *r)
{
  return r->comments ? r->comments : "";
}

int
gn_table_reader_next(gn_table_reader *r, double *row, gn_errctx *e)
{
  if (!r->gz)
    return GN_EOF;
  if (!r->pending) {
    int rc;
    while ((rc = read_line(r)) == 0)
      if (!is_comment(r->buf) && !is_blank(r->buf))
        break;
    if (rc == -1)
      return GN_EOF;
    if (rc <= -2)
      return line_error(r, rc, e);
  }
  r->pending = 0;
  r->row_line = r->line;
  /* parse in place, field by field */
  char *s = r->buf;
  size_t k = 0;
  for (;;) {
    while (*s == ' ' || *s == '\t')
      s++;
    if (*s == '\0')
      break;
    char *end;
    if (k >= r->ncols)
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "more than the %zu fields of the header", r->ncols);
    errno = 0;
    double v = strtod(s, &end);
    /* decimal only: no hexadecimal form, no control character that strtod
     * would skip ("\f0x10" is not 16) */
    const char *h = s + (*s == '-' || *s == '+');
    if (end == s || (unsigned char)*s < ' ' || *s == 0x7f
        || (h[0] == '0' && (h[1] == 'x' || h[1] == 'X'))
        || (*end && *end != ' ' && *end != '\t' && *end != ',')) {
      char *q = s;
      while (*q && *q != ' ' && *q != '\t' && *q != ',')
        q++;
      *q = '\0';
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "field %zu (%s): '%.40s' is not a number", k + 1,
                          r->names[k], s);
    }
    if (errno == ERANGE && fabs(v) > 1.0)
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "field %zu (%s): number out of range", k + 1,
                          r->names[k]);
    if (!r->allow_nonfinite && !isfinite(v))
      return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                          "field %zu (%s): %s value not allowed", k + 1,
                          r->names[k], isnan(v) ? "NaN" : "infinite");
    row[k++] = v;
    s = end;
    while (*s == ' ' || *s == '\t')
      s++;
    if (*s == ',')
      s++;
  }
  if (k != r->ncols)
    return gn_error_set(e, GN_EFORMAT, r->label, r->line,
                        "%zu fields, expected %zu", k, r->ncols);
  return GN_OK;
}

void
gn_table_reader_close(gn_table_reader **rp)
{
  gn_table_reader *r = *rp;
  if (!r)
    return;
  *rp = NULL;
  if (r->gz)
    gzclose(r->gz);
  for (size_t k = 0; k < r->ncols; k++)
    free(r->names ? r->names[k] : NULL);
  free(r->names);
  free(r->buf);
  free(r->label);
  free(r->comments);
  free(r);
}
