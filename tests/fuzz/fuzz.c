/* fuzz.c -- libFuzzer harnesses of the dump readers (make fuzz).
 *
 * One source: -DGN_FUZZ_HARNESS=N builds the libFuzzer harness N of the
 * table below (tests/fuzz/run.sh, make fuzz); -DGN_FUZZ_REPLAY builds
 * tests/fuzz-replay, which runs files through a harness named on its
 * command line (make check: the regression cases tests/data/fuzz/NAME-*,
 * tests/fuzz/replay.sh).  The harnesses:
 *   1 native     the native text reader on the input as it is
 *   2 gzip       the native reader on a gzip'ed file: the input itself
 *                (first byte odd) or the input compressed by zlib (even)
 *   3 lammps     LAMMPS dump custom + dump local (preset lammps-hooke): the
 *                input split at the first line "%%" into atoms and pairs
 *   4 liggghts   the same with the LIGGGHTS reader's default columns
 *   5 mercury    MercuryDPM .data and .fstat, split at "%%"
 *   6 hdf5       the HDF5 reader on the input as a .h5 file
 *   7 roundtrip  native input -> reader -> writer (native, HDF5, then
 *                H5MD) -> reader: the snapshots read back must be the ones
 *                written, bit for bit, and no more (an abort() otherwise,
 *                which libFuzzer reports).  The input is read once; an
 *                input refused at its first snapshot (about 99 % of the
 *                mutations) writes nothing -- before, it created and
 *                closed three empty files, the same for every input, at
 *                ~15 times the cost of the reading (tests/fuzz/TALLY)
 *   8 table      the text table reader (gn_table.h) on the input: every
 *                row, the column names, the comments; non-finite fields
 *                refused when the first byte is odd
 *   9 h5walk     granum's own HDF5 structure walk alone (gni_h5_check_file,
 *                lib/io/hdf5.c: the superblock and every object reachable
 *                from the root, before libhdf5 sees the file) -- what
 *                stands between untrusted bytes and libhdf5, without
 *                libhdf5's cost per file (about 20 times as many
 *                executions a second as harness 6; tests/fuzz/TALLY).  In
 *                tests/fuzz-replay (which links only libgranum's gn_*
 *                symbols) its cases run through harness 6, whose reader
 *                walks the file first.  Its build does not compare the
 *                walk's checksums (gni_h5_walk_nosum): a mutation of a
 *                checksummed block (object headers, chunk indexes,
 *                fractal heaps) reaches the checks behind the checksum;
 *                a finding is made a regression case with its checksums
 *                made right.
 * The readers take file names, so each input is written to a file in
 * $TMPDIR (default /dev/shm when it exists: no disk I/O per execution),
 * over the previous input through a descriptor kept open (put()).
 * libhdf5 keeps more of what it frees on its own free lists
 * (H5set_free_list_limits, LLVMFuzzerInitialize): otherwise each H5Fopen
 * and H5Fcreate allocated its ~0.5 MB metadata cache afresh, which under
 * ASan is a new mmap and ~130 page faults per file (about 40 % of the
 * hdf5 harness's time and 55 % of the roundtrip's, perf).
 * A crash, a sanitizer report, a leak or a hang is a finding; an error
 * status is not (damaged input must be refused, not crash).
 */
#include <config.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include <granum/gn_io.h>
#include <granum/gn_table.h>

#include "../snapsame.h"

#ifndef GN_FUZZ_REPLAY
#include <hdf5.h>

#include "io/hdf5_impl.h"
#endif

static char dir[512];

static const char *
tmpdir(void)
{
  if (!dir[0]) {
    const char *t = getenv("TMPDIR");
    if (!t || !*t)
      t = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(dir, sizeof dir, "%s/gn-fuzz-%ld", t, (long)getpid());
    (void)mkdir(dir, 0700);
  }
  return dir;
}

static const char *
path_of(const char *name, char *buf, size_t len)
{
  snprintf(buf, len, "%s/%s", tmpdir(), name);
  return buf;
}

/* Remove the files the harnesses write and their directory (at the end of
 * a replay, and at exit of a libFuzzer run, which ends through exit()
 * after -max_total_time or -runs; a crash leaves the directory, with the
 * input that crashed beside it in the fuzz/ folder anyway). */
