/* granum-state.c -- `granum state`: the micro-macro state of every snapshot
 * of a DEM dump, one row per snapshot (granum-state(1)).  Options, the
 * column table and the printing; the physics is in lib/state/state.c and the
 * tensor decomposition in lib/tensor.c. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include <granum/gn_state.h>
#include <granum/gn_io.h>
#include <granum/gn_tensor.h>

/* What a column needs besides its gn_state bits. */
enum {
  NEED_SDEC = 1u << 8,  /* decomposition of the stress */
  NEED_FDEC = 1u << 9,  /* decomposition of the fabric (Eq. 16) */
  NEED_K = 1u << 10,    /* --k */
  NEED_MU = 1u << 11,   /* --mu (sliding classes) */
  NEED_FVDEC = 1u << 12 /* decomposition of the fabric of Eq. 15 */
};

/* Flag bits of the flags column beyond gn_state's (GN_STATE_* 1..32). */
enum {
  FLAG_SDEGEN = 64, /* two stress eigenvalues equal: their angles nan */
  FLAG_FDEGEN = 128 /* two fabric eigenvalues equal: their angles nan */
};

/* The columns, in output order: name, what it needs, unit (man page). */
#define COLUMNS(X)                                                             \
  X(step, 0)                                                                   \
  X(time, 0)                                                                   \
  X(N, 0)                                                                      \
  X(contacts, GN_STATE_WANT_COORD)                                             \
  X(walls, GN_STATE_WANT_COORD)                                                \
  X(open, GN_STATE_WANT_COORD)                                                 \
  X(V, 0)                                                                      \
  X(rmean, GN_STATE_WANT_NU)                                                   \
  X(nu, GN_STATE_WANT_NU)                                                      \
  X(M, GN_STATE_WANT_COORD)                                                    \
  X(C, GN_STATE_WANT_COORD)                                                    \
  X(N4, GN_STATE_WANT_RATTLERS)                                                \
  X(M4, GN_STATE_WANT_RATTLERS)                                                \
  X(Cstar, GN_STATE_WANT_RATTLERS)                                             \
  X(phi_r, GN_STATE_WANT_RATTLERS)                                             \
  X(nustar, GN_STATE_WANT_RATTLERS)                                            \
  X(sxx, GN_STATE_WANT_STRESS)                                                 \
  X(syy, GN_STATE_WANT_STRESS)                                                 \
  X(szz, GN_STATE_WANT_STRESS)                                                 \
  X(sxy, GN_STATE_WANT_STRESS)                                                 \
  X(sxz, GN_STATE_WANT_STRESS)                                                 \
  X(syz, GN_STATE_WANT_STRESS)                                                 \
  X(sskew, GN_STATE_WANT_STRESS)                                               \
  X(axy, GN_STATE_WANT_STRESS)                                                 \
  X(axz, GN_STATE_WANT_STRESS)                                                 \
  X(ayz, GN_STATE_WANT_STRESS)                                                 \
  X(p, GN_STATE_WANT_STRESS)                                                   \
  X(pkin, GN_STATE_WANT_STRESS)                                                \
  X(pnd, GN_STATE_WANT_STRESS | GN_STATE_WANT_NU | NEED_K)                     \
  X(sigdev, GN_STATE_WANT_STRESS | NEED_SDEC)                                  \
  X(sdev, GN_STATE_WANT_STRESS | NEED_SDEC)                                    \
  X(sqdev, GN_STATE_WANT_STRESS | NEED_SDEC)                                   \
  X(sdevstar, GN_STATE_WANT_STRESS | NEED_SDEC)                                \
  X(s1, GN_STATE_WANT_STRESS | NEED_SDEC)                                      \
  X(s2, GN_STATE_WANT_STRESS | NEED_SDEC)                                      \
  X(s3, GN_STATE_WANT_STRESS | NEED_SDEC)                                      \
  X(sd1, GN_STATE_WANT_STRESS | NEED_SDEC)                                     \
  X(sd2, GN_STATE_WANT_STRESS | NEED_SDEC)                                     \
  X(sd3, GN_STATE_WANT_STRESS | NEED_SDEC)                                     \
  X(sshape, GN_STATE_WANT_STRESS | NEED_SDEC)                                  \
  X(stheta1, GN_STATE_WANT_STRESS | NEED_SDEC)                                 \
  X(stheta2, GN_STATE_WANT_STRESS | NEED_SDEC)                                 \
  X(stheta3, GN_STATE_WANT_STRESS | NEED_SDEC)                                 \
  X(Fxx, GN_STATE_WANT_FABRIC)                                                 \
  X(Fyy, GN_STATE_WANT_FABRIC)                                                 \
  X(Fzz, GN_STATE_WANT_FABRIC)                                                 \
  X(Fxy, GN_STATE_WANT_FABRIC)                                                 \
  X(Fxz, GN_STATE_WANT_FABRIC)                                                 \
  X(Fyz, GN_STATE_WANT_FABRIC)                                                 \
  X(Fdev, GN_STATE_WANT_FABRIC | NEED_FDEC)                                    \
  X(Fqdev, GN_STATE_WANT_FABRIC | NEED_FDEC)                                   \
  X(Fdevstar, GN_STATE_WANT_FABRIC | NEED_FDEC)                                \
  X(F1, GN_STATE_WANT_FABRIC | NEED_FDEC)                                      \
  X(F2, GN_STATE_WANT_FABRIC | NEED_FDEC)                                      \
  X(F3, GN_STATE_WANT_FABRIC | NEED_FDEC)                                      \
  X(Fd1, GN_STATE_WANT_FABRIC | NEED_FDEC)                                     \
  X(Fd2, GN_STATE_WANT_FABRIC | NEED_FDEC)                                     \
  X(Fd3, GN_STATE_WANT_FABRIC | NEED_FDEC)                                     \
  X(Fshape, GN_STATE_WANT_FABRIC | NEED_FDEC)                                  \
  X(Ftheta1, GN_STATE_WANT_FABRIC | NEED_FDEC)                                 \
  X(Ftheta2, GN_STATE_WANT_FABRIC | NEED_FDEC)                                 \
  X(Ftheta3, GN_STATE_WANT_FABRIC | NEED_FDEC)                                 \
  X(Fvxx, GN_STATE_WANT_FABRIC_V)                                              \
  X(Fvyy, GN_STATE_WANT_FABRIC_V)                                              \
  X(Fvzz, GN_STATE_WANT_FABRIC_V)                                              \
  X(Fvxy, GN_STATE_WANT_FABRIC_V)                                              \
  X(Fvxz, GN_STATE_WANT_FABRIC_V)                                              \
  X(Fvyz, GN_STATE_WANT_FABRIC_V)                                              \
  X(Fv, GN_STATE_WANT_FABRIC_V)                                                \
  X(g3, GN_STATE_WANT_FABRIC_V)                                                \
  X(Fvdev, GN_STATE_WANT_FABRIC_V | NEED_FVDEC)                                \
  X(Fvqdev, GN_STATE_WANT_FABRIC_V | NEED_FVDEC)                               \
  X(Fvdevstar, GN_STATE_WANT_FABRIC_V | NEED_FVDEC)                            \
  X(fnmean, GN_STATE_WANT_CLASSES)                                             \
  X(strong, GN_STATE_WANT_CLASSES)                                             \
  X(weak, GN_STATE_WANT_CLASSES)                                               \
  X(sliding, GN_STATE_WANT_CLASSES | NEED_MU)                                  \
  X(sticking, GN_STATE_WANT_CLASSES | NEED_MU)                                 \
  X(wsl, GN_STATE_WANT_CLASSES | NEED_MU)                                      \
  X(wst, GN_STATE_WANT_CLASSES | NEED_MU)                                      \
  X(ssl, GN_STATE_WANT_CLASSES | NEED_MU)                                      \
  X(sst, GN_STATE_WANT_CLASSES | NEED_MU)                                      \
  X(sxx_s, GN_STATE_WANT_SUBNET)                                               \
  X(syy_s, GN_STATE_WANT_SUBNET)                                               \
  X(szz_s, GN_STATE_WANT_SUBNET)                                               \
  X(sxy_s, GN_STATE_WANT_SUBNET)                                               \
  X(sxz_s, GN_STATE_WANT_SUBNET)                                               \
  X(syz_s, GN_STATE_WANT_SUBNET)                                               \
  X(p_s, GN_STATE_WANT_SUBNET)                                                 \
  X(sxx_w, GN_STATE_WANT_SUBNET)                                               \
  X(syy_w, GN_STATE_WANT_SUBNET)                                               \
  X(szz_w, GN_STATE_WANT_SUBNET)                                               \
  X(sxy_w, GN_STATE_WANT_SUBNET)                                               \
  X(sxz_w, GN_STATE_WANT_SUBNET)                                               \
  X(syz_w, GN_STATE_WANT_SUBNET)                                               \
  X(p_w, GN_STATE_WANT_SUBNET)                                                 \
  X(Fxx_s, GN_STATE_WANT_SUBNET)                                               \
  X(Fyy_s, GN_STATE_WANT_SUBNET)                                               \
  X(Fzz_s, GN_STATE_WANT_SUBNET)                                               \
  X(Fxy_s, GN_STATE_WANT_SUBNET)                                               \
  X(Fxz_s, GN_STATE_WANT_SUBNET)                                               \
  X(Fyz_s, GN_STATE_WANT_SUBNET)                                               \
  X(Fdev_s, GN_STATE_WANT_SUBNET)                                              \
  X(Fxx_w, GN_STATE_WANT_SUBNET)                                               \
  X(Fyy_w, GN_STATE_WANT_SUBNET)                                               \
  X(Fzz_w, GN_STATE_WANT_SUBNET)                                               \
  X(Fxy_w, GN_STATE_WANT_SUBNET)                                               \
  X(Fxz_w, GN_STATE_WANT_SUBNET)                                               \
  X(Fyz_w, GN_STATE_WANT_SUBNET)                                               \
  X(Fdev_w, GN_STATE_WANT_SUBNET)                                              \
  X(flags, 0)

