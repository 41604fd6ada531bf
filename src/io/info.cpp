#include "systole/io/info.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geometry/angles.hpp"

namespace systole::io {

namespace {
std::string list(const std::vector<Index>& v, size_t limit = 20) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < limit; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > limit) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}

constexpr double kDeg = 180.0 / M_PI;

// Certified degrees: widen by one ulp each way for the conversion.
void to_degrees(const exact::Enclosure& a, double out[2]) {
  out[0] = std::nextafter(a.lo * kDeg, -1e300);
  out[1] = std::nextafter(a.hi * kDeg, 1e300);
}

GeometryReport geometry_of(const geometry::Surface& s) {
  GeometryReport g;
  const auto& m = s.mesh();
  g.area = s.total_area().decimal(12);
  // Corner angles from double intervals (exact where those do not bound a
  // corner): two expressions per corner cost far more than the intervals.
  const std::vector<exact::Enclosure> corners = geometry::corner_angles(s);
  bool first = true;
  for (Index f = 0; f < m.num_faces(); ++f) {
    Index h = m.face_halfedge(f);
    if (std::isnan(corners[static_cast<size_t>(h)].lo)) {  // zero area, decided exactly
      // Its corners are flat: 0, 0 and 180 degrees (collinear corners).
      g.degenerate_faces.push_back(f);
      if (first || g.min_corner_deg[0] > 0) g.min_corner_deg[0] = g.min_corner_deg[1] = 0;
      if (first || g.max_corner_deg[1] < 180) g.max_corner_deg[0] = g.max_corner_deg[1] = 180;
      first = false;
      continue;
    }
    for (int k = 0; k < 3; ++k, h = m.next(h)) {
      double d[2];
      to_degrees(corners[static_cast<size_t>(h)], d);
      if (first || d[0] < g.min_corner_deg[0]) g.min_corner_deg[0] = d[0], g.min_corner_deg[1] = d[1];
      if (first || d[1] > g.max_corner_deg[1]) g.max_corner_deg[0] = d[0], g.max_corner_deg[1] = d[1];
      first = false;
    }
  }
  if (!g.degenerate_faces.empty()) return g;  // angles at a zero-area face are undefined
  double lo = 0, hi = 0;
  const std::vector<geometry::Curvature> curvature = geometry::classify_vertices(s);
  const std::vector<exact::Enclosure> cones = geometry::cone_angles(s, corners);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.vertex_halfedge(v) == mesh::kNone) continue;
    const exact::Enclosure& a = cones[static_cast<size_t>(v)];
    if (g.min_cone_vertex == mesh::kNone || a.mid() < lo) lo = a.mid(), g.min_cone_vertex = v;
    if (g.max_cone_vertex == mesh::kNone || a.mid() > hi) hi = a.mid(), g.max_cone_vertex = v;
    switch (curvature[static_cast<size_t>(v)]) {
      case geometry::Curvature::kFlat: ++g.flat_vertices; break;
      case geometry::Curvature::kPositive: ++g.convex_vertices; break;
      case geometry::Curvature::kNegative: ++g.saddle_vertices; break;
    }
  }
  if (g.min_cone_vertex != mesh::kNone) {
    g.min_cone_over_pi = geometry::cone_angle_over_pi(s, g.min_cone_vertex, 10);
    g.max_cone_over_pi = geometry::cone_angle_over_pi(s, g.max_cone_vertex, 10);
  }
  return g;
}
}  // namespace

