// Tie procedure, exact stage for square roots of rationals: arithmetic in
// K = Q(√b_1..√b_k), b_j a coprime base of the radicands (pairwise coprime,
// none a square). The products √b_S = Π_{j∈S} √b_j over subsets S form a
// basis of K over Q (Besicovitch 1940: square roots of pairwise coprime
// non-squares are linearly independent), so a value is zero exactly when
// all its coordinates are. Unlike Calcium it never factors an integer (the
// base comes from gcds), which is what made Calcium slow on mesh ties.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "expr_arb.hpp"
#include "radical_field.hpp"

namespace systole::exact::detail {

namespace {
using Mask = std::uint32_t;
// Sparse element: Σ_S (num_S / den)·√b_S, terms sorted by S, no zero
// numerators, den > 0 and gcd(den, every num_S) = 1. One denominator for
// all terms: a product of elements is integer products only (with a
// rational per term, canonicalizing each product and sum would be most of
// the test's time, in GCDs).
struct Elem {
  mpz_class den = 1;
  std::vector<std::pair<Mask, mpz_class>> t;
  bool empty() const { return t.empty(); }
};

struct Field {
  std::vector<mpz_class> base;
  std::size_t max_terms;
  // Coefficients beyond this size (numerator and denominator bits) give up:
  // deep unfoldings' coefficients grow by each frame's bits.
  std::size_t max_bits;
  bool overflow = false;

