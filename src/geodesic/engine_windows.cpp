// The engine: offers to vertices and query points, window lists crossing a
// face, the vertex filter and the list rules, and a window's children
// (engine.hpp).
#include "engine.hpp"

// (Definitions marked inline: the inliner treats them as the in-class
// definitions they were, and the hot path of a list crossing a face stays
// one function.)

namespace systole::geodesic::engine {

template <class N>
inline auto Engine<N>::offer_vertex(Index v, const T& d, int src, Provenance how, std::int32_t dr) -> bool {
  auto& cur = dist_[static_cast<size_t>(v)];
  if (cur) {
    T diff = d - *cur;
    const std::int32_t cur_dr = dr_[static_cast<size_t>(v)];
    if (direct_tie(diff, [&] { return offer_tie_is_zero(dr, cur_dr); })) return false;  // a tie: the way it has is kept
    if (proven_tie(diff, matched_ties_, st_.matched_ties, [&] { return terms_tie(dr, cur_dr); })) return false;
    int s = decide(
        diff, [&] { return ball_difference(dr, exact::Ball(0), cur_dr, exact::Ball(0)); },
        [&] { return exact_difference(dr, Expr(0), cur_dr, Expr(0)); });
    if (s >= 0) return false;
  }
  cur = d;
  dr_[static_cast<size_t>(v)] = dr;
  double a = N::approx(d);
  dist_approx_[static_cast<size_t>(v)] = a;
  label_[static_cast<size_t>(v)] = src;
  prov_[static_cast<size_t>(v)] = how;
  settled_[static_cast<size_t>(v)] = 0;
  sep_h_[static_cast<size_t>(v)] = mesh::kNone;  // the caller sets it for straight apex offers
  queue_.set(a, event_id(v, true));
  return true;
}

template <class N>
inline auto Engine<N>::offer_query(size_t i, const T& d, int src, Provenance how, std::int32_t dr) -> void {
  auto& cur = qdist_[i];
  if (cur) {
    T diff = d - *cur;
    if (N::decide(
            diff, [&] { return exact_difference(dr, Expr(0), qdr_[i], Expr(0)); }, st_) >= 0)
      return;
  }
  cur = d;
  qdr_[i] = dr;
  qlabel_[i] = src;
  qprov_[i] = how;
}

template <class N>
inline auto Engine<N>::face_source(Index h0, const Weights& w, int src) -> void {
  Index hs[3] = {h0, m_.next(h0), m_.prev(h0)};
  for (int k = 0; k < 3; ++k) {
    Index h = hs[k];
    Index g = HalfedgeMesh::twin(h);  // frame(g): origin(g) = tip(h), tip(g) = origin(h)
    Weights wk = {w[static_cast<size_t>(k)], w[static_cast<size_t>((k + 1) % 3)], w[static_cast<size_t>((k + 2) % 3)]};
    T sx, sy;
    point_image(geo_, g, wk, sx, sy);
    const T& L2 = geo_.sq(g);
    Provenance how{Provenance::kFromPoint, src};
    // (the ways in, for continuation_sector: in frame(g) face(h) lies
    // below the axis; at tip(h) = (0, 0) the corner of next(h) turns from
    // the apex to +x, at origin(h) = (L2, 0) the corner of h from −x to the apex)
    if (offer_vertex(m_.tip(h), frame_length(sx, sy, L2), src, how, new_dr({DistanceRecord::kPointCorner, src, h0, k, 0}))) {
      T ax, ay;
      geo_.right_apex(g, ax, ay);
      point_ways_.push_back({m_.tip(h), m_.next(h), ax * sx + ay * sy, ax * sy - ay * sx});
    }
    T dx = sx - L2;
    if (offer_vertex(m_.origin(h), frame_length(dx, sy, L2), src, how, new_dr({DistanceRecord::kPointCorner, src, h0, k, 1})))
      point_ways_.push_back({m_.origin(h), h, L2 - sx, -sy});
    if (!m_.is_boundary(g)) {
      std::int32_t hr =
          new_root({-1, g, static_cast<std::int8_t>(k), kRoot, kZero, kOne}, -1 - src, new_dr({DistanceRecord::kAtSource}), h0);
      add_window(g, {sx, sy, N::zero(), N::one(), N::zero()}, src, hr, 0, 0);  // root 0: σ = 0
    }
  }
}

template <class N>
inline auto Engine<N>::dominated(Index g, const W& v, std::int32_t hist) -> bool {
  const T& L2 = geo_.sq(g);
  Index X = m_.origin(g), Y = m_.tip(g);
  // Exact mode drops a window on a certified sign only, and keeps it on
  // any doubt, which costs no more than the window. So doubles first: a
  // way through X or Y that they do not find shorter is not tried in
  // intervals, nor replayed where the intervals cannot tell (a tie keeps
  // the window too). Most windows are kept, so the cheap test goes first.
  bool try_x = dist_[static_cast<size_t>(X)].has_value(), try_y = dist_[static_cast<size_t>(Y)].has_value();
  // In doubles σ + |(dx, dy)| > D is tested without the root:
  // D − σ < 0, or (dx² + dy²)/L2 > (D − σ)².
  auto longer = [](double sigma, double dx, double dy, double inv, double D) {
    const double r = D - sigma;
    return r < 0 || (dx * dx + dy * dy) * inv > r * r;
  };
  if constexpr (N::kUncertified) {  // fast mode: that test is the decision
    const double l2 = L2, l = len(m_.edge(g)), inv = inv_sq(g);
    if (try_x && longer(v.sigma, v.sx - v.p1 * l2, v.sy, inv, *dist_[static_cast<size_t>(X)] + v.p1 * l)) return true;
    if (try_y && longer(v.sigma, v.sx - v.p0 * l2, v.sy, inv, *dist_[static_cast<size_t>(Y)] + (1 - v.p0) * l)) return true;
    return false;
  }
  if constexpr (N::kReplays) {
    const double l2 = N::approx(L2), sx = N::approx(v.sx), sy = N::approx(v.sy), s = N::approx(v.sigma);
    const double p0 = N::approx(v.p0), p1 = N::approx(v.p1), l = N::approx(len(m_.edge(g))), inv = N::approx(inv_sq(g));
    if (try_x) try_x = longer(s, sx - p1 * l2, sy, inv, N::approx(*dist_[static_cast<size_t>(X)]) + p1 * l);
    if (try_y) try_y = longer(s, sx - p0 * l2, sy, inv, N::approx(*dist_[static_cast<size_t>(Y)]) + (1 - p0) * l);
  }
  if (try_x) {
    T diff = through(v, v.p1, g) - (*dist_[static_cast<size_t>(X)] + times_pos(v.p1, len(m_.edge(g))));
    auto exact = [&] {
      const Expr p1 = exact_end(hist, false, v.p1);
      return exact_difference(sigma_dr(hist), through_local(exact_image(hist), p1, exact_sq(g)), dr_[static_cast<size_t>(X)],
                              p1 * exact::sqrt(exact_sq(g)));
    };
    auto ball = [&] {
      ToNearest n;
      const exact::Ball p1 = ball_end(hist, false, v.p1);
      return ball_difference(sigma_dr(hist), through_local(ball_image(hist), p1, geo_ball_.sq(g)), dr_[static_cast<size_t>(X)],
                             p1 * sqrt(geo_ball_.sq(g)));
    };
    if (decide(diff, ball, exact) > 0) return true;
  }
  if (try_y) {
    T diff = through(v, v.p0, g) - (*dist_[static_cast<size_t>(Y)] + times_pos(N::one() - v.p0, len(m_.edge(g))));
    auto exact = [&] {
      const Expr p0 = exact_end(hist, true, v.p0);
      return exact_difference(sigma_dr(hist), through_local(exact_image(hist), p0, exact_sq(g)), dr_[static_cast<size_t>(Y)],
                              (Expr(1) - p0) * exact::sqrt(exact_sq(g)));
    };
    auto ball = [&] {
      ToNearest n;
      const exact::Ball p0 = ball_end(hist, true, v.p0);
      return ball_difference(sigma_dr(hist), through_local(ball_image(hist), p0, geo_ball_.sq(g)), dr_[static_cast<size_t>(Y)],
                             (exact::Ball(1) - p0) * sqrt(geo_ball_.sq(g)));
    };
    if (decide(diff, ball, exact) > 0) return true;
  }
  return false;
}

template <class N>
inline auto Engine<N>::add_window(Index g, W v, int src, std::int32_t hist, std::int32_t root, std::int32_t turn) -> void {
  if (!N::usable(v.p0) || !N::usable(v.p1)) return;
  if constexpr (N::kReplays) {
    // Intervals widen along long chains of windows; re-tighten them from
    // the exact values (certified Arb enclosures) when they get loose.
    auto width = [](const Interval& x) { return x.sup() - x.inf(); };
    if (N::loose(v, width)) {
      ++st_.refreshes;
      ToNearest n;
      const WindowValues<exact::Ball>& b = ball_window(hist);
      auto tight = [](const exact::Ball& x) {
        exact::Enclosure en = x.bounds();
        return Interval(en.lo, en.hi);
      };
      W t{tight(b.sx), tight(b.sy), tight(b.p0), tight(b.p1), tight(ball_sigma(hist))};
      // balls that still are not 2^-40 of the scale: exact values
      if (N::loose(t, [](const Interval& x) { return 0x1p40 * FilteredNum::kWide * (x.sup() - x.inf()); })) {
        ++st_.exact_refreshes;
        const WE& e = exact_window(hist);
        auto exact_tight = [](const Expr& x) {
          exact::Enclosure en = exact::enclose(x, 80);
          return Interval(en.lo, en.hi);
        };
        t = {exact_tight(e.sx), exact_tight(e.sy), exact_tight(e.p0), exact_tight(e.p1), exact_tight(exact_sigma(hist))};
      }
      v = t;
    }
  }
  if (N::decide(
          v.p1 - v.p0, [&] { return exact_end(hist, false, v.p1) - exact_end(hist, true, v.p0); }, st_) <= 0)
    return;  // empty
  if (dominated(g, v, hist)) {
    ++st_.windows_filtered;
    return;
  }
  // Key: smallest distance over the interval, approximately (order only).
  const T& L2 = geo_.sq(g);
  double lx = N::approx(L2), inv = N::approx(inv_sq(g)), x = N::approx(v.sx), y = N::approx(v.sy), a = N::approx(v.p0), b = N::approx(v.p1);
  double foot = x * inv;
  double q = foot < a ? a : foot > b ? b : foot;
  double dx = x - q * lx;
  double key = N::approx(v.sigma) + std::sqrt((dx * dx + y * y) * inv);
  std::int32_t id;
  if (!free_.empty()) {
    id = free_.back();
    free_.pop_back();
    pool_[static_cast<size_t>(id)] = Window{std::move(v), src, hist, head_[static_cast<size_t>(g)], root, turn};
  } else {
    id = static_cast<std::int32_t>(pool_.size());
    pool_.push_back(Window{std::move(v), src, hist, head_[static_cast<size_t>(g)], root, turn});
  }
  head_[static_cast<size_t>(g)] = id;
  if (max_windows_ && st_.windows_created >= max_windows_)
    throw NumericLimit("the window budget of " + std::to_string(max_windows_) +
                       " windows was reached: shortest paths cross edges about as often as the triangles' aspect ratio, "
                       "so needle triangles need very many; try the intrinsic Delaunay triangulation "
                       "(--intrinsic-delaunay: it helps unless the needles are intrinsic, as on a thin cone) "
                       "or raise the budget (--max-windows N, 0 for none)");
  if (key < list_key_[static_cast<size_t>(g)]) {
    list_key_[static_cast<size_t>(g)] = key;
    queue_.set(key, event_id(g, false));
  }
  ++st_.windows_created;
}

template <class N>
inline auto Engine<N>::propagate_list(Index h) -> void {
  std::int32_t first = head_[static_cast<size_t>(h)];
  head_[static_cast<size_t>(h)] = -1;
  list_key_[static_cast<size_t>(h)] = std::numeric_limits<double>::infinity();  // (its event was just popped)
  batch_.clear();
  for (std::int32_t id = first; id >= 0;) {
    Window& w = pool_[static_cast<size_t>(id)];
    std::int32_t next = w.next;
    ++st_.windows_processed;
    batch_.push_back(Item{std::move(w), 0, 0, T{}});  // (the endpoint filter ran when it was made)
    free_.push_back(id);
    id = next;
  }
  if (prune_) prune_dominated(h);
  if (batch_.empty()) return;
  if (window_log_)
    for (const Item& it : batch_) window_log_->push_back({h, it.w.hist});
  const T& L2 = geo_.sq(h);
  const T cx = geo_.apex_x_of(h);
  const T cy = geo_.apex_y_of(h);
  const Index C = m_.origin(m_.prev(h));
  const size_t Cs = static_cast<size_t>(C);
  // Pass 1: where each window's cone lies w.r.t. C; queries; apex offers.
  std::ptrdiff_t sep_item = -1;  // the item of this batch that set C's separator
  for (size_t i = 0; i < batch_.size(); ++i) {
    Item& it = batch_[i];
    const W& v = it.w.v;
    if (!queries_in(m_.face(h)).empty()) offer_queries(h, it.w);
    T p0x = times_pos(v.p0, L2), p1x = times_pos(v.p1, L2);
    T or0 = geo_.orient(v.sx, v.sy, p0x, cx, cy), or1 = geo_.orient(v.sx, v.sy, p1x, cx, cy);
    it.o0 = static_cast<std::int8_t>(orientation(h, or0, it.w.hist, true, v.p0));
    it.o1 = static_cast<std::int8_t>(orientation(h, or1, it.w.hist, false, v.p1));
    const bool split = it.o0 <= 0 && it.o1 >= 0;
    if (!split) {
      // Fast mode only: a vertex within rounding of a boundary ray.
      T scale = (cx - v.sx) * (cx - v.sx) + (cy - v.sy) * (cy - v.sy) + L2 * L2;
      if (N::grazes(or0, scale) || N::grazes(or1, scale)) {
        T dx = cx - v.sx, dy = cy - v.sy;
        offer_vertex(C, v.sigma + frame_length_to(dx, dy, h), it.w.src, {Provenance::kWindow, it.w.hist},
                     new_dr({DistanceRecord::kApex, it.w.hist}));
      }
      continue;
    }
    T dx = cx - v.sx, dy = cy - v.sy;
    it.to_apex = v.sigma + frame_length_to(dx, dy, h);
    if (offer_vertex(C, it.to_apex, it.w.src, {Provenance::kWindow, it.w.hist}, new_dr({DistanceRecord::kApex, it.w.hist}))) {
      sep_h_[Cs] = h;
      sep_hist_[Cs] = it.w.hist;
      sep_sp_[Cs] = geo_.hit(v.sx, v.sy, cx, cy, L2);
      sep_item = static_cast<std::ptrdiff_t>(i);
    }
  }
  // The separator: C's own shortest way when it came straight through this
  // edge, else the batch's shortest way to C (straight, or bent at the end
  // of a window nearest C: a real path as well).
  Sep sep;
  if (sep_h_[Cs] == h) {
    sep = {sep_item, true, sep_sp_[Cs], *dist_[Cs]};
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < batch_.size(); ++i) {
      Item& it = batch_[i];
      double a;
      if (it.o0 <= 0 && it.o1 >= 0) {
        a = N::approx(it.to_apex);
      } else if constexpr (N::kReplays) {
        a = bent_to_apex_approx(h, it, cx, cy);  // (any real way to C makes a sound separator)
      } else {
        it.to_apex = bent_to_apex(h, it, cx, cy);
        a = N::approx(it.to_apex);
      }
      if (a < best) best = a, sep.item = static_cast<std::ptrdiff_t>(i);
    }
    Item& b = batch_[static_cast<size_t>(sep.item)];
    if constexpr (N::kReplays) {
      if (!(b.o0 <= 0 && b.o1 >= 0)) b.to_apex = bent_to_apex(h, b, cx, cy), b.bent_made = true;
    }
    sep.value = b.to_apex;
    const bool split = b.o0 <= 0 && b.o1 >= 0;
    sep.sp = split ? geo_.hit(b.w.v.sx, b.w.v.sy, cx, cy, L2) : b.o0 > 0 ? b.w.v.p0 : b.w.v.p1;
  }
  // Pass 2: children, restricted by the separator.
  for (size_t i = 0; i < batch_.size(); ++i) {
    Item& it = batch_[i];
    const W& v = it.w.v;
    bool left, right;
    const bool split = it.o0 <= 0 && it.o1 >= 0;
    if (split) {
      left = it.o0 < 0;
      right = it.o1 > 0;
    } else {
      left = it.o1 < 0;
      right = !left;
    }
    if (prune_ && static_cast<std::ptrdiff_t>(i) != sep.item) {
      // Rays reaching C–B are dropped when the window lies wholly left of s,
      // rays reaching C–A when it lies wholly right of s (signs the
      // intervals settle only: the rule is optional).
      if (right && N::sure(v.p1 - sep.sp) == -1 && no_shorter_to_apex(h, it, sep, cx, cy)) right = false;
      if (left && N::sure(v.p0 - sep.sp) == 1 && no_shorter_to_apex(h, it, sep, cx, cy)) left = false;
    }
    emit_children(h, cx, cy, it.w, split, left, right);
  }
}

