#include "systole/geometry/layout.hpp"

#include "systole/errors.hpp"

namespace systole::geometry {

Point2 apex(const Point2& p, const Point2& q, const Expr& pq2, const Expr& to_p, const Expr& to_q, const Expr& root_h16) {
  Expr two_pq2 = Expr(2) * pq2;
  Expr t = (to_p - to_q + pq2) / two_pq2;
  Expr u = root_h16 / two_pq2;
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
  SYSTOLE_CHECK_ARGUMENT(!m.is_boundary(h), "cannot lay out a boundary halfedge");
  Unfolding u;
  u.scale2 = s.squared_length(m.edge(h));
  Point2 p0{Expr(0), Expr(0)}, p1{u.scale2, Expr(0)};
  Point2 p2 = apex(p0, p1, u.scale2, s.squared_length(m.edge(m.prev(h))), s.squared_length(m.edge(m.next(h))), s.sqrt_heron16(m.face(h)));
  u.points = {p0, p1, p2};
  u.vertices = {m.origin(h), m.tip(h), m.origin(m.prev(h))};
  u.faces = {m.face(h)};
  return u;
}

StripBuilder::StripBuilder(const Surface& s, Index h) : s_(&s), u_(layout_face(s, h)) {
  const auto& m = s.mesh();
  cur_[0] = h;
  cur_[1] = m.next(h);
  cur_[2] = m.prev(h);
}

int StripBuilder::side(Index g) const {
  for (int k = 0; k < 3; ++k)
    if (cur_[k] == g) return k;
  return -1;
}

void StripBuilder::cross(Index g) {
  const auto& m = s_->mesh();
  int k = side(g);
  SYSTOLE_CHECK_ARGUMENT(k >= 0, "unfold_strip: halfedge " + std::to_string(g) + " is not on the current face");
  Index t = mesh::HalfedgeMesh::twin(g);
  SYSTOLE_CHECK_ARGUMENT(!m.is_boundary(t), "unfold_strip: cannot cross boundary edge " + std::to_string(m.edge(g)));
  size_t pa = idx_[k], pb = idx_[(k + 1) % 3];  // g runs pa→pb; t runs pb→pa
  Point2 r = apex(u_.points[pb], u_.points[pa], s_->squared_length(m.edge(t)), s_->squared_length(m.edge(m.prev(t))),
                  s_->squared_length(m.edge(m.next(t))), s_->sqrt_heron16(m.face(t)));
  u_.points.push_back(r);
  u_.vertices.push_back(m.origin(m.prev(t)));
  u_.faces.push_back(m.face(t));
  cur_[0] = t;
  cur_[1] = m.next(t);
  cur_[2] = m.prev(t);
  idx_[0] = pb;
  idx_[1] = pa;
  idx_[2] = u_.points.size() - 1;
}

Unfolding unfold_strip(const Surface& s, Index h, const std::vector<Index>& crossed) {
  StripBuilder b(s, h);
  for (Index g : crossed) b.cross(g);
  return b.take();
}

}  // namespace systole::geometry
