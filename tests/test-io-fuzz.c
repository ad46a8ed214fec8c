/* test-io-fuzz.c -- the text readers (LAMMPS/LIGGGHTS, MercuryDPM) on
 * randomly damaged copies of valid dumps: every run must end with a
 * snapshot stream, the end of input, or an error that names the file and a
 * line -- never a crash (run under ASan/UBSan in CI), never an error
 * without a place.  Damage: a byte replaced, a byte deleted, a line
 * duplicated or deleted, the file cut short, a field replaced by
 * nan/1e999/x/-0/huge integers.
 */
#include <config.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <granum/gn_io.h>
#pragma GCC diagnostic ignored "-Wunused-function" /* tap.h: static helpers */
#include "tap.h"
#include "testutil.h"

static uint64_t rng = 0x2545f4914f6cdd1du;
static uint64_t
next(void)
{
  return tu_xorshift64star(&rng);
}

static const char *atoms
    = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n3\n"
      "ITEM: BOX BOUNDS xy xz yz pp pp ff\n0 11 1\n0 10 0\n0 10 0\n"
      "ITEM: ATOMS id type xs ys zs radius vx vy vz mass ix iy iz\n"
      "1 1 0.05 0.5 0.5 0.6 1 2 3 2.5 0 0 0\n"
      "2 1 0.95 0.5 0.5 0.6 0 0 0 2.5 -1 0 0\n"
      "3 2 0.05 0.6 0.5 0.5 0 0 0 1.5 0 0 0\n"
      "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n2\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ATOMS id xu yu zu radius\n1 20.5 5 5 0.6\n2 -0.5 5 5 0.6\n";
static const char *pairs
    = "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n2\n"
      "ITEM: BOX BOUNDS xy xz yz pp pp ff\n0 11 1\n0 10 0\n0 10 0\n"
      "ITEM: ENTRIES index c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n"
      "1 1 2 1.0 3.5 0.25 -0.125\n2 3 1 1.0 0 -2 0\n"
      "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ENTRIES\n1\n"
      "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
      "ITEM: ENTRIES index c_c[1] c_c[2] c_d c_f[1] c_f[2] c_f[3]\n"
      "1 2 1 1.0 -1 0 0\n";
static const char *mdata
    = "3 0.5 -1 -1 -1 2 2 6\n0 0 0 1 2 3 0.5 0 0 0 0.1 0.2 0.3 0\n"
      "0.9 0 0 0 0 0 0.5 0 0 0 0 0 0 1\n0 0 5 0 0 0 0.5 0 0 0 0 0 0 2\n"
      "1 1 -1 -1 -1 2 2 6\n0 0 0 0 0 0 0.5 0 0 0 0 0 0 0\n";
static const char *mfstat = "# 0.5 0\n# -1 -1 -1 2 2 6\n# 0.5 0.5\n"
                            "0.5 0 1 0.45 0 0 0.1 0.01 2.0 0.5 -1 0 0 0 1 0\n"
                            "0.5 1 0 0.45 0 0 0.1 0.01 2.0 0.5 1 0 0 0 -1 0\n"
                            "0.5 2 -1 0 0 4.55 0.1 0 3.0 0 0 0 -1 0 0 0\n"
                            "# 1 0\n# -1 -1 -1 2 2 6\n# 0.5 0.5\n";

