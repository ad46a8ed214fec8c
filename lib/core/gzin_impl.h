/* gzin_impl.h -- private: a file, or standard input, opened for reading
 * through zlib (plain or gzip'ed text alike).  Shared by the table reader
 * (core/table.c) and the dump readers' text layer (io/text.c). */
#ifndef GN_GZIN_IMPL_H
#define GN_GZIN_IMPL_H

#include <string.h>
#include <unistd.h>
#include <zlib.h>

/* `path`, or standard input when it is NULL or "-" (a duplicate of fd 0,
 * so that gzclose leaves the process's stdin open).  NULL on failure, errno
 * set by the open (0 when zlib ran out of memory). */
static inline gzFile
gni_gzin_open(const char *path)
{
  if (path && strcmp(path, "-") != 0)
    return gzopen(path, "rb");
  int fd = dup(0);
  gzFile gz = fd >= 0 ? gzdopen(fd, "rb") : NULL;
  if (!gz && fd >= 0)
    close(fd);
  return gz;
}

#endif /* GN_GZIN_IMPL_H */
