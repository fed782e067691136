// Checks of the tiny Couette segregation run (tests/cases/segregation.cmake, scene
// src/scene/couette_segregation.cpp): every output exists and is consistent.
//  - counts: the summary's grains = fine + coarse in every row of segregation.csv, and the
//    number fractions follow the mass fractions given (-dem_size_mass_fractions 0.636, 0.364
//    with d 2, 3 mm: n_fine / n = 0.855; within one grain of rounding per class);
//  - the packing-fraction profiles (time-averaged and as deposited) integrate over height to
//    the grains' volume, N_f pi d_f^3 / 6 + N_c pi d_c^3 / 6, within the CSV's 10 digits;
//  - the bed: bulk packing fraction of a random packing of spheres 0.50-0.64 (a shallow bed of
//    few grains in a narrow box, walls included, packs looser than 0.6), surface inside the
//    box, Re and Shields recomputed from the summary's liquid height (Re = u h / nu,
//    theta = rho_f nu u / (h (rho_p - rho_f) g d));
//  - mean heights inside the bed, tracked grains: N rows per record, numbered 1..N, from the
//    highest down at t = 0, all inside the box.
// SegregationRest.*: a settled bed at rest in liquid at rest (the same box, lid at rest, 700
// grains, 23 mm of bed, fluid steps of 9e-3 s as in the sheared runs; tests/cases/
// segregation.cmake, segregation_rest_*), with either buoyancy model. Averaged over the second
// half of the run:
//  - the grains stay at rest: rms speed sqrt(2 KE / M) below 1 mm/s (measured 0.2 mm/s);
//  - the drag is below 5 % of the submerged weight (rho_p - rho_f) g V (measured 0.00 %, 5e-8
//    N; it was 2-7 % while the DEM step left the bed jittering, tests/cases/segregation.cmake:
//    liquid pumped through the bed, Darcy drag K v / eps);
//  - the whole fluid force on the grains (drag + buoyancy) is their buoyancy B = rho_f g V plus
//    what that drag implies, within 2 % of B: B + D with -coupling_buoyancy archimedes;
//    B + D / eps_b with pressure_gradient (model A: the pore pressure that drives the liquid
//    out pushes the grains too, -phi grad p = (phi / eps) D, eps_b = 1 - the bed's bulk
//    packing). Measured: F = 1.0000 B with both models.
// Before the fixes (cell assignment of the void fraction, explicit displacement, hydrostatic
// pressure through the implicit viscous solve; include/talus/coupling/void_fraction.hpp,
// exchange.hpp, include/talus/flow/fluid.hpp) the fluid force swung by +-13 buoyancies with
// archimedes and by 10^5 with pressure_gradient; with the first two fixed, implicit viscosity
// gave 0.10 B with pressure_gradient.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "test_support.hpp"

namespace {

std::string dir() { return talus::test::case_output_dir(); }

// The numbers of the flat JSON summary the scene writes (no nesting; arrays skipped).
double summary(const std::string &key) {
  std::ifstream in(dir() + "/segregation_summary.json");
  EXPECT_TRUE(in.good()) << "segregation_summary.json is missing";
  std::stringstream all;
  all << in.rdbuf();
  const std::string text = all.str(), quoted = "\"" + key + "\":";
  const auto at = text.find(quoted);
  if (at == std::string::npos) {
    ADD_FAILURE() << key << " not in segregation_summary.json";
    return NAN;
  }
  return std::stod(text.substr(at + quoted.size()));
}

// The tiny case's physical parameters (cases/couette-segregation/couette-segregation.opts).
constexpr double kLidSpeed = 0.083, kNu = 6e-4, kRhoF = 1400, kRhoP = 2500, kG = 9.81;
constexpr double kLength[3] = {0.024, 0.012, 0.030};

}  // namespace

