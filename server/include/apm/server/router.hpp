#pragma once
// Maps (method, path) to a handler. Patterns are literal segments and "{name}" captures, e.g.
// "/api/episodes/{id}/step". A path that matches no pattern is 404; one that matches with another
// method is 405 naming the allowed ones. With a token, a route needs it unless added as open
// (bearer_token.hpp: the header, or ?access_token= on a GET or HEAD). Handlers throw ApiError for
// anything the client got wrong; any other exception becomes a 500 and never takes the server
// down. Error messages quote what the client sent sanitised (utf8.hpp).
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace apm::server {

struct Request {
  std::string method;  // "GET", "POST", ...
  std::string path;    // decoded, without the query
  std::map<std::string, std::string> query;
  std::map<std::string, std::string> params;  // the pattern's captures
  std::string body;
  std::string authorization;  // the Authorization header, if any
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

using Handler = std::function<Response(const Request&)>;

// Whether a route needs the server's token (when it has one).
enum class Access { Token, Open };

class Router {
 public:
  void add(const std::string& method, const std::string& pattern, Handler handler,
           Access access = Access::Token);
  // The response for a request (errors as JSON). `token` empty: no authorisation required.
  [[nodiscard]] Response dispatch(Request request, const std::string& token) const;
  // Every (method, pattern) pair, in the order added (for the API document's test).
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> routes() const;

 private:
  struct Route {
    std::string method;
    std::vector<std::string> segments;
    std::string pattern;
    Handler handler;
    Access access;
  };
  std::vector<Route> routes_;
};

// Splits "a=1&b=x%20y" into decoded pairs; throws ApiError 400 for a malformed escape.
[[nodiscard]] std::map<std::string, std::string> parseQuery(const std::string& query);
// Percent-decodes a path or query part; throws ApiError 400 for a malformed escape.
[[nodiscard]] std::string percentDecode(const std::string& s, bool plus_is_space);

}  // namespace apm::server
