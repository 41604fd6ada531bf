// PLY reader: ascii, binary_little_endian and binary_big_endian; every
// scalar type; extra properties and elements are read past and ignored.
// Binary floats convert to exact rationals.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "parse_util.hpp"
#include "systole/io/mesh_data.hpp"

namespace systole::io {
using detail::fail;

namespace {
enum class Type { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

bool parse_type(std::string_view s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::kI8},   {"int8", Type::kI8},     {"uchar", Type::kU8},   {"uint8", Type::kU8},
      {"short", Type::kI16}, {"int16", Type::kI16},   {"ushort", Type::kU16}, {"uint16", Type::kU16},
      {"int", Type::kI32},   {"int32", Type::kI32},   {"uint", Type::kU32},   {"uint32", Type::kU32},
      {"float", Type::kF32}, {"float32", Type::kF32}, {"double", Type::kF64}, {"float64", Type::kF64}};
  for (auto& [n, ty] : names)
    if (s == n) {
      t = ty;
      return true;
    }
  return false;
}
size_t type_size(Type t) {
  switch (t) {
    case Type::kI8:
    case Type::kU8: return 1;
    case Type::kI16:
    case Type::kU16: return 2;
    case Type::kI32:
    case Type::kU32:
    case Type::kF32: return 4;
    case Type::kF64: return 8;
  }
  return 1;
}
bool is_float(Type t) {
  return t == Type::kF32 || t == Type::kF64;
}

struct Prop {
  std::string name;
  Type type = Type::kF32;
  bool list = false;
  Type count_type = Type::kU8;
};
struct Element {
  std::string name;
  long count = 0;
  std::vector<Prop> props;
};

// Reads values from the body, ascii or binary.
class Body {
 public:
  Body(const std::string& bytes, size_t start, int format, const std::string& path) : b_(bytes), pos_(start), format_(format), path_(path) {
    if (format_ == 0) {
      ascii_text_ = bytes.substr(start);
      lines_ = std::make_unique<detail::Lines>(ascii_text_, false);
      header_lines_ = static_cast<long>(std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(start), '\n'));
    }
  }
  // Value as a rational (exact for floats), with a description for errors.
  exact::Rational value(Type t, const std::string& what) {
    if (format_ == 0) {
      std::string_view tok = token(what);
      if (is_float(t)) return detail::number(tok, path_, body_line(), what.c_str());
      return exact::Rational(detail::integer(tok, path_, body_line(), what.c_str()));
    }
    size_t n = type_size(t);
    if (pos_ + n > b_.size()) fail(path_, 0, "binary data ends inside " + what);
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, n);
    pos_ += n;
    bool little = format_ == 1;
    if (!little) std::reverse(raw, raw + n);  // this machine is little-endian (checked in CMake)
    switch (t) {
      case Type::kI8: {
        std::int8_t v;
        std::memcpy(&v, raw, 1);
        return exact::Rational(static_cast<long>(v));
      }
      case Type::kU8: return exact::Rational(static_cast<unsigned long>(raw[0]));
      case Type::kI16: {
        std::int16_t v;
        std::memcpy(&v, raw, 2);
        return exact::Rational(static_cast<long>(v));
      }
      case Type::kU16: {
        std::uint16_t v;
        std::memcpy(&v, raw, 2);
        return exact::Rational(static_cast<unsigned long>(v));
      }
      case Type::kI32: {
        std::int32_t v;
        std::memcpy(&v, raw, 4);
        return exact::Rational(static_cast<long>(v));
      }
      case Type::kU32: {
        std::uint32_t v;
        std::memcpy(&v, raw, 4);
        return exact::Rational(static_cast<unsigned long>(v));
      }
      case Type::kF32: {
        float v;
        std::memcpy(&v, raw, 4);
        if (!std::isfinite(v)) fail(path_, 0, what + " is " + (std::isnan(v) ? "NaN" : "infinite"));
        return exact::rational_from_double(static_cast<double>(v));
      }
      case Type::kF64: {
        double v;
        std::memcpy(&v, raw, 8);
        if (!std::isfinite(v)) fail(path_, 0, what + " is " + (std::isnan(v) ? "NaN" : "infinite"));
        return exact::rational_from_double(v);
      }
    }
    return 0;
  }
  long integer(Type t, const std::string& what) {
    exact::Rational q = value(t, what);
    if (q.get_den() != 1 || !q.get_num().fits_slong_p()) fail(path_, line(), what + " is not an integer");
    return q.get_num().get_si();
  }
  long line() const { return format_ == 0 ? body_line() : 0; }
  // Lines of the file, not of the body.
  long body_line() const { return header_lines_ + lines_->line(); }
  bool trailing() {
    if (format_ != 0) return pos_ < b_.size();
    return !pending_.empty() || lines_->next(pending_);
  }

 private:
  std::string_view token(const std::string& what) {
    while (pending_.empty()) {
      if (!lines_->next(pending_)) fail(path_, body_line(), "file ends inside " + what);
      std::reverse(pending_.begin(), pending_.end());
    }
    std::string_view t = pending_.back();
    pending_.pop_back();
    return t;
  }
  const std::string& b_;
  size_t pos_;
  int format_;  // 0 ascii, 1 little, 2 big
  const std::string& path_;
  std::string ascii_text_;
  std::unique_ptr<detail::Lines> lines_;
  long header_lines_ = 0;
  std::vector<std::string_view> pending_;
};
}  // namespace

