// Hash-consed expression graph: construction, folding, double intervals.
#include <CGAL/Interval_nt.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include <flint/flint.h>

#include "expr_node.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::exact {
namespace detail {
namespace {

using Interval = CGAL::Interval_nt<true>;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return h;
}

struct NodeHash {
  std::size_t operator()(const Node* n) const { return n->hash; }
};
struct NodeEq {
  bool operator()(const Node* x, const Node* y) const {
    if (x->op != y->op || x->hash != y->hash) return false;
    if (x->op == Op::kRational) return (*x->q) == (*y->q);
    return x->a == y->a && x->b == y->b;
  }
};

struct Table {
  std::mutex mu;
  std::unordered_set<Node*, NodeHash, NodeEq> nodes;
  std::uint64_t next_serial = 1;
};
thread_local bool g_hash_consing = true;

Table& table() {
  static Table* t = new Table();  // never destroyed: Expr statics may outlive it
  return *t;
}

std::uint64_t hash_rational(const Rational& q) {
  std::uint64_t h = 1469598103934665603ULL;
  auto limbs = [&](const mpz_class& z) {
    std::size_t n = mpz_size(z.get_mpz_t());
    for (std::size_t i = 0; i < n; ++i) h = mix(h, mpz_getlimbn(z.get_mpz_t(), i));
    h = mix(h, static_cast<std::uint64_t>(sgn(z) + 2));
  };
  limbs(q.get_num());
  limbs(q.get_den());
  return h;
}

Interval interval_of(const Node* n) {
  return Interval(n->lo, n->hi);
}

// A square root node's interval from its operand's (shared with sqrt_enclosure).
Interval sqrt_interval(const Interval& a) {
  return CGAL::sqrt(Interval((std::max)(0.0, a.inf()), (std::max)(0.0, a.sup())));
}

void compute_interval(Node* n) {
  if (n->op == Op::kRational) {
    rational_enclosure((*n->q), n->lo, n->hi);
    return;
  }
  Interval r;
  Interval a = interval_of(n->a);
  switch (n->op) {
    case Op::kAdd: r = a + interval_of(n->b); break;
    case Op::kSub: r = a - interval_of(n->b); break;
    case Op::kMul: r = a * interval_of(n->b); break;
    case Op::kDiv: {
      Interval b = interval_of(n->b);
      if (b.inf() <= 0 && b.sup() >= 0)
        r = Interval(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
      else
        r = a / b;
      break;
    }
    case Op::kNeg: r = -a; break;
    case Op::kSqrt: r = sqrt_interval(a); break;
    default: break;
  }
  n->lo = r.inf();
  n->hi = r.sup();
  if (std::isnan(n->lo) || std::isnan(n->hi)) {
    n->lo = -std::numeric_limits<double>::infinity();
    n->hi = std::numeric_limits<double>::infinity();
  }
}

// Returns the canonical node for (op, a, b) or the rational q, with one new
// reference owned by the caller.
const Node* intern(Op op, const Node* a, const Node* b, const Rational* q) {
  Node probe;
  probe.op = op;
  probe.a = a;
  probe.b = b;
  probe.q = const_cast<Rational*>(q);  // borrowed for the lookup only
  std::uint64_t h = static_cast<std::uint64_t>(op) * 0x100000001b3ULL;
  if (q)
    h = mix(h, hash_rational(*q));
  else
    h = mix(mix(h, a ? a->serial : 0), b ? b->serial : 0);
  probe.hash = h;
  Table& t = table();
  const bool share = g_hash_consing || op == Op::kRational;
  if (share) {
    std::lock_guard<std::mutex> lock(t.mu);
    auto it = t.nodes.find(&probe);
    if (it != t.nodes.end()) {
      ++(*it)->refs;
      return *it;
    }
  }
  Node* n = new Node();
  n->interned = share;
  n->op = op;
  n->a = a;
  n->b = b;
  if (q) n->q = new Rational(*q);
  n->hash = h;
  n->depth = 1 + (std::max)(a ? a->depth : 0u, b ? b->depth : 0u);
  if (a) retain(a);
  if (b) retain(b);
  compute_interval(n);
  n->refs = 1;
  std::lock_guard<std::mutex> lock(t.mu);
  n->serial = t.next_serial++;
  if (share) t.nodes.insert(n);
  return n;
}

const Node* make_rational(const Rational& q) {
  return intern(Op::kRational, nullptr, nullptr, &q);
}

}  // namespace

namespace {
// Never destroyed: nodes held by static Exprs are released after thread-local
// destructors have run, and must still find their pool.
struct NodePool {
  std::vector<void*> free;
};
thread_local NodePool* g_pool_ptr = nullptr;
NodePool& pool() {
  if (!g_pool_ptr) g_pool_ptr = new NodePool();
  return *g_pool_ptr;
}
}  // namespace

void* Node::operator new(std::size_t size) {
  NodePool& g_pool = pool();
  if (size == sizeof(Node) && !g_pool.free.empty()) {
    void* p = g_pool.free.back();
    g_pool.free.pop_back();
    return p;
  }
  return ::operator new(size);
}

void Node::operator delete(void* p) noexcept {
  NodePool& g_pool = pool();
  if (g_pool.free.size() < (1u << 20)) {
    try {
      g_pool.free.push_back(p);
      return;
    } catch (...) {
    }
  }
  ::operator delete(p);
}

void retain(const Node* n) {
  ++n->refs;
}

void release(const Node* n) {
  if (--n->refs != 0) return;  // the common case: no allocation, no work
  ++n->refs;
  // Iterative, so that freeing a 10^6-deep chain does not overflow the stack.
  std::vector<const Node*> work{n};
  while (!work.empty()) {
    const Node* x = work.back();
    work.pop_back();
    if (--x->refs != 0) continue;
    if (x->interned) {
      Table& t = table();
      std::lock_guard<std::mutex> lock(t.mu);
      t.nodes.erase(const_cast<Node*>(x));
    }
    if (x->a) work.push_back(x->a);
    if (x->b) work.push_back(x->b);
    free_arb_cache(x->arb);
    delete x->q;
    delete x;
  }
}

std::vector<const Node*> topological_order(const Node* root) {
  std::vector<const Node*> order;
  std::unordered_set<const Node*> seen;
  std::vector<std::pair<const Node*, bool>> stack{{root, false}};
  while (!stack.empty()) {
    auto [n, expanded] = stack.back();
    stack.pop_back();
    if (expanded) {
      order.push_back(n);
      continue;
    }
    if (!seen.insert(n).second) continue;
    stack.push_back({n, true});
    if (n->b && !seen.count(n->b)) stack.push_back({n->b, false});
    if (n->a && !seen.count(n->a)) stack.push_back({n->a, false});
  }
  return order;
}

}  // namespace detail

