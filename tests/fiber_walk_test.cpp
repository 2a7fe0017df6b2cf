// The random walk of the fiber generator: persistence statistics, compartments, origins, determinism.
#include "fiber/network.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tubule {
namespace {

// Per walk, the mean cos(angle) between spline tangents at separation m * spacing (all pairs along it).
std::vector<std::vector<double>> per_walk_correlation(const std::vector<Fiber>& fibers, double spacing_nm, int max_sep) {
  std::vector<std::vector<double>> out;
  for (const Fiber& f : fibers) {
    std::vector<Vec3> t;
    for (double s = 0.0; s <= f.length_nm(); s += spacing_nm) t.push_back(f.sample(s).tangent);
    std::vector<double> c(max_sep + 1, 0.0);
    for (int m = 0; m <= max_sep; ++m) {
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t i = 0; i + m < t.size(); ++i, ++n) sum += glm::dot(t[i], t[i + m]);
      c[m] = sum / static_cast<double>(n);
    }
    out.push_back(c);
  }
  return out;
}

FiberNetworkParams free_walks(double lp_um, double length_um) {
  FiberNetworkParams p;
  p.count = 500;
  p.persistence_length_um = lp_um;
  p.step_um = 0.5;
  p.max_length_um = length_um;
  p.origin = CentrosomeParams{0, 0, 0, 0.0};
  return p;
}

// 500 walks of 40 um with steps of 0.5 um in unbounded space. At every separation s up to 20 um the
// mean cos(angle) between tangents must match exp(-s/Lp) within 5% of exp(-s/Lp) plus three standard
// errors of the mean over the walks (the statistical floor: at s = 20 um and Lp = 5 um, exp(-4) = 0.018
// while the standard error of 500 walks is ~0.01, so a pure 5% tolerance would test the noise). A
// cap law off by 10% in b/Lp moves C(20 um) by 2 percentage points at Lp = 30 um and fails here.
void expect_exponential_decay(double lp_um) {
  FiberNetwork net = build_fiber_network(free_walks(lp_um, 40.0), Compartment(), 7);
  ASSERT_EQ(net.fibers.size(), 500u);
  EXPECT_TRUE(net.warnings.empty());
  const double spacing = 500.0;
  const int max_sep = 40;
  std::vector<std::vector<double>> walks = per_walk_correlation(net.fibers, spacing, max_sep);
  double n = static_cast<double>(walks.size());
  for (int m = 1; m <= max_sep; ++m) {
    double mean = 0.0, sq = 0.0;
    for (const auto& w : walks) mean += w[m];
    mean /= n;
    for (const auto& w : walks) sq += (w[m] - mean) * (w[m] - mean);
    double se = std::sqrt(sq / (n - 1.0) / n);
    double s_um = m * spacing / 1000.0;
    double expected = std::exp(-s_um / lp_um);
    EXPECT_NEAR(mean, expected, 0.05 * expected + 3.0 * se)
        << "Lp = " << lp_um << " um, s = " << s_um << " um, standard error " << se;
    EXPECT_LT(se, 0.02);  // the test has the power it claims
  }
}

TEST(FiberWalk, TangentCorrelationDecaysWithPersistenceLength30um) { expect_exponential_decay(30.0); }
TEST(FiberWalk, TangentCorrelationDecaysWithPersistenceLength5um) { expect_exponential_decay(5.0); }

TEST(FiberWalk, CapLawGivesTheExactStepCorrelation) {
  // E[cos theta] of the cap draws equals exp(-b/Lp), checked by Monte Carlo with 200000 draws.
  for (double ratio : {0.01, 0.1, 1.0, 3.0}) {
    RandomStream rng(3, 0, 0, Purpose::Generic);
    double c = cap_cos_half_angle(ratio, 1.0), sum = 0.0;
    DVec3 axis = glm::normalize(DVec3(0.3, -0.5, 0.8));
    for (int i = 0; i < 200000; ++i) sum += glm::dot(sample_cap(axis, c, rng), axis);
    EXPECT_NEAR(sum / 200000, std::exp(-ratio), 0.004) << "b/Lp = " << ratio;
  }
}

