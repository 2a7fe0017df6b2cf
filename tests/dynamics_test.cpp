// The dynamics layer: length tracks, the trace reader's errors, the two-state simulator against the
// Dogterom-Leibler theory, the fit, and the hydrolysis profile.
#include "core/error.h"
#include "dynamics/fit.h"
#include "dynamics/hydrolysis.h"
#include "dynamics/instability.h"
#include "dynamics/length_track.h"
#include "dynamics/trace_csv.h"
#include "dynamics/trace_svg.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tubule {
namespace {

std::string error_text(const InputError& e) {
  std::string s;
  for (const auto& d : e.diagnostics()) s += d.to_string() + "\n";
  return s;
}

// Parses `csv` expecting an InputError; returns its text.
std::string csv_error(const std::string& csv) {
  try {
    parse_length_trace_csv(csv, "trace.csv");
  } catch (const InputError& e) {
    return error_text(e);
  }
  ADD_FAILURE() << "no error for:\n" << csv;
  return "";
}

TEST(LengthTrack, PiecewiseLinearWithPhasesAndClamping) {
  LengthTrack lt = LengthTrack::from_points({{0, 1.0}, {10, 3.0}, {20, 3.0}, {25, 0.5}});
  EXPECT_DOUBLE_EQ(lt.length_um(5), 2.0);
  EXPECT_DOUBLE_EQ(lt.sample(5).speed_um_per_s, 0.2);
  EXPECT_EQ(lt.phase(5), GrowthPhase::Growing);
  EXPECT_EQ(lt.phase(15), GrowthPhase::Paused);
  EXPECT_EQ(lt.phase(22), GrowthPhase::Shrinking);
  EXPECT_DOUBLE_EQ(lt.length_um(-3), 1.0);  // clamped before the data
  EXPECT_DOUBLE_EQ(lt.length_um(99), 0.5);  // and after
  EXPECT_TRUE(lt.covers(0, 25));
  EXPECT_FALSE(lt.covers(0, 26));
  EXPECT_DOUBLE_EQ(lt.max_length_um(), 3.0);
}

TEST(LengthTrack, SmoothInterpolationStaysWithinTheKnotsAndKeepsThePhase) {
  LengthTrack lt = LengthTrack::from_points({{0, 0.0}, {10, 3.0}, {12, 3.1}, {20, 0.0}}, Interp::Smooth);
  for (double t = 0; t <= 20; t += 0.05) {
    LengthSample s = lt.sample(t);
    EXPECT_GE(s.length_um, 0.0);
    EXPECT_LE(s.length_um, 3.1 + 1e-12);
    if (t > 12.05) {
      EXPECT_EQ(s.phase, GrowthPhase::Shrinking) << t;
    }
    if (t > 0.05 && t < 11.95) {
      EXPECT_EQ(s.phase, GrowthPhase::Growing) << t;
      EXPECT_GE(s.speed_um_per_s, 0.0) << t;
    }
  }
}

TEST(ShapeBlend, RampsOverTheTransitionTimeAndHoldsThroughPauses) {
  // Grow to 10 s, pause to 12 s, shrink to 20 s, grow again.
  LengthTrack lt = LengthTrack::from_points({{0, 1.0}, {10, 3.0}, {12, 3.0}, {20, 1.0}, {30, 2.0}});
  ShapeBlend b(lt, 2.0);
  EXPECT_EQ(b.at(5), 0.0);
  EXPECT_EQ(b.at(11), 0.0);  // a pause keeps the growing shape
  EXPECT_DOUBLE_EQ(b.at(13), 0.5);
  EXPECT_DOUBLE_EQ(b.at(14), 1.0);
  EXPECT_TRUE(b.shrinking_end(13));
  EXPECT_FALSE(b.shrinking_end(11));
  EXPECT_DOUBLE_EQ(b.at(21), 0.5);
  EXPECT_EQ(b.at(25), 0.0);
  double prev = b.at(0);
  for (double t = 0; t < 30; t += 1.0 / 30.0) {
    double w = b.at(t);
    EXPECT_LE(std::abs(w - prev), 1.0 / 30.0 / 2.0 + 1e-12) << t;  // never faster than 1 / transition_s
    prev = w;
  }
  // A switch back before the ramp ends turns around from where the weight is.
  LengthTrack quick = LengthTrack::from_points({{0, 1.0}, {10, 3.0}, {10.5, 2.5}, {20, 3.5}});
  ShapeBlend q(quick, 2.0);
  EXPECT_DOUBLE_EQ(q.at(10.5), 0.25);
  EXPECT_DOUBLE_EQ(q.at(10.75), 0.125);
  EXPECT_EQ(q.at(11.0), 0.0);
}

TEST(TraceCsv, ReadsWithOrWithoutHeaderAndPhase) {
  LengthTrace a = parse_length_trace_csv("# comment\ntime_s,length_um\n0,1.5\n1, 2\r\n2,2.5 # note\n", "a.csv");
  ASSERT_EQ(a.points.size(), 3u);
  EXPECT_DOUBLE_EQ(a.points[1].length_um, 2.0);
  EXPECT_TRUE(a.phases.empty());
  LengthTrace b = parse_length_trace_csv("0,1,growing\n1,2,shrinking\n", "b.csv");
  ASSERT_EQ(b.phases.size(), 2u);
  EXPECT_EQ(b.phases[1], GrowthPhase::Shrinking);
  LengthTrace c = parse_length_trace_csv(length_trace_csv(b, "two\nlines"), "c.csv");
  EXPECT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.phases, b.phases);
}

