// The cap generator (paper 5.3) measured from the Frame it writes: phases against L(t), continuity at
// 30 fps across catastrophe and rescue, the growing sheet and the shrinking curls, hydrolysis.
#include "cap/cap.h"
#include "lattice/lattice_spec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

namespace tubule {
namespace {

constexpr double kFiberNm = 1200.0;

LatticeSpec quiet_spec() {
  LatticeSpec s;
  s.noise_amplitude_nm = 0.0;  // a straight tube along +z: axial position = z
  return s;
}

CapModel make_model(LengthTrack length, CapParams params = {}, LatticeSpec spec = quiet_spec(),
                    RestTransforms rest = RestTransforms::Keep) {
  CapModel model;
  model.params = params;
  Fiber fiber = Fiber::straight({0, 0, 0}, {0, 0, 1}, kFiberNm);
  MicrotubuleLattice lattice(derive_lattice(spec), kFiberNm);
  LatticeNoise noise = LatticeNoise::for_microtubule(spec, 1, 0);
  model.microtubules.push_back(build_cap_microtubule(0, std::move(fiber), std::move(lattice), noise, std::move(length), params, 1, rest));
  return model;
}

Frame frame_at(const CapModel& m, double t) {
  Frame f;
  evaluate_cap(m, t, f);
  return f;
}

// Grows 300 -> 600 nm at 7.2 um/min (120 nm/s, Cassimeris 1988), shrinks at 17.3 um/min (288 nm/s) to
// 350 nm, grows again: one catastrophe and one rescue.
LengthTrack catastrophe_rescue() {
  double g = 0.12, s = 17.3 / 60.0;  // um/s
  double t1 = 0.3 / g, t2 = t1 + 0.25 / s, t3 = t2 + 0.3 / g;
  return LengthTrack::from_points({{0, 0.3}, {t1, 0.6}, {t2, 0.35}, {t3, 0.65}});
}

using Key = std::tuple<int, int, int>;  // pf, row, subunit

std::map<Key, std::size_t> index_of(const Frame& f) {
  std::map<Key, std::size_t> m;
  for (std::size_t k = 0; k < f.size(); ++k) m[{f.pf[k], f.row[k], static_cast<int>(f.subunit[k])}] = k;
  return m;
}

TEST(Cap, PhaseCountsFollowTheLengthAndTheCapLength) {
  CapParams p;
  CapModel model = make_model(catastrophe_rescue(), p);
  const CapMicrotubule& mt = model.microtubules[0];
  const auto& s = mt.lattice.s_nm();
  for (double t : {0.0, 1.0, 2.4, 2.6, 3.0, 3.5, 4.0, 6.0}) {
    Frame f = frame_at(model, t);
    double tip = mt.length.length_um(t) * 1000.0;
    double cap = p.cap_length_nm.value, cloud = p.free_cloud_length_nm.value;
    std::size_t want[3] = {0, 0, 0};  // free, cap, assembled dimers
    for (double sd : s) {
      if (tip - sd >= cap) {
        ++want[2];
      } else if (tip - sd > 0) {
        ++want[1];
      } else if (tip - sd >= -cloud) {
        ++want[0];
      }
    }
    std::size_t got[3] = {0, 0, 0};
    std::map<std::pair<int, int>, int> phase_by_slot;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (f.subunit[k] == Subunit::Alpha) ++got[static_cast<int>(f.phase[k])];
      // Both monomers of a dimer share the phase.
      auto [it, fresh] = phase_by_slot.try_emplace({f.pf[k], f.row[k]}, static_cast<int>(f.phase[k]));
      if (!fresh) {
        EXPECT_EQ(it->second, static_cast<int>(f.phase[k]));
      }
      // No assembled dimer beyond the tip (z is the axial position on this straight fiber).
      if (f.phase[k] == Phase::Assembled) {
        EXPECT_LE(f.pz[k], tip + 2.1) << t;
      }
    }
    EXPECT_EQ(got[2], want[2]) << "assembled at t = " << t;
    EXPECT_EQ(got[1], want[1]) << "cap at t = " << t;
    EXPECT_EQ(got[0], want[0]) << "free at t = " << t;
    EXPECT_EQ(f.size(), 2 * (want[0] + want[1] + want[2]));
    // Association order follows axial position: along each protofilament, phases never rise again.
    std::map<int, int> last;  // pf -> phase of the previous row
    for (auto& [slot, ph] : phase_by_slot) {  // ordered by (pf, row)
      auto it = last.find(slot.first);
      if (it != last.end()) {
        EXPECT_LE(ph, it->second) << "pf " << slot.first << " row " << slot.second;
      }
      last[slot.first] = ph;
    }
  }
}

// The largest distance any monomer moves between consecutive frames.
double max_jump(const CapModel& model, double t0, double t1, double dt) {
  Frame prev = frame_at(model, t0);
  double worst = 0.0;
  for (double t = t0 + dt; t <= t1; t += dt) {
    Frame f = frame_at(model, t);
    auto idx = index_of(prev);
    for (std::size_t k = 0; k < f.size(); ++k) {
      auto it = idx.find({f.pf[k], f.row[k], static_cast<int>(f.subunit[k])});
      if (it == idx.end()) continue;  // entered the free cloud
      worst = std::max(worst, static_cast<double>(glm::length(f.position(k) - prev.position(it->second))));
    }
    prev = std::move(f);
  }
  return worst;
}

TEST(Cap, NoMonomerJumpsBetweenFramesAcrossCatastropheAndRescue) {
  CapParams p;
  CapModel model = make_model(catastrophe_rescue(), p);
  const double dt = 1.0 / 30.0;
  const double v_max = 17.3 / 60.0 * 1000.0;  // nm/s, the fastest the tip moves
  const double dl = v_max * dt;                // tip travel per frame
  const double R = 10.9, N = 13, A = p.free_displacement_nm.value, cap = p.cap_length_nm.value;
  const double cloud = p.free_cloud_length_nm.value, join = p.join_length_nm.value;
  const double kappa = deg_to_rad(p.peel_curvature_deg_per_dimer.value) / 8.12;  // rad per nm
  // Derived bound (see cap.h for the construction). Distances a monomer's places can be apart:
  //  noise: |v0 - base| <= sqrt(3) A (three channels of amplitude A);
  //  sheet: unrolled up to (N - 1) / 2 spacings from the centre plus 2 R back to the tangent plane, and
  //         turned by bend + flap over at most cap + cloud from the hinge;
  //  curl:  on an arc of length <= cap: radial (1 - cos) / kappa, axial <= cap.
  double noise = std::sqrt(3.0) * A;
  double bend = deg_to_rad(p.sheet_bend_deg.value + p.sheet_flap_deg.value);
  double d_sheet = (N - 1) / 2 * p.sheet_pf_spacing_nm.value + 2 * R + (cap + cloud) * 2 * std::sin(bend / 2);
  double d_curl = std::hypot((1 - std::cos(kappa * cap)) / kappa, cap) + 4.1;
  double d_shape = std::max(d_sheet, d_curl);
  // Per frame: the free noise itself moves <= 2 A per noise cell per channel; the tip moves dl and
  // drags every weight (smoothstep slope <= 1.5) over its length scale: attach and break-off (join),
  // zip (zip_fraction * cap), free-cloud following (cloud); the shapes move with the hinge by <= dl
  // (plus the monomer's half-repeat turning with the curl); the blend moves dt / transition_s; the
  // flapping turns the sheet.
  double per_frame_noise = std::sqrt(3.0) * 2.0 * A * p.free_noise_hz.value * dt;
  double weights = dl * 1.5 * (2.0 * noise / join + d_sheet / (p.zip_fraction.value * cap) + d_shape / cloud);
  double shapes = dl * (1.0 + kappa * 2.03);
  double blend = dt / p.transition_s.value * (d_sheet + d_curl);
  double flap = (cap + cloud) * deg_to_rad(p.sheet_flap_deg.value) * 2.0 * p.sheet_flap_hz.value * 1.5 * dt;
  double bound = per_frame_noise + weights + shapes + blend + flap;
  double worst = max_jump(model, 0.0, 7.0, dt);
  EXPECT_LE(worst, bound);
  // The bound is not vacuous: switching the shapes in one frame breaks it.
  CapParams sudden = p;
  sudden.transition_s = 1e-4;
  sudden.sheet_bend_deg = 60.0;
  CapModel switched = make_model(catastrophe_rescue(), sudden);
  double worst_switched = max_jump(switched, 2.0, 3.5, dt);
  std::printf("max jump %.2f nm, bound %.2f nm, switched in one frame %.2f nm\n", worst, bound, worst_switched);
  EXPECT_GT(worst_switched, bound);
}

// Dimer centres (midpoint of alpha and beta) and the alpha's axis, by (pf, row).
struct Dimer {
  Vec3 centre;
  Vec3 axis;
  Phase phase;
};
std::map<std::pair<int, int>, Dimer> dimers(const Frame& f) {
  std::map<std::pair<int, int>, Vec3> alpha, beta;
  std::map<std::pair<int, int>, Dimer> out;
  for (std::size_t k = 0; k < f.size(); ++k) (f.subunit[k] == Subunit::Alpha ? alpha : beta)[{f.pf[k], f.row[k]}] = f.position(k);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f.subunit[k] != Subunit::Alpha || !beta.count({f.pf[k], f.row[k]})) continue;
    Vec3 a = f.position(k), b = beta[{f.pf[k], f.row[k]}];
    out[{f.pf[k], f.row[k]}] = {0.5f * (a + b), f.transform(k).rotation * Vec3(0, 0, 1), f.phase[k]};
  }
  return out;
}

