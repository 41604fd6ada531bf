// Distances against closed forms: grids, cubes, tetrahedra, glued polygons, flat and Fibonacci tori, components, several sources, bad sources and surfaces, certified enclosures.
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

// Tests run in every number mode (exact, fast, exact unfiltered).
class GeodesicInEveryMode : public ::testing::TestWithParam<EngineMode> {};
INSTANTIATE_TEST_SUITE_P(EveryMode, GeodesicInEveryMode, ::testing::ValuesIn(kEngineModes), engine_mode_name);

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

TEST_P(GeodesicInEveryMode, FacePointSourceOnAGrid) {
  geometry::Surface s = surf("grid", {{"nx", "4"}, {"ny", "4"}});
  SurfacePoint p = SurfacePoint::in_face(5, {Rational(1, 3), Rational(1, 3), Rational(1, 3)});
  geometry::Point3 q = geometry::position(p, s);
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
    auto d = geodesic::vertex_distances(s, {p}, o);
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      double want = std::sqrt(exact::to_double(geometry::squared_distance(q, s.positions()[static_cast<size_t>(v)])));
      EXPECT_NEAR(d.value[static_cast<size_t>(v)], want, 1e-12) << v;
    }
  }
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

TEST_P(GeodesicInEveryMode, UnitCubeFacePointDistances) {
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
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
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

TEST_P(GeodesicInEveryMode, RegularTetrahedronDistances) {
  // Edge a = 2√2 (corners of a cube of side 2). Unfolding two faces into a
  // rhombus: a corner is a·2√3/3 = 4√6/3 from the opposite face's centroid,
  // two face centroids are a·√3/3 = 2√6/3 apart (as a centroid and the
  // corners of its face), and midpoints of opposite edges are a apart.
  auto m = io::read_off("OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n", "tetra.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  const Expr r6 = exact::sqrt(Expr(6));
  const std::array<Rational, 3> third{Rational(1, 3), Rational(1, 3), Rational(1, 3)};
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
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

TEST_P(GeodesicInEveryMode, GluedOctagonOneVertexOfAngle6Pi) {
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
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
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

TEST_P(GeodesicInEveryMode, OtherComponentIsUnreachable) {
  auto m = io::read_off("OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 0 0\n6 0 0\n5 1 0\n3 0 1 2\n3 3 4 5\n", "two.off");
  geometry::Surface s = io::to_surface(io::input_from_mesh(m));
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
    auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
    EXPECT_EQ(d.value[1], 1.0);
    for (Index v : {3, 4, 5}) {
      EXPECT_TRUE(std::isinf(d.value[static_cast<size_t>(v)]));
      EXPECT_EQ(d.nearest_source[static_cast<size_t>(v)], -1);
      EXPECT_EQ(d.digits(v, 5), "inf");
    }
  }
}

TEST_P(GeodesicInEveryMode, TwoMeshesSideBySide) {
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
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
    o.query_points = {SurfacePoint::in_face(s2.mesh().num_faces() - 1, {Rational(1, 3), Rational(1, 3), Rational(1, 3)})};
    o.targets = {na + 1};
    geodesic::Options single;
    single.mode = mode;
    single.checks.filter = em.filter;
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

// A point source or query given in a face but lying exactly at a corner (or
// on a side) is that vertex (or edge point): its windows must go into every
// face around it. Regression: a face point at a corner of an icosphere left
// the vertices behind that corner unreached (+inf) in both modes. (Tested on
// a torus of cubes: the icosphere's nested radicals make each exact solve
// from a point source seconds long.)
TEST_P(GeodesicInEveryMode, SourcesAtCornersAndSidesAreTheirVertexAndEdge) {
  const geometry::Surface s = surf("multi-torus", {{"genus", "1"}});
  const auto& m = s.mesh();
  const Index f = 7;
  const Index h0 = m.face_halfedge(f);
  const Index hs[3] = {h0, m.next(h0), m.prev(h0)};
  const EngineMode& em = GetParam();
  const Mode mode = em.mode;
  {
    geodesic::Options o;
    o.mode = mode;
    o.checks.filter = em.filter;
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
