// Mapping pipeline benchmarks: our TSDF integration against Open3D's UniformTSDFVolume at the
// reference settings (0.3 m, 40^3, sdf_trunc 0.03, NoColor), and the navigation map update.
// The frames show a table top with a few boxes and a ball inside the TSDF region, seen from 2 m
// at 1.1 m height; they are rendered with apm::sim::DepthRenderer (OSMesa), or, if the renderer
// cannot start, ray cast analytically (tests/core/analytic_depth.hpp, the same geometry).
// After the timings, the custom main prints the Open3D / ours time ratio per resolution and the
// agreement of the two volumes after integrating the same frames.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/core/analytic_depth.hpp"
#include "apm/core/navigation_map.hpp"
#include "apm/core/tsdf_volume.hpp"
#include "apm/sim/depth_renderer.hpp"
#include "apm/sim/mesh_primitives.hpp"

#ifdef APM_HAVE_OPEN3D
#include <unistd.h>

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>
#endif

namespace {

using apm::core::CameraIntrinsics;
using apm::core::DepthImage;
using apm::core::TsdfVolume;

const Eigen::Vector3d kTarget(0.0, 0.0, 0.85);
constexpr double kTableTop_m = 0.75;

apm::test::AnalyticScene benchScene() {
  apm::test::AnalyticScene s;
  s.floor = true;
  s.far_m = 5.0;
  s.boxes.push_back({{-0.6, -0.4, 0.71}, {0.6, 0.4, kTableTop_m}});         // table top
  s.boxes.push_back({{-0.05, -0.03, kTableTop_m}, {0.05, 0.03, 0.93}});     // target box
  s.boxes.push_back({{0.06, 0.04, kTableTop_m}, {0.12, 0.12, 0.85}});
  s.boxes.push_back({{-0.13, -0.12, kTableTop_m}, {-0.07, 0.02, 0.80}});
  s.spheres.push_back({{0.07, -0.08, kTableTop_m + 0.035}, 0.035});
  return s;
}

Eigen::Isometry3d viewAt(double azimuth_rad, double height_m) {
  const Eigen::Vector3d eye(2.0 * std::cos(azimuth_rad), 2.0 * std::sin(azimuth_rad), height_m);
  return apm::test::lookAt(eye, kTarget);
}

CameraIntrinsics intrinsicsFor(int width) {
  return width == 640 ? apm::test::intrinsics640() : apm::test::intrinsics320();
}

struct Frame {
  CameraIntrinsics in;
  Eigen::Isometry3d T_W_C;
  DepthImage depth;
};

// The analytic scene as a triangle mesh (world frame).
apm::core::TriangleMesh benchSceneMesh() {
  const apm::test::AnalyticScene s = benchScene();
  apm::core::TriangleMesh mesh = apm::sim::makePlaneMesh(12.0);
  for (const auto& b : s.boxes) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = b.center();
    mesh.append(apm::sim::makeBoxMesh(b.size()).transformed(T));
  }
  for (const auto& sp : s.spheres) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = sp.centre;
    mesh.append(apm::sim::makeSphereMesh(sp.radius, 48).transformed(T));
  }
  return mesh;
}

apm::core::CameraConfig cameraFor(int width) {
  apm::core::CameraConfig c;
  c.intrinsics = intrinsicsFor(width);
  c.far_m = 5.0;
  return c;
}

// The renderer for the current resolution ("one renderer per thread": switching resolution
// replaces it); nullptr if OSMesa is unavailable. Released explicitly before main returns.
std::unique_ptr<apm::sim::DepthRenderer> g_renderer;
int g_renderer_width = 0;
bool g_renderer_failed = false;

apm::sim::DepthRenderer* renderer(int width) {
  if (g_renderer_failed) return nullptr;
  if (g_renderer && g_renderer_width == width) return g_renderer.get();
  g_renderer.reset();
  try {
    g_renderer = std::make_unique<apm::sim::DepthRenderer>(cameraFor(width));
    g_renderer->setScene(benchSceneMesh());
    g_renderer_width = width;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "DepthRenderer unavailable (%s); using analytic frames\n", e.what());
    g_renderer_failed = true;
    g_renderer.reset();
  }
  return g_renderer.get();
}

Frame makeFrame(int width, double azimuth_rad = std::numbers::pi, double height_m = 1.1) {
  Frame f{intrinsicsFor(width), viewAt(azimuth_rad, height_m), {}};
  if (auto* r = renderer(width))
    f.depth = r->render(f.T_W_C);
  else
    f.depth = benchScene().render(f.in, f.T_W_C);
  return f;
}

Eigen::Vector3d tsdfOrigin() {
  return TsdfVolume::originForTarget(kTarget, kTableTop_m);
}

