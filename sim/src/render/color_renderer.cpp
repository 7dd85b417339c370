#include "apm/sim/color_renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace apm::sim {
namespace {

void checkGl(const char* what) {
  const GLenum err = glGetError();
  if (err == GL_NO_ERROR) return;
  std::string msg("ColorRenderer: ");
  msg.append(what).append(" failed: GL error ").append(std::to_string(err));
  while (glGetError() != GL_NO_ERROR) {
  }
  throw std::runtime_error(msg);
}

// Clip coordinates straight from optical-frame points, as DepthRenderer builds them: pixel
// (u, v)'s centre lands on window (u + 0.5, h - v - 0.5).
Eigen::Matrix4d projection(const core::CameraConfig& camera) {
  const core::CameraIntrinsics& k = camera.intrinsics;
  const double W = k.width_px;
  const double H = k.height_px;
  const double n = camera.near_m;
  const double f = camera.far_m;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * k.fx_px / W;
  P(0, 2) = 2.0 * (k.cx_px + 0.5) / W - 1.0;
  P(1, 1) = -2.0 * k.fy_px / H;
  P(1, 2) = 1.0 - 2.0 * (k.cy_px + 0.5) / H;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

void setDepthTest(bool on_top) {
  if (on_top)
    glDisable(GL_DEPTH_TEST);
  else
    glEnable(GL_DEPTH_TEST);
}

void drawTriangles(const ShadedTriangles& t) {
  if (t.vertices_W.empty()) return;
  if (t.vertices_W.size() != 3 * t.rgb.size())
    throw std::invalid_argument("ColorRenderer: ShadedTriangles needs one colour per 3 vertices");
  // Flat colour: one colour per triangle, so the vertex colours are expanded here.
  std::vector<Eigen::Vector3f> colors;
  colors.reserve(t.vertices_W.size());
  for (const Eigen::Vector3f& c : t.rgb) colors.insert(colors.end(), 3, c);
  glVertexPointer(3, GL_FLOAT, 0, t.vertices_W.data());
  glColorPointer(3, GL_FLOAT, 0, colors.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(t.vertices_W.size()));
}

template <class Batch>
void drawBatch(const Batch& b, GLenum mode, std::size_t vertices_per_primitive) {
  if (b.vertices_W.empty()) return;
  if (b.vertices_W.size() != b.rgb.size() || b.vertices_W.size() % vertices_per_primitive != 0)
    throw std::invalid_argument("ColorRenderer: a line or point batch needs one colour per vertex");
  setDepthTest(b.on_top);
  glVertexPointer(3, GL_FLOAT, 0, b.vertices_W.data());
  glColorPointer(3, GL_FLOAT, 0, b.rgb.data());
  glDrawArrays(mode, 0, static_cast<GLsizei>(b.vertices_W.size()));
}

}  // namespace

void shadeMesh(const core::TriangleMesh& mesh_W, const Eigen::Vector3f& rgb, ShadedTriangles& out,
               const FlatLight& light) {
  const Eigen::Vector3d l = light.direction_W.normalized();
  const auto n_vertices = static_cast<int>(mesh_W.vertices.size());
  out.vertices_W.reserve(out.vertices_W.size() + 3 * mesh_W.triangles.size());
  out.rgb.reserve(out.rgb.size() + mesh_W.triangles.size());
  for (const Eigen::Vector3i& t : mesh_W.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n_vertices).any())
      throw std::invalid_argument("shadeMesh: triangle index out of range");
    const Eigen::Vector3f& a = mesh_W.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3f& b = mesh_W.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3f& c = mesh_W.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a).cast<double>();
    const double norm = n.norm();
    const double lit = light.ambient + light.diffuse * (norm > 0.0 ? std::abs(n.dot(l)) / norm : 0.0);
    out.vertices_W.insert(out.vertices_W.end(), {a, b, c});
    out.rgb.push_back((rgb * static_cast<float>(lit)).cwiseMin(1.0f));
  }
}

void LineBatch::add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3f& color) {
  vertices_W.push_back(a.cast<float>());
  vertices_W.push_back(b.cast<float>());
  rgb.insert(rgb.end(), 2, color);
}

