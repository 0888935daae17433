#include "engine/fill/deposit.h"

#include "engine/fill/placed_scene.h"
#include "engine/object_geometry.h"
#include "engine/rotation_mode.h"
#include "engine/work_units.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <map>

namespace ipack::engine {
namespace {

// One try's seed: the run's seed, the newcomer's number and the try's,
// so that a try lands the same whichever thread runs it.
std::uint64_t try_seed(std::uint64_t seed, int newcomer, int attempt) {
  std::uint64_t x = seed ^ (0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(newcomer + 1));
  x ^= 0xbf58476d1ce4e5b9ull * static_cast<std::uint64_t>(attempt + 1);
  return x;
}

struct Landing {
  bool free = false;
  ObjectState object;
  double depth = -std::numeric_limits<double>::infinity();  // how far along the fall it came to rest
};

// A try: a random point of the container's box (the ball of the shape's
// radius inside it) at a random turn; when free there, where it settles.
Landing try_landing(const Problem& problem, const PlacedScene& scene, ObjectState object, const DepositParams& params,
                    std::uint64_t seed, Observer& observer) {
  geometry::Rng rng(seed);
  const Shape& shape = problem.shapes[object.shape];
  const geometry::Box3& box = problem.container_box;
  Vec3 p;
  for (int a = 0; a < 3; ++a) {
    const double lo = box.lo[a] + shape.radius, hi = box.hi[a] - shape.radius;
    p[a] = lo < hi ? geometry::uniform(rng, lo, hi) : box.center()[a];
  }
  object.pose.position = p;
  object.pose.rotation = random_turn(shape.rotation, rng, M_PI);
  Landing landing;
  observer.add_work(kWorkPerFreeCheck);
  if (!scene.is_free(object, placed_object(problem, object), {})) return landing;
  landing.free = true;
  landing.object = settle(problem, scene, object, {}, params.settling, rng, observer);
  landing.depth = landing.object.pose.position.dot(params.settling.direction);
  return landing;
}

}  // namespace

State deposit(const Problem& problem, const State& state, const DepositParams& params, Observer& observer,
              const std::function<void(const DepositProgress&)>& progress) {
  double largest = 0.0;
  for (const Shape& s : problem.shapes) largest = std::max(largest, s.radius);
  PlacedScene scene(problem, 2.0 * largest);
  std::vector<geometry::RigidTransform> poses;
  DepositProgress report;
  for (const ObjectState& o : state.objects) {
    poses.push_back(o.pose.rigid(problem.shapes[o.shape].centroid));
    report.volume += problem.shapes[o.shape].volume;
  }
  scene.add_all(state.objects, poses);

  // Unplaced candidates by shape, the most voluminous shape first.
  std::map<int, std::vector<int>> pool;
  for (int c : state.unplaced) pool[problem.candidates[c]].push_back(c);
  std::vector<int> shapes;
  for (auto& [shape, list] : pool) {
    std::sort(list.rbegin(), list.rend());  // smallest candidate index taken first
    shapes.push_back(shape);
  }
  std::stable_sort(shapes.begin(), shapes.end(),
                   [&](int a, int b) { return problem.shapes[a].volume > problem.shapes[b].volume; });

  State out;
  out.objects = state.objects;
  int newcomer = 0;
  for (int shape : shapes) {
    std::vector<int>& list = pool[shape];
    while (!list.empty() && !observer.should_stop()) {
      ObjectState object;
      object.shape = shape;
      object.candidate = list.back();
      object.pose.scale = 1.0;
      // Tries in rounds of `landings` until that many started free or the
      // starts run out; the lowest landing of the free ones is kept.
      Landing best;
      int free = 0;
      for (int first = 0; first < params.max_starts && free < params.landings && !observer.interrupted();
           first += params.landings) {
        std::vector<Landing> landings(params.landings);
        tbb::parallel_for(0, params.landings, [&](int k) {
          landings[k] = try_landing(problem, scene, object, params, try_seed(params.seed, newcomer, first + k), observer);
        });
        for (const Landing& l : landings)
          if (l.free && free < params.landings) {
            ++free;
            if (l.depth > best.depth) best = l;
          }
      }
      ++newcomer;
      if (!best.free) break;  // the container has no free start left for this shape
      list.pop_back();
      scene.add(best.object);
      out.objects.push_back(best.object);
      ++report.added;
      report.volume += problem.shapes[shape].volume;
      report.placed = static_cast<int>(out.objects.size());
      report.unplaced = static_cast<int>(state.unplaced.size()) - report.added;
      progress(report);
    }
  }
  for (const auto& [shape, list] : pool) out.unplaced.insert(out.unplaced.end(), list.begin(), list.end());
  std::sort(out.unplaced.begin(), out.unplaced.end());
  return out;
}

}  // namespace ipack::engine
