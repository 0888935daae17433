#include "engine/combinatorial/shape_choice.h"

#include <utility>

namespace ipack::engine {

ShapeChoice::ShapeChoice(std::vector<double> volumes) : volumes_(std::move(volumes)), records_(volumes_.size()) {}

double ShapeChoice::rate(int shape) const {
  const Record& r = records_[shape];
  // Optimistic: a shape not yet tried is expected to go in.
  return volumes_[shape] * (r.kept + 1.0) / (r.tried + 1.0);
}

int ShapeChoice::choose(const std::vector<int>& shapes) const {
  int best = shapes.front();
  double best_rate = rate(best);
  for (int s : shapes) {
    const double r = rate(s);
    if (r > best_rate) best = s, best_rate = r;
  }
  return best;
}

void ShapeChoice::record(int shape, bool kept) {
  Record& r = records_[shape];
  r.tried = kMemory * r.tried + 1.0;
  r.kept = kMemory * r.kept + (kept ? 1.0 : 0.0);
}

}  // namespace ipack::engine
