/* gn_io.h -- streaming readers and writers of DEM dumps (granum-dump(5)).
 *
 * A reader hands out one snapshot at a time into a caller-owned
 * gn_snapshot (whose memory it reuses), so memory grows with one snapshot,
 * never with the length of the run.  Formats (the registry below):
 *
 *   GN_IO_FORMAT_NATIVE    granum's own text format (several snapshots per
 *                          file)
 *   GN_IO_FORMAT_LAMMPS    LAMMPS `dump custom` atoms + `dump local`
 *                          contacts (path = atoms, path2 = contacts,
 *                          `map`/`preset` give the contact columns;
 *                          path2 NULL: the atoms alone, their snapshots
 *                          marked GN_SNAPSHOT_HAS_CONTACTS_UNREAD)
 *   GN_IO_FORMAT_LIGGGHTS  LIGGGHTS `dump custom` + `compute pair/gran/local`
 *   GN_IO_FORMAT_MERCURY   MercuryDPM .data (path) + .fstat (path2;
 *                          NULL: the particles alone, marked unread)
 *   GN_IO_FORMAT_HDF5      granum's HDF5 layout (one group per snapshot)
 *   GN_IO_FORMAT_H5MD      H5MD 1.1 (HDF5 for molecular data: LAMMPS
 *                          `dump h5md`, OVITO, MDAnalysis), granum's
 *                          contacts in its /granum/contacts group
 *
 * GN_IO_FORMAT_AUTO looks into the particle file first (its first 64 KiB,
 * decompressed when gzip'ed, stdin too: each format's sniffer), then at the
 * file names and options (granum-dump(5), FORMAT DETECTION).
 */
#ifndef GN_IO_H
#define GN_IO_H

#include <stddef.h>

#include "gn_error.h"
#include "gn_snapshot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  GN_IO_FORMAT_AUTO = 0,
  GN_IO_FORMAT_NATIVE,
  GN_IO_FORMAT_LAMMPS,
  GN_IO_FORMAT_LIGGGHTS,
  GN_IO_FORMAT_MERCURY,
  GN_IO_FORMAT_HDF5,
  GN_IO_FORMAT_H5MD
} gn_io_format;

/* The registry of the formats (lib/io/io.c, one row each), the one list
 * that the readers, the writers, the tools' help texts and messages use:
 * gn_io_format_get(k) for k < gn_io_format_count() (GN_IO_FORMAT_AUTO is
 * not a row), NULL past the end. */
typedef struct {
  gn_io_format fmt;
  const char *name;     /* its -F name: "native", "lammps", ... */
  const char *title;    /* its name in prose: "LAMMPS", "MercuryDPM", ... */
  const char *suffixes; /* the endings of a file name that select it under
                           GN_IO_FORMAT_AUTO, space-separated, or NULL */
  int writable;         /* 1 when gn_io_writer_open writes it */
} gn_io_format_info;

size_t gn_io_format_count(void);
const gn_io_format_info *gn_io_format_get(size_t k);

/* The names of the registry and "auto" <-> enum.  gn_io_format_parse
 * returns GN_EINVAL for an unknown name; gn_io_format_name "unknown". */
int gn_io_format_parse(const char *name, gn_io_format *fmt);
const char *gn_io_format_name(gn_io_format fmt);

/* The format a dump written to `path` gets by default: GN_IO_FORMAT_HDF5 for a
 * name ending in .h5 or .hdf5, GN_IO_FORMAT_H5MD for .h5md,
 * GN_IO_FORMAT_NATIVE otherwise (also for NULL). */
gn_io_format gn_io_format_for_output(const char *path);

typedef struct {
  gn_io_format format;
  const char *path;   /* particles (or everything); "-" = stdin (text only) */
  const char *path2;  /* contacts, for the two-file formats (NULL otherwise) */
  const char *map;    /* LAMMPS/LIGGGHTS column map "key=COLUMN,..." or NULL */
  const char *preset; /* named column map, e.g. "lammps-hooke", or NULL */
  int dedup;          /* 0: a contact pair listed twice in a snapshot (as
                         (i, j) again or as (j, i)) is an error; 1: keep
                         its first listing, drop the others (counted by
                         gn_io_reader_merged).  MercuryDPM's .fstat lists
                         each pair from both sides by design: that reader
                         always keeps one side. [0] */
  int omit_branch;    /* 1: where the reader would compute the branch
                         vectors itself, as the minimum image of the
                         centres (a LAMMPS or LIGGGHTS dump local without
                         lx ly lz, no wall columns), it leaves them out
                         (no GN_SNAPSHOT_HAS_BRANCH): gn_state_branch gives
                         the same vectors bit for bit from the centres,
                         and 24 bytes a contact of fresh memory are saved.
                         Branch vectors the dump gives are kept. [0] */
  int omit_species;   /* 1: the caller needs no species (particle types):
                         the LAMMPS and LIGGGHTS readers skip the type
                         column as any column they do not read (not
                         parsed, not checked; no GN_SNAPSHOT_HAS_SPECIES).
                         Other readers may still fill them. [0] */
} gn_io_reader_opts;

void gn_io_reader_opts_init(gn_io_reader_opts *o);

typedef struct gn_io_reader gn_io_reader;

int gn_io_reader_open(gn_io_reader **r, const gn_io_reader_opts *o,
                      gn_errctx *e);
