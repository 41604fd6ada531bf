// A radius stop on a needle cone: intervals carried through its long, thin
// faces grow wide, and a distance whose interval straddles the radius is
// decided on the tight bounds it is reported with — never given beyond it.
#include <gtest/gtest.h>

#include <cmath>

#include "systole/builtin/surfaces.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"

using namespace systole;

TEST(RadiusOnNeedles, NoDistanceBeyondTheRadius) {
  // The icosahedron with vertex 0 moved to z = 5e7: a cone of height 5e7 and
  // base about 1; distances from its apex are 5e7 plus a little.
  io::Input in = builtin::make("icosphere", {{"subdivisions", "0"}}).input;
  in.mesh.positions[0][2] = exact::Rational(50000000);
  in = io::input_from_mesh(in.mesh);
  const geometry::Surface s = io::to_surface(in);
  geodesic::Options whole;
  whole.exact_values = false;
  const geodesic::DistanceField all = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, whole);
  for (double r : {50000000.6, 50000000.8507, 50000000.95, 50000001.3, 50000001.6}) {
    geodesic::Options o = whole;
    o.radius = r;
    const geodesic::DistanceField d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, o);
    for (size_t v = 0; v < d.value.size(); ++v) {
      if (std::isfinite(d.value[v])) {
        EXPECT_LE(d.lower[v], r) << "v" << v << " given beyond the radius " << r;
        EXPECT_LE(d.lower[v], all.upper[v]) << v;  // and the same distance as the whole run's
        EXPECT_LE(all.lower[v], d.upper[v]) << v;
      } else {
        EXPECT_GT(all.upper[v], r) << "v" << v << " within the radius " << r << " is missing";
      }
    }
  }
}
