/* region.c -- regions of a box and the weights of particles and contacts in
 * them (gn_region.h). */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <granum/gn_region.h>
#include "core/enum_impl.h"
#include "core/util_impl.h"

#define GN_PI 3.14159265358979323846
#define NQ 48 /* Gauss-Legendre nodes per piece */

static const char axis_name[3] = { 'x', 'y', 'z' };

/* ---- parsing ----------------------------------------------------------- */

/* A finite number filling s entirely. */
static int
num(const char *s, double *v)
{
  char *end;
  errno = 0;
  if (!*s)
    return -1;
  *v = strtod(s, &end);
  return (*end || errno == ERANGE || !isfinite(*v)) ? -1 : 0;
}

static int
axis_of(const char *s)
{
  if (s[0] && !s[1]) {
    for (int a = 0; a < 3; a++)
      if (s[0] == axis_name[a])
        return a;
  }
  return -1;
}

/* "LO:HI" with LO < HI into lo, hi; "" or ":" -> NaN, NaN.  Modifies s. */
static int
range(char *s, double *lo, double *hi)
{
  if (!*s || !strcmp(s, ":")) {
    *lo = *hi = NAN;
    return 0;
  }
  char *colon = strchr(s, ':');
  if (!colon)
    return -1;
  *colon = '\0';
  if (num(s, lo) || num(colon + 1, hi) || !(*hi > *lo))
    return -1;
  return 0;
}

/* Split s at the first `sep` (NULL when there is none). */
static char *
cut_at(char *s, int sep)
{
  char *p = strchr(s, sep);
  if (p)
    *p++ = '\0';
  return p;
}

static void
clear(gn_region *r)
{
  memset(r, 0, sizeof *r);
  for (int k = 0; k < 3; k++)
    r->lo[k] = r->hi[k] = NAN;
  r->c[0] = r->c[1] = r->radius = NAN;
  r->axis = 2;
}

static int
parse_box(char *s, gn_region *r)
{
  for (int a = 0; a < 3; a++) {
    char *next = cut_at(s, ',');
    if ((a < 2) != (next != NULL))
      return -1;
    if (range(s, &r->lo[a], &r->hi[a]))
      return -1;
    s = next;
  }
  return 0;
}

/* After "slab:AXIS:": LO:HI. */
static int
slab_rest(char *rest, gn_region *r)
{
  int a = r->axis;
  return range(rest, &r->lo[a], &r->hi[a]) || isnan(r->lo[a]) ? -1 : 0;
}

/* After "cylinder:AXIS:": C1,C2:R[:LO:HI]. */
static int
cyl_rest(char *rest, gn_region *r)
{
  int a = r->axis;
  char *rad = cut_at(rest, ':');
  char *c2 = cut_at(rest, ',');
  if (!rad || !c2 || num(rest, &r->c[0]) || num(c2, &r->c[1]))
    return -1;
  char *bounds = cut_at(rad, ':');
  if (num(rad, &r->radius) || !(r->radius > 0))
    return -1;
  if (bounds && (range(bounds, &r->lo[a], &r->hi[a]) || isnan(r->lo[a])))
    return -1;
  return 0;
}

/* "AXIS:REST" of a slab or cylinder: r->axis, then rest(REST, r). */
static int
parse_axial(char *s, gn_region *r, int (*rest)(char *, gn_region *))
{
  char *tail = cut_at(s, ':');
  int a = axis_of(s);
  if (a < 0 || !tail)
    return -1;
  r->axis = a;
  return rest(tail, r);
}

int
gn_region_parse(const char *spec, gn_region *r, gn_errctx *e)
{
  clear(r);
  char buf[512];
  if (!spec || strlen(spec) >= sizeof buf)
    return gn_error_set(e, GN_EINVAL, NULL, 0, "region: too long");
  strcpy(buf, spec);
  int bad;
  const char *form;
  if (!strncmp(buf, "slab:", 5)) {
    r->shape = GN_REGION_SHAPE_SLAB;
    bad = parse_axial(buf + 5, r, slab_rest);
    form = "slab:AXIS:LO:HI (AXIS x, y or z, LO < HI)";
  } else if (!strncmp(buf, "cylinder:", 9) || !strncmp(buf, "cyl:", 4)) {
    r->shape = GN_REGION_SHAPE_CYLINDER;
    bad = parse_axial(strchr(buf, ':') + 1, r, cyl_rest);
    form = "cylinder:AXIS:C1,C2:R[:LO:HI] (R > 0, LO < HI)";
  } else {
    r->shape = GN_REGION_SHAPE_BOX;
    bad = parse_box(!strncmp(buf, "box:", 4) ? buf + 4 : buf, r);
    form = "X0:X1,Y0:Y1,Z0:Z1 (each X0 < X1, or empty for the box's)";
  }
  if (bad) {
    int shape = r->shape;
    clear(r);
    r->shape = shape;
    return gn_error_set(e, GN_EINVAL, NULL, 0, "region '%s' is not %s", spec,
                        form);
  }
  return GN_OK;
}

