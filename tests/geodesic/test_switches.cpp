// The cross-check switches (geodesic::Checks) change no distance.
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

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

// Each cross-check switch, turned off alone, changes no exact distance on
// built-in surfaces with saddles, one vertex of angle 6π, boundary and ties
// by symmetry (the tests above check what each switch does besides).
struct CheckSwitch {
  const char* name;
  bool geodesic::Checks::*flag;
};
const CheckSwitch kCheckSwitches[] = {{"Prune", &geodesic::Checks::prune},
                                      {"DirectTies", &geodesic::Checks::direct_ties},
                                      {"MatchedTies", &geodesic::Checks::matched_ties},
                                      {"PseudoSourceSectors", &geodesic::Checks::pseudo_source_sectors},
                                      {"Filter", &geodesic::Checks::filter}};
class EveryCheckOff : public ::testing::TestWithParam<CheckSwitch> {};
INSTANTIATE_TEST_SUITE_P(EverySwitch, EveryCheckOff, ::testing::ValuesIn(kCheckSwitches),
                         [](const ::testing::TestParamInfo<CheckSwitch>& i) { return std::string(i.param.name); });

TEST_P(EveryCheckOff, ChangesNoExactDistance) {
  struct Case {
    const char* what;
    geometry::Surface s;
    SurfacePoint source;
  };
  std::vector<Case> cases;
  cases.push_back({"sloped grid", surf("grid", {{"nx", "4"}, {"ny", "3"}, {"slope", "1/2"}}), SurfacePoint::vertex(0)});
  cases.push_back({"genus-2 cube surface", surf("multi-torus", {{"genus", "2"}}), SurfacePoint::vertex(0)});
  cases.push_back({"icosphere", surf("icosphere"), SurfacePoint::vertex(3)});
  cases.push_back({"glued octagon", surf("polygon"), SurfacePoint::on_edge(6, Rational(1, 2))});
  cases.push_back({"torus of revolution", surf("torus", {{"around", "12"}, {"tube", "6"}}), SurfacePoint::vertex(0)});
  for (const Case& c : cases) {
    const geodesic::GeodesicSolver solver(c.s);
    geodesic::Options on, off;
    on.exact_values = off.exact_values = true;
    off.checks.*(GetParam().flag) = false;
    const geodesic::DistanceField a = solver.solve({c.source}, on), b = solver.solve({c.source}, off);
    EXPECT_EQ(a.stats.undecided, 0u) << c.what;
    for (Index v = 0; v < c.s.mesh().num_vertices(); ++v) {
      ASSERT_TRUE(a.exact[static_cast<size_t>(v)] && b.exact[static_cast<size_t>(v)]) << c.what << " vertex " << v;
      const Expr diff = *a.exact[static_cast<size_t>(v)] - *b.exact[static_cast<size_t>(v)];
      try {
        EXPECT_EQ(exact::sign(diff), 0) << c.what << " vertex " << v;
      } catch (const NumericLimit&) {  // a tie no test settles: a certified |difference| below 1e-300
        const exact::Enclosure e = exact::enclose(diff, 80);
        EXPECT_LE(e.hi - e.lo, 1e-300) << c.what << " vertex " << v;
        EXPECT_LE(e.lo, 0.0);
        EXPECT_GE(e.hi, 0.0);
      }
    }
  }
}
