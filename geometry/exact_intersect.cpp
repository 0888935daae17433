#include "geometry/exact_intersect.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/internal/Side_of_triangle_mesh/Point_inside_vertical_ray_cast.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ipack::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;

// Box_d's own id policies either share a global atomic counter (contended
// from many threads) or use the box address, which changes when the
// algorithm reorders the ranges; a stored id is unique and stable.
struct TriBox : CGAL::Box_intersection_d::Box_d<double, 3, CGAL::Box_intersection_d::ID_NONE> {
  using Base = CGAL::Box_intersection_d::Box_d<double, 3, CGAL::Box_intersection_d::ID_NONE>;
  using ID = std::size_t;
  TriBox(const CGAL::Bbox_3& b, int f, std::size_t id) : Base(b), face(f), id_(id) {}
  std::size_t id() const { return id_; }
  int face;

 private:
  std::size_t id_;
};

Point to_point(const Vec3& p) { return Point(p.x(), p.y(), p.z()); }

Triangle triangle(const PlacedMesh& m, int f) {
  const Face& face = (*m.faces)[f];
  return Triangle(to_point(m.points[face[0]]), to_point(m.points[face[1]]), to_point(m.points[face[2]]));
}

CGAL::Bbox_3 to_bbox(const Box3& b, double margin = 0.0) {
  return CGAL::Bbox_3(b.lo.x() - margin, b.lo.y() - margin, b.lo.z() - margin, b.hi.x() + margin, b.hi.y() + margin,
                      b.hi.z() + margin);
}

Box3 triangle_box(const PlacedMesh& m, int f) {
  const Face& face = (*m.faces)[f];
  Box3 b;
  for (int k = 0; k < 3; ++k) b.extend(m.points[face[k]]);
  return b;
}

Box3 intersection(const Box3& a, const Box3& b) {
  Box3 r;
  r.lo = a.lo.cwiseMax(b.lo);
  r.hi = a.hi.cwiseMin(b.hi);
  return r;
}

// Boxes of the faces of m whose box comes within `select` of `region`, each
// grown by `grow`.
std::vector<TriBox> boxes_in(const PlacedMesh& m, const Box3& region, double select, double grow,
                             std::size_t id_offset) {
  std::vector<TriBox> out;
  const int n = int(m.faces->size());
  for (int f = 0; f < n; ++f) {
    const Box3 b = triangle_box(m, f);
    if (!b.overlaps(region, select)) continue;
    out.emplace_back(to_bbox(b, grow), f, id_offset + std::size_t(f));
  }
  return out;
}

// A degenerate (collinear) triangle is replaced by its extreme segment, or by
// a point: CGAL's triangle predicates require non-degenerate input.
struct Simplex {
  int dim = 2;
  Triangle tri;
  Segment seg;
  Point pt;
};

Simplex simplex_of(const Triangle& t) {
  Simplex s;
  if (!t.is_degenerate()) {
    s.tri = t;
    return s;
  }
  const Point &a = t[0], &b = t[1], &c = t[2];
  if (a == b && b == c) {
    s.dim = 0;
    s.pt = a;
    return s;
  }
  // Collinear: the segment between the two extreme points, the one the third
  // lies on, decided exactly (comparing rounded squared lengths can tie and
  // cut off a piece of the triangle).
  s.dim = 1;
  if (CGAL::collinear_are_ordered_along_line(a, c, b))
    s.seg = Segment(a, b);
  else if (CGAL::collinear_are_ordered_along_line(b, a, c))
    s.seg = Segment(b, c);
  else
    s.seg = Segment(c, a);
  return s;
}

bool simplices_meet(const Simplex& x, const Simplex& y) {
  if (x.dim < y.dim) return simplices_meet(y, x);
  if (x.dim == 2) {
    if (y.dim == 2) return CGAL::do_intersect(x.tri, y.tri);
    if (y.dim == 1) return CGAL::do_intersect(x.tri, y.seg);
    return x.tri.has_on(y.pt);
  }
  if (x.dim == 1) {
    if (y.dim == 1) return CGAL::do_intersect(x.seg, y.seg);
    return x.seg.has_on(y.pt);
  }
  return x.pt == y.pt;
}

bool triangles_meet(const Triangle& a, const Triangle& b) {
  if (!a.is_degenerate() && !b.is_degenerate()) return CGAL::do_intersect(a, b);
  return simplices_meet(simplex_of(a), simplex_of(b));
}