TEST(FiberWalk, SameSeedSameNetworkOtherSeedOtherNetwork) {
  FiberNetworkParams p = free_walks(30.0, 10.0);
  p.count = 20;
  Compartment cell(Compartment::Shell{{DVec3(0.0), DVec3(15e3, 10e3, 5e3)}, {DVec3(5e3, 0, 0), DVec3(4e3, 4e3, 3e3)}});
  FiberNetwork a = build_fiber_network(p, cell, 11), b = build_fiber_network(p, cell, 11), c = build_fiber_network(p, cell, 12);
  ASSERT_EQ(a.fibers.size(), b.fibers.size());
  double differ = 0.0;
  for (std::size_t k = 0; k < a.fibers.size(); ++k) {
    ASSERT_EQ(a.fibers[k].control_points_nm(), b.fibers[k].control_points_nm());
    EXPECT_EQ(a.fibers[k].sample(3333.0).position_nm, b.fibers[k].sample(3333.0).position_nm);
    if (k < c.fibers.size())
      differ = std::max(differ, glm::length(a.fibers[k].sample(5000.0).position_nm - c.fibers[k].sample(5000.0).position_nm));
  }
  EXPECT_GT(differ, 1000.0);
}

TEST(FiberWalk, CompartmentsContainWhatTheyShould) {
  Compartment box(Compartment::Box{DVec3(0.0), DVec3(1000, 2000, 3000)});
  EXPECT_TRUE(box.contains({999, -1999, 2999}));
  EXPECT_FALSE(box.contains({1001, 0, 0}));
  EXPECT_FALSE(box.contains({950, 0, 0}, 100.0));
  Compartment cell(Compartment::Shell{{DVec3(0.0), DVec3(10e3, 8e3, 4e3)}, {DVec3(2e3, 0, 0), DVec3(3e3, 3e3, 2e3)}});
  EXPECT_FALSE(cell.contains({2e3, 0, 0}));  // in the nucleus
  EXPECT_TRUE(cell.contains({-6e3, 0, 0}));
  EXPECT_FALSE(cell.contains({0, 0, 4.1e3}));
  EXPECT_FALSE(cell.contains({5.05e3, 0, 0}, 100.0));  // 50 nm from the nuclear envelope
  VoxelMask m;
  m.size_x = m.size_y = m.size_z = 2;
  m.voxel_nm = DVec3(100.0);
  m.inside = {1, 0, 0, 0, 0, 0, 0, 1};
  Compartment mask(Compartment::Mask{std::make_shared<const VoxelMask>(m)});
  EXPECT_TRUE(mask.contains({50, 50, 50}));
  EXPECT_FALSE(mask.contains({150, 50, 50}));
  EXPECT_TRUE(mask.contains({150, 150, 150}));
  EXPECT_FALSE(mask.contains({250, 150, 150}));
  EXPECT_FALSE(mask.contains({50, 50, 50}, 60.0));
}

// Every point of every fiber, every 10 nm, is inside.
void expect_inside(const FiberNetwork& net) {
  for (const Fiber& f : net.fibers)
    for (double s = 0.0; s <= f.length_nm(); s += 10.0)
      ASSERT_TRUE(net.compartment.contains(f.sample(s).position_nm))
          << "fiber " << f.id << " at s = " << s << " nm is outside " << net.compartment.describe();
}

TEST(FiberWalk, TightCompartmentsKeepEveryPointInsideAndNeverHang) {
  FiberNetworkParams p = free_walks(30.0, 30.0);
  p.count = 40;
  p.origin = CentrosomeParams{0, 0, 0, 0.25};
  // A sphere much smaller than the fiber length: fibers are deflected by the wall again and again.
  FiberNetwork sphere = build_fiber_network(p, Compartment(Compartment::Ellipsoid{DVec3(0.0), DVec3(3000.0)}), 5);
  EXPECT_EQ(sphere.fibers.size(), 40u);
  expect_inside(sphere);
  // A thin slab (1 um) with a nucleus-like hole next to the origin.
  FiberNetwork slab = build_fiber_network(
      p, Compartment(Compartment::Shell{{DVec3(0.0), DVec3(8e3, 8e3, 600)}, {DVec3(1.5e3, 0, 0), DVec3(1e3, 1e3, 1e3)}}), 5);
  expect_inside(slab);
}

TEST(FiberWalk, AFiberThatCannotContinueStopsEarlyWithAWarning) {
  FiberNetworkParams p = free_walks(30.0, 20.0);
  p.count = 3;
  p.max_redraws = 4;
  p.max_backtracks = 3;
  p.persistence_length_um = 1000.0;  // stiff: cannot turn within a 2 um box
  p.origin = CentrosomeParams{0, 0, 0, 0.0};
  FiberNetwork net = build_fiber_network(p, Compartment(Compartment::Box{DVec3(0.0), DVec3(1000.0)}), 3);
  ASSERT_FALSE(net.warnings.empty());
  EXPECT_NE(net.warnings[0].find("stopped early"), std::string::npos) << net.warnings[0];
  expect_inside(net);
  for (const Fiber& f : net.fibers) EXPECT_LT(f.length_nm(), 20000.0);
}

