/* testutil.h -- helpers shared by the C tests (and, for the generator, the
 * benchmarks): a seeded xorshift generator and writing a small input file.
 * Header-only, static inline; next to tap.h, independent of it. */
#ifndef GN_TESTUTIL_H
#define GN_TESTUTIL_H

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

#endif
