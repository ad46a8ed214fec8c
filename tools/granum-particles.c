/* granum-particles.c -- `granum particles`: per-particle quantities of DEM
 * snapshots as a LAMMPS-style text dump that OVITO opens
 * (granum-particles(1)).  The quantities are computed in lib/cg/cg.c. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_cg.h>
#include <granum/gn_io.h>

typedef struct {
  cli_output out;
  cli_loop loop; /* the dump options and FILE operands */
  gn_cg_particle_opts po;
  int sphere_volume; /* 1: V_p; 0: V_p / nu (the particle's share) */
  double nu;         /* --nu: the nu of the share; NaN: the box's */
  int table;         /* --table: a granum table instead of the dump */
} particles_cli;

static void
usage(FILE *fp)
{
  fputs(
      "Usage: granum particles [OPTIONS] [FILE...]\n"
      "Per-particle quantities of every snapshot: contacts C, rattler flag\n"
      "(iterative), particle stress sum -f (x) (x_c - x_p) and over a volume,\n"
      "sum |f|, mobilised friction; as a LAMMPS dump custom text (OVITO\n"
      "opens it) or a table.  FILE '-' or none: stdin.\n"
      "\n"
      "Input:\n",
      fp);
  cli_input_help(fp);
  cli_walls_help(fp);
  fputs(
      "\n"
      "Analysis:\n"
      "      --cmin N           rattler: fewer than N contacts [4]\n"
      "      --single-pass      one rattler test, no iterative removal\n"
      "      --half-split       each contact gives f (x) l / 2 to both\n"
      "                         particles (LAMMPS stress/atom) [contact "
      "point]\n"
      "      --volume sphere|share  divide by the sphere volume V_p or by its\n"
      "                         share of the box V_p / nu [share]\n"
      "      --nu X             the nu of that share: the packing's (granum\n"
      "                         state --region) [the box's]\n"
      "      --tension-positive stress with tension positive [compression]\n"
      "      --table            a granum table (one block per snapshot)\n"
      "                         instead of the dump\n"
      "\n"
      "Output:\n" CLI_OUTPUT_HELP "\n"
      "Columns and the OVITO import steps: man granum-particles.\n",
      fp);
}

enum {
  OPT_CMIN = CLI_OPT_FIRST_FREE,
  OPT_SINGLE,
  OPT_HALF,
  OPT_VOLUME,
  OPT_TENSION,
  OPT_TABLE,
  OPT_NU
};

static int
parse(cli_ctx *c, particles_cli *o, int argc, char **argv)
{
  static const struct option longopts[]
      = { CLI_OUTPUT_LONGOPTS,
          CLI_INPUT_LONGOPTS,
          CLI_WALLS_LONGOPTS,
          { "cmin", required_argument, NULL, OPT_CMIN },
          { "single-pass", no_argument, NULL, OPT_SINGLE },
          { "half-split", no_argument, NULL, OPT_HALF },
          { "volume", required_argument, NULL, OPT_VOLUME },
          { "tension-positive", no_argument, NULL, OPT_TENSION },
          { "table", no_argument, NULL, OPT_TABLE },
          { "nu", required_argument, NULL, OPT_NU },
          { NULL, 0, NULL, 0 } };
  int opt, done = -1;
  while ((opt = cli_dump_getopt(c, argc, argv, "ho:VF:", longopts, &o->out,
                                &o->loop, usage, &done))
         != -1) {
    switch (opt) {
    case OPT_CMIN:
      cli_option_int(c, "cmin", optarg, 1, 1000000, &o->po.cmin);
      break;
    case OPT_SINGLE:
      o->po.single_pass = 1;
      break;
    case OPT_HALF:
      o->po.half_split = 1;
      break;
    case OPT_VOLUME:
      switch (
          cli_option_pick(c, "volume", optarg,
                          (const char *const[]){ "sphere", "share", NULL })) {
      case 0:
        o->sphere_volume = 1;
        break;
      case 1:
        o->sphere_volume = 0;
        break;
      }
      break;
    case OPT_TENSION:
      o->po.tension_positive = 1;
      break;
    case OPT_TABLE:
      o->table = 1;
      break;
    case OPT_NU:
      cli_option_double(c, "nu", optarg, CLI_FRACTION, &o->nu);
      break;
    default: /* cli_getopt reported it */
      break;
    }
  }
  if (done >= 0)
    return done;
  if (o->sphere_volume && !isnan(o->nu))
    cli_usage(c, "--nu is the nu of the share V_p / nu: not with --volume "
                 "sphere");
  return cli_loop_args(c, &o->loop, argc, argv);
}

static const char *const cols[]
    = { "id",  "x",   "y",   "z",   "radius", "C",      "rattler", "Sxx",
        "Syy", "Szz", "Sxy", "Sxz", "Syz",    "sxx",    "syy",     "szz",
        "sxy", "sxz", "syz", "p",   "fsum",   "mobmax", "mobmean" };
#define NCOL (sizeof cols / sizeof cols[0])

