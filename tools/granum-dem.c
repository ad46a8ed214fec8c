/* granum-dem.c -- `granum dem`: run granum's reference DEM kernel (gn_dem.h)
 * through the preparation and loading protocols of imole-2014 §II /
 * kumar-2014 §3 -- random gas, isotropic compression to a target volume
 * fraction (or by the pressure servo to a target pressure), relaxation,
 * then uniaxial compression (co-sinusoidal, Eq. 1), the volume-conserving
 * deviatoric modes D2 and D3, cyclic pure shear or a triaxial test --
 * writing a dump every K steps and a log table of each of those steps
 * (granum-dem(1)).  Options, the choice of stages and the printing; the
 * strain paths and the servo are gn_dem_run_control (lib/dem). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include <granum/gn_dem.h>
#include <granum/gn_io.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* --springs: where -i takes the tangential springs from */
enum { SPRINGS_AUTO = -1, SPRINGS_ZERO = 0, SPRINGS_FORCES = 1 };

typedef struct {
  cli_output out; /* the log table: out.output is --log */
  const char *dump;
  gn_io_format dump_fmt;
  gn_dem_params p;
  size_t n;
  double w, rmean, nu0, vrms;
  double restitution; /* NaN: --gn given or default */
  int gn_given;
  unsigned long seed;
  gn_dem_protocol_opts pr; /* the protocol (gn_dem_protocol_build) */
  long every;
  const char *input;      /* start from the last snapshot of this dump */
  gn_io_reader_opts in;   /* its reader: -F, --contacts, --map, --preset */
  int springs;            /* --springs: SPRINGS_* */
  int total_v;            /* --total-velocities given */
  double hrate[3];        /* its tilt rates d(xy, xz, yz)/dt */
  const char *restart;    /* start from this checkpoint */
  int threads;            /* --threads */
  const char *checkpoint; /* write a checkpoint at the end */
  const char *probe;      /* the stiffness probe's table */
  gn_dem_probe_opts po;
  int progress;
} dem_opts;

static void
usage(FILE *fp)
{
  fputs(
      "Usage: granum dem [OPTIONS]\n"
      "Run granum's reference DEM kernel (polydisperse spheres, periodic\n"
      "deformable box): random gas, isotropic compression to --nu, "
      "relaxation\n"
      "and (protocol uniaxial) co-sinusoidal uniaxial compression along z\n"
      "(imole-2014 Eq. 1); a dump every K steps (-o) and a log table of\n"
      "those steps (stdout or --log).\n"
      "\n"
      "Particles:\n"
      "  -n, --particles N      number of spheres [1000]\n"
      "  -w, --width W          polydispersity rmax/rmin, uniform in radius "
      "[1.5]\n"
      "      --rmean R          mean radius <r> [1]\n"
      "      --density RHO      particle density [2000]\n"
      "      --nu0 X            volume fraction of the initial gas [0.2]\n"
      "      --vrms V           rms velocity component of the gas [0.05]\n"
      "      --seed S           random seed (GSL mt19937) [1]\n"
      "      --restart FILE     continue exactly from a checkpoint (all state\n"
      "                         and parameters from it) [a gas]\n"
      "  -i, --input FILE       start from the last snapshot of this dump\n"
      "                         (periodic box, orthogonal or tilted; "
      "positions,\n"
      "                         radii, velocities, angular velocities; masses\n"
      "                         from --density) [a gas]\n"
      "  -F, --in-format FMT    -i's format (granum-dump(5)) [auto]\n"
      "      --contacts FILE    -i's contacts, for a LAMMPS dump local\n"
      "      --map KEY=COL,...  their columns (ftx fty ftz: tangential force)\n"
      "      --preset NAME      a named column map (lammps-hooke)\n"
      "      --dedup            keep a pair listed twice once [an error]\n"
      "      --springs S        -i's tangential springs: forces (each contact\n"
      "                         law solved for the spring that gives its\n"
      "                         tangential force ft at the snapshot's state) "
      "or\n"
      "                         zero [forces when the contacts carry ft]\n"
      "      --total-velocities XY,XZ,YZ\n"
      "                         -i's velocities are total ones (LAMMPS fix\n"
      "                         deform ... remap v) with the stream of these\n"
      "                         tilt rates d(xy)/dt, d(xz)/dt, d(yz)/dt\n"
      "                         [peculiar]\n"
      "Contacts:\n",
      fp);
  /* the names from the library's registries (HACKING, section 9) */
  CLI_HELP_ENUM(fp, "      --model M", "", gn_dem_model_name, " [linear]");
  fputs(
      "      --kn K             normal stiffness; hertz: (4/3) E* [1e5]\n"
      "      --gn G             normal viscosity [1000]\n"
      "      --restitution E    linear: the viscosity for restitution E of "
      "the\n"
      "                         smallest pair (instead of --gn)\n"
      "      --kt K             tangential stiffness [0.2 kn]\n"
      "      --gt G             tangential viscosity [0.2 gn]\n"
      "      --mu X             Coulomb friction; 0: no tangential forces "
      "[0]\n"
      "      --gb G             background damping of translation [100]\n"
      "      --gbr G            background damping of rotation [0]\n"
      "      --hertz-overlap X  hertz: overlap/rmin for the time step "
      "[0.01]\n"
      "      --lammps           LAMMPS conventions (half-step velocity in the\n"
      "                         dashpots, lever arm = radius, spring only\n"
      "                         projected when the contact turns)\n",
      fp);
  CLI_HELP_ENUM(fp, "      --damping D", "", gn_dem_damping_name,
                ": --gn, --gt viscosities in M/T, or rates in 1/T times "
                "each pair's m* (as LAMMPS's gamma_n, gamma_t) [viscosity]");
  fputs("      --max-overlap X    stop when an overlap exceeds X r_min; 0: "
        "never\n"
        "                         [0.5]\n",
        fp);
  fputs(
      "Time step:\n"
      "      --dt-factor F      dt = F t_c of the smallest pair [0.02]\n"
      "      --dt DT            the time step itself, at most t_c/2 "
      "(overrides\n"
      "                         --dt-factor)\n"
      "      --skin X           neighbour-list margin, in units of r_min "
      "[0.3]\n"
      "      --no-sort          keep the particles in their given order (no\n"
      "                         re-sorting along a space-filling curve)\n"
      "      --threads N        OpenMP threads for the forces, the neighbour\n"
      "                         search and the integration; a run repeats\n"
      "                         itself bit for bit for the same N [1]\n"
      "Protocol:\n",
      fp);
  CLI_HELP_ENUM(fp, "      --protocol P", "", gn_dem_protocol_name,
                " [iso]: the gas; iso: gas, compression, relaxation; "
                "uniaxial: iso, then uniaxial; d2, d3: iso, then "
                "volume-conserving deviatoric loading and unloading; cyclic: "
                "iso, then cyclic pure shear D2; triaxial: iso, then z "
                "compressed with x, y held at --pressure; pressure: iso, "
                "then the pressure servo to --pressure; shear: iso, then "
                "simple shear gamma_xy (the tilt xy)");
  fputs("      --nu X             target volume fraction of the compression "
        "[0.7]\n"
        "      --rate R           largest strain rate of the compression and "
        "of\n"
        "                         the uniaxial test [1e-3]\n",
        fp);
  CLI_HELP_ENUM(fp, "      --shape S",
                "compression path: ", gn_dem_compression_name,
                " (Eq. 1, or constant true strain rate) [cos]");
  fputs(
      "      --gas-time T       gas stage, in units of t_c [50]\n"
      "      --steps N          gas stage: exactly N steps (overrides\n"
      "                         --gas-time)\n"
      "      --relax-time T     relaxation, in units of t_c [500]\n"
      "      --strain X         uniaxial: largest strain 1 - Lz/Lz0; d2, d3,\n"
      "                         cyclic, triaxial: amplitude of the true\n"
      "                         strain eps; shear: of gamma_xy [0.05]\n"
      "      --period T         period of Eq. 1 (uniaxial) or of one cycle\n"
      "                         [from --rate]\n"
      "      --load-only        uniaxial, d2, d3, shear: loading only\n"
      "      --cycles N         d2, d3, shear: loading-unloading cycles;\n"
      "                         cyclic, shear --symmetric: cycles 0, X, 0,\n"
      "                         -X, 0 [1]\n"
      "      --symmetric        shear: cyclic simple shear 0, X, 0, -X, 0\n",
      fp);
  CLI_HELP_ENUM(fp, "      --wave W",
                "d2, d3, cyclic, triaxial, shear: ", gn_dem_wave_name,
                " strain in time [cos]");
  fputs(
      "      --pressure P       pressure: target pressure; triaxial: the\n"
      "                         lateral stress [pressure after relaxation]\n"
      "      --servo-time T     pressure: servo stage, in units of t_c "
      "[2000]\n"
      "      --wall-mass M      servo wall mass [total particle mass]\n"
      "      --wall-damping G   servo wall damping [critical, estimated]\n"
      "Output:\n"
      "  -o, --output FILE      the dump (native; .h5 or --dump-format hdf5:\n"
      "                         HDF5; .gz: gzip'ed) [none]\n"
      "      --dump-format F    native or hdf5 [from the name]\n"
      "  -k, --every K          a log row and a snapshot every K steps "
      "[1000]\n"
      "      --log FILE         the log table (default: stdout)\n"
      "      --checkpoint FILE  write the complete final state (for "
      "--restart)\n"
      "      --probe FILE       after the stages: the stiffness probe's table\n"
      "                         C11 C22 C33 C12 C13 C23 C44 C55 C66 with\n"
      "                         errors, from +-X strains along x, y, z and\n"
      "                         +-X simple shears yz, xz, xy\n"
      "      --probe-strain X   the probe's strain increment [1e-4]\n"
      "      --probe-relax N    steps of relaxation after each increment "
      "[2000]\n"
      "      --format tsv|csv   field separator of the log [tsv]\n"
      "      --precision N      significant digits, 1..17 [17]\n"
      "      --no-header        omit the # lines and the column-name line\n"
      "      --progress         a progress line on stderr: % done, time left,\n"
      "                         stage, step [when a terminal]\n"
      "  -h, --help             print this help and exit\n"
      "  -V, --version          print the version and exit\n"
      "\n"
      "Columns, units and the equations: man granum-dem.\n",
      fp);
}

