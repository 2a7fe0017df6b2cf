#include "scene/scene_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace tubule {
namespace {

std::vector<std::filesystem::path> example_scenes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(test::scenes_dir()))
    if (e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> errors_of(const std::string& toml) {
  try {
    read_scene_string(toml, "test.toml");
  } catch (const InputError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics()) out.push_back(d.to_string());
    return out;
  }
  return {};
}

bool contains(const std::vector<std::string>& errors, const std::string& text) {
  for (const auto& e : errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

const char* kMinimal = R"(
[assembly]
count = 10
[[assembly.state]]
kind = "scatter"
[[assembly.state]]
kind = "sphere"
[[assembly.transition]]
end_s = 2.0
)";

TEST(SceneFiles, EveryExampleSceneValidates) {
  auto scenes = example_scenes();
  ASSERT_GE(scenes.size(), 4u);
  for (const auto& p : scenes) {
    SCOPED_TRACE(p.string());
    EXPECT_NO_THROW(read_scene_file(p));
  }
}

TEST(SceneFiles, WriteThenReadKeepsEveryValue) {
  for (const auto& p : example_scenes()) {
    SCOPED_TRACE(p.string());
    Scene a = read_scene_file(p).scene;
    std::string text = write_scene_string(a);
    // Named beside the original, so data files relative to the scene (masks, traces) are found.
    Scene b = read_scene_string(text, (p.parent_path() / "rewritten.toml").string()).scene;
    EXPECT_TRUE(a == b) << text;
    EXPECT_EQ(text, write_scene_string(b));  // the written form is a fixed point
  }
}

TEST(SceneFiles, KeyframedTracksRoundTrip) {
  std::string toml = std::string(kMinimal) + R"(
[[assembly.state]]
kind = "sphere"
radius_nm = { keys = [[0.0, 40.0], [1.5, 60.25], [3.0, 0.1]], interp = "smooth" }
spin_deg_per_s = { keys = [[0.0, 0.0], [2.0, 90.0]], interp = "step" }
[[assembly.transition]]
start_s = 2.0
end_s = 3.0
)";
  Scene a = read_scene_string(toml, "t.toml").scene;
  const auto& sphere = std::get<SphereStateParams>(a.assembly->states[2]);
  ASSERT_TRUE(sphere.radius_nm.animated());
  EXPECT_EQ(sphere.radius_nm.track.interp(), Interp::Smooth);
  EXPECT_DOUBLE_EQ(sphere.radius_nm.at(1.5), 60.25);
  Scene b = read_scene_string(write_scene_string(a), "again.toml").scene;
  EXPECT_TRUE(a == b);
}

TEST(SceneFiles, CameraBookmarksRoundTripAndAreChecked) {
  std::string toml = std::string(kMinimal) + R"(
[[camera.bookmark]]
name = "the seam"
position_x_nm = 40.5
target_z_nm = 12.0
fov_deg = 30.0
[[camera.bookmark]]
name = "from above"
position_z_nm = 300.0
up_y = 1.0
up_z = 0.0
)";
  Scene a = read_scene_string(toml, "t.toml").scene;
  ASSERT_EQ(a.camera.bookmark.size(), 2u);
  EXPECT_EQ(a.camera.bookmark[0].name, "the seam");
  EXPECT_EQ(a.camera.bookmark[0].position_x_nm, 40.5);
  EXPECT_EQ(a.camera.bookmark[0].position_y_nm, -100.0);  // the default
  EXPECT_EQ(a.camera.bookmark[1].up_y, 1.0);
  std::string text = write_scene_string(a);
  EXPECT_NE(text.find("[[camera.bookmark]]"), std::string::npos) << text;
  Scene b = read_scene_string(text, "again.toml").scene;
  EXPECT_TRUE(a == b) << text;

  auto errors = errors_of(std::string(kMinimal) + R"(
[[camera.bookmark]]
name = "a"
[[camera.bookmark]]
name = "a"
position_y_nm = 0.0
)");
  ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
  EXPECT_TRUE(contains(errors, "test.toml:13:1: 'camera.bookmark[1]' (\"a\") looks at its own position"));
  EXPECT_TRUE(
      contains(errors, "test.toml:14:8: 'camera.bookmark[1].name' = \"a\" is also the name of camera.bookmark[0]"));
}

