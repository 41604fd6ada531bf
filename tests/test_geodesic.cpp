// The geodesic engine against closed forms, symmetry and the triangle
// inequality (exact mode).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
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
      d.triangles.push_back({r, up_of_right, -g - 1});       // (i,j)→(i+1,j)→(i+1,j+1)→back
      d.triangles.push_back({g, -right_of_up - 1, -u - 1});  // (i,j)→(i+1,j+1)→(i,j+1)→back
    }
  return io::to_surface(io::input_from_intrinsic(d));
}

// The unit cube as a mesh of 6 squares (12 triangles after the split).
geometry::Surface unit_cube() {
  auto m = io::read_off(
      "OFF\n8 6 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n",
      "cube.off");
  return io::to_surface(io::input_from_mesh(m));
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
  geometry::Surface s = unit_cube();
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)});
  // adjacent corners 1, face diagonals √2, the opposite corner √5 (unfold two faces)
  EXPECT_EQ(exact::compare(*d.exact[1], Expr(1)), 0);
  EXPECT_EQ(exact::compare(*d.exact[2], exact::sqrt(Expr(2))), 0);
  EXPECT_EQ(exact::compare(*d.exact[5], exact::sqrt(Expr(2))), 0);
  EXPECT_EQ(exact::compare(*d.exact[6], exact::sqrt(Expr(5))), 0);
  EXPECT_EQ(d.stats.undecided, 0u);
}

namespace {
// Query point i's exact distance (exact mode) must equal want, with the
// decision certified (not probabilistic).
void expect_exact_length(const geodesic::DistanceField& d, size_t i, const Expr& want, const std::string& what) {
  ASSERT_LT(i, d.query_paths.size()) << what;
  ASSERT_TRUE(d.query_paths[i].reachable()) << what;
  exact::Decision dec = exact::decide_compare(d.query_paths[i].length, want);
  EXPECT_EQ(dec.sign, 0) << what;
  EXPECT_FALSE(dec.probabilistic()) << what;
}
void expect_exact_vertex(const geodesic::DistanceField& d, Index v, const Expr& want, const std::string& what) {
  ASSERT_TRUE(d.exact[static_cast<size_t>(v)].has_value()) << what;
  exact::Decision dec = exact::decide_compare(*d.exact[static_cast<size_t>(v)], want);
  EXPECT_EQ(dec.sign, 0) << what << ": vertex " << v;
  EXPECT_FALSE(dec.probabilistic()) << what;
}
// The edge of m joining vertices a and b (-1 if none).
Index edge_between(const mesh::HalfedgeMesh& m, Index a, Index b) {
  for (Index e = 0; e < m.num_edges(); ++e) {
    Index x = m.origin(2 * e), y = m.tip(2 * e);
    if ((x == a && y == b) || (x == b && y == a)) return e;
  }
  return -1;
}
}  // namespace

TEST(Geodesic, UnitCubeFacePointDistances) {
  // Face centres of the unit cube, as the midpoints of the diagonals its
  // squares were split along. Closed forms by unfolding: the bottom centre is
  // √2/2 from the bottom corners, √10/2 from the top ones (one side face
  // unfolded: (3/2, 1/2)), 1 from a side centre and 2 from the top centre.
  geometry::Surface s = unit_cube();
  auto centre = [&](std::array<Index, 4> q) {
    Index e = edge_between(s.mesh(), q[0], q[2]);
    if (e < 0) e = edge_between(s.mesh(), q[1], q[3]);
    EXPECT_GE(e, 0) << "no diagonal in square " << q[0] << q[1] << q[2] << q[3];
    return SurfacePoint::on_edge(e, Rational(1, 2));
  };
  const SurfacePoint bottom = centre({0, 3, 2, 1}), top = centre({4, 5, 6, 7}), front = centre({0, 1, 5, 4});
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    o.query_points = {top, front};
    auto d = geodesic::vertex_distances(s, {bottom}, o);
    const Expr half_root2 = exact::sqrt(Expr(2)) / Expr(2), root10_2 = exact::sqrt(Expr(10)) / Expr(2);
    if (mode == Mode::kExact) {
      for (Index v : {0, 1, 2, 3}) expect_exact_vertex(d, v, half_root2, "bottom corner");
      for (Index v : {4, 5, 6, 7}) expect_exact_vertex(d, v, root10_2, "top corner");
      expect_exact_length(d, 0, Expr(2), "top centre");
      expect_exact_length(d, 1, Expr(1), "front centre");
      EXPECT_EQ(d.stats.undecided, 0u);
    } else {
      for (Index v : {0, 1, 2, 3}) EXPECT_NEAR(d.value[static_cast<size_t>(v)], std::sqrt(0.5), 1e-15);
      for (Index v : {4, 5, 6, 7}) EXPECT_NEAR(d.value[static_cast<size_t>(v)], std::sqrt(2.5), 1e-15);
      EXPECT_NEAR(d.query_paths[0].length_value, 2.0, 1e-15);
      EXPECT_NEAR(d.query_paths[1].length_value, 1.0, 1e-15);
    }
  }
}

TEST(Geodesic, RegularTetrahedronDistances) {
  // Edge a = 2√2 (corners of a cube of side 2). Unfolding two faces into a
  // rhombus: a corner is a·2√3/3 = 4√6/3 from the opposite face's centroid,
  // two face centroids are a·√3/3 = 2√6/3 apart (as a centroid and the
  // corners of its face), and midpoints of opposite edges are a apart.
  auto m = io::read_off("OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n", "tetra.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  const Expr r6 = exact::sqrt(Expr(6));
  const std::array<Rational, 3> third{Rational(1, 3), Rational(1, 3), Rational(1, 3)};
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    // from corner 0 to the centroid of the opposite face (face 3 = 1 3 2)
    o.query_points = {SurfacePoint::in_face(3, third)};
    auto dv = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
    // from the centroid of face 0 (0 1 2): the other centroids and the corners
    o.query_points = {SurfacePoint::in_face(1, third), SurfacePoint::in_face(2, third), SurfacePoint::in_face(3, third)};
    auto df = geodesic::vertex_distances(s, {SurfacePoint::in_face(0, third)}, o);
    // from the midpoint of edge 0–1 to the midpoint of edge 2–3
    const Index e01 = edge_between(s.mesh(), 0, 1), e23 = edge_between(s.mesh(), 2, 3);
    ASSERT_GE(e01, 0);
    ASSERT_GE(e23, 0);
    o.query_points = {SurfacePoint::on_edge(e23, Rational(1, 2))};
    auto de = geodesic::vertex_distances(s, {SurfacePoint::on_edge(e01, Rational(1, 2))}, o);
    if (mode == Mode::kExact) {
      expect_exact_length(dv, 0, Expr(4) * r6 / Expr(3), "corner to opposite centroid");
      for (size_t i = 0; i < 3; ++i) expect_exact_length(df, i, Expr(2) * r6 / Expr(3), "centroid to centroid");
      for (Index v : {0, 1, 2}) expect_exact_vertex(df, v, Expr(2) * r6 / Expr(3), "centroid to its corners");
      expect_exact_vertex(df, 3, Expr(4) * r6 / Expr(3), "centroid to the opposite corner");
      expect_exact_length(de, 0, Expr(2) * exact::sqrt(Expr(2)), "opposite edge midpoints");
      for (Index v : {0, 1}) expect_exact_vertex(de, v, exact::sqrt(Expr(2)), "edge midpoint to its ends");
      // to 2 (or 3): the height of a face, a·√3/2 = √6
      for (Index v : {2, 3}) expect_exact_vertex(de, v, r6, "edge midpoint to the other corners");
    } else {
      const double root6 = std::sqrt(6.0);
      EXPECT_NEAR(dv.query_paths[0].length_value, 4 * root6 / 3, 1e-14);
      for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(df.query_paths[i].length_value, 2 * root6 / 3, 1e-14);
      EXPECT_NEAR(df.value[3], 4 * root6 / 3, 1e-14);
      EXPECT_NEAR(de.query_paths[0].length_value, 2 * std::sqrt(2.0), 1e-14);
    }
  }
}

