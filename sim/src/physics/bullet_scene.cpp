#include "bullet_scene.hpp"

#include <map>

namespace apm::sim::physics {

std::string objectName(const Scene& scene, std::size_t i) {
  std::string s = "object " + std::to_string(i) + " (" + scene.objects[i].model_id;
  if (static_cast<int>(i) == scene.target_index) s += ", the target";
  return s + ")";
}

std::string tableBoxName(std::size_t i) {
  return i == 0 ? "table top" : "table leg " + std::to_string(i);
}

SceneBodies addScene(BulletWorld& world, const Scene& scene, const ObjectCatalog& catalog,
                     const ShapeSettings& shapes, double body_friction) {
  BodySpec floor;
  floor.shape = world.own(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0));
  floor.friction = body_friction;
  floor.name = "floor";
  world.addBody(floor);

  const auto addStaticBox = [&](const OrientedBox& box, std::string name) {
    BodySpec spec;
    spec.shape = makeBox(world, 0.5 * box.size_m, shapes.collision_margin_m);
    spec.T_W_body = toBt(box.T_W_B);
    spec.friction = body_friction;
    spec.name = std::move(name);
    world.addBody(spec);
  };
  const std::vector<OrientedBox> table = scene.table.boxes();
  for (std::size_t i = 0; i < table.size(); ++i) addStaticBox(table[i], tableBoxName(i));
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i)
    addStaticBox(scene.obstacles[i].box(), "obstacle " + std::to_string(i));

  SceneBodies out;
  std::map<std::string, ObjectShape> by_model;  // one compound per model id, shared by its copies
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const ObjectModel& model = catalog.at(o.model_id);
    auto it = by_model.find(model.id);
    if (it == by_model.end()) it = by_model.emplace(model.id, buildObjectShape(world, model, shapes)).first;
    const ObjectShape& shape = it->second;
    BodySpec spec;
    spec.shape = shape.shape;
    spec.mass_kg = model.mass_kg;
    spec.inertia = shape.inertia;
    spec.T_W_body = toBt(o.pose.T_W_O() * shape.T_O_C);
    spec.friction = body_friction;
    spec.group = kGroupObject;
    spec.name = objectName(scene, i);
    out.objects.push_back(world.addBody(spec));
    out.T_C_O.push_back(shape.T_O_C.inverse());
  }
  return out;
}

}  // namespace apm::sim::physics
