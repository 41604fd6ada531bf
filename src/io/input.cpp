#include "systole/io/input.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"

namespace systole::io {

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path + ": cannot open file for reading");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw IoError(path + ": read error");
  return ss.str();
}

std::string extension(const std::string& path) {
  auto slash = path.find_last_of('/');
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

namespace {
bool known_format(const std::string& f) {
  return f == "off" || f == "obj" || f == "ply" || f == "stl" || f == "json";
}

// Editors on some systems start text files with a UTF-8 byte order mark.
void strip_byte_order_mark(std::string& text) {
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
}

std::string unknown_format(const std::string& path, const std::string& ext, const char* accepted) {
  const std::string what = ext.empty() ? "has no extension" : "has the unknown extension \"." + ext + "\"";
  return path + ": " + what + "; systole reads " + accepted + " files (name the format with a prefix for other names, e.g. off:" + path +
         ")";
}
}  // namespace

std::pair<std::string, std::string> split_format(const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon != std::string::npos && colon >= 3 && colon <= 4) {
    std::string f = spec.substr(0, colon);
    std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (known_format(f)) return {f, spec.substr(colon + 1)};
  }
  return {extension(spec), spec};
}

MeshData read_mesh(const std::string& spec) {
  const auto [ext, path] = split_format(spec);
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    throw InvalidInput(unknown_format(path, ext, ".off, .obj, .ply or .stl mesh"));
  std::string bytes = read_file(path);
  if (ext != "stl") strip_byte_order_mark(bytes);  // (a binary STL's header is 80 arbitrary bytes)
  if (ext == "off") return read_off(bytes, path);
  if (ext == "obj") return read_obj(bytes, path);
  if (ext == "ply") return read_ply(bytes, path);
  return read_stl(bytes, path);
}

Input input_from_mesh(MeshData m) {
  Input in;
  in.kind = Input::Kind::kMesh;
  in.path = m.path;
  in.warnings = m.warnings;
  in.soup = triangulate(m, &in.warnings);
  in.mesh = std::move(m);
  return in;
}

Input input_from_intrinsic(IntrinsicData d) {
  Input in;
  in.kind = Input::Kind::kIntrinsic;
  in.path = d.path;
  in.intrinsic = std::move(d);
  return in;
}

Input read_input(const std::string& spec) {
  const auto [ext, path] = split_format(spec);
  if (ext == "json") {
    std::string text = read_file(path);
    strip_byte_order_mark(text);
    return input_from_intrinsic(parse_intrinsic(text, path));
  }
  if (ext == "off" || ext == "obj" || ext == "ply" || ext == "stl") return input_from_mesh(read_mesh(spec));
  throw InvalidInput(unknown_format(path, ext, ".off, .obj, .ply, .stl (meshes) or .json (intrinsic)"));
}

geometry::Surface to_surface(const Input& in) {
  const std::string what = in.path.empty() ? std::string("input") : in.path;
  if (in.kind == Input::Kind::kMesh) {
    mesh::HalfedgeMesh m = mesh::require_manifold(in.soup, what);
    geometry::Surface s(std::move(m), in.mesh.positions);
    s.name = what;
    return s;
  }
  std::vector<std::array<Index, 3>> faces = in.intrinsic.triangles;
  mesh::GluingReport g = mesh::analyze_gluing(in.intrinsic.num_edges, faces, true);
  if (!g.orientable) throw UnsupportedSurface(what + ": the gluing is not orientable (e.g. a Moebius strip)");
  mesh::HalfedgeMesh m;
  try {
    m = mesh::HalfedgeMesh::from_gluing(in.intrinsic.num_edges, faces);
  } catch (const InvalidInput& e) {
    throw UnsupportedSurface(what + ": " + e.what());
  }
  geometry::Surface s;
  // Squared lengths written as sums over square roots that are rational
  // ((1292·√3)² + 5473²) are made rational: predicates on rational lengths
  // are decided in Q, and flips of such lengths stay rational.
  std::vector<exact::Expr> squared = in.intrinsic.squared_lengths;
  for (exact::Expr& x : squared)
    if (!x.is_rational())
      if (const std::optional<exact::Rational> q = exact::as_rational(x)) x = exact::Expr(*q);
  try {
    s = geometry::Surface(std::move(m), std::move(squared));
  } catch (const UnsupportedSurface&) {
    throw;
  } catch (const InvalidInput& e) {
    throw InvalidInput(what + ": " + e.what());
  }
  s.name = in.intrinsic.name.empty() ? what : in.intrinsic.name;
  // Corner names → vertex names; glued corners must agree.
  if (!in.intrinsic.corner_names.empty()) {
    std::vector<bool> reversed(faces.size(), false);
    for (Index f : g.reoriented_faces) reversed[static_cast<size_t>(f)] = true;
    const auto& hm = s.mesh();
    s.vertex_names.assign(static_cast<size_t>(hm.num_vertices()), "");
    for (Index f = 0; f < hm.num_faces(); ++f) {
      auto names = in.intrinsic.corner_names[static_cast<size_t>(f)];
      if (reversed[static_cast<size_t>(f)]) std::swap(names[1], names[2]);
      Index h = hm.face_halfedge(f);
      for (int k = 0; k < 3; ++k, h = hm.next(h)) {
        std::string& slot = s.vertex_names[static_cast<size_t>(hm.origin(h))];
        if (slot.empty())
          slot = names[static_cast<size_t>(k)];
        else if (slot != names[static_cast<size_t>(k)])
          throw InvalidInput(what + ": vertex_names[" + std::to_string(f) + "] names corner " + std::to_string(k) + " \"" +
                             names[static_cast<size_t>(k)] + "\" but the gluing identifies it with \"" + slot + "\"");
      }
    }
    for (size_t a = 0; a < s.vertex_names.size(); ++a)
      for (size_t b = a + 1; b < s.vertex_names.size(); ++b)
        if (s.vertex_names[a] == s.vertex_names[b])
          throw InvalidInput(what + ": vertex name \"" + s.vertex_names[a] + "\" is given to two different vertices");
  }
  return s;
}

geometry::Surface load_surface(const std::string& path) {
  return to_surface(read_input(path));
}

}  // namespace systole::io
