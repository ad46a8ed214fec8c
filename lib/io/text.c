/* io_text.c -- buffered (gzip-transparent) lines and exact number fields
 * for the dump readers (see io_text.h for the rounding argument). */
#include <config.h>

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include "io/text_impl.h"
/* the AVX-512 row readers (fast_row512m, fast_row512), chosen at run time */
#if GNI_TEXT_FAST_ROW && defined(__x86_64__)                                   \
    && (defined(__clang__) && __clang_major__ >= 8                             \
        || !defined(__clang__) && defined(__GNUC__) && __GNUC__ >= 8)
#define GNI_TEXT_AVX512 1
#include <immintrin.h>
#else
#define GNI_TEXT_AVX512 0
#endif

#include "io/text_impl.h"
#include "core/gzin_impl.h"
#include "core/error_impl.h"
#include "core/mem_impl.h"

struct gni_text {
  gzFile gz;
  char *buf;
  size_t cap, start, end; /* unread data is buf[start, end) */
  size_t nul; /* the first NUL byte of buf[start, end), SIZE_MAX: none */
  int eof;
  long lineno;
  char *last; /* the last line handed out, for gni_text_unget */
  size_t last_len;
  int pushed;
  int last_raw;  /* last ends at its '\n', not NUL-terminated (fast_row) */
  size_t lastnl; /* the last '\n' of buf[start, end), SIZE_MAX: none */
  off_t size;    /* bytes of a regular file (0: a pipe, unknown) */
  char path[256];
};

/* The line buffer's first size and zlib's buffer; the fuzz build
 * (tests/fuzz/run.sh) makes them small, which exercises the growth paths
 * and saves a large allocation per execution. */
#ifndef GNI_TEXT_BUF0
/* with its pad, one 2 MiB block of gni_mem_grow: a huge page, one page
 * fault where 4 KiB pages took 256 a MiB (some 10 us each in a virtual
 * machine) */
#define GNI_TEXT_BUF0 (((size_t)2 << 20) - GNI_TEXT_PAD)
#endif
#ifndef GNI_TEXT_GZBUF
#define GNI_TEXT_GZBUF (1 << 18)
#endif
/* Zero bytes kept after the data in the buffer: a line's fields may be
 * read 16 bytes at a time (gni_text_double_row), up to 15 past the line's
 * NUL, which lies before the data's end. */
#define GNI_TEXT_PAD 16

int
gni_text_open(gni_text **tp, const char *path, gn_errctx *e)
{
  *tp = NULL;
  gni_text *t = calloc(1, sizeof *t);
  if (!t)
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  snprintf(t->path, sizeof t->path, "%s", strcmp(path, "-") ? path : "<stdin>");
  t->gz = gni_gzin_open(path);
  if (!t->gz) {
    int err = errno;
    free(t);
    return gn_error_set(e, GN_EIO, path, 0, "cannot open: %s",
                        err ? GNI_STRERROR(err) : "out of memory");
  }
  struct stat st;
  if (strcmp(path, "-") != 0 && stat(path, &st) == 0 && S_ISREG(st.st_mode))
    t->size = st.st_size;
  gzbuffer(t->gz, GNI_TEXT_GZBUF);
  t->cap = GNI_TEXT_BUF0;
  t->nul = SIZE_MAX;
  t->lastnl = SIZE_MAX;
  void *b = NULL;
  if (gni_mem_grow(&b, 0, t->cap + GNI_TEXT_PAD) != GN_OK)
    b = NULL;
  t->buf = b;
  if (t->buf)
    memset(t->buf, 0, GNI_TEXT_PAD); /* the pad after no data */
  if (!t->buf) {
    gzclose(t->gz);
    free(t);
    return gn_error_set(e, GN_ENOMEM, path, 0, "out of memory");
  }
  *tp = t;
  return GN_OK;
}

void
gni_text_close(gni_text **tp)
{
  gni_text *t = *tp;
  if (!t)
    return;
  *tp = NULL;
  gzclose(t->gz);
  free(t->buf);
  free(t);
}

long
gni_text_lineno(const gni_text *t)
{
  return t->lineno;
}

const char *
gni_text_path(const gni_text *t)
{
  return t->path;
}

void
gni_text_unget(gni_text *t)
{
  if (t->last && !t->pushed) {
    t->pushed = 1;
    t->lineno--;
  }
}

/* zlib's gzerror message begins with the path: drop it (e carries it) */
static const char *
zmsg(const char *msg, const char *path)
{
  size_t n = strlen(path);
  if (!strncmp(msg, path, n) && !strncmp(msg + n, ": ", 2))
    return msg + n + 2;
  return msg;
}

static char *
finish_line(gni_text *t, char *line, size_t len, size_t *lenp)
{
  if (len > 0 && line[len - 1] == '\r')
    line[--len] = '\0';
  t->lineno++;
  t->last = line;
  t->last_len = len;
  *lenp = len;
  return line;
}

/* Read more of the file into buf[end, cap): GN_OK (t->eof set at the end
 * of the input), or GN_EIO / GN_ENOMEM with e filled. */
static int
fill(gni_text *t, gn_errctx *e)
{
  char *s = t->buf + t->start;
  if (t->start > 0) {
    memmove(t->buf, s, t->end - t->start);
    t->end -= t->start;
    if (t->nul != SIZE_MAX)
      t->nul -= t->start;
    t->lastnl = t->lastnl != SIZE_MAX && t->lastnl >= t->start
                    ? t->lastnl - t->start
                    : SIZE_MAX;
    t->start = 0;
  }
  if (t->end + 1 >= t->cap) {
    if (t->cap > SIZE_MAX / 2)
      return gn_error_set(e, GN_ENOMEM, t->path, t->lineno + 1,
                          "line too long");
    void *b = t->buf;
    if (gni_mem_grow(&b, t->end, 2 * t->cap + GNI_TEXT_PAD) != GN_OK)
      return gn_error_set(e, GN_ENOMEM, t->path, t->lineno + 1,
                          "out of memory");
    t->buf = b;
    t->cap *= 2;
  }
  size_t want = t->cap - 1 - t->end;
  if (want > (1u << 30))
    want = 1u << 30;
  int got = gzread(t->gz, t->buf + t->end, (unsigned)want);
  if (got < 0) {
    int zerr;
    const char *msg = gzerror(t->gz, &zerr);
    return gn_error_set(e, GN_EIO, t->path, t->lineno + 1, "read error: %s",
                        zerr == Z_ERRNO ? GNI_STRERROR(errno)
                                        : zmsg(msg, t->path));
  }
  if (got == 0) {
    int zerr;
    const char *msg = gzerror(t->gz, &zerr);
    if (zerr != Z_OK && zerr != Z_STREAM_END)
      return gn_error_set(e, GN_EIO, t->path, t->lineno + 1, "read error: %s",
                          zerr == Z_ERRNO ? GNI_STRERROR(errno)
                                          : zmsg(msg, t->path));
    t->eof = 1;
  }
  if (t->nul == SIZE_MAX && got > 0) {
    const char *z = memchr(t->buf + t->end, '\0', (size_t)got);
    if (z)
      t->nul = (size_t)(z - t->buf);
  }
  for (size_t k = (size_t)got; k-- > 0;) /* memrchr, which is GNU's */
    if (t->buf[t->end + k] == '\n') {
      t->lastnl = t->end + k;
      break;
    }
  t->end += (size_t)got;
  memset(t->buf + t->end, 0, GNI_TEXT_PAD);
  return GN_OK;
}

/* A NUL byte inside a line: the line's string would end there and drop
 * what follows (a digit cut: "0.5\0" "7" read as 0.5), so the line is
 * refused, gzip'ed or not. */
static int
nul_error(gni_text *t, gn_errctx *e)
{
  return gn_error_set(e, GN_EFORMAT, t->path, t->lineno + 1,
                      "a NUL byte (a binary or damaged file?)");
}

