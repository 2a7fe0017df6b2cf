// Shared by the fuzz targets: a per-process scratch file for the readers that take a path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>

namespace tubule::fuzz {

// Writes the bytes to this process's scratch file whose name ends in `suffix` (".tif", ".pdb", ...),
// the same file every run (in /dev/shm when it exists, else $TMPDIR or /tmp; removed at exit), and
// returns its path. Aborts if it cannot be written: that is the harness's failure, not a finding.
std::filesystem::path write_scratch(const std::uint8_t* data, std::size_t size, const std::string& suffix);

// True when TUBULE_FUZZ_VERBOSE is set (non-empty): the harnesses then print why an input was refused
// (the InputError), to check seeds and reproducers by hand.
bool verbose();
void note_refused(const std::exception& e);

// Prints the message to stderr and aborts (libFuzzer reports it as a crash, with the input).
[[noreturn]] void fail(const std::string& message);

}  // namespace tubule::fuzz
