#include "apm/core/vgn_network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Core>

#include "vgn_conv.hpp"

namespace apm::core {

const std::array<VgnLayerSpec, 9>& vgnLayers() {
  static const std::array<VgnLayerSpec, 9> layers{{
      {"encoder.conv1", 1, 16, 5, 2, &VgnWeights::encoder1},
      {"encoder.conv2", 16, 32, 3, 2, &VgnWeights::encoder2},
      {"encoder.conv3", 32, 64, 3, 2, &VgnWeights::encoder3},
      {"decoder.conv1", 64, 64, 3, 1, &VgnWeights::decoder1},
      {"decoder.conv2", 64, 32, 3, 1, &VgnWeights::decoder2},
      {"decoder.conv3", 32, 16, 5, 1, &VgnWeights::decoder3},
      {"conv_qual", 16, 1, 5, 1, &VgnWeights::quality},
      {"conv_rot", 16, 4, 5, 1, &VgnWeights::rotation},
      {"conv_width", 16, 1, 5, 1, &VgnWeights::width},
  }};
  return layers;
}

std::vector<std::size_t> VgnLayerSpec::weightShape() const {
  const auto k = static_cast<std::size_t>(kernel);
  return {static_cast<std::size_t>(out_channels), static_cast<std::size_t>(in_channels), k, k, k};
}

std::size_t VgnLayerSpec::weightCount() const {
  std::size_t n = 1;
  for (const std::size_t d : weightShape()) n *= d;
  return n;
}

std::size_t vgnParameterCount() {
  std::size_t n = 0;
  for (const auto& layer : vgnLayers()) n += layer.weightCount() + layer.out_channels;
  return n;
}

std::string VgnWeights::validate() const {
  std::string err;
  const auto check = [&err](const std::vector<float>& v, std::size_t expected, const std::string& key) {
    if (v.size() != expected) {
      err.append(key).append(": ").append(std::to_string(v.size())).append(" values, expected ");
      err.append(std::to_string(expected)).append("; ");
    } else if (!std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); })) {
      err.append(key).append(": non-finite value; ");
    }
  };
  for (const auto& layer : vgnLayers()) {
    const VgnConvWeights& w = this->*layer.member;
    check(w.weight, layer.weightCount(), std::string(layer.key) + ".weight");
    check(w.bias, static_cast<std::size_t>(layer.out_channels), std::string(layer.key) + ".bias");
  }
  return err;
}

std::string VgnNetworkConfig::validate() const {
  std::string e = num_threads < 1 || num_threads > 256 ? "num_threads must be in [1, 256]; " : "";
  if (!vgnGemmKernelSupported(kernel))
    e.append("kernel ").append(vgnGemmKernelName(kernel)).append(" is unsupported (CPU or build); ");
  return e;
}

namespace {

// The three heads (quality 1, rotation 4, width 1) as one 6-channel convolution.
VgnConvWeights concatenatedHeads(const VgnWeights& w) {
  VgnConvWeights heads;
  for (const VgnConvWeights* h : {&w.quality, &w.rotation, &w.width}) {
    heads.weight.insert(heads.weight.end(), h->weight.begin(), h->weight.end());
    heads.bias.insert(heads.bias.end(), h->bias.begin(), h->bias.end());
  }
  return heads;
}

constexpr int kHeadChannels = 6;  // quality, rotation x y z w, width

VgnOutput splitHeads(const vgn::Volume& heads) {
  VgnOutput out;
  out.quality.resize(kVgnVoxelCount);
  out.rotation.resize(4 * kVgnVoxelCount);
  out.width.resize(kVgnVoxelCount);
  for (std::size_t v = 0; v < kVgnVoxelCount; ++v) {
    const float* h = heads.data.data() + v * kHeadChannels;
    out.quality[v] = 1.0f / (1.0f + std::exp(-h[0]));
    const float norm = std::sqrt(h[1] * h[1] + h[2] * h[2] + h[3] * h[3] + h[4] * h[4]);
    const float inv = 1.0f / std::max(norm, 1e-12f);
    for (std::size_t c = 0; c < 4; ++c) out.rotation[c * kVgnVoxelCount + v] = h[1 + c] * inv;
    out.width[v] = h[5];
  }
  return out;
}

}  // namespace

VgnNetwork::VgnNetwork(const VgnWeights& weights, const Config& config) : config_(config) {
  if (const std::string e = weights.validate(); !e.empty())
    throw std::invalid_argument("VgnNetwork weights: " + e);
  if (const std::string e = config.validate(); !e.empty())
    throw std::invalid_argument("VgnNetwork::Config: " + e);
  Eigen::initParallel();  // Eigen's products run on our threads in forward()
  kernel_ = config.kernel == VgnGemmKernel::Best ? vgn::bestGemmKernel() : config.kernel;
  const auto& l = vgnLayers();
  encoder1_ = vgn::pack(weights.encoder1, l[0]);
  encoder2_ = vgn::pack(weights.encoder2, l[1]);
  encoder3_ = vgn::pack(weights.encoder3, l[2]);
  decoder1_ = vgn::pack(weights.decoder1, l[3]);
  decoder2_folded_ = vgn::foldUpsampled(weights.decoder2, l[4]);
  decoder3_folded_ = vgn::foldUpsampled(weights.decoder3, l[5]);
  const VgnLayerSpec heads_spec{"heads", 16, kHeadChannels, 5, 1, nullptr};
  heads_folded_ = vgn::foldUpsampled(concatenatedHeads(weights), heads_spec);
}

VgnOutput VgnNetwork::forward(const std::vector<float>& grid) const {
  if (grid.size() != kVgnVoxelCount)
    throw std::invalid_argument("VgnNetwork::forward: grid has " + std::to_string(grid.size()) +
                                " values, expected 40^3 = 64000");
  const auto conv = [this](const PackedConv& c, const vgn::Volume& in, bool relu) {
    return vgn::convolve(c, in, relu, config_.num_threads, kernel_);
  };
  vgn::Volume x{kVgnResolution, 1, grid};
  x = conv(encoder1_, x, true);
  x = conv(encoder2_, x, true);
  x = conv(encoder3_, x, true);
  x = conv(decoder1_, x, true);
  x = vgn::depthToSpace(conv(decoder2_folded_, x, true));
  x = vgn::depthToSpace(conv(decoder3_folded_, x, true));
  return splitHeads(vgn::depthToSpace(conv(heads_folded_, x, false)));
}

}  // namespace apm::core
