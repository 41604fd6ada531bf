// The window-propagation engine behind geodesic/distance.hpp, written once and
// instantiated for two number policies: exact (Expr + certified signs) and
// fast (double).
#include <chrono>
#include <cmath>
#include <queue>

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
  static T zero() { return Expr(0); }
  static T one() { return Expr(1); }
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
  static double approx(const T& x) {
    double lo = x.lo(), hi = x.hi();
    if (std::isfinite(lo) && std::isfinite(hi) && hi - lo <= 1e-6 * (std::fabs(lo) + 1e-300)) return 0.5 * (lo + hi);
    return x.to_double();
  }
};

struct FastNum {
  using T = double;
  static T from(const Expr& e) { return e.to_double(); }
  static T sqrt(T x) { return std::sqrt(x > 0 ? x : 0); }
  static T zero() { return 0; }
  static T one() { return 1; }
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
  };
  struct Event {
    double key;
    std::size_t id;      // window slot, or vertex id when is_vertex
    bool is_vertex;
    std::uint32_t version;
    bool operator<(const Event& o) const { return key > o.key; }  // min-heap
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
    dist_.assign(static_cast<size_t>(m_.num_vertices()), std::nullopt);
    dist_approx_.assign(static_cast<size_t>(m_.num_vertices()), std::numeric_limits<double>::infinity());
    label_.assign(static_cast<size_t>(m_.num_vertices()), -1);
    version_.assign(static_cast<size_t>(m_.num_vertices()), 0);
    settled_.assign(static_cast<size_t>(m_.num_vertices()), 0);
    is_source_.assign(static_cast<size_t>(m_.num_vertices()), 0);
  }

  void add_source(const SurfacePoint& p, int src) {
    geometry::validate(p, s_);
    switch (p.kind) {
      case SurfacePoint::Kind::kVertex:
        is_source_[static_cast<size_t>(p.element)] = 1;
        offer_vertex(p.element, N::zero(), src);
        break;
      case SurfacePoint::Kind::kEdge: {
        Index h = HalfedgeMesh::halfedge(p.element);
        Expr t(p.t), u = Expr(1) - Expr(p.t);
        for (Index g : {h, HalfedgeMesh::twin(h)}) {
          if (m_.is_boundary(g)) continue;
          // corner weights in the order origin(g), tip(g), apex
          bool fwd = g == h;
          face_source(g, N::from(fwd ? u : t), N::from(fwd ? t : u), N::zero(), src);
        }
        break;
      }
      case SurfacePoint::Kind::kFace: {
        Index h0 = m_.face_halfedge(p.element);
        face_source(h0, N::from(Expr(p.bary[0])), N::from(Expr(p.bary[1])), N::from(Expr(p.bary[2])), src);
        break;
      }
    }
  }

  void run(const Options& opt) {
    std::size_t targets_left = opt.targets.size();
    std::vector<char> is_target(static_cast<size_t>(m_.num_vertices()), 0);
    for (Index v : opt.targets) {
      if (v < 0 || v >= m_.num_vertices()) throw InvalidInput("target vertex " + std::to_string(v) + " out of range");
      is_target[static_cast<size_t>(v)] = 1;
    }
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
          if (is_target[static_cast<size_t>(v)] && --targets_left == 0 && !opt.targets.empty()) break;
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

 private:
  const T& len(Index e) {
    if (!have_len_[static_cast<size_t>(e)]) {
      len_[static_cast<size_t>(e)] = N::sqrt(sq_[static_cast<size_t>(e)]);
      have_len_[static_cast<size_t>(e)] = 1;
    }
    return len_[static_cast<size_t>(e)];
  }
  const T& sq(Index h) const { return sq_[static_cast<size_t>(m_.edge(h))]; }

  // Offers distance d to vertex v; returns true if it improved.
  bool offer_vertex(Index v, const T& d, int src) {
    auto& cur = dist_[static_cast<size_t>(v)];
    if (cur && N::sign(d - *cur, st_) >= 0) return false;
    cur = d;
    double a = N::approx(d);
    dist_approx_[static_cast<size_t>(v)] = a;
    label_[static_cast<size_t>(v)] = src;
    ++version_[static_cast<size_t>(v)];
    settled_[static_cast<size_t>(v)] = 0;
    queue_.push({a, static_cast<std::size_t>(v), true, version_[static_cast<size_t>(v)]});
    return true;
  }

  // Position of the apex of face(g)'s *other* side: the vertex opposite g in
  // the face on the right of g, i.e. face(twin(g)), laid out in frame(g).
  void right_apex(Index g, T& x, T& y) {
    Index t = HalfedgeMesh::twin(g);  // t runs tip(g)→origin(g) in the face on the right
    const T& L2 = sq(g);
    // apex a: |origin(g) a|² = sq(next(t)), |tip(g) a|² = sq(prev(t))
    x = (L2 + sq(m_.next(t)) - sq(m_.prev(t))) / T(2);
    y = -root_h_[static_cast<size_t>(m_.face(t))] / T(2);
  }

  // A point source inside the face of halfedge h0 (non-boundary), given by its
  // weights on the corners origin(h0), tip(h0), apex. Windows go out through
  // all three edges; the corners get their straight-line distances.
  void face_source(Index h0, const T& w0, const T& w1, const T& w2, int src) {
    Index hs[3] = {h0, m_.next(h0), m_.prev(h0)};
    Index corner[3] = {m_.origin(h0), m_.tip(h0), m_.origin(m_.prev(h0))};
    T w[3] = {w0, w1, w2};
    for (int k = 0; k < 3; ++k) {
      Index h = hs[k];
      Index g = HalfedgeMesh::twin(h);  // frame(g): origin(g) = tip(h), tip(g) = origin(h)
      T ax, ay;
      right_apex(g, ax, ay);
      const T& L2 = sq(g);
      // corner positions in frame(g): tip(h) at 0, origin(h) at (L2, 0), apex
      T wt = w[(k + 1) % 3], wo = w[k], wa = w[(k + 2) % 3];
      T sx = wo * L2 + wa * ax, sy = wa * ay;
      (void)wt;
      // distances to the corners of this edge (each corner is seen from two edges; harmless)
      offer_vertex(m_.tip(h), N::sqrt((sx * sx + sy * sy) / L2), src);
      T dx = sx - L2;
      offer_vertex(m_.origin(h), N::sqrt((dx * dx + sy * sy) / L2), src);
      (void)corner;
      if (!m_.is_boundary(g)) add_window(g, sx, sy, N::zero(), N::one(), N::zero(), src);
    }
  }

  // Saddle or boundary vertex v with final distance: windows on every
  // opposite edge, and straight distances to its neighbours.
  void spawn(Index v) {
    ++st_.pseudo_source_spawns;
    T sigma = *dist_[static_cast<size_t>(v)];
    int src = label_[static_cast<size_t>(v)];
    for (Index h : m_.outgoing(v)) {
      offer_vertex(m_.tip(h), sigma + len(m_.edge(h)), src);
      if (m_.is_boundary(h)) continue;
      Index g = HalfedgeMesh::twin(m_.next(h));
      if (m_.is_boundary(g)) continue;
      T sx, sy;
      right_apex(g, sx, sy);
      add_window(g, sx, sy, N::zero(), N::one(), sigma, src);
    }
  }

  // Distance through window at the point of parameter p on its edge.
  T through(const T& sx, const T& sy, const T& p, const T& L2, const T& sigma) {
    T dx = sx - p * L2;
    return sigma + N::sqrt((dx * dx + sy * sy) / L2);
  }

  void add_window(Index g, const T& sx, const T& sy, T p0, T p1, const T& sigma, int src) {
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
    windows_[id] = Window{g, sx, sy, p0, p1, sigma, src};
    queue_.push({key, id, false, 0});
    ++st_.windows_created;
  }

  // Intersection parameter, on a child edge of squared length L2c, of the ray
  // from S' through R' (both in the child's frame).
  T hit(const T& sx, const T& sy, const T& rx, const T& ry, const T& L2c) {
    T x = sx - sy * (rx - sx) / (ry - sy);
    return x / L2c;
  }

  void propagate(const Window& w) {
    const Index h = w.h;
    const T& L2 = sq(h);
    // Face: A = origin(h) = (0,0), B = tip(h) = (L2, 0), C = apex (y > 0).
    T cx = (L2 + sq(m_.prev(h)) - sq(m_.next(h))) / T(2);
    T cy = root_h_[static_cast<size_t>(m_.face(h))] / T(2);
    T p0x = w.p0 * L2, p1x = w.p1 * L2;
    // orient(S, P, C) = cross(P - S, C - S)
    auto orient = [&](const T& px) { return (px - w.sx) * (cy - w.sy) - (-w.sy) * (cx - w.sx); };
    int o0 = N::sign(orient(p0x), st_);
    int o1 = N::sign(orient(p1x), st_);
    Index C = m_.origin(m_.prev(h));
    bool left = false, right = false;  // children on C–A and on C–B
    if (!(o0 <= 0 && o1 >= 0)) {
      T scale = (cx - w.sx) * (cx - w.sx) + (cy - w.sy) * (cy - w.sy) + L2 * L2;
      if (N::grazes(orient(p0x), scale) || N::grazes(orient(p1x), scale)) {
        T dx = cx - w.sx, dy = cy - w.sy;
        offer_vertex(C, w.sigma + N::sqrt((dx * dx + dy * dy) / L2), w.src);
      }
    }
    if (o0 <= 0 && o1 >= 0) {
      T dx = cx - w.sx, dy = cy - w.sy;
      offer_vertex(C, w.sigma + N::sqrt((dx * dx + dy * dy) / L2), w.src);
      left = o0 < 0;
      right = o1 > 0;
    } else if (o1 < 0) {
      left = true;
    } else {
      right = true;
    }
    const bool split = o0 <= 0 && o1 >= 0;
    if (left) {
      // Child on g = twin(prev(h)): A → C. Frame map z ↦ z·conj(C)/L2.
      Index g = HalfedgeMesh::twin(m_.prev(h));
      if (!m_.is_boundary(g)) {
        const T& L2c = sq(g);
        auto map = [&](const T& x, const T& y, T& X, T& Y) {
          X = (x * cx + y * cy) / L2;
          Y = (y * cx - x * cy) / L2;
        };
        T sx, sy;
        map(w.sx, w.sy, sx, sy);
        T q0, q1;
        if (N::is_exact_zero(w.p0)) {
          q0 = N::zero();  // ray through A
        } else {
          T rx, ry;
          map(p0x, N::zero(), rx, ry);
          q0 = hit(sx, sy, rx, ry, L2c);
        }
        if (split) {
          q1 = N::one();  // ray through C
        } else {
          T rx, ry;
          map(p1x, N::zero(), rx, ry);
          q1 = hit(sx, sy, rx, ry, L2c);
        }
        add_window(g, sx, sy, q0, q1, w.sigma, w.src);
      }
    }
    if (right) {
      // Child on g = twin(next(h)): C → B. Frame map z ↦ (z - C)·conj(B - C)/L2.
      Index g = HalfedgeMesh::twin(m_.next(h));
      if (!m_.is_boundary(g)) {
        const T& L2c = sq(g);
        T ux = L2 - cx, uy = cy;  // conj(B - C) = (L2 - cx, +cy)
        auto map = [&](const T& x, const T& y, T& X, T& Y) {
          T dx = x - cx, dy = y - cy;
          X = (dx * ux - dy * uy) / L2;
          Y = (dx * uy + dy * ux) / L2;
        };
        T sx, sy;
        map(w.sx, w.sy, sx, sy);
        T q0, q1;
        if (split) {
          q0 = N::zero();  // ray through C
        } else {
          T rx, ry;
          map(p0x, N::zero(), rx, ry);
          q0 = hit(sx, sy, rx, ry, L2c);
        }
        if (N::is_exact_one(w.p1)) {
          q1 = N::one();  // ray through B
        } else {
          T rx, ry;
          map(p1x, N::zero(), rx, ry);
          q1 = hit(sx, sy, rx, ry, L2c);
        }
        add_window(g, sx, sy, q0, q1, w.sigma, w.src);
      }
    }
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
  std::vector<std::optional<Window>> windows_;
  std::vector<std::size_t> free_;
  std::priority_queue<Event> queue_;
};

template <class N>
void solve_with(const Surface& s, const std::vector<char>& pseudo, const std::vector<SurfacePoint>& sources,
                const Options& opt, DistanceField& out) {
  exact::HashConsingScope no_table(false);  // millions of short-lived nodes: skip the table
  Engine<N> e(s, pseudo, out.stats);
  for (size_t i = 0; i < sources.size(); ++i) e.add_source(sources[i], static_cast<int>(i));
  e.run(opt);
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