int
gn_region_format(const gn_region *r, char *buf, size_t n)
{
  char part[3][80];
  for (int a = 0; a < 3; a++) {
    if (isnan(r->lo[a]))
      part[a][0] = '\0';
    else
      snprintf(part[a], sizeof part[a], "%.17g:%.17g", r->lo[a], r->hi[a]);
  }
  int a = r->axis;
  switch (r->shape) {
  case GN_REGION_SHAPE_SLAB:
    return snprintf(buf, n, "slab:%c:%s", axis_name[a], part[a]);
  case GN_REGION_SHAPE_CYLINDER:
    return snprintf(buf, n, "cylinder:%c:%.17g,%.17g:%.17g%s%s", axis_name[a],
                    r->c[0], r->c[1], r->radius, part[a][0] ? ":" : "",
                    part[a]);
  default:
    return snprintf(buf, n, "%s,%s,%s", part[0], part[1], part[2]);
  }
}

/* "center" is read as "centre" (never printed) */
static const gni_enum_alias weight_aliases[] = { { "center", 1 }, { NULL, 0 } };
GNI_ENUM_DEFINE_ALIASES(gn_region_weight, weight_aliases, "volume", "centre")

/* ---- resolving in a box ------------------------------------------------ */

/* The two axes across a (u < v). */
static void
across(int a, int *u, int *v)
{
  *u = a == 0 ? 1 : 0;
  *v = a == 2 ? 1 : 2;
}

static int
outside(gn_errctx *e, int a, double lo, double hi, const gn_box *b,
        const char *why)
{
  return gn_error_set(e, GN_EDOM, NULL, 0,
                      "the region %s along %c (%.10g:%.10g; the box "
                      "%.10g:%.10g)",
                      why, axis_name[a], lo, hi, b->lo[a], b->hi[a]);
}

/* Check the extent lo..hi along a: inside the box (non-periodic), or not
 * longer than the period (periodic). */
static int
check_extent(const gn_box *b, int a, double lo, double hi, gn_errctx *e)
{
  double L = b->hi[a] - b->lo[a], tol = 1e-9 * L;
  if (b->periodic[a]) {
    if (hi - lo > L + tol)
      return outside(e, a, lo, hi, b, "is longer than the periodic box");
  } else if (lo < b->lo[a] - tol || hi > b->hi[a] + tol) {
    return outside(e, a, lo, hi, b, "is not inside the box");
  }
  return GN_OK;
}

