// Exact rationals (GMP mpq) for input data: decimal text is parsed exactly
// ("0.1" is 1/10) and binary floats are converted exactly. Predicates on
// input data are written without square roots and decided here (DESIGN.md,
// Numbers §1).
#pragma once
#include <gmpxx.h>

#include <optional>
#include <string>
#include <string_view>

namespace systole::exact {

using Rational = mpq_class;

/// Largest |decimal exponent| accepted in text ("1e300" is fine; "1e99999"
/// is refused rather than allocating a huge integer).
inline constexpr long kMaxDecimalExponent = 100000;

/// Parses a decimal number ("-12", "3.25", "1e-300", ".5", "2/3") exactly.
/// Returns nullopt with a reason if the text is not a finite number.
std::optional<Rational> parse_rational(std::string_view text, std::string* why = nullptr);

/// Exact value of a finite double. Throws InvalidInput for NaN or infinity.
Rational rational_from_double(double d);

/// Nearest double (round to nearest).
double to_double(const Rational& q);

/// An enclosure [lo, hi] of q in doubles: q's double when it is one, else
/// the doubles on either side of its truncation (infinite ends past the
/// double range). Independent of the FPU rounding mode.
void rational_enclosure(const Rational& q, double& lo, double& hi);

/// Shortest decimal text that reads back as the same double (for writers of
/// text formats, where the exact rational is not representable).
std::string double_text(double d);

/// Exact text: "p/q" or "p".
std::string exact_text(const Rational& q);

/// True and sets root when q is the square of a rational.
bool rational_sqrt(const Rational& q, Rational* root);

/// Sign of a·√p + b·√q for rationals a, b and p, q ≥ 0, decided exactly by
/// comparing squares (no square root is taken).
int sign_sum_sqrt(const Rational& a, const Rational& p, const Rational& b, const Rational& q);

}  // namespace systole::exact