TEST(Geodesic, GluedOctagonOneVertexOfAngle6Pi) {
  // The regular octagon of circumradius 1 with opposite sides glued: a
  // genus-2 Δ-complex with one vertex, whose cone angle 6π makes it a saddle
  // (a pseudo-source); every edge is a loop at that vertex.
  // The octagon is a Dirichlet domain of its centre: the centre is 1 from the
  // vertex and cos(π/8) = √(2+√2)/2 from each side midpoint; the vertex is
  // half a side, sin(π/8) = √(2−√2)/2, from a side midpoint.
  geometry::Surface s = surf("polygon", {{"sides", "8"}});
  ASSERT_EQ(s.mesh().num_vertices(), 1);
  const SurfacePoint centre = SurfacePoint::on_edge(6, Rational(1, 2));  // diagonal v0 → v4 (builtin::glued_polygon)
  ASSERT_EQ(exact::compare(s.squared_length(6), Expr(4)), 0);
  const Expr r2 = exact::sqrt(Expr(2));
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    o.query_points = {SurfacePoint::on_edge(0, Rational(1, 2)), SurfacePoint::on_edge(3, Rational(1, 2))};
    auto dc = geodesic::vertex_distances(s, {centre}, o);
    o.query_points = {centre, SurfacePoint::on_edge(1, Rational(1, 2))};
    auto dv = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
    EXPECT_EQ(dv.stats.saddle_vertices, 1u);
    const Expr cos8 = exact::sqrt(Expr(2) + r2) / Expr(2), sin8 = exact::sqrt(Expr(2) - r2) / Expr(2);
    if (mode == Mode::kExact) {
      expect_exact_vertex(dc, 0, Expr(1), "centre to the vertex");
      expect_exact_length(dc, 0, cos8, "centre to side 0's midpoint");
      expect_exact_length(dc, 1, cos8, "centre to side 3's midpoint");
      expect_exact_length(dv, 0, Expr(1), "vertex to the centre");
      expect_exact_length(dv, 1, sin8, "vertex to side 1's midpoint");
    } else {
      EXPECT_NEAR(dc.value[0], 1.0, 1e-15);
      EXPECT_NEAR(dc.query_paths[0].length_value, std::cos(M_PI / 8), 1e-15);
      EXPECT_NEAR(dv.query_paths[1].length_value, std::sin(M_PI / 8), 1e-15);
    }
  }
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
  auto m = io::read_off("OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n3 0 1 2\n3 3 4 5\n", "two.off");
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

TEST(Geodesic, TwoMeshesSideBySide) {
  // A torus of revolution and, 10 units away, a genus-1 torus of cubes: one
  // surface with two components. From a source on the first, the second is
  // unreachable (+inf, no label, no path), and the first's distances are
  // those of the torus alone; with a source on each, each labels its own.
  const io::MeshData a = builtin::torus_of_revolution(2, 1, 16, 8), b = builtin::multi_torus(1);
  io::MeshData both = a;
  const Index na = static_cast<Index>(a.positions.size());
  for (geometry::Point3 p : b.positions) {
    p[0] += Rational(10);
    both.positions.push_back(p);
  }
  for (std::vector<Index> f : b.polygons) {
    for (Index& v : f) v += na;
    both.polygons.push_back(f);
    both.polygon_lines.push_back(0);
  }
  const geometry::Surface sa = io::to_surface(io::input_from_mesh(a)), s2 = io::to_surface(io::input_from_mesh(both));
  ASSERT_EQ(s2.mesh().num_vertices(), na + static_cast<Index>(b.positions.size()));
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    o.query_points = {SurfacePoint::in_face(s2.mesh().num_faces() - 1, {Rational(1, 3), Rational(1, 3), Rational(1, 3)})};
    o.targets = {na + 1};
    geodesic::Options single;
    single.mode = mode;
    const auto alone = geodesic::vertex_distances(sa, {SurfacePoint::vertex(0)}, single);
    const auto d = geodesic::vertex_distances(s2, {SurfacePoint::vertex(0)}, o);
    for (Index v = 0; v < na; ++v) {
      EXPECT_EQ(d.value[static_cast<size_t>(v)], alone.value[static_cast<size_t>(v)]) << v;
      EXPECT_EQ(d.nearest_source[static_cast<size_t>(v)], 0);
      if (mode == Mode::kExact && v % 16 == 3) {
        EXPECT_EQ(exact::compare(*d.exact[static_cast<size_t>(v)], *alone.exact[static_cast<size_t>(v)]), 0) << v;
      }
    }
    for (Index v = na; v < s2.mesh().num_vertices(); ++v) {
      EXPECT_TRUE(std::isinf(d.value[static_cast<size_t>(v)])) << v;
      EXPECT_EQ(d.nearest_source[static_cast<size_t>(v)], -1);
      EXPECT_EQ(d.digits(v, 10), "inf");
      if (mode == Mode::kExact) {
        EXPECT_FALSE(d.exact[static_cast<size_t>(v)].has_value());
      }
    }
    ASSERT_EQ(d.query_paths.size(), 1u);
    EXPECT_FALSE(d.query_paths[0].reachable());
    EXPECT_TRUE(std::isinf(d.query_paths[0].length_value));
    ASSERT_EQ(d.target_paths.size(), 1u);
    EXPECT_FALSE(d.target_paths[0].reachable());
    // a source on each component: every vertex labelled by its own component's
    auto d2 = geodesic::vertex_distances(s2, {SurfacePoint::vertex(0), SurfacePoint::vertex(na)}, o);
    for (Index v = 0; v < s2.mesh().num_vertices(); ++v) {
      EXPECT_EQ(d2.nearest_source[static_cast<size_t>(v)], v < na ? 0 : 1) << v;
      EXPECT_TRUE(std::isfinite(d2.value[static_cast<size_t>(v)])) << v;
    }
    EXPECT_TRUE(d2.query_paths[0].reachable());
    EXPECT_EQ(d2.query_paths[0].source, 1);
  }
}

TEST(Geodesic, RadiusAndTargetsStopWithFinalDistances) {
  // An early stop gives only final distances: every vertex (and query
  // point) within the radius with its distance from the whole run, none
  // surely beyond it, and never a tentative value; a stop at the targets
  // gives their final distances and paths. On a torus of revolution (its
  // inner ring is saddles: pseudo-sources spawn windows late), both modes.
  const geometry::Surface s = io::to_surface(io::input_from_mesh(builtin::torus_of_revolution(2, 1, 16, 8)));
  geodesic::GeodesicSolver solver(s);
  const Index V = s.mesh().num_vertices();
  const SurfacePoint src = SurfacePoint::vertex(0);
  const std::vector<SurfacePoint> queries = {SurfacePoint::in_face(7, {Rational(1, 3), Rational(1, 3), Rational(1, 3)}),
                                             SurfacePoint::in_face(200, {Rational(1, 2), Rational(1, 4), Rational(1, 4)})};
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    o.query_points = queries;
    const auto full = solver.solve({src}, o);
    std::vector<double> sorted(full.value);
    std::sort(sorted.begin(), sorted.end());
    auto same = [&](const geodesic::DistanceField& d, Index v) {
      if (mode == Mode::kFast) return d.value[static_cast<size_t>(v)] == full.value[static_cast<size_t>(v)];
      return exact::compare(*d.exact[static_cast<size_t>(v)], *full.exact[static_cast<size_t>(v)]) == 0;
    };
    for (double q : {0.1, 0.5, 0.9}) {
      const double r = sorted[static_cast<size_t>(q * (V - 1))];  // a vertex exactly at the radius, too
      geodesic::Options ro = o;
      ro.radius = r;
      const auto d = solver.solve({src}, ro);
      EXPECT_LT(d.stats.windows_processed, full.stats.windows_processed) << r;
      size_t within = 0;
      for (Index v = 0; v < V; ++v) {
        const double lo = full.lower[static_cast<size_t>(v)], hi = full.upper[static_cast<size_t>(v)];
        const bool given = std::isfinite(d.value[static_cast<size_t>(v)]);
        if (hi <= r) {
          ++within;
          ASSERT_TRUE(given) << "vertex " << v << " within radius " << r;
        }
        // beyond the radius by more than the engine's enclosures are wide (a
        // vertex those cannot tell from the radius is given: its value is final)
        if (lo > r * (1 + 1e-9)) {
          EXPECT_FALSE(given) << "vertex " << v << " beyond radius " << r;
        }
        if (given) {
          EXPECT_TRUE(same(d, v)) << "vertex " << v << " radius " << r;
          EXPECT_EQ(d.nearest_source[static_cast<size_t>(v)], 0);
        } else {
          EXPECT_EQ(d.nearest_source[static_cast<size_t>(v)], -1);
        }
      }
      EXPECT_GT(within, static_cast<size_t>(q * V / 2)) << r;
      for (size_t i = 0; i < queries.size(); ++i) {
        const double full_len = full.query_paths[i].length_value;
        if (full_len < r * (1 - 1e-9)) {
          ASSERT_TRUE(d.query_paths[i].reachable()) << i << " radius " << r;
          EXPECT_EQ(d.query_paths[i].length_value, full_len);
        } else if (full_len > r * (1 + 1e-9)) {
          EXPECT_FALSE(d.query_paths[i].reachable()) << i << " radius " << r;
        }
      }
    }
    // stop at the targets (no query points: they need the whole front)
    geodesic::Options to;
    to.mode = mode;
    const Index far = static_cast<Index>(std::max_element(full.value.begin(), full.value.end()) - full.value.begin());
    const Index near = static_cast<Index>(std::find(full.value.begin(), full.value.end(), sorted[V / 4]) - full.value.begin());
    to.targets = {near};
    const auto dt = solver.solve({src}, to);
    EXPECT_LT(dt.stats.windows_processed, full.stats.windows_processed);
    ASSERT_EQ(dt.target_paths.size(), 1u);
    ASSERT_TRUE(dt.target_paths[0].reachable());
    EXPECT_TRUE(same(dt, near));
    EXPECT_NEAR(dt.target_paths[0].length_value, full.value[static_cast<size_t>(near)], 1e-14);
    size_t given = 0;
    for (Index v = 0; v < V; ++v)
      if (std::isfinite(dt.value[static_cast<size_t>(v)])) {
        ++given;
        EXPECT_TRUE(same(dt, v)) << "vertex " << v << " after the stop at " << near;
      }
    EXPECT_LT(given, static_cast<size_t>(V));
    EXPECT_FALSE(std::isfinite(dt.value[static_cast<size_t>(far)]));
  }
}