double triangles_squared_distance(const Triangle& a, const Triangle& b) {
  if (a.is_degenerate() || b.is_degenerate()) {
    // Collinear triangles: the minimum over their edges is the distance.
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const Segment sa(a[i], a[(i + 1) % 3]);
      for (int j = 0; j < 3; ++j) {
        const Segment sb(b[j], b[(j + 1) % 3]);
        best = std::min(best, CGAL::to_double(CGAL::squared_distance(sa, sb)));
      }
      best = std::min(best, CGAL::to_double(CGAL::squared_distance(a[i], b)));
      best = std::min(best, CGAL::to_double(CGAL::squared_distance(b[i], a)));
    }
    return best;
  }
  return CGAL::to_double(CGAL::squared_distance(a, b));
}

struct Found {};

std::optional<TrianglePair> first_pair(std::vector<TriBox>& boxes_a, const PlacedMesh& a, std::vector<TriBox>& boxes_b,
                                       const PlacedMesh& b) {
  if (boxes_a.empty() || boxes_b.empty()) return std::nullopt;
  TrianglePair found;
  auto callback = [&](const TriBox& x, const TriBox& y) {
    if (triangles_meet(triangle(a, x.face), triangle(b, y.face))) {
      found = {x.face, y.face};
      throw Found{};
    }
  };
  try {
    CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(), callback);
  } catch (const Found&) {
    return found;
  }
  return std::nullopt;
}

double min_distance(std::vector<TriBox>& boxes_a, const PlacedMesh& a, std::vector<TriBox>& boxes_b,
                    const PlacedMesh& b) {
  double best = std::numeric_limits<double>::infinity();
  if (boxes_a.empty() || boxes_b.empty()) return best;
  auto callback = [&](const TriBox& x, const TriBox& y) {
    best = std::min(best, triangles_squared_distance(triangle(a, x.face), triangle(b, y.face)));
  };
  CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(), callback);
  return std::sqrt(best);
}

using SoupPrimitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using SoupTree = CGAL::AABB_tree<CGAL::AABB_traits<K, SoupPrimitive>>;
// The ray-parity core of CGAL::Side_of_triangle_mesh, used directly: the public
// class insists on a face graph, which would cost a Surface_mesh per placed
// mesh for nothing the soup tree does not already give.
using RayCast = CGAL::internal::Point_inside_vertical_ray_cast<K, SoupTree>;

}  // namespace

PlacedMesh make_placed_mesh(const Mesh& mesh, std::vector<Vec3> world_points,
                            std::shared_ptr<const std::vector<int>> components) {
  PlacedMesh placed;
  placed.points = std::move(world_points);
  placed.faces = &mesh.faces;
  for (const Vec3& p : placed.points) placed.box.extend(p);
  placed.components =
      components ? std::move(components) : std::make_shared<const std::vector<int>>(component_representatives(mesh));
  return placed;
}

std::optional<TrianglePair> first_surface_intersection(const PlacedMesh& a, const PlacedMesh& b) {
  if (a.box.empty() || b.box.empty() || !a.box.overlaps(b.box)) return std::nullopt;
  // Only triangles in the overlap of the two boxes can meet.
  const Box3 region = intersection(a.box, b.box);
  std::vector<TriBox> boxes_a = boxes_in(a, region, 0.0, 0.0, 0);
  if (boxes_a.empty()) return std::nullopt;
  std::vector<TriBox> boxes_b = boxes_in(b, region, 0.0, 0.0, a.faces->size());
  return first_pair(boxes_a, a, boxes_b, b);
}

double surface_distance(const PlacedMesh& a, const PlacedMesh& b, double cutoff) {
  const double inf = std::numeric_limits<double>::infinity();
  if (a.box.empty() || b.box.empty() || !a.box.overlaps(b.box, cutoff)) return inf;
  // Only a's boxes grow by the cutoff, so box overlap means "within cutoff" per axis.
  std::vector<TriBox> boxes_a = boxes_in(a, b.box, cutoff, cutoff, 0);
  if (boxes_a.empty()) return inf;
  std::vector<TriBox> boxes_b = boxes_in(b, a.box, cutoff, 0.0, a.faces->size());
  return min_distance(boxes_a, a, boxes_b, b);
}

struct MeshQuery::Impl {
  const PlacedMesh* mesh;
  std::vector<Triangle> triangles;
  SoupTree tree;
  CGAL::Bbox_3 bbox;
  // The ray cast requires non-degenerate triangles (its retry loop need not
  // end otherwise). A degenerate triangle of a closed mesh covers only points
  // of its neighbours' edges, so leaving it out changes no ray's parity: the
  // ray cast reads its own tree without them, when there are any.
  std::vector<Triangle> proper_triangles;
  std::vector<Simplex> degenerate;  ///< the left-out triangles, as segments or points
  std::unique_ptr<SoupTree> parity_tree;

