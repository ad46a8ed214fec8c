/* granum-state.c -- `granum state`: the micro-macro state of every snapshot
 * of a DEM dump, one row per snapshot (granum-state(1)).  Options and the
 * printing; the physics is in lib/state/state.c, the columns and their
 * quantities in lib/state/columns.c (gn_state.h, "Columns"). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_state.h>
#include <granum/gn_io.h>
#include <granum/gn_tensor.h>

/* At most this many columns (gn_state_column_count() is checked). */
#define MAXCOLS 256

/* The reference box of the strain columns. */
enum { REF_FIRST = 0, REF_STEP = 1, REF_FILE = 2 };

typedef struct {
  cli_output out;
  cli_loop loop;          /* the dump options and FILE operands */
  int jobs;               /* --jobs: analysing threads [1] */
  gn_state_opts st;       /* with --k, --axis, --mode */
  const char *only;       /* --only NAMES */
  const char *strain_ref; /* --strain-ref STEP|FILE */
  int ref_kind;           /* REF_FIRST, REF_STEP, REF_FILE */
  long ref_step;          /* REF_STEP */
  int list;               /* --list-columns */
  size_t cols[MAXCOLS];   /* the columns to print (gn_state_column indices) */
  gn_region region;       /* --region */
  size_t ncols;
} state_opts;

static void
usage(FILE *fp)
{
  fputs(
      "Usage: granum state [OPTIONS] [FILE...]\n"
      "The micro-macro state of every snapshot of a DEM dump, one row per\n"
      "snapshot: volume fraction, coordination number and rattlers, stress\n"
      "(imole-2014 Eq. 12) and fabric (Eqs. 15, 16) with their decomposition,\n"
      "strong/weak and sliding/sticking contacts.  FILE '-' or none: stdin.\n"
      "\n"
      "Input:\n",
      fp);
  cli_input_help(fp);
  cli_walls_help(fp);
  fputs(
      "\n"
      "Analysis:\n"
      "      --only NAMES       print only these columns (comma list); only\n"
      "                         what they need is computed [all]\n"
      "      --list-columns     print the column names, one a line, and exit\n"
      "      --progress         a progress line on stderr [when a terminal]\n"
      "      --jobs N           analyse the snapshots on N threads (several\n"
      "                         files: a reader per thread; one file: one\n"
      "                         reader, N analysers); the same rows in the\n"
      "                         same order [1]\n"
      "      --cmin N           rattler: fewer than N contacts [4]\n"
      "      --single-pass      one rattler test, no iterative removal\n"
      "      --mu X             friction coefficient for sliding/sticking\n"
      "                         [none: those columns are nan]\n"
      "      --slide-tol X      sliding when |ft| >= mu fn (1 - X) [1e-9]\n"
      "      --strong-tol X     strong when fn > <fn> + X |<fn>| [1e-9]\n"
      "      --k X              normal stiffness k for pnd = 2<r>tr(s)/(3k)\n"
      "                         [none: pnd is nan]\n"
      "      --tension-positive stress with tension positive (LAMMPS, YADE)\n"
      "                         [compression positive]\n"
      "      --normal dump|branch contact normal of the fabrics and f_n: the\n"
      "                         dump's own (nx ny nz, YADE) or the branch\n"
      "                         direction [branch]\n"
      "      --axis A           reference axis of angles and signs: x, y, z "
      "or\n"
      "                         a,b,c [z]\n"
      "      --mode M           sign convention of sqdev, Fqdev: uniaxial,\n"
      "                         deviatoric or general [uniaxial]\n"
      "      --strain-ref REF   reference box of the strain columns: a step\n"
      "                         of the input (an integer) or the first\n"
      "                         snapshot of a dump FILE [the first snapshot]\n"
      "      --region R         the state of a region: X0:X1,Y0:Y1,Z0:Z1 (an\n"
      "                         empty range: the box's), slab:AXIS:LO:HI or\n"
      "                         cylinder:AXIS:C1,C2:R[:LO:HI] [the box]\n"
      "      --weight W         particles in the region by their volume\n"
      "                         inside (exact) or by their centre: volume or\n"
      "                         centre [volume]\n"
      "      --volume V         divide by V instead of the box volume (no\n"
      "                         --region)\n"
      "      --external         add the residual of the per-particle forces\n"
      "                         (fx fy fz) as a boundary stress (walls)\n"
      "      --gravity GX,GY,GZ body force per mass taken out of that\n"
      "                         residual [0,0,0]\n"
      "\n"
      "Output:\n" CLI_OUTPUT_HELP "\n"
      "Columns and equations: man granum-state.\n",
      fp);
}

