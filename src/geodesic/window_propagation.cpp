// The window-propagation engine behind geodesic/distance.hpp, written once and
// instantiated for two number policies: exact (Expr + certified signs) and
// fast (double).
#include <chrono>
#include <cmath>
#include <algorithm>
#include <array>
#include <queue>
#include <unordered_map>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geometry/angles.hpp"

namespace systole::geodesic {

namespace {
using mesh::HalfedgeMesh;

// ---- number policies -------------------------------------------------------
struct ExactNum {
  using T = Expr;
  static T from(const Expr& e) { return e; }
  static T sqrt(const T& x) { return exact::sqrt(x); }
  static const T& zero() {
    static const Expr z(0);
    return z;
  }
  static const T& one() {
    static const Expr o(1);
    return o;
  }
  static const T& two() {
    static const Expr t(2);
    return t;
  }
  static bool is_exact_zero(const T& x) { return x.is_rational() && sgn(x.rational()) == 0; }
  static bool is_exact_one(const T& x) { return x.is_rational() && x.rational() == 1; }
  // Undecidable comparisons (a tie Calcium cannot settle and the modular test
  // does not cover) count as ties; they are counted in Stats::undecided.
  static int sign(const T& x, Stats& st) {
    try {
      return exact::decide_sign(x).sign;
    } catch (const NumericLimit&) {
      ++st.undecided;
      return 0;
    }
  }
  static bool usable(T&) { return true; }
  static bool grazes(const T&, const T&) { return false; }
  // For queue keys and reports only: the interval's midpoint is plenty.
  static double approx(const T& x) {
    double lo = x.lo(), hi = x.hi();
    if (std::isfinite(lo) && std::isfinite(hi)) return 0.5 * (lo + hi);
    return x.to_double();
  }
};

struct FastNum {
  using T = double;
  static T from(const Expr& e) { return e.to_double(); }
  static T sqrt(T x) { return std::sqrt(x > 0 ? x : 0); }
  static T zero() { return 0; }
  static T one() { return 1; }
  static T two() { return 2; }
  static bool is_exact_zero(T x) { return x == 0; }
  static bool is_exact_one(T x) { return x == 1; }
  static int sign(T x, Stats&) { return (x > 0) - (x < 0); }
  static double approx(T x) { return x; }
  // Fast mode only: a vertex within rounding of a window's boundary ray is
  // offered the window's distance as well, so rounding can never lose the
  // path that runs exactly through it (exact mode decides these exactly).
  static bool grazes(T o, T scale) { return std::fabs(o) <= 1e-11 * scale; }
  // Rounding can push an intersection parameter slightly outside [0, 1].
  static bool usable(T& x) {
    if (!std::isfinite(x)) return false;
    x = x < 0 ? 0 : x > 1 ? 1 : x;
    return true;
  }
};

template <class N>
class Engine {
  using T = typename N::T;

  struct Window {
    Index h;     // lies on edge(h), propagates into face(h)
    T sx, sy;    // image of the pseudo-source in frame(h) (y < 0)
    T p0, p1;    // interval along h, 0 at origin(h), 1 at tip(h)
    T sigma;     // distance from the source to the pseudo-source
    int src;
    std::int32_t hist;  // history record (for tracing paths back)
  };
  // The tree of windows, kept compactly for back-tracing: each record is a
  // window's edge and its parent; a root records where it came from.
  struct Hist {
    std::int32_t parent;  // -1 for a root
    Index h;
    std::int32_t origin;  // roots: pseudo-source vertex (>= 0) or -1 - source index
  };
  // How a vertex or query point got its current distance.
  struct Prov {
    enum Kind : std::uint8_t { kNone, kSource, kFromVertex, kFromPoint, kWindow } kind = kNone;
    std::int32_t a = -1;  // kFromVertex: the vertex; kFromPoint: source index; kWindow: history record
  };
  struct Event {
    double key;
    std::size_t id;      // window slot, or vertex id when is_vertex
    bool is_vertex;
    std::uint32_t version;
    bool operator<(const Event& o) const { return key > o.key; }  // min-heap
  };
  struct Query {
    std::size_t index;
    Index f;
    Index h0;  // the weights are on the corners origin(h0), tip(h0), apex (h0 in face f)
    T w[3];
  };

