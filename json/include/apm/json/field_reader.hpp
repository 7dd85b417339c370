#pragma once
// Strict reading of JSON into our structs: every error is a JsonError naming the dotted path of
// the value at fault ("scene.objects[2].pose.position_m") and the kind of fault.
//   Value        one JSON value at its path, read as a number, an integer, a string, an array...
//   FieldReader  the fields of one JSON object. Optional fields (number(key, out), ...) keep the
//                value already in `out` when absent (the struct's in-class default); required(key)
//                is an error when the field is absent; unknown fields are errors, found up front
//                by only({...}) or once all fields are read by finish().
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "apm/json/json_error.hpp"

namespace apm::json {

// "scene" + "table" -> "scene.table"; "" + "seed" -> "seed" (a path relative to the document).
[[nodiscard]] std::string fieldPath(const std::string& context, const std::string& key);
// "scene.objects" + 2 -> "scene.objects[2]".
[[nodiscard]] std::string elementPath(const std::string& context, std::size_t index);

// One enumerator and its JSON spelling (lowercase snake_case).
template <class E>
struct EnumName {
  E value;
  const char* name;
};

// The JSON spelling of `value` (throws std::logic_error if the table misses it: a bug).
template <class E, std::size_t N>
[[nodiscard]] const char* enumName(E value, const std::array<EnumName<E>, N>& names) {
  for (const EnumName<E>& n : names)
    if (n.value == value) return n.name;
  throw std::logic_error("enumName: enumerator without a JSON name");
}

class FieldReader;

// A view of one value inside a document that outlives it.
class Value {
 public:
  Value(const nlohmann::json& j, std::string path) : j_(&j), path_(std::move(path)) {}

  [[nodiscard]] const nlohmann::json& raw() const { return *j_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[noreturn]] void fail(ErrorKind kind, const std::string& detail) const;

  [[nodiscard]] double number() const;      // finite
  [[nodiscard]] float floatNumber() const;  // finite, within float's range
  [[nodiscard]] int int32() const;          // an integer within int's range
  [[nodiscard]] std::int64_t int64() const;
  [[nodiscard]] std::int64_t integer(std::int64_t lo, std::int64_t hi) const;  // in [lo, hi]
  [[nodiscard]] std::uint64_t uint64() const;
  [[nodiscard]] bool boolean() const;
  [[nodiscard]] const std::string& string() const;
  // Exactly N finite numbers; a non-finite one is named by its index ("position_m[1]").
  template <int N>
  [[nodiscard]] Eigen::Matrix<double, N, 1> vector() const {
    const std::vector<double> xs = finiteNumbers(static_cast<std::size_t>(N));
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(xs.data());
  }
  // Any count of finite numbers (an empty array included).
  [[nodiscard]] std::vector<double> numbers() const { return finiteNumbers(std::nullopt); }
  // An array's elements, each at "<path>[i]".
  [[nodiscard]] std::vector<Value> elements() const;
  [[nodiscard]] FieldReader object() const;
  // The index of the string among `names`; the error lists them.
  [[nodiscard]] std::size_t oneOf(const std::vector<std::string_view>& names) const;
  template <class E, std::size_t N>
  [[nodiscard]] E enumeration(const std::array<EnumName<E>, N>& names) const {
    std::vector<std::string_view> spelled;
    for (const EnumName<E>& n : names) spelled.emplace_back(n.name);
    return names[oneOf(spelled)].value;
  }

 private:
  [[nodiscard]] std::vector<double> finiteNumbers(std::optional<std::size_t> count) const;

  const nlohmann::json* j_;
  std::string path_;
};

class FieldReader {
 public:
  // The object at `context` (a WrongType error if j is not an object).
  FieldReader(const nlohmann::json& j, std::string context);

  [[nodiscard]] const std::string& context() const { return ctx_; }
  [[nodiscard]] std::string path(const std::string& key) const { return fieldPath(ctx_, key); }

  // Rejects now any field not in `known` (an UnknownField error) and counts them all as read.
  void only(std::initializer_list<std::string_view> known) {
    only(std::vector<std::string_view>(known));
  }
  void only(const std::vector<std::string_view>& known);
  // Marks key as read; nullptr when absent.
  const nlohmann::json* find(const std::string& key);
  [[nodiscard]] std::optional<Value> optional(const std::string& key);
  [[nodiscard]] Value required(const std::string& key);  // a MissingField error when absent
  // An error at "<context>.<key>"; by default a value the field cannot take.
  [[noreturn]] void fail(const std::string& key, const std::string& what,
                         ErrorKind kind = ErrorKind::OutOfRange) const;

  // Optional fields: absent leaves `out` as it is.
  void number(const std::string& key, double& out);
  void number(const std::string& key, float& out);
  void integer(const std::string& key, int& out);
  void integer(const std::string& key, std::int64_t& out);
  void uint64(const std::string& key, std::uint64_t& out);
  void boolean(const std::string& key, bool& out);
  void string(const std::string& key, std::string& out);
  void vec2(const std::string& key, Eigen::Vector2d& out);
  void vec3(const std::string& key, Eigen::Vector3d& out);
  void numbers(const std::string& key, std::vector<double>& out);
  template <class E, std::size_t N>
  void enumeration(const std::string& key, E& out, const std::array<EnumName<E>, N>& names) {
    if (const auto v = optional(key)) out = v->enumeration(names);
  }

  // Unknown fields are errors (they are usually typos).
  void finish() const;
  // A struct's validate() message, empty when valid: an OutOfRange error at the context.
  void validate(const std::string& err) const;
  // Like validate(), but moves the field that the message names first into the path, so that a
  // nested struct's error reads "ActPerMoMaConfig.ig.march_step_voxels: march_step_voxels must
  // be ..." (core's messages start with the field, "name must be ...", or are a bare list of
  // names, "max_views reach_yaw_count"). Falls back to validate() when the message does not
  // start with a field of this object (rules over several fields, "(max_z_m - ...").
  void validateFields(const std::string& err) const;
  // For messages "<path below this object>: <what>" ("attempts[1].step: must be in [0, steps)"):
  // the error is at "<context>.<path>".
  void validateAt(const std::string& err) const;

 private:
  const nlohmann::json& j_;
  std::string ctx_;
  std::set<std::string, std::less<>> seen_;
};

}  // namespace apm::json
