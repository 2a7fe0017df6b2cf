// Molecule templates of the DNA model (dna/dna.h), indexed by bdna::Group (the DNA scene's template
// ids: 0 phosphate, 1 deoxyribose, 2 adenine, 3 cytosine, 4 guanine, 5 thymine). Each is centred on its
// group's centroid in the Arnott B-DNA fibre model (dna/bdna.h), in the strand I orientation of the
// base-pair frame; the instance transform carries it onto either strand.
//
// Levels of detail: Atoms and Residues = every atom with its van der Waals radius (Bondi 1964); Beads =
// two beads for a base (its two rings for purines, ring and exocyclic groups for pyrimidines, by
// k-means), one for phosphate and sugar; Blob = one bead of the group's volume: the familiar
// phosphate-sugar-base bead model of coarse-grained DNA. Colours (linear RGB): phosphate orange, sugar
// light grey, and the bases in the common A red, T blue, G green, C yellow.
#pragma once

#include "molecule/template.h"

#include <array>

namespace tubule {

std::array<MoleculeTemplate, 6> dna_templates();

}  // namespace tubule
