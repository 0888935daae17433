#include "apps/render_image.h"

#include <png.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>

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

}  // namespace

Status render_png(const std::string& path, const geometry::Mesh& container, const std::vector<geometry::Mesh>& items,
                  const RenderOptions& options) {
  const Vec3 forward = options.view_direction.normalized();
  Vec3 right = forward.cross(Vec3::UnitZ());
  if (right.norm() < 1e-6) right = Vec3::UnitX();
  right.normalize();
  const Vec3 up = right.cross(forward);
  Camera cam;
  cam.basis.row(0) = right;
  cam.basis.row(1) = up;
  cam.basis.row(2) = forward;
  geometry::Box3 box = geometry::bounding_box(container);
  for (const geometry::Mesh& m : items) box.extend(geometry::bounding_box(m));
  cam.center = box.center();
  double extent_x = 0, extent_y = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p(corner & 1 ? box.hi.x() : box.lo.x(), corner & 2 ? box.hi.y() : box.lo.y(),
                 corner & 4 ? box.hi.z() : box.lo.z());
    const Vec3 q = cam.basis * (p - cam.center);
    extent_x = std::max(extent_x, std::abs(q.x()));
    extent_y = std::max(extent_y, std::abs(q.y()));
  }
  cam.w = options.width;
  cam.h = options.height;
  cam.scale = 0.47 * std::min(options.width / std::max(extent_x, 1e-12), options.height / std::max(extent_y, 1e-12));

  Image img(options.width, options.height);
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
  if (options.show_container)
    for (const geometry::Face& f : container.faces) {
      const Vec3& a = container.vertices[f[0]];
      const Vec3& b = container.vertices[f[1]];
      const Vec3& c = container.vertices[f[2]];
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() == 0 || n.dot(forward) <= 0) continue;  // far walls only: the near ones would hide the inside
      n.normalize();
      draw_triangle(img, cam, a, b, c, shade(-n, Vec3(0.85, 0.85, 0.88)));
    }
  return write_png(path, img);
}

}  // namespace ipack::apps
