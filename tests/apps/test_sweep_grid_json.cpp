// A sweep spec the grid refuses names the spec's field the message is about; presets are a
// dimension of the grid.
#include <gtest/gtest.h>

#include <vector>

#include "apm/app/sim_sweep_backend.hpp"
#include "apm/server/api_error.hpp"

namespace apm::app {
namespace {

std::string refusedField(const nlohmann::json& spec) {
  unsigned threads = 0;
  try {
    (void)sweepGridFromJson(spec, threads, 1);
  } catch (const server::ApiError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(SweepGridJson, ARefusedGridNamesTheFieldItIsAbout) {
  const nlohmann::json base{{"policies", {"actpermoma"}}, {"scene_kinds", {"simple"}}, {"episodes", 1}};
  EXPECT_EQ(refusedField(base), "(accepted)");
  nlohmann::json spec = base;
  spec["policies"] = {"no_such_policy"};
  EXPECT_EQ(refusedField(spec), "policies[0]");
  spec = base;
  spec["overrides"] = {{{"momentum", -5}}};
  EXPECT_EQ(refusedField(spec).rfind("overrides", 0), 0u) << refusedField(spec);
}

// Presets are a sweep dimension: the paper's (reference) unless the spec lists others, each one
// a cell per policy; an unknown one names its index.
TEST(SweepGridJson, PresetsAreADimensionDefaultingToTheReference) {
  const nlohmann::json base{{"policies", {"naive"}}, {"scene_kinds", {"simple"}}, {"episodes", 2}};
  unsigned threads = 0;
  EXPECT_EQ(sweepGridFromJson(base, threads, 1).presets,
            std::vector<experiments::Preset>{experiments::Preset::Reference});
  nlohmann::json spec = base;
  spec["presets"] = {"reference", "robot"};
  const experiments::SweepGrid grid = sweepGridFromJson(spec, threads, 1);
  EXPECT_EQ(grid.presets, (std::vector<experiments::Preset>{experiments::Preset::Reference,
                                                            experiments::Preset::Robot}));
  EXPECT_EQ(experiments::SweepPlan::fromGrid(grid).size(), 4u);
  spec["presets"] = {"robot", "lab"};
  EXPECT_EQ(refusedField(spec), "presets[1]");
  spec["presets"] = nlohmann::json::array();
  EXPECT_EQ(refusedField(spec), "presets");
  spec["presets"] = "robot";
  EXPECT_EQ(refusedField(spec), "presets");
}

}  // namespace
}  // namespace apm::app