TEST(SegregationCheck, CountsAndProfileIntegral) {
  const double grains = summary("grains"), d_f = summary("d_fine"), d_c = summary("d_coarse");
  const auto s = talus::test::read_csv(dir() + "/segregation.csv");
  ASSERT_GE(s.at("t").size(), 2u);
  for (std::size_t r = 0; r < s.at("t").size(); ++r)
    EXPECT_EQ(s.at("count_fine")[r] + s.at("count_coarse")[r], grains) << "row " << r;
  const double n_f = s.at("count_fine")[0], n_c = s.at("count_coarse")[0];
  // Number fraction of the fine class from the mass fractions: (f_f / d_f^3) / sum.
  const double w_f = 0.6363636364 / std::pow(d_f, 3), w_c = 0.3636363636 / std::pow(d_c, 3);
  EXPECT_NEAR(n_f, grains * w_f / (w_f + w_c), 1.0);

  const auto p = talus::test::read_csv(dir() + "/bed_profile.csv");
  const auto &z = p.at("z");
  ASSERT_GE(z.size(), 4u);
  const double dz = z[1] - z[0], area = kLength[0] * kLength[1];
  const double volume = M_PI / 6 * (n_f * std::pow(d_f, 3) + n_c * std::pow(d_c, 3));
  for (const char *column : {"phi", "phi_deposited"}) {
    double integral = 0;
    for (double phi : p.at(column)) integral += phi * area * dz;
    EXPECT_NEAR(integral, volume, 1e-8 * volume) << column;
  }
  double fine = 0, coarse = 0;
  for (std::size_t b = 0; b < z.size(); ++b) {
    fine += p.at("phi_fine")[b] * area * dz;
    coarse += p.at("phi_coarse")[b] * area * dz;
    EXPECT_LE(p.at("phi")[b], 0.75) << "bin " << b;  // no bin denser than spheres can pack
  }
  EXPECT_NEAR(fine, M_PI / 6 * n_f * std::pow(d_f, 3), 1e-8 * volume);
  EXPECT_NEAR(coarse, M_PI / 6 * n_c * std::pow(d_c, 3), 1e-8 * volume);
  std::printf("grains %g (fine %g, coarse %g), profile integral matches %.6e m^3\n", grains, n_f,
              n_c, volume);
}

TEST(SegregationCheck, BedAndCouetteNumbers) {
  const double surface = summary("bed_surface"), h = summary("liquid_height");
  const double bulk = summary("bulk_packing_fraction");
  EXPECT_GT(bulk, 0.50);
  EXPECT_LT(bulk, 0.64);
  EXPECT_GT(surface, 0.0);
  EXPECT_LT(surface, kLength[2]);
  EXPECT_NEAR(h, kLength[2] - surface, 1e-9);
  EXPECT_NEAR(summary("reynolds"), kLidSpeed * h / kNu, 1e-8);
  const double tau = kRhoF * kNu * kLidSpeed / h;
  EXPECT_NEAR(summary("shields_fine"), tau / ((kRhoP - kRhoF) * kG * summary("d_fine")), 1e-8);
  EXPECT_NEAR(summary("shields_coarse"), tau / ((kRhoP - kRhoF) * kG * summary("d_coarse")),
              1e-8);
  const auto s = talus::test::read_csv(dir() + "/segregation.csv");
  for (const char *c : {"mean_height_fine", "mean_height_coarse"})
    for (double v : s.at(c)) {
      EXPECT_GT(v, 0.0) << c;
      EXPECT_LT(v, surface) << c;
    }
  std::printf("bed surface %.3f mm, bulk packing %.3f, Re %.3f, Shields fine %.3f\n", 1e3 * surface,
              bulk, summary("reynolds"), summary("shields_fine"));
}

TEST(SegregationCheck, TrackedGrains) {
  const auto t = talus::test::read_csv(dir() + "/tracked_grains.csv");
  const auto s = talus::test::read_csv(dir() + "/segregation.csv");
  const std::size_t records = s.at("t").size(), rows = t.at("t").size();
  ASSERT_GT(rows, 0u);
  ASSERT_EQ(rows % records, 0u);
  const std::size_t n = rows / records;
  for (std::size_t r = 0; r < rows; ++r) {
    EXPECT_EQ(t.at("grain")[r], double(r % n + 1));
    EXPECT_GT(t.at("z")[r], 0.0);
    EXPECT_LT(t.at("z")[r], kLength[2]);
    EXPECT_GE(t.at("y")[r], 0.0);
    EXPECT_LE(t.at("y")[r], kLength[1]);
    if (r < n && r > 0) {
      EXPECT_LE(t.at("z")[r], t.at("z")[r - 1]);  // numbered from the top
    }
  }
}