TEST(TraceCsv, BadInputIsReportedWithItsLine) {
  EXPECT_NE(csv_error("time_s,length_um\n0,1\n2,1\n1,1\n").find("trace.csv:4:1: times must increase"), std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\n0,1\n0,2\n").find("trace.csv:3:1: times must increase"), std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\n0,1\n,2\n").find("trace.csv:3:1: time_s is missing"), std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\n0,1\n1,\n").find("trace.csv:3:3: length_um is missing"), std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\n0,1\n1,-0.5\n").find("trace.csv:3:3: length_um = -0.5 is negative"),
            std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\n0,1\n1,2.5um\n").find("trace.csv:3:3: length_um must be a number, got '2.5um'"),
            std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\nten,1\n").find("trace.csv:2:1: time_s must be a number, got 'ten'"),
            std::string::npos);
  EXPECT_NE(csv_error("time_s,length_um\n0,1,2\n").find("trace.csv:2:1: expected 2 columns"), std::string::npos);
  EXPECT_NE(csv_error("time,len\n0,1\n").find("trace.csv:1:1: the header must be"), std::string::npos);
  EXPECT_NE(csv_error("0,1,sleeping\n").find("phase must be"), std::string::npos);
  EXPECT_NE(csv_error("# nothing\n").find("no data rows"), std::string::npos);
  EXPECT_NE(csv_error("0,nan\n").find("must be a number"), std::string::npos);
  // Every bad line is reported, not just the first.
  std::string all = csv_error("time_s,length_um\n0,1\n1,x\n2,-1\n");
  EXPECT_NE(all.find(":3:"), std::string::npos);
  EXPECT_NE(all.find(":4:"), std::string::npos);
  EXPECT_THROW(read_length_trace_csv("/nonexistent/trace.csv"), InputError);
}

TEST(Instability, NegativeOrNonFiniteRatesAreUserErrors) {
  InstabilityParams p;
  p.catastrophe_per_s = -0.1;
  p.growth_um_per_min = std::nan("");
  std::vector<std::string> problems;
  validate_instability(p, problems, "dynamics.");
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("dynamics.growth_um_per_min"), std::string::npos);
  EXPECT_NE(problems[1].find("dynamics.catastrophe_per_s = -0.1 must be >= 0"), std::string::npos);
  problems.clear();
  validate_instability(InstabilityParams{}, problems);
  EXPECT_TRUE(problems.empty());
}

