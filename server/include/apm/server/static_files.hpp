#pragma once
// Serves the web UI's files from one folder: MIME type by extension, "/" as index.html, and no
// way out of the folder (".." segments, symlinks pointing elsewhere and absolute paths are 404).
#include <filesystem>
#include <optional>
#include <string>

#include "apm/server/router.hpp"

namespace apm::server {

// "text/html; charset=utf-8", "application/javascript", ... ; "application/octet-stream" else.
[[nodiscard]] std::string mimeType(const std::filesystem::path& file);

// The file under web_root that url_path names, or nullopt (not there, a folder without an
// index, or outside web_root).
[[nodiscard]] std::optional<std::filesystem::path> resolveStatic(
    const std::filesystem::path& web_root, const std::string& url_path);

// 200 with the file, or a JSON 404.
[[nodiscard]] Response serveStatic(const std::filesystem::path& web_root,
                                   const std::string& url_path);

// Until the UI exists: a page that says what this is and links the API document.
[[nodiscard]] Response builtinIndexPage();

}  // namespace apm::server
