#pragma once
// SHA-256 (FIPS 180-4), to name a file a result was made with (the learnt detector's weights):
// the same digits as sha256sum.
#include <string>

namespace apm::io {

[[nodiscard]] std::string sha256Hex(const std::string& bytes);  // 64 lower-case hex digits

}  // namespace apm::io
