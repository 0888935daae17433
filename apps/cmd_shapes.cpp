// ipack shapes: procedural closed meshes for tests, demos and the paper's
// scenes (Fig. 12 cube pieces, Fig. 14 L-pieces), written by extension.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ipack::apps {
namespace {

bool positive(double x) { return std::isfinite(x) && x > 0; }

int bad(const std::string& msg) {
  std::fprintf(stderr, "ipack shapes: %s (try ipack shapes --help)\n", msg.c_str());
  return kExitBadInput;
}

/// Writes one mesh and prints a one-line summary; checks it first, so a
/// parameter choice that yields a defective mesh is refused, not written.
int emit(const geometry::Mesh& mesh_in, const std::string& path) {
  geometry::Mesh mesh = mesh_in;
  geometry::MeshReport r;
  if (Status s = geometry::check_mesh(mesh, path, nullptr, &r); !s)
    return bad("parameters give a defective mesh: " + s.error().message);
  if (Status s = geometry::write_mesh(path, mesh); !s) return bad(s.error().message);
  std::printf("wrote %s: %d vertices, %d faces, volume %.9g\n", path.c_str(), r.vertices, r.faces, r.volume);
  return kExitOk;
}

}  // namespace

int run_shapes(int argc, char** argv) {
  CLI::App app{"Write a procedural closed, outward-oriented triangle mesh (checked before writing).\n"
               "kinds: cube box sphere ellipsoid torus cylinder tetrahedron l-piece cube-pieces",
               "ipack shapes"};
  std::string kind, out, format = "off";
  std::vector<double> size;
  std::vector<double> radii;
  std::vector<double> center = {0, 0, 0};
  double radius = 0.5, height = 1.0, major = 1.0, minor = 0.25;
  int segments = 0, rings = 0, tube_segments = 0, index = 0, n = 4;
  app.add_option("kind", kind, "shape kind (see above)")->required();
  app.add_option("--out,-o", out, "output file (.off .obj .ply .stl .3mf); a directory for cube-pieces")->required();
  app.add_option("--size", size,
                 "cube/tetrahedron/l-piece/cube-pieces: one edge length (default 1)->check(value_in(kAnyFinite)); box: "
                 "X Y Z (default 1 1 1)")
      ->expected(1, 3);
  app.add_option("--radius", radius, "sphere, cylinder radius (default 0.5)")->check(value_in(kAnyFinite));
  app.add_option("--radii", radii, "ellipsoid semi-axes A B C (default 1 0.5 0.25)")
      ->expected(3)
      ->check(value_in(kAnyFinite));
  app.add_option("--height", height, "cylinder height (default 1)")->check(value_in(kAnyFinite));
  app.add_option("--major", major, "torus ring radius R (default 1)")->check(value_in(kAnyFinite));
  app.add_option("--minor", minor, "torus tube radius r < R (default 0.25)")->check(value_in(kAnyFinite));
  app.add_option("--segments", segments, "sphere/ellipsoid/torus/cylinder segments around z (>= 3)");
  app.add_option("--rings", rings, "sphere/ellipsoid latitude rings (>= 2)");
  app.add_option("--tube-segments", tube_segments, "torus segments around the tube (>= 3)");
  app.add_option("--index", index, "l-piece: which half, 0 or 1 (1 is 0 turned 180 deg about the cube's z axis)");
  app.add_option("--n", n, "cube-pieces: pieces per axis (default 4: the 64 cubes of Fig. 12)");
  app.add_option("--format", format, "cube-pieces: file extension of the pieces (default off)");
  app.add_option("--center", center, "translate the shape so its origin lands here (default 0 0 0)")
      ->expected(3)
      ->check(value_in(kAnyFinite));
  app.footer(
      "examples:\n"
      "  ipack shapes cube --size 0.5 --out cube.off\n"
      "  ipack shapes box --size 2 1 1 --out box.stl\n"
      "  ipack shapes sphere --radius 0.3 --segments 48 --rings 24 --out ball.ply\n"
      "  ipack shapes torus --major 1 --minor 0.3 --out ring.obj\n"
      "  ipack shapes l-piece --size 1 --index 1 --out l1.off      # Fig. 14 half cube\n"
      "  ipack shapes cube-pieces --size 1 --n 4 --out pieces/     # Fig. 12, 64 files\n"
      "the cube, box, sphere, ellipsoid, torus, cylinder and tetrahedron are centred at the\n"
      "origin; l-piece and cube-pieces sit in place inside their parent cube ([0,s]^3 and\n"
      "[-s/2,s/2]^3). Exit codes: 0 written, 2 bad arguments or unwritable output.");
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  for (double x : size)
    if (!positive(x)) return bad("--size values must be positive");
  if (size.size() == 2) return bad("--size takes one value, or three for a box");
  if (size.size() == 3 && kind != "box") return bad("--size takes three values only for a box");
  for (double c : center)
    if (!std::isfinite(c)) return bad("--center must be finite");
  const double edge = size.empty() ? 1.0 : size[0];
  if (segments != 0 && segments < 3) return bad("--segments must be at least 3");
  if (rings != 0 && rings < 2) return bad("--rings must be at least 2");
  if (tube_segments != 0 && tube_segments < 3) return bad("--tube-segments must be at least 3");
  if (segments > 4096 || rings > 4096 || tube_segments > 4096) return bad("tessellation above 4096 is not supported");

  const geometry::Vec3 shift(center[0], center[1], center[2]);
  auto moved = [&](geometry::Mesh m) {
    for (geometry::Vec3& v : m.vertices) v += shift;
    return m;
  };

  if (kind == "cube") return emit(moved(geometry::make_cube(edge)), out);
  if (kind == "box") {
    const geometry::Vec3 s = size.size() == 3 ? geometry::Vec3(size[0], size[1], size[2]) : geometry::Vec3::Constant(edge);
    return emit(moved(geometry::make_box(-0.5 * s, 0.5 * s)), out);
  }
  if (kind == "sphere") {
    if (!positive(radius)) return bad("--radius must be positive");
    return emit(moved(geometry::make_sphere(radius, segments ? segments : 24, rings ? rings : 12)), out);
  }
  if (kind == "ellipsoid") {
    if (radii.empty()) radii = {1.0, 0.5, 0.25};
    for (double x : radii)
      if (!positive(x)) return bad("--radii must be positive");
    return emit(moved(geometry::make_ellipsoid(radii[0], radii[1], radii[2], segments ? segments : 24, rings ? rings : 12)),
                out);
  }
  if (kind == "torus") {
    if (!positive(major) || !positive(minor)) return bad("--major and --minor must be positive");
    if (minor >= major) return bad("--minor must be smaller than --major (else the torus intersects itself)");
    return emit(moved(geometry::make_torus(major, minor, segments ? segments : 32, tube_segments ? tube_segments : 16)), out);
  }
  if (kind == "cylinder") {
    if (!positive(radius) || !positive(height)) return bad("--radius and --height must be positive");
    return emit(moved(geometry::make_cylinder(radius, height, segments ? segments : 24)), out);
  }
  if (kind == "tetrahedron") return emit(moved(geometry::make_tetrahedron(edge)), out);
  if (kind == "l-piece") {
    if (index != 0 && index != 1) return bad("--index must be 0 or 1");
    return emit(moved(geometry::make_l_piece(edge, index)), out);
  }
  if (kind == "cube-pieces") {
    if (n < 1 || n > 32) return bad("--n must be between 1 and 32");
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec || !std::filesystem::is_directory(out)) return bad(out + ": cannot create output directory");
    const std::vector<geometry::Mesh> pieces = geometry::make_cube_pieces(edge, n);
    for (size_t i = 0; i < pieces.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "piece_%03zu.", i);
      if (int rc = emit(moved(pieces[i]), (std::filesystem::path(out) / (name + format)).string()); rc != kExitOk) return rc;
    }
    return kExitOk;
  }
  return bad("unknown kind '" + kind + "'");
}

}  // namespace ipack::apps
