// Fiber geometry: cubic spline, arc-length table, rotation-minimising frames, motion.
#include "fiber/fiber.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tubule {
namespace {

// A helix of radius r and pitch 2 pi c, sampled as control points every `step` radians.
std::vector<DVec3> helix_points(double r, double c, double turns, double step) {
  std::vector<DVec3> pts;
  for (double a = 0.0; a <= turns * 2.0 * kPi + 1e-12; a += step)
    pts.emplace_back(r * std::cos(a), r * std::sin(a), c * a);
  return pts;
}

TEST(Fiber, StraightIsStraightAndUnitSpeed) {
  Fiber f = Fiber::straight({10, 20, 30}, {0, 3, 4}, 1000.0);
  EXPECT_NEAR(f.length_nm(), 1000.0, 1e-9);
  for (double s = 0.0; s <= 1000.0; s += 37.0) {
    FiberSample x = f.sample(s);
    EXPECT_NEAR(x.position_nm.x, 10.0, 1e-9);
    EXPECT_NEAR(x.position_nm.y, 20.0 + 0.6 * s, 1e-6);
    EXPECT_NEAR(x.position_nm.z, 30.0 + 0.8 * s, 1e-6);
    EXPECT_NEAR(x.tangent.y, 0.6f, 1e-6f);
    EXPECT_NEAR(x.tangent.z, 0.8f, 1e-6f);
  }
  // Clamped outside [0, L].
  EXPECT_NEAR(f.sample(-5.0).position_nm.y, 20.0, 1e-9);
  EXPECT_NEAR(f.sample(5000.0).position_nm.z, 30.0 + 800.0, 1e-6);
}

TEST(Fiber, SplinePassesThroughItsControlPoints) {
  std::vector<DVec3> pts = {{0, 0, 0}, {500, 100, 0}, {900, 600, 200}, {1000, 1400, 100}, {700, 2000, -300}};
  Fiber f = Fiber::through_points(pts);
  ASSERT_EQ(f.control_point_s_nm().size(), pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    double s = f.control_point_s_nm()[k];
    EXPECT_LT(glm::length(f.spline_position(s) - pts[k]), 1e-4) << "control point " << k;
    // The interpolated table agrees with the spline there too (sub-nanometre).
    EXPECT_LT(glm::length(f.sample(s).position_nm - pts[k]), 0.05) << "control point " << k;
  }
  // Arc length exceeds the chord sum (a curve through the points is at least as long).
  double chords = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) chords += glm::length(pts[k] - pts[k - 1]);
  EXPECT_GE(f.length_nm(), chords);
  EXPECT_LT(f.length_nm(), 1.1 * chords);
}

TEST(Fiber, ArcLengthSamplingIsUniformWithinOnePercent) {
  Fiber f = Fiber::through_points(helix_points(200.0, 60.0, 3.0, 0.4));
  // Compare chord lengths of consecutive samples with the nominal step; the chord of an arc of
  // length h at curvature k is h (1 - (k h)^2 / 24), far below 1% here.
  double step = 5.0;
  DVec3 prev = f.sample(0.0).position_nm;
  double max_err = 0.0;
  for (double s = step; s <= f.length_nm(); s += step) {
    DVec3 p = f.sample(s).position_nm;
    max_err = std::max(max_err, std::abs(glm::length(p - prev) - step) / step);
    prev = p;
  }
  EXPECT_LT(max_err, 0.01);
  // And the total length matches the analytic length of the sampled helix (the spline through points
  // every 0.4 rad follows it closely).
  double analytic = 3.0 * 2.0 * kPi * std::sqrt(200.0 * 200.0 + 60.0 * 60.0);
  EXPECT_NEAR(f.length_nm(), analytic, 0.01 * analytic);
}

TEST(Fiber, FramesStayOrthonormalWithoutTwistFlipsAlongAHelix) {
  double r = 200.0, c = 60.0;
  Fiber f = Fiber::through_points(helix_points(r, c, 3.0, 0.3));
  // Helix curvature k = r / (r^2 + c^2), torsion tau = c / (r^2 + c^2).
  double tau = c / (r * r + c * c);
  double h = 2.0;
  FiberSample prev = f.sample(0.0);
  double max_twist = 0.0;
  for (double s = h; s <= f.length_nm(); s += h) {
    FiberSample x = f.sample(s);
    EXPECT_NEAR(glm::length(x.tangent), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(x.normal), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(x.binormal), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(x.tangent, x.normal), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(x.tangent, x.binormal), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(x.normal, x.binormal), 0.0f, 1e-5f);
    // No flips: consecutive normals nearly equal.
    EXPECT_GT(glm::dot(x.normal, prev.normal), 0.99f) << "s = " << s;
    // Rotation-minimising: dn/ds has no component along the binormal (the frame does not spin about
    // the tangent). A Frenet frame would spin at the torsion tau.
    Vec3 mid_binormal = glm::normalize(x.binormal + prev.binormal);
    double twist = glm::dot((x.normal - prev.normal) / static_cast<float>(h), mid_binormal);
    max_twist = std::max(max_twist, std::abs(twist));
    prev = x;
  }
  EXPECT_LT(max_twist, 0.01 * tau);
}

