/* hdf5_impl.h -- private: what the H5MD layout (h5md.c) shares with
 * granum's own HDF5 layout (hdf5.c). */
#ifndef GN_HDF5_IMPL_H
#define GN_HDF5_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include <hdf5.h>

#include <granum/gn_error.h>
#include <granum/gn_io.h>
#include <granum/gn_snapshot.h>

#include "core/outfile_impl.h"
#include "io/io_impl.h"

/* deflate's largest decompression ratio: what a file's bytes can hold */
#define GNI_H5_DEFLATE_RATIO 1032

/* libhdf5's error printer switched off around a call into it (and
 * restored), so that the library never prints.  (If these fail, libhdf5
 * may print its error stack; every status is still checked.) */
typedef struct {
  H5E_auto2_t func;
  void *data;
} gni_h5_quiet;
void gni_h5_quiet_on(gni_h5_quiet *q);
void gni_h5_quiet_off(const gni_h5_quiet *q);

/* Open `path` for reading and check it before libhdf5 sees it: a regular
 * file, the superblock, and every object reachable from the root group
 * (hdf5.c: superblock_check, structure_check).  GN_OK with the open
 * descriptor in *fd and the file's size in *fsize, else an error naming
 * the file (and the damaged object) in e; `what` names the layout in a
 * superblock error ("not WHAT: ..."). */
int gni_h5_check_file(const char *path, const char *what, int *fd,
                      uint64_t *fsize, gn_errctx *e);

/* The H5MD reader (h5md.c) on a file that gni_h5_check_file accepted
 * (fd, fsize) and that libhdf5 has open read-only (file, or
 * H5I_INVALID_HID: opened here by o->path): what gni_io_h5md_open does
 * after its own check, for granum's HDF5 reader when it finds an H5MD
 * file (one walk and one H5Fopen, not two).  Takes fd and file over,
 * also on failure. */
int gni_h5md_open_checked(gn_io_reader *rd, const gn_io_reader_opts *o, int fd,
                          uint64_t fsize, hid_t file, gn_errctx *e);

/* A reader's failed snapshot (rc != 0): -2 out of memory, -3 a contact
 * index outside the particles, else a missing, misshapen or unreadable
 * object; `where` names the object, `layout` the man page's section. */
int gni_h5r_status(int rc, const char *path, const char *where,
                   const char *layout, gn_errctx *e);

/* An attribute of `rank` (0: scalar) with dims, of `type`, written from val;
 * a scalar fixed-length NUL-terminated string attribute.  0 or -1. */
int gni_h5_write_attr(hid_t loc, const char *name, hid_t type, int rank,
                      const hsize_t *dims, const void *val);
int gni_h5_write_string_attr(hid_t loc, const char *name, const char *val);

/* The attribute `name` of loc, checked before it is read: its type of
 * class cls and an element size in [minsize, maxsize] (strings: fixed
 * length, not variable), little-endian with GNI_H5_ATTR_LE, a dataspace
 * scalar or simple of rank at most 1 (exactly 1 with GNI_H5_ATTR_VECTOR)
 * with `count` elements; then read into val as memtype (H5I_INVALID_HID: a
 * copy of its own type, for strings: val holds count * maxsize bytes).  1
 * when absent, 0 read, -1 anything else. */
enum { GNI_H5_ATTR_LE = 1, GNI_H5_ATTR_VECTOR = 2 };
int gni_h5_read_attr(hid_t loc, const char *name, hid_t memtype,
                     H5T_class_t cls, size_t minsize, size_t maxsize,
                     size_t count, unsigned flags, void *val);

/* What both writers keep first in their state: the libhdf5 file, the final
 * name (owned by out), the output file (complete under its name only
 * after a commit), the snapshots and comments written. */
typedef struct {
  hid_t file;
  const char *path;
  gni_outfile out;
  size_t count;
  int ncomment;
} gni_h5w;

/* The output file of `path` made (a temporary name, renamed on a commit),
 * created by libhdf5 and set up by setup(file), quietly (the layout's root
 * attributes and groups; non-zero: failed); `what` names the layout in
 * the message for stdin ("WHAT output needs a file name").  GN_OK, else
 * an error and nothing left behind. */
int gni_h5w_open(gni_h5w *w, const char *path, const char *what,
                 int (*setup)(hid_t file), gn_errctx *e);
/* The status of writing a snapshot: rc 0 GN_OK (counted), -2 out of
 * memory, else an HDF5 error naming the snapshot. */
int gni_h5w_put_status(gni_h5w *w, int rc, const gn_snapshot *s, gn_errctx *e);
/* A comment: the string attribute comment_K (K counting from 0) of the
 * group `group` (NULL: the root). */
int gni_h5w_comment(gni_h5w *w, const char *group, const char *text,
                    gn_errctx *e);
/* Close the file (bad != 0: the writing failed before), then commit or
 * remove the output file. */
int gni_h5w_close(gni_h5w *w, int bad, int commit, gn_errctx *e);

#endif /* GN_HDF5_IMPL_H */
