#include "dynamics/trace_svg.h"

#include "core/atomic_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubule {
namespace {

// A "nice" tick step (1, 2 or 5 x 10^k) giving about `target` ticks over `range`.
double nice_step(double range, int target) {
  if (!(range > 0)) return 1.0;
  double raw = range / target;
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string length_trace_svg(const LengthTrace& trace, const std::string& title) {
  const double W = 900, H = 320, left = 60, right = 20, top = 30, bottom = 45;
  const double pw = W - left - right, ph = H - top - bottom;
  const auto& pts = trace.points;
  double t0 = pts.empty() ? 0.0 : pts.front().t_s, t1 = pts.empty() ? 1.0 : pts.back().t_s;
  if (!(t1 > t0)) t1 = t0 + 1.0;
  double lmax = 0.0;
  for (const auto& p : pts) lmax = std::max(lmax, p.length_um);
  if (!(lmax > 0)) lmax = 1.0;
  double ystep = nice_step(lmax, 5);
  lmax = std::ceil(lmax / ystep) * ystep;
  auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * pw; };
  auto Y = [&](double l) { return top + ph - l / lmax * ph; };

  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"18\" font-size=\"14\">{3}</text>\n",
      W, H, left, escape(title));
  // Axes and ticks.
  s += fmt::format("<g stroke=\"#444\" fill=\"none\"><path d=\"M{:.1f},{:.1f} V{:.1f} H{:.1f}\"/></g>\n", left, top,
                   top + ph, left + pw);
  double xstep = nice_step(t1 - t0, 8);
  for (double t = std::ceil(t0 / xstep) * xstep; t <= t1 + 1e-9; t += xstep) {
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#444\"/>"
                     "<text x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4:g}</text>\n",
                     X(t), top + ph, top + ph + 5, top + ph + 18, t);
  }
  for (double l = 0; l <= lmax + 1e-9; l += ystep) {
    s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>"
                     "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:g}</text>\n",
                     left, Y(l), left + pw, left - 6, Y(l) + 4, l);
  }
  s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">time (s)</text>\n", left + pw / 2, H - 8);
  s += fmt::format("<text transform=\"translate(14,{:.1f}) rotate(-90)\" text-anchor=\"middle\">length (um)</text>\n",
                   top + ph / 2);
  // Pieces, one polyline per run of the same phase.
  bool phases = trace.phases.size() == pts.size();
  std::size_t k = 0;
  while (k + 1 < pts.size()) {
    GrowthPhase p = phases ? trace.phases[k] : GrowthPhase::Growing;
    const char* colour = !phases ? "#1f4e99" : p == GrowthPhase::Growing ? "#2a9d3f" : p == GrowthPhase::Shrinking ? "#d62828" : "#888888";
    std::string d = fmt::format("M{:.2f},{:.2f}", X(pts[k].t_s), Y(pts[k].length_um));
    while (k + 1 < pts.size() && (!phases || trace.phases[k] == p)) {
      ++k;
      d += fmt::format(" L{:.2f},{:.2f}", X(pts[k].t_s), Y(pts[k].length_um));
    }
    s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", d, colour);
  }
  if (phases) {
    s += fmt::format("<g font-size=\"11\"><text x=\"{0:.1f}\" y=\"18\" fill=\"#2a9d3f\" text-anchor=\"end\">growing</text>"
                     "<text x=\"{1:.1f}\" y=\"18\" fill=\"#d62828\" text-anchor=\"end\">shrinking</text>"
                     "<text x=\"{2:.1f}\" y=\"18\" fill=\"#888888\" text-anchor=\"end\">paused</text></g>\n",
                     W - 150, W - 75, W - right);
  }
  s += "</svg>\n";
  return s;
}

