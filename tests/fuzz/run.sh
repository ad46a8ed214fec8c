#!/bin/sh
# tests/fuzz/run.sh -- build the libFuzzer harnesses of tests/fuzz/fuzz.c and
# run each for a bounded time (make fuzz; .ci/run).
#
#   tests/fuzz/run.sh SRCDIR BUILDDIR SECONDS [HARNESS...]
#
# Harnesses: native gzip lammps liggghts mercury hdf5 h5walk table roundtrip
# (all by default).  Needs clang with libFuzzer (Debian: clang, libclang-rt-14-dev);
# without it, says so and exits 0 (77 with FUZZ_REQUIRE=1).  The library
# sources the readers need are compiled once with
# -fsanitize=fuzzer-no-link,address,undefined into BUILDDIR/fuzz/obj (again
# only when a source under lib/ changed), each harness is linked with
# -fsanitize=fuzzer,address,undefined into BUILDDIR/fuzz/fuzz-NAME, seeded
# from tests/data and the regression cases tests/data/fuzz/NAME-* (the
# corpus BUILDDIR/fuzz/corpus-NAME grows over runs), and run for SECONDS
# (-max_total_time) under `nice -n 19`, one harness at a time.  A crash, a
# sanitizer report, a leak, a hang (-timeout) or an allocation beyond
# -rss_limit_mb leaves BUILDDIR/fuzz/crash-NAME-* (or leak-, timeout-, oom-)
# and makes the script exit 1.  Prints for each harness the executions, the
# time, the executions per second, and the total over every run recorded in
# BUILDDIR/fuzz/runs.tsv (one line a run, appended: what tests/fuzz/TALLY,
# the campaign's record, is made of; the total is also left in
# BUILDDIR/fuzz/execs-NAME).  Several runs of one harness may share a
# BUILDDIR at once (a campaign's loops): each builds its binary and writes
# its libFuzzer log under its own name and moves them into place, and the
# total is summed from runs.tsv, so that no run reads another's figures.
# Environment: FUZZ_CC (clang), FUZZ_CFLAGS (the HDF5 include flags of
# configure), FUZZ_LIBS (the HDF5 and zlib link flags), FUZZ_GRANUM (a
# granum binary: the HDF5 seeds are made with `granum convert`; without it
# the hdf5 harness starts from an empty corpus), FUZZ_NICE (the niceness of
# the runs, 19: on a loaded machine that is a few per cent of a core),
# FUZZ_TIMEOUT (seconds of wall time that make an input a hang, 30).
set -u
src=${1:?srcdir}; build=${2:?builddir}; secs=${3:-60}; shift 3 || shift $#
names=${*:-native gzip lammps liggghts mercury hdf5 h5walk table roundtrip}
cc=${FUZZ_CC:-clang}
out=$build/fuzz
mkdir -p "$out/obj" || exit 1
skip() {
  echo "fuzz: skipped: $*"
  [ "${FUZZ_REQUIRE:-0}" = 1 ] && exit 77
  exit 0
}
command -v "$cc" >/dev/null 2>&1 ||
  skip "no $cc (Debian: apt-get install clang libclang-rt-14-dev)"
echo 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { return 0; }' >"$out/probe.c"
"$cc" -fsanitize=fuzzer "$out/probe.c" -o "$out/probe" >/dev/null 2>&1 ||
  skip "$cc cannot link -fsanitize=fuzzer (Debian: libclang-rt-14-dev)"
[ -f "$build/config.h" ] || { echo "fuzz: no $build/config.h (configure first)"; exit 1; }

libsrc="lib/io/io.c lib/io/validate.c lib/io/native.c lib/io/lammps.c
  lib/io/mercury.c lib/io/hdf5.c lib/io/h5md.c lib/io/text.c lib/snapshot.c lib/box.c
  lib/core/error.c lib/core/mem.c lib/core/outfile.c lib/core/table.c"
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
flags="-g -O1 -DGN_FUZZ_BUILD -DGNI_TEXT_BUF0=256 -DGNI_TEXT_GZBUF=4096 -DGN_DATADIR=\"/nonexistent\" -I$src/lib -I$build ${FUZZ_CFLAGS:-}"

