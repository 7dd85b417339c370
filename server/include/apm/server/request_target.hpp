#pragma once
// The request line's target ("/api/episodes/episode-3?limit=5") as a decoded path and query,
// refusing with ApiError 400 what no route or file can mean and what would let a decoded path
// say something its encoded form did not: a malformed escape, a NUL (%00, or a raw one), an
// encoded separator (%2F, %5C), or bytes that are not UTF-8 (after decoding, in the path, a
// query key or a value). The message quotes the target sanitised (utf8.hpp).
#include <map>
#include <string>
#include <string_view>

namespace apm::server {

struct RequestTarget {
  std::string path;  // decoded
  std::map<std::string, std::string> query;  // decoded; '+' is a space
};

[[nodiscard]] RequestTarget parseRequestTarget(std::string_view target);

}  // namespace apm::server
