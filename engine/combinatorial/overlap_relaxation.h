#pragma once
// Overlap relaxation (our addition, not in the paper): objects move rigidly
// — scale kept — to minimize how deep they press into one another and into
// the container's wall. Each object's surface samples read the signed
// distance grids of the objects near them (vdb::DistanceGrid, in rest
// coordinates) and of the container; the penalty of a sample closer than
// `margin` to another surface is the squared shortfall, and L-BFGS (NLopt)
// minimizes the sum over translations and rotation vectors. Zero energy
// means every sample keeps the margin; the exact test decides the rest.
//
// Why: growth jams at 33-37 % coverage on fig10a's bunnies and hole filling
// finds only thin gaps; a newcomer put at full size into the largest gap
// and relaxed with everyone else makes the others shift it room (the
// overlap-minimization moves of irregular nesting), where growth in fixed
// cells cannot.

#include "engine/combinatorial/grid_bounds.h"
#include "engine/observer.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "vdb/distance_grid.h"

#include <limits>
#include <optional>
#include <vector>

namespace ipack::engine {

/// A pair whose clearance a relaxation widens: objects a and b of the
/// state, b = -1 for the container's wall.
struct WidenedPair {
  int a = -1, b = -1;
  double factor = 1.0;
};

struct RelaxationResult {
  State state;          ///< the objects after relaxation (contacts of moved ones cleared)
  double energy = 0.0;  ///< Σ weight · shortfall² at the end (0: every sample keeps the margin)
  double deepest = 0.0; ///< the largest shortfall of one sample, length units, widened terms' included (0 when energy is 0)
  bool settled = false; ///< no sample deeper than 3/4 of the margin into another surface's margin
  /// Not settled, and stopped before its budget: a guided round left a
  /// deep overlap (past two margins) with its energy as it was.
  bool jammed = false;
  int evaluations = 0;
  /// Directed pairs (one body's samples in another's field) read by the
  /// minimizations' evaluations, summed: a pair found silent whose bodies
  /// hold still is not read again (its reads follow the bodies that move).
  long long pairs_read = 0;
};

class OverlapRelaxation {
 public:
  /// Builds a distance grid and surface samples per shape and one for the
  /// container (none for an axis-aligned box container, whose distance is
  /// exact): `voxels_per_radius` grid points per bounding radius (twice
  /// that for a shape whose grid at that resolution reads its own surface
  /// more than half the margin outside at the 99th percentile: sharp edges
  /// and thin parts, where the exact test would find crossings the grid
  /// does not see),
  /// samples `sample_spacing` bounding radii apart; the margin is
  /// `margin` times the smallest shape's bounding radius.
  /// @param observer optional: at observer->interrupted() the construction
  ///        stops early and the relaxation is not ready() (building the
  ///        grids of a large container takes seconds)
  OverlapRelaxation(const Problem& problem, double voxels_per_radius, double sample_spacing, double margin,
                    const Observer* observer = nullptr);

  /// Every grid was built: energy() and relax() may be called (false only
  /// after an interrupted construction).
  bool ready() const { return ready_; }

  /// Σ weight · shortfall² of a state (nothing moves).
  /// @param ceiling a plane z = ceiling that counts as a wall too (strip
  ///        packing lowers it; infinity: none)
  double energy(const State& state, double ceiling = kNoCeiling) const;

  /// The terms of energy() that involve an object with involved[j] != 0
  /// (its samples in any field, any sample in its field, its wall term):
  /// what a change of those objects can change, at the cost of their
  /// neighbourhood only.
  double energy_of(const State& state, const std::vector<char>& involved, double ceiling = kNoCeiling) const;

  /// Minimizes the energy over the rigid motions of the objects with
  /// movable[j] != 0 (the others hold still), up to `max_evaluations`
  /// energy evaluations: interior points alone first, then every sample,
  /// then rounds in which the pairs still overlapping weigh more. Stops
  /// once settled (RelaxationResult::settled). Only terms that involve a
  /// movable object count (energy_of): pairs of held objects and their walls
  /// are left as they are, and held objects beyond the movable ones' reach
  /// are not read at all, so the cost follows the movable set.
  /// @param observer optional: counts kWorkPerRelaxEvaluation work per
  ///        evaluation (engine/work_units.h); the relaxation stops early at observer->should_stop()
  /// @param ceiling as for energy(): samples keep the wall margin below it
  /// @param margin the clearance asked between surfaces in this relaxation,
  ///        at most margin() (0: margin()); a smaller one where the room is tight
  /// @param widened pairs the exact test found crossing where the grids saw
  ///        none (the grids' trilinear error at sharp edges reaches the
  ///        margin; thin parts between samples): each asks `factor` times the
  ///        margin, and counts as settled within 3/4 of the plain margin of
  ///        that (factor − 3/4 margins apart as far as the grids tell)
  RelaxationResult relax(const State& state, const std::vector<char>& movable, int max_evaluations,
                         Observer* observer = nullptr, double ceiling = kNoCeiling, double margin = 0.0,
                         const std::vector<WidenedPair>& widened = {}) const;

  static constexpr double kNoCeiling = std::numeric_limits<double>::infinity();

  /// The evaluation's broad phase by sample clusters (on by default): a
  /// cluster of kClusterSize samples is tested against a neighbour's ball
  /// and grid bounds before any of its samples. Off, every sample is tested
  /// alone: the same energy and gradient bit for bit, only slower — the
  /// reference the tests and bench measurements compare against.
  void set_cluster_screen(bool on) { cluster_screen_ = on; }

