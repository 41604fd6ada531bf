// Surfaces and closed walks for the topology tests (tests/topology/).
#pragma once
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "geodesic_cases.hpp"
#include "systole/topology/curve_topology.hpp"

namespace systole::test::topology_cases {
using geodesic_cases::surf;
using mesh::HalfedgeMesh;
using mesh::Index;

// The loop of the tree through leftover edge e, as a closed walk: the tree
// path from the root to origin(2e), the edge, the tree path back.
inline std::vector<Index> tree_loop(const HalfedgeMesh& m, const topology::TreeCotree& tc, Index e) {
  auto up = [&](Index v) {  // halfedges root → v
    std::vector<Index> p;
    for (Index h = tc.parent[static_cast<size_t>(v)]; h != mesh::kNone; h = tc.parent[static_cast<size_t>(m.origin(h))]) p.push_back(h);
    std::reverse(p.begin(), p.end());
    return p;
  };
  std::vector<Index> w = up(m.origin(2 * e));
  w.push_back(2 * e);
  std::vector<Index> back = up(m.tip(2 * e));
  for (size_t i = back.size(); i-- > 0;) w.push_back(HalfedgeMesh::twin(back[i]));
  return w;
}

inline std::vector<Index> reversed(const std::vector<Index>& w) {
  std::vector<Index> r;
  for (size_t i = w.size(); i-- > 0;) r.push_back(HalfedgeMesh::twin(w[i]));
  return r;
}

inline std::vector<Index> joined(std::vector<Index> a, const std::vector<Index>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The same closed walk (up to homotopy) after `pushes` random moves: a step
// pushed across one of its faces (h → twin(prev h), twin(next h)), or a
// step back and forth inserted.
inline std::vector<Index> homotoped(const HalfedgeMesh& m, std::vector<Index> w, int pushes, std::mt19937& rng) {
  std::vector<Index> out;
  for (int k = 0; k < pushes; ++k) {
    const size_t i = std::uniform_int_distribution<size_t>(0, w.size() - 1)(rng);
    const Index h = w[i];
    if (rng() % 3 != 0) {
      const Index g = rng() % 2 ? h : HalfedgeMesh::twin(h);  // the face on either side
      if (m.is_boundary(g)) continue;
      // crossing the face of g: h = twin(prev g), twin(next g) (g = h), or its reverse (g = twin h)
      std::vector<Index> by = {HalfedgeMesh::twin(m.prev(g)), HalfedgeMesh::twin(m.next(g))};
      if (g != h) by = reversed(by);
      w.erase(w.begin() + static_cast<std::ptrdiff_t>(i));
      w.insert(w.begin() + static_cast<std::ptrdiff_t>(i), by.begin(), by.end());
    } else {
      std::vector<Index> out_of;
      m.outgoing(m.tip(h), out_of);
      const Index d = out_of[rng() % out_of.size()];
      w.insert(w.begin() + static_cast<std::ptrdiff_t>(i) + 1, {d, HalfedgeMesh::twin(d)});
    }
  }
  return w;
}

// The loop round vertex v through its neighbours (v interior): the far
// sides of its faces, each ring step the next of an outgoing halfedge.
inline std::vector<Index> link_of(const HalfedgeMesh& m, Index v) {
  std::vector<Index> w;
  for (Index h : m.outgoing(v)) w.push_back(m.next(h));
  return w;
}

}  // namespace systole::test::topology_cases