TEST(Geodesic, RadiusStopInEveryMode) {
  // The planar 6×6 grid from a corner, radius 2: exactly the six vertices
  // (0,0), (1,0), (2,0), (0,1), (1,1), (0,2) in all three modes (the
  // unfiltered exact mode bounds the work left from its expressions'
  // enclosures).
  geometry::Surface s = surf("grid", {{"nx", "6"}, {"ny", "6"}});
  for (int variant = 0; variant < 3; ++variant) {
    const Mode mode = variant == 1 ? Mode::kFast : Mode::kExact;
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = variant != 2;
    o.radius = 2;
    auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
    std::vector<Index> given;
    for (Index v = 0; v < s.mesh().num_vertices(); ++v)
      if (std::isfinite(d.value[static_cast<size_t>(v)])) given.push_back(v);
    EXPECT_EQ(given, (std::vector<Index>{0, 1, 2, 7, 8, 14})) << variant;
    EXPECT_DOUBLE_EQ(d.value[8], std::sqrt(2.0));
  }
}

TEST(Geodesic, ProgressIsReportedOnLongRuns) {
  // Options::progress: called every 65536 windows with the windows processed
  // and the vertices settled so far, both growing; a bad radius is refused.
  const geometry::Surface s = io::to_surface(io::input_from_mesh(builtin::icosphere(5)));
  geodesic::Options o;
  o.mode = Mode::kFast;
  std::vector<std::pair<std::size_t, std::size_t>> calls;
  o.progress = [&](std::size_t w, std::size_t v) { calls.emplace_back(w, v); };
  const auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
  ASSERT_GE(calls.size(), 2u);
  EXPECT_GE(calls.size(), d.stats.windows_processed / 65536 - 1);
  for (size_t i = 1; i < calls.size(); ++i) {
    EXPECT_GT(calls[i].first, calls[i - 1].first);
    EXPECT_GE(calls[i].second, calls[i - 1].second);
  }
  EXPECT_LE(calls.back().first, d.stats.windows_processed);
  EXPECT_LE(calls.back().second, static_cast<size_t>(s.mesh().num_vertices()));
  o.radius = -1;
  EXPECT_THROW(geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o), InvalidInput);
  o.radius = std::nan("");
  EXPECT_THROW(geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o), InvalidInput);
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
  EXPECT_THROW(geodesic::vertex_distances(s, {SurfacePoint::in_face(0, {Rational(1, 2), Rational(1, 2), Rational(1, 2)})}), InvalidInput);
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
  for (Index v = 0; v < s.mesh().num_vertices(); v += 7) EXPECT_LE(exact::compare(*da.exact[v], *da.exact[b] + *db.exact[v]), 0) << v;
  // fast mode agrees with exact mode
  geodesic::Options fast;
  fast.mode = Mode::kFast;
  auto fa = solver.solve({SurfacePoint::vertex(a)}, fast);
  for (Index v = 0; v < s.mesh().num_vertices(); ++v) EXPECT_NEAR(fa.value[v], da.value[v], 1e-12 * (1 + da.value[v])) << v;
}

namespace {
// Planar position of a face point of the two-triangle flat torus
// (face 0 = (0, u, u+v), face 1 = (0, u+v, v); see builtin::flat_torus).
std::array<double, 2> torus_point(const SurfacePoint& p, double ux, double uy, double vx, double vy) {
  double b1 = exact::to_double(p.bary[1]), b2 = exact::to_double(p.bary[2]);
  if (p.element == 0) return {b1 * ux + b2 * (ux + vx), b1 * uy + b2 * (uy + vy)};
  return {b1 * (ux + vx) + b2 * vx, b1 * (uy + vy) + b2 * vy};
}
double nearest_image(std::array<double, 2> p, std::array<double, 2> q, double ux, double uy, double vx, double vy, int* bi = nullptr,
                     int* bj = nullptr) {
  double best = 1e300;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      double dx = q[0] - p[0] + i * ux + j * vx, dy = q[1] - p[1] + i * uy + j * vy;
      const double len = std::sqrt(dx * dx + dy * dy);
      if (len < best) {
        best = len;
        if (bi) *bi = i, *bj = j;
      }
    }
  return best;
}
}  // namespace

TEST(Geodesic, FlatToriFromLatticesNearestImage) {
  // Exact mode: the exact length equals the distance to the nearest lattice
  // image, as an exact expression (the image is chosen in doubles, then
  // compared exactly); fast mode to 1e-12.
  struct Lat {
    std::string basis;
    double ux, uy, vx, vy;
    Expr eux, euy, evx, evy;
  } lats[] = {{"1,0;0,1", 1, 0, 0, 1, Expr(1), Expr(0), Expr(0), Expr(1)},
              {"1,0;1/2,sqrt(3)/2", 1, 0, 0.5, std::sqrt(3.0) / 2, Expr(1), Expr(0), Expr(Rational(1, 2)), exact::sqrt(Expr(3)) / Expr(2)},
              {"3,1;1,1", 3, 1, 1, 1, Expr(3), Expr(1), Expr(1), Expr(1)}};
  for (const auto& L : lats) {
    geometry::Surface s = surf("flat-torus", {{"basis", L.basis}});
    SurfacePoint p = SurfacePoint::in_face(0, {Rational(1, 2), Rational(1, 4), Rational(1, 4)});
    std::vector<SurfacePoint> qs = {SurfacePoint::in_face(1, {Rational(1, 3), Rational(1, 3), Rational(1, 3)}),
                                    SurfacePoint::in_face(0, {Rational(1, 10), Rational(8, 10), Rational(1, 10)}),
                                    SurfacePoint::on_edge(0, Rational(1, 2)), SurfacePoint::vertex(0)};
    // planar points as exact weights (w1, w2) on the face's corners u, u+v
    // (face 0) or u+v, v (face 1); see torus_point
    auto exact_point = [&](const SurfacePoint& q) -> std::array<Expr, 2> {
      if (q.kind == SurfacePoint::Kind::kEdge) return {L.eux / Expr(2), L.euy / Expr(2)};  // edge 0 is u
      if (q.kind == SurfacePoint::Kind::kVertex) return {Expr(0), Expr(0)};
      const Expr b1(q.bary[1]), b2(q.bary[2]);
      if (q.element == 0) return {b1 * L.eux + b2 * (L.eux + L.evx), b1 * L.euy + b2 * (L.euy + L.evy)};
      return {b1 * (L.eux + L.evx) + b2 * L.evx, b1 * (L.euy + L.evy) + b2 * L.evy};
    };
    for (Mode mode : {Mode::kExact, Mode::kFast}) {
      geodesic::Options o;
      o.mode = mode;
      o.query_points = qs;
      auto d = geodesic::vertex_distances(s, {p}, o);
      auto P = torus_point(p, L.ux, L.uy, L.vx, L.vy);
      for (size_t i = 0; i < qs.size(); ++i) {
        std::array<double, 2> Q;
        if (qs[i].kind == SurfacePoint::Kind::kFace)
          Q = torus_point(qs[i], L.ux, L.uy, L.vx, L.vy);
        else if (qs[i].kind == SurfacePoint::Kind::kEdge)
          Q = {L.ux / 2, L.uy / 2};  // edge 0 is u
        else
          Q = {0, 0};
        ASSERT_TRUE(d.query_paths[i].reachable()) << L.basis << " " << i;
        int bi = 0, bj = 0;
        const double want = nearest_image(P, Q, L.ux, L.uy, L.vx, L.vy, &bi, &bj);
        EXPECT_NEAR(d.query_paths[i].length_value, want, 1e-12) << L.basis << " query " << i;
        if (mode == Mode::kExact) {
          auto EP = exact_point(p), EQ = exact_point(qs[i]);
          Expr dx = EQ[0] - EP[0] + Expr(bi) * L.eux + Expr(bj) * L.evx;
          Expr dy = EQ[1] - EP[1] + Expr(bi) * L.euy + Expr(bj) * L.evy;
          expect_exact_length(d, i, exact::sqrt(dx * dx + dy * dy), L.basis + " query " + std::to_string(i));
        }
      }
    }
  }
}

