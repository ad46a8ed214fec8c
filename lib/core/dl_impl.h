/* dl_impl.h -- a shared library loaded at its first call (private):
 * the loader of lib/core/lapacke_load.c and lib/io/hdf5_load.c. */
#ifndef GNI_DL_IMPL_H
#define GNI_DL_IMPL_H

#include <stddef.h>

/* A symbol to resolve: its name and where its address goes (the address
 * of a function pointer, written through void ** as POSIX's dlsym
 * allows). */
typedef struct {
  const char *name;
  void **slot;
} gni_dl_sym;

/* dlopen() the library `soname` (RTLD_NOW | RTLD_LOCAL: nothing of it
 * enters the global namespace) and resolve syms[0 .. n-1] into their
 * slots.  Returns the handle, which stays open for the life of the
 * process, or NULL when the library cannot be loaded; *ok is 1 when every
 * symbol was found, else 0.  Called once, under the caller's
 * pthread_once. */
void *gni_dl_load(const char *soname, const gni_dl_sym *syms, size_t n,
                  int *ok);

#endif /* GNI_DL_IMPL_H */
