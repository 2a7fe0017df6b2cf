// Cytosim in (fiber/cytosim.h): the report reader on the real report in ../shared/data/cytosim and on
// the layouts of other Cytosim versions, and scenes/cytosim-aster.toml: each microtubule's axis passes
// within a nanometre of its Cytosim fiber's vertices at the report times, its length is the fiber's,
// fibers that appear or vanish are born and die, and plus-end states give the phase.
#include "fiber/cytosim.h"
#include "cap/microtubules.h"
#include "core/colour.h"
#include "export/json_text.h"
#include "export/simularium.h"
#include "model/model.h"
#include "scene/scene_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

namespace tubule {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.diagnostics().front().to_string();
  }
  return "";
}

TEST(Cytosim, ReadsTheSharedReport) {
  CytosimReport r = read_cytosim_points(test::data_file("cytosim/aster_pull3D_fiber_points.txt"));
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(r.frames[1].time, 0.05);
  EXPECT_DOUBLE_EQ(r.frames[2].time, 0.1);
  ASSERT_EQ(r.fibers.size(), 5u);
  EXPECT_EQ(r.fibers[0].class_name, "f1");
  EXPECT_EQ(r.fibers[0].id, 1);
  EXPECT_EQ(r.fibers[3].class_name, "f2");
  EXPECT_EQ(r.fibers[3].id, 13);
  // Fiber 1: 5, 6, then 5 vertices; its first vertex in frame 0.
  ASSERT_EQ(r.fibers[0].states.size(), 3u);
  EXPECT_EQ(r.fibers[0].states[0].points.size(), 5u);
  EXPECT_EQ(r.fibers[0].states[1].points.size(), 6u);
  EXPECT_EQ(r.fibers[0].states[2].points.size(), 5u);
  EXPECT_DOUBLE_EQ(r.fibers[0].states[0].points[0].x, 0.3693);
  EXPECT_DOUBLE_EQ(r.fibers[0].states[0].points[0].z, 0.1678);
  EXPECT_EQ(select_cytosim_classes(r, "f2").size(), 2u);
  EXPECT_NE(error_of([&] { select_cytosim_classes(r, "f1 f9"); }).find("'f9' is not in the report"), std::string::npos);
}

// An older layout: `% id` header, no curvature, no times, `% end report`, a 2D run.
TEST(Cytosim, ReadsOlderLayouts) {
  const char* text =
      "% frame 0\n% report fiber:points\n% id posX posY\n% fiber f0:1:228\n1 0 0\n1 1 0\n1 2 0.5\n% end report\n"
      "% frame 1\n% id posX posY\n% fiber f0:1:228\n1 0 0\n1 1.1 0\n% fiber f0:2:9\n2 5 5\n2 5 6\n% end report\n";
  CytosimReport r = parse_cytosim_points(text, "old.txt");
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_FALSE(r.frames[0].has_time);
  ASSERT_EQ(r.fibers.size(), 2u);
  EXPECT_EQ(r.fibers[0].states[0].points.size(), 3u);
  EXPECT_DOUBLE_EQ(r.fibers[0].states[0].points[2].y, 0.5);
  EXPECT_DOUBLE_EQ(r.fibers[0].states[0].points[2].z, 0.0);
  EXPECT_EQ(r.fibers[1].states.front().frame, 1u);
  CytosimSettings s;
  s.frame_interval_s = 0.5;
  EXPECT_DOUBLE_EQ(cytosim_frame_time(r, 1, s), 0.5);
}

