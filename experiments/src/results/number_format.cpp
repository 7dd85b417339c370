#include "apm/experiments/number_format.hpp"

#include <array>
#include <charconv>
#include <stdexcept>

namespace apm::experiments {

std::string shortestDecimal(double value) {
  if (value == 0.0) value = 0.0;  // folds -0 into 0: both mean the same setting
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  if (ec != std::errc()) throw std::logic_error("shortestDecimal: to_chars failed");
  return std::string(buf.data(), end);
}

std::string fixedDecimal(double value, int decimals) {
  std::array<char, 400> buf{};  // fixed notation of 1e308 needs 309 digits
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value,
                                       std::chars_format::fixed, decimals);
  if (ec != std::errc()) throw std::logic_error("fixedDecimal: to_chars failed");
  std::string s(buf.data(), end);
  // "-0.0" reads as a sign where there is none (a rounded tiny negative); print "0.0".
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace apm::experiments
