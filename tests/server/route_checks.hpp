#pragma once
// For the route tests: a GET through a router (no token), the JSON error it should answer, and
// what an OpenAPI "paths" object documents in the form Router::routes() lists what it serves.
#include <gtest/gtest.h>

#include <cctype>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "apm/server/router.hpp"

namespace apm::server::test {

inline Response dispatchGet(const Router& router, const std::string& path,
                            std::map<std::string, std::string> query = {}) {
  Request r;
  r.method = "GET";
  r.path = path;
  r.query = std::move(query);
  return router.dispatch(r, "");
}

// A JSON error with this status naming `field` ("" for none).
inline void expectError(const Response& r, int status, const std::string& field) {
  EXPECT_EQ(r.status, status) << r.body;
  EXPECT_EQ(r.content_type, "application/json");
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["error"].value("field", ""), field) << r.body;
}

// Every (METHOD, path) the paths object documents, in its order. Fails the calling test for an
// operation without responses or without one of the statuses in `every_operation_answers`.
inline std::vector<std::pair<std::string, std::string>> documentedRoutes(
    const nlohmann::json& paths, const std::vector<std::string>& every_operation_answers = {}) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [path, methods] : paths.items())
    for (const auto& [method, op] : methods.items()) {
      std::string upper = method;
      for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      out.emplace_back(upper, path);
      EXPECT_TRUE(op.contains("responses")) << method << " " << path;
      for (const std::string& status : every_operation_answers)
        EXPECT_TRUE(op["responses"].contains(status)) << method << " " << path << " " << status;
    }
  return out;
}

}  // namespace apm::server::test
