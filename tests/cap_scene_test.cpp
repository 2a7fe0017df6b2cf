// The dynamic-microtubule scenes: the example scenes read, round-trip and evaluate; scene errors for the
// length source point at the right key or at the trace's own line; `tubule simulate` and `tubule fit`
// from the command line.
#include "core/error.h"
#include "dynamics/fit.h"
#include "dynamics/trace_csv.h"
#include "model/model.h"
#include "scene/scene_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sys/wait.h>

namespace tubule {
namespace {

TEST(CapScenes, ExampleScenesReadRoundTripAndEvaluate) {
  for (const char* name : {"growing.toml", "shrinking.toml", "catastrophe-rescue.toml", "aster-dynamic.toml"}) {
    SCOPED_TRACE(name);
    SceneReadResult r = read_scene_file(test::scenes_dir() / name);
    ASSERT_TRUE(r.scene.microtubules.has_value());
    Scene again = read_scene_string(write_scene_string(r.scene), (test::scenes_dir() / "again.toml").string()).scene;
    EXPECT_TRUE(again == r.scene);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front().to_string();
    Model m = build_model(r.scene);
    for (double t : {0.0, 0.5 * r.scene.scene.duration_s}) {
      Frame f = evaluate(m, t);
      ASSERT_GT(f.size(), 1000u);
      std::size_t cap = 0;
      for (std::size_t k = 0; k < f.size(); ++k) cap += f.phase[k] == Phase::Cap;
      EXPECT_GT(cap, 0u);
    }
  }
}

TEST(CapScenes, AsterMicrotubulesEachHaveTheirOwnHistory) {
  Model m = build_model(read_scene_file(test::scenes_dir() / "aster-dynamic.toml").scene);
  ASSERT_TRUE(m.microtubules);
  ASSERT_EQ(m.microtubules->microtubules.size(), 100u);
  // Each history its own: no two share an event time (many simply stall at the fiber end throughout).
  std::set<double> events;
  std::size_t count = 0;
  for (const auto& mt : m.microtubules->microtubules) {
    const auto& pts = mt.length.points();
    for (std::size_t k = 1; k + 1 < pts.size(); ++k, ++count) events.insert(pts[k].t_s);
  }
  EXPECT_GT(count, 20u);
  EXPECT_EQ(events.size(), count);
  Frame f = evaluate(m, 10.0);
  std::set<int> ids(f.mt.begin(), f.mt.end());
  EXPECT_EQ(ids.size(), 100u);
}

TEST(CapScenes, TheMeasuredTraceDrivesCatastropheAndRescue) {
  Model m = build_model(read_scene_file(test::scenes_dir() / "catastrophe-rescue.toml").scene);
  const CapMicrotubule& mt = m.microtubules->microtubules[0];
  EXPECT_EQ(mt.length.phase(20.0), GrowthPhase::Growing);
  EXPECT_EQ(mt.length.phase(32.0), GrowthPhase::Shrinking);
  EXPECT_EQ(mt.length.phase(40.0), GrowthPhase::Growing);
  EXPECT_EQ(mt.blend.at(25.0), 0.0);
  EXPECT_EQ(mt.blend.at(33.0), 1.0);
  EXPECT_EQ(mt.blend.at(44.0), 0.0);
}

TEST(CapScenes, LengthSourceErrorsNameTheKeyOrTheTraceLine) {
  std::string base = "[scene]\nduration_s = 2\n[microtubules]\n[microtubules.dynamics]\n";
  std::string e = test::scene_errors(base + "preset = \"cassimeris1988-invitro\"\n");
  EXPECT_NE(e.find("scene.toml:5:10: 'microtubules.dynamics.preset' = \"cassimeris1988-invitro\" is not known"),
            std::string::npos) << e;
  EXPECT_NE(e.find("did you mean \"cassimeris1988-invivo\""), std::string::npos) << e;
  SceneReadResult both = read_scene_string(base + "preset = \"rusan2001-mitosis\"\nrescue_per_s = 0.1\n", "scene.toml");
  ASSERT_EQ(both.warnings.size(), 1u);
  EXPECT_NE(both.warnings[0].to_string().find(
                "scene.toml:6:16: 'microtubules.dynamics.rescue_per_s' is ignored: 'microtubules.dynamics.preset' = "
                "\"rusan2001-mitosis\" gives the rates"),
            std::string::npos)
      << both.warnings[0].to_string();
  e = test::scene_errors(base + "catastrophe_per_s = -0.5\n");
  EXPECT_NE(e.find("scene.toml:5:21: 'microtubules.dynamics.catastrophe_per_s' = -0.5 is out of range"), std::string::npos)
      << e;
  e = test::scene_errors(base + "source = \"measured\"\n");
  EXPECT_NE(e.find("needs 'microtubules.dynamics.trace_csv'"), std::string::npos) << e;
  auto dir = std::filesystem::temp_directory_path() / "tubule_cap_scene_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "bad.csv") << "time_s,length_um\n0,1\n1,2\n0.5,3\n";
  e = test::scene_errors(base + "source = \"measured\"\ntrace_csv = \"bad.csv\"\n", (dir / "s.toml").string());
  EXPECT_NE(e.find("bad.csv:4:1: times must increase"), std::string::npos) << e;
  std::ofstream(dir / "short.csv") << "time_s,length_um\n0,1\n1,1.5\n";
  SceneReadResult ok = read_scene_string(base + "source = \"measured\"\ntrace_csv = \"short.csv\"\n", (dir / "s.toml").string());
  ASSERT_EQ(ok.warnings.size(), 1u);
  EXPECT_NE(ok.warnings[0].message.find("the trace covers 0 to 1 s and the animation 0 to 2 s"), std::string::npos);
}

using test::RunResult;
RunResult run(const std::string& args) { return test::run_tubule(args); }

TEST(CapScenes, SimulateThenFitFromTheCommandLine) {
  auto dir = std::filesystem::temp_directory_path();
  auto csv = dir / "tubule_sim_trace.csv", svg = dir / "tubule_sim_trace.svg";
  RunResult s = run("simulate --growth-um-per-min 6 --shrink-um-per-min 18 --catastrophe-per-s 0.05 --rescue-per-s 0.1 "
                    "--initial-length-um 5 --duration-s 7200 --seed 2020 -o " + csv.string() + " --svg " + svg.string());
  ASSERT_EQ(s.status, 0) << s.output;
  EXPECT_TRUE(std::filesystem::exists(svg));
  LengthTrace t = read_length_trace_csv(csv);
  EXPECT_EQ(t.points.size(), 7201u);
  RunResult f = run("fit " + csv.string() + " --json");
  ASSERT_EQ(f.status, 0) << f.output;
  // The four rates within 15 % (the JSON's numbers, read back).
  auto number = [&](const std::string& key) {
    std::size_t at = f.output.find("\"" + key + "\": ");
    return at == std::string::npos ? -1.0 : std::stod(f.output.substr(at + key.size() + 4));
  };
  EXPECT_NEAR(number("growth_um_per_min"), 6.0, 0.9) << f.output;
  EXPECT_NEAR(number("shrink_um_per_min"), 18.0, 2.7) << f.output;
  EXPECT_NEAR(number("catastrophe_per_s"), 0.05, 0.0075) << f.output;
  EXPECT_NEAR(number("rescue_per_s"), 0.1, 0.015) << f.output;
  RunResult bad = run("simulate --growth-um-per-min 6 --shrink-um-per-min 18 --catastrophe-per-s -1 --rescue-per-s 0.1");
  EXPECT_NE(bad.status, 0);  // CLI11's ValidationError: the option's own range
  EXPECT_NE(bad.output.find("--catastrophe-per-s: -1 is out of range: allowed 0 to 1000"), std::string::npos)
      << bad.output;
  RunResult none = run("simulate --duration-s 10");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.output.find("give --preset NAME"), std::string::npos);
  RunResult list = run("simulate --list-presets");
  EXPECT_NE(list.output.find("Cassimeris, Pryer & Salmon 1988"), std::string::npos);
  // 10^7 s sampled every 0.1 ms: 10^11 samples, terabytes. Refused before simulating, with a file not
  // written.
  std::filesystem::path huge = std::filesystem::temp_directory_path() / "tubule_simulate_huge.csv";
  RunResult dense =
      run("simulate --preset cassimeris1988-invivo --duration-s 1e7 --sample-s 0.0001 -o " + huge.string());
  EXPECT_EQ(dense.status, 1);
  EXPECT_NE(dense.output.find("--sample-s 0.0001: 1e+11 samples over --duration-s 10000000 need about"),
            std::string::npos)
      << dense.output;
  EXPECT_FALSE(std::filesystem::exists(huge));
}

}  // namespace
}  // namespace tubule