namespace {

// pressure_factor: how much of the drag D the liquid's pressure adds on the grains (0 with
// Archimedes' buoyancy, 1 / eps_b with -V grad p).
void check_bed_at_rest(bool pressure_gradient) {
  const double d_f = summary("d_fine"), d_c = summary("d_coarse");
  const double eps_b = 1.0 - summary("bulk_packing_fraction");
  const auto s = talus::test::read_csv(dir() + "/segregation.csv");
  const double volume = M_PI / 6 *
                        (s.at("count_fine")[0] * std::pow(d_f, 3) +
                         s.at("count_coarse")[0] * std::pow(d_c, 3));
  const double buoyancy = kRhoF * kG * volume, submerged = (kRhoP - kRhoF) * kG * volume;
  const auto ts = talus::test::read_csv(dir() + "/time_series.csv");
  const auto &t = ts.at("t");
  ASSERT_GE(t.size(), 10u);
  double force = 0, drag = 0, n = 0, rms_max = 0;
  for (std::size_t r = 0; r < t.size(); ++r) {
    if (t[r] < 0.5 * t.back()) continue;
    force += ts.at("fluid_force_z")[r];
    drag += ts.at("drag_z")[r];
    n += 1;
    rms_max = std::max(rms_max, std::sqrt(2 * ts.at("particle_ke")[r] / (kRhoP * volume)));
  }
  force /= n;
  drag /= n;
  const double expected = buoyancy + (pressure_gradient ? drag / eps_b : drag);
  EXPECT_LT(rms_max, 1e-3);
  EXPECT_LT(std::abs(drag), 0.05 * submerged);
  EXPECT_NEAR(force, expected, 0.02 * buoyancy);
  std::printf("bed at rest: fluid force %.5g N = %.4f buoyancies (expected %.4f), drag %.3g N "
              "(%.2f %% of the submerged weight), largest rms grain speed %.3g m/s\n",
              force, force / buoyancy, expected / buoyancy, drag, 100 * drag / submerged,
              rms_max);
}

}  // namespace

TEST(SegregationRest, Archimedes) { check_bed_at_rest(false); }
TEST(SegregationRest, PressureGradient) { check_bed_at_rest(true); }

namespace {

double grain_volume() {
  const auto s = talus::test::read_csv(dir() + "/segregation.csv");
  return M_PI / 6 *
         (s.at("count_fine")[0] * std::pow(summary("d_fine"), 3) +
          s.at("count_coarse")[0] * std::pow(summary("d_coarse"), 3));
}

// Mean of a time-series column over t >= t0.
double window_mean(const std::map<std::string, std::vector<double>> &ts, const char *column,
                   double t0) {
  double sum = 0, n = 0;
  for (std::size_t r = 0; r < ts.at("t").size(); ++r)
    if (ts.at("t")[r] >= t0 - 1e-12) sum += ts.at(column)[r], n += 1;
  return sum / n;
}

}  // namespace

