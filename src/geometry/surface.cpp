#include "systole/geometry/surface.hpp"

#include "systole/exact/real_functions.hpp"

#include <CGAL/Interval_nt.h>

#include <stdexcept>

#include "scaled_coordinates.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::geometry {

Rational squared_distance(const Point3& a, const Point3& b) {
  Rational s = 0;
  for (int i = 0; i < 3; ++i) {
    Rational d = a[static_cast<size_t>(i)] - b[static_cast<size_t>(i)];
    s += d * d;
  }
  return s;
}

Surface::Surface(mesh::HalfedgeMesh m, std::vector<Point3> positions) : mesh_(std::move(m)), positions_(std::move(positions)) {
  // Over one common denominator D, |p - q|² = S / D² with S an integer sum
  // of squares and one gcd per edge, where rational arithmetic pays a gcd
  // per operation.
  // Positions whose denominators share little (D past 256 bits) keep the
  // rational arithmetic, whose cost does not grow with their number.
  sq_len_.reserve(static_cast<size_t>(mesh_.num_edges()));
  const std::optional<detail::ScaledCoordinates> sc = detail::scale_to_integers(positions_, nullptr, 256);
  if (!sc) {
    for (Index e = 0; e < mesh_.num_edges(); ++e) {
      Index h = mesh::HalfedgeMesh::halfedge(e);
      sq_len_.emplace_back(
          squared_distance(positions_[static_cast<size_t>(mesh_.origin(h))], positions_[static_cast<size_t>(mesh_.tip(h))]));
    }
    keep_bounds();
    return;
  }
  const mpz_class d2 = sc->denominator * sc->denominator;
  Rational q;
  for (Index e = 0; e < mesh_.num_edges(); ++e) {
    Index h = mesh::HalfedgeMesh::halfedge(e);
    mpz_class& num = q.get_num();
    detail::squared_distance_scaled(*sc, static_cast<size_t>(mesh_.origin(h)), static_cast<size_t>(mesh_.tip(h)), num);
    q.get_den() = d2;
    q.canonicalize();
    sq_len_.emplace_back(q);
  }
  keep_bounds();
}

void Surface::keep_bounds() {
  sq_len_bounds_.clear();
  sq_len_bounds_.reserve(sq_len_.size());
  for (const Expr& x : sq_len_) {
    exact::Enclosure b{x.lo(), x.hi()};
    // A derived length (an intrinsic edge unfolded across many faces) can
    // carry a loose cached interval; the readers of these bounds (range
    // checks, angle reports, the engine's filter) want them tight.
    if (!(b.lo > 0 && b.hi - b.lo <= 0x1p-40 * b.lo)) b = exact::enclose(x, 64);
    sq_len_bounds_.push_back(b);
  }
}

Surface::Surface(mesh::HalfedgeMesh m, std::vector<Expr> squared_lengths) : mesh_(std::move(m)), sq_len_(std::move(squared_lengths)) {
  if (static_cast<Index>(sq_len_.size()) != mesh_.num_edges())
    throw InvalidInput("expected " + std::to_string(mesh_.num_edges()) + " edge lengths, got " + std::to_string(sq_len_.size()));
  for (Index e = 0; e < mesh_.num_edges(); ++e)
    SYSTOLE_CHECK_ARGUMENT(exact::sign(sq_len_[static_cast<size_t>(e)]) > 0, "edge " + std::to_string(e) + " has a non-positive length");
  keep_bounds();
  check_triangles();
}

void Surface::check_triangles() const {
  for (Index f = 0; f < mesh_.num_faces(); ++f) {
    // 16·area² < 0 exactly when one side exceeds the sum of the other two.
    if (exact::sign(heron16(f)) < 0) {
      Index h = mesh_.face_halfedge(f);
      throw InvalidInput("face " + std::to_string(f) + " (edges " + std::to_string(mesh_.edge(h)) + ", " +
                         std::to_string(mesh_.edge(mesh_.next(h))) + ", " + std::to_string(mesh_.edge(mesh_.prev(h))) +
                         ") violates the triangle inequality");
    }
  }
}

Index Surface::first_zero_area_face() const {
  // Unprotected intervals with the rounding upward for the whole scan (a
  // mode switch per operation is most of its cost); the rare face the
  // intervals cannot clear is decided exactly at the default rounding.
  using I = CGAL::Interval_nt<false>;
  CGAL::Protect_FPU_rounding<true> upward;
  for (Index f = 0; f < mesh_.num_faces(); ++f) {
    Index h = mesh_.face_halfedge(f);
    auto sq = [&](Index g) {
      const exact::Enclosure& x = squared_length_bounds(mesh_.edge(g));
      return I(x.lo, x.hi);
    };
    I a = sq(h), b = sq(mesh_.next(h)), c = sq(mesh_.prev(h));
    I x = a + b - c;
    if ((4 * a * b - x * x).inf() > 0) continue;
    CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
    if (exact::sign(heron16(f)) == 0) return f;
  }
  return mesh::kNone;
}