int
gn_region_resolve(const gn_region *in, const gn_box *b, gn_region *r,
                  gn_errctx *e)
{
  if (r != in)
    *r = *in;
  int rc;
  r->tilted = b->xy != 0 || b->xz != 0 || b->yz != 0;
  r->tilt[0] = b->xy;
  r->tilt[1] = b->xz;
  r->tilt[2] = b->yz;
  for (int k = 0; k < 3; k++) {
    r->blo[k] = b->lo[k];
    r->bhi[k] = b->hi[k];
    r->period[k] = b->hi[k] - b->lo[k];
    r->periodic[k] = b->periodic[k] != 0;
    if (!(r->period[k] > 0))
      return gn_error_set(e, GN_EDOM, NULL, 0, "the box has no volume");
    r->cut[k] = !isnan(r->lo[k]);
    if (r->shape == GN_REGION_SHAPE_SLAB && k != r->axis)
      r->cut[k] = 0;
  }
  int ax[2];
  across(r->axis, &ax[0], &ax[1]);
  if (r->shape == GN_REGION_SHAPE_CYLINDER)
    r->cut[ax[0]] = r->cut[ax[1]] = 1;
  /* in a tilted cell, a face of the cell across a non-periodic axis k is
   * a Cartesian plane only when no edge leans along k (x: xy = xz = 0;
   * y: yz = 0): else "inside the box" along k has no Cartesian meaning */
  static const char *const lean[3] = { "xy, xz", "yz", "" };
  int leans[3] = { b->xy != 0 || b->xz != 0, b->yz != 0, 0 };
  for (int k = 0; k < 3; k++)
    if (r->tilted && r->cut[k] && !b->periodic[k] && leans[k])
      return gn_error_set(e, GN_ENOTSUP, NULL, 0,
                          "a region cut along %c, which is not periodic, in "
                          "a box tilted along it (%s): the box's faces "
                          "across %c are not planes x_%c = const",
                          axis_name[k], lean[k], axis_name[k], axis_name[k]);
  for (int k = 0; k < 3; k++) {
    if (r->shape == GN_REGION_SHAPE_CYLINDER && k != r->axis)
      continue;
    if (r->cut[k] && (rc = check_extent(b, k, r->lo[k], r->hi[k], e)))
      return rc;
  }
  if (r->shape == GN_REGION_SHAPE_CYLINDER)
    for (int q = 0; q < 2; q++)
      if ((rc = check_extent(b, ax[q], r->c[q] - r->radius, r->c[q] + r->radius,
                             e)))
        return rc;
  /* in a tilted cell a free periodic axis is cut at the box's bounds:
   * the orthogonal box lo..hi is a fundamental domain of the lattice of
   * the edges A, B, C (upper triangular), so that with the images every
   * particle is counted once -- along such an axis the images of the other
   * edges move a particle across it (B moves x by xy) */
  for (int k = 0; k < 3; k++)
    if (r->tilted && !r->cut[k] && b->periodic[k]) {
      r->cut[k] = 1;
      r->lo[k] = b->lo[k];
      r->hi[k] = b->hi[k];
    }
  for (int k = 0; k < 3; k++)
    r->wrap[k] = r->cut[k] && b->periodic[k];
  gni_gauss_legendre(NQ, r->gx, r->gw);
  r->resolved = 1;
  return GN_OK;
}

/* Extent of the region along k (the box's when free). */
static double
extent(const gn_region *r, int k, double *lo, double *hi)
{
  *lo = isnan(r->lo[k]) ? r->blo[k] : r->lo[k];
  *hi = isnan(r->hi[k]) ? r->bhi[k] : r->hi[k];
  return *hi - *lo;
}

double
gn_region_volume(const gn_region *r)
{
  double lo, hi, v = 1;
  if (r->shape == GN_REGION_SHAPE_CYLINDER)
    return GN_PI * r->radius * r->radius * extent(r, r->axis, &lo, &hi);
  for (int k = 0; k < 3; k++)
    v *= r->cut[k] ? r->hi[k] - r->lo[k] : extent(r, k, &lo, &hi);
  return v;
}

/* The region's centre along k (of the cut axes). */
static double
centre(const gn_region *r, int k)
{
  if (r->shape == GN_REGION_SHAPE_CYLINDER && k != r->axis) {
    int u, v;
    across(r->axis, &u, &v);
    return k == u ? r->c[0] : r->c[1];
  }
  return 0.5 * (r->lo[k] + r->hi[k]);
}

/* The images of x to visit into y[0 .. n-1], the returned n: along a
 * wrapped axis the image nearest the region's centre and the two one
 * period away (-L, 0, +L), along another axis x itself; in the order of
 * three nested loops over x, y, z (so that sums over them are always
 * taken in one order). */
static int
images(const gn_region *r, const double x[3], double y[27][3])
{
  double base[3];
  int n[3];
  for (int k = 0; k < 3; k++) {
    base[k] = x[k];
    n[k] = 1;
    if (r->wrap[k]) {
      double m = centre(r, k), L = r->period[k];
      base[k] = m + (x[k] - m) - L * nearbyint((x[k] - m) / L);
      n[k] = 3;
    }
  }
  int m = 0;
  for (int i0 = 0; i0 < n[0]; i0++)
    for (int i1 = 0; i1 < n[1]; i1++)
      for (int i2 = 0; i2 < n[2]; i2++, m++) {
        int idx[3] = { i0, i1, i2 };
        for (int k = 0; k < 3; k++)
          y[m][k] = base[k] + (n[k] == 3 ? (idx[k] - 1) * r->period[k] : 0.0);
      }
  return m;
}

