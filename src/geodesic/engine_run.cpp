// The engine: set-up, the event loop, and the certified stops (engine.hpp).
#include "engine.hpp"
#include "systole/errors.hpp"

namespace systole::geodesic::engine {

template <class N>
Engine<N>::Engine(const Surface& s, const std::vector<char>& pseudo, Stats& st, bool keep_history, bool prune)
    : keep_history_(keep_history || N::kReplays),
      prune_(prune),
      s_(s),
      m_(s.mesh()),
      pseudo_(pseudo),
      st_(st),
      geo_{m_, sq_, root_h_},
      geo_exact_{m_, sq_exact_, root_exact_},
      geo_ball_{m_, sq_ball_, root_ball_},
      hist_(s.mesh().num_halfedges()) {
  const size_t E = static_cast<size_t>(m_.num_edges()), F = static_cast<size_t>(m_.num_faces());
  turn_limit_.assign(static_cast<size_t>(m_.num_vertices()), 0);
  for (Index h = 0; h < m_.num_halfedges(); ++h)  // corners, then no limit at boundary vertices
    if (!m_.is_boundary(h)) ++turn_limit_[static_cast<size_t>(m_.origin(h))];
  for (Index h = 0; h < m_.num_halfedges(); ++h)
    if (m_.is_boundary(h)) turn_limit_[static_cast<size_t>(m_.origin(h))] = UINT32_MAX;
  Table<T> sq(in_arena()), roots(in_arena());
  sq.reserve(E);
  for (Index e = 0; e < m_.num_edges(); ++e) {
    if constexpr (N::kSymbolic)
      sq.push_back(s.squared_length(e));
    else
      sq.push_back(N::from(s.squared_length_bounds(e)));  // (one array, not the expressions' nodes)
  }
  sq_.assign(std::move(sq));
  sq_exact_.make_on_use(E, [&s](size_t e) { return s.squared_length(static_cast<Index>(e)); });
  root_exact_.make_on_use(F, [&s](size_t f) {
    ToNearest n;
    return s.sqrt_heron16(static_cast<Index>(f));
  });
  sq_ball_.make_on_use(E, [this](size_t e) {
    ToNearest n;
    return exact::Ball(sq_exact_[e]);
  });
  root_ball_.make_on_use(F, [this](size_t f) {
    ToNearest n;
    return exact::Ball(root_exact_[f]);
  });
  make(len_, E, T{});
  make(have_len_, E, char(0));
  roots.reserve(F);
  [[maybe_unused]] RoundingFor<N> mode;
  inv_sq_ = Table<T>(in_arena());
  inv_sq_.reserve(E);
  for (size_t e = 0; e < E; ++e) inv_sq_.push_back(detail::reciprocal(sq_[e]));
  for (Index f = 0; f < m_.num_faces(); ++f) {
    if constexpr (N::kUncertified)
      roots.push_back(fast_root(f));  // no expression needed
    else if constexpr (N::kSymbolic)
      roots.push_back(root_exact_[static_cast<size_t>(f)]);
    else
      roots.push_back(interval_root(f));
  }
  root_h_.assign(std::move(roots));
  // The apex of a face in the frame of one of its halfedges is made where
  // it is wanted (Geo::apex_x_of, apex_y_of: two sums of squared lengths,
  // half the face's root), not kept in tables by halfedge: fresh memory,
  // which a solve in a new process pays for in page faults and zeroing,
  // costs more than making them again.
  const size_t H = 2 * E;
  geo_.inv_sq_by_edge = &inv_sq_;
  // Replays cross the same faces again and again: their apexes are kept
  // (the exact ones are rational arithmetic and radicals each time).
  apexE_x_.make_on_use(H, [this](size_t h) {
    ToNearest n;
    return geo_exact_.apex_x_of(static_cast<Index>(h));
  });
  apexE_y_.make_on_use(H, [this](size_t h) {
    ToNearest n;
    return geo_exact_.apex_y_of(static_cast<Index>(h));
  });
  geo_exact_.apex_x = &apexE_x_;
  geo_exact_.apex_y = &apexE_y_;
  make(head_, H, std::int32_t(-1));
  make(list_key_, H, std::numeric_limits<double>::infinity());
  const size_t V = static_cast<size_t>(m_.num_vertices());
  make(dist_, V, std::optional<T>());
  make(dr_, V, std::int32_t(-1));
  make(dist_approx_, V, std::numeric_limits<double>::infinity());
  make(label_, V, -1);
  queue_.reset(2 * (std::max)(H, V) + 2, &arena_);
  make(settled_, V, char(0));
  make(is_source_, V, char(0));
  make(prov_, V, Provenance{});
  make(sep_h_, V, mesh::kNone);
  make(sep_hist_, V, std::int32_t(-1));
  make(sep_sp_, V, N::zero());
  make(arrive_edge_, V, mesh::kNone);
  // Lists that grow: in the arena too, reserved for what the meshes of the
  // benchmark use (windows alive at once 0.15-0.7 V, distance records
  // 1.2-1.9 V, spawns 0.45-0.55 V), so they seldom outgrow it (a table
  // that does leaves its old storage in the arena).
  // (The arena is bump-allocated and only touched huge pages are backed:
  // the list whose reserve is least filled goes last, so its untouched
  // room ends the arena instead of sharing pages with a table after it —
  // the window pool.)
  if (keep_history_) {  // (fast mode keeps no records unless asked for paths)
    reserve(drs_, 2 * V + 64);
    reserve(roots_rec_, 3 * V / 4 + 64);
  }
  reserve(free_, V / 2 + 64);
  reserve(pool_, V / 2 + 64);
}

template <class N>
auto Engine<N>::add_source(const SurfacePoint& given, int src) -> void {
  const SurfacePoint p = geometry::canonical(given, s_);
  sources_.push_back(p);
  switch (p.kind) {
    case SurfacePoint::Kind::kVertex:
      is_source_[static_cast<size_t>(p.element)] = 1;
      offer_vertex(p.element, N::zero(), src, {Provenance::kSource, src}, new_dr({DistanceRecord::kAtSource}));
      break;
    case SurfacePoint::Kind::kEdge:
    case SurfacePoint::Kind::kFace:
      for (auto& [h0, w] : face_weights<N>(p)) face_source(h0, w, src);
      break;
  }
}

template <class N>
auto Engine<N>::add_query(const SurfacePoint& given) -> void {
  const SurfacePoint q = geometry::canonical(given, s_);
  size_t i = queries_.size();
  queries_.push_back(q);
  qdist_.emplace_back(std::nullopt);
  qdr_.push_back(-1);
  qprov_.emplace_back();
  qlabel_.push_back(-1);
  if (q.kind == SurfacePoint::Kind::kVertex) return;  // answered by the vertex distance
  if (face_queries_.empty()) face_queries_.resize(static_cast<size_t>(m_.num_faces()));
  for (auto& [h0, w] : face_weights<N>(q)) {
    Index f = m_.face(h0);
    face_queries_[static_cast<size_t>(f)].push_back(Query{i, f, h0, w});
    // Point sources in the same face reach it in a straight line.
    for (size_t si = 0; si < sources_.size(); ++si)
      for (auto& [g0, sw] : face_weights<N>(sources_[si]))
        if (m_.face(g0) == f) {
          T d = straight_in_face(geo_, h0, rotate_to(h0, g0, sw), w, [](const T& x) { return N::sqrt(x); });
          offer_query(i, d, static_cast<int>(si), {Provenance::kFromPoint, static_cast<std::int32_t>(si)},
                      new_dr({DistanceRecord::kQueryPoint, static_cast<std::int32_t>(si), g0, static_cast<std::int32_t>(i), h0}));
        }
  }
}

template <class N>
auto Engine<N>::run(const Options& opt) -> void {
  SYSTOLE_CHECK_ARGUMENT(opt.radius >= 0, "radius " + exact::double_text(opt.radius) + ": it must be a number >= 0");
  std::size_t targets_left = opt.targets.size();
  std::vector<char> is_target(static_cast<size_t>(m_.num_vertices()), 0);
  for (Index v : opt.targets) {
    SYSTOLE_CHECK_ARGUMENT(!(v < 0 || v >= m_.num_vertices()), "target vertex " + std::to_string(v) + " out of range");
    if (!is_target[static_cast<size_t>(v)])
      is_target[static_cast<size_t>(v)] = 1;
    else
      --targets_left;
  }
  // Point queries need the whole propagation (their faces may be reached late).
  const bool stop_at_targets = !opt.targets.empty() && opt.query_points.empty();
  bool targets_settled = false;
  // Without targets or queries, every vertex the sources can reach is a
  // target: the run stops once all are certified final, which on needle
  // triangulations comes long before the front dies out (a one-vertex
  // torus: at once).
  const bool stop_at_all = opt.targets.empty() && opt.query_points.empty() && !whole_front_;
  const std::size_t reachable = stop_at_all ? reachable_vertices() : 0;
  bool all_settled = false;
  // Events are taken in the order of their approximate keys up to
  // stop_key; an early stop (radius, targets) is then certified, or
  // stop_key raised (finish_early).
  double stop_key = opt.radius;
  std::size_t settled_count = 0;
  for (;;) {
    while (!queue_.empty() && queue_.top().key <= stop_key) {
      const support::IndexedHeap::Entry ev = queue_.pop();
      const Index id = static_cast<Index>(ev.id >> 1);
      if (ev.id & 1) {
        const Index v = id;
        if (!settled_[static_cast<size_t>(v)]) {
          settled_[static_cast<size_t>(v)] = 1;
          ++settled_count;
          if (is_target[static_cast<size_t>(v)]) {
            is_target[static_cast<size_t>(v)] = 0;
            if (--targets_left == 0 && stop_at_targets) targets_settled = true, stop_key = (std::min)(stop_key, ev.key);
          }
          if (stop_at_all && settled_count == reachable) all_settled = true, stop_key = (std::min)(stop_key, ev.key);
        }
        if (pseudo_[static_cast<size_t>(v)] || is_source_[static_cast<size_t>(v)]) spawn(v);
        continue;
      }
      bound_replay_memos();
      const std::size_t before = st_.windows_processed;
      propagate_list(id);
      if (opt.progress && (before >> 16) != (st_.windows_processed >> 16)) {
        ToNearest n;
        opt.progress(st_.windows_processed, settled_count);
      }
    }
    if (queue_.empty()) {  // the whole front: every distance is final; those surely beyond the radius go
      if (std::isfinite(opt.radius)) forget_unless_final(opt, std::numeric_limits<double>::infinity());
      return;
    }
    double more;
    if (finish_early(opt, targets_settled ? Stop::kTargets : all_settled ? Stop::kAllVertices : Stop::kRadius, more)) return;
    stop_key = (std::max)(more, queue_.top().key);  // at least one more event
  }
}

template <class N>
auto Engine<N>::finish_early(const Options& opt, Stop why, double& more) -> bool {
  [[maybe_unused]] RoundingFor<N> mode;
  const bool by_targets = why == Stop::kTargets;
  const double L = remaining_lower_bound();
  double need = -std::numeric_limits<double>::infinity();  // the largest upper bound that must be final
  auto consider = [&](const std::optional<T>& d) {
    if (d && (why != Stop::kRadius || lower_of(*d) <= opt.radius)) need = (std::max)(need, upper_of(*d));
  };
  if (by_targets) {
    for (Index v : opt.targets) consider(dist_[static_cast<size_t>(v)]);
  } else {
    for (const auto& d : dist_) consider(d);
    for (const auto& d : qdist_) consider(d);
  }
  if (!(need <= L)) {
    // go on past the largest such bound by as much again as it exceeds L
    // (the keys' error), and at least a relative 2^-30
    const double step = (need - L) + 0x1p-30 * std::fabs(need) + std::numeric_limits<double>::min();
    more = need + (std::isfinite(step) ? step : std::numeric_limits<double>::infinity());
    return false;
  }
  forget_unless_final(opt, L);
  return true;
}

template <class N>
auto Engine<N>::forget_unless_final(const Options& opt, double L) -> void {
  [[maybe_unused]] RoundingFor<N> mode;
  auto keep = [&](const std::optional<T>& d) { return upper_of(*d) <= L && lower_of(*d) <= opt.radius; };
  // A distance whose carried interval straddles the radius (needles widen
  // them) is decided on tight bounds, and where those straddle it too,
  // exactly: so whatever enclosure it is reported with (a ball's, or the
  // exact value's with Options::exact_values), a given distance is never
  // surely beyond the radius.
  auto beyond = [&](size_t v) {
    if (!(upper_of(*dist_[v]) > opt.radius)) return false;
    double lo = 0, hi = 0;
    value(static_cast<Index>(v), lo, hi);
    if (lo > opt.radius) return true;
    if (!(hi > opt.radius)) return false;  // (fast mode: lo = hi)
    ToNearest n;
    try {
      return exact::sign(exact_vertex(static_cast<Index>(v)) - Expr(exact::rational_from_double(opt.radius))) > 0;
    } catch (const NumericLimit&) {
      return false;  // not provably beyond: a tie with the radius, within it
    }
  };
  for (size_t v = 0; v < dist_.size(); ++v)
    if (dist_[v] && (!keep(dist_[v]) || beyond(v))) {
      dist_[v].reset();
      dist_approx_[v] = std::numeric_limits<double>::infinity();
      label_[v] = -1;
    }
  for (size_t i = 0; i < qdist_.size(); ++i)
    if (qdist_[i] && !keep(qdist_[i])) {
      qdist_[i].reset();
      qlabel_[i] = -1;
    }
}

template <class N>
auto Engine<N>::reachable_vertices() const -> std::size_t {
  std::vector<char> face_seen(static_cast<size_t>(m_.num_faces()), 0), vertex_seen(static_cast<size_t>(m_.num_vertices()), 0);
  std::vector<Index> stack;
  auto push_face = [&](Index f) {
    if (f != mesh::kNone && !face_seen[static_cast<size_t>(f)]) face_seen[static_cast<size_t>(f)] = 1, stack.push_back(f);
  };
  for (const SurfacePoint& p : sources_) {
    if (p.kind == SurfacePoint::Kind::kVertex) {
      vertex_seen[static_cast<size_t>(p.element)] = 1;
      for (Index h : m_.outgoing(p.element))
        if (!m_.is_boundary(h)) push_face(m_.face(h));
    } else if (p.kind == SurfacePoint::Kind::kEdge) {
      const Index h = mesh::HalfedgeMesh::halfedge(p.element);
      for (Index g : {h, mesh::HalfedgeMesh::twin(h)})
        if (!m_.is_boundary(g)) push_face(m_.face(g));
    } else {
      push_face(p.element);
    }
  }
  while (!stack.empty()) {
    const Index f = stack.back();
    stack.pop_back();
    Index h = m_.face_halfedge(f);
    for (int k = 0; k < 3; ++k, h = m_.next(h)) {
      vertex_seen[static_cast<size_t>(m_.origin(h))] = 1;
      const Index t = mesh::HalfedgeMesh::twin(h);
      if (!m_.is_boundary(t)) push_face(m_.face(t));
    }
  }
  return static_cast<std::size_t>(std::count(vertex_seen.begin(), vertex_seen.end(), 1));
}

template <class N>
auto Engine<N>::remaining_lower_bound() -> double {
  double L = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < dist_.size(); ++v)
    if (dist_[v] && !settled_[v]) L = (std::min)(L, lower_of(*dist_[v]));
  for (Index h = 0; h < static_cast<Index>(head_.size()); ++h)
    for (std::int32_t id = head_[static_cast<size_t>(h)]; id >= 0; id = pool_[static_cast<size_t>(id)].next)
      L = (std::min)(L, window_lower_bound(h, pool_[static_cast<size_t>(id)].v));
  return L;
}

