#pragma once
// The fill driver (`ipack fill`): new objects into the holes of an existing
// layout. A fast insertion loop, not the pack pipeline: the largest hole
// left (hole_source.h) takes the largest unplaced shape that fits there at
// full size — at its centre, at the first of K random turns that the exact
// check against its neighbours passes, or, when none does, after growing
// alone in its cell among its neighbours (enlarge_group) up to full size —
// and the holes near it are re-measured. Repeated while holes, candidates
// and budget remain. With move_near, the holes that took nothing are then
// offered again, largest first, to a newcomer for which the items within
// reach of the hole shift and turn rigidly to make room (near_insertion.h).
// Items move only there; those that do not come back bit for bit.

#include "engine/fill/settle.h"
#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "engine/validate.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ipack::engine {

/// Where holes come from (hole_source.h).
enum class HoleSourceKind {
  kField,   ///< the free-space distance field's medial balls (field_holes.h)
  kProbes,  ///< a probe grid with level-set bounds, exact at the top (probe_holes.h)
};

struct FillLayoutParams {
  HoleSourceKind holes = HoleSourceKind::kField;  ///< the hole finder
  double field_voxel = 1.0;      ///< the field's voxel, times the smallest candidate's bounding radius (1,000-item grid: 0.33 took 115 s to build, 1.0 5 s)
  int turns = 16;                ///< random turns tried at full size at a hole's centre, per shape
  int growth_iterations = 12;    ///< growth steps of a newcomer alone in its cell when no turn fits (0: never grow)
  int growth_turns = 8;          ///< turns whose largest free scale picks the growth's start
  double size_ratio = 1.0;       ///< a shape is tried in a hole when its volume's ball radius ≤ this × the hole's
  int shapes_per_hole = 3;       ///< distinct unplaced shapes tried per hole, largest first
  double probe_spacing = 1.0;    ///< hole probes' grid step, times the smallest candidate's bounding radius
  std::uint64_t seed = 1;        ///< turns and probe jitter
  /// --move near: when neither a turn nor growth fits, the items within
  /// reach of the hole move rigidly to make room (near_insertion.h).
  bool move_near = false;
  double near_size_ratio = 1.25;  ///< with move_near: a shape is tried in a hole when its volume's ball radius ≤ this × the hole's (tighter holes than size_ratio)
  double near_reach = 1.0;        ///< items within the hole's radius plus this × the newcomer's bounding radius of its centre move
  int near_movers = 12;           ///< at most this many items move per insertion, the closest to the hole
  int near_evaluations = 400;     ///< energy evaluations per relaxation
  int near_shapes = 1;            ///< distinct shapes tried by moving items, per hole, largest first
  double near_margin = 0.03;      ///< the relaxation's clearance, times the smallest shape's bounding radius (NearMoveParams::margin)
  /// Newcomers that fit at once or by growth fall and slide (settle.h)
  /// before they are added, so that the room they leave in their hole is
  /// offered again (the large pack; `ipack fill` keeps them where they fit).
  bool settle = false;
  SettleParams settling;
};

/// One object inserted.
struct InsertionRecord {
  int candidate = -1;
  double seconds = 0.0;      ///< wall time since the previous insertion (holes that failed in between included)
  double hole_radius = 0.0;  ///< of the hole it went into
  bool grown = false;        ///< reached full size by growing in its cell (else it fitted at once)
  bool near = false;         ///< went in after items near the hole moved (move_near)
  std::vector<int> moved;    ///< state.objects indices of the items that moved for it (ascending)
};