TEST(Cytosim, MalformedReportsAreErrorsAtTheirLine) {
  auto err = [](const char* text) { return error_of([&] { parse_cytosim_points(text, "r.txt"); }); };
  EXPECT_EQ(err("% frame 0\n% fiber f1:1\n1 0 0 0\n1 1 nan 0\n"), "r.txt:4: column 3: 'nan' is not a finite number");
  EXPECT_EQ(err("% frame 0\n1 0 0 0\n"),
            "r.txt:2: a vertex row outside a fiber: vertex rows follow a '% fiber CLASS:ID' "
            "line (got '1 0 0 0')");
  EXPECT_EQ(err("% frame 0\n% fiber f1:1\n2 0 0 0\n"), "r.txt:3: the vertex row's identity '2' is not the fiber's, 1");
  EXPECT_EQ(err("% frame 0\n% fiber f1:1\n1 0 0 0\n% end\n"),
            "r.txt:4: fiber 1 (from line 2) has 1 vertex: a fiber needs at least two");
  EXPECT_EQ(err("% frame 0\n% fiber f1:1\n1 0 0 0\n"), "r.txt:3: fiber 1 (from line 2) has 1 vertex: a fiber needs at least two");
  EXPECT_EQ(err("% frame 1\n% time 1\n% frame 0\n"), "r.txt:3: frame 0 after frame 1: frame numbers must increase");
  EXPECT_EQ(err("% frame 0\n% time 1\n% fiber f1:1\n1 0 0 0\n1 1 0 0\n% frame 1\n% time 1\n"),
            "r.txt:7: time 1 is not after the previous frame's time 1: times must increase");
  EXPECT_EQ(err("% frame 0\n% fiber f1\n"),
            "r.txt:2: '% fiber' needs the fiber's CLASS:ID, e.g. '% fiber f1:0001 0.1' "
            "(got '% fiber f1')");
  EXPECT_EQ(err("% frame 0\n% fiber f1:1\n1 0 0 1e300\n"),
            "r.txt:3: column 4: 1e+300 is out of range (at most 1e+06 in size)");
  EXPECT_EQ(err(""), "r.txt: no frame: a Cytosim 'report fiber:points' starts each frame with '% frame N'");
  EXPECT_EQ(err("% frame 0\n% identity posX posY posZ curvature\n% fiber f1:1\n1 0 0 0\n"),
            "r.txt:4: a vertex row has 4 columns; expected 5 (identity, 3 coordinates, curvature)");
}

// The report's fibers over time as microtubules: the axis at each report time passes through every
// vertex (within 1 nm), the length is the spline's, the tip is the last vertex.
TEST(Cytosim, MicrotubulesFollowTheFibersVerticesAtReportTimes) {
  SceneReadResult read = read_scene_file(test::scenes_dir() / "cytosim-aster.toml");
  Model model = build_model(read.scene);
  ASSERT_TRUE(model.microtubules);
  CytosimReport r = read_cytosim_points(test::data_file("cytosim/aster_pull3D_fiber_points.txt"));
  const auto& mts = model.microtubules->microtubules;
  ASSERT_EQ(mts.size(), 3u);  // the f1 fibers (cytosim_classes), the first three of the report
  const double scale = read.scene.fibers->cytosim_time_scale;
  double worst = 0.0, worst_tip = 0.0;
  int checked = 0;
  for (std::size_t k = 0; k < mts.size(); ++k) {
    for (const CytosimFiberState& st : r.fibers[k].states) {
      const double t = r.frames[st.frame].time * scale;
      std::vector<DVec3> p;
      for (const DVec3& q : st.points) p.push_back(q * 1000.0);
      Fiber spline = Fiber::through_points(p);
      for (std::size_t v = 0; v < p.size(); ++v) {
        const double s = spline.control_point_s_nm()[v];
        worst = std::max(worst, glm::length(mts[k].fiber.sample(s, t).position_nm - p[v]));
        ++checked;
      }
      EXPECT_NEAR(mts[k].length.length_um(t) * 1000.0, spline.length_nm(), 1e-6);
      worst_tip = std::max(worst_tip, glm::length(microtubule_end_nm(model, k, t) - p.back()));
    }
  }
  EXPECT_EQ(checked, 14 + 14 + 11);  // the f1 fibers' vertices in frames 0, 1, 2
  EXPECT_LT(worst, 1.0) << "nm from a Cytosim vertex";
  EXPECT_LT(worst_tip, 1.0) << "nm from the plus-end vertex";
  // Between report frames the axis moves continuously: half a frame later no vertex jumps.
  const double mid = 0.025 * scale;
  const DVec3 a = mts[0].fiber.sample(0.0, mid - 1e-3).position_nm,
              b = mts[0].fiber.sample(0.0, mid + 1e-3).position_nm;
  EXPECT_LT(glm::length(a - b), 1.0);
  // Fiber 1 grows a segment (phase growing), then loses it (shrinking).
  EXPECT_EQ(mts[0].length.phase(0.5 * 0.05 * scale), GrowthPhase::Growing);
  EXPECT_EQ(mts[0].length.phase(1.5 * 0.05 * scale), GrowthPhase::Shrinking);
}

