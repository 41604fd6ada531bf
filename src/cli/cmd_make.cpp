#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "systole/builtin/surfaces.hpp"
#include "systole/errors.hpp"
#include "systole/io/output_files.hpp"
#include "systole/io/writers.hpp"

namespace systole::cli {

Runner add_make(CLI::App& app) {
  auto* sub = app.add_subcommand("make", "Write a built-in surface with known exact quantities");
  auto kind = std::make_shared<std::string>();
  auto params = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto list = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  sub->add_option("KIND", *kind, "surface kind (see --list)");
  sub->add_option("PARAMS", *params, "parameters as name=value");
  sub->add_option("-o,--output", *out, "output file: .json for intrinsic kinds, .off/.obj/.ply for meshes");
  sub->add_flag("--list", *list, "list the kinds, their parameters and defaults");
  sub->add_flag("--json", *json, "print the known quantities as JSON");
  return [=]() {
    if (*list || kind->empty()) {
      for (auto& k : builtin::kinds()) {
        std::cout << k.name << ": " << k.summary << "\n   ";
        for (auto& [n, d] : k.params) std::cout << " " << n << "=" << d;
        std::cout << "\n";
      }
      return kind->empty() && !*list ? 2 : 0;
    }
    builtin::Params p;
    for (auto& s : *params) {
      auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw UsageError("make: parameter " + quote_input(s) + " must be name=value");
      }
      p[s.substr(0, eq)] = s.substr(eq + 1);
    }
    if (out->empty()) throw UsageError("make: -o FILE is required");
    io::OutputFiles outs;
    outs.declare(*out, "-o", {"json", "off", "obj", "ply"});
    builtin::Generated g = builtin::make(*kind, p);
    std::string ext = io::extension(*out);
    if (g.input.kind == io::Input::Kind::kIntrinsic) {
      if (ext != "json") throw UsageError(*out + ": " + *kind + " is an intrinsic surface; write it as .json");
      outs.stage(*out, io::intrinsic_json(g.input.intrinsic));
    } else {
      if (ext == "json") throw UsageError(*out + ": " + *kind + " is a mesh; write it as .off, .obj or .ply");
      outs.stage(*out, io::mesh_bytes(*out, io::mesh_output(g.input.mesh, g.input.soup)));
    }
    outs.commit();
    if (*json) {
      nlohmann::ordered_json j;
      j["kind"] = *kind;
      j["output"] = *out;
      j["known"] = g.known;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << "wrote " << *out << " (" << *kind << ")\n";
      for (auto& [k, v] : g.known) std::cout << "  " << k << ": " << v << "\n";
    }
    return 0;
  };
}

}  // namespace systole::cli