 public:
  Engine(const Surface& s, const std::vector<char>& pseudo, Stats& st)
      : s_(s), m_(s.mesh()), pseudo_(pseudo), st_(st) {
    sq_.reserve(static_cast<size_t>(m_.num_edges()));
    for (Index e = 0; e < m_.num_edges(); ++e) sq_.push_back(N::from(s.squared_length(e)));
    len_.resize(sq_.size());
    have_len_.assign(sq_.size(), 0);
    root_h_.reserve(static_cast<size_t>(m_.num_faces()));
    for (Index f = 0; f < m_.num_faces(); ++f) root_h_.push_back(N::sqrt(N::from(s.heron16(f))));
    const size_t V = static_cast<size_t>(m_.num_vertices());
    dist_.assign(V, std::nullopt);
    dist_approx_.assign(V, std::numeric_limits<double>::infinity());
    label_.assign(V, -1);
    version_.assign(V, 0);
    settled_.assign(V, 0);
    is_source_.assign(V, 0);
    prov_.assign(V, Prov{});
    face_queries_.resize(static_cast<size_t>(m_.num_faces()));
  }

  void add_source(const SurfacePoint& p, int src) {
    geometry::validate(p, s_);
    sources_.push_back(p);
    switch (p.kind) {
      case SurfacePoint::Kind::kVertex:
        is_source_[static_cast<size_t>(p.element)] = 1;
        offer_vertex(p.element, N::zero(), src, {Prov::kSource, src});
        break;
      case SurfacePoint::Kind::kEdge:
      case SurfacePoint::Kind::kFace:
        for (auto& [h0, w] : face_weights(p)) face_source(h0, w[0], w[1], w[2], src);
        break;
    }
  }

  void add_query(const SurfacePoint& q) {
    geometry::validate(q, s_);
    size_t i = queries_.size();
    queries_.push_back(q);
    qdist_.emplace_back(std::nullopt);
    qprov_.emplace_back();
    qlabel_.push_back(-1);
    if (q.kind == SurfacePoint::Kind::kVertex) return;  // answered by the vertex distance
    for (auto& [h0, w] : face_weights(q)) {
      Index f = m_.face(h0);
      face_queries_[static_cast<size_t>(f)].push_back(Query{i, f, h0, {w[0], w[1], w[2]}});
      // Point sources in the same face reach it in a straight line.
      for (size_t si = 0; si < sources_.size(); ++si)
        for (auto& [g0, sw] : face_weights(sources_[si]))
          if (m_.face(g0) == f) offer_query(i, straight_in_face(h0, rotate_to(h0, g0, sw), {w[0], w[1], w[2]}), static_cast<int>(si), {Prov::kFromPoint, static_cast<std::int32_t>(si)});
    }
  }

  void run(const Options& opt) {
    std::size_t targets_left = opt.targets.size();
    std::vector<char> is_target(static_cast<size_t>(m_.num_vertices()), 0);
    for (Index v : opt.targets) {
      if (v < 0 || v >= m_.num_vertices()) throw InvalidInput("target vertex " + std::to_string(v) + " out of range");
      if (!is_target[static_cast<size_t>(v)]) is_target[static_cast<size_t>(v)] = 1;
      else --targets_left;
    }
    // Point queries need the whole propagation (their faces may be reached late).
    const bool stop_at_targets = !opt.targets.empty() && opt.query_points.empty();
    std::size_t settled_count = 0;
    while (!queue_.empty()) {
      Event ev = queue_.top();
      queue_.pop();
      if (ev.key > opt.radius) break;
      if (ev.is_vertex) {
        Index v = static_cast<Index>(ev.id);
        if (ev.version != version_[static_cast<size_t>(v)]) continue;  // stale
        if (!settled_[static_cast<size_t>(v)]) {
          settled_[static_cast<size_t>(v)] = 1;
          ++settled_count;
          if (is_target[static_cast<size_t>(v)]) {
            is_target[static_cast<size_t>(v)] = 0;
            if (--targets_left == 0 && stop_at_targets) break;
          }
        }
        if (pseudo_[static_cast<size_t>(v)] || is_source_[static_cast<size_t>(v)]) spawn(v);
        continue;
      }
      std::optional<Window> w = std::move(windows_[ev.id]);
      windows_[ev.id].reset();
      free_.push_back(ev.id);
      ++st_.windows_processed;
      propagate(*w);
      if (opt.progress && (st_.windows_processed & 0xffff) == 0) opt.progress(st_.windows_processed, settled_count);
    }
  }

