#!/bin/sh
# symbols.sh -- libgranum.so exports exactly the functions its installed
# headers declare (lib/granum/*.h), both ways: no private helper leaks (the
# library links with -export-symbols-regex '^gn_'; private cross-file
# helpers are gni_*), and no declared function is missing.  And the
# library calls no libc function with hidden state (the thread-safety
# promise of gn_error.h): strtok, strerror, rand, localtime ...
. "$top_srcdir/tests/tools/lib.sh"
so=$(ls "$top_builddir"/lib/.libs/libgranum.so 2>/dev/null)
if [ -z "$so" ] || ! command -v nm >/dev/null 2>&1; then
  skip "no shared libgranum or no nm"
  done_testing
  exit $?
fi
nm -D --defined-only "$so" | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' |
  sed 's/@.*//' | grep -v '^_' | LC_ALL=C sort -u >"$TMPD/exported"
# every identifier gn_x followed by "(" in the headers: the declarations
# (and the functions named in comments, which must exist too)
cat "$top_srcdir"/lib/granum/*.h | grep -oE '\bgn_[A-Za-z0-9_]+\(' |
  sed 's/(//' | LC_ALL=C sort -u >"$TMPD/declared"
[ -s "$TMPD/exported" ] && [ -s "$TMPD/declared" ]
ok $? "nm and the headers list something ($(wc -l <"$TMPD/exported") exported, $(wc -l <"$TMPD/declared") declared)"
LC_ALL=C comm -23 "$TMPD/exported" "$TMPD/declared" >"$TMPD/extra"
[ ! -s "$TMPD/extra" ]; ok $? "every exported symbol is declared in lib/granum/*.h"
diag "$TMPD/extra"
LC_ALL=C comm -13 "$TMPD/exported" "$TMPD/declared" >"$TMPD/missing"
[ ! -s "$TMPD/missing" ]; ok $? "every function of lib/granum/*.h is exported"
diag "$TMPD/missing"
nm -D --undefined-only "$so" | awk '{ print $2 }' | sed 's/@.*//' |
  grep -xE 'strtok|strerror|rand|srand|random|drand48|localtime|gmtime|asctime|ctime|setlocale|getpwnam|readdir|tmpnam|gsl_set_error_handler_off' \
  >"$TMPD/unsafe" || true
[ ! -s "$TMPD/unsafe" ]; ok $? "no libc function with hidden state is called"
diag "$TMPD/unsafe"
# one prefix a header (HACKING section 1): every function declared in
# lib/granum/gn_M.h is gn_M or gn_M_* (gn_error.h and gn_common.h, the
# shared vocabulary, excepted); declarations are the lines that begin with
# a type, not comments
: >"$TMPD/prefix"
for h in "$top_srcdir"/lib/granum/gn_*.h; do
  m=${h##*/}; m=${m%.h} # basename "$h" .h
  case $m in gn_error | gn_common) continue ;; esac
  grep -E '^[A-Za-z]' "$h" | grep -v '^#' | grep -oE '\bgn_[A-Za-z0-9_]+\(' | tr -d '(' |
    grep -vE "^$m(_|\$)" | sed "s|^|$m.h: |" >>"$TMPD/prefix"
done
[ ! -s "$TMPD/prefix" ]; ok $? "every header declares only functions of its own prefix"
diag "$TMPD/prefix"
# an enum's constants carry its name (HACKING section 1): every constant of
# a "typedef enum { ... } gn_M_T;" in lib/granum/*.h is GN_M_T_* (comments
# stripped; the anonymous enums of bit sets and axis indices are not typed)
cat "$top_srcdir"/lib/granum/gn_*.h | awk '
  { s = s $0 "\n" }
  END {
    gsub(/\/\*([^*]|\*+[^*\/])*\*+\//, " ", s)
    n = 0
    while (match(s, /typedef[ \t\n]+enum[^{;]*\{[^}]*\}[ \t\n]*gn_[A-Za-z0-9_]+/)) {
      t = substr(s, RSTART, RLENGTH); s = substr(s, RSTART + RLENGTH)
      name = t; sub(/.*\}[ \t\n]*/, "", name); pre = toupper(name) "_"
      body = t; sub(/^[^{]*\{/, "", body); sub(/\}.*/, "", body)
      k = split(body, c, ",")
      for (i = 1; i <= k; i++) {
        v = c[i]; sub(/=.*/, "", v); gsub(/[ \t\n]/, "", v)
        if (v == "") continue
        n++
        if (index(v, pre) != 1) print name ": " v
      }
    }
    print n > "/dev/stderr"
  }' >"$TMPD/enums" 2>"$TMPD/nenum"
[ "$(cat "$TMPD/nenum")" -gt 100 ] && [ ! -s "$TMPD/enums" ]
ok $? "each of the $(cat "$TMPD/nenum") constants of the typed enums is named GN_M_T_* after its enum gn_M_T"
diag "$TMPD/enums"
# the serial libhdf5 (issue 8: configure found Debian's Open MPI build
# first, and every granum process loaded Open MPI): the libraries a
# granum that writes and reads an HDF5 dump loads, by the dynamic
# loader's own account (LD_DEBUG=files: the linked ones and the dlopen()ed)
LD_DEBUG=files "$GRANUM" convert -o "$TMPD/s.h5" "$top_srcdir/tests/data/state-example.dump" \
  >/dev/null 2>"$TMPD/ld" && LD_DEBUG=files "$GRANUM" state "$TMPD/s.h5" >/dev/null 2>>"$TMPD/ld"
st=$?
grep -oE 'file=[^ ]+' "$TMPD/ld" | sort -u >"$TMPD/libs"
if [ $st -eq 0 ] && grep -q 'libhdf5' "$TMPD/libs"; then
  ! grep -qi 'mpi' "$TMPD/libs"
  ok $? "an HDF5 dump written and read with $(grep -o 'libhdf5[^ ]*' "$TMPD/libs" | head -n 1) and no MPI library"
  grep -i 'mpi' "$TMPD/libs" | sed 's/^/# /'
else
  skip "the loader does not list the libraries (LD_DEBUG) or HDF5 failed (exit $st)"
fi
done_testing