enum {
  OPT_RMEAN = CLI_OPT_FIRST_FREE,
  OPT_DENSITY,
  OPT_NU0,
  OPT_VRMS,
  OPT_SEED,
  OPT_MODEL,
  OPT_KN,
  OPT_GN,
  OPT_REST,
  OPT_KT,
  OPT_GT,
  OPT_MU,
  OPT_GB,
  OPT_GBR,
  OPT_HOV,
  OPT_LAMMPS,
  OPT_DTF,
  OPT_DT,
  OPT_PROTO,
  OPT_NU,
  OPT_RATE,
  OPT_SHAPE,
  OPT_GAS_TIME,
  OPT_RELAX_TIME,
  OPT_STRAIN,
  OPT_PERIOD,
  OPT_LOAD_ONLY,
  OPT_DUMP_FMT,
  OPT_LOG,
  OPT_PROGRESS,
  OPT_STEPS,
  OPT_DAMPING,
  OPT_MAXOV,
  OPT_SKIN,
  OPT_NOSORT,
  OPT_THREADS,
  OPT_RESTART,
  OPT_CKPT,
  OPT_CYCLES,
  OPT_SYMMETRIC,
  OPT_WAVE,
  OPT_PRESSURE,
  OPT_SERVO_TIME,
  OPT_WALL_MASS,
  OPT_WALL_DAMPING,
  OPT_PROBE,
  OPT_PROBE_STRAIN,
  OPT_PROBE_RELAX,
  OPT_SPRINGS,
  OPT_TOTALV
};

/* A number option: parsed into *dst when within [lo, hi] (open at lo when
 * lo_open). */
static void
num(cli_ctx *c, const char *name, const char *arg, double *dst, double lo,
    int lo_open, double hi)
{
  double x;
  if (cli_parse_double(arg, &x) || !isfinite(x) || x < lo
      || (lo_open && x == lo) || x > hi)
    cli_usage(c, "--%s: '%s' is not a number in %s%g, %g]", name, arg,
              lo_open ? "(" : "[", lo, hi);
  else
    *dst = x;
}