  std::vector<std::optional<T>>& dist() { return dist_; }
  std::vector<double>& dist_approx() { return dist_approx_; }
  std::vector<int>& labels() { return label_; }

  Path vertex_path(Index v) { return trace(prov_[static_cast<size_t>(v)], SurfacePoint::vertex(v), dist_[static_cast<size_t>(v)], label_[static_cast<size_t>(v)]); }
  Path query_path(size_t i) {
    const SurfacePoint& q = queries_[i];
    if (q.kind == SurfacePoint::Kind::kVertex) return vertex_path(q.element);
    return trace(qprov_[i], q, qdist_[i], qlabel_[i]);
  }

 private:
  using Weights = std::array<T, 3>;

  // A source or query point as weights on the corners (origin, tip, apex) of
  // the face of a halfedge; edge points give one entry per adjacent face.
  std::vector<std::pair<Index, Weights>> face_weights(const SurfacePoint& p) {
    std::vector<std::pair<Index, Weights>> out;
    if (p.kind == SurfacePoint::Kind::kFace) {
      out.push_back({m_.face_halfedge(p.element),
                     {N::from(Expr(p.bary[0])), N::from(Expr(p.bary[1])), N::from(Expr(p.bary[2]))}});
    } else if (p.kind == SurfacePoint::Kind::kEdge) {
      Index h = HalfedgeMesh::halfedge(p.element);
      T t = N::from(Expr(p.t)), u = N::from(Expr(exact::Rational(1) - p.t));
      if (!m_.is_boundary(h)) out.push_back({h, {u, t, N::zero()}});
      Index g = HalfedgeMesh::twin(h);
      if (!m_.is_boundary(g)) out.push_back({g, {t, u, N::zero()}});
    }
    return out;
  }
  // Weights given w.r.t. halfedge from, re-expressed w.r.t. halfedge to (same face).
  Weights rotate_to(Index to, Index from, const Weights& w) {
    Weights r = w;
    Index h = from;
    for (int k = 0; k < 3 && h != to; ++k) {
      h = m_.next(h);
      r = {r[1], r[2], r[0]};
    }
    return r;
  }
  // Straight-line distance in face f between two points given by weights on
  // the same corners (those of the halfedge h both are expressed on).
  T straight_in_face(Index h, const Weights& a, const Weights& b) {
    // squared distance = -Σ_{i<j} d_i d_j |c_i c_j|² for d = a - b (Σ d = 0)
    T d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    T e01 = sq(h), e12 = sq(m_.next(h)), e20 = sq(m_.prev(h));
    return N::sqrt(-(d0 * d1 * e01 + d1 * d2 * e12 + d2 * d0 * e20));
  }

  const T& len(Index e) {
    if (!have_len_[static_cast<size_t>(e)]) {
      len_[static_cast<size_t>(e)] = N::sqrt(sq_[static_cast<size_t>(e)]);
      have_len_[static_cast<size_t>(e)] = 1;
    }
    return len_[static_cast<size_t>(e)];
  }
  const T& sq(Index h) const { return sq_[static_cast<size_t>(m_.edge(h))]; }

  // Offers distance d to vertex v; returns true if it improved.
  bool offer_vertex(Index v, const T& d, int src, Prov how) {
    auto& cur = dist_[static_cast<size_t>(v)];
    if (cur && N::sign(d - *cur, st_) >= 0) return false;
    cur = d;
    double a = N::approx(d);
    dist_approx_[static_cast<size_t>(v)] = a;
    label_[static_cast<size_t>(v)] = src;
    prov_[static_cast<size_t>(v)] = how;
    ++version_[static_cast<size_t>(v)];
    settled_[static_cast<size_t>(v)] = 0;
    queue_.push({a, static_cast<std::size_t>(v), true, version_[static_cast<size_t>(v)]});
    return true;
  }
  void offer_query(size_t i, const T& d, int src, Prov how) {
    auto& cur = qdist_[i];
    if (cur && N::sign(d - *cur, st_) >= 0) return;
    cur = d;
    qlabel_[i] = src;
    qprov_[i] = how;
  }

