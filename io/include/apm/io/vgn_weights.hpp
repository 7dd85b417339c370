#pragma once
// VGN's network weights on disk, as scripts/vgn/convert_weights.py writes them from a PyTorch
// state dict (vgn_conv.pth): the safetensors layout,
//   u64 little-endian H | H bytes of JSON | data
// with JSON {"__metadata__": {...} (optional), "<key>": {"dtype": "F32", "shape": [...],
// "data_offsets": [begin, end]}, ...}, offsets in bytes from the start of the data, tensors as
// little-endian float32 in C order. The keys are those of VGN's ConvNet state dict
// (core::vgnLayers(): "<layer>.weight", "<layer>.bias", 18 tensors).
//
// The reader refuses, with std::runtime_error naming the key, a file with a missing or an extra
// tensor, a wrong dtype or shape, offsets that do not fit the tensor or the file (truncated), or
// non-finite values.
#include <string>

#include "apm/core/vgn_network.hpp"

namespace apm::io {

[[nodiscard]] core::VgnWeights decodeVgnWeights(const std::string& bytes);
[[nodiscard]] core::VgnWeights readVgnWeights(const std::string& path);  // errors name the path too

// The same layout (keys in vgnLayers() order); throws std::runtime_error if weights.validate() fails.
[[nodiscard]] std::string encodeVgnWeights(const core::VgnWeights& weights);
void writeVgnWeights(const std::string& path, const core::VgnWeights& weights);

}  // namespace apm::io
