/* io_mercury.c -- MercuryDPM .data/.fstat (placeholder until implemented). */
#include <config.h>
#include "io_impl.h"
int gn_io_mercury_open(gn_reader *r, const gn_reader_opts *o, gn_errctx *e)
{ (void)r; return gn_error_set(e, GN_ENOTSUP, o->path, 0, "MercuryDPM reader not built yet"); }
