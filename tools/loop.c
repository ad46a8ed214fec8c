/* loop.c -- the snapshot loop of the subcommands that read DEM dumps: files
 * -> reader -> one callback per snapshot, a progress line, the error
 * report and the "# incomplete:" line of a table (see cli.h). */
#include <config.h>

#include <glob.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

void
cli_loop_init(cli_loop *L)
{
  memset(L, 0, sizeof *L);
  gn_io_reader_opts_init(&L->in);
}

static int
regular(const char *path)
{
  struct stat sb;
  return path && strcmp(path, "-") && stat(path, &sb) == 0
         && S_ISREG(sb.st_mode);
}

int
cli_loop_rereadable(const cli_loop *L)
{
  if (L->nfiles == 0 || L->nomatch)
    return 0;
  for (int f = 0; f < L->nfiles; f++)
    if (!regular(L->files[f])
        || (L->contacts ? !regular(L->contacts[f])
                        : L->in.path2 && !regular(L->in.path2)))
      return 0;
  return 1;
}

/* Files for the whole run: the lists built here live until exit. */
static char **held;
static size_t nheld;

static void
held_free(void)
{
  for (size_t k = 0; k < nheld; k++)
    free(held[k]);
  free(held);
  held = NULL;
  nheld = 0;
}

static int
hold(void *p)
{
  char **h = realloc(held, (nheld + 1) * sizeof *h);
  if (!h) {
    free(p);
    return -1;
  }
  if (!held)
    atexit(held_free);
  held = h;
  held[nheld++] = p;
  return 0;
}

static int
is_digit(char ch)
{
  return ch >= '0' && ch <= '9';
}

/* Natural order: runs of digits compare as numbers (atoms.900.dump before
 * atoms.1000.dump), everything else byte by byte. */
static int
natural_cmp(const char *a, const char *b)
{
  while (*a && *b) {
    if (is_digit(*a) && is_digit(*b)) {
      while (*a == '0')
        a++;
      while (*b == '0')
        b++;
      size_t na = 0, nb = 0;
      while (is_digit(a[na]))
        na++;
      while (is_digit(b[nb]))
        nb++;
      if (na != nb)
        return na < nb ? -1 : 1;
      int c = strncmp(a, b, na);
      if (c)
        return c;
      a += na;
      b += nb;
      continue;
    }
    if (*a != *b)
      return (unsigned char)*a < (unsigned char)*b ? -1 : 1;
    a++;
    b++;
  }
  return *a ? 1 : *b ? -1 : 0;
}

static int
natural_qsort(const void *x, const void *y)
{
  return natural_cmp(*(char *const *)x, *(char *const *)y);
}

/* args[0..n) with every wildcard that names no file expanded into the
 * files it matches, in natural order: a held list, its length in *nout.
 * A wildcard matching nothing stays as it is and is noted in *nomatch. */
static char **
expand(cli_ctx *c, const char *const *args, int n, int *nout,
       const char **nomatch)
{
  char **out = NULL;
  size_t len = 0, cap = 0;
  for (int k = 0; k < n; k++) {
    const char *a = args[k];
    struct stat st;
    glob_t g;
    memset(&g, 0, sizeof g);
    int wild = strcmp(a, "-") != 0 && strpbrk(a, "*?[") && stat(a, &st) != 0;
    /* a per-processor series (LAMMPS `dump ... *` with `%`, the wildcard
     * before the %): the steps are those of piece 0, each name given back
     * with its % for the reader to gather the pieces */
    const char *pct = wild ? strchr(a, '%') : NULL;
    char *pat = NULL;
    if (pct && !strpbrk(pct + 1, "*?[")) {
      size_t np = (size_t)(pct - a), ns = strlen(pct + 1);
      pat = malloc(np + ns + 2);
      if (pat) {
        memcpy(pat, a, np);
        pat[np] = '0';
        memcpy(pat + np + 1, pct + 1, ns + 1);
      }
    }
    int rc = wild ? glob(pat ? pat : a, 0, NULL, &g) : GLOB_NOMATCH;
    if (pat && rc == 0)
      for (size_t q = 0; q < g.gl_pathc; q++) {
        /* ...0SUFFIX -> ...%SUFFIX, in place (same length) */
        char *m = g.gl_pathv[q];
        m[strlen(m) - strlen(pct + 1) - 1] = '%';
      }
    free(pat);
    if (wild && rc != 0 && !*nomatch)
      *nomatch = a;
    size_t add = rc == 0 ? g.gl_pathc : 1;
    if (len + add > cap) {
      cap = 2 * (len + add) + 8;
      char **o = realloc(out, cap * sizeof *o);
      if (!o) {
        globfree(&g);
        cli_usage(c, "out of memory");
        break;
      }
      out = o;
    }
    if (rc == 0) {
      qsort(g.gl_pathv, g.gl_pathc, sizeof *g.gl_pathv, natural_qsort);
      for (size_t q = 0; q < g.gl_pathc; q++) {
        out[len] = strdup(g.gl_pathv[q]);
        if (!out[len] || hold(out[len]) != 0) {
          cli_usage(c, "out of memory");
          break;
        }
        len++;
      }
    } else {
      out[len++] = (char *)a; /* argv's: not held */
    }
    globfree(&g);
  }
  if (out && hold(out) != 0)
    out = NULL;
  *nout = out ? (int)len : 0;
  return out;
}

/* The digit runs of a name as numbers (at most 16; saturating). */
static int
digit_runs(const char *s, unsigned long long *v)
{
  int n = 0;
  while (*s && n < 16) {
    if (!is_digit(*s)) {
      s++;
      continue;
    }
    unsigned long long x = 0;
    for (; is_digit(*s); s++)
      x = x > (~0ULL - 9) / 10 ? ~0ULL : 10 * x + (unsigned)(*s - '0');
    v[n++] = x;
  }
  return n;
}

