/* columns.c -- the named quantities of a computed state, the columns of
 * granum-state(1) (see gn_state.h, "Columns"). */
#include <config.h>

#include <math.h>
#include <stddef.h>
#include <string.h>

#include <granum/gn_state.h>
#include <granum/gn_tensor.h>

#define NU GN_STATE_WANT_NU
#define COORD GN_STATE_WANT_COORD
#define RATT GN_STATE_WANT_RATTLERS
#define STRESS GN_STATE_WANT_STRESS
#define SDEC GN_STATE_WANT_SIGMA_DEC
#define FAB GN_STATE_WANT_FABRIC
#define FDEC GN_STATE_WANT_FABRIC_DEC
#define FABV GN_STATE_WANT_FABRIC_V
#define FVDEC GN_STATE_WANT_FABRIC_V_DEC
#define CLS GN_STATE_WANT_CLASSES
#define SUB GN_STATE_WANT_SUBNET
#define STRAIN GN_STATE_WANT_STRAIN

/* name, the bits it needs, unit, meaning (granum-state(1), OUTPUT, says
 * more); in output order. */
#define COLUMNS(X)                                                             \
  X(step, 0, "1", "timestep of the snapshot")                                  \
  X(time, 0, "T", "simulation time (nan when the dump has none)")              \
  X(N, 0, "1", "particles (in a region: the sum of their weights)")            \
  X(contacts, COORD, "1", "closed contact records used (pairs + walls)")       \
  X(walls, COORD, "1", "of which with a wall")                                 \
  X(open, COORD, "1", "records skipped for a negative overlap")                \
  X(V, 0, "L^3", "volume: of the box, the region or --volume")                 \
  X(Lx, 0, "L", "box length hi - lo along x")                                  \
  X(Ly, 0, "L", "box length along y")                                          \
  X(Lz, 0, "L", "box length along z")                                          \
  X(xy, 0, "L", "tilt factor xy of a triclinic box (LAMMPS; 0 orthogonal)")    \
  X(xz, 0, "L", "tilt factor xz")                                              \
  X(yz, 0, "L", "tilt factor yz")                                              \
  X(exx, STRAIN, "1", "true strain -ln V, xx, compression positive")           \
  X(eyy, STRAIN, "1", "true strain, yy")                                       \
  X(ezz, STRAIN, "1", "true strain, zz")                                       \
  X(exy, STRAIN, "1", "true strain, xy")                                       \
  X(exz, STRAIN, "1", "true strain, xz")                                       \
  X(eyz, STRAIN, "1", "true strain, yz")                                       \
  X(eps_v, STRAIN, "1", "volumetric strain ln(V0/V) (kumar-2014 2.2)")         \
  X(eps_dev, STRAIN, "1", "deviatoric strain, signed (kumar-2014 Eq. 6)")      \
  X(rmean, NU, "L", "mean radius <r>")                                         \
  X(nu, NU, "1", "volume fraction sum V_p / V")                                \
  X(M, COORD, "1", "contacts summed over the particles (2 pairs + walls)")     \
  X(C, COORD, "1", "coordination number M/N (kumar-2014 2.1)")                 \
  X(N4, RATT, "1", "particles that are not rattlers")                          \
  X(M4, RATT, "1", "their contacts")                                           \
  X(Cstar, RATT, "1", "corrected coordination number M4/N4")                   \
  X(phi_r, RATT, "1", "fraction of rattlers (N - N4)/N")                       \
  X(nustar, RATT, "1", "volume fraction without rattlers")                     \
  X(sxx, STRESS, "F/L^2", "symmetric stress, xx (imole-2014 Eq. 12)")          \
  X(syy, STRESS, "F/L^2", "symmetric stress, yy")                              \
  X(szz, STRESS, "F/L^2", "symmetric stress, zz")                              \
  X(sxy, STRESS, "F/L^2", "symmetric stress (s_xy + s_yx)/2")                  \
  X(sxz, STRESS, "F/L^2", "symmetric stress (s_xz + s_zx)/2")                  \
  X(syz, STRESS, "F/L^2", "symmetric stress (s_yz + s_zy)/2")                  \
  X(sskew, STRESS, "F/L^2", "magnitude of the antisymmetric stress")           \
  X(axy, STRESS, "F/L^2", "antisymmetric stress (s_xy - s_yx)/2")              \
  X(axz, STRESS, "F/L^2", "antisymmetric stress (s_xz - s_zx)/2")              \
  X(ayz, STRESS, "F/L^2", "antisymmetric stress (s_yz - s_zy)/2")              \
  X(p, STRESS, "F/L^2", "pressure tr(sigma)/3 (imole-2014 Eq. 13)")            \
  X(pkin, STRESS, "F/L^2", "kinetic part of p (nan without v and m)")          \
  X(pext, STRESS, "F/L^2", "external part of p (--external; nan without)")     \
  X(pnd, STRESS | NU, "1", "2 <r> p / k (imole-2014 Eq. 21; nan without k)")   \
  X(sigdev, SDEC, "F/L^2", "deviatoric stress sqrt(3 J2) (imole-2014 Eq. 14)") \
  X(sdev, SDEC, "1", "deviatoric stress ratio sigdev/p")                       \
  X(sqdev, SDEC, "F/L^2", "signed sqrt(3 J2) (kumar-2014 Eq. 6)")              \
  X(sdevstar, SDEC, "F/L^2", "axial deviator (imole-2014 Eq. 19 analogue)")    \
  X(s1, SDEC, "F/L^2", "largest eigenvalue of the stress")                     \
  X(s2, SDEC, "F/L^2", "middle eigenvalue of the stress")                      \
  X(s3, SDEC, "F/L^2", "smallest eigenvalue of the stress")                    \
  X(sd1, SDEC, "F/L^2", "deviator eigenvalue s1 - p")                          \
  X(sd2, SDEC, "F/L^2", "deviator eigenvalue s2 - p")                          \
  X(sd3, SDEC, "F/L^2", "deviator eigenvalue s3 - p")                          \
  X(sshape, SDEC, "1", "stress shape factor sd2/sd1")                          \
  X(stheta1, SDEC, "deg", "angle of eigenvector 1 to the axis (Eq. 20)")       \
  X(stheta2, SDEC, "deg", "angle of eigenvector 2 to the axis")                \
  X(stheta3, SDEC, "deg", "angle of eigenvector 3 to the axis")                \
  X(Fxx, FAB, "1", "fabric (imole-2014 Eq. 16), xx")                           \
  X(Fyy, FAB, "1", "fabric, yy")                                               \
  X(Fzz, FAB, "1", "fabric, zz")                                               \
  X(Fxy, FAB, "1", "fabric, xy")                                               \
  X(Fxz, FAB, "1", "fabric, xz")                                               \
  X(Fyz, FAB, "1", "fabric, yz")                                               \
  X(Fdev, FDEC, "1", "deviatoric fabric sqrt(3 J2) (imole-2014 Eq. 18)")       \
  X(Fqdev, FDEC, "1", "signed deviatoric fabric")                              \
  X(Fdevstar, FDEC, "1", "axial fabric deviator (imole-2014 Eq. 19)")          \
  X(F1, FDEC, "1", "largest eigenvalue of the fabric")                         \
  X(F2, FDEC, "1", "middle eigenvalue of the fabric")                          \
  X(F3, FDEC, "1", "smallest eigenvalue of the fabric")                        \
  X(Fd1, FDEC, "1", "fabric deviator eigenvalue F1 - 1/3")                     \
  X(Fd2, FDEC, "1", "fabric deviator eigenvalue F2 - 1/3")                     \
  X(Fd3, FDEC, "1", "fabric deviator eigenvalue F3 - 1/3")                     \
  X(Fshape, FDEC, "1", "fabric shape factor Fd2/Fd1")                          \
  X(Ftheta1, FDEC, "deg", "angle of fabric eigenvector 1 to the axis")         \
  X(Ftheta2, FDEC, "deg", "angle of fabric eigenvector 2 to the axis")         \
  X(Ftheta3, FDEC, "deg", "angle of fabric eigenvector 3 to the axis")         \
  X(Fvxx, FABV, "1", "volume-weighted fabric (imole-2014 Eq. 15), xx")         \
  X(Fvyy, FABV, "1", "volume-weighted fabric, yy")                             \
  X(Fvzz, FABV, "1", "volume-weighted fabric, zz")                             \
  X(Fvxy, FABV, "1", "volume-weighted fabric, xy")                             \
  X(Fvxz, FABV, "1", "volume-weighted fabric, xz")                             \
  X(Fvyz, FABV, "1", "volume-weighted fabric, yz")                             \
  X(Fv, FABV, "1", "its trace F_v = g3 nu C (kumar-2014 Eq. 3)")               \
  X(g3, FABV, "1", "F_v / (nu C)")                                             \
  X(Fvdev, FVDEC, "1", "sqrt(3 J2) of the volume-weighted fabric")             \
  X(Fvqdev, FVDEC, "1", "its signed form (kumar-2014 Eq. 6)")                  \
  X(Fvdevstar, FVDEC, "1", "its axial deviator (imole-2014 Eq. 19)")           \
  X(fnmean, CLS, "F", "mean normal force <f_n>")                               \
  X(strong, CLS, "1", "fraction strong, f_n > <f_n> (imole-2014 Eq. 23)")      \
  X(weak, CLS, "1", "fraction weak (imole-2014 Eq. 22)")                       \
  X(sliding, CLS, "1", "fraction sliding, |f_t| >= mu f_n (nan without mu)")   \
  X(sticking, CLS, "1", "fraction sticking")                                   \
  X(wsl, CLS, "1", "fraction weak sliding (imole-2014 IV E)")                  \
  X(wst, CLS, "1", "fraction weak sticking")                                   \
  X(ssl, CLS, "1", "fraction strong sliding")                                  \
  X(sst, CLS, "1", "fraction strong sticking")                                 \
  X(sxx_s, SUB, "F/L^2", "stress of the strong contacts, xx")                  \
  X(syy_s, SUB, "F/L^2", "stress of the strong contacts, yy")                  \
  X(szz_s, SUB, "F/L^2", "stress of the strong contacts, zz")                  \
  X(sxy_s, SUB, "F/L^2", "stress of the strong contacts, symmetric xy")        \
  X(sxz_s, SUB, "F/L^2", "stress of the strong contacts, symmetric xz")        \
  X(syz_s, SUB, "F/L^2", "stress of the strong contacts, symmetric yz")        \
  X(p_s, SUB, "F/L^2", "pressure of the strong contacts")                      \
  X(sxx_w, SUB, "F/L^2", "stress of the weak contacts, xx")                    \
  X(syy_w, SUB, "F/L^2", "stress of the weak contacts, yy")                    \
  X(szz_w, SUB, "F/L^2", "stress of the weak contacts, zz")                    \
  X(sxy_w, SUB, "F/L^2", "stress of the weak contacts, symmetric xy")          \
  X(sxz_w, SUB, "F/L^2", "stress of the weak contacts, symmetric xz")          \
  X(syz_w, SUB, "F/L^2", "stress of the weak contacts, symmetric yz")          \
  X(p_w, SUB, "F/L^2", "pressure of the weak contacts")                        \
  X(Fxx_s, SUB, "1", "fabric of the strong contacts, xx")                      \
  X(Fyy_s, SUB, "1", "fabric of the strong contacts, yy")                      \
  X(Fzz_s, SUB, "1", "fabric of the strong contacts, zz")                      \
  X(Fxy_s, SUB, "1", "fabric of the strong contacts, xy")                      \
  X(Fxz_s, SUB, "1", "fabric of the strong contacts, xz")                      \
  X(Fyz_s, SUB, "1", "fabric of the strong contacts, yz")                      \
  X(Fdev_s, SUB, "1", "sqrt(3 J2) of the strong fabric")                       \
  X(Fxx_w, SUB, "1", "fabric of the weak contacts, xx")                        \
  X(Fyy_w, SUB, "1", "fabric of the weak contacts, yy")                        \
  X(Fzz_w, SUB, "1", "fabric of the weak contacts, zz")                        \
  X(Fxy_w, SUB, "1", "fabric of the weak contacts, xy")                        \
  X(Fxz_w, SUB, "1", "fabric of the weak contacts, xz")                        \
  X(Fyz_w, SUB, "1", "fabric of the weak contacts, yz")                        \
  X(Fdev_w, SUB, "1", "sqrt(3 J2) of the weak fabric")                         \
  X(flags, 0, "1", "GN_STATE_FLAG_* bits (granum-state(1), Flags)")

