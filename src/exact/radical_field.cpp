#include "radical_field.hpp"

#include <algorithm>

namespace systole::exact::detail {

namespace {
bool perfect_square(const mpz_class& x, mpz_class* root) {
  if (sgn(x) < 0 || !mpz_perfect_square_p(x.get_mpz_t())) return false;
  mpz_sqrt(root->get_mpz_t(), x.get_mpz_t());
  return true;
}
}  // namespace

std::optional<RadicalField> RadicalField::of(const std::vector<mpz_class>& radicands, std::size_t max_generators) {
  RadicalField F;
  // class[i]: the generator of radicand i (-1: a perfect square)
  std::vector<int> cls(radicands.size(), -1);
  mpz_class root;
  for (std::size_t i = 0; i < radicands.size(); ++i) {
    const mpz_class& r = radicands[i];
    if (sgn(r) <= 0) return std::nullopt;
    if (perfect_square(r, &root)) continue;
    for (std::size_t j = 0; j < F.gens_.size() && cls[i] < 0; ++j)
      if (r == F.gens_[j] || perfect_square(r * F.gens_[j], &root)) {
        // one square class: its generator becomes the gcd of its members
        mpz_gcd(F.gens_[j].get_mpz_t(), F.gens_[j].get_mpz_t(), r.get_mpz_t());
        cls[i] = static_cast<int>(j);
      }
    if (cls[i] < 0) {
      if (F.gens_.size() >= max_generators || F.gens_.size() >= 31) return std::nullopt;
      F.gens_.push_back(r);
      cls[i] = static_cast<int>(F.gens_.size() - 1);
    }
  }
  for (std::size_t i = 0; i < radicands.size(); ++i) {
    if (cls[i] < 0) {
      perfect_square(radicands[i], &root);
      F.roots_.push_back(integer(root));
      continue;
    }
    // r = c²·g: r/g is a perfect square (r = q·a², g = q·gcd(a's)²)
    const mpz_class& g = F.gens_[static_cast<std::size_t>(cls[i])];
    const mpz_class quotient = radicands[i] / g;
    if (quotient * g != radicands[i] || !perfect_square(quotient, &root)) return std::nullopt;  // not expected
    F.roots_.push_back(Elem{{{Mask(1) << cls[i], root}}});
  }
  return F;
}

RadicalField::Elem RadicalField::integer(const mpz_class& c) {
  Elem r;
  if (sgn(c) != 0) r.t.push_back({0, c});
  return r;
}

namespace {
// a + sign·b, terms merged by subset
RadicalField::Elem combine(const RadicalField::Elem& a, const RadicalField::Elem& b, bool negate_b) {
  RadicalField::Elem r;
  r.t.reserve(a.t.size() + b.t.size());
  std::size_t i = 0, j = 0;
  while (i < a.t.size() || j < b.t.size()) {
    if (j == b.t.size() || (i < a.t.size() && a.t[i].first < b.t[j].first)) {
      r.t.push_back(a.t[i++]);
    } else if (i == a.t.size() || b.t[j].first < a.t[i].first) {
      r.t.push_back(b.t[j++]);
      if (negate_b) mpz_neg(r.t.back().second.get_mpz_t(), r.t.back().second.get_mpz_t());
    } else {
      mpz_class c = a.t[i].second;
      if (negate_b)
        c -= b.t[j].second;
      else
        c += b.t[j].second;
      if (sgn(c) != 0) r.t.push_back({a.t[i].first, std::move(c)});
      ++i, ++j;
    }
  }
  return r;
}
}  // namespace

RadicalField::Elem RadicalField::add(const Elem& a, const Elem& b) {
  return combine(a, b, false);
}
RadicalField::Elem RadicalField::sub(const Elem& a, const Elem& b) {
  return combine(a, b, true);
}

RadicalField::Elem RadicalField::scale(const Elem& a, const mpz_class& k) {
  if (sgn(k) == 0) return {};
  Elem r = a;
  for (auto& term : r.t) term.second *= k;
  return r;
}

Terms multiply_terms(const Terms& a, const Terms& b, const std::vector<mpz_class>& base) {
  Terms all;
  all.reserve(a.size() * b.size());
  for (const auto& [ma, ca] : a)
    for (const auto& [mb, cb] : b) {
      mpz_class c = ca * cb;
      // √b_S·√b_T = (Π_{S∩T} b_j)·√b_{S△T}
      for (std::uint32_t both = ma & mb; both; both &= both - 1) c *= base[static_cast<std::size_t>(__builtin_ctz(both))];
      all.push_back({ma ^ mb, std::move(c)});
    }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  Terms r;
  r.reserve(all.size());
  for (auto& x : all) {
    if (!r.empty() && r.back().first == x.first)
      r.back().second += x.second;
    else
      r.push_back(std::move(x));
  }
  r.erase(std::remove_if(r.begin(), r.end(), [](const auto& x) { return sgn(x.second) == 0; }), r.end());
  return r;
}

RadicalField::Elem RadicalField::mul(const Elem& a, const Elem& b) const {
  if (overflow_ || a.t.size() * b.t.size() > kMaxProducts) {
    overflow_ = true;
    return {};
  }
  return Elem{multiply_terms(a.t, b.t, gens_)};
}

}  // namespace systole::exact::detail