TEST(Geodesic, FibonacciTorusDistances) {
  // T(n) is the unit square torus whatever n (its basis u = (F(n+1), F(n)),
  // v = (F(n), F(n-1)) spans Z², by Cassini's identity), cut into two
  // triangles that grow skinny with n (aspect ratio ~F(n+2)², 3.5e6 at
  // n = 15): shortest paths cross one edge many times (P to Q at n = 15: 407
  // crossings, 203 of one edge). The centroid P of face 0 and Q of
  // face 1 lie in Z²/3, so the distances from P to the single vertex (Z²)
  // and to Q are known exactly: the nearest lattice image, by integers.
  // Fast mode's doubles lose digits there (measured: 7.6e-11 at n = 8,
  // 2.4e-6 at n = 15); exact mode must be exact, its enclosures must hold.
  const std::map<int, double> fast_tolerance{{3, 1e-12}, {8, 1e-9}, {15, 1e-5}};
  for (int n : {3, 8, 15}) {
    geometry::Surface s = surf("fibonacci-torus", {{"n", std::to_string(n)}});
    long f0 = 0, f1 = 1;
    for (int k = 1; k < n; ++k) {
      long t = f0 + f1;
      f0 = f1;
      f1 = t;
    }
    const long f2 = f0 + f1;
    // builtin::flat_torus orders the basis counter-clockwise: a = u, b = v when
    // det(u, v) = (-1)^n is positive
    std::array<long, 2> a{f2, f1}, b{f1, f0};
    if (n % 2) std::swap(a, b);
    // 3P = 2a + b, 3Q = a + 2b (face 0 = (0, a, a+b), face 1 = (0, a+b, b))
    auto nearest_sq = [](long X, long Y) {  // squared distance from (X, Y)/3 to Z², times 9
      auto r = [](long t) {
        long m = ((t % 3) + 3) % 3;
        return m == 0 ? 0L : 1L;  // |t/3 − nearest integer|·3
      };
      return r(X) * r(X) + r(Y) * r(Y);
    };
    const long p9 = nearest_sq(2 * a[0] + b[0], 2 * a[1] + b[1]);
    const long pq9 = nearest_sq(b[0] - a[0], b[1] - a[1]);
    ASSERT_GT(p9, 0);
    const SurfacePoint P = SurfacePoint::in_face(0, {Rational(1, 3), Rational(1, 3), Rational(1, 3)});
    const SurfacePoint Q = SurfacePoint::in_face(1, {Rational(1, 3), Rational(1, 3), Rational(1, 3)});
    for (Mode mode : {Mode::kExact, Mode::kFast}) {
      geodesic::Options o;
      o.mode = mode;
      o.query_points = {Q};
      auto d = geodesic::vertex_distances(s, {P}, o);
      const std::string what = "T(" + std::to_string(n) + ")" + (mode == Mode::kExact ? " exact" : " fast");
      const double tol = mode == Mode::kExact ? 1e-15 : fast_tolerance.at(n);
      EXPECT_NEAR(d.value[0], std::sqrt(double(p9)) / 3, tol) << what;
      EXPECT_NEAR(d.query_paths[0].length_value, std::sqrt(double(pq9)) / 3, tol) << what;
      if (mode == Mode::kExact) {
        const Expr want = exact::sqrt(Expr(Rational(p9, 9)));
        expect_exact_vertex(d, 0, want, what);
        expect_exact_length(d, 0, exact::sqrt(Expr(Rational(pq9, 9))), what + " centroid to centroid");
        // the certified enclosure holds the exact value
        EXPECT_LE(exact::compare(Expr(exact::rational_from_double(d.lower[0])), want), 0) << what;
        EXPECT_GE(exact::compare(Expr(exact::rational_from_double(d.upper[0])), want), 0) << what;
        EXPECT_EQ(d.stats.undecided, 0u);
      }
    }
  }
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
  auto m = io::read_off(
      "OFF\n8 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 2 0\n1 2 0\n"
      "4 0 1 4 3\n4 1 2 5 4\n4 3 4 7 6\n",
      "l.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  geodesic::Options o;
  o.targets = {2};
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(6)}, o);
  const auto& p = d.target_paths[0];
  ASSERT_EQ(p.vertices_passed.size(), 1u);
  EXPECT_EQ(p.vertices_passed[0], 4);  // the reflex corner (1,1)
  EXPECT_EQ(exact::compare(p.length, Expr(2) * exact::sqrt(Expr(2))), 0);
}

TEST(Geodesic, NearTieThatDoublesGetWrong) {
  // A 1 x 1e-20 sliver of difference: two routes around a long thin strip
  // differ by less than double precision can see; exact mode orders them.
  // Grid 3 x 1 with the middle top vertex raised by 1e-20: the flat route and
  // the route over the bump differ in the 41st digit.
  auto m = io::read_off(
      "OFF\n8 6 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n0 1 0\n1 1 1e-20\n2 1 0\n3 1 0\n"
      "3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n",
      "bump.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(4)});
  // d(4, 7): the straight line y = 1 runs over the bump vertex 5 and vertex 6.
  // Exactly: 1 + √(1 + 1e-40) + 1 > 3.
  Expr d47 = *d.exact[7];
  EXPECT_EQ(exact::compare(d47, Expr(3)), 1);
  EXPECT_EQ(d.value[7], 3.0);  // as a double it is indistinguishable from 3
  exact::Decision dec = exact::decide_compare(d47, Expr(3));
  EXPECT_NE(dec.method, exact::Method::kInterval);
}

#include "systole/geodesic/trace.hpp"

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

TEST(Geodesic, FilteredExactAgreesWithUnfilteredExactly) {
  // The default exact mode decides on double intervals and replays exactly
  // only when they cannot decide; it must give the same exact distances as
  // the mode that builds every value as an expression.
  std::vector<geometry::Surface> surfaces;
  surfaces.push_back(surf("grid", {{"nx", "4"}, {"ny", "3"}, {"slope", "1/2"}}));
  surfaces.push_back(surf("multi-torus", {{"genus", "2"}}));
  surfaces.push_back(surf("icosphere", {{"subdivisions", "1"}}));
  for (const auto& s : surfaces) {
    geodesic::GeodesicSolver solver(s);
    geodesic::Options f, u;
    u.checks.filter = false;
    auto df = solver.solve({SurfacePoint::vertex(0)}, f);
    auto du = solver.solve({SurfacePoint::vertex(0)}, u);
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      ASSERT_TRUE(df.exact[static_cast<size_t>(v)] && du.exact[static_cast<size_t>(v)]);
      // Equal values built by different graphs: a tie. Decide it exactly when
      // the tie procedure can (Calcium, modular test); otherwise require a
      // certified |difference| below 1e-300 (Arb at more than 1000 bits).
      Expr diff = *df.exact[static_cast<size_t>(v)] - *du.exact[static_cast<size_t>(v)];
      try {
        EXPECT_EQ(exact::sign(diff), 0) << v;
      } catch (const NumericLimit&) {
        exact::Enclosure e = exact::enclose(diff, 80);
        EXPECT_LE(e.hi - e.lo, 1e-300) << v;
        EXPECT_LE(e.lo, 0.0);
        EXPECT_GE(e.hi, 0.0);
      }
    }
    EXPECT_EQ(df.stats.undecided, 0u);
  }
}

