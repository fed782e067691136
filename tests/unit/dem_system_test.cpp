// Whole DEM steps against mechanics:
//  - a block of four spheres (a clump with a flat base) on a plane tilted by theta (gravity
//    tilted instead) sticks for tan(theta) < mu and slides for tan(theta) > mu with the
//    acceleration g (sin(theta) - mu cos(theta)) (within 1 %);
//  - a sphere rolling on a plane with constant-torque rolling friction (eq. 15) decelerates at
//    5/7 mu_r g (within 1 %): m a = F_t, I a / R = -F_t R - mu_r m g R;
//  - without damping or friction, spheres bouncing in a box keep their energy (kinetic +
//    potential at contact-free instants) to 1e-6 relative over many collisions (observed 6e-8);
//  - the fused contact pass (no rolling, no cohesion) and the batched one (a cohesion of zero
//    strength) move spheres and clumps bit for bit alike;
//  - a step above the contact-time limit is refused, naming the option that overrides it;
//  - with the EPSD rolling model the same rolling sphere decelerates at the rate of its plastic
//    limit torque mu_r R F_n, 5/7 mu_r g (within 1 %), and then stays at rest (no dithering);
//  - linear cohesion: a sphere resting on a plane sinks to the overlap where Hertz's force
//    balances its weight plus k_cohesion pi R d (within 1 %, root found by bisection here);
//  - a finite rectangle carries a sphere dropped on it (Hertz's static overlap within 1 %),
//    while one dropped beside its edge falls freely (exact to rounding);
//  - a tilted dumbbell clump bouncing elastically off a frictionless floor on one of its
//    spheres leaves with the rigid-body impulse of the contact force applied at the contact
//    point (papers' eq. 8): J = 2 v / (1/m + (a cos alpha)^2 / I_yy), dv = J/m,
//    d omega = J a cos alpha / I_yy (within 1 %; the body turns by 1e-3 rad during contact);
//  - a sphere thrown radially at the outside of a fast-spinning cylinder slides on it
//    throughout and leaves with Coulomb's tangential impulse mu dv_n along the surface motion
//    and the spin it gives, -5/2 dv_t / r (within 1 %);
//  - a frozen bed (-dem_freeze_below) holds still under load and carries a resting sphere at
//    Hertz's static overlap, (m g / (4/3 E* sqrt(R*)))^(2/3), within 1 %; frozen bodies touch
//    neither each other nor walls.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem_test_support.hpp"

using namespace talus::dem;
using talus::dem::test::setup_system;

namespace {
const std::vector<std::string> kSoftGlass = {
    "-dem_materials particle,wall", "-dem_material_particle_E 1e8",
    "-dem_material_particle_nu 0.25", "-dem_material_particle_rho 2500",
    "-dem_material_wall_rigid", "-dem_contact_model hertz_mindlin"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string> &more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

// Four touching spheres of radius 1/4 in a square, at unit "diameter" scale.
BodyTemplate square_block() {
  BodyTemplate t;
  t.name = "square";
  const double r = 0.25;
  for (int i : {-1, 1})
    for (int j : {-1, 1}) {
      t.sphere_offsets.push_back(Vec3(i * r, j * r, 0));
      t.sphere_radii.push_back(r);
    }
  const double vs = 4.0 / 3.0 * M_PI * r * r * r;  // per unit density: mass of one sphere
  t.unit_volume = 4 * vs;
  const double own = 0.4 * vs * r * r;
  t.unit_principal_moments = Vec3(4 * own + 4 * vs * r * r, 4 * own + 4 * vs * r * r,
                                  4 * own + 4 * vs * 2 * r * r);
  return t;
}

// Slides the block for `time` on the incline; returns (displacement, velocity) along it at
// t1 = time/2 and t2 = time.
void incline(double theta_deg, double mu, double *a_measured, double *creep) {
  const double theta = theta_deg * M_PI / 180, g = 9.81;
  DemSystem dem;
  char grav[128];
  std::snprintf(grav, sizeof grav, "-dem_gravity %.17g,0,%.17g", g * std::sin(theta), -g * std::cos(theta));
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {grav, "-dem_restitution 0.3",
                                                 "-dem_friction " + std::to_string(mu)})), 0);
  dem.walls().push_back(make_plane_wall("slope", 1, Vec3::Zero(), Vec3::UnitZ()));
  NewBody nb;
  nb.template_index = dem.particles().add_template(square_block());
  nb.diameter = 0.02;  // spheres of radius 5 mm
  nb.density = 2500;
  nb.position = Vec3(0, 0, 0.005);
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  const double dt = 1e-5;
  double v1 = 0, t = 0;
  for (int s = 0; s < 40000; ++s) {
    ASSERT_EQ(dem.step(dt), 0);
    t += dt;
    if (s == 19999) v1 = dem.particles().bodies().velocity[0].x();
  }
  *a_measured = (dem.particles().bodies().velocity[0].x() - v1) / 0.2;
  *creep = dem.particles().bodies().position[0].x();
}
}  // namespace

