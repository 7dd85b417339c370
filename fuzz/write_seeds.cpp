// Writes the seed corpus files the code itself makes (the checked-in corpus under fuzz/corpus
// came from here; the HTTP, WebSocket and URDF seeds are written by hand or copied):
//   fuzz_json_readers/<reader>.json    the reader's index byte, then its example document
//   fuzz_scene_json/<kind>_<seed>.json generated scenes, as saveSceneJson writes them
//   fuzz_reachability_map/tiny.bin     a consistent map on a 4x4x4 grid with a few cells
// Usage: apm_fuzz_write_seeds CORPUS_DIR
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "apm/robot/reachability_io.hpp"
#include "apm/sim/scene_generator.hpp"
#include "apm/sim/scene_json.hpp"
#include "json_readers.hpp"

namespace {

namespace fs = std::filesystem;
using apm::robot::Arm;
using apm::robot::ArmReachabilityMap;

void writeFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
  std::cout << path.string() << " (" << bytes.size() << " bytes)\n";
}

void writeJsonReaderSeeds(const fs::path& corpus) {
  const auto& readers = apm::fuzz::jsonReaders();
  for (std::size_t i = 0; i < readers.size(); ++i)
    writeFile(corpus / "fuzz_json_readers" / (std::string(readers[i].name) + ".json"),
              std::string(1, static_cast<char>(i)) + readers[i].example().dump(1));
}

void writeSceneSeeds(const fs::path& corpus) {
  using apm::sim::SceneKind;
  for (const SceneKind kind : {SceneKind::Simple, SceneKind::Complex, SceneKind::ComplexHard,
                               SceneKind::ComplexOccluded}) {
    apm::sim::SceneGenConfig config;
    config.kind = kind;
    config.seed = 3;
    const std::string name = std::string(apm::sim::sceneKindName(kind)) + "_3.json";
    writeFile(corpus / "fuzz_scene_json" / name,
              apm::sim::sceneToJsonText(apm::sim::generateScene(config)));
  }
}

// One arm on a 4x4x4 grid with 2x2x2 orientations: two voxels hold cells.
ArmReachabilityMap tinyArm(Arm arm) {
  auto spec = apm::robot::ReachabilityGridSpec::forArm(arm);
  spec.position_bins = {4, 4, 4};
  spec.angle_bins = {2, 2, 2};
  std::vector<std::int32_t> voxels(spec.voxelCount(), -1);
  voxels[5] = 0;
  voxels[42] = 1;
  std::vector<ArmReachabilityMap::Block> blocks(2);
  blocks[0].bits[0] = 0b101;  // orientations 0 and 2: cells 0 and 1
  blocks[1].first_cell = 2;
  blocks[1].bits[0] = 0b10000000;  // orientation 7: cell 2
  for (auto& block : blocks) {
    const auto count = static_cast<std::uint16_t>(std::popcount(block.bits[0]));
    for (std::size_t w = 1; w < block.prefix.size(); ++w) block.prefix[w] = count;
  }
  std::vector<apm::robot::ReachabilityCell> cells{apm::robot::ReachabilityCell::make(4095, 3),
                                                  apm::robot::ReachabilityCell::make(100, 1),
                                                  apm::robot::ReachabilityCell::make(2000, 2)};
  return {spec, 0.12, std::move(voxels), std::move(blocks), std::move(cells)};
}

bool writeReachabilitySeed(const fs::path& corpus) {
  const ArmReachabilityMap left = tinyArm(Arm::Left), right = tinyArm(Arm::Right);
  if (const std::string err = left.validate() + right.validate(); !err.empty()) {
    std::cerr << "tiny map inconsistent: " << err << "\n";
    return false;
  }
  const fs::path path = corpus / "fuzz_reachability_map" / "tiny.bin";
  fs::create_directories(path.parent_path());
  const apm::robot::ReachabilityMap map(left, right, {{100, 120}, 3, 1.5, 7});
  if (const std::string err = apm::robot::saveReachabilityMap(map, path.string()); !err.empty()) {
    std::cerr << err << "\n";
    return false;
  }
  std::cout << path.string() << " (" << fs::file_size(path) << " bytes)\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " CORPUS_DIR\n";
    return 2;
  }
  const fs::path corpus(argv[1]);
  writeJsonReaderSeeds(corpus);
  writeSceneSeeds(corpus);
  return writeReachabilitySeed(corpus) ? 0 : 1;
}
