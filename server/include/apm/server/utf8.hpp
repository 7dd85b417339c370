#pragma once
// Text from outside (a request's path, query, headers and body, a WebSocket message) on its way
// into a JSON document. nlohmann's dump() throws on invalid UTF-8 (type_error.316), and a throw
// while an error is being answered used to end the process; so every byte from outside passes
// through here first, for HTTP and WebSocket alike: valid UTF-8 stays as it is, each ill-formed
// sequence becomes U+FFFD, and text is cut only between code points.
#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace apm::server {

// Whether the text is well-formed UTF-8 (Unicode 15, table 3-7: no overlong forms, no surrogates,
// nothing above U+10FFFF).
[[nodiscard]] bool isValidUtf8(std::string_view text);

// The text with each maximal ill-formed subpart replaced by U+FFFD (Unicode 15, section 3.9, the
// practice the WHATWG decoder follows), so "\xF0\x9F" and "\xFF" are one U+FFFD each.
[[nodiscard]] std::string sanitizeUtf8(std::string_view text);

// The longest prefix of sanitizeUtf8(text) of at most max_bytes bytes that ends between code
// points.
[[nodiscard]] std::string truncateUtf8(std::string_view text, std::size_t max_bytes);

// Outside text to quote in a message: sanitised, and when longer than max_bytes cut there (between
// code points) with "..." after it.
[[nodiscard]] std::string echoText(std::string_view text, std::size_t max_bytes = 128);

// dump() that cannot throw on text: a string holding invalid UTF-8 is written with U+FFFD.
[[nodiscard]] std::string dumpJson(const nlohmann::json& j, int indent = -1);

}  // namespace apm::server
