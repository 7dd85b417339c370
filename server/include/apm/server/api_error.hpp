#pragma once
// Every error the API returns, as JSON: {"error": {"code", "message", "field"?}} with the HTTP
// status that matches (400 malformed, 401 unauthorised, 404 unknown, 405 wrong method, 409 wrong
// state, 413 too large, 422 out of range, 429 too many, 500 a bug, 503 full).
#include <stdexcept>
#include <string>

namespace apm::server {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message, std::string field = {})
      : std::runtime_error(message), status_(status), code_(std::move(code)),
        field_(std::move(field)) {}
  [[nodiscard]] int status() const { return status_; }
  [[nodiscard]] const std::string& code() const { return code_; }
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  int status_;
  std::string code_;
  std::string field_;
};

// The JSON body of an error response.
[[nodiscard]] std::string errorBody(const std::string& code, const std::string& message,
                                    const std::string& field = {});

}  // namespace apm::server
