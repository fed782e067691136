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
// over the bed's surface layer (from 1.5 mm below the bed surface to 1.5 mm above it, where
// grains move) the stream-wise grain flux q = sum phi u_x dz over its profile bins (the bedload
// transport per unit width) and the largest difference of one bin's mean stream-wise grain
// velocity. Both runs start from the same deposit (the deposition is the DEM's alone), so what
// differs is the coupling; but the sheared bed is chaotic, and a change of rounding (another
// deposit) moves these differences: the flux, a sum over the layer, moves least (see the checks
// below for the spread measured).
struct RunDifference {
  double drag, particle_ke, fluid_ke, layer_flux, worst_bin;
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
  RunDifference d{relative("drag_x"), relative("particle_ke"), relative("kinetic_energy"), 0.0,
                  0.0};
  const auto &z = ref_profile.at("z");
  EXPECT_EQ(profile.at("z").size(), z.size()) << other;
  double flux = 0, ref_flux = 0;  // sum phi u_x (dz cancels); the layer holds grains in every bin
  for (std::size_t b = 0; b < std::min(z.size(), profile.at("z").size()); ++b)
    if (std::abs(z[b] - surface) <= 1.5e-3) {
      flux += profile.at("phi")[b] * profile.at("u_x")[b];
      ref_flux += ref_profile.at("phi")[b] * ref_profile.at("u_x")[b];
      d.worst_bin = std::max(d.worst_bin,
                             std::abs(profile.at("u_x")[b] / ref_profile.at("u_x")[b] - 1));
    }
  d.layer_flux = flux / ref_flux - 1;
  std::printf("%s: drag %+.2f %%, surface layer's grain flux %+.2f %%, worst grain velocity bin "
              "%.1f %%, grain KE %+.1f %%, liquid KE %+.2f %%\n",
              other.c_str(), 100 * d.drag, 100 * d.layer_flux, 100 * d.worst_bin,
              100 * d.particle_ke, 100 * d.fluid_ke);
  return d;
}

std::string env(const char *name) {
  const char *value = std::getenv(name);
  EXPECT_NE(value, nullptr) << name << " (the other runs) is not set";
  return value ? value : "";
}

}  // namespace

// The spread below: four deposits from changes of rounding alone (main; the velocity kick by a
// stored 1/m; -dem_skin_fraction 0.3; both), each with its own set of runs, profiles sampled
// every 2 ms (every fluid step of the large-step runs). The bounds hold about twice the largest
// difference measured; the fixed percentages of before (a single deposit, profiles every 10 ms)
// sat inside this spread and failed on the 1/m kick.

// SegregationTimeStep: the sheared 700-grain bed (archimedes buoyancy, -coupling_fluid_drag
// implicit) at fluid steps of 1.4e-2 s (the lid's advective CFL grants 1.0e-2 s), 3.5e-3 s and
// 8.75e-4 s, profiles over 0.1-0.3 s (tests/cases/segregation.cmake, segregation_step_*).
// Against the 8.75e-4 s run (TALUS_OUTPUT; the others in TALUS_STEPS), at 1.4e-2 s / 3.5e-3 s:
//  - the mean stream-wise drag on the bed within 3 % / 3 % (measured -0.83..+0.15 % /
//    -0.19..+0.05 %; +1.0 %, +0.1 % before the dashpot-bound DEM step; with
//    -coupling_fluid_drag reaction the 1.4e-2 s run was -79 %);
//  - the liquid's kinetic energy within 1 % (measured -0.28..-0.17 % / +0.03 % at most);
//  - the surface layer's grain flux within 25 % / 10 % (measured -13.7..+3.4 % /
//    -4.5..+0.3 %) and its worst grain velocity bin within 45 % / 16 % (measured 10.8-26.5 % /
//    2.7-8.1 %; reaction at 1.4e-2 s: -95 %);
//  - the grains' kinetic energy within 40 % / 12 % (measured -21.0..+1.3 % / -5.5..+0.5 %).
// The error shrinks with the step, but its order is not measurable here: log4(e(1.4e-2) /
// e(3.5e-3)) of the grains' kinetic energy was 0.99, 1.06, 0.69 and 0.97 on the four deposits
// (the spread of e(1.4e-2) is as large as e itself). Measured before against a 4.4e-4 s run,
// on one deposit: particle KE +23.6 %, +3.4 %, -0.3 % at 1.4e-2, 3.5e-3, 8.75e-4 s, the
// surface bin's grain velocity +28 %, +6 %, -1 %: first order, as the particles see the last
// fluid step's velocity.
TEST(SegregationTimeStep, LargeStepReproducesTheSmallStep) {
  const std::string list = env("TALUS_STEPS");
  const RunDifference large = difference_from_reference(list.substr(0, list.find(',')));
  const RunDifference small = difference_from_reference(list.substr(list.find(',') + 1));
  for (const RunDifference *d : {&large, &small}) {
    EXPECT_LE(std::abs(d->drag), 0.03);
    EXPECT_LE(std::abs(d->fluid_ke), 0.01);
  }
  EXPECT_LE(std::abs(large.layer_flux), 0.25);
  EXPECT_LE(large.worst_bin, 0.45);
  EXPECT_LE(std::abs(large.particle_ke), 0.40);
  EXPECT_LE(std::abs(small.layer_flux), 0.10);
  EXPECT_LE(small.worst_bin, 0.16);
  EXPECT_LE(std::abs(small.particle_ke), 0.12);
}

