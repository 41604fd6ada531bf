// Shortest nontrivial cycles of the edge graph (topology/graph_cycles.hpp).
#include "systole/topology/graph_cycles.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <queue>
#include <thread>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/topology/curve_topology.hpp"

namespace systole::topology {

const char* to_string(Nontrivial k) {
  return k == Nontrivial::kNoncontractible ? "noncontractible" : "nonseparating";
}

namespace {

using mesh::HalfedgeMesh;
constexpr double kInf = std::numeric_limits<double>::infinity();

double down(double x) {
  return std::nextafter(x, -kInf);
}
double up(double x) {
  return std::nextafter(x, kInf);
}

// [lo, hi] ⊇ a + b: the rounded sum and its error (Knuth's two-sum), so an
// exact sum (integer lengths, exact ties of a rational mesh) stays a point
// and compares exactly without expressions.
struct Sum {
  double lo, hi;
};
Sum add(double a, double b) {
  const double s = a + b, bb = s - a, err = (a - (s - bb)) + (b - bb);
  if (err == 0 || !std::isfinite(s)) return {s, s};
  return err > 0 ? Sum{s, up(s)} : Sum{down(s), s};
}
Sum add(Sum a, Sum b) {
  return {add(a.lo, b.lo).lo, add(a.hi, b.hi).hi};
}

// Expressions share reference counts that are not atomic: every expression
// a worker makes, copies or drops is made under this lock.
std::mutex g_exact;

// What every basepoint's search reads: the graph, the edge lengths as
// certified intervals, the components and the holes.
struct Graph {
  const geometry::Surface& s;
  const HalfedgeMesh& m;
  bool unweighted;
  std::vector<double> len_lo, len_hi;  // by edge
  std::vector<int> vcomp;              // by vertex
  std::vector<int> hole;               // by halfedge: its boundary loop, or -1
  int holes = 0;
  std::vector<std::vector<Index>> hole_edges;  // by boundary loop
  std::vector<std::vector<Index>> comp_edges, comp_faces, comp_vertices;
  std::vector<Index> out_start, out_he;     // every vertex's outgoing halfedges, in one array
  std::vector<Index> node_start, node_out;  // every dual node's halfedges: a face's three, a hole's boundary ones
  std::vector<std::vector<Index>> comp_holes;
  // Classes mod 2 of the edges against one tree-cotree of the surface: a
  // loop's is the sum along it, so a tree's paths carry it as potentials.
  CurveTopology topo;
  std::size_t words;
  std::vector<std::uint64_t> edge_bits;
  std::vector<Expr> length;  // by edge, exact (made on first use, under the lock)
  std::vector<char> have_length;

