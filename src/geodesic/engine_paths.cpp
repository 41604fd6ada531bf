// The engine: shortest paths traced back through the window records
// (engine.hpp).
#include "engine.hpp"

namespace systole::geodesic::engine {

template <class N>
auto Engine<N>::vertex_path(Index v) -> Path {
  ToNearest n;  // paths are traced in exact values
  std::optional<Expr> d;
  if (dist_[static_cast<size_t>(v)]) d = exact_or_value(*dist_[static_cast<size_t>(v)], dr_[static_cast<size_t>(v)]);
  return trace(prov_[static_cast<size_t>(v)], SurfacePoint::vertex(v), d, label_[static_cast<size_t>(v)]);
}

template <class N>
auto Engine<N>::query_path(size_t i) -> Path {
  ToNearest n;  // paths are traced in exact values
  const SurfacePoint& q = queries_[i];
  if (q.kind == SurfacePoint::Kind::kVertex) return vertex_path(q.element);
  std::optional<Expr> d;
  if (qdist_[i]) d = exact_or_value(*qdist_[i], qdr_[i]);
  return trace(qprov_[i], q, d, qlabel_[i]);
}

template <class N>
auto Engine<N>::window_path(std::int32_t r, const Expr& qx, const Expr& qy) -> Path {
  ToNearest n;
  std::vector<PathPoint> seg;
  std::vector<Index> seg_edges;
  const std::int32_t origin = segment(r, qx, qy, seg, seg_edges);
  Path path;
  if (origin >= 0) {
    path = vertex_path(origin);
    if (prov_[static_cast<size_t>(origin)].kind != Provenance::kSource) path.vertices_passed.push_back(origin);
  } else {
    path.source = -1 - origin;
    path.points.push_back(source_point(-1 - origin));
  }
  path.points.insert(path.points.end(), seg.begin(), seg.end());
  path.edges_crossed.insert(path.edges_crossed.end(), seg_edges.begin(), seg_edges.end());
  const Index h = hist_[static_cast<size_t>(r)].h;
  const Image<Expr>& S = exact_image(r);
  const Expr dx = qx - S.x, dy = qy - S.y;
  path.length = exact_window_sigma(r) + exact::sqrt((dx * dx + dy * dy) / exact_sq(h));  // (the frame is scaled by |h|)
  path.length_value = path.length.to_double();
  snap_crossings_at_vertices(path);
  return path;
}

template <class N>
auto Engine<N>::chain_walk(std::int32_t r, Index& z) -> std::vector<Index> {
  std::vector<std::int32_t> chain;
  for (std::int32_t k = r; k >= 0; k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
  std::reverse(chain.begin(), chain.end());
  const std::int32_t origin = root_rec(chain[0]).origin;
  SYSTOLE_CHECK_ARGUMENT(origin >= 0, "window record " + std::to_string(r) + " comes from a point source: walks start at vertices");
  z = origin;
  std::vector<Index> w;
  const Index h1 = hist_[static_cast<size_t>(chain[0])].h;
  w.push_back(HalfedgeMesh::twin(m_.next(HalfedgeMesh::twin(h1))));  // z to origin(h1), in the face before
  for (size_t i = 1; i < chain.size(); ++i)
    if (hist_[static_cast<size_t>(chain[i])].side == kRight)
      w.push_back(HalfedgeMesh::twin(m_.prev(hist_[static_cast<size_t>(chain[i - 1])].h)));
  return w;
}

template <class N>
auto Engine<N>::walk_to_vertex(Index v) -> std::vector<Index> {
  std::vector<std::vector<Index>> pieces;  // last first
  for (int guard = 0; guard < 10 * (m_.num_vertices() + 2); ++guard) {
    const Provenance how = prov_[static_cast<size_t>(v)];
    if (how.kind == Provenance::kSource || how.kind == Provenance::kNone) break;
    SYSTOLE_CHECK_ARGUMENT(how.kind != Provenance::kFromPoint,
                           "vertex " + std::to_string(v) + " is reached from a point source: walks start at vertices");
    if (how.kind == Provenance::kFromVertex) {
      pieces.push_back({HalfedgeMesh::twin(arrive_edge_[static_cast<size_t>(v)])});
      v = how.a;
      continue;
    }
    Index z;
    std::vector<Index> w = chain_walk(how.a, z);
    w.push_back(HalfedgeMesh::twin(m_.prev(hist_[static_cast<size_t>(how.a)].h)));  // to the apex, v
    pieces.push_back(std::move(w));
    v = z;
  }
  std::vector<Index> out;
  for (size_t i = pieces.size(); i-- > 0;) out.insert(out.end(), pieces[i].begin(), pieces[i].end());
  return out;
}

template <class N>
auto Engine<N>::walk_to_window(std::int32_t r) -> std::vector<Index> {
  Index z;
  std::vector<Index> tail = chain_walk(r, z);
  std::vector<Index> out = walk_to_vertex(z);
  out.insert(out.end(), tail.begin(), tail.end());
  return out;
}

template <class N>
auto Engine<N>::to_sibling_frame(Index h, Index g, const Expr& x, const Expr& y, Expr& X, Expr& Y) -> void {
  if (g == h) {
    X = x, Y = y;
    return;
  }
  ToNearest n;
  Expr cx, cy, a, b;
  geo_exact_.apex_of(h, cx, cy);
  const Expr& L2 = exact_sq(h);
  // into frame(twin(prev h)) or frame(twin(next h)), then turned by π into g's own
  if (g == m_.prev(h))
    geo_exact_.map_left(cx, cy, L2, x, y, a, b);
  else {
    SYSTOLE_CHECK_ARGUMENT(g == m_.next(h), "halfedges " + std::to_string(h) + " and " + std::to_string(g) + " are not of one face");
    geo_exact_.map_right(cx, cy, L2, x, y, a, b);
  }
  X = exact_sq(g) - a;
  Y = -b;
}

template <class N>
auto Engine<N>::vertex_point(Index v) -> PathPoint {
  PathPoint p;
  p.kind = SurfacePoint::Kind::kVertex;
  p.element = v;
  p.where = SurfacePoint::vertex(v);
  return p;
}

template <class N>
auto Engine<N>::source_point(std::int32_t si) -> PathPoint {
  const SurfacePoint& sp = sources_[static_cast<size_t>(si)];
  return end_point(sp);
}

template <class N>
auto Engine<N>::end_point(const SurfacePoint& sp) -> PathPoint {
  PathPoint p;
  p.kind = sp.kind;
  p.element = sp.element;
  p.where = sp;
  if (sp.kind == SurfacePoint::Kind::kEdge) p.t = Expr(sp.t), p.t_value = exact::to_double(sp.t);
  return p;
}

template <class N>
auto Engine<N>::segment(std::int32_t r, const Expr& qx, const Expr& qy, std::vector<PathPoint>& out, std::vector<Index>& edges)
    -> std::int32_t {
  std::vector<std::int32_t> chain;
  // one record per edge crossed
  for (std::int32_t k = r; k >= 0; k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
  std::reverse(chain.begin(), chain.end());
  // Q in every frame of the chain, by inverting the frame maps.
  std::vector<std::pair<Expr, Expr>> Q(chain.size());
  Q.back() = {qx, qy};
  for (size_t i = chain.size() - 1; i > 0; --i) {
    Index h = hist_[static_cast<size_t>(chain[i - 1])].h;
    Expr cx, cy;
    geo_exact_.apex_of(h, cx, cy);
    const Expr& L2 = exact_sq(h);
    // z' = α(z - β): left α = conj(C)/L2, β = 0; right α = conj(B - C)/L2, β = C.
    Expr ax, ay, bx(0), by(0);
    if (hist_[static_cast<size_t>(chain[i])].side == kLeft) {
      ax = cx / L2, ay = -cy / L2;
    } else {
      ax = (L2 - cx) / L2, ay = cy / L2;
      bx = cx, by = cy;
    }
    Expr n2 = ax * ax + ay * ay;
    const Expr &zx = Q[i].first, &zy = Q[i].second;
    Q[i - 1] = {(zx * ax + zy * ay) / n2 + bx, (zy * ax - zx * ay) / n2 + by};
  }
  for (size_t i = 0; i < chain.size(); ++i) {
    Index h = hist_[static_cast<size_t>(chain[i])].h;
    const Image<Expr>& S = exact_image(chain[i]);
    out.push_back(edge_point(h, geo_exact_.hit(S.x, S.y, Q[i].first, Q[i].second, exact_sq(h))));
    edges.push_back(m_.edge(h));
  }
  return root_rec(chain[0]).origin;
}

template <class N>
auto Engine<N>::trace(Provenance how, const SurfacePoint& target, const std::optional<Expr>& d, int src) -> Path {
  Path path;
  if (!d) return path;
  path.source = src;
  path.length = *d;
  path.length_value = d->to_double();
  std::vector<PathPoint> rev;
  std::vector<Index> rev_edges;
  rev.push_back(end_point(target));
  Index at_vertex = target.kind == SurfacePoint::Kind::kVertex ? target.element : mesh::kNone;
  for (int guard = 0; guard < 10 * (m_.num_vertices() + 2); ++guard) {
    if (how.kind == Provenance::kSource || how.kind == Provenance::kNone) break;
    if (how.kind == Provenance::kFromPoint) {
      rev.push_back(source_point(how.a));
      break;
    }
    Index next_vertex;
    if (how.kind == Provenance::kFromVertex) {
      next_vertex = how.a;
    } else {
      std::int32_t r = how.a;
      Index h = hist_[static_cast<size_t>(r)].h;
      Expr qx, qy;
      geo_exact_.apex_of(h, qx, qy);
      if (at_vertex == mesh::kNone) {
        for (size_t qi = 0; qi < queries_.size(); ++qi) {
          if (!(queries_[qi].kind == target.kind && queries_[qi].element == target.element)) continue;
          auto wq = query_weights_exact(qi, h);
          Expr cx = qx, cy = qy;
          qx = wq[1] * exact_sq(h) + wq[2] * cx;
          qy = wq[2] * cy;
          break;
        }
      }
      std::vector<PathPoint> seg;
      std::vector<Index> seg_edges;
      std::int32_t origin = segment(r, qx, qy, seg, seg_edges);
      for (size_t i = seg.size(); i-- > 0;) rev.push_back(seg[i]);
      for (size_t i = seg_edges.size(); i-- > 0;) rev_edges.push_back(seg_edges[i]);
      if (origin < 0) {
        rev.push_back(source_point(-1 - origin));
        break;
      }
      next_vertex = origin;
    }
    rev.push_back(vertex_point(next_vertex));
    if (prov_[static_cast<size_t>(next_vertex)].kind != Provenance::kSource) path.vertices_passed.push_back(next_vertex);
    at_vertex = next_vertex;
    how = prov_[static_cast<size_t>(next_vertex)];
  }
  path.points.assign(rev.rbegin(), rev.rend());
  path.edges_crossed.assign(rev_edges.rbegin(), rev_edges.rend());
  std::reverse(path.vertices_passed.begin(), path.vertices_passed.end());
  snap_crossings_at_vertices(path);
  return path;
}

template <class N>
auto Engine<N>::snap_crossings_at_vertices(Path& path) -> void {
  auto is = [](const Expr& t, int k) {
    try {
      return exact::sign(t - Expr(k)) == 0;
    } catch (const NumericLimit&) {
      return false;  // not provably at the end: keep the crossing
    }
  };
  std::vector<PathPoint> pts;
  std::vector<Index> edges;
  size_t next_edge = 0;
  bool changed = false;
  for (size_t i = 0; i < path.points.size(); ++i) {
    const PathPoint& p = path.points[i];
    // (the ends are the source and the target, not crossings)
    if (p.kind == SurfacePoint::Kind::kEdge && i > 0 && i + 1 < path.points.size()) {
      const Index e = edges_or_none(path, next_edge++);
      const Index h = HalfedgeMesh::halfedge(p.element);
      const Index v = is(p.t, 0) ? m_.origin(h) : is(p.t, 1) ? m_.tip(h) : mesh::kNone;
      if (v == mesh::kNone) {
        pts.push_back(p);
        if (e != mesh::kNone) edges.push_back(e);
        continue;
      }
      changed = true;
      if (!pts.empty() && pts.back().kind == SurfacePoint::Kind::kVertex && pts.back().element == v) continue;
      pts.push_back(vertex_point(v));
      continue;
    }
    if (p.kind == SurfacePoint::Kind::kVertex && !pts.empty() && pts.back().kind == SurfacePoint::Kind::kVertex &&
        pts.back().element == p.element)
      continue;
    pts.push_back(p);
  }
  if (!changed) return;
  path.points = std::move(pts);
  path.edges_crossed = std::move(edges);
  path.vertices_passed.clear();
  for (size_t i = 1; i + 1 < path.points.size(); ++i)
    if (path.points[i].kind == SurfacePoint::Kind::kVertex) path.vertices_passed.push_back(path.points[i].element);
}

#define SYSTOLE_ENGINE_INSTANTIATE(N)                                                                                                      \
  template auto Engine<N>::vertex_path(Index v)->Path;                                                                                     \
  template auto Engine<N>::query_path(size_t i)->Path;                                                                                     \
  template auto Engine<N>::window_path(std::int32_t r, const Expr& qx, const Expr& qy)->Path;                                              \
  template auto Engine<N>::chain_walk(std::int32_t r, Index& z)->std::vector<Index>;                                                       \
  template auto Engine<N>::walk_to_vertex(Index v)->std::vector<Index>;                                                                    \
  template auto Engine<N>::walk_to_window(std::int32_t r)->std::vector<Index>;                                                             \
  template auto Engine<N>::to_sibling_frame(Index h, Index g, const Expr& x, const Expr& y, Expr& X, Expr& Y)->void;                       \
  template auto Engine<N>::vertex_point(Index v)->PathPoint;                                                                               \
  template auto Engine<N>::source_point(std::int32_t si)->PathPoint;                                                                       \
  template auto Engine<N>::end_point(const SurfacePoint& sp)->PathPoint;                                                                   \
  template auto Engine<N>::segment(std::int32_t r, const Expr& qx, const Expr& qy, std::vector<PathPoint>& out, std::vector<Index>& edges) \
      ->std::int32_t;                                                                                                                      \
  template auto Engine<N>::trace(Provenance how, const SurfacePoint& target, const std::optional<Expr>& d, int src)->Path;                 \
  template auto Engine<N>::snap_crossings_at_vertices(Path& path)->void;
SYSTOLE_ENGINE_INSTANTIATE(detail::FilteredNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::ExactNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::FastNum)
#undef SYSTOLE_ENGINE_INSTANTIATE

}  // namespace systole::geodesic::engine
