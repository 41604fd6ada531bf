// Filtered sign decisions: double interval, then Arb balls with precision
// doubling, then the tie procedure (DESIGN.md, Numbers §3-4).
#include "expr_arb.hpp"

#include <flint/fmpq.h>

#include <cmath>
#include <memory>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::exact {
namespace detail {

void free_arb_cache(ArbCache* c) {
  if (!c) return;
  arb_clear(c->value);
  delete c;
}

namespace {
bool ready(const Node* n, slong prec) {
  return n->arb && n->arb->prec >= prec;
}

void compute(const Node* n, slong prec) {
  if (!n->arb) {
    n->arb = new ArbCache();
    arb_init(n->arb->value);
  }
  arb_ptr r = n->arb->value;
  switch (n->op) {
    case Op::kRational: {
      fmpq_t f;
      fmpq_init(f);
      fmpq_set_mpq(f, (*n->q).get_mpq_t());
      arb_set_fmpq(r, f, prec);
      fmpq_clear(f);
      break;
    }
    case Op::kAdd: arb_add(r, n->a->arb->value, n->b->arb->value, prec); break;
    case Op::kSub: arb_sub(r, n->a->arb->value, n->b->arb->value, prec); break;
    case Op::kMul: arb_mul(r, n->a->arb->value, n->b->arb->value, prec); break;
    case Op::kDiv: arb_div(r, n->a->arb->value, n->b->arb->value, prec); break;
    case Op::kNeg: arb_neg(r, n->a->arb->value); break;
    case Op::kSqrt: {
      // The radicand is proven ≥ 0; clip a ball that straddles zero.
      arb_t t;
      arb_init(t);
      arb_set(t, n->a->arb->value);
      if (!arb_is_nonnegative(t) && !arb_is_negative(t)) {
        arb_t zero;
        arb_init(zero);
        arb_nonnegative_part(t, t);
        arb_clear(zero);
      }
      arb_sqrt(r, t, prec);
      arb_clear(t);
      break;
    }
  }
  n->arb->prec = prec;
}
}  // namespace

const arb_struct* eval_arb(const Node* root, slong prec) {
  if (ready(root, prec)) return root->arb->value;
  std::vector<const Node*> stack{root};
  while (!stack.empty()) {
    const Node* n = stack.back();
    if (ready(n, prec)) {
      stack.pop_back();
      continue;
    }
    bool wait = false;
    for (const Node* c : {n->a, n->b}) {
      if (c && !ready(c, prec)) {
        stack.push_back(c);
        wait = true;
      }
    }
    if (wait) continue;
    compute(n, prec);
    stack.pop_back();
  }
  return root->arb->value;
}

}  // namespace detail

using detail::Node;
using detail::Op;

const char* method_name(Method m) {
  switch (m) {
    case Method::kRational: return "rational";
    case Method::kIdentical: return "identical";
    case Method::kInterval: return "interval";
    case Method::kBall: return "ball";
    case Method::kCalcium: return "calcium";
    case Method::kModular: return "modular";
    case Method::kField: return "field";
    case Method::kTower: return "tower";
  }
  return "?";
}

std::uint64_t DecisionCounters::total() const {
  std::uint64_t t = 0;
  for (auto v : by_method) t += v;
  return t;
}
std::uint64_t DecisionCounters::escalated() const {
  return by_method[static_cast<int>(Method::kBall)] + by_method[static_cast<int>(Method::kCalcium)] +
         by_method[static_cast<int>(Method::kModular)] + by_method[static_cast<int>(Method::kField)] +
         by_method[static_cast<int>(Method::kTower)];
}
DecisionCounters& decision_counters() {
  static DecisionCounters c;
  return c;
}
void reset_decision_counters() {
  decision_counters() = DecisionCounters();
}
FilterOptions& filter_options() {
  static FilterOptions o;
  return o;
}

namespace {
thread_local int certified_only_depth = 0;
}
CertifiedOnlyScope::CertifiedOnlyScope() {
  ++certified_only_depth;
}
CertifiedOnlyScope::~CertifiedOnlyScope() {
  --certified_only_depth;
}

namespace {
Decision record(Decision d) {
  ++decision_counters().by_method[static_cast<int>(d.method)];
  return d;
}

int ball_sign(const arb_struct* b) {
  if (arb_is_positive(b)) return 1;
  if (arb_is_negative(b)) return -1;
  return 2;  // undecided
}

// Doubles the precision from `from` until the ball excludes zero or `cap`.
Decision refine(const Node* n, slong from, slong cap) {
  for (slong prec = from; prec <= cap; prec *= 2) {
    int s = ball_sign(detail::eval_arb(n, prec));
    if (s != 2) return {s, Method::kBall, prec};
  }
  return {2, Method::kBall, cap};
}
}  // namespace