TEST(Fiber, AStraightFiberSamplesAsTheSameLineThroughItsTable) {
  // Two control points take the direct path; three collinear ones the table: the same frames.
  DVec3 a(100.0, -50.0, 20.0), b(2100.0, 950.0, -480.0);
  Fiber direct = Fiber::straight(a, b - a, glm::length(b - a));
  Fiber table = Fiber::through_points({a, 0.5 * (a + b), b});
  ASSERT_NEAR(direct.length_nm(), table.length_nm(), 1e-6);
  for (double s = -10.0; s <= direct.length_nm() + 10.0; s += 37.3) {
    FiberSample p = direct.sample(s), q = table.sample(s);
    EXPECT_LT(glm::length(p.position_nm - q.position_nm), 1e-6) << s;
    EXPECT_LT(glm::length(p.tangent - q.tangent), 1e-5f) << s;
    EXPECT_LT(glm::length(p.normal - q.normal), 1e-5f) << s;
    EXPECT_LT(glm::length(p.binormal - q.binormal), 1e-5f) << s;
  }
}

TEST(Fiber, FirstNormalIsHonoured) {
  Fiber f = Fiber::through_points({{0, 0, 0}, {0, 0, 100}, {0, 50, 300}}, DVec3(1, 0, 0.3));
  FiberSample x = f.sample(0.0);
  EXPECT_NEAR(x.normal.x, 1.0f, 1e-4f);
}

TEST(Fiber, MotionIsPureAnchoredAndMatchesPosed) {
  Fiber f = Fiber::through_points(helix_points(2000.0, 800.0, 1.0, 0.5));
  FiberMotion m;
  m.amplitude_nm = 150.0;
  m.frequency_per_um = 0.5;
  m.frequency_per_s = 1.0;
  m.anchor_length_um = 1.0;
  m.key = 1234;
  // No motion set: sample(s, t) == sample(s).
  EXPECT_EQ(f.sample(700.0, 3.0).position_nm, f.sample(700.0).position_nm);
  f.set_motion(m);
  // Minus end anchored.
  EXPECT_LT(glm::length(f.sample(0.0, 2.7).position_nm - f.sample(0.0).position_nm), 1e-9);
  // Moves somewhere along the fiber, and differently at different times.
  double moved = 0.0, changes = 0.0;
  for (double s = 1000.0; s < f.length_nm(); s += 250.0) {
    moved = std::max(moved, glm::length(f.sample(s, 0.3).position_nm - f.sample(s).position_nm));
    changes = std::max(changes, glm::length(f.sample(s, 0.3).position_nm - f.sample(s, 1.9).position_nm));
  }
  EXPECT_GT(moved, 10.0);
  EXPECT_LE(moved, 150.0 * std::sqrt(2.0) + 1e-6);
  EXPECT_GT(changes, 10.0);
  // Pure: the same call gives the same bits; posed(t) gives the same samples.
  Fiber p = f.posed(1.25);
  for (double s = 0.0; s <= f.length_nm(); s += 333.3) {
    FiberSample a = f.sample(s, 1.25), b = f.sample(s, 1.25), c = p.sample(s);
    EXPECT_EQ(a.position_nm, b.position_nm);
    EXPECT_EQ(a.position_nm, c.position_nm);
    EXPECT_EQ(a.normal, c.normal);
    EXPECT_NEAR(glm::length(a.tangent), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(a.tangent, a.normal), 0.0f, 1e-5f);
  }
}

