#pragma once
// A small z-buffer rasterizer for looking at layouts: items in flat-shaded
// colours, the container's far walls in grey so the inside stays visible and
// its edges as lines; beside it, a horizontal cross-section seen from above,
// which shows how the inside is filled where the 3D view shows the outside.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <limits>
#include <string>
#include <vector>

namespace ipack::apps {

struct RenderOptions {
  int width = 1400;   ///< the whole picture; the section, when shown, takes its right 40 %
  int height = 800;
  geometry::Vec3 view_direction{-1.0, -1.6, -1.1};  ///< direction the camera looks along
  bool show_container = true;
  bool show_section = true;
  /// Height of the horizontal cut; NaN: the middle of the container's z range.
  double section_z = std::numeric_limits<double>::quiet_NaN();
};

/// Where the horizontal section of `options` cuts `container`.
double section_height(const geometry::Mesh& container, const RenderOptions& options);

/// Renders `items` (already in world coordinates) inside `container` and
/// writes a PNG file atomically: the shaded view with the section's outline
/// on the container (red), and beside it the section at section_height seen
/// from above (x to the right, y up): items cut in their colours, the
/// container's cut in light grey.
Status render_png(const std::string& path, const geometry::Mesh& container, const std::vector<geometry::Mesh>& items,
                  const RenderOptions& options);

}  // namespace ipack::apps
