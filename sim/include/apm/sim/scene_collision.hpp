#pragma once
// Interpenetration checks of a scene with FCL: native boxes, spheres, cylinders and capsules for
// convex parts, OBBRSS BVH meshes for tube and mesh parts.
#include <string>
#include <vector>

#include "apm/sim/scene.hpp"

namespace apm::sim {

struct CollisionPair {
  enum class Kind { ObjectObject, ObjectTable, ObjectObstacle };
  Kind kind = Kind::ObjectObject;
  int a = 0;  // object index
  int b = 0;  // ObjectObject: other object index (> a); ObjectTable: table box (0 top, 1-4 legs);
              // ObjectObstacle: obstacle index
  bool operator==(const CollisionPair&) const = default;
};

std::string describe(const CollisionPair& pair, const Scene& scene);

// All colliding pairs: object-object, object-table, object-obstacle. Empty for a valid scene
// (the generator leaves rest_gap_m between objects and the top, so resting is not contact).
std::vector<CollisionPair> findCollisions(const Scene& scene,
                                          const ObjectCatalog& catalog = ycbCatalog());

}  // namespace apm::sim
