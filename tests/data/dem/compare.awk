# compare.awk -- largest |difference| of positions (periodic), velocities
# and angular velocities between the last snapshot of a granum native dump
# (first file) and the last snapshot of a LAMMPS dump custom sorted by id
# (second file: id x y z vx vy vz omegax omegay omegaz).  Prints "dx dv dw".
# Positions are taken from each file's box lo (LAMMPS's fix deform keeps a
# box's centre, granum its lo = 0), modulo the LAMMPS box's edges: a tilted
# box (LAMMPS's BOX BOUNDS xy xz yz, whose lines are the bounding box: lo =
# lo_bound - min(0, xy, xz, xy + xz) along x, - min(0, yz) along y) by its
# edges C, B, A in turn (z, then y, then x).
# Missing angular velocities (frictionless granum dumps) count as 0.  A value
# that is not a finite decimal number (nan, inf, a missing field or particle)
# makes it print "nan nan nan": awk's comparisons cannot be trusted with NaN
# (mawk takes NaN <= x as true).
function num(x) { return x ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/ }
function chk(x) { if (!num(x)) bad = 1; return x }
FNR == 1 { file++ }
file == 1 && /^ITEM: BOX/ { gb = 3; next }
file == 1 && gb > 0 { glo[4 - gb] = chk($1); gb--; next }
file == 2 && /^ITEM: BOX BOUNDS/ { lb = 3; tri = / xy xz yz/; next }
file == 2 && lb > 0 { a = 4 - lb; llo[a] = chk($1); lhi[a] = chk($2); tl[a] = tri ? chk($3) : 0; lb--
  if (lb == 0) { if (tri) { xy = tl[1]; xz = tl[2]; yz = tl[3]
      llo[1] -= mn(mn(0, xy), mn(xz, xy + xz)); lhi[1] -= mx2(mx2(0, xy), mx2(xz, xy + xz))
      llo[2] -= mn(0, yz); lhi[2] -= mx2(0, yz) } else xy = xz = yz = 0
    for (a = 1; a <= 3; a++) per_[a] = lhi[a] - llo[a] }
  next }
file == 1 && /^ITEM: PARTICLES/ { delete col; for (i = 4; i <= NF; i++) col[$i] = i - 3; inp = 1; next }
file == 1 && /^ITEM:/ { inp = 0; next }
file == 1 && inp { id = $1; gx[id] = chk($col["x"]) - glo[1]; gy[id] = chk($col["y"]) - glo[2]; gz[id] = chk($col["z"]) - glo[3]
  gv[id, 1] = chk($col["vx"]); gv[id, 2] = chk($col["vy"]); gv[id, 3] = chk($col["vz"])
  for (a = 1; a <= 3; a++) go[id, a] = 0
  if ("omegax" in col) { go[id, 1] = chk($col["omegax"]); go[id, 2] = chk($col["omegay"]); go[id, 3] = chk($col["omegaz"]) } }
file == 2 && /^ITEM: ATOMS/ { la = 1; dx = dv = dw = 0; next }
file == 2 && /^ITEM:/ { la = 0; next }
file == 2 && la { id = $1; for (i = 2; i <= 10; i++) chk($i); if (!(id in gx)) bad = 1
  ex = $2 - llo[1] - gx[id]; ey = $3 - llo[2] - gy[id]; ez = $4 - llo[3] - gz[id]
  while (ez > per_[3] / 2) { ez -= per_[3]; ey -= yz; ex -= xz }
  while (ez < -per_[3] / 2) { ez += per_[3]; ey += yz; ex += xz }
  while (ey > per_[2] / 2) { ey -= per_[2]; ex -= xy }
  while (ey < -per_[2] / 2) { ey += per_[2]; ex += xy }
  mx(per(ex, per_[1])); mx(ey); mx(ez)
  for (a = 1; a <= 3; a++) { mv($(4 + a) - gv[id, a]); mo($(7 + a) - go[id, a]) } }
function per(d, L) { while (d > L / 2) d -= L; while (d < -L / 2) d += L; return d }
function mn(a, b) { return a < b ? a : b }
function mx2(a, b) { return a > b ? a : b }
function ab(d) { return d < 0 ? -d : d }
function mx(d) { if (ab(d) > dx) dx = ab(d) }
function mv(d) { if (ab(d) > dv) dv = ab(d) }
function mo(d) { if (ab(d) > dw) dw = ab(d) }
END { if (bad) print "nan nan nan"; else printf "%.3g %.3g %.3g\n", dx, dv, dw }
