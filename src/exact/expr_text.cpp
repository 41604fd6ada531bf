// Exact text of expressions, and the parser of the same syntax.
#include <cctype>
#include <unordered_map>

#include "expr_node.hpp"
#include "systole/errors.hpp"

namespace systole::exact {
using detail::Node;
using detail::Op;

namespace {
// p + s by appending (GCC 12 warns falsely, -Wrestrict, on "literal" + string).
std::string prefixed(const char* p, const std::string& s) {
  std::string r(p);
  r += s;
  return r;
}
int precedence(const Node* n) {
  switch (n->op) {
    case Op::kAdd:
    case Op::kSub: return 1;
    case Op::kMul:
    case Op::kDiv: return 2;
    case Op::kNeg: return 3;
    case Op::kRational: return sgn((*n->q)) < 0 || (*n->q).get_den() != 1 ? 2 : 4;
    default: return 4;
  }
}

struct Printer {
  const std::unordered_map<const Node*, int>* names = nullptr;

  std::string operand(const Node* c, int min_prec, bool strict) const {
    std::string s = print(c, false);
    bool named = names && names->count(c);
    if (!named && c->op == Op::kRational && sgn(*c->q) < 0) return "(" + s + ")";
    int p = named ? 4 : precedence(c);
    if (p < min_prec || (strict && p == min_prec)) return "(" + s + ")";
    return s;
  }

  std::string print(const Node* n, bool top) const {
    if (!top && names) {
      auto it = names->find(n);
      if (it != names->end()) return prefixed("t", std::to_string(it->second));
    }
    switch (n->op) {
      case Op::kRational: return (*n->q).get_str();
      case Op::kAdd: {
        // Constants last reads better: "sqrt(2)+1/3".
        bool swap = n->a->op == Op::kRational && n->b->op != Op::kRational;
        const Node* x = swap ? n->b : n->a;
        const Node* y = swap ? n->a : n->b;
        std::string rhs = operand(y, 1, false);
        if (!rhs.empty() && rhs[0] == '-') return operand(x, 1, false) + "+(" + rhs + ")";
        return operand(x, 1, false) + "+" + rhs;
      }
      case Op::kSub: return operand(n->a, 1, false) + "-" + operand(n->b, 1, true);
      case Op::kMul: {
        // A rational coefficient prints as "sqrt(3)/2", "3*sqrt(2)/4".
        const Node *r = n->a, *x = n->b;
        if (x->op == Op::kRational) std::swap(r, x);
        if (r->op == Op::kRational && x->op != Op::kRational) {
          const mpz_class& num = (*r->q).get_num();
          const mpz_class& den = (*r->q).get_den();
          std::string body = operand(x, 2, false);
          std::string head = num == 1 ? body : num == -1 ? "-" + body : num.get_str() + "*" + body;
          return den == 1 ? head : head + "/" + den.get_str();
        }
        return operand(n->a, 2, false) + "*" + operand(n->b, 2, false);
      }
      case Op::kDiv: return operand(n->a, 2, false) + "/" + operand(n->b, 2, true);
      case Op::kNeg: return prefixed("-", operand(n->a, 3, false));
      case Op::kSqrt: return "sqrt(" + print(n->a, false) + ")";
    }
    return "?";
  }
};
}  // namespace

std::string Expr::to_string() const {
  std::vector<const Node*> order = detail::topological_order(node_);
  // Tree size with saturation; if the tree is much larger than the graph,
  // shared interior nodes get names.
  std::unordered_map<const Node*, double> size;
  std::unordered_map<const Node*, int> uses;
  for (const Node* n : order) {
    double s = 1;
    for (const Node* c : {n->a, n->b})
      if (c) s += size[c], ++uses[c];
    size[n] = s;
  }
  Printer pr;
  if (size[node_] <= 4.0 * static_cast<double>(order.size()) + 64) return pr.print(node_, true);
  std::unordered_map<const Node*, int> names;
  std::string out;
  int next = 1;
  for (const Node* n : order) {
    if (n == node_ || n->op == Op::kRational || uses[n] < 2) continue;
    pr.names = &names;
    out += "let t" + std::to_string(next) + " = " + pr.print(n, true) + "; ";
    names[n] = next++;
  }
  pr.names = &names;
  return out + pr.print(node_, true);
}

namespace {
class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s) {}
  Expr parse() {
    Expr e = expr();
    skip();
    if (i_ != s_.size()) error("unexpected '" + std::string(1, s_[i_]) + "'");
    return e;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    throw InvalidInput("expression " + quote_input(s_) + ": " + what + " at character " + std::to_string(i_ + 1));
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  Expr expr() {
    if (++nesting_ > 10000) error("nesting too deep");
    Expr e = term();
    for (;;) {
      if (eat('+'))
        e = e + term();
      else if (eat('-'))
        e = e - term();
      else
        break;
    }
    --nesting_;
    return e;
  }
  Expr term() {
    Expr e = unary();
    for (;;) {
      if (eat('*')) {
        e = e * unary();
      } else if (eat('/')) {
        Expr d = unary();
        if (d.is_rational() && sgn(d.rational()) == 0) error("division by zero");
        try {
          e = e / d;
        } catch (const NumericLimit&) {
          error("division by an expression that is exactly zero");  // e.g. 1/(sqrt(8)-2*sqrt(2))
        }
      } else {
        break;
      }
    }
    return e;
  }
  Expr unary() {
    if (++nesting_ > 10000) error("nesting too deep");
    Expr r = eat('-') ? -unary() : eat('+') ? unary() : primary();
    --nesting_;
    return r;
  }
  Expr primary() {
    skip();
    if (i_ >= s_.size()) error("unexpected end");
    if (eat('(')) {
      Expr e = expr();
      if (!eat(')')) error("missing ')'");
      return e;
    }
    if (s_.compare(i_, 4, "sqrt") == 0) {
      i_ += 4;
      if (!eat('(')) error("expected '(' after sqrt");
      Expr e = expr();
      if (!eat(')')) error("missing ')'");
      if (e.is_rational() && sgn(e.rational()) < 0) error("square root of a negative number");
      return sqrt(e);
    }
    size_t start = i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) ++i_;
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E') && i_ > start) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    if (i_ == start) error("expected a number, 'sqrt(' or '('");
    std::string why;
    auto q = parse_rational(s_.substr(start, i_ - start), &why);
    if (!q) {
      i_ = start;
      error(why);
    }
    return Expr(*q);
  }
  std::string_view s_;
  size_t i_ = 0;
  int nesting_ = 0;
};
}  // namespace

Expr parse_expr(std::string_view text) {
  return Parser(text).parse();
}

}  // namespace systole::exact
