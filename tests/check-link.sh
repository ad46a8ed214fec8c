#!/bin/sh
# check-link.sh [--static | --static-libs 'LIB...'] CC ARG... -- links a
# check program (Makefile.am, GN_CHECKLINK) with CC ARG..., for the two
# programs the shell tests start thousands of times (issue 8: make check's
# time is mostly process start-up on this machine):
#   --static              the whole program static (tests/tools/numcheck:
#                         843 starts a make check, 3.0 -> 1.8 ms of CPU each)
#   --static-libs 'L...'  each -lL of ARG... linked from its static archive
#                         (-Wl,-Bstatic -lL -Wl,-Bdynamic; tests/granum:
#                         1647 starts, 4.9 -> 3.9 ms each with GSL, zlib and
#                         SUNDIALS static; glibc stays shared: the library
#                         dlopen()s HDF5 and LAPACKE)
# When that link fails (no static archive or libc.a, a sanitizer build:
# gcc refuses -static with -fsanitize=address), the program is linked as
# given, with the linker's messages of that second link only.
mode=
case $1 in
  --static) mode=static; shift ;;
  --static-libs) mode=libs; libs=$2; shift 2 ;;
esac
case $mode in
  static)
    "$@" -static 2>/dev/null && exit 0 ;;
  libs)
    for a do
      shift
      case $a in
        -l*) case " $libs " in *" ${a#-l} "*)
            set -- "$@" -Wl,-Bstatic "$a" -Wl,-Bdynamic; continue ;; esac ;;
      esac
      set -- "$@" "$a"
    done
    "$@" 2>/dev/null && exit 0
    # the same link without the -Bstatic/-Bdynamic pairs added above
    for a do
      shift
      case $a in -Wl,-Bstatic | -Wl,-Bdynamic) continue ;; esac
      set -- "$@" "$a"
    done ;;
esac
exec "$@"