template <class N>
inline auto Engine<N>::prune_dominated(Index h) -> void {
  const size_t n = batch_.size();
  if (n < 2) return;
  const double l2 = N::approx(geo_.sq(h)), inv = N::approx(inv_sq(h));
  approx_.resize(n);
  auto at = [&](const Approx& a, double t) {
    double dx = a.x - t * l2;
    return a.s + std::sqrt((dx * dx + a.y * a.y) * inv);
  };
  // (a window's distances at its ends, d0 and d1, are wanted only when
  // another one contains its interval: made then, NaN until)
  constexpr double kNotYet = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < n; ++i) {
    const W& v = batch_[i].w.v;
    approx_[i] = {N::approx(v.sx), N::approx(v.sy), N::approx(v.sigma), N::approx(v.p0), N::approx(v.p1), kNotYet, kNotYet};
  }
  auto at_least_zero = [](int s) { return s == 0 || s == 1; };
  // Only overlapping windows can prune each other: a sweep along the edge
  // (windows sorted by start, with the farthest end reached so far) lists
  // them without looking at every pair.
  order_.resize(n);
  for (size_t i = 0; i < n; ++i) order_[i] = i;
  std::sort(order_.begin(), order_.end(), [&](size_t a, size_t b) { return approx_[a].p0 < approx_[b].p0; });
  rank_.resize(n);
  reach_.resize(n);
  for (size_t r = 0; r < n; ++r) {
    rank_[order_[r]] = r;
    reach_[r] = (std::max)(r ? reach_[r - 1] : -1.0, approx_[order_[r]].p1);
  }
  dead_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    Approx& ai = approx_[i];
    // A window containing i's interval starts no later (ties in the order
    // aside, which only cost a missed pruning) and reaches its end: the
    // scan back stops where no earlier window does (the windows that reach
    // only its start cannot contain it).
    for (size_t r = rank_[i]; r-- > 0 && reach_[r] >= ai.p1 && reach_[r] > ai.p0;) {
      const size_t j = order_[r];
      const Approx& aj = approx_[j];
      if (aj.p0 > ai.p0 || aj.p1 < ai.p1) continue;
      if (std::isnan(ai.d0)) ai.d0 = at(ai, ai.p0), ai.d1 = at(ai, ai.p1);
      if (!(ai.d0 > at(aj, ai.p0) && ai.d1 > at(aj, ai.p1))) continue;  // cheap prefilter
      const W& v = batch_[i].w.v;
      const W& o = batch_[j].w.v;
      if (at_least_zero(N::sure(v.p0 - o.p0)) && at_least_zero(N::sure(o.p1 - v.p1)) && beats(h, batch_[j], batch_[i], v.p0, v.p1)) {
        dead_[i] = 1;
        break;
      }
    }
  }
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    if (dead_[i]) {
      ++st_.windows_filtered;
      continue;
    }
    if (k != i) batch_[k] = std::move(batch_[i]);
    ++k;
  }
  batch_.resize(k);
}

