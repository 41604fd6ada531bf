#include "systole/geometry/surface_point.hpp"

#include "systole/errors.hpp"

namespace systole::geometry {

SurfacePoint SurfacePoint::vertex(Index v) {
  SurfacePoint p;
  p.kind = Kind::kVertex;
  p.element = v;
  return p;
}
SurfacePoint SurfacePoint::on_edge(Index e, const Rational& t) {
  SurfacePoint p;
  p.kind = Kind::kEdge;
  p.element = e;
  p.t = t;
  return p;
}
SurfacePoint SurfacePoint::in_face(Index f, const std::array<Rational, 3>& b) {
  SurfacePoint p;
  p.kind = Kind::kFace;
  p.element = f;
  p.bary = b;
  return p;
}

std::string SurfacePoint::to_string() const {
  switch (kind) {
    case Kind::kVertex: return "v:" + std::to_string(element);
    case Kind::kEdge: return "e:" + std::to_string(element) + ":" + t.get_str();
    case Kind::kFace: return "f:" + std::to_string(element) + ":" + bary[0].get_str() + "," + bary[1].get_str() + "," + bary[2].get_str();
  }
  return "?";
}

namespace {
Index parse_id(const std::string& s, const std::string& spec) {
  if (s.empty() || s.size() > 10 || s.find_first_not_of("0123456789") != std::string::npos)
    throw InvalidInput("surface point " + quote_input(spec) + ": " + quote_input(s) + " is not an element id");
  long v = std::stol(s);
  SYSTOLE_CHECK_ARGUMENT(v <= 2147483647L, "surface point " + quote_input(spec) + ": id too large");
  return static_cast<Index>(v);
}
Rational parse_q(const std::string& s, const std::string& spec) {
  std::string why;
  auto q = exact::parse_rational(s, &why);
  SYSTOLE_CHECK_ARGUMENT(q, "surface point " + quote_input(spec) + ": " + quote_input(s) + ": " + why);
  return *q;
}
}  // namespace

SurfacePoint parse_surface_point(const std::string& spec) {
  auto c1 = spec.find(':');
  if (c1 == std::string::npos || c1 == 0)
    throw InvalidInput("surface point " + quote_input(spec) + ": expected v:ID, e:ID:T or f:ID:B0,B1,B2");
  std::string kind = spec.substr(0, c1);
  auto c2 = spec.find(':', c1 + 1);
  std::string id = spec.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1);
  std::string rest = c2 == std::string::npos ? "" : spec.substr(c2 + 1);
  if (kind == "v") {
    SYSTOLE_CHECK_ARGUMENT(c2 == std::string::npos, "surface point " + quote_input(spec) + ": a vertex takes no parameter");
    return SurfacePoint::vertex(parse_id(id, spec));
  }
  if (kind == "e") {
    SYSTOLE_CHECK_ARGUMENT(!rest.empty(), "surface point " + quote_input(spec) + ": an edge point needs e:ID:T");
    return SurfacePoint::on_edge(parse_id(id, spec), parse_q(rest, spec));
  }
  if (kind == "f") {
    std::array<Rational, 3> b;
    size_t pos = 0;
    for (int i = 0; i < 3; ++i) {
      size_t comma = rest.find(',', pos);
      if ((i < 2) != (comma != std::string::npos))
        throw InvalidInput("surface point " + quote_input(spec) + ": a face point needs three barycentrics f:ID:B0,B1,B2");
      b[static_cast<size_t>(i)] = parse_q(rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos), spec);
      pos = comma + 1;
    }
    return SurfacePoint::in_face(parse_id(id, spec), b);
  }
  throw InvalidInput("surface point " + quote_input(spec) + ": unknown kind " + quote_input(kind) + " (use v, e or f)");
}

