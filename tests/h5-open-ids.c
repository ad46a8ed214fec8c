/* h5-open-ids.c -- the HDF5 readers close every libhdf5 id they open, on
 * every path (issue 9).
 *
 *   h5-open-ids [--same REF] FILE...
 *
 * Each file is read through gn_io_reader (format hdf5: granum's layout or
 * H5MD) to its end or its first error and the reader closed; then the ids
 * libhdf5 still holds are counted: H5Fget_obj_count(H5F_OBJ_ALL,
 * H5F_OBJ_ALL) (files, groups, datasets, named datatypes, attributes) and
 * the dataspace, datatype and property-list ids made while it was read and
 * still valid (probe()).  One line a file, "FILE<TAB>STATUS<TAB>
 * OPEN" (STATUS 1 read to its end, else the gn_io status; OPEN the ids left
 * open); exit 1 when any was left open, 2 on a usage error.
 * With --same REF (an HDF5 file, its snapshots read first) a line is
 * "FILE<TAB>STATUS<TAB>WHAT<TAB>OPEN": WHAT the reader's message as
 * gn_errctx_format writes it (what granum convert prints) when the file
 * was refused, else "same" when it read REF's snapshots bit for bit
 * (same_snapshot, tests/snapsame.h) and "differs" otherwise -- the
 * columns of fuzz-replay hdf5-messages --same, from the same reading, so
 * that h5md.sh reads each damaged file once for both.
 *
 * The program links libhdf5 itself; libgranum's loader (lib/io/hdf5_load.c)
 * then gets the same, already loaded library, so these counts are the
 * reader's.  Like the loader it asks libhdf5 for no clean-up at exit.
 */
#include <config.h>

#include <stdio.h>
#include <string.h>

#include <hdf5.h>

#include <granum/gn_io.h>

#include "snapsame.h"

/* The ids of a kind that libhdf5 cannot count for a program (H5Inmembers
 * refuses the library's own kinds): libhdf5 1.10 numbers the ids of each
 * kind in sequence, so the ids made since the last probe are those between
 * a fresh id of the kind made then and one made now; the ones of them
 * still valid are open.  probe() makes (and closes) a fresh id. */
static hid_t
probe(int kind)
{
  hid_t id = kind == 0   ? H5Screate(H5S_SCALAR)
             : kind == 1 ? H5Tcopy(H5T_NATIVE_INT)
                         : H5Pcreate(H5P_DATASET_CREATE);
  if (id < 0)
    return id;
  if ((kind == 0 ? H5Sclose(id) : kind == 1 ? H5Tclose(id) : H5Pclose(id)) < 0)
    return -1;
  return id;
}
enum { NKIND = 3 };
static const char *const kind_name[NKIND]
    = { "dataspace", "datatype", "property list" };

enum { MAXSNAP = 1000 };

int
main(int argc, char **argv)
{
  static gn_snapshot ref[MAXSNAP];
  size_t nref = 0;
  int first = 1, have_ref = 0;
  if (argc > 2 && strcmp(argv[1], "--same") == 0) {
    gn_errctx e;
    if (read_hdf5_all(argv[2], ref, MAXSNAP, &nref, &e) != GN_OK || nref == 0) {
      fprintf(stderr, "h5-open-ids: %s: no snapshot to compare with (%s)\n",
              argv[2], e.msg);
      return 2;
    }
    first = 3;
    have_ref = 1;
  }
  if (argc <= first) {
    fprintf(stderr, "usage: h5-open-ids [--same REF] FILE...\n");
    return 2;
  }
  (void)H5dont_atexit();
  if (H5open() < 0) {
    fprintf(stderr, "h5-open-ids: libhdf5 does not initialise\n");
    return 2;
  }
  (void)H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  hid_t last[NKIND];
  for (int k = 0; k < NKIND; k++)
    if ((last[k] = probe(k)) < 0) {
      fprintf(stderr, "h5-open-ids: no %s id\n", kind_name[k]);
      return 2;
    }
  int bad = 0;
  for (int a = first; a < argc; a++) {
    gn_io_reader_opts o;
    gn_io_reader_opts_init(&o);
    o.format = GN_IO_FORMAT_HDF5;
    o.path = argv[a];
    gn_errctx e;
    gn_errctx_clear(&e);
    gn_io_reader *r;
    int st = gn_io_reader_open(&r, &o, &e);
    int same = 1;
    size_t nread = 0;
    if (st == GN_OK) {
      gn_snapshot s;
      gn_snapshot_init(&s);
      while (nread < MAXSNAP && (st = gn_io_reader_next(r, &s, &e)) == GN_OK) {
        same &= nread < nref && same_snapshot(&ref[nread], &s);
        nread++;
      }
      gn_snapshot_free(&s);
      gn_io_reader_close(&r);
    }
    same &= nread == nref;
    ssize_t open = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL);
    long left = open < 0 ? 1 : (long)open;
    for (int k = 0; k < NKIND; k++) {
      hid_t now = probe(k);
      if (now < 0) {
        left++;
        continue;
      }
      for (hid_t id = last[k] + 1; id < now; id++)
        left += H5Iis_valid(id) > 0;
      last[k] = now;
    }
    if (have_ref) {
      char msg[GN_ERRCTX_MSGLEN + 300];
      gn_errctx_format(&e, msg, sizeof msg);
      printf("%s\t%d\t%s\t%ld\n", argv[a], st,
             st != GN_EOF ? msg
             : same       ? "same"
                          : "differs",
             left);
    } else
      printf("%s\t%d\t%ld\n", argv[a], st, left);
    bad |= left != 0;
  }
  for (size_t k = 0; k < nref; k++)
    gn_snapshot_free(&ref[k]);
  return bad ? 1 : 0;
}
