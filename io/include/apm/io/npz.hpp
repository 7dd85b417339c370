#pragma once
// NumPy .npz writer: an uncompressed ("stored") zip archive with one <key>.npy member per array
// (the format numpy.savez writes; numpy.load reads it back as a dict-like of arrays).
#include <map>
#include <string>

#include "apm/io/npy.hpp"

namespace apm::io {

// Throws std::runtime_error for an empty key, a shape that disagrees with its data, or a write
// failure (naming the path).
[[nodiscard]] std::string encodeNpz(const std::map<std::string, NpyArray>& arrays);
void writeNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays);

}  // namespace apm::io
