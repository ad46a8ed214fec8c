/* moduli_impl.h -- private to the gn_moduli module. */
#ifndef GN_MODULI_IMPL_H
#define GN_MODULI_IMPL_H

#include <granum/gn_common.h>

/* 2 int_0^1 x^power sqrt(b + c x^2)_+ dx by GSL QAG/QAGS on the contact
 * support, relative tolerance tol (hertz_integrals.c). */
int gni_hertz_moment_quad(double b, double c, int power, double tol,
                          gn_result *r);

#endif