static int
parse(cli_ctx *c, dem_opts *o, int argc, char **argv)
{
  static const struct option longopts[]
      = { { "particles", required_argument, NULL, 'n' },
          { "width", required_argument, NULL, 'w' },
          { "rmean", required_argument, NULL, OPT_RMEAN },
          { "density", required_argument, NULL, OPT_DENSITY },
          { "nu0", required_argument, NULL, OPT_NU0 },
          { "vrms", required_argument, NULL, OPT_VRMS },
          { "seed", required_argument, NULL, OPT_SEED },
          { "input", required_argument, NULL, 'i' },
          CLI_INPUT_LONGOPTS,
          { "springs", required_argument, NULL, OPT_SPRINGS },
          { "total-velocities", required_argument, NULL, OPT_TOTALV },
          { "model", required_argument, NULL, OPT_MODEL },
          { "kn", required_argument, NULL, OPT_KN },
          { "gn", required_argument, NULL, OPT_GN },
          { "restitution", required_argument, NULL, OPT_REST },
          { "kt", required_argument, NULL, OPT_KT },
          { "gt", required_argument, NULL, OPT_GT },
          { "mu", required_argument, NULL, OPT_MU },
          { "gb", required_argument, NULL, OPT_GB },
          { "gbr", required_argument, NULL, OPT_GBR },
          { "hertz-overlap", required_argument, NULL, OPT_HOV },
          { "lammps", no_argument, NULL, OPT_LAMMPS },
          { "damping", required_argument, NULL, OPT_DAMPING },
          { "max-overlap", required_argument, NULL, OPT_MAXOV },
          { "skin", required_argument, NULL, OPT_SKIN },
          { "no-sort", no_argument, NULL, OPT_NOSORT },
          { "threads", required_argument, NULL, OPT_THREADS },
          { "restart", required_argument, NULL, OPT_RESTART },
          { "checkpoint", required_argument, NULL, OPT_CKPT },
          { "probe", required_argument, NULL, OPT_PROBE },
          { "probe-strain", required_argument, NULL, OPT_PROBE_STRAIN },
          { "probe-relax", required_argument, NULL, OPT_PROBE_RELAX },
          { "dt-factor", required_argument, NULL, OPT_DTF },
          { "dt", required_argument, NULL, OPT_DT },
          { "protocol", required_argument, NULL, OPT_PROTO },
          { "nu", required_argument, NULL, OPT_NU },
          { "rate", required_argument, NULL, OPT_RATE },
          { "shape", required_argument, NULL, OPT_SHAPE },
          { "gas-time", required_argument, NULL, OPT_GAS_TIME },
          { "steps", required_argument, NULL, OPT_STEPS },
          { "relax-time", required_argument, NULL, OPT_RELAX_TIME },
          { "strain", required_argument, NULL, OPT_STRAIN },
          { "period", required_argument, NULL, OPT_PERIOD },
          { "load-only", no_argument, NULL, OPT_LOAD_ONLY },
          { "cycles", required_argument, NULL, OPT_CYCLES },
          { "symmetric", no_argument, NULL, OPT_SYMMETRIC },
          { "wave", required_argument, NULL, OPT_WAVE },
          { "pressure", required_argument, NULL, OPT_PRESSURE },
          { "servo-time", required_argument, NULL, OPT_SERVO_TIME },
          { "wall-mass", required_argument, NULL, OPT_WALL_MASS },
          { "wall-damping", required_argument, NULL, OPT_WALL_DAMPING },
          { "output", required_argument, NULL, 'o' },
          { "dump-format", required_argument, NULL, OPT_DUMP_FMT },
          { "every", required_argument, NULL, 'k' },
          { "log", required_argument, NULL, OPT_LOG },
          { "format", required_argument, NULL, CLI_OPT_FORMAT },
          { "precision", required_argument, NULL, CLI_OPT_PRECISION },
          { "no-header", no_argument, NULL, CLI_OPT_NOHEADER },
          { "progress", no_argument, NULL, OPT_PROGRESS },
          { "help", no_argument, NULL, 'h' },
          { "version", no_argument, NULL, 'V' },
          { NULL, 0, NULL, 0 } };
  int opt;
  long l;
  int kt_given = 0, gt_given = 0;
  while ((opt = cli_getopt(c, argc, argv, "hVn:w:o:k:i:F:", longopts)) != -1) {
    switch (opt) {
    case 'h':
      usage(stdout);
      return CLI_EXIT_OK;
    case 'V':
      return cli_version(c);
    case 'n':
      if (cli_option_long(c, "particles", optarg, 1, 100000000, &l) == 0)
        o->n = (size_t)l;
      break;
    case 'w':
      num(c, "width", optarg, &o->w, 1, 0, 1e3);
      break;
    case OPT_RMEAN:
      num(c, "rmean", optarg, &o->rmean, 0, 1, 1e300);
      break;
    case OPT_DENSITY:
      num(c, "density", optarg, &o->p.density, 0, 1, 1e300);
      break;
    case OPT_NU0:
      num(c, "nu0", optarg, &o->nu0, 0, 1, M_PI / 6);
      break;
    case OPT_VRMS:
      num(c, "vrms", optarg, &o->vrms, 0, 0, 1e300);
      break;
    case OPT_SEED:
      if (cli_option_long(c, "seed", optarg, 0, LONG_MAX, &l) == 0)
        o->seed = (unsigned long)l;
      break;
    case 'i':
      o->input = optarg;
      break;
    case OPT_TOTALV: {
      /* three rates XY,XZ,YZ */
      char buf[256];
      snprintf(buf, sizeof buf, "%s", optarg);
      char *f[3] = { buf, NULL, NULL }, *q = buf;
      int nf = 1;
      for (; *q && nf <= 3; q++)
        if (*q == ',') {
          *q = 0;
          if (nf < 3)
            f[nf] = q + 1;
          nf++;
        }
      int bad = nf != 3 || strlen(optarg) >= sizeof buf;
      for (int a = 0; a < 3 && !bad; a++)
        if (cli_parse_double(f[a], &o->hrate[a]) || !isfinite(o->hrate[a]))
          bad = 1;
      if (bad)
        cli_usage(c,
                  "--total-velocities: '%s' is not three numbers XY,XZ,YZ "
                  "(the tilt rates d(xy)/dt, d(xz)/dt, d(yz)/dt)",
                  optarg);
      o->total_v = 1;
      break;
    }
    case OPT_SPRINGS:
      switch (
          cli_option_pick(c, "springs", optarg,
                          (const char *const[]){ "forces", "zero", NULL })) {
      case 0:
        o->springs = SPRINGS_FORCES;
        break;
      case 1:
        o->springs = SPRINGS_ZERO;
        break;
      }
      break;
    case OPT_MODEL:
      if (gn_dem_model_parse(optarg, &o->p.model) != GN_OK)
        CLI_USAGE_ENUM(c, "--model", optarg, "", gn_dem_model_name);
      break;
    case OPT_KN:
      num(c, "kn", optarg, &o->p.kn, 0, 1, 1e300);
      break;
    case OPT_GN:
      num(c, "gn", optarg, &o->p.gn, 0, 0, 1e300);
      o->gn_given = 1;
      break;
    case OPT_REST:
      num(c, "restitution", optarg, &o->restitution, 0, 1, 1);
      break;
    case OPT_KT:
      num(c, "kt", optarg, &o->p.kt, 0, 0, 1e300);
      kt_given = 1;
      break;
    case OPT_GT:
      num(c, "gt", optarg, &o->p.gt, 0, 0, 1e300);
      gt_given = 1;
      break;
    case OPT_MU:
      num(c, "mu", optarg, &o->p.mu, 0, 0, 1e300);
      break;
    case OPT_GB:
      num(c, "gb", optarg, &o->p.gb, 0, 0, 1e300);
      break;
    case OPT_GBR:
      num(c, "gbr", optarg, &o->p.gbr, 0, 0, 1e300);
      break;
    case OPT_HOV:
      num(c, "hertz-overlap", optarg, &o->p.hertz_overlap, 0, 1, 0.999);
      break;
    case OPT_LAMMPS:
      o->p.lammps = 1;
      break;
    case OPT_DAMPING:
      if (gn_dem_damping_parse(optarg, &o->p.damping) != GN_OK)
        CLI_USAGE_ENUM(c, "--damping", optarg, "", gn_dem_damping_name);
      break;
    case OPT_MAXOV:
      num(c, "max-overlap", optarg, &o->p.max_overlap, 0, 0, 2);
      break;
    case OPT_SKIN:
      num(c, "skin", optarg, &o->p.skin, 0, 1, 10);
      break;
    case OPT_NOSORT:
      o->p.sort = 0;
      break;
    case OPT_THREADS:
      if (cli_option_long(c, "threads", optarg, 1, GN_DEM_MAX_THREADS, &l) != 0)
        break;
      if (l > 1 && !gn_dem_threads_available())
        cli_usage(c,
                  "--threads %ld: this granum was built without OpenMP "
                  "(1 only)",
                  l);
      else
        o->threads = (int)l;
      break;
    case OPT_RESTART:
      o->restart = optarg;
      break;
    case OPT_CKPT:
      o->checkpoint = optarg;
      break;
    case OPT_PROBE:
      o->probe = optarg;
      break;
    case OPT_PROBE_STRAIN:
      num(c, "probe-strain", optarg, &o->po.delta, 0, 1, 0.01);
      break;
    case OPT_PROBE_RELAX:
      cli_option_long(c, "probe-relax", optarg, 0, LONG_MAX,
                      &o->po.relax_steps);
      break;
    case OPT_DTF:
      num(c, "dt-factor", optarg, &o->p.dt_factor, 0, 1, 0.5);
      break;
    case OPT_DT:
      num(c, "dt", optarg, &o->p.dt, 0, 1, 1e300);
      break;
    case OPT_PROTO:
      if (gn_dem_protocol_parse(optarg, &o->pr.protocol) != GN_OK)
        CLI_USAGE_ENUM(c, "--protocol", optarg, "", gn_dem_protocol_name);
      break;
    case OPT_CYCLES:
      cli_option_long(c, "cycles", optarg, 1, 1000000, &o->pr.cycles);
      break;
    case OPT_WAVE:
      if (gn_dem_wave_parse(optarg, &o->pr.wave) != GN_OK)
        CLI_USAGE_ENUM(c, "--wave", optarg, "", gn_dem_wave_name);
      break;
    case OPT_PRESSURE:
      num(c, "pressure", optarg, &o->pr.pressure, 0, 1, 1e300);
      break;
    case OPT_SERVO_TIME:
      num(c, "servo-time", optarg, &o->pr.servo_time, 0, 1, 1e12);
      break;
    case OPT_WALL_MASS:
      num(c, "wall-mass", optarg, &o->pr.wall_mass, 0, 1, 1e300);
      break;
    case OPT_WALL_DAMPING:
      num(c, "wall-damping", optarg, &o->pr.wall_damping, 0, 0, 1e300);
      break;
    case OPT_NU:
      num(c, "nu", optarg, &o->pr.nu, 0, 1, 0.99);
      break;
    case OPT_RATE:
      num(c, "rate", optarg, &o->pr.rate, 0, 1, 1e300);
      break;
    case OPT_SHAPE:
      if (gn_dem_compression_parse(optarg, &o->pr.compression) != GN_OK)
        CLI_USAGE_ENUM(c, "--shape", optarg, "", gn_dem_compression_name);
      break;
    case OPT_GAS_TIME:
      num(c, "gas-time", optarg, &o->pr.gas_time, 0, 0, 1e12);
      break;
    case OPT_STEPS:
      cli_option_long(c, "steps", optarg, 0, LONG_MAX, &o->pr.gas_steps);
      break;
    case OPT_RELAX_TIME:
      num(c, "relax-time", optarg, &o->pr.relax_time, 0, 0, 1e12);
      break;
    case OPT_STRAIN:
      num(c, "strain", optarg, &o->pr.strain, 0, 1, 0.9);
      break;
    case OPT_PERIOD:
      num(c, "period", optarg, &o->pr.period, 0, 1, 1e300);
      break;
    case OPT_LOAD_ONLY:
      o->pr.load_only = 1;
      break;
    case OPT_SYMMETRIC:
      o->pr.symmetric = 1;
      break;
    case 'o':
      o->dump = optarg;
      break;
    case OPT_DUMP_FMT:
      switch (
          cli_option_pick(c, "dump-format", optarg,
                          (const char *const[]){ "native", "hdf5", NULL })) {
      case 0:
        o->dump_fmt = GN_IO_FORMAT_NATIVE;
        break;
      case 1:
        o->dump_fmt = GN_IO_FORMAT_HDF5;
        break;
      }
      break;
    case 'k':
      cli_option_long(c, "every", optarg, 1, LONG_MAX, &o->every);
      break;
    case OPT_LOG:
      o->out.output = optarg;
      break;
    case OPT_PROGRESS:
      o->progress = 1;
      break;
    default:
      if (!cli_output_option(c, &o->out, opt, optarg)
          && !cli_input_option(c, &o->in, opt, optarg))
        c->nerrors++;
      break;
    }
  }
  if (optind < argc)
    cli_usage(c, "unexpected argument '%s'", argv[optind]);
  if (o->restart && o->input)
    cli_usage(c, "--restart and --input exclude each other");
  if (!o->input
      && (o->in.format != GN_IO_FORMAT_AUTO || o->in.path2 || o->in.map
          || o->in.preset || o->in.dedup || o->springs != SPRINGS_AUTO
          || o->total_v))
    cli_usage(c, "-F, --contacts, --map, --preset, --dedup, --springs and "
                 "--total-velocities go with -i");
  {
    const char *const *cl;
    int ncl = cli_contacts(&cl);
    if (ncl > 1)
      cli_usage(c,
                "--contacts given %d times ('%s', '%s'%s): -i starts from one "
                "snapshot, its contacts from one file",
                ncl, cl[0], cl[1], ncl > 2 ? ", ..." : "");
  }
  if (o->springs == SPRINGS_FORCES && !(o->p.mu > 0))
    cli_usage(c, "--springs forces needs friction (--mu > 0)");
  if (o->springs == SPRINGS_FORCES && kt_given && o->p.kt == 0)
    cli_usage(c, "--springs forces needs a tangential stiffness (--kt > 0)");
  if (!isnan(o->restitution)) {
    if (o->gn_given)
      cli_usage(c, "--gn and --restitution exclude each other");
    if (o->p.model != GN_DEM_MODEL_LINEAR)
      cli_usage(c, "--restitution is for the linear model (the Hertz "
                   "restitution depends on the impact speed): give --gn");
  }
  if (o->pr.protocol != GN_DEM_PROTOCOL_GAS && !o->input && !o->restart
      && !(o->pr.nu > o->nu0))
    cli_usage(c, "--nu %g must exceed --nu0 %g", o->pr.nu, o->nu0);
  if (o->pr.protocol == GN_DEM_PROTOCOL_PRESSURE && isnan(o->pr.pressure))
    cli_usage(c, "--protocol pressure needs --pressure P");
  if (o->pr.load_only && o->pr.cycles > 1)
    cli_usage(c, "--load-only and --cycles exclude each other");
  if (o->pr.load_only && o->pr.symmetric)
    cli_usage(c, "--load-only and --symmetric exclude each other");
  if (o->pr.symmetric && o->pr.protocol != GN_DEM_PROTOCOL_SHEAR)
    cli_usage(c, "--symmetric goes with --protocol shear");
  if (!kt_given)
    o->p.kt = -1; /* 0.2 kn */
  if (!gt_given)
    o->p.gt = -1; /* 0.2 gn */
  if (o->dump && o->dump_fmt == GN_IO_FORMAT_AUTO)
    o->dump_fmt = gn_io_format_for_output(o->dump);
  if (c->nerrors)
    return cli_usage_exit(c);
  return -1;
}