/* One snapshot (a cli_loop_fn). */
typedef struct {
  particles_cli *o;
  gn_table_writer *w;
  gn_cg_particles P;
  long nsnap, nbox;      /* snapshots; of which over a box not periodic */
  int fixed[3];          /* the axes along which some box is not periodic */
  long step0;            /* the first of them */
  double nu0;            /* and its box's nu */
  long nunread;          /* snapshots whose contacts were not read */
  char unread_file[512]; /* the file of the first of those */
} particles_job;

static int
put(void *user, const gn_snapshot *s, const cli_loop_pos *pos, gn_errctx *e)
{
  particles_job *job = user;
  particles_cli *o = job->o;
  gn_table_writer *w = job->w;
  gn_cg_particles *P = &job->P;
  FILE *fp = gn_table_writer_stream(w);
  int prec = o->out.precision;
  int rc = gn_cg_particles_compute(s, &o->po, P, e);
  if (rc != GN_OK)
    return rc;
  /* the snapshot whole or not at all: an infinite value is an overflow
   * (cli_rows_end; the dump mode's values are checked here) */
  if ((rc = cli_rows_begin(w, e)) != GN_OK)
    return rc;
  fp = gn_table_writer_stream(w);
  const char *inf = NULL;
  double V = gn_box_volume(&s->box), vs = 0;
  for (size_t p = 0; p < s->n; p++)
    vs += 4.0 * M_PI / 3.0 * s->r[p] * s->r[p] * s->r[p];
  job->nsnap++;
  /* the library's flag (GN_SNAPSHOT_HAS_CONTACTS_UNREAD passed on) */
  int unread = (P->flags & GN_CG_FLAG_CONTACTS_UNREAD) != 0;
  if (unread && job->nunread++ == 0)
    snprintf(job->unread_file, sizeof job->unread_file, "%s", pos->label);
  if (!s->box.periodic[0] || !s->box.periodic[1] || !s->box.periodic[2]) {
    if (job->nbox++ == 0) {
      job->step0 = s->step;
      job->nu0 = vs / V;
    }
    for (int a = 0; a < 3; a++)
      job->fixed[a] |= !s->box.periodic[a];
  }
  if (o->table) {
    gn_table_block(w, "step %ld", s->step);
  } else {
    fprintf(fp, "ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%zu\n", s->step,
            s->n);
    const gn_box *b = &s->box;
    /* a triclinic cell as LAMMPS writes it (Howto triclinic), so that
     * OVITO and read_dump get the tilted cell: the bounding box of the
     * cell and the tilt factors as a third column (granum-dump(5), whose
     * reader takes the cell back from them) */
    int tilted = b->xy != 0 || b->xz != 0 || b->yz != 0 || signbit(b->xy)
                 || signbit(b->xz) || signbit(b->yz);
    fprintf(fp, "ITEM: BOX BOUNDS %s%s %s %s\n", tilted ? "xy xz yz " : "",
            b->periodic[0] ? "pp" : "ff", b->periodic[1] ? "pp" : "ff",
            b->periodic[2] ? "pp" : "ff");
    if (tilted) {
      double xy = b->xy, xz = b->xz, yz = b->yz;
      fprintf(fp, "%.*g %.*g %.*g\n", prec,
              b->lo[0] + fmin(fmin(0.0, xy), fmin(xz, xy + xz)), prec,
              b->hi[0] + fmax(fmax(0.0, xy), fmax(xz, xy + xz)), prec, xy);
      fprintf(fp, "%.*g %.*g %.*g\n", prec, b->lo[1] + fmin(0.0, yz), prec,
              b->hi[1] + fmax(0.0, yz), prec, xz);
      fprintf(fp, "%.*g %.*g %.*g\n", prec, b->lo[2], prec, b->hi[2], prec, yz);
    } else {
      for (int a = 0; a < 3; a++)
        fprintf(fp, "%.*g %.*g\n", prec, b->lo[a], prec, b->hi[a]);
    }
    fputs("ITEM: ATOMS", fp);
    for (size_t k = 0; k < NCOL; k++)
      fprintf(fp, " %s", cols[k]);
    fputc('\n', fp);
  }
  for (size_t p = 0; p < s->n; p++) {
    double r = s->r[p], Vs = 4.0 * M_PI / 3.0 * r * r * r;
    double Vp = o->sphere_volume ? Vs
                : isnan(o->nu)   ? V * Vs / vs /* V_p / nu of the box */
                                 : Vs / o->nu;
    const double *S = P->S + 9 * p;
    double S6[6] = { S[0],
                     S[4],
                     S[8],
                     0.5 * (S[1] + S[3]),
                     0.5 * (S[2] + S[6]),
                     0.5 * (S[5] + S[7]) };
    double v[NCOL];
    v[0] = (double)s->id[p];
    for (int a = 0; a < 3; a++)
      v[1 + a] = s->x[3 * p + a];
    v[4] = r;
    v[5] = P->C[p];
    v[6] = P->rattler[p];
    for (int q = 0; q < 6; q++) {
      v[7 + q] = S6[q];
      v[13 + q] = S6[q] / Vp;
    }
    v[19] = (S6[0] + S6[1] + S6[2]) / (3 * Vp);
    v[20] = P->fsum[p];
    v[21] = P->mob_max[p];
    v[22] = P->mob_mean[p];
    if (unread) /* unknown, not none: nan (the dump: C and rattler -1) */
      for (size_t k = 5; k < NCOL; k++)
        v[k] = NAN;
    for (size_t k = 1; k < NCOL && !inf; k++)
      if (isinf(v[k]))
        inf = cols[k];
    if (o->table) {
      gn_table_cell_long(w, s->id[p]);
      for (size_t k = 1; k < NCOL; k++)
        if ((k == 5 || k == 6) && !unread)
          gn_table_cell_long(w, (long)v[k]);
        else
          gn_table_cell_double(w, v[k]);
      gn_table_endrow(w);
    } else {
      fprintf(fp, "%ld", s->id[p]);
      for (size_t k = 1; k < NCOL; k++) {
        if (k == 5 || k == 6)
          fprintf(fp, " %ld", unread ? -1L : (long)v[k]);
        else /* OVITO reads no nan: 0 for no contacts */
          fprintf(fp, " %.*g", prec, isnan(v[k]) ? 0.0 : v[k]);
      }
      fputc('\n', fp);
    }
  }
  if (ferror(fp)) {
    gn_table_release(w, 0);
    return gn_error_set(e, GN_EIO, "<output>", 0, "write error");
  }
  return cli_rows_end(w, s->step, inf, o->out.output, e);
}