/* a damaged copy of src in dst (size cap) */
static void
damage(const char *src, char *dst, size_t cap)
{
  size_t n = strlen(src);
  memcpy(dst, src, n + 1);
  static const char *fields[]
      = { "nan", "1e999", "x",  "-0", "99999999999999999999",
          "",    "ITEM:", "-1", "0",  "1e-400" };
  int kind = (int)(next() % 6);
  size_t at = n ? next() % n : 0;
  switch (kind) {
  case 0: /* replace a byte */
    dst[at] = " \n0123456789.-+eE#x\t"[next() % 20];
    break;
  case 1: /* delete a byte */
    memmove(dst + at, dst + at + 1, n - at);
    break;
  case 2: { /* delete the line at `at` */
    char *a = dst + at;
    while (a > dst && a[-1] != '\n')
      a--;
    char *b = strchr(a, '\n');
    if (b)
      memmove(a, b + 1, strlen(b + 1) + 1);
    break;
  }
  case 3: { /* duplicate the line at `at` */
    char *a = dst + at;
    while (a > dst && a[-1] != '\n')
      a--;
    char *b = strchr(a, '\n');
    size_t l = b ? (size_t)(b - a) + 1 : strlen(a);
    if (n + l + 1 < cap) {
      memmove(a + l, a, strlen(a) + 1);
    }
    break;
  }
  case 4: /* cut short */
    dst[at] = '\0';
    break;
  default: { /* replace the field at `at` */
    char *a = dst + at;
    while (a > dst && a[-1] != ' ' && a[-1] != '\n')
      a--;
    char *b = a;
    while (*b && *b != ' ' && *b != '\n')
      b++;
    const char *f = fields[next() % 10];
    size_t lf = strlen(f);
    if (n + lf + 1 < cap) {
      memmove(a + lf, b, strlen(b) + 1);
      memcpy(a, f, lf);
    }
  }
  }
}

int
main(void)
{
  char dir[256], pa[300], pp[300];
  /* thousands of small files: in memory (/dev/shm) unless TMPDIR says */
  const char *td = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/test-io-fuzz.XXXXXX",
           td && *td ? td : "/dev/shm");
  if (!mkdtemp(dir)) {
    snprintf(dir, sizeof dir, "/tmp/test-io-fuzz.XXXXXX");
    if (!mkdtemp(dir))
      return 99;
  }
  snprintf(pa, sizeof pa, "%s/a", dir);
  snprintf(pp, sizeof pp, "%s/p", dir);
  static char buf1[8192], buf2[8192];
  for (int fmt = 0; fmt < 2; fmt++) {
    long runs = 0, errors = 0, unplaced = 0, snaps = 0;
    char first[1024] = "";
    for (int k = 0; k < 600; k++) {
      const char *s1 = fmt ? mdata : atoms, *s2 = fmt ? mfstat : pairs;
      int which = (int)(next() % 3); /* damage one file or both */
      if (which != 1)
        damage(s1, buf1, sizeof buf1);
      else
        snprintf(buf1, sizeof buf1, "%s", s1);
      if (which != 0)
        damage(s2, buf2, sizeof buf2);
      else
        snprintf(buf2, sizeof buf2, "%s", s2);
      tu_put(pa, buf1);
      tu_put(pp, buf2);
      gn_io_reader_opts o;
      gn_io_reader_opts_init(&o);
      o.format = fmt ? GN_IO_FORMAT_MERCURY : GN_IO_FORMAT_LAMMPS;
      o.path = pa;
      o.path2 = pp;
      o.map = fmt ? NULL
                  : "id1=c_c[1],id2=c_c[2],dist=c_d,fx=c_f[1],fy=c_f[2],"
                    "fz=c_f[3]";
      gn_errctx e;
      gn_errctx_clear(&e);
      gn_io_reader *r;
      gn_snapshot s;
      gn_snapshot_init(&s);
      int rc = gn_io_reader_open(&r, &o, &e);
      runs++;
      if (rc == GN_OK) {
        while ((rc = gn_io_reader_next(r, &s, &e)) == GN_OK)
          snaps++;
        gn_io_reader_close(&r);
      }
      if (rc != GN_EOF) {
        errors++;
        int placed = (!strcmp(e.file, pa) || !strcmp(e.file, pp)) && e.line > 0
                     && e.msg[0];
        if (!placed && unplaced++ == 0)
          snprintf(first, sizeof first, "rc %d %s:%ld: %s", rc, e.file, e.line,
                   e.msg);
      }
      gn_snapshot_free(&s);
    }
    tap_ok(unplaced == 0,
           "%s: %ld damaged dumps, %ld errors, all with file and line, "
           "%ld snapshots read from the others%s%s",
           fmt ? "MercuryDPM" : "LAMMPS", runs, errors, snaps,
           unplaced ? "; first unplaced: " : "", first);
    tap_ok(errors > runs / 2, "%s: most damaged dumps are refused (%ld of %ld)",
           fmt ? "MercuryDPM" : "LAMMPS", errors, runs);
  }
  remove(pa);
  remove(pp);
  rmdir(dir);
  return tap_done();
}
