// Tie procedure, exact stage for square roots of rationals: arithmetic in
// K = Q(√b_1..√b_k), b_j a coprime base of the radicands (pairwise coprime,
// none a square). The products √b_S = Π_{j∈S} √b_j over subsets S form a
// basis of K over Q (Besicovitch 1940: square roots of pairwise coprime
// non-squares are linearly independent), so a value is zero exactly when
// all its coordinates are. Unlike Calcium it never factors an integer (the
// base comes from gcds), which is what made Calcium slow on mesh ties.
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

#include "expr_arb.hpp"

namespace systole::exact::detail {

namespace {
using Mask = std::uint32_t;
// Sparse element: (S, coefficient) sorted by S, no zero coefficients.
using Elem = std::vector<std::pair<Mask, Rational>>;

struct Field {
  std::vector<mpz_class> base;
  std::size_t max_terms;
  bool overflow = false;

  // Coefficients beyond this size make exact arithmetic slower than the
  // modular test (deep unfoldings): give up, the next stage takes over.
  static constexpr std::size_t kMaxBits = 8192;
  void check(const Elem& r) {
    if (r.size() > max_terms) overflow = true;
    for (const auto& t : r)
      if (mpz_sizeinbase(t.second.get_num_mpz_t(), 2) + mpz_sizeinbase(t.second.get_den_mpz_t(), 2) > kMaxBits) {
        overflow = true;
        return;
      }
  }
  // Sum of sorted elements: a merge (mesh ties have a handful of terms;
  // a hash map per operation was most of the test's cost).
  Elem add(const Elem& a, const Elem& b, bool negate_b) {
    Elem r;
    r.reserve(a.size() + b.size());
    size_t i = 0, j = 0;
    while (i < a.size() || j < b.size()) {
      if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
        r.push_back(a[i++]);
      } else if (i == a.size() || b[j].first < a[i].first) {
        r.push_back({b[j].first, negate_b ? Rational(-b[j].second) : b[j].second});
        ++j;
      } else {
        Rational q = negate_b ? Rational(a[i].second - b[j].second) : Rational(a[i].second + b[j].second);
        if (sgn(q) != 0) r.push_back({a[i].first, std::move(q)});
        ++i, ++j;
      }
    }
    check(r);
    return r;
  }
  // Product: every pair of terms, sorted by subset, equal subsets combined.
  Elem mul(const Elem& a, const Elem& b) {
    if (a.size() * b.size() > 64 * max_terms) {
      overflow = true;
      return {};
    }
    Elem all;
    all.reserve(a.size() * b.size());
    for (auto& [ma, qa] : a)
      for (auto& [mb, qb] : b) {
        Rational c = qa * qb;
        Mask both = ma & mb;
        for (std::size_t j = 0; both; ++j, both >>= 1)
          if (both & 1) c *= base[j];
        all.push_back({ma ^ mb, std::move(c)});
      }
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    Elem r;
    r.reserve(all.size());
    for (auto& t : all) {
      if (!r.empty() && r.back().first == t.first) r.back().second += t.second;
      else r.push_back(std::move(t));
    }
    r.erase(std::remove_if(r.begin(), r.end(), [](const auto& t) { return sgn(t.second) == 0; }), r.end());
    check(r);
    return r;
  }
  static Elem conj(const Elem& a, std::size_t j) {
    Elem r = a;
    for (auto& [m, q] : r)
      if (m >> j & 1) q = -q;
    return r;
  }
  // a / b: multiply by the conjugates of b until b is rational.
  Elem div(Elem a, Elem b) {
    for (std::size_t j = 0; j < base.size() && !overflow; ++j) {
      bool has = false;
      for (auto& t : b) has = has || (t.first >> j & 1);
      if (!has) continue;
      Elem c = conj(b, j);
      a = mul(a, c);
      b = mul(b, c);
    }
    if (overflow || b.empty()) {
      overflow = true;
      return {};
    }
    Rational inv = 1 / b[0].second;  // b is rational now: its only term has S = ∅
    for (auto& t : a) t.second *= inv;
    return a;
  }
};
}  // namespace

// A square root whose radicand is not a rational node but evaluates to a
// rational in K (unfoldings of flat regions: squared distances computed in
// Q(√h_f) frames are rational) joins the radicands, and the evaluation
// restarts over the larger base (one round per level of such nesting: what
// depends on a newly found root waits for the next round).
ZeroTest multiquadratic_zero_test(const Node* root, int max_base, std::size_t max_terms) {
  std::vector<const Node*> order = topological_order(root);
  std::vector<mpz_class> radicands;
  for (const Node* n : order)
    if (n->op == Op::kSqrt && n->a->op == Op::kRational) radicands.push_back((*n->a->q).get_num() * (*n->a->q).get_den());
  std::unordered_map<const Node*, Rational> rational_radicand;  // nested square roots found to be of rationals
  for (int round = 0; round < 16; ++round) {
    Field F{coprime_base(radicands, static_cast<std::size_t>((std::min)(max_base, 31))), max_terms};
    if (F.base.size() > static_cast<std::size_t>(max_base) || F.base.size() > 31) return ZeroTest::kUnknown;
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
        case Op::kRational:
          if (sgn(*n->q) != 0) r.push_back({0, *n->q});
          break;
        case Op::kAdd: r = F.add(val[n->a], val[n->b], false); break;
        case Op::kSub: r = F.add(val[n->a], val[n->b], true); break;
        case Op::kMul: r = F.mul(val[n->a], val[n->b]); break;
        case Op::kDiv:
          if (val[n->b].empty()) return ZeroTest::kUnknown;  // division by zero: not ours to judge
          r = F.div(val[n->a], val[n->b]);
          break;
        case Op::kNeg:
          r = val[n->a];
          for (auto& t : r) t.second = -t.second;
          break;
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
              if (x.size() > 1 || (x.size() == 1 && x[0].first != 0)) return ZeroTest::kUnknown;  // truly nested
              q = x.empty() ? Rational(0) : x[0].second;
              if (sgn(q) < 0) return ZeroTest::kUnknown;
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
          if (sgn(f.c) != 0) r.push_back({m, f.c});
          break;
        }
      }
      if (F.overflow) return ZeroTest::kUnknown;
      val[n] = std::move(r);
    }
    if (!restart) return val[root].empty() ? ZeroTest::kZero : ZeroTest::kNonzero;
  }
  return ZeroTest::kUnknown;
}

}  // namespace systole::exact::detail