/* memchr(s, '\n', n) for a line of the buffer: 16 bytes at a time inline
 * (a dump's line is some 30 to 100 bytes; memchr was a call a line).  It
 * reads up to 15 bytes beyond s + n, which the buffer's GNI_TEXT_PAD
 * bytes after the data keep readable. */
static inline char *
find_nl(char *s, size_t n)
{
#if defined(__SSE2__)
  const __m128i nlv = _mm_set1_epi8('\n');
  for (size_t off = 0; off < n; off += 16) {
    __m128i x = _mm_loadu_si128((const __m128i *)(const void *)(s + off));
    unsigned m = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(x, nlv));
    if (n - off < 16)
      m &= (1u << (n - off)) - 1; /* the bytes of the data only */
    if (m)
      return s + off + (unsigned)__builtin_ctz(m);
  }
  return NULL;
#else
  return memchr(s, '\n', n);
#endif
}

int
gni_text_line(gni_text *t, char **line, size_t *len, gn_errctx *e)
{
  if (t->pushed) {
    t->pushed = 0;
    t->lineno++;
    *line = t->last;
    *len = t->last_len;
    if (t->last_raw) { /* a row of gni_text_fast_row, now a string */
      t->last[t->last_len] = '\0';
      t->last_raw = 0;
    }
    return GN_OK;
  }
  t->last = NULL;
  for (;;) {
    char *s = t->buf + t->start;
    char *nl = find_nl(s, t->end - t->start);
    if (nl && t->nul < (size_t)(nl - t->buf))
      return nul_error(t, e);
    if (nl) {
      *nl = '\0';
      t->last_raw = 0;
      t->start = (size_t)(nl - t->buf) + 1;
      *line = finish_line(t, s, (size_t)(nl - s), len);
      return GN_OK;
    }
    if (t->eof) {
      if (t->start < t->end) {
        /* a last line without its newline: every dump writer ends its
         * lines, so this is a file cut short (a killed run, a full disk),
         * possibly inside a number ("1.25" -> "1.2"): refuse it rather
         * than read a wrong value.  Trailing blanks alone are ignored. */
        if (t->nul < t->end)
          return nul_error(t, e);
        size_t n = t->end - t->start;
        int blank = 1;
        for (size_t k = 0; k < n; k++)
          if (s[k] != ' ' && s[k] != '\t' && s[k] != '\r')
            blank = 0;
        t->start = t->end;
        if (blank)
          return GN_EOF;
        return gn_error_set(e, GN_EFORMAT, t->path, t->lineno + 1,
                            "the last line has no end (file cut short?)");
      }
      return GN_EOF;
    }
    int rc = fill(t, e);
    if (rc != GN_OK)
      return rc;
  }
}

int
gni_text_peek(gni_text *t, size_t want, const char **data, size_t *len,
              gn_errctx *e)
{
  while (t->end - t->start < want && !t->eof) {
    int rc = fill(t, e);
    if (rc != GN_OK)
      return rc;
  }
  *data = t->buf + t->start;
  *len = t->end - t->start < want ? t->end - t->start : want;
  return GN_OK;
}

int
gni_text_bytes(gni_text *t, double *done, double *total)
{
  if (t->size <= 0)
    return -1;
  z_off_t at = gzoffset(t->gz); /* of the file, compressed or not */
  *done = at < 0 ? 0 : (double)at;
  *total = (double)t->size;
  return 0;
}

int
gni_text_compressed(gni_text *t)
{
  return !gzdirect(t->gz);
}

size_t
gni_text_reserve_rows(gni_text *const *piece, size_t npiece, size_t n,
                      size_t ncol, size_t fallback)
{
  if (fallback > n)
    fallback = n;
  if (n <= fallback)
    return n;
  double bytes = 0;
  for (size_t k = 0; k < npiece; k++) {
    double done, total;
    if (gni_text_compressed(piece[k])
        || gni_text_bytes(piece[k], &done, &total) != 0)
      return fallback;
    bytes += total;
  }
  double most = bytes / (2.0 * (double)(ncol ? ncol : 1));
  return (double)n <= most ? n : fallback;
}

/* ------------------------------------------------------------ numbers */

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 u128;
#endif

static const double p10d[23]
    = { 1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };

static const uint64_t p10u[20] = { 1u,
                                   10u,
                                   100u,
                                   1000u,
                                   10000u,
                                   100000u,
                                   1000000u,
                                   10000000u,
                                   100000000u,
                                   1000000000u,
                                   10000000000u,
                                   100000000000u,
                                   1000000000000u,
                                   10000000000000u,
                                   100000000000000u,
                                   1000000000000000u,
                                   10000000000000000u,
                                   100000000000000000u,
                                   1000000000000000000u,
                                   10000000000000000000u };

static inline int
is_end(char c)
{
  return c == '\0' || c == ' ' || c == '\t';
}

/* 2^-s for 0 <= s <= 1000 (a normal double), exactly */
static inline double
pow2neg(int s)
{
  union {
    uint64_t u;
    double d;
  } x;
  x.u = (uint64_t)(1023 - s) << 52;
  return x.d;
}

/* The forms the fast scan leaves to strtod: more than 19 significant
 * digits, exponents beyond the fast paths (overflow to inf is reported as
 * non-finite; underflow rounds to a subnormal or to +-0 as strtod does), and
 * the nan/inf spellings.  Hexadecimal floating constants ("0x1p3"), which
 * strtod also takes, are refused: no dump writer prints them, and a field
 * such as "0x10" in a dump is a damaged file rather than 16. */
static int
slow_double(char *start, char **pp, double *v)
{
  char *end;
  /* a control character first ('\f', '\v', '\r') is no number either:
   * strtod would skip it ("\f0x10" read as 16 past the hex check) */
  if ((unsigned char)*start <= ' ' || *start == 0x7f)
    return GNI_TEXT_NOTNUM;
  const char *h = start + (*start == '-' || *start == '+');
  if (h[0] == '0' && (h[1] == 'x' || h[1] == 'X'))
    return GNI_TEXT_NOTNUM;
  errno = 0;
  double d = strtod(start, &end);
  if (end == start || !is_end(*end))
    return GNI_TEXT_NOTNUM;
  /* strtod skips leading white space: a field of it ('\f', '\v', '\r')
   * before a blank would be read as the number after the blank, beyond
   * the field's end (the row "1 \f 6" as the two numbers 1 and 6) */
  for (const char *q = start; q < end; q++)
    if (*q == ' ' || *q == '\t')
      return GNI_TEXT_NOTNUM;
  *v = d;
  *pp = end;
  return isfinite(d) ? 0 : GNI_TEXT_NONFINITE;
}

#if defined(__GNUC__)
#define GNI_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define GNI_ALWAYS_INLINE inline
#endif
#if defined(__GNUC__) && defined(__x86_64__) && defined(__SIZEOF_INT128__)
#define GNI_DIVQ 1
/* m / 10^k correctly rounded (m > 2^53 or so, 1 <= k <= 19: the
 * 17-digit fields of %.17g), with one 128/64 hardware division where the
 * u128 path below calls libgcc's 128-bit division and conversion (9 % and
 * 5 % of granum state on %.17g dumps, issue 15).  m and D = 10^k are
 * shifted to their top bit 63 (mt, Dt); N = mt 2^64, or mt 2^63 when mt >=
 * Dt, so that Q = N / Dt lies in [2^63, 2^64) and N's high word is below
 * Dt (the quotient fits: one divq).  N / Dt is the rational m 2^s / D with
 * s = e + cm - cd (3 <= s <= 127), so Q with a sticky bit for a non-zero
 * remainder, converted once (64 bits, the sticky bit far below the
 * rounding bit, text_impl.h) and scaled by 2^-s exactly, is the correctly
 * rounded m / 10^k. */
