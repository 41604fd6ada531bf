#include "systole/geodesic/trace.hpp"

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/layout.hpp"

namespace systole::geodesic {

using exact::Expr;
using geometry::Point2;
using mesh::HalfedgeMesh;

namespace {
Expr cross(const Expr& ax, const Expr& ay, const Expr& bx, const Expr& by) {
  return ax * by - ay * bx;
}
}  // namespace

TraceResult trace_straightest(const Surface& s, const SurfacePoint& start, const Expr& dx, const Expr& dy, const Expr& length,
                              std::size_t max_crossings) {
  geometry::validate(start, s);
  SYSTOLE_CHECK_ARGUMENT(start.kind == SurfacePoint::Kind::kFace, "trace: the start must be a face point f:ID:B0,B1,B2");
  SYSTOLE_CHECK_ARGUMENT(!(exact::sign(dx) == 0 && exact::sign(dy) == 0), "trace: the direction is the zero vector");
  SYSTOLE_CHECK_ARGUMENT(exact::sign(length) >= 0, "trace: negative length");
  const auto& m = s.mesh();
  Index h0 = m.face_halfedge(start.element);
  geometry::Unfolding u = geometry::layout_face(s, h0);
  // Frame of the unfolding; the direction given in the unscaled frame of h0
  // is parallel in the scaled one.
  Point2 c[3] = {u.points[0], u.points[1], u.points[2]};
  Expr px = Expr(start.bary[0]) * c[0].x + Expr(start.bary[1]) * c[1].x + Expr(start.bary[2]) * c[2].x;
  Expr py = Expr(start.bary[0]) * c[0].y + Expr(start.bary[1]) * c[1].y + Expr(start.bary[2]) * c[2].y;
  // Travelled distance² in the frame = s² |D|²; stop at s_max with s_max² |D|² = L² · scale2.
  Expr d2 = dx * dx + dy * dy;
  Expr smax2 = length * length * u.scale2 / d2;
  TraceResult r;
  PathPoint p0;
  p0.kind = SurfacePoint::Kind::kFace;
  p0.element = start.element;
  p0.where = start;
  r.points.push_back(p0);
  Index hs[3] = {h0, m.next(h0), m.prev(h0)};  // hs[k] runs c[k] → c[k+1]
  Index entry = mesh::kNone;
  Expr s_prev(0);  // ray parameter of the last crossing
  for (;;) {
    // Exit edge: the edge k (not the entry) crossed by the ray with the
    // smallest positive parameter: P + s D = c[k] + t (c[k+1] - c[k]).
    int best = -1;
    Expr best_s, best_t;
    for (int k = 0; k < 3; ++k) {
      if (hs[k] == entry) continue;
      const Point2 &a = c[k], &b = c[(k + 1) % 3];
      Expr ex = b.x - a.x, ey = b.y - a.y;
      Expr den = cross(dx, dy, ex, ey);
      if (exact::sign(den) == 0) continue;  // parallel
      Expr wx = a.x - px, wy = a.y - py;
      Expr sk = cross(wx, wy, ex, ey) / den;
      Expr tk = cross(wx, wy, dx, dy) / den;
      if (exact::compare(sk, s_prev) <= 0) continue;  // behind the current point
      if (exact::sign(tk) < 0 || exact::compare(tk, Expr(1)) > 0) continue;
      if (best < 0 || exact::compare(sk, best_s) < 0) best = k, best_s = sk, best_t = tk;
    }
    if (best < 0) throw NumericLimit("trace: no exit edge found (degenerate face)");
    // End inside this face?
    if (exact::compare(best_s * best_s, smax2) >= 0) {
      Expr sl = exact::sqrt(smax2);
      Expr ex = px + sl * dx, ey = py + sl * dy;
      // barycentrics of (ex, ey) w.r.t. the current corners
      Expr area = cross(c[1].x - c[0].x, c[1].y - c[0].y, c[2].x - c[0].x, c[2].y - c[0].y);
      Expr b1 = cross(ex - c[0].x, ey - c[0].y, c[2].x - c[0].x, c[2].y - c[0].y) / area;
      Expr b2 = cross(c[1].x - c[0].x, c[1].y - c[0].y, ex - c[0].x, ey - c[0].y) / area;
      Expr b0 = Expr(1) - b1 - b2;
      Index f = m.face(hs[0]);
      // Re-express w.r.t. face_vertices(f) (which start at face_halfedge(f)).
      Expr bb[3] = {b0, b1, b2};
      int shift = 0;
      while (hs[shift] != m.face_halfedge(f)) ++shift;
      for (int k = 0; k < 3; ++k) r.end_bary[static_cast<size_t>(k)] = bb[(k + shift) % 3];
      r.end_face = f;
      r.end = TraceResult::End::kLength;
      r.length = length;
      PathPoint e;
      e.kind = SurfacePoint::Kind::kFace;
      e.element = f;
      r.points.push_back(e);
      return r;
    }
    Index g = hs[best];
    // Through a vertex exactly: stop there (the straightest continuation
    // at a cone point is not a straight line).
    if (exact::sign(best_t) == 0 || exact::compare(best_t, Expr(1)) == 0) {
      r.end = TraceResult::End::kVertex;
      r.end_vertex = exact::sign(best_t) == 0 ? m.origin(g) : m.tip(g);
      r.length = exact::sqrt(best_s * best_s * d2 / u.scale2);
      PathPoint e;
      e.kind = SurfacePoint::Kind::kVertex;
      e.element = r.end_vertex;
      e.where = SurfacePoint::vertex(r.end_vertex);
      r.points.push_back(e);
      return r;
    }
    if (r.edges_crossed.size() >= max_crossings)
      throw NumericLimit("trace: " + std::to_string(max_crossings) + " edges crossed before the length was travelled (" +
                         Expr(exact::sqrt(best_s * best_s * d2 / u.scale2)).decimal(6) +
                         " so far); allow more with --max-crossings N (each crossing is kept as an exact point)");
    r.points.push_back(edge_point(g, best_t));
    r.edges_crossed.push_back(m.edge(g));
    s_prev = best_s;
    Index t = HalfedgeMesh::twin(g);
    if (m.is_boundary(t)) {
      r.end = TraceResult::End::kBoundary;
      r.length = exact::sqrt(best_s * best_s * d2 / u.scale2);
      return r;
    }
    // Unfold the next face across g (t runs c[best+1] → c[best]).
    const Point2 &a = c[best], &b = c[(best + 1) % 3];
    Point2 apex = geometry::apex(b, a, s.squared_length(m.edge(t)), s.squared_length(m.edge(m.prev(t))),
                                 s.squared_length(m.edge(m.next(t))), s.sqrt_heron16(m.face(t)));
    Point2 nc[3] = {b, a, apex};
    c[0] = nc[0], c[1] = nc[1], c[2] = nc[2];
    hs[0] = t, hs[1] = m.next(t), hs[2] = m.prev(t);
    entry = t;
  }
}

}  // namespace systole::geodesic