  // The vertex opposite g in the face on the right of g, i.e. face(twin(g)),
  // laid out in frame(g).
  void right_apex(Index g, T& x, T& y) {
    Index t = HalfedgeMesh::twin(g);  // t runs tip(g)→origin(g) in the face on the right
    const T& L2 = sq(g);
    // apex a: |origin(g) a|² = sq(next(t)), |tip(g) a|² = sq(prev(t))
    x = (L2 + sq(m_.next(t)) - sq(m_.prev(t))) / N::two();
    y = -root_h_[static_cast<size_t>(m_.face(t))] / N::two();
  }

  std::int32_t new_root(Index g, std::int32_t origin, const T& sx, const T& sy) {
    hist_.push_back({-1, g, origin});
    root_s_[static_cast<std::int32_t>(hist_.size() - 1)] = {sx, sy};
    return static_cast<std::int32_t>(hist_.size() - 1);
  }

  // A point source inside the face of halfedge h0 (non-boundary), given by its
  // weights on the corners origin(h0), tip(h0), apex. Windows go out through
  // all three edges; the corners get their straight-line distances.
  void face_source(Index h0, const T& w0, const T& w1, const T& w2, int src) {
    Index hs[3] = {h0, m_.next(h0), m_.prev(h0)};
    T w[3] = {w0, w1, w2};
    for (int k = 0; k < 3; ++k) {
      Index h = hs[k];
      Index g = HalfedgeMesh::twin(h);  // frame(g): origin(g) = tip(h), tip(g) = origin(h)
      T ax, ay;
      right_apex(g, ax, ay);
      const T& L2 = sq(g);
      T wo = w[k], wa = w[(k + 2) % 3];
      T sx = wo * L2 + wa * ax, sy = wa * ay;
      Prov how{Prov::kFromPoint, src};
      offer_vertex(m_.tip(h), N::sqrt((sx * sx + sy * sy) / L2), src, how);
      T dx = sx - L2;
      offer_vertex(m_.origin(h), N::sqrt((dx * dx + sy * sy) / L2), src, how);
      if (!m_.is_boundary(g)) add_window(g, sx, sy, N::zero(), N::one(), N::zero(), src, new_root(g, -1 - src, sx, sy));
    }
  }

  // Saddle, boundary or source vertex v: windows on every opposite edge, and
  // straight distances to its neighbours and to query points in its faces.
  void spawn(Index v) {
    ++st_.pseudo_source_spawns;
    T sigma = *dist_[static_cast<size_t>(v)];
    int src = label_[static_cast<size_t>(v)];
    for (Index h : m_.outgoing(v)) {
      offer_vertex(m_.tip(h), sigma + len(m_.edge(h)), src, {Prov::kFromVertex, v});
      if (m_.is_boundary(h)) continue;
      for (const Query& q : face_queries_[static_cast<size_t>(m_.face(h))]) {
        Weights at_v{N::one(), N::zero(), N::zero()};
        offer_query(q.index, sigma + straight_in_face(h, at_v, rotate_to(h, q.h0, {q.w[0], q.w[1], q.w[2]})), src,
                    {Prov::kFromVertex, v});
      }
      Index g = HalfedgeMesh::twin(m_.next(h));
      if (m_.is_boundary(g)) continue;
      T sx, sy;
      right_apex(g, sx, sy);
      add_window(g, sx, sy, N::zero(), N::one(), sigma, src, new_root(g, v, sx, sy));
    }
  }

  // Distance through window at the point of parameter p on its edge.
  T through(const T& sx, const T& sy, const T& p, const T& L2, const T& sigma) {
    T dx = sx - p * L2;
    return sigma + N::sqrt((dx * dx + sy * sy) / L2);
  }

