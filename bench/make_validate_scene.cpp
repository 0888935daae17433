// Benchmark scenes for `ipack validate` (bench/validate_bench.sh).
//
//   make_validate_scene OUT_DIR [N_PER_AXIS]   writes ellipsoid.off, box.off,
//       layout_clean.json (N³ randomly rotated ellipsoids, no overlaps),
//       layout_planted.json (the same with 10 overlapping pairs) and planted.txt
//   make_validate_scene --check REPORT.json planted.txt
//       exit 0 when the report lists exactly the planted pairs as overlaps
//
// Self-contained (Eigen + nlohmann-json headers, and geometry/random.h for
// distributions that are the same with every standard library) so that the
// benchmark's ground truth does not come from the code it measures. Non-overlap is
// decided on the ellipsoids, not the meshes: the mesh is inscribed in its
// ellipsoid (vertices on it, convex), so disjoint ellipsoids grown by 3 %
// give disjoint meshes with a gap; and the mesh contains the ellipsoid shrunk
// to 95 %, so overlapping shrunk ellipsoids give overlapping meshes.

#include "geometry/random.h"  // header-only, the standard library alone

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

const Vec3 kAxes(1.0, 0.7, 0.5);
constexpr int kSegments = 40, kRings = 26;  // 2·40 + 2·40·24 = 2,000 triangles
constexpr double kSpacing = 1.75;
constexpr double kJitter = 0.05;
constexpr double kGrow = 1.03, kShrink = 0.95;
constexpr int kPlanted = 10;

struct Item {
  Mat3 r;
  Vec3 t;
};

// Perram–Wertheim contact function: two ellipsoids are disjoint iff its
// maximum over λ ∈ [0, 1] exceeds 1. Concave in λ: golden-section search.
double contact(const Item& a, const Item& b, double scale) {
  const Mat3 da = (scale * kAxes).array().square().matrix().asDiagonal();
  const Mat3 ia = a.r * da * a.r.transpose(), ib = b.r * da * b.r.transpose();
  const Vec3 d = b.t - a.t;
  auto f = [&](double l) { return l * (1 - l) * d.dot(((1 - l) * ia + l * ib).ldlt().solve(d)); };
  double lo = 0.0, hi = 1.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 60; ++k) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (f(x1) < f(x2))
      lo = x1;
    else
      hi = x2;
  }
  return f(0.5 * (lo + hi));
}

bool clear(const Item& a, const Item& b) { return contact(a, b, kGrow) > 1.0; }
bool overlapping(const Item& a, const Item& b) { return contact(a, b, kShrink) < 1.0; }

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool write_ellipsoid(const std::string& path) {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  v.emplace_back(0, 0, kAxes.z());
  for (int i = 1; i < kRings; ++i) {
    const double phi = M_PI * i / kRings;
    for (int j = 0; j < kSegments; ++j) {
      const double th = 2 * M_PI * j / kSegments;
      v.emplace_back(kAxes.x() * std::sin(phi) * std::cos(th), kAxes.y() * std::sin(phi) * std::sin(th),
                     kAxes.z() * std::cos(phi));
    }
  }
  v.emplace_back(0, 0, -kAxes.z());
  const int south = int(v.size()) - 1;
  auto at = [](int ring, int j) { return 1 + (ring - 1) * kSegments + (j % kSegments); };
  for (int j = 0; j < kSegments; ++j) f.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < kRings; ++i)
    for (int j = 0; j < kSegments; ++j) {
      f.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      f.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < kSegments; ++j) f.push_back({south, at(kRings - 1, j + 1), at(kRings - 1, j)});
  std::ofstream out(path);
  out << "OFF\n" << v.size() << " " << f.size() << " 0\n";
  for (const Vec3& p : v) out << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << "\n";
  for (const auto& t : f) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return bool(out);
}

bool write_box(const std::string& path, const Vec3& lo, const Vec3& hi) {
  std::ofstream out(path);
  out << "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i)
    out << num(i & 1 ? hi.x() : lo.x()) << " " << num(i & 2 ? hi.y() : lo.y()) << " " << num(i & 4 ? hi.z() : lo.z())
        << "\n";
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : faces) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return bool(out);
}

bool write_layout(const std::string& path, const std::vector<Item>& items) {
  std::ofstream out(path);
  out << "{\n  \"format\": \"ipack.layout/1\",\n  \"container\": {\"mesh\": \"box.off\"},\n  \"items\": [";
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Mat3& r = items[i].r;
    const Vec3& t = items[i].t;
    out << (i ? ",\n    " : "\n    ") << "{\"id\": " << i << ", \"mesh\": \"ellipsoid.off\", \"rotation\": [";
    for (int k = 0; k < 3; ++k)
      out << (k ? ", " : "") << "[" << num(r(k, 0)) << ", " << num(r(k, 1)) << ", " << num(r(k, 2)) << "]";
    out << "], \"translation\": [" << num(t.x()) << ", " << num(t.y()) << ", " << num(t.z()) << "]}";
  }
  out << "\n  ],\n  \"unplaced\": [],\n  \"stats\": {\"coverage\": 0, \"container_volume\": 0, \"packed_volume\": 0, "
         "\"seconds\": 0, \"seed\": 1}\n}\n";
  return bool(out);
}

