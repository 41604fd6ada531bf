// STL reader, ascii and binary. STL stores each triangle with its own three
// corners; they are welded into shared vertices when their coordinates are
// exactly equal (no tolerance: "exactness is the product").
#include <cmath>
#include <cstring>
#include <map>

#include "parse_util.hpp"
#include "systole/io/mesh_data.hpp"

namespace systole::io {
using detail::fail;

namespace {
struct Welder {
  std::map<std::array<std::string, 3>, Index> ids;
  MeshData* m;
  Index add(Point3 p) {
    std::array<std::string, 3> key{p[0].get_str(), p[1].get_str(), p[2].get_str()};
    auto [it, fresh] = ids.emplace(key, static_cast<Index>(m->positions.size()));
    if (fresh) m->positions.push_back(std::move(p));
    return it->second;
  }
};
}  // namespace

MeshData read_stl(const std::string& bytes, const std::string& path) {
  MeshData m;
  m.path = path;
  Welder w{{}, &m};
  if (bytes.empty()) fail(path, 0, "empty file");
  bool binary_size_ok = false;
  if (bytes.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    binary_size_ok = bytes.size() == 84 + 50ull * n;
  }
  bool ascii = bytes.compare(0, 5, "solid") == 0 && !binary_size_ok;
  if (!ascii) {
    if (bytes.size() < 84) fail(path, 0, "binary STL shorter than its 84-byte header");
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (bytes.size() < 84 + 50ull * n)
      fail(path, 0, "binary STL declares " + std::to_string(n) + " triangles but holds only " + std::to_string((bytes.size() - 84) / 50));
    for (std::uint32_t t = 0; t < n; ++t) {
      const char* rec = bytes.data() + 84 + 50ull * t + 12;  // skip the normal
      std::vector<Index> tri;
      for (int c = 0; c < 3; ++c) {
        Point3 p;
        for (int k = 0; k < 3; ++k) {
          float v;
          std::memcpy(&v, rec + 12 * c + 4 * k, 4);
          if (!std::isfinite(v)) fail(path, 0, "triangle " + std::to_string(t) + ": coordinate is NaN or infinite");
          p[static_cast<size_t>(k)] = exact::rational_from_double(static_cast<double>(v));
        }
        tri.push_back(w.add(std::move(p)));
      }
      m.polygons.push_back(tri);
      m.polygon_lines.push_back(t + 1);
    }
    return m;
  }
  detail::Lines lines(bytes, false);
  std::vector<std::string_view> tok;
  std::vector<Index> tri;
  bool ended = false;
  long facet_line = 0;
  while (lines.next(tok)) {
    long ln = lines.line();
    if (tok[0] == "solid" || tok[0] == "outer" || tok[0] == "endloop") continue;
    if (tok[0] == "facet") {
      tri.clear();
      facet_line = ln;
    } else if (tok[0] == "vertex") {
      if (tok.size() != 4) fail(path, ln, "vertex needs three coordinates");
      Point3 p;
      for (size_t k = 0; k < 3; ++k) p[k] = detail::number(tok[k + 1], path, ln, "vertex");
      tri.push_back(w.add(std::move(p)));
    } else if (tok[0] == "endfacet") {
      if (tri.size() != 3) fail(path, ln, "facet has " + std::to_string(tri.size()) + " vertices (STL facets are triangles)");
      m.polygons.push_back(tri);
      m.polygon_lines.push_back(facet_line);
    } else if (tok[0] == "endsolid") {
      ended = true;
      break;
    } else {
      fail(path, ln, "unexpected \"" + std::string(tok[0]) + "\" in ASCII STL");
    }
  }
  if (!ended) fail(path, lines.line(), "ASCII STL ends without endsolid (truncated?)");
  return m;
}

}  // namespace systole::io
