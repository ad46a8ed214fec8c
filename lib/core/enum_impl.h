/* enum_impl.h -- private: the one mechanism behind every public
 * gn_M_T_parse / gn_M_T_name pair (HACKING section 9).
 *
 * An enumerated type gn_M_T whose values run 0, 1, ..., n-1 gets both
 * functions from one list of lower-case names in value order:
 *
 *   GNI_ENUM_DEFINE(gn_tensor_mode, "uniaxial", "deviatoric", "general")
 *
 * defines
 *
 *   int gn_tensor_mode_parse(const char *s, gn_tensor_mode *v);
 *       GN_OK, or GN_EINVAL for NULL or an unknown name; case-insensitive
 *   const char *gn_tensor_mode_name(gn_tensor_mode v);
 *       the name, NULL for a value out of range
 *
 * so that name(0), name(1), ... up to the first NULL are every name, in
 * order (the tools build their --help lists and messages so).  Other
 * spellings a parser accepts (never printed) go in a table of aliases:
 *
 *   static const gni_enum_alias kernel_aliases[] = { { "gaussian", 0 },
 *                                                    { NULL, 0 } };
 *   GNI_ENUM_DEFINE_ALIASES(gn_cg_kernel, kernel_aliases, "gauss", ...)
 *
 * GNI_ENUM_PARSE defines the parser alone (an enum without a name
 * function in its header). */
#ifndef GNI_ENUM_IMPL_H
#define GNI_ENUM_IMPL_H

#include <stddef.h>

#include <granum/gn_error.h>

typedef struct {
  const char *name;
  int value;
} gni_enum_alias;

/* The value of s among names[0..n-1], then the aliases (NULL-terminated,
 * may be NULL), case-insensitive; -1 when s is NULL or none matches. */
int gni_enum_parse(const char *const *names, size_t n,
                   const gni_enum_alias *aliases, const char *s);
/* names[v], or NULL when v is outside 0..n-1. */
const char *gni_enum_name(const char *const *names, size_t n, int v);

#define GNI_ENUM_PARSER_(T, aliases)                                           \
  int T##_parse(const char *s, T *v)                                           \
  {                                                                            \
    int k = gni_enum_parse(T##_names_, sizeof T##_names_ / sizeof *T##_names_, \
                           (aliases), s);                                      \
    if (k < 0)                                                                 \
      return GN_EINVAL;                                                        \
    *v = (T)k;                                                                 \
    return GN_OK;                                                              \
  }

#define GNI_ENUM_DEFINE_ALIASES(T, aliases, ...)                               \
  static const char *const T##_names_[] = { __VA_ARGS__ };                     \
  GNI_ENUM_PARSER_(T, aliases)                                                 \
  const char *T##_name(T v)                                                    \
  {                                                                            \
    return gni_enum_name(T##_names_, sizeof T##_names_ / sizeof *T##_names_,   \
                         (int)v);                                              \
  }

#define GNI_ENUM_DEFINE(T, ...) GNI_ENUM_DEFINE_ALIASES(T, NULL, __VA_ARGS__)

#define GNI_ENUM_PARSE(T, ...)                                                 \
  static const char *const T##_names_[] = { __VA_ARGS__ };                     \
  GNI_ENUM_PARSER_(T, NULL)

#endif
