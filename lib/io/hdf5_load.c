/* hdf5_load.c -- libhdf5 loaded at the first HDF5 call instead of at
 * start-up.
 *
 * Debian's libhdf5 pulls in libcurl (its S3 driver) and with it some thirty
 * TLS, Kerberos and LDAP libraries: loading and relocating them was about
 * 9 ms of the 10 ms every granum process spent before main(), whether it
 * touched an HDF5 file or not -- and batch runs start granum once per dump.
 * So libgranum does not link libhdf5 (configure.ac, GN_HDF5_SONAME): this
 * file defines every HDF5 function and predefined-type variable that
 * hdf5.c uses, with HDF5's own prototypes (<hdf5.h>; a mismatch does not
 * compile).  The first call dlopen()s the library by the soname that a
 * program linked with HDF5_LIBS names, once (pthread_once: thread-safe),
 * resolves the functions, runs H5open() and copies the predefined type ids
 * (H5T_NATIVE_DOUBLE_g ...) into the variables below; each function then
 * calls the library's.  These names are local to libgranum (it exports
 * only gn_*), so a program that links libhdf5 itself keeps its own; its
 * dlopen() then returns the same, already loaded library.
 *
 * If the library cannot be loaded (removed after granum was built), every
 * function returns HDF5's failure value and the HDF5 reader and writer
 * report that they cannot open the file -- where a linked libhdf5 would
 * have stopped every granum command at start-up.
 *
 * A new HDF5 call in hdf5.c: one line in GNI_H5_FUNCS (or GNI_H5_VARS for
 * a predefined type H5T_..._g, property class H5P_..._ID_g) -- the link of
 * libgranum's users names the missing one ("undefined reference").
 */
#include <config.h>

#include <dlfcn.h>
#include <pthread.h>

#include <hdf5.h>

#include "core/dl_impl.h"

