// Straightest geodesics (geodesic/trace.hpp).
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

TEST(Trace, StraightLinesOnAFlatTorusWrapAround) {
  // Square unit torus: from the centre of face 0 going in direction (1, 0)
  // for length 3 crosses the vertical edges three times and ends where it
  // started (period 1): the end point's barycentrics equal the start's.
  geometry::Surface s = surf("flat-torus", {{"basis", "1,0;0,1"}});
  SurfacePoint p = SurfacePoint::in_face(0, {Rational(1, 2), Rational(1, 4), Rational(1, 4)});
  auto r = geodesic::trace_straightest(s, p, Expr(1), Expr(0), Expr(3));
  EXPECT_EQ(r.end, geodesic::TraceResult::End::kLength);
  ASSERT_EQ(r.end_face, 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(exact::compare(r.end_bary[k], Expr(p.bary[k])), 0) << k;
  EXPECT_EQ(r.edges_crossed.size(), 6u);  // each unit of travel crosses the diagonal and one side
}

TEST(Trace, StopsAtTheBoundaryAndAtVertices) {
  geometry::Surface s = surf("grid", {{"nx", "3"}, {"ny", "1"}});
  // Face 0 = (0,0),(1,0),(1,1); start at its centroid (2/3, 1/3), head along +x.
  SurfacePoint p = SurfacePoint::in_face(0, {Rational(1, 3), Rational(1, 3), Rational(1, 3)});
  auto r = geodesic::trace_straightest(s, p, Expr(1), Expr(0), Expr(10));
  EXPECT_EQ(r.end, geodesic::TraceResult::End::kBoundary);
  EXPECT_EQ(exact::compare(r.length, Expr(3) - Expr(Rational(2, 3))), 0);
  // Heading straight at the corner (1,0)... from (2/3,1/3) direction (1,-1): hits vertex 1 exactly.
  auto v = geodesic::trace_straightest(s, p, Expr(1), Expr(-1), Expr(10));
  EXPECT_EQ(v.end, geodesic::TraceResult::End::kVertex);
  EXPECT_EQ(v.end_vertex, 1);
  EXPECT_EQ(exact::compare(v.length, exact::sqrt(Expr(2)) / Expr(3)), 0);
  EXPECT_THROW(geodesic::trace_straightest(s, SurfacePoint::vertex(0), Expr(1), Expr(0), Expr(1)), InvalidInput);
  EXPECT_THROW(geodesic::trace_straightest(s, p, Expr(0), Expr(0), Expr(1)), InvalidInput);
}

TEST(Trace, StraightOverTheCubesEdges) {
  // On the unit cube, from (1/2, 1/4, 0) on the bottom heading along +x for
  // length 2: 1/2 to the edge x = 1, 1 up the side x = 1, 1/2 back on the
  // top — the straight line of the unfolding ends at (1/2, 1/4, 1), having
  // crossed the bottom's and the top's edge at x = 1 at y = 1/4 exactly.
  geometry::Surface s = unit_cube();
  const auto& m = s.mesh();
  const auto& X = s.positions();
  const Rational px(1, 2), py(1, 4);
  // the bottom triangle holding (px, py, 0), and the point's barycentrics
  Index f = -1;
  std::array<Rational, 3> bary;
  for (Index g = 0; g < m.num_faces() && f < 0; ++g) {
    const auto c = m.face_vertices(g);
    if (sgn(X[c[0]][2]) || sgn(X[c[1]][2]) || sgn(X[c[2]][2])) continue;
    auto cross = [&](Index a, Index b, const Rational& x, const Rational& y) -> Rational {  // not a gmpxx expression of temporaries
      return (X[b][0] - X[a][0]) * (y - X[a][1]) - (X[b][1] - X[a][1]) * (x - X[a][0]);
    };
    const Rational total = cross(c[0], c[1], X[c[2]][0], X[c[2]][1]);
    std::array<Rational, 3> w = {cross(c[1], c[2], px, py) / total, cross(c[2], c[0], px, py) / total, cross(c[0], c[1], px, py) / total};
    if (sgn(w[0]) > 0 && sgn(w[1]) > 0 && sgn(w[2]) > 0) f = g, bary = w;
  }
  ASSERT_GE(f, 0);
  // +x in the frame of the face's first halfedge: (d·e, d·ℓ) with e the edge
  // and ℓ its perpendicular in the face towards the third corner (both of
  // length |e|, so the direction keeps its angle)
  const Index h = m.face_halfedge(f);
  const auto A = X[m.origin(h)], B = X[m.tip(h)], C = X[m.origin(m.prev(h))];
  const Rational ex = B[0] - A[0], ey = B[1] - A[1];
  Rational lx = -ey, ly = ex;  // e turned by +90° in the plane z = 0
  if (sgn(lx * (C[0] - A[0]) + ly * (C[1] - A[1])) < 0) lx = -lx, ly = -ly;
  // (bary is on face_vertices(f), the order a face point's weights take)
  auto r = geodesic::trace_straightest(s, SurfacePoint::in_face(f, bary), Expr(ex), Expr(lx), Expr(2));
  ASSERT_EQ(r.end, geodesic::TraceResult::End::kLength);
  EXPECT_EQ(exact::compare(r.length, Expr(2)), 0);
  // the end point in space, exactly
  const auto ev = m.face_vertices(r.end_face);
  for (int axis = 0; axis < 3; ++axis) {
    Expr coord(0);
    for (int k = 0; k < 3; ++k) coord = coord + r.end_bary[k] * Expr(X[ev[k]][axis]);
    const Rational want = axis == 0 ? px : axis == 1 ? py : Rational(1);
    EXPECT_EQ(exact::compare(coord, Expr(want)), 0) << "axis " << axis;
  }
  // the crossings of the edges x = 1 (bottom: vertices 1–2, top: 5–6) at y = 1/4
  int at_quarter = 0;
  for (const auto& q : r.points) {
    if (q.kind != SurfacePoint::Kind::kEdge) continue;
    const Index hh = mesh::HalfedgeMesh::halfedge(q.element);
    const Index a = m.origin(hh), b = m.tip(hh);
    const bool side_edge = (std::min(a, b) == 1 && std::max(a, b) == 2) || (std::min(a, b) == 5 && std::max(a, b) == 6);
    if (!side_edge) continue;
    Expr y = Expr(X[a][1]) + q.t * Expr(X[b][1] - X[a][1]);
    EXPECT_EQ(exact::compare(y, Expr(py)), 0);
    ++at_quarter;
  }
  EXPECT_EQ(at_quarter, 2);
}
