#include "support/fixtures.h"

#include "geometry/shapes.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sys/wait.h>
#include <unistd.h>

namespace ipack::test {

bool has_violation(const engine::ValidationReport& report, engine::ViolationKind kind, int a, int b) {
  for (const engine::Violation& v : report.violations)
    if (v.kind == kind && v.item_a == a && v.item_b == b) return true;
  return false;
}

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& tag) {
  static int counter = 0;
  path = fs::temp_directory_path() /
         ("ipack_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(path);  // left over by a crashed run that had the same pid
  fs::create_directories(path);
}

TempDir::~TempDir() {
  std::error_code ignored;  // a destructor must not throw; a leftover scratch directory is harmless
  fs::remove_all(path, ignored);
}

std::string TempDir::file(const std::string& name) const { return (path / name).string(); }

std::string TempDir::write(const std::string& name, const std::string& bytes) const {
  const std::string p = file(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

CliRun run_ipack(const std::string& args) {
  const std::string cmd = "'" IPACK_BINARY "' " + args + " 2>&1";
  CliRun run;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.output.append(buffer, n);
  const int status = ::pclose(pipe);
  run.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

geometry::Mesh unit_cube() { return geometry::make_box(geometry::Vec3::Zero(), geometry::Vec3::Ones()); }

engine::Params box_scene_params() {
  engine::Params p;
  p.lod.edge_ratios = {};
  p.growth.sample_spacing = 0.15;
  return p;
}

std::unique_ptr<engine::Problem> cubes_in_unit_box(double side, int count) {
  engine::Params params;
  params.lod.edge_ratios = {};
  auto pr = engine::build_problem("box.off", geometry::make_box(geometry::Vec3::Zero(), geometry::Vec3::Constant(1.0)),
                                  {{"cube.off", geometry::make_cube(side), count}}, params);
  if (!pr.ok()) return nullptr;
  return std::move(pr.value());
}

std::unique_ptr<engine::Problem> box_with_cubes(double big, double small, int small_count) {
  engine::Params params;
  params.lod.edge_ratios = {};
  auto pr = engine::build_problem("box.off", geometry::make_box(geometry::Vec3::Zero(), geometry::Vec3::Constant(1.0)),
                                  {{"big.off", geometry::make_cube(big), 1}, {"small.off", geometry::make_cube(small), small_count}},
                                  params);
  if (!pr.ok()) return nullptr;
  return std::move(pr.value());
}

FillInput fill_input(const geometry::Vec3& box_size, std::vector<engine::ShapeInput> shapes,
                     std::vector<geometry::RigidTransform> poses) {
  FillInput in;
  auto pr = engine::build_problem("box.off", geometry::make_box(geometry::Vec3::Zero(), box_size), std::move(shapes),
                                  box_scene_params());
  if (!pr.ok()) return in;
  in.problem = std::move(pr.value());
  in.poses = std::move(poses);
  const geometry::Vec3& centroid = in.problem->shapes[0].centroid;
  for (std::size_t i = 0; i < in.poses.size(); ++i) {
    engine::ObjectState o;
    o.candidate = static_cast<int>(i);
    o.shape = 0;
    o.pose.rotation = in.poses[i].rotation;
    o.pose.position = in.poses[i].translation + in.poses[i].rotation * centroid;  // the pivot is the centroid
    in.fixed.push_back(o);
  }
  for (int c = static_cast<int>(in.poses.size()); c < static_cast<int>(in.problem->candidates.size()); ++c)
    in.unplaced.push_back(c);
  return in;
}

geometry::Mat3 turn_about_z(double angle) {
  geometry::Mat3 r;
  r << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  return r;
}

geometry::Mesh reversed(geometry::Mesh mesh) {
  geometry::flip_orientation(mesh);
  return mesh;
}

geometry::Mesh box_with_obstacle(double obstacle_side) {
  return geometry::merge_meshes({geometry::make_box(geometry::Vec3::Constant(-1.0), geometry::Vec3::Constant(1.0)),
                        reversed(geometry::make_cube(obstacle_side))});
}

}  // namespace ipack::test