static void
remove_tmpdir(void)
{
  static const char *names[]
      = { "in.dump", "in.dump.gz", "atoms.dump", "pairs.dump",
          "m.data",  "m.fstat",    "in.h5",      "out.dump",
          "out.h5",  "out.h5md",   "in.tsv" };
  char path[600];
  if (!dir[0])
    return;
  for (size_t k = 0; k < sizeof names / sizeof *names; k++)
    unlink(path_of(names[k], path, sizeof path));
  rmdir(dir);
}

/* The input files stay open between executions (one descriptor a name):
 * each input is written over the last one and the file cut to its size,
 * instead of an fopen (O_TRUNC: every page of the file freed), a stdio
 * buffer and an fclose per file and execution.  The readers still open
 * the file by its name. */
static struct {
  char path[600];
  int fd;
} held_files[8];

static void
put(const char *path, const uint8_t *p, size_t n)
{
  size_t k = 0;
  while (k < sizeof held_files / sizeof *held_files && held_files[k].path[0]
         && strcmp(held_files[k].path, path) != 0)
    k++;
  if (k == sizeof held_files / sizeof *held_files)
    abort(); /* the harness itself is broken: more names than slots */
  if (!held_files[k].path[0]) {
    held_files[k].fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (held_files[k].fd < 0)
      abort();
    snprintf(held_files[k].path, sizeof held_files[k].path, "%s", path);
  }
  int fd = held_files[k].fd;
  for (size_t got = 0; got < n;) {
    ssize_t w = pwrite(fd, p + got, n - got, (off_t)got);
    if (w <= 0)
      abort();
    got += (size_t)w;
  }
  if (ftruncate(fd, (off_t)n) != 0)
    abort();
}

/* Read every snapshot (at most 1000); returns the number read before EOF
 * or an error, the last status in *st and its message in e. */
static long
drain_st(const gn_io_reader_opts *o, gn_errctx *e, int *st)
{
  gn_errctx_clear(e);
  gn_io_reader *r;
  if ((*st = gn_io_reader_open(&r, o, e)) != GN_OK)
    return 0;
  gn_snapshot s;
  gn_snapshot_init(&s);
  long n = 0;
  while ((*st = gn_io_reader_next(r, &s, e)) == GN_OK && n < 1000)
    n++;
  gn_snapshot_free(&s);
  gn_io_reader_close(&r);
  return n;
}

static long
drain(const gn_io_reader_opts *o)
{
  gn_errctx e;
  int st;
  return drain_st(o, &e, &st);
}

/* The input up to the first line "%%" into a, the rest into b. */
static void
split2(const uint8_t *p, size_t n, const char *a, const char *b)
{
  size_t cut = n, rest = n;
  for (size_t k = 0; k + 2 <= n; k++)
    if ((k == 0 || p[k - 1] == '\n') && p[k] == '%' && p[k + 1] == '%'
        && (k + 2 == n || p[k + 2] == '\n')) {
      cut = k;
      rest = k + 2 < n ? k + 3 : n;
      break;
    }
  put(a, p, cut);
  put(b, p + rest, n - rest);
}

static void
check_same(const gn_snapshot *x, const gn_snapshot *y)
{
  if (!same_snapshot(x, y)) {
    fprintf(stderr, "round trip changed snapshot step %ld\n", x->step);
    abort();
  }
}

enum { RT_MAX = 100 };

/* The snapshots of the input (at most RT_MAX), read once: each format is
 * written from them and compared with them. */
static gn_snapshot held[RT_MAX];

/* Read `path` (format fmt) into held[0..n), at most max snapshots: n. */
static size_t
hold(const char *path, gn_io_format fmt, size_t max)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.format = fmt;
  o.path = path;
  gn_io_reader *r;
  if (gn_io_reader_open(&r, &o, &e) != GN_OK)
    return 0;
  size_t n = 0;
  while (n < max) {
    gn_snapshot_init(&held[n]);
    if (gn_io_reader_next(r, &held[n], &e) != GN_OK) {
      gn_snapshot_free(&held[n]);
      break;
    }
    n++;
  }
  gn_io_reader_close(&r);
  return n;
}

