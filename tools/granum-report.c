/* granum-report.c -- `granum report`: from DEM dumps (or granum state
 * tables) to one directory holding the tables, gnuplot charts (SVG and PNG)
 * and a self-contained page (index.html, or index.md).
 *
 * The report runs granum's own subcommands (state, poly, jam, fit, polar,
 * moduli) as child processes of this very program, so that every table in
 * the directory is the table that command prints, with its provenance
 * lines, and can be re-made by hand from the command line the page shows.
 * It then reads the tables back (gn_table reader) to print their numbers
 * on the page: every number on the page is a cell of a named table
 * (data-table, data-col, data-row attributes), which the tests check.
 * No physics here: each number's equation is in man/granum-report.1.
 *
 * The directory appears under its name only when complete: everything is
 * written into a temporary sibling directory, which replaces DIR at the
 * end (the output rule of granum(1)). */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <granum/gn_common.h>

#include <zlib.h>

#include "cli.h"

extern char **environ;

/* ---- sections ------------------------------------------------------------ */
enum {
  SEC_READ = 1 << 0,
  SEC_STATE = 1 << 1,
  SEC_THEORY = 1 << 2,
  SEC_POLAR = 1 << 3,
  SEC_PDF = 1 << 4,
  SEC_MODEL = 1 << 5,
  SEC_CG = 1 << 6,
  SEC_SIZES = 1 << 7,
  SEC_ALL = (1 << 8) - 1
};
static const struct {
  const char *name;
  int bit;
} section_names[] = {
  { "read", SEC_READ },   { "state", SEC_STATE }, { "theory", SEC_THEORY },
  { "polar", SEC_POLAR }, { "pdf", SEC_PDF },     { "sizes", SEC_SIZES },
  { "cg", SEC_CG },       { "model", SEC_MODEL }, { NULL, 0 }
};

enum { FMT_HTML, FMT_MD };

/* ---- a table read back whole (the report's tables are small) -------------
 * Cells are kept as text: some tables have word columns (granum polar
 * fit's quantity and method); numbers are read (decimal only) when asked.
 * '#' lines and blank lines (block separators) are skipped; the first
 * other line names the columns. */
typedef struct {
  size_t ncols, nrows;
  char **names;
  char **cells; /* nrows x ncols, each into text */
  char *text;   /* the data, NUL-separated */
} table;

static void
table_free(table *t)
{
  free(t->names);
  free(t->cells);
  free(t->text);
  memset(t, 0, sizeof *t);
}

/* Split line (modified in place) at TABs into at most max fields. */
static size_t
split_tabs(char *line, char **f, size_t max)
{
  size_t n = 0;
  char *p = line;
  for (;;) {
    if (n < max)
      f[n] = p;
    n++;
    char *tab = strchr(p, '\t');
    if (!tab)
      break;
    *tab = '\0';
    p = tab + 1;
  }
  return n;
}

/* Read the whole table at path; 0 on success (a table with no data row is
 * a success with nrows = 0), -1 otherwise (no file, no line of names, a
 * row with another number of fields). */
static int
table_load(const char *path, table *t)
{
  memset(t, 0, sizeof *t);
  FILE *fp = fopen(path, "r");
  if (!fp)
    return -1;
  /* the whole file: the tables of a report are small */
  size_t cap = 0, len = 0;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, fp)) > 0) {
    if (len + n + 2 > cap) {
      size_t nc = cap ? 2 * cap : 65536;
      while (nc < len + n + 2)
        nc *= 2;
      char *nt = realloc(t->text, nc);
      if (!nt) {
        fclose(fp);
        table_free(t);
        return -1;
      }
      t->text = nt;
      cap = nc;
    }
    memcpy(t->text + len, buf, n);
    len += n;
  }
  int err = ferror(fp);
  fclose(fp);
  if (err || !t->text) {
    table_free(t);
    return -1;
  }
  t->text[len] = '\0';
  size_t rowcap = 0;
  char *line = t->text;
  while (*line) {
    char *nl = strchr(line, '\n');
    char *next = nl ? nl + 1 : line + strlen(line);
    if (nl)
      *nl = '\0';
    if (line[0] == '#' || line[0] == '\0') {
      line = next;
      continue;
    }
    if (!t->names) {
      size_t nf = 1;
      for (const char *q = line; *q; q++)
        nf += *q == '\t';
      t->names = malloc(nf * sizeof *t->names);
      if (!t->names) {
        table_free(t);
        return -1;
      }
      t->ncols = split_tabs(line, t->names, nf);
    } else {
      if (t->nrows == rowcap) {
        size_t nc = rowcap ? 2 * rowcap : 64;
        char **ncells = realloc(t->cells, nc * t->ncols * sizeof *ncells);
        if (!ncells) {
          table_free(t);
          return -1;
        }
        t->cells = ncells;
        rowcap = nc;
      }
      if (split_tabs(line, t->cells + t->nrows * t->ncols, t->ncols)
          != t->ncols) {
        table_free(t);
        return -1;
      }
      t->nrows++;
    }
    line = next;
  }
  if (!t->names) {
    table_free(t);
    return -1;
  }
  return 0;
}

static long
table_col(const table *t, const char *name)
{
  for (size_t k = 0; k < t->ncols; k++)
    if (strcmp(t->names[k], name) == 0)
      return (long)k;
  return -1;
}

/* The cell's text, or NULL without such a column or row. */
static const char *
table_str(const table *t, size_t row, const char *name)
{
  long k = table_col(t, name);
  if (k < 0 || row >= t->nrows)
    return NULL;
  return t->cells[row * t->ncols + (size_t)k];
}

/* The cell as a number (NaN when missing or not a decimal number:
 * cli_parse_double refuses strtod's hexadecimal forms, as every reader). */
static double
table_get(const table *t, size_t row, const char *name)
{
  const char *s = table_str(t, row, name);
  double v;
  return s && cli_parse_double(s, &v) == 0 ? v : NAN;
}

/* The number of snapshot blocks of a table with a step column (gnuplot's
 * `index` counts them from 0). */
static size_t
count_blocks(const table *t)
{
  size_t n = 0;
  for (size_t i = 0; i < t->nrows; i++)
    if (i == 0 || table_get(t, i, "step") != table_get(t, i - 1, "step"))
      n++;
  return n ? n : 1;
}

/* ---- the report's state ----------------------------------------------------
 */
typedef struct {
  cli_ctx c;
  /* options */
  const char *outdir;
  int sections;
  int from_state;
  const char *theory; /* "kumar2014:iso" ... or "none" */
  const char *mu, *k, *axis, *title, *w_opt;
  const char *in_format, *map, *preset;
  const char *cg_width; /* --cg-width as given, or NULL */
  int cg_axis;          /* --cg-axis: 0, 1, 2, or -1 (default) */
  /* the options of granum state passed through (NULL / 0: not given) */
  const char *cmin, *normal, *region, *weight, *volume, *gravity;
  int single_pass, external;
  const char *walls_keys; /* --walls-keys, to every command reading dumps */
  char *walls;            /* --walls, absolute (the children run in DIR) */
  const char *user_walls; /* --walls as given */
  int ncontacts;          /* --contacts, repeated for a series */
  char **contacts;        /* as the children see them (absolute) */
  const char *const *user_contacts; /* as given (for the page) */
  int dedup;    /* --dedup, passed to the commands that read dumps */
  int format;   /* FMT_HTML | FMT_MD */
  int progress; /* 0, 1 (--progress) or CLI_PROGRESS_AUTO (a terminal) */
  int nfiles;
  char **files;         /* the inputs as the children see them (absolute) */
  char **user_files;    /* the inputs as given (for the page) */
  cli_loop L;           /* the inputs expanded and paired (series) */
  char *first_dump;     /* the first particle file and its contact file, */
  char *first_contacts; /* absolute (poly --dump reads one snapshot) */
  /* an input "-": where its data begin on fd 0, a regular file (stdin
   * itself, or stdin copied into an unlinked file), rewound there before
   * each reading of it; -1: no input from stdin */
  off_t stdin_at;
  /* run time */
  char self[PATH_MAX];
  char tmp[PATH_MAX]; /* the directory being written */
  char logpath[PATH_MAX];
  int have_gnuplot;
  long total_contacts; /* the contacts of all snapshots (state.tsv) */
  FILE *page;
  int nfigures;
  /* progress: stage k of n since t0; the width of the last line */
  int stage, nstages, pwidth;
  double t0;
} report;

/* "\rgranum report: 3/9 theory (22% done, 1.4 s)": the stage that begins,
 * the fraction of the stages done and the time so far, on stderr (a
 * terminal, or --progress). */
static void
progress(report *R, const char *stage)
{
  if (!R->progress)
    return;
  R->stage++;
  char line[160];
  int n = snprintf(line, sizeof line,
                   "granum report: %d/%d %s (%.0f%% done, "
                   "%.1f s)",
                   R->stage, R->nstages, stage,
                   100.0 * (R->stage - 1) / (R->nstages ? R->nstages : 1),
                   cli_now() - R->t0);
  cli_progress_line(line, n, &R->pwidth);
}

/* End the progress line: ", done" on success, else only the line (the
 * error message follows on its own line). */
static void
progress_end(report *R, int ok)
{
  if (!R->progress || !R->pwidth)
    return;
  if (ok) {
    int n = fprintf(stderr, "\rgranum report: %d stages, done in %.1f s",
                    R->nstages, cli_now() - R->t0);
    fprintf(stderr, "%*s", R->pwidth > n - 1 ? R->pwidth - n + 1 : 0, "");
  }
  fputc('\n', stderr);
  R->pwidth = 0;
}

/* path = R->tmp/name */
static void
in_dir(const report *R, char *path, size_t len, const char *name)
{
  int n = snprintf(path, len, "%s/%s", R->tmp, name);
  if (n < 0 || (size_t)n >= len)
    path[0] = '\0'; /* too long: every open of "" fails, and says so */
}

/* A growable argv (any number of input files and --contacts).  Out of
 * memory, it stops growing and says so: run() then refuses it. */
typedef struct {
  char **a;
  int n, cap, oom;
} args;

static void
arg(args *A, const char *s)
{
  if (A->n + 2 > A->cap) {
    int nc = A->cap ? 2 * A->cap : 32;
    char **na = realloc(A->a, (size_t)nc * sizeof *na);
    if (!na) {
      A->oom = 1;
      return;
    }
    A->a = na;
    A->cap = nc;
  }
  A->a[A->n++] = (char *)s;
  A->a[A->n] = NULL;
}

static void
args_free(args *A)
{
  free(A->a);
  memset(A, 0, sizeof *A);
}

/* ---- signals --------------------------------------------------------------
 * SIGINT, SIGTERM and SIGHUP (those not ignored at the start: nohup) are
 * held -- blocked in this process, not in the children -- from the
 * moment the temporary directory exists until it has replaced DIR.  A
 * child runs with the signals as they were, so that it is stopped by them
 * and removes its own temporary files (granum.c's handler); run() waits
 * for the child and for these signals at once (sigtimedwait), hands a
 * signal on to the child, removes the temporary directory and then lets
 * the signal go: granum.c's handler (gn_tempfiles_unlink, then the
 * default action) ends the process, so the shell sees 128 + N.  A signal
 * that comes while no child runs waits for the next run() or for the
 * check before DIR is replaced.  The directory is removed outside any
 * signal handler: nftw and remove are not async-signal-safe.  Blocking
 * holds a signal only in this thread: a thread a library started before
 * main (OpenBLAS's workers, when LAPACKE is linked rather than loaded
 * lazily) takes a process-directed signal it does not block, so while
 * they are held the signals also have a handler that only notes them
 * (stop_noted), which the waits read besides sigtimedwait. */
static sigset_t stop_sigs;  /* the signals that stop the report */
static sigset_t wait_sigs;  /* those and SIGCHLD */
static sigset_t saved_mask; /* the mask before signals_hold */
static int sigs_held;
static volatile sig_atomic_t stop_noted; /* a signal taken by another thread */
static struct sigaction saved_act[3];    /* SIGINT, SIGTERM, SIGHUP's before */
static const int stop_list[3] = { SIGINT, SIGTERM, SIGHUP };

static void
note_stop(int sig)
{
  stop_noted = sig;
}

/* The stop signal that came (sigtimedwait with timeout `wait`, or noted
 * by another thread), or 0. */
static int
stop_signal(const sigset_t *set, const struct timespec *wait)
{
  int sig = sigtimedwait(set, NULL, wait);
  if (sig <= 0 && stop_noted)
    sig = stop_noted;
  return sig;
}

static void rm_tree(const char *dir);

static void
signals_hold(void)
{
  sigemptyset(&stop_sigs);
  for (size_t k = 0; k < 3; k++)
    if (sigaction(stop_list[k], NULL, &saved_act[k]) == 0
        && saved_act[k].sa_handler != SIG_IGN)
      sigaddset(&stop_sigs, stop_list[k]);
  wait_sigs = stop_sigs;
  sigaddset(&wait_sigs, SIGCHLD);
  sigs_held = sigprocmask(SIG_BLOCK, &wait_sigs, &saved_mask) == 0;
  if (sigs_held) {
    struct sigaction a;
    memset(&a, 0, sizeof a);
    a.sa_handler = note_stop;
    sigemptyset(&a.sa_mask);
    for (size_t k = 0; k < 3; k++)
      if (sigismember(&stop_sigs, stop_list[k]) == 1)
        sigaction(stop_list[k], &a, NULL);
  }
}

static void
signals_release(void)
{
  if (sigs_held) {
    for (size_t k = 0; k < 3; k++)
      if (sigismember(&stop_sigs, stop_list[k]) == 1)
        sigaction(stop_list[k], &saved_act[k], NULL);
    sigprocmask(SIG_SETMASK, &saved_mask, NULL);
  }
  sigs_held = 0;
}

/* Stop on signal sig: the temporary directory removed, then the signal
 * delivered (it ends the process). */
static void gp_kill(void);

static void
stop_on(const report *R, int sig)
{
  gp_kill();
  if (R->tmp[0])
    rm_tree(R->tmp);
  /* pending in this thread, where it is held (also when another thread
   * noted it), until signals_release restores its action */
  raise(sig);
  signals_release();
  _exit(128 + sig); /* not reached: the signal's action ends the process */
}

/* Stop if one of the signals came (called between the steps). */
static void
stop_if_signalled(const report *R)
{
  if (!sigs_held)
    return;
  struct timespec now = { 0, 0 };
  int sig = stop_signal(&stop_sigs, &now);
  if (sig > 0)
    stop_on(R, sig);
}

/* Every command of a report reads its input anew: an input "-" that is
 * not a regular file (a pipe) is copied first into a file beside DIR,
 * unlinked at once (nothing left behind, on a signal neither), that
 * becomes fd 0; R->stdin_at where the data begin.  0, or -1 after an
 * error said. */
static int
stdin_keep(report *R)
{
  struct stat sb;
  off_t at = lseek(STDIN_FILENO, 0, SEEK_CUR);
  if (fstat(STDIN_FILENO, &sb) == 0 && S_ISREG(sb.st_mode) && at >= 0) {
    R->stdin_at = at;
    return 0;
  }
  char name[PATH_MAX];
  if (snprintf(name, sizeof name, "%s.stdin.XXXXXX", R->outdir)
      >= (int)sizeof name) {
    cli_error(&R->c, "%s: name too long", R->outdir);
    return -1;
  }
  int fd = mkstemp(name);
  if (fd < 0) {
    cli_error(&R->c,
              "%s: cannot make a file beside it for the standard "
              "input: %s",
              R->outdir, strerror(errno));
    return -1;
  }
  unlink(name);
  static char buf[1 << 16];
  for (;;) {
    ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0) {
      cli_error(&R->c, "<stdin>: read error: %s", strerror(errno));
      close(fd);
      return -1;
    }
    if (n == 0)
      break;
    for (ssize_t w = 0; w < n;) {
      ssize_t k = write(fd, buf + w, (size_t)(n - w));
      if (k < 0 && errno == EINTR)
        continue;
      if (k < 0) {
        cli_error(&R->c, "%s: the copy of the standard input beside it: %s",
                  R->outdir, strerror(errno));
        close(fd);
        return -1;
      }
      w += k;
    }
  }
  if (dup2(fd, STDIN_FILENO) < 0) {
    cli_error(&R->c, "<stdin>: %s", strerror(errno));
    close(fd);
    return -1;
  }
  close(fd);
  R->stdin_at = 0;
  return 0;
}

