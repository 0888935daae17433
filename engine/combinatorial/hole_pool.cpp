#include "engine/combinatorial/hole_pool.h"

#include "engine/continuous/initial_placement.h"
#include "engine/object_geometry.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace ipack::engine {
namespace {

// Balls handed to keep_apart per ball asked, at first: the probes around
// the largest hole cross it and are passed over, so more are read than kept;
// when too few come through, four times as many are read.
constexpr std::size_t kCandidatesPerHole = 64;
// A sync asks whether it is interrupted once per this many probes.
constexpr int kProbesPerCheck = 256;

}  // namespace

bool wants_hole_pool(std::size_t objects, int probes) {
  return static_cast<double>(kFreshProbesPerObject) * static_cast<double>(objects) > static_cast<double>(probes);
}

HolePool::HolePool(const Problem& problem, int count, std::uint64_t seed) : problem_(problem) {
  const std::vector<Vec3> points = interior_samples(problem, count, seed);
  probes_.reserve(points.size());
  for (const Vec3& p : points) probes_.push_back({p, 0.0});
  grid_ = BallGrid(points, std::vector<double>(points.size(), 0.0));
  placed_.resize(problem.candidates.size());
}

void HolePool::set_radius(int probe, double radius) {
  Hole& h = probes_[probe];
  if (h.radius > 0.0) by_radius_.erase({h.radius, -probe});
  h.radius = radius;
  if (radius > 0.0) by_radius_.insert({radius, -probe});
}

std::vector<int> HolePool::probes_within_reach(const std::vector<geometry::Box3>& changed) const {
  // A probe's radius bounds how far its nearest surface is; the largest
  // radius bounds how far any probe's is.
  const double largest = by_radius_.empty() ? 0.0 : by_radius_.begin()->first;
  std::vector<char> hit(probes_.size(), 0);
  for (const geometry::Box3& box : changed) {
    const Vec3 centre = box.center();
    const double reach = 0.5 * box.size().norm() + largest;
    grid_.visit_near(
        centre,
        [&](int i) {
          if (!hit[i] && box.distance(probes_[i].centre) <= probes_[i].radius) hit[i] = 1;
        },
        [&] { return reach; });
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < hit.size(); ++i)
    if (hit[i]) out.push_back(static_cast<int>(i));
  return out;
}

bool HolePool::sync(const State& state, const std::function<bool()>& interrupted) {
  std::vector<Placed> now(problem_.candidates.size());
  for (const ObjectState& o : state.objects) now.at(o.candidate) = {true, o.pose, ball_box(problem_, o)};
  std::vector<int> measure;
  if (!measured_) {
    measure.resize(probes_.size());
    for (std::size_t i = 0; i < probes_.size(); ++i) measure[i] = static_cast<int>(i);
  } else {
    std::vector<geometry::Box3> changed;  // old and new balls of what came, left or moved
    for (std::size_t c = 0; c < now.size(); ++c) {
      const Placed &was = placed_[c], &is = now[c];
      if (was.present == is.present && (!is.present || same_pose(was.pose, is.pose))) continue;
      if (was.present) changed.push_back(was.ball);
      if (is.present) changed.push_back(is.ball);
    }
    if (!changed.empty()) measure = probes_within_reach(changed);
  }
  last_measured_ = measure.size();
  if (measure.empty()) {
    placed_ = std::move(now);
    measured_ = true;
    return true;
  }
  const ExactFreeSpace exact(problem_, state);
  std::vector<double> radius(measure.size());
  std::atomic<bool> stopped{false};
  tbb::parallel_for(0, static_cast<int>(measure.size()), [&](int n) {
    // Asked every kProbesPerCheck probes: a probe costs microseconds, the clock more than that.
    if (interrupted && n % kProbesPerCheck == 0 && interrupted()) stopped = true;
    if (!stopped) radius[n] = exact.radius(probes_[measure[n]].centre, false);
  });
  if (stopped) {
    for (std::size_t i = 0; i < probes_.size(); ++i) set_radius(static_cast<int>(i), 0.0);
    placed_.assign(problem_.candidates.size(), Placed{});
    measured_ = false;
    return false;
  }
  for (std::size_t n = 0; n < measure.size(); ++n) set_radius(measure[n], radius[n]);
  placed_ = std::move(now);
  measured_ = true;
  return true;
}

std::vector<Hole> HolePool::holes(double min_radius, int max_count, const std::vector<Hole>& exclude) const {
  if (max_count <= 0) return {};
  std::size_t take = kCandidatesPerHole * (static_cast<std::size_t>(max_count) + exclude.size());
  for (;;) {
    std::vector<Hole> top;
    for (const auto& [radius, minus_index] : by_radius_) {
      if (top.size() >= take || radius < min_radius) break;
      top.push_back(probes_[-minus_index]);
    }
    const bool all_read = top.size() < take;
    // keep_apart's greedy pass over a prefix of the order decides as it would over all of it.
    std::vector<Hole> kept = keep_apart(std::move(top), min_radius, max_count, exclude);
    if (static_cast<int>(kept.size()) >= max_count || all_read) return kept;
    take *= 4;
  }
}

}  // namespace ipack::engine
