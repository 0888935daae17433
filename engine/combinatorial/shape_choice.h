#pragma once
// Which shape insertion by relaxation tries next (issue 11, session 14).
// The fixed order before (largest first, the next smaller after a failure,
// back to the largest after every success) spent attempts on a large shape
// that had just failed in the holes left, once per success, however its
// recent attempts had gone. Here each shape is rated by the volume an
// attempt of it is expected to place, volume × success rate, the rate
// learned from the shape's recent attempts. (Volume per work — the rate over
// each attempt's work — was measured too and lost on the mixed torus: it
// preferred cheap knots to spools in holes a spool would have filled; the
// room, not the work, is what a wrong choice wastes. BENCHMARKS.md, session 14.)

#include <vector>

namespace ipack::engine {

class ShapeChoice {
 public:
  /// @param volumes per shape of the problem
  explicit ShapeChoice(std::vector<double> volumes);

  /// Of `shapes` (indices, not empty), the one with the highest rate():
  /// ties go to the earlier in `shapes`. Untried, every shape is expected to
  /// go in, so the largest goes first and each gets a turn once the larger
  /// ones fail.
  int choose(const std::vector<int>& shapes) const;

  /// Records an attempt of `shape` and whether it was kept.
  void record(int shape, bool kept);

  /// volume · (kept + 1)/(tried + 1), kept and tried counting the shape's
  /// attempts with weights decaying by kMemory per later attempt of it.
  double rate(int shape) const;

  /// How much an attempt's record still weighs after each later attempt of
  /// the same shape: the success rate follows the room left, which shrinks.
  static constexpr double kMemory = 0.7;

 private:
  struct Record {
    double tried = 0.0, kept = 0.0;
  };
  std::vector<double> volumes_;
  std::vector<Record> records_;
};

}  // namespace ipack::engine
