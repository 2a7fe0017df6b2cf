#include "fiber/fiber_output.h"

#include "core/error.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace tubule {
namespace {

template <class F>
void for_each_sample(const Fiber& f, double step_nm, F&& body) {
  TUBULE_CHECK(step_nm > 0.0);
  auto n = static_cast<std::int64_t>(std::floor(f.length_nm() / step_nm + 1e-9));
  std::int64_t index = 0;
  for (std::int64_t i = 0; i <= n; ++i) body(index++, std::min(f.length_nm(), step_nm * static_cast<double>(i)));
  if (step_nm * static_cast<double>(n) < f.length_nm() - 1e-6) body(index, f.length_nm());
}

struct View {
  int a, b;              // world axes shown horizontally and vertically
  const char* label;
  double x0, y0, w, h;   // panel in SVG units
};

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace

std::string fibers_csv(const FiberNetwork& net, double t, double step_nm) {
  std::string out = "fiber,index,s_um,x_um,y_um,z_um\n";
  for (const Fiber& f : net.fibers) {
    Fiber posed = f.posed(t);
    for_each_sample(posed, step_nm, [&](std::int64_t index, double s) {
      DVec3 p = posed.sample(s).position_nm / 1000.0;
      out += fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f}\n", f.id, index, s / 1000.0, p.x, p.y, p.z);
    });
  }
  return out;
}

