#pragma once
// The one exception every strict JSON reader throws. The input is invalid, so it is a
// std::invalid_argument; it carries the dotted path of the value at fault ("scene.objects[2].pose")
// and the kind of fault, so that a caller can answer without parsing the message (the server:
// 400 for a malformed document, a wrong type, a missing or an unknown field; 422 for a value out
// of range).
#include <stdexcept>
#include <string>

namespace apm::json {

enum class ErrorKind {
  Malformed,     // not JSON, nested too deeply, or a key given twice
  WrongType,     // the wrong JSON type or shape ("expected an integer", "expected 3 numbers")
  MissingField,  // a required field is absent
  UnknownField,  // a field the object does not have (usually a typo)
  OutOfRange,    // the right type, but a value the field cannot take
};

// "malformed", "wrong_type", "missing_field", "unknown_field", "out_of_range".
[[nodiscard]] const char* errorKindName(ErrorKind kind);

class JsonError : public std::invalid_argument {
 public:
  // what() is "<field>: <detail>", or the detail alone when field is empty. For a document that
  // does not parse, field is the context it was parsed as ("scene", a file's path), or the path
  // of the value it broke at when that is known (parse.hpp).
  JsonError(ErrorKind kind, std::string field, std::string detail);

  [[nodiscard]] ErrorKind kind() const { return kind_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& detail() const { return detail_; }
  // The same error, its message prefixed with where the document came from (a file's path);
  // the field stays the path inside the document.
  [[nodiscard]] JsonError in(const std::string& source) const;

 private:
  JsonError(ErrorKind kind, std::string field, std::string detail, const std::string& what);

  ErrorKind kind_;
  std::string field_;
  std::string detail_;
};

}  // namespace apm::json