/* Before a reading of the input "-": back to where its data begin. */
static void
stdin_rewind(const report *R)
{
  if (R->stdin_at >= 0)
    lseek(STDIN_FILENO, R->stdin_at, SEEK_SET);
}

/* Run A (A->a[0] = the program, found in PATH unless it holds a '/') with
 * stdout to /dev/null (or to `out` when given, relative to the report
 * directory) and stderr appended to the report's log; returns the exit
 * status, or -1 when the program could not be started.  A is freed. */
static int
run(const report *R, const char *out, args *A)
{
  if (A->oom || !A->a) {
    args_free(A);
    return -1;
  }
  char *const *argv = A->a;
  posix_spawn_file_actions_t fa;
  if (posix_spawn_file_actions_init(&fa) != 0) {
    args_free(A);
    return -1;
  }
  posix_spawnattr_t at;
  if (posix_spawnattr_init(&at) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    args_free(A);
    return -1;
  }
  if (sigs_held) {
    posix_spawnattr_setsigmask(&at, &saved_mask);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK);
  }
  char outpath[PATH_MAX];
  if (out)
    in_dir(R, outpath, sizeof outpath, out);
  posix_spawn_file_actions_addopen(&fa, 1, out ? outpath : "/dev/null",
                                   O_WRONLY | O_CREAT | O_TRUNC, 0666);
  posix_spawn_file_actions_addopen(&fa, 2, R->logpath,
                                   O_WRONLY | O_CREAT | O_APPEND, 0666);
  posix_spawn_file_actions_addchdir_np(&fa, R->tmp);
  /* the log says what ran */
  FILE *log = fopen(R->logpath, "a");
  if (log) {
    fputs("$", log);
    for (int i = 0; argv[i]; i++)
      fprintf(log, " %s", argv[i]);
    fputc('\n', log);
    fclose(log);
  }
  stdin_rewind(R);
  pid_t pid;
  int rc = strchr(argv[0], '/')
               ? posix_spawn(&pid, argv[0], &fa, &at, argv, environ)
               : posix_spawnp(&pid, argv[0], &fa, &at, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  args_free(A);
  if (rc != 0)
    return -1;
  int ws = 0;
  for (;;) {
    pid_t w = waitpid(pid, &ws, sigs_held ? WNOHANG : 0);
    if (w == pid)
      break;
    if (w < 0 && errno != EINTR)
      return -1;
    if (!sigs_held)
      continue;
    /* SIGCHLD wakes this at once; the second is a safety net */
    struct timespec tick = { 0, 100000000 };
    int sig = stop_signal(&wait_sigs, &tick);
    if (sig > 0 && sig != SIGCHLD) {
      kill(pid, sig);
      while (waitpid(pid, &ws, 0) < 0 && errno == EINTR)
        ;
      stop_on(R, sig);
    }
  }
  /* a signal to the whole process group (a terminal's ^C) ended the
   * child and is pending here too */
  stop_if_signalled(R);
  if (WIFEXITED(ws))
    return WEXITSTATUS(ws) == 127 ? -1 : WEXITSTATUS(ws);
  return 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
}

/* ---- one gnuplot for the report -----------------------------------------
 * The charts are made by one gnuplot process, started where the report
 * begins and fed each chart's script through its standard input (`load
 * 'NAME.gp'`); after each script it prints a line with GPVAL_ERRNO (0 when
 * the script ran without an error) on its standard output, which the
 * report reads; its stderr goes to the log.  One process instead of one a
 * chart: report.sh's 156 gnuplot processes (cairo, pango and fontconfig
 * started each time) took 8.4 s of CPU, 58 ms a chart; a chart in a
 * running gnuplot takes 28 ms.  Before each script `reset session`
 * forgets the last one's settings and an empty page on the svg terminal
 * (`clear`, to /dev/null) resets that terminal's stroke state, so that
 * every SVG and PNG is byte for byte the one a fresh `gnuplot NAME.gp`
 * writes.  Its standard input is a socket, written with MSG_NOSIGNAL: a
 * gnuplot that died is an error return, not a SIGPIPE. */
static struct {
  pid_t pid; /* 0: not running */
  int in;    /* its standard input */
  int out;   /* its standard output */
} gplot = { 0, -1, -1 };

/* Stop it: end of input, then wait (a signal's stop: SIGTERM first). */
static void
gp_end(int term)
{
  if (gplot.in >= 0)
    close(gplot.in);
  if (gplot.out >= 0)
    close(gplot.out);
  gplot.in = gplot.out = -1;
  if (gplot.pid > 0) {
    if (term)
      kill(gplot.pid, SIGTERM);
    while (waitpid(gplot.pid, NULL, 0) < 0 && errno == EINTR)
      ;
  }
  gplot.pid = 0;
}

static void
gp_kill(void)
{
  gp_end(1);
}

/* Send the commands S to it: 0, or -1 when it is gone. */
static int
gp_send(const char *s)
{
  size_t n = strlen(s);
  while (n > 0 && gplot.in >= 0) {
    ssize_t k = send(gplot.in, s, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR)
      continue;
    if (k < 0)
      return -1;
    s += k;
    n -= (size_t)k;
  }
  return gplot.in >= 0 ? 0 : -1;
}

/* Wait for its line "granum-gnuplot N" and return N (GPVAL_ERRNO), or -1
 * when it ended first; a stop signal meanwhile stops the report (and it). */
static int
gp_reply(const report *R)
{
  char line[256];
  size_t len = 0;
  for (;;) {
    struct pollfd pf = { gplot.out, POLLIN, 0 };
    int pr = poll(&pf, 1, sigs_held ? 100 : -1);
    if (sigs_held) {
      struct timespec now = { 0, 0 };
      int sig = stop_signal(&stop_sigs, &now);
      if (sig > 0)
        stop_on(R, sig);
    }
    if (pr < 0 && errno != EINTR)
      return -1;
    if (pr <= 0)
      continue;
    char c;
    ssize_t k = read(gplot.out, &c, 1);
    if (k < 0 && errno == EINTR)
      continue;
    if (k <= 0)
      return -1;
    if (c != '\n') {
      if (len < sizeof line - 1)
        line[len++] = c;
      continue;
    }
    line[len] = '\0';
    len = 0;
    int n;
    if (sscanf(line, "granum-gnuplot %d", &n) == 1)
      return n;
  }
}

/* Start it in the directory being written: 0 when it answers. */
static int
gp_start(const report *R)
{
  int in[2], out[2];
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, in) != 0)
    return -1;
  if (pipe2(out, O_CLOEXEC) != 0) {
    close(in[0]);
    close(in[1]);
    return -1;
  }
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  int rc = posix_spawn_file_actions_init(&fa);
  if (rc == 0 && (rc = posix_spawnattr_init(&at)) != 0)
    posix_spawn_file_actions_destroy(&fa);
  if (rc == 0) {
    if (sigs_held) {
      posix_spawnattr_setsigmask(&at, &saved_mask);
      posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK);
    }
    posix_spawn_file_actions_adddup2(&fa, in[1], 0);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addopen(&fa, 2, R->logpath,
                                     O_WRONLY | O_CREAT | O_APPEND, 0666);
    posix_spawn_file_actions_addchdir_np(&fa, R->tmp);
    FILE *log = fopen(R->logpath, "a");
    if (log) {
      fputs("$ gnuplot (the charts' scripts on its standard input)\n", log);
      fclose(log);
    }
    char *argv[] = { "gnuplot", NULL };
    rc = posix_spawnp(&gplot.pid, "gnuplot", &fa, &at, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&at);
  }
  close(in[1]);
  close(out[1]);
  gplot.in = in[0];
  gplot.out = out[0];
  if (rc != 0) {
    gplot.pid = 0;
    gp_end(0);
    return -1;
  }
  if (gp_send("set print '-'\nprint 'granum-gnuplot 0'\n") != 0
      || gp_reply(R) != 0) {
    gp_end(1);
    return -1;
  }
  return 0;
}

/* Run the chart script NAME.gp in it: 0 when it ran without an error. */
static int
gp_load(const report *R, const char *name)
{
  FILE *log = fopen(R->logpath, "a");
  if (log) {
    fprintf(log, "gnuplot> load '%s.gp'\n", name);
    fclose(log);
  }
  char cmd[512];
  snprintf(cmd, sizeof cmd,
           "unset output\n"
           "reset session\n"
           "reset errors\n"
           "set terminal svg\n"
           "set output '/dev/null'\n"
           "clear\n"
           "unset output\n"
           "load '%s.gp'\n"
           "print sprintf('granum-gnuplot %%d', GPVAL_ERRNO)\n",
           name);
  if (gp_send(cmd) != 0)
    return -1;
  return gp_reply(R) == 0 ? 0 : -1;
}

static void
args_granum(const report *R, args *A, const char *cmd)
{
  A->n = 0;
  A->oom = 0;
  arg(A, R->self);
  arg(A, cmd);
}

/* The end of an args_add/args_cmd list: a pointer, not a bare NULL that may
 * be an int in a variadic call. */
#define END ((const char *)NULL)

/* Append the strings up to END. */
static void
args_add(args *A, ...)
{
  va_list ap;
  va_start(ap, A);
  for (const char *s; (s = va_arg(ap, const char *)) != NULL;)
    arg(A, s);
  va_end(ap);
}

/* Start A as `granum CMD` followed by the strings up to a NULL. */
static void
args_cmd(const report *R, args *A, const char *cmd, ...)
{
  args_granum(R, A, cmd);
  va_list ap;
  va_start(ap, cmd);
  for (const char *s; (s = va_arg(ap, const char *)) != NULL;)
    arg(A, s);
  va_end(ap);
}

/* Append "OPT VALUE" when the value was given. */
static void
arg_opt(args *A, const char *opt, const char *value)
{
  if (value) {
    arg(A, opt);
    arg(A, value);
  }
}

/* The reader options and the input files, for the commands that read dumps. */
static void
args_input(const report *R, args *A)
{
  arg_opt(A, "-F", R->in_format);
  for (int i = 0; i < R->ncontacts; i++)
    arg_opt(A, "--contacts", R->contacts[i]);
  arg_opt(A, "--map", R->map);
  arg_opt(A, "--preset", R->preset);
  if (R->dedup)
    arg(A, "--dedup");
  arg_opt(A, "--walls", R->walls);
  arg_opt(A, "--walls-keys", R->walls_keys);
}

/* The contact options of granum state that granum polar shares: the
 * normal (every mode), the rattler rule (sizes). */
static void
args_polar(const report *R, args *A, int sizes)
{
  arg_opt(A, "--normal", R->normal);
  if (sizes) {
    arg_opt(A, "--cmin", R->cmin);
    if (R->single_pass)
      arg(A, "--single-pass");
  }
}

static void
args_files(const report *R, args *A)
{
  for (int i = 0; i < R->nfiles; i++)
    arg(A, R->files[i]);
}

/* Does this granum have the subcommand? (a later module may be absent) */
static int
has_command(const report *R, const char *cmd)
{
  args A = { 0 };
  args_granum(R, &A, cmd);
  arg(&A, "--help");
  return run(R, NULL, &A) == 0;
}

/* The path of this program, so that the children are the same granum. */
static int
find_self(report *R, const char *argv0)
{
  ssize_t n = readlink("/proc/self/exe", R->self, sizeof R->self - 1);
  if (n > 0) {
    R->self[n] = '\0';
    return 0;
  }
  const char *env = getenv("GRANUM");
  snprintf(R->self, sizeof R->self, "%s", env ? env : argv0);
  return 0;
}

/* ---- the page ---------------------------------------------------------------
 * HTML or Markdown through the same few calls. */
static void
put_text(const report *R, const char *s)
{
  /* HTML-escape; Markdown: as is */
  for (; *s; s++) {
    if (R->format == FMT_HTML && (*s == '<' || *s == '>' || *s == '&')) {
      fputs(*s == '<' ? "&lt;" : *s == '>' ? "&gt;" : "&amp;", R->page);
    } else {
      fputc(*s, R->page);
    }
  }
}

static void
heading(const report *R, const char *id, const char *title)
{
  if (R->format == FMT_HTML) {
    fprintf(R->page, "<h2 id=\"%s\">", id);
    put_text(R, title);
    fputs("</h2>\n", R->page);
  } else {
    fputs("\n## ", R->page);
    put_text(R, title);
    fputs("\n\n", R->page);
  }
}

