// Distances on the intrinsic Delaunay triangulation are those of the input:
// the same metric, other triangles.
#include <gtest/gtest.h>

#include "systole/builtin/surfaces.hpp"
#include "systole/geodesic/delaunay_geodesics.hpp"
#include "systole/io/input.hpp"

using namespace systole;

TEST(DelaunayGeodesics, FreeFunctionGivesTheInputsDistances) {
  // A grid on a steep slope (its iDT flips 9 of its 33 edges) and a coarse
  // torus of revolution (16 of 96).
  for (const char* spec : {"grid", "torus"}) {
    const builtin::Params p = std::string(spec) == "grid" ? builtin::Params{{"nx", "3"}, {"ny", "3"}, {"slope", "2"}}
                                                          : builtin::Params{{"around", "8"}, {"tube", "4"}};
    const geometry::Surface s = io::to_surface(builtin::make(spec, p).input);
    geodesic::Options o;
    o.exact_values = false;
    const std::vector<geometry::SurfacePoint> source{geometry::SurfacePoint::vertex(0)};
    const geodesic::DistanceField on_input = geodesic::vertex_distances(s, source, o);
    const geodesic::DistanceField on_idt = geodesic::delaunay_vertex_distances(s, source, o);
    EXPECT_GT(geodesic::DelaunayGeodesics(s).delaunay_stats().flips, 0u) << spec;
    ASSERT_EQ(on_idt.value.size(), on_input.value.size());
    for (size_t v = 0; v < on_input.value.size(); ++v) {
      EXPECT_LE(on_idt.lower[v], on_input.upper[v]) << spec << " v" << v;
      EXPECT_LE(on_input.lower[v], on_idt.upper[v]) << spec << " v" << v;
    }
  }
}
