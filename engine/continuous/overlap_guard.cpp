#include "engine/continuous/overlap_guard.h"

#include "engine/continuous/overlap_screen.h"
#include "engine/object_geometry.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

namespace ipack::engine {
namespace {

bool box_inside(const geometry::Box3& inner, const geometry::Box3& outer) {
  return (inner.lo.array() >= outer.lo.array()).all() && (inner.hi.array() <= outer.hi.array()).all();
}

// A point where two intersecting triangles meet: the mean of the points where
// an edge of one pierces the other (the ends of the intersection segment),
// or of the two centroids when they only touch in a degenerate way.
Vec3 triangle_contact(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  Vec3 sum = Vec3::Zero();
  int count = 0;
  auto pierce = [&](const std::array<Vec3, 3>& edges, const std::array<Vec3, 3>& tri) {
    const Vec3 n = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
    const double nn = n.squaredNorm();
    if (nn == 0.0) return;
    for (int e = 0; e < 3; ++e) {
      const Vec3& p = edges[e];
      const Vec3& q = edges[(e + 1) % 3];
      const double dp = n.dot(p - tri[0]), dq = n.dot(q - tri[0]);
      if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) continue;
      const Vec3 x = p + (dp / (dp - dq)) * (q - p);
      // Inside the triangle (barycentric signs, with a little slack for round-off).
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k)
        inside = n.dot((tri[(k + 1) % 3] - tri[k]).cross(x - tri[k])) >= -1e-12 * nn;
      if (inside) sum += x, ++count;
    }
  };
  pierce(a, b);
  pierce(b, a);
  if (count > 0) return sum / count;
  return (a[0] + a[1] + a[2] + b[0] + b[1] + b[2]) / 6.0;
}

std::array<Vec3, 3> triangle_of(const geometry::PlacedMesh& m, int face) {
  const geometry::Face& f = (*m.faces)[face];
  return {m.points[f[0]], m.points[f[1]], m.points[f[2]]};
}

struct SurfaceContact {
  Vec3 point;
  Vec3 normal_a;  ///< outward unit normal of a's triangle there
  Vec3 normal_b;  ///< outward unit normal of b's triangle there
};

Vec3 unit_normal(const std::array<Vec3, 3>& t) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

// Where a and b touch, if their surfaces meet.
std::optional<SurfaceContact> surface_contact(const geometry::PlacedMesh& a, const geometry::PlacedMesh& b) {
  const auto pair = geometry::first_surface_intersection(a, b);
  if (!pair) return std::nullopt;
  const auto ta = triangle_of(a, pair->face_a), tb = triangle_of(b, pair->face_b);
  return SurfaceContact{triangle_contact(ta, tb), unit_normal(ta), unit_normal(tb)};
}

