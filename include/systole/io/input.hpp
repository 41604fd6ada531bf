// Reading any supported input and turning it into a Surface.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "systole/geometry/surface.hpp"
#include "systole/io/mesh_data.hpp"
#include "systole/mesh/gluing.hpp"

namespace systole::io {

/// Anything systole reads: a mesh (positions + polygons, triangulated into a
/// soup) or an intrinsic gluing with exact lengths. Nothing structural is
/// checked yet, so `systole info` can report problems instead of refusing.
struct Input {
  enum class Kind { kMesh, kIntrinsic };
  Kind kind = Kind::kMesh;
  std::string path;
  MeshData mesh;
  mesh::TriangleSoup soup;
  IntrinsicData intrinsic;
  std::vector<std::string> warnings;
};

/// Reads a file, format by extension: .off .obj .ply .stl (meshes), .json
/// (intrinsic); a prefix names the format of any other name
/// ("off:/dev/stdin"). Throws InvalidInput / IoError naming file and line.
Input read_input(const std::string& spec);

/// A FILE argument as (format, path): "off:/dev/stdin" -> ("off",
/// "/dev/stdin"); "a.PLY" -> ("ply", "a.PLY").
std::pair<std::string, std::string> split_format(const std::string& spec);
Input input_from_mesh(MeshData m);
Input input_from_intrinsic(IntrinsicData d);

/// The surface of an input; faces are reoriented consistently when possible.
/// Throws UnsupportedSurface (listing the problems) unless the input is an
/// orientable 2-manifold, possibly with boundary.
geometry::Surface to_surface(const Input& in);

/// read_input + to_surface.
geometry::Surface load_surface(const std::string& path);

/// Lower-case extension without the dot ("off"), or "" if none.
std::string extension(const std::string& path);

}  // namespace systole::io
