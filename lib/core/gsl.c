/* gsl.c -- granum's GSL error handler (see core/gsl_impl.h). */
#include <config.h>

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include <gsl/gsl_errno.h>

#include "core/gsl_impl.h"

static pthread_once_t install_once = PTHREAD_ONCE_INIT;
/* the handler before granum's: written once under install_once, read-only
 * after it */
static gsl_error_handler_t *previous;
/* granum calls on this thread that are running GSL */
static _Thread_local int depth;

static void
handler(const char *reason, const char *file, int line, int gsl_errno)
{
  if (depth > 0)
    return; /* the GSL function returns gsl_errno; granum maps it */
  if (previous) {
    previous(reason, file, line, gsl_errno);
    return;
  }
  /* GSL's default handler, as gsl_error() would have run it */
  fprintf(stderr, "gsl: %s:%d: ERROR: %s\n", file, line, reason);
  fprintf(stderr, "Default GSL error handler invoked.\n");
  fflush(stderr);
  abort();
}

static void
install(void)
{
  previous = gsl_set_error_handler(&handler);
  if (previous == &handler) /* (cannot happen: installed once) */
    previous = NULL;
}

void
gni_gsl_enter(void)
{
  pthread_once(&install_once, install);
  depth++;
}

void
gni_gsl_leave(void)
{
  depth--;
}