// The ties of subdivided meshes — a vertex window's boundary ray meeting the
// next apex exactly, and two windows of one pseudo-source reaching a vertex
// equally far — are proven zero in the field of the crossed faces' roots,
// without an expression graph (Checks::direct_ties). The run must be the
// same as with the general tie test: the same windows, the same replays and
// bit-identical certified bounds at every vertex, with most ties proven
// directly. A cube and the genus-2 eight.off, subdivided; a near-tie grid,
// the cube with its midpoints moved, and eight.off with its midpoints lifted,
// where a direct proof must not find zeros.
TEST(Geodesic, DirectTiesAgreeWithTheGeneralTest) {
  auto check = [](const geometry::Surface& s, size_t at_least, const char* what) {
    geodesic::GeodesicSolver solver(s);
    geodesic::Options on, off;
    on.exact_values = off.exact_values = false;
    on.checks.matched_ties = off.checks.matched_ties = false;  // (their attempts make decisions of their own; tested apart)
    off.checks.direct_ties = false;
    exact::reset_decision_counters();
    const auto a = solver.solve({SurfacePoint::vertex(0)}, on);
    const auto general_a = exact::decision_counters().total();
    exact::reset_decision_counters();
    const auto b = solver.solve({SurfacePoint::vertex(0)}, off);
    const auto general_b = exact::decision_counters().total();
    EXPECT_GE(a.stats.direct_ties, at_least) << what;
    EXPECT_EQ(b.stats.direct_ties, 0u) << what;
    EXPECT_EQ(a.stats.replays, b.stats.replays) << what;
    EXPECT_EQ(general_a + a.stats.direct_ties, general_b) << what;  // each direct tie spares one general decision
    EXPECT_EQ(a.stats.windows_created, b.stats.windows_created) << what;
    EXPECT_EQ(a.stats.undecided + b.stats.undecided, 0u) << what;
    for (size_t v = 0; v < a.value.size(); ++v) {
      EXPECT_EQ(a.lower[v], b.lower[v]) << what << " " << v;
      EXPECT_EQ(a.upper[v], b.upper[v]) << what << " " << v;
    }
  };
  {
    std::vector<geometry::Point3> X;
    for (int i = 0; i < 8; ++i) X.push_back({Rational(i & 1), Rational(i >> 1 & 1), Rational(i >> 2 & 1)});
    std::vector<std::array<Index, 3>> T = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    test::midpoint_subdivide(X, T);
    test::midpoint_subdivide(X, T);
    check(geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X), 10, "cube");
    // Near ties instead: every midpoint moved by its own v·2^-60 along its
    // face or edge of the cube (the surface stays the cube, its vertices
    // flat), so the subdivision's ties become differences far below what the
    // intervals resolve. A direct proof that took an orientation near tie
    // for a zero would change the run (checked: one that always says zero
    // fails here).
    for (size_t v = 8; v < X.size(); ++v) {
      size_t c = 0;
      while (X[v][c] == 0 || X[v][c] == 1) ++c;  // a coordinate inside (0, 1): along the face or edge
      X[v][c] += Rational(mpz_class(v), mpz_class(1) << 60);
    }
    check(geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X), 0, "cube, moved");
  }
  {
    // A near-tie the direct proof must not take for one: a planar grid
    // whose vertex (2, 0) is moved to (2, 2^-70), a hair off the ray from
    // the source (0, 0) through (1, 0) (the interval cannot settle it; the
    // general test finds it nonzero).
    std::vector<geometry::Point3> X;
    for (int j = -1; j <= 1; ++j)
      for (int i = 0; i <= 4; ++i) X.push_back({Rational(i), Rational(j), Rational(0)});
    X[7][1] = Rational(mpz_class(1), mpz_class(1) << 70);  // (2, 0)
    std::swap(X[0], X[5]);                                 // the source (0, 0) is vertex 0
    auto id = [](int i, int j) {
      const Index k = (j + 1) * 5 + i;
      return k == 5 ? 0 : k == 0 ? 5 : k;
    };
    std::vector<std::array<Index, 3>> T;
    for (int j = -1; j < 1; ++j)
      for (int i = 0; i < 4; ++i) {
        T.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        T.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    const geometry::Surface s(mesh::HalfedgeMesh::from_triangles(15, T), X);
    geodesic::GeodesicSolver solver(s);
    geodesic::Options on, off;
    off.checks.direct_ties = false;
    const auto a = solver.solve({SurfacePoint::vertex(0)}, on);
    const auto b = solver.solve({SurfacePoint::vertex(0)}, off);
    EXPECT_GT(b.stats.replays, 0u);
    EXPECT_EQ(a.stats.replays, b.stats.replays);
    EXPECT_EQ(a.stats.windows_created, b.stats.windows_created);
    for (size_t v = 0; v < a.value.size(); ++v) EXPECT_EQ(exact::decide_compare(*a.exact[v], *b.exact[v]).sign, 0) << v;
  }
  SYSTOLE_REQUIRE_SHARED("eight.off");
  io::MeshData md = io::read_mesh(test::shared_mesh("eight.off"));
  std::vector<geometry::Point3> X = md.positions;
  std::vector<std::array<Index, 3>> T;
  for (const auto& p : md.polygons) {
    ASSERT_EQ(p.size(), 3u);
    T.push_back({p[0], p[1], p[2]});
  }
  test::midpoint_subdivide(X, T);
  check(geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X), 50,
        "eight+sub");  // (all 78 of its replays are such ties)
  // Near ties of both kinds: every midpoint lifted by its own k·2^-90
  // (k = 1, 2, ...), which changes the metric (the moved cube above keeps
  // it, so its distance ties stay ties). A proof that always says zero for
  // an offer tie fails here (checked).
  const size_t original = md.positions.size();
  for (size_t v = original; v < X.size(); ++v) X[v][2] += Rational(mpz_class(v - original + 1), mpz_class(1) << 90);
  check(geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X), 0, "eight+sub, lifted");
}

// Ties between geodesic distances on an embedded mesh are √A = √B with A, B
// in the field of the face roots: a source on an edge of the icosphere lying
// in its mirror plane x = 0 (the double-rounded coordinates keep that
// symmetry exactly) makes every vertex and its mirror image a true tie.
// They are proven exactly — nested roots eliminated by squaring — where,
// without that stage, Calcium took 42 s on this solve and left four ties to
// the probabilistic test.
namespace {
// An open prism over a polygon of n rational points of the unit circle
// ((1−t², 2t)/(1+t²)), `rings` rings 1/2 apart along x, its rectangles split
// in two: every rim vertex has angle exactly π (the rim is straight on the
// surface, so not a pseudo-source), and the plane z = 0 is a plane of
// symmetry through vertex 0 (mirror-image ties).
// With `nudge`, vertex 1 (on the rim) moves by 2^-60 along x: its rim
// angles are no longer π, and the ties there become near ties.
geometry::Surface rational_prism(int n, int rings, bool nudge) {
  std::vector<std::array<Rational, 2>> ring;
  for (int j = 0; j < n; ++j) {
    // t = tan(θ/2) for θ = 2πj/n, rounded to a rational with denominator 1000
    const double th = 2 * M_PI * j / n;
    if (2 * j == n) {
      ring.push_back({Rational(-1), Rational(0)});
      continue;
    }
    const Rational t(static_cast<long>(std::lround(1000 * std::tan(th / 2))), 1000);
    ring.push_back({(1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)});
  }
  std::vector<geometry::Point3> X;
  for (int r = 0; r < rings; ++r)
    for (int j = 0; j < n; ++j) X.push_back({Rational(r, 2), ring[static_cast<size_t>(j)][0], ring[static_cast<size_t>(j)][1]});
  if (nudge) X[1][0] = Rational(mpq_class(1, mpz_class(1) << 60));
  std::vector<std::array<Index, 3>> T;
  auto id = [&](int r, int j) { return static_cast<Index>(r * n + (j % n)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int j = 0; j < n; ++j) {
      T.push_back({id(r, j), id(r, j + 1), id(r + 1, j + 1)});
      T.push_back({id(r, j), id(r + 1, j + 1), id(r + 1, j)});
    }
  return geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X);
}
}  // namespace

// Distance ties whose two ways share no history — mirror images, or a
// straight way against a run of edges or through a vertex on its line — are
// proven from their terms (Checks::matched_ties) before the general test,
// which the sums over whole geodesics overwhelm. The run must be the same as
// without them (same windows, replays, bit-identical bounds), with no more
// ties left undecided; on the nudged prism, where some are near ties, a
// proof that found a zero would change the distances (checked: one that
// always says zero fails here). Cheese's exact run, which needs all three
// kinds to stay free of probabilistic decisions, is GeodesicVsCgal.Cheese.
TEST(Geodesic, MatchedTiesAgreeWithTheGeneralTest) {
  for (bool nudge : {false, true}) {
    const geometry::Surface s = rational_prism(16, 6, nudge);
    geodesic::GeodesicSolver solver(s);
    geodesic::Options on, off;
    on.exact_values = off.exact_values = false;
    off.checks.matched_ties = false;
    const auto a = solver.solve({SurfacePoint::vertex(0)}, on);
    const auto b = solver.solve({SurfacePoint::vertex(0)}, off);
    const std::string what = nudge ? "nudged prism" : "prism";
    if (!nudge) {
      EXPECT_GE(a.stats.matched_ties, 4u) << what;
    }
    EXPECT_EQ(b.stats.matched_ties, 0u) << what;
    EXPECT_EQ(a.stats.replays, b.stats.replays) << what;
    EXPECT_EQ(a.stats.windows_created, b.stats.windows_created) << what;
    EXPECT_LE(a.stats.undecided, b.stats.undecided) << what;
    for (size_t v = 0; v < a.value.size(); ++v) {
      EXPECT_EQ(a.lower[v], b.lower[v]) << what << " " << v;
      EXPECT_EQ(a.upper[v], b.upper[v]) << what << " " << v;
    }
    std::printf("%s: %zu replays, %zu matched, undecided %zu with and %zu without\n", what.c_str(), a.stats.replays, a.stats.matched_ties,
                a.stats.undecided, b.stats.undecided);
  }
}

