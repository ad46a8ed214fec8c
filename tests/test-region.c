/* test-region.c -- gn_region: parsing, resolving in a box, the volume of a
 * sphere inside a region and the fraction of a segment inside.
 * References (independent of the code's formulas):
 *  - a spherical cap of height h_c has the volume pi h_c^2 (3a - h_c)/3
 *    (the textbook form; the code writes the part below a plane as
 *    pi (a + h)^2 (2a - h)/3);
 *  - by symmetry: a sphere centred on an edge of a box region has 1/4 of
 *    its volume inside, on a corner 1/8, and 1/4 of a cap when a third face
 *    cuts it;
 *  - partitions: the eight octants around any point, and the two halves
 *    of a cap, add up to the sphere or the cap whatever the point;
 *  - the volume of a sphere inside a coaxial cylinder of radius R < a is
 *    (4 pi/3)(a^3 - (a^2 - R^2)^{3/2}) (the sphere minus a napkin ring);
 *  - segment fractions by hand;
 *  - tilted (triclinic) periodic cells: the orthogonal box lo..hi is a
 *    fundamental domain of the lattice of the edges A, B, C, so a partition
 *    of it into sub-boxes or slabs must hold every sphere's volume, every
 *    segment and every centre exactly once, wherever they are; a z-slab
 *    in a cell tilted by xz, yz only (the images along C move z by Lz)
 *    holds what it holds in the orthogonal box of the same lengths (the
 *    caps of the untilted code); and Monte Carlo: points drawn in the
 *    sphere, each reduced into the fundamental domain anchored at the
 *    region's low corner (z by C, then y by B, then x by A) and tested
 *    there -- a reduction, not the code's enumeration of images.
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <granum/gn_region.h>
#include "tap.h"
#include "testutil.h"

static const double PI = 3.14159265358979323846;

static gn_box
box_of(double L, int px, int py, int pz)
{
  gn_box b;
  memset(&b, 0, sizeof b);
  for (int k = 0; k < 3; k++) {
    b.lo[k] = 0;
    b.hi[k] = L;
  }
  b.periodic[0] = px;
  b.periodic[1] = py;
  b.periodic[2] = pz;
  return b;
}

/* Parse and resolve spec in b; 0 on failure (reported). */
static int
region(const char *spec, const gn_box *b, gn_region *r)
{
  gn_errctx e;
  gn_errctx_clear(&e);
  if (gn_region_parse(spec, r, &e) != GN_OK
      || gn_region_resolve(r, b, r, &e) != GN_OK) {
    tap_diag("%s: %s", spec, e.msg);
    return 0;
  }
  return 1;
}

static double
sphere(double a)
{
  return 4.0 / 3.0 * PI * a * a * a;
}

static double
cap(double a, double hc)
{
  return PI * hc * hc * (3 * a - hc) / 3.0;
}

