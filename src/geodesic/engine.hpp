// The window-propagation engine behind geodesic/distance.hpp (internal):
// Chen & Han's continuous Dijkstra (1990) with the list rules of Qin et al.
// (2016) and Xin & Wang's filter (2009), written once and instantiated for
// three number policies (number_policies.hpp; one step of a window across a
// face is window_step.hpp):
//   * filtered (the exact mode): every value is a double interval; a decision
//     the interval cannot settle is re-decided exactly on values rebuilt from
//     the window's recorded ancestry ("replay");
//   * exact-unfiltered (every value an Expr; a cross-check of the filter);
//   * fast (plain double; same code, no guarantee).
// This header is the table of contents: the records, the class with its
// phases, and the data. The phases are defined in
//   engine_run.cpp             set-up, the event loop, the certified stops;
//   engine_windows.cpp         offers, window lists, the vertex filter and
//                              the list rules, children of a window;
//   engine_pseudo_sources.cpp  pseudo-sources and their continuation sectors;
//   engine_replay.cpp          distance records and exact / ball replays;
//   engine_ties.cpp            ties proven directly or from their terms;
//   engine_paths.cpp           shortest paths traced back through the records;
// and distance.cpp runs it (GeodesicSolver, vertex_distances).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "../exact/ball.hpp"
#include "../exact/radical_field.hpp"
#include "../support/chunked_vector.hpp"
#include "../support/huge_pages.hpp"
#include "../support/indexed_heap.hpp"
#include "continuation_sector.hpp"
#include "engine_interval.hpp"
#include "number_policies.hpp"
#include "per_element.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geometry/angles.hpp"
#include "window_comparison.hpp"
#include "window_records.hpp"
#include "window_step.hpp"
#include "windowed_solve.hpp"

namespace systole::geodesic::engine {

using detail::child_values;
using detail::End;
using detail::ExactNum;
using detail::FastNum;
using detail::FilteredNum;
using detail::frame_length;
using detail::frame_length_times;
using detail::Geo;
using detail::Image;
using detail::Interval;
using detail::kLeft;
using detail::kOne;
using detail::kRayP0;
using detail::kRayP1;
using detail::kRight;
using detail::kRoot;
using detail::kZero;
using detail::map_image;
using detail::PerElement;
using detail::RoundingFor;
using detail::Side;
using detail::sqrt_up;
using detail::squared;
using detail::times_pos;
using detail::ToNearest;
using detail::WindowValues;
using exact::Rational;
using mesh::HalfedgeMesh;
using support::ArenaAllocator;
using support::Table;

template <class N>
class Engine {
  using T = typename N::T;
  using W = WindowValues<T>;
  using WE = WindowValues<Expr>;

  // A window lies on the edge of the halfedge whose list holds it and
  // propagates into that halfedge's face.
  struct Window {
    W v;  // image (y < 0), interval, σ
    int src;
    std::int32_t hist;
    std::int32_t next;  // next window of the same list (-1: last)
    std::int32_t root;  // which spawn (or point source) it descends from: same root, same σ
    // Its last steps turning round one vertex: +k after k left children in a
    // row (round the origin of its halfedge), -k after k right ones (round
    // the tip); 0 on a root's.
    std::int32_t turn;
  };
  // The tree of windows, kept compactly: enough to replay any window exactly
  // and to trace paths back. One record per window made (exact mode keeps
  // them all), 8 bytes packed (window_records.hpp); what only roots need is
  // in RootRec (the records are the largest part of an exact solve's memory).
  using WindowRecord = detail::WindowRecord;
  struct RootRec {
    std::int32_t hist;    // the root's record
    std::int32_t dr;      // distance record of σ
    Index h0;             // point sources: the face halfedge of the weights
    std::int32_t origin;  // pseudo-source vertex (>= 0) or -1 - source index
    // A pseudo-source's window starts and ends where its sector's directions
    // do (spawn: then e0 = kRayP0, e1 = kRayP1, rays from the vertex through
    // these points); else 0 and 1.
    double p0 = 0, p1 = 1;
  };
  // Immutable records of how a distance was obtained (for exact replay).
  struct DistanceRecord {
    enum Kind : std::uint8_t { kAtSource, kEdge, kApex, kPointCorner, kQueryWindow, kQueryVertex, kQueryPoint } kind;
    std::int32_t a = -1, b = -1, c = -1, d = -1;
  };
  // How a vertex or query point got its current distance (for paths).
  struct Provenance {
    enum Kind : std::uint8_t { kNone, kSource, kFromVertex, kFromPoint, kWindow } kind = kNone;
    std::int32_t a = -1;  // kFromVertex: the vertex; kFromPoint: source index; kWindow: history record
  };
  // Events: a window list (by halfedge) or a vertex, as one id of the queue.
  static std::uint32_t event_id(Index id, bool is_vertex) { return 2 * static_cast<std::uint32_t>(id) + (is_vertex ? 1 : 0); }
  struct Query {
    std::size_t index;
    Index f;
    Index h0;  // the weights are on the corners origin(h0), tip(h0), apex (h0 in face f)
    std::array<T, 3> w;
  };
  using Weights = std::array<T, 3>;
  // A window of the list being propagated, with where its cone lies w.r.t. the apex.
  struct Item {
    Window w;
    std::int8_t o0, o1;  // orientation of C w.r.t. the rays through p0 and p1
    T to_apex;           // distance to C through the window (straight when C is in its cone)
    // Exact mode: whether to_apex is made yet for a window whose cone misses
    // C (bent_to_apex in intervals is wanted only where doubles cannot tell)
    bool bent_made = false;
  };
  // The one-angle-one-split separator of a batch: a way to C of length
  // `value` crossing the edge at parameter sp; `own` when it is C's recorded
  // shortest way, else the batch's item `item`.
  struct Sep {
    std::ptrdiff_t item = -1;
    bool own = false;
    T sp{}, value{};
  };

 public:
  Engine(const Surface& s, const std::vector<char>& pseudo, Stats& st, bool keep_history, bool prune);

  void add_source(const SurfacePoint& given, int src);

  void add_query(const SurfacePoint& given);

  void run(const Options& opt);