  double margin() const { return margin_; }
  /// The spacing of shape `shape`'s distance grid (see the constructor).
  double grid_voxel(int shape) const { return grids_[shape].voxel_size(); }

 private:
  struct Body;
  struct Run;
  /// Per object pair (row-major, n × n, symmetric) and per object against the wall.
  struct Penalties {
    std::vector<double> pair, wall;
  };
  /// What the last evaluation of a run found silent: the directed pairs
  /// (row-major, n × n: body i's samples in body j's field) and the wall
  /// terms that added nothing, at the poses it read. An evaluation skips a
  /// silent term of bodies that hold those poses bit for bit (L-BFGS leaves
  /// a body whose gradient is zero exactly where it is): it would add
  /// nothing again, so the cost follows the bodies that move.
  struct SilentTerms {
    std::vector<char> pair, wall;
    std::vector<Vec3> position;
    std::vector<Mat3> rotation;
    long long opened = 0;  ///< directed pairs read, summed over the evaluations
    bool same(std::size_t i, const Vec3& p, const Mat3& r) const {
      return i < position.size() && position[i] == p && rotation[i] == r;
    }
  };
  /// What an evaluation counts.
  struct Scoring {
    bool volume_only = false;           ///< interior points alone (a shape without any keeps its surface samples)
    const Penalties* weights = nullptr; ///< factors per pair and per wall term (1 when null)
    const Penalties* widen = nullptr;   ///< margin factors per pair and per wall term (1 when null)
    double ceiling = kNoCeiling;        ///< the plane z = ceiling is a wall too
    double margin = 0.0;                ///< the clearance asked (margin_ or less)
    /// Optional, read and renewed by the evaluation; valid only for the
    /// same bodies and the same scoring (volume_only, widen, margin).
    SilentTerms* silent = nullptr;
  };
  /// The energy of `bodies` and optionally its gradient (world force and
  /// torque per body), the deepest shortfall (length units, a widened
  /// term's too) and each pair's unweighted share. Terms between two
  /// held bodies are left out.
  double evaluate(const std::vector<Body>& bodies, const Scoring& scoring, std::vector<Vec3>* force,
                  std::vector<Vec3>* torque, double* deepest, Penalties* overlap) const;
  Body body_of(const ObjectState& o) const;
  std::vector<Body> bodies_of(const State& state) const;
  /// The margin factors of `widened` (object indices) for the context
  /// bodies `index` (body -> object of a state of `objects` objects); empty
  /// when nothing is widened.
  static Penalties widening_of(const std::vector<WidenedPair>& widened, const std::vector<int>& index,
                               std::size_t objects);
  /// The bodies of `state` a change of the `free` ones involves: the free
  /// ones and the held ones whose ball comes within `slack` plus the margin
  /// of a free one's, in index order, with Body::held set; `index` gets
  /// their indices in `state`.
  std::vector<Body> context_of(const State& state, const std::vector<char>& free, double slack,
                               std::vector<int>* index) const;
  /// A spatial cluster of one shape's samples: samples_[shape][begin, end),
  /// surface samples or interior points only, within `radius` of `centre`
  /// (rest coordinates minus the centroid). The evaluation's broad phase
  /// tests a cluster against a neighbour before any of its samples.
  struct SampleCluster {
    Vec3 centre = Vec3::Zero();
    double radius = 0.0;
    std::size_t begin = 0, end = 0;
  };
  static constexpr std::size_t kClusterSize = 16;
  /// Reorders samples[begin, end) into clusters of at most kClusterSize
  /// (median splits along the widest axis), appended to `clusters`.
  static void cluster_samples(std::vector<Vec3>& samples, std::size_t begin, std::size_t end,
                              std::vector<SampleCluster>& clusters);
  /// Whether a sample within `spread` of `centre` (world) may come closer
  /// than `m` to b's surface: its ball reaches b's, and b's grid reads less
  /// than `m` somewhere in the box around it (GridBounds::lower).
  bool cluster_reaches(const Body& b, const Vec3& centre, double spread, double m) const;
  /// Whether a sample within `spread` of `centre` may come closer than
  /// `mw` to the container's wall or to the plane z = ceiling.
  bool cluster_reaches_wall(const Vec3& centre, double spread, double mw, double ceiling) const;
  /// Signed distance to the container's surface (negative inside) and its gradient (may be null).
  double container_distance(const Vec3& p, Vec3* gradient) const;

  const Problem& problem_;
  std::vector<vdb::DistanceGrid> grids_;          ///< per shape, rest coordinates
  std::vector<GridBounds> bounds_;                ///< per shape, of grids_: the broad phase of a sample's pair terms
  std::vector<std::size_t> surface_counts_;       ///< per shape: how many of samples_ lie on the surface
  std::vector<std::vector<SampleCluster>> clusters_;  ///< per shape: of samples_, the surface's first
  std::vector<std::vector<Vec3>> samples_;        ///< per shape: surface samples, then interior points; rest coordinates minus the centroid
  vdb::DistanceGrid container_grid_;             ///< exact to the largest radius inside, so a body's centre tells whether any sample can reach the wall
  GridBounds container_bounds_;                  ///< of container_grid_: the broad phase of a sample's wall term
  std::optional<geometry::Box3> box_;            ///< the container when it is an axis-aligned box (then no grid)
  double margin_ = 0.0;
  /// The asked clearances (Problem::asked_clearance, asked_wall_clearance):
  /// the margin is kept beyond them, so a settled state keeps them.
  double item_gap_ = 0.0;
  double wall_gap_ = 0.0;
  bool ready_ = false;
  bool cluster_screen_ = true;
};

}  // namespace ipack::engine
