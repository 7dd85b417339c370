#pragma once
// Wavefront OBJ meshes (e.g. real YCB meshes) as triangle meshes and object models.
// Reads "v x y z [w]" and "f" lines (forms i, i/t, i//n, i/t/n; negative indices count back from
// the last vertex); polygons are fan-triangulated (fine for the convex faces exporters write);
// every other statement (vt, vn, o, g, s, usemtl, mtllib, l, ...) is ignored.
#include <istream>
#include <string>

#include "apm/core/triangle_mesh.hpp"
#include "apm/sim/object_model.hpp"

namespace apm::sim {

// Throws std::runtime_error "<source_name>:<line>: <what>" on a malformed line, an index of 0 or
// out of range, a face with fewer than 3 vertices, or a mesh without faces.
core::TriangleMesh parseObj(std::istream& in, const std::string& source_name, double scale = 1.0);
// Throws std::runtime_error naming the path if it cannot be opened, else as parseObj.
core::TriangleMesh loadObjMesh(const std::string& path, double scale = 1.0);

// A single-mesh object model. With recentre, the mesh is shifted so that its bounds' bottom centre
// is the object origin (the convention of the built-in models); it rests upright only.
ObjectModel makeMeshObjectModel(std::string id, core::TriangleMesh mesh, double mass_kg,
                                bool may_be_target = true, bool recentre = true);

}  // namespace apm::sim
