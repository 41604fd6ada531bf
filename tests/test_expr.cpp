#include <gtest/gtest.h>
#include <mpfr.h>

#include <chrono>
#include <thread>
#include <vector>

#include "systole/errors.hpp"
#include "systole/exact/expr.hpp"
#include "systole/exact/predicates.hpp"

using namespace systole::exact;

namespace {
struct RestoreOptions {
  FilterOptions saved = filter_options();
  ~RestoreOptions() { filter_options() = saved; }
};
}  // namespace

TEST(Expr, RationalFoldingAndHashConsing) {
  Expr a = Expr(1) / Expr(3) + Expr(1) / Expr(6);
  ASSERT_TRUE(a.is_rational());
  EXPECT_EQ(a.rational(), Rational(1, 2));
  Expr s = sqrt(Expr(2));
  EXPECT_FALSE(s.is_rational());
  EXPECT_TRUE(s.same_node(sqrt(Expr(2))));
  EXPECT_TRUE((s + Expr(1)).same_node(Expr(1) + s));  // commutative canonical order
  EXPECT_TRUE((s - s).is_rational());
  EXPECT_EQ((s * s).rational(), Rational(2));
  EXPECT_TRUE(sqrt(Expr(Rational(9, 16))).is_rational());
  EXPECT_THROW(sqrt(Expr(-1)), systole::InvalidInput);
  EXPECT_THROW(s / (s - s), systole::NumericLimit);
}

TEST(Expr, ExactTextRoundTrips) {
  Expr e = sqrt(Expr(2)) + Expr(Rational(1, 3));
  EXPECT_EQ(e.to_string(), "sqrt(2)+1/3");
  Expr p = parse_expr(e.to_string());
  EXPECT_TRUE(p.same_node(e));
  Expr n = parse_expr("sqrt(2+sqrt(2)) - (1 - 3)/7");
  EXPECT_TRUE(parse_expr(n.to_string()).same_node(n));
  EXPECT_TRUE(parse_expr("0.25").same_node(Expr(Rational(1, 4))));
  EXPECT_TRUE(parse_expr("2e-3").same_node(Expr(Rational(1, 500))));
  EXPECT_EQ(compare(parse_expr("-(3*2)/7"), Expr(Rational(-6, 7))), 0);
}

TEST(Expr, ParserErrorsNameThePosition) {
  for (const char* bad : {"", "1+", "sqrt 2", "(1", "2/0", "sqrt(-4)", "1..2", "abc", "1 2", "nan", "1/(sqrt(8)-2*sqrt(2))"}) {
    try {
      parse_expr(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const systole::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("character"), std::string::npos) << e.what();
    }
  }
}

TEST(Expr, LargeSharedGraphsPrintWithBindings) {
  Expr x = sqrt(Expr(2));
  for (int i = 0; i < 40; ++i) x = x * x + x;  // tree size 2^40, graph size ~120
  std::string s = x.to_string();
  EXPECT_LT(s.size(), 20000u);
  EXPECT_NE(s.find("let t1 = "), std::string::npos);
}

TEST(Predicates, IntervalDecidesEasyCases) {
  reset_decision_counters();
  Decision d = decide_compare(sqrt(Expr(2)), Expr(Rational(141, 100)));
  EXPECT_EQ(d.sign, 1);
  EXPECT_EQ(d.method, Method::kInterval);
  EXPECT_EQ(decision_counters().by_method[static_cast<int>(Method::kInterval)], 1u);
}

TEST(Predicates, NearTieOrderedCorrectly) {
  // √2 vs √2 + 1e-40, and vs √2 - 1e-40: double intervals cannot tell.
  Expr s = sqrt(Expr(2));
  Expr eps = parse_expr("1e-40");
  Decision up = decide_compare(s + eps, s * Expr(1) + Expr(0));
  EXPECT_EQ(up.method, Method::kBall);
  EXPECT_EQ(up.sign, 1);
  // An independent construction of the same value: √8/2 is a different node.
  Expr s2 = sqrt(Expr(8)) / Expr(2);
  ASSERT_FALSE(s2.same_node(s));
  EXPECT_EQ(compare(s2 + eps, s), 1);
  EXPECT_EQ(compare(s2 - eps, s), -1);
  EXPECT_EQ(compare(s, s2 - eps), 1);
}

