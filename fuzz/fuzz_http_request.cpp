// HTTP request path: raw bytes are read as the HTTP session reads them (Beast's parser with the
// session's limits), one request after another while the connection stays open, and answered by
// the session's own functions (http_answer.hpp: site policy, target, Content-Type, token, the
// real API router, the static 404, the error answers). Invariants: every request read gets an
// answer that serialises, with a status in 100..599, and any JSON body parses.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "apm/server/http_answer.hpp"
#include "fuzz_api.hpp"
#include "fuzz_check.hpp"

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
using apm::server::Response;

constexpr std::uint16_t kPort = 8080;

// A loopback server with a token and no web folder, its API over fake backends. Made once:
// building the backends starts and joins their threads, which would cost more than the input.
// What persists across inputs: at most 16 scenes, 8 active and 200 ended episodes, 16 queued
// sweeps; finished sweeps stay (a few hundred bytes each, as in the server).
struct FuzzServer {
  apm::server::ServerConfig config = [] {
    apm::server::ServerConfig c;
    c.token = "fuzz-token";
    return c;
  }();
  apm::server::SitePolicy site{config, kPort};
  std::shared_ptr<apm::server::Router> router = apm::server::makeApiRouter(apm::fuzz::fuzzApiContext());
  apm::server::HttpAnswerContext context{config, *router, site, /*serves_web_socket=*/true};
};

const FuzzServer& fuzzServer() {
  static const FuzzServer server;
  return server;
}

// Feeds `input` from `used` to the parser until it has what `done` asks for. When the bytes end
// first, as Beast's read ends at the client's EOF: end_of_stream before any byte of the request,
// the parser's EOF verdict after (partial_message mid-request).
beast::error_code feed(apm::server::HttpRequestParser& parser, std::string_view input,
                       std::size_t& used, bool (apm::server::HttpRequestParser::*done)() const) {
  while (!(parser.*done)()) {
    beast::error_code ec;
    const std::size_t n = parser.put(boost::asio::buffer(input.data() + used, input.size() - used), ec);
    used += n;
    if (ec == http::error::need_more) ec = {};
    if (ec) return ec;
    if (n > 0) continue;
    if (!parser.got_some()) return http::error::end_of_stream;
    parser.put_eof(ec);
    if (ec) return ec;
    if (!(parser.*done)()) return http::error::partial_message;
  }
  return {};
}

void checkAnswer(const Response& response, bool keep_alive) {
  apm::fuzz::check(response.status >= 100 && response.status <= 599, "status in 100..599",
                   std::to_string(response.status));
  auto message = apm::server::httpResponse(response, keep_alive);
  std::ostringstream wire;
  wire << message;
  apm::fuzz::check(!wire.str().empty(), "the answer serialises");
  if (response.content_type.rfind("application/json", 0) == 0)
    (void)apm::fuzz::requireJson(response.body, "a JSON answer's body parses");
}

// One request from `input` at `used`, answered; false once the connection would end.
bool answerNext(const apm::server::HttpAnswerContext& c, std::string_view input, std::size_t& used) {
  apm::server::HttpRequestParser parser;
  apm::server::limitRequestParser(parser, c.config.body_limit_bytes);
  if (auto ec = feed(parser, input, used, &apm::server::HttpRequestParser::is_header_done)) {
    const auto answer = apm::server::answerReadFailure(ec, c.config.body_limit_bytes);
    if (answer) checkAnswer(*answer, false);
    return false;
  }
  apm::server::RequestTarget target;
  if (auto refused = apm::server::refuseRequestHead(c, parser, target)) {
    checkAnswer(*refused, false);
    return false;
  }
  if (beast::websocket::is_upgrade(parser.get())) {
    const auto refused = apm::server::refuseUpgrade(c, parser.get(), target, /*closing=*/false);
    if (refused) checkAnswer(*refused, false);
    return false;  // a refusal ends the connection; an accepted upgrade leaves HTTP
  }
  if (auto ec = feed(parser, input, used, &apm::server::HttpRequestParser::is_done)) {
    const auto answer = apm::server::answerReadFailure(ec, c.config.body_limit_bytes);
    if (answer) checkAnswer(*answer, false);
    return false;
  }
  const bool keep_alive = parser.get().keep_alive();
  checkAnswer(apm::server::answerRequest(c, parser.get(), target), keep_alive);
  return keep_alive;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const apm::server::HttpAnswerContext& context = fuzzServer().context;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::size_t used = 0;
  while (used < input.size() && answerNext(context, input, used)) {
  }
  return 0;
}
