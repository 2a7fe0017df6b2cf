#include "lattice/lattice.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace tubule {

MicrotubuleLattice::MicrotubuleLattice(const LatticeGeometry& geometry, double length_nm)
    : g_(geometry), length_nm_(length_nm) {
  TUBULE_CHECK(std::isfinite(length_nm) && length_nm > 0.0);
  const int n = g_.protofilaments;
  const double a = g_.monomer_axial_nm;
  const double half = 0.5 * a;

  // u0: the lowest alpha minus-end face of all protofilaments is at u = 0.
  double shift = -1e300;
  for (int p = 0; p < n; ++p) shift = std::max(shift, p * g_.rise_nm - g_.alpha_parity(p) * a);
  u0_ = shift + half;

  // Compaction: the last gtp_length_nm of arc length holds the expanded lattice.
  double u_end = length_nm;
  compaction_ = g_.spec.compaction && g_.spec.gtp_length_nm > 0.0;
  if (compaction_) {
    gtp_ratio_ = g_.spec.gtp_dimer_length_nm / g_.spec.dimer_length_nm;
    double gtp_len = std::min(g_.spec.gtp_length_nm, length_nm);
    u_gtp_ = length_nm - gtp_len;
    u_end = u_gtp_ + gtp_len / gtp_ratio_;
  } else {
    u_gtp_ = length_nm;  // s_of_u is the identity below the end
  }

  rows_.assign(static_cast<std::size_t>(n), 0);
  for (int p = 0; p < n; ++p) {
    // Beta of row r: k = 2 r + o + 1; its plus face u0 - p rise + k a + a/2 <= u_end.
    double first_beta_face = monomer_u(p, g_.alpha_parity(p) + 1) + half;
    double room = u_end - first_beta_face;
    int r = room < -1e-9 ? 0 : static_cast<int>(std::floor(room / (2.0 * a) + 1e-9)) + 1;
    rows_[static_cast<std::size_t>(p)] = r;
    max_rows_ = std::max(max_rows_, r);
  }

  // Row-major: per row, every protofilament that reaches it. Along a protofilament consecutive rows
  // are 2 a apart; protofilaments differ by at most one row, so only the last row is partial.
  std::size_t total = 0;
  int min_rows = max_rows_;
  for (int r : rows_) total += static_cast<std::size_t>(r), min_rows = std::min(min_rows, r);
  pf_.resize(total);
  row_.resize(total);
  s_.resize(total);
  row_start_.resize(static_cast<std::size_t>(max_rows_) + 1);
  std::vector<double> u_centre(static_cast<std::size_t>(n));  // dimer centre of row 0: k + 1/2
  for (int p = 0; p < n; ++p) u_centre[static_cast<std::size_t>(p)] = monomer_u(p, g_.alpha_parity(p)) + half;
  std::size_t i = 0;
  for (int r = 0; r < max_rows_; ++r) {
    row_start_[static_cast<std::size_t>(r)] = i;
    const double du = 2.0 * a * r;
    const bool full = r < min_rows;
    for (int p = 0; p < n; ++p) {
      if (!full && r >= rows_[static_cast<std::size_t>(p)]) continue;
      double u = u_centre[static_cast<std::size_t>(p)] + du;
      pf_[i] = static_cast<std::uint8_t>(p);
      row_[i] = r;
      s_[i] = static_cast<float>(compaction_ ? s_of_u(u) : u);
      ++i;
    }
  }
  row_start_[static_cast<std::size_t>(max_rows_)] = i;
  TUBULE_CHECK_EQ(i, total);
  gtp_start_s_ = static_cast<float>(compaction_ ? u_gtp_ : length_nm);

  // Rotation tables (half angles), accumulated in double.
  pf_turn_.resize(static_cast<std::size_t>(n));
  for (int p = 0; p < n; ++p) {
    double h = 0.5 * p * g_.twist_rad;
    pf_turn_[static_cast<std::size_t>(p)] = {static_cast<float>(std::cos(h)), static_cast<float>(std::sin(h))};
  }
  std::size_t kmax = 2 * static_cast<std::size_t>(max_rows_) + 2;
  k_turn_.resize(kmax);
  // By recurrence (a complex multiplication per monomer, in double: drift ~1e-16 per step).
  const double step_c = std::cos(0.5 * g_.monomer_azimuth_rad), step_s = std::sin(0.5 * g_.monomer_azimuth_rad);
  double hc = 1.0, hs = 0.0;
  for (std::size_t k = 0; k < kmax; ++k) {
    k_turn_[k] = {static_cast<float>(hc), static_cast<float>(hs)};
    double c = hc * step_c - hs * step_s;
    hs = hs * step_c + hc * step_s;
    hc = c;
  }
  // The protofilament direction at azimuth 0 is cos(tilt) z + sin(tilt) y: a rotation of -tilt about x.
  tilt_ = axis_angle({1.0f, 0.0f, 0.0f}, static_cast<float>(-g_.pf_tilt_rad));
}