void release_thread_memory() {
  // A worker's pool of freed nodes and FLINT's caches die with the thread
  // otherwise (the nodes it made and still live are freed into the pool of
  // whichever thread drops them last).
  if (detail::g_pool_ptr) {
    for (void* p : detail::g_pool_ptr->free) ::operator delete(p);
    delete detail::g_pool_ptr;
    detail::g_pool_ptr = nullptr;
  }
  flint_cleanup();
}

using detail::Node;
using detail::Op;

namespace {
Expr adopt(const Node* n) {
  Expr e(n);  // takes a reference
  detail::release(n);
  return e;
}
Expr make(Op op, const Expr& a, const Expr* b) {
  const Node* x = a.node();
  const Node* y = b ? b->node() : nullptr;
  // Commutative operations: order operands by serial so a+b and b+a share a node.
  if ((op == Op::kAdd || op == Op::kMul) && y && y->serial < x->serial) std::swap(x, y);
  return adopt(detail::intern(op, x, y, nullptr));
}

// q·√x in any of the shapes the constructors produce: √x, q*√x, √x*q, √x/q,
// -(...). Folding products and sums of these keeps values such as
// (√3/2)² = 3/4 rational, so they never grow into needless graph nodes.
bool scaled_sqrt(const Node* n, Rational& q, const Node*& x) {
  Rational sign = 1;
  if (n->op == Op::kNeg) sign = -1, n = n->a;
  if (n->op == Op::kSqrt) {
    q = sign;
    x = n->a;
    return true;
  }
  if (n->op == Op::kMul) {
    const Node *r = n->a, *s = n->b;
    if (s->op == Op::kRational) std::swap(r, s);
    if (r->op == Op::kRational && s->op == Op::kSqrt) {
      q = sign * (*r->q);
      x = s->a;
      return true;
    }
  }
  if (n->op == Op::kDiv && n->a->op == Op::kSqrt && n->b->op == Op::kRational) {
    q = sign / (*n->b->q);
    x = n->a->a;
    return true;
  }
  return false;
}
}  // namespace

HashConsingScope::HashConsingScope(bool enabled) : saved_(detail::g_hash_consing) {
  detail::g_hash_consing = enabled;
}
HashConsingScope::~HashConsingScope() {
  detail::g_hash_consing = saved_;
}

namespace {
// 0 and 1 are made everywhere (default values, bookkeeping): one node each,
// held for the life of the process, skips a GMP init and a table lookup.
const detail::Node* constant_node(int which) {
  static const detail::Node* nodes[2] = {nullptr, nullptr};
  if (!nodes[which]) {
    nodes[which] = detail::make_rational(Rational(which));  // owns one reference, never released
  }
  return nodes[which];
}
}  // namespace

Expr::Expr() : node_(constant_node(0)) {
  detail::retain(node_);
}
Expr::Expr(long v) : node_(v == 0 || v == 1 ? constant_node(static_cast<int>(v)) : detail::make_rational(Rational(v))) {
  if (v == 0 || v == 1) detail::retain(node_);
}
Expr::Expr(const Rational& q) : node_(detail::make_rational(q)) {}
Expr::Expr(const Node* n) : node_(n) {
  detail::retain(n);
}
Expr::Expr(const Expr& o) : node_(o.node_) {
  detail::retain(node_);
}
Expr::Expr(Expr&& o) noexcept : node_(o.node_) {
  detail::retain(node_);
}
Expr& Expr::operator=(const Expr& o) {
  if (node_ != o.node_) {
    detail::retain(o.node_);
    detail::release(node_);
    node_ = o.node_;
  }
  return *this;
}
Expr& Expr::operator=(Expr&& o) noexcept {
  return *this = static_cast<const Expr&>(o);
}
Expr::~Expr() {
  detail::release(node_);
}

