// Shortest paths traced back exactly: their lengths, crossings and bends.
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

TEST(Geodesic, PathsBendAroundAReflexBoundaryVertex) {
  // L-shaped planar region [0,2]² minus (1,2]×(1,2], three unit squares.
  // From (0,2) the straight segments to (2,1) and (2,0) would cross the
  // missing square, so the shortest paths bend at the reflex corner (1,1).
  geometry::Surface s = surface_from_off(
      "OFF\n8 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 2 0\n1 2 0\n"
      "4 0 1 4 3\n4 1 2 5 4\n4 3 4 7 6\n",
      "l.off");
  // vertex 6 = (0,2), vertex 5 = (2,1); around (1,1): √2 + 1
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(6)});
  EXPECT_EQ(exact::compare(*d.exact[5], exact::sqrt(Expr(2)) + Expr(1)), 0);
  // vertex 2 = (2,0): around (1,1) too: √2 + √2
  EXPECT_EQ(exact::compare(*d.exact[2], Expr(2) * exact::sqrt(Expr(2))), 0);
  // vertex 1 = (1,0): straight, visible: √5
  EXPECT_EQ(exact::compare(*d.exact[1], exact::sqrt(Expr(5))), 0);
}

TEST(Geodesic, PathsAreTracedExactly) {
  // Unit cube: the shortest path between opposite corners crosses one edge at its midpoint.
  geometry::Surface s = unit_cube();
  geodesic::Options o;
  o.targets = {6};
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
  ASSERT_EQ(d.target_paths.size(), 1u);
  const geodesic::Path& p = d.target_paths[0];
  EXPECT_EQ(exact::compare(p.length, exact::sqrt(Expr(5))), 0);
  ASSERT_GE(p.points.size(), 3u);
  EXPECT_EQ(p.points.front().element, 0);
  EXPECT_EQ(p.points.back().element, 6);
  // Every interior point is on an edge; some edge is crossed exactly at 1/2.
  bool half = false;
  for (size_t i = 1; i + 1 < p.points.size(); ++i) {
    ASSERT_EQ(p.points[i].kind, SurfacePoint::Kind::kEdge);
    Expr t = p.points[i].t;
    half = half || exact::compare(t, Expr(Rational(1, 2))) == 0 || exact::compare(t, Expr(Rational(1, 4))) == 0 ||
           exact::compare(t, Expr(Rational(3, 4))) == 0;
  }
  EXPECT_TRUE(half);
  EXPECT_TRUE(p.vertices_passed.empty());
  // 3D polyline length equals the certified length.
  auto pos = [&](const geodesic::PathPoint& q) {
    if (q.kind == SurfacePoint::Kind::kVertex) {
      auto& x = s.positions()[static_cast<size_t>(q.element)];
      return std::array<double, 3>{exact::to_double(x[0]), exact::to_double(x[1]), exact::to_double(x[2])};
    }
    Index h = mesh::HalfedgeMesh::halfedge(q.element);
    auto& a = s.positions()[static_cast<size_t>(s.mesh().origin(h))];
    auto& b = s.positions()[static_cast<size_t>(s.mesh().tip(h))];
    std::array<double, 3> r;
    for (int k = 0; k < 3; ++k) r[k] = exact::to_double(a[k]) + q.t_value * (exact::to_double(b[k]) - exact::to_double(a[k]));
    return r;
  };
  double L = 0;
  for (size_t i = 0; i + 1 < p.points.size(); ++i) {
    auto a = pos(p.points[i]), b = pos(p.points[i + 1]);
    L += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  }
  EXPECT_NEAR(L, std::sqrt(5.0), 1e-14);
}

TEST(Geodesic, PathBendsAtTheReflexVertex) {
  geometry::Surface s = surface_from_off(
      "OFF\n8 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 2 0\n1 2 0\n"
      "4 0 1 4 3\n4 1 2 5 4\n4 3 4 7 6\n",
      "l.off");
  geodesic::Options o;
  o.targets = {2};
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(6)}, o);
  const auto& p = d.target_paths[0];
  ASSERT_EQ(p.vertices_passed.size(), 1u);
  EXPECT_EQ(p.vertices_passed[0], 4);  // the reflex corner (1,1)
  EXPECT_EQ(exact::compare(p.length, Expr(2) * exact::sqrt(Expr(2))), 0);
}

namespace systole::test {
namespace {
using namespace geodesic_cases;

// A path to (or from) a point of an edge ends at that point: its ends are
// never taken for crossings and snapped to a vertex.
TEST(PathEnds, EdgeTargetsAndSourcesAreKeptAsGiven) {
  const geometry::Surface s = surf("icosphere");
  const geodesic::GeodesicSolver solver(s);
  geodesic::Options opt;
  for (Index e = 0; e < 6; ++e) opt.query_points.push_back(SurfacePoint::on_edge(e, Rational(1, 3)));
  for (const SurfacePoint& from : {SurfacePoint::vertex(5), SurfacePoint::on_edge(40, Rational(2, 7))}) {
    const geodesic::DistanceField f = solver.solve({from}, opt);
    for (Index e = 0; e < 6; ++e) {
      const geodesic::Path& p = f.query_paths[static_cast<size_t>(e)];
      ASSERT_GE(p.points.size(), 2u);
      EXPECT_EQ(p.points.back().kind, SurfacePoint::Kind::kEdge) << "query " << e;
      EXPECT_EQ(p.points.back().element, e);
      EXPECT_EQ(exact::sign(p.points.back().t - Expr(Rational(1, 3))), 0);
      EXPECT_EQ(p.points.front().kind, from.kind);
      EXPECT_EQ(p.points.front().element, from.element);
      EXPECT_EQ(p.edges_crossed.size() + 2, p.points.size() - p.vertices_passed.size()) << "query " << e;
    }
  }
}

}  // namespace
}  // namespace systole::test
