#include "apm/robot/arm_collision.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <sstream>

namespace apm::robot {
namespace {

using Object = fcl::CollisionObjectd;

std::shared_ptr<fcl::CollisionGeometryd> fclShape(const UrdfShape& s, double padding) {
  switch (s.type) {
    case ShapeType::Box: {
      const Eigen::Vector3d d = s.box_size_m.array() + 2.0 * padding;
      return std::make_shared<fcl::Boxd>(d.x(), d.y(), d.z());
    }
    case ShapeType::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius_m + padding, s.length_m + 2.0 * padding);
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(s.radius_m + padding);
  }
  return nullptr;
}

bool collide(const Object& a, const Object& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

// A frame with z along p0 -> p1, centred between them (FCL capsules lie along z).
Eigen::Isometry3d segmentFrame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d d = p1 - p0;
  if (d.norm() > 1e-9)
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  T.translation() = 0.5 * (p0 + p1);
  return T;
}

}  // namespace

struct ArmCollisionChecker::Impl {
  std::shared_ptr<const TiagoModel> model;
  Arm arm = Arm::Left;
  Eigen::Isometry3d T_W_B = Eigen::Isometry3d::Identity();
  double torso_m = 0.0;
  ArmCollisionConfig config;
  // Arm: capsules per segment (link 1..7 origins, then the wrist), then gripper shapes.
  std::vector<double> segment_lengths;  // fixed per segment (set from the zero pose)
  mutable std::vector<std::unique_ptr<Object>> arm_objects;
  std::vector<Eigen::Isometry3d> T_G_gripper_shapes;  // grasp frame -> gripper shape
  std::vector<std::unique_ptr<Object>> body;
  std::vector<std::string> body_names;
  std::vector<std::unique_ptr<Object>> scene;
  std::vector<std::string> scene_names;
  std::vector<std::vector<bool>> allowed;  // [arm object][body object]

  [[nodiscard]] std::size_t segmentCount() const { return segment_lengths.size(); }

  // Places every arm object for q_arm.
  void place(const JointVector& q_arm) const {
    JointVector q(kArmDof);
    q[0] = torso_m;
    q.tail(7) = q_arm;
    std::vector<Eigen::Isometry3d> frames;
    model->armChain(arm).linkFrames(q, frames);
    // frames[1..7]: arm_1..arm_7 links; frames[8]: grasping frame.
    for (std::size_t s = 0; s < segmentCount(); ++s) {
      const Eigen::Vector3d p0 = frames[s + 1].translation();
      const Eigen::Vector3d p1 = s + 1 < 7 ? frames[s + 2].translation()
                                           : (frames[7] * Eigen::Vector3d(0, 0, config.wrist_length_m));
      arm_objects[s]->setTransform(T_W_B * segmentFrame(p0, p1));
      arm_objects[s]->computeAABB();
    }
    const Eigen::Isometry3d T_W_G = T_W_B * frames[8];
    for (std::size_t g = 0; g < T_G_gripper_shapes.size(); ++g) {
      arm_objects[segmentCount() + g]->setTransform(T_W_G * T_G_gripper_shapes[g]);
      arm_objects[segmentCount() + g]->computeAABB();
    }
  }

  // First colliding pair as text; empty when free. Scene first: it is what planning is about.
  [[nodiscard]] std::string firstCollision(bool want_text) const {
    for (std::size_t a = 0; a < arm_objects.size(); ++a) {
      for (std::size_t s = 0; s < scene.size(); ++s)
        if (collide(*arm_objects[a], *scene[s]))
          return want_text ? armPart(a) + " vs " + scene_names[s] : "x";
      for (std::size_t b = 0; b < body.size(); ++b)
        if (!allowed[a][b] && collide(*arm_objects[a], *body[b]))
          return want_text ? armPart(a) + " vs body " + body_names[b] : "x";
    }
    return {};
  }
  [[nodiscard]] std::string armPart(std::size_t a) const {
    return a < segmentCount() ? "arm segment " + std::to_string(a + 1)
                              : "gripper shape " + std::to_string(a - segmentCount());
  }
};

ArmCollisionChecker::ArmCollisionChecker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ArmCollisionChecker::~ArmCollisionChecker() = default;
ArmCollisionChecker::ArmCollisionChecker(ArmCollisionChecker&&) noexcept = default;
ArmCollisionChecker& ArmCollisionChecker::operator=(ArmCollisionChecker&&) noexcept = default;

