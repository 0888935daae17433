// Mesh files in and out.
//
// The readers are small hand parsers rather than OpenMesh's: OpenMesh builds a
// half-edge mesh while reading and silently drops faces it cannot insert
// (complex edges, pinched vertices), which would hide exactly the defects that
// check_mesh must name; its default traits also store float coordinates, which
// breaks the exact round trip of 17-digit files. Here every face is kept as
// written, coordinates are parsed with std::from_chars (correctly rounded),
// and every failure names the file, the line and the defect. The parsers read
// the whole file into memory (regular files up to a size cap, file_io.h) and
// check every declared count against the bytes present before trusting it, so
// garbage input cannot make them crash, hang or allocate without bound. 3MF
// lives in mesh_io_3mf.cpp.

#include "geometry/mesh_io.h"

#include "geometry/file_io.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string_view>

namespace ipack::geometry {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

std::string file_name(const std::string& path) { return path; }

Error err(ErrorKind kind, const std::string& path, const std::string& what) {
  return make_error(kind, file_name(path) + ": " + what);
}

Result<std::string> slurp(const std::string& path) {
  Result<std::string> data = read_input_file(path, kMaxMeshFileBytes, "mesh file");
  if (data && data->empty()) return err(ErrorKind::kParse, path, "file is empty (0 bytes)");
  return data;
}

// ---------------------------------------------------------------- text tools

/// Splits a buffer into lines and whitespace-separated tokens, stripping
/// comments that start with `comment` (0 for none).
class LineReader {
 public:
  LineReader(std::string_view text, char comment) : text_(text), comment_(comment) {}

