// Pictures: a small software renderer (orthographic view, z-buffer, flat
// Lambert shading) that writes PNG through stb_image_write, for people who
// would rather look than read (`systole delaunay --png`, `systole distance
// --png`). Display only: nothing here decides anything.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::io {

struct RenderScene {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<mesh::Index, 3>> triangles;
  /// Optional per-vertex scalar shown as colours (blue → red); +inf is grey.
  std::vector<double> vertex_scalar;
  /// Curves drawn over the surface (dark red), e.g. traced intrinsic edges.
  std::vector<std::vector<std::array<double, 3>>> polylines;
};

struct RenderOptions {
  int width = 1200, height = 900;
  double azimuth_degrees = 35, elevation_degrees = 25;
};

/// Renders and writes the PNG atomically. Throws IoError naming the file.
void write_png(const std::string& path, const RenderScene& scene, const RenderOptions& opt = {});
/// The PNG file's bytes, for io::OutputFiles.
std::string png_bytes(const RenderScene& scene, const RenderOptions& opt = {});

}  // namespace systole::io
