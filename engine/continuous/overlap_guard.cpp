#include "engine/continuous/overlap_guard.h"

#include "engine/object_geometry.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace ipack::engine {
namespace {

bool box_inside(const geometry::Box3& inner, const geometry::Box3& outer) {
  return (inner.lo.array() >= outer.lo.array()).all() && (inner.hi.array() <= outer.hi.array()).all();
}

// a lies in b's interior (no surface contact assumed): one vertex decides.
bool nested_in(const geometry::PlacedMesh& a, const geometry::PlacedMesh& b) {
  if (a.points.empty() || !box_inside(a.box, b.box)) return false;
  const geometry::MeshQuery query(b);
  return query.side(a.points.front()) != geometry::Side::kOutside;
}

bool same_pose(const geometry::ScaledPose& a, const geometry::ScaledPose& b) {
  return a.scale == b.scale && a.rotation == b.rotation && a.position == b.position;
}

}  // namespace

geometry::ScaledPose interpolate_pose(const geometry::ScaledPose& from, const geometry::ScaledPose& to, double lambda) {
  if (lambda >= 1.0) return to;
  if (lambda <= 0.0) return from;
  geometry::ScaledPose out;
  out.scale = from.scale + lambda * (to.scale - from.scale);
  out.position = from.position + lambda * (to.position - from.position);
  const Eigen::Quaterniond qa(from.rotation), qb(to.rotation);
  out.rotation = geometry::orthonormalize(qa.slerp(lambda, qb).normalized().toRotationMatrix());
  return out;
}

geometry::PlacedMesh guard_placed_object(const Problem& problem, const ObjectState& object) {
  return placed_object(problem, object);
}

bool inside_container(const Problem& problem, const geometry::PlacedMesh& object) {
  if (object.points.empty()) return false;
  if (!box_inside(object.box, problem.container_box)) return false;
  if (problem.container_query->intersects(object)) return false;
  return problem.container_query->side(object.points.front()) == geometry::Side::kInside;
}

bool objects_disjoint(const geometry::PlacedMesh& a, const geometry::PlacedMesh& b) {
  if (!a.box.overlaps(b.box)) return true;
  if (geometry::surfaces_intersect(a, b)) return false;
  return !nested_in(a, b) && !nested_in(b, a);
}

State guard_step(const Problem& problem, const State& old, const State& proposed, int backoff_halvings,
                 GuardStats* stats) {
  GuardStats local;
  GuardStats& st = stats ? *stats : local;
  st = {};
  const int n = static_cast<int>(proposed.objects.size());
  State cur = proposed;
  std::vector<int> halvings(n, 0);
  std::vector<geometry::PlacedMesh> placed(n);
  tbb::parallel_for(0, n, [&](int j) { placed[j] = guard_placed_object(problem, cur.objects[j]); });
  // Only objects changed since the last round need new checks against the
  // container; pairs are re-checked when either side changed.
  std::vector<char> dirty(n, 0);
  for (int j = 0; j < n; ++j) dirty[j] = !same_pose(old.objects[j].pose, cur.objects[j].pose);

  for (;;) {
    ++st.rounds;
    struct Check {
      int a, b;  // b = -1: container
    };
    std::vector<Check> checks;
    for (int j = 0; j < n; ++j) {
      if (!dirty[j]) continue;
      checks.push_back({j, -1});
      for (int k = 0; k < n; ++k) {
        if (k == j || (dirty[k] && k < j)) continue;  // dirty pairs once
        if (placed[j].box.overlaps(placed[k].box)) checks.push_back({j, k});
      }
    }
    if (checks.empty()) break;
    std::vector<char> bad(checks.size(), 0);
    tbb::parallel_for(0, static_cast<int>(checks.size()), [&](int c) {
      const Check& ck = checks[c];
      bad[c] = ck.b < 0 ? !inside_container(problem, placed[ck.a]) : !objects_disjoint(placed[ck.a], placed[ck.b]);
    });
    st.checks += static_cast<int>(checks.size());

    std::vector<char> conflict(n, 0);
    for (std::size_t c = 0; c < checks.size(); ++c) {
      if (!bad[c]) continue;
      const Check& ck = checks[c];
      // Only moved objects can give way; an old pose is never in conflict with another old pose.
      if (!same_pose(old.objects[ck.a].pose, cur.objects[ck.a].pose)) conflict[ck.a] = 1;
      if (ck.b >= 0 && !same_pose(old.objects[ck.b].pose, cur.objects[ck.b].pose)) conflict[ck.b] = 1;
    }
    std::fill(dirty.begin(), dirty.end(), 0);
    bool any = false;
    for (int j = 0; j < n; ++j) {
      if (!conflict[j]) continue;
      any = true;
      if (halvings[j] == 0) ++st.backed_off;
      ++halvings[j];
      if (halvings[j] > backoff_halvings) {
        cur.objects[j].pose = old.objects[j].pose;
        ++st.reverted;
      } else {
        cur.objects[j].pose =
            interpolate_pose(old.objects[j].pose, proposed.objects[j].pose, std::ldexp(1.0, -halvings[j]));
      }
      dirty[j] = 1;
    }
    if (!any) break;
    tbb::parallel_for(0, n, [&](int j) {
      if (dirty[j]) placed[j] = guard_placed_object(problem, cur.objects[j]);
    });
    // A reverted object equals its old pose: its checks against unmoved
    // objects are known to pass, but checks against moved ones are not.
  }
  return cur;
}

}  // namespace ipack::engine
