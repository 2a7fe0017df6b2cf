// Paths the tests use: the source tree (for scenes/ and docs/) and the tubule binary.
#pragma once

#include <filesystem>
#include <string>

namespace tubule::test {

inline std::filesystem::path source_dir() { return TUBULE_SOURCE_DIR; }
inline std::filesystem::path scenes_dir() { return source_dir() / "scenes"; }
inline std::string tubule_binary() { return TUBULE_BINARY; }

}  // namespace tubule::test
