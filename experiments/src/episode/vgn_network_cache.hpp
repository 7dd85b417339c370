#pragma once
// The learnt detector's network, loaded once per weights file and shared by every episode that
// runs it (a sweep runs thousands, on several threads): a small cache keyed by the file's
// resolved path, its digest and the network's config. Every lookup reads the file again and
// hashes it, so a file replaced on disk is loaded anew and the digest a result stores is always
// the bytes that ran.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "apm/core/vgn_network.hpp"

namespace apm::experiments {

// The shipped weights, relative to the models folder (share/actpermoma/models, models/).
inline constexpr const char* kDefaultVgnWeights = "vgn/actpermoma_vgn.vgnw";

// Where a weights path given by a user points: an absolute one as given; a relative one under
// models_dir when a file is there, else under the working directory (made absolute); empty: the
// shipped file under models_dir. Throws std::runtime_error naming every place looked at when
// no file is there.
[[nodiscard]] std::filesystem::path resolveVgnWeightsPath(const std::string& given,
                                                          const std::filesystem::path& models_dir);

struct SharedVgnNetwork {
  std::shared_ptr<const core::VgnNetwork> network;
  std::string digest;  // io::sha256Hex of the file's bytes (what sha256sum prints)
};

// The network of the weights file at `path` (resolved). Thread-safe. Throws std::runtime_error
// naming the path for a file that cannot be read or is not a weights file (io::decodeVgnWeights'
// errors name the tensor), std::invalid_argument for a config the network refuses.
[[nodiscard]] SharedVgnNetwork sharedVgnNetwork(const std::filesystem::path& path,
                                                const core::VgnNetworkConfig& config);

}  // namespace apm::experiments