/* ---- images in a tilted cell ------------------------------------------ */

/* The most lattice translations visited for one object: 7 per axis, an
 * object up to about 2.5 periods across (a sphere or branch vector beyond
 * that gives NaN, never a wrong count). */
#define MAXT 343

/* The region's bounding box along k (infinite along an uncut axis). */
static void
region_bounds(const gn_region *r, int k, double *lo, double *hi)
{
  if (r->shape == GN_REGION_SHAPE_CYLINDER && k != r->axis) {
    int u, v;
    across(r->axis, &u, &v);
    double c = k == u ? r->c[0] : r->c[1];
    *lo = c - r->radius;
    *hi = c + r->radius;
  } else if (r->cut[k]) {
    *lo = r->lo[k];
    *hi = r->hi[k];
  } else {
    *lo = -INFINITY;
    *hi = INFINITY;
  }
}

/* The integers n of the images along k (period L, the translation s of the
 * outer edges already applied) that bring [omin, omax] to meet the
 * region's [lo, hi]: n0..n1 (0..0 along a non-periodic or unbounded axis).
 * 0 when they are too many. */
static int
lat_range(const gn_region *r, int k, double omin, double omax, double s,
          long *n0, long *n1)
{
  double lo, hi;
  region_bounds(r, k, &lo, &hi);
  if (!r->periodic[k] || !isfinite(lo)) {
    *n0 = *n1 = 0;
    return 1;
  }
  double L = r->period[k];
  double a = ceil((lo - omax - s) / L), b = floor((hi - omin - s) / L);
  if (!(b - a < 7)) /* also NaN */
    return 0;
  *n0 = (long)a;
  *n1 = (long)b;
  return 1;
}

/* The lattice translations t (of the periodic edges A = (Lx,0,0),
 * B = (xy,Ly,0), C = (xz,yz,Lz)) under which the object of bounding box
 * [omin, omax] meets the region's bounding box, into t[3 k]: their number,
 * or -1 when they are more than MAXT.  The edge matrix is upper
 * triangular: C alone moves z, then B and C move y, all three x, so the
 * ranges are found in the order z, y, x. */
static int
translations(const gn_region *r, const double omin[3], const double omax[3],
             double *t)
{
  const double xy = r->tilt[0], xz = r->tilt[1], yz = r->tilt[2];
  int nt = 0;
  long c0, c1, b0, b1, a0, a1;
  if (!lat_range(r, 2, omin[2], omax[2], 0, &c0, &c1))
    return -1;
  for (long nc = c0; nc <= c1; nc++) {
    double sy = nc * yz;
    if (!lat_range(r, 1, omin[1], omax[1], sy, &b0, &b1))
      return -1;
    for (long nb = b0; nb <= b1; nb++) {
      double sx = nb * xy + nc * xz;
      if (!lat_range(r, 0, omin[0], omax[0], sx, &a0, &a1))
        return -1;
      for (long na = a0; na <= a1; na++) {
        if (nt == MAXT)
          return -1;
        double *q = t + 3 * nt++;
        q[0] = (double)na * r->period[0] + sx;
        q[1] = (double)nb * r->period[1] + sy;
        q[2] = (double)nc * r->period[2];
      }
    }
  }
  return nt;
}

/* The translations for the object x +- ext along each axis (a sphere:
 * ext = a; a point: 0). */
static int
translations_ball(const gn_region *r, const double x[3], double ext, double *t)
{
  double lo[3], hi[3];
  for (int k = 0; k < 3; k++) {
    lo[k] = x[k] - ext;
    hi[k] = x[k] + ext;
  }
  return translations(r, lo, hi, t);
}

/* ---- containment ------------------------------------------------------- */

static int
inside1(const gn_region *r, const double y[3])
{
  for (int k = 0; k < 3; k++)
    if ((r->shape != GN_REGION_SHAPE_CYLINDER || k == r->axis) && r->cut[k]
        && !(y[k] >= r->lo[k] && y[k] < r->hi[k]))
      return 0;
  if (r->shape == GN_REGION_SHAPE_CYLINDER) {
    int u, v;
    across(r->axis, &u, &v);
    double du = y[u] - r->c[0], dv = y[v] - r->c[1];
    return du * du + dv * dv < r->radius * r->radius;
  }
  return 1;
}

