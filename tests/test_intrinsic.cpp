// Intrinsic triangulations: flips, normal coordinates, Delaunay, tracing.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geometry/angles.hpp"
#include "systole/geometry/layout.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/io/input.hpp"
#include "test_support.hpp"

namespace systole {
namespace {

using intrinsic::IntrinsicTriangulation;
using mesh::Index;

geometry::Surface surf(const std::string& kind, builtin::Params p = {}) {
  return io::to_surface(builtin::make(kind, p).input);
}

// Input edges crossing intrinsic edge e, counted from the crossing sequence
// (walks through the triangulation) — must equal the normal coordinate.
std::size_t traced_crossings(const IntrinsicTriangulation& t, Index e) {
  return t.crossing_sequence(mesh::HalfedgeMesh::halfedge(e)).crossed.size();
}

TEST(IntrinsicTriangulation, StartsEqualToTheInput) {
  auto s = surf("icosphere", {{"subdivisions", "1"}});
  IntrinsicTriangulation t(s);
  for (Index e = 0; e < t.mesh().num_edges(); ++e) {
    EXPECT_TRUE(t.shared(e));
    EXPECT_EQ(t.normal_coordinate(e).sign(), 0);
    EXPECT_EQ(t.shared_input_halfedge(2 * e), 2 * e);
    EXPECT_EQ(t.shared_input_halfedge(2 * e + 1), 2 * e + 1);
  }
}

TEST(IntrinsicTriangulation, SingleFlipOnAGridCrossesOneEdge) {
  // Unit square split by its diagonal: flipping the diagonal gives the other
  // diagonal, crossing the input diagonal once, of squared length 2.
  auto s = surf("grid", {{"nx", "1"}, {"ny", "1"}});
  IntrinsicTriangulation t(s);
  Index diag = -1;
  for (Index e = 0; e < s.mesh().num_edges(); ++e)
    if (!s.mesh().is_boundary_edge(e)) diag = e;
  ASSERT_GE(diag, 0);
  ASSERT_TRUE(t.flippable(diag));
  t.flip(diag);
  EXPECT_FALSE(t.shared(diag));
  EXPECT_EQ(t.normal_coordinate(diag), exact::Integer(1));
  EXPECT_EQ(traced_crossings(t, diag), 1u);
  EXPECT_EQ(exact::compare(t.exact_squared_length(diag), exact::Expr(2)), 0);
  // Flipping back restores the input edge.
  t.flip(diag);
  EXPECT_TRUE(t.shared(diag));
  EXPECT_EQ(t.normal_coordinate(diag).sign(), 0);
  EXPECT_EQ(t.mesh().edge(t.shared_input_halfedge(2 * diag)), diag);
}

TEST(IntrinsicTriangulation, DegenerateFacesAreRefused) {
  io::IntrinsicData d;
  d.num_edges = 3;
  d.triangles = {{0, 1, 2}, {-1, -3, -2}};
  d.squared_lengths = {exact::Expr(1), exact::Expr(1), exact::Expr(4)};
  EXPECT_THROW({ IntrinsicTriangulation t(io::to_surface(io::input_from_intrinsic(d))); }, UnsupportedSurface);
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// Exact check that the crossing sequence of h is the straight segment it
// claims: in the unfolding of the faces it lists, the segment from the first
// to the last point separates the two ends of every crossed edge strictly.
// This is a geometric trace, independent of the normal-coordinate walk.
void expect_straight_through_strip(IntrinsicTriangulation& t, Index h) {
  auto cs = t.crossing_sequence(h);
  if (cs.crossed.empty()) return;
  const auto& s = t.input();
  auto u = geometry::unfold_strip(s, cs.start, cs.crossed);
  const auto& P = u.points.front();
  const auto& Q = u.points.back();
  auto orient = [&](const geometry::Point2& a) { return exact::sign((Q.x - P.x) * (a.y - P.y) - (Q.y - P.y) * (a.x - P.x)); };
  // Point indices of the crossed edges' ends: replay the strip's bookkeeping.
  const auto& m = s.mesh();
  Index cur[3] = {cs.start, m.next(cs.start), m.prev(cs.start)};
  size_t idx[3] = {0, 1, 2};
  for (size_t c = 0; c < cs.crossed.size(); ++c) {
    int k = 0;
    while (cur[k] != cs.crossed[c]) ++k;
    size_t pa = idx[k], pb = idx[(k + 1) % 3];
    int sa = orient(u.points[pa]), sb = orient(u.points[pb]);
    ASSERT_TRUE(sa * sb < 0) << "intrinsic halfedge " << h << " does not cross input edge " << m.edge(cs.crossed[c]);
    Index tw = mesh::HalfedgeMesh::twin(cs.crossed[c]);
    cur[0] = tw, cur[1] = m.next(tw), cur[2] = m.prev(tw);
    idx[0] = pb, idx[1] = pa, idx[2] = 3 + c;
  }
}

void check_delaunay_on(const geometry::Surface& s, const std::string& label, bool full_checks) {
  IntrinsicTriangulation t(s);
  auto st = intrinsic::flip_to_delaunay(t);
  std::cerr << label << ": " << st.flips << " flips, min angle " << geometry::degrees_text(st.min_angle_before) << " -> "
            << geometry::degrees_text(st.min_angle_after) << " deg, " << st.seconds
            << " s, max n = " << t.max_normal_coordinate().to_string() << "; predicates " << t.counters().interval_decisions
            << " by intervals, " << t.counters().exact_decisions << " exact; " << t.counters().unfolded_lengths << " lengths unfolded, "
            << t.counters().tightened << " tightened\n";
  Index bad = -1;
  EXPECT_TRUE(intrinsic::is_delaunay(t, &bad)) << label << ": edge " << bad;
  EXPECT_EQ(t.mesh().check_invariants(), "");
  // Each Delaunay flip makes the quad's smallest angle no smaller.
  EXPECT_GE(st.min_angle_after.hi, st.min_angle_before.lo);
  EXPECT_LE(st.min_angle_after.lo, st.min_angle_after.hi);
  std::size_t checked = 0;
  for (Index e = 0; e < t.mesh().num_edges(); ++e) {
    if (t.shared(e)) continue;
    ASSERT_EQ(exact::Integer(static_cast<std::int64_t>(traced_crossings(t, e))), t.normal_coordinate(e)) << label << " edge " << e;
    if (full_checks || checked < 200) {
      expect_straight_through_strip(t, 2 * e);
      expect_straight_through_strip(t, 2 * e + 1);
    }
    ++checked;
  }
  EXPECT_GT(checked, 0u) << label << ": no edge was flipped, nothing was checked";
}

TEST(IntrinsicDelaunay, SharedMeshes) {
  for (const char* name : {"fandisk.off", "elephant.off", "cheese.off", "holes.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    check_delaunay_on(io::load_surface(test::shared_mesh(name)), name, false);
  }
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// T(n): the square unit torus with basis (F(n+1),F(n)), (F(n),F(n-1)). Its
// Delaunay triangulation is the square torus's (edges of squared length 1,
// 1, 2); flips are O(n) and the normal coordinates grow like F(n).
TEST(IntrinsicDelaunay, FibonacciTorusReachesTheSquareTorus) {
  for (int n : {5, 20, 100}) {
    auto s = io::to_surface(io::input_from_intrinsic(builtin::fibonacci_torus(n)));
    IntrinsicTriangulation t(s);
    auto t0 = std::chrono::steady_clock::now();
    auto st = intrinsic::flip_to_delaunay(t);
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "T(" << n << "): " << st.flips << " flips in " << secs << " s, largest normal coordinate "
              << t.max_normal_coordinate().to_string() << " (" << t.max_normal_coordinate().bit_length() << " bits)\n";
    EXPECT_TRUE(intrinsic::is_delaunay(t));
    EXPECT_LE(st.flips, static_cast<std::uint64_t>(2 * n + 4));
    EXPECT_GE(st.flips, static_cast<std::uint64_t>(n / 2));
    std::vector<std::string> lens;
    for (Index e = 0; e < 3; ++e) {
      const auto& x = t.exact_squared_length(e);
      ASSERT_TRUE(x.is_rational());
      lens.push_back(exact::exact_text(x.rational()));
    }
    std::sort(lens.begin(), lens.end());
    EXPECT_EQ(lens, (std::vector<std::string>{"1", "1", "2"}));
    // Closed form: on R²/Z² the closed geodesics of primitive classes w and
    // a meet |det(w, a)| times, once at the vertex, so edge w crosses the
    // input edges u, v, u+v  Σ (|det(w, a)| - 1) times.
    mpz_class F[4];  // F(n-1), F(n), F(n+1), F(n+2)
    {
      mpz_class a = 0, b = 1;                                   // F(0), F(1)
      for (int k = 1; k < n - 1; ++k) std::swap(a, b), b += a;  // b = F(n-1)
      if (n == 1) b = 0;
      F[0] = b;
      F[1] = n == 1 ? mpz_class(1) : a + b;
      if (n == 1) F[0] = 0;
      F[2] = F[0] + F[1];
      F[3] = F[1] + F[2];
    }
    const mpz_class in[3][2] = {{F[2], F[1]}, {F[1], F[0]}, {F[3], F[2]}};
    auto crossings = [&](long wx, long wy) {
      mpz_class sum = 0;
      for (auto& a : in) sum += abs(wx * a[1] - wy * a[0]) - 1;
      return sum.get_str();
    };
    std::vector<std::string> unit, diag;
    for (Index e = 0; e < 3; ++e) (t.exact_squared_length(e).rational() == 1 ? unit : diag).push_back(t.normal_coordinate(e).to_string());
    std::sort(unit.begin(), unit.end());
    std::vector<std::string> want_unit = {crossings(1, 0), crossings(0, 1)};
    std::sort(want_unit.begin(), want_unit.end());
    EXPECT_EQ(unit, want_unit) << "n = " << n;
    ASSERT_EQ(diag.size(), 1u);
    EXPECT_TRUE(diag[0] == crossings(1, 1) || diag[0] == crossings(1, -1)) << "n = " << n << ": " << diag[0];
    // Normal coordinates of size ~F(n): at n = 100 far beyond 64 bits.
    if (n == 100) {
      EXPECT_GT(t.max_normal_coordinate().bit_length(), 64u);
    }
    // Total area is unchanged, exactly (rational here).
    exact::Expr area_in = s.total_area(), area_out = t.surface().total_area();
    EXPECT_EQ(exact::compare(area_in, area_out), 0);
  }
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// Flips to Delaunay recording the order; returns the flipped edges.
std::vector<Index> delaunay_with_log(IntrinsicTriangulation& t) {
  std::vector<Index> log;
  bool again = true;
  while (again) {
    again = false;
    for (Index e = 0; e < t.mesh().num_edges(); ++e)
      if (t.delaunay_sign(e) < 0) {
        t.flip(e);
        log.push_back(e);
        again = true;
      }
  }
  return log;
}

TEST(IntrinsicDelaunay, FlipsThenFlipsBackRestoreTheInput) {
  for (const char* name : {"fandisk.off", "holes.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    auto s = io::load_surface(test::shared_mesh(name));
    IntrinsicTriangulation t(s);
    auto log = delaunay_with_log(t);
    ASSERT_FALSE(log.empty());
    for (auto it = log.rbegin(); it != log.rend(); ++it) {
      ASSERT_TRUE(t.flippable(*it));
      t.flip(*it);
    }
    // Flipping an edge twice reverses its halfedges (HalfedgeMesh::flip), so
    // the input comes back up to the direction of the flipped edges.
    const auto& m = t.mesh();
    EXPECT_EQ(m.check_invariants(), "");
    for (Index e = 0; e < m.num_edges(); ++e) {
      ASSERT_TRUE(t.shared(e)) << name << " edge " << e;
      ASSERT_EQ(t.normal_coordinate(e).sign(), 0);
      for (Index h : {2 * e, 2 * e + 1}) {
        Index a = t.shared_input_halfedge(h);
        ASSERT_EQ(mesh::HalfedgeMesh::edge(a), e) << name;
        ASSERT_EQ(s.mesh().origin(a), m.origin(h)) << name;
        ASSERT_EQ(s.mesh().tip(a), m.tip(h)) << name;
      }
      ASSERT_EQ(exact::compare(t.exact_squared_length(e), s.squared_length(e)), 0);
    }
  }
}

// Lengths from the traced crossing sequence (exact, by unfolding) against
// chained law-of-cosines updates of the same flips, evaluated as certified
// high-precision enclosures of the nested expressions: they must agree.
TEST(IntrinsicDelaunay, UnfoldedLengthsMatchChainedLawOfCosines) {
  SYSTOLE_REQUIRE_SHARED("cheese.off");
  auto s = io::load_surface(test::shared_mesh("cheese.off"));
  IntrinsicTriangulation t(s);
  mesh::HalfedgeMesh m = s.mesh();
  std::vector<exact::Expr> chained(static_cast<size_t>(m.num_edges()));
  for (Index e = 0; e < m.num_edges(); ++e) chained[static_cast<size_t>(e)] = s.squared_length(e);
  auto heron = [](const exact::Expr& a, const exact::Expr& b, const exact::Expr& c) {
    return exact::Expr(2) * (a * b + b * c + c * a) - (a * a + b * b + c * c);
  };
  std::size_t flipped = 0;
  for (int pass = 0; pass < 3; ++pass)
    for (Index e = 0; e < m.num_edges(); ++e) {
      if (t.delaunay_sign(e) >= 0) continue;
      Index h = 2 * e, tw = 2 * e + 1;
      auto L = [&](Index g) { return chained[static_cast<size_t>(m.edge(g))]; };
      exact::Expr a = L(h), b = L(m.next(h)), c = L(m.prev(h)), d = L(m.next(tw)), f = L(m.prev(tw));
      exact::Expr dx = c - b - d + f, dy = exact::sqrt(heron(a, b, c)) + exact::sqrt(heron(a, d, f));
      chained[static_cast<size_t>(e)] = (dx * dx + dy * dy) / (exact::Expr(4) * a);
      t.flip(e);
      m.flip(e);
      ++flipped;
    }
  ASSERT_GT(flipped, 100u);
  std::size_t compared = 0;
  for (Index e = 0; e < m.num_edges(); ++e) {
    if (t.shared(e)) continue;
    auto u = exact::enclose(t.exact_squared_length(e), 200);
    auto c = exact::enclose(chained[static_cast<size_t>(e)], 200);
    ASSERT_TRUE(u.lo <= c.hi && c.lo <= u.hi) << "edge " << e;
    ASSERT_LE(u.hi - u.lo, 1e-12 * u.hi);
    ++compared;
  }
  EXPECT_GT(compared, 100u);
}

}  // namespace
}  // namespace systole

#include "systole/geodesic/delaunay_geodesics.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/intrinsic/tracing.hpp"

namespace systole {
namespace {

double polyline_length(const geometry::Surface& s, const intrinsic::InputCurve& c) {
  double L = 0;
  for (size_t i = 0; i + 1 < c.points.size(); ++i) {
    auto a = c.points[i].position(s), b = c.points[i + 1].position(s);
    L += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  }
  return L;
}

TEST(IntrinsicTracing, FlippedDiagonalCrossesTheOtherAtItsMidpoint) {
  auto s = surf("grid", {{"nx", "1"}, {"ny", "1"}});
  IntrinsicTriangulation t(s);
  Index diag = -1;
  for (Index e = 0; e < s.mesh().num_edges(); ++e)
    if (!s.mesh().is_boundary_edge(e)) diag = e;
  t.flip(diag);
  auto c = intrinsic::trace_edge(t, 2 * diag);
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0].kind, intrinsic::InputPoint::Kind::kVertex);
  ASSERT_EQ(c.points[1].kind, intrinsic::InputPoint::Kind::kEdge);
  EXPECT_EQ(c.points[1].element, diag);
  EXPECT_EQ(exact::compare(c.points[1].t, exact::Expr(exact::Rational(1, 2))), 0);
  EXPECT_EQ(c.edges_crossed, std::vector<Index>{diag});
  // The located midpoint of the intrinsic edge is the same input point.
  auto mid = intrinsic::locate(t, {false, diag, exact::Expr(exact::Rational(1, 2))});
  ASSERT_EQ(mid.kind, intrinsic::InputPoint::Kind::kEdge);
  EXPECT_EQ(exact::compare(mid.t, exact::Expr(exact::Rational(1, 2))), 0);
}

TEST(IntrinsicTracing, TracedEdgesHaveTheirLengthOnTheInput) {
  SYSTOLE_REQUIRE_SHARED("cheese.off");
  auto s = io::load_surface(test::shared_mesh("cheese.off"));
  IntrinsicTriangulation t(s);
  intrinsic::flip_to_delaunay(t);
  std::size_t traced = 0;
  for (Index e = 0; e < t.mesh().num_edges(); ++e) {
    if (t.shared(e)) continue;
    auto c = intrinsic::trace_edge(t, 2 * e);
    ASSERT_EQ(exact::Integer(static_cast<std::int64_t>(c.edges_crossed.size())), t.normal_coordinate(e));
    for (size_t i = 1; i + 1 < c.points.size(); ++i) {
      ASSERT_EQ(c.points[i].kind, intrinsic::InputPoint::Kind::kEdge);
      ASSERT_GT(exact::sign(c.points[i].t), 0);
      ASSERT_LT(exact::compare(c.points[i].t, exact::Expr(1)), 0);
    }
    double L = std::sqrt(t.exact_squared_length(e).to_double());
    ASSERT_NEAR(polyline_length(s, c), L, 1e-9 * L) << "edge " << e;
    ++traced;
  }
  EXPECT_GT(traced, 1000u);
}

// A geodesic path computed on the intrinsic Delaunay triangulation, traced
// back onto the input, has the length of the path the engine finds on the
// input itself.
TEST(IntrinsicTracing, GeodesicPathsOnTheDelaunayTriangulationTraceBack) {
  for (const char* name : {"fandisk.off", "cheese.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    auto s = io::load_surface(test::shared_mesh(name));
    IntrinsicTriangulation t(s);
    intrinsic::flip_to_delaunay(t);
    auto is = t.surface();
    geodesic::Options opt;
    opt.mode = geodesic::Mode::kFast;
    for (Index target : {s.mesh().num_vertices() / 3, s.mesh().num_vertices() - 1}) opt.targets.push_back(target);
    auto on_idt = geodesic::vertex_distances(is, {geometry::SurfacePoint::vertex(0)}, opt);
    auto on_input = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, opt);
    for (size_t k = 0; k < opt.targets.size(); ++k) {
      const auto& p = on_idt.target_paths[k];
      ASSERT_TRUE(p.reachable());
      std::vector<intrinsic::IntrinsicPoint> pts;
      for (const auto& q : p.points) {
        if (q.kind == geometry::SurfacePoint::Kind::kVertex)
          pts.push_back({true, q.where.element, exact::Expr(0)});
        else
          pts.push_back({false, q.element, exact::Expr(q.t_value == 0 ? exact::Rational(0) : exact::rational_from_double(q.t_value))});
      }
      auto c = intrinsic::trace_polyline(t, pts);
      if (std::getenv("SYSTOLE_DEBUG_TRACE")) {
        for (auto& q : pts) std::cerr << (q.is_vertex ? "v" : "e") << q.element << ":" << q.t.to_double() << " ";
        std::cerr << "\n";
        for (auto& q : c.points) std::cerr << int(q.kind) << "/" << q.element << " ";
        std::cerr << "\n";
      }
      double want = on_input.target_paths[k].length_value;
      EXPECT_NEAR(polyline_length(s, c), want, 1e-8 * want) << name << " target " << opt.targets[k];
      EXPECT_NEAR(p.length_value, want, 1e-9 * want);
      // The same straight runs: the same input edges, unless the shortest
      // path is not unique (not the case for these targets).
      EXPECT_EQ(c.edges_crossed, on_input.target_paths[k].edges_crossed) << name << " target " << opt.targets[k];
    }
  }
}

}  // namespace
}  // namespace systole

#include "systole/intrinsic/common_subdivision.hpp"

namespace systole {
namespace {

TEST(IntrinsicCommonSubdivision, IsAConformingMeshOfTheSameSurface) {
  for (const char* name : {"fandisk.off", "cheese.off", "holes.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    auto s = io::load_surface(test::shared_mesh(name));
    IntrinsicTriangulation t(s);
    intrinsic::flip_to_delaunay(t);
    auto cs = intrinsic::common_subdivision(t);
    exact::Integer crossings(0);
    for (Index e = 0; e < t.mesh().num_edges(); ++e) crossings += t.normal_coordinate(e);
    EXPECT_EQ(exact::Integer(static_cast<std::int64_t>(cs.vertices.size())), exact::Integer(s.mesh().num_vertices()) + crossings);
    // An oriented manifold triangle mesh with the input's Euler characteristic.
    auto sub = mesh::HalfedgeMesh::from_triangles(static_cast<Index>(cs.vertices.size()), cs.triangles);
    EXPECT_EQ(sub.num_vertices() - sub.num_edges() + sub.num_faces(), s.mesh().num_vertices() - s.mesh().num_edges() + s.mesh().num_faces())
        << name;
    EXPECT_EQ(sub.num_boundary_loops(), s.mesh().num_boundary_loops());
    // Same area, every triangle proper.
    double area = 0, want = s.total_area().to_double();
    for (const auto& tri : cs.triangles) {
      auto a = cs.vertices[static_cast<size_t>(tri[0])].on_input.position(s);
      auto b = cs.vertices[static_cast<size_t>(tri[1])].on_input.position(s);
      auto c = cs.vertices[static_cast<size_t>(tri[2])].on_input.position(s);
      // The double-precision positions agree with the exact parameters.
      for (Index x : tri) {
        auto p = cs.position(s, static_cast<size_t>(x)), q = cs.vertices[static_cast<size_t>(x)].on_input.position(s);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(p[k], q[k], 1e-9);
      }
      double u[3], v[3];
      for (int k = 0; k < 3; ++k) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
      double n0 = u[1] * v[2] - u[2] * v[1], n1 = u[2] * v[0] - u[0] * v[2], n2 = u[0] * v[1] - u[1] * v[0];
      double A = 0.5 * std::sqrt(n0 * n0 + n1 * n1 + n2 * n2);
      ASSERT_GT(A, 0) << name;
      area += A;
    }
    EXPECT_NEAR(area, want, 1e-9 * want) << name;
    // Crossing vertices lie strictly inside their input and intrinsic edges,
    // and the double-precision layout (independent code) agrees with the
    // exact parameters.
    for (size_t i = static_cast<size_t>(s.mesh().num_vertices()); i < cs.vertices.size(); ++i) {
      ASSERT_NEAR(cs.vertices[i].input_t, cs.vertices[i].on_input.t.to_double(), 1e-9);
      ASSERT_NEAR(cs.vertices[i].intrinsic_t, cs.vertices[i].on_intrinsic.t.to_double(), 1e-9);
      ASSERT_GT(exact::sign(cs.vertices[i].on_input.t), 0);
      ASSERT_GT(exact::sign(cs.vertices[i].on_intrinsic.t), 0);
      ASSERT_LT(exact::compare(cs.vertices[i].on_intrinsic.t, exact::Expr(1)), 0);
    }
  }
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// A planar n×n grid whose triangles are split 1-to-3 at their centroids
// (skinny triangles, rational metric).
geometry::Surface split_grid(int n) {
  io::MeshData md;
  md.path = "split-grid";
  auto id = [n](int i, int j) { return static_cast<Index>(i * (n + 1) + j); };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) md.positions.push_back({exact::Rational(i), exact::Rational(j), exact::Rational(0)});
  auto tri = [&](Index a, Index b, Index c) {
    geometry::Point3 m;
    for (int k = 0; k < 3; ++k) m[k] = (md.positions[a][k] + md.positions[b][k] + md.positions[c][k]) / 3;
    md.positions.push_back(m);
    Index x = static_cast<Index>(md.positions.size() - 1);
    for (auto f : {std::vector<Index>{a, b, x}, {b, c, x}, {c, a, x}}) {
      md.polygons.push_back(f);
      md.polygon_lines.push_back(0);
    }
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      tri(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      tri(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return io::to_surface(io::input_from_mesh(md));
}

void expect_same_metric(const geometry::Surface& s, IntrinsicTriangulation& t, geodesic::Mode mode, const char* label,
                        Index exact_vertices = 1 << 30) {
  auto is = t.surface();
  for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
    ASSERT_EQ(geometry::classify_vertex(s, v), geometry::classify_vertex(is, v)) << label << " vertex " << v;
    auto a = geometry::cone_angle(s, v), b = geometry::cone_angle(is, v);
    ASSERT_TRUE(a.lo <= b.hi && b.lo <= a.hi) << label << " vertex " << v;
  }
  auto A = exact::enclose(s.total_area(), 200), B = exact::enclose(is.total_area(), 200);
  EXPECT_TRUE(A.lo <= B.hi && B.lo <= A.hi) << label;
  EXPECT_LE(A.hi - A.lo, 1e-14 * A.hi) << label;
  // Face by face the areas are values of one field: their sums are equal exactly.
  auto total = exact::decide_compare(s.total_area(), is.total_area());
  EXPECT_EQ(total.sign, 0) << label;
  std::cerr << label << ": total areas equal, decided by " << exact::method_name(total.method) << "\n";
  geodesic::Options o;
  o.mode = mode;
  auto din = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, o);
  auto didt = geodesic::vertex_distances(is, {geometry::SurfacePoint::vertex(0)}, o);
  for (Index v = 1; v < s.mesh().num_vertices(); ++v) {
    if (mode == geodesic::Mode::kExact && v > exact_vertices) break;
    if (mode == geodesic::Mode::kExact) {
      auto d = exact::decide_compare(*din.exact[static_cast<size_t>(v)], *didt.exact[static_cast<size_t>(v)]);
      // Equal values of fields with many independent radicals are declared
      // equal by the modular test (probabilistic, DESIGN.md Numbers §4).
      ASSERT_EQ(d.sign, 0) << label << " vertex " << v;
    } else {
      double x = din.value[static_cast<size_t>(v)];
      ASSERT_NEAR(didt.value[static_cast<size_t>(v)], x, 1e-12 * x) << label << " vertex " << v;
    }
  }
}

// The metric is unchanged: flatness of every vertex (decided exactly), cone
// angles (certified enclosures), total area, and the geodesic distance from
// a vertex to every other vertex, compared exactly (the iDT's faces carry
// their √h in the input's field, so nothing nests).
TEST(IntrinsicDelaunay, FlippingPreservesTheMetric) {
  {
    auto s = split_grid(4);
    IntrinsicTriangulation t(s);
    ASSERT_GT(intrinsic::flip_to_delaunay(t).flips, 0u);
    EXPECT_EQ(exact::compare(s.total_area(), t.surface().total_area()), 0);
    expect_same_metric(s, t, geodesic::Mode::kExact, "split grid");
  }
  {
    auto s = surf("torus", {{"around", "10"}, {"tube", "4"}, {"R", "3"}, {"r", "1"}});
    IntrinsicTriangulation t(s);
    ASSERT_GT(intrinsic::flip_to_delaunay(t).flips, 0u);
    // Ties among many radicals are costly: the exact comparison is made for
    // a band of vertices (both engines still run exactly on all of them).
    expect_same_metric(s, t, geodesic::Mode::kExact, "torus", 10);
    expect_same_metric(s, t, geodesic::Mode::kFast, "torus (fast)");
  }
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// Crossings per input edge, kept through the flips without enumerating
// them: on T(n) edge w crosses input edge a exactly |det(w, a)| - 1 times.
TEST(IntrinsicDelaunay, CrossingsPerInputEdgeOnFibonacciTori) {
  for (int n : {6, 7, 40, 100}) {
    auto d = builtin::fibonacci_torus(n);
    auto s = io::to_surface(io::input_from_intrinsic(d));
    IntrinsicTriangulation t(s, true);
    intrinsic::flip_to_delaunay(t);
    mpz_class f[4];  // F(n-1), F(n), F(n+1), F(n+2)
    {
      mpz_class a = 0, b = 1;
      for (int k = 1; k < n; ++k) std::swap(a, b), b += a;  // a = F(n-1), b = F(n)
      f[0] = a, f[1] = b, f[2] = a + b, f[3] = b + f[2];
    }
    // Edge vectors of the input: 0 = A, 1 = B, 2 = A + B with det(A, B) > 0.
    mpz_class u[2] = {f[2], f[1]}, v[2] = {f[1], f[0]};
    mpz_class det = u[0] * v[1] - u[1] * v[0];
    const mpz_class* A = det > 0 ? u : v;
    const mpz_class* B = det > 0 ? v : u;
    const mpz_class in[3][2] = {{A[0], A[1]}, {B[0], B[1]}, {A[0] + B[0], A[1] + B[1]}};
    auto expected = [&](long wx, long wy) {
      std::vector<std::string> r;
      for (auto& a : in) r.push_back(mpz_class(abs(wx * a[1] - wy * a[0]) - 1).get_str());
      return r;
    };
    std::vector<std::vector<std::string>> got_unit, got_diag;
    for (Index e = 0; e < 3; ++e) {
      std::vector<std::string> c(3, "0");
      for (auto& [a, k] : t.crossings_per_input_edge(e)) c[static_cast<size_t>(a)] = k.to_string();
      (t.exact_squared_length(e).rational() == 1 ? got_unit : got_diag).push_back(c);
    }
    std::sort(got_unit.begin(), got_unit.end());
    std::vector<std::vector<std::string>> want_unit = {expected(1, 0), expected(0, 1)};
    std::sort(want_unit.begin(), want_unit.end());
    EXPECT_EQ(got_unit, want_unit) << "n = " << n;
    ASSERT_EQ(got_diag.size(), 1u);
    EXPECT_TRUE(got_diag[0] == expected(1, 1) || got_diag[0] == expected(1, -1)) << "n = " << n;
  }
}

TEST(IntrinsicDelaunay, CrossingsPerInputEdgeMatchTheEnumeration) {
  SYSTOLE_REQUIRE_SHARED("cheese.off");
  auto s = io::load_surface(test::shared_mesh("cheese.off"));
  IntrinsicTriangulation t(s, true);
  intrinsic::flip_to_delaunay(t);
  for (Index e = 0; e < t.mesh().num_edges(); ++e) {
    std::map<Index, std::int64_t> count;
    for (Index g : t.crossing_sequence(2 * e).crossed) ++count[mesh::HalfedgeMesh::edge(g)];
    IntrinsicTriangulation::PerInput want;
    for (auto& [a, k] : count) want.push_back({a, exact::Integer(k)});
    ASSERT_EQ(t.crossings_per_input_edge(e), want) << "edge " << e;
  }
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// Exact mode: the path found on the iDT, traced back, is the input's path:
// same input edges crossed, equal exact lengths, and crossing parameters in
// overlapping certified enclosures (proving each of those ties exactly
// would cost a field computation per point).
TEST(IntrinsicTracing, ExactPathsOnTheDelaunayTriangulation) {
  SYSTOLE_REQUIRE_SHARED("elephant.off");
  auto s = io::load_surface(test::shared_mesh("elephant.off"));
  geodesic::DelaunayGeodesics dg(s);
  ASSERT_GT(dg.delaunay_stats().flips, 0u);
  geodesic::Options opt;
  opt.targets = {s.mesh().num_vertices() / 2, s.mesh().num_vertices() - 7};
  auto a = dg.solve({geometry::SurfacePoint::vertex(3)}, opt);
  auto b = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(3)}, opt);
  for (size_t k = 0; k < opt.targets.size(); ++k) {
    const auto &pa = a.target_paths[k], &pb = b.target_paths[k];
    ASSERT_TRUE(pa.reachable() && pb.reachable());
    EXPECT_EQ(exact::compare(pa.length, pb.length), 0);
    ASSERT_EQ(pa.edges_crossed, pb.edges_crossed);
    ASSERT_EQ(pa.points.size(), pb.points.size());
    for (size_t i = 0; i < pa.points.size(); ++i)
      if (pa.points[i].kind == geometry::SurfacePoint::Kind::kEdge) {
        auto x = exact::enclose(pa.points[i].t), y = exact::enclose(pb.points[i].t);
        EXPECT_TRUE(x.lo <= y.hi && y.lo <= x.hi) << "point " << i;
      }
  }
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// Found by fuzz_intrinsic_delaunay: input edges on the boundary coincide with
// boundary halfedges, which the walk across the triangulation must accept.
TEST(IntrinsicCommonSubdivision, BoundaryEdgesOfASingleTriangle) {
  auto s = io::to_surface(
      io::input_from_intrinsic(io::parse_intrinsic(R"J({"triangles": [[0, 1, "~2"]], "lengths": ["2"," 1","sqrt(3)"]})J", "t.json")));
  IntrinsicTriangulation t(s, true);
  intrinsic::flip_to_delaunay(t);
  for (Index h = 0; h < s.mesh().num_halfedges(); ++h)
    EXPECT_NE(t.walk_input_edge(h, [](Index, std::int64_t) { FAIL() << "a crossing in an unflipped triangle"; }), mesh::kNone);
  auto cs = intrinsic::common_subdivision(t, true);
  EXPECT_EQ(cs.triangles.size(), 1u);
  EXPECT_EQ(cs.vertices.size(), 3u);
}

}  // namespace
}  // namespace systole

namespace systole {
namespace {

// Long crossing sequences (thousands of crossings) come from one walk of
// every input edge; their order is checked geometrically, exactly.
TEST(IntrinsicTracing, LongCrossingSequencesAreStraight) {
  for (int n : {13, 16}) {
    auto s = io::to_surface(io::input_from_intrinsic(builtin::fibonacci_torus(n)));
    IntrinsicTriangulation t(s);
    intrinsic::flip_to_delaunay(t);
    std::size_t longest = 0;
    for (Index e = 0; e < 3; ++e) {
      longest = std::max(longest, traced_crossings(t, e));
      expect_straight_through_strip(t, 2 * e);
      expect_straight_through_strip(t, 2 * e + 1);
    }
    EXPECT_GT(longest, 256u) << "n = " << n << ": the long-edge path was not exercised";
  }
}

}  // namespace
}  // namespace systole