  // An early stop (radius or targets), made certain. The keys only order
  // the work (they are approximations), so the stop is checked with a
  // certified lower bound L of every distance the work left can still give
  // (remaining_lower_bound): a recorded distance whose upper bound is at most
  // L is final (anything shorter would have to come from that work). The
  // distances the stop is for — the targets, or every one that may be within
  // the radius — must all be final; then the others that are not final, or
  // surely beyond the radius, are forgotten (+inf). Else false, with the key
  // to go on to.
  enum class Stop { kRadius, kTargets, kAllVertices };
  bool finish_early(const Options& opt, Stop why, double& more);
  // Forgets (+inf) the distances not certified final below L, or surely
  // beyond the radius.
  void forget_unless_final(const Options& opt, double L);
  // Vertices in the components of the sources (over faces glued along edges).
  std::size_t reachable_vertices() const;
  // Certified ends of a value (fast mode: the double itself).
  static double lower_of(const T& x) { return N::lower(x); }
  static double upper_of(const T& x) { return N::upper(x); }
  // A lower bound of every distance the work left can give: of each window
  // still in a list (its σ plus the distance from its image to its
  // interval; its descendants are no shorter), and of each vertex that is
  // not settled (its spawn's windows and edges start from its final
  // distance, which is its recorded one or comes from those windows).
  // Certified in exact mode (intervals, the FPU rounding upward).
  double remaining_lower_bound();
  double window_lower_bound(Index h, const W& w);
  // σ plus the distance from the image's box (sx, sy) to the interval's
  // segment [p0, p1]·L2 on the axis, as a certified lower bound (the FPU
  // rounding upward).
  static double interval_window_lower_bound(const Interval& L2, const Interval& sx, const Interval& sy, const Interval& p0,
                                            const Interval& p1, const Interval& sigma);

  // The replays' memos (images, windows and distances by record) serve the
  // replays of one neighbourhood; kept whole they would grow with the solve.
  // Between events nothing refers into them, so past a bound they are
  // dropped and what a later replay needs is made again.
  static constexpr size_t kMemoLimit = 1 << 13;
  void bound_replay_memos();

  const Table<double>& dist_approx() const { return dist_approx_; }
  const Table<int>& labels() const { return label_; }
  bool reached(Index v) const { return dist_[static_cast<size_t>(v)].has_value(); }
  /// Exact distance of vertex v (replayed from its record when filtered).
  Expr exact_vertex(Index v) {
    if constexpr (N::kSymbolic)
      return *dist_[static_cast<size_t>(v)];
    else
      return exact_dr(dr_[static_cast<size_t>(v)]);
  }
  // A certified enclosure [lo, hi] of vertex v's distance and the double
  // reported for it (exact modes). The interval the engine carried is used
  // when it is tight to 2^-40 relative (the usual case: sources are tracked
  // as discs, so widths grow only by rounding, ~1e-13 after hundreds of
  // windows); otherwise the distance record is replayed in balls, and as an
  // exact expression when the balls lost too much.
  // n correct digits of the distance at v: from its record replayed in balls,
  // or, when those are not accurate enough, from its exact expression.
  std::string vertex_digits(Index v, int n);
  double value(Index v, double& lo, double& hi);

  Path vertex_path(Index v);
  Path query_path(size_t i);

  // ---- the windows of a solve (windowed_solve.hpp) ---------------------------
  // With a log set (and history kept), every window is logged as it is
  // propagated into the face of its halfedge, after the list rules: the
  // windows that can carry a shortest path into that face.
  std::vector<FaceWindow>* window_log_ = nullptr;
  // Propagate the whole front (up to the radius), not only until every
  // vertex is final: what the windows' searches need.
  bool whole_front_ = false;
  // Window record r exactly: its image and interval in the frame of its
  // halfedge (window_step.hpp), σ, and where its straight part starts: a
  // pseudo-source vertex (>= 0) or source -1 - i.
  const WE& exact_window_values(std::int32_t r) { return exact_window(r); }
  Expr exact_window_sigma(std::int32_t r) {
    ToNearest n;
    return exact_sigma(r);
  }
  std::int32_t window_origin(std::int32_t r) const {
    while (hist_[static_cast<size_t>(r)].parent >= 0) r = hist_[static_cast<size_t>(r)].parent;
    return root_rec(r).origin;
  }
  // The path through window record r to the point Q = (qx, qy) of its
  // halfedge's frame (Q in the face of the halfedge, in the window's cone):
  // the origin's own shortest path, then the straight segment. Its length is
  // σ + |Q − image| / |h| (the frame is scaled by |h|).
  Path window_path(std::int32_t r, const Expr& qx, const Expr& qy);
  // Edge walks homotopic (ends fixed) to the shortest path from the source
  // to vertex v, and to the path through window record r up to
  // origin(h_r): each straight stretch replaced by the left side of the
  // strip of faces it crosses (a left child keeps that side's vertex, a
  // right child steps along twin(prev(h)) to the apex). Vertex sources only.
  std::vector<Index> walk_to_vertex(Index v);
  std::vector<Index> walk_to_window(std::int32_t r);
  // A point of frame(h) in the frame of g, a halfedge of the same face.
  void to_sibling_frame(Index h, Index g, const Expr& x, const Expr& y, Expr& X, Expr& Y);
  void exact_apex(Index h, Expr& cx, Expr& cy) { geo_exact_.apex_of(h, cx, cy); }
  const Expr& exact_squared_length(Index h) { return exact_sq(h); }