enum {
  OPT_ONLY = CLI_OPT_FIRST_FREE,
  OPT_LIST,
  OPT_PROGRESS,
  OPT_CMIN,
  OPT_SINGLE,
  OPT_MU,
  OPT_SLIDE_TOL,
  OPT_STRONG_TOL,
  OPT_K,
  OPT_TENSION,
  OPT_NORMAL,
  OPT_AXIS,
  OPT_MODE,
  OPT_STRAIN_REF,
  OPT_REGION,
  OPT_WEIGHT,
  OPT_VOLUME,
  OPT_EXTERNAL,
  OPT_GRAVITY,
  OPT_JOBS
};

/* a column of gn_state's registry (cli_only_columns) */
static int
find_col(const char *name, void *ctx, size_t *k)
{
  (void)ctx;
  return gn_state_column_find(name, k) == GN_OK ? 0 : -1;
}

/* Returns -1 to continue, or an exit status. */
static int
parse(cli_ctx *c, state_opts *o, int argc, char **argv)
{
  static const struct option longopts[]
      = { CLI_OUTPUT_LONGOPTS,
          CLI_INPUT_LONGOPTS,
          CLI_WALLS_LONGOPTS,
          { "only", required_argument, NULL, OPT_ONLY },
          { "list-columns", no_argument, NULL, OPT_LIST },
          { "progress", no_argument, NULL, OPT_PROGRESS },
          { "jobs", required_argument, NULL, OPT_JOBS },
          { "cmin", required_argument, NULL, OPT_CMIN },
          { "single-pass", no_argument, NULL, OPT_SINGLE },
          { "mu", required_argument, NULL, OPT_MU },
          { "slide-tol", required_argument, NULL, OPT_SLIDE_TOL },
          { "strong-tol", required_argument, NULL, OPT_STRONG_TOL },
          { "k", required_argument, NULL, OPT_K },
          { "tension-positive", no_argument, NULL, OPT_TENSION },
          { "normal", required_argument, NULL, OPT_NORMAL },
          { "axis", required_argument, NULL, OPT_AXIS },
          { "mode", required_argument, NULL, OPT_MODE },
          { "strain-ref", required_argument, NULL, OPT_STRAIN_REF },
          { "region", required_argument, NULL, OPT_REGION },
          { "weight", required_argument, NULL, OPT_WEIGHT },
          { "volume", required_argument, NULL, OPT_VOLUME },
          { "external", no_argument, NULL, OPT_EXTERNAL },
          { "gravity", required_argument, NULL, OPT_GRAVITY },
          { NULL, 0, NULL, 0 } };
  int opt, done = -1;
  while ((opt = cli_dump_getopt(c, argc, argv, "ho:VF:", longopts, &o->out,
                                &o->loop, usage, &done))
         != -1) {
    switch (opt) {
    case OPT_ONLY:
      o->only = optarg;
      break;
    case OPT_LIST:
      o->list = 1;
      break;
    case OPT_PROGRESS:
      o->loop.progress = 1;
      break;
    case OPT_JOBS:
      cli_option_int(c, "jobs", optarg, 1, 256, &o->jobs);
      break;
    case OPT_CMIN:
      cli_option_int(c, "cmin", optarg, 1, 1000000, &o->st.cmin);
      break;
    case OPT_SINGLE:
      o->st.single_pass = 1;
      break;
    case OPT_MU:
      cli_option_double(c, "mu", optarg, CLI_NONNEG, &o->st.mu);
      break;
    case OPT_SLIDE_TOL:
      cli_option_double(c, "slide-tol", optarg, CLI_TOL01, &o->st.slide_tol);
      break;
    case OPT_STRONG_TOL:
      cli_option_double(c, "strong-tol", optarg, CLI_TOL01, &o->st.strong_tol);
      break;
    case OPT_K:
      cli_option_double(c, "k", optarg, CLI_POSITIVE, &o->st.k);
      break;
    case OPT_TENSION:
      o->st.tension_positive = 1;
      break;
    case OPT_NORMAL:
      switch (
          cli_option_pick(c, "normal", optarg,
                          (const char *const[]){ "dump", "branch", NULL })) {
      case 0:
        o->st.normal = GN_STATE_NORMAL_DUMP;
        break;
      case 1:
        o->st.normal = GN_STATE_NORMAL_BRANCH;
        break;
      }
      break;
    case OPT_AXIS:
      if (cli_parse_axis(optarg, o->st.tensor.axis))
        cli_usage(c, "--axis: '%s' is not x, y, z or a non-zero a,b,c", optarg);
      break;
    case OPT_MODE:
      if (gn_tensor_mode_parse(optarg, &o->st.tensor.mode) != GN_OK)
        cli_usage(c, "--mode: '%s' is not uniaxial, deviatoric or general",
                  optarg);
      break;
    case OPT_STRAIN_REF:
      /* an integer is a step (a file so named: ./NAME) */
      o->strain_ref = optarg;
      if (cli_parse_long(optarg, &o->ref_step) == 0)
        o->ref_kind = REF_STEP;
      else if (optarg[0])
        o->ref_kind = REF_FILE;
      else
        cli_usage(c, "--strain-ref: empty (a step or a dump file)");
      break;
    case OPT_REGION: {
      gn_errctx e;
      gn_errctx_clear(&e);
      if (gn_region_parse(optarg, &o->region, &e) != GN_OK)
        cli_usage(c, "--region: %s", e.msg);
      else
        o->st.region = &o->region;
      break;
    }
    case OPT_WEIGHT:
      if (gn_region_weight_parse(optarg, &o->st.region_weight) != GN_OK)
        cli_usage(c, "--weight: '%s' is not volume or centre", optarg);
      break;
    case OPT_VOLUME:
      cli_option_double(c, "volume", optarg, CLI_POSITIVE, &o->st.volume);
      break;
    case OPT_EXTERNAL:
      o->st.external = 1;
      break;
    case OPT_GRAVITY:
      cli_option_vec3(c, "gravity", optarg, "GX,GY,GZ", o->st.gravity);
      break;
    default:
      c->nerrors++;
      break;
    }
  }
  if (done >= 0)
    return done;
  if (o->st.region && !isnan(o->st.volume))
    cli_usage(c, "--volume and --region exclude each other (the region has "
                 "its own volume)");
  cli_only_columns(c, o->only, find_col, NULL, gn_state_column_count(),
                   " (--list-columns lists them)", o->cols, MAXCOLS, &o->ncols);
  return cli_loop_args(c, &o->loop, argc, argv);
}