CapParams still_params() {
  CapParams p;
  p.free_displacement_nm = 0.0;  // shapes only: no free motion, no flapping
  p.free_rotation_deg = 0.0;
  p.sheet_flap_deg = 0.0;
  p.cap_length_nm = 120.0;
  p.zip_fraction = 0.3;
  return p;
}

TEST(Cap, GrowingSheetLiesSideBySideAndIsBentByTheSheetAngle) {
  CapParams p = still_params();
  CapModel model = make_model(LengthTrack::from_points({{0, 0.3}, {10, 1.1}}), p);
  double t = 4.0, tip = model.microtubules[0].length.length_um(t) * 1000.0;
  auto d = dimers(frame_at(model, t));
  double flat_from = 0.0, flat_to = p.cap_length_nm.value * (1 - p.zip_fraction.value);  // distance behind the tip
  int bends = 0, pairs = 0;
  for (auto& [key, dm] : d) {
    auto next = d.find({key.first, key.second + 1});
    auto side = d.find({key.first + 1, key.second});
    auto in_flat = [&](const Dimer& x) { return x.phase == Phase::Cap; };
    // Use the arc length of the slot for the region test.
    const auto& lat = model.microtubules[0].lattice;
    auto dist = [&](int pf, int row) {
      for (std::size_t k = lat.first_slot(row); k < lat.first_slot(row + 1); ++k)
        if (lat.pf()[k] == pf) return tip - lat.s_nm()[k];
      return -1.0;
    };
    double dd = dist(key.first, key.second);
    if (!in_flat(dm) || dd <= flat_from || dd >= flat_to) continue;
    if (next != d.end() && dist(key.first, key.second + 1) > flat_from) {
      Vec3 step = next->second.centre - dm.centre;
      double angle = rad_to_deg(std::acos(std::clamp(static_cast<double>(glm::normalize(step).z), -1.0, 1.0)));
      EXPECT_NEAR(angle, p.sheet_bend_deg.value, 0.1 * p.sheet_bend_deg.value) << key.first << " " << key.second;
      ++bends;
    }
    if (side != d.end() && dist(key.first + 1, key.second) < flat_to && dist(key.first + 1, key.second) > flat_from) {
      double gap = glm::length(side->second.centre - dm.centre);
      EXPECT_NEAR(gap, 5.0, 0.5) << key.first << " " << key.second;  // side by side, ~5 nm apart
      ++pairs;
    }
  }
  EXPECT_GT(bends, 30);
  EXPECT_GT(pairs, 30);
}

