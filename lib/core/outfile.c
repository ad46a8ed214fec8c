/* outfile.c -- output files that appear only when complete (outfile_impl.h). */
#include <config.h>

#include <errno.h>
#include <stdatomic.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <granum/gn_common.h>
#include "core/outfile_impl.h"
#include "core/error_impl.h"

/* The temporary files being written, for gn_tempfiles_unlink() (a signal
 * handler's clean-up): the one process-wide state of the library besides
 * the GSL handler (HACKING, section 6).  A slot holds a temporary name
 * from its creation until it is renamed or removed; the handler only
 * reads the slots and calls unlink(), both async-signal-safe. */
enum { TMP_SLOTS = 64 };
static _Atomic(char *) tmp_slot[TMP_SLOTS];

/* The first slot holding `from` now holds `to`: register is NULL -> name,
 * unregister name -> NULL. */
static void
tmp_swap(char *from, char *to)
{
  for (int k = 0; k < TMP_SLOTS; k++) {
    char *expect = from;
    if (atomic_compare_exchange_strong(&tmp_slot[k], &expect, to))
      return;
  }
  /* registering more than TMP_SLOTS outputs at once: this one is not
   * cleaned up on a signal (a file left behind, nothing worse) */
}

int
gn_tempfiles_unlink(void)
{
  int n = 0;
  for (int k = 0; k < TMP_SLOTS; k++) {
    char *p = atomic_load(&tmp_slot[k]);
    if (p && unlink(p) == 0)
      n++;
  }
  return n;
}

int
gni_outfile_open(gni_outfile *o, const char *path, gn_errctx *e)
{
  o->path = o->tmp = NULL;
  struct stat sb;
  char *real = NULL;
  if (lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode))
    real = realpath(path, NULL); /* NULL for a dangling link: write the name */
  o->path = strdup(real ? real : path);
  free(real);
  if (!o->path) {
    gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
    return -1;
  }
  int fd = -1, err = 0;
  if (stat(o->path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
    fd = open(o->path, O_WRONLY | O_TRUNC);
    err = errno;
  } else {
    size_t n = strlen(o->path) + 64;
    if (!(o->tmp = malloc(n))) {
      free(o->path);
      o->path = NULL;
      gn_error_set(e, GN_ENOMEM, NULL, 0, "out of memory");
      return -1;
    }
    /* an existing file's permission bits (not set-id) are kept on its
     * replacement */
    int keep = stat(o->path, &sb) == 0 && S_ISREG(sb.st_mode);
    mode_t mode = keep ? (sb.st_mode & 0777) : 0;
    /* unique by pid, the object's address and the attempt; O_EXCL so an
     * existing file is never taken over; mode 0666 less the umask */
    for (int attempt = 0; attempt < 100 && fd < 0; attempt++) {
      snprintf(o->tmp, n, "%s.tmp%ld.%lx.%d", o->path, (long)getpid(),
               (unsigned long)(size_t)o, attempt);
      fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL, 0666);
      err = errno;
      if (fd < 0 && err != EEXIST)
        break;
    }
    if (fd >= 0) {
      tmp_swap(NULL, o->tmp);
      if (keep)
        (void)fchmod(fd, mode); /* best effort: e.g. not our file */
    }
  }
  if (fd < 0) {
    gn_error_set(e, GN_EIO, path, 0, "cannot write: %s", GNI_STRERROR(err));
    free(o->path);
    free(o->tmp);
    o->path = o->tmp = NULL;
  }
  return fd;
}

int
gni_outfile_fopen(gni_outfile *o, const char *path, FILE **fp, gn_errctx *e)
{
  *fp = NULL;
  int fd = gni_outfile_open(o, path, e);
  if (fd < 0)
    return e ? e->status : GN_EIO;
  if (!(*fp = fdopen(fd, "w"))) {
    int err = errno;
    close(fd);
    gni_outfile_finish(o, 0, NULL);
    return gn_error_set(e, GN_EIO, path, 0, "cannot write: %s",
                        GNI_STRERROR(err));
  }
  return GN_OK;
}

const char *
gni_outfile_name(const gni_outfile *o)
{
  return o->tmp ? o->tmp : o->path;
}

int
gni_outfile_finish(gni_outfile *o, int commit, gn_errctx *e)
{
  int rc = GN_OK;
  if (o->tmp) {
    if (commit) {
      if (rename(o->tmp, o->path) != 0) {
        rc = gn_error_set(e, GN_EIO, o->path, 0, "cannot rename %s: %s", o->tmp,
                          GNI_STRERROR(errno));
        unlink(o->tmp);
      }
    } else {
      unlink(o->tmp);
    }
    /* after the rename or unlink: a signal in between finds no file */
    tmp_swap(o->tmp, NULL);
  }
  free(o->path);
  free(o->tmp);
  o->path = o->tmp = NULL;
  return rc;
}