/* What the rows of one run share. */
typedef struct {
  const state_opts *o;
  gn_table_writer *w;
  gn_state_work *work;  /* one per thread */
  long nsnap;           /* snapshots computed */
  long nall;            /* of which the rattler rule removed every particle */
  long first_step;      /* the step of the first of those */
  long nall_none;       /* of those, snapshots without any contact (flag 1) */
  long nbackbone;       /* snapshots where the rule left some particle */
  long nunread;         /* snapshots whose contacts were not read (2048) */
  long first_unread;    /* the step of the first of those */
  char unread_cols[96]; /* the columns asked that need the contacts */
  int have_ref;         /* the strain's reference box is known */
  gn_box ref;
  long ref_step; /* the step it came from */
  /* --strain-ref STEP: the states read before that step, kept until it
   * comes (their strain needs its box) */
  gn_state *pending;
  size_t npending, cap;
  long nbox;    /* snapshots over a box not periodic along some axis */
  int fixed[3]; /* the axes along which some snapshot's box is not */
  /* --jobs 1 and columns that are sums: the contacts streamed in blocks
   * (peak memory the particles + a block); the first failure of
   * gn_state_begin/add, reported when the snapshot has been read */
  gn_state_stream *stream;
  int stream_rc;
  gn_errctx stream_err;
  /* the classes stream with a window of kept contacts (STATE_WINDOW):
   * when it misses, the stream is freed (stream NULL) and the snapshot is
   * read again whole (CLI_LOOP_WHOLE), and so are the rest */
  int window;
  /* this snapshot came whole in one block larger than STATE_BLOCK (a
   * reader that does not stream: native, HDF5, MercuryDPM, walls): its
   * arrays are already in memory, and gn_state_compute reads them there
   * instead of the stream's copies (the rattler pairs, the class records:
   * +68 MB and more fresh pages on 3e6 contacts) */
  int handed_whole;
} row_job;

/* Contacts per block when they stream (--jobs 1): 64 Ki, a few MB of
 * arrays, reused from block to block. */
