// Out of memory inside GMP or FLINT/Arb: their default handlers abort
// (SIGABRT, exit 134). The CLI installs allocators that end the process the
// way every other resource limit does: a message and exit 4. They exit rather
// than throw std::bad_alloc because the C libraries' frames are not meant to
// be unwound through; the staged outputs' temporaries are removed first.
#include <flint/flint.h>
#include <gmp.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "commands.hpp"
#include "systole/io/output_files.hpp"

namespace systole::cli {
namespace {
[[noreturn]] void out_of_memory() {
  static const char kMessage[] = "systole: out of memory (in exact arithmetic); nothing was written\n";
  systole::io::remove_temporaries_now();
  (void)!::write(2, kMessage, sizeof kMessage - 1);
  ::_exit(4);
}
void* checked_malloc(size_t n) {
  void* p = std::malloc(n);
  if (!p && n) out_of_memory();
  return p;
}
void* checked_calloc(size_t n, size_t k) {
  void* p = std::calloc(n, k);
  if (!p && n && k) out_of_memory();
  return p;
}
void* checked_realloc(void* p, size_t n) {
  void* q = std::realloc(p, n);
  if (!q && n) out_of_memory();
  return q;
}
void* gmp_realloc(void* p, size_t, size_t n) {
  return checked_realloc(p, n);
}
void gmp_free(void* p, size_t) {
  std::free(p);
}
}  // namespace

void install_out_of_memory_handlers() {
  mp_set_memory_functions(checked_malloc, gmp_realloc, gmp_free);
  __flint_set_memory_functions(checked_malloc, checked_calloc, checked_realloc, std::free);
}

}  // namespace systole::cli