/* The log columns (granum-dem(1), OUTPUT). */
static const char *const log_names[]
    = { "step",  "time",     "stage",  "Lx",      "Ly",    "Lz",   "ezz",
        "nu",    "contacts", "C",      "sliding", "p",     "sxx",  "syy",
        "szz",   "sxy",      "sxz",    "syz",     "Ekin",  "Erot", "Epot",
        "ratio", "maxov",    "meanov", "eps",     "builds" };
#define NLOG (sizeof log_names / sizeof log_names[0])
#define LOG_RATIO 21  /* log_names[LOG_RATIO] is "ratio" */
#define LOG_BUILDS 25 /* ... and [LOG_BUILDS] "builds" (a whole number) */

typedef struct {
  cli_ctx *c;
  gn_table_writer *log;
  gn_io_writer *dump;
  gn_snapshot snap;
  gn_dem_phase stage;
  double Lz0;                /* Lz at the start of the uniaxial stage */
  const gn_dem_control *ctl; /* the controlled stage under way, or NULL */
  double t0;                 /* its start time */
  long last_step;            /* last step logged (no row twice) */
  int progress;
  double last_report;   /* time of the last progress line; 0 = none yet */
  double start;         /* wall time at the start of the run */
  double time0;         /* simulated time at the start of the run */
  double t_all;         /* ... and at the end of all the stages */
  int k_stage, n_stage; /* the stage under way (1-based) of n */
  int width;            /* of the last progress line, to blank its rest */
  int failed; /* 1: an output error, 2: a non-finite log value (message
                printed; exit 1 or 3) */
  gn_errctx e;
} run_ctx;

