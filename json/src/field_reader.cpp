#include "apm/json/field_reader.hpp"

#include <algorithm>

namespace apm::json {

std::string fieldPath(const std::string& context, const std::string& key) {
  if (context.empty()) return key;
  std::string p = context;
  p.append(".").append(key);
  return p;
}

std::string elementPath(const std::string& context, std::size_t index) {
  std::string p = context;
  p.append("[").append(std::to_string(index)).append("]");
  return p;
}

FieldReader::FieldReader(const nlohmann::json& j, std::string context)
    : j_(j), ctx_(std::move(context)) {
  if (!j_.is_object()) throw JsonError(ErrorKind::WrongType, ctx_, "expected a JSON object");
}

void FieldReader::only(const std::vector<std::string_view>& known) {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end())
      fail(it.key(), "unknown field", ErrorKind::UnknownField);
  for (const std::string_view k : known) seen_.emplace(k);
}

const nlohmann::json* FieldReader::find(const std::string& key) {
  seen_.insert(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

std::optional<Value> FieldReader::optional(const std::string& key) {
  if (const nlohmann::json* v = find(key)) return Value(*v, path(key));
  return std::nullopt;
}

Value FieldReader::required(const std::string& key) {
  if (const nlohmann::json* v = find(key)) return Value(*v, path(key));
  fail(key, "missing field", ErrorKind::MissingField);
}

void FieldReader::fail(const std::string& key, const std::string& what, ErrorKind kind) const {
  throw JsonError(kind, path(key), what);
}

void FieldReader::number(const std::string& key, double& out) {
  if (const auto v = optional(key)) out = v->number();
}
void FieldReader::number(const std::string& key, float& out) {
  if (const auto v = optional(key)) out = v->floatNumber();
}
void FieldReader::integer(const std::string& key, int& out) {
  if (const auto v = optional(key)) out = v->int32();
}
void FieldReader::integer(const std::string& key, std::int64_t& out) {
  if (const auto v = optional(key)) out = v->int64();
}
void FieldReader::uint64(const std::string& key, std::uint64_t& out) {
  if (const auto v = optional(key)) out = v->uint64();
}
void FieldReader::boolean(const std::string& key, bool& out) {
  if (const auto v = optional(key)) out = v->boolean();
}
void FieldReader::string(const std::string& key, std::string& out) {
  if (const auto v = optional(key)) out = v->string();
}
void FieldReader::vec2(const std::string& key, Eigen::Vector2d& out) {
  if (const auto v = optional(key)) out = v->vector<2>();
}
void FieldReader::vec3(const std::string& key, Eigen::Vector3d& out) {
  if (const auto v = optional(key)) out = v->vector<3>();
}
void FieldReader::numbers(const std::string& key, std::vector<double>& out) {
  if (const auto v = optional(key)) out = v->numbers();
}

void FieldReader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!seen_.count(it.key())) fail(it.key(), "unknown field", ErrorKind::UnknownField);
}

void FieldReader::validate(const std::string& err) const {
  if (!err.empty()) throw JsonError(ErrorKind::OutOfRange, ctx_, err);
}

void FieldReader::validateFields(const std::string& err) const {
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
    throw JsonError(ErrorKind::OutOfRange, ctx_, msg.empty() ? err : msg);
  bool names_only = true;
  for (const std::string& w : words) names_only = names_only && isField(w);
  if (!names_only) throw JsonError(ErrorKind::OutOfRange, path(words.front()), msg);
  // A bare list of names says nothing more than the path does.
  std::string detail = "out of range";
  if (words.size() > 1) {
    detail += " (also out of range: ";
    for (std::size_t i = 1; i < words.size(); ++i) detail.append(i > 1 ? ", " : "").append(words[i]);
    detail += ")";
  }
  throw JsonError(ErrorKind::OutOfRange, path(words.front()), detail);
}

void FieldReader::validateAt(const std::string& err) const {
  if (err.empty()) return;
  const std::size_t colon = err.find(": ");
  if (colon == std::string::npos || colon == 0) throw JsonError(ErrorKind::OutOfRange, ctx_, err);
  throw JsonError(ErrorKind::OutOfRange, path(err.substr(0, colon)), err.substr(colon + 2));
}

}  // namespace apm::json