 private:
  // The walk of record r's chain from its root's vertex z to origin(h_r); z.
  std::vector<Index> chain_walk(std::int32_t r, Index& z);
  // ---- data access -----------------------------------------------------------
  const Expr& exact_sq(Index h) const { return sq_exact_[static_cast<size_t>(HalfedgeMesh::edge(h))]; }
  // Exact mode: an enclosure of √h_f from the squared lengths' intervals,
  // h = 4ab − (a + b − c)² (the engine rounds upward); the exact root only
  // when that is not tight to 2^-44 (cancellation: needles).
  Interval interval_root(Index f) {
    Index h = m_.face_halfedge(f);
    const T &a = geo_.sq(h), &b = geo_.sq(m_.next(h)), &c = geo_.sq(m_.prev(h));
    const T x = a + b - c;
    const T q = T(4) * a * b - squared(x);
    if (q.inf() > 0 && q.sup() - q.inf() <= 0x1p-44 * q.inf()) return sqrt_up(q);
    ToNearest n;
    // Rational squared lengths (every embedded mesh): the enclosure
    // exact::sqrt(heron16) would get, from the rational h itself, without
    // making expression nodes: their inserts into the shared table of
    // rationals cost a solve in a forked child copy-on-write faults (the
    // table is the parent's).
    if (const std::optional<exact::Rational> h16 = s_.heron16_rational(f)) {
      double lo, hi;
      exact::sqrt_enclosure(*h16, lo, hi);
      return Interval(lo, hi);
    }
    return N::from(root_exact_[static_cast<size_t>(f)]);
  }
  // 4·area of face f in doubles from its side lengths, sorted a ≥ b ≥ c:
  // 16·area² = (a+(b+c))(c-(a-b))(c+(a-b))(a+(b-c)) (Kahan, "Miscalculating
  // area and angles of a needle-like triangle"), stable for needles.
  double fast_root(Index f) const {
    Index h = m_.face_halfedge(f);
    double l[3] = {std::sqrt(N::approx(sq_[static_cast<size_t>(m_.edge(h))])),
                   std::sqrt(N::approx(sq_[static_cast<size_t>(m_.edge(m_.next(h)))])),
                   std::sqrt(N::approx(sq_[static_cast<size_t>(m_.edge(m_.prev(h)))]))};
    std::sort(l, l + 3, std::greater<double>());
    const double a = l[0], b = l[1], c = l[2];
    double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    return std::sqrt(p > 0 ? p : 0);
  }
  const T& len(Index e) {
    if (!have_len_[static_cast<size_t>(e)]) {
      len_[static_cast<size_t>(e)] = N::sqrt(sq_[static_cast<size_t>(e)]);
      have_len_[static_cast<size_t>(e)] = 1;
    }
    return len_[static_cast<size_t>(e)];
  }
  Expr exact_or_value(const T& d, std::int32_t dr) {
    if constexpr (N::kSymbolic)
      return d;
    else if constexpr (N::kReplays)
      return exact_dr(dr);
    else
      return Expr(exact::rational_from_double(d));
  }
  std::int32_t new_dr(DistanceRecord r) {
    if (!keep_history_) return -1;  // nothing will be replayed or traced
    drs_.push_back(r);
    return static_cast<std::int32_t>(drs_.size() - 1);
  }

  // A source or query point as weights on the corners (origin, tip, apex) of
  // the face of a halfedge; edge points give one entry per adjacent face.
  template <class P>
  std::vector<std::pair<Index, std::array<typename P::T, 3>>> face_weights(const SurfacePoint& p) {
    using U = typename P::T;
    std::vector<std::pair<Index, std::array<U, 3>>> out;
    if (p.kind == SurfacePoint::Kind::kFace) {
      out.push_back({m_.face_halfedge(p.element), {P::from(Expr(p.bary[0])), P::from(Expr(p.bary[1])), P::from(Expr(p.bary[2]))}});
    } else if (p.kind == SurfacePoint::Kind::kEdge) {
      Index h = HalfedgeMesh::halfedge(p.element);
      U t = P::from(Expr(p.t)), u = P::from(Expr(exact::Rational(1) - p.t));
      if (!m_.is_boundary(h)) out.push_back({h, {u, t, P::from(Expr(0))}});
      Index g = HalfedgeMesh::twin(h);
      if (!m_.is_boundary(g)) out.push_back({g, {t, u, P::from(Expr(0))}});
    }
    return out;
  }
  // Weights given w.r.t. halfedge from, re-expressed w.r.t. halfedge to (same face).
  template <class A>
  A rotate_to(Index to, Index from, const A& w) {
    A r = w;
    Index h = from;
    for (int k = 0; k < 3 && h != to; ++k) {
      h = m_.next(h);
      r = {r[1], r[2], r[0]};
    }
    return r;
  }
  // Straight-line distance in the face of h between two points given by
  // weights on the corners of h: d² = -Σ_{i<j} δ_i δ_j |c_i c_j|², δ = a - b.
  template <class U, class A, class S>
  U straight_in_face(const Geo<U>& geo, Index h, const A& a, const A& b, S sqrt_fn) {
    U d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return sqrt_fn(-(d0 * d1 * geo.sq(h) + d1 * d2 * geo.sq(m_.next(h)) + d2 * d0 * geo.sq(m_.prev(h))));
  }
  // Image of a point source's root window on edge g = twin(hs[k]).
  template <class U, class A>
  void point_image(const Geo<U>& geo, Index g, const A& wk, U& sx, U& sy) {
    // wk = weights on (origin(hs[k]), tip(hs[k]), apex); frame(g) has tip(hs[k]) at 0, origin(hs[k]) at L2
    U ax, ay;
    geo.right_apex(g, ax, ay);
    sx = wk[0] * geo.sq(g) + wk[2] * ax;
    sy = wk[2] * ay;
  }

  // ---- exact replay ------------------------------------------------------------
  // Replays give a window's geometry (image, interval) only; its σ is the
  // distance record of its root (every descendant keeps it),
  // obtained apart: a σ is the whole geodesic back to the source — a sum
  // over every pseudo-source on the way, each a replayed window of its own —
  // which a test of the window's geometry (orientations, emptiness) never
  // needs, and building it is most of a deep replay's cost.
  const WE& exact_window(std::int32_t r) {
    ToNearest n;
    return replay(r, exact_windows_, geo_exact_, [](const Expr& x) -> const Expr& { return x; });
  }
  // The window of record r in certified balls (no expression graph): what
  // re-tightening needs.
  const WindowValues<exact::Ball>& ball_window(std::int32_t r) {
    ToNearest n;
    return replay(r, ball_windows_, geo_ball_, [](const Expr& x) { return exact::Ball(x); });
  }
  // The distance record of window record r's σ.
  std::int32_t sigma_dr(std::int32_t r) const {
    while (hist_[static_cast<size_t>(r)].parent >= 0) r = hist_[static_cast<size_t>(r)].parent;
    return root_rec(r).dr;
  }
  Expr exact_sigma(std::int32_t r) { return exact_dr(sigma_dr(r)); }
  exact::Ball ball_sigma(std::int32_t r) { return ball_dr(sigma_dr(r)); }

