#pragma once
// A serial chain of a URDF tree from a root link to a tip link: forward kinematics, the geometric
// Jacobian and joint limits. Fixed joints are folded into the transform before the next moving
// joint, so FK costs one rigid product per moving joint.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "apm/robot/urdf.hpp"

namespace apm::robot {

inline constexpr int kMaxChainDof = 12;
// Fixed-capacity vectors: FK/IK in hot loops never touch the heap.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxChainDof, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxChainDof>;

struct ChainJoint {
  std::string name;
  std::string child_link;
  JointType type = JointType::Revolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // in the joint frame
  double lower = 0.0;
  double upper = 0.0;
  double velocity_limit = 0.0;
};

class KinematicChain {
 public:
  struct BuildResult;
  // Walks tip -> root through the URDF tree; fails if tip does not descend from root.
  static BuildResult fromUrdf(const UrdfModel& model, const std::string& root_link,
                              const std::string& tip_link);

  [[nodiscard]] int dof() const { return static_cast<int>(joints_.size()); }
  [[nodiscard]] const std::vector<ChainJoint>& joints() const { return joints_; }
  [[nodiscard]] const std::string& rootLink() const { return root_link_; }
  [[nodiscard]] const std::string& tipLink() const { return tip_link_; }
  // Index of a joint by name, -1 if not in the chain.
  [[nodiscard]] int jointIndex(const std::string& joint_name) const;

  // T_root_tip.
  [[nodiscard]] Eigen::Isometry3d forward(const JointVector& q) const;
  // T_root_tip and the geometric Jacobian (rows: linear velocity of the tip origin, angular
  // velocity; both in the root frame).
  void forwardWithJacobian(const JointVector& q, Eigen::Isometry3d& T_root_tip, Jacobian& J) const;
  // T_root_link for the child link of every moving joint (index i), then the tip (index dof()).
  void linkFrames(const JointVector& q, std::vector<Eigen::Isometry3d>& T_root_links) const;

  [[nodiscard]] JointVector lowerLimits() const;
  [[nodiscard]] JointVector upperLimits() const;
  [[nodiscard]] bool withinLimits(const JointVector& q, double tolerance = 1e-9) const;
  [[nodiscard]] JointVector clampToLimits(const JointVector& q) const;

 private:
  std::string root_link_;
  std::string tip_link_;
  std::vector<ChainJoint> joints_;
  std::vector<Eigen::Isometry3d> T_before_;  // fixed transform from previous moving frame to joint i
  Eigen::Isometry3d T_last_tip_ = Eigen::Isometry3d::Identity();  // last moving frame -> tip
};

struct KinematicChain::BuildResult {
  KinematicChain chain;
  std::string error;  // empty on success
  [[nodiscard]] bool ok() const { return error.empty(); }
};

// Yoshikawa manipulability sqrt(det(J J^T)) (0 at singularities).
double yoshikawaManipulability(const Jacobian& J);

}  // namespace apm::robot
