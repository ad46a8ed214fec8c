/* test-table.c -- the table writer and reader (lib/core/table.c).
 * References: bit equality with the written doubles (round trip), the
 * line numbers of hand-made inputs, and the file system (no half table);
 * the printed form of each double against glibc's: the shortest of
 * snprintf %.15g, %.16g, %.17g that strtod reads back (the writer's own
 * integer formatter must give the same bytes). */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <granum/gn_table.h>
#include "tap.h"
#include "testutil.h"

static uint64_t rng = 88172645463325252u;

/* a random finite double over the whole exponent range */
static double
random_double(void)
{
  for (;;) {
    uint64_t u = tu_xorshift64(&rng);
    double d;
    memcpy(&d, &u, sizeof d);
    if (isfinite(d))
      return d;
  }
}

/* The reference form: the shortest of %.15g, %.16g, %.17g reading back. */
static void
ref_shortest(char *buf, size_t len, double v)
{
  for (int d = 15; d <= 17; d++) {
    snprintf(buf, len, "%.*g", d, v);
    if (d == 17 || strtod(buf, NULL) == v)
      return;
  }
}

/* Doubles of every kind the formatter meets: random bits, uniform mantissas
 * at decimal exponents -20..19, short decimals, dyadic values and
 * half-integers (exact ties at 15 and 16 digits), neighbours of powers of
 * ten. */
static double
format_case(long i)
{
  uint64_t u = tu_xorshift64(&rng);
  double v;
  switch (i % 6) {
  case 0:
    v = random_double();
    break;
  case 1:
    v = (double)(u >> 11) / 9007199254740992.0
        * pow(10, (int)(tu_xorshift64(&rng) % 40) - 20);
    break;
  case 2:
    v = (double)(u % 100000) * pow(10, (int)(tu_xorshift64(&rng) % 30) - 15);
    break;
  case 3:
    v = ldexp((double)(u % 1000000), -(int)(tu_xorshift64(&rng) % 40));
    break;
  case 4:
    v = (double)(u % 10000000000000000u) + 0.5;
    break;
  default:
    v = nextafter(pow(10, (int)(u % 30) - 12),
                  (tu_xorshift64(&rng) & 1) ? 0 : 1e300);
    break;
  }
  return (tu_xorshift64(&rng) & 1) ? -v : v;
}