  void add_window(Index g, const T& sx, const T& sy, T p0, T p1, const T& sigma, int src, std::int32_t hist) {
    if (!N::usable(p0) || !N::usable(p1)) return;
    if (N::sign(p1 - p0, st_) <= 0) return;  // empty interval
    const T& L2 = sq(g);
    // Xin–Wang filter against the distances of the edge's endpoints.
    Index X = m_.origin(g), Y = m_.tip(g);
    if (dist_[static_cast<size_t>(X)]) {
      T via = *dist_[static_cast<size_t>(X)] + p1 * len(m_.edge(g));
      if (N::sign(through(sx, sy, p1, L2, sigma) - via, st_) > 0) {
        ++st_.windows_filtered;
        return;
      }
    }
    if (dist_[static_cast<size_t>(Y)]) {
      T via = *dist_[static_cast<size_t>(Y)] + (N::one() - p0) * len(m_.edge(g));
      if (N::sign(through(sx, sy, p0, L2, sigma) - via, st_) > 0) {
        ++st_.windows_filtered;
        return;
      }
    }
    // Key: smallest distance over the interval, approximately.
    double lx = N::approx(L2), x = N::approx(sx), y = N::approx(sy), a = N::approx(p0), b = N::approx(p1);
    double foot = x / lx;
    double q = foot < a ? a : foot > b ? b : foot;
    double dx = x - q * lx;
    double key = N::approx(sigma) + std::sqrt((dx * dx + y * y) / lx);
    std::size_t id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
    } else {
      id = windows_.size();
      windows_.emplace_back();
    }
    windows_[id] = Window{g, sx, sy, p0, p1, sigma, src, hist};
    queue_.push({key, id, false, 0});
    ++st_.windows_created;
  }

  // Intersection parameter, on a child edge of squared length L2c, of the ray
  // from S' through R' (both in the child's frame).
  T hit(const T& sx, const T& sy, const T& rx, const T& ry, const T& L2c) {
    T x = sx - sy * (rx - sx) / (ry - sy);
    return x / L2c;
  }

  // Frame maps from frame(h) to the frames of the two other edges' twins.
  void map_left(const T& cx, const T& cy, const T& L2, const T& x, const T& y, T& X, T& Y) {
    X = (x * cx + y * cy) / L2;  // z·conj(C)/L2
    Y = (y * cx - x * cy) / L2;
  }
  void map_right(const T& cx, const T& cy, const T& L2, const T& x, const T& y, T& X, T& Y) {
    T ux = L2 - cx, uy = cy, dx = x - cx, dy = y - cy;  // (z - C)·conj(B - C)/L2
    X = (dx * ux - dy * uy) / L2;
    Y = (dx * uy + dy * ux) / L2;
  }
  void apex_of(Index h, T& cx, T& cy) {
    cx = (sq(h) + sq(m_.prev(h)) - sq(m_.next(h))) / N::two();
    cy = root_h_[static_cast<size_t>(m_.face(h))] / N::two();
  }