TEST(Cap, ShrinkingProtofilamentsCurlWithThePeelCurvatureAndStayInContact) {
  CapParams p = still_params();
  p.cap_length_nm = 60.0;
  CapModel model = make_model(LengthTrack::from_points({{0, 1.1}, {10, 0.3}}), p);
  double t = 3.0, tip = model.microtubules[0].length.length_um(t) * 1000.0;  // blend done after 1 s
  const auto& lat = model.microtubules[0].lattice;
  auto d = dimers(frame_at(model, t));
  double hinge = tip - p.cap_length_nm.value, brk = p.peel_break_dimers.value * 8.12;
  int links = 0;
  for (std::size_t k = 0; k < lat.size(); ++k) {
    int pf = lat.pf()[k], row = lat.row()[k];
    double sigma = lat.s_nm()[k] - hinge;
    if (sigma < 0.0 || sigma + 8.12 > brk) continue;  // both dimers of the link in the curl, not broken
    auto a = d.find({pf, row}), b = d.find({pf, row + 1});
    if (a == d.end() || b == d.end()) continue;
    double gap = glm::length(b->second.centre - a->second.centre);
    EXPECT_NEAR(gap, 8.1, 0.81) << pf << " " << row;
    double turn = rad_to_deg(std::acos(std::clamp(static_cast<double>(glm::dot(a->second.axis, b->second.axis)), -1.0, 1.0)));
    EXPECT_NEAR(turn, p.peel_curvature_deg_per_dimer.value, 0.1 * p.peel_curvature_deg_per_dimer.value) << pf << " " << row;
    // Outward: the later dimer is farther from the axis.
    EXPECT_GT(std::hypot(b->second.centre.x, b->second.centre.y), std::hypot(a->second.centre.x, a->second.centre.y));
    ++links;
  }
  EXPECT_GT(links, 26);
}