  // Distance records form a tree (each is an earlier record plus a local
  // term: an edge, or a window's straight way from its root). parent_dr is
  // the earlier record (-1 at the source), local_* the term.
  std::int32_t parent_dr(std::int32_t id) const;
  Expr local_exact(std::int32_t id);
  exact::Ball local_ball(std::int32_t id);
  // A distance record in balls (exact_dr without the expression graph).
  exact::Ball ball_dr(std::int32_t id);
  // (d(a) + x) − (d(b) + y) for distance records a, b, with their common
  // history cancelled: two ways to one vertex usually share all but their
  // last few terms (the same pseudo-source, or a vertex reached from it),
  // and a tie between them is then a comparison of a few square roots over
  // a few unfoldings instead of two sums over the whole geodesic.
  template <class U, class Local>
  U difference(std::int32_t a, U x, std::int32_t b, U y, Local&& local) {
    // A record is made after the one it extends (parent id < id): stepping
    // up from the larger id meets the common ancestor (or -1 for both).
    while (a != b) {
      if (a > b) {
        x = x + local(a);
        a = parent_dr(a);
      } else {
        y = y + local(b);
        b = parent_dr(b);
      }
    }
    return x - y;
  }
  Expr exact_difference(std::int32_t a, Expr x, std::int32_t b, Expr y) {
    ToNearest n;
    return difference(a, std::move(x), b, std::move(y), [this](std::int32_t k) { return local_exact(k); });
  }
  exact::Ball ball_difference(std::int32_t a, exact::Ball x, std::int32_t b, exact::Ball y) {
    ToNearest n;
    return difference(a, std::move(x), b, std::move(y), [this](std::int32_t k) { return local_ball(k); });
  }
  // Rebuilds window r from its records in number type U, walking up to the
  // nearest memoised ancestor (iteratively: chains are long).
  // conv: exact constants to U. σ is left 0 (sigma_dr gives it).
  template <class U, class Conv>
  const WindowValues<U>& replay(std::int32_t r, std::unordered_map<std::int32_t, WindowValues<U>>& memo, const Geo<U>& geo, Conv conv) {
    auto it = memo.find(r);
    if (it != memo.end()) return it->second;
    std::vector<std::int32_t> chain;
    for (std::int32_t k = r; k >= 0 && !memo.count(k); k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
    for (size_t i = chain.size(); i-- > 0;) {
      const WindowRecord& hr = hist_[static_cast<size_t>(chain[i])];
      WindowValues<U> v;
      if (hr.parent < 0) {
        root_image(chain[i], geo, conv, v.sx, v.sy);
        v.p0 = conv(Expr(anchor_t(chain[i], true)));
        v.p1 = conv(Expr(anchor_t(chain[i], false)));
        v.sigma = U(0);  // not replayed: sigma_dr
      } else {
        const WindowValues<U>& parent = memo.at(hr.parent);
        v = child_values(
            geo, parent, hist_[static_cast<size_t>(hr.parent)].h, hr.side, hr.e0, hr.e1, [] { return U(0); }, [] { return U(1); });
      }
      memo.emplace(chain[i], std::move(v));
    }
    return memo.at(r);
  }

  // The source image of a root record.
  template <class U, class Conv>
  void root_image(std::int32_t r, const Geo<U>& geo, Conv conv, U& sx, U& sy) {
    const WindowRecord& hr = hist_[static_cast<size_t>(r)];
    const RootRec& root = root_rec(r);
    if (root.origin >= 0) {
      geo.right_apex(hr.h, sx, sy);
      return;
    }
    const SurfacePoint& sp = sources_[static_cast<size_t>(-1 - root.origin)];
    for (auto& [h0, w] : face_weights<ExactNum>(sp)) {
      if (h0 != root.h0) continue;
      std::array<U, 3> wk = {conv(w[static_cast<size_t>(hr.k)]), conv(w[static_cast<size_t>((hr.k + 1) % 3)]),
                             conv(w[static_cast<size_t>((hr.k + 2) % 3)])};
      point_image(geo, hr.h, wk, sx, sy);
    }
  }
  // The source image of window record r alone: the frame maps composed
  // along its chain, without the interval ends a full replay forms.
  template <class U, class Conv>
  const Image<U>& replay_image(std::int32_t r, std::unordered_map<std::int32_t, Image<U>>& memo, const Geo<U>& geo, Conv conv) {
    auto it = memo.find(r);
    if (it != memo.end()) return it->second;
    std::vector<std::int32_t> chain;  // records that change the frame, leaf first
    for (std::int32_t k = r; k >= 0 && !memo.count(k); k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
    Image<U> at;
    if (hist_[static_cast<size_t>(chain.back())].parent >= 0) at = memo.at(hist_[static_cast<size_t>(chain.back())].parent);
    for (size_t i = chain.size(); i-- > 0;) {
      const WindowRecord& hr = hist_[static_cast<size_t>(chain[i])];
      if (hr.parent < 0) {
        root_image(chain[i], geo, conv, at.x, at.y);
      } else {
        Image<U> next;
        map_image(geo, parent_h(hr), hr.side, at.x, at.y, next.x, next.y);
        at = std::move(next);
      }
      memo.emplace(chain[i], at);
    }
    return memo.at(r);
  }
  // The halfedge of a child record's parent (whose face it crossed).
  Index parent_h(const WindowRecord& hr) const { return hist_[static_cast<size_t>(hr.parent)].h; }
  const Image<Expr>& exact_image(std::int32_t r) {
    ToNearest n;
    return replay_image(r, exact_images_, geo_exact_, [](const Expr& x) -> const Expr& { return x; });
  }
  const Image<exact::Ball>& ball_image(std::int32_t r) {
    ToNearest n;
    return replay_image(r, ball_images_, geo_ball_, [](const Expr& x) { return exact::Ball(x); });
  }
  // End p0 (or p1) of window record r, whose interval in the engine is p:
  // an interval that is a single double encloses only that double, so the
  // end is known exactly without a replay.
  static bool is_point(const T& p) { return N::is_point(p); }
  Expr exact_end(std::int32_t r, bool first, const T& p);
  exact::Ball ball_end(std::int32_t r, bool first, const T& p);

  Expr exact_dr(std::int32_t id);
  std::array<Expr, 3> query_weights_exact(size_t qi, Index h);

  // ---- offers ------------------------------------------------------------------
  // Offers distance d (exact record dr) to vertex v; true if it improved.
  bool offer_vertex(Index v, const T& d, int src, Provenance how, std::int32_t dr);
  void offer_query(size_t i, const T& d, int src, Provenance how, std::int32_t dr);

  // ---- window creation ------------------------------------------------------------
  std::int32_t new_hist(WindowRecord h) {
    if (!keep_history_) return -1;  // fast mode without paths: no records
    hist_.push_back(h);
    return static_cast<std::int32_t>(hist_.size() - 1);
  }
  std::int32_t new_root(WindowRecord h, std::int32_t origin, std::int32_t dr, Index h0, double p0 = 0, double p1 = 1) {
    const std::int32_t r = new_hist(h);
    if (r >= 0) roots_rec_.push_back({r, dr, h0, origin, p0, p1});
    return r;
  }
  // Roots are recorded in the order of their records: found by bisection.
  template <class Table>
  static const auto& side_record(const Table& t, std::int32_t r) {
    std::size_t lo = 0, hi = t.size();
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (t[mid].hist < r)
        lo = mid + 1;
      else
        hi = mid;
    }
    return t[lo];
  }
  const RootRec& root_rec(std::int32_t r) const { return side_record(roots_rec_, r); }

  // A point source inside the face of halfedge h0 (non-boundary), given by its
  // weights on the corners origin(h0), tip(h0), apex. Windows go out through
  // all three edges; the corners get their straight-line distances.
  void face_source(Index h0, const Weights& w, int src);

  // Saddle, boundary or source vertex v: windows on its opposite edges, and
  // straight distances to its neighbours and to query points in its faces —
  // for a pseudo-source, only those of the faces and edges a shortest path
  // continuing through v can enter (continuation_sector).
  void spawn(Index v);

  // ---- where a shortest path goes on from a pseudo-source ------------------
  // A shortest path turns at a vertex by at least π on both sides, so from a
  // pseudo-source it goes on only into the sector of directions at least π
  // from its way in (continuation_sector.hpp; Chen & Han 1990 send a
  // saddle's windows only there). Any one of v's shortest ways in will do —
  // all are as short, so each continues a shortest path beyond v as well —
  // and the recorded one is known exactly: straight from a window (sep_h_,
  // the parameter sep_sp_ where it crossed the edge), along an edge
  // (arrive_edge_), or straight from a source point in one of v's faces
  // (point_ways_). Angles are enclosed in doubles, as geometry::corner_angles
  // does (libm's atan2 at a box's corners, widened by 1e-12), so only faces
  // and edges that surely miss the sector are left out. Fills keep_face_
  // and keep_edge_ by place in out_; false when v's way in is not recorded
  // (then everything is kept).
  bool continuation_sector(Index v);
  // The part of g's edge that the sector's directions in the corner of
  // out_[k] reach (g = twin(next(out_[k])), the vertex S = (sx, sy) below it
  // in frame(g)): [p0, p1] encloses it, in doubles (rational, so exact
  // replay and the tie proofs take them as they are). The corner turns
  // counterclockwise from S→B, B = (L2, 0), to S→(0, 0); the ray at angle φ
  // meets the edge at x = sx − sy·dx/dy, (dx, dy) = B − S turned by φ,
  // which falls as φ grows. In double intervals whatever the mode (cos and
  // sin widened by 1e-15, far beyond libm's error), so the ends hold in
  // exact mode; an end whose ray the intervals cannot place stays 0 or 1.
  void sector_ends(size_t k, Index g, const T& sx, const T& sy, double& p0, double& p1);
  static Interval to_interval(const T& x) { return Interval(lower_of(x), upper_of(x)); }
  static T of_double(double x) { return N::of_double(x); }
  struct Angle {
    double lo, hi;
  };
  // atan2(y, x) ∈ [0, π] for y ≥ 0, enclosed from bounds of x and y: it
  // grows with y and falls with x, so the box's corners bound it.
  // (with_lower false: the upper bound only, lo left 0)
  Angle angle_of(const T& x, const T& y, bool with_lower = true) {
    const double xl = lower_of(x), xh = upper_of(x), yl = (std::max)(lower_of(y), 0.0), yh = (std::max)(upper_of(y), 0.0);
    ToNearest n;
    return {with_lower ? (std::max)(std::atan2(yl, xh) - 1e-12, 0.0) : 0.0, std::atan2(yh, xl) + 1e-12};
  }

  // 1/L2 of the edge of h; |(dx, dy)| in true length for (dx, dy) in
  // frame(h), scaled by √L2 (frame_length by a product); the window's
  // distance at the point of parameter p of that edge.
  const T& inv_sq(Index h) const { return inv_sq_[static_cast<size_t>(HalfedgeMesh::edge(h))]; }
  T frame_length_to(const T& dx, const T& dy, Index h) const { return detail::frame_length_times(dx, dy, inv_sq(h)); }
  T through(const W& w, const T& p, Index h) const { return w.sigma + frame_length_to(w.sx - times_pos(p, geo_.sq(h)), w.sy, h); }
  // through() without σ, for source images replayed exactly or in balls.
  template <class U>
  static U through_local(const Image<U>& s, const U& p, const U& L2) {
    return frame_length(s.x - p * L2, s.y, L2);
  }

  // A decision in exact mode: the double interval, then the same value in
  // 192-bit balls replayed from the records (no expression graph), then the
  // exact replay. Other modes: N::decide.
  template <class B, class F>
  int decide(const T& x, B&& ball, F&& exact) {
    if constexpr (N::kReplays) {
      int s = N::sure(x);
      if (s != 2) return s;
      ToNearest n;
      int b = ball().sign();
      if (b != 2) {
        ++st_.ball_decisions;
        return b;
      }
    }
    return N::decide(x, exact, st_);
  }
  // Xin–Wang filter: the window (on edge(g)) is useless when, at the end of
  // its interval farthest from an endpoint X of the edge, going through X is
  // already strictly shorter (d(X) is a length of a real path to X).
  [[gnu::always_inline]] bool dominated(Index g, const W& v,
                                        std::int32_t hist);  // (inlined into add_window: it runs for every window made)

  void add_window(Index g, W v, int src, std::int32_t hist, std::int32_t root, std::int32_t turn);

  // The windows of one list, propagated across the face of h together (the
  // window-list propagation of Qin et al. 2016, "Fast and exact discrete
  // geodesic computation based on triangle-oriented wavefront propagation").
  // Besides the endpoint filter, the list applies their "one angle, one
  // split" rule: when the apex C got its distance straight from a window on
  // this same edge, whose ray to C crosses the edge at s, a window lying
  // strictly on one side of s whose way to C is no shorter sends nothing to
  // the far side of the segment s–C — its rays would cross that path inside
  // the face, where they are no shorter, and a shortest path cannot bend at
  // a face's interior point (so they are strictly longer beyond it).
  void propagate_list(Index h);

  // Drops the windows of the batch that another window of the batch beats
  // strictly on the whole interval (a window's distance function is the
  // length of real paths, so the beaten one carries no shortest path).
  // Trimming too — moving a window's end to where another that beats it up
  // to there ends (Surazhsky et al. 2005) — is not done: with pseudo-sources'
  // windows narrowed at birth it costs more than the few windows it saves
  // (docs/geodesics.md).
  void prune_dominated(Index h);

  // Whether window b is strictly shorter than window a on [ta, tb]
  // (window_comparison.hpp).
  bool beats(Index h, const Item& b, const Item& a, const T& ta, const T& tb) {
    return detail::beaten_on(a.w.v, b.w.v, a.w.root == b.w.root, ta, tb, geo_.sq(h), len(m_.edge(h)),
                             [](const T& x) { return N::sure(x); });
  }

  // The shortest way to C (apex of h) through a window whose cone misses C:
  // bent at the end of its interval nearest C (p0 when every ray passes right of C);
  // (cx, cy) is C in frame(h), made once for the list.
  T bent_to_apex(Index h, const Item& it, const T& cx, const T& cy);
  // The same in doubles (exact mode's approximation of it: fast mode's
  // lengths on the values' approximations).
  double bent_to_apex_approx(Index h, const Item& it, const T& cx, const T& cy) const;
  // Whether the window's shortest way to C is surely no shorter than the separator's.
  bool no_shorter_to_apex(Index h, Item& it, const Sep& sep, const T& cx, const T& cy);

  // The point X whose ray from S bounds window record r at end p0 (first)
  // or p1, as a point of r's frame: every end is such a ray (a child's end
  // is the ray through its parent's, down from an end at a vertex or at a
  // pseudo-source's sector end).
  Image<Expr> exact_anchor(std::int32_t r, bool first);
  // Where on record k's edge its end is when no parent's ray gives it: its
  // origin (first) or tip, or a root's end (RootRec::p0, p1: a
  // pseudo-source's sector end, else 0 or 1).
  Rational anchor_t(std::int32_t k, bool first) const;
  // The record whose edge's origin (first) or tip the ray bounding record r
  // at that end comes through (a pseudo-source's root: the point of its
  // sector's end), with the records below it that change the frame (leaf
  // first).
  std::int32_t anchor_record(std::int32_t r, bool first, std::vector<std::int32_t>& frames) const;
  // orient(S, end, Q) exactly for window record hist on h, whose end in the
  // engine is p; Q is the apex, or the query point of weights qw. The end
  // lies on the ray from S through its anchor X beyond X, so orient(S, X, Q)
  // has the same sign: no replay of the window's interval.
  Expr orient_exact(Index h, std::int32_t hist, bool first, const T& p, const std::array<Expr, 3>* qw);

  // The sign of orient(S, end, C) for window record hist on h (first: the
  // end p0), computed as o: settled by the interval, else shown zero in the
  // field of the crossed faces' roots (exact mode, direct_ties_), else
  // replayed as an expression.
  int orientation(Index h, const T& o, std::int32_t hist, bool first, const T& p) {
    if (direct_tie(o, [&] { return orientation_is_zero(h, hist, first, p); })) return 0;
    return N::decide(
        o, [&] { return orient_exact(h, hist, first, p, nullptr); }, st_);
  }
  // Exact mode: x is a value its interval cannot settle and `proof` shows
  // it exactly zero (the ties below) — a replay decided without the general
  // test, counted in `proven` (Stats::direct_ties or matched_ties); `on`:
  // the option that enables the proof.
  template <class Proof>
  bool proven_tie(const T& x, bool on, std::size_t& proven, Proof&& proof) {
    if constexpr (N::kReplays) {
      if (on && N::sure(x) == 2 && proof()) {
        ++st_.replays;
        ++proven;
        return true;
      }
    }
    return false;
  }
  template <class Proof>
  bool direct_tie(const T& x, Proof&& proof) {
    return proven_tie(x, direct_ties_, st_.direct_ties, proof);
  }

  // ---- ties proven directly (exact mode, Checks::direct_ties) ------------
  // On subdivided meshes window rays run exactly through vertices, so two
  // kinds of tie come by the thousand (nearly all of their replays): a
  // window's boundary ray through a vertex meeting the next apex
  // (orientation ties), and two windows of one pseudo-source reaching a
  // vertex equally far (offer ties). Both are values of
  // the field of the crossed faces' roots, a few unfoldings deep: they are
  // computed there directly (exact::detail::RadicalField, integers only) by
  // the steps of replay_image, exact_anchor, orient_exact and local_exact,
  // without building an expression. A formal zero is a proof; anything else
  // ("not shown") goes to the general test as before.
  static constexpr size_t kDirectTieFrames = 16;
  // Ties on large subdivided meshes run many frames deep; the faces of a
  // subdivided triangle share one generator, so the field stays small.
  static constexpr size_t kMaxGenerators = 10;  // 2^10 terms at most
  using Field = exact::detail::RadicalField;
  using FieldElem = Field::Elem;
  struct FieldPoint {  // the point (x, y)/s of a frame, s > 0
    FieldElem x, y;
    mpz_class s;
  };
  // The records of window record r that change the frame, leaf first, when
  // r is at most kDirectTieFrames deep.
  bool direct_chain(std::int32_t r, std::vector<std::int32_t>& chain) const;
  // The weights of a point source's root on (origin(hs[k]), tip(hs[k]),
  // apex) of its face (face_weights, rotated as in face_source), rational.
  std::array<Rational, 3> root_weights(std::int32_t root) const;
  // The frames' arithmetic over the given faces. Scaling every squared
  // length by their common denominator D scales each frame coordinate by D
  // (and orientations by D², squared distances by D), which keeps the zeros
  // and makes every value an integer; apexes are doubled, 2C = (2cx, √h).
  class FieldFrames {
   public:
    FieldFrames(const Engine& e, std::vector<Index> faces) : e_(e), faces_(std::move(faces)) {
      const auto& m = e_.m_;
      std::sort(faces_.begin(), faces_.end());
      faces_.erase(std::unique(faces_.begin(), faces_.end()), faces_.end());
      for (Index f : faces_)
        for (Index g : {m.face_halfedge(f), m.next(m.face_halfedge(f)), m.prev(m.face_halfedge(f))}) {
          const Expr& x = e_.s_.squared_length(m.edge(g));
          if (!x.is_rational()) return;
          mpz_lcm(D_.get_mpz_t(), D_.get_mpz_t(), x.rational().get_den_mpz_t());
        }
      std::vector<mpz_class> radicands;  // D²·h_f = 4xy − (x + y − z)² (Surface::heron16)
      for (Index f : faces_) {
        const Index g = m.face_halfedge(f);
        const mpz_class x = sq(g), y = sq(m.prev(g)), z = sq(m.next(g)), t = x + y - z;
        radicands.push_back(4 * x * y - t * t);
      }
      field_ = Field::of(radicands, kMaxGenerators);
    }
    bool ok() const { return field_.has_value(); }
    const Field& field() const { return *field_; }
    // Only lengths of the given faces are read (checked: a length D does
    // not make an integer would be a wrong value, not a missed proof).
    mpz_class sq(Index g) const {  // D·|g|², an integer
      const Rational& x = e_.s_.squared_length(e_.m_.edge(g)).rational();
      SYSTOLE_ASSERT(!(!mpz_divisible_p(D_.get_mpz_t(), x.get_den_mpz_t())), "FieldFrames: an edge of no given face");
      return x.get_num() * (D_ / x.get_den());
    }
    const FieldElem& root(Index g) const {  // √(D²·h) of face(g)
      const auto at = std::lower_bound(faces_.begin(), faces_.end(), e_.m_.face(g));
      SYSTOLE_ASSERT(!(at == faces_.end() || *at != e_.m_.face(g)), "FieldFrames: a face not given");
      return field_->root(static_cast<size_t>(at - faces_.begin()));
    }
    FieldPoint apex(Index g) const {  // Geo::apex_of
      return {Field::integer(sq(g) + sq(e_.m_.prev(g)) - sq(e_.m_.next(g))), root(g), 2};
    }
    FieldPoint map(Index g, Side side, const FieldPoint& z) const {  // Geo::map_left / map_right
      const mpz_class L2 = sq(g), cx2 = L2 + sq(e_.m_.prev(g)) - sq(e_.m_.next(g));
      const FieldElem& cy2 = root(g);
      if (side == kLeft)  // (x cx + y cy, y cx − x cy)/L2 with C = (cx2, cy2)/2
        return {Field::add(Field::scale(z.x, cx2), field_->mul(z.y, cy2)), Field::sub(Field::scale(z.y, cx2), field_->mul(z.x, cy2)),
                2 * z.s * L2};
      // (dx ux − dy cy, dx cy + dy ux)/L2 with d = z − C, u = (L2 − cx, cy):
      // over 4·s·L2, 2s·d = (2x − s·cx2, 2y − s·cy2) and 2u = (2L2 − cx2, cy2)
      const FieldElem dx = Field::sub(Field::scale(z.x, 2), Field::integer(z.s * cx2)),
                      dy = Field::sub(Field::scale(z.y, 2), Field::scale(cy2, z.s));
      const mpz_class ux = 2 * L2 - cx2;
      return {Field::sub(Field::scale(dx, ux), field_->mul(dy, cy2)), Field::add(field_->mul(dx, cy2), Field::scale(dy, ux)), 4 * z.s * L2};
    }
    // The source image of a window in its record's frame (replay_image):
    // the root's — a vertex's: the vertex on the right of the root's edge
    // (right_apex); a point source's: point_image of its weights (a0, ·, a2)/W
    // over their common denominator W — mapped down the chain.
    FieldPoint image(const std::vector<std::int32_t>& chain) const {
      const auto& m = e_.m_;
      const std::int32_t r0 = chain.back();
      const Index g = e_.hist_[static_cast<size_t>(r0)].h, t = HalfedgeMesh::twin(g);
      const mpz_class ax2 = sq(g) + sq(m.next(t)) - sq(m.prev(t));  // 2·right_apex: (ax2, −√h)
      FieldPoint S{Field::integer(ax2), Field::scale(root(t), -1), 2};
      if (e_.root_rec(r0).origin < 0) {  // (w0·L2 + w2·ax, w2·ay) = (2a0·L2 + a2·ax2, −a2·√h)/(2W)
        const std::array<Rational, 3> w = e_.root_weights(r0);
        mpz_class W;
        mpz_lcm(W.get_mpz_t(), w[0].get_den_mpz_t(), w[2].get_den_mpz_t());
        const mpz_class a0 = w[0].get_num() * (W / w[0].get_den()), a2 = w[2].get_num() * (W / w[2].get_den());
        S = FieldPoint{Field::integer(2 * a0 * sq(g) + a2 * ax2), Field::scale(root(t), -a2), 2 * W};
      }
      for (size_t i = chain.size() - 1; i-- > 0;) {
        const WindowRecord& hr = e_.hist_[static_cast<size_t>(chain[i])];
        S = map(e_.parent_h(hr), hr.side, S);
      }
      return S;
    }
    // The faces image() and map() read for a chain.
    static void faces_of(const Engine& e, const std::vector<std::int32_t>& chain, std::vector<Index>& faces) {
      faces.push_back(e.m_.face(HalfedgeMesh::twin(e.hist_[static_cast<size_t>(chain.back())].h)));
      for (size_t i = 0; i + 1 < chain.size(); ++i) faces.push_back(e.m_.face(e.parent_h(e.hist_[static_cast<size_t>(chain[i])])));
    }

   private:
    const Engine& e_;
    std::vector<Index> faces_;
    mpz_class D_ = 1;
    std::optional<Field> field_;
  };

  // Whether orient(S, end, C) — orient_exact's value for window record
  // hist on h — is shown exactly zero.
  bool orientation_is_zero(Index h, std::int32_t hist, bool first, const T& p);

  // Whether distance records a and b (of one vertex) are shown equal: both
  // straight ways to the apex through a window (DistanceRecord::kApex) extending one
  // record (or both from a zero: a point source's roots), whose lengths
  // |C − S| are then equal exactly when their squares (dx² + dy²)/L2 are.
  bool offer_tie_is_zero(std::int32_t a, std::int32_t b);

  // ---- distance ties proven from their terms (exact mode) ----------------------
  // Two ways to a vertex that share little history — mirror images through a
  // plane of symmetry, or a straight way against a run of edges along the
  // same straight line — differ by a sum over both geodesics' last stretches,
  // with more radicals than the general test takes (a prism whose rim
  // vertices, of angle exactly π, are made pseudo-sources). Their
  // terms — edge lengths and
  // straight ways from a window's image to an apex, all ≥ 0 — are compared
  // by their squares, values of the few crossed faces' field: equal one by
  // one (a bijection between the sides), or one straight way as the sum of
  // a run of edges or of two terms. Certified decisions only (a probabilistic
  // one proves nothing); anything else: not shown. Without them some ties
  // of real meshes go to the probabilistic test (docs/numbers.md).
  static constexpr size_t kMaxMatchedTerms = 64;
  bool terms_tie(std::int32_t a, std::int32_t b);
  // One side a straight way through a window, the other a run of edges from
  // the same vertex, straight on the surface (a window's ray along them):
  // √Q = Σ √L_i (Q the window's squared way, L_i the squared edge lengths)
  // is Q = (Σ √L_i)², a value of the field of the crossed faces' roots and
  // the edges' roots, with no nested radical.
  bool collinear_tie(const std::vector<std::int32_t>& apex, const std::vector<std::int32_t>& edges);
  // A straight way through a window that passes exactly through a vertex on
  // its line (a pseudo-source on a straight line): one term against two,
  // √Q = √Q1 + √Q2. With D = Q − Q1 − Q2 that is D ≥ 0 and D² = 4·Q1·Q2,
  // values of the crossed faces' field, no nested radical.
  bool two_term_tie(const std::vector<std::int32_t>& one, const std::vector<std::int32_t>& two);
  // The square of distance record k's local term (edges and apex ways; other
  // kinds: none). local_exact is its root for those two.
  std::optional<Expr> term_square(std::int32_t k);

  // Query points in the face of h inside the window's cone.
  void offer_queries(Index h, const Window& w);

  // The children of window w (on h) on the left (C–A) and right (C–B) edges.
  // (cx, cy): the apex of h's face in frame(h), made once for the list.
  void emit_children(Index h, const T& cx, const T& cy, const Window& w, bool split, bool left, bool right);

  // ---- back-tracing (exact) -----------------------------------------------------
  PathPoint vertex_point(Index v);
  PathPoint source_point(std::int32_t si);
  PathPoint end_point(const SurfacePoint& sp);  // a path's source or target

  // The straight segment of window record r from its root's image to the
  // point Q (given in frame(h_r)): the edges it crosses, root→leaf, as edge
  // points with exact parameters. Returns the root's origin.
  std::int32_t segment(std::int32_t r, const Expr& qx, const Expr& qy, std::vector<PathPoint>& out, std::vector<Index>& edges);

  // Walks provenance back to a source; builds the path target→source, then reverses.
  Path trace(Provenance how, const SurfacePoint& target, const std::optional<Expr>& d, int src);
  // A window's boundary ray may run exactly through a vertex (a tie between
  // bending there and going straight: which one a vertex records depends on
  // the processing order). Such a "crossing" at an edge's end (t exactly 0
  // or 1) is the vertex itself: the path passes it.
  void snap_crossings_at_vertices(Path& path);
  static Index edges_or_none(const Path& path, size_t i) { return i < path.edges_crossed.size() ? path.edges_crossed[i] : mesh::kNone; }

  const bool keep_history_;
  const bool prune_;

 public:
  bool sectors_ = true;  // Checks::pseudo_source_sectors
  std::size_t max_windows_ = 0;
  std::vector<std::uint32_t> turn_limit_;  // by vertex: its corners if interior, else no limit (emit_children)
  bool direct_ties_ = true;                // Checks::direct_ties
  bool matched_ties_ = true;               // Checks::matched_ties

 private:
  const Surface& s_;
  const HalfedgeMesh& m_;
  const std::vector<char>& pseudo_;
  Stats& st_;
  Geo<T> geo_;
  Geo<Expr> geo_exact_;
  Geo<exact::Ball> geo_ball_;
  // The tables by vertex, edge and halfedge, in huge pages (huge_pages.hpp):
  // declared before them, so it goes after them.
  support::HugeArena arena_;
  template <class X>
  ArenaAllocator<X> in_arena() {
    return ArenaAllocator<X>(&arena_);
  }
  ArenaAllocator<T> in_arena() { return in_arena<T>(); }
  template <class X>
  void make(Table<X>& t, size_t n, const X& x) {
    t = Table<X>(n, x, in_arena<X>());
  }
  template <class X>
  void reserve(Table<X>& t, size_t n) {
    t = Table<X>(in_arena<X>());
    t.reserve(n);
  }
  PerElement<T> sq_, root_h_;
  Table<T> inv_sq_;  // by edge: 1/L2 (an enclosure in exact mode), for products instead of quotients
  Table<T> len_;
  PerElement<Expr> sq_exact_, root_exact_, apexE_x_, apexE_y_;  // exact values (replays, paths), made on first use
  Table<char> have_len_;
  Table<std::optional<T>> dist_;
  Table<std::int32_t> dr_;
  Table<double> dist_approx_;
  Table<int> label_;
  Table<char> settled_, is_source_;
  Table<Provenance> prov_;
  // One-angle-one-split separator of each vertex C: when C's distance came
  // straight from a window on halfedge sep_h_[C] (C its apex), that window's
  // record and the parameter where its ray to C crosses edge(sep_h_[C]).
  Table<Index> sep_h_;
  Table<std::int32_t> sep_hist_;
  Table<T> sep_sp_;
  // A vertex's way in when it came along an edge (prov_ kFromVertex): that
  // edge, out of it; or straight from a source point in one of its faces
  // (kFromPoint): the corner and the direction, as in continuation_sector.
  Table<Index> arrive_edge_;
  struct PointWay {
    Index v, corner;
    T x, y;
  };
  std::vector<PointWay> point_ways_;
  // spawn's scratch: v's outgoing halfedges, which of their faces and edges
  // it sends to, and the angle bounds continuation_sector sums.
  std::vector<Index> out_;
  std::vector<char> keep_face_, keep_edge_, sector_face_, sector_edge_;
  std::vector<double> corner_hi_, ahead_end_, behind_start_;
  size_t sector_j_ = 0;  // the corner of the way in (continuation_sector)
  // Windows: a pool, one singly linked list per halfedge, processed a list at a time.
  Table<Window> pool_;
  Table<std::int32_t> free_;
  Table<std::int32_t> head_;
  Table<double> list_key_;  // smallest key of the windows in the list
  support::IndexedHeap queue_;
  std::vector<Item> batch_;
  std::int32_t roots_ = 0;  // spawns so far (Window::root)
  struct Approx {
    double x, y, s, p0, p1;
    double d0, d1;  // its distance at p0 and p1
  };
  std::vector<Approx> approx_;
  std::vector<size_t> order_, rank_;  // the batch sorted by start, and each window's place
  std::vector<double> reach_;         // farthest end among the first r + 1 in that order
  std::vector<char> dead_;
  detail::WindowRecords hist_;
  Table<RootRec> roots_rec_;
  Table<DistanceRecord> drs_;
  std::unordered_map<std::int32_t, WE> exact_windows_;
  std::unordered_map<std::int32_t, WindowValues<exact::Ball>> ball_windows_;
  std::unordered_map<std::int32_t, Image<Expr>> exact_images_;  // by record that changed the frame
  std::unordered_map<std::int32_t, Image<exact::Ball>> ball_images_;
  std::unordered_map<std::int32_t, exact::Ball> ball_drs_;
  PerElement<exact::Ball> sq_ball_, root_ball_;  // made on first use
  std::unordered_map<std::int32_t, Expr> exact_drs_;
  std::vector<SurfacePoint> sources_, queries_;
  std::vector<std::optional<T>> qdist_;
  std::vector<std::int32_t> qdr_;
  std::vector<Provenance> qprov_;
  std::vector<int> qlabel_;
  std::vector<std::vector<Query>> face_queries_;  // by face; made by the first query point
  const std::vector<Query>& queries_in(Index f) const {
    static const std::vector<Query> none;
    return face_queries_.empty() ? none : face_queries_[static_cast<size_t>(f)];
  }
};

}  // namespace systole::geodesic::engine