/* The step of list[k] read off the names: the first digit run whose value
 * differs along the list (LAMMPS's `*`).  0, or -1 when the names do not
 * show one (runs in different numbers, or nothing varies). */
static int
name_step(char *const *list, int n, int k, unsigned long long *step)
{
  unsigned long long a[16], b[16];
  int na = digit_runs(list[0], a);
  for (int r = 0; r < na; r++)
    for (int q = 1; q < n; q++) {
      if (digit_runs(list[q], b) != na)
        return -1;
      if (b[r] != a[r]) {
        if (digit_runs(list[k], b) != na)
          return -1;
        *step = b[r];
        return 0;
      }
    }
  return -1;
}

/* Pair the particle files fs[0..nf) with the files cs[0..nc) of a series
 * (both in step order) one to one, by the step in their names when both
 * lists show one: 0, or -1 after a usage error naming the file without a
 * partner (what: "contact" or "--walls" files, opt: the option that gives
 * them; stdin: the particle input is standard input). */
static int
pair_series(cli_ctx *c, char *const *fs, int nf, int stdin_in, char *const *cs,
            int nc, const char *what, const char *opt)
{
  unsigned long long sf = 0, sc = 0;
  int k = 0, by_step = !stdin_in && nf > 1 && nc > 1;
  for (; k < nf && k < nc; k++) {
    if (by_step
        && (name_step(fs, nf, k, &sf) != 0 || name_step(cs, nc, k, &sc) != 0))
      by_step = 0;
    if (by_step && sf != sc)
      break;
  }
  if (k == nf && k == nc)
    return 0;
  int atoms = k < nf && (k >= nc || (by_step && sf < sc));
  const char *lone = atoms ? (stdin_in ? "<stdin>" : fs[k]) : cs[k];
  unsigned long long st = 0;
  if (by_step && name_step(atoms ? fs : cs, atoms ? nf : nc, k, &st) != 0)
    by_step = 0;
  if (by_step)
    cli_usage(c,
              "%s: no %s file of its step %llu (%d particle and %d %s "
              "files, paired by the step in their names)",
              lone, atoms ? what : "particle", st, nf, nc, what);
  else
    cli_usage(c,
              "%d particle file%s but %d %s files: %s has no partner (a "
              "series pairs the particle and %s files one to one, in step "
              "order)",
              nf, nf == 1 ? "" : "s", nc, what, lone, opt);
  return -1;
}

/* --walls as a quoted wildcard: one file is that file; several, a series
 * beside the particle files (already in step order), paired one to one by
 * the step in their names as the contact files are. */
static void
walls_files(cli_ctx *c, cli_loop *L)
{
  L->walls_files = NULL;
  if (!L->walls)
    return;
  int nw = 0;
  const char *nomatch = NULL;
  char **ws = expand(c, &L->walls, 1, &nw, &nomatch);
  if (nomatch) {
    if (!L->nomatch)
      L->nomatch = nomatch;
    return;
  }
  if (nw == 1)
    L->walls = ws[0];
  else if (nw > 1
           && pair_series(c, L->files, L->nfiles ? L->nfiles : 1, !L->nfiles,
                          ws, nw, "--walls", "--walls")
                  == 0)
    L->walls_files = ws;
}

static void cli_loop_files_pairs(cli_ctx *c, cli_loop *L, int nfiles,
                                 char **files);

void
cli_loop_files(cli_ctx *c, cli_loop *L, int nfiles, char **files)
{
  const char *const *given;
  /* a column map names the columns of a contact dump: without one it has
   * nothing to apply to, and the input would be read without contacts
   * (nan) as if the option had not been given */
  if ((L->in.map || L->in.preset) && !L->in.path2 && !cli_contacts(&given))
    cli_usage(c,
              "%s %s: a column map for reading the contacts, but no "
              "--contacts FILE is given (an atom dump alone is read without "
              "them)",
              L->in.preset ? "--preset" : "--map",
              L->in.preset ? L->in.preset : L->in.map);
  cli_loop_files_pairs(c, L, nfiles, files);
  if (!c->nerrors && !L->nomatch)
    walls_files(c, L);
}

static void
cli_loop_files_pairs(cli_ctx *c, cli_loop *L, int nfiles, char **files)
{
  L->nomatch = NULL;
  L->contacts = NULL;
  L->files
      = expand(c, (const char *const *)files, nfiles, &L->nfiles, &L->nomatch);
  const char *const *given;
  int ngiven = cli_contacts(&given), nc = 0;
  char **cs = ngiven ? expand(c, given, ngiven, &nc, &L->nomatch) : NULL;
  if (L->nomatch || nc == 0)
    return; /* in.path2 alone, as given */
  if (nc == 1 && L->nfiles <= 1) {
    L->in.path2 = cs[0]; /* a wildcard that matched one file */
    return;
  }
  int nf = L->nfiles ? L->nfiles : 1;
  /* a series: both lists in step order, whatever order the shell gave */
  char **fs = L->files;
  if (L->nfiles > 1) {
    fs = malloc((size_t)L->nfiles * sizeof *fs);
    if (!fs || hold(fs) != 0) {
      cli_usage(c, "out of memory");
      return;
    }
    memcpy(fs, L->files, (size_t)L->nfiles * sizeof *fs);
    qsort(fs, (size_t)L->nfiles, sizeof *fs, natural_qsort);
    qsort(cs, (size_t)nc, sizeof *cs, natural_qsort);
    L->files = fs;
  }
  /* the step in the names (the number that varies along each list), to
   * name the file without a partner */
  if (pair_series(c, fs, nf, !L->nfiles, cs, nc, "contact", "--contacts") != 0)
    return;
  L->contacts = cs;
  L->in.path2 = cs[0];
}

