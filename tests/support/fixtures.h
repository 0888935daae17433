#pragma once
// Fixtures shared by the test binaries: scratch directories, runs of the built
// ipack binary, and the unit cube several geometry tests start from.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "engine/validate.h"
#include "geometry/mesh.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace ipack::test {

/// A fresh directory under the system temp directory, removed with its content
/// on destruction. The name carries the process id and a per-process counter,
/// so that test cases run in parallel (one process each under ctest) or one
/// after another in the same process never share a directory.
// An observer that keeps every checkpoint the pack driver hands over.
class CheckpointRecorder : public engine::Observer {
 public:
  bool wants_checkpoints() const override { return true; }
  void on_checkpoint(const engine::State& state) override { checkpoints.push_back(state); }
  std::vector<engine::State> checkpoints;
};

struct TempDir {
  /// @param tag readable part of the directory name (which test made it)
  explicit TempDir(const std::string& tag);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// @param name file name inside the directory
  /// @return its path (the file is not created)
  std::string file(const std::string& name) const;
  /// Writes `bytes` verbatim (binary mode) to `name` inside the directory.
  /// @param name file name inside the directory
  /// @param bytes the whole content
  /// @return the written file's path
  std::string write(const std::string& name, const std::string& bytes) const;

  std::filesystem::path path;  ///< the directory, created by the constructor
};

/// The report holds a violation of `kind` between items a and b (b = -1:
/// the container), in that order.
bool has_violation(const engine::ValidationReport& report, engine::ViolationKind kind, int a, int b);

/// Engine parameters for the small box-and-cube scenes of the engine tests:
/// no LOD chain (boxes have nothing to simplify) and samples every 0.15 radii.
engine::Params box_scene_params();

/// @return `count` axis-aligned cubes of `side` as candidates of the unit box
///         [0,1]^3, no LOD chain (null if the problem cannot be built)
std::unique_ptr<engine::Problem> cubes_in_unit_box(double side, int count);

/// @return the unit box with one cube of side `big` (shape 0, "big.off") and
///         `small_count` cubes of side `small` (shape 1, "small.off"), no LOD
///         chain (null if the problem cannot be built)
std::unique_ptr<engine::Problem> box_with_cubes(double big, double small, int small_count);

/// A layout to fill, as fill_layout takes it: the problem, its items as
/// objects at scale 1 and their poses as a layout file has them.
struct FillInput {
  std::unique_ptr<engine::Problem> problem;        ///< null when it cannot be built
  std::vector<engine::ObjectState> fixed;          ///< candidates 0 .. poses.size()-1, all of shape 0
  std::vector<geometry::RigidTransform> poses;     ///< world = R·v + t of each fixed item
  std::vector<int> unplaced;                       ///< the other candidates
};

/// The box [0, box_size] with `shapes` (box_scene_params()); the first
/// poses.size() candidates, which must be of shapes[0], are fixed at `poses`.
FillInput fill_input(const geometry::Vec3& box_size, std::vector<engine::ShapeInput> shapes,
                     std::vector<geometry::RigidTransform> poses);

/// @return the rotation by `angle` radians about z
geometry::Mat3 turn_about_z(double angle);

/// @param path file to read
/// @return its whole content, "" when it cannot be opened
std::string read_text(const std::filesystem::path& path);

/// What one run of the ipack binary did.
struct CliRun {
  int exit_code = -1;  ///< process exit code; -1 if it did not exit normally
  std::string output;  ///< stdout and stderr together, in the order written
};

/// The repository's data/scenes/ folder, with its trailing '/' (an inline
/// variable: initialized before the constants of any file that includes this).
inline const std::string kScenes = std::string(IPACK_SOURCE_DIR) + "/data/scenes/";

/// True when `part` occurs in `text` (a run's output, a file's content).
inline bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// Runs the built ipack binary (IPACK_BINARY) through the shell and waits for it.
/// @param args command-line arguments, already quoted for the shell
/// @return its exit code and everything it printed
CliRun run_ipack(const std::string& args);

/// @return the cube [0,1]^3 from geometry::make_box: corner k has x, y, z from
///         bits 0, 1, 2 of k; outward faces, two triangles per side
geometry::Mesh unit_cube();

/// @return `mesh` with every face reversed: as an inner shell of another
///         mesh it bounds a cavity or an obstacle
geometry::Mesh reversed(geometry::Mesh mesh);

/// The box [-1,1]^3 with a reversed inner cube of side `obstacle_side` at the
/// origin: a build volume with a keep-out region in its middle.
geometry::Mesh box_with_obstacle(double obstacle_side);

}  // namespace ipack::test
