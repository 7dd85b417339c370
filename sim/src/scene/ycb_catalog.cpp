#include "apm/sim/ycb_catalog.hpp"

#include <cmath>
#include <numbers>
#include <utility>

namespace apm::sim {
namespace {

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Lying on the face whose normal is the object's x axis (rotation about y by 90 deg).
Eigen::Quaterniond lyingOnX() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitY()));
}
// Lying on the face whose normal is the object's y axis (rotation about x by 90 deg).
Eigen::Quaterniond lyingOnY() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitX()));
}

ObjectModel finish(std::string id, std::string name, double mass_kg, std::vector<ShapePart> parts,
                   bool may_be_target, std::vector<Eigen::Quaterniond> rests) {
  ObjectModel m;
  m.id = std::move(id);
  m.name = std::move(name);
  m.mass_kg = mass_kg;
  m.parts = std::move(parts);
  m.may_be_target = may_be_target;
  m.resting_orientations = std::move(rests);
  m.nominal_size_m = modelAabb(m, Eigen::Isometry3d::Identity()).size();
  return m;
}

// A plain box of size (x, y, z), standing on its z face; may also lie on its largest side face.
ObjectModel boxObject(std::string id, std::string name, double mass_kg, Eigen::Vector3d size_m,
                      bool may_be_target) {
  std::vector<Eigen::Quaterniond> rests{Eigen::Quaterniond::Identity()};
  rests.push_back(size_m.y() >= size_m.x() ? lyingOnX() : lyingOnY());
  return finish(std::move(id), std::move(name), mass_kg,
                {ShapePart::box(size_m, at(0, 0, 0.5 * size_m.z()))}, may_be_target,
                std::move(rests));
}

// Rounded box: footprint x by y (y > x) with semicircular ends along y, height h, bottom at z0.
void roundedBox(std::vector<ShapePart>& parts, double x, double y, double h, double z0) {
  const double r = 0.5 * x;
  const double flat = y - x;
  parts.push_back(ShapePart::box({x, flat, h}, at(0, 0, z0 + 0.5 * h)));
  parts.push_back(ShapePart::cylinder(r, h, at(0, 0.5 * flat, z0 + 0.5 * h)));
  parts.push_back(ShapePart::cylinder(r, h, at(0, -0.5 * flat, z0 + 0.5 * h)));
}

ObjectModel pottedMeatCan() {
  std::vector<ShapePart> parts;
  roundedBox(parts, 0.050, 0.097, 0.082, 0.0);
  return finish("010_potted_meat_can", "potted meat can", 0.370, std::move(parts), true,
                {Eigen::Quaterniond::Identity(), lyingOnX()});
}

ObjectModel mustardBottle() {
  std::vector<ShapePart> parts;
  roundedBox(parts, 0.050, 0.085, 0.150, 0.0);
  parts.push_back(ShapePart::cylinder(0.012, 0.025, at(0, 0, 0.150 + 0.0125)));  // cap
  return finish("006_mustard_bottle", "mustard bottle", 0.603, std::move(parts), true,
                {Eigen::Quaterniond::Identity(), lyingOnX()});
}

// 0.190 m long, 0.036 m thick: five capsules along a 60 deg arc, lying flat (capsules in z = r).
ObjectModel banana() {
  const double r = 0.018;
  const double chord = 0.190 - 2.0 * r;  // between the end sphere centres
  const double half_span = std::numbers::pi / 6.0;
  const double R = 0.5 * chord / std::sin(half_span);
  const int n = 5;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= n; ++i) {
    const double phi = -half_span + 2.0 * half_span * static_cast<double>(i) / n;
    pts.emplace_back(R * std::sin(phi), R * std::cos(phi), r);
  }
  // Centre the arc's bounds in y: y spans [R cos(half_span) - r, R + r].
  const double y_mid = 0.5 * (R * std::cos(half_span) + R);
  std::vector<ShapePart> parts;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a = pts[i] - Eigen::Vector3d(0, y_mid, 0);
    const Eigen::Vector3d b = pts[i + 1] - Eigen::Vector3d(0, y_mid, 0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b - a).toRotationMatrix();
    T.translation() = 0.5 * (a + b);
    parts.push_back(ShapePart::capsule(r, (b - a).norm(), T));
  }
  return finish("011_banana", "banana", 0.066, std::move(parts), true,
                {Eigen::Quaterniond::Identity()});
}

// Body box 0.098 x 0.065 x 0.190, a cap on the +x side and a handle loop on the -x side, to 0.250.
ObjectModel bleachCleanser() {
  std::vector<ShapePart> parts;
  parts.push_back(ShapePart::box({0.098, 0.065, 0.190}, at(0, 0, 0.095)));
  parts.push_back(ShapePart::cylinder(0.015, 0.060, at(0.030, 0, 0.220)));          // neck + cap
  parts.push_back(ShapePart::box({0.020, 0.025, 0.060}, at(-0.037, 0, 0.220)));     // rear post
  parts.push_back(ShapePart::box({0.062, 0.025, 0.015}, at(-0.016, 0, 0.2425)));    // grip
  return finish("021_bleach_cleanser", "bleach cleanser", 1.131, std::move(parts), false,
                {Eigen::Quaterniond::Identity(), lyingOnY()});
}

// Cup: tube 0.080 diameter x 0.082, 4 mm wall, 6 mm bottom; C-shaped handle to x = 0.077
// (0.117 overall). Rests upright only.
ObjectModel mug() {
  std::vector<ShapePart> parts;
  parts.push_back(ShapePart::tube(0.040, 0.036, 0.082, 0.006, at(0, 0, 0.041)));
  parts.push_back(ShapePart::box({0.040, 0.012, 0.008}, at(0.057, 0, 0.066)));  // upper arm
  parts.push_back(ShapePart::box({0.040, 0.012, 0.008}, at(0.057, 0, 0.022)));  // lower arm
  parts.push_back(ShapePart::box({0.008, 0.012, 0.052}, at(0.073, 0, 0.044)));  // grip
  return finish("025_mug", "mug", 0.118, std::move(parts), true, {Eigen::Quaterniond::Identity()});
}

}  // namespace

ObjectCatalog makeYcbCatalog() {
  ObjectCatalog c;
  c.add(boxObject("003_cracker_box", "cracker box", 0.411, {0.060, 0.158, 0.210}, false));
  c.add(boxObject("004_sugar_box", "sugar box", 0.514, {0.038, 0.089, 0.175}, true));
  c.add(mustardBottle());
  c.add(boxObject("008_pudding_box", "pudding box", 0.187, {0.035, 0.110, 0.089}, true));
  c.add(boxObject("009_gelatin_box", "gelatin box", 0.097, {0.028, 0.085, 0.073}, true));
  c.add(pottedMeatCan());
  c.add(banana());
  c.add(bleachCleanser());
  c.add(mug());
  c.add(boxObject("061_foam_brick", "foam brick", 0.028, {0.050, 0.075, 0.050}, true));
  return c;
}

const ObjectCatalog& ycbCatalog() {
  static const ObjectCatalog catalog = makeYcbCatalog();
  return catalog;
}

}  // namespace apm::sim