/* Read the next snapshot into s: GN_OK, GN_EOF when there is none, or an
 * error with file and line in e.  s must have been gn_snapshot_init'ed.
 * Every snapshot handed out has passed the same checks whatever the format
 * (granum-dump(5), VALIDATION: finite values within +-1e100, radii > 0,
 * distinct ids below 2^53, contacts between two distinct particles of the
 * snapshot, each pair once, a box with lo < hi); an input with no snapshot
 * at all is an error (GN_EFORMAT), not GN_EOF.  After an error, s is empty
 * and every later call returns the same error. */
int gn_io_reader_next(gn_io_reader *r, gn_snapshot *s, gn_errctx *e);
/* The consumer of gn_io_reader_next_blocks: s holds every particle of the
 * snapshot and s->m of its contacts, those numbered first .. first + s->m
 * - 1 in the order read.  Not GN_OK: the reading stops with that status
 * (and e), as after a read error. */
typedef int (*gn_io_block_fn)(void *user, const gn_snapshot *s, size_t first,
                              gn_errctx *e);
/* gn_io_reader_next with the contacts handed to fn in blocks of at most
 * `block` (> 0), so that no more than a block of them is held: for a
 * LAMMPS or LIGGGHTS pair of dumps without wall columns, unless dedup is
 * set.  Every other input, and a snapshot of at most `block` contacts,
 * is read whole and handed to fn once (first 0, all its contacts).  fn is
 * called at least once per snapshot, first 0 the first time.  A snapshot
 * is accepted or refused as by gn_io_reader_next, with the same message
 * (the same checks in the same order: a read error first, then box,
 * particles, each contact, each pair once); but blocks are handed to fn
 * as they pass, before the whole snapshot has been read, so fn may have
 * seen blocks of a snapshot that is then refused -- discard what it made
 * of them.  A block that fails a check is not handed out, nor are those
 * after it.  Each pair once is checked on a list of the snapshot's pairs
 * kept while reading, 12 bytes a contact (fewer than 2^32 particles and
 * contacts; more: GN_ENOMEM).  Returns as gn_io_reader_next; on GN_OK s
 * holds the particles and the last block. */
int gn_io_reader_next_blocks(gn_io_reader *r, gn_snapshot *s, size_t block,
                             gn_io_block_fn fn, void *user, gn_errctx *e);
/* How much of the input has been read, as a fraction in [0, 1] into *f
 * (text formats: the bytes of the files read, compressed or not; HDF5: the
 * snapshots): GN_OK, or GN_ENOTSUP when it cannot be known (stdin, a pipe).
 * For progress lines. */
int gn_io_reader_progress(const gn_io_reader *r, double *f);
/* The contact listings dropped so far as repeats of a pair (dedup = 1). */
size_t gn_io_reader_merged(const gn_io_reader *r);
void gn_io_reader_close(gn_io_reader **r);

/* Wall contacts from a second local stream: the dump local of LIGGGHTS's
 * `compute wall/gran/local` (one file, snapshots in step order), paired
 * with the particles' snapshots step by step as the contacts are.  keys:
 * the compute's keywords (LIGGGHTS writes its columns in a fixed order
 * whatever the order given: pos 6 = the contact point on the wall then
 * the particle's centre, vel 6, id 3 = mesh id, triangle id, particle id,
 * force 3 = the wall's force on the particle, force_normal 3,
 * force_tangential 3, torque 3, history=N, contactArea 1, delta 1,
 * contactPoint 3, heatFlux 1); pos, id and force are needed, delta used
 * when given; NULL: "pos,vel,id,force" (the compute without keywords).
 * GN_EINVAL (a bad keyword list), GN_EIO, GN_ENOMEM. */
typedef struct gn_io_walls gn_io_walls;
int gn_io_walls_open(gn_io_walls **w, const char *path, const char *keys,
                     gn_errctx *e);
/* Read the next wall snapshot, which must be of step s->step, and append
 * its rows to s as wall contacts (j = GN_SNAPSHOT_NO_PARTICLE): i the
 * particle of the id, f the wall's force on it, the branch vector
 * l = x_i - p from the contact point p (minimum image; stored for every
 * contact: s gains GN_SNAPSHOT_HAS_BRANCH, the pairs' from positions or
 * contact points as gn_state_branch takes them), and where s has them the
 * contact point p, the overlap (delta, else r_i - |l|), the tangential
 * part f - (f.n) n and the normal n = l/|l|.  GN_EFORMAT with file and
 * line: another step, a file that ends, a malformed row, an unknown id,
 * a particle's centre more than r/2 from the snapshot's (not the same
 * step), a contact point at the centre; GN_ENOMEM. */
int gn_io_walls_add(gn_io_walls *w, gn_snapshot *s, gn_errctx *e);
void gn_io_walls_close(gn_io_walls **w);

typedef struct gn_io_writer gn_io_writer;

/* Writers exist for GN_IO_FORMAT_NATIVE, GN_IO_FORMAT_HDF5 and
 * GN_IO_FORMAT_H5MD (snapshots appended one by one).  A named output
 * file is complete only after gn_io_writer_close(..., commit = 1). */
int gn_io_writer_open(gn_io_writer **w, gn_io_format fmt, const char *path,
                      gn_errctx *e);
int gn_io_writer_put(gn_io_writer *w, const gn_snapshot *s, gn_errctx *e);
/* A provenance note (one line of printable text): a "# TEXT" line in the
 * native format (its readers skip it), the root attribute comment_K (K =
 * 0, 1, ...) in HDF5, of /h5md in H5MD. */
int gn_io_writer_comment(gn_io_writer *w, const char *text, gn_errctx *e);
int gn_io_writer_close(gn_io_writer **w, int commit, gn_errctx *e);

#ifdef __cplusplus
}
#endif
#endif /* GN_IO_H */
