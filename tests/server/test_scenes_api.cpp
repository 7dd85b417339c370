// POST /api/scenes and GET /api/scenes/{id} over a real connection: created, found, the same
// seed the same scene, and every bad input a JSON error naming the field.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apm/server/http_server.hpp"
#include "fake_backends.hpp"
#include "http_client.hpp"

namespace apm::server {
namespace {

using test::request;

struct ScenesServer {
  explicit ScenesServer(ServerConfig config = {}, std::size_t max_scenes = 10000)
      : http(withFreePort(std::move(config)), makeApiRouter(test::testContext(max_scenes))) {
    http.start();
  }
  static ServerConfig withFreePort(ServerConfig c) {
    c.port = 0;
    return c;
  }
  HttpServer http;
};

nlohmann::json parsed(const test::ClientResponse& r) { return nlohmann::json::parse(r.body); }

TEST(ScenesApi, CreatedScenesCanBeFetchedAndAreDeterministic) {
  ScenesServer s;
  const auto a = request(s.http.port(), "POST", "/api/scenes", R"({"kind": "complex", "seed": 7})");
  ASSERT_EQ(a.status, 201) << a.body;
  const auto b = request(s.http.port(), "POST", "/api/scenes", R"({"seed": 7, "kind": "complex"})");
  ASSERT_EQ(b.status, 201);
  EXPECT_NE(parsed(a)["id"], parsed(b)["id"]);
  EXPECT_EQ(parsed(a)["scene"], parsed(b)["scene"]);
  EXPECT_EQ(parsed(a)["kind"], "complex");
  EXPECT_EQ(parsed(a)["seed"], 7);
  const std::string id = parsed(a)["id"];
  const auto got = request(s.http.port(), "GET", "/api/scenes/" + id);
  EXPECT_EQ(got.status, 200);
  EXPECT_EQ(parsed(got), parsed(a));
}

TEST(ScenesApi, BadInputIsAJsonErrorNamingTheField) {
  ScenesServer s;
  struct Case {
    const char* body;
    int status;
    const char* field;
  };
  for (const Case& c : {Case{R"({"kind": "complex", "seed": 7)", 400, ""},
                        Case{R"([1, 2])", 400, ""},
                        Case{R"({"kind": "complex"})", 400, "seed"},
                        Case{R"({"kind": 3, "seed": 1})", 400, "kind"},
                        Case{R"({"kind": "complex", "seed": 1.5})", 400, "seed"},
                        Case{R"({"kind": "complex", "seed": -1})", 422, "seed"},
                        Case{R"({"kind": "complex", "seed": 18446744073709551615})", 422, "seed"},
                        Case{R"({"kind": "kitchen", "seed": 1})", 422, "kind"},
                        Case{R"({"kind": "simple", "seed": 1, "colour": "red"})", 400, "colour"}}) {
    const auto r = request(s.http.port(), "POST", "/api/scenes", c.body);
    EXPECT_EQ(r.status, c.status) << c.body;
    const auto j = parsed(r);
    ASSERT_TRUE(j.contains("error")) << c.body;
    if (*c.field) {
      EXPECT_EQ(j["error"]["field"], c.field) << c.body;
    }
  }
  const auto missing = request(s.http.port(), "GET", "/api/scenes/scene-999");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(parsed(missing)["error"]["code"], "not_found");
  EXPECT_EQ(request(s.http.port(), "GET", "/api/health").status, 200);  // still serving
}

TEST(ScenesApi, PastTheCapTheOldestSceneNoEpisodeNamesGoes) {
  ScenesServer s({}, 2);
  const auto create = [&s](int seed) {
    return request(s.http.port(), "POST", "/api/scenes",
                   R"({"kind": "simple", "seed": )" + std::to_string(seed) + "}");
  };
  const auto found = [&s](const std::string& id) {
    return request(s.http.port(), "GET", "/api/scenes/" + id).status == 200;
  };
  ASSERT_EQ(create(1).status, 201);  // scene-1
  const auto episode = request(s.http.port(), "POST", "/api/episodes",
                               R"({"scene_id": "scene-1", "manual": true})");
  ASSERT_EQ(episode.status, 201) << episode.body;
  ASSERT_EQ(create(2).status, 201);  // scene-2
  ASSERT_EQ(create(3).status, 201);  // scene-3: scene-1 is named, scene-2 goes
  EXPECT_TRUE(found("scene-1"));
  EXPECT_FALSE(found("scene-2"));
  EXPECT_TRUE(found("scene-3"));
  // Every scene named by an episode: none can go.
  ASSERT_EQ(request(s.http.port(), "POST", "/api/episodes", R"({"scene_id": "scene-3", "manual": true})").status,
            201);
  const auto r = create(4);
  EXPECT_EQ(r.status, 429);
  EXPECT_EQ(parsed(r)["error"]["code"], "too_many_scenes");
}

TEST(ScenesApi, CreatingAndReadingNeedTheTokenWhenOneIsSet) {
  ServerConfig c;
  c.token = "t0k";
  ScenesServer s(c);
  const std::string body = R"({"kind": "simple", "seed": 3})";
  EXPECT_EQ(request(s.http.port(), "POST", "/api/scenes", body).status, 401);
  const auto ok = request(s.http.port(), "POST", "/api/scenes", body, {{"Authorization", "Bearer t0k"}});
  ASSERT_EQ(ok.status, 201);
  const std::string path = "/api/scenes/" + parsed(ok)["id"].get<std::string>();
  EXPECT_EQ(request(s.http.port(), "GET", path).status, 401);
  EXPECT_EQ(request(s.http.port(), "GET", path, "", {{"Authorization", "Bearer t0k"}}).status, 200);
}

}  // namespace
}  // namespace apm::server