int
cli_loop_args(cli_ctx *c, cli_loop *L, int argc, char **argv)
{
  cli_loop_files(c, L, argc - optind, argv + optind);
  return c->nerrors ? cli_usage_exit(c) : -1;
}

typedef struct {
  const cli_ctx *c;
  int on;
  double start; /* when the reading began */
  double last;  /* time of the last report; 0 = none yet */
  int nfiles;   /* the files of the run, for the overall fraction */
  int width;    /* of the last line printed, to blank what it leaves */
} progress;

double
cli_now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Whether L's run shows progress: on for --progress, or with
 * CLI_PROGRESS_AUTO when stderr is a terminal. */
static int
progress_on(const cli_loop *L)
{
  return L->progress == CLI_PROGRESS_AUTO ? isatty(STDERR_FILENO)
                                          : L->progress != 0;
}

/* The progress of L's run, started now. */
static progress
progress_start(const cli_ctx *c, const cli_loop *L)
{
  progress p = { c, progress_on(L), cli_now(), 0, L->nfiles, 0 };
  return p;
}

void
cli_progress_line(const char *line, int n, int *width)
{
  fprintf(stderr, "\r%s%*s", line, *width > n ? *width - n : 0, "");
  fflush(stderr);
  *width = n;
}

/* "\rgranum CMD: 42% read, 3.1 s left, 12 snapshots, step 1200" at most
 * every 0.5 s: the fraction of the input read (files of known size: the
 * bytes of the files before plus the fraction of this one, each file
 * weighing the same) and the time left at the rate so far; for a pipe the
 * snapshots and the step only. */
static void
progress_at(progress *p, int file, double f, long nsnap, long step)
{
  if (!p->on)
    return;
  double t = cli_now();
  if (t - p->last < 0.5)
    return;
  p->last = t;
  char line[160];
  int n;
  if (f >= 0) {
    double all = ((double)file + f) / (double)(p->nfiles ? p->nfiles : 1);
    double left = all > 0 ? (t - p->start) * (1 - all) / all : -1;
    char eta[48] = "";
    if (left >= 0 && all > 0.005)
      snprintf(eta, sizeof eta, ", %.*f s left", left < 10 ? 1 : 0, left);
    n = snprintf(line, sizeof line,
                 "granum %s: %.0f%% read%s, %ld snapshots, step %ld", p->c->cmd,
                 100 * all, eta, nsnap, step);
  } else {
    n = snprintf(line, sizeof line, "granum %s: %ld snapshots, step %ld",
                 p->c->cmd, nsnap, step);
  }
  cli_progress_line(line, n, &p->width);
}

/* The same with the fraction of the current file from its reader. */
static void
progress_step(progress *p, const gn_io_reader *rd, int file, long nsnap,
              long step)
{
  double f;
  if (p->on)
    progress_at(p, file, gn_io_reader_progress(rd, &f) == GN_OK ? f : -1, nsnap,
                step);
}

/* The --dedup note of a file, after its rows: its count added to the
 * run's, a comment in the table. */
static void
note_merged(cli_loop *L, const cli_loop_pos *pos, size_t merged)
{
  L->merged += merged;
  if (merged && L->table)
    gn_table_comment(L->table,
                     "%s: %zu repeated contact listings dropped "
                     "(--dedup)",
                     pos->label, merged);
}

/* The start and end of the one run of digits in which a and b differ (the
 * rest of the names equal), in a: 1, or 0 when they differ otherwise. */
static int
one_digit_run_apart(const char *a, const char *b, size_t *start, size_t *end)
{
  size_t i = 0, j = 0;
  int n = 0;
  while (a[i] && b[j]) {
    if (is_digit(a[i]) && is_digit(b[j])) {
      size_t i0 = i, j0 = j;
      while (is_digit(a[i]))
        i++;
      while (is_digit(b[j]))
        j++;
      if (i - i0 != j - j0 || memcmp(a + i0, b + j0, i - i0) != 0) {
        *start = i0;
        *end = i;
        n++;
      }
    } else if (a[i++] != b[j++])
      return 0;
  }
  return !a[i] && !b[j] && n == 1;
}

void
cli_loop_warning(const cli_loop *L, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "%sgranum %s: warning: ", progress_on(L) ? "\n" : "",
          L->cmd ? L->cmd : "?");
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  va_end(ap);
}

/* Consecutive particle files whose first snapshots have the same step and
 * box and whose names differ in one run of digits are likely the
 * per-processor pieces of one LAMMPS dump (dump ... %) given as a shell
 * glob: each is then read as a packing of its own holding part of the
 * particles.  Said once, on stderr and in the table; not refused, since two
 * runs of one protocol (run-1.dump, run-2.dump) look the same. */
