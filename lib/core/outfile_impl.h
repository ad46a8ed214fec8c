/* outfile_impl.h -- private: an output file that appears under its name
 * only when complete.  Shared by every writer of the library (tables,
 * native dumps, HDF5) so that all of them behave alike:
 *  - a regular file (new or existing) is written under a temporary name
 *    beside it, created with mode 0666 less the umask (O_EXCL), and renamed
 *    over the name on commit, removed otherwise;
 *  - a symbolic link: its target is replaced, not the link;
 *  - an existing file that is not a regular one (/dev/null, a FIFO, a
 *    terminal) is written directly: renaming over it would replace it. */
#ifndef GN_OUTFILE_IMPL_H
#define GN_OUTFILE_IMPL_H

#include <stdio.h>

#include <granum/gn_error.h>

typedef struct {
  char *path; /* the final name (the link's target for a link) */
  char *tmp;  /* the temporary name, NULL when writing directly */
} gni_outfile;

/* Open for writing; returns an fd (>= 0) or -1 with e filled (GN_EIO or
 * GN_ENOMEM).  `o` needs no initialisation. */
int gni_outfile_open(gni_outfile *o, const char *path, gn_errctx *e);
/* gni_outfile_open, then fdopen(fd, "w"): GN_OK with *fp, or a status with
 * e filled ("cannot write: ..." naming `path`) and nothing left behind (the
 * fd closed, the temporary file removed). */
int gni_outfile_fopen(gni_outfile *o, const char *path, FILE **fp,
                      gn_errctx *e);
/* The name being written now (the temporary one, or the final one). */
const char *gni_outfile_name(const gni_outfile *o);
/* After the fd is closed: commit = 1 renames into place, 0 removes the
 * temporary file.  Frees o.  GN_OK or GN_EIO (rename failed). */
int gni_outfile_finish(gni_outfile *o, int commit, gn_errctx *e);

#endif /* GN_OUTFILE_IMPL_H */
