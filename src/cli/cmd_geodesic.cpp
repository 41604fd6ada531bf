// `systole distance` and `systole path`.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/geodesic/delaunay_geodesics.hpp"
#include "systole/geodesic/distance.hpp"
#include "systole/geodesic/trace.hpp"
#include "systole/geometry/angles.hpp"
#include "systole/io/output_files.hpp"
#include "systole/io/render.hpp"
#include "systole/io/writers.hpp"

namespace systole::cli {
using mesh::Index;

namespace {
struct Common {
  std::string file;
  bool exact = false, fast = false, json = false;
  bool idt = false, no_idt = false, require_certified = false;
  int digits = 17;
  std::string max_windows = "auto";
  std::string out, png;
};

void add_common(CLI::App* sub, Common& c) {
  sub->add_option("FILE", c.file, "surface: mesh, intrinsic .json or builtin:KIND[:k=v,...]")->required();
  auto* exact = sub->add_flag("--exact", c.exact, "certified exact computation (the default)");
  sub->add_flag("--fast", c.fast, "double precision, same algorithm, no guarantee")->excludes(exact);
  sub->add_option("--digits", c.digits, "correct digits printed for exact values (default 17)")->check(CLI::Range(1, 10000));
  sub->add_flag("--json", c.json, "print JSON on stdout");
  sub->add_flag("--require-certified", c.require_certified,
                "exit 4, writing nothing, when any decision was not certified (undecided or probabilistic ties)");
  sub->add_option("--max-windows", c.max_windows,
                  "stop with exit 4 after this many windows (default auto: 10^7 + 1000 per face; 0: no limit; "
                  "needle triangles can need ~aspect-ratio many)");
  auto* idt = sub->add_flag("--intrinsic-delaunay", c.idt,
                            "compute on the intrinsic Delaunay triangulation (vertex points only; paths are traced back on the input)");
  sub->add_flag("--no-intrinsic-delaunay", c.no_idt, "compute on the input triangulation (the default)")->excludes(idt);
}

// Outputs are checked before the input is read; an intrinsic surface has no
// positions to write, which is known as soon as it is read.
void check_positions(const io::Input& in, const Common& c) {
  if (in.kind != io::Input::Kind::kIntrinsic) return;
  for (const std::string* out : {&c.out, &c.png})
    if (!out->empty())
      throw InvalidInput(*out + ": an intrinsic surface has no vertex positions to write or draw; use --json (nothing was computed)");
}

Certification certification_of(const geodesic::Stats& st, geodesic::Mode mode) {
  Certification c;
  c.fast_mode = mode == geodesic::Mode::kFast;
  c.undecided = st.undecided;
  c.probabilistic = exact::decision_counters().probabilistic();
  return c;
}

// Commits the outputs unless the run must be refused for being uncertified;
// prints what was written. Returns the exit code.
int conclude(io::OutputFiles& outs, const Certification& cert, const Common& c) {
  int code = finish(cert, c.require_certified);
  if (code != 0) {
    std::cerr << "systole: --require-certified: nothing was written\n";
    return code;
  }
  outs.commit();
  if (!c.json)
    for (const std::string* out : {&c.out, &c.png})
      if (!out->empty()) std::cout << "  wrote " << *out << "\n";
  return 0;
}

// Runs the engine on the input or on its intrinsic Delaunay triangulation.
struct Engine {
  std::unique_ptr<geodesic::DelaunayGeodesics> idt;
  geodesic::DistanceField run(const geometry::Surface& s, const Common& c, const std::vector<geometry::SurfacePoint>& src,
                              const geodesic::Options& o) {
    if (!c.idt) return geodesic::vertex_distances(s, src, o);
    idt = std::make_unique<geodesic::DelaunayGeodesics>(s);
    return idt->solve(src, o);
  }
  void report(nlohmann::ordered_json& j) const {
    if (!idt) {
      j["triangulation"] = "input";
      return;
    }
    const auto& st = idt->delaunay_stats();
    j["triangulation"] = "intrinsic-delaunay";
    j["delaunay"] = {{"flips", st.flips},
                     {"seconds", st.seconds},
                     {"min_angle_before_degrees", geometry::degrees(st.min_angle_before)},
                     {"min_angle_after_degrees", geometry::degrees(st.min_angle_after)}};
  }
  std::string text() const {
    if (!idt) return "input triangulation";
    return "intrinsic Delaunay triangulation (" + std::to_string(idt->delaunay_stats().flips) + " flips)";
  }
};

geodesic::Options options_of(const Common& c) {
  if (c.fast && c.require_certified) throw UsageError("--require-certified needs exact mode; fast mode certifies nothing");
  geodesic::Options o;
  o.mode = c.fast ? geodesic::Mode::kFast : geodesic::Mode::kExact;
  if (c.max_windows != "auto") o.max_windows = parse_count(c.max_windows, "--max-windows");
  if (isatty(2)) {
    o.progress = [](std::size_t w, std::size_t v) { std::cerr << "\r  " << w << " windows, " << v << " vertices settled" << std::flush; };
    o.phase_progress = [](const char* what, std::size_t done, std::size_t all) {
      std::cerr << "\r  " << what << ": " << done << " of " << all << " vertices          " << std::flush;
    };
  }
  return o;
}

// Fast mode on needles: doubles lose digits there (builtin:fibonacci-torus:n=15,
// smallest corner angle 2.6e-5°: 5e-6 relative error; n=8, 0.022°: 1.6e-10;
// every shared mesh is above 0.2° and agrees with CGAL to 1e-14). A note
// names the smallest corner when it is below 0.01°; exact mode needs none.
std::string needle_note(const geometry::Surface& s, geodesic::Mode mode) {
  if (mode != geodesic::Mode::kFast) return "";
  const std::vector<exact::Enclosure> corners = geometry::corner_angles(s);
  const auto& m = s.mesh();
  double least = INFINITY;
  Index at = -1;
  for (Index h = 0; h < m.num_halfedges(); ++h)
    if (!m.is_boundary(h) && corners[static_cast<size_t>(h)].hi < least) least = corners[static_cast<size_t>(h)].hi, at = h;
  const double degrees = least * 180 / M_PI;
  if (!(degrees < 0.01)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", degrees);
  return "face " + std::to_string(m.face(at)) + " has a corner of " + buf +
         " degrees: fast mode's doubles can lose digits on such needles (measured: 5e-6 relative error at 2.6e-5 degrees, "
         "builtin:fibonacci-torus:n=15); exact mode (the default) is unaffected";
}

std::string value_text(const geodesic::Path& p, geodesic::Mode mode, int digits) {
  if (!p.reachable()) return "inf";
  return mode == geodesic::Mode::kExact ? p.length.decimal(digits) : exact::double_text(p.length_value);
}

nlohmann::ordered_json stats_json(const geodesic::Stats& st) {
  auto& c = exact::decision_counters();
  return {{"seconds", st.seconds},
          {"windows_created", st.windows_created},
          {"windows_filtered", st.windows_filtered},
          {"pseudo_source_spawns", st.pseudo_source_spawns},
          {"spawn_faces_skipped", st.spawn_faces_skipped},
          {"spawn_windows_narrowed", st.spawn_windows_narrowed},
          {"saddle_vertices", st.saddle_vertices},
          {"boundary_vertices", st.boundary_vertices},
          {"undecided_ties", st.undecided},
          {"replays", st.replays},
          {"direct_ties", st.direct_ties},
          {"matched_ties", st.matched_ties},
          {"decisions", c.total()},
          {"escalated", c.escalated()},
          {"probabilistic", c.probabilistic()}};
}

}  // namespace

Runner add_distance(CLI::App& app) {
  auto* sub = app.add_subcommand("distance", "Geodesic distance from one or more sources to every vertex");
  auto c = std::make_shared<Common>();
  auto sources = std::make_shared<std::vector<std::string>>();
  auto radius = std::make_shared<std::string>("inf");
  add_common(sub, *c);
  sub->add_option("--source", *sources, "source point: v:ID, e:ID:T or f:ID:B0,B1,B2 (repeatable)")->required();
  sub->add_option("--radius", *radius,
                  "only vertices within this distance (>= 0) get their distance (others: null in JSON, inf in the PLY)");
  sub->add_option("-o,--output", c->out, "PLY with per-vertex properties distance and source");
  sub->add_option("--png", c->png, "PNG picture of the distance field (blue near, red far)");
  return [=]() {
    const double r = parse_nonnegative(*radius, "--radius", true);
    geodesic::Options o = options_of(*c);
    io::OutputFiles outs;
    protect_input(outs, c->file);
    outs.declare(c->out, "-o", {"ply"});
    outs.declare(c->png, "--png", {"png"});
    std::vector<geometry::SurfacePoint> src;
    for (auto& spec : *sources) src.push_back(geometry::parse_surface_point(spec));
    const io::Input in = read_any(c->file);
    geometry::Surface s = io::to_surface(in);
    check_positions(in, *c);
    for (auto& p : src) geometry::validate(p, s);
    o.radius = r;
    if (c->max_windows == "auto") o.max_windows = geodesic::default_window_budget(s);
    o.exact_values = false;
    o.digits = c->json ? c->digits : 0;  // digits only when they are printed
    exact::reset_decision_counters();
    Engine eng;
    geodesic::DistanceField d = eng.run(s, *c, src, o);
    if (isatty(2)) std::cerr << "\n";
    const std::string note = needle_note(s, o.mode);
    if (!note.empty()) std::cerr << "systole: note: " << note << "\n";
    if (!c->out.empty()) {
      io::MeshOutput m = io::mesh_output(s);
      std::vector<double> label(d.nearest_source.begin(), d.nearest_source.end());
      m.vertex_scalars = {{"distance", d.value}, {"source", label}};
      outs.stage(c->out, io::mesh_bytes(c->out, m));
    }
    if (!c->png.empty()) {
      io::MeshOutput m = io::mesh_output(s);
      outs.stage(c->png, io::png_bytes({m.positions, m.triangles, d.value, {}}));
    }
    const Certification cert = certification_of(d.stats, o.mode);
    size_t reached = 0;
    double far = 0;
    for (double v : d.value)
      if (std::isfinite(v)) ++reached, far = std::max(far, v);
    if (c->json) {
      nlohmann::ordered_json j;
      j["file"] = c->file;
      j["mode"] = o.mode == geodesic::Mode::kExact ? "exact" : "fast";
      j["sources"] = *sources;
      auto dist = nlohmann::ordered_json::array();
      for (Index v = 0; v < static_cast<Index>(d.value.size()); ++v) {
        if (!std::isfinite(d.value[static_cast<size_t>(v)]))
          dist.push_back(nullptr);
        else if (o.mode == geodesic::Mode::kExact)
          dist.push_back(d.digits(v, c->digits));
        else
          dist.push_back(d.value[static_cast<size_t>(v)]);
      }
      j["distance"] = dist;
      j["nearest_source"] = d.nearest_source;
      j["reached_vertices"] = reached;
      j["certification"] = cert.json();
      auto warnings = nlohmann::ordered_json::array();
      if (!cert.certified() && !cert.fast_mode) warnings.push_back(cert.text());
      if (!note.empty()) warnings.push_back(note);
      j["warnings"] = warnings;
      eng.report(j);
      j["stats"] = stats_json(d.stats);
      auto written = nlohmann::ordered_json::array();
      for (const std::string* out : {&c->out, &c->png})
        if (!out->empty()) written.push_back(*out);
      j["outputs"] = written;
      if (!c->out.empty()) j["output"] = c->out;
      std::cout << j.dump(1) << "\n";
    } else {
      std::cout << "distances from " << sources->size() << (sources->size() == 1 ? " source" : " sources") << " on " << c->file << " ("
                << (o.mode == geodesic::Mode::kExact ? "exact" : "fast") << ")\n"
                << "  reached " << reached << " of " << d.value.size() << " vertices, farthest " << far << "\n"
                << "  " << d.stats.windows_created << (d.stats.windows_created == 1 ? " window, " : " windows, ")
                << seconds_text(d.stats.seconds) << ", on the " << eng.text() << "\n"
                << "  " << cert.text() << "\n";
    }
    return conclude(outs, cert, *c);
  };
}

Runner add_path(CLI::App& app) {
  auto* sub = app.add_subcommand("path", "Shortest geodesic path between two surface points");
  auto c = std::make_shared<Common>();
  auto from = std::make_shared<std::string>(), to = std::make_shared<std::string>();
  add_common(sub, *c);
  sub->add_option("--from", *from, "start: v:ID, e:ID:T or f:ID:B0,B1,B2")->required();
  sub->add_option("--to", *to, "end: v:ID, e:ID:T or f:ID:B0,B1,B2")->required();
  sub->add_option("-o,--output", c->out, "OBJ with the path as a polyline");
  sub->add_option("--png", c->png, "PNG picture of the surface with the path drawn on it");
  return [=]() {
    geodesic::Options o = options_of(*c);
    io::OutputFiles outs;
    protect_input(outs, c->file);
    outs.declare(c->out, "-o", {"obj"});
    outs.declare(c->png, "--png", {"png"});
    geometry::SurfacePoint a = geometry::parse_surface_point(*from), b = geometry::parse_surface_point(*to);
    const io::Input in = read_any(c->file);
    geometry::Surface s = io::to_surface(in);
    check_positions(in, *c);
    geometry::validate(a, s);
    geometry::validate(b, s);
    o.query_points = {b};
    o.exact_values = false;  // the path's own length is exact; the vertices' distances are not printed
    if (c->max_windows == "auto") o.max_windows = geodesic::default_window_budget(s);
    exact::reset_decision_counters();
    Engine eng;
    geodesic::DistanceField d = eng.run(s, *c, {a}, o);
    if (isatty(2)) std::cerr << "\n";
    const std::string note = needle_note(s, o.mode);
    if (!note.empty()) std::cerr << "systole: note: " << note << "\n";
    const geodesic::Path& p = d.query_paths[0];
    std::vector<std::array<double, 3>> line;
    if (s.embedded())
      for (auto& q : p.points) line.push_back(position_of(s, q));
    if (!c->out.empty() && p.reachable()) {
      io::MeshOutput m;
      m.polylines.push_back(line);
      outs.stage(c->out, io::mesh_bytes(c->out, m));
    }
    if (!c->png.empty() && p.reachable()) {
      io::MeshOutput m = io::mesh_output(s);
      m.polylines.push_back(line);
      outs.stage(c->png, io::png_bytes({m.positions, m.triangles, {}, m.polylines}));
    }
    const Certification cert = certification_of(d.stats, o.mode);
    const std::string unreachable = *to + " cannot be reached from " + *from + ": they lie on different components of the surface";
    if (c->json) {
      nlohmann::ordered_json j;
      j["file"] = c->file;
      j["mode"] = o.mode == geodesic::Mode::kExact ? "exact" : "fast";
      j["from"] = *from;
      j["to"] = *to;
      j["reachable"] = p.reachable();
      j["certification"] = cert.json();
      auto warnings = nlohmann::ordered_json::array();
      if (!p.reachable()) warnings.push_back(unreachable);
      if (!cert.certified() && !cert.fast_mode) warnings.push_back(cert.text());
      if (!note.empty()) warnings.push_back(note);
      j["warnings"] = warnings;
      j["length"] = p.reachable() ? value_text(p, o.mode, c->digits) : "unreachable";
      if (p.reachable() && o.mode == geodesic::Mode::kExact) {
        std::string ex = p.length.to_string();
        if (ex.size() <= 20000) j["length_exact"] = ex;
      }
      auto pts = nlohmann::ordered_json::array();
      for (auto& q : p.points) {
        if (q.kind == geometry::SurfacePoint::Kind::kEdge)
          pts.push_back(
              {{"edge", q.element}, {"t", o.mode == geodesic::Mode::kExact ? q.t.decimal(c->digits) : exact::double_text(q.t_value)}});
        else
          pts.push_back({{"point", q.where.to_string()}});
      }
      j["points"] = pts;
      j["edges_crossed"] = p.edges_crossed;
      j["vertices_passed"] = p.vertices_passed;
      eng.report(j);
      j["stats"] = stats_json(d.stats);
      auto written = nlohmann::ordered_json::array();
      if (p.reachable())
        for (const std::string* out : {&c->out, &c->png})
          if (!out->empty()) written.push_back(*out);
      j["outputs"] = written;
      std::cout << j.dump(1) << "\n";
    } else if (p.reachable()) {
      std::cout << "path " << *from << " -> " << *to << " on " << c->file << "\n  length " << value_text(p, o.mode, c->digits)
                << "\n  crosses " << p.edges_crossed.size() << (p.edges_crossed.size() == 1 ? " edge" : " edges") << ", passes "
                << p.vertices_passed.size() << (p.vertices_passed.size() == 1 ? " vertex" : " vertices") << " (computed on the "
                << eng.text() << ")\n"
                << "  " << cert.text() << "\n";
    }
    if (!p.reachable()) {
      std::cerr << "systole: " << unreachable << " (nothing was written)\n";
      return 3;
    }
    return conclude(outs, cert, *c);
  };
}

Runner add_trace(CLI::App& app) {
  auto* sub = app.add_subcommand("trace", "Straightest geodesic from a face point in a direction, for a length");
  auto c = std::make_shared<Common>();
  auto from = std::make_shared<std::string>(), dir = std::make_shared<std::string>(), len = std::make_shared<std::string>();
  auto max_crossings = std::make_shared<std::size_t>(geodesic::kDefaultMaxCrossings);
  sub->add_option("FILE", c->file, "surface: mesh, intrinsic .json or builtin:KIND[:k=v,...]")->required();
  sub->add_option("--from", *from, "start: f:ID:B0,B1,B2")->required();
  sub->add_option("--direction", *dir, "DX,DY in the frame of the face's first edge (exact expressions)")->required();
  sub->add_option("--length", *len, "length to travel (exact expression)")->required();
  sub->add_option("--max-crossings", *max_crossings,
                  "stop with exit 4 after crossing this many edges (default " + std::to_string(geodesic::kDefaultMaxCrossings) + ")")
      ->check(CLI::PositiveNumber);
  sub->add_option("--digits", c->digits, "correct digits printed (default 17)")->check(CLI::Range(1, 10000));
  sub->add_flag("--json", c->json, "print JSON on stdout");
  sub->add_option("-o,--output", c->out, "OBJ with the traced polyline");
  return [=]() {
    io::OutputFiles outs;
    protect_input(outs, c->file);
    outs.declare(c->out, "-o", {"obj"});
    auto comma = dir->find(',');
    if (comma == std::string::npos) throw UsageError("--direction " + quote_input(*dir) + ": expected DX,DY");
    exact::Expr dx = exact::parse_expr(dir->substr(0, comma)), dy = exact::parse_expr(dir->substr(comma + 1));
    const exact::Expr length = exact::parse_expr(*len);
    const geometry::SurfacePoint start = geometry::parse_surface_point(*from);
    const io::Input in = read_any(c->file);
    geometry::Surface s = io::to_surface(in);
    check_positions(in, *c);
    exact::reset_decision_counters();
    geodesic::TraceResult r = geodesic::trace_straightest(s, start, dx, dy, length, *max_crossings);
    const char* why = r.end == geodesic::TraceResult::End::kLength     ? "length"
                      : r.end == geodesic::TraceResult::End::kBoundary ? "boundary"
                                                                       : "vertex";
    if (!c->out.empty()) {
      io::MeshOutput m;
      std::vector<std::array<double, 3>> line;
      for (size_t i = 0; i < r.points.size(); ++i) {
        const auto& q = r.points[i];
        if (i + 1 == r.points.size() && q.kind == geometry::SurfacePoint::Kind::kFace && r.end == geodesic::TraceResult::End::kLength) {
          auto vs = s.mesh().face_vertices(r.end_face);
          std::array<double, 3> p{0, 0, 0};
          for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j) p[j] += r.end_bary[k].to_double() * exact::to_double(s.positions()[static_cast<size_t>(vs[k])][j]);
          line.push_back(p);
        } else {
          line.push_back(position_of(s, q));
        }
      }
      m.polylines.push_back(line);
      outs.stage(c->out, io::mesh_bytes(c->out, m));
    }
    Certification cert;
    cert.probabilistic = exact::decision_counters().probabilistic();
    if (c->json) {
      nlohmann::ordered_json j;
      j["file"] = c->file;
      j["from"] = *from;
      j["ended_at"] = why;
      j["length"] = r.length.decimal(c->digits);
      j["edges_crossed"] = r.edges_crossed;
      if (r.end == geodesic::TraceResult::End::kLength) {
        j["end_face"] = r.end_face;
        j["end_barycentric"] = {r.end_bary[0].decimal(c->digits), r.end_bary[1].decimal(c->digits), r.end_bary[2].decimal(c->digits)};
      }
      if (r.end == geodesic::TraceResult::End::kVertex) j["end_vertex"] = r.end_vertex;
      j["certification"] = cert.json();
      j["warnings"] = cert.certified() ? nlohmann::ordered_json::array() : nlohmann::ordered_json::array({cert.text()});
      std::cout << j.dump(1) << "\n";
    } else {
      const std::string where = r.end == geodesic::TraceResult::End::kLength   ? "after travelling the whole length"
                                : r.end == geodesic::TraceResult::End::kVertex ? "at vertex " + std::to_string(r.end_vertex)
                                                                               : "at the boundary";
      std::cout << "trace from " << *from << ": crossed " << r.edges_crossed.size() << (r.edges_crossed.size() == 1 ? " edge" : " edges")
                << ", stopped " << where << ", length " << r.length.decimal(c->digits) << "\n"
                << "  " << cert.text() << "\n";
    }
    return conclude(outs, cert, *c);
  };
}

}  // namespace systole::cli
