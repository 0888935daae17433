#include "engine/fill/field_holes.h"

#include "geometry/random.h"
#include "vdb/free_space.h"

#include <algorithm>
#include <map>
#include <numeric>

namespace ipack::engine {
namespace {

// Holes left in progress lines: counting more costs a quadratic crossing test.
constexpr int kMaxCounted = 4096;

class FieldHoles final : public HoleSource {
 public:
  FieldHoles(const Problem& problem, const PlacedScene& scene, const FieldHoleParams& params)
      : problem_(problem), scene_(scene), params_(params), field_(problem.container, params.voxel) {
    // In random order each voxel changes hands O(log n) times, not O(n)
    // (vdb/free_space.h's own test does the same).
    std::vector<int> order(scene.size());
    std::iota(order.begin(), order.end(), 0);
    geometry::Rng rng(0x51ed2701ull);
    geometry::shuffle(order.begin(), order.end(), rng);
    for (int i : order) insert(i);
  }

  void on_added(int index) override {
    insert(index);
    ++inserted_since_fetch_;
  }

  Hole next(double min_radius) override {
    // A batch fetched and used up without a hole ends the search: fetching
    // again would give the same balls.
    bool fetched = false;
    for (;;) {
      if (pos_ >= batch_.size() && fetched) return {};
      if (pos_ >= batch_.size() || inserted_since_fetch_ >= params_.refetch_after) {
        fetched = true;
        batch_ = field_.holes(min_radius, params_.batch);
        pos_ = 0;
        inserted_since_fetch_ = 0;
        batch_.erase(std::remove_if(batch_.begin(), batch_.end(), [&](const vdb::Ball& b) { return rejected(b.centre); }),
                     batch_.end());
        if (batch_.empty()) return {};
      }
      const vdb::Ball ball = batch_[pos_++];
      if (rejected(ball.centre) || field_.distance(ball.centre) < min_radius) continue;  // filled since
      const double r = scene_.free_radius(ball.centre, params_.max_radius);
      if (r >= min_radius) return {ball.centre, r};
      rejected_.push_back({ball.centre, params_.voxel});  // smaller than the field said: not offered again
    }
  }

  void reject(const Hole& hole) override { rejected_.push_back(hole); }

  std::vector<Hole> holes(double min_radius, int max_count) const override {
    std::vector<Hole> out;
    for (const vdb::Ball& b : field_.holes(min_radius, std::min(max_count, kMaxCounted)))
      if (!rejected(b.centre)) out.push_back({b.centre, b.radius});
    return out;
  }

 private:
  void insert(int index) {
    const ObjectState& o = scene_.object(index);
    auto it = shape_ids_.find(o.shape);
    if (it == shape_ids_.end()) it = shape_ids_.emplace(o.shape, field_.add_shape(problem_.shapes[o.shape].mesh)).first;
    field_.insert(it->second, o.pose, problem_.shapes[o.shape].centroid);
  }

  bool rejected(const Vec3& p) const {
    return std::any_of(rejected_.begin(), rejected_.end(), [&](const Hole& h) { return (h.centre - p).norm() < h.radius; });
  }

  const Problem& problem_;
  const PlacedScene& scene_;
  FieldHoleParams params_;
  vdb::FreeSpaceField field_;
  std::map<int, int> shape_ids_;  // problem shape -> field shape
  std::vector<vdb::Ball> batch_;
  std::size_t pos_ = 0;
  int inserted_since_fetch_ = 0;
  std::vector<Hole> rejected_;
};

}  // namespace

std::unique_ptr<HoleSource> make_field_holes(const Problem& problem, const PlacedScene& scene,
                                             const FieldHoleParams& params) {
  return std::make_unique<FieldHoles>(problem, scene, params);
}

}  // namespace ipack::engine