static GNI_ALWAYS_INLINE double
div_pow10_exact(uint64_t m, int k)
{
  uint64_t D = p10u[k];
  int cm = __builtin_clzll(m), cd = __builtin_clzll(D);
  uint64_t mt = m << cm, Dt = D << cd, hi, lo;
  int e;
  if (mt < Dt) {
    hi = mt;
    lo = 0;
    e = 64;
  } else {
    hi = mt >> 1;
    lo = mt << 63;
    e = 63;
  }
  uint64_t q, r;
  __asm__("divq %4" : "=a"(q), "=d"(r) : "a"(lo), "d"(hi), "rm"(Dt) : "cc");
  q |= r != 0;
  return (double)q * pow2neg(e + cm - cd);
}

/* 10^-k = (R + delta) 2^-(63 + t) for 1 <= k <= 19, 0 <= delta < 1: R =
 * floor(2^(63 + t) / 10^k) in [2^63, 2^64) (t the bit length of 10^k),
 * each a constant expression of 128-bit integers folded by the compiler. */
#define R10(t, p)                                                              \
  {                                                                            \
    (uint64_t)(((u128)1 << (63 + (t))) / (u128)UINT64_C(p)), (t)               \
  }
static const struct {
  uint64_t r;
  int t;
} r10[20] = {
  { 0, 0 },
  R10(4, 10),
  R10(7, 100),
  R10(10, 1000),
  R10(14, 10000),
  R10(17, 100000),
  R10(20, 1000000),
  R10(24, 10000000),
  R10(27, 100000000),
  R10(30, 1000000000),
  R10(34, 10000000000),
  R10(37, 100000000000),
  R10(40, 1000000000000),
  R10(44, 10000000000000),
  R10(47, 100000000000000),
  R10(50, 1000000000000000),
  R10(54, 10000000000000000),
  R10(57, 100000000000000000),
  R10(60, 1000000000000000000),
  R10(64, 10000000000000000000),
};
#undef R10

/* RN((u + f) / 2) as a double, for u >= 2^62 and a fraction 0 <= f < 1
 * that is nonzero exactly when s is: u / 2 with the bit it drops and s as
 * a sticky bit 0 (the rounding bit lies at bit 8 or above), one signed
 * conversion without a branch. */
static GNI_ALWAYS_INLINE double
half_sticky(uint64_t u, int s)
{
  return (double)(int64_t)((u >> 1) | (u & 1) | (uint64_t)(s != 0));
}

/* m / 10^k correctly rounded (m > 2^53, 1 <= k <= 19) without a division
 * for all but about one in 500 of them: mt = m shifted to top bit 63, A =
 * mt R (one 64x64 -> 128 multiply; R of r10).  The exact mt 10^-k 2^(63 +
 * t) = A + mt delta lies in [A, A + 2^64), between the 128-bit numbers
 * (h, l) and (h + 1, l) of A's words (2^62 <= h < 2^64 - 1: A <= (2^64 -
 * 1)^2).  Rounding is monotonic: when both ends round to the same double
 * (half_sticky, each exact), so does the exact value, scaled by 2^-(t + lz
 * - 2) exactly (a normal double: m 10^-k > 2^53 10^-19).  Otherwise -- a
 * midpoint between two doubles within one unit of h -- div_pow10_exact's
 * division. */
static GNI_ALWAYS_INLINE double
div_pow10(uint64_t m, int k)
{
  int lz = __builtin_clzll(m);
  u128 A = (u128)(m << lz) * r10[k].r;
  uint64_t h = (uint64_t)(A >> 64), l = (uint64_t)A;
  double y0 = half_sticky(h, l != 0), y1 = half_sticky(h + 1, l != 0);
  if (y0 == y1)
    return y0 * pow2neg(r10[k].t + lz - 2);
  return div_pow10_exact(m, k);
}
#else
#define GNI_DIVQ 0
#endif

/* The end of a field after its mantissa m (digits without the point,
 * up to 19 significant ones) and the power of ten exp10 it is scaled by:
 * the exponent part, the end of the field, the correctly rounded value
 * (the cases of text_impl.h).  p is at the character after the mantissa. */
static GNI_ALWAYS_INLINE int
finish_double(char *start, char *p, int neg, uint64_t m, long long exp10,
              char **pp, double *v)
{
  unsigned d;
  if (*p == 'e' || *p == 'E') {
    p++;
    int eneg = *p == '-';
    p += *p == '-' || *p == '+';
    if ((unsigned)(*p - '0') >= 10)
      return slow_double(start, pp, v);
    long long ex = 0;
    while ((d = (unsigned)(*p - '0')) < 10) {
      if (ex < 100000)
        ex = ex * 10 + d;
      p++;
    }
    exp10 += eneg ? -ex : ex;
  }
  if (!is_end(*p))
    return slow_double(start, pp, v);
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
  /* the fast paths assume that double arithmetic rounds once, to double
   * (not to x87 extended precision first) */
  return slow_double(start, pp, v);
#endif
  double x;
  if (m == 0) {
    x = 0.0;
  } else if (m <= (UINT64_C(1) << 53) && exp10 >= -22 && exp10 <= 22) {
    x = (double)m;
    x = exp10 >= 0 ? x * p10d[exp10] : x / p10d[-exp10];
#ifdef __SIZEOF_INT128__
  } else if (exp10 >= 0 && exp10 <= 19) {
    x = (double)((u128)m * p10u[exp10]);
#if GNI_DIVQ
  } else if (exp10 < 0 && exp10 >= -19) {
    x = div_pow10(m, (int)-exp10);
#endif
  } else if (exp10 < 0 && exp10 >= -21) {
    int k = (int)-exp10;
    u128 D = k <= 19 ? (u128)p10u[k] : (u128)p10u[19] * p10u[k - 19];
    int s = 64 + __builtin_clzll(m);
    u128 N = (u128)m << s;
    u128 Q = N / D;
    Q |= (N - Q * D) != 0; /* sticky bit: Q >= 2^54 (see io_text.h) */
    x = (double)Q * pow2neg(s);
#endif
  } else {
    return slow_double(start, pp, v);
  }
  *v = neg ? -x : x;
  *pp = p;
  return 0;
}

