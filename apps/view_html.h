#pragma once
// `ipack view`: one self-contained HTML page of a layout (three.js inlined,
// no network when it is opened). Each distinct shape's mesh is embedded once
// and drawn instanced by the items' poses, so a page of 1,000 items costs
// 1,000 poses, not 1,000 meshes.

#include "engine/layout_io.h"
#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::apps {

/// One distinct mesh file of the layout.
struct ViewShape {
  std::string name;      ///< shown in the legend (the mesh path as the layout gives it)
  geometry::Mesh mesh;   ///< rest coordinates, as read from the file
};

/// One placed item: which shape, where (world = R·v + t).
struct ViewItem {
  int id = 0;     ///< the layout's item id, shown when the item is picked
  int shape = 0;  ///< index into ViewScene::shapes
  geometry::RigidTransform pose;
};

struct ViewScene {
  std::string title;  ///< e.g. the layout path
  geometry::Mesh container;
  std::vector<ViewShape> shapes;
  std::vector<ViewItem> items;
  std::vector<engine::UnplacedEntry> unplaced;
  double coverage = 0.0;  ///< the layout's stats.coverage (fraction)
};

/// The WebGL library the page inlines: three.js and its OrbitControls.
struct ViewerLibrary {
  std::string three_js;        ///< three.min.js
  std::string orbit_controls;  ///< examples/js/controls/OrbitControls.js
  std::string revision;        ///< three.js REVISION, e.g. "111"
};

/// Reads three.min.js and examples/js/controls/OrbitControls.js from `dir`
/// (Debian's libjs-three: /usr/share/javascript/three).
/// @return the library, or an Io error naming the missing file and the package
Result<ViewerLibrary> load_viewer_library(const std::string& dir);

/// The page: container as a transparent shell with its edges, items in
/// distinct colours (flat-shaded, one instanced draw per shape), orbit
/// controls, a cut plane slider (page.html#cut=F opens it at the fraction F
/// of the container's height), the legend and the list of unplaced objects.
/// The page reports what it drew as attributes of <html> (for tests and
/// scripts): data-ipack-state="done", data-ipack-items (items in the scene),
/// data-ipack-drawn (items drawn by WebGL in the first frame),
/// data-ipack-webgl ("ok" / "unavailable"), data-ipack-pixels (pixels of
/// items in the first frame, of a 64 x 64 sample), data-ipack-unplaced,
/// data-ipack-errors (script errors).
std::string view_html(const ViewScene& scene, const ViewerLibrary& library);

}  // namespace ipack::apps