MeshData read_ply(const std::string& bytes, const std::string& path) {
  MeshData m;
  m.path = path;
  size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0) fail(path, 1, "not a PLY file (missing \"ply\" magic)");
  if (end == std::string::npos) fail(path, 0, "PLY header has no end_header");
  size_t body = bytes.find('\n', end);
  body = body == std::string::npos ? bytes.size() : body + 1;
  std::string header = bytes.substr(0, end + 10);
  detail::Lines lines(header, false);
  std::vector<std::string_view> tok;
  int format = -1;
  std::vector<Element> elements;
  while (lines.next(tok)) {
    long ln = lines.line();
    if (tok[0] == "ply" || tok[0] == "comment" || tok[0] == "obj_info" || tok[0] == "end_header") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(path, ln, "format line needs a format name");
      if (tok[1] == "ascii")
        format = 0;
      else if (tok[1] == "binary_little_endian")
        format = 1;
      else if (tok[1] == "binary_big_endian")
        format = 2;
      else
        fail(path, ln, "unknown PLY format \"" + std::string(tok[1]) + "\"");
    } else if (tok[0] == "element") {
      if (tok.size() != 3) fail(path, ln, "element line must be \"element NAME COUNT\"");
      Element e;
      e.name = tok[1];
      e.count = detail::integer(tok[2], path, ln, "element count");
      if (e.count < 0 || e.count > detail::kMaxElements) fail(path, ln, "implausible element count");
      elements.push_back(e);
    } else if (tok[0] == "property") {
      if (elements.empty()) fail(path, ln, "property before any element");
      Prop p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.list = true;
        if (!parse_type(tok[2], p.count_type) || !parse_type(tok[3], p.type) || is_float(p.count_type))
          fail(path, ln, "bad list property types");
        p.name = tok[4];
      } else if (tok.size() == 3) {
        if (!parse_type(tok[1], p.type)) fail(path, ln, "unknown property type \"" + std::string(tok[1]) + "\"");
        p.name = tok[2];
      } else {
        fail(path, ln, "malformed property line");
      }
      elements.back().props.push_back(p);
    } else {
      fail(path, ln, "unknown PLY header keyword \"" + std::string(tok[0]) + "\"");
    }
  }
  if (format < 0) fail(path, 0, "PLY header has no format line");
  Body in(bytes, body, format, path);
  long nv = -1;
  for (const Element& e : elements) {
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const Prop& p = e.props[k];
      if (!p.list && p.name == "x") ix = static_cast<int>(k);
      if (!p.list && p.name == "y") iy = static_cast<int>(k);
      if (!p.list && p.name == "z") iz = static_cast<int>(k);
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) iface = static_cast<int>(k);
    }
    bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) fail(path, 0, "vertex element lacks x, y or z");
    if (is_face && iface < 0) fail(path, 0, "face element lacks a vertex_indices list");
    if (is_face && nv < 0) fail(path, 0, "face element comes before the vertex element");
    if (e.props.empty() && !is_vertex) continue;  // nothing to read
    for (long i = 0; i < e.count; ++i) {
      std::string what = e.name + " " + std::to_string(i);
      Point3 p;
      std::vector<Index> poly;
      long ln = 0;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Prop& pr = e.props[k];
        if (pr.list) {
          long n = in.integer(pr.count_type, what + " list count");
          ln = in.line();
          if (n < 0 || n > 1000000) fail(path, ln, what + ": implausible list length " + std::to_string(n));
          for (long j = 0; j < n; ++j) {
            if (static_cast<int>(k) == iface && is_face) {
              long v = in.integer(pr.type, what + " vertex index");
              if (v < 0 || v >= nv)
                fail(path, in.line(), what + ": vertex index " + std::to_string(v) + " out of range [0, " + std::to_string(nv) + ")");
              poly.push_back(static_cast<Index>(v));
            } else {
              in.value(pr.type, what + " " + pr.name);
            }
          }
        } else {
          exact::Rational q = in.value(pr.type, what + " " + pr.name);
          if (is_vertex && static_cast<int>(k) == ix) p[0] = q;
          if (is_vertex && static_cast<int>(k) == iy) p[1] = q;
          if (is_vertex && static_cast<int>(k) == iz) p[2] = q;
        }
      }
      if (is_vertex) m.positions.push_back(std::move(p));
      if (is_face) {
        if (poly.size() < 3) fail(path, in.line(), what + " has " + std::to_string(poly.size()) + " vertices (at least 3 needed)");
        m.polygons.push_back(std::move(poly));
        m.polygon_lines.push_back(format == 0 ? in.line() : i + 1);
      }
    }
    if (is_vertex) nv = e.count;
  }
  if (nv < 0) fail(path, 0, "PLY file has no vertex element");
  if (in.trailing()) m.warnings.push_back("ignored data after the last PLY element");
  return m;
}

}  // namespace systole::io