std::string fibers_svg(const FiberNetwork& net, double t, double step_nm) {
  // World bounds (nm): the compartment's, or the fibers' when it is unbounded.
  Aabb box = net.compartment.bounds();
  std::vector<Fiber> posed;
  posed.reserve(net.fibers.size());
  for (const Fiber& f : net.fibers) posed.push_back(f.posed(t));
  if (!net.compartment.bounded()) {
    box.lo = DVec3(1e300);
    box.hi = DVec3(-1e300);
    for (const Fiber& f : posed)
      for_each_sample(f, step_nm, [&](std::int64_t, double s) {
        DVec3 p = f.sample(s).position_nm;
        box.lo = glm::min(box.lo, p);
        box.hi = glm::max(box.hi, p);
      });
    if (posed.empty()) box = Aabb{DVec3(-1000.0), DVec3(1000.0)};
  }
  DVec3 ext = glm::max(box.hi - box.lo, DVec3(1.0));
  const double gap = 40.0, margin = 30.0;
  const double scale = 900.0 / std::max(ext.x + ext.y, ext.y + ext.z);  // SVG units per nm
  std::array<View, 3> views = {{
      {0, 1, "top (x right, y up)", margin, margin, ext.x * scale, ext.y * scale},
      {0, 2, "front (x right, z up)", margin, margin + ext.y * scale + gap, ext.x * scale, ext.z * scale},
      {1, 2, "side (y right, z up)", margin + ext.x * scale + gap, margin + ext.y * scale + gap, ext.y * scale,
       ext.z * scale},
  }};
  double width = margin * 2 + (ext.x + ext.y) * scale + gap;
  double height = margin * 2 + (ext.y + ext.z) * scale + gap + 20.0;
  auto px = [&](const View& v, double world) { return v.x0 + (world - box.lo[v.a]) * scale; };
  auto py = [&](const View& v, double world) { return v.y0 + v.h - (world - box.lo[v.b]) * scale; };

  std::string out = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.1f} {:.1f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height, width, height);
  out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{} fibers at t = {:g} s; {}</text>\n", margin, height - 8.0,
                     net.fibers.size(), t, net.compartment.describe());
  for (const View& v : views) {
    out += fmt::format("<g><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" "
                       "stroke=\"#ddd\"/><text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#666\">{}</text>\n",
                       v.x0, v.y0, v.w, v.h, v.x0, v.y0 - 6.0, v.label);
    // Compartment outline.
    auto ellipse = [&](const Compartment::Ellipsoid& e, const char* style) {
      out += fmt::format("<ellipse cx=\"{:.2f}\" cy=\"{:.2f}\" rx=\"{:.2f}\" ry=\"{:.2f}\" fill=\"none\" {}/>\n",
                         px(v, e.center_nm[v.a]), py(v, e.center_nm[v.b]), e.radii_nm[v.a] * scale,
                         e.radii_nm[v.b] * scale, style);
    };
    std::visit(Overloaded{
                   [](const Compartment::Unbounded&) {},
                   [&](const Compartment::Box& b) {
                     out += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"none\" "
                                        "stroke=\"#333\"/>\n",
                                        px(v, b.center_nm[v.a] - b.half_size_nm[v.a]),
                                        py(v, b.center_nm[v.b] + b.half_size_nm[v.b]), 2 * b.half_size_nm[v.a] * scale,
                                        2 * b.half_size_nm[v.b] * scale);
                   },
                   [&](const Compartment::Ellipsoid& e) { ellipse(e, "stroke=\"#333\""); },
                   [&](const Compartment::Shell& s) {
                     ellipse(s.outer, "stroke=\"#333\"");
                     ellipse(s.inner, "stroke=\"#888\" stroke-dasharray=\"4 3\"");
                   },
                   [&](const Compartment::Mask& m) {
                     // Outline of the projection: edges between projected-inside and outside cells.
                     const VoxelMask& k = *m.mask;
                     std::int64_t size[3] = {k.size_x, k.size_y, k.size_z};
                     std::int64_t na = size[v.a], nb = size[v.b];
                     std::vector<std::uint8_t> proj(static_cast<std::size_t>(na * nb), 0);
                     for (std::int64_t z = 0; z < k.size_z; ++z)
                       for (std::int64_t y = 0; y < k.size_y; ++y)
                         for (std::int64_t x = 0; x < k.size_x; ++x)
                           if (k.at(x, y, z)) {
                             std::int64_t idx[3] = {x, y, z};
                             proj[static_cast<std::size_t>(idx[v.b] * na + idx[v.a])] = 1;
                           }
                     auto in = [&](std::int64_t i, std::int64_t j) {
                       return i >= 0 && j >= 0 && i < na && j < nb && proj[static_cast<std::size_t>(j * na + i)];
                     };
                     double va = k.voxel_nm[v.a], vb = k.voxel_nm[v.b];
                     double oa = k.origin_nm[v.a], ob = k.origin_nm[v.b];
                     std::string d;
                     for (std::int64_t j = 0; j <= nb; ++j)
                       for (std::int64_t i = 0; i < na; ++i)
                         if (in(i, j) != in(i, j - 1))
                           d += fmt::format("M{:.1f} {:.1f}H{:.1f}", px(v, oa + i * va), py(v, ob + j * vb),
                                            px(v, oa + (i + 1) * va));
                     for (std::int64_t i = 0; i <= na; ++i)
                       for (std::int64_t j = 0; j < nb; ++j)
                         if (in(i, j) != in(i - 1, j))
                           d += fmt::format("M{:.1f} {:.1f}V{:.1f}", px(v, oa + i * va), py(v, ob + j * vb),
                                            py(v, ob + (j + 1) * vb));
                     out += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"#333\"/>\n", d);
                   },
               },
               net.compartment.shape());
    // Fibers, coloured by index.
    for (std::size_t n = 0; n < posed.size(); ++n) {
      const Fiber& f = posed[n];
      std::string pts;
      for_each_sample(f, std::max(step_nm, 50.0), [&](std::int64_t, double s) {
        DVec3 p = f.sample(s).position_nm;
        pts += fmt::format("{:.1f},{:.1f} ", px(v, p[v.a]), py(v, p[v.b]));
      });
      double hue = std::fmod(137.508 * static_cast<double>(n), 360.0);
      out += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"hsl({:.0f},70%,40%)\" stroke-width=\"0.8\" "
                         "stroke-opacity=\"0.8\"/>\n",
                         pts, hue);
    }
    out += "</g>\n";
  }
  // Scale bar: 5 um (or 1 um for small scenes).
  double bar_um = std::max(ext.x, ext.y) > 8000.0 ? 5.0 : 1.0;
  out += fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"black\" stroke-width=\"2\"/>"
                     "<text x=\"{:.1f}\" y=\"{:.1f}\">{:g} um</text>\n",
                     width - margin - bar_um * 1000 * scale, height - 12.0, width - margin, height - 12.0,
                     width - margin - bar_um * 1000 * scale, height - 16.0, bar_um);
  out += "</svg>\n";
  return out;
}

}  // namespace tubule