#ifdef APM_HAVE_OPEN3D
struct Open3dFrame {
  open3d::geometry::RGBDImage rgbd;
  open3d::camera::PinholeCameraIntrinsic intrinsic;
  Eigen::Matrix4d extrinsic;  // T_C_W
};

Open3dFrame toOpen3d(const Frame& f) {
  Open3dFrame o;
  o.rgbd.depth_.Prepare(f.in.width_px, f.in.height_px, 1, 4);
  for (int v = 0; v < f.in.height_px; ++v)
    for (int u = 0; u < f.in.width_px; ++u) *o.rgbd.depth_.PointerAt<float>(u, v) = f.depth.at(u, v);
  o.intrinsic.SetIntrinsics(f.in.width_px, f.in.height_px, f.in.fx_px, f.in.fy_px, f.in.cx_px, f.in.cy_px);
  o.extrinsic = f.T_W_C.inverse().matrix();
  return o;
}

open3d::pipelines::integration::UniformTSDFVolume makeOpen3dVolume() {
  return open3d::pipelines::integration::UniformTSDFVolume(
      0.3, 40, 0.03, open3d::pipelines::integration::TSDFVolumeColorType::NoColor, tsdfOrigin());
}
#endif

void BM_TsdfIntegrate(benchmark::State& state, int width, int threads) {
  const Frame f = makeFrame(width);
  TsdfVolume::Config cfg;
  cfg.num_threads = threads;
  TsdfVolume vol(cfg, tsdfOrigin());
  for (auto _ : state) {
    vol.integrate(f.depth, f.in, f.T_W_C);
    benchmark::DoNotOptimize(vol.tsdfData().data());
  }
  state.counters["observed"] = static_cast<double>(vol.observedCount());
}

#ifdef APM_HAVE_OPEN3D
void BM_Open3dIntegrate(benchmark::State& state, int width) {
  const Frame f = makeFrame(width);
  const Open3dFrame o = toOpen3d(f);
  auto vol = makeOpen3dVolume();
  for (auto _ : state) {
    vol.Integrate(o.rgbd, o.intrinsic, o.extrinsic);
    benchmark::DoNotOptimize(vol.voxels_.data());
  }
}
#endif

void BM_NavMapUpdate(benchmark::State& state, int width) {
  const Frame f = makeFrame(width);
  apm::core::NavigationMap map;
  for (auto _ : state) {
    map.integrate(f.depth, f.in, f.T_W_C);
    benchmark::DoNotOptimize(map.logOdds(50, 50, 5));
  }
}

void BM_RenderDepth(benchmark::State& state, int width) {
  auto* r = renderer(width);
  if (!r) {
    state.SkipWithError("DepthRenderer unavailable");
    return;
  }
  const Eigen::Isometry3d T = viewAt(std::numbers::pi, 1.1);
  for (auto _ : state) {
    auto d = r->render(T);
    benchmark::DoNotOptimize(d.depth_m.data());
  }
}

void BM_NavMapGrid(benchmark::State& state) {
  const Frame f = makeFrame(320);
  apm::core::NavigationMap map;
  map.integrate(f.depth, f.in, f.T_W_C);
  for (auto _ : state) {
    auto g = map.grid();
    benchmark::DoNotOptimize(g.cells().data());
  }
}

// Records the mean real time per iteration of every run, by name.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ms, cpu_ms;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        ms[r.benchmark_name()] = r.real_accumulated_time * 1e3 / static_cast<double>(r.iterations);
        cpu_ms[r.benchmark_name()] = r.cpu_accumulated_time * 1e3 / static_cast<double>(r.iterations);
      }
    ConsoleReporter::ReportRuns(runs);
  }
};

