#include "core/atomic_file.h"

#include "core/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

namespace tubule {
namespace {

// The registry of temporary files in flight, read by the signal handler: fixed buffers and atomic
// states only (no allocation, no locks), as a handler may run between any two instructions.
constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
enum : int { kFree = 0, kClaimed = 1, kReady = 2 };
std::array<std::atomic<int>, kSlots> g_state{};
char g_path[kSlots][kPathMax];

void on_signal(int sig) {
  for (int k = 0; k < kSlots; ++k)
    if (g_state[k].load(std::memory_order_acquire) == kReady) ::unlink(g_path[k]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Flushes a closed file's data to the disk, so that the rename never publishes an empty file after a
// crash of the system (ext4 and others may order the rename before the data).
void sync_file(const std::filesystem::path& p) {
  int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// The temporary files of `path` are ".NAME.tmp-PID": the PID of the process that wrote it.
bool parse_temporary_pid(const std::string& name, const std::string& prefix, pid_t& pid) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return false;
  long long v = 0;
  for (std::size_t k = prefix.size(); k < name.size(); ++k) {
    if (name[k] < '0' || name[k] > '9' || v > 1'000'000'000) return false;
    v = v * 10 + (name[k] - '0');
  }
  pid = static_cast<pid_t>(v);
  return v > 0;
}

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& path) {
  std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  return dir / fmt::format(".{}.tmp-{}", path.filename().string(), ::getpid());
}

TemporaryFileGuard::TemporaryFileGuard(const std::filesystem::path& path) {
  const std::string s = std::filesystem::absolute(path).string();
  if (s.size() >= kPathMax) return;
  for (int k = 0; k < kSlots; ++k) {
    int expected = kFree;
    if (g_state[k].compare_exchange_strong(expected, kClaimed, std::memory_order_acq_rel)) {
      std::memcpy(g_path[k], s.c_str(), s.size() + 1);
      g_state[k].store(kReady, std::memory_order_release);
      slot_ = k;
      return;
    }
  }
}

TemporaryFileGuard::~TemporaryFileGuard() {
  if (slot_ < 0) return;
  g_state[slot_].store(kFree, std::memory_order_release);  // the handler no longer sees it
}

void install_temporary_file_cleanup() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&sa.sa_mask, sig);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

int sweep_stale_temporaries(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const std::string prefix = fmt::format(".{}.tmp-", path.filename().string());
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    pid_t pid = 0;
    if (!parse_temporary_pid(it->path().filename().string(), prefix, pid) || pid == ::getpid()) continue;
    // A process that no longer exists (kill says ESRCH) left it; a running one may still be writing.
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError({path.string()}, fmt::format("cannot write: directory '{}' does not exist", dir.string()));
  }
  if (fs::is_directory(path, ec))
    throw InputError({path.string()}, "cannot write: this is a directory (give a file name)");
  sweep_stale_temporaries(path);
  const fs::path tmp = temporary_path_for(path);
  TemporaryFileGuard guard(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({path.string()}, "cannot write: permission denied or read-only location");
    try {
      write(out);
    } catch (...) {
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError({path.string()}, "write failed (disk full?)");
    }
  }
  sync_file(tmp);
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError({path.string()}, fmt::format("cannot rename temporary file into place: {}", ec.message()));
  }
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  write_file_atomically(path, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace tubule
