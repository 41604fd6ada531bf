// systole cycles: the shortest noncontractible and nonseparating cycles of
// a surface's edge graph; systole check-cycle: an independent check of a
// cycle file (ours or a user's).
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli_support.hpp"
#include "commands.hpp"
#include "systole/errors.hpp"
#include "systole/exact/predicates.hpp"
#include "systole/exact/real_functions.hpp"
#include "systole/io/render.hpp"
#include "systole/io/writers.hpp"
#include "systole/topology/curve_topology.hpp"
#include "systole/topology/geodesic_cycles.hpp"
#include "systole/topology/graph_cycles.hpp"

namespace systole::cli {

namespace {

using exact::Expr;
using mesh::HalfedgeMesh;
using mesh::Index;
using topology::Nontrivial;

std::vector<std::array<double, 3>> polyline_of(const geometry::Surface& s, const std::vector<Index>& walk) {
  std::vector<std::array<double, 3>> line;
  auto P = [&](Index v) {
    const auto& x = s.positions()[static_cast<size_t>(v)];
    return std::array<double, 3>{exact::to_double(x[0]), exact::to_double(x[1]), exact::to_double(x[2])};
  };
  for (Index h : walk) line.push_back(P(s.mesh().origin(h)));
  if (!walk.empty()) line.push_back(P(s.mesh().origin(walk.front())));
  return line;
}

nlohmann::ordered_json homology_json(const topology::CurveTopology& t, const std::vector<Index>& walk) {
  nlohmann::ordered_json j;
  j["basis"] = "the loops of a breadth-first spanning tree (from the lowest vertex of each component) through these edges, in order";
  auto edges = nlohmann::ordered_json::array();
  for (Index e : t.tree_cotree().leftover) edges.push_back(e);
  j["basis_edges"] = edges;
  j["class"] = t.homology(walk);
  return j;
}

std::string length_text(const Expr& x, int digits) {
  return x.decimal(digits);
}

// Progress on stderr for runs over a second: basepoints done, the best
// length so far, the time left at the pace so far.
std::function<void(std::size_t, std::size_t, double)> basepoint_progress() {
  const auto started = std::chrono::steady_clock::now();
  return [started](std::size_t done, std::size_t total, double best) {
    if (!isatty(2) || std::chrono::steady_clock::now() - started < std::chrono::seconds(1) || done == 0) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::cerr << "\r  basepoints " << done << "/" << total << ", best " << best << ", about "
              << seconds_text(t * (static_cast<double>(total) / static_cast<double>(done) - 1)) << " left   " << std::flush;
  };
}

// Each kind's answer; a surface the search refuses is named in the message,
// and the progress line is cleared.
template <class Result, class Solve>
std::vector<Result> solve_each_kind(const std::string& spec, const std::vector<Nontrivial>& kinds, Solve&& solve) {
  std::vector<Result> found;
  try {
    for (Nontrivial k : kinds) found.push_back(solve(k));
  } catch (const UnsupportedSurface& e) {
    throw UnsupportedSurface(spec + ": " + e.what() + " (nothing was written)");
  }
  if (isatty(2)) std::cerr << "\r" << std::string(70, ' ') << "\r";
  return found;
}

// systole cycles --geodesic: the closed geodesics of each kind.
template <class Args>
int run_geodesic(const Args& a, const std::string& spec, const geometry::Surface& s, const std::vector<Nontrivial>& kinds,
                 io::OutputFiles& outs) {
  if (a.unweighted) throw UsageError("--geodesic and --unweighted do not go together: geodesics have lengths; nothing was computed");
  exact::reset_decision_counters();
  const topology::CurveTopology topo(s.mesh());
  topology::GeodesicCycleOptions opt;
  opt.progress = basepoint_progress();
  const std::vector<topology::GeodesicCycle> found =
      solve_each_kind<topology::GeodesicCycle>(spec, kinds, [&](Nontrivial k) { return topology::shortest_geodesic_cycle(s, k, opt); });
  Certification cert;
  cert.probabilistic = exact::decision_counters().probabilistic();
  for (const auto& c : found) cert.undecided += c.stats.undecided;
  nlohmann::ordered_json doc;
  doc["format"] = "systole-cycles";
  doc["version"] = 1;
  doc["file"] = spec;
  doc["on"] = "surface";
  doc["genus"] = topo.genus_at(0);
  doc["certification"] = cert.json();
  auto list = nlohmann::ordered_json::array();
  for (size_t i = 0; i < kinds.size(); ++i) {
    const auto& c = found[i];
    nlohmann::ordered_json j;
    j["kind"] = to_string(kinds[i]);
    j["found"] = c.found;
    if (c.found) {
      j["length"] = c.length.decimal(a.digits);
      const std::string ex = c.length.to_string();
      if (ex.size() <= 20000) j["length_exact"] = ex;
      j["length_bounds"] = {c.length_lower, c.length_upper};
      j["basepoint"] = c.basepoint;
      if (c.antipode_face != mesh::kNone)
        j["antipode"] = {{"face", c.antipode_face},
                         {"barycentric",
                          {c.antipode_barycentric[0].decimal(a.digits), c.antipode_barycentric[1].decimal(a.digits),
                           c.antipode_barycentric[2].decimal(a.digits)}}};
      j["separating"] = c.separating;
      j["homotopic_walk"] = c.walk;
      j["graph_length"] = c.graph.length.decimal(a.digits);
      j["stats"] = {{"basepoints", c.stats.basepoints}, {"windows", c.stats.windows},
                    {"pairs", c.stats.pairs},           {"curves_classified", c.stats.curves_classified},
                    {"undecided", c.stats.undecided},   {"seconds", c.stats.seconds}};
    }
    list.push_back(j);
  }
  doc["cycles"] = list;
  // the curves as polylines: one half, the antipode, the other half back
  auto polyline = [&](const topology::GeodesicCycle& c) {
    std::vector<std::array<double, 3>> line;
    for (const auto& q : c.half_a.points) line.push_back(position_of(s, q));
    if (c.antipode_face != mesh::kNone) {
      const auto corners = s.mesh().face_vertices(c.antipode_face);
      std::array<double, 3> y{0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const auto& p = s.positions()[static_cast<size_t>(corners[static_cast<size_t>(k)])];
        const double w = c.antipode_barycentric[static_cast<size_t>(k)].to_double();
        for (int d = 0; d < 3; ++d) y[static_cast<size_t>(d)] += w * exact::to_double(p[static_cast<size_t>(d)]);
      }
      line.push_back(y);
    }
    for (size_t i = c.half_b.points.size(); i-- > 0;) line.push_back(position_of(s, c.half_b.points[i]));
    return line;
  };
  if (!a.out.empty()) {
    if (a.out.size() >= 5 && a.out.substr(a.out.size() - 5) == ".json") {
      outs.stage(a.out, doc.dump(1) + "\n");
    } else {
      io::MeshOutput m;
      for (const auto& c : found)
        if (c.found && c.half_a.reachable()) m.polylines.push_back(polyline(c));
      outs.stage(a.out, io::mesh_bytes(a.out, m));
    }
  }
  if (!a.png.empty()) {
    io::MeshOutput m = io::mesh_output(s);
    for (const auto& c : found)
      if (c.found && c.half_a.reachable()) m.polylines.push_back(polyline(c));
    outs.stage(a.png, io::png_bytes({m.positions, m.triangles, {}, m.polylines}));
  }
  if (a.json) {
    std::cout << doc.dump(1) << "\n";
  } else {
    std::cout << "closed geodesics of " << spec << " (genus " << topo.genus_at(0) << ")\n";
    for (size_t i = 0; i < kinds.size(); ++i) {
      const auto& c = found[i];
      if (!c.found) {
        std::cout << "  " << to_string(kinds[i]) << ": none (no " << to_string(kinds[i]) << " closed curve on this surface)\n";
        continue;
      }
      const std::string ex = c.length.to_string();
      std::cout << "  " << to_string(kinds[i]) << ": length " << c.length.decimal(a.digits) << (ex.size() <= 80 ? " = " + ex : "")
                << (c.separating ? " (separating)" : "") << ", through vertex " << c.basepoint
                << " (the edge graph's: " << c.graph.length.decimal(a.digits) << ")\n";
    }
    std::cout << "  " << cert.text() << "\n";
  }
  outs.commit();
  if (!a.json)
    for (const std::string* o : {&a.out, &a.png})
      if (!o->empty()) std::cout << "  wrote " << *o << "\n";
  return 0;
}

}  // namespace

Runner add_cycles(CLI::App& app) {
  auto* sub = app.add_subcommand("cycles", "Shortest noncontractible and nonseparating cycles of the edge graph, lengths exact");
  struct Args {
    std::string file, kind = "both", out, png;
    bool unweighted = false, json = false, no_prune = false, geodesic = false;
    int threads = 0, digits = 17;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("FILE", a->file, "surface: mesh, intrinsic .json or builtin:KIND[:k=v,...] (default: the glued octagon, genus 2)");
  sub->add_option("--kind", a->kind, "noncontractible, nonseparating or both (default both)")
      ->check(CLI::IsMember({"noncontractible", "nonseparating", "both"}));
  sub->add_flag("--unweighted", a->unweighted, "every edge of length 1 (cycles with fewest edges)");
  sub->add_flag("--geodesic", a->geodesic,
                "closed geodesics anywhere on the surface, exactly, instead of cycles of the edge graph "
                "(can be slow on meshes with many exact ties, see docs/topology.md)");
  sub->add_option("--threads", a->threads, "worker threads (default: every core; the answer is the same for any)")
      ->check(CLI::Range(0, 1024));
  sub->add_flag("--no-prune", a->no_prune, "grow every basepoint's whole tree (a cross-check; the same answer)");
  sub->add_option("--digits", a->digits, "correct digits printed for lengths (default 17)")->check(CLI::Range(1, 10000));
  sub->add_option("-o,--output", a->out, "the cycle: .json (check-cycle reads it) or .obj polyline (one per kind)");
  sub->add_option("--png", a->png, "PNG picture of the surface with the cycles drawn on it");
  sub->add_flag("--json", a->json, "print JSON on stdout");
  return [a]() {
    std::string spec = a->file;
    if (spec.empty()) {
      spec = kDefaultSurface;
      std::cerr << "systole cycles: no FILE given, using the built-in genus-2 surface " << spec << "\n";
    }
    io::OutputFiles outs;
    protect_input(outs, spec);
    outs.declare(a->out, "-o", {"json", "obj"});
    outs.declare(a->png, "--png", {"png"});
    const io::Input in = read_any(spec);
    const geometry::Surface s = io::to_surface(in);
    if (!s.embedded())
      for (const std::string* o : {&a->png})
        if (!o->empty()) throw InvalidInput(*o + ": an intrinsic surface has no vertex positions to draw (nothing was computed)");
    if (!s.embedded() && !a->out.empty() && a->out.size() > 4 && a->out.substr(a->out.size() - 4) == ".obj")
      throw InvalidInput(a->out +
                         ": an intrinsic surface has no vertex positions for an OBJ polyline; use a .json output (nothing was computed)");
    std::vector<Nontrivial> kinds;
    if (a->kind != "nonseparating") kinds.push_back(Nontrivial::kNoncontractible);
    if (a->kind != "noncontractible") kinds.push_back(Nontrivial::kNonseparating);
    if (a->geodesic) return run_geodesic(*a, spec, s, kinds, outs);
    topology::GraphCycleOptions opt;
    opt.unweighted = a->unweighted;
    opt.prune = !a->no_prune;
    opt.threads = a->threads > 0 ? a->threads : static_cast<int>((std::max)(1u, std::thread::hardware_concurrency()));
    opt.progress = basepoint_progress();
    exact::reset_decision_counters();
    const topology::CurveTopology topo(s.mesh());
    const std::vector<topology::GraphCycle> found =
        solve_each_kind<topology::GraphCycle>(spec, kinds, [&](Nontrivial k) { return topology::shortest_graph_cycle(s, k, opt); });
    Certification cert;
    cert.probabilistic = exact::decision_counters().probabilistic();
    auto cycle_json = [&](const topology::GraphCycle& c, Nontrivial k) {
      nlohmann::ordered_json j;
      j["kind"] = to_string(k);
      j["found"] = c.found;
      if (!c.found) return j;
      j["length"] = length_text(c.length, a->digits);
      const std::string ex = c.length.to_string();
      if (ex.size() <= 20000) j["length_exact"] = ex;
      j["length_bounds"] = {c.length_lower, c.length_upper};
      j["edges"] = c.halfedges.size();
      j["separating"] = c.separating;
      j["basepoint"] = c.basepoint;
      j["closing_edge"] = c.closing_edge;
      auto vs = nlohmann::ordered_json::array(), hs = nlohmann::ordered_json::array();
      for (Index h : c.halfedges) vs.push_back(s.mesh().origin(h)), hs.push_back(h);
      j["vertices"] = vs;
      j["halfedges"] = hs;
      j["homology"] = homology_json(topo, c.halfedges);
      j["stats"] = {{"basepoints", c.stats.basepoints},
                    {"vertices_reached", c.stats.vertices_reached},
                    {"exact_comparisons", c.stats.exact_comparisons},
                    {"seconds", c.stats.seconds}};
      return j;
    };
    nlohmann::ordered_json doc;
    doc["format"] = "systole-cycles";
    doc["version"] = 1;
    doc["file"] = spec;
    doc["on"] = "edge graph";
    doc["weights"] = a->unweighted ? "unit" : "edge length";
    doc["genus"] = topo.genus_at(0);
    doc["certification"] = cert.json();
    auto list = nlohmann::ordered_json::array();
    for (size_t i = 0; i < kinds.size(); ++i) list.push_back(cycle_json(found[i], kinds[i]));
    doc["cycles"] = list;
    if (!a->out.empty()) {
      const bool json_out = a->out.size() >= 5 && a->out.substr(a->out.size() - 5) == ".json";
      if (json_out) {
        outs.stage(a->out, doc.dump(1) + "\n");
      } else {
        io::MeshOutput m;
        for (const auto& c : found)
          if (c.found) m.polylines.push_back(polyline_of(s, c.halfedges));
        outs.stage(a->out, io::mesh_bytes(a->out, m));
      }
    }
    if (!a->png.empty()) {
      io::MeshOutput m = io::mesh_output(s);
      for (const auto& c : found)
        if (c.found) m.polylines.push_back(polyline_of(s, c.halfedges));
      outs.stage(a->png, io::png_bytes({m.positions, m.triangles, {}, m.polylines}));
    }
    if (a->json) {
      auto written = nlohmann::ordered_json::array();
      for (const std::string* o : {&a->out, &a->png})
        if (!o->empty()) written.push_back(*o);
      doc["outputs"] = written;
      std::cout << doc.dump(1) << "\n";
    } else {
      std::cout << "cycles of the edge graph of " << spec << " (genus " << topo.genus_at(0) << ", "
                << (a->unweighted ? "unit weights" : "exact edge lengths") << ")\n";
      for (size_t i = 0; i < kinds.size(); ++i) {
        const auto& c = found[i];
        if (!c.found) {
          std::cout << "  " << to_string(kinds[i]) << ": none (no " << to_string(kinds[i]) << " cycle on this surface)\n";
          continue;
        }
        std::cout << "  " << to_string(kinds[i]) << ": length " << length_text(c.length, a->digits) << ", " << c.halfedges.size()
                  << " edges" << (c.separating ? " (separating)" : "") << ", through vertex " << c.basepoint << "\n";
      }
      std::cout << "  " << cert.text() << "\n";
    }
    outs.commit();
    if (!a->json)
      for (const std::string* o : {&a->out, &a->png})
        if (!o->empty()) std::cout << "  wrote " << *o << "\n";
    return 0;
  };
}

Runner add_check_cycle(CLI::App& app) {
  auto* sub = app.add_subcommand("check-cycle", "Check a cycle file: closed, on the surface, of its kind, its length recomputed exactly");
  auto file = std::make_shared<std::string>(), cycle = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("FILE", *file, "the surface the cycle is on")->required();
  sub->add_option("CYCLE", *cycle, "cycle file (.json, as systole cycles -o writes)")->required();
  sub->add_flag("--json", *json, "print JSON on stdout");
  return [=]() {
    const geometry::Surface s = io::to_surface(read_any(*file));
    const HalfedgeMesh& m = s.mesh();
    std::ifstream f(*cycle);
    if (!f) throw IoError(*cycle + ": cannot be read");
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(f);
    } catch (const nlohmann::json::parse_error& e) {
      throw InvalidInput(*cycle + ": not JSON (" + std::string(e.what()) + ")");
    }
    // A file with several cycles (systole cycles -o) or one cycle object.
    std::vector<nlohmann::json> cycles;
    if (doc.is_object() && doc.contains("cycles") && doc["cycles"].is_array())
      for (const auto& c : doc["cycles"]) cycles.push_back(c);
    else if (doc.is_object())
      cycles.push_back(doc);
    else
      throw InvalidInput(*cycle + ": expected an object with \"vertices\" (or \"cycles\", a list of them)");
    const topology::CurveTopology topo(m);
    nlohmann::ordered_json report = nlohmann::ordered_json::array();
    bool all_ok = true;
    std::string failures;
    for (size_t i = 0; i < cycles.size(); ++i) {
      const nlohmann::json& c = cycles[i];
      const std::string where = *cycle + (cycles.size() > 1 ? ": cycle " + std::to_string(i) : "");
      if (c.contains("found") && c["found"].is_boolean() && !c["found"].get<bool>()) continue;
      std::vector<Index> walk;
      std::string problem;
      const bool geodesic = c.is_object() && c.contains("homotopic_walk") && c["homotopic_walk"].is_array();
      if (!c.is_object()) {
        problem = "a cycle must be an object with \"vertices\" or \"halfedges\"";
      } else if (geodesic || (c.contains("halfedges") && c["halfedges"].is_array())) {
        const char* key = geodesic ? "homotopic_walk" : "halfedges";
        for (const auto& h : c[key]) {
          if (!h.is_number_integer()) {
            problem = std::string("\"") + key + "\" holds a non-integer";
            break;
          }
          walk.push_back(h.get<Index>());
        }
      } else if (c.contains("vertices") && c["vertices"].is_array()) {
        std::vector<Index> vs;
        for (const auto& v : c["vertices"]) {
          if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() >= m.num_vertices()) {
            problem = "vertex " + v.dump() + " is not a vertex of the surface (it has " + std::to_string(m.num_vertices()) + ")";
            break;
          }
          vs.push_back(v.get<Index>());
        }
        for (size_t k = 0; k < vs.size() && problem.empty(); ++k) {
          const Index u = vs[k], w = vs[(k + 1) % vs.size()];
          Index step = mesh::kNone;
          int count = 0;
          for (Index h : m.outgoing(u))
            if (m.tip(h) == w) step = h, ++count;
          if (count == 0)
            problem = "vertices " + std::to_string(u) + " and " + std::to_string(w) + " (steps " + std::to_string(k) + ", " +
                      std::to_string((k + 1) % vs.size()) + ") are not joined by an edge";
          else if (count > 1)
            problem = "vertices " + std::to_string(u) + " and " + std::to_string(w) + " are joined by several edges: give \"halfedges\"";
          walk.push_back(step);
        }
      } else {
        problem = "no \"vertices\" or \"halfedges\" list";
      }
      if (problem.empty()) {
        try {
          topo.check_closed_walk(walk);
        } catch (const InvalidInput& e) {
          problem = e.what();
        }
      }
      nlohmann::ordered_json r;
      r["cycle"] = i;
      if (!problem.empty()) {
        r["valid"] = false;
        r["problem"] = problem;
        report.push_back(r);
        all_ok = false;
        failures += where + ": " + problem + "\n";
        continue;
      }
      const bool contractible = topo.contractible(walk), separating = topo.separating(walk);
      const bool unit =
          c.contains("weights") ? c["weights"] == "unit" : doc.is_object() && doc.contains("weights") && doc["weights"] == "unit";
      Expr length(0);
      for (Index h : walk) length += unit ? Expr(1) : s.length(HalfedgeMesh::edge(h));
      const exact::Enclosure en = exact::enclose(length, 64);
      r["valid"] = true;
      r["edges"] = walk.size();
      r["contractible"] = contractible;
      r["separating"] = separating;
      r["length"] = length.decimal(17);
      r["length_bounds"] = {en.lo, en.hi};
      std::string claim = c.contains("kind") && c["kind"].is_string() ? c["kind"].get<std::string>() : "";
      std::string verdict;
      if (claim == "noncontractible" && contractible) verdict = "it is contractible, not noncontractible";
      if (claim == "nonseparating" && separating) verdict = "it is separating, not nonseparating";
      if (geodesic) {
        r["length"] = "not recomputed: a closed geodesic's walk only gives its class";
        r.erase("length_bounds");
      }
      if (!geodesic && c.contains("length_bounds") && c["length_bounds"].is_array() && c["length_bounds"].size() == 2 &&
          c["length_bounds"][0].is_number() && c["length_bounds"][1].is_number()) {
        const double lo = c["length_bounds"][0].get<double>(), hi = c["length_bounds"][1].get<double>();
        if (en.hi < lo || en.lo > hi)
          verdict += std::string(verdict.empty() ? "" : "; ") + "its length " + length.decimal(17) + " is not within the claimed bounds";
      }
      if (!verdict.empty()) {
        r["valid"] = false;
        r["problem"] = verdict;
        all_ok = false;
        failures += where + ": " + verdict + "\n";
      }
      report.push_back(r);
    }
    if (*json) {
      nlohmann::ordered_json j;
      j["file"] = *file;
      j["cycle_file"] = *cycle;
      j["valid"] = all_ok;
      j["cycles"] = report;
      std::cout << j.dump(1) << "\n";
    } else {
      for (const auto& r : report) {
        std::cout << "cycle " << r["cycle"].get<size_t>() << ": ";
        if (!r["valid"].get<bool>() && !r.contains("edges")) {
          std::cout << "invalid: " << r["problem"].get<std::string>() << "\n";
          continue;
        }
        std::cout << "closed walk of " << r["edges"].get<size_t>() << " edges, "
                  << (r["contractible"].get<bool>() ? "contractible" : "noncontractible") << ", "
                  << (r["separating"].get<bool>() ? "separating" : "nonseparating") << ", length " << r["length"].get<std::string>()
                  << (r["valid"].get<bool>() ? "" : " — " + r["problem"].get<std::string>()) << "\n";
      }
    }
    if (!all_ok) {
      std::cerr << "systole check-cycle: " << failures;
      return 3;
    }
    return 0;
  };
}

}  // namespace systole::cli