TEST(Predicates, TrueTiesDecidedExactly) {
  // √2·√3 = √6 (square roots of rationals: exact field arithmetic) and
  // √(2+√3) = (√6+√2)/2 (nested: eliminated by squaring, then the field
  // test): different nodes, equal values.
  Decision d = decide_compare(sqrt(Expr(2)) * sqrt(Expr(3)), sqrt(Expr(6)));
  EXPECT_EQ(d.sign, 0);
  EXPECT_EQ(d.method, Method::kField);
  Decision n = decide_compare(sqrt(Expr(2) + sqrt(Expr(3))), (sqrt(Expr(6)) + sqrt(Expr(2))) / Expr(2));
  EXPECT_EQ(n.sign, 0);
  EXPECT_EQ(n.method, Method::kTower);
}

TEST(Predicates, NestedRadicalsEliminatedBySquaring) {
  RestoreOptions restore;
  const Expr r2 = sqrt(Expr(2)), r5 = sqrt(Expr(5));
  const Expr s = sqrt(Expr(3) + Expr(2) * r2);  // = 1 + √2
  // x = p + q·s with p = −(1 + √2), q = 1: p² = q²·(3 + 2√2) and the signs
  // differ, so zero; with p = +(1 + √2) the same norm, same signs: not zero.
  Decision z = decide_sign_of_suspected_tie(s - Expr(1) - r2);
  EXPECT_EQ(z.sign, 0);
  EXPECT_EQ(z.method, Method::kTower);
  Decision nz = decide_sign_of_suspected_tie(s + Expr(1) + r2 - Expr(2) * (Expr(1) + r2));
  EXPECT_EQ(nz.sign, 0);  // 2(1 + √2) − 2(1 + √2), through s
  Decision pos = decide_sign_of_suspected_tie(s + Expr(1) + r2);
  EXPECT_EQ(pos.sign, 1);
  EXPECT_FALSE(pos.probabilistic());
  // A quotient by a nested root (the conjugate's norm): 1/√(2+√2) = √(2−√2)/√2.
  Decision q = decide_compare(Expr(1) / sqrt(Expr(2) + r2), sqrt(Expr(2) - r2) / r2);
  EXPECT_EQ(q.sign, 0);
  EXPECT_EQ(q.method, Method::kTower);
  // p = 0, q = √2·√3 − √6 = 0: zero through the coefficient alone.
  Decision pz = decide_sign_of_suspected_tie((r2 * sqrt(Expr(3)) - sqrt(Expr(6))) * sqrt(Expr(1) + r2));
  EXPECT_EQ(pz.sign, 0);
  EXPECT_FALSE(pz.probabilistic());
  // The geodesic engine's ties: √A − √B with A and B equal values of the
  // field of square roots of rationals built by different graphs, and the
  // same off by 2^-300·√7 (decided exactly as non-zero, then ordered).
  const Expr A = (Expr(3) + r5) * (Expr(1) + r2);
  const Expr B = Expr(3) + Expr(3) * r2 + r5 + r5 * r2;
  Decision tie = decide_sign_of_suspected_tie(sqrt(A) - sqrt(B));
  EXPECT_EQ(tie.sign, 0);
  EXPECT_EQ(tie.method, Method::kTower);
  mpz_class two300 = 1;
  two300 <<= 300;
  const Expr tiny = Expr(Rational(1) / Rational(two300)) * sqrt(Expr(7));
  Decision lo = decide_sign_of_suspected_tie(sqrt(A) - sqrt(B + tiny));
  EXPECT_EQ(lo.sign, -1);
  EXPECT_FALSE(lo.probabilistic());
  Decision hi = decide_sign_of_suspected_tie(sqrt(A + tiny) - sqrt(B));
  EXPECT_EQ(hi.sign, 1);
  // Three nested roots (within the default limit), then four (past it: the
  // next stage, still exact).
  const Expr C = (Expr(2) + r2) * (Expr(2) + r2);  // √C = 2 + √2: a nested root equal to a field element
  Decision three = decide_sign_of_suspected_tie(sqrt(A) + sqrt(C) - sqrt(B) - Expr(2) - r2);
  EXPECT_EQ(three.sign, 0);
  EXPECT_EQ(three.method, Method::kTower);
  const Expr D = Expr(5) + r5, D2 = (Expr(10) + Expr(2) * r5) / Expr(2);
  Decision four = decide_sign_of_suspected_tie(sqrt(A) + sqrt(D) - sqrt(B) - sqrt(D2));
  EXPECT_EQ(four.sign, 0);
  EXPECT_NE(four.method, Method::kTower);
  EXPECT_FALSE(four.probabilistic());
  // With eliminations off, the nested tie goes to the next stage.
  filter_options().nested_max_eliminations = 0;
  Decision off = decide_sign_of_suspected_tie(sqrt(A) - sqrt(B + Expr(0) * r2 + Expr(1) - Expr(1)));
  EXPECT_EQ(off.sign, 0);
  EXPECT_NE(off.method, Method::kTower);
}

