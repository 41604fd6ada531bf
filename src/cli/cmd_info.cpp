#include <iostream>

#include "commands.hpp"
#include "systole/io/info.hpp"

namespace systole::cli {

Runner add_info(CLI::App& app) {
  auto* sub = app.add_subcommand("info", "Validate a surface and report its topology and certified geometry");
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("FILE", *file, "mesh (.off .obj .ply .stl), intrinsic surface (.json) or builtin:KIND[:k=v,...]");
  sub->add_flag("--json", *json, "print the report as JSON");
  return [file, json]() {
    std::string spec = *file;
    if (spec.empty()) {
      spec = kDefaultSurface;
      std::cerr << "systole info: no FILE given, using the built-in genus-2 surface " << spec << "\n";
    }
    io::InfoReport r = io::info(read_any(spec));
    std::cout << (*json ? io::info_json(r) : io::info_text(r));
    return 0;
  };
}

}  // namespace systole::cli
