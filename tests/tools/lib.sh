# lib.sh -- TAP helpers for the shell tests of the granum subcommands.
# Source it: . "$top_srcdir/tests/tools/lib.sh"
# Environment (set by make check): GRANUM, top_srcdir, top_builddir.
: "${GRANUM:?run through make check}"
: "${top_srcdir:?run through make check}"
tap_n=0
tap_fail=0
TMPD=$(mktemp -d "${TMPDIR:-/tmp}/granum-test.XXXXXX")
trap 'rm -rf "$TMPD"' EXIT
# a test killed by a signal (make check interrupted, a CI run stopped) ends
# through exit, so that the EXIT trap removes TMPD: dash runs no EXIT trap
# on a signal, and killed runs left granum-test.* in /dev/shm
trap 'exit 129' HUP
trap 'exit 130' INT
trap 'exit 143' TERM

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
# first FILE: sets $first to the first line of FILE ("" when FILE is
# empty), as $(head -n 1 FILE) would, with the shell's read (no process)
first() {
  first=""
  IFS= read -r first <"$1" || :
}
# last FILE: sets $last to the last line of FILE ("" when FILE is empty),
# as $(tail -n 1 FILE) would, with the shell's read (no process)
last() {
  last=""
  while IFS= read -r last_l || [ -n "$last_l" ]; do last=$last_l; done <"$1"
}
# has FILE PATTERN...: FILE has, for each PATTERN, a line that matches it
# as a shell pattern (case's rules: grep -q STRING is *STRING*, grep -q
# '^STRING' is STRING*; the patterns here hold no regular expression), with
# the shell's read (no process: the usage-error loops call it hundreds of
# times); nlines FILE PATTERN: sets $nlines to the number of lines of FILE
# that match PATTERN (grep -c's count)
has() {
  hs_f=$1; shift
  for hs_p in "$@"; do
    nlines "$hs_f" "$hs_p" 1
    [ "$nlines" -gt 0 ] || return 1
  done
}
nlines() { # nlines FILE PATTERN [MAX]: MAX, stop counting there
  nlines=0
  while IFS= read -r nl_l || [ -n "$nl_l" ]; do
    # shellcheck disable=SC2254
    case $nl_l in $2) nlines=$((nlines + 1)); [ "$nlines" = "${3-}" ] && break ;; esac
  done <"$1"
}
# oneline FILE STRING: FILE holds exactly one line, and it contains STRING
# (shell builtins only: the damaged-file loops call it a thousand times)
oneline() {
  { IFS= read -r ol_1 && ! IFS= read -r ol_2 && [ -z "$ol_2" ]; } <"$1" || return 1
  case $ol_1 in *"$2"*) return 0 ;; esac
  return 1
}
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
  nc_table "$1" 0 "$2" && return 0 || [ $? = 3 ] || return 1
  awk -F'\t' -v name="$1" '
    /^#/ || NF == 0 { next }
    !hdr { for (i = 1; i <= NF; i++) if ($i == name) c = i; hdr = 1;
           if (!c) { print "no column " name > "/dev/stderr"; exit 1 } next }
    { print $c }' "$2"
}
# value NAME ROW FILE: the value in row ROW (1-based) of the named column
# (column's rule, in one process: a test looks up hundreds of values)
value() {
  case $2 in "" | *[!0-9]* | 0) ;; *) nc_table "$1" "$2" "$3" && return 0 || [ $? = 3 ] || return 1 ;; esac
  awk -F'\t' -v name="$1" -v row="$2" '
    /^#/ || NF == 0 { next }
    !hdr { for (i = 1; i <= NF; i++) if ($i == name) c = i; hdr = 1;
           if (!c) { print "no column " name > "/dev/stderr"; exit 1 } next }
    ++n == row { print $c; exit }' "$3"
}
# (column and value ask the numcheck server first, below: numcheck.c's
# table, the same rule; status 3 when it leaves the file to awk -- one not
# ASCII, over 4 MB, not a regular file -- or a NAME with a backslash, which
# awk's -v would have read as an escape)
nc_table() {
  case $nc_on$1$2$3 in 0* | *\\* | *"$nc_nl"*) return 3 ;; esac
  [ -f "$3" ] || return 3
  nc_ask table "$1" "$2" "$3"
  case $? in 0) return 0 ;; 1) return 1 ;; esac
  return 3
}
# table_values FILE: reads the granum table FILE once (column's rule: the
# header is the first line neither '#' nor empty, the rows the other such
# lines) for tv; tv NAME ROW: sets $tv to what `value NAME ROW FILE` prints
# ("" when there is no such column or row), without a process -- for a
# test that looks up many values of one table that does not change
table_values() {
  tv_file=$1
  # the values of an earlier table are unset first: a column or row the
  # new table lacks must give "", not the old table's value
  # shellcheck disable=SC2086
  [ -z "${tv_names-}" ] || unset $tv_names
  eval "$(awk -F'\t' '
    /^#/ || NF == 0 { next }
    !hdr { for (i = 1; i <= NF; i++) if ($i ~ /^[A-Za-z_][A-Za-z0-9_]*$/) c[$i] = i
           hdr = 1; for (k in c) name[c[k]] = k; next }
    { n++; for (i in name) { v = $i; gsub(/\047/, "\047\\\047\047", v)
        printf "tv_%s_%d=\047%s\047\n", name[i], n, v; l = l " tv_" name[i] "_" n } }
    END { printf "tv_names=\047%s\047\n", l }' "$1")"
}
tv() {
  case $1$2 in
    *[!A-Za-z0-9_]* | "") tv=$(value "$1" "$2" "$tv_file") ;; # not a shell name
    *) eval "tv=\${tv_$1_$2-}" ;;
  esac
}
# columns_missing FILE NAME...: prints " NAME" for each NAME that is not a
# column of the granum table FILE (column's rule: its header line, the
# first line that is neither '#' nor empty), all in one process
columns_missing() {
  cm_f=$1; shift
  printf '%s\n' "$@" | awk -F'\t' -v file="$cm_f" '
    BEGIN { while ((getline l < file) > 0) { if (l ~ /^#/ || l == "") continue
              n = split(l, h, "\t"); for (i = 1; i <= n; i++) have[h[i]] = 1; break } }
    !($0 in have) { printf " %s", $0 }'
}
# words_missing [-i] FILE WORD...: prints " WORD" for each WORD that FILE
# does not hold as a whole word -- grep -w's rule: an occurrence neither
# preceded nor followed by a letter, digit or underscore; -i: any case
# (grep -iw) -- all WORDs in one process instead of a grep each
words_missing() {
  wm_i=0
  [ "$1" = -i ] && { wm_i=1; shift; }
  wm_f=$1; shift
  printf '%s\n' "$@" | awk -v ci="$wm_i" -v file="$wm_f" '
    BEGIN { while ((getline l < file) > 0) t[++n] = ci ? tolower(l) : l }
    function found(w,  k, s, p, b, a) {
      for (k = 1; k <= n; k++) {
        s = t[k]; b = ""
        while ((p = index(s, w)) > 0) {
          if (p > 1) b = substr(s, p - 1, 1)
          a = substr(s, p + length(w), 1)
          if (b !~ /[A-Za-z0-9_]/ && a !~ /[A-Za-z0-9_]/) return 1
          b = substr(s, p, 1); s = substr(s, p + 1)
        }
      }
      return 0 }
    $0 != "" && !found(ci ? tolower($0) : $0) { printf " %s", $0 }'
}
# Numeric checks (tests/tools/numcheck.c): status 0 when true, 1 when false,
# 2 when a value is not a finite decimal number -- NaN, Inf, empty and
# non-numeric values never pass.
NUMCHECK=${NUMCHECK:-${top_builddir:?run through make check}/tests/tools/numcheck}
# The checks go to one `numcheck serve` per test, started here (a fork
# and exec cost ~2.5 ms of CPU here, and make check made ~840 of them):
# numchk OP ARG... writes the request on fd 8 and reads the messages (echoed
# on stderr) and the status from fd 9 (nc_ask) -- the same code decides, with the
# same status and messages as `numcheck OP ARG...`, which it runs instead
# when an argument holds a newline (the protocol's separator) or the server
# is not there.  The server runs outside the shell's jobs (a bare `wait`
# does not wait for it) and ends when the last holder of fd 8 exits.  A
# request holds the lock on fd 7 (a FIFO holding one empty line: read to
# take it, written back to give it) from its request to its status, so
# that checks made at once by two processes of a test (a background job,
# the two sides of a pipeline) take turns: without it each read a part of
# the other's answer and both waited for theirs forever.  A server gone
# (killed) fails the next request's write: that check and the later ones
# go to numcheck itself.
nc_on=0
if mkfifo "$TMPD/nc.in" "$TMPD/nc.out" "$TMPD/nc.lock" 2>/dev/null; then
  ("$NUMCHECK" serve <"$TMPD/nc.in" >"$TMPD/nc.out" 2>/dev/null &)
  exec 8>"$TMPD/nc.in" 9<"$TMPD/nc.out" 7<>"$TMPD/nc.lock" && nc_on=1 \
    && echo >&7
fi
nc_nl='
'
numchk() {
  case $nc_on$* in 1*"$nc_nl"* | 0*) "$NUMCHECK" "$@"; return ;; esac
  nc_ask "$@"
  nc_s=$?
  [ "$nc_s" != 4 ] || { "$NUMCHECK" "$@"; return; }
  return "$nc_s"
}
# nc_ask ARG...: one request; the answer's lines: "|TEXT" TEXT on stdout,
# "status S ARGS" the end (ARGS the request's, TAB-separated: an answer
# left behind by a client killed while it read is skipped), the others on
# stderr, all written once the status has come; the status S, 4 when the
# server is gone
nc_ask() {
  if [ -n "${IFS+x}" ]; then nc_oifs=$IFS; IFS='	'; nc_tok="$*"; IFS=$nc_oifs
  else IFS='	'; nc_tok="$*"; unset IFS; fi
  read -r nc_l <&7 # the lock
  # a server gone: the write fails (SIGPIPE ignored for it alone), which
  # gives the lock back and the check to numcheck itself (not the death of
  # a subshell holding the lock, which left the others waiting)
  trap '' PIPE
  if ! printf '%s\n' "$#" "$@" >&8 2>/dev/null; then
    trap - PIPE; echo >&7; nc_on=0; return 4
  fi
  trap - PIPE
  nc_err='' nc_out=''
  while IFS= read -r nc_l <&9; do
    case $nc_l in
      "status "*)
        nc_r=${nc_l#status }; nc_s=${nc_r%% *}
        if [ "$nc_r" = "$nc_s $nc_tok" ]; then
          echo >&7
          [ -z "$nc_err" ] || printf '%s' "$nc_err" >&2
          [ -z "$nc_out" ] || printf '%s' "$nc_out"
          return "$nc_s"
        fi
        nc_err='' nc_out='' ;; # another request's
      "|"*) nc_out=$nc_out${nc_l#|}$nc_nl ;;
      *) nc_err=$nc_err$nc_l$nc_nl ;;
    esac
  done
  echo >&7
  nc_on=0 # the server is gone (it never should): by itself from now on
  return 4
}
# grep: `grep -q[FEvix] [-e] PATTERN FILE...` (FILEs regular files, no newline in a name; x
# only with F), ~650 of make check's 1217 greps, is decided by the server
# (numcheck.c's grepq: glibc's regcomp, ASCII text only); any other form,
# or one the server leaves to grep (status 3: a byte not ASCII, a NUL, an
# empty or refused expression, a file over 4 MB), runs grep itself.
# GN_GREP_VERIFY=FILE: both decide each such grep, and where they differ a
# line is appended to FILE (grep's status is the one used).
grep() {
  gq_f='' gq_p='' gq_e='' gq_dd=''
  while [ $# -gt 0 ]; do
    case $1 in
      --) gq_dd=1; shift; break ;;
      -e) [ -z "$gq_e" ] && [ $# -ge 2 ] || break
          gq_p=$2 gq_e=1; shift 2 ;;
      -*[!qFEvix]* | -) break ;;
      -?*) gq_f=$gq_f${1#-}; shift ;;
      *) break ;;
    esac
  done
  case $gq_dd$gq_e${1-} in
    -*) # an option not decided here (or a second -e): grep with them all
      if [ -n "$gq_e" ]; then command grep ${gq_f:+"-$gq_f"} -e "$gq_p" "$@"
      else command grep ${gq_f:+"-$gq_f"} "$@"; fi
      return ;;
  esac
  if [ -z "$gq_e" ]; then
    [ $# -gt 0 ] || { command grep ${gq_f:+"-$gq_f"} ${gq_dd:+--}; return; }
    gq_p=$1; shift
  fi
  gq_ok=$nc_on$#
  case $gq_f in *q*) ;; *) gq_ok=0 ;; esac
  case $gq_p in *"$nc_nl"*) gq_ok=0 ;; esac
  for gq_a; do # (a newline in a name: the protocol's separator)
    case $gq_a in -* | *"$nc_nl"*) gq_ok=0 ;; esac
    [ -f "$gq_a" ] || gq_ok=0
  done
  case $gq_ok in
    1[1-9]*)
      nc_ask grepq "$gq_f" "$gq_p" "$@"; gq_st=$?
      case $gq_st in 0 | 1) ;; *) gq_st=3 ;; esac
      if [ "$gq_st" != 3 ] && [ -z "${GN_GREP_VERIFY-}" ]; then return "$gq_st"; fi ;;
    *) gq_st=3 ;;
  esac
  command grep ${gq_f:+"-$gq_f"} -e "$gq_p" -- "$@"; gq_g=$?
  [ "$gq_st" = 3 ] || [ "$gq_st" = "$gq_g" ] \
    || printf '%s\n' "grep -$gq_f -e '$gq_p' $*: server $gq_st, grep $gq_g" >>"$GN_GREP_VERIFY"
  return "$gq_g"
}

