// GET /api/defaults: the backend's parameter table with the server's own defaults (policy,
// criterion, preset) and the scene source's kinds; and its OpenAPI fragment.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../../server/src/defaults_routes.hpp"
#include "fake_backends.hpp"

namespace apm::server {
namespace {

Request get(const std::string& path) {
  Request r;
  r.method = "GET";
  r.path = path;
  return r;
}

TEST(DefaultsRoutes, ServeTheBackendsTableWithTheRequestDefaultsAndSceneKinds) {
  const ApiContext context = test::testContext();
  Router router;
  addDefaultsRoutes(router, context);
  const Response r = router.dispatch(get("/api/defaults"), "");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.content_type, "application/json");
  const auto d = nlohmann::json::parse(r.body);
  const auto backend = context.episodes->backend().defaults();
  EXPECT_EQ(d["policies"], backend["policies"]);
  EXPECT_EQ(d["criteria"], backend["criteria"]);
  EXPECT_EQ(d["judge"], backend["judge"]);
  EXPECT_EQ(d["default_policy"], EpisodeRequest{}.policy);
  EXPECT_EQ(d["default_criterion"], EpisodeRequest{}.criterion);
  EXPECT_EQ(d["default_preset"], "robot");
  EXPECT_EQ(d["scene_kinds"], nlohmann::json({"simple", "complex"}));
  EXPECT_EQ(router.dispatch(get("/api/defaults/x"), "").status, 404);
}

TEST(DefaultsRoutes, AreDocumentedWithTheirResponseSchema) {
  nlohmann::json paths;
  documentDefaultsRoutes(paths);
  ASSERT_TRUE(paths.contains("/api/defaults")) << paths.dump();
  ASSERT_EQ(paths["/api/defaults"].size(), 1u);
  const auto& schema =
      paths["/api/defaults"]["get"]["responses"]["200"]["content"]["application/json"]["schema"];
  for (const char* field : {"policies", "criteria", "judge", "default_policy", "scene_kinds",
                            "presets", "default_preset", "default_sweep_presets", "grasp_rules",
                            "baseline_arms"})
    EXPECT_TRUE(schema["properties"].contains(field)) << field;
  EXPECT_EQ(schema["properties"]["presets"]["items"]["required"],
            nlohmann::json({"name", "description", "setups"}));
  const auto& parameter =
      schema["properties"]["judge"]["properties"]["params"]["items"]["required"];
  EXPECT_EQ(parameter, nlohmann::json({"path", "type", "default", "unit", "description"}));
}

TEST(DefaultsRoutes, NeedTheSceneRegistryAndTheEpisodeManager) {
  Router router;
  EXPECT_THROW(addDefaultsRoutes(router, ApiContext{}), std::invalid_argument);
}

}  // namespace
}  // namespace apm::server
