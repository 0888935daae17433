#pragma once
// Scene description for `ipack pack`, from a JSON file or from the
// --container/--object flags. Format (paths relative to the scene file):
//   {"container": "box.off",
//    "objects": [{"mesh": "cube.off", "count": 40}, {"mesh": "bunny.off", "count": 5, "rotation": "z"}],
//    "seed": 1, "time_limit": 120, "work_limit": 5000,
//    "params": {"initial_coverage": 0.3, "iterations_per_barrier": 4}}
// Strip packing: "footprint": [W, D] (and optionally "max_height": H) in
// place of "container". `ipack fill`: "layout": "LAYOUT.json" in place of "container".
// "params" keys are the long flag names with '_' for '-'; a flag given on the
// command line wins over the scene's value.

#include "engine/params.h"
#include "engine/rotation_mode.h"
#include "geometry/result.h"

#include <functional>
#include <string>
#include <vector>

namespace ipack::apps {

struct SceneObject {
  std::string mesh;
  int count = 1;
  engine::RotationMode rotation = engine::RotationMode::kFree;  ///< "rotation" / MESH:...:rot=MODE
};

struct Scene {
  std::string container;  ///< empty for strip packing
  std::vector<SceneObject> objects;
  /// Strip packing (pack --minimize-height): "footprint": [W, D] instead of
  /// "container", and optionally "max_height": H. Empty: a container run.
  std::vector<double> footprint;
  double max_height = 0.0;  ///< 0: no bound
  /// `ipack fill`: "layout": the layout whose holes the objects fill, in
  /// place of "container" (resolved against the scene file). Empty otherwise.
  std::string layout;
};

/// Parses MESH[:COUNT][:rot=free|z|none] arguments (a Windows-style "C:\..."
/// drive is not split). With `strip` (pack --minimize-height) there is no
/// container: `container` must be empty.
Result<Scene> scene_from_arguments(const std::string& container, const std::vector<std::string>& objects,
                                   bool strip = false);

/// Reads a scene file. Settings it holds are applied to `params`,
/// `time_limit` ("time_limit", seconds) and `work_limit` ("work_limit", whole
/// work units) unless `given(flag)` says the flag was on the command line.
Result<Scene> read_scene(const std::string& path, engine::Params& params, double* time_limit, long long* work_limit,
                         const std::function<bool(const std::string&)>& given);

}  // namespace ipack::apps
