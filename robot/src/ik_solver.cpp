#include "apm/robot/ik_solver.hpp"

#include <cmath>
#include <sstream>

namespace apm::robot {

std::string IkConfig::validate() const {
  std::ostringstream err;
  if (!(position_tolerance_m > 0.0)) err << "position_tolerance_m must be positive; ";
  if (!(orientation_tolerance_rad > 0.0)) err << "orientation_tolerance_rad must be positive; ";
  if (max_iterations < 1) err << "max_iterations must be >= 1; ";
  if (max_attempts < 1) err << "max_attempts must be >= 1; ";
  if (!(initial_damping > 0.0)) err << "initial_damping must be positive; ";
  if (!(orientation_weight_m > 0.0)) err << "orientation_weight_m must be positive; ";
  if (!(max_step_rad > 0.0)) err << "max_step_rad must be positive; ";
  return err.str();
}

const char* toString(IkStatus status) {
  switch (status) {
    case IkStatus::Success: return "success";
    case IkStatus::NotConverged: return "not converged";
    case IkStatus::InvalidInput: return "invalid input";
  }
  return "?";
}

Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d& T_current,
                                      const Eigen::Isometry3d& T_target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = T_target.translation() - T_current.translation();
  const Eigen::AngleAxisd dR(T_target.linear() * T_current.linear().transpose());
  e.tail<3>() = dR.axis() * dR.angle();
  return e;
}

IkSolver::IkSolver(const KinematicChain& chain, IkConfig config)
    : chain_(&chain), config_(config) {}

IkResult IkSolver::solve(const Eigen::Isometry3d& T_root_target, const JointVector& q_seed,
                         core::Rng& rng, std::uint32_t locked_mask) const {
  IkResult result;
  const int n = chain_->dof();
  if (std::string err = config_.validate(); !err.empty()) {
    result.status = IkStatus::InvalidInput;
    result.reason = "IkConfig: " + err;
    return result;
  }
  if (q_seed.size() != n || !chain_->withinLimits(q_seed, 1e-6)) {
    result.status = IkStatus::InvalidInput;
    result.reason = "seed must have " + std::to_string(n) + " values within the joint limits";
    return result;
  }
  const JointVector lower = chain_->lowerLimits();
  const JointVector upper = chain_->upperLimits();
  const double w = config_.orientation_weight_m;
  Eigen::Matrix<double, 6, 1> weights;
  weights << 1.0, 1.0, 1.0, w, w, w;
  // Weighted squared error: the quantity LM decreases.
  auto cost = [&](const Eigen::Matrix<double, 6, 1>& e) { return e.cwiseProduct(weights).squaredNorm(); };
  auto converged = [&](const Eigen::Matrix<double, 6, 1>& e) {
    return e.head<3>().norm() <= config_.position_tolerance_m &&
           e.tail<3>().norm() <= config_.orientation_tolerance_rad;
  };

  double best_cost = INFINITY;
  JointVector q = chain_->clampToLimits(q_seed);
  Eigen::Isometry3d T;
  Jacobian J;
  for (int attempt = 0; attempt < config_.max_attempts; ++attempt) {
    if (attempt > 0) {
      for (int i = 0; i < n; ++i)
        if (((locked_mask >> i) & 1U) == 0) q[i] = rng.uniform(lower[i], upper[i]);
    }
    ++result.attempts;
    double lambda = config_.initial_damping;
    chain_->forwardWithJacobian(q, T, J);
    Eigen::Matrix<double, 6, 1> e = poseError(T, T_root_target);
    double c = cost(e);
    for (int it = 0; it < config_.max_iterations && !converged(e); ++it) {
      ++result.iterations;
      Jacobian Jw = weights.asDiagonal() * J;
      for (int i = 0; i < n; ++i)
        if ((locked_mask >> i) & 1U) Jw.col(i).setZero();
      JointVector dq = JointVector::Zero(n);
      // Damped least squares in task space, dq = Jw^T (Jw Jw^T + lambda I)^-1 ew, on an active set:
      // a joint at a limit that the step pushes further out is frozen and the step re-solved, so
      // the other joints take over instead of the projection stalling the attempt.
      for (int pass = 0; pass < 3; ++pass) {
        Eigen::Matrix<double, 6, 6> A = Jw * Jw.transpose();
        A.diagonal().array() += lambda;
        const Eigen::Matrix<double, 6, 1> y = A.ldlt().solve(e.cwiseProduct(weights));
        dq.noalias() = Jw.transpose() * y;
        bool frozen = false;
        for (int i = 0; i < n; ++i) {
          const bool out = (q[i] <= lower[i] + 1e-12 && dq[i] < 0.0) ||
                           (q[i] >= upper[i] - 1e-12 && dq[i] > 0.0);
          if (out && Jw.col(i).squaredNorm() > 0.0) {
            Jw.col(i).setZero();
            frozen = true;
          }
        }
        if (!frozen) break;
      }
      if (const double norm = dq.norm(); norm > config_.max_step_rad) dq *= config_.max_step_rad / norm;
      const JointVector q_new = (q + dq).cwiseMax(lower).cwiseMin(upper);
      Eigen::Isometry3d T_new;
      Jacobian J_new;
      chain_->forwardWithJacobian(q_new, T_new, J_new);
      const Eigen::Matrix<double, 6, 1> e_new = poseError(T_new, T_root_target);
      const double c_new = cost(e_new);
      if (c_new < c) {
        q = q_new;
        J = J_new;
        e = e_new;
        c = c_new;
        lambda = std::max(lambda * 0.3, 1e-9);
      } else {
        lambda = std::min(lambda * 10.0, 1e3);
        if (lambda >= 1e3) break;  // stalled: restart elsewhere
      }
    }
    if (c < best_cost || converged(e)) {
      best_cost = c;
      result.q = q;
      result.position_error_m = e.head<3>().norm();
      result.orientation_error_rad = e.tail<3>().norm();
    }
    if (converged(e)) {
      result.status = IkStatus::Success;
      return result;
    }
  }
  result.status = IkStatus::NotConverged;
  std::ostringstream why;
  why << "no IK solution within tolerances after " << result.attempts << " attempts (best error "
      << result.position_error_m << " m, " << result.orientation_error_rad << " rad)";
  result.reason = why.str();
  return result;
}

}  // namespace apm::robot
