#include "anim/framework.h"
#include "anim/track.h"
#include "core/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tubule {
namespace {

TEST(Timing, ClampsAndHandlesTheDegenerateIntervalAsAStep) {
  InstanceTiming t{1.0, 3.0};
  EXPECT_EQ(t.raw(0.0), 0.0f);
  EXPECT_EQ(t.raw(1.0), 0.0f);
  EXPECT_FLOAT_EQ(t.raw(2.0), 0.5f);
  EXPECT_EQ(t.raw(3.0), 1.0f);
  EXPECT_EQ(t.raw(10.0), 1.0f);
  InstanceTiming step{2.0, 2.0};
  EXPECT_EQ(step.raw(1.999), 0.0f);
  EXPECT_EQ(step.raw(2.0), 1.0f);
  EXPECT_TRUE(std::isfinite(step.raw(2.0)));
  InstanceTiming backwards{3.0, 1.0};  // also degenerate: a step at t0
  EXPECT_EQ(backwards.raw(2.0), 0.0f);
  EXPECT_EQ(backwards.raw(3.0), 1.0f);
}

TEST(Timing, EasingsFixTheEndsAndAreMonotone) {
  for (Easing e : {Easing::Linear, Easing::Smooth, Easing::EaseIn, Easing::EaseOut}) {
    EXPECT_EQ(ease(e, 0.0f), 0.0f);
    EXPECT_EQ(ease(e, 1.0f), 1.0f);
    float prev = 0.0f;
    for (float i = 0.01f; i <= 1.0f; i += 0.01f) {
      EXPECT_GE(ease(e, i), prev);
      prev = ease(e, i);
    }
  }
}

TEST(Track, LinearStepAndHold) {
  Track lin({{0.0, 5.0}, {10.0, 8.0}}, Interp::Linear);
  EXPECT_DOUBLE_EQ(lin.at(-1.0), 5.0);
  EXPECT_DOUBLE_EQ(lin.at(5.0), 6.5);
  EXPECT_DOUBLE_EQ(lin.at(20.0), 8.0);
  Track step({{0.0, 1.0}, {1.0, 2.0}, {2.0, 4.0}}, Interp::Step);
  EXPECT_DOUBLE_EQ(step.at(0.5), 1.0);
  EXPECT_DOUBLE_EQ(step.at(1.0), 2.0);
  EXPECT_DOUBLE_EQ(step.at(1.99), 2.0);
}

TEST(Track, SmoothPassesThroughKeysAndNeverOvershoots) {
  Track s({{0.0, 0.0}, {1.0, 1.0}, {2.0, 1.0}, {3.0, 5.0}, {4.0, 0.0}}, Interp::Smooth);
  for (const auto& k : s.keys()) EXPECT_NEAR(s.at(k.t), k.value, 1e-12);
  for (double t = 0.0; t <= 4.0; t += 0.01) {
    double v = s.at(t);
    EXPECT_GE(v, -1e-12);
    EXPECT_LE(v, 5.0 + 1e-12);
    if (t > 1.0 && t < 2.0) {
      EXPECT_NEAR(v, 1.0, 1e-12);  // flat between equal keys
    }
  }
  // Continuity across keys.
  for (const auto& k : s.keys()) EXPECT_NEAR(s.at(k.t - 1e-7), s.at(k.t + 1e-7), 1e-5);
}

TEST(Track, IntegralIsExact) {
  Track lin({{0.0, 0.0}, {2.0, 4.0}}, Interp::Linear);
  EXPECT_NEAR(lin.integral(0.0, 2.0), 4.0, 1e-12);
  EXPECT_NEAR(lin.integral(0.0, 3.0), 8.0, 1e-12);  // holds 4 after the last key
  Track smooth({{0.0, 0.0}, {1.0, 2.0}, {3.0, 1.0}}, Interp::Smooth);
  double numeric = 0.0;
  const int n = 30000;
  for (int k = 0; k < n; ++k) numeric += smooth.at((k + 0.5) * 3.0 / n) * 3.0 / n;
  EXPECT_NEAR(smooth.integral(0.0, 3.0), numeric, 1e-6);
  Param constant(2.5);
  EXPECT_DOUBLE_EQ(constant.integral_to(4.0), 10.0);
}

// --- Eq. 5 ------------------------------------------------------------------------------------

// A TVK for tests: instance m sits at (m, 0, 0) + offset, moving along y at `speed`.
struct LineState {
  float offset = 0.0f;
  float speed = 0.0f;
  Transform operator()(std::uint32_t m, double t) const {
    return {{static_cast<float>(m) + offset, speed * static_cast<float>(t), 0.0f},
            axis_angle({0, 0, 1}, 0.1f * static_cast<float>(m) + offset)};
  }
};

// An IDTF that lifts instances along z by a bump that vanishes at i = 0 and 1.
struct Bump {
  Transform operator()(const Transform& x, std::uint32_t /*m*/, float i) const {
    return {x.position + Vec3(0, 0, 10.0f * std::sin(static_cast<float>(kPi) * i)), x.rotation};
  }
};

KeyframeSequence<LineState, Bump> three_state_sequence(std::uint32_t count) {
  KeyframeSequence<LineState, Bump> seq;
  seq.count = count;
  seq.states = {LineState{0.0f, 0.0f}, LineState{100.0f, 1.0f}, LineState{-50.0f, -2.0f}};
  for (int n = 0; n < 2; ++n) {
    Transition<Bump> tr;
    tr.easing = Easing::Smooth;
    for (std::uint32_t m = 0; m < count; ++m) {
      double t0 = 1.0 + 4.0 * n + 0.01 * m;  // staged by index
      tr.timing.push_back({t0, t0 + 1.5});
    }
    seq.transitions.push_back(tr);
  }
  seq.check();
  return seq;
}

TEST(Framework, IEqualsZeroAndOneGiveTheKeyframesExactly) {
  auto seq = three_state_sequence(50);
  for (std::uint32_t m = 0; m < 50; ++m) {
    double before = 0.5, between = 3.5 + 0.01 * m, after = 20.0;
    InstanceSample s0 = seq.evaluate(m, before);
    EXPECT_EQ(s0.i, 0.0f);
    EXPECT_EQ(s0.x.position, seq.states[0](m, before).position);
    EXPECT_EQ(s0.x.rotation, seq.states[0](m, before).rotation);
    InstanceSample s1 = seq.evaluate(m, between);  // after transition 0, before transition 1
    EXPECT_EQ(s1.x.position, seq.states[1](m, between).position);
    InstanceSample s2 = seq.evaluate(m, after);
    EXPECT_EQ(s2.i, 1.0f);
    EXPECT_EQ(s2.n, 1u);
    EXPECT_EQ(s2.x.position, seq.states[2](m, after).position);
    EXPECT_EQ(seq.phase(s0), Phase::Free);
    EXPECT_EQ(seq.phase(s2), Phase::Assembled);
  }
}

TEST(Framework, IdtfShapesThePathInBetween) {
  auto seq = three_state_sequence(1);
  // Mid-transition the bump lifts the instance 10 nm (smoothstep(0.5) = 0.5, sin(pi/2) = 1).
  InstanceSample mid = seq.evaluate(0, 1.75);
  EXPECT_NEAR(mid.i, 0.5f, 1e-6f);
  EXPECT_NEAR(mid.x.position.z, 10.0f, 1e-4f);
}

TEST(Framework, StagingOrderFollowsTheTimings) {
  auto seq = three_state_sequence(50);
  // At any time, an instance with an earlier t0 is at least as far along.
  for (double t = 0.9; t < 3.0; t += 0.05) {
    for (std::uint32_t m = 1; m < 50; ++m) EXPECT_GE(seq.evaluate(m - 1, t).i, seq.evaluate(m, t).i);
  }
}

TEST(Framework, ContinuousBetweenFrames) {
  auto seq = three_state_sequence(20);
  // Bound from the motion: keyframe distance <= 160 nm (x offsets) + 20 nm (y), eased speed <= 1.5 / 1.5 s,
  // plus the bump (10 pi / 1.5 s * 1.5) and the TVKs' own speeds (2 nm/s).
  double dt = 1.0 / 30.0;
  double bound = dt * (180.0 * 1.5 / 1.5 + 10.0 * kPi * 1.5 / 1.5 + 2.0) + 1e-3;
  for (std::uint32_t m = 0; m < 20; ++m) {
    Vec3 prev = seq.evaluate(m, 0.0).x.position;
    for (double t = dt; t < 12.0; t += dt) {
      Vec3 p = seq.evaluate(m, t).x.position;
      ASSERT_LE(glm::distance(p, prev), bound) << "instance " << m << " at t = " << t;
      prev = p;
    }
  }
}

TEST(Framework, BatchEvaluationIsIdenticalForAnyThreadCount) {
  auto seq = three_state_sequence(20000);
  Frame one, two, again;
  for (Frame* f : {&one, &two, &again}) f->resize(seq.count);
  {
    ThreadLimit limit(1);
    seq.evaluate_into(2.3, one);
  }
  {
    ThreadLimit limit(2);
    seq.evaluate_into(2.3, two);
    seq.evaluate_into(2.3, again);
  }
  EXPECT_EQ(one.px, two.px);
  EXPECT_EQ(one.qw, two.qw);
  EXPECT_EQ(one.qz, two.qz);
  EXPECT_EQ(one.phase, two.phase);
  EXPECT_EQ(two.px, again.px);
}

TEST(Framework, StaticKeyframeIgnoresTime) {
  StaticKeyframe k{{Transform{{1, 2, 3}, Quat(1, 0, 0, 0)}}};
  EXPECT_EQ(k(0, 0.0).position, k(0, 100.0).position);
}

}  // namespace
}  // namespace tubule
