#pragma once
// Does the open gripper, moving straight from the pre-grasp pose to the grasp pose, cut into the
// ground-truth scene? (private to apm_sim_physics)
#include <string>
#include <vector>

#include "apm/core/gripper_model.hpp"
#include "apm/sim/scene.hpp"

namespace apm::sim::physics {

// Every box of the gripper (finger -y, finger +y, palm) moves along its own z axis (= z_G), so
// its swept volume is exactly a box longer by pre_grasp_offset_m; each is tested with FCL against
// the floor (half-space z <= 0), the table's boxes, the obstacles and every object's parts
// (native boxes, spheres, cylinders, capsules; tubes and meshes as BVH meshes, so a finger may
// enter a mug). Returns "finger +y vs table top"-style descriptions, empty when the path is clear.
std::vector<std::string> approachCollisions(const Scene& scene, const Eigen::Isometry3d& T_W_G,
                                            const core::GripperModel& gripper,
                                            double pre_grasp_offset_m,
                                            const ObjectCatalog& catalog);

}  // namespace apm::sim::physics
