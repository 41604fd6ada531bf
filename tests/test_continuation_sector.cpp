// The angle bookkeeping of the pseudo-source sectors
// (src/geodesic/continuation_sector.hpp): which corners and edges at a
// vertex meet the directions at least π from the way in. Against closed
// cases, and against the directions sampled densely on random saddles and
// reflex boundary vertices: every corner or edge that holds an allowed
// direction must be kept (else shortest paths are lost), and those that
// miss the sector by a margin must be left out (else the rule does nothing);
// within a corner, the allowed directions must lie within its bounds
// (sector_in_corner), and those outside the bounds by a margin must not be
// allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../src/geodesic/continuation_sector.hpp"

namespace {
namespace d = systole::geodesic::detail;
constexpr double kDeg = M_PI / 180;

struct Result {
  std::vector<char> face, edge;
  std::vector<d::CornerDirections> dirs;  // by corner (sector_in_corner)
};
// the engine's widening: angle bounds ±1e-12
Result run(const std::vector<double>& angles, std::size_t j, double beta, bool boundary) {
  std::vector<double> hi;
  for (double a : angles) hi.push_back(a + 1e-12);
  Result r;
  std::vector<double> s1, s2;
  d::continuation_sector(hi, j, beta - 1e-12, beta + 1e-12, boundary, r.face, r.edge, s1, s2);
  for (std::size_t c = 0; c < angles.size(); ++c) r.dirs.push_back(d::sector_in_corner(c, j, boundary, s1, s2));
  return r;
}
std::vector<char> chars(std::initializer_list<int> v) {
  return std::vector<char>(v.begin(), v.end());
}
}  // namespace

TEST(ContinuationSector, ClosedCases) {
  // A saddle of six 61° corners (366°), the way in along edge 0: directions
  // 180°–186° from it, in corners 2 ([122°, 183°]) and 3 ([183°, 244°]), and
  // edge 3 (at 183°).
  Result a = run(std::vector<double>(6, 61 * kDeg), 0, 0, false);
  EXPECT_EQ(a.face, chars({0, 0, 1, 1, 0, 0}));
  EXPECT_EQ(a.edge, chars({0, 0, 0, 1, 0, 0}));
  // within them: 58°–61° of corner 2, 0°–3° of corner 3
  EXPECT_NEAR(a.dirs[2].lo, 58 * kDeg, 1e-11);
  EXPECT_NEAR(a.dirs[2].hi, 64 * kDeg, 1e-11);  // (past the corner's end: the edge bounds it)
  EXPECT_EQ(a.dirs[3].lo, 0);
  EXPECT_NEAR(a.dirs[3].hi, 3 * kDeg, 1e-11);
  // A nearly flat saddle (six corners of 60° + 10⁻⁹), the way in 10° into
  // corner 0: the sliver around 190°, inside corner 3 alone; no edge.
  Result b = run(std::vector<double>(6, 60 * kDeg + 1e-9), 0, 10 * kDeg, false);
  EXPECT_EQ(b.face, chars({0, 0, 0, 1, 0, 0}));
  EXPECT_EQ(b.edge, chars({0, 0, 0, 0, 0, 0}));
  // A reflex boundary corner of three 80° corners (240°), the way in at 30°:
  // directions 210°–240°, in corner 2, and the last boundary edge (240°).
  Result c = run(std::vector<double>(3, 80 * kDeg), 0, 30 * kDeg, true);
  EXPECT_EQ(c.face, chars({0, 0, 1}));
  EXPECT_EQ(c.edge, chars({0, 0, 0, 1}));
  // from 50° into corner 2 to its end (no bound behind: the boundary)
  EXPECT_NEAR(c.dirs[2].lo, 50 * kDeg, 1e-11);
  EXPECT_EQ(c.dirs[2].hi, HUGE_VAL);
  // The same corner, the way in at 200° (in corner 2): directions 0°–20°,
  // corner 0 and the first boundary edge.
  Result e = run(std::vector<double>(3, 80 * kDeg), 2, 40 * kDeg, true);
  EXPECT_EQ(e.face, chars({1, 0, 0}));
  EXPECT_EQ(e.edge, chars({1, 0, 0, 0}));
  EXPECT_EQ(e.dirs[0].lo, 0);
  EXPECT_NEAR(e.dirs[0].hi, 20 * kDeg, 1e-11);
  // the way in's own corner gets no bound
  EXPECT_EQ(e.dirs[2].lo, 0);
  EXPECT_EQ(e.dirs[2].hi, HUGE_VAL);
  // Exactly π: a 4-corner saddle of 90°, 90°, 100°, 90° (370°), the way in
  // along edge 0: the sector [180°, 190°] starts exactly at edge 2, which is
  // kept, with both corners next to it.
  Result f = run({90 * kDeg, 90 * kDeg, 100 * kDeg, 90 * kDeg}, 0, 0, false);
  EXPECT_EQ(f.face, chars({0, 1, 1, 0}));
  EXPECT_EQ(f.edge, chars({0, 0, 1, 0}));
}

