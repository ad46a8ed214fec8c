#!/bin/sh
# outputs.sh -- output files and messages under adversity (issue 9):
#  - SIGINT, SIGTERM, SIGHUP during a run remove the temporary file of the
#    output being written and end granum by that signal (exit 128 + N);
#  - replacing an existing output keeps its permission bits; a new one gets
#    0666 less the umask;
#  - control bytes of a file name, an option or a token of the input are
#    quoted (\xNN) in error messages, never echoed raw.
. "$top_srcdir/tests/tools/lib.sh"
ex="$top_srcdir/tests/data/state-example.dump"

# A run that is writing its output and then blocks: granum convert from a
# FIFO that holds one snapshot and stays open.  The temporary file
# (out.dump.tmpPID.*) exists once the first snapshot is written.
sigcase() { # sigcase SIG NUMBER
  d=$TMPD/sig-$1
  mkdir -p "$d"
  mkfifo "$d/in"
  # a background job of a non-interactive shell starts with SIGINT ignored,
  # and make check run under nohup with SIGHUP ignored (either would be
  # kept, as granum keeps an ignored signal): env --default-signal resets
  # the signal sent (coreutils 8.31)
  if env --default-signal="$1" true 2>/dev/null; then
    env --default-signal="$1" "$GRANUM" convert -F native -o "$d/out.dump" "$d/in" 2>"$d/err" &
  else
    skip "SIG$1: env --default-signal is missing (coreutils < 8.31)"
    skip "SIG$1: env --default-signal is missing (coreutils < 8.31)"
    return
  fi
  pid=$!
  exec 3>"$d/in"
  cat "$ex" >&3
  k=0
  while [ $k -lt 200 ] && ! ls "$d"/out.dump.tmp* >/dev/null 2>&1; do
    sleep 0.05; k=$((k + 1))
  done
  ls "$d"/out.dump.tmp* >/dev/null 2>&1
  ok $? "SIG$1: the temporary output exists while the run writes"
  kill -"$1" "$pid"
  # never a hang: a run the signal did not end within 10 s is killed (and
  # the case fails on its exit status)
  k=0
  while kill -0 "$pid" 2>/dev/null && [ $k -lt 200 ]; do
    sleep 0.05; k=$((k + 1))
  done
  kill -0 "$pid" 2>/dev/null && { echo "# SIG$1 did not end the run in 10 s: killed"; kill -KILL "$pid"; }
  wait "$pid"
  st=$?
  exec 3>&-
  [ "$st" -eq $((128 + $2)) ] && ! ls "$d"/out.dump.tmp* >/dev/null 2>&1 && [ ! -e "$d/out.dump" ]
  ok $? "SIG$1: exit $st (128 + $2), temporary file removed, no output"
}
sigcase TERM 15
sigcase HUP 1
sigcase INT 2

# an ignored SIGHUP (nohup) stays ignored: the run completes
d=$TMPD/nohup; mkdir -p "$d"; mkfifo "$d/in"
(trap '' HUP; exec "$GRANUM" convert -F native -o "$d/out.dump" "$d/in") &
pid=$!
exec 3>"$d/in"
cat "$ex" >&3
sleep 0.3
kill -HUP "$pid" 2>/dev/null
exec 3>&-
wait "$pid"
st=$?
"$GRANUM" convert -F native "$ex" > "$d/ref.dump"
[ "$st" -eq 0 ] && [ -s "$d/out.dump" ] && cmp -s "$d/out.dump" "$d/ref.dump"
ok $? "SIGHUP ignored at the start (nohup) stays ignored: the run completes (exit $st)"

# permission bits: kept on replacement, 0666 less the umask for a new file
out=$TMPD/mode.tsv
(umask 022; "$GRANUM" jam -q nuc -o "$out")
[ "$(stat -c %a "$out")" = 644 ]; ok $? "a new output: 0666 less the umask 022 = 644"
chmod 600 "$out"
"$GRANUM" jam -q nuc --w 2 -o "$out"
[ "$(stat -c %a "$out")" = 600 ] && grep -q '^2	' "$out"
ok $? "replacing a 0600 output keeps 0600 (was 0644 before)"
chmod 640 "$out"
"$GRANUM" convert -o "$TMPD/mode.h5" "$ex" && chmod 604 "$TMPD/mode.h5" &&
  "$GRANUM" convert -o "$TMPD/mode.h5" "$ex"
[ "$(stat -c %a "$TMPD/mode.h5")" = 604 ]; ok $? "an HDF5 output replaced keeps its mode 0604"

# control bytes are quoted in messages
esc=$(printf '\033')
bad=$(printf 'x\033[2Jy\007.dump')
run "$GRANUM" state "$TMPD/$bad"
[ $rc -eq 1 ] && ! grep -q "$esc" "$TMPD/err" && grep -q 'x\\x1b\[2Jy\\x07\.dump' "$TMPD/err"
ok $? "a file name with ESC and BEL: quoted as \\x1b, \\x07 in the message"
diag "$TMPD/err"
run "$GRANUM" state "--$(printf 'a\033b')"
[ $rc -eq 2 ] && ! grep -q "$esc" "$TMPD/err" && grep -q 'a\\x1bb' "$TMPD/err"
ok $? "an unknown option with ESC: quoted"
run "$GRANUM" "$(printf 'st\033ate')"
[ $rc -eq 2 ] && ! grep -q "$esc" "$TMPD/err" && grep -q 'st\\x1bate' "$TMPD/err"
ok $? "an unknown command with ESC: quoted"
sed "s/^ITEM: TIMESTEP$/ITEM: TIMESTEP/; 0,/^1 /s/^1 /1$(printf '\033')]0;pwned$(printf '\007') /" "$ex" > "$TMPD/tok.dump"
run "$GRANUM" state "$TMPD/tok.dump"
[ $rc -eq 1 ] && ! grep -q "$esc" "$TMPD/err" && grep -q 'tok.dump:[0-9]*:' "$TMPD/err"
ok $? "a token with an OSC escape in a dump: FILE:LINE, the bytes quoted"
diag "$TMPD/err"
run "$GRANUM" jam --nu "$(printf '0.5\033')"
[ $rc -eq 2 ] && ! grep -q "$esc" "$TMPD/err" && grep -q '0.5\\x1b' "$TMPD/err"
ok $? "an option value with ESC: quoted"
done_testing
