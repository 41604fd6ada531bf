// The list rules' test of one window beating another on a segment of their
// edge (src/geodesic/window_comparison.hpp), in doubles and in the engine's
// intervals (the FPU rounding upward, as the engine runs), against the
// distance functions sampled densely: "beaten" must never be said where the
// other window is shorter somewhere, and must be said for nearly every pair
// that is beaten with a margin. A wrong rule loses shortest paths only where
// two distance functions cross twice on one segment, which no surface-level
// test makes on purpose: these do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../src/geodesic/window_comparison.hpp"

namespace {
namespace d = systole::geodesic::detail;
using d::Interval;

template <class U>
d::WindowValues<U> window(double sx, double sy, double sigma) {
  return {U(sx), U(sy), U(0), U(1), U(sigma)};
}
int sign_double(double x) {
  return (x > 0) - (x < 0);
}
int sign_interval(const Interval& x) {  // as the engine's FilteredNum::sure
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  if (x.inf() == 0 && x.sup() == 0) return 0;
  return 2;
}

struct Pair {
  double ax, ay, as, bx, by, bs, ta, tb, L2;
  bool same_root;
};
bool beaten_double(const Pair& p) {
  return d::beaten_on(window<double>(p.ax, p.ay, p.as), window<double>(p.bx, p.by, p.bs), p.same_root, p.ta, p.tb, p.L2, std::sqrt(p.L2),
                      sign_double);
}
bool beaten_interval(const Pair& p) {
  d::RoundUpward up;
  const Interval L2(p.L2);
  return d::beaten_on(window<Interval>(p.ax, p.ay, p.as), window<Interval>(p.bx, p.by, p.bs), p.same_root, Interval(p.ta), Interval(p.tb),
                      L2, d::sqrt_up(L2), sign_interval);
}
// min over [ta, tb] of d_a − d_b, sampled (long double)
long double least_gap(const Pair& p, int samples = 1000) {
  long double best = INFINITY;
  for (int i = 0; i <= samples; ++i) {
    const long double t = p.ta + (p.tb - p.ta) * (long double)i / samples, x = t * p.L2, r = std::sqrt((long double)p.L2);
    const long double da = p.as + std::hypot(x - p.ax, (long double)p.ay) / r;
    const long double db = p.bs + std::hypot(x - p.bx, (long double)p.by) / r;
    best = std::min(best, da - db);
  }
  return best;
}
}  // namespace

TEST(WindowComparison, TwoCrossingsOnTheSegmentAreNotABeating) {
  // b far below (nearly flat), a just below the middle with a larger σ: a is
  // longer at both ends of [0, 1] and shorter around t = 1/2.
  const Pair p{0.5, -0.01, 9.9, 0.5, -10, 0, 0, 1, 1, false};
  ASSERT_GT(least_gap({p.ax, p.ay, p.as, p.bx, p.by, p.bs, 0, 0, 1, false}, 0), 0);  // longer at t = 0
  ASSERT_GT(least_gap({p.ax, p.ay, p.as, p.bx, p.by, p.bs, 1, 1, 1, false}, 0), 0);  // and at t = 1
  ASSERT_LT(least_gap(p), -0.05);                                                    // shorter in between
  EXPECT_FALSE(beaten_double(p));
  EXPECT_FALSE(beaten_interval(p));
  // the same a with σ = 10.5 is longer throughout: beaten
  const Pair q{0.5, -0.01, 10.5, 0.5, -10, 0, 0, 1, 1, false};
  ASSERT_GT(least_gap(q), 0.4);
  EXPECT_TRUE(beaten_double(q));
  EXPECT_TRUE(beaten_interval(q));
}

TEST(WindowComparison, RandomPairsAgreeWithTheSampledDistances) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int beaten_with_margin = 0, said_beaten_with_margin[2] = {0, 0}, crossing = 0;
  for (int k = 0; k < 10000; ++k) {
    Pair p;
    p.L2 = 0.25 + 4 * u(rng);
    const double len = std::sqrt(p.L2);
    // images below the axis, near and far; σ's so that the two are close
    p.ax = (u(rng) * 3 - 1) * p.L2, p.ay = -p.L2 * std::pow(10, -3 + 4 * u(rng));
    p.bx = (u(rng) * 3 - 1) * p.L2, p.by = -p.L2 * std::pow(10, -3 + 4 * u(rng));
    p.same_root = k % 5 == 0;
    p.bs = 2 * u(rng);
    const double ra = std::hypot(0.5 * p.L2 - p.ax, p.ay) / len, rb = std::hypot(0.5 * p.L2 - p.bx, p.by) / len;
    p.as = p.same_root ? p.bs : std::max(0.0, p.bs + rb - ra + 0.3 * (u(rng) - 0.3));
    p.ta = u(rng), p.tb = u(rng);
    if (p.ta > p.tb) std::swap(p.ta, p.tb);
    const long double gap = least_gap(p);
    const bool bd = beaten_double(p), bi = beaten_interval(p);
    // never "beaten" where a is shorter somewhere (beyond the sampling's error)
    if (gap < -1e-9) {
      ++crossing;
      EXPECT_FALSE(bd) << "double, pair " << k;
      EXPECT_FALSE(bi) << "interval, pair " << k;
    }
    if (gap > 1e-6) {
      ++beaten_with_margin;
      said_beaten_with_margin[0] += bd;
      said_beaten_with_margin[1] += bi;
    }
  }
  // both kinds occur, and the test is complete where the margin is clear
  EXPECT_GT(crossing, 1000);
  EXPECT_GT(beaten_with_margin, 1000);
  EXPECT_GE(said_beaten_with_margin[0], beaten_with_margin * 99 / 100);
  EXPECT_GE(said_beaten_with_margin[1], beaten_with_margin * 99 / 100);
}
