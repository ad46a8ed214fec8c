# configure.ac -- granum, a C toolkit for granular micro-macro mechanics
AC_PREREQ([2.69])
AC_INIT([granum], [0.1.0], [], [granum])
AC_CONFIG_SRCDIR([lib/granum/gn_error.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AC_REQUIRE_AUX_FILE([tap-driver.sh])
AM_INIT_AUTOMAKE([1.16 foreign subdir-objects -Wall -Wno-portability color-tests])
AM_SILENT_RULES([yes])

AC_PROG_CC
AC_USE_SYSTEM_EXTENSIONS
# 64-bit off_t on 32-bit systems too (the .vti writer seeks past 2 GiB;
# the readers take files of any size); no public header uses off_t
AC_SYS_LARGEFILE
# OpenMP for the DEM kernel's threads (granum dem --threads, lib/dem/dem.c):
# on where the compiler has it, --disable-openmp for a serial build (then
# --threads accepts 1 only).  OPENMP_CFLAGS goes into AM_CFLAGS (compile and
# link); the code at one thread is the serial code either way.
AC_OPENMP
AM_PROG_AR
LT_INIT
PKG_PROG_PKG_CONFIG
AC_PROG_AWK
AC_PROG_SED

# ---- dependencies (Debian package named in each message) -------------------
PKG_CHECK_MODULES([GSL], [gsl >= 2.5], [],
  [AC_MSG_ERROR([GSL (>= 2.5) not found: install the Debian package libgsl-dev])])
PKG_CHECK_MODULES([LAPACKE], [lapacke], [],
  [AC_CHECK_HEADER([lapacke.h], [],
     [AC_MSG_ERROR([LAPACKE not found: install the Debian package liblapacke-dev])])
   AC_CHECK_LIB([lapacke], [LAPACKE_dsyevr], [LAPACKE_LIBS="-llapacke -llapack"],
     [AC_MSG_ERROR([LAPACKE not found: install the Debian package liblapacke-dev])], [-llapack])])
# The serial HDF5 first: Debian's plain "hdf5" module is the Open MPI build,
# which would make every granum process load Open MPI (about 45 more shared
# libraries) for nothing -- granum does no parallel I/O.
PKG_CHECK_MODULES([HDF5], [hdf5-serial], [],
  [PKG_CHECK_MODULES([HDF5], [hdf5], [],
     [AC_MSG_ERROR([HDF5 not found: install the Debian package libhdf5-dev])])])
# libhdf5 and liblapacke are loaded at their first call (lib/io/hdf5_load.c,
# lib/core/lapacke_load.c), not at start-up: libhdf5's dependencies (libcurl
# and its TLS, Kerberos and LDAP libraries, for the S3 driver) were 9 ms of
# every granum process, liblapacke's BLAS (OpenBLAS) some 7 more.  Each is
# found by the soname that a program linked with its LIBS names; without
# objdump or dlopen, libgranum links them as usual.
AC_SEARCH_LIBS([dlopen], [dl])
AC_CHECK_TOOL([OBJDUMP], [objdump], [])
# GN_SONAME(VAR, LIBS, CFLAGS, HEADER, CALL, PATTERN): the NEEDED entry
# matching PATTERN of a program linked with LIBS that makes CALL, or no.
AC_DEFUN([GN_SONAME],
  [AC_CACHE_CHECK([the soname of $6 to load at its first call], [$1],
    [$1=no
     save_LIBS=$LIBS; save_CPPFLAGS=$CPPFLAGS
     LIBS="$2 $LIBS"; CPPFLAGS="$3 $CPPFLAGS"
     AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <$4>]], [[$5;]])],
       [AS_IF([test -n "$OBJDUMP" && test "x$ac_cv_search_dlopen" != xno],
          [gn_so=`$OBJDUMP -p conftest$EXEEXT 2>/dev/null |
             $AWK '$[]1 == "NEEDED" && $[]2 ~ /^$6/ { print $[]2; exit }'`
           AS_IF([test -n "$gn_so"], [$1=$gn_so])])])
     LIBS=$save_LIBS; CPPFLAGS=$save_CPPFLAGS])])
GN_SONAME([gn_cv_hdf5_soname], [$HDF5_LIBS], [$HDF5_CFLAGS], [hdf5.h],
  [return H5open()], [libhdf5])
AS_IF([test "x$gn_cv_hdf5_soname" != xno],
  [AC_DEFINE_UNQUOTED([GN_HDF5_SONAME], ["$gn_cv_hdf5_soname"],
     [the libhdf5 loaded at the first HDF5 call])
   GN_HDF5_LINK=""],
  [GN_HDF5_LINK='$(HDF5_LIBS)'])
AM_CONDITIONAL([GN_HDF5_LAZY], [test -z "$GN_HDF5_LINK"])
AC_SUBST([GN_HDF5_LINK])
GN_SONAME([gn_cv_lapacke_soname], [$LAPACKE_LIBS], [$LAPACKE_CFLAGS],
  [lapacke.h], [return (int)LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 0, 0, 0, 1, 0, 1)],
  [liblapacke])