// SegregationSheared: the 700-grain bed sheared by the lid for 0.6 s with -coupling_buoyancy
// pressure_gradient at the lid's CFL step (tests/cases/segregation.cmake,
// segregation_sheared_pressure_gradient). Two checks against references that do not come from
// another run of the code:
//  - bounded: on every step the whole vertical fluid force on the grains lies between 0.95 B
//    and 1.15 B (B = rho_f g V; at rest it is B + D / eps_b = 1.05 B, see SegregationRest;
//    measured 1.006-1.073 B). Catches the burst of the implicit displacement about the wrong
//    reference velocity (include/talus/coupling/exchange.hpp: it swung between -10 B and 3.5 B
//    by t = 0.4 s) and a pressure off hydrostatic (0.1 B with the viscous solve's gravity);
//  - the stream-wise momentum balance of the liquid (src/scene/couette_segregation.cpp,
//    stream_wise_balance). Per x-face the fluid solves rho du/dt = -dp/dx + div(tau) + F/eps;
//    summed over the box, periodic in x, the pressure drops out and the viscous stress leaves
//    the walls' shear: over the second half of the run
//        F_lid + F_walls + sum_c F_c V / eps_c = d/dt sum rho u V   (~0: quasi-steady),
//    F_lid = mu (8 U - 9 u_0 + u_1) / (3 h) summed over the lid's faces (the solver's quadratic
//    wall ghost), F_walls the same at the floor and side walls (U = 0), F = S + K (u^n - u^{n+1})
//    the exchange force (S the source the particles' drag is the reaction of, the code's balance
//    column: to round-off). Asserted within 2 % of the lid force (measured 0.16 %; the K part
//    alone is 12 % of the lid force here, -coupling_fluid_drag reaction at 1.0e-2 s: the
//    momentum the lag holds). What breaks it: drag not returned to the
//    liquid or returned where the grains are not (a kernel whose deposit is not the transpose
//    of its gather), a lost or doubled implicit term (K (u^n - u^{n+1}) or the lumped -K u^n of
//    -coupling_fluid_drag implicit), the exchange taken per unit volume of liquid twice or not
//    at all (S instead of S / eps moves the sum by 7 % of the lid force), a wrong condition at
//    the lid or a viscosity that is not mu (the lid force is 2.5x the plain Couette mu U / h A
//    here, the side walls' corners taking most of it, so only the balance tells).
//    And the lid drives the bed: the drag on the grains is 10-40 % of the lid force (measured
//    11.5 %; a bed that felt no drag, or a lid that did not move the liquid, fails it).
TEST(SegregationSheared, PressureGradientStaysBoundedAndLiquidMomentumBalances) {
  const double buoyancy = kRhoF * kG * grain_volume();
  const auto ts = talus::test::read_csv(dir() + "/time_series.csv");
  const auto &t = ts.at("t");
  ASSERT_GE(t.size(), 20u);
  for (std::size_t r = 0; r < t.size(); ++r) {
    EXPECT_GT(ts.at("fluid_force_z")[r], 0.95 * buoyancy) << "t = " << t[r];
    EXPECT_LT(ts.at("fluid_force_z")[r], 1.15 * buoyancy) << "t = " << t[r];
  }
  const double t0 = 0.5 * t.back();
  const double lid = window_mean(ts, "lid_force_x", t0);
  const double walls = window_mean(ts, "wall_force_x", t0);
  const double exchange = window_mean(ts, "exchange_force_x", t0);
  const double drag = window_mean(ts, "drag_x", t0);
  std::size_t first = 0;
  while (t[first] < t0 - 1e-12) ++first;
  const double rate = (ts.at("liquid_momentum_x").back() - ts.at("liquid_momentum_x")[first]) /
                      (t.back() - t[first]);
  const double residual = lid + walls + exchange - rate;
  EXPECT_GT(lid, 0.0);
  EXPECT_LT(std::abs(residual), 0.02 * lid);
  EXPECT_GT(drag, 0.1 * lid);
  EXPECT_LT(drag, 0.4 * lid);
  std::printf("liquid x-momentum over t >= %.2f s: lid %.4g N + walls %.4g N + exchange %.4g N "
              "= %.3g N against d/dt of its momentum %.3g N (residual %.2f %% of the lid); drag "
              "on the grains %.4g N (%.1f %% of the lid)\n",
              t0, lid, walls, exchange, lid + walls + exchange, rate, 100 * residual / lid, drag,
              100 * drag / lid);
}

