#pragma once
// Paper §4.1: random selection up to r·V(C), then a capacity-constrained
// centroidal power diagram of the container gives each object a region whose
// volume is proportional to the object's; objects start at the regions'
// centroids, randomly oriented and shrunk.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "geometry/random.h"

namespace ipack::engine {

/// Statistics of the power diagram, for the report and tests.
struct PlacementStats {
  int selected = 0;               ///< objects selected
  double coverage_target = 0.0;   ///< r used: Σ measure ≤ r·V(C)
  bool hull_measure = false;      ///< the selection counted convex hull volumes (else volumes)
  bool sparse_convex = false;     ///< scene-chosen r = 0.4: all shapes convex, candidates ≤ 0.6 of V(C)
  int interior_samples = 0;       ///< points of the discrete diagram
  double worst_capacity_error = 0.0;  ///< max_j |cell_j − c_j| / c_j after the last round
  int shrunk = 0;                 ///< objects shrunk below the initial scale to start free of overlaps
};

/// The candidates growth starts with, in the order drawn (a shuffle by
/// `rng`), and r. With params.placement.initial_coverage > 0 it is the
/// paper's rule: candidates until Σ V(B) would pass r·V(C). With 0 (the
/// default) the measure comes from the scene: r = 0.3 counted on convex hull
/// volumes, so that spindly or branching shapes, which keep room far beyond
/// their volume from each other, start fewer (issue 11's mixed torus: 113
/// selected by volume jam and stall; r = 0.15 on volumes tripled the
/// result). Convex shapes select as in the paper, and more (r = 0.4) when
/// every shape is convex (solidity ≥ 0.95) and the candidates' volume is at
/// most 0.6 of the container's: growth brings nearly all of them to full size
/// there (polyhedra), while a dense scene (fig12: 0.96) jams with 0.4. (Selecting all when the
/// candidates nearly fill the container was measured and rejected: fig12
/// with random rotations, 11 / 64 against 34 / 64 at r = 0.3, 180 s.)
/// At least one candidate is selected.
std::vector<int> select_for_growth(const Problem& problem, const Params& params, geometry::Rng& rng,
                                   PlacementStats* stats);

/// Solidity class of every shape of `problem` (index into problem.shapes),
/// 0 for the most solid: shapes sorted by solidity (volume / hull volume)
/// from the most solid down, each gap wider than 0.02 between neighbours
/// starts the next class. Shapes whose solidities differ by at most 0.02 so
/// share a class (a run of such steps may span more), so the solid-first
/// order keeps equally solid shapes (all convex ones: 1 up to rounding) in
/// the shuffled order instead of sorting them by float noise.
std::vector<int> solidity_classes(const Problem& problem);

/// Discrete capacity-constrained power diagram over `points`: sites move to
/// their cells' centroids (Lloyd), weights are solved so that cell j holds
/// about capacities[j] points. Returns the site of every cell; `assignment`
/// (optional) receives each point's cell.
/// @param points     interior samples of the region
/// @param capacities wanted point count per cell (sums to points.size())
/// @param sites      initial sites, updated in place
/// @param observer   optional: the Lloyd rounds end early at observer->interrupted()
std::vector<Vec3> capacity_power_diagram(const std::vector<Vec3>& points, const std::vector<double>& capacities,
                                         std::vector<Vec3> sites, const PlacementParams& params,
                                         std::vector<int>* assignment = nullptr, double* worst_error = nullptr,
                                         const Observer* observer = nullptr);

/// Uniform on SO(3) when max_angle >= π (normalised Gaussian quaternion),
/// otherwise a turn by an angle uniform in [0, max_angle] about a uniform axis.
Mat3 random_rotation(geometry::Rng& rng, double max_angle);

/// Start sites of the power diagram: `count` centres of the cells of a
/// regular grid over the container's box (each axis split evenly into cells
/// of about the same size) that lie inside the container, for the coarsest
/// grid giving enough of them (a random subset when there are more). Lloyd steps from random points leave equal cells disordered,
/// which jams equal cubes; a lattice start is a fixed point for a box
/// container (measured on Fig. 12, see README "Design decisions"). Fewer
/// than `count` only for a container too thin for the finest grid tried.
std::vector<Vec3> grid_sites(const Problem& problem, int count, geometry::Rng& rng);

/// Points uniformly distributed inside the container (rejection sampling
/// against the exact side test), seeded.
std::vector<Vec3> interior_samples(const Problem& problem, int count, std::uint64_t seed);

/// Stage 1: selects objects and places them, intersection-free (objects whose
/// start pose would touch a neighbour or the wall are shrunk further). At
/// observer.should_stop() on entry every candidate stays unplaced; when
/// interrupted later the power diagram has fewer Lloyd rounds.
State initial_placement(const Problem& problem, const Params& params, Observer& observer,
                        PlacementStats* stats = nullptr);

}  // namespace ipack::engine
