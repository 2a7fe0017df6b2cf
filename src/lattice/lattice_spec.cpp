#include "lattice/lattice_spec.h"

#include "core/error.h"
#include "core/math.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace tubule {

std::vector<LatticeProblem> lattice_spec_problems(const LatticeSpec& s) {
  std::vector<LatticeProblem> out;
  auto bad = [&](const char* key, std::string msg) { out.push_back({key, std::move(msg)}); };
  auto positive = [&](const char* key, double v, const char* what) {
    if (!(std::isfinite(v) && v > 0.0))
      bad(key, fmt::format("'lattice.{}' = {} must be a positive length ({})", key, v, what));
  };
  if (s.protofilaments < 11 || s.protofilaments > 16)
    bad("protofilaments", fmt::format("'lattice.protofilaments' = {} is not a microtubule architecture: allowed 11 "
                                      "to 16 protofilaments (12-17 are seen in vitro, 13 in cells)",
                                      s.protofilaments));
  if (s.start < 2 || s.start > 4)
    bad("start", fmt::format("'lattice.start' = {} is not supported: the helix start is 2 to 4 monomers (3 for the "
                             "common 13_3)",
                             s.start));
  if (s.start > s.protofilaments)
    bad("start", fmt::format("'lattice.start' = {} exceeds 'lattice.protofilaments' = {}: the helix cannot start "
                             "more monomers than there are protofilaments",
                             s.start, s.protofilaments));
  positive("dimer_length_nm", s.dimer_length_nm, "the dimer repeat, about 8.12 nm");
  positive("radius_nm", s.radius_nm, "the 13-protofilament radius, about 10.9 nm");
  if (!(std::isfinite(s.noise_amplitude_nm) && s.noise_amplitude_nm >= 0.0))
    bad("noise_amplitude_nm", fmt::format("'lattice.noise_amplitude_nm' = {} must be 0 (off) or positive",
                                          s.noise_amplitude_nm));
  if (!(std::isfinite(s.noise_frequency_per_um) && s.noise_frequency_per_um >= 0.0))
    bad("noise_frequency_per_um", fmt::format("'lattice.noise_frequency_per_um' = {} must be 0 or positive",
                                              s.noise_frequency_per_um));
  positive("gtp_dimer_length_nm", s.gtp_dimer_length_nm, "the expanded dimer repeat, about 8.3 nm");
  if (!(std::isfinite(s.gtp_length_nm) && s.gtp_length_nm >= 0.0))
    bad("gtp_length_nm", fmt::format("'lattice.gtp_length_nm' = {} must be a length of 0 or more", s.gtp_length_nm));
  if (!s.seam && out.empty() && s.start % 2 == 1 && s.protofilaments % 2 == 0)
    bad("seam", fmt::format("'lattice.seam' = false: a {}_{} lattice has no seamless form (a B-lattice needs an even "
                            "start, an A-lattice an odd number of protofilaments with an odd start); set seam = true",
                            s.protofilaments, s.start));
  return out;
}