static void
pieces_check(cli_loop *L, const gn_snapshot *s, const cli_loop_pos *pos)
{
  if (pos->file_index != 0 || L->nfiles < 2)
    return;
  int f = pos->file;
  const gn_box *b = &s->box, *q = &L->pf_box;
  int same = L->pf_have && f > 0 && s->step == L->pf_step && b->xy == q->xy
             && b->xz == q->xz && b->yz == q->yz;
  for (int a = 0; same && a < 3; a++)
    same = b->lo[a] == q->lo[a] && b->hi[a] == q->hi[a];
  size_t i0 = 0, i1 = 0;
  if (same && !L->pf_warned
      && one_digit_run_apart(L->files[f - 1], L->files[f], &i0, &i1)) {
    const char *p = L->files[f - 1];
    int n0 = (int)i0;
    if (L->cmd)
      cli_loop_warning(L,
                       "%s and %s both begin at step %ld in the same box: "
                       "read as separate inputs; if they are the "
                       "per-processor pieces of one LAMMPS dump, give them "
                       "as one name, %.*s%%%s",
                       p, L->files[f], s->step, n0, p, p + i1);
    if (L->table) /* '# warning:': said on stderr too (granum(1) TABLES) */
      gn_table_comment(L->table,
                       "%s: %s and %s both begin at step %ld in the same "
                       "box: read as separate inputs (per-processor pieces "
                       "of one LAMMPS dump are read as one with %.*s%%%s)",
                       L->cmd ? "warning" : "note", p, L->files[f], s->step, n0,
                       p, p + i1);
    L->pf_warned = 1;
  }
  L->pf_step = s->step;
  L->pf_box = *b;
  L->pf_have = 1;
}

/* The snapshot after the first `skip` of the input of `in` again, whole,
 * into s, from a new reader that replaces *rd (CLI_LOOP_WHOLE). */
static int
reread(gn_io_reader_opts *in, long skip, gn_io_reader **rd, gn_snapshot *s,
       gn_errctx *e)
{
  gn_io_reader_close(rd);
  int rc = gn_io_reader_open(rd, in, e);
  for (long k = 0; rc == GN_OK && k <= skip; k++)
    rc = gn_io_reader_next(*rd, s, e);
  if (rc == GN_EOF) /* the file changed under us */
    rc = gn_error_set(e, GN_EIO, in->path, 0,
                      "snapshot %ld of the file is gone when read again",
                      skip + 1);
  return rc;
}

/* Read one file to its end (or to the first error or stop): a status. */
static int
one_file(cli_loop *L, gn_io_reader_opts *in, cli_loop_pos *pos, progress *pg,
         cli_loop_fn fn, void *user, gn_snapshot *s, gn_io_walls *wr,
         gn_errctx *e)
{
  gn_io_reader *rd = NULL;
  int rc = gn_io_reader_open(&rd, in, e);
  if (rc != GN_OK)
    return rc;
  pos->file_index = 0;
  while ((rc = L->block ? gn_io_reader_next_blocks(rd, s, L->block, L->block_fn,
                                                   L->block_user, e)
                        : gn_io_reader_next(rd, s, e))
         == GN_OK) {
    pos->index = L->nsnap;
    if (wr && (rc = gn_io_walls_add(wr, s, e)) != GN_OK)
      break; /* e names the wall file and its line */
    pieces_check(L, s, pos);
    rc = fn(user, s, pos, e);
    if (rc == CLI_LOOP_WHOLE) { /* again whole, and the rest too */
      L->block = 0;
      rc = reread(in, pos->file_index, &rd, s, e);
      if (rc == GN_OK)
        rc = fn(user, s, pos, e);
      if (rc == CLI_LOOP_WHOLE)
        rc = gn_error_set(e, GN_EINVAL, NULL, 0,
                          "internal: a whole snapshot asked for again");
    }
    if (rc < 0) {
      if (!e->file[0])
        snprintf(e->file, sizeof e->file, "%s", pos->label);
      /* domain errors of a computation on a snapshot are properties of
       * the input (no particles, a box of no volume): bad input */
      if (rc == GN_EDOM)
        rc = GN_EFORMAT;
      break;
    }
    L->nsnap++;
    pos->file_index++;
    progress_step(pg, rd, pos->file, L->nsnap, s->step);
    if (rc == CLI_LOOP_STOP)
      break;
  }
  /* an input without a single snapshot (an empty or comment-only file) is
   * an error, not an empty table */
  if (rc == GN_EOF && pos->file_index == 0 && !L->allow_empty)
    rc = gn_error_set(e, GN_EFORMAT, pos->label, 0, "no snapshot in the input");
  /* --dedup: say in the table how many listings were dropped */
  note_merged(L, pos, gn_io_reader_merged(rd));
  gn_io_reader_close(&rd);
  return rc;
}

static int loop_end(const cli_ctx *c, cli_loop *L, progress *pp, int rc,
                    gn_errctx *ep);

int
cli_loop_run(const cli_ctx *c, cli_loop *L, cli_loop_fn fn, void *user)
{
  progress pg = progress_start(c, L);
  gn_snapshot s;
  gn_snapshot_init(&s);
  gn_errctx e;
  gn_errctx_clear(&e);
  L->nsnap = 0;
  L->cmd = c->cmd;
  int rc = GN_OK, nf = L->nfiles ? L->nfiles : 1;
  if (L->nomatch) {
    rc = gn_error_set(&e, GN_EIO, L->nomatch, 0, "no file matches");
    nf = 0;
  }
  gn_io_walls *wr = NULL;
  if (rc == GN_OK && L->walls) {
    L->block = 0; /* the wall contacts join the whole snapshot */
    if (!L->walls_files
        && (rc = gn_io_walls_open(&wr, L->walls, L->walls_keys, &e)) != GN_OK)
      nf = 0;
  }
  for (int f = 0; f < nf && rc != CLI_LOOP_STOP; f++) {
    gn_io_reader_opts in = L->in;
    in.path = L->nfiles ? L->files[f] : "-";
    if (L->contacts)
      in.path2 = L->contacts[f];
    /* a --walls series: the wall file of this particle file's step */
    if (L->walls_files
        && (rc = gn_io_walls_open(&wr, L->walls_files[f], L->walls_keys, &e))
               != GN_OK)
      break;
    cli_loop_pos pos = { strcmp(in.path, "-") ? in.path : "<stdin>", f, 0, 0 };
    rc = one_file(L, &in, &pos, &pg, fn, user, &s, wr, &e);
    if (L->walls_files)
      gn_io_walls_close(&wr);
    if (rc < 0)
      break;
  }
  gn_io_walls_close(&wr);
  gn_snapshot_free(&s);
  return loop_end(c, L, &pg, rc, &e);
}

