#pragma once
// NumPy .npy (format version 1.0) for float32 arrays: dtype '<f4', fortran_order False
// (C order: the last index varies fastest). Readers accept versions 1.0-3.0 with that dtype
// and order; anything else, or a truncated or inconsistent file, throws std::runtime_error
// with the reason.
#include <cstddef>
#include <string>
#include <vector>

namespace apm::io {

struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<float> data;  // C order, product(shape) values
  [[nodiscard]] std::size_t elementCount() const;
};

[[nodiscard]] std::string encodeNpy(const NpyArray& array);  // throws if shape and data disagree
[[nodiscard]] NpyArray decodeNpy(const std::string& bytes);
void writeNpy(const std::string& path, const NpyArray& array);
[[nodiscard]] NpyArray readNpy(const std::string& path);

// Whole-file helpers shared by the readers (throw std::runtime_error naming the path).
[[nodiscard]] std::string readFileBytes(const std::string& path);
void writeFileBytes(const std::string& path, const std::string& bytes);

}  // namespace apm::io
