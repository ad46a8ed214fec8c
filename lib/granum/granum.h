/* granum.h -- umbrella header of libgranum: includes every public module. */
#ifndef GRANUM_H
#define GRANUM_H

#include "gn_common.h"
#include "gn_error.h"
#include "gn_table.h"
#include "gn_tensor.h"
#include "gn_box.h"
#include "gn_snapshot.h"
#include "gn_io.h"
#include "gn_hertz.h"
#include "gn_moduli.h"
#include "gn_poly.h"
#include "gn_region.h"
#include "gn_state.h"
#include "gn_jam.h"
#include "gn_wc.h"
#include "gn_fit.h"
#include "gn_dem.h"
#include "gn_polar.h"
#include "gn_model.h"
#include "gn_cg.h"

#endif /* GRANUM_H */
