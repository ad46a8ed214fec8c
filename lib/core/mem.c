/* mem.c -- huge-page blocks for the large per-snapshot arrays
 * (mem_impl.h). */
#include <config.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <granum/gn_error.h>

#include "core/mem_impl.h"

/* the huge page of x86-64 and arm64 with 4 KiB pages */
#define HUGE ((size_t)2 << 20)

int
gni_mem_grow(void **p, size_t old_bytes, size_t new_bytes)
{
#if defined(MADV_HUGEPAGE) && defined(__GLIBC__)
  /* a block that holds new_bytes already is kept (the arrays are sized
   * again for every snapshot: a new block each time would fault again) */
  if (*p && malloc_usable_size(*p) >= new_bytes)
    return GN_OK;
  if (new_bytes >= GNI_MEM_BIG && new_bytes <= SIZE_MAX - HUGE) {
    size_t size = (new_bytes + HUGE - 1) / HUGE * HUGE;
    void *q = NULL;
    if (posix_memalign(&q, HUGE, size) != 0)
      return GN_ENOMEM;
    /* advice only: a kernel without transparent huge pages refuses it */
    (void)madvise(q, size, MADV_HUGEPAGE);
    if (*p) {
      memcpy(q, *p, old_bytes < new_bytes ? old_bytes : new_bytes);
      free(*p);
    }
    *p = q;
    return GN_OK;
  }
#endif
  (void)old_bytes;
  void *q = realloc(*p, new_bytes ? new_bytes : 1);
  if (!q)
    return GN_ENOMEM;
  *p = q;
  return GN_OK;
}
