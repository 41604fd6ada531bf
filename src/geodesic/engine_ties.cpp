// The engine: ties proven in the field of the crossed faces' roots, or from
// the terms of the two ways (engine.hpp).
#include "engine.hpp"

namespace systole::geodesic::engine {

template <class N>
auto Engine<N>::direct_chain(std::int32_t r, std::vector<std::int32_t>& chain) const -> bool {
  chain.clear();
  for (std::int32_t k = r; k >= 0; k = hist_[static_cast<size_t>(k)].parent) {
    chain.push_back(k);
    if (chain.size() > kDirectTieFrames) return false;
  }
  return true;
}

template <class N>
auto Engine<N>::root_weights(std::int32_t root) const -> std::array<Rational, 3> {
  const RootRec& rr = root_rec(root);
  const SurfacePoint& sp = sources_[static_cast<size_t>(-1 - rr.origin)];
  std::array<Rational, 3> w;
  if (sp.kind == SurfacePoint::Kind::kFace) {
    w = {sp.bary[0], sp.bary[1], sp.bary[2]};
  } else {  // an edge point: the weights of the side the root's face is on
    const Index h = HalfedgeMesh::halfedge(sp.element);
    const Rational u = 1 - sp.t;
    w = rr.h0 == h ? std::array<Rational, 3>{u, sp.t, Rational(0)} : std::array<Rational, 3>{sp.t, u, Rational(0)};
  }
  const size_t k = static_cast<size_t>(hist_[static_cast<size_t>(root)].k);
  return {w[k], w[(k + 1) % 3], w[(k + 2) % 3]};
}

template <class N>
auto Engine<N>::orientation_is_zero(Index h, std::int32_t hist, bool first, const T& p) -> bool {
  if (s_.roots_supplied()) return false;
  ToNearest n;
  std::vector<std::int32_t> chain;
  if (!direct_chain(hist, chain)) return false;
  // The end's anchor (exact_anchor) and the frames below it.
  std::vector<std::int32_t> frames;
  const std::int32_t anchor = is_point(p) ? -1 : anchor_record(hist, first, frames);
  std::vector<Index> faces = {m_.face(h)};  // frames ⊂ chain: their faces are the chain's
  FieldFrames::faces_of(*this, chain, faces);
  const FieldFrames u(*this, faces);
  if (!u.ok()) return false;
  const FieldPoint S = u.image(chain);
  // The end when it is a single double (exact_end), else its anchor.
  FieldPoint X;
  if (is_point(p)) {
    const Rational e = exact::rational_from_double(N::approx(p)) * Rational(u.sq(h));
    X = {Field::integer(e.get_num()), {}, e.get_den()};
  } else {
    const Rational e = anchor_t(anchor, first) * Rational(u.sq(hist_[static_cast<size_t>(anchor)].h));
    X = {Field::integer(e.get_num()), {}, e.get_den()};
    for (size_t i = frames.size(); i-- > 0;) {
      const WindowRecord& hr = hist_[static_cast<size_t>(frames[i])];
      X = u.map(parent_h(hr), hr.side, X);
    }
  }
  const FieldPoint C = u.apex(h);
  // cross(X − S, C − S) = cross(X·sS − S·sX, C·sS − S·sC) / (sX·sS²·sC)
  const FieldElem ax = Field::sub(Field::scale(X.x, S.s), Field::scale(S.x, X.s)),
                  ay = Field::sub(Field::scale(X.y, S.s), Field::scale(S.y, X.s));
  const FieldElem bx = Field::sub(Field::scale(C.x, S.s), Field::scale(S.x, C.s)),
                  by = Field::sub(Field::scale(C.y, S.s), Field::scale(S.y, C.s));
  const bool zero = Field::sub(u.field().mul(ax, by), u.field().mul(ay, bx)).is_zero();
  return zero && !u.field().overflowed();
}

template <class N>
auto Engine<N>::offer_tie_is_zero(std::int32_t a, std::int32_t b) -> bool {
  if (s_.roots_supplied() || a < 0 || b < 0) return false;
  const DistanceRecord &ra = drs_[static_cast<size_t>(a)], &rb = drs_[static_cast<size_t>(b)];
  if (ra.kind != DistanceRecord::kApex || rb.kind != DistanceRecord::kApex) return false;
  // one record extended, or two zeros (the roots of a point source)
  const std::int32_t pa = parent_dr(a), pb = parent_dr(b);
  auto is_zero_record = [&](std::int32_t r) { return r >= 0 && drs_[static_cast<size_t>(r)].kind == DistanceRecord::kAtSource; };
  if (pa != pb && !(is_zero_record(pa) && is_zero_record(pb))) return false;
  ToNearest n;
  std::vector<std::int32_t> ca, cb;
  if (!direct_chain(ra.a, ca) || !direct_chain(rb.a, cb)) return false;
  const Index ha = hist_[static_cast<size_t>(ra.a)].h, hb = hist_[static_cast<size_t>(rb.a)].h;
  std::vector<Index> faces = {m_.face(ha), m_.face(hb)};
  FieldFrames::faces_of(*this, ca, faces);
  FieldFrames::faces_of(*this, cb, faces);
  const FieldFrames u(*this, faces);
  if (!u.ok()) return false;
  // |C − S|² = N / (4·s²·L2) (frames are scaled by √L2) with N the squared
  // norm of 2s·(C − S) = (cx2·s − 2x, cy2·s − 2y)
  auto numerator = [&](const FieldPoint& S, Index h) {
    const FieldPoint C = u.apex(h);
    const FieldElem dx = Field::sub(Field::scale(C.x, S.s), Field::scale(S.x, C.s)),
                    dy = Field::sub(Field::scale(C.y, S.s), Field::scale(S.y, C.s));
    return Field::add(u.field().mul(dx, dx), u.field().mul(dy, dy));
  };
  const FieldPoint Sa = u.image(ca), Sb = u.image(cb);
  // N_a / (4 sa² L2a) = N_b / (4 sb² L2b)  ⇔  N_a·sb²·L2b − N_b·sa²·L2a = 0
  const mpz_class fa = Sb.s * Sb.s * u.sq(hb), fb = Sa.s * Sa.s * u.sq(ha);
  const bool zero = Field::sub(Field::scale(numerator(Sa, ha), fa), Field::scale(numerator(Sb, hb), fb)).is_zero();
  return zero && !u.field().overflowed();
}

template <class N>
auto Engine<N>::terms_tie(std::int32_t a, std::int32_t b) -> bool {
  if (a < 0 || b < 0) return false;
  std::vector<std::int32_t> ta, tb;  // the two sides' terms, past their common history
  while (a != b) {
    std::vector<std::int32_t>& side = a > b ? ta : tb;
    std::int32_t& k = a > b ? a : b;
    side.push_back(k);
    if (side.size() > kMaxMatchedTerms) return false;
    k = parent_dr(k);
  }
  ToNearest n;
  exact::CertifiedOnlyScope certified;  // a probabilistic answer proves nothing here
  if (ta.size() != tb.size() || ta.empty())
    return collinear_tie(ta, tb) || collinear_tie(tb, ta) || two_term_tie(ta, tb) || two_term_tie(tb, ta);
  auto squares = [this](const std::vector<std::int32_t>& t, std::vector<Expr>& q) {
    for (std::int32_t k : t) {
      std::optional<Expr> x = term_square(k);
      if (!x) return false;
      q.push_back(std::move(*x));
    }
    return true;
  };
  std::vector<Expr> qa, qb;
  if (!squares(ta, qa) || !squares(tb, qb)) return false;
  std::vector<char> used(qb.size(), 0);
  for (const Expr& x : qa) {
    bool found = false;
    for (size_t j = 0; j < qb.size() && !found; ++j) {
      if (used[j] || x.lo() > qb[j].hi() || qb[j].lo() > x.hi()) continue;  // enclosures apart: not equal
      try {
        const exact::Decision d = exact::decide_sign_of_suspected_tie(x - qb[j]);
        if (d.sign == 0) used[j] = 1, found = true;
      } catch (const NumericLimit&) {
      }
    }
    if (!found) return false;
  }
  return true;
}

template <class N>
auto Engine<N>::collinear_tie(const std::vector<std::int32_t>& apex, const std::vector<std::int32_t>& edges) -> bool {
  if (apex.size() != 1 || edges.empty() || s_.roots_supplied()) return false;
  if (drs_[static_cast<size_t>(apex[0])].kind != DistanceRecord::kApex) return false;
  Expr run(0);
  for (std::int32_t k : edges) {
    const DistanceRecord& r = drs_[static_cast<size_t>(k)];
    if (r.kind != DistanceRecord::kEdge) return false;
    run = run + exact::sqrt(exact_sq(r.b));
  }
  std::optional<Expr> Q = term_square(apex[0]);
  if (!Q) return false;
  try {
    return exact::decide_sign_of_suspected_tie(*Q - run * run).sign == 0;
  } catch (const NumericLimit&) {
    return false;
  }
}

template <class N>
auto Engine<N>::two_term_tie(const std::vector<std::int32_t>& one, const std::vector<std::int32_t>& two) -> bool {
  if (one.size() != 1 || two.size() != 2 || s_.roots_supplied()) return false;
  std::optional<Expr> Q = term_square(one[0]), Q1 = term_square(two[0]), Q2 = term_square(two[1]);
  if (!Q || !Q1 || !Q2) return false;
  try {
    const Expr D = *Q - *Q1 - *Q2;
    if (exact::decide_sign(D).sign < 0) return false;
    return exact::decide_sign_of_suspected_tie(D * D - Expr(4) * *Q1 * *Q2).sign == 0;
  } catch (const NumericLimit&) {
    return false;
  }
}

template <class N>
auto Engine<N>::term_square(std::int32_t k) -> std::optional<Expr> {
  const DistanceRecord& r = drs_[static_cast<size_t>(k)];
  if (r.kind == DistanceRecord::kEdge) return exact_sq(r.b);
  if (r.kind != DistanceRecord::kApex) return std::nullopt;
  const Image<Expr>& w = exact_image(r.a);
  const Index h = hist_[static_cast<size_t>(r.a)].h;
  Expr cx, cy;
  geo_exact_.apex_of(h, cx, cy);
  const Expr dx = cx - w.x, dy = cy - w.y;
  return (dx * dx + dy * dy) / exact_sq(h);
}

#define SYSTOLE_ENGINE_INSTANTIATE(N)                                                                                          \
  template auto Engine<N>::direct_chain(std::int32_t r, std::vector<std::int32_t>& chain) const->bool;                         \
  template auto Engine<N>::root_weights(std::int32_t root) const->std::array<Rational, 3>;                                     \
  template auto Engine<N>::orientation_is_zero(Index h, std::int32_t hist, bool first, const T& p)->bool;                      \
  template auto Engine<N>::offer_tie_is_zero(std::int32_t a, std::int32_t b)->bool;                                            \
  template auto Engine<N>::terms_tie(std::int32_t a, std::int32_t b)->bool;                                                    \
  template auto Engine<N>::collinear_tie(const std::vector<std::int32_t>& apex, const std::vector<std::int32_t>& edges)->bool; \
  template auto Engine<N>::two_term_tie(const std::vector<std::int32_t>& one, const std::vector<std::int32_t>& two)->bool;     \
  template auto Engine<N>::term_square(std::int32_t k)->std::optional<Expr>;
SYSTOLE_ENGINE_INSTANTIATE(detail::FilteredNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::ExactNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::FastNum)
#undef SYSTOLE_ENGINE_INSTANTIATE

}  // namespace systole::geodesic::engine
