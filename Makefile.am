## Makefile.am -- granum, non-recursive.  Each module adds itself in its own
## fragment mk/<module>.am (sources, headers, tests, man pages, benchmarks),
## so that modules can be added without touching this file.

ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -I$(top_srcdir)/lib -I$(top_srcdir)/tools -I$(top_builddir) \
	$(GSL_CFLAGS) $(LAPACKE_CFLAGS) $(HDF5_CFLAGS) $(ZLIB_CFLAGS) \
	-DGN_DATADIR='"$(pkgdatadir)/data"'
AM_CFLAGS = $(WARN_CFLAGS) $(SAN_CFLAGS) $(OPENMP_CFLAGS)
# -no-install: the test and benchmark programs are linked to run in place
# (an rpath to lib/.libs) instead of through a libtool wrapper script.  The
# installed targets set their own LDFLAGS without it.
AM_LDFLAGS = $(SAN_CFLAGS) -no-install

# ---- the library -----------------------------------------------------------
lib_LTLIBRARIES = lib/libgranum.la
lib_libgranum_la_SOURCES = lib/core/error.c lib/core/table.c lib/core/outfile.c lib/core/gsl.c \
	lib/core/enum.c lib/core/dl.c lib/core/mem.c
lib_libgranum_la_LIBADD = $(GSL_LIBS) $(GN_LAPACKE_LINK) $(GN_HDF5_LINK) \
	$(ZLIB_LIBS) $(SUNDIALS_LIBS) -lm
# only the public names (gn_*): private cross-file helpers are gni_*
lib_libgranum_la_LDFLAGS = -version-info 0:0:0 -export-symbols-regex '^gn_' \
	$(SAN_CFLAGS)

# liblapacke loaded at the first LAPACKE call (configure: GN_LAPACKE_SONAME)
if GN_LAPACKE_LAZY
lib_libgranum_la_SOURCES += lib/core/lapacke_load.c
endif
granumincludedir = $(includedir)/granum
granuminclude_HEADERS = lib/granum/granum.h lib/granum/gn_error.h lib/granum/gn_common.h \
	lib/granum/gn_table.h
noinst_HEADERS = lib/core/gzin_impl.h lib/core/outfile_impl.h lib/core/util_impl.h lib/core/gsl_impl.h lib/core/error_impl.h lib/core/enum_impl.h lib/core/dl_impl.h lib/core/mem_impl.h lib/core/box_impl.h bench/bench.h tests/testutil.h

pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = granum.pc

# ---- the front command -----------------------------------------------------
bin_PROGRAMS = tools/granum
tools_granum_SOURCES = tools/granum.c tools/cli.c tools/cli.h tools/loop.c \
	tools/commands.def
tools_granum_LDADD = lib/libgranum.la $(GSL_LIBS) $(ZLIB_LIBS) -lpthread -lm
tools_granum_LDFLAGS = $(SAN_CFLAGS)
# the same program for the shell tests: linked like the check programs
# (GN_CHECKLINK, below), so that each of their thousand-odd granum calls
# runs the binary itself, not libtool's wrapper script (a shell that execs
# it: 3 processes a call).  The objects are tools/granum's.
check_PROGRAMS = tests/granum
tests_granum_SOURCES = $(tools_granum_SOURCES)
tests_granum_LDADD = $(GN_CHECKLIBS) -lpthread
tests_granum_LINK = $(GN_CHECKLINK_LIBS) 'gsl gslcblas z sundials_cvode sundials_nvecserial' $(GN_CHECKLINK_CMD)

