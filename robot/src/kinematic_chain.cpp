#include "apm/robot/kinematic_chain.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace apm::robot {
namespace {

// The motion of one joint at value q, in its own frame.
Eigen::Isometry3d jointMotion(const ChainJoint& joint, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (joint.type == JointType::Prismatic) {
    M.translation() = joint.axis * q;
  } else {
    M.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  }
  return M;
}

// R * Rz(q) for the common case of a z-axis joint: only the first two columns change.
void rotateAboutLocalZ(Eigen::Matrix3d& R, double q) {
  const double c = std::cos(q), s = std::sin(q);
  const Eigen::Vector3d x = R.col(0), y = R.col(1);
  R.col(0) = c * x + s * y;
  R.col(1) = c * y - s * x;
}

}  // namespace

KinematicChain::BuildResult KinematicChain::fromUrdf(const UrdfModel& model,
                                                     const std::string& root_link,
                                                     const std::string& tip_link) {
  BuildResult result;
  if (model.findLink(root_link) == nullptr) {
    result.error = "chain root link \"" + root_link + "\" is not in the URDF";
    return result;
  }
  if (model.findLink(tip_link) == nullptr) {
    result.error = "chain tip link \"" + tip_link + "\" is not in the URDF";
    return result;
  }
  std::vector<const UrdfJoint*> path;  // tip -> root
  std::string link = tip_link;
  while (link != root_link) {
    const UrdfJoint* joint = model.parentJoint(link);
    // The step bound guards against a cycle in a malformed tree.
    if (joint == nullptr || path.size() > model.joints.size()) {
      result.error = "link \"" + tip_link + "\" does not descend from \"" + root_link + "\"";
      return result;
    }
    path.push_back(joint);
    link = joint->parent_link;
  }
  std::reverse(path.begin(), path.end());
  KinematicChain& chain = result.chain;
  chain.root_link_ = root_link;
  chain.tip_link_ = tip_link;
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  for (const UrdfJoint* j : path) {
    pending = pending * j->T_parent_joint;
    if (j->type == JointType::Fixed) continue;
    if (chain.joints_.size() >= static_cast<std::size_t>(kMaxChainDof)) {
      result.error = "chain has more than " + std::to_string(kMaxChainDof) + " moving joints";
      return result;
    }
    ChainJoint cj;
    cj.name = j->name;
    cj.child_link = j->child_link;
    cj.type = j->type;
    cj.axis = j->axis;
    cj.lower = j->lower;
    cj.upper = j->upper;
    cj.velocity_limit = j->velocity_limit;
    chain.joints_.push_back(cj);
    chain.T_before_.push_back(pending);
    pending = Eigen::Isometry3d::Identity();
  }
  chain.T_last_tip_ = pending;
  return result;
}

int KinematicChain::jointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

Eigen::Isometry3d KinematicChain::forward(const JointVector& q) const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const ChainJoint& joint = joints_[i];
    const double qi = q[static_cast<Eigen::Index>(i)];
    p += R * T_before_[i].translation();
    R = R * T_before_[i].linear();
    if (joint.type == JointType::Prismatic) p += R * (joint.axis * qi);
    else if (joint.axis == Eigen::Vector3d::UnitZ()) rotateAboutLocalZ(R, qi);
    else R = R * Eigen::AngleAxisd(qi, joint.axis).toRotationMatrix();
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R * T_last_tip_.linear();
  T.translation() = p + R * T_last_tip_.translation();
  return T;
}

void KinematicChain::forwardWithJacobian(const JointVector& q, Eigen::Isometry3d& T_root_tip,
                                         Jacobian& J) const {
  const auto n = static_cast<Eigen::Index>(joints_.size());
  J.resize(6, n);
  // Joint axes and origins in the root frame; columns need the tip position, so fill them after.
  // Rotation and translation are kept apart (3x3 products, not 4x4): this runs ~1e9 times when
  // the reachability map is built.
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxChainDof> axes(3, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxChainDof> origins(3, n);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const ChainJoint& joint = joints_[ui];
    p += R * T_before_[ui].translation();
    R = R * T_before_[ui].linear();
    origins.col(i) = p;
    if (joint.type == JointType::Prismatic) {
      axes.col(i) = R * joint.axis;
      p += axes.col(i) * q[i];
    } else if (joint.axis == Eigen::Vector3d::UnitZ()) {
      axes.col(i) = R.col(2);
      rotateAboutLocalZ(R, q[i]);
    } else {
      axes.col(i) = R * joint.axis;
      R = R * Eigen::AngleAxisd(q[i], joint.axis).toRotationMatrix();
    }
  }
  T_root_tip = Eigen::Isometry3d::Identity();
  T_root_tip.linear() = R * T_last_tip_.linear();
  T_root_tip.translation() = p + R * T_last_tip_.translation();
  const Eigen::Vector3d p_tip = T_root_tip.translation();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (joints_[static_cast<std::size_t>(i)].type == JointType::Prismatic) {
      J.col(i).head<3>() = axes.col(i);
      J.col(i).tail<3>().setZero();
    } else {
      J.col(i).head<3>() = axes.col(i).cross(p_tip - origins.col(i));
      J.col(i).tail<3>() = axes.col(i);
    }
  }
}

void KinematicChain::linkFrames(const JointVector& q,
                                std::vector<Eigen::Isometry3d>& T_root_links) const {
  T_root_links.resize(joints_.size() + 1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    T = T * T_before_[i] * jointMotion(joints_[i], q[static_cast<Eigen::Index>(i)]);
    T_root_links[i] = T;
  }
  T_root_links.back() = T * T_last_tip_;
}

JointVector KinematicChain::lowerLimits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<std::size_t>(i)].lower;
  return v;
}
JointVector KinematicChain::upperLimits() const {
  JointVector v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[static_cast<std::size_t>(i)].upper;
  return v;
}
bool KinematicChain::withinLimits(const JointVector& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    const auto& j = joints_[static_cast<std::size_t>(i)];
    if (!(q[i] >= j.lower - tolerance && q[i] <= j.upper + tolerance)) return false;
  }
  return true;
}
JointVector KinematicChain::clampToLimits(const JointVector& q) const {
  JointVector out = q;
  for (int i = 0; i < dof(); ++i) {
    const auto& j = joints_[static_cast<std::size_t>(i)];
    out[i] = std::clamp(q[i], j.lower, j.upper);
  }
  return out;
}

double yoshikawaManipulability(const Jacobian& J) {
  const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  // J J^T is symmetric positive semi-definite: sqrt(det) is the product of the Cholesky diagonal
  // (cheaper than LU); a failed factorisation means a singular Jacobian.
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(JJt);
  if (llt.info() != Eigen::Success) return 0.0;
  return llt.matrixLLT().diagonal().prod();
}

}  // namespace apm::robot
