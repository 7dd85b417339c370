#pragma once
// Reads the fields of one JSON object into a config struct, naming "<context>.<field>" in every
// error (std::runtime_error), and rejecting unknown fields (usually typos) in finish().
// Fields left out keep the value already in `out` (the struct's in-class default).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace apm::io {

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
  void integer(const std::string& key, std::int64_t& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_number_integer()) fail(key, "expected an integer");
      // get<std::int64_t> would wrap an unsigned value above the signed range.
      constexpr auto kMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
      if (v->is_number_unsigned() && v->get<std::uint64_t>() > kMax) fail(key, "out of range");
      out = v->get<std::int64_t>();
    }
  }
  void vec2(const std::string& key, Eigen::Vector2d& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number())
        fail(key, "expected an array of 2 numbers");
      out = {(*v)[0].get<double>(), (*v)[1].get<double>()};
    }
  }
  void vec3(const std::string& key, Eigen::Vector3d& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_array() || v->size() != 3 || !(*v)[0].is_number() || !(*v)[1].is_number() ||
          !(*v)[2].is_number())
        fail(key, "expected an array of 3 numbers");
      out = {(*v)[0].get<double>(), (*v)[1].get<double>(), (*v)[2].get<double>()};
      if (!out.allFinite()) fail(key, "must be finite");
    }
  }
  // Any number of numbers (an empty array included; validate() decides whether that is usable).
  void numbers(const std::string& key, std::vector<double>& out) {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_array()) fail(key, "expected an array of numbers");
      std::vector<double> xs;
      xs.reserve(v->size());
      for (const nlohmann::json& x : *v) {
        if (!x.is_number()) fail(key, "expected an array of numbers");
        xs.push_back(x.get<double>());
        if (!std::isfinite(xs.back())) fail(key, "must be finite");
      }
      out = std::move(xs);
    }
  }
  // An enum written as one of the names in `names`; the error lists them.
  template <class E, std::size_t N>
  void enumeration(const std::string& key, E& out, const std::array<EnumName<E>, N>& names) {
    if (const nlohmann::json* v = find(key)) {
      if (v->is_string()) {
        const auto& s = v->get_ref<const std::string&>();
        for (const EnumName<E>& n : names)
          if (s == n.name) {
            out = n.value;
            return;
          }
      }
      std::string allowed;
      for (const EnumName<E>& n : names) {
        if (!allowed.empty()) allowed += ", ";
        allowed += n.name;
      }
      const std::string got =
          v->is_string() ? "unknown value \"" + v->get<std::string>() + "\"" : "expected a string";
      fail(key, got + " (one of: " + allowed + ")");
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
  // Like validate(), but moves the field that validate() names first into the path, so that a
  // nested struct's error reads "ActPerMoMaConfig.ig.march_step_voxels: march_step_voxels must
  // be ..." (core's messages start with the field, "name must be ...", or are a bare list of
  // names, "max_views reach_yaw_count"). Falls back to "<context>: <message>" when the message
  // does not start with a field of this object (rules over several fields, "(max_z_m - ...").
  void validateFields(const std::string& err) const {
    if (err.empty()) return;
    std::string msg = err;
    while (!msg.empty() && (msg.back() == ' ' || msg.back() == ';')) msg.pop_back();
    // Space-separated words; a word names a field if its part before any '.' is a key here
    // ("motion.max_step_m" is a field of the member "motion").
    std::vector<std::string> words;
    for (std::size_t i = 0; i < msg.size();) {
      const std::size_t j = std::min(msg.find(' ', i), msg.size());
      if (j > i) words.push_back(msg.substr(i, j - i));
      i = j + 1;
    }
    const auto isField = [&](const std::string& w) {
      return seen_.count(w.substr(0, w.find('.'))) > 0;
    };
    if (words.empty() || !isField(words.front()))
      throw std::runtime_error(ctx_ + ": " + msg);
    bool names_only = true;
    for (const std::string& w : words) names_only = names_only && isField(w);
    if (!names_only) throw std::runtime_error(ctx_ + "." + words.front() + ": " + msg);
    // A bare list of names says nothing more than the path does.
    std::string also;
    for (std::size_t i = 1; i < words.size(); ++i) also += (i > 1 ? ", " : "") + words[i];
    throw std::runtime_error(ctx_ + "." + words.front() + ": out of range" +
                             (also.empty() ? std::string() : " (also out of range: " + also + ")"));
  }
  const std::string& context() const { return ctx_; }

 private:
  const nlohmann::json& j_;
  std::string ctx_;
  std::set<std::string> seen_;
};

}  // namespace apm::io
