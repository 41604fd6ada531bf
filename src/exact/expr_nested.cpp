// Tie procedure, exact stage for nested square roots: eliminate them one at a
// time by squaring, down to the multiquadratic field test.
//
// For s = √A, any real x can be written x = p + q·s with p, q built from the
// graph without s (ring arithmetic modulo s² = A; quotients through the
// conjugate). Then, over the reals,
//
//   x = 0  ⟺  p² − q²·A = 0  and not sign(p) = sign(q) ≠ 0,
//
// whatever the algebraic relations between s and the rest: the identity
// needs no independence of radicals (it is how one decides a·√p + b·√q,
// sign_sum_sqrt). Choosing s outside every other radicand, p, q and A hold
// every nested root but s, so each step removes one; the last is the field
// test on square roots of rationals (expr_multiquadratic.cpp). Mesh ties
// between geodesic distances are of this shape — √A − √B with A, B in the
// field of a surface's face roots — and Calcium, which turns each root into
// an algebraic number with its minimal polynomial, can take seconds on one
// of them (with coordinates of hundreds of bits). Each squaring can double
// the expression, so the number of eliminations and the graph size are
// bounded; past them the next stage takes over.
#include <algorithm>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "expr_arb.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::exact::detail {

namespace {
bool is_zero(const Expr& e) {
  return e.is_rational() && sgn(e.rational()) == 0;
}

// While one lives, signs decided are not counted: the caller's decision
// counts stay as they were.
class KeepDecisionCounters {
 public:
  KeepDecisionCounters() : saved_(decision_counters()) {}
  ~KeepDecisionCounters() { decision_counters() = saved_; }
  KeepDecisionCounters(const KeepDecisionCounters&) = delete;
  KeepDecisionCounters& operator=(const KeepDecisionCounters&) = delete;

 private:
  DecisionCounters saved_;
};

bool nested_root(const Node* n) {
  return n->op == Op::kSqrt && n->a->op != Op::kRational;
}

// A nested root of the graph inside no other's radicand (prefer `hint`, the
// one the field test stopped at, or a root whose radicand holds it).
const Node* outermost_nested_root(const std::vector<const Node*>& order, const Node* hint) {
  std::vector<const Node*> roots;
  for (const Node* n : order)
    if (nested_root(n)) roots.push_back(n);
  if (roots.empty()) return nullptr;
  // (At most a few nested roots reach here: their radicands are walked again freely.)
  auto radicand_holds = [](const Node* t, const Node* x) {
    const std::vector<const Node*> below = topological_order(t->a);
    return std::find(below.begin(), below.end(), x) != below.end();
  };
  std::unordered_set<const Node*> contained;
  for (const Node* t : roots)
    for (const Node* n : topological_order(t->a))
      if (nested_root(n)) contained.insert(n);
  const Node* best = nullptr;
  for (const Node* t : roots) {
    if (contained.count(t)) continue;
    if (t == hint || (hint && radicand_holds(t, hint))) return t;
    best = t;  // the last in the order: nearest the root of the graph
  }
  return best;
}

struct Split {
  Expr p, q;             // value = p + q·s
  bool rebuilt = false;  // p, q made anew (the node depends on s, even when q came out 0)
};

// x = p + q·s for s = √A, s outside every other radicand. False when a
// quotient's conjugate norm p₂² − q₂²A is not settled non-zero by its double
// enclosure (the caller then gives up: the next stage decides).
bool split(const std::vector<const Node*>& order, const Node* s, Split& out) {
  const Expr A(s->a);
  std::unordered_map<const Node*, Split> val;
  val.reserve(order.size());
  for (const Node* n : order) {
    if (n == s) {
      val[n] = {Expr(0L), Expr(1L), true};
      continue;
    }
    const Split* a = n->a ? &val.at(n->a) : nullptr;
    const Split* b = n->b ? &val.at(n->b) : nullptr;
    if (!((a && a->rebuilt) || (b && b->rebuilt))) {
      val[n] = {Expr(n), Expr(0L), false};
      continue;
    }
    Split r;
    switch (n->op) {
      case Op::kRational: break;  // has no operands: never depends
      case Op::kAdd: r = {a->p + b->p, a->q + b->q}; break;
      case Op::kSub: r = {a->p - b->p, a->q - b->q}; break;
      case Op::kNeg: r = {-a->p, -a->q}; break;
      case Op::kMul: r = {a->p * b->p + a->q * b->q * A, a->p * b->q + a->q * b->p}; break;
      case Op::kDiv: {
        if (is_zero(b->q)) {
          r = {a->p / b->p, a->q / b->p};
          break;
        }
        const Expr norm = b->p * b->p - b->q * b->q * A;
        if (!(norm.lo() > 0 || norm.hi() < 0)) return false;
        r = {(a->p * b->p - a->q * b->q * A) / norm, (a->q * b->p - a->p * b->q) / norm};
        break;
      }
      case Op::kSqrt: return false;  // a radicand holding s: s was not outermost
    }
    r.rebuilt = true;
    val[n] = std::move(r);
  }
  out = val.at(order.back());
  return true;
}
// The graph with node s replaced by `by` (every other node as it was).
Expr substitute(const std::vector<const Node*>& order, const Node* s, const Expr& by) {
  std::unordered_map<const Node*, Expr> val;
  std::unordered_set<const Node*> changed;
  val.reserve(order.size());
  for (const Node* n : order) {
    if (n == s) {
      val[n] = by;
      changed.insert(n);
      continue;
    }
    const bool a = n->a && changed.count(n->a), b = n->b && changed.count(n->b);
    if (!a && !b) {
      val[n] = Expr(n);
      continue;
    }
    const Expr& x = val.at(n->a);
    switch (n->op) {
      case Op::kRational: break;
      case Op::kAdd: val[n] = x + val.at(n->b); break;
      case Op::kSub: val[n] = x - val.at(n->b); break;
      case Op::kMul: val[n] = x * val.at(n->b); break;
      case Op::kDiv: val[n] = x / val.at(n->b); break;
      case Op::kNeg: val[n] = -x; break;
      case Op::kSqrt: val[n] = exact::sqrt(x); break;
    }
    changed.insert(n);
  }
  return val.at(order.back());
}

// |a| when the radicand of s is a square that the graph spells out: a·a, or
// a·a + b·b with b exactly zero (either over a positive rational: |a|/√r). Distances to a point on an edge's line are
// made so (the other coordinate is zero), and the modular test, whose roots
// of a square need not be the positive one, would take their ties for
// non-zero.
std::optional<Expr> root_of_square(const Node* s, const ExactZeroLimits& lim) {
  const Node* A = s->a;
  // √(B / r), r rational (a squared length in the frame of an edge): √B / √r.
  const Node* divisor = nullptr;
  if (A->op == Op::kDiv && A->b->op == Op::kRational && sgn(*A->b->q) > 0) divisor = A->b, A = A->a;
  auto square_of = [](const Node* n) -> const Node* { return n->op == Op::kMul && n->a == n->b ? n->a : nullptr; };
  const Node* a = square_of(A);
  if (!a && A->op == Op::kAdd) {
    const Node *x = square_of(A->a), *y = square_of(A->b);
    if (x && y) {
      ExactZeroLimits sub = lim;
      sub.nested_max_eliminations = 0;  // a cheap check: the field test only
      if (exact_zero_test(y, sub, nullptr) == ZeroTest::kZero)
        a = x;
      else if (exact_zero_test(x, sub, nullptr) == ZeroTest::kZero)
        a = y;
    }
  }
  if (!a) return std::nullopt;
  const KeepDecisionCounters keep;  // these signs are the test's own
  try {
    const int sign = decide_sign(Expr(a)).sign;
    const Expr magnitude = sign >= 0 ? Expr(a) : -Expr(a);
    return divisor ? magnitude / exact::sqrt(Expr(divisor)) : magnitude;
  } catch (const NumericLimit&) {
    return std::nullopt;
  }
}
}  // namespace

