// The intrinsic surface format (JSON; documented in the README):
//   { "triangles": [[0, 1, 2], ["~0", "~1", "~2"]],
//     "lengths": ["1", "sqrt(2)", "1/3"]          (or "squared_lengths")
//     "vertex_names": [["a","b","c"], ...]        (optional, per corner)
//     "name": "..." }                             (optional)
// Labels: e ≥ 0 for edge e in its own direction, "~e" (or the integer -e-1,
// flipper/curver's convention) for its reverse. Lengths are exact
// expressions (strings) or JSON integers.
#include <nlohmann/json.hpp>

#include "parse_util.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/io/mesh_data.hpp"

namespace systole::io {

namespace {
// The JSON library's messages quote the offending token whole.
std::string cut(const std::string& message) {
  return message.size() <= 200 ? message : message.substr(0, 160) + "... (cut)";
}
}  // namespace
using detail::fail;
using nlohmann::json;

namespace {
Index parse_label(const json& j, const std::string& path, const std::string& where) {
  if (j.is_number_integer()) {
    long long v = j.get<long long>();
    if (v > 100000000LL || v < -100000001LL) fail(path, 0, where + ": edge label out of range");
    return static_cast<Index>(v);
  }
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    bool rev = !s.empty() && s[0] == '~';
    std::string digits = rev ? s.substr(1) : s;
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      fail(path, 0, where + ": \"" + s + "\" is not an edge label (use e or ~e)");
    Index e = static_cast<Index>(std::stol(digits));
    return rev ? -e - 1 : e;
  }
  fail(path, 0, where + ": an edge label must be an integer or a string like \"~3\"");
}

exact::Expr parse_length(const json& j, const std::string& path, const std::string& where) {
  if (j.is_number_integer()) return exact::Expr(static_cast<long>(j.get<long long>()));
  if (j.is_number()) fail(path, 0, where + ": write non-integer lengths as strings (\"0.1\", \"sqrt(2)\") so they stay exact");
  if (!j.is_string()) fail(path, 0, where + ": a length must be a string expression or an integer");
  try {
    return exact::parse_expr(j.get<std::string>());
  } catch (const InvalidInput& e) {
    fail(path, 0, where + ": " + e.what());
  }
}
}  // namespace

IntrinsicData parse_intrinsic(const std::string& text, const std::string& path) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // Turn the byte offset into a line number.
    long line = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    fail(path, line, "invalid JSON: " + cut(e.what()));
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    fail(path, 0, "invalid JSON: " + cut(e.what()));
  }
  if (!doc.is_object()) fail(path, 0, "expected a JSON object with \"triangles\" and \"lengths\"");
  IntrinsicData d;
  d.path = path;
  if (doc.contains("name") && doc["name"].is_string()) d.name = doc["name"].get<std::string>();
  if (!doc.contains("triangles") || !doc["triangles"].is_array() || doc["triangles"].empty())
    fail(path, 0, "\"triangles\" must be a non-empty array of label triples");
  const json& tris = doc["triangles"];
  for (size_t f = 0; f < tris.size(); ++f) {
    std::string where = "triangles[" + std::to_string(f) + "]";
    if (!tris[f].is_array() || tris[f].size() != 3) fail(path, 0, where + " must be a triple of edge labels");
    std::array<Index, 3> t{};
    for (size_t k = 0; k < 3; ++k) t[k] = parse_label(tris[f][k], path, where + "[" + std::to_string(k) + "]");
    d.triangles.push_back(t);
  }
  bool has_len = doc.contains("lengths"), has_sq = doc.contains("squared_lengths");
  if (has_len == has_sq) fail(path, 0, "give exactly one of \"lengths\" and \"squared_lengths\"");
  const char* key = has_len ? "lengths" : "squared_lengths";
  const json& lens = doc[key];
  if (!lens.is_array()) fail(path, 0, std::string("\"") + key + "\" must be an array indexed by edge label");
  d.num_edges = static_cast<Index>(lens.size());
  for (size_t e = 0; e < lens.size(); ++e) {
    std::string where = std::string(key) + "[" + std::to_string(e) + "]";
    exact::Expr v = parse_length(lens[e], path, where);
    if (exact::sign(v) <= 0) fail(path, 0, where + ": length must be positive");
    d.squared_lengths.push_back(has_len ? v * v : v);
  }
  // Each label must be used once (boundary) or twice (glued).
  std::vector<int> uses(static_cast<size_t>(d.num_edges), 0);
  for (size_t f = 0; f < d.triangles.size(); ++f)
    for (Index l : d.triangles[f]) {
      Index e = l >= 0 ? l : -l - 1;
      if (e >= d.num_edges)
        fail(path, 0,
             "triangles[" + std::to_string(f) + "] uses edge " + std::to_string(e) + " but only " + std::to_string(d.num_edges) +
                 " lengths are given");
      if (++uses[static_cast<size_t>(e)] > 2)
        fail(path, 0, "edge " + std::to_string(e) + " is used by more than two triangle sides (triangles[" + std::to_string(f) + "])");
    }
  for (Index e = 0; e < d.num_edges; ++e)
    if (uses[static_cast<size_t>(e)] == 0) fail(path, 0, "edge " + std::to_string(e) + " has a length but no triangle uses it");
  if (doc.contains("vertex_names")) {
    const json& vn = doc["vertex_names"];
    if (!vn.is_array() || vn.size() != d.triangles.size())
      fail(path, 0, "\"vertex_names\" must give three corner names for every triangle");
    for (size_t f = 0; f < vn.size(); ++f) {
      if (!vn[f].is_array() || vn[f].size() != 3) fail(path, 0, "vertex_names[" + std::to_string(f) + "] must be three names");
      std::array<std::string, 3> names;
      for (size_t k = 0; k < 3; ++k) {
        if (!vn[f][k].is_string()) fail(path, 0, "vertex_names[" + std::to_string(f) + "] must hold strings");
        names[k] = vn[f][k].get<std::string>();
      }
      d.corner_names.push_back(names);
    }
  }
  return d;
}

IntrinsicData read_intrinsic(const std::string& path) {
  return parse_intrinsic(read_file(path), path);
}

}  // namespace systole::io
