// The Fig. 2 demos, checked from their evaluated frames.
#include "model/model.h"
#include "scene/scene_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tubule {
namespace {

Model load(const std::string& name) { return build_model(read_scene_file(test::scenes_dir() / name).scene); }

class Fig2Demo : public ::testing::TestWithParam<std::string> {};

TEST_P(Fig2Demo, EveryInstanceEndsOnTheSphere) {
  Model model = load(GetParam());
  const auto& sphere = std::get<SphereStateParams>(model.scene.assembly->states.back());
  double radius = sphere.radius_nm.at(model.scene.scene.duration_s);
  std::int64_t last = model.scene.frame_count() - 1;
  Frame f = evaluate(model, model.scene.frame_time(last));
  ASSERT_EQ(f.size(), static_cast<std::size_t>(model.scene.assembly->count));
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_NEAR(glm::length(f.position(k)), radius, 1e-3) << "instance " << k;
    EXPECT_EQ(f.phase[k], Phase::Assembled);
  }
}

TEST_P(Fig2Demo, EveryInstanceStartsScattered) {
  Model model = load(GetParam());
  Frame f = evaluate(model, 0.0);
  std::size_t off_sphere = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_EQ(f.phase[k], Phase::Free);
    if (std::fabs(glm::length(f.position(k)) - 50.0f) > 5.0f) ++off_sphere;
  }
  EXPECT_GT(off_sphere, f.size() * 9 / 10);
}

// Largest distance any instance moves between two frames `dt` apart.
double worst_jump(const Model& model, double dt) {
  Frame prev = evaluate(model, 0.0);
  double worst = 0.0;
  for (double t = dt; t <= model.scene.scene.duration_s; t += dt) {
    Frame f = evaluate(model, t);
    for (std::size_t m = 0; m < f.size(); ++m) worst = std::max<double>(worst, glm::distance(f.position(m), prev.position(m)));
    prev = std::move(f);
  }
  return worst;
}

TEST_P(Fig2Demo, NoJumpsBetweenFrames) {
  Model model = load(GetParam());
  // A speed bound derived from the scene. Straight path: |dx/di| <= D, the scatter-to-sphere distance
  // (<= sqrt(3) extent + radius), and di/dt <= easing slope (1.5 for smoothstep) / travel time. The pillar
  // IDTF p = x + w (a - x) adds |w'| |a - x| + |a'|, with |w'| <= 1.5 / ramp, |a - x| <= D + 3R + L + r
  // and |a'| <= 2R + L. Brownian noise moves at most 2 x amplitude x frequency per axis, the spin R omega.
  const auto& a = *model.scene.assembly;
  const auto& scatter = std::get<ScatterStateParams>(a.states.front());
  const auto& sphere = std::get<SphereStateParams>(a.states.back());
  const auto& tr = a.transitions.front();
  double R = sphere.radius_nm.value;
  double D = std::sqrt(3.0) * scatter.extent_nm.value + R;
  double travel = tr.order == StagingOrder::Together ? tr.end_s - tr.start_s : tr.travel_s;
  double slope = tr.easing == Easing::Linear ? 1.0 : 2.0;
  double per_i = D;
  if (tr.path == TransitionPath::Pillar) {
    double ramp = std::min(PillarTransition::kRampIn, PillarTransition::kRampOut);
    per_i += 1.5 / ramp * (D + 3 * R + tr.pillar_length_nm + tr.pillar_radius_nm) + 2 * R + tr.pillar_length_nm;
  }
  double speed = per_i * slope / travel + std::sqrt(3.0) * 2.0 * scatter.brownian_nm.value * scatter.brownian_hz.value +
                 deg_to_rad(std::fabs(sphere.spin_deg_per_s.value)) * R;
  double dt = 1.0 / model.scene.scene.fps;
  double worst = worst_jump(model, dt);
  EXPECT_LE(worst, speed * dt);
  // Continuity: a jump would not shrink with the time step; motion does, in proportion.
  double fine = worst_jump(model, dt / 8.0);
  EXPECT_LT(fine, worst / 4.0) << "frame-to-frame motion does not scale with the time step: a discontinuity";
}

