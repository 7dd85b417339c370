#pragma once
// A labelling run: scenes [0, scenes) of VGN's protocol (vgn_scene_data.hpp) into out_dir,
// parallel over scenes, resumable.
//   out_dir/scenes/scene_000123.{npz,json}  one finished scene each (vgn_shard.hpp)
//   out_dir/manifest.json                   the run: format, commit, seed, kind, the whole
//                                           configuration and the counts so far, rewritten
//                                           (atomically) after every scene
// Scenes whose .npz exists are skipped, so a killed run loses only the scenes in flight and a
// restart (or a longer run with more scenes) carries on. A directory whose manifest has another
// seed, kind or configuration is refused. Scene k's files depend on (seed, k) alone.
#include <cstdint>
#include <ostream>
#include <string>

#include "apm/experiments/vgn_data_config.hpp"

namespace apm::experiments {

enum class VgnKindChoice { Pile, Packed, Both };  // Both: even scenes pile, odd scenes packed
// "pile", "packed", "both"; the reverse throws std::invalid_argument naming the value.
[[nodiscard]] const char* vgnKindChoiceName(VgnKindChoice choice);
[[nodiscard]] VgnKindChoice vgnKindChoiceFromName(const std::string& name);
[[nodiscard]] VgnSceneKind vgnKindOfScene(VgnKindChoice choice, std::uint64_t scene_index);

struct VgnRunConfig {
  std::string out_dir;
  std::uint64_t scenes = 0;  // scene indices [0, scenes)
  std::uint64_t seed = 0;
  int threads = 1;           // worker threads, each with its own renderer
  VgnKindChoice kind = VgnKindChoice::Both;
  VgnDataConfig data;

  [[nodiscard]] std::string validate() const;  // empty when usable, else the fields at fault
};

struct VgnRunTotals {
  std::uint64_t scenes_finished = 0;  // on disk now, in [0, scenes)
  std::uint64_t scenes_skipped = 0;   // already finished when the run started
  std::uint64_t scenes_labelled = 0;  // by this run
  std::uint64_t grasps = 0;           // in all finished scenes
  std::uint64_t positives = 0;
  std::uint64_t grasps_labelled = 0;  // by this run
  double seconds = 0.0;               // wall time of this run
};

// One line per finished scene (and a summary) on `log`. Throws std::invalid_argument for a bad
// config, std::runtime_error for a manifest that does not match or a file that cannot be
// written; a worker's error stops the others after their current scene and is rethrown.
VgnRunTotals runVgnData(const VgnRunConfig& config, std::ostream& log);

}  // namespace apm::experiments
