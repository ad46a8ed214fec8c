/* io_text.h -- private: the text machinery of the dump readers.
 *
 * gni_text: a buffered line source over zlib's gzFile, so plain and gzip'ed
 * files (and stdin, "-") read the same way; lines are handed out
 * NUL-terminated in place (no copy), with their 1-based line number.
 *
 * gni_text_double: an exact, fast decimal-to-double field parser (the hot
 * path of every text reader).  It returns the correctly rounded double
 * (the same bits as strtod in round-to-nearest) for every input:
 *   - m * 10^q with m <= 2^53, |q| <= 22: one IEEE multiply or divide of two
 *     exact doubles (Clinger's fast path), hence correctly rounded;
 *   - m < 2^64, 0 <= q <= 19: the exact 128-bit integer m*10^q converted
 *     once (round to nearest even);
 *   - m < 2^64, -21 <= q < 0: N = m*2^s (top bit 127), Q = N / 10^-q with a
 *     sticky bit for a non-zero remainder; Q >= 2^54 so the sticky bit lies
 *     below the rounding bit and one conversion rounds correctly; the
 *     scaling by 2^-s is exact (on x86-64 for -19 <= q < 0 with s chosen so
 *     that Q lies in [2^63, 2^64): one 128/64 divq, text.c
 *     div_pow10_exact; before it, for all but about one in 500, the
 *     product of m and a 64-bit 2^(63 + t) / 10^-q rounded down brackets
 *     the exact value within one unit of its top word, and when both ends
 *     round to the same double, that is the result: text.c div_pow10);
 *   - anything else (more than 19 significant digits, larger exponents,
 *     or a platform whose double arithmetic is not rounded once to double,
 *     FLT_EVAL_METHOD != 0, nan/inf spellings): strtod.
 * Accepted: C's decimal floating constants with an optional sign ('+'
 * too), without suffix ("1", "-0", "+.5", "5.", "1E+05", any number of
 * digits and exponent); values beyond DBL_MAX are non-finite (below), values
 * below the subnormal range round to +-0 as strtod rounds them ("1e-400"
 * -> 0).  Refused as not a number: hexadecimal constants ("0x1p3", which
 * strtod would take: no dump writer prints them) and anything else.
 * tests/test-io-parse.c checks it bit-for-bit against strtod.
 * The strtod fallback follows LC_NUMERIC: a program that links libgranum
 * and sets a locale with a decimal comma would see the long forms refused
 * while the short ones are read (the granum tools never call setlocale).
 * Cost (bench-parse, second table): about 0.3-0.4x strtod's for %.17g
 * fields of magnitude 1e-3..1e20; for 17-digit fields below about 1e-5
 * (exponent under -21: overlaps, torques) the scan is wasted and the field
 * costs 1.2-1.5x strtod's.  An Eisel-Lemire path would close that gap.
 */
#ifndef GN_IO_TEXT_IMPL_H
#define GN_IO_TEXT_IMPL_H

#include <float.h>
#include <stddef.h>
#include <string.h>

#include <granum/gn_error.h>

typedef struct gni_text gni_text;

/* Open path ("-" = stdin).  GN_EIO with the reason in e when it cannot. */
int gni_text_open(gni_text **t, const char *path, gn_errctx *e);
void gni_text_close(gni_text **t);
/* The next line (without '\n' and a trailing '\r'), NUL-terminated, valid
 * until the next call; *len its length.  GN_OK, GN_EOF or GN_EIO/GN_ENOMEM
 * (with e filled). */
int gni_text_line(gni_text *t, char **line, size_t *len, gn_errctx *e);
/* Look at the first `want` bytes not yet read without reading them (the
 * format sniffer of io.c; works on pipes, the bytes stay buffered for
 * gni_text_line): *data, *len (< want only at the end of the input; not
 * NUL-terminated).  GN_OK or GN_EIO / GN_ENOMEM with e filled. */
int gni_text_peek(gni_text *t, size_t want, const char **data, size_t *len,
                  gn_errctx *e);
/* How far into a regular file the reading is: the bytes of the file read
 * so far (compressed, for a gzip'ed one; buffered ahead included) and its
 * size; -1 for a pipe or stdin. */
int gni_text_bytes(gni_text *t, double *done, double *total);
/* 1 when the input is gzip'ed (after a peek or a line). */
int gni_text_compressed(gni_text *t);
/* The rows to reserve for a section announcing n rows of ncol fields read
 * from the npiece inputs piece[]: n when those are plain regular files
 * that could hold them (a row of ncol fields takes at least 2 ncol bytes,
 * so the files' sizes bound the rows a count can make room for: a damaged
 * count costs no memory the files cannot fill), else fallback (at most n).
 * Reserving them all saves the arrays' growth copies and their fresh pages
 * (a tenth of the reading of 10^6 contacts). */
size_t gni_text_reserve_rows(gni_text *const *piece, size_t npiece, size_t n,
                             size_t ncol, size_t fallback);
/* Push the last line back: the next gni_text_line returns it again. */
void gni_text_unget(gni_text *t);
/* The 1-based number of the last line returned, and the file name. */
long gni_text_lineno(const gni_text *t);
const char *gni_text_path(const gni_text *t);

/* Field parsers.  *p points at the first character of a field (no leading
 * blanks); on success *p is advanced past the field, which must end at a
 * blank (' ', '\t') or the end of the string.  Return 0 on success,
 * GNI_TEXT_NOTNUM when the field is not a number, GNI_TEXT_NONFINITE when it
 * is nan or inf (any spelling strtod takes; *v is then set). */