# ---- man pages, data -------------------------------------------------------
dist_man1_MANS = man/granum.1
dist_man3_MANS = man/libgranum.3
dist_man5_MANS =
# the papers' tables in $(pkgdatadir)/data, the bundled example in
# $(pkgdatadir)/examples (the library finds the tables with gn_datadir():
# $GRANUM_DATADIR, else $(pkgdatadir)/data; make check sets GRANUM_DATADIR
# to the source tree's share/data)
gndatadir = $(pkgdatadir)/data
dist_gndata_DATA =
gnexamplesdir = $(pkgdatadir)/examples
# the input files the man pages' EXAMPLES read (with the modules' own:
# mk/tensor.am's stress-uniaxial.tsv) and the demo scripts, installed flat:
# every example runs in a copy of $(gnexamplesdir) (granum(1), FILES), and
# tests/tools/examples.sh runs them in a copy of what
# make install-dist_gnexamplesDATA installs
dist_gnexamples_DATA = tests/data/state-example.dump tests/data/state-random.dump \
	tests/data/lammps/hooke-atoms.dump.gz tests/data/lammps/hooke-pairs.dump.gz \
	tests/data/lammps/tri-atoms.0.dump.gz tests/data/lammps/tri-atoms.1.dump.gz \
	tests/data/lammps/tri-pairs.0.dump.gz tests/data/lammps/tri-pairs.1.dump.gz \
	tests/data/model/uniaxial-state.tsv tests/data/moduli-bc.tsv \
	tests/data/poly-radii.tsv tests/data/tensor-example.tsv \
	share/data/kumar2014-tableA1-uni.tsv share/examples/demo-dem.sh \
	share/examples/demo-tensor.sh share/examples/demo-report.sh
# the YADE exporter's usage comment (mk/io.am's yadedir) names the
# directory it is installed in, not the default prefix's (the directory's
# \, & and | escaped for sed's replacement: a prefix may contain them)
install-data-hook:
	@f='$(DESTDIR)$(yadedir)/granum_export.py'; \
	d=$$(printf '%s\n' '$(yadedir)' | sed 's/[\\&|]/\\&/g'); \
	sed "s|/usr/local/share/granum/yade|$$d|g" "$$f" > "$$f.tmp" \
	  && mv "$$f.tmp" "$$f"
# the installed data files (tests/tools/install.sh, TESTS below)
GN_INSTALL_TESTS = tests/tools/install.sh