#define STATE_BLOCK ((size_t)65536)
/* The classes' window when they stream (gn_state_stream_window): the
 * records of the contacts within this many f_n buckets (1/16 octave each)
 * of the threshold estimated on the first block (STATE_BLOCK contacts) */
#define STATE_WINDOW 2

/* The contacts streamed in blocks (gn_io_reader_next_blocks; the --jobs 1
 * loop): a block into the state of its snapshot.  A computation's error
 * waits for the end of the snapshot (a read error there comes first). */
static int
state_block(void *user, const gn_snapshot *s, size_t first, gn_errctx *e)
{
  (void)e;
  row_job *job = user;
  gn_state_opts so = job->o->st;
  so.strain_ref = NULL; /* state_emit adds it, in step order */
  if (first == 0) {
    job->handed_whole = s->m > STATE_BLOCK;
    if (job->handed_whole)
      return GN_OK; /* state_work computes it whole */
    gn_errctx_clear(&job->stream_err);
    job->stream_rc = gn_state_begin(job->stream, s, &so, &job->stream_err);
  }
  if (job->stream_rc == GN_OK)
    job->stream_rc = gn_state_add(job->stream, s, &job->stream_err);
  return GN_OK;
}

static int
print_row(row_job *job, const gn_state *st, gn_errctx *e)
{
  const state_opts *o = job->o;
  gn_table_writer *w = job->w;
  /* an infinite value is an overflow: no row (cli_rows_end) */
  int rc = cli_rows_begin(w, e);
  if (rc != GN_OK)
    return rc;
  for (size_t k = 0; k < o->ncols; k++) {
    const gn_state_column *col = gn_state_column_get(o->cols[k]);
    double v = gn_state_column_value(st, o->cols[k]);
    if (col->integer)
      gn_table_cell_long(w, (long)v);
    else
      gn_table_cell_double(w, v);
  }
  gn_table_endrow(w);
  return cli_rows_end(w, st->step, NULL, o->out.output, e);
}

/* The reference is known: the kept states get their strain and rows. */
static int
flush_pending(row_job *job, gn_errctx *e)
{
  int rc = GN_OK;
  for (size_t k = 0; k < job->npending && rc == GN_OK; k++) {
    gn_state_strain(&job->pending[k], &job->ref, &job->o->st.tensor);
    rc = print_row(job, &job->pending[k], e);
  }
  job->npending = 0;
  return rc;
}

/* The state of one snapshot, without its strain (a cli_loop_work_fn: on
 * any thread, with that thread's workspace). */
static int
state_work(void *user, int worker, const gn_snapshot *s, void *result,
           gn_errctx *e)
{
  row_job *job = user;
  /* as cg (gn_snapshot_residual): the residual of a snapshot whose
   * contacts were not read would be the whole force, not the external one */
  if (job->o->st.external && (job->o->st.want & GN_STATE_WANT_STRESS)
      && (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD))
    return gn_error_set(e, GN_EFORMAT, NULL, 0,
                        "snapshot %ld: the contacts were not read (no "
                        "--contacts), so the external residual is unknown",
                        s->step);
  if (job->stream && !job->handed_whole) {
    if (job->stream_rc != GN_OK) {
      *e = job->stream_err;
      return job->stream_rc;
    }
    int rc = gn_state_end(job->stream, s, result, e);
    if (rc == GN_ELOSS && job->window) {
      /* the stream is not used again: its arrays (the rattler pairs and
       * their adjacency, 16 bytes a contact, the records, its workspace)
       * freed before the snapshot is read whole */
      gn_state_stream_free(&job->stream);
      gn_errctx_clear(e);
      return CLI_LOOP_WHOLE;
    }
    return rc;
  }
  gn_state_opts so = job->o->st;
  so.strain_ref = NULL; /* state_emit adds it, in step order */
  return gn_state_compute(s, &so, &job->work[worker], result, e);
}

/* The strain and the row of one computed state (a cli_loop_emit_fn: in
 * snapshot order, on the reading thread). */
