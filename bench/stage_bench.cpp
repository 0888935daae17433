// Cost of one stage step against the object count (bench/scaling_bench.sh).
//
//   ipack_stage_bench MESH N [--seed S] [--threads T] [--only STEP] [--repeat R] [--pool auto|always]
//
// Lays out copies of MESH at full size on a jittered cubic grid of k³ cells
// in a box (k the smallest with k³ ≥ N + 1; cells 1.25 bounding diameters
// wide, random turns: intersection-free by construction, without the
// solver), every cell filled but the centre one — k³ − 1 objects, printed
// as n, so that every size has the same free share and one hole — and one
// candidate unplaced, then times, one line each ("key value" pairs):
//   growth:      one growth iteration of every object (objects at scale 0.8)
//   local:       one growth step of the one object nearest the centre (active set)
//   relaxation:  one insertion by relaxation into the empty cell (one attempt; its
//                grids built before the timing), and the hole search it starts with alone;
//                past 1,000 objects (at every size with --pool always) the search reads a
//                HolePool built before the timing, and the insertion's time includes the
//                pool's update after it
//   fill:        one hole-filling round (params.fill.max_rounds = 1)
//   fill-alone:  the same round without the compaction steps before it
// Each step starts from the same grid state; times are wall seconds on the
// threads TBB is given (--threads, default 1). The relaxation step runs R
// times (--repeat, default 1; seeds S, S+1, ...) and prints the median of
// each time: one insertion costs 30-70 ms, where a single run measures the
// machine's noise and the first call's cold caches as much as the step.

#include "engine/combinatorial/hole_detection.h"
#include "engine/combinatorial/hole_filling.h"
#include "engine/combinatorial/hole_pool.h"
#include "engine/combinatorial/relaxed_insertion.h"
#include "engine/continuous/growth.h"
#include "engine/object_geometry.h"
#include "geometry/mesh_io.h"
#include "geometry/random.h"
#include "geometry/shapes.h"

