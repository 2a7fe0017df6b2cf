// The one translation unit that includes gemmi (slow to compile; built with -Wno-cpp because gemmi
// 0.5.7 warns about stb_sprintf in every file that includes it, see DEPENDENCIES.md).
#include "molecule/structure.h"

#include "core/error.h"

#include <gemmi/mmread.hpp>
#include <gemmi/resinfo.hpp>

#include <algorithm>
#include <cmath>
#include <system_error>

namespace tubule {

// 1 cm, the most a PDB coordinate field holds: beyond any molecule's, and beyond a long microtubule's
// pseudo-atoms as tubule exports them (structure_writer.cpp), which `tubule info` reads too.
constexpr double kMaxCoordinateA = 1e8;

std::size_t StructureChain::polymer_atom_count() const {
  return static_cast<std::size_t>(std::count_if(atoms.begin(), atoms.end(),
                                                [&](const StructureAtom& a) { return residues[a.residue].polymer; }));
}

const StructureChain* Structure::find_chain(const std::string& name) const {
  for (const auto& c : chains)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<std::string> Structure::chain_names() const {
  std::vector<std::string> out;
  for (const auto& c : chains) out.push_back(c.name);
  return out;
}

Structure read_structure(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError({path.string()}, "structure file not found (give a PDB or mmCIF file: .pdb, .cif, .ent, optionally .gz)");
  gemmi::Structure st;
  try {
    st = gemmi::read_structure_file(path.string());
  } catch (const std::exception& e) {
    throw InputError({path.string()}, fmt::format("cannot read this structure file: {}", e.what()));
  }
  Structure out;
  out.path = path.string();
  if (st.models.empty()) throw InputError({path.string()}, "the structure file has no models (no atoms)");
  const gemmi::Model& model = st.models.front();
  for (const gemmi::Chain& ch : model.chains) {
    StructureChain* chain = nullptr;
    for (auto& c : out.chains)
      if (c.name == ch.name) chain = &c;  // mmCIF may split one author chain into several entities
    if (!chain) {
      out.chains.push_back({ch.name, {}, {}});
      chain = &out.chains.back();
    }
    for (const gemmi::Residue& res : ch.residues) {
      if (res.is_water()) continue;
      const gemmi::ResidueInfo info = gemmi::find_tabulated_residue(res.name);
      bool polymer = res.het_flag == 'A' || (res.het_flag == '\0' && (info.is_amino_acid() || info.is_nucleic_acid()));
      int index = static_cast<int>(chain->residues.size());
      bool any = false;
      char altloc = '\0';  // the first alternative location seen in this residue is kept
      for (const gemmi::Atom& a : res.atoms) {
        if (a.is_hydrogen()) continue;
        if (a.has_altloc()) {
          if (!altloc) altloc = a.altloc;
          if (a.altloc != altloc) continue;
        }
        // gemmi reads "nan" and "inf" as coordinates: a broken file, not a structure.
        for (double x : {a.pos.x, a.pos.y, a.pos.z})
          if (!std::isfinite(x) || std::abs(x) > kMaxCoordinateA)
            throw InputError({path.string()},
                             fmt::format("atom {} ('{}' of residue {} {} in chain {}) has the coordinates ({}, {}, {}) "
                                         "Angstrom: each must be a finite number within +-{:g}",
                                         a.serial, a.name, res.name, res.seqid.num.value, ch.name, a.pos.x, a.pos.y,
                                         a.pos.z, kMaxCoordinateA));
        any = true;
        float r = a.element.vdw_r();
        if (!(r > 0.0f)) r = 1.7f;  // unknown element: a carbon
        chain->atoms.push_back({Vec3(static_cast<float>(a.pos.x), static_cast<float>(a.pos.y),
                                     static_cast<float>(a.pos.z)) * 0.1f,  // A -> nm
                                r * 0.1f, index, a.name, a.element.name()});
      }
      if (any) chain->residues.push_back({res.name, res.seqid.num.value, polymer});
    }
  }
  std::erase_if(out.chains, [](const StructureChain& c) { return c.atoms.empty(); });
  if (out.chains.empty()) throw InputError({path.string()}, "the structure file has no heavy atoms");
  return out;
}

}  // namespace tubule