enum {
#define X(name, need) COL_##name,
  COLUMNS(X)
#undef X
      NCOLS
};
static const char *const col_name[NCOLS] = {
#define X(name, need) #name,
  COLUMNS(X)
#undef X
};
static const unsigned col_need[NCOLS] = {
#define X(name, need) need,
  COLUMNS(X)
#undef X
};

typedef struct {
  cli_output out;
  cli_loop loop; /* the dump options and FILE operands */
  gn_state_opts st;
  gn_tensor_opts tensor;
  double k;         /* normal stiffness for pnd; NaN = not given */
  const char *only; /* --only NAMES */
  int list;         /* --list-columns */
  int cols[NCOLS];  /* the columns to print */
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
      "Input:\n" CLI_INPUT_HELP "\n"
      "Analysis:\n"
      "      --only NAMES       print only these columns (comma list); only\n"
      "                         what they need is computed [all]\n"
      "      --list-columns     print the column names, one a line, and exit\n"
      "      --progress         a progress line on stderr [when a terminal]\n"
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
      "      --axis A           reference axis of angles and signs: x, y, z "
      "or\n"
      "                         a,b,c [z]\n"
      "      --mode M           sign convention of sqdev, Fqdev: uniaxial,\n"
      "                         deviatoric or general [uniaxial]\n"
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
  OPT_AXIS,
  OPT_MODE
};

