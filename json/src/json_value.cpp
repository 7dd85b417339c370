#include <cmath>
#include <limits>

#include "apm/json/field_reader.hpp"

namespace apm::json {
namespace {

constexpr auto kInt64Max = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

std::string rangeText(std::int64_t lo, std::int64_t hi) {
  std::string s = "must be in [";
  s.append(std::to_string(lo)).append(", ").append(std::to_string(hi)).append("]");
  return s;
}

}  // namespace

void Value::fail(ErrorKind kind, const std::string& detail) const {
  throw JsonError(kind, path_, detail);
}

double Value::number() const {
  if (!j_->is_number()) fail(ErrorKind::WrongType, "expected a number");
  const double d = j_->get<double>();
  if (!std::isfinite(d)) fail(ErrorKind::OutOfRange, "must be finite");
  return d;
}

float Value::floatNumber() const {
  const double d = number();
  if (std::abs(d) > std::numeric_limits<float>::max())
    fail(ErrorKind::OutOfRange, "out of float range");
  return static_cast<float>(d);
}

std::int64_t Value::int64() const {
  if (!j_->is_number_integer()) fail(ErrorKind::WrongType, "expected an integer");
  // get<std::int64_t> would wrap an unsigned value above the signed range.
  if (j_->is_number_unsigned() && j_->get<std::uint64_t>() > kInt64Max)
    fail(ErrorKind::OutOfRange, "out of range");
  return j_->get<std::int64_t>();
}

int Value::int32() const {
  const std::int64_t x = int64();
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
    fail(ErrorKind::OutOfRange, "out of range");
  return static_cast<int>(x);
}

std::int64_t Value::integer(std::int64_t lo, std::int64_t hi) const {
  if (!j_->is_number_integer()) fail(ErrorKind::WrongType, "expected an integer");
  if (j_->is_number_unsigned() && j_->get<std::uint64_t>() > kInt64Max)
    fail(ErrorKind::OutOfRange, rangeText(lo, hi));
  const auto x = j_->get<std::int64_t>();
  if (x < lo || x > hi)
    fail(ErrorKind::OutOfRange, rangeText(lo, hi).append(" (got ").append(std::to_string(x)).append(")"));
  return x;
}

std::uint64_t Value::uint64() const {
  // A parsed "2" is number_unsigned; a json built in code from an int is number_integer.
  if (j_->is_number_unsigned()) return j_->get<std::uint64_t>();
  if (!j_->is_number_integer()) fail(ErrorKind::WrongType, "expected a non-negative integer");
  const auto x = j_->get<std::int64_t>();
  if (x < 0) fail(ErrorKind::OutOfRange, "expected a non-negative integer");
  return static_cast<std::uint64_t>(x);
}

bool Value::boolean() const {
  if (!j_->is_boolean()) fail(ErrorKind::WrongType, "expected true or false");
  return j_->get<bool>();
}

const std::string& Value::string() const {
  if (!j_->is_string()) fail(ErrorKind::WrongType, "expected a string");
  return j_->get_ref<const std::string&>();
}

std::vector<double> Value::finiteNumbers(std::optional<std::size_t> count) const {
  std::string what = "expected an array of ";
  what.append(count ? std::to_string(*count) + " numbers" : std::string("numbers"));
  if (!j_->is_array() || (count && j_->size() != *count)) fail(ErrorKind::WrongType, what);
  std::vector<double> xs;
  xs.reserve(j_->size());
  for (const nlohmann::json& x : *j_)
    if (!x.is_number()) fail(ErrorKind::WrongType, what);
  for (std::size_t i = 0; i < j_->size(); ++i)
    xs.push_back(Value((*j_)[i], elementPath(path_, i)).number());
  return xs;
}

std::vector<Value> Value::elements() const {
  if (!j_->is_array()) fail(ErrorKind::WrongType, "expected an array");
  std::vector<Value> out;
  out.reserve(j_->size());
  for (std::size_t i = 0; i < j_->size(); ++i) out.emplace_back((*j_)[i], elementPath(path_, i));
  return out;
}

FieldReader Value::object() const { return FieldReader(*j_, path_); }

std::size_t Value::oneOf(const std::vector<std::string_view>& names) const {
  std::string allowed;
  for (const std::string_view n : names) {
    if (!allowed.empty()) allowed += ", ";
    allowed += n;
  }
  allowed = " (one of: " + allowed + ")";
  if (!j_->is_string()) fail(ErrorKind::WrongType, "expected a string" + allowed);
  const auto& s = j_->get_ref<const std::string&>();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s == names[i]) return i;
  std::string detail = "unknown value \"";
  detail.append(s).append("\"").append(allowed);
  fail(ErrorKind::OutOfRange, detail);
}

}  // namespace apm::json
