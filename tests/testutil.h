/* testutil.h -- helpers shared by the C tests (and, for the generator, the
 * benchmarks): seeded xorshift generators, the files of a scratch
 * directory (making it, the names of its files, writing one, removing it),
 * a LAMMPS dump reader (after <granum/gn_io.h>).
 * Header-only, static inline; next to tap.h, independent of it. */
#ifndef GN_TESTUTIL_H
#define GN_TESTUTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* Marsaglia's xorshift64 (13, 7, 17): advances *s (not 0) and returns it. */
static inline uint64_t
tu_xorshift64(uint64_t *s)
{
  *s ^= *s << 13;
  *s ^= *s >> 7;
  *s ^= *s << 17;
  return *s;
}

/* xorshift64* (12, 25, 27; Vigna's multiplier): advances *s (not 0) and
 * returns the scrambled output. */
static inline uint64_t
tu_xorshift64star(uint64_t *s)
{
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return *s * 0x2545f4914f6cdd1du;
}

/* DIR/NAME in one of 8 rotating buffers (so that up to 8 names can be in use
 * at once, e.g. as the arguments of one call). */
static inline const char *
tu_path(const char *dir, const char *name)
{
  static char buf[8][512];
  static int k = 0;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

/* A new scratch directory $TMPDIR/NAME.XXXXXX (/tmp when TMPDIR is unset or
 * empty) into dir[len]; one that cannot be made is a hard error of the test
 * itself (exit 99, the TAP driver's ERROR).  tu_rmtree removes it. */
static inline void
tu_scratch(char *dir, size_t len, const char *name)
{
  const char *td = getenv("TMPDIR");
  snprintf(dir, len, "%s/%s.XXXXXX", td && *td ? td : "/tmp", name);
  if (!mkdtemp(dir)) {
    perror(dir);
    exit(99);
  }
}

/* rm -rf DIR (a mkdtemp'ed scratch directory); 0 when it went. */
static inline int
tu_rmtree(const char *dir)
{
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* Write text to path; a file that cannot be written is a hard error of the
 * test itself (exit 99, the TAP driver's ERROR). */
static inline void
tu_put(const char *path, const char *text)
{
  FILE *f = fopen(path, "w");
  if (!f) {
    perror(path);
    exit(99);
  }
  fputs(text, f);
  fclose(f);
}

/* The larger of a running maximum M and a new error E, NaN once either is
   NaN (fmax and `if (e > m) m = e` drop a NaN, so that a final
   `m <= tol` would pass on NaN values). */
static inline double
tu_maxerr(double m, double e)
{
  return (isnan(m) || isnan(e)) ? NAN : (e > m ? e : m);
}

#ifdef GN_IO_H /* after <granum/gn_io.h> */
/* A LAMMPS reader of the dump atoms (and pairs, the dump local, may be
 * NULL) with a preset or a --map text (each may be NULL). */
static inline void
tu_lammps_opts(gn_io_reader_opts *o, const char *atoms, const char *pairs,
               const char *preset, const char *map)
{
  gn_io_reader_opts_init(o);
  o->format = GN_IO_FORMAT_LAMMPS;
  o->path = atoms;
  o->path2 = pairs;
  o->preset = preset;
  o->map = map;
}
static inline int
tu_open_lammps(gn_io_reader **r, const char *atoms, const char *pairs,
               const char *preset, const char *map, gn_errctx *e)
{
  gn_io_reader_opts o;
  tu_lammps_opts(&o, atoms, pairs, preset, map);
  return gn_io_reader_open(r, &o, e);
}
#endif

#endif