int
gni_text_double(char **pp, double *v)
{
  char *p = *pp, *start = p;
  int neg = *p == '-';
  p += *p == '-' || *p == '+';
  /* the scan takes up to 19 significant digits, one branch a digit; a
   * longer mantissa (rare: %.17g prints 17) goes to strtod */
  char *mant = p;
  uint64_t m = 0;
  unsigned d;
  long long exp10 = 0;
  while (*p == '0')
    p++;
  char *sig = p;
  while ((d = (unsigned)(*p - '0')) < 10) {
    m = m * 10 + d;
    p++;
  }
  ptrdiff_t nd = p - sig;
  int dot = *p == '.';
  if (dot) {
    p++;
    if (nd == 0) {
      char *z = p;
      while (*p == '0')
        p++;
      exp10 = -(long long)(p - z);
    }
    char *frac = p;
    while ((d = (unsigned)(*p - '0')) < 10) {
      m = m * 10 + d;
      p++;
    }
    nd += p - frac;
    exp10 -= (long long)(p - frac);
  }
  if (p - mant == dot || nd > 19) /* no digit, or too many for m */
    return slow_double(start, pp, v);
  return finish_double(start, p, neg, m, exp10, pp, v);
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
/* The digits at p, eight bytes at once (SWAR): how many of the 8 bytes
 * from p are decimal digits before the first other byte (0..8), and in
 * *val the value of those digits.  Reads p[0..7]. */
static GNI_ALWAYS_INLINE unsigned
digits8(const char *p, uint64_t *val)
{
  const uint64_t hi = UINT64_C(0xF0F0F0F0F0F0F0F0),
                 c30 = UINT64_C(0x3030303030303030);
  uint64_t x;
  memcpy(&x, p, 8);
  /* a byte is a digit when its high nibble is 3 before and after adding
   * 6 (0x30..0x39); a carry out of a byte >= 0xFA reaches only the bytes
   * after it, beyond the first non-digit */
  uint64_t bad
      = ((x & hi) ^ c30) | (((x + UINT64_C(0x0606060606060606)) & hi) ^ c30);
  unsigned k = bad ? (unsigned)__builtin_ctzll(bad) >> 3 : 8;
  if (k == 0) {
    *val = 0;
    return 0;
  }
  /* the k digits into the top bytes (the first char is the lowest byte),
   * zeros before them; then pairs, quads and the eight combined */
  uint64_t y = (x - c30) << (8 * (8 - k));
  y = y * 10 + (y >> 8);
  y = ((y & UINT64_C(0x000000FF000000FF)) * (100 + (UINT64_C(1000000) << 32))
       + ((y >> 16) & UINT64_C(0x000000FF000000FF))
             * (1 + (UINT64_C(10000) << 32)))
      >> 32;
  *val = (uint32_t)y;
  return k;
}

/* The value of the n digits at p (1 <= n <= 8, all decimal digits, as
 * the caller found them).  Reads p[0..7]. */
static GNI_ALWAYS_INLINE uint64_t
digits_n(const char *p, unsigned n)
{
  const uint64_t c30 = UINT64_C(0x3030303030303030);
  uint64_t x;
  memcpy(&x, p, 8);
  uint64_t y = (x - c30) << (8 * (8 - n));
  y = y * 10 + (y >> 8);
  y = ((y & UINT64_C(0x000000FF000000FF)) * (100 + (UINT64_C(1000000) << 32))
       + ((y >> 16) & UINT64_C(0x000000FF000000FF))
             * (1 + (UINT64_C(10000) << 32)))
      >> 32;
  return (uint32_t)y;
}

#if defined(__SSE2__)
/* The bytes of x that end a field (NUL, blank, tab) as the low 16 bits'
 * mask, byte 0 the lowest. */
static GNI_ALWAYS_INLINE unsigned
field_end_mask_at(__m128i x, char eol)
{
  __m128i endb
      = _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(x, _mm_set1_epi8(eol)),
                                  _mm_cmpeq_epi8(x, _mm_set1_epi8(' '))),
                     _mm_cmpeq_epi8(x, _mm_set1_epi8('\t')));
  return (unsigned)_mm_movemask_epi8(endb);
}
static GNI_ALWAYS_INLINE unsigned
field_end_mask(__m128i x)
{
  return field_end_mask_at(x, '\0');
}

/* The short fields of LAMMPS's %g and of fixed-point forms, [+-]digits
 * [.digits] of at most 15 bytes with at most 8 digits on either side of
 * the point and no exponent (most fields of such dumps): the field's end,
 * its point and the test that every other byte is a digit from one 16-byte
 * load, then the two digit runs from two independent 8-byte loads (the
 * 8-byte scan below finds where the digits end before it reads on, one
 * load after the other); m = the digits without the point (at most 15:
 * m < 10^15 < 2^53, exactly a double) and m / 10^nf, nf <= 8, by one
 * division of two exact doubles, correctly rounded (Clinger's case,
 * text_impl.h).  Returns 0 with *pp and *v set, or -1 when the field has
 * another form (nothing set).  Reads p[0..15]. */
static GNI_ALWAYS_INLINE int
short_double_at(char **pp, double *v, char eol)
{
  const char *p = *pp;
  __m128i x = _mm_loadu_si128((const __m128i *)(const void *)p);
  unsigned endm = field_end_mask_at(x, eol);
  /* bytes 0x80..0xff are negative here: not digits */
  __m128i dig = _mm_and_si128(_mm_cmpgt_epi8(x, _mm_set1_epi8('0' - 1)),
                              _mm_cmpgt_epi8(_mm_set1_epi8('9' + 1), x));
  unsigned digm = (unsigned)_mm_movemask_epi8(dig);
  unsigned dotm
      = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(x, _mm_set1_epi8('.')));
  if (endm == 0)
    return -1; /* 16 bytes or more */
  unsigned len = (unsigned)__builtin_ctz(endm), below = (1u << len) - 1;
  unsigned sgn = p[0] == '-' || p[0] == '+';
  digm &= below;
  dotm &= below;
  /* a sign first, digits, at most one point, at least one digit */
  if ((digm | dotm | sgn) != below || (dotm & (dotm - 1)) != 0 || digm == 0)
    return -1;
  unsigned d = dotm ? (unsigned)__builtin_ctz(dotm) : len; /* the point */
  unsigned ni = d - sgn, nf = dotm ? len - d - 1 : 0;
  if (ni > 8 || nf > 8)
    return -1;
  uint64_t ip = ni ? digits_n(p + sgn, ni) : 0;
  uint64_t fp = nf ? digits_n(p + d + 1, nf) : 0;
  uint64_t m = ip * p10u[nf] + fp; /* < 10^15: len <= 15 */
  double y = (double)m / p10d[nf];
  *v = p[0] == '-' ? -y : y;
  *pp = (char *)p + len;
  return 0;
}
static GNI_ALWAYS_INLINE int
short_double(char **pp, double *v)
{
  return short_double_at(pp, v, '\0');
}
#endif

static int
row_double(char **pp, double *v)
{
  char *p = *pp, *start = p;
  int neg = *p == '-';
  p += *p == '-' || *p == '+';
  char *mant = p;
  uint64_t m, part;
  unsigned k = digits8(p, &m);
  unsigned nd = k; /* every digit, leading zeros too */
  p += k;
  while (k == 8 && nd <= 19 && (unsigned)(*p - '0') < 10) {
    k = digits8(p, &part);
    m = m * p10u[k] + part;
    nd += k;
    p += k;
  }
  long long exp10 = 0;
  int dot = *p == '.';
  if (dot) {
    p++;
    do {
      k = digits8(p, &part);
      m = m * p10u[k] + part;
      nd += k;
      exp10 -= k;
      p += k;
    } while (k == 8 && nd <= 19 && (unsigned)(*p - '0') < 10);
  }
  /* no digit, or more than 19 (the scan of gni_text_double strips the
   * leading zeros and goes to strtod beyond 19 significant digits) */
  if (p - mant == dot || nd > 19)
    return gni_text_double(pp, v);
  return finish_double(start, p, neg, m, exp10, pp, v);
}

static GNI_ALWAYS_INLINE int
double_row(char **pp, double *v)
{
#if defined(__SSE2__) && (!defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD == 0)
  if (short_double(pp, v) == 0) /* the short fields first */
    return 0;
#endif
  return row_double(pp, v);
}
#else
static GNI_ALWAYS_INLINE int
double_row(char **pp, double *v)
{
  return gni_text_double(pp, v);
}
#endif

int
gni_text_double_row(char **pp, double *v)
{
  return double_row(pp, v);
}

/* gni_text_skip_field on a line from gni_text_line: the end of a field
 * of up to 15 bytes (a LAMMPS index column) from one 16-byte load, longer
 * ones byte by byte from there.  Reads p[0..15] (p is before the line's
 * NUL: the buffer's zeros after it keep them readable). */
static GNI_ALWAYS_INLINE char *
skip_field(char *p)
{
#if defined(__SSE2__)
  __m128i x = _mm_loadu_si128((const __m128i *)(const void *)p);
  unsigned endm = field_end_mask(x);
  if (endm)
    return p + __builtin_ctz(endm);
  return gni_text_skip_field(p + 16);
#else
  return gni_text_skip_field(p);
#endif
}