TEST(DemSystem, BlockOnInclineSticksBelowAndSlidesAboveFriction) {
  const double mu = 0.5;  // tan(theta) = mu at 26.57 deg
  double a, x;
  incline(20.0, mu, &a, &x);
  EXPECT_LT(std::abs(x), 1e-5) << "the block should stick at 20 deg";
  EXPECT_LT(std::abs(a), 1e-3);
  incline(35.0, mu, &a, &x);
  const double theta = 35.0 * M_PI / 180;
  const double expected = 9.81 * (std::sin(theta) - mu * std::cos(theta));
  EXPECT_NEAR(a / expected, 1.0, 0.01);
  std::printf("incline 35 deg: a = %.5f m/s^2, expected %.5f\n", a, expected);
}

namespace {
// A floor z = 0 and a sphere of radius R on it, touching, rolling without slip at v0 in +x.
PetscErrorCode roll_on_floor(DemSystem *dem, double R, double v0) {
  PetscFunctionBeginUser;
  dem->walls().push_back(make_plane_wall("floor", 1, Vec3::Zero(), Vec3::UnitZ()));
  NewBody nb;
  nb.diameter = 2 * R;
  nb.density = 2500;
  nb.position = Vec3(0, 0, R);
  nb.velocity = Vec3(v0, 0, 0);
  nb.angular_velocity = Vec3(0, v0 / R, 0);
  PetscCall(dem->particles().add_body(nb));
  PetscFunctionReturn(PETSC_SUCCESS);
}
}  // namespace

TEST(DemSystem, RollingSphereDeceleratesAtTheConstantTorqueRate) {
  const double mu_r = 0.05, g = 9.81, R = 0.005, v0 = 0.5;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_rolling_model constant_torque",
                                                 "-dem_restitution 0.3", "-dem_friction 0.5",
                                                 "-dem_rolling_friction 0.05"})), 0);
  ASSERT_EQ(roll_on_floor(&dem, R, v0), 0);
  const double dt = 1e-5;
  double v1 = 0;
  for (int s = 0; s < 30000; ++s) {
    ASSERT_EQ(dem.step(dt), 0);
    if (s == 9999) v1 = dem.particles().bodies().velocity[0].x();
  }
  const double a = (dem.particles().bodies().velocity[0].x() - v1) / 0.2;
  const double expected = -5.0 / 7.0 * mu_r * g;
  EXPECT_NEAR(a / expected, 1.0, 0.01);
  std::printf("rolling: a = %.5f m/s^2, expected %.5f\n", a, expected);
}

namespace {

// A floor and four side walls: the box [0, L]^2 open at the top.
void add_open_box(DemSystem *dem, double L) {
  dem->walls().push_back(make_plane_wall("floor", 1, Vec3::Zero(), Vec3::UnitZ()));
  for (int d = 0; d < 2; ++d) {
    dem->walls().push_back(make_plane_wall("lo", 1, Vec3::Zero(), Vec3::Unit(d)));
    dem->walls().push_back(make_plane_wall("hi", 1, L * Vec3::Unit(d), -Vec3::Unit(d)));
  }
}

}  // namespace

