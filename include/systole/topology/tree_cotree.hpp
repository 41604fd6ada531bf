// Tree-cotree decompositions (Eppstein 2003): a spanning tree T of the edge
// graph, a spanning tree C* of the dual graph on the edges not in T, and the
// leftover edges L, 2g + b − 1 per component of genus g with b boundary
// loops (b ≥ 1; 2g when closed). The loops of T through the edges of L
// generate the fundamental group and form a basis of the first homology
// (lecture notes, "Tree-cotree structures").
//
// Surfaces here are orientable (a halfedge mesh is). Boundary edges have
// only one face, so they are never in the cotree: they are in T or in L.
#pragma once

#include <vector>

#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::topology {

using mesh::HalfedgeMesh;
using mesh::Index;

struct TreeCotree {
  enum Part : char { kTree, kCotree, kLeftover };
  std::vector<Part> part;  // by edge
  /// By vertex: the halfedge from its parent to it (mesh::kNone at a root,
  /// one root per component, and at isolated vertices).
  std::vector<Index> parent;
  /// By face: the halfedge of the face whose edge joins it to its parent
  /// face in C* (mesh::kNone at a dual root).
  std::vector<Index> dual_parent;
  /// Faces in an order where every face comes after its dual parent.
  std::vector<Index> dual_order;
  /// The leftover edges, in increasing id; letter k of a word is leftover[k].
  std::vector<Index> leftover;
  /// By edge: its index in `leftover`, or -1.
  std::vector<int> letter;
};

/// T given by parent halfedges (by vertex, as in TreeCotree::parent; it
/// must span every component), or a breadth-first tree from the lowest
/// vertex of each component when `parent` is null. C* is a breadth-first
/// dual tree, or, with `dual_weights` (by edge), a maximum spanning tree for
/// those weights (the greedy tree-cotree of Erickson & Whittlesey 2005 when
/// they are the lengths of the edges' loops).
TreeCotree tree_cotree(const HalfedgeMesh& m, const std::vector<Index>* parent = nullptr,
                       const std::vector<double>* dual_weights = nullptr);

}  // namespace systole::topology