int
gni_text_row(char **pp, size_t ncol, const int *slot, double *vals, size_t *col)
{
  char *p = gni_text_skip_blanks(*pp);
  for (size_t k = 0; k < ncol; k++) {
    *pp = p;
    *col = k;
    if (!*p)
      return GNI_TEXT_FEW;
    if (slot[k] >= 0) {
      char *q = p; /* p stays at the field when it fails */
      int bad = double_row(&q, &vals[slot[k]]);
      if (bad)
        return bad;
      p = q;
    } else {
      p = skip_field(p);
    }
    p = gni_text_skip_blanks(p);
  }
  *pp = p;
  *col = ncol;
  return *p ? GNI_TEXT_MANY : 0;
}

#if GNI_TEXT_FAST_ROW
/* lt[n]: bytes 0..n-1 of 16 set (n <= 16) */
static const unsigned char lt_bytes[32]
    = { 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0,    0,    0,    0,    0,    0,
        0,    0,    0,    0,    0,    0,    0,    0,    0,    0 };
static GNI_ALWAYS_INLINE __m128i
load_lt(unsigned n)
{
  return _mm_loadu_si128((const __m128i *)(const void *)(lt_bytes + 16 - n));
}
/* inv5[z] 5^z = 1 modulo 2^64 */
static const uint64_t inv5[16] = {
  UINT64_C(0x0000000000000001), UINT64_C(0xcccccccccccccccd),
  UINT64_C(0x8f5c28f5c28f5c29), UINT64_C(0x1cac083126e978d5),
  UINT64_C(0xd288ce703afb7e91), UINT64_C(0x5d4e8fb00bcbe61d),
  UINT64_C(0x790fb65668c26139), UINT64_C(0xe5032477ae8d46a5),
  UINT64_C(0xc767074b22e90e21), UINT64_C(0x8e47ce423a2e9c6d),
  UINT64_C(0x4fa7f60d3ed61f49), UINT64_C(0x0fee64690c913975),
  UINT64_C(0x3662e0e1cf503eb1), UINT64_C(0xa47a2cf9f6433fbd),
  UINT64_C(0x54186f653140a659), UINT64_C(0x7738164770402145),
};
#endif

#if GNI_TEXT_FAST_ROW
/* -y when the field's first byte c0 is '-', else y (y >= 0, +0 too: -0
 * for "-0"), by setting the sign bit: no branch on the sign, which is
 * random in a force column (half the branches mispredicted) */
static GNI_ALWAYS_INLINE double
with_sign(double y, char c0)
{
  uint64_t u;
  memcpy(&u, &y, sizeof u);
  u |= (uint64_t)(c0 == '-') << 63;
  memcpy(&y, &u, sizeof y);
  return y;
}

/* A field of a row of gni_text_fast_row at p (not a blank): the number
 * short_double_at(&p, v, '\n') reads (v NULL: a field skipped, any bytes
 * up to a blank or the '\n'), then the blanks after it, all from one
 * 16-byte load (the loop of gni_text_skip_blanks only for a run of blanks
 * to the load's end).  0 with *pp after the blanks (at the next field or
 * the '\n'), or -1 (nothing set) for a field short_double_at refuses, an
 * empty one (p at the '\n') or a skipped one of 16 bytes or more.  Reads
 * p[0..15]. */
static GNI_ALWAYS_INLINE int
row_field(char **pp, double *v)
{
  char *p = *pp;
  __m128i x = _mm_loadu_si128((const __m128i *)(const void *)p);
  unsigned blankm = (unsigned)_mm_movemask_epi8(
      _mm_or_si128(_mm_cmpeq_epi8(x, _mm_set1_epi8(' ')),
                   _mm_cmpeq_epi8(x, _mm_set1_epi8('\t'))));
  unsigned endm
      = blankm
        | (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(x, _mm_set1_epi8('\n')));
  if (endm == 0)
    return -1; /* 16 bytes or more */
  unsigned len = (unsigned)__builtin_ctz(endm), below = (1u << len) - 1;
  if (v) { /* short_double_at's tests and sums */
    /* the digits: the bytes whose x - '0' (wrapping) is at most 9 as an
     * unsigned byte, the one subtraction the sums below take too */
    __m128i x0 = _mm_sub_epi8(x, _mm_set1_epi8('0'));
    __m128i dig = _mm_cmpeq_epi8(_mm_min_epu8(x0, _mm_set1_epi8(9)), x0);
    unsigned digm = (unsigned)_mm_movemask_epi8(dig) & below;
    unsigned dotm
        = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(x, _mm_set1_epi8('.')))
          & below;
    char c0 = p[0];
    unsigned sgn = c0 == '-' || c0 == '+';
    if ((digm | dotm | sgn) != below || (dotm & (dotm - 1)) != 0 || digm == 0)
      return -1;
    if (!dotm && len - sgn <= 8) { /* an integer of up to 8 digits (ids) */
      *v = with_sign((double)digits_n(p + sgn, len - sgn), c0);
      goto blanks;
    }
    /* at most 15 bytes: m < 10^15 < 2^53, exactly a double, nf <= 14 (no
     * limit of 8 digits a side as in short_double_at: these are the bits
     * of finish_double's m / 10^nf for the longer sides too) */
    unsigned d = dotm ? (unsigned)__builtin_ctz(dotm) : len;
    unsigned nf = dotm ? len - d - 1 : 0;
    /* the digits of bytes 0..len-1 (the sign and the point 0), those
     * after the point moved down a byte over it: 15 - z digit places with
     * the last digit at byte 15 - z; V, bytes 0..15 read as a 16-digit
     * number, is m 10^z, from pairs, quads and octets (pmaddwd) */
    __m128i dv = _mm_and_si128(x0, _mm_and_si128(dig, load_lt(len)));
    __m128i lt_d = load_lt(d);
    dv = _mm_or_si128(_mm_and_si128(dv, lt_d),
                      _mm_srli_si128(_mm_andnot_si128(lt_d, dv), 1));
    unsigned z = 16 - len + (dotm != 0);
    __m128i zero = _mm_setzero_si128();
    const __m128i w10 = _mm_set1_epi32(0x0001000a),
                  w100 = _mm_set1_epi32(0x00010064),
                  w1e4 = _mm_set1_epi32(0x00012710);
    __m128i q2
        = _mm_packs_epi32(_mm_madd_epi16(_mm_unpacklo_epi8(dv, zero), w10),
                          _mm_madd_epi16(_mm_unpackhi_epi8(dv, zero), w10));
    __m128i q4 = _mm_madd_epi16(q2, w100);
    __m128i q8 = _mm_madd_epi16(_mm_packs_epi32(q4, q4), w1e4);
    uint64_t o8;
    _mm_storel_epi64((__m128i *)(void *)&o8, q8);
    uint64_t V = (o8 & 0xffffffffu) * 100000000u + (o8 >> 32);
    /* m = V / 10^z, exactly (V is a multiple): V / 2^z times the inverse
     * of 5^z modulo 2^64 */
    uint64_t m = (V >> z) * inv5[z];
    /* m < 2^53 converted as a signed integer (the same value: no test of
     * the top bit as an unsigned conversion makes) */
    *v = with_sign((double)(int64_t)m / p10d[nf], c0);
  } else if (len == 0) {
    return -1; /* at the '\n': a field missing */
  }
blanks:;
  /* the first byte from the field's end on that is not a blank (the
   * '\n' is none; bits 16 up are set: at most 16) */
  unsigned skip = (unsigned)__builtin_ctz(~blankm & ~below);
  p += skip;
  if (skip == 16)
    p = gni_text_skip_blanks(p);
  *pp = p;
  return 0;
}
#endif

