/* probe.c -- the stiffness probe (gn_dem.h, "Stiffness probe"): small
 * strain increments +-delta along each axis of the box, each from a copy
 * of the relaxed state (gn_dem_clone), relaxed, C_ab = d sigma_aa / d
 * eps_bb by central differences, with an error estimate from the
 * asymmetry of the +delta and -delta responses. */
#include <config.h>

#include <math.h>
#include <stddef.h>

#include <granum/gn_dem.h>

void
gn_dem_probe_opts_init(gn_dem_probe_opts *o)
{
  o->delta = 1e-4;
  o->ramp_steps = 200;
  o->relax_steps = 2000;
}

/* One increment: a copy of d, the box along axis b by the true strain
 * -eps (compression positive: L_b -> L_b exp(-eps)) over ramp steps at a
 * constant rate, then relax steps at rest; its stress.  b = 3, 4, 5: the
 * simple shear gamma_yz, gamma_xz, gamma_xy = eps instead (gn_dem_run_shear
 * shear[2], [1], [0]).  b < 0: no increment (the reference, relaxed as
 * long). */
static int
one(const gn_dem *d, const gn_dem_probe_opts *o, int b, double eps,
    double sigma[9], gn_errctx *e)
{
  gn_dem *c = NULL;
  int rc = gn_dem_clone(&c, d, e);
  if (rc != GN_OK)
    return rc;
  gn_dem_obs ob;
  gn_dem_observe(c, &ob);
  /* ramp_steps steps exactly (gn_dem_run: ceil(duration/dt - 1e-9)) */
  gn_dem_stage st = { GN_DEM_SHAPE_RATE,
                      { ob.L[0], ob.L[1], ob.L[2] },
                      (double)o->ramp_steps * ob.dt };
  double shear[3] = { 0, 0, 0 };
  if (b >= 3)
    shear[5 - b] = eps;
  else if (b >= 0)
    st.L1[b] = ob.L[b] * exp(-eps);
  else
    st.shape = GN_DEM_SHAPE_HOLD;
  if (o->ramp_steps > 0)
    rc = gn_dem_run_shear(c, &st, b >= 3 ? shear : NULL, 0, NULL, NULL, e);
  if (rc == GN_OK && o->relax_steps > 0)
    rc = gn_dem_step(c, o->relax_steps, e);
  if (rc == GN_OK) {
    gn_dem_observe(c, &ob);
    for (int k = 0; k < 9; k++)
      sigma[k] = ob.sigma[k];
  }
  gn_dem_free(&c);
  return rc;
}

int
gn_dem_probe_stiffness(const gn_dem *d, const gn_dem_probe_opts *o,
                       gn_dem_stiffness *s, gn_errctx *e)
{
  gn_dem_probe_opts def;
  if (!o) {
    gn_dem_probe_opts_init(&def);
    o = &def;
  }
  for (int k = 0; k < 9; k++)
    s->C[k] = s->err[k] = NAN;
  if (!d || !(o->delta > 0 && o->delta < 0.1) || o->ramp_steps < 1
      || o->relax_steps < 0)
    return gn_error_set(e, GN_EINVAL, NULL, 0,
                        "stiffness probe: delta must be in (0, 0.1), the "
                        "ramp at least 1 step, the relaxation >= 0 steps");
  double ref[9], sp[6][9], sm[6][9];
  int rc = one(d, o, -1, 0, ref, e);
  for (int b = 0; b < 6 && rc == GN_OK; b++) {
    rc = one(d, o, b, o->delta, sp[b], e);
    if (rc == GN_OK)
      rc = one(d, o, b, -o->delta, sm[b], e);
  }
  if (rc != GN_OK)
    return rc;
  for (int k = 0; k < 9; k++)
    s->sigma0[k] = ref[k];
  /* M[a][b] = d sigma_aa / d eps_bb (central), A[a][b] its asymmetry
   * |(s+ - s0) - (s0 - s-)| / (2 delta) */
  double M[3][3], A[3][3], h = o->delta;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double p = sp[b][4 * a], m = sm[b][4 * a], z = ref[4 * a];
      M[a][b] = (p - m) / (2 * h);
      A[a][b] = fabs(p + m - 2 * z) / (2 * h);
    }
  /* C11 C22 C33 C12 C13 C23: the diagonal with its asymmetry; the
   * off-diagonal the mean of the two measurements, its error the larger
   * of their asymmetries and half their difference */
  static const int ia[6] = { 0, 1, 2, 0, 0, 1 }, ib[6] = { 0, 1, 2, 1, 2, 2 };
  for (int k = 0; k < 6; k++) {
    int a = ia[k], b = ib[k];
    if (a == b) {
      s->C[k] = M[a][a];
      s->err[k] = A[a][a];
    } else {
      s->C[k] = 0.5 * (M[a][b] + M[b][a]);
      double er = A[a][b] > A[b][a] ? A[a][b] : A[b][a];
      double dif = 0.5 * fabs(M[a][b] - M[b][a]);
      s->err[k] = er > dif ? er : dif;
    }
  }
  /* C44 C55 C66: tension-positive shear stress -sigma_ab (sigma is
   * compression positive) against the engineering shear strain gamma_ab
   * of the tilt, C = -(s+ - s-)/(2 delta) with s the symmetric part
   * (sigma_ab + sigma_ba)/2 of sigma_yz, sigma_xz, sigma_xy (row-major 5
   * and 7, 2 and 6, 1 and 3) of gamma_yz, gamma_xz, gamma_xy = +-delta
   * (the antisymmetric part, the spheres' torques not yet balanced,
   * relaxes far more slowly than the rest); the error the asymmetry, as
   * above */
  static const int comp[3] = { 5, 2, 1 }, tr[3] = { 7, 6, 3 };
  for (int k = 0; k < 3; k++) {
    int b = 3 + k, q = comp[k], u = tr[k];
    double p = 0.5 * (sp[b][q] + sp[b][u]), m = 0.5 * (sm[b][q] + sm[b][u]),
           z = 0.5 * (ref[q] + ref[u]);
    s->C[6 + k] = -(p - m) / (2 * h);
    s->err[6 + k] = fabs(p + m - 2 * z) / (2 * h);
  }
  return GN_OK;
}
