// The window-propagation engine behind geodesic/distance.hpp, written once and
// instantiated for three number policies (number_policies.hpp; one step of a
// window across a face, in any of them, is window_step.hpp):
//   * filtered (the exact mode): every value is a double interval; a decision
//     the interval cannot settle is re-decided exactly on expression-graph
//     values rebuilt from the window's recorded ancestry ("replay"), so the
//     graph is only built for the rare undecided comparisons;
//   * exact-unfiltered (every value an Expr; kept to cross-check the filter);
//   * fast (plain double; same code, no guarantee).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "systole/errors.hpp"
#include "../exact/ball.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geometry/angles.hpp"
#include "../exact/radical_field.hpp"
#include "chunked_vector.hpp"
#include "continuation_sector.hpp"
#include "engine_interval.hpp"
#include "huge_pages.hpp"
#include "indexed_heap.hpp"
#include "number_policies.hpp"
#include "per_element.hpp"
#include "window_comparison.hpp"
#include "window_records.hpp"
#include "window_step.hpp"

namespace systole::geodesic {

namespace {
using mesh::HalfedgeMesh;
using detail::ArenaAllocator;
using detail::Interval;
using detail::Table;
using detail::frame_length;
using detail::frame_length_times;
using detail::squared;
using detail::times_pos;
using detail::WindowValues;
using detail::sqrt_up;
using detail::ToNearest;
using exact::Rational;
using detail::ExactNum;
using detail::FastNum;
using detail::FilteredNum;
using detail::RoundingFor;
using detail::PerElement;
using detail::Geo;
using detail::Image;
using detail::End;
using detail::Side;
using detail::kZero;
using detail::kOne;
using detail::kRayP0;
using detail::kRayP1;
using detail::kRoot;
using detail::kLeft;
using detail::kRight;
using detail::child_values;
using detail::map_image;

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
    std::int32_t next;   // next window of the same list (-1: last)
    std::int32_t root;   // which spawn (or point source) it descends from: same root, same σ
    std::uint32_t crossed;  // edges its geodesics cross from the root to its edge (1 on a root's)
    // Its last steps turning round one vertex: +k after k left children in a
    // row (round the origin of its halfedge), -k after k right ones (round
    // the tip); 0 on a root's.
    std::int32_t turn;
  };
  // The tree of windows, kept compactly: enough to replay any window exactly
  // and to trace paths back. One record per window made (exact mode keeps
  // them all), 8 bytes packed (window_records.hpp); what only roots need is
  // in RootRec (at 28 bytes a record, the records alone were 0.6 KB per face
  // at 832K faces).
  using Hist = detail::WindowRecord;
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
  struct DR {
    enum Kind : std::uint8_t { kAtSource, kEdge, kApex, kPointCorner, kQueryWindow, kQueryVertex, kQueryPoint } kind;
    std::int32_t a = -1, b = -1, c = -1, d = -1;
  };
  // How a vertex or query point got its current distance (for paths).
  struct Prov {
    enum Kind : std::uint8_t { kNone, kSource, kFromVertex, kFromPoint, kWindow } kind = kNone;
    std::int32_t a = -1;  // kFromVertex: the vertex; kFromPoint: source index; kWindow: history record
  };
  // Events: a window list (by halfedge) or a vertex, as one id of the queue.
  static std::uint32_t event_id(Index id, bool is_vertex) {
    return 2 * static_cast<std::uint32_t>(id) + (is_vertex ? 1 : 0);
  }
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
  Engine(const Surface& s, const std::vector<char>& pseudo, Stats& st, bool keep_history, bool prune)
      : keep_history_(keep_history || std::is_same_v<T, Interval>),
        prune_(prune),
        s_(s),
        m_(s.mesh()),
        pseudo_(pseudo),
        st_(st),
        geo_{m_, sq_, root_h_},
        geoE_{m_, sqE_, rootE_},
        geoB_{m_, sqB_, rootB_},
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
      if constexpr (std::is_same_v<T, Expr>) sq.push_back(s.squared_length(e));
      else sq.push_back(N::from(s.squared_length_bounds(e)));  // (one array, not the expressions' nodes)
    }
    sq_.assign(std::move(sq));
    sqE_.make_on_use(E, [&s](size_t e) { return s.squared_length(static_cast<Index>(e)); });
    rootE_.make_on_use(F, [&s](size_t f) {
      ToNearest n;
      return s.sqrt_heron16(static_cast<Index>(f));
    });
    sqB_.make_on_use(E, [this](size_t e) {
      ToNearest n;
      return exact::Ball(sqE_[e]);
    });
    rootB_.make_on_use(F, [this](size_t f) {
      ToNearest n;
      return exact::Ball(rootE_[f]);
    });
    make(len_, E, T{});
    make(have_len_, E, char(0));
    roots.reserve(F);
    [[maybe_unused]] RoundingFor<N> mode;
    inv_sq_ = Table<T>(in_arena());
    inv_sq_.reserve(E);
    for (size_t e = 0; e < E; ++e) inv_sq_.push_back(detail::reciprocal(sq_[e]));
    for (Index f = 0; f < m_.num_faces(); ++f) {
      if constexpr (std::is_same_v<T, double>) roots.push_back(fast_root(f));  // no expression needed
      else if constexpr (std::is_same_v<T, Expr>) roots.push_back(rootE_[static_cast<size_t>(f)]);
      else roots.push_back(interval_root(f));
    }
    root_h_.assign(std::move(roots));
    // The apex of a face in the frame of one of its halfedges is made where
    // it is wanted (Geo::apex_x_of, apex_y_of: two sums of squared lengths,
    // half the face's root), not kept in tables by halfedge: those were 5 MB
    // of fresh memory on armadillo in exact mode, 2.5 MB in fast mode, which
    // a solve in a new process pays for in page faults and zeroing, and the
    // solve measured no slower without them.
    const size_t H = 2 * E;
    geo_.inv_sq_by_edge = &inv_sq_;
    // Replays cross the same faces again and again: their apexes are kept
    // (the exact ones are rational arithmetic and radicals each time).
    apexE_x_.make_on_use(H, [this](size_t h) {
      ToNearest n;
      return geoE_.apex_x_of(static_cast<Index>(h));
    });
    apexE_y_.make_on_use(H, [this](size_t h) {
      ToNearest n;
      return geoE_.apex_y_of(static_cast<Index>(h));
    });
    geoE_.apex_x = &apexE_x_;
    geoE_.apex_y = &apexE_y_;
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
    make(prov_, V, Prov{});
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
    // the window pool, 0.15 V of its 0.5 V on armadillo.)
    if (keep_history_) {  // (fast mode keeps no records unless asked for paths)
      reserve(drs_, 2 * V + 64);
      reserve(roots_rec_, 3 * V / 4 + 64);
    }
    reserve(free_, V / 2 + 64);
    reserve(pool_, V / 2 + 64);
  }

  void add_source(const SurfacePoint& given, int src) {
    const SurfacePoint p = geometry::canonical(given, s_);
    sources_.push_back(p);
    switch (p.kind) {
      case SurfacePoint::Kind::kVertex:
        is_source_[static_cast<size_t>(p.element)] = 1;
        offer_vertex(p.element, N::zero(), src, {Prov::kSource, src}, new_dr({DR::kAtSource}));
        break;
      case SurfacePoint::Kind::kEdge:
      case SurfacePoint::Kind::kFace:
        for (auto& [h0, w] : face_weights<N>(p)) face_source(h0, w, src);
        break;
    }
  }

  void add_query(const SurfacePoint& given) {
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
            offer_query(i, d, static_cast<int>(si), {Prov::kFromPoint, static_cast<std::int32_t>(si)},
                        new_dr({DR::kQueryPoint, static_cast<std::int32_t>(si), g0, static_cast<std::int32_t>(i), h0}));
          }
    }
  }

  void run(const Options& opt) {
    if (!(opt.radius >= 0)) throw InvalidInput("radius " + exact::double_text(opt.radius) + ": it must be a number >= 0");
    std::size_t targets_left = opt.targets.size();
    std::vector<char> is_target(static_cast<size_t>(m_.num_vertices()), 0);
    for (Index v : opt.targets) {
      if (v < 0 || v >= m_.num_vertices()) throw InvalidInput("target vertex " + std::to_string(v) + " out of range");
      if (!is_target[static_cast<size_t>(v)]) is_target[static_cast<size_t>(v)] = 1;
      else --targets_left;
    }
    // Point queries need the whole propagation (their faces may be reached late).
    const bool stop_at_targets = !opt.targets.empty() && opt.query_points.empty();
    bool targets_settled = false;
    // Without targets or queries, every vertex the sources can reach is a
    // target: the run stops once all are certified final, which on needle
    // triangulations comes long before the front dies out (a one-vertex
    // torus: at once).
    const bool stop_at_all = opt.targets.empty() && opt.query_points.empty();
    const std::size_t reachable = stop_at_all ? reachable_vertices() : 0;
    bool all_settled = false;
    // Events are taken in the order of their approximate keys up to
    // stop_key; an early stop (radius, targets) is then certified, or
    // stop_key raised (finish_early).
    double stop_key = opt.radius;
    std::size_t settled_count = 0;
    for (;;) {
      while (!queue_.empty() && queue_.top().key <= stop_key) {
        const detail::IndexedHeap::Entry ev = queue_.pop();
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
  bool finish_early(const Options& opt, Stop why, double& more) {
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
  // Forgets (+inf) the distances not certified final below L, or surely
  // beyond the radius.
  void forget_unless_final(const Options& opt, double L) {
    [[maybe_unused]] RoundingFor<N> mode;
    auto keep = [&](const std::optional<T>& d) { return upper_of(*d) <= L && lower_of(*d) <= opt.radius; };
    // A distance whose carried interval straddles the radius (needles widen
    // them) is decided on the tight bounds it is reported with.
    auto beyond = [&](size_t v) {
      if (!(upper_of(*dist_[v]) > opt.radius)) return false;
      double lo = 0, hi = 0;
      value(static_cast<Index>(v), lo, hi);
      return lo > opt.radius;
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
  // Vertices in the components of the sources (over faces glued along edges).
  std::size_t reachable_vertices() const {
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
  // Certified ends of a value (fast mode: the double itself).
  static double lower_of(const T& x) {
    if constexpr (std::is_same_v<T, Interval>) return x.inf();
    else if constexpr (std::is_same_v<T, double>) return x;
    else return x.lo();
  }
  static double upper_of(const T& x) {
    if constexpr (std::is_same_v<T, Interval>) return x.sup();
    else if constexpr (std::is_same_v<T, double>) return x;
    else return x.hi();
  }
  // A lower bound of every distance the work left can give: of each window
  // still in a list (its σ plus the distance from its image to its
  // interval; its descendants are no shorter), and of each vertex that is
  // not settled (its spawn's windows and edges start from its final
  // distance, which is its recorded one or comes from those windows).
  // Certified in exact mode (intervals, the FPU rounding upward).
  double remaining_lower_bound() {
    double L = std::numeric_limits<double>::infinity();
    for (size_t v = 0; v < dist_.size(); ++v)
      if (dist_[v] && !settled_[v]) L = (std::min)(L, lower_of(*dist_[v]));
    for (Index h = 0; h < static_cast<Index>(head_.size()); ++h)
      for (std::int32_t id = head_[static_cast<size_t>(h)]; id >= 0; id = pool_[static_cast<size_t>(id)].next)
        L = (std::min)(L, window_lower_bound(h, pool_[static_cast<size_t>(id)].v));
    return L;
  }
  double window_lower_bound(Index h, const W& w) {
    if constexpr (std::is_same_v<T, Interval>) {
      return interval_window_lower_bound(geo_.sq(h), w.sx, w.sy, w.p0, w.p1, w.sigma);
    } else if constexpr (std::is_same_v<T, double>) {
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
  // σ plus the distance from the image's box (sx, sy) to the interval's
  // segment [p0, p1]·L2 on the axis, as a certified lower bound (the FPU
  // rounding upward).
  static double interval_window_lower_bound(const Interval& L2, const Interval& sx, const Interval& sy, const Interval& p0,
                                            const Interval& p1, const Interval& sigma) {
    const Interval a = p0 * L2, b = p1 * L2;  // the interval's ends on the axis, enclosed
    double gx = 0;                            // the gaps from the box to the segment, as lower bounds
    if (sx.sup() < a.inf()) gx = (a - sx).inf();
    else if (sx.inf() > b.sup()) gx = (sx - b).inf();
    const double gy = sy.sup() < 0 ? -sy.sup() : sy.inf() > 0 ? sy.inf() : 0;
    return (sigma + detail::length_over(Interval((std::max)(gx, 0.0)), Interval(gy), L2)).inf();
  }

  // The replays' memos (images, windows and distances by record) serve the
  // replays of one neighbourhood; kept whole they held 48 MB at 832K faces.
  // Between events nothing refers into them, so past a bound they are
  // dropped and what a later replay needs is made again.
  static constexpr size_t kMemoLimit = 1 << 13;
  void bound_replay_memos() {
    if constexpr (!std::is_same_v<T, Interval>) return;  // only the filtered engine replays
    if (exact_images_.size() + exact_windows_.size() + exact_drs_.size() + ball_images_.size() + ball_windows_.size() +
            ball_drs_.size() <= kMemoLimit)
      return;
    exact_images_.clear();
    exact_windows_.clear();
    exact_drs_.clear();
    ball_images_.clear();
    ball_windows_.clear();
    ball_drs_.clear();
  }

  const Table<double>& dist_approx() const { return dist_approx_; }
  const Table<int>& labels() const { return label_; }
  bool reached(Index v) const { return dist_[static_cast<size_t>(v)].has_value(); }
  /// Exact distance of vertex v (replayed from its record when filtered).
  Expr exact_vertex(Index v) {
    if constexpr (std::is_same_v<T, Expr>) return *dist_[static_cast<size_t>(v)];
    else return exact_dr(dr_[static_cast<size_t>(v)]);
  }
  // A certified enclosure [lo, hi] of vertex v's distance and the double
  // reported for it (exact modes). The interval the engine carried is used
  // when it is tight to 2^-40 relative (the usual case: sources are tracked
  // as discs, so widths grow only by rounding, ~1e-13 after hundreds of
  // windows); otherwise the distance record is replayed in balls, and as an
  // exact expression when the balls lost too much.
  // n correct digits of the distance at v: from its record replayed in balls,
  // or, when those are not accurate enough, from its exact expression.
  std::string vertex_digits(Index v, int n) {
    if constexpr (std::is_same_v<T, Interval>) {
      ToNearest near;
      const std::string text = ball_dr(dr_[static_cast<size_t>(v)]).decimal(n);
      if (!text.empty()) return text;
    }
    return exact_vertex(v).decimal(n);
  }
  double value(Index v, double& lo, double& hi) {
    if constexpr (std::is_same_v<T, Interval>) {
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

  Path vertex_path(Index v) {
    ToNearest n;  // paths are traced in exact values
    std::optional<Expr> d;
    if (dist_[static_cast<size_t>(v)]) d = exact_or_value(*dist_[static_cast<size_t>(v)], dr_[static_cast<size_t>(v)]);
    return trace(prov_[static_cast<size_t>(v)], SurfacePoint::vertex(v), d, label_[static_cast<size_t>(v)]);
  }
  Path query_path(size_t i) {
    ToNearest n;  // paths are traced in exact values
    const SurfacePoint& q = queries_[i];
    if (q.kind == SurfacePoint::Kind::kVertex) return vertex_path(q.element);
    std::optional<Expr> d;
    if (qdist_[i]) d = exact_or_value(*qdist_[i], qdr_[i]);
    return trace(qprov_[i], q, d, qlabel_[i]);
  }

 private:
  // ---- data access -----------------------------------------------------------
  const Expr& sqE(Index h) const { return sqE_[static_cast<size_t>(HalfedgeMesh::edge(h))]; }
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
    // rationals cost a solve in a forked child ~350 copy-on-write faults on
    // camel's 540 such faces (the table is the parent's).
    if (const std::optional<exact::Rational> h16 = s_.heron16_rational(f)) {
      double lo, hi;
      exact::sqrt_enclosure(*h16, lo, hi);
      return Interval(lo, hi);
    }
    return N::from(rootE_[static_cast<size_t>(f)]);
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
    if constexpr (std::is_same_v<T, Expr>) return d;
    else if constexpr (std::is_same_v<T, Interval>) return exact_dr(dr);
    else return Expr(exact::rational_from_double(d));
  }
  std::int32_t new_dr(DR r) {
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
      out.push_back({m_.face_halfedge(p.element),
                     {P::from(Expr(p.bary[0])), P::from(Expr(p.bary[1])), P::from(Expr(p.bary[2]))}});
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
  // needs. Measured on the 208K subdivided armadillo: its 8257 orientation
  // ties spent 22 s building σs they did not use.
  const WE& exact_window(std::int32_t r) {
    ToNearest n;
    return replay(r, exact_windows_, geoE_, [](const Expr& x) -> const Expr& { return x; });
  }
  // The window of record r in certified balls (no expression graph): what
  // re-tightening needs.
  const WindowValues<exact::Ball>& ball_window(std::int32_t r) {
    ToNearest n;
    return replay(r, ball_windows_, geoB_, [](const Expr& x) { return exact::Ball(x); });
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
  std::int32_t parent_dr(std::int32_t id) const {
    const DR& r = drs_[static_cast<size_t>(id)];
    switch (r.kind) {
      case DR::kEdge: return r.a;
      case DR::kApex:
      case DR::kQueryWindow: return sigma_dr(r.a);
      case DR::kQueryVertex: return r.a;
      default: return -1;
    }
  }
  Expr local_exact(std::int32_t id) {
    const DR& r = drs_[static_cast<size_t>(id)];
    switch (r.kind) {
      case DR::kAtSource: return Expr(0);
      case DR::kEdge:
      case DR::kApex: return exact::sqrt(*term_square(id));
      case DR::kQueryWindow: {
        // a = hist, b = query index
        const Image<Expr>& w = exact_image(r.a);
        Index h = hist_[static_cast<size_t>(r.a)].h;
        auto q = query_weights_exact(static_cast<size_t>(r.b), h);
        Expr cx, cy;
        geoE_.apex_of(h, cx, cy);
        Expr qx = q[1] * sqE(h) + q[2] * cx, qy = q[2] * cy;
        return frame_length(qx - w.x, qy - w.y, sqE(h));
      }
      case DR::kQueryVertex: {
        // a = vertex record, b = halfedge out of the vertex, c = query index
        std::array<Expr, 3> at_v{Expr(1), Expr(0), Expr(0)};
        return straight_in_face(geoE_, r.b, at_v, query_weights_exact(static_cast<size_t>(r.c), r.b),
                                [](const Expr& x) { return exact::sqrt(x); });
      }
      case DR::kPointCorner: {
        // a = source, b = face halfedge h0, c = k, d = 0 (tip of hs[k]) or 1 (origin)
        const SurfacePoint& sp = sources_[static_cast<size_t>(r.a)];
        for (auto& [h0, w] : face_weights<ExactNum>(sp)) {
          if (h0 != r.b) continue;
          Index hs[3] = {h0, m_.next(h0), m_.prev(h0)};
          Index g = HalfedgeMesh::twin(hs[r.c]);
          std::array<Expr, 3> wk = {w[static_cast<size_t>(r.c)], w[static_cast<size_t>((r.c + 1) % 3)],
                                    w[static_cast<size_t>((r.c + 2) % 3)]};
          Expr sx, sy;
          point_image(geoE_, g, wk, sx, sy);
          return frame_length(r.d == 0 ? sx : sx - sqE(g), sy, sqE(g));
        }
        break;
      }
      case DR::kQueryPoint: {
        // a = source, b = the source's face halfedge g0, c = query index, d = the query's face halfedge h0
        const SurfacePoint& sp = sources_[static_cast<size_t>(r.a)];
        for (auto& [g0, sw] : face_weights<ExactNum>(sp))
          if (g0 == r.b)
            return straight_in_face(geoE_, r.d, rotate_to(r.d, g0, sw), query_weights_exact(static_cast<size_t>(r.c), r.d),
                                    [](const Expr& x) { return exact::sqrt(x); });
        break;
      }
    }
    throw std::logic_error("distance record without a value");
  }
  exact::Ball local_ball(std::int32_t id) {
    const DR& r = drs_[static_cast<size_t>(id)];
    switch (r.kind) {
      case DR::kAtSource: return exact::Ball(0);
      case DR::kEdge: return sqrt(geoB_.sq(r.b));
      case DR::kApex: {
        const Image<exact::Ball>& w = ball_image(r.a);
        Index h = hist_[static_cast<size_t>(r.a)].h;
        exact::Ball cx, cy;
        geoB_.apex_of(h, cx, cy);
        return frame_length(cx - w.x, cy - w.y, geoB_.sq(h));
      }
      default: return exact::Ball(local_exact(id));
    }
  }
  // A distance record in balls (exact_dr without the expression graph).
  exact::Ball ball_dr(std::int32_t id) {
    ToNearest n;
    auto it = ball_drs_.find(id);
    if (it != ball_drs_.end()) return it->second;
    const std::int32_t p = parent_dr(id);
    exact::Ball v = p >= 0 ? ball_dr(p) + local_ball(id) : local_ball(id);
    ball_drs_.emplace(id, v);
    return v;
  }
  // (d(a) + x) − (d(b) + y) for distance records a, b, with their common
  // history cancelled: two ways to one vertex usually share all but their
  // last few terms (the same pseudo-source, or a vertex reached from it),
  // and a tie between them is then a comparison of a few square roots over
  // a few unfoldings instead of two sums over the whole geodesic (the 852
  // vertex-offer ties of the 208K subdivided armadillo: 12 s before).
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
  const WindowValues<U>& replay(std::int32_t r, std::unordered_map<std::int32_t, WindowValues<U>>& memo, const Geo<U>& geo,
                                Conv conv) {
    auto it = memo.find(r);
    if (it != memo.end()) return it->second;
    std::vector<std::int32_t> chain;
    for (std::int32_t k = r; k >= 0 && !memo.count(k); k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
    for (size_t i = chain.size(); i-- > 0;) {
      const Hist& hr = hist_[static_cast<size_t>(chain[i])];
      WindowValues<U> v;
      if (hr.parent < 0) {
        root_image(chain[i], geo, conv, v.sx, v.sy);
        v.p0 = conv(Expr(anchor_t(chain[i], true)));
        v.p1 = conv(Expr(anchor_t(chain[i], false)));
        v.sigma = U(0);  // not replayed: sigma_dr
      } else {
        const WindowValues<U>& parent = memo.at(hr.parent);
        v = child_values(geo, parent, hist_[static_cast<size_t>(hr.parent)].h, hr.side, hr.e0, hr.e1, [] { return U(0); },
                         [] { return U(1); });
      }
      memo.emplace(chain[i], std::move(v));
    }
    return memo.at(r);
  }


  // The source image of a root record.
  template <class U, class Conv>
  void root_image(std::int32_t r, const Geo<U>& geo, Conv conv, U& sx, U& sy) {
    const Hist& hr = hist_[static_cast<size_t>(r)];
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
  const Image<U>& replay_image(std::int32_t r, std::unordered_map<std::int32_t, Image<U>>& memo, const Geo<U>& geo,
                               Conv conv) {
    auto it = memo.find(r);
    if (it != memo.end()) return it->second;
    std::vector<std::int32_t> chain;  // records that change the frame, leaf first
    for (std::int32_t k = r; k >= 0 && !memo.count(k); k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
    Image<U> at;
    if (hist_[static_cast<size_t>(chain.back())].parent >= 0) at = memo.at(hist_[static_cast<size_t>(chain.back())].parent);
    for (size_t i = chain.size(); i-- > 0;) {
      const Hist& hr = hist_[static_cast<size_t>(chain[i])];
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
  Index parent_h(const Hist& hr) const { return hist_[static_cast<size_t>(hr.parent)].h; }
  const Image<Expr>& exact_image(std::int32_t r) {
    ToNearest n;
    return replay_image(r, exact_images_, geoE_, [](const Expr& x) -> const Expr& { return x; });
  }
  const Image<exact::Ball>& ball_image(std::int32_t r) {
    ToNearest n;
    return replay_image(r, ball_images_, geoB_, [](const Expr& x) { return exact::Ball(x); });
  }
  // End p0 (or p1) of window record r, whose interval in the engine is p:
  // an interval that is a single double encloses only that double, so the
  // end is known exactly without a replay.
  static bool is_point(const T& p) {
    if constexpr (std::is_same_v<T, Interval>) return p.inf() == p.sup();
    else return false;
  }
  Expr exact_end(std::int32_t r, bool first, const T& p) {
    if (is_point(p)) return Expr(exact::rational_from_double(N::approx(p)));
    const WE& e = exact_window(r);
    return first ? e.p0 : e.p1;
  }
  exact::Ball ball_end(std::int32_t r, bool first, const T& p) {
    if (is_point(p)) return exact::Ball(Expr(exact::rational_from_double(N::approx(p))));
    const WindowValues<exact::Ball>& b = ball_window(r);
    return first ? b.p0 : b.p1;
  }

  Expr exact_dr(std::int32_t id) {
    ToNearest n;
    auto it = exact_drs_.find(id);
    if (it != exact_drs_.end()) return it->second;
    const std::int32_t p = parent_dr(id);
    Expr v = p >= 0 ? exact_dr(p) + local_exact(id) : local_exact(id);
    exact_drs_.emplace(id, v);
    return v;
  }
  std::array<Expr, 3> query_weights_exact(size_t qi, Index h) {
    for (auto& [h0, w] : face_weights<ExactNum>(queries_[qi]))
      if (m_.face(h0) == m_.face(h)) return rotate_to(h, h0, w);
    throw std::logic_error("query not in face");
  }

  // ---- offers ------------------------------------------------------------------
  // Offers distance d (exact record dr) to vertex v; true if it improved.
  bool offer_vertex(Index v, const T& d, int src, Prov how, std::int32_t dr) {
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
  void offer_query(size_t i, const T& d, int src, Prov how, std::int32_t dr) {
    auto& cur = qdist_[i];
    if (cur) {
      T diff = d - *cur;
      if (N::decide(diff, [&] { return exact_difference(dr, Expr(0), qdr_[i], Expr(0)); }, st_) >= 0) return;
    }
    cur = d;
    qdr_[i] = dr;
    qlabel_[i] = src;
    qprov_[i] = how;
  }

  // ---- window creation ------------------------------------------------------------
  std::int32_t new_hist(Hist h) {
    if (!keep_history_) return -1;  // fast mode without paths: no records
    hist_.push_back(h);
    return static_cast<std::int32_t>(hist_.size() - 1);
  }
  std::int32_t new_root(Hist h, std::int32_t origin, std::int32_t dr, Index h0, double p0 = 0, double p1 = 1) {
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
      if (t[mid].hist < r) lo = mid + 1;
      else hi = mid;
    }
    return t[lo];
  }
  const RootRec& root_rec(std::int32_t r) const { return side_record(roots_rec_, r); }

  // A point source inside the face of halfedge h0 (non-boundary), given by its
  // weights on the corners origin(h0), tip(h0), apex. Windows go out through
  // all three edges; the corners get their straight-line distances.
  void face_source(Index h0, const Weights& w, int src) {
    Index hs[3] = {h0, m_.next(h0), m_.prev(h0)};
    for (int k = 0; k < 3; ++k) {
      Index h = hs[k];
      Index g = HalfedgeMesh::twin(h);  // frame(g): origin(g) = tip(h), tip(g) = origin(h)
      Weights wk = {w[static_cast<size_t>(k)], w[static_cast<size_t>((k + 1) % 3)], w[static_cast<size_t>((k + 2) % 3)]};
      T sx, sy;
      point_image(geo_, g, wk, sx, sy);
      const T& L2 = geo_.sq(g);
      Prov how{Prov::kFromPoint, src};
      // (the ways in, for continuation_sector: in frame(g) face(h) lies
      // below the axis; at tip(h) = (0, 0) the corner of next(h) turns from
      // the apex to +x, at origin(h) = (L2, 0) the corner of h from −x to the apex)
      if (offer_vertex(m_.tip(h), frame_length(sx, sy, L2), src, how, new_dr({DR::kPointCorner, src, h0, k, 0}))) {
        T ax, ay;
        geo_.right_apex(g, ax, ay);
        point_ways_.push_back({m_.tip(h), m_.next(h), ax * sx + ay * sy, ax * sy - ay * sx});
      }
      T dx = sx - L2;
      if (offer_vertex(m_.origin(h), frame_length(dx, sy, L2), src, how, new_dr({DR::kPointCorner, src, h0, k, 1})))
        point_ways_.push_back({m_.origin(h), h, L2 - sx, -sy});
      if (!m_.is_boundary(g)) {
        std::int32_t hr = new_root({-1, g, static_cast<std::int8_t>(k), kRoot, kZero, kOne}, -1 - src, new_dr({DR::kAtSource}), h0);
        add_window(g, {sx, sy, N::zero(), N::one(), N::zero()}, src, hr, 0, 1, 0);  // root 0: σ = 0
      }
    }
  }

  // Saddle, boundary or source vertex v: windows on its opposite edges, and
  // straight distances to its neighbours and to query points in its faces —
  // for a pseudo-source, only those of the faces and edges a shortest path
  // continuing through v can enter (continuation_sector).
  void spawn(Index v) {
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
        if (offer_vertex(m_.tip(h), sigma + len(m_.edge(h)), src, {Prov::kFromVertex, v}, new_dr({DR::kEdge, vdr, h})))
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
        offer_query(q.index, d, src, {Prov::kFromVertex, v}, new_dr({DR::kQueryVertex, vdr, h, static_cast<std::int32_t>(q.index)}));
      }
      Index g = HalfedgeMesh::twin(m_.next(h));
      if (m_.is_boundary(g)) continue;
      T sx, sy;
      geo_.right_apex(g, sx, sy);
      double p0 = 0, p1 = 1;
      if (sector) sector_ends(k, g, sx, sy, p0, p1);
      if (p0 != 0 || p1 != 1) ++st_.spawn_windows_narrowed;
      std::int32_t hr = new_root({-1, g, -1, kRoot, p0 == 0 ? kZero : kRayP0, p1 == 1 ? kOne : kRayP1}, v, vdr, mesh::kNone, p0, p1);
      add_window(g, {sx, sy, of_double(p0), of_double(p1), sigma}, src, hr, root, 1, 0);
    }
  }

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
  bool continuation_sector(Index v) {
    const size_t deg = out_.size();
    const bool boundary = m_.is_boundary(out_[0]);  // then out_[0] is the boundary halfedge (v's last direction)
    const size_t m = boundary ? deg - 1 : deg;      // corners, CCW: face(out_[c + first])
    const size_t first = boundary ? 1 : 0;
    if (m == 0) return false;
    // The way in: the corner (by its outgoing halfedge) it comes through,
    // at the angle atan2(y, x) from that corner's start (from its halfedge).
    const Prov& how = prov_[static_cast<size_t>(v)];
    Index in = mesh::kNone;
    T x = N::one(), y = N::zero();
    if (how.kind == Prov::kWindow && sep_h_[static_cast<size_t>(v)] != mesh::kNone) {
      // In frame(g), g = sep_h_, v = C is the apex and the way in meets the
      // edge at X = (sp·L2, 0); the corner of prev(g) turns from C→A (A =
      // origin(g)) to C→B, and from C→A to C→X: dot cx² + cy² − cx·sp·L2,
      // cross cy·sp·L2.
      const Index g = sep_h_[static_cast<size_t>(v)];
      const T cx = geo_.apex_x_of(g);
      const T cy = geo_.apex_y_of(g);
      const T xs = sep_sp_[static_cast<size_t>(v)] * geo_.sq(g);
      in = m_.prev(g), x = cx * cx + cy * cy - cx * xs, y = cy * xs;
    } else if (how.kind == Prov::kFromVertex) {
      in = arrive_edge_[static_cast<size_t>(v)];  // along it: angle 0
    } else if (how.kind == Prov::kFromPoint) {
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
    detail::continuation_sector(corner_hi_, j, beta_lo, beta_hi, boundary, sector_face_, sector_edge_, ahead_end_,
                                behind_start_);
    // by place in out_: corner c is face(out_[c + first]); edge e starts corner e, and on a boundary edge m is out_[0]
    keep_face_.assign(deg, 0);
    keep_edge_.assign(deg, 0);
    for (size_t c = 0; c < m; ++c) keep_face_[c + first] = sector_face_[c], keep_edge_[c + first] = sector_edge_[c];
    if (boundary) keep_edge_[0] = sector_edge_[m];
    return true;
  }
  // The part of g's edge that the sector's directions in the corner of
  // out_[k] reach (g = twin(next(out_[k])), the vertex S = (sx, sy) below it
  // in frame(g)): [p0, p1] encloses it, in doubles (rational, so exact
  // replay and the tie proofs take them as they are). The corner turns
  // counterclockwise from S→B, B = (L2, 0), to S→(0, 0); the ray at angle φ
  // meets the edge at x = sx − sy·dx/dy, (dx, dy) = B − S turned by φ,
  // which falls as φ grows. In double intervals whatever the mode (cos and
  // sin widened by 1e-15, far beyond libm's error), so the ends hold in
  // exact mode; an end whose ray the intervals cannot place stays 0 or 1.
  void sector_ends(size_t k, Index g, const T& sx, const T& sy, double& p0, double& p1) {
    const bool boundary = m_.is_boundary(out_[0]);
    if (boundary && k == 0) return;
    const detail::CornerDirections d =
        detail::sector_in_corner(boundary ? k - 1 : k, sector_j_, boundary, ahead_end_, behind_start_);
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
  static Interval to_interval(const T& x) { return Interval(lower_of(x), upper_of(x)); }
  static T of_double(double x) {
    if constexpr (std::is_same_v<T, Expr>) return Expr(exact::rational_from_double(x));
    else return T(x);
  }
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
  T flen(const T& dx, const T& dy, Index h) const { return detail::frame_length_times(dx, dy, inv_sq(h)); }
  T through(const W& w, const T& p, Index h) const { return w.sigma + flen(w.sx - times_pos(p, geo_.sq(h)), w.sy, h); }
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
    if constexpr (std::is_same_v<T, Interval>) {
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
  bool dominated(Index g, const W& v, std::int32_t hist) {
    const T& L2 = geo_.sq(g);
    Index X = m_.origin(g), Y = m_.tip(g);
    // Exact mode drops a window on a certified sign only, and keeps it on
    // any doubt, which costs no more than the window. So doubles first: a
    // way through X or Y that they do not find shorter is not tried in
    // intervals, nor replayed where the intervals cannot tell (a tie keeps
    // the window too). Most windows are kept (94% on fandisk).
    bool try_x = dist_[static_cast<size_t>(X)].has_value(), try_y = dist_[static_cast<size_t>(Y)].has_value();
    // In doubles σ + |(dx, dy)| > D is tested without the root:
    // D − σ < 0, or (dx² + dy²)/L2 > (D − σ)².
    auto longer = [](double sigma, double dx, double dy, double inv, double D) {
      const double r = D - sigma;
      return r < 0 || (dx * dx + dy * dy) * inv > r * r;
    };
    if constexpr (std::is_same_v<T, double>) {  // fast mode: that test is the decision
      const double l2 = L2, l = len(m_.edge(g)), inv = inv_sq(g);
      if (try_x && longer(v.sigma, v.sx - v.p1 * l2, v.sy, inv, *dist_[static_cast<size_t>(X)] + v.p1 * l)) return true;
      if (try_y && longer(v.sigma, v.sx - v.p0 * l2, v.sy, inv, *dist_[static_cast<size_t>(Y)] + (1 - v.p0) * l)) return true;
      return false;
    }
    if constexpr (std::is_same_v<T, Interval>) {
      const double l2 = N::approx(L2), sx = N::approx(v.sx), sy = N::approx(v.sy), s = N::approx(v.sigma);
      const double p0 = N::approx(v.p0), p1 = N::approx(v.p1), l = N::approx(len(m_.edge(g))), inv = N::approx(inv_sq(g));
      if (try_x) try_x = longer(s, sx - p1 * l2, sy, inv, N::approx(*dist_[static_cast<size_t>(X)]) + p1 * l);
      if (try_y) try_y = longer(s, sx - p0 * l2, sy, inv, N::approx(*dist_[static_cast<size_t>(Y)]) + (1 - p0) * l);
    }
    if (try_x) {
      T diff = through(v, v.p1, g) - (*dist_[static_cast<size_t>(X)] + times_pos(v.p1, len(m_.edge(g))));
      auto exact = [&] {
        const Expr p1 = exact_end(hist, false, v.p1);
        return exact_difference(sigma_dr(hist), through_local(exact_image(hist), p1, sqE(g)), dr_[static_cast<size_t>(X)],
                                p1 * exact::sqrt(sqE(g)));
      };
      auto ball = [&] {
        ToNearest n;
        const exact::Ball p1 = ball_end(hist, false, v.p1);
        return ball_difference(sigma_dr(hist), through_local(ball_image(hist), p1, geoB_.sq(g)), dr_[static_cast<size_t>(X)],
                               p1 * sqrt(geoB_.sq(g)));
      };
      if (decide(diff, ball, exact) > 0) return true;
    }
    if (try_y) {
      T diff = through(v, v.p0, g) - (*dist_[static_cast<size_t>(Y)] + times_pos(N::one() - v.p0, len(m_.edge(g))));
      auto exact = [&] {
        const Expr p0 = exact_end(hist, true, v.p0);
        return exact_difference(sigma_dr(hist), through_local(exact_image(hist), p0, sqE(g)), dr_[static_cast<size_t>(Y)],
                                (Expr(1) - p0) * exact::sqrt(sqE(g)));
      };
      auto ball = [&] {
        ToNearest n;
        const exact::Ball p0 = ball_end(hist, true, v.p0);
        return ball_difference(sigma_dr(hist), through_local(ball_image(hist), p0, geoB_.sq(g)), dr_[static_cast<size_t>(Y)],
                               (exact::Ball(1) - p0) * sqrt(geoB_.sq(g)));
      };
      if (decide(diff, ball, exact) > 0) return true;
    }
    return false;
  }

  void add_window(Index g, W v, int src, std::int32_t hist, std::int32_t root, std::uint32_t crossed, std::int32_t turn) {
    if (!N::usable(v.p0) || !N::usable(v.p1)) return;
    if constexpr (std::is_same_v<T, Interval>) {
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
    if (N::decide(v.p1 - v.p0, [&] { return exact_end(hist, false, v.p1) - exact_end(hist, true, v.p0); }, st_) <= 0)
      return;  // empty
    if (dominated(g, v, hist)) {
      ++st_.windows_filtered;
      return;
    }
    // Key: smallest distance over the interval, approximately (order only).
    const T& L2 = geo_.sq(g);
    double lx = N::approx(L2), inv = N::approx(inv_sq(g)), x = N::approx(v.sx), y = N::approx(v.sy), a = N::approx(v.p0),
           b = N::approx(v.p1);
    double foot = x * inv;
    double q = foot < a ? a : foot > b ? b : foot;
    double dx = x - q * lx;
    double key = N::approx(v.sigma) + std::sqrt((dx * dx + y * y) * inv);
    std::int32_t id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      pool_[static_cast<size_t>(id)] = Window{std::move(v), src, hist, head_[static_cast<size_t>(g)], root, crossed, turn};
    } else {
      id = static_cast<std::int32_t>(pool_.size());
      pool_.push_back(Window{std::move(v), src, hist, head_[static_cast<size_t>(g)], root, crossed, turn});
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
  void propagate_list(Index h) {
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
          offer_vertex(C, v.sigma + flen(dx, dy, h), it.w.src, {Prov::kWindow, it.w.hist},
                       new_dr({DR::kApex, it.w.hist}));
        }
        continue;
      }
      T dx = cx - v.sx, dy = cy - v.sy;
      it.to_apex = v.sigma + flen(dx, dy, h);
      if (offer_vertex(C, it.to_apex, it.w.src, {Prov::kWindow, it.w.hist}, new_dr({DR::kApex, it.w.hist}))) {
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
        } else if constexpr (std::is_same_v<T, Interval>) {
          a = bent_to_apex_approx(h, it, cx, cy);  // (any real way to C makes a sound separator)
        } else {
          it.to_apex = bent_to_apex(h, it, cx, cy);
          a = N::approx(it.to_apex);
        }
        if (a < best) best = a, sep.item = static_cast<std::ptrdiff_t>(i);
      }
      Item& b = batch_[static_cast<size_t>(sep.item)];
      if constexpr (std::is_same_v<T, Interval>) {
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

  // Drops the windows of the batch that another window of the batch beats
  // strictly on the whole interval (a window's distance function is the
  // length of real paths, so the beaten one carries no shortest path).
  // Trimming too — moving a window's end to where another that beats it up
  // to there ends (Surazhsky et al. 2005) — cost more than it saved once
  // pseudo-sources' windows were narrowed at birth (fandisk 293M → 245M
  // instructions without it in fast mode, 576M → 508M exact; at 208K faces
  // 3.32G → 3.16G and 6.63G → 6.50G, for 1–8% more windows), and went.
  void prune_dominated(Index h) {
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
      // scan back stops where no earlier window does (the overlap scan went
      // on to the windows that reach its start only: 60% more visits at 208K
      // faces, all refused).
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

  // Whether window b is strictly shorter than window a on [ta, tb]
  // (window_comparison.hpp).
  bool beats(Index h, const Item& b, const Item& a, const T& ta, const T& tb) {
    return detail::beaten_on(a.w.v, b.w.v, a.w.root == b.w.root, ta, tb, geo_.sq(h), len(m_.edge(h)),
                             [](const T& x) { return N::sure(x); });
  }

  // The shortest way to C (apex of h) through a window whose cone misses C:
  // bent at the end of its interval nearest C (p0 when every ray passes right of C);
  // (cx, cy) is C in frame(h), made once for the list.
  T bent_to_apex(Index h, const Item& it, const T& cx, const T& cy) {
    const W& v = it.w.v;
    const T& L2 = geo_.sq(h);
    const T& p = it.o0 > 0 ? v.p0 : v.p1;
    T dx = cx - times_pos(p, L2);
    return through(v, p, h) + flen(dx, cy, h);
  }
  // The same in doubles (exact mode's approximation of it: fast mode's
  // lengths on the values' approximations).
  double bent_to_apex_approx(Index h, const Item& it, const T& cx, const T& cy) const {
    const W& v = it.w.v;
    const double inv = N::approx(inv_sq(h)), px = N::approx(it.o0 > 0 ? v.p0 : v.p1) * N::approx(geo_.sq(h));
    return N::approx(v.sigma) + frame_length_times(N::approx(v.sx) - px, N::approx(v.sy), inv) +
           frame_length_times(N::approx(cx) - px, N::approx(cy), inv);
  }
  // Whether the window's shortest way to C is surely no shorter than the separator's.
  bool no_shorter_to_apex(Index h, Item& it, const Sep& sep, const T& cx, const T& cy) {
    if (!(it.o0 <= 0 && it.o1 >= 0)) {
      if constexpr (std::is_same_v<T, Interval>) {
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

  // The point X whose ray from S bounds window record r at end p0 (first)
  // or p1, as a point of r's frame: every end is such a ray (a child's end
  // is the ray through its parent's, down from an end at a vertex or at a
  // pseudo-source's sector end).
  Image<Expr> exact_anchor(std::int32_t r, bool first) {
    std::vector<std::int32_t> frames;  // records below the anchor's that change the frame, leaf first
    const std::int32_t k = anchor_record(r, first, frames);
    Image<Expr> out = {Expr(anchor_t(k, first)) * sqE(hist_[static_cast<size_t>(k)].h), Expr(0)};  // on the record's edge
    for (size_t i = frames.size(); i-- > 0;) {
      const Hist& hr = hist_[static_cast<size_t>(frames[i])];
      Image<Expr> next;
      map_image(geoE_, parent_h(hr), hr.side, out.x, out.y, next.x, next.y);
      out = std::move(next);
    }
    return out;
  }
  // Where on record k's edge its end is when no parent's ray gives it: its
  // origin (first) or tip, or a root's end (RootRec::p0, p1: a
  // pseudo-source's sector end, else 0 or 1).
  Rational anchor_t(std::int32_t k, bool first) const {
    if (hist_[static_cast<size_t>(k)].parent >= 0) return Rational(first ? 0 : 1);  // (kZero / kOne)
    const RootRec& rr = root_rec(k);
    return exact::rational_from_double(first ? rr.p0 : rr.p1);
  }
  // The record whose edge's origin (first) or tip the ray bounding record r
  // at that end comes through (a pseudo-source's root: the point of its
  // sector's end), with the records below it that change the frame (leaf
  // first).
  std::int32_t anchor_record(std::int32_t r, bool first, std::vector<std::int32_t>& frames) const {
    frames.clear();
    for (std::int32_t k = r;;) {
      const Hist& hr = hist_[static_cast<size_t>(k)];
      const End e = first ? hr.e0 : hr.e1;
      if (hr.parent < 0 || e == kZero || e == kOne) return k;
      frames.push_back(k);
      k = hr.parent;
    }
  }
  // orient(S, end, Q) exactly for window record hist on h, whose end in the
  // engine is p; Q is the apex, or the query point of weights qw. The end
  // lies on the ray from S through its anchor X beyond X, so orient(S, X, Q)
  // has the same sign: no replay of the window's interval.
  Expr orient_exact(Index h, std::int32_t hist, bool first, const T& p, const std::array<Expr, 3>* qw) {
    // the end, or its anchor
    const Image<Expr> end = is_point(p) ? Image<Expr>{exact_end(hist, first, p) * sqE(h), Expr(0)} : exact_anchor(hist, first);
    const Expr &ex = end.x, &ey = end.y;
    const Image<Expr>& e = exact_image(hist);
    Expr ecx, ecy;
    geoE_.apex_of(h, ecx, ecy);
    Expr qx = ecx, qy = ecy;
    if (qw) qx = (*qw)[1] * sqE(h) + (*qw)[2] * ecx, qy = (*qw)[2] * ecy;
    return (ex - e.x) * (qy - e.y) - (ey - e.y) * (qx - e.x);  // cross(X − S, Q − S)
  }

  // The sign of orient(S, end, C) for window record hist on h (first: the
  // end p0), computed as o: settled by the interval, else shown zero in the
  // field of the crossed faces' roots (exact mode, direct_ties_), else
  // replayed as an expression.
  int orientation(Index h, const T& o, std::int32_t hist, bool first, const T& p) {
    if (direct_tie(o, [&] { return orientation_is_zero(h, hist, first, p); })) return 0;
    return N::decide(o, [&] { return orient_exact(h, hist, first, p, nullptr); }, st_);
  }
  // Exact mode: x is a value its interval cannot settle and `proof` shows
  // it exactly zero (the ties below) — a replay decided without the general
  // test, counted in `proven` (Stats::direct_ties or matched_ties); `on`:
  // the option that enables the proof.
  template <class Proof>
  bool proven_tie(const T& x, bool on, std::size_t& proven, Proof&& proof) {
    if constexpr (std::is_same_v<T, Interval>) {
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
  // kinds of tie come by the thousand (all 9114 of the 208K subdivided
  // armadillo's replays): a window's boundary ray through a vertex meeting
  // the next apex (8255 orientation ties), and two windows of one pseudo-
  // source reaching a vertex equally far (859 offer ties). Both are values of
  // the field of the crossed faces' roots, a few unfoldings deep: they are
  // computed there directly (exact::detail::RadicalField, integers only) by
  // the steps of replay_image, exact_anchor, orient_exact and local_exact,
  // without building an expression. A formal zero is a proof; anything else
  // ("not shown") goes to the general test as before.
  static constexpr size_t kDirectTieFrames = 16;
  // At 832K faces a fifth of the ties were 5 to 16 frames deep; the faces
  // of a subdivided triangle share one generator, so the field stays small.
  static constexpr size_t kMaxGenerators = 10;  // 2^10 terms at most
  using RF = exact::detail::RadicalField;
  using RE = RF::Elem;
  struct RP {  // the point (x, y)/s of a frame, s > 0
    RE x, y;
    mpz_class s;
  };
  // The records of window record r that change the frame, leaf first, when
  // r is at most kDirectTieFrames deep.
  bool direct_chain(std::int32_t r, std::vector<std::int32_t>& chain) const {
    chain.clear();
    for (std::int32_t k = r; k >= 0; k = hist_[static_cast<size_t>(k)].parent) {
      chain.push_back(k);
      if (chain.size() > kDirectTieFrames) return false;
    }
    return true;
  }
  // The weights of a point source's root on (origin(hs[k]), tip(hs[k]),
  // apex) of its face (face_weights, rotated as in face_source), rational.
  std::array<Rational, 3> root_weights(std::int32_t root) const {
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
  // The frames' arithmetic over the given faces. Scaling every squared
  // length by their common denominator D scales each frame coordinate by D
  // (and orientations by D², squared distances by D), which keeps the zeros
  // and makes every value an integer; apexes are doubled, 2C = (2cx, √h).
  class Unfolding {
   public:
    Unfolding(const Engine& e, std::vector<Index> faces) : e_(e), faces_(std::move(faces)) {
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
      field_ = RF::of(radicands, kMaxGenerators);
    }
    bool ok() const { return field_.has_value(); }
    const RF& field() const { return *field_; }
    // Only lengths of the given faces are read (checked: a length D does
    // not make an integer would be a wrong value, not a missed proof).
    mpz_class sq(Index g) const {  // D·|g|², an integer
      const Rational& x = e_.s_.squared_length(e_.m_.edge(g)).rational();
      if (!mpz_divisible_p(D_.get_mpz_t(), x.get_den_mpz_t())) throw std::logic_error("Unfolding: an edge of no given face");
      return x.get_num() * (D_ / x.get_den());
    }
    const RE& root(Index g) const {  // √(D²·h) of face(g)
      const auto at = std::lower_bound(faces_.begin(), faces_.end(), e_.m_.face(g));
      if (at == faces_.end() || *at != e_.m_.face(g)) throw std::logic_error("Unfolding: a face not given");
      return field_->root(static_cast<size_t>(at - faces_.begin()));
    }
    RP apex(Index g) const {  // Geo::apex_of
      return {RF::integer(sq(g) + sq(e_.m_.prev(g)) - sq(e_.m_.next(g))), root(g), 2};
    }
    RP map(Index g, Side side, const RP& z) const {  // Geo::map_left / map_right
      const mpz_class L2 = sq(g), cx2 = L2 + sq(e_.m_.prev(g)) - sq(e_.m_.next(g));
      const RE& cy2 = root(g);
      if (side == kLeft)  // (x cx + y cy, y cx − x cy)/L2 with C = (cx2, cy2)/2
        return {RF::add(RF::scale(z.x, cx2), field_->mul(z.y, cy2)), RF::sub(RF::scale(z.y, cx2), field_->mul(z.x, cy2)),
                2 * z.s * L2};
      // (dx ux − dy cy, dx cy + dy ux)/L2 with d = z − C, u = (L2 − cx, cy):
      // over 4·s·L2, 2s·d = (2x − s·cx2, 2y − s·cy2) and 2u = (2L2 − cx2, cy2)
      const RE dx = RF::sub(RF::scale(z.x, 2), RF::integer(z.s * cx2)), dy = RF::sub(RF::scale(z.y, 2), RF::scale(cy2, z.s));
      const mpz_class ux = 2 * L2 - cx2;
      return {RF::sub(RF::scale(dx, ux), field_->mul(dy, cy2)), RF::add(field_->mul(dx, cy2), RF::scale(dy, ux)), 4 * z.s * L2};
    }
    // The source image of a window in its record's frame (replay_image):
    // the root's — a vertex's: the vertex on the right of the root's edge
    // (right_apex); a point source's: point_image of its weights (a0, ·, a2)/W
    // over their common denominator W — mapped down the chain.
    RP image(const std::vector<std::int32_t>& chain) const {
      const auto& m = e_.m_;
      const std::int32_t r0 = chain.back();
      const Index g = e_.hist_[static_cast<size_t>(r0)].h, t = HalfedgeMesh::twin(g);
      const mpz_class ax2 = sq(g) + sq(m.next(t)) - sq(m.prev(t));  // 2·right_apex: (ax2, −√h)
      RP S{RF::integer(ax2), RF::scale(root(t), -1), 2};
      if (e_.root_rec(r0).origin < 0) {  // (w0·L2 + w2·ax, w2·ay) = (2a0·L2 + a2·ax2, −a2·√h)/(2W)
        const std::array<Rational, 3> w = e_.root_weights(r0);
        mpz_class W;
        mpz_lcm(W.get_mpz_t(), w[0].get_den_mpz_t(), w[2].get_den_mpz_t());
        const mpz_class a0 = w[0].get_num() * (W / w[0].get_den()), a2 = w[2].get_num() * (W / w[2].get_den());
        S = RP{RF::integer(2 * a0 * sq(g) + a2 * ax2), RF::scale(root(t), -a2), 2 * W};
      }
      for (size_t i = chain.size() - 1; i-- > 0;) {
        const Hist& hr = e_.hist_[static_cast<size_t>(chain[i])];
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
    std::optional<RF> field_;
  };

  // Whether orient(S, end, C) — orient_exact's value for window record
  // hist on h — is shown exactly zero.
  bool orientation_is_zero(Index h, std::int32_t hist, bool first, const T& p) {
    if (s_.roots_supplied()) return false;
    ToNearest n;
    std::vector<std::int32_t> chain;
    if (!direct_chain(hist, chain)) return false;
    // The end's anchor (exact_anchor) and the frames below it.
    std::vector<std::int32_t> frames;
    const std::int32_t anchor = is_point(p) ? -1 : anchor_record(hist, first, frames);
    std::vector<Index> faces = {m_.face(h)};  // frames ⊂ chain: their faces are the chain's
    Unfolding::faces_of(*this, chain, faces);
    const Unfolding u(*this, faces);
    if (!u.ok()) return false;
    const RP S = u.image(chain);
    // The end when it is a single double (exact_end), else its anchor.
    RP X;
    if (is_point(p)) {
      const Rational e = exact::rational_from_double(N::approx(p)) * Rational(u.sq(h));
      X = {RF::integer(e.get_num()), {}, e.get_den()};
    } else {
      const Rational e = anchor_t(anchor, first) * Rational(u.sq(hist_[static_cast<size_t>(anchor)].h));
      X = {RF::integer(e.get_num()), {}, e.get_den()};
      for (size_t i = frames.size(); i-- > 0;) {
        const Hist& hr = hist_[static_cast<size_t>(frames[i])];
        X = u.map(parent_h(hr), hr.side, X);
      }
    }
    const RP C = u.apex(h);
    // cross(X − S, C − S) = cross(X·sS − S·sX, C·sS − S·sC) / (sX·sS²·sC)
    const RE ax = RF::sub(RF::scale(X.x, S.s), RF::scale(S.x, X.s)), ay = RF::sub(RF::scale(X.y, S.s), RF::scale(S.y, X.s));
    const RE bx = RF::sub(RF::scale(C.x, S.s), RF::scale(S.x, C.s)), by = RF::sub(RF::scale(C.y, S.s), RF::scale(S.y, C.s));
    const bool zero = RF::sub(u.field().mul(ax, by), u.field().mul(ay, bx)).is_zero();
    return zero && !u.field().overflowed();
  }

  // Whether distance records a and b (of one vertex) are shown equal: both
  // straight ways to the apex through a window (DR::kApex) extending one
  // record (or both from a zero: a point source's roots), whose lengths
  // |C − S| are then equal exactly when their squares (dx² + dy²)/L2 are.
  bool offer_tie_is_zero(std::int32_t a, std::int32_t b) {
    if (s_.roots_supplied() || a < 0 || b < 0) return false;
    const DR &ra = drs_[static_cast<size_t>(a)], &rb = drs_[static_cast<size_t>(b)];
    if (ra.kind != DR::kApex || rb.kind != DR::kApex) return false;
    // one record extended, or two zeros (the roots of a point source)
    const std::int32_t pa = parent_dr(a), pb = parent_dr(b);
    auto is_zero_record = [&](std::int32_t r) { return r >= 0 && drs_[static_cast<size_t>(r)].kind == DR::kAtSource; };
    if (pa != pb && !(is_zero_record(pa) && is_zero_record(pb))) return false;
    ToNearest n;
    std::vector<std::int32_t> ca, cb;
    if (!direct_chain(ra.a, ca) || !direct_chain(rb.a, cb)) return false;
    const Index ha = hist_[static_cast<size_t>(ra.a)].h, hb = hist_[static_cast<size_t>(rb.a)].h;
    std::vector<Index> faces = {m_.face(ha), m_.face(hb)};
    Unfolding::faces_of(*this, ca, faces);
    Unfolding::faces_of(*this, cb, faces);
    const Unfolding u(*this, faces);
    if (!u.ok()) return false;
    // |C − S|² = N / (4·s²·L2) (frames are scaled by √L2) with N the squared
    // norm of 2s·(C − S) = (cx2·s − 2x, cy2·s − 2y)
    auto numerator = [&](const RP& S, Index h) {
      const RP C = u.apex(h);
      const RE dx = RF::sub(RF::scale(C.x, S.s), RF::scale(S.x, C.s)), dy = RF::sub(RF::scale(C.y, S.s), RF::scale(S.y, C.s));
      return RF::add(u.field().mul(dx, dx), u.field().mul(dy, dy));
    };
    const RP Sa = u.image(ca), Sb = u.image(cb);
    // N_a / (4 sa² L2a) = N_b / (4 sb² L2b)  ⇔  N_a·sb²·L2b − N_b·sa²·L2a = 0
    const mpz_class fa = Sb.s * Sb.s * u.sq(hb), fb = Sa.s * Sa.s * u.sq(ha);
    const bool zero = RF::sub(RF::scale(numerator(Sa, ha), fa), RF::scale(numerator(Sb, hb), fb)).is_zero();
    return zero && !u.field().overflowed();
  }

  // ---- distance ties proven from their terms (exact mode) ----------------------
  // Two ways to a vertex that share little history — mirror images through a
  // plane of symmetry, or a straight way against a run of edges along the
  // same straight line — differ by a sum over both geodesics' last stretches,
  // with more radicals than the general test takes (cylinder.off, a prism
  // whose rim vertices have angle exactly π, when they were pseudo-sources:
  // 429 of its 2301 replays were left undecided, 153 probabilistic). Their
  // terms — edge lengths and
  // straight ways from a window's image to an apex, all ≥ 0 — are compared
  // by their squares, values of the few crossed faces' field: equal one by
  // one (a bijection between the sides), or one straight way as the sum of
  // a run of edges or of two terms. Certified decisions only (a probabilistic
  // one proves nothing); anything else: not shown. cylinder.off then: 618
  // proven so; cheese: 17 (3 term by term, 9 along edges, 5 through a
  // vertex), without which one of its ties goes to the probabilistic test.
  static constexpr size_t kMaxMatchedTerms = 64;
  bool terms_tie(std::int32_t a, std::int32_t b) {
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
  // One side a straight way through a window, the other a run of edges from
  // the same vertex, straight on the surface (a window's ray along them):
  // √Q = Σ √L_i (Q the window's squared way, L_i the squared edge lengths)
  // is Q = (Σ √L_i)², a value of the field of the crossed faces' roots and
  // the edges' roots, with no nested radical.
  bool collinear_tie(const std::vector<std::int32_t>& apex, const std::vector<std::int32_t>& edges) {
    if (apex.size() != 1 || edges.empty() || s_.roots_supplied()) return false;
    if (drs_[static_cast<size_t>(apex[0])].kind != DR::kApex) return false;
    Expr run(0);
    for (std::int32_t k : edges) {
      const DR& r = drs_[static_cast<size_t>(k)];
      if (r.kind != DR::kEdge) return false;
      run = run + exact::sqrt(sqE(r.b));
    }
    std::optional<Expr> Q = term_square(apex[0]);
    if (!Q) return false;
    try {
      return exact::decide_sign_of_suspected_tie(*Q - run * run).sign == 0;
    } catch (const NumericLimit&) {
      return false;
    }
  }
  // A straight way through a window that passes exactly through a vertex on
  // its line (a pseudo-source on a straight line: on cylinder.off, when its
  // rim vertices were pseudo-sources, 584 ties had this shape, 476 were
  // proven so): one term against two,
  // √Q = √Q1 + √Q2. With D = Q − Q1 − Q2 that is D ≥ 0 and D² = 4·Q1·Q2,
  // values of the crossed faces' field, no nested radical.
  bool two_term_tie(const std::vector<std::int32_t>& one, const std::vector<std::int32_t>& two) {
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
  // The square of distance record k's local term (edges and apex ways; other
  // kinds: none). local_exact is its root for those two.
  std::optional<Expr> term_square(std::int32_t k) {
    const DR& r = drs_[static_cast<size_t>(k)];
    if (r.kind == DR::kEdge) return sqE(r.b);
    if (r.kind != DR::kApex) return std::nullopt;
    const Image<Expr>& w = exact_image(r.a);
    const Index h = hist_[static_cast<size_t>(r.a)].h;
    Expr cx, cy;
    geoE_.apex_of(h, cx, cy);
    const Expr dx = cx - w.x, dy = cy - w.y;
    return (dx * dx + dy * dy) / sqE(h);
  }

  // Query points in the face of h inside the window's cone.
  void offer_queries(Index h, const Window& w) {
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
      if (N::decide(geo_.orient(v.sx, v.sy, p0x, qx, qy), [&] { return qexact(true); }, st_) <= 0 &&
          N::decide(geo_.orient(v.sx, v.sy, p1x, qx, qy), [&] { return qexact(false); }, st_) >= 0) {
        T dx = qx - v.sx, dy = qy - v.sy;
        offer_query(q.index, v.sigma + frame_length(dx, dy, L2), w.src, {Prov::kWindow, w.hist},
                    new_dr({DR::kQueryWindow, w.hist, static_cast<std::int32_t>(q.index)}));
      }
    }
  }

  // The children of window w (on h) on the left (C–A) and right (C–B) edges.
  // (cx, cy): the apex of h's face in frame(h), made once for the list.
  void emit_children(Index h, const T& cx, const T& cy, const Window& w, bool split, bool left, bool right) {
    // On a mesh in space a shortest path crosses each edge at most once: the
    // stretch between two crossings of one edge is no shorter than the chord
    // between them, which runs along the edge (Mitchell, Mount and
    // Papadimitriou 1987). So a window whose geodesics would cross more
    // edges than the mesh has holds no shortest path, and has no children.
    // (On a needle cone windows otherwise wind round the apex hundreds of
    // times, and exact ties between them grow with every turn. Intrinsic
    // surfaces have no chord: there the bound does not hold.)
    if (w.crossed >= max_crossed_) return;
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
        End e1 = split ? kOne : kRayP1;                      // ray through C
        std::int32_t hr = new_hist({w.hist, g, -1, kLeft, e0, e1});
        add_window(g, child_values<T>(geo_, v, h, cx, cy, kLeft, e0, e1, zero, one), w.src, hr, w.root, w.crossed + 1, left_turn);
      }
    }
    if (right) {
      Index g = HalfedgeMesh::twin(m_.next(h));
      if (!m_.is_boundary(g)) {
        End e0 = split ? kZero : kRayP0;                 // ray through C
        End e1 = N::is_exact_one(v.p1) ? kOne : kRayP1;  // ray through B
        std::int32_t hr = new_hist({w.hist, g, -1, kRight, e0, e1});
        add_window(g, child_values<T>(geo_, v, h, cx, cy, kRight, e0, e1, zero, one), w.src, hr, w.root, w.crossed + 1, right_turn);
      }
    }
  }

  // ---- back-tracing (exact) -----------------------------------------------------
  PathPoint vertex_point(Index v) {
    PathPoint p;
    p.kind = SurfacePoint::Kind::kVertex;
    p.element = v;
    p.where = SurfacePoint::vertex(v);
    return p;
  }
  PathPoint source_point(std::int32_t si) {
    const SurfacePoint& sp = sources_[static_cast<size_t>(si)];
    PathPoint s;
    s.kind = sp.kind;
    s.element = sp.element;
    s.where = sp;
    return s;
  }

  // The straight segment of window record r from its root's image to the
  // point Q (given in frame(h_r)): the edges it crosses, root→leaf, as edge
  // points with exact parameters. Returns the root's origin.
  std::int32_t segment(std::int32_t r, const Expr& qx, const Expr& qy, std::vector<PathPoint>& out, std::vector<Index>& edges) {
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
      geoE_.apex_of(h, cx, cy);
      const Expr& L2 = sqE(h);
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
      out.push_back(edge_point(h, geoE_.hit(S.x, S.y, Q[i].first, Q[i].second, sqE(h))));
      edges.push_back(m_.edge(h));
    }
    return root_rec(chain[0]).origin;
  }

  // Walks provenance back to a source; builds the path target→source, then reverses.
  Path trace(Prov how, const SurfacePoint& target, const std::optional<Expr>& d, int src) {
    Path path;
    if (!d) return path;
    path.source = src;
    path.length = *d;
    path.length_value = d->to_double();
    std::vector<PathPoint> rev;
    std::vector<Index> rev_edges;
    PathPoint end;
    end.kind = target.kind;
    end.element = target.element;
    end.where = target;
    rev.push_back(end);
    Index at_vertex = target.kind == SurfacePoint::Kind::kVertex ? target.element : mesh::kNone;
    for (int guard = 0; guard < 10 * (m_.num_vertices() + 2); ++guard) {
      if (how.kind == Prov::kSource || how.kind == Prov::kNone) break;
      if (how.kind == Prov::kFromPoint) {
        rev.push_back(source_point(how.a));
        break;
      }
      Index next_vertex;
      if (how.kind == Prov::kFromVertex) {
        next_vertex = how.a;
      } else {
        std::int32_t r = how.a;
        Index h = hist_[static_cast<size_t>(r)].h;
        Expr qx, qy;
        geoE_.apex_of(h, qx, qy);
        if (at_vertex == mesh::kNone) {
          for (size_t qi = 0; qi < queries_.size(); ++qi) {
            if (!(queries_[qi].kind == target.kind && queries_[qi].element == target.element)) continue;
            auto wq = query_weights_exact(qi, h);
            Expr cx = qx, cy = qy;
            qx = wq[1] * sqE(h) + wq[2] * cx;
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
      if (prov_[static_cast<size_t>(next_vertex)].kind != Prov::kSource) path.vertices_passed.push_back(next_vertex);
      at_vertex = next_vertex;
      how = prov_[static_cast<size_t>(next_vertex)];
    }
    path.points.assign(rev.rbegin(), rev.rend());
    path.edges_crossed.assign(rev_edges.rbegin(), rev_edges.rend());
    std::reverse(path.vertices_passed.begin(), path.vertices_passed.end());
    snap_crossings_at_vertices(path);
    return path;
  }
  // A window's boundary ray may run exactly through a vertex (a tie between
  // bending there and going straight: which one a vertex records depends on
  // the processing order). Such a "crossing" at an edge's end (t exactly 0
  // or 1) is the vertex itself: the path passes it.
  void snap_crossings_at_vertices(Path& path) {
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
    for (const PathPoint& p : path.points) {
      if (p.kind == SurfacePoint::Kind::kEdge) {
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
  static Index edges_or_none(const Path& path, size_t i) {
    return i < path.edges_crossed.size() ? path.edges_crossed[i] : mesh::kNone;
  }

  const bool keep_history_;
  const bool prune_;

 public:
  bool sectors_ = true;       // Checks::pseudo_source_sectors
  std::size_t max_windows_ = 0;
  std::uint32_t max_crossed_ = UINT32_MAX;  // embedded surfaces: the number of edges (emit_children)
  std::vector<std::uint32_t> turn_limit_;    // by vertex: its corners if interior, else no limit (emit_children)
  bool direct_ties_ = true;   // Checks::direct_ties
  bool matched_ties_ = true;  // Checks::matched_ties

 private:
  const Surface& s_;
  const HalfedgeMesh& m_;
  const std::vector<char>& pseudo_;
  Stats& st_;
  Geo<T> geo_;
  Geo<Expr> geoE_;
  Geo<exact::Ball> geoB_;
  // The tables by vertex, edge and halfedge, in huge pages (huge_pages.hpp):
  // declared before them, so it goes after them.
  detail::HugeArena arena_;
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
  PerElement<Expr> sqE_, rootE_, apexE_x_, apexE_y_;  // exact values (replays, paths), made on first use
  Table<char> have_len_;
  Table<std::optional<T>> dist_;
  Table<std::int32_t> dr_;
  Table<double> dist_approx_;
  Table<int> label_;
  Table<char> settled_, is_source_;
  Table<Prov> prov_;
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
  detail::IndexedHeap queue_;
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
  Table<DR> drs_;
  std::unordered_map<std::int32_t, WE> exact_windows_;
  std::unordered_map<std::int32_t, WindowValues<exact::Ball>> ball_windows_;
  std::unordered_map<std::int32_t, Image<Expr>> exact_images_;  // by record that changed the frame
  std::unordered_map<std::int32_t, Image<exact::Ball>> ball_images_;
  std::unordered_map<std::int32_t, exact::Ball> ball_drs_;
  PerElement<exact::Ball> sqB_, rootB_;  // made on first use
  std::unordered_map<std::int32_t, Expr> exact_drs_;
  std::vector<SurfacePoint> sources_, queries_;
  std::vector<std::optional<T>> qdist_;
  std::vector<std::int32_t> qdr_;
  std::vector<Prov> qprov_;
  std::vector<int> qlabel_;
  std::vector<std::vector<Query>> face_queries_;  // by face; made by the first query point
  const std::vector<Query>& queries_in(Index f) const {
    static const std::vector<Query> none;
    return face_queries_.empty() ? none : face_queries_[static_cast<size_t>(f)];
  }
};

template <class N>
void solve_with(const Surface& s, const std::vector<char>& pseudo, const std::vector<SurfacePoint>& sources,
                const Options& opt, DistanceField& out) {
  exact::HashConsingScope no_table(false);  // many short-lived nodes: skip the table
  Engine<N> e(s, pseudo, out.stats, !opt.query_points.empty() || !opt.targets.empty(), opt.checks.prune);
  e.max_windows_ = opt.max_windows;
  if (s.embedded()) e.max_crossed_ = static_cast<std::uint32_t>((std::min<std::size_t>)(s.mesh().num_edges(), UINT32_MAX));
  e.direct_ties_ = opt.checks.direct_ties;
  e.matched_ties_ = opt.checks.matched_ties;
  e.sectors_ = opt.checks.pseudo_source_sectors;
  [[maybe_unused]] RoundingFor<N> mode;  // until the end: every use of the intervals (steps that leave them go to nearest)
  for (size_t i = 0; i < sources.size(); ++i) e.add_source(sources[i], static_cast<int>(i));
  for (const SurfacePoint& q : opt.query_points) e.add_query(q);
  e.run(opt);
  const size_t V = static_cast<size_t>(s.mesh().num_vertices());
  out.value.assign(e.dist_approx().begin(), e.dist_approx().end());
  out.nearest_source.assign(e.labels().begin(), e.labels().end());
  out.lower = out.value;
  out.upper = out.value;
  if (opt.mode != Mode::kFast) {
    if (opt.exact_values) out.exact.assign(V, std::nullopt);
    const char* phase = opt.exact_values ? "exact values" : opt.digits > 0 ? "certified digits" : "certified bounds";
    for (size_t v = 0; v < V; ++v) {
      if (opt.phase_progress && (v & 1023) == 0) {
        ToNearest n;
        opt.phase_progress(phase, v, V);
      }
      if (!e.reached(static_cast<Index>(v))) continue;
      if (opt.exact_values) {
        ToNearest n;
        out.exact[v] = e.exact_vertex(static_cast<Index>(v));
        const exact::Enclosure en = exact::enclose(*out.exact[v], 64);
        out.value[v] = out.exact[v]->to_double();
        out.lower[v] = en.lo, out.upper[v] = en.hi;
      } else {
        out.value[v] = e.value(static_cast<Index>(v), out.lower[v], out.upper[v]);
        if (opt.digits > 0) {
          if (out.digit_text.empty()) out.digit_text.assign(V, std::string()), out.digit_count = opt.digits;
          out.digit_text[v] = e.vertex_digits(static_cast<Index>(v), opt.digits);
        }
      }
    }
  }
  for (size_t i = 0; i < opt.query_points.size(); ++i) out.query_paths.push_back(e.query_path(i));
  for (Index v : opt.targets) out.target_paths.push_back(e.vertex_path(v));
}
}  // namespace

PathPoint edge_point(Index h, const Expr& t) {
  PathPoint p;
  p.kind = SurfacePoint::Kind::kEdge;
  p.element = HalfedgeMesh::edge(h);
  p.t = h == HalfedgeMesh::halfedge(p.element) ? t : Expr(1) - t;
  p.t_value = p.t.to_double();
  return p;
}

std::string DistanceField::digits(Index v, int n) const {
  if (mode != Mode::kFast && static_cast<size_t>(v) < exact.size() && exact[static_cast<size_t>(v)])
    return exact[static_cast<size_t>(v)]->decimal(n);
  if (n == digit_count && static_cast<size_t>(v) < digit_text.size() && !digit_text[static_cast<size_t>(v)].empty())
    return digit_text[static_cast<size_t>(v)];
  double d = value[static_cast<size_t>(v)];
  if (!std::isfinite(d)) return "inf";
  return exact::double_text(d);
}

std::size_t default_window_budget(const Surface& s) {
  return 10000000 + 1000 * static_cast<std::size_t>(s.mesh().num_faces());
}

GeodesicSolver::GeodesicSolver(const Surface& s) : s_(s) {
  const auto& m = s.mesh();
  // Unfolding across a zero-area face is undefined (its apex lies on the edge).
  if (Index f = s.first_zero_area_face(); f != mesh::kNone)
    throw UnsupportedSurface("face " + std::to_string(f) + " has zero area: geodesics need non-degenerate triangles");
  // The engine decides on double intervals: squared lengths whose squares
  // leave the double range make every interval infinite (and every decision
  // an exact replay of ever longer chains), so such surfaces are refused.
  for (Index e = 0; e < m.num_edges(); ++e) {
    const exact::Enclosure& q = s.squared_length_bounds(e);
    if (!(q.lo >= 0x1p-500 && q.hi <= 0x1p500))
      throw UnsupportedSurface("edge " + std::to_string(e) + " has squared length " + s.squared_length(e).decimal(6) +
                               ": geodesics need squared edge lengths between 2^-500 and 2^500 (about 3e-151 to 3e150)");
  }
  pseudo_.assign(static_cast<size_t>(m.num_vertices()), 0);
  const std::vector<geometry::Curvature> curvature = geometry::classify_vertices(s);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.vertex_halfedge(v) == mesh::kNone) continue;
    if (m.is_boundary_vertex(v)) {
      // Only a reflex boundary vertex (angle > π, decided exactly) can be
      // bent around; where the boundary is straight or convex (angle ≤ π),
      // every point beyond it is seen past it, and a shortest path through
      // it runs straight on. (All boundary vertices were pseudo-sources
      // before: on cylinder.off, whose rim is exactly straight, their
      // spawns made 2301 exact replays, 429 of them undecided.)
      if (curvature[static_cast<size_t>(v)] == geometry::Curvature::kNegative) {
        pseudo_[static_cast<size_t>(v)] = 1;
        ++boundary_;
      }
    } else if (curvature[static_cast<size_t>(v)] == geometry::Curvature::kNegative) {
      pseudo_[static_cast<size_t>(v)] = 1;
      ++saddles_;
    }
  }
}

DistanceField GeodesicSolver::solve(const std::vector<SurfacePoint>& sources, const Options& opt) const {
  if (sources.empty()) throw InvalidInput("no source given");
  auto t0 = std::chrono::steady_clock::now();
  DistanceField out;
  out.mode = opt.mode;
  switch (opt.mode) {
    case Mode::kExact:
      if (opt.checks.filter) solve_with<FilteredNum>(s_, pseudo_, sources, opt, out);
      else solve_with<ExactNum>(s_, pseudo_, sources, opt, out);
      break;
    case Mode::kFast: solve_with<FastNum>(s_, pseudo_, sources, opt, out); break;
  }
  out.stats.saddle_vertices = saddles_;
  out.stats.boundary_vertices = boundary_;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

DistanceField vertex_distances(const Surface& s, const std::vector<SurfacePoint>& sources, const Options& opt) {
  return GeodesicSolver(s).solve(sources, opt);
}

}  // namespace systole::geodesic
