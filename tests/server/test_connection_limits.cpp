// The pieces that bound what connections hold, on their own: the slot counts (HTTP, WebSockets
// in all and per Origin) and the watch over connections still sending their headers.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "../../server/src/connection_slots.hpp"
#include "../../server/src/header_watch.hpp"

namespace apm::server {
namespace {

TEST(ConnectionSlots, EachKindHasItsOwnCapAndASlotCountsWhileItLives) {
  ConnectionSlots slots({/*http=*/2, /*websockets=*/3, /*websockets_per_origin=*/2});
  std::vector<ConnectionSlots::Slot> held;
  for (int i = 0; i < 2; ++i) held.push_back(*slots.http());
  EXPECT_FALSE(slots.http().has_value());
  EXPECT_TRUE(slots.http(/*past_cap=*/true).has_value());  // counted, then given back at once
  EXPECT_EQ(slots.httpOpen(), 2);
  std::string why;
  auto a = slots.webSocket("http://a", &why);
  auto b = slots.webSocket("http://a", &why);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(slots.webSocket("http://a", &why).has_value());  // per Origin
  EXPECT_NE(why.find("http://a"), std::string::npos) << why;
  auto c = slots.webSocket("", &why);
  ASSERT_TRUE(c);
  EXPECT_FALSE(slots.webSocket("http://b", &why).has_value());  // in all
  EXPECT_NE(why.find("3 WebSockets"), std::string::npos) << why;
  EXPECT_EQ(slots.webSocketsOpen(), 3);
  EXPECT_EQ(slots.httpOpen(), 2);  // the kinds do not crowd each other out
  a.reset();
  EXPECT_EQ(slots.webSocketsOpen(), 2);
  EXPECT_TRUE(slots.webSocket("http://a", &why).has_value());
  held.clear();
  EXPECT_EQ(slots.httpOpen(), 0);
  ConnectionSlots::Slot moved = std::move(*c);  // a moved slot is counted once
  c.reset();
  EXPECT_EQ(slots.webSocketsOpen(), 2);
}

TEST(HeaderWatch, DropsTheOldestWaitingPastTheGraceOnly) {
  HeaderWatch watch;
  std::vector<int> dropped;
  const auto first = watch.begin([&dropped] { dropped.push_back(1); });
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  (void)watch.begin([&dropped] { dropped.push_back(2); });
  EXPECT_FALSE(watch.dropOldest(std::chrono::seconds(10)));  // none waited that long
  EXPECT_TRUE(watch.dropOldest(std::chrono::milliseconds(20)));
  EXPECT_EQ(dropped, std::vector<int>{1});
  watch.end(first);  // already dropped: nothing happens
  EXPECT_EQ(watch.waiting(), 1U);
  EXPECT_FALSE(watch.dropOldest(std::chrono::milliseconds(20)));  // the second is too fresh
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const auto third = watch.begin([&dropped] { dropped.push_back(3); });
  EXPECT_TRUE(watch.dropOldest(std::chrono::milliseconds(20)));
  EXPECT_EQ(dropped, (std::vector<int>{1, 2}));
  watch.end(third);  // got its headers: no longer droppable
  EXPECT_EQ(watch.waiting(), 0U);
  EXPECT_FALSE(watch.dropOldest(std::chrono::milliseconds(0)));
}

TEST(HeaderWatch, ClearDestroysTheDropsAtOnceAndLaterEndsDoNothing) {
  HeaderWatch watch;
  auto held = std::make_shared<int>(0);  // stands in for the executor a drop carries
  const auto ticket = watch.begin([held] { ++*held; });
  EXPECT_EQ(held.use_count(), 2);
  watch.clear();
  EXPECT_EQ(held.use_count(), 1);  // gone now, not when the watch is
  EXPECT_EQ(watch.waiting(), 0U);
  watch.end(ticket);
  EXPECT_FALSE(watch.dropOldest(std::chrono::milliseconds(0)));
  EXPECT_EQ(*held, 0);
}

}  // namespace
}  // namespace apm::server
