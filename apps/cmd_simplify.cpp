// ipack simplify: Lindstrom–Turk decimation of one mesh, the same
// simplification the solver uses for its levels of detail.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "geometry/lod.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <optional>

namespace ipack::apps {

int run_simplify(int argc, char** argv) {
  CLI::App app{
      "Decimate a closed triangle mesh with the Lindstrom-Turk cost and placement (volume preserving)\n"
      "to a target vertex count or a fraction of its vertices. The input is checked first.\n\n"
      "Example:\n"
      "  ipack simplify bunny.off bunny_2k.off --vertices 2000\n"
      "  ipack simplify part.stl part_half.ply --ratio 0.5\n",
      "ipack simplify"};
  std::string in, out;
  int vertices = 0;
  double ratio = 0.0;
  app.add_option("input", in, "mesh to simplify (.off .obj .stl .ply .3mf)")->required();
  app.add_option("output", out, "mesh to write (.off .obj .stl .ply .3mf)")->required();
  auto* by_count =
      app.add_option("--vertices", vertices, "target number of vertices (>= 4)")->check(value_in({4, 1 << 30, true}));
  auto* by_ratio =
      app.add_option("--ratio", ratio, "fraction of the vertices to keep, in (0, 1]")->check(value_in(kAnyFinite));
  by_count->excludes(by_ratio);
  by_ratio->excludes(by_count);
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;
  if (by_count->count() == 0 && by_ratio->count() == 0) {
    std::fprintf(stderr, "ipack simplify: give --vertices N or --ratio R (see --help)\n");
    return kExitBadInput;
  }
  if (by_ratio->count() && !(ratio > 0.0 && ratio <= 1.0)) {
    std::fprintf(stderr, "ipack simplify: --ratio %g is not in (0, 1]\n", ratio);
    return kExitBadInput;
  }

  std::vector<std::string> warnings;
  auto mesh = geometry::load_checked_mesh(in, &warnings);
  for (const std::string& w : warnings) std::fprintf(stderr, "ipack simplify: warning: %s\n", w.c_str());
  if (!mesh) {
    std::fprintf(stderr, "ipack simplify: %s\n", mesh.error().message.c_str());
    return kExitBadInput;
  }
  const int before = int(mesh->vertices.size());
  if (by_ratio->count()) vertices = std::max(4, int(std::lround(ratio * before)));

  auto simplified = geometry::simplify_mesh(*mesh, vertices);
  if (!simplified) {
    std::fprintf(stderr, "ipack simplify: %s: %s\n", in.c_str(), simplified.error().message.c_str());
    return kExitBadInput;
  }
  const Status written = geometry::write_mesh(out, *simplified);
  if (!written) {
    std::fprintf(stderr, "ipack simplify: %s\n", written.error().message.c_str());
    return kExitBadInput;
  }
  const double v0 = geometry::signed_volume(*mesh), v1 = geometry::signed_volume(*simplified);
  std::printf("%s: %d -> %zu vertices, %zu faces, volume %.6g -> %.6g (%+.2f%%)\n", out.c_str(), before,
              simplified->vertices.size(), simplified->faces.size(), v0, v1, v0 != 0 ? 100.0 * (v1 - v0) / v0 : 0.0);
  return kExitOk;
}

}  // namespace ipack::apps