#if GNI_TEXT_AVX512
/* The whole row from one 64-byte load (AVX-512: F, BW, DQ, VL, VBMI,
 * VBMI2; chosen at run time, gni_text_simd): the blank, digit, point and
 * sign masks of the row at once, the fields found by their bits, and the
 * digits of up to four fields converted per register: the digits of the
 * fields read compressed (vpcompressb, the points and signs dropped),
 * each field's moved right-aligned into a 16-byte lane of its own
 * (vpermb), read as a 16-digit number by pairs, quads and octets
 * (pmaddubsw, pmaddwd) and converted exactly (m < 10^15 < 2^53: at most
 * 15 digits a field), then m / 10^nf by one correctly rounded division
 * of two exact doubles, the sign set by its bit: the same operations, so
 * the same bits, as row_field's.  Fields of any length are taken (up to
 * 15 digits, [+-]digits[.digits], "5." and ".5" too); the line, its '\n'
 * included, must lie in the 64 bytes.  0 when the row is read (nothing
 * done to t: the caller counts the line), 1 when it is not (vals may be
 * written): the row then goes to row_field's loop. */
#define GNI_AVX512_TARGET                                                      \
  __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx512vbmi,"       \
                        "avx512vbmi2,popcnt,bmi,bmi2")))
/* The byte masks of a row in x, its bytes before the '\n' in valid:
 * digits D (all 64 bytes), points P, signs S, and the first and last
 * bytes of its fields (runs of bytes other than ' ' and '\t' in valid),
 * FS and FE: the two AVX-512 row readers' first step. */
typedef struct {
  uint64_t D, P, S, FS, FE;
} row_masks;

GNI_AVX512_TARGET static inline __attribute__((always_inline)) row_masks
row_masks512(__m512i x, uint64_t valid)
{
  row_masks m;
  uint64_t B = _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8(' '))
               | _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8('\t'));
  __m512i x0 = _mm512_sub_epi8(x, _mm512_set1_epi8('0'));
  m.D = _mm512_cmple_epu8_mask(x0, _mm512_set1_epi8(9));
  m.P = _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8('.'));
  m.S = _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8('-'))
        | _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8('+'));
  uint64_t NB = valid & ~B;
  m.FS = NB & ~(NB << 1); /* first */
  m.FE = NB & ~(NB >> 1); /* last */
  return m;
}

GNI_AVX512_TARGET static int
fast_row512(const char *s, size_t avail, size_t ncol, const int *slot,
            double *vals, size_t *lenp)
{
  if (avail < 64 || ncol == 0 || ncol > 32)
    return 1;
  __m512i x = _mm512_loadu_si512((const void *)s);
  uint64_t nl = _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8('\n'));
  if (!nl)
    return 1; /* a longer row */
  unsigned L = (unsigned)__builtin_ctzll(nl);
  /* a '\r' before the '\n' is no field (gni_text_line drops it) */
  if (L > 0 && s[L - 1] == '\r')
    return 1;
  uint64_t valid = (UINT64_C(1) << L) - 1; /* L <= 63 */
  row_masks rm = row_masks512(x, valid);
  uint64_t D = rm.D & valid, P = rm.P, S = rm.S, FS = rm.FS, FE = rm.FE;
  __m512i x0 = _mm512_sub_epi8(x, _mm512_set1_epi8('0')); /* the digits */
  if ((size_t)__builtin_popcountll(FS) != ncol)
    return 1; /* a field fewer or more: gni_text_row's errors */
  uint64_t starts = FS, R = 0;
  unsigned nd[32], nf[32], nr = 0;
  uint64_t neg[32];
  int dst[32];
  for (size_t k = 0; k < ncol; k++) {
    unsigned st = (unsigned)__builtin_ctzll(FS),
             en = (unsigned)__builtin_ctzll(FE) + 1;
    FS &= FS - 1;
    FE &= FE - 1;
    if (slot[k] < 0)
      continue;
    uint64_t fm = ((UINT64_C(1) << en) - 1) & ~((UINT64_C(1) << st) - 1);
    uint64_t fd = D & fm, fp = P & fm;
    if (fd == 0 || (fp & (fp - 1)) != 0)
      return 1;
    unsigned n = (unsigned)__builtin_popcountll(fd);
    if (n > 15)
      return 1;
    R |= fm;
    nd[nr] = n;
    nf[nr] = fp ? en - 1 - (unsigned)__builtin_ctzll(fp) : 0;
    neg[nr] = (uint64_t)(s[st] == '-') << 63;
    dst[nr] = slot[k];
    nr++;
  }
  /* every byte of a field read is a digit, its point or a sign first */
  if ((R & ~(D | P | (S & starts))) != 0)
    return 1;
  __m512i digs = _mm512_maskz_compress_epi8(D & R, x0);
  const __m512i iota
      = _mm512_set4_epi32(0x0f0e0d0c, 0x0b0a0908, 0x07060504, 0x03020100);
  const uint64_t b1 = UINT64_C(0x0101010101010101);
  unsigned c = 0; /* the first digit of the next field in digs */
  for (unsigned g = 0; g < nr; g += 4) {
    /* the four fields' values in scalars, not arrays: a vector load of
     * four scalar stores waits for them (no store forwarding) */
    uint64_t o0, o1, o2, o3, s0, s1, s2, s3, lanes = 0;
    double d0, d1, d2, d3;
    unsigned q4 = nr - g < 4 ? nr - g : 4;
#define GNI_FIELD512(q, o, d, sgn)                                             \
  do {                                                                         \
    if ((q) < q4) {                                                            \
      unsigned n = nd[g + (q)];                                                \
      /* byte j >= 16 - n of lane q is digit c + j - (16 - n) */               \
      o = (uint64_t)(uint8_t)(c + n - 16) * b1;                                \
      lanes |= ((UINT64_C(0xffff) << (16 - n)) & 0xffff) << (16 * (q));        \
      d = p10d[nf[g + (q)]];                                                   \
      sgn = neg[g + (q)];                                                      \
      c += n;                                                                  \
    } else {                                                                   \
      o = 0;                                                                   \
      d = 1;                                                                   \
      sgn = 0;                                                                 \
    }                                                                          \
  } while (0)
    GNI_FIELD512(0, o0, d0, s0);
    GNI_FIELD512(1, o1, d1, s1);
    GNI_FIELD512(2, o2, d2, s2);
    GNI_FIELD512(3, o3, d3, s3);
#undef GNI_FIELD512
    __m512i idx = _mm512_add_epi8(
        iota, _mm512_set_epi64((long long)o3, (long long)o3, (long long)o2,
                               (long long)o2, (long long)o1, (long long)o1,
                               (long long)o0, (long long)o0));
    __m512i dv = _mm512_maskz_permutexvar_epi8(lanes, idx, digs);
    __m512i q2 = _mm512_maddubs_epi16(dv, _mm512_set1_epi16(0x010a));
    __m512i q4v = _mm512_madd_epi16(q2, _mm512_set1_epi32(0x00010064));
    __m512i q8 = _mm512_madd_epi16(_mm512_packus_epi32(q4v, q4v),
                                   _mm512_set1_epi32(0x00012710));
    /* per lane: digits 0..7 times 10^8 plus digits 8..15, in 64 bits */
    __m512i V
        = _mm512_add_epi64(_mm512_mul_epu32(q8, _mm512_set1_epi64(100000000)),
                           _mm512_srli_epi64(q8, 32));
    /* the four lanes' low halves, converted, divided, signed */
    __m256i m4 = _mm512_castsi512_si256(
        _mm512_permutexvar_epi64(_mm512_set_epi64(6, 4, 2, 0, 6, 4, 2, 0), V));
    __m256d y
        = _mm256_div_pd(_mm256_cvtepi64_pd(m4), _mm256_set_pd(d3, d2, d1, d0));
    y = _mm256_or_pd(
        y, _mm256_castsi256_pd(_mm256_set_epi64x(
               (long long)s3, (long long)s2, (long long)s1, (long long)s0)));
    __m128d lo = _mm256_castpd256_pd128(y), hi = _mm256_extractf128_pd(y, 1);
    _mm_store_sd(&vals[dst[g]], lo);
    if (q4 > 1)
      _mm_storeh_pd(&vals[dst[g + 1]], lo);
    if (q4 > 2)
      _mm_store_sd(&vals[dst[g + 2]], hi);
    if (q4 > 3)
      _mm_storeh_pd(&vals[dst[g + 3]], hi);
  }
  *lenp = L;
  return 0;
}

