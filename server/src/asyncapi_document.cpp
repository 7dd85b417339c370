// The WebSocket /ws as an AsyncAPI 2.6.0 document. The server's text messages are
// schema/ws_messages.schema.json's (embedded, so the document, the UI's types and the tests read
// the same file); what the client sends and the render frames' header are described here.
#include "apm/server/api.hpp"

#include <initializer_list>
#include <string>

#include "embedded_schemas.hpp"

namespace apm::server {
namespace {

constexpr const char* kServerMessages = "#/components/schemas/WsServerMessage/$defs/";

nlohmann::json messageRef(const std::string& name) {
  return {{"$ref", "#/components/messages/" + name}};
}

nlohmann::json jsonMessage(const std::string& title, const std::string& summary, nlohmann::json payload) {
  return {{"name", title},
          {"title", title},
          {"summary", summary},
          {"contentType", "application/json"},
          {"payload", std::move(payload)}};
}

nlohmann::json serverMessage(const std::string& def, const std::string& summary) {
  return jsonMessage(def, summary, {{"$ref", kServerMessages + def}});
}

nlohmann::json topicSchema() {
  return {{"type", "string"},
          {"description", "episode:<id> (its steps and events), episodes (every episode's), "
                          "sweep:<id> (its progress), render:<id>:<view>[:<w>x<h>] (the current "
                          "step drawn, then each later one; view overview, tsdf, ig, paths or "
                          "depth); ids are 1 to 128 letters, digits, '-', '_' or '.'"},
          {"pattern", "^(episodes|episode:[A-Za-z0-9._-]{1,128}|sweep:[A-Za-z0-9._-]{1,128}|"
                      "render:[A-Za-z0-9._-]{1,128}:[a-z]+(:[0-9]+x[0-9]+)?)$"}};
}

nlohmann::json clientSchemas() {
  nlohmann::json schemas;
  schemas["ClientSubscription"] = {
      {"type", "object"},
      {"description", "answered by subscribed/unsubscribed, or an error naming the field"},
      {"required", {"op", "topic"}},
      {"properties",
       {{"op", {{"type", "string"}, {"enum", {"subscribe", "unsubscribe"}}}},
        {"topic", topicSchema()}}}};
  schemas["ClientPing"] = {{"type", "object"},
                           {"description", "answered by pong"},
                           {"required", {"op"}},
                           {"properties", {{"op", {{"type", "string"}, {"enum", {"ping"}}}}}}};
  schemas["RenderFrameHeader"] = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"type", "episode", "view", "step", "w", "h", "mime"}},
      {"properties",
       {{"type", {{"type", "string"}, {"enum", {"render"}}}},
        {"episode", {{"type", "string"}}},
        {"view", {{"type", "string"}, {"enum", {"overview", "tsdf", "ig", "paths", "depth"}}}},
        {"step", {{"type", "integer"}, {"minimum", 0}}},
        {"w", {{"type", "integer"}, {"minimum", 1}}},
        {"h", {{"type", "integer"}, {"minimum", 1}}},
        {"mime", {{"type", "string"}, {"enum", {"image/png"}}}}}}};
  return schemas;
}

nlohmann::json renderFrameMessage() {
  return {{"name", "render"},
          {"title", "render"},
          {"summary", "topic render:<id>:<view>[:<w>x<h>]: one step drawn as a PNG"},
          {"description", "A binary frame: a 4-byte little-endian length n, n bytes of JSON text "
                          "(the header, x-frame-header's schema), then the PNG. Like step "
                          "messages it may be dropped on a slow connection (latest wins)."},
          {"contentType", "application/octet-stream"},
          {"payload", {{"type", "string"}, {"format", "binary"}}},
          {"x-frame-header", {{"$ref", "#/components/schemas/RenderFrameHeader"}}}};
}

