#include "engine/combinatorial/ball_grid.h"

namespace ipack::engine {
namespace {

// Cells per ball at most: a few balls spread over a large box get coarser
// cells rather than a grid mostly empty.
constexpr double kMaxCellsPerBall = 8.0;

}  // namespace

BallGrid::BallGrid(const std::vector<geometry::Vec3>& centres, const std::vector<double>& radii) {
  if (centres.empty()) return;
  geometry::Box3 span;
  for (std::size_t b = 0; b < centres.size(); ++b) {
    span.extend(centres[b]);
    largest_radius_ = std::max(largest_radius_, radii[b]);
  }
  // Cells two of the largest radii wide: a probe among balls of that size
  // settles within two rings.
  cell_ = std::max(2.0 * largest_radius_, 1e-12);
  const geometry::Vec3 size = span.size();
  const double limit = kMaxCellsPerBall * static_cast<double>(centres.size()) + 1.0;
  for (;;) {
    const double cells = std::ceil(size[0] / cell_ + 1e-9) * std::ceil(size[1] / cell_ + 1e-9) *
                         std::ceil(size[2] / cell_ + 1e-9);
    if (cells <= limit) break;
    cell_ *= 1.5;
  }
  origin_ = span.lo;
  for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::floor(size[a] / cell_)) + 1);
  auto cell_of = [&](const geometry::Vec3& p) {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - origin_[a]) / cell_)), 0, dims_[a] - 1);
    return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
  };
  first_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2] + 1, 0);
  for (const geometry::Vec3& p : centres) ++first_[cell_of(p) + 1];
  for (std::size_t c = 1; c < first_.size(); ++c) first_[c] += first_[c - 1];
  members_.resize(centres.size());
  std::vector<int> next(first_.begin(), first_.end() - 1);
  for (std::size_t b = 0; b < centres.size(); ++b) members_[next[cell_of(centres[b])]++] = static_cast<int>(b);
}

}  // namespace ipack::engine