// Keeps contacts apart (a cluster of near-equal points adds constraints,
// not information) and bounded in number; a repeated contact is renewed.
constexpr int kMaxContacts = 400;
void add_contact(std::vector<Contact>& contacts, const Contact& c, double min_distance) {
  for (Contact& old : contacts)
    if ((old.rest_point - c.rest_point).squaredNorm() < min_distance * min_distance) {
      old.normal = c.normal;
      old.age = 0;
      return;
    }
  if (int(contacts.size()) < kMaxContacts) contacts.push_back(c);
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

bool inside_container(const Problem& problem, const geometry::PlacedMesh& object) {
  if (object.points.empty()) return false;
  if (!box_inside(object.box, problem.container_box)) return false;
  if (problem.container_query->intersects(object)) return false;
  // Surfaces apart: every component of the object is inside the container or
  // outside as a whole, and so is every shell of the container (an obstacle)
  // with respect to the object.
  for (int v : *object.components)
    if (problem.container_query->side(object.points[v]) != geometry::Side::kInside) return false;
  if (geometry::component_inside(*problem.container_placed, object)) return false;
  const double gap = problem.solver_wall_clearance();
  return gap <= 0.0 || problem.container_query->surface_distance(object, gap) >= gap;
}

bool objects_disjoint(const geometry::PlacedMesh& a, const geometry::PlacedMesh& b, double clearance) {
  if (!a.box.overlaps(b.box, clearance)) return true;
  if (geometry::surfaces_intersect(a, b)) return false;
  if (geometry::component_inside(a, b) || geometry::component_inside(b, a)) return false;
  return clearance <= 0.0 || geometry::surface_distance(a, b, clearance) >= clearance;
}

bool pose_is_free(const Problem& problem, const ObjectState& object, const std::vector<ObjectState>& others,
                  std::size_t count) {
  const geometry::PlacedMesh placed = placed_object(problem, object);
  if (!inside_container(problem, placed)) return false;
  // Broad phase first: an object whose ball box stays clear of this one's box is disjoint from it.
  for (std::size_t k = 0; k < count && k < others.size(); ++k)
    if (ball_box(problem, others[k]).overlaps(placed.box, problem.solver_clearance()) &&
        !objects_disjoint(placed, placed_object(problem, others[k]), problem.solver_clearance()))
      return false;
  return true;
}

namespace {

// One exact test of a state: object a against the container (b = -1) or
// against object b.
struct Check {
  int a, b;
};

// The tests that objects marked dirty need: each against the container and
// against every object whose box comes within `clearance` of its own (dirty
// pairs once).
std::vector<Check> checks_of(const std::vector<geometry::PlacedMesh>& placed, const std::vector<char>& dirty,
                             double clearance) {
  const int n = static_cast<int>(placed.size());
  std::vector<Check> checks;
  for (int j = 0; j < n; ++j) {
    if (!dirty[j]) continue;
    checks.push_back({j, -1});
    for (int k = 0; k < n; ++k) {
      if (k == j || (dirty[k] && k < j)) continue;
      if (placed[j].box.overlaps(placed[k].box, clearance)) checks.push_back({j, k});
    }
  }
  return checks;
}

// The objects a check of the `changed` ones can involve (broad phase, no
// mesh transform): the changed ones and those whose ball box
// (ball_box) comes within `clearance` of a changed one's in `a` or `b` —
// poses interpolated between the two (guard_step's back-off) keep their
// ball inside the box of both. Only these are placed, so a step that moves
// few objects costs what their neighbourhood costs.
std::vector<char> involved_objects(const Problem& problem, const State& a, const State& b,
                                   const std::vector<char>& changed, double clearance) {
  const int n = static_cast<int>(a.objects.size());
  std::vector<geometry::Box3> moved;
  std::vector<char> involved(n, 0);
  for (int j = 0; j < n; ++j) {
    if (!changed[j]) continue;
    geometry::Box3 box = ball_box(problem, a.objects[j]);
    box.extend(ball_box(problem, b.objects[j]));
    moved.push_back(box);
    involved[j] = 1;
  }
  if (moved.empty()) return involved;
  geometry::Box3 all;
  for (const geometry::Box3& m : moved) all.extend(m);
  tbb::parallel_for(0, n, [&](int k) {
    if (involved[k]) return;
    geometry::Box3 box = ball_box(problem, a.objects[k]);
    box.extend(ball_box(problem, b.objects[k]));
    if (!box.overlaps(all, clearance)) return;
    for (const geometry::Box3& m : moved)
      if (box.overlaps(m, clearance)) {
        involved[k] = 1;
        return;
      }
  });
  return involved;
}

// True when the test finds a crossing: the level-set screen first, the
// exact test only for what it cannot clear.
bool fails(const Problem& problem, const State& state, const std::vector<geometry::PlacedMesh>& placed, const Check& ck,
           char* screened) {
  if (ck.b < 0) {
    *screened = screen_inside_container(problem, placed[ck.a]);
    return !*screened && !inside_container(problem, placed[ck.a]);
  }
  *screened = screen_apart(problem, state.objects[ck.a], placed[ck.a], state.objects[ck.b], placed[ck.b]);
  return !*screened && !objects_disjoint(placed[ck.a], placed[ck.b], problem.solver_clearance());
}

}  // namespace

std::vector<std::pair<int, int>> crossing_pairs(const Problem& problem, const State& state,
                                                const std::vector<char>& changed) {
  const int n = static_cast<int>(state.objects.size());
  std::vector<char> dirty(n, 0);
  for (int j = 0; j < n && j < static_cast<int>(changed.size()); ++j) dirty[j] = changed[j];
  // Objects out of every changed one's reach stay unplaced: their empty box meets no other.
  const std::vector<char> involved = involved_objects(problem, state, state, dirty, problem.solver_clearance());
  std::vector<geometry::PlacedMesh> placed(n);
  tbb::parallel_for(0, n, [&](int j) {
    if (involved[j]) placed[j] = placed_object(problem, state.objects[j]);
  });
  const std::vector<Check> checks = checks_of(placed, dirty, problem.solver_clearance());
  std::vector<char> bad(checks.size(), 0);
  tbb::parallel_for(0, static_cast<int>(checks.size()), [&](int c) {
    char screened = 0;
    bad[c] = fails(problem, state, placed, checks[c], &screened);
  });
  std::vector<std::pair<int, int>> out;
  for (std::size_t c = 0; c < checks.size(); ++c)
    if (bad[c]) out.emplace_back(checks[c].a, checks[c].b);
  return out;
}

std::vector<int> conflicting_objects(const Problem& problem, const State& state, const std::vector<char>& changed) {
  std::vector<char> conflict(state.objects.size(), 0);
  for (const auto& [a, b] : crossing_pairs(problem, state, changed)) {
    conflict[a] = 1;
    if (b >= 0) conflict[b] = 1;
  }
  std::vector<int> out;
  for (std::size_t j = 0; j < conflict.size(); ++j)
    if (conflict[j]) out.push_back(static_cast<int>(j));
  return out;
}

State guard_step(const Problem& problem, const State& old, const State& proposed, int backoff_halvings,
                 GuardStats* stats, const Observer* observer) {
  GuardStats local;
  GuardStats& st = stats ? *stats : local;
  st = {};
  const int n = static_cast<int>(proposed.objects.size());
  State cur = proposed;
  std::vector<int> halvings(n, 0);
  // Only objects changed since the last round need new checks against the
  // container; pairs are re-checked when either side changed.
  std::vector<char> dirty(n, 0);
  for (int j = 0; j < n; ++j) dirty[j] = !same_pose(old.objects[j].pose, cur.objects[j].pose);
  // Objects out of every moved one's reach stay unplaced: their empty box meets no other.
  const std::vector<char> involved = involved_objects(problem, old, proposed, dirty, problem.solver_clearance());
  std::vector<geometry::PlacedMesh> placed(n);
  tbb::parallel_for(0, n, [&](int j) {
    if (involved[j]) placed[j] = placed_object(problem, cur.objects[j]);
  });

  for (;;) {
    if (observer && observer->interrupted()) return old;  // intersection-free, unlike a half-guarded step
    ++st.rounds;
    const std::vector<Check> checks = checks_of(placed, dirty, problem.solver_clearance());
    if (checks.empty()) break;
    std::vector<char> bad(checks.size(), 0), screened(checks.size(), 0);
    std::vector<std::optional<SurfaceContact>> contact(checks.size());
    tbb::parallel_for(0, static_cast<int>(checks.size()), [&](int c) {
      const Check& ck = checks[c];
      bad[c] = fails(problem, cur, placed, ck, &screened[c]);
      if (bad[c]) contact[c] = surface_contact(placed[ck.a], ck.b < 0 ? *problem.container_placed : placed[ck.b]);
    });
    st.checks += static_cast<int>(checks.size());
    for (char sc : screened) st.screened += sc;
    // Remember where they touched, in each side's rest frame (the poses of
    // this round are the ones checked), with the separating direction
    // estimated from both triangles' normals.
    for (std::size_t c = 0; c < checks.size(); ++c) {
      if (!contact[c]) continue;
      const Check& ck = checks[c];
      const SurfaceContact& sc = *contact[c];
      Vec3 into_a = sc.normal_b - sc.normal_a;
      into_a = into_a.norm() > 1e-12 ? Vec3(into_a.normalized()) : sc.normal_b;
      for (int side = 0; side < 2; ++side) {
        const int j = side == 0 ? ck.a : ck.b;
        if (j < 0) continue;
        ObjectState& o = cur.objects[j];
        const Vec3 normal = ck.b < 0 ? Vec3::Zero() : Vec3(side == 0 ? into_a : -into_a);
        add_contact(o.contacts, {rest_point(problem, o, sc.point), normal, 0},
                    2e-4 * problem.shapes[o.shape].radius);
      }
      ++st.contacts;
    }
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
        cur.objects[j].pose.rotation =
            restrict_rotation(cur.objects[j].pose.rotation, problem.shapes[cur.objects[j].shape].rotation);
      }
      dirty[j] = 1;
    }
    if (!any) break;
    tbb::parallel_for(0, n, [&](int j) {
      if (dirty[j]) placed[j] = placed_object(problem, cur.objects[j]);
    });
    // A reverted object equals its old pose: its checks against unmoved
    // objects are known to pass, but checks against moved ones are not.
  }
  return cur;
}

}  // namespace ipack::engine
