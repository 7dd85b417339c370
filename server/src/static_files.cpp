#include "apm/server/static_files.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include "apm/server/api_error.hpp"

namespace apm::server {

std::string mimeType(const std::filesystem::path& file) {
  static const std::map<std::string, std::string> types{
      {".html", "text/html; charset=utf-8"}, {".htm", "text/html; charset=utf-8"},
      {".js", "application/javascript"},     {".mjs", "application/javascript"},
      {".css", "text/css"},                  {".json", "application/json"},
      {".png", "image/png"},                 {".jpg", "image/jpeg"},
      {".svg", "image/svg+xml"},             {".ico", "image/x-icon"},
      {".wasm", "application/wasm"},         {".txt", "text/plain; charset=utf-8"},
      {".map", "application/json"},          {".woff2", "font/woff2"}};
  const auto it = types.find(file.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

std::optional<std::filesystem::path> resolveStatic(const std::filesystem::path& web_root,
                                                   const std::string& url_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path root = fs::canonical(web_root, ec);
  if (ec) return std::nullopt;
  const fs::path relative = fs::path(url_path).relative_path();  // drops a leading '/'
  for (const auto& part : relative)
    if (part == "..") return std::nullopt;
  fs::path file = root / relative;
  if (fs::is_directory(file, ec)) file /= "index.html";
  const fs::path real = fs::canonical(file, ec);  // follows symlinks: they must stay inside
  if (ec || !fs::is_regular_file(real, ec)) return std::nullopt;
  const auto [root_end, unused] = std::mismatch(root.begin(), root.end(), real.begin(), real.end());
  (void)unused;
  if (root_end != root.end()) return std::nullopt;
  return real;
}

Response serveStatic(const std::filesystem::path& web_root, const std::string& url_path) {
  const auto file = resolveStatic(web_root, url_path);
  if (!file) return {404, "application/json", errorBody("not_found", "no file " + url_path)};
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  if (!in && !in.eof())
    return {500, "application/json", errorBody("internal", "cannot read " + url_path)};
  return {200, mimeType(*file), body.str()};
}

Response builtinIndexPage() {
  return {200, "text/html; charset=utf-8",
          "<!doctype html><html><head><meta charset=\"utf-8\"><title>actpermoma</title></head>"
          "<body><h1>actpermoma planning server</h1>"
          "<p>The browser UI is not installed (start with <code>--web DIR</code> to serve it). "
          "The REST API is described in <a href=\"/api/openapi.json\">/api/openapi.json</a>; "
          "<a href=\"/api/health\">/api/health</a> says the server is up.</p>"
          "<p>An episode from a shell (ids go on across restarts: use the ones the server "
          "returns):</p><pre>"
          "curl $URL/api/defaults\n"
          "curl $URL/api/scenes --json '{\"kind\": \"complex\", \"seed\": 7}'\n"
          "curl $URL/api/episodes --json '{\"scene_id\": \"scene-1\", \"policy\": "
          "\"actpermoma\"}'\n"
          "curl $URL/api/episodes/episode-1\n"
          "curl -o overview.png $URL/api/episodes/episode-1/render/overview.png\n"
          "curl -X POST $URL/api/stop</pre></body></html>"};
}

}  // namespace apm::server
