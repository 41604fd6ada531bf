// Exact zero test with Calcium for expressions with few radicals
// (DESIGN.md, Numbers §4). Calcium 0.4's headers need -fpermissive under C++,
// so they are confined to this file, which alone is compiled with that flag.
#include <calcium/ca.h>

#include <flint/fmpq.h>

#include <unordered_map>

#include "expr_arb.hpp"

namespace systole::exact::detail {

namespace {
struct CaScope {
  ca_ctx_t ctx;
  std::vector<ca_struct*> values;
  CaScope() { ca_ctx_init(ctx); }
  ~CaScope() {
    for (ca_struct* v : values) {
      ca_clear(v, ctx);
      delete v;
    }
    ca_ctx_clear(ctx);
  }
  ca_struct* fresh() {
    ca_struct* v = new ca_struct;
    ca_init(v, ctx);
    values.push_back(v);
    return v;
  }
};
}  // namespace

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
  CaScope scope;
  std::unordered_map<const Node*, ca_struct*> val;
  for (const Node* n : order) {
    ca_struct* r = scope.fresh();
    switch (n->op) {
      case Op::kRational: {
        fmpq_t f;
        fmpq_init(f);
        fmpq_set_mpq(f, n->q.get_mpq_t());
        ca_set_fmpq(r, f, scope.ctx);
        fmpq_clear(f);
        break;
      }
      case Op::kAdd: ca_add(r, val[n->a], val[n->b], scope.ctx); break;
      case Op::kSub: ca_sub(r, val[n->a], val[n->b], scope.ctx); break;
      case Op::kMul: ca_mul(r, val[n->a], val[n->b], scope.ctx); break;
      case Op::kDiv: ca_div(r, val[n->a], val[n->b], scope.ctx); break;
      case Op::kNeg: ca_neg(r, val[n->a], scope.ctx); break;
      case Op::kSqrt: ca_sqrt(r, val[n->a], scope.ctx); break;
    }
    val[n] = r;
  }
  truth_t t = ca_check_is_zero(val[root], scope.ctx);
  if (t == T_TRUE) return ZeroTest::kZero;
  if (t == T_FALSE) return ZeroTest::kNonzero;
  return ZeroTest::kUnknown;
}

}  // namespace systole::exact::detail