template <class N>
inline auto Engine<N>::bent_to_apex(Index h, const Item& it, const T& cx, const T& cy) -> T {
  const W& v = it.w.v;
  const T& L2 = geo_.sq(h);
  const T& p = it.o0 > 0 ? v.p0 : v.p1;
  T dx = cx - times_pos(p, L2);
  return through(v, p, h) + frame_length_to(dx, cy, h);
}

template <class N>
inline auto Engine<N>::bent_to_apex_approx(Index h, const Item& it, const T& cx, const T& cy) const -> double {
  const W& v = it.w.v;
  const double inv = N::approx(inv_sq(h)), px = N::approx(it.o0 > 0 ? v.p0 : v.p1) * N::approx(geo_.sq(h));
  return N::approx(v.sigma) + frame_length_times(N::approx(v.sx) - px, N::approx(v.sy), inv) +
         frame_length_times(N::approx(cx) - px, N::approx(cy), inv);
}

template <class N>
inline auto Engine<N>::no_shorter_to_apex(Index h, Item& it, const Sep& sep, const T& cx, const T& cy) -> bool {
  if (!(it.o0 <= 0 && it.o1 >= 0)) {
    if constexpr (N::kReplays) {
      if (!it.bent_made) {
        // Answering no never costs more than a pruning missed, so the
        // intervals are made only where the doubles do not find this way
        // shorter than the separator's.
        if (bent_to_apex_approx(h, it, cx, cy) < N::approx(sep.value)) return false;
        it.to_apex = bent_to_apex(h, it, cx, cy);
        it.bent_made = true;
      }
    } else if (sep.own) {
      it.to_apex = bent_to_apex(h, it, cx, cy);
    }
  }
  int s = N::sure(it.to_apex - sep.value);
  return s == 0 || s == 1;
}