std::string fit_report_svg(const FitReport& report, const std::string& title) {
  const double W = 900, panel_h = 230, left = 60, right = 20, head = 40, top = 22, bottom = 40;
  const std::size_t panels = std::min(report.microtubules.size(), kMaxFitPanels);
  const double H = head + panel_h * static_cast<double>(panels) + (report.microtubules.size() > panels ? 20 : 0);
  const double pw = W - left - right, ph = panel_h - top - bottom;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{2}\" y=\"18\" font-size=\"14\">{3}</text>\n"
      "<g font-size=\"11\"><text x=\"{4:.1f}\" y=\"34\" fill=\"#2a9d3f\" text-anchor=\"end\">growth</text>"
      "<text x=\"{5:.1f}\" y=\"34\" fill=\"#d62828\" text-anchor=\"end\">shrinkage</text>"
      "<text x=\"{6:.1f}\" y=\"34\" fill=\"#888888\" text-anchor=\"end\">pause</text>"
      "<text x=\"{7:.1f}\" y=\"34\" fill=\"#999999\" text-anchor=\"end\">data</text></g>\n",
      W, H, left, escape(title), W - 190, W - 110, W - 60, W - right);
  for (std::size_t m = 0; m < panels; ++m) {
    const FittedMicrotubule& mt = report.microtubules[m];
    const double y0 = head + panel_h * static_cast<double>(m);
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, lmax = 0.0;
    for (const auto& p : mt.data) {
      t0 = std::min(t0, p.t_s);
      t1 = std::max(t1, p.t_s);
      lmax = std::max(lmax, p.length_um);
    }
    for (const auto& e : mt.events) lmax = std::max({lmax, e.l0_um, e.l1_um});
    if (!(t1 > t0)) t1 = t0 + 1.0;
    if (!(lmax > 0)) lmax = 1.0;
    double ystep = nice_step(lmax, 4);
    lmax = std::ceil(lmax / ystep) * ystep;
    auto X = [&](double t) { return left + (t - t0) / (t1 - t0) * pw; };
    auto Y = [&](double l) { return y0 + top + ph - std::max(0.0, l) / lmax * ph; };
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", left, y0 + 14,
                     escape(mt.id.empty() ? std::string("trace") : "microtubule " + mt.id));
    s += fmt::format("<path d=\"M{:.1f},{:.1f} V{:.1f} H{:.1f}\" stroke=\"#444\" fill=\"none\"/>\n", left, y0 + top,
                     y0 + top + ph, left + pw);
    double xstep = nice_step(t1 - t0, 8);
    for (double t = std::ceil(t0 / xstep) * xstep; t <= t1 + 1e-9; t += xstep)
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:g}</text>\n", X(t), y0 + top + ph + 15, t);
    for (double l = 0; l <= lmax + 1e-9; l += ystep)
      s += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#eee\"/>"
                       "<text x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5:g}</text>\n",
                       left, Y(l), left + pw, left - 6, Y(l) + 4, l);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">time (s)</text>\n", left + pw / 2,
                     y0 + panel_h - 8);
    s += fmt::format("<text transform=\"translate(14,{:.1f}) rotate(-90)\" text-anchor=\"middle\">length (um)</text>\n",
                     y0 + top + ph / 2);
    // The data: points while they stay apart, else a thin line.
    if (mt.data.size() <= 3000) {
      s += "<g fill=\"#999999\">";
      for (const auto& p : mt.data) s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.3\"/>", X(p.t_s), Y(p.length_um));
      s += "</g>\n";
    } else {
      std::string d;
      for (const auto& p : mt.data) d += fmt::format("{}{:.1f},{:.1f}", d.empty() ? "M" : " L", X(p.t_s), Y(p.length_um));
      s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"#bbbbbb\" stroke-width=\"0.6\"/>\n", d);
    }
    int number = 0;
    for (const auto& e : mt.events) {
      const char* colour = e.phase == GrowthPhase::Growing ? "#2a9d3f" : e.phase == GrowthPhase::Shrinking ? "#d62828" : "#888888";
      s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                       X(e.t0_s), Y(e.l0_um), X(e.t1_s), Y(e.l1_um), colour);
      if (e.phase == GrowthPhase::Paused) continue;
      ++number;
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"9\" fill=\"{}\" text-anchor=\"middle\">{}</text>\n",
                       0.5 * (X(e.t0_s) + X(e.t1_s)), std::min(Y(e.l0_um), Y(e.l1_um)) - 3, colour, number);
    }
  }
  if (report.microtubules.size() > panels)
    s += fmt::format("<text x=\"{}\" y=\"{:.1f}\">and {} more microtubules, not drawn</text>\n", left, H - 6,
                     report.microtubules.size() - panels);
  s += "</svg>\n";
  return s;
}

void write_length_trace_svg(const LengthTrace& trace, const std::string& title, const std::filesystem::path& path) {
  write_file_atomically(path, length_trace_svg(trace, title));
}

}  // namespace tubule