int
main_particles(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "particles", argc, argv);
  particles_cli o;
  memset(&o, 0, sizeof o);
  cli_output_init(&o.out);
  cli_loop_init(&o.loop);
  gn_cg_particle_opts_init(&o.po);
  o.nu = NAN;
  int rc = parse(&c, &o, argc, argv);
  if (rc >= 0)
    return rc;
  if (!o.table)
    o.out.header = 0; /* a LAMMPS dump has no '#' lines */
  gn_table_writer *w = cli_table_open(&c, &o.out);
  if (!w)
    return CLI_EXIT_INPUT;
  if (o.table) {
    gn_table_comment(w, "particle stress: %s; volume: %s; stress sign: %s",
                     o.po.half_split ? "f l / 2 to each particle"
                                     : "levers to the contact point",
                     o.sphere_volume ? "sphere V_p" : "V_p / nu",
                     o.po.tension_positive ? "tension positive"
                                           : "compression positive");
    if (!isnan(o.nu))
      gn_table_comment(w, "nu of V_p / nu: %.17g (--nu)", o.nu);
    gn_table_comment(w, "units: S force*length, s force/length^2");
    gn_table_columns(w, NCOL, cols);
  }
  particles_job job;
  memset(&job, 0, sizeof job);
  job.o = &o;
  job.w = w;
  o.loop.table = o.table ? w : NULL;
  int status = cli_loop_run(&c, &o.loop, put, &job);
  /* the share V_p / nu takes nu of the whole box: over a box with walls or
   * a free surface (a bed: the box's nu 0.15 for a bed of 0.58) s is the
   * bed's stress times nu_box / nu_bed, as granum state's flag 256 says of
   * its box averages */
  if (job.nbox && !o.sphere_volume && isnan(o.nu)) {
    char axes[4] = "", what[512];
    for (int a = 0; a < 3; a++)
      if (job.fixed[a])
        strncat(axes, a == 0 ? "x" : a == 1 ? "y" : "z", 2);
    snprintf(what, sizeof what,
             "the box is not periodic along %s in %ld of %ld snapshots: s = "
             "S/(V_p/nu) takes nu of the whole box (%.6g at step %ld), empty "
             "space and walls included, not the packing's; give the "
             "packing's with --nu (granum state --region measures it), or "
             "--volume sphere for the sphere's volume (granum-particles(1))",
             axes, job.nbox, job.nsnap, job.nu0, job.step0);
    /* in the table too: '# warning:', said on stderr (granum(1) TABLES) */
    if (o.table)
      gn_table_comment(w, "warning: %s", what);
    fprintf(stderr, "granum particles: warning: %s\n", what);
  }
  if (job.nunread) {
    /* on stderr (the dump has no '#' lines; the table's note comes at its
     * end, unseen with --no-header or stdout in a file), in the table too */
    char what[400];
    snprintf(what, sizeof what,
             "the contacts were not read (an atom dump without --contacts) "
             "in %ld of %ld snapshots: C, rattler and the contact columns "
             "are %s, no rattler analysis done; give the contact dump with "
             "--contacts FILE for them",
             job.nunread, job.nsnap,
             o.table ? "nan" : "unknown (C and rattler -1, the others 0)");
    if (o.table)
      gn_table_comment(w, "warning: %s", what);
    fprintf(stderr, "granum particles: warning: %s: %s\n", job.unread_file,
            what);
  }
  gn_cg_particles_free(&job.P);
  return cli_table_close(&c, &w, status);
}