ArmCollisionChecker::BuildResult ArmCollisionChecker::create(
    std::shared_ptr<const TiagoModel> model, Arm arm, const core::Pose2& base, double torso_m,
    const CollisionScene& scene, const ArmCollisionConfig& config) {
  BuildResult result;
  if (!model) {
    result.error = "no robot model";
    return result;
  }
  auto impl = std::make_unique<Impl>();
  impl->model = model;
  impl->arm = arm;
  impl->T_W_B = base.toIsometry();
  impl->torso_m = torso_m;
  impl->config = config;
  const UrdfModel& urdf = model->urdf();
  const std::string root = model->armChain(arm).rootLink();

  // Arm segments: lengths are configuration independent (joint origins on rigid links).
  JointVector q0 = JointVector::Zero(kArmDof);
  q0[0] = torso_m;
  std::vector<Eigen::Isometry3d> frames;
  model->armChain(arm).linkFrames(q0, frames);
  for (int s = 0; s < 7; ++s) {
    const Eigen::Vector3d p0 = frames[static_cast<std::size_t>(s) + 1].translation();
    const Eigen::Vector3d p1 = s + 1 < 7 ? frames[static_cast<std::size_t>(s) + 2].translation()
                                         : (frames[7] * Eigen::Vector3d(0, 0, config.wrist_length_m));
    const double length = (p1 - p0).norm();
    impl->segment_lengths.push_back(length);
    impl->arm_objects.push_back(std::make_unique<Object>(
        std::make_shared<fcl::Capsuled>(config.arm_link_radius_m + config.padding_m, length)));
  }
  // Gripper shapes from the URDF, expressed in the grasping frame.
  const std::string gripper_link = std::string("gripper_") + armName(arm) + "_link";
  const auto gripper_chain = KinematicChain::fromUrdf(urdf, gripper_link, model->armChain(arm).tipLink());
  if (!gripper_chain.ok() || urdf.findLink(gripper_link) == nullptr) {
    result.error = "gripper link \"" + gripper_link + "\" not found above the grasping frame";
    return result;
  }
  const Eigen::Isometry3d T_GL_G = gripper_chain.chain.forward(JointVector(0));
  for (const UrdfShape& s : urdf.findLink(gripper_link)->collisions) {
    if (!config.include_gripper_shapes) break;
    impl->T_G_gripper_shapes.push_back(T_GL_G.inverse() * s.T_link_shape);
    impl->arm_objects.push_back(std::make_unique<Object>(fclShape(s, config.padding_m)));
  }
  // Body shapes at this torso height (head at rest).
  for (const std::string& link : config.body_links) {
    const auto chain = KinematicChain::fromUrdf(urdf, root, link);
    if (!chain.ok()) {
      result.error = "body link: " + chain.error;
      return result;
    }
    JointVector q = JointVector::Zero(chain.chain.dof());
    if (chain.chain.dof() > 0 && chain.chain.joints()[0].type == JointType::Prismatic) q[0] = torso_m;
    const Eigen::Isometry3d T_W_L = impl->T_W_B * chain.chain.forward(q);
    int k = 0;
    for (const UrdfShape& s : urdf.findLink(link)->collisions) {
      impl->body.push_back(std::make_unique<Object>(fclShape(s, 0.0), T_W_L * s.T_link_shape));
      impl->body.back()->computeAABB();
      impl->body_names.push_back(link + "#" + std::to_string(k++));
    }
  }
  // Scene.
  for (std::size_t i = 0; i < scene.boxes_W.size(); ++i) {
    const core::Aabb& b = scene.boxes_W[i];
    const Eigen::Vector3d size = b.size();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = b.center();
    impl->scene.push_back(std::make_unique<Object>(
        std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()), T));
    impl->scene.back()->computeAABB();
    impl->scene_names.push_back("scene box " + std::to_string(i));
  }
  for (std::size_t i = 0; i < scene.meshes_W.size(); ++i) {
    const core::TriangleMesh& m = scene.meshes_W[i];
    if (m.empty()) continue;
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<Eigen::Vector3d> vertices;
    std::vector<fcl::Triangle> triangles;
    for (const auto& v : m.vertices) vertices.push_back(v.cast<double>());
    for (const auto& t : m.triangles)
      triangles.emplace_back(static_cast<std::size_t>(t.x()), static_cast<std::size_t>(t.y()),
                             static_cast<std::size_t>(t.z()));
    bvh->beginModel();
    bvh->addSubModel(vertices, triangles);
    bvh->endModel();
    impl->scene.push_back(std::make_unique<Object>(bvh, Eigen::Isometry3d::Identity()));
    impl->scene.back()->computeAABB();
    impl->scene_names.push_back("scene mesh " + std::to_string(i));
  }
  // Allowed pairs: arm-body pairs in contact in nearly all random configurations.
  impl->allowed.assign(impl->arm_objects.size(), std::vector<bool>(impl->body.size(), false));
  std::vector<std::vector<int>> hits(impl->arm_objects.size(), std::vector<int>(impl->body.size(), 0));
  core::Rng rng(config.seed);
  const JointVector lower = model->armChain(arm).lowerLimits();
  const JointVector upper = model->armChain(arm).upperLimits();
  for (int k = 0; k < config.allowed_pair_samples; ++k) {
    JointVector q(7);
    for (int i = 0; i < 7; ++i) q[i] = rng.uniform(lower[i + 1], upper[i + 1]);
    impl->place(q);
    for (std::size_t a = 0; a < impl->arm_objects.size(); ++a)
      for (std::size_t b = 0; b < impl->body.size(); ++b)
        hits[a][b] += collide(*impl->arm_objects[a], *impl->body[b]) ? 1 : 0;
  }
  for (std::size_t a = 0; a < impl->arm_objects.size(); ++a)
    for (std::size_t b = 0; b < impl->body.size(); ++b)
      impl->allowed[a][b] = hits[a][b] >= config.always_colliding_fraction * config.allowed_pair_samples;
  result.checker.reset(new ArmCollisionChecker(std::move(impl)));
  return result;
}

bool ArmCollisionChecker::inCollision(const JointVector& q_arm) const {
  impl_->place(q_arm);
  return !impl_->firstCollision(false).empty();
}

std::string ArmCollisionChecker::describeCollision(const JointVector& q_arm) const {
  impl_->place(q_arm);
  return impl_->firstCollision(true);
}

int ArmCollisionChecker::disabledPairCount() const {
  int n = 0;
  for (const auto& row : impl_->allowed)
    for (bool a : row) n += a ? 1 : 0;
  return n;
}

double ArmCollisionChecker::torso() const { return impl_->torso_m; }

}  // namespace apm::robot
