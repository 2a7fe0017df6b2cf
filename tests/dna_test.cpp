// The DNA model (Fig. 14) measured from the evaluated Frame: B-DNA rise, twist and diameter in the wound
// state, a flat ladder at the end, the unwinding front running along the strand (IDT order), no tear in
// the backbone while it passes, and the DNA following a curved path.
#include "dna/dna.h"
#include "model/model.h"
#include "molecule/dna_template.h"
#include "scene/scene_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tubule {
namespace {

constexpr float kPi_f = 3.14159265f;

// Position of strand I's (or II's) phosphorus atom of base pair k: the phosphate instance's transform
// applied to the P atom of its template.
Vec3 phosphorus(const Frame& f, std::size_t k, int strand) {
  static const Vec3 p_local = [] {
    auto t = dna_templates();
    for (const Sphere& s : t[0].at(Lod::Atoms))
      if (std::abs(s.radius_nm - 0.180f) < 1e-6f) return s.center_nm;  // the only P atom (Bondi 1.80 A)
    return Vec3(0.0f);
  }();
  return f.transform(k * kDnaInstancesPerBasePair + 3 * strand).apply(p_local);
}

Scene straight_scene(std::int64_t bp, const std::string& extra = "") {
  std::string toml = "[scene]\nduration_s = 4.0\n[dna]\nbase_pairs = " + std::to_string(bp) +
                     "\nsequence = \"ATGCAATTGC\"\n" + extra;
  return read_scene_string(toml, "dna.toml").scene;
}

TEST(Dna, WoundHelixHasBDnaRiseTwistAndDiameter) {
  Scene scene = straight_scene(21);
  Model model = build_model(scene);
  Frame f = evaluate(model, 0.0);  // before unwind.start_s: fully wound
  ASSERT_EQ(f.size(), 21u * 6u);
  double rise_sum = 0.0, twist_sum = 0.0, radius_min = 1e9, radius_max = 0.0;
  for (std::size_t k = 0; k + 1 < 21; ++k) {
    Vec3 a = phosphorus(f, k, 0), b = phosphorus(f, k + 1, 0);
    rise_sum += b.z - a.z;  // the straight path runs along +z
    double da = std::atan2(b.y, b.x) - std::atan2(a.y, a.x);
    if (da > kPi_f) da -= 2 * kPi_f;
    if (da < -kPi_f) da += 2 * kPi_f;
    EXPECT_GT(da, 0.0) << "right-handed: the angle grows with z, base pair " << k;
    twist_sum += da;
  }
  for (std::size_t k = 0; k < 21; ++k)
    for (int strand = 0; strand < 2; ++strand) {
      Vec3 p = phosphorus(f, k, strand);
      double r = std::hypot(p.x, p.y);
      radius_min = std::min(radius_min, r), radius_max = std::max(radius_max, r);
    }
  EXPECT_NEAR(rise_sum / 20, 0.338, 1e-4);                  // nm per base pair
  EXPECT_NEAR(rad_to_deg(twist_sum / 20), 36.0, 1e-3);       // 10 bp per turn
  EXPECT_NEAR(2 * radius_min, 2 * 0.891, 2e-3);              // phosphorus diameter, Arnott fibre model
  EXPECT_NEAR(2 * radius_max, 2 * 0.891, 2e-3);
  // The base pairs sit on the axis: each pair's two C1'-bearing sugars are ~1.05 nm apart (B-DNA 10.5 A).
  for (std::size_t k = 0; k < 21; ++k) {
    Vec3 s1 = f.position(k * 6 + 1), s2 = f.position(k * 6 + 4);
    EXPECT_NEAR(std::hypot(0.5f * (s1.x + s2.x), 0.5f * (s1.y + s2.y)), 0.0, 0.35) << k;
  }
}

TEST(Dna, SolutionTwistIsAParameter) {
  Scene scene = straight_scene(22, "bp_per_turn = 10.5\n");
  Frame f = evaluate(build_model(scene), 0.0);
  Vec3 a = phosphorus(f, 0, 0), b = phosphorus(f, 21, 0);
  double turns = (std::atan2(b.y, b.x) - std::atan2(a.y, a.x)) / (2 * kPi);
  turns -= std::floor(turns);  // 21 steps of 360/10.5 deg = exactly 2 turns
  EXPECT_NEAR(std::min(turns, 1 - turns), 0.0, 1e-4);
}

TEST(Dna, UnwoundAtTheEndIsAFlatLadder) {
  Scene scene = straight_scene(30);
  Model model = build_model(scene);
  Frame wound = evaluate(model, 0.0), ladder = evaluate(model, 4.0);
  double rise = dna_ladder_rise_nm(*scene.dna);
  EXPECT_NEAR(rise, 0.646, 2e-3);  // sqrt(0.338^2 + (2 * 0.891 * sin 18 deg)^2)
  Vec3 p0 = phosphorus(ladder, 0, 0);
  for (std::size_t k = 0; k < 30; ++k) {
    Vec3 p = phosphorus(ladder, k, 0);
    EXPECT_NEAR(std::atan2(p.y, p.x), std::atan2(p0.y, p0.x), 1e-4) << "twist left at base pair " << k;
    if (k > 0) {
      EXPECT_NEAR(p.z - phosphorus(ladder, k - 1, 0).z, rise, 1e-4);
    }
    for (int g = 0; g < 6; ++g) EXPECT_EQ(ladder.phase[k * 6 + g], Phase::Assembled);
    for (int g = 0; g < 6; ++g) EXPECT_EQ(wound.phase[k * 6 + g], Phase::Free);
  }
  // The anchor (base pair 0) does not move; the backbone keeps its length.
  for (int g = 0; g < 6; ++g) EXPECT_LT(glm::distance(wound.position(g), ladder.position(g)), 1e-5f);
  EXPECT_NEAR(glm::distance(phosphorus(wound, 0, 0), phosphorus(wound, 1, 0)), rise, 1e-4);
}

// Index of the first base pair not yet unwound (n if all are).
std::size_t front(const Frame& f, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k)
    if (f.phase[k * 6] != Phase::Assembled) return k;
  return n;
}

