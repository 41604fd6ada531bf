// The engine: sources and pseudo-sources, and where a shortest path goes on
// from a pseudo-source (engine.hpp; continuation_sector.hpp).
#include "engine.hpp"

namespace systole::geodesic::engine {

template <class N>
auto Engine<N>::spawn(Index v) -> void {
  ++st_.pseudo_source_spawns;
  T sigma = *dist_[static_cast<size_t>(v)];
  std::int32_t vdr = dr_[static_cast<size_t>(v)];
  int src = label_[static_cast<size_t>(v)];
  const std::int32_t root = N::is_exact_zero(sigma) ? 0 : ++roots_;
  m_.outgoing(v, out_);  // (into the scratch: no allocation per spawn)
  const bool sector = sectors_ && !is_source_[static_cast<size_t>(v)] && continuation_sector(v);
  for (size_t k = 0; k < out_.size(); ++k) {
    const Index h = out_[k];
    if (!sector || keep_edge_[k]) {
      if (offer_vertex(m_.tip(h), sigma + len(m_.edge(h)), src, {Provenance::kFromVertex, v}, new_dr({DistanceRecord::kEdge, vdr, h})))
        arrive_edge_[static_cast<size_t>(m_.tip(h))] = HalfedgeMesh::twin(h);
    }
    if (m_.is_boundary(h)) continue;
    if (sector && !keep_face_[k]) {
      ++st_.spawn_faces_skipped;
      continue;
    }
    for (const Query& q : queries_in(m_.face(h))) {
      Weights at_v{N::one(), N::zero(), N::zero()};
      T d = sigma + straight_in_face(geo_, h, at_v, rotate_to(h, q.h0, q.w), [](const T& x) { return N::sqrt(x); });
      offer_query(q.index, d, src, {Provenance::kFromVertex, v},
                  new_dr({DistanceRecord::kQueryVertex, vdr, h, static_cast<std::int32_t>(q.index)}));
    }
    Index g = HalfedgeMesh::twin(m_.next(h));
    if (m_.is_boundary(g)) continue;
    T sx, sy;
    geo_.right_apex(g, sx, sy);
    double p0 = 0, p1 = 1;
    if (sector) sector_ends(k, g, sx, sy, p0, p1);
    if (p0 != 0 || p1 != 1) ++st_.spawn_windows_narrowed;
    std::int32_t hr = new_root({-1, g, -1, kRoot, p0 == 0 ? kZero : kRayP0, p1 == 1 ? kOne : kRayP1}, v, vdr, mesh::kNone, p0, p1);
    add_window(g, {sx, sy, of_double(p0), of_double(p1), sigma}, src, hr, root, 0);
  }
}

template <class N>
auto Engine<N>::continuation_sector(Index v) -> bool {
  const size_t deg = out_.size();
  const bool boundary = m_.is_boundary(out_[0]);  // then out_[0] is the boundary halfedge (v's last direction)
  const size_t m = boundary ? deg - 1 : deg;      // corners, CCW: face(out_[c + first])
  const size_t first = boundary ? 1 : 0;
  if (m == 0) return false;
  // The way in: the corner (by its outgoing halfedge) it comes through,
  // at the angle atan2(y, x) from that corner's start (from its halfedge).
  const Provenance& how = prov_[static_cast<size_t>(v)];
  Index in = mesh::kNone;
  T x = N::one(), y = N::zero();
  if (how.kind == Provenance::kWindow && sep_h_[static_cast<size_t>(v)] != mesh::kNone) {
    // In frame(g), g = sep_h_, v = C is the apex and the way in meets the
    // edge at X = (sp·L2, 0); the corner of prev(g) turns from C→A (A =
    // origin(g)) to C→B, and from C→A to C→X: dot cx² + cy² − cx·sp·L2,
    // cross cy·sp·L2.
    const Index g = sep_h_[static_cast<size_t>(v)];
    const T cx = geo_.apex_x_of(g);
    const T cy = geo_.apex_y_of(g);
    const T xs = sep_sp_[static_cast<size_t>(v)] * geo_.sq(g);
    in = m_.prev(g), x = cx * cx + cy * cy - cx * xs, y = cy * xs;
  } else if (how.kind == Provenance::kFromVertex) {
    in = arrive_edge_[static_cast<size_t>(v)];  // along it: angle 0
  } else if (how.kind == Provenance::kFromPoint) {
    for (size_t i = point_ways_.size(); i-- > 0;)  // the last one for v is its current way
      if (point_ways_[i].v == v) {
        in = point_ways_[i].corner, x = point_ways_[i].x, y = point_ways_[i].y;
        break;
      }
  }
  if (in == mesh::kNone) return false;
  // corner j, at an angle beta from its start
  size_t j = m;
  double beta_lo = 0, beta_hi = 0;
  corner_hi_.resize(m);
  for (size_t c = 0; c < m; ++c) {
    const Index h = out_[c + first];
    // corner_vector: (x, y) = (|h|² + |prev h|² − |next h|², √h_f); only
    // the corner of the way in needs a lower bound (one atan2 less elsewhere)
    const T cx = geo_.sq(h) + geo_.sq(m_.prev(h)) - geo_.sq(m_.next(h));
    const bool ends = boundary && in == out_[0] && c + 1 == m;
    if (h != in && !ends) {
      corner_hi_[c] = angle_of(cx, geo_.root(m_.face(h)), false).hi;
      continue;
    }
    const Angle a = angle_of(cx, geo_.root(m_.face(h)));
    corner_hi_[c] = a.hi;
    if (h == in) {
      const Angle b = angle_of(x, y);
      j = c, beta_lo = (std::min)(b.lo, a.lo), beta_hi = (std::min)(b.hi, a.hi);
    } else {
      // along the boundary edge that ends v's directions: at the last corner's end
      j = c, beta_lo = a.lo, beta_hi = a.hi;
    }
  }
  if (j == m) return false;
  sector_j_ = j;
  ToNearest n;
  detail::continuation_sector(corner_hi_, j, beta_lo, beta_hi, boundary, sector_face_, sector_edge_, ahead_end_, behind_start_);
  // by place in out_: corner c is face(out_[c + first]); edge e starts corner e, and on a boundary edge m is out_[0]
  keep_face_.assign(deg, 0);
  keep_edge_.assign(deg, 0);
  for (size_t c = 0; c < m; ++c) keep_face_[c + first] = sector_face_[c], keep_edge_[c + first] = sector_edge_[c];
  if (boundary) keep_edge_[0] = sector_edge_[m];
  return true;
}

template <class N>
auto Engine<N>::sector_ends(size_t k, Index g, const T& sx, const T& sy, double& p0, double& p1) -> void {
  const bool boundary = m_.is_boundary(out_[0]);
  if (boundary && k == 0) return;
  const detail::CornerDirections d = detail::sector_in_corner(boundary ? k - 1 : k, sector_j_, boundary, ahead_end_, behind_start_);
  if (d.lo <= 0 && !(d.hi < M_PI)) return;
  const Interval X = to_interval(sx), Y = to_interval(sy), L2 = to_interval(geo_.sq(g));
  detail::RoundUpward up;
  const Interval ux = L2 - X, uy = -Y;
  auto hit = [&](double phi, double& lo, double& hi) {
    double c, s;
    {
      ToNearest n;
      c = std::cos(phi), s = std::sin(phi);
    }
    const Interval C(-(1e-15 - c), c + 1e-15), Sn(-(1e-15 - s), s + 1e-15);
    const Interval dx = ux * C - uy * Sn, dy = ux * Sn + uy * C;
    if (!(dy.inf() > 0)) return false;
    const Interval t = (X - Y * dx / dy) / L2;
    lo = t.inf(), hi = t.sup();
    return std::isfinite(lo) && std::isfinite(hi);
  };
  double lo, hi;
  if (d.lo > 0 && hit(d.lo, lo, hi) && hi < 1) p1 = (std::max)(hi, 0.0);
  if (d.hi < M_PI && hit(d.hi, lo, hi) && lo > 0) p0 = (std::min)(lo, 1.0);
}

#define SYSTOLE_ENGINE_INSTANTIATE(N)                          \
  template auto Engine<N>::spawn(Index v)->void;               \
  template auto Engine<N>::continuation_sector(Index v)->bool; \
  template auto Engine<N>::sector_ends(size_t k, Index g, const T& sx, const T& sy, double& p0, double& p1)->void;
SYSTOLE_ENGINE_INSTANTIATE(detail::FilteredNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::ExactNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::FastNum)
#undef SYSTOLE_ENGINE_INSTANTIATE

}  // namespace systole::geodesic::engine
