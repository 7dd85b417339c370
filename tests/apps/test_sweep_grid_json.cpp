// A sweep spec the grid refuses names the spec's field the message is about.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace apm::app