nlohmann::json messages() {
  nlohmann::json m;
  m["subscribe"] = jsonMessage("subscribe", "subscribe to or unsubscribe from a topic",
                               {{"$ref", "#/components/schemas/ClientSubscription"}});
  m["ping"] = jsonMessage("ping", "ask for a pong", {{"$ref", "#/components/schemas/ClientPing"}});
  m["step"] = serverMessage("step", "one more step's snapshot (schema/step_snapshot.schema.json)");
  m["episode"] = serverMessage("episode", "an episode was created, ended or removed");
  m["subscription"] = serverMessage("subscription", "the answer to a subscribe or unsubscribe");
  m["pong"] = serverMessage("pong", "the answer to a ping");
  m["error"] = serverMessage("error", "a bad client message; the connection goes on");
  m["dropped"] = serverMessage("dropped", "messages were lost on a slow connection");
  m["sweep"] = serverMessage("sweep", "a sweep's progress changed");
  m["render"] = renderFrameMessage();
  return m;
}

nlohmann::json oneOfMessages(std::initializer_list<const char*> names) {
  nlohmann::json list = nlohmann::json::array();
  for (const char* name : names) list.push_back(messageRef(name));
  return {{"oneOf", list}};
}

nlohmann::json wsChannel() {
  return {{"description",
           "One WebSocket per client. Each message the server pushes is built once for all its "
           "subscribers; a client that reads slowly loses step messages and render frames (latest "
           "wins) and is told how many (dropped); one that takes nothing for the stall timeout "
           "while its queue overflows is closed."},
          {"publish",
           {{"operationId", "sendToServer"},
            {"summary", "What a client sends: JSON text, one op per message"},
            {"message", oneOfMessages({"subscribe", "ping"})}}},
          {"subscribe",
           {{"operationId", "receiveFromServer"},
            {"summary", "What the server pushes: JSON text told apart by type, and binary render frames"},
            {"message", oneOfMessages({"step", "episode", "subscription", "pong", "error", "dropped",
                                       "sweep", "render"})}}},
          {"bindings",
           {{"ws",
             {{"method", "GET"},
              {"query",
               {{"type", "object"},
                {"properties",
                 {{"access_token", {{"type", "string"},
                                    {"description", "the token, for a browser's WebSocket, which "
                                                    "cannot set Authorization"}}}}}}},
              {"bindingVersion", "0.1.0"}}}}}};
}

}  // namespace

nlohmann::json asyncApiDocument(const ApiInfo& info) {
  nlohmann::json schemas = sharedSchemaComponents();
  schemas.update(clientSchemas());
  return {
      {"asyncapi", "2.6.0"},
      {"id", "urn:actpermoma:planning-server:ws"},
      {"info",
       {{"title", "actpermoma planning server: WebSocket /ws"},
        {"version", info.version},
        {"description",
         "Live state of episodes and sweeps. Connect with a WebSocket upgrade of GET /ws on the "
         "server's own host (the REST API: GET /api/openapi.json). The upgrade must name the "
         "server in its Host (421 otherwise); from a browser its Origin must be the server's own "
         "or one of --allowed-origins (403 otherwise); with a token it must carry "
         "'Authorization: Bearer <token>' or ?access_token=<token> (401 otherwise); past the "
         "WebSocket caps it is refused with 503."}}},
      {"defaultContentType", "application/json"},
      {"servers",
       {{"this",
         {{"url", "/ws"},
          {"protocol", "ws"},
          {"description", "the server that serves this document, wss behind a TLS proxy"},
          {"security", {{{"bearer", nlohmann::json::array()}}, {{"accessToken", nlohmann::json::array()}}}}}}}},
      {"channels", {{"/ws", wsChannel()}}},
      {"components",
       {{"schemas", schemas},
        {"messages", messages()},
        {"securitySchemes",
         {{"bearer", {{"type", "http"}, {"scheme", "bearer"}, {"description", "with --token"}}},
          {"accessToken",
           {{"type", "httpApiKey"}, {"name", "access_token"}, {"in", "query"},
            {"description", "with --token: the same token in the upgrade's query"}}}}}}}};
}

}  // namespace apm::server
