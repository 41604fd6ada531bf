// Exact real numbers as nodes of a hash-consed expression graph over rational
// leaves with + - * / and sqrt (DESIGN.md, Numbers §2).
//
// Every node carries a double interval computed when it is made; the sign of
// a node is decided by a filter: that interval, then Arb ball arithmetic with
// precision doubling, then the graded tie procedure (identical nodes,
// rational folding, Calcium for small rank, a modular zero test flagged
// probabilistic). See predicates.hpp for the decision API.
//
// Identical subexpressions are the same node (hash-consing), so x - x folds to
// 0 and a value unfolded twice along the same path is recognised.
// Expr objects are cheap handles (one pointer, reference counted). The graph
// is not thread-safe: use it from one thread at a time.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "systole/exact/rational.hpp"

namespace systole::exact {

namespace detail {
struct Node;
}

class Expr {
 public:
  Expr();                                      // zero
  Expr(long v);                                // NOLINT: integers convert implicitly
  Expr(int v) : Expr(static_cast<long>(v)) {}  // NOLINT
  Expr(const Rational& q);                     // NOLINT
  Expr(const Expr& o);
  Expr(Expr&& o) noexcept;
  Expr& operator=(const Expr& o);
  Expr& operator=(Expr&& o) noexcept;
  ~Expr();

  /// √x. Throws InvalidInput if x is proven negative.
  friend Expr sqrt(const Expr& x);
  friend Expr operator+(const Expr& a, const Expr& b);
  friend Expr operator-(const Expr& a, const Expr& b);
  friend Expr operator*(const Expr& a, const Expr& b);
  /// Throws NumericLimit when b is (exactly) zero.
  friend Expr operator/(const Expr& a, const Expr& b);
  friend Expr operator-(const Expr& a);
  Expr& operator+=(const Expr& o) { return *this = *this + o; }
  Expr& operator-=(const Expr& o) { return *this = *this - o; }
  Expr& operator*=(const Expr& o) { return *this = *this * o; }
  Expr& operator/=(const Expr& o) { return *this = *this / o; }

  bool is_rational() const;
  /// The value; only valid when is_rational().
  const Rational& rational() const;
  /// True when both handles are the same graph node (hence equal values).
  bool same_node(const Expr& o) const { return node_ == o.node_; }
  std::uint64_t node_id() const;
  /// Longest path to a leaf: a proxy for how much precision the value needs.
  std::uint32_t depth() const;

  /// A double enclosure [lo, hi] of the value (computed at construction).
  double lo() const;
  double hi() const;
  /// Nearest-ish double (midpoint of a tight Arb enclosure).
  double to_double() const;

  /// Exact text such as "sqrt(2)+1/3". Large shared graphs print with
  /// let-bindings ("let t1 = ...; ...") instead of growing exponentially.
  std::string to_string() const;
  /// `digits` significant decimal digits, each correct: the true value is
  /// within one unit of the last printed digit (Arb's convention).
  std::string decimal(int digits) const;

  const detail::Node* node() const { return node_; }
  explicit Expr(const detail::Node* n);  // takes a new reference

 private:
  const detail::Node* node_;
};

/// √x (namespace-scope declaration so exact::sqrt can be named).
Expr sqrt(const Expr& x);

/// For a worker thread about to end: frees its pool of freed expression
/// nodes and FLINT's per-thread caches (no expression may be made or dropped
/// on the thread after it).
void release_thread_memory();

/// The enclosure [lo, hi] that sqrt(Expr(q)) caches, for a rational q >= 0,
/// without making expression nodes (a rational root's when q is a square,
/// else the outward-rounded root of q's enclosure).
void sqrt_enclosure(const Rational& q, double& lo, double& hi);

/// Parses "sqrt(2+sqrt(2))", "1/3", "0.25", "-(3*2)/7", "2e-3".
/// Throws InvalidInput naming the position of the error.
Expr parse_expr(std::string_view text);

/// While alive, interior nodes made on this thread skip the hash-consing
/// table (rational leaves are still shared). Values and decisions are the
/// same; what is lost is only the recognition of equal subexpressions built
/// twice. Engines that build millions of short-lived nodes (window
/// propagation) use it: the table lookup is their largest cost.
class HashConsingScope {
 public:
  explicit HashConsingScope(bool enabled);
  ~HashConsingScope();
  HashConsingScope(const HashConsingScope&) = delete;
  HashConsingScope& operator=(const HashConsingScope&) = delete;

 private:
  bool saved_;
};

/// Number of live nodes in the graph (for tests and memory reports).
std::size_t live_expr_nodes();

}  // namespace systole::exact
