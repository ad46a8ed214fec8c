/* gn_region.h -- a region of a snapshot's box (a box, a slab along an axis
 * or a cylinder) and the weights of particles and contacts in it: the
 * fraction of a sphere's volume inside the region, whether its centre is
 * inside, and the fraction of a branch vector inside.  gn_state uses them
 * for the state of a sub-volume (gn_state_opts.region; granum-state(1),
 * Regions).
 *
 * Shapes (each bound along an axis is "cut" when given; an axis left free
 * spans the box and cuts nothing, so that a particle poking through a wall
 * by its overlap is not trimmed):
 *   GN_REGION_SHAPE_BOX       lo[k] <= x_k < hi[k] along each cut axis k;
 *   GN_REGION_SHAPE_SLAB      lo[axis] <= x_axis < hi[axis] (a box with one
 *                             cut axis);
 *   GN_REGION_SHAPE_CYLINDER  (x_u - c[0])^2 + (x_v - c[1])^2 < radius^2,
 *                             u < v the axes across `axis`, and lo[axis] <=
 *                             x_axis < hi[axis] when that axis is cut.
 * Its volume is the product of the extents (the box's along a free axis;
 * pi R^2 times the length for the cylinder).
 *
 * Sphere volume inside (centre x, radius a):
 *  - cut by one face (or two parallel faces) of a box or slab: the exact
 *    difference of two spherical caps, V(h) = pi (a + h)^2 (2a - h) / 3 the
 *    volume below a plane at height h from the centre;
 *  - cut by faces along two or three axes (a particle at an edge or corner
 *    of a box) and by the curved face of a cylinder: the integral along one
 *    cut axis of the exact area of the cross-section (a disc cut by a
 *    rectangle, by inclusion-exclusion of disc-quadrant areas; the lens of
 *    two discs), by Gauss-Legendre of 48 nodes on each piece between the
 *    points where that area changes form, after the substitution t = a +
 *    (b - a)(3s^2 - 2s^3) that softens the (t - t_b)^{3/2} ends of each
 *    piece.  The error is about 1e-12 of the sphere's volume: integrating
 *    along each of the three axes differs by at most 6.6e-13 over 20000
 *    random boxes cutting a sphere (2.3e-12 with 40 nodes, 1.4e-9 with 20);
 *    tests/test-region.c checks partitions of space that must add up to
 *    the sphere, caps, quarter caps and the napkin ring in closed form.
 * Periodic images: along a periodic axis that is cut, a point is taken at
 * its image nearest the region's centre and the images one period away
 * are added (a sphere or a branch vector across the periodic boundary
 * counts on both sides).
 *
 * Triclinic (tilted) boxes: the region is in Cartesian coordinates; the
 * images are the lattice translations n_a A + n_b B + n_c C of the
 * periodic edges (gn_box.h), all of those under which the object's
 * bounding box meets the region's (the edge matrix is upper triangular,
 * so the ranges of n_c, then n_b, then n_a follow from z, y, x).  A free
 * periodic axis is cut at the box's bounds lo..hi: the orthogonal box
 * lo..hi is a fundamental domain of that lattice (reduce z by C, then y by
 * B, then x by A), so that with the images each particle is counted once
 * and the regions of a partition of lo..hi add up to the cell -- an axis
 * left uncut would count a particle again at each image of B or C that
 * moves it along a cut axis (a y slab with yz != 0 would wrap around the
 * cell forever).  The extents are checked as in an orthogonal box (not
 * longer than L along a periodic axis: then R and R + t never overlap).
 * Refused (GN_ENOTSUP): a cut along a non-periodic axis whose cell faces
 * lean (x with xy or xz != 0, y with yz != 0), where "inside the box" along
 * that axis has no Cartesian meaning.  An object more than about 2.5
 * periods across gives NaN.
 *
 * Branch vector: the fraction of the segment from x - l to x (l from j to
 * i, x the centre of i; for a wall contact from its contact point to the
 * centre, gn_state_branch) inside the region, by clipping the segment
 * against the faces (exact).
 *
 * No allocation, no global state.
 */
#ifndef GN_REGION_H
#define GN_REGION_H

#include <stddef.h>

#include "gn_box.h"
#include "gn_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_REGION_SHAPE_BOX = 0,
  GN_REGION_SHAPE_SLAB,
  GN_REGION_SHAPE_CYLINDER
} gn_region_shape;

/* How particles weigh in a region (gn_state_opts.region_weight). */
typedef enum {
  GN_REGION_WEIGHT_VOLUME = 0, /* the fraction of the sphere inside */
  GN_REGION_WEIGHT_CENTRE      /* 1 when the centre is inside, else 0 */
} gn_region_weight;

typedef struct {
  gn_region_shape shape;
  int axis;            /* slab: its normal; cylinder: its axis (0, 1, 2) */
  double lo[3], hi[3]; /* bounds; NaN along a free axis (the box's) */
  double c[2];         /* cylinder: its axis across, in the axes u < v */
  double radius;       /* cylinder radius */
  /* set by gn_region_resolve (for one box): */
  int resolved;
  int cut[3];            /* 1: the bounds along k cut */
  int wrap[3];           /* cut and periodic: images along k */
  double period[3];      /* the box lengths */
  int periodic[3];       /* the box's periodicity */
  int tilted;            /* a triclinic box (a tilt not 0) */
  double tilt[3];        /* its xy, xz, yz */
  double blo[3], bhi[3]; /* the box */
  double gx[48], gw[48]; /* Gauss-Legendre nodes and weights on [0, 1] */
} gn_region;

/* Parse a region:
 *   X0:X1,Y0:Y1,Z0:Z1   a box (also "box:..."); an empty range (":" or "")
 *                       leaves that axis free;
 *   slab:AXIS:LO:HI     a slab, AXIS x, y or z;
 *   cylinder:AXIS:C1,C2:R[:LO:HI]  a cylinder along AXIS through (C1, C2)
 *                       in the two other axes in order (x,y for z), of
 *                       radius R, between LO and HI along AXIS (else
 *                       free); "cyl:" for short.
 * GN_OK, or GN_EINVAL with a message naming the part that is wrong. */
int gn_region_parse(const char *spec, gn_region *r, gn_errctx *e);
/* The region as the parser reads it back (for provenance): the number of
 * characters it needs, as snprintf. */
int gn_region_format(const gn_region *r, char *buf, size_t n);

/* Fix the region `in` in the box b into r (r may be in): free axes take the
 * box's bounds.  GN_EDOM when the region is not inside the box (beyond 1e-9 of
 * the box length) or has no volume, GN_ENOTSUP for a cut along a
 * non-periodic axis of a triclinic box whose faces across it lean. */
int gn_region_resolve(const gn_region *in, const gn_box *b, gn_region *r,
                      gn_errctx *e);
/* The volume of a resolved region. */
double gn_region_volume(const gn_region *r);
/* 1 when x (its nearest image) is inside a resolved region. */
int gn_region_contains(const gn_region *r, const double x[3]);
/* The volume of the sphere (centre x, radius a > 0) inside a resolved
 * region, images included. */
double gn_region_sphere_volume(const gn_region *r, const double x[3], double a);
/* The fraction in [0, 1] of the segment from x - l to x inside a resolved
 * region, images included. */
double gn_region_segment(const gn_region *r, const double x[3],
                         const double l[3]);

/* "volume", "centre" (also "center") <-> gn_region_weight. */
int gn_region_weight_parse(const char *name, gn_region_weight *w);
const char *gn_region_weight_name(gn_region_weight w);

#ifdef __cplusplus
}
#endif
#endif /* GN_REGION_H */