namespace {

// Relative differences of a run (directory `other`) from the reference run (TALUS_OUTPUT), over
// t >= 0.1 s: mean stream-wise drag on the bed, the grains' and the liquid's kinetic energy, and
// the largest over the bed's profile bins (from 1.5 mm below the bed surface to 1.5 mm above it,
// where grains are) of the mean stream-wise grain velocity.
struct RunDifference {
  double drag, particle_ke, fluid_ke, worst_bin;
};

RunDifference difference_from_reference(const std::string &other) {
  const double t0 = 0.1, surface = summary("bed_surface");
  const auto ref = talus::test::read_csv(dir() + "/time_series.csv");
  const auto ref_profile = talus::test::read_csv(dir() + "/bed_profile.csv");
  const auto ts = talus::test::read_csv(other + "/time_series.csv");
  const auto profile = talus::test::read_csv(other + "/bed_profile.csv");
  auto relative = [&](const char *column) {
    return window_mean(ts, column, t0) / window_mean(ref, column, t0) - 1;
  };
  RunDifference d{relative("drag_x"), relative("particle_ke"), relative("kinetic_energy"), 0.0};
  const auto &z = ref_profile.at("z");
  EXPECT_EQ(profile.at("z").size(), z.size()) << other;
  for (std::size_t b = 0; b < std::min(z.size(), profile.at("z").size()); ++b)
    if (std::abs(z[b] - surface) <= 1.5e-3)
      d.worst_bin = std::max(d.worst_bin,
                             std::abs(profile.at("u_x")[b] / ref_profile.at("u_x")[b] - 1));
  std::printf("%s: drag %+.2f %%, worst grain velocity bin %.1f %%, grain KE %+.1f %%, liquid KE "
              "%+.2f %%\n",
              other.c_str(), 100 * d.drag, 100 * d.worst_bin, 100 * d.particle_ke,
              100 * d.fluid_ke);
  return d;
}

std::string env(const char *name) {
  const char *value = std::getenv(name);
  EXPECT_NE(value, nullptr) << name << " (the other runs) is not set";
  return value ? value : "";
}

}  // namespace

// SegregationTimeStep: the sheared 700-grain bed (archimedes buoyancy, -coupling_fluid_drag
// implicit) at fluid steps of 1.4e-2 s (the lid's advective CFL grants
// 1.0e-2 s), 3.5e-3 s and 8.75e-4 s, profiles over 0.1-0.3 s (tests/cases/segregation.cmake,
// segregation_step_*). Against the 8.75e-4 s run (TALUS_OUTPUT; the others in TALUS_STEPS):
//  - the mean stream-wise drag on the bed within 3 % (measured -0.85 % at 1.4e-2 s, -0.15 % at
//    3.5e-3 s on main a4b1da6; +1.0 %, +0.1 % before the dashpot-bound DEM step; with
//    -coupling_fluid_drag reaction the 1.4e-2 s run was -79 %);
//  - the mean stream-wise grain velocity of the bed's profile bins within 35 % bin by bin
//    (measured up to 15 % at 1.4e-2 s, 3.9 % at 3.5e-3 s; before: +29 %, +7 %; reaction: -95 %);
//  - the liquid's kinetic energy within 1 %;
//  - convergence order of the grains' kinetic energy error: log4(e(1.4e-2) / e(3.5e-3)) >= 0.7
//    (measured 1.00: -15.8 %, -4.0 %). Measured before against a 4.4e-4 s run: particle KE +23.6 %, +3.4 %, -0.3 % at 1.4e-2, 3.5e-3,
//    8.75e-4 s (order 1.4 over the first factor 4), the surface bin's grain velocity +28 %,
//    +6 %, -1 % (order 1.1): first order, as the particles see the last fluid step's velocity.
TEST(SegregationTimeStep, LargeStepReproducesTheSmallStep) {
  const std::string list = env("TALUS_STEPS");
  double error_ke[2] = {0, 0};
  int k = 0;
  for (const std::string &other : {list.substr(0, list.find(',')), list.substr(list.find(',') + 1)}) {
    const RunDifference d = difference_from_reference(other);
    EXPECT_LE(std::abs(d.drag), 0.03) << other;
    EXPECT_LE(std::abs(d.fluid_ke), 0.01) << other;
    EXPECT_LE(d.worst_bin, 0.35) << other;
    error_ke[k++] = std::abs(d.particle_ke);
  }
  const double order = std::log(error_ke[0] / error_ke[1]) / std::log(4.0);
  EXPECT_GE(order, 0.7);
  std::printf("grain KE error order over 1.4e-2 -> 3.5e-3 s: %.2f\n", order);
}

