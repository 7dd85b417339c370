#pragma once
// NumPy .npz archives: a zip file of <key>.npy members, as numpy.savez (members stored) and
// numpy.savez_compressed (members deflated) write them; no zip64, no timestamps, so equal
// contents give equal bytes. The reader takes stored and deflated members and checks each
// member's CRC-32; anything else, or a truncated or inconsistent archive, throws
// std::runtime_error with the reason.
#include <map>
#include <string>
#include <vector>

#include "apm/io/npy.hpp"

namespace apm::io {

enum class NpzMethod { Stored, Deflated };

struct NpzMember {
  std::string name;   // e.g. "grid.npy" (np.load lists it as "grid")
  std::string bytes;  // the member's content (an encoded .npy)
};

// Members in the given order. Throws for a member too large for a zip32 archive.
[[nodiscard]] std::string encodeNpzMembers(const std::vector<NpzMember>& members, NpzMethod method);
[[nodiscard]] std::vector<NpzMember> decodeNpz(const std::string& archive);

// One <key>.npy member per array, in key order. Throws for an empty key or a shape that
// disagrees with its data.
[[nodiscard]] std::string encodeNpz(const std::map<std::string, NpyArray>& arrays,
                                    NpzMethod method = NpzMethod::Stored);
// Throws std::runtime_error naming the path when it cannot be written.
void writeNpz(const std::string& path, const std::map<std::string, NpyArray>& arrays,
              NpzMethod method = NpzMethod::Stored);
// The arrays by key (the member name without ".npy"); throws for a member that is not an .npy.
[[nodiscard]] std::map<std::string, NpyArray> decodeNpzArrays(const std::string& archive);

}  // namespace apm::io