TEST_P(Fig2Demo, IdenticalForAnyThreadCountAndRun) {
  Model model = load(GetParam());
  Frame a, b, c;
  {
    ThreadLimit one(1);
    a = evaluate(model, 2.0);
  }
  {
    ThreadLimit two(2);
    b = evaluate(model, 2.0);
  }
  c = evaluate(load(GetParam()), 2.0);
  EXPECT_EQ(a.px, b.px);
  EXPECT_EQ(a.qx, b.qx);
  EXPECT_EQ(a.px, c.px);
  EXPECT_EQ(a.qw, c.qw);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Fig2Demo,
                         ::testing::Values("sphere-keyframe.toml", "sphere-staged.toml", "sphere-pillar.toml",
                                           "sphere-dynamic.toml"));

// Frame index at which each instance first becomes assembled, measured from the frames.
std::vector<std::int64_t> arrival_frames(const Model& model) {
  std::vector<std::int64_t> arrival(static_cast<std::size_t>(model.scene.assembly->count), -1);
  for (std::int64_t k = 0; k < model.scene.frame_count(); ++k) {
    Frame f = evaluate(model, model.scene.frame_time(k));
    for (std::size_t m = 0; m < f.size(); ++m)
      if (arrival[m] < 0 && f.phase[m] == Phase::Assembled) arrival[m] = k;
  }
  return arrival;
}

TEST(Fig2, KeyframedInstancesArriveTogetherStagedOnesOneByOne) {
  auto together = arrival_frames(load("sphere-keyframe.toml"));
  EXPECT_EQ(*std::min_element(together.begin(), together.end()), *std::max_element(together.begin(), together.end()));
  auto staged = arrival_frames(load("sphere-staged.toml"));
  auto [lo, hi] = std::minmax_element(staged.begin(), staged.end());
  EXPECT_GT(*hi - *lo, 60);  // spread over more than two seconds at 30 fps
}

TEST(Fig2, PillarFillsTheSphereBottomFirst) {
  Model model = load("sphere-pillar.toml");
  auto arrival = arrival_frames(model);
  Frame end = evaluate(model, model.scene.scene.duration_s);
  // Heights at the end; an instance clearly lower than another never arrives later.
  std::size_t n = end.size(), violations = 0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (end.pz[a] < end.pz[b] - 1.0f && arrival[a] > arrival[b]) ++violations;
  EXPECT_EQ(violations, 0u);

  // Mid-way, the molecules in transit form a pillar: most of them are close to the z axis, below the
  // part of the sphere already filled.
  Frame mid = evaluate(model, 2.0);
  std::size_t moving = 0, near_axis = 0;
  for (std::size_t m = 0; m < n; ++m) {
    if (mid.phase[m] != Phase::Cap) continue;
    ++moving;
    if (std::hypot(mid.px[m], mid.py[m]) < 15.0f) ++near_axis;
  }
  EXPECT_GT(moving, 20u);
  EXPECT_GT(near_axis, moving / 2);
}

TEST(Fig2, DynamicStatesMoveOnTheirOwn) {
  Model model = load("sphere-dynamic.toml");
  // Before any transition, scattered molecules still move (Brownian TVK)...
  Frame a = evaluate(model, 0.0), b = evaluate(model, 0.1);
  EXPECT_GT(glm::distance(a.position(0), b.position(0)), 0.01f);
  // ...and after assembly the sphere keeps rotating (rotating TVK), staying on the sphere.
  Frame c = evaluate(model, 3.9), d = evaluate(model, 4.0);
  EXPECT_GT(glm::distance(c.position(0), d.position(0)), 0.1f);
  EXPECT_NEAR(glm::length(d.position(0)), 50.0f, 1e-3f);
}

}  // namespace
}  // namespace tubule
