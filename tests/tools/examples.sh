#!/bin/sh
# examples.sh -- the EXAMPLES of every command's man page are run and their
# output compared with the page (the convention is HACKING's section 11):
# inside .nf/.fi, a line "$ COMMAND" is run by sh from a scratch directory,
# a copy of the installed examples directory (below) (a command goes on
# over lines that end in \e); the lines after it, up to the next "$ " line
# or .fi, are what it prints -- standard output, then standard error --
# compared by "numcheck output" (tests/tools/numcheck.c: fields, numbers
# to the digits shown, "..." for lines left out).  A command shown without
# output lines must print nothing.  A comment line before the command,
#   .\" example: exit=N tol=RELTOL needs=PROGRAM fold
# states another exit status (default 0), a relative tolerance for its
# numbers (default 1e-12, beside one unit in the last digit shown), a
# program it needs (the example is skipped, saying so, when it is absent),
# or that its rows are folded (a line that begins with a blank goes on
# the row before).
# Every command page must have at least one example; libgranum.3's
# examples run its C programs (built by mk/libexamples.am).
. "$top_srcdir/tests/tools/lib.sh"
work="$TMPD/work"
# the examples run in a copy of the installed examples directory, as the
# pages tell a user to (granum(1), FILES): what make install puts in
# $(pkgdatadir)/examples, installed here under $TMPD -- an input a page
# names that is not installed fails its example
(unset MAKEFLAGS MFLAGS MAKELEVEL; ${MAKE:-make} -s -C "$top_builddir" \
  install-dist_gnexamplesDATA DESTDIR="$TMPD/inst" gnexamplesdir=/examples) > "$TMPD/inst.log" 2>&1
ok $? "make install-dist_gnexamplesDATA: the examples' inputs install"
cp -R "$TMPD/inst/examples" "$work"
bindir=$(dirname "$GRANUM")

# run_page PAGE NAME: the examples of one page
run_page() {
  page=$1 name=$2
  dir="$TMPD/ex-$name"
  mkdir -p "$dir"
  # man escapes undone in commands and outputs (\e last: \(aq\et is '\t')
  awk -v dir="$dir" '
    function unesc(s) {
      gsub(/\\-/, "-", s); gsub(/\\\(aq/, "\047", s); gsub(/\\\(ha/, "^", s)
      gsub(/\\\(dq/, "\"", s); gsub(/\\\(ti/, "~", s); gsub(/\\&/, "", s)
      gsub(/\\e/, "\\", s); return s
    }
    function close_ex() { if (cur != "") { close(cur ".cmd"); close(cur ".exp"); close(cur ".opt") } }
    /^\.SH/ { on = ($0 ~ /EXAMPLES/); nf = 0; next }
    !on { next }
    /^\.nf/ { nf = 1; next }
    /^\.fi/ { nf = 0; close_ex(); cur = ""; cont = 0; next }
    /^\.\\" example:/ { opts = $0; sub(/^\.\\" example:[ \t]*/, "", opts); next }
    /^\./ { next }
    nf && cont {
      line = $0; cont = (line ~ /\\e$/); if (cont) sub(/\\e$/, "", line)
      printf "%s%s", unesc(line), (cont ? " " : "\n") > (cur ".cmd"); next
    }
    nf && /^\$ / {
      close_ex(); k++; cur = dir "/" k
      line = substr($0, 3); cont = (line ~ /\\e$/); if (cont) sub(/\\e$/, "", line)
      printf "%s%s", unesc(line), (cont ? " " : "\n") > (cur ".cmd")
      print opts > (cur ".opt"); opts = ""
      printf "" > (cur ".exp"); next
    }
    nf && cur != "" { print unesc($0) > (cur ".exp") }' "$page"
  n=$(ls "$dir" | grep -c '\.cmd$')
  [ "$n" -gt 0 ]; ok $? "$name has runnable examples ($n)"
  k=0
  while [ $k -lt "$n" ]; do
    k=$((k + 1))
    ex="$dir/$k"
    IFS= read -r line < "$ex.cmd"
    read -r opts < "$ex.opt"
    want=0 tol=1e-12 needs= fold=
    for o in $opts; do
      case $o in
        exit=*) want=${o#exit=} ;;
        tol=*) tol=${o#tol=} ;;
        needs=*) needs=${o#needs=} ;;
        fold) fold=fold ;;
        *) echo "# $name example $k: unknown option '$o'" ;;
      esac
    done
    if [ -n "$needs" ] && ! command -v "$needs" > /dev/null 2>&1; then
      skip "$name example $k needs $needs: $line"
      continue
    fi
    (cd "$work" && PATH="$bindir:$PATH" sh -c "$line" > "$ex.out" 2> "$ex.err")
    st=$?
    [ "$st" -eq "$want" ]
    ok $? "$name example $k exits $want: $line"
    [ "$st" -eq "$want" ] || diag "$ex.err"
    # what it printed: stdout, then stderr (no cat when stderr is empty,
    # as for most examples: one process fewer each)
    got=$ex.out
    if [ -s "$ex.err" ]; then cat "$ex.out" "$ex.err" > "$ex.got"; got=$ex.got; fi
    "$NUMCHECK" output "$tol" "$ex.exp" "$got" $fold 2> "$ex.cmp"
    ok $? "$name example $k prints what the page shows"
    if [ -s "$ex.cmp" ]; then diag "$ex.cmp"; fi
  done
}

for cmd in $("$GRANUM" --help | awk '/^Commands:/ {on=1; next} on && NF==0 {exit} on {print $1}'); do
  [ -f "$top_srcdir/man/granum-$cmd.1" ] || continue
  run_page "$top_srcdir/man/granum-$cmd.1" "granum-$cmd.1"
done
# granum(1): the front page's examples (MANY DUMPS)
run_page "$top_srcdir/man/granum.1" "granum.1"

# libgranum(3): its C programs are built by make (mk/libexamples.am, from
# the page: '.\" example program: NAME.c') and run here as ./NAME
lib3="$top_srcdir/man/libgranum.3"
progs=$(sed -n 's/^\.\\" example program: \(.*\)\.c$/\1/p' "$lib3")
[ -n "$progs" ]; ok $? "libgranum.3 has example programs ($(echo $progs))"
for p in $progs; do
  [ -x "$top_builddir/tests/libex/$p" ]
  ok $? "libgranum.3 example program $p.c is built (mk/libexamples.am)"
  ln -sf "$top_builddir/tests/libex/$p" "$work/$p"
done
run_page "$lib3" libgranum.3
done_testing
