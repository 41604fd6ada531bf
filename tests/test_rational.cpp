#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "systole/errors.hpp"
#include "systole/exact/rational.hpp"

using namespace systole::exact;

TEST(Rational, DecimalsAreExact) {
  EXPECT_EQ(*parse_rational("0.1"), Rational(1, 10));
  EXPECT_EQ(*parse_rational("-2.50"), Rational(-5, 2));
  EXPECT_EQ(*parse_rational("1e-3"), Rational(1, 1000));
  EXPECT_EQ(*parse_rational(".5"), Rational(1, 2));
  EXPECT_EQ(*parse_rational("3/6"), Rational(1, 2));
  Rational big = *parse_rational("1e300");
  EXPECT_EQ(big.get_num().get_str().size(), 301u);
  Rational tiny = *parse_rational("1E-300");
  EXPECT_EQ(tiny * big, Rational(1));
}

TEST(Rational, RejectsNonNumbers) {
  std::string why;
  EXPECT_FALSE(parse_rational("nan", &why));
  EXPECT_NE(why.find("NaN"), std::string::npos);
  EXPECT_FALSE(parse_rational("inf", &why));
  EXPECT_FALSE(parse_rational("1.2.3", &why));
  EXPECT_FALSE(parse_rational("", &why));
  EXPECT_FALSE(parse_rational("1e", &why));
  EXPECT_FALSE(parse_rational("1e999999999", &why));
  EXPECT_NE(why.find("exponent"), std::string::npos);
  EXPECT_FALSE(parse_rational("1/0", &why));
}

TEST(Rational, DoublesConvertExactly) {
  Rational q = rational_from_double(0.1);
  EXPECT_NE(q, Rational(1, 10));  // 0.1 as a double is not 1/10
  EXPECT_EQ(q.get_den(), mpz_class(1) << 55);
  EXPECT_EQ(to_double(q), 0.1);
  EXPECT_THROW(rational_from_double(NAN), systole::InvalidInput);
  EXPECT_EQ(to_double(Rational(1, 3)), 1.0 / 3.0);
  EXPECT_EQ(double_text(0.1), "0.1");
}

TEST(Rational, PerfectSquaresStayRational) {
  Rational r;
  EXPECT_TRUE(rational_sqrt(Rational(9, 4), &r));
  EXPECT_EQ(r, Rational(3, 2));
  EXPECT_FALSE(rational_sqrt(Rational(2), &r));
  EXPECT_FALSE(rational_sqrt(Rational(-4), &r));
}

TEST(Rational, SignOfSumOfSquareRoots) {
  // 3√2 - 2√3: 18 vs 12 → positive
  EXPECT_EQ(sign_sum_sqrt(3, 2, -2, 3), 1);
  // 2√3 - 3√2 → negative
  EXPECT_EQ(sign_sum_sqrt(2, 3, -3, 2), -1);
  // √8 - 2√2 = 0 exactly
  EXPECT_EQ(sign_sum_sqrt(1, 8, -2, 2), 0);
  EXPECT_EQ(sign_sum_sqrt(0, 8, -2, 0), 0);
  EXPECT_EQ(sign_sum_sqrt(-1, 5, 0, 2), -1);
}

TEST(Rational, EnclosuresHoldTheValueAndAreExactForDoubles) {
  double lo, hi;
  for (const Rational& q : std::vector<Rational>{Rational(1, 3), Rational(-2, 7), Rational(10000031, 3), Rational(1, 3000000021)}) {
    rational_enclosure(q, lo, hi);
    EXPECT_LT(lo, hi) << q.get_str();
    EXPECT_LE(rational_from_double(lo), q) << q.get_str();
    EXPECT_GE(rational_from_double(hi), q) << q.get_str();
    EXPECT_LE(std::nextafter(std::nextafter(lo, INFINITY), INFINITY), hi) << q.get_str();  // at most two ulps wide
  }
  for (double d : {0.5, -0.1, 3.0, 1e-300}) {  // doubles are their own enclosure
    rational_enclosure(rational_from_double(d), lo, hi);
    EXPECT_EQ(lo, d);
    EXPECT_EQ(hi, d);
  }
  rational_enclosure(Rational(mpz_class(1) << 2000, 3), lo, hi);  // past the double range
  EXPECT_EQ(hi, INFINITY);
}
