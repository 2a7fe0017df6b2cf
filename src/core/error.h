// The two error channels of tubule (STYLE.md principle 5):
//  - TUBULE_CHECK*: programmer errors (a broken invariant); throws std::logic_error with the values.
//  - InputError: user and data errors (scene, CSV, PDB, mask, parameters), each diagnostic with the
//    file, line, column and key it is about. The library never exits the process.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace tubule {

struct SourcePos {
  std::string file;  // empty when not from a file
  int line = 0;      // 1-based, 0 when unknown
  int column = 0;    // 1-based, 0 when unknown
};

struct Diagnostic {
  SourcePos where;
  std::string message;

  // "file:line:col: message", omitting what is unknown.
  std::string to_string() const;
};

// One or more problems with user input, reported together.
class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  InputError(SourcePos where, std::string message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

[[noreturn]] void check_failed(const char* file, int line, const std::string& what);

}  // namespace tubule

#define TUBULE_CHECK(cond)                                                          \
  do {                                                                              \
    if (!(cond)) ::tubule::check_failed(__FILE__, __LINE__, "check failed: " #cond); \
  } while (0)

#define TUBULE_CHECK_OP(a, op, b)                                                                    \
  do {                                                                                               \
    const auto& tubule_a_ = (a);                                                                     \
    const auto& tubule_b_ = (b);                                                                     \
    if (!(tubule_a_ op tubule_b_))                                                                   \
      ::tubule::check_failed(__FILE__, __LINE__,                                                     \
                             fmt::format("check failed: {} {} {} ({} vs {})", #a, #op, #b, tubule_a_, \
                                         tubule_b_));                                                \
  } while (0)

#define TUBULE_CHECK_EQ(a, b) TUBULE_CHECK_OP(a, ==, b)
#define TUBULE_CHECK_LT(a, b) TUBULE_CHECK_OP(a, <, b)
#define TUBULE_CHECK_LE(a, b) TUBULE_CHECK_OP(a, <=, b)