  explicit Impl(const PlacedMesh& m) : mesh(&m) {
    const int n = int(m.faces->size());
    triangles.reserve(n);
    for (int f = 0; f < n; ++f) triangles.push_back(triangle(m, f));
    tree.insert(triangles.cbegin(), triangles.cend());
    tree.build();
    if (!triangles.empty()) tree.accelerate_distance_queries();
    if (!triangles.empty()) bbox = tree.bbox();
    for (const Triangle& t : triangles) {
      if (!t.is_degenerate())
        proper_triangles.push_back(t);
      else
        degenerate.push_back(simplex_of(t));
    }
    if (proper_triangles.size() < triangles.size() && !proper_triangles.empty()) {
      parity_tree = std::make_unique<SoupTree>(proper_triangles.cbegin(), proper_triangles.cend());
      parity_tree->build();
    }
  }

  const SoupTree& ray_cast_tree() const { return parity_tree ? *parity_tree : tree; }

  // Faces of this mesh whose triangle meets `region` (exact box-triangle test).
  std::vector<int> faces_meeting(const Box3& region, double margin) const {
    std::vector<int> out;
    if (triangles.empty()) return out;
    std::vector<SoupTree::Primitive_id> hits;
    tree.all_intersected_primitives(to_bbox(region, margin), std::back_inserter(hits));
    out.reserve(hits.size());
    for (const auto& it : hits) out.push_back(int(it - triangles.cbegin()));
    return out;
  }
};

MeshQuery::MeshQuery(const PlacedMesh& mesh) : impl_(std::make_unique<Impl>(mesh)) {}
MeshQuery::~MeshQuery() = default;
MeshQuery::MeshQuery(MeshQuery&&) noexcept = default;
MeshQuery& MeshQuery::operator=(MeshQuery&&) noexcept = default;

Side MeshQuery::side(const Vec3& p) const {
  if (impl_->triangles.empty()) return Side::kOutside;
  const CGAL::Bbox_3& b = impl_->bbox;
  if (p.x() < b.xmin() || p.x() > b.xmax() || p.y() < b.ymin() || p.y() > b.ymax() || p.z() < b.zmin() ||
      p.z() > b.zmax())
    return Side::kOutside;
  // On a degenerate triangle is on the surface; the parity tree no longer has it.
  Simplex point;
  point.dim = 0;
  point.pt = to_point(p);
  for (const Simplex& d : impl_->degenerate)
    if (simplices_meet(d, point)) return Side::kOnBoundary;
  if (impl_->proper_triangles.empty()) return Side::kOutside;  // a flat surface bounds no volume
  switch (RayCast()(to_point(p), impl_->ray_cast_tree())) {
    case CGAL::ON_BOUNDED_SIDE:
      return Side::kInside;
    case CGAL::ON_BOUNDARY:
      return Side::kOnBoundary;
    default:
      return Side::kOutside;
  }
}

namespace {

bool in_box(const Box3& box, const Vec3& p) {
  return (p.array() >= box.lo.array()).all() && (p.array() <= box.hi.array()).all();
}

}  // namespace

bool component_inside(const PlacedMesh& x, const PlacedMesh& y, const MeshQuery& query_of_y) {
  if (!x.components) return false;
  for (int v : *x.components)
    if (in_box(y.box, x.points[v]) && query_of_y.side(x.points[v]) != Side::kOutside) return true;
  return false;
}

bool component_inside(const PlacedMesh& x, const PlacedMesh& y) {
  if (!x.components || y.box.empty()) return false;
  // Building the query costs a tree over y: only when a representative of x
  // could be inside.
  const bool candidate = std::any_of(x.components->begin(), x.components->end(),
                                     [&](int v) { return in_box(y.box, x.points[v]); });
  return candidate && component_inside(x, y, MeshQuery(y));
}

double MeshQuery::distance(const Vec3& p) const {
  if (impl_->triangles.empty()) return std::numeric_limits<double>::infinity();
  return std::sqrt(CGAL::to_double(impl_->tree.squared_distance(to_point(p))));
}

Vec3 MeshQuery::closest_point(const Vec3& p) const {
  if (impl_->triangles.empty()) return p;
  const auto c = impl_->tree.closest_point(to_point(p));
  return Vec3(CGAL::to_double(c.x()), CGAL::to_double(c.y()), CGAL::to_double(c.z()));
}

namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection,
// §5.1.5: Voronoi regions by dot products). CGAL's Construct_projected_point_3
// gives the same point through plane projection and orientation tests, and
// was 11 % of a fig10a profile; this runs millions of times per growth step.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

