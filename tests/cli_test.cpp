// The command line as a user runs it: help texts, exit codes, CSV output.
#include "test_paths.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace tubule {
namespace {

using test::RunResult;
RunResult run(const std::string& args) { return test::run_tubule(args); }

std::string scene(const std::string& name) { return (test::scenes_dir() / name).string(); }

TEST(Cli, HelpSaysWhatItDoes) {
  RunResult r = run("--help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"validate", "export", "schema", "microtubules"})
    EXPECT_NE(r.output.find(word), std::string::npos) << word << "\n" << r.output;
  RunResult e = run("export --help");
  EXPECT_EQ(e.status, 0);
  for (const char* word : {"--frame", "--format", "-o", "mt,pf,row,subunit"})
    EXPECT_NE(e.output.find(word), std::string::npos) << word << "\n" << e.output;
}

TEST(Cli, ExportWritesOneRowPerInstance) {
  auto out = std::filesystem::temp_directory_path() / "tubule_cli_export.csv";
  RunResult r = run("export " + scene("sphere-pillar.toml") + " --frame 30 --format csv -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "mt,pf,row,subunit,x_nm,y_nm,z_nm,qw,qx,qy,qz,phase,nucleotide");
  int rows = 0, cap = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(line.rfind("-1,-1,-1,none,", 0), 0u) << line;
    if (line.find(",cap,") != std::string::npos) ++cap;
  }
  EXPECT_EQ(rows, 400);
  EXPECT_GT(cap, 0);  // at 1 s some molecules are on their way
  std::filesystem::remove(out);
}

TEST(Cli, BadInputFailsWithAClearMessage) {
  auto bad = std::filesystem::temp_directory_path() / "tubule_cli_bad.toml";
  std::ofstream(bad) << "[scene]\nfsp = 30\n";
  RunResult r = run("validate " + bad.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find(bad.string() + ":2:1: unknown key 'fsp' (did you mean 'fps'?)"), std::string::npos) << r.output;
  std::filesystem::remove(bad);

  RunResult f = run("export " + scene("sphere-pillar.toml") + " --frame 9999");
  EXPECT_EQ(f.status, 1);
  EXPECT_NE(f.output.find("frames are 0 to 120"), std::string::npos) << f.output;

  RunResult d = run("export " + scene("sphere-pillar.toml") + " -o /nonexistent-dir/x.csv");
  EXPECT_EQ(d.status, 1);
  EXPECT_NE(d.output.find("does not exist"), std::string::npos) << d.output;
}

TEST(Cli, ValidateAcceptsTheExamples) {
  RunResult r = run("validate " + scene("sphere-keyframe.toml") + " " + scene("sphere-dynamic.toml"));
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
}  // namespace tubule
