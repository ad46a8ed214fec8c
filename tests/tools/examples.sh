#!/bin/sh
# examples.sh -- the EXAMPLES of every man page are run: each line of the
# EXAMPLES section that begins with "$ granum" is a command (man escapes
# \- and \e undone), run from a scratch directory that holds share/ and
# tests/data/ of the source tree; it must exit 0.  Every command page must
# have at least one such example.
. "$top_srcdir/tests/tools/lib.sh"
work="$TMPD/work"
mkdir -p "$work/tests"
ln -s "$top_srcdir/share" "$work/share"
ln -s "$top_srcdir/tests/data" "$work/tests/data"
bindir=$(dirname "$GRANUM")

for cmd in $("$GRANUM" --help | awk '/^Commands:/ {on=1; next} on && NF==0 {exit} on {print $1}'); do
  page="$top_srcdir/man/granum-$cmd.1"
  [ -f "$page" ] || continue
  # a command may go on over lines that end in a backslash (\e in man)
  awk '/^\.SH/ { on = ($0 ~ /EXAMPLES/); next }
       on && (cont || /^\$ granum/) {
         line = $0; if (!cont) sub(/^\$ /, "", line)
         cont = (line ~ /(\\e|\\\\)$/)
         if (cont) { sub(/(\\e|\\\\)$/, "", line); printf "%s ", line } else print line
       }' "$page" |
    sed -e 's/\\-/-/g' -e 's/\\e/\\/g' -e 's/\\(aq/'"'"'/g' > "$TMPD/ex-$cmd"
  n=$(wc -l < "$TMPD/ex-$cmd")
  [ "$n" -gt 0 ]; ok $? "granum-$cmd.1 has runnable examples ($n)"
  k=0
  while IFS= read -r line; do
    k=$((k + 1))
    (cd "$work" && PATH="$bindir:$PATH" sh -c "$line" > "$TMPD/ex.out" 2> "$TMPD/ex.err")
    st=$?
    ok $st "granum-$cmd.1 example $k exits 0: $line"
    [ $st -eq 0 ] || diag "$TMPD/ex.err"
  done < "$TMPD/ex-$cmd"
done
done_testing
