#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apm/json/json_error.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/router.hpp"

namespace apm::server {
namespace {

Request get(const std::string& path) {
  Request r;
  r.method = "GET";
  r.path = path;
  return r;
}

TEST(Router, CapturesSegmentsAndPrefersTheFirstMatch) {
  Router router;
  router.add("GET", "/api/episodes/{id}/steps", [](const Request& r) {
    return Response{200, "text/plain", "steps of " + r.params.at("id")};
  });
  router.add("GET", "/api/episodes/{id}", [](const Request& r) {
    return Response{200, "text/plain", "episode " + r.params.at("id")};
  });
  EXPECT_EQ(router.dispatch(get("/api/episodes/42"), "").body, "episode 42");
  EXPECT_EQ(router.dispatch(get("/api/episodes/42/steps"), "").body, "steps of 42");
  EXPECT_EQ(router.dispatch(get("/api/episodes/42/"), "").body, "episode 42");  // trailing slash
  EXPECT_EQ(router.dispatch(get("/api/episodes"), "").status, 404);
}

TEST(Router, ApiErrorsKeepTheirStatusCodeAndField) {
  Router router;
  router.add("GET", "/api/x", [](const Request&) -> Response {
    throw ApiError(422, "out_of_range", "seed must be >= 0", "seed");
  });
  const Response r = router.dispatch(get("/api/x"), "");
  EXPECT_EQ(r.status, 422);
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["error"]["code"], "out_of_range");
  EXPECT_EQ(j["error"]["field"], "seed");
  EXPECT_EQ(j["error"]["message"], "seed must be >= 0");
}

TEST(Router, AReadingErrorAHandlerLetsThroughIsTheClientsNot500) {
  Router router;
  router.add("GET", "/api/range", [](const Request&) -> Response {
    throw json::JsonError(json::ErrorKind::OutOfRange, "params.max_views", "must be >= 1");
  });
  router.add("GET", "/api/type", [](const Request&) -> Response {
    throw json::JsonError(json::ErrorKind::WrongType, "scene.seed", "expected an integer");
  });
  const Response range = router.dispatch(get("/api/range"), "");
  EXPECT_EQ(range.status, 422);
  EXPECT_EQ(nlohmann::json::parse(range.body)["error"]["field"], "params.max_views");
  const Response type = router.dispatch(get("/api/type"), "");
  EXPECT_EQ(type.status, 400);
  EXPECT_EQ(nlohmann::json::parse(type.body)["error"]["field"], "scene.seed");
}

TEST(Router, QueriesAndEscapesDecode) {
  const auto q = parseQuery("w=320&h=240&name=a%20b+c&flag");
  EXPECT_EQ(q.at("w"), "320");
  EXPECT_EQ(q.at("name"), "a b c");
  EXPECT_EQ(q.at("flag"), "");
  EXPECT_EQ(percentDecode("/a%2Fb+c", false), "/a/b+c");
  EXPECT_THROW((void)percentDecode("%4", false), ApiError);
  EXPECT_THROW((void)parseQuery("a=%zz"), ApiError);
}

}  // namespace
}  // namespace apm::server
