// The dimer slots of one microtubule (paper section 5.2): every (pf, row) position of the lattice
// along a fiber of a given length, with its arc length s and the rest transforms of its alpha and
// beta monomers in the fiber's frame. No fiber is needed here: a slot lives in the local cylinder
// frame of the fiber at arc length s (x = fiber normal, y = binormal, z = tangent towards the plus
// end); lattice_place.h puts slots along a Fiber.
//
// Layout (lattice_spec.h): monomer k of protofilament p is at azimuth phi = p twist + k omega and at
// lattice-axial position u = u0 - p rise + k a. Row r of protofilament p is the dimer of monomers
// k = 2 r + o_p (alpha, towards the minus end) and k + 1 (beta, towards the plus end), with o_p the
// alpha parity (0 except on odd protofilaments of an A-lattice). Rows count from 0 at the minus end
// on every protofilament, so both ends are the helical staircase of a real lattice: protofilament
// N - 1 starts at s = 0, protofilament 0 about (N - 1) rise higher. A protofilament holds every row
// whose monomers lie inside [0, length]. With compaction the lattice coordinate u maps to arc length
// s piecewise linearly (expanded by gtp/gdp in the plus-end GTP region).
//
// Monomer frame (docs/architecture.md, binding): origin at the monomer centroid, +z along the
// protofilament towards the plus end (tilted by the supertwist), +x radially outward, +y = z x x.
//
// Storage is a structure of arrays ordered row by row (row 0 of every protofilament, then row 1, ...),
// so s grows with the slot index up to (N - 1) rise: 9 bytes per slot. Rest transforms are computed
// on demand from small per-protofilament and per-monomer rotation tables (a few multiplications).
#pragma once

#include "anim/frame.h"
#include "core/transform.h"
#include "lattice/lattice_spec.h"

#include <cstdint>
#include <vector>

namespace tubule {

// Rest transforms of one dimer relative to the fiber frame at the slot's arc length s.
struct DimerRest {
  Transform alpha;
  Transform beta;
};

// A lateral neighbour of a dimer slot.
struct LateralNeighbour {
  int pf = -1;
  int row = -1;               // may be outside [0, rows(pf)) near the ends
  bool homotypic = true;      // alpha next to alpha (B-type); false across the seam or in an A-lattice
  bool exists = false;        // the neighbour row is inside the lattice
};

class MicrotubuleLattice {
 public:
  MicrotubuleLattice() = default;
  // Lays every slot of a microtubule of `length_nm` (> 0) with the derived geometry.
  MicrotubuleLattice(const LatticeGeometry& geometry, double length_nm);

  const LatticeGeometry& geometry() const { return g_; }
  double length_nm() const { return length_nm_; }
  std::size_t size() const { return s_.size(); }  // dimer slots
  int protofilaments() const { return g_.protofilaments; }
  int rows(int pf) const { return rows_[static_cast<std::size_t>(pf)]; }
  int max_rows() const { return max_rows_; }

  // Per-slot SoA.
  const std::vector<std::uint8_t>& pf() const { return pf_; }
  const std::vector<std::int32_t>& row() const { return row_; }
  const std::vector<float>& s_nm() const { return s_; }  // arc length of the dimer centre

  // Index of the first slot of a row (rows are stored contiguously); first_slot(max_rows()) == size().
  std::size_t first_slot(int row) const { return row_start_[static_cast<std::size_t>(row)]; }

  // Monomer index k along protofilament pf of a slot's alpha (beta is k + 1).
  int alpha_k(int pf, int row) const { return 2 * row + g_.alpha_parity(pf); }
  // Lattice-axial coordinate u (before compaction) of monomer k of protofilament pf.
  double monomer_u(int pf, int k) const { return u0_ + k * g_.monomer_axial_nm - pf * g_.rise_nm; }
  // Arc length of a lattice-axial coordinate (identity without compaction).
  double s_of_u(double u) const { return u <= u_gtp_ ? u : u_gtp_ + (u - u_gtp_) * gtp_ratio_; }
  double u_of_s(double s) const { return s <= u_gtp_ ? s : u_gtp_ + (s - u_gtp_) / gtp_ratio_; }
  // Arc length of a slot's alpha or beta centroid.
  double monomer_s(std::size_t slot, Subunit which) const;
  // Arc length where the expanded GTP region starts (length_nm() when there is none).
  double gtp_region_start_nm() const { return compaction_ ? s_of_u(u_gtp_) : length_nm_; }
  Nucleotide nucleotide(std::size_t slot) const {
    return compaction_ && s_[slot] >= gtp_start_s_ ? Nucleotide::Gtp : Nucleotide::Gdp;
  }

  // Geometry of a protofilament at arc length s, in the fiber frame (what the cap generator bends):
  // its azimuth, the outward radial direction (x, y, 0), the in-surface lateral direction
  // (-y, x, 0) towards increasing azimuth, and its unit direction towards the plus end.
  double pf_azimuth_rad(int pf, double s_nm) const;
  Vec3 pf_radial(int pf, double s_nm) const;
  Vec3 pf_lateral(int pf, double s_nm) const;
  Vec3 pf_direction(int pf, double s_nm) const;

  // Rest transform of a slot's monomer relative to the fiber frame at that monomer's own arc length
  // (monomer_s): position (R cos phi, R sin phi, 0). Exact along curved fibers when each monomer
  // samples its own frame.
  Transform monomer_rest(std::size_t slot, Subunit which) const;
  // Rest transforms of alpha and beta relative to the fiber frame at the slot's s (z = -+ half a
  // monomer repeat): one fiber sample per dimer, exact on straight fibers.
  DimerRest rest(std::size_t slot) const;

  // The lateral neighbour of a slot towards increasing (side = +1) or decreasing (-1) azimuth, found
  // from the alpha monomer's lateral contact.
  LateralNeighbour lateral_neighbour(int pf, int row, int side) const;

 private:
  // Rotation about z by half an angle, as (cos, sin) of the half angle.
  struct HalfTurn {
    float c = 1.0f, s = 0.0f;
  };
  HalfTurn monomer_turn(int pf, int k) const;
  Transform rest_from_turn(HalfTurn h, float z_nm) const;

  LatticeGeometry g_;
  double length_nm_ = 0.0;
  double u0_ = 0.0;            // u of monomer k = 0 of protofilament 0
  bool compaction_ = false;
  double u_gtp_ = 0.0;         // u where the GTP region starts
  double gtp_ratio_ = 1.0;     // gtp / gdp dimer repeat
  float gtp_start_s_ = 0.0f;
  int max_rows_ = 0;
  std::vector<int> rows_;                // per protofilament
  std::vector<std::size_t> row_start_;   // per row, + 1
  std::vector<HalfTurn> pf_turn_;        // p twist, per protofilament
  std::vector<HalfTurn> k_turn_;         // k omega, per monomer index
  Quat tilt_{1.0f, 0.0f, 0.0f, 0.0f};    // protofilament tilt about local x
  std::vector<std::uint8_t> pf_;
  std::vector<std::int32_t> row_;
  std::vector<float> s_;
};

}  // namespace tubule