template <class N>
inline auto Engine<N>::offer_queries(Index h, const Window& w) -> void {
  const W& v = w.v;
  const T& L2 = geo_.sq(h);
  const T cx = geo_.apex_x_of(h);
  const T cy = geo_.apex_y_of(h);
  T p0x = v.p0 * L2, p1x = v.p1 * L2;
  for (const Query& q : queries_in(m_.face(h))) {
    Weights wq = rotate_to(h, q.h0, q.w);
    T qx = wq[1] * L2 + wq[2] * cx, qy = wq[2] * cy;
    std::optional<std::array<Expr, 3>> qe;
    auto qexact = [&](bool first) {
      if (!qe) qe = query_weights_exact(q.index, h);
      return orient_exact(h, w.hist, first, first ? v.p0 : v.p1, &*qe);
    };
    if (N::decide(
            geo_.orient(v.sx, v.sy, p0x, qx, qy), [&] { return qexact(true); }, st_) <= 0 &&
        N::decide(
            geo_.orient(v.sx, v.sy, p1x, qx, qy), [&] { return qexact(false); }, st_) >= 0) {
      T dx = qx - v.sx, dy = qy - v.sy;
      offer_query(q.index, v.sigma + frame_length(dx, dy, L2), w.src, {Provenance::kWindow, w.hist},
                  new_dr({DistanceRecord::kQueryWindow, w.hist, static_cast<std::int32_t>(q.index)}));
    }
  }
}

