// Packs 10 cubes into a box through ipack's C++ API and certifies the result
// with the exact checker. Exit 0 when every placed cube is certified.

#include <ipack/engine/pack.h>
#include <ipack/geometry/shapes.h>

#include <cstdio>

int main() {
  using namespace ipack;
  engine::Params params;               // the paper's defaults ...
  params.lod.edge_ratios = {};         // ... but cubes have nothing to simplify
  params.growth.iterations_per_barrier = 2;
  params.growth.regrow_rounds = 1;
  params.seed = 3;

  auto problem = engine::build_problem("box", geometry::make_box({0, 0, 0}, {1, 1, 1}),
                                       {{"cube", geometry::make_cube(0.2), /*count=*/10}}, params);
  if (!problem) {
    std::fprintf(stderr, "%s\n", problem.error().message.c_str());
    return 2;
  }
  engine::Observer observer;           // subclass it for progress; limits and cancel live here
  observer.set_time_limit(120);
  const engine::PackResult result = engine::pack(**problem, params, observer);

  // pack() certifies what it returns; check it again independently, as any
  // reader of the layout would: exact predicates on R·v + t.
  const auto items = engine::validate_items_of(**problem, result.state);
  const engine::ValidationReport report = engine::validate_items((*problem)->container, items, {});
  std::printf("placed %zu of 10 cubes, coverage %.2f %%, certified: %s\n", items.size(), 100 * report.coverage,
              report.certified ? "yes" : "no");
  for (size_t i = 0; i < items.size(); ++i) {
    const geometry::Vec3& t = items[i].pose.translation;
    std::printf("  cube %zu at (%.3f, %.3f, %.3f)\n", i, t.x(), t.y(), t.z());
  }
  return report.certified && result.certificate.certified && items.size() >= 5 ? 0 : 1;
}
