// Polygon triangulation rule (README, "Polygons"): triangles stay as they are;
// a planar polygon (decided exactly) is ear-clipped in the plane of its exact
// Newell normal with exact orientation tests; a nonplanar polygon is fanned
// from its first vertex; a planar polygon with no ear (self-intersecting) is
// an error naming its line.
#include "parse_util.hpp"
#include "systole/io/mesh_data.hpp"

namespace systole::io {

namespace {
using exact::Rational;

int sgn3(const Rational& q) {
  return sgn(q);
}

// Twice the signed area of (a, b, c) projected by dropping coordinate `drop`.
Rational orient(const Point3& a, const Point3& b, const Point3& c, int drop) {
  int u = (drop + 1) % 3, v = (drop + 2) % 3;
  return (b[static_cast<size_t>(u)] - a[static_cast<size_t>(u)]) * (c[static_cast<size_t>(v)] - a[static_cast<size_t>(v)]) -
         (b[static_cast<size_t>(v)] - a[static_cast<size_t>(v)]) * (c[static_cast<size_t>(u)] - a[static_cast<size_t>(u)]);
}

bool inside_closed(const Point3& p, const Point3& a, const Point3& b, const Point3& c, int drop, int s) {
  return s * sgn3(orient(a, b, p, drop)) >= 0 && s * sgn3(orient(b, c, p, drop)) >= 0 && s * sgn3(orient(c, a, p, drop)) >= 0;
}
}  // namespace

mesh::TriangleSoup triangulate(const MeshData& m, std::vector<std::string>* warnings) {
  mesh::TriangleSoup soup;
  soup.num_vertices = static_cast<Index>(m.positions.size());
  long nonplanar = 0, degenerate = 0;
  auto emit = [&](Index a, Index b, Index c, size_t f) {
    soup.triangles.push_back({a, b, c});
    soup.source_face.push_back(static_cast<Index>(f));
    soup.source_line.push_back(f < m.polygon_lines.size() ? m.polygon_lines[f] : 0);
  };
  for (size_t f = 0; f < m.polygons.size(); ++f) {
    const auto& poly = m.polygons[f];
    if (poly.size() == 3) {
      emit(poly[0], poly[1], poly[2], f);
      continue;
    }
    auto P = [&](Index v) -> const Point3& { return m.positions[static_cast<size_t>(v)]; };
    // Exact Newell normal.
    Point3 n{Rational(0), Rational(0), Rational(0)};
    for (size_t i = 0; i < poly.size(); ++i) {
      const Point3& a = P(poly[i]);
      const Point3& b = P(poly[(i + 1) % poly.size()]);
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    bool zero_normal = sgn(n[0]) == 0 && sgn(n[1]) == 0 && sgn(n[2]) == 0;
    if (zero_normal) {
      // Net area zero: a degenerate polygon, or a planar one whose lobes
      // cancel (a bow-tie), or a nonplanar one. Find a plane through three
      // non-collinear vertices to tell which.
      bool found = false;
      for (size_t i = 1; i < poly.size() && !found; ++i)
        for (size_t j = i + 1; j < poly.size() && !found; ++j) {
          Point3 u, w;
          for (size_t k = 0; k < 3; ++k) u[k] = P(poly[i])[k] - P(poly[0])[k], w[k] = P(poly[j])[k] - P(poly[0])[k];
          Point3 c{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
          if (sgn(c[0]) || sgn(c[1]) || sgn(c[2])) n = c, found = true;
        }
      if (!found) {  // all vertices collinear
        ++degenerate;
        for (size_t i = 1; i + 1 < poly.size(); ++i) emit(poly[0], poly[i], poly[i + 1], f);
        continue;
      }
    }
    bool planar = true;
    for (size_t i = 1; planar && i < poly.size(); ++i) {
      Rational d = 0;
      for (size_t k = 0; k < 3; ++k) d += (P(poly[i])[k] - P(poly[0])[k]) * n[k];
      if (sgn(d) != 0) planar = false;
    }
    if (planar && zero_normal)
      detail::fail(m.path, f < m.polygon_lines.size() ? m.polygon_lines[f] : 0,
                   "polygon " + std::to_string(f) + " is self-intersecting (its signed area is zero): it cannot be triangulated");
    if (!planar) {
      ++nonplanar;
      for (size_t i = 1; i + 1 < poly.size(); ++i) emit(poly[0], poly[i], poly[i + 1], f);
      continue;
    }
    int drop = 0;
    for (int k = 1; k < 3; ++k)
      if (abs(n[static_cast<size_t>(k)]) > abs(n[static_cast<size_t>(drop)])) drop = k;
    int s = sgn(n[static_cast<size_t>(drop)]);  // polygon orientation in the projection
    std::vector<Index> rest(poly.begin(), poly.end());
    while (rest.size() > 3) {
      bool clipped = false;
      for (size_t i = 0; i < rest.size() && !clipped; ++i) {
        Index a = rest[(i + rest.size() - 1) % rest.size()], b = rest[i], c = rest[(i + 1) % rest.size()];
        if (s * sgn3(orient(P(a), P(b), P(c), drop)) <= 0) continue;  // reflex or flat corner
        bool empty = true;
        for (Index q : rest) {
          if (q == a || q == b || q == c) continue;
          if (inside_closed(P(q), P(a), P(b), P(c), drop, s)) {
            empty = false;
            break;
          }
        }
        if (!empty) continue;
        emit(a, b, c, f);
        rest.erase(rest.begin() + static_cast<long>(i));
        clipped = true;
      }
      if (!clipped) {
        bool collinear = true;
        for (size_t i = 2; i < rest.size(); ++i)
          if (sgn(orient(P(rest[0]), P(rest[1]), P(rest[i]), drop)) != 0) collinear = false;
        if (!collinear)
          detail::fail(m.path, f < m.polygon_lines.size() ? m.polygon_lines[f] : 0,
                       "polygon " + std::to_string(f) + " is self-intersecting: it cannot be triangulated");
        ++degenerate;
        for (size_t i = 1; i + 1 < rest.size(); ++i) emit(rest[0], rest[i], rest[i + 1], f);
        rest.clear();
      }
    }
    if (rest.size() == 3) emit(rest[0], rest[1], rest[2], f);
  }
  if (warnings) {
    if (nonplanar) warnings->push_back(std::to_string(nonplanar) + " nonplanar polygons were triangulated as fans from their first vertex");
    if (degenerate) warnings->push_back(std::to_string(degenerate) + " polygons had collinear remainders and produced zero-area triangles");
  }
  return soup;
}

}  // namespace systole::io