static void
test_parse(void)
{
  gn_region r;
  gn_errctx e;
  gn_errctx_clear(&e);
  tap_ok(gn_region_parse("0:1,:,2:3", &r, &e) == GN_OK
             && r.shape == GN_REGION_SHAPE_BOX && r.lo[0] == 0 && r.hi[0] == 1
             && isnan(r.lo[1]) && r.lo[2] == 2 && r.hi[2] == 3,
         "parse a box with a free axis");
  tap_ok(gn_region_parse("slab:y:-1:2.5", &r, &e) == GN_OK
             && r.shape == GN_REGION_SHAPE_SLAB && r.axis == 1 && r.lo[1] == -1
             && r.hi[1] == 2.5,
         "parse a slab");
  tap_ok(gn_region_parse("cyl:z:1,2:0.5:0:4", &r, &e) == GN_OK
             && r.shape == GN_REGION_SHAPE_CYLINDER && r.axis == 2
             && r.c[0] == 1 && r.c[1] == 2 && r.radius == 0.5 && r.lo[2] == 0
             && r.hi[2] == 4,
         "parse a cylinder with bounds");
  char buf[256];
  gn_region r2;
  gn_region_format(&r, buf, sizeof buf);
  tap_ok(gn_region_parse(buf, &r2, &e) == GN_OK && r2.radius == r.radius
             && r2.hi[2] == r.hi[2] && r2.c[1] == r.c[1],
         "format reads back (%s)", buf);
  static const char *const bad[]
      = { "1:0,,",         "0:1,0:1",        "slab:w:0:1",   "slab:z:1",
          "slab:z:",       "cylinder:z:1:2", "cyl:z:1,2:-1", "0:x,,",
          "0:1,0:1,0:1,2", "cyl:z:1,2:1:3:3" };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    gn_errctx_clear(&e);
    int rc = gn_region_parse(bad[k], &r, &e);
    tap_ok(rc == GN_EINVAL && strstr(e.msg, bad[k]) != NULL,
           "'%s' refused, named in the message (%s)", bad[k], e.msg);
  }
  gn_region_weight w;
  tap_ok(
      gn_region_weight_parse("centre", &w) == GN_OK
          && w == GN_REGION_WEIGHT_CENTRE
          && gn_region_weight_parse("center", &w) == GN_OK
          && gn_region_weight_parse("volume", &w) == GN_OK
          && w == GN_REGION_WEIGHT_VOLUME
          && gn_region_weight_parse("mass", &w) == GN_EINVAL
          && !strcmp(gn_region_weight_name(GN_REGION_WEIGHT_CENTRE), "centre")
          && gn_region_weight_name((gn_region_weight)7) == NULL,
      "weight names");
}

static void
test_resolve(void)
{
  gn_box b = box_of(10, 1, 1, 0);
  gn_region r;
  gn_errctx e;
  gn_errctx_clear(&e);
  gn_region_parse("0:5,:,2:12", &r, &e);
  tap_ok(gn_region_resolve(&r, &b, &r, &e) == GN_EDOM
             && strstr(e.msg, "along z") != NULL,
         "a region beyond a non-periodic face: GN_EDOM (%s)", e.msg);
  gn_region_parse("-2:9,:,:", &r, &e);
  tap_ok(gn_region_resolve(&r, &b, &r, &e) == GN_EDOM
             && strstr(e.msg, "longer than the periodic box") != NULL,
         "longer than the period: GN_EDOM");
  gn_region_parse("-2:3,:,:", &r, &e);
  tap_ok(gn_region_resolve(&r, &b, &r, &e) == GN_OK,
         "across a periodic face: fine (images)");
  gn_region_parse("cyl:z:1,5:2", &r, &e);
  tap_ok(gn_region_resolve(&r, &b, &r, &e) == GN_OK
             && fabs(gn_region_volume(&r) - PI * 4 * 10) < 1e-12,
         "cylinder volume pi R^2 L (free axis: the box's length)");
  gn_region_parse("cyl:x:1,9:2", &r, &e);
  tap_ok(gn_region_resolve(&r, &b, &r, &e) == GN_EDOM,
         "a cylinder through the z wall: GN_EDOM");
  gn_region_parse("1:3,:,2:7", &r, &e);
  gn_region_resolve(&r, &b, &r, &e);
  tap_ok(gn_region_volume(&r) == 2 * 10 * 5, "box volume, a free axis");
  gn_box t = b;
  t.xy = 0.5;
  gn_region_parse("1:3,:,2:7", &r, &e);
  tap_ok(gn_region_resolve(&r, &t, &r, &e) == GN_OK
             && gn_region_volume(&r) == 2 * 10 * 5,
         "triclinic: resolved, the volume of the extents");
  t.periodic[0] = 0; /* x walls leaning with xy */
  gn_errctx_clear(&e);
  tap_ok(gn_region_resolve(&r, &t, &r, &e) == GN_ENOTSUP
             && strstr(e.msg, "not periodic") != NULL,
         "cut along a non-periodic x in a box tilted by xy: GN_ENOTSUP (%s)",
         e.msg);
  gn_region_parse(":,1:3,2:7", &r, &e);
  tap_ok(gn_region_resolve(&r, &t, &r, &e) == GN_OK,
         "... x free (uncut): fine");
}

