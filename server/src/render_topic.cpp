#include "apm/server/render_topic.hpp"

#include <algorithm>
#include <charconv>

#include "apm/server/step_renderer.hpp"
#include "apm/server/utf8.hpp"

namespace apm::server {
namespace {

constexpr const char* kPrefix = "render:";
constexpr std::size_t kMaxIdChars = 128;

bool isIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
         c == '_' || c == '.';
}

bool parseInt(const std::string& s, int& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

std::optional<RenderTopic> fail(std::string* why, const std::string& what) {
  if (why) *why = what;
  return std::nullopt;
}

}  // namespace

std::optional<RenderTopic> parseRenderTopic(const std::string& topic, std::string* why) {
  if (topic.rfind(kPrefix, 0) != 0) return fail(why, "not a render topic");
  std::vector<std::string> parts;
  for (std::size_t i = std::string(kPrefix).size();;) {
    const std::size_t colon = topic.find(':', i);
    parts.push_back(topic.substr(i, colon == std::string::npos ? std::string::npos : colon - i));
    if (colon == std::string::npos) break;
    i = colon + 1;
  }
  const std::string form = "'render:<episode id>:<view>[:<w>x<h>]'";
  if (parts.size() < 2 || parts.size() > 3) return fail(why, "a render topic is " + form);
  RenderTopic t{parts[0], parts[1], RenderSizeLimits::kDefaultWidth, RenderSizeLimits::kDefaultHeight};
  if (t.episode_id.empty() || t.episode_id.size() > kMaxIdChars ||
      !std::all_of(t.episode_id.begin(), t.episode_id.end(), isIdChar))
    return fail(why, "the episode id of a render topic must be 1 to 128 letters, digits, '-', '_' or '.'");
  const auto& views = renderViews();
  if (std::find(views.begin(), views.end(), t.view) == views.end())
    return fail(why, "unknown view '" + echoText(t.view, 32) + "' (overview, tsdf, ig, paths, depth)");
  if (parts.size() == 3) {
    const std::size_t x = parts[2].find('x');
    using L = RenderSizeLimits;
    if (x == std::string::npos || !parseInt(parts[2].substr(0, x), t.width_px) ||
        !parseInt(parts[2].substr(x + 1), t.height_px) || t.width_px < L::kMinWidth ||
        t.width_px > L::kMaxWidth || t.height_px < L::kMinHeight || t.height_px > L::kMaxHeight)
      return fail(why, "a render topic's size is <w>x<h> within 16x16 .. 1920x1080");
  }
  return t;
}

}  // namespace apm::server
