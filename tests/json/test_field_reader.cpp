#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apm/json/field_reader.hpp"
#include "apm/json/json_error.hpp"
#include "apm/json/parse.hpp"

namespace {

using apm::json::ErrorKind;
using apm::json::FieldReader;
using apm::json::JsonError;
using apm::json::Value;
using nlohmann::json;

// What a read threw: its path, its kind and its message; kind is nullopt when nothing was thrown.
struct Fault {
  std::string field;
  std::optional<ErrorKind> kind;
  std::string what;
};

template <class F>
Fault faultOf(F read) {
  try {
    read();
  } catch (const JsonError& e) {
    return {e.field(), e.kind(), e.what()};
  }
  return {"", std::nullopt, ""};
}

// Expects read() to throw a JsonError of `kind` at `field` whose message is "<field>: <detail>".
template <class F>
void expectFault(F read, ErrorKind kind, const std::string& field, const std::string& detail) {
  const Fault f = faultOf(read);
  ASSERT_TRUE(f.kind.has_value()) << "no error, expected " << field << ": " << detail;
  EXPECT_EQ(*f.kind, kind) << f.what;
  EXPECT_EQ(f.field, field) << f.what;
  EXPECT_EQ(f.what, field.empty() ? detail : field + ": " + detail);
}

enum class Colour { Red, Green };
constexpr std::array<apm::json::EnumName<Colour>, 2> kColours{{
    {Colour::Red, "red"},
    {Colour::Green, "green"},
}};

TEST(JsonError, IsAnInvalidArgumentCarryingFieldAndKind) {
  const JsonError e(ErrorKind::OutOfRange, "scene.table.height_m", "must be positive");
  const std::invalid_argument& base = e;
  EXPECT_STREQ(base.what(), "scene.table.height_m: must be positive");
  EXPECT_EQ(e.field(), "scene.table.height_m");
  EXPECT_EQ(e.detail(), "must be positive");
  EXPECT_EQ(e.kind(), ErrorKind::OutOfRange);
  EXPECT_STREQ(JsonError(ErrorKind::WrongType, "", "expected a JSON object").what(),
               "expected a JSON object");
  // Where the document came from goes in front; the field stays the path inside it.
  const JsonError in_file = e.in("/tmp/scene.json");
  EXPECT_STREQ(in_file.what(), "/tmp/scene.json: scene.table.height_m: must be positive");
  EXPECT_EQ(in_file.field(), "scene.table.height_m");
  EXPECT_EQ(in_file.kind(), ErrorKind::OutOfRange);
  EXPECT_STREQ(apm::json::errorKindName(ErrorKind::Malformed), "malformed");
  EXPECT_STREQ(apm::json::errorKindName(ErrorKind::OutOfRange), "out_of_range");
}

TEST(FieldReader, PathsNameNestedObjectsAndArrayElements) {
  const json doc = json::parse(
      R"({"objects": [{"id": "a"}, {"id": "b", "pose": {"position_m": [0, "x", 0]}}]})");
  const auto readAll = [&doc] {
    FieldReader r(doc, "scene");
    for (const Value& o : r.required("objects").elements()) {
      FieldReader ro = o.object();
      (void)ro.required("id").string();
      if (const auto pose = ro.optional("pose"))
        (void)pose->object().required("position_m").vector<3>();
    }
  };
  expectFault(readAll, ErrorKind::WrongType, "scene.objects[1].pose.position_m",
              "expected an array of 3 numbers");
  // A non-finite element is named by its index (JSON text has no NaN; a document built in
  // code can).
  json nan_doc = doc;
  nan_doc["objects"][1]["pose"]["position_m"][1] = std::nan("");
  expectFault([&] { (void)FieldReader(nan_doc, "scene").required("objects").elements()[1]
                        .object().required("pose").object().required("position_m").vector<3>(); },
              ErrorKind::OutOfRange, "scene.objects[1].pose.position_m[1]", "must be finite");
  // An empty context gives paths relative to the document, as a request's fields are named.
  expectFault([&] { (void)FieldReader(doc, "").required("seed"); }, ErrorKind::MissingField, "seed",
              "missing field");
  EXPECT_EQ(apm::json::fieldPath("", "seed"), "seed");
  EXPECT_EQ(apm::json::fieldPath("scene", "table"), "scene.table");
  EXPECT_EQ(apm::json::elementPath("scene.objects", 2), "scene.objects[2]");
}

TEST(FieldReader, UnknownFieldsAreRejectedUpFrontOrAtTheEnd) {
  const json j = {{"size_m", 1.0}, {"colour", "red"}};
  expectFault([&] { FieldReader(j, "box").only({"size_m"}); }, ErrorKind::UnknownField,
              "box.colour", "unknown field");
  EXPECT_FALSE(faultOf([&] { FieldReader(j, "box").only({"size_m", "colour", "mass_kg"}); }).kind);
  // finish(): every field not read (looked up) is unknown.
  expectFault([&] {
    FieldReader r(j, "box");
    double size = 0.0;
    r.number("size_m", size);
    r.finish();
  }, ErrorKind::UnknownField, "box.colour", "unknown field");
  EXPECT_FALSE(faultOf([&] {
    FieldReader r(j, "box");
    (void)r.find("colour");
    (void)r.optional("size_m");
    (void)r.optional("absent");
    r.finish();
  }).kind);
}

TEST(FieldReader, WrongTypesNameTheField) {
  const json j = {{"s", "text"}, {"f", 2.5}, {"i", 1}, {"o", {{"a", 1}}}, {"a", {1, 2}}};
  FieldReader r(j, "c");
  expectFault([&] { (void)r.required("s").number(); }, ErrorKind::WrongType, "c.s", "expected a number");
  expectFault([&] { (void)r.required("f").int32(); }, ErrorKind::WrongType, "c.f", "expected an integer");
  expectFault([&] { (void)r.required("f").integer(0, 9); }, ErrorKind::WrongType, "c.f",
              "expected an integer");
  expectFault([&] { (void)r.required("f").uint64(); }, ErrorKind::WrongType, "c.f",
              "expected a non-negative integer");
  expectFault([&] { (void)r.required("i").boolean(); }, ErrorKind::WrongType, "c.i",
              "expected true or false");
  expectFault([&] { (void)r.required("i").string(); }, ErrorKind::WrongType, "c.i", "expected a string");
  expectFault([&] { (void)r.required("o").elements(); }, ErrorKind::WrongType, "c.o", "expected an array");
  expectFault([&] { (void)r.required("a").object(); }, ErrorKind::WrongType, "c.a",
              "expected a JSON object");
  expectFault([&] { (void)r.required("a").vector<3>(); }, ErrorKind::WrongType, "c.a",
              "expected an array of 3 numbers");
  expectFault([&] { (void)r.required("o").numbers(); }, ErrorKind::WrongType, "c.o",
              "expected an array of numbers");
  expectFault([&] { (void)r.required("i").enumeration(kColours); }, ErrorKind::WrongType, "c.i",
              "expected a string (one of: red, green)");
  expectFault([] { (void)FieldReader(json::array(), "c"); }, ErrorKind::WrongType, "c",
              "expected a JSON object");
}

TEST(FieldReader, ValuesOutOfRangeAreTheirOwnKind) {
  const json j = json::parse(R"({"big": 1099511627776, "huge": 18446744073709551615, "neg": -3,
                                "wide": 1e300, "name": "blue", "seven": 7})");
  FieldReader r(j, "c");
  expectFault([&] { (void)r.required("big").int32(); }, ErrorKind::OutOfRange, "c.big", "out of range");
  expectFault([&] { (void)r.required("huge").int64(); }, ErrorKind::OutOfRange, "c.huge", "out of range");
  expectFault([&] { (void)r.required("huge").integer(0, 100); }, ErrorKind::OutOfRange, "c.huge",
              "must be in [0, 100]");
  expectFault([&] { (void)r.required("seven").integer(0, 5); }, ErrorKind::OutOfRange, "c.seven",
              "must be in [0, 5] (got 7)");
  expectFault([&] { (void)r.required("neg").uint64(); }, ErrorKind::OutOfRange, "c.neg",
              "expected a non-negative integer");
  expectFault([&] { (void)r.required("wide").floatNumber(); }, ErrorKind::OutOfRange, "c.wide",
              "out of float range");
  expectFault([&] { (void)r.required("name").enumeration(kColours); }, ErrorKind::OutOfRange,
              "c.name", "unknown value \"blue\" (one of: red, green)");
  // In range, the values come through exactly.
  EXPECT_EQ(r.required("huge").uint64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(r.required("big").int64(), 1099511627776);
  EXPECT_EQ(r.required("seven").integer(0, 7), 7);
  EXPECT_EQ(r.required("wide").number(), 1e300);
  EXPECT_EQ(Value(json("green"), "c").enumeration(kColours), Colour::Green);
  // A struct's validate() message, and a path-first one, both as OutOfRange.
  expectFault([&] { r.validate("min_m must not exceed max_m"); }, ErrorKind::OutOfRange, "c",
              "min_m must not exceed max_m");
  expectFault([&] { r.validateAt("attempts[1].step: must be in [0, steps)"); }, ErrorKind::OutOfRange,
              "c.attempts[1].step", "must be in [0, steps)");
  expectFault([&] { r.validateFields("seven must be in [1, 5]"); }, ErrorKind::OutOfRange, "c.seven",
              "seven must be in [1, 5]");
  expectFault([&] { r.validateFields("seven neg "); }, ErrorKind::OutOfRange, "c.seven",
              "out of range (also out of range: neg)");
  expectFault([&] { r.validateFields("(max - min) must be > 0"); }, ErrorKind::OutOfRange, "c",
              "(max - min) must be > 0");
  EXPECT_FALSE(faultOf([&] {
    r.validate("");
    r.validateAt("");
    r.validateFields("");
  }).kind);
}

TEST(FieldReader, NonFiniteNumbersAreRejected) {
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
    const json j = {{"x", bad}, {"xs", {1.0, bad}}};
    FieldReader r(j, "c");
    expectFault([&] { (void)r.required("x").number(); }, ErrorKind::OutOfRange, "c.x", "must be finite");
    expectFault([&] { (void)r.required("x").floatNumber(); }, ErrorKind::OutOfRange, "c.x",
                "must be finite");
    expectFault([&] { (void)r.required("xs").numbers(); }, ErrorKind::OutOfRange, "c.xs[1]",
                "must be finite");
    expectFault([&] { (void)r.required("xs").vector<2>(); }, ErrorKind::OutOfRange, "c.xs[1]",
                "must be finite");
  }
  // In text, a number beyond a double's range does not parse, and NaN is no JSON: either names
  // the value's path in the document, the context in the message.
  const Fault overflow = faultOf([] { (void)apm::json::parse(R"({"x": 1e400})", "c"); });
  EXPECT_EQ(overflow.kind, ErrorKind::Malformed);
  EXPECT_EQ(overflow.field, "x");
  EXPECT_EQ(overflow.what, "c: x: invalid JSON: number overflow parsing '1e400'");
  for (const auto& [text, path] : std::vector<std::pair<std::string, std::string>>{
           {R"({"a": {"b": [1, 2, 1e999]}})", "a.b[2]"},
           {R"({"a": [{"x": 1}, {"y": NaN}]})", "a[1].y"},
           {R"({"a": 1, "b": Infinity})", "b"},
           {R"([1e400])", "[0]"}}) {
    const std::string& input = text;  // clang 14 cannot capture a structured binding
    const Fault f = faultOf([&input] { (void)apm::json::parse(input, "c"); });
    EXPECT_EQ(f.kind, ErrorKind::Malformed) << text;
    EXPECT_EQ(f.field, path) << text;
    EXPECT_EQ(f.what.rfind("c: " + path + ": invalid JSON: ", 0), 0u) << f.what;
  }
  // A syntax error that is about no one value still names the context.
  EXPECT_EQ(faultOf([] { (void)apm::json::parse(R"({"x": 1)", "c"); }).field, "c");
  EXPECT_EQ(faultOf([] { (void)apm::json::parse(R"({"x" 1})", "c"); }).field, "c");
}

