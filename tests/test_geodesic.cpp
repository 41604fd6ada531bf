// The geodesic engine against closed forms, symmetry and the triangle
// inequality (exact mode).
#include <gtest/gtest.h>

#include <cmath>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"
#include "test_support.hpp"

using namespace systole;
using exact::Expr;
using exact::Rational;
using geodesic::Mode;
using geometry::SurfacePoint;
using mesh::Index;

namespace {
geometry::Surface surf(const std::string& kind, builtin::Params p = {}) {
  return io::to_surface(builtin::make(kind, p).input);
}
geodesic::Options exact_mode() { return {}; }
geodesic::Options fast_mode() {
  geodesic::Options o;
  o.mode = Mode::kFast;
  return o;
}

// An n×n grid of unit squares with opposite sides glued: a flat torus with n²
// vertices, as an intrinsic surface (squared lengths 1, 1, 2).
geometry::Surface torus_grid(int n) {
  io::IntrinsicData d;
  auto H = [&](int i, int j) { return ((j % n) * n + (i % n)) * 3; };  // 3 edges per vertex: right, up, diagonal
  d.num_edges = 3 * n * n;
  for (int k = 0; k < n * n; ++k) {
    d.squared_lengths.push_back(Expr(1));
    d.squared_lengths.push_back(Expr(1));
    d.squared_lengths.push_back(Expr(2));
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // square (i,j): right edge r = H(i,j), up edge u = H(i,j)+1, diagonal g = H(i,j)+2
      Index r = H(i, j), u = H(i, j) + 1, g = H(i, j) + 2;
      Index up_of_right = H(i + 1, j) + 1, right_of_up = H(i, j + 1);
      d.triangles.push_back({r, up_of_right, -g - 1});   // (i,j)→(i+1,j)→(i+1,j+1)→back
      d.triangles.push_back({g, -right_of_up - 1, -u - 1});  // (i,j)→(i+1,j+1)→(i,j+1)→back
    }
  return io::to_surface(io::input_from_intrinsic(d));
}
}  // namespace

TEST(Geodesic, FlatGridIsEuclideanExactly) {
  for (const char* slope : {"0", "1/2"}) {
    geometry::Surface s = surf("grid", {{"nx", "5"}, {"ny", "4"}, {"slope", slope}});
    auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)});
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      Rational sq = geometry::squared_distance(s.positions()[0], s.positions()[static_cast<size_t>(v)]);
      ASSERT_TRUE(d.exact[static_cast<size_t>(v)].has_value());
      exact::Decision dec = exact::decide_compare(*d.exact[static_cast<size_t>(v)], exact::sqrt(Expr(sq)));
      EXPECT_EQ(dec.sign, 0) << "vertex " << v << " slope " << slope;
      EXPECT_FALSE(dec.probabilistic());
    }
    EXPECT_EQ(d.stats.undecided, 0u);
  }
}

TEST(Geodesic, FacePointSourceOnAGrid) {
  geometry::Surface s = surf("grid", {{"nx", "4"}, {"ny", "4"}});
  SurfacePoint p = SurfacePoint::in_face(5, {Rational(1, 3), Rational(1, 3), Rational(1, 3)});
  geometry::Point3 q = geometry::position(p, s);
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    auto d = geodesic::vertex_distances(s, {p}, o);
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      double want = std::sqrt(exact::to_double(geometry::squared_distance(q, s.positions()[static_cast<size_t>(v)])));
      EXPECT_NEAR(d.value[static_cast<size_t>(v)], want, 1e-12) << v;
    }
  }
}

TEST(Geodesic, PathsBendAroundAReflexBoundaryVertex) {
  // L-shaped planar region [0,2]² minus (1,2]×(1,2], three unit squares.
  // From (0,2) the straight segments to (2,1) and (2,0) would cross the
  // missing square, so the shortest paths bend at the reflex corner (1,1).
  auto m = io::read_off(
      "OFF\n8 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 2 0\n1 2 0\n"
      "4 0 1 4 3\n4 1 2 5 4\n4 3 4 7 6\n",
      "l.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  // vertex 6 = (0,2), vertex 5 = (2,1); around (1,1): √2 + 1
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(6)});
  EXPECT_EQ(exact::compare(*d.exact[5], exact::sqrt(Expr(2)) + Expr(1)), 0);
  // vertex 2 = (2,0): around (1,1) too: √2 + √2
  EXPECT_EQ(exact::compare(*d.exact[2], Expr(2) * exact::sqrt(Expr(2))), 0);
  // vertex 1 = (1,0): straight, visible: √5
  EXPECT_EQ(exact::compare(*d.exact[1], exact::sqrt(Expr(5))), 0);
}