TEST(Instability, PresetsAreTheCitedValues) {
  const InstabilityPreset* c = find_instability_preset("cassimeris1988-invivo");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->params.growth_um_per_min, 7.2);
  EXPECT_EQ(c->params.shrink_um_per_min, 17.3);
  EXPECT_EQ(c->params.catastrophe_per_s, 0.014);
  EXPECT_EQ(c->params.rescue_per_s, 0.044);
  EXPECT_FALSE(bounded(c->params));  // SCIENCE.md: J = +1.3 um/min
  EXPECT_NEAR(drift_um_per_s(c->params) * 60.0, 1.3, 0.05);
  const InstabilityPreset* m = find_instability_preset("rusan2001-mitosis");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(bounded(m->params));
  EXPECT_NEAR(mean_length_um(m->params), 5.1, 0.1);  // SCIENCE.md: <L> ~ 5.1 um
  for (const char* name : {"walker1988-invitro", "rusan2001-interphase"}) EXPECT_NE(find_instability_preset(name), nullptr);
  EXPECT_EQ(find_instability_preset("nope"), nullptr);
  // Interphase: 73.5% of the time paused (Rusan 2001).
  const InstabilityParams& i = find_instability_preset("rusan2001-interphase")->params;
  double ratio = i.pause_per_s * i.pause_mean_s;
  EXPECT_NEAR(ratio / (1.0 + ratio), 0.735, 1e-9);
}

TEST(Instability, SameStreamSameTraceAndTheKnotsAreTheEvents) {
  InstabilityParams p = find_instability_preset("rusan2001-mitosis")->params;
  RandomStream a(7, 1, 3, Purpose::Dynamics), b(7, 1, 3, Purpose::Dynamics), c(7, 1, 4, Purpose::Dynamics);
  LengthTrace ta = simulate_instability(p, 600, a), tb = simulate_instability(p, 600, b),
              tc = simulate_instability(p, 600, c);
  ASSERT_EQ(ta.points.size(), tb.points.size());
  for (std::size_t k = 0; k < ta.points.size(); ++k) EXPECT_EQ(ta.points[k].length_um, tb.points[k].length_um);
  EXPECT_NE(ta.points.size(), tc.points.size());
  EXPECT_EQ(ta.points.front().t_s, 0.0);
  EXPECT_EQ(ta.points.back().t_s, 600.0);
  // Each piece moves at its phase's speed, lengths stay >= 0.
  for (std::size_t k = 0; k + 1 < ta.points.size(); ++k) {
    double dt = ta.points[k + 1].t_s - ta.points[k].t_s;
    double v = dt > 0 ? (ta.points[k + 1].length_um - ta.points[k].length_um) / dt * 60.0 : 0.0;
    EXPECT_GE(ta.points[k].length_um, 0.0);
    if (dt <= 1e-9) continue;
    switch (ta.phases[k]) {
      case GrowthPhase::Growing: EXPECT_NEAR(v, 7.2, 1e-6); break;
      case GrowthPhase::Shrinking: EXPECT_NEAR(v, -17.3, 1e-6); break;
      case GrowthPhase::Paused: EXPECT_NEAR(v, 0.0, 1e-9); break;
    }
  }
}

TEST(Instability, BoundedPopulationMatchesDogteromLeibler) {
  // Rusan 2001 mitotic rates (bounded, <L> ~ 5.1 um), no pauses, regrowth at once from zero length:
  // the reflecting boundary of Dogterom & Leibler 1993.
  InstabilityParams p;
  p.growth_um_per_min = 7.2;
  p.shrink_um_per_min = 17.3;
  p.catastrophe_per_s = 0.028;
  p.rescue_per_s = 0.011;
  p.warmup_s = 600.0;  // start from the stationary distribution
  ASSERT_TRUE(bounded(p));
  TraceStatistics all;
  for (std::uint64_t m = 0; m < 200; ++m) {
    RandomStream rng(11, 2, m, Purpose::Dynamics);
    all.add(trace_statistics(simulate_instability(p, 3600.0, rng)));
  }
  double theory = mean_length_um(p);
  EXPECT_NEAR(all.mean_length_um(), theory, 0.1 * theory);
  double fcat = static_cast<double>(all.catastrophes) / all.time_growing_s;
  double fres = static_cast<double>(all.rescues) / all.time_shrinking_s;
  EXPECT_NEAR(fcat, p.catastrophe_per_s, 0.1 * p.catastrophe_per_s);
  EXPECT_NEAR(fres, p.rescue_per_s, 0.1 * p.rescue_per_s);
  EXPECT_GT(all.nucleations, 0);
  // Pauses that resume the interrupted state leave the length distribution as it is.
  p.pause_per_s = 0.02;
  p.pause_mean_s = 5.0;
  TraceStatistics paused;
  for (std::uint64_t m = 0; m < 200; ++m) {
    RandomStream rng(12, 2, m, Purpose::Dynamics);
    paused.add(trace_statistics(simulate_instability(p, 3600.0, rng)));
  }
  EXPECT_NEAR(paused.mean_length_um(), theory, 0.1 * theory);
  EXPECT_NEAR(paused.time_paused_s / paused.duration_s, 0.1 / 1.1, 0.02);  // rate * mean / (1 + rate * mean)
  EXPECT_NEAR(static_cast<double>(paused.catastrophes) / paused.time_growing_s, p.catastrophe_per_s,
              0.1 * p.catastrophe_per_s);
}

