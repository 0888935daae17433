// ipack render: a picture of a layout, to look at results.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "apps/render_image.h"
#include "engine/layout_io.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/transform.h"

#include <CLI/CLI.hpp>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>

namespace ipack::apps {

namespace {

// Connected components (by shared vertices) as separate meshes, so that a
// merged file of many objects still gets one colour per object.
std::vector<geometry::Mesh> split_components(const geometry::Mesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const geometry::Face& f : mesh.faces) {
    parent[find(f[1])] = find(f[0]);
    parent[find(f[2])] = find(f[0]);
  }
  std::map<int, int> component;
  std::vector<geometry::Mesh> parts;
  std::vector<int> local(mesh.vertices.size(), -1);
  for (const geometry::Face& f : mesh.faces) {
    const int root = find(f[0]);
    auto it = component.emplace(root, int(parts.size())).first;
    if (it->second == int(parts.size())) parts.emplace_back();
    geometry::Mesh& part = parts[it->second];
    geometry::Face g;
    for (int k = 0; k < 3; ++k) {
      if (local[f[k]] < 0) {
        local[f[k]] = int(part.vertices.size());
        part.vertices.push_back(mesh.vertices[f[k]]);
      }
      g[k] = local[f[k]];
    }
    part.faces.push_back(g);
  }
  return parts;
}

// ipack links libpng and no JPEG or other image encoder: any other
// extension would get PNG bytes under a misleading name.
bool is_png_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}

std::string section_note(const geometry::Mesh& container, const RenderOptions& options) {
  if (!options.show_section) return "";
  char text[64];
  std::snprintf(text, sizeof text, ", section at z = %.6g", section_height(container, options));
  return text;
}

}  // namespace

int run_render(int argc, char** argv) {
  CLI::App app{
      "Render a layout to a PNG picture: on the left the items flat-shaded in distinct colours, the\n"
      "container's far walls in grey so the inside stays visible and its edges as lines; on the right\n"
      "(40 % of --width) a horizontal cross-section seen from above (x right, y up), where it cuts\n"
      "marked in red on the container on the left.\n\n"
      "Example:\n"
      "  ipack render out/demo/layout.json --out out/demo/layout.png --view -1,-1.6,-1.1\n"
      "  ipack render --container data/scenes/box.off --items out/demo/grown.ply --out grown.png\n",
      "ipack render"};
  std::string layout_path, out, container_path, items_path;
  std::vector<double> view;
  RenderOptions options;
  app.add_option("layout", layout_path, "layout file (ipack.layout/1)");
  app.add_option("--container,-c", container_path, "instead of a layout: container mesh ...");
  app.add_option("--items", items_path, "... and one mesh of all items (e.g. pack's grown.ply); components get colours");
  app.add_option("--out,-o", out, "PNG file to write (.png; other formats are refused)")->required();
  app.add_option("--width", options.width, "image width in pixels")
      ->capture_default_str()
      ->check(value_in({16, 8000, true}));
  app.add_option("--height", options.height, "image height in pixels")
      ->capture_default_str()
      ->check(value_in({16, 8000, true}));
  app.add_option("--view", view, "viewing direction x,y,z (the camera looks along it)")
      ->delimiter(',')
      ->expected(3)
      ->check(value_in(kAnyFinite));
  bool no_container = false, no_section = false;
  app.add_flag("--no-container", no_container, "do not draw the container's walls");
  app.add_option("--section-z", options.section_z, "height of the cross-section (default: the middle of the container)")
      ->check(value_in(kAnyFinite));
  app.add_flag("--no-section", no_section, "only the 3D view, over the whole --width");
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;
  if (!is_png_name(out)) {
    std::fprintf(stderr, "ipack render: %s: render writes PNG only; give --out a name ending in .png\n", out.c_str());
    return kExitBadInput;
  }
  if (view.size() == 3) options.view_direction = geometry::Vec3(view[0], view[1], view[2]);
  if (options.view_direction.norm() == 0) {
    std::fprintf(stderr, "ipack render: --view must not be zero\n");
    return kExitBadInput;
  }
  options.show_container = !no_container;
  options.show_section = !no_section;

  if (layout_path.empty() == (container_path.empty() || items_path.empty())) {
    std::fprintf(stderr, "ipack render: give a layout file, or --container and --items (not both)\n");
    return kExitBadInput;
  }
  if (layout_path.empty()) {
    auto container = geometry::load_checked_mesh(container_path);
    auto items = container ? geometry::read_mesh(items_path) : Result<geometry::Mesh>(container.error());
    if (!items) {
      std::fprintf(stderr, "ipack render: %s\n", items.error().message.c_str());
      return kExitBadInput;
    }
    const Status written = render_png(out, container.value(), split_components(items.value()), options);
    if (!written) {
      std::fprintf(stderr, "ipack render: %s\n", written.error().message.c_str());
      return kExitBadInput;
    }
    std::printf("%s%s\n", out.c_str(), section_note(container.value(), options).c_str());
    return kExitOk;
  }
  auto layout = engine::read_layout(layout_path);
  if (!layout) {
    std::fprintf(stderr, "ipack render: %s\n", layout.error().message.c_str());
    return kExitBadInput;
  }
  auto container = geometry::load_checked_mesh(engine::resolve_relative(layout_path, layout->container_mesh));
  if (!container) {
    std::fprintf(stderr, "ipack render: %s\n", container.error().message.c_str());
    return kExitBadInput;
  }
  std::map<std::string, geometry::Mesh> meshes;
  std::vector<geometry::Mesh> items;
  for (const engine::LayoutItem& item : layout->items) {
    const std::string path = engine::resolve_relative(layout_path, item.mesh);
    auto it = meshes.find(path);
    if (it == meshes.end()) {
      auto mesh = geometry::load_checked_mesh(path);
      if (!mesh) {
        std::fprintf(stderr, "ipack render: %s\n", mesh.error().message.c_str());
        return kExitBadInput;
      }
      it = meshes.emplace(path, std::move(mesh.value())).first;
    }
    items.push_back({geometry::transformed_vertices(it->second, item.pose), it->second.faces});
  }
  const Status written = render_png(out, container.value(), items, options);
  if (!written) {
    std::fprintf(stderr, "ipack render: %s\n", written.error().message.c_str());
    return kExitBadInput;
  }
  std::printf("%s: %zu items%s\n", out.c_str(), items.size(), section_note(container.value(), options).c_str());
  return kExitOk;
}

}  // namespace ipack::apps
