// Writing output files atomically: the content goes to a temporary file beside the target, which is
// flushed to disk (fsync) and then renamed over it, so an interrupted run never leaves a half-written
// file under the final name. The temporary files in flight are registered, so that SIGINT, SIGTERM or
// SIGHUP (what a terminal, `timeout`, SLURM and systemd send) removes them before the process ends; and
// a temporary file of the same target left by a process that died without cleaning up (SIGKILL, a
// power cut) is removed by the next write of that target.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace tubule {

// Calls `write` with a stream to a temporary file in the target's directory, flushes, syncs and renames
// it to `path`. Throws InputError naming the path if the directory is missing or not writable.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// The temporary name write_file_atomically uses for `path` in this process: ".NAME.tmp-PID" beside it.
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

// Registers a temporary file for removal if the process is ended by a signal (see
// install_temporary_file_cleanup); unregisters it when destroyed. At most 64 at once (more are not
// registered, and are only swept later).
class TemporaryFileGuard {
 public:
  explicit TemporaryFileGuard(const std::filesystem::path& path);
  ~TemporaryFileGuard();
  TemporaryFileGuard(const TemporaryFileGuard&) = delete;
  TemporaryFileGuard& operator=(const TemporaryFileGuard&) = delete;

 private:
  int slot_ = -1;
};

// For programs (main), never libraries: on SIGINT, SIGTERM and SIGHUP, removes the registered
// temporary files, then ends the process by the same signal (so its exit status still says so).
void install_temporary_file_cleanup();

// Removes ".NAME.tmp-PID" files beside `path` whose process no longer runs. Returns how many.
int sweep_stale_temporaries(const std::filesystem::path& path);

}  // namespace tubule