/* ---- tilted cells ------------------------------------------------------ */

static unsigned long long rng_state = 0x9e3779b97f4a7c15ull;

/* A uniform double in [0, 1) (xorshift64*). */
static double
urand(void)
{
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return (double)((rng_state * 2685821657736338717ull) >> 11) * 0x1p-53;
}

static gn_box
tilted_box(int pz)
{
  gn_box b;
  memset(&b, 0, sizeof b);
  double L[3] = { 4, 5, 6 };
  for (int k = 0; k < 3; k++) {
    b.lo[k] = -1;
    b.hi[k] = -1 + L[k];
    b.periodic[k] = 1;
  }
  b.periodic[2] = pz;
  b.xy = 1.3;
  b.xz = pz ? -0.9 : 0;
  b.yz = pz ? 1.7 : 0;
  return b;
}

/* Partitions of the tilted cell: sub-boxes, and slabs along each axis. */
static void
test_tilted_partition(void)
{
  gn_box b = tilted_box(1);
  /* the cuts along each axis (the second crossing the periodic face) */
  const double cut[3][3] = { { -1, 0.7, 3 }, { -1, 2.2, 4 }, { -1, 1.5, 5 } };
  gn_region sub[8], slab[3][2];
  int n = 0;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) {
        char spec[256];
        /* the second interval of each axis wraps: [c1, c2) then [c2, c1 + L) */
        double x0 = cut[0][1 + i], x1 = i ? cut[0][1] + 4 : cut[0][2];
        double y0 = cut[1][1 + j], y1 = j ? cut[1][1] + 5 : cut[1][2];
        double z0 = cut[2][1 + k], z1 = k ? cut[2][1] + 6 : cut[2][2];
        snprintf(spec, sizeof spec, "%.17g:%.17g,%.17g:%.17g,%.17g:%.17g", x0,
                 x1, y0, y1, z0, z1);
        if (!region(spec, &b, &sub[n++]))
          return;
      }
  for (int a = 0; a < 3; a++)
    for (int h = 0; h < 2; h++) {
      char spec[128];
      double L = b.hi[a] - b.lo[a];
      snprintf(spec, sizeof spec, "slab:%c:%.17g:%.17g", "xyz"[a],
               cut[a][1 + h], h ? cut[a][1] + L : cut[a][2]);
      if (!region(spec, &b, &slab[a][h]))
        return;
    }
  double vsum = 0;
  for (int q = 0; q < 8; q++)
    vsum += gn_region_volume(&sub[q]);
  tap_near(vsum, gn_box_volume(&b), 1e-15, 0,
           "8 sub-boxes: their volumes add up to the cell's");
  double worst_v = 0, worst_s = 0, worst_l = 0;
  int bad_c = 0;
  for (int t = 0; t < 400; t++) {
    double x[3], l[3], a = 0.2 + 1.3 * urand();
    for (int k = 0; k < 3; k++) {
      x[k] = -3 + 10 * urand(); /* inside the cell and beyond it */
      l[k] = 4 * urand() - 2;
    }
    double v = 0, f = 0;
    int c = 0;
    for (int q = 0; q < 8; q++) {
      v += gn_region_sphere_volume(&sub[q], x, a);
      f += gn_region_segment(&sub[q], x, l);
      c += gn_region_contains(&sub[q], x);
    }
    worst_v = tu_maxerr(worst_v, fabs(v / sphere(a) - 1));
    worst_l = tu_maxerr(worst_l, fabs(f - 1));
    bad_c += c != 1;
    for (int k = 0; k < 3; k++) {
      double w = gn_region_sphere_volume(&slab[k][0], x, a)
                 + gn_region_sphere_volume(&slab[k][1], x, a);
      worst_s = tu_maxerr(worst_s, fabs(w / sphere(a) - 1));
    }
  }
  tap_ok(worst_v < 1e-11,
         "tilted cell (xy 1.3, xz -0.9, yz 1.7), 400 spheres of radius up to "
         "1.5 anywhere: the 8 sub-boxes hold each sphere once (worst %.2g)",
         worst_v);
  tap_ok(worst_s < 1e-11,
         "... and the two slabs along x, along y, along z (worst %.2g)",
         worst_s);
  tap_ok(worst_l < 1e-12,
         "... the 8 sub-boxes hold each segment once (worst %.2g)", worst_l);
  tap_ok(bad_c == 0, "... and each centre in exactly one (%d not)", bad_c);
}

