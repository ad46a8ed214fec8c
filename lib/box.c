/* box.c -- the simulation box (gn_box.h). */
#include <config.h>

#include <math.h>

#include <granum/gn_box.h>

#include "core/box_impl.h"

double
gn_box_volume(const gn_box *b)
{
  return (b->hi[0] - b->lo[0]) * (b->hi[1] - b->lo[1]) * (b->hi[2] - b->lo[2]);
}

void
gn_box_min_image(const gn_box *b, const double a[3], const double bb[3],
                 double d[3])
{
  gni_box_min_image(b, a, bb, d);
}
