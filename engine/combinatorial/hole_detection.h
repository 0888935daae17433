#pragma once
// Where the empty balls of a state are (paper §4.6's medial spheres), by one
// of three detectors (issue 12 §1; compared in BENCHMARKS.md "Hole
// detectors"): exact distances at random interior probes; the local maxima
// of the free-space distance field (vdb/free_space.h); the circumspheres of
// a Delaunay tetrahedralization of the surface samples (the paper's CDT
// circumspheres; CGAL's Delaunay, not TetGen's CDT — see README). Every
// detector's radii are exact distances at its centres.

#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace ipack::vdb {
class FreeSpaceField;
}

namespace ipack::engine {

/// An empty ball of the container: inside it, clear of every object.
struct Hole {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;  ///< 0: none found
  bool operator==(const Hole&) const = default;
};

/// Params::fill.hole_detector values.
enum HoleDetector : int {
  kHoleProbes = 0,    ///< exact distances at random interior points
  kHoleField = 1,     ///< the free-space field's maxima, refined exactly
  kHoleDelaunay = 2,  ///< Delaunay circumcentres of the surface samples, refined exactly
};

/// Exact distances to the boundary of a state's free space: the container's
/// and the objects' surfaces (exact closest points, box culling).
class ExactFreeSpace {
 public:
  ExactFreeSpace(const Problem& problem, const State& state);
  ~ExactFreeSpace();
  /// Radius of the largest empty ball centred at x: the distance to the
  /// nearest surface; 0 when x is inside an object (or outside the container,
  /// when `check_container`: probes drawn inside it need not check).
  double radius(const Vec3& x, bool check_container = true) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The largest empty ball among `probe_count` interior points (seeded): for
/// each point outside every object, the distance to the nearest surface (the
/// container's or an object's, exact closest points).
/// The paper takes CDT circumspheres as approximate medial spheres; probing
/// interior points gives the same answer for a dense enough sample and needs
/// no dense tetrahedralization.
/// Probes inside a ball of `exclude` are skipped.
Hole largest_hole(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                  const std::vector<Hole>& exclude = {});

/// Up to `max_count` empty balls among `probe_count` interior points, largest
/// first, each of radius at least `min_radius`, none crossing a larger one
/// (the paper keeps the medial spheres "not covered or crossed by other
/// bigger medial spheres") and none centred in an `exclude` ball.
std::vector<Hole> find_holes(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                             double min_radius, int max_count, const std::vector<Hole>& exclude = {});

/// The balls largest first (stable: ties keep their order), kept when at
/// least min_radius, not centred in an `exclude` ball and not crossing a
/// larger kept one; at most max_count. Every detector's last step.
std::vector<Hole> keep_apart(std::vector<Hole> balls, double min_radius, int max_count, const std::vector<Hole>& exclude);

/// The free-space field of a problem's container, its instances kept in step
/// with the states it is given (only the objects that moved, came or left are
/// updated). Voxel size: the smallest shape radius / params.fill.field_voxels,
/// coarser if the world grid would pass kMaxFieldVoxels.
class FreeSpaceTracker {
 public:
  FreeSpaceTracker(const Problem& problem, const Params& params);
  ~FreeSpaceTracker();
  /// The field of `state` (valid until the next call).
  const vdb::FreeSpaceField& sync(const State& state);
  /// The field's id of problem shape `shape`.
  int field_shape(int shape) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// World grid cap of the tracker (16 bytes a voxel: 1 GB).
inline constexpr long kMaxFieldVoxels = 64L * 1000 * 1000;

/// Holes of the field's maxima: up to `max_count` balls, largest first, of
/// exact radius ≥ min_radius, none crossing a larger one nor centred in an
/// `exclude` ball; each centre climbs the exact distance from its voxel
/// (pattern search, steps from h/2 down to h/16).
std::vector<Hole> field_holes(const Problem& problem, const State& state, const vdb::FreeSpaceField& field,
                              double min_radius, int max_count, const std::vector<Hole>& exclude = {});

/// Holes of the Delaunay tetrahedralization of the objects' surface samples
/// (original level) and the container's: circumcentres inside the free space,
/// with their exact radii, filtered as field_holes.
std::vector<Hole> delaunay_holes(const Problem& problem, const State& state, double min_radius, int max_count,
                                 const std::vector<Hole>& exclude = {});

/// Holes by params.fill.hole_detector, with the tracker's field kept across
/// calls (hole filling's rounds move a few objects each).
class HoleFinder {
 public:
  HoleFinder(const Problem& problem, const Params& params);
  ~HoleFinder();
  std::vector<Hole> find(const State& state, std::uint64_t seed, double min_radius, int max_count,
                         const std::vector<Hole>& exclude = {});
  /// The free-space field of `state` (for the feasibility screen).
  const vdb::FreeSpaceField& field(const State& state);
  FreeSpaceTracker& tracker();

 private:
  const Problem& problem_;
  const Params& params_;
  std::unique_ptr<FreeSpaceTracker> tracker_;
};

}  // namespace ipack::engine
