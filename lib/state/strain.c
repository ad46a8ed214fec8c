/* strain.c -- the true strain of a snapshot's box relative to a reference
 * box (gn_state_strain, see gn_state.h). */
#include <config.h>

#include <math.h>
#include <string.h>

#include <granum/gn_state.h>
#include <granum/gn_tensor.h>

/* The edge matrix H of a box, row-major (gn_box.h: A = (Lx, 0, 0),
 * B = (xy, Ly, 0), C = (xz, yz, Lz) are its columns).  0 when a length is
 * not positive and finite or a tilt not finite. */
static int
edges(const gn_box *b, double h[3][3])
{
  memset(h, 0, 9 * sizeof h[0][0]);
  for (int a = 0; a < 3; a++) {
    h[a][a] = b->hi[a] - b->lo[a];
    if (!(h[a][a] > 0) || !isfinite(h[a][a]))
      return 0;
  }
  h[0][1] = b->xy;
  h[0][2] = b->xz;
  h[1][2] = b->yz;
  return isfinite(b->xy) && isfinite(b->xz) && isfinite(b->yz);
}

static void
set_nan(gn_state *st)
{
  for (int k = 0; k < 6; k++)
    st->strain[k] = NAN;
  st->eps_v = st->eps_dev = NAN;
  st->done &= ~(unsigned)GN_STATE_WANT_STRAIN;
}

int
gn_state_strain(gn_state *st, const gn_box *ref, const gn_tensor_opts *o)
{
  double h[3][3], h0[3][3];
  gn_tensor_opts def;
  if (!o) {
    gn_tensor_opts_init(&def);
    o = &def;
  }
  set_nan(st);
  if (!ref || !edges(&st->box, h) || !edges(ref, h0))
    return GN_EDOM;
  /* the volumetric strain: det F = prod L_a / L_ref,a (F is triangular);
   * ln(L0/L) = log1p((L0 - L)/L), L0 - L exact when they are close */
  double lr[3];
  for (int a = 0; a < 3; a++)
    lr[a] = log1p((h0[a][a] - h[a][a]) / h[a][a]);
  st->eps_v = lr[0] + lr[1] + lr[2];
  double *E = st->strain;
  if (h[0][1] == 0 && h[0][2] == 0 && h[1][2] == 0 && h0[0][1] == 0
      && h0[0][2] == 0 && h0[1][2] == 0) {
    /* orthogonal boxes: F diagonal, strain_aa = ln(L0/L) exactly */
    E[0] = lr[0];
    E[1] = lr[1];
    E[2] = lr[2];
    E[3] = E[4] = E[5] = 0.0;
  } else {
    /* H0^-1 (upper triangular) */
    double a = h0[0][0], b = h0[0][1], c = h0[0][2], d = h0[1][1], f = h0[1][2],
           g = h0[2][2];
    double inv[3][3] = { { 1 / a, -b / (a * d), (b * f - c * d) / (a * d * g) },
                         { 0, 1 / d, -f / (d * g) },
                         { 0, 0, 1 / g } };
    /* G = F - I = (H - H0) H0^-1: small strains keep their digits */
    double G[3][3];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double s = 0;
        for (int k = 0; k < 3; k++)
          s += (h[i][k] - h0[i][k]) * inv[k][j];
        G[i][j] = s;
      }
    /* b - I = G + G^T + G G^T: its eigenvalues mu_i, the strain's are
     * -(1/2) log1p(mu_i) on the same eigenvectors */
    static const int I6[6] = { 0, 1, 2, 0, 0, 1 }, J6[6] = { 0, 1, 2, 1, 2, 2 };
    double m6[6];
    for (int k = 0; k < 6; k++) {
      int i = I6[k], j = J6[k];
      double s = G[i][j] + G[j][i];
      for (int l = 0; l < 3; l++)
        s += G[i][l] * G[j][l];
      m6[k] = s;
    }
    double mu[3], n[3][3];
    if (gn_tensor_eigen(m6, o->solver, o->check_tol, mu, n, NULL) != GN_OK) {
      set_nan(st);
      return GN_EDOM;
    }
    for (int k = 0; k < 6; k++) {
      int i = I6[k], j = J6[k];
      double s = 0;
      for (int l = 0; l < 3; l++)
        s += -0.5 * log1p(mu[l]) * n[l][i] * n[l][j];
      E[k] = s;
    }
  }
  gn_tensor_decomp dec;
  if (gn_tensor_decompose(E, o, &dec) != GN_OK) {
    set_nan(st);
    return GN_EDOM;
  }
  st->eps_dev = dec.qdev;
  st->done |= GN_STATE_WANT_STRAIN;
  return GN_OK;
}