  Graph(const geometry::Surface& surface, bool unit)
      : s(surface),
        m(surface.mesh()),
        unweighted(unit),
        topo(surface.mesh()),
        words(topo.mod2_words()),
        edge_bits(topo.edge_classes_mod2()) {
    const Index E = m.num_edges();
    len_lo.resize(static_cast<size_t>(E)), len_hi.resize(static_cast<size_t>(E));
    for (Index e = 0; e < E; ++e) {
      if (unweighted) {
        len_lo[static_cast<size_t>(e)] = len_hi[static_cast<size_t>(e)] = 1;
        continue;
      }
      const exact::Enclosure& q = s.squared_length_bounds(e);
      if (!(q.hi > 0)) throw UnsupportedSurface("edge " + std::to_string(e) + " has length 0: graph cycles need edges of positive length");
      len_lo[static_cast<size_t>(e)] = (std::max)(0.0, down(std::sqrt(q.lo)));
      len_hi[static_cast<size_t>(e)] = up(std::sqrt(q.hi));
    }
    vcomp.assign(static_cast<size_t>(m.num_vertices()), -1);
    int comps = 0;
    std::vector<Index> queue, out;
    for (Index r = 0; r < m.num_vertices(); ++r) {
      if (vcomp[static_cast<size_t>(r)] >= 0) continue;
      vcomp[static_cast<size_t>(r)] = comps;
      if (m.vertex_halfedge(r) == mesh::kNone) {  // an isolated vertex: a component with no cycle
        ++comps;
        continue;
      }
      queue.assign(1, r);
      for (size_t i = 0; i < queue.size(); ++i) {
        m.outgoing(queue[i], out);
        for (Index h : out)
          if (vcomp[static_cast<size_t>(m.tip(h))] < 0) vcomp[static_cast<size_t>(m.tip(h))] = comps, queue.push_back(m.tip(h));
      }
      ++comps;
    }
    comp_edges.resize(static_cast<size_t>(comps)), comp_faces.resize(static_cast<size_t>(comps)),
        comp_vertices.resize(static_cast<size_t>(comps));
    for (Index v = 0; v < m.num_vertices(); ++v) comp_vertices[static_cast<size_t>(vcomp[static_cast<size_t>(v)])].push_back(v);
    out_start.assign(1, 0);
    for (Index v = 0; v < m.num_vertices(); ++v) {
      m.outgoing(v, queue);
      out_he.insert(out_he.end(), queue.begin(), queue.end());
      out_start.push_back(static_cast<Index>(out_he.size()));
    }
    for (Index e = 0; e < E; ++e) comp_edges[static_cast<size_t>(vcomp[static_cast<size_t>(m.origin(2 * e))])].push_back(e);
    for (Index f = 0; f < m.num_faces(); ++f)
      comp_faces[static_cast<size_t>(vcomp[static_cast<size_t>(m.origin(m.face_halfedge(f)))])].push_back(f);
    hole.assign(static_cast<size_t>(m.num_halfedges()), -1);
    for (Index h = 0; h < m.num_halfedges(); ++h) {
      if (!m.is_boundary(h) || hole[static_cast<size_t>(h)] >= 0) continue;
      hole_edges.emplace_back();
      for (Index g = h; hole[static_cast<size_t>(g)] < 0; g = m.next(g))
        hole[static_cast<size_t>(g)] = holes, hole_edges.back().push_back(HalfedgeMesh::edge(g));
      ++holes;
    }
    length.resize(static_cast<size_t>(E));
    have_length.assign(static_cast<size_t>(E), 0);
    comp_holes.resize(comp_edges.size());
    for (int k = 0; k < holes; ++k)
      comp_holes[static_cast<size_t>(vcomp[static_cast<size_t>(m.origin(2 * hole_edges[static_cast<size_t>(k)][0]))])].push_back(k);
    node_start.assign(1, 0);
    for (Index f = 0; f < m.num_faces(); ++f) {
      Index h = m.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = m.next(h)) node_out.push_back(h);
      node_start.push_back(static_cast<Index>(node_out.size()));
    }
    for (int k = 0; k < holes; ++k) {
      for (Index e : hole_edges[static_cast<size_t>(k)]) node_out.push_back(m.is_boundary(2 * e) ? 2 * e : 2 * e + 1);
      node_start.push_back(static_cast<Index>(node_out.size()));
    }
  }
  // (under g_exact)
  const Expr& exact_length(Index e) {
    Expr& x = length[static_cast<size_t>(e)];
    if (!have_length[static_cast<size_t>(e)]) x = unweighted ? Expr(1) : s.length(e), have_length[static_cast<size_t>(e)] = 1;
    return x;
  }
  // Sign of Σ ℓ(more) − Σ ℓ(less), exactly, with the edges both sums hold
  // cancelled first (two ways from one root share most of their edges, and
  // the exact test's cost grows with the radicals left). Symmetric meshes
  // meet the same local tie at many basepoints: the signs are kept.
  int compare_sums(std::vector<Index>& more, std::vector<Index>& less, std::size_t& count) {
    std::sort(more.begin(), more.end()), std::sort(less.begin(), less.end());
    std::vector<Index> a, b;
    std::set_difference(more.begin(), more.end(), less.begin(), less.end(), std::back_inserter(a));
    std::set_difference(less.begin(), less.end(), more.begin(), more.end(), std::back_inserter(b));
    if (a.empty() && b.empty()) return 0;
    std::lock_guard<std::mutex> lock(g_exact);
    auto key = std::make_pair(a, b);
    if (auto it = known_signs.find(key); it != known_signs.end()) return it->second;
    ++count;
    Expr x(0), y(0);
    for (Index e : a) x += exact_length(e);
    for (Index e : b) y += exact_length(e);
    const int sign = exact::compare(x, y);
    known_signs.emplace(std::move(key), sign);
    return sign;
  }
  std::map<std::pair<std::vector<Index>, std::vector<Index>>, int> known_signs;
  // The dual node across halfedge h from face(twin h)... the node of h's side: its face, or its hole.
  Index node_of(Index h) const { return m.is_boundary(h) ? m.num_faces() + hole[static_cast<size_t>(h)] : m.face(h); }
};

struct Candidate {
  bool found = false;
  double lo = kInf, hi = kInf;  // the cycle's length
  Index basepoint = mesh::kNone, edge = mesh::kNone;
  std::vector<Index> walk;
  bool separating = false;
};

// One worker's arrays, reused from basepoint to basepoint.
struct Search {
  Graph& g;
  Nontrivial kind;
  std::vector<double> lo, hi;
  std::vector<Index> parent;
  std::vector<char> expanded;
  std::vector<int> deg;          // by dual node
  std::vector<char> in_core;     // by edge: its dual is in the 2-core
  std::vector<char> bridge;      // by edge
  std::vector<char> node_alive;  // by dual node
  std::vector<int> disc, low;    // Tarjan, by dual node
  std::size_t reached = 0, exact_comparisons = 0;
  using Entry = std::pair<double, Index>;
  std::vector<Entry> heap;
  std::vector<Index> touched;
  struct Frame {
    Index node, via, i;
  };
  std::vector<Frame> frames_;
  // per-basepoint marks by stamp (no clearing between basepoints)
  std::uint32_t stamp = 0;
  std::vector<std::uint32_t> pot_stamp, face_stamp;
  std::vector<std::uint64_t> pot, scratch;
  std::vector<Index> chain, ball_faces, peel_queue;
  struct Cand {
    double lo, hi;
    Index e;
  };
  std::vector<Cand> cands;
  std::vector<Index> plus, minus;

