#include "apm/server/ws_client_message.hpp"

#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "apm/json/json_error.hpp"
#include "apm/json/parse.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

constexpr std::size_t kEchoedBytes = 128;  // of an op or a topic

void replyError(WsSubscriber& client, const std::string& message, const std::string& field = {}) {
  replyTo(client, clientErrorMessage(message, field));
}

void subscribeOrUnsubscribe(WsHub& hub, WsSubscriber& client, const std::string& op,
                            const std::string& topic) {
  // A topic subscribed to is one of the hub's forms (ASCII): it goes back whole.
  const auto confirm = [&](const char* type) {
    replyTo(client, dumpJson({{"type", type}, {"topic", topic}}));
  };
  if (op == "unsubscribe") {
    if (!hub.unsubscribe(client, topic))
      return replyError(client, "not subscribed to '" + echoText(topic, kEchoedBytes) + "'", "topic");
    return confirm("unsubscribed");
  }
  switch (hub.subscribe(client, topic)) {
    case WsHub::SubscribeResult::Ok:
      return confirm("subscribed");
    case WsHub::SubscribeResult::BadTopic:
      return replyError(client, WsHub::topicError(topic), "topic");
    case WsHub::SubscribeResult::TooMany:
      return replyError(client,
                        "at most " + std::to_string(hub.config().max_subscriptions) +
                            " subscriptions per connection",
                        "topic");
  }
}

}  // namespace

void handleClientMessage(WsHub& hub, WsSubscriber& client, const std::string& text) {
  nlohmann::json message;
  try {
    message = apm::json::parse(text, "message");  // nesting-limited: outside input
  } catch (const apm::json::JsonError& e) {
    return replyError(client, e.what(), e.field() == "message" ? std::string() : e.field());
  }
  if (!message.is_object()) return replyError(client, "a message must be a JSON object");
  const auto op = message.find("op");
  if (op == message.end() || !op->is_string())
    return replyError(client, "'op' must be a string: subscribe, unsubscribe or ping", "op");
  if (*op == "ping") return replyTo(client, R"({"type":"pong"})");
  if (*op != "subscribe" && *op != "unsubscribe")
    return replyError(client,
                      "unknown op '" + echoText(op->get<std::string>(), kEchoedBytes) +
                          "' (expected subscribe, unsubscribe or ping)",
                      "op");
  const auto topic = message.find("topic");
  if (topic == message.end() || !topic->is_string())
    return replyError(client, "'topic' must be a string", "topic");
  subscribeOrUnsubscribe(hub, client, op->get<std::string>(), topic->get<std::string>());
}

std::string clientErrorMessage(const std::string& message, const std::string& field) {
  nlohmann::json e{{"type", "error"}, {"message", message}};
  if (!field.empty()) e["field"] = field;
  return dumpJson(e);
}

void replyTo(WsSubscriber& client, std::string text) {
  client.deliver(WsMessage{std::make_shared<const std::string>(std::move(text)), false, false});
}

}  // namespace apm::server