namespace {
Decision decide_sign_from(const Expr& x, bool zero_first) {
  const Node* n = x.node();
  if (n->op == Op::kRational) return record({sgn((*n->q)), Method::kRational, 0});
  if (n->lo > 0) return record({1, Method::kInterval, 0});
  if (n->hi < 0) return record({-1, Method::kInterval, 0});
  const FilterOptions& opt = filter_options();
  // Depth over-estimates the bits a value needs (sums are deep but benign);
  // doubling from a modest start costs at most twice the final evaluation.
  slong start = opt.min_bits + static_cast<slong>(n->depth / 8);
  slong cap = (std::max)(static_cast<slong>(opt.cap_bits), 8 * start);
  // Near-ties that are not ties end within twice the starting precision;
  // a value still undecided there is most likely zero (mesh symmetries), and
  // refining a zero to the cap cost twice the exact test that settles it
  // (2/3 of a mesh tie's decision). So square roots of rationals go to exact
  // arithmetic in their multiquadratic field (no factoring) first; a value
  // it shows non-zero is refined on.
  // A caller that suspects a tie (its own double enclosure of the value
  // contains 0) has the exact test first: refining a zero settles nothing.
  // Nested square roots are first eliminated by squaring (expr_nested.cpp).
  detail::ZeroTest z = detail::ZeroTest::kUnknown;
  bool eliminated = false;
  const detail::ExactZeroLimits limits{
      {opt.field_max_base, opt.field_max_terms, opt.field_max_bits}, opt.nested_max_eliminations, opt.nested_max_nodes};
  if (zero_first) {
    z = detail::exact_zero_test(n, limits, &eliminated);
    if (z == detail::ZeroTest::kZero) return record({0, eliminated ? Method::kTower : Method::kField, 0});
  }
  Decision d = refine(n, start, 2 * start);
  if (d.sign != 2) return record(d);
  if (!zero_first) z = detail::exact_zero_test(n, limits, &eliminated);
  Method zero_method = eliminated ? Method::kTower : Method::kField;
  if (z == detail::ZeroTest::kUnknown || z == detail::ZeroTest::kNonzero) {
    d = refine(n, 4 * start, cap);
    if (d.sign != 2) return record(d);
  }
  if (z == detail::ZeroTest::kUnknown) {
    z = detail::calcium_zero_test(n, opt.calcium_max_radicals, opt.calcium_max_nested);
    zero_method = Method::kCalcium;
  }
  if (z == detail::ZeroTest::kUnknown && opt.allow_probabilistic && certified_only_depth == 0) {
    z = detail::modular_zero_test(n, opt.modular_primes);
    zero_method = Method::kModular;
  }
  if (z == detail::ZeroTest::kZero) return record({0, zero_method, cap});
  // Still undecided at the cap, and no exact verdict: before refining a value
  // only believed non-zero to the hard cap, or giving up, the exact test once more with
  // elements up to field_max_terms_last_resort terms. (Ties of long geodesics
  // across many faces' roots need them; the modular test, whose root of a
  // square need not be the positive one, can take such ties for non-zero.
  // A caller trying a proof of its own, which falls back when it fails, is
  // spared the cost.)
  if (z == detail::ZeroTest::kNonzero && zero_method == Method::kModular) {  // a belief: refine a little first
    d = refine(n, 2 * cap, 4 * cap);
    if (d.sign != 2) return record(d);
  }
  if ((z == detail::ZeroTest::kUnknown || zero_method == Method::kModular) && certified_only_depth == 0) {
    detail::ExactZeroLimits wide = limits;
    wide.field.max_terms = (std::max)(limits.field.max_terms, opt.field_max_terms_last_resort);
    bool wide_eliminated = false;
    const detail::ZeroTest exact =
        wide.field.max_terms > limits.field.max_terms ? detail::exact_zero_test(n, wide, &wide_eliminated) : detail::ZeroTest::kUnknown;
    if (exact == detail::ZeroTest::kZero) return record({0, wide_eliminated ? Method::kTower : Method::kField, cap});
    if (exact == detail::ZeroTest::kNonzero) z = exact;
  }
  if (z == detail::ZeroTest::kNonzero) {
    d = refine(n, 2 * cap, opt.hard_cap_bits);
    if (d.sign != 2) return record(d);
    throw NumericLimit("a value shown (or, with nested radicals, believed) non-zero needs more than " + std::to_string(opt.hard_cap_bits) +
                       " bits to decide its sign");
  }
  throw NumericLimit("could not decide whether an expression of depth " + std::to_string(n->depth) +
                     " is zero: a suspected tie that Calcium could not settle (too many or too deeply nested "
                     "radicals) and that the modular test does not cover (nested radicals)");
}
}  // namespace

Decision decide_sign(const Expr& x) {
  return decide_sign_from(x, false);
}

std::optional<Rational> as_rational(const Expr& x) {
  if (x.is_rational()) return x.rational();
  const FilterOptions& opt = filter_options();
  return detail::multiquadratic_rational(x.node(), {opt.field_max_base, opt.field_max_terms, opt.field_max_bits});
}
Decision decide_sign_of_suspected_tie(const Expr& x) {
  return decide_sign_from(x, true);
}

Decision decide_compare(const Expr& a, const Expr& b) {
  if (a.same_node(b)) return record({0, Method::kIdentical, 0});
  return decide_sign(a - b);
}

double Expr::to_double() const {
  if (is_rational()) return exact::to_double(rational());
  if (node_->lo == node_->hi) return node_->lo;
  const arb_struct* b = detail::eval_arb(node_, 128 + node_->depth / 8);
  return arf_get_d(arb_midref(b), ARF_RND_NEAR);
}

std::string Expr::decimal(int digits) const {
  if (digits < 1) digits = 1;
  slong want = static_cast<slong>(std::ceil(digits * 3.3219280948873623)) + 16;
  const FilterOptions& opt = filter_options();
  for (slong prec = want + 32 + node_->depth / 8; prec <= opt.hard_cap_bits; prec *= 2) {
    const arb_struct* b = detail::eval_arb(node_, prec);
    if (arb_is_exact(b) || arb_rel_accuracy_bits(b) >= want) {
      char* s = arb_get_str(b, digits, ARB_STR_NO_RADIUS);
      std::string out(s);
      flint_free(s);
      return out;
    }
    // An exact zero never reaches relative accuracy: decide it.
    if (arb_contains_zero(b) && prec >= 4 * want && sign(*this) == 0) return "0";
  }
  throw NumericLimit("could not print " + std::to_string(digits) + " correct digits");
}

}  // namespace systole::exact
