// The engine: distance records and the exact and ball replays of a window's
// values from its recorded ancestry (engine.hpp).
#include "engine.hpp"

namespace systole::geodesic::engine {

template <class N>
auto Engine<N>::parent_dr(std::int32_t id) const -> std::int32_t {
  const DistanceRecord& r = drs_[static_cast<size_t>(id)];
  switch (r.kind) {
    case DistanceRecord::kEdge: return r.a;
    case DistanceRecord::kApex:
    case DistanceRecord::kQueryWindow: return sigma_dr(r.a);
    case DistanceRecord::kQueryVertex: return r.a;
    default: return -1;
  }
}

template <class N>
auto Engine<N>::local_exact(std::int32_t id) -> Expr {
  const DistanceRecord& r = drs_[static_cast<size_t>(id)];
  switch (r.kind) {
    case DistanceRecord::kAtSource: return Expr(0);
    case DistanceRecord::kEdge:
    case DistanceRecord::kApex: return exact::sqrt(*term_square(id));
    case DistanceRecord::kQueryWindow: {
      // a = hist, b = query index
      const Image<Expr>& w = exact_image(r.a);
      Index h = hist_[static_cast<size_t>(r.a)].h;
      auto q = query_weights_exact(static_cast<size_t>(r.b), h);
      Expr cx, cy;
      geo_exact_.apex_of(h, cx, cy);
      Expr qx = q[1] * exact_sq(h) + q[2] * cx, qy = q[2] * cy;
      return frame_length(qx - w.x, qy - w.y, exact_sq(h));
    }
    case DistanceRecord::kQueryVertex: {
      // a = vertex record, b = halfedge out of the vertex, c = query index
      std::array<Expr, 3> at_v{Expr(1), Expr(0), Expr(0)};
      return straight_in_face(geo_exact_, r.b, at_v, query_weights_exact(static_cast<size_t>(r.c), r.b),
                              [](const Expr& x) { return exact::sqrt(x); });
    }
    case DistanceRecord::kPointCorner: {
      // a = source, b = face halfedge h0, c = k, d = 0 (tip of hs[k]) or 1 (origin)
      const SurfacePoint& sp = sources_[static_cast<size_t>(r.a)];
      for (auto& [h0, w] : face_weights<ExactNum>(sp)) {
        if (h0 != r.b) continue;
        Index hs[3] = {h0, m_.next(h0), m_.prev(h0)};
        Index g = HalfedgeMesh::twin(hs[r.c]);
        std::array<Expr, 3> wk = {w[static_cast<size_t>(r.c)], w[static_cast<size_t>((r.c + 1) % 3)],
                                  w[static_cast<size_t>((r.c + 2) % 3)]};
        Expr sx, sy;
        point_image(geo_exact_, g, wk, sx, sy);
        return frame_length(r.d == 0 ? sx : sx - exact_sq(g), sy, exact_sq(g));
      }
      break;
    }
    case DistanceRecord::kQueryPoint: {
      // a = source, b = the source's face halfedge g0, c = query index, d = the query's face halfedge h0
      const SurfacePoint& sp = sources_[static_cast<size_t>(r.a)];
      for (auto& [g0, sw] : face_weights<ExactNum>(sp))
        if (g0 == r.b)
          return straight_in_face(geo_exact_, r.d, rotate_to(r.d, g0, sw), query_weights_exact(static_cast<size_t>(r.c), r.d),
                                  [](const Expr& x) { return exact::sqrt(x); });
      break;
    }
  }
  throw std::logic_error("distance record without a value");
}

template <class N>
auto Engine<N>::local_ball(std::int32_t id) -> exact::Ball {
  const DistanceRecord& r = drs_[static_cast<size_t>(id)];
  switch (r.kind) {
    case DistanceRecord::kAtSource: return exact::Ball(0);
    case DistanceRecord::kEdge: return sqrt(geo_ball_.sq(r.b));
    case DistanceRecord::kApex: {
      const Image<exact::Ball>& w = ball_image(r.a);
      Index h = hist_[static_cast<size_t>(r.a)].h;
      exact::Ball cx, cy;
      geo_ball_.apex_of(h, cx, cy);
      return frame_length(cx - w.x, cy - w.y, geo_ball_.sq(h));
    }
    default: return exact::Ball(local_exact(id));
  }
}

template <class N>
auto Engine<N>::ball_dr(std::int32_t id) -> exact::Ball {
  ToNearest n;
  auto it = ball_drs_.find(id);
  if (it != ball_drs_.end()) return it->second;
  const std::int32_t p = parent_dr(id);
  exact::Ball v = p >= 0 ? ball_dr(p) + local_ball(id) : local_ball(id);
  ball_drs_.emplace(id, v);
  return v;
}

template <class N>
auto Engine<N>::exact_end(std::int32_t r, bool first, const T& p) -> Expr {
  if (is_point(p)) return Expr(exact::rational_from_double(N::approx(p)));
  const WE& e = exact_window(r);
  return first ? e.p0 : e.p1;
}

template <class N>
auto Engine<N>::ball_end(std::int32_t r, bool first, const T& p) -> exact::Ball {
  if (is_point(p)) return exact::Ball(Expr(exact::rational_from_double(N::approx(p))));
  const WindowValues<exact::Ball>& b = ball_window(r);
  return first ? b.p0 : b.p1;
}

template <class N>
auto Engine<N>::exact_dr(std::int32_t id) -> Expr {
  ToNearest n;
  auto it = exact_drs_.find(id);
  if (it != exact_drs_.end()) return it->second;
  const std::int32_t p = parent_dr(id);
  Expr v = p >= 0 ? exact_dr(p) + local_exact(id) : local_exact(id);
  exact_drs_.emplace(id, v);
  return v;
}

template <class N>
auto Engine<N>::query_weights_exact(size_t qi, Index h) -> std::array<Expr, 3> {
  for (auto& [h0, w] : face_weights<ExactNum>(queries_[qi]))
    if (m_.face(h0) == m_.face(h)) return rotate_to(h, h0, w);
  throw std::logic_error("query not in face");
}

template <class N>
auto Engine<N>::exact_anchor(std::int32_t r, bool first) -> Image<Expr> {
  std::vector<std::int32_t> frames;  // records below the anchor's that change the frame, leaf first
  const std::int32_t k = anchor_record(r, first, frames);
  Image<Expr> out = {Expr(anchor_t(k, first)) * exact_sq(hist_[static_cast<size_t>(k)].h), Expr(0)};  // on the record's edge
  for (size_t i = frames.size(); i-- > 0;) {
    const WindowRecord& hr = hist_[static_cast<size_t>(frames[i])];
    Image<Expr> next;
    map_image(geo_exact_, parent_h(hr), hr.side, out.x, out.y, next.x, next.y);
    out = std::move(next);
  }
  return out;
}

template <class N>
auto Engine<N>::anchor_t(std::int32_t k, bool first) const -> Rational {
  if (hist_[static_cast<size_t>(k)].parent >= 0) return Rational(first ? 0 : 1);  // (kZero / kOne)
  const RootRec& rr = root_rec(k);
  return exact::rational_from_double(first ? rr.p0 : rr.p1);
}

template <class N>
auto Engine<N>::anchor_record(std::int32_t r, bool first, std::vector<std::int32_t>& frames) const -> std::int32_t {
  frames.clear();
  for (std::int32_t k = r;;) {
    const WindowRecord& hr = hist_[static_cast<size_t>(k)];
    const End e = first ? hr.e0 : hr.e1;
    if (hr.parent < 0 || e == kZero || e == kOne) return k;
    frames.push_back(k);
    k = hr.parent;
  }
}

template <class N>
auto Engine<N>::orient_exact(Index h, std::int32_t hist, bool first, const T& p, const std::array<Expr, 3>* qw) -> Expr {
  // the end, or its anchor
  const Image<Expr> end = is_point(p) ? Image<Expr>{exact_end(hist, first, p) * exact_sq(h), Expr(0)} : exact_anchor(hist, first);
  const Expr &ex = end.x, &ey = end.y;
  const Image<Expr>& e = exact_image(hist);
  Expr ecx, ecy;
  geo_exact_.apex_of(h, ecx, ecy);
  Expr qx = ecx, qy = ecy;
  if (qw) qx = (*qw)[1] * exact_sq(h) + (*qw)[2] * ecx, qy = (*qw)[2] * ecy;
  return (ex - e.x) * (qy - e.y) - (ey - e.y) * (qx - e.x);  // cross(X − S, Q − S)
}

#define SYSTOLE_ENGINE_INSTANTIATE(N)                                                                                        \
  template auto Engine<N>::parent_dr(std::int32_t id) const->std::int32_t;                                                   \
  template auto Engine<N>::local_exact(std::int32_t id)->Expr;                                                               \
  template auto Engine<N>::local_ball(std::int32_t id)->exact::Ball;                                                         \
  template auto Engine<N>::ball_dr(std::int32_t id)->exact::Ball;                                                            \
  template auto Engine<N>::exact_end(std::int32_t r, bool first, const T& p)->Expr;                                          \
  template auto Engine<N>::ball_end(std::int32_t r, bool first, const T& p)->exact::Ball;                                    \
  template auto Engine<N>::exact_dr(std::int32_t id)->Expr;                                                                  \
  template auto Engine<N>::query_weights_exact(size_t qi, Index h)->std::array<Expr, 3>;                                     \
  template auto Engine<N>::exact_anchor(std::int32_t r, bool first)->Image<Expr>;                                            \
  template auto Engine<N>::anchor_t(std::int32_t k, bool first) const->Rational;                                             \
  template auto Engine<N>::anchor_record(std::int32_t r, bool first, std::vector<std::int32_t>& frames) const->std::int32_t; \
  template auto Engine<N>::orient_exact(Index h, std::int32_t hist, bool first, const T& p, const std::array<Expr, 3>* qw)->Expr;
SYSTOLE_ENGINE_INSTANTIATE(detail::FilteredNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::ExactNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::FastNum)
#undef SYSTOLE_ENGINE_INSTANTIATE

}  // namespace systole::geodesic::engine