TEST(FieldReader, OptionalFieldsKeepTheirDefaultsRequiredOnesMustBeThere) {
  const json j = {{"n", 2.5}, {"k", 3}, {"b", true}, {"s", "x"}, {"v", {1.0, 2.0}}, {"e", "green"}};
  FieldReader r(j, "c");
  double n = 0.0, absent_n = 9.0;
  float f = 0.0f;
  int k = 0;
  std::int64_t k64 = 0;
  std::uint64_t u = 0;
  bool b = false;
  std::string s;
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  Colour e = Colour::Red;
  r.number("n", n);
  r.number("absent", absent_n);
  r.number("n", f);
  r.integer("k", k);
  r.integer("k", k64);
  r.uint64("k", u);
  r.boolean("b", b);
  r.string("s", s);
  r.vec2("v", v);
  r.enumeration("e", e, kColours);
  EXPECT_EQ(n, 2.5);
  EXPECT_EQ(absent_n, 9.0);
  EXPECT_EQ(f, 2.5f);
  EXPECT_EQ(k, 3);
  EXPECT_EQ(k64, 3);
  EXPECT_EQ(u, 3u);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "x");
  EXPECT_EQ(v, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(e, Colour::Green);
  EXPECT_FALSE(r.optional("absent").has_value());
  expectFault([&] { (void)r.required("absent"); }, ErrorKind::MissingField, "c.absent", "missing field");
  r.finish();
  EXPECT_STREQ(apm::json::enumName(Colour::Green, kColours), "green");
}