# ---- tests (TAP: every assertion is counted) -------------------------------
TEST_EXTENSIONS = .sh
# The shell tests and the TAP driver are POSIX sh scripts (#!/bin/sh) and
# run under /bin/sh, not $(SHELL) (configure's choice, bash here): most of
# a shell test's own CPU time is forking itself for each command, and
# dash's forks and start-up are cheaper than bash's (state.sh 5.4 -> 3.8 s
# of CPU, manpages.sh 5.4 -> 4.0 s; the same assertions, all pass).
GN_TEST_SHELL = /bin/sh
# automake's recipes that run the tests (one a test: its .log) and sum
# them up (check-TESTS, test-suite.log) run under it too, not $(SHELL)
# (bash): 67 -> 54 ms of CPU a test, 20 one-line tests timed
%.log check-TESTS: SHELL = $(GN_TEST_SHELL)
# make check GN_TIMELINE=FILE: each test's start, end and CPU time appended
# to FILE (tests/timeline.sh around the driver; see below)
GN_TIMELINE_WRAP = $(if $(GN_TIMELINE),$(GN_TEST_SHELL) $(top_srcdir)/tests/timeline.sh)
LOG_DRIVER = $(GN_TIMELINE_WRAP) env AM_TAP_AWK='$(AWK)' $(GN_TEST_SHELL) $(top_srcdir)/build-aux/tap-driver.sh
SH_LOG_DRIVER = $(LOG_DRIVER)
SH_LOG_COMPILER = $(GN_TEST_SHELL)
# OMP_WAIT_POLICY=passive: libgomp's idle threads sleep instead of spinning
# (the default spins ~300 000 times at every barrier: on a loaded 2-core
# machine dem.sh's and test-dem's --threads 2/3 runs then took 52 s of CPU
# instead of 10 s, the results bit for bit the same).  OMPI_MCA_ess_singleton_isolated=1: the
# peers (Debian's lmp and liggghts are Open MPI builds) start as an MPI
# singleton without forking an orted daemon (0.21 -> 0.10 s of CPU and
# 1.3 -> 0.6 s of wall a start here; they run one process either way).
# OMPI_MCA_pml=ob1, OMPI_MCA_osc=^ucx: without UCX, which Open MPI's
# default PML and one-sided layers start and probe at MPI_Init (a LAMMPS
# start on an empty box: 0.54 -> 0.33 s of wall, 90 -> 82 ms of CPU; the
# five peer tests' wall sum 30.7, 28.5 -> 23.9, 25.8 s at load 10, the
# same 353 passes); one process uses no network either way.
# The tests' scratch files (lib.sh's $TMPD, testutil.h's directories,
# Python's tempfile) go to $TMPDIR when it is set, else to /dev/shm when
# it is a writable directory with 2 GB free (h5md.sh alone holds ~570 MB
# there at its peak) that runs programs (Docker mounts /dev/shm noexec:
# report.sh runs a stand-in gnuplot from $TMPD), else to /tmp
# (make check GN_SHM=DIR tries DIR instead of /dev/shm).  tmpfs, not the disk: the h5md,
# h5corrupt and inputs corpora are thousands of small files; h5md.sh,
# h5corrupt.sh, inputs.sh and examples.sh took 8.5 -> 6.5 s of system CPU
# (user unchanged) and 104/86 -> 57/61 s of wall at load 16 (the disk
# shared with the other builds' writes).
GN_SHM = /dev/shm
GN_TEST_TMPDIR := $(shell d=`mktemp -d '$(GN_SHM)/granum-check.XXXXXX' 2>/dev/null` \
	|| exit 0; printf '\043!/bin/sh\n' > "$$d/x" && chmod +x "$$d/x" \
	&& "$$d/x" 2>/dev/null && df -Pk '$(GN_SHM)' 2>/dev/null \
	| awk 'NR == 2 && $$4 > 2097152 { print "$(GN_SHM)" }'; rm -rf "$$d")
AM_TESTS_ENVIRONMENT = \
	test -n "$${TMPDIR-}" || test -z '$(GN_TEST_TMPDIR)' \
	  || { TMPDIR='$(GN_TEST_TMPDIR)'; export TMPDIR; }; \
	GRANUM='$(abs_top_builddir)/tests/granum'; export GRANUM; \
	top_srcdir='$(abs_top_srcdir)'; export top_srcdir; \
	top_builddir='$(abs_top_builddir)'; export top_builddir; \
	GRANUM_DATADIR='$(abs_top_srcdir)/share/data'; export GRANUM_DATADIR; \
	LMP='$(LMP)'; export LMP; \
	OMP_WAIT_POLICY=passive; export OMP_WAIT_POLICY; \
	OMPI_MCA_ess_singleton_isolated=1; export OMPI_MCA_ess_singleton_isolated; \
	OMPI_MCA_pml=ob1; export OMPI_MCA_pml; OMPI_MCA_osc='^ucx'; export OMPI_MCA_osc; \
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=0; export ASAN_OPTIONS; \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1; export UBSAN_OPTIONS;
check_PROGRAMS += tests/test-table tests/tools/numcheck tests/test-gsl-handler \
	tests/test-enum
