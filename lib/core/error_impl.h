/* error_impl.h -- private: errno messages for gn_errctx, thread-safe.
 *
 * GNI_STRERROR() may return a static buffer that another thread overwrites
 * (POSIX does not require it to be thread-safe); the library writes errno
 * messages with gni_strerror() into a buffer of the caller's frame:
 *   gn_error_set(e, GN_EIO, path, 0, "cannot open: %s", GNI_STRERROR(errno));
 * (the compound literal lives to the end of the enclosing block). */
#ifndef GNI_ERROR_IMPL_H
#define GNI_ERROR_IMPL_H

#include <stddef.h>
#include "core/error_impl.h"

#define GNI_STRERROR_LEN 128
#define GNI_STRERROR(err)                                                      \
  gni_strerror((err), (char[GNI_STRERROR_LEN]){ 0 }, GNI_STRERROR_LEN)

/* The message for errno value err in buf (len bytes), returned (it may
 * be a static string of the C library rather than buf, as GNU's
 * strerror_r returns; never NULL). */
const char *gni_strerror(int err, char *buf, size_t len);

#endif