/* X(return type, name, parameters, arguments, value on failure) */
#define GNI_H5_FUNCS(X)                                                        \
  X(herr_t, H5check_version, (unsigned a, unsigned b, unsigned c), (a, b, c),  \
    -1)                                                                        \
  X(herr_t, H5Aclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Acreate2,                                                         \
    (hid_t a, const char *b, hid_t c, hid_t d, hid_t e, hid_t f),              \
    (a, b, c, d, e, f), H5I_INVALID_HID)                                       \
  X(htri_t, H5Aexists, (hid_t a, const char *b), (a, b), -1)                   \
  X(hid_t, H5Aget_space, (hid_t a), (a), H5I_INVALID_HID)                      \
  X(hid_t, H5Aget_type, (hid_t a), (a), H5I_INVALID_HID)                       \
  X(hid_t, H5Aopen, (hid_t a, const char *b, hid_t c), (a, b, c),              \
    H5I_INVALID_HID)                                                           \
  X(herr_t, H5Aread, (hid_t a, hid_t b, void *c), (a, b, c), -1)               \
  X(herr_t, H5Awrite, (hid_t a, hid_t b, const void *c), (a, b, c), -1)        \
  X(herr_t, H5Dclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Dcreate2,                                                         \
    (hid_t a, const char *b, hid_t c, hid_t d, hid_t e, hid_t f, hid_t g),     \
    (a, b, c, d, e, f, g), H5I_INVALID_HID)                                    \
  X(hid_t, H5Dget_create_plist, (hid_t a), (a), H5I_INVALID_HID)               \
  X(haddr_t, H5Dget_offset, (hid_t a), (a), HADDR_UNDEF)                       \
  X(hid_t, H5Dget_space, (hid_t a), (a), H5I_INVALID_HID)                      \
  X(hsize_t, H5Dget_storage_size, (hid_t a), (a), 0)                           \
  X(hid_t, H5Dget_type, (hid_t a), (a), H5I_INVALID_HID)                       \
  X(hid_t, H5Dopen2, (hid_t a, const char *b, hid_t c), (a, b, c),             \
    H5I_INVALID_HID)                                                           \
  X(herr_t, H5Dread, (hid_t a, hid_t b, hid_t c, hid_t d, hid_t e, void *f),   \
    (a, b, c, d, e, f), -1)                                                    \
  X(herr_t, H5Dwrite,                                                          \
    (hid_t a, hid_t b, hid_t c, hid_t d, hid_t e, const void *f),              \
    (a, b, c, d, e, f), -1)                                                    \
  X(herr_t, H5Eget_auto2, (hid_t a, H5E_auto2_t * b, void **c), (a, b, c), -1) \
  X(herr_t, H5Eset_auto2, (hid_t a, H5E_auto2_t b, void *c), (a, b, c), -1)    \
  X(herr_t, H5Fclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Fcreate, (const char *a, unsigned b, hid_t c, hid_t d),           \
    (a, b, c, d), H5I_INVALID_HID)                                             \
  X(hid_t, H5Fopen, (const char *a, unsigned b, hid_t c), (a, b, c),           \
    H5I_INVALID_HID)                                                           \
  X(herr_t, H5Gclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Gcreate2, (hid_t a, const char *b, hid_t c, hid_t d, hid_t e),    \
    (a, b, c, d, e), H5I_INVALID_HID)                                          \
  X(hid_t, H5Gopen2, (hid_t a, const char *b, hid_t c), (a, b, c),             \
    H5I_INVALID_HID)                                                           \
  X(htri_t, H5Lexists, (hid_t a, const char *b, hid_t c), (a, b, c), -1)       \
  X(herr_t, H5Pclose, (hid_t a), (a), -1)                                      \
  X(int, H5Pget_external_count, (hid_t a), (a), -1)                            \
  X(H5D_layout_t, H5Pget_layout, (hid_t a), (a), H5D_LAYOUT_ERROR)             \
  X(int, H5Pget_nfilters, (hid_t a), (a), -1)                                  \
  X(herr_t, H5Sclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Screate, (H5S_class_t a), (a), H5I_INVALID_HID)                   \
  X(hid_t, H5Screate_simple, (int a, const hsize_t *b, const hsize_t *c),      \
    (a, b, c), H5I_INVALID_HID)                                                \
  X(int, H5Sget_simple_extent_dims, (hid_t a, hsize_t * b, hsize_t * c),       \
    (a, b, c), -1)                                                             \
  X(int, H5Sget_simple_extent_ndims, (hid_t a), (a), -1)                       \
  X(hssize_t, H5Sget_simple_extent_npoints, (hid_t a), (a), -1)                \
  X(H5S_class_t, H5Sget_simple_extent_type, (hid_t a), (a), H5S_NO_CLASS)      \
  X(herr_t, H5Tclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Tcopy, (hid_t a), (a), H5I_INVALID_HID)                           \
  X(htri_t, H5Tequal, (hid_t a, hid_t b), (a, b), -1)                          \
  X(H5T_class_t, H5Tget_class, (hid_t a), (a), H5T_NO_CLASS)                   \
  X(H5T_order_t, H5Tget_order, (hid_t a), (a), H5T_ORDER_ERROR)                \
  X(size_t, H5Tget_size, (hid_t a), (a), 0)                                    \
  X(herr_t, H5Tset_size, (hid_t a, size_t b), (a, b), -1)                      \
  X(herr_t, H5Tset_strpad, (hid_t a, H5T_str_t b), (a, b), -1)                 \
  X(herr_t, H5Dset_extent, (hid_t a, const hsize_t *b), (a, b), -1)            \
  X(herr_t, H5Gget_info, (hid_t a, H5G_info_t * b), (a, b), -1)                \
  X(herr_t, H5Lcreate_hard,                                                    \
    (hid_t a, const char *b, hid_t c, const char *d, hid_t e, hid_t f),        \
    (a, b, c, d, e, f), -1)                                                    \
  X(ssize_t, H5Lget_name_by_idx,                                               \
    (hid_t a, const char *b, H5_index_t c, H5_iter_order_t d, hsize_t e,       \
     char *f, size_t g, hid_t h),                                              \
    (a, b, c, d, e, f, g, h), -1)                                              \
  X(H5I_type_t, H5Iget_type, (hid_t a), (a), H5I_BADID)                        \
  X(herr_t, H5Oclose, (hid_t a), (a), -1)                                      \
  X(hid_t, H5Oopen, (hid_t a, const char *b, hid_t c), (a, b, c),              \
    H5I_INVALID_HID)                                                           \
  X(hid_t, H5Pcreate, (hid_t a), (a), H5I_INVALID_HID)                         \
  X(herr_t, H5Pfill_value_defined, (hid_t a, H5D_fill_value_t * b), (a, b),    \
    -1)                                                                        \
  X(int, H5Pget_chunk, (hid_t a, int b, hsize_t *c), (a, b, c), -1)            \
  X(herr_t, H5Pget_fill_value, (hid_t a, hid_t b, void *c), (a, b, c), -1)     \
  X(H5Z_filter_t, H5Pget_filter2,                                              \
    (hid_t a, unsigned b, unsigned *c, size_t *d, unsigned *e, size_t f,       \
     char *g, unsigned *h),                                                    \
    (a, b, c, d, e, f, g, h), H5Z_FILTER_ERROR)                                \
  X(herr_t, H5Pset_chunk, (hid_t a, int b, const hsize_t *c), (a, b, c), -1)   \
  X(herr_t, H5Pset_deflate, (hid_t a, unsigned b), (a, b), -1)                 \
  X(herr_t, H5Pset_fill_time, (hid_t a, H5D_fill_time_t b), (a, b), -1)        \
  X(herr_t, H5Pset_fill_value, (hid_t a, hid_t b, const void *c), (a, b, c),   \
    -1)                                                                        \
  X(herr_t, H5Pset_shuffle, (hid_t a), (a), -1)                                \
  X(herr_t, H5Sselect_hyperslab,                                               \
    (hid_t a, H5S_seloper_t b, const hsize_t *c, const hsize_t *d,             \
     const hsize_t *e, const hsize_t *f),                                      \
    (a, b, c, d, e, f), -1)                                                    \
  X(htri_t, H5Tis_variable_str, (hid_t a), (a), -1)

