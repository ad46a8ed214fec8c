/* io_impl.h -- private: the reader/writer vtables behind gn_io.h.  Each
 * format lives in its own source (io_native.c, io_lammps.c, io_mercury.c,
 * io_hdf5.c) and exports one open function for io.c's dispatcher. */
#ifndef GN_IO_IMPL_H
#define GN_IO_IMPL_H

#include <granum/gn_io.h>

struct gn_io_reader {
  /* format-specific state; freed by close() */
  void *state;
  int (*next)(void *state, gn_snapshot *s, gn_errctx *e);
  void (*close)(void *state);
};

struct gn_io_writer {
  void *state;
  int (*put)(void *state, const gn_snapshot *s, gn_errctx *e);
  int (*close)(void *state, int commit, gn_errctx *e);
};

/* Per-format open functions: fill r->state, r->next, r->close. */
int gni_io_native_open(gn_io_reader *r, const gn_io_reader_opts *o,
                       gn_errctx *e);
int gni_io_lammps_open(gn_io_reader *r, const gn_io_reader_opts *o,
                       gn_errctx *e);
int gni_io_liggghts_open(gn_io_reader *r, const gn_io_reader_opts *o,
                         gn_errctx *e);
int gni_io_mercury_open(gn_io_reader *r, const gn_io_reader_opts *o,
                        gn_errctx *e);
int gni_io_hdf5_open(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e);

int gni_io_native_writer(gn_io_writer *w, const char *path, gn_errctx *e);
int gni_io_hdf5_writer(gn_io_writer *w, const char *path, gn_errctx *e);

#endif /* GN_IO_IMPL_H */
