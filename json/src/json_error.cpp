#include "apm/json/json_error.hpp"

#include <utility>

namespace apm::json {
namespace {

std::string message(const std::string& field, const std::string& detail) {
  if (field.empty()) return detail;
  std::string m = field;
  m.append(": ").append(detail);
  return m;
}

}  // namespace

const char* errorKindName(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Malformed: return "malformed";
    case ErrorKind::WrongType: return "wrong_type";
    case ErrorKind::MissingField: return "missing_field";
    case ErrorKind::UnknownField: return "unknown_field";
    case ErrorKind::OutOfRange: return "out_of_range";
  }
  return "unknown";
}

JsonError::JsonError(ErrorKind kind, std::string field, std::string detail)
    : std::invalid_argument(message(field, detail)), kind_(kind), field_(std::move(field)),
      detail_(std::move(detail)) {}

JsonError::JsonError(ErrorKind kind, std::string field, std::string detail, const std::string& what)
    : std::invalid_argument(what), kind_(kind), field_(std::move(field)),
      detail_(std::move(detail)) {}

JsonError JsonError::in(const std::string& source) const {
  std::string what = source;
  what.append(": ").append(this->what());
  return JsonError(kind_, field_, detail_, what);
}

}  // namespace apm::json
