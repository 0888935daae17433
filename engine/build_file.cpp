#include "engine/build_file.h"

#include <filesystem>

namespace ipack::engine {

geometry::Build3mf build_of(const Problem& problem, const State& state, const std::string& unit) {
  geometry::Build3mf build;
  build.unit = unit;
  std::vector<int> object_of_shape(problem.shapes.size(), -1);
  for (const ObjectState& o : state.objects) {
    const Shape& shape = problem.shapes[std::size_t(o.shape)];
    int& object = object_of_shape[std::size_t(o.shape)];
    if (object < 0) {
      object = int(build.objects.size());
      geometry::Mesh centred = shape.mesh;
      for (Vec3& v : centred.vertices) v -= shape.centroid;
      build.objects.push_back(std::move(centred));
      build.names.push_back(std::filesystem::path(shape.source).stem().string());
    }
    geometry::Build3mfItem item;
    item.object = object;
    item.linear = o.pose.rotation;
    item.translation = o.pose.position;
    build.items.push_back(item);
  }
  return build;
}

}  // namespace ipack::engine
