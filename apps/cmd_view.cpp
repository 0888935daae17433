// ipack view: a layout as one self-contained HTML page, to turn in a browser.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "apps/view_html.h"
#include "engine/layout_io.h"
#include "geometry/mesh_io.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>

#ifndef IPACK_THREE_DIR
#define IPACK_THREE_DIR "/usr/share/javascript/three"
#endif

namespace ipack::apps {

namespace {

// The layout's meshes, each file read once: items of one file share a shape.
Result<ViewScene> load_view_scene(const std::string& layout_path) {
  auto layout = engine::read_layout(layout_path);
  if (!layout) return layout.error();
  ViewScene scene;
  scene.title = layout_path;
  scene.coverage = layout->stats.coverage;
  scene.unplaced = layout->unplaced;
  auto container = geometry::read_mesh(engine::resolve_relative(layout_path, layout->container_mesh));
  if (!container) return container.error();
  scene.container = std::move(container.value());
  std::map<std::string, int> shape_of;
  for (const engine::LayoutItem& item : layout->items) {
    auto [it, added] = shape_of.emplace(item.mesh, int(scene.shapes.size()));
    if (added) {
      auto mesh = geometry::read_mesh(engine::resolve_relative(layout_path, item.mesh));
      if (!mesh) return mesh.error();
      scene.shapes.push_back({item.mesh, std::move(mesh.value())});
    }
    scene.items.push_back({item.id, it->second, item.pose});
  }
  return scene;
}

}  // namespace

int run_view(int argc, char** argv) {
  CLI::App app{
      "Write a layout as one self-contained HTML page: the container as a transparent shell, the\n"
      "items in colours, orbit controls, a cut plane and the list of objects not placed. The page\n"
      "needs no network: three.js r111 (Debian's libjs-three, read from IPACK_THREE_DIR or\n"
      "" IPACK_THREE_DIR ") is inlined; each distinct mesh is stored once and drawn instanced.\n\n"
      "Example:\n"
      "  ipack view out/demo/layout.json --out out/demo/view.html && chromium out/demo/view.html\n",
      "ipack view"};
  std::string layout_path, out;
  app.add_option("layout", layout_path, "layout file (ipack.layout/1)")->required();
  app.add_option("--out,-o", out, "HTML file to write")->required();
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  const char* three_dir = std::getenv("IPACK_THREE_DIR");
  auto library = load_viewer_library(three_dir && *three_dir ? three_dir : IPACK_THREE_DIR);
  if (!library) {
    std::fprintf(stderr, "ipack view: %s\n", library.error().message.c_str());
    return kExitBadInput;
  }
  auto scene = load_view_scene(layout_path);
  if (!scene) {
    std::fprintf(stderr, "ipack view: %s\n", scene.error().message.c_str());
    return kExitBadInput;
  }
  const Status written = engine::write_file_atomically(out, view_html(scene.value(), library.value()));
  if (!written) {
    std::fprintf(stderr, "ipack view: %s\n", written.error().message.c_str());
    return kExitBadInput;
  }
  std::printf("%s: %zu items, %zu distinct meshes (three.js r%s inlined)\n", out.c_str(), scene->items.size(),
              scene->shapes.size(), library->revision.c_str());
  return kExitOk;
}

}  // namespace ipack::apps