  void propagate(const Window& w) {
    const Index h = w.h;
    const T& L2 = sq(h);
    // Face: A = origin(h) = (0,0), B = tip(h) = (L2, 0), C = apex (y > 0).
    T cx, cy;
    apex_of(h, cx, cy);
    T p0x = w.p0 * L2, p1x = w.p1 * L2;
    // orient(S, P, Q) = cross(P - S, Q - S)
    auto orient_to = [&](const T& px, const T& qx, const T& qy) { return (px - w.sx) * (qy - w.sy) - (-w.sy) * (qx - w.sx); };
    // Query points in this face inside the window's cone.
    for (const Query& q : face_queries_[static_cast<size_t>(m_.face(h))]) {
      Weights wq = rotate_to(h, q.h0, {q.w[0], q.w[1], q.w[2]});
      T qx = wq[1] * L2 + wq[2] * cx, qy = wq[2] * cy;
      if (N::sign(orient_to(p0x, qx, qy), st_) <= 0 && N::sign(orient_to(p1x, qx, qy), st_) >= 0) {
        T dx = qx - w.sx, dy = qy - w.sy;
        offer_query(q.index, w.sigma + N::sqrt((dx * dx + dy * dy) / L2), w.src, {Prov::kWindow, w.hist});
      }
    }
    int o0 = N::sign(orient_to(p0x, cx, cy), st_);
    int o1 = N::sign(orient_to(p1x, cx, cy), st_);
    Index C = m_.origin(m_.prev(h));
    bool left = false, right = false;  // children on C–A and on C–B
    if (!(o0 <= 0 && o1 >= 0)) {
      T scale = (cx - w.sx) * (cx - w.sx) + (cy - w.sy) * (cy - w.sy) + L2 * L2;
      if (N::grazes(orient_to(p0x, cx, cy), scale) || N::grazes(orient_to(p1x, cx, cy), scale)) {
        T dx = cx - w.sx, dy = cy - w.sy;
        offer_vertex(C, w.sigma + N::sqrt((dx * dx + dy * dy) / L2), w.src, {Prov::kWindow, w.hist});
      }
    }
    if (o0 <= 0 && o1 >= 0) {
      T dx = cx - w.sx, dy = cy - w.sy;
      offer_vertex(C, w.sigma + N::sqrt((dx * dx + dy * dy) / L2), w.src, {Prov::kWindow, w.hist});
      left = o0 < 0;
      right = o1 > 0;
    } else if (o1 < 0) {
      left = true;
    } else {
      right = true;
    }
    const bool split = o0 <= 0 && o1 >= 0;
    if (left) {
      // Child on g = twin(prev(h)): A → C.
      Index g = HalfedgeMesh::twin(m_.prev(h));
      if (!m_.is_boundary(g)) {
        const T& L2c = sq(g);
        T sx, sy;
        map_left(cx, cy, L2, w.sx, w.sy, sx, sy);
        T q0, q1;
        if (N::is_exact_zero(w.p0)) {
          q0 = N::zero();  // ray through A
        } else {
          T rx, ry;
          map_left(cx, cy, L2, p0x, N::zero(), rx, ry);
          q0 = hit(sx, sy, rx, ry, L2c);
        }
        if (split) {
          q1 = N::one();  // ray through C
        } else {
          T rx, ry;
          map_left(cx, cy, L2, p1x, N::zero(), rx, ry);
          q1 = hit(sx, sy, rx, ry, L2c);
        }
        hist_.push_back({w.hist, g, 0});
        add_window(g, sx, sy, q0, q1, w.sigma, w.src, static_cast<std::int32_t>(hist_.size() - 1));
      }
    }
    if (right) {
      // Child on g = twin(next(h)): C → B.
      Index g = HalfedgeMesh::twin(m_.next(h));
      if (!m_.is_boundary(g)) {
        const T& L2c = sq(g);
        T sx, sy;
        map_right(cx, cy, L2, w.sx, w.sy, sx, sy);
        T q0, q1;
        if (split) {
          q0 = N::zero();  // ray through C
        } else {
          T rx, ry;
          map_right(cx, cy, L2, p0x, N::zero(), rx, ry);
          q0 = hit(sx, sy, rx, ry, L2c);
        }
        if (N::is_exact_one(w.p1)) {
          q1 = N::one();  // ray through B
        } else {
          T rx, ry;
          map_right(cx, cy, L2, p1x, N::zero(), rx, ry);
          q1 = hit(sx, sy, rx, ry, L2c);
        }
        hist_.push_back({w.hist, g, 0});
        add_window(g, sx, sy, q0, q1, w.sigma, w.src, static_cast<std::int32_t>(hist_.size() - 1));
      }
    }
  }

  // ---- back-tracing ----------------------------------------------------------
  PathPoint vertex_point(Index v) {
    PathPoint p;
    p.kind = SurfacePoint::Kind::kVertex;
    p.element = v;
    p.where = SurfacePoint::vertex(v);
    return p;
  }