# the library objects, once (again when a source or header under lib/ is
# newer than the stamp)
stamp=$out/obj/stamp
if [ ! -f "$stamp" ] || [ -n "$(find "$src/lib" -newer "$stamp" -name '*.[ch]' | head -n 1)" ]; then
  echo "fuzz: compiling the library sources"
  rm -f "$out"/obj/*.o
  for f in $libsrc; do
    o=$out/obj/$(echo "$f" | tr / _ | sed 's/\.c$/.o/')
    # shellcheck disable=SC2086
    "$cc" $flags $san -fsanitize=fuzzer-no-link -c "$src/$f" -o "$o" ||
      { echo "fuzz: $f: compile failed"; exit 1; }
  done
  touch "$stamp"
fi

number() {
  case $1 in
  native) echo 1 ;; gzip) echo 2 ;; lammps) echo 3 ;; liggghts) echo 4 ;;
  mercury) echo 5 ;; hdf5) echo 6 ;; roundtrip) echo 7 ;; table) echo 8 ;;
  h5walk) echo 9 ;;
  *) echo 0 ;;
  esac
}

# seed corpora: valid inputs of each reader from the test data (the
# two-file formats joined by a line "%%", as the harness splits them)
h5seed() { # h5seed DIR: small HDF5 dumps made by granum convert, in both
  # layouts (granum's and H5MD: chunked, deflated, the hdf5 harness reads
  # it too)
  g=${FUZZ_GRANUM:-}
  [ -n "$g" ] && [ -x "$g" ] || return 0
  "$g" convert -o "$1/example.h5" "$src/tests/data/state-example.dump" >/dev/null 2>&1
  "$g" convert -o "$1/pair.h5" "$src/tests/data/dem/pair.dump" >/dev/null 2>&1
  "$g" convert -o "$1/example.h5md" "$src/tests/data/state-example.dump" >/dev/null 2>&1
  "$g" convert -o "$1/pair.h5md" "$src/tests/data/dem/pair.dump" >/dev/null 2>&1
  # and copies as h5py writes them with libver='latest' (tests/gen/h5-latest.py:
  # extensible arrays and v2 B-trees of chunks; dense link and attribute
  # storage, fractal heaps), when /usr/bin/python3 has h5py
  for k in appendable dense; do
    /usr/bin/python3 "$src/tests/gen/h5-latest.py" "$1/pair.h5md" "$1/latest-$k.h5" $k \
      >/dev/null 2>&1 || rm -f "$1/latest-$k.h5"
  done
  return 0
}
seed() { # seed NAME DIR
  d=$2; mkdir -p "$d"
  case $1 in
  native|roundtrip)
    cp "$src/tests/data/state-example.dump" "$src/tests/data/dem/pair.dump" "$d/" ;;
  gzip)
    { printf '\002'; cat "$src/tests/data/state-example.dump"; } >"$d/plain"
    { printf '\001'; gzip -c "$src/tests/data/dem/pair.dump"; } >"$d/gz" ;;
  lammps)
    for p in hooke granular; do
      { gzip -dc "$src/tests/data/lammps/$p-atoms.dump.gz" | head -n 120; echo '%%'
        gzip -dc "$src/tests/data/lammps/$p-pairs.dump.gz" | head -n 60; } >"$d/$p"
    done ;;
  liggghts)
    { gzip -dc "$src/tests/data/liggghts/atoms.dump.gz" | head -n 80; echo '%%'
      gzip -dc "$src/tests/data/liggghts/pairs.dump.gz" | head -n 80; } >"$d/jam" ;;
  mercury)
    { cat "$src/tests/data/mercury/hand.data"; echo '%%'
      cat "$src/tests/data/mercury/hand.fstat"; } >"$d/hand" ;;
  hdf5|h5walk)
    h5seed "$d" ;;
  table)
    for f in tensor-example.tsv poly-radii.tsv moduli-bc.tsv state-random.ref; do
      head -c 8000 "$src/tests/data/$f" >"$d/$f"
    done ;;
  esac
}

status=0
for n in $names; do
  k=$(number "$n")
  if [ "$k" = 0 ]; then echo "fuzz: unknown harness $n"; exit 2; fi
  bin=$out/fuzz-$n
  # shellcheck disable=SC2086
  "$cc" $flags $san -fsanitize=fuzzer -DGN_FUZZ_HARNESS="$k" \
    "$src/tests/fuzz/fuzz.c" "$out"/obj/*.o ${FUZZ_LIBS:-} -lz -lm -o "$bin.$$" &&
    mv -f "$bin.$$" "$bin" ||
    { rm -f "$bin.$$"; echo "fuzz: $n: build failed"; exit 1; }
  corpus=$out/corpus-$n
  seed "$n" "$corpus"
  # the regression cases too (h5walk: the hdf5 ones, HDF5 files all)
  for f in "$src"/tests/data/fuzz/"$n"-* "$src"/tests/data/fuzz/hdf5-*; do
    case $n:${f##*/} in h5walk:hdf5-* | "$n:$n"-*) [ -f "$f" ] && cp "$f" "$corpus/" ;; esac
  done
  log=$out/fuzz-$n.log.$$
  # a leak is reported at the end of an input, a hang after FUZZ_TIMEOUT s
  # of wall time (30: an input takes milliseconds, but a run at nice 19 on
  # a loaded machine may wait seconds for the CPU), an allocation above
  # 1 GB as out-of-memory
  # libhdf5's own leaks on its error paths: tests/fuzz/lsan.supp
  LSAN_OPTIONS=suppressions=$src/tests/fuzz/lsan.supp \
    nice -n "${FUZZ_NICE:-19}" "$bin" -max_total_time="$secs" \
    -timeout="${FUZZ_TIMEOUT:-30}" -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$out/$n-" "$corpus" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  # one line a run (date, harness, executions, exec/s, exit status) for
  # tests/fuzz/TALLY, appended in one write; the total summed from them
  printf '%s\t%s\t%s\t%s\t%s\n' "$(date -u +%Y-%m-%dT%H:%MZ)" "$n" \
    "${execs:-0}" "${rate:-0}" "$rc" >>"$out/runs.tsv"
  tot=$(awk -F '\t' -v n="$n" '$2 == n { t += $3 } END { printf "%.0f", t }' "$out/runs.tsv")
  echo "$tot" >"$out/execs-$n.$$" && mv -f "$out/execs-$n.$$" "$out/execs-$n"
  echo "fuzz: $n: ${execs:-?} executions in ${secs} s, ${rate:-?} exec/s (exit $rc); $tot over every run in $out"
  if [ "$rc" != 0 ]; then
    status=1
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$log" | head -n 20
  fi
  mv -f "$log" "$out/fuzz-$n.log"
done
exit $status
