#!/bin/sh
# manpages.sh -- every subcommand has a man page that documents every long
# option of its --help, renders without groff warnings, and has the sections
# NAME SYNOPSIS DESCRIPTION OPTIONS OUTPUT EXIT STATUS EXAMPLES SEE ALSO;
# the pages that write out the dump formats name every format of the
# registry; libgranum.3 has the prototype and an entry of every public function.
. "$top_srcdir/tests/tools/lib.sh"
man="$top_srcdir/man"

for page in "$man/granum.1" "$man/libgranum.3"; do
  [ -f "$page" ]; ok $? "${page##*/} exists"
done

cmds=$("$GRANUM" --help | awk '/^Commands:/ {on=1; next} on && NF==0 {exit} on {print $1}')
# groff once over every page (its warnings name the page) and each
# command's --help once, read by every check below
pages=""
for cmd in $cmds; do
  "$GRANUM" "$cmd" --help >"$TMPD/help-$cmd"
  [ -f "$man/granum-$cmd.1" ] && pages="$pages $man/granum-$cmd.1"
done
if command -v groff >/dev/null 2>&1; then
  # shellcheck disable=SC2086
  groff -man -ww -z $pages "$man/libgranum.3" >"$TMPD/groff" 2>&1
  [ $? -eq 0 ] && [ -n "$pages" ] && ! grep -v -F -- "$man/" "$TMPD/groff" >/dev/null
  ok $? "groff ran over the pages (every message it printed names its page)"
fi
for cmd in $cmds; do
  page="$man/granum-$cmd.1"
  [ -f "$page" ]; ok $? "granum-$cmd.1 exists"
  [ -f "$page" ] || continue
  # man pages write options as \-\-name or \fB\-\-name: each option of
  # --help must be in the page's text, escaped or not (one awk a page)
  missing=$(grep -oE -- '--[a-z][a-z0-9-]*' "$TMPD/help-$cmd" | sort -u |
    awk -v page="$page" '
      BEGIN { while ((getline l < page) > 0) t = t "\n" l }
      { esc = $0; gsub(/-/, "\\-", esc)
        if (!index(t, esc) && !index(t, $0)) printf " %s", $0 }')
  [ -z "$missing" ]; ok $? "granum-$cmd.1 documents every option of --help"
  [ -z "$missing" ] || echo "# missing:$missing"
  # the page's .SH lines, without ".SH " and leading quotes, one awk a
  # page: section SEC is there when one of them starts with SEC (as grep
  # '^\.SH "*SEC' would find)
  heads=$(awk '/^\.SH / { h = substr($0, 5); sub(/^"*/, "", h); printf "|%s", h }' "$page")
  for sec in NAME SYNOPSIS DESCRIPTION OPTIONS OUTPUT "EXIT STATUS" EXAMPLES "SEE ALSO"; do
    case $heads in *"|$sec"*) r=0 ;; *) r=1 ;; esac
    ok $r "granum-$cmd.1 has section $sec"
  done
  if command -v groff >/dev/null 2>&1; then
    # (no grep when groff printed nothing at all)
    w=""; [ -s "$TMPD/groff" ] && w=$(grep -F -- "$page:" "$TMPD/groff")
    [ -z "$w" ]; ok $? "granum-$cmd.1 renders without groff warnings"
    [ -z "$w" ] || echo "# $w"
  else
    skip "groff not installed"
  fi
done
# The dump formats: the registry (lib/io/io.c), as the tools print it in
# their --help (built from it), against the pages that write the names out.
# A format added to the registry fails here until every page that lists the
# formats names it: granum-dump(5), each -F/--in-format paragraph that lists
# names (others refer to granum-state(1)), and convert's --to for the
# writable ones.
readable=$(tr '\n' ' ' <"$TMPD/help-state" |
           sed -n 's/.*dump format: \([^[]*\)\[.*/\1/p')