TEST(Predicates, MultiquadraticFieldDecidesTiesWithManyRadicals) {
  // (√2+√3+√5+√7+√11)² = 28 + 2·Σ_{i<j} √(p_i p_j), and the same with one
  // cross term off by 2^-200 (non-zero, proven so exactly).
  const long p[5] = {2, 3, 5, 7, 11};
  Expr s, cross;
  for (long a : p) s += sqrt(Expr(a));
  for (int i = 0; i < 5; ++i)
    for (int j = i + 1; j < 5; ++j) cross += sqrt(Expr(p[i] * p[j]));
  Expr rhs = Expr(28) + Expr(2) * cross;
  Decision d = decide_compare(s * s, rhs);
  EXPECT_EQ(d.sign, 0);
  EXPECT_EQ(d.method, Method::kField);
  Rational tiny(1);
  mpz_class two = 2;
  mpz_pow_ui(two.get_mpz_t(), two.get_mpz_t(), 200);
  tiny /= Rational(two);
  Decision n = decide_compare(s * s / (Expr(1) + Expr(tiny) * sqrt(Expr(13))), rhs / (Expr(1) + Expr(tiny) * sqrt(Expr(13))));
  EXPECT_EQ(n.sign, 0);  // equal after dividing both by the same irrational
  Decision m = decide_compare(s * s, rhs + Expr(tiny) * sqrt(Expr(17)));
  EXPECT_EQ(m.sign, -1);
  EXPECT_FALSE(m.probabilistic());
}

TEST(Predicates, SuspectedTiesAndNestedRationalRadicands) {
  // √(u² + v²) with u = √2·√3, v = √5·√7: the radicand is irrational as
  // written and rational (41) in the field, so the test finds it in a
  // first round and restarts over the larger base (twice: the same nodes
  // must give the same answers).
  const Expr u = sqrt(Expr(2)) * sqrt(Expr(3)), v = sqrt(Expr(5)) * sqrt(Expr(7));
  const Expr r = sqrt(u * u + v * v);
  for (int pass = 0; pass < 2; ++pass) {
    Decision z = decide_sign_of_suspected_tie(r - sqrt(Expr(41)));
    EXPECT_EQ(z.sign, 0) << "pass " << pass;
    EXPECT_EQ(z.method, Method::kField) << "pass " << pass;
    // Near ties are still ordered, as non-zero values of the field.
    Decision n = decide_sign_of_suspected_tie(r - sqrt(Expr(41)) - parse_expr("1e-300") * sqrt(Expr(11)));
    EXPECT_EQ(n.sign, -1) << "pass " << pass;
    Decision p = decide_sign_of_suspected_tie(r + parse_expr("1e-300") - sqrt(Expr(41)));
    EXPECT_EQ(p.sign, 1) << "pass " << pass;
    EXPECT_FALSE(p.probabilistic());
  }
  // The same sign as decide_sign on a value that is plainly not zero.
  EXPECT_EQ(decide_sign_of_suspected_tie(sqrt(Expr(2)) - Expr(1)).sign, 1);
}