template <class N>
auto Engine<N>::window_lower_bound(Index h, const W& w) -> double {
  if constexpr (N::kReplays) {
    return interval_window_lower_bound(geo_.sq(h), w.sx, w.sy, w.p0, w.p1, w.sigma);
  } else if constexpr (N::kUncertified) {
    const double L2 = geo_.sq(h), a = w.p0 * L2, b = w.p1 * L2;
    const double gx = w.sx < a ? a - w.sx : w.sx > b ? w.sx - b : 0;
    return w.sigma + frame_length(gx, w.sy, L2);
  } else {
    // the unfiltered exact mode: its values' enclosures, in intervals
    detail::RoundUpward up;
    auto iv = [](const Expr& x) { return Interval(x.lo(), x.hi()); };
    return interval_window_lower_bound(iv(geo_.sq(h)), iv(w.sx), iv(w.sy), iv(w.p0), iv(w.p1), iv(w.sigma));
  }
}

template <class N>
auto Engine<N>::interval_window_lower_bound(const Interval& L2, const Interval& sx, const Interval& sy, const Interval& p0,
                                            const Interval& p1, const Interval& sigma) -> double {
  const Interval a = p0 * L2, b = p1 * L2;  // the interval's ends on the axis, enclosed
  double gx = 0;                            // the gaps from the box to the segment, as lower bounds
  if (sx.sup() < a.inf())
    gx = (a - sx).inf();
  else if (sx.inf() > b.sup())
    gx = (sx - b).inf();
  const double gy = sy.sup() < 0 ? -sy.sup() : sy.inf() > 0 ? sy.inf() : 0;
  return (sigma + detail::length_over(Interval((std::max)(gx, 0.0)), Interval(gy), L2)).inf();
}

