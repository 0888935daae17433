#include "engine/fill/settle.h"

#include "engine/object_geometry.h"
#include "engine/rotation_mode.h"
#include "engine/work_units.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ipack::engine {
namespace {

// Moves `object` along `dir` by steps of `step`, halved at every blocked
// one down to `last`, keeping each free position. Returns the distance gone.
double advance(const Problem& problem, const PlacedScene& scene, ObjectState& object, const std::vector<int>& ignored,
               const Vec3& dir, double step, double last, int& checks, Observer& observer) {
  double gone = 0.0;
  while (step >= last && checks > 0 && !observer.interrupted()) {
    ObjectState trial = object;
    trial.pose.position += step * dir;
    --checks;
    observer.add_work(kWorkPerFreeCheck);
    if (scene.is_free(trial, placed_object(problem, trial), ignored)) {
      object = trial;
      gone += step;
    } else {
      step *= 0.5;
    }
  }
  return gone;
}

// A unit vector perpendicular to `dir`, uniform in angle.
Vec3 random_across(const Vec3& dir, geometry::Rng& rng) {
  const Vec3 any = std::abs(dir.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = dir.cross(any).normalized(), v = dir.cross(u);
  const double angle = geometry::uniform(rng, 0.0, 2.0 * M_PI);
  return std::cos(angle) * u + std::sin(angle) * v;
}

}  // namespace

ObjectState settle(const Problem& problem, const PlacedScene& scene, ObjectState object, const std::vector<int>& ignored,
                   const SettleParams& params, geometry::Rng& rng, Observer& observer) {
  const Shape& shape = problem.shapes[object.shape];
  const double r = shape.radius;
  const double last = params.last_step * r;
  int checks = params.max_checks;
  advance(problem, scene, object, ignored, params.direction, params.first_step * r, last, checks, observer);
  // Shaking: a small random shift with a downward part, or a small turn,
  // kept when it is free and lower; the straight fall follows each one kept.
  for (int k = 0; k < params.slides && checks > 0 && !observer.interrupted(); ++k) {
    ObjectState trial = object;
    const double size = geometry::uniform(rng, 0.02, params.shake) * r;
    const double down = geometry::uniform(rng, 0.0, 1.0);  // from level to 45° down: a flat top is left too
    const Vec3 shift = (down * params.direction + random_across(params.direction, rng)).normalized() * size;
    trial.pose.position += shift;
    if (shape.rotation != RotationMode::kNone && geometry::uniform01(rng) < 0.5) {
      const Mat3 turn = random_turn(shape.rotation, rng, params.max_turn);
      trial.pose.rotation = shape.rotation == RotationMode::kFree ? geometry::orthonormalize(turn * object.pose.rotation)
                                                                 : Mat3(turn * object.pose.rotation);
    }
    --checks;
    observer.add_work(kWorkPerFreeCheck);
    if (!scene.is_free(trial, placed_object(problem, trial), ignored)) continue;
    object = trial;
    // A short fall only (two halvings): most shakes end on something again.
    const double step = 0.25 * params.first_step * r;
    advance(problem, scene, object, ignored, params.direction, step, std::max(last, 0.25 * step), checks, observer);
  }
  return object;
}

int settle_all(const Problem& problem, PlacedScene& scene, const SettleParams& params, geometry::Rng& rng,
               Observer& observer) {
  std::vector<int> order(scene.size());
  std::iota(order.begin(), order.end(), 0);
  auto depth = [&](int i) { return scene.object(i).pose.position.dot(params.direction); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth(a) > depth(b); });
  int moved = 0;
  for (int i : order) {
    if (observer.should_stop()) break;
    const ObjectState before = scene.object(i);
    const ObjectState after = settle(problem, scene, before, {i}, params, rng, observer);
    if (after.pose.position == before.pose.position) continue;
    scene.move(i, after);
    ++moved;
  }
  return moved;
}

}  // namespace ipack::engine
