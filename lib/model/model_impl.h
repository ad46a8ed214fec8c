/* model_impl.h -- private to lib/model: shared between law.c (moduli,
 * paths) and run.c (closed form and CVODE). */
#ifndef GN_MODEL_IMPL_H
#define GN_MODEL_IMPL_H

#include <stddef.h>

#include <granum/gn_model.h>

/* c_A, c_G of Eq. 15's second line in form f, for eps_v the full
 * volumetric strain: d sigma_dev = c_A A d eps_v + c_G G^oct S d eps_dev. */
void gni_model_form_factors(gn_model_form f, double *cA, double *cG);
/* index i of the TABLE segment [t[i], t[i+1]] holding t (clamped) */
size_t gni_model_segment(const gn_model_path *p, double t);

#endif /* GN_MODEL_IMPL_H */
