// Small helpers shared by the readers (internal).
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "systole/errors.hpp"
#include "systole/exact/rational.hpp"
#include "systole/mesh/halfedge_mesh.hpp"

namespace systole::io::detail {

[[noreturn]] inline void fail(const std::string& path, long line, const std::string& what) {
  throw InvalidInput(path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what);
}

/// Splits text into lines (\n, \r\n or \r) and whitespace tokens, dropping
/// '#' comments when `comments` is set.
class Lines {
 public:
  Lines(const std::string& text, bool comments) : text_(text), comments_(comments) {}
  /// Next line with at least one token; false at end of input.
  bool next(std::vector<std::string_view>& tokens) {
    while (pos_ < text_.size()) {
      size_t end = pos_;
      while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
      std::string_view line(text_.data() + pos_, end - pos_);
      ++number_;
      if (end < text_.size() && text_[end] == '\r' && end + 1 < text_.size() && text_[end + 1] == '\n') ++end;
      pos_ = end + 1;
      if (comments_) {
        size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
      }
      tokens.clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\f' || line[i] == '\v')) ++i;
        size_t j = i;
        while (j < line.size() && !(line[j] == ' ' || line[j] == '\t' || line[j] == '\f' || line[j] == '\v')) ++j;
        if (j > i) tokens.emplace_back(line.data() + i, j - i);
        i = j;
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
  long line() const { return number_; }

 private:
  const std::string& text_;
  bool comments_;
  size_t pos_ = 0;
  long number_ = 0;
};

inline exact::Rational number(std::string_view tok, const std::string& path, long line, const char* what) {
  std::string why;
  auto q = exact::parse_rational(tok, &why);
  if (!q || tok.find('/') != std::string_view::npos)
    fail(path, line,
         std::string(what) + ": \"" + std::string(tok) + "\" is not a finite decimal number" + (why.empty() ? "" : " (" + why + ")"));
  return *q;
}

inline long integer(std::string_view tok, const std::string& path, long line, const char* what) {
  bool neg = !tok.empty() && tok[0] == '-';
  size_t i = neg || (!tok.empty() && tok[0] == '+') ? 1 : 0;
  if (i >= tok.size() || tok.size() - i > 12)
    fail(path, line, std::string(what) + ": \"" + std::string(tok) + "\" is not an integer (or is too large)");
  long v = 0;
  for (; i < tok.size(); ++i) {
    if (tok[i] < '0' || tok[i] > '9') fail(path, line, std::string(what) + ": \"" + std::string(tok) + "\" is not an integer");
    v = v * 10 + (tok[i] - '0');
  }
  return neg ? -v : v;
}

/// Element counts above this are refused as implausible (guards allocation).
inline constexpr long kMaxElements = 200'000'000;

}  // namespace systole::io::detail