TEST(Geodesic, UnitCubeCornerDistances) {
  // The unit cube as a mesh built from 6 squares (12 triangles).
  auto m = io::read_off(
      "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n",
      "cube.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)});
  // adjacent corners 1, face diagonals √2, the opposite corner √5 (unfold two faces)
  EXPECT_EQ(exact::compare(*d.exact[1], Expr(1)), 0);
  EXPECT_EQ(exact::compare(*d.exact[2], exact::sqrt(Expr(2))), 0);
  EXPECT_EQ(exact::compare(*d.exact[5], exact::sqrt(Expr(2))), 0);
  EXPECT_EQ(exact::compare(*d.exact[6], exact::sqrt(Expr(5))), 0);
  EXPECT_EQ(d.stats.undecided, 0u);
}

TEST(Geodesic, FlatTorusGridNearestImage) {
  const int n = 5;
  geometry::Surface s = torus_grid(n);
  ASSERT_EQ(s.mesh().num_vertices(), n * n);
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)});
  // Vertex ids follow the corner classes, so compare the multiset of distances:
  // for each (i,j), min over images of (i - a n)² + (j - b n)².
  std::vector<double> want;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      int di = std::min(i, n - i), dj = std::min(j, n - j);
      want.push_back(std::sqrt(double(di * di + dj * dj)));
    }
  std::vector<double> got = d.value;
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-14) << k;
  EXPECT_EQ(d.stats.undecided, 0u);
}

TEST(Geodesic, OtherComponentIsUnreachable) {
  auto m = io::read_off(
      "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n3 0 1 2\n3 3 4 5\n", "two.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
    EXPECT_EQ(d.value[1], 1.0);
    for (Index v : {3, 4, 5}) {
      EXPECT_TRUE(std::isinf(d.value[static_cast<size_t>(v)]));
      EXPECT_EQ(d.nearest_source[static_cast<size_t>(v)], -1);
      EXPECT_EQ(d.digits(v, 5), "inf");
    }
  }
}

TEST(Geodesic, SeveralSourcesLabelTheNearest) {
  geometry::Surface s = surf("grid", {{"nx", "6"}, {"ny", "1"}});
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0), SurfacePoint::vertex(6)});
  EXPECT_EQ(d.nearest_source[1], 0);
  EXPECT_EQ(d.nearest_source[5], 1);
  EXPECT_EQ(d.value[3], 3.0);
}

TEST(Geodesic, BadSourcesAreRefused) {
  geometry::Surface s = surf("grid");
  EXPECT_THROW(geodesic::vertex_distances(s, {SurfacePoint::vertex(999)}), InvalidInput);
  EXPECT_THROW(geodesic::vertex_distances(s, {SurfacePoint::in_face(0, {Rational(1, 2), Rational(1, 2), Rational(1, 2)})}),
               InvalidInput);
  EXPECT_THROW(geodesic::vertex_distances(s, {}), InvalidInput);
}

TEST(Geodesic, SymmetryAndTriangleInequalityExactly) {
  SYSTOLE_REQUIRE_SHARED("double-torus-example.off");
  geometry::Surface s = io::load_surface(test::shared_mesh("double-torus-example.off"));
  geodesic::GeodesicSolver solver(s);
  const Index a = 0, b = 101, c = 202;
  auto da = solver.solve({SurfacePoint::vertex(a)});
  auto db = solver.solve({SurfacePoint::vertex(b)});
  auto dc = solver.solve({SurfacePoint::vertex(c)});
  EXPECT_EQ(exact::compare(*da.exact[b], *db.exact[a]), 0);
  EXPECT_EQ(exact::compare(*da.exact[c], *dc.exact[a]), 0);
  EXPECT_EQ(exact::compare(*db.exact[c], *dc.exact[b]), 0);
  // d(a,c) <= d(a,b) + d(b,c) at every vertex pair through every vertex v
  for (Index v = 0; v < s.mesh().num_vertices(); v += 7)
    EXPECT_LE(exact::compare(*da.exact[v], *da.exact[b] + *db.exact[v]), 0) << v;
  // fast mode agrees with exact mode
  geodesic::Options fast;
  fast.mode = Mode::kFast;
  auto fa = solver.solve({SurfacePoint::vertex(a)}, fast);
  for (Index v = 0; v < s.mesh().num_vertices(); ++v)
    EXPECT_NEAR(fa.value[v], da.value[v], 1e-12 * (1 + da.value[v])) << v;
}
