// Options::digits (ball replays, exact expressions where balls fall short)
// prints the same correct digits as the exact expressions themselves.
#include <gtest/gtest.h>

#include "systole/builtin/surfaces.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/io/input.hpp"

using namespace systole;
using mesh::Index;

TEST(Digits, BallReplaysPrintWhatExactValuesPrint) {
  for (const auto& [kind, params] : std::vector<std::pair<std::string, builtin::Params>>{
           {"torus", {}}, {"icosphere", {{"subdivisions", "2"}}}, {"grid", {{"nx", "5"}, {"ny", "3"}, {"slope", "1/3"}}}}) {
    const geometry::Surface s = io::to_surface(builtin::make(kind, params).input);
    geodesic::Options exact;
    const auto reference = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(1)}, exact);
    // 17 and 40 digits come from 192-bit balls; 70 need more than they hold.
    for (int n : {17, 40, 70}) {
      geodesic::Options cheap;
      cheap.exact_values = false;
      cheap.digits = n;
      const auto d = geodesic::vertex_distances(s, {geometry::SurfacePoint::vertex(1)}, cheap);
      ASSERT_TRUE(d.exact.empty());
      ASSERT_EQ(d.digit_text.size(), reference.value.size());
      for (Index v = 0; v < static_cast<Index>(d.value.size()); ++v) EXPECT_EQ(d.digits(v, n), reference.digits(v, n)) << kind << " v" << v;
    }
  }
}
