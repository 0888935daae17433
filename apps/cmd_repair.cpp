// ipack repair: make a slightly broken mesh (scan, CAD export) a closed,
// manifold, outward, self-intersection-free solid, say exactly what changed,
// and refuse what cannot be made one.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "geometry/file_io.h"
#include "geometry/mesh_io.h"
#include "geometry/mesh_repair.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

namespace ipack::apps {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// A clean input is copied byte for byte when the format stays the same, so
/// that "unchanged" is true of the file and not only of the numbers.
Status write_output(const std::string& in, const std::string& out, const geometry::Mesh& mesh, bool changed) {
  if (changed || lower_extension(in) != lower_extension(out)) return geometry::write_mesh(out, mesh);
  Result<std::string> bytes = geometry::read_input_file(in, geometry::kMaxMeshFileBytes, "mesh file");
  if (!bytes) return bytes.error();
  return geometry::write_file_atomically(out, *bytes);
}

}  // namespace

int run_repair(int argc, char** argv) {
  CLI::App app{
      "Repair a mesh so that `ipack info` accepts it, with CGAL's Polygon Mesh Processing: merge duplicate\n"
      "vertices, remove duplicate and degenerate (zero-area) faces, split non-manifold vertices, stitch\n"
      "coincident borders, close small holes (minimal-area patches: a planar hole stays planar), remove\n"
      "self-intersections where CGAL can (local re-filling, then autorefinement), orient outward.\n"
      "Prints what changed: vertices merged, faces removed/added/reversed, holes closed, volume before\n"
      "and after. A mesh that is already clean is written unchanged (copied byte for byte when IN and\n"
      "OUT have the same format). A mesh that cannot be made a closed, manifold, self-intersection-free\n"
      "solid is refused (exit 2) with the defect that is left; nothing is written then.",
      "ipack repair"};
  std::string in, out;
  geometry::RepairParams params;
  app.add_option("input", in, "mesh to repair (.off .obj .stl .ply)")->required();
  app.add_option("output", out, "repaired mesh to write (.off .obj .ply exact; .stl rounds to floats; .3mf)")
      ->required();
  app.add_option("--max-hole-area", params.max_hole_area_fraction,
                 "close holes only while their patches cover at most this fraction of the closed surface "
                 "(all holes together; 0.25 closes a cube with one face missing, not one with two)")
      ->capture_default_str()
      ->check(value_in({0.0, 1.0, false}));
  app.footer(
      "examples:\n"
      "  ipack repair scan.stl scan_fixed.off\n"
      "  ipack pack --container box.off --object scan.stl:10 --repair --out result   (repairs in memory)\n"
      "exit codes: 0 written (repaired or already clean), 2 unreadable or cannot be repaired");
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  Result<geometry::Mesh> mesh = geometry::read_mesh(in);
  if (!mesh) {
    std::fprintf(stderr, "ipack repair: %s\n", mesh.error().message.c_str());
    return exit_code_of(mesh.error());
  }
  geometry::RepairReport report;
  Result<geometry::Mesh> repaired = geometry::repair_mesh(*mesh, in, params, &report);
  for (const std::string& line : geometry::describe_repair(report)) std::printf("%s: %s\n", in.c_str(), line.c_str());
  std::fflush(stdout);
  if (!repaired) {
    std::fprintf(stderr, "ipack repair: %s\n", repaired.error().message.c_str());
    return exit_code_of(repaired.error());
  }
  if (Status written = write_output(in, out, *repaired, report.changed); !written) {
    std::fprintf(stderr, "ipack repair: %s\n", written.error().message.c_str());
    return exit_code_of(written.error());
  }
  std::printf("%s: %s (closed, manifold, outward, no self-intersections)\n", out.c_str(),
              report.changed ? "repaired" : "unchanged copy");
  return kExitOk;
}

}  // namespace ipack::apps
