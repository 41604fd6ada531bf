// Shared helpers of the benchmarks: meshes made larger in code (exact
// rational subdivisions) and forked measurements of CPU time and memory.
#pragma once
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "systole/io/mesh_data.hpp"

namespace systole::bench {
using mesh::Index;

/// 1-to-4 midpoint subdivision, exact (midpoints of rationals are rationals).
inline io::MeshData subdivide(const io::MeshData& in) {
  io::MeshData out;
  out.path = in.path + "+sub";
  out.positions = in.positions;
  std::map<std::pair<Index, Index>, Index> mid;
  auto m = [&](Index a, Index b) {
    auto k = std::minmax(a, b);
    auto it = mid.find(k);
    if (it != mid.end()) return it->second;
    geometry::Point3 p;
    for (int i = 0; i < 3; ++i) p[i] = (in.positions[a][i] + in.positions[b][i]) / 2;
    out.positions.push_back(p);
    return mid[k] = static_cast<Index>(out.positions.size() - 1);
  };
  for (auto& t : in.polygons) {
    Index a = t[0], b = t[1], c = t[2], ab = m(a, b), bc = m(b, c), ca = m(c, a);
    for (auto tri : {std::vector<Index>{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}}) {
      out.polygons.push_back(tri);
      out.polygon_lines.push_back(0);
    }
  }
  return out;
}

/// Loop subdivision (Loop 1987) of a closed or bordered triangle mesh, in
/// exact rationals (every weight is rational).
inline io::MeshData loop_subdivide(const io::MeshData& in) {
  using exact::Rational;
  using geometry::Point3;
  const size_t V = in.positions.size();
  std::map<std::pair<Index, Index>, std::vector<Index>> opposite;  // edge -> opposite corners
  for (auto& t : in.polygons)
    for (int k = 0; k < 3; ++k) opposite[std::minmax(t[k], t[(k + 1) % 3])].push_back(t[(k + 2) % 3]);
  std::vector<std::vector<Index>> nbr(V), border_nbr(V);
  for (auto& [e, opp] : opposite) {
    nbr[e.first].push_back(e.second), nbr[e.second].push_back(e.first);
    if (opp.size() == 1) border_nbr[e.first].push_back(e.second), border_nbr[e.second].push_back(e.first);
  }
  io::MeshData out;
  out.path = in.path + "+loop";
  out.positions.resize(V);
  auto comb = [&](std::initializer_list<std::pair<Rational, Index>> terms, Point3& p) {
    p = {Rational(0), Rational(0), Rational(0)};
    for (auto& [w, v] : terms)
      for (int i = 0; i < 3; ++i) p[i] += w * in.positions[v][i];
  };
  for (size_t v = 0; v < V; ++v) {
    Point3 p{Rational(0), Rational(0), Rational(0)};
    if (border_nbr[v].size() == 2) {
      comb({{Rational(3, 4), static_cast<Index>(v)}, {Rational(1, 8), border_nbr[v][0]}, {Rational(1, 8), border_nbr[v][1]}}, p);
    } else {
      long n = static_cast<long>(nbr[v].size());
      Rational beta = n == 3 ? Rational(3, 16) : Rational(3, 8 * n);
      for (int i = 0; i < 3; ++i) p[i] = (1 - n * beta) * in.positions[v][i];
      for (Index u : nbr[v])
        for (int i = 0; i < 3; ++i) p[i] += beta * in.positions[u][i];
    }
    out.positions[v] = p;
  }
  std::map<std::pair<Index, Index>, Index> mid;
  for (auto& [e, opp] : opposite) {
    Point3 p;
    if (opp.size() == 2)
      comb({{Rational(3, 8), e.first}, {Rational(3, 8), e.second}, {Rational(1, 8), opp[0]}, {Rational(1, 8), opp[1]}}, p);
    else
      comb({{Rational(1, 2), e.first}, {Rational(1, 2), e.second}}, p);
    out.positions.push_back(p);
    mid[e] = static_cast<Index>(out.positions.size() - 1);
  }
  for (auto& t : in.polygons) {
    Index a = t[0], b = t[1], c = t[2];
    Index ab = mid[std::minmax(a, b)], bc = mid[std::minmax(b, c)], ca = mid[std::minmax(c, a)];
    for (auto tri : {std::vector<Index>{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}}) {
      out.polygons.push_back(tri);
      out.polygon_lines.push_back(0);
    }
  }
  return out;
}

/// Every triangle split 1-to-3 at its centroid (makes skinny triangles).
inline io::MeshData split3(const io::MeshData& in) {
  io::MeshData out;
  out.path = in.path + "+split3";
  out.positions = in.positions;
  for (auto& t : in.polygons) {
    geometry::Point3 c;
    for (int i = 0; i < 3; ++i) c[i] = (in.positions[t[0]][i] + in.positions[t[1]][i] + in.positions[t[2]][i]) / 3;
    out.positions.push_back(c);
    Index m = static_cast<Index>(out.positions.size() - 1);
    for (int k = 0; k < 3; ++k) {
      out.polygons.push_back({t[k], t[(k + 1) % 3], m});
      out.polygon_lines.push_back(0);
    }
  }
  return out;
}

/// Applies "+sub", "+loop", "+split3" suffixes of a mesh name in order.
inline io::MeshData refine_by_name(io::MeshData md, const std::string& name) {
  size_t pos = name.find('+');
  while (pos != std::string::npos) {
    size_t next = name.find('+', pos + 1);
    std::string op = name.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
    if (op == "sub")
      md = subdivide(md);
    else if (op == "loop")
      md = loop_subdivide(md);
    else if (op == "split3")
      md = split3(md);
    else {
      std::fprintf(stderr, "unknown mesh operation +%s\n", op.c_str());
      std::exit(2);
    }
    pos = next;
  }
  return md;
}

/// Resident memory now (kB), from /proc/self/status.
inline long rss_kb(const char* field = "VmRSS:") {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::string(field).size());
  return 0;
}