/* the library's variables that the H5T_ and H5P_ macros read */
#define GNI_H5_VARS(X)                                                         \
  X(H5P_CLS_DATASET_CREATE_ID_g)                                               \
  X(H5T_C_S1_g)                                                                \
  X(H5T_IEEE_F64LE_g)                                                          \
  X(H5T_NATIVE_DOUBLE_g)                                                       \
  X(H5T_NATIVE_INT_g)                                                          \
  X(H5T_NATIVE_INT32_g)                                                        \
  X(H5T_NATIVE_INT64_g)                                                        \
  X(H5T_NATIVE_LONG_g)                                                         \
  X(H5T_NATIVE_UINT_g)                                                         \
  X(H5T_STD_I32LE_g)                                                           \
  X(H5T_STD_I64LE_g)

/* the definitions of the variables <hdf5.h> declares extern */
#define DEFINE_VAR(v) hid_t v = H5I_INVALID_HID;
GNI_H5_VARS(DEFINE_VAR)
#undef DEFINE_VAR

static struct {
#define POINTER(ret, name, params, args, fail) ret(*name) params;
  GNI_H5_FUNCS(POINTER)
#undef POINTER
} h5;

#define SYM(ret, name, params, args, fail) { #name, (void **)&h5.name },
static const gni_dl_sym h5_syms[] = { GNI_H5_FUNCS(SYM) };
#undef SYM

static pthread_once_t h5_once = PTHREAD_ONCE_INIT;
static int h5_ok; /* written once, inside pthread_once */

static void
h5_load(void)
{
  int ok;
  void *lib = gni_dl_load(GN_HDF5_SONAME, h5_syms,
                          sizeof h5_syms / sizeof h5_syms[0], &ok);
  if (!lib)
    return;
  herr_t (*open)(void) = NULL;
  *(void **)&open = dlsym(lib, "H5open");
  /* no clean-up at exit (H5dont_atexit, before H5open): after a failed
   * write (a full disk, a file size limit) the file stays open inside
   * libhdf5 1.10.8 whatever H5Fclose returns, and its atexit handler
   * (H5_term_library) flushed it again and crashed (SIGSEGV in
   * H5F__close_cb; tests/tools/fulldisk.sh).  granum closes every handle
   * it opens; the process's exit frees the rest.  (It does nothing when
   * the program has initialised libhdf5 already.) */
  herr_t (*no_atexit)(void) = NULL;
  *(void **)&no_atexit = dlsym(lib, "H5dont_atexit");
  if (no_atexit)
    (void)no_atexit();
  if (!ok || !open || open() < 0)
    return;
  /* where the library keeps its variables: in a program that links
   * libhdf5 itself and reads them, the program's copies (copy
   * relocations: the library then writes there, not into its own), found
   * first in the global scope -- when that scope's H5open is this
   * library's (and not another HDF5's) */
  void *scope
      = dlsym(RTLD_DEFAULT, "H5open") == *(void **)&open ? RTLD_DEFAULT : lib;
  /* A program that links libgranum statically and libhdf5 too exports
   * the variables below itself (the libhdf5 it links refers to them):
   * the library's references then bind to these very variables, H5open
   * has just set them, and the library's own copies stay unset -- copying
   * those would undo it (every H5T_ type an invalid id: "cannot create
   * the HDF5 file" in a --disable-shared build's tests).  This file's
   * H5open is then the global one, so scope is lib: the variable found
   * first in the global scope says which case it is. */
#define COPY_VAR(v)                                                            \
  if (dlsym(RTLD_DEFAULT, #v) != (void *)&v) {                                 \
    const hid_t *p = dlsym(scope, #v);                                         \
    if (!p)                                                                    \
      return;                                                                  \
    v = *p;                                                                    \
  }
  GNI_H5_VARS(COPY_VAR)
#undef COPY_VAR
  h5_ok = 1; /* the handle stays open for the life of the process */
}

static int
h5_ready(void)
{
  pthread_once(&h5_once, h5_load);
  return h5_ok;
}

/* H5open: what the H5T_ macros call before they read a variable */
herr_t
H5open(void)
{
  return h5_ready() ? 0 : -1;
}

#define FORWARD(ret, name, params, args, fail)                                 \
  ret name params                                                              \
  {                                                                            \
    return h5_ready() ? h5.name args : (fail);                                 \
  }
GNI_H5_FUNCS(FORWARD)
#undef FORWARD