template <class N>
auto Engine<N>::bound_replay_memos() -> void {
  if constexpr (!N::kReplays) return;  // only the filtered engine replays
  if (exact_images_.size() + exact_windows_.size() + exact_drs_.size() + ball_images_.size() + ball_windows_.size() + ball_drs_.size() <=
      kMemoLimit)
    return;
  exact_images_.clear();
  exact_windows_.clear();
  exact_drs_.clear();
  ball_images_.clear();
  ball_windows_.clear();
  ball_drs_.clear();
}

template <class N>
auto Engine<N>::vertex_digits(Index v, int n) -> std::string {
  if constexpr (N::kReplays) {
    ToNearest near;
    const std::string text = ball_dr(dr_[static_cast<size_t>(v)]).decimal(n);
    if (!text.empty()) return text;
  }
  return exact_vertex(v).decimal(n);
}

template <class N>
auto Engine<N>::value(Index v, double& lo, double& hi) -> double {
  if constexpr (N::kReplays) {
    const T& d = *dist_[static_cast<size_t>(v)];
    if (d.sup() - d.inf() <= 0x1p-40 * d.inf()) {
      lo = d.inf(), hi = d.sup();
      return N::approx(d);
    }
    ToNearest n;
    const exact::Ball b = ball_dr(dr_[static_cast<size_t>(v)]);  // tight without building expressions
    exact::Enclosure e = b.bounds();
    if (!(b.finite() && b.accuracy_bits() >= 60)) e = exact::enclose(exact_vertex(v), 64);
    lo = e.lo, hi = e.hi;
    return 0.5 * (e.lo + e.hi);
  } else {
    lo = hi = N::approx(*dist_[static_cast<size_t>(v)]);
    return lo;
  }
}

