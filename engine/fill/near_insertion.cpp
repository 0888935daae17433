#include "engine/fill/near_insertion.h"

#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/combinatorial/relaxed_insertion.h"  // relaxation_margin
#include "engine/combinatorial/widening_rounds.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/overlap_screen.h"
#include "engine/object_geometry.h"
#include "engine/rotation_mode.h"
#include "engine/work_units.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ipack::engine {
namespace {

// A mover the relaxation left within this share of its bounding radius and
// this angle of where it was did not move: it keeps its exact pose (the
// layout's bits), which the exact test then checks.
constexpr double kStillShift = 1e-9;
constexpr double kStillTurn = 1e-9;

bool barely_moved(const ObjectState& before, const ObjectState& after, double radius) {
  if ((after.pose.position - before.pose.position).norm() > kStillShift * radius) return false;
  return (after.pose.rotation - before.pose.rotation).cwiseAbs().maxCoeff() <= kStillTurn;
}

}  // namespace

NearMover::NearMover(const Problem& problem, const PlacedScene& scene, const Params& params, NearMoveParams near,
                     Observer& observer)
    : problem_(problem), scene_(scene), params_(params), near_(near), observer_(observer) {
  for (const Shape& s : problem.shapes) largest_radius_ = std::max(largest_radius_, s.radius);
}

NearMover::~NearMover() = default;

bool NearMover::ready() {
  if (!relaxation_)
    relaxation_ = std::make_unique<OverlapRelaxation>(problem_, params_.relax.voxels_per_radius,
                                                      params_.relax.sample_spacing, near_.margin, &observer_);
  return relaxation_->ready();
}

// The items within reach of the hole, the closest `max_movers`.
std::vector<int> NearMover::movers_for(const Hole& hole, double newcomer_radius) const {
  geometry::Box3 around;
  around.extend(hole.centre);
  std::vector<std::pair<double, int>> gaps;
  for (int i : scene_.near(around, hole.radius + near_.reach * newcomer_radius)) {
    const ObjectState& o = scene_.object(i);
    gaps.push_back({(o.pose.position - hole.centre).norm() - problem_.shapes[o.shape].radius, i});
  }
  std::sort(gaps.begin(), gaps.end());
  if (static_cast<int>(gaps.size()) > near_.max_movers) gaps.resize(near_.max_movers);
  std::vector<int> out;
  for (const auto& [gap, i] : gaps) out.push_back(i);
  std::sort(out.begin(), out.end());
  return out;
}

// The exact test of a settled relaxation, at the solver's clearance: the
// newcomer and every moved item against the scene without the moved items'
// old poses, against the container and against one another. Pairs in the
// local state's indices (`scene_index`: local -> scene, ascending; the
// newcomer after them); a crossing with an item outside the local state,
// which the relaxation does not see, is beyond its reach.
ExactFindings NearMover::exact_findings(const NearMove& move, const std::vector<int>& scene_index) const {
  auto local_of = [&](int i) {
    const auto it = std::lower_bound(scene_index.begin(), scene_index.end(), i);
    return it != scene_index.end() && *it == i ? static_cast<int>(it - scene_index.begin()) : -1;
  };
  std::vector<int> ignored, local{static_cast<int>(scene_index.size())};
  std::vector<ObjectState> objects{move.newcomer};
  for (const auto& [i, o] : move.moved) ignored.push_back(i), local.push_back(local_of(i)), objects.push_back(o);
  std::vector<geometry::PlacedMesh> placed;
  for (const ObjectState& o : objects) placed.push_back(placed_object(problem_, o));
  const double gap = problem_.solver_clearance();
  ExactFindings found;
  auto crossing = [&](int a, int b) { found.crossing.emplace_back(std::min(a, b), std::max(a, b)); };
  for (std::size_t a = 0; a < objects.size(); ++a) {
    for (int i : scene_.crossed(objects[a], placed[a], ignored)) {
      if (i < 0) found.crossing.emplace_back(local[a], -1);
      else if (const int k = local_of(i); k >= 0) crossing(local[a], k);
      else found.beyond_reach = true;
    }
    for (std::size_t b = a + 1; b < objects.size(); ++b) {
      if (!placed[a].box.overlaps(placed[b].box, gap)) continue;
      if (screen_apart(problem_, objects[a], placed[a], objects[b], placed[b])) continue;
      if (!objects_disjoint(placed[a], placed[b], gap)) crossing(local[a], local[b]);
    }
  }
  return found;
}