int
gn_region_contains(const gn_region *r, const double x[3])
{
  if (r->tilted) {
    double t[3 * MAXT], y[3];
    int nt = translations_ball(r, x, 0, t);
    for (int q = 0; q < nt; q++) {
      for (int k = 0; k < 3; k++)
        y[k] = x[k] + t[3 * q + k];
      if (inside1(r, y))
        return 1;
    }
    return 0;
  }
  double y[27][3];
  int n = images(r, x, y);
  for (int m = 0; m < n; m++)
    if (inside1(r, y[m]))
      return 1;
  return 0;
}

/* ---- sphere volumes ---------------------------------------------------- */

/* The volume of the ball of radius a below the plane at height h from its
 * centre (a spherical cap). */
static double
cap_below(double a, double h)
{
  if (h <= -a)
    return 0;
  if (h >= a)
    return 4.0 / 3.0 * GN_PI * a * a * a;
  return GN_PI * (a + h) * (a + h) * (2 * a - h) / 3.0;
}

/* The primitive of sqrt(rho^2 - u^2) on [-rho, rho]. */
static double
half_chord_int(double u, double rho)
{
  double s = u / rho;
  s = s > 1 ? 1 : s < -1 ? -1 : s;
  double h = rho * rho - u * u;
  return 0.5 * (u * sqrt(h > 0 ? h : 0) + rho * rho * asin(s));
}

/* Area of the disc of radius rho (centre 0) with u < a and v < b. */
static double
disc_quadrant(double rho, double a, double b)
{
  if (!(rho > 0))
    return 0;
  double ap = a < rho ? a : rho;
  if (ap <= -rho || b <= -rho)
    return 0;
  double H0 = half_chord_int(-rho, rho);
  if (b >= rho)
    return 2 * (half_chord_int(ap, rho) - H0);
  double ub = sqrt(rho * rho - b * b), q = 0;
  /* |u| > ub: the chord lies below b entirely (b > 0) or above (b < 0) */
  double x1 = ap < -ub ? ap : -ub;
  if (b > 0 && x1 > -rho)
    q += 2 * (half_chord_int(x1, rho) - H0);
  double hi2 = ap < ub ? ap : ub;
  if (hi2 > -ub)
    q += half_chord_int(hi2, rho) - half_chord_int(-ub, rho) + b * (hi2 + ub);
  if (b > 0 && ap > ub)
    q += 2 * (half_chord_int(ap, rho) - half_chord_int(ub, rho));
  return q;
}

/* Area of the disc of radius rho (centre 0) in [u0,u1] x [v0,v1]. */
static double
disc_rect(double rho, const double lo[2], const double hi[2])
{
  return disc_quadrant(rho, hi[0], hi[1]) - disc_quadrant(rho, lo[0], hi[1])
         - disc_quadrant(rho, hi[0], lo[1]) + disc_quadrant(rho, lo[0], lo[1]);
}

/* Area of the intersection of discs of radii p and R, centres d apart. */
static double
lens(double p, double R, double d)
{
  if (!(p > 0) || d >= p + R)
    return 0;
  if (d <= fabs(R - p)) {
    double m = p < R ? p : R;
    return GN_PI * m * m;
  }
  double c1 = (d * d + p * p - R * R) / (2 * d * p);
  double c2 = (d * d + R * R - p * p) / (2 * d * R);
  c1 = c1 > 1 ? 1 : c1 < -1 ? -1 : c1;
  c2 = c2 > 1 ? 1 : c2 < -1 ? -1 : c2;
  double k = (-d + p + R) * (d + p - R) * (d - p + R) * (d + p + R);
  return p * p * acos(c1) + R * R * acos(c2) - 0.5 * sqrt(k > 0 ? k : 0);
}

/* The cross-section of the ball at height t along the integration axis. */
typedef struct {
  double a;            /* sphere radius */
  int cyl;             /* lens (1) or rectangle (0) */
  double lo[2], hi[2]; /* rectangle across, relative to the centre */
  double R, d;         /* cylinder radius, distance of the centre to its axis */
} section;

