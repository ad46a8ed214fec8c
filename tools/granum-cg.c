/* granum-cg.c -- `granum cg`: coarse-grained fields of DEM snapshots on a
 * profile or a grid, one row per cell (granum-cg(1)).  Options, columns and
 * printing; the method is in lib/cg/cg.c. */
#include <config.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_cg.h>
#include <granum/gn_io.h>
#include <granum/gn_state.h>
#include <granum/gn_tensor.h>

#define COLUMNS(X)                                                             \
  X(x, "L")                                                                    \
  X(y, "L")                                                                    \
  X(z, "L")                                                                    \
  X(n, "1/L^3")                                                                \
  X(rho, "M/L^3")                                                              \
  X(nu, "1")                                                                   \
  X(vx, "L/T")                                                                 \
  X(vy, "L/T")                                                                 \
  X(vz, "L/T")                                                                 \
  X(jx, "M/(L^2 T)")                                                           \
  X(jy, "M/(L^2 T)")                                                           \
  X(jz, "M/(L^2 T)")                                                           \
  X(C, "1")                                                                    \
  X(coord, "1/L^3")                                                            \
  X(sxx, "F/L^2")                                                              \
  X(syy, "F/L^2")                                                              \
  X(szz, "F/L^2")                                                              \
  X(sxy, "F/L^2")                                                              \
  X(sxz, "F/L^2")                                                              \
  X(syz, "F/L^2")                                                              \
  X(p, "F/L^2")                                                                \
  X(sigdev, "F/L^2")                                                           \
  X(sdev, "1")                                                                 \
  X(skxx, "F/L^2")                                                             \
  X(skyy, "F/L^2")                                                             \
  X(skzz, "F/L^2")                                                             \
  X(skxy, "F/L^2")                                                             \
  X(skxz, "F/L^2")                                                             \
  X(skyz, "F/L^2")                                                             \
  X(pk, "F/L^2")                                                               \
  X(scxx, "F/L^2")                                                             \
  X(scyy, "F/L^2")                                                             \
  X(sczz, "F/L^2")                                                             \
  X(scxy, "F/L^2")                                                             \
  X(scxz, "F/L^2")                                                             \
  X(scyz, "F/L^2")                                                             \
  X(pc, "F/L^2")                                                               \
  X(sbxx, "F/L^2")                                                             \
  X(sbyy, "F/L^2")                                                             \
  X(sbzz, "F/L^2")                                                             \
  X(sbxy, "F/L^2")                                                             \
  X(sbxz, "F/L^2")                                                             \
  X(sbyz, "F/L^2")                                                             \
  X(pb, "F/L^2")                                                               \
  X(Fvxx, "1")                                                                 \
  X(Fvyy, "1")                                                                 \
  X(Fvzz, "1")                                                                 \
  X(Fvxy, "1")                                                                 \
  X(Fvxz, "1")                                                                 \
  X(Fvyz, "1")                                                                 \
  X(Fv, "1")                                                                   \
  X(Fvdev, "1")                                                                \
  X(bx, "F/L^3")                                                               \
  X(by, "F/L^3")                                                               \
  X(bz, "F/L^3")                                                               \
  X(flags, "1")

enum {
#define X(name, unit) COL_##name,
  COLUMNS(X)
#undef X
      NCOLS
};
/* The columns in the form of the state column registry (gn_state.h), so
 * that they are looked up the same way; the meaning of each is in
 * granum-cg(1), OUTPUT. */
