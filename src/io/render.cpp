#include "systole/io/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "systole/errors.hpp"
#include "systole/io/writers.hpp"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb/stb_image_write.h>

namespace systole::io {

namespace {
using V3 = std::array<double, 3>;

struct Camera {
  V3 right, up, toward;  // orthonormal; toward points at the viewer
  double scale = 1, cx = 0, cy = 0;
  V3 project(const V3& p) const {
    auto dot = [&](const V3& a) { return a[0] * p[0] + a[1] * p[1] + a[2] * p[2]; };
    return {dot(right), dot(up), dot(toward)};
  }
};

std::array<unsigned char, 3> colormap(double t) {
  // Dark blue → cyan → yellow → red, piecewise linear.
  static const double stops[5][3] = {{0.15, 0.20, 0.60}, {0.15, 0.65, 0.85}, {0.55, 0.85, 0.45}, {0.98, 0.80, 0.25}, {0.80, 0.15, 0.12}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  int i = std::min(3, static_cast<int>(t));
  double f = t - i;
  std::array<unsigned char, 3> c{};
  for (int k = 0; k < 3; ++k) c[static_cast<size_t>(k)] = static_cast<unsigned char>(255 * ((1 - f) * stops[i][k] + f * stops[i + 1][k]));
  return c;
}
}  // namespace

std::string png_bytes(const RenderScene& sc, const RenderOptions& opt) {
  const int W = opt.width, H = opt.height;
  const double az = opt.azimuth_degrees * M_PI / 180, el = opt.elevation_degrees * M_PI / 180;
  Camera cam;
  cam.toward = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  cam.right = {std::cos(az), 0, -std::sin(az)};
  cam.up = {-std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az)};
  // Fit the projected bounding box.
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, zlo = 1e300, zhi = -1e300;
  std::vector<V3> P(sc.positions.size());
  for (size_t i = 0; i < P.size(); ++i) {
    P[i] = cam.project(sc.positions[i]);
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], P[i][k]), hi[k] = std::max(hi[k], P[i][k]);
    zlo = std::min(zlo, P[i][2]), zhi = std::max(zhi, P[i][2]);
  }
  if (P.empty()) lo[0] = lo[1] = zlo = 0, hi[0] = hi[1] = zhi = 1;
  double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  double s = 0.92 * std::min(W, H) / span;
  auto px = [&](const V3& q) {
    return std::array<double, 3>{W / 2.0 + (q[0] - 0.5 * (lo[0] + hi[0])) * s, H / 2.0 - (q[1] - 0.5 * (lo[1] + hi[1])) * s, q[2]};
  };
  std::vector<unsigned char> img(static_cast<size_t>(W) * H * 3, 255);
  std::vector<double> depth(static_cast<size_t>(W) * H, -std::numeric_limits<double>::infinity());
  double smin = std::numeric_limits<double>::infinity(), smax = -smin;
  for (double v : sc.vertex_scalar)
    if (std::isfinite(v)) smin = std::min(smin, v), smax = std::max(smax, v);
  for (const auto& t : sc.triangles) {
    V3 a = px(P[static_cast<size_t>(t[0])]), b = px(P[static_cast<size_t>(t[1])]), c = px(P[static_cast<size_t>(t[2])]);
    // Shading from the 3D normal (two-sided).
    const V3 &A = sc.positions[static_cast<size_t>(t[0])], &B = sc.positions[static_cast<size_t>(t[1])],
             &C = sc.positions[static_cast<size_t>(t[2])];
    V3 u{B[0] - A[0], B[1] - A[1], B[2] - A[2]}, v{C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    V3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double shade = nl > 0 ? std::fabs(n[0] * cam.toward[0] + n[1] * cam.toward[1] + n[2] * cam.toward[2]) / nl : 1;
    shade = 0.35 + 0.65 * shade;
    double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area == 0) continue;
    int x0 = std::max(0, static_cast<int>(std::floor(std::min({a[0], b[0], c[0]})))),
        x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({a[0], b[0], c[0]})))),
        y0 = std::max(0, static_cast<int>(std::floor(std::min({a[1], b[1], c[1]})))),
        y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({a[1], b[1], c[1]}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        double X = x + 0.5, Y = y + 0.5;
        double w0 = ((b[0] - X) * (c[1] - Y) - (b[1] - Y) * (c[0] - X)) / area;
        double w1 = ((c[0] - X) * (a[1] - Y) - (c[1] - Y) * (a[0] - X)) / area;
        double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        double z = w0 * a[2] + w1 * b[2] + w2 * c[2];
        size_t k = static_cast<size_t>(y) * W + x;
        if (z <= depth[k]) continue;
        depth[k] = z;
        std::array<unsigned char, 3> col{205, 200, 190};
        if (!sc.vertex_scalar.empty()) {
          double f[3] = {sc.vertex_scalar[static_cast<size_t>(t[0])], sc.vertex_scalar[static_cast<size_t>(t[1])],
                         sc.vertex_scalar[static_cast<size_t>(t[2])]};
          if (std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2])) {
            double val = w0 * f[0] + w1 * f[1] + w2 * f[2];
            col = colormap(smax > smin ? (val - smin) / (smax - smin) : 0);
          } else {
            col = {150, 150, 150};
          }
        }
        for (int ch = 0; ch < 3; ++ch) img[3 * k + ch] = static_cast<unsigned char>(col[static_cast<size_t>(ch)] * shade);
      }
  }
  // Curves: depth-tested with a small bias towards the viewer.
  const double bias = 2e-3 * std::max(zhi - zlo, span);
  for (const auto& line : sc.polylines)
    for (size_t i = 0; i + 1 < line.size(); ++i) {
      V3 a = px(cam.project(line[i])), b = px(cam.project(line[i + 1]));
      int steps = static_cast<int>(std::ceil(std::max(std::fabs(b[0] - a[0]), std::fabs(b[1] - a[1])))) + 1;
      for (int j = 0; j <= steps; ++j) {
        double t = double(j) / steps;
        double X = a[0] + t * (b[0] - a[0]), Y = a[1] + t * (b[1] - a[1]), Z = a[2] + t * (b[2] - a[2]);
        // A 2-pixel-wide stroke, so curves stay visible on large pictures.
        for (int oy = 0; oy <= 1; ++oy)
          for (int ox = 0; ox <= 1; ++ox) {
            int x = static_cast<int>(X) + ox, y = static_cast<int>(Y) + oy;
            if (x < 0 || y < 0 || x >= W || y >= H) continue;
            size_t k = static_cast<size_t>(y) * W + x;
            if (Z + bias < depth[k]) continue;
            img[3 * k] = 170, img[3 * k + 1] = 20, img[3 * k + 2] = 30;
          }
      }
    }
  std::string bytes;
  auto sink = [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<char*>(data), size); };
  if (!stbi_write_png_to_func(sink, &bytes, W, H, 3, img.data(), W * 3)) throw IoError("could not encode the PNG");
  return bytes;
}

void write_png(const std::string& path, const RenderScene& scene, const RenderOptions& opt) {
  write_file_atomic(path, png_bytes(scene, opt));
}

}  // namespace systole::io