static int
on_output(gn_dem *d, void *user)
{
  run_ctx *r = user;
  gn_dem_obs ob;
  gn_dem_observe(d, &ob);
  if (ob.step == r->last_step)
    return 0;
  r->last_step = ob.step;
  double ezz = r->stage >= GN_DEM_PHASE_UNIAXIAL ? 1.0 - ob.L[2] / r->Lz0 : 0.0;
  double eps = 0, rate;
  if (r->ctl)
    gn_dem_control_strain(r->ctl, ob.time - r->t0, &eps, &rate);
  else if (r->stage == GN_DEM_PHASE_SHEAR)
    eps = ob.tilt[0] / ob.L[1]; /* gamma_xy */
  const double *S = ob.sigma;
  double row[NLOG] = { (double)ob.step,
                       ob.time,
                       (double)r->stage,
                       ob.L[0],
                       ob.L[1],
                       ob.L[2],
                       ezz,
                       ob.nu,
                       ob.contacts,
                       ob.C,
                       ob.sliding,
                       ob.p,
                       S[0],
                       S[4],
                       S[8],
                       0.5 * (S[1] + S[3]),
                       0.5 * (S[2] + S[6]),
                       0.5 * (S[5] + S[7]),
                       ob.ekin,
                       ob.ekin_rot,
                       ob.epot,
                       ob.epot > 0 ? ob.ekin / ob.epot : NAN,
                       ob.max_overlap,
                       ob.mean_overlap,
                       eps,
                       ob.rebuilds };
  /* issue 9: a non-finite value is an overflow or a blown-up run, never a
   * number in a row; the one documented nan is ratio without contact
   * energy.  The row goes through the overflow helper as every table's
   * (cli_rows_end): no row, exit 3 naming the step and the column. */
  const char *bad = NULL;
  int bad_nan = 0;
  for (size_t k = 1; k < NLOG && !bad; k++)
    if (!isfinite(row[k])
        && !(k == LOG_RATIO && isnan(row[k]) && !(ob.epot > 0))) {
      bad = log_names[k];
      bad_nan = isnan(row[k]);
    }
  int rc = cli_rows_begin(r->log, &r->e);
  if (rc == GN_OK) {
    gn_table_cell_long(r->log, ob.step);
    for (size_t k = 1; k < NLOG; k++)
      if (k == 2)
        gn_table_cell_long(r->log, r->stage);
      else if (k == LOG_BUILDS)
        gn_table_cell_long(r->log, (long)ob.rebuilds);
      else
        gn_table_cell_double(r->log, row[k]);
    if (gn_table_endrow(r->log) != GN_OK)
      rc = gn_error_set(&r->e, GN_EIO, NULL, 0, "write error on the log");
    else if (bad_nan) {
      gn_table_release(r->log, 0);
      rc = gn_error_set(&r->e, GN_ERANGE, NULL, 0,
                        "step %ld: %s is nan (the run became unstable); no "
                        "row written",
                        ob.step, bad);
    } else
      rc = cli_rows_end(r->log, ob.step, bad, NULL, &r->e);
  }
  if (rc != GN_OK) {
    if (r->progress && r->last_report > 0)
      fputc('\n', stderr);
    cli_error(r->c, "%s", r->e.msg);
    r->failed = rc == GN_ERANGE ? 2 : 1;
    return 1;
  }
  if (r->dump) {
    if (gn_dem_snapshot(d, &r->snap, &r->e) != GN_OK
        || gn_io_writer_put(r->dump, &r->snap, &r->e) != GN_OK) {
      cli_input_error(r->c, &r->e);
      r->failed = 1;
      return 1;
    }
  }
  if (r->progress && ob.step > 0) {
    /* "\rgranum dem: 42% done, 3.1 s left, stage 2/3 compress, step 1200,
     * ..." at most every 0.5 s from the first output after the start: the
     * fraction of the simulated time of all the stages and the time left
     * at the rate so far (as tools/loop.c's progress for files) */
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    double t = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    if (t - r->last_report >= 0.5) {
      double f = r->t_all > r->time0
                     ? (ob.time - r->time0) / (r->t_all - r->time0)
                     : 1;
      f = f < 0 ? 0 : f > 1 ? 1 : f;
      char eta[48] = "";
      if (f > 0)
        snprintf(eta, sizeof eta, ", %.*f s left",
                 (t - r->start) * (1 - f) / f < 10 ? 1 : 0,
                 (t - r->start) * (1 - f) / f);
      char line[200];
      int n = snprintf(line, sizeof line,
                       "granum dem: %.0f%% done%s, stage %d/%d %s, step %ld, "
                       "nu %.4f, C %.3f, p %.4g",
                       100 * f, eta, r->k_stage, r->n_stage,
                       gn_dem_phase_name(r->stage), ob.step, ob.nu, ob.C, ob.p);
      fprintf(stderr, "\r%s%*s", line, r->width > n ? r->width - n : 0, "");
      r->width = n;
      r->last_report = t;
    }
  }
  return 0;
}

/* The last snapshot of a dump, shifted to lo = 0: a periodic box,
 * orthogonal or tilted within LAMMPS's limits (gn_dem_create_tilted). */
static int
read_input(cli_ctx *c, const gn_io_reader_opts *opts, gn_snapshot *in)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_io_reader_opts ro = *opts;
  const char *path = ro.path;
  gn_io_reader *rd;
  int rc = gn_io_reader_open(&rd, &ro, &e);
  if (rc == GN_OK) {
    gn_snapshot next;
    gn_snapshot_init(&next);
    long nread = 0;
    while ((rc = gn_io_reader_next(rd, &next, &e)) == GN_OK) {
      gn_snapshot t = *in; /* keep the one just read */
      *in = next;
      next = t;
      nread++;
    }
    gn_snapshot_free(&next);
    if (rc == GN_EOF)
      rc = nread ? GN_OK : gn_error_set(&e, GN_EFORMAT, path, 0, "no snapshot");
    gn_io_reader_close(&rd);
  }
  if (rc == GN_OK
      && (!in->box.periodic[0] || !in->box.periodic[1] || !in->box.periodic[2]))
    rc = gn_error_set(&e, GN_EFORMAT, path, 0,
                      "step %ld: the box must be periodic along x, y and z "
                      "(granum dem's box is)",
                      in->step);
  const double *lo = in->box.lo, *hi = in->box.hi;
  if (rc == GN_OK
      && !(fabs(in->box.xy) <= 0.5 * (hi[0] - lo[0])
           && fabs(in->box.xz) <= 0.5 * (hi[0] - lo[0])
           && fabs(in->box.yz) <= 0.5 * (hi[1] - lo[1])))
    rc = gn_error_set(&e, GN_EFORMAT, path, 0,
                      "step %ld: tilt xy %.17g xz %.17g yz %.17g beyond "
                      "LAMMPS's limits (|xy|, |xz| <= L_x/2, |yz| <= L_y/2)",
                      in->step, in->box.xy, in->box.xz, in->box.yz);
  if (rc != GN_OK) {
    if (!e.file[0])
      snprintf(e.file, sizeof e.file, "%s", path);
    cli_input_error(c, &e);
    return rc;
  }
  for (size_t k = 0; k < in->n; k++)
    for (int a = 0; a < 3; a++)
      in->x[3 * k + a] -= in->box.lo[a];
  return GN_OK;
}

/* --total-velocities: the snapshot's total velocities (LAMMPS's fix
 * deform ... remap v) made peculiar, as the kernel keeps them: the
 * streaming velocity of the tilt rates h = d(xy, xz, yz)/dt at each
 * position as dumped, with LAMMPS's fractional coordinates lambda of the
 * box (compute temp/deform's h_rate lambda, the lengths held),
 *   u = (h_xy lambda_y + h_xz lambda_z, h_yz lambda_z, 0),
 * subtracted. */
static void
peculiar_velocities(gn_snapshot *s, const double h[3])
{
  const gn_box *b = &s->box;
  double Ly = b->hi[1] - b->lo[1], Lz = b->hi[2] - b->lo[2];
  for (size_t i = 0; i < s->n; i++) {
    const double *x = s->x + 3 * i;
    double lz = (x[2] - b->lo[2]) / Lz;
    double ly = (x[1] - b->lo[1] - b->yz * lz) / Ly;
    s->v[3 * i] -= h[0] * ly + h[1] * lz;
    s->v[3 * i + 1] -= h[2] * lz;
  }
}

/* The significant digits numbers were printed with: the most that any of
 * v[0..n) needs to be read back (%.*g; 17 for binary doubles), from at
 * least `most`. */
static int
digits_of(const double *v, size_t n, int most)
{
  char buf[40];
  for (size_t i = 0; i < n && most < 17; i++) {
    if (!isfinite(v[i]))
      continue;
    int p = most;
    for (; p < 17; p++) {
      snprintf(buf, sizeof buf, "%.*g", p, v[i]);
      if (strtod(buf, NULL) == v[i])
        break;
    }
    most = p;
  }
  return most;
}

/* The digits of a snapshot's particles (contacts = 0) or contact forces
 * (1): the most that the first 1000 particles' coordinates and radii (the
 * first 1000 contacts' f and ft) need, at least 6 (LAMMPS's %g: short
 * numbers, 7 or 6.9, do not say how they were rounded). */
