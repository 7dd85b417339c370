#include "apm/io/snapshot_json.hpp"

#include <Eigen/Geometry>

namespace apm::io {
namespace {

const char* modeName(core::GoalMode mode) {
  return mode == core::GoalMode::Explore ? "explore" : "grasp";
}

nlohmann::json xy(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }
nlohmann::json xyz(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

nlohmann::json toJson(const core::Pose2& pose) {
  return {{"x_m", pose.x_m}, {"y_m", pose.y_m}, {"yaw_rad", pose.yaw_rad}};
}

nlohmann::json poseToJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"position_m", xyz(T.translation())},
          {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json toJson(const core::Decision& d) {
  nlohmann::json j{{"kind", core::toString(d.kind)},
                   {"next_base", toJson(d.next_base_W)},
                   {"look_at_m", xyz(d.look_at_W)}};
  if (d.kind == core::DecisionKind::Abort) j["abort_reason"] = core::toString(d.abort_reason);
  if (d.kind == core::DecisionKind::Grasp) {
    j["grasp"] = {{"T_W_G", poseToJson(d.grasp.T_W_G)},
                  {"quality", d.grasp.quality},
                  {"width_m", d.grasp.width_m}};
    j["grasp_index"] = d.grasp_index;
  }
  return j;
}

nlohmann::json toJson(const core::StepSnapshot& s) {
  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : s.goals)
    goals.push_back({{"index", g.goal.index},
                     {"azimuth_rad", g.goal.azimuth_rad},
                     {"pose", toJson(g.goal.pose_W)},
                     {"status", core::toString(g.goal.status)},
                     {"path_status", core::toString(g.path_status)}});
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& p : s.paths) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& q : p.points_W) points.push_back(xy(q));
    nlohmann::json views = nlohmann::json::array();
    for (const auto& v : p.views)
      views.push_back({{"T_W_C", poseToJson(v.T_W_C)},
                       {"ig", v.ig},
                       {"dist_m", v.dist_m},
                       {"position_index", v.position_index}});
    paths.push_back({{"goal_index", p.goal_index},
                     {"points_m", std::move(points)},
                     {"length_m", p.length_m},
                     {"views", std::move(views)},
                     {"j_ig", p.j_ig},
                     {"j_exec", p.j_exec},
                     {"utility", p.utility},
                     {"best_grasp_index", p.best_grasp_index},
                     {"best_reach", p.best_reach},
                     {"turn_direction", p.turn_direction}});
  }
  nlohmann::json grasps = nlohmann::json::array();
  for (const auto& g : s.grasps)
    grasps.push_back({{"T_W_G", poseToJson(g.T_W_G)},
                      {"quality", g.quality},
                      {"width_m", g.width_m},
                      {"stable", g.stable},
                      {"best_reach", g.best_reach}});
  const auto& t = s.timings;
  return {{"step_index", s.step_index},
          {"base", toJson(s.base_W)},
          {"T_W_C", poseToJson(s.T_W_C)},
          {"mode", modeName(s.mode)},
          {"covered_azimuth_rad", s.covered_azimuth_rad},
          {"goals", std::move(goals)},
          {"paths", std::move(paths)},
          {"chosen_path", s.chosen_path},
          {"grasps", std::move(grasps)},
          {"decision", toJson(s.decision)},
          {"timings_ms",
           {{"integrate", t.integrate_ms},
            {"detect", t.detect_ms},
            {"goals", t.goals_ms},
            {"astar", t.astar_ms},
            {"ig", t.ig_ms},
            {"reach", t.reach_ms},
            {"exec_check", t.exec_check_ms},
            {"total", t.total_ms}}}};
}

}  // namespace apm::io
