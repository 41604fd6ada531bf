// `systole delaunay`: flip to the intrinsic Delaunay triangulation and report.
#include <unistd.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/intrinsic/common_subdivision.hpp"
#include "systole/intrinsic/delaunay.hpp"
#include "systole/io/output_files.hpp"
#include "systole/io/render.hpp"
#include "systole/io/writers.hpp"

namespace systole::cli {
using mesh::Index;

Runner add_delaunay(CLI::App& app) {
  auto* sub = app.add_subcommand("delaunay", "Flip to the intrinsic Delaunay triangulation (exact predicates, normal coordinates)");
  struct Opts {
    std::string file, overlay, subdivision, png;
    bool json = false, edges = false, require_certified = false;
    std::uint64_t limit = 100000;
    int digits = 17;
  };
  auto o = std::make_shared<Opts>();
  sub->add_option("FILE", o->file, "surface: mesh, intrinsic .json or builtin:KIND[:k=v,...] (default: builtin:fibonacci-torus:n=30)");
  sub->add_option("-o,--output", o->overlay, "OBJ: the input mesh with the intrinsic edges traced on it as polylines");
  sub->add_option("--subdivision", o->subdivision, "mesh file (.obj .off .ply): the common subdivision, triangulated");
  sub->add_option("--png", o->png, "PNG picture of the input with the intrinsic edges drawn on it (dark red)");
  sub->add_flag("--json", o->json, "print JSON on stdout");
  sub->add_flag("--require-certified", o->require_certified, "exit 4, writing nothing, when a flip was decided by a probabilistic tie");
  sub->add_flag("--edges", o->edges,
                "list every intrinsic edge: ends, normal coordinate, length, crossings per input edge, input edges crossed");
  sub->add_option("--crossing-limit", o->limit,
                  "with --edges: list the crossings of an edge in order only up to this many (default 100000); "
                  "longer edges are reported by their counts alone");
  sub->add_option("--digits", o->digits, "correct digits of edge lengths with --edges (default 17)")->check(CLI::Range(1, 10000));
  return [o]() {
    // The default surface has skinny triangles, so flipping has work to do.
    std::string spec = o->file.empty() ? std::string("builtin:fibonacci-torus:n=30") : o->file;
    if (o->file.empty()) std::cerr << "systole delaunay: no FILE given, using the built-in surface " << spec << "\n";
    io::OutputFiles outs;
    protect_input(outs, spec);
    outs.declare(o->overlay, "-o", {"obj"});
    outs.declare(o->subdivision, "--subdivision", {"obj", "off", "ply"});
    outs.declare(o->png, "--png", {"png"});
    const io::Input in = read_any(spec);
    geometry::Surface s = io::to_surface(in);
    if ((!o->overlay.empty() || !o->subdivision.empty() || !o->png.empty()) && in.kind == io::Input::Kind::kIntrinsic)
      throw InvalidInput("an intrinsic surface has no vertex positions to draw: use --json (and --edges); nothing was computed");
    exact::reset_decision_counters();
    intrinsic::IntrinsicTriangulation t(s, o->edges);
    std::function<void(std::uint64_t)> progress;
    if (isatty(2)) progress = [](std::uint64_t f) { std::cerr << "\r  " << f << " flips" << std::flush; };
    intrinsic::DelaunayStats st = intrinsic::flip_to_delaunay(t, progress);
    if (isatty(2)) std::cerr << "\n";
    Index offending = -1;
    bool ok = intrinsic::is_delaunay(t, &offending);
    SYSTOLE_ASSERT(!(!ok), "flipping ended on a non-Delaunay edge " + std::to_string(offending));
    std::size_t flipped = 0;
    for (Index e = 0; e < t.mesh().num_edges(); ++e) flipped += !t.shared(e);
    exact::Integer biggest = t.max_normal_coordinate();

    if (!o->overlay.empty() || !o->png.empty()) {
      io::MeshOutput m = io::mesh_output(s);
      for (Index e = 0; e < t.mesh().num_edges(); ++e) {
        if (t.shared(e)) continue;
        auto c = intrinsic::trace_edge(t, 2 * e);
        std::vector<std::array<double, 3>> line;
        for (auto& q : c.points) line.push_back(q.position(s));
        m.polylines.push_back(std::move(line));
      }
      if (!o->overlay.empty()) outs.stage(o->overlay, io::mesh_bytes(o->overlay, m));
      if (!o->png.empty()) outs.stage(o->png, io::png_bytes({m.positions, m.triangles, {}, m.polylines}));
    }
    std::size_t sub_triangles = 0, sub_vertices = 0;
    if (!o->subdivision.empty()) {
      auto cs = intrinsic::common_subdivision(t, false);  // positions are written as doubles anyway
      io::MeshOutput m;
      for (size_t i = 0; i < cs.vertices.size(); ++i) m.positions.push_back(cs.position(s, i));
      m.triangles = cs.triangles;
      outs.stage(o->subdivision, io::mesh_bytes(o->subdivision, m));
      sub_triangles = cs.triangles.size();
      sub_vertices = cs.vertices.size();
    }
    Certification cert;
    cert.probabilistic = exact::decision_counters().probabilistic();
    const int code = finish(cert, o->require_certified);
    if (code != 0) {
      std::cerr << "systole: --require-certified: nothing was written\n";
      return code;
    }
    outs.commit();
    const auto& c = t.counters();
    if (o->json) {
      nlohmann::ordered_json j;
      j["file"] = spec;
      j["faces"] = s.mesh().num_faces();
      j["edges"] = s.mesh().num_edges();
      j["flips"] = st.flips;
      j["edges_not_in_input"] = flipped;
      j["largest_normal_coordinate"] = biggest.to_string();
      j["largest_normal_coordinate_bits"] = biggest.bit_length();
      j["min_angle_before_degrees"] = geometry::degrees(st.min_angle_before);  // certified [lo, hi]
      j["min_angle_after_degrees"] = geometry::degrees(st.min_angle_after);
      j["seconds"] = st.seconds;
      j["delaunay"] = ok;
      j["predicates"] = {{"by_intervals", c.interval_decisions},
                         {"exact", c.exact_decisions},
                         {"lengths_unfolded", c.unfolded_lengths},
                         {"faces_unfolded", c.faces_unfolded},
                         {"rational_lengths", c.rational_lengths},
                         {"intervals_tightened", c.tightened},
                         {"probabilistic_ties", exact::decision_counters().probabilistic()}};
      j["certification"] = cert.json();
      j["warnings"] = cert.certified() ? nlohmann::ordered_json::array() : nlohmann::ordered_json::array({cert.text()});
      if (o->edges) {
        auto arr = nlohmann::ordered_json::array();
        for (Index e = 0; e < t.mesh().num_edges(); ++e) {
          nlohmann::ordered_json x;
          Index h = 2 * e;
          x["edge"] = e;
          x["from"] = t.mesh().origin(h);
          x["to"] = t.mesh().tip(h);
          x["normal_coordinate"] = t.normal_coordinate(e).to_string();
          if (t.shared(e)) x["input_edge"] = mesh::HalfedgeMesh::edge(t.shared_input_halfedge(h));
          const exact::Expr& L2 = t.exact_squared_length(e);
          x["squared_length"] = L2.decimal(o->digits);
          if (L2.is_rational()) x["squared_length_exact"] = exact::exact_text(L2.rational());
          auto n = t.normal_coordinate(e).to_int64();
          if (!t.shared(e)) {
            // Counts per input edge are kept exactly through the flips (no
            // enumeration); the ordered sequence is enumerated up to the limit.
            nlohmann::ordered_json per = nlohmann::ordered_json::object();
            for (auto& [a, k] : t.crossings_per_input_edge(e)) per[std::to_string(a)] = k.to_string();
            x["crossings_per_input_edge"] = per;
            if (n && static_cast<std::uint64_t>(*n) <= o->limit) {
              std::vector<Index> seq;
              for (Index g : t.crossing_sequence(h, o->limit).crossed) seq.push_back(mesh::HalfedgeMesh::edge(g));
              x["input_edges_crossed"] = seq;
            } else {
              x["input_edges_crossed"] = "not enumerated: more than --crossing-limit";
            }
          }
          arr.push_back(x);
        }
        j["intrinsic_edges"] = arr;
      }
      if (!o->overlay.empty()) j["overlay"] = o->overlay;
      if (!o->png.empty()) j["picture"] = o->png;
      if (!o->subdivision.empty()) j["subdivision"] = {{"file", o->subdivision}, {"vertices", sub_vertices}, {"triangles", sub_triangles}};
      std::cout << j.dump(1) << "\n";
    } else {
      std::cout << "intrinsic Delaunay triangulation of " << spec << "\n"
                << "  " << st.flips << (st.flips == 1 ? " flip in " : " flips in ") << seconds_text(st.seconds) << "; " << flipped << " of "
                << s.mesh().num_edges() << " edges are not input edges\n"
                << "  largest normal coordinate " << biggest.to_string() << " (" << biggest.bit_length()
                << (biggest.bit_length() == 1 ? " bit)\n" : " bits)\n") << "  minimum angle " << geometry::degrees_text(st.min_angle_before)
                << " -> " << geometry::degrees_text(st.min_angle_after) << " degrees (certified)\n"
                << "  predicates: " << c.interval_decisions << " settled by double intervals, " << c.exact_decisions << " exactly; "
                << exact::decision_counters().probabilistic() << " probabilistic ties\n"
                << "  " << cert.text() << "\n";
      if (!o->overlay.empty()) std::cout << "  wrote " << o->overlay << "\n";
      if (!o->png.empty()) std::cout << "  wrote " << o->png << "\n";
      if (!o->subdivision.empty())
        std::cout << "  wrote " << o->subdivision << " (" << sub_vertices << " vertices, " << sub_triangles << " triangles)\n";
    }
    return 0;
  };
}

}  // namespace systole::cli