/* The end of a run: the progress line closed, the error reported. */
static int
loop_end(const cli_ctx *c, cli_loop *L, progress *pp, int rc, gn_errctx *ep)
{
  progress pg = *pp;
  gn_errctx e = *ep;
  if (rc >= 0) { /* GN_OK, GN_EOF or CLI_LOOP_STOP */
    if (pg.on && pg.last > 0)
      fprintf(stderr, "\rgranum %s: %ld snapshots, done%*s\n", c->cmd, L->nsnap,
              pg.width > 20 ? pg.width - 20 : 0, "");
    return CLI_EXIT_OK;
  }
  if (pg.on && pg.last > 0)
    fputc('\n', stderr); /* end the progress line */
  cli_input_error(c, &e);
  if (L->table) {
    /* on standard output the rows above stay: say in the table itself that
     * it stops short (an -o file is not created at all) */
    char msg[GN_ERRCTX_MSGLEN + 300];
    gn_errctx_format(&e, msg, sizeof msg);
    gn_table_comment(L->table, "incomplete: error after %ld snapshot%s: %s",
                     L->nsnap, L->nsnap == 1 ? "" : "s", msg);
  }
  return cli_exit_status(rc);
}

/* ---- cli_loop_run_jobs --------------------------------------------------
 * A ring of 2 jobs slots.  Snapshot number q (counted over the run) goes to
 * slot q % nslots.  The reading thread reads snapshot q into its slot once
 * snapshot q - nslots has been emitted, and emits in order; the workers take
 * the read snapshots in order and compute each into its slot's result. */

typedef struct {
  gn_snapshot s;
  cli_loop_pos pos;
  gn_errctx e;
  int rc;   /* the work's status */
  int done; /* the work is over */
  void *result;
} slot;

typedef struct {
  pthread_mutex_t mu;
  pthread_cond_t cv; /* any change of nread, next or a slot's done */
  slot *slots;
  long nslots;
  long nread; /* snapshots read (slots [nemit, nread) are in use) */
  long next;  /* the next snapshot a worker takes */
  int quit;
  cli_loop_work_fn work;
  void *user;
} ring;

/* What a worker thread is started with: its ring (ring or fring) and its
 * number. */
typedef struct {
  void *r;
  int worker;
} worker_arg;

/* Start `jobs` threads fn(&args[k]) on ring r; *nth of them started (all,
 * or those before the one that failed: GN_ENOMEM, the error in e). */
static int
start_workers(pthread_t *th, worker_arg *args, int jobs, void *r,
              void *(*fn)(void *), int *nth, gn_errctx *e)
{
  for (*nth = 0; *nth < jobs; ++*nth) {
    args[*nth].r = r;
    args[*nth].worker = *nth;
    if (pthread_create(&th[*nth], NULL, fn, &args[*nth]) != 0)
      return gn_error_set(e, GN_ENOMEM, NULL, 0, "cannot start a thread");
  }
  return GN_OK;
}

static void *
worker_main(void *p)
{
  worker_arg *a = p;
  ring *r = a->r;
  pthread_mutex_lock(&r->mu);
  for (;;) {
    while (!r->quit && r->next >= r->nread)
      pthread_cond_wait(&r->cv, &r->mu);
    if (r->next >= r->nread)
      break; /* quit, nothing left */
    slot *sl = &r->slots[r->next % r->nslots];
    r->next++;
    pthread_mutex_unlock(&r->mu);
    gn_errctx_clear(&sl->e);
    int rc = r->work(r->user, a->worker, &sl->s, sl->result, &sl->e);
    pthread_mutex_lock(&r->mu);
    sl->rc = rc;
    sl->done = 1;
    pthread_cond_broadcast(&r->cv);
  }
  pthread_mutex_unlock(&r->mu);
  return NULL;
}

/* The status of a work or emit error, as cli_loop_run reports it. */
static int
snap_error(int rc, const cli_loop_pos *pos, gn_errctx *e)
{
  if (!e->file[0])
    snprintf(e->file, sizeof e->file, "%s", pos->label);
  return rc == GN_EDOM ? GN_EFORMAT : rc;
}

/* Emit the snapshots before `upto` (waiting for their work): GN_OK or the
 * first error, in e. */
static int
emit_upto(cli_loop *L, ring *r, long *nemit, long upto, cli_loop_emit_fn emit,
          void *user, gn_errctx *e)
{
  while (*nemit < upto) {
    slot *sl = &r->slots[*nemit % r->nslots];
    pthread_mutex_lock(&r->mu);
    while (!sl->done)
      pthread_cond_wait(&r->cv, &r->mu);
    pthread_mutex_unlock(&r->mu);
    int rc = sl->rc;
    if (rc < 0) {
      *e = sl->e;
      return snap_error(rc, &sl->pos, e);
    }
    pieces_check(L, &sl->s, &sl->pos);
    rc = emit(user, &sl->s, &sl->pos, sl->result, e);
    if (rc < 0)
      return snap_error(rc, &sl->pos, e);
    L->nsnap++;
    ++*nemit;
    if (rc == CLI_LOOP_STOP)
      return CLI_LOOP_STOP;
  }
  return GN_OK;
}