TEST(Dna, UnwindingRunsAlongTheStrand) {
  Scene scene = straight_scene(40);
  Model model = build_model(scene);
  const auto& timing = model.dna->steps.transitions[0].timing;
  ASSERT_EQ(timing.size(), 39u);
  for (std::size_t m = 1; m < timing.size(); ++m) EXPECT_GT(timing[m].t0, timing[m - 1].t0) << m;
  EXPECT_DOUBLE_EQ(timing.front().t0, scene.dna->unwind.start_s);
  EXPECT_DOUBLE_EQ(timing.back().t1, scene.dna->unwind.end_s);
  std::size_t last = 0;
  bool saw_middle = false;
  for (double t = 0.0; t <= 4.0; t += 0.25) {
    Frame f = evaluate(model, t);
    std::size_t fr = front(f, 40);
    EXPECT_GE(fr, last) << "the front never runs backwards, t = " << t;
    last = fr;
    if (fr > 5 && fr < 35) {
      saw_middle = true;
      EXPECT_NE(f.phase[39 * 6], Phase::Assembled) << "the far end is not unwound yet at t = " << t;
    }
  }
  EXPECT_TRUE(saw_middle);
  EXPECT_EQ(last, 40u);

  // From the end: the order reverses and the last base pair stays in place.
  Scene rev = straight_scene(40, "[dna.unwind]\ndirection = \"from_end\"\n");
  Model mr = build_model(rev);
  const auto& tr = mr.dna->steps.transitions[0].timing;
  for (std::size_t m = 1; m < tr.size(); ++m) EXPECT_LT(tr[m].t0, tr[m - 1].t0) << m;
  Frame a = evaluate(mr, 0.0), b = evaluate(mr, 4.0);
  EXPECT_LT(glm::distance(a.position(39 * 6), b.position(39 * 6)), 1e-5f);
  EXPECT_GT(glm::distance(a.position(0), b.position(0)), 5.0f);  // the ladder grew away from the anchor
}

TEST(Dna, BackboneStaysConnectedWhileTheFrontPasses) {
  Scene scene = straight_scene(40, "twist_noise_deg = 3.0\n");
  Model model = build_model(scene);
  const double wound = 0.646, opening = 0.15;
  for (double t = 0.0; t <= 4.0; t += 0.1) {
    Frame f = evaluate(model, t);
    for (std::size_t k = 0; k + 1 < 40; ++k)
      for (int strand = 0; strand < 2; ++strand) {
        double d = glm::distance(phosphorus(f, k, strand), phosphorus(f, k + 1, strand));
        ASSERT_GT(d, 0.58) << "t = " << t << " bp " << k;
        ASSERT_LT(d, wound + opening + 0.02) << "t = " << t << " bp " << k;
      }
  }
}

TEST(Dna, FollowsACurvedPath) {
  Scene scene = straight_scene(30, "[[dna.point]]\nx_nm = 0.0\n[[dna.point]]\nx_nm = 5.0\nz_nm = 5.0\n"
                                   "[[dna.point]]\nx_nm = 5.0\nz_nm = 15.0\n");
  Model model = build_model(scene);
  auto frames = dna_base_pair_frames(*model.dna, 0.0);
  ASSERT_EQ(frames.size(), 30u);
  for (std::size_t k = 0; k < 30; ++k) {
    FiberSample s = model.dna->path.sample(k * 0.338);
    EXPECT_LT(glm::distance(DVec3(frames[k].position), s.position_nm), 1e-3) << k;
    Vec3 axis = frames[k].rotation * Vec3(0, 0, 1);
    EXPECT_GT(glm::dot(axis, s.tangent), 0.9999f) << k;
  }
  // Phosphorus atoms stay 0.891 nm from the path's centreline.
  Frame f = evaluate(model, 0.0);
  for (std::size_t k = 0; k < 30; ++k) {
    Vec3 p = phosphorus(f, k, 1);
    Vec3 rel = p - frames[k].position;
    Vec3 axis = frames[k].rotation * Vec3(0, 0, 1);
    EXPECT_NEAR(glm::length(rel - glm::dot(rel, axis) * axis), 0.891, 2e-3) << k;
  }
}

