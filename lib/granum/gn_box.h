/* gn_box.h -- the simulation box of a snapshot: an orthogonal or
 * triclinic (LAMMPS convention) box, periodic along any of x, y, z.
 *
 * The box spans lo..hi along each axis; a triclinic box has the edge
 * vectors A = (Lx, 0, 0), B = (xy, Ly, 0), C = (xz, yz, Lz) with
 * L = hi - lo (LAMMPS's "restricted triclinic" form).
 */
#ifndef GN_BOX_H
#define GN_BOX_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  double lo[3], hi[3]; /* bounds of the (un-tilted) box */
  double xy, xz, yz;   /* tilt factors of a triclinic box (LAMMPS); 0 else */
  int periodic[3];     /* 1 when periodic along x, y, z */
} gn_box;

/* Box volume (triclinic: the product of the edge lengths, tilt does not
 * change the volume). */
double gn_box_volume(const gn_box *b);
/* Minimum-image difference d = a - b along the periodic directions
 * (orthogonal and triclinic boxes). */
void gn_box_min_image(const gn_box *b, const double a[3], const double bb[3],
                      double d[3]);

#ifdef __cplusplus
}
#endif
#endif /* GN_BOX_H */
