#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "apm/sim/depth_noise.hpp"

namespace apm::sim {
namespace {

core::DepthImage constantImage(int w, int h, float z) {
  core::DepthImage img(w, h);
  for (float& d : img.depth_m) d = z;
  return img;
}

bool bitIdentical(const core::DepthImage& a, const core::DepthImage& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px &&
         a.depth_m.size() == b.depth_m.size() &&
         std::memcmp(a.depth_m.data(), b.depth_m.data(), a.depth_m.size() * sizeof(float)) == 0;
}

// A varied image: ramps plus some no-return pixels.
core::DepthImage rampImage() {
  core::DepthImage img(320, 240);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u)
      img.at(u, v) = (u % 17 == 0) ? 0.0f : 0.3f + 0.01f * static_cast<float>(v) + 0.001f * static_cast<float>(u);
  return img;
}

TEST(DepthNoise, DisabledLeavesImageAndRngUntouched) {
  const core::DepthImage original = rampImage();
  core::DepthImage img = original;
  DepthNoiseConfig cfg;  // off by default
  ASSERT_FALSE(cfg.enabled);
  cfg.dropout_probability = 0.5;  // ignored while disabled
  core::Rng rng(7);
  applyDepthNoise(img, cfg, rng);
  EXPECT_TRUE(bitIdentical(img, original));
  core::Rng fresh(7);
  EXPECT_EQ(rng.nextU64(), fresh.nextU64());
}

TEST(DepthNoise, SameSeedSameImageDifferentSeedDifferent) {
  DepthNoiseConfig cfg;
  cfg.enabled = true;
  cfg.dropout_probability = 0.05;
  core::DepthImage a = rampImage();
  core::DepthImage b = rampImage();
  core::DepthImage c = rampImage();
  core::Rng ra(123);
  core::Rng rb(123);
  core::Rng rc(124);
  applyDepthNoise(a, cfg, ra);
  applyDepthNoise(b, cfg, rb);
  applyDepthNoise(c, cfg, rc);
  EXPECT_TRUE(bitIdentical(a, b));
  EXPECT_FALSE(bitIdentical(a, c));
  EXPECT_FALSE(bitIdentical(a, rampImage()));
  // No-return pixels stay no-return.
  for (int v = 0; v < 240; ++v) EXPECT_EQ(a.at(0, v), 0.0f);
}

TEST(DepthNoise, SigmaFollowsAxialModel) {
  DepthNoiseConfig cfg;
  cfg.enabled = true;
  for (const double z : {0.5, 2.0, 4.0}) {
    SCOPED_TRACE(z);
    core::DepthImage img = constantImage(400, 300, static_cast<float>(z));
    core::Rng rng(99);
    applyDepthNoise(img, cfg, rng);
    double sum = 0.0;
    double sum2 = 0.0;
    for (const float d : img.depth_m) {
      const double e = static_cast<double>(d) - z;
      sum += e;
      sum2 += e * e;
    }
    const double n = static_cast<double>(img.depth_m.size());
    const double mean = sum / n;
    const double stddev = std::sqrt(sum2 / n - mean * mean);
    const double model = cfg.axial_base_m +
                         cfg.axial_quadratic_per_m * (z - cfg.axial_offset_m) * (z - cfg.axial_offset_m);
    EXPECT_NEAR(stddev / model, 1.0, 0.2);
    EXPECT_NEAR(stddev / model, 1.0, 0.02);  // 120k samples: a few tenths of a percent
    EXPECT_LT(std::abs(mean), 4.0 * model / std::sqrt(n) + 1e-6);  // float rounding at z
  }
  // At 2 m the model gives 0.0012 + 0.0019 * 1.6^2 = 6.06 mm.
  EXPECT_NEAR(cfg.axial_base_m + cfg.axial_quadratic_per_m * 1.6 * 1.6, 0.006064, 1e-9);
}

TEST(DepthNoise, DropoutRateMatchesProbability) {
  DepthNoiseConfig cfg;
  cfg.enabled = true;
  cfg.dropout_probability = 0.3;
  core::DepthImage img = constantImage(400, 300, 1.0f);
  core::Rng rng(5);
  applyDepthNoise(img, cfg, rng);
  int zeros = 0;
  for (const float d : img.depth_m) zeros += (d == 0.0f);
  EXPECT_NEAR(static_cast<double>(zeros) / static_cast<double>(img.depth_m.size()), 0.3, 0.01);
}

TEST(DepthNoise, InvalidConfigThrows) {
  core::DepthImage img = constantImage(4, 4, 1.0f);
  core::Rng rng(1);
  DepthNoiseConfig cfg;
  cfg.enabled = true;
  cfg.dropout_probability = 1.5;
  EXPECT_THROW(applyDepthNoise(img, cfg, rng), std::invalid_argument);
  cfg = DepthNoiseConfig{};
  cfg.enabled = true;
  cfg.axial_base_m = -0.001;
  EXPECT_THROW(applyDepthNoise(img, cfg, rng), std::invalid_argument);
  cfg = DepthNoiseConfig{};
  cfg.enabled = true;
  img.depth_m.pop_back();
  EXPECT_THROW(applyDepthNoise(img, cfg, rng), std::invalid_argument);
}

}  // namespace
}  // namespace apm::sim