void validate(const SurfacePoint& p, const Surface& s) {
  const auto& m = s.mesh();
  std::string what = "surface point " + p.to_string() + ": ";
  switch (p.kind) {
    case SurfacePoint::Kind::kVertex:
      if (p.element < 0 || p.element >= m.num_vertices())
        throw InvalidInput(what + "vertex id out of range (the surface has " + std::to_string(m.num_vertices()) + " vertices)");
      break;
    case SurfacePoint::Kind::kEdge:
      if (p.element < 0 || p.element >= m.num_edges())
        throw InvalidInput(what + "edge id out of range (the surface has " + std::to_string(m.num_edges()) + " edges)");
      SYSTOLE_CHECK_ARGUMENT(!(p.t < 0 || p.t > 1), what + "t must lie in [0, 1]");
      break;
    case SurfacePoint::Kind::kFace:
      if (p.element < 0 || p.element >= m.num_faces())
        throw InvalidInput(what + "face id out of range (the surface has " + std::to_string(m.num_faces()) + " faces)");
      for (const auto& b : p.bary) SYSTOLE_CHECK_ARGUMENT(b >= 0, what + "barycentric coordinates must be non-negative");
      SYSTOLE_CHECK_ARGUMENT(p.bary[0] + p.bary[1] + p.bary[2] == 1, what + "barycentric coordinates must sum to 1");
      break;
  }
}

SurfacePoint canonical(const SurfacePoint& p, const Surface& s) {
  validate(p, s);
  const auto& m = s.mesh();
  if (p.kind == SurfacePoint::Kind::kEdge) {
    const Index h = mesh::HalfedgeMesh::halfedge(p.element);
    if (p.t == 0) return SurfacePoint::vertex(m.origin(h));
    if (p.t == 1) return SurfacePoint::vertex(m.tip(h));
    return p;
  }
  if (p.kind != SurfacePoint::Kind::kFace) return p;
  const Index h0 = m.face_halfedge(p.element);
  const Index hs[3] = {h0, m.next(h0), m.prev(h0)};  // corner k = origin(hs[k])
  int zeros = 0, zero = -1;
  for (int k = 0; k < 3; ++k)
    if (sgn(p.bary[static_cast<size_t>(k)]) == 0) ++zeros, zero = k;
  if (zeros == 2)
    for (int k = 0; k < 3; ++k)
      if (sgn(p.bary[static_cast<size_t>(k)]) != 0) return SurfacePoint::vertex(m.origin(hs[k]));
  if (zeros != 1) return p;
  // On the side from corner zero+1 to corner zero+2, at the weight of the latter.
  const Index g = hs[(zero + 1) % 3];
  const Index e = mesh::HalfedgeMesh::edge(g);
  const Rational& t = p.bary[static_cast<size_t>((zero + 2) % 3)];
  return SurfacePoint::on_edge(e, g == mesh::HalfedgeMesh::halfedge(e) ? t : Rational(1 - t));
}

Point3 position(const SurfacePoint& p, const Surface& s) {
  SYSTOLE_CHECK_ARGUMENT(s.embedded(), "an intrinsic surface has no 3D positions");
  validate(p, s);
  const auto& m = s.mesh();
  const auto& X = s.positions();
  auto at = [&](Index v) -> const Point3& { return X[static_cast<size_t>(v)]; };
  Point3 r;
  switch (p.kind) {
    case SurfacePoint::Kind::kVertex: return at(p.element);
    case SurfacePoint::Kind::kEdge: {
      Index h = mesh::HalfedgeMesh::halfedge(p.element);
      const Point3 &a = at(m.origin(h)), &b = at(m.tip(h));
      for (size_t i = 0; i < 3; ++i) r[i] = a[i] + p.t * (b[i] - a[i]);
      return r;
    }
    case SurfacePoint::Kind::kFace: {
      auto vs = m.face_vertices(p.element);
      for (size_t i = 0; i < 3; ++i) r[i] = p.bary[0] * at(vs[0])[i] + p.bary[1] * at(vs[1])[i] + p.bary[2] * at(vs[2])[i];
      return r;
    }
  }
  return r;
}

}  // namespace systole::geometry