TEST(Parse, ErrorsNameTheContextWithoutTheLibrarysTag) {
  const Fault f = faultOf([] { (void)apm::json::parse("{,}", "scene"); });
  ASSERT_TRUE(f.kind.has_value());
  EXPECT_EQ(*f.kind, ErrorKind::Malformed);
  EXPECT_EQ(f.field, "scene");
  EXPECT_EQ(f.what.rfind("scene: invalid JSON: parse error at line 1, column 2:", 0), 0u) << f.what;
  EXPECT_EQ(f.what.find("[json.exception"), std::string::npos) << f.what;
  const Fault empty = faultOf([] { (void)apm::json::parse("", "body"); });
  EXPECT_EQ(empty.kind, ErrorKind::Malformed);
  EXPECT_EQ(empty.what.rfind("body: invalid JSON: parse error at line 1, column 1", 0), 0u) << empty.what;
  // A key given twice is ambiguous (nlohmann would keep the last silently).
  expectFault([] { (void)apm::json::parse(R"({"a": {"b": 1, "b": 2}})", "cfg"); },
              ErrorKind::Malformed, "cfg", "invalid JSON: key \"b\" given twice");
  // The same key in different objects is fine.
  EXPECT_EQ(apm::json::parse(R"({"a": {"b": 1}, "c": {"b": 2}, "b": [{"b": 3}]})", "cfg")["b"][0]["b"], 3);
}