static const gn_state_column columns[NCOLS] = {
#define X(name, unit)                                                          \
  { #name, 0, unit, "granum-cg(1), OUTPUT", COL_##name == COL_flags },
  COLUMNS(X)
#undef X
};

typedef struct {
  cli_output out;
  cli_loop loop; /* the dump options and FILE operands */
  gn_cg_opts cg;
  int have_geom;
  double region[6]; /* nan: the box along that axis */
  int have_region;
  int average;
  long first, last;
  const char *vti;
  int image; /* -o FILE.vti: the image data alone (raw), no table */
  int external;
  double gravity[3];
  double *res; /* the residual forces (--external) */
  size_t rescap;
  const char *only;
  int list;
  int progress; /* --progress */
  size_t cols[NCOLS];
  size_t ncols;
} cg_cli;

static void
usage(FILE *fp)
{
  fputs("Usage: granum cg [OPTIONS] (--profile AXIS:N | --grid NX,NY,NZ) "
        "[FILE...]\n"
        "Coarse-grained fields of DEM snapshots (Goldhirsch 2010, Weinhart et "
        "al.\n"
        "2012): density, volume fraction, velocity, kinetic, contact and "
        "boundary\n"
        "stress (the kernel integrated along each branch vector), fabric; one "
        "row\n"
        "per cell.  FILE '-' or none: stdin.\n"
        "\n"
        "Input:\n",
        fp);
  cli_input_help(fp);
  cli_walls_help(fp);
  fputs("\nCoarse graining:\n", fp);
  CLI_HELP_ENUM(fp, "      --kernel K", "", gn_cg_kernel_name,
                " (heaviside: bins) [gauss]");
  fputs(
      "      --width W          Gaussian: standard deviation; Lucy: support\n"
      "                         radius (required but for heaviside)\n"
      "      --cutoff K         cut the Gaussian at K widths [3]\n"
      "      --profile AXIS:N   N slabs along x, y or z\n"
      "      --grid NX,NY,NZ    a 3D grid of cells\n"
      "      --region X0:X1,Y0:Y1,Z0:Z1  the region (an empty range: the "
      "box)\n"
      "                         [the box]; a triclinic box: its lattice\n"
      "                         coordinates (grid, region, kernel)\n"
      "      --sample cell|point  cell means (exact integrals) or values at\n"
      "                         the cell centres [cell]\n"
      "      --quad N           Gauss-Legendre nodes per piece of a branch\n"
      "                         vector [auto: exact for lucy, 3 to 10 by the\n"
      "                         piece's length for gauss: within 1e-12]\n"
      "      --average FIRST:LAST  mean over the snapshots with FIRST <= step\n"
      "                         <= LAST (either may be empty) [one block per\n"
      "                         snapshot]\n"
      "      --tension-positive stress with tension positive [compression]\n"
      "      --external         the residual of the per-particle forces (fx\n"
      "                         fy fz) as boundary stress and body force\n"
      "      --gravity GX,GY,GZ body force per mass taken out of that\n"
      "                         residual [0,0,0]\n"
      "      --vti FILE         also write the mean fields as VTK image data\n"
      "                         (ParaView, ASCII); needs --average; not for\n"
      "                         a triclinic box\n"
      "      --only NAMES       print only these columns (comma list)\n"
      "      --list-columns     print the column names and exit\n"
      "      --progress         a progress line on stderr [when a terminal]\n"
      "\n"
      "Output:\n" CLI_OUTPUT_HELP
      "  -o FILE.vti            instead of the table, the fields as VTK image\n"
      "                         data (binary, every field; one snapshot or\n"
      "                         --average)\n"
      "\n"
      "Columns, equations and the choice of the width: man granum-cg.\n",
      fp);
}

enum {
  OPT_KERNEL = CLI_OPT_FIRST_FREE,
  OPT_WIDTH,
  OPT_CUTOFF,
  OPT_PROFILE,
  OPT_GRID,
  OPT_REGION,
  OPT_SAMPLE,
  OPT_QUAD,
  OPT_AVERAGE,
  OPT_TENSION,
  OPT_VTI,
  OPT_EXTERNAL,
  OPT_GRAVITY,
  OPT_ONLY,
  OPT_LIST,
  OPT_PROGRESS
};

static int
axis_of(const char *s)
{
  if (strcmp(s, "x") == 0)
    return 0;
  if (strcmp(s, "y") == 0)
    return 1;
  if (strcmp(s, "z") == 0)
    return 2;
  return -1;
}

/* "a:b,c:d,e:f", each part possibly empty (":" or ""): nan. */
static int
parse_region(const char *arg, double r[6])
{
  char buf[512];
  if (strlen(arg) >= sizeof buf)
    return -1;
  strcpy(buf, arg);
  char *part = buf;
  for (int a = 0; a < 3; a++) {
    char *comma = strchr(part, ',');
    if ((a < 2) != (comma != NULL))
      return -1;
    if (comma)
      *comma = '\0';
    if (part[0] == '\0' || strcmp(part, ":") == 0) {
      r[2 * a] = r[2 * a + 1] = NAN;
    } else {
      char *colon = strchr(part, ':');
      if (!colon)
        return -1;
      *colon = '\0';
      if (cli_parse_double(part, &r[2 * a])
          || cli_parse_double(colon + 1, &r[2 * a + 1]))
        return -1;
      if (!(r[2 * a + 1] > r[2 * a]))
        return -1;
    }
    part = comma ? comma + 1 : part;
  }
  return 0;
}

/* "FIRST:LAST", either empty. */
static int
parse_average(const char *arg, long *first, long *last)
{
  const char *colon = strchr(arg, ':');
  if (!colon)
    return -1;
  char a[64], b[64];
  size_t la = (size_t)(colon - arg);
  if (la >= sizeof a || strlen(colon + 1) >= sizeof b)
    return -1;
  memcpy(a, arg, la);
  a[la] = '\0';
  strcpy(b, colon + 1);
  *first = -__LONG_MAX__ - 1;
  *last = __LONG_MAX__;
  if (a[0] && cli_parse_long(a, first))
    return -1;
  if (b[0] && cli_parse_long(b, last))
    return -1;
  return *last >= *first ? 0 : -1;
}

/* The fields (gn_cg_opts.want) a column is computed from. */
static unsigned
column_want(int col)
{
  const unsigned stress
      = GN_CG_WANT_KINETIC | GN_CG_WANT_CONTACT | GN_CG_WANT_BOUNDARY;
  if (col <= COL_z)
    return 0;
  if (col == COL_n)
    return GN_CG_WANT_NUMBER;
  if (col == COL_rho || (col >= COL_vx && col <= COL_jz))
    return GN_CG_WANT_MASS;
  if (col == COL_nu)
    return GN_CG_WANT_VOLUME;
  if (col == COL_C || col == COL_coord)
    return GN_CG_WANT_COORD;
  if (col >= COL_sxx && col <= COL_sdev)
    return stress;
  if (col >= COL_skxx && col <= COL_pk)
    return GN_CG_WANT_KINETIC;
  if (col >= COL_scxx && col <= COL_pc)
    return GN_CG_WANT_CONTACT;
  if (col >= COL_sbxx && col <= COL_pb)
    return GN_CG_WANT_BOUNDARY;
  if (col >= COL_Fvxx && col <= COL_Fvdev)
    return GN_CG_WANT_FABRIC;
  if (col >= COL_bx && col <= COL_bz)
    return GN_CG_WANT_BODY;
  return GN_CG_WANT_ALL; /* flags: those of every pass */
}

/* a column of the table above (cli_only_columns) */
static int
find_col(const char *name, void *ctx, size_t *k)
{
  (void)ctx;
  return gn_state_column_lookup(columns, NCOLS, name, k) == GN_OK ? 0 : -1;
}

static int
parse(cli_ctx *c, cg_cli *o, int argc, char **argv)
{
  static const struct option longopts[]
      = { CLI_OUTPUT_LONGOPTS,
          CLI_INPUT_LONGOPTS,
          CLI_WALLS_LONGOPTS,
          { "kernel", required_argument, NULL, OPT_KERNEL },
          { "width", required_argument, NULL, OPT_WIDTH },
          { "cutoff", required_argument, NULL, OPT_CUTOFF },
          { "profile", required_argument, NULL, OPT_PROFILE },
          { "grid", required_argument, NULL, OPT_GRID },
          { "region", required_argument, NULL, OPT_REGION },
          { "sample", required_argument, NULL, OPT_SAMPLE },
          { "quad", required_argument, NULL, OPT_QUAD },
          { "average", required_argument, NULL, OPT_AVERAGE },
          { "tension-positive", no_argument, NULL, OPT_TENSION },
          { "vti", required_argument, NULL, OPT_VTI },
          { "external", no_argument, NULL, OPT_EXTERNAL },
          { "gravity", required_argument, NULL, OPT_GRAVITY },
          { "only", required_argument, NULL, OPT_ONLY },
          { "list-columns", no_argument, NULL, OPT_LIST },
          { "progress", no_argument, NULL, OPT_PROGRESS },
          { NULL, 0, NULL, 0 } };
  int opt, done = -1;
  long l;
  while ((opt = cli_dump_getopt(c, argc, argv, "ho:VF:", longopts, &o->out,
                                &o->loop, usage, &done))
         != -1) {
    switch (opt) {
    case OPT_KERNEL:
      if (gn_cg_kernel_parse(optarg, &o->cg.kernel) != GN_OK)
        CLI_USAGE_ENUM(c, "--kernel", optarg, "", gn_cg_kernel_name);
      break;
    case OPT_WIDTH:
      cli_option_double(c, "width", optarg, CLI_POSITIVE, &o->cg.width);
      break;
    case OPT_CUTOFF:
      if (cli_option_double(c, "cutoff", optarg, CLI_POSITIVE, &o->cg.cutoff)
              == 0
          && !(o->cg.cutoff >= 1 && o->cg.cutoff <= 10))
        cli_usage(c, "--cutoff: '%s' is not in [1, 10]", optarg);
      break;
    case OPT_PROFILE: {
      char ax[8];
      const char *colon = strchr(optarg, ':');
      size_t la = colon ? (size_t)(colon - optarg) : 0;
      if (!colon || la >= sizeof ax) {
        cli_usage(c, "--profile: '%s' is not AXIS:N (e.g. z:50)", optarg);
        break;
      }
      memcpy(ax, optarg, la);
      ax[la] = '\0';
      int a = axis_of(ax);
      if (a < 0 || cli_parse_long(colon + 1, &l) || l < 1 || l > 10000000) {
        cli_usage(c,
                  "--profile: '%s' is not AXIS:N with AXIS x, y or z and N "
                  "in [1, 10000000]",
                  optarg);
        break;
      }
      if (o->have_geom)
        cli_usage(c, "--profile and --grid: give one of them, once");
      o->have_geom = 1;
      o->cg.geom = GN_CG_GEOM_PROFILE;
      o->cg.axis = a;
      o->cg.n[0] = o->cg.n[1] = o->cg.n[2] = 1;
      o->cg.n[a] = (size_t)l;
      break;
    }
    case OPT_GRID: {
      double *v = NULL;
      size_t nv = 0;
      int bad = cli_parse_doubles(optarg, &v, &nv) || nv != 3;
      for (size_t k = 0; !bad && k < 3; k++)
        bad = !(v[k] >= 1 && v[k] <= 100000 && v[k] == floor(v[k]));
      if (bad) {
        cli_usage(c, "--grid: '%s' is not NX,NY,NZ (whole numbers >= 1)",
                  optarg);
      } else {
        if (o->have_geom)
          cli_usage(c, "--profile and --grid: give one of them, once");
        o->have_geom = 1;
        o->cg.geom = GN_CG_GEOM_GRID;
        for (int a = 0; a < 3; a++)
          o->cg.n[a] = (size_t)v[a];
      }
      free(v);
      break;
    }
    case OPT_REGION:
      if (parse_region(optarg, o->region))
        cli_usage(c,
                  "--region: '%s' is not X0:X1,Y0:Y1,Z0:Z1 (each X0 < X1, "
                  "or empty for the box)",
                  optarg);
      else
        o->have_region = 1;
      break;
    case OPT_SAMPLE:
      switch (cli_option_pick(c, "sample", optarg,
                              (const char *const[]){ "cell", "point", NULL })) {
      case 0:
        o->cg.sample = GN_CG_SAMPLE_CELL;
        break;
      case 1:
        o->cg.sample = GN_CG_SAMPLE_POINT;
        break;
      }
      break;
    case OPT_QUAD:
      cli_option_int(c, "quad", optarg, 1, 24, &o->cg.quad);
      break;
    case OPT_AVERAGE:
      if (parse_average(optarg, &o->first, &o->last))
        cli_usage(c,
                  "--average: '%s' is not FIRST:LAST (steps, FIRST <= LAST, "
                  "either may be empty)",
                  optarg);
      else
        o->average = 1;
      break;
    case OPT_TENSION:
      o->cg.tension_positive = 1;
      break;
    case OPT_VTI:
      o->vti = optarg;
      break;
    case OPT_EXTERNAL:
      o->external = 1;
      o->cg.fext_stress = 1;
      break;
    case OPT_GRAVITY:
      cli_option_vec3(c, "gravity", optarg, "GX,GY,GZ", o->gravity);
      break;
    case OPT_ONLY:
      o->only = optarg;
      break;
    case OPT_LIST:
      o->list = 1;
      break;
    case OPT_PROGRESS:
      o->progress = 1;
      break;
    default: /* cli_getopt reported it */
      break;
    }
  }
  if (done >= 0)
    return done;
  cli_only_columns(c, o->only, find_col, NULL, NCOLS, " (see --list-columns)",
                   o->cols, NCOLS, &o->ncols);
  const char *out = o->out.output;
  size_t lo = out ? strlen(out) : 0;
  o->image = lo > 4 && strcmp(out + lo - 4, ".vti") == 0;
  if (o->image && o->only && !o->list)
    cli_usage(c,
              "-o %s: VTK image data holds every field; --only is for the "
              "table",
              out);
  if (o->image
      && (o->out.format != GN_TABLE_FORMAT_TSV || o->out.precision != 17
          || !o->out.header))
    cli_usage(c,
              "-o %s: --format, --precision and --no-header are for the "
              "table (the image data holds the doubles themselves)",
              out);
  /* compute only what the columns print (the .vti file holds everything) */
  o->cg.want = 0;
  for (size_t k = 0; k < o->ncols; k++)
    o->cg.want |= column_want(o->cols[k]);
  if (o->vti || o->image)
    o->cg.want = GN_CG_WANT_ALL;
  if (!o->list) {
    if (!o->have_geom)
      cli_usage(c, "give --profile AXIS:N or --grid NX,NY,NZ");
    if (o->vti && !o->average)
      cli_usage(c, "--vti writes the mean fields: give --average (':' for "
                   "every snapshot)");
    if (o->cg.kernel != GN_CG_KERNEL_HEAVISIDE && isnan(o->cg.width))
      cli_usage(c,
                "--width is required with --kernel %s (man granum-cg: "
                "choosing the width)",
                gn_cg_kernel_name(o->cg.kernel));
  }
  return cli_loop_args(c, &o->loop, argc, argv);
}

static double
sym(const double *t, int a, int b)
{
  return 0.5 * (t[3 * a + b] + t[3 * b + a]);
}

static double
value(const gn_cg_cell *c, double sdev, double fvdev, int col)
{
  const double *T = NULL;
  int a = 0, b = 0;
  switch (col) {
  case COL_x:
    return c->x[0];
  case COL_y:
    return c->x[1];
  case COL_z:
    return c->x[2];
  case COL_n:
    return c->number;
  case COL_rho:
    return c->rho;
  case COL_nu:
    return c->nu;
  case COL_vx:
  case COL_vy:
  case COL_vz:
    return c->v[col - COL_vx];
  case COL_jx:
  case COL_jy:
  case COL_jz:
    return c->mom[col - COL_jx];
  case COL_C:
    return c->C;
  case COL_coord:
    return c->coord;
  case COL_p:
    return (c->s[0] + c->s[4] + c->s[8]) / 3;
  case COL_pk:
    return (c->sk[0] + c->sk[4] + c->sk[8]) / 3;
  case COL_pc:
    return (c->sc[0] + c->sc[4] + c->sc[8]) / 3;
  case COL_pb:
    return (c->sb[0] + c->sb[4] + c->sb[8]) / 3;
  case COL_sigdev:
    return sdev;
  case COL_sdev: {
    double p = (c->s[0] + c->s[4] + c->s[8]) / 3;
    return p != 0 ? sdev / p : NAN;
  }
  case COL_Fv:
    return c->fabric[0] + c->fabric[4] + c->fabric[8];
  case COL_Fvdev:
    return fvdev;
  case COL_bx:
  case COL_by:
  case COL_bz:
    return c->b[col - COL_bx];
  default:
    break;
  }
  static const int ia[6] = { 0, 1, 2, 0, 0, 1 }, ib[6] = { 0, 1, 2, 1, 2, 2 };
  int k;
  if (col >= COL_sxx && col <= COL_syz) {
    T = c->s;
    k = col - COL_sxx;
  } else if (col >= COL_skxx && col <= COL_skyz) {
    T = c->sk;
    k = col - COL_skxx;
  } else if (col >= COL_scxx && col <= COL_scyz) {
    T = c->sc;
    k = col - COL_scxx;
  } else if (col >= COL_sbxx && col <= COL_sbyz) {
    T = c->sb;
    k = col - COL_sbxx;
  } else if (col >= COL_Fvxx && col <= COL_Fvyz) {
    T = c->fabric;
    k = col - COL_Fvxx;
  } else {
    return NAN;
  }
  a = ia[k];
  b = ib[k];
  return sym(T, a, b);
}

typedef struct {
  cg_cli *o;
  gn_table_writer *w;
  const char **names;
  gn_cg_grid g;
  int have_grid;
  long nused, step_lo, step_hi;
  char *notes; /* -o FILE.vti: the provenance lines, for its FieldData */
  size_t nlen, ncap;
  int nomem;
} cg_job;

/* A provenance line: a "# " comment of the table, or (-o FILE.vti, no
 * table) a line of the image data's provenance (gn_cg_write_vti_raw). */
static void
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    note(cg_job *job, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  char line[8192];
  int k = vsnprintf(line, sizeof line, fmt, ap);
  va_end(ap);
  if (k < 0)
    return;
  if (job->w) {
    gn_table_comment(job->w, "%s", line);
    return;
  }
  size_t len = strlen(line);
  if (job->nlen + len + 2 > job->ncap) {
    size_t cap = 2 * (job->nlen + len + 2);
    char *q = realloc(job->notes, cap);
    if (!q) {
      job->nomem = 1;
      return;
    }
    job->notes = q;
    job->ncap = cap;
  }
  memcpy(job->notes + job->nlen, line, len);
  job->nlen += len;
  job->notes[job->nlen++] = '\n';
  job->notes[job->nlen] = 0;
}

/* sqrt(3 J2) of the symmetric part of t9 (sigdev, Fvdev): NaN when
 * gn_tensor_decompose fails.  Its sdev is sqrt(3 j2) of the deviator
 * scaled by powers of two, which are exact while every nonzero component
 * lies in [2^-300, 2^300]: there the same operations unscaled give the
 * same bits (every intermediate is normal; a square of a difference below
 * 2^-511 of the largest is under half an ulp of the sum either way), and
 * the eigenvectors the decomposition also finds (4 % of granum cg's time
 * on 64^3 cells) are not needed; outside it, gn_tensor_decompose. */
static double
sqrt3j2(const double t9[9], const gn_tensor_opts *to)
{
  double t[6];
  gn_tensor_sym_from9(t9, t);
  int plain = 1;
  for (int i = 0; i < 6; i++) {
    double a = fabs(t[i]);
    plain &= a == 0 || (a >= 0x1p-300 && a <= 0x1p300);
  }
  if (!plain) {
    gn_tensor_decomp d;
    return gn_tensor_decompose(t, to, &d) == GN_OK ? d.sdev : NAN;
  }
  double q = (t[0] + t[1] + t[2]) / 3.0;
  double b0 = t[0] - q, b1 = t[1] - q, b2 = t[2] - q;
  double j2 = 0.5 * (b0 * b0 + b1 * b1 + b2 * b2) + t[3] * t[3] + t[4] * t[4]
              + t[5] * t[5];
  return sqrt(3.0 * j2);
}

/* One block of rows: every cell of the grid.  With w NULL nothing is
 * written: *inf is set to the name of the first column with an infinite
 * value (an overflow, cli_rows_end), or left NULL. */
static int
print_grid(cg_cli *o, gn_table_writer *w, const gn_cg_grid *g, const char **inf)
{
  gn_tensor_opts to;
  gn_tensor_opts_init(&to);
  /* sqrt(3 J2) only for the columns that print it */
  int want_sd = 0, want_fd = 0;
  for (size_t q = 0; q < o->ncols; q++) {
    want_sd |= o->cols[q] == COL_sigdev || o->cols[q] == COL_sdev;
    want_fd |= o->cols[q] == COL_Fvdev;
  }
  for (size_t k = 0; k < g->ncell; k++) {
    gn_cg_cell c;
    gn_cg_cell_get(g, k, &c);
    double sdev = want_sd ? sqrt3j2(c.s, &to) : NAN;
    double fvdev = want_fd ? sqrt3j2(c.fabric, &to) : NAN;
    /* one row of numbers (the flags, a small integer, print as one) */
    double row[NCOLS];
    for (size_t q = 0; q < o->ncols; q++) {
      int col = o->cols[q];
      row[q] = col == COL_flags ? (double)c.flags : value(&c, sdev, fvdev, col);
    }
    if (!w) {
      for (size_t q = 0; q < o->ncols; q++)
        if (isinf(row[q])) {
          *inf = columns[o->cols[q]].name;
          return 0;
        }
      continue;
    }
    if (gn_table_row(w, o->ncols, row) != GN_OK)
      return -1;
  }
  return 0;
}

/* The grid's block whole or not at all: the rows' values are computed
 * once without writing, and an infinite one is an overflow (cli_rows_end's
 * error, nothing written); then they are computed again and written
 * straight to the output (no copy held in memory: 170 MB for 64^3
 * cells). */
static int
emit_grid(cg_job *job, long step, int block, gn_errctx *e)
{
  cg_cli *o = job->o;
  const char *inf = NULL;
  print_grid(o, NULL, &job->g, &inf);
  if (inf)
    return cli_rows_end(job->w, step, inf, o->out.output, e);
  if (block)
    gn_table_block(job->w, "step %ld", step);
  print_grid(o, job->w, &job->g, NULL);
  return cli_rows_end(job->w, step, NULL, o->out.output, e);
}

/* Lay the grid on the first snapshot used and write the provenance. */
static int
grid_start(cg_job *job, const gn_snapshot *s, gn_errctx *e)
{
  cg_cli *o = job->o;
  gn_table_writer *w = job->w;
  gn_cg_grid *g = &job->g;
  gn_cg_opts co = o->cg;
  if (o->have_region) {
    co.use_region = 1;
    for (int a = 0; a < 3; a++) {
      int box = isnan(o->region[2 * a]);
      co.lo[a] = box ? s->box.lo[a] : o->region[2 * a];
      co.hi[a] = box ? s->box.hi[a] : o->region[2 * a + 1];
    }
  }
  int rc = gn_cg_grid_init(g, &co, &s->box, e);
  if (rc != GN_OK) /* the options against the snapshot's box: bad input */
    return rc == GN_ENOMEM ? rc : GN_EFORMAT;
  job->have_grid = 1;
  if (g->tilted && (o->vti || o->image))
    return gn_error_set(e, GN_EFORMAT, NULL, 0,
                        "%s: the box of step %ld is triclinic (xy %g, xz "
                        "%g, yz %g) and VTK image data holds only an "
                        "orthogonal grid; nothing written",
                        o->vti ? "--vti" : o->out.output, s->step, s->box.xy,
                        s->box.xz, s->box.yz);
  const gn_cg_opts *go = &g->o;
  note(job, "kernel: %s%s; %s; %s %zux%zux%zu cells of %.17g x %.17g x %.17g",
       gn_cg_kernel_name(go->kernel),
       go->kernel == GN_CG_KERNEL_GAUSS ? " (cut, renormalised)" : "",
       go->sample == GN_CG_SAMPLE_CELL ? "cell means"
                                       : "values at the cell centres",
       go->geom == GN_CG_GEOM_PROFILE ? "profile," : "grid,", g->n[0], g->n[1],
       g->n[2], g->h[0], g->h[1], g->h[2]);
  if (go->kernel != GN_CG_KERNEL_HEAVISIDE && g->nq > 0)
    note(job,
         "width: %.17g; %s%.17g; %d Gauss-Legendre nodes a piece "
         "of a branch vector",
         go->width, go->kernel == GN_CG_KERNEL_GAUSS ? "cutoff: " : "support: ",
         go->kernel == GN_CG_KERNEL_GAUSS ? go->cutoff : go->width, g->nq);
  else if (go->kernel != GN_CG_KERNEL_HEAVISIDE)
    note(job,
         "width: %.17g; cutoff: %.17g; 3 to 10 Gauss-Legendre "
         "nodes a piece of a branch vector by its length (within "
         "1e-12 of the contact)",
         go->width, go->cutoff);
  note(job,
       "region: %.17g:%.17g,%.17g:%.17g,%.17g:%.17g; periodic: "
       "%c%c%c",
       g->lo[0], g->hi[0], g->lo[1], g->hi[1], g->lo[2], g->hi[2],
       g->periodic[0] ? 'p' : 'f', g->periodic[1] ? 'p' : 'f',
       g->periodic[2] ? 'p' : 'f');
  if (g->tilted)
    note(job,
         "triclinic box: tilt xy %.17g, xz %.17g, yz %.17g; the "
         "grid, region and kernel in its lattice coordinates "
         "(parallelepiped cells of volume %.17g); x y z the "
         "Cartesian cell centres",
         g->tilt[0], g->tilt[1], g->tilt[2], g->cell_volume);
  if (o->external)
    note(job,
         "external: the residual f_i - sum_c f_ic - m_i g (g = "
         "%.17g,%.17g,%.17g) as a boundary stress (branch r_i "
         "along it from the surface) and the body force b",
         o->gravity[0], o->gravity[1], o->gravity[2]);
  if (s->has & GN_SNAPSHOT_HAS_CONTACTS_UNREAD)
    note(job, "note: the contacts were not read (an atom dump "
              "without --contacts): coord, C, the fabric and the "
              "contact, boundary and total stresses are nan (flag "
              "32); give the contact dump with --contacts FILE for "
              "them");
  note(job, "stress sign: %s",
       go->tension_positive ? "tension positive" : "compression positive");
  note(job, "units: lengths, masses, forces of the dump; n "
            "1/length^3, rho mass/length^3, stress force/length^2");
  if (!o->average && w)
    gn_table_columns(w, o->ncols, job->names);
  return GN_OK;
}

/* One snapshot (a cli_loop_fn). */
static int
add_snapshot(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
             gn_errctx *e)
{
  (void)pos;
  cg_job *job = user;
  cg_cli *o = job->o;
  if (o->average && (s->step < o->first || s->step > o->last))
    return GN_OK;
  if (o->image && !o->average && job->nused == 1)
    return gn_error_set(e, GN_EFORMAT, NULL, 0,
                        "step %ld: a second snapshot (after step %ld), and "
                        "%s holds one grid: give --average FIRST:LAST (':' "
                        "for the mean of them all); nothing written",
                        s->step, job->step_hi, o->out.output);
  int rc;
  const double *fext = NULL;
  if (o->external) {
    if (3 * s->n > o->rescap) {
      double *q = realloc(o->res, 3 * s->n * sizeof *q);
      if (!q)
        return gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      o->res = q;
      o->rescap = 3 * s->n;
    }
    if ((rc = gn_snapshot_residual(s, o->gravity, o->res, e)) != GN_OK)
      return GN_EFORMAT; /* the dump lacks what --external needs */
    fext = o->res;
  }
  if (!job->have_grid && (rc = grid_start(job, s, e)) != GN_OK)
    return rc;
  if ((rc = gn_cg_add(&job->g, s, fext, e)) != GN_OK)
    return rc == GN_ENOTSUP ? GN_EFORMAT : rc;
  if (job->nused == 0)
    job->step_lo = s->step;
  job->step_hi = s->step;
  job->nused++;
  if (!o->average && !o->image) {
    if ((rc = emit_grid(job, s->step, 1, e)) != GN_OK)
      return rc;
    gn_cg_grid_reset(&job->g);
  }
  return GN_OK;
}

int
main_cg(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "cg", argc, argv);
  cg_cli o;
  memset(&o, 0, sizeof o);
  cli_output_init(&o.out);
  cli_loop_init(&o.loop);
  gn_cg_opts_init(&o.cg);
  int rc = parse(&c, &o, argc, argv);
  if (rc >= 0)
    return rc;
  if (o.list) {
    for (size_t k = 0; k < o.ncols; k++)
      printf("%s\n", columns[o.cols[k]].name);
    return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_INPUT;
  }
  gn_table_writer *w = NULL;
  if (!o.image && !(w = cli_table_open(&c, &o.out)))
    return CLI_EXIT_INPUT;
  const char *names[NCOLS];
  for (size_t k = 0; k < o.ncols; k++)
    names[k] = columns[o.cols[k]].name;
  cg_job job;
  memset(&job, 0, sizeof job);
  job.o = &o;
  job.w = w;
  job.names = names;
  if (!w) { /* the table's first provenance lines (cli_table_open) */
    note(&job, "granum %s %s", c.cmd, gn_version());
    note(&job, "command: %s", c.cmdline);
  }
  o.loop.table = w;
  o.loop.progress = o.progress ? 1 : CLI_PROGRESS_AUTO;
  int status = cli_loop_run(&c, &o.loop, add_snapshot, &job);
  if (status == CLI_EXIT_OK && job.nused == 0) {
    cli_error(&c, "no snapshot with a step in %ld:%ld (of %ld read)", o.first,
              o.last, o.loop.nsnap);
    status = CLI_EXIT_INPUT;
  }
  if (status == CLI_EXIT_OK && o.average && w) {
    gn_table_comment(w, "averaged over %ld snapshots, steps %ld to %ld",
                     job.nused, job.step_lo, job.step_hi);
    gn_table_columns(w, o.ncols, names);
    gn_errctx e;
    gn_errctx_clear(&e);
    rc = emit_grid(&job, job.step_hi, 0, &e);
    if (rc != GN_OK) {
      cli_input_error(&c, &e);
      status = cli_exit_status(rc);
    }
  }
  if (status == CLI_EXIT_OK && o.vti) {
    gn_errctx e;
    gn_errctx_clear(&e);
    if ((rc = gn_cg_write_vti(&job.g, o.vti, &e)) != GN_OK) {
      cli_input_error(&c, &e);
      status = cli_exit_status(rc);
    }
  }
  if (status == CLI_EXIT_OK && o.image) {
    gn_errctx e;
    gn_errctx_clear(&e);
    /* the table's last provenance line: its block, or its average */
    if (o.average)
      note(&job, "averaged over %ld snapshots, steps %ld to %ld", job.nused,
           job.step_lo, job.step_hi);
    else
      note(&job, "block: step %ld", job.step_hi);
    if (job.nomem)
      rc = gn_error_set(&e, GN_ENOMEM, o.out.output, 0, "out of memory");
    else
      rc = gn_cg_write_vti_raw(&job.g, o.out.output, job.notes, &e);
    if (rc != GN_OK) {
      cli_input_error(&c, &e);
      status = cli_exit_status(rc);
    }
  }
  gn_cg_grid_free(&job.g);
  free(job.notes);
  free(o.res);
  return w ? cli_table_close(&c, &w, status) : status;
}