static double
section_area(const section *S, double t)
{
  double p2 = S->a * S->a - t * t;
  double p = p2 > 0 ? sqrt(p2) : 0;
  return S->cyl ? lens(p, S->R, S->d) : disc_rect(p, S->lo, S->hi);
}

static int
cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Add +-sqrt(a^2 - q) as breakpoints when 0 < q < a^2. */
static void
add_break(double *brk, int *nb, double a, double q)
{
  if (q > 0 && q < a * a && isfinite(q)) {
    double t = sqrt(a * a - q);
    brk[(*nb)++] = -t;
    brk[(*nb)++] = t;
  }
}

/* The integral of the section's area over t in [t0, t1], cut at the
 * breakpoints, each piece by Gauss-Legendre after t = p + (q - p) w(s),
 * w = 3s^2 - 2s^3. */
static double
integrate(const gn_region *r, const section *S, double t0, double t1,
          double *brk, int nb)
{
  qsort(brk, (size_t)nb, sizeof *brk, cmp_double);
  double sum = 0, p = t0;
  for (int k = 0; k <= nb; k++) {
    double q = k < nb ? brk[k] : t1;
    if (q <= p)
      continue;
    if (q > t1)
      q = t1;
    double piece = 0;
    for (int g = 0; g < NQ; g++) {
      double s = r->gx[g];
      double w = s * s * (3 - 2 * s), dw = 6 * s * (1 - s);
      piece += r->gw[g] * dw * section_area(S, p + (q - p) * w);
    }
    sum += (q - p) * piece;
    p = q;
    if (p >= t1)
      break;
  }
  return sum;
}

/* Sphere (centre y, radius a) in a box or slab region (one image). */
static double
sphere_box(const gn_region *r, const double y[3], double a)
{
  double lo[3], hi[3];
  int cross[3], nc = 0;
  for (int k = 0; k < 3; k++) {
    lo[k] = r->cut[k] ? r->lo[k] - y[k] : -INFINITY;
    hi[k] = r->cut[k] ? r->hi[k] - y[k] : INFINITY;
    if (hi[k] <= -a || lo[k] >= a)
      return 0;
    cross[k] = lo[k] > -a || hi[k] < a;
    nc += cross[k];
  }
  if (nc == 0)
    return 4.0 / 3.0 * GN_PI * a * a * a;
  int k0 = 0;
  while (!cross[k0])
    k0++;
  if (nc == 1)
    return cap_below(a, hi[k0]) - cap_below(a, lo[k0]);
  section S;
  S.a = a;
  S.cyl = 0;
  S.R = S.d = 0;
  int u, v;
  across(k0, &u, &v);
  S.lo[0] = lo[u];
  S.hi[0] = hi[u];
  S.lo[1] = lo[v];
  S.hi[1] = hi[v];
  double brk[16];
  int nb = 0;
  double du[2] = { lo[u], hi[u] }, dv[2] = { lo[v], hi[v] };
  for (int q = 0; q < 2; q++) {
    add_break(brk, &nb, a, du[q] * du[q]);
    add_break(brk, &nb, a, dv[q] * dv[q]);
    for (int q2 = 0; q2 < 2; q2++)
      add_break(brk, &nb, a, du[q] * du[q] + dv[q2] * dv[q2]);
  }
  double t0 = lo[k0] > -a ? lo[k0] : -a, t1 = hi[k0] < a ? hi[k0] : a;
  return integrate(r, &S, t0, t1, brk, nb);
}

/* Sphere (centre y, radius a) in a cylinder region (one image). */
static double
sphere_cyl(const gn_region *r, const double y[3], double a)
{
  int ax = r->axis, u, v;
  across(ax, &u, &v);
  double lo = r->cut[ax] ? r->lo[ax] - y[ax] : -INFINITY;
  double hi = r->cut[ax] ? r->hi[ax] - y[ax] : INFINITY;
  if (hi <= -a || lo >= a)
    return 0;
  double du = y[u] - r->c[0], dv = y[v] - r->c[1];
  double d = sqrt(du * du + dv * dv), R = r->radius;
  if (d >= R + a)
    return 0;
  if (d + a <= R)
    return cap_below(a, hi) - cap_below(a, lo);
  section S;
  memset(&S, 0, sizeof S);
  S.a = a;
  S.cyl = 1;
  S.R = R;
  S.d = d;
  double brk[4];
  int nb = 0;
  add_break(brk, &nb, a, (R - d) * (R - d));
  add_break(brk, &nb, a, (R + d) * (R + d));
  double t0 = lo > -a ? lo : -a, t1 = hi < a ? hi : a;
  return integrate(r, &S, t0, t1, brk, nb);
}

