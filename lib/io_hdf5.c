/* io_hdf5.c -- granum's HDF5 layout (placeholder until implemented). */
#include <config.h>
#include "io_impl.h"
int gn_io_hdf5_open(gn_reader *r, const gn_reader_opts *o, gn_errctx *e)
{ (void)r; return gn_error_set(e, GN_ENOTSUP, o->path, 0, "HDF5 reader not built yet"); }
int gn_io_hdf5_writer(gn_writer *w, const char *path, gn_errctx *e)
{ (void)w; return gn_error_set(e, GN_ENOTSUP, path, 0, "HDF5 writer not built yet"); }