/* A z-slab in a cell tilted by xz, yz only, against the orthogonal box. */
static void
test_tilted_slab(void)
{
  gn_box t = tilted_box(1), o = t;
  t.xy = 0;
  o.xy = o.xz = o.yz = 0;
  gn_region rt, ro;
  if (!region("slab:z:3.5:6.2", &t, &rt) || !region("slab:z:3.5:6.2", &o, &ro))
    return;
  double worst = 0;
  for (int q = 0; q < 300; q++) {
    double x[3], a = 0.2 + 1.3 * urand();
    for (int k = 0; k < 3; k++)
      x[k] = -3 + 10 * urand();
    double vt = gn_region_sphere_volume(&rt, x, a);
    double vo = gn_region_sphere_volume(&ro, x, a);
    worst = tu_maxerr(worst, fabs(vt - vo) / sphere(a));
  }
  tap_ok(worst < 1e-11,
         "z-slab, cell tilted by xz and yz: the orthogonal box's volumes "
         "(worst %.2g of the sphere)",
         worst);
}

/* Reduce p into the fundamental domain anchored at a (z by C, y by B, x by
 * A along the periodic edges). */
static void
reduce(const gn_box *b, const double a[3], double p[3])
{
  double L[3];
  for (int k = 0; k < 3; k++)
    L[k] = b->hi[k] - b->lo[k];
  if (b->periodic[2]) {
    double n = floor((p[2] - a[2]) / L[2]);
    p[0] -= n * b->xz;
    p[1] -= n * b->yz;
    p[2] -= n * L[2];
  }
  if (b->periodic[1]) {
    double n = floor((p[1] - a[1]) / L[1]);
    p[0] -= n * b->xy;
    p[1] -= n * L[1];
  }
  if (b->periodic[0])
    p[0] -= floor((p[0] - a[0]) / L[0]) * L[0];
}

/* Monte Carlo: the fraction of the sphere (x, a) inside the box lo..hi
 * (cyl: the cylinder along z through (lo[0], lo[1]) of radius hi[0],
 * z from lo[2] to hi[2]) of the tilted cell b. */
static double
mc_fraction(const gn_box *b, int cyl, const double lo[3], const double hi[3],
            const double x[3], double a, int n)
{
  double anchor[3] = { lo[0], lo[1], lo[2] };
  if (cyl) {
    anchor[0] = lo[0] - hi[0];
    anchor[1] = lo[1] - hi[0];
  }
  int in = 0;
  for (int q = 0; q < n; q++) {
    double p[3], r2;
    do {
      for (int k = 0; k < 3; k++)
        p[k] = 2 * urand() - 1;
      r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    } while (r2 > 1);
    for (int k = 0; k < 3; k++)
      p[k] = x[k] + a * p[k];
    reduce(b, anchor, p);
    if (cyl) {
      double dx = p[0] - lo[0], dy = p[1] - lo[1];
      in += dx * dx + dy * dy < hi[0] * hi[0] && p[2] >= lo[2] && p[2] < hi[2];
    } else {
      in += p[0] >= lo[0] && p[0] < hi[0] && p[1] >= lo[1] && p[1] < hi[1]
            && p[2] >= lo[2] && p[2] < hi[2];
    }
  }
  return (double)in / n;
}

