# dem-scene.awk -- the benchmark scene of bench-dem.sh from the last
# snapshot of a granum native dump of a cubic periodic box: replicated
# RX x RY x RZ times (a periodic packing's images are a packing of the
# larger box, with the same nu, contacts and stresses; R sets all three),
# the particles in a random order (seed), written as a native dump
# (particles only) to DUMP and as a LAMMPS data file (atom_style sphere:
# diameter, density; velocities and angular velocities) to DATA.  Usage:
#   awk -v RX=2 -v RY=2 -v RZ=3 -v seed=1 -v rho=2000 -v dump=F.dump -v data=F.data -f dem-scene.awk IN.dump
/^ITEM: BOX/ { getline bx; getline by; getline bz; next }
/^ITEM: PARTICLES/ {
  n = $3; delete c; for (i = 4; i <= NF; i++) c[$i] = i - 3; np = 0; inp = 1; next
}
/^ITEM:/ { inp = 0; next }
inp {
  np++; split($0, f, " ")
  x[np] = f[c["x"]]; y[np] = f[c["y"]]; z[np] = f[c["z"]]; r[np] = f[c["radius"]]
  vx[np] = f[c["vx"]]; vy[np] = f[c["vy"]]; vz[np] = f[c["vz"]]
  wx[np] = ("omegax" in c) ? f[c["omegax"]] : 0
  wy[np] = ("omegay" in c) ? f[c["omegay"]] : 0
  wz[np] = ("omegaz" in c) ? f[c["omegaz"]] : 0
}
END {
  if (RX == "") RX = R
  if (RY == "") RY = R
  if (RZ == "") RZ = R
  split(bx, X, " "); L = X[2] - X[1]
  N = n * RX * RY * RZ
  Q[1] = RX; Q[2] = RY; Q[3] = RZ
  for (k = 1; k <= N; k++) ord[k] = k
  srand(seed)
  for (k = N; k > 1; k--) { q = int(rand() * k) + 1; t = ord[k]; ord[k] = ord[q]; ord[q] = t }
  printf "ITEM: FORMAT granum 1\nITEM: TIMESTEP\n0\nITEM: TIME\n0\nITEM: BOX pp pp pp\n" >dump
  for (a = 1; a <= 3; a++) printf "0 %.17g\n", Q[a] * L >dump
  printf "ITEM: PARTICLES %d id x y z radius vx vy vz omegax omegay omegaz\n", N >dump
  printf "granum benchmark scene\n\n%d atoms\n1 atom types\n\n", N >data
  for (a = 1; a <= 3; a++) printf "0 %.17g %s\n", Q[a] * L, substr("xyz", a, 1) "lo " substr("xyz", a, 1) "hi" >data
  printf "\nAtoms # sphere\n\n" >data
  for (k = 1; k <= N; k++) {
    s = ord[k] - 1; p = s % n + 1; cell = int(s / n)
    ix = cell % RX; iy = int(cell / RX) % RY; iz = int(cell / (RX * RY))
    px[k] = x[p] + ix * L; py[k] = y[p] + iy * L; pz[k] = z[p] + iz * L; pp[k] = p
    printf "%d %.17g %.17g %.17g %s %s %s %s %s %s %s\n", k, px[k], py[k], pz[k], r[p], vx[p], vy[p], vz[p], wx[p], wy[p], wz[p] >dump
    printf "%d 1 %.17g %s %.17g %.17g %.17g\n", k, 2 * r[p], rho, px[k], py[k], pz[k] >data
  }
  printf "ITEM: CONTACTS 0 id1 id2 fx fy fz\n" >dump
  printf "\nVelocities\n\n" >data
  for (k = 1; k <= N; k++) { p = pp[k]; printf "%d %s %s %s %s %s %s\n", k, vx[p], vy[p], vz[p], wx[p], wy[p], wz[p] >data }
}
