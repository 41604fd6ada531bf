// Example: validate any input file (or builtin:KIND) and print the report,
// the library equivalent of `systole info FILE`.
#include <iostream>

#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/io/info.hpp"

int main(int argc, char** argv) {
  using namespace systole;
  std::string spec = argc > 1 ? argv[1] : "builtin:multi-torus:genus=2";
  try {
    io::Input in = builtin::is_builtin_spec(spec) ? builtin::make_from_spec(spec).input : io::read_input(spec);
    std::cout << io::info_text(io::info(in));
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    return 3;
  }
  return 0;
}
