// Arb ball evaluation of expression graphs (internal).
#pragma once
#include <arb.h>

#include <optional>
#include <vector>

#include "expr_node.hpp"

namespace systole::exact::detail {

struct ArbCache {
  arb_t value;
  slong prec = 0;
};

/// Evaluates root (and caches every node) at `prec` bits; returns the ball.
const arb_struct* eval_arb(const Node* root, slong prec);

/// Tie procedure (expr_ties.cpp): true/false when it could decide whether the
/// value is exactly zero; `probabilistic` tells which way it was decided.
enum class ZeroTest { kZero, kNonzero, kUnknown };
ZeroTest calcium_zero_test(const Node* root, int max_radicals, int max_nested);
ZeroTest modular_zero_test(const Node* root, int primes);
/// How far the multiquadratic field test goes: radicals in the base, terms of
/// an element, bits of a coefficient (numerator and denominator).
struct FieldLimits {
  int max_base;
  std::size_t max_terms;
  std::size_t max_bits;
};
/// Exact arithmetic in the multiquadratic field Q(√b_1..√b_k) over a coprime
/// base of the graph's radicands (square roots of rationals only, within
/// `limits`): a proof either way, no factoring. kUnknown when out of reach.
/// `nested_at`, when given, receives the first square root whose radicand is
/// not rational in the field (a truly nested radical), if that is why.
ZeroTest multiquadratic_zero_test(const Node* root, const FieldLimits& limits, const Node** nested_at = nullptr);
/// The value as a rational, when the same field arithmetic shows it is one.
std::optional<Rational> multiquadratic_rational(const Node* root, const FieldLimits& limits);

/// The exact zero test (expr_nested.cpp): the multiquadratic field test, with
/// truly nested square roots eliminated first by squaring, one at a time.
/// `eliminated` is set when a nested root was eliminated. The limits are
/// FilterOptions' (predicates.hpp).
struct ExactZeroLimits {
  FieldLimits field;
  int nested_max_eliminations;
  std::size_t nested_max_nodes;
};
ZeroTest exact_zero_test(const Node* root, const ExactZeroLimits& limits, bool* eliminated = nullptr);

/// Splits positive integers into a coprime base: pairwise coprime factors
/// (> 1, none a perfect square) such that every input is a product of powers
/// of them. Stops early, returning more than `limit` elements, once it has
/// more (the base never shrinks as it is built).
std::vector<mpz_class> coprime_base(std::vector<mpz_class> xs, std::size_t limit = static_cast<std::size_t>(-1));
/// √q = c · Π_{j ∈ odd} √base[j] for a rational q ≥ 0 whose numerator and
/// denominator factor over the base.
struct RadicalForm {
  Rational c;
  std::vector<int> odd;  // indices into the base
};
RadicalForm factor_radical(const Rational& q, const std::vector<mpz_class>& base);

}  // namespace systole::exact::detail