TEST(Cap, GtpCapMatchesTheCapLengthAndVanishesWhenShrinking) {
  CapParams p;
  p.gtp_cap_length_nm = 100.0;
  p.hydrolysis_region_nm = 0.0;
  // Grow to 10 s, then shrink.
  CapModel model = make_model(LengthTrack::from_points({{0, 0.3}, {5, 0.9}, {7, 0.5}}), p);
  const CapMicrotubule& mt = model.microtubules[0];
  for (double t : {4.0, 6.5}) {
    Frame f = frame_at(model, t);
    double tip = mt.length.length_um(t) * 1000.0;
    int gtp = 0, want = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (f.subunit[k] == Subunit::Alpha) {
        EXPECT_EQ(f.nucleotide[k], Nucleotide::None);
        continue;
      }
      EXPECT_NE(f.nucleotide[k], Nucleotide::None);
      if (f.phase[k] != Phase::Free && f.nucleotide[k] == Nucleotide::Gtp) ++gtp;
    }
    for (std::size_t k = 0; k < mt.lattice.size(); ++k) {
      double d_dimer = tip - mt.lattice.s_nm()[k];
      double d_beta = tip - mt.s_of(2 * k + 1);
      if (d_dimer > 0 && d_beta <= 100.0) ++want;
    }
    if (t < 5.0) {
      EXPECT_EQ(gtp, want);
      EXPECT_NEAR(gtp, 13 * 100.0 / 8.12, 13);  // one beta per protofilament per dimer repeat
    } else {
      EXPECT_EQ(gtp, 0) << "a shrinking end has lost its cap";
    }
  }
}

void expect_same_frames(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.px, b.px);
  EXPECT_EQ(a.py, b.py);
  EXPECT_EQ(a.pz, b.pz);
  EXPECT_EQ(a.qw, b.qw);
  EXPECT_EQ(a.qx, b.qx);
  EXPECT_EQ(a.qy, b.qy);
  EXPECT_EQ(a.qz, b.qz);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.vz, b.vz);
  EXPECT_EQ(a.template_id, b.template_id);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.nucleotide, b.nucleotide);
  EXPECT_EQ(a.mt, b.mt);
  EXPECT_EQ(a.pf, b.pf);
  EXPECT_EQ(a.row, b.row);
  EXPECT_EQ(a.subunit, b.subunit);
}