TEST(FiberWalk, OriginOutsideTheCompartmentIsAnError) {
  FiberNetworkParams p = free_walks(30.0, 5.0);
  p.count = 2;
  p.origin = CentrosomeParams{50.0, 0, 0, 0.25};
  Compartment sphere(Compartment::Ellipsoid{DVec3(0.0), DVec3(10e3)});
  try {
    build_fiber_network(p, sphere, 1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fibers.origin.x_um"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos) << e.what();
  }
  p.origin = CentrosomeParams{};
  p.persistence_length_um = 0.0;
  EXPECT_THROW(build_fiber_network(p, sphere, 1), InputError);
  p.persistence_length_um = -3.0;
  EXPECT_THROW(build_fiber_network(p, sphere, 1), InputError);
}

TEST(FiberWalk, SpindleFibersHeadForTheOtherPoleOrTheMidplane) {
  FiberNetworkParams p;
  p.count = 60;
  p.max_length_um = 20.0;
  SpindleParams s;
  s.to_pole_fraction = 0.5;
  s.steering = 0.3;
  p.origin = s;
  Compartment cell(Compartment::Ellipsoid{DVec3(0.0), DVec3(10e3, 7e3, 7e3)});
  FiberNetwork net = build_fiber_network(p, cell, 2);
  ASSERT_EQ(net.fibers.size(), 60u);
  expect_inside(net);
  int at_pole = 0, at_midplane = 0;
  for (const Fiber& f : net.fibers) {
    DVec3 start = f.sample(0.0).position_nm, end = f.sample(f.length_nm()).position_nm;
    double start_x = start.x, end_x = end.x;
    EXPECT_NEAR(std::abs(start_x), 6000.0, 1e-6);
    // Every fiber ends on the far side of (or at) the midplane from its pole.
    EXPECT_LT(end_x * start_x, 1e-9) << "fiber " << f.id;
    if (glm::length(end - DVec3(-start_x, 0, 0)) < 1000.0) ++at_pole;
    if (std::abs(end_x) < 600.0) ++at_midplane;
  }
  EXPECT_GT(at_pole, 10);
  EXPECT_GT(at_midplane, 10);
}

TEST(FiberWalk, SeedsStartWhereAndHowTheyAreTold) {
  FiberNetworkParams p;
  p.count = 4;
  p.max_length_um = 3.0;
  p.persistence_length_um = 1e6;  // nearly straight
  SeedsParams seeds;
  seeds.seed = {{1, 2, 3, 0, 0, 1}, {-1, 0, 0, 1, 0, 0}};
  p.origin = seeds;
  FiberNetwork net = build_fiber_network(p, Compartment(), 1);
  ASSERT_EQ(net.fibers.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    FiberSample x = net.fibers[k].sample(0.0);
    const SeedPoint& sp = seeds.seed[k % 2];
    EXPECT_LT(glm::length(x.position_nm - DVec3(sp.x_um, sp.y_um, sp.z_um) * 1000.0), 1e-6);
    EXPECT_GT(glm::dot(DVec3(x.tangent), glm::normalize(DVec3(sp.dx, sp.dy, sp.dz))), 0.99);
  }
}

TEST(FiberWalk, MovingFibersStayInsideTheirCompartment) {
  FiberNetworkParams p;
  p.count = 30;
  p.max_length_um = 15.0;
  p.motion.amplitude_um = 0.4;
  p.origin = CentrosomeParams{-6, 0, 0, 0.25};
  Compartment cell(Compartment::Shell{{DVec3(0.0), DVec3(12e3, 9e3, 3e3)}, {DVec3(3e3, 0, 0), DVec3(4e3, 3e3, 2e3)}});
  FiberNetwork net = build_fiber_network(p, cell, 4);
  for (double t : {0.0, 1.3, 7.7})
    for (const Fiber& f : net.fibers) {
      Fiber posed = f.posed(t);
      for (double s = 0.0; s <= f.length_nm(); s += 50.0)
        ASSERT_TRUE(cell.contains(posed.sample(s).position_nm)) << "fiber " << f.id << " s " << s << " t " << t;
    }
}

}  // namespace
}  // namespace tubule