static void
para(const report *R, const char *fmt, ...)
{
  char buf[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fputs(R->format == FMT_HTML ? "<p>" : "", R->page);
  put_text(R, buf);
  fputs(R->format == FMT_HTML ? "</p>\n" : "\n\n", R->page);
}

/* A line saying why a section or a part of it is missing. */
static void
missing(const report *R, const char *fmt, ...)
{
  char buf[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  fputs(R->format == FMT_HTML ? "<p class=\"missing\">Not shown: "
                              : "*Not shown:* ",
        R->page);
  put_text(R, buf);
  fputs(R->format == FMT_HTML ? "</p>\n" : "\n\n", R->page);
}

/* granum state's notes and warnings about the whole table -- the "# note:"
 * and "# warning:" lines at its end (a box not periodic along some axis,
 * flag 256: nu, C and the stress are box averages; every particle a
 * rattler, flag 32) -- repeated on the page, the warnings on stderr too:
 * the state command's own stderr goes to
 * report.log, and a state table given with --from-state keeps its notes
 * in its text.  Without this a bed's nu of 0.15 (box average) stood on the
 * page as its volume fraction with no word. */
static void
state_notes(const report *R)
{
  char path[PATH_MAX];
  in_dir(R, path, sizeof path, "state.tsv");
  FILE *fp = fopen(path, "r");
  if (!fp)
    return;
  char line[4096];
  int bol = 1; /* line holds the beginning of a line of the file */
  while (fgets(line, sizeof line, fp)) {
    size_t len = strlen(line);
    int whole = len > 0 && line[len - 1] == '\n';
    /* granum state's '# warning:' lines (what it warned of on stderr) and
     * '# note:' lines (what a reader of the numbers should know, and the
     * expected cases: granum(1) TABLES): the page has both, stderr the
     * warnings */
    int warn = bol && strncmp(line, "# warning: ", 11) == 0;
    if (warn || (bol && strncmp(line, "# note: ", 8) == 0)) {
      const char *text = line + (warn ? 11 : 8);
      if (whole)
        line[--len] = '\0';
      if (warn)
        fprintf(stderr, "granum report: warning: state.tsv: %s%s\n", text,
                whole ? "" : " ...");
      /* the options the notes advise (--cmin, --single-pass, --region,
       * --volume) are the report's too: it passes them to granum state */
      int advice = strstr(text, " --") != NULL && !R->from_state;
      para(R, "%s (granum state, state.tsv): %s%s%s", warn ? "Warning" : "Note",
           text, whole ? "" : " ...",
           advice ? " Those options are granum report's too: it passes "
                    "them to granum state (granum-report(1), State)."
                  : "");
    }
    bol = whole;
  }
  fclose(fp);
}

/* The number as the page prints it: 6 significant digits (the tables keep
 * every digit). */
static void
fmt_num(char *buf, size_t len, double v)
{
  if (isnan(v))
    snprintf(buf, len, "nan");
  else
    snprintf(buf, len, "%.6g", v);
}

/* A table of numbers on the page: rows of (label, symbol, the cells). */
static void
numbers_begin(const report *R, const char *const *heads, int nh)
{
  if (R->format == FMT_HTML) {
    fputs("<table class=\"num\"><thead><tr>", R->page);
    for (int i = 0; i < nh; i++) {
      fputs("<th>", R->page);
      put_text(R, heads[i]);
      fputs("</th>", R->page);
    }
    fputs("</tr></thead><tbody>\n", R->page);
  } else {
    fputs("|", R->page);
    for (int i = 0; i < nh; i++) {
      fputc(' ', R->page);
      put_text(R, heads[i]);
      fputs(" |", R->page);
    }
    fputs("\n|", R->page);
    for (int i = 0; i < nh; i++)
      fputs(" --- |", R->page);
    fputc('\n', R->page);
  }
}

static void
row_begin(const report *R, const char *label)
{
  fputs(R->format == FMT_HTML ? "<tr><td>" : "| ", R->page);
  put_text(R, label);
  fputs(R->format == FMT_HTML ? "</td>" : " |", R->page);
}

static void
cell_text(const report *R, const char *s)
{
  fputs(R->format == FMT_HTML ? "<td>" : " ", R->page);
  put_text(R, s);
  fputs(R->format == FMT_HTML ? "</td>" : " |", R->page);
}

/* A cell holding table `tab`'s value of column `col` at row `row` (0-based
 * among the data rows); the attributes name the source. */
static void
cell_num(const report *R, const char *tabname, const table *t, size_t row,
         const char *col)
{
  char buf[64];
  double v = table_get(t, row, col);
  fmt_num(buf, sizeof buf, v);
  if (R->format == FMT_HTML)
    fprintf(R->page,
            "<td class=\"n\" data-table=\"%s\" data-col=\"%s\" "
            "data-row=\"%zu\">%s</td>",
            tabname, col, row, buf);
  else
    fprintf(R->page, " %s |", buf);
}

static void
row_end(const report *R)
{
  fputs(R->format == FMT_HTML ? "</tr>\n" : "\n", R->page);
}

static void
numbers_end(const report *R)
{
  fputs(R->format == FMT_HTML ? "</tbody></table>\n" : "\n", R->page);
}

/* A quantity of a table: its label on the page and its column. */
typedef struct {
  const char *label, *col;
} quantity;

/* A table of the values of the columns q (up to a NULL label; those t
 * lacks left out) in t's first and last rows: quantity, the column under
 * the head col_head, first, last; file names t for the values' links. */
static void
first_last(const report *R, const char *col_head, const char *file,
           const table *t, const quantity *q)
{
  const char *const heads[]
      = { "quantity", col_head, "first snapshot", "last snapshot" };
  numbers_begin(R, heads, 4);
  size_t last = t->nrows ? t->nrows - 1 : 0;
  for (; q->label; q++) {
    if (table_col(t, q->col) < 0)
      continue;
    row_begin(R, q->label);
    cell_text(R, q->col);
    cell_num(R, file, t, 0, q->col);
    cell_num(R, file, t, last, q->col);
    row_end(R);
  }
  numbers_end(R);
}

/* A link to a table of the directory. */
static void
link_table(const report *R, const char *name, const char *what)
{
  if (R->format == FMT_HTML) {
    fprintf(R->page, "<p class=\"tab\">Table: <a href=\"%s\">%s</a> — ", name,
            name);
    put_text(R, what);
    fputs("</p>\n", R->page);
  } else {
    fprintf(R->page, "Table: [%s](%s) — ", name, name);
    put_text(R, what);
    fputs("\n\n", R->page);
  }
}

/* ---- charts
 * ------------------------------------------------------------------- One
 * gnuplot script per chart, NAME.gp in the directory, written by the caller's
 * body (plot commands over the directory's tables) between a preamble that sets
 * the SVG terminal and a tail that re-plots to PNG. The key goes below the plot
 * (gnuplot drops a key that does not fit inside); every curve has its own
 * colour and point or dash type. */
typedef struct {
  FILE *fp;
  char name[64];
} chart;

static int
chart_begin(report *R, chart *ch, const char *name, const char *xlabel,
            const char *ylabel)
{
  char path[PATH_MAX];
  snprintf(ch->name, sizeof ch->name, "%s", name);
  char gp[96];
  snprintf(gp, sizeof gp, "%s.gp", name);
  in_dir(R, path, sizeof path, gp);
  ch->fp = fopen(path, "w");
  if (!ch->fp)
    return -1;
  fprintf(ch->fp,
          "# %s.gp -- a chart of granum report (gnuplot %s.gp re-makes "
          "%s.svg and %s.png)\n"
          "set datafile separator '\\t'\n"
          "set datafile columnheaders\n"
          "set datafile missing 'nan'\n"
          "set terminal svg size 760,480 dynamic noenhanced font 'sans,12'\n"
          "set output '%s.svg'\n"
          "set key below box\n"
          "set grid\n"
          "set xlabel '%s'\n"
          "set ylabel '%s'\n",
          name, name, name, name, name, xlabel, ylabel);
  return 0;
}

/* Remove the chart's images: a script gnuplot failed on leaves no partial
 * SVG or PNG in the directory (its script stays). */
static void
chart_unlink(const report *R, const chart *ch)
{
  char path[PATH_MAX], f[96];
  snprintf(f, sizeof f, "%s.svg", ch->name);
  in_dir(R, path, sizeof path, f);
  unlink(path);
  snprintf(f, sizeof f, "%s.png", ch->name);
  in_dir(R, path, sizeof path, f);
  unlink(path);
}

/* Close the script and run gnuplot on it; 0 when both images exist. */
static int
chart_end(report *R, chart *ch)
{
  fprintf(ch->fp,
          "set terminal pngcairo size 760,480 noenhanced font 'sans,10'\n"
          "set output '%s.png'\n"
          "replot\n"
          "unset output\n",
          ch->name);
  if (fclose(ch->fp) != 0)
    return -1;
  ch->fp = NULL;
  if (!R->have_gnuplot)
    return -1;
  char path[PATH_MAX], f[96];
  struct stat st;
  int ok = gp_load(R, ch->name) == 0;
  snprintf(f, sizeof f, "%s.svg", ch->name);
  in_dir(R, path, sizeof path, f);
  ok = ok && stat(path, &st) == 0 && st.st_size > 0;
  snprintf(f, sizeof f, "%s.png", ch->name);
  in_dir(R, path, sizeof path, f);
  ok = ok && stat(path, &st) == 0 && st.st_size > 0;
  if (!ok)
    chart_unlink(R, ch);
  return ok ? 0 : -1;
}

/* Put the chart on the page: the SVG inline (HTML) or the PNG (Markdown),
 * with its caption; or a line saying why it is missing. */
static void
figure(report *R, const chart *ch, int ok, const char *caption)
{
  if (!ok) {
    missing(R, "chart %s (%s): %s", ch->name, caption,
            R->have_gnuplot ? "gnuplot failed on it (see report.log)"
                            : "gnuplot was not found; the tables and the "
                              "chart's script are in the directory");
    return;
  }
  R->nfigures++;
  if (R->format == FMT_MD) {
    fprintf(R->page, "![%s](%s.png)\n\n*Figure %d (%s.png, %s.gp).* ", ch->name,
            ch->name, R->nfigures, ch->name, ch->name);
    put_text(R, caption);
    fputs("\n\n", R->page);
    return;
  }
  fprintf(R->page, "<figure id=\"fig-%s\" data-chart=\"%s\">\n", ch->name,
          ch->name);
  char path[PATH_MAX], f[96];
  snprintf(f, sizeof f, "%s.svg", ch->name);
  in_dir(R, path, sizeof path, f);
  FILE *fp = fopen(path, "r");
  if (fp) {
    /* skip the XML prolog and the DOCTYPE: inline SVG starts at <svg */
    char buf[8192];
    size_t n;
    int started = 0;
    while ((n = fread(buf, 1, sizeof buf - 1, fp)) > 0) {
      buf[n] = '\0';
      const char *p = buf;
      if (!started) {
        const char *s = strstr(buf, "<svg");
        if (!s)
          continue;
        p = s;
        started = 1;
      }
      fwrite(p, 1, n - (size_t)(p - buf), R->page);
    }
    fclose(fp);
  }
  fprintf(R->page,
          "\n<figcaption>Figure %d (<a href=\"%s.svg\">%s.svg</a>, "
          "<a href=\"%s.png\">png</a>, <a href=\"%s.gp\">script</a>). ",
          R->nfigures, ch->name, ch->name, ch->name, ch->name);
  put_text(R, caption);
  fputs("</figcaption>\n</figure>\n", R->page);
}

/* ---- the sections
 * ------------------------------------------------------------ */

/* The x axis of the evolution charts: strain would need the box; the
 * snapshots' step is always there. */
static const char *
state_x(const table *st)
{
  return table_col(st, "time") >= 0 && !isnan(table_get(st, 0, "time"))
                 && !isnan(table_get(st, st->nrows - 1, "time"))
                 && table_get(st, st->nrows - 1, "time")
                        > table_get(st, 0, "time")
             ? "time"
             : "step";
}

static void
section_read(report *R, const table *st, const table *poly, int poly_ok)
{
  heading(R, "read", "What was read");
  if (R->format == FMT_HTML)
    fputs("<ul>\n", R->page);
  for (int i = 0; i < R->nfiles; i++) {
    struct stat sb;
    char buf[PATH_MAX + 64];
    if (!strcmp(R->files[i], "-") && R->stdin_at >= 0
        && fstat(STDIN_FILENO, &sb) == 0)
      snprintf(buf, sizeof buf, "- (standard input, %lld bytes)",
               (long long)(sb.st_size - R->stdin_at));
    else if (stat(R->files[i], &sb) == 0)
      snprintf(buf, sizeof buf, "%s (%lld bytes)", R->user_files[i],
               (long long)sb.st_size);
    else
      snprintf(buf, sizeof buf, "%s", R->user_files[i]);
    fputs(R->format == FMT_HTML ? "<li>" : "- ", R->page);
    put_text(R, R->from_state ? "state table " : "dump ");
    put_text(R, buf);
    fputs(R->format == FMT_HTML ? "</li>\n" : "\n", R->page);
  }
  for (int i = 0; i < R->ncontacts; i++) {
    fputs(R->format == FMT_HTML ? "<li>" : "- ", R->page);
    put_text(R, "contacts ");
    put_text(R, R->user_contacts[i]);
    fputs(R->format == FMT_HTML ? "</li>\n" : "\n", R->page);
  }
  if (R->user_walls) {
    fputs(R->format == FMT_HTML ? "<li>" : "- ", R->page);
    put_text(R, "walls ");
    put_text(R, R->user_walls);
    fputs(R->format == FMT_HTML ? "</li>\n" : "\n", R->page);
  }
  if (R->format == FMT_HTML)
    fputs("</ul>\n", R->page);
  else
    fputc('\n', R->page);

  /* with --region or --volume, state.tsv's N, contacts and V are the
   * region's (weighted) or V is the volume given */
  static const quantity q[]
      = { { "step", "step" },         { "particles", "N" },
          { "contacts", "contacts" }, { "box volume", "V" },
          { "mean radius", "rmean" }, { NULL, NULL } };
  static const quantity qr[] = { { "step", "step" },
                                 { "particles in the region", "N" },
                                 { "contacts in the region", "contacts" },
                                 { "volume of the region", "V" },
                                 { "mean radius", "rmean" },
                                 { NULL, NULL } };
  static const quantity qv[]
      = { { "step", "step" },         { "particles", "N" },
          { "contacts", "contacts" }, { "volume (--volume)", "V" },
          { "mean radius", "rmean" }, { NULL, NULL } };
  first_last(R, "symbol", "state.tsv", st, R->region ? qr : R->volume ? qv : q);
  para(R, "%zu snapshots.", st->nrows);
  if (poly_ok && poly->nrows > 0) {
    static const char *const h2[] = { "quantity", "symbol", "value" };
    numbers_begin(R, h2, 3);
    static const struct {
      const char *label, *col;
    } p[] = { { "width of the size distribution r_max/r_min", "w" },
              { "smallest radius", "rmin" },
              { "largest radius", "rmax" },
              { "polydispersity factor g3 (exact integral)", "g3_exact" },
              { NULL, NULL } };
    for (int i = 0; p[i].label; i++) {
      row_begin(R, p[i].label);
      cell_text(R, p[i].col);
      cell_num(R, "poly.tsv", poly, 0, p[i].col);
      row_end(R);
    }
    numbers_end(R);
    link_table(R, "poly.tsv",
               "granum poly --dump on the first snapshot's radii");
  } else if (!R->from_state) {
    missing(R, "the size distribution: the radii of the first snapshot "
               "could not be read (see report.log)");
  }
  link_table(R, "state.tsv", "granum state, one row per snapshot");
}

/* One chart of columns of the table `tab` (the directory's file tabfile)
 * against its column x. */
static void
chart_table(report *R, const table *st, const char *tabfile, const char *x,
            const char *xlabel, const char *name, const char *ylabel,
            const char *const *cols, const char *const *titles,
            const char *caption)
{
  int n = 0;
  for (int i = 0; cols[i]; i++)
    if (table_col(st, cols[i]) >= 0)
      n++;
  if (n == 0)
    return;
  chart ch = { 0 };
  if (chart_begin(R, &ch, name, xlabel, ylabel) != 0) {
    missing(R, "chart %s: cannot write its script", name);
    return;
  }
  fputs("plot ", ch.fp);
  int k = 0;
  for (int i = 0; cols[i]; i++) {
    if (table_col(st, cols[i]) < 0)
      continue;
    fprintf(ch.fp,
            "%s'%s' using '%s':'%s' with linespoints lw 1.5 pt %d "
            "ps 0.6 dt %d title '%s'",
            k ? ", \\\n     " : "", tabfile, x, cols[i], 4 + 2 * k, 1 + k,
            titles[i]);
    k++;
  }
  fputc('\n', ch.fp);
  /* say where one curve hides another: two columns within 0.5 % of each
   * other on a snapshot draw over each other there */
  char full[1024];
  snprintf(full, sizeof full, "%s", caption);
  for (int i = 0; cols[i]; i++)
    for (int j = i + 1; cols[j]; j++) {
      if (table_col(st, cols[i]) < 0 || table_col(st, cols[j]) < 0)
        continue;
      size_t same = 0;
      for (size_t r = 0; r < st->nrows; r++) {
        double a = table_get(st, r, cols[i]), b = table_get(st, r, cols[j]);
        if (isfinite(a) && isfinite(b)
            && fabs(a - b) <= 5e-3 * fmax(fabs(a), fabs(b)))
          same++;
      }
      if (same > 0) {
        size_t len = strlen(full);
        snprintf(full + len, sizeof full - len,
                 " %s and %s coincide within 0.5 %% on %zu of %zu snapshots: "
                 "there one curve hides the other.",
                 titles[i], titles[j], same, st->nrows);
      }
    }
  figure(R, &ch, chart_end(R, &ch) == 0, full);
}

/* One evolution chart of state columns against step or time. */
static void
chart_state(report *R, const table *st, const char *name, const char *ylabel,
            const char *const *cols, const char *const *titles,
            const char *caption)
{
  const char *x = state_x(st);
  chart_table(R, st, "state.tsv", x, x, name, ylabel, cols, titles, caption);
}

static void
section_state(report *R, const table *st)
{
  heading(R, "state", "The evolution of the state");
  if (st->nrows < 2)
    para(R, "One snapshot: the charts show a single point; the table below "
            "holds its values.");
  int has_pnd = table_col(st, "pnd") >= 0 && st->nrows
                && !isnan(table_get(st, st->nrows - 1, "pnd"));
  /* the charts, in order; pnd: 1 drawn only with pnd, -1 only without */
  static const struct {
    const char *name, *ylabel, *const cols[3], *const titles[3], *caption;
    int pnd;
  } charts[] = {
    { "coordination",
      "coordination number",
      { "C", "Cstar", NULL },
      { "C = M/N (Eq. 3)", "C* = M4/N4, rattlers removed", NULL },
      "Coordination number C and C* without rattlers "
      "(granum-state(1): C, Cstar).",
      0 },
    { "density",
      "fraction",
      { "nu", "phi_r", NULL },
      { "volume fraction nu", "fraction of rattlers phi_r", NULL },
      "Volume fraction and rattler fraction (granum-state(1): nu, "
      "phi_r).",
      0 },
    { "pressure",
      "non-dimensional pressure",
      { "pnd", NULL },
      { "p = 2<r> tr(sigma)/(3k)", NULL },
      "Non-dimensional pressure p = 2<r> tr(sigma)/(3k) "
      "(kumar-2014 Eq. 9; granum-state(1): pnd).",
      1 },
    { "pressure",
      "pressure (stress units)",
      { "p", NULL },
      { "p = tr(sigma)/3 (Eq. 12)", NULL },
      "Pressure tr(sigma)/3 of the contact and kinetic "
      "stress (imole-2014 Eq. 12; granum-state(1): p); "
      "give --k for the non-dimensional p.",
      -1 },
    { "anisotropy",
      "ratio",
      { "sdev", "Fdev", NULL },
      { "stress deviator ratio s_dev", "fabric anisotropy F_dev", NULL },
      "Deviatoric stress ratio s_dev = sqrt(3 J2)/p and fabric "
      "anisotropy F_dev (imole-2014 Eqs. 18-19; granum-state(1)).",
      0 },
    { "shape",
      "shape factor d2/d1",
      { "sshape", "Fshape", NULL },
      { "stress shape factor", "fabric shape factor", NULL },
      "Shape factors of the stress and fabric deviators, d2/d1 of "
      "the sorted deviatoric eigenvalues (imole-2014 Eq. 14).",
      0 },
    { "angles",
      "angle to the axis (degrees)",
      { "stheta1", "Ftheta1", NULL },
      { "stress major axis", "fabric major axis", NULL },
      "Angle between the major eigenvector and the reference axis "
      "(imole-2014 Eq. 20; granum-state(1): stheta1, Ftheta1).",
      0 },
  };
  for (size_t k = 0; k < sizeof charts / sizeof *charts; k++)
    if (charts[k].pnd == 0 || (charts[k].pnd > 0) == has_pnd)
      chart_state(R, st, charts[k].name, charts[k].ylabel, charts[k].cols,
                  charts[k].titles, charts[k].caption);

  static const quantity q[] = { { "volume fraction", "nu" },
                                { "coordination number", "C" },
                                { "coordination without rattlers", "Cstar" },
                                { "rattler fraction", "phi_r" },
                                { "pressure", "p" },
                                { "non-dimensional pressure", "pnd" },
                                { "deviatoric stress ratio", "sdev" },
                                { "fabric anisotropy", "Fdev" },
                                { "stress shape factor", "sshape" },
                                { "fabric shape factor", "Fshape" },
                                { NULL, NULL } };
  first_last(R, "column", "state.tsv", st, q);
}

/* Write the jammed snapshots of st -- pnd > 0 and C >= 4, a contact
 * network that carries the load (the gas of a preparation has pnd > 0 from
 * its few collisions) -- as a table of nu, C, pnd for the fit of Eq. 10;
 * returns their number. */
static size_t
write_jammed(const report *R, const table *st, const char *name)
{
  char path[PATH_MAX];
  in_dir(R, path, sizeof path, name);
  FILE *fp = fopen(path, "w");
  if (!fp)
    return 0;
  fprintf(fp, "# granum report: the snapshots of state.tsv with pnd > 0 "
              "and C >= 4\n"
              "nu\tC\tpnd\n");
  size_t n = 0;
  for (size_t i = 0; i < st->nrows; i++) {
    double nu = table_get(st, i, "nu"), c = table_get(st, i, "C"),
           p = table_get(st, i, "pnd");
    if (isfinite(nu) && isfinite(c) && isfinite(p) && p > 0 && c >= 4) {
      fprintf(fp, "%.17g\t%.17g\t%.17g\n", nu, c, p);
      n++;
    }
  }
  if (fclose(fp) != 0)
    return 0;
  return n;
}

static void
section_theory(report *R, const table *st, double w)
{
  heading(R, "theory", "Measured against predicted");
  if (strcmp(R->theory, "none") == 0) {
    missing(R, "--theory none was given");
    return;
  }
  if (!isfinite(w)) {
    missing(R,
            "the theory needs the width w of the size distribution: the "
            "radii could not be read%s; give --w",
            R->from_state ? " from state tables" : "");
    return;
  }
  const char *mode = strchr(R->theory, ':') + 1; /* checked by parse */
  double numin = INFINITY, numax = -INFINITY;
  for (size_t i = 0; i < st->nrows; i++) {
    double nu = table_get(st, i, "nu");
    if (isfinite(nu)) {
      numin = fmin(numin, nu);
      numax = fmax(numax, nu);
    }
  }
  if (!(numax > 0)) {
    missing(R, "no finite volume fraction in the state table");
    return;
  }
  double lo = fmax(0.55, fmin(numin, 0.60) - 0.02),
         hi = fmin(0.95, fmax(numax, 0.70) + 0.02);
  char wbuf[32], range[96];
  cli_format_double(wbuf, sizeof wbuf, w);
  snprintf(range, sizeof range, "%.4f:%.4f:%.4f", lo, hi, (hi - lo) / 200);
  char pset[64];
  snprintf(pset, sizeof pset, "kumar2014:%s", mode);
  args A = { 0 };
  args_cmd(R, &A, "jam", "-q", "state", "-p", pset, "--interp", "--w", wbuf,
           "--nu", range, "-o", "theory.tsv", END);
  int rc = run(R, NULL, &A);
  table th = { 0 };
  char path[PATH_MAX];
  in_dir(R, path, sizeof path, "theory.tsv");
  if (rc != 0 || table_load(path, &th) != 0 || th.nrows == 0) {
    missing(R,
            "granum jam could not tabulate the %s laws at w = %s (exit "
            "%d; see report.log)",
            pset, wbuf, rc);
    table_free(&th);
    return;
  }
  para(R,
       "The laws of kumar-2014 (Eqs. 10, 12, 13) with the parameters of "
       "Table A1 (%s, interpolated in w) at the run's w = %s, against every "
       "snapshot.",
       mode, wbuf);
  /* the three charts */
  static const struct {
    const char *name, *meas, *law, *ylabel, *title, *caption;
  } c[] = {
    { "cstar", "Cstar", "cstar", "C*", "C*(nu), Eq. 12",
      "Coordination without rattlers C* against nu: kumar-2014 Eq. 12 "
      "(line) and the snapshots (points)." },
    { "rattlers", "phi_r", "phi_r", "phi_r", "phi_r(nu), Eq. 13",
      "Rattler fraction against nu: kumar-2014 Eq. 13 (line) and the "
      "snapshots (points)." },
    { "pstar", "pnd", "p", "p", "p(nu), Eq. 10",
      "Non-dimensional pressure against nu: kumar-2014 Eq. 10 (line) and "
      "the snapshots (points; pnd needs --k)." },
  };
  for (int i = 0; i < 3; i++) {
    chart ch = { 0 };
    if (chart_begin(R, &ch, c[i].name, "volume fraction nu", c[i].ylabel) != 0)
      continue;
    fprintf(ch.fp,
            "plot 'theory.tsv' using 'nu':'%s' with lines lw 2 dt 1 title "
            "'%s', \\\n     'state.tsv' using 'nu':'%s' with points pt 7 ps "
            "0.7 title 'DEM snapshots (granum state)'\n",
            c[i].law, c[i].title, c[i].meas);
    figure(R, &ch, chart_end(R, &ch) == 0, c[i].caption);
  }
  link_table(R, "theory.tsv", "granum jam -q state at the run's w");

  /* the densest snapshot against the laws at its nu */
  size_t best = 0;
  for (size_t i = 0; i < st->nrows; i++)
    if (table_get(st, i, "nu") > table_get(st, best, "nu"))
      best = i;
  char nubuf[32];
  cli_format_double(nubuf, sizeof nubuf, table_get(st, best, "nu"));
  args_cmd(R, &A, "jam", "-q", "state", "-p", pset, "--interp", "--w", wbuf,
           "--nu", nubuf, "-o", "theory-at-nu.tsv", END);
  table at = { 0 };
  in_dir(R, path, sizeof path, "theory-at-nu.tsv");
  if (run(R, NULL, &A) == 0 && table_load(path, &at) == 0 && at.nrows == 1) {
    char title[128];
    snprintf(title, sizeof title,
             "The densest snapshot (row %zu of state.tsv, nu = %s) against "
             "the laws at its nu:",
             best, nubuf);
    para(R, "%s", title);
    static const char *const heads[] = { "quantity", "measured", "predicted" };
    numbers_begin(R, heads, 3);
    static const struct {
      const char *label, *meas, *law;
    } q[] = { { "C* (Eq. 12)", "Cstar", "cstar" },
              { "phi_r (Eq. 13)", "phi_r", "phi_r" },
              { "p (Eq. 10)", "pnd", "p" },
              { NULL, NULL, NULL } };
    for (int i = 0; q[i].label; i++) {
      if (table_col(st, q[i].meas) < 0)
        continue; /* a --from-state table without that column */
      row_begin(R, q[i].label);
      cell_num(R, "state.tsv", st, best, q[i].meas);
      cell_num(R, "theory-at-nu.tsv", &at, 0, q[i].law);
      row_end(R);
    }
    numbers_end(R);
  }
  table_free(&at);

  /* nu_c: Eq. 11 beside the fit of Eq. 10 to the jammed snapshots */
  args_cmd(R, &A, "jam", "-q", "nuc", "--mode", mode, "--w", wbuf, "-o",
           "nuc.tsv", END);
  table nuc = { 0 };
  in_dir(R, path, sizeof path, "nuc.tsv");
  int nuc_ok
      = run(R, NULL, &A) == 0 && table_load(path, &nuc) == 0 && nuc.nrows == 1;
  size_t njam = write_jammed(R, st, "jammed.tsv");
  table fit = { 0 };
  int fit_ok = 0;
  int fit_rc = -1;
  int fit_linear = 0;
  /* Eq. 10 in full; where the snapshots do not determine gamma_p (a run
   * that stays near one nu), the linear law gamma_p = 0 */
  for (int attempt = 0; njam >= 4 && !fit_ok && attempt < 2; attempt++) {
    args_cmd(R, &A, "fit", "--law", "pstar", "-x", "nu", "-y", "pnd", "-z", "C",
             END);
    arg_opt(&A, "--fix", attempt == 1 ? "gamma_p=0" : NULL);
    args_add(&A, "--params-table", "-o", "fit-pstar.tsv", "jammed.tsv", END);
    fit_rc = run(R, NULL, &A);
    in_dir(R, path, sizeof path, "fit-pstar.tsv");
    table_free(&fit);
    fit_ok = fit_rc == 0 && table_load(path, &fit) == 0 && fit.nrows == 1
             && table_col(&fit, "nuc") >= 0;
    fit_linear = attempt == 1;
  }
  if (nuc_ok || fit_ok) {
    static const char *const heads[]
        = { "jamming fraction nu_c", "value", "standard error" };
    numbers_begin(R, heads, 3);
    if (nuc_ok) {
      row_begin(R, "Eq. 11 with Table 2 at the run's w");
      cell_num(R, "nuc.tsv", &nuc, 0, "nuc");
      cell_text(R, "—");
      row_end(R);
    }
    if (fit_ok) {
      row_begin(R, fit_linear ? "fit of Eq. 10 with gamma_p = 0 to the "
                                "jammed snapshots (the full law was not "
                                "determined)"
                              : "fit of Eq. 10 to the jammed snapshots");
      cell_num(R, "fit-pstar.tsv", &fit, 0, "nuc");
      if (table_col(&fit, "nuc_err") >= 0)
        cell_num(R, "fit-pstar.tsv", &fit, 0, "nuc_err");
      else
        cell_text(R, "—");
      row_end(R);
    }
    numbers_end(R);
  }
  if (!fit_ok)
    missing(R, "the fit of Eq. 10 for nu_c: %s",
            njam < 4 ? "fewer than 4 jammed snapshots (pnd > 0 and C >= 4; "
                       "pnd needs --k)"
                     : "granum fit did not converge (see report.log)");
  table_free(&nuc);
  table_free(&fit);
  table_free(&th);
}

/* The start of a section drawn by granum polar from a dump's contacts:
 * its heading, then 0; or -1 after the line saying why it is missing
 * (needs: what a state table lacks; a dump without contacts; no polar
 * command). */
static int
polar_section(report *R, int have_polar, const char *id, const char *title,
              const char *needs)
{
  heading(R, id, title);
  if (R->from_state) {
    missing(R, "%s", needs);
    return -1;
  }
  if (R->total_contacts == 0) {
    missing(R, "the dump has no contacts");
    return -1;
  }
  if (!have_polar) {
    missing(R, "this granum has no polar command");
    return -1;
  }
  if (R->region || R->volume)
    para(R,
         "Over every contact of each snapshot: %s applies to granum "
         "state only (granum polar has no region; granum-polar(1), "
         "Boxes and walls).",
         R->region ? "--region" : "--volume");
  return 0;
}

static void child_error(const report *R, const char *cmd, char *msg,
                        size_t len);

/* Run the child A (granum CMD ...), which writes the table OUT, and load
 * it into t (its path in path[PATH_MAX]): 0; or -1 after the line saying
 * that "granum WHAT" failed, with the child's error from report.log (and
 * the hint when that error contains key), t freed. */
static int
run_table(report *R, args *A, const char *cmd, const char *what,
          const char *out, table *t, char *path, const char *key,
          const char *hint)
{
  int rc = run(R, NULL, A);
  in_dir(R, path, PATH_MAX, out);
  if (rc == 0 && table_load(path, t) == 0 && t->nrows > 0)
    return 0;
  char msg[1024];
  child_error(R, cmd, msg, sizeof msg);
  missing(R, "granum %s failed (exit %d)%s%s%s", what, rc,
          msg[0] ? ": " : "; see report.log", msg,
          msg[0] && key && strstr(msg, key) ? hint : "");
  table_free(t);
  return -1;
}

static void
section_polar(report *R, int have_polar)
{
  if (polar_section(R, have_polar, "polar", "The fabric's polar distribution",
                    "the polar distribution needs the contacts of a dump, "
                    "not a state table")
      != 0)
    return;
  /* the descriptors of every snapshot by the moment estimate */
  args A = { 0 };
  args_cmd(R, &A, "polar", "fit", END);
  args_input(R, &A);
  args_polar(R, &A, 0);
  arg_opt(&A, "--axis", R->axis);
  args_add(&A, "-o", "polar-fit.tsv", END);
  args_files(R, &A);
  table pf = { 0 };
  char path[PATH_MAX];
  if (run_table(R, &A, "polar", "polar fit", "polar-fit.tsv", &pf, path, NULL,
                NULL)
      != 0)
    return;
  para(R, "The anisotropy descriptors eps2, eps4, eps6 of the contact "
          "normals' density (imole-2014 Eq. 25) in the last snapshot, by "
          "each method of granum-polar(1):");
  static const char *const heads[]
      = { "method", "order",      "eps2", "eps2 error",
          "eps4",   "eps4 error", "eps6", "eps6 error" };
  numbers_begin(R, heads, 8);
  long ks = table_col(&pf, "step");
  double laststep = ks >= 0 ? table_get(&pf, pf.nrows - 1, "step") : NAN;
  size_t moment_row = pf.nrows;
  for (size_t i = 0; i < pf.nrows; i++) {
    const char *q = table_str(&pf, i, "quantity");
    const char *m = table_str(&pf, i, "method");
    if ((ks >= 0 && table_get(&pf, i, "step") != laststep)
        || (q && strcmp(q, "contacts") != 0) || !m)
      continue;
    if (strcmp(m, "moment") == 0)
      moment_row = i;
    row_begin(R, m);
    cell_num(R, "polar-fit.tsv", &pf, i, "order");
    cell_num(R, "polar-fit.tsv", &pf, i, "eps2");
    cell_num(R, "polar-fit.tsv", &pf, i, "eps2_err");
    cell_num(R, "polar-fit.tsv", &pf, i, "eps4");
    cell_num(R, "polar-fit.tsv", &pf, i, "eps4_err");
    cell_num(R, "polar-fit.tsv", &pf, i, "eps6");
    cell_num(R, "polar-fit.tsv", &pf, i, "eps6_err");
    row_end(R);
  }
  numbers_end(R);
  para(R, "order: the lowest order of Eq. 25 that the Wald test of "
          "granum-polar(1) accepts at the 5 %% level; the descriptors above "
          "it are 0.");
  link_table(R, "polar-fit.tsv",
             "granum polar fit, one row per snapshot and "
             "method (the method column names it)");
  /* the rose of the last snapshot, with the density of the moment estimate */
  args_cmd(R, &A, "polar", "rose", END);
  args_input(R, &A);
  args_polar(R, &A, 0);
  arg_opt(&A, "--axis", R->axis);
  args_add(&A, "-o", "polar-rose.tsv", END);
  args_files(R, &A);
  table rose = { 0 };
  in_dir(R, path, sizeof path, "polar-rose.tsv");
  if (run(R, NULL, &A) == 0 && table_load(path, &rose) == 0 && rose.nrows > 0) {
    chart ch = { 0 };
    if (chart_begin(R, &ch, "rose",
                    "theta: angle of the contact normal to the axis (degrees)",
                    "P(theta)")
        == 0) {
      double e[3] = { NAN, NAN, NAN };
      if (moment_row < pf.nrows) {
        e[0] = table_get(&pf, moment_row, "eps2");
        e[1] = table_get(&pf, moment_row, "eps4");
        e[2] = table_get(&pf, moment_row, "eps6");
      }
      /* Eq. 25 with Y_l = c_l P_l (c = 2, 8, 16) and a0 = 1/2 */
      fprintf(ch.fp,
              "c(t) = cos(t*pi/180)\n"
              "P2(x) = (3*x**2 - 1)/2\n"
              "P4(x) = (35*x**4 - 30*x**2 + 3)/8\n"
              "P6(x) = (231*x**6 - 315*x**4 + 105*x**2 - 5)/16\n"
              "f(t) = 0.5*(1 + %.17g*2*P2(c(t)) + %.17g*8*P4(c(t)) + "
              "%.17g*16*P6(c(t)))\n"
              "set xrange [0:90]\n"
              "# blocks after the first have no line of names: columns by "
              "number\n"
              "set datafile nocolumnheaders\n"
              "plot 'polar-rose.tsv' index %zu using %ld:%ld:%ld "
              "with yerrorbars pt 7 ps 0.7 title 'P(theta), last snapshot "
              "(granum polar rose)', \\\n     f(x) with lines lw 2 title "
              "'Eq. 25 with the moment estimates'\n",
              isfinite(e[0]) ? e[0] : 0, isfinite(e[1]) ? e[1] : 0,
              isfinite(e[2]) ? e[2] : 0, count_blocks(&rose) - 1,
              table_col(&rose, "theta") + 1, table_col(&rose, "P") + 1,
              table_col(&rose, "P_err") + 1);
      figure(R, &ch, chart_end(R, &ch) == 0,
             "Probability density of the contact normals' angle to the axis "
             "in the last snapshot, bins of constant width normalised by "
             "their exact solid angle (imole-2014 App. A.1), with the "
             "density of Eq. 25 at the moment estimates of eps2, eps4, "
             "eps6.");
    }
    link_table(R, "polar-rose.tsv",
               "granum polar rose, one block per snapshot");
  } else {
    missing(R, "the rose: granum polar rose failed (see report.log)");
  }
  table_free(&rose);
  /* the stiffness those descriptors predict */
  if (moment_row < pf.nrows) {
    double e2 = table_get(&pf, moment_row, "eps2"),
           e4 = table_get(&pf, moment_row, "eps4"),
           e6 = table_get(&pf, moment_row, "eps6");
    if (isfinite(e2) && isfinite(e4) && isfinite(e6)) {
      char leg[128], b2[32], b4[32], b6[32];
      cli_format_double(b2, sizeof b2, e2);
      cli_format_double(b4, sizeof b4, isfinite(e4) ? e4 : 0);
      cli_format_double(b6, sizeof b6, isfinite(e6) ? e6 : 0);
      snprintf(leg, sizeof leg, "%s,%s,%s", b2, b4, b6);
      /* the linear model: the fabric's anisotropy alone (the Hertz
       * model's default -g 0.2 adds that of an unmeasured strain) */
      args_cmd(R, &A, "moduli", "stiffness", "--model", "linear", "--legendre",
               leg, "-o", "stiffness.tsv", END);
      table sf = { 0 };
      in_dir(R, path, sizeof path, "stiffness.tsv");
      if (run(R, NULL, &A) == 0 && table_load(path, &sf) == 0 && sf.nrows > 0) {
        para(R,
             "The transversely isotropic stiffness that the density of "
             "row %zu predicts (granum moduli stiffness --model linear "
             "--legendre, the contact network's anisotropy alone, "
             "la-ragione-2016; in units of the contact stiffness "
             "scale of granum-moduli(1)):",
             moment_row);
        static const char *const h2[] = { "modulus", "value" };
        numbers_begin(R, h2, 2);
        static const char *const m[]
            = { "C11", "C33", "C13", "C44", "C66", NULL };
        for (int i = 0; m[i]; i++) {
          if (table_col(&sf, m[i]) < 0)
            continue;
          row_begin(R, m[i]);
          cell_num(R, "stiffness.tsv", &sf, sf.nrows - 1, m[i]);
          row_end(R);
        }
        numbers_end(R);
      } else {
        missing(R, "the stiffness of the measured fabric: granum moduli "
                   "failed (see report.log)");
      }
      table_free(&sf);
    }
  }
  table_free(&pf);
}

/* The axes of granum polar pdf's three cones, from its provenance line
 * "# cones |n.a_k| > chi = ... about x (1), y (2), z (3)" or "... about
 * a_1 = X,Y,Z (--axis), a_2 = ..., a_3 = ...": "x", "y", "z" or
 * "a_1 = X,Y,Z (the axis)", "a_2 = ...", "a_3 = ..." (else "a_1" ...). */
static void
cones_of(const char *path, char cone[3][96])
{
  for (int k = 0; k < 3; k++)
    snprintf(cone[k], sizeof cone[k], "a_%d", k + 1);
  FILE *fp = fopen(path, "r");
  if (!fp)
    return;
  char line[1024];
  while (fgets(line, sizeof line, fp) && line[0] == '#') {
    if (strncmp(line, "# cones ", 8) != 0)
      continue;
    line[strcspn(line, "\n")] = '\0';
    if (strstr(line, "about x (1), y (2), z (3)")) {
      for (int k = 0; k < 3; k++)
        snprintf(cone[k], sizeof cone[k], "%c", 'x' + k);
      break;
    }
    for (int k = 0; k < 3; k++) {
      char key[8];
      snprintf(key, sizeof key, "a_%d = ", k + 1);
      const char *p = strstr(line, key);
      if (!p)
        continue;
      p += strlen(key);
      size_t n = strcspn(p, " ");
      if (n > 0 && p[n - 1] == ',')
        n--; /* "a_2 = 1,0,0, a_3 ..." */
      snprintf(cone[k], sizeof cone[k], "a_%d = %.*s%s", k + 1, (int)n, p,
               k == 0 && strstr(line, "(--axis)") ? " (the axis)" : "");
    }
    break;
  }
  fclose(fp);
}

static void
section_pdf(report *R, int have_polar)
{
  if (polar_section(R, have_polar, "pdf", "Force distributions",
                    "force distributions need the contacts of a dump")
      != 0)
    return;
  args A = { 0 };
  args_cmd(R, &A, "polar", "pdf", END);
  args_input(R, &A);
  args_polar(R, &A, 0);
  arg_opt(&A, "--axis", R->axis);
  args_add(&A, "-o", "pdf.tsv", END);
  args_files(R, &A);
  table t = { 0 };
  char path[PATH_MAX];
  if (run_table(R, &A, "polar", "polar pdf", "pdf.tsv", &t, path, NULL, NULL)
      != 0)
    return;
  /* the cones' axes, as the table's provenance line names them */
  char cone[3][96];
  cones_of(path, cone);
  chart ch = { 0 };
  if (chart_begin(R, &ch, "pdf", "f_n/<f_n> (all contacts)", "PDF") == 0) {
    size_t last = count_blocks(&t) - 1;
    long fc = table_col(&t, "f") + 1;
    fprintf(ch.fp,
            "set logscale y\n"
            "# blocks after the first have no line of names: columns by "
            "number\n"
            "set datafile nocolumnheaders\n"
            "plot 'pdf.tsv' index %zu using %ld:%ld with linespoints pt 7 "
            "ps 0.6 lw 2 title 'all contacts', \\\n"
            "     '' index %zu using %ld:%ld with linespoints pt 4 ps 0.6 "
            "dt 2 title 'cone about %s', \\\n"
            "     '' index %zu using %ld:%ld with linespoints pt 6 ps 0.6 "
            "dt 3 title 'cone about %s', \\\n"
            "     '' index %zu using %ld:%ld with linespoints pt 8 ps 0.6 "
            "dt 4 title 'cone about %s'\n",
            last, fc, table_col(&t, "Pn_all") + 1, last, fc,
            table_col(&t, "Pn_1") + 1, cone[0], last, fc,
            table_col(&t, "Pn_2") + 1, cone[1], last, fc,
            table_col(&t, "Pn_3") + 1, cone[2]);
    figure(R, &ch, chart_end(R, &ch) == 0,
           "Normalised normal-force PDFs in the last snapshot, for all "
           "contacts and for the contacts in the cones |n.a| > 0.8 about "
           "three orthogonal axes: x, y, z, or with --axis the axis a_1 and "
           "two normal to it (imole-2014 §IV F; granum-polar(1) pdf). Bins "
           "without a contact are not drawn (log scale).");
  }
  link_table(R, "pdf.tsv",
             "granum polar pdf: normal-force PDFs in cones about the axes and "
             "for all contacts (imole-2014 §IV F), one block per snapshot");
  table_free(&t);
}

/* The last line of report.log that begins with "granum CMD: " (the
 * child's error), or "" */
static void
child_error(const report *R, const char *cmd, char *msg, size_t len)
{
  msg[0] = '\0';
  FILE *log = fopen(R->logpath, "r");
  if (!log)
    return;
  char line[1024], head[64];
  int nh = snprintf(head, sizeof head, "granum %s: ", cmd);
  while (fgets(line, sizeof line, log))
    if (strncmp(line, head, (size_t)nh) == 0) {
      line[strcspn(line, "\n")] = '\0';
      snprintf(msg, len, "%s", line + nh);
    }
  fclose(log);
}

/* ---- per size -------------------------------------------------------------
 * granum polar sizes: the coordination of each size class of the last
 * snapshot against the C(r) theory (granum-report(1), Per size). */
static void
section_sizes(report *R, int have_polar)
{
  if (polar_section(R, have_polar, "sizes", "Coordination per particle size",
                    "the size classes need the particles and contacts of a "
                    "dump")
      != 0)
    return;
  args A = { 0 };
  args_cmd(R, &A, "polar", "sizes", END);
  args_input(R, &A);
  args_polar(R, &A, 1);
  args_add(&A, "-o", "sizes.tsv", END);
  args_files(R, &A);
  table t = { 0 };
  char path[PATH_MAX];
  if (run_table(R, &A, "polar", "polar sizes", "sizes.tsv", &t, path, NULL,
                NULL)
      != 0)
    return;
  /* the last snapshot's block: the rows of its step */
  double laststep = table_get(&t, t.nrows - 1, "step");
  size_t first = t.nrows;
  while (first > 0 && table_get(&t, first - 1, "step") == laststep)
    first--;
  para(R,
       "The particles of the last snapshot (step %s) in %zu classes of "
       "equal width in r_sc = (r - r_min)/(r_max - r_min): the mean radius "
       "r of each class, its particles N, the contacts per particle C and "
       "per non-rattler C* (kumar-2014 Fig. 9), the theory C(r) = 4 pi "
       "c_s/Omega(r) at the class's r with c_s from C* over Eq. 7, the mean "
       "overlap <delta>/<r> (Fig. 4) and the deviator F_dev of the class's "
       "fabric F(r) (Eq. 14) (granum-polar(1) sizes).",
       table_str(&t, t.nrows - 1, "step"), t.nrows - first);
  chart ch = { 0 };
  if (chart_begin(R, &ch, "sizes", "mean radius r of the class (length)",
                  "contacts per particle")
      == 0) {
    size_t b = count_blocks(&t) - 1;
    long kr = table_col(&t, "r") + 1;
    fprintf(ch.fp,
            "# blocks after the first have no line of names: columns by "
            "number\n"
            "set datafile nocolumnheaders\n"
            "plot 'sizes.tsv' index %zu using %ld:%ld with points pt 7 "
            "ps 0.8 title 'C, measured', \\\n"
            "     '' index %zu using %ld:%ld with points pt 4 ps 0.8 "
            "title 'C*, measured (rattlers removed)', \\\n"
            "     '' index %zu using %ld:%ld with linespoints pt 0 lw 2 "
            "dt 1 title 'C(r), theory (kumar-2014)'\n",
            b, kr, table_col(&t, "C") + 1, b, kr, table_col(&t, "Cstar") + 1, b,
            kr, table_col(&t, "C_theory") + 1);
    /* C* = C in a class without rattlers: the points fall on each other */
    size_t same = 0, n = t.nrows - first;
    for (size_t i = first; i < t.nrows; i++) {
      double a = table_get(&t, i, "C"), c = table_get(&t, i, "Cstar");
      same += isfinite(a) && isfinite(c)
              && fabs(a - c) <= 5e-3 * fmax(fabs(a), fabs(c));
    }
    char cap[512];
    snprintf(cap, sizeof cap,
             "Contacts per particle against the particle size in the last "
             "snapshot: measured C and C* of each size class (points; an "
             "empty class is not drawn) and the theory C(r) (line; "
             "granum-polar(1) sizes: C, Cstar, C_theory).");
    if (same) {
      size_t len = strlen(cap);
      snprintf(cap + len, sizeof cap - len,
               " C and C* coincide within 0.5 %% in %zu of %zu classes (no "
               "rattler there): there one point hides the other.",
               same, n);
    }
    figure(R, &ch, chart_end(R, &ch) == 0, cap);
  }
  static const char *const cols[]
      = { "class", "r", "N", "C", "Cstar", "C_theory", "delta_r", "Fdev" };
  numbers_begin(R, cols, 8);
  for (size_t i = first; i < t.nrows; i++) {
    fputs(R->format == FMT_HTML ? "<tr>" : "|", R->page);
    for (int k = 0; k < 8; k++)
      cell_num(R, "sizes.tsv", &t, i, cols[k]);
    row_end(R);
  }
  numbers_end(R);
  link_table(R, "sizes.tsv",
             "granum polar sizes, one block of size classes per snapshot");
  table_free(&t);
}

/* ---- coarse-grained profiles ---------------------------------------------
 * granum cg --profile along one axis of the last snapshot
 * (granum-report(1), Coarse-grained profiles). */

/* The slabs of the profile: one per kernel width across the box, at least
 * 4 and at most 50. */
enum { CG_MIN_SLABS = 4, CG_MAX_SLABS = 50 };

/* cg-summary.tsv: the mean, smallest and largest value over the slabs of
 * each of cols in the profile table, and the spread (max - min)/|mean|.
 * 0 on success. */
static int
write_cg_summary(const report *R, const table *cg, const char *const *cols)
{
  char path[PATH_MAX];
  in_dir(R, path, sizeof path, "cg-summary.tsv");
  FILE *fp = fopen(path, "w");
  if (!fp)
    return -1;
  fprintf(fp,
          "# granum report: over the slabs of cg.tsv (%zu) where the column "
          "is a number (slabs: how many; C is nan in a slab without "
          "particles), its mean, min, max and spread = (max - min)/|mean| "
          "(0 when max = min)\n"
          "quantity\tmean\tmin\tmax\tspread\tslabs\n",
          cg->nrows);
  for (int k = 0; cols[k]; k++) {
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    size_t n = 0;
    for (size_t i = 0; i < cg->nrows; i++) {
      double v = table_get(cg, i, cols[k]);
      if (isnan(v))
        continue; /* counted out: the slabs column says how many */
      sum += v;
      n++;
      lo = fmin(lo, v);
      hi = fmax(hi, v);
    }
    double mean = n ? sum / (double)n : NAN;
    if (!n)
      lo = hi = NAN;
    /* a profile that is exactly flat (C = 0 without contacts) has spread
     * 0, not 0/0 */
    fprintf(fp, "%s\t%.17g\t%.17g\t%.17g\t%.17g\t%zu\n", cols[k], mean, lo, hi,
            hi == lo ? 0 : (hi - lo) / fabs(mean), n);
  }
  return fclose(fp) == 0 ? 0 : -1;
}

static void
section_cg(report *R, const table *st, const gn_box *box)
{
  heading(R, "cg", "Coarse-grained profiles");
  if (R->from_state) {
    missing(R, "the profiles need the particles and contacts of a dump, not "
               "a state table");
    return;
  }
  if (!has_command(R, "cg")) {
    missing(R, "this granum has no cg command");
    return;
  }
  if (!box) {
    missing(R, "the box of the first snapshot could not be read");
    return;
  }
  /* the axis: --cg-axis; else that of --axis; else z when the box is not
   * periodic along z (a floor, a free surface: LAMMPS's gravity is along
   * -z in nearly every deposit, silo and chute, and the dumps do not carry
   * it); else the first axis without periodicity; else z */
  int ax = 2,
      periodic = box->periodic[0] && box->periodic[1] && box->periodic[2];
  const char *why;
  if (R->cg_axis >= 0) {
    ax = R->cg_axis;
    why = "--cg-axis";
  } else if (R->axis && strlen(R->axis) == 1) {
    ax = R->axis[0] - 'x';
    why = "--axis";
  } else if (R->axis) {
    double a[3] = { 0, 0, 1 };
    cli_parse_axis(R->axis, a);
    ax = fabs(a[0]) >= fabs(a[1]) && fabs(a[0]) >= fabs(a[2]) ? 0
         : fabs(a[1]) >= fabs(a[2])                           ? 1
                                                              : 2;
    why = "the coordinate axis nearest --axis: granum cg profiles along x, y "
          "or z";
  } else if (!box->periodic[2]) {
    why = "the box is not periodic along z: a floor or a free surface, "
          "across the depth of a bed under gravity along z; --cg-axis "
          "chooses another";
  } else if (!periodic) {
    ax = !box->periodic[0] ? 0 : 1;
    why = "the first axis along which the box is not periodic: a wall or a "
          "free surface; --cg-axis chooses another";
  } else {
    why = "the box is periodic along every axis: z, the reference axis of "
          "the other sections";
  }
  char axc = (char)('x' + ax);
  size_t last = st->nrows - 1;
  double wv;
  char wbuf[32];
  if (R->cg_width) {
    wv = strtod(R->cg_width, NULL);
    snprintf(wbuf, sizeof wbuf, "%s", R->cg_width);
  } else {
    wv = table_get(st, last, "rmean");
    cli_format_double(wbuf, sizeof wbuf, wv);
  }
  static const char *const lcol[] = { "Lx", "Ly", "Lz" };
  double len = table_get(st, last, lcol[ax]);
  if (!(wv > 0) || !(len > 0)) {
    missing(R,
            "the last snapshot has no mean radius rmean or no box length "
            "%s in state.tsv: give --cg-width",
            lcol[ax]);
    return;
  }
  double ns = floor(len / wv);
  int nslab = ns < CG_MIN_SLABS   ? CG_MIN_SLABS
              : ns > CG_MAX_SLABS ? CG_MAX_SLABS
                                  : (int)ns;
  const char *step = table_str(st, last, "step");
  char prof[32], avg[96], only[64], saa[8];
  snprintf(prof, sizeof prof, "%c:%d", axc, nslab);
  snprintf(avg, sizeof avg, "%s:%s", step, step);
  snprintf(saa, sizeof saa, "s%c%c", axc, axc);
  snprintf(only, sizeof only, "%c,nu,C,p,%s,flags", axc, saa);
  args A = { 0 };
  args_cmd(R, &A, "cg", END);
  args_input(R, &A);
  if (R->external)
    arg(&A, "--external");
  arg_opt(&A, "--gravity", R->gravity);
  args_add(&A, "--width", wbuf, "--profile", prof, "--average", avg, "--only",
           only, "-o", "cg.tsv", END);
  args_files(R, &A);
  table cg = { 0 };
  char path[PATH_MAX];
  if (run_table(R, &A, "cg", "cg", "cg.tsv", &cg, path, "wider",
                "; give a smaller --cg-width")
      != 0)
    return;
  char posname[2] = { axc, '\0' };
  const char *const scols[] = { "nu", "C", "p", saa, NULL };
  int sum_ok = write_cg_summary(R, &cg, scols) == 0;
  table sum = { 0 };
  in_dir(R, path, sizeof path, "cg-summary.tsv");
  sum_ok = sum_ok && table_load(path, &sum) == 0 && sum.nrows == 4;
  para(R,
       "The fields of the last snapshot (step %s) across the box along %c "
       "(%s): granum cg on %d slabs across the box (each L%c/%d thick), "
       "each slab's mean of the "
       "coarse-grained fields (Goldhirsch 2010; Weinhart et al. 2012) with "
       "a Gaussian kernel of standard deviation w = %s (%s), cut at 3w. "
       "Volume fraction nu, coordination C (the mean number of contacts of "
       "the particles weighing in the slab), pressure p = tr(sigma)/3 and "
       "the normal stress %s on the slab's faces, in the dump's stress "
       "units (compression positive).",
       step, axc, why, nslab, axc, nslab, wbuf,
       R->cg_width ? "--cg-width"
                   : "the mean radius <r> = <d>/2 of that snapshot: the "
                     "narrow end of the plateau of granum-cg(1), Choosing "
                     "the width",
       saa);
  if (periodic)
    para(R,
         "The box is periodic along every axis, without walls: in a "
         "homogeneous packing every profile is flat, and what varies "
         "across the slabs is the sampling noise of a few particles a "
         "slab. The spread below, (max - min)/|mean| over the slabs, says "
         "within how much each profile is flat. With no external force "
         "the momentum balance makes %s constant along %c (granum-cg(1): "
         "the fields satisfy it exactly): its spread is the round-off "
         "and the snapshot's residual accelerations.",
         saa, axc);
  if (R->region || R->volume)
    para(R,
         "The profile runs across the whole box: %s applies to granum "
         "state only.",
         R->region ? "--region" : "--volume");
  if (!box->periodic[ax])
    para(R,
         "Along %c the box is not periodic: in the slabs within 3w of a "
         "face the kernel's mass beyond the box is lost (flag 8 of "
         "cg.tsv), so that nu, C and the stress are low there.",
         axc);
  if (sum_ok) {
    static const char *const h[]
        = { "quantity", "column", "mean", "min", "max", "spread", "slabs" };
    numbers_begin(R, h, 7);
    static const char *const labels[]
        = { "volume fraction", "coordination number", "pressure",
            "normal stress" };
    for (size_t i = 0; i < 4; i++) {
      row_begin(R, labels[i]);
      cell_text(R, table_str(&sum, i, "quantity"));
      cell_num(R, "cg-summary.tsv", &sum, i, "mean");
      cell_num(R, "cg-summary.tsv", &sum, i, "min");
      cell_num(R, "cg-summary.tsv", &sum, i, "max");
      cell_num(R, "cg-summary.tsv", &sum, i, "spread");
      cell_num(R, "cg-summary.tsv", &sum, i, "slabs");
      row_end(R);
    }
    numbers_end(R);
  }
  char xlabel[96];
  snprintf(xlabel, sizeof xlabel, "position %c (length units of the dump)",
           axc);
  static const char *const c1[] = { "nu", NULL };
  static const char *const t1[] = { "volume fraction nu (granum cg)", NULL };
  chart_table(R, &cg, "cg.tsv", posname, xlabel, "profile-nu",
              "volume fraction", c1, t1,
              "Volume fraction across the box, the slabs' means "
              "(granum-cg(1): nu).");
  static const char *const c2[] = { "C", NULL };
  static const char *const t2[] = { "coordination number C (granum cg)", NULL };
  chart_table(R, &cg, "cg.tsv", posname, xlabel, "profile-c",
              "coordination number", c2, t2,
              "Coordination number across the box (granum-cg(1): C).");
  const char *const c3[] = { "p", saa, NULL };
  char t3b[64];
  snprintf(t3b, sizeof t3b, "normal stress %s", saa);
  const char *const t3[] = { "pressure p = tr(sigma)/3", t3b, NULL };
  chart_table(
      R, &cg, "cg.tsv", posname, xlabel, "profile-stress",
      "stress (stress units of the dump)", c3, t3,
      "Pressure and the normal stress on the slabs' faces across the "
      "box (granum-cg(1): p and the diagonal stress component along the "
      "axis; Imole 2014 Eq. 13).");
  {
    const char *const h[] = { posname, "nu", "C", "p", saa, "flags" };
    numbers_begin(R, h, 6);
    for (size_t i = 0; i < cg.nrows; i++) {
      if (R->format == FMT_HTML)
        fputs("<tr>", R->page);
      else
        fputs("|", R->page);
      for (int k = 0; k < 6; k++)
        cell_num(R, "cg.tsv", &cg, i, h[k]);
      row_end(R);
    }
    numbers_end(R);
  }
  link_table(R, "cg.tsv",
             "granum cg, the profile of the last snapshot, one row per slab "
             "(its command is its second line and in report.log)");
  if (sum_ok)
    link_table(R, "cg-summary.tsv",
               "the mean, min, max and spread of each profile over the slabs");
  table_free(&sum);
  table_free(&cg);
}

/* ---- the model ------------------------------------------------------------
 * granum model --compare along the measured path (granum-report(1)). */

/* Row i of the state: a jammed packing (pnd > 0 and C >= 4, as for the fit
 * of Eq. 10) with every value the model's path needs. */
static int
model_row_ok(const table *st, size_t i)
{
  static const char *const need[]
      = { "nu", "p", "sqdev", "eps_v", "eps_dev", NULL };
  for (int k = 0; need[k]; k++)
    if (!isfinite(table_get(st, i, need[k])))
      return 0;
  double p = table_get(st, i, "pnd"), c = table_get(st, i, "C");
  return isfinite(p) && p > 0 && (table_col(st, "C") < 0 || c >= 4);
}

/* The rows first.. of the state as the path table: the state's own cells
 * of the columns granum model --compare reads.  0 on success. */
static int
write_model_path(const report *R, const table *st, size_t first,
                 const char *tcol)
{
  static const char *const cols[]
      = { "nu", "pnd", "p", "sqdev", "Fqdev", "eps_v", "eps_dev", NULL };
  char path[PATH_MAX];
  in_dir(R, path, sizeof path, "model-path.tsv");
  FILE *fp = fopen(path, "w");
  if (!fp)
    return -1;
  fprintf(fp,
          "# granum report: the rows of state.tsv from step %s on (the "
          "last jammed stretch: pnd > 0 and C >= 4 from there to the end), "
          "the columns granum model --compare reads\n",
          table_str(st, first, "step"));
  fputs(tcol, fp);
  for (int k = 0; cols[k]; k++)
    if (table_col(st, cols[k]) >= 0)
      fprintf(fp, "\t%s", cols[k]);
  fputc('\n', fp);
  for (size_t i = first; i < st->nrows; i++) {
    fputs(table_str(st, i, tcol), fp);
    for (int k = 0; cols[k]; k++)
      if (table_col(st, cols[k]) >= 0)
        fprintf(fp, "\t%s", table_str(st, i, cols[k]));
    fputc('\n', fp);
  }
  return fclose(fp) == 0 ? 0 : -1;
}

static void
section_model(report *R, const table *st, double w)
{
  heading(R, "model", "The anisotropy model along the measured path");
  if (!has_command(R, "model")) {
    missing(R, "this granum has no model command");
    return;
  }
  if (table_col(st, "eps_v") < 0 || table_col(st, "eps_dev") < 0
      || table_col(st, "sqdev") < 0 || table_col(st, "p") < 0) {
    missing(R, "the state table has no strain columns (eps_v, eps_dev) or "
               "no stress (p, sqdev): the model needs the path and the "
               "measured stress of every snapshot (granum-state(1))");
    return;
  }
  int has_pnd = 0;
  for (size_t i = 0; i < st->nrows; i++)
    has_pnd |= isfinite(table_get(st, i, "pnd"));
  if (!has_pnd) {
    missing(R, "the model's pressure is in units of k/(2<r>): give --k "
               "(the normal contact stiffness) for the state's "
               "non-dimensional pressure pnd");
    return;
  }
  if (!isfinite(w)) {
    missing(R, "the model's laws need the width w of the size "
               "distribution: the radii could not be read; give --w");
    return;
  }
  size_t first = st->nrows;
  while (first > 0 && model_row_ok(st, first - 1))
    first--;
  if (st->nrows - first < 2) {
    missing(R, "the run does not end in a jammed stretch of at least two "
               "snapshots (pnd > 0, C >= 4 and the strains finite on each): "
               "no path to drive the model along");
    return;
  }
  const char *tcol = state_x(st);
  if (write_model_path(R, st, first, tcol) != 0) {
    missing(R, "model-path.tsv could not be written");
    return;
  }
  /* the laws of the theory section's set (kumar-2014 Table A1 at w) */
  char pset[64], wbuf[32];
  snprintf(pset, sizeof pset, "%s",
           strcmp(R->theory, "none") ? R->theory : "kumar2014:dev");
  cli_format_double(wbuf, sizeof wbuf, w);
  args A = { 0 };
  args_cmd(R, &A, "model", "--compare", "model-path.tsv", "--skip-unjammed",
           "--w", wbuf, "--state-params", pset, "--interp", "--deviation",
           "model-deviation.tsv", "-o", "model.tsv", END);
  int rc = run(R, NULL, &A);
  table m = { 0 }, d = { 0 };
  char path[PATH_MAX], path2[PATH_MAX];
  in_dir(R, path, sizeof path, "model.tsv");
  in_dir(R, path2, sizeof path2, "model-deviation.tsv");
  if (rc != 0 || table_load(path, &m) != 0 || m.nrows < 2
      || table_load(path2, &d) != 0 || d.nrows != 1) {
    char msg[1024];
    child_error(R, "model", msg, sizeof msg);
    missing(R,
            "granum model --compare failed on the %zu snapshots from step "
            "%s (exit %d)%s%s",
            st->nrows - first, table_str(st, first, "step"), rc,
            msg[0] ? ": " : "; see report.log", msg);
    table_free(&m);
    table_free(&d);
    return;
  }
  para(R,
       "granum model --compare drives the anisotropy model (kumar-2014 Eq. "
       "15, the full model) along the strains eps_v, eps_dev of the last "
       "jammed stretch of the run (%zu snapshots from step %s on, pnd > 0 "
       "and C >= 4 on each), from its first snapshot above the pressure "
       "law's jamming fraction nu_c on (%zu rows in model.tsv), starting "
       "from the measured state there (nu0, P0 = pnd, s_dev0 = sqdev/p, "
       "F_dev0 = Fqdev), with the laws %s at w = %s (kumar-2014 Tables A1 "
       "and 3 interpolated in w). P is in units of k/(2<r>) (kumar-2014 Eq. "
       "9), as the state's pnd.",
       st->nrows - first, table_str(st, first, "step"), m.nrows, pset, wbuf);
  static const char *const h1[] = { "quantity", "column", "value", "at t" };
  numbers_begin(R, h1, 4);
  static const struct {
    const char *label, *col, *at;
  } q[] = { { "rms of (P - P_dem)/P_dem", "rms_dP_rel", NULL },
            { "largest |P - P_dem|/P_dem", "max_dP_rel", "t_max_dP" },
            { "rms of s_dev - s_dev_dem", "rms_ds", NULL },
            { "largest |s_dev - s_dev_dem|", "max_ds", "t_max_ds" },
            { NULL, NULL, NULL } };
  for (int i = 0; q[i].label; i++) {
    row_begin(R, q[i].label);
    cell_text(R, q[i].col);
    cell_num(R, "model-deviation.tsv", &d, 0, q[i].col);
    if (q[i].at)
      cell_num(R, "model-deviation.tsv", &d, 0, q[i].at);
    else
      cell_text(R, "");
    row_end(R);
  }
  numbers_end(R);
  static const quantity r[] = { { "time of the path", "t" },
                                { "volume fraction", "nu" },
                                { "volumetric strain", "eps_v" },
                                { "deviatoric strain", "eps_dev" },
                                { "pressure, model", "P" },
                                { "pressure, DEM", "P_dem" },
                                { "stress ratio, model", "s_dev" },
                                { "stress ratio, DEM", "s_dev_dem" },
                                { "deviatoric fabric, model", "F_dev" },
                                { "deviatoric fabric, DEM", "F_dev_dem" },
                                { NULL, NULL } };
  first_last(R, "column", "model.tsv", &m, r);
  static const char *const c1[] = { "P", "P_dem", NULL };
  static const char *const t1[]
      = { "P, model (Eq. 15)", "P_dem = pnd, DEM", NULL };
  chart_table(R, &m, "model.tsv", "t", tcol, "model-pressure",
              "pressure in k/(2<r>)", c1, t1,
              "The pressure along the measured path: the model's P against "
              "the DEM's pnd (granum-model(1) --compare: P, P_dem).");
  static const char *const c2[] = { "s_dev", "s_dev_dem", NULL };
  static const char *const t2[]
      = { "s_dev, model", "s_dev_dem = sqdev/p, DEM", NULL };
  chart_table(R, &m, "model.tsv", "eps_dev", "deviatoric strain eps_dev",
              "model-sdev", "signed stress ratio s_dev", c2, t2,
              "The signed deviatoric stress ratio against the deviatoric "
              "strain (kumar-2014 Fig. 12(a) axes): the model's s_dev against "
              "the DEM's sqdev/p; points in the order of the path, so that a "
              "loading-unloading cycle draws a loop.");
  link_table(R, "model-path.tsv",
             "the rows of state.tsv the model is driven along");
  link_table(R, "model.tsv",
             "granum model --compare: the prediction beside the measured "
             "values, one row per snapshot");
  link_table(R, "model-deviation.tsv",
             "granum model --deviation: the rms and largest differences");
  table_free(&m);
  table_free(&d);
}

/* ---- the directory
 * -------------------------------------------------------------- */
static int
rm_one(const char *p, const struct stat *sb, int flag, struct FTW *ftw)
{
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(p);
}

static void
rm_tree(const char *dir)
{
  nftw(dir, rm_one, 16, FTW_DEPTH | FTW_PHYS);
}

/* Replace R->outdir by the finished R->tmp. */
static int
commit_dir(report *R)
{
  struct stat sb;
  char old[PATH_MAX];
  old[0] = '\0';
  if (lstat(R->outdir, &sb) == 0) {
    if (!S_ISDIR(sb.st_mode)) {
      cli_error(&R->c, "%s exists and is not a directory", R->outdir);
      return -1;
    }
    snprintf(old, sizeof old, "%s.old.XXXXXX", R->outdir);
    if (!mkdtemp(old) || rename(R->outdir, old) != 0) {
      cli_error(&R->c, "%s: cannot move the old report aside: %s", R->outdir,
                strerror(errno));
      if (old[0])
        rmdir(old);
      return -1;
    }
  }
  if (rename(R->tmp, R->outdir) != 0) {
    cli_error(&R->c, "%s: %s", R->outdir, strerror(errno));
    if (old[0])
      rename(old, R->outdir);
    return -1;
  }
  if (old[0])
    rm_tree(old);
  return 0;
}

static void
page_begin(report *R)
{
  const char *title = R->title ? R->title : "granum report";
  if (R->format == FMT_MD) {
    fputs("# ", R->page);
    put_text(R, title);
    fputs("\n\n", R->page);
    return;
  }
  fputs(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>",
      R->page);
  put_text(R, title);
  fputs("</title>\n<style>\n"
        "body{font-family:sans-serif;max-width:62em;margin:1em auto;padding:0 "
        "1em;color:#222;line-height:1.4}\n"
        "h1{font-size:1.6em;border-bottom:2px solid #446}h2{font-size:1.25em;"
        "margin-top:2em;border-bottom:1px solid #aab}\n"
        "table.num{border-collapse:collapse;margin:0.6em 0}table.num "
        "td,table.num th{border:1px solid #ccd;padding:0.15em "
        "0.6em}table.num th{background:#eef}\n"
        "td.n{text-align:right;font-family:monospace}\n"
        "p.missing{color:#844;font-style:italic}p.tab{font-size:0.9em}\n"
        "figure{margin:1em 0}figure svg{max-width:100%;height:auto}"
        "figcaption{font-size:0.9em;color:#444}\n"
        "pre{background:#f4f4f8;padding:0.5em;overflow-x:auto;font-size:0."
        "85em}\n"
        "</style>\n</head>\n<body>\n<h1>",
        R->page);
  put_text(R, title);
  fputs("</h1>\n", R->page);
}

static void
page_provenance(report *R)
{
  if (R->format == FMT_HTML) {
    fprintf(R->page, "<p>Made by granum report %s with the command:</p>\n<pre>",
            gn_version());
    put_text(R, R->c.cmdline);
    fputs("</pre>\n<p>Every number on this page is a cell of one of the "
          "tables in this directory (each with its own provenance lines); "
          "man granum-report documents each.</p>\n",
          R->page);
  } else {
    fprintf(R->page, "Made by granum report %s with the command:\n\n    ",
            gn_version());
    put_text(R, R->c.cmdline);
    fputs("\n\nEvery number is a cell of one of the tables in this directory; "
          "man granum-report documents each.\n\n",
          R->page);
  }
}

static void
page_end(report *R)
{
  if (R->format == FMT_HTML)
    fputs("<p class=\"tab\">The log of every command run: <a "
          "href=\"report.log\">report.log</a>.</p>\n</body>\n</html>\n",
          R->page);
  else
    fputs("The log of every command run: [report.log](report.log).\n", R->page);
}

/* ---- options
 * ----------------------------------------------------------------- */
static const char usage_head[]
    = "Usage: granum report [OPTIONS] DUMP... -o DIR\n"
      "The state of every snapshot of DEM dumps, held against the theory, as\n"
      "one directory: the tables, gnuplot charts (SVG, PNG) and a page\n"
      "(DIR/index.html, or index.md) whose every number man granum-report\n"
      "documents.\n"
      "\n"
      "Input:\n";
static const char usage_text[]
    = "      --walls FILE       wall contacts: LIGGGHTS's compute\n"
      "                         wall/gran/local (granum state --walls)\n"
      "      --walls-keys KEYS  that compute's keywords (--walls-keys)\n"
      "      --from-state       the FILEs are granum state tables, not dumps\n"
      "\n"
      "State (passed to granum state; granum-state(1)):\n"
      "      --cmin N           rattler: fewer than N contacts [4] (also\n"
      "                         polar sizes)\n"
      "      --single-pass      one rattler test (also polar sizes)\n"
      "      --normal dump|branch contact normal (also granum polar)\n"
      "                         [branch]\n"
      "      --region R         the state of a region [the box]\n"
      "      --weight W         volume or centre [volume]\n"
      "      --volume V         divide by V instead of the box volume\n"
      "      --external         the per-particle force residual as a\n"
      "                         boundary stress (also granum cg)\n"
      "      --gravity GX,GY,GZ taken out of that residual (also cg)\n"
      "\n"
      "Report:\n"
      "  -o, --output DIR       the report's directory (required); replaced\n"
      "                         only when the new report is complete\n"
      "      --section LIST     sections to make: "
      "read,state,theory,polar,pdf,\n"
      "                         sizes,cg,model or all [all]\n"
      "      --theory SET       kumar2014:iso|uni|dev or none [kumar2014:iso]\n"
      "      --w W              width r_max/r_min for the theory [from the\n"
      "                         radii of the first snapshot]\n"
      "      --mu X             friction coefficient (granum state --mu)\n"
      "      --k X              normal stiffness for the non-dimensional\n"
      "                         pressure (granum state --k) [none]\n"
      "      --axis A           reference axis x, y, z or a,b,c [z]\n"
      "      --cg-axis A        the profiles' axis x, y or z [z when the box\n"
      "                         is not periodic along z, else the first\n"
      "                         non-periodic axis, else that of --axis, else\n"
      "                         z]\n"
      "      --cg-width W       the profiles' Gaussian width [<r> of the last\n"
      "                         snapshot]\n"
      "      --title TEXT       the page's title [granum report]\n"
      "      --format html|md   the page: HTML with inline SVG, or Markdown\n"
      "                         with PNG images [html]\n"
      "      --progress         a progress line on stderr: the stage and the\n"
      "                         fraction done [when a terminal]\n"
      "  -h, --help             print this help and exit\n"
      "  -V, --version          print the version and exit\n"
      "\n"
      "`man granum-report` documents every section, chart and number.\n";

enum {
  OPT_FROM_STATE = CLI_OPT_FIRST_FREE,
  OPT_SECTION,
  OPT_THEORY,
  OPT_W,
  OPT_MU,
  OPT_K,
  OPT_AXIS,
  OPT_CG_WIDTH,
  OPT_CG_AXIS,
  OPT_CMIN,
  OPT_SINGLE,
  OPT_NORMAL,
  OPT_REGION,
  OPT_WEIGHT,
  OPT_VOLUME,
  OPT_EXTERNAL,
  OPT_GRAVITY,
  OPT_TITLE,
  OPT_FORMAT,
  OPT_PROGRESS
};

static int
parse_sections(const char *s)
{
  if (strcmp(s, "all") == 0)
    return SEC_ALL;
  int bits = 0;
  char buf[256];
  snprintf(buf, sizeof buf, "%s", s);
  char *save = NULL;
  for (char *tok = strtok_r(buf, ",", &save); tok;
       tok = strtok_r(NULL, ",", &save)) {
    int found = 0;
    for (int i = 0; section_names[i].name; i++)
      if (strcmp(tok, section_names[i].name) == 0) {
        bits |= section_names[i].bit;
        found = 1;
      }
    if (!found)
      return -1;
  }
  return bits ? bits : -1;
}

/* An absolute path for the children, which run in the report's directory:
 * realpath(3), or for a wildcard (a file series the children expand) the
 * working directory prepended.  malloc'ed; NULL with errno set. */
static char *
absolute(const char *path)
{
  char *p = realpath(path, NULL);
  if (p || !strpbrk(path, "*?["))
    return p;
  char cwd[PATH_MAX];
  if (path[0] == '/')
    return strdup(path);
  if (!getcwd(cwd, sizeof cwd))
    return NULL;
  size_t n = strlen(cwd) + strlen(path) + 2;
  if ((p = malloc(n)))
    snprintf(p, n, "%s/%s", cwd, path);
  return p;
}

/* The state tables of --from-state, their rows in turn (the first's '#'
 * lines and column names), into memory: read before the temporary
 * directory exists, so that a slow pipe can be interrupted as any
 * command.  0 on success. */
static int
read_state_tables(report *R, char **buf, size_t *len)
{
  size_t cap = 0;
  *buf = NULL;
  *len = 0;
  for (int i = 0; i < R->nfiles; i++) {
    /* plain or gzip'ed, a file or stdin ("-"), as every table reader */
    int fd = strcmp(R->files[i], "-") ? -1 : dup(0);
    gzFile in = strcmp(R->files[i], "-") ? gzopen(R->files[i], "rb")
                : fd >= 0                ? gzdopen(fd, "rb")
                                         : NULL;
    if (!in) {
      cli_error(&R->c, "%s: %s", R->files[i], strerror(errno));
      if (fd >= 0)
        close(fd);
      return -1;
    }
    char line[65536];
    int names_seen = 0;
    while (gzgets(in, line, sizeof line)) {
      /* the '#' lines and the names of the first table only */
      if (line[0] == '#') {
        if (i > 0)
          continue;
      } else if (!names_seen) {
        names_seen = 1;
        if (i > 0)
          continue;
      }
      size_t n = strlen(line);
      if (*len + n + 1 > cap) {
        size_t nc = cap ? 2 * cap : 65536;
        while (nc < *len + n + 1)
          nc *= 2;
        char *nb = realloc(*buf, nc);
        if (!nb) {
          gzclose(in);
          cli_error(&R->c, "%s: out of memory", R->files[i]);
          return -1;
        }
        *buf = nb;
        cap = nc;
      }
      memcpy(*buf + *len, line, n + 1);
      *len += n;
    }
    int zerr;
    gzerror(in, &zerr);
    gzclose(in);
    if (zerr != Z_OK && zerr != Z_STREAM_END) {
      cli_error(&R->c, "%s: read error (a damaged gzip file?)", R->files[i]);
      return -1;
    }
  }
  return 0;
}

/* The first snapshot's box (for the profile's axis): stop after one. */
static int
box_of_first(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
             gn_errctx *e)
{
  (void)pos;
  (void)e;
  *(gn_box *)user = s->box;
  return CLI_LOOP_STOP;
}

int
main_report(int argc, char **argv)
{
  report R;
  memset(&R, 0, sizeof R);
  cli_init(&R.c, "report", argc, argv);
  cli_loop_init(&R.L);
  R.sections = SEC_ALL;
  R.theory = "kumar2014:iso";
  R.format = FMT_HTML;
  R.progress = CLI_PROGRESS_AUTO;
  R.t0 = cli_now();
  R.cg_axis = -1;
  static const struct option longopts[]
      = { CLI_INPUT_LONGOPTS,
          CLI_WALLS_LONGOPTS,
          { "from-state", no_argument, NULL, OPT_FROM_STATE },
          { "output", required_argument, NULL, 'o' },
          { "section", required_argument, NULL, OPT_SECTION },
          { "theory", required_argument, NULL, OPT_THEORY },
          { "w", required_argument, NULL, OPT_W },
          { "mu", required_argument, NULL, OPT_MU },
          { "k", required_argument, NULL, OPT_K },
          { "axis", required_argument, NULL, OPT_AXIS },
          { "cg-width", required_argument, NULL, OPT_CG_WIDTH },
          { "cg-axis", required_argument, NULL, OPT_CG_AXIS },
          { "cmin", required_argument, NULL, OPT_CMIN },
          { "single-pass", no_argument, NULL, OPT_SINGLE },
          { "normal", required_argument, NULL, OPT_NORMAL },
          { "region", required_argument, NULL, OPT_REGION },
          { "weight", required_argument, NULL, OPT_WEIGHT },
          { "volume", required_argument, NULL, OPT_VOLUME },
          { "external", no_argument, NULL, OPT_EXTERNAL },
          { "gravity", required_argument, NULL, OPT_GRAVITY },
          { "title", required_argument, NULL, OPT_TITLE },
          { "format", required_argument, NULL, OPT_FORMAT },
          { "progress", no_argument, NULL, OPT_PROGRESS },
          { "help", no_argument, NULL, 'h' },
          { "version", no_argument, NULL, 'V' },
          { NULL, 0, NULL, 0 } };
  double wval = NAN;
  int opt;
  while ((opt = cli_getopt(&R.c, argc, argv, ":F:o:hV", longopts)) != -1) {
    double x;
    switch (opt) {
    case 'h':
      fputs(usage_head, stdout);
      cli_input_help(stdout);
      fputs(usage_text, stdout);
      return 0;
    case 'V':
      return cli_version(&R.c);
    case 'F':
    case CLI_OPT_INFORMAT:
      R.in_format = optarg;
      cli_input_option(&R.c, &R.L.in, opt, optarg);
      break;
    case CLI_OPT_CONTACTS: /* kept in cli_contacts() in the order given */
    case CLI_OPT_MAP:
    case CLI_OPT_PRESET:
    case CLI_OPT_DEDUP:
      cli_input_option(&R.c, &R.L.in, opt, optarg);
      if (opt == CLI_OPT_MAP)
        R.map = optarg;
      else if (opt == CLI_OPT_PRESET)
        R.preset = optarg;
      else if (opt == CLI_OPT_DEDUP)
        R.dedup = 1;
      break;
    case OPT_FROM_STATE:
      R.from_state = 1;
      break;
    case CLI_OPT_WALLS:
      R.user_walls = optarg;
      break;
    case CLI_OPT_WALLS_KEYS:
      R.walls_keys = optarg;
      break;
    case OPT_CG_AXIS:
      R.cg_axis = cli_option_pick(&R.c, "cg-axis", optarg,
                                  (const char *const[]){ "x", "y", "z", NULL });
      break;
    case OPT_CMIN: {
      int n;
      cli_option_int(&R.c, "cmin", optarg, 1, 1000000, &n);
      R.cmin = optarg;
      break;
    }
    case OPT_SINGLE:
      R.single_pass = 1;
      break;
    case OPT_NORMAL:
      cli_option_pick(&R.c, "normal", optarg,
                      (const char *const[]){ "dump", "branch", NULL });
      R.normal = optarg;
      break;
    case OPT_REGION:
      R.region = optarg;
      break;
    case OPT_WEIGHT:
      cli_option_pick(&R.c, "weight", optarg,
                      (const char *const[]){ "volume", "centre", NULL });
      R.weight = optarg;
      break;
    case OPT_VOLUME:
      cli_option_double(&R.c, "volume", optarg, CLI_POSITIVE, &x);
      R.volume = optarg;
      break;
    case OPT_EXTERNAL:
      R.external = 1;
      break;
    case OPT_GRAVITY: {
      double g[3];
      cli_option_vec3(&R.c, "gravity", optarg, "GX,GY,GZ", g);
      R.gravity = optarg;
      break;
    }
    case 'o':
      R.outdir = optarg;
      break;
    case OPT_SECTION:
      R.sections = parse_sections(optarg);
      if (R.sections < 0)
        cli_usage(&R.c,
                  "--section: '%s' is not a list of read, state, "
                  "theory, polar, pdf, sizes, cg, model or all",
                  optarg);
      break;
    case OPT_THEORY:
      if (strcmp(optarg, "none") != 0 && strcmp(optarg, "kumar2014:iso") != 0
          && strcmp(optarg, "kumar2014:uni") != 0
          && strcmp(optarg, "kumar2014:dev") != 0)
        cli_usage(&R.c,
                  "--theory: '%s' is not kumar2014:iso, "
                  "kumar2014:uni, kumar2014:dev or none",
                  optarg);
      R.theory = optarg;
      break;
    case OPT_W:
      cli_option_double(&R.c, "w", optarg, CLI_WIDTH, &wval);
      R.w_opt = optarg;
      break;
    case OPT_MU:
      cli_option_double(&R.c, "mu", optarg, CLI_NONNEG, &x);
      R.mu = optarg;
      break;
    case OPT_K:
      cli_option_double(&R.c, "k", optarg, CLI_POSITIVE, &x);
      R.k = optarg;
      break;
    case OPT_AXIS: {
      double ax[3];
      if (strcmp(optarg, "x") && strcmp(optarg, "y") && strcmp(optarg, "z")
          && cli_parse_axis(optarg, ax) != 0)
        cli_usage(&R.c, "--axis: '%s' is not x, y, z or a,b,c", optarg);
      R.axis = optarg;
      break;
    }
    case OPT_CG_WIDTH:
      cli_option_double(&R.c, "cg-width", optarg, CLI_POSITIVE, &x);
      R.cg_width = optarg;
      break;
    case OPT_TITLE:
      R.title = optarg;
      break;
    case OPT_FORMAT:
      switch (cli_option_pick(&R.c, "format", optarg,
                              (const char *const[]){ "html", "md", NULL })) {
      case 0:
        R.format = FMT_HTML;
        break;
      case 1:
        R.format = FMT_MD;
        break;
      }
      break;
    case OPT_PROGRESS:
      R.progress = 1;
      break;
    default: /* '?' or ':': cli_getopt collected the usage error */
      break;
    }
  }
  R.nfiles = argc - optind;
  R.files = argv + optind;
  R.ncontacts = cli_contacts(&R.user_contacts);
  if (!R.outdir)
    cli_usage(&R.c, "-o DIR is required (the report is a directory)");
  if (R.nfiles == 0)
    cli_usage(&R.c, "no input: give one or more dumps (or state tables "
                    "with --from-state)");
  if (R.from_state
      && (R.ncontacts || R.map || R.preset || R.in_format || R.dedup
          || R.user_walls || R.walls_keys))
    cli_usage(&R.c, "--from-state reads tables: the dump options -F, "
                    "--contacts, --map, --preset, --dedup, --walls, "
                    "--walls-keys do not apply");
  if (R.from_state
      && (R.cmin || R.single_pass || R.normal || R.region || R.weight
          || R.volume || R.external || R.gravity))
    cli_usage(&R.c, "--from-state reads tables: the state options --cmin, "
                    "--single-pass, --normal, --region, --weight, --volume, "
                    "--external, --gravity go to granum state, whose table "
                    "the report reads");
  /* the dumps expanded (wildcards) and paired with their contact files,
   * as every command that reads them does: a series without partners is
   * the same usage error here */
  if (!R.from_state && R.nfiles > 0 && !R.c.nerrors)
    cli_loop_files(&R.c, &R.L, R.nfiles, R.files);
  if (R.c.nerrors)
    return cli_usage_exit(&R.c);
  if (R.progress == CLI_PROGRESS_AUTO)
    R.progress = isatty(STDERR_FILENO);
  /* the stages: state, poly (dumps), then one per section */
  R.nstages = 1 + !R.from_state;
  for (int i = 0; section_names[i].name; i++)
    R.nstages += (R.sections & section_names[i].bit) != 0;

  find_self(&R, argv[0]);
  /* DIR a file, not a directory: said now, not after the whole report (the
   * commit checks again: it may appear meanwhile) */
  struct stat osb;
  if (lstat(R.outdir, &osb) == 0 && !S_ISDIR(osb.st_mode)) {
    cli_error(&R.c, "%s exists and is not a directory", R.outdir);
    return CLI_EXIT_INPUT;
  }
  R.stdin_at = -1;
  int from_stdin = 0;
  for (int i = 0; i < R.L.nfiles; i++)
    from_stdin |= strcmp(R.L.files[i], "-") == 0;
  if (!R.from_state && from_stdin && stdin_keep(&R) != 0)
    return CLI_EXIT_INPUT;
  char *stbuf = NULL;
  size_t stlen = 0;
  if (R.from_state && read_state_tables(&R, &stbuf, &stlen) != 0) {
    free(stbuf);
    return CLI_EXIT_INPUT;
  }
  /* the directory being written: a sibling of DIR; from here on a
   * signal removes it (signals_hold) */
  signals_hold();
  snprintf(R.tmp, sizeof R.tmp, "%s.tmp.XXXXXX", R.outdir);
  if (!mkdtemp(R.tmp)) {
    cli_error(&R.c, "%s: cannot make a directory beside it: %s", R.outdir,
              strerror(errno));
    signals_release();
    free(stbuf);
    return CLI_EXIT_INPUT;
  }
  /* the children get absolute input paths (they run in the directory) */
  char **abs = calloc((size_t)R.nfiles + 1, sizeof *abs);
  char **abs_contacts = calloc((size_t)R.ncontacts + 1, sizeof *abs_contacts);
  int status = CLI_EXIT_INPUT;
  if (!abs || !abs_contacts)
    goto done;
  for (int i = 0; i < R.nfiles; i++) {
    abs[i] = R.files[i][0] == '/' || strcmp(R.files[i], "-") == 0
                 ? strdup(R.files[i])
                 : absolute(R.files[i]);
    if (!abs[i]) {
      cli_error(&R.c, "%s: %s", R.files[i], strerror(errno));
      goto done;
    }
  }
  for (int i = 0; i < R.ncontacts; i++) {
    abs_contacts[i] = absolute(R.user_contacts[i]);
    if (!abs_contacts[i]) {
      cli_error(&R.c, "%s: %s", R.user_contacts[i], strerror(errno));
      goto done;
    }
  }
  if (R.user_walls && !(R.walls = absolute(R.user_walls))) {
    cli_error(&R.c, "%s: %s", R.user_walls, strerror(errno));
    goto done;
  }
  if (!R.from_state) {
    /* the first particle file and its partner, for poly --dump */
    const char *f0 = R.L.nfiles ? R.L.files[0] : "-";
    const char *c0 = R.L.contacts ? R.L.contacts[0] : R.L.in.path2;
    R.first_dump = strcmp(f0, "-") ? absolute(f0) : strdup(f0);
    R.first_contacts = c0 ? absolute(c0) : NULL;
    if (!R.first_dump || (c0 && !R.first_contacts)) {
      cli_error(&R.c, "%s: %s", R.first_dump ? c0 : f0, strerror(errno));
      goto done;
    }
  }
  char **user_files = R.files;
  R.user_files = user_files;
  R.files = abs;
  R.contacts = abs_contacts;
  in_dir(&R, R.logpath, sizeof R.logpath, "report.log");
  R.have_gnuplot = gp_start(&R) == 0;

  /* 1. the state of every snapshot */
  progress(&R, "state");
  table st = { 0 }, poly = { 0 };
  char path[PATH_MAX];
  in_dir(&R, path, sizeof path, "state.tsv");
  if (R.from_state) {
    FILE *out = fopen(path, "w");
    int ok = out && fwrite(stbuf, 1, stlen, out) == stlen;
    if (out && fclose(out) != 0)
      ok = 0;
    if (!ok) {
      progress_end(&R, 0);
      cli_error(&R.c, "%s: %s", path, strerror(errno));
      goto done;
    }
  } else {
    args A = { 0 };
    args_granum(&R, &A, "state");
    args_input(&R, &A);
    arg_opt(&A, "--mu", R.mu);
    arg_opt(&A, "--k", R.k);
    arg_opt(&A, "--axis", R.axis);
    arg_opt(&A, "--cmin", R.cmin);
    if (R.single_pass)
      arg(&A, "--single-pass");
    arg_opt(&A, "--normal", R.normal);
    arg_opt(&A, "--region", R.region);
    arg_opt(&A, "--weight", R.weight);
    arg_opt(&A, "--volume", R.volume);
    if (R.external)
      arg(&A, "--external");
    arg_opt(&A, "--gravity", R.gravity);
    args_add(&A, "-o", "state.tsv", END);
    args_files(&R, &A);
    int rc = run(&R, NULL, &A);
    if (rc != 0) {
      /* the input is bad: say what granum state said */
      progress_end(&R, 0);
      cli_error(&R.c,
                "granum state failed on the input (exit %d); its "
                "message:",
                rc);
      FILE *log = fopen(R.logpath, "r");
      if (log) {
        char line[1024];
        while (fgets(line, sizeof line, log))
          if (line[0] != '$')
            fputs(line, stderr);
        fclose(log);
      }
      status = rc == 2   ? CLI_EXIT_USAGE
               : rc == 3 ? CLI_EXIT_NUMERIC
                         : CLI_EXIT_INPUT;
      goto done;
    }
  }
  if (table_load(path, &st) != 0 || st.nrows == 0) {
    progress_end(&R, 0);
    cli_error(&R.c, "%s: no snapshot could be read", user_files[0]);
    table_free(&st);
    goto done;
  }
  if (table_col(&st, "step") < 0 || table_col(&st, "nu") < 0) {
    progress_end(&R, 0);
    cli_error(&R.c, "%s: not a granum state table (no step or nu column)",
              user_files[0]);
    table_free(&st);
    goto done;
  }

  /* 2. the size distribution from the first snapshot's radii */
  int poly_ok = 0;
  if (!R.from_state) {
    progress(&R, "poly");
    args A = { 0 };
    args_cmd(&R, &A, "poly", "--dump", R.first_dump, END);
    arg_opt(&A, "-F", R.in_format);
    arg_opt(&A, "--contacts", R.first_contacts);
    arg_opt(&A, "--map", R.map);
    arg_opt(&A, "--preset", R.preset);
    if (R.dedup)
      arg(&A, "--dedup");
    args_add(&A, "-o", "poly.tsv", END);
    in_dir(&R, path, sizeof path, "poly.tsv");
    poly_ok = run(&R, NULL, &A) == 0 && table_load(path, &poly) == 0
              && poly.nrows > 0;
  }
  double w = isfinite(wval) || R.w_opt ? wval
             : poly_ok                 ? table_get(&poly, 0, "w")
                                       : NAN;

  /* 3. the page */
  in_dir(&R, path, sizeof path,
         R.format == FMT_HTML ? "index.html" : "index.md");
  R.page = fopen(path, "w");
  if (!R.page) {
    progress_end(&R, 0);
    cli_error(&R.c, "%s: %s", path, strerror(errno));
    table_free(&st);
    table_free(&poly);
    goto done;
  }
  page_begin(&R);
  page_provenance(&R);
  state_notes(&R);
  if (!R.have_gnuplot)
    missing(&R, "every chart: gnuplot was not found (the tables and the "
                "charts' scripts are written all the same)");
  if (R.sections & SEC_READ) {
    progress(&R, "section read");
    section_read(&R, &st, &poly, poly_ok);
  }
  if (R.sections & SEC_STATE) {
    progress(&R, "section state");
    section_state(&R, &st);
  }
  if (R.sections & SEC_THEORY) {
    progress(&R, "section theory");
    section_theory(&R, &st, w);
  }
  int have_polar = (R.sections & (SEC_POLAR | SEC_PDF | SEC_SIZES))
                   && !R.from_state && has_command(&R, "polar");
  for (size_t i = 0; i < st.nrows; i++)
    R.total_contacts += (long)fmax(0, table_get(&st, i, "contacts"));
  if (R.sections & SEC_POLAR) {
    progress(&R, "section polar");
    section_polar(&R, have_polar);
  }
  if (R.sections & SEC_PDF) {
    progress(&R, "section pdf");
    section_pdf(&R, have_polar);
  }
  if (R.sections & SEC_SIZES) {
    progress(&R, "section sizes");
    section_sizes(&R, have_polar);
  }
  if (R.sections & SEC_CG) {
    progress(&R, "section cg");
    gn_box box;
    int box_ok = 0;
    if (!R.from_state) {
      R.L.progress = 0;
      stdin_rewind(&R);
      box_ok = cli_loop_run(&R.c, &R.L, box_of_first, &box) == CLI_EXIT_OK;
    }
    section_cg(&R, &st, box_ok ? &box : NULL);
  }
  if (R.sections & SEC_MODEL) {
    progress(&R, "section model");
    section_model(&R, &st, w);
  }
  page_end(&R);
  table_free(&st);
  table_free(&poly);
  if (ferror(R.page) | (fclose(R.page) != 0)) {
    R.page = NULL;
    progress_end(&R, 0);
    cli_error(&R.c, "%s: write error", path);
    goto done;
  }
  R.page = NULL;
  gp_end(0);
  stop_if_signalled(&R);
  if (commit_dir(&R) != 0) {
    progress_end(&R, 0);
    goto done;
  }
  R.tmp[0] = '\0';
  progress_end(&R, 1);
  printf("%s/%s\n", R.outdir, R.format == FMT_HTML ? "index.html" : "index.md");
  status = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_INPUT;
  R.files = user_files;
done:
  gp_end(0);
  if (R.page)
    fclose(R.page);
  if (R.tmp[0])
    rm_tree(R.tmp);
  signals_release();
  if (abs)
    for (int i = 0; i < R.nfiles; i++)
      free(abs[i]);
  free(abs);
  if (abs_contacts)
    for (int i = 0; i < R.ncontacts; i++)
      free(abs_contacts[i]);
  free(abs_contacts);
  free(R.first_dump);
  free(R.first_contacts);
  free(R.walls);
  free(stbuf);
  return status;
}
