// The .npz writer, read back by NumPy itself (the consumer VGN users have), on a VGN grid made
// from a small TSDF volume.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "apm/core/vgn_grid.hpp"
#include "apm/io/npz.hpp"
#include "../support/python_reference.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Npz, NumpyLoadsEveryArrayWithShapeAndValues) {
  apm::core::TsdfVolume volume(apm::core::TsdfVolume::Config{0.03, 3, 0.01, 1});
  std::vector<float> tsdf(27, 0.99f), weight(27, 1.0f);
  tsdf[volume.index(2, 1, 0)] = -0.5f;  // -> 0.25 at grid[0, 2, 1, 0]
  tsdf[volume.index(0, 0, 1)] = 0.5f;   // -> 0.75 at grid[0, 0, 0, 1]
  volume.setData(tsdf, weight);
  const fs::path path = fs::temp_directory_path() / ("apm_test_npz_" + std::to_string(::getpid()) + ".npz");
  apm::io::writeNpz(path.string(), {{"grid", {{1, 3, 3, 3}, apm::core::vgnGrid(volume)}},
                                    {"ramp", {{2, 2}, {1.0f, 2.0f, 3.0f, 4.0f}}}});
  const std::string check =
      "import numpy as n; d = n.load('" + path.string() + "'); g = d['grid']; r = d['ramp']; "
      "assert sorted(d.files) == ['grid', 'ramp'], d.files; "
      "assert g.shape == (1, 3, 3, 3) and g.dtype == n.float32, (g.shape, g.dtype); "
      "assert g[0, 2, 1, 0] == 0.25 and g[0, 0, 0, 1] == 0.75 and (g > 0).sum() == 2, g; "
      "assert r.tolist() == [[1, 2], [3, 4]], r";
  const int status = std::system((apm::test::referencePython() + " -c \"" + check + "\"").c_str());
  fs::remove(path);
  EXPECT_EQ(status, 0) << "numpy could not read the archive back (python3-numpy installed?)";
}

TEST(Npz, RefusesEmptyKeyAndShapeDataMismatch) {
  EXPECT_THROW((void)apm::io::encodeNpz({{"", {{1}, {1.0f}}}}), std::runtime_error);
  EXPECT_THROW((void)apm::io::encodeNpz({{"a", {{2}, {1.0f}}}}), std::runtime_error);
}

}  // namespace
