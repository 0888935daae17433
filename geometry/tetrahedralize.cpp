#include "geometry/tetrahedralize.h"

#include "geometry/random.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <Eigen/Geometry>
#include <tbb/parallel_sort.h>

#include <cmath>
#include <string>

namespace ipack::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

template <class Concurrency>
using Tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, K>,
                                                 CGAL::Delaunay_triangulation_cell_base_3<K>, Concurrency>;
using SequentialDt = CGAL::Delaunay_triangulation_3<K, Tds<CGAL::Sequential_tag>>;
#ifdef CGAL_LINKED_WITH_TBB
using ParallelDt = CGAL::Delaunay_triangulation_3<K, Tds<CGAL::Parallel_tag>, CGAL::Default, CGAL::Spatial_lock_grid_3<CGAL::Tag_priority_blocking>>;
#endif

template <class Dt>
void collect_cells(const Dt& dt, std::vector<std::array<int, 4>>& tets) {
  tets.reserve(dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    tets.push_back({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
}

// Even permutation that puts the smallest index first, so the positive
// orientation CGAL gives every cell survives; then the list is sorted. The
// Delaunay tetrahedralization of points in general position is unique, so this
// makes sequential and parallel runs (which visit cells in different orders)
// return identical output.
void canonicalize(std::vector<std::array<int, 4>>& tets) {
  for (auto& t : tets) {
    int k = 0;
    for (int j = 1; j < 4; ++j)
      if (t[j] < t[k]) k = j;
    // the rotations (0 1 2 3)->(k ..) below keep the parity
    switch (k) {
      case 1: t = {t[1], t[0], t[3], t[2]}; break;
      case 2: t = {t[2], t[3], t[0], t[1]}; break;
      case 3: t = {t[3], t[2], t[1], t[0]}; break;
      default: break;
    }
    // rotate the last three (an even permutation) so the second is smallest
    if (t[2] < t[1] && t[2] < t[3]) t = {t[0], t[2], t[3], t[1]};
    else if (t[3] < t[1] && t[3] < t[2]) t = {t[0], t[3], t[1], t[2]};
  }
  tbb::parallel_sort(tets.begin(), tets.end());
}

// True when all points lie within a relative tolerance of one plane (or line,
// or point): the tetrahedralization would be empty and jitter would only
// invent slivers.
bool nearly_coplanar(const std::vector<Vec3>& p, double diag) {
  const double tol = 1e-10 * diag;
  const Vec3& a = p[0];
  int ib = 0;
  for (int i = 1; i < int(p.size()); ++i)
    if ((p[i] - a).squaredNorm() > (p[ib] - a).squaredNorm()) ib = i;
  const Vec3 ab = p[ib] - a;
  if (ab.norm() <= tol) return true;
  int ic = 0;
  double best = 0.0;
  for (int i = 0; i < int(p.size()); ++i) {
    const double d = ab.cross(p[i] - a).norm() / ab.norm();
    if (d > best) best = d, ic = i;
  }
  if (best <= tol) return true;
  const Vec3 n = ab.cross(p[ic] - a).normalized();
  for (const Vec3& q : p)
    if (std::abs((q - a).dot(n)) > tol) return false;
  return true;
}

}  // namespace

Result<LabelledTets> tetrahedralize(std::vector<Vec3> points, std::vector<int> labels, const TetrahedralizeParams& params) {
  const int n = int(points.size());
  if (n < 4)
    return make_error(ErrorKind::kInvalidArgument, "tetrahedralize: " + std::to_string(n) + " points given, at least 4 needed");
  if (labels.size() != points.size())
    return make_error(ErrorKind::kInvalidArgument, "tetrahedralize: " + std::to_string(labels.size()) + " labels for " +
                                                       std::to_string(n) + " points");
  Box3 box;
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite())
      return make_error(ErrorKind::kInvalidArgument, "tetrahedralize: point " + std::to_string(i) + " is not finite");
    box.extend(points[i]);
  }
  const double diag = box.size().norm();
  if (nearly_coplanar(points, diag))
    return make_error(ErrorKind::kInvalidArgument, "tetrahedralize: all " + std::to_string(n) + " points are coplanar");
  if (!(params.jitter >= 0.0) || !std::isfinite(params.jitter))
    return make_error(ErrorKind::kInvalidArgument, "tetrahedralize: jitter must be finite and >= 0");

  std::vector<std::pair<Point, int>> sites;
  sites.reserve(n);
  Rng rng(params.seed);
  const double amp = params.jitter * diag;
  for (int i = 0; i < n; ++i) {
    const Vec3& p = points[i];
    if (amp > 0.0) {
      // One draw per statement: the order of a constructor's arguments is unspecified.
      const double dx = amp * uniform(rng, -1.0, 1.0);
      const double dy = amp * uniform(rng, -1.0, 1.0);
      const double dz = amp * uniform(rng, -1.0, 1.0);
      sites.emplace_back(Point(p.x() + dx, p.y() + dy, p.z() + dz), i);
    } else {
      sites.emplace_back(Point(p.x(), p.y(), p.z()), i);
    }
  }

  LabelledTets out;
  bool three_d = false;
#ifdef CGAL_LINKED_WITH_TBB
  if (params.parallel) {
    const CGAL::Bbox_3 bb(box.lo.x() - amp, box.lo.y() - amp, box.lo.z() - amp, box.hi.x() + amp, box.hi.y() + amp,
                          box.hi.z() + amp);
    ParallelDt::Lock_data_structure locks(bb, 50);
    ParallelDt dt(sites.begin(), sites.end(), &locks);
    three_d = dt.dimension() == 3;
    if (three_d) collect_cells(dt, out.tets);
  } else
#endif
  {
    SequentialDt dt(sites.begin(), sites.end());
    three_d = dt.dimension() == 3;
    if (three_d) collect_cells(dt, out.tets);
  }
  if (!three_d)
    return make_error(ErrorKind::kInvalidArgument, "tetrahedralize: the points span no volume (coplanar after merging duplicates)");
  canonicalize(out.tets);
  out.points = std::move(points);
  out.labels = std::move(labels);
  return out;
}

}  // namespace ipack::geometry
