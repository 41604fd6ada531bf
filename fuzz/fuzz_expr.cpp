// The expression parser and everything a parsed value is used for.
#include <cstddef>
#include <cstdint>
#include <string>

#include "systole/errors.hpp"
#include "systole/exact/expr.hpp"
#include "systole/exact/predicates.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 512) return 0;
  std::string s(reinterpret_cast<const char*>(data), size);
  try {
    systole::exact::Expr e = systole::exact::parse_expr(s);
    (void)systole::exact::sign(e);
    (void)e.decimal(20);
    systole::exact::Expr back = systole::exact::parse_expr(e.to_string());
    if (systole::exact::compare(back, e) != 0) __builtin_trap();  // printing must round-trip
  } catch (const systole::Error&) {
  }
  return 0;
}
