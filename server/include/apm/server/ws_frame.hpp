#pragma once
// The layout of the server's binary WebSocket messages (render frames and the like):
//   bytes 0..3   the header's length n, unsigned 32-bit little-endian
//   bytes 4..4+n the header, UTF-8 JSON text (an object: what the payload is, e.g.
//                {"type":"render","episode":..,"view":"tsdf","step":3,"mime":"image/png"})
//   the rest     the payload's raw bytes (e.g. the PNG file)
// A browser reads it with a DataView: getUint32(0, true), TextDecoder on the header, a Blob of
// the rest.
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace apm::server {

// Throws std::invalid_argument when the header is not a JSON object.
[[nodiscard]] std::shared_ptr<const std::string> makeBinaryFrame(const nlohmann::json& header,
                                                                 std::string_view payload);

struct BinaryFrame {
  nlohmann::json header;
  std::string_view payload;  // into the parsed text
};

// Empty for a frame that is too short, or whose header is not a JSON object.
[[nodiscard]] std::optional<BinaryFrame> parseBinaryFrame(std::string_view frame);

}  // namespace apm::server