#include <tbb/global_control.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU seconds of the process: on a shared machine wall time measures the neighbours too.
double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Count of objects moved (pose differs bit for bit) between two states.
int moved(const State& a, const State& b) {
  int m = 0;
  for (std::size_t j = 0; j < a.objects.size() && j < b.objects.size(); ++j) {
    const auto &p = a.objects[j].pose, &q = b.objects[j].pose;
    m += p.scale != q.scale || p.rotation != q.rotation || p.position != q.position;
  }
  return m;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// CPU microseconds of one exact free-space distance (the hole search's
// probe) at random points of the cube [lo, hi]³: the cells not touching the
// box, where a probe's radius is not bounded by the wall from the start (the
// share of such cells grows from 22 % at k = 5 to 75 % at k = 22). `mean`
// gets the mean radius found.
double inner_probe_microseconds(const Problem& problem, const State& state, double lo, double hi, std::uint64_t seed,
                                double* mean) {
  constexpr int kProbes = 20000;
  const ExactFreeSpace exact(problem, state);
  geometry::Rng rng(seed + 7);
  std::vector<Vec3> probes;
  for (int i = 0; i < kProbes; ++i)
    probes.emplace_back(geometry::uniform(rng, lo, hi), geometry::uniform(rng, lo, hi), geometry::uniform(rng, lo, hi));
  const double c0 = cpu();
  double sum = 0.0;
  for (const Vec3& x : probes) sum += exact.radius(x, false);
  *mean = sum / kProbes;
  return 1e6 * (cpu() - c0) / kProbes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: ipack_stage_bench MESH N [--seed S] [--threads T] [--only growth|local|relaxation|fill|fill-alone] [--repeat R] [--pool auto|always]\n");
    return 2;
  }
  const std::string mesh_path = argv[1];
  int n = std::atoi(argv[2]);
  std::uint64_t seed = 1;
  int threads = 1;
  std::string only;
  int repeat = 1;
  bool pool_always = false;  // --pool always: the hole pool at every size (like for like)
  for (int a = 3; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--seed") seed = std::strtoull(argv[a + 1], nullptr, 10);
    else if (flag == "--threads") threads = std::atoi(argv[a + 1]);
    else if (flag == "--only") only = argv[a + 1];
    else if (flag == "--repeat") repeat = std::max(1, std::atoi(argv[a + 1]));
    else if (flag == "--pool") pool_always = std::string(argv[a + 1]) == "always";
  }
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
  auto mesh = geometry::read_mesh(mesh_path);
  if (!mesh.ok()) {
    std::fprintf(stderr, "%s\n", mesh.error().message.c_str());
    return 2;
  }
  // Grid side: the smallest k with k³ ≥ N + 1; every cell but the centre is filled.
  int k = 1;
  while (k * k * k < n + 1) ++k;
  n = k * k * k - 1;
  Params params;
  params.threads = threads;
  params.seed = seed;
  // Bounding radius first (from a throwaway problem in a large box).
  double radius = 0.0;
  {
    const Vec3 c = geometry::volume_centroid(mesh.value());
    for (const Vec3& v : mesh.value().vertices) radius = std::max(radius, (v - c).norm());
  }
  const double cell = 2.5 * radius;
  const Vec3 lo = Vec3::Zero(), hi = Vec3::Constant(k * cell);
  const double t_problem = now();
  auto built = build_problem("box.off", geometry::make_box(lo, hi), {{mesh_path, mesh.value(), n + 1}}, params);
  if (!built.ok()) {
    std::fprintf(stderr, "%s\n", built.error().message.c_str());
    return 2;
  }
  const Problem& problem = *built.value();
  std::printf("problem n %d grid %d seconds %.3f\n", n, k, now() - t_problem);

  geometry::Rng rng(seed);
  State grid;
  const int centre = (k / 2) * k * k + (k / 2) * k + k / 2;
  for (int c = 0, placed = 0; c < k * k * k && placed < n; ++c) {
    if (c == centre) continue;
    const Vec3 at = lo + cell * Vec3(c % k + 0.5, (c / k) % k + 0.5, c / (k * k) + 0.5);
    ObjectState o;
    o.candidate = placed;
    o.shape = 0;
    o.pose.rotation = random_turn(problem.shapes[0].rotation, rng, M_PI);
    o.pose.position = at + 0.1 * radius * Vec3(geometry::uniform01(rng) - 0.5, geometry::uniform01(rng) - 0.5, geometry::uniform01(rng) - 0.5);
    grid.objects.push_back(o);
    ++placed;
  }
  grid.unplaced = {n};
  const Vec3 hole = lo + cell * Vec3(k / 2 + 0.5, k / 2 + 0.5, k / 2 + 0.5);

  if (only.empty() || only == "growth") {
    State small = grid;
    for (ObjectState& o : small.objects) o.pose.scale = 0.8;
    Observer observer;
    GrowthStats gs;
    const double t0 = now(), c0 = cpu();
    const State out = grow_iteration(problem, small, 1.0, params, observer, &gs);
    std::printf("growth n %d cpu %.4f seconds %.4f samples %.4f tets %.4f cat %.4f nlp %.4f guard %.4f sites %d grown %d\n", n,
                cpu() - c0, now() - t0, gs.seconds_samples, gs.seconds_tetrahedralize, gs.seconds_constraints, gs.seconds_nlp,
                gs.seconds_guard, gs.points, gs.grown);
  }
  if (only.empty() || only == "local") {
    State small = grid;
    int nearest = 0;
    for (std::size_t j = 0; j < small.objects.size(); ++j)
      if ((small.objects[j].pose.position - hole).norm() < (small.objects[nearest].pose.position - hole).norm())
        nearest = static_cast<int>(j);
    small.objects[nearest].pose.scale = 0.8;
    std::vector<char> active(small.objects.size(), 0);
    active[nearest] = 1;
    Observer observer;
    GrowthStats gs;
    const double t0 = now(), c0 = cpu();
    const State out = grow_iteration(problem, small, 1.0, params, observer, &gs, active);
    std::printf("local n %d cpu %.4f seconds %.4f samples %.4f tets %.4f cat %.4f nlp %.4f guard %.4f sites %d moved %d\n", n,
                cpu() - c0, now() - t0, gs.seconds_samples, gs.seconds_tetrahedralize, gs.seconds_constraints, gs.seconds_nlp,
                gs.seconds_guard, gs.points, moved(small, out));
  }
  if (only.empty() || only == "relaxation") {
    Params p = params;
    p.relax.attempts = 1;
    Observer observer;
    // The relaxation's grids (one per shape, built once per run) outside the timing.
    RelaxationGrids grids;
    grids.get(problem, p, observer);
    std::vector<double> holes_cpu, holes_seconds, insert_cpu, insert_seconds, measured;
    std::vector<Hole> holes;
    State out;
    // Scenes that need more probes than p.fill.probes search a pool kept in
    // step (hole_pool.h), built once per insertion turn: built here outside
    // the timing, and each insertion timed with the pool's update to the
    // state it leaves (what the next search pays), then put back.
    std::unique_ptr<HolePool> pool;
    double pool_seconds = 0.0;
    if (pool_always || wants_hole_pool(grid.objects.size(), p.fill.probes)) {
      const double b0 = now();
      pool = std::make_unique<HolePool>(problem, kProbesPerObject * static_cast<int>(grid.objects.size()), seed);
      pool->sync(grid);
      pool_seconds = now() - b0;
    }
    for (int r = 0; r < repeat; ++r) {
      const double h0 = now(), hc0 = cpu();
      holes = pool ? pool->holes(0.0, 6) : find_holes(problem, grid, p.fill.probes, seed + r, 0.0, 6);
      holes_cpu.push_back(cpu() - hc0), holes_seconds.push_back(now() - h0);
      p.seed = seed + r;
      const double t0 = now(), c0 = cpu();
      out = insert_by_relaxation(problem, grid, p, observer, &grids, pool.get());
      if (pool) pool->sync(out);
      insert_cpu.push_back(cpu() - c0), insert_seconds.push_back(now() - t0);
      if (pool) measured.push_back(static_cast<double>(pool->last_measured())), pool->sync(grid);
    }
    double inner_free = 0.0;
    const double inner_probe_us = inner_probe_microseconds(problem, grid, cell, (k - 1) * cell, seed, &inner_free);
    std::printf("relaxation n %d cpu %.4f seconds %.4f inserted %d moved %d hole_search_cpu %.4f seconds %.4f largest %.4g repeat %d inner_probe_us %.3f inner_free %.4g pool_probes %zu pool_build_seconds %.3f pool_measured %.0f\n",
                n, median(insert_cpu), median(insert_seconds),
                static_cast<int>(out.objects.size()) - static_cast<int>(grid.objects.size()), moved(grid, out),
                median(holes_cpu), median(holes_seconds), holes.empty() ? 0.0 : holes.front().radius, repeat, inner_probe_us, inner_free,
                pool ? pool->probes().size() : std::size_t{0}, pool_seconds, measured.empty() ? 0.0 : median(measured));
  }
  if (only.empty() || only == "fill") {
    Params p = params;
    p.fill.max_rounds = 1;
    Observer observer;
    const double t0 = now(), c0 = cpu();
    const State out = fill_holes(problem, grid, p, observer);
    std::printf("fill n %d cpu %.4f seconds %.4f inserted %d moved %d\n", n, cpu() - c0, now() - t0,
                static_cast<int>(out.objects.size()) - static_cast<int>(grid.objects.size()), moved(grid, out));
  }
  if (only.empty() || only == "fill-alone") {  // the same round without the compaction before it
    Params p = params;
    p.fill.max_rounds = 1;
    p.fill.compaction_steps = 0;
    Observer observer;
    const double t0 = now(), c0 = cpu();
    const State out = fill_holes(problem, grid, p, observer);
    std::printf("fill-alone n %d cpu %.4f seconds %.4f inserted %d moved %d\n", n, cpu() - c0, now() - t0,
                static_cast<int>(out.objects.size()) - static_cast<int>(grid.objects.size()), moved(grid, out));
  }
  return 0;
}