  Search(Graph& graph, Nontrivial k) : g(graph), kind(k) {
    const size_t V = static_cast<size_t>(g.m.num_vertices()), N = static_cast<size_t>(g.m.num_faces() + g.holes);
    lo.assign(V, kInf), hi.assign(V, kInf), parent.assign(V, mesh::kNone), expanded.assign(V, 0);
    deg.assign(N, 0), node_alive.assign(N, 0), disc.assign(N, -1), low.assign(N, 0);
    in_core.assign(static_cast<size_t>(g.m.num_edges()), 0), bridge.assign(static_cast<size_t>(g.m.num_edges()), 0);
    pot_stamp.assign(V, 0), face_stamp.assign(static_cast<size_t>(g.m.num_faces()), 0);
    pot.assign(V * g.words, 0);
  }

  // The edges of the tree path root → v, appended.
  void path_edges(Index v, std::vector<Index>& out) {
    for (Index h = parent[static_cast<size_t>(v)]; h != mesh::kNone; h = parent[static_cast<size_t>(g.m.origin(h))])
      out.push_back(HalfedgeMesh::edge(h));
  }
  // Sign of Σ ℓ(plus) − Σ ℓ(minus), exactly, with the edges both sums hold
  // cancelled first (two ways from one root share most of their edges, and
  // the exact test's cost grows with the radicals left).
  int compare_sums(std::vector<Index>& more, std::vector<Index>& less) { return g.compare_sums(more, less, exact_comparisons); }

