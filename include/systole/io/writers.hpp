// Writers. Every write is atomic: the output goes to a temporary file in the
// same folder, which is renamed over the target only when complete, so a
// failed run never leaves a half-written file.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "systole/io/mesh_data.hpp"

namespace systole::io {

/// Writes `content` to `path` atomically (through a symlink: its target is
/// replaced). Throws IoError naming the file. For several outputs of one
/// command that must appear together, see io::OutputFiles.
void write_file_atomic(const std::string& path, const std::string& content);

struct MeshOutput {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<Index, 3>> triangles;
  /// Per-vertex scalar properties (PLY only), name -> one value per vertex.
  std::vector<std::pair<std::string, std::vector<double>>> vertex_scalars;
  /// Polylines as position lists (OBJ `l`; ignored by OFF and PLY).
  std::vector<std::vector<std::array<double, 3>>> polylines;
};

/// Format by extension: .off, .obj, .ply (binary little-endian). Text
/// formats print the shortest decimal that reads back as the same double.
void write_mesh(const std::string& path, const MeshOutput& m);
/// The bytes write_mesh would write (format by the extension of `path`).
std::string mesh_bytes(const std::string& path, const MeshOutput& m);

/// Exact positions rounded to nearest doubles.
MeshOutput mesh_output(const MeshData& m, const mesh::TriangleSoup& soup);
/// An embedded surface's positions (rounded) and triangles (face order).
MeshOutput mesh_output(const geometry::Surface& s);

/// The intrinsic JSON format (exact squared lengths as expressions).
std::string intrinsic_json(const IntrinsicData& d);
void write_intrinsic(const std::string& path, const IntrinsicData& d);

}  // namespace systole::io