TEST(Fiber, KeyframedMotionFrequencySlowsAndFreezesTheMotion) {
  // frequency_per_s falls from 1 to 0 cells/s between 2 and 3 s: the noise phase is its integral, so
  // the fiber stops where it was at 3 s (it does not run back), and before 2 s it moves as with 1 /s.
  Fiber f = Fiber::straight({0, 0, 0}, {0, 0, 1}, 5000.0);
  FiberMotion m;
  m.amplitude_nm = 100.0;
  m.anchor_length_um = 0.5;
  m.key = 77;
  Fiber constant = f;
  m.frequency_per_s = Param(Track({{2.0, 1.0}, {3.0, 0.0}}, Interp::Linear));
  f.set_motion(m);
  m.frequency_per_s = 1.0;
  constant.set_motion(m);
  for (double s : {1000.0, 2500.0, 4800.0}) {
    EXPECT_NEAR(glm::length(f.sample(s, 1.5).position_nm - constant.sample(s, 1.5).position_nm), 0.0, 1e-9);
    // Phase at 3 s: 2 + 0.5 cells, the constant fiber's phase at 2.5 s.
    EXPECT_NEAR(glm::length(f.sample(s, 3.0).position_nm - constant.sample(s, 2.5).position_nm), 0.0, 1e-6);
    EXPECT_NEAR(glm::length(f.sample(s, 7.0).position_nm - f.sample(s, 3.0).position_nm), 0.0, 1e-9);
  }
  EXPECT_GT(glm::length(f.sample(4800.0, 1.0).position_nm - f.sample(4800.0, 0.0).position_nm), 1.0);
}

TEST(Fiber, MotionDisplacesPerpendicularlySoAStraightFiberBarelyStretches) {
  Fiber f = Fiber::straight({0, 0, 0}, {1, 1, 0}, 20000.0);
  FiberMotion m;
  m.amplitude_nm = 200.0;
  m.key = 99;
  f.set_motion(m);
  Fiber p = f.posed(4.0);
  double len = 0.0, max_axial = 0.0;
  DVec3 prev = p.sample(0.0).position_nm;
  for (double s = 10.0; s <= p.length_nm(); s += 10.0) {
    DVec3 q = p.sample(s).position_nm;
    len += glm::length(q - prev);
    prev = q;
    // The displacement has no component along the rest tangent.
    DVec3 d = q - f.sample(s).position_nm;
    max_axial = std::max(max_axial, std::abs(glm::dot(d, glm::normalize(DVec3(1, 1, 0)))));
  }
  EXPECT_LT(max_axial, 1e-3);
  EXPECT_NEAR(len, f.length_nm(), 0.005 * f.length_nm());
}

}  // namespace
}  // namespace tubule

namespace tubule {
namespace {

// A path that turns back on itself (100, 200, 100 nm along x; fuzz_cytosim found it in a report): the
// spline's derivative vanishes at the turn, and the frame there is the last direction, not 0 / 0.
TEST(FiberSpline, APathThatTurnsBackOnItselfStaysFinite) {
  Fiber f = Fiber::through_points({{100, 0, 0}, {200, 0, 0}, {100, 0, 0}});
  for (double s = 0.0; s <= f.length_nm(); s += 10.0) {
    FiberSample x = f.sample(s);
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(std::isfinite(x.position_nm[c])) << s;
      EXPECT_TRUE(std::isfinite(x.tangent[c])) << s;
      EXPECT_TRUE(std::isfinite(x.normal[c])) << s;
    }
  }
  EXPECT_NEAR(f.sample(f.length_nm()).position_nm.x, 100.0, 1e-6);
}

// A fiber that turns back between two keys (a report can say so): halfway, the two keys' tangents cancel.
// The frame stays finite and unit (the nearer key's), instead of 0 / 0.
TEST(FiberKeys, AFiberThatTurnsBackBetweenKeysKeepsAFiniteFrame) {
  std::vector<std::vector<DVec3>> shapes = {{{0, 0, 0}, {1000, 0, 0}}, {{1000, 0, 0}, {0, 0, 0}}};
  Fiber f = Fiber::keyed({0.0, 1.0}, shapes, 1000.0);
  for (double t : {0.0, 0.5, 1.0}) {
    for (double s : {0.0, 500.0, 1000.0}) {
      FiberSample x = f.sample(s, t);
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(x.position_nm[c])) << t << " " << s;
        EXPECT_TRUE(std::isfinite(x.tangent[c])) << t << " " << s;
        EXPECT_TRUE(std::isfinite(x.normal[c])) << t << " " << s;
      }
      EXPECT_NEAR(glm::length(x.tangent), 1.0f, 1e-4f) << t << " " << s;
      EXPECT_NEAR(glm::length(x.normal), 1.0f, 1e-4f) << t << " " << s;
    }
  }
}

}  // namespace
}  // namespace tubule