static int
find_col(const char *name)
{
  for (int k = 0; k < NCOLS; k++)
    if (strcmp(name, col_name[k]) == 0)
      return k;
  return -1;
}

/* Returns -1 to continue, or an exit status. */
static int
parse(cli_ctx *c, state_opts *o, int argc, char **argv)
{
  static const struct option longopts[]
      = { CLI_OUTPUT_LONGOPTS,
          CLI_INPUT_LONGOPTS,
          { "only", required_argument, NULL, OPT_ONLY },
          { "list-columns", no_argument, NULL, OPT_LIST },
          { "progress", no_argument, NULL, OPT_PROGRESS },
          { "cmin", required_argument, NULL, OPT_CMIN },
          { "single-pass", no_argument, NULL, OPT_SINGLE },
          { "mu", required_argument, NULL, OPT_MU },
          { "slide-tol", required_argument, NULL, OPT_SLIDE_TOL },
          { "strong-tol", required_argument, NULL, OPT_STRONG_TOL },
          { "k", required_argument, NULL, OPT_K },
          { "tension-positive", no_argument, NULL, OPT_TENSION },
          { "axis", required_argument, NULL, OPT_AXIS },
          { "mode", required_argument, NULL, OPT_MODE },
          { NULL, 0, NULL, 0 } };
  int opt;
  long l;
  double x;
  while ((opt = getopt_long(argc, argv, "ho:VF:", longopts, NULL)) != -1) {
    if (cli_output_option(c, &o->out, opt, optarg)
        || cli_input_option(c, &o->loop.in, opt, optarg))
      continue;
    switch (opt) {
    case 'h':
      usage(stdout);
      return CLI_EXIT_OK;
    case 'V':
      return cli_version(c);
    case OPT_ONLY:
      o->only = optarg;
      break;
    case OPT_LIST:
      o->list = 1;
      break;
    case OPT_PROGRESS:
      o->loop.progress = 1;
      break;
    case OPT_CMIN:
      if (cli_parse_long(optarg, &l) || l < 1 || l > 1000000)
        cli_usage(c, "--cmin: '%s' is not a whole number in [1, 1000000]",
                  optarg);
      else
        o->st.cmin = (int)l;
      break;
    case OPT_SINGLE:
      o->st.single_pass = 1;
      break;
    case OPT_MU:
      if (cli_parse_double(optarg, &x) || !(x >= 0) || !isfinite(x))
        cli_usage(c, "--mu: '%s' is not a number >= 0", optarg);
      else
        o->st.mu = x;
      break;
    case OPT_SLIDE_TOL:
      if (cli_parse_double(optarg, &x) || !(x >= 0 && x < 1))
        cli_usage(c, "--slide-tol: '%s' is not a number in [0, 1)", optarg);
      else
        o->st.slide_tol = x;
      break;
    case OPT_STRONG_TOL:
      if (cli_parse_double(optarg, &x) || !(x >= 0 && x < 1))
        cli_usage(c, "--strong-tol: '%s' is not a number in [0, 1)", optarg);
      else
        o->st.strong_tol = x;
      break;
    case OPT_K:
      if (cli_parse_double(optarg, &x) || !(x > 0) || !isfinite(x))
        cli_usage(c, "--k: '%s' is not a positive number", optarg);
      else
        o->k = x;
      break;
    case OPT_TENSION:
      o->st.tension_positive = 1;
      break;
    case OPT_AXIS:
      if (cli_parse_axis(optarg, o->tensor.axis))
        cli_usage(c, "--axis: '%s' is not x, y, z or a non-zero a,b,c", optarg);
      break;
    case OPT_MODE:
      if (gn_tensor_mode_parse(optarg, &o->tensor.mode) != GN_OK)
        cli_usage(c, "--mode: '%s' is not uniaxial, deviatoric or general",
                  optarg);
      break;
    default:
      c->nerrors++;
      break;
    }
  }
  o->ncols = 0;
  if (o->only) {
    char **names;
    size_t n;
    if (cli_parse_names(o->only, &names, &n)) {
      cli_usage(c, "--only: '%s' is not a comma list of column names", o->only);
    } else {
      for (size_t k = 0; k < n; k++) {
        int col = find_col(names[k]);
        if (col < 0)
          cli_usage(c, "--only: no column '%s' (--list-columns lists them)",
                    names[k]);
        else
          o->cols[o->ncols++] = col;
        if (o->ncols == NCOLS)
          break;
      }
      cli_free_names(names, n);
    }
  } else {
    for (int k = 0; k < NCOLS; k++)
      o->cols[o->ncols++] = k;
  }
  cli_loop_files(c, &o->loop, argc - optind, argv + optind);
  if (c->nerrors)
    return cli_usage_exit(c);
  return -1;
}

