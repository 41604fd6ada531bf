#include "systole/intrinsic/tracing.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/layout.hpp"

namespace systole::intrinsic {

namespace {
using geometry::Point2;
using geometry::StripBuilder;
using HM = mesh::HalfedgeMesh;

Expr cross(const Point2& a, const Point2& b) {
  return a.x * b.y - a.y * b.x;
}
Point2 sub(const Point2& a, const Point2& b) {
  return {a.x - b.x, a.y - b.y};
}
Point2 scale(const Expr& t, const Point2& a) {
  return {t * a.x, t * a.y};
}
int orient(const Point2& a, const Point2& b, const Point2& c) {
  return exact::sign(cross(sub(b, a), sub(c, a)));
}

InputPoint vertex_point(Index v) {
  InputPoint p;
  p.kind = InputPoint::Kind::kVertex;
  p.element = v;
  return p;
}

// The point at parameter u along halfedge g, as a point of edge(g).
InputPoint edge_point(Index g, const Expr& u) {
  InputPoint p;
  p.kind = InputPoint::Kind::kEdge;
  p.element = HM::edge(g);
  p.t = (g & 1) ? Expr(1) - u : u;
  return p;
}

// Where segment X→Y meets side k (pa→pb) of the current face: the input
// point, at parameter u = cross(Y-X, X-pa) / cross(Y-X, pb-pa) along it.
InputPoint crossing_point(const StripBuilder& b, int k, const Point2& X, const Point2& Y) {
  const Point2& pa = b.corner(k);
  const Point2& pb = b.corner((k + 1) % 3);
  Point2 d = sub(Y, X);
  Expr u = cross(d, sub(X, pa)) / cross(d, sub(pb, pa));
  return edge_point(b.cur(k), u);
}

bool in_closed_face(const StripBuilder& b, const Point2& X) {
  for (int k = 0; k < 3; ++k)
    if (orient(b.corner(k), b.corner((k + 1) % 3), X) < 0) return false;
  return true;
}

// X (in the closed current face) as an input point: vertex, edge or face.
InputPoint point_in_face(const Surface& s, const StripBuilder& b, const Point2& X) {
  const auto& m = s.mesh();
  Expr area = cross(sub(b.corner(1), b.corner(0)), sub(b.corner(2), b.corner(0)));
  Expr lam[3];
  int sg[3];
  for (int k = 0; k < 3; ++k) {
    lam[k] = cross(sub(b.corner((k + 1) % 3), X), sub(b.corner((k + 2) % 3), X)) / area;
    sg[k] = exact::sign(lam[k]);
  }
  int zeros = (sg[0] == 0) + (sg[1] == 0) + (sg[2] == 0);
  if (zeros == 2) {
    for (int k = 0; k < 3; ++k)
      if (sg[k] != 0) return vertex_point(m.origin(b.cur(k)));
  }
  if (zeros == 1) {
    for (int k = 0; k < 3; ++k)
      if (sg[k] == 0) return edge_point(b.cur((k + 1) % 3), lam[(k + 2) % 3]);
  }
  InputPoint p;
  p.kind = InputPoint::Kind::kFace;
  p.element = m.face(b.cur(0));
  int k0 = b.side(m.face_halfedge(p.element));
  for (int j = 0; j < 3; ++j) p.bary[static_cast<size_t>(j)] = lam[(k0 + j) % 3];
  return p;
}

// Walks from X (inside the current face of b) straight to Y, appending the
// input edges crossed; returns Y's location.
InputPoint walk(const Surface& s, StripBuilder& b, const Point2& X, const Point2& Y, InputCurve& out) {
  const std::uint64_t guard = 8ull * static_cast<std::uint64_t>(s.mesh().num_faces()) + 64;
  int entered = -1;  // side of the current face we came through
  for (std::uint64_t step = 0; step < guard; ++step) {
    if (in_closed_face(b, Y)) return point_in_face(s, b, Y);
    int exit = -1;
    for (int k = 0; k < 3 && exit < 0; ++k) {
      if (k == entered) continue;
      if (orient(X, Y, b.corner(k)) < 0 && orient(X, Y, b.corner((k + 1) % 3)) > 0 && orient(b.corner(k), b.corner((k + 1) % 3), Y) < 0)
        exit = k;
    }
    SYSTOLE_ASSERT(!(exit < 0), "intrinsic tracing: a segment inside an intrinsic face meets an input vertex");
    bool at_start = orient(b.corner(exit), b.corner((exit + 1) % 3), X) == 0;
    if (!at_start) {
      InputPoint c = crossing_point(b, exit, X, Y);
      out.edges_crossed.push_back(c.element);
      out.points.push_back(std::move(c));
    }
    b.cross(b.cur(exit));
    entered = 0;
  }
  throw std::logic_error("intrinsic tracing: walk did not reach its end");
}

// Index, in the input outgoing halfedges at origin(h), of the input halfedge
// whose face h starts in.
std::int64_t start_index(const IntrinsicTriangulation& t, Index h) {
  return static_cast<std::int64_t>(t.roundabout(h)) - (t.shared(HM::edge(h)) ? 0 : 1);
}

// The strip of intrinsic halfedge h, replayed into b (already started at
// h's start halfedge); returns the tip's position.
Point2 run_strip(StripBuilder& b, const IntrinsicTriangulation::CrossingSequence& cs) {
  // A shared edge is the current face's first side: its tip is corner 1.
  if (cs.crossed.empty()) return b.corner(1);
  for (Index g : cs.crossed) b.cross(g);
  return b.unfolding().points.back();
}

// The two sides of face(a) at corner c = origin(a) — a and b =
// rotate_ccw(a) — in one frame: a's strip frame (c at the origin); b's tip
// is reached through the fan of input faces at c, then b's strip.
struct CornerFrame {
  IntrinsicTriangulation::CrossingSequence csa, csb;
  Point2 Qa, Qb;
};
CornerFrame corner_frame(const IntrinsicTriangulation& t, Index a) {
  const Surface& s = t.input();
  const auto& im = t.mesh();
  Index bh = im.rotate_ccw(a);
  CornerFrame cf{t.crossing_sequence(a), t.crossing_sequence(bh), {}, {}};
  Index c = im.origin(a);
  const std::int64_t d = static_cast<std::int64_t>(s.mesh().outgoing(c).size());
  StripBuilder fan(s, cf.csa.start);
  std::int64_t turns = ((start_index(t, bh) - start_index(t, a)) % d + d) % d;
  // b along an input boundary halfedge: its own face is the outside, so the
  // fan stops one face short, in the face whose last side is b's edge, and
  // b's tip is that face's corner 2 (the origin of prev, whose twin is b's).
  const bool b_on_boundary = cf.csb.crossed.empty() && s.mesh().is_boundary(cf.csb.start);
  if (b_on_boundary) --turns;
  for (std::int64_t k = 0; k < turns; ++k) fan.cross(fan.cur(2));
  if (b_on_boundary) {
    SYSTOLE_ASSERT(!(HM::twin(fan.cur(2)) != cf.csb.start), "intrinsic tracing: fan at a boundary corner is inconsistent");
    cf.Qb = fan.corner(2);
  } else {
    SYSTOLE_ASSERT(!(fan.cur(0) != cf.csb.start), "intrinsic tracing: fan at a corner is inconsistent");
    cf.Qb = run_strip(fan, cf.csb);
  }
  StripBuilder probe(s, cf.csa.start);
  cf.Qa = run_strip(probe, cf.csa);
  return cf;
}

// Segment between the point at ta along a and the point at tb along
// b = rotate_ccw(a) (the sides of face(a) at corner origin(a)); ta must be
// strictly inside (0, 1).
InputCurve corner_segment(const IntrinsicTriangulation& t, Index a, const Expr& ta, const Expr& tb) {
  const Surface& s = t.input();
  CornerFrame cf = corner_frame(t, a);
  Point2 Y = scale(tb, cf.Qb);
  Point2 X = scale(ta, cf.Qa);
  StripBuilder sa(s, cf.csa.start);
  size_t next = 0;
  while (!in_closed_face(sa, X)) {
    SYSTOLE_ASSERT(!(next >= cf.csa.crossed.size()), "intrinsic tracing: point not found on its edge's strip");
    sa.cross(cf.csa.crossed[next++]);
  }
  InputCurve out;
  out.points.push_back(point_in_face(s, sa, X));
  out.points.push_back(walk(s, sa, X, Y, out));
  return out;
}

void append(InputCurve& to, InputCurve&& piece) {
  size_t from = to.points.empty() ? 0 : 1;  // the joint is shared
  for (size_t i = from; i < piece.points.size(); ++i) to.points.push_back(std::move(piece.points[i]));
  to.edges_crossed.insert(to.edges_crossed.end(), piece.edges_crossed.begin(), piece.edges_crossed.end());
}

InputCurve reversed(InputCurve c) {
  std::reverse(c.points.begin(), c.points.end());
  std::reverse(c.edges_crossed.begin(), c.edges_crossed.end());
  return c;
}

// Edge-point parameter along halfedge h (given along 2e).
Expr along(Index h, const Expr& t_on_edge) {
  return (h & 1) ? Expr(1) - t_on_edge : t_on_edge;
}

}  // namespace

std::array<double, 3> InputPoint::position(const Surface& s) const {
  std::array<double, 3> r{0, 0, 0};
  if (!s.embedded()) return r;
  const auto& P = s.positions();
  auto pos = [&](Index v, int k) { return exact::to_double(P[static_cast<size_t>(v)][static_cast<size_t>(k)]); };
  const auto& m = s.mesh();
  if (kind == Kind::kVertex) {
    for (int k = 0; k < 3; ++k) r[static_cast<size_t>(k)] = pos(element, k);
  } else if (kind == Kind::kEdge) {
    double u = t.to_double();
    Index a = m.origin(2 * element), b = m.tip(2 * element);
    for (int k = 0; k < 3; ++k) r[static_cast<size_t>(k)] = (1 - u) * pos(a, k) + u * pos(b, k);
  } else {
    auto fv = m.face_vertices(element);
    for (int j = 0; j < 3; ++j) {
      double w = bary[static_cast<size_t>(j)].to_double();
      for (int k = 0; k < 3; ++k) r[static_cast<size_t>(k)] += w * pos(fv[static_cast<size_t>(j)], k);
    }
  }
  return r;
}

std::vector<EdgeCrossing> edge_crossings(const Surface& s, Index start, const std::vector<Index>& crossed) {
  std::vector<EdgeCrossing> out;
  if (crossed.empty()) return out;
  Point2 Q;
  {
    StripBuilder probe(s, start);
    for (Index g : crossed) probe.cross(g);
    Q = probe.unfolding().points.back();
  }
  // Origin at (0,0): the point on pa→pb is pa + u(pb - pa) with
  // u = cross(Q, pa) / cross(Q, pa - pb), and s·Q with s = cross(pa, pb - pa) / cross(Q, pb - pa).
  StripBuilder b(s, start);
  out.reserve(crossed.size());
  for (Index g : crossed) {
    int k = b.side(g);
    const Point2& pa = b.corner(k);
    const Point2& pb = b.corner((k + 1) % 3);
    Point2 d = sub(pb, pa);
    Expr u = cross(Q, pa) / cross(Q, sub(pa, pb));
    out.push_back({g, cross(pa, d) / cross(Q, d), (g & 1) ? Expr(1) - u : u});
    b.cross(g);
  }
  return out;
}

namespace {
// Appends the crossings of h whose parameter along h lies strictly between
// ta and tb (no bound when null).
void append_crossings(const IntrinsicTriangulation& t, Index h, const Expr* ta, const Expr* tb, InputCurve& out) {
  auto cs = t.crossing_sequence(h);
  for (const auto& c : edge_crossings(t.input(), cs.start, cs.crossed)) {
    if (ta && exact::compare(c.along_intrinsic, *ta) <= 0) continue;
    if (tb && exact::compare(c.along_intrinsic, *tb) >= 0) continue;
    InputPoint p;
    p.kind = InputPoint::Kind::kEdge;
    p.element = HM::edge(c.crossed);
    p.t = c.along_input;
    out.edges_crossed.push_back(p.element);
    out.points.push_back(std::move(p));
  }
}
}  // namespace

InputCurve trace_edge(const IntrinsicTriangulation& t, Index h) {
  InputCurve out;
  out.points.push_back(vertex_point(t.mesh().origin(h)));
  append_crossings(t, h, nullptr, nullptr, out);
  out.points.push_back(vertex_point(t.mesh().tip(h)));
  return out;
}

Expr intrinsic_sqrt_heron16(const IntrinsicTriangulation& t, Index f) {
  Index a = t.mesh().face_halfedge(f);
  CornerFrame cf = corner_frame(t, a);
  // The frame is scaled by the length L of its first input edge: areas by L².
  const Expr& L2 = t.input().squared_length(HM::edge(cf.csa.start));
  return Expr(2) * cross(cf.Qa, cf.Qb) / L2;
}

InputCurve trace_edge_path(const IntrinsicTriangulation& t, const std::vector<Index>& halfedges) {
  InputCurve out;
  const auto& im = t.mesh();
  for (size_t i = 0; i < halfedges.size(); ++i) {
    if (i > 0 && im.origin(halfedges[i]) != im.tip(halfedges[i - 1]))
      throw InvalidInput("edge path: halfedge " + std::to_string(halfedges[i]) + " does not start where halfedge " +
                         std::to_string(halfedges[i - 1]) + " ends");
    append(out, trace_edge(t, halfedges[i]));
  }
  return out;
}

InputPoint locate(const IntrinsicTriangulation& t, const IntrinsicPoint& p) {
  const auto& im = t.mesh();
  if (p.is_vertex) return vertex_point(p.element);
  Index h = HM::halfedge(p.element);
  if (exact::sign(p.t) == 0) return vertex_point(im.origin(h));
  if (exact::compare(p.t, Expr(1)) == 0) return vertex_point(im.tip(h));
  // On an input edge: the same point of it (no geometric decision).
  if (t.shared(p.element)) return edge_point(t.shared_input_halfedge(h), p.t);
  auto cs = t.crossing_sequence(h);
  const Surface& s = t.input();
  Point2 Q;
  {
    StripBuilder probe(s, cs.start);
    Q = run_strip(probe, cs);
  }
  Point2 X = scale(p.t, Q);
  StripBuilder b(s, cs.start);
  size_t next = 0;
  while (!in_closed_face(b, X)) b.cross(cs.crossed.at(next++));
  return point_in_face(s, b, X);
}

namespace {
// Part of intrinsic halfedge h between parameters ta < tb (along h).
InputCurve edge_piece(const IntrinsicTriangulation& t, Index h, const Expr& ta, const Expr& tb) {
  InputCurve out;
  out.points.push_back(locate(t, {false, HM::edge(h), along(h, ta)}));
  append_crossings(t, h, &ta, &tb, out);
  out.points.push_back(locate(t, {false, HM::edge(h), along(h, tb)}));
  return out;
}
}  // namespace

InputCurve trace_polyline(const IntrinsicTriangulation& t, const std::vector<IntrinsicPoint>& given) {
  const auto& im = t.mesh();
  // Edge points at an end of their edge are vertices.
  std::vector<IntrinsicPoint> pts = given;
  for (auto& p : pts) {
    if (p.is_vertex) continue;
    if (exact::sign(p.t) == 0)
      p = {true, im.origin(HM::halfedge(p.element)), Expr(0)};
    else if (exact::compare(p.t, Expr(1)) == 0)
      p = {true, im.tip(HM::halfedge(p.element)), Expr(0)};
  }
  InputCurve out;
  if (pts.size() == 1) out.points.push_back(locate(t, pts[0]));
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const IntrinsicPoint &A = pts[i], &B = pts[i + 1];
    InputCurve piece;
    bool done = false;
    // Both vertices: an intrinsic edge joining them (the shortest if several).
    if (A.is_vertex && B.is_vertex) {
      Index best = mesh::kNone;
      for (Index h : im.outgoing(A.element))
        if (im.tip(h) == B.element &&
            (best == mesh::kNone || exact::compare(t.exact_squared_length(HM::edge(h)), t.exact_squared_length(HM::edge(best))) < 0))
          best = h;
      if (best == mesh::kNone)
        throw InvalidInput("polyline: vertices " + std::to_string(A.element) + " and " + std::to_string(B.element) +
                           " are not joined by an intrinsic edge");
      piece = trace_edge(t, best);
      done = true;
    }
    // Same edge: a piece of it.
    if (!done && !A.is_vertex && !B.is_vertex && A.element == B.element) {
      Index h = HM::halfedge(A.element);
      int c = exact::compare(A.t, B.t);
      piece = c <= 0 ? edge_piece(t, h, A.t, B.t) : reversed(edge_piece(t, h, B.t, A.t));
      done = true;
    }
    // A vertex and a point on an edge at that vertex: a piece of the edge.
    for (int flip = 0; flip < 2 && !done; ++flip) {
      const IntrinsicPoint& V = flip ? B : A;
      const IntrinsicPoint& X = flip ? A : B;
      if (!V.is_vertex || X.is_vertex) continue;
      Index h = HM::halfedge(X.element);
      InputCurve c;
      if (im.origin(h) == V.element)
        c = edge_piece(t, h, Expr(0), X.t);
      else if (im.tip(h) == V.element)
        c = reversed(edge_piece(t, h, X.t, Expr(1)));
      else
        continue;
      piece = flip ? reversed(std::move(c)) : std::move(c);
      done = true;
    }
    // An edge point X and a vertex V opposite its edge in a face.
    for (int flip = 0; flip < 2 && !done; ++flip) {
      const IntrinsicPoint& V = flip ? A : B;
      const IntrinsicPoint& X = flip ? B : A;
      if (!V.is_vertex || X.is_vertex) continue;
      for (Index hx : {HM::halfedge(X.element), HM::halfedge(X.element, 1)}) {
        if (im.is_boundary(hx) || im.origin(im.prev(hx)) != V.element) continue;
        InputCurve c = corner_segment(t, hx, along(hx, X.t), Expr(1));  // X → V
        piece = flip ? reversed(std::move(c)) : std::move(c);
        done = true;
        break;
      }
    }
    // Two edge points on sides of a common face: a segment at their corner.
    if (!done && !A.is_vertex && !B.is_vertex) {
      for (Index ha : {HM::halfedge(A.element), HM::halfedge(A.element, 1)}) {
        if (im.is_boundary(ha)) continue;
        if (HM::edge(im.prev(ha)) == B.element) {  // corner at origin(ha)
          piece = corner_segment(t, ha, along(ha, A.t), along(HM::twin(im.prev(ha)), B.t));
          done = true;
        } else if (HM::edge(im.next(ha)) == B.element) {  // corner at tip(ha)
          Index nb = im.next(ha);
          piece = reversed(corner_segment(t, nb, along(nb, B.t), along(HM::twin(ha), A.t)));
          done = true;
        }
        if (done) break;
      }
    }
    if (!done)
      throw InvalidInput("polyline: consecutive points " + std::to_string(i) + " and " + std::to_string(i + 1) +
                         " share no intrinsic face");
    append(out, std::move(piece));
  }
  // Path points on intrinsic edges that are input edges are crossings too.
  out.edges_crossed.clear();
  for (size_t i = 1; i + 1 < out.points.size(); ++i)
    if (out.points[i].kind == InputPoint::Kind::kEdge) out.edges_crossed.push_back(out.points[i].element);
  return out;
}

}  // namespace systole::intrinsic
