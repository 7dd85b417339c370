#pragma once
// What the server does with one text message a WebSocket client sent, apart from the socket:
// {"op":"subscribe"|"unsubscribe","topic":t} changes the client's subscriptions in the hub,
// {"op":"ping"} is answered with a pong, anything else with an error message naming the field;
// each reply (a JSON object with a "type", ws_hub.hpp) is delivered to the client like the hub's
// messages. What the client sent is echoed sanitised and cut between code points (utf8.hpp). The
// WebSocket session calls it for every text message; the WebSocket fuzz target on bytes.
#include <string>

#include "apm/server/ws_hub.hpp"

namespace apm::server {

// Throws only what delivering or the hub throws (out of memory).
void handleClientMessage(WsHub& hub, WsSubscriber& client, const std::string& text);

// {"type":"error","message":m,"field":f}, without "field" when it is empty.
[[nodiscard]] std::string clientErrorMessage(const std::string& message, const std::string& field = {});

// Delivers `text` to the client as a reply (kept, never dropped).
void replyTo(WsSubscriber& client, std::string text);

}  // namespace apm::server
