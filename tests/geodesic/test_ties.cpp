// Ties: near ties doubles get wrong, ties proven directly, from their terms, along lines of reflex corners, mirror ties.
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

TEST(Geodesic, NearTieThatDoublesGetWrong) {
  // A 1 x 1e-20 sliver of difference: two routes around a long thin strip
  // differ by less than double precision can see; exact mode orders them.
  // Grid 3 x 1 with the middle top vertex raised by 1e-20: the flat route and
  // the route over the bump differ in the 41st digit.
  geometry::Surface s = surface_from_off(
      "OFF\n8 6 0\n0 0 0\n1 0 0\n2 0 0\n3 0 0\n0 1 0\n1 1 1e-20\n2 1 0\n3 1 0\n"
      "3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n",
      "bump.off");
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(4)});
  // d(4, 7): the straight line y = 1 runs over the bump vertex 5 and vertex 6.
  // Exactly: 1 + √(1 + 1e-40) + 1 > 3.
  Expr d47 = *d.exact[7];
  EXPECT_EQ(exact::compare(d47, Expr(3)), 1);
  EXPECT_EQ(d.value[7], 3.0);  // as a double it is indistinguishable from 3
  exact::Decision dec = exact::decide_compare(d47, Expr(3));
  EXPECT_NE(dec.method, exact::Method::kInterval);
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