writable=$(sed -n 's/.*--to \([a-z0-9|]*\) .*/\1/p' "$TMPD/help-convert" | tr '|' ' ')
[ -n "$readable" ] && [ -n "$writable" ]
ok $? "the format registry's names from --help: $(echo $readable); writable: $(echo $writable)"
# the text of a page with the man escapes undone, one paragraph (.TP/.PP/.SS
# to the next) a line
paragraphs() {
  sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' "$1" |
    awk '/^\.(TP|PP|SS|SH|IP)/ { if (p != "") print p; p = ""; next }
         { p = p " " $0 } END { if (p != "") print p }'
}
for page in "$man"/granum-*.1; do
  paragraphs "$page" | grep -e '--in-format' | grep -iw lammps > "$TMPD/fmt-par" || continue
  # shellcheck disable=SC2086
  miss=$(words_missing "$TMPD/fmt-par" $readable)
  [ -z "$miss" ]; ok $? "${page##*/}: its -F paragraph names every format of the registry"
  [ -z "$miss" ] || echo "# missing:$miss"
done
# shellcheck disable=SC2046
miss=$(words_missing -i "$man/granum-dump.5" $(for f in $readable; do [ "$f" = auto ] || echo "$f"; done))
[ -z "$miss" ]; ok $? "granum-dump.5 describes every format of the registry"
[ -z "$miss" ] || echo "# missing:$miss"
paragraphs "$man/granum-convert.1" | grep -e '-t.*--to' > "$TMPD/fmt-par"
# shellcheck disable=SC2086
miss=$(words_missing "$TMPD/fmt-par" $writable)
[ -s "$TMPD/fmt-par" ] && [ -z "$miss" ]
ok $? "granum-convert.1: --to names every writable format of the registry"
[ -z "$miss" ] || echo "# missing:$miss"
# Enum-valued options: the names the library parses (as the usage error
# lists them, from gn_M_T_name: tools/cli.h CLI_ENUM_LIST) must each be in
# the option's paragraph of the page, so that a name added to an enum fails
# here until the page has it.
# The --help of polar, model, cg and dem builds these lists from the same
# names (tools/cli.h CLI_HELP_ENUM): the option's item of --help must hold
# the usage error's list "a, b or c" whole, not after another name.
helped="polar|--binning polar|--methods polar|--quantities polar|--weights model|--model"
helped="$helped model|--form model|--method model|--lmm cg|--kernel dem|--model dem|--wave"
helped="$helped dem|--protocol dem|--shape dem|--damping model|--path"
for spec in "jam|--mode|-q state --mode @" "jam|--f-form|-q wc-dst --phi 0.6 --f-form @" \
            "fit|--law|--law @" "moduli|--method|hertz -g 0 --method @" \
            "tensor|--mode|--mode @" "tensor|--solver|--solver @" \
            "polar|--binning|rose --binning @" "polar|--methods|fit --methods @" \
            "polar|--quantities|fit --quantities @" "polar|--weights|fit --weights @" \
            "model|--model|--model @" "model|--form|--form @" "model|--method|--method @" \
            "model|--lmm|--lmm @" "cg|--kernel|--kernel @" "dem|--model|--model @" \
            "dem|--wave|--wave @" "dem|--protocol|--protocol @" "dem|--shape|--shape @" \
            "dem|--damping|--damping @" "model|--path|--path @"; do
  cmd=${spec%%|*} rest=${spec#*|}; opt=${rest%%|*} args=${rest#*|}
  list=$("$GRANUM" $cmd $args < /dev/null 2>&1 | sed -n "s/.*'@' is not //p" |
         sed -e 's/^a comma list of //' -e 's/^a file, and not //')
  names=$(echo "$list" | sed -e 's/, / /g' -e 's/ or / /')
  case " $helped " in *" $cmd|$opt "*)
    # the item: the option's line and the lines under its text column
    item=$(awk -v opt="$opt" '
      hit && /^                         / { printf " %s", $0; next }
      hit { exit }
      index($0, opt " ") && $0 ~ "^ *(-[a-z], )?" opt " " { hit = 1; printf "%s", $0 }' "$TMPD/help-$cmd" |
      tr -s ' ')
    case "$item" in
      *", $list"*) r=1 ;;
      *" $list"*) r=0 ;;
      *) r=1 ;;
    esac
    [ -n "$list" ]; ok $((r || $?)) "granum $cmd --help: $opt lists the library's names ($list)"
    [ "$r" = 0 ] || echo "# help: $item"
    ;;
  esac
  # the .TP item whose tag line holds the option, tag and text
  sed -e 's/\\-/-/g' -e 's/\\f[BIRP]//g' "$man/granum-$cmd.1" |
    awk -v opt="$opt" '/^\.(TP|PP|SS|SH|IP)/ { if (hit) exit; tag = ($0 ~ /^\.TP/); next }
         tag == 1 { tag = 2; hit = index($0, opt " ") || index($0, opt "\"") }
         hit { print }' > "$TMPD/enum-par"
  # shellcheck disable=SC2086
  miss=$(words_missing "$TMPD/enum-par" $names)
  [ -n "$names" ] && [ -s "$TMPD/enum-par" ] && [ -z "$miss" ]
  ok $? "granum-$cmd.1: $opt names every value the library parses ($(echo $names))"
  [ -z "$miss" ] || echo "# missing:$miss"
