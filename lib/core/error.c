/* error.c -- status messages and the error context (see gn_error.h). */
#include <config.h>

#include <stdlib.h>

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <granum/gn_common.h>
#include <granum/gn_error.h>

#include "core/error_impl.h"

const char *
gn_strerror(int status)
{
  switch (status) {
#define GN_ERROR_CASE_(name, value, msg)                                       \
  case name:                                                                   \
    return msg;
    GN_ERROR_LIST(GN_ERROR_CASE_)
#undef GN_ERROR_CASE_
  default:
    return "unknown status";
  }
}

const char *
gn_version(void)
{
  return PACKAGE_VERSION;
}

const char *
gn_datadir(void)
{
  const char *env = getenv("GRANUM_DATADIR");
  return env && *env ? env : GN_DATADIR;
}

void
gn_errctx_clear(gn_errctx *e)
{
  if (!e)
    return;
  e->status = GN_OK;
  e->line = 0;
  e->file[0] = '\0';
  e->msg[0] = '\0';
}

int
gn_error_set(gn_errctx *e, int status, const char *file, long line,
             const char *fmt, ...)
{
  if (!e)
    return status;
  e->status = status;
  e->line = line;
  if (file) {
    strncpy(e->file, file, sizeof e->file - 1);
    e->file[sizeof e->file - 1] = '\0';
  } else {
    e->file[0] = '\0';
  }
  if (fmt) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
  } else {
    snprintf(e->msg, sizeof e->msg, "%s", gn_strerror(status));
  }
  return status;
}

void
gn_errctx_format(const gn_errctx *e, char *buf, size_t len)
{
  if (!buf || len == 0)
    return;
  if (!e) {
    buf[0] = '\0';
    return;
  }
  const char *msg = e->msg[0] ? e->msg : gn_strerror(e->status);
  if (e->file[0] && e->line > 0)
    snprintf(buf, len, "%s:%ld: %s", e->file, e->line, msg);
  else if (e->file[0])
    snprintf(buf, len, "%s: %s", e->file, msg);
  else
    snprintf(buf, len, "%s", msg);
}

const char *
gni_strerror(int err, char *buf, size_t len)
{
  if (!buf || len == 0)
    return "system error";
  buf[0] = '\0';
#if defined(__GLIBC__) && defined(_GNU_SOURCE)
  /* GNU strerror_r: returns the message, buf or a static string */
  const char *m = strerror_r(err, buf, len);
  return m ? m : buf;
#else
  /* POSIX strerror_r: 0 on success */
  if (strerror_r(err, buf, len) != 0)
    snprintf(buf, len, "system error %d", err);
  return buf;
#endif
}
