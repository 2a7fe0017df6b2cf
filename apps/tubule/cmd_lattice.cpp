// `tubule lattice`: the values the Chrétien–Wade lattice accommodation model derives for an
// architecture (src/lattice/lattice_spec.h), without a scene.
#include "cli_values.h"
#include "commands.h"
#include "lattice/lattice_spec.h"

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace tubule::cli {

void add_lattice_command(CLI::App& app, GlobalOptions& /*global*/) {
  auto spec = std::make_shared<LatticeSpec>();
  auto no_seam = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "lattice", "Print the microtubule lattice derived for N protofilaments and an S-start helix by the Chretien-Wade\n"
                 "lattice accommodation model: radius, rise and twist per protofilament, protofilament skew and\n"
                 "supertwist pitch, seam. Example: tubule lattice --pf 14 --start 3");
  cmd->add_option("--pf,--protofilaments", spec->protofilaments, "protofilament count N (11 to 16)")
      ->capture_default_str();
  cmd->add_option("--start", spec->start, "helix start S in monomers (2 to 4; 3 = the common 13_3)")
      ->capture_default_str();
  cmd->add_option("--dimer-length-nm", spec->dimer_length_nm, "dimer repeat along a protofilament (nm)")
      ->check(finite_range(7.0, 9.0))  // as lattice.dimer_length_nm in a scene
      ->capture_default_str();
  cmd->add_option("--radius-nm", spec->radius_nm, "protofilament radius of the 13-protofilament lattice (nm)")
      ->check(finite_range(8.0, 14.0))  // as lattice.radius_nm
      ->capture_default_str();
  cmd->add_flag("--no-seam", *no_seam, "a seamless lattice (A-lattice for odd N and S; B-lattice for even S)");
  cmd->callback([spec, no_seam] {
    spec->seam = !*no_seam;
    std::cout << describe_geometry(derive_lattice(*spec));
  });
}

}  // namespace tubule::cli