/* Everything one row needs. */
typedef struct {
  const gn_snapshot *s;
  gn_state st;
  gn_tensor_decomp sd, fd, fvd;
  int sd_ok, fd_ok, fvd_ok;
  double sfdev_s, sfdev_w; /* Fdev of the sub-networks */
} row_ctx;

static double
frac(double a, double b)
{
  return b > 0 ? a / b : NAN;
}

static double
fdev_of(const double t9[9])
{
  double t6[6];
  gn_tensor_sym_from9(t9, t6);
  gn_tensor_inv inv;
  if (gn_tensor_invariants(t6, &inv) != GN_OK)
    return NAN;
  return sqrt(3.0 * inv.j2);
}

/* The angle of eigenvector k to the axis, with gn_tensor.h's rule for
 * the two vectors of equal eigenvalues (90 when the distinct vector lies
 * along the axis, else nan); nan when the decomposition failed. */
static double
angle(const gn_tensor_decomp *d, int ok, int k)
{
  return ok ? d->theta[k] : NAN;
}

static unsigned
degen(const gn_tensor_decomp *d, int ok, unsigned bit)
{
  return ok && (d->flags & (GN_TENSOR_FLAG_DEGEN12 | GN_TENSOR_FLAG_DEGEN23))
             ? bit
             : 0;
}

