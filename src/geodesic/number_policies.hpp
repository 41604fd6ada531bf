// The geodesic engine's number policies (internal; engine.hpp):
// what a value is and how a sign is decided in each mode.
//   * FilteredNum (exact mode): double intervals, the FPU rounding upward; a
//     sign the interval cannot settle is decided exactly from a replay;
//   * ExactNum (exact-unfiltered): every value an expression (kept to
//     cross-check the filter);
//   * FastNum: plain doubles, no guarantee.
#pragma once

#include <cmath>
#include <cstddef>

#include "engine_interval.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geodesic/distance.hpp"

namespace systole::geodesic::detail {

// Exact sign with undecidable ties counted (treated as ties). suspected:
// the value's certified double enclosure contains 0 (the filtered engine's
// replays, which are nearly always true ties).
inline int exact_sign(const Expr& x, Stats& st, bool suspected = false) {
  try {
    return (suspected ? exact::decide_sign_of_suspected_tie(x) : exact::decide_sign(x)).sign;
  } catch (const NumericLimit&) {
    ++st.undecided;
    return 0;
  }
}

// ---- number policies -------------------------------------------------------
struct ExactNum {
  using T = Expr;
  // What the engine's mode-specific phases ask of a policy:
  //   kReplays: values are intervals and an undecided sign is replayed
  //     exactly from the records (the filtered engine's memos, balls, refreshes);
  //   kSymbolic: every value is its own exact expression;
  //   kUncertified: plain doubles, decisions as rounded.
  static constexpr bool kReplays = false, kSymbolic = true, kUncertified = false;
  static T from(const Expr& e) { return e; }
  static T sqrt(const T& x) { return exact::sqrt(x); }
  static const T& zero() {
    static const Expr z(0);
    return z;
  }
  static const T& one() {
    static const Expr o(1);
    return o;
  }
  static const T& two() {
    static const Expr t(2);
    return t;
  }
  static bool is_exact_zero(const T& x) { return x.is_rational() && sgn(x.rational()) == 0; }
  static bool is_exact_one(const T& x) { return x.is_rational() && x.rational() == 1; }
  template <class F>
  static int decide(const T& x, F&&, Stats& st) {
    return exact_sign(x, st);
  }
  static bool usable(T&) { return true; }
  static bool grazes(const T&, const T&) { return false; }
  // Signs for optional pruning: what the cached interval settles, else 2.
  static int sure(const T& x) { return x.lo() > 0 ? 1 : x.hi() < 0 ? -1 : 2; }
  // For queue keys and reports only: the interval's midpoint is plenty.
  // Certified ends of a value; whether it is a single double; a double as a value.
  static double lower(const T& x) { return x.lo(); }
  static double upper(const T& x) { return x.hi(); }
  static bool is_point(const T&) { return false; }
  static T of_double(double x) { return Expr(exact::rational_from_double(x)); }
  static double approx(const T& x) {
    double lo = x.lo(), hi = x.hi();
    if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * (lo + hi);
    return x.to_double();
  }
};

struct FilteredNum {
  using T = Interval;
  static constexpr bool kReplays = true, kSymbolic = false, kUncertified = false;
  static T from(const exact::Enclosure& b) { return T(b.lo, b.hi); }
  static T from(const Expr& e) {
    ToNearest n;
    return from(exact::Enclosure{e.lo(), e.hi()});
  }
  static T sqrt(const T& x) { return sqrt_up(x); }
  static T zero() { return T(0); }
  static T one() { return T(1); }
  static T two() { return T(2); }
  // Exact 0 and 1 are only ever set on purpose (rays through vertices).
  static bool is_exact_zero(const T& x) { return x.inf() == 0 && x.sup() == 0; }
  static bool is_exact_one(const T& x) { return x.inf() == 1 && x.sup() == 1; }
  template <class F>
  static int decide(const T& x, F&& exact, Stats& st) {
    if (x.inf() > 0) return 1;
    if (x.sup() < 0) return -1;
    if (x.inf() == 0 && x.sup() == 0) return 0;  // an interval [0,0] encloses only 0
    ++st.replays;
    ToNearest n;
    return exact_sign(exact(), st, true);
  }
  // Signs for optional pruning (skipping a pruning is always safe): what the
  // interval settles, else 2 — never an exact replay.
  static int sure(const T& x) {
    if (x.inf() > 0) return 1;
    if (x.sup() < 0) return -1;
    if (x.inf() == 0 && x.sup() == 0) return 0;
    return 2;
  }
  // Never drop a window on account of a wide interval: decisions replay exactly.
  static bool usable(T&) { return true; }
  static bool grazes(const T&, const T&) { return false; }
  // A window's intervals are loose when a width exceeds kWide times the
  // quantity's scale: the parameters' range [0, 1] for p0, p1 (a relative
  // test would call every end near 0 loose), |S| for the image, σ itself.
  static inline double kWide = 1e-4;
  static double magnitude(const T& x) { return (std::max)(std::fabs(x.inf()), std::fabs(x.sup())); }
  template <class V, class Width>
  static bool loose(const V& v, Width&& width) {
    const double s = (std::max)(magnitude(v.sx), magnitude(v.sy));
    const double ws = width(v.sx), wy = width(v.sy), w0 = width(v.p0), w1 = width(v.p1), wg = width(v.sigma);
    if (!(std::isfinite(ws) && std::isfinite(wy) && std::isfinite(w0) && std::isfinite(w1) && std::isfinite(wg))) return true;
    return ws > kWide * s || wy > kWide * s || w0 > kWide || w1 > kWide || wg > kWide * magnitude(v.sigma);
  }
  // (inline, the unusual case apart: it runs for every window's key and its
  // list rules' approximations)
  static double lower(const T& x) { return x.inf(); }
  static double upper(const T& x) { return x.sup(); }
  // An interval that is a single double encloses only that double: the
  // value is known exactly without a replay.
  static bool is_point(const T& x) { return x.inf() == x.sup(); }
  static T of_double(double x) { return T(x); }
  [[gnu::always_inline]] static double approx(const T& x) {
    const double m = 0.5 * (x.inf() + x.sup());
    if (std::isfinite(m)) [[likely]]
      return m;
    return approx_unbounded(x);
  }
  [[gnu::noinline]] static double approx_unbounded(const T& x) {
    if (std::isfinite(x.inf()) && std::isfinite(x.sup())) return 0.5 * x.inf() + 0.5 * x.sup();  // (the sum overflowed)
    return std::isfinite(x.inf()) ? x.inf() : x.sup();
  }
};

// The rounding mode a number policy computes in: upward for FilteredNum.
template <class N>
struct RoundingFor {};
template <>
struct RoundingFor<FilteredNum> : detail::RoundUpward {};

struct FastNum {
  using T = double;
  static constexpr bool kReplays = false, kSymbolic = false, kUncertified = true;
  // Fast mode: the cached enclosure's midpoint (within an ulp; rounding the
  // rational itself costs far more).
  // (a squared length's bounds are finite: the solver refuses any past 2^±500)
  static T from(const exact::Enclosure& b) { return b.lo == b.hi ? b.lo : 0.5 * (b.lo + b.hi); }
  static T from(const Expr& e) {
    const double m = from(exact::Enclosure{e.lo(), e.hi()});
    return std::isfinite(m) ? m : e.to_double();
  }
  static T sqrt(T x) { return std::sqrt(x > 0 ? x : 0); }
  static T zero() { return 0; }
  static T one() { return 1; }
  static T two() { return 2; }
  static bool is_exact_zero(T x) { return x == 0; }
  static bool is_exact_one(T x) { return x == 1; }
  template <class F>
  static int decide(T x, F&&, Stats&) {
    return (x > 0) - (x < 0);
  }
  static double lower(T x) { return x; }
  static double upper(T x) { return x; }
  static bool is_point(T) { return false; }
  static T of_double(double x) { return x; }
  static double approx(T x) { return x; }
  static int sure(T x) { return (x > 0) - (x < 0); }
  // Fast mode only: a vertex within rounding of a window's boundary ray is
  // offered the window's distance as well, so rounding can never lose the
  // path that runs exactly through it (exact mode decides these exactly).
  static bool grazes(T o, T scale) { return std::fabs(o) <= 1e-11 * scale; }
  // Rounding can push an intersection parameter slightly outside [0, 1].
  static bool usable(T& x) {
    if (!std::isfinite(x)) return false;
    x = x < 0 ? 0 : x > 1 ? 1 : x;
    return true;
  }
};

}  // namespace systole::geodesic::detail
