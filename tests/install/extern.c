/* extern.c -- a program outside the tree, built by .ci/run against an
 * installed granum with `pkg-config --cflags --libs granum` (the prefix
 * install check).  Eq. 7's uniform distribution with <r> = 1, w = 2 is
 * uniform on [2/3, 4/3], so <r^2> = (b^3 - a^3) / (3 (b - a)) = 28/27 in
 * closed form; the library must give it, and say what an error code means.
 * Exit 0 when both hold. */
#include <granum/granum.h>

#include <math.h>
#include <stdio.h>

int
main(void)
{
  gn_poly_dist d;
  int st = gn_poly_uniform(&d, 1.0, 2.0);
  if (st != GN_OK) {
    fprintf(stderr, "extern: gn_poly_uniform: %s\n", gn_strerror(st));
    return 1;
  }
  double r2 = gn_poly_moment(&d, 2.0);
  double ref = 28.0 / 27.0;
  printf("<r^2> = %.17g (closed form 28/27 = %.17g)\n", r2, ref);
  if (!(fabs(r2 - ref) <= 1e-14 * ref))
    return 1;
  const char *msg = gn_strerror(GN_EDOM);
  printf("GN_EDOM: %s\n", msg ? msg : "(null)");
  return msg && msg[0] ? 0 : 1;
}
