// fuzz_structure: a PDB or mmCIF file -> read_structure (gemmi), then what a scene's
// [molecule] structure goes through (molecule/tubulin.cpp): the tubulin alignment and the templates with
// their levels of detail, from the first two chains, from chains A and B, and from one chain twice.
// Input layout: byte 0 chooses the format by the scratch file's extension (even: .pdb, odd: .cif;
// seeds start with 'p' or 'c'); the rest is the file.
// InputError is the documented answer to bad input; anything else escaping, or a crash, is a finding.
#include "core/error.h"
#include "fuzz_common.h"
#include "molecule/structure.h"
#include "molecule/tubulin.h"

#include <cstdint>

namespace {

volatile std::size_t g_sink;

void templates(const tubule::Structure& s, const std::string& alpha, const std::string& beta) {
  tubule::TubulinSource source;
  source.structure = s.path;
  source.alpha_chain = alpha;
  source.beta_chain = beta;
  source.rotation_deg = tubule::Vec3(10.0f, 0.0f, -20.0f);
  try {
    auto t = tubule::tubulin_from_structure(s, source);
    std::size_t n = 0;
    for (const auto& m : t)
      for (const auto& lod : m.lods) n += lod.size();
    g_sink = n + t[0].atoms.size();
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto path = tubule::fuzz::write_scratch(data + 1, size - 1, (data[0] & 1) ? ".cif" : ".pdb");
  tubule::Structure s;
  try {
    s = tubule::read_structure(path);
  } catch (const tubule::InputError& e) {
    tubule::fuzz::note_refused(e);
    return 0;
  }
  std::size_t n = 0;
  for (const auto& c : s.chains) n += c.polymer_atom_count() + c.residues.size();
  g_sink = n + s.chain_names().size();
  if (s.chains.size() >= 2) templates(s, s.chains[0].name, s.chains[1].name);
  templates(s, "A", "B");
  templates(s, s.chains[0].name, s.chains[0].name);
  return 0;
}
