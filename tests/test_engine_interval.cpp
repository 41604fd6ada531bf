// The geodesic engine's sign-aware interval helpers (src/geodesic/
// engine_interval.hpp) against exact rational arithmetic: every enclosure,
// computed with the FPU rounding upward as the engine does, must contain the
// exact value at every corner of its operands' boxes (and at 0 where a
// square's operand straddles it), and be tight for point operands.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "../src/geodesic/engine_interval.hpp"
#include "systole/exact/rational.hpp"

namespace {
using systole::exact::Rational;
using systole::geodesic::detail::Interval;
namespace d = systole::geodesic::detail;

Rational Q(double x) {
  return Rational(x);
}  // exact: a double is a dyadic rational
bool contains(const Interval& r, const Rational& v) {
  return Q(r.inf()) <= v && v <= Q(r.sup());
}
// lo² ≤ v ≤ hi²: the interval r encloses √v
bool encloses_root(const Interval& r, const Rational& v) {
  return r.inf() >= 0 && Q(r.inf()) * Q(r.inf()) <= v && v <= Q(r.sup()) * Q(r.sup());
}
// Points of [x] where x² has its extremes.
std::vector<double> square_extremes(const Interval& x) {
  std::vector<double> t{x.inf(), x.sup()};
  if (x.inf() < 0 && x.sup() > 0) t.push_back(0);
  return t;
}

struct Samples {
  std::mt19937_64 rng{20261214};
  // An interval of random sign, magnitude 2^-60..2^60 and relative width up
  // to 1e-3 (a point one time in four).
  Interval any() {
    std::uniform_real_distribution<double> u(-1, 1), e(-60, 60), w(0, 1e-3);
    const double m = u(rng) * std::exp2(e(rng));
    if (rng() % 4 == 0) return Interval(m);
    const double width = std::fabs(m) * w(rng) + (rng() % 8 == 0 ? std::fabs(m) : 0);  // some straddle 0
    return Interval(m - width, m + width);
  }
  Interval positive() {
    Interval x = any();
    return x.inf() > 0 ? x : x.sup() < 0 ? -x : Interval(std::fabs(x.sup()) + 1, std::fabs(x.sup()) + 2);
  }
};

TEST(EngineInterval, SignAwareOperationsEncloseTheExactValues) {
  Samples s;
  for (int i = 0; i < 20000; ++i) {
    const Interval a = s.any(), b = s.positive(), c = s.positive(), x = s.any();
    Interval sq, quot, prod, mixed, scaled;
    {
      d::RoundUpward up;
      sq = d::square(x);
      quot = d::over_positive(a, b);
      prod = d::times_by_positive(b, c);
      mixed = d::times_by_positive(a, b);
      scaled = d::scale(a.inf(), x);
    }
    for (double p : {a.inf(), a.sup()})
      for (double q : {b.inf(), b.sup()}) ASSERT_TRUE(contains(mixed, Q(p) * Q(q))) << p << " * " << q;
    for (double t : square_extremes(x)) ASSERT_TRUE(contains(sq, Q(t) * Q(t))) << "square of " << t;
    for (double p : {a.inf(), a.sup()})
      for (double q : {b.inf(), b.sup()}) ASSERT_TRUE(contains(quot, Q(p) / Q(q))) << p << " / " << q;
    for (double p : {b.inf(), b.sup()})
      for (double q : {c.inf(), c.sup()}) ASSERT_TRUE(contains(prod, Q(p) * Q(q))) << p << " * " << q;
    for (double t : {x.inf(), x.sup()}) ASSERT_TRUE(contains(scaled, Q(a.inf()) * Q(t)));
  }
}

TEST(EngineInterval, RootsAndFrameLengthsEncloseTheExactValues) {
  Samples s;
  for (int i = 0; i < 20000; ++i) {
    const Interval dx = s.any(), dy = s.any(), L2 = s.positive(), r = s.positive();
    Interval len, root;
    {
      d::RoundUpward up;
      len = d::length_over(dx, dy, L2);
      root = d::sqrt_up(r);
    }
    ASSERT_TRUE(encloses_root(root, Q(r.inf())) && encloses_root(root, Q(r.sup())));
    for (double u : square_extremes(dx))
      for (double v : square_extremes(dy))
        for (double l : {L2.inf(), L2.sup()})
          ASSERT_TRUE(encloses_root(len, (Q(u) * Q(u) + Q(v) * Q(v)) / Q(l)))
              << "dx " << u << " dy " << v << " L2 " << l << ": [" << len.inf() << ", " << len.sup() << "]";
  }
}

TEST(EngineInterval, PointOperandsGiveTightEnclosures) {
  // A few ulps wide: a helper that returned [0, ∞) would pass the tests above.
  Interval len, quot, sq;
  {
    d::RoundUpward up;
    len = d::length_over(Interval(3), Interval(-4), Interval(25));  // √((9 + 16)/25) = 1
    quot = d::over_positive(Interval(1), Interval(3));
    sq = d::square(Interval(-0.1));
  }
  EXPECT_LE(len.inf(), 1.0);
  EXPECT_GE(len.sup(), 1.0);
  EXPECT_LT(len.sup() - len.inf(), 1e-15);
  EXPECT_LT(quot.sup() - quot.inf(), 1e-16);
  EXPECT_LT(sq.sup() - sq.inf(), 1e-17);
  EXPECT_TRUE(contains(quot, Rational(1, 3)));
  EXPECT_TRUE(contains(sq, Q(-0.1) * Q(-0.1)));
}
}  // namespace