static void
test_tilted_mc(void)
{
  gn_box b = tilted_box(1);
  /* a box across the faces x = 3, y = -1 and z = 5 of the cell, and a
   * cylinder along z across x = 3 and z = 5 */
  const double blo[3] = { 2.5, -2, 4 }, bhi[3] = { 4.5, 0.5, 6.5 };
  const double clo[3] = { 2.6, 1, 4.2 }, chi[3] = { 1.3, 0, 6.9 };
  gn_region rb, rc;
  if (!region("2.5:4.5,-2:0.5,4:6.5", &b, &rb)
      || !region("cyl:z:2.6,1:1.3:4.2:6.9", &b, &rc))
    return;
  /* spheres near those faces, and images one edge (A, B or C) away */
  const double xs[2][4][3] = { { { 3.1, -1.2, 5.1 },
                                 { 3.1 - 4, -1.2, 5.1 },
                                 { 3.1 + 1.3, -1.2 + 5, 5.1 },
                                 { 2.9, 0.8, 4.9 - 6 } },
                               { { 3.4, 1.2, 4.8 },
                                 { 3.4 - 4, 1.2, 4.8 },
                                 { 3.4 - 0.9, 1.2 + 1.7, 4.8 + 6 },
                                 { 2.0, 0.3, 6.7 - 6 } } };
  const double as[4] = { 0.9, 0.7, 1.1, 0.8 };
  int n = 200000, fails = 0;
  double worst = 0;
  for (int q = 0; q < 4; q++)
    for (int cyl = 0; cyl < 2; cyl++) {
      const double *x = xs[cyl][q];
      double f
          = gn_region_sphere_volume(cyl ? &rc : &rb, x, as[q]) / sphere(as[q]);
      double m
          = mc_fraction(&b, cyl, cyl ? clo : blo, cyl ? chi : bhi, x, as[q], n);
      double sd = sqrt(fmax(m * (1 - m), 1.0 / n) / n);
      double z = fabs(f - m) / sd;
      worst = tu_maxerr(worst, z);
      fails += !(z < 5) || !(m > 0.005);
      tap_diag("%s, sphere %d: %.6f, Monte Carlo %.6f +- %.6f",
               cyl ? "cylinder" : "box", q, f, m, sd);
    }
  tap_ok(fails == 0,
         "tilted cell: 8 spheres across its faces, in a box and a cylinder "
         "across them: Monte Carlo (2e5 points) within 5 sd (worst %.2g sd)",
         worst);
}