enum {
#define X(name, want, unit, meaning) COL_##name,
  COLUMNS(X)
#undef X
      NCOLS
};

static const gn_state_column columns[NCOLS] = {
#define X(name, want, unit, meaning)                                           \
  { #name, want, unit, meaning,                                                \
    COL_##name == COL_step || COL_##name == COL_flags },
  COLUMNS(X)
#undef X
};

size_t
gn_state_column_count(void)
{
  return NCOLS;
}

const gn_state_column *
gn_state_column_get(size_t k)
{
  return k < NCOLS ? &columns[k] : NULL;
}

int
gn_state_column_lookup(const gn_state_column *table, size_t n, const char *name,
                       size_t *k)
{
  for (size_t c = 0; c < n; c++)
    if (strcmp(name, table[c].name) == 0) {
      *k = c;
      return GN_OK;
    }
  return GN_EINVAL;
}

int
gn_state_column_find(const char *name, size_t *k)
{
  return gn_state_column_lookup(columns, NCOLS, name, k);
}

static double
frac(double a, double b)
{
  return b > 0 ? a / b : NAN;
}

/* The symmetric part (t_ab + t_ba)/2 of a full tensor, ab = 3a + b. */
static double
sym(const double t[9], int ab, int ba)
{
  return ab == ba ? t[ab] : 0.5 * (t[ab] + t[ba]);
}

static double
trace3(const double t[9])
{
  return (t[0] + t[4] + t[8]) / 3.0;
}

/* sqrt(3 J2) of the symmetric part (the F_dev of imole-2014 Eq. 18). */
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

/* The columns of one tensor decomposition (stress or fabric), in the
 * order dev, qdev, devstar, e1..3, d1..3, shape, theta1..3. */
static double
decomp_value(const gn_tensor_decomp *d, int k)
{
  switch (k) {
  case 0:
    return d->sdev;
  case 1:
    return d->qdev;
  case 2:
    return d->devstar;
  case 3:
  case 4:
  case 5:
    return d->e[k - 3];
  case 6:
  case 7:
  case 8:
    return d->d[k - 6];
  case 9:
    return d->shape;
  default:
    return d->theta[k - 10];
  }
}

/* The component k of xx yy zz xy xz yz (k = 0..5) of a stress: the
 * symmetric part (imole-2014 Eq. 4) of the full tensor t. */
static double
sym_value(const double t[9], int k)
{
  static const int ab[6] = { 0, 4, 8, 1, 2, 5 }, ba[6] = { 0, 4, 8, 3, 6, 7 };
  return sym(t, ab[k], ba[k]);
}

/* The same of a fabric, symmetric by construction up to the rounding of
 * its weighted sums: its upper components. */
static double
upper_value(const double t[9], int k)
{
  static const int ab[6] = { 0, 4, 8, 1, 2, 5 };
  return t[ab[k]];
}

/* The columns that are a double member of gn_state as it is (frac 0), or
 * divided by the classified contacts n_strong + n_weak (frac 1). */
static const struct {
  int col;
  size_t offset;
  int frac;
} members[] = {
  { COL_time, offsetof(gn_state, time), 0 },
  { COL_V, offsetof(gn_state, volume), 0 },
  { COL_xy, offsetof(gn_state, box.xy), 0 },
  { COL_xz, offsetof(gn_state, box.xz), 0 },
  { COL_yz, offsetof(gn_state, box.yz), 0 },
  { COL_eps_v, offsetof(gn_state, eps_v), 0 },
  { COL_eps_dev, offsetof(gn_state, eps_dev), 0 },
  { COL_rmean, offsetof(gn_state, rmean), 0 },
  { COL_nu, offsetof(gn_state, nu), 0 },
  { COL_M, offsetof(gn_state, M), 0 },
  { COL_C, offsetof(gn_state, C), 0 },
  { COL_N4, offsetof(gn_state, N4), 0 },
  { COL_M4, offsetof(gn_state, M4), 0 },
  { COL_Cstar, offsetof(gn_state, Cstar), 0 },
  { COL_phi_r, offsetof(gn_state, phi_r), 0 },
  { COL_nustar, offsetof(gn_state, nustar), 0 },
  { COL_pnd, offsetof(gn_state, pnd), 0 },
  { COL_Fv, offsetof(gn_state, Fv), 0 },
  { COL_g3, offsetof(gn_state, g3), 0 },
  { COL_fnmean, offsetof(gn_state, fn_mean), 0 },
  { COL_strong, offsetof(gn_state, n_strong), 1 },
  { COL_weak, offsetof(gn_state, n_weak), 1 },
  { COL_sliding, offsetof(gn_state, n_sliding), 1 },
  { COL_sticking, offsetof(gn_state, n_sticking), 1 },
  { COL_wsl, offsetof(gn_state, n_wsl), 1 },
  { COL_wst, offsetof(gn_state, n_wst), 1 },
  { COL_ssl, offsetof(gn_state, n_ssl), 1 },
  { COL_sst, offsetof(gn_state, n_sst), 1 },
};

/* col in [first, last]: its offset into *k. */
static int
in_group(size_t col, int first, int last, int *k)
{
  if (col < (size_t)first || col > (size_t)last)
    return 0;
  *k = (int)(col - (size_t)first);
  return 1;
}

/* The columns that are a member of st, or of a tensor group (six
 * components, a decomposition's run of columns); NAN with *done = 0 for
 * the others. */
static double
group_value(const gn_state *st, size_t col, int *done)
{
  int k;
  *done = 1;
  for (size_t m = 0; m < sizeof members / sizeof members[0]; m++)
    if ((size_t)members[m].col == col) {
      double v; /* the double member at that offset (memcpy: no cast) */
      memcpy(&v, (const char *)st + members[m].offset, sizeof v);
      return members[m].frac ? frac(v, st->n_strong + st->n_weak) : v;
    }
  if (in_group(col, COL_Lx, COL_Lz, &k))
    return st->box.hi[k] - st->box.lo[k];
  if (in_group(col, COL_exx, COL_eyz, &k))
    return st->strain[k];
  if (in_group(col, COL_sxx, COL_syz, &k))
    return sym_value(st->sigma, k);
  if (in_group(col, COL_sxx_s, COL_syz_s, &k))
    return sym_value(st->sigma_strong, k);
  if (in_group(col, COL_sxx_w, COL_syz_w, &k))
    return sym_value(st->sigma_weak, k);
  if (in_group(col, COL_Fxx, COL_Fyz, &k))
    return upper_value(st->fabric, k);
  if (in_group(col, COL_Fvxx, COL_Fvyz, &k))
    return upper_value(st->fabric_v, k);
  if (in_group(col, COL_Fxx_s, COL_Fyz_s, &k))
    return upper_value(st->fabric_strong, k);
  if (in_group(col, COL_Fxx_w, COL_Fyz_w, &k))
    return upper_value(st->fabric_weak, k);
  /* sigdev, then sdev (a ratio, below), then sqdev ... stheta3 */
  if (in_group(col, COL_sigdev, COL_sigdev, &k))
    return st->sigma_dec.sdev;
  if (in_group(col, COL_sqdev, COL_stheta3, &k))
    return decomp_value(&st->sigma_dec, k + 1);
  if (in_group(col, COL_Fdev, COL_Ftheta3, &k))
    return decomp_value(&st->fabric_dec, k);
  if (in_group(col, COL_Fvdev, COL_Fvdevstar, &k))
    return decomp_value(&st->fabric_v_dec, k);
  *done = 0;
  return NAN;
}

double
gn_state_column_value(const gn_state *st, size_t col)
{
  if (col >= NCOLS || (columns[col].want & ~st->done))
    return NAN;
  /* contacts not read: what needs them is unknown (the kinetic part of
   * the stress needs only the particles) */
  if ((st->flags & GN_STATE_FLAG_CONTACTS_UNREAD) && col != COL_pkin
      && (columns[col].want
          & ~(unsigned)(GN_STATE_WANT_NU | GN_STATE_WANT_STRAIN)))
    return NAN;
  int done;
  double v = group_value(st, col, &done);
  if (done)
    return v;
  const double *S = st->sigma;
  switch (col) {
  case COL_step:
    return (double)st->step;
  case COL_N:
    return st->nw;
  case COL_contacts:
    return (double)st->contacts;
  case COL_walls:
    return (double)st->walls;
  case COL_open:
    return (double)st->open;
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
    return trace3(S);
  case COL_pkin:
    if (st->flags & GN_STATE_FLAG_NO_KINETIC)
      return NAN;
    return trace3(st->sigma_kin);
  case COL_pext:
    if (!st->ext || (st->flags & GN_STATE_FLAG_NO_FORCE))
      return NAN;
    return trace3(st->sigma_ext);
  case COL_sdev:
    return st->sigma_dec.sdev / trace3(S);
  case COL_p_s:
    return trace3(st->sigma_strong);
  case COL_p_w:
    return trace3(st->sigma_weak);
  case COL_Fdev_s:
    return fdev_of(st->fabric_strong);
  case COL_Fdev_w:
    return fdev_of(st->fabric_weak);
  case COL_flags:
    return (double)st->flags;
  default:
    return NAN;
  }
}
