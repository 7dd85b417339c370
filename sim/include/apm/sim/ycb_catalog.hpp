#pragma once
// The YCB objects of the paper's scenes as primitive models, with the YCB table's outer
// dimensions and masses (Calli et al. 2015; see shared/reference/ycb-objects.md).
//
// Nominal sizes (x, y, z) in the object frame, z = height upright:
//   003_cracker_box 0.060 x 0.158 x 0.210, 004_sugar_box 0.038 x 0.089 x 0.175,
//   006_mustard_bottle 0.050 x 0.085 x 0.175 (rounded box + cap),
//   008_pudding_box 0.035 x 0.110 x 0.089, 009_gelatin_box 0.028 x 0.085 x 0.073,
//   010_potted_meat_can 0.050 x 0.097 x 0.082 (rounded box), 011_banana 0.190 long, 0.036 thick
//   (arc of capsules, lying flat), 021_bleach_cleanser 0.098 x 0.065 x 0.250 (box + cap + handle),
//   025_mug 0.080 diameter x 0.082 (tube + handle, 0.117 overall in x),
//   061_foam_brick 0.050 x 0.075 x 0.050.
#include "apm/sim/object_model.hpp"

namespace apm::sim {

// The ten models above, built once (thread-safe static initialisation).
const ObjectCatalog& ycbCatalog();

// Builds the catalogue afresh, e.g. to add OBJ models to a copy.
ObjectCatalog makeYcbCatalog();

}  // namespace apm::sim