static void
test_sphere(void)
{
  gn_box b = box_of(20, 0, 0, 0);
  gn_region r;
  double a = 0.7;
  double x[3] = { 10, 10, 10 };
  if (!region("5:15,5:15,5:15", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), sphere(a), 1e-15, 0,
           "inside: the whole sphere");
  double h = 0.3; /* a face 0.3 above the centre */
  if (!region(":,:,5:10.3", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), sphere(a) - cap(a, a - h), 1e-14,
           0, "one face: sphere minus a cap");
  if (!region("slab:z:9.8:10.3", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a),
           sphere(a) - cap(a, a - 0.3) - cap(a, a - 0.2), 1e-14, 0,
           "slab: sphere minus two caps");
  /* edges and corners through the centre, and a third face */
  if (!region("10:15,10:15,5:15", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), sphere(a) / 4, 1e-13, 0,
           "centre on an edge: 1/4");
  if (!region("10:15,10:15,10:15", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), sphere(a) / 8, 1e-13, 0,
           "centre on a corner: 1/8");
  if (!region("10:15,10:15,10.25:15", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), cap(a, a - 0.25) / 4, 1e-13, 0,
           "edge and a third face: a quarter cap");
  /* partitions around an off-centre point (p) */
  double p[3] = { 10.31, 9.77, 10.52 }, sum = 0;
  char spec[256];
  for (int o = 0; o < 8; o++) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; k++) {
      int up = (o >> k) & 1;
      lo[k] = up ? p[k] : 1;
      hi[k] = up ? 19 : p[k];
    }
    snprintf(spec, sizeof spec, "%.17g:%.17g,%.17g:%.17g,%.17g:%.17g", lo[0],
             hi[0], lo[1], hi[1], lo[2], hi[2]);
    if (!region(spec, &b, &r))
      return;
    sum += gn_region_sphere_volume(&r, x, a);
  }
  tap_near(sum, sphere(a), 1e-12, 0,
           "8 octants around an off-centre point add up to the sphere");
  /* two halves of a cap: x < p0 and x >= p0, both with z >= p2 */
  double half[2];
  for (int q = 0; q < 2; q++) {
    snprintf(spec, sizeof spec, "%s,:,%.17g:19", q ? "10.31:19" : "1:10.31",
             p[2]);
    if (!region(spec, &b, &r))
      return;
    half[q] = gn_region_sphere_volume(&r, x, a);
  }
  tap_near(half[0] + half[1], cap(a, a - 0.52), 1e-12, 0,
           "two halves of a cap add up to the cap");
  /* a corner region cut by three faces near the sphere's edge */
  double q8 = 0;
  for (int o = 0; o < 8; o++) {
    double lo[3], hi[3], c[3] = { 10.6, 10.5, 9.45 };
    for (int k = 0; k < 3; k++) {
      int up = (o >> k) & 1;
      lo[k] = up ? c[k] : 1;
      hi[k] = up ? 19 : c[k];
    }
    snprintf(spec, sizeof spec, "%.17g:%.17g,%.17g:%.17g,%.17g:%.17g", lo[0],
             hi[0], lo[1], hi[1], lo[2], hi[2]);
    if (!region(spec, &b, &r))
      return;
    q8 += gn_region_sphere_volume(&r, x, a);
  }
  tap_near(q8, sphere(a), 1e-12, 0,
           "octants around a point near the surface add up to the sphere");
  /* cylinder: coaxial, R < a: the sphere minus a napkin ring */
  double R = 0.4;
  snprintf(spec, sizeof spec, "cyl:z:10,10:%.17g", R);
  if (!region(spec, &b, &r))
    return;
  double ring = 4.0 / 3.0 * PI * pow(a * a - R * R, 1.5);
  tap_near(gn_region_sphere_volume(&r, x, a), sphere(a) - ring, 1e-12, 0,
           "coaxial cylinder: sphere minus the napkin ring");
  if (!region("cyl:z:10,10:0.4:10:15", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), (sphere(a) - ring) / 2, 1e-12, 0,
           "coaxial cylinder cut at the centre: half of that");
  if (!region("cyl:z:10.1,10:2", &b, &r))
    return;
  tap_near(gn_region_sphere_volume(&r, x, a), sphere(a), 1e-15, 0,
           "inside a wide cylinder: the whole sphere");
  if (!region("cyl:z:12,10:0.5", &b, &r))
    return;
  tap_ok(gn_region_sphere_volume(&r, x, a) == 0, "a cylinder apart: 0");
  /* periodic image: a sphere across the periodic face of a slab at 0 */
  gn_box pb = box_of(20, 0, 0, 1);
  if (!region("slab:z:0:1", &pb, &r))
    return;
  double y[3] = { 10, 10, 19.8 };
  /* its image at z = -0.2: the part above the plane 0.2 above the centre */
  tap_near(gn_region_sphere_volume(&r, y, a), cap(a, a - 0.2), 1e-14, 0,
           "across a periodic face: the image's part counts");
  tap_ok(gn_region_contains(&r, (double[3]){ 10, 10, 20.5 })
             && !gn_region_contains(&r, (double[3]){ 10, 10, 19.5 })
             && gn_region_contains(&r, (double[3]){ 10, 10, 0 })
             && !gn_region_contains(&r, (double[3]){ 10, 10, 1 }),
         "contains: lo <= z < hi, images");
}

/* A box region cutting the sphere, integrated along the first cut axis:
 * the same box with the axes permuted is integrated along another; the
 * volumes agree to the quadrature's accuracy. */