static int
state_emit(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
           void *result, gn_errctx *e)
{
  row_job *job = user;
  const state_opts *o = job->o;
  gn_state *st = result;
  int strain = (o->st.want & GN_STATE_WANT_STRAIN) != 0, rc;
  if (strain && !job->have_ref
      && (o->ref_kind == REF_FIRST
          || (o->ref_kind == REF_STEP && s->step == o->ref_step))) {
    job->ref = s->box;
    job->ref_step = s->step;
    job->have_ref = 1;
    if ((rc = flush_pending(job, e)) != GN_OK)
      return rc;
  }
  if (strain && job->have_ref)
    gn_state_strain(st, &job->ref, &o->st.tensor);
  job->nsnap++;
  if ((o->st.want & GN_STATE_WANT_RATTLERS)
      && (st->flags & GN_STATE_FLAG_NO_RATTLER_FREE)) {
    if (job->nall++ == 0)
      job->first_step = s->step;
    if (st->flags & GN_STATE_FLAG_NO_CONTACTS)
      job->nall_none++;
  } else if ((o->st.want & GN_STATE_WANT_RATTLERS)
             && !(st->flags & GN_STATE_FLAG_CONTACTS_UNREAD)) {
    job->nbackbone++;
  }
  if ((st->flags & GN_STATE_FLAG_CONTACTS_UNREAD) && job->nunread++ == 0) {
    job->first_unread = s->step;
    /* the '# note' is at the end of the table, unseen with --no-header or
     * with stdout in a file: said once on stderr too */
    if (job->unread_cols[0])
      cli_loop_warning(&o->loop,
                       "%s: the contacts were not read (an atom dump without "
                       "--contacts): %s nan (flag 2048); give the contact "
                       "dump with --contacts FILE",
                       pos->label, job->unread_cols);
  }
  if (st->flags & GN_STATE_FLAG_NONPERIODIC) {
    job->nbox++;
    for (int a = 0; a < 3; a++)
      job->fixed[a] |= !s->box.periodic[a];
  }
  if (strain && !job->have_ref) {
    if (job->npending == job->cap) {
      size_t cap = job->cap ? 2 * job->cap : 64;
      gn_state *p = realloc(job->pending, cap * sizeof *p);
      if (!p)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      job->pending = p;
      job->cap = cap;
    }
    job->pending[job->npending++] = *st;
    return GN_OK;
  }
  return print_row(job, st, e);
}

/* --strain-ref FILE: the box of its first snapshot, read with the input
 * options (a single-file format: a LAMMPS pair of dumps names its step
 * instead). */
static int
read_ref(const cli_ctx *c, const state_opts *o, gn_box *box)
{
  gn_io_reader_opts in = o->loop.in;
  in.path = o->strain_ref;
  in.path2 = NULL;
  gn_io_reader *rd = NULL;
  gn_snapshot s;
  gn_snapshot_init(&s);
  gn_errctx e;
  gn_errctx_clear(&e);
  int rc = gn_io_reader_open(&rd, &in, &e);
  if (rc == GN_OK)
    rc = gn_io_reader_next(rd, &s, &e);
  if (rc == GN_OK)
    *box = s.box;
  else {
    if (!e.file[0])
      snprintf(e.file, sizeof e.file, "%s", o->strain_ref);
    char msg[sizeof e.msg];
    snprintf(msg, sizeof msg, "--strain-ref: %.*s", (int)sizeof msg - 20,
             e.msg);
    memcpy(e.msg, msg, sizeof msg);
    cli_input_error(c, &e);
  }
  gn_io_reader_close(&rd);
  gn_snapshot_free(&s);
  return rc;
}

/* The '# warning:' line and the stderr warning of flag 256: a box average
 * over a box that is not periodic (walls, a free surface) is not a bulk
 * value. */
static void
box_note(gn_table_writer *w, const row_job *job)
{
  char axes[8] = "";
  for (int a = 0; a < 3; a++)
    if (job->fixed[a])
      strncat(axes, a == 0 ? "x" : a == 1 ? "y" : "z", 2);
  char what[320];
  snprintf(what, sizeof what,
           "the box is not periodic along %s (LAMMPS boundary ff, fm, fs, sm "
           "...) in %ld of %ld snapshots: V is the box volume and nu, C and "
           "the stress are averages over the whole box, empty space and "
           "walls included, not bulk values (flag 256)",
           axes, job->nbox, job->nsnap);
  const char *hint = "give --region or --volume for the state of the "
                     "material (granum-state(1), Regions)";
  gn_table_comment(w, "warning: %s; %s", what, hint);
  fprintf(stderr, "granum state: warning: %s; %s\n", what, hint);
}

