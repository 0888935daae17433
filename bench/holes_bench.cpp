// The hole detectors of engine/combinatorial/hole_detection.h on one layout
// (bench/holes_bench.sh; issue 12 §1's comparison).
//
//   holes_bench LAYOUT.json [--probes N] [--field-voxels V] [--seed S]
//   holes_bench LAYOUT.json --fill ROUNDS --extra N --screen 0|1 [--seed S]
//       hole filling alone (engine/combinatorial/hole_filling.h) on the layout
//       with N more candidates of its first mesh, for ROUNDS rounds: objects at
//       full size, coverage, trials made and saved by the feasibility screen
//
// Every item of the layout is an object at full size; the holes asked for are
// those hole filling asks for (radius at least half the smallest shape's
// volume radius, up to 100,000). Prints one JSON object per detector: holes
// found, the largest (an exact empty ball: every detector's radii are exact
// distances at its centres), the seconds it took (for the field: building it
// from the layout and finding its maxima, apart), and the field's size.

#include "engine/combinatorial/hole_detection.h"
#include "engine/combinatorial/hole_filling.h"
#include "engine/object_geometry.h"
#include "engine/layout_io.h"
#include "engine/problem.h"
#include "geometry/mesh_io.h"
#include "vdb/free_space.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

using namespace ipack;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int fail(const std::string& message) {
  std::fprintf(stderr, "holes_bench: %s\n", message.c_str());
  return 2;
}

