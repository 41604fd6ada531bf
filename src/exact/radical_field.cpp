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

RadicalField::Elem RadicalField::rational(const Rational& q) {
  Elem r;
  if (sgn(q) != 0) r.t.push_back({0, q});
  return r;
}

std::optional<RadicalField::Elem> RadicalField::sqrt(const Rational& q) {
  if (sgn(q) < 0) return std::nullopt;
  if (sgn(q) == 0) return Elem{};
  // √(n/d) = √(n·d) / d (q canonical: d > 0)
  const mpz_class key = q.get_num() * q.get_den();
  const Rational over_d(mpz_class(1), q.get_den());
  mpz_class root;
  if (perfect_square(key, &root)) return rational(Rational(root) * over_d);
  for (std::size_t j = 0; j < gens_.size(); ++j) {
    if (key == gens_[j]) return Elem{{{Mask(1) << j, over_d}}};
    // key·g_j = s²: √key = s / √g_j = (s / g_j)·√g_j
    if (perfect_square(key * gens_[j], &root)) {
      Rational c(root, gens_[j]);
      c.canonicalize();
      return Elem{{{Mask(1) << j, c * over_d}}};
    }
  }
  if (gens_.size() >= max_ || gens_.size() >= 31) return std::nullopt;
  gens_.push_back(key);
  return Elem{{{Mask(1) << (gens_.size() - 1), over_d}}};
}

RadicalField::Elem RadicalField::add(const Elem& a, const Elem& b) {
  Elem r;
  r.t.reserve(a.t.size() + b.t.size());
  std::size_t i = 0, j = 0;
  while (i < a.t.size() || j < b.t.size()) {
    if (j == b.t.size() || (i < a.t.size() && a.t[i].first < b.t[j].first)) {
      r.t.push_back(a.t[i++]);
    } else if (i == a.t.size() || b.t[j].first < a.t[i].first) {
      r.t.push_back(b.t[j++]);
    } else {
      Rational c = a.t[i].second + b.t[j].second;
      if (sgn(c) != 0) r.t.push_back({a.t[i].first, std::move(c)});
      ++i, ++j;
    }
  }
  return r;
}

RadicalField::Elem RadicalField::sub(const Elem& a, const Elem& b) { return add(a, scale(b, Rational(-1))); }

RadicalField::Elem RadicalField::scale(const Elem& a, const Rational& q) {
  if (sgn(q) == 0) return {};
  Elem r = a;
  for (auto& term : r.t) term.second *= q;
  return r;
}

RadicalField::Elem RadicalField::mul(const Elem& a, const Elem& b) const {
  std::vector<std::pair<Mask, Rational>> all;
  all.reserve(a.t.size() * b.t.size());
  for (const auto& [ma, ca] : a.t)
    for (const auto& [mb, cb] : b.t) {
      Rational c = ca * cb;
      // √g_S·√g_T = (Π_{S∩T} g_j)·√g_{S△T}
      for (Mask both = ma & mb; both; both &= both - 1) c *= gens_[static_cast<std::size_t>(__builtin_ctz(both))];
      all.push_back({ma ^ mb, std::move(c)});
    }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  Elem r;
  for (auto& x : all) {
    if (!r.t.empty() && r.t.back().first == x.first) r.t.back().second += x.second;
    else r.t.push_back(std::move(x));
  }
  r.t.erase(std::remove_if(r.t.begin(), r.t.end(), [](const auto& x) { return sgn(x.second) == 0; }), r.t.end());
  return r;
}

}  // namespace systole::exact::detail
