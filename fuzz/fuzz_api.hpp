#pragma once
// The REST API as the HTTP fuzz target serves it: the real routes over the server tests' fake
// scene source and episode backend (tests/server/fake_backends.hpp) and a fake sweep backend, so
// that every route's own reading and answering runs without the simulator. Episodes and sweeps
// take no time.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apm/server/api.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/sweep_manager.hpp"
#include "fake_backends.hpp"

namespace apm::fuzz {

// Plans {"episodes": n} only, as the sweep tests' fake; its results name the format asked for.
struct FuzzSweepBackend final : server::SweepBackend {
  nlohmann::json plan(const nlohmann::json& spec) const override {
    for (const auto& [key, value] : spec.items())
      if (key != "episodes") throw server::ApiError(400, "bad_request", "unknown field '" + key + "'", key);
    if (!spec.contains("episodes") || !spec["episodes"].is_number_integer())
      throw server::ApiError(400, "bad_request", "episodes must be an integer", "episodes");
    const auto n = spec["episodes"].get<std::int64_t>();
    if (n < 1 || n > 100)
      throw server::ApiError(422, "out_of_range", "episodes must be in [1, 100]", "episodes");
    return {{"episodes", n}, {"planned", n}, {"cells", {"naive"}}};
  }
  server::SweepCounts run(const nlohmann::json& spec, std::atomic<bool>&,
                          const std::function<void(const server::SweepCounts&)>& on_progress) const override {
    server::SweepCounts c;
    c.planned = spec["planned"].get<std::size_t>();
    c.done = c.planned;
    on_progress(c);
    return c;
  }
  std::string results(const nlohmann::json& spec, const std::string& format) const override {
    if (format == "json") return nlohmann::json{{"planned", spec["planned"]}}.dump();
    if (format == "csv" || format == "md" || format == "episodes.csv") return format + "\n";
    throw server::ApiError(422, "out_of_range", "unknown format", "format");
  }
};

inline server::ApiContext fuzzApiContext() {
  server::ApiContext c = server::test::testContext(/*max_scenes=*/16, /*steps=*/2, /*step_ms=*/0);
  c.sweeps = std::make_shared<server::SweepManager>(std::make_shared<FuzzSweepBackend>());
  return c;
}

}  // namespace apm::fuzz
