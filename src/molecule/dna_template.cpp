#include "molecule/dna_template.h"

#include "dna/bdna.h"

#include <cmath>

namespace tubule {

std::array<MoleculeTemplate, 6> dna_templates() {
  static const Vec3 kColours[bdna::kGroupCount] = {
      {0.95f, 0.50f, 0.10f},  // phosphate
      {0.80f, 0.78f, 0.72f},  // deoxyribose
      {0.85f, 0.22f, 0.22f},  // adenine
      {0.95f, 0.78f, 0.18f},  // cytosine
      {0.20f, 0.68f, 0.30f},  // guanine
      {0.22f, 0.42f, 0.90f},  // thymine
  };
  std::array<MoleculeTemplate, 6> out;
  for (int gi = 0; gi < bdna::kGroupCount; ++gi) {
    auto g = static_cast<bdna::Group>(gi);
    MoleculeTemplate& t = out[gi];
    t.name = std::string(bdna::group_name(g));
    t.colour = kColours[gi];
    Vec3 c = bdna::centroid(g);
    std::vector<Sphere> atoms;
    double volume = 0.0;
    for (const bdna::Atom& a : bdna::atoms(g)) {
      atoms.push_back({bdna::position(a, 0) - c, a.radius_nm});
      volume += a.radius_nm * a.radius_nm * a.radius_nm;
    }
    t.lods[static_cast<int>(Lod::Atoms)] = atoms;
    t.lods[static_cast<int>(Lod::Residues)] = atoms;
    bool base = gi >= static_cast<int>(bdna::Group::Adenine);
    derive_coarse_lods(t, base ? 2 : 1);
    // The blob is the coarse bead of the group: a ball of the atoms' summed volume, shrunk for the
    // overlap of bonded atoms (about half of the summed van der Waals volume is shared in a small
    // molecule; a packing factor, not a measurement), and never smaller than the derived blob.
    float r = static_cast<float>(std::cbrt(0.5 * volume));
    Sphere& blob = t.lods[static_cast<int>(Lod::Blob)][0];
    blob.radius_nm = std::max(blob.radius_nm, r);
    for (const auto& level : t.lods)
      for (const Sphere& s : level) t.bounding_radius_nm = std::max(t.bounding_radius_nm, glm::length(s.center_nm) + s.radius_nm);
  }
  return out;
}

}  // namespace tubule
