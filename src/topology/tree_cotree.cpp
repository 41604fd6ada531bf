// Tree-cotree decompositions (topology/tree_cotree.hpp).
#include "systole/topology/tree_cotree.hpp"

#include <algorithm>
#include <numeric>

#include "systole/errors.hpp"

namespace systole::topology {

namespace {

std::vector<Index> breadth_first_tree(const HalfedgeMesh& m) {
  std::vector<Index> parent(static_cast<size_t>(m.num_vertices()), mesh::kNone);
  std::vector<char> seen(static_cast<size_t>(m.num_vertices()), 0);
  std::vector<Index> queue, out;
  for (Index r = 0; r < m.num_vertices(); ++r) {
    if (seen[static_cast<size_t>(r)] || m.vertex_halfedge(r) == mesh::kNone) continue;
    seen[static_cast<size_t>(r)] = 1;
    queue.assign(1, r);
    for (size_t i = 0; i < queue.size(); ++i) {
      m.outgoing(queue[i], out);
      for (Index h : out) {
        const Index t = m.tip(h);
        if (seen[static_cast<size_t>(t)]) continue;
        seen[static_cast<size_t>(t)] = 1;
        parent[static_cast<size_t>(t)] = h;
        queue.push_back(t);
      }
    }
  }
  return parent;
}

struct DisjointSets {
  std::vector<Index> up;
  explicit DisjointSets(Index n) : up(static_cast<size_t>(n)) { std::iota(up.begin(), up.end(), Index(0)); }
  Index find(Index x) {
    while (up[static_cast<size_t>(x)] != x) x = up[static_cast<size_t>(x)] = up[static_cast<size_t>(up[static_cast<size_t>(x)])];
    return x;
  }
  bool join(Index a, Index b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    up[static_cast<size_t>(a)] = b;
    return true;
  }
};

}  // namespace

TreeCotree tree_cotree(const HalfedgeMesh& m, const std::vector<Index>* given, const std::vector<double>* weights) {
  const size_t V = static_cast<size_t>(m.num_vertices()), E = static_cast<size_t>(m.num_edges()), F = static_cast<size_t>(m.num_faces());
  TreeCotree tc;
  tc.parent = given ? *given : breadth_first_tree(m);
  SYSTOLE_CHECK_ARGUMENT(tc.parent.size() == V,
                         "tree: " + std::to_string(tc.parent.size()) + " parents for " + std::to_string(V) + " vertices");
  SYSTOLE_CHECK_ARGUMENT(!weights || weights->size() == E,
                         "dual weights: " + std::to_string(weights ? weights->size() : 0) + " for " + std::to_string(E) + " edges");
  tc.part.assign(E, TreeCotree::kLeftover);
  // T must be a spanning forest: its edges join distinct trees, one per component.
  DisjointSets forest(m.num_vertices()), components(m.num_vertices());
  for (Index e = 0; e < m.num_edges(); ++e) components.join(m.origin(2 * e), m.tip(2 * e));
  for (size_t v = 0; v < V; ++v) {
    const Index h = tc.parent[v];
    if (h == mesh::kNone) continue;
    SYSTOLE_CHECK_ARGUMENT(h >= 0 && h < m.num_halfedges() && m.tip(h) == static_cast<Index>(v),
                           "tree: the parent halfedge of vertex " + std::to_string(v) + " does not end there");
    SYSTOLE_CHECK_ARGUMENT(forest.join(m.origin(h), m.tip(h)), "tree: the parent halfedges close a cycle at vertex " + std::to_string(v));
    tc.part[static_cast<size_t>(HalfedgeMesh::edge(h))] = TreeCotree::kTree;
  }
  for (Index v = 0; v < m.num_vertices(); ++v)
    SYSTOLE_CHECK_ARGUMENT(forest.find(v) == forest.find(components.find(v)),
                           "tree: vertex " + std::to_string(v) + " is not joined to its component's root");
  // The dual graph: a node per face, and per component with boundary one
  // node for the outside (all its boundary loops); an edge per edge not in T
  // (a boundary edge joins its face to the outside). A spanning tree of it
  // is C*: then the faces collapse through their cotree edges onto T ∪ L,
  // so the group is free on L when there is boundary (Erickson & Whittlesey
  // 2005), and the faces glue along C* into one disk when there is none.
  std::vector<Index> outside(V, mesh::kNone);  // by component representative
  Index nodes = m.num_faces();
  for (Index h = 0; h < m.num_halfedges(); ++h)
    if (m.is_boundary(h)) {
      const Index c = components.find(m.origin(h));
      if (outside[static_cast<size_t>(c)] == mesh::kNone) outside[static_cast<size_t>(c)] = nodes++;
    }
  // each dual edge as the halfedge on its face side (the first face's, for interior edges)
  auto far_node = [&](Index h) {  // the node across h from face(h)
    const Index t = HalfedgeMesh::twin(h);
    return m.is_boundary(t) ? outside[static_cast<size_t>(components.find(m.origin(t)))] : m.face(t);
  };
  std::vector<Index> dual;
  for (Index e = 0; e < m.num_edges(); ++e)
    if (tc.part[static_cast<size_t>(e)] != TreeCotree::kTree) dual.push_back(m.is_boundary(2 * e) ? 2 * e + 1 : 2 * e);
  if (weights)  // Kruskal, heaviest first (ties by edge id)
    std::stable_sort(dual.begin(), dual.end(), [&](Index a, Index b) {
      return (*weights)[static_cast<size_t>(HalfedgeMesh::edge(a))] > (*weights)[static_cast<size_t>(HalfedgeMesh::edge(b))];
    });
  DisjointSets sets(nodes);
  std::vector<std::vector<Index>> adjacent(static_cast<size_t>(nodes));  // halfedges out of each node's side
  for (Index h : dual) {
    const Index a = m.face(h), b = far_node(h);
    if (weights && !sets.join(a, b)) continue;
    adjacent[static_cast<size_t>(a)].push_back(h);
    adjacent[static_cast<size_t>(b)].push_back(HalfedgeMesh::twin(h));
  }
  // Orient the forest breadth first, from the outside where there is one
  // (without weights, choosing the tree as it goes).
  tc.dual_parent.assign(F, mesh::kNone);
  std::vector<char> seen(static_cast<size_t>(nodes), 0);
  tc.dual_order.reserve(F);
  std::vector<Index> roots;
  for (Index r = m.num_faces(); r < nodes; ++r) roots.push_back(r);
  for (Index r = 0; r < m.num_faces(); ++r) roots.push_back(r);
  std::vector<Index> queue;
  for (Index r : roots) {
    if (seen[static_cast<size_t>(r)]) continue;
    seen[static_cast<size_t>(r)] = 1;
    queue.assign(1, r);
    if (r < m.num_faces()) tc.dual_order.push_back(r);
    for (size_t i = 0; i < queue.size(); ++i) {
      for (Index h : adjacent[static_cast<size_t>(queue[i])]) {
        const Index t = HalfedgeMesh::twin(h);  // on the far side, in face(t) unless t is a boundary halfedge
        const Index g = m.is_boundary(t) ? mesh::kNone : m.face(t);
        if (g == mesh::kNone || seen[static_cast<size_t>(g)]) continue;
        seen[static_cast<size_t>(g)] = 1;
        tc.dual_parent[static_cast<size_t>(g)] = t;
        tc.part[static_cast<size_t>(HalfedgeMesh::edge(t))] = TreeCotree::kCotree;
        tc.dual_order.push_back(g);
        queue.push_back(g);
      }
    }
  }
  tc.letter.assign(E, -1);
  for (Index e = 0; e < m.num_edges(); ++e)
    if (tc.part[static_cast<size_t>(e)] == TreeCotree::kLeftover) {
      tc.letter[static_cast<size_t>(e)] = static_cast<int>(tc.leftover.size());
      tc.leftover.push_back(e);
    }
  return tc;
}

}  // namespace systole::topology
