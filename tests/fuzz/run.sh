#!/bin/sh
# tests/fuzz/run.sh -- build the libFuzzer harnesses of tests/fuzz/fuzz.c and run each
# for a bounded time (make fuzz; .ci/run).
#
#   tests/fuzz/run.sh SRCDIR BUILDDIR SECONDS [HARNESS...]
#
# Needs clang with libFuzzer (Debian: clang, libclang-rt-14-dev); without
# it, says so and exits 0 (77 with FUZZ_REQUIRE=1).  Each harness is built
# with -fsanitize=fuzzer,address,undefined from the library's io sources
# (separately from the normal build) into BUILDDIR/fuzz/, seeded from
# tests/data (a corpus kept in BUILDDIR/fuzz/corpus-NAME grows over runs),
# and run for SECONDS (-max_total_time) under `nice -n 19`.  A crash leaves
# BUILDDIR/fuzz/crash-NAME-* and makes the script exit 1.  Prints for each
# harness the executions, the time and the executions per second.
# Environment: FUZZ_CC (clang), FUZZ_CFLAGS, FUZZ_LIBS (the HDF5 and zlib
# flags of configure), FUZZ_JOBS (harnesses at once, 1).
# NOT YET WIRED: neither make nor .ci/run builds or runs these harnesses,
# and they have not been built yet (issue 9 stands open on it).
set -u
src=${1:?srcdir}; build=${2:?builddir}; secs=${3:-60}; shift 3 || shift $#
names=${*:-native gzip lammps liggghts mercury hdf5 roundtrip}
cc=${FUZZ_CC:-clang}
out=$build/fuzz
mkdir -p "$out" || exit 1
if ! command -v "$cc" >/dev/null 2>&1; then
  echo "fuzz: skipped: no $cc (Debian: apt-get install clang libclang-rt-14-dev)"
  [ "${FUZZ_REQUIRE:-0}" = 1 ] && exit 77
  exit 0
fi
echo 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { return 0; }' >"$out/probe.c"
if ! "$cc" -fsanitize=fuzzer "$out/probe.c" -o "$out/probe" >/dev/null 2>&1; then
  echo "fuzz: skipped: $cc cannot link -fsanitize=fuzzer (Debian: libclang-rt-14-dev)"
  [ "${FUZZ_REQUIRE:-0}" = 1 ] && exit 77
  exit 0
fi
libsrc="lib/io/io.c lib/io/validate.c lib/io/native.c lib/io/lammps.c
  lib/io/mercury.c lib/io/hdf5.c lib/io/text.c lib/snapshot.c lib/core/error.c
  lib/core/outfile.c"
number() {
  case $1 in
  native) echo 1 ;; gzip) echo 2 ;; lammps) echo 3 ;; liggghts) echo 4 ;;
  mercury) echo 5 ;; hdf5) echo 6 ;; roundtrip) echo 7 ;; *) echo 0 ;;
  esac
}

# seed corpora: valid inputs of each reader from the test data (the
# two-file formats joined by a line "%%", as the harness splits them)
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
      { gzip -dc "$src/tests/data/lammps/$p-atoms.dump.gz"; echo '%%'
        gzip -dc "$src/tests/data/lammps/$p-pairs.dump.gz" | head -n 60; } >"$d/$p"
    done ;;
  liggghts)
    { gzip -dc "$src/tests/data/liggghts/atoms.dump.gz" | head -n 80; echo '%%'
      gzip -dc "$src/tests/data/liggghts/pairs.dump.gz" | head -n 80; } >"$d/jam" ;;
  mercury)
    { cat "$src/tests/data/mercury/hand.data"; echo '%%'
      cat "$src/tests/data/mercury/hand.fstat"; } >"$d/hand" ;;
  hdf5)
    for f in "$src"/tests/data/hdf5/*.h5; do
      [ -f "$f" ] && cp "$f" "$d/"
    done ;;
  esac
}

status=0
for n in $names; do
  k=$(number "$n")
  if [ "$k" = 0 ]; then echo "fuzz: unknown harness $n"; exit 2; fi
  bin=$out/fuzz-$n
  # shellcheck disable=SC2086
  "$cc" -g -O1 -fsanitize=fuzzer,address,undefined \
    -fno-sanitize-recover=undefined -DGN_FUZZ_HARNESS="$k" \
    -I"$src/lib" -I"$build" ${FUZZ_CFLAGS:-} "$src/tests/fuzz/fuzz.c" \
    $(for f in $libsrc; do echo "$src/$f"; done) \
    ${FUZZ_LIBS:-} -lz -lm -o "$bin" || { echo "fuzz: $n: build failed"; exit 1; }
  corpus=$out/corpus-$n
  seed "$n" "$corpus"
  # the seeds of the regression cases too
  for f in "$src"/tests/data/fuzz/"$n"-*; do
    [ -f "$f" ] && cp "$f" "$corpus/"
  done
  log=$out/fuzz-$n.log
  nice -n 19 "$bin" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$out/crash-$n-" \
    "$corpus" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  echo "fuzz: $n: ${execs:-?} executions in ${secs} s, ${rate:-?} exec/s (exit $rc)"
  if [ "$rc" != 0 ]; then
    status=1
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$log" | head -n 20
  fi
done
exit $status