// A planar 8×4 grid of unit squares with two triangular holes whose reflex
// corners (2,2) and (4,2) — angle 7π/4, pseudo-sources like every corner of
// a hole — lie on the line
// y = 2 through the source (0,2): the straight way along that line ties
// with the ways that bend (by nothing) at either corner, and with the run of
// grid edges along it — the along-edges and through-a-vertex forms of the
// term proofs. With `nudge` 1, corner (4,2) moves up by 2^-60 into the
// line's way, and the ties through it become near ties (a through-a-vertex
// proof that always says zero fails here, checked); with 2, the edge-run
// vertex (3,2) moves. (No near tie here takes the along-edges form: a proof
// of that form that always says zero is not caught by this test.)
geometry::Surface grid_with_notches(int nudge) {
  const int nx = 8, ny = 4;
  std::vector<geometry::Point3> X;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) X.push_back({Rational(i), Rational(j), Rational(0)});
  auto id = [&](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  // 1: corner (4,2) up by 2^-60; 2: (3,2), between the corners, up by 2^-60
  if (nudge) X[static_cast<size_t>(nudge == 1 ? id(4, 2) : id(3, 2))][1] += Rational(mpq_class(1, mpz_class(1) << 60));
  std::vector<std::array<Index, 3>> T;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      // the holes: the lower-right triangles of squares (1,1) and (3,1)
      if (!(j == 1 && (i == 1 || i == 3))) T.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      T.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return geometry::Surface(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X);
}

TEST(Geodesic, TiesAlongALineOfReflexCornersAreProvenFromTheirTerms) {
  for (int nudge : {0, 1, 2}) {
    const geometry::Surface s = grid_with_notches(nudge);
    geodesic::GeodesicSolver solver(s);
    geodesic::Options on, off;
    on.exact_values = off.exact_values = false;
    off.checks.matched_ties = false;
    const SurfacePoint src = SurfacePoint::vertex(18);  // (0,2)
    const auto a = solver.solve({src}, on);
    const auto b = solver.solve({src}, off);
    const std::string what = nudge == 0 ? "corners on the line" : nudge == 1 ? "nudged corner" : "nudged edge run";
    EXPECT_EQ(a.stats.boundary_vertices, 6u) << what;  // the holes' corners, all reflex
    if (!nudge) {
      EXPECT_GE(a.stats.matched_ties, 1u) << what;
    }
    EXPECT_EQ(a.stats.replays, b.stats.replays) << what;
    EXPECT_EQ(a.stats.windows_created, b.stats.windows_created) << what;
    for (size_t v = 0; v < a.value.size(); ++v) {
      EXPECT_EQ(a.lower[v], b.lower[v]) << what << " " << v;
      EXPECT_EQ(a.upper[v], b.upper[v]) << what << " " << v;
    }
    // (8,2) is 8 away: straight along the line (past the nudged corner, a hair more)
    if (!nudge) {
      EXPECT_LE(a.lower[26], 8.0);
      EXPECT_GE(a.upper[26], 8.0);
    }
    std::printf("%s: %zu replays, %zu matched\n", what.c_str(), a.stats.replays, a.stats.matched_ties);
  }
}

TEST(Geodesic, MirrorTiesFromAnEdgePointAreProvenExactly) {
  const geometry::Surface s = surf("icosphere", {{"subdivisions", "1"}});
  const auto& m = s.mesh();
  const auto& P = s.positions();
  Index e = -1;
  for (Index k = 0; k < m.num_edges() && e < 0; ++k)
    if (sgn(P[static_cast<size_t>(m.origin(2 * k))][0]) == 0 && sgn(P[static_cast<size_t>(m.tip(2 * k))][0]) == 0) e = k;
  ASSERT_GE(e, 0);
  const SurfacePoint src = SurfacePoint::on_edge(e, Rational(1, 4));
  geodesic::GeodesicSolver solver(s);
  // the general tie test (the direct proofs take some of these ties: below)
  geodesic::Options general;
  general.checks.direct_ties = false;
  exact::reset_decision_counters();
  auto d = solver.solve({src}, general);
  const auto counted = exact::decision_counters();
  EXPECT_EQ(counted.probabilistic(), 0u);
  EXPECT_GT(counted.by_method[static_cast<int>(exact::Method::kTower)], 0u);
  EXPECT_EQ(d.stats.undecided, 0u);
  // With the direct proofs (windows of a point source), the same run.
  exact::reset_decision_counters();
  auto dd = solver.solve({src}, geodesic::Options{});
  EXPECT_GT(dd.stats.direct_ties, 0u);
  EXPECT_EQ(dd.stats.replays, d.stats.replays);
  EXPECT_EQ(dd.stats.windows_created, d.stats.windows_created);
  EXPECT_EQ(exact::decision_counters().probabilistic(), 0u);
  for (Index v = 0; v < m.num_vertices(); ++v)
    EXPECT_EQ(exact::decide_compare(*d.exact[static_cast<size_t>(v)], *dd.exact[static_cast<size_t>(v)]).sign, 0) << v;
  geodesic::Options fast;
  fast.mode = Mode::kFast;
  auto f = solver.solve({src}, fast);
  size_t pairs = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const auto& p = P[static_cast<size_t>(v)];
    ASSERT_TRUE(d.exact[static_cast<size_t>(v)]);
    EXPECT_NEAR(f.value[static_cast<size_t>(v)], d.value[static_cast<size_t>(v)], 1e-12) << v;
    if (sgn(p[0]) <= 0) continue;
    for (Index w = 0; w < m.num_vertices(); ++w) {
      const auto& q = P[static_cast<size_t>(w)];
      if (q[0] != -p[0] || q[1] != p[1] || q[2] != p[2]) continue;
      exact::Decision tie = exact::decide_compare(*d.exact[static_cast<size_t>(v)], *d.exact[static_cast<size_t>(w)]);
      EXPECT_EQ(tie.sign, 0) << v << " and its mirror image " << w;
      EXPECT_FALSE(tie.probabilistic()) << v;
      ++pairs;
    }
  }
  EXPECT_GE(pairs, 10u);
}

// A point source or query given in a face but lying exactly at a corner (or
// on a side) is that vertex (or edge point): its windows must go into every
// face around it. Regression: a face point at a corner of an icosphere left
// the vertices behind that corner unreached (+inf) in both modes. (Tested on
// a torus of cubes: the icosphere's nested radicals make each exact solve
// from a point source seconds long.)
TEST(Geodesic, SourcesAtCornersAndSidesAreTheirVertexAndEdge) {
  const geometry::Surface s = surf("multi-torus", {{"genus", "1"}});
  const auto& m = s.mesh();
  const Index f = 7;
  const Index h0 = m.face_halfedge(f);
  const Index hs[3] = {h0, m.next(h0), m.prev(h0)};
  for (Mode mode : {Mode::kExact, Mode::kFast}) {
    geodesic::Options o;
    o.mode = mode;
    o.exact_values = false;  // certified bounds suffice here
    geodesic::GeodesicSolver solver(s);
    auto same = [&](const SurfacePoint& a, const SurfacePoint& b, const std::string& what) {
      auto da = solver.solve({a}, o), db = solver.solve({b}, o);
      for (Index v = 0; v < m.num_vertices(); ++v) {
        ASSERT_TRUE(std::isfinite(da.value[static_cast<size_t>(v)])) << what << " v" << v;
        // The same distance: the certified bounds overlap (and the values agree).
        EXPECT_LE(da.lower[static_cast<size_t>(v)], db.upper[static_cast<size_t>(v)] + 1e-12) << what << " v" << v;
        EXPECT_LE(db.lower[static_cast<size_t>(v)], da.upper[static_cast<size_t>(v)] + 1e-12) << what << " v" << v;
      }
    };
    for (int k = 0; k < 3; ++k) {
      std::array<Rational, 3> corner{0, 0, 0};
      corner[static_cast<size_t>(k)] = 1;
      const Index v = m.origin(hs[k]);
      same(SurfacePoint::in_face(f, corner), SurfacePoint::vertex(v), "corner " + std::to_string(k));
      const Index e = m.edge(hs[k]);
      same(SurfacePoint::on_edge(e, hs[k] == mesh::HalfedgeMesh::halfedge(e) ? Rational(0) : Rational(1)), SurfacePoint::vertex(v),
           "edge end " + std::to_string(k));
      // the side from corner k to corner k+1, a quarter of the way
      std::array<Rational, 3> side{0, 0, 0};
      side[static_cast<size_t>(k)] = Rational(3, 4);
      side[static_cast<size_t>((k + 1) % 3)] = Rational(1, 4);
      const Rational t = hs[k] == mesh::HalfedgeMesh::halfedge(e) ? Rational(1, 4) : Rational(3, 4);
      same(SurfacePoint::in_face(f, side), SurfacePoint::on_edge(e, t), "side " + std::to_string(k));
    }
    // A query at a corner is answered by the vertex.
    geodesic::Options q = o;
    std::array<Rational, 3> corner{0, 1, 0};
    q.query_points = {SurfacePoint::in_face(f, corner)};
    auto d = solver.solve({SurfacePoint::vertex(0)}, q);
    ASSERT_EQ(d.query_paths.size(), 1u);
    EXPECT_NEAR(d.query_paths[0].length_value, d.value[static_cast<size_t>(m.origin(hs[1]))], 1e-12);
  }
}