// The insertion a relaxed local state makes: the newcomer (local index
// `me`) and the movers that moved, at scale 1; a mover that barely moved
// keeps its exact pose.
NearMove NearMover::move_of(const State& local, const State& relaxed, const std::vector<char>& movable,
                            const std::vector<int>& scene_index, int me) const {
  NearMove move;
  move.newcomer = relaxed.objects[me];
  move.newcomer.pose.scale = 1.0;
  for (int k = 0; k < me; ++k) {
    if (!movable[k]) continue;
    const ObjectState& before = local.objects[k];
    const ObjectState& after = relaxed.objects[k];
    if (barely_moved(before, after, problem_.shapes[before.shape].radius)) continue;
    ObjectState o = after;
    o.pose.scale = 1.0;
    o.contacts.clear();
    move.moved.push_back({scene_index[k], o});
  }
  return move;
}

bool NearMover::insert(ObjectState newcomer, const Hole& hole, geometry::Rng& rng, NearMove* out) {
  if (!ready() || observer_.interrupted()) return false;
  ++attempts_;
  const Shape& shape = problem_.shapes[newcomer.shape];
  const std::vector<int> movers = movers_for(hole, shape.radius);
  // The local state: the movers, the items they can reach as they move
  // (held; a mover travels at most about its own radius), the newcomer last.
  geometry::Box3 around;
  around.extend(hole.centre);
  const double context = hole.radius + near_.reach * shape.radius + 3.0 * largest_radius_ +
                         relaxation_->margin() + problem_.solver_clearance();
  State local;
  std::vector<int> scene_index;
  std::vector<char> movable;
  for (int i : scene_.near(around, context)) {
    local.objects.push_back(scene_.object(i));
    scene_index.push_back(i);
    movable.push_back(std::binary_search(movers.begin(), movers.end(), i) ? 1 : 0);
  }
  newcomer.pose.position = hole.centre;
  newcomer.pose.scale = 1.0;
  newcomer.contacts.clear();
  local.objects.push_back(newcomer);
  movable.push_back(1);
  const int me = static_cast<int>(local.objects.size()) - 1;

  // Only the newcomer's terms differ between turns.
  std::vector<char> newcomer_only(local.objects.size(), 0);
  newcomer_only[me] = 1;
  double best = std::numeric_limits<double>::infinity();
  Mat3 best_turn = Mat3::Identity();
  for (int t = 0; t < params_.relax.turns; ++t) {
    local.objects[me].pose.rotation = random_turn(shape.rotation, rng, M_PI);
    observer_.add_work(kWorkPerRelaxEvaluation);
    const double e = relaxation_->energy_of(local, newcomer_only);
    if (e < best) best = e, best_turn = local.objects[me].pose.rotation;
  }
  local.objects[me].pose.rotation = best_turn;

  const double margin = relaxation_margin(problem_, local, me, relaxation_->margin());
  // Pairs the exact test finds crossing relax again, wider (widening_rounds.h).
  NearMove move;
  bool settled = false;
  const WideningOutcome outcome = relax_with_widening(
      *relaxation_, local, movable, near_.max_evaluations, observer_, margin, [&](const State& relaxed) {
        settled = true;
        move = move_of(local, relaxed, movable, scene_index, me);
        return exact_findings(move, scene_index);
      });
  settled_ += settled ? 1 : 0;
  if (!outcome.kept) return false;
  if (outcome.rounds > 0) ++rescued_;
  *out = std::move(move);
  return true;
}

}  // namespace ipack::engine
