#include "apps/render_image.h"

#include <png.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

namespace ipack::apps {

namespace {

using geometry::Vec3;

struct Image {
  int w, h;
  std::vector<float> depth;
  std::vector<unsigned char> rgb;
  Image(int w_, int h_) : w(w_), h(h_), depth(size_t(w_) * h_, std::numeric_limits<float>::infinity()), rgb(size_t(w_) * h_ * 3, 255) {}
};

struct Camera {
  Eigen::Matrix3d basis;  // rows: right, up, forward
  Vec3 center;
  double scale;  // pixels per unit
  int w, h;
  Vec3 project(const Vec3& p) const {
    const Vec3 q = basis * (p - center);
    return {w * 0.5 + q.x() * scale, h * 0.5 - q.y() * scale, q.z()};
  }
};

Vec3 palette(int i) {
  // Golden-angle hues: neighbouring ids get distinct colours.
  const double hue = std::fmod(i * 0.618033988749895, 1.0) * 6.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  Vec3 c;
  switch (int(hue)) {
    case 0: c = {1, x, 0}; break;
    case 1: c = {x, 1, 0}; break;
    case 2: c = {0, 1, x}; break;
    case 3: c = {0, x, 1}; break;
    case 4: c = {x, 0, 1}; break;
    default: c = {1, 0, x}; break;
  }
  return 0.35 * Vec3::Ones() + 0.6 * c;
}

void draw_triangle(Image& img, const Camera& cam, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& colour) {
  const Vec3 pa = cam.project(a), pb = cam.project(b), pc = cam.project(c);
  const double area = (pb.x() - pa.x()) * (pc.y() - pa.y()) - (pb.y() - pa.y()) * (pc.x() - pa.x());
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, int(std::floor(std::min({pa.x(), pb.x(), pc.x()}))));
  const int x1 = std::min(img.w - 1, int(std::ceil(std::max({pa.x(), pb.x(), pc.x()}))));
  const int y0 = std::max(0, int(std::floor(std::min({pa.y(), pb.y(), pc.y()}))));
  const int y1 = std::min(img.h - 1, int(std::ceil(std::max({pa.y(), pb.y(), pc.y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double w0 = ((pb.x() - px) * (pc.y() - py) - (pb.y() - py) * (pc.x() - px)) / area;
      const double w1 = ((pc.x() - px) * (pa.y() - py) - (pc.y() - py) * (pa.x() - px)) / area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const float z = float(w0 * pa.z() + w1 * pb.z() + w2 * pc.z());
      const size_t k = size_t(y) * img.w + x;
      if (z >= img.depth[k]) continue;
      img.depth[k] = z;
      for (int ch = 0; ch < 3; ++ch) img.rgb[3 * k + ch] = (unsigned char)std::clamp(255.0 * colour[ch], 0.0, 255.0);
    }
}

Status write_png(const std::string& path, const Image& img) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return make_error(ErrorKind::kIo, path + ": cannot write");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    std::remove(tmp.c_str());
    return make_error(ErrorKind::kIo, path + ": PNG encoding failed");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, img.w, img.h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img.h; ++y) png_write_row(png, const_cast<png_bytep>(&img.rgb[size_t(y) * img.w * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) return make_error(ErrorKind::kIo, path + ": write failed");
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return make_error(ErrorKind::kIo, path + ": " + ec.message());
  return Ok{};
}


void put_pixel(Image& img, int x, int y, const Vec3& colour, double alpha = 1.0) {
  if (x < 0 || y < 0 || x >= img.w || y >= img.h) return;
  unsigned char* p = &img.rgb[3 * (size_t(y) * img.w + x)];
  for (int ch = 0; ch < 3; ++ch) p[ch] = (unsigned char)std::clamp((1 - alpha) * p[ch] + alpha * 255.0 * colour[ch], 0.0, 255.0);
}

// A line in world coordinates, hidden where the z-buffer holds something
// nearer (a small bias keeps the container's own walls from hiding it).
void draw_line(Image& img, const Camera& cam, const Vec3& a, const Vec3& b, const Vec3& colour, double bias) {
  const Vec3 pa = cam.project(a), pb = cam.project(b);
  const int steps = std::max(1, int(2 * std::max(std::abs(pb.x() - pa.x()), std::abs(pb.y() - pa.y()))));
  for (int i = 0; i <= steps; ++i) {
    const Vec3 p = pa + (pb - pa) * (double(i) / steps);
    const int x = int(std::floor(p.x())), y = int(std::floor(p.y()));
    if (x < 0 || y < 0 || x >= img.w || y >= img.h) continue;
    if (p.z() - bias > img.depth[size_t(y) * img.w + x]) continue;
    put_pixel(img, x, y, colour, 0.8);
  }
}

// Edges that outline the container: sharp ones (a box's 12) and, for curved
// containers, the silhouette seen along `forward`.
std::vector<std::pair<int, int>> outline_edges(const geometry::Mesh& mesh, const Vec3& forward) {
  std::map<std::pair<int, int>, std::vector<Vec3>> normals;
  for (const geometry::Face& f : mesh.faces) {
    const Vec3 n = (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    if (n.norm() == 0) continue;
    for (int k = 0; k < 3; ++k)
      normals[std::minmax(f[k], f[(k + 1) % 3])].push_back(n.normalized());
  }
  std::vector<std::pair<int, int>> edges;
  for (const auto& [edge, n] : normals) {
    const bool sharp = n.size() != 2 || n[0].dot(n[1]) < std::cos(25.0 * std::numbers::pi / 180);
    const bool silhouette = n.size() == 2 && (n[0].dot(forward) < 0) != (n[1].dot(forward) < 0);
    if (sharp || silhouette) edges.push_back(edge);
  }
  return edges;
}

// The segments in which the plane z = c cuts a closed mesh: closed loops, so
// an even-odd fill of them is the cut. A vertex on the plane counts as above,
// so every triangle gives none or one segment.
std::vector<std::pair<Vec3, Vec3>> section_segments(const geometry::Mesh& mesh, double c) {
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (const geometry::Face& f : mesh.faces) {
    Vec3 cut[2];
    int n = 0;
    for (int k = 0; k < 3 && n < 2; ++k) {
      const Vec3& a = mesh.vertices[f[k]];
      const Vec3& b = mesh.vertices[f[(k + 1) % 3]];
      if ((a.z() >= c) == (b.z() >= c)) continue;
      cut[n++] = a + (b - a) * ((c - a.z()) / (b.z() - a.z()));
    }
    if (n == 2) segments.emplace_back(cut[0], cut[1]);
  }
  return segments;
}

// Top view of the section panel: world (x, y) to pixels, y up.
struct TopView {
  geometry::Box3 box;
  double scale;
  Vec3 offset;
  TopView(const geometry::Box3& b, int w, int h) : box(b) {
    const double sx = std::max(b.size().x(), 1e-12), sy = std::max(b.size().y(), 1e-12);
    scale = 0.9 * std::min(w / sx, h / sy);
    offset = Vec3(0.5 * (w - scale * sx), 0.5 * (h - scale * sy), 0);
  }
  double px(double x) const { return offset.x() + (x - box.lo.x()) * scale; }
  double py(double y) const { return offset.y() + (box.hi.y() - y) * scale; }
};

// Even-odd scanline fill of closed loops, then their outline.
void fill_section(Image& img, const TopView& top, const std::vector<std::pair<Vec3, Vec3>>& segments, const Vec3& fill,
                  const Vec3& outline) {
  if (segments.empty()) return;
  double y_lo = img.h, y_hi = 0;
  for (const auto& [a, b] : segments) {
    y_lo = std::min({y_lo, top.py(a.y()), top.py(b.y())});
    y_hi = std::max({y_hi, top.py(a.y()), top.py(b.y())});
  }
  std::vector<double> xs;
  for (int y = std::max(0, int(y_lo)); y <= std::min(img.h - 1, int(y_hi) + 1); ++y) {
    const double cy = y + 0.5;
    xs.clear();
    for (const auto& [a, b] : segments) {
      const double ya = top.py(a.y()), yb = top.py(b.y());
      if ((ya <= cy) == (yb <= cy)) continue;
      xs.push_back(top.px(a.x()) + (top.px(b.x()) - top.px(a.x())) * (cy - ya) / (yb - ya));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i + 1 < xs.size(); i += 2)
      for (int x = std::max(0, int(std::ceil(xs[i] - 0.5))); x <= std::min(img.w - 1, int(std::floor(xs[i + 1] - 0.5))); ++x)
        put_pixel(img, x, y, fill);
  }
  for (const auto& [a, b] : segments) {
    const double x0 = top.px(a.x()), y0 = top.py(a.y()), x1 = top.px(b.x()), y1 = top.py(b.y());
    const int steps = std::max(1, int(2 * std::max(std::abs(x1 - x0), std::abs(y1 - y0))));
    for (int i = 0; i <= steps; ++i)
      put_pixel(img, int(x0 + (x1 - x0) * i / steps), int(y0 + (y1 - y0) * i / steps), outline, 0.7);
  }
}

Camera fit_camera(const geometry::Box3& box, const Vec3& view_direction, int w, int h) {
  const Vec3 forward = view_direction.normalized();
  Vec3 right = forward.cross(Vec3::UnitZ());
  if (right.norm() < 1e-6) right = Vec3::UnitX();
  right.normalize();
  const Vec3 up = right.cross(forward);
  Camera cam;
  cam.basis.row(0) = right;
  cam.basis.row(1) = up;
  cam.basis.row(2) = forward;
  cam.center = box.center();
  double extent_x = 0, extent_y = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p(corner & 1 ? box.hi.x() : box.lo.x(), corner & 2 ? box.hi.y() : box.lo.y(),
                 corner & 4 ? box.hi.z() : box.lo.z());
    const Vec3 q = cam.basis * (p - cam.center);
    extent_x = std::max(extent_x, std::abs(q.x()));
    extent_y = std::max(extent_y, std::abs(q.y()));
  }
  cam.w = w;
  cam.h = h;
  cam.scale = 0.47 * std::min(w / std::max(extent_x, 1e-12), h / std::max(extent_y, 1e-12));
  return cam;
}

Image shaded_view(const geometry::Mesh& container, const std::vector<geometry::Mesh>& items, const RenderOptions& options,
                  int w, double section_z) {
  geometry::Box3 box = geometry::bounding_box(container);
  for (const geometry::Mesh& m : items) box.extend(geometry::bounding_box(m));
  const Camera cam = fit_camera(box, options.view_direction, w, options.height);
  const Vec3 forward = cam.basis.row(2), up = cam.basis.row(1), right = cam.basis.row(0);
  Image img(w, options.height);
  const Vec3 light = (-forward + 0.6 * up + 0.3 * right).normalized();
  auto shade = [&](const Vec3& n, const Vec3& base) { return base * (0.35 + 0.65 * std::max(0.0, n.dot(light))); };
  for (size_t i = 0; i < items.size(); ++i)
    for (const geometry::Face& f : items[i].faces) {
      const Vec3& a = items[i].vertices[f[0]];
      const Vec3& b = items[i].vertices[f[1]];
      const Vec3& c = items[i].vertices[f[2]];
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() == 0) continue;
      n.normalize();
      draw_triangle(img, cam, a, b, c, shade(n.dot(forward) < 0 ? n : -n, palette(int(i))));
    }
  if (!options.show_container) return img;
  for (const geometry::Face& f : container.faces) {
    const Vec3& a = container.vertices[f[0]];
    const Vec3& b = container.vertices[f[1]];
    const Vec3& c = container.vertices[f[2]];
    Vec3 n = (b - a).cross(c - a);
    if (n.norm() == 0 || n.dot(forward) <= 0) continue;  // far walls only: the near ones would hide the inside
    n.normalize();
    draw_triangle(img, cam, a, b, c, shade(-n, Vec3(0.85, 0.85, 0.88)));
  }
  // Lines in front of what they bound: the container's outline (the near
  // edges show where the box ends in front), the section's cut in red.
  const double bias = 1e-3 * box.size().norm();
  for (const auto& [u, v] : outline_edges(container, forward))
    draw_line(img, cam, container.vertices[u], container.vertices[v], Vec3(0.3, 0.33, 0.38), bias);
  if (options.show_section)
    for (const auto& [a, b] : section_segments(container, section_z)) draw_line(img, cam, a, b, Vec3(0.85, 0.1, 0.1), bias);
  return img;
}

Image section_view(const geometry::Mesh& container, const std::vector<geometry::Mesh>& items, int w, int h, double z) {
  Image img(w, h);
  geometry::Box3 box = geometry::bounding_box(container);
  for (const geometry::Mesh& m : items) box.extend(geometry::bounding_box(m));
  const TopView top(box, w, h);
  fill_section(img, top, section_segments(container, z), Vec3(0.9, 0.91, 0.93), Vec3(0.3, 0.33, 0.38));
  for (size_t i = 0; i < items.size(); ++i) {
    const geometry::Box3 b = geometry::bounding_box(items[i]);
    if (b.lo.z() >= z || b.hi.z() < z) continue;
    fill_section(img, top, section_segments(items[i], z), palette(int(i)), 0.5 * palette(int(i)));
  }
  return img;
}

// The two panels side by side, with a thin grey rule between them.
Image side_by_side(const Image& left, const Image& right) {
  Image out(left.w + right.w, left.h);
  for (int y = 0; y < out.h; ++y) {
    std::copy_n(&left.rgb[size_t(y) * left.w * 3], left.w * 3, &out.rgb[size_t(y) * out.w * 3]);
    std::copy_n(&right.rgb[size_t(y) * right.w * 3], right.w * 3, &out.rgb[(size_t(y) * out.w + left.w) * 3]);
    put_pixel(out, left.w, y, Vec3(0.8, 0.8, 0.8));
  }
  return out;
}

}  // namespace

double section_height(const geometry::Mesh& container, const RenderOptions& options) {
  if (!std::isnan(options.section_z)) return options.section_z;
  const geometry::Box3 box = geometry::bounding_box(container);
  return 0.5 * (box.lo.z() + box.hi.z());
}

Status render_png(const std::string& path, const geometry::Mesh& container, const std::vector<geometry::Mesh>& items,
                  const RenderOptions& options) {
  const double z = section_height(container, options);
  if (!options.show_section) return write_png(path, shaded_view(container, items, options, options.width, z));
  const int section_width = std::max(8, int(0.4 * options.width));
  const Image view = shaded_view(container, items, options, options.width - section_width, z);
  return write_png(path, side_by_side(view, section_view(container, items, section_width, options.height, z)));
}

}  // namespace ipack::apps