#ifdef APM_HAVE_OPEN3D
void compareVolumes(int width) {
  auto o3d = makeOpen3dVolume();
  TsdfVolume ours({}, tsdfOrigin());
  const double azimuths[] = {std::numbers::pi, 0.6 * std::numbers::pi, -0.7 * std::numbers::pi,
                             0.2 * std::numbers::pi};
  const double heights[] = {1.1, 1.35, 1.15, 1.1};
  for (int n = 0; n < 4; ++n) {
    const Frame f = makeFrame(width, azimuths[n], heights[n]);
    const Open3dFrame o = toOpen3d(f);
    o3d.Integrate(o.rgbd, o.intrinsic, o.extrinsic);
    ours.integrate(f.depth, f.in, f.T_W_C);
  }
  double sum = 0.0, worst = 0.0;
  std::size_t both = 0, only_ours = 0, only_o3d = 0, weight_diff = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) {
        const auto& vx = o3d.voxels_[static_cast<std::size_t>(o3d.IndexOf(i, j, k))];
        const bool a = ours.observed(i, j, k), b = vx.weight_ > 0.0f;
        if (a && b) {
          ++both;
          const double d = std::abs(double(ours.tsdf(i, j, k)) - double(vx.tsdf_));
          sum += d;
          worst = std::max(worst, d);
          if (ours.weight(i, j, k) != vx.weight_) ++weight_diff;
        } else if (a) {
          ++only_ours;
        } else if (b) {
          ++only_o3d;
        }
      }
  std::printf("  %dx%d, 4 frames: voxels observed by both %zu, mean |tsdf diff| %.3g, max %.3g, "
              "weight differs %zu, observed only by ours %zu, only by Open3D %zu\n",
              width, width * 3 / 4, both, both ? sum / double(both) : 0.0, worst, weight_diff,
              only_ours, only_o3d);
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef APM_HAVE_OPEN3D
  // Open3D sizes its OpenMP teams from OMP_NUM_THREADS as read at start-up (omp_set_num_threads
  // and a later setenv have no effect). For a single-threaded comparison, restart with
  // OMP_NUM_THREADS=1 unless the caller chose a value.
  if (std::getenv("OMP_NUM_THREADS") == nullptr) {
    setenv("OMP_NUM_THREADS", "1", 1);
    execv("/proc/self/exe", argv);
    std::perror("execv");  // fall through: Open3D then uses its default team
  }
#endif
  for (const int w : {320, 640}) {
    const std::string res = w == 320 ? "320x240" : "640x480";
    benchmark::RegisterBenchmark(("BM_Tsdf_Integrate/" + res).c_str(), BM_TsdfIntegrate, w, 1)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_Tsdf_Integrate_2threads/" + res).c_str(), BM_TsdfIntegrate, w, 2)
        ->Unit(benchmark::kMicrosecond);
#ifdef APM_HAVE_OPEN3D
    benchmark::RegisterBenchmark(("BM_Tsdf_Open3D/" + res).c_str(), BM_Open3dIntegrate, w)
        ->Unit(benchmark::kMicrosecond);
#endif
  }
  benchmark::RegisterBenchmark("BM_Render_Depth/320x240", BM_RenderDepth, 320)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Render_Depth/640x480", BM_RenderDepth, 640)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_NavMap_Update/320x240", BM_NavMapUpdate, 320)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_NavMap_Grid", BM_NavMapGrid)->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  // Single-threaded figures compare main-thread CPU time too: on a loaded machine the wall
  // time of a single-threaded run includes time spent descheduled.
  std::printf("\nSummary (mean per call; wall ms / main-thread CPU ms)\n");
  for (const char* res : {"320x240", "640x480"}) {
    const auto get = [&](const std::map<std::string, double>& m, const std::string& name) {
      const auto it = m.find(name + "/" + res);
      return it == m.end() ? -1.0 : it->second;
    };
    const double ours = get(reporter.ms, "BM_Tsdf_Integrate"), ours_cpu = get(reporter.cpu_ms, "BM_Tsdf_Integrate");
    const double o3d = get(reporter.ms, "BM_Tsdf_Open3D"), o3d_cpu = get(reporter.cpu_ms, "BM_Tsdf_Open3D");
    const double ours2 = get(reporter.ms, "BM_Tsdf_Integrate_2threads");
    std::printf("  %s: ours %.3f / %.3f ms (2 threads: %.3f ms wall), Open3D (OMP_NUM_THREADS=%s) "
                "%.3f / %.3f ms", res, ours, ours_cpu, ours2, std::getenv("OMP_NUM_THREADS") ? std::getenv("OMP_NUM_THREADS") : "unset", o3d, o3d_cpu);
    if (ours > 0 && o3d > 0)
      std::printf(" -> ratio Open3D/ours %.2fx wall, %.2fx CPU", o3d / ours, o3d_cpu / ours_cpu);
    std::printf("\n");
  }
  if (renderer(320)) {
    const Frame f = makeFrame(320);
    const DepthImage exact = benchScene().render(f.in, f.T_W_C);
    double sum = 0.0;
    std::size_t n = 0, mismatch = 0;
    for (std::size_t p = 0; p < exact.depth_m.size(); ++p) {
      const bool a = exact.depth_m[p] > 0, b = f.depth.depth_m[p] > 0;
      if (a && b) {
        sum += std::abs(exact.depth_m[p] - f.depth.depth_m[p]);
        ++n;
      } else if (a != b) {
        ++mismatch;
      }
    }
    std::printf("Rendered vs analytic frame (320x240): mean |depth diff| %.3g m over %zu pixels, "
                "%zu pixels valid in only one\n", n ? sum / double(n) : 0.0, n, mismatch);
  }
#ifdef APM_HAVE_OPEN3D
  std::printf("Agreement with Open3D (same frames, same order):\n");
  compareVolumes(320);
  compareVolumes(640);
#endif
  g_renderer.reset();
  return 0;
}