TEST(Predicates, ModularTestWhenRankIsLarge) {
  RestoreOptions keep;
  filter_options().calcium_max_radicals = 0;  // force the modular path
  filter_options().field_max_base = 0;
  filter_options().calcium_max_nested = 0;
  // √8 - 2√2 = 0: the coprime base must make the two radicals consistent.
  Decision z = decide_sign(sqrt(Expr(8)) - Expr(2) * sqrt(Expr(2)));
  EXPECT_EQ(z.sign, 0);
  EXPECT_TRUE(z.probabilistic());
  // √12·√3 - 6 is rational after all but built from radicals.
  EXPECT_EQ(decide_sign(sqrt(Expr(12)) * sqrt(Expr(3)) - Expr(6)).sign, 0);
  // Large primes: a square cofactor (√(18p²) = 3p·√2, the fast path of the
  // base), and radicands sharing large primes (the general base):
  // √(pq)·√(qr) = q·√(pr).
  const Expr P(1000003), Q(1000033), R(999983);
  EXPECT_EQ(decide_sign(sqrt(Expr(18) * P * P) - Expr(3) * P * sqrt(Expr(2))).sign, 0);
  EXPECT_EQ(decide_sign(sqrt(P * Q) * sqrt(Q * R) - Q * sqrt(P * R)).sign, 0);
  EXPECT_EQ(decide_sign(sqrt(P * Q) * sqrt(Q * R) - Q * sqrt(P * R) + parse_expr("1e-1300")).sign, 1);
  // A non-zero value close to zero: proven non-zero modularly, sign by Arb.
  Expr near = sqrt(Expr(2)) * sqrt(Expr(3)) - sqrt(Expr(6)) + parse_expr("1e-1300");
  Decision nz = decide_sign(near);
  EXPECT_EQ(nz.sign, 1);
  EXPECT_EQ(nz.method, Method::kBall);
  filter_options().allow_probabilistic = false;
  EXPECT_THROW(decide_sign(sqrt(Expr(8)) - Expr(2) * sqrt(Expr(2))), systole::NumericLimit);
  // CertifiedOnlyScope does the same while it lives, on this thread only,
  // and nests; the probabilistic test is back once the last one ends.
  filter_options().allow_probabilistic = true;
  const Expr tie = sqrt(Expr(8)) - Expr(2) * sqrt(Expr(2));
  {
    CertifiedOnlyScope outer;
    {
      CertifiedOnlyScope inner;
      EXPECT_THROW(decide_sign(tie), systole::NumericLimit);
    }
    EXPECT_THROW(decide_sign(tie), systole::NumericLimit);
    bool other_thread_probabilistic = false;
    std::thread([&] { other_thread_probabilistic = decide_sign(tie).probabilistic(); }).join();
    EXPECT_TRUE(other_thread_probabilistic);
  }
  EXPECT_TRUE(decide_sign(tie).probabilistic());
}

TEST(Predicates, DigitsAgreeWithMpfr) {
  Expr e = sqrt(Expr(2)) + sqrt(Expr(3)) / Expr(7);
  std::string ours = e.decimal(60);
  mpfr_t a, b;
  mpfr_inits2(400, a, b, (mpfr_ptr) nullptr);
  mpfr_set_ui(a, 2, MPFR_RNDN);
  mpfr_sqrt(a, a, MPFR_RNDN);
  mpfr_set_ui(b, 3, MPFR_RNDN);
  mpfr_sqrt(b, b, MPFR_RNDN);
  mpfr_div_ui(b, b, 7, MPFR_RNDN);
  mpfr_add(a, a, b, MPFR_RNDN);
  // |ours - true| must be below one unit of the 60th digit.
  mpfr_set_str(b, ours.c_str(), 10, MPFR_RNDN);
  mpfr_sub(b, b, a, MPFR_RNDN);
  mpfr_abs(b, b, MPFR_RNDN);
  double err = mpfr_get_d(b, MPFR_RNDU);
  mpfr_clears(a, b, (mpfr_ptr) nullptr);
  EXPECT_LT(err, 1e-59);
  EXPECT_EQ(ours.substr(0, 12), "1.6616493920");
  EXPECT_EQ(Expr(Rational(1, 4)).decimal(5).substr(0, 4), "0.25");
  EXPECT_EQ((sqrt(Expr(2)) - sqrt(Expr(2)) * Expr(1)).decimal(10), "0");
}