/* Write held[0..n) to `out` (format fmt), read `out` back and compare
 * snapshot by snapshot: the same snapshots bit for bit, then the end. */
static void
roundtrip(size_t n, const char *out, gn_io_format fmt)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_writer *w;
  if (gn_io_writer_open(&w, fmt, out, &e) != GN_OK)
    abort();
  for (size_t k = 0; k < n; k++) {
    /* every snapshot the reader accepts, the writer must take -- but an
     * H5MD series has one layout for all its snapshots (a time in every
     * one or in none, the same particle elements): a series that changes
     * is refused by the writer, and nothing is compared */
    int put = gn_io_writer_put(w, &held[k], &e);
    if (put != GN_OK && fmt == GN_IO_FORMAT_H5MD) {
      (void)gn_io_writer_close(&w, 0, &e);
      unlink(out);
      return;
    }
    if (put != GN_OK) {
      fprintf(stderr, "writer refused a snapshot the reader took: %s\n", e.msg);
      abort();
    }
  }
  if (gn_io_writer_close(&w, 1, &e) != GN_OK)
    abort();
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.format = fmt;
  o.path = out;
  gn_io_reader *r;
  if (gn_io_reader_open(&r, &o, &e) != GN_OK) {
    fprintf(stderr, "written file not read back: %s\n", e.msg);
    abort();
  }
  gn_snapshot t;
  gn_snapshot_init(&t);
  for (size_t k = 0; k < n; k++) {
    if (gn_io_reader_next(r, &t, &e) != GN_OK) {
      fprintf(stderr, "written snapshot %zu not read back: %s\n", k, e.msg);
      abort();
    }
    check_same(&held[k], &t);
  }
  if (gn_io_reader_next(r, &t, &e) != GN_EOF) {
    fprintf(stderr, "more than the %zu snapshots written read back\n", n);
    abort();
  }
  gn_io_reader_close(&r);
  gn_snapshot_free(&t);
  unlink(out);
}

static void
h_native(const uint8_t *data, size_t size)
{
  char a[600];
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  put(path_of("in.dump", a, sizeof a), data, size);
  o.format = GN_IO_FORMAT_NATIVE;
  o.path = a;
  drain(&o);
}

static void
h_gzip(const uint8_t *data, size_t size)
{
  char a[600];
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  path_of("in.dump.gz", a, sizeof a);
  if (size > 0 && (data[0] & 1)) {
    put(a, data + 1, size - 1);
  } else {
    gzFile g = gzopen(a, "wb1");
    if (!g)
      abort();
    if (size > 1 && gzwrite(g, data + 1, (unsigned)(size - 1)) <= 0)
      abort();
    if (gzclose(g) != Z_OK)
      abort();
  }
  o.format = GN_IO_FORMAT_NATIVE;
  o.path = a;
  drain(&o);
}

static void
two_files(const uint8_t *data, size_t size, gn_io_format fmt,
          const char *preset, const char *na, const char *nb)
{
  char a[600], b[600];
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  split2(data, size, path_of(na, a, sizeof a), path_of(nb, b, sizeof b));
  o.format = fmt;
  o.preset = preset;
  o.path = a;
  o.path2 = b;
  drain(&o);
}

static void
h_lammps(const uint8_t *data, size_t size)
{
  two_files(data, size, GN_IO_FORMAT_LAMMPS, "lammps-hooke", "atoms.dump",
            "pairs.dump");
}

static void
h_liggghts(const uint8_t *data, size_t size)
{
  two_files(data, size, GN_IO_FORMAT_LIGGGHTS, NULL, "atoms.dump",
            "pairs.dump");
}

static void
h_mercury(const uint8_t *data, size_t size)
{
  two_files(data, size, GN_IO_FORMAT_MERCURY, NULL, "m.data", "m.fstat");
}

static void
h_hdf5(const uint8_t *data, size_t size)
{
  char a[600];
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  put(path_of("in.h5", a, sizeof a), data, size);
  o.format = GN_IO_FORMAT_HDF5;
  o.path = a;
  drain(&o);
}

