# state-ref.awk -- awk -f state-ref.awk REF GOT: every column of the
# reference table REF (tests/gen/state-random.py) against the column of the
# same name in GOT (a granum state table), row by row.  Exits 1 when a value
# is off, printing each; else prints the count and the largest difference.
# Tolerances: counts and flags exactly; nan only for nan; anything else that
# is not a finite decimal number (-nan, inf, empty) is off; angles 1e-9
# degrees absolute (eigenvectors of well separated eigenvalues); shape
# factors 1e-10 (a ratio of deviator eigenvalues); everything else 1e-12
# relative to max(|ref|, scale), where the scale of a stress component is
# |p| (an off-diagonal component near 0 is measured against the pressure)
# and that of a fabric component 1 (tr F = 1).
function tol(c) {
  if (c ~ /^(step|N|contacts|walls|open|M|N4|M4|flags)$/) return "exact"
  if (c ~ /theta/) return 1e-9          # degrees, absolute
  if (c ~ /shape/) return 1e-10         # a ratio of deviator eigenvalues
  return 1e-12
}
function num(x) {  # a finite decimal number (not "-nan", "inf", "" or "1e")
  return x ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/
}
function scale(c, row) {  # the size a component is measured against
  if (c ~ /^(s|a)(xx|yy|zz|xy|xz|yz)(_[sw])?$/ || c ~ /^(p_[sw]|sigdev|sqdev|sdevstar|s[123]|sd[123]|pkin)$/)
    return r[row, "p"] < 0 ? -r[row, "p"] : r[row, "p"]
  if (c ~ /^F/) return 1
  return 0
}
/^#/ || NF == 0 { next }
FILENAME == ARGV[1] {
  if (!rh) { for (i = 1; i <= NF; i++) rn[i] = $i; rnf = NF; rh = 1; next }
  nr++; for (i = 1; i <= NF; i++) r[nr, rn[i]] = $i; next
}
{
  if (!gh) { for (i = 1; i <= NF; i++) gn[i] = $i; gnf = NF; gh = 1; next }
  ng++; for (i = 1; i <= NF; i++) g[ng, gn[i]] = $i
}
END {
  bad = 0; n = 0
  if (ng != nr) { printf "rows: %d in granum, %d in the reference\n", ng, nr; exit 1 }
  for (k = 1; k <= nr; k++) for (i = 1; i <= rnf; i++) {
    c = rn[i]; n++
    if (!((k, c) in g)) { printf "no column %s\n", c; bad++; continue }
    a = g[k, c]; b = r[k, c]
    if (b == "nan" || a == "nan") { if (a != b) { printf "row %d %s: %s vs %s\n", k, c, a, b; bad++ } continue }
    if (!num(a) || !num(b)) { printf "row %d %s: '%s' vs '%s' (not numbers)\n", k, c, a, b; bad++; continue }
    t = tol(c)
    if (t == "exact") { if (a + 0 != b + 0) { printf "row %d %s: %s vs %s\n", k, c, a, b; bad++ } continue }
    d = a - b; if (d < 0) d = -d
    m = b < 0 ? -b : b; s = scale(c, k); if (s > m) m = s
    if (c ~ /theta/) m = 1
    if (d > t * m) { printf "row %d %s: %s vs %s (|d| = %g > %g)\n", k, c, a, b, d, t * m; bad++ }
    if (d / (m > 0 ? m : 1) > worst) { worst = d / (m > 0 ? m : 1); wc = c }
  }
  printf "%d values compared, %d outside the tolerance; largest scaled difference %g (%s)\n", n, bad, worst, wc
  exit bad != 0
}