TEST(DemSystem, EnergyIsConservedWithoutDampingAndFriction) {
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_restitution 1", "-dem_friction 0"})), 0);
  const double L = 0.1;
  add_open_box(&dem, L);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 27; ++i) {
    NewBody nb;
    nb.id = i;
    nb.diameter = 0.01;
    nb.density = 2500;
    nb.position = Vec3(0.02 + 0.03 * (i % 3), 0.02 + 0.03 * ((i / 3) % 3), 0.02 + 0.03 * (i / 9));
    nb.velocity = Vec3(u(rng), u(rng), u(rng));
    ASSERT_EQ(dem.particles().add_body(nb), 0);
  }
  auto energy = [&] {
    const Bodies &b = dem.particles().bodies();
    double e = dem.kinetic_energy();
    for (PetscInt i = 0; i < dem.particles().owned_bodies(); ++i) e += b.mass[i] * 9.81 * b.position[i].z();
    return e;
  };
  const double e0 = energy();
  double worst = 0;
  int free_instants = 0;
  for (int s = 0; s < 20000; ++s) {
    ASSERT_EQ(dem.step(2e-6), 0);
    const auto &c = dem.contact_stats();
    if (c.sphere_contacts + c.wall_contacts == 0) {
      worst = std::max(worst, std::abs(energy() - e0) / e0);
      ++free_instants;
    }
  }
  EXPECT_GT(free_instants, 100);
  EXPECT_LT(worst, 1e-6);
  std::printf("energy: worst relative change %.3g at %d contact-free instants; %d list builds\n",
              worst, free_instants, (int)dem.neighbors().builds());
}

// Re-ordering the bodies in memory by cell (-dem_sort_interval) only permutes rows: with
// friction and damping (tangential history carried across every re-ordering), bodies end
// where they end without it, up to rounding (the force sums change order).
TEST(DemSystem, SortingBodiesInMemoryLeavesTheMotionUnchanged) {
  auto run = [](const std::string &interval, std::vector<Vec3> *by_id, int *builds) {
    DemSystem dem;
    ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_restitution 0.5", "-dem_friction 0.5",
                                                   "-dem_sort_interval " + interval})), 0);
    const double L = 0.06;
    add_open_box(&dem, L);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    // Rows in a shuffled spatial order, so the first re-ordering really permutes.
    std::vector<int> lattice(64);
    for (int i = 0; i < 64; ++i) lattice[i] = (37 * i) % 64;
    for (int row = 0; row < 64; ++row) {
      const int i = lattice[row];
      NewBody nb;
      nb.id = row;
      nb.diameter = 0.01;
      nb.density = 2500;
      nb.position = Vec3(0.01 + 0.0125 * (i % 4) + 0.001 * u(rng),
                         0.01 + 0.0125 * ((i / 4) % 4) + 0.001 * u(rng), 0.01 + 0.0125 * (i / 16));
      nb.velocity = Vec3(u(rng), u(rng), u(rng));
      ASSERT_EQ(dem.particles().add_body(nb), 0);
    }
    for (int s = 0; s < 10000; ++s) ASSERT_EQ(dem.step(2e-6), 0);
    const Bodies &b = dem.particles().bodies();
    by_id->assign(64, Vec3::Zero());
    for (PetscInt i = 0; i < dem.particles().owned_bodies(); ++i) (*by_id)[b.id[i]] = b.position[i];
    *builds = (int)dem.neighbors().builds();
    int moved = 0;  // rows whose body is no longer the one inserted there
    for (PetscInt i = 0; i < dem.particles().owned_bodies(); ++i) moved += b.id[i] != i;
    if (interval == "1") {
      EXPECT_GT(moved, 32);
    }
  };
  std::vector<Vec3> plain, sorted;
  int builds_plain, builds_sorted;
  run("0", &plain, &builds_plain);
  run("1", &sorted, &builds_sorted);
  double worst = 0;
  for (int i = 0; i < 64; ++i) worst = std::max(worst, (plain[i] - sorted[i]).norm());
  std::printf("sorting: largest position difference %.3g m after %d list builds\n", worst,
              builds_sorted);
  EXPECT_GT(builds_sorted, 5);
  EXPECT_LT(worst, 1e-9);
}

