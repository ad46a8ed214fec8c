/* io_lammps.c -- LAMMPS/LIGGGHTS dumps (placeholder until implemented). */
#include <config.h>
#include "io_impl.h"
int gn_io_lammps_open(gn_reader *r, const gn_reader_opts *o, gn_errctx *e)
{ (void)r; return gn_error_set(e, GN_ENOTSUP, o->path, 0, "LAMMPS reader not built yet"); }
int gn_io_liggghts_open(gn_reader *r, const gn_reader_opts *o, gn_errctx *e)
{ (void)r; return gn_error_set(e, GN_ENOTSUP, o->path, 0, "LIGGGHTS reader not built yet"); }