typedef struct {
  cli_loop_work_fn work;
  cli_loop_emit_fn emit;
  void *user;
  void *result;
} serial;

static int
serial_fn(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
          gn_errctx *e)
{
  serial *z = user;
  int rc = z->work(z->user, 0, s, z->result, e);
  return rc < 0 || rc == CLI_LOOP_WHOLE
             ? rc
             : z->emit(z->user, s, pos, z->result, e);
}

/* ---- a file series on jobs threads ---------------------------------------
 * Each worker takes the next file of the series (in order), opens its own
 * reader, and reads and computes its snapshots into a queue of QSLOTS
 * slots of its own, ending with an END slot (the file's read status); the
 * calling thread takes the files in order, each from the queue of the
 * worker that took it, and emits its snapshots in order.  Files are taken
 * in increasing order, so that the worker of the next file to emit is
 * never waiting for a file that comes after it: no deadlock.  libhdf5 (a
 * serial build) is called by one thread at a time: a worker reading an
 * HDF5 file holds h5_mu around each reader call. */

enum { QSLOTS = 3 };
enum { SLOT_SNAP, SLOT_END };

typedef struct {
  int kind;
  int rc; /* SLOT_SNAP: the work's status; SLOT_END: the read's (GN_EOF) */
  gn_snapshot s;
  cli_loop_pos pos; /* pos.index set when emitted */
  gn_errctx e;
  double frac;   /* the reader's fraction of its file after this, or -1 */
  size_t merged; /* the reader's --dedup count after this */
  void *result;
} fslot;

typedef struct {
  fslot q[QSLOTS];
  long head, tail; /* slots [head, tail) filled, oldest first */
} fqueue;

typedef struct {
  pthread_mutex_t mu, h5_mu;
  pthread_cond_t cv; /* any change of next_file, owner, a queue */
  const cli_loop *L;
  int nf;
  int next_file; /* the next file a worker takes */
  int *owner;    /* per file: the worker that took it, -1 none yet */
  fqueue *qs;    /* per worker */
  int quit;
  cli_loop_work_fn work;
  void *user;
} fring;

/* Is `path` an HDF5 file (its signature at 0, 512, 1024, ... within the
 * first 64 KiB, as the format sniffer looks)?  A file that cannot be read
 * is not: its reader says why, without libhdf5. */