// Without rolling resistance and cohesion the contact pass is the law's fused loop
// (include/talus/dem/contact_pass.hpp), which evaluates the law in SIMD packets; with a
// cohesion model it goes through the batch, one contact at a time. Both use the same
// per-contact pieces in the same order, and the packets the same operations as the doubles,
// so a cohesion of zero strength leaves the motion bit for bit the same: spheres and square
// clumps (lever arms, torques) of two materials (the lanes of a packet hold different pairs'
// constants; the last packet of a block is partial) with friction and damping in an open box
// (impacts slide, the settled bodies stick), for both contact laws, with 2-wide (SSE2) and,
// where the CPU has them, 4-wide (AVX2) packets, over 3000 steps.
TEST(DemSystem, FusedContactPassMatchesBatch) {
  struct State {
    std::vector<Vec3> x, v, w;
  };
  auto run = [](const std::string &law, const std::string &cohesion, State *out) {
    DemSystem dem;
    ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_contact_model " + law, "-dem_restitution 0.5",
                                                   "-dem_friction 0.5", "-dem_cohesion_model " + cohesion,
                                                   "-dem_cohesion_energy_density 0",
                                                   "-dem_materials particle,wall,steel",
                                                   "-dem_material_steel_E 3e8", "-dem_material_steel_nu 0.3",
                                                   "-dem_material_steel_rho 7800",
                                                   "-dem_pair_particle_steel_restitution 0.8",
                                                   "-dem_pair_particle_steel_friction 0.3"})), 0);
    add_open_box(&dem, 0.05);
    const std::int32_t block = dem.particles().add_template(square_block());
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 48; ++i) {
      NewBody nb;
      nb.id = i;
      nb.template_index = i % 6 == 0 ? block : 0;
      nb.material = i % 3 == 1 ? 2 : 0;
      nb.diameter = nb.template_index == block ? 0.016 : 0.008;
      nb.density = nb.material == 2 ? 7800 : 2500;
      nb.position = Vec3(0.01 + 0.01 * (i % 4), 0.01 + 0.01 * ((i / 4) % 4), 0.008 + 0.01 * (i / 16));
      nb.velocity = Vec3(u(rng), u(rng), u(rng));
      nb.angular_velocity = 50 * Vec3(u(rng), u(rng), u(rng));
      ASSERT_EQ(dem.particles().add_body(nb), 0);
    }
    int contacts = 0;
    for (int s = 0; s < 3000; ++s) {
      ASSERT_EQ(dem.step(2e-6), 0);
      contacts += dem.contact_stats().sphere_contacts + dem.contact_stats().wall_contacts;
    }
    EXPECT_GT(contacts, 1000);
    const Bodies &b = dem.particles().bodies();
    out->x.assign(48, Vec3::Zero()), out->v = out->x, out->w = out->x;
    for (PetscInt i = 0; i < dem.particles().owned_bodies(); ++i) {
      out->x[b.id[i]] = b.position[i];
      out->v[b.id[i]] = b.velocity[i];
      out->w[b.id[i]] = b.angular_velocity[i];
    }
  };
  lanes::for_each_packet_width([&](int width) {
    for (const std::string law : {"hertz_mindlin", "linear_spring_dashpot"}) {
      State fused, batch;
      run(law, "none", &fused);
      run(law, "linear", &batch);
      for (int i = 0; i < 48; ++i) {
        EXPECT_EQ(fused.x[i], batch.x[i]) << law << " width " << width << " body " << i;
        EXPECT_EQ(fused.v[i], batch.v[i]) << law << " width " << width << " body " << i;
        EXPECT_EQ(fused.w[i], batch.w[i]) << law << " width " << width << " body " << i;
      }
    }
  });
}