#ifndef GN_FUZZ_REPLAY
/* lib/io/hdf5.c in run.sh's build: the walk's checksums not compared (the
 * mutations of a checksummed block reach the checks behind them) */
extern int gni_h5_walk_nosum;

static void
h_h5walk(const uint8_t *data, size_t size)
{
  char a[600];
  gni_h5_walk_nosum = 1;
  put(path_of("in.h5", a, sizeof a), data, size);
  gn_errctx e;
  gn_errctx_clear(&e);
  int fd = -1;
  uint64_t fsize = 0;
  if (gni_h5_check_file(a, "an HDF5 file", &fd, &fsize, &e) == GN_OK) {
    if (fd < 0 || fsize != size)
      abort(); /* accepted: the descriptor and the size of this file */
    close(fd);
  } else if (!e.msg[0])
    abort(); /* refused: with a message */
}
#else
#define h_h5walk h_hdf5 /* the reader walks the file first */
#endif

/* The input is read once (held); the snapshots the native reader accepts
 * go through each writer and its reader.  Nothing is written for an input
 * the reader refuses at its first snapshot (most mutations): the writers
 * on no snapshot are the same for every input. */
static void
h_roundtrip(const uint8_t *data, size_t size)
{
  char a[600], b[600];
  put(path_of("in.dump", a, sizeof a), data, size);
  size_t n = hold(a, GN_IO_FORMAT_NATIVE, RT_MAX);
  if (n == 0)
    return;
  roundtrip(n, path_of("out.dump", b, sizeof b), GN_IO_FORMAT_NATIVE);
  roundtrip(n, path_of("out.h5", b, sizeof b), GN_IO_FORMAT_HDF5);
  roundtrip(n, path_of("out.h5md", b, sizeof b), GN_IO_FORMAT_H5MD);
  for (size_t k = 0; k < n; k++)
    gn_snapshot_free(&held[k]);
}

static void
h_table(const uint8_t *data, size_t size)
{
  char a[600];
  put(path_of("in.tsv", a, sizeof a), data, size);
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_table_reader *t;
  if (gn_table_reader_open(&t, a, NULL, &e) != GN_OK)
    return;
  gn_table_reader_allow_nonfinite(t, !(size > 0 && (data[0] & 1)));
  size_t nc = gn_table_reader_ncols(t);
  for (size_t k = 0; k < nc; k++) {
    const char *name = gn_table_reader_colname(t, k);
    if (!name || gn_table_reader_find(t, name) < 0)
      abort(); /* every column has a name that finds it */
  }
  (void)gn_table_reader_find(t, "x");
  (void)gn_table_reader_comments(t);
  double *row = malloc((nc ? nc : 1) * sizeof *row);
  if (!row)
    abort();
  long rows = 0;
  while (rows < 100000 && gn_table_reader_next(t, row, &e) == GN_OK) {
    if (!(gn_table_reader_line(t) > gn_table_reader_names_line(t)))
      abort();
    rows++;
  }
  free(row);
  gn_table_reader_close(&t);
}

typedef void (*harness_fn)(const uint8_t *, size_t);
static const struct {
  const char *name;
  harness_fn fn;
} harnesses[] = { { "native", h_native },       { "gzip", h_gzip },
                  { "lammps", h_lammps },       { "liggghts", h_liggghts },
                  { "mercury", h_mercury },     { "hdf5", h_hdf5 },
                  { "roundtrip", h_roundtrip }, { "table", h_table },
                  { "h5walk", h_h5walk } };

#ifdef GN_FUZZ_REPLAY
enum { MAXREF = 1000 };

/* The HDF5 reader on FILE itself (not a copy): "FILE<TAB>STATUS<TAB>the
 * message as gn_errctx_format writes it" after every snapshot is read,
 * STATUS GN_EOF when the whole file was accepted.  What granum convert
 * would print for it, without a process per file (h5corrupt.sh).  With
 * nref >= 0 an accepted file's third column is "same" when it read ref's
 * snapshots bit for bit (what granum convert would write for ref), else
 * "differs". */
