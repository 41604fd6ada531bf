// OBJ reader: `v x y z [w]`, `f a a/b a/b/c a//c ...` with negative (relative)
// indices, `l` polylines; every other statement (vt, vn, g, o, s, usemtl,
// mtllib, ...) is ignored.
#include "parse_util.hpp"
#include "systole/io/mesh_data.hpp"

namespace systole::io {
using detail::fail;

namespace {
Index obj_index(std::string_view tok, long nv, const std::string& path, long line, const char* what) {
  std::string_view head = tok.substr(0, tok.find('/'));
  long v = detail::integer(head, path, line, what);
  if (v == 0) fail(path, line, std::string(what) + ": vertex index 0 (OBJ indices start at 1)");
  long idx = v > 0 ? v - 1 : nv + v;
  if (idx < 0 || idx >= nv)
    fail(path, line,
         std::string(what) + ": vertex index " + std::to_string(v) + " refers to no vertex (" + std::to_string(nv) + " defined so far)");
  return static_cast<Index>(idx);
}
}  // namespace

MeshData read_obj(const std::string& text, const std::string& path) {
  MeshData m;
  m.path = path;
  detail::Lines lines(text, true);
  std::vector<std::string_view> tok;
  bool any = false;
  while (lines.next(tok)) {
    any = true;
    long ln = lines.line();
    if (tok[0] == "v") {
      if (tok.size() < 4) fail(path, ln, "vertex needs three coordinates");
      Point3 p;
      for (size_t k = 0; k < 3; ++k) p[k] = detail::number(tok[k + 1], path, ln, "vertex");
      if (tok.size() >= 5) {
        // Homogeneous w: divide exactly (w = 1 is the common case). Extra
        // values beyond w (vertex colours) are ignored.
        exact::Rational w = detail::number(tok[4], path, ln, "vertex w");
        if (sgn(w) == 0) fail(path, ln, "vertex has w = 0 (a point at infinity)");
        if (w != 1 && tok.size() == 5)
          for (auto& c : p) c /= w;
      }
      m.positions.push_back(std::move(p));
    } else if (tok[0] == "f" || tok[0] == "l") {
      bool face = tok[0] == "f";
      std::vector<Index> poly;
      for (size_t k = 1; k < tok.size(); ++k)
        poly.push_back(obj_index(tok[k], static_cast<long>(m.positions.size()), path, ln, face ? "face" : "line"));
      if (face) {
        if (poly.size() < 3) fail(path, ln, "face has " + std::to_string(poly.size()) + " vertices (at least 3 needed)");
        m.polygons.push_back(std::move(poly));
        m.polygon_lines.push_back(ln);
      } else {
        if (poly.size() < 2) fail(path, ln, "polyline needs at least two vertices");
        m.polylines.push_back(std::move(poly));
      }
    }
    if (static_cast<long>(m.positions.size()) > detail::kMaxElements) fail(path, ln, "too many vertices");
  }
  if (!any) fail(path, 0, "empty file (no OBJ statements)");
  return m;
}

}  // namespace systole::io
