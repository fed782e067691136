// The stability bound of the explicit dashpot (include/talus/dem/dashpot_stability.hpp)
// against the DEM step itself: a sphere resting on a floor on a strongly damped linear
// spring-dashpot (e = 0.05, damping ratio 0.69; tangentially 1.29, the contact point's mass
// being 2/7 m with spin), nudged by 1e-8 m/s, rings down at 0.98 of the analytic critical step
// dt_c = 4 / (g + sqrt(g^2 + 4 w^2)) (w^2 = k/M, g = c/M) and grows at 1.02 of it: the largest
// eigenvalue of the step's amplification matrix is then 0.93-0.97 or 1.03-1.07 per step, and
// after 200 steps the ringing has fallen below its start or grown more than 100-fold (observed:
// x 4e-7 to 1e-3 below, x 4e3 to 2e6 above; the nudge is small enough for the growth to show
// before the contact opens or slides). Normal (frictionless) and tangential (sticking,
// mu = 10) motion, and the normal mode of a sphere pressed between two walls (z = 2 contacts:
// w^2 -> 2 w^2, g -> 2 g, dt_c(2) of the header). The step limit of DemSystem at z = 1 is the
// tangential dt_c (0.58/w_n against 1.05/w_n for the normal) of the stiffest pair present,
// two such spheres (m* = m/2), and names its option; a step 1 % above it is refused.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_support.hpp"
#include "talus/dem/dashpot_stability.hpp"

using namespace talus::dem;
using talus::dem::test::setup_system;

namespace {
constexpr double kRadius = 0.005, kDensity = 2500, kStiffness = 1e5, kRestitution = 0.05;
constexpr double kNudge = 1e-8;  // m/s: small enough that growth is seen before the contact opens
constexpr int kSteps = 200;

double sphere_mass() { return kDensity * 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius; }
// Damping ratio h of a linear spring-dashpot of restitution e: -ln e / sqrt(pi^2 + ln^2 e).
double damping_ratio() {
  const double l = std::log(kRestitution);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}
// The closed form of the critical step for k, c on M (the header writes it the other way).
double critical_step(double k, double c, double M) {
  const double w2 = k / M, g = c / M;
  return 4.0 / (g + std::sqrt(g * g + 4.0 * w2));
}
// Normal: k_n, c_n = 2 h sqrt(m k_n) on the effective mass m (the sphere's against a wall).
// Tangential: k_t = s0 k_n, c_t = sqrt(s0) c_n on 2/7 m, s0 = 1/(2 (1 + nu)) = 0.4.
double normal_critical_step(int contacts, double m = sphere_mass()) {
  const double cn = 2 * damping_ratio() * std::sqrt(m * kStiffness);
  return critical_step(contacts * kStiffness, contacts * cn, m);
}
double tangential_critical_step(double m = sphere_mass()) {
  const double cn = 2 * damping_ratio() * std::sqrt(m * kStiffness);
  const double s0 = 0.4;
  return critical_step(s0 * kStiffness, std::sqrt(s0) * cn, 2.0 / 7.0 * m);
}

std::vector<std::string> options(double friction, double dashpot_contacts, double gravity) {
  return {"-dem_materials particle,wall", "-dem_material_particle_E 1e8",
          "-dem_material_particle_nu 0.25", "-dem_material_particle_rho 2500",
          "-dem_material_wall_rigid", "-dem_contact_model linear_spring_dashpot",
          "-dem_linear_spring_dashpot_stiffness given", "-dem_linear_spring_dashpot_kn 1e5",
          "-dem_restitution 0.05", "-dem_friction " + std::to_string(friction),
          "-dem_dt_contact_fraction 1e6", "-dem_gravity 0,0," + std::to_string(-gravity),
          "-dem_dt_dashpot_contacts " + std::to_string(dashpot_contacts)};
}

enum class Mode { normal, tangential, between_walls };

// Largest ringing speed (normal speed, or the contact point's tangential speed v_x - r w_y)
// over the first and the last 20 of kSteps steps of dt after the nudge.
struct Ringing {
  double first = 0, last = 0;
};
Ringing ring(Mode mode, double dt) {
  Ringing out;
  DemSystem dem;
  // Gravity holds the sphere at its static overlap on the floor; between two walls it is off.
  const double g = mode == Mode::between_walls ? 0.0 : 9.81;
  EXPECT_EQ(setup_system(&dem, options(mode == Mode::tangential ? 10.0 : 0.0, 1e-2, g)), 0);
  const double m = sphere_mass(), overlap = g > 0 ? m * g / kStiffness : 1e-7;
  dem.walls().push_back(make_plane_wall("floor", 1, Vec3::Zero(), Vec3::UnitZ()));
  if (mode == Mode::between_walls)
    dem.walls().push_back(make_plane_wall("lid", 1, Vec3(0, 0, 2 * (kRadius - overlap)), -Vec3::UnitZ()));
  NewBody nb;
  nb.diameter = 2 * kRadius;
  nb.density = kDensity;
  nb.position = Vec3(0, 0, kRadius - overlap);
  nb.velocity = mode == Mode::tangential ? Vec3(kNudge, 0, 0) : Vec3(0, 0, kNudge);
  EXPECT_EQ(dem.particles().add_body(nb), 0);
  for (int s = 0; s < kSteps; ++s) {
    EXPECT_EQ(dem.step(dt), 0);
    const Bodies &b = dem.particles().bodies();
    const double u = mode == Mode::tangential ? b.velocity[0].x() - kRadius * b.angular_velocity[0].y()
                                              : b.velocity[0].z();
    if (s < 20) out.first = std::max(out.first, std::abs(u));
    if (s >= kSteps - 20) out.last = std::max(out.last, std::abs(u));
  }
  return out;
}
}  // namespace