struct FillLayoutResult {
  State state;               ///< the fixed objects first (unchanged, in order), then the newcomers at scale 1
  int fixed = 0;             ///< how many of state.objects are the fixed ones
  int holes_found = 0;       ///< holes, pairwise apart, that could take the smallest candidate at the start
  int holes_tried = 0;       ///< holes offered to candidates (with move_near, a hole offered again in the near pass counts again)
  int growth_attempts = 0;   ///< holes where a newcomer grew in its cell
  int near_attempts = 0;     ///< relaxations of a newcomer with the items near its hole (move_near)
  int near_settled = 0;      ///< ... that reached no overlap (the exact test then decided)
  int near_rescued = 0;      ///< ... kept after widening rounds (the first exact test refused them)
  /// Per fixed item: 1 when it moved (move_near). A moved item's pose is
  /// state.objects[i].pose.rigid(centroid); the others keep their input pose.
  std::vector<char> moved;
  std::vector<InsertionRecord> insertions;
  double volume_added = 0.0;
  double seconds_holes = 0.0;      ///< placing the scene and measuring the probes
  double seconds_inserting = 0.0;  ///< the insertion loop
  StopReason stop_reason = StopReason::kNone;
};

/// The progress line's numbers.
struct FillProgress {
  int holes_left = 0;     ///< holes, pairwise apart, that could still take the smallest candidate (near pass: holes left to offer again)
  bool near_pass = false; ///< move_near's second pass over the holes that took nothing
  int inserted = 0;
  int holes_tried = 0;
  int unplaced = 0;       ///< candidates left
  int fixed = 0;          ///< the fixed items
  double volume_added = 0.0;  ///< by the newcomers so far
  double seconds = 0.0;   ///< since the loop began
  double rate = 0.0;      ///< insertions per second so far
  double eta = -1.0;      ///< seconds until the holes left are tried at the current pace (< 0: unknown)
};

/// An observer that also takes fill's progress.
class FillObserver : public Observer {
 public:
  virtual void on_fill_progress(const FillProgress&) {}
};

/// Fills holes of the layout made of `fixed` with candidates of `unplaced`.
/// @param problem     the container and the shapes of fixed and new objects
/// @param fixed       the layout's items as objects at scale 1 (shape and candidate set), in order
/// @param fixed_poses their transforms exactly as read (world = R·v + t): every check uses these
/// @param unplaced    candidates to insert (Problem::candidates indices)
/// @param params      growth settings of the fallback growth, relax settings of move_near, the clearance
/// @return intersection-free at problem.solver_clearance() between newcomers and everything else
///         (checked exactly); returns at observer.should_stop() after the insertion under way.
///         Work counted (Observer::add_work, reproducible budget): one unit per exact free check
///         of a newcomer's turn or scale, the growth's steps, the relaxation's evaluations
FillLayoutResult fill_layout(const Problem& problem, const std::vector<ObjectState>& fixed,
                             const std::vector<geometry::RigidTransform>& fixed_poses, const std::vector<int>& unplaced,
                             const FillLayoutParams& fill, const Params& params, FillObserver& observer);
/// The same with any observer, fill's progress going to `progress` (the large pack's stages).
FillLayoutResult fill_layout(const Problem& problem, const std::vector<ObjectState>& fixed,
                             const std::vector<geometry::RigidTransform>& fixed_poses, const std::vector<int>& unplaced,
                             const FillLayoutParams& fill, const Params& params, Observer& observer,
                             const std::function<void(const FillProgress&)>& progress);

/// "48 inserted (30 at once, 10 grown in 25 growth attempts, 8 by moving
/// items in 40 tries), 120 holes tried": how the holes went, for a stage's
/// progress message.
std::string fill_summary(const FillLayoutResult& result);

/// Item j's pose as the layout will define it: fixed_poses[j] for a fixed
/// item that did not move, else state.objects[j].pose.rigid(centroid).
geometry::RigidTransform item_pose(const Problem& problem, const FillLayoutResult& result,
                                   const std::vector<geometry::RigidTransform>& fixed_poses, std::size_t j);

/// The finish: certifies the items as the layout will define them
/// (item_pose: the fixed ones that did not move at `fixed_poses`) and
/// drops the newcomer the violations blame most until it passes. Fixed items
/// are never dropped: if a violation between fixed items remains, the
/// report is returned uncertified.
/// @param options clearance and threads of the check (rotation modes are not checked)
/// @return the final report; `result` loses the newcomers it dropped (counted in *dropped)
ValidationReport certify_fill(const Problem& problem, FillLayoutResult& result,
                              const std::vector<geometry::RigidTransform>& fixed_poses, const ValidateOptions& options,
                              int* dropped);

}  // namespace ipack::engine
