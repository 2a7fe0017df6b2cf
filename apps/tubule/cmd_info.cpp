// `tubule info FILE`: what is in a PDB/mmCIF file (chains, residues, atoms, extents), and, given the
// alpha and beta chains, the aligned tubulin templates and their levels of detail. Without a file it
// describes the built-in coarse tubulin.
#include "commands.h"
#include "core/error.h"
#include "molecule/tubulin.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <memory>
#include <tuple>

namespace tubule::cli {
namespace {

void print_template(const MoleculeTemplate& t) {
  Vec3 e = t.bounds_max_nm - t.bounds_min_nm;
  fmt::print("  {}: extent in the monomer frame {:.2f} x {:.2f} x {:.2f} nm (radial x lateral x axial)\n", t.name,
             e.x, e.y, e.z);
  fmt::print("    levels of detail:");
  for (int l = 0; l < kLodCount; ++l) fmt::print(" {} {}", t.lods[l].size(), lod_name(static_cast<Lod>(l)));
  fmt::print(" (spheres)\n");
}

}  // namespace

void add_info_command(CLI::App& app, GlobalOptions& /*global*/) {
  struct Opts {
    std::string file;
    std::string alpha = "A", beta = "B";
  };
  auto opts = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a PDB or mmCIF file: its chains with residue and heavy-atom counts and extents, and the\n"
              "tubulin templates aligned from its alpha and beta chains. Without FILE: the built-in tubulin.\n"
              "Example: tubule info ../shared/data/1tub.pdb --alpha A --beta B");
  cmd->add_option("file", opts->file, "structure file (.pdb, .cif, optionally .gz)");
  CLI::Option* alpha = cmd->add_option("--alpha", opts->alpha, "chain id of alpha-tubulin (for the aligned templates)");
  CLI::Option* beta = cmd->add_option("--beta", opts->beta, "chain id of beta-tubulin");
  cmd->callback([opts, alpha, beta] {
    if (opts->file.empty()) {
      fmt::print("built-in coarse tubulin (no file needed)\n");
      for (const auto& t : builtin_tubulin()) print_template(t);
      return;
    }
    Structure s = read_structure(opts->file);
    // A chain asked for by name must be there (the defaults, A and B, may be absent: then no alignment).
    for (const auto& [flag, option, chain] : {std::tuple{"--alpha", alpha, &opts->alpha}, {"--beta", beta, &opts->beta}})
      if (option->count() > 0 && !s.find_chain(*chain))
        throw InputError({s.path}, fmt::format("{} {}: the file has no chain '{}'; its chains are {}", flag, *chain,
                                               *chain, fmt::join(s.chain_names(), ", ")));
    if ((alpha->count() > 0 || beta->count() > 0) && opts->alpha == opts->beta)
      throw InputError({s.path}, fmt::format("--alpha and --beta are both chain '{}': alpha and beta tubulin are two "
                                             "chains",
                                             opts->alpha));
    std::size_t residues = 0, atoms = 0, polymer_atoms = 0;
    fmt::print("{}: {} chain{}\n", s.path, s.chains.size(), s.chains.size() == 1 ? "" : "s");
    for (const auto& c : s.chains) {
      Vec3 lo(1e30f), hi(-1e30f);
      for (const auto& a : c.atoms) lo = glm::min(lo, a.position_nm), hi = glm::max(hi, a.position_nm);
      Vec3 e = hi - lo;
      fmt::print("  chain {}: {} residues, {} heavy atoms ({} in polymer residues), extent {:.2f} x {:.2f} x {:.2f} nm\n",
                 c.name, c.residues.size(), c.atoms.size(), c.polymer_atom_count(), e.x, e.y, e.z);
      residues += c.residues.size();
      atoms += c.atoms.size();
      polymer_atoms += c.polymer_atom_count();
    }
    fmt::print("  total: {} residues, {} heavy atoms ({} in polymer residues)\n", residues, atoms, polymer_atoms);
    if (s.find_chain(opts->alpha) && s.find_chain(opts->beta) && opts->alpha != opts->beta) {
      TubulinSource src;
      src.structure = opts->file;
      src.alpha_chain = opts->alpha;
      src.beta_chain = opts->beta;
      auto t = tubulin_from_structure(s, src);
      fmt::print("aligned as tubulin (alpha = chain {}, beta = chain {}):\n", opts->alpha, opts->beta);
      print_template(t[0]);
      print_template(t[1]);
    } else {
      fmt::print("(chains '{}' and '{}' are not both in the file: give --alpha and --beta to align as tubulin)\n",
                 opts->alpha, opts->beta);
    }
  });
}

}  // namespace tubule::cli