  /// Next line with at least one token; false at end of input.
  bool next(std::vector<std::string_view>& tokens) {
    while (pos_ < text_.size()) {
      size_t end = text_.find('\n', pos_);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_no_;
      if (comment_) {
        const size_t c = line.find(comment_);
        if (c != std::string_view::npos) line = line.substr(0, c);
      }
      tokens.clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        size_t j = i;
        while (j < line.size() && !is_space(line[j])) ++j;
        if (j > i) tokens.push_back(line.substr(i, j - i));
        i = j;
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
  long long line() const { return line_no_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == '\0'; }
  std::string_view text_;
  char comment_;
  size_t pos_ = 0;
  long long line_no_ = 0;  // a 2 GiB file of newlines has more lines than an int counts
};

bool parse_double(std::string_view s, double& out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;  // from_chars rejects a leading '+', files use it
  const auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e;
}

bool parse_long(std::string_view s, long long& out) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e;
}

std::string at_line(long long line) { return "line " + std::to_string(line) + ": "; }

/// Appends a polygon as a triangle fan; indices are already 0-based.
Status add_polygon(Mesh& mesh, const std::vector<long long>& poly, int face_no, const std::string& path,
                   long long line) {
  const long long nv = (long long)mesh.vertices.size();
  if (poly.size() < 3)
    return err(ErrorKind::kDegenerateFace, path,
               at_line(line) + "face " + std::to_string(face_no) + " has " + std::to_string(poly.size()) +
                   " vertices (a face needs at least 3)");
  for (long long i : poly)
    if (i < 0 || i >= nv)
      return err(ErrorKind::kBadIndex, path,
                 at_line(line) + "face " + std::to_string(face_no) + " refers to vertex " + std::to_string(i) +
                     " but the mesh has " + std::to_string(nv) + " vertices");
  for (size_t k = 1; k + 1 < poly.size(); ++k) mesh.faces.push_back({int(poly[0]), int(poly[k]), int(poly[k + 1])});
  return Ok{};
}

Status check_finite(const Vec3& p, size_t index, const std::string& path, long long line) {
  if (p.allFinite()) return Ok{};
  return err(ErrorKind::kNonFinite, path,
             (line > 0 ? at_line(line) : std::string()) + "vertex " + std::to_string(index) +
                 " has a non-finite coordinate");
}

// ---------------------------------------------------------------- OFF

Result<Mesh> read_off(const std::string& path, std::string_view text) {
  LineReader lr(text, '#');
  std::vector<std::string_view> tok;
  if (!lr.next(tok)) return err(ErrorKind::kParse, path, "no OFF header (file has no content)");
  // Header keyword: [ST][C][N][4][n]OFF. Colour, normal and texture columns
  // follow the coordinates; the parser reads the first three numbers of each
  // vertex line and ignores the rest, so COFF's RGB and RGBA both work.
  std::string_view head = tok[0];
  if (head.size() < 3 || head.substr(head.size() - 3) != "OFF")
    return err(ErrorKind::kParse, path, "line 1: expected an OFF header keyword, found '" + std::string(head.substr(0, 40)) + "'");
  const std::string_view prefix = head.substr(0, head.size() - 3);
  if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
    return err(ErrorKind::kUnsupportedFormat, path, "4D / nD OFF variants are not supported");
  for (char c : prefix)
    if (c != 'S' && c != 'T' && c != 'C' && c != 'N')
      return err(ErrorKind::kParse, path, "line 1: unknown OFF header keyword '" + std::string(head) + "'");
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (counts.empty()) {
    if (!lr.next(tok)) return err(ErrorKind::kParse, path, "truncated: missing the vertex/face count line");
    counts = tok;
  }
  long long nv = -1, nf = -1;
  if (counts.size() < 2 || !parse_long(counts[0], nv) || !parse_long(counts[1], nf) || nv < 0 || nf < 0 ||
      nv > INT32_MAX || nf > INT32_MAX)
    return err(ErrorKind::kParse, path, at_line(lr.line()) + "expected 'vertices faces edges' counts");

  // A lying header must not make us allocate or loop for nothing: the
  // shortest vertex line is "0 0 0\n", the shortest face line "3 0 1 2\n".
  const double needed = 6.0 * double(nv) + 8.0 * double(nf) - 1.0;
  if (needed > double(text.size()))
    return err(ErrorKind::kParse, path,
               "header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, which need at least " + std::to_string((long long)needed) + " bytes, but the file has " +
                   std::to_string(text.size()) + " (truncated file or wrong header)");
  Mesh mesh;
  mesh.vertices.reserve(size_t(nv));
  for (long long i = 0; i < nv; ++i) {
    if (!lr.next(tok))
      return err(ErrorKind::kParse, path,
                 "truncated: header declares " + std::to_string(nv) + " vertices, file ends after " + std::to_string(i));
    if (tok.size() < 3)
      return err(ErrorKind::kParse, path, at_line(lr.line()) + "vertex " + std::to_string(i) + " has fewer than 3 coordinates");
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tok[k], p[k]))
        return err(ErrorKind::kParse, path,
                   at_line(lr.line()) + "vertex " + std::to_string(i) + ": bad number '" + std::string(tok[k].substr(0, 40)) + "'");
    if (Status s = check_finite(p, size_t(i), path, lr.line()); !s) return s.error();
    mesh.vertices.push_back(p);
  }
  std::vector<long long> poly;
  for (long long f = 0; f < nf; ++f) {
    if (!lr.next(tok))
      return err(ErrorKind::kParse, path,
                 "truncated: header declares " + std::to_string(nf) + " faces, file ends after " + std::to_string(f));
    long long n = 0;
    if (!parse_long(tok[0], n) || n < 0)
      return err(ErrorKind::kParse, path, at_line(lr.line()) + "face " + std::to_string(f) + ": bad vertex count '" + std::string(tok[0].substr(0, 40)) + "'");
    if ((long long)tok.size() - 1 < n)
      return err(ErrorKind::kParse, path,
                 at_line(lr.line()) + "face " + std::to_string(f) + " declares " + std::to_string(n) + " vertices but lists " +
                     std::to_string(tok.size() - 1) + " (truncated or malformed line)");
    poly.clear();
    for (long long k = 0; k < n; ++k) {
      long long idx = 0;
      if (!parse_long(tok[size_t(k + 1)], idx))
        return err(ErrorKind::kParse, path, at_line(lr.line()) + "face " + std::to_string(f) + ": bad index '" + std::string(tok[size_t(k + 1)].substr(0, 40)) + "'");
      poly.push_back(idx);
    }
    if (Status s = add_polygon(mesh, poly, int(f), path, lr.line()); !s) return s.error();
  }
  return mesh;
}

// ---------------------------------------------------------------- OBJ

