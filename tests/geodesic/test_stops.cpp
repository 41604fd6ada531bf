// Early stops (radius, targets) give only final distances; progress is reported.
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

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

class RadiusStop : public ::testing::TestWithParam<EngineMode> {};

TEST_P(RadiusStop, GivesExactlyTheVerticesWithin) {
  // The planar 6×6 grid from a corner, radius 2: exactly the six vertices
  // (0,0), (1,0), (2,0), (0,1), (1,1), (0,2) (the unfiltered exact mode
  // bounds the work left from its expressions' enclosures).
  geometry::Surface s = surf("grid", {{"nx", "6"}, {"ny", "6"}});
  geodesic::Options o = options_for(GetParam());
  o.radius = 2;
  auto d = geodesic::vertex_distances(s, {SurfacePoint::vertex(0)}, o);
  std::vector<Index> given;
  for (Index v = 0; v < s.mesh().num_vertices(); ++v)
    if (std::isfinite(d.value[static_cast<size_t>(v)])) given.push_back(v);
  EXPECT_EQ(given, (std::vector<Index>{0, 1, 2, 7, 8, 14}));
  EXPECT_DOUBLE_EQ(d.value[8], std::sqrt(2.0));
}
INSTANTIATE_TEST_SUITE_P(EveryMode, RadiusStop, ::testing::ValuesIn(kEngineModes), engine_mode_name);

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
