/* gn_table.h -- granum's text tables: writer and streaming reader.
 *
 * Format (granum.1, "TABLES"): provenance lines beginning with '#', then one
 * uncommented line of column names, then one row per line, fields separated
 * by TAB (or ',' for CSV).  Numbers are printed with 17 significant digits
 * (round-trip) unless a precision is set; missing values print as "nan".
 * Several blocks are separated by two blank lines, each after a
 * "# block: ..." comment (gnuplot `index`).
 *
 * The writer to a named file writes to a temporary file beside it and
 * renames it into place only when closed with commit = 1, so a failed run
 * never leaves a half-written table under the requested name.
 *
 * The reader reads plain or gzip'ed text (zlib), from a file or from stdin
 * ("-"); it accepts TAB, blanks or ',' between fields, skips '#' lines and
 * blank lines, and takes the first other line as the column names when any
 * of its fields is not a number (otherwise the columns are named "1", "2",
 * ...).  Every error names the file and line.
 */
#ifndef GN_TABLE_H
#define GN_TABLE_H

#include <stddef.h>
#include <stdio.h>

#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_TABLE_FORMAT_TSV = 0,
  GN_TABLE_FORMAT_CSV = 1
} gn_table_format;

typedef struct gn_table_writer gn_table_writer;

/* Open a writer on `path` (NULL or "-" for stdout). */
int gn_table_writer_open(gn_table_writer **w, const char *path,
                         gn_table_format fmt, gn_errctx *e);
/* Significant digits for numbers (1..17; default 17). */
void gn_table_writer_set_precision(gn_table_writer *w, int digits);
/* header = 0: no comment lines and no column-name line (raw pipelines). */
void gn_table_writer_set_header(gn_table_writer *w, int header);
/* A provenance/comment line: "# " + text (a newline in the text begins
 * another "# " line: every line of it a comment; gn_table_block too). */
int gn_table_comment(gn_table_writer *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* The column-name line. */
int gn_table_columns(gn_table_writer *w, size_t n, const char *const *names);
/* Start a new block: two blank lines (unless first) and "# block: text". */
int gn_table_block(gn_table_writer *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* A whole row of numbers. */
int gn_table_row(gn_table_writer *w, size_t n, const double *vals);
/* Cell by cell, for rows that mix numbers, integers and words. */
int gn_table_cell_double(gn_table_writer *w, double v);
int gn_table_cell_long(gn_table_writer *w, long v);
int gn_table_cell_str(gn_table_writer *w, const char *s);
int gn_table_endrow(gn_table_writer *w);
/* Rows held back (issue 9: an infinite value is an overflow, never a
 * number in a row): after gn_table_hold everything written (rows, block
 * lines, the stream's output) is kept in memory until gn_table_release,
 * which writes it (keep = 1) or drops it (keep = 0, block numbering as
 * before the hold).  gn_table_held_inf: the name of the column
 * (gn_table_columns; "column K" without names) of the first +-inf cell
 * written since the hold, NULL when none.  A writer closed while holding
 * releases with keep = commit.  GN_ENOMEM / GN_EIO as the other calls. */
int gn_table_hold(gn_table_writer *w);
const char *gn_table_held_inf(gn_table_writer *w);
int gn_table_release(gn_table_writer *w, int keep);
/* The stream (for tools that need to write something else). */
FILE *gn_table_writer_stream(gn_table_writer *w);
/* Close; commit = 1 moves a file into place (after checking every write
 * and fclose), commit = 0 removes it.  Returns GN_EIO when writing failed. */
int gn_table_writer_close(gn_table_writer **w, int commit, gn_errctx *e);

typedef struct gn_table_reader gn_table_reader;

/* Open a reader on `path` ("-" or NULL for stdin); reads up to the first
 * data row.  An input with no data row is not an error (first next() is
 * GN_EOF).  `label` names the input in messages (NULL: the path). */
int gn_table_reader_open(gn_table_reader **r, const char *path,
                         const char *label, gn_errctx *e);
size_t gn_table_reader_ncols(const gn_table_reader *r);
/* 1 when the input had a line of column names. */
int gn_table_reader_has_names(const gn_table_reader *r);
const char *gn_table_reader_colname(const gn_table_reader *r, size_t k);
/* Index of the column named `name`, or -1. */
long gn_table_reader_find(const gn_table_reader *r, const char *name);
/* Rename the columns (e.g. from --columns when the input has no header);
 * n must equal ncols. */
int gn_table_reader_set_names(gn_table_reader *r, size_t n,
                              const char *const *names, gn_errctx *e);
/* Non-finite fields (nan, inf) rejected with an error when allow = 0
 * (default 1: "nan" is a missing value). */
void gn_table_reader_allow_nonfinite(gn_table_reader *r, int allow);
/* Read the next row into row[0..ncols-1]: GN_OK, GN_EOF or an error. */
int gn_table_reader_next(gn_table_reader *r, double *row, gn_errctx *e);
/* Line number of the line of column names (0 when the input has none). */
long gn_table_reader_names_line(const gn_table_reader *r);
/* Line number of the row last returned. */
long gn_table_reader_line(const gn_table_reader *r);
/* Comment lines seen before the column names (provenance), '\n' separated. */
const char *gn_table_reader_comments(const gn_table_reader *r);
void gn_table_reader_close(gn_table_reader **r);

#ifdef __cplusplus
}
#endif
#endif /* GN_TABLE_H */
