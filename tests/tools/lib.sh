# lib.sh -- TAP helpers for the shell tests of the granum subcommands.
# Source it: . "$top_srcdir/tests/tools/lib.sh"
# Environment (set by make check): GRANUM, top_srcdir, top_builddir.
: "${GRANUM:?run through make check}"
: "${top_srcdir:?run through make check}"
tap_n=0
tap_fail=0
TMPD=$(mktemp -d "${TMPDIR:-/tmp}/granum-test.XXXXXX")
trap 'rm -rf "$TMPD"' EXIT

ok() { # ok CONDITION-STATUS NAME
  tap_n=$((tap_n + 1))
  if [ "$1" -eq 0 ]; then echo "ok $tap_n - $2"; else
    echo "not ok $tap_n - $2"; tap_fail=$((tap_fail + 1)); fi
}
# run CMD...: runs it, keeps stdout in $TMPD/out, stderr in $TMPD/err, status in $rc
run() {
  "$@" >"$TMPD/out" 2>"$TMPD/err"
  rc=$?
}
diag() { sed 's/^/# /' "$@"; }
# peer CMD...: runs a peer program (LAMMPS, LIGGGHTS); its stderr goes to
# $TMPD/peer.err and is shown as TAP diagnostics when it fails.  A failed
# run is tried once more: Open MPI's singleton start-up (Debian's lmp is an
# MPI build) has been seen to fail before the program starts on a heavily
# loaded machine; a second failure is reported.
peer() {
  "$@" 2>"$TMPD/peer.err" && return 0
  echo "# peer failed ($*), status $?; its stderr:"; diag "$TMPD/peer.err"
  "$@" 2>"$TMPD/peer.err" && return 0
  peer_rc=$?; diag "$TMPD/peer.err"; return $peer_rc
}
skip() { tap_n=$((tap_n + 1)); echo "ok $tap_n # SKIP $1"; }
done_testing() { echo "1..$tap_n"; [ "$tap_fail" -eq 0 ]; }
# column NAME FILE: prints the values of the named column of a granum table
column() {
  awk -F'\t' -v name="$1" '
    /^#/ || NF == 0 { next }
    !hdr { for (i = 1; i <= NF; i++) if ($i == name) c = i; hdr = 1;
           if (!c) { print "no column " name > "/dev/stderr"; exit 1 } next }
    { print $c }' "$2"
}
# value NAME ROW FILE: the value in row ROW (1-based) of the named column
value() { column "$1" "$3" | sed -n "${2}p"; }
# Numeric checks (tests/tools/numcheck.c): status 0 when true, 1 when false,
# 2 when a value is not a finite decimal number -- NaN, Inf, empty and
# non-numeric values never pass.
NUMCHECK=${NUMCHECK:-${top_builddir:?run through make check}/tests/tools/numcheck}
# near A B RELTOL: |A-B| <= RELTOL*max(|B|,1e-300)
near() { "$NUMCHECK" near "$@"; }
# near_abs A B TOL: |A-B| <= TOL
near_abs() { "$NUMCHECK" abs "$@"; }
# lt A B, le A B, gt A B, ge A B: A < B, A <= B, A > B, A >= B
lt() { "$NUMCHECK" lt "$@"; }
le() { "$NUMCHECK" le "$@"; }
gt() { "$NUMCHECK" gt "$@"; }
ge() { "$NUMCHECK" ge "$@"; }
# finite A...: every A is a finite number
finite() { "$NUMCHECK" finite "$@"; }
# near_rows RELTOL ABSTOL <PAIRS: at least one line, each "A B" (blank-
# separated) with |A-B| <= RELTOL*|B| + ABSTOL
near_rows() { "$NUMCHECK" rows "$@"; }