// SegregationLocalStep: the smoothed reaction with its implicit coefficient unsmoothed
// (-coupling_fluid_drag reaction_local, include/talus/coupling/exchange.hpp), which the Couette
// opts run at 3.5e-3 s, against the smoothed reaction (-coupling_fluid_drag reaction) at
// 8.75e-4 s, which they ran before (TALUS_OUTPUT; tests/cases/segregation.cmake,
// segregation_local_step_3.5e-3, segregation_reaction_step_8.75e-4): the same bed as above.
// Within 3 % in drag, 5 % in the surface layer's grain flux, 10 % in its worst grain velocity
// bin, 10 % in the grains' kinetic energy and 1 % in the liquid's. Measured on the four
// deposits: drag -1.53..-0.22 %, flux -1.78..0.00 %, worst bin 1.3-3.3 %, grain KE 0.0..+2.3 %,
// liquid KE +0.17 % at most. (The smoothed reaction at 3.5e-3 s: -41.5 % in u_x at the surface,
// the table in cases/couette-segregation/couette-segregation.opts; reaction_local at 1.4e-2 s,
// see below.)
TEST(SegregationLocalStep, ReproducesTheSmoothedReactionAtTheSmallStep) {
  const RunDifference d = difference_from_reference(env("TALUS_LOCAL"));
  EXPECT_LE(std::abs(d.drag), 0.03);
  EXPECT_LE(std::abs(d.layer_flux), 0.05);
  EXPECT_LE(d.worst_bin, 0.10);
  EXPECT_LE(std::abs(d.particle_ke), 0.10);
  EXPECT_LE(std::abs(d.fluid_ke), 0.01);
}

// SegregationIteratedStep: the smoothed reaction with its implicit part smoothed too
// (-coupling_fluid_drag reaction_iterated, include/talus/coupling/smoothed_implicit_drag.hpp),
// at 7e-3 s (8 times the reference step) and 1.4e-2 s (1.03e-2 s granted by the lid's CFL),
// against the smoothed reaction at 8.75e-4 s (TALUS_OUTPUT; TALUS_ITERATED: the two runs,
// tests/cases/segregation.cmake). Measured on the four deposits at 7e-3 s: drag -1.36..+0.98 %,
// surface layer's grain flux +0.3..+1.9 %, worst bin 1.0-5.9 %, grain KE +3.1..+10.3 %, liquid
// KE 0.05 % at most (held to 3, 5, 12, 20, 1 %); at 1.03e-2 s: drag -6.3..-2.8 %, flux
// -7.3..-3.6 %, worst bin 5.5-8.8 %, grain KE -9.5..+1.7 %, liquid KE -0.47..-0.31 % (held to
// 10, 15, 20, 20, 1 %): what is left is the first-order lag of the particles, which feel the
// fluid of the step's start. reaction_local at 1.03e-2 s, on three of the deposits: drag
// -15.3..-12.6 %, flux -36.0..-31.8 %, worst bin 37.6-42.3 %, grain KE -52.9..-37.5 %, liquid
// KE -0.12..+0.08 %: it fails all four bounds that can see it, the flux, bins and KE by 2x.
TEST(SegregationIteratedStep, ReproducesTheSmoothedReactionAtLargeSteps) {
  const std::string runs = env("TALUS_ITERATED");
  const auto comma = runs.find(',');
  ASSERT_NE(comma, std::string::npos) << runs;
  const RunDifference d7 = difference_from_reference(runs.substr(0, comma));
  EXPECT_LE(std::abs(d7.drag), 0.03);
  EXPECT_LE(std::abs(d7.layer_flux), 0.05);
  EXPECT_LE(d7.worst_bin, 0.12);
  EXPECT_LE(std::abs(d7.particle_ke), 0.20);
  EXPECT_LE(std::abs(d7.fluid_ke), 0.01);
  const RunDifference d14 = difference_from_reference(runs.substr(comma + 1));
  EXPECT_LE(std::abs(d14.drag), 0.10);
  EXPECT_LE(std::abs(d14.layer_flux), 0.15);
  EXPECT_LE(d14.worst_bin, 0.20);
  EXPECT_LE(std::abs(d14.particle_ke), 0.20);
  EXPECT_LE(std::abs(d14.fluid_ke), 0.01);
}