// AABB-tree traversal that collects the closest points of the triangles
// within `radius` of `p`: nodes are pruned by their distance to the ball,
// not by a box around it, and a triangle is projected only if its box comes
// within the radius — a box query lists about three times as many.
class BallClosestPoints {
 public:
  using Node = CGAL::AABB_node<CGAL::AABB_traits<K, SoupPrimitive>>;
  BallClosestPoints(const Vec3& p, double radius, std::vector<std::pair<double, Vec3>>& found)
      : p_(p), r2_(radius * radius), found_(found) {}
  bool go_further() const { return true; }
  bool do_intersect(const Point&, const Node& node) const { return box_distance2(node.bbox()) < r2_; }
  void intersection(const Point&, const SoupPrimitive& primitive) {
    const Triangle& t = *primitive.id();
    if (box_distance2(t.bbox()) >= r2_) return;
    auto vec = [](const Point& v) { return Vec3(v.x(), v.y(), v.z()); };
    const Vec3 cv = closest_on_triangle(p_, vec(t.vertex(0)), vec(t.vertex(1)), vec(t.vertex(2)));
    const double d2 = (cv - p_).squaredNorm();
    if (d2 < r2_ && d2 > 0.0) found_.emplace_back(d2, cv);
  }

 private:
  double box_distance2(const CGAL::Bbox_3& b) const {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double below = b.min(k) - p_[k], above = p_[k] - b.max(k);
      const double d = std::max({below, above, 0.0});
      d2 += d * d;
    }
    return d2;
  }
  Vec3 p_;
  double r2_;
  std::vector<std::pair<double, Vec3>>& found_;
};

}  // namespace

void MeshQuery::nearby_points(const Vec3& p, double radius, double same_direction_cos,
                              std::vector<Vec3>& out) const {
  out.clear();
  if (impl_->triangles.empty() || !(radius > 0.0)) return;
  std::vector<std::pair<double, Vec3>> found;  // (squared distance, point)
  BallClosestPoints collect(p, radius, found);
  impl_->tree.traversal(to_point(p), collect);
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && std::lexicographical_compare(a.second.data(), a.second.data() + 3,
                                                                                     b.second.data(), b.second.data() + 3));
  });
  std::vector<Vec3> directions;
  for (const auto& [d2, c] : found) {
    const Vec3 u = (c - p) / std::sqrt(d2);
    bool seen = false;
    for (const Vec3& w : directions) seen = seen || u.dot(w) > same_direction_cos;
    if (seen) continue;
    directions.push_back(u);
    out.push_back(c);
  }
}

namespace {

// Boxes of the given faces of `mesh`, inflated by `inflate`; `region` gets
// the union of the uninflated boxes.
std::vector<TriBox> boxes_of_faces(const PlacedMesh& mesh, const std::vector<int>& faces, double inflate,
                                   Box3& region) {
  std::vector<TriBox> boxes;
  boxes.reserve(faces.size());
  for (int f : faces) {
    const Box3 b = triangle_box(mesh, f);
    region.extend(b);
    boxes.emplace_back(to_bbox(b, inflate), f, std::size_t(f));
  }
  return boxes;
}

}  // namespace

bool MeshQuery::intersects(const PlacedMesh& other) const {
  const PlacedMesh& self = *impl_->mesh;
  if (other.box.empty() || self.box.empty() || !self.box.overlaps(other.box)) return false;
  const std::vector<int> mine = impl_->faces_meeting(other.box, 0.0);
  if (mine.empty()) return false;
  Box3 region;
  std::vector<TriBox> boxes_a = boxes_of_faces(self, mine, 0.0, region);
  std::vector<TriBox> boxes_b = boxes_in(other, region, 0.0, 0.0, self.faces->size());
  return first_pair(boxes_a, self, boxes_b, other).has_value();
}

double MeshQuery::surface_distance(const PlacedMesh& other, double cutoff) const {
  const double inf = std::numeric_limits<double>::infinity();
  const PlacedMesh& self = *impl_->mesh;
  if (other.box.empty() || self.box.empty() || !self.box.overlaps(other.box, cutoff)) return inf;
  const std::vector<int> mine = impl_->faces_meeting(other.box, cutoff);
  if (mine.empty()) return inf;
  Box3 region;
  std::vector<TriBox> boxes_a = boxes_of_faces(self, mine, cutoff, region);
  std::vector<TriBox> boxes_b = boxes_in(other, region, cutoff, 0.0, self.faces->size());
  return min_distance(boxes_a, self, boxes_b, other);
}

}  // namespace ipack::geometry
