/* io_native.c -- granum's native text dump (placeholder until implemented). */
#include <config.h>
#include "io_impl.h"
int gn_io_native_open(gn_reader *r, const gn_reader_opts *o, gn_errctx *e)
{ (void)r; return gn_error_set(e, GN_ENOTSUP, o->path, 0, "native reader not built yet"); }
int gn_io_native_writer(gn_writer *w, const char *path, gn_errctx *e)
{ (void)w; return gn_error_set(e, GN_ENOTSUP, path, 0, "native writer not built yet"); }
