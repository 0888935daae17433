#include "apps/view_html.h"

#include "apps/view_page.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <fstream>
#include <sstream>

namespace ipack::apps {

namespace {

std::string base64(const void* data, size_t bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  for (size_t i = 0; i < bytes; i += 3) {
    const unsigned v = p[i] << 16 | (i + 1 < bytes ? p[i + 1] << 8 : 0) | (i + 2 < bytes ? p[i + 2] : 0);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes ? kDigits[v & 63] : '=';
  }
  return out;
}

// Typed arrays are little-endian on every machine a browser runs on (x86,
// ARM); the floats are written in the host's order, which is that too.
std::string base64_floats(const std::vector<float>& values) { return base64(values.data(), values.size() * 4); }

// Single precision is plenty for looking at a layout (a float's 2^-24 of the
// scene's size is far below a pixel).
nlohmann::json mesh_json(const geometry::Mesh& mesh) {
  std::vector<float> positions;
  positions.reserve(mesh.vertices.size() * 3);
  for (const geometry::Vec3& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) positions.push_back(float(v[k]));
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.faces.size() * 3);
  for (const geometry::Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) indices.push_back(std::uint32_t(f[k]));
  return {{"vertices", mesh.vertices.size()},
          {"faces", mesh.faces.size()},
          {"positions", base64_floats(positions)},
          {"indices", base64(indices.data(), indices.size() * 4)}};
}

// Per shape: the items' ids and poses (row-major R, then t: 12 floats each).
nlohmann::json shapes_json(const ViewScene& scene) {
  nlohmann::json shapes = nlohmann::json::array();
  for (size_t s = 0; s < scene.shapes.size(); ++s) {
    std::vector<int> ids, order;
    std::vector<float> poses;
    for (size_t i = 0; i < scene.items.size(); ++i) {
      const ViewItem& item = scene.items[i];
      if (item.shape != int(s)) continue;
      ids.push_back(item.id);
      order.push_back(int(i));
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) poses.push_back(float(item.pose.rotation(r, c)));
        poses.push_back(float(item.pose.translation[r]));
      }
    }
    nlohmann::json shape = mesh_json(scene.shapes[s].mesh);
    shape["name"] = scene.shapes[s].name;
    shape["ids"] = ids;
    shape["order"] = order;  // the item's index in the layout: its colour
    shape["poses"] = base64_floats(poses);
    shapes.push_back(std::move(shape));
  }
  return shapes;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Inline script text must not close its <script> element early.
std::string script_safe(std::string text) {
  for (size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) text.replace(at, 2, "<\\/");
  return text;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

}  // namespace

Result<ViewerLibrary> load_viewer_library(const std::string& dir) {
  ViewerLibrary library;
  const std::string three = dir + "/three.min.js";
  const std::string orbit = dir + "/examples/js/controls/OrbitControls.js";
  library.three_js = read_file(three);
  library.orbit_controls = read_file(orbit);
  for (const auto& [path, text] : {std::pair{three, &library.three_js}, std::pair{orbit, &library.orbit_controls}})
    if (text->empty())
      return make_error(ErrorKind::kIo, path +
                                            ": cannot read three.js (install Debian's libjs-three, or set "
                                            "IPACK_THREE_DIR to a directory holding three.min.js and "
                                            "examples/js/controls/OrbitControls.js)");
  // three.min.js says REVISION="111" (three.js: REVISION = "111").
  const size_t at = library.three_js.find("REVISION");
  const size_t quote = at == std::string::npos ? at : library.three_js.find('"', at);
  if (quote != std::string::npos && quote < at + 12) {
    const size_t end = library.three_js.find('"', quote + 1);
    if (end != std::string::npos && end - quote < 16) library.revision = library.three_js.substr(quote + 1, end - quote - 1);
  }
  return library;
}

std::string view_html(const ViewScene& scene, const ViewerLibrary& library) {
  nlohmann::json data;
  data["title"] = scene.title;
  data["coverage"] = scene.coverage;
  data["items"] = scene.items.size();
  data["container"] = mesh_json(scene.container);
  data["shapes"] = shapes_json(scene);
  data["unplaced"] = nlohmann::json::array();
  for (const engine::UnplacedEntry& u : scene.unplaced) data["unplaced"].push_back({{"mesh", u.mesh}, {"count", u.count}});
  data["three_revision"] = library.revision;
  return fill_view_page({{"TITLE", html_escaped(scene.title)},
                         {"THREE", script_safe(library.three_js)},
                         {"ORBIT", script_safe(library.orbit_controls)},
                         {"DATA", script_safe(data.dump())}});
}

}  // namespace ipack::apps