std::optional<exact::Rational> Surface::heron16_rational(Index f) const {
  Index h = mesh_.face_halfedge(f);
  const Expr& a = squared_length(mesh_.edge(h));
  const Expr& b = squared_length(mesh_.edge(mesh_.next(h)));
  const Expr& c = squared_length(mesh_.edge(mesh_.prev(h)));
  if (!(a.is_rational() && b.is_rational() && c.is_rational())) return std::nullopt;
  // Over a common denominator D, in integers: 16·area² = (4xy − (x + y −
  // z)²)/D² for numerators x, y, z. One normalization at the end instead
  // of one per rational operation (this runs for every face an exact
  // replay crosses).
  const Rational &A = a.rational(), &B = b.rational(), &C = c.rational();
  mpz_class D = A.get_den();
  if (B.get_den() != D) D = lcm(D, B.get_den());
  if (C.get_den() != D) D = lcm(D, C.get_den());
  auto numerator = [&D](const Rational& q) -> mpz_class {
    if (q.get_den() == D) return q.get_num();
    return q.get_num() * (D / q.get_den());
  };
  const mpz_class x = numerator(A), y = numerator(B), z = numerator(C);
  const mpz_class u = x + y - z;
  Rational r(4 * x * y - u * u, D * D);
  r.canonicalize();
  return r;
}

Expr Surface::heron16(Index f) const {
  if (std::optional<Rational> r = heron16_rational(f)) return Expr(*r);
  Index h = mesh_.face_halfedge(f);
  const Expr& a = squared_length(mesh_.edge(h));
  const Expr& b = squared_length(mesh_.edge(mesh_.next(h)));
  const Expr& c = squared_length(mesh_.edge(mesh_.prev(h)));
  return Expr(2) * (a * b + b * c + c * a) - a * a - b * b - c * c;
}

Expr Surface::sqrt_heron16(Index f) const {
  if (!sqrt_h16_.empty()) return sqrt_h16_[static_cast<size_t>(f)];
  return exact::sqrt(heron16(f));
}

void Surface::set_sqrt_heron16(std::vector<Expr> roots) {
  SYSTOLE_ASSERT(!(roots.size() != static_cast<size_t>(mesh_.num_faces())), "set_sqrt_heron16: one root per face");
  for (Index f = 0; f < mesh_.num_faces(); ++f) {
    const Expr& r = roots[static_cast<size_t>(f)];
    Expr h = heron16(f);
    // r² must enclose h: compare double enclosures (cheap, certified), made
    // tight first where the cached ones are loose (a root laid out through
    // a long strip of input faces).
    auto tight = [](const Expr& x) {
      exact::Enclosure b{x.lo(), x.hi()};
      if (!(b.lo > 0 && b.hi - b.lo <= 0x1p-40 * b.lo)) b = exact::enclose(x, 64);
      return b;
    };
    const exact::Enclosure R = tight(r), H = tight(h);
    double lo = R.lo * R.lo, hi = R.hi * R.hi;
    if (R.hi < 0 || hi * (1 + 1e-9) < H.lo || (R.lo > 0 && lo > H.hi * (1 + 1e-9) + 1e-300))
      throw std::logic_error("set_sqrt_heron16: root of face " + std::to_string(f) + " does not match its lengths");
  }
  sqrt_h16_ = std::move(roots);
}

Expr Surface::area(Index f) const {
  return sqrt_heron16(f) / Expr(4);
}

Expr Surface::total_area() const {
  // Pairwise summation keeps the graph shallow (depth log F, not F).
  std::vector<Expr> terms;
  terms.reserve(static_cast<size_t>(mesh_.num_faces()));
  for (Index f = 0; f < mesh_.num_faces(); ++f) terms.push_back(area(f));
  if (terms.empty()) return Expr(0);
  while (terms.size() > 1) {
    std::vector<Expr> next;
    next.reserve(terms.size() / 2 + 1);
    for (size_t i = 0; i + 1 < terms.size(); i += 2) next.push_back(terms[i] + terms[i + 1]);
    if (terms.size() % 2) next.push_back(terms.back());
    terms = std::move(next);
  }
  return terms[0];
}

}  // namespace systole::geometry
