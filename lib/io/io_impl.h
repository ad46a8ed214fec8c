/* io_impl.h -- private: the reader/writer vtables behind gn_io.h.  Each
 * format lives in its own source (io_native.c, io_lammps.c, io_mercury.c,
 * io_hdf5.c) and exports one open function for io.c's dispatcher. */
#ifndef GN_IO_IMPL_H
#define GN_IO_IMPL_H

#include <stdint.h>

#include <granum/gn_io.h>

typedef struct gni_text gni_text; /* text_impl.h */

/* Where an object of the snapshot just read came from, for the messages
 * of the validation layer (validate.c). */
typedef struct {
  const char *file; /* the file (NULL: none known) */
  long line;        /* its line, 0 for binary formats */
  char object[96];  /* "" or the object of a binary file, e.g.
                       "snapshot_0000003/contacts row 5" */
} gni_io_loc;

enum { GNI_LOC_SNAPSHOT, GNI_LOC_PARTICLE, GNI_LOC_CONTACT };

/* LIGGGHTS's local computes (pair/gran/local, wall/gran/local) write their
 * columns in a fixed order whatever order the keywords were given in:
 * pos 6, vel 6, id 3, force 3, force_normal 3, force_tangential 3, torque
 * 3, history N, contactArea 1, delta 1, contactPoint 3, heatFlux 1 (as
 * LIGGGHTS 3.8.0 wrote them in tests/data/liggghts).  gni_liggghts_layout
 * parses the comma list kw ("history=N" gives N) and sets start[k] to the
 * first 0-based column of keyword k of that order (GNI_LIG_*), -1 when it
 * is not given, -2 when it lies beyond a history of unknown width; *end
 * the column after the last placed one.  Errors (GN_EINVAL, "WHAT: ..."):
 * an unknown keyword, history=N not an integer 0..1000. */
enum {
  GNI_LIG_POS,
  GNI_LIG_VEL,
  GNI_LIG_ID,
  GNI_LIG_FORCE,
  GNI_LIG_FN,
  GNI_LIG_FT,
  GNI_LIG_TORQUE,
  GNI_LIG_HISTORY,
  GNI_LIG_AREA,
  GNI_LIG_DELTA,
  GNI_LIG_CP,
  GNI_LIG_HEAT,
  GNI_LIG_N
};
int gni_liggghts_layout(const char *kw, const char *what, int start[GNI_LIG_N],
                        int *end, gn_errctx *e);
const char *gni_liggghts_keyword(int k);

/* Work memory of the validation layer, kept between snapshots. */
typedef struct {
  size_t *slot; /* ids: a direct table over a compact id range, else open
                   addressing (particle indices) */
  size_t slot_cap;
  /* pairs: the contacts grouped by their lower particle index (a stable
   * counting sort, CSR), and per particle the last group that named it */
  uint32_t *start, *list, *stamp, *first; /* (n, m < 2^32) */
  size_t nstart_cap, list_cap;
  unsigned char *dup; /* per contact: a later listing of a pair */
  size_t dup_cap;
} gni_io_check;

struct gn_io_reader {
  /* format-specific state; freed by close() */
  void *state;
  int (*next)(void *state, gn_snapshot *s, gn_errctx *e);
  void (*close)(void *state);
  /* where object k (GNI_LOC_PARTICLE, GNI_LOC_CONTACT: index into the
   * snapshot just read; GNI_LOC_SNAPSHOT: k unused) was read */
  void (*locate)(void *state, int what, size_t k, gni_io_loc *loc);
  /* the fraction of the input read, into *f: 0, or -1 when unknown (a
   * pipe); NULL: unknown */
  int (*progress)(void *state, double *f);
  /* the dispatcher's: options, sticky error, counts, validation memory */
  int dedup;
  /* set by a reader whose snapshot's ids it found distinct itself
   * (gn_snapshot_index), so that the validation does not look again;
   * cleared before each snapshot */
  int ids_distinct;
  int status;
  gn_errctx err;
  long snapshots;
  size_t merged;
  gni_io_check check;
  /* gn_io_reader_next_blocks: a format that can hand out its contacts in
   * blocks calls gni_io_flush whenever s holds `block` of them (block 0:
   * never), then reuses the contact arrays from s->m = 0 on, numbering
   * its rows for locate() from the snapshot's first contact */
  size_t block;
  gn_io_block_fn block_fn;
  void *block_user;
  size_t first; /* the snapshot's index of s's contact 0 */
  int began;    /* the box and particles were checked at a flush */
  int deferred; /* the first failed check (reported after the reading) */
  gn_errctx deferred_err;
  uint32_t *key; /* the pairs read so far, 2 indices each */
  size_t key_cap;
  size_t key_hint; /* the contacts the section announces (and the file
                      could hold), or 0: the keys' first size */
  uint32_t *klist;
  size_t klist_cap;
  /* the input the format sniffer opened and looked into, handed to the
   * reader by gni_io_text_open (a pipe cannot be opened twice) */
  gni_text *sniffed;
  char *sniffed_path;
};