// Midpoint subdivision puts vertices on straight lines through saddles:
// window ends run exactly through vertices and many comparisons are true
// ties, decided structurally (an end's ray through its anchor vertex,
// distance records compared with their common history cancelled). A
// subdivided genus-2 torus of unit cubes: the filtered engine must give the
// unfiltered one's distances exactly, after replaying ties.
TEST(Geodesic, SubdividedSurfaceTiesAgreeWithUnfilteredExactly) {
  const geometry::Surface cubes = surf("multi-torus", {{"genus", "2"}});
  ASSERT_TRUE(cubes.embedded());
  std::vector<geometry::Point3> X = cubes.positions();
  std::vector<std::array<Index, 3>> T;
  const auto& m = cubes.mesh();
  for (Index f = 0; f < m.num_faces(); ++f) {
    Index h = m.face_halfedge(f);
    T.push_back({m.origin(h), m.tip(h), m.tip(m.next(h))});
  }
  systole::test::midpoint_subdivide(X, T);
  systole::test::midpoint_subdivide(X, T);
  geometry::Surface s(mesh::HalfedgeMesh::from_triangles(static_cast<Index>(X.size()), T), X);
  geodesic::GeodesicSolver solver(s);
  geodesic::Options u;
  u.checks.filter = false;
  auto df = solver.solve({SurfacePoint::vertex(0)}, geodesic::Options{});
  auto du = solver.solve({SurfacePoint::vertex(0)}, u);
  EXPECT_GT(df.stats.replays, 0u);  // ties were met and replayed
  EXPECT_EQ(df.stats.undecided, 0u);
  for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
    ASSERT_TRUE(df.exact[static_cast<size_t>(v)] && du.exact[static_cast<size_t>(v)]) << v;
    EXPECT_EQ(exact::sign(*df.exact[static_cast<size_t>(v)] - *du.exact[static_cast<size_t>(v)]), 0) << v;
  }
}

// The list rules (pairwise domination, trimming at another window's end, one
// angle one split) only drop what cannot carry a shortest path: with them
// off the engine must find the same distances. Fast mode on real meshes
// (rounding only), exact mode on built-ins (certified enclosures of the
// difference at 100 bits).
TEST(Geodesic, ListPruningChangesNoDistance) {
  auto compare = [](const geometry::Surface& s, Mode mode, const std::string& what) {
    geodesic::GeodesicSolver solver(s);
    geodesic::Options on, off;
    on.mode = off.mode = mode;
    off.checks.prune = false;
    auto a = solver.solve({SurfacePoint::vertex(0)}, on);
    auto b = solver.solve({SurfacePoint::vertex(0)}, off);
    EXPECT_LE(a.stats.windows_created, b.stats.windows_created) << what;
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      double x = a.value[static_cast<size_t>(v)], y = b.value[static_cast<size_t>(v)];
      ASSERT_TRUE(std::isfinite(x) && std::isfinite(y)) << what << " vertex " << v;
      EXPECT_LE(std::fabs(x - y), 1e-12 * (1 + y)) << what << " vertex " << v;
      if (mode == Mode::kExact) {
        exact::Enclosure e = exact::enclose(*a.exact[static_cast<size_t>(v)] - *b.exact[static_cast<size_t>(v)], 100);
        EXPECT_LE(std::fabs(e.lo), 1e-25) << what << " vertex " << v;
        EXPECT_LE(std::fabs(e.hi), 1e-25) << what << " vertex " << v;
      }
    }
  };
  for (const char* name : {"fandisk.off", "elephant.off", "cheese.off", "holes.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    compare(io::to_surface(io::read_input(test::shared_mesh(name))), Mode::kFast, name);
  }
  compare(surf("multi-torus", {{"genus", "3"}}), Mode::kExact, "multi-torus");
  compare(surf("icosphere", {{"subdivisions", "2"}}), Mode::kExact, "icosphere");
  compare(surf("torus", {}), Mode::kExact, "torus of revolution");
}

// Pseudo-sources send windows only where a shortest path turning there by
// ≥ π on both sides can go (Checks::pseudo_source_sectors): every distance
// must be the same as with windows into every face, faces must be skipped
// and windows narrowed to the sector's part of their edge (else the rule is
// not running). Saddles of all kinds: the shared meshes' near-flat ones, a
// torus of revolution's, a multi-torus's, the glued octagon's single vertex
// of angle 6π (with an edge-point source, so its way in is a window), and
// reflex boundary corners (holes, two L-shapes).
TEST(Geodesic, PseudoSourceSectorsChangeNoDistance) {
  auto compare = [](const geometry::Surface& s, Mode mode, const std::vector<SurfacePoint>& src, const std::string& what,
                    const std::vector<SurfacePoint>& queries = {}, bool narrows = true) {
    geodesic::GeodesicSolver solver(s);
    geodesic::Options on, off;
    on.mode = off.mode = mode;
    on.query_points = off.query_points = queries;
    off.checks.pseudo_source_sectors = false;
    auto a = solver.solve(src, on);
    auto b = solver.solve(src, off);
    EXPECT_GT(a.stats.spawn_faces_skipped, 0u) << what;
    EXPECT_EQ(b.stats.spawn_faces_skipped, 0u) << what;
    if (narrows) {
      EXPECT_GT(a.stats.spawn_windows_narrowed, 0u) << what;
    }
    EXPECT_EQ(b.stats.spawn_windows_narrowed, 0u) << what;
    EXPECT_LE(a.stats.windows_created, b.stats.windows_created) << what;
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      const double x = a.value[static_cast<size_t>(v)], y = b.value[static_cast<size_t>(v)];
      ASSERT_TRUE(std::isfinite(x) && std::isfinite(y)) << what << " vertex " << v;
      EXPECT_LE(std::fabs(x - y), 1e-12 * (1 + y)) << what << " vertex " << v;
      if (mode == Mode::kExact) {
        EXPECT_EQ(exact::compare(*a.exact[static_cast<size_t>(v)], *b.exact[static_cast<size_t>(v)]), 0) << what << " vertex " << v;
      }
    }
    for (size_t i = 0; i < queries.size(); ++i) {
      ASSERT_TRUE(a.query_paths[i].reachable() && b.query_paths[i].reachable()) << what << " query " << i;
      EXPECT_EQ(exact::compare(a.query_paths[i].length, b.query_paths[i].length), 0) << what << " query " << i;
    }
  };
  // points all over a surface: every face's centroid and two more of its points
  auto spread = [](const geometry::Surface& s) {
    std::vector<SurfacePoint> q;
    for (Index f = 0; f < s.mesh().num_faces(); ++f)
      for (const auto& b : {std::array<Rational, 3>{Rational(1, 3), Rational(1, 3), Rational(1, 3)},
                            {Rational(7, 10), Rational(1, 5), Rational(1, 10)},
                            {Rational(1, 20), Rational(1, 4), Rational(7, 10)}})
        q.push_back(SurfacePoint::in_face(f, b));
    return q;
  };
  const std::vector<SurfacePoint> v0 = {SurfacePoint::vertex(0)};
  for (const char* name : {"fandisk.off", "cheese.off", "holes.off", "elephant-with-holes.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    const geometry::Surface s = io::to_surface(io::read_input(test::shared_mesh(name)));
    compare(s, Mode::kFast, {SurfacePoint::vertex(0), SurfacePoint::vertex(s.mesh().num_vertices() / 2)}, name);
  }
  {
    // face-point sources: their faces' saddle corners come straight from the point
    SYSTOLE_REQUIRE_SHARED("fandisk.off");
    const geometry::Surface s = io::to_surface(io::read_input(test::shared_mesh("fandisk.off")));
    std::vector<SurfacePoint> points;
    const Rational third(1, 3);
    for (Index f = 0; f < s.mesh().num_faces(); f += s.mesh().num_faces() / 40)
      points.push_back(SurfacePoint::in_face(f, {third, third, third}));
    compare(s, Mode::kFast, points, "fandisk, face points");
  }
  compare(surf("torus", {}), Mode::kExact, v0, "torus of revolution");
  for (Index f : {6, 8, 9})  // strong inner saddles at the corners of these faces
    compare(surf("torus", {}), Mode::kFast, {SurfacePoint::in_face(f, {Rational(3, 5), Rational(1, 5), Rational(1, 5)})},
            "torus of revolution, a point of face " + std::to_string(f));
  compare(surf("multi-torus", {{"genus", "3"}}), Mode::kExact, v0, "multi-torus");
  // one vertex of angle 6π (10π), reached straight from the source point or through windows
  for (const char* sides : {"8", "12"}) {
    const geometry::Surface s = surf("polygon", {{"sides", sides}});
    compare(s, Mode::kExact, {SurfacePoint::on_edge(6, Rational(1, 2))}, std::string("glued polygon ") + sides, spread(s));
    // nearest to one corner, then to another (the corners are the one vertex)
    for (const auto& b : {std::array<Rational, 3>{Rational(1, 5), Rational(3, 5), Rational(1, 5)},
                          {Rational(3, 5), Rational(1, 5), Rational(1, 5)},
                          {Rational(1, 5), Rational(1, 5), Rational(3, 5)}})
      compare(s, Mode::kExact, {SurfacePoint::in_face(1, b)}, std::string("glued polygon ") + sides + ", face point", spread(s));
  }
  auto l = io::read_off(
      "OFF\n8 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n0 2 0\n1 2 0\n"
      "4 0 1 4 3\n4 1 2 5 4\n4 3 4 7 6\n",
      "l.off");
  // (the faces beyond its reflex corner end on the boundary: no window to narrow)
  compare(io::to_surface(io::input_from_mesh(l)), Mode::kExact, {SurfacePoint::vertex(6)}, "L-shape", {}, false);
  {
    // A larger L, [0, 3]² without (1, 3]², of unit squares: from (1/5, 8/5)
    // (a point of face 6, the triangle (0, 2), (0, 1), (1, 1)) the way on
    // from the reflex corner (1, 1) starts inside a face whose far edge is
    // inside the surface (from the vertex (0, 3) it would start in one whose
    // far edge is on the boundary).
    std::string off = "OFF\n";
    std::map<std::pair<int, int>, int> id;
    std::string pts, quads;
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 3; ++i)
        if (!(i > 1 && j > 1)) {
          const int k = static_cast<int>(id.size());
          id[{i, j}] = k;
          pts += std::to_string(i) + " " + std::to_string(j) + " 0\n";
        }
    int cells = 0;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        if (i < 1 || j < 1) {
          ++cells;
          quads += "4 " + std::to_string(id[{i, j}]) + " " + std::to_string(id[{i + 1, j}]) + " " + std::to_string(id[{i + 1, j + 1}]) +
                   " " + std::to_string(id[{i, j + 1}]) + "\n";
        }
    off += std::to_string(id.size()) + " " + std::to_string(cells) + " 0\n" + pts + quads;
    const geometry::Surface big = io::to_surface(io::input_from_mesh(io::read_off(off, "big-l.off")));
    ASSERT_EQ(big.mesh().face_vertices(6), (std::array<Index, 3>{id[{0, 2}], id[{0, 1}], id[{1, 1}]}));
    compare(big, Mode::kExact, {SurfacePoint::in_face(6, {Rational(3, 5), Rational(1, 5), Rational(1, 5)})}, "larger L-shape", spread(big));
  }
}

