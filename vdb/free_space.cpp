#include "vdb/free_space.h"

#include "vdb/distance_grid.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

namespace ipack::vdb {
namespace {

using geometry::Box3;
using geometry::Mat3;

// A voxel is flooded on from when the instance is nearer there than the old
// value plus this many voxels: the set the instance wins is star-shaped
// toward its surface in the continuous field, and the slack keeps the voxel
// path along it connected despite the interpolation errors.
constexpr double kFloodSlackVoxels = 2.0;
// Owned-voxel lists are filtered once their stale entries could double them.
constexpr std::size_t kMinCompaction = 1024;

struct ShapeField {
  DistanceGrid grid;
  Box3 box;  // rest frame
};

struct Instance {
  int shape = -1;
  geometry::ScaledPose pose;
  Vec3 pivot = Vec3::Zero();
  Mat3 inverse = Mat3::Identity();  // Rᵀ / s
  Box3 box;                         // world, conservative
  bool alive = false;
  bool obstacle = false;             // a container's inner shell: never removed
  std::vector<std::uint32_t> owned;  // voxels it won (some since lost)
  std::size_t compacted = 0;
};

// The connected components of a mesh (faces sharing a vertex), each as a mesh.
std::vector<geometry::Mesh> components(const geometry::Mesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const geometry::Face& f : mesh.faces) {
    parent[find(f[1])] = find(f[0]);
    parent[find(f[2])] = find(f[0]);
  }
  std::vector<int> part(mesh.vertices.size(), -1), local(mesh.vertices.size(), -1);
  std::vector<geometry::Mesh> out;
  for (const geometry::Face& f : mesh.faces) {
    const int root = find(f[0]);
    if (part[root] < 0) {
      part[root] = static_cast<int>(out.size());
      out.emplace_back();
    }
    geometry::Mesh& m = out[part[root]];
    geometry::Face g;
    for (int c = 0; c < 3; ++c) {
      if (local[f[c]] < 0) {
        local[f[c]] = static_cast<int>(m.vertices.size());
        m.vertices.push_back(mesh.vertices[f[c]]);
      }
      g[c] = local[f[c]];
    }
    m.faces.push_back(g);
  }
  return out;
}

// The 26 neighbour offsets.
std::vector<std::array<int, 3>> neighbour_offsets() {
  std::vector<std::array<int, 3>> out;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) out.push_back({dx, dy, dz});
  return out;
}

}  // namespace

struct FreeSpaceField::Impl {
  double h = 1.0;
  int nx = 0, ny = 0, nz = 0;
  Vec3 origin = Vec3::Zero();
  std::vector<float> value;         // distance to the boundary of W
  std::vector<float> wall;          // the container's term alone
  std::vector<std::int32_t> owner;  // instance nearest (−1: the wall)
  std::vector<std::uint32_t> stamp;
  std::uint32_t generation = 0;
  std::vector<ShapeField> shapes;
  std::vector<Instance> instances;
  std::vector<long> instance_mark;  // dedupe of the removal's cell scan
  long mark = 0;
  // Spatial hash of instance boxes (cells of `cell` over the world grid's box).
  double cell = 0.0;
  int cx = 0, cy = 0, cz = 0;
  std::vector<std::vector<int>> cells;
  FieldUpdateStats stats;
  std::vector<std::array<int, 3>> offsets = neighbour_offsets();

  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * ny + j) * nx + i; }
  std::array<int, 3> coords(std::size_t v) const {
    const int i = static_cast<int>(v % nx), j = static_cast<int>((v / nx) % ny), k = static_cast<int>(v / nx / ny);
    return {i, j, k};
  }
  Vec3 position(std::size_t v) const {
    const auto [i, j, k] = coords(v);
    return origin + h * Vec3(i, j, k);
  }
  std::uint32_t next_generation() {
    if (++generation == 0) {  // wrapped: old stamps could collide
      std::fill(stamp.begin(), stamp.end(), 0u);
      generation = 1;
    }
    return generation;
  }

  double instance_distance(const Instance& in, const Vec3& p) const {
    const Vec3 rest = in.pivot + in.inverse * (p - in.pose.position);
    return in.pose.scale * shapes[in.shape].grid.value(rest, nullptr);
  }

  // Voxel index range of a world box, clamped to the grid.
  void voxel_range(const Box3& box, std::array<int, 3>& lo, std::array<int, 3>& hi) const {
    const int n[3] = {nx, ny, nz};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(static_cast<int>(std::floor((box.lo[a] - origin[a]) / h)), 0, n[a] - 1);
      hi[a] = std::clamp(static_cast<int>(std::ceil((box.hi[a] - origin[a]) / h)), 0, n[a] - 1);
    }
  }
  void cell_range(const Box3& box, std::array<int, 3>& lo, std::array<int, 3>& hi) const {
    const int n[3] = {cx, cy, cz};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(static_cast<int>(std::floor((box.lo[a] - origin[a]) / cell)), 0, n[a] - 1);
      hi[a] = std::clamp(static_cast<int>(std::floor((box.hi[a] - origin[a]) / cell)), 0, n[a] - 1);
    }
  }
  template <class F>
  void for_cells(const Box3& box, F&& f) {
    std::array<int, 3> lo, hi;
    cell_range(box, lo, hi);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) f(cells[(static_cast<std::size_t>(k) * cy + j) * cx + i]);
  }

  // Cells about two of the largest shapes' radii wide, fixed at the first insert.
  void ensure_hash() {
    if (cell > 0.0) return;
    double largest = 0.0;
    for (const ShapeField& s : shapes) largest = std::max(largest, 0.5 * (s.box.hi - s.box.lo).norm());
    cell = std::max(4.0 * h, 2.0 * largest);
    cx = std::max(1, static_cast<int>(std::ceil((nx - 1) * h / cell)));
    cy = std::max(1, static_cast<int>(std::ceil((ny - 1) * h / cell)));
    cz = std::max(1, static_cast<int>(std::ceil((nz - 1) * h / cell)));
    cells.assign(static_cast<std::size_t>(cx) * cy * cz, {});
  }

  void own(int id, std::uint32_t v) {
    Instance& in = instances[id];
    in.owned.push_back(v);
    if (in.owned.size() > std::max(kMinCompaction, 2 * in.compacted)) {
      std::erase_if(in.owned, [&](std::uint32_t u) { return owner[u] != id; });
      in.compacted = in.owned.size();
    }
  }

  void flood_insert(int id);
  void recompute_owned(int id);
};