TEST(DemDashpotStability, HeaderBoundIsTheClosedForm) {
  const double m = sphere_mass(), cn = 2 * damping_ratio() * std::sqrt(m * kStiffness);
  for (int z : {1, 2, 6})
    EXPECT_NEAR(dashpot_critical_step(kStiffness, cn, m, z) / normal_critical_step(z), 1.0, 1e-12) << z;
  EXPECT_NEAR(dashpot_critical_step(kStiffness, 0.0, m, 1) * std::sqrt(kStiffness / m), 2.0, 1e-12);
}

TEST(DemDashpotStability, OneContactRingsDownBelowAndGrowsAboveTheBound) {
  const struct {
    Mode mode;
    double dt_c;
    const char *name;
  } cases[] = {{Mode::normal, normal_critical_step(1), "normal"},
               {Mode::tangential, tangential_critical_step(), "tangential"},
               {Mode::between_walls, normal_critical_step(2), "between two walls"}};
  for (const auto &c : cases) {
    const Ringing below = ring(c.mode, 0.98 * c.dt_c), above = ring(c.mode, 1.02 * c.dt_c);
    EXPECT_LT(below.last, below.first) << c.name;
    EXPECT_GT(above.last, 100 * above.first) << c.name;
    std::printf("%s: dt_c = %.4g s; ringing x %.3g at 0.98 dt_c, x %.3g at 1.02 dt_c over %d steps\n",
                c.name, c.dt_c, below.last / below.first, above.last / above.first, kSteps);
  }
}

TEST(DemDashpotStability, StepLimitIsTheTangentialBoundAndNamesItsOption) {
  DemSystem dem;
  ASSERT_EQ(setup_system(&dem, options(0.5, 1.0, 9.81)), 0);
  dem.walls().push_back(make_plane_wall("floor", 1, Vec3::Zero(), Vec3::UnitZ()));
  NewBody nb;
  nb.diameter = 2 * kRadius;
  nb.density = kDensity;
  nb.position = Vec3(0, 0, kRadius);
  ASSERT_EQ(dem.particles().add_body(nb), 0);
  StepLimitInfo info;
  ASSERT_EQ(dem.stable_step(&info), 0);
  // The pair of two such spheres binds (m* = m/2), though there is one: the limit holds for
  // every pair of materials present.
  EXPECT_NEAR(info.dt / tangential_critical_step(sphere_mass() / 2), 1.0, 1e-6);
  EXPECT_EQ(info.binds, StepLimitInfo::Bound::tangential_dashpot);
  EXPECT_NE(std::string(info.reason()).find("-dem_dt_dashpot_contacts"), std::string::npos);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = dem.step(1.01 * info.dt);
  PetscPopErrorHandler();
  EXPECT_EQ(ierr, PETSC_ERR_USER_INPUT);
}