// The small multiquadratic field of the engine's direct tie proofs: it must
// prove the zeros its arithmetic produces and never call a nonzero value zero.
#include "../src/exact/radical_field.hpp"
TEST(RadicalField, ProvesZerosAndNeverCallsANonzeroZero) {
  using F = detail::RadicalField;
  using Z = mpz_class;
  // radicands 2, 3, 8 = 2²·2, 18 = 3²·2, 9 (a square), 5, 6 (its own class)
  const std::optional<F> field = F::of({Z(8), Z(3), Z(18), Z(9), Z(2), Z(5), Z(6)}, 4);
  ASSERT_TRUE(field.has_value());
  EXPECT_EQ(field->generators().size(), 4u);  // 2 (the gcd of 8, 18, 2), 3, 5, 6
  const F::Elem &r8 = field->root(0), &r3 = field->root(1), &r18 = field->root(2), &r9 = field->root(3), &r2 = field->root(4),
                &r5 = field->root(5), &r6 = field->root(6);
  EXPECT_TRUE(F::sub(r8, F::scale(r2, 2)).is_zero());   // √8 = 2√2
  EXPECT_TRUE(F::sub(r18, F::scale(r2, 3)).is_zero());  // √18 = 3√2
  EXPECT_TRUE(F::sub(r9, F::integer(3)).is_zero());
  // √2·√2 = 2; (√2 + √3)² = 5 + 2√2·√3; (√2 + √3)(√3 − √2) = 1
  EXPECT_TRUE(F::sub(field->mul(r2, r2), F::integer(2)).is_zero());
  const F::Elem s = F::add(r2, r3);
  const F::Elem five_plus = F::add(F::integer(5), F::scale(field->mul(r2, r3), 2));
  EXPECT_TRUE(F::sub(field->mul(s, s), five_plus).is_zero());
  EXPECT_TRUE(F::sub(field->mul(s, F::sub(r3, r2)), F::integer(1)).is_zero());
  // nonzero values stay nonzero: off by 1 at the scale 2^200, √2 + √3 − √5
  // (tiny but not zero), x·2^100 − x·(2^100 + 1)
  const Z big = Z(1) << 200, k = Z(1) << 100;
  EXPECT_FALSE(F::sub(F::scale(field->mul(s, s), big), F::add(F::scale(five_plus, big), F::integer(1))).is_zero());
  EXPECT_FALSE(F::sub(s, r5).is_zero());
  EXPECT_FALSE(F::sub(F::scale(s, k), F::scale(s, k + 1)).is_zero());
  // √6, a generator of its own, is formally independent of √2·√3: its
  // zero is not shown (the caller then asks the general test), not faked
  EXPECT_FALSE(F::sub(r6, field->mul(r2, r3)).is_zero());
  // a product past kMaxProducts term products gives up, and says so
  F::Elem wide;
  for (F::Mask m = 0; m < 128; ++m) wide.t.push_back({m, Z(1)});
  EXPECT_FALSE(field->overflowed());
  EXPECT_TRUE(field->mul(wide, wide).is_zero());
  EXPECT_TRUE(field->overflowed());
  // more generators than allowed, or a radicand that is not positive: none
  EXPECT_FALSE(F::of({Z(2), Z(3), Z(5)}, 2).has_value());
  EXPECT_FALSE(F::of({Z(2), Z(-3)}).has_value());
  EXPECT_FALSE(F::of({Z(0)}).has_value());
}

// sqrt_enclosure gives exactly the enclosure the root's expression caches,
// without making it: squares (a rational root) and non-squares alike.
TEST(Expr, SqrtEnclosureMatchesTheExpressionsOwn) {
  using systole::exact::Rational;
  for (const Rational& q : std::vector<Rational>{Rational(2), Rational(9, 4), Rational(1, 3), Rational(576), Rational(10000031, 7),
                                                 Rational(1, 1000000007), Rational(0), Rational(1, 9), Rational(4, 49)}) {
    double lo, hi;
    systole::exact::sqrt_enclosure(q, lo, hi);
    const Expr r = systole::exact::sqrt(Expr(q));
    EXPECT_EQ(lo, r.lo()) << q.get_str();
    EXPECT_EQ(hi, r.hi()) << q.get_str();
    EXPECT_LE(lo, hi) << q.get_str();
  }
}
