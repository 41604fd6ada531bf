// OFF reader: OFF, COFF, NOFF, CNOFF, STOFF headers, '#' comments, counts on
// the header line or the next, polygons with trailing colour values ignored.
// One vertex or face per line (the layout every OFF writer uses).
#include <algorithm>

#include "parse_util.hpp"
#include "systole/io/mesh_data.hpp"

namespace systole::io {
using detail::fail;

MeshData read_off(const std::string& text, const std::string& path) {
  MeshData m;
  m.path = path;
  detail::Lines lines(text, true);
  std::vector<std::string_view> tok;
  if (!lines.next(tok)) fail(path, 0, "empty file (expected an OFF header)");
  std::string_view head = tok[0];
  bool known = head == "OFF" || head == "COFF" || head == "NOFF" || head == "CNOFF" || head == "STOFF" || head == "STCOFF" ||
               head == "STNOFF" || head == "STCNOFF" || head == "CSTOFF";
  // Some files glue the counts to the header line: "OFF 8 6 12".
  if (!known) {
    if (head.size() >= 3 && head.substr(head.size() - 3) == "OFF")
      fail(path, lines.line(), "unsupported OFF variant \"" + std::string(head) + "\" (4OFF/nOFF are not surfaces in R^3)");
    fail(path, lines.line(), "not an OFF file: first word is \"" + std::string(head) + "\"");
  }
  if (tok.size() > 1 && tok[1] == "BINARY") fail(path, lines.line(), "binary OFF is not supported; convert to ASCII OFF or PLY");
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (counts.empty()) {
    if (!lines.next(tok)) fail(path, lines.line(), "file ends before the vertex/face counts");
    counts = tok;
  }
  if (counts.size() < 2) fail(path, lines.line(), "expected \"vertices faces [edges]\" counts");
  long nv = detail::integer(counts[0], path, lines.line(), "vertex count");
  long nf = detail::integer(counts[1], path, lines.line(), "face count");
  if (nv < 0 || nf < 0 || nv > detail::kMaxElements || nf > detail::kMaxElements)
    fail(path, lines.line(), "implausible counts " + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces");
  // Reserve no more than the text can hold (a vertex line is at least 6
  // bytes), so a lying header cannot make us allocate gigabytes.
  m.positions.reserve((std::min)(static_cast<size_t>(nv), text.size() / 6));
  for (long i = 0; i < nv; ++i) {
    if (!lines.next(tok)) fail(path, lines.line(), "file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    if (tok.size() < 3) fail(path, lines.line(), "vertex " + std::to_string(i) + " needs three coordinates");
    Point3 p;
    for (size_t k = 0; k < 3; ++k) p[k] = detail::number(tok[k], path, lines.line(), ("vertex " + std::to_string(i)).c_str());
    m.positions.push_back(std::move(p));
  }
  m.polygons.reserve((std::min)(static_cast<size_t>(nf), text.size() / 6));
  for (long f = 0; f < nf; ++f) {
    if (!lines.next(tok)) fail(path, lines.line(), "file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    std::string what = "face " + std::to_string(f);
    long n = detail::integer(tok[0], path, lines.line(), what.c_str());
    if (n < 3) fail(path, lines.line(), what + " has " + std::to_string(n) + " vertices (at least 3 needed)");
    if (static_cast<long>(tok.size()) - 1 < n)
      fail(path, lines.line(), what + " lists " + std::to_string(tok.size() - 1) + " of its " + std::to_string(n) + " vertex indices");
    std::vector<Index> poly;
    poly.reserve(static_cast<size_t>(n));
    for (long k = 0; k < n; ++k) {
      long v = detail::integer(tok[static_cast<size_t>(k + 1)], path, lines.line(), what.c_str());
      if (v < 0 || v >= nv)
        fail(path, lines.line(), what + ": vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")");
      poly.push_back(static_cast<Index>(v));
    }
    m.polygons.push_back(std::move(poly));
    m.polygon_lines.push_back(lines.line());
  }
  if (lines.next(tok)) m.warnings.push_back("ignored data after the last face (line " + std::to_string(lines.line()) + ")");
  return m;
}

}  // namespace systole::io