FreeSpaceField::FreeSpaceField(const geometry::Mesh& container, double voxel_size) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.h = voxel_size;
  // OpenVDB's sign flood treats an inner shell's inside as inside the
  // solid (and its distances ignore it), so the outer shells make the
  // container's field and each inner shell, turned outward, is an obstacle
  // instance like a placed object.
  geometry::Mesh outer;
  std::vector<geometry::Mesh> obstacles;
  for (geometry::Mesh& part : components(container)) {
    if (geometry::signed_volume(part) >= 0.0) {
      outer = outer.faces.empty() ? std::move(part) : geometry::merge_meshes({outer, part});
    } else {
      geometry::flip_orientation(part);
      obstacles.push_back(std::move(part));
    }
  }
  // The container's field through its whole interior (OpenVDB's
  // meshToSignedDistanceField with an interior band as deep as the box is
  // wide, vdb::DistanceGrid), on the lattice the world grid keeps.
  const Box3 box = geometry::bounding_box(outer);
  const DistanceGrid grid(outer, voxel_size, voxel_size, 0.5 * (box.hi - box.lo).maxCoeff() + voxel_size);
  const auto dims = grid.dims();
  m.nx = dims[0], m.ny = dims[1], m.nz = dims[2];
  m.origin = grid.origin();
  const std::size_t n = static_cast<std::size_t>(m.nx) * m.ny * m.nz;
  m.wall.resize(n);
  for (int k = 0; k < m.nz; ++k)
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i) m.wall[m.index(i, j, k)] = -grid.sample(i, j, k);
  m.value = m.wall;
  m.owner.assign(n, -1);
  m.stamp.assign(n, 0u);
  for (const geometry::Mesh& o : obstacles) {
    const int id = insert(add_shape(o), geometry::ScaledPose{}, Vec3::Zero());
    m.instances[id].obstacle = true;
  }
}

FreeSpaceField::~FreeSpaceField() = default;
FreeSpaceField::FreeSpaceField(FreeSpaceField&&) noexcept = default;
FreeSpaceField& FreeSpaceField::operator=(FreeSpaceField&&) noexcept = default;

int FreeSpaceField::add_shape(const geometry::Mesh& rest_mesh) {
  ShapeField s;
  s.box = geometry::bounding_box(rest_mesh);
  const double radius = 0.5 * (s.box.hi - s.box.lo).norm();
  s.grid = DistanceGrid(rest_mesh, impl_->h, kShapeReach * radius, radius + impl_->h);
  impl_->shapes.push_back(std::move(s));
  return static_cast<int>(impl_->shapes.size()) - 1;
}