int
main(void)
{
  char dir[256];
  tu_scratch(dir, sizeof dir, "granum-test-table");
  char path[512], in[512];
  snprintf(path, sizeof path, "%s/t.tsv", dir);
  snprintf(in, sizeof in, "%s/in.tsv", dir);
  gn_errctx e;
  gn_errctx_clear(&e);

  /* 1. round trip of 3000 random doubles and the special values */
  enum { ROWS = 1000, COLS = 3 };
  static double vals[ROWS][COLS];
  for (int i = 0; i < ROWS; i++)
    for (int k = 0; k < COLS; k++)
      vals[i][k] = random_double();
  vals[0][0] = 0.005;
  vals[0][1] = -0.0;
  vals[0][2] = 4.9406564584124654e-324;
  vals[1][0] = NAN;
  vals[1][1] = INFINITY;
  vals[1][2] = -INFINITY;
  gn_table_writer *w;
  tap_ok(gn_table_writer_open(&w, path, GN_TABLE_FORMAT_TSV, &e) == GN_OK,
         "writer opens %s", path);
  gn_table_comment(w, "test %d", 1);
  const char *names[COLS] = { "a", "b", "c" };
  gn_table_columns(w, COLS, names);
  for (int i = 0; i < ROWS; i++)
    gn_table_row(w, COLS, vals[i]);
  tap_ok(access(path, F_OK) != 0, "nothing under the final name before close");
  tap_ok(gn_table_writer_close(&w, 1, &e) == GN_OK && w == NULL,
         "committed close succeeds");
  tap_ok(access(path, F_OK) == 0, "the table is in place after the close");

  gn_table_reader *r;
  tap_ok(gn_table_reader_open(&r, path, NULL, &e) == GN_OK, "reader opens");
  tap_ok(gn_table_reader_ncols(r) == COLS && gn_table_reader_has_names(r),
         "three named columns");
  tap_ok(gn_table_reader_find(r, "b") == 1
             && gn_table_reader_find(r, "z") == -1,
         "columns found by name");
  tap_ok(gn_table_reader_names_line(r) == 2,
         "the column names are on line 2 (after one # line)");
  tap_ok(strstr(gn_table_reader_comments(r), "# test 1") != NULL,
         "provenance comments kept");
  int same = 1, nrows = 0;
  double row[COLS], row0[COLS] = { 0 };
  int rc;
  while ((rc = gn_table_reader_next(r, row, &e)) == GN_OK) {
    for (int k = 0; k < COLS; k++) {
      double x = vals[nrows][k];
      if (isnan(x) ? !isnan(row[k]) : (memcmp(&x, &row[k], sizeof x) != 0))
        same = 0;
    }
    nrows++;
  }
  tap_ok(rc == GN_EOF && nrows == ROWS, "all %d rows read back", ROWS);
  tap_ok(same,
         "every double reads back bit for bit (incl. -0, subnormal, inf, nan)");
  gn_table_reader_close(&r);

  /* 1b. a comment with newlines (a file name's, in the command line; and
   * one longer than the writer's line buffer): every line of it a '#'
   * line, so that the names stay the header */
  {
    char longname[3000], cpath[512];
    snprintf(cpath, sizeof cpath, "%s/c.tsv", dir);
    memset(longname, 'n', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    tap_ok(gn_table_writer_open(&w, cpath, GN_TABLE_FORMAT_TSV, &e) == GN_OK,
           "writer opens %s", cpath);
    gn_table_comment(w, "command: granum state 'x\ny.dump' '\n'");
    gn_table_comment(w, "long %s\n%s", longname, longname);
    gn_table_columns(w, COLS, names);
    gn_table_row(w, COLS, vals[0]);
    tap_ok(gn_table_writer_close(&w, 1, &e) == GN_OK, "committed");
    tap_ok(gn_table_reader_open(&r, cpath, NULL, &e) == GN_OK
               && gn_table_reader_names_line(r) == 6
               && gn_table_reader_find(r, "b") == 1,
           "a comment's newlines: the names on line 6, after 5 # lines");
    const char *cm = r ? gn_table_reader_comments(r) : "";
    tap_ok(strstr(cm, "# command: granum state 'x\n# y.dump' '\n# '\n")
               && strstr(cm, "# long n") && strstr(cm, "nn\n# nnn")
               && strlen(cm) > 2 * sizeof longname,
           "the comment's lines kept whole, each after '# '");
    tap_ok(r && gn_table_reader_next(r, row0, &e) == GN_OK && row0[0] == 0.005,
           "its row read back (%g)", row0[0]);
    gn_table_reader_close(&r);
    unlink(cpath);
  }

  /* 2. the shortest round-trip form is printed */
  FILE *fp = fopen(path, "r");
  char line[4096];
  int found = 0;
  while (fgets(line, sizeof line, fp))
    if (strncmp(line, "0.005\t-0\t", 9) == 0)
      found = 1;
  fclose(fp);
  tap_ok(found, "0.005 printed as 0.005, not 0.0050000000000000001");

  /* 3. an uncommitted close leaves no file */
  char path2[600];
  snprintf(path2, sizeof path2, "%s/u.tsv", dir);
  gn_table_writer_open(&w, path2, GN_TABLE_FORMAT_CSV, &e);
  gn_table_columns(w, COLS, names);
  gn_table_writer_close(&w, 0, &e);
  tap_ok(access(path2, F_OK) != 0, "an uncommitted close leaves no file");

  /* 4. precision and CSV */
  gn_table_writer_open(&w, path2, GN_TABLE_FORMAT_CSV, &e);
  gn_table_writer_set_precision(w, 3);
  double third[2] = { 1.0 / 3.0, 2.0 / 3.0 };
  gn_table_row(w, 2, third);
  gn_table_writer_close(&w, 1, &e);
  fp = fopen(path2, "r");
  if (!fgets(line, sizeof line, fp))
    line[0] = '\0';
  fclose(fp);
  tap_ok(strcmp(line, "0.333,0.667\n") == 0, "--precision 3 in CSV: '%.20s'",
         line);

  /* 5. reader errors name the line */
  tu_put(in, "# c\nx y\n1 2\n\n3 oops\n");
  gn_table_reader_open(&r, in, "in.tsv", &e);
  gn_table_reader_next(r, row, &e);
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_EFORMAT && e.line == 5 && strcmp(e.file, "in.tsv") == 0,
         "non-numeric field: GN_EFORMAT at in.tsv:5 (got line %ld)", e.line);
  tap_ok(strstr(e.msg, "'oops'") && strstr(e.msg, "(y)"),
         "the message names the field and its column: %s", e.msg);
  gn_table_reader_close(&r);

  tu_put(in, "x y\n1 2 3\n");
  gn_table_reader_open(&r, in, NULL, &e);
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_EFORMAT && e.line == 2, "too many fields: error at line 2");
  gn_table_reader_close(&r);

  tu_put(in, "x y\n1\n");
  gn_table_reader_open(&r, in, NULL, &e);
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_EFORMAT && e.line == 2, "too few fields: error at line 2");
  gn_table_reader_close(&r);

  tu_put(in, "x,y\n1,nan\n");
  gn_table_reader_open(&r, in, NULL, &e);
  gn_table_reader_allow_nonfinite(r, 0);
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_EFORMAT && strstr(e.msg, "NaN"), "nan rejected when asked");
  gn_table_reader_close(&r);

  tu_put(in, "1e999 2\n");
  gn_table_reader_open(&r, in, NULL, &e);
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_EFORMAT, "overflowing number rejected");
  gn_table_reader_close(&r);

  /* fuzz finding (tests/data/fuzz/table-empty-field): a header with an
   * empty field between two commas has three columns, not the two
   * non-empty words it has -- the names array was sized by the words and
   * read past its end (ASan: heap-buffer-overflow) */
  tu_put(in, "a,,b\n1,2,3\n");
  rc = gn_table_reader_open(&r, in, NULL, &e);
  tap_ok(rc == GN_OK && gn_table_reader_ncols(r) == 3
             && strcmp(gn_table_reader_colname(r, 0), "a") == 0
             && strcmp(gn_table_reader_colname(r, 2), "b") == 0,
         "header 'a,,b': three columns a, '', b");
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_OK && row[0] == 1 && row[1] == 2 && row[2] == 3,
         "... and its row of three");
  gn_table_reader_close(&r);

  /* a NUL byte (issue 9): refused at its line, not merged with the next */
  {
    FILE *f = fopen(in, "wb");
    fwrite("x y z\n1 2 \0\n3\n", 1, 15, f);
    fclose(f);
    gn_errctx_clear(&e);
    rc = gn_table_reader_open(&r, in, NULL, &e);
    if (rc == GN_OK)
      rc = gn_table_reader_next(r, row, &e);
    tap_ok(rc == GN_EFORMAT && e.line == 2 && strstr(e.msg, "NUL byte"),
           "a NUL byte: GN_EFORMAT at line 2 (was the row 1 2 3)");
    gn_table_reader_close(&r);
  }

  /* held rows (gn_table_hold): kept or dropped whole, the first inf cell's
   * column named; the file read back is the reference */
  {
    const char *abc[3] = { "a", "b", "c" };
    gn_table_writer_open(&w, path2, GN_TABLE_FORMAT_TSV, &e);
    gn_table_writer_set_header(w, 0);
    gn_table_columns(w, 3, abc);
    gn_table_hold(w);
    gn_table_row(w, 3, (double[]){ 1, 2, 3 });
    int none = gn_table_held_inf(w) == NULL;
    gn_table_release(w, 1);
    gn_table_hold(w);
    gn_table_row(w, 3, (double[]){ 4, 5, 6 });
    gn_table_row(w, 3, (double[]){ 7, -INFINITY, INFINITY });
    const char *inf = gn_table_held_inf(w);
    int named = inf && strcmp(inf, "b") == 0;
    gn_table_release(w, 0);
    gn_table_row(w, 3, (double[]){ 8, 9, 10 });
    gn_table_writer_close(&w, 1, &e);
    FILE *f = fopen(path2, "r");
    char got[64] = "";
    size_t n = f ? fread(got, 1, sizeof got - 1, f) : 0;
    got[n] = '\0';
    if (f)
      fclose(f);
    tap_ok(none && named && strcmp(got, "1\t2\t3\n8\t9\t10\n") == 0,
           "held rows: kept, dropped whole, the first inf column 'b'");
  }

  /* 6. headerless input: columns 1, 2; the first line is data */
  tu_put(in, "# only comments\n1.5\t2.5\n3.5\t4.5\n");
  gn_table_reader_open(&r, in, NULL, &e);
  tap_ok(!gn_table_reader_has_names(r)
             && strcmp(gn_table_reader_colname(r, 1), "2") == 0,
         "numeric first line: columns named 1, 2");
  rc = gn_table_reader_next(r, row, &e);
  tap_ok(rc == GN_OK && row[0] == 1.5 && row[1] == 2.5
             && gn_table_reader_line(r) == 2,
         "the first data line is handed out, with its line number");
  const char *nm[2] = { "p", "q" };
  tap_ok(gn_table_reader_set_names(r, 2, nm, &e) == GN_OK
             && gn_table_reader_find(r, "q") == 1,
         "columns renamed");
  tap_ok(gn_table_reader_set_names(r, 1, nm, &e) == GN_EINVAL,
         "renaming with the wrong count is refused");
  gn_table_reader_close(&r);

  /* 7. empty input and a missing file */
  tu_put(in, "# nothing\n\n");
  gn_table_reader_open(&r, in, NULL, &e);
  tap_ok(gn_table_reader_next(r, row, &e) == GN_EOF, "empty input: GN_EOF");
  gn_table_reader_close(&r);
  snprintf(path2, sizeof path2, "%s/missing.tsv", dir);
  tap_ok(gn_table_reader_open(&r, path2, NULL, &e) == GN_EIO && r == NULL,
         "a missing file: GN_EIO");
  tap_ok(gn_table_writer_open(&w, "/nonexistent-dir/x.tsv", GN_TABLE_FORMAT_TSV,
                              &e)
             == GN_EIO,
         "an unwritable path: GN_EIO");

  /* 8. the file's mode follows the umask (not mkstemp's 0600); a special
   * file is written into, not replaced; a link's target is replaced */
  mode_t old_mask = umask(022);
  gn_table_writer_open(&w, path2, GN_TABLE_FORMAT_TSV, &e);
  gn_table_row(w, 2, third);
  gn_table_writer_close(&w, 1, &e);
  umask(old_mask);
  struct stat sb;
  tap_ok(stat(path2, &sb) == 0 && (sb.st_mode & 0777) == 0644,
         "umask 022: the table has mode 0644 (got %o)",
         (unsigned)(sb.st_mode & 0777));
  tap_ok(gn_table_writer_open(&w, "/dev/null", GN_TABLE_FORMAT_TSV, &e) == GN_OK
             && gn_table_row(w, 2, third) == GN_OK
             && gn_table_writer_close(&w, 1, &e) == GN_OK,
         "-o /dev/null: written into");
  tap_ok(stat("/dev/null", &sb) == 0 && S_ISCHR(sb.st_mode),
         "/dev/null is still a character device");
  char link[600];
  snprintf(link, sizeof link, "%s/link.tsv", dir);
  tap_ok(symlink(path2, link) == 0, "a link to the table");
  gn_table_writer_open(&w, link, GN_TABLE_FORMAT_TSV, &e);
  gn_table_row(w, 1, third);
  gn_table_writer_close(&w, 1, &e);
  struct stat lb;
  tap_ok(lstat(link, &lb) == 0 && S_ISLNK(lb.st_mode) && stat(path2, &sb) == 0
             && sb.st_size == (off_t)strlen("0.3333333333333333\n"),
         "writing through a link replaces its target, the link stays");
  unlink(link);

  /* 9. the printed bytes of 600000 doubles equal glibc's shortest form */
  enum { NFMT = 600000 };
  gn_table_writer_open(&w, path2, GN_TABLE_FORMAT_TSV, &e);
  uint64_t seed = rng;
  for (long i = 0; i < NFMT; i++) {
    double v = format_case(i);
    gn_table_row(w, 1, &v);
  }
  gn_table_writer_close(&w, 1, &e);
  rng = seed;
  fp = fopen(path2, "r");
  long nread = 0, ndiff = 0;
  for (long i = 0; fp && i < NFMT; i++) {
    double v = format_case(i);
    char want[64];
    ref_shortest(want, sizeof want, v);
    strcat(want, "\n");
    if (!fgets(line, sizeof line, fp))
      break;
    nread++;
    if (strcmp(line, want) != 0 && ndiff++ < 5)
      tap_diag("%a: printed %.40s, glibc %.40s", v, line, want);
  }
  if (fp)
    fclose(fp);
  tap_ok(nread == NFMT && ndiff == 0,
         "%ld doubles printed as glibc's shortest of %%.15g..%%.17g (%ld "
         "differ)",
         nread, ndiff);
  unlink(path2);

  /* 10. with a precision below 17, the printed bytes of 100000 doubles
   * at each of 1..16 digits equal glibc's %.Pg */
  long nfix = 0, nfixdiff = 0;
  for (int P = 1; P <= 16; P++) {
    enum { NFIX = 100000 };
    gn_table_writer_open(&w, path2, GN_TABLE_FORMAT_TSV, &e);
    gn_table_writer_set_precision(w, P);
    seed = rng;
    for (long i = 0; i < NFIX; i++) {
      double v = format_case(i);
      gn_table_row(w, 1, &v);
    }
    gn_table_writer_close(&w, 1, &e);
    rng = seed;
    fp = fopen(path2, "r");
    for (long i = 0; fp && i < NFIX; i++) {
      double v = format_case(i);
      char want[64];
      if (isnan(v))
        strcpy(want, "nan");
      else if (isinf(v))
        strcpy(want, v > 0 ? "inf" : "-inf");
      else
        snprintf(want, sizeof want, "%.*g", P, v);
      strcat(want, "\n");
      if (!fgets(line, sizeof line, fp))
        break;
      nfix++;
      if (strcmp(line, want) != 0 && nfixdiff++ < 5)
        tap_diag("%%.%dg of %a: printed %.40s, glibc %.40s", P, v, line, want);
    }
    if (fp)
      fclose(fp);
  }
  tap_ok(nfix == 16 * 100000 && nfixdiff == 0,
         "%ld doubles at 1..16 digits printed as glibc's %%.Pg (%ld differ)",
         nfix, nfixdiff);
  unlink(path2);

  unlink(in);
  unlink(path);
  snprintf(path2, sizeof path2, "%s/u.tsv", dir);
  unlink(path2);
  rmdir(dir);
  return tap_done();
}
