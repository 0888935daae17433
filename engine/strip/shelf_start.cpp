#include "engine/strip/shelf_start.h"

#include <algorithm>
#include <numeric>
#include <sstream>

namespace ipack::engine {

namespace {

// Quarter turns with exact entries: x up (about y), y up (about x), z up,
// each then with or without a quarter turn about z.
std::vector<Mat3> quarter_turns(RotationMode mode) {
  Mat3 about_z, about_x, about_y;
  about_z << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  about_x << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  about_y << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  if (mode == RotationMode::kNone) return {Mat3::Identity()};
  if (mode == RotationMode::kZ) return {Mat3::Identity(), about_z};
  std::vector<Mat3> turns;
  for (const Mat3& up : {Mat3(Mat3::Identity()), Mat3(about_x), Mat3(about_y)})
    for (const Mat3& spin : {Mat3(Mat3::Identity()), Mat3(about_z)}) turns.push_back(spin * up);
  return turns;
}

// The box of R·(v − c) over the mesh's vertices.
geometry::Box3 turned_box(const Mesh& mesh, const Vec3& centroid, const Mat3& rotation) {
  geometry::Box3 box;
  for (const Vec3& v : mesh.vertices) box.extend(Vec3(rotation * (v - centroid)));
  return box;
}

struct Turned {
  Mat3 rotation;
  geometry::Box3 box;  // relative to the centroid
};

}  // namespace

Result<ShelfLayout> shelf_layout(const std::vector<ShapeInput>& shapes, const Footprint& footprint, double gap,
                                 double wall_gap) {
  const double room_x = footprint.width - 2.0 * wall_gap, room_y = footprint.depth - 2.0 * wall_gap;
  std::vector<Turned> per_candidate;
  for (const ShapeInput& shape : shapes) {
    const Vec3 centroid = geometry::volume_centroid(shape.mesh);
    std::optional<Turned> best;
    for (const Mat3& turn : quarter_turns(shape.rotation)) {
      const geometry::Box3 box = turned_box(shape.mesh, centroid, turn);
      const Vec3 size = box.size();
      if (size.x() > room_x || size.y() > room_y) continue;
      if (!best || size.z() < best->box.size().z() ||
          (size.z() == best->box.size().z() && size.x() * size.y() < best->box.size().x() * best->box.size().y()))
        best = Turned{turn, box};
    }
    if (!best) {
      std::ostringstream msg;
      msg << shape.path << ": object fits the footprint " << footprint.width << " x " << footprint.depth
          << " in none of its turns (rotation " << rotation_mode_name(shape.rotation) << ")";
      return make_error(ErrorKind::kInvalidArgument, msg.str());
    }
    for (int k = 0; k < shape.count; ++k) per_candidate.push_back(*best);
  }
  // Tallest first: each layer is as tall as its first box.
  std::vector<int> order(per_candidate.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return per_candidate[a].box.size().z() > per_candidate[b].box.size().z();
  });
  ShelfLayout layout;
  layout.placements.resize(per_candidate.size());
  double x = wall_gap, y = wall_gap, z = wall_gap, row_depth = 0.0, layer_height = 0.0;
  for (int c : order) {
    const Vec3 size = per_candidate[c].box.size();
    if (x + size.x() > footprint.width - wall_gap) x = wall_gap, y += row_depth + gap, row_depth = 0.0;
    if (y + size.y() > footprint.depth - wall_gap)
      x = wall_gap, y = wall_gap, z += layer_height + gap, row_depth = 0.0, layer_height = 0.0;
    layout.placements[c] = {per_candidate[c].rotation, Vec3(x, y, z) - per_candidate[c].box.lo};
    x += size.x() + gap;
    row_depth = std::max(row_depth, size.y());
    layer_height = std::max(layer_height, size.z());
  }
  layout.height = z + layer_height + wall_gap;
  return layout;
}

State shelf_state(const Problem& problem, const ShelfLayout& layout) {
  State state;
  for (std::size_t c = 0; c < problem.candidates.size() && c < layout.placements.size(); ++c) {
    ObjectState o;
    o.candidate = static_cast<int>(c);
    o.shape = problem.candidates[c];
    o.pose.rotation = layout.placements[c].rotation;
    o.pose.position = layout.placements[c].position;
    state.objects.push_back(std::move(o));
  }
  return state;
}

}  // namespace ipack::engine