  // The straight segment of window record r from its root's image to the
  // point Q (given in frame(h_r)): the edges it crosses, in root→leaf order,
  // as edge points. Returns the root's origin.
  std::int32_t segment(std::int32_t r, const T& qx, const T& qy, std::vector<PathPoint>& out, std::vector<Index>& edges) {
    std::vector<std::int32_t> chain;
    for (std::int32_t k = r; k >= 0; k = hist_[static_cast<size_t>(k)].parent) chain.push_back(k);
    std::reverse(chain.begin(), chain.end());
    // Forward: the root image in every frame of the chain.
    std::vector<std::pair<T, T>> S(chain.size());
    S[0] = root_s_.at(chain[0]);
    for (size_t i = 0; i + 1 < chain.size(); ++i) {
      Index h = hist_[static_cast<size_t>(chain[i])].h, g = hist_[static_cast<size_t>(chain[i + 1])].h;
      T cx, cy;
      apex_of(h, cx, cy);
      if (g == HalfedgeMesh::twin(m_.prev(h)))
        map_left(cx, cy, sq(h), S[i].first, S[i].second, S[i + 1].first, S[i + 1].second);
      else
        map_right(cx, cy, sq(h), S[i].first, S[i].second, S[i + 1].first, S[i + 1].second);
    }
    // Backward: Q in every frame (inverse maps), and the crossing of each edge.
    std::vector<std::pair<T, T>> Q(chain.size());
    Q.back() = {qx, qy};
    for (size_t i = chain.size() - 1; i > 0; --i) {
      Index h = hist_[static_cast<size_t>(chain[i - 1])].h, g = hist_[static_cast<size_t>(chain[i])].h;
      T cx, cy;
      apex_of(h, cx, cy);
      const T& L2 = sq(h);
      // z' = α(z - β) with α = conj(C)/L2, β = 0 (left) or α = conj(B - C)/L2, β = C (right).
      T ax, ay, bx = N::zero(), by = N::zero();
      if (g == HalfedgeMesh::twin(m_.prev(h))) {
        ax = cx / L2, ay = -cy / L2;
      } else {
        ax = (L2 - cx) / L2, ay = cy / L2;
        bx = cx, by = cy;
      }
      // z = z'/α + β
      T n2 = ax * ax + ay * ay;
      const T &zx = Q[i].first, &zy = Q[i].second;
      Q[i - 1] = {(zx * ax + zy * ay) / n2 + bx, (zy * ax - zx * ay) / n2 + by};
    }
    for (size_t i = 0; i < chain.size(); ++i) {
      Index h = hist_[static_cast<size_t>(chain[i])].h;
      const T &sx = S[i].first, &sy = S[i].second, &zx = Q[i].first, &zy = Q[i].second;
      T t = (sx - sy * (zx - sx) / (zy - sy)) / sq(h);  // crossing with the x axis, along h
      PathPoint p;
      p.kind = SurfacePoint::Kind::kEdge;
      Index e = m_.edge(h);
      bool fwd = h == HalfedgeMesh::halfedge(e);
      T te = fwd ? t : N::one() - t;
      p.element = e;
      p.t_value = N::approx(te);
      if constexpr (std::is_same_v<T, Expr>) p.t = te;
      else p.t = Expr(exact::rational_from_double(te));
      out.push_back(p);
      edges.push_back(e);
    }
    return hist_[static_cast<size_t>(chain[0])].origin;
  }

  // Walks provenance back to a source; builds the path target→source, then reverses.
  Path trace(Prov how, const SurfacePoint& target, const std::optional<T>& d, int src) {
    Path path;
    if (!d) return path;
    path.source = src;
    if constexpr (std::is_same_v<T, Expr>) path.length = *d;
    else path.length = Expr(exact::rational_from_double(*d));
    path.length_value = N::approx(*d);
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
        PathPoint s;
        s.kind = sources_[static_cast<size_t>(how.a)].kind;
        s.element = sources_[static_cast<size_t>(how.a)].element;
        s.where = sources_[static_cast<size_t>(how.a)];
        rev.push_back(s);
        break;
      }
      Index next_vertex;
      if (how.kind == Prov::kFromVertex) {
        next_vertex = how.a;
      } else {
        // Window: the end point in frame(h_r).
        std::int32_t r = how.a;
        Index h = hist_[static_cast<size_t>(r)].h;
        T qx, qy;
        if (at_vertex != mesh::kNone) {
          apex_of(h, qx, qy);
        } else {
          Weights wq{};
          for (auto& [h0, w] : face_weights(target))
            if (m_.face(h0) == m_.face(h)) wq = rotate_to(h, h0, w);
          T cx, cy;
          apex_of(h, cx, cy);
          qx = wq[1] * sq(h) + wq[2] * cx;
          qy = wq[2] * cy;
        }
        std::vector<PathPoint> seg;
        std::vector<Index> seg_edges;
        std::int32_t origin = segment(r, qx, qy, seg, seg_edges);
        for (size_t i = seg.size(); i-- > 0;) rev.push_back(seg[i]);
        for (size_t i = seg_edges.size(); i-- > 0;) rev_edges.push_back(seg_edges[i]);
        if (origin < 0) {
          const SurfacePoint& sp = sources_[static_cast<size_t>(-1 - origin)];
          PathPoint s;
          s.kind = sp.kind;
          s.element = sp.element;
          s.where = sp;
          rev.push_back(s);
          break;
        }
        next_vertex = origin;
      }
      rev.push_back(vertex_point(next_vertex));
      if (!is_source_[static_cast<size_t>(next_vertex)] || prov_[static_cast<size_t>(next_vertex)].kind != Prov::kSource)
        path.vertices_passed.push_back(next_vertex);
      at_vertex = next_vertex;
      how = prov_[static_cast<size_t>(next_vertex)];
    }
    path.points.assign(rev.rbegin(), rev.rend());
    path.edges_crossed.assign(rev_edges.rbegin(), rev_edges.rend());
    std::reverse(path.vertices_passed.begin(), path.vertices_passed.end());
    return path;
  }

  const Surface& s_;
  const HalfedgeMesh& m_;
  const std::vector<char>& pseudo_;
  Stats& st_;
  std::vector<T> sq_, len_, root_h_;
  std::vector<char> have_len_;
  std::vector<std::optional<T>> dist_;
  std::vector<double> dist_approx_;
  std::vector<int> label_;
  std::vector<std::uint32_t> version_;
  std::vector<char> settled_, is_source_;
  std::vector<Prov> prov_;
  std::vector<std::optional<Window>> windows_;
  std::vector<std::size_t> free_;
  std::priority_queue<Event> queue_;
  std::vector<Hist> hist_;
  std::unordered_map<std::int32_t, std::pair<T, T>> root_s_;
  std::vector<SurfacePoint> sources_, queries_;
  std::vector<std::optional<T>> qdist_;
  std::vector<Prov> qprov_;
  std::vector<int> qlabel_;
  std::vector<std::vector<Query>> face_queries_;
};