ZeroTest exact_zero_test(const Node* root, const ExactZeroLimits& lim, bool* eliminated) {
  const Node* stopped_at = nullptr;
  ZeroTest z = multiquadratic_zero_test(root, lim.field, &stopped_at);
  if (z != ZeroTest::kUnknown || !stopped_at) return z;
  std::vector<const Node*> order = topological_order(root);
  if (order.size() > lim.nested_max_nodes) return ZeroTest::kUnknown;
  // Roots of spelled-out squares go first, and cost no elimination: the
  // graph does not grow, and each such step removes a nested root.
  for (const Node* n : order)
    if (nested_root(n))
      if (const std::optional<Expr> r = root_of_square(n, lim)) {
        if (eliminated) *eliminated = true;
        const Expr x = substitute(order, n, *r);
        return exact_zero_test(x.node(), lim, eliminated);
      }
  if (lim.nested_max_eliminations <= 0) return z;
  // Each elimination can double the graph: few nested roots only. (Sums of
  // many angles' sines — cone angles of regular polygons glued, a dozen
  // nested roots in Q(√3) — are Calcium's: it finds their small field.)
  const auto nested = std::count_if(order.begin(), order.end(), nested_root);
  if (nested > lim.nested_max_eliminations) return ZeroTest::kUnknown;
  const Node* s = outermost_nested_root(order, stopped_at);
  if (!s) return ZeroTest::kUnknown;
  Split x;
  try {
    if (!split(order, s, x)) return ZeroTest::kUnknown;
  } catch (const NumericLimit&) {
    return ZeroTest::kUnknown;  // a quotient by an exact zero in the rebuilt graph
  }
  ExactZeroLimits next = lim;
  --next.nested_max_eliminations;
  if (eliminated) *eliminated = true;
  // x = p + q·s: q = 0 leaves p; p = 0 leaves q·√A.
  if (is_zero(x.q)) return exact_zero_test(x.p.node(), next, eliminated);
  if (is_zero(x.p)) {
    ZeroTest zq = exact_zero_test(x.q.node(), next, eliminated);
    if (zq != ZeroTest::kNonzero) return zq;
    return exact_zero_test(s->a, next, eliminated);
  }
  const Expr norm = x.p * x.p - x.q * x.q * Expr(s->a);
  ZeroTest zn = exact_zero_test(norm.node(), next, eliminated);
  if (zn != ZeroTest::kZero) return zn;  // p² ≠ q²A: x ≠ 0 (or unknown)
  // p² = q²A: x = 0 unless p and q have the same non-zero sign.
  const KeepDecisionCounters keep;  // these signs are the test's own
  try {
    const int sp = decide_sign(x.p).sign, sq = decide_sign(x.q).sign;
    return (sp != 0 && sp == sq) ? ZeroTest::kNonzero : ZeroTest::kZero;
  } catch (const NumericLimit&) {
    return ZeroTest::kUnknown;
  }
}

}  // namespace systole::exact::detail
