#include "apm/server/ws_frame.hpp"
#include "apm/server/utf8.hpp"

#include <cstdint>
#include <stdexcept>

namespace apm::server {

namespace {
constexpr std::size_t kLengthBytes = 4;
}  // namespace

std::shared_ptr<const std::string> makeBinaryFrame(const nlohmann::json& header,
                                                   std::string_view payload) {
  if (!header.is_object())
    throw std::invalid_argument("binary frame: header must be a JSON object");
  const std::string text = dumpJson(header);
  const auto n = static_cast<std::uint32_t>(text.size());
  std::string frame;
  frame.reserve(kLengthBytes + text.size() + payload.size());
  for (std::size_t i = 0; i < kLengthBytes; ++i) frame += static_cast<char>((n >> (8 * i)) & 0xFFu);
  frame.append(text);
  frame.append(payload);
  return std::make_shared<const std::string>(std::move(frame));
}

std::optional<BinaryFrame> parseBinaryFrame(std::string_view frame) {
  if (frame.size() < kLengthBytes) return std::nullopt;
  std::size_t n = 0;
  for (std::size_t i = 0; i < kLengthBytes; ++i)
    n |= static_cast<std::size_t>(static_cast<unsigned char>(frame[i])) << (8 * i);
  if (frame.size() - kLengthBytes < n) return std::nullopt;
  auto header = nlohmann::json::parse(frame.substr(kLengthBytes, n), nullptr, false);
  if (!header.is_object()) return std::nullopt;  // a parse failure is "discarded", not an object
  return BinaryFrame{std::move(header), frame.substr(kLengthBytes + n)};
}

}  // namespace apm::server
