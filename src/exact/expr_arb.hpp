// Arb ball evaluation of expression graphs (internal).
#pragma once
#include <arb.h>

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

}  // namespace systole::exact::detail