struct Result {
  double cpu = -1;
  long rss_kb = 0;    // the child's peak resident memory
  long extra_kb = 0;  // its peak minus what it had at the start (inherited data)
  double value[4] = {0, 0, 0, 0};
  bool timed_out = false;
};

/// Returns the parent's freed heap to the system and leaves it in the state a
/// fresh process would hand its first allocation, before children are forked.
/// malloc_trim consolidates the free small chunks into glibc's unsorted bin,
/// and the first small allocation that misses the thread cache then sorts the
/// whole bin, writing a link into every free chunk. In a forked child each of
/// those writes is a copy-on-write fault: after fandisk and camel had been
/// built and freed, armadillo's children took 1700 of them (about 25 ms)
/// inside their first allocation. CGAL's child paid them while reading its
/// file, outside its clock; ours paid them inside. A burst of small
/// allocations here makes the parent do the sort, on pages that are its own.
inline void trim_and_settle_heap() {
  malloc_trim(0);
  constexpr int kBurst = 64;  // more than the thread cache holds of one size (7)
  void* p[kBurst];
  for (void*& q : p) {
    q = std::malloc(8);
    asm volatile("" : : "r"(q) : "memory");  // the compiler may not drop the pair
  }
  for (void* q : p) std::free(q);
}

/// The CPU clock a measurement counts from; a body restarts it after work
/// that is not part of the job (CGAL's reading of its input file).
inline std::clock_t& clock_start() {
  static std::clock_t c0 = 0;
  return c0;
}
inline void restart_clock() {
  clock_start() = std::clock();
}

/// Runs body(values) in a forked child with an optional time limit; body
/// fills up to four numbers to report and its CPU time is measured (from the
/// start, or from its last restart_clock()).
template <class F>
Result measure(F body, int limit_s) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    if (limit_s > 0) alarm(static_cast<unsigned>(limit_s));
    long start = rss_kb();
    double msg[7] = {0, 0, 0, 0, 0, 0, 0};
    restart_clock();
    body(msg + 2);
    msg[0] = double(std::clock() - clock_start()) / CLOCKS_PER_SEC;
    msg[1] = double(rss_kb("VmHWM:") - start);
    (void)!write(fd[1], msg, sizeof msg);
    _exit(0);
  }
  close(fd[1]);
  double msg[7] = {-1, 0, 0, 0, 0, 0, 0};
  ssize_t n = read(fd[0], msg, sizeof msg);
  close(fd[0]);
  int status = 0;
  struct rusage ru;
  wait4(pid, &status, 0, &ru);
  Result r;
  r.rss_kb = ru.ru_maxrss;
  if (n == static_cast<ssize_t>(sizeof msg)) {
    r.cpu = msg[0];
    r.extra_kb = static_cast<long>(msg[1]);
    for (int i = 0; i < 4; ++i) r.value[i] = msg[2 + i];
  } else {
    r.timed_out = true;
  }
  return r;
}

/// The better of two measurements of one job: the least CPU time (the
/// machine's noise only ever adds time) with the larger peak memory. An empty
/// (cpu < 0) or timed-out one gives way to the other.
inline Result best_of(const Result& a, const Result& b) {
  if (a.timed_out || a.cpu < 0) return b;
  if (b.timed_out || b.cpu < 0) return a;
  Result r = a.cpu <= b.cpu ? a : b;
  r.rss_kb = (std::max)(a.rss_kb, b.rss_kb);
  r.extra_kb = (std::max)(a.extra_kb, b.extra_kb);
  return r;
}

}  // namespace systole::bench