/* The row reader of level 3 (gni_text_simd): fast_row512's row, its
 * fields found and checked by the bits of the row's masks alone, no loop
 * over the fields: the fields read are picked from the field starts and
 * ends by their columns (pdep), the points of the fields read removed
 * (vpcompressb; pext moves the masks alike), then each field's last 8
 * digits -- and, when some field has more significant ones, the 8 before
 * them -- gathered right-aligned into a 64-bit lane of its own (vpermb,
 * the indices from the compressed positions of the field ends), read as
 * 8-digit numbers (pmaddubsw, pmaddwd, pmuludq), m = hi 10^8 + lo exactly
 * (m < 10^15 < 2^53: at most 15 significant digits, leading zeros any),
 * and m / 10^nf for all eight lanes by one correctly rounded division of
 * exact doubles (nf <= 15, the digits after the point, 10^nf from a
 * table by vpermt2pd): the same bits as fast_row512's and strtod's.  The
 * signs set by their bits, the values stored one by one.  Up to 16 columns
 * of which up to 8 read; a field read is [+-]digits[.digits] ("5." and
 * ".5" too).  0 when the row is read (as fast_row512), 1 when it is not
 * (vals untouched), 2 when it has more columns than this reader takes
 * (fast_row512's then). */
GNI_AVX512_TARGET static int
fast_row512m(const char *s, size_t avail, size_t ncol, const int *slot,
             double *vals, size_t *lenp)
{
  if (avail < 64)
    return 1;
  __m512i x = _mm512_loadu_si512((const void *)s);
  uint64_t nl = _mm512_cmpeq_epi8_mask(x, _mm512_set1_epi8('\n'));
  if (!nl)
    return 1; /* a longer row */
  if (ncol == 0 || ncol > 16)
    return 2;
  unsigned L = (unsigned)__builtin_ctzll(nl);
  if (L > 0 && s[L - 1] == '\r')
    return 1;
  /* the columns read: bit k for slot[k] >= 0 */
  __mmask16 cm = (__mmask16)((1u << ncol) - 1);
  __m512i sl = _mm512_maskz_loadu_epi32(cm, slot);
  uint64_t map = _mm512_mask_cmpge_epi32_mask(cm, sl, _mm512_setzero_si512());
  unsigned nr = (unsigned)__builtin_popcountll(map);
  if (nr == 0 || nr > 8)
    return 2;
  uint64_t valid = (UINT64_C(1) << L) - 1; /* L <= 63 */
  row_masks rm = row_masks512(x, valid);
  uint64_t D = rm.D, P = rm.P, S = rm.S, FS = rm.FS, FE = rm.FE;
  __m512i x0 = _mm512_sub_epi8(x, _mm512_set1_epi8('0')); /* the digits */
  uint64_t Z = _mm512_cmpeq_epi8_mask(x0, _mm512_setzero_si512());
  if ((size_t)__builtin_popcountll(FS) != ncol)
    return 1; /* a field fewer or more: gni_text_row's errors */
  uint64_t FSm = _pdep_u64(map, FS), FEm = _pdep_u64(map, FE);
  uint64_t MB = (FEm << 1) - FSm; /* the bytes of the fields read */
  uint64_t Pm = P & MB, M = MB & ~Pm;
  /* every byte a digit, a point or a sign first; at most one point a
   * field (the carry from after a point through the field's digits stops
   * at its end, or at a second point); a digit in each field (its last
   * byte, or the one before a point that ends it) */
  uint64_t C = M + (Pm << 1);
  uint64_t LE = (FEm & ~Pm) | ((FEm & Pm) >> 1);
  if ((MB & ~(D | Pm | (S & FSm))) != 0 || (C & Pm) != 0
      || (unsigned)__builtin_popcountll(LE & D) != nr)
    return 1;
  uint64_t AP = M & ~C; /* the digits after a point */
  /* the same in the row without the points read (K's bytes) */
  uint64_t K = ~Pm;
  uint64_t Dc = _pext_u64(D & MB, K), APc = _pext_u64(AP, K);
  uint64_t NZc = _pext_u64(D & ~Z & MB, K);
  uint64_t LEc = Dc & ~(Dc >> 1), FDc = Dc & ~(Dc << 1);
  /* where nf starts: the first digit after the point, or the byte after
   * the field (nf 0) */
  uint64_t STc = (APc & ~(APc << 1)) | ((LEc & ~APc) << 1);
  /* the 8 and 15 bytes to a field's last digit: any significant digit
   * beyond 8 needs the second lane, beyond 15 another reader */
  uint64_t W = LEc | (LEc >> 1);
  W |= W >> 2;
  W |= W >> 4;
  uint64_t W15 = W | (W >> 7);
  if ((NZc & ~W15) != 0)
    return 1;
  int hi = (NZc & ~W) != 0;
  __m512i xc = _mm512_maskz_compress_epi8(K, x0);
  const __m512i iota = _mm512_set_epi64(0x3f3e3d3c3b3a3938, 0x3736353433323130,
                                        0x2f2e2d2c2b2a2928, 0x2726252423222120,
                                        0x1f1e1d1c1b1a1918, 0x1716151413121110,
                                        0x0f0e0d0c0b0a0908, 0x0706050403020100);
  __m512i posE = _mm512_maskz_compress_epi8(LEc, iota);
  __m512i posS = _mm512_maskz_compress_epi8(FDc, iota);
  __m512i posT = _mm512_maskz_compress_epi8(STc, iota);
  /* nf = posE + 1 - posT, at most 15 */
  __m128i nf16 = _mm_sub_epi8(
      _mm_add_epi8(_mm512_castsi512_si128(posE), _mm_set1_epi8(1)),
      _mm512_castsi512_si128(posT));
  __mmask8 lanes8 = (__mmask8)((1u << nr) - 1);
  if ((_mm_cmpgt_epu8_mask(nf16, _mm_set1_epi8(15)) & lanes8) != 0)
    return 1;
  /* byte p of lane j: the digit at posE[j] - 7 + p (- 8 for hi), when
   * at or after the field's first digit */
  const __m512i bidx = _mm512_set_epi64(0x0707070707070707, 0x0606060606060606,
                                        0x0505050505050505, 0x0404040404040404,
                                        0x0303030303030303, 0x0202020202020202,
                                        0x0101010101010101, 0x0000000000000000);
  const __m512i back = _mm512_set1_epi64((long long)0x00fffefdfcfbfaf9);
  __m512i E8 = _mm512_permutexvar_epi8(bidx, posE);
  __m512i S8 = _mm512_permutexvar_epi8(bidx, posS);
  uint64_t lanes = nr == 8 ? ~UINT64_C(0) : (UINT64_C(1) << (8 * nr)) - 1;
  const __m512i w2 = _mm512_set1_epi16(0x010a),
                w4 = _mm512_set1_epi32(0x00010064),
                w8 = _mm512_set1_epi64(10000);
  __m512i src = _mm512_add_epi8(E8, back);
  __m512i dv = _mm512_maskz_permutexvar_epi8(
      _mm512_cmpge_epi8_mask(src, S8) & lanes, src, xc);
  __m512i q4 = _mm512_madd_epi16(_mm512_maddubs_epi16(dv, w2), w4);
  __m512i V
      = _mm512_add_epi64(_mm512_mul_epu32(q4, w8), _mm512_srli_epi64(q4, 32));
  __m512d m = _mm512_cvtepi64_pd(V);
  if (hi) {
    src = _mm512_sub_epi8(src, _mm512_set1_epi8(8));
    dv = _mm512_maskz_permutexvar_epi8(_mm512_cmpge_epi8_mask(src, S8) & lanes,
                                       src, xc);
    q4 = _mm512_madd_epi16(_mm512_maddubs_epi16(dv, w2), w4);
    V = _mm512_add_epi64(_mm512_mul_epu32(q4, w8), _mm512_srli_epi64(q4, 32));
    /* hi 10^8 + lo: exact (below 10^15) */
    m = _mm512_fmadd_pd(_mm512_cvtepi64_pd(V), _mm512_set1_pd(1e8), m);
  }
  const __m512d p10a = _mm512_set_pd(1e7, 1e6, 1e5, 1e4, 1e3, 1e2, 1e1, 1e0),
                p10b
                = _mm512_set_pd(1e15, 1e14, 1e13, 1e12, 1e11, 1e10, 1e9, 1e8);
  __m512d y = _mm512_div_pd(
      m, _mm512_permutex2var_pd(p10a, _mm512_cvtepu8_epi64(nf16), p10b));
  /* the signs: the fields' first bytes */
  __m128i c0 = _mm512_castsi512_si128(_mm512_maskz_compress_epi8(FSm, x));
  __mmask8 neg = _mm_cmpeq_epi8_mask(c0, _mm_set1_epi8('-')) & lanes8;
  y = _mm512_mask_xor_pd(y, neg, y, _mm512_set1_pd(-0.0));
  /* the values by scalar stores (the caller's loads of them would wait
   * for a masked vector store: no store forwarding from it), to the
   * slots of the columns read in order */
  __m128d y01 = _mm512_castpd512_pd128(y), y23 = _mm512_extractf64x2_pd(y, 1),
          y45 = _mm512_extractf64x2_pd(y, 2),
          y67 = _mm512_extractf64x2_pd(y, 3);
  uint64_t mm = map;
#define GNI_STORE512M(j, st, q)                                                \
  if ((j) < nr) {                                                              \
    st(&vals[slot[__builtin_ctzll(mm)]], q);                                   \
    mm &= mm - 1;                                                              \
  }
  GNI_STORE512M(0, _mm_store_sd, y01)
  GNI_STORE512M(1, _mm_storeh_pd, y01)
  GNI_STORE512M(2, _mm_store_sd, y23)
  GNI_STORE512M(3, _mm_storeh_pd, y23)
  GNI_STORE512M(4, _mm_store_sd, y45)
  GNI_STORE512M(5, _mm_storeh_pd, y45)
  GNI_STORE512M(6, _mm_store_sd, y67)
  GNI_STORE512M(7, _mm_storeh_pd, y67)
#undef GNI_STORE512M
  *lenp = L;
  return 0;
}

