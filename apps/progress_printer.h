#pragma once
// Progress of long runs on stderr: one line per growth iteration.

#include "engine/observer.h"

#include <cstdio>

namespace ipack::apps {

class ProgressPrinter : public engine::Observer {
 public:
  explicit ProgressPrinter(bool quiet, bool verbose = false) : quiet_(quiet), verbose_(verbose) {}
  void on_progress(const engine::Progress& p) override {
    if (quiet_) return;
    std::fprintf(stderr, "[%7.1f s] %-18s barrier %.2f  iter %2d  full size %4d/%-4d  coverage %6.2f %%\n", p.seconds,
                 p.stage.c_str(), p.barrier, p.iteration, p.full_size, p.objects, 100.0 * p.coverage);
    if (verbose_ && !p.detail.empty()) std::fprintf(stderr, "           %s\n", p.detail.c_str());
  }
  void on_message(const std::string& m) override {
    if (!quiet_) std::fprintf(stderr, "%s\n", m.c_str());
  }

 private:
  bool quiet_;
  bool verbose_;
};

}  // namespace ipack::apps
