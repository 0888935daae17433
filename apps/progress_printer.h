#pragma once
// Progress of long runs on stderr: one line per growth iteration or stage
// step, with the time left under a time limit, and a line at least every
// kHeartbeatSeconds while a step is under way (a relaxation attempt or the
// exact certificate can take longer than that without reporting).

#include "engine/observer.h"

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace ipack::apps {

/// Longest silence on stderr while a run goes on.
inline constexpr double kHeartbeatSeconds = 2.0;

/// The words of a progress line after its clock: what reports and where,
/// e.g. "regrow round 3: growth barrier 1.00 iter 2", "hole filling round 4",
/// "hole filling: compaction step 3", "relaxation attempt 7", "swapping round 2 group 3".
std::string progress_label(const engine::Progress& p);

class ProgressPrinter : public engine::Observer {
 public:
  /// @param quiet   print nothing (and start no heartbeat)
  /// @param verbose also print where each iteration's time went
  explicit ProgressPrinter(bool quiet, bool verbose = false);
  ~ProgressPrinter() override;
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;

  void on_progress(const engine::Progress& p) override;
  void on_message(const std::string& m) override;
  void on_stage(const std::string& name) override;

 private:
  // "[  12.3 s, 107.7 s left]": the clock, and what is left of a time or work limit.
  std::string clock() const;
  // Holds mutex_. Only clocked lines restart the heartbeat's silence: a log
  // reader needs a clock at least every kHeartbeatSeconds, and a warning or
  // message in between carries none.
  void print_line(const std::string& line, bool clocked);
  void heartbeat();

  bool quiet_;
  bool verbose_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  double last_clock_line_ = 0.0;  // observer clock of the last clocked line printed
  std::string stage_name_;   // the driver's stage under way (on_stage), for the heartbeat
  std::string last_label_;   // the last progress line's label in that stage
  std::thread heartbeat_;
};

}  // namespace ipack::apps