// SegregationLocalStep: the smoothed reaction with its implicit coefficient unsmoothed
// (-coupling_fluid_drag reaction_local, include/talus/coupling/exchange.hpp), which the Couette
// opts run at 3.5e-3 s, against the smoothed reaction (-coupling_fluid_drag reaction) at
// 8.75e-4 s, which they ran before (TALUS_OUTPUT; tests/cases/segregation.cmake,
// segregation_local_step_3.5e-3, segregation_reaction_step_8.75e-4): the same bed as above.
// Within 3 % in drag, 5 % in the grains' kinetic energy, 1 % in the liquid's and 5 % in every
// grain velocity bin of the surface layer. Measured: drag -0.41 %, grain KE -0.2 %, liquid KE
// +0.02 %, worst bin 2.3 %. (At 1.4e-2 s, not checked here: drag -13.8 %, grain KE -37.8 %,
// bins -7 % at the surface to -40 % 1.3 mm below it; reaction at 3.5e-3 s: -41.5 % in u_x at
// the surface, the table in cases/couette-segregation/couette-segregation.opts.)
TEST(SegregationLocalStep, ReproducesTheSmoothedReactionAtTheSmallStep) {
  const RunDifference d = difference_from_reference(env("TALUS_LOCAL"));
  EXPECT_LE(std::abs(d.drag), 0.03);
  EXPECT_LE(std::abs(d.particle_ke), 0.05);
  EXPECT_LE(std::abs(d.fluid_ke), 0.01);
  EXPECT_LE(d.worst_bin, 0.05);
}

// SegregationIteratedStep: the smoothed reaction with its implicit part smoothed too
// (-coupling_fluid_drag reaction_iterated, include/talus/coupling/smoothed_implicit_drag.hpp),
// at 7e-3 s (8 times the reference step) and 1.4e-2 s (1.03e-2 s granted by the lid's CFL),
// against the smoothed reaction at 8.75e-4 s (TALUS_OUTPUT; TALUS_ITERATED: the two runs,
// tests/cases/segregation.cmake). At 7e-3 s the bounds of SegregationLocalStep: 3 % in drag, 5 %
// in the grains' kinetic energy, 1 % in the liquid's, 5 % in every grain velocity bin of the
// surface layer; measured drag +1.0 %, grain KE +3.1 %, liquid KE -0.0 %, worst bin 1.3 %. At
// 1.03e-2 s, measured drag -3.3 %, grain KE -7.1 %, liquid KE -0.4 %, worst bin 5.5 % (held to
// 5, 10, 1, 8 %; reaction_local there: -13.8 %, -37.8 %, +0.1 %, 40 %): what is left is the
// first-order lag of the particles, which feel the fluid of the step's start.
TEST(SegregationIteratedStep, ReproducesTheSmoothedReactionAtLargeSteps) {
  const std::string runs = env("TALUS_ITERATED");
  const auto comma = runs.find(',');
  ASSERT_NE(comma, std::string::npos) << runs;
  const RunDifference d7 = difference_from_reference(runs.substr(0, comma));
  EXPECT_LE(std::abs(d7.drag), 0.03);
  EXPECT_LE(std::abs(d7.particle_ke), 0.05);
  EXPECT_LE(std::abs(d7.fluid_ke), 0.01);
  EXPECT_LE(d7.worst_bin, 0.05);
  const RunDifference d14 = difference_from_reference(runs.substr(comma + 1));
  EXPECT_LE(std::abs(d14.drag), 0.05);
  EXPECT_LE(std::abs(d14.particle_ke), 0.10);
  EXPECT_LE(std::abs(d14.fluid_ke), 0.01);
  EXPECT_LE(d14.worst_bin, 0.08);
}
