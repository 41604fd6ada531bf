#include "systole/exact/rational.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "systole/errors.hpp"

namespace systole::exact {

namespace {
bool fail(std::string* why, const char* msg) {
  if (why) *why = msg;
  return false;
}

// Parses [+-]digits[.digits][(e|E)[+-]digits] into mantissa and exponent.
bool parse_decimal(std::string_view s, mpz_class& mant, long& exp10, std::string* why) {
  size_t i = 0;
  bool neg = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
  std::string digits;
  size_t int_digits = 0, frac_digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') digits += s[i++], ++int_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') digits += s[i++], ++frac_digits;
  }
  if (int_digits + frac_digits == 0) {
    std::string_view rest = s.substr(i);
    if (rest.find("nan") != std::string_view::npos || rest.find("NaN") != std::string_view::npos ||
        rest.find("NAN") != std::string_view::npos)
      return fail(why, "NaN is not a number systole accepts");
    if (rest.find("inf") != std::string_view::npos || rest.find("Inf") != std::string_view::npos ||
        rest.find("INF") != std::string_view::npos)
      return fail(why, "infinity is not a finite coordinate");
    return fail(why, "not a number");
  }
  long e = 0;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    size_t start = i;
    long v = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') {
      if (v > kMaxDecimalExponent) return fail(why, "decimal exponent out of range");
      v = v * 10 + (s[i++] - '0');
    }
    if (i == start) return fail(why, "missing exponent digits");
    e = eneg ? -v : v;
  }
  if (i != s.size()) return fail(why, "trailing characters after number");
  e -= static_cast<long>(frac_digits);
  if (e > kMaxDecimalExponent || e < -kMaxDecimalExponent) return fail(why, "decimal exponent out of range");
  mant.set_str(digits, 10);
  if (neg) mant = -mant;
  exp10 = e;
  return true;
}
}  // namespace

std::optional<Rational> parse_rational(std::string_view text, std::string* why) {
  size_t slash = text.find('/');
  if (slash != std::string_view::npos) {
    auto num = parse_rational(text.substr(0, slash), why);
    auto den = parse_rational(text.substr(slash + 1), why);
    if (!num || !den) return std::nullopt;
    if (sgn(*den) == 0) {
      fail(why, "zero denominator");
      return std::nullopt;
    }
    return Rational(*num / *den);
  }
  mpz_class mant;
  long e = 0;
  if (!parse_decimal(text, mant, e, why)) return std::nullopt;
  mpz_class p10;
  mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(e < 0 ? -e : e));
  Rational q;
  if (e >= 0) {
    q = Rational(mant * p10);
  } else {
    q = Rational(mant, p10);
    q.canonicalize();
  }
  return q;
}

Rational rational_from_double(double d) {
  if (!std::isfinite(d)) throw InvalidInput(std::isnan(d) ? "NaN is not a number systole accepts" : "infinite value");
  Rational q;
  mpq_set_d(q.get_mpq_t(), d);  // exact: every finite double is a dyadic rational
  return q;
}

void rational_enclosure(const Rational& q, double& lo, double& hi) {
  double d = q.get_d();  // truncates toward zero
  if (!std::isfinite(d) || std::fabs(d) > std::numeric_limits<double>::max()) {
    lo = -std::numeric_limits<double>::infinity();
    hi = std::numeric_limits<double>::infinity();
    return;
  }
  // Only a dyadic rational (denominator a power of two) can be a double:
  // the round trip, which allocates, is for those alone.
  const mpz_srcptr den = q.get_den_mpz_t();
  if (mpz_scan1(den, 0) + 1 == mpz_sizeinbase(den, 2)) {
    Rational back;
    mpq_set_d(back.get_mpq_t(), d);
    if (back == q) {
      lo = hi = d;
      return;
    }
  }
  lo = std::nextafter(d, -std::numeric_limits<double>::infinity());
  hi = std::nextafter(d, std::numeric_limits<double>::infinity());
}

double to_double(const Rational& q) {
  // mpq_get_d truncates; round to nearest through MPFR-free long division:
  // compare against the two neighbouring doubles exactly.
  double d = q.get_d();
  if (!std::isfinite(d)) return d;
  Rational qd = rational_from_double(d);
  if (qd == q) return d;
  double other =
      qd < q ? std::nextafter(d, std::numeric_limits<double>::infinity()) : std::nextafter(d, -std::numeric_limits<double>::infinity());
  if (!std::isfinite(other)) return d;
  Rational qo = rational_from_double(other);
  Rational e1 = abs(q - qd), e2 = abs(q - qo);
  return e2 < e1 ? other : d;
}

std::string double_text(double d) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, d);
  return std::string(buf, res.ptr);
}

std::string exact_text(const Rational& q) {
  return q.get_str();
}

bool rational_sqrt(const Rational& q, Rational* root) {
  if (sgn(q) < 0) return false;
  const mpz_class& n = q.get_num();
  const mpz_class& d = q.get_den();
  if (!mpz_perfect_square_p(n.get_mpz_t()) || !mpz_perfect_square_p(d.get_mpz_t())) return false;
  if (root) {
    mpz_class rn, rd;
    mpz_sqrt(rn.get_mpz_t(), n.get_mpz_t());
    mpz_sqrt(rd.get_mpz_t(), d.get_mpz_t());
    *root = Rational(rn, rd);
  }
  return true;
}

int sign_sum_sqrt(const Rational& a, const Rational& p, const Rational& b, const Rational& q) {
  // s1 = sign(a√p), s2 = sign(b√q); if they agree (or one vanishes) we are done,
  // otherwise compare a²p with b²q.
  int s1 = sgn(p) == 0 ? 0 : sgn(a);
  int s2 = sgn(q) == 0 ? 0 : sgn(b);
  if (s1 == 0) return s2;
  if (s2 == 0 || s1 == s2) return s1;
  Rational l = a * a * p, r = b * b * q;
  int c = cmp(l, r);
  return c == 0 ? 0 : (c > 0 ? s1 : s2);
}

}  // namespace systole::exact