// The assembled lattice follows the moving fiber: at a report time every assembled monomer lies at the
// tube's radius (about 11 nm) from the axis near its arc length, however far the fiber moved.
TEST(Cytosim, TheLatticeFollowsTheFiber) {
  SceneReadResult read = read_scene_file(test::scenes_dir() / "cytosim-aster.toml");
  read.scene.microtubules->lattice.noise_amplitude_nm = 0.0;  // the lattice's own bending, off
  Model model = build_model(read.scene);
  const double t = 0.05 * read.scene.fibers->cytosim_time_scale;
  Frame f = evaluate(model, t);
  const CapMicrotubule& mt = model.microtubules->microtubules[0];
  int checked = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f.mt[i] != 0 || f.phase[i] != Phase::Assembled) continue;
    double best = 1e30;
    for (double s = 0.0; s <= mt.fiber.length_nm(); s += 1.0)
      best = std::min(best, glm::length(DVec3(f.position(i)) - mt.fiber.sample(s, t).position_nm));
    EXPECT_NEAR(best, mt.lattice.geometry().radius_nm, 1.0);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// Born and die; plus-end states from `report fiber:end`.
TEST(Cytosim, FibersAreBornAndDieAndTakeTheirEndStates) {
  const char* points =
      "% frame 0\n% time 0\n% fiber f1:1 0.1\n1 0 0 0\n1 0.1 0 0\n1 0.2 0 0\n"
      "% frame 1\n% time 1\n% fiber f1:1 0.1\n1 0 0 0\n1 0.1 0 0\n% fiber f1:2 0.1\n2 0 1 0\n2 0 1.1 0\n"
      "% frame 2\n% time 2\n% fiber f1:2 0.1\n2 0 1 0\n2 0 1.1 0\n2 0 1.2 0\n% end\n";
  CytosimReport r = parse_cytosim_points(points, "p.txt");
  const char* ends =
      "% frame 0\n% class identity length stateP posPX posPY posPZ dirPX dirPY dirPZ\n1 1 0.2 4 0.2 0 0 1 0 0\n"
      "% frame 1\n1 1 0.1 4 0.1 0 0 1 0 0\n1 2 0.1 1 0 1.1 0 0 1 0\n% frame 2\n1 2 0.2 0 0 1.2 0 0 1 0\n";
  parse_cytosim_ends(ends, "e.txt", r);
  EXPECT_EQ(r.fibers[0].states[0].plus_end_state, 4);
  EXPECT_EQ(r.fibers[1].states[0].plus_end_state, 1);
  FiberNetwork net = build_cytosim_network(r, {});
  ASSERT_EQ(net.fibers.size(), 2u);
  LengthTrack a = length_track_of(net.lengths[0]), b = length_track_of(net.lengths[1]);
  EXPECT_NEAR(a.length_um(0.0), 0.2, 1e-3);
  EXPECT_NEAR(a.length_um(2.0), 0.0, 1e-12);  // died after frame 1
  EXPECT_EQ(a.phase(0.5), GrowthPhase::Shrinking);
  EXPECT_NEAR(b.length_um(0.0), 0.0, 1e-12);  // born in frame 1
  EXPECT_NEAR(b.length_um(1.0), 0.1, 1e-3);
  EXPECT_EQ(b.phase(0.5), GrowthPhase::Growing);
  EXPECT_EQ(b.phase(1.5), GrowthPhase::Growing);  // plus end green in frame 1
  EXPECT_EQ(net.source_ids[1], 2);
  EXPECT_EQ(error_of([&] { parse_cytosim_ends("% frame 7\n", "e.txt", r); }),
            "e.txt:1: frame 7 is not a frame of the points report p.txt");
  EXPECT_EQ(error_of([&] { parse_cytosim_ends("% frame 0\n1 9 0.2 4 0 0 0 1 0 0\n", "e.txt", r); }),
            "e.txt:2: fiber 9 is not in the points report p.txt");
}