int check(const std::string& report_path, const std::string& planted_path) {
  std::ifstream rin(report_path), pin(planted_path);
  if (!rin || !pin) {
    std::fprintf(stderr, "cannot read %s or %s\n", report_path.c_str(), planted_path.c_str());
    return 2;
  }
  const nlohmann::json report = nlohmann::json::parse(rin);
  std::set<std::pair<int, int>> planted, found;
  int a, b;
  while (pin >> a >> b) planted.insert({std::min(a, b), std::max(a, b)});
  for (const auto& v : report["violations"]) {
    const std::string kind = v["kind"];
    if (kind != "surface-intersection" && kind != "nested") {
      std::fprintf(stderr, "unexpected violation kind %s\n", kind.c_str());
      return 1;
    }
    found.insert({v["a"].get<int>(), v["b"].get<int>()});
  }
  std::printf("planted %zu, found %zu, matching %s\n", planted.size(), found.size(), planted == found ? "yes" : "NO");
  return planted == found ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--check") return check(argv[2], argv[3]);
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_validate_scene OUT_DIR [N_PER_AXIS]  |  --check REPORT.json planted.txt\n");
    return 2;
  }
  const std::string dir = argv[1];
  const int n = argc > 2 ? std::atoi(argv[2]) : 10;
  ipack::geometry::Rng rng(20240611);
  auto jitter = [&] { return ipack::geometry::uniform(rng, -kJitter, kJitter); };
  auto gauss = [&] { return ipack::geometry::standard_normal(rng); };
  auto index = [n](int x, int y, int z) { return x + n * (y + n * z); };

  std::vector<Item> items(std::size_t(n) * n * n);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        Item& it = items[index(x, y, z)];
        // One draw per statement: the order of a constructor's arguments is unspecified.
        const double jx = jitter(), jy = jitter(), jz = jitter();
        const Vec3 centre = kSpacing * Vec3(x, y, z) + Vec3(jx, jy, jz);
        bool ok = false;
        for (int attempt = 0; attempt < 1000 && !ok; ++attempt) {
          const double qw = gauss(), qx = gauss(), qy = gauss(), qz = gauss();
          it.r = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
          it.t = centre;
          ok = true;
          // Neighbours already placed (lower index) within one cell.
          for (int dz = -1; dz <= 0 && ok; ++dz)
            for (int dy = -1; dy <= 1 && ok; ++dy)
              for (int dx = -1; dx <= 1 && ok; ++dx) {
                const int X = x + dx, Y = y + dy, Z = z + dz;
                if (X < 0 || Y < 0 || Z < 0 || X >= n || Y >= n) continue;
                const int j = index(X, Y, Z);
                if (j >= index(x, y, z)) continue;
                ok = clear(items[j], it);
              }
        }
        if (!ok) {
          std::fprintf(stderr, "could not place item %d\n", index(x, y, z));
          return 1;
        }
      }

  const Vec3 lo = Vec3::Constant(-kSpacing), hi = Vec3::Constant(kSpacing * n);
  if (!write_ellipsoid(dir + "/ellipsoid.off") || !write_box(dir + "/box.off", lo, hi) ||
      !write_layout(dir + "/layout_clean.json", items)) {
    std::fprintf(stderr, "cannot write into %s\n", dir.c_str());
    return 1;
  }

  // Planted: pull item b of an x-neighbour pair towards a until the shrunk
  // ellipsoids overlap, keeping b clear of every other neighbour.
  std::vector<Item> planted = items;
  std::vector<std::pair<int, int>> pairs;
  std::set<int> used;
  auto cell = [&] { return static_cast<int>(ipack::geometry::uniform_index(rng, static_cast<std::uint64_t>(n))); };
  for (int attempt = 0; attempt < 10000 && int(pairs.size()) < kPlanted; ++attempt) {
    const int x = cell() % (n - 1), y = cell(), z = cell();
    const int a = index(x, y, z), b = index(x + 1, y, z);
    bool near_used = false;
    for (int u : used) {
      const Vec3 d = items[u].t - items[a].t;
      near_used |= d.norm() < 4 * kSpacing;
    }
    if (near_used) continue;
    Item moved = items[b];
    bool done = false;
    for (double f = 0.98; f > 0.3 && !done; f -= 0.02) {
      moved.t = items[a].t + f * (items[b].t - items[a].t);
      if (!overlapping(items[a], moved)) continue;
      bool others_clear = true;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 2; ++dx) {
            const int X = x + dx, Y = y + dy, Z = z + dz;
            if (X < 0 || Y < 0 || Z < 0 || X >= n || Y >= n || Z >= n) continue;
            const int j = index(X, Y, Z);
            if (j != a && j != b) others_clear &= clear(items[j], moved);
          }
      if (!others_clear) break;
      done = true;
    }
    if (!done) continue;
    planted[b] = moved;
    pairs.emplace_back(a, b);
    used.insert(a);
  }
  if (int(pairs.size()) < kPlanted) {
    std::fprintf(stderr, "could only plant %zu overlaps\n", pairs.size());
    return 1;
  }
  std::ofstream list(dir + "/planted.txt");
  for (const auto& [a, b] : pairs) list << a << " " << b << "\n";
  if (!write_layout(dir + "/layout_planted.json", planted) || !list) return 1;
  std::printf("wrote %zu items (%d triangles each) and %d planted pairs into %s\n", items.size(),
              2 * kSegments * (kRings - 1), kPlanted, dir.c_str());
  return 0;
}
