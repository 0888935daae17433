#pragma once
// One optional observer carries progress, cancellation and the time budget
// (STYLE.md rule 8). The engine never prints.

#include <atomic>
#include <chrono>
#include <string>

namespace ipack::engine {

/// A snapshot of solver progress.
struct Progress {
  std::string stage;       ///< e.g. "growth"
  double barrier = 0.0;    ///< current scale barrier (growth)
  int iteration = 0;       ///< iteration within the barrier
  int full_size = 0;       ///< objects at scale 1
  int objects = 0;         ///< objects placed (any scale)
  double coverage = 0.0;   ///< Σ s³·V(object) / V(container)
  double seconds = 0.0;    ///< since the run started
  std::string detail;      ///< where the iteration's time went, for --verbose
};

class Observer {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~Observer() = default;
  /// Called at safe points; default does nothing.
  virtual void on_progress(const Progress&) {}
  /// A free-form note ("dropped 3 objects below full size").
  virtual void on_message(const std::string&) {}

  /// Stop at the next safe point: a time budget or an external request.
  bool should_stop() const {
    if (cancelled_.load(std::memory_order_relaxed)) return true;
    return time_limit_seconds_ > 0 && seconds() >= time_limit_seconds_;
  }
  void cancel() { cancelled_.store(true); }
  void set_time_limit(double seconds) { time_limit_seconds_ = seconds; }
  bool has_time_limit() const { return time_limit_seconds_ > 0; }
  /// Seconds since the start at which should_stop() turns true (0: no limit).
  double time_limit() const { return time_limit_seconds_; }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_ = Clock::now();
  double time_limit_seconds_ = 0.0;
  std::atomic<bool> cancelled_{false};
};

}  // namespace ipack::engine