done
# libgranum(3) documents the whole public API: every function declared in
# lib/granum/*.h has its prototype in a .nf block of the page (the synopsis
# of its header's section) and an entry, a .TP item whose tag names it
# (arguments, what it returns, its errors) -- matched as whole names, so that
# gn_fit_opts_init does not stand for gn_fit nor gn_poly_g3_e for gn_poly_g3
cat "$top_srcdir"/lib/granum/*.h | grep -oE '\bgn_[A-Za-z0-9_]+\(' |
  sed 's/(//' | LC_ALL=C sort -u >"$TMPD/api"
awk '/^\.nf/ { nf = 1; next } /^\.fi/ { nf = 0; next }
     nf { while (match($0, /gn_[A-Za-z0-9_]+\(/)) {
            print substr($0, RSTART, RLENGTH - 1); $0 = substr($0, RSTART + RLENGTH) } }' \
  "$man/libgranum.3" | LC_ALL=C sort -u >"$TMPD/proto"
awk 'tag { while (match($0, /gn_[A-Za-z0-9_]+/)) {
             print substr($0, RSTART, RLENGTH); $0 = substr($0, RSTART + RLENGTH) } }
     { tag = /^\.TP/ }' "$man/libgranum.3" | LC_ALL=C sort -u >"$TMPD/entry"
[ -s "$TMPD/api" ]; ok $? "the headers declare functions ($(wc -l <"$TMPD/api"))"
missing=$(LC_ALL=C comm -23 "$TMPD/api" "$TMPD/proto" | tr '\n' ' ')
[ -z "$missing" ]; ok $? "libgranum.3 has the prototype of every function of lib/granum/*.h"
[ -z "$missing" ] || echo "# no prototype: $missing"
missing=$(LC_ALL=C comm -23 "$TMPD/api" "$TMPD/entry" | tr '\n' ' ')
[ -z "$missing" ]; ok $? "libgranum.3 has an entry (.TP) for every function of lib/granum/*.h"
[ -z "$missing" ] || echo "# no entry: $missing"
for h in "$top_srcdir"/lib/granum/gn_*.h; do
  b=${h##*/} # its name, the first '.' escaped for grep (no basename, sed)
  grep -q "^\.SS ${b%%.*}\\.${b#*.} " "$man/libgranum.3"; ok $? "libgranum.3 has a section for $b"
done
if command -v groff >/dev/null 2>&1; then
  w=$(grep -F -- "$man/libgranum.3:" "$TMPD/groff")
  [ -z "$w" ]; ok $? "libgranum.3 renders without groff warnings"
  [ -z "$w" ] || echo "# $w"
fi
done_testing
