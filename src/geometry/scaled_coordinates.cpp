#include "scaled_coordinates.hpp"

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
  for (size_t i = 0; i < n; ++i)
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
    // few distinct denominators (decimal files: 10^k, halved by midpoints)
    for (size_t i = 0; i < n; ++i)
      for (const Rational& c : at(i))
        if (!mpz_divisible_p(d.get_mpz_t(), c.get_den_mpz_t())) {
          mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), c.get_den_mpz_t());
          if (mpz_sizeinbase(d.get_mpz_t(), 2) > max_denominator_bits) return std::nullopt;
        }
  }
  if (mpz_sizeinbase(d.get_mpz_t(), 2) > max_denominator_bits) return std::nullopt;
  // q·D for each coordinate q: a shift, or a product with D / den(q), kept
  // for each denominator that fits a machine word (a division per
  // coordinate was half the conversion's time).
  std::unordered_map<unsigned long, mpz_class> factors;  // den -> D / den
  mpz_class f;
  auto scaled = [&](const Rational& q, mpz_class& out) {
    if (dyadic) {
      mpz_mul_2exp(out.get_mpz_t(), q.get_num_mpz_t(), max_shift - mpz_scan1(q.get_den_mpz_t(), 0));
      return;
    }
    const mpz_class* fac = &f;
    if (mpz_fits_ulong_p(q.get_den_mpz_t())) {
      auto [it, fresh] = factors.try_emplace(mpz_get_ui(q.get_den_mpz_t()));
      if (fresh) mpz_divexact(it->second.get_mpz_t(), d.get_mpz_t(), q.get_den_mpz_t());
      fac = &it->second;
    } else {
      mpz_divexact(f.get_mpz_t(), d.get_mpz_t(), q.get_den_mpz_t());
    }
    mpz_mul(out.get_mpz_t(), q.get_num_mpz_t(), fac->get_mpz_t());
  };
  // Straight into 128-bit integers while they are small; else (rare) GMP.
  sc.narrow.resize(n);
  mpz_class t;
  for (size_t i = 0; i < n && sc.small; ++i)
    for (size_t c = 0; c < 3 && sc.small; ++c) {
      scaled(at(i)[c], t);
      sc.small = mpz_sizeinbase(t.get_mpz_t(), 2) < 61;
      if (sc.small) sc.narrow[i][c] = static_cast<Int128>(t.get_si());
    }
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