  // Drops zero terms, divides out the common content (when `content`: sums
  // over a least common denominator rarely have any, products often), checks
  // the limits.
  void normalize(Elem& r, bool content = true) {
    auto zero = [](const auto& x) { return sgn(x.second) == 0; };
    if (std::any_of(r.t.begin(), r.t.end(), zero)) r.t.erase(std::remove_if(r.t.begin(), r.t.end(), zero), r.t.end());
    if (r.t.empty()) {
      r.den = 1;
      return;
    }
    if (content && r.den != 1) {
      mpz_class g = r.den;
      for (const auto& x : r.t) {
        if (g == 1) break;
        mpz_gcd(g.get_mpz_t(), g.get_mpz_t(), x.second.get_mpz_t());
      }
      if (g != 1) {
        mpz_divexact(r.den.get_mpz_t(), r.den.get_mpz_t(), g.get_mpz_t());
        for (auto& x : r.t) mpz_divexact(x.second.get_mpz_t(), x.second.get_mpz_t(), g.get_mpz_t());
      }
    }
    if (r.t.size() > max_terms) overflow = true;
    const std::size_t den_bits = mpz_sizeinbase(r.den.get_mpz_t(), 2);
    for (const auto& x : r.t)
      if (mpz_sizeinbase(x.second.get_mpz_t(), 2) + den_bits > max_bits) {
        overflow = true;
        return;
      }
  }
  static Elem from_rational(const Rational& q) {
    Elem r;
    if (sgn(q) == 0) return r;
    r.den = q.get_den();
    r.t.push_back({0, q.get_num()});
    return r;
  }
  // a ± b: over lcm(den_a, den_b), then a merge of the sorted terms.
  Elem add(const Elem& a, const Elem& b, bool negate_b) {
    if (b.empty()) return a;
    if (a.empty()) return negate_b ? neg(b) : b;
    Elem r;
    // The factors taking a and b to the common denominator (none when equal:
    // mesh ties mostly add values over the same power of two).
    const bool same = a.den == b.den;
    mpz_class fa, fb;
    if (same) {
      r.den = a.den;
    } else {
      mpz_class g;
      mpz_gcd(g.get_mpz_t(), a.den.get_mpz_t(), b.den.get_mpz_t());
      fa = b.den / g;
      fb = a.den / g;
      r.den = a.den * fa;
    }
    auto term_a = [&](const mpz_class& x) { return same ? x : mpz_class(x * fa); };
    auto term_b = [&](const mpz_class& x) {
      mpz_class y = same ? x : mpz_class(x * fb);
      if (negate_b) mpz_neg(y.get_mpz_t(), y.get_mpz_t());
      return y;
    };
    r.t.reserve(a.t.size() + b.t.size());
    size_t i = 0, j = 0;
    while (i < a.t.size() || j < b.t.size()) {
      if (j == b.t.size() || (i < a.t.size() && a.t[i].first < b.t[j].first)) {
        r.t.push_back({a.t[i].first, term_a(a.t[i].second)});
        ++i;
      } else if (i == a.t.size() || b.t[j].first < a.t[i].first) {
        r.t.push_back({b.t[j].first, term_b(b.t[j].second)});
        ++j;
      } else {
        mpz_class x = term_a(a.t[i].second);
        x += term_b(b.t[j].second);
        r.t.push_back({a.t[i].first, std::move(x)});
        ++i, ++j;
      }
    }
    normalize(r, false);
    return r;
  }
  static Elem neg(Elem a) {
    for (auto& x : a.t) x.second = -x.second;
    return a;
  }
  // Product: every pair of terms, sorted by subset, equal subsets combined.
  Elem mul(const Elem& a, const Elem& b) {
    if (a.empty() || b.empty()) return {};
    if (a.t.size() * b.t.size() > 64 * max_terms) {
      overflow = true;
      return {};
    }
    Elem r;
    r.den = a.den * b.den;
    r.t = multiply_terms(a.t, b.t, base);
    normalize(r);
    return r;
  }
  static Elem conj(const Elem& a, std::size_t j) {
    Elem r = a;
    for (auto& [m, q] : r.t)
      if (m >> j & 1) q = -q;
    return r;
  }
  // a / b: multiply by the conjugates of b until b is rational.
  Elem div(Elem a, Elem b) {
    for (std::size_t j = 0; j < base.size() && !overflow; ++j) {
      bool has = false;
      for (auto& x : b.t) has = has || (x.first >> j & 1);
      if (!has) continue;
      Elem c = conj(b, j);
      a = mul(a, c);
      b = mul(b, c);
    }
    if (overflow || b.empty()) {
      overflow = true;
      return {};
    }
    // b is rational now (its only term has S = ∅): a · den_b / num_b.
    const mpz_class& nb = b.t[0].second;
    a.den *= abs(nb);
    const mpz_class f = sgn(nb) < 0 ? mpz_class(-b.den) : b.den;
    for (auto& x : a.t) x.second *= f;
    normalize(a);
    return a;
  }
};
}  // namespace

// A square root whose radicand is not a rational node but evaluates to a
// rational in K (unfoldings of flat regions: squared distances computed in
// Q(√h_f) frames are rational) joins the radicands, and the evaluation
// restarts over the larger base (one round per level of such nesting: what
// depends on a newly found root waits for the next round).
namespace {
// The value of root in the smallest multiquadratic field found, or nullopt
// (unknown: too many radicals or terms, a truly nested root, a quotient by 0).
std::optional<Elem> field_value(const Node* root, const FieldLimits& lim, const Node** nested_at) {
  const int max_base = lim.max_base;
  std::vector<const Node*> order = topological_order(root);
  std::vector<mpz_class> radicands;
  for (const Node* n : order)
    if (n->op == Op::kSqrt && n->a->op == Op::kRational) radicands.push_back((*n->a->q).get_num() * (*n->a->q).get_den());
  std::unordered_map<const Node*, Rational> rational_radicand;  // nested square roots found to be of rationals
  for (int round = 0; round < 16; ++round) {
    Field F{coprime_base(radicands, static_cast<std::size_t>((std::min)(max_base, 31))), lim.max_terms, lim.max_bits};
    if (F.base.size() > static_cast<std::size_t>(max_base) || F.base.size() > 31) return std::nullopt;
    std::unordered_map<const Node*, Elem> val;
    val.reserve(order.size());
    std::unordered_set<const Node*> waiting;  // depends on a root found this round
    bool restart = false;
    for (const Node* n : order) {
      if ((n->a && waiting.count(n->a)) || (n->b && waiting.count(n->b))) {
        waiting.insert(n);
        continue;
      }
      Elem r;
      switch (n->op) {
        case Op::kRational: r = Field::from_rational(*n->q); break;
        case Op::kAdd: r = F.add(val[n->a], val[n->b], false); break;
        case Op::kSub: r = F.add(val[n->a], val[n->b], true); break;
        case Op::kMul: r = F.mul(val[n->a], val[n->b]); break;
        case Op::kDiv:
          if (val[n->b].empty()) return std::nullopt;  // division by zero: not ours to judge
          r = F.div(val[n->a], val[n->b]);
          break;
        case Op::kNeg: r = Field::neg(val[n->a]); break;
        case Op::kSqrt: {
          Rational q;
          if (n->a->op == Op::kRational) {
            q = *n->a->q;
          } else {
            auto known = rational_radicand.find(n);
            if (known != rational_radicand.end()) {
              q = known->second;
            } else {
              const Elem& x = val[n->a];
              if (x.t.size() > 1 || (x.t.size() == 1 && x.t[0].first != 0)) {  // truly nested
                if (nested_at) *nested_at = n;
                return std::nullopt;
              }
              q = x.empty() ? Rational(0) : Rational(x.t[0].second, x.den);
              q.canonicalize();
              if (sgn(q) < 0) return std::nullopt;
              rational_radicand.emplace(n, q);
              radicands.push_back(q.get_num() * q.get_den());
              restart = true;
              waiting.insert(n);
              continue;
            }
          }
          RadicalForm f = factor_radical(q, F.base);
          Mask m = 0;
          for (int j : f.odd) m |= Mask(1) << j;
          if (sgn(f.c) != 0) {
            r.den = f.c.get_den();
            r.t.push_back({m, f.c.get_num()});
          }
          break;
        }
      }
      if (F.overflow) return std::nullopt;
      val[n] = std::move(r);
    }
    if (!restart) return std::move(val[root]);
  }
  return std::nullopt;
}
}  // namespace

ZeroTest multiquadratic_zero_test(const Node* root, const FieldLimits& lim, const Node** nested_at) {
  const std::optional<Elem> v = field_value(root, lim, nested_at);
  if (!v) return ZeroTest::kUnknown;
  return v->empty() ? ZeroTest::kZero : ZeroTest::kNonzero;
}

std::optional<Rational> multiquadratic_rational(const Node* root, const FieldLimits& lim) {
  const std::optional<Elem> v = field_value(root, lim, nullptr);
  if (!v) return std::nullopt;
  if (v->empty()) return Rational(0);
  if (v->t.size() != 1 || v->t[0].first != 0) return std::nullopt;  // irrational
  Rational q(v->t[0].second, v->den);
  q.canonicalize();
  return q;
}

}  // namespace systole::exact::detail
