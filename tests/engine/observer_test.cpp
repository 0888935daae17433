#include "engine/observer.h"

#include <catch2/catch.hpp>

#include <csignal>

using namespace ipack::engine;

TEST_CASE("the work limit stops at the counted work, not inside a step", "[observer]") {
  Observer observer;
  CHECK_FALSE(observer.has_budget());
  observer.set_work_limit(100);
  CHECK(observer.has_budget());
  observer.add_work(99);
  CHECK_FALSE(observer.should_stop());
  observer.add_work(1);
  CHECK(observer.should_stop());
  CHECK(observer.stop_reason() == StopReason::kWorkLimit);
  // A step under way is not cut short by the work limit: only its callers stop.
  CHECK_FALSE(observer.interrupted());
}

TEST_CASE("a watched flag cancels like cancel()", "[observer]") {
  volatile std::sig_atomic_t flag = 0;
  Observer observer;
  observer.watch_flag(&flag);
  CHECK_FALSE(observer.should_stop());
  flag = SIGINT;
  CHECK(observer.should_stop());
  CHECK(observer.interrupted());
  CHECK(observer.stop_reason() == StopReason::kCancelled);
}

TEST_CASE("a time limit interrupts steps and reports its reason", "[observer]") {
  Observer observer;
  observer.set_time_limit(1e-9);
  CHECK(observer.interrupted());
  CHECK(observer.stop_reason() == StopReason::kTimeLimit);
  observer.cancel();
  CHECK(observer.stop_reason() == StopReason::kCancelled);  // a cancel is reported first
}

TEST_CASE("a stage's share of the work left", "[observer]") {
  Observer observer;
  const StageBudget unbounded = observer.share_of_rest(0.5);
  observer.add_work(1000000);
  CHECK_FALSE(observer.exhausted(unbounded));
  observer.set_work_limit(1000100);
  const StageBudget half = observer.share_of_rest(0.5);  // 50 of the 100 units left
  CHECK(half.work == 1000050);
  observer.add_work(49);
  CHECK_FALSE(observer.exhausted(half));
  observer.add_work(1);
  CHECK(observer.exhausted(half));
  CHECK_FALSE(observer.should_stop());
}

TEST_CASE("observer: a gain is a new high of objects at full size, noted with the clock and the work", "[observer]") {
  Observer observer;
  observer.watch_gains();
  Progress p;
  p.full_size = 3;
  observer.add_work(5);
  observer.progress(p);
  CHECK(observer.gain_work() == 5);
  const double first = observer.gain_seconds();
  // Fewer, or as many: no gain.
  observer.add_work(7);
  p.full_size = 2;
  observer.progress(p);
  p.full_size = 3;
  observer.progress(p);
  CHECK(observer.gain_work() == 5);
  CHECK(observer.gain_seconds() == first);
  p.full_size = 4;
  observer.progress(p);
  CHECK(observer.gain_work() == 12);
  // A new watch (a restart's run) starts from no object.
  observer.watch_gains();
  observer.add_work(1);
  p.full_size = 1;
  observer.progress(p);
  CHECK(observer.gain_work() == 13);
}

TEST_CASE("observer: progress reaches on_progress", "[observer]") {
  struct Seen : Observer {
    int calls = 0;
    void on_progress(const Progress&) override { ++calls; }
  } observer;
  observer.progress(Progress{});
  CHECK(observer.calls == 1);
}
