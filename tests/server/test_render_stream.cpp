// Render frames over the WebSocket: a subscriber of "render:<id>:<view>[:<w>x<h>]" gets one
// binary frame per step, drawn off the planner's thread; a slow renderer skips steps (latest
// wins) and never slows the episode.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "apm/server/http_server.hpp"
#include "apm/server/render_streamer.hpp"
#include "apm/server/render_topic.hpp"
#include "apm/server/ws_frame.hpp"
#include "fake_backends.hpp"
#include "http_client.hpp"
#include "ws_client.hpp"

namespace apm::server {
namespace {

// Answers with bytes naming what it drew, after `delay_ms`.
struct NamingRenderer final : StepRenderer {
  std::atomic<int> delay_ms{0};
  std::atomic<int> calls{0};
  std::vector<std::uint8_t> renderPng(const RenderInput& in) override {
    checkRenderInput(in);
    ++calls;
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms.load()));
    const std::string s = in.episode_id + " " + in.view + " " + std::to_string(in.step) + " " +
                          std::to_string(in.width_px) + "x" + std::to_string(in.height_px);
    return {s.begin(), s.end()};
  }
  StepSurface surface(const StepInput& in) override {  // not streamed
    checkStepInput(in);
    return {};
  }
};

struct StreamServer {
  StreamServer()
      : hub(std::make_shared<WsHub>()),
        renderer(std::make_shared<NamingRenderer>()),
        streamer(std::make_shared<RenderStreamer>(hub, renderer)),
        context(contextWith(streamer)),
        http(config(), makeApiRouter(context), hub) {
    streamer->setEpisodes(context.episodes);
    http.start();
  }
  ApiContext contextWith(const std::shared_ptr<RenderStreamer>& s) {
    EpisodeManagerConfig c;
    c.listeners = {hub, s};
    return test::testContext(10000, /*steps=*/1000, /*step_ms=*/1, c);
  }
  static ServerConfig config() {
    ServerConfig c;
    c.port = 0;
    return c;
  }
  std::string manualEpisode() {
    const auto r = test::request(http.port(), "POST", "/api/episodes",
                                 R"({"scene": {"kind": "simple", "seed": 1}, "manual": true})");
    return nlohmann::json::parse(r.body)["id"];
  }
  int step(const std::string& id) {
    return test::request(http.port(), "POST", "/api/episodes/" + id + "/step").status;
  }
  std::shared_ptr<WsHub> hub;
  std::shared_ptr<NamingRenderer> renderer;
  std::shared_ptr<RenderStreamer> streamer;
  ApiContext context;
  HttpServer http;
};

TEST(RenderTopic, ParsesIdViewAndSizeAndNamesWhatIsWrong) {
  const auto t = parseRenderTopic("render:episode-3:tsdf:320x240");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->episode_id, "episode-3");
  EXPECT_EQ(t->view, "tsdf");
  EXPECT_EQ(t->width_px, 320);
  EXPECT_EQ(t->height_px, 240);
  EXPECT_EQ(parseRenderTopic("render:episode-3:depth")->width_px, 640);
  std::string why;
  EXPECT_FALSE(parseRenderTopic("render:episode-3:colour", &why));
  EXPECT_NE(why.find("unknown view"), std::string::npos);
  EXPECT_FALSE(parseRenderTopic("render:episode-3:ig:5000x10", &why));
  EXPECT_NE(why.find("size"), std::string::npos);
  EXPECT_FALSE(parseRenderTopic("render:episode-3:ig:32x", &why));
  EXPECT_FALSE(parseRenderTopic("render::ig", &why));
  EXPECT_FALSE(parseRenderTopic("render:a:b:c:d", &why));
  EXPECT_FALSE(parseRenderTopic("episode:episode-3"));
  EXPECT_TRUE(WsHub::topicError("render:episode-3:paths").empty());
  EXPECT_FALSE(WsHub::topicError("render:episode-3:nope").empty());
}

TEST(RenderStream, ASubscriberGetsABinaryFrameOfEachStep) {
  StreamServer s;
  const std::string id = s.manualEpisode();
  test::WsClient ws(s.http.port());
  ws.send({{"op", "subscribe"}, {"topic", "render:" + id + ":overview:320x240"}});
  ASSERT_EQ(ws.read().json()["type"], "subscribed");
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(s.step(id), 200);
    const auto m = ws.read();
    ASSERT_TRUE(m.ok) << m.error;
    ASSERT_TRUE(m.binary);
    const auto frame = parseBinaryFrame(m.data);
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->header["type"], "render");
    EXPECT_EQ(frame->header["episode"], id);
    EXPECT_EQ(frame->header["step"], k);
    EXPECT_EQ(frame->header["mime"], "image/png");
    EXPECT_EQ(std::string(frame->payload), id + " overview " + std::to_string(k) + " 320x240");
  }
  // Nobody watches another view: nothing is drawn for it.
  EXPECT_EQ(s.renderer->calls.load(), 3);
}

TEST(RenderStream, ASubscriberArrivingMidEpisodeFirstGetsTheCurrentStep) {
  StreamServer s;
  const std::string id = s.manualEpisode();
  for (int k = 0; k < 4; ++k) ASSERT_EQ(s.step(id), 200);
  test::WsClient ws(s.http.port());
  ws.send({{"op", "subscribe"}, {"topic", "render:" + id + ":paths"}});
  // The frame may come before or after the confirmation.
  int frame_step = -1;
  for (int i = 0; i < 2; ++i) {
    const auto m = ws.read();
    ASSERT_TRUE(m.ok) << m.error;
    if (m.binary) frame_step = parseBinaryFrame(m.data)->header["step"];
  }
  EXPECT_EQ(frame_step, 3);
  // Nothing for an episode that has no step yet, or that does not exist.
  const std::string fresh = s.manualEpisode();
  ws.send({{"op", "subscribe"}, {"topic", "render:" + fresh + ":paths"}});
  ws.send({{"op", "subscribe"}, {"topic", "render:episode-99:paths"}});
  EXPECT_EQ(ws.read().json()["type"], "subscribed");
  EXPECT_EQ(ws.read().json()["type"], "subscribed");
  EXPECT_EQ(s.renderer->calls.load(), 1);
}

TEST(RenderStream, ASlowRendererSkipsStepsAndNeverSlowsTheEpisode) {
  StreamServer s;
  s.renderer->delay_ms = 150;
  const std::string id = s.manualEpisode();
  test::WsClient ws(s.http.port());
  ws.send({{"op", "subscribe"}, {"topic", "render:" + id + ":depth"}});
  ASSERT_EQ(ws.read().json()["type"], "subscribed");
  for (int k = 0; k < 10; ++k) ASSERT_EQ(s.step(id), 200);
  int last = -1;
  for (int guard = 0; guard < 20 && last != 9; ++guard) {
    const auto m = ws.read(std::chrono::seconds(5));
    ASSERT_TRUE(m.ok) << m.error;
    last = parseBinaryFrame(m.data)->header["step"];
  }
  EXPECT_EQ(last, 9);  // the newest step is always drawn
  // Had the steps waited for their renders (150 ms each), every one would have been drawn.
  const auto stats = s.streamer->stats();
  EXPECT_GT(stats.skipped, 0U);
  EXPECT_LT(stats.rendered, 10U);
}

}  // namespace
}  // namespace apm::server
