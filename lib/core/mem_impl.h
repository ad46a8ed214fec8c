/* mem_impl.h -- private: the growth of the large per-snapshot arrays
 * (snapshot fields, the validation's and gn_state's workspaces).
 *
 * A snapshot of 10^6 contacts fills ~100 MB of fresh arrays, and the first
 * touch of every 4 KiB page of them is a page fault: a fifth of the CPU
 * time of `granum state` on a LAMMPS pair of dumps was spent there.
 * gni_mem_grow gives an array of GNI_MEM_BIG bytes or more a 2 MiB
 * aligned block advised MADV_HUGEPAGE (Linux's transparent huge pages in
 * their default "madvise" mode), so that it faults once per 2 MiB; smaller
 * arrays, and systems without madvise, use realloc.  The block is
 * malloc's (posix_memalign): free() and realloc() take it as any other. */
#ifndef GN_MEM_IMPL_H
#define GN_MEM_IMPL_H

#include <stddef.h>

/* From this size up, huge-page blocks (smaller: realloc).  512 KiB: an
 * array of 0.5 to 2 MiB (the validation's and gn_state's per-particle
 * ones) took 128 to 512 faults, each some 10 us in a virtual machine
 * (issue 15), for at most 1.5 MiB more memory a block. */
#define GNI_MEM_BIG ((size_t)512 << 10)

/* Resize the array *p of old_bytes (its contents, the first
 * min(old_bytes, new_bytes) bytes, kept) to new_bytes: GN_OK, or
 * GN_ENOMEM with *p unchanged. */
int gni_mem_grow(void **p, size_t old_bytes, size_t new_bytes);

#endif /* GN_MEM_IMPL_H */
