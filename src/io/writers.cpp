#include "systole/io/writers.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "systole/errors.hpp"
#include "systole/io/input.hpp"

namespace systole::io {

namespace {
std::string num(double d) {
  return exact::double_text(d);
}

void put_le(std::string& out, const void* p, size_t n) {
  out.append(static_cast<const char*>(p), n);
}
}  // namespace

std::string mesh_bytes(const std::string& path, const MeshOutput& m) {
  std::string ext = extension(path);
  std::ostringstream o;
  if (ext == "off") {
    o << "OFF\n" << m.positions.size() << " " << m.triangles.size() << " 0\n";
    for (auto& p : m.positions) o << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
    for (auto& t : m.triangles) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    return o.str();
  } else if (ext == "obj") {
    o << "# written by systole\n";
    for (auto& p : m.positions) o << "v " << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
    for (auto& t : m.triangles) o << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
    size_t base = m.positions.size();
    for (auto& line : m.polylines) {
      for (auto& p : line) o << "v " << num(p[0]) << " " << num(p[1]) << " " << num(p[2]) << "\n";
      o << "l";
      for (size_t i = 0; i < line.size(); ++i) o << " " << base + i + 1;
      o << "\n";
      base += line.size();
    }
    return o.str();
  } else if (ext == "ply") {
    for (auto& [name, values] : m.vertex_scalars)
      if (values.size() != m.positions.size())
        throw InvalidInput("PLY property \"" + name + "\" has " + std::to_string(values.size()) + " values for " +
                           std::to_string(m.positions.size()) + " vertices");
    o << "ply\nformat binary_little_endian 1.0\ncomment written by systole\nelement vertex " << m.positions.size()
      << "\nproperty double x\nproperty double y\nproperty double z\n";
    for (auto& [name, values] : m.vertex_scalars) o << "property double " << name << "\n";
    o << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    std::string out = o.str();
    for (size_t v = 0; v < m.positions.size(); ++v) {
      put_le(out, m.positions[v].data(), 24);
      for (auto& [name, values] : m.vertex_scalars) put_le(out, &values[v], 8);
    }
    for (auto& t : m.triangles) {
      unsigned char n = 3;
      put_le(out, &n, 1);
      for (Index i : t) put_le(out, &i, 4);
    }
    return out;
  }
  throw UsageError(path + ": cannot write format \"." + ext + "\" (use .off, .obj or .ply)");
}

void write_mesh(const std::string& path, const MeshOutput& m) {
  write_file_atomic(path, mesh_bytes(path, m));
}

MeshOutput mesh_output(const MeshData& m, const mesh::TriangleSoup& soup) {
  MeshOutput out;
  for (auto& p : m.positions) out.positions.push_back({exact::to_double(p[0]), exact::to_double(p[1]), exact::to_double(p[2])});
  out.triangles = soup.triangles;
  for (auto& line : m.polylines) {
    std::vector<std::array<double, 3>> pl;
    for (Index v : line) pl.push_back(out.positions[static_cast<size_t>(v)]);
    out.polylines.push_back(pl);
  }
  return out;
}

MeshOutput mesh_output(const geometry::Surface& s) {
  MeshOutput out;
  for (auto& p : s.positions()) out.positions.push_back({exact::to_double(p[0]), exact::to_double(p[1]), exact::to_double(p[2])});
  for (Index f = 0; f < s.mesh().num_faces(); ++f) out.triangles.push_back(s.mesh().face_vertices(f));
  return out;
}

std::string intrinsic_json(const IntrinsicData& d) {
  nlohmann::ordered_json j;
  j["format"] = "systole-intrinsic";
  if (!d.name.empty()) j["name"] = d.name;
  auto tris = nlohmann::ordered_json::array();
  for (auto& t : d.triangles) {
    auto row = nlohmann::ordered_json::array();
    for (Index l : t) {
      std::string label = l >= 0 ? "" : "~";  // appended: GCC 12 warns falsely (-Wrestrict) on "~" + string
      label += std::to_string(l >= 0 ? l : -l - 1);
      row.push_back(label);
    }
    tris.push_back(row);
  }
  j["triangles"] = tris;
  auto sq = nlohmann::ordered_json::array();
  for (auto& e : d.squared_lengths) sq.push_back(e.to_string());
  j["squared_lengths"] = sq;
  if (!d.corner_names.empty()) j["vertex_names"] = d.corner_names;
  return j.dump(1) + "\n";
}

void write_intrinsic(const std::string& path, const IntrinsicData& d) {
  write_file_atomic(path, intrinsic_json(d));
}

}  // namespace systole::io