// n arrays or objects nested in one another, alternating.
std::string nested(int n) {
  std::string text;
  for (int i = 0; i < n; ++i) text.append(i % 2 == 0 ? "[" : "{\"k\":");
  text.append("1");
  for (int i = n - 1; i >= 0; --i) text.push_back(i % 2 == 0 ? ']' : '}');
  return text;
}

TEST(Parse, NestingDeeperThanTheLimitIsRejected) {
  EXPECT_NO_THROW((void)apm::json::parse(nested(64), "doc"));
  expectFault([] { (void)apm::json::parse(nested(65), "doc"); }, ErrorKind::Malformed, "doc",
              "invalid JSON: nested deeper than 64 levels");
  apm::json::ParseLimits tight;
  tight.max_depth = 3;
  EXPECT_NO_THROW((void)apm::json::parse(nested(3), "doc", tight));
  expectFault([&] { (void)apm::json::parse(nested(4), "doc", tight); }, ErrorKind::Malformed, "doc",
              "invalid JSON: nested deeper than 3 levels");
  // Hostile input: a megabyte of brackets is refused without recursing through it.
  const std::string hostile(1 << 20, '[');
  expectFault([&] { (void)apm::json::parse(hostile, "doc"); }, ErrorKind::Malformed, "doc",
              "invalid JSON: nested deeper than 64 levels");
  // Depth counts containers only: long flat arrays are fine.
  std::string flat = "[";
  for (int i = 0; i < 10000; ++i) flat += i == 0 ? "[1]" : ",[1]";
  flat += "]";
  EXPECT_EQ(apm::json::parse(flat, "doc").size(), 10000u);
}

}  // namespace