  void grow(Index x, double radius) {
    const HalfedgeMesh& m = g.m;
    const int c = g.vcomp[static_cast<size_t>(x)];
    for (Index v : g.comp_vertices[static_cast<size_t>(c)])
      lo[static_cast<size_t>(v)] = hi[static_cast<size_t>(v)] = kInf, parent[static_cast<size_t>(v)] = mesh::kNone,
      expanded[static_cast<size_t>(v)] = 0;
    heap.clear();
    touched.clear();
    auto greater = [](const Entry& a, const Entry& b) { return a > b; };
    lo[static_cast<size_t>(x)] = hi[static_cast<size_t>(x)] = 0;
    heap.push_back({0, x});
    touched.push_back(x);
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), greater);
      const auto [key, u] = heap.back();
      heap.pop_back();
      if (key != lo[static_cast<size_t>(u)]) continue;  // a stale entry
      if (key > radius) break;
      if (!expanded[static_cast<size_t>(u)]) ++reached;
      expanded[static_cast<size_t>(u)] = 1;
      for (Index k = g.out_start[static_cast<size_t>(u)]; k < g.out_start[static_cast<size_t>(u) + 1]; ++k) {
        const Index h = g.out_he[static_cast<size_t>(k)];
        const Index v = m.tip(h), e = HalfedgeMesh::edge(h);
        if (parent[static_cast<size_t>(v)] == h) continue;
        const double clo = add(lo[static_cast<size_t>(u)], g.len_lo[static_cast<size_t>(e)]).lo;
        const double chi = add(hi[static_cast<size_t>(u)], g.len_hi[static_cast<size_t>(e)]).hi;
        bool better = chi < lo[static_cast<size_t>(v)];
        const bool points = clo == chi && lo[static_cast<size_t>(v)] == hi[static_cast<size_t>(v)];  // (both exact: compared already)
        if (!better && !points && clo <= hi[static_cast<size_t>(v)] && v != x) {
          // The intervals overlap: the two paths compared exactly (ties keep the first).
          plus.clear(), minus.clear();
          path_edges(u, plus);
          plus.push_back(e);
          path_edges(v, minus);
          better = compare_sums(plus, minus) < 0;
        }
        if (!better) continue;
        if (lo[static_cast<size_t>(v)] == kInf) touched.push_back(v);
        lo[static_cast<size_t>(v)] = clo, hi[static_cast<size_t>(v)] = chi, parent[static_cast<size_t>(v)] = h;
        heap.push_back({clo, v});
        std::push_heap(heap.begin(), heap.end(), greater);
      }
    }
  }

  // Beyond the radius the tree only has to span: breadth first from what it
  // holds (a tree that misses a vertex would let a loop round it pass for
  // noncontractible).
  void extend(Index x) {
    const HalfedgeMesh& m = g.m;
    for (size_t i = 0; i < touched.size(); ++i) {
      const Index u = touched[i];
      for (Index k = g.out_start[static_cast<size_t>(u)]; k < g.out_start[static_cast<size_t>(u) + 1]; ++k) {
        const Index h = g.out_he[static_cast<size_t>(k)];
        const Index v = m.tip(h);
        if (v == x || parent[static_cast<size_t>(v)] != mesh::kNone) continue;
        parent[static_cast<size_t>(v)] = h;
        touched.push_back(v);
      }
    }
  }

  bool in_tree(Index e) const {
    const Index h = HalfedgeMesh::halfedge(e);
    return parent[static_cast<size_t>(g.m.tip(h))] == h || parent[static_cast<size_t>(g.m.origin(h))] == HalfedgeMesh::twin(h);
  }

  // R*: the 2-core of the dual graph of the edges not in T (faces of degree
  // one peeled off repeatedly; the holes are never peeled: a loop round one
  // is not contractible).
  void reduce(int c) {
    const HalfedgeMesh& m = g.m;
    const std::vector<Index>& faces = g.comp_faces[static_cast<size_t>(c)];
    for (Index f : faces) deg[static_cast<size_t>(f)] = 0, node_alive[static_cast<size_t>(f)] = 1;
    for (Index e : g.comp_edges[static_cast<size_t>(c)]) {
      const bool dual = !in_tree(e);
      in_core[static_cast<size_t>(e)] = dual;
      if (!dual) continue;
      ++deg[static_cast<size_t>(g.node_of(2 * e))];
      ++deg[static_cast<size_t>(g.node_of(2 * e + 1))];
    }
    peel_queue.clear();
    for (Index f : faces)
      if (deg[static_cast<size_t>(f)] == 1) peel_queue.push_back(f);
    peel([&](Index node) { return node < m.num_faces(); });
  }

  // Peels the queued faces of degree one off the dual graph of the edges
  // with in_core set, and every face that falls to degree one after them,
  // among the nodes `peelable` allows (clearing in_core on the edges taken).
  template <class Peelable>
  void peel(Peelable&& peelable) {
    const HalfedgeMesh& m = g.m;
    while (!peel_queue.empty()) {
      const Index f = peel_queue.back();
      peel_queue.pop_back();
      if (!node_alive[static_cast<size_t>(f)] || deg[static_cast<size_t>(f)] != 1) continue;
      node_alive[static_cast<size_t>(f)] = 0;
      Index h = m.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = m.next(h)) {
        const Index e = HalfedgeMesh::edge(h);
        if (!in_core[static_cast<size_t>(e)]) continue;
        in_core[static_cast<size_t>(e)] = 0;
        --deg[static_cast<size_t>(f)];
        const Index other = g.node_of(HalfedgeMesh::twin(h));
        if (!peelable(other)) break;
        if (--deg[static_cast<size_t>(other)] == 1) peel_queue.push_back(other);
        break;
      }
    }
  }

  // Bridges of R* (Tarjan's low points, iteratively; parallel edges and
  // loops are no bridges).
  void find_bridges(int c) {
    const HalfedgeMesh& m = g.m;
    for (Index e : g.comp_edges[static_cast<size_t>(c)]) bridge[static_cast<size_t>(e)] = 0;
    for (Index f : g.comp_faces[static_cast<size_t>(c)]) disc[static_cast<size_t>(f)] = -1;
    for (Index hole : g.comp_holes[static_cast<size_t>(c)]) disc[static_cast<size_t>(m.num_faces() + hole)] = -1;
    int clock = 0;
    // (a frame: the node, the edge it was entered by, its next halfedge in Graph::node_out)
    std::vector<Frame>& stack = frames_;
    auto start = [&](Index node, Index via) {
      disc[static_cast<size_t>(node)] = low[static_cast<size_t>(node)] = clock++;
      stack.push_back({node, via, g.node_start[static_cast<size_t>(node)]});
    };
    auto visit = [&](Index r) {
      if (disc[static_cast<size_t>(r)] >= 0) return;
      start(r, mesh::kNone);
      while (!stack.empty()) {
        Frame& fr = stack.back();
        if (fr.i < g.node_start[static_cast<size_t>(fr.node) + 1]) {
          const Index h = g.node_out[static_cast<size_t>(fr.i++)], e = HalfedgeMesh::edge(h);
          if (!in_core[static_cast<size_t>(e)] || e == fr.via) continue;
          const Index to = g.node_of(HalfedgeMesh::twin(h));
          if (disc[static_cast<size_t>(to)] >= 0)
            low[static_cast<size_t>(fr.node)] = (std::min)(low[static_cast<size_t>(fr.node)], disc[static_cast<size_t>(to)]);
          else
            start(to, e);
          continue;
        }
        const Index node = fr.node, via = fr.via;
        stack.pop_back();
        if (stack.empty()) break;
        const Index up_node = stack.back().node;
        low[static_cast<size_t>(up_node)] = (std::min)(low[static_cast<size_t>(up_node)], low[static_cast<size_t>(node)]);
        if (low[static_cast<size_t>(node)] > disc[static_cast<size_t>(up_node)]) bridge[static_cast<size_t>(via)] = 1;
      }
    };
    for (Index f : g.comp_faces[static_cast<size_t>(c)])
      if (node_alive[static_cast<size_t>(f)]) visit(f);
    for (Index hole : g.comp_holes[static_cast<size_t>(c)]) visit(m.num_faces() + hole);
  }

  // The simple cycle of loop(T, e): the tree paths from u and v to their
  // lowest common ancestor w and e, as a walk from w.
  std::vector<Index> cycle_of(Index e) {
    const HalfedgeMesh& m = g.m;
    const Index u = m.origin(2 * e), v = m.tip(2 * e);
    std::vector<Index> pu, pv;  // halfedges root → u, root → v
    for (Index h = parent[static_cast<size_t>(u)]; h != mesh::kNone; h = parent[static_cast<size_t>(m.origin(h))]) pu.push_back(h);
    for (Index h = parent[static_cast<size_t>(v)]; h != mesh::kNone; h = parent[static_cast<size_t>(m.origin(h))]) pv.push_back(h);
    std::reverse(pu.begin(), pu.end()), std::reverse(pv.begin(), pv.end());
    size_t k = 0;
    while (k < pu.size() && k < pv.size() && pu[k] == pv[k]) ++k;
    std::vector<Index> w(pu.begin() + static_cast<std::ptrdiff_t>(k), pu.end());
    w.push_back(2 * e);
    for (size_t i = pv.size(); i-- > k;) w.push_back(HalfedgeMesh::twin(pv[i]));
    return w;
  }

  // The class mod 2 of the tree path x → v (its potential), made on first use.
  const std::uint64_t* potential(Index v) {
    const size_t W = g.words;
    if (pot_stamp[static_cast<size_t>(v)] == stamp) return &pot[static_cast<size_t>(v) * W];
    chain.clear();
    for (Index w = v; pot_stamp[static_cast<size_t>(w)] != stamp; w = g.m.origin(parent[static_cast<size_t>(w)])) {
      chain.push_back(w);
      if (parent[static_cast<size_t>(w)] == mesh::kNone) break;
    }
    for (size_t i = chain.size(); i-- > 0;) {
      const Index w = chain[i], h = parent[static_cast<size_t>(w)];
      std::uint64_t* out = &pot[static_cast<size_t>(w) * W];
      if (h == mesh::kNone) {
        std::fill(out, out + W, 0);
      } else {
        const std::uint64_t* up_pot = &pot[static_cast<size_t>(g.m.origin(h)) * W];
        const std::uint64_t* eb = &g.edge_bits[static_cast<size_t>(HalfedgeMesh::edge(h)) * W];
        for (size_t k = 0; k < W; ++k) out[k] = up_pot[k] ^ eb[k];
      }
      pot_stamp[static_cast<size_t>(w)] = stamp;
    }
    return &pot[static_cast<size_t>(v) * W];
  }
  // loop(T, e) is null mod 2 with the holes capped: separating.
  bool loop_separating(Index e) {
    const size_t W = g.words;
    scratch.resize(W);
    const std::uint64_t *a = potential(g.m.origin(2 * e)), *b = potential(g.m.tip(2 * e)), *c = &g.edge_bits[static_cast<size_t>(e) * W];
    for (size_t k = 0; k < W; ++k) scratch[k] = a[k] ^ b[k] ^ c[k];
    return g.topo.null_mod2_capped(scratch.data());
  }

  // Faces peeled off by the dual 2-core of the ball alone: the faces at
  // expanded vertices, every edge not in the ball's tree counted (an edge
  // the spanning tree may take later only lowers a degree), the faces
  // beyond never peeled. What it peels the whole tree's R* peels too, so a
  // loop through a peeled face is contractible.
  void peel_ball() {
    const HalfedgeMesh& m = g.m;
    ball_faces.clear();
    for (Index u : touched) {
      if (!expanded[static_cast<size_t>(u)]) continue;
      for (Index k = g.out_start[static_cast<size_t>(u)]; k < g.out_start[static_cast<size_t>(u) + 1]; ++k) {
        const Index h = g.out_he[static_cast<size_t>(k)];
        if (m.is_boundary(h)) continue;
        const Index f = m.face(h);
        if (face_stamp[static_cast<size_t>(f)] == stamp) continue;
        face_stamp[static_cast<size_t>(f)] = stamp;
        ball_faces.push_back(f);
      }
    }
    auto known_tree = [&](Index h) {
      return parent[static_cast<size_t>(m.tip(h))] == h || parent[static_cast<size_t>(m.origin(h))] == HalfedgeMesh::twin(h);
    };
    for (Index f : ball_faces) {
      Index h = m.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = m.next(h)) in_core[static_cast<size_t>(HalfedgeMesh::edge(h))] = !known_tree(h);
    }
    peel_queue.clear();
    for (Index f : ball_faces) {
      int d = 0;
      Index h = m.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = m.next(h)) d += in_core[static_cast<size_t>(HalfedgeMesh::edge(h))] ? 1 : 0;
      deg[static_cast<size_t>(f)] = d;
      node_alive[static_cast<size_t>(f)] = 1;
      if (d == 1) peel_queue.push_back(f);
    }
    // (the holes and the faces beyond the ball are never peeled)
    peel([&](Index node) { return node < m.num_faces() && face_stamp[static_cast<size_t>(node)] == stamp; });
  }
  bool peeled(Index e) const {
    const HalfedgeMesh& m = g.m;
    for (Index h : {2 * e, 2 * e + 1}) {
      if (m.is_boundary(h)) continue;
      const Index f = m.face(h);
      if (face_stamp[static_cast<size_t>(f)] == stamp && !node_alive[static_cast<size_t>(f)]) return true;
    }
    return false;
  }

  // Whether loop(T, e) is of the kind: mod 2 classes decide nonseparating;
  // noncontractible is decided by the ball's peeling (contractible), a
  // nonzero class (noncontractible), or else the whole tree's R* (made once
  // per basepoint, on demand).
  bool of_kind(Index x, Index e, bool& whole_made) {
    if (kind == Nontrivial::kNonseparating) return !loop_separating(e);
    if (whole_made) return in_core[static_cast<size_t>(e)] != 0;
    if (peeled(e)) return false;
    if (!loop_separating(e)) return true;
    if (!whole_made) {
      extend(x);
      reduce(g.vcomp[static_cast<size_t>(x)]);
      whole_made = true;
    }
    return in_core[static_cast<size_t>(e)] != 0;
  }

  Candidate at(Index x, double radius, double best_hi) {
    const HalfedgeMesh& m = g.m;
    ++stamp;
    grow(x, radius);
    bool whole_made = false;
    if (!std::isfinite(radius)) {  // every tree whole: the cut graph's classification (the brute force)
      extend(x);
      reduce(g.vcomp[static_cast<size_t>(x)]);
      if (kind == Nontrivial::kNonseparating) find_bridges(g.vcomp[static_cast<size_t>(x)]);
      whole_made = true;
    } else {
      peel_ball();
    }
    // The candidates: edges not in the tree between expanded vertices, by σ.
    cands.clear();
    for (Index u : touched) {
      if (!expanded[static_cast<size_t>(u)]) continue;
      for (Index k = g.out_start[static_cast<size_t>(u)]; k < g.out_start[static_cast<size_t>(u) + 1]; ++k) {
        const Index h = g.out_he[static_cast<size_t>(k)];
        if (h & 1) continue;  // each edge once, from its halfedge 2e
        const Index v = m.tip(h), e = HalfedgeMesh::edge(h);
        if (!expanded[static_cast<size_t>(v)] || parent[static_cast<size_t>(v)] == h ||
            parent[static_cast<size_t>(u)] == HalfedgeMesh::twin(h))
          continue;
        const Sum sigma = add(add(Sum{lo[static_cast<size_t>(u)], hi[static_cast<size_t>(u)]},
                                  Sum{g.len_lo[static_cast<size_t>(e)], g.len_hi[static_cast<size_t>(e)]}),
                              Sum{lo[static_cast<size_t>(v)], hi[static_cast<size_t>(v)]});
        if (sigma.lo > best_hi) continue;
        cands.push_back({sigma.lo, sigma.hi, e});
      }
    }
    std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.lo < b.lo || (a.lo == b.lo && a.e < b.e); });
    Index best = mesh::kNone;
    double blo = kInf, bhi = kInf;
    for (const Cand& cd : cands) {
      if (best != mesh::kNone && cd.lo > bhi) break;  // no later one can be shorter
      const Index e = cd.e;
      bool ok;
      if (whole_made && !std::isfinite(radius))
        ok = in_core[static_cast<size_t>(e)] && !(kind == Nontrivial::kNonseparating && bridge[static_cast<size_t>(e)]);
      else
        ok = of_kind(x, e, whole_made);
      if (!ok) continue;
      bool better = best == mesh::kNone || cd.hi < blo;
      if (!better && cd.lo == cd.hi && blo == bhi)
        better = cd.lo == blo && e < best;  // exact points: equal, or ordered above
      else if (!better && cd.lo <= bhi) {
        plus.clear(), minus.clear();
        path_edges(m.origin(2 * e), plus), path_edges(m.tip(2 * e), plus), plus.push_back(e);
        path_edges(m.origin(2 * best), minus), path_edges(m.tip(2 * best), minus), minus.push_back(best);
        const int sg = compare_sums(plus, minus);
        better = sg < 0 || (sg == 0 && e < best);
      }
      if (better) best = e, blo = cd.lo, bhi = cd.hi;
    }
    Candidate out;
    if (best == mesh::kNone) return out;
    out.found = true;
    out.basepoint = x;
    out.edge = best;
    out.walk = cycle_of(best);
    out.lo = 0, out.hi = 0;
    for (Index h : out.walk) {
      const Index e = HalfedgeMesh::edge(h);
      const Sum t = add(Sum{out.lo, out.hi}, Sum{g.len_lo[static_cast<size_t>(e)], g.len_hi[static_cast<size_t>(e)]});
      out.lo = t.lo, out.hi = t.hi;
    }
    return out;
  }
};