TEST(Dna, SequencePairsAndIsDeterministic) {
  Scene scene = straight_scene(12);
  Frame f = evaluate(build_model(scene), 0.0);
  const std::string seq = "ATGCAATTGC";
  for (std::size_t k = 0; k < 12; ++k) {
    auto b1 = static_cast<bdna::Group>(f.template_id[k * 6 + 2]);
    auto b2 = static_cast<bdna::Group>(f.template_id[k * 6 + 5]);
    EXPECT_EQ(b1, bdna::base_group(seq[k % seq.size()])) << k;
    EXPECT_EQ(b2, bdna::complement(b1)) << k;
    EXPECT_EQ(f.template_id[k * 6], 0);
    EXPECT_EQ(f.template_id[k * 6 + 4], 1);
    EXPECT_EQ(f.pf[k * 6 + 3], 1);
    EXPECT_EQ(f.row[k * 6 + 3], static_cast<std::int32_t>(k));
  }
  Scene r = read_scene_string("[scene]\nseed = 5\n[dna]\nbase_pairs = 50\n", "r.toml").scene;
  auto s1 = dna_sequence(*r.dna, 5, 2), s2 = dna_sequence(*r.dna, 5, 2), s3 = dna_sequence(*r.dna, 6, 2);
  EXPECT_EQ(s1, s2);
  EXPECT_NE(s1, s3);
  int counts[6] = {};
  for (auto g : s1) ++counts[static_cast<int>(g)];
  for (int g = 2; g < 6; ++g) EXPECT_GT(counts[g], 3) << g;
}

TEST(Dna, TemplatesHaveAtomsAndCoarseBeads) {
  auto t = dna_templates();
  EXPECT_EQ(t[0].at(Lod::Atoms).size(), 5u);   // P, OP1, OP2, O5', O3'
  EXPECT_EQ(t[1].at(Lod::Atoms).size(), 6u);   // deoxyribose without hydrogens
  EXPECT_EQ(t[2].at(Lod::Atoms).size(), 10u);  // adenine
  EXPECT_EQ(t[4].at(Lod::Atoms).size(), 11u);  // guanine
  for (const auto& m : t) {
    EXPECT_TRUE(m.colour.has_value()) << m.name;
    ASSERT_EQ(m.at(Lod::Blob).size(), 1u);
    EXPECT_GT(m.at(Lod::Blob)[0].radius_nm, 0.2f) << m.name;
    EXPECT_LT(m.at(Lod::Blob)[0].radius_nm, 0.5f) << m.name;
    EXPECT_LT(glm::length(m.at(Lod::Blob)[0].center_nm), 0.05f) << m.name << ": templates are centred";
  }
}

TEST(Dna, SceneErrorsPointAtTheKey) {
  auto errors = [](const std::string& toml) {
    try {
      read_scene_string(toml, "bad.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e1 = errors("[dna]\nbase_pairs = 10\nsequence = \"ATGX\"\n");
  EXPECT_NE(e1.find("bad.toml:3"), std::string::npos) << e1;
  EXPECT_NE(e1.find("'dna.sequence'"), std::string::npos) << e1;
  std::string e2 = errors("[dna]\nbase_pairs = 1\n");
  EXPECT_NE(e2.find("base_pairs"), std::string::npos) << e2;
  std::string e3 = errors("[dna]\n[dna.unwind]\nstart_s = 1.0\nend_s = 1.5\ntravel_s = 1.0\n");
  EXPECT_NE(e3.find("travel_s"), std::string::npos) << e3;
  std::string e4 = errors("[dna]\n[[dna.point]]\nx_nm = 1.0\n");
  EXPECT_NE(e4.find("at least two"), std::string::npos) << e4;
  std::string e5 = errors("[dna]\nbase_pair = 10\n");
  EXPECT_NE(e5.find("did you mean 'base_pairs'"), std::string::npos) << e5;
}

TEST(Dna, ExampleSceneEvaluates) {
  Scene scene = read_scene_file(test::scenes_dir() / "fig14-dna.toml").scene;
  ASSERT_TRUE(scene.dna.has_value());
  Model model = build_model(scene);
  Frame f = evaluate(model, scene.scene.duration_s * 0.5);
  EXPECT_EQ(f.size(), static_cast<std::size_t>(scene.dna->base_pairs * 6));
  int cap = 0;
  for (Phase p : f.phase) cap += p == Phase::Cap;
  EXPECT_GT(cap, 0) << "halfway through, part of the DNA is unwinding";
}

}  // namespace
}  // namespace tubule