void PointBatch::add(const Eigen::Vector3d& p, const Eigen::Vector3f& color) {
  vertices_W.push_back(p.cast<float>());
  rgb.push_back(color);
}

core::CameraIntrinsics intrinsicsForFov(int width_px, int height_px, double fov_rad) {
  core::CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = k.fy_px = 0.5 * width_px / std::tan(0.5 * fov_rad);
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  return k;
}

struct ColorRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> rgba;  // OSMesa's colour buffer, GL row order (bottom row first)
  int width = 0;
  int height = 0;
  int max_width = 0;
  int max_height = 0;

  // Binds the context to a buffer of this size (OSMesa resizes its depth buffer to match).
  void bind(int w, int h) {
    const bool resized = w != width || h != height;
    if (resized) {
      rgba.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4u, 0u);
      width = w;
      height = h;
    }
    if (!resized && OSMesaGetCurrentContext() == context) return;
    if (OSMesaMakeCurrent(context, rgba.data(), GL_UNSIGNED_BYTE, w, h) != GL_TRUE)
      throw std::runtime_error("ColorRenderer: OSMesaMakeCurrent failed");
    glViewport(0, 0, w, h);
  }
};

ColorRenderer::ColorRenderer() : impl_(std::make_unique<Impl>()), owner_(std::this_thread::get_id()) {
  Impl& im = *impl_;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                         OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  im.context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (im.context == nullptr) throw std::runtime_error("ColorRenderer: OSMesaCreateContext failed");
  try {
    im.bind(16, 16);
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &im.max_width);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &im.max_height);
    // Fixed state: colours as given (shaded on the CPU), no culling, no blending or dithering
    // (the same bytes every time).
    glDisable(GL_CULL_FACE);
    glDisable(GL_LIGHTING);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glDisable(GL_LINE_SMOOTH);
    glDisable(GL_POINT_SMOOTH);
    glShadeModel(GL_FLAT);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glClearDepth(1.0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_COLOR_ARRAY);
    checkGl("initial GL state");
  } catch (...) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(im.context);
    throw;
  }
}

ColorRenderer::~ColorRenderer() {
  if (!impl_ || impl_->context == nullptr) return;
  if (OSMesaGetCurrentContext() == impl_->context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(impl_->context);
}

RgbImage ColorRenderer::render(const core::CameraConfig& camera, const Eigen::Isometry3d& T_W_C,
                               const DrawList& draw) {
  if (std::this_thread::get_id() != owner_)
    throw std::logic_error("ColorRenderer: render() called off the thread that made it");
  if (const std::string err = camera.validate(); !err.empty())
    throw std::invalid_argument("ColorRenderer: bad camera config: " + err);
  Impl& im = *impl_;
  const int w = camera.intrinsics.width_px;
  const int h = camera.intrinsics.height_px;
  if ((im.max_width > 0 && w > im.max_width) || (im.max_height > 0 && h > im.max_height))
    throw std::invalid_argument("ColorRenderer: image larger than OSMesa's maximum");
  im.bind(w, h);

  glClearColor(draw.background.x(), draw.background.y(), draw.background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Eigen::Matrix4d PV = projection(camera) * T_W_C.inverse(Eigen::Isometry).matrix();
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(PV.data());  // Eigen is column-major like GL
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();

  glEnable(GL_DEPTH_TEST);
  for (const auto& t : draw.triangles)
    if (t) drawTriangles(*t);
  for (const LineBatch& b : draw.lines) {
    glLineWidth(b.width_px);
    drawBatch(b, GL_LINES, 2);
  }
  for (const PointBatch& b : draw.points) {
    glPointSize(b.size_px);
    drawBatch(b, GL_POINTS, 1);
  }
  glFinish();
  checkGl("render");

  // RGBA, bottom row first -> RGB, top row first.
  RgbImage out{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3u)};
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* src = im.rgba.data() + static_cast<std::size_t>(h - 1 - v) * static_cast<std::size_t>(w) * 4u;
    std::uint8_t* dst = out.rgb.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(w) * 3u;
    for (int u = 0; u < w; ++u) {
      dst[3 * u + 0] = src[4 * u + 0];
      dst[3 * u + 1] = src[4 * u + 1];
      dst[3 * u + 2] = src[4 * u + 2];
    }
  }
  return out;
}

}  // namespace apm::sim
