#pragma once
// One optional observer carries progress, cancellation and the budgets
// (STYLE.md rule 8). The engine never prints.

#include <atomic>
#include <chrono>
#include <csignal>
#include <limits>
#include <string>

namespace ipack::engine {

struct State;

/// A snapshot of solver progress.
struct Progress {
  std::string stage;       ///< what reports: "growth", "compaction", "hole filling", "relaxation", "replacement", ...
  std::string within;      ///< the driver's stage it runs in (Observer::stage()): "regrow" for a regrow round's growth
  int round = 0;           ///< the round of a stage run in rounds (regrow), from 1; 0 outside rounds
  double barrier = 0.0;    ///< growth: the current scale barrier; 0 for stages without barriers
  int iteration = 0;       ///< growth: iteration within the barrier; other stages: their round, step or attempt
  int full_size = 0;       ///< objects at scale 1
  int objects = 0;         ///< objects placed (any scale)
  int requested = 0;       ///< copies asked for in all, those that cannot fit included (Problem::requested)
  double coverage = 0.0;   ///< Σ s³·V(object) / V(container)
  double seconds = 0.0;    ///< since the run started
  std::string detail;      ///< where the iteration's time went, for --verbose
};

/// Why should_stop() turned true (the first reason that held).
enum class StopReason { kNone, kCancelled, kTimeLimit, kWorkLimit };

/// A stage's share of the budgets left: it may run until the clock reads
/// `seconds` and the work counter reads `work` (see Observer::share_of_rest).
struct StageBudget {
  double seconds = std::numeric_limits<double>::infinity();
  long long work = std::numeric_limits<long long>::max();
};

class Observer {
 public:
  using Clock = std::chrono::steady_clock;
  virtual ~Observer() = default;
  /// Called at safe points; default does nothing.
  virtual void on_progress(const Progress&) {}
  /// A free-form note ("dropped 3 objects below full size").
  virtual void on_message(const std::string&) {}
  /// A driver stage begins (enter_stage); default does nothing.
  virtual void on_stage(const std::string&) {}

  /// What the engine calls with its progress: notes when the objects at
  /// full size reach a new high (gain_seconds), then on_progress.
  void progress(const Progress& p) {
    if (p.full_size > most_full_size_) {
      most_full_size_ = p.full_size;
      gain_seconds_ = seconds();
      gain_work_ = work();
    }
    on_progress(p);
  }
  /// Starts watching for gains afresh (a restart's run): the high is 0 and
  /// the last gain now.
  void watch_gains() {
    most_full_size_ = 0;
    gain_seconds_ = seconds();
    gain_work_ = work();
  }
  /// Clock and work counter when the full-size count last reached a new high.
  double gain_seconds() const { return gain_seconds_; }
  long long gain_work() const { return gain_work_; }

  /// The driver calls this as each of its stages begins; every Progress
  /// reported until the next call carries `name` as its `within`.
  void enter_stage(const std::string& name) {
    stage_ = name;
    round_ = 0;
    on_stage(name);
  }
  /// The driver's stage now running ("" before the first).
  const std::string& stage() const { return stage_; }
  /// A stage run in rounds (regrow) numbers them from 1; enter_stage resets it to 0.
  void set_round(int round) { round_ = round; }
  int round() const { return round_; }

  /// Checkpoints: when this returns true, the driver certifies the
  /// full-size objects at the end of each stage (when they changed) and
  /// hands them to on_checkpoint, so that a run killed later still leaves
  /// a certified layout behind. Off by default (certifying costs time).
  virtual bool wants_checkpoints() const { return false; }
  /// A certified state: full-size objects only (scale 1), certified exactly
  /// as the layout file will define it.
  virtual void on_checkpoint(const State&) {}

  /// Stop at the next safe point: a cancel, the time limit or the work limit.
  /// The work limit is met only where work is counted (add_work), at points
  /// whose order does not depend on threads or the clock, so a run under a
  /// work limit alone is reproducible.
  bool should_stop() const { return stop_reason() != StopReason::kNone; }
  /// Stop inside a step: a cancel or the time limit only (the work counter
  /// does not change within a step, so its limit is for the step's callers).
  bool interrupted() const {
    const StopReason r = stop_reason();
    return r == StopReason::kCancelled || r == StopReason::kTimeLimit;
  }
  StopReason stop_reason() const {
    if (cancelled_.load(std::memory_order_relaxed) || (flag_ && *flag_ != 0)) return StopReason::kCancelled;
    if (time_limit_seconds_ > 0 && seconds() >= time_limit_seconds_) return StopReason::kTimeLimit;
    if (work_limit_ > 0 && work_.load(std::memory_order_relaxed) >= work_limit_) return StopReason::kWorkLimit;
    return StopReason::kNone;
  }
  void cancel() { cancelled_.store(true); }
  /// Also cancelled while *flag != 0: for a signal handler, which may only
  /// store to a volatile sig_atomic_t. The flag must outlive the observer's use.
  void watch_flag(const volatile std::sig_atomic_t* flag) { flag_ = flag; }

  void set_time_limit(double seconds) { time_limit_seconds_ = seconds; }
  bool has_time_limit() const { return time_limit_seconds_ > 0; }
  /// Seconds since the start at which should_stop() turns true (0: no limit).
  double time_limit() const { return time_limit_seconds_; }
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  /// Work units after which should_stop() turns true (0: no limit).
  void set_work_limit(long long units) { work_limit_ = units; }
  bool has_work_limit() const { return work_limit_ > 0; }
  long long work_limit() const { return work_limit_; }
  /// Counts work done. Call only where the count cannot depend on thread
  /// scheduling (outside parallel regions, or a fixed amount per region).
  void add_work(long long units) { work_.fetch_add(units, std::memory_order_relaxed); }
  long long work() const { return work_.load(std::memory_order_relaxed); }

  /// A time or work limit is set: stages that would otherwise stop after a
  /// fixed number of fruitless rounds go on while budget is left.
  bool has_budget() const { return has_time_limit() || has_work_limit(); }
  /// `share` of each budget left now (no limit: unbounded in that budget).
  StageBudget share_of_rest(double share) const {
    StageBudget b;
    if (has_time_limit()) b.seconds = seconds() + share * (time_limit_seconds_ - seconds());
    if (has_work_limit()) b.work = work() + static_cast<long long>(share * static_cast<double>(work_limit_ - work()));
    return b;
  }
  /// The stage's share is used up (in time or in work).
  bool exhausted(const StageBudget& b) const { return seconds() >= b.seconds || work() >= b.work; }

 private:
  Clock::time_point start_ = Clock::now();
  double time_limit_seconds_ = 0.0;
  long long work_limit_ = 0;
  std::atomic<long long> work_{0};
  std::atomic<bool> cancelled_{false};
  const volatile std::sig_atomic_t* flag_ = nullptr;
  std::string stage_;
  int round_ = 0;
  int most_full_size_ = 0;
  double gain_seconds_ = 0.0;
  long long gain_work_ = 0;
};

/// Names for reports: "cancelled", "time-limit", "work-limit"; "" for none.
inline const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::kCancelled: return "cancelled";
    case StopReason::kTimeLimit: return "time-limit";
    case StopReason::kWorkLimit: return "work-limit";
    case StopReason::kNone: return "";
  }
  return "";
}

}  // namespace ipack::engine
