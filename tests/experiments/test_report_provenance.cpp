#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "apm/experiments/report_provenance.hpp"

namespace apm::experiments {
namespace {

EpisodeResult stored(const std::string& policy, sim::SceneKind kind, std::uint64_t seed,
                     const std::string& config_json) {
  EpisodeResult r;
  r.spec.policy = policy;
  r.spec.scene_kind = kind;
  r.spec.seed = seed;
  r.config_json = config_json;
  return r;
}

std::vector<EpisodeResult> mixedSet() {
  const std::string a1 = R"({"commit":"aaa","policy":{"q":0.8},"runner":{"max_views":30}})";
  const std::string a2 = R"({"runner":{"max_views":30},"policy":{"q":0.8},"commit":"bbb"})";
  const std::string b = R"({"commit":"aaa","policy":{"q":0.7,"seed":11},"runner":{"max_views":30}})";
  const std::string b2 = R"({"commit":"aaa","policy":{"q":0.7,"seed":12},"runner":{"max_views":30}})";
  return {stored("naive", sim::SceneKind::Simple, 1, a1),
          stored("naive", sim::SceneKind::Simple, 2, a2),
          stored("actpermoma", sim::SceneKind::Complex, 1, b),
          stored("actpermoma", sim::SceneKind::Complex, 2, b2),
          stored("naive", sim::SceneKind::Complex, 1, a1),
          stored("naive", sim::SceneKind::Simple, 3, "not json")};
}

TEST(ReportProvenance, CommitsCountedAndConfigsGroupedWithoutTheCommit) {
  const Provenance p = provenanceOf(mixedSet());
  using Commit = std::pair<std::string, std::size_t>;
  EXPECT_EQ(p.commits, (std::vector<Commit>{{"aaa", 4}, {"bbb", 1}, {"unknown", 1}}));
  EXPECT_EQ(p.unparsable, 1U);
  // a1 and a2 differ only in the commit and key order: one configuration, three episodes.
  ASSERT_EQ(p.configs.size(), 3U);
  const auto shared = std::find_if(p.configs.begin(), p.configs.end(),
                                   [](const ConfigGroup& g) { return g.episodes == 3; });
  ASSERT_NE(shared, p.configs.end());
  EXPECT_EQ(shared->cells, (std::vector<std::string>{"complex / naive", "simple / naive"}));
  EXPECT_EQ(nlohmann::json::parse(shared->config_json),
            nlohmann::json::parse(R"({"policy":{"q":0.8},"runner":{"max_views":30}})"));
  // b and b2 differ only in a seed, which derives from the episode's: one configuration.
  const auto seeded = std::find_if(p.configs.begin(), p.configs.end(), [](const ConfigGroup& g) {
    return g.cells == std::vector<std::string>{"complex / actpermoma"};
  });
  ASSERT_NE(seeded, p.configs.end());
  EXPECT_EQ(seeded->episodes, 2U);
  EXPECT_EQ(nlohmann::json::parse(seeded->config_json)["policy"]["seed"], "per episode");
}

TEST(ReportProvenance, IndependentOfInputOrder) {
  auto v = mixedSet();
  const std::string md = provenanceMarkdown(provenanceOf(v));
  const std::string json = provenanceConfigsJson(provenanceOf(v));
  std::reverse(v.begin(), v.end());
  EXPECT_EQ(provenanceMarkdown(provenanceOf(v)), md);
  EXPECT_EQ(provenanceConfigsJson(provenanceOf(v)), json);
}

TEST(ReportProvenance, MarkdownAndJsonNumberConfigsAlike) {
  const Provenance p = provenanceOf(mixedSet());
  const std::string md = provenanceMarkdown(p);
  EXPECT_NE(md.find("| `aaa` | 4 |"), std::string::npos);
  EXPECT_NE(md.find("3 distinct configurations"), std::string::npos);
  EXPECT_NE(md.find("1 episodes stored a config that is not JSON"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(provenanceConfigsJson(p));
  ASSERT_EQ(j.size(), 3U);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string row = "| " + std::to_string(i + 1) + " | " +
                            std::to_string(j[i]["episodes"].get<std::size_t>()) + " | " +
                            j[i]["cells"][0].get<std::string>();
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
  // The unparsable config is kept verbatim, as a string.
  EXPECT_TRUE(std::any_of(j.begin(), j.end(), [](const nlohmann::json& g) {
    return g["config"] == "not json";
  }));
}

}  // namespace
}  // namespace apm::experiments
