// Filtered, certified sign decisions on Expr values (DESIGN.md, Numbers §3-4).
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "systole/exact/expr.hpp"

namespace systole::exact {

/// How a sign was decided. Every method is a proof except kModular, which is
/// a probabilistic zero test and is counted separately.
enum class Method : std::uint8_t {
  kRational,   // the value folded to a rational number: exact
  kIdentical,  // both sides are the same graph node
  kInterval,   // double interval excluded zero
  kBall,       // Arb ball excluded zero at some precision
  kCalcium,    // Calcium proved the value is zero
  kModular,    // zero in several prime fields: declared a tie, probabilistic
  kField,      // exact arithmetic in Q(√b_1..√b_k) (square roots of rationals): exact
  kTower,      // nested square roots eliminated by squaring, then kField: exact
};
inline constexpr int kNumMethods = 8;
const char* method_name(Method m);

struct Decision {
  int sign = 0;  // -1, 0, +1
  Method method = Method::kRational;
  long bits = 0;  // Arb precision used (0 when not used)
  bool probabilistic() const { return method == Method::kModular; }
};

/// Counts of decisions by method since the last reset (process-wide).
struct DecisionCounters {
  std::uint64_t by_method[kNumMethods] = {};
  std::uint64_t total() const;
  std::uint64_t probabilistic() const { return by_method[static_cast<int>(Method::kModular)]; }
  std::uint64_t escalated() const;  // decisions that needed more than doubles
};
DecisionCounters& decision_counters();
void reset_decision_counters();

/// Tuning of the filter. Defaults follow DESIGN.md.
struct FilterOptions {
  long min_bits = 64;             // first Arb precision (plus the node depth)
  long cap_bits = 4096;           // precision after which a tie is suspected
  long hard_cap_bits = 1L << 16;  // refining a (believed) non-zero stops here (NumericLimit)
  int field_max_base = 31;        // multiquadratic exact test: at most this many independent radicals (31: all a term's 32-bit mask holds)
  std::size_t field_max_terms = 1024;  // ... and elements of at most this many terms
  std::size_t field_max_bits =
      8192;  // ... and coefficients of at most this many bits (they grow by each unfolding's bits; beyond, the modular test is faster)
  std::size_t field_max_terms_last_resort = 16384;  // ... once more, for a value still undecided at the cap with no exact verdict
  int nested_max_eliminations = 3;                  // at most this many nested square roots are removed by squaring (then the field test)
  std::size_t nested_max_nodes = 20000;             // ... in graphs of at most this many nodes
  int calcium_max_radicals = 8;                     // "small rank" for Calcium (square roots of rationals)
  int calcium_max_nested = 16;                      // the same when some radicand is itself irrational
  int modular_primes = 4;
  bool allow_probabilistic = true;  // if false, an undecided tie throws NumericLimit
};
FilterOptions& filter_options();
/// While one lives (on this thread), a tie the certified tests cannot settle
/// throws NumericLimit instead of going to the probabilistic test: for a
/// caller trying a proof, which can use no probabilistic answer and must not
/// count one.
class CertifiedOnlyScope {
 public:
  CertifiedOnlyScope();
  ~CertifiedOnlyScope();
  CertifiedOnlyScope(const CertifiedOnlyScope&) = delete;
  CertifiedOnlyScope& operator=(const CertifiedOnlyScope&) = delete;
};

/// Certified sign of x.
Decision decide_sign(const Expr& x);
inline int sign(const Expr& x) {
  return decide_sign(x).sign;
}
/// The same for a value its caller suspects to be zero (a certified double
/// enclosure of it contains 0; on meshes these are nearly always true ties):
/// the exact zero test runs before any refinement, which cannot settle a
/// zero. A non-zero value costs that test more.
Decision decide_sign_of_suspected_tie(const Expr& x);
/// x as a rational when it is one and exact arithmetic in the field of its
/// square roots of rationals shows it (e.g. (1292·√3)² + 5473²); nullopt
/// otherwise (irrational, or out of the field test's reach).
std::optional<Rational> as_rational(const Expr& x);
/// Certified sign of a - b.
Decision decide_compare(const Expr& a, const Expr& b);
inline int compare(const Expr& a, const Expr& b) {
  return decide_compare(a, b).sign;
}

}  // namespace systole::exact

namespace systole::exact {
/// Sign of a·√p + b·√q for p, q ≥ 0, decided without taking the square roots
/// (comparing a²p with b²q when the terms have opposite signs), so values of
/// a non-nested field stay non-nested and ties are decided soundly there.
int sign_sum_sqrt(const Expr& a, const Expr& p, const Expr& b, const Expr& q);
}  // namespace systole::exact
