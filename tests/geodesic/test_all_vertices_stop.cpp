// A run without targets or query points stops once every vertex the sources
// can reach is certified final, not when the front dies out.
#include <gtest/gtest.h>

#include "../support/geodesic_cases.hpp"
#include "systole/builtin/surfaces.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"

using namespace systole;
using namespace systole::test::geodesic_cases;

class OneVertexTorus : public ::testing::TestWithParam<EngineMode> {};

TEST_P(OneVertexTorus, EndsAtOnce) {
  // T(40): aspect ratio ~1e16; its only vertex is the source, final at once.
  // Without the stop, a run goes on for minutes (a shortest path crosses an
  // edge about as often as the aspect ratio).
  const geometry::Surface s = io::to_surface(builtin::make("fibonacci-torus", {{"n", "40"}}).input);
  geodesic::Options o = options_for(GetParam());
  o.max_windows = 1000;  // would throw NumericLimit if the stop were missed
  const geodesic::DistanceField d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, o);
  ASSERT_EQ(d.value.size(), 1u);
  EXPECT_EQ(d.value[0], 0.0);
  EXPECT_EQ(d.nearest_source[0], 0);
}
INSTANTIATE_TEST_SUITE_P(EveryMode, OneVertexTorus, ::testing::ValuesIn(kEngineModes), engine_mode_name);

TEST(AllVerticesStop, DistancesAreThoseOfTheWholeFront) {
  // A query point needs the whole front; the vertex distances of that run
  // are the reference for the early-stopped one.
  const geometry::Surface s = io::to_surface(builtin::make("torus", {}).input);
  geodesic::Options early;
  early.exact_values = false;
  geodesic::Options whole = early;
  whole.query_points = {geometry::SurfacePoint::vertex(7)};
  const auto a = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, early);
  const auto b = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, whole);
  ASSERT_EQ(a.value.size(), b.value.size());
  for (size_t v = 0; v < a.value.size(); ++v) {
    // both certified: the enclosures must overlap, and the labels agree
    EXPECT_LE(a.lower[v], b.upper[v]) << v;
    EXPECT_LE(b.lower[v], a.upper[v]) << v;
    EXPECT_EQ(a.nearest_source[v], b.nearest_source[v]) << v;
  }
  EXPECT_LE(a.stats.windows_created, b.stats.windows_created);
}
