// ipack render: the picture has the shaded view and, on its right 40 %, the
// horizontal cross-section seen from above where the layout has items.

#include "engine/layout_io.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <png.h>

#include <vector>

using ipack::test::run_ipack;
using ipack::test::TempDir;

namespace {

struct Picture {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[3 * (size_t(y) * width + x)]; }
  bool saturated(int x, int y) const {  // an item's colour, not the greys of walls and background
    const unsigned char* p = at(x, y);
    return std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 40;
  }
};

Picture read_png(const std::string& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Picture picture;
  if (!png_image_begin_read_from_file(&image, path.c_str())) return picture;
  image.format = PNG_FORMAT_RGB;
  picture.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, picture.rgb.data(), 0, nullptr)) return picture;
  picture.width = int(image.width);
  picture.height = int(image.height);
  return picture;
}

// One cube of side 0.4 centred at (0.25, -0.25, 0) in the box [-0.5, 0.5]^3.
std::string one_cube_layout(const TempDir& dir) {
  dir.write("box.off", ipack::test::read_text(ipack::test::kScenes + "box.off"));
  REQUIRE(run_ipack("shapes cube --size 0.4 --out " + dir.file("cube.off")).exit_code == 0);
  ipack::engine::Layout layout;
  layout.container_mesh = "box.off";
  ipack::engine::LayoutItem item;
  item.mesh = "cube.off";
  item.pose.translation = {0.25, -0.25, 0.0};
  layout.items.push_back(item);
  REQUIRE(ipack::engine::write_layout(dir.file("layout.json"), layout));
  return dir.file("layout.json");
}

}  // namespace

TEST_CASE("ipack render draws the cross-section beside the shaded view, cut where --section-z says",
          "[render_cli]") {
  TempDir dir("render_cli");
  const std::string layout = one_cube_layout(dir);
  const auto mid = run_ipack("render " + layout + " --out " + dir.file("mid.png") + " --width 1000 --height 600");
  INFO(mid.output);
  REQUIRE(mid.exit_code == 0);
  CHECK(mid.output.find("section at z = 0") != std::string::npos);
  const Picture picture = read_png(dir.file("mid.png"));
  REQUIRE(picture.width == 1000);
  REQUIRE(picture.height == 600);
  // The section panel is x >= 600, centred at (800, 300), the box filling 90 %
  // of its 400 px: the cube's cut is right of and below the centre (x right,
  // y up), 0.25 of the box away; the opposite quadrant is the container's cut.
  const int step = int(0.25 * 0.9 * 400);
  CHECK(picture.saturated(800 + step, 300 + step));
  CHECK_FALSE(picture.saturated(800 - step, 300 - step));
  CHECK_FALSE(picture.saturated(800 - step, 300 + step));
  // The shaded view shows the cube too.
  int item_pixels = 0;
  for (int y = 0; y < 600; y += 4)
    for (int x = 0; x < 600; x += 4) item_pixels += picture.saturated(x, y);
  CHECK(item_pixels > 100);

  // Cut above the cube: its spot in the section is empty.
  REQUIRE(run_ipack("render " + layout + " --out " + dir.file("top.png") +
                    " --width 1000 --height 600 --section-z 0.3").exit_code == 0);
  CHECK_FALSE(read_png(dir.file("top.png")).saturated(800 + step, 300 + step));
  // Without the section the shaded view takes the whole width.
  REQUIRE(run_ipack("render " + layout + " --out " + dir.file("view.png") +
                    " --width 1000 --height 600 --no-section").exit_code == 0);
  const Picture view = read_png(dir.file("view.png"));
  CHECK(view.width == 1000);
  // The box is centred in the whole picture now, not in its left 600 px:
  // its first pixel on the middle row is farther right.
  auto first_drawn = [](const Picture& p) {
    int x = 0;
    while (x < p.width && p.at(x, p.height / 2)[0] == 255 && p.at(x, p.height / 2)[2] == 255) ++x;
    return x;
  };
  CHECK(first_drawn(view) > first_drawn(picture) + 100);
}
