// Corner angles, cone angles and curvature, certified (DESIGN.md: geometry/).
//
// Angles are transcendental, so they are reported as certified enclosures;
// but the questions algorithms ask — is this vertex flat, a saddle, convex?
// is this sum of angles at most π? — are decided exactly: the product of the
// complex numbers (b²+c²-a²) + i·√h over the corners at a vertex has argument
// equal to the cone angle, so "angle sum = 2πk" is "the product is a
// positive real", an exact sign test on field elements.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "systole/exact/real_functions.hpp"
#include "systole/geometry/surface.hpp"

namespace systole::geometry {

// Angles are certified enclosures (exact::Enclosure) in radians.
/// Angle at the corner where halfedge h starts (between h and prev(h)).
exact::Enclosure corner_angle(const Surface& s, Index h);
/// Sum of corner angles at v.
exact::Enclosure cone_angle(const Surface& s, Index v);
/// corner_angle of every corner, by halfedge (boundary halfedges: {0, 0};
/// corners of zero-area faces, where the angle is undefined: NaN), for
/// reports over a whole surface: enclosed from double intervals of the
/// squared lengths (width about 2e-12) where they bound the corner, else as
/// corner_angle. No expression is built for the common case.
std::vector<exact::Enclosure> corner_angles(const Surface& s);
/// The smallest corner angle, certified: [least lower bound, least upper
/// bound] over corner_angles (0 when a face has zero area; +inf without faces).
exact::Enclosure smallest_corner_angle(const Surface& s, const std::vector<exact::Enclosure>& corners);
/// An enclosure in degrees, widened for the conversion.
std::array<double, 2> degrees(const exact::Enclosure& a);
/// Degrees for people: "45" when the whole enclosure rounds to those 6
/// significant digits, else "[lo, hi]", each rounded outward.
std::string degrees_text(const exact::Enclosure& a);
/// cone_angle of every vertex from corner_angles (certified sums).
std::vector<exact::Enclosure> cone_angles(const Surface& s, const std::vector<exact::Enclosure>& corners);

enum class Curvature { kFlat, kPositive, kNegative };
/// Exact classification of the cone angle at v against 2π (interior) or π
/// (boundary): kFlat when equal, kPositive when smaller (convex vertex),
/// kNegative when larger (saddle).
Curvature classify_vertex(const Surface& s, Index v);
/// classify_vertex for every vertex, sharing the per-face work (an isolated
/// vertex's empty star turns by 0: kPositive).
std::vector<Curvature> classify_vertices(const Surface& s);

/// k if the cone angle at v is exactly kπ (decided exactly), else nullopt.
std::optional<long> cone_angle_in_pi(const Surface& s, Index v);

/// Certified digits of an angle sum, e.g. for reports: the cone angle at v
/// divided by π, to `digits` correct digits.
std::string cone_angle_over_pi(const Surface& s, Index v, int digits);

}  // namespace systole::geometry