enum {
  GNI_TEXT_NOTNUM = 1,
  GNI_TEXT_NONFINITE = 2,
  GNI_TEXT_FEW = 3, /* gni_text_row: fewer fields than columns */
  GNI_TEXT_MANY = 4 /* gni_text_row: more fields than columns */
};
int gni_text_double(char **p, double *v);
/* The same for a field of a line from gni_text_line, the same result bit
 * for bit: it reads the field 16 bytes and the digits 8 bytes at a time,
 * up to 15 bytes beyond the line's NUL, which gni_text's buffer keeps
 * readable (zeros after the data; any other string needs gni_text_double).
 * A short field ([+-]digits[.digits] in at most 15 bytes, at most 8 digits
 * either side of the point, no exponent: LAMMPS's %g and fixed-point
 * forms) is classified by one 16-byte load and read as m / 10^k with m <
 * 10^15 (Clinger's case above, text.c short_double); other mantissas of up
 * to 19 digits, leading zeros included, by the 8-byte scan; longer ones
 * by gni_text_double's. */
int gni_text_double_row(char **p, double *v);
/* The ncol fields of a line from gni_text_line (leading blanks skipped),
 * those with slot[k] >= 0 by gni_text_double_row into vals[slot[k]], the
 * others skipped: one call a row, the field parser inlined in its loop.
 * 0, or on failure the field's code (GNI_TEXT_NOTNUM, GNI_TEXT_NONFINITE)
 * with *col its column and *p its first character, GNI_TEXT_FEW (*col the
 * fields found) or GNI_TEXT_MANY (*p at the first field beyond ncol). */
int gni_text_row(char **p, size_t ncol, const int *slot, double *vals,
                 size_t *col);
/* gni_text_line and gni_text_row in one, for the rows of a dump: the next
 * line parsed straight from t's buffer, without its line search, its NUL
 * and the calls between -- when every field is a short one
 * (gni_text_double_row's: %g and fixed-point forms) and the line ends in
 * '\n' within the buffer, with no NUL before.  0: the row read into vals
 * (the same bits as gni_text_row's), its line counted (gni_text_lineno)
 * and *line its first byte; the line ends at its '\n', not a NUL (call
 * gni_text_line_end to make it a string; gni_text_unget and gni_text_line
 * give it back NUL-terminated).  1: not read, nothing consumed (vals may
 * be written): read it with gni_text_line and gni_text_row, which give its
 * values or its error as they always did.  Built where GNI_TEXT_FAST_ROW
 * is 1 (little-endian, SSE2, double evaluation); elsewhere it always
 * returns 1. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__       \
    && defined(__SSE2__)                                                       \
    && (!defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD == 0)
#define GNI_TEXT_FAST_ROW 1
#else
#define GNI_TEXT_FAST_ROW 0
#endif
int gni_text_fast_row(gni_text *t, size_t ncol, const int *slot, double *vals,
                      char **line);
/* The row reader gni_text_fast_row uses: 3 and 2 the AVX-512 ones (a row
 * of up to 64 bytes from one load; 3: up to 16 columns, 8 of them read,
 * found and checked by the row's bit masks alone and converted eight per
 * register, 2 for the other rows; 2: its fields converted four per
 * register; where the processor has AVX-512 F, BW, DQ, VL, VBMI and VBMI2,
 * asked once at load time), 1 the SSE2 one (field by field), 0 none (a
 * build without GNI_TEXT_FAST_ROW).  level >= 0 asks for that one or the best
 * below it that the processor has (the tests compare them); returns the
 * one in use.  Not thread-safe: for tests, before any reading. */
int gni_text_simd(int level);
/* NUL-terminate a line of gni_text_fast_row at its '\n' (a line of
 * gni_text_line: no change). */
static inline void
gni_text_line_end(char *line)
{
  while (*line && *line != '\n')
    line++;
  *line = '\0';
}
/* A long integer field: decimal digits with an optional sign, exact over
 * the whole range of long (beyond it: GNI_TEXT_NOTNUM); a field such as
 * "17.0" or "1.7e1" whose nearest double is an integer below 2^53 in
 * magnitude is accepted too (LIGGGHTS prints ids as doubles). */
int gni_text_long(char **p, long *v);
/* Skip blanks / skip one field; return the new position. */
static inline char *
gni_text_skip_blanks(char *p)
{
  while (*p == ' ' || *p == '\t')
    p++;
  return p;
}
static inline char *
gni_text_skip_field(char *p)
{
  while (*p && *p != ' ' && *p != '\t')
    p++;
  return p;
}
/* The number of blank-separated fields of a line. */
size_t gni_text_count_fields(const char *p);
/* 1 when p begins with the word w, followed by a blank or the end (the
 * "ITEM: NAME" test of the native and LAMMPS readers). */
static inline int
gni_text_word_is(const char *p, const char *w)
{
  size_t n = strlen(w);
  return strncmp(p, w, n) == 0 && (p[n] == '\0' || p[n] == ' ' || p[n] == '\t');
}
/* The next line that has a field: blank lines are skipped, and so are
 * lines whose first non-blank character is `comment` (0: no comments).
 * Returns as gni_text_line; gni_text_lineno then names the last line read,
 * skipped ones included (also after GN_EOF).  Inline: the row loop of the
 * native reader calls it once per row. */
static inline int
gni_text_next_content(gni_text *t, char **line, int comment, gn_errctx *e)
{
  size_t len;
  for (;;) {
    int rc = gni_text_line(t, line, &len, e);
    if (rc != GN_OK)
      return rc;
    const char *p = gni_text_skip_blanks(*line);
    if (*p != '\0' && *p != comment)
      return GN_OK;
  }
}

#endif /* GN_IO_TEXT_IMPL_H */
