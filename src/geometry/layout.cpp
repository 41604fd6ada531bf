#include "systole/geometry/layout.hpp"

#include "systole/errors.hpp"

namespace systole::geometry {

Point2 apex(const Point2& p, const Point2& q, const Expr& pq2, const Expr& to_p, const Expr& to_q, const Expr& h16) {
  Expr two_pq2 = Expr(2) * pq2;
  Expr t = (to_p - to_q + pq2) / two_pq2;
  Expr u = exact::sqrt(h16) / two_pq2;
  Expr dx = q.x - p.x, dy = q.y - p.y;
  // p + t·(q - p) + u·perp(q - p), perp(x, y) = (-y, x)
  return {p.x + t * dx - u * dy, p.y + t * dy + u * dx};
}

Expr Unfolding::squared_distance(size_t i, size_t j) const {
  Expr dx = points[i].x - points[j].x, dy = points[i].y - points[j].y;
  return (dx * dx + dy * dy) / scale2;
}

Unfolding layout_face(const Surface& s, Index h) {
  const auto& m = s.mesh();
  if (m.is_boundary(h)) throw InvalidInput("cannot lay out a boundary halfedge");
  Unfolding u;
  u.scale2 = s.squared_length(m.edge(h));
  Point2 p0{Expr(0), Expr(0)}, p1{u.scale2, Expr(0)};
  Point2 p2 = apex(p0, p1, u.scale2, s.squared_length(m.edge(m.prev(h))), s.squared_length(m.edge(m.next(h))),
                   s.heron16(m.face(h)));
  u.points = {p0, p1, p2};
  u.vertices = {m.origin(h), m.tip(h), m.origin(m.prev(h))};
  u.faces = {m.face(h)};
  return u;
}

Unfolding unfold_strip(const Surface& s, Index h, const std::vector<Index>& crossed) {
  const auto& m = s.mesh();
  Unfolding u = layout_face(s, h);
  // Map from the current face's halfedges to point indices.
  Index cur[3] = {h, m.next(h), m.prev(h)};
  size_t idx[3] = {0, 1, 2};  // point index of origin(cur[k])
  for (Index g : crossed) {
    int k = -1;
    for (int i = 0; i < 3; ++i)
      if (cur[i] == g) k = i;
    if (k < 0) throw InvalidInput("unfold_strip: halfedge " + std::to_string(g) + " is not on the current face");
    Index t = mesh::HalfedgeMesh::twin(g);
    if (m.is_boundary(t)) throw InvalidInput("unfold_strip: cannot cross boundary edge " + std::to_string(m.edge(g)));
    size_t pa = idx[k], pb = idx[(k + 1) % 3];  // g runs pa→pb; t runs pb→pa
    Point2 r = apex(u.points[pb], u.points[pa], s.squared_length(m.edge(t)), s.squared_length(m.edge(m.prev(t))),
                    s.squared_length(m.edge(m.next(t))), s.heron16(m.face(t)));
    u.points.push_back(r);
    u.vertices.push_back(m.origin(m.prev(t)));
    u.faces.push_back(m.face(t));
    cur[0] = t;
    cur[1] = m.next(t);
    cur[2] = m.prev(t);
    idx[0] = pb;
    idx[1] = pa;
    idx[2] = u.points.size() - 1;
  }
  return u;
}

}  // namespace systole::geometry
