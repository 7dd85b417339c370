#include "apm/io/ply.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "apm/io/npy.hpp"  // writeFileBytes

namespace apm::io {

namespace {

void appendRaw(std::string& out, const void* p, std::size_t n) {
  out.append(static_cast<const char*>(p), n);
}

std::string header(const std::string& format, std::size_t vertices, bool normals,
                   std::size_t faces, bool with_faces) {
  std::ostringstream h;
  h << "ply\nformat " << format << " 1.0\ncomment apm (actpermoma)\n";
  h << "element vertex " << vertices << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
  if (with_faces) h << "element face " << faces << "\nproperty list uchar int vertex_indices\n";
  h << "end_header\n";
  return h.str();
}

const char* formatName(PlyFormat f) {
  return f == PlyFormat::Ascii ? "ascii" : "binary_little_endian";
}

}  // namespace

std::string encodePly(const core::TriangleMesh& mesh, PlyFormat format) {
  const auto nv = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    if ((t.array() < 0).any() || (t.array() >= nv).any())
      throw std::runtime_error("writePly: triangle index out of range");
  std::string out = header(formatName(format), mesh.vertices.size(), false, mesh.triangles.size(), true);
  if (format == PlyFormat::Ascii) {
    std::ostringstream s;
    s.precision(9);
    for (const auto& v : mesh.vertices) s << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : mesh.triangles) s << "3 " << t.x() << ' ' << t.y() << ' ' << t.z() << '\n';
    out += s.str();
  } else {
    out.reserve(out.size() + mesh.vertices.size() * 12 + mesh.triangles.size() * 13);
    for (const auto& v : mesh.vertices) appendRaw(out, v.data(), 12);
    for (const auto& t : mesh.triangles) {
      const std::uint8_t n = 3;
      appendRaw(out, &n, 1);
      const std::int32_t idx[3] = {t.x(), t.y(), t.z()};
      appendRaw(out, idx, 12);
    }
  }
  return out;
}

std::string encodePly(const core::PointCloud& cloud, PlyFormat format) {
  const bool normals = !cloud.normals.empty();
  if (normals && cloud.normals.size() != cloud.points.size())
    throw std::runtime_error("writePly: point cloud has " + std::to_string(cloud.normals.size()) +
                             " normals for " + std::to_string(cloud.points.size()) + " points");
  std::string out = header(formatName(format), cloud.points.size(), normals, 0, false);
  if (format == PlyFormat::Ascii) {
    std::ostringstream s;
    s.precision(9);
    for (std::size_t n = 0; n < cloud.points.size(); ++n) {
      const auto& p = cloud.points[n];
      s << p.x() << ' ' << p.y() << ' ' << p.z();
      if (normals) s << ' ' << cloud.normals[n].x() << ' ' << cloud.normals[n].y() << ' ' << cloud.normals[n].z();
      s << '\n';
    }
    out += s.str();
  } else {
    for (std::size_t n = 0; n < cloud.points.size(); ++n) {
      appendRaw(out, cloud.points[n].data(), 12);
      if (normals) appendRaw(out, cloud.normals[n].data(), 12);
    }
  }
  return out;
}

void writePly(const std::string& path, const core::TriangleMesh& mesh, PlyFormat format) {
  writeFileBytes(path, encodePly(mesh, format));
}
void writePly(const std::string& path, const core::PointCloud& cloud, PlyFormat format) {
  writeFileBytes(path, encodePly(cloud, format));
}

}  // namespace apm::io