int FreeSpaceField::insert(int shape, const geometry::ScaledPose& pose, const Vec3& pivot) {
  Impl& m = *impl_;
  m.ensure_hash();
  Instance in;
  in.shape = shape;
  in.pose = pose;
  in.pivot = pivot;
  in.inverse = pose.rotation.transpose() / pose.scale;
  const Box3& rest = m.shapes[shape].box;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? rest.hi.x() : rest.lo.x(), (c & 2) ? rest.hi.y() : rest.lo.y(),
                      (c & 4) ? rest.hi.z() : rest.lo.z());
    in.box.extend(pose.apply(corner, pivot));
  }
  in.alive = true;
  m.instances.push_back(std::move(in));
  m.instance_mark.push_back(-1);
  const int id = static_cast<int>(m.instances.size()) - 1;
  m.flood_insert(id);
  return id;
}

// New value = min(old, d_instance): a flood from the instance's box through
// the voxels where the instance is (nearly) nearer than what was there.
void FreeSpaceField::Impl::flood_insert(int id) {
  Instance& in = instances[id];
  for_cells(in.box, [&](std::vector<int>& c) { c.push_back(id); });
  stats = {};
  const std::uint32_t gen = next_generation();
  std::deque<std::uint32_t> queue;
  std::array<int, 3> lo, hi;
  voxel_range(in.box, lo, hi);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const std::size_t v = index(i, j, k);
        stamp[v] = gen;
        queue.push_back(static_cast<std::uint32_t>(v));
      }
  const double slack = kFloodSlackVoxels * h;
  while (!queue.empty()) {
    const std::uint32_t v = queue.front();
    queue.pop_front();
    ++stats.visited;
    const double d = instance_distance(in, position(v));
    const double old = value[v];
    if (d < old) {
      value[v] = static_cast<float>(d);
      owner[v] = id;
      own(id, v);
      ++stats.changed;
    }
    if (!(d < old + slack)) continue;
    const auto [i, j, k] = coords(v);
    for (const auto& o : offsets) {
      const int a = i + o[0], b = j + o[1], c = k + o[2];
      if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
      const std::size_t u = index(a, b, c);
      if (stamp[u] == gen) continue;
      stamp[u] = gen;
      queue.push_back(static_cast<std::uint32_t>(u));
    }
  }
}

void FreeSpaceField::remove(int instance) {
  Impl& m = *impl_;
  Instance& in = m.instances.at(instance);
  if (!in.alive || in.obstacle) return;
  in.alive = false;
  m.for_cells(in.box, [&](std::vector<int>& c) { std::erase(c, instance); });
  m.recompute_owned(instance);
}

// The voxels the instance owned take the min of the wall and the instances
// that can be nearer: first those owning a voxel next to the region (the
// region's new owners reach it from outside, their cells being star-shaped),
// then, to be exact, every instance in the hash whose box is nearer than the
// value so far.
void FreeSpaceField::Impl::recompute_owned(int id) {
  Instance& in = instances[id];
  stats = {};
  const std::uint32_t gen = next_generation();
  std::vector<std::uint32_t> region;
  for (std::uint32_t v : in.owned)
    if (owner[v] == id && stamp[v] != gen) {
      stamp[v] = gen;
      region.push_back(v);
    }
  in.owned.clear();
  in.owned.shrink_to_fit();
  in.compacted = 0;
  std::vector<int> seeds;
  for (std::uint32_t v : region) {
    const auto [i, j, k] = coords(v);
    for (const auto& o : offsets) {
      const int a = i + o[0], b = j + o[1], c = k + o[2];
      if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
      const int w = owner[index(a, b, c)];
      if (w >= 0 && w != id && std::find(seeds.begin(), seeds.end(), w) == seeds.end()) seeds.push_back(w);
    }
  }
  for (std::uint32_t v : region) {
    const Vec3 p = position(v);
    const long tag = ++mark;
    double best = wall[v];
    int best_owner = -1;
    for (int s : seeds) {
      instance_mark[s] = tag;
      const double d = instance_distance(instances[s], p);
      ++stats.visited;
      if (d < best) best = d, best_owner = s;
    }
    if (best > 0.0) {
      Box3 reach;
      reach.extend(p - Vec3::Constant(best));
      reach.extend(p + Vec3::Constant(best));
      for_cells(reach, [&](std::vector<int>& c) {
        for (int j : c) {
          if (instance_mark[j] == tag) continue;
          instance_mark[j] = tag;
          if (instances[j].box.distance(p) >= best) continue;
          const double d = instance_distance(instances[j], p);
          ++stats.visited;
          if (d < best) best = d, best_owner = j;
        }
      });
    }
    value[v] = static_cast<float>(best);
    owner[v] = best_owner;
    if (best_owner >= 0) own(best_owner, v);
    ++stats.changed;
  }
}