// The memory check of a Cytosim scene counts the report's fibers (one microtubule each, at most) and
// its longest fiber; more microtubules than fibers is a warning naming the report.
TEST(Cytosim, MoreMicrotubulesThanTheReportsFibersIsAWarning) {
  const std::string scene =
      "[fibers]\nsource = \"cytosim\"\ncytosim_report = \"" + test::data_file("cytosim/aster_pull3D_fiber_points.txt").string() +
      "\"\ncytosim_classes = \"f1\"\n[microtubules]\nlayout = \"network\"\ncount = ";
  SceneReadResult three = read_scene_string(scene + "3\n", "a.toml");
  EXPECT_TRUE(three.warnings.empty()) << three.warnings.front().to_string();
  SceneReadResult five = read_scene_string(scene + "5\n", "a.toml");
  ASSERT_EQ(five.warnings.size(), 1u);
  EXPECT_NE(five.warnings[0].to_string().find("a.toml:7:9: 'microtubules.count' = 5 is more than the 3 fibers (of the "
                                              "classes taken) of 'fibers.cytosim_report'"),
            std::string::npos)
      << five.warnings[0].to_string();
  // 100,000 microtubules on three fibers are three microtubules: they fit in memory (as 100,000 of
  // fibers.max_length_um, a key of random walks, they would not).
  EXPECT_EQ(read_scene_string(scene + "100000\n", "a.toml").warnings.size(), 1u);
}

// The Simularium export of the aster: typeMapping's CSS colours are the sRGB encoding of the linear
// colours (the viewer reads "#rrggbb" as sRGB), not the linear values scaled to 255.
TEST(Simularium, TypeColoursAreSrgbEncoded) {
  EXPECT_EQ(linear_to_srgb8(0.0f), 0);
  EXPECT_EQ(linear_to_srgb8(0.002f), 7);  // the linear toe: 12.92 x
  EXPECT_EQ(linear_to_srgb8(0.5f), 188);
  EXPECT_EQ(linear_to_srgb8(1.0f), 255);
  EXPECT_EQ(linear_to_srgb8(2.0f), 255);
  SceneReadResult read = read_scene_file(test::scenes_dir() / "cytosim-aster.toml");
  Model model = build_model(read.scene);
  SimulariumOptions o;  // frame 0 only
  o.growing_colour = Vec3(0.5f);
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "tubule_colours_test.simularium";
  write_simularium(path, model, o, estimate_simularium(model, o));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(path);
  auto colour_of = [&](const std::string& type) {
    const std::string name = "\"name\":\"" + type + "\"";
    const std::size_t at = text.str().find(name);
    if (at == std::string::npos) return std::string("(no type ") + type + ")";
    const std::size_t c = text.str().find("\"color\":\"", at);
    return c == std::string::npos ? std::string("(no colour)") : text.str().substr(c + 9, 7);
  };
  EXPECT_EQ(colour_of("microtubule#growing"), "#bcbcbc");    // linear 0.5 grey
  EXPECT_EQ(colour_of("microtubule#shrinking"), "#7cadf6");  // linear (0.20, 0.42, 0.92), the default blue
  EXPECT_EQ(colour_of("microtubule#paused"), "#e1dac4");     // linear (0.75, 0.70, 0.55)
  EXPECT_EQ(colour_of("tubulin#GTP"), "#f9e56c");            // linear (0.95, 0.78, 0.15), the default yellow
  // The title (the scene's file name) is a JSON string: quotes, backslashes and control characters escaped.
  EXPECT_EQ(json_quoted("a\"b\\c\x01\n"), "\"a\\\"b\\\\c\\u0001\\u000a\"");
}

}  // namespace
}  // namespace tubule
