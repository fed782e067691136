// Rigid-body integration: a torque-free asymmetric top keeps |L| and its energy to 1e-6
// relative over 1e5 steps (the splitting scheme's energy error is bounded, O(dt^2)), spin about
// the intermediate axis is unstable (the tennis-racket flip) while spin about the largest and
// smallest axes is stable, and free flight under gravity is exact for velocity Verlet; the
// passes that sweep free spheres four at a time give the body-by-body passes' bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "talus/dem/integrator.hpp"
#include "talus/dem/lanes.hpp"

using namespace talus::dem;

namespace {
double energy(const Quat &q, const Vec3 &L, const Vec3 &I) {
  const Vec3 Lb = q.conjugate() * L;
  return 0.5 * (Lb.array().square() / I.array()).sum();
}
// Body-frame angular momentum after `steps` of size dt, tracking the extremes of Lb[axis].
Vec3 spin(const Vec3 &I, Vec3 Lb0, double dt, int steps, double *min_axis, int axis,
          double *max_energy_error = nullptr, double *max_norm_error = nullptr) {
  Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  const Vec3 L = q * Lb0;
  const double e0 = energy(q, L, I);
  *min_axis = Lb0[axis];
  for (int s = 0; s < steps; ++s) {
    free_rotation(&q, L, I, dt);
    const Vec3 Lb = q.conjugate() * L;
    *min_axis = std::min(*min_axis, Lb[axis]);
    if (max_energy_error)
      *max_energy_error = std::max(*max_energy_error, std::abs(energy(q, L, I) - e0) / e0);
    if (max_norm_error)
      *max_norm_error = std::max(*max_norm_error, std::abs(Lb.norm() - L.norm()) / L.norm());
  }
  return q.conjugate() * L;
}
}  // namespace

TEST(DemIntegrator, AsymmetricTopKeepsAngularMomentumAndEnergy) {
  const Vec3 I(1.0, 2.0, 3.0);
  const Vec3 Lb0(1.0, 0.5, 2.0);  // |omega| ~ 1.2 rad/s: 1e5 steps of 1e-3 s = ~20 turns
  double min_axis, energy_error = 0, norm_error = 0;
  spin(I, Lb0, 1e-3, 100000, &min_axis, 0, &energy_error, &norm_error);
  EXPECT_LT(energy_error, 1e-6);
  EXPECT_LT(norm_error, 1e-6);
  // Halving dt divides the bounded energy error by ~4 (second order).
  double coarse = 0, fine = 0;
  spin(I, Lb0, 4e-3, 25000, &min_axis, 0, &coarse);
  spin(I, Lb0, 2e-3, 50000, &min_axis, 0, &fine);
  EXPECT_GT(coarse / fine, 3.5);
  EXPECT_LT(coarse / fine, 4.5);
}

TEST(DemIntegrator, IntermediateAxisIsUnstable) {
  const Vec3 I(1.0, 2.0, 3.0);
  double min_axis;
  // Spin about the intermediate axis (y) with a 1e-3 perturbation flips it over.
  spin(I, Vec3(1e-3, 1.0, 1e-3), 1e-3, 40000, &min_axis, 1);
  EXPECT_LT(min_axis, -0.9);
  // About the smallest and largest axes the same perturbation stays small.
  spin(I, Vec3(1.0, 1e-3, 1e-3), 1e-3, 40000, &min_axis, 0);
  EXPECT_GT(min_axis, 0.999);
  spin(I, Vec3(1e-3, 1e-3, 1.0), 1e-3, 40000, &min_axis, 2);
  EXPECT_GT(min_axis, 0.999);
}

TEST(DemIntegrator, FreeFlightUnderGravityIsExact) {
  ParticleStore store;
  NewBody nb;
  nb.diameter = 0.01;
  nb.density = 1000;
  nb.velocity = Vec3(1, 0, 2);
  ASSERT_EQ(store.add_body(nb), 0);
  const Vec3 g(0, 0, -9.81);
  const double dt = 1e-3;
  for (int s = 0; s < 1000; ++s) {
    kick(store, 0.5 * dt, g);
    drift(store, dt);
    kick(store, 0.5 * dt, g);
  }
  EXPECT_NEAR(store.bodies().position[0].z(), 2.0 - 0.5 * 9.81, 1e-10);
  EXPECT_NEAR(store.bodies().velocity[0].z(), 2.0 - 9.81, 1e-10);
}