TEST(Cap, RestTransformsComputedOnDemandEqualThePrecomputedOnes) {
  // A straight fiber without lattice noise can keep no per-monomer rest arrays; filling them in must
  // not change a single bit of any frame (with fiber motion and velocities too), so both paths agree.
  CapModel lazy = make_model(catastrophe_rescue(), {}, quiet_spec(), RestTransforms::ComputeWhereCheap);
  CapMicrotubule& l = lazy.microtubules[0];
  ASSERT_TRUE(l.rest_on_demand());
  EXPECT_FALSE(make_model(catastrophe_rescue()).microtubules[0].rest_on_demand());  // Keep keeps them
  FiberMotion motion;
  motion.amplitude_nm = 20.0;
  motion.key = 5;
  l.fiber.set_motion(motion);
  CapModel stored = lazy;
  CapMicrotubule& st = stored.microtubules[0];
  std::size_t n = 2 * st.lattice.size();
  for (auto* v : {&st.px, &st.py, &st.pz, &st.qw, &st.qx, &st.qy, &st.qz, &st.s_nm}) v->resize(n);
  for (std::size_t m = 0; m < n; ++m) {
    Transform x = l.rest(m);
    st.px[m] = x.position.x, st.py[m] = x.position.y, st.pz[m] = x.position.z;
    st.qw[m] = x.rotation.w, st.qx[m] = x.rotation.x, st.qy[m] = x.rotation.y, st.qz[m] = x.rotation.z;
    st.s_nm[m] = l.s_of(m);
  }
  ASSERT_FALSE(st.rest_on_demand());
  for (double t : {0.0, 1.3, 2.7, 4.1}) {
    Frame a, b;
    evaluate_cap(lazy, t, a, 1.0 / 60.0);
    evaluate_cap(stored, t, b, 1.0 / 60.0);
    expect_same_frames(a, b);
  }
  // With lattice noise the rest transforms are precomputed whatever was asked.
  LatticeSpec noisy;
  EXPECT_FALSE(make_model(catastrophe_rescue(), {}, noisy, RestTransforms::ComputeWhereCheap).microtubules[0].rest_on_demand());
}

TEST(Cap, DeferredAssembledRowsMaterializeToTheWrittenFrame) {
  // Deferred bulk rows, materialized piece by piece in any order and then in full, give the frame that
  // writing them at once gives, bit for bit: kept and computed rest transforms, with fiber motion and
  // velocities, growing and shrinking (the GTP cap reaches into the bulk rows).
  FiberMotion motion;
  motion.amplitude_nm = 20.0;
  motion.key = 5;
  CapModel kept = make_model(catastrophe_rescue(), {}, LatticeSpec{});  // lattice noise: rest kept
  CapModel computed = make_model(catastrophe_rescue(), {}, quiet_spec(), RestTransforms::ComputeWhereCheap);
  ASSERT_TRUE(computed.microtubules[0].rest_on_demand());
  for (CapModel* m : {&kept, &computed}) {
    m->microtubules[0].fiber.set_motion(motion);
    for (double h : {0.0, 1.0 / 60.0})
      for (double t : {0.5, 2.7, 4.1}) {
        Frame eager, lazy;
        if (h > 0.0) eager.resize(0, true), lazy.resize(0, true);
        evaluate_cap(*m, t, eager, h);
        evaluate_cap(*m, t, lazy, h, true);
        ASSERT_EQ(lazy.deferred.size(), 1u);
        const DeferredRun& run = lazy.deferred[0];
        EXPECT_EQ(run.begin, 0u);
        EXPECT_GT(run.count, 500u);
        EXPECT_FALSE(lazy.complete());
        // Positions without writing.
        std::vector<Vec3> p(run.count);
        run.source->positions(0, run.count, p.data());
        for (std::size_t k = 0; k < run.count; k += 97) ASSERT_EQ(p[k], eager.position(k));
        EXPECT_EQ(run.source->row_begin(run.source->rows()), run.count);
        for (int r = 0; r < run.source->rows(); r += 7) {
          std::size_t k = run.source->row_begin(r);
          EXPECT_EQ(eager.row[k], r);
          EXPECT_EQ(eager.row[k - (k > 0)], k > 0 ? r - 1 : r);
        }
        // Pieces: overlapping, unsorted, one instance, odd bounds.
        std::size_t c = run.count;
        std::vector<std::pair<std::size_t, std::size_t>> pieces = {{c / 2 + 1, c - 101}, {3, 4}, {c / 2 + 50, c}, {0, 2}};
        lazy.materialize(pieces);
        for (auto [b, e] : pieces)
          for (std::size_t k = b; k < e; ++k) {
            ASSERT_TRUE(run.is_written(k));
            ASSERT_EQ(lazy.transform(k).position, eager.transform(k).position);
            ASSERT_EQ(lazy.nucleotide[k], eager.nucleotide[k]);
            ASSERT_EQ(lazy.row[k], eager.row[k]);
          }
        EXPECT_FALSE(run.is_written(2));
        EXPECT_FALSE(lazy.complete());
        // Every piece through ranges: complete, and the runs stay (the renderer indexes them).
        std::pair<std::size_t, std::size_t> all{0, lazy.size()};
        lazy.materialize({&all, 1});
        EXPECT_TRUE(lazy.complete());
        ASSERT_EQ(lazy.deferred.size(), 1u);
        expect_same_frames(lazy, eager);
        lazy.materialize();
        EXPECT_TRUE(lazy.complete());
        EXPECT_TRUE(lazy.deferred.empty());
        expect_same_frames(lazy, eager);
      }
  }
}

