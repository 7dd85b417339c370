#pragma once
// The WebSocket topic of an episode's render frames: "render:<episode id>:<view>" or
// "render:<episode id>:<view>:<w>x<h>" (default 640x480), e.g. "render:episode-3:tsdf:320x240".
// A subscriber receives a binary frame (ws_frame.hpp) for each step the episode takes from then on.
#include <optional>
#include <string>

namespace apm::server {

struct RenderTopic {
  std::string episode_id;
  std::string view;
  int width_px = 0;
  int height_px = 0;
};

// Empty for a topic of another form, an unknown view or a size out of RenderSizeLimits; `why`
// then says what is wrong (when it starts with "render:").
[[nodiscard]] std::optional<RenderTopic> parseRenderTopic(const std::string& topic, std::string* why = nullptr);

}  // namespace apm::server
