// A radius stop on a needle cone: intervals carried through its long, thin
// faces grow wide, and a distance whose interval straddles the radius is
// decided on the tight bounds it is reported with — never given beyond it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_support.hpp"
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

TEST(RadiusOnNeedles, ExactValuesNeverReportAGivenDistanceBeyondTheRadius) {
  // With Options::exact_values the reported enclosures are the exact
  // values' (tighter than the balls the stop may decide on): a distance
  // given at a radius equal to a vertex's own double distance must not be
  // surely beyond it. A mutated intrinsic needle cone, found by fuzz_geodesic.
  const std::string json =
      R"J({"triangles":[["0","1","~2"],["3","~4","~0"],["2","5","~6"],["6","~7","~8"],["8","9","~3"],["10","~11","~1"],["4","~12","~13"],["13","14","~10"],["15","16","~5"],["11","~17","~15"],["12","18","~19"],["20","~21","~14"],["19","~22","~20"],["23","~24","~16"],["17","21","~25"],["25","26","~23"],["7","24","~27"],["28","~18","~9"],["27","29","~28"],["22","~29","~26"]],"squared_lengths":["781250200000000002808475683070118080/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","782072452044875404079010208758274139/781250000000000000000000000000","781250298410946289144682380057348289/781250000000000000000000000000","431864378515657850036436272889/390625000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","195645142645343758996715061298636757/195312500000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","782072452044875404079010208758274139/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","431864378515657850036436272889/390625000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000004000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","431864378515657850036436272889/390625000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","431864378515657850036436272889/390625000000000000000000000000","863728757031315842552379349.39/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","863728757031315842552379349539/781250000000000000000000000000","431864378515657850036436272889/390625000000000000000000000000","31584842552379349539/78125000009/781250000000000000000000000000"]})J";
  const std::filesystem::path f = systole::test::temp_dir("radius-needle") / "cone.json";
  std::ofstream(f) << json;
  const geometry::Surface s = io::load_surface(f.string());
  const geodesic::DistanceField all = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)});
  for (double r : all.value) {
    geodesic::Options o;
    o.radius = r;
    const geodesic::DistanceField d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(0)}, o);
    for (size_t v = 0; v < d.value.size(); ++v)
      if (std::isfinite(d.value[v])) {
        EXPECT_LE(d.lower[v], r) << "v" << v << " given beyond the radius " << r;
      }
  }
}
