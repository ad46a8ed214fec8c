/* test-enum.c -- every public gn_M_T_parse / gn_M_T_name pair follows the
 * one rule of HACKING section 9 (lib/core/enum_impl.h): name(0), name(1),
 * ... are the names up to the first NULL (NULL also for -1), each parses
 * back to its value, in upper case too (parsing is case-insensitive), and
 * an unknown name or NULL is GN_EINVAL with the value untouched.  The
 * expected counts and first names are the headers' enumerations. */
#include <config.h>

#include <ctype.h>
#include <string.h>

#include <granum/granum.h>

#include "tap.h"

#define CHECK_ENUM(T, count, first)                                            \
  do {                                                                         \
    int n_ = 0, back_ok_ = 1;                                                  \
    for (int v_ = 0; v_ < 64 && T##_name((T)v_); v_++) {                       \
      const char *nm_ = T##_name((T)v_);                                       \
      char up_[64];                                                            \
      size_t k_ = 0;                                                           \
      for (; nm_[k_] && k_ < sizeof up_ - 1; k_++)                             \
        up_[k_] = (char)toupper((unsigned char)nm_[k_]);                       \
      up_[k_] = '\0';                                                          \
      T a_, b_;                                                                \
      back_ok_ &= T##_parse(nm_, &a_) == GN_OK && (int)a_ == v_                \
                  && T##_parse(up_, &b_) == GN_OK && (int)b_ == v_;            \
      for (const char *p_ = nm_; *p_; p_++)                                    \
        back_ok_ &= !isupper((unsigned char)*p_);                              \
      n_++;                                                                    \
    }                                                                          \
    tap_ok(n_ == (count) && T##_name((T)n_) == NULL                            \
               && T##_name((T)-1) == NULL,                                     \
           #T ": %d names, name(%d) and name(-1) NULL", n_, n_);               \
    tap_ok(back_ok_ &&strcmp(T##_name((T)0), (first)) == 0,                    \
           #T ": each name (lower case) parses back, in upper case too; "      \
              "name(0) = %s",                                                  \
           T##_name((T)0));                                                    \
    T x_ = (T)1;                                                               \
    tap_ok(T##_parse("no-such-name", &x_) == GN_EINVAL                         \
               && T##_parse(NULL, &x_) == GN_EINVAL                            \
               && T##_parse("", &x_) == GN_EINVAL && (int)x_ == 1,             \
           #T ": unknown, NULL and empty names are GN_EINVAL, value kept");    \
  } while (0)

int
main(void)
{
  CHECK_ENUM(gn_tensor_solver, 3, "auto");
  CHECK_ENUM(gn_tensor_mode, 3, "uniaxial");
  CHECK_ENUM(gn_hertz_method, 6, "auto");
  CHECK_ENUM(gn_jam_mode, 4, "iso");
  CHECK_ENUM(gn_jam_qparam, 4, "sdevmax");
  CHECK_ENUM(gn_wc_fform, 2, "expinv");
  CHECK_ENUM(gn_fit_law, GN_FIT_NLAWS, "pstar");
  CHECK_ENUM(gn_dem_model, 2, "linear");
  CHECK_ENUM(gn_dem_wave, 2, "linear");
  CHECK_ENUM(gn_dem_cycle, 3, "load");
  CHECK_ENUM(gn_dem_axis, 3, "strain");
  CHECK_ENUM(gn_dem_protocol, 9, "gas");
  CHECK_ENUM(gn_dem_phase, 9, "gas");
  CHECK_ENUM(gn_dem_compression, 2, "cos");
  CHECK_ENUM(gn_dem_damping, 2, "viscosity");
  CHECK_ENUM(gn_polar_method, 4, "moment");
  CHECK_ENUM(gn_polar_quantity, 4, "contacts");
  CHECK_ENUM(gn_polar_binning, 2, "width");
  CHECK_ENUM(gn_polar_weight, 2, "paper");
  CHECK_ENUM(gn_model_kind, 2, "full");
  CHECK_ENUM(gn_model_form, 2, "kumar2014");
  CHECK_ENUM(gn_model_method, 3, "auto");
  CHECK_ENUM(gn_model_lmm, 2, "bdf");
  CHECK_ENUM(gn_model_pathname, 5, "iso");
  CHECK_ENUM(gn_cg_kernel, 3, "gauss");
  /* an alias parses, and is never printed */
  gn_cg_kernel k = GN_CG_KERNEL_LUCY;
  tap_ok(gn_cg_kernel_parse("Gaussian", &k) == GN_OK && k == GN_CG_KERNEL_GAUSS
             && strcmp(gn_cg_kernel_name(k), "gauss") == 0,
         "gn_cg_kernel: the alias gaussian parses to gauss");
  gn_model_dirname d;
  tap_ok(gn_model_dirname_parse("D2", &d) == GN_OK && d == GN_MODEL_DIRNAME_D2,
         "gn_model_dirname (a parser alone): D2");
  /* one concept, one numbering (HACKING section 1): the contact models of
   * gn_moduli and gn_dem (GN_MODEL_HERTZ = 0 and GN_DEM_LINEAR = 0 once) */
  tap_ok(GN_MODULI_MODEL_LINEAR == 0 && GN_DEM_MODEL_LINEAR == 0
             && (int)GN_MODULI_MODEL_HERTZ == (int)GN_DEM_MODEL_HERTZ,
         "the contact models: LINEAR = 0, HERTZ = 1 in gn_moduli and gn_dem");
  /* the format registry has its own table (gn_io_format_get) and the same
   * rule */
  gn_io_format f;
  tap_ok(gn_io_format_parse("lammps", &f) == GN_OK
             && strcmp(gn_io_format_name(f), "lammps") == 0,
         "gn_io_format: lammps parses back");
  return tap_done();
}
