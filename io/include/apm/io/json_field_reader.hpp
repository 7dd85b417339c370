#pragma once
// Reads the fields of one JSON object into a config struct, naming "<context>.<field>" in every
// error (std::runtime_error), and rejecting unknown fields (usually typos) in finish().
// Fields left out keep the value already in `out` (the struct's in-class default).
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace apm::io {

class FieldReader {
 public:
  FieldReader(const nlohmann::json& j, std::string context) : j_(j), ctx_(std::move(context)) {
    if (!j_.is_object()) throw std::runtime_error(ctx_ + ": expected a JSON object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(ctx_ + "." + key + ": " + what);
  }
  // Marks key as known; nullptr when absent.
  const nlohmann::json* find(const std::string& key) {
    seen_.insert(key);
    const auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  void number(const std::string& key, double& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_number()) fail(key, "expected a number");
      out = v->get<double>();
      if (!std::isfinite(out)) fail(key, "must be finite");
    }
  }
  void number(const std::string& key, float& out) {
    double d = out;
    number(key, d);
    if (std::abs(d) > std::numeric_limits<float>::max()) fail(key, "out of float range");
    out = static_cast<float>(d);
  }
  void integer(const std::string& key, int& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_number_integer()) fail(key, "expected an integer");
      const auto x = v->get<std::int64_t>();
      if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
        fail(key, "out of range");
      out = static_cast<int>(x);
    }
  }
  void vec2(const std::string& key, Eigen::Vector2d& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number())
        fail(key, "expected an array of 2 numbers");
      out = {(*v)[0].get<double>(), (*v)[1].get<double>()};
    }
  }
  void boolean(const std::string& key, bool& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_boolean()) fail(key, "expected true or false");
      out = v->get<bool>();
    }
  }
  void string(const std::string& key, std::string& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_string()) fail(key, "expected a string");
      out = v->get<std::string>();
    }
  }
  void uint64(const std::string& key, std::uint64_t& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<std::int64_t>() >= 0))
        fail(key, "expected a non-negative integer");
      out = v->get<std::uint64_t>();
    }
  }
  // Unknown fields are errors (they are usually typos).
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(it.key(), "unknown field");
  }
  void validate(const std::string& err) const {
    if (!err.empty()) throw std::runtime_error(ctx_ + ": " + err);
  }
  const std::string& context() const { return ctx_; }

 private:
  const nlohmann::json& j_;
  std::string ctx_;
  std::set<std::string> seen_;
};

}  // namespace apm::io