// Exact length of a walk (under g_exact).
Expr walk_length(Graph& g, const std::vector<Index>& walk) {
  Expr sum(0);
  for (Index h : walk) sum += g.exact_length(HalfedgeMesh::edge(h));
  return sum;
}

// a better than b: shorter (exactly), then the lower basepoint.
bool better(Graph& g, const Candidate& a, const Candidate& b, std::size_t& exact_comparisons) {
  if (!a.found) return false;
  if (!b.found) return true;
  if (a.hi < b.lo) return true;
  if (b.hi < a.lo) return false;
  if (a.lo == a.hi && b.lo == b.hi) return a.lo < b.lo || (a.lo == b.lo && a.basepoint < b.basepoint);  // exact points
  std::vector<Index> ea, eb;
  for (Index h : a.walk) ea.push_back(HalfedgeMesh::edge(h));
  for (Index h : b.walk) eb.push_back(HalfedgeMesh::edge(h));
  const int s = g.compare_sums(ea, eb, exact_comparisons);
  return s < 0 || (s == 0 && a.basepoint < b.basepoint);
}

}  // namespace

GraphCycle shortest_graph_cycle(const geometry::Surface& s, Nontrivial kind, const GraphCycleOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const HalfedgeMesh& m = s.mesh();
  if (m.num_edges() == 0) throw UnsupportedSurface("the surface has no edges");
  Graph g(s, opt.unweighted);
  std::vector<Index> basepoints = opt.basepoints;
  if (basepoints.empty())
    for (Index v = 0; v < m.num_vertices(); ++v) basepoints.push_back(v);
  for (Index v : basepoints) SYSTOLE_CHECK_ARGUMENT(v >= 0 && v < m.num_vertices(), "basepoint " + std::to_string(v) + " out of range");
  // (isolated vertices lie on no cycle)
  basepoints.erase(std::remove_if(basepoints.begin(), basepoints.end(), [&](Index v) { return m.vertex_halfedge(v) == mesh::kNone; }),
                   basepoints.end());
  if (basepoints.empty()) {
    GraphCycle none;
    return none;
  }
  const int threads = (std::max)(1, opt.threads);
  std::vector<Search> searches;
  for (int t = 0; t < threads; ++t) searches.emplace_back(g, kind);
  Candidate best;
  std::size_t exact_comparisons = 0, done = 0;
  // Blocks of basepoints: within a block every search prunes at half the
  // best length of the blocks before it, so the answer (and every tie)
  // is the same for any number of threads.
  const size_t block = 64 * static_cast<size_t>(threads);
  for (size_t start = 0; start < basepoints.size();) {
    const size_t end = start == 0 ? 1 : (std::min)(basepoints.size(), start + block);  // the first alone: an early bound
    const double radius = opt.prune && best.found ? best.hi / 2 : kInf;
    const double best_hi = opt.prune && best.found ? best.hi : kInf;
    std::vector<Candidate> found(end - start);
    auto work = [&](int t) {
      for (size_t i = start + static_cast<size_t>(t); i < end; i += static_cast<size_t>(threads))
        found[i - start] = searches[static_cast<size_t>(t)].at(basepoints[i], radius, best_hi);
    };
    if (threads == 1 || end - start == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t)
        pool.emplace_back([&work, t] {
          work(t);
          std::lock_guard<std::mutex> lock(g_exact);
          exact::release_thread_memory();
        });
      for (auto& th : pool) th.join();
    }
    for (Candidate& c : found)
      if (better(g, c, best, exact_comparisons)) best = std::move(c);
    done = end;
    start = end;
    if (opt.progress) opt.progress(done, basepoints.size(), best.found ? 0.5 * (best.lo + best.hi) : kInf);
  }
  GraphCycle out;
  out.stats.basepoints = basepoints.size();
  for (const Search& sr : searches) out.stats.vertices_reached += sr.reached, exact_comparisons += sr.exact_comparisons;
  out.stats.exact_comparisons = exact_comparisons;
  if (best.found) {
    out.found = true;
    out.halfedges = best.walk;
    out.basepoint = best.basepoint;
    out.closing_edge = best.edge;
    // (a nonseparating answer is so by construction; a noncontractible one may separate)
    out.separating = kind == Nontrivial::kNoncontractible && g.topo.separating(best.walk);
    std::lock_guard<std::mutex> lock(g_exact);
    out.length = walk_length(g, best.walk);
    const exact::Enclosure e = exact::enclose(out.length, 64);
    out.length_lower = e.lo, out.length_upper = e.hi;
    out.length_value = out.length.to_double();
  }
  {
    std::lock_guard<std::mutex> lock(g_exact);
    g.length.clear();  // (expressions dropped under the lock)
  }
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace systole::topology