InfoReport info(const Input& in) {
  exact::reset_decision_counters();
  InfoReport r;
  r.path = in.path;
  r.warnings = in.warnings;
  if (in.kind == Input::Kind::kMesh) {
    r.kind = "mesh";
    r.input_polygons = static_cast<Index>(in.mesh.polygons.size());
    mesh::SoupReport s = mesh::analyze_soup(in.soup);
    r.vertices = in.soup.num_vertices;
    r.edges = s.edges;
    r.faces = static_cast<Index>(in.soup.triangles.size());
    r.components = s.components;
    r.orientable = s.orientable;
    r.manifold = s.manifold();
    r.problems = s.problems();
    r.isolated_vertices = s.isolated_vertices;
    r.reoriented_faces = static_cast<Index>(s.reoriented_faces.size());
    std::map<std::array<std::string, 3>, std::vector<Index>> same;
    for (size_t v = 0; v < in.mesh.positions.size(); ++v) {
      const auto& p = in.mesh.positions[v];
      same[{p[0].get_str(), p[1].get_str(), p[2].get_str()}].push_back(static_cast<Index>(v));
    }
    for (auto& [k, group] : same)
      if (group.size() > 1) r.duplicate_vertices.push_back(group);
  } else {
    r.kind = "intrinsic";
    const IntrinsicData& d = in.intrinsic;
    r.input_polygons = static_cast<Index>(d.triangles.size());
    r.faces = static_cast<Index>(d.triangles.size());
    r.edges = d.num_edges;
    std::vector<std::array<Index, 3>> faces = d.triangles;
    mesh::GluingReport g = mesh::analyze_gluing(d.num_edges, faces, true);
    r.orientable = g.orientable;
    r.reoriented_faces = static_cast<Index>(g.reoriented_faces.size());
    if (!g.orientable) r.problems.push_back("nonorientable gluing: the triangles cannot be oriented consistently");
  }
  for (auto& c : r.components) {
    r.euler += c.euler;
    r.boundary_loops += c.boundary_loops;
  }
  try {
    geometry::Surface s = to_surface(in);
    const auto& m = s.mesh();
    if (in.kind == Input::Kind::kIntrinsic) {
      // Topology from the glued complex (vertices are classes of corners).
      r.vertices = m.num_vertices();
      r.components = mesh::components(m);
      r.euler = 0;
      r.boundary_loops = 0;
      for (auto& c : r.components) r.euler += c.euler, r.boundary_loops += c.boundary_loops;
    }
    r.geometry = geometry_of(s);
  } catch (const UnsupportedSurface& e) {
    // Manifoldness and orientability are reported apart: a Möbius strip is a
    // manifold with boundary that the geodesic layers do not take.
    r.geometry_skipped = e.what();
    const auto hint = r.geometry_skipped.find(" (run `systole info`");  // this is that report
    if (hint != std::string::npos) r.geometry_skipped.erase(hint);
    if (in.kind == Input::Kind::kIntrinsic && r.problems.empty()) r.problems.push_back(r.geometry_skipped);
    if (in.kind == Input::Kind::kIntrinsic && r.orientable) r.manifold = false;
  }
  if (r.geometry && !r.geometry->degenerate_faces.empty()) r.problems.push_back("zero-area faces: " + list(r.geometry->degenerate_faces));
  auto& c = exact::decision_counters();
  r.decisions = c.total();
  r.escalated = c.escalated();
  r.probabilistic = c.probabilistic();
  return r;
}

std::string info_text(const InfoReport& r) {
  std::ostringstream o;
  o << r.path << " (" << r.kind << ")\n";
  o << "  vertices " << r.vertices << ", edges " << r.edges << ", faces " << r.faces;
  if (r.kind == "mesh" && r.input_polygons != r.faces) o << " (from " << r.input_polygons << " polygons)";
  o << "\n  components " << r.components.size() << ", boundary loops " << r.boundary_loops << ", Euler characteristic " << r.euler << "\n";
  for (size_t i = 0; i < r.components.size(); ++i) {
    const auto& c = r.components[i];
    o << "  component " << i << ": V " << c.vertices << " E " << c.edges << " F " << c.faces << ", chi " << c.euler << ", boundary loops "
      << c.boundary_loops << ", ";
    if (!c.manifold)
      o << "nonmanifold (genus undefined)\n";
    else
      o << (c.orientable ? "orientable, genus " : "nonorientable, genus ") << c.genus << "\n";
  }
  o << "  orientable: " << (r.orientable ? "yes" : "no") << ", manifold: " << (r.manifold ? "yes" : "no") << "\n";
  if (r.reoriented_faces) o << "  faces with inconsistent orientation (would be flipped): " << r.reoriented_faces << "\n";
  for (auto& p : r.problems) o << "  PROBLEM: " << p << "\n";
  if (!r.isolated_vertices.empty())
    o << "  " << r.isolated_vertices.size() << (r.isolated_vertices.size() == 1 ? " isolated vertex: " : " isolated vertices: ")
      << list(r.isolated_vertices) << "\n";
  if (!r.duplicate_vertices.empty()) {
    o << "  duplicate vertices (equal coordinates): " << r.duplicate_vertices.size() << " groups, e.g. ";
    o << list(r.duplicate_vertices[0]) << "\n";
  }
  for (auto& w : r.warnings) o << "  warning: " << w << "\n";
  if (r.geometry) {
    const auto& g = *r.geometry;
    o << "  area " << g.area << "\n";
    o << "  corner angles (degrees): min in [" << g.min_corner_deg[0] << ", " << g.min_corner_deg[1] << "], max in [" << g.max_corner_deg[0]
      << ", " << g.max_corner_deg[1] << "]\n";
    if (g.min_cone_vertex != mesh::kNone)
      o << "  cone angles / pi: min " << g.min_cone_over_pi << " (vertex " << g.min_cone_vertex << "), max " << g.max_cone_over_pi
        << " (vertex " << g.max_cone_vertex << ")\n"
        << "  vertices (exact): flat " << g.flat_vertices << ", convex " << g.convex_vertices << ", saddle " << g.saddle_vertices << "\n";
  } else if (!r.geometry_skipped.empty()) {
    o << "  geometry not computed: " << r.geometry_skipped << "\n";
  }
  o << "  exact decisions: " << r.decisions << " (" << r.escalated << " beyond double intervals, " << r.probabilistic
    << " probabilistic)\n";
  return o.str();
}