double
gn_region_sphere_volume(const gn_region *r, const double x[3], double a)
{
  if (r->tilted) {
    double t[3 * MAXT], y[3], v = 0;
    int nt = translations_ball(r, x, a, t);
    if (nt < 0)
      return NAN;
    for (int q = 0; q < nt; q++) {
      for (int k = 0; k < 3; k++)
        y[k] = x[k] + t[3 * q + k];
      v += r->shape == GN_REGION_SHAPE_CYLINDER ? sphere_cyl(r, y, a)
                                                : sphere_box(r, y, a);
    }
    return v;
  }
  double y[27][3], v = 0;
  int n = images(r, x, y);
  for (int m = 0; m < n; m++)
    v += r->shape == GN_REGION_SHAPE_CYLINDER ? sphere_cyl(r, y[m], a)
                                              : sphere_box(r, y[m], a);
  return v;
}

/* ---- branch vectors ---------------------------------------------------- */

/* Clip t in [*t0, *t1] to lo <= p + t d < hi (one axis). */
static void
clip(double p, double d, double lo, double hi, double *t0, double *t1)
{
  if (d == 0) {
    if (!(p >= lo && p < hi))
      *t1 = *t0;
    return;
  }
  double a = (lo - p) / d, b = (hi - p) / d;
  if (a > b) {
    double t = a;
    a = b;
    b = t;
  }
  if (a > *t0)
    *t0 = a;
  if (b < *t1)
    *t1 = b;
}

/* The part of the segment p + t d, t in [0, 1], inside (one image). */
static double
segment1(const gn_region *r, const double p[3], const double d[3])
{
  double t0 = 0, t1 = 1;
  int cyl = r->shape == GN_REGION_SHAPE_CYLINDER;
  for (int k = 0; k < 3 && t1 > t0; k++)
    if (r->cut[k] && (!cyl || k == r->axis))
      clip(p[k], d[k], r->lo[k], r->hi[k], &t0, &t1);
  if (cyl && t1 > t0) {
    int u, v;
    across(r->axis, &u, &v);
    double pu = p[u] - r->c[0], pv = p[v] - r->c[1];
    double A = d[u] * d[u] + d[v] * d[v];
    double B = 2 * (pu * d[u] + pv * d[v]);
    double C = pu * pu + pv * pv - r->radius * r->radius;
    if (A == 0) {
      if (!(C < 0))
        return 0;
    } else {
      double disc = B * B - 4 * A * C;
      if (!(disc > 0))
        return 0;
      double sq = sqrt(disc);
      /* the stable pair of roots */
      double q = -0.5 * (B + (B >= 0 ? sq : -sq));
      double ra = q / A, rb = q != 0 ? C / q : -ra;
      if (ra > rb) {
        double t = ra;
        ra = rb;
        rb = t;
      }
      if (ra > t0)
        t0 = ra;
      if (rb < t1)
        t1 = rb;
    }
  }
  return t1 > t0 ? t1 - t0 : 0;
}

double
gn_region_segment(const gn_region *r, const double x[3], const double l[3])
{
  if (r->tilted) {
    double t[3 * MAXT], lo[3], hi[3], p[3], f = 0;
    for (int k = 0; k < 3; k++) {
      lo[k] = fmin(x[k], x[k] - l[k]);
      hi[k] = fmax(x[k], x[k] - l[k]);
    }
    int nt = translations(r, lo, hi, t);
    if (nt < 0)
      return NAN;
    for (int q = 0; q < nt; q++) {
      for (int k = 0; k < 3; k++)
        p[k] = x[k] + t[3 * q + k] - l[k];
      f += segment1(r, p, l);
    }
    return f > 1 ? 1 : f;
  }
  double y[27][3], p[3], f = 0;
  int n = images(r, x, y);
  for (int m = 0; m < n; m++) {
    for (int k = 0; k < 3; k++)
      p[k] = y[m][k] - l[k];
    f += segment1(r, p, l);
  }
  return f > 1 ? 1 : f;
}
