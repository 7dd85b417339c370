#pragma once
// The invariants the fuzz targets assert. A broken one prints what broke and aborts, which
// libFuzzer reports as a crash (and the replay main as a failed test).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace apm::fuzz {

[[noreturn]] inline void fail(const char* what, std::string_view detail = {}) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n  %.*s\n", what,
               static_cast<int>(detail.size() > 2000 ? 2000 : detail.size()), detail.data());
  std::abort();
}

inline void check(bool holds, const char* what, std::string_view detail = {}) {
  if (!holds) fail(what, detail);
}

// `text` is JSON (an answer's body, a WebSocket message).
inline nlohmann::json requireJson(std::string_view text, const char* what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    fail(what, std::string(e.what()) + ": " + std::string(text.substr(0, 500)));
  }
}

// `text` (an error's message) can go into a JSON answer: dump() does not throw on it.
inline void requireDumpable(const std::string& text, const char* what) {
  try {
    (void)nlohmann::json(text).dump();
  } catch (const std::exception& e) {
    fail(what, std::string(e.what()) + ": " + text.substr(0, 500));
  }
}

// An error's text goes into a JSON document as the server writes one (invalid UTF-8 replaced,
// utf8.hpp's dumpJson) and that document parses.
inline void requireErrorJson(const std::string& message, const char* what) {
  const std::string text = nlohmann::json{{"error", message}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
  (void)requireJson(text, what);
}

}  // namespace apm::fuzz
