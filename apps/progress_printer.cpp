#include "apps/progress_printer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace ipack::apps {

namespace {

// What a stage's `iteration` counts.
const char* counter_of(const std::string& stage) {
  if (stage == "hole filling" || stage == "replacement") return "round";
  if (stage == "compaction" || stage == "enlargement") return "step";
  if (stage == "relaxation") return "attempt";
  if (stage == "swapping") return "group";
  return "";
}

std::string format(const char* spec, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, value);
  return buf;
}

}  // namespace

std::string progress_label(const engine::Progress& p) {
  // The driver's stage, when the reporting step runs inside another one.
  std::string where;
  if (!p.within.empty() && p.within != p.stage && p.stage != "done" &&
      !(p.stage == "growth" && p.within == "continuous growth"))
    where = p.within;
  std::string what = p.stage;
  if (p.round > 0) {
    if (where.empty()) what += " round " + std::to_string(p.round);  // the stage reports its own round's steps
    else where += " round " + std::to_string(p.round);
  }
  if (p.barrier > 0.0) what += " barrier " + format("%.2f", p.barrier);
  const std::string counter = p.barrier > 0.0 ? "iter" : counter_of(p.stage);
  if (!counter.empty() && p.iteration > 0) what += " " + counter + " " + std::to_string(p.iteration);
  return where.empty() ? what : where + ": " + what;
}

ProgressPrinter::ProgressPrinter(bool quiet, bool verbose) : quiet_(quiet), verbose_(verbose) {
  if (!quiet_) heartbeat_ = std::thread([this] { heartbeat(); });
}

ProgressPrinter::~ProgressPrinter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  wake_.notify_all();
  if (heartbeat_.joinable()) heartbeat_.join();
}

std::string ProgressPrinter::clock() const {
  char text[96];
  int n = std::snprintf(text, sizeof text, "[%7.1f s", seconds());
  if (has_time_limit())
    n += std::snprintf(text + n, sizeof text - std::size_t(n), ", %4.0f s left", std::max(0.0, time_limit() - seconds()));
  if (has_work_limit())
    n += std::snprintf(text + n, sizeof text - std::size_t(n), ", work %3.0f %% of the limit",
                       100.0 * double(work()) / double(work_limit()));
  std::snprintf(text + n, sizeof text - std::size_t(n), "]");
  return text;
}

void ProgressPrinter::print_line(const std::string& line, bool clocked) {
  std::fprintf(stderr, "%s\n", line.c_str());
  if (clocked) last_clock_line_ = seconds();
}

void ProgressPrinter::on_progress(const engine::Progress& p) {
  if (quiet_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string label = progress_label(p);
  char counts[160];
  std::snprintf(counts, sizeof counts, "  full size %4d/%-4d (%d in play)  coverage %6.2f %%", p.full_size, p.requested,
                p.objects, 100.0 * p.coverage);
  print_line(clock() + " " + label + std::string(label.size() < 44 ? 44 - label.size() : 0, ' ') + counts, true);
  if (verbose_ && !p.detail.empty()) print_line("           " + p.detail, false);
  last_label_ = label;
}

void ProgressPrinter::on_message(const std::string& m) {
  if (quiet_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  print_line(m, false);
}

void ProgressPrinter::on_stage(const std::string& name) {
  if (quiet_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  stage_name_ = name;
  last_label_.clear();
}

void ProgressPrinter::heartbeat() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!done_) {
    wake_.wait_for(lock, std::chrono::milliseconds(200));
    if (done_ || stage_name_.empty()) continue;
    const double silent = seconds() - last_clock_line_;
    if (silent < kHeartbeatSeconds) continue;
    std::string line = clock() + " " + stage_name_ + ": still working, " + format("%.0f", silent) + " s since the last clocked line";
    if (!last_label_.empty()) line += " (" + last_label_ + ")";
    print_line(line, true);
  }
}

}  // namespace ipack::apps