tests_test_enum_LDADD = $(GN_CHECKLIBS)
tests_test_enum_LINK = $(GN_CHECKLINK)
tests_test_gsl_handler_LDADD = $(GN_CHECKLIBS)
tests_test_gsl_handler_LINK = $(GN_CHECKLINK)
tests_test_table_LDADD = $(GN_CHECKLIBS)
tests_test_table_LINK = $(GN_CHECKLINK)
# the shell tests' numeric checks (near, lt, ... of tests/tools/lib.sh)
tests_tools_numcheck_LDADD = -lm
tests_tools_numcheck_LINK = $(GN_CHECKLINK_STATIC) $(GN_CHECKLINK_CMD)
# make -jN starts the tests in the order of TESTS: the longest first, so
# that none of them runs alone at the end.  A module adds its long ones
# (more than ~1.5 s of CPU: gnuplot and chromium, a corpus of damaged
# files, DEM runs, the C tests that hold 1e5 random values against glibc)
# to GN_TESTS_LONG, the others to TESTS; the longest of all
# (report.sh: 12-16 s of CPU and of wall, chromium's and the signal cases'
# waits) is GN_TESTS_FIRST.
# make check's time (issue 8: under 40 s wall on an idle machine, as the
# README's quick start runs it).  31cb989, idle (load < 0.3): the first
# make -j2 check after make (it also builds the check programs) 41.6 s wall
# (48.1 s user, 26.1 s sys), reruns 36.3 s (40.8 user, 22.1 sys).  Then the
# scratch files moved to tmpfs (GN_TEST_TMPDIR, above): under load 20 the
# whole make check took 89.6 -> 87.6 s of CPU; its idle wall not measured.
# Measure in a fresh clone on an idle machine, TMPDIR unset:
#   ./bootstrap && ./configure -q && make -j2 \
#   && /usr/bin/time -f '%e s wall %U user %S sys' make -j2 check GN_TIMELINE=$PWD/tl.txt
# (TMPDIR=/tmp make ... for the disk); tl.txt, sorted by its second column,
# is the per-test timeline (tests/timeline.sh) whose critical path
# and idle slots say where the wall time goes.
GN_TESTS_FIRST =
GN_TESTS_LONG = tests/tools/examples.sh tests/tools/manpages.sh tests/test-table
TESTS = $(GN_TESTS_FIRST) $(GN_TESTS_LONG) tests/tools/numcheck.sh \
	tests/tools/front.sh
# the library contract: exported symbols = the headers; GSL never aborts
TESTS += tests/tools/symbols.sh tests/test-gsl-handler tests/test-enum
TESTS += $(GN_INSTALL_TESTS)
EXTRA_DIST = bootstrap deps.txt granum.pc.in README.md HACKING .ci/run .ci/install tests/install/extern.c \
	tests/timeline.sh tests/check-link.sh \
	tests/tap.h tests/tools/lib.sh $(filter %.sh,$(TESTS))