template <class N>
void solve_with(const Surface& s, const std::vector<char>& pseudo, const std::vector<SurfacePoint>& sources,
                const Options& opt, DistanceField& out) {
  exact::HashConsingScope no_table(false);  // millions of short-lived nodes: skip the table
  Engine<N> e(s, pseudo, out.stats);
  for (size_t i = 0; i < sources.size(); ++i) e.add_source(sources[i], static_cast<int>(i));
  for (const SurfacePoint& q : opt.query_points) e.add_query(q);
  e.run(opt);
  for (size_t i = 0; i < opt.query_points.size(); ++i) out.query_paths.push_back(e.query_path(i));
  for (Index v : opt.targets) out.target_paths.push_back(e.vertex_path(v));
  out.value = e.dist_approx();
  out.nearest_source = e.labels();
  if constexpr (std::is_same_v<typename N::T, Expr>) {
    out.exact = e.dist();
    for (size_t v = 0; v < out.exact.size(); ++v)
      if (out.exact[v]) out.value[v] = out.exact[v]->to_double();
  }
}
}  // namespace

std::string DistanceField::digits(Index v, int n) const {
  if (mode == Mode::kExact && static_cast<size_t>(v) < exact.size() && exact[static_cast<size_t>(v)])
    return exact[static_cast<size_t>(v)]->decimal(n);
  double d = value[static_cast<size_t>(v)];
  if (!std::isfinite(d)) return "inf";
  return exact::double_text(d);
}

GeodesicSolver::GeodesicSolver(const Surface& s) : s_(s) {
  const auto& m = s.mesh();
  pseudo_.assign(static_cast<size_t>(m.num_vertices()), 0);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.vertex_halfedge(v) == mesh::kNone) continue;
    if (m.is_boundary_vertex(v)) {
      pseudo_[static_cast<size_t>(v)] = 1;
      ++boundary_;
    } else if (geometry::classify_vertex(s, v) == geometry::Curvature::kNegative) {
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
  if (opt.mode == Mode::kExact)
    solve_with<ExactNum>(s_, pseudo_, sources, opt, out);
  else
    solve_with<FastNum>(s_, pseudo_, sources, opt, out);
  out.stats.saddle_vertices = saddles_;
  out.stats.boundary_vertices = boundary_;
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

DistanceField vertex_distances(const Surface& s, const std::vector<SurfacePoint>& sources, const Options& opt) {
  return GeodesicSolver(s).solve(sources, opt);
}

}  // namespace systole::geodesic