static int
print_digits(const gn_snapshot *s, int contacts)
{
  if (contacts) {
    size_t m = s->m < 1000 ? s->m : 1000;
    return digits_of(s->ft, 3 * m, digits_of(s->f, 3 * m, 6));
  }
  size_t n = s->n < 1000 ? s->n : 1000;
  return digits_of(s->r, n, digits_of(s->x, 3 * n, 6));
}

/* How far apart two particles' surfaces can seem from the rounding of
 * their printed centres and radii at this many digits (half a unit of
 * the last digit of the largest coordinate along each axis and of the
 * largest radius, for both particles): a bound on the change of the gap
 * |x_i - x_j| - r_i - r_j by the triangle inequality. */
static double
gap_tolerance(const gn_snapshot *s, int digits)
{
  double rmax = 0;
  for (size_t i = 0; i < s->n; i++)
    if (s->r[i] > rmax)
      rmax = s->r[i];
  double M[4]
      = { fmax(fabs(s->box.lo[0]), fabs(s->box.hi[0])) + fabs(s->box.xy)
              + fabs(s->box.xz),
          fmax(fabs(s->box.lo[1]), fabs(s->box.hi[1])) + fabs(s->box.yz),
          fmax(fabs(s->box.lo[2]), fabs(s->box.hi[2])), rmax };
  double tol = 0;
  for (int a = 0; a < 4; a++)
    if (M[a] > 0 && isfinite(M[a]))
      tol += 2 * 0.5 * pow(10, floor(log10(M[a])) + 1 - digits);
  return tol;
}

/* After the kernel capped a contact (gn_dem_springs_info.capped): the
 * contacts whose dumped |ft| exceeds mu |f_n|, f_n = f - ft their dumped
 * normal force, by more than the dump's rounding (1e-9, or 2 units of the
 * last printed digit of the contact forces): the options' Coulomb limit
 * below the run's.  A contact sliding in the run that wrote the dump,
 * capped again at the first evaluation only because its f_n there takes
 * v(t) in the dashpot (granum's own dumps: the run took the predicted
 * velocity), is not counted. */
static void
coulomb_warning(const dem_opts *o, const gn_snapshot *in, const char *file)
{
  double rtol = fmax(1e-9, 2 * pow(10, 1 - print_digits(in, 1)));
  size_t over = 0, worst = 0;
  double wrel = 0, wft = 0, wlim = 0;
  for (size_t k = 0; k < in->m; k++) {
    if (in->j[k] == GN_SNAPSHOT_NO_PARTICLE)
      continue;
    const double *f = in->f + 3 * k, *t = in->ft + 3 * k;
    double t2 = 0, n2 = 0;
    for (int q = 0; q < 3; q++) {
      t2 += t[q] * t[q];
      n2 += (f[q] - t[q]) * (f[q] - t[q]);
    }
    double lim = o->p.mu * sqrt(n2), ftm = sqrt(t2);
    if (!(ftm > lim * (1 + rtol)))
      continue;
    double rel = lim > 0 ? ftm / lim - 1 : INFINITY;
    if (over++ == 0 || rel > wrel) {
      worst = k;
      wrel = rel;
      wft = ftm;
      wlim = lim;
    }
  }
  if (over > 0)
    fprintf(stderr,
            "granum dem: warning: %s: step %ld: %zu contacts' tangential "
            "forces exceed the Coulomb limit mu |f_n| of --mu %g (f_n their "
            "dumped normal forces) and are capped to it (a lower --mu than "
            "the run's?; the largest: contact %zu, ids %ld %ld, |ft| %.6g > "
            "mu |f_n| %.6g by %.3g relative)\n",
            file, in->step, over, o->p.mu, worst + 1, in->id[in->i[worst]],
            in->id[in->j[worst]], wft, wlim, wrel);
}

/* -i's tangential springs (--springs): from the contacts' tangential
 * forces, or zero with a warning when the packing is frictional. */
static int
input_springs(cli_ctx *c, const dem_opts *o, const gn_snapshot *in, gn_dem *d)
{
  const char *file = o->in.path2 ? o->in.path2 : o->input;
  int has_ft = (in->has & GN_SNAPSHOT_HAS_FT) != 0;
  int use = o->springs == SPRINGS_AUTO ? has_ft && o->p.mu > 0 && o->p.kt != 0
                                       : o->springs == SPRINGS_FORCES;
  if (!use) {
    /* the kernel's contacts, not the snapshot's: an atom dump without
     * contacts (no --contacts) has springs to lose too */
    gn_dem_obs ob;
    if (o->p.mu > 0 && o->p.kt != 0 && o->springs != SPRINGS_ZERO
        && gn_dem_observe(d, &ob) == GN_OK && ob.contacts > 0)
      fprintf(stderr,
              "granum dem: warning: -i starts every tangential spring at "
              "zero (%s gives no tangential contact forces ftx fty ftz): "
              "the stresses of a frictional packing drop at once; "
              "--restart from a --checkpoint continues exactly\n",
              file);
    return GN_OK;
  }
  if (!has_ft) {
    cli_error(c,
              "%s: step %ld: --springs forces: the contacts carry no "
              "tangential forces (ftx fty ftz; LAMMPS: --preset lammps-hooke "
              "or --map)",
              file, in->step);
    return GN_EFORMAT;
  }
  /* the particle contacts (walls have no spring in the kernel) */
  size_t m = 0;
  size_t *ij = malloc((in->m ? in->m : 1) * 2 * sizeof *ij);
  size_t *row = malloc((in->m ? in->m : 1) * sizeof *row);
  double *ft = malloc((in->m ? in->m : 1) * 3 * sizeof *ft);
  if (!ij || !row || !ft) {
    free(ij);
    free(row);
    free(ft);
    cli_error(c, "out of memory");
    return GN_ENOMEM;
  }
  for (size_t k = 0; k < in->m; k++) {
    if (in->j[k] == GN_SNAPSHOT_NO_PARTICLE)
      continue;
    ij[m] = in->i[k];
    ij[in->m + m] = in->j[k];
    memcpy(ft + 3 * m, in->ft + 3 * k, 3 * sizeof *ft);
    row[m++] = k;
  }
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_dem_springs_info info;
  int digits = print_digits(in, 0);
  double tol = gap_tolerance(in, digits);
  int rc = gn_dem_springs_from_forces(
      d, m, ij, ij + in->m, ft, o->total_v ? o->hrate : NULL, tol, &info, &e);
  if (rc != GN_OK && e.line > 0 && (size_t)e.line <= m) {
    size_t k = row[e.line - 1];
    cli_error(c, "%s: step %ld: contact %zu (ids %ld %ld): %s", file, in->step,
              k + 1, in->id[in->i[k]], in->id[in->j[k]], e.msg);
  } else if (rc != GN_OK) {
    cli_error(c, "%s: %s", file, e.msg);
  } else {
    if (info.missing > 0)
      fprintf(stderr,
              "granum dem: warning: %zu contacts of %s's step %ld are not "
              "listed in %s: their springs start at zero\n",
              info.missing, o->input, in->step, file);
    if (info.apart > 0) {
      size_t k = row[info.apart_at - 1];
      fprintf(stderr,
              "granum dem: warning: %s: step %ld: %zu contacts with a "
              "tangential force are apart in the printed numbers, within "
              "their rounding (%d significant digits: %.3g; the largest gap "
              "%.3g, contact %zu, ids %ld %ld): taken as no contact, no "
              "spring\n",
              file, in->step, info.apart, digits, tol, info.max_gap, k + 1,
              in->id[in->i[k]], in->id[in->j[k]]);
    }
    if (info.capped > 0)
      coulomb_warning(o, in, file);
  }
  free(ij);
  free(row);
  free(ft);
  /* the input's fault (exit 1), or out of memory */
  return rc == GN_OK || rc == GN_ENOMEM ? rc : GN_EFORMAT;
}