Result<Mesh> read_obj(const std::string& path, std::string_view text) {
  LineReader lr(text, '#');
  std::vector<std::string_view> tok;
  Mesh mesh;
  std::vector<long long> poly;
  int face_no = 0;
  while (lr.next(tok)) {
    if (tok[0] == "v") {
      if (tok.size() < 4)
        return err(ErrorKind::kParse, path, at_line(lr.line()) + "vertex with fewer than 3 coordinates");
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tok[size_t(k + 1)], p[k]))
          return err(ErrorKind::kParse, path, at_line(lr.line()) + "bad number '" + std::string(tok[size_t(k + 1)].substr(0, 40)) + "'");
      if (Status s = check_finite(p, mesh.vertices.size(), path, lr.line()); !s) return s.error();
      mesh.vertices.push_back(p);
    } else if (tok[0] == "f") {
      poly.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        // "i", "i/t", "i//n", "i/t/n": only the position index matters.
        const std::string_view t = tok[k].substr(0, tok[k].find('/'));
        long long idx = 0;
        if (!parse_long(t, idx) || idx == 0)
          return err(ErrorKind::kParse, path, at_line(lr.line()) + "bad face index '" + std::string(tok[k].substr(0, 40)) + "'");
        // Negative indices count back from the last vertex read so far.
        poly.push_back(idx > 0 ? idx - 1 : (long long)mesh.vertices.size() + idx);
      }
      if (Status s = add_polygon(mesh, poly, face_no++, path, lr.line()); !s) return s.error();
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ...: not geometry of a closed surface.
  }
  return mesh;
}

// ---------------------------------------------------------------- STL