static double
value(const row_ctx *r, const state_opts *o, int col)
{
  const gn_state *st = &r->st;
  const double *S = st->sigma, *F = st->fabric, *Fv = st->fabric_v;
  const gn_tensor_decomp *sd = &r->sd, *fd = &r->fd;
  double nan = NAN;
  double ncl = st->n_strong + st->n_weak;
  double p = (S[0] + S[4] + S[8]) / 3.0;
  switch (col) {
  case COL_step:
    return (double)r->s->step;
  case COL_time:
    return (r->s->has & GN_SNAPSHOT_HAS_TIME) ? r->s->time : nan;
  case COL_N:
    return (double)st->n;
  case COL_contacts:
    return (double)st->contacts;
  case COL_walls:
    return (double)st->walls;
  case COL_open:
    return (double)st->open;
  case COL_V:
    return st->volume;
  case COL_rmean:
    return st->rmean;
  case COL_nu:
    return st->nu;
  case COL_M:
    return st->M;
  case COL_C:
    return st->C;
  case COL_N4:
    return st->N4;
  case COL_M4:
    return st->M4;
  case COL_Cstar:
    return st->Cstar;
  case COL_phi_r:
    return st->phi_r;
  case COL_nustar:
    return st->nustar;
  case COL_sxx:
    return S[0];
  case COL_syy:
    return S[4];
  case COL_szz:
    return S[8];
  case COL_sxy:
    return 0.5 * (S[1] + S[3]);
  case COL_sxz:
    return 0.5 * (S[2] + S[6]);
  case COL_syz:
    return 0.5 * (S[5] + S[7]);
  case COL_sskew: {
    double w[3];
    gn_tensor_skew_from9(S, w);
    return sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  }
  case COL_axy:
    return 0.5 * (S[1] - S[3]);
  case COL_axz:
    return 0.5 * (S[2] - S[6]);
  case COL_ayz:
    return 0.5 * (S[5] - S[7]);
  case COL_p:
    return p;
  case COL_pkin:
    if (st->flags & GN_STATE_FLAG_NO_KINETIC)
      return nan;
    return (st->sigma_kin[0] + st->sigma_kin[4] + st->sigma_kin[8]) / 3.0;
  case COL_pnd:
    return isnan(o->k) ? nan : 2.0 * st->rmean * p / o->k;
  case COL_sigdev:
    return r->sd_ok ? sd->sdev : nan;
  case COL_sdev:
    return r->sd_ok ? sd->sdev / p : nan;
  case COL_sqdev:
    return r->sd_ok ? sd->qdev : nan;
  case COL_sdevstar:
    return r->sd_ok ? sd->devstar : nan;
  case COL_s1:
    return r->sd_ok ? sd->e[0] : nan;
  case COL_s2:
    return r->sd_ok ? sd->e[1] : nan;
  case COL_s3:
    return r->sd_ok ? sd->e[2] : nan;
  case COL_sd1:
    return r->sd_ok ? sd->d[0] : nan;
  case COL_sd2:
    return r->sd_ok ? sd->d[1] : nan;
  case COL_sd3:
    return r->sd_ok ? sd->d[2] : nan;
  case COL_sshape:
    return r->sd_ok ? sd->shape : nan;
  case COL_stheta1:
    return angle(sd, r->sd_ok, 0);
  case COL_stheta2:
    return angle(sd, r->sd_ok, 1);
  case COL_stheta3:
    return angle(sd, r->sd_ok, 2);
  case COL_Fxx:
    return F[0];
  case COL_Fyy:
    return F[4];
  case COL_Fzz:
    return F[8];
  case COL_Fxy:
    return F[1];
  case COL_Fxz:
    return F[2];
  case COL_Fyz:
    return F[5];
  case COL_Fdev:
    return r->fd_ok ? fd->sdev : nan;
  case COL_Fqdev:
    return r->fd_ok ? fd->qdev : nan;
  case COL_Fdevstar:
    return r->fd_ok ? fd->devstar : nan;
  case COL_F1:
    return r->fd_ok ? fd->e[0] : nan;
  case COL_F2:
    return r->fd_ok ? fd->e[1] : nan;
  case COL_F3:
    return r->fd_ok ? fd->e[2] : nan;
  case COL_Fd1:
    return r->fd_ok ? fd->d[0] : nan;
  case COL_Fd2:
    return r->fd_ok ? fd->d[1] : nan;
  case COL_Fd3:
    return r->fd_ok ? fd->d[2] : nan;
  case COL_Fshape:
    return r->fd_ok ? fd->shape : nan;
  case COL_Ftheta1:
    return angle(fd, r->fd_ok, 0);
  case COL_Ftheta2:
    return angle(fd, r->fd_ok, 1);
  case COL_Ftheta3:
    return angle(fd, r->fd_ok, 2);
  case COL_Fvxx:
    return Fv[0];
  case COL_Fvyy:
    return Fv[4];
  case COL_Fvzz:
    return Fv[8];
  case COL_Fvxy:
    return Fv[1];
  case COL_Fvxz:
    return Fv[2];
  case COL_Fvyz:
    return Fv[5];
  case COL_Fv:
    return st->Fv;
  case COL_g3:
    return st->g3;
  case COL_Fvdev:
    return r->fvd_ok ? r->fvd.sdev : nan;
  case COL_Fvqdev:
    return r->fvd_ok ? r->fvd.qdev : nan;
  case COL_Fvdevstar:
    return r->fvd_ok ? r->fvd.devstar : nan;
  case COL_fnmean:
    return st->fn_mean;
  case COL_strong:
    return frac(st->n_strong, ncl);
  case COL_weak:
    return frac(st->n_weak, ncl);
  case COL_sliding:
    return frac(st->n_sliding, ncl);
  case COL_sticking:
    return frac(st->n_sticking, ncl);
  case COL_wsl:
    return frac(st->n_wsl, ncl);
  case COL_wst:
    return frac(st->n_wst, ncl);
  case COL_ssl:
    return frac(st->n_ssl, ncl);
  case COL_sst:
    return frac(st->n_sst, ncl);
  case COL_sxx_s:
    return st->sigma_strong[0];
  case COL_syy_s:
    return st->sigma_strong[4];
  case COL_szz_s:
    return st->sigma_strong[8];
  case COL_sxy_s:
    return 0.5 * (st->sigma_strong[1] + st->sigma_strong[3]);
  case COL_sxz_s:
    return 0.5 * (st->sigma_strong[2] + st->sigma_strong[6]);
  case COL_syz_s:
    return 0.5 * (st->sigma_strong[5] + st->sigma_strong[7]);
  case COL_p_s:
    return (st->sigma_strong[0] + st->sigma_strong[4] + st->sigma_strong[8])
           / 3.0;
  case COL_sxx_w:
    return st->sigma_weak[0];
  case COL_syy_w:
    return st->sigma_weak[4];
  case COL_szz_w:
    return st->sigma_weak[8];
  case COL_sxy_w:
    return 0.5 * (st->sigma_weak[1] + st->sigma_weak[3]);
  case COL_sxz_w:
    return 0.5 * (st->sigma_weak[2] + st->sigma_weak[6]);
  case COL_syz_w:
    return 0.5 * (st->sigma_weak[5] + st->sigma_weak[7]);
  case COL_p_w:
    return (st->sigma_weak[0] + st->sigma_weak[4] + st->sigma_weak[8]) / 3.0;
  case COL_Fxx_s:
    return st->fabric_strong[0];
  case COL_Fyy_s:
    return st->fabric_strong[4];
  case COL_Fzz_s:
    return st->fabric_strong[8];
  case COL_Fxy_s:
    return st->fabric_strong[1];
  case COL_Fxz_s:
    return st->fabric_strong[2];
  case COL_Fyz_s:
    return st->fabric_strong[5];
  case COL_Fdev_s:
    return r->sfdev_s;
  case COL_Fxx_w:
    return st->fabric_weak[0];
  case COL_Fyy_w:
    return st->fabric_weak[4];
  case COL_Fzz_w:
    return st->fabric_weak[8];
  case COL_Fxy_w:
    return st->fabric_weak[1];
  case COL_Fxz_w:
    return st->fabric_weak[2];
  case COL_Fyz_w:
    return st->fabric_weak[5];
  case COL_Fdev_w:
    return r->sfdev_w;
  default:
    return nan;
  }
}

