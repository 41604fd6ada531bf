#include <gtest/gtest.h>

#include <limits>

#include "systole/exact/integer.hpp"

using systole::exact::Integer;

TEST(Integer, SmallArithmeticStaysSmall) {
  Integer a = 40, b = 2;
  EXPECT_EQ((a + b).to_string(), "42");
  EXPECT_TRUE((a * b).is_small());
  EXPECT_EQ((b - a).to_string(), "-38");
}

TEST(Integer, OverflowPromotesInsteadOfWrapping) {
  Integer big = std::numeric_limits<std::int64_t>::max();
  Integer s = big + Integer(1);
  EXPECT_FALSE(s.is_small());
  EXPECT_EQ(s.to_string(), "9223372036854775808");
  Integer p = big * big;
  EXPECT_EQ(p.to_mpz(), mpz_class("85070591730234615847396907784232501249"));
  // Coming back into range demotes again.
  Integer back = s - Integer(1);
  EXPECT_TRUE(back.is_small());
  EXPECT_EQ(back, big);
  Integer m = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ((-m).to_string(), "9223372036854775808");
  EXPECT_LT(m, big);
  EXPECT_GT(s, big);
}
