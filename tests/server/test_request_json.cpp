#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "apm/json/field_reader.hpp"
#include "apm/server/api_error.hpp"
#include "apm/server/request_json.hpp"

namespace apm::server {
namespace {

struct Answer {
  int status = 0;  // 0: nothing thrown
  std::string field;
  std::string message;
};

Answer answerOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ApiError& e) {
    return {e.status(), e.field(), e.what()};
  }
  return {};
}

TEST(RequestJson, MalformedBodiesAre400WithoutAField) {
  for (const char* body : {R"({"kind": "complex", "seed": 7)", "", R"({"seed": 1, "seed": 2})"}) {
    const Answer a = answerOf([&] { (void)parseBodyObject(body, {"kind", "seed"}); });
    EXPECT_EQ(a.status, 400) << body;
    EXPECT_EQ(a.field, "") << body;
    EXPECT_EQ(a.message.rfind("request body: invalid JSON: ", 0), 0u) << a.message;
  }
  const Answer not_object = answerOf([] { (void)parseBodyObject("[1, 2]", {"kind"}); });
  EXPECT_EQ(not_object.status, 400);
  EXPECT_EQ(not_object.field, "");
  EXPECT_EQ(not_object.message, "request body: expected a JSON object");
  // Deep nesting is refused before anything walks it.
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  const Answer too_deep = answerOf([&] { (void)parseBodyObject("{\"kind\": " + deep + "}", {"kind"}); });
  EXPECT_EQ(too_deep.status, 400);
  EXPECT_EQ(too_deep.message, "request body: invalid JSON: nested deeper than 64 levels");
}

TEST(RequestJson, ANumberTooLargeOrNaNNamesItsField) {
  for (const auto& [body, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"seed": 1e400})", "seed"},
           {R"({"kind": "simple", "seed": NaN})", "seed"},
           {R"({"scene": {"kind": "simple", "seed": -1e999}})", "scene.seed"},
           {R"({"target": {"point_m": [0, Infinity, 0]}})", "target.point_m[1]"}}) {
    const std::string& text = body;  // clang 14 cannot capture a structured binding
    const Answer a = answerOf([&text] { (void)parseBodyObject(text, {"kind", "seed", "scene", "target"}); });
    EXPECT_EQ(a.status, 400) << body;
    EXPECT_EQ(a.field, field) << body;
    EXPECT_EQ(a.message.rfind("request body: " + field + ": invalid JSON: ", 0), 0u) << a.message;
  }
}

TEST(RequestJson, NestedFieldsAreNamedByTheirWholePath) {
  const nlohmann::json body = parseBodyObject(R"({"scene": {"kind": 3, "seed": -1}})", {"scene"});
  const Answer kind = answerOf([&] { (void)requiredString(body["scene"], "kind", "scene"); });
  EXPECT_EQ(kind.status, 400);
  EXPECT_EQ(kind.field, "scene.kind");
  const Answer seed = answerOf([&] { (void)requiredInteger(body["scene"], "seed", 0, 9, "scene"); });
  EXPECT_EQ(seed.status, 422);
  EXPECT_EQ(seed.field, "scene.seed");
  EXPECT_EQ(seed.message, "scene.seed: must be in [0, 9] (got -1)");
}

TEST(RequestJson, FieldsAreNamedAsTheClientWroteThem) {
  const Answer unknown =
      answerOf([] { (void)parseBodyObject(R"({"kind": "simple", "colour": "red"})", {"kind"}); });
  EXPECT_EQ(unknown.status, 400);
  EXPECT_EQ(unknown.field, "colour");
  EXPECT_EQ(unknown.message, "colour: unknown field");
  const nlohmann::json body = parseBodyObject(R"({"kind": 3, "seed": 1.5, "big": -4})",
                                              {"kind", "seed", "big"});
  EXPECT_EQ(answerOf([&] { (void)requiredString(body, "name"); }).field, "name");
  EXPECT_EQ(answerOf([&] { (void)requiredString(body, "name"); }).status, 400);
  const Answer wrong_type = answerOf([&] { (void)requiredString(body, "kind"); });
  EXPECT_EQ(wrong_type.status, 400);
  EXPECT_EQ(wrong_type.message, "kind: expected a string");
  EXPECT_EQ(answerOf([&] { (void)requiredInteger(body, "seed", 0, 10); }).status, 400);
  const Answer range = answerOf([&] { (void)requiredInteger(body, "big", 0, 10); });
  EXPECT_EQ(range.status, 422);
  EXPECT_EQ(range.field, "big");
  EXPECT_EQ(range.message, "big: must be in [0, 10] (got -4)");
  const nlohmann::json ok = parseBodyObject(R"({"kind": "simple", "seed": 18446744073709551615})",
                                            {"kind", "seed"});
  EXPECT_EQ(requiredString(ok, "kind"), "simple");
  EXPECT_EQ(answerOf([&] {
              (void)requiredInteger(ok, "seed", 0, std::numeric_limits<std::int64_t>::max());
            }).status,
            422);  // above int64: out of range, not wrapped around
}

TEST(RequestJson, ReadingARequestMapsEveryKind) {
  const nlohmann::json body = nlohmann::json::parse(R"({"target": {"point_m": [0, "x", 0]}})");
  const auto read = [&body](auto what) {
    return answerOf([&] {
      readingRequest([&] {
        apm::json::FieldReader r(body, "");
        what(r);
        return 0;
      });
    });
  };
  const Answer wrong = read([](apm::json::FieldReader& r) {
    (void)r.required("target").object().required("point_m").vector<3>();
  });
  EXPECT_EQ(wrong.status, 400);
  EXPECT_EQ(wrong.field, "target.point_m");
  const Answer missing = read([](apm::json::FieldReader& r) { (void)r.required("scene"); });
  EXPECT_EQ(missing.status, 400);
  EXPECT_EQ(missing.field, "scene");
  const Answer range = read([](apm::json::FieldReader& r) {
    r.fail("target", "no object within 0.3 m");
  });
  EXPECT_EQ(range.status, 422);
  EXPECT_EQ(range.field, "target");
  EXPECT_EQ(readingRequest([] { return 7; }), 7);
}

}  // namespace
}  // namespace apm::server
