// The intrinsic Delaunay triangulation of a surface with boundary: faces
// with a side along an input boundary edge are laid out through the fan of
// input faces at their corner, which must stop short of the outside.
#include <gtest/gtest.h>

#include <cmath>

#include "systole/builtin/surfaces.hpp"
#include "systole/geodesic/delaunay_geodesics.hpp"
#include "systole/io/input.hpp"

using namespace systole;
using mesh::Index;

TEST(BoundaryCorners, TiltedGridDistancesOnTheIdtAreEuclidean) {
  // A grid on the plane z = s(x + y) is a flat convex rectangle: the
  // geodesic distance from the corner (0, 0, 0) is the straight distance.
  for (const auto& [nx, ny, slope] : {std::tuple{3, 3, 1.0}, std::tuple{5, 4, 0.5}}) {
    const std::string slope_text = slope == 1.0 ? "1" : "1/2";
    const geometry::Surface s =
        io::to_surface(builtin::make("grid", {{"nx", std::to_string(nx)}, {"ny", std::to_string(ny)}, {"slope", slope_text}}).input);
    geodesic::DelaunayGeodesics idt(s);
    EXPECT_GT(idt.delaunay_stats().flips, 0u);
    geodesic::Options o;
    o.exact_values = false;
    const geodesic::DistanceField d = idt.solve({geometry::SurfacePoint::vertex(0)}, o);
    for (Index v = 0; v < s.mesh().num_vertices(); ++v) {
      const double x = v % (nx + 1), y = v / (nx + 1);
      const double want = std::sqrt(x * x + y * y + slope * slope * (x + y) * (x + y));
      EXPECT_LE(d.lower[static_cast<size_t>(v)], want * (1 + 1e-15)) << v;
      EXPECT_GE(d.upper[static_cast<size_t>(v)], want * (1 - 1e-15)) << v;
    }
  }
}