static int
is_hdf5(const cli_loop *L, const char *path)
{
  if (L->in.format == GN_IO_FORMAT_HDF5 || L->in.format == GN_IO_FORMAT_H5MD)
    return 1;
  if (L->in.format != GN_IO_FORMAT_AUTO)
    return 0;
  static const unsigned char magic[8]
      = { 0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n' };
  FILE *f = fopen(path, "rb");
  if (!f)
    return 0;
  unsigned char b[8];
  int yes = 0;
  for (long off = 0; off < 65536 && !yes; off = off ? 2 * off : 512)
    yes = fseek(f, off, SEEK_SET) == 0 && fread(b, 1, 8, f) == 8
          && memcmp(b, magic, 8) == 0;
  fclose(f);
  return yes;
}

/* A free slot at the tail of worker w's queue (waiting for one), or NULL
 * on quit. */
static fslot *
fslot_take(fring *r, int w)
{
  fqueue *q = &r->qs[w];
  pthread_mutex_lock(&r->mu);
  while (!r->quit && q->tail - q->head == QSLOTS)
    pthread_cond_wait(&r->cv, &r->mu);
  fslot *sl = r->quit ? NULL : &q->q[q->tail % QSLOTS];
  pthread_mutex_unlock(&r->mu);
  return sl;
}

static void
fslot_put(fring *r, int w)
{
  pthread_mutex_lock(&r->mu);
  r->qs[w].tail++;
  pthread_cond_broadcast(&r->cv);
  pthread_mutex_unlock(&r->mu);
}

/* One file on worker w, as one_file reads it. */
static void
fworker_file(fring *r, int w, int f)
{
  const cli_loop *L = r->L;
  gn_io_reader_opts in = L->in;
  in.path = L->files[f];
  if (L->contacts)
    in.path2 = L->contacts[f];
  cli_loop_pos pos = { strcmp(in.path, "-") ? in.path : "<stdin>", f, 0, 0 };
  int h5 = strcmp(in.path, "-") && is_hdf5(L, in.path);
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_reader *rd = NULL;
  if (h5)
    pthread_mutex_lock(&r->h5_mu);
  int rc = gn_io_reader_open(&rd, &in, &e);
  if (h5)
    pthread_mutex_unlock(&r->h5_mu);
  for (;;) {
    fslot *sl = fslot_take(r, w);
    if (!sl)
      break; /* quit */
    if (rc == GN_OK) {
      gn_errctx_clear(&sl->e);
      if (h5)
        pthread_mutex_lock(&r->h5_mu);
      rc = gn_io_reader_next(rd, &sl->s, &sl->e);
      if (gn_io_reader_progress(rd, &sl->frac) != GN_OK)
        sl->frac = -1;
      sl->merged = gn_io_reader_merged(rd);
      if (h5)
        pthread_mutex_unlock(&r->h5_mu);
    } else {
      sl->e = e;
      sl->frac = -1;
      sl->merged = gn_io_reader_merged(rd);
    }
    sl->pos = pos;
    if (rc == GN_OK) {
      sl->kind = SLOT_SNAP;
      gn_errctx e2;
      gn_errctx_clear(&e2);
      sl->rc = r->work(r->user, w, &sl->s, sl->result, &e2);
      if (sl->rc < 0)
        sl->e = e2;
      fslot_put(r, w);
      pos.file_index++;
      if (sl->rc < 0)
        break; /* the run ends there */
      continue;
    }
    /* the end of the file: GN_EOF or an error */
    if (rc == GN_EOF && pos.file_index == 0 && !L->allow_empty)
      rc = gn_error_set(&sl->e, GN_EFORMAT, pos.label, 0,
                        "no snapshot in the input");
    sl->kind = SLOT_END;
    sl->rc = rc;
    fslot_put(r, w);
    break;
  }
  if (h5)
    pthread_mutex_lock(&r->h5_mu);
  gn_io_reader_close(&rd);
  if (h5)
    pthread_mutex_unlock(&r->h5_mu);
}

static void *
fworker_main(void *p)
{
  worker_arg *a = p;
  fring *r = a->r;
  for (;;) {
    pthread_mutex_lock(&r->mu);
    int f = r->quit || r->next_file >= r->nf ? -1 : r->next_file++;
    if (f >= 0)
      r->owner[f] = a->worker;
    pthread_cond_broadcast(&r->cv);
    pthread_mutex_unlock(&r->mu);
    if (f < 0)
      break;
    fworker_file(r, a->worker, f);
  }
  return NULL;
}

static int
run_files(const cli_ctx *c, cli_loop *L, int jobs, size_t result_size,
          cli_loop_work_fn work, cli_loop_emit_fn emit, void *user)
{
  progress pg = progress_start(c, L);
  gn_errctx e;
  gn_errctx_clear(&e);
  fring r;
  memset(&r, 0, sizeof r);
  r.L = L;
  r.nf = L->nfiles;
  r.work = work;
  r.user = user;
  if (jobs > r.nf)
    jobs = r.nf; /* a worker per file at most */
  r.owner = malloc((size_t)r.nf * sizeof *r.owner);
  r.qs = calloc((size_t)jobs, sizeof *r.qs);
  pthread_t *th = calloc((size_t)jobs, sizeof *th);
  worker_arg *args = calloc((size_t)jobs, sizeof *args);
  int rc = GN_OK, nth = 0;
  if (!r.owner || !r.qs || !th || !args)
    rc = gn_error_set(&e, GN_ENOMEM, NULL, 0, "out of memory");
  for (int f = 0; rc == GN_OK && f < r.nf; f++)
    r.owner[f] = -1;
  for (int w = 0; rc == GN_OK && w < jobs; w++)
    for (int k = 0; k < QSLOTS; k++) {
      gn_snapshot_init(&r.qs[w].q[k].s);
      r.qs[w].q[k].result = calloc(1, result_size ? result_size : 1);
      if (!r.qs[w].q[k].result)
        rc = gn_error_set(&e, GN_ENOMEM, NULL, 0, "out of memory");
    }
  pthread_mutex_init(&r.mu, NULL);
  pthread_mutex_init(&r.h5_mu, NULL);
  pthread_cond_init(&r.cv, NULL);
  if (rc == GN_OK)
    rc = start_workers(th, args, jobs, &r, fworker_main, &nth, &e);
  L->nsnap = 0;
  for (int f = 0; rc == GN_OK && f < r.nf; f++) {
    pthread_mutex_lock(&r.mu);
    while (r.owner[f] < 0)
      pthread_cond_wait(&r.cv, &r.mu);
    fqueue *q = &r.qs[r.owner[f]];
    pthread_mutex_unlock(&r.mu);
    for (int end = 0; !end && rc == GN_OK;) {
      pthread_mutex_lock(&r.mu);
      while (q->head == q->tail)
        pthread_cond_wait(&r.cv, &r.mu);
      fslot *sl = &q->q[q->head % QSLOTS];
      pthread_mutex_unlock(&r.mu);
      if (sl->kind == SLOT_END) {
        end = 1;
        note_merged(L, &sl->pos, sl->merged);
        rc = sl->rc == GN_EOF ? GN_OK : sl->rc;
        if (rc < 0)
          e = sl->e;
      } else if (sl->rc < 0) {
        note_merged(L, &sl->pos, sl->merged);
        e = sl->e;
        rc = snap_error(sl->rc, &sl->pos, &e);
      } else {
        sl->pos.index = L->nsnap;
        gn_errctx_clear(&e);
        pieces_check(L, &sl->s, &sl->pos);
        int er = emit(user, &sl->s, &sl->pos, sl->result, &e);
        if (er >= 0) {
          L->nsnap++;
          progress_at(&pg, f, sl->frac, L->nsnap, sl->s.step);
        }
        if (er < 0 || er == CLI_LOOP_STOP) {
          note_merged(L, &sl->pos, sl->merged);
          rc = er < 0 ? snap_error(er, &sl->pos, &e) : CLI_LOOP_STOP;
        }
      }
      pthread_mutex_lock(&r.mu);
      q->head++;
      pthread_cond_broadcast(&r.cv);
      pthread_mutex_unlock(&r.mu);
    }
  }
  pthread_mutex_lock(&r.mu);
  r.quit = 1;
  pthread_cond_broadcast(&r.cv);
  pthread_mutex_unlock(&r.mu);
  for (int k = 0; k < nth; k++)
    pthread_join(th[k], NULL);
  pthread_cond_destroy(&r.cv);
  pthread_mutex_destroy(&r.h5_mu);
  pthread_mutex_destroy(&r.mu);
  for (int w = 0; r.qs && w < jobs; w++)
    for (int k = 0; k < QSLOTS; k++) {
      gn_snapshot_free(&r.qs[w].q[k].s);
      free(r.qs[w].q[k].result);
    }
  free(r.qs);
  free(r.owner);
  free(th);
  free(args);
  return loop_end(c, L, &pg, rc, &e);
}

int
cli_loop_run_jobs(const cli_ctx *c, cli_loop *L, int jobs, size_t result_size,
                  cli_loop_work_fn work, cli_loop_emit_fn emit, void *user)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  L->cmd = c->cmd;
  if (L->walls) /* one wall stream, read in step with the snapshots */
    jobs = 1;
  if (jobs > 1 && L->nfiles > 1 && !L->nomatch)
    return run_files(c, L, jobs, result_size, work, emit, user);
  if (jobs <= 1) {
    serial z = { work, emit, user, calloc(1, result_size ? result_size : 1) };
    if (!z.result) {
      cli_error(c, "out of memory");
      return CLI_EXIT_INPUT;
    }
    int st = cli_loop_run(c, L, serial_fn, &z);
    free(z.result);
    return st;
  }
  progress pg = progress_start(c, L);
  ring r;
  memset(&r, 0, sizeof r);
  r.nslots = 2L * jobs;
  r.work = work;
  r.user = user;
  r.slots = calloc((size_t)r.nslots, sizeof *r.slots);
  pthread_t *th = calloc((size_t)jobs, sizeof *th);
  worker_arg *args = calloc((size_t)jobs, sizeof *args);
  int rc = GN_OK, nth = 0;
  if (!r.slots || !th || !args)
    rc = gn_error_set(&e, GN_ENOMEM, NULL, 0, "out of memory");
  for (long k = 0; rc == GN_OK && k < r.nslots; k++) {
    gn_snapshot_init(&r.slots[k].s);
    r.slots[k].result = calloc(1, result_size ? result_size : 1);
    if (!r.slots[k].result)
      rc = gn_error_set(&e, GN_ENOMEM, NULL, 0, "out of memory");
  }
  pthread_mutex_init(&r.mu, NULL);
  pthread_cond_init(&r.cv, NULL);
  if (rc == GN_OK)
    rc = start_workers(th, args, jobs, &r, worker_main, &nth, &e);
  L->nsnap = 0;
  long nemit = 0;
  int nf = L->nfiles ? L->nfiles : 1;
  if (rc == GN_OK && L->nomatch) {
    rc = gn_error_set(&e, GN_EIO, L->nomatch, 0, "no file matches");
    nf = 0;
  }
  for (int f = 0; rc == GN_OK && f < nf; f++) {
    gn_io_reader_opts in = L->in;
    in.path = L->nfiles ? L->files[f] : "-";
    if (L->contacts)
      in.path2 = L->contacts[f];
    cli_loop_pos pos = { strcmp(in.path, "-") ? in.path : "<stdin>", f, 0, 0 };
    gn_io_reader *rd = NULL;
    rc = gn_io_reader_open(&rd, &in, &e);
    if (rc != GN_OK)
      break;
    for (;;) {
      /* the slot of snapshot nread is free once nread - nslots is out */
      rc = emit_upto(L, &r, &nemit, r.nread - r.nslots + 1, emit, user, &e);
      if (rc != GN_OK)
        break;
      slot *sl = &r.slots[r.nread % r.nslots];
      gn_errctx_clear(&e);
      rc = gn_io_reader_next(rd, &sl->s, &e);
      if (rc != GN_OK)
        break;
      pos.index = r.nread;
      sl->pos = pos;
      sl->done = 0;
      pthread_mutex_lock(&r.mu);
      r.nread++;
      pthread_cond_broadcast(&r.cv);
      pthread_mutex_unlock(&r.mu);
      pos.file_index++;
      progress_step(&pg, rd, f, r.nread, sl->s.step);
    }
    if (rc < 0 && rc != CLI_LOOP_STOP) {
      /* a read error: the snapshots before it first (an earlier error in
       * them is the one reported) */
      gn_errctx re = e;
      int r2 = emit_upto(L, &r, &nemit, r.nread, emit, user, &e);
      if (r2 == GN_OK)
        e = re;
      else
        rc = r2;
    }
    if (rc == GN_EOF && pos.file_index == 0 && !L->allow_empty) {
      int r2 = emit_upto(L, &r, &nemit, r.nread, emit, user, &e);
      rc = r2 != GN_OK ? r2
                       : gn_error_set(&e, GN_EFORMAT, pos.label, 0,
                                      "no snapshot in the input");
    }
    size_t merged = gn_io_reader_merged(rd);
    if (merged && L->table && rc == GN_EOF) {
      /* the note after the rows of its file */
      rc = emit_upto(L, &r, &nemit, r.nread, emit, user, &e);
      rc = rc == GN_OK ? GN_EOF : rc;
    }
    if (rc == CLI_LOOP_STOP)
      L->merged += merged; /* counted, no note */
    else
      note_merged(L, &pos, merged);
    gn_io_reader_close(&rd);
    if (rc == GN_EOF)
      rc = GN_OK;
  }
  if (rc == GN_OK)
    rc = emit_upto(L, &r, &nemit, r.nread, emit, user, &e);
  pthread_mutex_lock(&r.mu);
  r.quit = 1;
  r.next = r.nread; /* what is not taken is dropped */
  pthread_cond_broadcast(&r.cv);
  pthread_mutex_unlock(&r.mu);
  for (int k = 0; k < nth; k++)
    pthread_join(th[k], NULL);
  pthread_cond_destroy(&r.cv);
  pthread_mutex_destroy(&r.mu);
  for (long k = 0; r.slots && k < r.nslots; k++) {
    gn_snapshot_free(&r.slots[k].s);
    free(r.slots[k].result);
  }
  free(r.slots);
  free(th);
  free(args);
  return loop_end(c, L, &pg, rc, &e);
}