# near A B RELTOL: |A-B| <= RELTOL*max(|B|,1e-300)
near() { numchk near "$@"; }
# near_abs A B TOL: |A-B| <= TOL
near_abs() { numchk abs "$@"; }
# lt A B, le A B, gt A B, ge A B: A < B, A <= B, A > B, A >= B
lt() { numchk lt "$@"; }
le() { numchk le "$@"; }
gt() { numchk gt "$@"; }
ge() { numchk ge "$@"; }
# finite A...: every A is a finite number
finite() { numchk finite "$@"; }
# near_rows RELTOL ABSTOL <PAIRS: at least one line, each "A B" (blank-
# separated) with |A-B| <= RELTOL*|B| + ABSTOL
near_rows() { "$NUMCHECK" rows "$@"; }

# ---- hand-made native snapshots (granum-dump(5)) shared by the tests -------
# snap3 STEP: three spheres in a row in a periodic box of 4, radius 0.5 at
# distance 1 (spheres 1-2 and 2-3 touch: two contacts, forces -1 along x)
snap3() {
  printf 'ITEM: TIMESTEP\n%s\nITEM: BOX pp pp pp\n0 4\n0 4\n0 4\nITEM: PARTICLES 3 id x y z radius\n1 1 2 2 0.5\n2 2 2 2 0.5\n3 3 2 2 0.5\nITEM: CONTACTS 2 id1 id2 fx fy fz\n1 2 -1 0 0\n2 3 -1 0 0\n' "$1"
}
# Finite inputs whose values overflow a double (issue 9):
# ov_stress STEP: forces 1e100 on a box of 1e-104 (stresses ~ f l / V
# > 1e308; the number density 2/1e-312 as well)
ov_stress() {
  printf 'ITEM: TIMESTEP\n%s\nITEM: BOX pp pp pp\n0 1e-104\n0 1e-104\n0 1e-104\nITEM: PARTICLES 2 id x y z radius\n1 0 0 0 3e-105\n2 5e-105 0 0 3e-105\nITEM: CONTACTS 1 id1 id2 fx fy fz\n1 2 1e100 1e100 1e100\n' "$1"
}
# ov_fabric STEP: radii 1e100 in a box of 1e-100 (volume fractions ~ 1e600)
ov_fabric() {
  printf 'ITEM: TIMESTEP\n%s\nITEM: BOX pp pp pp\n0 1e-100\n0 1e-100\n0 1e-100\nITEM: PARTICLES 3 id x y z radius\n1 0 0 0 1e100\n2 5e-101 0 0 1e100\n3 0 5e-101 0 1e99\nITEM: CONTACTS 2 id1 id2 fx fy fz\n1 2 1e100 1e100 1e100\n1 3 1 2 3\n' "$1"
}
# ov_cancel STEP: two contacts whose f l terms overflow in both signs (fx
# +-1.5e308 on branches of x length 1.5: f l > 1.8e308): the stress sum is
# inf - inf = nan, which must be taken for an overflow, never for a
# documented missing value
ov_cancel() {
  printf 'ITEM: TIMESTEP\n%s\nITEM: BOX pp pp pp\n0 4\n0 4\n0 4\nITEM: PARTICLES 3 id x y z radius mass vx vy vz\n1 1 1 1 0.8 1 0 0 0\n2 2.5 1 1 0.8 1 0 0 0\n3 2.5 2 1 0.8 1 0 0 0\nITEM: CONTACTS 2 id1 id2 fx fy fz\n1 2 1.5e308 0 0\n1 3 -1.5e308 0 0\n' "$1"
}
# overflow_dumps: a good snapshot (step 0) followed by one that overflows
# (step 1): $TMPD/ov.dump (stresses), $TMPD/ov2.dump (volume fractions)
overflow_dumps() {
  { snap3 0; ov_stress 1; } >"$TMPD/ov.dump"
  { snap3 0; ov_fabric 1; } >"$TMPD/ov2.dump"
}
# ovcheck NAME PATTERN, after `run` on one of them: exit 3, the error naming
# step 1 and an overflow, no inf in the output, its last line
# '# incomplete:', PATTERN (the first snapshot's rows) found and no block or
# item of step 1 (the tools' overflow rule, cli_rows_end; before issue 9,
# inf was printed as a number with exit 0)
ovcheck() {
  [ $rc -eq 3 ] && grep -q "step 1: .* overflows the range of a double" "$TMPD/err" \
    && ! grep -v '^#' "$TMPD/out" | grep -qi inf && tail -n 1 "$TMPD/out" | grep -q '^# incomplete:' \
    && grep -q -e "$2" "$TMPD/out" && ! grep -q '^# block: step 1$' "$TMPD/out"
  ok $? "$1: exit 3 naming step 1, the first snapshot's rows only, no inf ($(cat "$TMPD/err"))"
}