bool Expr::is_rational() const {
  return node_->op == Op::kRational;
}
const Rational& Expr::rational() const {
  return (*node_->q);
}
std::uint64_t Expr::node_id() const {
  return node_->serial;
}
std::uint32_t Expr::depth() const {
  return node_->depth;
}
double Expr::lo() const {
  return node_->lo;
}
double Expr::hi() const {
  return node_->hi;
}

std::size_t live_expr_nodes() {
  auto& t = detail::table();
  std::lock_guard<std::mutex> lock(t.mu);
  return t.nodes.size();
}

Expr operator+(const Expr& a, const Expr& b) {
  if (a.is_rational() && b.is_rational()) return Expr(Rational(a.rational() + b.rational()));
  if (a.is_rational() && sgn(a.rational()) == 0) return b;
  if (b.is_rational() && sgn(b.rational()) == 0) return a;
  Rational qa, qb;
  const Node *xa, *xb;
  if (scaled_sqrt(a.node(), qa, xa) && scaled_sqrt(b.node(), qb, xb) && xa == xb) {
    Rational q = qa + qb;  // q_a√x + q_b√x = (q_a + q_b)√x
    return Expr(q) * sqrt(Expr(xa));
  }
  return make(Op::kAdd, a, &b);
}

Expr operator-(const Expr& a, const Expr& b) {
  if (a.same_node(b)) return Expr(0L);
  if (a.is_rational() && b.is_rational()) return Expr(Rational(a.rational() - b.rational()));
  if (b.is_rational() && sgn(b.rational()) == 0) return a;
  if (a.is_rational() && sgn(a.rational()) == 0) return -b;
  return make(Op::kSub, a, &b);
}

Expr operator*(const Expr& a, const Expr& b) {
  if (a.is_rational() && b.is_rational()) return Expr(Rational(a.rational() * b.rational()));
  for (const Expr* r : {&a, &b}) {
    if (r->is_rational() && sgn(r->rational()) == 0) return Expr(0L);
  }
  if (a.is_rational() && a.rational() == 1) return b;
  if (b.is_rational() && b.rational() == 1) return a;
  Rational qa, qb;
  const Node *xa, *xb;
  if (scaled_sqrt(a.node(), qa, xa) && scaled_sqrt(b.node(), qb, xb) && xa == xb) {
    Rational q = qa * qb;  // (q_a√x)(q_b√x) = q_a q_b x
    return Expr(q) * Expr(xa);
  }
  // A rational times q√x folds into one scaled radical.
  if (a.is_rational() || b.is_rational()) {
    const Expr& r = a.is_rational() ? a : b;
    const Expr& o = a.is_rational() ? b : a;
    if (scaled_sqrt(o.node(), qb, xb) && o.node()->op != Op::kSqrt) {
      Rational q = r.rational() * qb;
      Expr root = sqrt(Expr(xb));
      return make(Op::kMul, Expr(q), &root);
    }
  }
  return make(Op::kMul, a, &b);
}

Expr operator/(const Expr& a, const Expr& b) {
  if (b.is_rational()) {
    if (sgn(b.rational()) == 0) throw NumericLimit("division by zero in an exact expression");
    if (a.is_rational()) return Expr(Rational(a.rational() / b.rational()));
    if (b.rational() == 1) return a;
  } else if (sign(b) == 0) {
    throw NumericLimit("division by an expression that is exactly zero: " + b.to_string());
  }
  if (a.is_rational() && sgn(a.rational()) == 0) return Expr(0L);
  if (a.same_node(b)) return Expr(1L);
  return make(Op::kDiv, a, &b);
}

Expr operator-(const Expr& a) {
  if (a.is_rational()) return Expr(Rational(-a.rational()));
  if (a.node()->op == Op::kNeg) return Expr(a.node()->a);
  return make(Op::kNeg, a, nullptr);
}

Expr sqrt(const Expr& x) {
  if (x.is_rational()) {
    if (sgn(x.rational()) < 0) throw InvalidInput("square root of a negative number: " + x.rational().get_str());
    Rational r;
    if (rational_sqrt(x.rational(), &r)) return Expr(r);
  } else if (x.lo() < 0) {
    int s = sign(x);
    if (s < 0) throw InvalidInput("square root of a negative number: " + x.to_string());
    if (s == 0) return Expr(0L);
  }
  return make(Op::kSqrt, x, nullptr);
}

void sqrt_enclosure(const Rational& q, double& lo, double& hi) {
  Rational r;
  if (rational_sqrt(q, &r)) {
    rational_enclosure(r, lo, hi);
    return;
  }
  rational_enclosure(q, lo, hi);
  const detail::Interval s = detail::sqrt_interval(detail::Interval(lo, hi));
  lo = s.inf(), hi = s.sup();
}

}  // namespace systole::exact