// The term proof "a straight way equals a run of edges" (√Q = Σ√L_i, as
// Q = (Σ√L_i)²) must prove true ties only. A planar strip from P = (0,1) to
// X = (4,1) with a triangular hole whose reflex corner Q = (2, 1 + δ) sits
// just above the line; P–Q and Q–X are edges. With δ = 0 the run P→Q→X
// (Q a pseudo-source) ties the straight way exactly and the proof must take
// it; with δ = 2^-45 or 2^-60 the run is longer by about δ²/2 — far below
// the double intervals, and a turn of π − δ at Q, inside the sector's
// certification margin, so the run is offered — and the proof must fail
// (no matched tie), leaving the general test to find the straight way.
TEST(Geodesic, NearlyStraightEdgeRunsAreNotTies) {
  for (int e : {0, 45, 60}) {
    const Rational qy = e == 0 ? Rational(1) : Rational(1) + Rational(1) / Rational(mpz_class(1) << e);
    const std::string off = "OFF\n9 9 0\n2 " + Expr(qy).decimal(70) +
                            " 0\n0 0 0\n4 0 0\n4 2 0\n0 2 0\n0 1 0\n4 1 0\n1.5 1.5 0\n2.5 1.5 0\n"
                            "3 1 2 0\n3 1 0 5\n3 2 6 0\n3 5 0 7\n3 5 7 4\n3 4 7 8\n3 4 8 3\n3 3 8 6\n3 8 0 6\n";
    const geometry::Surface s = io::to_surface(io::input_from_mesh(io::read_off(off, "strip.off")));
    ASSERT_EQ(exact::compare(s.positions()[0][1], Expr(qy)), 0);              // Q read exactly
    const auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(5)});  // from P
    EXPECT_EQ(d.stats.boundary_vertices, 3u);                                 // Q and the hole's other corners
    expect_exact_vertex(d, 6, Expr(4), "P to X, straight");
    if (e == 0) {
      EXPECT_GE(d.stats.matched_ties, 1u) << "the exact tie of the run and the straight way";
    } else {
      EXPECT_EQ(d.stats.matched_ties, 0u) << "δ = 2^-" << e << ": no tie to prove";
    }
  }
}

// A zero-area face (found by fuzz_geodesic: a 1-1-2 triangle glued to a
// needle; exact mode spent seconds on its degenerate unfoldings) is refused
// by name before any propagation.
TEST(Geodesic, ZeroAreaFacesAreRefused) {
  io::Input in = io::input_from_intrinsic(io::parse_intrinsic(
      R"json({"triangles": [[0, 2, "~2"], [1, "~0", "~1"]], "lengths": ["2", "1", "sqrt(88886)"]})json", "degenerate.json"));
  geometry::Surface s = io::to_surface(in);
  try {
    geodesic::GeodesicSolver solver(s);
    FAIL() << "a zero-area face was accepted";
  } catch (const UnsupportedSurface& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 has zero area"), std::string::npos) << e.what();
  }
}

// Exact mode reports each vertex distance with a certified enclosure
// [lower, upper]: it must contain the exact distance (compared exactly) and
// be tight (relative width ≤ 2^-40) on a real mesh whose shortest paths
// cross hundreds of edges — the source images are carried as discs so that
// the double intervals do not blow up along such chains.
TEST(Geodesic, CertifiedEnclosuresContainTheExactDistance) {
  SYSTOLE_REQUIRE_SHARED("elephant.off");
  geometry::Surface s = io::load_surface(test::shared_mesh("elephant.off"));
  geodesic::GeodesicSolver solver(s);
  geodesic::Options bounds_only, with_exact;
  bounds_only.exact_values = false;
  auto b = solver.solve({SurfacePoint::vertex(0)}, bounds_only);
  auto e = solver.solve({SurfacePoint::vertex(0)}, with_exact);
  size_t checked = 0;
  for (Index v = 1; v < s.mesh().num_vertices(); ++v) {
    const size_t i = static_cast<size_t>(v);
    ASSERT_TRUE(e.exact[i]) << v;
    ASSERT_LE(b.lower[i], b.value[i]) << v;
    ASSERT_LE(b.value[i], b.upper[i]) << v;
    EXPECT_LE(b.upper[i] - b.lower[i], 0x1p-40 * b.lower[i]) << v;
    EXPECT_GE(exact::sign(*e.exact[i] - Expr(exact::rational_from_double(b.lower[i]))), 0) << v;
    EXPECT_LE(exact::sign(*e.exact[i] - Expr(exact::rational_from_double(b.upper[i]))), 0) << v;
    // and the enclosure that comes with the exact value
    EXPECT_GE(exact::sign(*e.exact[i] - Expr(exact::rational_from_double(e.lower[i]))), 0) << v;
    EXPECT_LE(exact::sign(*e.exact[i] - Expr(exact::rational_from_double(e.upper[i]))), 0) << v;
    ++checked;
  }
  EXPECT_EQ(checked + 1, static_cast<size_t>(s.mesh().num_vertices()));
}

// Squared lengths outside 2^±500 overflow the engine's double intervals:
// refused by name. The window limit stops a run with NumericLimit.
TEST(Geodesic, OutOfRangeLengthsAndTheWindowLimit) {
  auto needle = [](const std::string& long_side) {
    io::IntrinsicData d;
    d.num_edges = 3;
    d.squared_lengths = {Expr(1), exact::parse_expr(long_side), Expr(2)};
    d.triangles = {{0, 2, -3}, {1, -1, -2}};
    return io::to_surface(io::input_from_intrinsic(d));
  };
  EXPECT_THROW(geodesic::GeodesicSolver(needle("1e243")), UnsupportedSurface);
  geometry::Surface ok = needle("1e20");  // aspect ratio 1e10: fine to build
  EXPECT_NO_THROW(geodesic::GeodesicSolver{ok});
  geometry::Surface ico = surf("icosphere", {{"subdivisions", "2"}});
  geodesic::Options o;
  o.max_windows = 50;
  EXPECT_THROW(geodesic::vertex_distances(ico, {SurfacePoint::vertex(0)}, o), NumericLimit);
  o.max_windows = 0;
  auto d = geodesic::vertex_distances(ico, {SurfacePoint::vertex(0)}, o);
  EXPECT_GT(d.stats.windows_created, 50u);  // so the limit above was really reached
}
