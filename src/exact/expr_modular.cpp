// Modular zero test for expressions whose radicals are square roots of
// rationals (DESIGN.md, Numbers §4).
//
// Why it is sound when it says "non-zero": the radicands are rewritten over a
// coprime base b_1..b_k (pairwise coprime, none a perfect square), whose
// square roots are multiplicatively independent modulo squares, so K =
// Q(√b_1..√b_k) has degree 2^k and *every* choice of square roots of the b_j
// in F_{p²} (p ≡ 3 mod 4, where every element of F_p has a square root) is
// the reduction of K modulo some prime above p. A value that is zero in K is
// zero under every such reduction; so one non-zero image proves ≠ 0.
// Zero images for several primes and random root choices declare a tie,
// flagged probabilistic by the caller.
//
// Nested radicals √α (α itself irrational) get a random root of α's image in
// F_{p²} (primes where that image is not a square are skipped). When α is
// not a square in the field generated below it, both roots are consistent
// and the argument above holds; when it is, one root is inconsistent, so a
// "non-zero" verdict is not a proof there: the caller only uses it to keep
// refining with Arb, and a value that never separates from zero ends as a
// NumericLimit, never as a wrong sign.
#include <algorithm>
#include <map>
#include <unordered_map>

#include "expr_arb.hpp"