#define SYSTOLE_ENGINE_INSTANTIATE(N)                                                                                                  \
  template Engine<N>::Engine(const Surface& s, const std::vector<char>& pseudo, Stats& st, bool keep_history, bool prune);             \
  template auto Engine<N>::add_source(const SurfacePoint& given, int src)->void;                                                       \
  template auto Engine<N>::add_query(const SurfacePoint& given)->void;                                                                 \
  template auto Engine<N>::run(const Options& opt)->void;                                                                              \
  template auto Engine<N>::finish_early(const Options& opt, Stop why, double& more)->bool;                                             \
  template auto Engine<N>::forget_unless_final(const Options& opt, double L)->void;                                                    \
  template auto Engine<N>::reachable_vertices() const->std::size_t;                                                                    \
  template auto Engine<N>::remaining_lower_bound()->double;                                                                            \
  template auto Engine<N>::window_lower_bound(Index h, const W& w)->double;                                                            \
  template auto Engine<N>::interval_window_lower_bound(const Interval& L2, const Interval& sx, const Interval& sy, const Interval& p0, \
                                                       const Interval& p1, const Interval& sigma)                                      \
      ->double;                                                                                                                        \
  template auto Engine<N>::bound_replay_memos()->void;                                                                                 \
  template auto Engine<N>::vertex_digits(Index v, int n)->std::string;                                                                 \
  template auto Engine<N>::value(Index v, double& lo, double& hi)->double;
SYSTOLE_ENGINE_INSTANTIATE(detail::FilteredNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::ExactNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::FastNum)
#undef SYSTOLE_ENGINE_INSTANTIATE

}  // namespace systole::geodesic::engine