/// Welds STL's per-triangle corners into shared vertices by exact coordinates.
class Welder {
 public:
  int index(const Vec3& p, Mesh& mesh) {
    Key k{norm(p[0]), norm(p[1]), norm(p[2])};
    auto [it, inserted] = map_.try_emplace(k, int(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(p);
    return it->second;
  }

 private:
  static double norm(double x) { return x == 0.0 ? 0.0 : x; }  // -0 and +0 are one point
  using Key = std::array<double, 3>;
  std::map<Key, int> map_;
};

Result<Mesh> read_stl_binary(const std::string& path, std::string_view data) {
  uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  Mesh mesh;
  Welder weld;
  mesh.faces.reserve(n);
  for (uint32_t t = 0; t < n; ++t) {
    const char* rec = data.data() + 84 + size_t(t) * 50;
    Face f;
    for (int c = 0; c < 3; ++c) {
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        uint32_t bits;
        std::memcpy(&bits, rec + 12 + 12 * c + 4 * k, 4);
        if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
        p[k] = double(std::bit_cast<float>(bits));
      }
      if (!p.allFinite())
        return err(ErrorKind::kNonFinite, path, "triangle " + std::to_string(t) + " has a non-finite coordinate");
      f[size_t(c)] = weld.index(p, mesh);
    }
    mesh.faces.push_back(f);
  }
  return mesh;
}

// Several solids in one file (exporters write one per part or per colour)
// are read into one mesh: all facets of all solids.
Result<Mesh> read_stl_ascii(const std::string& path, std::string_view text) {
  LineReader lr(text, 0);
  std::vector<std::string_view> tok;
  Mesh mesh;
  Welder weld;
  std::vector<long long> loop;
  bool in_solid = false, in_loop = false;
  long long solid_line = 0;
  int face_no = 0;
  while (lr.next(tok)) {
    const std::string_view k = tok[0];
    if (k == "solid") {
      if (in_solid)
        return err(ErrorKind::kParse, path,
                   at_line(lr.line()) + "'solid' inside the solid begun at line " + std::to_string(solid_line) +
                       " (missing 'endsolid')");
      in_solid = true;
      solid_line = lr.line();
      continue;
    }
    if (!in_solid)
      return err(ErrorKind::kParse, path,
                 at_line(lr.line()) + "'" + std::string(k.substr(0, 40)) + "' outside a 'solid' ... 'endsolid' block");
    if (k == "vertex") {
      if (!in_loop) return err(ErrorKind::kParse, path, at_line(lr.line()) + "'vertex' outside 'outer loop'");
      if (tok.size() < 4) return err(ErrorKind::kParse, path, at_line(lr.line()) + "vertex with fewer than 3 coordinates");
      Vec3 p;
      for (int c = 0; c < 3; ++c)
        if (!parse_double(tok[size_t(c + 1)], p[c]))
          return err(ErrorKind::kParse, path, at_line(lr.line()) + "bad number '" + std::string(tok[size_t(c + 1)].substr(0, 40)) + "'");
      if (!p.allFinite()) return err(ErrorKind::kNonFinite, path, at_line(lr.line()) + "non-finite vertex coordinate");
      loop.push_back(weld.index(p, mesh));
    } else if (k == "outer") {
      in_loop = true;
      loop.clear();
    } else if (k == "endloop") {
      if (!in_loop) return err(ErrorKind::kParse, path, at_line(lr.line()) + "'endloop' without 'outer loop'");
      in_loop = false;
      if (Status s = add_polygon(mesh, loop, face_no++, path, lr.line()); !s) return s.error();
    } else if (k == "endsolid") {
      if (in_loop) return err(ErrorKind::kParse, path, at_line(lr.line()) + "'endsolid' inside an open 'outer loop'");
      in_solid = false;
    } else if (k != "facet" && k != "endfacet") {
      return err(ErrorKind::kParse, path, at_line(lr.line()) + "unexpected token '" + std::string(k.substr(0, 40)) + "'");
    }
  }
  if (in_solid) return err(ErrorKind::kParse, path, "truncated ASCII STL (no 'endsolid')");
  return mesh;
}

Result<Mesh> read_stl(const std::string& path, std::string_view data) {
  if (data.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    if (84 + uint64_t(n) * 50 == data.size()) return read_stl_binary(path, data);
  }
  // Binary files may also begin with "solid"; the exact size test above wins.
  size_t i = 0;
  while (i < data.size() && std::isspace((unsigned char)data[i])) ++i;
  if (data.compare(i, 5, "solid") == 0 && data.find("facet", i) != std::string_view::npos)
    return read_stl_ascii(path, data);
  if (data.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    return err(ErrorKind::kParse, path,
               "binary STL header declares " + std::to_string(n) + " triangles (" + std::to_string(84 + uint64_t(n) * 50) +
                   " bytes) but the file has " + std::to_string(data.size()) + " bytes (truncated or not STL)");
  }
  return err(ErrorKind::kParse, path, "not an STL file (too short for binary, no 'solid' header)");
}

// ---------------------------------------------------------------- PLY

enum class PlyType { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64, kBad };

PlyType ply_type(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::kI8;
  if (s == "uchar" || s == "uint8") return PlyType::kU8;
  if (s == "short" || s == "int16") return PlyType::kI16;
  if (s == "ushort" || s == "uint16") return PlyType::kU16;
  if (s == "int" || s == "int32") return PlyType::kI32;
  if (s == "uint" || s == "uint32") return PlyType::kU32;
  if (s == "float" || s == "float32") return PlyType::kF32;
  if (s == "double" || s == "float64") return PlyType::kF64;
  return PlyType::kBad;
}

size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::kI8: case PlyType::kU8: return 1;
    case PlyType::kI16: case PlyType::kU16: return 2;
    case PlyType::kI32: case PlyType::kU32: case PlyType::kF32: return 4;
    case PlyType::kF64: return 8;
    default: return 0;
  }
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kBad;
  bool list = false;
  PlyType count_type = PlyType::kBad;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

/// Reads PLY scalars from either the ASCII token stream or the binary body.
class PlyBody {
 public:
  PlyBody(std::string_view body, int format) : body_(body), format_(format) {}

