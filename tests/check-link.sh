#!/bin/sh
# check-link.sh [--fast 'FLAGS'] [--static | --static-libs 'LIB...'] CC ARG...
# -- links a check program (Makefile.am, GN_CHECKLINK) with CC ARG...:
#   --fast 'FLAGS'        FLAGS added to the link (Makefile.am's
#                         GN_CHECK_LDFAST: gold, no debug sections; every
#                         check program, 0.13 -> 0.07 s of CPU a link here)
#   --static              the whole program static (tests/tools/numcheck:
#                         843 starts a make check, 3.0 -> 1.8 ms of CPU each)
#   --static-libs 'L...'  each -lL of ARG... linked from its static archive
#                         (-Wl,-Bstatic -lL -Wl,-Bdynamic; tests/granum:
#                         1647 starts, 4.9 -> 3.9 ms each with GSL, zlib and
#                         SUNDIALS static; glibc stays shared: the library
#                         dlopen()s HDF5 and LAPACKE)
# When a link fails (no gold, no static archive or libc.a, a sanitizer
# build: gcc refuses -static with -fsanitize=address), the next is tried:
# without FLAGS, then as given, with the linker's messages of that last
# link only.
fast=
case $1 in
  --fast) fast=$2; shift 2 ;;
esac
mode=
case $1 in
  --static) mode=static; shift ;;
  --static-libs) mode=libs; libs=$2; shift 2 ;;
esac
# try ARG...: the link ARG... in the mode, quietly
try() {
  case $mode in
    static) "$@" -static 2>/dev/null; return ;;
    libs)
      for a do
        shift
        case $a in
          -l*) case " $libs " in *" ${a#-l} "*)
              set -- "$@" -Wl,-Bstatic "$a" -Wl,-Bdynamic; continue ;; esac ;;
        esac
        set -- "$@" "$a"
      done ;;
  esac
  "$@" 2>/dev/null
}
# shellcheck disable=SC2086 # FLAGS are words
if [ -n "$fast" ]; then try "$@" $fast && exit 0; fi
if [ -n "$mode" ]; then try "$@" && exit 0; fi
exec "$@"
