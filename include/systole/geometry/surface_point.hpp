// The one location type of systole: a vertex, a point on an edge, or a point
// in a face, with exact rational parameters (DESIGN.md, Conventions).
#pragma once
#include <array>
#include <string>

#include "systole/geometry/surface.hpp"

namespace systole::geometry {

struct SurfacePoint {
  enum class Kind { kVertex, kEdge, kFace };
  Kind kind = Kind::kVertex;
  Index element = 0;  // vertex, edge or face id
  /// Edge: position t ∈ [0,1] from origin(2e) to tip(2e).
  Rational t;
  /// Face: barycentric coordinates w.r.t. face_vertices(f) (corner order of
  /// face_halfedge(f)), non-negative, summing to 1.
  std::array<Rational, 3> bary;

  static SurfacePoint vertex(Index v);
  static SurfacePoint on_edge(Index e, const Rational& t);
  static SurfacePoint in_face(Index f, const std::array<Rational, 3>& b);

  /// "v:12", "e:7:1/2", "f:3:1/3,1/3,1/3" (the CLI syntax).
  std::string to_string() const;
};

/// Parses the CLI syntax above; throws InvalidInput with the reason.
SurfacePoint parse_surface_point(const std::string& spec);

/// Throws InvalidInput if the point does not lie on the surface (id out of
/// range, t outside [0,1], barycentrics negative or not summing to one).
void validate(const SurfacePoint& p, const Surface& s);

/// The same point given by its lowest-dimensional element: a face point
/// with two zero barycentrics is that vertex, with one zero a point of that
/// edge; an edge point at t = 0 or 1 is that vertex. (Geodesic sources and
/// queries are canonical: a point source exactly at a vertex must send
/// windows into every face around it, not just into the face it was given
/// in.) Validates p first.
SurfacePoint canonical(const SurfacePoint& p, const Surface& s);

/// Exact 3D position on an embedded surface.
Point3 position(const SurfacePoint& p, const Surface& s);

}  // namespace systole::geometry
