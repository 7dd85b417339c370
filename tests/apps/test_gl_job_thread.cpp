// The thread the simulator's renderers draw on: its state is made, used and destroyed on the one
// thread; jobs run there one at a time in the order they came; one job more than max_pending is
// 503 naming the owner; a job's exception reaches its caller; destruction refuses the jobs still
// waiting (503) and lets the running one end; a state that cannot be made fails the constructor.
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../../apps/src/gl_job_thread.hpp"
#include "apm/server/api_error.hpp"

namespace apm::app {
namespace {

// Waits (up to 10 s) until the thread counts `n` jobs queued or running; false if it never does
// (the test fails but still releases and joins its threads).
bool waitForPending(const GlJobThread& t, std::size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (t.pending() != n) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

// A job (run once) that holds the thread until release(); waitUntilRunning() returns once the
// thread has taken it from the queue.
struct Gate {
  std::promise<void> running;
  std::promise<void> open;
  std::shared_future<void> opened = open.get_future().share();
  std::function<void()> job() {
    return [this] {
      running.set_value();
      opened.wait();
    };
  }
  bool waitUntilRunning() {
    return running.get_future().wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  }
  void release() { open.set_value(); }
};

GlJobThread threadWith(std::size_t max_pending) {
  return GlJobThread({max_pending, "painter", "paintings"}, [] {}, [] {});
}

TEST(GlJobThread, StateIsMadeUsedAndDestroyedOnOneThreadAndJobsRunInTheirOrder) {
  std::mutex m;
  std::vector<int> order;
  std::vector<std::thread::id> ran_on;
  std::thread::id made_on;
  std::thread::id destroyed_on;
  Gate gate;
  std::thread::id thread_id;
  {
    GlJobThread t({8, "painter", "paintings"}, [&] { made_on = std::this_thread::get_id(); },
                  [&] { destroyed_on = std::this_thread::get_id(); });
    thread_id = t.stats().thread;
    const auto job = [&](int k) {
      return [&, k] {
        std::lock_guard lock(m);
        order.push_back(k);
        ran_on.push_back(std::this_thread::get_id());
      };
    };
    std::thread first([&] { t.run(gate.job()); });
    EXPECT_TRUE(gate.waitUntilRunning());
    std::vector<std::thread> callers;
    for (int k = 0; k < 4; ++k) {  // queued one after another behind the gate
      callers.emplace_back([&, k] { t.run(job(k)); });
      EXPECT_TRUE(waitForPending(t, std::size_t(k) + 2));
    }
    gate.release();
    first.join();
    for (auto& c : callers) c.join();
    const GlJobThreadStats s = t.stats();
    EXPECT_EQ(s.pending, 0u);
    EXPECT_EQ(s.finished, 5u);
    EXPECT_EQ(s.refused, 0u);
  }
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_NE(thread_id, std::this_thread::get_id());
  EXPECT_EQ(made_on, thread_id);
  EXPECT_EQ(destroyed_on, thread_id);
  for (const auto& id : ran_on) EXPECT_EQ(id, thread_id);
}

TEST(GlJobThread, OneJobMoreThanMaxPendingIs503NamingTheOwner) {
  GlJobThread t = threadWith(2);
  Gate gate;
  std::thread running([&] { t.run(gate.job()); });
  EXPECT_TRUE(gate.waitUntilRunning());
  std::thread waiting([&] { t.run([] {}); });
  EXPECT_TRUE(waitForPending(t, 2));
  try {
    t.run([] { ADD_FAILURE() << "a refused job ran"; });
    ADD_FAILURE() << "not refused";
  } catch (const server::ApiError& e) {
    EXPECT_EQ(e.status(), 503);
    EXPECT_EQ(e.code(), "unavailable");
    EXPECT_EQ(std::string(e.what()), "painter busy: 2 paintings under way; try again");
  }
  gate.release();
  running.join();
  waiting.join();
  EXPECT_EQ(t.stats().refused, 1u);
  EXPECT_EQ(t.stats().finished, 2u);
  t.run([] {});  // room again
}

TEST(GlJobThread, AJobsExceptionReachesItsCallerAndTheThreadGoesOn) {
  GlJobThread t = threadWith(1);
  EXPECT_THROW(t.run([] { throw std::out_of_range("step 9"); }), std::out_of_range);
  try {
    t.run([] { throw server::ApiError(422, "out_of_range", "no such step", "step"); });
    ADD_FAILURE() << "no error";
  } catch (const server::ApiError& e) {
    EXPECT_EQ(e.status(), 422);
    EXPECT_EQ(e.field(), "step");
  }
  int answer = 0;
  t.run([&] { answer = 42; });
  EXPECT_EQ(answer, 42);
  EXPECT_EQ(t.stats().finished, 3u);
  EXPECT_EQ(t.pending(), 0u);
}

TEST(GlJobThread, DestructionRefusesWaitingJobsAndLetsTheRunningOneEnd) {
  auto t = std::make_unique<GlJobThread>(GlJobThreadConfig{4, "painter", "paintings"}, [] {}, [] {});
  Gate gate;
  bool first_ran = false;
  bool waiting_ran = false;
  std::thread running([&] {
    t->run(gate.job());
    first_ran = true;
  });
  EXPECT_TRUE(gate.waitUntilRunning());
  std::promise<std::string> refusal;
  std::thread waiting([&] {
    try {
      t->run([&] { waiting_ran = true; });
      refusal.set_value("ran");
    } catch (const server::ApiError& e) {
      refusal.set_value(std::to_string(e.status()) + " " + e.what());
    }
  });
  EXPECT_TRUE(waitForPending(*t, 2));
  std::future<std::string> refused = refusal.get_future();
  std::thread destroyer([&] { t.reset(); });  // blocks in join until the gate opens
  // The waiting job is refused while the running one still holds the thread.
  const bool refused_before_the_end = refused.wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  gate.release();
  destroyer.join();
  running.join();
  waiting.join();
  EXPECT_TRUE(refused_before_the_end);
  EXPECT_EQ(refused.get(), "503 the painter is shutting down");
  EXPECT_TRUE(first_ran);
  EXPECT_FALSE(waiting_ran);
}

TEST(GlJobThread, AStateThatCannotBeMadeFailsTheConstructor) {
  bool destroyed = false;
  EXPECT_THROW(GlJobThread({1, "painter", "paintings"}, [] { throw std::runtime_error("no OSMesa context"); },
                           [&] { destroyed = true; }),
               std::runtime_error);
  EXPECT_FALSE(destroyed);  // nothing was made, so nothing is destroyed
  EXPECT_THROW(GlJobThread({0, "painter", "paintings"}, [] {}, [] {}), std::invalid_argument);
  EXPECT_THROW(GlJobThread({1, "painter", "paintings"}, nullptr, [] {}), std::invalid_argument);
}

}  // namespace
}  // namespace apm::app