static int simd_level; /* 3: fast_row512m, 2: fast_row512 (set once,
                        * gni_text_simd_init) */
__attribute__((constructor)) static void
gni_text_simd_init(void)
{
  __builtin_cpu_init();
  simd_level = __builtin_cpu_supports("avx512f")
                       && __builtin_cpu_supports("avx512bw")
                       && __builtin_cpu_supports("avx512dq")
                       && __builtin_cpu_supports("avx512vl")
                       && __builtin_cpu_supports("avx512vbmi")
                       && __builtin_cpu_supports("avx512vbmi2")
                       && __builtin_cpu_supports("popcnt")
                       && __builtin_cpu_supports("bmi")
                       && __builtin_cpu_supports("bmi2")
                   ? 3
                   : 1;
}
#endif

int
gni_text_simd(int level)
{
#if GNI_TEXT_AVX512
  static int top = -1;
  if (top < 0)
    top = simd_level;
  if (level >= 0)
    simd_level = level < top ? level : top;
  return simd_level;
#else
  (void)level;
  return GNI_TEXT_FAST_ROW;
#endif
}

int
gni_text_fast_row(gni_text *t, size_t ncol, const int *slot, double *vals,
                  char **line)
{
#if GNI_TEXT_FAST_ROW
  /* a whole line in the buffer, no NUL byte before its end, nothing
   * pushed back */
  if (t->pushed || t->lastnl == SIZE_MAX || t->lastnl < t->start
      || (t->nul != SIZE_MAX && t->nul <= t->lastnl))
    return 1;
  char *s = t->buf + t->start, *p;
#if GNI_TEXT_AVX512
  size_t len512;
  if (simd_level >= 2) {
    size_t avail = t->end + GNI_TEXT_PAD - t->start;
    int r = simd_level == 3 ? fast_row512m(s, avail, ncol, slot, vals, &len512)
                            : 2;
    if (r == 2)
      r = fast_row512(s, avail, ncol, slot, vals, &len512);
    if (r == 0) {
      p = s + len512;
      goto done;
    }
  }
#endif
  p = gni_text_skip_blanks(s);
  /* the fields end at a blank or the line's '\n' (which lies at or before
   * lastnl: the 16-byte loads stay within the buffer and its zeros) */
  for (size_t k = 0; k < ncol; k++)
    if (row_field(&p, slot[k] >= 0 ? &vals[slot[k]] : NULL) != 0)
      goto miss;
  /* a '\r' before the '\n' is no field for gni_text_line, which drops it
   * (a CRLF row one field short, "1 2 \r" of 3 columns whose last is not
   * read, took the '\r' for that field) */
  if (*p != '\n' || (p > s && p[-1] == '\r'))
    goto miss;
#if GNI_TEXT_AVX512
done:
#endif
  t->lineno++;
  t->last = s;
  t->last_len = (size_t)(p - s);
  t->last_raw = 1;
  t->start = (size_t)(p - t->buf) + 1;
  *line = s;
  return 0;
miss:
  return 1;
#else
  (void)t;
  (void)ncol;
  (void)slot;
  (void)vals;
  (void)line;
  return 1;
#endif
}

int
gni_text_long(char **pp, long *v)
{
  char *p = *pp;
  int neg = 0;
  if (*p == '-') {
    neg = 1;
    p++;
  } else if (*p == '+') {
    p++;
  }
  char *digits = p;
  uint64_t u = 0;
  /* a decimal integer: exact over the whole range of long (ids of a
   * LAMMPS -DLAMMPS_BIGBIG build reach 2^63 - 1) */
  const uint64_t lim
      = neg ? (uint64_t)LONG_MAX + 1 : (uint64_t)LONG_MAX; /* |LONG_MIN| */
  int over = 0;
  while ((unsigned)(*p - '0') < 10) {
    unsigned d = (unsigned)(*p - '0');
    if (u > (lim - d) / 10)
      over = 1;
    else
      u = u * 10 + d;
    p++;
  }
  if (p > digits && is_end(*p)) {
    if (over)
      return GNI_TEXT_NOTNUM;
    *v = neg ? (u ? -(long)(u - 1) - 1 : 0) : (long)u;
    *pp = p;
    return 0;
  }
  /* "17.0", "1.7e1" (LIGGGHTS prints ids as doubles): the nearest double
   * is an integer below 2^53 (2^53 itself may be 2^53 + 1 rounded) */
  char *q = *pp;
  double d;
  int rc = gni_text_double(&q, &d);
  if (rc)
    return rc == GNI_TEXT_NONFINITE ? GNI_TEXT_NOTNUM : rc;
  if (d != nearbyint(d) || !(fabs(d) < 9007199254740992.0))
    return GNI_TEXT_NOTNUM;
  *v = (long)d;
  *pp = q;
  return 0;
}

size_t
gni_text_count_fields(const char *p)
{
  size_t n = 0;
  for (;;) {
    while (*p == ' ' || *p == '\t')
      p++;
    if (!*p)
      return n;
    n++;
    while (*p && *p != ' ' && *p != '\t')
      p++;
  }
}