TEST(Instability, MaxLengthStallsGrowthUntilACatastrophe) {
  InstabilityParams p = find_instability_preset("cassimeris1988-invivo")->params;
  p.max_length_um = 4.0;
  RandomStream rng(3, 0, 0, Purpose::Dynamics);
  LengthTrace tr = simulate_instability(p, 3600, rng);
  bool stalled = false;
  for (std::size_t k = 0; k < tr.points.size(); ++k) {
    EXPECT_LE(tr.points[k].length_um, 4.0);
    if (tr.points[k].length_um == 4.0 && tr.phases[k] == GrowthPhase::Paused) stalled = true;
  }
  EXPECT_TRUE(stalled);
}

TEST(Hydrolysis, GtpCapThenARegionThenGdpAndNoCapWhenShrinking) {
  HydrolysisProfile h{100.0, 50.0};  // GTP to 75 nm, GDP from 125 nm
  EXPECT_EQ(beta_nucleotide(0.0, false, h, 0.5f), Nucleotide::Gtp);
  EXPECT_EQ(beta_nucleotide(75.0, false, h, 0.0f), Nucleotide::Gtp);
  EXPECT_EQ(beta_nucleotide(125.0, false, h, 0.0f), Nucleotide::Gdp);
  EXPECT_EQ(beta_nucleotide(100.0, false, h, 0.4f), Nucleotide::Gdp);  // half hydrolysed at the cap's length
  EXPECT_EQ(beta_nucleotide(100.0, false, h, 0.6f), Nucleotide::Gtp);
  EXPECT_EQ(beta_nucleotide(10.0, true, h, 0.5f), Nucleotide::Gdp);
  // Across many betas, the GDP fraction rises linearly through the region.
  RandomStream rng(1);
  int gdp = 0;
  for (int k = 0; k < 10000; ++k) gdp += beta_nucleotide(85.0, false, h, static_cast<float>(rng.uniform())) == Nucleotide::Gdp;
  EXPECT_NEAR(gdp / 10000.0, 0.2, 0.02);
  // No cap: a plain GDP lattice behind the tip.
  HydrolysisProfile none{0.0, 200.0};
  EXPECT_EQ(beta_nucleotide(1.0, false, none, 0.99f), Nucleotide::Gdp);
}

TEST(Hydrolysis, TheDefaultCapHoldsTheCitedCountOfGtpTubulins) {
  // Seetapun, Castle & Odde 2012: ~750 GTP-tubulins in the cap of a growing end in cells. Expected count
  // over 13 protofilaments of dimers 8.1 nm apart (Baker & Amos 1978), each GTP with the profile's
  // probability.
  HydrolysisProfile h;
  double expected = 0.0;
  for (int k = 0; k < 1000; ++k) {
    int gtp = 0;
    for (int u = 0; u < 100; ++u)
      gtp += beta_nucleotide(k * 8.1, false, h, (static_cast<float>(u) + 0.5f) / 100.0f) == Nucleotide::Gtp;
    expected += 13.0 * gtp / 100.0;
  }
  EXPECT_NEAR(expected, 750.0, 30.0);  // a region starting at the cap's end gave ~890
}

TEST(TraceSvg, PlotsEveryPhase) {
  LengthTrace t;
  t.points = {{0, 0}, {10, 1}, {12, 1}, {20, 0.2}};
  t.phases = {GrowthPhase::Growing, GrowthPhase::Paused, GrowthPhase::Shrinking, GrowthPhase::Shrinking};
  std::string svg = length_trace_svg(t, "a < b");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("#2a9d3f"), std::string::npos);
  EXPECT_NE(svg.find("#d62828"), std::string::npos);
  EXPECT_NE(svg.find("a &lt; b"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

}  // namespace
}  // namespace tubule