TEST(SceneErrors, UnknownKeyNamesPositionAndSuggestion) {
  auto errors = errors_of("[scene]\nfps = 24\ndurationn_s = 3\n" + std::string(kMinimal));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "test.toml:3:1: unknown key 'durationn_s' (did you mean 'duration_s'?)");
}

TEST(SceneErrors, AllErrorsOfAFileAreReportedAtOnce) {
  auto errors = errors_of(R"([scene]
fps = 500
colour = "red"
[assembly]
count = "many"
[[assembly.state]]
kind = "scater"
[[assembly.state]]
kind = "sphere"
radius_nm = -3
[[assembly.transition]]
order = "bottomup"
)");
  EXPECT_EQ(errors.size(), 6u);
  EXPECT_TRUE(contains(errors, "test.toml:2:7: 'scene.fps' = 500 is out of range: allowed [1, 240] 1/s"));
  EXPECT_TRUE(contains(errors, "test.toml:3:1: unknown key 'colour'"));
  EXPECT_TRUE(contains(errors, "test.toml:5:9: 'assembly.count' must be an integer, got a string"));
  EXPECT_TRUE(contains(errors, "(did you mean \"scatter\"?)"));
  EXPECT_TRUE(contains(errors, "'assembly.state[1].radius_nm' = -3 is out of range: allowed [0, 1000000] nm"));
  EXPECT_TRUE(contains(errors, "test.toml:12:9: 'assembly.transition[0].order' = \"bottomup\" is not allowed: one of "
                               "\"together\", \"random\", \"bottom_up\" (did you mean \"bottom_up\"?)"));
}

TEST(SceneErrors, TracksAreChecked) {
  std::string base = std::string(kMinimal);
  auto errors = errors_of(base + R"(
[[assembly.state]]
kind = "sphere"
radius_nm = { keys = [[1.0, 5.0], [0.5, 8.0]] }
spin_deg_per_s = { keys = [[0.0, 1e9]], interp = "cubic" }
)");
  EXPECT_TRUE(contains(errors, "must be in time order: 0.5 s comes after 1 s")) << ::testing::PrintToString(errors);
  EXPECT_TRUE(contains(errors, "'assembly.state[2].spin_deg_per_s.interp' must be")) << ::testing::PrintToString(errors);
  EXPECT_TRUE(contains(errors, "'assembly.state[2].spin_deg_per_s' = 1000000000 is out of range")) << ::testing::PrintToString(errors);
}

TEST(SceneErrors, CrossKeyChecksPointAtTheKey) {
  auto errors = errors_of(R"(
[assembly]
count = 10
[[assembly.state]]
kind = "scatter"
[[assembly.state]]
kind = "sphere"
[[assembly.transition]]
start_s = 2.0
end_s = 1.0
)");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "test.toml:10:9: 'assembly.transition[0].end_s' = 1 must not be before start_s = 2");
  auto missing = errors_of("[assembly]\n[[assembly.state]]\nkind = \"scatter\"\n[[assembly.state]]\nkind = \"sphere\"\n");
  EXPECT_TRUE(contains(missing, "needs 1 [[assembly.transition]] tables, found 0"));
  EXPECT_TRUE(contains(errors_of("[scene]\nfps = 30\n"), "nothing to animate"));
}