/* The '# note:' of flag 32 (every particle a rattler), a '# warning:' line
 * and a warning on stderr where that is not expected.  Expected: a snapshot
 * with no contact at all (a gas, flag 1) has only rattlers under any rule; and
 * when the rule leaves a backbone in other snapshots of the input, it suits the
 * material, and the snapshots without one are states that have none under
 * it (unjammed: the gas and the loose packing before a compression jams).
 * The warning is for a rule that finds no backbone in any snapshot with
 * contacts: a frictional packing under the frictionless rule.  The line's
 * word says which ('# warning:' when stderr has it too): granum report
 * repeats the warning lines on stderr, all on its page. */
static void
rattler_note(gn_table_writer *w, const state_opts *o, const row_job *job)
{
  /* the default rule is the frictionless one (Kumar et al. 2014 sec. 2.1:
   * a frictionless sphere is held by 4 contacts); a frictional packing
   * (C near 4 or below) loses every particle to it */
  char what[320];
  snprintf(what, sizeof what,
           "the rattler rule (fewer than %d contacts, %s) removed every "
           "particle in %ld of %ld snapshots (the first at step %ld): Cstar "
           "and nustar nan, phi_r 1 (flag 32)",
           o->st.cmin, o->st.single_pass ? "single pass" : "iterated",
           job->nall, job->nsnap, job->first_step);
  long some = job->nall - job->nall_none; /* with some contacts */
  char none[160] = "";
  if (some == 0)
    snprintf(none, sizeof none,
             "; none of them has any contact (flag 1: a gas), where every "
             "particle is a rattler under any rule");
  else if (job->nall_none > 0)
    snprintf(none, sizeof none,
             "; %ld of them %s no contact at all (flag 1: a gas), where "
             "every particle is a rattler under any rule",
             job->nall_none, job->nall_none == 1 ? "has" : "have");
  /* 168 characters of text and three longs of at most 20 */
  char other[256] = "";
  if (some > 0 && job->nbackbone > 0)
    snprintf(other, sizeof other,
             "; the rule leaves a backbone in the %ld other snapshots, so "
             "it suits the material: the %ld of these %ld with contacts are "
             "states without one (unjammed: a gas or a loose packing)",
             job->nbackbone, some, job->nall);
  /* suggest only the part of YADE's rule not given already */
  const char *hint;
  if (some == 0 || job->nbackbone > 0)
    hint = NULL;
  else if (o->st.cmin > 2 && !o->st.single_pass)
    hint = "for a frictional packing try --cmin 2 --single-pass (YADE's "
           "skipFree convention; granum-state(1), DESCRIPTION)";
  else if (o->st.cmin > 2)
    hint = "for a frictional packing try --cmin 2 (with --single-pass: "
           "YADE's skipFree convention; granum-state(1), DESCRIPTION)";
  else if (!o->st.single_pass)
    hint = "for a frictional packing try --single-pass (with --cmin 2: "
           "YADE's skipFree convention; granum-state(1), DESCRIPTION)";
  else
    hint = "the particles have too few contacts even for this rule (a loose "
           "or a dilute packing: see the C column)";
  gn_table_comment(w, "%s: %s%s%s%s%s", hint ? "warning" : "note", what, none,
                   other, hint ? "; " : "", hint ? hint : "");
  if (hint)
    fprintf(stderr, "granum state: warning: %s%s; %s\n", what, none, hint);
}

/* The columns asked that are nan when the contacts were not read (as
 * gn_state_column_value: any want but nu and the strain, pkin aside) into
 * buf: "M, C and p are", "p is", "" for none; "..." when they do not fit. */
static void
unread_columns(const state_opts *o, char *buf, size_t len)
{
  size_t n = 0, k0 = o->ncols, count = 0;
  for (size_t k = 0; k < o->ncols; k++) {
    const gn_state_column *col = gn_state_column_get(o->cols[k]);
    if ((col->want & ~(unsigned)(GN_STATE_WANT_NU | GN_STATE_WANT_STRAIN))
        && strcmp(col->name, "pkin"))
      count++, k0 = k0 == o->ncols ? k : k0;
  }
  buf[0] = 0;
  if (count == 0)
    return;
  size_t i = 0;
  for (size_t k = k0; k < o->ncols; k++) {
    const gn_state_column *col = gn_state_column_get(o->cols[k]);
    if (!(col->want & ~(unsigned)(GN_STATE_WANT_NU | GN_STATE_WANT_STRAIN))
        || !strcmp(col->name, "pkin"))
      continue;
    i++;
    const char *sep = i == 1 ? "" : i == count ? " and " : ", ";
    int m = snprintf(buf + n, len - n, "%s%s", sep, col->name);
    if (m < 0 || (size_t)m >= len - n - 12) { /* room for ", ... are" */
      snprintf(buf + n, len - n, ", ... are");
      return;
    }
    n += (size_t)m;
  }
  snprintf(buf + n, len - n, count == 1 ? " is" : " are");
}