/* Open the text of `path` for a reader: the one the sniffer opened on the
 * same path when there is one (it then belongs to the caller), else
 * gni_text_open. */
int gni_io_text_open(gn_io_reader *r, const char *path, gni_text **t,
                     gn_errctx *e);

/* The invariants of a snapshot, whatever the format (granum-dump(5),
 * VALIDATION): GN_OK, or GN_EFORMAT with the file and line (or object) of
 * the first offending row in e.  With r->dedup, a contact pair listed again
 * is dropped (the first listing kept) and counted in r->merged. */
int gni_io_validate(gn_io_reader *r, gn_snapshot *s, gn_errctx *e);
/* For a format in gn_io_reader_next_blocks: hand the s->m contacts of s
 * (checked) to the consumer; then s->m may be set to 0.  GN_OK, or the
 * consumer's failure / GN_ENOMEM (stop reading). */
int gni_io_flush(gn_io_reader *r, gn_snapshot *s, gn_errctx *e);
/* After the reading of a streamed snapshot: the last block flushed, the
 * deferred failure or the pairs' check.  GN_OK or the error. */
int gni_io_flush_end(gn_io_reader *r, gn_snapshot *s, gn_errctx *e);
void gni_io_check_free(gni_io_check *c);
/* What a writer checks before writing (both formats alike): particles, all
 * values finite, contact indices in range.  GN_EINVAL naming the output. */
int gni_io_check_writable(const gn_snapshot *s, const char *name, gn_errctx *e);
/* For a reader whose gn_snapshot_index failed: the first two particles
 * sharing an id (first < second), 1; 0 when every id is distinct or
 * memory ran out. */
int gni_io_find_duplicate(const gn_snapshot *s, size_t *first, size_t *second);

struct gn_io_writer {
  void *state;
  int (*put)(void *state, const gn_snapshot *s, gn_errctx *e);
  int (*comment)(void *state, const char *text, gn_errctx *e);
  int (*close)(void *state, int commit, gn_errctx *e);
};

/* The end of every format's open function: its state and functions into
 * the reader (writer); GN_OK. */
static inline int
gni_io_reader_set(gn_io_reader *r, void *state,
                  int (*next)(void *, gn_snapshot *, gn_errctx *),
                  void (*close)(void *),
                  void (*locate)(void *, int, size_t, gni_io_loc *),
                  int (*progress)(void *, double *))
{
  r->state = state;
  r->next = next;
  r->close = close;
  r->locate = locate;
  r->progress = progress;
  return GN_OK;
}
static inline int
gni_io_writer_set(gn_io_writer *w, void *state,
                  int (*put)(void *, const gn_snapshot *, gn_errctx *),
                  int (*comment)(void *, const char *, gn_errctx *),
                  int (*close)(void *, int, gn_errctx *))
{
  w->state = state;
  w->put = put;
  w->comment = comment;
  w->close = close;
  return GN_OK;
}

/* Per-format open functions: fill r->state and its functions
 * (gni_io_reader_set). */
int gni_io_native_open(gn_io_reader *r, const gn_io_reader_opts *o,
                       gn_errctx *e);
int gni_io_lammps_open(gn_io_reader *r, const gn_io_reader_opts *o,
                       gn_errctx *e);
int gni_io_liggghts_open(gn_io_reader *r, const gn_io_reader_opts *o,
                         gn_errctx *e);
/* The contacts of the LAMMPS dump local o->path2 (--map, --preset) with the
 * particles of o->path read by the reader of `particles` (H5MD, HDF5),
 * paired by step as an atom dump's. */
int gni_io_lammps_particles_open(gn_io_reader *r, const gn_io_reader_opts *o,
                                 gn_io_format particles, gn_errctx *e);
int gni_io_mercury_open(gn_io_reader *r, const gn_io_reader_opts *o,
                        gn_errctx *e);
int gni_io_hdf5_open(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e);
int gni_io_h5md_open(gn_io_reader *r, const gn_io_reader_opts *o, gn_errctx *e);

int gni_io_native_writer(gn_io_writer *w, const char *path, gn_errctx *e);
int gni_io_hdf5_writer(gn_io_writer *w, const char *path, gn_errctx *e);
int gni_io_h5md_writer(gn_io_writer *w, const char *path, gn_errctx *e);

#endif /* GN_IO_IMPL_H */