template <class N>
inline auto Engine<N>::emit_children(Index h, const T& cx, const T& cy, const Window& w, bool split, bool left, bool right) -> void {
  // On any surface a shortest path does not turn once round a vertex v
  // (crossing its edges one after another until it meets the first again):
  // between the two crossings x, y of that edge it would sweep v's whole
  // angle Θ < 2π, which takes r_x² + r_y² − 2·r_x·r_y·cos Θ > (r_x − r_y)²
  // (r the distance from v), the length along the edge. (A straight line
  // sweeps less than π round any point, so only vertices of angle below π
  // see such windows: round a thin cone's apex they would turn for ever.)
  const std::int32_t left_turn = w.turn > 0 ? w.turn + 1 : 1, right_turn = w.turn < 0 ? w.turn - 1 : -1;
  left = left && static_cast<std::uint32_t>(left_turn) < turn_limit_[static_cast<size_t>(m_.origin(h))];
  right = right && static_cast<std::uint32_t>(-right_turn) < turn_limit_[static_cast<size_t>(m_.tip(h))];
  const W& v = w.v;
  auto zero = [] { return N::zero(); };
  auto one = [] { return N::one(); };
  if (left) {
    Index g = HalfedgeMesh::twin(m_.prev(h));
    if (!m_.is_boundary(g)) {
      End e0 = N::is_exact_zero(v.p0) ? kZero : kRayP0;  // ray through A
      End e1 = split ? kOne : kRayP1;                    // ray through C
      std::int32_t hr = new_hist({w.hist, g, -1, kLeft, e0, e1});
      add_window(g, child_values<T>(geo_, v, h, cx, cy, kLeft, e0, e1, zero, one), w.src, hr, w.root, left_turn);
    }
  }
  if (right) {
    Index g = HalfedgeMesh::twin(m_.next(h));
    if (!m_.is_boundary(g)) {
      End e0 = split ? kZero : kRayP0;                 // ray through C
      End e1 = N::is_exact_one(v.p1) ? kOne : kRayP1;  // ray through B
      std::int32_t hr = new_hist({w.hist, g, -1, kRight, e0, e1});
      add_window(g, child_values<T>(geo_, v, h, cx, cy, kRight, e0, e1, zero, one), w.src, hr, w.root, right_turn);
    }
  }
}

