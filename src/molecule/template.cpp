#include "molecule/template.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubule {

std::string_view lod_name(Lod lod) {
  switch (lod) {
    case Lod::Atoms: return "atoms";
    case Lod::Residues: return "residues";
    case Lod::Beads: return "beads";
    case Lod::Blob: return "blob";
  }
  return "atoms";
}

Lod choose_lod(float px, const LodThresholds& th) {
  if (px < th.blob_below_px) return Lod::Blob;
  if (px < th.beads_below_px) return Lod::Beads;
  if (px < th.residues_below_px) return Lod::Residues;
  return Lod::Atoms;
}

void sphere_bounds(std::span<const Sphere> spheres, Vec3& lo, Vec3& hi) {
  lo = Vec3(std::numeric_limits<float>::max());
  hi = Vec3(-std::numeric_limits<float>::max());
  for (const Sphere& s : spheres) {
    lo = glm::min(lo, s.center_nm - Vec3(s.radius_nm));
    hi = glm::max(hi, s.center_nm + Vec3(s.radius_nm));
  }
  if (spheres.empty()) lo = hi = Vec3(0.0f);
}

namespace {

// Radius of a uniform ball with the same radius of gyration as the points: Rg^2 = 3/5 R^2.
float equivalent_radius(std::span<const Sphere> s, Vec3 c) {
  double sum = 0.0;
  for (const Sphere& p : s) sum += glm::dot(p.center_nm - c, p.center_nm - c);
  return static_cast<float>(std::sqrt(5.0 / 3.0 * sum / static_cast<double>(std::max<std::size_t>(1, s.size()))));
}

Vec3 centroid(std::span<const Sphere> s) {
  DVec3 c(0.0);
  for (const Sphere& p : s) c += DVec3(p.center_nm);
  return Vec3(c / static_cast<double>(std::max<std::size_t>(1, s.size())));
}

// Lloyd's k-means from a farthest-point start: deterministic, and each bead's radius covers the
// typical spread of its members so the union keeps the molecule's silhouette.
std::vector<Sphere> kmeans_beads(std::span<const Sphere> pts, int k) {
  std::vector<Sphere> out;
  if (pts.empty()) return out;
  k = std::min<int>(k, static_cast<int>(pts.size()));
  std::vector<Vec3> centres;
  Vec3 c = centroid(pts);
  std::size_t first = 0;
  float best = std::numeric_limits<float>::max();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    float d = glm::distance(pts[i].center_nm, c);
    if (d < best) best = d, first = i;
  }
  centres.push_back(pts[first].center_nm);
  std::vector<float> dmin(pts.size(), std::numeric_limits<float>::max());
  while (static_cast<int>(centres.size()) < k) {
    std::size_t far = 0;
    float fd = -1.0f;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      dmin[i] = std::min(dmin[i], glm::distance(pts[i].center_nm, centres.back()));
      if (dmin[i] > fd) fd = dmin[i], far = i;
    }
    centres.push_back(pts[far].center_nm);
  }
  std::vector<int> label(pts.size(), 0);
  for (int iter = 0; iter < 25; ++iter) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      float bd = std::numeric_limits<float>::max();
      for (int j = 0; j < k; ++j) {
        float d = glm::dot(pts[i].center_nm - centres[j], pts[i].center_nm - centres[j]);
        if (d < bd) bd = d, label[i] = j;
      }
    }
    std::vector<DVec3> sum(k, DVec3(0.0));
    std::vector<int> n(k, 0);
    for (std::size_t i = 0; i < pts.size(); ++i) sum[label[i]] += DVec3(pts[i].center_nm), ++n[label[i]];
    for (int j = 0; j < k; ++j)
      if (n[j] > 0) centres[j] = Vec3(sum[j] / static_cast<double>(n[j]));
  }
  std::vector<double> spread(k, 0.0), member_r(k, 0.0);
  std::vector<int> n(k, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int j = label[i];
    spread[j] += glm::dot(pts[i].center_nm - centres[j], pts[i].center_nm - centres[j]);
    member_r[j] += pts[i].radius_nm;
    ++n[j];
  }
  for (int j = 0; j < k; ++j) {
    if (n[j] == 0) continue;
    double rms = std::sqrt(spread[j] / n[j]);
    out.push_back({centres[j], static_cast<float>(rms + member_r[j] / n[j])});
  }
  return out;
}

}  // namespace

void derive_coarse_lods(MoleculeTemplate& t, int bead_count) {
  auto& atoms = t.lods[static_cast<int>(Lod::Atoms)];
  auto& residues = t.lods[static_cast<int>(Lod::Residues)];
  TUBULE_CHECK(!residues.empty() || !atoms.empty());
  if (residues.empty()) residues = atoms;
  if (atoms.empty()) atoms = residues;
  t.lods[static_cast<int>(Lod::Beads)] = kmeans_beads(residues, bead_count);
  Vec3 c = centroid(atoms);
  t.lods[static_cast<int>(Lod::Blob)] = {Sphere{c, equivalent_radius(atoms, c)}};
  sphere_bounds(atoms, t.bounds_min_nm, t.bounds_max_nm);
  float r = 0.0f;
  for (const auto& level : t.lods)
    for (const Sphere& s : level) r = std::max(r, glm::length(s.center_nm) + s.radius_nm);
  t.bounding_radius_nm = r;
}

MoleculeTemplate sphere_template(float radius_nm, std::string name) {
  MoleculeTemplate t;
  t.name = std::move(name);
  for (auto& level : t.lods) level = {Sphere{Vec3(0.0f), radius_nm}};
  t.bounds_min_nm = Vec3(-radius_nm);
  t.bounds_max_nm = Vec3(radius_nm);
  t.bounding_radius_nm = radius_nm;
  return t;
}

}  // namespace tubule
