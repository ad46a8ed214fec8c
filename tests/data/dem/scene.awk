# scene.awk -- 27 spheres of diameter d, density rho near the sites of a
# simple cubic lattice of spacing 1 in a periodic box of 3 (overlapping by
# about d - 1), random displacements (0.05) and velocities (0.5) from awk's
# srand(seed) (with dw > 0 the diameters uniform in d (1 +- dw), drawn
# after the rest): writes the same scene as scene.dump (granum native) and
# scene.data (LAMMPS read_data, atom_style sphere) for dem-lammps.sh.
# With tilts xy, xz, yz (awk -v; default 0) the box is LAMMPS's restricted
# triclinic box of edges (3, 0, 0), (xy, 3, 0), (xz, yz, 3): each site and
# displacement s is placed at x = s_x + xy s_y/3 + xz s_z/3, y = s_y + yz
# s_z/3, z = s_z (the lattice sheared with the box).
BEGIN { srand(seed); pi = atan2(0, -1); n = 0
  for (k = 0; k < 3; k++) for (j = 0; j < 3; j++) for (i = 0; i < 3; i++) {
    n++; x[n] = i + 0.5 + 0.05 * (2 * rand() - 1); y[n] = j + 0.5 + 0.05 * (2 * rand() - 1)
    z[n] = k + 0.5 + 0.05 * (2 * rand() - 1)
    vx[n] = 0.5 * (2 * rand() - 1); vy[n] = 0.5 * (2 * rand() - 1); vz[n] = 0.5 * (2 * rand() - 1) }
  for (p = 1; p <= n; p++) dd[p] = dw > 0 ? d * (1 + dw * (2 * rand() - 1)) : d
  tilt = xy != 0 || xz != 0 || yz != 0
  for (p = 1; p <= n; p++) { x[p] += xy * y[p] / 3 + xz * z[p] / 3; y[p] += yz * z[p] / 3 }
  # native dump
  f = "scene.dump"
  print "ITEM: FORMAT granum 1" > f; print "ITEM: TIMESTEP" > f; print 0 > f
  print "ITEM: BOX pp pp pp" > f; for (a = 0; a < 3; a++) print "0 3" > f
  if (tilt) { print "ITEM: TILT xy xz yz" > f; printf "%.17g %.17g %.17g\n", xy, xz, yz > f }
  printf "ITEM: PARTICLES %d id x y z radius vx vy vz\n", n > f
  for (p = 1; p <= n; p++) printf "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p, x[p], y[p], z[p], dd[p] / 2, vx[p], vy[p], vz[p] > f
  print "ITEM: CONTACTS 0 id1 id2 fx fy fz" > f
  # LAMMPS data file
  g = "scene.data"
  print "scene for granum dem-lammps.sh\n" > g
  printf "%d atoms\n1 atom types\n\n0 3 xlo xhi\n0 3 ylo yhi\n0 3 zlo zhi\n", n > g
  if (tilt) printf "%.17g %.17g %.17g xy xz yz\n", xy, xz, yz > g
  printf "\nAtoms # sphere\n\n" > g
  for (p = 1; p <= n; p++) printf "%d 1 %.17g %.17g %.17g %.17g %.17g\n", p, dd[p], rho, x[p], y[p], z[p] > g
  printf "\nVelocities\n\n" > g
  for (p = 1; p <= n; p++) printf "%d %.17g %.17g %.17g 0 0 0\n", p, vx[p], vy[p], vz[p] > g
}