void FreeSpaceField::move(int instance, const geometry::ScaledPose& pose, const Vec3& pivot) {
  Impl& m = *impl_;
  if (m.instances.at(instance).obstacle) return;
  remove(instance);
  Instance& in = m.instances.at(instance);
  const FieldUpdateStats removal = m.stats;
  in.pose = pose;
  in.pivot = pivot;
  in.inverse = pose.rotation.transpose() / pose.scale;
  in.box = Box3{};
  const Box3& rest = m.shapes[in.shape].box;
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? rest.hi.x() : rest.lo.x(), (c & 2) ? rest.hi.y() : rest.lo.y(),
                      (c & 4) ? rest.hi.z() : rest.lo.z());
    in.box.extend(pose.apply(corner, pivot));
  }
  in.alive = true;
  m.flood_insert(instance);
  m.stats.visited += removal.visited;
  m.stats.changed += removal.changed;
}

int FreeSpaceField::instances() const {
  return static_cast<int>(std::count_if(impl_->instances.begin(), impl_->instances.end(),
                                        [](const Instance& in) { return in.alive && !in.obstacle; }));
}

double FreeSpaceField::distance(const Vec3& p) const {
  const Impl& m = *impl_;
  const Vec3 g = (p - m.origin) / m.h;
  const Vec3 top(m.nx - 1, m.ny - 1, m.nz - 1);
  const Vec3 c = g.cwiseMax(Vec3::Zero()).cwiseMin(top);
  const int i = std::min(static_cast<int>(c.x()), m.nx - 2);
  const int j = std::min(static_cast<int>(c.y()), m.ny - 2);
  const int k = std::min(static_cast<int>(c.z()), m.nz - 2);
  const double fx = c.x() - i, fy = c.y() - j, fz = c.z() - k;
  auto at = [&](int a, int b, int e) -> double { return m.value[m.index(a, b, e)]; };
  const double x00 = at(i, j, k) + fx * (at(i + 1, j, k) - at(i, j, k));
  const double x10 = at(i, j + 1, k) + fx * (at(i + 1, j + 1, k) - at(i, j + 1, k));
  const double x01 = at(i, j, k + 1) + fx * (at(i + 1, j, k + 1) - at(i, j, k + 1));
  const double x11 = at(i, j + 1, k + 1) + fx * (at(i + 1, j + 1, k + 1) - at(i, j + 1, k + 1));
  const double y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
  return y0 + fz * (y1 - y0) - (g - c).norm() * m.h;
}

double FreeSpaceField::error_bound() const { return (std::sqrt(3.0) + 0.1) * impl_->h; }

std::vector<Ball> FreeSpaceField::holes(double min_radius, int max_count) const {
  const Impl& m = *impl_;
  std::vector<std::uint32_t> maxima;
  for (int k = 1; k + 1 < m.nz; ++k)
    for (int j = 1; j + 1 < m.ny; ++j)
      for (int i = 1; i + 1 < m.nx; ++i) {
        const std::size_t v = m.index(i, j, k);
        const float x = m.value[v];
        if (!(x >= min_radius) || x <= 0.0f) continue;
        bool top = true;
        for (const auto& o : m.offsets)
          if (m.value[m.index(i + o[0], j + o[1], k + o[2])] > x) {
            top = false;
            break;
          }
        if (top) maxima.push_back(static_cast<std::uint32_t>(v));
      }
  // Largest first; ties by voxel index keep the choice deterministic.
  std::stable_sort(maxima.begin(), maxima.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return m.value[a] > m.value[b]; });
  std::vector<Ball> kept;
  for (std::uint32_t v : maxima) {
    if (static_cast<int>(kept.size()) >= max_count) break;
    const Ball ball{m.position(v), m.value[v]};
    const bool crossed = std::any_of(kept.begin(), kept.end(), [&](const Ball& k) {
      return (k.centre - ball.centre).norm() < k.radius + ball.radius;
    });
    if (!crossed) kept.push_back(ball);
  }
  return kept;
}

double FreeSpaceField::inscribed_radius(int shape) const { return -impl_->shapes.at(shape).grid.min_value(); }

double FreeSpaceField::voxel_size() const { return impl_->h; }

long FreeSpaceField::voxels() const { return static_cast<long>(impl_->value.size()); }

long FreeSpaceField::memory_bytes() const {
  const Impl& m = *impl_;
  long bytes = static_cast<long>(m.value.size()) * 16;
  for (const ShapeField& s : m.shapes) {
    const auto d = s.grid.dims();
    bytes += 4L * d[0] * d[1] * d[2];
  }
  for (const Instance& in : m.instances) bytes += static_cast<long>(in.owned.capacity() * 4 + sizeof(Instance));
  return bytes;
}

FieldUpdateStats FreeSpaceField::last_update() const { return impl_->stats; }

}  // namespace ipack::vdb