/* --probe: the stiffness probe of the final state, a one-row table
 * (granum-dem(1), "Stiffness probe"). */
static int
probe(cli_ctx *c, const dem_opts *o, const gn_dem *d)
{
  static const char *const names[]
      = { "nu",      "p",       "C11",     "C22",     "C33",
          "C12",     "C13",     "C23",     "C44",     "C55",
          "C66",     "err_C11", "err_C22", "err_C33", "err_C12",
          "err_C13", "err_C23", "err_C44", "err_C55", "err_C66" };
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_dem_stiffness s;
  int rc = gn_dem_probe_stiffness(d, &o->po, &s, &e);
  if (rc != GN_OK) {
    cli_error(c, "stiffness probe: %s", e.msg);
    return cli_exit_status(rc);
  }
  cli_output out = o->out;
  out.output = o->probe;
  gn_table_writer *w = cli_table_open(c, &out);
  if (!w)
    return CLI_EXIT_INPUT;
  gn_dem_obs ob;
  gn_dem_observe(d, &ob);
  gn_table_comment(w,
                   "stiffness probe at step %ld: true strains +-%.17g along "
                   "x, y, z over %ld steps, each relaxed %ld steps; C_ab = "
                   "d sigma_aa/d eps_bb (compression positive), err the +- "
                   "asymmetry; C44 C55 C66 = -d sigma_ab/d gamma_ab of simple "
                   "shears +-delta (the symmetric part of sigma)",
                   ob.step, o->po.delta, o->po.ramp_steps, o->po.relax_steps);
  gn_table_columns(w, sizeof names / sizeof names[0], names);
  gn_table_cell_double(w, ob.nu);
  gn_table_cell_double(w, (s.sigma0[0] + s.sigma0[4] + s.sigma0[8]) / 3);
  for (int k = 0; k < 9; k++)
    gn_table_cell_double(w, s.C[k]);
  for (int k = 0; k < 9; k++)
    gn_table_cell_double(w, s.err[k]);
  int st = gn_table_endrow(w) == GN_OK ? CLI_EXIT_OK : CLI_EXIT_INPUT;
  return cli_table_close(c, &w, st);
}

