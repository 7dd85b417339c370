#include "apm/robot/tiago_model.hpp"

namespace apm::robot {

const char* armName(Arm arm) { return arm == Arm::Left ? "left" : "right"; }

std::string TiagoModel::defaultUrdfPath() { return std::string(APM_ROBOT_DATA_DIR) + "/tiago_dual.urdf"; }

TiagoModel::LoadResult TiagoModel::load(const TiagoModelConfig& config) {
  LoadResult result;
  const std::string path = config.urdf_path.empty() ? defaultUrdfPath() : config.urdf_path;
  UrdfParseResult parsed = loadUrdfFile(path);
  if (!parsed.ok()) {
    result.error = parsed.error;
    return result;
  }
  auto model = std::make_shared<TiagoModel>();
  model->urdf_ = std::move(parsed.model);
  auto build = [&](const std::string& tip, int expected_dof, KinematicChain& out) -> bool {
    auto chain = KinematicChain::fromUrdf(model->urdf_, config.base_link, tip);
    if (!chain.ok()) {
      result.error = path + ": " + chain.error;
      return false;
    }
    if (chain.chain.dof() != expected_dof || chain.chain.joints()[0].type != JointType::Prismatic) {
      result.error = path + ": chain to \"" + tip + "\" must have " + std::to_string(expected_dof) +
                     " moving joints, the first prismatic (torso); found " +
                     std::to_string(chain.chain.dof());
      return false;
    }
    out = std::move(chain.chain);
    return true;
  };
  if (!build(config.camera_frame, kHeadDof, model->head_) ||
      !build(config.grasp_frame_left, kArmDof, model->arm_left_) ||
      !build(config.grasp_frame_right, kArmDof, model->arm_right_))
    return result;
  result.model = std::move(model);
  return result;
}

Eigen::Isometry3d TiagoModel::T_B_C(double torso_m, double pan_rad, double tilt_rad) const {
  JointVector q(kHeadDof);
  q << torso_m, pan_rad, tilt_rad;
  return head_.forward(q);
}

Eigen::Isometry3d TiagoModel::T_W_C(const core::Pose2& base, double torso_m, double pan_rad,
                                    double tilt_rad) const {
  return base.toIsometry() * T_B_C(torso_m, pan_rad, tilt_rad);
}

Eigen::Isometry3d TiagoModel::T_B_G(Arm arm, const JointVector& q) const {
  return armChain(arm).forward(q);
}

Eigen::Isometry3d TiagoModel::T_W_G(const core::Pose2& base, Arm arm, const JointVector& q) const {
  return base.toIsometry() * T_B_G(arm, q);
}

}  // namespace apm::robot
