/* enum.c -- names of enumerated values (core/enum_impl.h). */
#include <config.h>

#include <strings.h>

#include "core/enum_impl.h"

int
gni_enum_parse(const char *const *names, size_t n,
               const gni_enum_alias *aliases, const char *s)
{
  if (!s)
    return -1;
  for (size_t k = 0; k < n; k++)
    if (strcasecmp(s, names[k]) == 0)
      return (int)k;
  for (const gni_enum_alias *a = aliases; a && a->name; a++)
    if (strcasecmp(s, a->name) == 0)
      return a->value;
  return -1;
}

const char *
gni_enum_name(const char *const *names, size_t n, int v)
{
  return v >= 0 && (size_t)v < n ? names[v] : NULL;
}
