// The windows of an exact solve (src/geodesic/windowed_solve.hpp): at any
// point of an edge, the shortest of the paths through the windows logged on
// that edge is the distance a query point there gets, exactly.
#include "../../src/geodesic/windowed_solve.hpp"

#include "../support/geodesic_cases.hpp"

namespace systole::test {
namespace {
using namespace geodesic_cases;
using geodesic::engine::WindowedSolve;
using mesh::HalfedgeMesh;

// For every edge e: the query distance of its point at parameter 1/3 from
// the start of halfedge(e), against the minimum over the logged windows on
// either halfedge of e whose interval holds that point.
void expect_windows_give_the_distances(const geometry::Surface& s, Index source) {
  const geodesic::GeodesicSolver solver(s);
  const HalfedgeMesh& m = s.mesh();
  geodesic::Options opt;
  opt.exact_values = true;
  for (Index e = 0; e < m.num_edges(); ++e) opt.query_points.push_back(SurfacePoint::on_edge(e, Rational(1, 3)));
  const geodesic::DistanceField field = solver.solve({SurfacePoint::vertex(source)}, opt);
  WindowedSolve ws(solver, {SurfacePoint::vertex(source)});
  ASSERT_FALSE(ws.windows().empty());
  std::vector<std::optional<Expr>> best(static_cast<size_t>(m.num_edges()));
  for (const auto& fw : ws.windows()) {
    const Index e = HalfedgeMesh::edge(fw.halfedge);
    const Expr t = fw.halfedge == HalfedgeMesh::halfedge(e) ? Expr(Rational(1, 3)) : Expr(Rational(2, 3));
    const geodesic::engine::ExactWindow w = ws.exact_window(fw.record);
    if (exact::decide_sign(t - w.p0).sign < 0 || exact::decide_sign(w.p1 - t).sign < 0) continue;
    const geodesic::Path p = ws.path_to(fw.record, t * s.squared_length(e), Expr(0));
    ASSERT_GE(p.points.size(), 2u);
    if (!best[static_cast<size_t>(e)] || exact::decide_sign(p.length - *best[static_cast<size_t>(e)]).sign < 0)
      best[static_cast<size_t>(e)] = p.length;
  }
  int checked = 0;
  for (Index e = 0; e < m.num_edges(); ++e) {
    const auto& q = field.query_paths[static_cast<size_t>(e)];
    // A point whose shortest path runs along its edge from an end (at the
    // source, or where the path passes a vertex in line with the edge) is
    // reached by no window: then the windows' ways are no shorter.
    const Index a = m.origin(HalfedgeMesh::halfedge(e)), b = m.origin(HalfedgeMesh::twin(HalfedgeMesh::halfedge(e)));
    // (the path's last point before the query point itself)
    size_t k = q.points.size();
    if (k > 0 && q.points[k - 1].kind == SurfacePoint::Kind::kEdge && q.points[k - 1].element == e) --k;
    const bool along =
        k == 0 || (q.points[k - 1].kind == SurfacePoint::Kind::kVertex && (q.points[k - 1].element == a || q.points[k - 1].element == b));
    if (along || a == source || b == source) {
      if (best[static_cast<size_t>(e)]) {
        EXPECT_GE(exact::decide_sign(*best[static_cast<size_t>(e)] - q.length).sign, 0) << "edge " << e;
      }
      continue;
    }
    if (!best[static_cast<size_t>(e)]) {
      std::string where;
      for (const auto& p : q.points) where += std::to_string(static_cast<int>(p.kind)) + ":" + std::to_string(p.element) + " ";
      for (const auto& fw : ws.windows())
        if (HalfedgeMesh::edge(fw.halfedge) == e) {
          auto w = ws.exact_window(fw.record);
          where +=
              "[h" + std::to_string(fw.halfedge) + " " + std::to_string(w.p0.to_double()) + "," + std::to_string(w.p1.to_double()) + "]";
        }
      ADD_FAILURE() << "edge " << e << ": no window holds the point; path " << where;
      continue;
    }
    EXPECT_EQ(exact::decide_sign(*best[static_cast<size_t>(e)] - q.length).sign, 0)
        << "edge " << e << ": windows " << best[static_cast<size_t>(e)]->to_double() << ", query " << q.length_value;
    ++checked;
  }
  EXPECT_GE(checked, m.num_edges() / 2);
}

TEST(WindowedSolve, WindowsGiveTheDistancesOnAFlatTorus) {
  expect_windows_give_the_distances(torus_grid(3), 0);
}

TEST(WindowedSolve, WindowsGiveTheDistancesOnAGenusTwoCubeSurface) {
  expect_windows_give_the_distances(surf("multi-torus", {{"genus", "2"}}), 0);
}

TEST(WindowedSolve, WindowsGiveTheDistancesOnAnIcosphere) {
  expect_windows_give_the_distances(surf("icosphere"), 5);
}

// A vertex source starts its windows as a pseudo-source does: at itself.
TEST(WindowedSolve, OriginsAreTheSourceOrPseudoSources) {
  const geometry::Surface s = surf("multi-torus", {{"genus", "2"}});
  const geodesic::GeodesicSolver solver(s);
  WindowedSolve ws(solver, {SurfacePoint::vertex(3)});
  for (const auto& fw : ws.windows()) {
    const std::int32_t o = ws.origin(fw.record);
    ASSERT_GE(o, 0);
    if (o != 3) {
      EXPECT_TRUE(solver.pseudo_source_vertices()[static_cast<size_t>(o)]) << "window " << fw.record;
    }
  }
}

}  // namespace
}  // namespace systole::test
