// The validation report behind `systole info`: topology (per component),
// every structural problem with element ids, and certified geometry. It
// never refuses an input that parses; it reports.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "systole/io/input.hpp"

namespace systole::io {

struct GeometryReport {
  std::string area;                   // certified digits
  double min_corner_deg[2] = {0, 0};  // certified enclosure, degrees
  double max_corner_deg[2] = {0, 0};
  std::string min_cone_over_pi, max_cone_over_pi;  // certified digits, units of π
  Index min_cone_vertex = mesh::kNone, max_cone_vertex = mesh::kNone;
  long flat_vertices = 0, convex_vertices = 0, saddle_vertices = 0;  // exact
  std::vector<Index> degenerate_faces;                               // zero area, exact
};

struct InfoReport {
  std::string path;
  std::string kind;  // "mesh" or "intrinsic"
  std::vector<std::string> warnings;
  Index input_polygons = 0;
  Index vertices = 0, edges = 0, faces = 0;
  long euler = 0;
  Index boundary_loops = 0;
  std::vector<mesh::ComponentTopology> components;
  bool orientable = true, manifold = true;
  std::vector<std::string> problems;
  std::vector<Index> isolated_vertices;
  std::vector<std::vector<Index>> duplicate_vertices;  // groups with equal exact coordinates
  Index reoriented_faces = 0;
  std::optional<GeometryReport> geometry;  // when the input is a manifold
  std::string geometry_skipped;            // why not
  std::uint64_t decisions = 0, escalated = 0, probabilistic = 0;
};

InfoReport info(const Input& in);
std::string info_text(const InfoReport& r);
std::string info_json(const InfoReport& r);

}  // namespace systole::io