/* What the rows of one run share. */
typedef struct {
  const state_opts *o;
  gn_table_writer *w;
  unsigned need; /* the union of the columns' needs */
  gn_state_work *work;
} row_job;

/* The row of one snapshot (a cli_loop_fn). */
static int
state_row(void *user, const gn_snapshot *s, const cli_loop_pos *pos,
          gn_errctx *e)
{
  (void)pos;
  const row_job *job = user;
  const state_opts *o = job->o;
  unsigned need = job->need;
  gn_table_writer *w = job->w;
  row_ctx r;
  memset(&r, 0, sizeof r);
  r.s = s;
  int rc = gn_state_compute(s, &o->st, job->work, &r.st, e);
  if (rc != GN_OK)
    return rc;
  if (need & NEED_SDEC) {
    double t6[6];
    gn_tensor_sym_from9(r.st.sigma, t6);
    r.sd_ok = gn_tensor_decompose(t6, &o->tensor, &r.sd) == GN_OK;
  }
  if (need & NEED_FDEC) {
    double t6[6];
    gn_tensor_sym_from9(r.st.fabric, t6);
    r.fd_ok = gn_tensor_decompose(t6, &o->tensor, &r.fd) == GN_OK;
  }
  if (need & NEED_FVDEC) {
    double t6[6];
    gn_tensor_sym_from9(r.st.fabric_v, t6);
    r.fvd_ok = gn_tensor_decompose(t6, &o->tensor, &r.fvd) == GN_OK;
  }
  if (need & GN_STATE_WANT_SUBNET) {
    r.sfdev_s = fdev_of(r.st.fabric_strong);
    r.sfdev_w = fdev_of(r.st.fabric_weak);
  }
  for (size_t k = 0; k < o->ncols; k++) {
    int col = o->cols[k];
    if (col == COL_step)
      gn_table_cell_long(w, s->step);
    else if (col == COL_flags)
      gn_table_cell_long(w,
                         (long)(r.st.flags | degen(&r.sd, r.sd_ok, FLAG_SDEGEN)
                                | degen(&r.fd, r.fd_ok, FLAG_FDEGEN)));
    else
      gn_table_cell_double(w, value(&r, o, col));
  }
  if (gn_table_endrow(w) != GN_OK)
    return gn_error_set(e, GN_EIO, o->out.output ? o->out.output : "<stdout>",
                        0, "write error");
  return GN_OK;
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
  gn_tensor_opts_init(&o.tensor);
  o.k = NAN;
  int rc = parse(&c, &o, argc, argv);
  if (rc >= 0)
    return rc;
  if (o.list) {
    for (size_t k = 0; k < o.ncols; k++)
      printf("%s\n", col_name[o.cols[k]]);
    return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_INPUT;
  }
  unsigned need = 0;
  for (size_t k = 0; k < o.ncols; k++)
    need |= col_need[o.cols[k]];
  o.st.want = need & GN_STATE_WANT_ALL;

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
  if (need & GN_STATE_WANT_CLASSES)
    gn_table_comment(w, "strong contacts: f_n > <f_n> + %g |<f_n>|",
                     o.st.strong_tol);
  if (!isnan(o.k))
    gn_table_comment(w, "k: %.17g", o.k);
  gn_table_comment(w, "axis: %.17g,%.17g,%.17g; sign mode: %s",
                   o.tensor.axis[0], o.tensor.axis[1], o.tensor.axis[2],
                   gn_tensor_mode_name(o.tensor.mode));
  gn_table_comment(w, "units: lengths, forces and times of the dump; "
                      "stress force/length^2; angles degrees");
  const char *names[NCOLS];
  for (size_t k = 0; k < o.ncols; k++)
    names[k] = col_name[o.cols[k]];
  gn_table_columns(w, o.ncols, names);

  gn_state_work work;
  memset(&work, 0, sizeof work);
  row_job job = { &o, w, need, &work };
  o.loop.table = w;
  int status = cli_loop_run(&c, &o.loop, state_row, &job);
  gn_state_work_free(&work);
  return cli_table_close(&c, &w, status);
}