static void
hdf5_message(const char *path, const gn_snapshot *ref, size_t nref)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_reader_opts o;
  gn_io_reader_opts_init(&o);
  o.format = GN_IO_FORMAT_HDF5;
  o.path = path;
  gn_io_reader *r;
  int st = gn_io_reader_open(&r, &o, &e);
  int same = 1;
  size_t k = 0;
  if (st == GN_OK) {
    gn_snapshot s;
    gn_snapshot_init(&s);
    while ((st = gn_io_reader_next(r, &s, &e)) == GN_OK && k < MAXREF) {
      same &= ref && k < nref && same_snapshot(&ref[k], &s);
      k++;
    }
    gn_snapshot_free(&s);
    gn_io_reader_close(&r);
  }
  same &= k == nref;
  char msg[GN_ERRCTX_MSGLEN + 300];
  gn_errctx_format(&e, msg, sizeof msg);
  printf("%s\t%d\t%s\n", path, st,
         st != GN_EOF ? msg
         : ref        ? (same ? "same" : "differs")
                      : "");
}

/* fuzz-replay NAME FILE...: each file through harness NAME once (make
 * check, tests/fuzz/replay.sh); prints "ok FILE" after each.
 * fuzz-replay hdf5-messages [--same REF] FILE...: hdf5_message() of each
 * (with REF's snapshots to compare with). */
int
main(int argc, char **argv)
{
  if (argc < 2) {
    fprintf(stderr, "usage: fuzz-replay NAME FILE...\n");
    return 2;
  }
  if (strcmp(argv[1], "hdf5-messages") == 0) {
    static gn_snapshot ref[MAXREF];
    size_t nref = 0;
    int a = 2, have_ref = 0;
    if (argc > 3 && strcmp(argv[2], "--same") == 0) {
      gn_errctx e;
      if (read_hdf5_all(argv[3], ref, MAXREF, &nref, &e) != GN_OK
          || nref == 0) {
        fprintf(stderr, "fuzz-replay: %s: no snapshot to compare with (%s)\n",
                argv[3], e.msg);
        return 2;
      }
      a = 4;
      have_ref = 1;
    }
    for (; a < argc; a++)
      hdf5_message(argv[a], have_ref ? ref : NULL, nref);
    for (size_t k = 0; k < nref; k++)
      gn_snapshot_free(&ref[k]);
    return 0;
  }
  harness_fn fn = NULL;
  for (size_t k = 0; k < sizeof harnesses / sizeof *harnesses; k++)
    if (strcmp(harnesses[k].name, argv[1]) == 0)
      fn = harnesses[k].fn;
  if (!fn) {
    fprintf(stderr, "fuzz-replay: unknown harness %s\n", argv[1]);
    return 2;
  }
  for (int k = 2; k < argc; k++) {
    FILE *f = fopen(argv[k], "rb");
    if (!f) {
      fprintf(stderr, "fuzz-replay: cannot open %s\n", argv[k]);
      return 2;
    }
    uint8_t *buf = NULL;
    size_t n = 0, cap = 0, got;
    do {
      if (n == cap) {
        cap = cap ? 2 * cap : 65536;
        uint8_t *p = realloc(buf, cap);
        if (!p)
          abort();
        buf = p;
      }
      got = fread(buf + n, 1, cap - n, f);
      n += got;
    } while (got > 0);
    fclose(f);
    fn(buf, n);
    free(buf);
    printf("ok %s\n", argv[k]);
  }
  remove_tmpdir();
  return 0;
}
#else
#ifndef GN_FUZZ_HARNESS
#error "build with -DGN_FUZZ_HARNESS=1..9 (or -DGN_FUZZ_REPLAY)"
#endif
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
  (void)argc;
  (void)argv;
  if (atexit(remove_tmpdir) != 0)
    abort();
  /* the regular free lists hold up to 16 MB each, 64 MB in all (libhdf5
   * 1.10's defaults 64 KB and 1 MB: less than one metadata cache; see
   * the top); the array and block lists keep libhdf5's defaults */
  if (H5set_free_list_limits(64 << 20, 16 << 20, 4 << 20, 256 << 10, 16 << 20,
                             1 << 20)
      < 0)
    abort();
  return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  harnesses[GN_FUZZ_HARNESS - 1].fn(data, size);
  return 0;
}
#endif
