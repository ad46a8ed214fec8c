/* gn_error.h -- status codes, messages and the caller-owned error context.
 *
 * Every library function that can fail returns an int status: GN_OK (0) on
 * success, one of the negative codes below on failure.  GN_EOF (positive) is
 * not a failure: a reader has no more snapshots.  The codes are one X-macro
 * list so that the enum and gn_strerror() cannot drift apart.
 *
 * Input errors carry the file and line where they were found through a
 * gn_errctx that the caller owns (one per thread / per call chain); the
 * library keeps no global state and never prints, exits or aborts.
 */
#ifndef GN_ERROR_H
#define GN_ERROR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, value, message) */
#define GN_ERROR_LIST(X)                                                       \
  X(GN_OK, 0, "success")                                                       \
  X(GN_EOF, 1, "end of input")                                                 \
  X(GN_EDOM, -1, "argument outside the domain of the function")                \
  X(GN_EINVAL, -2, "invalid argument")                                         \
  X(GN_ENOMEM, -3, "out of memory")                                            \
  X(GN_EIO, -4, "input/output error")                                          \
  X(GN_EFORMAT, -5, "malformed input")                                         \
  X(GN_ESING, -6, "singular or degenerate problem")                            \
  X(GN_EMAXITER, -7, "iteration limit reached without convergence")            \
  X(GN_ELOSS, -8, "loss of accuracy: requested tolerance not reached")         \
  X(GN_ESOLVER, -9, "failure in an underlying solver (GSL, LAPACK, CVODE)")    \
  X(GN_ERANGE, -10, "result overflows or underflows")                          \
  X(GN_ENOTSUP, -11, "not supported by this build or this format")

enum gn_status {
#define GN_ERROR_ENUM_(name, value, msg) name = value,
  GN_ERROR_LIST(GN_ERROR_ENUM_)
#undef GN_ERROR_ENUM_
};

/* The message for a status code ("unknown status" for codes not listed). */
const char *gn_strerror(int status);

/* Error context, owned by the caller.  Functions that read input fill it on
 * failure: the status, the file (may be NULL), the 1-based line (0 when not
 * applicable) and a one-line message without trailing newline. */
#define GN_ERRCTX_MSGLEN 512
typedef struct {
  int status;
  long line;
  char file[256];
  char msg[GN_ERRCTX_MSGLEN];
} gn_errctx;

/* Reset a context to "no error". */
void gn_errctx_clear(gn_errctx *e);

/* Record an error and return `status` (so `return gn_error_set(...)` reads
 * naturally).  `e` may be NULL: then only the status is returned.  `file`
 * may be NULL, `line` 0.  The message is printf-formatted and truncated to
 * the buffer.  In the file and the message every control byte (below 0x20,
 * 0x7f, and the C1 controls U+0080..U+009F) is written as \xNN, so that a
 * name or token from the input never reaches a terminal raw. */
int gn_error_set(gn_errctx *e, int status, const char *file, long line,
                 const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Format "FILE:LINE: message" (or "FILE: message", or "message") into buf. */
void gn_errctx_format(const gn_errctx *e, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif /* GN_ERROR_H */
