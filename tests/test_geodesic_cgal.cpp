// Two independent methods must agree: our engine against CGAL's
// Surface_mesh_shortest_path (Epick), single source, every vertex.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>
#include <gtest/gtest.h>

#include "systole/exact/predicates.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"
#include "test_support.hpp"

using namespace systole;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
using SP = CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<K, CgalMesh>>;

namespace {
void agree(const std::string& name, geodesic::Mode mode) {
  std::string path = test::shared_mesh(name);
  CgalMesh cm;
  ASSERT_TRUE(CGAL::IO::read_polygon_mesh(path, cm));
  SP sp(cm);
  sp.add_source_point(*vertices(cm).begin());
  geometry::Surface s = io::load_surface(path);
  ASSERT_EQ(static_cast<size_t>(s.mesh().num_vertices()), num_vertices(cm));
  geodesic::Options o;
  o.mode = mode;
  o.exact_values = false;  // the certified enclosures' midpoints are compared; no expressions needed
  exact::reset_decision_counters();
  auto d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, o);
  // Exact mode proves its ties, none left to the probabilistic test
  // (cheese's co-circular ones need the field test with 24 radicals,
  // cylinder.off's orientation ties 31).
  if (mode != geodesic::Mode::kFast) {
    EXPECT_EQ(exact::decision_counters().probabilistic(), 0u) << name;
  }
  double worst = 0;
  mesh::Index at = -1;
  for (auto v : vertices(cm)) {
    double c = sp.shortest_distance_to_source_points(v).first;
    double ours = d.value[static_cast<size_t>(v.idx())];
    double rel = c == 0 ? std::fabs(ours) : std::fabs(ours - c) / c;
    if (rel > worst) worst = rel, at = static_cast<mesh::Index>(v.idx());
  }
  EXPECT_LT(worst, 1e-9) << name << ": worst relative difference at vertex " << at;
  ::testing::Test::RecordProperty(name + "_worst_relative_difference", std::to_string(worst));
  EXPECT_EQ(d.stats.undecided, 0u);
}
}  // namespace

TEST(GeodesicVsCgal, Fandisk) {
  SYSTOLE_REQUIRE_SHARED("fandisk.off");
  agree("fandisk.off", geodesic::Mode::kFast);
  agree("fandisk.off", geodesic::Mode::kExact);
}
TEST(GeodesicVsCgal, Elephant) {
  SYSTOLE_REQUIRE_SHARED("elephant.off");
  agree("elephant.off", geodesic::Mode::kFast);
  agree("elephant.off", geodesic::Mode::kExact);
}
TEST(GeodesicVsCgal, Camel) {
  SYSTOLE_REQUIRE_SHARED("camel.off");
  agree("camel.off", geodesic::Mode::kFast);
  agree("camel.off", geodesic::Mode::kExact);
}
TEST(GeodesicVsCgal, Cheese) {
  SYSTOLE_REQUIRE_SHARED("cheese.off");
  agree("cheese.off", geodesic::Mode::kFast);
  agree("cheese.off", geodesic::Mode::kExact);
}
// Surfaces with boundary: only reflex boundary vertices (angle > π) are
// pseudo-sources; straight and convex ones are seen past. cylinder.off's
// rim is exactly straight (its rectangles): when every rim vertex was a
// pseudo-source, its exact run made 2301 replays, 425 of them undecided and
// 153 probabilistic; now 66, and its orientation ties of faces of distinct
// radicands (past the direct tests' 10 generators) are proven in their
// multiquadratic field of up to 31 radicals (22 were left to the
// probabilistic test with 24).
TEST(GeodesicVsCgal, SurfacesWithBoundary) {
  for (const char* name : {"holes.off", "cylinder.off", "mushroom.off", "elephant-with-holes.off"}) {
    SYSTOLE_REQUIRE_SHARED(name);
    agree(name, geodesic::Mode::kFast);
    agree(name, geodesic::Mode::kExact);
  }
}
