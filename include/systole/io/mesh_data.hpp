// What the readers produce, before any validation beyond parsing: exact
// vertex coordinates and polygons as written (mesh formats), or labelled
// triangles with exact lengths (the intrinsic format).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "systole/exact/expr.hpp"
#include "systole/geometry/surface.hpp"
#include "systole/mesh/soup_analysis.hpp"

namespace systole::io {

using geometry::Point3;
using mesh::Index;

struct MeshData {
  std::string path;
  std::vector<Point3> positions;
  std::vector<std::vector<Index>> polygons;
  std::vector<long> polygon_lines;            // line (text) or element index + 1 (binary), per polygon
  std::vector<std::vector<Index>> polylines;  // OBJ `l` statements
  std::vector<std::string> warnings;
};

struct IntrinsicData {
  std::string path;
  std::string name;
  Index num_edges = 0;
  std::vector<std::array<Index, 3>> triangles;           // signed labels: e or ~e = -e-1
  std::vector<exact::Expr> squared_lengths;              // one per edge label
  std::vector<std::array<std::string, 3>> corner_names;  // optional, per triangle
};

/// Mesh formats, chosen by extension (.off .obj .ply .stl, case-insensitive).
MeshData read_mesh(const std::string& path);
MeshData read_off(const std::string& text, const std::string& path);
MeshData read_obj(const std::string& text, const std::string& path);
MeshData read_ply(const std::string& bytes, const std::string& path);
MeshData read_stl(const std::string& bytes, const std::string& path);
/// The intrinsic JSON format (README, "Intrinsic surfaces").
IntrinsicData read_intrinsic(const std::string& path);
IntrinsicData parse_intrinsic(const std::string& text, const std::string& path);

/// Whole file as bytes; throws IoError naming the file.
std::string read_file(const std::string& path);

/// Triangulates polygons: triangles stay, planar polygons are ear-clipped
/// with exact predicates, nonplanar ones are fanned from their first vertex
/// (a warning says how many). Throws InvalidInput naming the line of a
/// planar polygon that is self-intersecting.
mesh::TriangleSoup triangulate(const MeshData& m, std::vector<std::string>* warnings);

}  // namespace systole::io
