/* gn_io.h -- streaming readers and writers of DEM dumps (granum-dump(5)).
 *
 * A reader hands out one snapshot at a time into a caller-owned
 * gn_snapshot (whose memory it reuses), so memory grows with one snapshot,
 * never with the length of the run.  Formats:
 *
 *   GN_FMT_NATIVE    granum's own text format (several snapshots per file)
 *   GN_FMT_LAMMPS    LAMMPS `dump custom` atoms + `dump local` contacts
 *                    (path = atoms, path2 = contacts, `map`/`preset` give
 *                    the contact columns)
 *   GN_FMT_LIGGGHTS  LIGGGHTS `dump custom` + `compute pair/gran/local`
 *   GN_FMT_MERCURY   MercuryDPM .data (path) + .fstat (path2)
 *   GN_FMT_HDF5      granum's HDF5 layout (one group per snapshot)
 *
 * GN_FMT_AUTO guesses from the file name and first line.
 */
#ifndef GN_IO_H
#define GN_IO_H

#include "gn_error.h"
#include "gn_snapshot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_FMT_AUTO = 0,
  GN_FMT_NATIVE,
  GN_FMT_LAMMPS,
  GN_FMT_LIGGGHTS,
  GN_FMT_MERCURY,
  GN_FMT_HDF5
} gn_format;

/* "native", "lammps", "liggghts", "mercury", "hdf5", "auto" <-> enum.
 * gn_format_parse returns GN_EINVAL for an unknown name. */
int gn_format_parse(const char *name, gn_format *fmt);
const char *gn_format_name(gn_format fmt);

/* The format a dump written to `path` gets by default: GN_FMT_HDF5 for a
 * name ending in .h5 or .hdf5, GN_FMT_NATIVE otherwise (also for NULL). */
gn_format gn_format_for_output(const char *path);

typedef struct {
  gn_format format;
  const char *path;   /* particles (or everything); "-" = stdin (text only) */
  const char *path2;  /* contacts, for the two-file formats (NULL otherwise) */
  const char *map;    /* LAMMPS/LIGGGHTS column map "key=COLUMN,..." or NULL */
  const char *preset; /* named column map, e.g. "lammps-hooke", or NULL */
  int dedup;          /* keep each contact pair once when listed twice (1) */
} gn_reader_opts;

void gn_reader_opts_init(gn_reader_opts *o);

typedef struct gn_reader gn_reader;

int gn_reader_open(gn_reader **r, const gn_reader_opts *o, gn_errctx *e);
/* Read the next snapshot into s: GN_OK, GN_EOF when there is none, or an
 * error with file and line in e.  s must have been gn_snapshot_init'ed. */
int gn_reader_next(gn_reader *r, gn_snapshot *s, gn_errctx *e);
void gn_reader_close(gn_reader **r);

typedef struct gn_writer gn_writer;

/* Writers exist for GN_FMT_NATIVE and GN_FMT_HDF5.  A named output file is
 * complete only after gn_writer_close(..., commit = 1). */
int gn_writer_open(gn_writer **w, gn_format fmt, const char *path,
                   gn_errctx *e);
int gn_writer_put(gn_writer *w, const gn_snapshot *s, gn_errctx *e);
int gn_writer_close(gn_writer **w, int commit, gn_errctx *e);

#ifdef __cplusplus
}
#endif
#endif /* GN_IO_H */
