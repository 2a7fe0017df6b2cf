// Tubulin templates for microtubule scenes, aligned into the MONOMER FRAME of docs/architecture.md:
// origin at the monomer's centroid, +z along the protofilament towards the plus end (alpha -> beta),
// +x radially outward from the microtubule axis, +y = z cross x (lateral).
//
// Built in (no data needed): each monomer is a bead model inside the envelope measured by Nogales, Wolf
// & Downing 1998 (Nature 391:199): 46 x 40 x 65 A, lateral x axial x radial. Its lobes follow the
// monomer's domains: the nucleotide-binding N-terminal domain, the intermediate domain, the
// C-terminal helices H11/H12 forming a ridge on the outer surface, and a lumen-side bump. The ends
// facing the neighbouring dimers are tapered, so a protofilament shows a deeper groove between dimers
// than within one and the dimer reads as a dimer. Not modelled: the disordered C-terminal tails, loops.
//
// From a structure: chains for alpha and beta; heavy atoms with van der Waals radii; aligned
// automatically (z from the alpha centroid to the beta centroid; x from the dimer axis towards the
// C-terminal helices, i.e. the last 13% of residues of each chain, which face the outside of a
// microtubule), then turned by an optional override rotation about the monomer frame's axes.
#pragma once

#include "molecule/structure.h"
#include "molecule/template.h"

#include <array>
#include <string>

namespace tubule {

struct TubulinSource {
  std::string structure;          // PDB/mmCIF path; empty = built-in coarse tubulin
  std::string alpha_chain = "A";  // chain ids in that file
  std::string beta_chain = "B";
  Vec3 rotation_deg{0.0f};        // override, applied after the automatic alignment: about x, then y, then z
  std::string where;              // for error messages: "scene.toml:12:1 'molecule.structure'"
};

// Built-in alpha (index 0) and beta (index 1) tubulin, all four levels of detail.
std::array<MoleculeTemplate, 2> builtin_tubulin();

// The automatic alignment: local = local_from_world * (p - centroid) for each monomer's atoms.
struct TubulinAlignment {
  glm::mat3 local_from_world{1.0f};  // includes the override rotation
  Vec3 alpha_centroid_nm{0.0f}, beta_centroid_nm{0.0f};
};
TubulinAlignment align_tubulin(const Structure& s, const TubulinSource& source);

// Alpha and beta from a structure. Throws InputError if a chain id is not in the file.
std::array<MoleculeTemplate, 2> tubulin_from_structure(const Structure& s, const TubulinSource& source);

// Reads the file (if any) and returns the two templates.
std::array<MoleculeTemplate, 2> load_tubulin(const TubulinSource& source);

}  // namespace tubule
