// WebSocket message handler: the input is split into text messages at '\n' (up to the hub's
// incoming size cap, as the session reads them) and each is handled by handleClientMessage (the
// session's own function) for one client of a real hub, so subscriptions build up within an
// input. Invariants: every message gets exactly one reply, and every reply is a JSON object
// with a string "type".
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "apm/server/ws_client_message.hpp"
#include "apm/server/ws_hub.hpp"
#include "fuzz_check.hpp"

namespace {

// Keeps what the hub and the handler deliver.
struct RecordingClient final : apm::server::WsSubscriber {
  void deliver(const apm::server::WsMessage& message) noexcept override {
    messages.push_back(message);
  }
  [[nodiscard]] apm::server::WsQueueStats queueStats() const override { return {}; }
  std::vector<apm::server::WsMessage> messages;
};

void checkReply(const apm::server::WsMessage& reply) {
  apm::fuzz::check(!reply.binary, "a reply is a text message");
  const auto json = apm::fuzz::requireJson(*reply.payload, "a reply parses as JSON");
  apm::fuzz::check(json.is_object() && json.contains("type") && json["type"].is_string(),
                   "a reply is an object with a string type", *reply.payload);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  apm::server::WsHub hub;
  RecordingClient client;
  hub.attach(client);
  std::string_view input(reinterpret_cast<const char*>(data), size);
  while (!input.empty()) {
    const std::size_t end = input.find('\n');
    const std::string_view text = input.substr(0, end);
    input = end == std::string_view::npos ? std::string_view() : input.substr(end + 1);
    if (text.size() > hub.config().max_incoming_message_bytes) continue;  // the session closes
    client.messages.clear();
    apm::server::handleClientMessage(hub, client, std::string(text));
    apm::fuzz::check(client.messages.size() == 1, "one reply per message", text);
    checkReply(client.messages.front());
  }
  hub.detach(client);
  return 0;
}
