#pragma once
// NumPy .npz archives: a zip file of .npy members, deflated as np.savez_compressed writes them
// (zip method 8, no zip64, no timestamps so equal contents give equal bytes). The reader takes
// stored (method 0) and deflated members and checks each member's CRC-32; anything else, or a
// truncated or inconsistent archive, throws std::runtime_error with the reason.
#include <string>
#include <utility>
#include <vector>

namespace apm::experiments {

struct NpzMember {
  std::string name;   // e.g. "grid.npy" (np.load lists it as "grid")
  std::string bytes;  // the member's content (an encoded .npy)
};

[[nodiscard]] std::string encodeNpz(const std::vector<NpzMember>& members);
[[nodiscard]] std::vector<NpzMember> decodeNpz(const std::string& archive);

}  // namespace apm::experiments
