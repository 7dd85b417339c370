#include "apm/sim/depth_renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace apm::sim {
namespace {

std::string glErrorName(GLenum err) {
  switch (err) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
    case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error " + std::to_string(err);
  }
}

// Throws if GL recorded an error (drains every pending flag).
void checkGl(const char* what) {
  GLenum err = glGetError();
  if (err == GL_NO_ERROR) return;
  std::string msg = std::string("DepthRenderer: ") + what + " failed: " + glErrorName(err);
  for (int i = 0; i < 16 && (err = glGetError()) != GL_NO_ERROR; ++i) msg += ", " + glErrorName(err);
  throw std::runtime_error(msg);
}

}  // namespace

struct DepthRenderer::Impl {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> color;  // RGBA8 colour buffer OSMesa renders into (colour writes off)
  std::vector<float> window_depth;  // glReadPixels target, GL row order (bottom row first)
  GLuint scene_list = 0;            // display list holding the scene, 0 if none
  bool scene_empty = true;
  int depth_bits = 0;
  int width = 0;
  int height = 0;

  // The context, current on the calling thread for one call and released after it. A GL context
  // may be current in one thread at most, and a renderer is often made on one thread and used
  // on another (the server opens an episode on its HTTP thread and runs it on a worker): left
  // current on the first, the next context made there unbinds it while the second renders
  // with it, and Mesa deadlocks in OSMesaMakeCurrent (seen in the server).
  struct Bound {
    explicit Bound(Impl& im) {
      if (OSMesaMakeCurrent(im.context, im.color.data(), GL_UNSIGNED_BYTE, im.width,
                            im.height) != GL_TRUE)
        throw std::runtime_error("DepthRenderer: OSMesaMakeCurrent failed");
    }
    ~Bound() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
    Bound(const Bound&) = delete;
    Bound& operator=(const Bound&) = delete;
  };
};

DepthRenderer::DepthRenderer(const core::CameraConfig& camera) : camera_(camera) {
  if (const std::string err = camera.validate(); !err.empty()) {
    throw std::invalid_argument("DepthRenderer: bad camera config: " + err);
  }
  impl_ = std::make_unique<Impl>();
  Impl& im = *impl_;
  im.width = camera.intrinsics.width_px;
  im.height = camera.intrinsics.height_px;
  // Prefer a 32-bit depth buffer, fall back to 24 bits.
  for (const int bits : {32, 24}) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, bits,
                           OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
    im.context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (im.context != nullptr) break;
  }
  if (im.context == nullptr) throw std::runtime_error("DepthRenderer: OSMesaCreateContext failed");

  try {
    GLint max_size[2] = {0, 0};
    im.color.assign(static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height) * 4u,
                    0u);
    im.window_depth.resize(static_cast<std::size_t>(im.width) *
                           static_cast<std::size_t>(im.height));
    const Impl::Bound bound(im);
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_size[0]);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_size[1]);
    if ((max_size[0] > 0 && im.width > max_size[0]) ||
        (max_size[1] > 0 && im.height > max_size[1])) {
      throw std::runtime_error("DepthRenderer: image larger than OSMesa's maximum");
    }
    glGetIntegerv(GL_DEPTH_BITS, &im.depth_bits);
    checkGl("query depth bits");
    if (im.depth_bits < 24) {
      throw std::runtime_error("DepthRenderer: OSMesa gave only " + std::to_string(im.depth_bits) +
                               " depth bits (need >= 24)");
    }

    // Fixed state: depth only, no culling (scenes may be seen from inside), no colour writes.
    glViewport(0, 0, im.width, im.height);
    glDisable(GL_CULL_FACE);
    glDisable(GL_LIGHTING);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDepthRange(0.0, 1.0);
    glClearDepth(1.0);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    checkGl("initial GL state");
  } catch (...) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(im.context);
    throw;
  }
}

