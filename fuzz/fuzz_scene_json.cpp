// Scene JSON: the scene file reader (sceneFromJsonText, as loadSceneJson reads a file) on
// arbitrary text. Invariants: it returns a scene or throws std::invalid_argument (its documented
// error) whose message goes into a JSON error answer that parses; a scene it read writes back
// and reads again to the same scene (the format's round-trip promise).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "apm/sim/scene_json.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  apm::sim::Scene scene;
  try {
    scene = apm::sim::sceneFromJsonText(text);
  } catch (const std::invalid_argument& e) {
    apm::fuzz::requireErrorJson(e.what(), "the error's text goes into JSON");
    return 0;
  }
  const std::string written = apm::sim::sceneToJsonText(scene);
  apm::sim::Scene again;
  try {
    again = apm::sim::sceneFromJsonText(written);
  } catch (const std::invalid_argument& e) {
    apm::fuzz::fail("a scene read writes back readable", std::string(e.what()) + "\n" + written);
  }
  apm::fuzz::check(again == scene, "a scene read writes back to the same scene", written);
  return 0;
}
