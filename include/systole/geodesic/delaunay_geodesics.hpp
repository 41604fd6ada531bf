// Geodesics computed on the intrinsic Delaunay triangulation (iDT) of a
// surface: same metric, hence the same distances, but well-shaped triangles
// (fewer windows on meshes with skinny faces). Paths found on the iDT are
// traced back onto the input through the normal coordinates
// (intrinsic/tracing.hpp), so they are always reported on the input.
#pragma once
#include <memory>

#include "systole/geodesic/distance.hpp"
#include "systole/intrinsic/delaunay.hpp"

namespace systole::geodesic {

class DelaunayGeodesics {
 public:
  /// Flips a copy of the connectivity of `input` to its iDT (input must
  /// outlive this object).
  explicit DelaunayGeodesics(const Surface& input);
  ~DelaunayGeodesics();

  const intrinsic::IntrinsicTriangulation& triangulation() const { return *t_; }
  const intrinsic::DelaunayStats& delaunay_stats() const { return stats_; }
  /// The iDT as a surface (vertex ids are the input's).
  const Surface& intrinsic_surface() const { return *is_; }

  /// Like vertex_distances on the input. Sources, targets and query points
  /// must be vertices (InvalidInput otherwise: points inside input faces
  /// are not located on the iDT). Paths are traced back onto the input:
  /// their edge points are input edges with exact parameters.
  DistanceField solve(const std::vector<SurfacePoint>& sources, const Options& opt = {}) const;

 private:
  const Surface& input_;
  std::unique_ptr<intrinsic::IntrinsicTriangulation> t_;
  intrinsic::DelaunayStats stats_;
  std::unique_ptr<Surface> is_;
  std::unique_ptr<GeodesicSolver> solver_;
};

/// One query on the iDT: DelaunayGeodesics(s).solve(sources, opt), as
/// vertex_distances is for GeodesicSolver.
DistanceField delaunay_vertex_distances(const Surface& s, const std::vector<SurfacePoint>& sources, const Options& opt = {});

}  // namespace systole::geodesic
