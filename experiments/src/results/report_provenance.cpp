#include "apm/experiments/report_provenance.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "apm/sim/scene.hpp"

namespace apm::experiments {
namespace {

struct Split {
  std::string commit;  // "unknown" when the episode stored none
  std::string config;  // the rest, canonical (nlohmann sorts keys)
  bool parsed = false;
};

// Seeds derive from each episode's seed (a policy's random stream, say): left in, every episode
// would be its own configuration.
void markSeedsPerEpisode(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "seed")
        it.value() = "per episode";
      else
        markSeedsPerEpisode(it.value());
    }
  } else if (j.is_array()) {
    for (auto& v : j) markSeedsPerEpisode(v);
  }
}

Split splitConfig(const std::string& config_json) {
  Split s{"unknown", config_json, false};
  const nlohmann::json j = nlohmann::json::parse(config_json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return s;
  nlohmann::json rest = j;
  if (const auto it = rest.find("commit"); it != rest.end()) {
    if (it->is_string()) s.commit = it->get<std::string>();
    rest.erase(it);
  }
  markSeedsPerEpisode(rest);
  s.config = rest.dump();
  s.parsed = true;
  return s;
}

}  // namespace

Provenance provenanceOf(const std::vector<EpisodeResult>& results) {
  Provenance p;
  std::map<std::string, std::size_t> commits;
  std::map<std::string, std::pair<std::set<std::string>, std::size_t>> groups;
  for (const EpisodeResult& r : results) {
    const Split s = splitConfig(r.config_json);
    if (!s.parsed) ++p.unparsable;
    ++commits[s.commit];
    auto& g = groups[s.config];
    g.first.insert(std::string(sim::sceneKindName(r.spec.scene_kind)) + " / " + cellLabel(r.spec));
    ++g.second;
  }
  p.commits.assign(commits.begin(), commits.end());
  for (auto& [config, g] : groups)
    p.configs.push_back({config, std::vector<std::string>(g.first.begin(), g.first.end()), g.second});
  // Number configurations by their first cell, so the numbering reads like the tables.
  std::sort(p.configs.begin(), p.configs.end(), [](const ConfigGroup& a, const ConfigGroup& b) {
    return a.cells.front() != b.cells.front() ? a.cells.front() < b.cells.front()
                                              : a.config_json < b.config_json;
  });
  return p;
}

std::string provenanceMarkdown(const Provenance& p) {
  // Appends only: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string temporaries.
  std::string md = "\n## Provenance\n\n| commit | episodes |\n|---|---:|\n";
  for (const auto& [commit, n] : p.commits) md.append("| `").append(commit).append("` | ")
                                                .append(std::to_string(n)).append(" |\n");
  md.append("\n").append(std::to_string(p.configs.size()));
  md += " distinct configurations (runner, scene generator, depth noise, camera, motion, grasp "
        "execution and judge, policy and detector; seeds, which derive from each episode's seed, "
        "read \"per episode\"), in full in configs.json:\n\n"
        "| config | episodes | cells |\n|---:|---:|---|\n";
  for (std::size_t i = 0; i < p.configs.size(); ++i) {
    md.append("| ").append(std::to_string(i + 1)).append(" | ");
    md.append(std::to_string(p.configs[i].episodes)).append(" | ");
    for (std::size_t c = 0; c < p.configs[i].cells.size(); ++c)
      md.append(c == 0 ? "" : "; ").append(p.configs[i].cells[c]);
    md += " |\n";
  }
  if (p.unparsable > 0)
    md.append("\n").append(std::to_string(p.unparsable)).append(
        " episodes stored a config that is not JSON.\n");
  return md;
}

std::string provenanceConfigsJson(const Provenance& p) {
  nlohmann::json out = nlohmann::json::array();
  for (const ConfigGroup& g : p.configs) {
    nlohmann::json config = nlohmann::json::parse(g.config_json, nullptr, false);
    if (config.is_discarded()) config = g.config_json;  // kept verbatim
    out.push_back({{"config", config}, {"cells", g.cells}, {"episodes", g.episodes}});
  }
  return out.dump(1) + "\n";
}

}  // namespace apm::experiments
