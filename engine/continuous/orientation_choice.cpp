#include "engine/continuous/orientation_choice.h"

#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ipack::engine {
namespace {

// Rotations closer than this (largest entry difference) count as one.
constexpr double kSameRotation = 1e-9;
// Turns about z tried for z-only shapes: multiples of π/12 (quarter turns among them).
constexpr int kZTurns = 24;

// The 24 proper rotations that map coordinate axes onto coordinate axes
// (signed permutation matrices of determinant +1): the symmetries of a box.
std::vector<Mat3> axis_turns() {
  std::vector<Mat3> turns;
  std::array<int, 3> perm{0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 m = Mat3::Zero();
      for (int a = 0; a < 3; ++a) m(perm[a], a) = (signs >> a & 1) ? -1.0 : 1.0;
      if (m.determinant() > 0.0) turns.push_back(m);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return turns;
}

// Whether every column of `frame` is a coordinate axis (up to sign).
bool is_axis_frame(const Mat3& frame) {
  for (int c = 0; c < 3; ++c)
    if (frame.col(c).cwiseAbs().maxCoeff() < 1.0 - 1e-9) return false;
  return true;
}

// A right-handed frame whose first column is the unit vector `d`, rolled
// about it by `roll`.
Mat3 frame_along(const Vec3& d, double roll) {
  int least = 0;
  d.cwiseAbs().minCoeff(&least);
  Vec3 e = Vec3::Zero();
  e[least] = 1.0;
  const Vec3 u = (e - e.dot(d) * d).normalized();
  const Vec3 w = d.cross(u);
  Mat3 f;
  f.col(0) = d;
  f.col(1) = std::cos(roll) * u + std::sin(roll) * w;
  f.col(2) = d.cross(f.col(1));
  return f;
}

// The container box's 4 body diagonals and 6 face diagonals, unit vectors
// (one of each ± pair: the rolls and the shape's symmetry cover the other).
std::vector<Vec3> box_diagonals(const Vec3& size) {
  const double x = size.x(), y = size.y(), z = size.z();
  std::vector<Vec3> d = {{x, y, z}, {-x, y, z}, {x, -y, z}, {-x, -y, z}, {x, y, 0}, {x, -y, 0},
                         {x, 0, z}, {-x, 0, z}, {0, y, z}, {0, -y, z}};
  for (Vec3& v : d) v.normalize();
  return d;
}

void add_unique(std::vector<Mat3>& out, const Mat3& r) {
  for (const Mat3& q : out)
    if ((q - r).cwiseAbs().maxCoeff() < kSameRotation) return;
  out.push_back(r);
}

Mat3 turn_about_z(double angle) { return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace

std::vector<Mat3> orientation_candidates(const Problem& problem, const Shape& shape, int random_turns,
                                         geometry::Rng& rng) {
  std::vector<Mat3> out;
  switch (shape.rotation) {
    case RotationMode::kNone:
      out.push_back(Mat3::Identity());
      return out;
    case RotationMode::kZ:
      for (int k = 0; k < kZTurns; ++k) add_unique(out, restrict_rotation(turn_about_z(2.0 * M_PI * k / kZTurns), RotationMode::kZ));
      for (int k = 0; k < random_turns; ++k) add_unique(out, random_turn(RotationMode::kZ, rng, M_PI));
      return out;
    case RotationMode::kFree:
      break;
  }
  const std::vector<Mat3> turns = axis_turns();
  // The mesh's own axes onto the box's: parts modelled square to their
  // faces (cubes, L-pieces, brackets) fit a box in one of these.
  for (const Mat3& t : turns) add_unique(out, t);
  // The principal axes of inertia onto the box's (Rᵀ maps them to the mesh axes).
  const Mat3 principal = geometry::principal_axes(shape.mesh);
  if (!is_axis_frame(principal))
    for (const Mat3& t : turns) add_unique(out, t * principal.transpose());
  // The longest principal axis along the box's diagonals: long parts fit
  // there when they do not fit along an axis.
  for (const Vec3& d : box_diagonals(problem.container_box.size()))
    for (double roll : {0.0, 0.25 * M_PI}) add_unique(out, frame_along(d, roll) * principal.transpose());
  for (int k = 0; k < random_turns; ++k) add_unique(out, random_turn(RotationMode::kFree, rng, M_PI));
  return out;
}

Mat3 best_cell_orientation(const Shape& shape, const std::vector<Vec3>& cell, const Vec3& site,
                           const std::vector<Mat3>& candidates) {
  std::vector<Vec3> directions;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c)
        if (a != 0 || b != 0 || c != 0) directions.push_back(Vec3(a, b, c).normalized());
  std::vector<double> room(directions.size(), 0.0);  // the cell's extent from the site
  for (std::size_t k = 0; k < directions.size(); ++k)
    for (const Vec3& p : cell) room[k] = std::max(room[k], directions[k].dot(p - site));
  const std::vector<Vec3>& vertices = shape.lods.empty() ? shape.mesh.vertices : shape.lods.front().mesh.vertices;
  Mat3 best = candidates.front();
  double best_fit = -1.0;
  for (const Mat3& r : candidates) {
    double fit = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < directions.size() && fit > best_fit; ++k) {
      const Vec3 u = r.transpose() * directions[k];  // the direction in rest coordinates
      double reach = 0.0;
      for (const Vec3& v : vertices) reach = std::max(reach, u.dot(v - shape.centroid));
      if (reach > 0.0) fit = std::min(fit, room[k] / reach);
    }
    if (fit > best_fit) best_fit = fit, best = r;
  }
  return best;
}

FreeSpace::FreeSpace(const Problem& problem, std::vector<ObjectState> others)
    : problem_(&problem), others_(std::move(others)) {
  placed_.reserve(others_.size());
  for (const ObjectState& o : others_) placed_.push_back(placed_object(problem, o));
}

bool FreeSpace::is_free(const ObjectState& object) const {
  const geometry::PlacedMesh placed = placed_object(*problem_, object);
  if (!inside_container(*problem_, placed)) return false;
  for (const geometry::PlacedMesh& other : placed_)
    if (!objects_disjoint(placed, other, problem_->solver_clearance())) return false;
  return true;
}

double FreeSpace::largest_free_scale(ObjectState object, double lo, double hi, double tolerance) const {
  if (!(lo > 0.0)) return 0.0;
  object.pose.scale = lo;
  if (!is_free(object)) return 0.0;
  if (!(hi > lo)) return lo;
  object.pose.scale = hi;
  if (is_free(object)) return hi;
  // Geometric midpoints: the range may span orders of magnitude (ipack grow).
  while (hi > lo * (1.0 + tolerance)) {
    object.pose.scale = std::sqrt(lo * hi);
    if (is_free(object)) lo = object.pose.scale;
    else hi = object.pose.scale;
  }
  return lo;
}

std::vector<OrientationScore> rank_orientations(const FreeSpace& space, const ObjectState& object,
                                                const std::vector<Mat3>& candidates, double lo, double hi,
                                                std::size_t keep) {
  constexpr double kTolerance = 1e-3;
  std::vector<OrientationScore> top;
  if (keep == 0) return top;
  ObjectState probe = object;
  for (const Mat3& r : candidates) {
    probe.pose.rotation = r;
    // Only a candidate that beats the keep-th best so far is bisected.
    const double floor = top.size() == keep ? top.back().scale * (1.0 + kTolerance) : lo;
    if (floor > hi) continue;
    const double s = space.largest_free_scale(probe, floor, hi, kTolerance);
    if (!(s > 0.0)) continue;
    const auto at = std::upper_bound(top.begin(), top.end(), s,
                                     [](double v, const OrientationScore& o) { return v > o.scale; });
    top.insert(at, {r, s});
    if (top.size() > keep) top.pop_back();
  }
  return top;
}

OrientationScore choose_orientation(const FreeSpace& space, const ObjectState& object,
                                    const std::vector<Mat3>& candidates, double hi) {
  const OrientationScore own{object.pose.rotation, object.pose.scale};
  const std::vector<OrientationScore> best = rank_orientations(space, object, candidates, object.pose.scale, hi, 1);
  return !best.empty() && best.front().scale > own.scale ? best.front() : own;
}

State reorient_stalled(const Problem& problem, const State& state, const std::vector<char>& active, int random_turns,
                       std::uint64_t seed, double min_gain, int* turned) {
  State out = state;
  int count = 0;
  for (std::size_t j = 0; j < out.objects.size(); ++j) {
    ObjectState& o = out.objects[j];
    if (o.pose.scale >= 1.0 || (!active.empty() && !active[j])) continue;
    std::vector<ObjectState> others = out.objects;
    others.erase(others.begin() + static_cast<std::ptrdiff_t>(j));
    const FreeSpace space(problem, std::move(others));
    geometry::Rng rng(seed + 0x9e3779b97f4a7c15ull * (o.candidate + 1ull));
    const std::vector<Mat3> candidates = orientation_candidates(problem, problem.shapes[o.shape], random_turns, rng);
    const std::vector<OrientationScore> best =
        rank_orientations(space, o, candidates, o.pose.scale * (1.0 + min_gain), 1.0, 1);
    if (best.empty()) continue;
    o.pose.rotation = best.front().rotation;
    o.pose.scale = best.front().scale;
    o.contacts.clear();
    ++count;
  }
  if (turned) *turned = count;
  return out;
}

}  // namespace ipack::engine