std::string info_json(const InfoReport& r) {
  nlohmann::ordered_json j;
  j["path"] = r.path;
  j["kind"] = r.kind;
  j["vertices"] = r.vertices;
  j["edges"] = r.edges;
  j["faces"] = r.faces;
  j["input_polygons"] = r.input_polygons;
  j["euler_characteristic"] = r.euler;
  j["boundary_loops"] = r.boundary_loops;
  j["orientable"] = r.orientable;
  j["manifold"] = r.manifold;
  auto comps = nlohmann::ordered_json::array();
  for (auto& c : r.components) {
    nlohmann::ordered_json cj;
    cj["vertices"] = c.vertices;
    cj["edges"] = c.edges;
    cj["faces"] = c.faces;
    cj["euler_characteristic"] = c.euler;
    cj["boundary_loops"] = c.boundary_loops;
    cj["orientable"] = c.orientable;
    cj["manifold"] = c.manifold;
    if (c.manifold)
      cj["genus"] = c.genus;
    else
      cj["genus"] = nullptr;
    comps.push_back(cj);
  }
  j["components"] = comps;
  // The genus of the whole surface: the sum over its components (each
  // orientable, or each nonorientable); null when a component has none.
  j["genus"] = nullptr;
  if (std::all_of(r.components.begin(), r.components.end(),
                  [&](const auto& c) { return c.manifold && c.orientable == r.components[0].orientable; }) &&
      !r.components.empty()) {
    long total = 0;
    for (auto& c : r.components) total += c.genus;
    j["genus"] = total;
  }
  j["problems"] = r.problems;
  j["isolated_vertices"] = r.isolated_vertices;
  j["duplicate_vertices"] = r.duplicate_vertices;
  j["reoriented_faces"] = r.reoriented_faces;
  j["warnings"] = r.warnings;
  if (r.geometry) {
    const auto& g = *r.geometry;
    nlohmann::ordered_json gj;
    gj["area"] = g.area;
    gj["degenerate_faces"] = g.degenerate_faces;
    gj["min_corner_angle_degrees"] = {g.min_corner_deg[0], g.min_corner_deg[1]};
    gj["max_corner_angle_degrees"] = {g.max_corner_deg[0], g.max_corner_deg[1]};
    if (g.min_cone_vertex != mesh::kNone) {
      gj["min_cone_angle_over_pi"] = {{"value", g.min_cone_over_pi}, {"vertex", g.min_cone_vertex}};
      gj["max_cone_angle_over_pi"] = {{"value", g.max_cone_over_pi}, {"vertex", g.max_cone_vertex}};
    }
    gj["flat_vertices"] = g.flat_vertices;
    gj["convex_vertices"] = g.convex_vertices;
    gj["saddle_vertices"] = g.saddle_vertices;
    j["geometry"] = gj;
  } else {
    j["geometry"] = nullptr;
    j["geometry_skipped"] = r.geometry_skipped;
  }
  j["exact"] = {{"decisions", r.decisions}, {"escalated", r.escalated}, {"probabilistic", r.probabilistic}};
  return j.dump(2) + "\n";
}

}  // namespace systole::io