#define SYSTOLE_ENGINE_INSTANTIATE(N)                                                                                        \
  template auto Engine<N>::offer_vertex(Index v, const T& d, int src, Provenance how, std::int32_t dr)->bool;                \
  template auto Engine<N>::offer_query(size_t i, const T& d, int src, Provenance how, std::int32_t dr)->void;                \
  template auto Engine<N>::face_source(Index h0, const Weights& w, int src)->void;                                           \
  template auto Engine<N>::dominated(Index g, const W& v, std::int32_t hist)->bool;                                          \
  template auto Engine<N>::add_window(Index g, W v, int src, std::int32_t hist, std::int32_t root, std::int32_t turn)->void; \
  template auto Engine<N>::propagate_list(Index h)->void;                                                                    \
  template auto Engine<N>::prune_dominated(Index h)->void;                                                                   \
  template auto Engine<N>::bent_to_apex(Index h, const Item& it, const T& cx, const T& cy)->T;                               \
  template auto Engine<N>::bent_to_apex_approx(Index h, const Item& it, const T& cx, const T& cy) const->double;             \
  template auto Engine<N>::no_shorter_to_apex(Index h, Item& it, const Sep& sep, const T& cx, const T& cy)->bool;            \
  template auto Engine<N>::offer_queries(Index h, const Window& w)->void;                                                    \
  template auto Engine<N>::emit_children(Index h, const T& cx, const T& cy, const Window& w, bool split, bool left, bool right)->void;
SYSTOLE_ENGINE_INSTANTIATE(detail::FilteredNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::ExactNum)
SYSTOLE_ENGINE_INSTANTIATE(detail::FastNum)
#undef SYSTOLE_ENGINE_INSTANTIATE

}  // namespace systole::geodesic::engine
