// Tie procedure, Calcium stage: flattens the graph for the C bridge.
#include <unordered_map>

#include "calcium_bridge.h"
#include "expr_arb.hpp"

namespace systole::exact::detail {

constexpr std::size_t kCalciumMaxBits = 512;

ZeroTest calcium_zero_test(const Node* root, int max_radicals, int max_nested) {
  std::vector<const Node*> order = topological_order(root);
  // Square roots of rationals: the modular test handles many of them, so
  // Calcium only gets small fields. Nested radicals (intrinsic inputs,
  // regular polygons) have no other exact test, so Calcium gets more room.
  int radicals = 0;
  bool nested = false;
  for (const Node* n : order)
    if (n->op == Op::kSqrt) ++radicals, nested = nested || n->a->op != Op::kRational;
  if (radicals > (nested ? max_nested : max_radicals)) return ZeroTest::kUnknown;
  // Calcium turns square roots into algebraic numbers whose minimal
  // polynomials carry the rationals' sizes; with rationals of thousands of
  // bits (a fuzzed tower of nested radicals over 4e531) its root isolation
  // took minutes. Such values are not geometry's (coordinates have a few
  // hundred bits), so they skip Calcium.
  for (const Node* n : order)
    if (n->op == Op::kRational &&
        (mpz_sizeinbase(n->q->get_num_mpz_t(), 2) > kCalciumMaxBits || mpz_sizeinbase(n->q->get_den_mpz_t(), 2) > kCalciumMaxBits))
      return ZeroTest::kUnknown;
  // Calcium's time grows quickly with the size of towers of nested radicals;
  // large nested graphs (deep unfoldings) go to the modular test instead.
  if (nested && order.size() > 400) return ZeroTest::kUnknown;
  std::unordered_map<const Node*, long> index;
  std::vector<systole_ca_node> flat;
  flat.reserve(order.size());
  for (const Node* n : order) {
    systole_ca_node c{static_cast<int>(n->op), n->a ? index[n->a] : 0, n->b ? index[n->b] : 0,
                      n->op == Op::kRational ? (*n->q).get_mpq_t() : nullptr};
    index[n] = static_cast<long>(flat.size());
    flat.push_back(c);
  }
  int r = systole_calcium_zero_test(flat.data(), static_cast<long>(flat.size()));
  return r == 0 ? ZeroTest::kZero : r == 1 ? ZeroTest::kNonzero : ZeroTest::kUnknown;
}

}  // namespace systole::exact::detail
