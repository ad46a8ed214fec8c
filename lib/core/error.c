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

/* Copy src into dst (cap bytes) with every control byte (below 0x20, 0x7f)
 * and every C1 control (U+0080..U+009F, UTF-8 0xc2 0x80..0x9f) written as
 * \xNN: a file name or a token from the input never reaches a terminal
 * raw.  Other bytes, UTF-8 included, are copied; truncated to fit. */
static void
quote_into(char *dst, size_t cap, const char *src)
{
  static const char hex[] = "0123456789abcdef";
  size_t n = 0;
  for (const unsigned char *p = (const unsigned char *)src; *p; p++) {
    int c1 = p[0] == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f;
    if (*p < 0x20 || *p == 0x7f || c1) {
      int k = c1 ? 2 : 1;
      if (n + 4 * k >= cap)
        break;
      for (int j = 0; j < k; j++) {
        dst[n++] = '\\';
        dst[n++] = 'x';
        dst[n++] = hex[p[j] >> 4];
        dst[n++] = hex[p[j] & 15];
      }
      p += k - 1;
    } else {
      if (n + 1 >= cap)
        break;
      dst[n++] = (char)*p;
    }
  }
  dst[n] = '\0';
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
    char f[sizeof e->file]; /* file may be e->file itself */
    snprintf(f, sizeof f, "%s", file);
    quote_into(e->file, sizeof e->file, f);
  } else
    e->file[0] = '\0';
  char raw[GN_ERRCTX_MSGLEN];
  if (fmt) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(raw, sizeof raw, fmt, ap);
    va_end(ap);
  } else {
    snprintf(raw, sizeof raw, "%s", gn_strerror(status));
  }
  quote_into(e->msg, sizeof e->msg, raw);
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
