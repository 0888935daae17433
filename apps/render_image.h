#pragma once
// A small z-buffer rasterizer for looking at layouts: items in flat-shaded
// colours, the container's far walls in grey so the inside stays visible.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::apps {

struct RenderOptions {
  int width = 1000;
  int height = 800;
  geometry::Vec3 view_direction{-1.0, -1.6, -1.1};  ///< direction the camera looks along
  bool show_container = true;
};

/// Renders `items` (already in world coordinates) inside `container` and
/// writes a PNG file atomically.
Status render_png(const std::string& path, const geometry::Mesh& container, const std::vector<geometry::Mesh>& items,
                  const RenderOptions& options);

}  // namespace ipack::apps