double MicrotubuleLattice::monomer_s(std::size_t slot, Subunit which) const {
  int p = pf_[slot];
  int k = alpha_k(p, row_[slot]) + (which == Subunit::Beta ? 1 : 0);
  return s_of_u(monomer_u(p, k));
}

double MicrotubuleLattice::pf_azimuth_rad(int pf, double s_nm) const {
  double k = (u_of_s(s_nm) - u0_ + pf * g_.rise_nm) / g_.monomer_axial_nm;
  return pf * g_.twist_rad + k * g_.monomer_azimuth_rad;
}

Vec3 MicrotubuleLattice::pf_radial(int pf, double s_nm) const {
  double phi = pf_azimuth_rad(pf, s_nm);
  return {static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)), 0.0f};
}

Vec3 MicrotubuleLattice::pf_lateral(int pf, double s_nm) const {
  double phi = pf_azimuth_rad(pf, s_nm);
  return {static_cast<float>(-std::sin(phi)), static_cast<float>(std::cos(phi)), 0.0f};
}

Vec3 MicrotubuleLattice::pf_direction(int pf, double s_nm) const {
  double phi = pf_azimuth_rad(pf, s_nm);
  double c = std::cos(g_.pf_tilt_rad), s = std::sin(g_.pf_tilt_rad);
  return {static_cast<float>(-s * std::sin(phi)), static_cast<float>(s * std::cos(phi)), static_cast<float>(c)};
}

MicrotubuleLattice::HalfTurn MicrotubuleLattice::monomer_turn(int pf, int k) const {
  const HalfTurn& a = pf_turn_[static_cast<std::size_t>(pf)];
  const HalfTurn& b = k_turn_[static_cast<std::size_t>(k)];
  return {a.c * b.c - a.s * b.s, a.s * b.c + a.c * b.s};
}

Transform MicrotubuleLattice::rest_from_turn(HalfTurn h, float z_nm) const {
  auto r = static_cast<float>(g_.radius_nm);
  Transform x;
  x.position = {r * (h.c * h.c - h.s * h.s), r * (2.0f * h.c * h.s), z_nm};
  // (cos, 0, 0, sin) * (tw, tx, 0, 0): a z turn after the tilt about x.
  x.rotation = Quat(h.c * tilt_.w, h.c * tilt_.x, h.s * tilt_.x, h.s * tilt_.w);
  return x;
}

Transform MicrotubuleLattice::monomer_rest(std::size_t slot, Subunit which) const {
  int p = pf_[slot];
  int k = alpha_k(p, row_[slot]) + (which == Subunit::Beta ? 1 : 0);
  return rest_from_turn(monomer_turn(p, k), 0.0f);
}

DimerRest MicrotubuleLattice::rest(std::size_t slot) const {
  int p = pf_[slot];
  int k = alpha_k(p, row_[slot]);
  DimerRest d;
  if (!compaction_) {
    auto half = static_cast<float>(0.5 * g_.monomer_axial_nm);
    d.alpha = rest_from_turn(monomer_turn(p, k), -half);
    d.beta = rest_from_turn(monomer_turn(p, k + 1), half);
    return d;
  }
  double s = s_[slot];
  d.alpha = rest_from_turn(monomer_turn(p, k), static_cast<float>(s_of_u(monomer_u(p, k)) - s));
  d.beta = rest_from_turn(monomer_turn(p, k + 1), static_cast<float>(s_of_u(monomer_u(p, k + 1)) - s));
  return d;
}

LateralNeighbour MicrotubuleLattice::lateral_neighbour(int pf, int row, int side) const {
  TUBULE_CHECK(side == 1 || side == -1);
  const int n = g_.protofilaments;
  int k = alpha_k(pf, row);
  int q = pf + side;
  // Closure: (p + N, k) == (p, k - S), so stepping past the last protofilament drops S monomers.
  if (q == n) {
    q = 0;
    k -= g_.start;
  } else if (q < 0) {
    q = n - 1;
    k += g_.start;
  }
  int rel = k - g_.alpha_parity(q);
  LateralNeighbour nb;
  nb.pf = q;
  nb.homotypic = (rel % 2 + 2) % 2 == 0;
  nb.row = static_cast<int>(std::floor(rel / 2.0));
  nb.exists = nb.row >= 0 && nb.row < rows(q);
  return nb;
}

}  // namespace tubule