int
main_dem(int argc, char **argv)
{
  cli_ctx c;
  cli_init(&c, "dem", argc, argv);
  dem_opts o;
  memset(&o, 0, sizeof o);
  cli_output_init(&o.out);
  gn_dem_params_init(&o.p);
  o.p.gn = 1000;
  o.p.gb = 100;
  o.n = 1000;
  o.w = 1.5;
  o.rmean = 1;
  o.nu0 = 0.2;
  o.vrms = 0.05;
  o.restitution = NAN;
  o.seed = 1;
  o.threads = 1;
  gn_dem_protocol_opts_init(&o.pr);
  gn_dem_probe_opts_init(&o.po);
  gn_io_reader_opts_init(&o.in);
  o.springs = SPRINGS_AUTO;
  o.every = 1000;
  int rc = parse(&c, &o, argc, argv);
  if (rc >= 0)
    return rc;

  /* the particles first: the smallest pair fixes the restitution
   * viscosity and t_c */
  gn_errctx e;
  gn_errctx_clear(&e);
  size_t n = 0;
  double tc = NAN;
  gn_dem *d = NULL;
  rc = GN_OK;
  if (o.restart) {
    /* everything from the checkpoint; the particle and contact options
     * are not used */
    if ((rc = gn_dem_checkpoint_read(&d, o.restart, &e)) != GN_OK) {
      cli_input_error(&c, &e);
      return CLI_EXIT_INPUT;
    }
    n = gn_dem_n(d);
    const double *rr = gn_dem_r(d);
    double rmin = rr[0];
    for (size_t k = 1; k < n; k++)
      rmin = rr[k] < rmin ? rr[k] : rmin;
    const gn_dem_params *pq = gn_dem_get_params(d);
    gn_dem_contact_time(
        pq, 0.5 * pq->density * 4.0 / 3.0 * M_PI * rmin * rmin * rmin,
        0.5 * rmin, &tc);
  } else {
    gn_snapshot in;
    gn_snapshot_init(&in);
    double *radii = NULL;
    n = o.n;
    if (o.input) {
      o.in.path = o.input;
      if (read_input(&c, &o.in, &in) != GN_OK) {
        gn_snapshot_free(&in);
        return CLI_EXIT_INPUT;
      }
      n = in.n;
      radii = in.r;
    } else {
      radii = malloc(n * sizeof *radii);
      if (!radii) {
        cli_error(&c, "out of memory");
        return CLI_EXIT_INPUT;
      }
      if (gn_dem_radii_uniform(n, o.rmean, o.w, o.seed + 1, radii) != GN_OK) {
        cli_usage(&c, "bad size distribution (--rmean, --width)");
        free(radii);
        return cli_usage_exit(&c);
      }
    }
    double rmin = n ? radii[0] : NAN;
    for (size_t k = 1; k < n; k++)
      rmin = radii[k] < rmin ? radii[k] : rmin;
    if (!(rmin > 0) || !isfinite(rmin)) { /* only from --input */
      cli_error(&c, "%s: %s", o.input,
                n ? "a radius is not positive" : "no particles");
      gn_snapshot_free(&in);
      return CLI_EXIT_INPUT;
    }
    double mstar = 0.5 * o.p.density * 4.0 / 3.0 * M_PI * rmin * rmin * rmin;
    int rest_ok = isnan(o.restitution)
                  || gn_dem_viscosity_for_restitution(o.p.kn, mstar,
                                                      o.restitution, &o.p.gn)
                         == GN_OK;
    if (rest_ok && !isnan(o.restitution) && o.p.damping == GN_DEM_DAMPING_MASS)
      o.p.gn /= mstar; /* the rate gamma_n = g_n/m* of the smallest pair */
    if (!rest_ok) {
      cli_error(&c, "no viscosity for --restitution %g (k_n %g, m* %g)",
                o.restitution, o.p.kn, mstar);
      rc = GN_EINVAL;
    } else if (gn_dem_contact_time(&o.p, mstar, 0.5 * rmin, &tc) != GN_OK) {
      cli_error(&c, "the smallest pair is overdamped (gn >= 2 sqrt(m* kn)): "
                    "no contact duration");
      rc = GN_EINVAL;
    } else if (o.p.dt > 0.5 * tc) {
      cli_usage(&c,
                "--dt %g exceeds t_c/2 = %.6g of the smallest pair (velocity "
                "Verlet is unstable beyond 0.64 t_c)",
                o.p.dt, 0.5 * tc);
      if (o.input)
        gn_snapshot_free(&in);
      else
        free(radii);
      return cli_usage_exit(&c);
    } else if (o.input) {
      double L[3];
      for (int a = 0; a < 3; a++)
        L[a] = in.box.hi[a] - in.box.lo[a];
      double tilt[3] = { in.box.xy, in.box.xz, in.box.yz };
      if (o.total_v && !(in.has & GN_SNAPSHOT_HAS_V)) {
        cli_error(&c, "%s: step %ld: --total-velocities: no velocities",
                  o.input, in.step);
        gn_snapshot_free(&in);
        return CLI_EXIT_INPUT;
      }
      if (o.total_v)
        peculiar_velocities(&in, o.hrate);
      rc = gn_dem_create_tilted(
          &d, &o.p, n, L, tilt, in.x, in.r,
          (in.has & GN_SNAPSHOT_HAS_V) ? in.v : NULL,
          (in.has & GN_SNAPSHOT_HAS_OMEGA) ? in.omega : NULL, &e);
      if (rc != GN_OK)
        cli_error(&c, "%s: %s", o.input, e.msg);
      else
        rc = input_springs(&c, &o, &in, d);
      if (rc != GN_OK)
        gn_dem_free(&d);
    } else {
      gn_dem_gas g = { n, o.rmean, o.w, radii, o.nu0, o.vrms, o.seed };
      if ((rc = gn_dem_create_gas(&d, &o.p, &g, &e)) != GN_OK)
        cli_error(&c, "%s", e.msg);
    }
    if (o.input)
      gn_snapshot_free(&in);
    else
      free(radii);
    if (rc != GN_OK)
      return cli_exit_status(rc);
  }

  if ((rc = gn_dem_set_threads(d, o.threads, &e)) != GN_OK) {
    cli_error(&c, "%s", e.msg);
    gn_dem_free(&d);
    return cli_exit_status(rc);
  }
  gn_dem_obs ob;
  gn_dem_observe(d, &ob);
  /* the stages (gn_dem_protocol_build: lib/dem/protocol.c), before any
   * output: a parameter out of its domain writes nothing */
  gn_dem_protocol_stage st[GN_DEM_PROTOCOL_MAX_STAGES];
  int nst = 0;
  if ((rc = gn_dem_protocol_build(&o.pr, ob.L, ob.nu, tc, ob.dt, st, &nst, &e))
      != GN_OK) {
    cli_usage(&c, "%s", e.msg);
    gn_dem_free(&d);
    return cli_usage_exit(&c);
  }
  if (o.input && o.pr.protocol == GN_DEM_PROTOCOL_SHEAR
      && (ob.tilt[0] != 0 || ob.tilt[1] != 0 || ob.tilt[2] != 0)) {
    /* the shear adds to the tilt read: within LAMMPS's limits at the
     * legs' ends (0 -> A, and -A with --symmetric), checked before any
     * output */
    double a = o.pr.strain * ob.L[1], h = 0.5 * ob.L[0], xy = ob.tilt[0];
    double lo = o.pr.symmetric ? xy - a : xy, hi = xy + a;
    if (!(hi <= h) || !(lo >= -h)) {
      cli_usage(&c,
                "--protocol shear --strain %g: the box of -i %s is tilted "
                "already (xy %.6g, L_x %.6g, L_y %.6g) and the shear adds "
                "to it: xy would reach %.6g, beyond LAMMPS's limit |xy| <= "
                "L_x/2 = %.6g (granum does not flip the box): a --strain of "
                "at most %.6g",
                o.pr.strain, o.input, xy, ob.L[0], ob.L[1], hi > h ? hi : lo, h,
                (h - (o.pr.symmetric ? fabs(xy) : xy)) / ob.L[1]);
      gn_dem_free(&d);
      return cli_usage_exit(&c);
    }
  }
  run_ctx r;
  memset(&r, 0, sizeof r);
  r.c = &c;
  r.last_step = -1;
  r.progress = o.progress || isatty(STDERR_FILENO);
  gn_snapshot_init(&r.snap);
  r.log = cli_table_open(&c, &o.out);
  if (!r.log) {
    gn_dem_free(&d);
    return CLI_EXIT_INPUT;
  }
  const gn_dem_params *pp = gn_dem_get_params(d);
  gn_table_comment(r.log,
                   "model %s: kn %.17g gn %.17g kt %.17g gt %.17g mu %.17g "
                   "gb %.17g gbr %.17g density %.17g%s",
                   gn_dem_model_name(pp->model), pp->kn, pp->gn, pp->kt, pp->gt,
                   pp->mu, pp->gb, pp->gbr, pp->density,
                   pp->lammps ? " (LAMMPS conventions)" : "");
  gn_table_comment(r.log,
                   "particles %zu, %s; t_c %.17g (smallest pair), dt %.17g", n,
                   o.restart ? o.restart
                   : o.input ? o.input
                             : "random gas",
                   tc, ob.dt);
  if (!o.input && !o.restart)
    gn_table_comment(r.log,
                     "gas: w %.17g, <r> %.17g, nu0 %.17g, vrms %.17g, "
                     "seed %lu",
                     o.w, o.rmean, o.nu0, o.vrms, o.seed);
  {
    /* "stages: 0 gas, 1 compress, ..." from the library's names */
    char l[256];
    size_t m = 0;
    for (int k = 0; gn_dem_phase_name((gn_dem_phase)k) && m < sizeof l; k++)
      m += (size_t)snprintf(l + m, sizeof l - m, "%s%d %s", k ? ", " : "", k,
                            gn_dem_phase_name((gn_dem_phase)k));
    gn_table_comment(r.log, "stages: %s; stress compression positive", l);
  }
  gn_table_comment(r.log, "units: those of the options (kumar-2014 Table 1: "
                          "mm, microseconds, micrograms)");
  gn_table_columns(r.log, NLOG, log_names);
  if (o.dump && gn_io_writer_open(&r.dump, o.dump_fmt, o.dump, &e) != GN_OK) {
    cli_input_error(&c, &e);
    gn_table_writer_close(&r.log, 0, NULL);
    gn_dem_free(&d);
    return CLI_EXIT_INPUT;
  }

  int status = CLI_EXIT_OK;
  r.stage = GN_DEM_PHASE_GAS;
  r.n_stage = nst;
  r.k_stage = 1;
  r.time0 = r.t_all = ob.time;
  for (int k = 0; k < nst; k++)
    r.t_all += gn_dem_protocol_stage_duration(&st[k]);
  {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    r.start = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
  }
  on_output(d, &r); /* the initial state */
  for (int k = 0; k < nst && status == CLI_EXIT_OK && !r.failed; k++) {
    r.stage = st[k].phase;
    r.k_stage = k + 1;
    gn_dem_observe(d, &ob);
    r.Lz0 = ob.L[2];
    r.t0 = ob.time;
    r.ctl = st[k].controlled ? &st[k].control : NULL;
    gn_dem_protocol_begin(d, &st[k]); /* triaxial: the pressure now held */
    if (r.stage == GN_DEM_PHASE_TRIAXIAL)
      gn_table_comment(r.log, "triaxial: sigma_xx = sigma_yy = %.17g held",
                       st[k].control.target[0]);
    rc = gn_dem_protocol_run_stage(d, &st[k], o.every, on_output, &r, &e);
    if (rc != GN_OK && !r.failed) {
      if (r.progress && r.last_report > 0)
        fputc('\n', stderr);
      cli_error(&c, "%s stage: %s", gn_dem_phase_name(r.stage), e.msg);
      status = cli_exit_status(rc);
    }
  }
  if (r.failed && status == CLI_EXIT_OK)
    status = r.failed == 2 ? CLI_EXIT_NUMERIC : CLI_EXIT_INPUT;
  if (r.progress && r.last_report > 0 && status == CLI_EXIT_OK)
    fprintf(stderr, "\rgranum dem: %d stages, done, %ld steps%*s\n", nst,
            r.last_step, r.width > 40 ? r.width - 40 : 0, "");
  if (status == CLI_EXIT_OK && o.probe)
    status = probe(&c, &o, d);
  if (status == CLI_EXIT_OK && o.checkpoint
      && gn_dem_checkpoint_write(d, o.checkpoint, &e) != GN_OK) {
    cli_input_error(&c, &e);
    status = CLI_EXIT_INPUT;
  }
  /* a numerical failure keeps what was written before it: every snapshot
   * and row so far is complete */
  int keep = status == CLI_EXIT_OK || status == CLI_EXIT_NUMERIC;
  if (r.dump) {
    gn_errctx e2;
    gn_errctx_clear(&e2);
    if (gn_io_writer_close(&r.dump, keep, &e2) != GN_OK && keep) {
      cli_input_error(&c, &e2);
      status = CLI_EXIT_INPUT;
    }
  }
  gn_snapshot_free(&r.snap);
  gn_dem_free(&d);
  if (status == CLI_EXIT_NUMERIC) {
    gn_errctx e3;
    gn_errctx_clear(&e3);
    if (gn_table_writer_close(&r.log, 1, &e3) != GN_OK)
      cli_input_error(&c, &e3);
    return status;
  }
  return cli_table_close(&c, &r.log, status);
}