static void
test_axes(void)
{
  gn_box b = box_of(20, 0, 0, 0);
  double a = 0.7, x[3] = { 10, 10, 10 }, worst = 0;
  unsigned seed = 12345;
  for (int t = 0; t < 500; t++) {
    double lo[3], hi[3], v[3];
    for (int k = 0; k < 3; k++) {
      seed = seed * 1103515245u + 12345u;
      lo[k] = 10 + ((seed >> 8) / 16777216.0 * 2 - 1) * 0.8;
      seed = seed * 1103515245u + 12345u;
      hi[k] = lo[k] + 0.05 + (seed >> 8) / 16777216.0 * 1.5;
    }
    for (int q = 0; q < 3; q++) {
      char spec[256];
      int i0 = q, i1 = (q + 1) % 3, i2 = (q + 2) % 3;
      snprintf(spec, sizeof spec, "%.17g:%.17g,%.17g:%.17g,%.17g:%.17g", lo[i0],
               hi[i0], lo[i1], hi[i1], lo[i2], hi[i2]);
      gn_region r;
      if (!region(spec, &b, &r))
        return;
      v[q] = gn_region_sphere_volume(&r, x, a);
    }
    double d = tu_maxerr(fabs(v[0] - v[1]), fabs(v[0] - v[2])) / sphere(a);
    if (!(d <= worst))
      worst = d;
  }
  tap_ok(worst < 2e-12,
         "500 random boxes, integrated along three axes: agree to %.2g of "
         "the sphere (< 2e-12)",
         worst);
}

static void
test_segment(void)
{
  gn_box b = box_of(10, 0, 0, 1);
  gn_region r;
  if (!region("slab:z:2:4", &b, &r))
    return;
  double x[3] = { 5, 5, 5 }, l[3] = { 0, 0, 4 }; /* z from 1 to 5 */
  tap_near(gn_region_segment(&r, x, l), 0.5, 1e-15, 0,
           "segment through a slab: 2 of 4");
  double l2[3] = { 3, 0, 4 };
  tap_near(gn_region_segment(&r, x, l2), 0.5, 1e-15, 0,
           "oblique: the same fraction");
  double x3[3] = { 5, 5, 0.5 }, l3[3] = { 0, 0, 2 }; /* z -1.5 .. 0.5 */
  if (!region("slab:z:9:10", &b, &r))
    return;
  tap_near(gn_region_segment(&r, x3, l3), 0.5, 1e-15, 0,
           "across the periodic face: its image in the slab");
  if (!region("2:4,2:4,:", &b, &r))
    return;
  double x4[3] = { 5, 5, 5 }, l4[3] = { 4, 4, 0 }; /* (1,1) .. (5,5) */
  tap_near(gn_region_segment(&r, x4, l4), 0.5, 1e-15, 0,
           "diagonal through a box");
  double l5[3] = { 4, 0, 0 };
  tap_ok(gn_region_segment(&r, x4, l5) == 0, "a segment beside it: 0");
  if (!region("cyl:z:5,5:1", &b, &r))
    return;
  double x6[3] = { 7, 5, 3 }, l6[3] = { 4, 0, 0 }; /* x 3 .. 7 on the axis */
  tap_near(gn_region_segment(&r, x6, l6), 0.5, 1e-15, 0,
           "through the cylinder's axis: 2R of 4R");
  double x7[3] = { 7, 5.6, 3 }; /* chord 2 sqrt(1 - 0.36) = 1.6 */
  tap_near(gn_region_segment(&r, x7, l6), 0.4, 1e-14, 0,
           "a chord of the cylinder: 1.6 of 4");
  double l8[3] = { 0, 0, 3 };
  double x8[3] = { 5.2, 5, 3 };
  tap_near(gn_region_segment(&r, x8, l8), 1, 0, 0, "along the axis inside: 1");
}

int
main(void)
{
  test_parse();
  test_resolve();
  test_sphere();
  test_axes();
  test_segment();
  test_tilted_partition();
  test_tilted_slab();
  test_tilted_mc();
  return tap_done();
}