TEST(DemSystem, StepAboveContactTimeIsRefusedWithTheOverride) {
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, kSoftGlass), 0);
  dem.walls().push_back(make_plane_wall("floor", 1, Vec3::Zero(), Vec3::UnitZ()));
  NewBody nb;
  nb.diameter = 0.01;
  nb.density = 2500;
  nb.position = Vec3(0, 0, 0.005);
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  StepLimitInfo info;
  ASSERT_EQ(dem.stable_step(&info), 0);
  EXPECT_GT(info.dt, 0);
  EXPECT_LT(info.dt, 1e-3);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = dem.step(2 * info.dt);
  PetscPopErrorHandler();
  EXPECT_EQ(ierr, PETSC_ERR_USER_INPUT);
}

// A sphere resting in a horizontal drum that spins about its axis is set rolling by friction
// until its contact point moves with the drum surface (no slip; it then rocks about the bottom
// like a rolling pendulum, so only the contact condition is exact): checks the surface
// velocity of a rotating cylinder wall and the use of it in the contact.
TEST(DemSystem, SpinningDrumCarriesTheSphereWithoutSlip) {
  const double R_drum = 0.1, r = 0.005, spin = 1.0;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_restitution 0.3", "-dem_friction 0.8"})), 0);
  dem.walls().push_back(make_cylinder_wall("drum", 1, Vec3::Zero(), Vec3::UnitY(), R_drum, 0.0,
                                           true, spin));
  NewBody nb;
  nb.diameter = 2 * r;
  nb.density = 2500;
  nb.position = Vec3(0, 0, -(R_drum - r));
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  for (int s = 0; s < 40000; ++s) ASSERT_EQ(dem.step(1e-5), 0);
  const Bodies &b = dem.particles().bodies();
  const Vec3 x = b.position[0];
  const Vec3 c = x.normalized() * R_drum;  // contact point on the drum
  const Vec3 v_contact = b.velocity[0] + b.angular_velocity[0].cross(c - x);
  const Vec3 v_wall = dem.walls()[0]->velocity_at(c);
  EXPECT_NEAR(v_wall.norm(), spin * R_drum, 1e-3 * spin * R_drum);
  EXPECT_LT((v_contact - v_wall).norm(), 0.01 * spin * R_drum);
  EXPECT_GT(b.angular_velocity[0].norm() * r, 0.5 * spin * R_drum);  // the drum drove it
}

// A wall moving at prescribed velocity U hits a resting sphere elastically and without
// friction: in the wall's frame the sphere arrives at -U and leaves at +U, so it ends at 2 U.
TEST(DemSystem, MovingWallLaunchesASphereAtTwiceItsSpeed) {
  const double U = 0.1, r = 0.005;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_gravity 0,0,0", "-dem_restitution 1",
                                                 "-dem_friction 0"})), 0);
  dem.walls().push_back(make_plane_wall("piston", 1, Vec3(0, 0, -1e-4), Vec3::UnitZ(), Vec3(0, 0, U)));
  NewBody nb;
  nb.diameter = 2 * r;
  nb.density = 2500;
  nb.position = Vec3(0, 0, r);
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  for (int s = 0; s < 2000; ++s) ASSERT_EQ(dem.step(1e-6), 0);
  EXPECT_EQ(dem.contact_stats().wall_contacts, 0);
  EXPECT_NEAR(dem.particles().bodies().velocity[0].z() / (2 * U), 1.0, 1e-3);
}