struct MessageLog : engine::Observer {
  std::string last;
  void on_message(const std::string& m) override {
    if (m.find("feasibility screen") != std::string::npos) last = m;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return fail("usage: holes_bench LAYOUT.json [--probes N] [--field-voxels V] [--seed S]");
  const std::string layout_path = argv[1];
  engine::Params params;
  int fill_rounds = 0, extra = 0;
  for (int a = 2; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--fill") fill_rounds = std::atoi(argv[a + 1]);
    else if (flag == "--extra") extra = std::atoi(argv[a + 1]);
    else if (flag == "--screen") params.fill.screen = std::atoi(argv[a + 1]);
    else if (flag == "--probes") params.fill.probes = std::atoi(argv[a + 1]);
    else if (flag == "--field-voxels") params.fill.field_voxels = std::atof(argv[a + 1]);
    else if (flag == "--seed") params.seed = std::strtoull(argv[a + 1], nullptr, 10);
    else return fail("unknown flag " + flag);
  }
  if (fill_rounds == 0) params.lod.edge_ratios = {};  // the detectors read the original meshes only
  auto layout = engine::read_layout(layout_path);
  if (!layout) return fail(layout.error().message);
  auto container = geometry::read_mesh(engine::resolve_relative(layout_path, layout->container_mesh));
  if (!container) return fail(container.error().message);
  // One shape per mesh path, its candidates in item order.
  std::map<std::string, int> shape_of;
  std::vector<engine::ShapeInput> inputs;
  for (const engine::LayoutItem& item : layout->items) {
    auto [it, fresh] = shape_of.emplace(item.mesh, static_cast<int>(inputs.size()));
    if (fresh) {
      auto mesh = geometry::read_mesh(engine::resolve_relative(layout_path, item.mesh));
      if (!mesh) return fail(mesh.error().message);
      inputs.push_back({item.mesh, std::move(*mesh), 0});
    }
    ++inputs[it->second].count;
  }
  if (!inputs.empty()) inputs.front().count += extra;
  const auto t_problem = std::chrono::steady_clock::now();
  auto problem = engine::build_problem(layout->container_mesh, std::move(*container), inputs, params);
  if (!problem) return fail(problem.error().message);
  const engine::Problem& pr = **problem;
  if (!pr.misfits.empty()) return fail("a shape cannot fit the container");
  std::vector<int> next_candidate(inputs.size(), 0), first_candidate(inputs.size(), 0);
  for (std::size_t s = 1; s < inputs.size(); ++s) first_candidate[s] = first_candidate[s - 1] + inputs[s - 1].count;
  engine::State state;
  for (const engine::LayoutItem& item : layout->items) {
    const int s = shape_of[item.mesh];
    engine::ObjectState o;
    o.shape = s;
    o.candidate = first_candidate[s] + next_candidate[s]++;
    o.pose.scale = 1.0;
    o.pose.rotation = item.pose.rotation;
    o.pose.position = item.pose.translation + item.pose.rotation * pr.shapes[s].centroid;
    state.objects.push_back(o);
  }
  for (std::size_t s = 0; s < inputs.size(); ++s)
    for (int c = next_candidate[s]; c < inputs[s].count; ++c) state.unplaced.push_back(first_candidate[s] + c);
  const double problem_seconds = seconds_since(t_problem);
  if (fill_rounds > 0) {
    params.fill.max_rounds = fill_rounds;
    MessageLog log;
    const auto t0 = std::chrono::steady_clock::now();
    const engine::State out = engine::fill_holes(pr, state, params, log);
    const nlohmann::json row = {{"layout", layout_path},
                                {"screen", params.fill.screen},
                                {"rounds", fill_rounds},
                                {"full_size_before", engine::count_full_size(state)},
                                {"full_size_after", engine::count_full_size(out)},
                                {"full_size_coverage", engine::full_size_coverage(pr, out)},
                                {"seconds", seconds_since(t0)},
                                {"screen_line", log.last}};
    std::printf("%s\n", row.dump().c_str());
    return 0;
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (const engine::Shape& s : pr.shapes) smallest = std::min(smallest, std::cbrt(3.0 * s.volume / (4.0 * M_PI)));
  const double min_radius = 0.5 * smallest;
  constexpr int kMaxHoles = 100000;

  auto row = [&](const char* detector, const std::vector<engine::Hole>& holes, double seconds, nlohmann::json extra) {
    nlohmann::json out = {{"layout", layout_path},
                          {"objects", state.objects.size()},
                          {"detector", detector},
                          {"min_radius", min_radius},
                          {"holes", holes.size()},
                          {"largest", holes.empty() ? 0.0 : holes.front().radius},
                          {"seconds", seconds}};
    out.update(extra);
    std::printf("%s\n", out.dump().c_str());
    std::fflush(stdout);
  };
  std::fprintf(stderr, "holes_bench: %zu objects, problem built in %.2f s\n", state.objects.size(), problem_seconds);
  {
    const auto t0 = std::chrono::steady_clock::now();
    const auto holes = engine::find_holes(pr, state, params.fill.probes, params.seed, min_radius, kMaxHoles);
    row("probes", holes, seconds_since(t0), {{"probes", params.fill.probes}});
  }
  {
    const auto t0 = std::chrono::steady_clock::now();
    engine::FreeSpaceTracker tracker(pr, params);
    const vdb::FreeSpaceField& field = tracker.sync(state);
    const double build = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const auto holes = engine::field_holes(pr, state, field, min_radius, kMaxHoles);
    const double find = seconds_since(t1);
    // One more object's worth of update: the first object moved by a tenth of its radius and back.
    engine::ObjectState& o = state.objects.front();
    const auto t2 = std::chrono::steady_clock::now();
    o.pose.position.x() += 0.1 * pr.shapes[o.shape].radius;
    tracker.sync(state);
    const long moved_voxels = field.last_update().visited;
    o.pose.position.x() -= 0.1 * pr.shapes[o.shape].radius;
    tracker.sync(state);
    const double move = 0.5 * seconds_since(t2);
    row("field", holes, build + find,
        {{"build_seconds", build},
         {"find_seconds", find},
         {"move_seconds", move},
         {"move_voxels_visited", moved_voxels},
         {"voxel_size", field.voxel_size()},
         {"voxels", field.voxels()},
         {"memory_mb", field.memory_bytes() / 1e6}});
  }
  {
    const auto t0 = std::chrono::steady_clock::now();
    const auto holes = engine::delaunay_holes(pr, state, min_radius, kMaxHoles);
    row("delaunay", holes, seconds_since(t0), nlohmann::json::object());
  }
  return 0;
}
