// Ties whose nested roots are roots of squares the graph spells out — the
// distance √(x² + y²) to a point whose y is exactly zero, √(x·x) — are
// proven exactly, however many such roots they hold. (The modular test,
// whose root of a square need not be the positive one, would take them for
// non-zero and leave them undecided.)
#include <gtest/gtest.h>

#include "systole/exact/expr.hpp"
#include "systole/exact/predicates.hpp"

using systole::exact::Expr;
using systole::exact::Method;

namespace {
Expr root(long k) {
  return systole::exact::sqrt(Expr(k));
}
}  // namespace

TEST(SquareRadicands, ManyRootsOfSquaresAreProvenZero) {
  // b = √2·√3 − √6 is zero but not folded; a_k > 0 and a_k < 0 alike.
  const Expr b = root(2) * root(3) - root(6);
  Expr x(0);
  for (long k = 1; k <= 6; ++k) {
    const Expr a = (k % 2 ? Expr(1) : Expr(-1)) * (root(k + 6) + Expr(k));
    const Expr magnitude = k % 2 ? a : -a;
    if (k % 3 == 0)
      x = x + systole::exact::sqrt(a * a) - magnitude;
    else if (k % 3 == 1)
      x = x + systole::exact::sqrt(a * a + b * b) - magnitude;
    else
      x = x + systole::exact::sqrt((b * b + a * a) / Expr(5)) - magnitude / root(5);
  }
  systole::exact::reset_decision_counters();
  const auto d = systole::exact::decide_sign(x);
  EXPECT_EQ(d.sign, 0);
  EXPECT_FALSE(d.probabilistic());
  EXPECT_EQ(d.method, Method::kTower);
  EXPECT_EQ(systole::exact::decision_counters().probabilistic(), 0u);
}

TEST(SquareRadicands, ANonZeroValueStaysNonZero) {
  const Expr b = root(2) * root(3) - root(6);
  const Expr a = root(7) + Expr(1);
  // √(a² + b²) − a + 2^-40: not a tie.
  const Expr x = systole::exact::sqrt(a * a + b * b) - a + Expr(1) / Expr(1099511627776L);
  EXPECT_EQ(systole::exact::decide_sign(x).sign, 1);
  // √(a² + c²) with c ≠ 0 is no root of a square: a − √(a² + c²) < 0.
  const Expr c = root(2) * root(3) - root(5);
  EXPECT_EQ(systole::exact::decide_sign(a - systole::exact::sqrt(a * a + c * c)).sign, -1);
}