// Two overlapping frozen spheres (a piece of fixed rough bed, also overlapping the floor) carry
// a free sphere dropped onto one of them; the free sphere comes to rest at Hertz's static
// overlap with the frozen one (both of the particle material: E* = E / (2 (1 - nu^2)),
// R* = r / 2), the frozen ones never move, and no contact is evaluated between frozen bodies
// or between a frozen body and a wall.
TEST(DemSystem, FrozenBedHoldsStillAndCarriesARestingSphere) {
  const double r = 0.005, rho = 2500, E = 1e8, nu = 0.25, g = 9.81;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_restitution 0.3", "-dem_friction 0.5"})), 0);
  dem.walls().push_back(make_plane_wall("floor", 1, Vec3(0, 0, -0.9 * r), Vec3::UnitZ()));
  NewBody bed;
  bed.diameter = 2 * r;
  bed.density = rho;
  bed.flags = kFrozen;
  for (int k = 0; k < 2; ++k) {
    bed.id = k;
    bed.position = Vec3(k * 1.9 * r, 0, 0);
    ASSERT_EQ(dem.particles().add_body(bed), 0);
  }
  NewBody ball;
  ball.id = 2;
  ball.diameter = 2 * r;
  ball.density = rho;
  ball.position = Vec3(0, 0, 2 * r + 1e-3);
  ASSERT_EQ(dem.particles().add_body(ball), 0);
  for (int s = 0; s < 30000; ++s) ASSERT_EQ(dem.step(1e-5), 0);
  const Bodies &b = dem.particles().bodies();
  for (PetscInt i = 0; i < dem.particles().owned_bodies(); ++i) {
    if (b.id[i] == 2) {
      const double m = b.mass[i], E_star = E / (2 * (1 - nu * nu));
      const double d = std::pow(m * g / (4.0 / 3.0 * E_star * std::sqrt(r / 2)), 2.0 / 3.0);
      EXPECT_NEAR((2 * r - b.position[i].z()) / d, 1.0, 0.01);
      EXPECT_LT(b.velocity[i].norm(), 1e-6);
      std::printf("frozen bed: resting overlap %.5g m, Hertz %.5g m\n", 2 * r - b.position[i].z(), d);
    } else {
      EXPECT_EQ(b.position[i], Vec3(b.id[i] * 1.9 * r, 0, 0));
      EXPECT_EQ(b.velocity[i], Vec3::Zero());
      EXPECT_EQ(b.angular_velocity[i], Vec3::Zero());
    }
  }
  EXPECT_EQ(dem.contact_stats().sphere_contacts, 1);
  EXPECT_EQ(dem.contact_stats().wall_contacts, 0);
}

namespace {
// Hertz's static overlap of a sphere of mass m, radius R on a plane of E* = E_star under a load
// F(d) = m g + extra(d): the root of 4/3 E* sqrt(R) d^(3/2) = F(d), by bisection.
template <class Extra>
double static_overlap(double m, double R, double E_star, Extra extra) {
  double lo = 0, hi = 1e-3 * R;
  while (4.0 / 3.0 * E_star * std::sqrt(R) * std::pow(hi, 1.5) < m * 9.81 + extra(hi)) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double d = 0.5 * (lo + hi);
    (4.0 / 3.0 * E_star * std::sqrt(R) * std::pow(d, 1.5) < m * 9.81 + extra(d) ? lo : hi) = d;
  }
  return 0.5 * (lo + hi);
}
constexpr double kSoftGlassWallModulus = 1e8 / (1 - 0.25 * 0.25);  // E* against a rigid wall
}  // namespace

TEST(DemSystem, EpsdRollingResistanceDeceleratesThenHolds) {
  const double mu_r = 0.05, g = 9.81, R = 0.005, v0 = 0.2;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_rolling_model epsd", "-dem_restitution 0.3",
                                                 "-dem_friction 0.5", "-dem_rolling_friction 0.05"})), 0);
  ASSERT_EQ(roll_on_floor(&dem, R, v0), 0);
  const double dt = 1e-5;
  double v1 = 0, v2 = 0;
  for (int s = 0; s < 100000; ++s) {  // stops after v0 / (5/7 mu_r g) = 0.57 s
    ASSERT_EQ(dem.step(dt), 0);
    if (s == 9999) v1 = dem.particles().bodies().velocity[0].x();
    if (s == 39999) v2 = dem.particles().bodies().velocity[0].x();
  }
  const double a = (v2 - v1) / 0.3, expected = -5.0 / 7.0 * mu_r * g;
  EXPECT_NEAR(a / expected, 1.0, 0.01);
  const Bodies &b = dem.particles().bodies();
  EXPECT_LT(std::abs(b.velocity[0].x()), 1e-5 * v0);
  EXPECT_LT(std::abs(b.angular_velocity[0].y()) * R, 1e-5 * v0);
  std::printf("epsd rolling: a = %.5f m/s^2, expected %.5f; at rest: v %.2g m/s, omega R %.2g m/s\n",
              a, expected, b.velocity[0].x(), b.angular_velocity[0].y() * R);
}

