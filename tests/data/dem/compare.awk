# compare.awk -- largest |difference| of positions (periodic), velocities
# and angular velocities between the last snapshot of a granum native dump
# (first file) and the last snapshot of a LAMMPS dump custom sorted by id
# (second file: id x y z vx vy vz omegax omegay omegaz).  Prints "dx dv dw".
# Positions are taken from each file's box lo (LAMMPS's fix deform keeps a
# box's centre, granum its lo = 0), modulo the LAMMPS box's lengths.
# Missing angular velocities (frictionless granum dumps) count as 0.  A value
# that is not a finite decimal number (nan, inf, a missing field or particle)
# makes it print "nan nan nan": awk's comparisons cannot be trusted with NaN
# (mawk takes NaN <= x as true).
function num(x) { return x ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/ }
function chk(x) { if (!num(x)) bad = 1; return x }
FNR == 1 { file++ }
file == 1 && /^ITEM: BOX/ { gb = 3; next }
file == 1 && gb > 0 { glo[4 - gb] = chk($1); gb--; next }
file == 2 && /^ITEM: BOX BOUNDS/ { lb = 3; next }
file == 2 && lb > 0 { llo[4 - lb] = chk($1); per_[4 - lb] = chk($2) - $1; lb--; next }
file == 1 && /^ITEM: PARTICLES/ { delete col; for (i = 4; i <= NF; i++) col[$i] = i - 3; inp = 1; next }
file == 1 && /^ITEM:/ { inp = 0; next }
file == 1 && inp { id = $1; gx[id] = chk($col["x"]) - glo[1]; gy[id] = chk($col["y"]) - glo[2]; gz[id] = chk($col["z"]) - glo[3]
  gv[id, 1] = chk($col["vx"]); gv[id, 2] = chk($col["vy"]); gv[id, 3] = chk($col["vz"])
  for (a = 1; a <= 3; a++) go[id, a] = 0
  if ("omegax" in col) { go[id, 1] = chk($col["omegax"]); go[id, 2] = chk($col["omegay"]); go[id, 3] = chk($col["omegaz"]) } }
file == 2 && /^ITEM: ATOMS/ { la = 1; dx = dv = dw = 0; next }
file == 2 && /^ITEM:/ { la = 0; next }
file == 2 && la { id = $1; for (i = 2; i <= 10; i++) chk($i); if (!(id in gx)) bad = 1
  mx(per($2 - llo[1] - gx[id], per_[1])); mx(per($3 - llo[2] - gy[id], per_[2]))
  mx(per($4 - llo[3] - gz[id], per_[3]))
  for (a = 1; a <= 3; a++) { mv($(4 + a) - gv[id, a]); mo($(7 + a) - go[id, a]) } }
function per(d, L) { while (d > L / 2) d -= L; while (d < -L / 2) d += L; return d }
function ab(d) { return d < 0 ? -d : d }
function mx(d) { if (ab(d) > dx) dx = ab(d) }
function mv(d) { if (ab(d) > dv) dv = ab(d) }
function mo(d) { if (ab(d) > dw) dw = ab(d) }
END { if (bad) print "nan nan nan"; else printf "%.3g %.3g %.3g\n", dx, dv, dw }
