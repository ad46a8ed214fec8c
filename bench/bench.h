/* bench.h -- helpers shared by the benchmarks (bench/bench-*.c): a clock
 * and a small seeded generator (tests/testutil.h's xorshift), opening a
 * result table.  Header-only, static inline. */
#ifndef GN_BENCH_H
#define GN_BENCH_H

#include <stdint.h>
#include <stdio.h>
#include <time.h>

#include "../tests/testutil.h"

/* The time of clock id in seconds (CLOCK_MONOTONIC: wall time;
 * CLOCK_THREAD_CPUTIME_ID: this thread's CPU time). */
static inline double
bench_clock(clockid_t id)
{
  struct timespec t;
  clock_gettime(id, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Wall time in seconds (CLOCK_MONOTONIC). */
static inline double
bench_now(void)
{
  return bench_clock(CLOCK_MONOTONIC);
}

/* Uniform in [0, 1) with 53 random bits: tu_xorshift64 on *s, which must
 * not be 0. */
static inline double
bench_u01(uint64_t *s)
{
  return (double)(tu_xorshift64(s) >> 11) / 9007199254740992.0;
}

/* Open DIR/NAME for writing, its name left in path[len]; NULL after
 * perror(path) when it cannot be opened. */
static inline FILE *
bench_fopen(char *path, size_t len, const char *dir, const char *name)
{
  snprintf(path, len, "%s/%s", dir, name);
  FILE *fp = fopen(path, "w");
  if (!fp)
    perror(path);
  return fp;
}

#endif