TEST(DemSystem, LinearCohesionDeepensTheRestingOverlap) {
  const double R = 0.005, k_cohesion = 1e6;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_cohesion_model linear", "-dem_restitution 0.3",
                                                 "-dem_cohesion_energy_density 1e6"})), 0);
  ASSERT_EQ(roll_on_floor(&dem, R, 0.0), 0);  // at rest on the floor
  for (int s = 0; s < 30000; ++s) ASSERT_EQ(dem.step(1e-5), 0);
  const double m = dem.particles().bodies().mass[0];
  const double d = static_overlap(m, R, kSoftGlassWallModulus,
                                  [&](double x) { return k_cohesion * M_PI * R * x; });
  const double dry = static_overlap(m, R, kSoftGlassWallModulus, [](double) { return 0.0; });
  const double measured = R - dem.particles().bodies().position[0].z();
  EXPECT_NEAR(measured / d, 1.0, 0.01);
  EXPECT_GT(d / dry, 1.5);  // the cohesion matters here
  std::printf("cohesion: resting overlap %.5g m, expected %.5g m (dry %.5g m)\n", measured, d, dry);
}

TEST(DemSystem, RectangleCarriesOnlyWhatFallsOnIt) {
  const double R = 0.005, z0 = R + 1e-3, g = 9.81, dt = 1e-5;
  const int steps = 30000;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_restitution 0.3"})), 0);
  dem.walls().push_back(make_rectangle_wall("plate", 1, Vec3::Zero(), Vec3(0.02, 0, 0), Vec3(0, 0.02, 0)));
  for (int k = 0; k < 2; ++k) {
    NewBody nb;
    nb.id = k;
    nb.diameter = 2 * R;
    nb.density = 2500;
    nb.position = Vec3(k * 0.031, 0, z0);  // the second one 6 mm beyond the edge x = 0.02
    ASSERT_EQ(dem.particles().add_body(nb), 0);
  }
  for (int s = 0; s < steps; ++s) ASSERT_EQ(dem.step(dt), 0);
  const Bodies &b = dem.particles().bodies();
  const double t = steps * dt;
  for (PetscInt i = 0; i < 2; ++i) {
    if (b.id[i] == 0) {
      const double d = static_overlap(b.mass[i], R, kSoftGlassWallModulus, [](double) { return 0.0; });
      EXPECT_NEAR((R - b.position[i].z()) / d, 1.0, 0.01);
    } else {
      EXPECT_NEAR(b.position[i].z(), z0 - 0.5 * g * t * t, 1e-9);
      EXPECT_NEAR(b.velocity[i].z(), -g * t, 1e-9);
    }
  }
}