TEST(ContinuationSector, RandomVerticesAgreeWithSampledDirections) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int kept = 0, dropped = 0, inside = 0, outside = 0;
  for (int k = 0; k < 3000; ++k) {
    const bool boundary = k % 3 == 0;
    const std::size_t m = 3 + rng() % 7;
    // corner angles below π; a saddle's sum above 2π, a reflex corner's above π
    std::vector<double> a(m);
    double sum = 0;
    for (double& x : a) sum += (x = 0.05 + u(rng));
    const double target = boundary ? M_PI * (1 + u(rng) * 0.9 * (m - 1) / m) : 2 * M_PI + u(rng) * (m * M_PI * 0.95 - 2 * M_PI);
    bool ok = true;
    for (double& x : a) ok = ok && (x *= target / sum) < M_PI * 0.999;
    if (!ok || (!boundary && target <= 2 * M_PI)) continue;
    std::vector<double> start(m + 1, 0);
    for (std::size_t c = 0; c < m; ++c) start[c + 1] = start[c] + a[c];
    const double theta = start[m];
    const std::size_t j = rng() % m;
    const double beta = u(rng) * a[j];
    const double x = start[j] + beta;
    // the margin by which direction ψ is allowed (> 0) or not (< 0)
    auto margin = [&](double psi) {
      if (boundary) return std::fabs(psi - x) - M_PI;
      const double ahead = std::fmod(psi - x + 2 * theta, theta), behind = theta - ahead;
      return std::min(ahead, behind) - M_PI;
    };
    const Result r = run(a, j, beta, boundary);
    for (std::size_t c = 0; c < m; ++c) {
      double best = -1e300;
      for (int s = 0; s <= 400; ++s) {
        const double phi = a[c] * s / 400, g = margin(start[c] + phi);
        best = std::max(best, g);
        // an allowed direction lies within the corner's bounds; outside
        // them by 10⁻⁶, none is (the way in's own corner has no bounds)
        if (g >= 0) {
          EXPECT_GE(phi, r.dirs[c].lo) << "corner " << c << " (vertex " << k << ")";
          EXPECT_LE(phi, r.dirs[c].hi) << "corner " << c << " (vertex " << k << ")";
          ++inside;
        } else if (c != j && (phi < r.dirs[c].lo - 1e-6 || phi > r.dirs[c].hi + 1e-6)) {
          ++outside;
        } else if (c != j && g < -1e-6) {
          ADD_FAILURE() << "corner " << c << " at " << phi << " misses the sector by " << -g << " within its bounds (vertex " << k << ")";
        }
      }
      if (best > 1e-9) {
        EXPECT_TRUE(r.face[c]) << "corner " << c << " holds an allowed direction (vertex " << k << ")";
        ++kept;
      }
      if (best < -1e-6) {
        EXPECT_FALSE(r.face[c]) << "corner " << c << " misses the sector (vertex " << k << ")";
        ++dropped;
      }
    }
    for (std::size_t e = 0; e < r.edge.size(); ++e) {
      const double g = margin(start[e]);
      if (g > 1e-9) {
        EXPECT_TRUE(r.edge[e]) << "edge " << e << " (vertex " << k << ")";
      }
      if (g < -1e-9) {
        EXPECT_FALSE(r.edge[e]) << "edge " << e << " (vertex " << k << ")";
      }
    }
  }
  EXPECT_GT(kept, 1000);
  EXPECT_GT(dropped, 1000);
  EXPECT_GT(inside, 10000);
  EXPECT_GT(outside, 100000);
}