  bool read(PlyType t, double& out) {
    if (format_ == 0) {
      while (pos_ < body_.size() && std::isspace((unsigned char)body_[pos_])) ++pos_;
      size_t e = pos_;
      while (e < body_.size() && !std::isspace((unsigned char)body_[e])) ++e;
      if (e == pos_) return false;
      const bool ok = parse_double(body_.substr(pos_, e - pos_), out);
      pos_ = e;
      return ok;
    }
    const size_t n = ply_size(t);
    if (pos_ + n > body_.size()) return false;
    unsigned char b[8];
    std::memcpy(b, body_.data() + pos_, n);
    pos_ += n;
    const bool file_le = format_ == 1;
    if (file_le != (std::endian::native == std::endian::little)) std::reverse(b, b + n);
    switch (t) {
      case PlyType::kI8: out = double(int8_t(b[0])); break;
      case PlyType::kU8: out = double(b[0]); break;
      case PlyType::kI16: { int16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::kU16: { uint16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::kI32: { int32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::kU32: { uint32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::kF32: { float v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::kF64: { double v; std::memcpy(&v, b, 8); out = v; break; }
      default: return false;
    }
    return true;
  }

 private:
  std::string_view body_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
  size_t pos_ = 0;
};

/// Fewest bytes one row of `e` takes: every scalar and list count once (lists
/// may be empty); in ASCII a token and a separator per property.
double ply_min_row_bytes(const PlyElement& e, int format) {
  double bytes = 0;
  for (const PlyProperty& p : e.props) bytes += format == 0 ? 2.0 : double(ply_size(p.list ? p.count_type : p.type));
  return bytes;
}

/// A header declaring more rows than the body can hold is refused before any
/// row is read: a lying count must not make the reader allocate or spin.
Status check_ply_counts(const std::string& path, const std::vector<PlyElement>& elements, int format,
                        size_t body_bytes) {
  double needed = 0;
  for (const PlyElement& e : elements) needed += double(e.count) * ply_min_row_bytes(e, format);
  if (format == 0) needed -= 1.0;  // the last token needs no separator
  if (needed <= double(body_bytes)) return Ok{};
  std::string declared;
  int listed = 0;
  for (const PlyElement& e : elements) {
    if (e.count == 0 || e.props.empty()) continue;
    if (++listed > 4) {
      declared += ", ...";
      break;
    }
    declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " '" + e.name.substr(0, 40) + "'";
  }
  return err(ErrorKind::kParse, path,
             "header declares " + declared + " rows, which need at least " + std::to_string((long long)needed) +
                 " bytes, but the data after the header has " + std::to_string(body_bytes) +
                 " (truncated file or wrong header)");
}

Result<Mesh> read_ply(const std::string& path, std::string_view data) {
  const size_t end_header = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0) return err(ErrorKind::kParse, path, "missing 'ply' magic");
  if (end_header == std::string_view::npos) return err(ErrorKind::kParse, path, "truncated PLY header (no 'end_header')");
  size_t body_start = data.find('\n', end_header);
  body_start = body_start == std::string_view::npos ? data.size() : body_start + 1;
  LineReader lr(data.substr(0, end_header), 0);
  std::vector<std::string_view> tok;
  std::vector<PlyElement> elements;
  int format = -1;
  while (lr.next(tok)) {
    if (tok[0] == "format" && tok.size() >= 2) {
      if (tok[1] == "ascii") format = 0;
      else if (tok[1] == "binary_little_endian") format = 1;
      else if (tok[1] == "binary_big_endian") format = 2;
      else return err(ErrorKind::kParse, path, "unknown PLY format '" + std::string(tok[1].substr(0, 40)) + "'");
    } else if (tok[0] == "element" && tok.size() >= 3) {
      PlyElement e;
      e.name = std::string(tok[1]);
      if (!parse_long(tok[2], e.count) || e.count < 0 || e.count > INT32_MAX)
        return err(ErrorKind::kParse, path, at_line(lr.line()) + "bad element count");
      elements.push_back(e);
    } else if (tok[0] == "property") {
      if (elements.empty()) return err(ErrorKind::kParse, path, at_line(lr.line()) + "property before any element");
      PlyProperty p;
      if (tok.size() >= 5 && tok[1] == "list") {
        p.list = true;
        p.count_type = ply_type(tok[2]);
        p.type = ply_type(tok[3]);
        p.name = std::string(tok[4]);
      } else if (tok.size() >= 3) {
        p.type = ply_type(tok[1]);
        p.name = std::string(tok[2]);
      }
      if (p.type == PlyType::kBad || (p.list && p.count_type == PlyType::kBad))
        return err(ErrorKind::kParse, path, at_line(lr.line()) + "bad property declaration");
      elements.back().props.push_back(p);
    } else if (tok[0] != "ply" && tok[0] != "comment" && tok[0] != "obj_info") {
      return err(ErrorKind::kParse, path, at_line(lr.line()) + "unexpected header line '" + std::string(tok[0].substr(0, 40)) + "'");
    }
  }
  if (format < 0) return err(ErrorKind::kParse, path, "PLY header has no format line");
  const std::string_view body_bytes = data.substr(body_start);
  if (Status s = check_ply_counts(path, elements, format, body_bytes.size()); !s) return s.error();

  PlyBody body(body_bytes, format);
  Mesh mesh;
  std::vector<long long> poly;
  long long declared_vertices = -1;
  int face_no = 0;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (int k = 0; k < int(e.props.size()); ++k) {
      const std::string& n = e.props[size_t(k)].name;
      if (n == "x") ix = k;
      if (n == "y") iy = k;
      if (n == "z") iz = k;
      if (e.props[size_t(k)].list && (n == "vertex_indices" || n == "vertex_index")) iface = k;
    }
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) return err(ErrorKind::kParse, path, "vertex element lacks x, y or z");
      declared_vertices = e.count;
    }
    if (is_face && iface < 0) return err(ErrorKind::kParse, path, "face element lacks a vertex_indices list");
    if (e.props.empty()) continue;  // rows without properties hold no bytes: nothing to read, however many
    for (long long r = 0; r < e.count; ++r) {
      Vec3 p = Vec3::Zero();
      poly.clear();
      for (int k = 0; k < int(e.props.size()); ++k) {
        const PlyProperty& pr = e.props[size_t(k)];
        double v = 0;
        if (!pr.list) {
          if (!body.read(pr.type, v))
            return err(ErrorKind::kParse, path, "truncated or bad PLY data in element '" + e.name + "' row " + std::to_string(r));
          if (k == ix) p[0] = v;
          if (k == iy) p[1] = v;
          if (k == iz) p[2] = v;
          continue;
        }
        double cnt = 0;
        if (!body.read(pr.count_type, cnt) || cnt < 0 || cnt > 1e6 || cnt != std::floor(cnt))
          return err(ErrorKind::kParse, path, "truncated or bad PLY list in element '" + e.name + "' row " + std::to_string(r));
        for (long long j = 0; j < (long long)cnt; ++j) {
          if (!body.read(pr.type, v))
            return err(ErrorKind::kParse, path, "truncated PLY data in element '" + e.name + "' row " + std::to_string(r));
          if (k == iface) {
            if (v != std::floor(v) || std::abs(v) > 4e9)
              return err(ErrorKind::kParse, path, "face " + std::to_string(r) + ": non-integer vertex index");
            poly.push_back((long long)v);
          }
        }
      }
      if (is_vertex) {
        if (Status s = check_finite(p, mesh.vertices.size(), path, 0); !s) return s.error();
        mesh.vertices.push_back(p);
      } else if (is_face) {
        if (declared_vertices < 0) return err(ErrorKind::kParse, path, "face element before vertex element");
        if (Status s = add_polygon(mesh, poly, face_no++, path, 0); !s) return s.error();
      }
    }
  }
  return mesh;
}

// ---------------------------------------------------------------- writers

void append_number(std::string& out, double v) {
  // Shortest representation that round-trips exactly (never more than 17
  // significant digits); keeps 0.5 as "0.5" instead of 17 digits of noise.
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? p : buf);
}

