/* hdf5_impl.h -- private: what the H5MD layout (h5md.c) shares with
 * granum's own HDF5 layout (hdf5.c). */
#ifndef GN_HDF5_IMPL_H
#define GN_HDF5_IMPL_H

#include <stdint.h>

#include <hdf5.h>

#include <granum/gn_error.h>

/* Open `path` for reading and check it before libhdf5 sees it: a regular
 * file, the superblock, and (superblocks 0 and 1) every object reachable
 * from the root group (hdf5.c: superblock_check, structure_check).  GN_OK
 * with the open descriptor in *fd and the file's size in *fsize, else an
 * error naming the file (and the damaged object) in e. */
int gni_h5_check_file(const char *path, int *fd, uint64_t *fsize, gn_errctx *e);

/* An attribute of `rank` (0: scalar) with dims, of `type`, written from val;
 * a scalar fixed-length NUL-terminated string attribute.  0 or -1. */
int gni_h5_write_attr(hid_t loc, const char *name, hid_t type, int rank,
                      const hsize_t *dims, const void *val);
int gni_h5_write_string_attr(hid_t loc, const char *name, const char *val);

#endif /* GN_HDF5_IMPL_H */
