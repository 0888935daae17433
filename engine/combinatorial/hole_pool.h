#pragma once
// The hole search of insertion by relaxation on very large scenes (issue 12 §3):
// a fixed pool of interior probes, each with its exact free radius, kept in
// step with the state so that after an insertion only the probes the moved
// objects can reach are measured again.
//
// find_holes draws params.fill.probes fresh points and measures them all at
// every search: 34 ms at 124 objects and the same 4,000 probes at 10,647
// (0.4 per object: the largest hole found less surely as the scene grows).
// A probe count that follows the scene would make each search cost what the
// scene costs; the pool pays that once and then what a neighbourhood costs.

#include "engine/combinatorial/hole_detection.h"
#include "engine/combinatorial/ball_grid.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <cstdint>
#include <functional>
#include <set>
#include <utility>
#include <vector>

namespace ipack::engine {

/// Probes per placed object the pool is drawn with (params.fill.probes,
/// 4,000, are 32 per object at 125 objects).
inline constexpr int kProbesPerObject = 32;

/// A fresh search's probes per object below which the pool takes over: 4,000
/// probes are 4 per object at 1,000 objects, 0.4 at 10,000. On the large
/// bench (250–320 objects, 12–16 fresh probes per object) the pool placed no
/// more (313 and 305 objects against 313 and 316 on seeds 1–2; BENCHMARKS.md
/// "Session 20"), so scenes of that size keep the fresh search.
inline constexpr int kFreshProbesPerObject = 4;

/// True when a fresh search of params.fill.probes' `probes` points would
/// give fewer than kFreshProbesPerObject per placed object: the pool's regime.
bool wants_hole_pool(std::size_t objects, int probes);

class HolePool {
 public:
  /// `count` interior points (interior_samples, `seed`), none measured yet:
  /// the first sync measures them all.
  HolePool(const Problem& problem, int count, std::uint64_t seed);

  /// Brings every probe's radius to `state`'s free space: the objects whose
  /// candidate is new, gone, or at another pose since the last sync are the
  /// changed ones, and a probe is measured again only when one of them, at
  /// its old or its new pose, comes within the probe's radius of it (a ball
  /// farther away neither was nor becomes its nearest surface).
  /// `interrupted` (when given) is asked while probes are measured: once it
  /// says true the sync stops, the pool forgets every radius (the next sync
  /// measures them all: the first one is 5–7 s at 10,647 objects) and
  /// returns false.
  bool sync(const State& state, const std::function<bool()>& interrupted = {});

  /// Up to `max_count` balls of the probes, largest first, as find_holes
  /// chooses them (keep_apart: ≥ min_radius, none crossing a larger one, none
  /// centred in an `exclude` ball).
  std::vector<Hole> holes(double min_radius, int max_count, const std::vector<Hole>& exclude = {}) const;

  /// Every probe with its radius as of the last sync.
  const std::vector<Hole>& probes() const { return probes_; }
  /// Probes the last sync measured.
  std::size_t last_measured() const { return last_measured_; }

 private:
  struct Placed {
    bool present = false;
    geometry::ScaledPose pose;
    geometry::Box3 ball;  ///< ball_box: the object lies inside it
  };
  std::vector<int> probes_within_reach(const std::vector<geometry::Box3>& changed) const;
  void set_radius(int probe, double radius);

  const Problem& problem_;
  std::vector<Hole> probes_;
  BallGrid grid_;  ///< over the probe points (radius 0)
  /// The probes outside every object as (radius, −index), largest radius
  /// first and on ties the lower index (as find_holes' stable sort): a
  /// search reads the top only.
  std::set<std::pair<double, int>, std::greater<>> by_radius_;
  std::vector<Placed> placed_;    ///< per candidate, as of the last sync
  bool measured_ = false;
  std::size_t last_measured_ = 0;
};

}  // namespace ipack::engine