TEST(SceneErrors, TheFollowedMicrotubuleMustExist) {
  auto errors = errors_of("[microtubules]\ncount = 3\n[camera]\nfollow_microtubule = 3\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "test.toml:4:22: 'camera.follow_microtubule' = 3 names no microtubule: there are 3 (0 to 2)");
  auto none = errors_of("[dna]\n[camera]\nfollow_microtubule = 0\n");
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(contains(none, "the scene has no [microtubules] to follow"));
  EXPECT_TRUE(errors_of("[microtubules]\ncount = 3\n[camera]\nfollow_microtubule = 2\n").empty());
  EXPECT_TRUE(contains(errors_of("[microtubules]\n[camera]\nfollow_microtubule = -2\n"), "out of range"));
}

TEST(SceneErrors, AScaleBeyondTheMachinesMemoryIsRefusedNamingTheKeys) {
  // 100,000 microtubules of 1 mm: 3e11 monomers, terabytes, on any machine (validate_memory.h). A clear
  // error instead of a process the system kills after minutes.
  auto errors = errors_of("[microtubules]\ncount = 100000\nlayout = \"aster\"\nfiber_length_um = 1000.0\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_TRUE(contains(errors,
                       "test.toml:2:9: 'microtubules.count' = 100000: microtubules up to 1000 um long hold up to "
                       "3.2e+11 tubulin monomers"));
  EXPECT_TRUE(contains(errors, "make 'microtubules.count' or 'microtubules.fiber_length_um' about"));
  // 100,000 stochastic histories of a day after 10^6 s of warm-up: about 100 GiB.
  auto histories = errors_of(
      "[scene]\nduration_s = 86400.0\n[microtubules]\ncount = 100000\n"
      "[microtubules.dynamics]\nwarmup_s = 1000000.0\n");
  EXPECT_TRUE(
      contains(histories, "test.toml:4:9: 'microtubules.count' = 100000: stochastic histories of 1.09e+06 s each"));
  // A fiber network of 10^6 walks of 10 cm: the same, at its own keys.
  auto fibers = errors_of("[fibers]\ncount = 1000000\nmax_length_um = 100000.0\n");
  ASSERT_EQ(fibers.size(), 1u);
  EXPECT_TRUE(
      contains(fibers, "test.toml:2:9: 'fibers.count' = 1000000: fibers up to 100000 um long, 1e+11 um in all"));
  EXPECT_TRUE(contains(fibers, "make 'fibers.count' or 'fibers.max_length_um' about"));
  // The benchmark's cell (300 x 30 um, 28.8 M monomers) is well within.
  EXPECT_NO_THROW(read_scene_file(test::source_dir() / "bench" / "cell-300.toml"));
}

TEST(SceneErrors, SwappedThresholdsAreWarnedOfAtTheKeyGiven) {
  auto warnings_of = [](const std::string& toml) {
    std::vector<std::string> out;
    for (const Diagnostic& d : read_scene_string(toml, "test.toml").warnings) out.push_back(d.to_string());
    return out;
  };
  const std::string dna = "[dna]\n";
  auto lod = warnings_of(dna + "[molecule]\nlod_beads_below_px = 100.0\n");
  ASSERT_EQ(lod.size(), 1u);
  EXPECT_EQ(lod[0],
            "test.toml:3:22: 'molecule.lod_beads_below_px' = 100 is above 'molecule.lod_residues_below_px' = 60: "
            "the levels between them are never drawn (the thresholds go from the finest level down: residues, "
            "beads, blob)");
  auto blend = warnings_of(dna + "[render]\ncolour_blend_start_nm = 9000.0\n");
  ASSERT_EQ(blend.size(), 1u);
  EXPECT_TRUE(blend[0].starts_with("test.toml:3:25: 'render.colour_blend_end_nm' = 8000 is before")) << blend[0];
  EXPECT_TRUE(
      warnings_of(dna + "[molecule]\nlod_beads_below_px = 30.0\n[render]\ncolour_blend_end_nm = 9000.0\n").empty());
}

TEST(SceneErrors, SyntaxErrorsHaveAPosition) {
  auto errors = errors_of("[scene\nfps = 3\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("test.toml:1:"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("TOML syntax error"), std::string::npos);
}

TEST(SceneErrors, MissingFileIsAClearError) {
  try {
    read_scene_file("/nonexistent/scene.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.toml: cannot open"), std::string::npos) << e.what();
  }
}

TEST(SceneDocs, SceneFormatReferenceIsCurrent) {
  std::ifstream in(test::source_dir() / "docs" / "scene-format.md");
  ASSERT_TRUE(in) << "docs/scene-format.md is missing";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), scene_format_markdown())
      << "docs/scene-format.md is out of date: regenerate it with `tubule schema > docs/scene-format.md`";
}

}  // namespace
}  // namespace tubule