int
main_state(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "state", argc, argv);
  state_opts o;
  memset(&o, 0, sizeof o);
  cli_output_init(&o.out);
  cli_loop_init(&o.loop);
  o.loop.progress = CLI_PROGRESS_AUTO; /* --progress: always */
  gn_state_opts_init(&o.st);
  int rc = parse(&c, &o, argc, argv);
  if (rc >= 0)
    return rc;
  if (o.list) {
    for (size_t k = 0; k < o.ncols; k++)
      printf("%s\n", gn_state_column_get(o.cols[k])->name);
    return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_INPUT;
  }
  o.st.want = 0;
  for (size_t k = 0; k < o.ncols; k++)
    o.st.want |= gn_state_column_get(o.cols[k])->want;

  gn_box ref_box;
  memset(&ref_box, 0, sizeof ref_box);
  int strain = (o.st.want & GN_STATE_WANT_STRAIN) != 0;
  if (strain && o.ref_kind == REF_FILE && read_ref(&c, &o, &ref_box) != GN_OK)
    return CLI_EXIT_INPUT;
  gn_table_writer *w = cli_table_open(&c, &o.out);
  if (!w)
    return CLI_EXIT_INPUT;
  gn_table_comment(
      w,
      "stress sign: %s; rattlers: fewer than %d contacts, "
      "%s",
      o.st.tension_positive ? "tension positive" : "compression positive",
      o.st.cmin, o.st.single_pass ? "single pass" : "removed iteratively");
  if (!isnan(o.st.mu))
    gn_table_comment(w, "mu: %.17g (sliding when |ft| >= mu fn (1 - %g))",
                     o.st.mu, o.st.slide_tol);
  if (o.st.want & GN_STATE_WANT_CLASSES)
    gn_table_comment(w, "strong contacts: f_n > <f_n> + %g |<f_n>|",
                     o.st.strong_tol);
  if (!isnan(o.st.k))
    gn_table_comment(w, "k: %.17g", o.st.k);
  if (o.st.normal == GN_STATE_NORMAL_DUMP)
    gn_table_comment(w, "contact normal: the dump's own (nx ny nz) where it "
                        "has them, else the branch direction");
  gn_table_comment(w, "axis: %.17g,%.17g,%.17g; sign mode: %s",
                   o.st.tensor.axis[0], o.st.tensor.axis[1],
                   o.st.tensor.axis[2], gn_tensor_mode_name(o.st.tensor.mode));
  if (o.st.region) {
    char spec[400];
    gn_region_format(o.st.region, spec, sizeof spec);
    gn_table_comment(w,
                     "region: %s; V its volume; particles weighted by %s "
                     "inside, contacts by the fraction of the branch vector "
                     "inside",
                     spec,
                     o.st.region_weight == GN_REGION_WEIGHT_CENTRE
                         ? "their centre"
                         : "their volume");
  }
  if (o.st.external)
    gn_table_comment(w,
                     "external: the residual f_i - sum_c f_ic - m_i g (g = "
                     "%.17g,%.17g,%.17g) as a boundary stress, branch r_i "
                     "along it from the surface (pext)",
                     o.st.gravity[0], o.st.gravity[1], o.st.gravity[2]);
  if (!o.st.region && !isnan(o.st.volume)) {
    gn_table_comment(w, "volume: %.17g (--volume; V column)", o.st.volume);
  }
  if (o.loop.in.dedup)
    gn_table_comment(w, "contacts: --dedup: a pair listed twice in a "
                        "snapshot is kept once (its first listing)");
  if (strain) {
    char ref[600];
    if (o.ref_kind == REF_FILE)
      snprintf(ref, sizeof ref, "the first snapshot of %s", o.strain_ref);
    else if (o.ref_kind == REF_STEP)
      snprintf(ref, sizeof ref, "the snapshot at step %ld", o.ref_step);
    else
      snprintf(ref, sizeof ref, "the first snapshot of the input");
    gn_table_comment(w,
                     "strain: true (Hencky) strain -ln V of the box against "
                     "%s, compression positive; eps_v = ln(V0/V); eps_dev = "
                     "Fsgn sqrt(3 J2) (the sign mode above)",
                     ref);
  }
  gn_table_comment(w, "units: lengths, forces and times of the dump; "
                      "stress force/length^2; angles degrees");
  const char *names[MAXCOLS];
  for (size_t k = 0; k < o.ncols; k++)
    names[k] = gn_state_column_get(o.cols[k])->name;
  gn_table_columns(w, o.ncols, names);

  int jobs = o.jobs > 0 ? o.jobs : 1;
  gn_state_work *work = calloc((size_t)jobs, sizeof *work);
  if (!work) {
    cli_error(&c, "out of memory");
    return cli_table_close(&c, &w, CLI_EXIT_INPUT);
  }
  row_job job;
  memset(&job, 0, sizeof job);
  job.o = &o;
  job.w = w;
  job.work = work;
  if (o.ref_kind == REF_FILE) {
    job.ref = ref_box;
    job.have_ref = 1;
  }
  unread_columns(&o, job.unread_cols, sizeof job.unread_cols);
  o.loop.table = w;
  /* the branch vectors a reader would derive from the centres are taken
   * by gn_state_branch from the centres, the same bits: 24 bytes a contact
   * of fresh pages not cleared (issue 15) */
  o.loop.in.omit_branch = 1;
  /* no column uses the particle types: the type column is skipped */
  o.loop.in.omit_species = 1;
  /* the classes and sub-networks stream when a snapshot can be read
   * again (files, not a pipe): their records are kept for the contacts
   * near the threshold only (a window about the first block's <f_n>), and
   * a snapshot whose threshold falls outside is read again whole.  Their
   * records of every contact (8 to 48 bytes) cost more fresh pages than
   * the whole snapshot's arrays (1.11x the CPU, +10 MiB at 2e6 contacts,
   * issue 15), so without a second reading they are read whole. */
  int classes
      = (o.st.want & (GN_STATE_WANT_CLASSES | GN_STATE_WANT_SUBNET)) != 0;
  int again = cli_loop_rereadable(&o.loop);
  if (jobs == 1 && gn_state_streams(&o.st) && (!classes || again)
      && !o.loop.walls) {
    gn_errctx se;
    gn_errctx_clear(&se);
    if (gn_state_stream_create(&job.stream, &se) != GN_OK) {
      cli_error(&c, "out of memory");
      free(work);
      return cli_table_close(&c, &w, CLI_EXIT_INPUT);
    }
    if (classes) {
      gn_state_stream_window(job.stream, STATE_WINDOW, STATE_BLOCK);
      job.window = 1;
    }
    o.loop.block = STATE_BLOCK;
    o.loop.block_fn = state_block;
    o.loop.block_user = &job;
  }
  int status = cli_loop_run_jobs(&c, &o.loop, jobs, sizeof(gn_state),
                                 state_work, state_emit, &job);
  gn_state_stream_free(&job.stream);
  for (int k = 0; k < jobs; k++)
    gn_state_work_free(&work[k]);
  free(work);
  free(job.pending);
  if (status == CLI_EXIT_OK && strain && !job.have_ref) {
    /* --strain-ref STEP never came: no row is printed without its strain */
    cli_error(&c,
              "--strain-ref %ld: no snapshot at that step in the input "
              "(%ld snapshots read)",
              o.ref_step, job.nsnap);
    gn_table_comment(w,
                     "incomplete: --strain-ref %ld: no snapshot at that step "
                     "(%ld snapshots read, no row printed)",
                     o.ref_step, job.nsnap);
    status = CLI_EXIT_INPUT;
  }
  if (job.nall > 0)
    rattler_note(w, &o, &job);
  if (job.nunread > 0) /* a warning when a column asked needs them */
    gn_table_comment(
        w,
        "%s: the contacts were not read (an atom dump without --contacts) "
        "in %ld of %ld snapshots (the first at step %ld): every column that "
        "needs them (M, C, the rattlers, the stress but pkin, fabric, "
        "classes) is nan, no rattler analysis done (flag 2048); give the "
        "contact dump with --contacts FILE for them",
        job.unread_cols[0] ? "warning" : "note", job.nunread, job.nsnap,
        job.first_unread);
  if (job.nbox > 0)
    box_note(w, &job);
  return cli_table_close(&c, &w, status);
}