void append_int(std::string& out, long long v) {
  char buf[24];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, p);
}

// One "x y z" line per vertex, after `prefix` ("v " for OBJ).
void append_vertex_lines(std::string& s, const Mesh& m, const char* prefix) {
  for (const Vec3& v : m.vertices) {
    s += prefix;
    append_number(s, v[0]); s += ' ';
    append_number(s, v[1]); s += ' ';
    append_number(s, v[2]); s += '\n';
  }
}

// One face line per triangle: `prefix` then the indices plus `base` (1 for OBJ).
void append_face_lines(std::string& s, const Mesh& m, const char* prefix, int base) {
  for (const Face& f : m.faces) {
    s += prefix;
    append_int(s, f[0] + base); s += ' ';
    append_int(s, f[1] + base); s += ' ';
    append_int(s, f[2] + base); s += '\n';
  }
}

std::string format_off(const Mesh& m) {
  std::string s = "OFF\n";
  append_int(s, (long long)m.vertices.size());
  s += ' ';
  append_int(s, (long long)m.faces.size());
  s += " 0\n";
  append_vertex_lines(s, m, "");
  append_face_lines(s, m, "3 ", 0);
  return s;
}

std::string format_obj(const Mesh& m) {
  std::string s = "# written by ipack\n";
  append_vertex_lines(s, m, "v ");
  append_face_lines(s, m, "f ", 1);
  return s;
}

