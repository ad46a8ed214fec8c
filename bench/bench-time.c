/* bench-time.c -- time whole processes for the shell benchmarks
 * (bench-jobs.sh, bench-h5md.sh, bench-startup.sh): the figures of each
 * run of a command as the kernel accounts them.
 *
 *   bench-time RUNS OUT CMD [ARG...]
 *
 * runs CMD RUNS times in turn (stdout to OUT, or nowhere when OUT is "-";
 * stderr kept), and prints one line per run:
 *
 *   WALL CPU USER SYS RSS STATUS
 *
 * wall seconds (CLOCK_MONOTONIC from before fork to after wait4), CPU
 * seconds (user + sys of the child from wait4, its threads included), peak
 * resident MiB, the exit status (128 + N after signal N).  The calling
 * script alternates the commands it compares and takes min/median/max. */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench.h"

int
main(int argc, char **argv)
{
  if (argc < 4) {
    fprintf(stderr, "usage: bench-time RUNS OUT CMD [ARG...]\n");
    return 2;
  }
  char *end;
  long runs = strtol(argv[1], &end, 10);
  if (*end || runs < 1 || runs > 100000) {
    fprintf(stderr, "bench-time: RUNS '%s' is not in [1, 100000]\n", argv[1]);
    return 2;
  }
  const char *out = strcmp(argv[2], "-") ? argv[2] : "/dev/null";
  for (long k = 0; k < runs; k++) {
    double t0 = bench_now();
    pid_t pid = fork();
    if (pid < 0) {
      perror("bench-time: fork");
      return 1;
    }
    if (pid == 0) {
      int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0666);
      if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0) {
        fprintf(stderr, "bench-time: %s: %s\n", out, strerror(errno));
        _exit(126);
      }
      close(fd);
      execvp(argv[3], argv + 3);
      fprintf(stderr, "bench-time: %s: %s\n", argv[3], strerror(errno));
      _exit(127);
    }
    int st;
    struct rusage u;
    if (wait4(pid, &st, 0, &u) != pid) {
      perror("bench-time: wait4");
      return 1;
    }
    double wall = bench_now() - t0;
    double us = (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec;
    double sy = (double)u.ru_stime.tv_sec + 1e-6 * (double)u.ru_stime.tv_usec;
    int status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    printf("%.6f %.6f %.6f %.6f %.1f %d\n", wall, us + sy, us, sy,
           (double)u.ru_maxrss / 1024.0, status);
    fflush(stdout);
  }
  return 0;
}