AS_IF([test "x$gn_cv_lapacke_soname" != xno],
  [AC_DEFINE_UNQUOTED([GN_LAPACKE_SONAME], ["$gn_cv_lapacke_soname"],
     [the liblapacke loaded at the first LAPACKE call])
   GN_LAPACKE_LINK=""],
  [GN_LAPACKE_LINK='$(LAPACKE_LIBS)'])
AM_CONDITIONAL([GN_LAPACKE_LAZY], [test -z "$GN_LAPACKE_LINK"])
AC_SUBST([GN_LAPACKE_LINK])
PKG_CHECK_MODULES([ZLIB], [zlib], [],
  [AC_MSG_ERROR([zlib not found: install the Debian package zlib1g-dev])])

# SUNDIALS ships no .pc file in Debian: look for the header and the libraries.
save_LIBS=$LIBS
AC_CHECK_HEADER([cvode/cvode.h], [],
  [AC_MSG_ERROR([SUNDIALS CVODE headers not found: install the Debian package libsundials-dev])])
AC_CHECK_HEADER([nvector/nvector_serial.h], [],
  [AC_MSG_ERROR([SUNDIALS serial N_Vector not found: install the Debian package libsundials-dev])])
AC_CHECK_LIB([sundials_nvecserial], [N_VNew_Serial], [],
  [AC_MSG_ERROR([libsundials_nvecserial not found: install the Debian package libsundials-dev])])
AC_CHECK_LIB([sundials_cvode], [CVodeCreate], [],
  [AC_MSG_ERROR([libsundials_cvode not found: install the Debian package libsundials-dev])])
LIBS=$save_LIBS
SUNDIALS_LIBS="-lsundials_cvode -lsundials_nvecserial"
AC_SUBST([SUNDIALS_LIBS])

AC_CHECK_LIB([m], [cos])

# Optional programs: gnuplot (charts in make bench / reports), python3 with numpy
# (peer of the parser benchmark), lmp (LAMMPS interop test).
AC_PATH_PROG([GNUPLOT], [gnuplot], [])
AC_PATH_PROG([LMP], [lmp], [])
# make format / format-check: the style is fixed with clang-format 14 (Debian
# 12); make lint: cppcheck.
AC_CHECK_PROGS([CLANG_FORMAT], [clang-format-14 clang-format], [clang-format])
AC_CHECK_PROGS([CPPCHECK], [cppcheck], [cppcheck])

# ---- compiler switches -----------------------------------------------------
WARN_CFLAGS="-std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter"
AC_ARG_ENABLE([werror],
  [AS_HELP_STRING([--enable-werror], [treat compiler warnings as errors (CI)])],
  [], [enable_werror=no])
AS_IF([test "x$enable_werror" = xyes], [WARN_CFLAGS="$WARN_CFLAGS -Werror"])
AC_SUBST([WARN_CFLAGS])

SAN_CFLAGS=""
AC_ARG_ENABLE([asan],
  [AS_HELP_STRING([--enable-asan], [build with AddressSanitizer])],
  [], [enable_asan=no])
AC_ARG_ENABLE([ubsan],
  [AS_HELP_STRING([--enable-ubsan], [build with UndefinedBehaviorSanitizer (abort on error)])],
  [], [enable_ubsan=no])
AS_IF([test "x$enable_asan" = xyes],
  [SAN_CFLAGS="$SAN_CFLAGS -fsanitize=address -fno-omit-frame-pointer"])
AS_IF([test "x$enable_ubsan" = xyes],
  [SAN_CFLAGS="$SAN_CFLAGS -fsanitize=undefined -fno-sanitize-recover=undefined"])
AS_IF([test -n "$SAN_CFLAGS"], [SAN_CFLAGS="$SAN_CFLAGS -g -O1"])
AC_SUBST([SAN_CFLAGS])

AC_CONFIG_FILES([Makefile granum.pc])
# config.status writes stamp-h1 after config.h, so that stamp-h1 is the
# newer and make runs config.h's rule (a no-op) on every invocation; under
# make -jN that pending recipe holds every C test behind all the shell
# tests, whatever TESTS's order (the long ones then run last, alone).
# The stamp takes config.h's time: equal times are up to date.
AC_CONFIG_COMMANDS([stamp-h1-time], [if test -f stamp-h1; then touch -r config.h stamp-h1; fi])
AC_OUTPUT

AC_MSG_NOTICE([
  granum $PACKAGE_VERSION
  prefix:     $prefix
  CFLAGS:     $CFLAGS $WARN_CFLAGS $SAN_CFLAGS
  OpenMP:     ${OPENMP_CFLAGS:-no (granum dem --threads 1 only)}
  gnuplot:    ${GNUPLOT:-no (charts skipped)}
  lmp:        ${LMP:-no (LAMMPS interop test skipped)}
])
