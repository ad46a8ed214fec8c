/* dl.c -- a shared library loaded at its first call (dl_impl.h). */
#include <config.h>

#include "core/dl_impl.h"

#if defined(GN_HDF5_SONAME) || defined(GN_LAPACKE_SONAME)
#include <dlfcn.h>

void *
gni_dl_load(const char *soname, const gni_dl_sym *syms, size_t n, int *ok)
{
  *ok = 0;
  void *lib = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (!lib)
    return NULL;
  int all = 1;
  for (size_t k = 0; k < n; k++)
    if (!(*syms[k].slot = dlsym(lib, syms[k].name)))
      all = 0;
  *ok = all;
  return lib;
}
#else
/* both libraries are linked as usual: nothing to load */
typedef int gni_dl_unused;
#endif
