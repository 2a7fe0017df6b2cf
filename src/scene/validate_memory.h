// What a scene will need of this machine's memory, checked before any work: a scene far beyond it (every
// key within its own range, the product of them not) is refused with the keys to change, instead of
// running for minutes until the system kills it. The bytes per unit (a lattice monomer, a micrometre of
// fiber, a microtubule-second of stochastic history, a base pair, a molecule) are measured peaks of
// rendering or drawing on the development VM (docs/performance.md, "Memory per unit of a scene"),
// rounded up.
#pragma once

#include "scene/locations.h"

#include <fmt/format.h>
#include <unistd.h>
#include <string>
#include <vector>

namespace tubule {

inline double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

// An error at `key` when `bytes` exceed the physical memory: "'KEY' = VALUE: WHAT, about N GiB, and this
// machine has M GiB: make CHANGE about F times smaller".
inline void check_fits_memory(const SceneLocations& where, std::vector<Diagnostic>& errors, const std::string& key,
                              const std::string& value, const std::string& what, double bytes,
                              const std::string& change) {
  const double memory = physical_memory_bytes();
  if (!(memory > 0.0) || bytes <= memory) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  errors.push_back(
      {where.at(key), fmt::format("'{}' = {}: {}, about {:.0f} GiB, and this machine has {:.0f} GiB: make {} "
                                  "about {:.3g} times smaller",
                                  key, value, what, bytes / kGiB, memory / kGiB, change, bytes / memory)});
}

}  // namespace tubule