DepthRenderer::~DepthRenderer() {
  if (!impl_ || impl_->context == nullptr) return;
  // Destroying the context frees its display lists.
  if (OSMesaGetCurrentContext() == impl_->context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(impl_->context);
}

void DepthRenderer::setScene(const core::TriangleMesh& mesh_W) {
  Impl& im = *impl_;
  const auto n_vertices = static_cast<std::int64_t>(mesh_W.vertices.size());
  std::vector<GLuint> indices;
  indices.reserve(mesh_W.triangles.size() * 3);
  for (const auto& t : mesh_W.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n_vertices) {
        throw std::invalid_argument("DepthRenderer::setScene: triangle index out of range");
      }
      indices.push_back(static_cast<GLuint>(t[k]));
    }
  }
  const Impl::Bound bound(im);
  if (im.scene_list != 0) {
    glDeleteLists(im.scene_list, 1);
    im.scene_list = 0;
  }
  im.scene_empty = indices.empty();
  if (im.scene_empty) {
    checkGl("clear scene");
    return;
  }
  im.scene_list = glGenLists(1);
  if (im.scene_list == 0) {
    checkGl("glGenLists");
    throw std::runtime_error("DepthRenderer: glGenLists returned 0");
  }
  // Compile the mesh once into a display list (Mesa stores it in a vertex buffer).
  glEnableClientState(GL_VERTEX_ARRAY);
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f must be packed");
  glVertexPointer(3, GL_FLOAT, 0, mesh_W.vertices.data());
  glNewList(im.scene_list, GL_COMPILE);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT,
                 indices.data());
  glEndList();
  glDisableClientState(GL_VERTEX_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, nullptr);
  checkGl("upload scene");
}

core::DepthImage DepthRenderer::render(const Eigen::Isometry3d& T_W_C) {
  Impl& im = *impl_;
  const core::CameraIntrinsics& k = camera_.intrinsics;
  const int w = im.width;
  const int h = im.height;
  core::DepthImage out(w, h);
  const Impl::Bound bound(im);

  glClear(GL_DEPTH_BUFFER_BIT);
  if (!im.scene_empty) {
    // Clip coordinates straight from optical-frame points (w_clip = z_opt > 0 in front).
    // Window x of image column u's centre is u + 0.5; window y of image row v's centre is
    // h - v - 0.5 (GL rows count from the bottom). Depth maps near -> 0 and far -> 1.
    const double n = camera_.near_m;
    const double f = camera_.far_m;
    const double W = static_cast<double>(w);
    const double H = static_cast<double>(h);
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    P(0, 0) = 2.0 * k.fx_px / W;
    P(0, 2) = 2.0 * (k.cx_px + 0.5) / W - 1.0;
    P(1, 1) = -2.0 * k.fy_px / H;
    P(1, 2) = 1.0 - 2.0 * (k.cy_px + 0.5) / H;
    P(2, 2) = (f + n) / (f - n);
    P(2, 3) = -2.0 * f * n / (f - n);
    P(3, 2) = 1.0;
    // Combine with the world -> camera transform in double before GL rounds to float.
    const Eigen::Matrix4d PV = P * T_W_C.inverse(Eigen::Isometry).matrix();
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(PV.data());  // Eigen is column-major like GL
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glCallList(im.scene_list);
  }
  glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, im.window_depth.data());
  checkGl("render");

  // Linearise: window depth d in [0, 1] -> optical z = f n / (f - d (f - n)). The cleared
  // value 1 (far plane / background) reads 0.
  const double n = camera_.near_m;
  const double f = camera_.far_m;
  const double fn = f * n;
  const double f_minus_n = f - n;
  for (int r = 0; r < h; ++r) {
    const int v = h - 1 - r;
    const float* src = im.window_depth.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(w);
    float* dst = out.depth_m.data() + static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    for (int u = 0; u < w; ++u) {
      const double d = static_cast<double>(src[u]);
      if (!(d < 1.0)) continue;  // background (also catches NaN)
      const double z = fn / (f - d * f_minus_n);
      dst[u] = (z >= n && z <= f) ? static_cast<float>(z) : 0.0f;
    }
  }
  return out;
}

}  // namespace apm::sim