std::string format_ply(const Mesh& m) {
  std::string s = "ply\nformat ascii 1.0\ncomment written by ipack\nelement vertex ";
  append_int(s, (long long)m.vertices.size());
  s += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_int(s, (long long)m.faces.size());
  s += "\nproperty list uchar int vertex_indices\nend_header\n";
  append_vertex_lines(s, m, "");
  append_face_lines(s, m, "3 ", 0);
  return s;
}

void put_u32(std::string& s, uint32_t v) {
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  s.append(reinterpret_cast<const char*>(&v), 4);
}
void put_f32(std::string& s, float f) { put_u32(s, std::bit_cast<uint32_t>(f)); }

std::string format_stl(const Mesh& m) {
  std::string s(80, ' ');
  std::memcpy(s.data(), "binary STL written by ipack", 27);
  put_u32(s, uint32_t(m.faces.size()));
  s.reserve(84 + 50 * m.faces.size());
  for (const Face& f : m.faces) {
    const Vec3& a = m.vertices[size_t(f[0])];
    const Vec3& b = m.vertices[size_t(f[1])];
    const Vec3& c = m.vertices[size_t(f[2])];
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len > 0) n /= len;
    for (int k = 0; k < 3; ++k) put_f32(s, float(n[k]));
    for (const Vec3* p : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) put_f32(s, float((*p)[k]));
    s.append(2, '\0');
  }
  return s;
}

Status validate_indices(const std::string& path, const Mesh& m) {
  const int nv = int(m.vertices.size());
  for (size_t i = 0; i < m.faces.size(); ++i)
    for (int v : m.faces[i])
      if (v < 0 || v >= nv)
        return err(ErrorKind::kBadIndex, path, "refusing to write: face " + std::to_string(i) + " refers to vertex " + std::to_string(v));
  return Ok{};
}

// A 3MF file as one mesh: its build items placed (world coordinates), or
// its objects as they are when the build places none.
Result<Mesh> read_3mf_as_mesh(const std::string& path) {
  Result<Build3mf> build = read_3mf_build(path);
  if (!build) return build.error();
  if (build->items.empty()) return merge_meshes(build->objects);
  std::vector<Mesh> placed;
  for (const Build3mfItem& item : build->items) {
    Mesh mesh = build->objects[std::size_t(item.object)];
    for (Vec3& v : mesh.vertices) v = item.linear * v + item.translation;
    placed.push_back(std::move(mesh));
  }
  return merge_meshes(placed);
}

}  // namespace

Result<Mesh> read_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".3mf") return read_3mf_as_mesh(path);
  if (ext != ".off" && ext != ".obj" && ext != ".stl" && ext != ".ply")
    return err(ErrorKind::kUnsupportedFormat, path,
               "unsupported mesh extension '" + ext + "' (use .off .obj .stl .ply .3mf)");
  Result<std::string> data = slurp(path);
  if (!data) return data.error();
  const std::string_view text = *data;
  if (ext == ".off") return read_off(path, text);
  if (ext == ".obj") return read_obj(path, text);
  if (ext == ".stl") return read_stl(path, text);
  return read_ply(path, text);
}

Status write_mesh(const std::string& path, const Mesh& mesh) {
  const std::string ext = lower_extension(path);
  if (Status s = validate_indices(path, mesh); !s) return s;
  if (ext == ".off") return write_file_atomically(path, format_off(mesh));
  if (ext == ".obj") return write_file_atomically(path, format_obj(mesh));
  if (ext == ".ply") return write_file_atomically(path, format_ply(mesh));
  if (ext == ".stl") return write_file_atomically(path, format_stl(mesh));
  if (ext == ".3mf") return write_3mf(path, {mesh});
  return err(ErrorKind::kUnsupportedFormat, path, "unsupported output extension '" + ext + "' (use .off .obj .stl .ply .3mf)");
}

double written_vertex_shift(double magnitude) {
  constexpr double kFloatRounding = 0x1p-24;  // half an ulp of a float, relative
  constexpr double kSixDecimals = 5e-7;       // lib3mf 1.8 writes "%f"
  return std::sqrt(3.0) * (kFloatRounding * std::abs(magnitude) + kSixDecimals);
}

}  // namespace ipack::geometry