namespace systole::exact::detail {

namespace {
using u64 = unsigned long long;
__extension__ using u128 = unsigned __int128;  // GCC/Clang extension: 64×64→128-bit products

struct Fp2 {
  u64 a = 0, b = 0;  // a + b·i, i² = -1
};

// F_{p⁴} = F_{p²}[j]/(j² - ν), ν a non-square of F_{p²}: every element of
// F_{p²} has a square root here, which covers one level of nesting (square
// roots of field elements of Q(√b_1..√b_k), e.g. geodesic distances).
struct Fp4 {
  Fp2 a, b;  // a + b·j
};

struct Field {
  u64 p;  // a prime just below 2^61
  Fp2 nu{0, 0};
  u64 c = (u64{1} << 61) - p;  // 2^61 ≡ c (mod p), c small
  u64 add(u64 x, u64 y) const {
    u64 s = x + y;
    return s >= p ? s - p : s;
  }
  u64 sub(u64 x, u64 y) const { return x >= y ? x - y : x + p - y; }
  // x·y mod p by folding at 2^61 (a 128-bit division is a library call)
  u64 mul(u64 x, u64 y) const {
    constexpr u64 kLow = (u64{1} << 61) - 1;
    u128 t = static_cast<u128>(x) * y;
    t = (t >> 61) * c + (t & kLow);
    t = (t >> 61) * c + (t & kLow);
    u64 r = static_cast<u64>(t);
    while (r >= p) r -= p;
    return r;
  }
  u64 pow(u64 x, u64 e) const {
    u64 r = 1;
    while (e) {
      if (e & 1) r = mul(r, x);
      x = mul(x, x);
      e >>= 1;
    }
    return r;
  }
  u64 inv(u64 x) const { return pow(x, p - 2); }
  Fp2 add(Fp2 x, Fp2 y) const { return {add(x.a, y.a), add(x.b, y.b)}; }
  Fp2 sub(Fp2 x, Fp2 y) const { return {sub(x.a, y.a), sub(x.b, y.b)}; }
  Fp2 mul(Fp2 x, Fp2 y) const { return {sub(mul(x.a, y.a), mul(x.b, y.b)), add(mul(x.a, y.b), mul(x.b, y.a))}; }
  bool zero(Fp2 x) const { return x.a == 0 && x.b == 0; }
  // (a+bi)^-1 = (a-bi)/(a²+b²); a²+b² ≠ 0 for x ≠ 0 because -1 is a non-residue.
  Fp2 inv(Fp2 x) const {
    u64 n = add(mul(x.a, x.a), mul(x.b, x.b));
    u64 ni = inv(n);
    return {mul(x.a, ni), mul(sub(0, x.b), ni)};
  }
  // A square root of x ∈ F_p inside F_{p²}.
  Fp2 sqrt_fp(u64 x) const {
    u64 r = pow(x, (p + 1) / 4);
    if (mul(r, r) == x) return {r, 0};
    u64 s = pow(sub(0, x), (p + 1) / 4);  // -x is a residue
    return {0, s};
  }
  bool is_qr(u64 x) const { return x == 0 || pow(x, (p - 1) / 2) == 1; }
  // A square root of x ∈ F_{p²}, if x is a square there (x is a square iff
  // its norm a² + b² is a square in F_p).
  bool sqrt_fp2(Fp2 x, Fp2& out) const {
    if (x.b == 0) {
      out = sqrt_fp(x.a);
      return true;
    }
    u64 n = add(mul(x.a, x.a), mul(x.b, x.b));
    if (!is_qr(n)) return false;
    u64 r = pow(n, (p + 1) / 4);
    u64 half = inv(2);
    u64 c2 = mul(add(x.a, r), half);
    if (!is_qr(c2)) c2 = mul(sub(x.a, r), half);
    if (!is_qr(c2) || c2 == 0) return false;
    u64 root = pow(c2, (p + 1) / 4);
    u64 d = mul(x.b, inv(add(root, root)));
    Fp2 y{root, d};
    Fp2 yy = mul(y, y);
    if (yy.a != x.a || yy.b != x.b) return false;
    out = y;
    return true;
  }
  bool is_square_fp2(Fp2 x) const { return is_qr(add(mul(x.a, x.a), mul(x.b, x.b))); }
  void find_nu() {
    for (u64 k = 1;; ++k) {
      Fp2 cand{k, 1};
      if (!is_square_fp2(cand)) {
        nu = cand;
        return;
      }
    }
  }
  Fp4 add(Fp4 x, Fp4 y) const { return {add(x.a, y.a), add(x.b, y.b)}; }
  Fp4 sub(Fp4 x, Fp4 y) const { return {sub(x.a, y.a), sub(x.b, y.b)}; }
  Fp4 mul(Fp4 x, Fp4 y) const { return {add(mul(x.a, y.a), mul(mul(x.b, y.b), nu)), add(mul(x.a, y.b), mul(x.b, y.a))}; }
  bool zero(Fp4 x) const { return zero(x.a) && zero(x.b); }
  // (a + bj)^-1 = (a - bj)/(a² - b²ν); the norm is non-zero for x ≠ 0.
  Fp4 inv(Fp4 x) const {
    Fp2 n = sub(mul(x.a, x.a), mul(mul(x.b, x.b), nu));
    Fp2 ni = inv(n);
    return {mul(x.a, ni), mul(sub(Fp2{}, x.b), ni)};
  }
  // Square root of an element of the subfield F_{p²} (b = 0), inside F_{p⁴}.
  bool sqrt_fp4(Fp4 x, Fp4& out) const {
    if (!zero(x.b)) return false;  // deeper nesting: not covered
    Fp2 r;
    if (sqrt_fp2(x.a, r)) {
      out = {r, Fp2{}};
      return true;
    }
    // x/ν is a square, and √x = √(x/ν)·j
    if (!sqrt_fp2(mul(x.a, inv(nu)), r)) return false;
    out = {Fp2{}, r};
    return true;
  }
  bool reduce(const mpz_class& z, u64& out) const {
    mpz_class m;
    mpz_fdiv_r_ui(m.get_mpz_t(), z.get_mpz_t(), p);
    out = mpz_get_ui(m.get_mpz_t());
    return true;
  }
  bool reduce(const Rational& q, u64& out) const {
    u64 n, d;
    reduce(q.get_num(), n);
    reduce(q.get_den(), d);
    if (d == 0) return false;
    out = mul(n, inv(d));
    return true;
  }
};

const std::vector<u64>& primes_3_mod_4() {
  static std::vector<u64> ps = [] {
    std::vector<u64> out;
    mpz_class c = (mpz_class(1) << 61) - 1;
    while (out.size() < 16) {
      if (mpz_fdiv_ui(c.get_mpz_t(), 4) == 3 && mpz_probab_prime_p(c.get_mpz_t(), 40)) out.push_back(mpz_get_ui(c.get_mpz_t()));
      c -= 2;
    }
    return out;
  }();
  return ps;
}

}  // namespace

std::vector<mpz_class> coprime_base(std::vector<mpz_class> xs, std::size_t limit) {
  // Equal radicands are common (faces of one subdivided triangle): once each.
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<mpz_class> base;
  // The product of the base: one gcd with it shows x coprime to every
  // element (the usual case) in time linear in the product's size, where
  // pairwise gcds took time quadratic in the number of radicands (long
  // unfoldings: hundreds of faces).
  mpz_class product = 1;
  auto rebuild = [&] {
    product = 1;
    for (const mpz_class& b : base) product *= b;
  };
  while (!xs.empty()) {
    mpz_class x = xs.back();
    xs.pop_back();
    if (x == 1) continue;
    if (gcd(x, product) == 1) {
      base.push_back(x);
      product *= x;
      if (base.size() > limit) return base;  // the base never shrinks: already too large
      continue;
    }
    for (size_t i = 0; i < base.size(); ++i) {
      mpz_class g = gcd(x, base[i]);
      if (g == 1) continue;
      mpz_class b = base[i];
      base.erase(base.begin() + static_cast<long>(i));
      xs.push_back(g);
      xs.push_back(b / g);
      xs.push_back(x / g);
      break;
    }
    rebuild();
  }
  // A perfect square base element is replaced by its root (exponents double).
  for (auto& b : base) {
    while (mpz_perfect_square_p(b.get_mpz_t()) && b > 1) mpz_sqrt(b.get_mpz_t(), b.get_mpz_t());
  }
  return base;
}

// √(n/d) = √(n·d)/d = c · Π √b_j over the odd exponents.
RadicalForm factor_radical(const Rational& q, const std::vector<mpz_class>& base) {
  mpz_class n = q.get_num() * q.get_den();
  mpz_class square_part = 1;
  RadicalForm f;
  for (size_t j = 0; j < base.size(); ++j) {
    int e = 0;
    while (mpz_divisible_p(n.get_mpz_t(), base[j].get_mpz_t())) {
      n /= base[j];
      ++e;
    }
    for (int k = 0; k < e / 2; ++k) square_part *= base[j];
    if (e % 2) f.odd.push_back(static_cast<int>(j));
  }
  // n == 1 now (every factor came from the base)
  f.c = Rational(square_part, q.get_den());
  f.c.canonicalize();
  return f;
}

namespace {
// Forms of many radicals over one coprime base, without the quadratic cost of
// the general construction: small prime factors by trial division; the cofactors join the
// base through their running product, so only a cofactor sharing a factor
// with the base (tens per test, large primes shared by two faces' 16A²)
// scans it and splits what it meets; and a radicand is factored over the
// elements that splits produced only when its cofactor did not survive whole.
std::vector<RadicalForm> radical_forms(const std::vector<Rational>& qs, std::vector<mpz_class>& base) {
  static const std::vector<unsigned long> small = [] {
    std::vector<unsigned long> ps;
    for (unsigned long n = 2; n < 256; ++n) {
      bool prime = true;
      for (unsigned long d = 2; d * d <= n; ++d) prime = prime && n % d != 0;
      if (prime) ps.push_back(n);
    }
    return ps;
  }();
  std::vector<RadicalForm> forms(qs.size());
  auto general = [&] {
    std::vector<mpz_class> radicands;
    for (const Rational& q : qs) radicands.push_back(q.get_num() * q.get_den());
    base = coprime_base(radicands);
    for (size_t i = 0; i < qs.size(); ++i) forms[i] = factor_radical(qs[i], base);
    return forms;
  };
  std::vector<mpz_class> cofactor(qs.size());
  std::vector<std::vector<std::pair<size_t, int>>> small_exp(qs.size());
  for (size_t i = 0; i < qs.size(); ++i) {
    mpz_class n = qs[i].get_num() * qs[i].get_den();
    if (n < 0) return general();  // not a real root: not ours to shortcut
    if (n != 0)
      for (size_t k = 0; k < small.size(); ++k) {
        int e = 0;
        while (mpz_divisible_ui_p(n.get_mpz_t(), small[k])) {
          mpz_divexact_ui(n.get_mpz_t(), n.get_mpz_t(), small[k]);
          ++e;
        }
        if (e) small_exp[i].push_back({k, e});
      }
    cofactor[i] = n;
  }
  // The cofactors' coprime base.
  std::vector<mpz_class> big;
  std::vector<char> derived;  // produced by a split (else an input cofactor, whole)
  mpz_class product = 1;
  std::vector<std::pair<mpz_class, bool>> pending;
  {
    std::vector<mpz_class> distinct(cofactor);
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
    for (mpz_class& c : distinct) pending.push_back({std::move(c), false});
  }
  while (!pending.empty()) {
    auto [y, from_split] = std::move(pending.back());
    pending.pop_back();
    if (y <= 1) continue;
    while (mpz_perfect_square_p(y.get_mpz_t())) mpz_sqrt(y.get_mpz_t(), y.get_mpz_t()), from_split = true;
    if (gcd(y, product) == 1) {
      product *= y;
      big.push_back(std::move(y));
      derived.push_back(from_split);
      continue;
    }
    for (size_t k = 0; k < big.size(); ++k) {
      mpz_class g = gcd(y, big[k]);
      if (g == 1) continue;
      mpz_class b = std::move(big[k]);
      big.erase(big.begin() + static_cast<long>(k));
      derived.erase(derived.begin() + static_cast<long>(k));
      pending.push_back({g, true});
      pending.push_back({b / g, true});
      pending.push_back({y / g, true});
      break;
    }
    product = 1;
    for (const mpz_class& b : big) product *= b;
  }
  std::map<mpz_class, long> whole;  // input cofactors that are base elements as they are
  std::vector<long> pieces;         // elements from splits
  for (size_t k = 0; k < big.size(); ++k) {
    if (derived[k])
      pieces.push_back(static_cast<long>(k));
    else
      whole.emplace(big[k], static_cast<long>(k));
  }
  // The base: the small primes used, then the cofactors' base.
  base.clear();
  std::vector<long> small_pos(small.size(), -1);
  for (size_t i = 0; i < qs.size(); ++i)
    for (auto [k, e] : small_exp[i])
      if (small_pos[k] < 0) small_pos[k] = static_cast<long>(base.size()), base.emplace_back(small[k]);
  const long offset = static_cast<long>(base.size());
  for (const mpz_class& b : big) base.push_back(b);
  for (size_t i = 0; i < qs.size(); ++i) {
    RadicalForm& f = forms[i];
    if (cofactor[i] == 0) {
      f.c = 0;
      continue;
    }
    mpz_class square_part = 1;
    auto take = [&](long pos, int e) {
      mpz_class h;
      mpz_pow_ui(h.get_mpz_t(), base[static_cast<size_t>(pos)].get_mpz_t(), static_cast<unsigned long>(e / 2));
      square_part *= h;
      if (e % 2) f.odd.push_back(static_cast<int>(pos));
    };
    for (auto [k, e] : small_exp[i]) take(small_pos[k], e);
    mpz_class c = cofactor[i];
    if (auto it = whole.find(c); it != whole.end()) {
      take(offset + it->second, 1);
    } else {
      for (long k : pieces) {
        int e = 0;
        while (c != 1 && mpz_divisible_p(c.get_mpz_t(), big[static_cast<size_t>(k)].get_mpz_t())) c /= big[static_cast<size_t>(k)], ++e;
        if (e) take(offset + k, e);
      }
      if (c != 1) return general();  // cannot happen (every factor is in the base); stay safe
    }
    std::sort(f.odd.begin(), f.odd.end());
    f.c = Rational(square_part, qs[i].get_den());
    f.c.canonicalize();
  }
  return forms;
}
}  // namespace

ZeroTest modular_zero_test(const Node* root, int primes) {
  std::vector<const Node*> order = topological_order(root);
  std::vector<const Node*> roots_of_rationals;
  std::vector<Rational> radicands;
  for (const Node* n : order) {
    if (n->op != Op::kSqrt || n->a->op != Op::kRational) continue;
    roots_of_rationals.push_back(n);
    radicands.push_back(*n->a->q);
  }
  std::vector<mpz_class> base;
  std::vector<RadicalForm> form_list = radical_forms(radicands, base);
  std::unordered_map<const Node*, RadicalForm> forms;
  for (size_t i = 0; i < roots_of_rationals.size(); ++i) forms[roots_of_rationals[i]] = std::move(form_list[i]);

  const auto& ps = primes_3_mod_4();
  u64 rng = 0x243f6a8885a308d3ULL ^ root->serial;
  int used = 0;
  for (size_t pi = 0; pi < ps.size() && used < primes; ++pi) {
    Field F{ps[pi]};
    F.find_nu();
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    const u64 seed = rng;
    std::vector<Fp2> roots(base.size());
    bool ok = true;
    for (size_t j = 0; j < base.size() && ok; ++j) {
      u64 bj;
      F.reduce(base[j], bj);
      roots[j] = F.sqrt_fp(bj);
      rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
      if (rng & 1) roots[j] = F.sub(Fp2{}, roots[j]);
    }
    std::unordered_map<const Node*, Fp4> val;
    auto lift = [](Fp2 x) { return Fp4{x, Fp2{}}; };
    for (const Node* n : order) {
      Fp4 r;
      switch (n->op) {
        case Op::kRational: {
          u64 v;
          if (!F.reduce((*n->q), v)) ok = false;
          r = lift({v, 0});
          break;
        }
        case Op::kAdd: r = F.add(val[n->a], val[n->b]); break;
        case Op::kSub: r = F.sub(val[n->a], val[n->b]); break;
        case Op::kMul: r = F.mul(val[n->a], val[n->b]); break;
        case Op::kDiv: {
          Fp4 d = val[n->b];
          if (F.zero(d)) {
            ok = false;
            break;
          }
          r = F.mul(val[n->a], F.inv(d));
          break;
        }
        case Op::kNeg: r = F.sub(Fp4{}, val[n->a]); break;
        case Op::kSqrt: {
          if (n->a->op != Op::kRational) {
            // Nested radical: a square root of the radicand's image in F_{p⁴}.
            // If the radicand happens to be a square in the field below, only
            // one of the two roots is consistent, so a non-zero image here is
            // not a proof; the caller verifies by refinement (see header).
            Fp4 x = val[n->a];
            if (!F.sqrt_fp4(x, r)) {
              ok = false;
              break;
            }
            // The root is a function of the radicand's image only, so equal
            // radicands built by different graphs (the same distance reached
            // two ways) get the same root; which of the two roots varies
            // from prime to prime.
            u64 first = r.a.a ? r.a.a : r.a.b ? r.a.b : r.b.a ? r.b.a : r.b.b;
            if (first > F.p / 2) r = F.sub(Fp4{}, r);
            u64 hsh = (x.a.a * 0x9e3779b97f4a7c15ULL) ^ (x.a.b * 0xc2b2ae3d27d4eb4fULL) ^ seed;
            hsh ^= hsh >> 31;
            if (hsh & 1) r = F.sub(Fp4{}, r);
            break;
          }
          const RadicalForm& f = forms[n];
          u64 c;
          if (!F.reduce(f.c, c)) {
            ok = false;
            break;
          }
          Fp2 rr{c, 0};
          for (int j : f.odd) rr = F.mul(rr, roots[static_cast<size_t>(j)]);
          r = lift(rr);
          break;
        }
      }
      if (!ok) break;
      val[n] = r;
    }
    if (!ok) continue;  // this prime divides a denominator: try the next one
    ++used;
    if (!F.zero(val[root])) return ZeroTest::kNonzero;
  }
  return used >= (std::min)(primes, 2) ? ZeroTest::kZero : ZeroTest::kUnknown;
}

}  // namespace systole::exact::detail
