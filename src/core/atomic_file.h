// Writing output files atomically: the content goes to a temporary file beside the target, which is
// then renamed over it, so an interrupted run never leaves a half-written file under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace tubule {

// Calls `write` with a stream to a temporary file in the target's directory, flushes, and renames it
// to `path`. Throws InputError naming the path if the directory is missing or not writable.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace tubule