TEST(DemSystem, ClumpReboundIsTheRigidBodyImpulse) {
  const double r = 0.005, a = 0.005, alpha = 30 * M_PI / 180, v = 0.1, rho = 2500;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_gravity 0,0,0", "-dem_restitution 1",
                                                 "-dem_friction 0", "-dem_material_particle_E 7e10"})), 0);
  dem.walls().push_back(make_plane_wall("floor", 1, Vec3::Zero(), Vec3::UnitZ()));
  // Two touching spheres of radius 1/4 at +-1/4 along x (unit diameter scale).
  BodyTemplate dumbbell;
  dumbbell.name = "dumbbell";
  const double ru = 0.25, vs = 4.0 / 3.0 * M_PI * ru * ru * ru;
  for (int side : {-1, 1}) {
    dumbbell.sphere_offsets.push_back(Vec3(side * ru, 0, 0));
    dumbbell.sphere_radii.push_back(ru);
  }
  dumbbell.unit_volume = 2 * vs;
  const double own = 0.4 * vs * ru * ru;
  dumbbell.unit_principal_moments = Vec3(2 * own, 2 * own + 2 * vs * ru * ru, 2 * own + 2 * vs * ru * ru);
  NewBody nb;
  nb.template_index = dem.particles().add_template(dumbbell);
  nb.diameter = 0.02;  // spheres of radius 5 mm, centres 5 mm from the body's centre
  nb.density = rho;
  // Turned by -alpha about y, the sphere at -x is the lower one, touching the floor.
  nb.orientation = Quat(Eigen::AngleAxisd(-alpha, Vec3::UnitY()));
  nb.position = Vec3(0, 0, r + a * std::sin(alpha));
  nb.velocity = Vec3(0, 0, -v);
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  const Bodies &b = dem.particles().bodies();
  const double m = b.mass[0], I = b.principal_moments[0].y(), lever = a * std::cos(alpha);
  const double J = 2 * v / (1 / m + lever * lever / I);
  int steps = 0;
  for (; steps < 100000; ++steps) {
    ASSERT_EQ(dem.step(2e-8), 0);
    if (steps > 10 && dem.contact_stats().wall_contacts == 0) break;
  }
  ASSERT_LT(steps, 100000);
  EXPECT_NEAR((b.velocity[0].z() + v) / (J / m), 1.0, 0.01);
  EXPECT_NEAR(b.angular_velocity[0].y() / (J * lever / I), 1.0, 0.01);
  EXPECT_NEAR(b.velocity[0].x(), 0.0, 1e-12);
  std::printf("clump rebound: dv %.6f, d omega %.6f of the impulse theory after %d steps\n",
              (b.velocity[0].z() + v) / (J / m), b.angular_velocity[0].y() / (J * lever / I), steps);
}

TEST(DemSystem, SpinningCylinderOutsideKicksASlidingSphere) {
  const double Rc = 0.1, spin = 20.0, r = 0.005, v = 0.1, mu = 0.3;
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, with(kSoftGlass, {"-dem_gravity 0,0,0", "-dem_restitution 1",
                                                 "-dem_friction 0.3"})), 0);
  dem.walls().push_back(make_cylinder_wall("roller", 1, Vec3::Zero(), Vec3::UnitZ(), Rc, 0.0,
                                           false, spin));
  NewBody nb;
  nb.diameter = 2 * r;
  nb.density = 2500;
  nb.position = Vec3(Rc + r, 0, 0);
  nb.velocity = Vec3(-v, 0, 0);
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  int steps = 0;
  for (; steps < 100000; ++steps) {
    ASSERT_EQ(dem.step(1e-6), 0);
    if (steps > 10 && dem.contact_stats().wall_contacts == 0) break;
  }
  ASSERT_LT(steps, 100000);
  const Bodies &b = dem.particles().bodies();
  // The surface moves at spin Rc = 2 m/s along +y, far above 3.5 mu (1 + e) v: gross sliding.
  const double dvn = b.velocity[0].x() + v;
  EXPECT_NEAR(dvn / (2 * v), 1.0, 0.01);  // elastic, frictionless normal
  EXPECT_NEAR(b.velocity[0].y() / (mu * dvn), 1.0, 0.01);
  EXPECT_NEAR(b.angular_velocity[0].z() / (-2.5 * b.velocity[0].y() / r), 1.0, 0.01);
  std::printf("spinning cylinder: dv_t / (mu dv_n) = %.5f, spin / Coulomb = %.5f\n",
              b.velocity[0].y() / (mu * dvn), b.angular_velocity[0].z() / (-2.5 * mu * dvn / r));
}
