/* box_impl.h -- private: the minimum image of gn_box_min_image (box.c) as
 * a static inline, for the loops that take one per contact (gn_state's
 * branch vectors from the centres, the same bits as the readers store:
 * gn_io_reader_opts.omit_branch). */
#ifndef GN_BOX_IMPL_H
#define GN_BOX_IMPL_H

#include <math.h>

#include <granum/gn_box.h>

/* The image count nearbyint(d / L) (L > 0).  Within half an edge it is a
 * zero with the sign of d -- what the division and nearbyint give there
 * (|d / L| <= 1/2 rounds to 0, ties to even), without either: the dump
 * readers take one minimum image per contact. */
static inline double
gni_box_image(double d, double L)
{
  if (2.0 * fabs(d) <= L) /* exact (2|d| overflows to inf: not taken) */
    return copysign(0.0, d);
  return nearbyint(d / L);
}

/* d = a - bb reduced to the minimum image (gn_box.h, gn_box_min_image) */
static inline void
gni_box_min_image(const gn_box *b, const double a[3], const double bb[3],
                  double d[3])
{
  double L[3];
  for (int k = 0; k < 3; k++) {
    d[k] = a[k] - bb[k];
    L[k] = b->hi[k] - b->lo[k];
  }
  /* triclinic: edge vectors A=(Lx,0,0), B=(xy,Ly,0), C=(xz,yz,Lz); reduce
   * along z, then y, then x, as LAMMPS's minimum_image does */
  if (b->periodic[2] && L[2] > 0) {
    double n = gni_box_image(d[2], L[2]);
    d[2] -= n * L[2];
    d[1] -= n * b->yz;
    d[0] -= n * b->xz;
  }
  if (b->periodic[1] && L[1] > 0) {
    double n = gni_box_image(d[1], L[1]);
    d[1] -= n * L[1];
    d[0] -= n * b->xy;
  }
  if (b->periodic[0] && L[0] > 0) {
    double n = gni_box_image(d[0], L[0]);
    d[0] -= n * L[0];
  }
}

#endif /* GN_BOX_IMPL_H */