GN_TESTLIBS = lib/libgranum.la $(GSL_LIBS) $(LAPACKE_LIBS) -lm
# The check programs are linked by the compiler itself against the static
# archive that libtool makes of the library (lib/.libs/libgranum.a, built
# unless configure --disable-static), not through libtool's link mode: its
# shell script took 0.43 s of CPU a link here, the compiler's link 0.08 s
# (28 programs: 12 s of make check's CPU).  The man page's example programs
# (tests/libex, linked as a user's) and the benchmarks keep GN_TESTLIBS,
# the shared library through libtool.
GN_CHECKLIBS = lib/.libs/libgranum.a $(lib_libgranum_la_LIBADD) $(LAPACKE_LIBS)
# Every check program is linked through tests/check-link.sh, which adds
# GN_CHECK_LDFAST and links again without it when that fails (no gold):
# gold instead of ld.bfd, and no debug sections in the program (-S: the
# library's objects are compiled with -g), 0.13 -> 0.07 s of CPU a link
# (test-dem), 0.24 -> 0.13 s for tests/granum.  To debug a check program:
# make check GN_CHECK_LDFAST= CFLAGS='-g -O0' (CFLAGS below).  A
# sanitizer build (--enable-asan/--enable-ubsan) keeps the debug sections
# and the tests' -g: its reports name the file and line of each frame.
GN_CHECK_LDFAST = -fuse-ld=gold $(if $(SAN_CFLAGS),,-Wl,-S)
GN_CHECKLINK_SH = $(GN_TEST_SHELL) $(top_srcdir)/tests/check-link.sh --fast '$(GN_CHECK_LDFAST)'
GN_CHECKLINK_CMD = $(CCLD) $(AM_CFLAGS) $(CFLAGS) $(LDFLAGS) -o $@
GN_CHECKLINK = $(GN_CHECKLINK_SH) $(GN_CHECKLINK_CMD)
# tests/granum and tests/tools/numcheck, which the shell tests start
# thousands of times: numcheck static, granum with GSL, zlib and SUNDIALS
# from their static archives (each falls back to GN_CHECKLINK's link when
# that fails)
GN_CHECKLINK_STATIC = $(GN_CHECKLINK_SH) --static
GN_CHECKLINK_LIBS = $(GN_CHECKLINK_SH) --static-libs
# The programs that link the shared library (the man page's examples,
# linked as a user's; the HDF5 tests, mk/io.am) link it as libtool's
# -no-install link does (lib/.libs/libgranum.so and an rpath to it), by
# the compiler (GN_SHLINK) instead of libtool's script: 0.50 -> 0.07 s
# of CPU a link.  Their _DEPENDENCIES name the library.
GN_SHLIBS = -L$(top_builddir)/lib/.libs -lgranum $(GSL_LIBS) $(LAPACKE_LIBS) -lm
GN_SHLINK = $(GN_CHECKLINK) -Wl,-rpath,$(abs_top_builddir)/lib/.libs
# The check programs' own sources (tests/**/*.c: the test drivers and the
# man page's example programs; the library and the tools they test keep
# CFLAGS as given) are compiled with -Og after CFLAGS (the last -O wins):
# compiling the 28 of them took 11.3 s of CPU at -O2, 7.0 s at -Og, and
# their run times are the same but test-cg's (its reference quadrature is
# the test's own code: 0.42 -> 1.0 s), which keeps -O2.  -Og keeps the
# warnings that need the optimiser (-Wmaybe-uninitialized; all compile
# with -Werror).  They carry no debug information (-g0: the 29 objects
# 7.96 -> 6.45 s of CPU at -Og).  CFLAGS given on make's command line is
# used as given.
tests/%.o: CFLAGS += -Og $(if $(SAN_CFLAGS),,-g0)
tests/test-cg.o: CFLAGS += -O2
# libtool writes the archive before the .la: given the .la's time, the
# archive is up to date and this recipe does not run on every make (a
# pending recipe holds the C tests behind all the shell tests under -jN).
lib/.libs/libgranum.a: lib/libgranum.la
	@test -f $@ || { echo "$@ missing: make check links its programs against the static library (configure without --disable-static)" >&2; exit 1; }
	@touch -r lib/libgranum.la $@

# ---- benchmarks (never part of make check) ---------------------------------
GN_BENCHES =
EXTRA_PROGRAMS =
GN_BENCH_SH =
# the shell benchmarks' helpers (timing, alternating runs, the lattice scene)
EXTRA_DIST += bench/lib.sh
.PHONY: bench demo
bench: $(GN_BENCHES) bench/bench-time tools/granum tests/granum
	@mkdir -p bench/out
	@for b in $(GN_BENCHES); do \
	  echo "== $$b"; top_srcdir=$(abs_top_srcdir) \
	  GRANUM_DATADIR=$(abs_top_srcdir)/share/data ./$$b bench/out || exit 1; done
	@for s in $(GN_BENCH_SH); do \
	  echo "== $$s"; GRANUM=$(abs_top_builddir)/tests/granum \
	  BENCH_TIME=$(abs_top_builddir)/bench/bench-time \
	  BENCH_THROUGHPUT=$(abs_top_builddir)/bench/bench-throughput \
	  GRANUM_DATADIR=$(abs_top_srcdir)/share/data \
	  $(SHELL) $(srcdir)/$$s bench/out || exit 1; done