LatticeGeometry derive_lattice(const LatticeSpec& spec) {
  std::vector<LatticeProblem> problems = lattice_spec_problems(spec);
  if (!problems.empty()) {
    std::vector<Diagnostic> d;
    for (auto& p : problems) d.push_back({{}, std::move(p.message)});
    throw InputError(std::move(d));
  }
  LatticeGeometry g;
  g.spec = spec;
  g.protofilaments = static_cast<int>(spec.protofilaments);
  g.start = static_cast<int>(spec.start);
  if (g.start % 2 == 0) g.type = LatticeType::B;
  else g.type = spec.seam ? LatticeType::BWithSeam : LatticeType::A;

  const double d = spec.dimer_length_nm;
  const double r13 = spec.radius_nm;
  const double n = g.protofilaments;
  const double s_dimers = g.start / 2.0;  // SCIENCE.md counts the start in dimers (3-start = 1.5)

  // Chrétien & Wade 1991 lattice accommodation (SCIENCE.md).
  g.helix_angle13_rad = std::atan2(1.5 * d, 2.0 * kPi * r13);
  g.lateral_spacing_nm = 2.0 * kPi * r13 / (13.0 * std::cos(g.helix_angle13_rad));
  g.axial_mismatch_nm = d * (1.5 * n / 13.0 - s_dimers);
  g.skew_rad = std::atan2(g.axial_mismatch_nm, n * g.lateral_spacing_nm);
  g.radius_nm = n * r13 / 13.0;
  g.rise_nm = s_dimers * d * std::cos(g.skew_rad) / n;
  g.cw_twist_rad = g.lateral_spacing_nm * std::cos(g.helix_angle13_rad - g.skew_rad) / g.radius_nm;
  g.supertwist_pitch_nm = g.skew_rad == 0.0 ? std::numeric_limits<double>::infinity()
                                            : 2.0 * kPi * g.radius_nm / std::tan(g.skew_rad);

  // The closed helical lattice. Each protofilament is a helix of monomers spaced d/2 apart, tilted
  // by the skew; a positive Chrétien–Wade skew tilts it the same way as the left-handed 3-start helix
  // (derivation: unroll the tube, keep the lateral contacts, demand closure after N steps).
  g.monomer_length_nm = 0.5 * d;
  g.monomer_axial_nm = g.monomer_length_nm * std::cos(g.skew_rad);
  g.monomer_azimuth_rad = -g.monomer_length_nm * std::sin(g.skew_rad) / g.radius_nm;
  g.pf_tilt_rad = std::atan2(g.radius_nm * g.monomer_azimuth_rad, g.monomer_axial_nm);
  // Closure (p + N, k) == (p, k - S): N twist = 2 pi - S omega, N rise = S a.
  g.twist_rad = (2.0 * kPi - g.start * g.monomer_azimuth_rad) / n;
  TUBULE_CHECK(std::abs(n * g.rise_nm - g.start * g.monomer_axial_nm) < 1e-9);
  return g;
}

std::string describe_geometry(const LatticeGeometry& g) {
  const char* type = g.type == LatticeType::BWithSeam ? "B-lattice with one A-type seam (between protofilaments "
                                                        "N-1 and 0)"
                     : g.type == LatticeType::B       ? "B-lattice, no seam"
                                                      : "A-lattice, no seam";
  std::string pitch = std::isinf(g.supertwist_pitch_nm)
                          ? std::string("none (protofilaments parallel to the axis)")
                          : fmt::format("{:.2f} um, {}-handed (Chretien-Wade sign {})",
                                        std::abs(g.supertwist_pitch_nm) / 1000.0,
                                        g.supertwist_right_handed() ? "right" : "left",
                                        g.supertwist_pitch_nm > 0 ? "+" : "-");
  std::string out;
  out += fmt::format("lattice {}_{} (Chretien-Wade accommodation, d = {} nm, R13 = {} nm)\n", g.protofilaments,
                     g.start, g.spec.dimer_length_nm, g.spec.radius_nm);
  out += fmt::format("  contacts               {}\n", type);
  out += fmt::format("  radius_nm              {:.4f}   protofilament centre radius R_N = N R13 / 13\n", g.radius_nm);
  out += fmt::format("  rise_nm                {:.4f}   axial rise per protofilament\n", g.rise_nm);
  out += fmt::format("  twist_deg              {:.4f}  azimuth per protofilament (closed lattice)\n",
                     rad_to_deg(g.twist_rad));
  out += fmt::format("  cw_twist_deg           {:.4f}  Chretien-Wade twist formula\n", rad_to_deg(g.cw_twist_rad));
  out += fmt::format("  skew_deg               {:+.4f}  protofilament skew (Chretien-Wade sign)\n",
                     rad_to_deg(g.skew_rad));
  out += fmt::format("  supertwist_pitch       {}\n", pitch);
  out += fmt::format("  helix_angle13_deg      {:.4f}  theta13 of the 13_3 lattice\n", rad_to_deg(g.helix_angle13_rad));
  out += fmt::format("  lateral_spacing_nm     {:.4f}   dx, arc length between neighbouring protofilaments\n",
                     g.lateral_spacing_nm);
  out += fmt::format("  axial_mismatch_nm      {:+.4f}  dn, after one turn\n", g.axial_mismatch_nm);
  out += fmt::format("  monomer_axial_nm       {:.4f}   axial advance per monomer along a protofilament\n",
                     g.monomer_axial_nm);
  out += fmt::format("  monomer_azimuth_deg    {:+.5f} azimuth advance per monomer along a protofilament\n",
                     rad_to_deg(g.monomer_azimuth_rad) + 0.0);
  return out;
}

}  // namespace tubule
