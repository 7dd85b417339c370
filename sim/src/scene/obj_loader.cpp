#include "apm/sim/obj_loader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace apm::sim {
namespace {

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> splitWs(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

bool parseDouble(std::string_view s, double& out) {
  // std::from_chars for double is locale-independent (GCC >= 11).
  const char* end = s.data() + s.size();
  const char* b = s.data();
  if (b != end && *b == '+') ++b;
  const auto r = std::from_chars(b, end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

bool parseLong(std::string_view s, long& out) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

struct PendingFace {
  std::vector<long> indices;  // 1-based, already resolved from negative
  std::size_t line;
};

}  // namespace

core::TriangleMesh parseObj(std::istream& in, const std::string& source_name, double scale) {
  if (!std::isfinite(scale) || !(scale > 0.0))
    throw std::invalid_argument("parseObj: scale must be positive");
  core::TriangleMesh mesh;
  std::vector<PendingFace> faces;
  std::string raw;
  std::size_t line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string_view line(raw);
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const auto tok = splitWs(line);
    if (tok.empty()) continue;
    if (tok[0] == "v") {
      if (tok.size() != 4 && tok.size() != 5)
        fail(source_name, line_no, "vertex needs 3 coordinates (optionally w), got " +
                                       std::to_string(tok.size() - 1));
      double c[3];
      for (int k = 0; k < 3; ++k)
        if (!parseDouble(tok[static_cast<std::size_t>(k) + 1], c[k]))
          fail(source_name, line_no,
               "bad vertex coordinate '" + std::string(tok[static_cast<std::size_t>(k) + 1]) + "'");
      double w = 1.0;
      if (tok.size() == 5 && (!parseDouble(tok[4], w) || w == 0.0))
        fail(source_name, line_no, "bad vertex weight '" + std::string(tok[4]) + "'");
      mesh.vertices.emplace_back(static_cast<float>(scale * c[0] / w),
                                 static_cast<float>(scale * c[1] / w),
                                 static_cast<float>(scale * c[2] / w));
    } else if (tok[0] == "f") {
      if (tok.size() < 4)
        fail(source_name, line_no,
             "face needs at least 3 vertices, got " + std::to_string(tok.size() - 1));
      PendingFace face{{}, line_no};
      for (std::size_t k = 1; k < tok.size(); ++k) {
        const std::string_view ref = tok[k].substr(0, tok[k].find('/'));  // v, v/t, v//n, v/t/n
        long idx = 0;
        if (!parseLong(ref, idx) || idx == 0)
          fail(source_name, line_no, "bad face vertex '" + std::string(tok[k]) + "'");
        if (idx < 0) {
          idx += static_cast<long>(mesh.vertices.size()) + 1;
          if (idx < 1)
            fail(source_name, line_no,
                 "relative index " + std::string(ref) + " before the first vertex");
        }
        face.indices.push_back(idx);
      }
      faces.push_back(std::move(face));
    }
    // Everything else (vt, vn, vp, o, g, s, usemtl, mtllib, l, p, ...) carries no geometry we use.
  }
  if (in.bad()) throw std::runtime_error(source_name + ": read error");
  const long n = static_cast<long>(mesh.vertices.size());
  if (n > std::numeric_limits<int>::max())
    throw std::runtime_error(source_name + ": too many vertices");
  for (const auto& f : faces) {
    for (const long idx : f.indices)
      if (idx > n)
        fail(source_name, f.line,
             "vertex index " + std::to_string(idx) + " out of range (" + std::to_string(n) +
                 " vertices)");
    const int i0 = static_cast<int>(f.indices[0] - 1);
    for (std::size_t k = 1; k + 1 < f.indices.size(); ++k)  // fan
      mesh.triangles.emplace_back(i0, static_cast<int>(f.indices[k] - 1),
                                  static_cast<int>(f.indices[k + 1] - 1));
  }
  if (mesh.triangles.empty())
    throw std::runtime_error(source_name + ":" + std::to_string(line_no) + ": no faces in file");
  return mesh;
}

core::TriangleMesh loadObjMesh(const std::string& path, double scale) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open OBJ file");
  return parseObj(in, path, scale);
}

ObjectModel makeMeshObjectModel(std::string id, core::TriangleMesh mesh, double mass_kg,
                                bool may_be_target, bool recentre) {
  if (recentre && !mesh.vertices.empty()) {
    Eigen::Vector3f lo = mesh.vertices[0], hi = mesh.vertices[0];
    for (const auto& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3f shift(-0.5f * (lo.x() + hi.x()), -0.5f * (lo.y() + hi.y()), -lo.z());
    for (auto& v : mesh.vertices) v += shift;
  }
  ObjectModel m;
  m.id = id;
  m.name = std::move(id);
  m.mass_kg = mass_kg;
  m.may_be_target = may_be_target;
  m.parts.push_back(ShapePart::meshPart(std::make_shared<const core::TriangleMesh>(std::move(mesh)),
                                        Eigen::Isometry3d::Identity()));
  m.nominal_size_m = modelAabb(m, Eigen::Isometry3d::Identity()).size();
  const std::string err = m.validate();
  if (!err.empty()) throw std::invalid_argument("makeMeshObjectModel '" + m.id + "': " + err);
  return m;
}

}  // namespace apm::sim
