#include "fuzz_common.h"

#include <unistd.h>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <system_error>

namespace tubule::fuzz {
namespace {

std::filesystem::path scratch_dir() {
  std::error_code ec;
  std::filesystem::path base = "/dev/shm";
  if (!std::filesystem::is_directory(base, ec)) {
    const char* tmp = std::getenv("TMPDIR");
    base = tmp && *tmp ? tmp : "/tmp";
  }
  return base / ("tubule-fuzz-" + std::to_string(::getpid()));
}

// A process that crashes (the point of fuzzing) runs no destructors: the scratch directories of
// processes that are gone are removed when the next one starts.
void sweep_stale(const std::filesystem::path& base) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(base, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("tubule-fuzz-", 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + 12, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) std::filesystem::remove_all(e.path(), ec);
  }
}

struct Scratch {
  std::filesystem::path dir = scratch_dir();
  std::map<std::string, std::filesystem::path> files;
  Scratch() {
    std::error_code ec;
    sweep_stale(dir.parent_path());
    std::filesystem::create_directories(dir, ec);
    if (ec) fail("cannot create the scratch directory " + dir.string() + ": " + ec.message());
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

Scratch& scratch() {
  static Scratch s;
  return s;
}

}  // namespace

std::filesystem::path write_scratch(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
  Scratch& s = scratch();
  auto [it, inserted] = s.files.try_emplace(suffix, s.dir / ("input" + suffix));
  const std::filesystem::path& path = it->second;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) fail("cannot open the scratch file " + path.string());
  if (size > 0 && std::fwrite(data, 1, size, f) != size) fail("cannot write the scratch file " + path.string());
  if (std::fclose(f) != 0) fail("cannot close the scratch file " + path.string());
  return path;
}

bool verbose() {
  static const bool on = [] {
    const char* v = std::getenv("TUBULE_FUZZ_VERBOSE");
    return v && *v;
  }();
  return on;
}

void note_refused(const std::exception& e) {
  if (verbose()) std::fprintf(stderr, "refused (InputError): %s\n", e.what());
}

void fail(const std::string& message) {
  std::fprintf(stderr, "\n==fuzz finding== %s\n", message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace tubule::fuzz
