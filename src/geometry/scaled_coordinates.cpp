#include "scaled_coordinates.hpp"

#include <algorithm>
#include <unordered_map>

namespace systole::geometry::detail {

__extension__ typedef unsigned __int128 UInt128;

std::optional<ScaledCoordinates> scale_to_integers(const std::vector<Point3>& positions, const std::vector<Index>* which,
                                                   std::size_t max_denominator_bits) {
  const size_t n = which ? which->size() : positions.size();
  auto at = [&](size_t i) -> const Point3& { return positions[which ? static_cast<size_t>((*which)[i]) : i]; };
  ScaledCoordinates sc;
  // Coordinates read from decimal or binary files mostly have power-of-two
  // denominators (every double does): then the common denominator is the
  // largest of them and scaling is a shift, with no gcd (at 104K vertices
  // the lcm chain took most of the classification's time).
  bool dyadic = true;
  mp_bitcnt_t max_shift = 0;
  for (size_t i = 0; i < n && dyadic; ++i)
    for (const Rational& c : at(i)) {
      const mpz_srcptr den = c.get_den_mpz_t();
      const mp_bitcnt_t k = mpz_scan1(den, 0);
      if (mpz_sizeinbase(den, 2) != k + 1) dyadic = false;  // not a power of two
      max_shift = (std::max)(max_shift, k);
    }
  mpz_class& d = sc.denominator;
  if (dyadic) {
    mpz_mul_2exp(d.get_mpz_t(), d.get_mpz_t(), max_shift);
  } else {
    // few distinct denominators (decimal files: 10^k, halved by midpoints):
    // those already taken into D are remembered while they fit a word and
    // stay few, so the divisibility test runs once per distinct denominator
    // (once per coordinate, it was most of the conversion at 104K vertices)
    std::vector<unsigned long> seen;
    constexpr size_t kSeenMax = 64;
    for (size_t i = 0; i < n; ++i)
      for (const Rational& c : at(i)) {
        const mpz_srcptr den = c.get_den_mpz_t();
        const bool word = mpz_fits_ulong_p(den);
        if (word && std::find(seen.begin(), seen.end(), mpz_get_ui(den)) != seen.end()) continue;
        if (!mpz_divisible_p(d.get_mpz_t(), den)) {
          mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), den);
          if (mpz_sizeinbase(d.get_mpz_t(), 2) > max_denominator_bits) return std::nullopt;
        }
        if (word && seen.size() < kSeenMax) seen.push_back(mpz_get_ui(den));
      }
  }
  if (mpz_sizeinbase(d.get_mpz_t(), 2) > max_denominator_bits) return std::nullopt;
  // q·D for each coordinate q: a shift, or a product with D / den(q), kept
  // for each denominator that fits a machine word (a division per
  // coordinate was half the conversion's time).
  std::unordered_map<unsigned long, mpz_class> factors;  // den -> D / den
  mpz_class f;
  // The factor D / den(q) (the last one looked up is kept: neighbouring
  // coordinates mostly share a denominator).
  unsigned long last_den = 0;
  const mpz_class* last_factor = nullptr;
  auto factor_of = [&](const Rational& q) -> const mpz_class& {
    const mpz_srcptr den = q.get_den_mpz_t();
    if (!mpz_fits_ulong_p(den)) {
      mpz_divexact(f.get_mpz_t(), d.get_mpz_t(), den);
      return f;
    }
    const unsigned long key = mpz_get_ui(den);
    if (last_factor && key == last_den) return *last_factor;
    auto [it, fresh] = factors.try_emplace(key);
    if (fresh) mpz_divexact(it->second.get_mpz_t(), d.get_mpz_t(), den);
    last_den = key;
    last_factor = &it->second;
    return it->second;
  };
  auto scaled = [&](const Rational& q, mpz_class& out) {
    if (dyadic) {
      mpz_mul_2exp(out.get_mpz_t(), q.get_num_mpz_t(), max_shift - mpz_scan1(q.get_den_mpz_t(), 0));
      return;
    }
    mpz_mul(out.get_mpz_t(), q.get_num_mpz_t(), factor_of(q).get_mpz_t());
  };
  // q·D in a 128-bit integer when it is below 2^60 in magnitude. Word-sized
  // numerators and factors multiply in 128 bits (|num| < 2^63 and the factor
  // < 2^64: the product fits); GMP only for the rest.
  constexpr Int128 kSmall = Int128(1) << 60;
  auto scaled_small = [&](const Rational& q, Int128& out) {
    const mpz_srcptr num = q.get_num_mpz_t();
    if (mpz_fits_slong_p(num)) {
      const Int128 a = mpz_get_si(num);
      if (dyadic) {
        const mp_bitcnt_t shift = max_shift - mpz_scan1(q.get_den_mpz_t(), 0);
        if (shift < 60) {  // |a| < 2^63: the shifted value fits 128 bits
          out = a * (Int128(1) << shift);
          return out < kSmall && out > -kSmall;
        }
      } else if (const mpz_class& fac = factor_of(q); mpz_fits_ulong_p(fac.get_mpz_t())) {
        out = a * static_cast<Int128>(mpz_get_ui(fac.get_mpz_t()));
        return out < kSmall && out > -kSmall;
      }
    }
    mpz_class t;
    scaled(q, t);
    if (mpz_sizeinbase(t.get_mpz_t(), 2) >= 61) return false;
    out = static_cast<Int128>(t.get_si());
    return true;
  };
  // Straight into 128-bit integers while they are small; else (rare) GMP.
  sc.narrow.resize(n);
  for (size_t i = 0; i < n && sc.small; ++i)
    for (size_t c = 0; c < 3 && sc.small; ++c) sc.small = scaled_small(at(i)[c], sc.narrow[i][c]);
  if (!sc.small) {
    sc.narrow = {};
    sc.wide.resize(n);
    for (size_t i = 0; i < n; ++i)
      for (size_t c = 0; c < 3; ++c) scaled(at(i)[c], sc.wide[i][c]);
  }
  return sc;
}

void set_mpz(mpz_class& out, Int128 x) {
  const bool negative = x < 0;
  const UInt128 u = negative ? UInt128(0) - static_cast<UInt128>(x) : static_cast<UInt128>(x);
  const std::uint64_t words[2] = {static_cast<std::uint64_t>(u), static_cast<std::uint64_t>(u >> 64)};
  mpz_import(out.get_mpz_t(), 2, -1, sizeof(std::uint64_t), 0, 0, words);
  if (negative) mpz_neg(out.get_mpz_t(), out.get_mpz_t());
}

void squared_distance_scaled(const ScaledCoordinates& sc, size_t a, size_t b, mpz_class& out) {
  if (sc.small) {
    // differences below 2^62, squares below 2^124: the sum fits 128 bits
    Int128 s = 0;
    for (size_t c = 0; c < 3; ++c) {
      const Int128 d = sc.narrow[a][c] - sc.narrow[b][c];
      s += d * d;
    }
    set_mpz(out, s);
    return;
  }
  out = 0;
  mpz_class d;
  for (size_t c = 0; c < 3; ++c) {
    d = sc.wide[a][c] - sc.wide[b][c];
    mpz_addmul(out.get_mpz_t(), d.get_mpz_t(), d.get_mpz_t());
  }
}

}  // namespace systole::geometry::detail
