#pragma once
// Counts TBB worker threads that take work from the calling thread's arena
// (the implicit, default one) while the counter lives: a call that keeps all
// its parallel loops inside its own task_arena leaves the count at zero.

#include <tbb/task_scheduler_observer.h>

#include <atomic>

namespace ipack::test {

class DefaultArenaWorkers : public tbb::task_scheduler_observer {
 public:
  DefaultArenaWorkers() { observe(true); }
  ~DefaultArenaWorkers() override { observe(false); }
  void on_scheduler_entry(bool is_worker) override {
    if (is_worker) entries_.fetch_add(1);
  }
  /// Worker entries seen so far.
  int entries() const { return entries_.load(); }

 private:
  std::atomic<int> entries_{0};
};

}  // namespace ipack::test