TEST(Cap, DeferredRunsKeyTheirContent) {
  // The content key follows the fiber motion (which moves the bulk rows) and the piece, and is the same
  // for the same model and motion at another time.
  CapModel still = make_model(catastrophe_rescue());
  Frame a, b;
  evaluate_cap(still, 0.5, a, 0.0, true);
  evaluate_cap(still, 2.7, b, 0.0, true);
  const auto& ka = *a.deferred[0].source;
  const auto& kb = *b.deferred[0].source;
  EXPECT_EQ(ka.content_key(0, 500), kb.content_key(0, 500));
  EXPECT_NE(ka.content_key(0, 500), ka.content_key(0, 501));
  EXPECT_NE(ka.content_key(0, 500), ka.content_key(2, 500));
  CapModel moving = make_model(catastrophe_rescue());
  FiberMotion motion;
  motion.amplitude_nm = 20.0;
  moving.microtubules[0].fiber.set_motion(motion);
  Frame c, d;
  evaluate_cap(moving, 0.5, c, 0.0, true);
  evaluate_cap(moving, 0.6, d, 0.0, true);
  EXPECT_NE(c.deferred[0].source->content_key(0, 500), d.deferred[0].source->content_key(0, 500));
  // Another build of the same scene is another key (a renderer's cache may outlive a model).
  EXPECT_NE(make_model(catastrophe_rescue()).microtubules[0].serial, still.microtubules[0].serial);
}

TEST(Cap, EvaluationIsPureAndVelocitiesAreTheMotion) {
  CapModel model = make_model(catastrophe_rescue());
  Frame a = frame_at(model, 2.7), b = frame_at(model, 2.7);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a.position(k), b.position(k));
  CapMonomer one = evaluate_cap_monomer(model, model.microtubules[0], 2 * model.microtubules[0].lattice.first_slot(30), 2.7);
  EXPECT_TRUE(one.instanced);
  Frame v;
  double h = 1.0 / 60.0;
  evaluate_cap(model, 2.7, v, h);
  ASSERT_EQ(v.vx.size(), v.size());
  Frame lo = frame_at(model, 2.7 - h), hi = frame_at(model, 2.7 + h);
  auto ilo = index_of(lo), ihi = index_of(hi);
  int checked = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    Key key{v.pf[k], v.row[k], static_cast<int>(v.subunit[k])};
    if (!ilo.count(key) || !ihi.count(key)) continue;
    Vec3 want = (hi.position(ihi[key]) - lo.position(ilo[key])) / static_cast<float>(2 * h);
    EXPECT_NEAR(glm::length(Vec3(v.vx[k], v.vy[k], v.vz[k]) - want), 0.0, 1e-2 * (1.0 + glm::length(want)));
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace tubule