namespace {
template <class Column>
bool same_bits(const Column &a, const Column &b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}
}  // namespace

// kick_drift_place and kick_sums take free single spheres four at a time, in AVX2 or in SSE2
// code; among them here two frozen bodies, a sphere spinning too fast for the rotation's series
// and one whose orientation is off unit, which send their four to the body-by-body path, and a
// tail of three.
TEST(DemIntegrator, FourAtATimeIsBitForBitBodyByBody) {
  lanes::for_each_packet_width([&](int) {
    ParticleStore a;
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> u(-1, 1);
    auto vector = [&](std::mt19937_64 &r, double scale) {
      const double x = u(r), y = u(r), z = u(r);
      return Vec3(scale * x, scale * y, scale * z);
    };
    for (int k = 0; k < 26; ++k) {
      NewBody nb;
      nb.id = k;
      nb.diameter = 0.01 * (1 + 0.5 * u(random));
      nb.density = 2650;
      nb.flags = k == 5 || k == 14 ? kFrozen : 0;
      nb.position = vector(random, 0.1);
      nb.velocity = vector(random, 1.0);
      nb.orientation = Quat(Eigen::AngleAxisd(3 * u(random), vector(random, 1.0).normalized()));
      nb.angular_velocity = vector(random, k == 9 ? 3000.0 : 100.0);  // 3000 rad/s: 0.15 rad a step
      ASSERT_EQ(a.add_body(nb), 0);
    }
    Bodies &bodies = a.bodies();
    bodies.orientation[17].coeffs() *= 1.001;
    auto push = [&](ParticleStore *store) {
      std::mt19937_64 r(11);
      for (PetscInt i = 0; i < store->owned_bodies(); ++i)
        store->bodies().force[i] = vector(r, 1e-3), store->bodies().torque[i] = vector(r, 1e-8);
    };
    push(&a);
    ParticleStore b = a;
    std::vector<Vec3> reference = a.spheres().position;
    for (Vec3 &r : reference) r += vector(random, 1e-4);
    const Vec3 g(0.1, -0.2, -9.81);
    const double h = 2.5e-5, dt = 5e-5;

    const double moved2 = kick_drift_place(a, h, g, dt, reference.data());
    kick_drift(b, h, g, dt);
    b.update_owned_spheres();
    b.zero_forces();
    double expected = 0;
    for (PetscInt s = 0; s < b.owned_spheres(); ++s)
      expected = std::max(expected, (b.spheres().position[s] - reference[s]).squaredNorm());
    EXPECT_EQ(moved2, expected);
    const Bodies &other = b.bodies();
    EXPECT_TRUE(same_bits(bodies.position, other.position));
    EXPECT_TRUE(same_bits(bodies.velocity, other.velocity));
    EXPECT_TRUE(same_bits(bodies.orientation, other.orientation));
    EXPECT_TRUE(same_bits(bodies.angular_momentum, other.angular_momentum));
    EXPECT_TRUE(same_bits(bodies.angular_velocity, other.angular_velocity));
    EXPECT_TRUE(same_bits(bodies.force, other.force));
    EXPECT_TRUE(same_bits(bodies.torque, other.torque));
    EXPECT_TRUE(same_bits(a.spheres().position, b.spheres().position));

    push(&a);
    push(&b);
    const MotionSums sums = kick_sums(a, h, g);
    kick(b, h, g);
    const MotionSums expected_sums = motion_sums(b.bodies(), b.owned_bodies());
    EXPECT_EQ(sums.max_speed2, expected_sums.max_speed2);
    EXPECT_EQ(sums.kinetic_energy, expected_sums.kinetic_energy);
    EXPECT_TRUE(same_bits(std::vector<Vec3>{sums.momentum}, std::vector<Vec3>{expected_sums.momentum}));
    EXPECT_TRUE(same_bits(bodies.velocity, other.velocity));
    EXPECT_TRUE(same_bits(bodies.angular_momentum, other.angular_momentum));
    EXPECT_TRUE(same_bits(bodies.angular_velocity, other.angular_velocity));
  });
}
