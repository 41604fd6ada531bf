// Intrinsic triangulations: flips, normal coordinates, Delaunay, tracing.
#include <gtest/gtest.h>

#include <chrono>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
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
  auto orient = [&](const geometry::Point2& a) {
    return exact::sign((Q.x - P.x) * (a.y - P.y) - (Q.y - P.y) * (a.x - P.x));
  };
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
  std::cerr << label << ": " << st.flips << " flips, min angle " << st.min_angle_before << " -> "
            << st.min_angle_after << " deg, " << st.seconds << " s, max n = " << t.max_normal_coordinate().to_string()
            << "\n";
  Index bad = -1;
  EXPECT_TRUE(intrinsic::is_delaunay(t, &bad)) << label << ": edge " << bad;
  EXPECT_EQ(t.mesh().check_invariants(), "");
  EXPECT_GE(st.min_angle_after, st.min_angle_before);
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