# the whole-process timer of the shell benchmarks (bench/bench-time.c)
EXTRA_PROGRAMS += bench/bench-time
CLEANFILES = $(GN_BENCHES) bench/bench-time
clean-local:
	-rm -rf bench/out demo-out fuzz

# ---- the demo: the main job on the bundled example -------------------------
# (the source tree's data tables unless GRANUM_DATADIR is set: the demo runs
# before make install, and its report needs kumar-2014's tables)
DEMO_STEPS =
demo: tools/granum
	@mkdir -p demo-out
	@for s in $(DEMO_STEPS); do \
	  GRANUM=$(abs_top_builddir)/tools/granum srcdir=$(abs_top_srcdir) \
	  GRANUM_DATADIR="$${GRANUM_DATADIR:-$(abs_top_srcdir)/share/data}" \
	  $(SHELL) $(srcdir)/$$s demo-out || exit 1; done
	@echo "demo: done (the page: demo-out/report/index.html)"

# ---- modules ---------------------------------------------------------------
include mk/tensor.am
include mk/moduli.am
include mk/poly.am
include mk/jam.am
include mk/snapshot.am
include mk/io.am
include mk/dem.am
include mk/polar.am
include mk/model.am
include mk/peers.am
include mk/report.am
include mk/cg.am
include mk/libexamples.am
# the demo's last step holds the DEM run against the theory (after all the
# steps the modules add)
DEMO_STEPS += share/examples/demo-report.sh
EXTRA_DIST += share/examples/demo-report.sh
# the README's screenshot of the demo's page, remade by hand after make demo
EXTRA_DIST += share/examples/report-screenshot.sh share/examples/report-screenshot.png
EXTRA_DIST += mk/tensor.am mk/moduli.am mk/poly.am mk/jam.am \
	mk/snapshot.am mk/io.am mk/dem.am mk/polar.am mk/model.am mk/peers.am mk/report.am mk/cg.am \
	mk/libexamples.am

# ---- lint and format -------------------------------------------------------
# make lint: cppcheck over the library and the tools.  make format rewrites
# the C files with clang-format 14 (Debian 12's clang-format); make
# format-check only reports the files that differ (CI runs it).  Generated
# reference tables (tests/*-ref.h) are left as their generators write them.
GN_FORMAT_FILES = $(filter-out %-ref.h,$(wildcard $(srcdir)/lib/*.[ch] \
	$(srcdir)/lib/*/*.[ch] $(srcdir)/tools/*.[ch] $(srcdir)/tests/*.[ch] \
	$(srcdir)/tests/tools/*.c $(srcdir)/tests/fuzz/*.c $(srcdir)/bench/*.[ch]))
GN_CLANG_FORMAT_VERSION = 14
.PHONY: lint format format-check format-version
lint:
	$(CPPCHECK) --quiet --error-exitcode=1 --std=c11 --enable=warning,portability \
	  --inline-suppr -I$(srcdir)/lib -I$(srcdir)/tools -I$(top_builddir) \
	  -D__GNUC__ $(srcdir)/lib $(srcdir)/tools
format-version:
	@v=`$(CLANG_FORMAT) --version | sed -n 's/.*version \([0-9]*\)\..*/\1/p'`; \
	if test "x$$v" != "x$(GN_CLANG_FORMAT_VERSION)"; then \
	  echo "format: $(CLANG_FORMAT) is version '$$v', the style is fixed with version $(GN_CLANG_FORMAT_VERSION) (Debian 12: apt-get install clang-format-14; make CLANG_FORMAT=clang-format-14)" >&2; \
	  exit 1; fi
format: format-version
	$(CLANG_FORMAT) -i $(GN_FORMAT_FILES)
format-check: format-version
	@bad=0; for f in $(GN_FORMAT_FILES); do \
	  $(CLANG_FORMAT) "$$f" | cmp -s - "$$f" || { echo "format-check: $$f differs from $(CLANG_FORMAT) (make format)"; bad=1; }; \
	done; test $$bad = 0
EXTRA_DIST += .clang-format
