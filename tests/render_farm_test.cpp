// Rendering split across processes (docs/render-farm.md): frame ranges rendered by independent
// `tubule render --frames` runs give exactly the PNG files of one run, and a rerun after an
// interruption renders only the missing frames, with the same bytes.
#include "test_paths.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace tubule {
namespace {

namespace fs = std::filesystem;

using test::RunResult;
RunResult run(const std::string& args) { return test::run_tubule(args); }

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("tubule_farm_" + name);
  fs::remove_all(d);
  return d;
}

// Small and quick, but with everything that could make a chunk differ: motion blur (velocities from
// neighbouring times), ambient occlusion rays, several samples per pixel, a moving scene.
const std::string kOptions = " --size 48x28 --spp 3 -q";

void expect_same_frames(const fs::path& a, const fs::path& b, int first, int last) {
  for (int k = first; k <= last; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", k);
    ASSERT_TRUE(fs::exists(a / name)) << a / name;
    ASSERT_TRUE(fs::exists(b / name)) << b / name;
    EXPECT_TRUE(bytes(a / name) == bytes(b / name)) << name << " differs between " << a << " and " << b;
  }
}

TEST(RenderFarm, ChunkedRenderingEqualsOneRun) {
  for (const char* scene : {"sphere-pillar.toml", "fig14-dna.toml"}) {
    SCOPED_TRACE(scene);
    std::string s = (test::scenes_dir() / scene).string();
    fs::path one = fresh(std::string("one_") + scene), chunks = fresh(std::string("chunks_") + scene);
    // Frames 40..45: mid-transition in both scenes, so consecutive frames differ.
    RunResult r = run("render " + s + " -o " + one.string() + " --frames 40:45" + kOptions);
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* range : {"43:45", "40:40", "41:42"}) {  // out of order, as a farm finishes them
      RunResult c = run("render " + s + " -o " + chunks.string() + " --frames " + range + " --threads 1" + kOptions);
      ASSERT_EQ(c.status, 0) << c.output;
    }
    expect_same_frames(one, chunks, 40, 45);
    EXPECT_FALSE(bytes(one / "frame_00040.png") == bytes(one / "frame_00045.png")) << "the scene should move";
    fs::remove_all(one);
    fs::remove_all(chunks);
  }
}

TEST(RenderFarm, InterruptedRenderResumes) {
  std::string s = (test::scenes_dir() / "sphere-pillar.toml").string();
  fs::path one = fresh("resume_one"), part = fresh("resume_part");
  ASSERT_EQ(run("render " + s + " -o " + one.string() + " --frames 10:13" + kOptions).status, 0);
  // An interrupted run: frames 10 and 11 finished, frame 12 was being written (its temporary file is
  // left behind, never a partial frame_00012.png).
  ASSERT_EQ(run("render " + s + " -o " + part.string() + " --frames 10:11" + kOptions).status, 0);
  std::ofstream(part / ".frame_00012.png.tmp-99999") << "half a PNG";
  auto kept = fs::last_write_time(part / "frame_00010.png");
  RunResult again = run("render " + s + " -o " + part.string() + " --frames 10:13 --size 48x28 --spp 3");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("rendered 2 frames (2 already there, kept)"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(part / "frame_00010.png"), kept);
  expect_same_frames(one, part, 10, 13);
  fs::remove_all(one);
  fs::remove_all(part);
}

}  // namespace
}  // namespace tubule
