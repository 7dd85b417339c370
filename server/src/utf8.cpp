#include "apm/server/utf8.hpp"

#include <algorithm>

namespace apm::server {
namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD

struct Sequence {
  std::size_t length;  // valid: the code point's bytes; else the maximal subpart's (at least 1)
  bool valid;
};

// The sequence starting at text[i], by table 3-7: the lead byte fixes how many continuation bytes
// follow and the range the first of them may take (E0, ED, F0 and F4 narrow it).
Sequence sequenceAt(std::string_view text, std::size_t i) {
  const auto byte = [&text](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return {1, true};
  std::size_t continuations = 0;
  unsigned char lo = 0x80;
  unsigned char hi = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    continuations = 1;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    continuations = 2;
    if (lead == 0xE0) lo = 0xA0;  // below: overlong
    if (lead == 0xED) hi = 0x9F;  // above: surrogates
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    continuations = 3;
    if (lead == 0xF0) lo = 0x90;  // below: overlong
    if (lead == 0xF4) hi = 0x8F;  // above: past U+10FFFF
  } else {
    return {1, false};  // a continuation byte, C0, C1 or F5..FF
  }
  for (std::size_t n = 1; n <= continuations; ++n) {
    if (i + n >= text.size()) return {n, false};
    const unsigned char c = byte(i + n);
    if (c < lo || c > hi) return {n, false};
    lo = 0x80;
    hi = 0xBF;
  }
  return {continuations + 1, true};
}

}  // namespace

bool isValidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const Sequence s = sequenceAt(text, i);
    if (!s.valid) return false;
    i += s.length;
  }
  return true;
}

std::string sanitizeUtf8(std::string_view text) {
  return truncateUtf8(text, std::string::npos);
}

std::string truncateUtf8(std::string_view text, std::size_t max_bytes) {
  std::string out;
  out.reserve(std::min(text.size(), max_bytes));
  for (std::size_t i = 0; i < text.size();) {
    const Sequence s = sequenceAt(text, i);
    const std::string_view piece = s.valid ? text.substr(i, s.length) : kReplacement;
    if (out.size() + piece.size() > max_bytes) break;
    out.append(piece);
    i += s.length;
  }
  return out;
}

std::string echoText(std::string_view text, std::size_t max_bytes) {
  std::string out = truncateUtf8(text, max_bytes);
  // Cut when the sanitised text went on: compare with what a larger budget keeps.
  if (truncateUtf8(text, max_bytes + 4).size() > out.size()) out.append("...");
  return out;
}

std::string dumpJson(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace apm::server
