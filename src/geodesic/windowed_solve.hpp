// The windows of an exact solve, for searches that need more than distances
// (internal): the cut-locus search of the cycle layer pairs windows that
// enter one face from different images of the source.
//
// A solve in exact mode keeps the record of every window; this class runs
// one, logs every window as it is propagated into a face (after the list
// rules, so the logged windows include every one that carries a shortest
// path into that face) and answers, per window, its exact values, its
// origin and the path through it to a point.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "systole/exact/expr.hpp"
#include "systole/geodesic/distance.hpp"

namespace systole::geodesic::detail {
struct FilteredNum;
}

namespace systole::geodesic::engine {

template <class N>
class Engine;

/// One window as it entered the face of its halfedge.
struct FaceWindow {
  mesh::Index halfedge;
  std::int32_t record;  // the engine's window record (ancestry, replay)
};

/// A window's geometry in the frame of its halfedge h: origin(h) at (0, 0),
/// tip(h) at (|h|², 0), the face of h above the axis (y > 0), the frame
/// scaled by |h|. Its image (the unfolded origin) is (x, y) with y < 0; its
/// interval is [p0, p1]·|h|² on the axis; sigma is the distance of the image.
struct ExactWindow {
  Expr x, y, p0, p1, sigma;
};

class WindowedSolve {
 public:
  /// Runs an exact solve of the whole front, up to the radius if one is
  /// given (Options::mode is ignored; the window budget applies).
  WindowedSolve(const GeodesicSolver& solver, const std::vector<SurfacePoint>& sources, const Options& opt = {});
  ~WindowedSolve();
  WindowedSolve(const WindowedSolve&) = delete;
  WindowedSolve& operator=(const WindowedSolve&) = delete;

  const std::vector<FaceWindow>& windows() const { return log_; }
  ExactWindow exact_window(std::int32_t record);
  /// Where the window's straight part starts: a pseudo-source vertex (>= 0)
  /// or source -1 - i.
  std::int32_t origin(std::int32_t record) const;
  /// The path through the window to the point (qx, qy) of its halfedge's
  /// frame, with its exact length.
  Path path_to(std::int32_t record, const Expr& qx, const Expr& qy);
  /// The vertex's exact distance (it must be reached) and shortest path.
  /// Edge walks homotopic (ends fixed) to the path through the window up
  /// to origin(its halfedge), and to the vertex's shortest path (both from
  /// the source vertex): what the topology toolkit classifies.
  std::vector<mesh::Index> walk_to_window(std::int32_t record);
  std::vector<mesh::Index> walk_to_vertex(mesh::Index v);
  /// A point of frame(h) in the frame of g, a halfedge of the same face;
  /// the apex of h's face and |h|² in frame(h).
  void to_sibling_frame(mesh::Index h, mesh::Index g, const Expr& x, const Expr& y, Expr& X, Expr& Y);
  void apex(mesh::Index h, Expr& cx, Expr& cy);
  Expr squared_length(mesh::Index h);
  bool reached(mesh::Index v) const;
  Expr vertex_distance(mesh::Index v);
  Path vertex_path(mesh::Index v);
  const Stats& stats() const { return stats_; }

 private:
  Stats stats_;
  std::vector<FaceWindow> log_;
  std::unique_ptr<Engine<detail::FilteredNum>> engine_;
};

}  // namespace systole::geodesic::engine
