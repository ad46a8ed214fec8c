/* loop.c -- the snapshot loop of the subcommands that read DEM dumps: files
 * -> reader -> one callback per snapshot, a progress line, the error
 * report and the "# incomplete:" line of a table (see cli.h). */
#include <config.h>

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

void
cli_loop_init(cli_loop *L)
{
  memset(L, 0, sizeof *L);
  gn_io_reader_opts_init(&L->in);
}

void
cli_loop_files(cli_ctx *c, cli_loop *L, int nfiles, char **files)
{
  L->nfiles = nfiles;
  L->files = files;
  if (L->in.path2 && nfiles > 1)
    cli_usage(c, "--contacts goes with one particle file, not %d", nfiles);
}

typedef struct {
  const cli_ctx *c;
  int on;
  double last; /* time of the last report; 0 = none yet */
} progress;

static double
now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void
progress_step(progress *p, long nsnap, long step)
{
  if (!p->on)
    return;
  double t = now();
  if (t - p->last >= 0.5) {
    fprintf(stderr, "\rgranum %s: %ld snapshots, step %ld", p->c->cmd, nsnap,
            step);
    p->last = t;
  }
}

/* Read one file to its end (or to the first error or stop): a status. */
static int
one_file(cli_loop *L, gn_io_reader_opts *in, cli_loop_pos *pos, progress *pg,
         cli_loop_fn fn, void *user, gn_snapshot *s, gn_errctx *e)
{
  gn_io_reader *rd = NULL;
  int rc = gn_io_reader_open(&rd, in, e);
  if (rc != GN_OK)
    return rc;
  pos->file_index = 0;
  while ((rc = gn_io_reader_next(rd, s, e)) == GN_OK) {
    pos->index = L->nsnap;
    rc = fn(user, s, pos, e);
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
    progress_step(pg, L->nsnap, s->step);
    if (rc == CLI_LOOP_STOP)
      break;
  }
  /* an input without a single snapshot (an empty or comment-only file) is
   * an error, not an empty table */
  if (rc == GN_EOF && pos->file_index == 0 && !L->allow_empty)
    rc = gn_error_set(e, GN_EFORMAT, pos->label, 0, "no snapshot in the input");
  /* --dedup: say in the table how many listings were dropped */
  size_t merged = gn_io_reader_merged(rd);
  L->merged += merged;
  if (merged && L->table)
    gn_table_comment(L->table,
                     "%s: %zu repeated contact listings dropped "
                     "(--dedup)",
                     pos->label, merged);
  gn_io_reader_close(&rd);
  return rc;
}

int
cli_loop_run(const cli_ctx *c, cli_loop *L, cli_loop_fn fn, void *user)
{
  progress pg = { c,
                  L->progress == CLI_PROGRESS_AUTO ? isatty(STDERR_FILENO)
                                                   : L->progress != 0,
                  0 };
  gn_snapshot s;
  gn_snapshot_init(&s);
  gn_errctx e;
  gn_errctx_clear(&e);
  L->nsnap = 0;
  int rc = GN_OK, nf = L->nfiles ? L->nfiles : 1;
  for (int f = 0; f < nf && rc != CLI_LOOP_STOP; f++) {
    gn_io_reader_opts in = L->in;
    in.path = L->nfiles ? L->files[f] : "-";
    cli_loop_pos pos = { strcmp(in.path, "-") ? in.path : "<stdin>", f, 0, 0 };
    rc = one_file(L, &in, &pos, &pg, fn, user, &s, &e);
    if (rc < 0)
      break;
  }
  gn_snapshot_free(&s);
  if (rc >= 0) { /* GN_OK, GN_EOF or CLI_LOOP_STOP */
    if (pg.on && pg.last > 0)
      fprintf(stderr, "\rgranum %s: %ld snapshots, done\n", c->cmd, L->nsnap);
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
