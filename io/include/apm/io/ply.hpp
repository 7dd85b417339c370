#pragma once
// PLY export (binary little endian by default, ASCII on request) for meshes and point clouds.
// Mesh: "element vertex N" (float x, y, z) and "element face M" (list uchar int vertex_indices).
// Cloud: "element vertex N" (float x, y, z [, float nx, ny, nz]).
// Throws std::runtime_error if the file cannot be written.
#include <string>

#include "apm/core/point_cloud.hpp"
#include "apm/core/triangle_mesh.hpp"

namespace apm::io {

enum class PlyFormat { BinaryLittleEndian, Ascii };

void writePly(const std::string& path, const core::TriangleMesh& mesh,
              PlyFormat format = PlyFormat::BinaryLittleEndian);
void writePly(const std::string& path, const core::PointCloud& cloud,
              PlyFormat format = PlyFormat::BinaryLittleEndian);

// In-memory forms of the above (the exact file bytes).
[[nodiscard]] std::string encodePly(const core::TriangleMesh& mesh, PlyFormat format);
[[nodiscard]] std::string encodePly(const core::PointCloud& cloud, PlyFormat format);

}  // namespace apm::io
